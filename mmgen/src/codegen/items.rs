//! Every emitted item as tokens, before it is laid out as files (the emitted crate) or as a
//! macro expansion: the two share these tokens, so they cannot drift apart.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::emit::{Emitted, emit_function};
use super::functions::{Dim, Function, Module, functions};
use super::{Derived, FunctionStats, controller, root, state};
use crate::robot::Robot;
use crate::sym::lower::Basis;

/// The emitted items of one robot.
pub struct CrateTokens {
    /// The crate documentation (Markdown).
    pub doc: String,
    /// The dimension constants `N`, `P`, `M`, `TASK`.
    pub consts: TokenStream,
    /// The modules in alphabetical order, each as the tokens of its body.
    pub modules: Vec<(&'static str, TokenStream)>,
    /// Per-function operation counts.
    pub stats: Vec<FunctionStats>,
    /// Every public item's name, for explicit re-exports.
    pub exports: Vec<String>,
}

/// The body of a function module: its free functions and its `State` methods.
fn function_module(module: Module, emitted: &[(&Function, Emitted)]) -> TokenStream {
    let members: Vec<&(&Function, Emitted)> = emitted
        .iter()
        .filter(|(f, _)| f.id.module() == module)
        .collect();
    let free = members.iter().map(|(_, e)| &e.free);
    let methods = members.iter().map(|(_, e)| &e.method);
    let doc = format!(" {}", module.doc());
    // Import exactly the dimension constants the module's signatures use.
    let mut dims = vec![Dim::N];
    for (f, _) in &members {
        dims.push(f.rows.0);
        dims.extend(f.cols.map(|c| c.0));
    }
    dims.sort_unstable();
    dims.dedup();
    let mut consts: Vec<&str> = dims.iter().map(|d| d.constant()).collect();
    consts.sort_unstable();
    let consts = consts.iter().map(|c| format_ident!("{}", c));
    quote! {
        #![doc = #doc]
        // Folded physical constants can coincide with the digits of π or e.
        #![allow(clippy::approx_constant)]

        use super::{State, #(#consts),*};

        #(#free)*

        impl State {
            #(#methods)*
        }
    }
}

/// Emits every item for `robot`. Module bodies refer to each other through `super::` and to
/// the runtime through `::mmgen_runtime`, so they work at a crate root and inside any module.
pub fn crate_tokens(robot: &Robot, derived: &Derived, source: &str) -> CrateTokens {
    let fns = functions(robot, derived);
    let emitted: Vec<(&Function, Emitted)> = fns
        .iter()
        .map(|f| (f, emit_function(f, robot.n())))
        .collect();
    let mut bases: Vec<Basis> = emitted
        .iter()
        .flat_map(|(_, e)| e.bases.iter().copied())
        .collect();
    bases.sort_unstable();
    bases.dedup();
    let stats: Vec<FunctionStats> = emitted.iter().map(|(_, e)| e.stats.clone()).collect();
    let mut modules: Vec<(&'static str, TokenStream)> = vec![
        ("state", state::state_module(robot, &bases)),
        ("controller", controller::controller_module(robot)),
    ];
    modules.extend(
        Module::ALL
            .iter()
            .map(|&m| (m.name(), function_module(m, &emitted))),
    );
    // Alphabetical, as rustfmt orders `mod` and `use` items.
    modules.sort_by_key(|(name, _)| *name);
    let mut exports: Vec<String> = ["N", "P", "M", "TASK", "State"]
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
    exports.extend(controller::exports());
    exports.extend(fns.iter().map(|f| f.name().to_owned()));
    CrateTokens {
        doc: root::crate_doc(robot, source, &stats),
        consts: root::constants(robot),
        modules,
        stats,
        exports,
    }
}

impl CrateTokens {
    /// `pub use` of the item modules and `State`, as globs in rustfmt's order, so that
    /// `cargo fmt` leaves the crate root as emitted.
    pub(super) fn reexports(&self) -> TokenStream {
        let modules = self
            .modules
            .iter()
            .map(|(name, _)| *name)
            .filter(|name| *name != "state")
            .map(|name| format_ident!("{}", name));
        quote! {
            #(pub use #modules::*;)*
            pub use state::State;
        }
    }
}
