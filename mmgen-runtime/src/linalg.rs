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
/// smoothly near singularity, and whether it was damped. With `s = threshold·trace`, `a` is
/// regular when its smallest eigenvalue λ exceeds s, which holds exactly when `a − s I` has a
/// Cholesky factor (one factorisation, whatever K: point and pose tasks alike). Below, λ is
/// found by bisection on that test (30 halvings of [0, s], only then), and `a` is damped by
/// `δ = s·(1 − λ/s)²`, which rises from 0 at the threshold to `s` at a singularity, so the
/// command does not jump.
pub(crate) fn damped_inverse<const K: usize>(
    a: &[[f64; K]; K],
    threshold: f64,
) -> ([[f64; K]; K], bool) {
    let trace: f64 = (0..K).map(|i| a[i][i]).sum();
    let scale = threshold * trace.abs().max(f64::MIN_POSITIVE);
    let delta = if cholesky(a, -scale).is_some() {
        0.0
    } else {
        let r = 1.0 - smallest_eigenvalue_below(a, scale) / scale;
        scale * r * r
    };
    match cholesky(a, delta) {
        Some(l) => (cholesky_inverse(&l), delta > 0.0),
        None => ([[0.0; K]; K], true),
    }
}

/// The smallest eigenvalue of the symmetric `a`, known to be at most `s`, to 2⁻³⁰ s: the
/// largest shift t ∈ [0, s] for which `a − t I` still has a Cholesky factor (0 when `a` is not
/// positive definite).
fn smallest_eigenvalue_below<const K: usize>(a: &[[f64; K]; K], s: f64) -> f64 {
    if cholesky(a, 0.0).is_none() {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, s);
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if cholesky(a, -mid).is_some() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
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

    #[test]
    fn a_pose_task_sized_matrix_is_damped_only_below_the_threshold() {
        // Q diag(λ) Qᵀ with a known spectrum, Q a product of rotations in coordinate planes.
        let spectrum = |smallest: f64| -> [[f64; 6]; 6] {
            let lambda = [smallest, 0.5, 1.0, 2.0, 3.0, 4.0 - smallest];
            let mut q = [[0.0; 6]; 6];
            for i in 0..6 {
                q[i][i] = 1.0;
            }
            for (i, j, t) in [
                (0, 1, 0.3),
                (2, 5, -1.1),
                (1, 4, 0.7),
                (3, 0, 2.0),
                (4, 5, 0.4),
            ] {
                let (s, c) = (f64::sin(t), f64::cos(t));
                for row in q.iter_mut() {
                    let (a, b) = (row[i], row[j]);
                    row[i] = c * a - s * b;
                    row[j] = s * a + c * b;
                }
            }
            core::array::from_fn(|r| {
                core::array::from_fn(|c| (0..6).map(|k| q[r][k] * lambda[k] * q[c][k]).sum())
            })
        };
        // Trace 10.5, so s = 10⁻⁴ · 10.5: the identity-like spectrum above is not damped (the
        // determinant bound of old flagged even I₆), one just below the threshold is, by
        // δ = s (1 − λ/s)².
        let (_, damped) = damped_inverse(&spectrum(0.01), 1e-4);
        assert!(!damped);
        let (_, damped) = damped_inverse(&[[1.0, 0.0], [0.0, 1.0]], 1e-4);
        assert!(!damped);
        let s = 1e-4 * 10.5;
        let a = spectrum(0.5 * s);
        let (inv, damped) = damped_inverse(&a, 1e-4);
        assert!(damped);
        let delta = s * 0.25;
        let expected = cholesky_inverse(&cholesky(&a, delta).expect("positive definite"));
        for i in 0..6 {
            for j in 0..6 {
                assert!((inv[i][j] - expected[i][j]).abs() < 1e-6 * expected[i][i].abs());
            }
        }
    }
}
