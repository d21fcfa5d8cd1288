//! Coriolis and centrifugal terms from the inertia matrix, (2.17)–(2.18).

use std::cell::OnceCell;

use crate::sym::Matrix;
use crate::sym::{Expr, Rational, Var};

/// Which three-index symbol builds `C` from `H`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Symbol {
    /// The symmetric Christoffel symbols of the first kind,
    /// `h_ijk = ½(∂H_ij/∂q_k + ∂H_ik/∂q_j − ∂H_jk/∂q_i)`: the correct choice (erratum of 2.18),
    /// for which `Ḣ − 2C` is skew-symmetric and the thesis's reduction is exact.
    Christoffel,
    /// The symbol printed in (2.18), `h_ijk = ∂H_ij/∂q_k − ½ ∂H_jk/∂q_i` (after Asada–Slotine).
    /// It gives the right `C q̇` only when summed over all j and k; kept to demonstrate the
    /// erratum.
    AsadaSlotine,
}

/// The partial derivatives `∂H_ij/∂q_k` of a symmetric matrix, each computed on first use
/// and kept: the full model needs all of them, the reduced model only those its arm rows touch.
pub struct InertiaDerivatives<'a> {
    h: &'a Matrix,
    d: Vec<OnceCell<Expr>>,
}

impl<'a> InertiaDerivatives<'a> {
    /// Derivatives of the symmetric n×n `h`, none computed yet.
    pub fn new(h: &'a Matrix) -> Self {
        let n = h.len();
        Self {
            h,
            d: (0..n * n * n).map(|_| OnceCell::new()).collect(),
        }
    }

    /// `∂H_ij/∂q_k`.
    pub fn get(&self, i: usize, j: usize, k: usize) -> &Expr {
        let n = self.h.len();
        let (i, j) = if i <= j { (i, j) } else { (j, i) };
        self.d[(i * n + j) * n + k].get_or_init(|| self.h[i][j].diff(Var::Q(k)))
    }

    /// The symbol `h_ijk` of the chosen kind.
    pub fn symbol(&self, kind: Symbol, i: usize, j: usize, k: usize) -> Expr {
        let half = Rational::HALF;
        match kind {
            Symbol::Christoffel => {
                (&(self.get(i, j, k) + self.get(i, k, j)) - self.get(j, k, i)).scale(half)
            }
            Symbol::AsadaSlotine => self.get(i, j, k) - &self.get(j, k, i).scale(half),
        }
    }
}

/// Row `i` of `C` with `C_ij = Σ_k h_ijk q̇_k`, over columns `0..n`.
pub fn coriolis_row(d: &InertiaDerivatives, kind: Symbol, i: usize, n: usize) -> Vec<Expr> {
    (0..n)
        .map(|j| {
            (0..n)
                .map(|k| d.symbol(kind, i, j, k).mul_var(Var::Qd(k)))
                .sum()
        })
        .collect()
}

/// `C q̇` for a row of C: `Σ_j C_ij q̇_j`.
pub fn times_qd(row: &[Expr]) -> Expr {
    row.iter()
        .enumerate()
        .map(|(j, c)| c.mul_var(Var::Qd(j)))
        .sum()
}
