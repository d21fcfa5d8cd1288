//! Gravity terms from the potential energy: `g_i = ∂V/∂q_i`, `V = −Σ m gᵀ p_com` (2.10, 2.28).

use core::ops::Range;

use crate::kinematics::Kinematics;
use crate::robot::Robot;
use crate::sym::matrix::{Vec3, dot};
use crate::sym::{Expr, Var};

/// `∂V/∂q_i` for `i` in `rows`, with V the potential energy of `links` in the gravity field
/// `gravity` (expressed in the kinematics' base frame, m/s²; it may depend on coordinates
/// outside `rows`).
pub fn gravity_terms(
    robot: &Robot,
    kinematics: &Kinematics,
    links: Range<usize>,
    gravity: &Vec3,
    rows: Range<usize>,
) -> Vec<Expr> {
    let potential: Expr = links
        .map(|link| {
            let mass = Expr::constant(robot.joints[link].link.mass.clone());
            -(&mass * &dot(gravity, &kinematics.com[link - kinematics.first]))
        })
        .sum();
    rows.map(|i| potential.diff(Var::Q(i))).collect()
}
