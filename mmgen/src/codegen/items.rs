//! Every emitted item as tokens, before it is laid out as files (the emitted crate) or as a
//! macro expansion: the two share these tokens, so they cannot drift apart.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::emit::{Emitted, Programs, emit_function, programs};
use super::functions::{Dim, Function, Module, functions};
use super::{Derived, EmitError, FunctionStats, controller, identification, root, state, task};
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
fn function_module(
    module: Module,
    emitted: &[(&Function, Emitted)],
    extra: TokenStream,
) -> TokenStream {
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
    let mut consts: Vec<&str> = dims.iter().filter_map(|d| d.constant()).collect();
    consts.sort_unstable();
    let mut consts: Vec<proc_macro2::Ident> =
        consts.iter().map(|c| format_ident!("{}", c)).collect();
    if module != Module::Identification && members.iter().any(|(f, _)| f.takes_parameters()) {
        consts.insert(0, format_ident!("Parameters"));
    }
    let mul_add = super::emit::mul_add_import(
        members
            .iter()
            .any(|(_, e)| e.stats.standalone.fused + e.stats.on_state.fused > 0),
    );
    quote! {
        #![doc = #doc]
        // Folded physical constants can coincide with the digits of π or e.
        #![allow(clippy::approx_constant)]

        use super::{State, #(#consts),*};
        #mul_add

        #(#free)*

        impl State {
            #(#methods)*
        }

        #extra
    }
}

/// Every function's programs, in order, lowered on as many threads as the machine offers (each
/// lowering is deterministic and independent, so the result does not depend on the split).
fn lowered(fns: &[Function], robot: &Robot) -> Vec<Programs> {
    let threads = std::thread::available_parallelism()
        .map_or(1, usize::from)
        .min(fns.len().max(1));
    // Function i goes to worker i mod threads: the large ones are spread out.
    let mut slots: Vec<Option<Programs>> = (0..fns.len()).map(|_| None).collect();
    std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|w| {
                scope.spawn(move || {
                    fns.iter()
                        .enumerate()
                        .skip(w)
                        .step_by(threads)
                        .map(|(i, f)| (i, programs(f, robot)))
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        for worker in workers {
            // A worker only lowers: a panic there is a bug in the lowering, surfaced as one.
            match worker.join() {
                Ok(done) => {
                    for (i, p) in done {
                        slots[i] = Some(p);
                    }
                }
                Err(panic) => std::panic::resume_unwind(panic),
            }
        }
    });
    slots
        .into_iter()
        .zip(fns)
        .map(|(slot, f)| slot.unwrap_or_else(|| programs(f, robot)))
        .collect()
}

/// Emits every item for `robot`. Module bodies refer to each other through `super::` and to
/// the runtime through `::mmgen_runtime`, so they work at a crate root and inside any module.
///
/// # Errors
/// [`EmitError::NonFinite`] when a constant of the model (or of the description's controller
/// settings) has no finite `f64`.
pub fn crate_tokens(
    robot: &Robot,
    derived: &Derived,
    source: &str,
) -> Result<CrateTokens, EmitError> {
    let non_finite = |item: &'static str| EmitError::NonFinite {
        file: source.to_owned(),
        item,
    };
    let fns = functions(robot, derived);
    let angles = robot.constant_angle_values();
    let emitted: Vec<(&Function, Emitted)> = fns
        .iter()
        .zip(lowered(&fns, robot))
        .map(|(f, programs)| {
            emit_function(f, programs, robot.n(), &angles)
                .map(|e| (f, e))
                .map_err(|_| non_finite(f.name()))
        })
        .collect::<Result<_, _>>()?;
    let mut bases: Vec<Basis> = emitted
        .iter()
        .flat_map(|(_, e)| e.bases.iter().copied())
        .collect();
    bases.sort_unstable();
    bases.dedup();
    let stats: Vec<FunctionStats> = emitted.iter().map(|(_, e)| e.stats.clone()).collect();
    let mut modules: Vec<(&'static str, TokenStream)> = vec![
        (
            "state",
            state::state_module(robot, &bases).map_err(|_| non_finite("State"))?,
        ),
        (
            "controller",
            controller::controller_module(robot, derived).map_err(|_| non_finite("CONFIG"))?,
        ),
    ];
    for module in Module::ALL.iter().map(|&m| -> Result<_, EmitError> {
        let extra = match m {
            Module::Kinematics => task::pose_items(robot),
            Module::Identification => identification::identification_items(robot, derived)
                .map_err(|_| non_finite("BASE_PARAMETERS"))?,
            Module::Model | Module::Full => TokenStream::new(),
        };
        Ok((m.name(), function_module(m, &emitted, extra)))
    }) {
        modules.push(module?);
    }
    // Alphabetical, as rustfmt orders `mod` and `use` items.
    modules.sort_by_key(|(name, _)| *name);
    let consts = root::constants(robot, derived.base.len());
    // The public names, read off the emitted items themselves so that no list can drift.
    let mut exports = Vec::new();
    for (name, body) in modules.iter().chain([&("lib", consts.clone())]) {
        let file: syn::File = syn::parse2(body.clone()).map_err(|e| EmitError::Unparsable {
            file: source.to_owned(),
            module: name,
            message: e.to_string(),
        })?;
        exports.extend(public_names(&file.items));
    }
    Ok(CrateTokens {
        doc: root::crate_doc(robot, source, &stats),
        consts,
        modules,
        stats,
        exports,
    })
}

/// The names `items` make public: functions, types, constants, and what `pub use` re-exports.
fn public_names(items: &[syn::Item]) -> Vec<String> {
    fn leaves(tree: &syn::UseTree, out: &mut Vec<String>) {
        match tree {
            syn::UseTree::Path(p) => leaves(&p.tree, out),
            syn::UseTree::Name(n) => out.push(n.ident.to_string()),
            syn::UseTree::Rename(r) => out.push(r.rename.to_string()),
            syn::UseTree::Group(g) => g.items.iter().for_each(|t| leaves(t, out)),
            // The emitted modules glob-import nothing publicly.
            syn::UseTree::Glob(_) => {}
        }
    }
    let public = |vis: &syn::Visibility| matches!(vis, syn::Visibility::Public(_));
    let mut out = Vec::new();
    for item in items {
        match item {
            syn::Item::Fn(f) if public(&f.vis) => out.push(f.sig.ident.to_string()),
            syn::Item::Struct(s) if public(&s.vis) => out.push(s.ident.to_string()),
            syn::Item::Enum(e) if public(&e.vis) => out.push(e.ident.to_string()),
            syn::Item::Type(t) if public(&t.vis) => out.push(t.ident.to_string()),
            syn::Item::Const(c) if public(&c.vis) => out.push(c.ident.to_string()),
            syn::Item::Use(u) if public(&u.vis) => leaves(&u.tree, &mut out),
            _ => {}
        }
    }
    out
}

impl CrateTokens {
    /// `pub use` of every item module, as globs in rustfmt's order, so that `cargo fmt` leaves
    /// the crate root as emitted.
    pub(super) fn reexports(&self) -> TokenStream {
        let modules = self
            .modules
            .iter()
            .map(|(name, _)| format_ident!("{}", name));
        quote! {
            #(pub use #modules::*;)*
        }
    }
}
