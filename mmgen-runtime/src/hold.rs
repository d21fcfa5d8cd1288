//! The safe hold: what [`Combined::step`] commands once a measurement could not be trusted.
//!
//! Before each step the measured state is checked against the model's limits
//! ([`Model::LOWER_LIMITS`] and the rest). The first bad measurement, or a command that came out
//! non-finite, latches a [`Fault`]; from then on, until [`Combined::reset`], every step returns
//! the hold instead of the combined law (3.2)–(3.8):
//!
//! - the arm: gravity compensation at the hold posture less a damping,
//!   `τ_m = g_m(q_h) − D q̇_m` with `D = k_d H_m(q_h)`, where `g_m` is the reduced model's arm
//!   gravity (2.10), (2.24) and `H_m = H22` the arm's inertia (2.11), and `q_h` the last
//!   measured posture that passed the checks;
//! - the platform: each entry of its velocity reference moves toward zero by at most
//!   `a_max·dt` per step, `a_max` its joint's acceleration limit;
//! - the commanded acceleration: zero.
//!
//! [`Hold`] says why this damping and this posture.

// Matrix algorithms read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use crate::combined::{Combined, Command, Status};
use crate::{Model, linalg};

/// The parameters of the safe hold, part of [`Config`](crate::Config) as its `hold`.
///
/// # Why `D = k_d H_m(q_h)`
/// Scaling the arm's own inertia at the hold posture makes `H_m⁻¹ D = k_d I`: every motion of
/// the arm decays as `e^{−k_d t}` whatever the coupling between its joints, for any robot, and
/// the damping only dissipates (`q̇ᵀ D q̇ = k_d q̇ᵀ H_m q̇ > 0`). The diagonal
/// `k_d diag(H_m)` would damp each joint alone, but the rates of its modes are `k_d` over the
/// eigenvalues of `diag(H_m)^{−½} H_m diag(H_m)^{−½}`, which spread with the coupling: the
/// slowest can be as low as `k_d / M`, and the fastest, unbounded for a strongly coupled arm,
/// can break the sampled loop's stability bound. With the full inertia that bound is
/// `k_d·dt < 2` for every robot (no overshoot for `k_d·dt ≤ 1`).
///
/// Because the decay is uniform, where the arm comes to rest has a closed form: with the arm
/// moving at `q̇_m` and the platform at `q̇_p` when the hold begins, integrating the arm rows
/// `H_pm q̈_p + H_m q̈_m = −k_d H_m q̇_m` of (2.24) until everything stops gives
/// `Δq_m = (q̇_m + H_m⁻¹ H_pm q̇_p) / k_d`, to first order (constant inertia, gravity still
/// balanced, no Coriolis terms) and whatever the platform's deceleration profile.
///
/// # Why the hold posture follows valid measurements, and has no stiffness
/// A valid measurement during the hold does not clear the fault, but it does become the hold
/// posture `q_h`. Compensating gravity at a posture frozen at the fault leaves the change of
/// gravity as the arm moves away uncompensated, and where that change pushes further away (a
/// raised arm) the damped arm falls, slowly but exponentially: near `q_h`,
/// `Δq̈_m = −H_m⁻¹ (∂g_m/∂q_m) Δq_m − k_d Δq̇_m`, which grows at about `μ / k_d` for each
/// negative eigenvalue `−μ` of `H_m⁻¹ ∂g_m/∂q_m`. The raised UR5 of the workspace's hold test,
/// so held, strays 0.21 rad within 1.5 s and still accelerates (held as it is, 0.073 rad,
/// where the first-order rest point predicts 0.072).
/// Compensating at the measured posture cancels gravity wherever the arm is, and the damping
/// brings it to rest near where it was. A wrong but plausible measurement costs at most the
/// difference of two gravity torques, a bounded, static error; a position servo to the
/// posture of the fault would act on the same measurement with a stiffness, so it is not
/// used.
///
/// # Degenerate values
/// A NaN `margin` or `speed_factor` fails every joint with a limit of that kind (the check
/// fails safe); a negative or NaN `damping` gives no damping rather than an energy source.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(default)
)]
pub struct Hold {
    /// How far (rad or m) a measured coordinate may lie beyond its position limit before it
    /// latches [`Fault::PositionLimit`]: room for the overshoot of a joint controlled near its
    /// limit. Default 0.05.
    pub margin: f64,
    /// A measured speed above this multiple of the joint's velocity limit latches
    /// [`Fault::SpeedLimit`]. Default 2.
    pub speed_factor: f64,
    /// The damping gain k_d of `D = k_d H_m(q_h)`, 1/s: the rate at which the arm's motion
    /// decays during the hold. Default 20 (a time constant of 50 ms; a motion of 1 rad/s comes
    /// to rest within 0.05 rad; sampled-time stable down to 10 Hz, without overshoot down to
    /// 20 Hz).
    pub damping: f64,
}

impl Hold {
    /// The defaults every emitted `CONFIG` holds: margin 0.05 (rad or m), speed factor 2,
    /// damping gain 20 /s.
    pub const DEFAULT: Hold = Hold {
        margin: 0.05,
        speed_factor: 2.0,
        damping: 20.0,
    };

    /// Only the non-finite checks, which cannot be turned off: no position or speed check (an
    /// infinite margin and speed factor), the default damping. For simulations that run a
    /// robot beyond its description's limits on purpose.
    pub const NON_FINITE_ONLY: Hold = Hold {
        margin: f64::INFINITY,
        speed_factor: f64::INFINITY,
        ..Hold::DEFAULT
    };
}

impl Default for Hold {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Why the controller holds. Joints are 0-based indices into `q`, the platform's P first.
///
/// Checks run in the order of the variants, every joint for one check before the next
/// check, and the first failure is the fault: a NaN in `q` is reported as such even when
/// `q̇` is bad too. A non-finite value is not carried in the variant, so that no output of
/// the controller is ever NaN.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Fault {
    /// The measured coordinate `q[joint]` was NaN or ±∞.
    NonFinitePosition {
        /// The joint, 0-based.
        joint: usize,
    },
    /// The measured velocity `q̇[joint]` was NaN or ±∞.
    NonFiniteVelocity {
        /// The joint, 0-based.
        joint: usize,
    },
    /// The measured coordinate `q[joint] = value` (rad or m) lay below the joint's lower limit
    /// or above its upper limit by more than [`Hold::margin`].
    PositionLimit {
        /// The joint, 0-based.
        joint: usize,
        /// The measured coordinate, rad or m.
        value: f64,
    },
    /// The measured velocity `q̇[joint] = value` (rad/s or m/s) exceeded
    /// [`Hold::speed_factor`] times the joint's velocity limit in magnitude.
    SpeedLimit {
        /// The joint, 0-based.
        joint: usize,
        /// The measured velocity, rad/s or m/s.
        value: f64,
    },
    /// The measurement passed every check, but the command computed from it was not finite:
    /// a non-finite reference, null-space reference, `dt`, gain or platform velocity
    /// reference. The hold posture is that measurement's.
    NonFiniteCommand,
}

/// The hold's state inside [`Combined`]: the latched fault and what the hold applies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Latch<const N: usize, const M: usize> {
    fault: Option<Fault>,
    /// q of the last step whose measurement passed the checks.
    last_valid: Option<[f64; N]>,
    /// `g_m(q_h)` (2.10) at the hold posture, while holding.
    gravity: [f64; M],
    /// `k_d H_m(q_h)` at the hold posture, while holding; zero without damping.
    damping: [[f64; M]; M],
    /// q_h, the hold posture, while holding: the body frame of the platform's braking command.
    posture: [f64; N],
}

impl<const N: usize, const M: usize> Latch<N, M> {
    /// No fault, no valid measurement yet.
    pub(crate) const fn new() -> Self {
        Self {
            fault: None,
            last_valid: None,
            gravity: [0.0; M],
            damping: [[0.0; M]; M],
            posture: [0.0; N],
        }
    }
}

/// The first check the measurement `(q, qd)` fails against the limits of `S`, if any.
fn check<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    hold: &Hold,
    q: &[f64; N],
    qd: &[f64; N],
) -> Option<Fault>
where
    S: Model<N, P, M, T>,
{
    if let Some(joint) = q.iter().position(|x| !x.is_finite()) {
        return Some(Fault::NonFinitePosition { joint });
    }
    if let Some(joint) = qd.iter().position(|x| !x.is_finite()) {
        return Some(Fault::NonFiniteVelocity { joint });
    }
    // An infinite limit is none.
    let (lower, upper) = (S::LOWER_LIMITS, S::UPPER_LIMITS);
    for joint in 0..N {
        let value = q[joint];
        let lo = if lower[joint].is_finite() {
            lower[joint] - hold.margin
        } else {
            f64::NEG_INFINITY
        };
        let hi = if upper[joint].is_finite() {
            upper[joint] + hold.margin
        } else {
            f64::INFINITY
        };
        if outside(value, lo, hi) {
            return Some(Fault::PositionLimit { joint, value });
        }
    }
    let velocity = S::VELOCITY_LIMITS;
    for joint in 0..N {
        let value = qd[joint];
        let bound = hold.speed_factor * velocity[joint];
        if velocity[joint].is_finite() && outside(value, -bound, bound) {
            return Some(Fault::SpeedLimit { joint, value });
        }
    }
    None
}

/// Whether `x` lies outside `[lo, hi]`; a NaN bound counts as outside, so that a NaN margin
/// or speed factor fails the check rather than passing everything.
fn outside(x: f64, lo: f64, hi: f64) -> bool {
    use core::cmp::Ordering::{Equal, Greater, Less};
    !matches!(
        (x.partial_cmp(&lo), x.partial_cmp(&hi)),
        (Some(Greater | Equal), Some(Less | Equal))
    )
}

/// The posture to hold when no measurement was ever valid: the measured `q` moved into the
/// position limits, with a non-finite coordinate taken as 0 (moved into the limits too).
/// Exact in every joint that measured well; a guess in the others, which is still better for
/// a gravity-loaded arm than no compensation at all (that lets it fall for certain).
fn fallback_posture<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    q: &[f64; N],
) -> [f64; N]
where
    S: Model<N, P, M, T>,
{
    // `max`/`min` rather than `clamp`: no panic on inconsistent limits, and NaN-free.
    core::array::from_fn(|i| {
        let x = if q[i].is_finite() { q[i] } else { 0.0 };
        x.max(S::LOWER_LIMITS[i]).min(S::UPPER_LIMITS[i])
    })
}

/// One platform velocity entry `v` after a step `dt` of braking at `a_max`: toward zero by
/// `a_max·dt`, not past it. At once when `a_max` is not a positive finite number (no limit:
/// the platform's own loop brakes as hard as it can), when `v` is not finite, or when `dt` is
/// NaN or negative (no time to rate-limit by).
fn brake(v: f64, a_max: f64, dt: f64) -> f64 {
    if !(v.is_finite() && a_max.is_finite() && a_max > 0.0 && dt >= 0.0) {
        return 0.0;
    }
    let step = a_max * dt;
    if v.abs() <= step {
        0.0
    } else {
        v - step.copysign(v)
    }
}

impl<S, const N: usize, const P: usize, const M: usize, const T: usize> Combined<S, N, P, M, T>
where
    S: Model<N, P, M, T>,
{
    /// The latched fault, if the controller is holding.
    #[must_use]
    pub fn fault(&self) -> Option<Fault> {
        self.latch.fault
    }

    /// The joint coordinates of the last step whose measurement passed the checks (rad or m),
    /// during a hold too: the posture the hold compensates gravity at.
    #[must_use]
    pub fn last_valid(&self) -> Option<&[f64; N]> {
        self.latch.last_valid.as_ref()
    }

    /// Clears a latched fault: the next step runs the combined law again if its measurement
    /// passes. Everything else is kept: the platform velocity reference goes on from where the
    /// hold's braking left it (zero once stopped), so the command stays continuous; set
    /// [`platform_velocity`](Combined::platform_velocity) to start from elsewhere.
    pub fn reset(&mut self) {
        self.latch.fault = None;
    }

    /// The hold's command if a fault is latched or the measurement `(q, qd)` latches one now;
    /// otherwise `None`. A measurement that passes is recorded as the last valid posture, and
    /// during a hold becomes the hold posture.
    pub(crate) fn hold_if_faulted(
        &mut self,
        q: &[f64; N],
        qd: &[f64; N],
        dt: f64,
    ) -> Option<Command<S::PlatformCommand, N, M>> {
        let found = check::<S, N, P, M, T>(&self.config.hold, q, qd);
        if found.is_none() {
            self.latch.last_valid = Some(*q);
        }
        match (self.latch.fault, found) {
            (None, None) => return None,
            (None, Some(fault)) => self.latch_fault(fault, q),
            // The first fault stays; a valid measurement moves the hold posture.
            (Some(_), None) => self.hold_at(q),
            (Some(_), Some(_)) => {}
        }
        Some(self.hold(qd, dt))
    }

    /// `command` if it is finite, after committing its platform velocity reference; otherwise
    /// the hold, latched as [`Fault::NonFiniteCommand`] at the (valid) measurement `q`.
    pub(crate) fn commit_or_hold(
        &mut self,
        command: Command<S::PlatformCommand, N, M>,
        q: &[f64; N],
        qd: &[f64; N],
        dt: f64,
    ) -> Command<S::PlatformCommand, N, M> {
        let finite = command
            .arm_torque
            .iter()
            .chain(&command.acceleration)
            .chain(command.platform_velocity.as_ref())
            .chain(command.platform_velocity_body.as_ref())
            .all(|x| x.is_finite());
        if finite {
            self.platform_velocity = command.platform_velocity;
            return command;
        }
        self.latch_fault(Fault::NonFiniteCommand, q);
        self.hold(qd, dt)
    }

    /// Latches `fault` and holds at the last valid posture, or at the fallback posture built
    /// from `q` if none was ever valid.
    fn latch_fault(&mut self, fault: Fault, q: &[f64; N]) {
        let posture = match self.latch.last_valid {
            Some(valid) => valid,
            None => fallback_posture::<S, N, P, M, T>(q),
        };
        self.latch.fault = Some(fault);
        self.hold_at(&posture);
    }

    /// Fixes what the hold applies: `g_m` and `k_d H_m` at `posture`.
    fn hold_at(&mut self, posture: &[f64; N]) {
        let model = self.model_at(posture);
        // g_m (2.10): the reduced model's arm torques (2.24) at rest.
        // A payload's weight is compensated too, unless the payload itself is not finite (the
        // fault may be its doing): then the robot's own gravity is.
        let payload = self
            .config
            .payload
            .as_ref()
            .filter(|p| p.parameters.iter().all(|x| x.is_finite()));
        let gravity = crate::payload::arm_torque(&model, payload, &[0.0; N], &[0.0; N]);
        let k_d = self.config.hold.damping;
        let mut damping = [[0.0; M]; M];
        if k_d > 0.0 {
            let h_m = crate::payload::h_m(&model, payload);
            for r in 0..M {
                for c in 0..M {
                    damping[r][c] = k_d * h_m[r][c];
                }
            }
        }
        // A posture that breaks the model (only absurd finite coordinates can) gives no
        // compensation in the joints it breaks and no damping, rather than a non-finite torque.
        let gravity = gravity.map(|g| if g.is_finite() { g } else { 0.0 });
        if !damping.as_flattened().iter().all(|d| d.is_finite()) {
            damping = [[0.0; M]; M];
        }
        self.latch = Latch {
            gravity,
            damping,
            posture: *posture,
            ..self.latch
        };
    }

    /// The hold's command for this step: `τ_m = g_m(q_h) − k_d H_m(q_h) q̇_m` (no damping when
    /// any entry of `qd` is not finite), the platform braking, zero acceleration.
    fn hold(&mut self, qd: &[f64; N], dt: f64) -> Command<S::PlatformCommand, N, M> {
        let mut arm_torque = self.latch.gravity;
        if qd.iter().all(|x| x.is_finite()) {
            // The velocity is clamped to what passes the speed check, which bounds the damping
            // torque when q̇ is over the limit (perhaps a glitch) and still opposes the motion.
            let qd_m: [f64; M] = core::array::from_fn(|i| {
                let bound = self.config.hold.speed_factor * S::VELOCITY_LIMITS[P + i];
                if bound >= 0.0 {
                    qd[P + i].max(-bound).min(bound)
                } else {
                    qd[P + i]
                }
            });
            let damped = linalg::sub(&arm_torque, &linalg::mat_vec(&self.latch.damping, &qd_m));
            // An absurd finite velocity on a joint without a limit can overflow.
            if damped.iter().all(|t| t.is_finite()) {
                arm_torque = damped;
            }
        }
        let a_max = S::ACCELERATION_LIMITS;
        for (i, v) in self.platform_velocity.as_mut().iter_mut().enumerate() {
            // Entry i brakes at joint i's limit: a platform commanded in its joint coordinates.
            let limit = if i < P { a_max[i] } else { f64::INFINITY };
            *v = brake(*v, limit, dt);
        }
        Command {
            platform_velocity: self.platform_velocity,
            // In the body frame of the hold posture, the last that measured well.
            platform_velocity_body: self
                .model_at(&self.latch.posture)
                .platform_body_velocity(&self.platform_velocity),
            arm_torque,
            acceleration: [0.0; N],
            status: Status {
                singular: false,
                weight_clamped: false,
                k: 0.0,
                fault: self.latch.fault,
                limits: crate::limits::LimitStatus::NONE,
            },
        }
    }
}

#[cfg(test)]
mod tests {
    //! The hold on the hand-written cart with its 2R arm ([`crate::testing::CartArm`]), whose
    //! limits are positions `[−11, 12]`, `[−10.5, 10.75]`, `[−10.25, 10.5]`, speeds 12, 10.5,
    //! 11 and the cart's acceleration 2.5. Expected torques are built from the model's full
    //! gravity vector and mass matrix, not from `arm_torque` and `h_m` that the hold uses.
    use super::*;
    use crate::testing::{CartArm, config};
    use crate::{Config, Reference};

    type Controller = Combined<CartArm, 3, 1, 2, 2>;

    const Q0: [f64; 3] = [0.2, 0.5, 1.2];
    const QD0: [f64; 3] = [0.3, -0.4, 0.6];
    const DT: f64 = 0.01;

    fn reference() -> Reference<[f64; 2], 2> {
        let x = CartArm::new(&Q0).pose();
        Reference {
            r: [x[0] + 0.05, x[1] - 0.02],
            rd: [0.0; 2],
            rdd: [0.0; 2],
        }
    }

    /// A controller that has seen one valid step at (Q0, QD0).
    fn started() -> Controller {
        let mut controller = Controller::new(config(), [0.0]);
        let command = controller.step(&Q0, &QD0, &reference(), None, DT);
        assert_eq!(command.status.fault, None);
        controller
    }

    /// `g_m(q) − 20 · H22(q) · q̇_m`, from the full model's g and H (rows and columns 1, 2).
    fn expected_torque(q: &[f64; 3], qd_m: Option<[f64; 2]>) -> [f64; 2] {
        let model = CartArm::new(q);
        let (g, h) = (model.gravity(), model.mass_matrix());
        core::array::from_fn(|i| {
            let damping = qd_m.map_or(0.0, |v| 20.0 * (h[1 + i][1] * v[0] + h[1 + i][2] * v[1]));
            g[1 + i] - damping
        })
    }

    fn assert_close(got: &[f64; 2], want: &[f64; 2]) {
        for i in 0..2 {
            assert!(
                (got[i] - want[i]).abs() < 1e-12 * (1.0 + want[i].abs()),
                "{got:?} vs {want:?}"
            );
        }
    }

    fn all_finite<C: AsRef<[f64]>>(command: &Command<C, 3, 2>) -> bool {
        command
            .arm_torque
            .iter()
            .chain(&command.acceleration)
            .chain(command.platform_velocity.as_ref())
            .chain([&command.status.k])
            .all(|x| x.is_finite())
    }

    #[test]
    fn a_non_finite_entry_latches_its_fault_and_holds_the_last_valid_posture() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for joint in 0..3 {
                // In q: the damping uses the (finite) measured velocity.
                let mut controller = started();
                let (mut q, qd) = ([0.9, -0.3, 0.4], [0.1, 0.2, -0.3]);
                q[joint] = bad;
                let command = controller.step(&q, &qd, &reference(), None, DT);
                assert_eq!(
                    command.status.fault,
                    Some(Fault::NonFinitePosition { joint })
                );
                assert_eq!(controller.fault(), command.status.fault);
                assert_close(
                    &command.arm_torque,
                    &expected_torque(&Q0, Some([0.2, -0.3])),
                );
                assert_eq!(command.acceleration, [0.0; 3]);
                assert!(all_finite(&command), "{command:?}");
                // In q̇: no damping at all.
                let mut controller = started();
                let mut qd = [0.1, 0.2, -0.3];
                qd[joint] = bad;
                let command = controller.step(&[0.9, -0.3, 0.4], &qd, &reference(), None, DT);
                assert_eq!(
                    command.status.fault,
                    Some(Fault::NonFiniteVelocity { joint })
                );
                assert_close(&command.arm_torque, &expected_torque(&Q0, None));
                assert!(all_finite(&command), "{command:?}");
            }
        }
        // Both bad: the position is reported.
        let command = started().step(
            &[0.0, f64::NAN, 0.0],
            &[f64::NAN; 3],
            &reference(),
            None,
            DT,
        );
        assert_eq!(
            command.status.fault,
            Some(Fault::NonFinitePosition { joint: 1 })
        );
    }

    #[test]
    fn a_position_beyond_the_margin_latches_and_one_within_does_not() {
        let lower = [-11.0, -10.5, -10.25];
        let upper = [12.0, 10.75, 10.5];
        for joint in 0..3 {
            for (limit, outward) in [(lower[joint], -1.0), (upper[joint], 1.0)] {
                // 0.04 past the limit is within the 0.05 margin: the combined law runs.
                let mut q = Q0;
                q[joint] = limit + outward * 0.04;
                let mut controller = started();
                let command = controller.step(&q, &QD0, &reference(), None, DT);
                assert_eq!(command.status.fault, None, "joint {joint} at {}", q[joint]);
                let (qdd, _) = controller.acceleration(&CartArm::new(&q), &QD0, &reference(), None);
                assert_eq!(command.acceleration, qdd);
                // 0.06 past it is not.
                q[joint] = limit + outward * 0.06;
                let mut controller = started();
                let command = controller.step(&q, &QD0, &reference(), None, DT);
                assert_eq!(
                    command.status.fault,
                    Some(Fault::PositionLimit {
                        joint,
                        value: q[joint]
                    })
                );
                assert_close(
                    &command.arm_torque,
                    &expected_torque(&Q0, Some([-0.4, 0.6])),
                );
            }
        }
    }

    #[test]
    fn a_speed_over_twice_the_limit_latches_and_the_damping_is_clamped() {
        let limit = [12.0, 10.5, 11.0];
        for joint in 0..3 {
            for sign in [1.0, -1.0] {
                // Exactly twice the limit passes.
                let mut qd = QD0;
                qd[joint] = sign * 2.0 * limit[joint];
                let mut controller = started();
                let command = controller.step(&Q0, &qd, &reference(), None, DT);
                assert_eq!(command.status.fault, None);
                qd[joint] = sign * (2.0 * limit[joint] + 0.01);
                let mut controller = started();
                let command = controller.step(&Q0, &qd, &reference(), None, DT);
                assert_eq!(
                    command.status.fault,
                    Some(Fault::SpeedLimit {
                        joint,
                        value: qd[joint]
                    })
                );
                // The damping sees the speed at the bound, 2 × the limit, with its sign.
                let mut qd_m = [qd[1], qd[2]];
                if joint > 0 {
                    qd_m[joint - 1] = sign * 2.0 * limit[joint];
                }
                assert_close(&command.arm_torque, &expected_torque(&Q0, Some(qd_m)));
            }
        }
    }

    #[test]
    fn the_platform_brakes_at_its_deceleration_limit_then_stays_still() {
        // 2.5 m/s² over 1/64 s: 0.0390625 m/s per step, from 0.3125 m/s to rest in 8 steps
        // (binary fractions, so the steps are exact).
        let dt = 1.0 / 64.0;
        for v0 in [0.3125, -0.3125] {
            let mut controller = started();
            controller.platform_velocity = [v0];
            for step in 1..=30 {
                // The fault at the first step; valid measurements after it.
                let q = if step == 1 { [f64::NAN; 3] } else { Q0 };
                let command = controller.step(&q, &QD0, &reference(), None, dt);
                let v = command.platform_velocity[0];
                assert_eq!(controller.platform_velocity, [v]);
                let expected = v0.signum() * (v0.abs() - 0.0390625 * f64::from(step)).max(0.0);
                assert_eq!(v, expected, "step {step}");
            }
        }
        // Not past zero: 0.05 m/s stops in two steps, the second smaller than the limit.
        let mut controller = started();
        controller.platform_velocity = [0.05];
        let first = controller.step(&[f64::NAN; 3], &QD0, &reference(), None, dt);
        assert_eq!(first.platform_velocity, [0.05 - 0.0390625]);
        let second = controller.step(&Q0, &QD0, &reference(), None, dt);
        assert_eq!(second.platform_velocity, [0.0]);
        // A non-finite reference velocity, or a NaN or negative dt: at once.
        for (v0, dt) in [
            (f64::NAN, DT),
            (0.3, f64::NAN),
            (0.3, -DT),
            (0.3, f64::INFINITY),
        ] {
            let mut controller = started();
            controller.platform_velocity = [v0];
            let command = controller.step(&[f64::NAN; 3], &QD0, &reference(), None, dt);
            assert_eq!(command.platform_velocity, [0.0]);
        }
        // dt = 0: no time, no change.
        let mut controller = started();
        controller.platform_velocity = [0.3];
        let command = controller.step(&[f64::NAN; 3], &QD0, &reference(), None, 0.0);
        assert_eq!(command.platform_velocity, [0.3]);
    }

    #[test]
    fn the_latch_holds_across_valid_steps_until_reset() {
        let mut controller = started();
        let command = controller.step(&[f64::NAN, 0.0, 0.0], &QD0, &reference(), None, DT);
        let fault = Some(Fault::NonFinitePosition { joint: 0 });
        assert_eq!(command.status.fault, fault);
        assert_close(
            &command.arm_torque,
            &expected_torque(&Q0, Some([-0.4, 0.6])),
        );
        // Valid measurements do not clear it; each becomes the hold posture.
        for k in 0..5 {
            let q1 = [0.4, 0.1 + 0.01 * f64::from(k), 0.9];
            let command = controller.step(&q1, &QD0, &reference(), None, DT);
            assert_eq!(command.status.fault, fault);
            assert_close(
                &command.arm_torque,
                &expected_torque(&q1, Some([-0.4, 0.6])),
            );
            assert_eq!(controller.last_valid(), Some(&q1));
        }
        let q1 = [0.4, 0.1, 0.9];
        controller.step(&q1, &QD0, &reference(), None, DT);
        // A later bad measurement neither replaces the first fault nor moves the posture: the
        // damping sees the speed clamped to twice the limit, 21 rad/s.
        let command = controller.step(&[0.0; 3], &[0.0, 100.0, 0.0], &reference(), None, DT);
        assert_eq!(command.status.fault, fault);
        assert_close(
            &command.arm_torque,
            &expected_torque(&q1, Some([21.0, 0.0])),
        );
        assert_eq!(controller.last_valid(), Some(&q1));
        controller.reset();
        assert_eq!(controller.fault(), None);
        // The combined law again, from the braked platform velocity reference.
        let v = controller.platform_velocity[0];
        let command = controller.step(&q1, &QD0, &reference(), None, DT);
        assert_eq!(command.status.fault, None);
        let model = CartArm::new(&q1);
        let (qdd, _) = controller.acceleration(&model, &QD0, &reference(), None);
        assert_eq!(command.acceleration, qdd);
        assert_eq!(command.arm_torque, model.arm_torque(&QD0, &qdd));
        assert_eq!(command.platform_velocity, [v + qdd[0] * DT]);
        assert_eq!(controller.last_valid(), Some(&q1));
        // A new fault holds the newest valid posture.
        let command = controller.step(&[0.0; 3], &[f64::NAN; 3], &reference(), None, DT);
        assert_close(&command.arm_torque, &expected_torque(&q1, None));
    }

    #[test]
    fn with_no_valid_measurement_ever_the_measurement_moved_into_the_limits_is_held() {
        // q1 non-finite → 0, q3 = 20 beyond 10.5 → 10.5; q2 as measured.
        let mut controller = Controller::new(config(), [0.0]);
        let command = controller.step(&[f64::NAN, 0.3, 20.0], &QD0, &reference(), None, DT);
        assert_eq!(
            command.status.fault,
            Some(Fault::NonFinitePosition { joint: 0 })
        );
        assert_eq!(controller.last_valid(), None);
        assert_close(
            &command.arm_torque,
            &expected_torque(&[0.0, 0.3, 10.5], Some([-0.4, 0.6])),
        );
        // 0 outside a joint's limits is moved into them as well.
        let mut controller = Controller::new(config(), [0.0]);
        let command = controller.step(
            &[0.0, f64::INFINITY, -30.0],
            &[0.0; 3],
            &reference(),
            None,
            DT,
        );
        assert_close(
            &command.arm_torque,
            &expected_torque(&[0.0, 0.0, -10.25], Some([0.0; 2])),
        );
    }

    #[test]
    fn a_non_finite_command_from_a_valid_measurement_latches_too() {
        let mut controller = started();
        let v = controller.platform_velocity;
        let mut bad = reference();
        bad.r[0] = f64::NAN;
        let q1 = [0.4, 0.1, 0.9];
        let command = controller.step(&q1, &QD0, &bad, None, DT);
        assert_eq!(command.status.fault, Some(Fault::NonFiniteCommand));
        // The measurement was valid: it is the hold posture; the NaN never reached the
        // platform velocity reference, which brakes from its last value.
        assert_eq!(controller.last_valid(), Some(&q1));
        assert_close(
            &command.arm_torque,
            &expected_torque(&q1, Some([-0.4, 0.6])),
        );
        let braked = (v[0].abs() - 0.025).max(0.0).copysign(v[0]);
        assert!((command.platform_velocity[0] - braked).abs() < 1e-15);
        // So does a NaN dt.
        let mut controller = started();
        let command = controller.step(&Q0, &QD0, &reference(), None, f64::NAN);
        assert_eq!(command.status.fault, Some(Fault::NonFiniteCommand));
        assert!(all_finite(&command));
    }

    #[test]
    fn non_finite_only_checks_nothing_else() {
        let config = Config {
            hold: Hold::NON_FINITE_ONLY,
            ..config()
        };
        let mut controller = Controller::new(config, [0.0]);
        let command = controller.step(&[100.0, 0.5, 1.2], &[500.0; 3], &reference(), None, DT);
        assert_eq!(command.status.fault, None);
        let command = controller.step(&Q0, &[0.0, f64::NAN, 0.0], &reference(), None, DT);
        assert_eq!(
            command.status.fault,
            Some(Fault::NonFiniteVelocity { joint: 1 })
        );
        // Without the speed check the damping is not clamped: a velocity that overflows it
        // leaves gravity compensation alone rather than an infinite torque.
        let command = controller.step(&Q0, &[0.0, 1e308, 0.0], &reference(), None, DT);
        assert_close(&command.arm_torque, &expected_torque(&Q0, None));
    }

    #[test]
    fn a_nan_margin_or_speed_factor_fails_safe() {
        for hold in [
            Hold {
                margin: f64::NAN,
                ..Hold::DEFAULT
            },
            Hold {
                speed_factor: f64::NAN,
                ..Hold::DEFAULT
            },
        ] {
            let mut controller = Controller::new(Config { hold, ..config() }, [0.0]);
            let command = controller.step(&Q0, &QD0, &reference(), None, DT);
            let expected = if hold.margin.is_nan() {
                Fault::PositionLimit {
                    joint: 0,
                    value: Q0[0],
                }
            } else {
                Fault::SpeedLimit {
                    joint: 0,
                    value: QD0[0],
                }
            };
            assert_eq!(command.status.fault, Some(expected));
            assert!(all_finite(&command));
        }
    }

    #[test]
    fn a_negative_or_nan_damping_gain_gives_no_damping() {
        for damping in [-5.0, f64::NAN] {
            let mut controller = Controller::new(
                Config {
                    hold: Hold {
                        damping,
                        ..Hold::DEFAULT
                    },
                    ..config()
                },
                [0.0],
            );
            controller.step(&Q0, &QD0, &reference(), None, DT);
            let command = controller.step(&[f64::NAN; 3], &QD0, &reference(), None, DT);
            assert_close(&command.arm_torque, &expected_torque(&Q0, None));
        }
    }

    #[test]
    fn every_output_is_finite_for_any_input() {
        // Random sequences of measurements, references and periods, a share of them garbage.
        let mut rng = crate::testing::Rng::new(5);
        let specials = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e300,
            -1e300,
            0.0,
        ];
        let garbage = |rng: &mut crate::testing::Rng, x: f64| {
            if rng.uniform(0.0, 1.0) < 0.05 {
                specials[(rng.uniform(0.0, 6.0) as usize).min(5)]
            } else {
                x
            }
        };
        let (mut faults, mut holds) = (0, 0);
        for _ in 0..200 {
            let mut controller = Controller::new(config(), [garbage(&mut rng, 0.0)]);
            for _ in 0..20 {
                let q: [f64; 3] = core::array::from_fn(|_| {
                    let x = rng.uniform(-12.0, 12.0);
                    garbage(&mut rng, x)
                });
                let qd: [f64; 3] = core::array::from_fn(|_| {
                    let x = rng.uniform(-25.0, 25.0);
                    garbage(&mut rng, x)
                });
                let r = [rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)];
                let reference = Reference {
                    r: [garbage(&mut rng, r[0]), garbage(&mut rng, r[1])],
                    rd: [garbage(&mut rng, 0.0), 0.0],
                    rdd: [0.0, garbage(&mut rng, 0.0)],
                };
                let dt = garbage(&mut rng, 0.002);
                let command = controller.step(&q, &qd, &reference, None, dt);
                assert!(all_finite(&command), "{q:?} {qd:?} {dt}: {command:?}");
                if command.status.fault.is_some() {
                    holds += 1;
                }
                if rng.uniform(0.0, 1.0) < 0.1 {
                    if controller.fault().is_some() {
                        faults += 1;
                    }
                    controller.reset();
                }
            }
        }
        assert!(faults > 50 && holds > 500, "{faults} faults, {holds} holds");
    }
}
