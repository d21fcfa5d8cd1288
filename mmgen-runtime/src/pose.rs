//! What a task controls and how its error is measured: the tool point of (2.3), a planar pose
//! (x, y and heading) or a full pose (position and orientation), each with its error
//! `e = r ⊖ x` of (3.3).
//!
//! The task's velocity rows are those of the emitted `jacobian`: the point's linear velocity,
//! then the heading rate (a planar pose) or the tool's angular velocity ω in the world frame (a
//! pose). The reference's `rd` and `rdd` are in the same rows, and the error's rows match, so
//! `ë + K_d ė + K_p e = 0` of (3.11) holds row by row for small errors.

use core::f64::consts::PI;

use crate::math::{atan2, round};
use crate::rotation::{Rotation, mul, rotation_vector, transpose};

/// A task's pose type, with the error of (3.3) in its `T` task coordinates (each emitted
/// crate's `TaskPose` is one of the three).
pub trait TaskError<const T: usize>: Copy + core::fmt::Debug + PartialEq {
    /// `e = r ⊖ x`: how far `current` is from `reference`, in task coordinates.
    fn error(reference: &Self, current: &Self) -> [f64; T];
}

/// A point task (planar or spatial): the pose is the point, the error `r − x`.
impl<const T: usize> TaskError<T> for [f64; T] {
    #[inline]
    fn error(reference: &Self, current: &Self) -> [f64; T] {
        crate::linalg::sub(reference, current)
    }
}

/// A planar pose: the tool point's world x, y (m) and the tool's heading ψ about world z
/// (rad), `atan2(R₁₀, R₀₀)` of the tool rotation: the direction of the tool's x axis in the
/// floor plane. Task coordinates x, y, ψ (TASK = 3).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlanarPose {
    /// World x, y, m.
    pub position: [f64; 2],
    /// Heading about world z, rad; any value (the error wraps it).
    pub heading: f64,
}

impl PlanarPose {
    /// The planar pose of a tool at `position` with orientation `rotation` (world ← tool).
    #[inline]
    #[must_use]
    pub fn from_rotation(position: [f64; 2], rotation: &Rotation) -> Self {
        Self {
            position,
            heading: atan2(rotation[1][0], rotation[0][0]),
        }
    }
}

/// `[x_r − x, y_r − y, ψ_r − ψ]`, the heading difference wrapped into (−π, π]: the shorter
/// way round, and +π (not −π) for exactly opposite headings.
impl TaskError<3> for PlanarPose {
    #[inline]
    fn error(reference: &Self, current: &Self) -> [f64; 3] {
        [
            reference.position[0] - current.position[0],
            reference.position[1] - current.position[1],
            wrap(reference.heading - current.heading),
        ]
    }
}

/// `a` wrapped into (−π, π].
pub(crate) fn wrap(a: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let e = a - two_pi * round(a / two_pi);
    if e <= -PI { e + two_pi } else { e }
}

/// A full pose: the tool point's world position (m) and the tool's orientation (world ←
/// tool). Task coordinates: x, y, z, then the three of the orientation (TASK = 6); velocities
/// are the point's linear velocity and the tool's angular velocity ω (rad/s), both in the
/// world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pose {
    /// World x, y, z, m.
    pub position: [f64; 3],
    /// Orientation, world ← tool, row-major: columns are the tool's axes in world coordinates.
    pub rotation: Rotation,
}

/// `[p_r − p, θu]` with θu the rotation vector of `R_r Rᵀ` (world frame, θ ∈ [0, π]): the
/// rotation that takes the current orientation to the reference's. Continuous for every
/// error below 180° and the same vector each time at exactly 180°
/// ([`rotation_vector`]); for small errors its rate is `ω_r − ω`.
impl TaskError<6> for Pose {
    #[inline]
    fn error(reference: &Self, current: &Self) -> [f64; 6] {
        let p = crate::linalg::sub(&reference.position, &current.position);
        let o = rotation_vector(&mul(&reference.rotation, &transpose(&current.rotation)));
        [p[0], p[1], p[2], o[0], o[1], o[2]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::{from_axis_angle, from_rpy};

    #[test]
    fn heading_errors_take_the_shorter_way_and_are_deterministic_at_a_half_turn() {
        let at = |heading| PlanarPose {
            position: [1.0, 2.0],
            heading,
        };
        let cases = [
            (0.5, 0.25, 0.25),
            (3.0, -3.0, 6.0 - 2.0 * PI),
            (-3.0, 3.0, 2.0 * PI - 6.0),
            (PI, 0.0, PI),
            (0.0, PI, PI),
            (-PI, 0.0, PI),
            (7.0 * PI + 0.1, 0.0, -PI + 0.1),
            (100.0, 0.0, 100.0 - 32.0 * PI),
        ];
        for (r, x, e) in cases {
            let got = PlanarPose::error(&at(r), &at(x));
            assert_eq!(&got[..2], &[0.0, 0.0]);
            assert!((got[2] - e).abs() < 1e-12, "{r} − {x}: {} vs {e}", got[2]);
        }
        // The heading of a tool turned by ψ about z, tilted by a roll: still ψ.
        let tool = PlanarPose::from_rotation([0.0; 2], &from_rpy(0.3, 0.0, 2.5));
        assert!((tool.heading - 2.5).abs() < 1e-15);
    }

    #[test]
    fn pose_error_is_the_rotation_taking_current_to_reference() {
        let current = Pose {
            position: [0.5, -0.2, 1.0],
            rotation: from_rpy(0.1, -0.4, 0.9),
        };
        // The reference is the current orientation turned by 0.3 rad about world (0, 0.6, 0.8).
        let axis = [0.0, 0.6, 0.8];
        let reference = Pose {
            position: [0.6, -0.2, 0.7],
            rotation: mul(&from_axis_angle(&axis, 0.3), &current.rotation),
        };
        let e = Pose::error(&reference, &current);
        let expected = [0.1, 0.0, -0.3, 0.0, 0.18, 0.24];
        for (a, b) in e.iter().zip(&expected) {
            assert!((a - b).abs() < 1e-14, "{e:?}");
        }
        assert_eq!(Pose::error(&current, &current), [0.0; 6]);
    }
}
