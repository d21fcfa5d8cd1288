//! The three control schemes of chapter 5 (and the fixed-base arm of 5.2.2) on top of the
//! runtime's controller for the robot's model: what each computes every period from the
//! measured state.

use crate::linalg::mat_vec;
use crate::plant::{Drive, Input, PlatformLoop};
use crate::robot::Robot;
use mmgen_runtime::{Combined, Config, NullReference, Reference, Status, Weighting};

/// A control scheme.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scheme {
    /// Velocity control (5.1): `q̇_c = J#(ṙ + K e) + N φ̇`, every joint velocity-commanded, the
    /// arm joints through local PI velocity loops that treat all coupling as disturbance.
    Velocity,
    /// Combined control (3.2)–(3.8): platform velocity reference, arm torques.
    Combined,
    /// Full torque control (5.2), platform torque-driven.
    Torque,
    /// The arm alone on a locked platform, torque-controlled with the same law: the weight
    /// (3.19) puts the whole task on the arm (the thesis's fixed-base comparison, 5.2.2).
    FixedBase,
}

impl Scheme {
    /// A short name for tables, file names and legends.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Scheme::Velocity => "velocity",
            Scheme::Combined => "combined",
            Scheme::Torque => "torque",
            Scheme::FixedBase => "fixed-base",
        }
    }

    /// How this scheme drives the platform, given the velocity loop in use.
    #[must_use]
    pub fn drive<const P: usize>(self, platform: PlatformLoop<P>) -> Drive<P> {
        match self {
            Scheme::Velocity | Scheme::Combined => Drive::Velocity(platform),
            Scheme::Torque => Drive::Torque,
            Scheme::FixedBase => Drive::Locked,
        }
    }
}

/// The velocity scheme's own gains: the task position gain K of (5.1) and the arm joints'
/// local PI loops, `τ = K_v(q̇_c − q̇) + K_i ∫(q̇_c − q̇)` with `K_v = ω H_ii` and
/// `K_i = ω²/4 · H_ii` on each joint's inertia at the start: on a lone joint a double pole
/// at ω/2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityGains {
    /// K of (5.1), 1/s.
    pub task: f64,
    /// ω of the local loops, rad/s (closed-loop poles at ω/2).
    pub bandwidth: f64,
}

impl Default for VelocityGains {
    fn default() -> Self {
        Self {
            task: 100.0,
            bandwidth: 150.0,
        }
    }
}

/// A running controller for the robot `R`.
#[derive(Clone, Debug)]
pub struct Controller<R, const N: usize, const P: usize, const M: usize, const T: usize>
where
    R: Robot<N, P, M, T>,
{
    /// The scheme.
    pub scheme: Scheme,
    combined: Combined<R, N, P, M, T>,
    velocity: VelocityGains,
    kv: [f64; M],
    ki: [f64; M],
    integral: [f64; M],
}

impl<R, const N: usize, const P: usize, const M: usize, const T: usize> Controller<R, N, P, M, T>
where
    R: Robot<N, P, M, T>,
{
    /// A controller for `scheme` with the configuration `config`, starting at `q` (the local
    /// loops' gains are set from the inertia there).
    #[must_use]
    pub fn new(
        scheme: Scheme,
        config: Config<N, T>,
        velocity: VelocityGains,
        q: &[f64; N],
    ) -> Self {
        let config = match scheme {
            Scheme::FixedBase => Config {
                weighting: Weighting::DynamicallyConsistent,
                ..config
            },
            _ => config,
        };
        let h = R::new(q).h_m();
        let kv = core::array::from_fn(|i| velocity.bandwidth * h[i][i]);
        let ki = core::array::from_fn(|i| velocity.bandwidth * velocity.bandwidth / 4.0 * h[i][i]);
        Self {
            scheme,
            combined: Combined::new(config, [0.0; P]),
            velocity,
            kv,
            ki,
            integral: [0.0; M],
        }
    }

    /// One control period: the input to hold for `dt`.
    pub fn step(
        &mut self,
        q: &[f64; N],
        qd: &[f64; N],
        reference: &Reference<R::Pose, T>,
        null: Option<&NullReference<N>>,
        dt: f64,
    ) -> (Input<N, P>, Status<N>) {
        match self.scheme {
            Scheme::Combined | Scheme::FixedBase => {
                let command = self.combined.step(q, qd, reference, null, dt);
                let mut torque = [0.0; N];
                torque[P..].copy_from_slice(&command.arm_torque);
                (
                    Input {
                        platform_velocity: command.platform_velocity,
                        torque,
                    },
                    command.status,
                )
            }
            Scheme::Torque => {
                // τ = H q̈_c + C q̇ + g (5.2) with q̈_c of (3.2) under the configured weight (the
                // generated `torque_control` fixes W = H; the tracking runs use (4.2) here too).
                let state = R::new(q);
                let (qdd, status) = self.combined.acceleration(&state, qd, reference, null);
                let (h, c, g) = (state.mass_matrix(), state.coriolis_qd(qd), state.gravity());
                let hq = mat_vec(&h, &qdd);
                let torque = core::array::from_fn(|i| hq[i] + c[i] + g[i]);
                (
                    Input {
                        platform_velocity: [0.0; P],
                        torque,
                    },
                    status,
                )
            }
            Scheme::Velocity => {
                let state = R::new(q);
                let gain = [self.velocity.task; T];
                let phid = null.map(|n| n.phid);
                let (qd_c, status) = mmgen_runtime::velocity_control(
                    &self.combined.config,
                    &state,
                    qd,
                    reference,
                    &gain,
                    phid.as_ref(),
                );
                let mut torque = [0.0; N];
                for i in 0..M {
                    let error = qd_c[P + i] - qd[P + i];
                    self.integral[i] += error * dt;
                    torque[P + i] = self.kv[i] * error + self.ki[i] * self.integral[i];
                }
                (
                    Input {
                        platform_velocity: core::array::from_fn(|i| qd_c[i]),
                        torque,
                    },
                    status,
                )
            }
        }
    }
}
