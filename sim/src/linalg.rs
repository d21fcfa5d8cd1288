//! The small dense algebra the plant needs: `A x = b` for a symmetric positive definite `A`
//! (a mass matrix) by nalgebra's fixed-size Cholesky factorisation, and two array helpers for
//! the row-major `[[f64; C]; R]` arrays the generated model returns.

use nalgebra::{SMatrix, SVector};

/// Solves `a x = b` for symmetric positive definite `a` (row-major, `K × K`; only its lower
/// triangle is read); `None` if `a` is not (numerically) positive definite, i.e. a pivot is
/// zero, negative or NaN.
#[must_use]
pub fn solve_spd<const K: usize>(a: &[[f64; K]; K], b: &[f64; K]) -> Option<[f64; K]> {
    // `from_fn` takes (row, column): nalgebra's `From<[[f64; K]; K]>` would read each inner
    // array as a column, which for the lower triangle means the transpose.
    let a = SMatrix::<f64, K, K>::from_fn(|r, c| a[r][c]);
    let x = a.cholesky()?.solve(&SVector::from(*b));
    Some(x.into())
}

/// `a · v`.
#[must_use]
pub fn mat_vec<const R: usize, const C: usize>(a: &[[f64; C]; R], v: &[f64; C]) -> [f64; R] {
    core::array::from_fn(|r| a[r].iter().zip(v).map(|(x, y)| x * y).sum())
}

/// The Euclidean norm, by repeated `hypot` (for a planar vector, `hypot(x, y)` itself; a zero
/// entry leaves it unchanged, so a planar vector padded with z = 0 has the same norm).
#[must_use]
pub fn norm<const K: usize>(v: [f64; K]) -> f64 {
    v.iter().fold(0.0, |a, x| a.hypot(*x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_hand_checked_system_reading_rows_and_the_lower_triangle() {
        // 4x + 2y = 2, 2x + 3y = 1 ⇒ (x, y) = (0.5, 0). The upper entry is never read: were
        // the arrays read as columns, the lower triangle would hold the 99.
        let x = solve_spd(&[[4.0, 99.0], [2.0, 3.0]], &[2.0, 1.0]).unwrap();
        assert!((x[0] - 0.5).abs() < 1e-15 && x[1].abs() < 1e-15, "{x:?}");
    }

    #[test]
    fn refuses_what_is_not_positive_definite() {
        assert_eq!(solve_spd(&[[1.0, 2.0], [2.0, 1.0]], &[1.0, 0.0]), None);
        assert_eq!(solve_spd(&[[0.0, 0.0], [0.0, 1.0]], &[1.0, 0.0]), None);
        assert_eq!(solve_spd(&[[f64::NAN, 0.0], [0.0, 1.0]], &[1.0, 0.0]), None);
    }

    #[test]
    fn the_residual_of_a_3x3_solve_is_at_rounding_level() {
        let a = [[5.0, 1.0, -2.0], [1.0, 4.0, 0.5], [-2.0, 0.5, 3.0]];
        let b = [1.0, -2.0, 0.25];
        let x = solve_spd(&a, &b).unwrap();
        let r = mat_vec(&a, &x);
        assert!(
            r.iter().zip(&b).all(|(r, b)| (r - b).abs() < 1e-14),
            "{r:?}"
        );
    }
}
