//! The emitted combined controller (3.2)–(3.8) on the thesis robot, closed around the emitted
//! full model: the task error obeys (3.11), Ṅ is exact, the dynamically consistent weight
//! (3.19) gives no null-space acceleration from a tip force, near-singular states stay finite.

#![allow(clippy::needless_range_loop)]

use xr4000_arm4 as g;
use xr4000_arm4::{Combined, Config, Reference, State, Weighting};

const N: usize = g::N;
const P: usize = g::P;
const M: usize = g::M;

/// Solves `A x = b` by Gaussian elimination with partial pivoting (test-only, small sizes).
fn solve<const K: usize>(mut a: [[f64; K]; K], mut b: [f64; K]) -> [f64; K] {
    for c in 0..K {
        let p = (c..K)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, p);
        b.swap(c, p);
        for r in c + 1..K {
            let f = a[r][c] / a[c][c];
            for k in c..K {
                a[r][k] -= f * a[c][k];
            }
            b[r] -= f * b[c];
        }
    }
    let mut x = [0.0; K];
    for r in (0..K).rev() {
        let s: f64 = (r + 1..K).map(|k| a[r][k] * x[k]).sum();
        x[r] = (b[r] - s) / a[r][r];
    }
    x
}

/// The plant: an ideal platform (its acceleration is the commanded q̈_pc) and the arm
/// integrated through the full model with the controller's torques:
/// `H22 q̈_m = τ_m − H21 q̈_p − (C q̇)_m − g_m`.
fn plant_acceleration(
    controller: &Combined,
    q: &[f64; N],
    qd: &[f64; N],
    reference: &Reference,
) -> [f64; N] {
    let state = State::new(q);
    let (qdd_c, _) = controller.acceleration(&state, qd, reference, None);
    let tau = state.arm_torque(qd, &qdd_c);
    let (h, c, grav) = (g::mass_matrix(q), g::coriolis_qd(q, qd), g::gravity(q));
    let mut h22 = [[0.0; M]; M];
    let mut rhs = [0.0; M];
    for i in 0..M {
        rhs[i] =
            tau[i] - c[P + i] - grav[P + i] - (0..P).map(|k| h[P + i][k] * qdd_c[k]).sum::<f64>();
        for j in 0..M {
            h22[i][j] = h[P + i][P + j];
        }
    }
    let qdd_m = solve(h22, rhs);
    let mut qdd = qdd_c;
    qdd[P..].copy_from_slice(&qdd_m);
    qdd
}

fn rk4<const K: usize>(x: [f64; K], dt: f64, f: impl Fn(&[f64; K]) -> [f64; K]) -> [f64; K] {
    let add = |a: &[f64; K], b: &[f64; K], s: f64| -> [f64; K] {
        core::array::from_fn(|i| a[i] + s * b[i])
    };
    let k1 = f(&x);
    let k2 = f(&add(&x, &k1, dt / 2.0));
    let k3 = f(&add(&x, &k2, dt / 2.0));
    let k4 = f(&add(&x, &k3, dt));
    core::array::from_fn(|i| x[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

#[test]
fn task_error_follows_3_11_with_the_exact_model() {
    let config = Config::default();
    let controller = Combined::new(config, [0.0; P]);
    let q0 = [0.1, -0.2, 0.3, 0.9, 1.6, 2.2, 2.5];
    let x0 = g::forward_kinematics(&q0);
    // A fixed target 4 cm and 3 cm away: e(0) = (0.04, 0.03), ė(0) = 0.
    let reference = Reference {
        r: [x0[0] + 0.04, x0[1] + 0.03],
        rd: [0.0; 2],
        rdd: [0.0; 2],
    };
    let dt = 2e-4;
    let mut plant = [0.0; 2 * N];
    plant[..N].copy_from_slice(&q0);
    // The solution of ë + K_d ė + K_p e = 0 from e(0) = e₀, ė(0) = 0, in closed form: over-damped
    // (K_d² > 4 K_p), e(t) = e₀ (s₂ e^{s₁t} − s₁ e^{s₂t}) / (s₂ − s₁) with s₁,₂ the roots of
    // s² + K_d s + K_p.
    let (kp, kd) = (config.kp, config.kd);
    let expected = |axis: usize, e0: f64, t: f64| {
        let root = (kd[axis] * kd[axis] - 4.0 * kp[axis]).sqrt();
        let (s1, s2) = ((-kd[axis] + root) / 2.0, (-kd[axis] - root) / 2.0);
        e0 * (s2 * (s1 * t).exp() - s1 * (s2 * t).exp()) / (s2 - s1)
    };
    let mut worst: f64 = 0.0;
    for step in 1..=1500 {
        plant = rk4(plant, dt, |s| {
            let (q, qd): ([f64; N], [f64; N]) =
                (s[..N].try_into().unwrap(), s[N..].try_into().unwrap());
            let qdd = plant_acceleration(&controller, &q, &qd, &reference);
            core::array::from_fn(|i| if i < N { qd[i] } else { qdd[i - N] })
        });
        let t = step as f64 * dt;
        let q: [f64; N] = plant[..N].try_into().unwrap();
        let x = g::forward_kinematics(&q);
        let e = [reference.r[0] - x[0], reference.r[1] - x[1]];
        worst = worst
            .max((e[0] - expected(0, 0.04, t)).abs())
            .max((e[1] - expected(1, 0.03, t)).abs());
    }
    // At 0.3 s the slow mode (s₁ ≈ −6.5 /s) has left about 15 % of the error: a real test.
    assert!((expected(0, 0.04, 0.3) / 0.04 - 0.148).abs() < 1e-3);
    assert!(worst < 1e-7, "plant and (3.11) differ by {worst}");
}

#[test]
fn null_dot_is_the_time_derivative_of_n() {
    let config = Config::default();
    let (q, qd) = (
        [0.2, 0.1, 0.4, 0.7, 1.1, 1.9, 2.6],
        [0.3, -0.2, 0.5, 0.8, -0.6, 0.4, 1.1],
    );
    let terms = g::inverse_terms(&config, &State::new(&q), &qd);
    let h = 1e-6;
    let at = |s: f64| {
        let qs: [f64; N] = core::array::from_fn(|i| q[i] + s * qd[i]);
        g::inverse_terms(&config, &State::new(&qs), &qd).null
    };
    let (plus, minus) = (at(h), at(-h));
    for r in 0..N {
        for c in 0..N {
            let fd = (plus[r][c] - minus[r][c]) / (2.0 * h);
            assert!(
                (fd - terms.null_dot[r][c]).abs() < 1e-6,
                "Ṅ[{r}][{c}]: {} vs {fd}",
                terms.null_dot[r][c]
            );
        }
    }
    // J N = 0 and N J# = 0: a null-space projector of the task.
    let j = g::jacobian(&q);
    for r in 0..2 {
        for c in 0..N {
            let jn: f64 = (0..N).map(|k| j[r][k] * terms.null[k][c]).sum();
            assert!(jn.abs() < 1e-12);
        }
    }
}

#[test]
fn dynamically_consistent_weight_gives_no_null_space_acceleration_from_a_tip_force() {
    // (3.17): with W⁻¹ = [0 0; 0 H_m⁻¹] (3.19), a tip force F accelerates the arm by
    // H_m⁻¹ J_mᵀ F (platform held by its velocity loop), and N maps that to zero.
    let config = Config {
        weighting: Weighting::DynamicallyConsistent,
        ..Config::default()
    };
    let q = [0.2, 0.1, 0.4, 0.7, 1.1, 1.9, 2.6];
    let terms = g::inverse_terms(&config, &State::new(&q), &[0.0; N]);
    let (j, h) = (g::jacobian(&q), g::mass_matrix(&q));
    for force in [[10.0, 0.0], [0.0, 10.0], [3.0, -7.0]] {
        let mut h22 = [[0.0; M]; M];
        let mut jt_f = [0.0; M];
        for i in 0..M {
            jt_f[i] = (0..2).map(|r| j[r][P + i] * force[r]).sum();
            for k in 0..M {
                h22[i][k] = h[P + i][P + k];
            }
        }
        let mut qdd = [0.0; N];
        qdd[P..].copy_from_slice(&solve(h22, jt_f));
        for r in 0..N {
            let projected: f64 = (0..N).map(|k| terms.null[r][k] * qdd[k]).sum();
            assert!(
                projected.abs() < 1e-9,
                "N H⁻¹ Jᵀ F ≠ 0 at row {r}: {projected}"
            );
        }
    }
    // With the thesis's weight it does not vanish: that weight couples platform and arm.
    let thesis = g::inverse_terms(&Config::default(), &State::new(&q), &[0.0; N]);
    let mut qdd = [0.0; N];
    qdd[P] = 1.0;
    assert!((0..N).any(|r| {
        (0..N)
            .map(|k| thesis.null[r][k] * qdd[k])
            .sum::<f64>()
            .abs()
            > 1e-6
    }));
}

#[test]
fn a_stretched_arm_is_flagged_and_stays_finite() {
    // With the dynamically consistent weight only the arm moves the task; stretched straight
    // (all absolute arm angles equal) its Jacobian loses rank.
    let config = Config {
        weighting: Weighting::DynamicallyConsistent,
        ..Config::default()
    };
    let q = [0.0, 0.0, 0.0, 0.5, 0.5, 0.5, 0.5];
    let x = g::forward_kinematics(&q);
    let reference = Reference {
        r: [x[0] + 0.1, x[1]],
        rd: [0.2, 0.0],
        rdd: [0.0; 2],
    };
    let mut controller = Combined::new(config, [0.0; P]);
    let command = controller.step(&q, &[0.0; N], &reference, None, 0.002);
    assert!(command.status.singular);
    assert!(
        command
            .arm_torque
            .iter()
            .chain(&command.acceleration)
            .chain(&command.platform_velocity)
            .all(|v| v.is_finite())
    );
    // The thesis's weight includes the platform, which keeps J W⁻¹ Jᵀ regular here.
    let command =
        Combined::new(Config::default(), [0.0; P]).step(&q, &[0.0; N], &reference, None, 0.002);
    assert!(!command.status.singular);
}

#[test]
fn the_step_integrates_the_platform_velocity_reference_3_7() {
    let q = [0.1, -0.2, 0.3, 0.9, 1.6, 2.2, 2.5];
    let x = g::forward_kinematics(&q);
    let reference = Reference {
        r: [x[0] + 0.05, x[1]],
        rd: [0.0; 2],
        rdd: [0.0; 2],
    };
    let mut controller = Combined::new(Config::default(), [0.0; P]);
    let first = controller.step(&q, &[0.0; N], &reference, None, 0.002);
    for i in 0..P {
        assert!((first.platform_velocity[i] - 0.002 * first.acceleration[i]).abs() < 1e-15);
    }
    // (3.8): the arm torques are the reduced model's at the commanded acceleration.
    assert_eq!(
        first.arm_torque,
        g::arm_torque(&q, &[0.0; N], &first.acceleration)
    );
    let second = controller.step(&q, &[0.0; N], &reference, None, 0.002);
    for i in 0..P {
        assert!(
            (second.platform_velocity[i]
                - 0.002 * (first.acceleration[i] + second.acceleration[i]))
                .abs()
                < 1e-14
        );
    }
}
