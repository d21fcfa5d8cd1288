//! The arm rows' regressor in the standard parameters: `τ_m = Σ_j Y_j π_j` exactly.
//!
//! The arm torques (3.8) are linear in every body's ten standard parameters, so column `j` of
//! the regressor is the arm torque of the same robot with every body removed but one that has
//! `π_j = 1` and its other parameters zero ([`Standard::unit_body`]), taken about its link
//! frame's origin. Each column is derived by the path the emitted `arm_torque` is (the reduced
//! model (2.24) in relative coordinates, then the P transform), on kinematics that track the
//! origins rather than the centres of mass; `Σ_j Y_j π_j` equals `arm_torque` term for term
//! (the unit test in `base.rs` proves it for the base set).
//!
//! Only the arm's bodies have columns: a platform body moves with the platform coordinates
//! alone, so its energy has no arm coordinate and it exerts nothing on the arm's drives.

use super::standard::Standard;
use crate::codegen::functions::arm_torque;
use crate::dynamics::{Block, Body, Left, PTransform, ReducedModel, Symbol};
use crate::kinematics::{Coordinates, Kinematics, Span};
use crate::robot::{Link, Robot};
use crate::sym::Expr;

/// One standard parameter's regressor column.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Column {
    /// The joint (0-based, over the whole robot) whose body the parameter is of.
    pub link: usize,
    /// Which of its ten.
    pub parameter: Standard,
    /// `∂τ_m/∂π`, one expression per arm row, in the robot's coordinates.
    pub torques: Vec<Expr>,
}

/// The robot's chain with kinematics that track every link frame's origin (centres of mass
/// at the origins), whole and of the arm alone: what the unit bodies are derived on.
struct Chain {
    robot: Robot,
    whole: Kinematics,
    arm: Kinematics,
}

impl Chain {
    fn new(robot: &Robot) -> Self {
        let mut robot = robot.clone();
        for joint in &mut robot.joints {
            joint.link = Link::default();
        }
        let whole = Kinematics::new(&robot, Span::Whole, Coordinates::Relative);
        let arm = Kinematics::new(&robot, Span::ArmOnFixedPlatform, Coordinates::Relative);
        Self { robot, whole, arm }
    }

    /// The arm torques, in the robot's coordinates, of `body` on `link` alone.
    fn torques(&self, link: usize, body: Body) -> Vec<Expr> {
        let mut bodies: Vec<Body> = (0..self.robot.n()).map(|_| Body::default()).collect();
        bodies[link] = body;
        let reduced = ReducedModel::derive_from(
            &self.robot,
            &bodies,
            &self.whole,
            &self.arm,
            Symbol::Christoffel,
        );
        // The P transform of the arm torque alone, `Pᵀ τ_r(P q, P q̇, P q̈)`: the same
        // expressions as the transformed model's, without transforming C_pmm.
        PTransform::new(&self.robot).vector(&arm_torque(&reduced), Block::Arm, Left::Transpose)
    }

    fn columns(&self, link: usize) -> Vec<Column> {
        Standard::ALL
            .iter()
            .map(|&parameter| Column {
                link,
                parameter,
                torques: self.torques(link, parameter.unit_body()),
            })
            .collect()
    }
}

/// The ten columns of the body on `link` (a joint index of the arm), in [`Standard::ALL`]'s
/// order.
pub fn link_columns(robot: &Robot, link: usize) -> Vec<Column> {
    Chain::new(robot).columns(link)
}

/// Every arm body's ten columns: the arm joints in order, each in [`Standard::ALL`]'s order.
pub fn standard_regressor(robot: &Robot) -> Vec<Column> {
    let chain = Chain::new(robot);
    (robot.p()..robot.n())
        .flat_map(|link| chain.columns(link))
        .collect()
}
