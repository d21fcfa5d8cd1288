//! `mobile_manipulator!`: mmgen's emitted model, expanded inside a user crate.
//!
//! The macro is thin: it parses its arguments, reads the description, and hands both to
//! [`mmgen`], which derives the model and emits the same items `mmgen robots/<name>.toml`
//! writes to `generated/<name>/`. Every problem becomes a `compile_error!` at the argument it
//! concerns; a description's errors carry their file:line:col, as the CLI prints them.
//!
//! Users reach it through `mmgen-runtime`'s `macros` feature, the one dependency the expansion
//! needs (it names `::mmgen_runtime` for the controller and the sine shim):
//!
//! ```ignore
//! // Cargo.toml: mmgen-runtime = { version = "0.1", features = ["macros"] }
//! mmgen_runtime::mobile_manipulator!(path = "robots/xr4000_arm4.toml", mod = xr4000);
//!
//! fn control_step(q: &[f64; xr4000::N], qd: &[f64; xr4000::N], qdd: &[f64; xr4000::N]) -> [f64; xr4000::M] {
//!     let state = xr4000::State::new(q); // every sine and cosine, once
//!     state.arm_torque(qd, qdd)         // τ_m of (3.8)
//! }
//! ```
//!
//! Arguments, comma-separated:
//! - `path = "…"`: a description file, relative to the calling crate's `CARGO_MANIFEST_DIR`;
//!   it is tracked, so editing it rebuilds the crate;
//! - `toml = r#"…"#`: an inline description (instead of `path`);
//! - `mod = name` (optional): wrap the items in `pub mod name`.

use proc_macro::TokenStream;
use proc_macro2::Span;
use syn::parse::{Parse, ParseStream};
use syn::{Ident, LitStr, Token};

/// The parsed arguments.
struct Args {
    source: Source,
    module: Option<Ident>,
}

enum Source {
    Path(LitStr),
    Inline(LitStr),
}

fn string_literal(input: ParseStream<'_>, key: &Ident) -> syn::Result<LitStr> {
    let lit: syn::Lit = input.parse()?;
    match lit {
        syn::Lit::Str(s) => Ok(s),
        other => Err(syn::Error::new_spanned(
            other,
            format!("`{key}` takes a string literal, e.g. {key} = \"…\""),
        )),
    }
}

impl Parse for Args {
    fn parse(input: ParseStream<'_>) -> syn::Result<Self> {
        let (mut path, mut toml, mut module): (Option<LitStr>, Option<LitStr>, Option<Ident>) =
            (None, None, None);
        while !input.is_empty() {
            let key: Ident = if input.peek(Token![mod]) {
                let m: Token![mod] = input.parse()?;
                Ident::new("mod", m.span)
            } else {
                input.parse().map_err(|e| {
                    syn::Error::new(e.span(), "expected an argument: `path`, `toml` or `mod`")
                })?
            };
            input.parse::<Token![=]>()?;
            let duplicate =
                |what: &str| syn::Error::new(key.span(), format!("`{what}` is given twice"));
            match key.to_string().as_str() {
                "path" => {
                    let lit = string_literal(input, &key)?;
                    if path.replace(lit).is_some() {
                        return Err(duplicate("path"));
                    }
                }
                "toml" => {
                    let lit = string_literal(input, &key)?;
                    if toml.replace(lit).is_some() {
                        return Err(duplicate("toml"));
                    }
                }
                "mod" => {
                    let name: Ident = input.parse().map_err(|e| {
                        syn::Error::new(e.span(), "`mod` takes a module name, e.g. mod = xr4000")
                    })?;
                    if module.replace(name).is_some() {
                        return Err(duplicate("mod"));
                    }
                }
                other => {
                    return Err(syn::Error::new(
                        key.span(),
                        format!(
                            "unknown argument `{other}`; expected `path = \"…\"`, `toml = r#\"…\"#` or `mod = name`"
                        ),
                    ));
                }
            }
            if !input.is_empty() {
                input.parse::<Token![,]>()?;
            }
        }
        let source = match (path, toml) {
            (Some(p), None) => Source::Path(p),
            (None, Some(t)) => Source::Inline(t),
            (Some(_), Some(t)) => {
                return Err(syn::Error::new(
                    t.span(),
                    "give either `path` or `toml`, not both",
                ));
            }
            (None, None) => {
                return Err(syn::Error::new(
                    Span::call_site(),
                    "missing the description: `path = \"robots/<name>.toml\"` or `toml = r#\"…\"#`",
                ));
            }
        };
        Ok(Args { source, module })
    }
}

fn expand(args: Args) -> syn::Result<proc_macro2::TokenStream> {
    let (text, shown, tracked, span) = match &args.source {
        Source::Path(lit) => {
            let manifest = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into());
            let resolved = std::path::Path::new(&manifest).join(lit.value());
            let text = std::fs::read_to_string(&resolved).map_err(|e| {
                syn::Error::new(
                    lit.span(),
                    format!("cannot read {}: {e}", resolved.display()),
                )
            })?;
            (
                text,
                lit.value(),
                Some(resolved.display().to_string()),
                lit.span(),
            )
        }
        Source::Inline(lit) => (lit.value(), "inline.toml".to_owned(), None, lit.span()),
    };
    // The files a description names (its URDF) are relative to the description itself.
    let dir = tracked
        .as_deref()
        .and_then(|t| {
            std::path::Path::new(t)
                .parent()
                .map(std::path::Path::to_path_buf)
        })
        .unwrap_or_else(|| {
            std::path::PathBuf::from(
                std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into()),
            )
        });
    let robot = mmgen::Robot::from_toml_in(&shown, &text, &dir)
        .map_err(|d| syn::Error::new(span, format!("invalid robot description:\n{d}")))?;
    mmgen::codegen::macro_expansion(&robot, &shown, args.module.as_ref(), tracked.as_deref())
        .map_err(|e| syn::Error::new(span, e.to_string()))
}

/// Expands to the model and controller items for a robot description (see the crate docs).
#[proc_macro]
pub fn mobile_manipulator(input: TokenStream) -> TokenStream {
    match syn::parse::<Args>(input).and_then(expand) {
        Ok(tokens) => tokens.into(),
        Err(e) => e.to_compile_error().into(),
    }
}
