//! A body's inertial parameters about the point its kinematics track, the form the inertia
//! matrix (2.12) and the potential energy are summed in.

use crate::robot::{Link, Robot};
use crate::sym::{Expr, Mat3, Vec3};

/// Mass, first moment and inertia of a body about a reference point fixed in it, in its link
/// frame's axes. With `v` the reference point's velocity and `ω` the angular velocity (both in
/// the link frame), twice its kinetic energy is `m |v|² + 2 h·(v × ω) + ωᵀ I ω`, and its
/// potential energy `−gᵀ (m p + R h)` with `p` the point's position and `R` the link's rotation.
///
/// The description's bodies are taken about their centres of mass (`h = 0`), with kinematics
/// that track the centres; the regressor's unit bodies about their link frames' origins, with
/// kinematics that track the origins (the standard parameters of identification).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Body {
    /// m, kg.
    pub mass: Expr,
    /// h = m · (centre of mass − reference point), kg·m.
    pub moment: Vec3,
    /// The inertia about the reference point, kg·m².
    pub inertia: Mat3,
}

impl Body {
    /// A link about its centre of mass.
    pub fn about_centre(link: &Link) -> Self {
        Self {
            mass: Expr::constant(link.mass.clone()),
            moment: Default::default(),
            inertia: link.inertia.clone(),
        }
    }

    /// Every link of `robot` about its centre of mass, indexed by joint.
    pub fn of_robot(robot: &Robot) -> Vec<Self> {
        robot
            .joints
            .iter()
            .map(|j| Self::about_centre(&j.link))
            .collect()
    }

    /// Whether its first moment is zero.
    pub fn has_moment(&self) -> bool {
        !self.moment.iter().all(Expr::is_zero)
    }

    /// Whether its inertia is zero.
    pub fn has_inertia(&self) -> bool {
        !self.inertia.iter().flatten().all(Expr::is_zero)
    }

    /// Whether it adds nothing to the model.
    pub fn is_empty(&self) -> bool {
        self.mass.is_zero() && !self.has_moment() && !self.has_inertia()
    }
}
