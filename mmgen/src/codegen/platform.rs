//! The emitted body-frame platform command: `platform_body_velocity`, the world-frame command
//! of the platform's joint coordinates rotated into the frame that turns with its yaw.
//!
//! Which coordinates are world x, y and the yaw is read off the platform's kinematics, not its
//! names: coordinate j is x (or y) when it moves the platform frame's origin along world x (or
//! y) exactly, `∂o/∂q_j = (1, 0, 0)`, and the yaw when it turns the frame about world z,
//! `J_A` column `(0, 0, 1)`. With all three the body command is `Rz(−q_yaw) (ẋ, ẏ)`, ψ̇
//! unchanged; a platform with no revolute coordinate never turns, and its body frame is the
//! world's. Any other platform (a yaw without both translations) gets the world command back,
//! and its doc says so.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use crate::kinematics::{Coordinates, Kinematics, Span};
use crate::robot::{JointKind, Robot};
use crate::sym::{Expr, Rational, Var};

/// How the platform's body frame relates to its joint coordinates.
enum BodyFrame {
    /// It does not turn: body = world.
    World,
    /// Coordinates x, y translate along world x, y; `yaw` turns about world z.
    Turning { x: usize, y: usize, yaw: usize },
    /// Not recognised: the command is returned unchanged.
    Unknown,
}

fn body_frame(robot: &Robot) -> BodyFrame {
    let p = robot.p();
    if robot.joints[..p]
        .iter()
        .all(|j| j.kind == JointKind::Prismatic)
    {
        return BodyFrame::World;
    }
    let k = Kinematics::new(robot, Span::Whole, Coordinates::Robot);
    let last = p - 1;
    let unit = |axis: usize| -> [Expr; 3] {
        core::array::from_fn(|c| {
            if c == axis {
                Expr::constant(Rational::ONE)
            } else {
                Expr::zero()
            }
        })
    };
    let moves_along = |j: usize, axis: usize| {
        robot.joints[j].kind == JointKind::Prismatic
            && (0..3).all(|c| k.origin[last][c].diff(Var::Q(j)) == unit(axis)[c])
    };
    let turns_about_z =
        |j: usize| robot.joints[j].kind == JointKind::Revolute && k.j_ang[last][j] == unit(2);
    let find = |f: &dyn Fn(usize) -> bool| (0..p).find(|&j| f(j));
    match (
        find(&|j| moves_along(j, 0)),
        find(&|j| moves_along(j, 1)),
        find(&turns_about_z),
    ) {
        (Some(x), Some(y), Some(yaw)) => BodyFrame::Turning { x, y, yaw },
        _ => BodyFrame::Unknown,
    }
}

/// The free `platform_body_velocity(q, world)` and the `State` method.
pub(super) fn body_velocity_items(robot: &Robot) -> TokenStream {
    let int = |i: usize| Literal::usize_unsuffixed(i);
    let (body, doc) = match body_frame(robot) {
        BodyFrame::World => (
            quote!(*world),
            "The platform does not turn (no revolute coordinate): its body frame is the world's, and the command is returned unchanged.".to_owned(),
        ),
        BodyFrame::Unknown => (
            quote!(*world),
            "This platform's coordinates are not world x, y and a yaw about z, so no body frame is derived: the command is returned unchanged.".to_owned(),
        ),
        BodyFrame::Turning { x, y, yaw } => {
            let (xi, yi, yawi) = (int(x), int(y), int(yaw));
            (
                quote! {
                    let (s, c) = ::mmgen_runtime::__private::sin_cos(self.q[#yawi]);
                    let mut body = *world;
                    body[#xi] = c * world[#xi] + s * world[#yi];
                    body[#yi] = -s * world[#xi] + c * world[#yi];
                    body
                },
                format!(
                    "Coordinates q{} and q{} move the platform along world x and y, q{} turns it about world z: the body command is `Rz(−q{}) (q̇{}, q̇{})`, the yaw rate unchanged. The body frame is the world frame turned by q{} (its x axis is world x at q{} = 0).",
                    x + 1, y + 1, yaw + 1, yaw + 1, x + 1, y + 1, yaw + 1, yaw + 1
                ),
            )
        }
    };
    let head = " The platform command `world` (its joint coordinates' velocities, world frame: the controller's `platform_velocity`) in the platform's body frame, for a base that takes body-frame velocities (a mecanum or omni driver's `cmd_vel`).";
    let doc = format!(" {doc}");
    quote! {
        #[doc = #head]
        #[doc = ""]
        #[doc = #doc]
        #[must_use]
        #[inline]
        pub fn platform_body_velocity(q: &[f64; N], world: &[f64; P]) -> [f64; P] {
            State::new(q).platform_body_velocity(world)
        }

        impl State {
            #[doc = #head]
            #[doc = ""]
            #[doc = #doc]
            #[must_use]
            #[inline]
            pub fn platform_body_velocity(&self, world: &[f64; P]) -> [f64; P] {
                #body
            }
        }
    }
}
