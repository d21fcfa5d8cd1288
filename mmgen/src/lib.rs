//! mmgen turns a mobile-manipulator description into an exact symbolic model and, from it, a
//! specialised `no_std` controller crate, following D. Omrčen, *Combined velocity and torque
//! control of a mobile robotic manipulator* (Univ. of Ljubljana, 2005).
//!
//! The data path is the module layout: [`robot`] (description → validated model), [`sym`]
//! (exact symbolic algebra), and the command line in [`cli`].

#![warn(missing_docs)]

pub mod cli;
pub mod codegen;
pub mod dynamics;
pub mod kinematics;
pub mod robot;
pub mod sym;

pub use robot::{Diagnostics, Robot};
