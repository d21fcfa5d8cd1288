//! The inertia matrix as a sum over links, (2.12): `H = Σ_i m_i J_Lᵀ J_L + J_Aᵀ I_i J_A`.

use core::ops::Range;

use crate::kinematics::Kinematics;
use crate::robot::Robot;
use crate::sym::Expr;
use crate::sym::matrix::{Matrix, Vec3, dot, mat_vec};

/// The block `rows × cols` of Σ over `links` of `m J_L^(i)ᵀ J_L^(i) + J_A^(i)ᵀ I_i J_A^(i)`,
/// summed with the Jacobians in each link's own frame, where `I_i` is the description's
/// constant (the terms are invariant under the frame; see [`Kinematics::j_lin_body`]).
///
/// Over all links and all rows and columns this is H of (2.12); over the arm links with arm
/// rows and platform columns it is H_pm = H21 of (2.16); over the arm links of the fixed-base
/// arm model with arm rows and columns it is H_m of (2.11).
pub fn inertia_block(
    robot: &Robot,
    kinematics: &Kinematics,
    links: Range<usize>,
    rows: Range<usize>,
    cols: Range<usize>,
) -> Matrix {
    let symmetric = rows == cols;
    let mut block: Matrix = rows
        .clone()
        .map(|_| cols.clone().map(|_| Expr::zero()).collect())
        .collect();
    for link in links {
        let l = link - kinematics.first;
        let body = &robot.joints[link].link;
        let mass = Expr::constant(body.mass.clone());
        // In the link's own frame, where the inertia is constant and the Jacobians are
        // smallest: `(Rᵀ J)ᵀ I (Rᵀ J) = Jᵀ (R I Rᵀ) J`, `|Rᵀ v|² = |v|²`.
        let (jl, ja) = (&kinematics.j_lin_body[l], &kinematics.j_ang_body[l]);
        // I J_A for each column, computed once per link.
        let i_ja: Vec<Vec3> = cols
            .clone()
            .map(|c| mat_vec(&body.inertia, &ja[c]))
            .collect();
        for (bi, i) in rows.clone().enumerate() {
            for (bj, j) in cols.clone().enumerate() {
                if symmetric && bj < bi {
                    continue;
                }
                let term = &(&mass * &dot(&jl[i], &jl[j])) + &dot(&ja[i], &i_ja[bj]);
                block[bi][bj] = &block[bi][bj] + &term;
            }
        }
    }
    if symmetric {
        // Mirror the upper triangle.
        let n = block.len();
        for bi in 1..n {
            let (upper, lower) = block.split_at_mut(bi);
            for (bj, row) in upper.iter().enumerate() {
                lower[0][bj] = row[bi].clone();
            }
        }
    }
    block
}
