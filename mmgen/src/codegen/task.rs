//! The emitted task pose: the crate's `TaskPose` type (what the task controls) and
//! `task_pose`, built from the tool point and the tool rotation.

use proc_macro2::TokenStream;
use quote::quote;

use crate::robot::{Robot, TaskKind};

/// `pub type TaskPose`, the free `task_pose(q)` and `State::task_pose`, for the kinematics
/// module.
pub(super) fn pose_items(robot: &Robot) -> TokenStream {
    let (ty, value, doc) = match robot.task.kind {
        TaskKind::Planar | TaskKind::Position => (
            quote!([f64; TASK]),
            quote!(self.forward_kinematics()),
            "The task's pose: the tool point, world coordinates, m.",
        ),
        TaskKind::PlanarPose => (
            quote!(::mmgen_runtime::PlanarPose),
            quote!(::mmgen_runtime::PlanarPose::from_rotation(
                self.forward_kinematics(),
                &self.tool_rotation(),
            )),
            "The task's pose: the tool point's world x, y (m) and the tool's heading about world z, `atan2(R₁₀, R₀₀)` of `tool_rotation` (rad).",
        ),
        TaskKind::Pose => (
            quote!(::mmgen_runtime::Pose),
            quote!(::mmgen_runtime::Pose {
                position: self.forward_kinematics(),
                rotation: self.tool_rotation(),
            }),
            "The task's pose: the tool point (world frame, m) and the tool's orientation (`tool_rotation`, world ← tool).",
        ),
    };
    let type_doc = format!(
        " What the task controls, the pose type of the controller's `Reference`: {}",
        pose_type_doc(robot.task.kind)
    );
    let doc = format!(" {doc}");
    quote! {
        #[doc = #type_doc]
        pub type TaskPose = #ty;

        #[doc = #doc]
        #[doc = ""]
        #[doc = " Builds a [`State`]; to share its sines and cosines with other calls, build one and call [`State::task_pose`]."]
        #[must_use]
        #[inline]
        pub fn task_pose(q: &[f64; N]) -> TaskPose {
            State::new(q).task_pose()
        }

        impl State {
            #[doc = #doc]
            #[must_use]
            #[inline]
            pub fn task_pose(&self) -> TaskPose {
                #value
            }
        }
    }
}

fn pose_type_doc(kind: TaskKind) -> &'static str {
    match kind {
        TaskKind::Planar => "the tool point's world x, y (m).",
        TaskKind::Position => "the tool point's world x, y, z (m).",
        TaskKind::PlanarPose => {
            "the tool point's world x, y and the tool's heading about world z (`mmgen_runtime::PlanarPose`)."
        }
        TaskKind::Pose => {
            "the tool point and the tool's orientation (`mmgen_runtime::Pose`); velocities are the point's linear and the tool's angular velocity, world frame."
        }
    }
}
