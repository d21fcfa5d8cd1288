//! The emitted combined controllers' safe hold in closed loop: the thesis robot `xr4000_arm4`
//! (a horizontal arm: no gravity torque, its platform braking at a_sat of (2.1)) and the URDF
//! robot `ur5_ridgeback` (a spatial arm under gravity, a platform without acceleration limits).
//!
//! The plant is ideal, as in the runtime's `closed_loop_error_follows_3_11`: over each control
//! period the platform moves at a constant acceleration from its velocity to the commanded
//! velocity reference (so it realises the commanded q̈_pc exactly while the controller tracks,
//! and the hold's braking while it holds), and the arm is integrated (RK4) through the full
//! model `H22 q̈_m = τ_m − H21 q̈_p − (C q̇)_m − g_m` with the controller's torques held over
//! the period. The controller tracks a tip moving at constant velocity; then one measurement
//! has a NaN, and every later measurement is the plant's exact, valid state.
//!
//! What the hold promises, from the derivation in `mmgen_runtime::Hold` rather than from its
//! code: with `D = k_d H_m`, the arm moving at `q̇_m` and the platform at `q̇_p` when the hold
//! begins come to rest at `Δq_m ≈ (q̇_m + H_m⁻¹ H_pm q̇_p) / k_d` from the last valid posture
//! (to first order: constant inertia, Coriolis terms and the change of gravity neglected).

#![allow(clippy::needless_range_loop)]

/// `A x = b` by nalgebra's LU (row-major `A`).
fn solve<const K: usize>(a: [[f64; K]; K], b: [f64; K]) -> [f64; K]
where
    nalgebra::Const<K>: nalgebra::DimMin<nalgebra::Const<K>, Output = nalgebra::Const<K>>,
{
    let a = nalgebra::SMatrix::<f64, K, K>::from_fn(|r, c| a[r][c]);
    let b = nalgebra::SVector::<f64, K>::from(b);
    nalgebra::LU::new(a)
        .solve::<nalgebra::Const<K>, nalgebra::Const<1>, _>(&b)
        .expect("H22 is positive definite")
        .into()
}

/// The damping gain of `mmgen_runtime::Hold::DEFAULT` as documented: 20 /s.
const K_D: f64 = 20.0;

/// One robot's closed loop: the trace of plant states and commands, and the tests' checks.
/// A task pose whose tool point moves at a constant velocity, the orientation held.
trait Moving: Copy {
    fn moved(&self, velocity: &[f64], t: f64) -> Self;
}

impl<const K: usize> Moving for [f64; K] {
    fn moved(&self, velocity: &[f64], t: f64) -> Self {
        core::array::from_fn(|i| self[i] + velocity[i] * t)
    }
}

impl Moving for mmgen_runtime::Pose {
    fn moved(&self, velocity: &[f64], t: f64) -> Self {
        Self {
            position: self.position.moved(velocity, t),
            ..*self
        }
    }
}

macro_rules! closed_loop {
    ($module:ident, $robot:ident) => {
        mod $module {
            use super::{K_D, solve};
            use ::$robot as g;

            pub const N: usize = g::N;
            pub const P: usize = g::P;
            pub const M: usize = g::M;
            pub const T: usize = g::TASK;
            pub const DT: f64 = 1.0 / g::RATE;

            /// Every control step: the plant state it measured (before any corruption), and the
            /// command it gave.
            pub struct Trace {
                pub q: Vec<[f64; N]>,
                pub qd: Vec<[f64; N]>,
                pub commands: Vec<g::Command>,
            }

            /// `q̈` of the plant under arm torques `tau` with the platform accelerating at
            /// `qdd_p`: the full model's arm rows solved for `q̈_m`.
            fn acceleration(
                q: &[f64; N],
                qd: &[f64; N],
                qdd_p: &[f64; P],
                tau: &[f64; M],
            ) -> [f64; N] {
                let (h, c, grav) = (g::mass_matrix(q), g::coriolis_qd(q, qd), g::gravity(q));
                let mut h22 = [[0.0; M]; M];
                let mut rhs = [0.0; M];
                for i in 0..M {
                    rhs[i] = tau[i]
                        - c[P + i]
                        - grav[P + i]
                        - (0..P).map(|k| h[P + i][k] * qdd_p[k]).sum::<f64>();
                    for j in 0..M {
                        h22[i][j] = h[P + i][P + j];
                    }
                }
                let qdd_m = solve(h22, rhs);
                core::array::from_fn(|i| if i < P { qdd_p[i] } else { qdd_m[i - P] })
            }

            /// From `q0` with the platform moving at `platform` and the arm still, tracks the
            /// tip moving at `velocity` for `steps`, the null-space reference φ̇ keeping the
            /// platform at its velocity; the measurement of step `fault_at` has
            /// `q[joint] = NaN`. With `frozen`, the arm torques from the fault on are replaced by
            /// a hold the controller does not use, gravity compensated at the posture of the
            /// fault `q_f`: `g_m(q_f) − k_d H22(q_f) q̇_m`, from the full model.
            pub fn run(
                q0: [f64; N],
                platform: [f64; P],
                velocity: [f64; g::POINT],
                steps: usize,
                fault_at: usize,
                joint: usize,
                frozen: bool,
            ) -> Trace {
                let mut controller = g::Combined::new(g::CONFIG, platform);
                let x0 = g::task_pose(&q0);
                let mut qd = [0.0; N];
                qd[..P].copy_from_slice(&platform);
                let null = g::NullReference {
                    phid: qd,
                    phidd: [0.0; N],
                };
                let mut q = q0;
                let mut trace = Trace {
                    q: Vec::new(),
                    qd: Vec::new(),
                    commands: Vec::new(),
                };
                for step in 0..steps {
                    let t = step as f64 * DT;
                    let reference = g::Reference {
                        r: super::Moving::moved(&x0, &velocity, t),
                        rd: core::array::from_fn(|i| velocity.get(i).copied().unwrap_or(0.0)),
                        rdd: [0.0; T],
                    };
                    let mut measured = q;
                    if step == fault_at {
                        measured[joint] = f64::NAN;
                    }
                    let command = controller.step(&measured, &qd, &reference, Some(&null), DT);
                    trace.q.push(q);
                    trace.qd.push(qd);
                    trace.commands.push(command);
                    // The platform reaches the commanded velocity at the end of the period.
                    let qdd_p: [f64; P] =
                        core::array::from_fn(|i| (command.platform_velocity[i] - qd[i]) / DT);
                    let mut tau = command.arm_torque;
                    if frozen && step >= fault_at {
                        let q_f = trace.q[fault_at - 1];
                        let (h, grav) = (g::mass_matrix(&q_f), g::gravity(&q_f));
                        for i in 0..M {
                            tau[i] = grav[P + i]
                                - K_D * (0..M).map(|k| h[P + i][P + k] * qd[P + k]).sum::<f64>();
                        }
                    }
                    let f = |x: &[f64; 2 * N]| -> [f64; 2 * N] {
                        let (q, qd): ([f64; N], [f64; N]) =
                            (x[..N].try_into().unwrap(), x[N..].try_into().unwrap());
                        let qdd = acceleration(&q, &qd, &qdd_p, &tau);
                        core::array::from_fn(|i| if i < N { qd[i] } else { qdd[i - N] })
                    };
                    let mut x = [0.0; 2 * N];
                    x[..N].copy_from_slice(&q);
                    x[N..].copy_from_slice(&qd);
                    let add = |a: &[f64; 2 * N], b: &[f64; 2 * N], s: f64| -> [f64; 2 * N] {
                        core::array::from_fn(|i| a[i] + s * b[i])
                    };
                    let k1 = f(&x);
                    let k2 = f(&add(&x, &k1, DT / 2.0));
                    let k3 = f(&add(&x, &k2, DT / 2.0));
                    let k4 = f(&add(&x, &k3, DT));
                    x = core::array::from_fn(|i| {
                        x[i] + DT / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
                    });
                    q.copy_from_slice(&x[..N]);
                    qd.copy_from_slice(&x[N..]);
                }
                trace
            }

            /// The first-order rest point of the arm relative to the hold posture,
            /// `(q̇_m + H_m⁻¹ H_pm q̇_p) / k_d`, from the full model's inertia at the hold
            /// posture `q` and the plant's velocity `qd` when the hold begins.
            pub fn predicted_drift(q: &[f64; N], qd: &[f64; N]) -> [f64; M] {
                let h = g::mass_matrix(q);
                let mut h22 = [[0.0; M]; M];
                let mut coupling = [0.0; M];
                for i in 0..M {
                    coupling[i] = (0..P).map(|k| h[P + i][k] * qd[k]).sum();
                    for j in 0..M {
                        h22[i][j] = h[P + i][P + j];
                    }
                }
                let y = solve(h22, coupling);
                core::array::from_fn(|i| (qd[P + i] + y[i]) / K_D)
            }

            /// The checks every robot shares: finite commands, the fault latched at `fault_at`
            /// and held through the valid measurements after it, zero acceleration, and the
            /// platform velocity reference braking by exactly `a_max·dt` per entry and step
            /// (at once without a limit), never past zero, to rest.
            pub fn check_hold(trace: &Trace, fault_at: usize, joint: usize) {
                let fault = Some(g::Fault::NonFinitePosition { joint });
                for (step, command) in trace.commands.iter().enumerate() {
                    let all: Vec<f64> = command
                        .arm_torque
                        .iter()
                        .chain(&command.acceleration)
                        .chain(&command.platform_velocity)
                        .copied()
                        .collect();
                    assert!(
                        all.iter().all(|x| x.is_finite()),
                        "step {step}: {command:?}"
                    );
                    let expected = if step < fault_at { None } else { fault };
                    assert_eq!(command.status.fault, expected, "step {step}");
                    if step >= fault_at {
                        assert_eq!(command.acceleration, [0.0; N]);
                    }
                }
                for step in fault_at..trace.commands.len() {
                    let before = trace.commands[step - 1].platform_velocity;
                    let after = trace.commands[step].platform_velocity;
                    for i in 0..P {
                        let a_max = g::ACCELERATION_LIMITS[i];
                        let expected = if a_max.is_finite() {
                            before[i].signum() * (before[i].abs() - a_max * DT).max(0.0)
                        } else {
                            0.0
                        };
                        assert!(
                            (after[i] - expected).abs() < 1e-12,
                            "step {step}, platform {i}: {} → {} (expected {expected})",
                            before[i],
                            after[i]
                        );
                    }
                }
                let last = trace.commands.len() - 1;
                assert_eq!(trace.commands[last].platform_velocity, [0.0; P]);
                assert!(trace.qd[last][..P].iter().all(|v| v.abs() < 1e-9));
            }

            /// The arm after the fault, relative to the last valid posture (the one measured
            /// at `fault_at − 1`): the largest distance over the hold (max norm, rad), where it
            /// ends, and the first-order prediction of where it comes to rest.
            pub fn arm_motion(trace: &Trace, fault_at: usize) -> (f64, [f64; M], [f64; M]) {
                let q_h = trace.q[fault_at - 1];
                let worst = trace.q[fault_at..]
                    .iter()
                    .flat_map(|q| (P..N).map(move |i| (q[i] - q_h[i]).abs()))
                    .fold(0.0, f64::max);
                let end = trace.q[trace.q.len() - 1];
                let drift = core::array::from_fn(|i| end[P + i] - q_h[P + i]);
                (worst, drift, predicted_drift(&q_h, &trace.qd[fault_at - 1]))
            }

            /// The hold's promise for the arm: it comes to rest within 10 % (of the largest
            /// entry) of the first-order rest point, never strays more than 1.2 times that
            /// from the last valid posture, and is still at the end. Returns the largest entry
            /// of the prediction (rad).
            pub fn check_arm(trace: &Trace, fault_at: usize) -> f64 {
                let (worst, drift, predicted) = arm_motion(trace, fault_at);
                let scale = predicted.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
                assert!(scale > 1e-3, "the test must move the arm: {predicted:?}");
                for i in 0..M {
                    assert!(
                        (drift[i] - predicted[i]).abs() < 0.1 * scale,
                        "arm joint {i}: moved {}, predicted {}",
                        drift[i],
                        predicted[i]
                    );
                }
                assert!(
                    worst < 1.2 * scale,
                    "strayed {worst} rad, predicted {scale}"
                );
                let last = trace.qd[trace.qd.len() - 1];
                assert!(last[P..].iter().all(|w| w.abs() < 1e-6), "{last:?}");
                scale
            }
        }
    };
}

closed_loop!(xr4000, xr4000_arm4);
closed_loop!(ur5, ur5_ridgeback);

#[test]
fn xr4000_arm4_holds_its_arm_and_brakes_its_platform_at_a_sat() {
    use xr4000::{DT, P, check_arm, check_hold, run};
    assert_eq!(xr4000_arm4::CONFIG.hold.damping, K_D);
    // The thesis robot's platform driving at 0.5 m/s along x, the tip a little faster and
    // sideways, so the arm moves too. The NaN on the first arm joint after 0.5 s, then 1.5 s
    // of hold.
    let q0 = [0.0, 0.0, 0.0, 0.9, 1.6, 2.2, 2.5];
    let fault_at = 250;
    let trace = run(
        q0,
        [0.5, 0.0, 0.0],
        [0.55, 0.1],
        fault_at + 750,
        fault_at,
        P,
        false,
    );
    let v = trace.commands[fault_at - 1].platform_velocity;
    assert!(v[0] > 0.4, "the platform must be moving: {v:?}");
    check_hold(&trace, fault_at, P);
    // (2.1): x and y at 3.15 m/s², φ at 3.53 s⁻²: the ramp lasts max |v| / a_sat.
    let stop = (v[0].abs() / 3.15)
        .max(v[1].abs() / 3.15)
        .max(v[2].abs() / 3.53);
    let moving = trace.commands[fault_at..]
        .iter()
        .take_while(|c| c.platform_velocity != [0.0; P])
        .count();
    // The last step of the ramp may leave a rounding residue of |v| for one more step.
    let expected = (stop / DT).floor() as usize;
    assert!(
        moving == expected || moving == expected + 1,
        "braking took {moving} steps, expected {expected}"
    );
    // No gravity on the horizontal arm; the coupling to the braking platform moves it.
    check_arm(&trace, fault_at);
}

/// The UR5 with its upper arm raised and its forearm forward on a platform driving at
/// (0.3, 0.2) m/s, the tip a little faster and rising; the NaN on the elbow after 0.5 s, then
/// 1.5 s of hold, with the hold the controller uses or (`frozen`) one compensating gravity at
/// the posture of the fault.
fn ur5_run(frozen: bool) -> (ur5::Trace, usize, usize) {
    use ur5::{P, run};
    let q0 = [0.0, 0.0, 0.0, 0.3, -1.0, 1.4, -1.9, -1.57, 0.0];
    let rate = ur5_ridgeback::RATE;
    let fault_at = (0.5 * rate) as usize;
    let steps = fault_at + (1.5 * rate) as usize;
    let elbow = P + 2;
    let trace = run(
        q0,
        [0.3, 0.2, 0.0],
        [0.3, 0.25, 0.05],
        steps,
        fault_at,
        elbow,
        frozen,
    );
    (trace, fault_at, elbow)
}

#[test]
fn ur5_ridgeback_holds_its_arm_against_gravity_and_brakes_its_platform_at_its_limits() {
    use ur5::{P, check_arm, check_hold};
    assert_eq!(ur5_ridgeback::CONFIG.hold.damping, K_D);
    let (trace, fault_at, elbow) = ur5_run(false);
    let v = trace.commands[fault_at - 1].platform_velocity;
    assert!(
        v[0] > 0.25 && v[1] > 0.15,
        "the platform must be moving: {v:?}"
    );
    // Each entry of the reference moves towards zero by the platform's acceleration limit
    // (1 m/s², 2 rad/s²) times the period, from the first hold step until it is zero.
    let a_max = &ur5_ridgeback::ACCELERATION_LIMITS[..P];
    let dt = 1.0 / ur5_ridgeback::RATE;
    for k in fault_at..trace.commands.len() {
        let (before, now) = (
            trace.commands[k - 1].platform_velocity,
            trace.commands[k].platform_velocity,
        );
        for i in 0..P {
            let expected = if before[i] > 0.0 {
                (before[i] - a_max[i] * dt).max(0.0)
            } else {
                (before[i] + a_max[i] * dt).min(0.0)
            };
            assert!((now[i] - expected).abs() < 1e-12, "step {k}: {now:?}");
        }
    }
    assert_eq!(trace.commands[fault_at + 200].platform_velocity, [0.0; P]);
    check_hold(&trace, fault_at, elbow);
    // Gravity compensated at each valid measured posture: the arm under gravity comes to rest
    // as the horizontal one does, its platform's braking the largest push (about 0.07 rad
    // on the elbow here).
    let scale = check_arm(&trace, fault_at);
    assert!(scale < 0.1, "{scale}");
}

#[test]
fn gravity_compensated_at_the_posture_of_the_fault_lets_the_raised_ur5_fall() {
    // Why the hold posture follows valid measurements (mmgen_runtime::Hold): the same run with
    // gravity compensated at the posture of the fault drifts as far at first, then falls
    // further and faster, exponentially.
    let (trace, fault_at, _) = ur5_run(true);
    let (worst, _, predicted) = ur5::arm_motion(&trace, fault_at);
    let scale = predicted.iter().fold(0.0_f64, |m, d| m.max(d.abs()));
    assert!(worst > 2.0 * scale, "{worst} vs {scale}");
    assert!(worst > 0.15, "{worst}");
    let speed = |k: usize| {
        trace.qd[k][ur5::P..]
            .iter()
            .fold(0.0_f64, |m, w| m.max(w.abs()))
    };
    let (one_second, end) = (fault_at + trace.q.len() / 4, trace.q.len() - 1);
    assert!(speed(end) > 1.5 * speed(one_second), "still accelerating");
}
