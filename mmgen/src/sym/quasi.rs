//! Quasi-velocities: a velocity map `q̇ = T(q) u` (a differential drive's `q̇_p = S(θ) ν`), the
//! substitution of it into an expression in `(q, q̇, q̈)`, and the time derivative along it.
//!
//! An expression *in u* ([`InU`]) holds the quasi-velocity `u_j` where an expression in the
//! joint velocities holds `q̇_j`, and `u̇_j` where it holds `q̈_j`: the same monomial slots
//! (`Var::Qd(j)`, `Var::Qdd(j)`), read as u and u̇. The wrapper keeps the two readings apart;
//! a variable kind of their own would widen every monomial key of the engine by two thirds
//! for the few expressions that need one.
//!
//! With `q̇ = T u`, `q̈ = T u̇ + Ṫ u` where `Ṫ = Σ_k ∂T/∂q_k q̇_k` is the time derivative through
//! T ([`VelocityMap::drift`]). Every operation is exact.

use super::calculus::TimeDerivativeError;
use super::expr::Expr;
use super::rational::Rational;
use super::var::{Angle, MAX_JOINTS, Var};

/// An expression in `(q, u, u̇)`: `Var::Qd(j)` is `u_j`, `Var::Qdd(j)` is `u̇_j`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InU(pub Expr);

/// Why a [`VelocityMap`] cannot be built.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum QuasiError {
    /// T is not square, or is wider than the engine's joints.
    #[error("T must be square and at most {MAX_JOINTS} wide, got {rows} rows")]
    Shape {
        /// Its number of rows.
        rows: usize,
    },
    /// An entry of T holds a velocity or an acceleration: T may depend on q only.
    #[error("T({row}, {column}) depends on a velocity or an acceleration")]
    NotConfiguration {
        /// The entry's row.
        row: usize,
        /// The entry's column.
        column: usize,
    },
}

/// The velocity map `q̇ = T(q) u`, n × n (a constrained coordinate is a zero column).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VelocityMap {
    t: Vec<Vec<Expr>>,
    /// `q̇_i = (T u)_i`, in u.
    velocity: Vec<Expr>,
    /// `(Ṫ u)_i`, in u.
    drift: Vec<Expr>,
}

impl VelocityMap {
    /// The map of `t` (row-major, one row per joint velocity), whose entries depend on q only.
    ///
    /// # Errors
    /// If `t` is not square or is wider than [`MAX_JOINTS`], or an entry holds a velocity or
    /// an acceleration.
    pub fn new(t: Vec<Vec<Expr>>) -> Result<Self, QuasiError> {
        let n = t.len();
        if n > MAX_JOINTS || t.iter().any(|row| row.len() != n) {
            return Err(QuasiError::Shape { rows: n });
        }
        for (row, entries) in t.iter().enumerate() {
            for (column, e) in entries.iter().enumerate() {
                let moving = e.terms.iter().any(|(key, _)| {
                    key.mono
                        .factors()
                        .any(|(v, _)| matches!(v, Var::Qd(_) | Var::Qdd(_)))
                });
                if moving {
                    return Err(QuasiError::NotConfiguration { row, column });
                }
            }
        }
        let u = |j: usize| Expr::var(Var::Qd(j)).unwrap_or_else(Expr::zero);
        let velocity: Vec<Expr> = t
            .iter()
            .map(|row| row.iter().enumerate().map(|(j, e)| e * &u(j)).sum())
            .collect();
        // (Ṫ u)_i = Σ_j (Σ_k ∂T_ij/∂q_k q̇_k) u_j with q̇ = T u.
        let drift = t
            .iter()
            .map(|row| {
                row.iter()
                    .enumerate()
                    .map(|(j, e)| {
                        let rate: Expr = (0..n).map(|k| &e.diff(Var::Q(k)) * &velocity[k]).sum();
                        &rate * &u(j)
                    })
                    .sum()
            })
            .collect();
        Ok(Self { t, velocity, drift })
    }

    /// A differential drive on the first three of `n` joints (x, y and the heading θ, world
    /// frame) whose wheel axle's midpoint is at `axle` (x_a) on the platform frame's x axis:
    /// `q̇_p = S(θ) (v, ω)` with `S = [[cos θ, x_a sin θ], [sin θ, −x_a cos θ], [0, 1]]`; the
    /// quasi-velocities `u = (v, ω, v⊥, q̇_m)`, the third (the axle's sideways speed, zero by
    /// the constraint) a zero column, the arm's the identity.
    ///
    /// # Errors
    /// If `n` is below 3 or above [`MAX_JOINTS`].
    pub fn differential(n: usize, axle: &Rational) -> Result<Self, QuasiError> {
        if !(3..=MAX_JOINTS).contains(&n) {
            return Err(QuasiError::Shape { rows: n });
        }
        let theta = Angle::joint(2).ok_or(QuasiError::Shape { rows: n })?;
        let (c, s) = (Expr::cos(theta), Expr::sin(theta));
        let mut t = vec![vec![Expr::zero(); n]; n];
        t[0][0] = c.clone();
        t[0][1] = s.scale(axle.clone());
        t[1][0] = s;
        t[1][1] = c.scale(-axle.clone());
        t[2][1] = Expr::one();
        for (i, row) in t.iter_mut().enumerate().skip(3) {
            row[i] = Expr::one();
        }
        Self::new(t)
    }

    /// T.
    pub fn t(&self) -> &[Vec<Expr>] {
        &self.t
    }

    /// `q̇ = T u`, one expression in u per joint.
    pub fn velocity(&self) -> &[Expr] {
        &self.velocity
    }

    /// `Ṫ u`, the time derivative through T applied to u, one expression in u per joint.
    pub fn drift(&self) -> &[Expr] {
        &self.drift
    }

    /// An expression in `(q, q̇, q̈)` in the quasi-velocities: `q̇ ↦ T u` and
    /// `q̈ ↦ T u̇ + Ṫ u`, simultaneously, expanded.
    pub fn substitute(&self, e: &Expr) -> InU {
        let n = self.t.len();
        let accel = |i: usize| -> Expr {
            let ud = |j: usize| Expr::var(Var::Qdd(j)).unwrap_or_else(Expr::zero);
            let tu: Expr = (0..n).map(|j| &self.t[i][j] * &ud(j)).sum();
            &tu + &self.drift[i]
        };
        let mut terms = Vec::with_capacity(e.terms.len());
        for (key, c) in &e.terms {
            let mut term = Expr::from_terms(vec![(
                super::term::Key {
                    trig: key.trig,
                    mono: super::term::Mono::ONE,
                },
                c.clone(),
            )]);
            for (v, power) in key.mono.factors() {
                let image = match v {
                    Var::Q(_) => Expr::var(v).unwrap_or_else(Expr::zero),
                    Var::Qd(i) if i < n => self.velocity[i].clone(),
                    Var::Qdd(i) if i < n => accel(i),
                    // Beyond T: unchanged (u_i = q̇_i).
                    Var::Qd(_) | Var::Qdd(_) => Expr::var(v).unwrap_or_else(Expr::zero),
                };
                for _ in 0..power {
                    term = &term * &image;
                }
            }
            terms.extend(term.terms);
        }
        InU(Expr::from_terms(terms))
    }

    /// The time derivative of an expression in `(q, u)` along `q̇ = T u`:
    /// `Σ_k ∂f/∂q_k (T u)_k + Σ_j ∂f/∂u_j u̇_j`, in u.
    ///
    /// # Errors
    /// If the expression holds a `u̇`.
    pub fn time_derivative(&self, f: &InU) -> Result<InU, TimeDerivativeError> {
        for (key, _) in &f.0.terms {
            if let Some((Var::Qdd(i), _)) =
                key.mono.factors().find(|(v, _)| matches!(v, Var::Qdd(_)))
            {
                return Err(TimeDerivativeError::Acceleration(i));
            }
        }
        let n = self.t.len();
        let along_q: Expr = (0..n)
            .map(|k| &f.0.diff(Var::Q(k)) * &self.velocity[k])
            .sum();
        let along_u: Expr = (0..MAX_JOINTS)
            .filter_map(|j| {
                let ud = Expr::var(Var::Qdd(j))?;
                Some(&f.0.diff(Var::Qd(j)) * &ud)
            })
            .sum();
        Ok(InU(&along_q + &along_u))
    }

    /// `A T` of a matrix `A` with n columns in the joint coordinates (a Jacobian's rows in u).
    pub fn right(&self, a: &[Vec<Expr>]) -> Vec<Vec<Expr>> {
        let n = self.t.len();
        a.iter()
            .map(|row| {
                (0..n)
                    .map(|j| (0..n).map(|k| &row[k] * &self.t[k][j]).sum())
                    .collect()
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_unicycle_drift_is_omega_times_the_turned_columns() {
        // x_a = −1/4: Ṡ ν = ω (−v sin θ + x_a ω cos θ, v cos θ + x_a ω sin θ, 0).
        let axle = Rational::new(-1, 4).unwrap();
        let map = VelocityMap::differential(4, &axle).unwrap();
        let theta = Angle::joint(2).unwrap();
        let (c, s) = (Expr::cos(theta), Expr::sin(theta));
        let (v, w) = (
            Expr::var(Var::Qd(0)).unwrap(),
            Expr::var(Var::Qd(1)).unwrap(),
        );
        let expected_x = &(&(&s * &v) * &w).scale(Rational::integer(-1))
            + &(&(&c * &w) * &w).scale(axle.clone());
        let expected_y = &(&(&c * &v) * &w) + &(&(&s * &w) * &w).scale(axle.clone());
        assert_eq!(map.drift()[0], expected_x);
        assert_eq!(map.drift()[1], expected_y);
        assert!(map.drift()[2].is_zero() && map.drift()[3].is_zero());
        // The slot's column is zero: u_2 appears nowhere.
        assert!(map.velocity().iter().all(|e| e.diff(Var::Qd(2)).is_zero()));
    }

    #[test]
    fn substituting_then_differentiating_is_differentiating_then_substituting() {
        // f = x + sin θ · q4 (a point's coordinate): d/dt f = ẋ + cos θ θ̇ q4 + sin θ q̇4, and its
        // image in u must equal the time derivative of f's image along q̇ = T u.
        let map = VelocityMap::differential(4, &Rational::new(1, 3).unwrap()).unwrap();
        let theta = Angle::joint(2).unwrap();
        let f =
            &Expr::var(Var::Q(0)).unwrap() + &(&Expr::sin(theta) * &Expr::var(Var::Q(3)).unwrap());
        let in_u = map.substitute(&f);
        let rate = map.time_derivative(&in_u).unwrap();
        let rate_then = map.substitute(&f.time_derivative().unwrap());
        assert_eq!(rate, rate_then);
        // And once more: the acceleration.
        let second = map.substitute(&f.time_derivative().unwrap().time_derivative().unwrap());
        assert_eq!(map.time_derivative(&rate).unwrap(), second);
        // A u̇ has no derivative here.
        assert_eq!(
            map.time_derivative(&second),
            Err(TimeDerivativeError::Acceleration(0))
        );
    }
}
