//! One closed-loop run: the controller at its rate (zero-order hold), the plant in between,
//! every signal recorded at the control rate.

use crate::control::{Controller, Scheme, VelocityGains};
use crate::geometry::PLATFORM_RADIUS;
use crate::linalg::norm;
use crate::plant::{Diverged, Input, JointFriction, Load, Plant, PlatformLoop};
use crate::trajectory::Trajectory;
use xr4000_arm4::{Config, D_SOI, K_S, M, N, NullReference, P, RATE};

/// RK4 steps per control period by default (2 ms / 4 = 0.5 ms).
pub const SUBSTEPS: usize = 4;

/// Everything that defines a run.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The run's name (file names, legends).
    pub name: String,
    /// The control scheme.
    pub scheme: Scheme,
    /// The platform's velocity loop (when the scheme velocity-drives it).
    pub platform: PlatformLoop,
    /// The initial joint coordinates (at rest).
    pub q0: [f64; N],
    /// The task reference.
    pub trajectory: Trajectory,
    /// External loads.
    pub loads: Vec<Load>,
    /// Obstacle points the platform's sonars see (world, m), for (4.1).
    pub obstacles: Vec<[f64; 2]>,
    /// The arm's true friction.
    pub friction: [JointFriction; M],
    /// The controller configuration.
    pub config: Config,
    /// The velocity scheme's gains.
    pub velocity: VelocityGains,
    /// Simulated time, s.
    pub duration: f64,
    /// A task error beyond this ends the run as lost, m.
    pub lost_error: f64,
    /// RK4 steps per control period.
    pub substeps: usize,
    /// A null-space posture task `φ̇ = K (q₀ − q)` on the arm joints with this K (1/s).
    pub posture: Option<f64>,
}

/// One recorded control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Joint coordinates.
    pub q: [f64; N],
    /// Joint velocities.
    pub qd: [f64; N],
    /// The task point.
    pub x: [f64; 2],
    /// The reference.
    pub r: [f64; 2],
    /// The external force on the robot (world, N).
    pub force: [f64; 2],
    /// The input sent this period.
    pub input: Input,
    /// The null-space velocity reference of the platform from (4.1).
    pub repulsion: [f64; 2],
    /// The arm weight k of (4.3) used.
    pub k: f64,
    /// The inverse was damped near a singularity.
    pub singular: bool,
}

impl Sample {
    /// The task error e = r − x.
    #[must_use]
    pub fn error(&self) -> [f64; 2] {
        [self.r[0] - self.x[0], self.r[1] - self.x[1]]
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
pub struct Log {
    /// What was run.
    pub setup: Setup,
    /// One sample per control period.
    pub samples: Vec<Sample>,
    /// Set when the run stopped early.
    pub stop: Option<Stop>,
}

impl Log {
    /// AIAE (5.3): `(1/t_f) ∫ √(e_x² + e_y²) dt`, trapezoidal over the samples, m. A run that
    /// stopped early counts as failed: infinity.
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

    /// The largest task error over the run (until it stopped), m.
    #[must_use]
    pub fn max_error(&self) -> f64 {
        self.samples
            .iter()
            .map(|s| norm(s.error()))
            .fold(0.0, f64::max)
    }

    /// The last sample.
    #[must_use]
    pub fn last(&self) -> &Sample {
        &self.samples[self.samples.len() - 1]
    }
}

/// The sonar readings (4.1): for each obstacle point within range, the vector from the
/// platform's rim to it, along the ray from the centre.
#[must_use]
pub fn sonar_readings(q: &[f64; N], obstacles: &[[f64; 2]]) -> Vec<[f64; 2]> {
    obstacles
        .iter()
        .filter_map(|o| {
            let d = [o[0] - q[0], o[1] - q[1]];
            let r = norm(d);
            let reading = r - PLATFORM_RADIUS;
            (reading > 0.0 && reading < D_SOI).then(|| [d[0] * reading / r, d[1] * reading / r])
        })
        .collect()
}

/// Runs a setup to the end (or until the plant diverges), calling `tick` once per period.
pub fn simulate(setup: &Setup, mut tick: impl FnMut()) -> Log {
    let dt = 1.0 / RATE;
    let mut plant = Plant::new(setup.q0, setup.scheme.drive(setup.platform), dt);
    plant.friction = setup.friction;
    plant.loads.clone_from(&setup.loads);
    let mut controller = Controller::new(setup.scheme, setup.config, setup.velocity, &setup.q0);
    let steps = (setup.duration * RATE).round() as usize;
    let mut samples = Vec::with_capacity(steps + 1);
    let mut stop = None;
    for step in 0..=steps {
        let t = step as f64 * dt;
        let reference = setup.trajectory.at(t);
        let repulsion = if setup.obstacles.is_empty() {
            [0.0; 2]
        } else {
            xr4000_arm4::obstacle_velocity(&sonar_readings(&plant.q, &setup.obstacles), D_SOI, K_S)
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
        let x = xr4000_arm4::forward_kinematics(&plant.q);
        samples.push(Sample {
            t,
            q: plant.q,
            qd: plant.qd,
            x,
            r: reference.r,
            force: plant.load_force(),
            input,
            repulsion,
            k: status.k,
            singular: status.singular,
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
    }
}
