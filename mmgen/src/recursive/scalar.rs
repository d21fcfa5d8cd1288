//! The numbers the recursive algorithms run on: canonical expressions (to prove the result
//! equal to the Lagrange model), traced values (to record the program that is emitted), and
//! dual numbers over either (for time derivatives and derivatives along q̇).

use std::cell::RefCell;
use std::rc::Rc;

use crate::sym::Expr;
use crate::sym::lower::{Tape, Value};

/// A commutative ring the algorithms compute in, with the constants of a description.
pub trait Scalar: Clone {
    /// A joint-independent expression: a rational, or exact in the constant angles.
    fn constant(e: &Expr) -> Self;
    /// `self + other`.
    fn add(&self, other: &Self) -> Self;
    /// `self − other`.
    fn sub(&self, other: &Self) -> Self;
    /// `self · other`.
    fn mul(&self, other: &Self) -> Self;
    /// `−self`.
    fn neg(&self) -> Self;
    /// `true` only if the value is known to be zero (so that work on it can be skipped).
    fn is_zero(&self) -> bool;

    /// Zero.
    fn zero() -> Self {
        Self::constant(&Expr::zero())
    }
}

impl Scalar for Expr {
    fn constant(e: &Expr) -> Self {
        e.clone()
    }
    fn add(&self, other: &Self) -> Self {
        self + other
    }
    fn sub(&self, other: &Self) -> Self {
        self - other
    }
    fn mul(&self, other: &Self) -> Self {
        self * other
    }
    fn neg(&self) -> Self {
        -self
    }
    fn is_zero(&self) -> bool {
        Expr::is_zero(self)
    }
}

/// A value on a shared [`Tape`]. Constants need no tape; the first operation with a computed
/// value records onto that value's tape.
#[derive(Clone)]
pub enum Traced {
    /// Known exactly.
    Const(Expr),
    /// Computed on the tape.
    On(Rc<RefCell<Tape>>, Value),
}

impl Traced {
    /// The value as the tape sees it.
    pub fn value(&self) -> Value {
        match self {
            Traced::Const(e) => Value::Const(e.clone()),
            Traced::On(_, v) => v.clone(),
        }
    }

    fn binary(&self, other: &Self, op: fn(&mut Tape, &Value, &Value) -> Value) -> Self {
        let tape = match (self, other) {
            (Traced::On(t, _), _) | (_, Traced::On(t, _)) => t.clone(),
            (Traced::Const(_), Traced::Const(_)) => {
                // Constants fold without a tape, exactly as the tape would fold them.
                let mut scratch = Tape::new(crate::sym::lower::TrigMode::Inline);
                return match op(&mut scratch, &self.value(), &other.value()) {
                    Value::Const(e) => Traced::Const(e),
                    // Unreachable for two constants; kept total.
                    Value::Id(_) => Traced::Const(Expr::zero()),
                };
            }
        };
        let v = op(&mut tape.borrow_mut(), &self.value(), &other.value());
        match v {
            Value::Const(e) => Traced::Const(e),
            v => Traced::On(tape, v),
        }
    }
}

impl Scalar for Traced {
    fn constant(e: &Expr) -> Self {
        Traced::Const(e.clone())
    }
    fn add(&self, other: &Self) -> Self {
        self.binary(other, Tape::add)
    }
    fn sub(&self, other: &Self) -> Self {
        self.binary(other, Tape::sub)
    }
    fn mul(&self, other: &Self) -> Self {
        self.binary(other, Tape::mul)
    }
    fn neg(&self) -> Self {
        match self {
            Traced::Const(e) => Traced::Const(-e),
            Traced::On(t, v) => {
                let n = t.borrow_mut().neg(v);
                Traced::On(t.clone(), n)
            }
        }
    }
    fn is_zero(&self) -> bool {
        matches!(self, Traced::Const(e) if e.is_zero())
    }
}

/// `v + ε d` with `ε² = 0`: the derivative `d` of `v` along one direction.
#[derive(Clone)]
pub struct Dual<S> {
    /// The value.
    pub v: S,
    /// Its derivative.
    pub d: S,
}

impl<S: Scalar> Dual<S> {
    /// `v` as a constant of the derivative (`d = 0`).
    pub fn of_constant(v: &S) -> Self {
        Dual {
            v: v.clone(),
            d: S::zero(),
        }
    }
}

impl<S: Scalar> Scalar for Dual<S> {
    fn constant(e: &Expr) -> Self {
        Dual {
            v: S::constant(e),
            d: S::zero(),
        }
    }
    fn add(&self, o: &Self) -> Self {
        Dual {
            v: self.v.add(&o.v),
            d: self.d.add(&o.d),
        }
    }
    fn sub(&self, o: &Self) -> Self {
        Dual {
            v: self.v.sub(&o.v),
            d: self.d.sub(&o.d),
        }
    }
    fn mul(&self, o: &Self) -> Self {
        // (a + ε a')(b + ε b') = ab + ε (a' b + a b'); zero parts skipped.
        let d = match (self.d.is_zero(), o.d.is_zero()) {
            (true, true) => S::zero(),
            (true, false) => self.v.mul(&o.d),
            (false, true) => self.d.mul(&o.v),
            (false, false) => self.d.mul(&o.v).add(&self.v.mul(&o.d)),
        };
        Dual {
            v: self.v.mul(&o.v),
            d,
        }
    }
    fn neg(&self) -> Self {
        Dual {
            v: self.v.neg(),
            d: self.d.neg(),
        }
    }
    fn is_zero(&self) -> bool {
        self.v.is_zero() && self.d.is_zero()
    }
}
