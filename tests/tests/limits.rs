//! The limits `Combined::step` keeps, on the ideal plant: the exact model, the controller's
//! output held over each 2 ms period (zero-order hold), no disturbance. Runs on the Panda and
//! the UR5 (both on their omnidirectional platforms) drive joints into their position,
//! velocity, acceleration and torque limits, each kind alone and all together.
//!
//! Every period checks, independently of how the controller found its command:
//! - position: no sample past a limit by more than 10⁻⁶ rad (m);
//! - velocity, acceleration and torque within their limits (to 10⁻⁹ relative rounding), the
//!   torques the model's own at the commanded acceleration (`arm_torque`);
//! - the task: `J q̈ = s · J q̈_free`, the unconstrained law's task acceleration
//!   (`Combined::acceleration`) scaled by the reported scale `s`: kept exactly (s = 1) while
//!   the null space allows, scaled and reported otherwise.

#![allow(clippy::needless_range_loop)]

use mmgen_runtime::{
    Active, Bound, Combined, Config, Hold, Limits, Model, NullReference, Pose, Posture, Reference,
    Side, rotation,
};

const DT: f64 = 0.002;

/// How the plant moves between samples.
#[derive(Clone, Copy, PartialEq)]
enum Plant {
    /// The commanded acceleration, exactly: `q⁺ = q + Δt q̇ + ½Δt² q̈`.
    Discrete,
    /// The platform at its commanded (constant) acceleration, the arm under the held torques
    /// through the model's forward dynamics (2.24), RK4 with 8 steps per period.
    Dynamics,
}

/// The worst of a run.
#[derive(Debug, Default)]
struct Worst {
    /// Largest distance past a position limit at a sample, rad or m.
    position: f64,
    /// Largest |q̇| / limit, |q̈| / limit, |τ| / limit.
    velocity: f64,
    acceleration: f64,
    torque: f64,
    /// Largest |J q̈ − s J q̈_free| relative to 1 + |J q̈_free|.
    task: f64,
    /// Smallest task scale.
    scale: f64,
    /// Every (joint, active limit) reported, and the torque limits reported.
    active: Vec<(usize, Active)>,
    torques: Vec<usize>,
    clamped: usize,
    released: usize,
    /// The final state.
    q: Vec<f64>,
}

impl Worst {
    fn saw(&self, joint: usize, bound: Bound, side: Side) -> bool {
        self.active.contains(&(joint, Active { bound, side }))
    }

    fn saw_kind(&self, bound: Bound) -> bool {
        self.active.iter().any(|(_, a)| a.bound == bound)
    }
}

#[allow(clippy::too_many_arguments)]
fn run<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    limits: Limits,
    config: Config<N, T>,
    q0: [f64; N],
    qd0: [f64; N],
    reference: &dyn Fn(f64) -> Reference<S::Pose, T>,
    null: &dyn Fn(f64) -> Option<NullReference<N>>,
    seconds: f64,
    plant: Plant,
) -> Worst
where
    S: Model<N, P, M, T, PlatformCommand = [f64; P]>,
{
    // With some limits off the safe hold's own checks (a speed past twice its limit) would
    // latch: the hold is not what these runs test.
    let hold = if limits == Limits::ALL {
        config.hold
    } else {
        Hold::NON_FINITE_ONLY
    };
    let config = Config {
        limits,
        hold,
        ..config
    };
    let mut platform = [0.0; P];
    platform.copy_from_slice(&qd0[..P]);
    let mut controller = Combined::<S, N, P, M, T>::new(config, platform);
    let (mut q, mut qd) = (q0, qd0);
    let mut worst = Worst {
        scale: 1.0,
        ..Worst::default()
    };
    let steps = (seconds / DT).round() as usize;
    for step in 0..steps {
        let t = step as f64 * DT;
        let (r, n) = (reference(t), null(t));
        let model = S::new(&q);
        let (free, _) = controller.acceleration(&model, &qd, &r, n.as_ref());
        let command = controller.step(&q, &qd, &r, n.as_ref(), DT);
        let status = command.status;
        assert_eq!(status.fault, None, "t = {t}: the hold latched");
        let a = command.acceleration;
        let lim = &status.limits;
        worst.scale = worst.scale.min(lim.task_scale);
        worst.clamped += usize::from(lim.clamped);
        worst.released += usize::from(lim.released);
        for i in 0..N {
            if let Some(active) = lim.joints[i]
                && !worst.active.contains(&(i, active))
            {
                worst.active.push((i, active));
            }
            if lim.torques[i].is_some() && !worst.torques.contains(&i) {
                worst.torques.push(i);
            }
        }
        // The task: J q̈ = s J q̈_free, where the inverse is regular.
        if !status.singular && !lim.clamped && !lim.released {
            let j = model.jacobian();
            for row in 0..T {
                let got: f64 = (0..N).map(|k| j[row][k] * a[k]).sum();
                let want: f64 = (0..N).map(|k| j[row][k] * free[k]).sum::<f64>() * lim.task_scale;
                worst.task = worst.task.max((got - want).abs() / (1.0 + want.abs()));
            }
        }
        // Torques: within the limits, and the model's at the commanded acceleration.
        let tau = command.arm_torque;
        if !lim.clamped {
            let model_tau = model.arm_torque(&qd, &a);
            for r in 0..M {
                assert!(
                    (tau[r] - model_tau[r]).abs() <= 1e-9 * (1.0 + model_tau[r].abs()),
                    "t = {t}: τ{r} {} is not the model's {}",
                    tau[r],
                    model_tau[r]
                );
            }
        }
        for r in 0..M {
            worst.torque = worst.torque.max(tau[r].abs() / S::TORQUE_LIMITS[P + r]);
        }
        for i in 0..N {
            worst.acceleration = worst
                .acceleration
                .max(a[i].abs() / S::ACCELERATION_LIMITS[i]);
        }
        // The platform's velocity loop is ideal: its velocity is the command.
        for i in 0..P {
            assert!(
                (command.platform_velocity[i] - (qd[i] + DT * a[i])).abs() < 1e-12,
                "the platform command integrates q̈_p"
            );
        }
        match plant {
            Plant::Discrete => {
                for i in 0..N {
                    q[i] += DT * qd[i] + 0.5 * DT * DT * a[i];
                    qd[i] += DT * a[i];
                }
            }
            Plant::Dynamics => {
                let mut qdd_p = [0.0; P];
                qdd_p.copy_from_slice(&a[..P]);
                (q, qd) = rk4::<S, N, P, M, T>(q, qd, &qdd_p, &tau);
            }
        }
        for i in 0..N {
            worst.position = worst
                .position
                .max(q[i] - S::UPPER_LIMITS[i])
                .max(S::LOWER_LIMITS[i] - q[i]);
            worst.velocity = worst.velocity.max(qd[i].abs() / S::VELOCITY_LIMITS[i]);
        }
    }
    worst.q = q.to_vec();
    worst
}

/// One control period of the arm under `tau` on the platform accelerating at `qdd_p`.
fn rk4<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    q: [f64; N],
    qd: [f64; N],
    qdd_p: &[f64; P],
    tau: &[f64; M],
) -> ([f64; N], [f64; N])
where
    S: Model<N, P, M, T>,
{
    let f = |q: &[f64; N], qd: &[f64; N]| -> [f64; N] {
        let arm = mmgen_runtime::arm_acceleration(&S::new(q), qd, qdd_p, tau);
        let mut out = [0.0; N];
        out[..P].copy_from_slice(qdd_p);
        out[P..].copy_from_slice(&arm);
        out
    };
    let (mut q, mut qd) = (q, qd);
    let h = DT / 8.0;
    let axpy = |x: &[f64; N], k: &[f64; N], s: f64| -> [f64; N] {
        core::array::from_fn(|i| x[i] + s * k[i])
    };
    for _ in 0..8 {
        let a1 = f(&q, &qd);
        let (q2, v2) = (axpy(&q, &qd, h / 2.0), axpy(&qd, &a1, h / 2.0));
        let a2 = f(&q2, &v2);
        let (q3, v3) = (axpy(&q, &v2, h / 2.0), axpy(&qd, &a2, h / 2.0));
        let a3 = f(&q3, &v3);
        let (q4, v4) = (axpy(&q, &v3, h), axpy(&qd, &a3, h));
        let a4 = f(&q4, &v4);
        for i in 0..N {
            q[i] += h / 6.0 * (qd[i] + 2.0 * v2[i] + 2.0 * v3[i] + v4[i]);
            qd[i] += h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
        }
    }
    (q, qd)
}

/// Within the kept limits: positions to 10⁻⁶ rad, the rest to rounding.
fn assert_within(w: &Worst, limits: Limits, what: &str) {
    if limits.position {
        assert!(
            w.position <= 1e-6,
            "{what}: {} past a position limit",
            w.position
        );
    }
    for (kind, kept, ratio) in [
        ("velocity", limits.velocity, w.velocity),
        ("acceleration", limits.acceleration, w.acceleration),
        ("torque", limits.torque, w.torque),
    ] {
        if kept {
            assert!(
                ratio <= 1.0 + 1e-9,
                "{what}: {kind} at {ratio} of its limit"
            );
        }
    }
}

mod panda {
    use super::*;
    use panda_mobile::{CONFIG, N, P, State, TASK, UPPER_LIMITS};

    /// Franka's ready pose, the description's rest posture, the platform at the origin.
    pub const READY: [f64; N] = CONFIG.posture.rest;

    /// Holding the flange still while the posture law (K_r = 3/s) pulls joints 1 and 5
    /// (q₃, q₇) towards a rest beyond their upper limits 2.8973 rad (3.5 rad; the
    /// description would refuse such a rest, a `Config` at run time does not). Without
    /// limits joint 1 passes its limit within 0.5 s.
    pub fn push(limits: Limits, plant: Plant) -> Worst {
        let mut rest = READY;
        rest[P] = 3.5;
        rest[P + 4] = 3.5;
        let r = Reference::at(State::new(&READY).task_pose());
        let config = Config {
            posture: Posture { gain: 3.0, rest },
            ..CONFIG
        };
        run::<State, N, P, { N - P }, TASK>(
            limits,
            config,
            READY,
            [0.0; N],
            &|_| r,
            &|_| None,
            3.0,
            plant,
        )
    }

    #[test]
    fn joints_pushed_into_their_position_limits_stop_there_and_the_task_is_kept() {
        let w = push(Limits::ALL, Plant::Discrete);
        assert_within(&w, Limits::ALL, "panda push");
        // Joint 1 ends on its limit; joint 5's pull is balanced by the rest of the posture
        // short of its own.
        assert!(
            (w.q[P] - UPPER_LIMITS[P]).abs() < 1e-4,
            "joint 1 at {} not at its limit",
            w.q[P]
        );
        assert!(w.saw(P, Bound::Position, Side::Upper), "{:?}", w.active);
        // A joint held leaves the 4-dimensional null space three: the task is kept exactly.
        assert_eq!(w.scale, 1.0);
        assert!(w.task < 1e-9, "task deviation {}", w.task);
        assert_eq!(w.clamped, 0);
    }

    #[test]
    fn position_limits_alone_hold_on_the_full_dynamics_too() {
        let w = push(
            Limits {
                position: true,
                ..Limits::OFF
            },
            Plant::Discrete,
        );
        assert_within(
            &w,
            Limits {
                position: true,
                ..Limits::OFF
            },
            "panda push, position only",
        );
        assert!(w.saw(P, Bound::Position, Side::Upper));
        // The held torques through the forward dynamics: the acceleration varies within a
        // period only by the state's change, and the samples stay inside to 10⁻⁶.
        // Position alone on the full dynamics too.
        let position = Limits {
            position: true,
            ..Limits::OFF
        };
        let w = push(position, Plant::Dynamics);
        assert!(w.position <= 1e-6, "{} past a position limit", w.position);
        assert!(w.saw(P, Bound::Position, Side::Upper));
        // Velocity and acceleration are bounded for the discrete step; under held torques the
        // realised speed drifts above the prediction by up to 2·10⁻⁴ of the limit here.
        let w = push(Limits::ALL, Plant::Dynamics);
        assert!(w.position <= 1e-6, "{} past a position limit", w.position);
        assert!(
            w.velocity <= 1.0 + 1e-3,
            "velocity at {} of its limit",
            w.velocity
        );
        assert!(w.saw(P, Bound::Position, Side::Upper));
        assert!((w.q[P] - UPPER_LIMITS[P]).abs() < 1e-3);
    }

    /// A step of the reference, 0.25 m along world x and y and a 0.6 rad turn about z: the
    /// task gains (K_p = 400/s²) ask for accelerations, speeds and torques beyond the arm's.
    pub fn step(limits: Limits) -> Worst {
        let start = State::new(&READY).task_pose();
        let turn = rotation::from_axis_angle(&[0.0, 0.0, 1.0], 0.6);
        let r = Reference::at(Pose {
            position: [
                start.position[0] + 0.25,
                start.position[1] + 0.25,
                start.position[2],
            ],
            rotation: rotation::mul(&turn, &start.rotation),
        });
        run::<State, N, P, { N - P }, TASK>(
            limits,
            CONFIG,
            READY,
            [0.0; N],
            &|_| r,
            &|_| None,
            1.0,
            Plant::Discrete,
        )
    }

    #[test]
    fn each_kind_of_limit_alone_and_all_together() {
        for (name, limits, bound) in [
            (
                "acceleration",
                Limits {
                    acceleration: true,
                    ..Limits::OFF
                },
                Some(Bound::Acceleration),
            ),
            (
                "velocity",
                Limits {
                    velocity: true,
                    ..Limits::OFF
                },
                Some(Bound::Velocity),
            ),
            (
                "torque",
                Limits {
                    torque: true,
                    ..Limits::OFF
                },
                None,
            ),
            ("all", Limits::ALL, Some(Bound::Acceleration)),
        ] {
            let w = step(limits);
            assert_within(&w, limits, name);
            // Not vacuous: the limit was active.
            match bound {
                Some(b) => assert!(w.saw_kind(b), "{name}: {:?}", w.active),
                None => assert!(!w.torques.is_empty(), "{name}: no torque limit active"),
            }
            assert!(w.task < 1e-8, "{name}: task deviation {}", w.task);
            assert_eq!(w.clamped, 0, "{name}");
        }
        // Without limits the same step breaks every one of them: the runs above are not
        // trivially inside.
        let free = step(Limits::OFF);
        assert!(
            free.velocity > 1.0 && free.acceleration > 1.0 && free.torque > 1.0,
            "{free:?}"
        );
    }

    #[test]
    fn a_joint_at_its_limit_moving_towards_it_brakes_at_its_acceleration_limit() {
        // Joint 4 at its upper limit −0.0698 rad moving up at 0.5 rad/s: it cannot stop
        // in time; braking at its 12.5 rad/s² it passes the limit by v²/(2A) = 0.01 rad at
        // most (the samples of the exact parabola), then returns inside.
        let mut q0 = READY;
        q0[P + 3] = UPPER_LIMITS[P + 3];
        let mut qd0 = [0.0; N];
        qd0[P + 3] = 0.5;
        let r = Reference::at(State::new(&q0).task_pose());
        let w = run::<State, N, P, { N - P }, TASK>(
            Limits::ALL,
            CONFIG,
            q0,
            qd0,
            &|_| r,
            &|_| None,
            0.5,
            Plant::Discrete,
        );
        assert!(
            w.position > 0.005 && w.position <= 0.01 + 1e-9,
            "overshoot {}",
            w.position
        );
        assert!(
            w.q[P + 3] <= UPPER_LIMITS[P + 3],
            "{} did not return",
            w.q[P + 3]
        );
        assert!(w.saw(P + 3, Bound::Position, Side::Upper));
        assert!(w.acceleration <= 1.0 + 1e-9 && w.velocity <= 1.0 + 1e-9);
    }
}

mod ur5 {
    use super::*;
    use ur5_ridgeback::{CONFIG, N, P, State, TASK, UPPER_LIMITS};

    /// The description's rest posture (upright, elbow bent), the platform at the origin.
    const START: [f64; N] = CONFIG.posture.rest;

    #[test]
    fn a_task_faster_than_the_platform_is_scaled_and_reported() {
        // The tool asked to move along world x at 3 m/s: the platform tops out at 1.1 m/s
        // and the arm's reach runs out, so the task must slow (s < 1). Every limit holds.
        let start = State::new(&START).task_pose();
        let reference = |t: f64| Reference {
            r: Pose {
                position: [
                    start.position[0] + 3.0 * t,
                    start.position[1],
                    start.position[2],
                ],
                rotation: start.rotation,
            },
            rd: [3.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            rdd: [0.0; 6],
        };
        let w = run::<State, N, P, { N - P }, TASK>(
            Limits::ALL,
            CONFIG,
            START,
            [0.0; N],
            &reference,
            &|_| None,
            2.0,
            Plant::Discrete,
        );
        assert_within(&w, Limits::ALL, "ur5 run-away");
        assert!(w.scale < 1.0, "the task was never scaled");
        assert!(w.saw(0, Bound::Velocity, Side::Upper), "{:?}", w.active);
        assert!(w.task < 1e-8, "task deviation {}", w.task);
    }

    #[test]
    fn a_joint_without_an_acceleration_limit_measured_just_past_its_limit_returns() {
        // The shoulder pan 10 µrad past +2π at rest (within the hold's margin, as the real
        // plant's overshoot leaves it): the next sample puts it back on its limit
        // (−5 rad/s² for one period). The platform cannot follow that with the tool held
        // still (it would need more than its 1 m/s²), so for that period the task is released
        // and reported, not silently lost; no conflict is left to clamp, and from the next
        // period on the task is kept exactly.
        let mut q0 = START;
        q0[P] = UPPER_LIMITS[P] + 1e-5;
        let r = Reference::at(State::new(&q0).task_pose());
        let w = run::<State, N, P, { N - P }, TASK>(
            Limits::ALL,
            CONFIG,
            q0,
            [0.0; N],
            &|_| r,
            &|_| None,
            0.5,
            Plant::Discrete,
        );
        assert!(
            w.position <= 1e-12,
            "{} past after the first period",
            w.position
        );
        assert!(w.released <= 1 && w.clamped == 0, "{w:?}");
        assert!(w.task < 1e-8, "task deviation {}", w.task);
    }

    #[test]
    fn torque_limits_hold_through_the_model_with_accelerations_derived_from_them() {
        // A 0.2 m step: the wrist's 28 N·m and the shoulder's 150 N·m bound the accelerations
        // (the UR5 gives no acceleration limits: the viability braking comes from the torque
        // limits at the state).
        let start = State::new(&START).task_pose();
        let r = Reference::at(Pose {
            position: [
                start.position[0] + 0.2,
                start.position[1] - 0.2,
                start.position[2] + 0.1,
            ],
            rotation: rotation::mul(
                &rotation::from_axis_angle(&[1.0, 0.0, 0.0], 0.5),
                &start.rotation,
            ),
        });
        for limits in [
            Limits {
                torque: true,
                ..Limits::OFF
            },
            Limits::ALL,
        ] {
            let w = run::<State, N, P, { N - P }, TASK>(
                limits,
                CONFIG,
                START,
                [0.0; N],
                &|_| r,
                &|_| None,
                1.0,
                Plant::Discrete,
            );
            assert_within(&w, limits, "ur5 step");
            assert!(!w.torques.is_empty(), "no torque limit was active");
            assert!(w.task < 1e-8, "task deviation {}", w.task);
            assert_eq!(w.clamped, 0);
        }
    }
}
