//! Code generation: the derived model → a specialised `#![no_std]`, allocation-free crate.
//!
//! The data path: [`functions`] lists what the crate computes (in the description's own
//! coordinates), [`emit`] lowers each function to straight-line Rust tokens, [`crate_files`]
//! assembles and formats the files, and [`write`](mod@write) puts them on disk (or checks them).

// TODO(merge): crate_files and functions are being rewritten in parallel; their expects (the
// controller template and the emitted tokens parse, kinematic terms hold no accelerations) go
// with that work.
#[allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]
pub mod crate_files;
pub mod emit;
#[allow(clippy::expect_used, clippy::unwrap_used, clippy::panic)]
pub mod functions;
pub mod write;

pub use functions::Derived;

use crate::robot::Robot;
use crate::sym::lower::OpCount;

/// One file of the emitted crate.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GeneratedFile {
    /// Path relative to the crate's directory, `/`-separated.
    pub path: String,
    /// The whole file.
    pub contents: String,
}

/// Operation counts of one emitted function.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FunctionStats {
    /// The function's name.
    pub name: &'static str,
    /// The free function: its own trigonometry included.
    pub standalone: OpCount,
    /// The `State` method: arithmetic on precomputed sines and cosines.
    pub on_state: OpCount,
    /// Whether every output is identically zero.
    pub zero: bool,
}

/// An emitted crate, in memory.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Generated {
    /// The crate's (and its directory's) name: the robot's name.
    pub crate_name: String,
    /// Its files, in a fixed order.
    pub files: Vec<GeneratedFile>,
    /// Per-function operation counts.
    pub stats: Vec<FunctionStats>,
}

/// Derives and emits the crate for `robot`; `source` is the description's path as it should
/// appear in the generated headers (`robots/<name>.toml`).
pub fn generate(robot: &Robot, source: &str) -> Generated {
    let derived = Derived::new(robot);
    crate_files::generate_crate(robot, &derived, source)
}

impl Generated {
    /// The `mmgen stats` table: operation counts per function.
    pub fn stats_table(&self) -> String {
        let mut out = format!(
            "{:<20} {:>5} {:>5} {:>4} {:>8} | {:>5} {:>5} {:>4}\n",
            "function", "mul", "add", "neg", "sin_cos", "mul", "add", "neg"
        );
        out.push_str(&format!(
            "{:<20}{:^26} | {:^17}\n",
            "", "standalone (free fn)", "on a State"
        ));
        for s in &self.stats {
            let zero = if s.zero { "  (identically zero)" } else { "" };
            out.push_str(&format!(
                "{:<20} {:>5} {:>5} {:>4} {:>8} | {:>5} {:>5} {:>4}{zero}\n",
                s.name,
                s.standalone.mul,
                s.standalone.add,
                s.standalone.neg,
                s.standalone.trig,
                s.on_state.mul,
                s.on_state.add,
                s.on_state.neg
            ));
        }
        out
    }
}
