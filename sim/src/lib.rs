//! Closed-loop simulation of the thesis's chapter-5 experiments (D. Omrčen, 2005) on the
//! generated `xr4000_arm4` crate: the plant, the three control schemes, the scenarios, and
//! their CSV, plots and AIAE table (5.3).

pub mod control;
pub mod csv;
pub mod geometry;
pub mod linalg;
pub mod plant;
pub mod plot;
pub mod report;
pub mod run;
pub mod scenarios;
pub mod setup;
pub mod trajectory;
