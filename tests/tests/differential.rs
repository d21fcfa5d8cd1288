//! Differential-drive platforms ([`mmgen_runtime::Differential`]): the model and the controller
//! in the quasi-velocities `u = (v, ω, v⊥ = 0, q̇_m)`, on the UR5 of
//! `robots/ur5_differential.toml` (its platform frame at the wheel axle) and of
//! `tests/descriptions/valid/ur5_differential_offset.toml` (the axle 0.25 m behind the frame,
//! expanded here by `mobile_manipulator!`).
//!
//! The expected values come from the tests' own Newton–Euler of the UR5's URDF
//! (`common::urdf_model`, in the joint coordinates x, y, yaw, q_m) driven by unicycle motion
//! worked out by hand below ([`unicycle`]), never from the velocity map under test: the arm
//! rows (rel 1e-10) at random states and along a path whose x, y, θ are integrated from v, ω;
//! the full rows in u (`T̄ᵀ τ`, by hand); `J_u`, `(J T)˙ u` and the rates of `H_u` and `J_u`
//! against finite differences of the independent model; the controller's commanded
//! acceleration against the task acceleration it must give; and the closed loop on an ideal
//! plant against the closed-form solution of `ë + K_d ė + K_p e = 0`.

#![allow(clippy::needless_range_loop)]

mod common;

use common::Rng;
use common::urdf_model::UrdfModel;
use common::urdf_robots::{UR5, exact_quarter_turns, ur5_differential_model};
use mmgen_runtime::{Combined, Config, Differential, DifferentialDrive, Model, Reference};

mmgen_runtime::mobile_manipulator!(
    path = "descriptions/valid/ur5_differential_offset.toml",
    mod = offset
);

const N: usize = 9;
const P: usize = 3;
const M: usize = 6;

/// The comparisons with the independent Newton–Euler: `‖got − expected‖ ≤ REL ‖expected‖`.
const REL: f64 = 1e-10;

/// The axle's midpoint A rolls along the heading `e = (cos θ, sin θ)` at v while the base turns
/// at ω; the platform frame's origin is `O = A − x_a e`. With `e⊥ = (−sin θ, cos θ)`,
/// `ė = ω e⊥` and `ė⊥ = −ω e`:
///
/// ```text
/// Ȯ = v e − x_a ω e⊥,
/// Ö = v̇ e + v ω e⊥ − x_a ω̇ e⊥ + x_a ω² e.
/// ```
///
/// Returns the platform's joint velocities and accelerations `((Ȯ, ω), (Ö, ω̇))`.
fn unicycle(theta: f64, x_a: f64, nu: [f64; 2], nud: [f64; 2]) -> ([f64; 3], [f64; 3]) {
    let (e, ep) = ([theta.cos(), theta.sin()], [-theta.sin(), theta.cos()]);
    let ([v, w], [vd, wd]) = (nu, nud);
    let vel = [0, 1].map(|i| v * e[i] - x_a * w * ep[i]);
    let acc = [0, 1].map(|i| vd * e[i] + v * w * ep[i] - x_a * wd * ep[i] + x_a * w * w * e[i]);
    ([vel[0], vel[1], w], [acc[0], acc[1], wd])
}

/// `(q̇, q̈)` in the joint coordinates of the quasi-velocities `u` and their rates `ud`.
fn joint_motion(q: &[f64; N], x_a: f64, u: &[f64; N], ud: &[f64; N]) -> ([f64; N], [f64; N]) {
    let (vel, acc) = unicycle(q[2], x_a, [u[0], u[1]], [ud[0], ud[1]]);
    let (mut qd, mut qdd) = (*u, *ud);
    qd[..P].copy_from_slice(&vel);
    qdd[..P].copy_from_slice(&acc);
    (qd, qdd)
}

/// The generalised forces in u of forces `tau` in the joint coordinates, by the power balance
/// `f_u · u = τ · q̇` for every u: `f_v = e · F`, `f_ω = −x_a e⊥ · F + τ_θ` (F = (τ_x, τ_y)),
/// the slot's 0, the arm's unchanged.
fn in_u(theta: f64, x_a: f64, tau: &[f64]) -> Vec<f64> {
    let (e, ep) = ([theta.cos(), theta.sin()], [-theta.sin(), theta.cos()]);
    let mut f = tau.to_vec();
    f[0] = e[0] * tau[0] + e[1] * tau[1];
    f[1] = -x_a * (ep[0] * tau[0] + ep[1] * tau[1]) + tau[2];
    f[2] = 0.0;
    f
}

fn norm(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// `‖got − expected‖ ≤ rel ‖expected‖`, returning the relative error.
fn check(got: &[f64], expected: &[f64], rel: f64, what: &str) -> f64 {
    let diff: Vec<f64> = got.iter().zip(expected).map(|(a, b)| a - b).collect();
    let error = norm(&diff) / norm(expected);
    assert!(
        error <= rel,
        "{what}: ‖Δ‖/‖expected‖ = {error:e} (allowed {rel:e}): got {got:?}, expected {expected:?}"
    );
    error
}

/// A random state: x, y in [−3, 3] m, θ and the arm's angles in [−π, π]; `u` with (v, ω) in
/// [−1, 1] and the arm's rates in [−2, 2], the slot 0; `ud` in [−4, 4], the slot 0.
fn random_state(rng: &mut Rng) -> ([f64; N], [f64; N], [f64; N]) {
    let pi = std::f64::consts::PI;
    let mut q = [0.0; N];
    let (mut u, mut ud) = ([0.0; N], [0.0; N]);
    for i in 0..N {
        q[i] = if i < 2 {
            rng.uniform(-3.0, 3.0)
        } else {
            rng.uniform(-pi, pi)
        };
        u[i] = if i < 2 {
            rng.uniform(-1.0, 1.0)
        } else {
            rng.uniform(-2.0, 2.0)
        };
        ud[i] = rng.uniform(-4.0, 4.0);
    }
    (u[2], ud[2]) = (0.0, 0.0);
    (q, u, ud)
}

/// The independent model of both robots (their joint-space models are the same).
fn independent() -> UrdfModel {
    ur5_differential_model(&exact_quarter_turns(UR5))
}

/// The arm rows in u against the Newton–Euler at the unicycle's joint motion, and the full
/// rows `H_u u̇ + c_u + g_u` against its forces taken into u.
fn rows_match<S: DifferentialDrive<N, P, M, T>, const T: usize>(
    x_a: f64,
    q: &[f64; N],
    u: &[f64; N],
    ud: &[f64; N],
) -> f64 {
    let ne = independent();
    let model = Differential::<S>::new(q);
    let (qd, qdd) = joint_motion(q, x_a, u, ud);
    let tau = ne.inverse_dynamics(q, &qd, &qdd);
    let worst = check(&model.arm_torque(u, ud), &tau[P..], REL, "arm rows in u");
    let h = model.mass_matrix();
    let (c, g) = (model.coriolis_qd(u), model.gravity());
    let full: Vec<f64> = (0..N)
        .map(|r| (0..N).map(|k| h[r][k] * ud[k]).sum::<f64>() + c[r] + g[r])
        .collect();
    worst.max(check(&full, &in_u(q[2], x_a, &tau), REL, "full rows in u"))
}

fn rows_at_random_states<S: DifferentialDrive<N, P, M, T>, const T: usize>(x_a: f64) -> f64 {
    assert_eq!(S::DRIVE.axle, x_a, "the description's axle");
    let mut rng = Rng::new(18);
    let mut worst: f64 = 0.0;
    for _ in 0..300 {
        let (q, u, ud) = random_state(&mut rng);
        worst = worst.max(rows_match::<S, T>(x_a, &q, &u, &ud));
    }
    worst
}

#[test]
fn the_arm_rows_in_u_are_the_newton_euler_under_unicycle_motion() {
    let a = rows_at_random_states::<ur5_differential::State, 6>(0.0);
    let b = rows_at_random_states::<offset::State, 3>(-0.25);
    println!("worst relative error, axle at the frame {a:e}, 0.25 m behind it {b:e}");
}

/// x, y and θ integrated from v and ω (RK4 on the axle point and the heading), the arm moving
/// too; at every sample the rows are compared as above.
fn rows_along_an_integrated_path<S: DifferentialDrive<N, P, M, T>, const T: usize>(x_a: f64) {
    let nu = |t: f64| [0.6 + 0.3 * (1.7 * t).sin(), 0.9 * (1.3 * t).cos()];
    let nud = |t: f64| [0.51 * (1.7 * t).cos(), -1.17 * (1.3 * t).sin()];
    // The axle point A and θ: Ȧ = v (cos θ, sin θ), θ̇ = ω.
    let f = |t: f64, s: [f64; 3]| {
        let [v, w] = nu(t);
        [v * s[2].cos(), v * s[2].sin(), w]
    };
    let (mut s, dt): ([f64; 3], f64) = ([0.4, -0.3, 0.2], 1e-3);
    let arm = |t: f64| -> [f64; M] { core::array::from_fn(|i| 0.5 * (t + i as f64).sin() - 0.2) };
    let arm_d = |t: f64| -> [f64; M] { core::array::from_fn(|i| 0.5 * (t + i as f64).cos()) };
    let arm_dd = |t: f64| -> [f64; M] { core::array::from_fn(|i| -0.5 * (t + i as f64).sin()) };
    for step in 0..=2000 {
        let t = step as f64 * dt;
        if step % 250 == 0 {
            let mut q = [0.0; N];
            // The frame's origin O = A − x_a e.
            q[0] = s[0] - x_a * s[2].cos();
            q[1] = s[1] - x_a * s[2].sin();
            q[2] = s[2];
            q[P..].copy_from_slice(&arm(t));
            let (mut u, mut ud) = ([0.0; N], [0.0; N]);
            u[..2].copy_from_slice(&nu(t));
            ud[..2].copy_from_slice(&nud(t));
            u[P..].copy_from_slice(&arm_d(t));
            ud[P..].copy_from_slice(&arm_dd(t));
            rows_match::<S, T>(x_a, &q, &u, &ud);
        }
        let k1 = f(t, s);
        let k2 = f(
            t + dt / 2.0,
            core::array::from_fn(|i| s[i] + dt / 2.0 * k1[i]),
        );
        let k3 = f(
            t + dt / 2.0,
            core::array::from_fn(|i| s[i] + dt / 2.0 * k2[i]),
        );
        let k4 = f(t + dt, core::array::from_fn(|i| s[i] + dt * k3[i]));
        s = core::array::from_fn(|i| s[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    // The path went somewhere: about 1.2 m and a turn.
    assert!(s[0].hypot(s[1]) > 0.5, "{s:?}");
}

#[test]
fn the_rows_hold_along_a_path_integrated_from_v_and_omega() {
    rows_along_an_integrated_path::<ur5_differential::State, 6>(0.0);
    rows_along_an_integrated_path::<offset::State, 3>(-0.25);
}

/// The independent tool point and rotation along the motion `q + q̇ t + ½ q̈ t²`: the
/// point's first and second derivatives and the angular velocity `ω = vee(Ṙ Rᵀ)` at t = 0, by
/// central differences, Richardson-extrapolated (errors of order h⁴, about 10⁻¹⁰ here).
fn tool_rates(
    ne: &UrdfModel,
    q: &[f64; N],
    qd: &[f64; N],
    qdd: &[f64; N],
) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let path = |t: f64| -> Vec<f64> {
        (0..N)
            .map(|i| q[i] + qd[i] * t + 0.5 * qdd[i] * t * t)
            .collect()
    };
    let at = |t: f64| ne.tool_point(&path(t));
    let z = at(0.0);
    let central = |h: f64| -> ([f64; 3], [f64; 3], [[f64; 3]; 3]) {
        let (p, m) = (at(h), at(-h));
        let (rp, rm) = (ne.tool_rotation(&path(h)), ne.tool_rotation(&path(-h)));
        (
            core::array::from_fn(|i| (p[i] - m[i]) / (2.0 * h)),
            core::array::from_fn(|i| (p[i] - 2.0 * z[i] + m[i]) / (h * h)),
            core::array::from_fn(|r| core::array::from_fn(|c| (rp[r][c] - rm[r][c]) / (2.0 * h))),
        )
    };
    let ((d1, s1, r1), (d2, s2, r2)) = (central(2e-3), central(1e-3));
    let rich = |a: f64, b: f64| (4.0 * b - a) / 3.0;
    let r_dot: [[f64; 3]; 3] =
        core::array::from_fn(|r| core::array::from_fn(|c| rich(r1[r][c], r2[r][c])));
    let r0 = ne.tool_rotation(&path(0.0));
    // Ṙ Rᵀ = [ω]×.
    let w = |r: usize, c: usize| (0..3).map(|k| r_dot[r][k] * r0[c][k]).sum::<f64>();
    (
        core::array::from_fn(|i| rich(d1[i], d2[i])),
        core::array::from_fn(|i| rich(s1[i], s2[i])),
        [w(2, 1), w(0, 2), w(1, 0)],
    )
}

/// `J_u u` against the independent point's velocity (and, for a pose task, its angular
/// velocity); `J_u u̇ + (J T)˙ u` against the point's acceleration, and in every row against
/// the time derivative of `J_u u` along the motion (its consistency with `J_u`); the rates of
/// `J_u` and `H_u` against central differences along `q̇ = T u`; the map against its inverse.
fn task_rates<S: DifferentialDrive<N, P, M, T>, const T: usize>(x_a: f64) {
    let ne = independent();
    let mut rng = Rng::new(7);
    for _ in 0..50 {
        let (q, u, ud) = random_state(&mut rng);
        let model = Differential::<S>::new(&q);
        let (qd, qdd) = joint_motion(&q, x_a, &u, &ud);
        let (xd, xdd, omega) = tool_rates(&ne, &q, &qd, &qdd);
        let j = model.jacobian();
        let ju: [f64; T] = core::array::from_fn(|r| (0..N).map(|k| j[r][k] * u[k]).sum());
        check(&ju[..3], &xd, 1e-8, "J_u u, the point's rows");
        if T == 6 {
            check(&ju[3..], &omega, 1e-8, "J_u u, the angular rows");
        }
        let jd = model.jacobian_dot_qd(&u);
        let acc: [f64; T] =
            core::array::from_fn(|r| (0..N).map(|k| j[r][k] * ud[k]).sum::<f64>() + jd[r]);
        check(&acc[..3], &xdd, 1e-8, "J_u u̇ + (J T)˙ u, the point's rows");
        // d/dt (J_u u) along the motion, u moving with u̇: every row.
        let h = 1e-5;
        let moved = |s: f64| -> Vec<f64> {
            let qs: [f64; N] = core::array::from_fn(|i| q[i] + s * qd[i] + 0.5 * s * s * qdd[i]);
            let us: [f64; N] = core::array::from_fn(|i| u[i] + s * ud[i]);
            let js = Differential::<S>::new(&qs).jacobian();
            (0..T)
                .map(|r| (0..N).map(|k| js[r][k] * us[k]).sum())
                .collect()
        };
        let (vp, vm) = (moved(h), moved(-h));
        let fd: Vec<f64> = (0..T).map(|r| (vp[r] - vm[r]) / (2.0 * h)).collect();
        check(&acc, &fd, 1e-7, "J_u u̇ + (J T)˙ u = d/dt (J_u u)");
        // The slot's column is zero: a sideways axle speed moves nothing.
        assert!(j.iter().all(|row| row[2] == 0.0));
        // The rates of J_u and H_u: d/dt along q̇ = T u, by central differences.
        let h = 1e-6;
        let shifted = |s: f64| -> [f64; N] { core::array::from_fn(|i| q[i] + s * qd[i]) };
        let (plus, minus) = (
            Differential::<S>::new(&shifted(h)),
            Differential::<S>::new(&shifted(-h)),
        );
        let (jp, jm) = (plus.jacobian(), minus.jacobian());
        let j_dot = model.jacobian_dot(&u);
        let (hp, hm) = (plus.mass_matrix(), minus.mass_matrix());
        let h_dot = model.mass_matrix_dot(&u);
        for r in 0..T {
            let fd: Vec<f64> = (0..N).map(|c| (jp[r][c] - jm[r][c]) / (2.0 * h)).collect();
            check(&j_dot[r], &fd, 1e-6, "(J T)˙ row");
        }
        for r in (0..N).filter(|&r| r != 2) {
            let fd: Vec<f64> = (0..N).map(|c| (hp[r][c] - hm[r][c]) / (2.0 * h)).collect();
            check(&h_dot[r], &fd, 1e-6, "H_u˙ row");
        }
        // The map and its inverse: u = S⁺ q̇_p of q̇ = T u.
        let back = model.quasi_velocity(&model.joint_velocity(&u));
        check(&back, &u, 1e-14, "quasi_velocity ∘ joint_velocity");
    }
}

#[test]
fn the_task_rates_in_u_agree_with_the_independent_kinematics() {
    task_rates::<ur5_differential::State, 6>(0.0);
    task_rates::<offset::State, 3>(-0.25);
}

/// The controller's commanded u̇ at random states and references (a pose near the current one,
/// random velocities and accelerations): `J_u u̇ + (J T)˙ u = ẍ_c` with
/// `ẍ_c = r̈ + K_d (ṙ − J_u u) + K_p (r ⊖ x)` (3.3) in every row, to rounding with the model's
/// own pieces, and in the point's rows to the finite differences' accuracy with the independent
/// kinematics; the slot's acceleration exactly 0.
///
/// `point_of` is the task pose's point: a position task's pose, a pose task's position.
fn commanded_acceleration<S: DifferentialDrive<N, P, M, T>, const T: usize>(
    x_a: f64,
    config: Config<N, T>,
    point_of: fn(&S::Pose) -> [f64; 3],
) -> usize {
    let ne = independent();
    let controller = Combined::<Differential<S>, N, P, M, T>::new(config, [0.0; 2]);
    let mut rng = Rng::new(33);
    let mut checked = 0;
    for _ in 0..200 {
        let (q, u, _) = random_state(&mut rng);
        let near: [f64; N] = core::array::from_fn(|i| q[i] + rng.uniform(-0.03, 0.03));
        let reference = Reference {
            r: Differential::<S>::new(&near).pose(),
            rd: core::array::from_fn(|_| rng.uniform(-0.3, 0.3)),
            rdd: core::array::from_fn(|_| rng.uniform(-1.0, 1.0)),
        };
        let model = Differential::<S>::new(&q);
        let (ud, status) = controller.acceleration(&model, &u, &reference, None);
        if status.singular {
            continue;
        }
        checked += 1;
        assert_eq!(ud[2], 0.0, "the slot's acceleration");
        // With the model's own pieces, to rounding.
        let (j, jd, pose) = (model.jacobian(), model.jacobian_dot_qd(&u), model.pose());
        let e = Differential::<S>::task_error(&reference.r, &pose);
        let mut got = [0.0; T];
        let mut wanted = [0.0; T];
        for r in 0..T {
            let xd_r: f64 = (0..N).map(|k| j[r][k] * u[k]).sum();
            got[r] = (0..N).map(|k| j[r][k] * ud[k]).sum::<f64>() + jd[r];
            wanted[r] =
                reference.rdd[r] + config.kd[r] * (reference.rd[r] - xd_r) + config.kp[r] * e[r];
        }
        check(&got, &wanted, 1e-10, "J_u u̇ + (J T)˙ u = ẍ_c");
        // The point's rows with the independent kinematics.
        let (qd, qdd) = joint_motion(&q, x_a, &u, &ud);
        let (xd, xdd, _) = tool_rates(&ne, &q, &qd, &qdd);
        let x = ne.tool_point(&q);
        let independent: [f64; 3] = core::array::from_fn(|i| {
            reference.rdd[i]
                + config.kd[i] * (reference.rd[i] - xd[i])
                + config.kp[i] * (point_of(&reference.r)[i] - x[i])
        });
        // 1e-7: ẍ_c carries K_d times the differences' error in ẋ, and u̇ reaches 10² here.
        check(
            &xdd,
            &independent,
            1e-7,
            "the commanded acceleration of the point (independent)",
        );
    }
    checked
}

#[test]
fn the_commanded_acceleration_realises_the_task_acceleration() {
    let a =
        commanded_acceleration::<ur5_differential::State, 6>(0.0, ur5_differential::CONFIG, |p| {
            p.position
        });
    let b = commanded_acceleration::<offset::State, 3>(-0.25, offset::CONFIG, |p| *p);
    assert!(a > 150 && b > 150, "non-singular states checked: {a}, {b}");
}

/// The ideal plant: the platform and the arm realise the commanded u̇ exactly; the state
/// (q, u) integrates q̇ by the hand unicycle. The point's error (measured on the independent
/// kinematics) must follow ë + K_d ė + K_p e = 0 (with K_p = 400, K_d = 40 a double root at
/// −20/s, e(t) = e₀ (1 + 20 t) e^{−20 t} from rest), and a pose task's orientation error must
/// vanish with it.
fn closed_loop<S: DifferentialDrive<N, P, M, T>, const T: usize>(
    x_a: f64,
    config: Config<N, T>,
) -> f64 {
    assert_eq!((config.kp, config.kd), ([400.0; T], [40.0; T]));
    let ne = independent();
    let controller = Combined::<Differential<S>, N, P, M, T>::new(config, [0.0; 2]);
    let mut q = [0.3, -0.2, 0.4, 0.1, -1.4, 1.5, -1.6, -1.5, 0.2];
    // The target: the pose 0.02 rad away in every arm joint.
    let target: [f64; N] = core::array::from_fn(|i| q[i] + if i >= P { 0.02 } else { 0.0 });
    let reference = Reference::at(Differential::<S>::new(&target).pose());
    let x0 = ne.tool_point(&q);
    let goal = ne.tool_point(&target);
    let e0: [f64; 3] = core::array::from_fn(|i| goal[i] - x0[i]);
    let rotation_error = |q: &[f64; N]| {
        norm(
            &Differential::<S>::task_error(&reference.r, &Differential::<S>::new(q).pose())
                [3.min(T)..],
        )
    };
    let start = rotation_error(&q);
    let mut u = [0.0; N];
    let derivative = |q: &[f64; N], u: &[f64; N]| {
        let model = Differential::<S>::new(q);
        let (ud, _) = controller.acceleration(&model, u, &reference, None);
        let (qd, _) = joint_motion(q, x_a, u, &ud);
        (qd, ud)
    };
    let dt = 5e-4;
    let mut worst: f64 = 0.0;
    for step in 1..=1000 {
        // RK4 on (q, u).
        let (q1, u1) = derivative(&q, &u);
        let at = |s: f64, dq: &[f64; N], du: &[f64; N]| -> ([f64; N], [f64; N]) {
            (
                core::array::from_fn(|i| q[i] + s * dq[i]),
                core::array::from_fn(|i| u[i] + s * du[i]),
            )
        };
        let (qa, ua) = at(dt / 2.0, &q1, &u1);
        let (q2, u2) = derivative(&qa, &ua);
        let (qb, ub) = at(dt / 2.0, &q2, &u2);
        let (q3, u3) = derivative(&qb, &ub);
        let (qc, uc) = at(dt, &q3, &u3);
        let (q4, u4) = derivative(&qc, &uc);
        q = core::array::from_fn(|i| q[i] + dt / 6.0 * (q1[i] + 2.0 * q2[i] + 2.0 * q3[i] + q4[i]));
        u = core::array::from_fn(|i| u[i] + dt / 6.0 * (u1[i] + 2.0 * u2[i] + 2.0 * u3[i] + u4[i]));
        let t = step as f64 * dt;
        let x = ne.tool_point(&q);
        for i in 0..3 {
            let expected = e0[i] * (1.0 + 20.0 * t) * (-20.0 * t).exp();
            worst = worst.max((goal[i] - x[i] - expected).abs());
        }
    }
    assert_eq!(u[2], 0.0, "the slot never moves");
    // At 0.5 s about 4.9·10⁻⁴ of e₀ is left: the loop converged as (3.11) says.
    assert!(norm(&e0) > 0.01, "{e0:?}");
    assert!(
        worst < 1e-8,
        "plant and ë + K_d ė + K_p e = 0 differ by {worst:e}"
    );
    if T == 6 {
        let end = rotation_error(&q);
        assert!(
            start > 0.01 && end < 1e-3 * start,
            "orientation error {start} → {end}"
        );
    }
    worst
}

#[test]
fn the_closed_loop_on_an_ideal_plant_follows_3_11() {
    let a = closed_loop::<ur5_differential::State, 6>(0.0, ur5_differential::CONFIG);
    let b = closed_loop::<offset::State, 3>(-0.25, offset::CONFIG);
    println!("largest deviation from (3.11): {a:e}, {b:e} m");
}

/// The model in u derived by the symbolic engine (`mmgen::VelocityMap`: the substitution
/// `q̇ = T u`, `q̈ = T u̇ + Ṫ u` and the time derivative through T) from the exact Lagrange model:
/// `(J T)˙ u` two ways, exactly — as the time derivative of `J_u u` along `q̇ = T u`, and as
/// `J̇ q̇ + J Ṫ u` substituted, the formula the runtime composes — and the runtime's
/// `Differential` against the symbolic `J_u`, `(J T)˙ u` and arm rows in u, evaluated at random
/// states (1e-12).
fn symbolic_model_in_u<S: DifferentialDrive<N, P, M, T>, const T: usize>(name: &str) {
    use mmgen::codegen::Derived;
    use mmgen::codegen::functions::functions;
    use mmgen::{Expr, InU, Point, Var};
    let robot = common::robot(name);
    let map = robot.velocity_map().expect("a differential drive");
    let derived = Derived::new(&robot);
    let task = &derived.task;
    let j_u = map.right(&task.jacobian);
    let var = |v: Var| Expr::var(v).unwrap();
    let mut rate_u = Vec::new();
    for r in 0..T {
        let velocity: Expr = (0..N).map(|k| &j_u[r][k] * &var(Var::Qd(k))).sum();
        let rate = map.time_derivative(&InU(velocity)).unwrap().0;
        let along_ud: Expr = (0..N).map(|k| &j_u[r][k] * &var(Var::Qdd(k))).sum();
        let by_rate = &rate + &(-&along_ud);
        let drift: Expr = (0..N).map(|k| &task.jacobian[r][k] * &map.drift()[k]).sum();
        let by_formula = &map.substitute(&task.jacobian_dot_qd[r]).0 + &drift;
        assert_eq!(by_rate, by_formula, "row {r}: (J T)˙ u two ways");
        rate_u.push(by_formula);
    }
    let fns = functions(&robot, &derived);
    let arm_torque = fns.iter().find(|f| f.name() == "arm_torque").unwrap();
    let arm_u: Vec<Expr> = arm_torque
        .outputs
        .iter()
        .map(|e| map.substitute(e).0)
        .collect();
    let angles = robot.constant_angle_values();
    let mut rng = Rng::new(5);
    for _ in 0..100 {
        let (q, u, ud) = random_state(&mut rng);
        let point = Point {
            angles: &angles,
            q: &q,
            qd: &u,
            qdd: &ud,
        };
        let model = Differential::<S>::new(&q);
        let j = model.jacobian();
        for r in 0..T {
            let symbolic: Vec<f64> = j_u[r].iter().map(|e| e.eval(&point)).collect();
            check(&j[r], &symbolic, 1e-12, "J_u, runtime against symbolic");
        }
        let symbolic: Vec<f64> = rate_u.iter().map(|e| e.eval(&point)).collect();
        check(
            &model.jacobian_dot_qd(&u),
            &symbolic,
            1e-12,
            "(J T)˙ u, runtime against symbolic",
        );
        let symbolic: Vec<f64> = arm_u.iter().map(|e| e.eval(&point)).collect();
        check(
            &model.arm_torque(&u, &ud),
            &symbolic,
            1e-12,
            "arm rows in u, runtime against symbolic",
        );
    }
}

#[test]
fn the_engine_s_model_in_u_is_the_runtime_s() {
    symbolic_model_in_u::<ur5_differential::State, 6>("ur5_differential");
    symbolic_model_in_u::<offset::State, 3>("ur5_differential_offset");
}

/// `Combined::step` on the differential model with every limit kept, on the ideal plant (the
/// drive at its commanded (v, ω), the arm at its commanded acceleration), towards a pose 1 m
/// ahead, 0.5 m to the side and 0.2 rad off in every arm joint: the drive's limits bind, and
/// every command keeps |v|, |ω| within their limits and changes them by at most their
/// acceleration limits times dt; the slot's acceleration is 0; the arm torques are the
/// Newton–Euler's at the commanded motion (3.8) whenever no torque was clamped. Then a NaN
/// measurement latches the safe hold, which brakes (v, ω) at their acceleration limits.
fn step_keeps_the_drive_s_limits<S: DifferentialDrive<N, P, M, T>, const T: usize>(
    x_a: f64,
    config: Config<N, T>,
) {
    let drive = S::DRIVE;
    let ne = independent();
    let mut controller = Combined::<Differential<S>, N, P, M, T>::new(config, [0.0; 2]);
    let mut q = [0.3, -0.2, 0.4, 0.1, -1.4, 1.5, -1.6, -1.5, 0.2];
    let target: [f64; N] =
        core::array::from_fn(|i| q[i] + [1.0, 0.5, 0.0][i.min(2)] + if i >= P { 0.2 } else { 0.0 });
    let reference = Reference::at(Differential::<S>::new(&target).pose());
    let mut u = [0.0; N];
    let dt = 0.002;
    let (mut previous, mut bound, mut torques_checked) = ([0.0; 2], false, 0);
    for _ in 0..500 {
        let command = controller.step(&q, &u, &reference, None, dt);
        assert_eq!(command.status.fault, None);
        let nu = command.platform_velocity;
        for i in 0..2 {
            assert!(nu[i].abs() <= drive.velocity[i] * (1.0 + 1e-9), "{nu:?}");
            assert!(
                (nu[i] - previous[i]).abs() <= drive.acceleration[i] * dt * (1.0 + 1e-9),
                "{nu:?} after {previous:?}"
            );
            bound |= command.status.limits.joints[i].is_some();
        }
        assert_eq!(command.acceleration[2], 0.0, "the slot");
        if !command.status.limits.clamped {
            // (3.8) at the commanded motion: the drive's (v̇, ω̇) and the arm's q̈_m.
            let (qd, qdd) = joint_motion(&q, x_a, &u, &command.acceleration);
            let tau = ne.inverse_dynamics(&q, &qd, &qdd);
            check(
                &command.arm_torque,
                &tau[P..],
                1e-10,
                "the step's arm torques (3.8)",
            );
            torques_checked += 1;
        }
        // The ideal plant over the period.
        let (qd, _) = joint_motion(&q, x_a, &u, &command.acceleration);
        for i in 0..N {
            q[i] += dt * qd[i];
        }
        for i in P..N {
            u[i] += dt * command.acceleration[i];
        }
        u[..2].copy_from_slice(&nu);
        previous = nu;
    }
    assert!(
        bound,
        "the drive's limits never bound: the test would not test them"
    );
    assert!(torques_checked > 400, "{torques_checked}");
    assert!(previous[0].abs() > 0.1, "the drive moved: {previous:?}");
    // The hold: (v, ω) braked towards 0 at the acceleration limits, the arm's accelerations 0.
    let mut bad = q;
    bad[4] = f64::NAN;
    for _ in 0..5 {
        let command = controller.step(&bad, &u, &reference, None, dt);
        assert!(command.status.fault.is_some());
        for i in 0..2 {
            let braked = previous[i].abs() - drive.acceleration[i] * dt;
            let want = previous[i].signum() * braked.max(0.0);
            assert!(
                (command.platform_velocity[i] - want).abs() < 1e-12,
                "{:?}",
                command.platform_velocity
            );
        }
        assert_eq!(command.acceleration, [0.0; N]);
        previous = command.platform_velocity;
    }
}

#[test]
fn the_step_keeps_the_drive_s_limits_and_its_torques_are_3_8() {
    step_keeps_the_drive_s_limits::<ur5_differential::State, 6>(0.0, ur5_differential::CONFIG);
    step_keeps_the_drive_s_limits::<offset::State, 3>(-0.25, offset::CONFIG);
}
