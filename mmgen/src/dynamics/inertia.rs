//! The inertia matrix as a sum over links, (2.12): `H = Σ_i m_i J_Lᵀ J_L + J_Aᵀ I_i J_A`.

use core::ops::Range;

use super::body::Body;
use crate::kinematics::Kinematics;
use crate::sym::Expr;
use crate::sym::matrix::{Matrix, Vec3, cross, dot, mat_vec, vec_add};

/// The block `rows × cols` of Σ over `links` of `m J_L^(i)ᵀ J_L^(i) + J_A^(i)ᵀ I_i J_A^(i)`
/// (plus `h·(J_L,r × J_A,c + J_L,c × J_A,r)` for a body with a first moment `h` about the
/// tracked point), summed with the Jacobians in each link's own frame, where the body's
/// parameters are constant (the terms are invariant under the frame; see
/// [`Kinematics::j_lin_body`]). `bodies` is indexed by joint.
///
/// Over all links and all rows and columns this is H of (2.12); over the arm links with arm
/// rows and platform columns it is H_pm = H21 of (2.16); over the arm links of the fixed-base
/// arm model with arm rows and columns it is H_m of (2.11).
pub fn inertia_block(
    bodies: &[Body],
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
        let body = &bodies[link];
        if body.is_empty() {
            // Nothing to add (a massless link, or the regressor's other bodies).
            continue;
        }
        // Each term may be absent (a point mass; the regressor's unit bodies).
        let (has_mass, has_moment, has_inertia) =
            (!body.mass.is_zero(), body.has_moment(), body.has_inertia());
        // In the link's own frame, where the body's parameters are constant and the Jacobians
        // are smallest: `(Rᵀ J)ᵀ I (Rᵀ J) = Jᵀ (R I Rᵀ) J`, `|Rᵀ v|² = |v|²`.
        let (jl, ja) = (&kinematics.j_lin_body[l], &kinematics.j_ang_body[l]);
        // I J_A for each column, computed once per link.
        let i_ja: Vec<Vec3> = if has_inertia {
            cols.clone()
                .map(|c| mat_vec(&body.inertia, &ja[c]))
                .collect()
        } else {
            Vec::new()
        };
        for (bi, i) in rows.clone().enumerate() {
            for (bj, j) in cols.clone().enumerate() {
                if symmetric && bj < bi {
                    continue;
                }
                let entry = &mut block[bi][bj];
                if has_mass {
                    *entry = &*entry + &(&body.mass * &dot(&jl[i], &jl[j]));
                }
                if has_moment {
                    let twist = vec_add(&cross(&jl[i], &ja[j]), &cross(&jl[j], &ja[i]));
                    *entry = &*entry + &dot(&body.moment, &twist);
                }
                if has_inertia {
                    *entry = &*entry + &dot(&ja[i], &i_ja[bj]);
                }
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
