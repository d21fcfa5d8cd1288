//! The emitted forward dynamics: the model solved for the accelerations, `forward_dynamics`
//! (2.6) and `arm_acceleration` (2.24), as free functions and as `State` methods. Each only
//! delegates to the runtime's function of the same name (the Cholesky solve and its behaviour
//! when the inertia matrix does not factorise are written once, there); they sit beside
//! `State` in the emitted `state` module.

use proc_macro2::TokenStream;
use quote::quote;

/// The free functions and the `impl State` block, the same for every robot.
pub(super) fn solve_items() -> TokenStream {
    quote! {
        /// Joint accelerations `q̈` (2.6), N entries, under the generalised forces `tau` at the joint coordinates `q` moving with `qd`: `H q̈ = τ − C q̇ − g` solved by the Cholesky factorisation of `H` in [`mmgen_runtime::forward_dynamics`], which says what happens where `H` does not factorise (the result is always finite).
        ///
        /// `q` in rad or m, `qd` in rad/s or m/s, `tau` in N·m for revolute joints and N for prismatic ones; the result in rad/s² or m/s².
        ///
        /// Computes its own sines and cosines; to share them between calls, build a [`State`] once and call [`State::forward_dynamics`].
        #[must_use]
        #[inline]
        pub fn forward_dynamics(q: &[f64; N], qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
            State::new(q).forward_dynamics(qd, tau)
        }

        /// Arm accelerations `q̈_m` (2.24), M entries, under the arm torques `tau_arm` (M entries) while the platform accelerates with `qdd_platform` (P entries), at the joint coordinates `q` moving with `qd` (all N): `H_m q̈_m = τ_m − H_pm q̈_p − C_pmm q̇ − g_m` solved by the Cholesky factorisation of `H_m` in [`mmgen_runtime::arm_acceleration`], which says what happens where `H_m` does not factorise (the result is always finite). The inverse of [`State::arm_torque`] (3.8) for a given platform acceleration.
        ///
        /// `q` in rad or m, `qd` in rad/s or m/s, `qdd_platform` in m/s² or rad/s², `tau_arm` in N·m for revolute joints and N for prismatic ones; the result in rad/s² or m/s².
        ///
        /// Computes its own sines and cosines; to share them between calls, build a [`State`] once and call [`State::arm_acceleration`].
        #[must_use]
        #[inline]
        pub fn arm_acceleration(
            q: &[f64; N],
            qd: &[f64; N],
            qdd_platform: &[f64; P],
            tau_arm: &[f64; M],
        ) -> [f64; M] {
            State::new(q).arm_acceleration(qd, qdd_platform, tau_arm)
        }

        impl State {
            /// Joint accelerations `q̈` (2.6), N entries, under the generalised forces `tau` at this state moving with `qd`: `H q̈ = τ − C q̇ − g` solved by [`mmgen_runtime::forward_dynamics`]. Units as for [`forward_dynamics`].
            #[must_use]
            #[inline]
            pub fn forward_dynamics(&self, qd: &[f64; N], tau: &[f64; N]) -> [f64; N] {
                ::mmgen_runtime::forward_dynamics(self, qd, tau)
            }

            /// Arm accelerations `q̈_m` (2.24), M entries, under the arm torques `tau_arm` while the platform accelerates with `qdd_platform`, at this state moving with `qd`: `H_m q̈_m = τ_m − H_pm q̈_p − C_pmm q̇ − g_m` solved by [`mmgen_runtime::arm_acceleration`]. Units as for [`arm_acceleration`].
            #[must_use]
            #[inline]
            pub fn arm_acceleration(
                &self,
                qd: &[f64; N],
                qdd_platform: &[f64; P],
                tau_arm: &[f64; M],
            ) -> [f64; M] {
                ::mmgen_runtime::arm_acceleration(self, qd, qdd_platform, tau_arm)
            }
        }
    }
}
