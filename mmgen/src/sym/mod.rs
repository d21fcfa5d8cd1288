//! The symbolic engine.
//!
//! Every number that enters a derivation is exact: a description's decimal `0.184` becomes the
//! [`Rational`] `23/125`, never an `f64`. The polynomial-in-trigonometric-functions algebra built
//! on these coefficients is the subject of the "Symbolic engine" issue; this module currently
//! holds its coefficient field.

mod rational;

pub use rational::{DecimalError, Rational};
