//! The emitted combined controller (3.2)–(3.8) on the thesis robot, closed around the emitted
//! full model: the task error obeys (3.11), Ṅ is exact, the dynamically consistent weight
//! (3.19) gives no null-space acceleration from a tip force, near-singular states stay finite.

#![allow(clippy::needless_range_loop)]

mod common;

use xr4000_arm4 as g;
use xr4000_arm4::{Combined, Config, Reference, State, Weighting};

const N: usize = g::N;
const P: usize = g::P;
const M: usize = g::M;

/// Solves `A x = b` (row-major `K × K`) by nalgebra's LU with partial pivoting: a different
/// factorisation from the controller's Cholesky, so the oracle does not share its rounding or
/// its failure modes. Panics if `A` is singular (test-only, small sizes).
fn solve<const K: usize>(a: [[f64; K]; K], b: [f64; K]) -> [f64; K]
where
    nalgebra::Const<K>: nalgebra::DimMin<nalgebra::Const<K>, Output = nalgebra::Const<K>>,
{
    // `from_fn` takes (row, column); `From<[[f64; K]; K]>` would read the arrays as columns.
    let a = nalgebra::SMatrix::<f64, K, K>::from_fn(|r, c| a[r][c]);
    let b = nalgebra::SVector::<f64, K>::from(b);
    let x = nalgebra::LU::new(a)
        .solve::<nalgebra::Const<K>, nalgebra::Const<1>, _>(&b)
        .expect("a singular matrix in a test");
    x.into()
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
    let config = g::CONFIG;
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
    let config = g::CONFIG;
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
        ..g::CONFIG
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
    // With the thesis's weight the same arm acceleration keeps a null-space part: that weight
    // couples platform and arm, which is why (3.19) is only for analysis.
    let thesis = g::inverse_terms(&g::CONFIG, &State::new(&q), &[0.0; N]);
    let mut h22 = [[0.0; M]; M];
    let mut jt_f = [0.0; M];
    for i in 0..M {
        jt_f[i] = j[0][P + i] * 10.0;
        for k in 0..M {
            h22[i][k] = h[P + i][P + k];
        }
    }
    let mut qdd = [0.0; N];
    qdd[P..].copy_from_slice(&solve(h22, jt_f));
    let leak: f64 = (0..N)
        .map(|r| {
            (0..N)
                .map(|k| thesis.null[r][k] * qdd[k])
                .sum::<f64>()
                .abs()
        })
        .sum();
    assert!(
        leak > 1e-6,
        "the thesis weight should leave a null-space part: {leak}"
    );
}

#[test]
fn a_stretched_arm_is_flagged_and_stays_finite() {
    // With the dynamically consistent weight only the arm moves the task; stretched straight
    // (all absolute arm angles equal) its Jacobian loses rank.
    let config = Config {
        weighting: Weighting::DynamicallyConsistent,
        ..g::CONFIG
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
    let command = Combined::new(g::CONFIG, [0.0; P]).step(&q, &[0.0; N], &reference, None, 0.002);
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
    let mut controller = Combined::new(g::CONFIG, [0.0; P]);
    let first = controller.step(&q, &[0.0; N], &reference, None, 0.002);
    for i in 0..P {
        assert!((first.platform_velocity[i] - 0.002 * first.acceleration[i]).abs() < 1e-15);
    }
    // (3.8): the arm torques are the reduced model's at the commanded acceleration: the State
    // method's, which the step calls, exactly; the free function's (another lowering of the
    // same polynomials) to rounding.
    assert_eq!(
        first.arm_torque,
        g::State::new(&q).arm_torque(&[0.0; N], &first.acceleration)
    );
    let free = g::arm_torque(&q, &[0.0; N], &first.acceleration);
    for (a, b) in first.arm_torque.iter().zip(&free) {
        assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
    }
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

mod chapter4 {
    //! The chapter-4 algorithms: saturation compensation (4.4)–(4.10) on the thesis's 4R arm
    //! (its demo of section 4.3.2), the mobility region (4.11)–(4.13), obstacle repulsion
    //! (4.1), friction compensation (5.2.1) and the configuration-independent impedance (3.2.2).

    use arm4_fixed as a;

    use super::common;

    const LIMIT: f64 = 0.3;

    fn task_velocity(q: &[f64; 4], qd: &[f64; 4]) -> [f64; 2] {
        let j = a::jacobian(q);
        [
            (0..4).map(|k| j[0][k] * qd[k]).sum(),
            (0..4).map(|k| j[1][k] * qd[k]).sum(),
        ]
    }

    /// `q̇_c = J# ẋ + N q̇_n` with a null-space motion that breaks the 0.3 rad/s limits.
    fn demo(q: &[f64; 4], xd: [f64; 2], qn: [f64; 4]) -> ([f64; 4], a::InverseTerms) {
        let terms = a::inverse_terms(&a::CONFIG, &a::State::new(q), &[0.0; 4]);
        let mut qd = [0.0; 4];
        for r in 0..4 {
            qd[r] = (0..2).map(|c| terms.pinv[r][c] * xd[c]).sum::<f64>()
                + (0..4).map(|c| terms.null[r][c] * qn[c]).sum::<f64>();
        }
        (qd, terms)
    }

    #[test]
    fn velocity_saturation_compensation_keeps_the_task_exactly_4_3_2() {
        let mut rng = common::Rng::new(432);
        let (mut exceeded, mut compensated) = (0, 0);
        for _ in 0..200 {
            let q: [f64; 4] =
                core::array::from_fn(|i| 0.3 + 0.5 * i as f64 + rng.uniform(-0.3, 0.3));
            let xd = [rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)];
            let qn: [f64; 4] = core::array::from_fn(|_| rng.uniform(-1.0, 1.0));
            let (qd, terms) = demo(&q, xd, qn);
            if qd.iter().all(|v| v.abs() <= LIMIT) {
                continue;
            }
            exceeded += 1;
            let (saturated, info) = a::saturate(&qd, &terms.null, &[-LIMIT; 4], &[LIMIT; 4]);
            if info.scaled {
                continue;
            }
            compensated += 1;
            assert!(
                saturated.iter().all(|v| v.abs() <= LIMIT + 1e-12),
                "{saturated:?}"
            );
            let (want, got) = (task_velocity(&q, &qd), task_velocity(&q, &saturated));
            assert!(
                (want[0] - got[0]).abs() <= 1e-12 && (want[1] - got[1]).abs() <= 1e-12,
                "task error {want:?} vs {got:?}"
            );
            // Clipping the same velocities instead changes the task velocity.
            let clipped: [f64; 4] = core::array::from_fn(|i| qd[i].clamp(-LIMIT, LIMIT));
            let clip = task_velocity(&q, &clipped);
            assert!((want[0] - clip[0]).abs() + (want[1] - clip[1]).abs() > 1e-6);
        }
        assert!(
            exceeded > 50,
            "the demo must exceed the limits often: {exceeded}"
        );
        assert!(
            compensated > 40,
            "most cases must be compensated, not scaled: {compensated} of {exceeded}"
        );
    }

    #[test]
    fn a_jammed_joint_is_held_still_and_the_task_kept() {
        let q = [0.3, 0.9, 1.6, 2.2];
        let (qd, terms) = demo(&q, [0.04, -0.02], [0.2, -0.3, 0.4, 0.1]);
        // Joint 2 jammed: both its limits are 0.
        let (lower, upper) = ([-1.0, 0.0, -1.0, -1.0], [1.0, 0.0, 1.0, 1.0]);
        let (held, info) = a::saturate(&qd, &terms.null, &lower, &upper);
        assert!(!info.scaled && info.compensated == 1);
        assert!(held[1].abs() < 1e-12);
        let (want, got) = (task_velocity(&q, &qd), task_velocity(&q, &held));
        assert!((want[0] - got[0]).abs() < 1e-12 && (want[1] - got[1]).abs() < 1e-12);
        // Three joints jammed leave no null space (two redundant DoF): uniform scaling.
        let (lower, upper) = ([0.0, 0.0, 0.0, -1.0], [0.0, 0.0, 0.0, 1.0]);
        let (_, info) = a::saturate(&qd, &terms.null, &lower, &upper);
        assert!(info.scaled);
    }

    #[test]
    fn acceleration_limits_vanish_where_the_velocity_limit_is_reached_4_9_4_10() {
        let (lower, upper) = a::acceleration_limits(
            &[0.3, -0.3, 0.1, 0.0],
            &[-0.3; 4],
            &[0.3; 4],
            &[-5.0; 4],
            &[5.0; 4],
        );
        assert_eq!(upper, [0.0, 5.0, 5.0, 5.0]);
        assert_eq!(lower, [-5.0, 0.0, -5.0, -5.0]);
    }

    /// g(t) = |δ + w t + ½ a t²|² − L² along the braking path.
    fn g(offset: [f64; 2], w: [f64; 2], acc: [f64; 2], l: f64, t: f64) -> f64 {
        let p = [
            offset[0] + w[0] * t + 0.5 * acc[0] * t * t,
            offset[1] + w[1] * t + 0.5 * acc[1] * t * t,
        ];
        p[0] * p[0] + p[1] * p[1] - l * l
    }

    /// Brute force: sample the braking trajectory (until the platform stops) densely, refine
    /// the largest sample by golden-section search, and say whether it leaves the circle.
    fn leaves(
        offset: [f64; 2],
        vp: [f64; 2],
        vt: [f64; 2],
        acc: [f64; 2],
        l: f64,
        kappa: f64,
    ) -> bool {
        let w = [kappa * vp[0] - vt[0], kappa * vp[1] - vt[1]];
        let a = (acc[0] * acc[0] + acc[1] * acc[1]).sqrt();
        let t_stop = kappa * (vp[0] * vp[0] + vp[1] * vp[1]).sqrt() / a;
        let samples = 4000;
        let f = |t: f64| g(offset, w, acc, l, t);
        let (mut best_t, mut best) = (0.0, f(0.0));
        for i in 1..=samples {
            let t = t_stop * i as f64 / samples as f64;
            if f(t) > best {
                (best_t, best) = (t, f(t));
            }
        }
        let h = t_stop / samples as f64;
        let (mut lo, mut hi) = ((best_t - h).max(0.0), (best_t + h).min(t_stop));
        let phi = 0.618_033_988_749_895;
        for _ in 0..200 {
            let (m1, m2) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
            if f(m1) < f(m2) { lo = m1 } else { hi = m2 }
        }
        best.max(f(0.5 * (lo + hi))) > 0.0
    }

    #[test]
    fn mobility_kappa_agrees_with_brute_force_4_11_4_13() {
        let mut rng = common::Rng::new(411);
        let l_max = 0.755;
        let (mut limited, mut cases) = (0, 0);
        while cases < 1000 {
            let r = l_max
                * if cases % 2 == 0 {
                    rng.uniform(0.5, 0.95)
                } else {
                    rng.uniform(0.0, 0.9)
                };
            let angle = rng.uniform(-3.2, 3.2);
            let offset = [r * angle.cos(), r * angle.sin()];
            // Half the cases drive the platform away from the tip, where limiting is likely.
            let vp = if cases % 2 == 0 {
                let speed = rng.uniform(0.8, 1.5);
                let heading = angle + rng.uniform(-0.8, 0.8);
                [speed * heading.cos(), speed * heading.sin()]
            } else {
                [rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)]
            };
            let vt = [rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)];
            let acc = a::braking_deceleration(&vp, &[3.15, 3.15]);
            let kappa = a::mobility_kappa(&offset, &vp, &vt, &acc, l_max);
            assert!((0.0..=1.0).contains(&kappa));
            cases += 1;
            if !leaves(offset, vp, vt, acc, l_max, 1.0) {
                assert_eq!(kappa, 1.0, "stays inside at κ = 1 ⇒ κ = 1");
                continue;
            }
            limited += 1;
            // Bisect the brute-force predicate below 1.
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..60 {
                let m = 0.5 * (lo + hi);
                if leaves(offset, vp, vt, acc, l_max, m) {
                    hi = m
                } else {
                    lo = m
                }
            }
            assert!((kappa - lo).abs() < 1e-9, "κ = {kappa}, brute force {lo}");
        }
        assert!(limited > 150, "too few limited cases: {limited}");
    }

    #[test]
    fn a_platform_at_rest_is_not_limited() {
        let acc = a::braking_deceleration(&[0.0, 0.0], &[3.15, 3.15]);
        assert_eq!(acc, [0.0, 0.0]);
        assert_eq!(
            a::mobility_kappa(&[0.1, 0.0], &[0.0, 0.0], &[0.2, 0.0], &acc, 0.755),
            1.0
        );
        // Huge velocities do not overflow into NaN.
        let acc = a::braking_deceleration(&[1e200, 0.0], &[3.15, 3.15]);
        assert!((acc[0] + 3.15).abs() < 1e-12 && acc[1] == 0.0);
    }

    #[test]
    fn acceleration_saturation_keeps_the_task_acceleration_4_7_4_10() {
        // Joint 2 already at its velocity limit may not accelerate further (4.9); the
        // compensation (4.8) holds it and keeps J q̈.
        let q = [0.3, 0.9, 1.6, 2.2];
        let qd = [0.1, 0.3, -0.1, 0.05];
        let (qdd, terms) = demo(&q, [0.3, -0.2], [0.0, 2.0, -1.0, 0.5]);
        assert!(qdd[1] > 0.0, "{qdd:?}");
        let (lower, upper) =
            a::acceleration_limits(&qd, &[-LIMIT; 4], &[LIMIT; 4], &[-5.0; 4], &[5.0; 4]);
        let (held, info) = a::saturate(&qdd, &terms.null, &lower, &upper);
        assert!(!info.scaled && held[1] <= 1e-12, "{held:?}");
        let (want, got) = (task_velocity(&q, &qdd), task_velocity(&q, &held));
        assert!((want[0] - got[0]).abs() < 1e-12 && (want[1] - got[1]).abs() < 1e-12);
    }

    #[test]
    fn braking_deceleration_is_the_largest_in_the_box_along_v_4_13() {
        // Along a diagonal both axes bind equally; along x only x does.
        let d = a::braking_deceleration(&[1.0, 1.0], &[3.15, 3.53]);
        assert!((d[0] + 3.15).abs() < 1e-12 && (d[1] + 3.15).abs() < 1e-12);
        let d = a::braking_deceleration(&[0.0, -2.0], &[3.15, 3.53]);
        assert!(d[0].abs() < 1e-15 && (d[1] - 3.53).abs() < 1e-12);
    }

    #[test]
    fn obstacle_repulsion_4_1() {
        let (d_soi, k_s) = (0.4, 0.1);
        let one = a::obstacle_velocity(&[[0.2, 0.0]], d_soi, k_s);
        // By hand: w = 1, K_s (0.4/0.2 − 1) = 0.1, away from the obstacle.
        assert!((one[0] + 0.1).abs() < 1e-15 && one[1] == 0.0);
        // The same point seen twice (two sonars) gives the same velocity as once.
        let twice = a::obstacle_velocity(&[[0.2, 0.0], [0.2, 0.0]], d_soi, k_s);
        assert!((twice[0] - one[0]).abs() < 1e-15 && (twice[1] - one[1]).abs() < 1e-15);
        // Nothing beyond d_soi contributes.
        let far = a::obstacle_velocity(&[[0.2, 0.0], [0.0, 0.5], [-0.41, 0.0]], d_soi, k_s);
        assert_eq!(far, one);
        assert_eq!(
            a::obstacle_velocity(&[[1.0, 1.0]; 24], d_soi, k_s),
            [0.0, 0.0]
        );
    }

    #[test]
    fn friction_compensation_5_2_1() {
        let f = a::Friction {
            kv: 0.5,
            ks: 0.2,
            kl: 0.3,
        };
        let out = a::friction_compensation(
            &[1.0, -1.0, 2.0, -2.0],
            &[2.0, -1.0, 0.0, 0.0],
            &[f; 4],
            1e-3,
        );
        // Moving: τ + k_v q̇ + k_s sign q̇; at rest: τ + k_l sign τ.
        assert_eq!(
            out,
            [1.0 + 1.0 + 0.2, -1.0 - 0.5 - 0.2, 2.0 + 0.3, -2.0 - 0.3]
        );
    }

    #[test]
    fn configuration_independent_impedance_3_2_2() {
        // ẍ_c − r̈ = M_m⁻¹ (D ė + K e), M_m⁻¹ = J_m H_m⁻¹ J_mᵀ, computed here independently.
        let z = a::Impedance {
            stiffness: [300.0, 500.0],
            damping: [20.0, 30.0],
        };
        let config = a::Config {
            impedance: Some(z),
            ..a::CONFIG
        };
        let controller = a::Combined::new(config, [0.0; 0]);
        let (q, qd) = ([0.3, 0.9, 1.6, 2.2], [0.1, -0.2, 0.3, 0.05]);
        let st = a::State::new(&q);
        let x = a::forward_kinematics(&q);
        let reference = a::Reference {
            r: [x[0] + 0.01, x[1] - 0.02],
            rd: [0.05, 0.0],
            rdd: [0.1, -0.1],
        };
        let (qdd, _) = controller.acceleration(&st, &qd, &reference, None);
        let (j, jdq) = (a::jacobian(&q), a::jacobian_dot_qd(&q, &qd));
        let xdd: [f64; 2] =
            core::array::from_fn(|r| (0..4).map(|k| j[r][k] * qdd[k]).sum::<f64>() + jdq[r]);
        let xd = task_velocity(&q, &qd);
        let e = [reference.r[0] - x[0], reference.r[1] - x[1]];
        let ed = [reference.rd[0] - xd[0], reference.rd[1] - xd[1]];
        let f = [
            z.damping[0] * ed[0] + z.stiffness[0] * e[0],
            z.damping[1] * ed[1] + z.stiffness[1] * e[1],
        ];
        // H_m⁻¹ J_mᵀ by solving H_m y = J_mᵀ column by column (LU, test-side).
        let h = a::h_m(&q);
        let mut lambda = [[0.0; 2]; 2];
        for c in 0..2 {
            let y = super::solve(h, core::array::from_fn(|k| j[c][k]));
            for r in 0..2 {
                lambda[r][c] = (0..4).map(|k| j[r][k] * y[k]).sum();
            }
        }
        for r in 0..2 {
            let expected = reference.rdd[r] + lambda[r][0] * f[0] + lambda[r][1] * f[1];
            assert!(
                (xdd[r] - expected).abs() < 1e-9,
                "ẍ[{r}] = {} vs {expected}",
                xdd[r]
            );
        }
    }
}

#[test]
fn friction_defaults_come_from_the_description() {
    // robots/scara_lift.toml gives joint q5 (arm joint 2) `friction = { kv = 0.05, ks = 0.1, kl = 0.15 }`.
    let f = scara_lift::FRICTION;
    assert_eq!((f[1].kv, f[1].ks, f[1].kl), (0.05, 0.1, 0.15));
    assert_eq!((f[0].kv, f[0].ks, f[0].kl), (0.0, 0.0, 0.0));
}

#[test]
fn a_tiny_arm_weight_falls_back_to_w_equals_h() {
    // k far below the platform–arm coupling bound makes W of (4.2) indefinite.
    let config = Config {
        weight: g::WeightLaw {
            a: 0.0,
            b: 1e-6,
            c: 0.0,
        },
        ..g::CONFIG
    };
    let q = [0.2, 0.1, 0.4, 0.7, 1.1, 1.9, 2.6];
    let x = g::forward_kinematics(&q);
    let reference = Reference {
        r: [x[0] + 0.02, x[1]],
        rd: [0.0; 2],
        rdd: [0.0; 2],
    };
    let controller = Combined::new(config, [0.0; P]);
    let state = State::new(&q);
    let (qdd, status) = controller.acceleration(&state, &[0.0; N], &reference, None);
    assert!(status.weight_clamped && status.k == 1.0);
    // The task is still tracked: J q̈ = ẍ_c = K_p e here (q̇ = 0).
    let j = g::jacobian(&q);
    for r in 0..2 {
        let xdd: f64 = (0..N).map(|k| j[r][k] * qdd[k]).sum();
        let expected = config.kp[r] * (reference.r[r] - x[r]);
        assert!(
            (xdd - expected).abs() < 1e-9 * expected.abs().max(1.0),
            "{xdd} vs {expected}"
        );
    }
}

#[test]
fn near_singular_damping_keeps_the_command_bounded() {
    // 1e-4 rad from straight with the dynamically consistent weight (only the arm moves the
    // task): flagged, and the command stays bounded.
    let config = Config {
        weighting: Weighting::DynamicallyConsistent,
        ..g::CONFIG
    };
    let q = [0.0, 0.0, 0.0, 0.5, 0.5 + 1e-4, 0.5, 0.5 - 1e-4];
    let x = g::forward_kinematics(&q);
    let reference = Reference {
        r: [x[0] + 0.01, x[1] + 0.01],
        rd: [0.0; 2],
        rdd: [0.0; 2],
    };
    let command = Combined::new(config, [0.0; P]).step(&q, &[0.0; N], &reference, None, 0.002);
    assert!(command.status.singular);
    assert!(
        command
            .acceleration
            .iter()
            .all(|a| a.is_finite() && a.abs() < 1e4),
        "{:?}",
        command.acceleration
    );
    assert!(
        command
            .arm_torque
            .iter()
            .all(|t| t.is_finite() && t.abs() < 1e3),
        "{:?}",
        command.arm_torque
    );
}

#[test]
fn null_dot_is_exact_for_the_dynamically_consistent_weight_too() {
    let config = Config {
        weighting: Weighting::DynamicallyConsistent,
        ..g::CONFIG
    };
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
            assert!((fd - terms.null_dot[r][c]).abs() < 1e-6, "Ṅ[{r}][{c}]");
        }
    }
}

#[test]
fn impedance_on_the_mobile_robot_3_2_2() {
    // ẍ_c − r̈ = M_m⁻¹ (D ė + K e) with M_m⁻¹ = J_m H_m⁻¹ J_mᵀ from the arm columns only.
    let z = g::Impedance {
        stiffness: [300.0, 500.0],
        damping: [20.0, 30.0],
    };
    let config = Config {
        impedance: Some(z),
        ..g::CONFIG
    };
    let (q, qd) = (
        [0.2, 0.1, 0.4, 0.7, 1.1, 1.9, 2.6],
        [0.1, 0.0, 0.2, -0.3, 0.1, 0.2, 0.0],
    );
    let st = State::new(&q);
    let x = g::forward_kinematics(&q);
    let reference = Reference {
        r: [x[0] + 0.01, x[1] - 0.02],
        rd: [0.05, 0.0],
        rdd: [0.1, -0.1],
    };
    let (qdd, _) = Combined::new(config, [0.0; P]).acceleration(&st, &qd, &reference, None);
    let (j, jdq) = (g::jacobian(&q), g::jacobian_dot_qd(&q, &qd));
    let xd: [f64; 2] = core::array::from_fn(|r| (0..N).map(|k| j[r][k] * qd[k]).sum());
    let xdd: [f64; 2] =
        core::array::from_fn(|r| (0..N).map(|k| j[r][k] * qdd[k]).sum::<f64>() + jdq[r]);
    let f: [f64; 2] = core::array::from_fn(|r| {
        z.damping[r] * (reference.rd[r] - xd[r]) + z.stiffness[r] * (reference.r[r] - x[r])
    });
    let hm = g::h_m(&q);
    let mut lambda = [[0.0; 2]; 2];
    for c in 0..2 {
        let y = solve(hm, core::array::from_fn(|k| j[c][P + k]));
        for r in 0..2 {
            lambda[r][c] = (0..M).map(|k| j[r][P + k] * y[k]).sum();
        }
    }
    for r in 0..2 {
        let expected = reference.rdd[r] + lambda[r][0] * f[0] + lambda[r][1] * f[1];
        assert!(
            (xdd[r] - expected).abs() < 1e-9,
            "ẍ[{r}] = {} vs {expected}",
            xdd[r]
        );
    }
}

#[test]
fn limits_and_obstacle_data_come_from_the_description() {
    // robots/xr4000_arm4.toml: x, y at 1.5 m/s and 3.150 m/s², φ at 3.530 s⁻², no arm limits.
    assert_eq!(g::VELOCITY_LIMITS[..2], [1.5, 1.5]);
    assert!(g::VELOCITY_LIMITS[2..].iter().all(|v| v.is_infinite()));
    assert_eq!(g::ACCELERATION_LIMITS[..3], [3.15, 3.15, 3.53]);
    assert_eq!((g::RATE, g::D_SOI, g::K_S), (500.0, 0.4, 0.1));
}

#[test]
fn the_model_carries_the_crates_limits() {
    // What the controller's safe hold checks against: the emitted constants, through the trait.
    use mmgen_runtime::Model;
    assert_eq!(<State as Model<N, P, M, 2>>::LOWER_LIMITS, g::LOWER_LIMITS);
    assert_eq!(<State as Model<N, P, M, 2>>::UPPER_LIMITS, g::UPPER_LIMITS);
    assert_eq!(
        <State as Model<N, P, M, 2>>::VELOCITY_LIMITS,
        g::VELOCITY_LIMITS
    );
    assert_eq!(
        <State as Model<N, P, M, 2>>::ACCELERATION_LIMITS,
        g::ACCELERATION_LIMITS
    );
    use ur5_ridgeback as u;
    type Ur5 = u::State;
    const NU: usize = u::N;
    assert_eq!(
        <Ur5 as Model<NU, { u::P }, { u::M }, { u::TASK }>>::LOWER_LIMITS,
        u::LOWER_LIMITS
    );
    assert_eq!(
        <Ur5 as Model<NU, { u::P }, { u::M }, { u::TASK }>>::UPPER_LIMITS,
        u::UPPER_LIMITS
    );
    assert_eq!(
        <Ur5 as Model<NU, { u::P }, { u::M }, { u::TASK }>>::VELOCITY_LIMITS,
        u::VELOCITY_LIMITS
    );
    // The UR5's elbow is limited to ±π, its other joints to ±2π; the base has no limits.
    assert!((u::UPPER_LIMITS[5] - core::f64::consts::PI).abs() < 1e-11);
    assert!(u::LOWER_LIMITS[..3].iter().all(|x| *x == f64::NEG_INFINITY));
}

/// The body-frame platform command against the platform's heading from the independent DH
/// kinematics: the platform link's x axis, measured from where it points at q = 0, turns by
/// ψ; a world-frame (ẋ, ẏ) is `Rz(−ψ) (ẋ, ẏ)` in the body frame, and the yaw rate is the same
/// in both. Then the controller's command carries it.
#[test]
fn the_body_frame_platform_command_turns_with_the_measured_yaw() {
    let robot = common::robot("xr4000_arm4");
    let params = common::rnea::Params::new(&robot);
    let heading = |q: &[f64]| {
        let r = params.link_rotation(q, g::P - 1);
        r[1][0].atan2(r[0][0])
    };
    let psi0 = heading(&[0.0; N]);
    let mut rng = common::Rng::new(0xb0d7);
    for _ in 0..200 {
        let q: [f64; N] = rng.vector(N, -3.0, 3.0).try_into().unwrap();
        let world: [f64; g::P] = rng.vector(g::P, -1.0, 1.0).try_into().unwrap();
        let psi = heading(&q) - psi0;
        let (s, c) = psi.sin_cos();
        let expected = [
            c * world[0] + s * world[1],
            -s * world[0] + c * world[1],
            world[2],
        ];
        for got in [
            g::platform_body_velocity(&q, &world),
            State::new(&q).platform_body_velocity(&world),
        ] {
            for i in 0..g::P {
                assert!(
                    (got[i] - expected[i]).abs() < 1e-12,
                    "{got:?} vs {expected:?}"
                );
            }
        }
    }
    let q = [0.3, -0.2, 0.8, 0.7, 1.1, 1.9, 2.6];
    let mut controller = Combined::new(g::CONFIG, [0.1, -0.2, 0.05]);
    let command = controller.step(&q, &[0.0; N], &Reference::at(g::task_pose(&q)), None, 0.002);
    assert_eq!(
        command.platform_velocity_body,
        g::platform_body_velocity(&q, &command.platform_velocity)
    );
}
