//! The controller's row-major arrays to and from nalgebra's fixed-size matrices and vectors.
//!
//! Every array here is row-major, `[[f64; COLS]; ROWS]`: `a[r][c]` is row r, column c. nalgebra's
//! own `From<[[T; R]; C]>` reads its argument as *columns*, so converting an emitted matrix with
//! `SMatrix::from(a)` would silently transpose it; these functions never do.

use nalgebra::{SMatrix, SVector};

/// A row-major `[[f64; C]; R]` as the R × C matrix it denotes.
#[must_use]
pub fn to_matrix<const R: usize, const C: usize>(a: &[[f64; C]; R]) -> SMatrix<f64, R, C> {
    SMatrix::from_fn(|r, c| a[r][c])
}

/// An R × C matrix as a row-major `[[f64; C]; R]`.
#[must_use]
pub fn from_matrix<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> [[f64; C]; R] {
    core::array::from_fn(|r| core::array::from_fn(|c| m[(r, c)]))
}

/// `[f64; K]` as a column vector.
#[must_use]
pub fn to_vector<const K: usize>(v: &[f64; K]) -> SVector<f64, K> {
    SVector::from_fn(|i, _| v[i])
}

/// A column vector as `[f64; K]`.
#[must_use]
pub fn from_vector<const K: usize>(v: &SVector<f64, K>) -> [f64; K] {
    core::array::from_fn(|i| v[i])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_stay_rows() {
        // Row 0 is (1, 2, 3), row 1 is (4, 5, 6).
        let a = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]];
        let m = to_matrix(&a);
        assert_eq!((m.nrows(), m.ncols()), (2, 3));
        assert_eq!(m[(0, 2)], 3.0);
        assert_eq!(m[(1, 0)], 4.0);
        assert_eq!(from_matrix(&m), a);
        // nalgebra's From reads columns: the same array gives the transpose's layout.
        let columns: SMatrix<f64, 3, 2> = SMatrix::from(a);
        assert_eq!(columns[(2, 0)], 3.0);
        // A product means the same thing on both sides: [1 2 3; 4 5 6]·(1, 0, −1) = (−2, −2).
        let v = [1.0, 0.0, -1.0];
        assert_eq!(from_vector(&(m * to_vector(&v))), [-2.0, -2.0]);
        assert_eq!(from_vector(&to_vector(&v)), v);
    }
}
