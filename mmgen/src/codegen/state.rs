//! The emitted `state` module: `State`, the joint coordinates with every sine and cosine the
//! model uses, and its implementation of the runtime's `Model` trait.

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use super::emit::{NonFinite, Receiver, lowered};
use super::functions::Args;
use crate::robot::{ParameterForm, Robot};
use crate::sym::Expr;
use crate::sym::lower::{Basis, TrigMode, lower_with};

/// The `state` module's body, for a `State` holding `bases`.
pub(super) fn state_module(robot: &Robot, bases: &[Basis]) -> Result<TokenStream, NonFinite> {
    let n = robot.n();
    let exprs: Vec<Expr> = bases.iter().map(|b| b.to_expr()).collect();
    let program = lower_with(&exprs.iter().collect::<Vec<_>>(), TrigMode::Inline);
    let (stmts, outputs, fused) = lowered(
        &program,
        n,
        &robot.constant_angle_values(),
        Receiver::Free,
        Args::Q,
        0,
    )?;
    let mul_add = super::emit::mul_add_import(fused > 0);
    let names: Vec<Ident> = bases
        .iter()
        .map(|b| Ident::new(&b.ident(), Span::call_site()))
        .collect();
    let field_docs: Vec<String> = bases
        .iter()
        .map(|b| format!(" `{}`", describe(b)))
        .collect();
    // Field init shorthand where the value already has the field's name.
    let fields = names.iter().zip(&outputs).map(|(name, value)| {
        if *name == value.to_string() {
            quote!(#name)
        } else {
            quote!(#name: #value)
        }
    });
    let runtime = robot.parameters == ParameterForm::Runtime;
    let model = model_impl(runtime);
    // With runtime parameters, the state carries them for its methods.
    let (parameters_import, parameters_field, constructors) = if runtime {
        (
            quote!(
                use super::Parameters;
            ),
            quote! {
                pub(super) parameters: Parameters,
            },
            quote! {
                /// Computes the state at the joint coordinates `q` (rad or m), with the
                /// description's base parameters ([`Parameters::DESCRIPTION`]).
                #[must_use]
                pub fn new(q: &[f64; N]) -> Self {
                    Self::with_parameters(q, &Parameters::DESCRIPTION)
                }

                /// Computes the state at the joint coordinates `q` (rad or m), with the base
                /// parameters `parameters` for every dynamics method.
                #[must_use]
                pub fn with_parameters(q: &[f64; N], parameters: &Parameters) -> Self {
                    #stmts
                    Self { q: *q, parameters: *parameters, #(#fields),* }
                }

                /// The base parameters the dynamics methods use.
                #[must_use]
                pub fn parameters(&self) -> &Parameters {
                    &self.parameters
                }
            },
        )
    } else {
        (
            TokenStream::new(),
            TokenStream::new(),
            quote! {
                /// Computes the state at the joint coordinates `q` (rad or m).
                #[must_use]
                pub fn new(q: &[f64; N]) -> Self {
                    #stmts
                    Self { q: *q, #(#fields),* }
                }
            },
        )
    };
    let solve = super::solve::solve_items(robot.parameters == ParameterForm::Runtime);
    let body = super::platform::body_velocity_items(robot);
    Ok(quote! {
        //! The precomputed state every function can share, the controller's view of it, and the
        //! model solved for the accelerations.
        // Folded physical constants can coincide with the digits of π or e.
        #![allow(clippy::approx_constant)]

        use super::{M, N, P, POINT, TASK, TaskPose};
        #parameters_import
        #mul_add

        /// The joint coordinates with the sine and cosine of every angle combination the
        /// model uses, computed once: the joint angles' in one call of
        /// `mmgen_runtime::trig::sin_cos` (a vectorised kernel with AVX), the combinations by the
        /// addition formulas. Build it once per control step and call its methods, so that no
        /// sine is evaluated twice.
        #[derive(Clone, Copy, Debug, PartialEq)]
        pub struct State {
            pub(super) q: [f64; N],
            #parameters_field
            #(
                #[doc = #field_docs]
                pub(super) #names: f64,
            )*
        }

        impl State {
            #constructors

            /// The joint coordinates this state was built from.
            #[must_use]
            pub fn q(&self) -> &[f64; N] {
                &self.q
            }
        }

        #model

        #solve

        #body
    })
}

/// `impl Model for State`, the same delegation for every robot, so it is written once in the
/// runtime (`impl_model!`): each method is the emitted one of the same name; the pose is
/// `task_pose`, its error the pose type's, the weight law's reach the tool point less the arm
/// base, and the platform is commanded in its joint coordinates. The trait's limit constants
/// are the `controller` module's (the safe hold checks measurements against them).
fn model_impl(runtime: bool) -> TokenStream {
    if runtime {
        quote! {
            ::mmgen_runtime::__private::impl_model!(State, N, P, M, TASK, POINT, TaskPose, limits = super::controller, parameters = Parameters);
        }
    } else {
        quote! {
            ::mmgen_runtime::__private::impl_model!(State, N, P, M, TASK, POINT, TaskPose, limits = super::controller);
        }
    }
}

/// `cos(q4 − q5)`-style text for a basis function, joints 1-based.
fn describe(b: &Basis) -> String {
    let mut angle = String::new();
    for (i, &k) in b
        .coefficients()
        .iter()
        .enumerate()
        .filter(|(_, k)| **k != 0)
    {
        let sign = match (k < 0, angle.is_empty()) {
            (true, true) => "-".to_owned(),
            (true, false) => " - ".to_owned(),
            (false, true) => String::new(),
            (false, false) => " + ".to_owned(),
        };
        let times = if k.unsigned_abs() > 1 {
            format!("{}·", k.unsigned_abs())
        } else {
            String::new()
        };
        angle.push_str(&format!("{sign}{times}q{}", i + 1));
    }
    format!("{}({angle})", if b.is_sin() { "sin" } else { "cos" })
}
