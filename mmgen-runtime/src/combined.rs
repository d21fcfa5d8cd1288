//! The combined velocity/torque controller of chapter 3: the resolved-acceleration law
//! (3.2)–(3.4) with the weighted inverse (3.5)–(3.6), split into the platform's velocity
//! reference (3.7) and the arm's torques (3.8).

use crate::Model;
use crate::differential::Heading;
use crate::hold::{Fault, Hold, Latch};
use crate::impedance::{Impedance, arm_mobility};
use crate::inverse::Inverse;
use crate::limits::{LimitStatus, Limits};
use crate::linalg::{add, mat_vec, sub};
use crate::model::Dims;
use crate::payload::{self, Payload};
use crate::posture::Posture;
use crate::weight::{WeightLaw, Weighting};

/// The default of [`Config::singular_threshold`]: `J W⁻¹ Jᵀ` is damped below 10⁻⁴ of its trace.
pub const DEFAULT_SINGULAR_THRESHOLD: f64 = 1e-4;

/// Controller configuration. Each emitted crate's `CONFIG` holds its description's values.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Config<const N: usize, const T: usize> {
    /// Task stiffness K_p of (3.3), diagonal, 1/s².
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub kp: [f64; T],
    /// Task damping K_d of (3.3), diagonal, 1/s.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub kd: [f64; T],
    /// Null-space gain K_n of (3.4), diagonal (3.2.2), 1/s.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub kn: [f64; N],
    /// The arm weight law (4.3).
    pub weight: WeightLaw,
    /// The weight of the generalised inverse.
    pub weighting: Weighting,
    /// `J W⁻¹ Jᵀ` counts as singular when its smallest eigenvalue falls below
    /// this fraction of its trace; it is then damped by that amount.
    pub singular_threshold: f64,
    /// Configuration-independent impedance (3.2.2): when set, `K_d = M_m⁻¹ D` and
    /// `K_p = M_m⁻¹ K` with `M_m = (J_m H_m⁻¹ J_mᵀ)⁻¹`, replacing `kp` and `kd`.
    pub impedance: Option<Impedance<T>>,
    /// The null-space posture law ([`Posture::acceleration`]), used when a step is given no
    /// null-space reference: a `NullReference` passed to a step replaces it by (3.4).
    /// [`Posture::OFF`] for none at all, as in the thesis. **A configuration file without
    /// `posture` reads as `OFF`**, not as the description's posture.
    #[cfg_attr(feature = "serde", serde(default))]
    pub posture: Posture<N>,
    /// The heading law of a differential drive ([`Heading`]): its turning acceleration joins
    /// the posture law's secondary acceleration, under the same condition (no null-space
    /// reference given to the step). A model without a heading
    /// ([`Model::platform_heading`]) ignores it. Absent from a serialised configuration:
    /// [`Heading::OFF`].
    #[cfg_attr(feature = "serde", serde(default))]
    pub heading: Heading,
    /// The safe hold on a bad measurement ([`Combined::step`]); absent from a serialised
    /// configuration, [`Hold::DEFAULT`].
    #[cfg_attr(feature = "serde", serde(default))]
    pub hold: Hold,
    /// The limits [`Combined::step`] keeps ([`Limits`]): [`Limits::ALL`] in every emitted
    /// `CONFIG`, and in a serialised configuration without `limits`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub limits: Limits,
    /// A payload on the task link ([`Payload`]), or `None`: [`Combined::step`] adds it to the
    /// arm torques (3.8) and to the inertia matrix of the weight (4.2) and of the limits, and
    /// the safe hold compensates its weight. Set it when the payload is picked up
    /// (`controller.config.payload = Some(p)`). Absent from a serialised configuration: `None`.
    #[cfg_attr(feature = "serde", serde(default))]
    pub payload: Option<Payload>,
}

/// The task reference of (3.3): pose r, velocity ṙ and acceleration r̈.
///
/// `r` is of the model's [`Pose`](crate::Model::Pose) type; `rd` and `rdd` are in the task's
/// velocity rows, those of the emitted `jacobian`:
///
/// | task kind | `r` | `rd` (and `rdd`, per second more) |
/// |---|---|---|
/// | `planar`, `position` | `[x, y]` or `[x, y, z]`, m | the point's velocity, m/s |
/// | `planar_pose` | [`PlanarPose`](crate::PlanarPose) `{ position: [x, y], heading }` | `[ẋ, ẏ, ψ̇]`, m/s and rad/s |
/// | `pose` | [`Pose`](crate::Pose) `{ position, rotation }` | `[v; ω]`: linear then angular velocity, world frame |
///
/// ```
/// use mmgen_runtime::{PlanarPose, Pose, Reference, rotation};
///
/// // A point to hold, and one moving along x at 0.1 m/s.
/// let hold = Reference::at([0.8, 0.0, 0.5]);
/// let moving = Reference { r: [0.8, 0.0, 0.5], rd: [0.1, 0.0, 0.0], rdd: [0.0; 3] };
/// # let _: (Reference<[f64; 3], 3>, Reference<[f64; 3], 3>) = (hold, moving);
/// // The tool at (1, 0.5) facing world y, turning at 0.2 rad/s.
/// let planar = Reference {
///     r: PlanarPose { position: [1.0, 0.5], heading: core::f64::consts::FRAC_PI_2 },
///     rd: [0.0, 0.0, 0.2],
///     rdd: [0.0; 3],
/// };
/// # let _: Reference<PlanarPose, 3> = planar;
/// // A top-down grasp: the tool's z axis pointing down (a half turn about world x), held still.
/// let grasp = Reference::at(Pose {
///     position: [0.6, 0.1, 0.3],
///     rotation: rotation::from_rpy(core::f64::consts::PI, 0.0, 0.0),
/// });
/// # let _: Reference<Pose, 6> = grasp;
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Reference<X, const T: usize> {
    /// r, the reference pose: the point (m), a planar pose or a pose.
    pub r: X,
    /// ṙ, in the task's velocity rows.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub rd: [f64; T],
    /// r̈, in the task's velocity rows.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub rdd: [f64; T],
}

impl<X, const T: usize> Reference<X, T> {
    /// The pose `r` held still: ṙ = r̈ = 0.
    #[must_use]
    pub const fn at(r: X) -> Self {
        Self {
            r,
            rd: [0.0; T],
            rdd: [0.0; T],
        }
    }
}

/// The null-space reference φ, φ̇, φ̈ of (3.4), joint coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NullReference<const N: usize> {
    /// φ̇ (rad/s or m/s per joint); (3.4) needs only the velocity and acceleration.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub phid: [f64; N],
    /// φ̈.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub phidd: [f64; N],
}

/// What a controller step found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Status<const N: usize> {
    /// `J W⁻¹ Jᵀ` was near singular (its smallest eigenvalue fell below
    /// `singular_threshold` times its trace) and was damped.
    pub singular: bool,
    /// The arm weight k of (4.3) made W indefinite (k below the bound set by the
    /// platform–arm coupling); W = H (k = 1) was used instead.
    pub weight_clamped: bool,
    /// The arm weight k used; under the dynamically consistent weight (3.19), which does not
    /// use it, the law's value at this state. Zero during the safe hold, which uses no weight.
    pub k: f64,
    /// The latched fault while the controller holds ([`Combined::step`]); `None` otherwise.
    /// During the hold `singular` and `weight_clamped` are false: nothing of (3.2)–(3.8) is
    /// computed.
    pub fault: Option<Fault>,
    /// What the limits did ([`Combined::step`] with [`Config::limits`]): the task's scale and
    /// every active limit. [`LimitStatus::NONE`] where no limit is kept (the other
    /// algorithms, [`Combined::acceleration`], the safe hold).
    pub limits: LimitStatus<N>,
}

/// One step's commands, for a platform commanded by `C` (its model's
/// [`PlatformCommand`](crate::Model::PlatformCommand)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command<C, const N: usize, const M: usize> {
    /// The platform's velocity reference q̇_pc (3.7) in its joint coordinates (`[f64; P]`, the
    /// first P of q̇): for a platform described as x, y, yaw, the **world-frame** ẋ, ẏ (m/s)
    /// and ψ̇ (rad/s).
    pub platform_velocity: C,
    /// The same command in the platform's **body frame**, for a base that takes body-frame
    /// velocities (a mecanum or omni driver's `cmd_vel`): the world-frame ẋ, ẏ rotated by
    /// the measured yaw ψ, `v_body = Rz(−ψ) (ẋ, ẏ)`, ψ̇ unchanged; the body frame is the world
    /// frame turned by ψ (its x axis is world x at ψ = 0). For a platform without a yaw, and
    /// for one whose coordinates are not world x, y and a yaw, it equals `platform_velocity`:
    /// the emitted `platform_body_velocity`'s doc says which.
    pub platform_velocity_body: C,
    /// The arm torques τ_mc (3.8): N·m for revolute joints, N for prismatic ones.
    pub arm_torque: [f64; M],
    /// The commanded joint acceleration q̈_c (3.2); zero during the safe hold, which resolves
    /// no acceleration (the platform's braking shows in `platform_velocity`).
    pub acceleration: [f64; N],
    /// Diagnostics.
    pub status: Status<N>,
}

/// The combined controller for the model `S`: its configuration and the integrated platform
/// velocity reference (3.7).
pub struct Combined<
    S: Model<N, P, M, T>,
    const N: usize,
    const P: usize,
    const M: usize,
    const T: usize,
> {
    /// The configuration.
    pub config: Config<N, T>,
    /// The platform velocity reference q̇_pc, integrated from the commanded platform
    /// acceleration.
    pub platform_velocity: S::PlatformCommand,
    /// The inertial parameters the model is built with at each step
    /// ([`Model::with_parameters`]): `None` (what [`Combined::new`] sets) for the description's,
    /// `Some` for identified ones in a model generated with runtime parameters. They apply from
    /// the next step on.
    pub parameters: Option<S::Parameters>,
    pub(crate) latch: Latch<N, M>,
    model: core::marker::PhantomData<fn() -> S>,
}

// By hand: derives would demand `S: Clone` etc. of the model rather than of its command.
impl<S: Model<N, P, M, T>, const N: usize, const P: usize, const M: usize, const T: usize> Clone
    for Combined<S, N, P, M, T>
{
    fn clone(&self) -> Self {
        *self
    }
}

impl<S: Model<N, P, M, T>, const N: usize, const P: usize, const M: usize, const T: usize> Copy
    for Combined<S, N, P, M, T>
{
}

impl<S: Model<N, P, M, T>, const N: usize, const P: usize, const M: usize, const T: usize>
    core::fmt::Debug for Combined<S, N, P, M, T>
{
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Combined")
            .field("config", &self.config)
            .field("platform_velocity", &self.platform_velocity)
            .field("parameters", &self.parameters)
            .field("latch", &self.latch)
            .finish()
    }
}

impl<S: Model<N, P, M, T>, const N: usize, const P: usize, const M: usize, const T: usize> PartialEq
    for Combined<S, N, P, M, T>
{
    fn eq(&self, other: &Self) -> bool {
        self.config == other.config
            && self.platform_velocity == other.platform_velocity
            && self.parameters == other.parameters
            && self.latch == other.latch
    }
}

impl<S, const N: usize, const P: usize, const M: usize, const T: usize> Combined<S, N, P, M, T>
where
    S: Model<N, P, M, T>,
{
    /// A controller whose platform velocity reference starts at `platform_velocity`.
    #[must_use]
    pub const fn new(config: Config<N, T>, platform_velocity: S::PlatformCommand) -> Self {
        let () = Dims::<N, P, M>::CHECK;
        Self {
            config,
            platform_velocity,
            parameters: None,
            latch: Latch::new(),
            model: core::marker::PhantomData,
        }
    }

    /// The model at `q` with this controller's [`Combined::parameters`].
    pub(crate) fn model_at(&self, q: &[f64; N]) -> S {
        match &self.parameters {
            Some(parameters) => S::with_parameters(q, parameters),
            None => S::new(q),
        }
    }

    /// The commanded acceleration `q̈_c` of (3.2)–(3.4) at the state `model` moving with `qd`,
    /// without side effects.
    #[must_use]
    pub fn acceleration(
        &self,
        model: &S,
        qd: &[f64; N],
        reference: &Reference<S::Pose, T>,
        null: Option<&NullReference<N>>,
    ) -> ([f64; N], Status<N>) {
        acceleration(&self.config, model, qd, reference, null)
    }

    /// One control step at joint coordinates `q` and velocities `qd` (rad, m, per second),
    /// `dt` (s) after the last: the platform velocity reference (3.7), integrated from the
    /// commanded platform acceleration, and the arm torques (3.8).
    ///
    /// # Limits
    /// With [`Config::limits`] the commanded acceleration keeps the model's limits for a
    /// command held over the next `dt` ([`Limits`]; the crate's "Limits" section): unchanged,
    /// bit for bit, when the law's own acceleration keeps them, else brought within them by
    /// the saturation in the null space, and reported in [`Status::limits`]. The platform's
    /// velocity limits bound its velocity reference `q̇_pc` (what its loop is asked for), the
    /// arm's their measured velocities. The arm torques are the model's at that acceleration
    /// (3.8), clamped to [`Model::TORQUE_LIMITS`] only as the last resort of a conflict
    /// ([`LimitStatus::clamped`]). A `dt` that is not a positive finite number keeps no
    /// limit (the step's other checks then hold).
    ///
    /// # The safe hold
    /// The measurement is checked first against the model's limits ([`Model::LOWER_LIMITS`],
    /// [`Model::UPPER_LIMITS`], [`Model::VELOCITY_LIMITS`]; ±∞, no check, where a robot has
    /// none): a non-finite entry of `q` or `qd`, a coordinate beyond its limits by more than
    /// [`Hold::margin`], or a speed above [`Hold::speed_factor`] times its limit latches a
    /// [`Fault`], and so does a command that comes out non-finite from a valid measurement (a
    /// non-finite reference, `dt` or gain). From that step on, until [`reset`](Self::reset),
    /// whatever the measurements, the step returns the hold, with the fault in
    /// [`Status::fault`]:
    ///
    /// - arm torques `τ_m = g_m(q_h) − k_d H_m(q_h) q̇_m`: the reduced model's gravity (2.10) at
    ///   the hold posture `q_h` (with a finite [`Config::payload`]'s weight and inertia), less a damping scaled by the arm's inertia there (see [`Hold`]
    ///   for why), with `q̇_m` clamped to the speed check's bound; without the damping when
    ///   any entry of `qd` is not finite;
    /// - the platform velocity reference: each entry moves toward zero by at most
    ///   `a_max·dt`, `a_max` its joint's [`Model::ACCELERATION_LIMITS`] entry (entry `i` of
    ///   the command braking at joint `i`'s limit: a platform commanded in its joint
    ///   coordinates, as every emitted model's is); at once where that is not a positive
    ///   finite number, or when `dt` is NaN or negative;
    /// - `acceleration`: zero; `status`: `singular` and `weight_clamped` false, `k` zero.
    ///
    /// The hold posture `q_h` is the `q` of the last step whose measurement passed the checks:
    /// at the fault, the one before it; during the hold, a measurement that passes does not
    /// clear the fault but becomes `q_h`, so that gravity stays compensated where the arm is
    /// ([`Hold`] says why). If no measurement has passed yet, it is the faulted `q` moved into
    /// the position limits, a non-finite coordinate taken as 0: exact in the joints that
    /// measured well, which compensates a gravity-loaded arm better than no torque (that lets
    /// it fall). Every output is finite for any input.
    pub fn step(
        &mut self,
        q: &[f64; N],
        qd: &[f64; N],
        reference: &Reference<S::Pose, T>,
        null: Option<&NullReference<N>>,
        dt: f64,
    ) -> Command<S::PlatformCommand, N, M> {
        if let Some(hold) = self.hold_if_faulted(q, qd, dt) {
            return hold;
        }
        let model = self.model_at(q);
        let law = resolve(&self.config, &model, qd, reference, null);
        let mut status = law.inv.status;
        let limits = &self.config.limits;
        let kept = limits.any() && dt > 0.0 && dt.is_finite();
        let qdd = if kept {
            let (qdd, kept) = crate::limited::keep(
                limits,
                &model,
                self.config.payload.as_ref(),
                qd,
                self.platform_velocity.as_ref(),
                &law,
                dt,
            );
            status.limits = kept;
            qdd
        } else {
            law.qdd
        };
        let rate = model.platform_command_rate(&qdd);
        // Committed only if the command is finite.
        let mut platform_velocity = self.platform_velocity;
        for (v, a) in platform_velocity.as_mut().iter_mut().zip(rate.as_ref()) {
            *v += a * dt;
        }
        let command = Command {
            platform_velocity,
            platform_velocity_body: model.platform_body_velocity(&platform_velocity),
            arm_torque: {
                let torque = payload::arm_torque(&model, self.config.payload.as_ref(), qd, &qdd);
                if kept {
                    self.torque_within_limits(torque, &mut status)
                } else {
                    torque
                }
            },
            acceleration: qdd,
            status,
        };
        self.commit_or_hold(command, q, qd, dt)
    }

    /// The arm torques clamped to [`Model::TORQUE_LIMITS`] when [`Limits::torque`] is kept:
    /// the saturation in the null space keeps them already (to rounding), so a clamp that
    /// bites is the last resort of a conflict and sets [`LimitStatus::clamped`].
    fn torque_within_limits(&self, mut torque: [f64; M], status: &mut Status<N>) -> [f64; M] {
        if !self.config.limits.torque {
            return torque;
        }
        for (r, t) in torque.iter_mut().enumerate() {
            let limit = S::TORQUE_LIMITS[P + r];
            if t.abs() > limit {
                if t.abs() > limit * (1.0 + 1e-9) {
                    status.limits.clamped = true;
                    status.limits.torques[P + r] = Some(if *t > 0.0 {
                        crate::limits::Side::Upper
                    } else {
                        crate::limits::Side::Lower
                    });
                }
                *t = t.clamp(-limit, limit);
            }
        }
        torque
    }
}

/// The commanded acceleration `q̈_c` of (3.2)–(3.4) with `config`, at the state `model` moving
/// with `qd`.
pub(crate) fn acceleration<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    config: &Config<N, T>,
    model: &S,
    qd: &[f64; N],
    reference: &Reference<S::Pose, T>,
    null: Option<&NullReference<N>>,
) -> ([f64; N], Status<N>)
where
    S: Model<N, P, M, T>,
{
    let law = resolve(config, model, qd, reference, null);
    (law.qdd, law.inv.status)
}

/// The law of (3.2)–(3.4) at one state, with the parts the limits need.
pub(crate) struct Law<const N: usize, const P: usize, const M: usize, const T: usize> {
    pub(crate) inv: Inverse<N, P, M, T>,
    /// `u = ẍ_c − J̇ q̇`, the task's acceleration to realise: `J q̈ = u`.
    pub(crate) u: [f64; T],
    /// The secondary acceleration `q̈₀`: `q̈ = q̈₀ + J#(u − J q̈₀)` (the posture law's `q̈*`, or
    /// the thesis's `N(Φ̈ − Ṅ q̇)` of (3.2), which `J` annihilates).
    pub(crate) secondary: [f64; N],
    /// `q̈_c`.
    pub(crate) qdd: [f64; N],
}

fn resolve<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    config: &Config<N, T>,
    model: &S,
    qd: &[f64; N],
    reference: &Reference<S::Pose, T>,
    null: Option<&NullReference<N>>,
) -> Law<N, P, M, T>
where
    S: Model<N, P, M, T>,
{
    let inv = Inverse::new(config, model, qd);
    let e = S::task_error(&reference.r, &model.pose());
    let ed = sub(&reference.rd, &mat_vec(&inv.j, qd));
    // ẍ_c = r̈ + K_d ė + K_p e (3.3); with an impedance, K_d ė + K_p e = M_m⁻¹ (D ė + K e).
    let mut feedback = [0.0; T];
    for i in 0..T {
        feedback[i] = match &config.impedance {
            Some(z) => z.damping[i] * ed[i] + z.stiffness[i] * e[i],
            None => config.kd[i] * ed[i] + config.kp[i] * e[i],
        };
    }
    if config.impedance.is_some() {
        feedback = mat_vec(
            &arm_mobility(model, config.payload.as_ref(), &inv.j),
            &feedback,
        );
    }
    let xdd_c = add(&reference.rdd, &feedback);
    // J# (ẍ_c − J̇ q̇).
    let u = sub(&xdd_c, &mat_vec(&inv.j_dot, qd));
    let task = inv.pinv(&u);
    // A differential drive's heading law: ω̇* towards the task's motion in the floor plane.
    let turning = model
        .platform_heading()
        .filter(|_| config.heading.gain != 0.0)
        .map(|theta| {
            let rd = |i: usize| reference.rd.get(i).copied().unwrap_or(0.0);
            let reach = model.reach();
            let at = |i: usize| reach.get(i).copied().unwrap_or(0.0);
            let omega = qd.get(1).copied().unwrap_or(0.0);
            config
                .heading
                .acceleration(theta, omega, &[at(0), at(1)], &[rd(0), rd(1)])
        });
    // Without a reference of its own, the posture law: the secondary acceleration q̈* that
    // takes the arm to its rest and the task onto the platform, projected, q̈ = J#u + N(q̈* − J#u).
    if null.is_none() && (config.posture.gain != 0.0 || turning.is_some()) {
        let wanted =
            config
                .posture
                .acceleration::<P, T>(&inv.j, &u, model.q(), qd, &config.kn, turning);
        let qdd = add(&task, &inv.null(&sub(&wanted, &task)));
        return Law {
            inv,
            u,
            secondary: wanted,
            qdd,
        };
    }
    // Φ̈ = N φ̈ + Ṅ φ̇ + K_n ė_n with ė_n = N(φ̇ − q̇) (3.4); without a reference φ̇ = φ̈ = 0.
    let (phid, mut big_phi) = match null {
        Some(n) => (n.phid, add(&inv.null(&n.phidd), &inv.null_dot(&n.phid))),
        None => ([0.0; N], [0.0; N]),
    };
    let e_n = inv.null(&sub(&phid, qd));
    for (o, (k, e)) in big_phi.iter_mut().zip(config.kn.iter().zip(&e_n)) {
        *o += k * e;
    }
    // N(Φ̈ − Ṅ q̇) (3.2).
    let null_part = inv.null(&sub(&big_phi, &inv.null_dot(qd)));
    Law {
        inv,
        u,
        secondary: null_part,
        qdd: add(&task, &null_part),
    }
}

#[cfg(test)]
mod tests {
    //! The controller on the hand-written cart with a 2R arm ([`crate::testing::CartArm`]).
    #![allow(clippy::needless_range_loop)]
    use super::*;
    use crate::testing::{CartArm, Rng, config, forward_dynamics};
    use crate::{inverse_terms, torque_control, velocity_control};

    type Controller = Combined<CartArm, 3, 1, 2, 2>;

    fn random_state(rng: &mut Rng) -> ([f64; 3], [f64; 3]) {
        // Elbow bent away from the singular stretched and folded arm.
        let q = [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.5, 1.5),
            rng.uniform(0.4, 2.6),
        ];
        (q, rng.array(-1.0, 1.0))
    }

    #[test]
    fn the_commanded_acceleration_realises_the_task_acceleration_exactly() {
        // J q̈_c + J̇ q̇ = ẍ_c = r̈ + K_d ė + K_p e (3.2)–(3.3): the null-space part drops out
        // because J N = 0.
        let mut rng = Rng::new(11);
        let controller = Controller::new(config(), [0.0]);
        for _ in 0..200 {
            let (q, qd) = random_state(&mut rng);
            let model = CartArm::new(&q);
            let reference = Reference {
                r: rng.array(-1.0, 1.0),
                rd: rng.array(-1.0, 1.0),
                rdd: rng.array(-1.0, 1.0),
            };
            let null = NullReference {
                phid: rng.array(-1.0, 1.0),
                phidd: rng.array(-1.0, 1.0),
            };
            let (qdd, status) = controller.acceleration(&model, &qd, &reference, Some(&null));
            assert!(!status.singular);
            let (x, j, jdqd) = (model.pose(), model.jacobian(), model.jacobian_dot_qd(&qd));
            for i in 0..2 {
                let xd: f64 = (0..3).map(|k| j[i][k] * qd[k]).sum();
                let expected = reference.rdd[i]
                    + 20.0 * (reference.rd[i] - xd)
                    + 100.0 * (reference.r[i] - x[i]);
                let got: f64 = (0..3).map(|k| j[i][k] * qdd[k]).sum::<f64>() + jdqd[i];
                assert!(
                    (got - expected).abs() < 1e-9 * (1.0 + expected.abs()),
                    "{got} vs {expected}"
                );
            }
        }
    }

    #[test]
    fn inverse_terms_satisfy_their_definitions() {
        // J J# = I, J N = 0, N² = N, and Ṅ against a central difference of N along the motion
        // with q̇ held (so along q̈ = 0, as the exact Ṅ is taken).
        let mut rng = Rng::new(12);
        let config = config();
        for _ in 0..100 {
            let (q, qd) = random_state(&mut rng);
            let model = CartArm::new(&q);
            let terms = inverse_terms(&config, &model, &qd);
            let j = model.jacobian();
            for r in 0..2 {
                for c in 0..2 {
                    let jjp: f64 = (0..3).map(|k| j[r][k] * terms.pinv[k][c]).sum();
                    assert!((jjp - if r == c { 1.0 } else { 0.0 }).abs() < 1e-10);
                }
                for c in 0..3 {
                    let jn: f64 = (0..3).map(|k| j[r][k] * terms.null[k][c]).sum();
                    assert!(jn.abs() < 1e-10);
                }
            }
            for r in 0..3 {
                for c in 0..3 {
                    let nn: f64 = (0..3).map(|k| terms.null[r][k] * terms.null[k][c]).sum();
                    assert!((nn - terms.null[r][c]).abs() < 1e-10);
                }
            }
            let h = 1e-6;
            let at = |s: f64| {
                let q: [f64; 3] = core::array::from_fn(|i| q[i] + s * qd[i]);
                inverse_terms(&config, &CartArm::new(&q), &qd).null
            };
            let (np, nm) = (at(h), at(-h));
            for r in 0..3 {
                for c in 0..3 {
                    let fd = (np[r][c] - nm[r][c]) / (2.0 * h);
                    assert!(
                        (fd - terms.null_dot[r][c]).abs() < 1e-6 * (1.0 + fd.abs()),
                        "Ṅ[{r}][{c}] {fd} vs {}",
                        terms.null_dot[r][c]
                    );
                }
            }
        }
    }

    #[test]
    fn closed_loop_error_follows_3_11() {
        // Ideal plant: the cart's acceleration is the commanded q̈_pc, the arm is driven through
        // the full model by the controller's torques (3.8). With the exact model the task error
        // obeys ë + K_d ė + K_p e = 0 (3.11): here critically damped, K_d² = 4 K_p, so
        // e(t) = e₀ (1 + ω t) e^{−ωt} with ω = 10 /s.
        let mut controller = Controller::new(config(), [0.0]);
        let (mut q, mut qd) = ([0.0, 0.5, 1.2], [0.0; 3]);
        let x0 = CartArm::new(&q).pose();
        let e0 = [0.05, -0.03];
        let reference = Reference {
            r: [x0[0] + e0[0], x0[1] + e0[1]],
            rd: [0.0; 2],
            rdd: [0.0; 2],
        };
        let dt = 1e-4;
        let mut worst: f64 = 0.0;
        for step in 1..=5000 {
            // Semi-implicit Euler on the plant; the controller sees the exact state each step.
            let command = controller.step(&q, &qd, &reference, None, dt);
            let model = CartArm::new(&q);
            // The torque the cart would need for the commanded acceleration, so that the plant
            // realises q̈_pc exactly (an ideal velocity loop).
            let h = model.mass_matrix();
            let (c, g) = (model.coriolis_qd(&qd), model.gravity());
            let qdd_c = command.acceleration;
            let tau_p = (0..3).map(|k| h[0][k] * qdd_c[k]).sum::<f64>() + c[0] + g[0];
            let qdd = forward_dynamics(
                &q,
                &qd,
                &[tau_p, command.arm_torque[0], command.arm_torque[1]],
            );
            for i in 0..3 {
                qd[i] += dt * qdd[i];
                q[i] += dt * qd[i];
            }
            let t = step as f64 * dt;
            let x = CartArm::new(&q).pose();
            for axis in 0..2 {
                let expected = e0[axis] * (1.0 + 10.0 * t) * (-10.0 * t).exp();
                worst = worst.max((reference.r[axis] - x[axis] - expected).abs());
            }
        }
        // At 0.5 s the exact error has fallen to 6·e^{−5} ≈ 4 % of e₀; the first-order
        // integration error is of order ω·dt = 10⁻³ of e₀.
        assert!(worst < 1e-3 * 0.05, "worst deviation from (3.11): {worst}");
    }

    #[test]
    fn the_platform_reference_integrates_the_commanded_acceleration() {
        // Wiring of (3.7)–(3.8) in `step`: the numbers themselves are checked above.
        let mut controller = Controller::new(config(), [0.25]);
        let (q, qd) = ([0.1, 0.5, 1.2], [0.2, 0.1, -0.3]);
        let reference = Reference {
            r: [0.9, 0.6],
            rd: [0.1, 0.0],
            rdd: [0.0; 2],
        };
        let command = controller.step(&q, &qd, &reference, None, 0.002);
        assert_eq!(
            command.platform_velocity[0],
            0.25 + command.acceleration[0] * 0.002
        );
        assert_eq!(controller.platform_velocity, command.platform_velocity);
        // The arm torques are the model's (3.8) at the commanded acceleration.
        assert_eq!(
            command.arm_torque,
            CartArm::new(&q).arm_torque(&qd, &command.acceleration)
        );
    }

    #[test]
    fn dynamically_consistent_weight_moves_only_the_arm_and_impedance_uses_the_arm_inertia() {
        let mut rng = Rng::new(13);
        let consistent = Controller::new(
            Config {
                weighting: Weighting::DynamicallyConsistent,
                ..config()
            },
            [0.0],
        );
        let stiffness = [400.0, 250.0];
        let damping = [40.0, 30.0];
        let impedance = Controller::new(
            Config {
                impedance: Some(Impedance { stiffness, damping }),
                ..config()
            },
            [0.0],
        );
        for _ in 0..50 {
            let (q, qd) = random_state(&mut rng);
            let model = CartArm::new(&q);
            let reference = Reference {
                r: rng.array(-1.0, 1.0),
                rd: [0.0; 2],
                rdd: [0.0; 2],
            };
            // W⁻¹ = [0 0; 0 H_m⁻¹] (3.19): J# has no platform row, so without a null-space
            // motion (q̇ = 0, K_n ė_n = 0) the platform is not accelerated.
            let terms = inverse_terms(&consistent.config, &model, &qd);
            assert_eq!(terms.pinv[0], [0.0; 2]);
            let (qdd, _) = consistent.acceleration(&model, &[0.0; 3], &reference, None);
            assert_eq!(qdd[0], 0.0);
            // (3.2.2): ẍ_c − r̈ = (J_m H_m⁻¹ J_mᵀ)(D ė + K e), J_m by hand from the arm columns.
            let (qdd, _) = impedance.acceleration(&model, &qd, &reference, None);
            let (j, x) = (model.jacobian(), model.pose());
            let hm = model.h_m();
            let det = hm[0][0] * hm[1][1] - hm[0][1] * hm[1][0];
            let hm_inv = [
                [hm[1][1] / det, -hm[0][1] / det],
                [-hm[1][0] / det, hm[0][0] / det],
            ];
            let xd: [f64; 2] = core::array::from_fn(|i| (0..3).map(|k| j[i][k] * qd[k]).sum());
            let f: [f64; 2] = core::array::from_fn(|i| {
                damping[i] * -xd[i] + stiffness[i] * (reference.r[i] - x[i])
            });
            let jdqd = model.jacobian_dot_qd(&qd);
            for r in 0..2 {
                let mut expected = 0.0;
                for c in 0..2 {
                    let mut mob = 0.0;
                    for a in 0..2 {
                        for b in 0..2 {
                            mob += j[r][1 + a] * hm_inv[a][b] * j[c][1 + b];
                        }
                    }
                    expected += mob * f[c];
                }
                let got: f64 = (0..3).map(|k| j[r][k] * qdd[k]).sum::<f64>() + jdqd[r];
                assert!((got - expected).abs() < 1e-9 * (1.0 + expected.abs()));
            }
        }
    }

    #[test]
    fn baselines() {
        let mut rng = Rng::new(14);
        let config = config();
        for _ in 0..50 {
            let (q, qd) = random_state(&mut rng);
            let model = CartArm::new(&q);
            let reference = Reference {
                r: rng.array(-1.0, 1.0),
                rd: rng.array(-1.0, 1.0),
                rdd: rng.array(-1.0, 1.0),
            };
            // (5.1): J q̇_c = ṙ + K e, whatever the null-space velocity.
            let gain = [5.0, 7.0];
            let (v, _) = velocity_control(
                &config,
                &model,
                &qd,
                &reference,
                &gain,
                Some(&[1.0, -1.0, 0.5]),
            );
            let (j, x) = (model.jacobian(), model.pose());
            for i in 0..2 {
                let expected = reference.rd[i] + gain[i] * (reference.r[i] - x[i]);
                let got: f64 = (0..3).map(|k| j[i][k] * v[k]).sum();
                assert!((got - expected).abs() < 1e-9 * (1.0 + expected.abs()));
            }
            // (5.2): τ = H q̈_c + C q̇ + g with q̈_c from W = H; the plant's forward dynamics
            // under τ realise the task acceleration.
            let (tau, _) = torque_control(&config, &model, &qd, &reference, None);
            let qdd = forward_dynamics(&q, &qd, &tau);
            let jdqd = model.jacobian_dot_qd(&qd);
            for i in 0..2 {
                let xd: f64 = (0..3).map(|k| j[i][k] * qd[k]).sum();
                let expected = reference.rdd[i]
                    + 20.0 * (reference.rd[i] - xd)
                    + 100.0 * (reference.r[i] - x[i]);
                let got: f64 = (0..3).map(|k| j[i][k] * qdd[k]).sum::<f64>() + jdqd[i];
                assert!((got - expected).abs() < 1e-8 * (1.0 + expected.abs()));
            }
        }
    }

    #[test]
    fn limits_that_do_not_bind_leave_the_step_bit_for_bit() {
        // The cart's limits (testing.rs) are wide but for its 2.5 m/s² acceleration: where
        // none binds the command with every limit kept is the thesis controller's exactly;
        // where one does, it is reported and kept.
        let mut rng = Rng::new(15);
        let (mut free, mut bound) = (0, 0);
        for _ in 0..300 {
            let (q, qd) = random_state(&mut rng);
            let x = CartArm::new(&q).pose();
            let e: [f64; 2] = rng.array(-0.05, 0.05);
            let reference = Reference {
                r: [x[0] + e[0], x[1] + e[1]],
                rd: [0.0; 2],
                rdd: [0.0; 2],
            };
            let mut on = Controller::new(
                Config {
                    limits: Limits::ALL,
                    ..config()
                },
                [0.0],
            );
            let mut off = Controller::new(config(), [0.0]);
            let (a, b) = (
                on.step(&q, &qd, &reference, None, 0.002),
                off.step(&q, &qd, &reference, None, 0.002),
            );
            if a.status.limits.any() {
                bound += 1;
                for (x, limit) in a.acceleration.iter().zip(CartArm::ACCELERATION_LIMITS) {
                    assert!(x.abs() <= limit, "{a:?}");
                }
            } else {
                free += 1;
                assert_eq!(a.acceleration, b.acceleration);
                assert_eq!(a.arm_torque, b.arm_torque);
                assert_eq!(a.platform_velocity, b.platform_velocity);
            }
        }
        assert!(free > 50 && bound > 50, "{free} free, {bound} bound");
    }

    #[test]
    fn a_singular_state_is_damped_and_finite() {
        // The arm stretched (q3 = 0) and pointing straight up (q2 = π/2): the tip cannot move
        // vertically, J = [[1, −1.1, −0.5], [0, 0, 0]] has rank 1.
        let controller = Controller::new(config(), [0.0]);
        let model = CartArm::new(&[0.0, core::f64::consts::FRAC_PI_2, 0.0]);
        let reference = Reference {
            r: [0.5, 0.5],
            rd: [0.0; 2],
            rdd: [0.0; 2],
        };
        let (qdd, status) = controller.acceleration(&model, &[0.0; 3], &reference, None);
        assert!(status.singular);
        assert!(qdd.iter().all(|x| x.is_finite()));
    }
}

#[cfg(all(test, feature = "serde"))]
mod serde_tests {
    use super::*;

    #[test]
    fn config_and_references_round_trip_through_toml() {
        let config: Config<3, 2> = Config {
            kp: [1000.0, 900.5],
            kd: [160.0, 150.25],
            kn: [1.0, 2.0, 0.125],
            weight: WeightLaw {
                a: 50.0,
                b: 1.0,
                c: 5.0,
            },
            weighting: Weighting::DynamicallyConsistent,
            singular_threshold: 1e-4,
            impedance: Some(Impedance {
                stiffness: [400.0, 300.0],
                damping: [40.0, 30.0],
            }),
            posture: Posture {
                gain: 2.0,
                rest: [0.0, 0.5, -0.25],
            },
            heading: Heading {
                gain: 1.5,
                look_ahead: 2.0,
                bearing: 0.25,
            },
            hold: Hold {
                margin: 0.125,
                speed_factor: 3.0,
                damping: 12.5,
            },
            limits: Limits {
                torque: false,
                ..Limits::ALL
            },
            payload: Some(crate::Payload::new(
                0.5,
                [0.0, 0.25, 0.125],
                [[1e-3, 0.0, 0.0], [0.0, 2e-3, 0.0], [0.0, 0.0, 1e-3]],
            )),
        };
        let text = toml::to_string(&config).expect("serialises");
        assert!(text.contains("kn = [1.0, 2.0, 0.125]"), "{text}");
        let back: Config<3, 2> = toml::from_str(&text).expect("deserialises");
        assert_eq!(back, config);
        // Gains written by hand, as a user's file would hold them.
        let by_hand = "kp = [100, 100]\nkd = [20, 20]\nkn = [1, 1, 1]\nweighting = \"Thesis\"\nsingular_threshold = 0.0001\n\
                       [weight]\na = 0\nb = 1\nc = 0\n";
        let parsed: Config<3, 2> = toml::from_str(by_hand).expect("a hand-written config");
        assert_eq!(parsed.kn, [1.0; 3]);
        assert_eq!(parsed.impedance, None);
        // A file without `[hold]` gets the default hold; one that sets part of it, the default
        // for the rest.
        assert_eq!(parsed.hold, Hold::DEFAULT);
        let partial: Config<3, 2> =
            toml::from_str(&format!("{by_hand}[hold]\nmargin = 0.1\n")).expect("a partial hold");
        assert_eq!(
            partial.hold,
            Hold {
                margin: 0.1,
                ..Hold::DEFAULT
            }
        );
        // A list of the wrong length is an error, not a truncation.
        let wrong = by_hand.replace("kn = [1, 1, 1]", "kn = [1, 1]");
        let err = toml::from_str::<Config<3, 2>>(&wrong).expect_err("two entries for three joints");
        assert!(err.to_string().contains("a list of 3 numbers"), "{err}");
        let reference = Reference {
            r: [0.5, 0.25],
            rd: [0.0, 1.0],
            rdd: [2.0, 0.0],
        };
        let back: Reference<[f64; 2], 2> =
            toml::from_str(&toml::to_string(&reference).expect("serialises"))
                .expect("deserialises");
        assert_eq!(back, reference);
        let null = NullReference {
            phid: [0.1, 0.2, 0.3],
            phidd: [0.0; 3],
        };
        let back: NullReference<3> =
            toml::from_str(&toml::to_string(&null).expect("serialises")).expect("deserialises");
        assert_eq!(back, null);
    }
}

#[cfg(test)]
mod finite {
    //! "Finite inputs give finite outputs" (the crate's promise) over random states, singular
    //! ones included, every weighting and option.
    use super::*;
    use crate::testing::{CartArm, Rng};
    use crate::{
        braking_deceleration, inverse_terms, mobility_kappa, obstacle_velocity, saturate,
        torque_control, velocity_control,
    };

    fn all_finite(xs: &[f64]) -> bool {
        xs.iter().all(|x| x.is_finite())
    }

    #[test]
    fn every_algorithm_stays_finite_on_random_and_singular_states() {
        let mut rng = Rng::new(99);
        let singular = [0.0, core::f64::consts::PI, -core::f64::consts::PI];
        for case in 0..3000 {
            let mut q: [f64; 3] = rng.array(-10.0, 10.0);
            if case % 3 == 0 {
                // Stretched or folded elbows: J loses rank.
                q[2] = singular[case % singular.len()];
            }
            let qd: [f64; 3] = rng.array(-20.0, 20.0);
            let model = CartArm::new(&q);
            let config = Config {
                kp: rng.array(0.0, 1e4),
                kd: rng.array(0.0, 500.0),
                kn: rng.array(0.0, 100.0),
                weight: WeightLaw {
                    a: rng.uniform(0.0, 1e3),
                    b: rng.uniform(1e-6, 10.0),
                    c: rng.uniform(0.0, 50.0),
                },
                weighting: if case % 2 == 0 {
                    Weighting::Thesis
                } else {
                    Weighting::DynamicallyConsistent
                },
                singular_threshold: DEFAULT_SINGULAR_THRESHOLD,
                impedance: (case % 5 == 0).then(|| Impedance {
                    stiffness: rng.array(0.0, 1e4),
                    damping: rng.array(0.0, 1e3),
                }),
                posture: Posture {
                    gain: rng.uniform(0.0, 20.0),
                    rest: rng.array(-5.0, 5.0),
                },
                heading: Heading::OFF,
                hold: Hold::DEFAULT,
                limits: crate::Limits::OFF,
                payload: None,
            };
            let reference = Reference {
                r: rng.array(-5.0, 5.0),
                rd: rng.array(-5.0, 5.0),
                rdd: rng.array(-50.0, 50.0),
            };
            let null = NullReference {
                phid: rng.array(-5.0, 5.0),
                phidd: rng.array(-5.0, 5.0),
            };
            let mut controller = Combined::<CartArm, 3, 1, 2, 2>::new(config, [0.0]);
            let command = controller.step(&q, &qd, &reference, Some(&null), 0.002);
            assert!(
                all_finite(&command.acceleration)
                    && all_finite(&command.arm_torque)
                    && all_finite(&command.platform_velocity),
                "{q:?} {qd:?}: {command:?}"
            );
            let terms = inverse_terms(&config, &model, &qd);
            assert!(
                all_finite(terms.pinv.as_flattened())
                    && all_finite(terms.null.as_flattened())
                    && all_finite(terms.null_dot.as_flattened())
            );
            let (v, _) = velocity_control(
                &config,
                &model,
                &qd,
                &reference,
                &[5.0; 2],
                Some(&null.phid),
            );
            let (tau, _) = torque_control(&config, &model, &qd, &reference, None);
            assert!(all_finite(&v) && all_finite(&tau));
            let limit = rng.uniform(0.0, 2.0);
            let (s, _) = saturate(&v, &terms.null, &[-limit; 3], &[limit; 3]);
            assert!(all_finite(&s));
            let acc = braking_deceleration(&rng.array(-3.0, 3.0), &[3.15, 3.15]);
            let kappa = mobility_kappa(
                &rng.array(-2.0, 2.0),
                &rng.array(-3.0, 3.0),
                &rng.array(-1.0, 1.0),
                &acc,
                rng.uniform(0.0, 1.5),
            );
            assert!((0.0..=1.0).contains(&kappa));
            assert!(
                all_finite(&acc)
                    && all_finite(&obstacle_velocity(
                        &[rng.array(-0.5, 0.5), [0.0, 0.0]],
                        0.4,
                        0.1
                    ))
            );
        }
    }
}
