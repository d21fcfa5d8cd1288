//! The small dense solves the plant needs: `A x = b` for a symmetric positive definite `A`
//! (a mass matrix) by Cholesky factorisation.

/// Solves `a x = b` for symmetric positive definite `a`; `None` if `a` is not (numerically)
/// positive definite.
#[must_use]
pub fn solve_spd<const K: usize>(a: &[[f64; K]; K], b: &[f64; K]) -> Option<[f64; K]> {
    let mut l = [[0.0; K]; K];
    for i in 0..K {
        for j in 0..=i {
            let s: f64 = a[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    let mut y = [0.0; K];
    for i in 0..K {
        y[i] = (b[i] - (0..i).map(|k| l[i][k] * y[k]).sum::<f64>()) / l[i][i];
    }
    let mut x = [0.0; K];
    for i in (0..K).rev() {
        x[i] = (y[i] - (i + 1..K).map(|k| l[k][i] * x[k]).sum::<f64>()) / l[i][i];
    }
    Some(x)
}

/// `a · v`.
#[must_use]
pub fn mat_vec<const R: usize, const C: usize>(a: &[[f64; C]; R], v: &[f64; C]) -> [f64; R] {
    core::array::from_fn(|r| a[r].iter().zip(v).map(|(x, y)| x * y).sum())
}

/// The Euclidean norm of a planar vector.
#[must_use]
pub fn norm(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}
