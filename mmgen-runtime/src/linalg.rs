//! The small dense linear algebra the controller needs, on row-major fixed-size arrays: products,
//! and the Cholesky factorisation `A = L Lᵀ` of the symmetric positive definite matrices of
//! (3.5) with its solves. No allocation, no panics: a matrix that is not positive definite is
//! `None`, and every loop runs over compile-time dimensions.

// Matrix algorithms read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use crate::math;

/// `a · v`.
pub(crate) fn mat_vec<const R: usize, const C: usize>(a: &[[f64; C]; R], v: &[f64; C]) -> [f64; R] {
    let mut out = [0.0; R];
    for (o, row) in out.iter_mut().zip(a) {
        *o = row.iter().zip(v).map(|(x, y)| x * y).sum();
    }
    out
}

/// `aᵀ · v`.
pub(crate) fn mat_t_vec<const R: usize, const C: usize>(
    a: &[[f64; C]; R],
    v: &[f64; R],
) -> [f64; C] {
    let mut out = [0.0; C];
    for (row, x) in a.iter().zip(v) {
        for (o, y) in out.iter_mut().zip(row) {
            *o += y * x;
        }
    }
    out
}

/// `a + b`.
pub(crate) fn add<const K: usize>(a: &[f64; K], b: &[f64; K]) -> [f64; K] {
    let mut out = *a;
    for (o, y) in out.iter_mut().zip(b) {
        *o += y;
    }
    out
}

/// `a − b`.
pub(crate) fn sub<const K: usize>(a: &[f64; K], b: &[f64; K]) -> [f64; K] {
    let mut out = *a;
    for (o, y) in out.iter_mut().zip(b) {
        *o -= y;
    }
    out
}

/// `−a`.
pub(crate) fn neg<const K: usize>(a: &[f64; K]) -> [f64; K] {
    let mut out = *a;
    for o in &mut out {
        *o = -*o;
    }
    out
}

/// `a · b`.
pub(crate) fn dot<const K: usize>(a: &[f64; K], b: &[f64; K]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The Cholesky factor L (A = L Lᵀ, L lower triangular) of a symmetric matrix with `shift`
/// added to its diagonal; `None` when a pivot is not positive. Only the lower triangle of `a`
/// is read.
pub(crate) fn cholesky<const K: usize>(a: &[[f64; K]; K], shift: f64) -> Option<[[f64; K]; K]> {
    let mut l = [[0.0; K]; K];
    for i in 0..K {
        for j in 0..=i {
            let mut s = a[i][j] + if i == j { shift } else { 0.0 };
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return None;
                }
                l[i][i] = math::sqrt(s);
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    Some(l)
}

/// `A⁻¹ b` from A's Cholesky factor: forward then back substitution.
pub(crate) fn cholesky_solve<const K: usize>(l: &[[f64; K]; K], b: &[f64; K]) -> [f64; K] {
    let mut y = *b;
    for i in 0..K {
        for k in 0..i {
            y[i] -= l[i][k] * y[k];
        }
        y[i] /= l[i][i];
    }
    for i in (0..K).rev() {
        for k in i + 1..K {
            y[i] -= l[k][i] * y[k];
        }
        y[i] /= l[i][i];
    }
    y
}

/// `A⁻¹` from A's Cholesky factor, column by column.
pub(crate) fn cholesky_inverse<const K: usize>(l: &[[f64; K]; K]) -> [[f64; K]; K] {
    let mut inv = [[0.0; K]; K];
    for j in 0..K {
        let mut e = [0.0; K];
        e[j] = 1.0;
        let column = cholesky_solve(l, &e);
        for i in 0..K {
            inv[i][j] = column[i];
        }
    }
    inv
}

/// The inverse of a symmetric positive semi-definite `a` (`J W⁻¹ Jᵀ` of (3.5)), damped
/// smoothly near singularity, and whether it was damped. `μ = det / trace^(K−1)` is a lower
/// bound of the smallest eigenvalue (the others are at most the trace); below
/// `threshold·trace` the matrix is damped by `δ = s·(1 − μ/s)²` with `s = threshold·trace`,
/// which rises from 0 at the threshold to `s` at a singularity, so the command does not jump.
///
/// The bound is tight enough for the point tasks emitted today (K ≤ 3: μ ≥ λ_min/K^(K−1), so
/// a well-conditioned 3 × 3 matrix is never damped), but it degrades as K^(K−1): for a 6 × 6
/// pose task even the identity would be flagged. A pose task needs a bound that does not
/// degrade with K (e.g. whether `cholesky(a, −s)` succeeds, which holds exactly when λ_min > s)
/// and a trace that does not mix m² with rad².
pub(crate) fn damped_inverse<const K: usize>(
    a: &[[f64; K]; K],
    threshold: f64,
) -> ([[f64; K]; K], bool) {
    let trace: f64 = (0..K).map(|i| a[i][i]).sum();
    let scale = threshold * trace.abs().max(f64::MIN_POSITIVE);
    let lower_bound = match cholesky(a, 0.0) {
        Some(l) => {
            let det: f64 = (0..K).map(|i| l[i][i] * l[i][i]).product();
            let mut others = 1.0;
            for _ in 1..K {
                others *= trace;
            }
            det / others
        }
        None => 0.0,
    };
    let delta = if lower_bound >= scale {
        0.0
    } else {
        let r = 1.0 - lower_bound / scale;
        scale * r * r
    };
    match cholesky(a, delta) {
        Some(l) => (cholesky_inverse(&l), delta > 0.0),
        None => ([[0.0; K]; K], true),
    }
}

#[cfg(test)]
mod tests {
    //! Checked against nalgebra's own Cholesky and inverse on random symmetric positive definite
    //! matrices.
    use super::*;
    use crate::testing::Rng;
    use nalgebra::SMatrix;

    fn random_spd<const K: usize>(rng: &mut Rng) -> [[f64; K]; K] {
        // B Bᵀ + I: positive definite with a bounded condition number.
        let b: [[f64; K]; K] =
            core::array::from_fn(|_| core::array::from_fn(|_| rng.uniform(-1.0, 1.0)));
        core::array::from_fn(|i| {
            core::array::from_fn(|j| {
                (0..K).map(|k| b[i][k] * b[j][k]).sum::<f64>() + if i == j { 1.0 } else { 0.0 }
            })
        })
    }

    fn check<const K: usize>(rng: &mut Rng) {
        let a = random_spd::<K>(rng);
        let b: [f64; K] = core::array::from_fn(|_| rng.uniform(-1.0, 1.0));
        let na = SMatrix::<f64, K, K>::from_fn(|i, j| a[i][j]);
        let chol = na.cholesky().expect("positive definite");
        let ours = cholesky(&a, 0.0).expect("positive definite");
        let theirs = chol.l();
        let x = cholesky_solve(&ours, &b);
        let nx = chol.solve(&nalgebra::SVector::<f64, K>::from_fn(|i, _| b[i]));
        let inv = cholesky_inverse(&ours);
        let ninv = na.try_inverse().expect("invertible");
        for i in 0..K {
            assert!((x[i] - nx[i]).abs() <= 1e-12 * (1.0 + nx[i].abs()));
            for j in 0..K {
                assert!(
                    (ours[i][j] - theirs[(i, j)]).abs() <= 1e-12 * (1.0 + theirs[(i, j)].abs())
                );
                assert!((inv[i][j] - ninv[(i, j)]).abs() <= 1e-11 * (1.0 + ninv[(i, j)].abs()));
            }
        }
    }

    #[test]
    fn cholesky_solve_and_inverse_agree_with_nalgebra() {
        let mut rng = Rng::new(3);
        for _ in 0..200 {
            check::<1>(&mut rng);
            check::<2>(&mut rng);
            check::<7>(&mut rng);
            check::<11>(&mut rng);
        }
    }

    #[test]
    fn indefinite_and_nan_matrices_have_no_factor() {
        assert!(cholesky(&[[1.0, 2.0], [2.0, 1.0]], 0.0).is_none());
        assert!(cholesky(&[[f64::NAN, 0.0], [0.0, 1.0]], 0.0).is_none());
        assert!(cholesky(&[[0.0, 0.0], [0.0, 1.0]], 0.0).is_none());
        assert!(cholesky(&[[0.0, 0.0], [0.0, 1.0]], 1e-3).is_some());
    }

    #[test]
    fn damped_inverse_is_exact_when_well_conditioned_and_finite_at_a_singularity() {
        let a = [[4.0, 1.0], [1.0, 3.0]];
        let (inv, damped) = damped_inverse(&a, 1e-4);
        assert!(!damped);
        // The 2 × 2 inverse by hand: [3 −1; −1 4] / 11.
        let expected = [[3.0 / 11.0, -1.0 / 11.0], [-1.0 / 11.0, 4.0 / 11.0]];
        for i in 0..2 {
            for j in 0..2 {
                assert!((inv[i][j] - expected[i][j]).abs() < 1e-15);
            }
        }
        // Rank one: [1 1; 1 1] has μ = 0, so it is damped by the full s = 2·10⁻⁴.
        let (inv, damped) = damped_inverse(&[[1.0, 1.0], [1.0, 1.0]], 1e-4);
        assert!(damped);
        let s = 2e-4;
        // (A + s I)⁻¹ = [1+s −1; −1 1+s] / ((1+s)² − 1).
        let det = (1.0 + s) * (1.0 + s) - 1.0;
        assert!((inv[0][0] - (1.0 + s) / det).abs() < 1e-6 * inv[0][0]);
        assert!((inv[0][1] + 1.0 / det).abs() < 1e-6 * inv[0][0]);
    }
}
