//! One joint's homogeneous transform, symbolically: `T_i = before · Z(q_i) · after`.

use crate::robot::frames::{dh_frames, motion};
use crate::robot::{DhConvention, Frame, Geometry, Joint};
use crate::sym::matrix::Vec3;

/// The transform of frame i in frame i−1 for joint `index` (0-based), in the relative joint
/// coordinate q_index, the joint's axis (the z axis of `before`) in frame i−1, and a point of
/// that axis (the origin of `before`) in frame i−1.
///
/// A DH row gives `before` and `after` by [`dh_frames`]: standard
/// `T_i = Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α)`, modified
/// `T_i = Rot_x(α) Trans_x(a) Rot_z(θ) Trans_z(d)`, the joint variable adding to θ (revolute)
/// or d (prismatic). A joint given the URDF way carries them ([`Geometry::Frames`]).
pub fn joint_transform(joint: &Joint, index: usize, dh: DhConvention) -> (Frame, Vec3, Vec3) {
    let (before, after) = match &joint.geometry {
        Geometry::Dh(row) => dh_frames(row, dh),
        Geometry::Frames { before, after } => (before.clone(), after.clone()),
    };
    let axis = core::array::from_fn(|i| before.rotation[i][2].clone());
    let point = before.translation.clone();
    (
        before.then(&motion(joint.kind, index)).then(&after),
        axis,
        point,
    )
}
