//! Linear substitution of coordinates, as the P transform (2.25) needs.

use std::collections::BTreeMap;

use super::Rational;
use super::expr::Expr;
use super::var::{Angle, MAX_JOINTS, Var};

/// The same kind of variable as `v`, for joint `j`.
fn like(v: Var, j: usize) -> Var {
    match v {
        Var::Q(_) => Var::Q(j),
        Var::Qd(_) => Var::Qd(j),
        Var::Qdd(_) => Var::Qdd(j),
    }
}

impl Expr {
    /// Substitutes `q_old = P q_new` (and, P being constant, `q̇_old = P q̇_new`,
    /// `q̈_old = P q̈_new`), where `p` is row-major with one row per old coordinate.
    ///
    /// Angles transform exactly: `k·q_old = k·(P q_new) = (Pᵀk)·q_new`. Polynomial variables are
    /// replaced by their linear combinations and expanded. Coordinates beyond P's size are left
    /// unchanged.
    ///
    /// # Panics
    /// If `p` is not square or is larger than [`MAX_JOINTS`].
    pub fn substitute_linear(&self, p: &[Vec<i64>]) -> Expr {
        let n = p.len();
        assert!(
            n <= MAX_JOINTS && p.iter().all(|row| row.len() == n),
            "P must be square and at most MAX_JOINTS wide"
        );
        let entry = |i: usize, j: usize| {
            if i < n && j < n {
                p[i][j]
            } else {
                i64::from(i == j)
            }
        };
        let mut images: BTreeMap<Var, Expr> = BTreeMap::new();
        let mut terms = Vec::with_capacity(self.terms.len());
        for &(key, c) in &self.terms {
            // k_new_j = Σ_i P_ij k_old_i.
            let mut angle = Angle::ZERO;
            for (j, kj) in angle.k.iter_mut().enumerate() {
                let acc: i64 = (0..MAX_JOINTS)
                    .filter(|&i| key.trig.k[i] != 0)
                    .map(|i| entry(i, j) * i64::from(key.trig.k[i]))
                    .sum();
                *kj = i8::try_from(acc).expect("angle coefficient overflow after substitution");
            }
            let mut term = if key.trig.sin {
                Expr::sin(angle)
            } else {
                Expr::cos(angle)
            }
            .scale(c);
            for (v, e) in key.mono.factors() {
                let replacement = images.entry(v).or_insert_with(|| {
                    (0..MAX_JOINTS)
                        .filter(|&j| entry(v.joint(), j) != 0)
                        .map(|j| Expr::var(like(v, j)).scale(Rational::from(entry(v.joint(), j))))
                        .sum()
                });
                for _ in 0..e {
                    term = &term * &*replacement;
                }
            }
            terms.extend(term.terms);
        }
        Expr::from_terms(terms)
    }
}
