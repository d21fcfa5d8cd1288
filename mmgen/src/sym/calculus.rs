//! Partial and total time derivatives.

use super::Rational;
use super::expr::Expr;
use super::term::{Key, Mono};
use super::var::{MAX_JOINTS, Var};

/// Why an expression has no representable time derivative.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum TimeDerivativeError {
    /// The expression contains an acceleration, whose derivative (jerk) is not a variable.
    #[error(
        "the expression contains the acceleration q̈{0}, whose time derivative is not representable"
    )]
    Acceleration(usize),
}

impl Expr {
    /// The partial derivative `∂self/∂v`. For `Var::Q(i)` this differentiates both the
    /// polynomial occurrences of q_i and the angles it enters: `∂cos(k·q)/∂q_i = −k_i sin(k·q)`,
    /// `∂sin(k·q)/∂q_i = k_i cos(k·q)`.
    pub fn diff(&self, v: Var) -> Expr {
        // No expression holds a variable beyond the keys: its derivative is zero.
        let Some(slot) = v.slot() else {
            return Expr::zero();
        };
        let angle = match v {
            Var::Q(i) => Some(i),
            _ => None,
        };
        let mut terms = Vec::with_capacity(2 * self.terms.len());
        for (key, c) in &self.terms {
            let e = key.mono.e[slot];
            if e > 0 {
                let mut mono = key.mono;
                mono.e[slot] -= 1;
                terms.push((
                    Key {
                        trig: key.trig,
                        mono,
                    },
                    c * &Rational::from(i64::from(e)),
                ));
            }
            if let Some(i) = angle {
                let k = key.trig.k[i];
                if k != 0 {
                    // Flipping cos ↔ sin keeps k, so the basis function stays normalised.
                    let mut trig = key.trig;
                    trig.sin = !trig.sin;
                    let factor = if key.trig.sin {
                        i64::from(k)
                    } else {
                        -i64::from(k)
                    };
                    terms.push((
                        Key {
                            trig,
                            mono: key.mono,
                        },
                        c * &Rational::from(factor),
                    ));
                }
            }
        }
        Expr::from_terms(terms)
    }

    /// The total time derivative along a trajectory q(t):
    /// `d/dt f = Σ_i ∂f/∂q_i · q̇_i + ∂f/∂q̇_i · q̈_i`.
    ///
    /// # Errors
    /// If the expression contains an acceleration.
    pub fn time_derivative(&self) -> Result<Expr, TimeDerivativeError> {
        let mut used_q = [false; MAX_JOINTS];
        let mut used_qd = [false; MAX_JOINTS];
        for (key, _) in &self.terms {
            for (v, _) in key.mono.factors() {
                match v {
                    Var::Q(i) => used_q[i] = true,
                    Var::Qd(i) => used_qd[i] = true,
                    Var::Qdd(i) => return Err(TimeDerivativeError::Acceleration(i)),
                }
            }
            // Constant angles (the slots after the joints) have no time derivative.
            for (i, &k) in key.trig.coefficients().iter().enumerate() {
                used_q[i] |= k != 0;
            }
        }
        let mut total = Vec::new();
        for i in 0..MAX_JOINTS {
            // Joints below MAX_JOINTS always have velocity and acceleration slots.
            if used_q[i]
                && let Some(qd) = Mono::var(Var::Qd(i))
            {
                total.extend(self.diff(Var::Q(i)).terms_times(qd));
            }
            if used_qd[i]
                && let Some(qdd) = Mono::var(Var::Qdd(i))
            {
                total.extend(self.diff(Var::Qd(i)).terms_times(qdd));
            }
        }
        Ok(Expr::from_terms(total))
    }

    /// The terms of `self · m`, not yet merged.
    fn terms_times(self, m: Mono) -> impl Iterator<Item = (Key, Rational)> {
        self.terms.into_iter().map(move |(k, c)| {
            (
                Key {
                    trig: k.trig,
                    mono: k.mono.times(&m),
                },
                c,
            )
        })
    }
}
