//! Linear substitution of coordinates, as the P transform (2.25) needs.

use std::collections::BTreeMap;

use super::Rational;
use super::expr::Expr;
use super::var::{Angle, MAX_COEFFICIENT, MAX_JOINTS, Var};

/// Why [`Expr::substitute_linear`] cannot apply a matrix.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SubstitutionError {
    /// The matrix is not square, or is wider than the expressions' joints.
    #[error("P must be square and at most {MAX_JOINTS} wide, got {rows} rows")]
    Shape {
        /// Its number of rows.
        rows: usize,
    },
    /// An angle's new coefficients `Pᵀk` leave ±[`MAX_COEFFICIENT`].
    #[error("an angle coefficient after substitution exceeds ±{MAX_COEFFICIENT}")]
    Coefficient,
}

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
    /// # Errors
    /// If `p` is not square or is wider than [`MAX_JOINTS`], or a transformed angle's
    /// coefficient leaves ±[`MAX_COEFFICIENT`].
    pub fn substitute_linear(&self, p: &[Vec<i64>]) -> Result<Expr, SubstitutionError> {
        let n = p.len();
        if n > MAX_JOINTS || p.iter().any(|row| row.len() != n) {
            return Err(SubstitutionError::Shape { rows: n });
        }
        let entry = |i: usize, j: usize| {
            if i < n && j < n {
                p[i][j]
            } else {
                i64::from(i == j)
            }
        };
        let mut images: BTreeMap<Var, Expr> = BTreeMap::new();
        let mut terms = Vec::with_capacity(self.terms.len());
        for (key, c) in &self.terms {
            // k_new_j = Σ_i P_ij k_old_i.
            // Constant angles (after the joints) are not coordinates: they stay.
            let mut angle = Angle::ZERO;
            angle.k[MAX_JOINTS..].copy_from_slice(key.trig.constant_coefficients());
            for (j, kj) in angle.k.iter_mut().take(MAX_JOINTS).enumerate() {
                let acc: Option<i64> = (0..MAX_JOINTS)
                    .filter(|&i| key.trig.k[i] != 0)
                    .try_fold(0i64, |acc, i| {
                        acc.checked_add(entry(i, j).checked_mul(i64::from(key.trig.k[i]))?)
                    });
                *kj = acc
                    .and_then(|k| i8::try_from(k).ok())
                    .filter(|k| k.unsigned_abs() <= MAX_COEFFICIENT.unsigned_abs())
                    .ok_or(SubstitutionError::Coefficient)?;
            }
            let mut term = if key.trig.sin {
                Expr::sin(angle)
            } else {
                Expr::cos(angle)
            }
            .scale(c.clone());
            for (v, e) in key.mono.factors() {
                // Variables of an expression are below MAX_JOINTS, and so are their images.
                let replacement = images.entry(v).or_insert_with(|| {
                    (0..MAX_JOINTS)
                        .filter(|&j| entry(v.joint(), j) != 0)
                        .filter_map(|j| {
                            let x = Expr::var(like(v, j))?;
                            Some(x.scale(Rational::from(entry(v.joint(), j))))
                        })
                        .sum()
                });
                for _ in 0..e {
                    term = &term * &*replacement;
                }
            }
            terms.extend(term.terms);
        }
        Ok(Expr::from_terms(terms))
    }
}
