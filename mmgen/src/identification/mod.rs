//! Identification: the standard inertial parameters, the arm rows' regressor in them, and the
//! exact base parameters.
//!
//! The arm's drives measure the arm rows of the model (2.24); the platform is velocity
//! controlled, so its rows are never measured. Those rows are linear in every arm body's ten
//! standard parameters ([`Standard`]): `τ_m = Σ_j Y_j(q, q̇, q̈) π_j` ([`standard_regressor`]).
//! Not every π_j is identifiable from them: [`BaseParameters`] finds, exactly, the minimal set
//! of linear combinations β that is (the base parameters), with `τ_m = Y_β β`.
//!
//! **Which set.** These are the base parameters of the arm rows *on the moving platform*, in the
//! full coordinates q = [q_p; q_m]: the platform's accelerations act on the arm's bodies as
//! gravity in the floor plane does, so more combinations are identifiable than for the same arm
//! on a fixed base (12 instead of 10 for the thesis's 4-link arm). A robot without a platform
//! has the fixed-base set.

mod base;
mod display;
mod regressor;
mod standard;

pub use base::{BaseParameters, StandardId};
pub use regressor::{Column, link_columns, standard_regressor};
pub use standard::Standard;
