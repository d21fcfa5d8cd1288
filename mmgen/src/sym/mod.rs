//! The symbolic engine: exact, canonical algebra for the expressions robot dynamics produce,
//! and its lowering to straight-line code.
//!
//! # Design
//!
//! An [`Expr`] is a sparse sum of terms `c · m · t` with an exact [`Rational`] coefficient `c`,
//! a monomial `m` in the polynomial variables ([`Var`]: prismatic coordinates, velocities,
//! accelerations) and one trigonometric *Fourier basis function* `t` — `1`, `cos(k·q)` or
//! `sin(k·q)` for an integer vector `k` in normal form (see [`Expr`] for the invariants). Terms
//! are kept sorted by key in a `Vec`, so:
//!
//! - equality of functions is equality of representations; the zero test is `is_empty`;
//! - sums are linear merges, products are a pairwise product-to-sum expansion followed by one
//!   sort-and-merge, derivatives act term by term without changing the key order's shape;
//! - output is deterministic: no hash-map iteration order reaches a result.
//!
//! Keys are fixed-size arrays (angle coefficients `[i8; 16]`, exponents `[u8; 48]`), compared
//! as bytes: no interning table, no allocation per key, and no lifetime tying an expression to
//! a context. The price is a limit of [`MAX_JOINTS`] = 16 joints.
//!
//! **Rejected alternatives.** (1) Products of single-angle `sin q_i`, `cos q_i` reduced by
//! `s² = 1 − c²`: also canonical, but `cos(q3+q4+q5)` becomes four products of three factors,
//! and the dynamics of a chain balloon accordingly; the thesis itself writes `c_43`. (2) A
//! general expression DAG with rewriting (egg-style e-graphs): equality becomes a search, not
//! a comparison, and derivations of this size do not need it. (3) `f64` coefficients: the
//! reduced-versus-full comparison must be exact.
//!
//! [`lower`] turns a set of expressions into one SSA program with shared subexpressions,
//! the joint angles' sines and cosines, angle sums by the addition formulas, and a greedy Horner
//! pass that factors common factors out of sums; it reports operation counts.

mod calculus;
mod display;
mod eval;
mod expr;
pub mod lower;
pub mod matrix;
mod quasi;
mod rational;
mod subst;
mod term;
mod var;

pub use calculus::TimeDerivativeError;
pub use eval::Point;
pub use expr::Expr;
pub use matrix::{Mat3, Matrix, Vec3};
pub use quasi::{InU, QuasiError, VelocityMap};
pub use rational::{DecimalError, MAX_DECIMAL_EXPONENT, Rational};
pub use subst::SubstitutionError;
pub(crate) use term::capacity_overflow;
pub use var::{Angle, MAX_COEFFICIENT, MAX_CONSTANT_ANGLES, MAX_JOINTS, Var};
