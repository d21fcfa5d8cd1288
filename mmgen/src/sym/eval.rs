//! Floating-point evaluation, for tests and cross-checks (never used during derivation).

use super::expr::Expr;
use super::term::Trig;
use super::var::{MAX_JOINTS, Var};

/// A state at which to evaluate: joint coordinates, velocities and accelerations
/// (radians or metres, per second, per second squared), and the values of the constant angles
/// ([`super::Angle::constant`], the robot's [`crate::Robot::constant_angles`]). Missing joint
/// entries count as zero; a missing constant angle is a mistake (checked in debug builds).
#[derive(Clone, Copy, Debug, Default)]
pub struct Point<'a> {
    /// The constant angles φ, radians.
    pub angles: &'a [f64],
    /// q.
    pub q: &'a [f64],
    /// q̇.
    pub qd: &'a [f64],
    /// q̈.
    pub qdd: &'a [f64],
}

impl Point<'_> {
    /// The value of a variable at this point.
    pub fn value(&self, v: Var) -> f64 {
        let (values, i) = match v {
            Var::Q(i) => (self.q, i),
            Var::Qd(i) => (self.qd, i),
            Var::Qdd(i) => (self.qdd, i),
        };
        values.get(i).copied().unwrap_or(0.0)
    }
}

impl Trig {
    /// Its value at a point.
    pub fn eval(&self, point: &Point<'_>) -> f64 {
        let joints = (0..MAX_JOINTS)
            .filter(|&i| self.k[i] != 0)
            .map(|i| f64::from(self.k[i]) * point.value(Var::Q(i)));
        let constants = self
            .constant_coefficients()
            .iter()
            .enumerate()
            .filter(|(_, k)| **k != 0)
            .map(|(f, &k)| {
                // A point must give every constant angle an expression holds.
                debug_assert!(
                    f < point.angles.len(),
                    "constant angle φ{} has no value",
                    f + 1
                );
                f64::from(k) * point.angles.get(f).copied().unwrap_or(0.0)
            });
        let angle: f64 = joints.chain(constants).sum();
        if self.sin { angle.sin() } else { angle.cos() }
    }
}

impl Expr {
    /// The value at `point`, term by term (straightforward, not fast).
    pub fn eval(&self, point: &Point<'_>) -> f64 {
        self.terms
            .iter()
            .map(|(key, c)| {
                let mut x = c.to_f64();
                for (v, e) in key.mono.factors() {
                    x *= point.value(v).powi(i32::from(e));
                }
                if !key.trig.is_one() {
                    x *= key.trig.eval(point);
                }
                x
            })
            .sum()
    }
}
