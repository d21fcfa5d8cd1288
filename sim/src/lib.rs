//! Closed-loop simulation of mobile manipulators on the crates mmgen generates: the thesis's
//! chapter-5 experiments (D. Omrčen, 2005) on `xr4000_arm4` with their CSV, plots and AIAE
//! table (5.3), and generic scenarios on any robot of the table in [`robot`]: the plant, the
//! control schemes, the scenarios, and what they write.

pub mod control;
pub mod csv;
pub mod differential;
pub mod generic;
pub mod geometry;
pub mod identified;
pub mod identify;
pub mod linalg;
pub mod plant;
pub mod plot;
pub mod report;
pub mod robot;
pub mod run;
pub mod scenarios;
pub mod setup;
pub mod trajectory;
