//! The base parameters: the minimal set of linear combinations of the standard parameters that
//! determines the arm torques, found by exact elimination over ℚ.
//!
//! **Method.** Each standard parameter's regressor column is a vector of M canonical
//! expressions, that is, an exact rational coefficient vector over the basis functions
//! `m · t` of every row ([`Expr`]). The columns are offered one by one in a fixed order —
//! the arm's links from the base outward, within each link [`Standard::PREFERENCE`] — to a
//! forward elimination: a column is reduced against the pivots kept so far (each with its
//! leading basis function, the first of its first non-zero row); what is left is either zero,
//! and the column is the exact combination `Y_j = Σ_s c_js Y_(s)` of the kept ones, or not,
//! and the column is kept. The kept columns are the lexicographically first basis of the
//! column space in that order, so their number NB is its rank, exactly. With
//! `τ_m = Σ_j Y_j π_j`, collecting every eliminated column into the kept ones gives
//!
//! `τ_m = Σ_s Y_(s) β_s`, `β_s = π_(s) + Σ_(j eliminated) c_js π_j`,
//!
//! the regrouping formulas of the base parameters. A column that reduces to zero by itself
//! (a parameter with no effect, such as a first link's XX on a vertical axis) has no term in
//! any formula.
//!
//! **Limit: constant angles between joints.** The coefficients are found over ℚ. Where a
//! column involves one of the robot's constant angles φ (a joint axis at an angle other than a
//! quarter turn to the previous one, `alpha = 0.3`), a dependency whose coefficients are
//! `cos φ`, `sin φ` is not found, and the set can hold more parameters than the minimal one
//! ([`BaseParameters::may_not_be_minimal`]); `arm_torque = Y_β β` holds regardless. No robot
//! in `robots/` has such an angle between joints.

use super::regressor::{Column, standard_regressor};
use super::standard::Standard;
use crate::robot::Robot;
use crate::sym::{Expr, Rational};

/// A standard parameter: the body (its joint, 0-based over the whole robot) and which.
pub type StandardId = (usize, Standard);

/// The base parameters of a robot's arm rows.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BaseParameters {
    /// Every standard parameter with a column (the arm's bodies), in the order they were
    /// offered to the elimination.
    pub standard: Vec<StandardId>,
    /// Per base parameter β_s: its terms `(index into standard, coefficient)`, its own
    /// standard parameter first (coefficient 1), then the regrouped ones in offering order.
    pub formulas: Vec<Vec<(usize, Rational)>>,
    /// `Y_(s)`, the base regressor: per arm row, per base parameter, the kept standard
    /// parameter's column, so `τ_m = Σ_s Y_(s) β_s`.
    pub regressor: Vec<Vec<Expr>>,
    /// The standard parameters (indices into `standard`) that have no effect on the arm rows.
    pub unidentifiable: Vec<usize>,
    /// Some column involves a constant angle φ: the set is exact, but may not be minimal (see
    /// the module documentation).
    pub may_not_be_minimal: bool,
}

/// A column's leading row: its first non-zero one.
fn leading_row(column: &[Expr]) -> Option<usize> {
    column.iter().position(|e| !e.is_zero())
}

/// `a − f b`, row by row.
fn minus_scaled(a: &[Expr], f: &Rational, b: &[Expr]) -> Vec<Expr> {
    a.iter()
        .zip(b)
        .map(|(x, y)| x - &y.scale(f.clone()))
        .collect()
}

/// A kept column, reduced against the ones kept before it, and what it is in terms of the
/// kept columns themselves.
struct Pivot {
    /// The reduced column.
    reduced: Vec<Expr>,
    /// `reduced = Σ_s combination[s] Y_(s)` over the kept columns so far.
    combination: Vec<Rational>,
}

impl BaseParameters {
    /// Derives the standard regressor of `robot`'s arm rows and reduces it.
    pub fn new(robot: &Robot) -> Self {
        Self::from_columns(standard_regressor(robot))
    }

    /// Reduces the columns of [`standard_regressor`] (in any order: they are offered in the
    /// documented one).
    pub fn from_columns(mut columns: Vec<Column>) -> Self {
        let rank = |c: &Column| {
            let preference = Standard::PREFERENCE
                .iter()
                .position(|&p| p == c.parameter)
                .unwrap_or(0);
            (c.link, preference)
        };
        columns.sort_by_key(rank);
        Self::reduce(columns)
    }

    /// The elimination of the module documentation, over `columns` in their order.
    fn reduce(columns: Vec<Column>) -> Self {
        let mut pivots: Vec<Pivot> = Vec::new();
        let mut kept: Vec<usize> = Vec::new();
        let mut formulas: Vec<Vec<(usize, Rational)>> = Vec::new();
        let mut unidentifiable = Vec::new();
        for (j, column) in columns.iter().enumerate() {
            let mut v = column.torques.clone();
            // v = Y_j − Σ_s x[s] Y_(s) throughout.
            let mut x: Vec<Rational> = vec![Rational::ZERO; kept.len()];
            for pivot in &pivots {
                let Some(row) = leading_row(&pivot.reduced) else {
                    continue;
                };
                let Some(f) = v[row].elimination_factor(&pivot.reduced[row]) else {
                    continue;
                };
                v = minus_scaled(&v, &f, &pivot.reduced);
                for (xs, cs) in x.iter_mut().zip(&pivot.combination) {
                    *xs += &(&f * cs);
                }
            }
            if v.iter().all(Expr::is_zero) {
                if x.iter().all(Rational::is_zero) {
                    unidentifiable.push(j);
                }
                for (s, xs) in x.iter().enumerate() {
                    if !xs.is_zero() {
                        formulas[s].push((j, xs.clone()));
                    }
                }
            } else {
                // reduced = Y_j − Σ x[s] Y_(s): its combination is e_new − x.
                let mut combination: Vec<Rational> = x.iter().map(|c| -c).collect();
                combination.push(Rational::ONE);
                for p in &mut pivots {
                    p.combination.push(Rational::ZERO);
                }
                pivots.push(Pivot {
                    reduced: v,
                    combination,
                });
                kept.push(j);
                formulas.push(vec![(j, Rational::ONE)]);
            }
        }
        let rows = columns.first().map_or(0, |c| c.torques.len());
        let regressor = (0..rows)
            .map(|r| {
                kept.iter()
                    .map(|&j| columns[j].torques[r].clone())
                    .collect()
            })
            .collect();
        let may_not_be_minimal = columns
            .iter()
            .any(|c| c.torques.iter().any(Expr::involves_constant_angles));
        Self {
            standard: columns.iter().map(|c| (c.link, c.parameter)).collect(),
            formulas,
            regressor,
            unidentifiable,
            may_not_be_minimal,
        }
    }

    /// The standard parameter each base parameter is the regrouping of (its own: the kept
    /// column of `regressor`), in order.
    pub fn kept(&self) -> Vec<StandardId> {
        self.formulas
            .iter()
            .map(|f| self.standard[f[0].0])
            .collect()
    }

    /// NB, the number of base parameters.
    pub fn len(&self) -> usize {
        self.formulas.len()
    }

    /// Whether there are none (an arm whose torques do not depend on any parameter).
    pub fn is_empty(&self) -> bool {
        self.formulas.is_empty()
    }

    /// The base parameters' values for `robot`'s own numbers: `β_s = Σ c π`, exact constant
    /// expressions (rationals, or expressions in the robot's constant angles).
    pub fn values(&self, robot: &Robot) -> Vec<Expr> {
        self.formulas
            .iter()
            .map(|terms| {
                terms
                    .iter()
                    .map(|(j, c)| {
                        let (link, parameter) = self.standard[*j];
                        parameter.value(&robot.joints[link].link).scale(c.clone())
                    })
                    .sum()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::BaseParameters;
    use crate::codegen::Derived;
    use crate::robot::Robot;
    use crate::sym::Expr;

    /// `Σ_s Y_(s) β_s` with the description's values is the emitted `arm_torque`'s model term
    /// for term, exactly, and the thesis arm has 12 base parameters on its platform.
    #[test]
    fn the_base_regressor_times_the_values_is_the_arm_torque_exactly() {
        for (name, text, nb) in [
            (
                "xr4000_arm4",
                include_str!("../../../robots/xr4000_arm4.toml"),
                12,
            ),
            (
                "arm4_fixed",
                include_str!("../../../robots/arm4_fixed.toml"),
                10,
            ),
            (
                "puma560_xr4000",
                include_str!("../../../robots/puma560_xr4000.toml"),
                38,
            ),
        ] {
            let robot = Robot::from_toml(name, text).unwrap();
            let derived = Derived::new(&robot);
            let base: &BaseParameters = &derived.base;
            assert_eq!(base.len(), nb, "{name}");
            assert!(!base.may_not_be_minimal, "{name}");
            let values = base.values(&robot);
            let tau = crate::codegen::functions::arm_torque(&derived.reduced);
            for (r, row) in base.regressor.iter().enumerate() {
                let sum: Expr = row.iter().zip(&values).map(|(y, b)| y * b).sum();
                assert_eq!(sum, tau[r], "{name}: row {r}");
            }
        }
    }
}
