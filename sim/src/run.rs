//! One closed-loop run on any robot: the controller at its rate (zero-order hold), the plant
//! in between, every signal recorded at the control rate.

use crate::control::{Controller, Scheme, VelocityGains};
use crate::linalg::norm;
use crate::plant::{ArmRows, Diverged, Extremes, Input, JointFriction, Load, Plant, PlatformLoop};
use crate::robot::Robot;
use crate::trajectory::{Task, Trajectory, Turn};
use core::marker::PhantomData;
use mmgen_runtime::{Config, Fault, LimitStatus, NullReference, TaskError};

/// RK4 steps per control period by default (2 ms / 4 = 0.5 ms).
pub const SUBSTEPS: usize = 4;

/// Everything that defines a run of the robot `R`.
#[derive(Clone, Debug)]
pub struct Setup<R, const N: usize, const P: usize, const M: usize, const T: usize> {
    /// The run's name (file names).
    pub name: String,
    /// What the figures' legends call it.
    pub legend: String,
    /// The control scheme.
    pub scheme: Scheme,
    /// The platform's velocity loop (when the scheme velocity-drives it).
    pub platform: PlatformLoop<P>,
    /// Which model the plant's arm rows come from.
    pub arm_rows: ArmRows,
    /// The initial joint coordinates (at rest).
    pub q0: [f64; N],
    /// The tool point's path.
    pub trajectory: Trajectory,
    /// The tool's turn about world z from its starting orientation (oriented tasks).
    pub turn: Turn,
    /// External loads.
    pub loads: Vec<Load>,
    /// Obstacle points the platform's sensors see (world, m), for (4.1).
    pub obstacles: Vec<[f64; 2]>,
    /// The arm's true friction.
    pub friction: [JointFriction; M],
    /// The controller configuration.
    pub config: Config<N, T>,
    /// The velocity scheme's gains.
    pub velocity: VelocityGains,
    /// Simulated time, s.
    pub duration: f64,
    /// A task position error beyond this ends the run as lost, m.
    pub lost_error: f64,
    /// RK4 steps per control period.
    pub substeps: usize,
    /// A null-space posture task `φ̇ = K (q₀ − q)` on the arm joints with this K (1/s).
    pub posture: Option<f64>,
    /// The robot.
    pub robot: PhantomData<fn() -> R>,
}

impl<R, const N: usize, const P: usize, const M: usize, const T: usize> Setup<R, N, P, M, T>
where
    R: Robot<N, P, M, T>,
{
    /// A run of `scheme` from rest at `q0` along `trajectory` for `duration` s, its legend the
    /// scheme's name: the robot's `CONFIG`, no loads, obstacles, turn or friction, the reduced
    /// model's arm rows, [`LOST_ERROR`], [`SUBSTEPS`] and the default velocity gains.
    #[must_use]
    pub fn new(
        name: String,
        scheme: Scheme,
        platform: PlatformLoop<P>,
        q0: [f64; N],
        trajectory: Trajectory,
        duration: f64,
    ) -> Self {
        Self {
            name,
            legend: scheme.name().into(),
            scheme,
            platform,
            arm_rows: ArmRows::Reduced,
            q0,
            trajectory,
            turn: Turn::HOLD,
            loads: Vec::new(),
            obstacles: Vec::new(),
            friction: [JointFriction::default(); M],
            config: R::CONFIG,
            velocity: VelocityGains::default(),
            duration,
            lost_error: LOST_ERROR,
            substeps: SUBSTEPS,
            posture: None,
            robot: PhantomData,
        }
    }
}

/// One recorded control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const N: usize, const P: usize> {
    /// Time, s.
    pub t: f64,
    /// Joint coordinates.
    pub q: [f64; N],
    /// Joint velocities.
    pub qd: [f64; N],
    /// The tool point (world, m; z = 0 for a planar task).
    pub x: [f64; 3],
    /// The reference point.
    pub r: [f64; 3],
    /// The orientation error, rad: the angle of the rotation error (a pose), the wrapped
    /// heading error (a planar pose), 0 (a point).
    pub orientation_error: f64,
    /// The external force on the robot (world, N).
    pub force: [f64; 3],
    /// The input sent this period.
    pub input: Input<N, P>,
    /// The null-space velocity reference of the platform from (4.1).
    pub repulsion: [f64; 2],
    /// The arm weight k of (4.3) used.
    pub k: f64,
    /// The inverse was damped near a singularity.
    pub singular: bool,
    /// The controller held (its safe hold) for this fault.
    pub fault: Option<Fault>,
    /// What the limits the controller keeps did this period: the task's and the secondary's
    /// scales, every active limit (`LimitStatus::NONE` when it keeps none).
    pub limits: LimitStatus<N>,
}

impl<const N: usize, const P: usize> Sample<N, P> {
    /// The task position error e = r − x.
    #[must_use]
    pub fn error(&self) -> [f64; 3] {
        core::array::from_fn(|i| self.r[i] - self.x[i])
    }
}

/// Why a run ended before its time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stop {
    /// The task error exceeded the setup's `lost_error`: the trajectory is lost (the real
    /// robot's operator, or its safety stop, would end the run).
    Lost {
        /// When, s.
        t: f64,
    },
    /// The plant diverged (non-finite state or an indefinite mass matrix).
    Diverged(Diverged),
}

impl Stop {
    /// When the run stopped, s.
    #[must_use]
    pub fn t(&self) -> f64 {
        match *self {
            Stop::Lost { t } | Stop::Diverged(Diverged { t }) => t,
        }
    }
}

impl core::fmt::Display for Stop {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Stop::Lost { t } => write!(f, "lost the trajectory at t = {t:.2} s"),
            Stop::Diverged(d) => write!(f, "diverged at t = {:.2} s", d.t),
        }
    }
}

/// A task error beyond this ends a run as lost, m (unless the setup says otherwise).
pub const LOST_ERROR: f64 = 0.25;

/// A finished run.
#[derive(Clone, Debug)]
pub struct Log<R, const N: usize, const P: usize, const M: usize, const T: usize> {
    /// What was run.
    pub setup: Setup<R, N, P, M, T>,
    /// One sample per control period.
    pub samples: Vec<Sample<N, P>>,
    /// Set when the run stopped early.
    pub stop: Option<Stop>,
    /// The extremes of the motion, over every RK4 step.
    pub extremes: Extremes<N>,
}

impl<R, const N: usize, const P: usize, const M: usize, const T: usize> Log<R, N, P, M, T> {
    /// AIAE (5.3): `(1/t_f) ∫ |e| dt` of the position error, trapezoidal over the samples, m.
    /// A run that stopped early counts as failed: infinity.
    #[must_use]
    pub fn aiae(&self) -> f64 {
        if self.stop.is_some() || self.samples.len() < 2 {
            return f64::INFINITY;
        }
        let e: Vec<f64> = self.samples.iter().map(|s| norm(s.error())).collect();
        let integral: f64 = self
            .samples
            .windows(2)
            .zip(e.windows(2))
            .map(|(s, e)| 0.5 * (e[0] + e[1]) * (s[1].t - s[0].t))
            .sum();
        integral / (self.samples[self.samples.len() - 1].t - self.samples[0].t)
    }

    /// The largest task position error over the run (until it stopped), m.
    #[must_use]
    pub fn max_error(&self) -> f64 {
        self.samples
            .iter()
            .map(|s| norm(s.error()))
            .fold(0.0, f64::max)
    }

    /// The last sample.
    #[must_use]
    pub fn last(&self) -> &Sample<N, P> {
        &self.samples[self.samples.len() - 1]
    }
}

/// The sonar readings (4.1): for each obstacle point within `d_soi` of the ring of sensors
/// of `radius` about the platform's centre, the vector from the ring to it, along the ray
/// from the centre (m).
#[must_use]
pub fn sonar_readings<const N: usize>(
    q: &[f64; N],
    obstacles: &[[f64; 2]],
    radius: f64,
    d_soi: f64,
) -> Vec<[f64; 2]> {
    obstacles
        .iter()
        .filter_map(|o| {
            let d = [o[0] - q[0], o[1] - q[1]];
            let r = norm(d);
            let reading = r - radius;
            (reading > 0.0 && reading < d_soi).then(|| [d[0] * reading / r, d[1] * reading / r])
        })
        .collect()
}

/// Runs a setup to the end (or until the plant diverges), calling `tick` once per period.
pub fn simulate<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    setup: &Setup<R, N, P, M, T>,
    mut tick: impl FnMut(),
) -> Log<R, N, P, M, T>
where
    R: Robot<N, P, M, T>,
{
    let dt = 1.0 / R::RATE;
    let mut plant = Plant::<R, N, P, M, T>::new(setup.q0, setup.scheme.drive(setup.platform), dt);
    plant.arm_rows = setup.arm_rows;
    plant.friction = setup.friction;
    plant.loads.clone_from(&setup.loads);
    let mut controller =
        Controller::<R, N, P, M, T>::new(setup.scheme, setup.config, setup.velocity, &setup.q0);
    let start = R::new(&setup.q0).pose();
    let steps = (setup.duration * R::RATE).round() as usize;
    let mut samples = Vec::with_capacity(steps + 1);
    let mut stop = None;
    for step in 0..=steps {
        let t = step as f64 * dt;
        let reference = Task::reference(&start, &setup.trajectory.at(t), &setup.turn.at(t));
        let repulsion = if setup.obstacles.is_empty() {
            [0.0; 2]
        } else {
            let readings = sonar_readings(&plant.q, &setup.obstacles, R::PLATFORM_RADIUS, R::D_SOI);
            mmgen_runtime::obstacle_velocity(&readings, R::D_SOI, R::K_S)
        };
        let mut phid = [0.0; N];
        phid[..2].copy_from_slice(&repulsion);
        if let Some(gain) = setup.posture {
            // φ̇ = K (q₀ − q) on the arm joints: hold the starting posture in the null space.
            for (phi, (q0, q)) in phid.iter_mut().zip(setup.q0.iter().zip(&plant.q)).skip(P) {
                *phi = gain * (q0 - q);
            }
        }
        let null = NullReference {
            phid,
            phidd: [0.0; N],
        };
        let null = (!setup.obstacles.is_empty() || setup.posture.is_some()).then_some(&null);
        let (input, status) = controller.step(&plant.q, &plant.qd, &reference, null, dt);
        let pose = R::new(&plant.q).pose();
        let e = <R::Pose as TaskError<T>>::error(&reference.r, &pose);
        // The controller's report, read here only: everything else uses the sample's fields.
        samples.push(Sample {
            t,
            q: plant.q,
            qd: plant.qd,
            x: R::tool_point(&plant.q),
            r: reference.r.position(),
            orientation_error: R::Pose::orientation_error(&e),
            force: plant.load_force(),
            input,
            repulsion,
            k: status.k,
            singular: status.singular,
            fault: status.fault,
            limits: status.limits,
        });
        if step == steps {
            break;
        }
        let e = samples[samples.len() - 1].error();
        if norm(e) > setup.lost_error {
            stop = Some(Stop::Lost { t });
            break;
        }
        if let Err(d) = plant.advance(&input, setup.substeps) {
            stop = Some(Stop::Diverged(d));
            break;
        }
        tick();
    }
    Log {
        setup: setup.clone(),
        samples,
        stop,
        extremes: plant.extremes,
    }
}
