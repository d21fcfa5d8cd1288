//! Forward dynamics: the model (2.6) solved for the joint accelerations, for the whole robot
//! and for the arm on a platform whose acceleration is given (the arm rows (2.24)), both by
//! the Cholesky factorisation of the inertia matrix.
//!
//! The inverse problem, torques from accelerations, is what the emitted model computes
//! directly (`H q̈ + C q̇ + g`, and `arm_torque` for (3.8)); these two functions undo it, for
//! simulation and for checking a controller's commands against the model.

use crate::Model;
use crate::linalg::{cholesky, cholesky_solve, sub};
use crate::model::Dims;

/// The regularising shift of a failed factorisation, relative to the trace of the matrix: far
/// above the rounding that makes a positive semi-definite matrix fail Cholesky (≈ 20 K^{3/2} ε
/// relative for K × K, below 10⁻¹² for K ≤ 16), far below any physical eigenvalue.
const REGULARISATION: f64 = 1e-10;

/// `x` with `A x = b` for the symmetric inertia matrix `a` (only its lower triangle is read),
/// by Cholesky; when `a` does not factorise, `(A + δ I) x = b` with `δ = 10⁻¹⁰ tr A`; when that
/// does not factorise either, or `x` is not finite, zero.
fn solve_inertia<const K: usize>(a: &[[f64; K]; K], b: &[f64; K]) -> [f64; K] {
    let trace: f64 = (0..K).map(|i| a[i][i]).sum();
    let factor = cholesky(a, 0.0).or_else(|| cholesky(a, REGULARISATION * trace));
    match factor.map(|l| cholesky_solve(&l, b)) {
        Some(x) if x.iter().all(|v| v.is_finite()) => x,
        _ => [0.0; K],
    }
}

/// The joint accelerations `q̈` (rad/s² or m/s², N entries) of the whole robot under the
/// generalised forces `tau`: the model (2.6), `H(q) q̈ + C(q̇, q) q̇ + g(q) = τ`, solved as
/// `H q̈ = τ − C q̇ − g` with the full model's `H`, `C q̇` and `g` at the state `model` (built
/// at the joint coordinates q, rad or m), by the Cholesky factorisation of `H`.
///
/// - `qd`: the joint velocities q̇, N entries, rad/s or m/s;
/// - `tau`: the generalised forces τ, N entries, N·m for a revolute coordinate and N for a
///   prismatic one, in the robot's own joint coordinates (for absolute arm angles, the forces
///   conjugate to them, `τ_nr = Pᵀ τ_r`, as (2.30) transforms g).
///
/// Every joint is driven by its force here, the platform's too (the thesis's torque-controlled
/// model of 5.2); for a velocity-controlled platform whose acceleration is known, see
/// [`arm_acceleration`].
///
/// # When `H` does not factorise
/// `H` is positive definite for every physical robot. It is only semi-definite when a joint
/// moves neither mass nor inertia (a massless, inertia-free link at the end of the chain, or a
/// point mass on the last joint's axis), and it has no factor at all for a non-finite `q`. If
/// the factorisation meets a pivot that is not positive, it is retried once with `H + δ I`,
/// `δ = 10⁻¹⁰ tr H`: an acceleration along a direction that carries no inertia is then its
/// force divided by δ (zero when `τ` is zero there: the model's own `C q̇` and `g` vanish along
/// such a direction), and the others change by about δ/λ relative, λ the inertia along them.
/// If `H + δ I` does not factorise either (an indefinite or non-finite `H`), or the result is
/// not finite (a non-finite entry of `qd` or `tau` that enters it, or an overflow), the result
/// is `[0.0; N]`, no acceleration. It never panics, and it is always finite.
#[must_use]
pub fn forward_dynamics<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    model: &S,
    qd: &[f64; N],
    tau: &[f64; N],
) -> [f64; N]
where
    S: Model<N, P, M, T>,
{
    let () = Dims::<N, P, M>::CHECK;
    // τ − C q̇ − g, (2.6).
    let rhs = sub(&sub(tau, &model.coriolis_qd(qd)), &model.gravity());
    solve_inertia(&model.mass_matrix(), &rhs)
}

/// The arm's joint accelerations `q̈_m` (rad/s² or m/s², M entries) under the arm torques
/// `tau_arm` while the platform accelerates with `qdd_platform`: the arm rows (2.24) of the
/// model, `[H_pm H_m] [q̈_p; q̈_m] + C_pmm q̇ + g_m = τ_m`, solved as
/// `H_m q̈_m = τ_m − H_pm q̈_p − C_pmm q̇ − g_m` at the state `model` (built at the joint
/// coordinates q, rad or m), by the Cholesky factorisation of `H_m = H22` (2.11).
///
/// - `qd`: all N joint velocities q̇, platform first, rad/s or m/s;
/// - `qdd_platform`: the platform's accelerations q̈_p, P entries, m/s² or rad/s², as its own
///   velocity loop imposes them (the thesis's XR4000, 2.1);
/// - `tau_arm`: the arm torques τ_m, M entries, N·m (N for a prismatic arm joint).
///
/// This is the inverse of the arm torque law (3.8): with `τ_m = arm_torque(q̇, [q̈_p; q̈_m])` it
/// returns `q̈_m`. `H_pm q̈_p + C_pmm q̇ + g_m` is the model's `arm_torque` at `[q̈_p; 0]`.
///
/// # When `H_m` does not factorise
/// As for [`forward_dynamics`], with `H_m` in place of `H` and M in place of N: one retry with
/// `H_m + δ I`, `δ = 10⁻¹⁰ tr H_m`, then `[0.0; M]`. It never panics, and it is always finite.
#[must_use]
pub fn arm_acceleration<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    model: &S,
    qd: &[f64; N],
    qdd_platform: &[f64; P],
    tau_arm: &[f64; M],
) -> [f64; M]
where
    S: Model<N, P, M, T>,
{
    let () = Dims::<N, P, M>::CHECK;
    // q̈ = [q̈_p; 0]: the platform's part, the arm's left out.
    let mut qdd = [0.0; N];
    for (a, b) in qdd.iter_mut().zip(qdd_platform) {
        *a = *b;
    }
    // τ_m − (H_pm q̈_p + C_pmm q̇ + g_m), (2.24).
    let rhs = sub(tau_arm, &model.arm_torque(qd, &qdd));
    solve_inertia(&model.h_m(), &rhs)
}

/// The emitted `State` at `q`: `new`, or `with_parameters` for a model with runtime parameters.
/// Not a public interface.
#[doc(hidden)]
#[macro_export]
macro_rules! __state_at {
    ($state:ident, $q:ident) => {
        $state::new($q)
    };
    ($state:ident, $q:ident, $parameters:ident: $type:ident) => {
        $state::with_parameters($q, $parameters)
    };
}

/// The forward dynamics of an emitted crate, the same for every robot: the free functions
/// `forward_dynamics(q, qd, tau)` and `arm_acceleration(q, qd, qdd_platform, tau_arm)`, each
/// building the state at `q` (with `parameters = <type>`, a model with runtime parameters,
/// they take `parameters: &<type>` last and build it with them), and the `State` methods of the same names, each delegating to
/// this module's generic function. `$state` is the emitted `State`, which the items' docs link
/// to by that name. Not a public interface: emitted code reaches it as
/// `mmgen_runtime::__private::impl_forward_dynamics!`.
#[doc(hidden)]
#[macro_export]
macro_rules! __impl_forward_dynamics {
    ($state:ident, $n:ident, $p:ident, $m:ident $(, parameters = $params:ident)?) => {
        /// Joint accelerations `q̈` (2.6), N entries, under the generalised forces `tau` at the
        /// joint coordinates `q` moving with `qd`: `H q̈ = τ − C q̇ − g` solved by the Cholesky
        /// factorisation of `H` in [`mmgen_runtime::forward_dynamics`], which says what happens
        /// where `H` does not factorise (the result is always finite).
        ///
        /// `q` in rad or m, `qd` in rad/s or m/s, `tau` in N·m for revolute joints and N for
        /// prismatic ones; the result in rad/s² or m/s².
        ///
        /// Computes its own sines and cosines; to share them between calls, build a [`State`]
        /// once and call [`State::forward_dynamics`].
        #[must_use]
        #[inline]
        pub fn forward_dynamics(
            q: &[f64; $n],
            qd: &[f64; $n],
            tau: &[f64; $n]
            $(, parameters: &$params)?
        ) -> [f64; $n] {
            $crate::__state_at!($state, q $(, parameters: $params)?).forward_dynamics(qd, tau)
        }

        /// Arm accelerations `q̈_m` (2.24), M entries, under the arm torques `tau_arm` (M
        /// entries) while the platform accelerates with `qdd_platform` (P entries), at the
        /// joint coordinates `q` moving with `qd` (all N): `H_m q̈_m = τ_m − H_pm q̈_p −
        /// C_pmm q̇ − g_m` solved by the Cholesky factorisation of `H_m` in
        /// [`mmgen_runtime::arm_acceleration`], which says what happens where `H_m` does not
        /// factorise (the result is always finite). The inverse of [`State::arm_torque`] (3.8)
        /// for a given platform acceleration.
        ///
        /// `q` in rad or m, `qd` in rad/s or m/s, `qdd_platform` in m/s² or rad/s², `tau_arm`
        /// in N·m for revolute joints and N for prismatic ones; the result in rad/s² or m/s².
        ///
        /// Computes its own sines and cosines; to share them between calls, build a [`State`]
        /// once and call [`State::arm_acceleration`].
        #[must_use]
        #[inline]
        pub fn arm_acceleration(
            q: &[f64; $n],
            qd: &[f64; $n],
            qdd_platform: &[f64; $p],
            tau_arm: &[f64; $m]
            $(, parameters: &$params)?
        ) -> [f64; $m] {
            $crate::__state_at!($state, q $(, parameters: $params)?)
                .arm_acceleration(qd, qdd_platform, tau_arm)
        }

        impl $state {
            /// Joint accelerations `q̈` (2.6), N entries, under the generalised forces `tau` at
            /// this state moving with `qd`: `H q̈ = τ − C q̇ − g` solved by
            /// [`mmgen_runtime::forward_dynamics`]. Units as for [`forward_dynamics`].
            #[must_use]
            #[inline]
            pub fn forward_dynamics(&self, qd: &[f64; $n], tau: &[f64; $n]) -> [f64; $n] {
                $crate::forward_dynamics(self, qd, tau)
            }

            /// Arm accelerations `q̈_m` (2.24), M entries, under the arm torques `tau_arm` while
            /// the platform accelerates with `qdd_platform`, at this state moving with `qd`:
            /// `H_m q̈_m = τ_m − H_pm q̈_p − C_pmm q̇ − g_m` solved by
            /// [`mmgen_runtime::arm_acceleration`]. Units as for [`arm_acceleration`].
            #[must_use]
            #[inline]
            pub fn arm_acceleration(
                &self,
                qd: &[f64; $n],
                qdd_platform: &[f64; $p],
                tau_arm: &[f64; $m],
            ) -> [f64; $m] {
                $crate::arm_acceleration(self, qd, qdd_platform, tau_arm)
            }
        }
    };
}

#[cfg(test)]
mod tests {
    //! Against the cart-arm's own LU forward dynamics (`testing::forward_dynamics`, by
    //! nalgebra), against the model's inverse dynamics, and the failure cases by hand.
    use super::*;
    use crate::testing::{self, CartArm, Rng};

    /// `max |a − b| ≤ rel · max(|a|, |b|)` over the entries.
    fn assert_close<const K: usize>(a: &[f64; K], b: &[f64; K], rel: f64) {
        let largest = a.iter().chain(b).fold(0.0f64, |m, x| m.max(x.abs()));
        let err = a
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(err <= rel * largest, "{a:?} vs {b:?}: {err:e}");
    }

    #[test]
    fn agrees_with_the_lu_solution() {
        let mut rng = Rng::new(11);
        for _ in 0..500 {
            let (q, qd, tau) = (
                rng.array(-3.0, 3.0),
                rng.array(-2.0, 2.0),
                rng.array(-50.0, 50.0),
            );
            assert_close(
                &forward_dynamics(&CartArm::new(&q), &qd, &tau),
                &testing::forward_dynamics(&q, &qd, &tau),
                1e-12,
            );
        }
    }

    #[test]
    fn arm_acceleration_inverts_the_arm_torque() {
        // τ_m = arm_torque(q̇, [q̈_p; q̈_m]) for random q̈_m: q̈_m comes back.
        let mut rng = Rng::new(12);
        for _ in 0..500 {
            let (q, qd) = (rng.array(-3.0, 3.0), rng.array(-2.0, 2.0));
            let (qdd_p, qdd_m): ([f64; 1], [f64; 2]) = (rng.array(-4.0, 4.0), rng.array(-4.0, 4.0));
            let model = CartArm::new(&q);
            let tau_m = model.arm_torque(&qd, &[qdd_p[0], qdd_m[0], qdd_m[1]]);
            assert_close(
                &arm_acceleration(&model, &qd, &qdd_p, &tau_m),
                &qdd_m,
                1e-12,
            );
        }
    }

    #[test]
    fn arm_acceleration_is_the_arm_part_of_the_full_solution() {
        // The LU solution of the whole robot under τ, its platform acceleration imposed: the
        // arm rows give its arm accelerations.
        let mut rng = Rng::new(13);
        for _ in 0..500 {
            let (q, qd, tau): ([f64; 3], [f64; 3], [f64; 3]) = (
                rng.array(-3.0, 3.0),
                rng.array(-2.0, 2.0),
                rng.array(-50.0, 50.0),
            );
            let qdd = testing::forward_dynamics(&q, &qd, &tau);
            let arm = arm_acceleration(&CartArm::new(&q), &qd, &[qdd[0]], &[tau[1], tau[2]]);
            assert_close(&arm, &[qdd[1], qdd[2]], 1e-12);
        }
    }

    #[test]
    fn a_direction_without_inertia_is_regularised() {
        // 4x + 2y = 2, 2x + 3y = 1 ⇒ (x, y) = (0.5, 0); the third coordinate moves nothing.
        let h = [[4.0, 2.0, 0.0], [2.0, 3.0, 0.0], [0.0, 0.0, 0.0]];
        assert!(cholesky(&h, 0.0).is_none());
        // No force on it: the others as without it, up to δ = 10⁻¹⁰ · tr H = 7·10⁻¹⁰.
        assert_close(&solve_inertia(&h, &[2.0, 1.0, 0.0]), &[0.5, 0.0, 0.0], 1e-9);
        // A force on it: that force over δ, finite.
        let x = solve_inertia(&h, &[2.0, 1.0, 1e-9]);
        assert!((x[2] - 1e-9 / 7e-10).abs() < 1e-12, "{x:?}");
        assert_close(&[x[0], x[1]], &[0.5, 0.0], 1e-9);
    }

    #[test]
    fn what_does_not_factorise_or_solve_finitely_gives_zero() {
        // Indefinite beyond the shift.
        assert_eq!(
            solve_inertia(&[[1.0, 2.0], [2.0, 1.0]], &[1.0, 1.0]),
            [0.0; 2]
        );
        // All inertia zero: the shift is zero too.
        assert_eq!(solve_inertia(&[[0.0; 2]; 2], &[1.0, 1.0]), [0.0; 2]);
        let (q, qd, tau) = ([0.1, 0.2, 0.3], [0.5, -0.5, 1.0], [1.0, 2.0, 3.0]);
        let model = CartArm::new(&q);
        // A non-finite q: H (and C q̇, g) not finite.
        let nan = CartArm::new(&[0.0, f64::NAN, 0.3]);
        assert_eq!(forward_dynamics(&nan, &qd, &tau), [0.0; 3]);
        assert_eq!(arm_acceleration(&nan, &qd, &[1.0], &[1.0, 2.0]), [0.0; 2]);
        // A non-finite velocity or force: H factorises, the solution is not finite. (The cart's
        // own velocity enters nothing: a NaN there leaves the solution finite, and it stands.)
        assert_eq!(
            forward_dynamics(&model, &[0.0, f64::NAN, 0.0], &tau),
            [0.0; 3]
        );
        assert_eq!(
            forward_dynamics(&model, &qd, &[f64::INFINITY, 0.0, 0.0]),
            [0.0; 3]
        );
        assert_eq!(
            arm_acceleration(&model, &qd, &[f64::NAN], &[1.0, 2.0]),
            [0.0; 2]
        );
        assert_eq!(
            arm_acceleration(&model, &qd, &[1.0], &[f64::NEG_INFINITY, 2.0]),
            [0.0; 2]
        );
    }
}
