//! The controller's hand-written Cholesky routines (`mmgen/templates/controller.rs`, copied
//! here until they live in a crate) against nalgebra's fixed-size `Cholesky`, on random
//! symmetric positive definite matrices of the sizes the controller factors: 2 (`J W⁻¹ Jᵀ`),
//! 7, 9 and 11 (`W` or `H` of a robot with that many coordinates). Both from and to row-major
//! arrays, as the controller holds its matrices, and both with libm's square root (the
//! workspace builds nalgebra without `std`). Before timing, `main` checks that the two agree.
//! Run with `cargo bench -p mmgen-tests --bench linalg`.

#![allow(clippy::needless_range_loop)]

use divan::{Bencher, black_box};
use nalgebra::{SMatrix, SVector};

const SIZES: [usize; 4] = [2, 7, 9, 11];

/// How many systems each benchmark cycles through (a power of two, see `benches/generated.rs`).
const SYSTEMS: usize = 64;

fn main() {
    check_agreement::<2>();
    check_agreement::<7>();
    check_agreement::<9>();
    check_agreement::<11>();
    divan::main();
}

/// The template's routines, verbatim but for `math::sqrt`, which is libm's there too.
mod hand {
    /// The Cholesky factor L (A = L Lᵀ) of a symmetric matrix, with `shift` added to its
    /// diagonal; `None` when a pivot is not positive.
    pub fn cholesky<const K: usize>(a: &[[f64; K]; K], shift: f64) -> Option<[[f64; K]; K]> {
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
                    l[i][i] = libm::sqrt(s);
                } else {
                    l[i][j] = s / l[j][j];
                }
            }
        }
        Some(l)
    }

    /// `A⁻¹ b` from A's Cholesky factor.
    pub fn cholesky_solve<const K: usize>(l: &[[f64; K]; K], b: &[f64; K]) -> [f64; K] {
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

    /// `A⁻¹` from A's Cholesky factor.
    pub fn cholesky_inverse<const K: usize>(l: &[[f64; K]; K]) -> [[f64; K]; K] {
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

    pub fn factor_solve<const K: usize>(a: &[[f64; K]; K], b: &[f64; K]) -> Option<[f64; K]> {
        cholesky(a, 0.0).map(|l| cholesky_solve(&l, b))
    }

    pub fn factor_inverse<const K: usize>(a: &[[f64; K]; K]) -> Option<[[f64; K]; K]> {
        cholesky(a, 0.0).map(|l| cholesky_inverse(&l))
    }
}

/// The same through nalgebra, converting from and to row-major arrays.
mod nalg {
    use super::{SMatrix, SVector};

    fn matrix<const K: usize>(a: &[[f64; K]; K]) -> SMatrix<f64, K, K> {
        // (row, column): `From<[[f64; K]; K]>` would read the inner arrays as columns.
        SMatrix::from_fn(|r, c| a[r][c])
    }

    pub fn factor_solve<const K: usize>(a: &[[f64; K]; K], b: &[f64; K]) -> Option<[f64; K]> {
        let x = matrix(a).cholesky()?.solve(&SVector::from(*b));
        Some(x.into())
    }

    pub fn factor_inverse<const K: usize>(a: &[[f64; K]; K]) -> Option<[[f64; K]; K]> {
        let inv = matrix(a).cholesky()?.inverse();
        Some(core::array::from_fn(|r| {
            core::array::from_fn(|c| inv[(r, c)])
        }))
    }
}

/// Deterministic random SPD systems `A = B Bᵀ + 0.1 I`, `B` uniform in [−1, 1]: condition
/// numbers from a few to a few thousand, like a mass matrix's or `J W⁻¹ Jᵀ` near a bend.
fn systems<const K: usize>() -> Vec<([[f64; K]; K], [f64; K])> {
    let mut x: u64 = 0x2545_f491 + K as u64;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    (0..SYSTEMS)
        .map(|_| {
            let b: [[f64; K]; K] = core::array::from_fn(|_| core::array::from_fn(|_| next()));
            let mut a = [[0.0; K]; K];
            for r in 0..K {
                for c in 0..K {
                    a[r][c] = (0..K).map(|k| b[r][k] * b[c][k]).sum::<f64>()
                        + if r == c { 0.1 } else { 0.0 };
                }
            }
            (a, core::array::from_fn(|_| next()))
        })
        .collect()
}

/// Both factor every system; solutions and inverses agree to a relative 1e-12 of their
/// largest entry (rounding, amplified by the condition number), printed per size.
fn check_agreement<const K: usize>() {
    let (mut solve, mut inverse) = (0.0f64, 0.0f64);
    for (a, b) in systems::<K>() {
        let x = hand::factor_solve(&a, &b).expect("hand: not SPD");
        let y = nalg::factor_solve(&a, &b).expect("nalgebra: not SPD");
        solve = solve.max(relative_difference(&x, &y));
        let p = hand::factor_inverse(&a).expect("hand: not SPD");
        let q = nalg::factor_inverse(&a).expect("nalgebra: not SPD");
        inverse = inverse.max(relative_difference(p.as_flattened(), q.as_flattened()));
    }
    println!(
        "K = {K:2}: hand vs nalgebra, largest relative difference: solve {solve:.1e}, inverse {inverse:.1e}"
    );
    assert!(
        solve < 1e-12 && inverse < 1e-12,
        "K = {K}: the two disagree"
    );
}

/// `max |x − y| / max |x|`.
fn relative_difference(x: &[f64], y: &[f64]) -> f64 {
    let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = x
        .iter()
        .zip(y)
        .fold(0.0f64, |m, (p, q)| m.max((p - q).abs()));
    diff / scale
}

#[divan::bench_group]
mod factor_solve {
    use super::*;

    #[divan::bench(consts = SIZES)]
    fn hand<const K: usize>(bencher: Bencher) {
        let s = systems::<K>();
        let mut i = 0;
        bencher.bench_local(|| {
            i = (i + 1) & (SYSTEMS - 1);
            super::hand::factor_solve(black_box(&s[i].0), black_box(&s[i].1))
        });
    }

    #[divan::bench(consts = SIZES)]
    fn nalgebra<const K: usize>(bencher: Bencher) {
        let s = systems::<K>();
        let mut i = 0;
        bencher.bench_local(|| {
            i = (i + 1) & (SYSTEMS - 1);
            nalg::factor_solve(black_box(&s[i].0), black_box(&s[i].1))
        });
    }
}

#[divan::bench_group]
mod factor_inverse {
    use super::*;

    #[divan::bench(consts = SIZES)]
    fn hand<const K: usize>(bencher: Bencher) {
        let s = systems::<K>();
        let mut i = 0;
        bencher.bench_local(|| {
            i = (i + 1) & (SYSTEMS - 1);
            super::hand::factor_inverse(black_box(&s[i].0))
        });
    }

    #[divan::bench(consts = SIZES)]
    fn nalgebra<const K: usize>(bencher: Bencher) {
        let s = systems::<K>();
        let mut i = 0;
        bencher.bench_local(|| {
            i = (i + 1) & (SYSTEMS - 1);
            nalg::factor_inverse(black_box(&s[i].0))
        });
    }
}
