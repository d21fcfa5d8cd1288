//! The plant and its helpers against independent references: the generated crate's
//! kinematics, energy conservation, the identified platform loop by hand, AIAE by hand.

use sim::geometry::{self, Point};
use sim::plant::{ArmRows, Drive, Extremes, PlatformLoop};
use sim::scenarios::{Input, Log, Plant, Sample, Setup, Thesis};
use xr4000_arm4::{M, N, P, TASK};

/// Uniform numbers in [−1, 1) from a small deterministic generator: no dependency,
/// reproducible.
fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

fn random_states(count: usize) -> Vec<[f64; N]> {
    let mut next = uniform(0x2545_f491_4f6c_dd1d);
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
    // After the delay the PI loop asks far more than a_sat, so v grows at a_sat exactly.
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
                x: [0.0; 3],
                r: [3.0 * t, 4.0 * t, 0.0],
                orientation_error: 0.0,
                force: [0.0; 3],
                input: Input {
                    platform_velocity: [0.0; P],
                    torque: [0.0; N],
                },
                repulsion: [0.0; 2],
                k: 1.0,
                singular: false,
                fault: None,
                limits: mmgen_runtime::LimitStatus::NONE,
            }
        })
        .collect();
    let log = Log {
        setup,
        samples,
        stop: None,
        extremes: Extremes::at(&[0.0; N]),
    };
    assert!((log.aiae() - 2.5).abs() < 1e-12);
    assert!((log.max_error() - 5.0).abs() < 1e-12);
}

#[test]
fn the_arm_rows_of_the_plant_satisfy_the_full_model() {
    // (2.24) solved for q̈_m, then the full model's arm rows H q̈ + C q̇ + g = τ checked: the
    // reduced and the full model are independent derivations in the generated crate.
    let speeds = random_states(200);
    for (q, qd) in random_states(200).into_iter().zip(speeds) {
        let state = xr4000_arm4::State::new(&q);
        let qdd_p = [qd[0] * 3.0, -qd[1], 2.0 * qd[2]];
        let tau_m = [qd[3], -qd[4], 0.5 * qd[5], qd[6]];
        let qdd_m = ArmRows::Reduced
            .arm_acceleration(&state, &qd, &qdd_p, &tau_m)
            .unwrap();
        let qdd: [f64; N] = core::array::from_fn(|i| if i < P { qdd_p[i] } else { qdd_m[i - P] });
        let (h, c) = (state.mass_matrix(), state.coriolis_qd(&qd));
        for i in P..N {
            let lhs: f64 = (0..N).map(|j| h[i][j] * qdd[j]).sum::<f64>() + c[i];
            assert!(
                (lhs - tau_m[i - P]).abs() < 1e-9 * (1.0 + tau_m[i - P].abs()),
                "row {i}: {lhs} vs {}",
                tau_m[i - P]
            );
        }
    }
}

#[test]
fn the_ideal_platform_reaches_each_reference_at_the_period_end() {
    let dt = 0.002;
    let mut plant = Plant::new([0.0; N], Drive::Velocity(PlatformLoop::ideal()), dt);
    let mut reference = [0.0; P];
    for k in 0..200 {
        let a = [(k as f64 * 0.1).sin(), 2.0, -1.0];
        for (r, a) in reference.iter_mut().zip(a) {
            *r += a * dt;
        }
        plant
            .advance(
                &Input {
                    platform_velocity: reference,
                    torque: [0.0; N],
                },
                4,
            )
            .unwrap();
        for (i, (v, r)) in plant.qd.iter().zip(&reference).enumerate() {
            assert!((v - r).abs() < 1e-12, "period {k}, DoF {i}");
        }
    }
}

#[test]
fn the_platform_loop_rejects_a_constant_force_with_the_hand_derived_offset() {
    // Reference 0, force F on x: ẍ = −ω ẋ − (ω²/4) x + F/m with the PI loop of bandwidth ω, so
    // x settles at 4F/(m ω²); m is the whole robot's mass, H₁₁ = 180 + 0.9 + 0.5 + 0.25 + 0.05.
    let mut plant = Plant::new([0.0; N], Drive::Velocity(PlatformLoop::identified()), 0.002);
    plant.loads.push(sim::plant::Load::Force {
        point: Point::PlatformCentre,
        force: [10.0, 0.0],
        from: 0.0,
    });
    let input = Input {
        platform_velocity: [0.0; P],
        torque: [0.0; N],
    };
    for _ in 0..1000 {
        plant.advance(&input, 4).unwrap();
    }
    let omega = PlatformLoop::identified().bandwidth;
    let expected = 4.0 * 10.0 / (181.7 * omega * omega);
    assert!(
        (plant.q[0] - expected).abs() < 1e-3 * expected,
        "{} vs {expected}",
        plant.q[0]
    );
    assert!(plant.q[1].abs() < 1e-12 && plant.qd[0].abs() < 1e-9);
}

#[test]
fn contacts_push_the_robot_out_and_hold_it_within_the_friction_cone() {
    // A tip pressed 1 cm into a surface (normal n) and displaced d along it: the normal
    // force is k·1 cm out of the surface, the friction pull −k·d back, capped at µ·F_n.
    let q0 = [0.0, 0.0, 0.0, 0.9, 0.3, -0.3, -0.9];
    let tip = geometry::position(&q0, Point::tip());
    let normal = [0.6, 0.8];
    let along = [-0.8, 0.6];
    for (d, expected_pull) in [(0.0005, -2.5), (-0.0005, 2.5), (0.01, -25.0), (-0.01, 25.0)] {
        // origin placed so that the tip is 1 cm in and d along.
        let origin = [
            tip[0] - 0.01 * normal[0] - d * along[0],
            tip[1] - 0.01 * normal[1] - d * along[1],
        ];
        let surface = sim::plant::Load::Surface {
            origin,
            normal,
            stiffness: 5000.0,
            damping: 20.0,
            grip: 0.5,
        };
        let (tau, force) = surface.evaluate::<Thesis, N, P, M, TASK>(0.0, &q0, &[0.0; N]);
        let push = force[0] * normal[0] + force[1] * normal[1];
        let pull = force[0] * along[0] + force[1] * along[1];
        assert!((push + 50.0).abs() < 1e-9, "normal force {push}");
        assert!(
            (pull - expected_pull).abs() < 1e-9,
            "d = {d}: pull {pull}, expected {expected_pull}"
        );
        // The generalised force is that force at the tip.
        let expected = geometry::generalised_force(&q0, Point::tip(), [force[0], force[1]]);
        assert!(tau.iter().zip(&expected).all(|(a, b)| (a - b).abs() < 1e-9));
    }
    // A post pushes the link it touches away from its centre, and nothing else.
    let centre = geometry::position(
        &q0,
        Point::Link {
            link: 1,
            along: 0.09,
        },
    );
    let u = [
        geometry::joints(&q0)[2][0] - geometry::joints(&q0)[1][0],
        geometry::joints(&q0)[2][1] - geometry::joints(&q0)[1][1],
    ];
    let side = [-u[1] / 0.184, u[0] / 0.184];
    let post_centre = [centre[0] + 0.05 * side[0], centre[1] + 0.05 * side[1]];
    let post = sim::plant::Load::Post {
        centre: post_centre,
        radius: 0.05,
        stiffness: 1000.0,
        damping: 0.0,
    };
    let (_, force) = post.evaluate::<Thesis, N, P, M, TASK>(0.0, &q0, &[0.0; N]);
    // 1.5 cm of the link's radius inside the post: 15 N, away from the post (−side).
    assert!(
        (force[0] + 15.0 * side[0]).abs() < 1e-9 && (force[1] + 15.0 * side[1]).abs() < 1e-9,
        "{force:?}"
    );
}

#[test]
fn halving_the_integration_step_leaves_the_aiae_put() {
    // The friction band and the 0.5 ms step: the §5.2 results are converged in the step, and
    // no joint chatters (a chattering joint's peak speed would depend on the step).
    let mut setup = sim::scenarios::Scenario::SmallCircle.setups().remove(1);
    let peak = |log: &Log| {
        log.samples
            .iter()
            .flat_map(|s| s.qd[P..].to_vec())
            .fold(0.0f64, |a, v| a.max(v.abs()))
    };
    let coarse = sim::run::simulate(&setup, || {});
    setup.substeps *= 2;
    let fine = sim::run::simulate(&setup, || {});
    let (a, b) = (coarse.aiae(), fine.aiae());
    assert!(((a - b) / b).abs() < 0.02, "AIAE {a} vs {b}");
    let (a, b) = (peak(&coarse), peak(&fine));
    assert!(
        ((a - b) / b).abs() < 0.02,
        "peak arm speed {a} vs {b} rad/s"
    );
}

#[test]
fn the_full_and_the_reduced_arm_rows_agree_on_the_urdf_robots() {
    // Two lowerings of the same rows (2.24) = (2.6): the reduced model's H_pm, C_pmm q̇, g_m, H_m
    // against the full model's H, C q̇, g; they differ by rounding only.
    use ur5_ridgeback::State;
    let mut next = uniform(7);
    for _ in 0..200 {
        let q: [f64; 9] = core::array::from_fn(|_| 3.0 * next());
        let qd: [f64; 9] = core::array::from_fn(|_| next());
        let qdd_p: [f64; 3] = core::array::from_fn(|_| 2.0 * next());
        let tau: [f64; 6] = core::array::from_fn(|_| 20.0 * next());
        let state = State::new(&q);
        let a = ArmRows::Reduced
            .arm_acceleration(&state, &qd, &qdd_p, &tau)
            .unwrap();
        let b = ArmRows::Full
            .arm_acceleration(&state, &qd, &qdd_p, &tau)
            .unwrap();
        let scale = a.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-9 * scale, "{a:?} vs {b:?}");
        }
    }
}

#[test]
fn a_force_on_the_tool_does_the_work_of_its_generalised_force() {
    // f·v = τ·q̇ for every q̇, with v the tool's velocity by central differences of the
    // crate's forward kinematics: τ is the tool force's generalised force whatever J says.
    use sim::plant::Load;
    use ur5_ridgeback::{M, N, P, State, TASK};
    let force = [3.0, -4.0, 12.0];
    let load = Load::Tool {
        force,
        from: 0.0,
        until: 1.0,
    };
    let q: [f64; N] = [0.1, -0.2, 0.3, 0.4, -1.2, 1.3, -1.0, -1.5, 0.2];
    let qd: [f64; N] = [0.3, 0.1, -0.2, 0.5, -0.4, 0.2, 0.7, -0.3, 0.9];
    let (tau, total) = load.evaluate::<State, N, P, M, TASK>(0.5, &q, &qd);
    assert_eq!(total, force);
    let h = 1e-6;
    let (plus, minus): ([f64; N], [f64; N]) = (
        core::array::from_fn(|i| q[i] + h * qd[i]),
        core::array::from_fn(|i| q[i] - h * qd[i]),
    );
    let (a, b) = (
        ur5_ridgeback::forward_kinematics(&plus),
        ur5_ridgeback::forward_kinematics(&minus),
    );
    let power: f64 = (0..3).map(|i| force[i] * (a[i] - b[i]) / (2.0 * h)).sum();
    let virtual_power: f64 = tau.iter().zip(&qd).map(|(t, v)| t * v).sum();
    assert!(
        (power - virtual_power).abs() < 1e-6,
        "{power} vs {virtual_power}"
    );
    // Outside [from, until) nothing.
    assert_eq!(
        load.evaluate::<State, N, P, M, TASK>(1.0, &q, &qd),
        ([0.0; N], [0.0; 3])
    );
}
