//! Code generation: the derived model → a specialised `#![no_std]`, allocation-free crate.
//!
//! The data path: [`functions`] catalogues what the crate computes (in the description's own
//! coordinates), `emit` lowers each function to straight-line Rust tokens, one module per
//! output builds the rest (`state`, `controller`, the crate root, `Cargo.toml`), `items`
//! gathers them for both the emitted crate ([`generate`]) and the macro
//! ([`macro_expansion`]), and [`write`](mod@write) puts the crate on disk (or checks it).
//!
//! The emitted crate holds only what is specific to its robot; the controller of chapters 3–4
//! is `mmgen-runtime`'s, reached as `::mmgen_runtime`.

mod controller;
mod emit;
mod expansion;
mod format;
pub mod functions;
mod identification;
mod items;
mod manifest;
mod platform;
mod root;
mod solve;
mod state;
mod task;
pub mod write;

pub use emit::{Programs, programs};
pub use expansion::macro_expansion;
pub use functions::{Derived, FunctionId};
pub use manifest::RuntimeSource;

use quote::{format_ident, quote};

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
    /// The function.
    pub id: FunctionId,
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

/// Why a valid description's crate could not be emitted.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum EmitError {
    /// A constant of the exact model (or of the description's controller settings) has no
    /// finite `f64`: the description's numbers are too large (`a = 1e308`, say) for the model
    /// to be evaluated in floating point.
    #[error(
        "{file}: error: a constant of `{item}` is beyond the range of f64 (|x| > 1.8e308): the description's numbers are too large for the model to be emitted in floating point"
    )]
    NonFinite {
        /// The description's name in messages.
        file: String,
        /// The emitted item the constant belongs to.
        item: &'static str,
    },
    /// The emitted tokens do not parse as Rust: a bug in mmgen, reported rather than written.
    #[error(
        "{file}: error: mmgen emitted a `{module}` module that does not parse as Rust ({message}); please report this"
    )]
    Unparsable {
        /// The description's name in messages.
        file: String,
        /// The emitted module.
        module: &'static str,
        /// syn's message.
        message: String,
    },
}

/// Derives and emits the crate for `robot` as it stands in the mmgen workspace
/// (`generated/<robot>/`, the runtime at `../../mmgen-runtime`); `source` is the description's
/// path as it should appear in the generated headers (`robots/<name>.toml`).
///
/// # Errors
/// [`EmitError`]: a constant beyond `f64`'s range.
pub fn generate(robot: &Robot, source: &str) -> Result<Generated, EmitError> {
    generate_with(robot, source, &RuntimeSource::workspace())
}

/// [`generate`] with the runtime dependency found at `runtime`.
///
/// # Errors
/// As [`generate`].
pub fn generate_with(
    robot: &Robot,
    source: &str,
    runtime: &RuntimeSource,
) -> Result<Generated, EmitError> {
    let tokens = items::crate_tokens(robot, &Derived::new(robot), source)?;
    let mut files = vec![GeneratedFile {
        path: "Cargo.toml".into(),
        contents: manifest::cargo_toml(robot, source, runtime),
    }];
    let rs = |module: &'static str, tokens: proc_macro2::TokenStream| {
        let text = format::format_file(tokens).map_err(|message| EmitError::Unparsable {
            file: source.to_owned(),
            module,
            message,
        })?;
        Ok::<_, EmitError>(GeneratedFile {
            path: if module == "lib" {
                "src/lib.rs".to_owned()
            } else {
                format!("src/{module}.rs")
            },
            contents: format!("{}{text}", format::header(source, "//")),
        })
    };
    let doc = format::doc_lines(&tokens.doc);
    let mods = tokens
        .modules
        .iter()
        .map(|(name, _)| format_ident!("{}", name));
    let reexports = tokens.reexports();
    let consts = &tokens.consts;
    // The modules are formatted by prettyplease, not rustfmt: `rustfmt::skip` keeps `cargo fmt`
    // (the generated crates are workspace members) from rewriting them behind the drift check.
    files.push(rs(
        "lib",
        quote! {
            #(#![doc = #doc])*
            #![no_std]
            #![forbid(unsafe_code)]
            #![warn(missing_docs)]

            #(#[rustfmt::skip] mod #mods;)*

            #reexports

            #consts
        },
    )?);
    // Files in a fixed order: the library root first, then the modules.
    for (name, body) in &tokens.modules {
        files.push(rs(name, body.clone())?);
    }
    Ok(Generated {
        crate_name: robot.name.clone(),
        files,
        stats: tokens.stats,
    })
}

impl Generated {
    /// The `mmgen stats` table: operation counts per function (`fma`: the multiplications and
    /// additions among them emitted in pairs as one multiply-add).
    pub fn stats_table(&self) -> String {
        let mut out = format!(
            "{:<20} {:>5} {:>5} {:>5} {:>4} {:>8} | {:>5} {:>5} {:>5} {:>4}\n",
            "function", "mul", "add", "fma", "neg", "sin_cos", "mul", "add", "fma", "neg"
        );
        out.push_str(&format!(
            "{:<20}{:^32} | {:^23}\n",
            "", "standalone (free fn)", "on a State"
        ));
        for s in &self.stats {
            let zero = if s.zero { "  (identically zero)" } else { "" };
            out.push_str(&format!(
                "{:<20} {:>5} {:>5} {:>5} {:>4} {:>8} | {:>5} {:>5} {:>5} {:>4}{zero}\n",
                s.id.name(),
                s.standalone.mul,
                s.standalone.add,
                s.standalone.fused,
                s.standalone.neg,
                s.standalone.trig,
                s.on_state.mul,
                s.on_state.add,
                s.on_state.fused,
                s.on_state.neg
            ));
        }
        out
    }
}
