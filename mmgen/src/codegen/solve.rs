//! The emitted forward dynamics: `forward_dynamics` (2.6) and `arm_acceleration` (2.24), the
//! model solved for the accelerations, as free functions and as `State` methods. They are the
//! same for every robot, so they are written once in the runtime (`impl_forward_dynamics!`,
//! delegating to its generic functions, where the Cholesky solve and its behaviour when the
//! inertia matrix does not factorise live); the emitted `state` module invokes it.

use proc_macro2::TokenStream;
use quote::quote;

/// The free functions and `State` methods, expanded by the runtime's macro; with runtime
/// parameters, the free functions take them (`parameters: &Parameters`).
pub(super) fn solve_items(runtime: bool) -> TokenStream {
    if runtime {
        quote! {
            ::mmgen_runtime::__private::impl_forward_dynamics!(State, N, P, M, parameters = Parameters);
        }
    } else {
        quote! {
            ::mmgen_runtime::__private::impl_forward_dynamics!(State, N, P, M);
        }
    }
}
