//! The controller of mmgen's mobile-manipulator crates, written once for every robot: the
//! combined velocity/torque control of D. Omrčen, *Combined velocity and torque control of a
//! mobile robotic manipulator* (Univ. of Ljubljana, 2005), chapters 3–4, and the baselines of
//! chapter 5.
//!
//! Each crate that mmgen emits (or each `mobile_manipulator!` expansion) holds only what is
//! specific to its robot: the exact model functions, a `State` implementing [`Model`], the
//! description's constants, and aliases of this crate's types with the robot's dimensions
//! (`xr4000_arm4::Combined` is `Combined<xr4000_arm4::State, 7, 3, 4, 2>`). Everything here is
//! generic over those dimensions: `N = P + M` joints (`P` platform, `M` arm) and `T` task
//! coordinates.
//!
//! | thesis | here |
//! |---|---|
//! | (2.6), (2.24) forward dynamics | [`forward_dynamics`], [`arm_acceleration`] |
//! | (3.2)–(3.8) combined control | [`Combined`], [`Config`], [`Reference`], [`NullReference`], [`Command`] |
//! | (3.4) null-space posture law | [`Posture`] |
//! | (2.3), (3.3) task pose and error | [`TaskError`]: a point `[f64; T]`, [`PlanarPose`], [`Pose`]; [`rotation`] |
//! | (3.5)–(3.6) weighted inverse, exact `Ṅ` | [`inverse_terms`] |
//! | (3.2.2) impedance | [`Impedance`] |
//! | (4.1) platform obstacles | [`obstacle_velocity`] |
//! | (4.2)–(4.3), (3.19) weight | [`WeightLaw`], [`Weighting`] |
//! | (4.4)–(4.10) saturation | [`saturate`], [`acceleration_limits`]; in [`Combined::step`]: [`Limits`], [`LimitStatus`] |
//! | (4.11)–(4.13) mobility region | [`mobility_kappa`], [`braking_deceleration`] |
//! | (5.1), (5.2) baselines | [`velocity_control`], [`torque_control`] |
//! | (5.2.1) friction | [`Friction`], [`friction_compensation`] |
//! | — differential-drive platforms: the model in u, `q̇ = T(q) u`; the heading law | [`Differential`], [`Drive`], [`Heading`] |
//! | — the safe hold on a bad measurement | [`Combined::step`], [`Hold`], [`Fault`] |
//!
//! `#![no_std]`, no allocation, no `unsafe`, no panics: every loop runs over compile-time
//! dimensions, a near-singular `J W⁻¹ Jᵀ` is damped rather than inverted (and reported in
//! [`Status`]), and finite inputs give finite outputs; [`Combined::step`]'s outputs are finite
//! for any input.
//!
//! # Limits
//! [`Combined::step`] keeps the model's position, velocity, acceleration and torque limits
//! ([`Config::limits`], [`Limits::ALL`] in every emitted `CONFIG`):
//!
//! 1. each joint's acceleration for the next period is bounded so that, with the command
//!    held over the period, it stays within its velocity and acceleration limits and can
//!    still stop before its position limits at every later sample (the discrete-time
//!    viability of A. Del Prete, RA-L 2018: [`limits`]);
//! 2. the arm's torque limits are linear bounds on the same accelerations through the
//!    model's arm rows (3.8), `τ = [H_pm H_m] q̈ + C_pmm q̇ + g_m`;
//! 3. the law's acceleration is brought within them by the saturation in the null space
//!    (F. Flacco, A. De Luca, O. Khatib, T-RO 2015): limits that bind are held at their
//!    bounds and the task is kept through what is left of the null space, the secondary
//!    acceleration (posture law or null reference) giving way first, then the task scaled —
//!    the thesis's (4.4)–(4.10), with the task rather than the whole command scaled.
//!
//! [`Status::limits`] reports the task's scale, the secondary's, and every active limit.
//! A state that breaks a limit already (a joint started past it, or moving towards it too
//! fast to stop) is braked at the acceleration limit; limits that conflict at a state are
//! the last resort, clamped and reported. [`Limits::OFF`] is the thesis's controller.
//!
//! # The safe hold
//! [`Combined::step`] does not trust a measurement blindly. A non-finite entry of `q` or `q̇`,
//! a coordinate beyond its position limits by more than [`Hold::margin`], a speed above
//! [`Hold::speed_factor`] (2) times its velocity limit, or a command that comes out non-finite
//! latches a [`Fault`] (reported in [`Status::fault`]). Until [`Combined::reset`] the step then
//! returns the hold, whatever it measures:
//!
//! - the arm keeps still under gravity compensation at the last valid posture `q_h`, damped:
//!   `τ_m = g_m(q_h) − k_d H_m(q_h) q̇_m` ((2.10), (2.11); [`Hold`] says why this D), without
//!   the damping when `q̇` is not finite;
//! - the platform velocity reference brakes to zero at the platform joints' acceleration
//!   limits (`a_max·dt` per step; at once where there is no finite limit);
//! - the commanded acceleration is zero.
//!
//! The limits are the model's: [`Model::LOWER_LIMITS`], [`Model::UPPER_LIMITS`],
//! [`Model::VELOCITY_LIMITS`] and [`Model::ACCELERATION_LIMITS`], which each emitted crate fills
//! from its description (±∞, no check, where it gives none: a robot without limits has only the
//! non-finite checks). `Combined::new(CONFIG, …)` therefore holds safely by default; the margin,
//! the speed factor and `k_d` are [`Config::hold`], [`Hold::DEFAULT`] in every emitted `CONFIG`.
//! [`Combined::step`] documents every case; the baselines [`velocity_control`] and
//! [`torque_control`] are single evaluations without it.
//!
//! # Features
//! - `macros`: `mobile_manipulator!(path = "robot.toml", mod = arm)`, the emitted model inside
//!   your crate, with this crate as its only dependency.
//! - `std`: std's sine and square root instead of `libm`'s. Cargo unifies features: one crate
//!   of a build enabling it changes the last bits of every robot's results in that build.
//! - `nalgebra`: `convert`, the row-major arrays to and from `SMatrix`/`SVector`.
//! - `serde`: `Serialize`/`Deserialize` for [`Config`] and the reference types.

#![cfg_attr(not(any(feature = "std", test)), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod baselines;
mod combined;
mod differential;
mod forward_dynamics;
mod friction;
mod heading;
mod hold;
mod impedance;
mod inverse;
mod limited;
pub mod limits;
mod linalg;
pub mod math;
mod mobility;
mod model;
mod obstacles;
mod payload;
mod pose;
mod posture;
pub mod rotation;
mod saturation;
mod sns;
pub mod trig;
mod weight;

#[cfg(feature = "nalgebra")]
pub mod convert;
#[cfg(feature = "serde")]
mod serde_array;
#[cfg(test)]
mod testing;

pub use baselines::{torque_control, velocity_control};
pub use combined::{
    Combined, Command, Config, DEFAULT_SINGULAR_THRESHOLD, NullReference, Reference, Status,
};
pub use differential::{Differential, DifferentialDrive, Drive, Heading};
pub use forward_dynamics::{arm_acceleration, forward_dynamics};
pub use friction::{Friction, friction_compensation};
pub use hold::{Fault, Hold};
pub use impedance::Impedance;
pub use inverse::{InverseTerms, inverse_terms};
pub use limits::{Active, Bound, LimitStatus, Limits, Side};
pub use mobility::{braking_deceleration, mobility_kappa};
pub use model::Model;
pub use obstacles::obstacle_velocity;
pub use payload::Payload;
pub use pose::{PlanarPose, Pose, TaskError};
pub use posture::Posture;
pub use saturation::{Saturation, acceleration_limits, saturate};
pub use weight::{WeightLaw, Weighting};

#[cfg(feature = "macros")]
pub use mmgen_macros::mobile_manipulator;

/// What emitted code needs and users do not: not a public interface, may change in any release.
#[doc(hidden)]
pub mod __private {
    pub use crate::__impl_forward_dynamics as impl_forward_dynamics;
    pub use crate::__impl_model as impl_model;
    pub use crate::__mul_add as mul_add;
    pub use crate::heading::{heading_jacobian, heading_jacobian_dot, heading_jacobian_dot_qd};
    pub use crate::math::{atan, sin_cos, sqrt};
    pub use crate::trig::sin_cos as sin_cos_all;

    /// The weight law's reach: `point − base` in the first K of T task rows, zero in the
    /// orientation rows.
    #[inline]
    #[must_use]
    pub fn reach<const K: usize, const T: usize>(point: &[f64; K], base: &[f64; K]) -> [f64; T] {
        let () = Rows::<K, T>::CHECK;
        let mut out = [0.0; T];
        for (o, (a, b)) in out.iter_mut().zip(point.iter().zip(base)) {
            *o = a - b;
        }
        out
    }

    /// A task-row vector less the arm base's in its first K rows, zero in the rest.
    #[inline]
    #[must_use]
    pub fn reach_rate<const K: usize, const T: usize>(
        task: &[f64; T],
        base: &[f64; K],
    ) -> [f64; T] {
        let mut point = [0.0; K];
        point.copy_from_slice(&task[..K.min(T)]);
        reach(&point, base)
    }

    /// A task-row matrix less the arm base's in its first K rows, zero in the rest.
    #[inline]
    #[must_use]
    pub fn reach_rows<const K: usize, const T: usize, const N: usize>(
        task: &[[f64; N]; T],
        base: &[[f64; N]; K],
    ) -> [[f64; N]; T] {
        let () = Rows::<K, T>::CHECK;
        let mut out = [[0.0; N]; T];
        for ((o, t), b) in out.iter_mut().zip(task).zip(base) {
            *o = crate::linalg::sub(t, b);
        }
        out
    }

    struct Rows<const K: usize, const T: usize>;

    impl<const K: usize, const T: usize> Rows<K, T> {
        const CHECK: () = assert!(K <= T, "the tool point has at most TASK rows");
    }

    /// The first `P` entries of `a`: the platform's part of a joint vector.
    #[inline]
    #[must_use]
    pub fn head<const N: usize, const P: usize>(a: &[f64; N]) -> [f64; P] {
        let () = Head::<N, P>::CHECK;
        let mut out = [0.0; P];
        out.copy_from_slice(&a[..P]);
        out
    }

    struct Head<const N: usize, const P: usize>;

    impl<const N: usize, const P: usize> Head<N, P> {
        const CHECK: () = assert!(P <= N, "the platform has at most N coordinates");
    }
}
