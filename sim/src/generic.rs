//! The generic scenarios, for any robot: the tool circling from its starting point (holding
//! or turning its orientation), a push on the tool, an obstacle near the platform, and a
//! posture beyond the joints' position limits.
//!
//! Every run uses the robot crate's own description: its `CONFIG` (the limits run changes the
//! posture law and the safe hold, below), `RATE`, limits and friction, the combined controller
//! (`Combined::step`), and the realistic plant: the full model's forward dynamics for the arm
//! rows (`mass_matrix`, `coriolis_qd`, `gravity`), the platform through its velocity loop with
//! the description's delay, saturated at the platform joints' acceleration and velocity limits
//! (none where the description gives none), the arm joints' friction from `FRICTION` (its
//! viscous and Coulomb terms; the controller does not compensate them), RK4 in
//! [`SUBSTEPS`](crate::run::SUBSTEPS) steps a period, each command held over its period.
//!
//! The robot starts at rest with the platform at the origin and the arm at
//! [`Robot::START`] (the description's rest posture, or chapter 5's for the thesis robot).
//! The sizes below are within reach of every robot of the table: each keeps the tool within
//! 0.1 m of its start, well inside the smallest arm's workspace (the thesis arm's 0.75 m
//! reach), and the platform takes what the arm does not.

use crate::control::Scheme;
use crate::plant::{ArmRows, JointFriction, Load, PlatformLoop};
use crate::robot::Robot;
use crate::run::Setup;
use crate::trajectory::{Task, Trajectory, Turn};
use mmgen_runtime::{Config, Hold, Posture};

/// The circle's radius, m.
pub const RADIUS: f64 = 0.1;
/// The circle's period, s: 0.079 m/s along it, 0.062 m/s² centripetal.
pub const PERIOD: f64 = 8.0;
/// The smoothstep start of the circle's angular speed, s (a tenth of the period).
pub const RAMP: f64 = 0.8;
/// The largest turn of the tool about world z in the turning circle, rad (≈ 29°), over one
/// period of the circle: ψ = A (1 − cos 2πt/T) / 2.
pub const TURN: f64 = 0.5;
/// The push acts from `PUSH_FROM` until `PUSH_UNTIL`, s, of a `PUSH_DURATION` run.
pub const PUSH_FROM: f64 = 1.0;
/// See [`PUSH_FROM`].
pub const PUSH_UNTIL: f64 = 4.0;
/// See [`PUSH_FROM`].
pub const PUSH_DURATION: f64 = 6.0;
/// The obstacle's distance from the platform's sensor ring at the start, m, to the platform's
/// right (world −y), inside the sphere of influence d_soi of (4.1) (0.4 m for every robot).
pub const OBSTACLE_CLEARANCE: f64 = 0.1;
/// The null-space posture hold of the push-hold run, `φ̇ = K (q₀ − q)` on the arm, K in 1/s:
/// chapter 5's for its push (5.1.2).
pub const PUSH_HOLD: f64 = 5.0;
/// How far inside its limit each driven joint of the limits run starts, rad or m.
pub const INSIDE: f64 = 0.3;
/// How far the limits run's rest posture lies beyond the joints' limits, rad or m.
pub const BEYOND: f64 = 0.5;
/// For a joint without limits, how far from its start the limits run's rest posture lies,
/// rad or m (the way a limited joint goes: from `INSIDE` within to `BEYOND` past).
pub const UNLIMITED_SHIFT: f64 = INSIDE + BEYOND;
/// The posture law's rate K_r in the limits run, 1/s: the driven joints reach their limit
/// after 2.4 s at 0.15 rad/s, near the largest speed on the way (0.8 K_r/e rad/s at
/// t = 1/K_r).
pub const LIMITS_GAIN: f64 = 0.5;
/// The limits run's length, s: the critically damped approach covers 96 % of the way in
/// 10 s (`1 − (1 + K_r t) e^{−K_r t}`).
pub const LIMITS_DURATION: f64 = 15.0;

/// A generic scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Generic {
    /// The tool circling in the horizontal plane from its starting point.
    Circle,
    /// A push on the tool while it holds its pose.
    Push,
    /// The circle with an obstacle near the platform.
    Obstacle,
    /// A posture beyond the position limits of two arm joints.
    Limits,
}

impl Generic {
    /// Every generic scenario.
    pub const ALL: [Generic; 4] = [
        Generic::Circle,
        Generic::Push,
        Generic::Obstacle,
        Generic::Limits,
    ];

    /// The subcommand name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Generic::Circle => "circle",
            Generic::Push => "push",
            Generic::Obstacle => "obstacle",
            Generic::Limits => "limits",
        }
    }

    /// One line on what it does.
    #[must_use]
    pub fn about(self) -> &'static str {
        match self {
            Generic::Circle => {
                "any robot: circle r = 0.1 m, T = 8 s, horizontal, from the tool's start; oriented tasks hold, then turn the tool ±0.5 rad about z"
            }
            Generic::Push => {
                "any robot: a force along world x on the tool from 1 s to 4 s (25 N on the UR5, 20 N on the Panda, 5 N on the PUMA, 0.5 N on the thesis arm) while it holds its pose, as configured and with its null space held"
            }
            Generic::Obstacle => {
                "any robot: the circle with a point obstacle 0.1 m from the platform's side, repelled in the null space (4.1)"
            }
            Generic::Limits => {
                "any robot: the first and last arm joints from 0.3 rad inside a limit, the posture law (K_r = 0.5/s) towards 0.5 rad beyond it, pose held"
            }
        }
    }

    /// When the top view draws the platform, s.
    #[must_use]
    pub fn snapshots(self) -> Vec<f64> {
        match self {
            Generic::Circle | Generic::Obstacle => vec![0.0, 2.8, 5.6, 8.4],
            Generic::Push => vec![0.0, 2.5, 6.0],
            Generic::Limits => vec![0.0, 2.5, 5.0, 15.0],
        }
    }

    /// Whether the runs carry external loads worth a force plot.
    #[must_use]
    pub fn has_force(self) -> bool {
        self == Generic::Push
    }

    /// The runs of this scenario on robot `R`.
    #[must_use]
    pub fn setups<R, const N: usize, const P: usize, const M: usize, const T: usize>(
        self,
    ) -> Vec<Setup<R, N, P, M, T>>
    where
        R: Robot<N, P, M, T>,
    {
        match self {
            Generic::Circle => circles(),
            Generic::Push => push(),
            Generic::Obstacle => {
                let mut run = circles().remove(0);
                run.name = "obstacle".into();
                run.legend = "obstacle".into();
                run.obstacles = vec![[0.0, -(R::PLATFORM_RADIUS + OBSTACLE_CLEARANCE)]];
                vec![run]
            }
            Generic::Limits => vec![limits()],
        }
    }
}

/// The robot's starting joint coordinates: the platform at the origin, the arm at `START`.
#[must_use]
pub fn start<R, const N: usize, const P: usize, const M: usize, const T: usize>() -> [f64; N]
where
    R: Robot<N, P, M, T>,
{
    core::array::from_fn(|i| if i < P { 0.0 } else { R::START[i - P] })
}

/// The tool point at `q`, world, m.
fn tool_at<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    q: &[f64; N],
) -> [f64; 3]
where
    R: Robot<N, P, M, T>,
{
    R::new(q).pose().position()
}

/// A run of `R` from its start with the combined controller and the realistic plant.
fn base<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    name: &str,
    trajectory: Trajectory,
    duration: f64,
) -> Setup<R, N, P, M, T>
where
    R: Robot<N, P, M, T>,
{
    Setup {
        legend: name.into(),
        arm_rows: ArmRows::Full,
        friction: R::FRICTION.map(|f| JointFriction { kv: f.kv, ks: f.ks }),
        ..Setup::new(
            name.into(),
            Scheme::Combined,
            PlatformLoop::of::<R, N, M, T>(),
            start::<R, N, P, M, T>(),
            trajectory,
            duration,
        )
    }
}

/// The tool held where it is at `q`.
fn hold<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    q: &[f64; N],
) -> Trajectory
where
    R: Robot<N, P, M, T>,
{
    let at = tool_at::<R, N, P, M, T>(q);
    Trajectory::Move {
        from: at,
        to: at,
        duration: 1.0,
    }
}

/// The circle through the tool's start (angle 0 there: the centre 0.1 m along −x), for one
/// lap; an oriented task holds its orientation in one run and turns it in another.
fn circles<R, const N: usize, const P: usize, const M: usize, const T: usize>()
-> Vec<Setup<R, N, P, M, T>>
where
    R: Robot<N, P, M, T>,
{
    let at = tool_at::<R, N, P, M, T>(&start::<R, N, P, M, T>());
    let trajectory = Trajectory::Circle {
        centre: [at[0] - RADIUS, at[1], at[2]],
        radius: RADIUS,
        period: PERIOD,
        start: 0.0,
        ramp: RAMP,
    };
    let duration = trajectory.lap();
    if !R::Pose::ORIENTED {
        return vec![base("circle", trajectory, duration)];
    }
    let held = base("circle-hold", trajectory, duration);
    let mut turning = base("circle-turn", trajectory, duration);
    turning.turn = Turn {
        amplitude: TURN,
        period: PERIOD,
    };
    vec![held, turning]
}

/// The push on the tool along world x, [`Robot::PUSH`] from 1 s to 4 s: once with the robot's
/// configuration as it is (the posture law of a URDF robot, none on the thesis robot), and
/// once with the null space held at the starting posture by the chapter-5 push's reference
/// `φ̇ = 5 (q₀ − q)` (which replaces the posture law: a posture law that hands the task to
/// the platform lets a sustained push walk the platform away, its velocity reference
/// integrating the commanded acceleration the push leaves).
fn push<R, const N: usize, const P: usize, const M: usize, const T: usize>()
-> Vec<Setup<R, N, P, M, T>>
where
    R: Robot<N, P, M, T>,
{
    let q0 = start::<R, N, P, M, T>();
    let mut run = base("push", hold::<R, N, P, M, T>(&q0), PUSH_DURATION);
    run.loads.push(Load::Tool {
        force: [R::PUSH, 0.0, 0.0],
        from: PUSH_FROM,
        until: PUSH_UNTIL,
    });
    let mut held = run.clone();
    held.name = "push-hold".into();
    held.legend = "null space held".into();
    held.posture = Some(PUSH_HOLD);
    run.legend = "as configured".into();
    vec![run, held]
}

/// The start of the limits run: the first and the last arm joint [`INSIDE`] within the limit
/// nearer to their [`Robot::START`] (unchanged for a joint without limits), and the rest
/// posture it is driven to: those joints [`BEYOND`] past that limit (by [`UNLIMITED_SHIFT`]
/// for a joint without limits), the others at their start. Both joints can turn in the null
/// space of a pose task on a platform that turns: the first arm joint of every robot here
/// turns about the vertical, as the platform does, and the last about the tool's axis,
/// vertical at every robot's start.
#[must_use]
pub fn beyond_limits<R, const N: usize, const P: usize, const M: usize, const T: usize>()
-> ([f64; N], [f64; N])
where
    R: Robot<N, P, M, T>,
{
    let mut q0 = start::<R, N, P, M, T>();
    let mut rest = q0;
    for joint in [P, N - 1] {
        let (lower, upper, q) = (R::LOWER_LIMITS[joint], R::UPPER_LIMITS[joint], q0[joint]);
        (q0[joint], rest[joint]) =
            if upper.is_finite() && (!lower.is_finite() || upper - q <= q - lower) {
                (upper - INSIDE, upper + BEYOND)
            } else if lower.is_finite() {
                (lower + INSIDE, lower - BEYOND)
            } else {
                (q, q + UNLIMITED_SHIFT)
            };
    }
    (q0, rest)
}

fn limits<R, const N: usize, const P: usize, const M: usize, const T: usize>()
-> Setup<R, N, P, M, T>
where
    R: Robot<N, P, M, T>,
{
    let (q0, rest) = beyond_limits::<R, N, P, M, T>();
    let mut run = base("limits", hold::<R, N, P, M, T>(&q0), LIMITS_DURATION);
    run.q0 = q0;
    // The safe hold's position and speed checks off: the run measures how far the joints go,
    // which the hold would cut short by latching a fault 0.05 rad past a limit.
    run.config = Config {
        posture: Posture {
            gain: LIMITS_GAIN,
            rest,
        },
        hold: Hold::NON_FINITE_ONLY,
        ..R::CONFIG
    };
    run
}
