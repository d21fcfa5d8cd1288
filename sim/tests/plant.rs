//! The plant and its helpers against independent references: the generated crate's
//! kinematics, energy conservation, the identified platform loop by hand, AIAE by hand.

use sim::geometry::{self, Point};
use sim::plant::{Drive, Input, Plant, PlatformLoop};
use sim::run::{Log, Sample, Setup};
use xr4000_arm4::{N, P};

fn random_states(count: usize) -> Vec<[f64; N]> {
    // A small deterministic generator: no dependency, reproducible.
    let mut seed = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..count)
        .map(|_| core::array::from_fn(|_| 3.0 * next()))
        .collect()
}

#[test]
fn link_geometry_matches_the_generated_kinematics() {
    for q in random_states(500) {
        let joints = geometry::joints(&q);
        let tip = xr4000_arm4::forward_kinematics(&q);
        let base = xr4000_arm4::arm_base(&q);
        assert!((joints[4][0] - tip[0]).abs() < 1e-12 && (joints[4][1] - tip[1]).abs() < 1e-12);
        assert!((joints[0][0] - base[0]).abs() < 1e-12 && (joints[0][1] - base[1]).abs() < 1e-12);
        let (ours, theirs) = (
            geometry::jacobian(&q, Point::tip()),
            xr4000_arm4::jacobian(&q),
        );
        for r in 0..2 {
            for c in 0..N {
                assert!(
                    (ours[r][c] - theirs[r][c]).abs() < 1e-12,
                    "J[{r}][{c}] at {q:?}"
                );
            }
        }
    }
}

#[test]
fn point_jacobians_match_finite_differences() {
    for q in random_states(100) {
        for point in [
            Point::PlatformCentre,
            Point::link_end(1),
            Point::Link {
                link: 2,
                along: 0.07,
            },
        ] {
            let j = geometry::jacobian(&q, point);
            for c in 0..N {
                let (mut plus, mut minus) = (q, q);
                plus[c] += 1e-6;
                minus[c] -= 1e-6;
                let (a, b) = (
                    geometry::position(&plus, point),
                    geometry::position(&minus, point),
                );
                for r in 0..2 {
                    assert!(
                        ((a[r] - b[r]) / 2e-6 - j[r][c]).abs() < 1e-8,
                        "{point:?} column {c}"
                    );
                }
            }
        }
    }
}

#[test]
fn the_free_torque_driven_robot_conserves_energy() {
    // No gravity in the floor plane, no input, no friction: ½ q̇ᵀ H q̇ is constant.
    let q0 = [0.1, -0.2, 0.3, 0.9, 0.3, -0.3, -0.9];
    let mut plant = Plant::new(q0, Drive::Torque, 0.002);
    plant.qd = [0.2, -0.1, 0.5, 1.0, -2.0, 1.5, 3.0];
    let energy = |p: &Plant| {
        let h = xr4000_arm4::mass_matrix(&p.q);
        (0..N)
            .map(|i| {
                (0..N)
                    .map(|j| 0.5 * p.qd[i] * h[i][j] * p.qd[j])
                    .sum::<f64>()
            })
            .sum::<f64>()
    };
    let before = energy(&plant);
    let input = Input {
        platform_velocity: [0.0; P],
        torque: [0.0; N],
    };
    for _ in 0..500 {
        plant.advance(&input, 4).unwrap();
    }
    let after = energy(&plant);
    assert!(
        ((after - before) / before).abs() < 1e-7,
        "energy {before} -> {after}"
    );
}

#[test]
fn the_identified_platform_waits_out_its_delay_then_accelerates_at_saturation() {
    let dt = 0.002;
    let mut plant = Plant::new([0.0; N], Drive::Velocity(PlatformLoop::identified()), dt);
    let input = Input {
        platform_velocity: [1.0, -1.0, 1.0],
        torque: [0.0; N],
    };
    let mut velocity_at = Vec::new();
    for _ in 0..500 {
        plant.advance(&input, 4).unwrap();
        velocity_at.push((plant.t, plant.qd));
    }
    let at = |t: f64| velocity_at.iter().find(|(s, _)| *s >= t - 1e-9).unwrap().1;
    assert_eq!(
        at(0.34)[..P],
        [0.0; P],
        "nothing moves within the 0.35 s delay (2.1)"
    );
    // After the delay the 10 ms loop asks far more than a_sat, so v grows at a_sat exactly.
    let v = at(0.45);
    assert!(
        (v[0] - 3.15 * 0.1).abs() < 1e-9 && (v[1] + 3.15 * 0.1).abs() < 1e-9,
        "{v:?}"
    );
    assert!((v[2] - 3.53 * 0.1).abs() < 1e-9, "{v:?}");
    // And settles at the reference.
    assert!((at(1.0)[0] - 1.0).abs() < 1e-6);
}

#[test]
fn aiae_is_the_time_average_of_the_error_norm() {
    // e = (3t, 4t) on [0, 1]: |e| = 5t, AIAE = 2.5 (5.3), exact for the trapezoid rule.
    let setup: Setup = sim::scenarios::Scenario::TipForce.setups().remove(0);
    let samples = (0..=100)
        .map(|i| {
            let t = f64::from(i) / 100.0;
            Sample {
                t,
                q: [0.0; N],
                qd: [0.0; N],
                x: [0.0; 2],
                r: [3.0 * t, 4.0 * t],
                force: [0.0; 2],
                input: Input {
                    platform_velocity: [0.0; P],
                    torque: [0.0; N],
                },
                repulsion: [0.0; 2],
                k: 1.0,
                singular: false,
            }
        })
        .collect();
    let log = Log {
        setup,
        samples,
        stop: None,
    };
    assert!((log.aiae() - 2.5).abs() < 1e-12);
    assert!((log.max_error() - 5.0).abs() < 1e-12);
}
