//! Gravity terms from the potential energy: `g_i = ∂V/∂q_i`, `V = −Σ m gᵀ p_com` (2.10, 2.28).

use core::ops::Range;

use super::body::Body;
use crate::kinematics::Kinematics;
use crate::sym::matrix::{Vec3, dot, mat_vec};
use crate::sym::{Expr, Var};

/// `∂V/∂q_i` for `i` in `rows`, with V the potential energy of `links` in the gravity field
/// `gravity` (expressed in the kinematics' base frame, m/s²; it may depend on coordinates
/// outside `rows`): `V = −Σ gᵀ (m p + R h)` over the bodies (indexed by joint), with `p` the
/// point the kinematics track (the centre of mass, where `h = 0`).
pub fn gravity_terms(
    bodies: &[Body],
    kinematics: &Kinematics,
    links: Range<usize>,
    gravity: &Vec3,
    rows: Range<usize>,
) -> Vec<Expr> {
    let potential: Expr = links
        .filter(|&link| !bodies[link].mass.is_zero() || bodies[link].has_moment())
        .map(|link| {
            let (body, l) = (&bodies[link], link - kinematics.first);
            let mut height = &body.mass * &dot(gravity, &kinematics.com[l]);
            if body.has_moment() {
                let moment = mat_vec(&kinematics.rotation[l], &body.moment);
                height = &height + &dot(gravity, &moment);
            }
            -height
        })
        .sum();
    rows.map(|i| potential.diff(Var::Q(i))).collect()
}
