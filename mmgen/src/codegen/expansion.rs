//! The `mobile_manipulator!` expansion: the emitted crate's items inside a user crate.

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use super::format::doc_lines;
use super::items::crate_tokens;
use super::{Derived, EmitError};
use crate::robot::Robot;

/// The same items as the emitted crate, wrapped in `pub mod <module>` when one is named, and
/// tracking `tracked` (the description file) with `include_bytes!` so that editing it rebuilds
/// the user's crate. The items reach the runtime as `::mmgen_runtime`, the one dependency the
/// user's crate has.
///
/// # Errors
/// As [`generate`](super::generate).
pub fn macro_expansion(
    robot: &Robot,
    source: &str,
    module: Option<&Ident>,
    tracked: Option<&str>,
) -> Result<TokenStream, EmitError> {
    let tokens = crate_tokens(robot, &Derived::new(robot), source)?;
    let mods = tokens.modules.iter().map(|(name, body)| {
        let name = format_ident!("{}", name);
        quote!(mod #name { #body })
    });
    let reexports = tokens.reexports();
    let consts = &tokens.consts;
    // The description and the files it was read from (its URDF): editing any rebuilds.
    let files: Vec<String> = tracked
        .map(str::to_owned)
        .into_iter()
        .chain(robot.files.iter().map(|f| f.display().to_string()))
        .collect();
    let track = files.iter().map(|path| {
        quote!(
            const _: &[u8] = include_bytes!(#path);
        )
    });
    // Spans of macro output all point at the call: clippy's layout heuristics misfire on it,
    // and folded constants may look like π.
    let allow = quote!(#[allow(clippy::possible_missing_comma, clippy::approx_constant)]);
    let items = quote! {
        #(#mods)*
        #reexports
        #consts
        #(#track)*
    };
    Ok(match module {
        Some(module) => {
            let doc = doc_lines(&tokens.doc);
            quote! {
                #(#[doc = #doc])*
                #allow
                pub mod #module {
                    #items
                }
            }
        }
        None => {
            // The helper modules live in a private module of their own, so that nothing but
            // the public items, named one by one, enters the caller's namespace.
            let inner = format_ident!("__mmgen_{}", robot.name);
            let exports = tokens.exports.iter().map(|e| format_ident!("{}", e));
            quote! {
                #[doc(hidden)]
                #allow
                mod #inner {
                    #items
                }
                pub use #inner::{#(#exports),*};
            }
        }
    })
}
