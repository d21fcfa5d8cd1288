//! The weight of the generalised inverse (3.5): the thesis's `W` of (4.2) with the arm block
//! scaled by the weight law k of (4.3), or the dynamically consistent `W⁻¹` of (3.19).

// Matrix algorithms read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use crate::linalg::{cholesky, cholesky_solve, dot, mat_vec};
use crate::{Model, math};

/// The arm weight law `k = (a l² + b)(arctan(c l̇)/(π/2) + 1)` of (4.3), with `l` the distance
/// from the arm base to the task point (m) and `l̇` its rate (m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct WeightLaw {
    /// a, 1/m².
    pub a: f64,
    /// b (> 0).
    pub b: f64,
    /// c, s/m.
    pub c: f64,
}

impl WeightLaw {
    /// `k(l, l̇)` with its partial derivatives `∂k/∂l` and `∂k/∂l̇` (for `k̇` in `Ẇ`).
    #[must_use]
    pub fn k(&self, l: f64, l_dot: f64) -> (f64, f64, f64) {
        let half_pi = core::f64::consts::FRAC_PI_2;
        let speed = math::atan(self.c * l_dot) / half_pi + 1.0;
        let distance = self.a * l * l + self.b;
        let d_speed = self.c / (1.0 + self.c * self.c * l_dot * l_dot) / half_pi;
        (
            distance * speed,
            2.0 * self.a * l * speed,
            distance * d_speed,
        )
    }
}

/// Which weight the generalised inverse (3.5) uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Weighting {
    /// `W = [H_p H_mp; H_pm k·H_m]` (4.2), with the printed `k·H_p` read as the arm block.
    Thesis,
    /// `W⁻¹ = [0 0; 0 H_m⁻¹]` (3.19): dynamically consistent, platform and arm decoupled;
    /// for analysis (a tip force then causes no null-space acceleration, (3.17)).
    DynamicallyConsistent,
}

/// `W⁻¹` as a Cholesky factor, applied by two triangular solves (as cheap as a product with
/// an explicit inverse, without forming it).
// Stack-only (no allocator to box into); the enum lives for one control step.
#[allow(clippy::large_enum_variant)]
pub(crate) enum WeightInverse<const N: usize, const P: usize, const M: usize> {
    /// `W = L Lᵀ` (4.2).
    Full([[f64; N]; N]),
    /// `W⁻¹ = [0 0; 0 H_m⁻¹]` with `H_m = L Lᵀ` (3.19).
    Arm([[f64; M]; M]),
    /// The factorisation failed (a non-finite state): `W⁻¹` taken as zero.
    Zero,
}

impl<const N: usize, const P: usize, const M: usize> WeightInverse<N, P, M> {
    /// `W⁻¹ v`.
    pub(crate) fn apply(&self, v: &[f64; N]) -> [f64; N] {
        match self {
            WeightInverse::Full(l) => cholesky_solve(l, v),
            WeightInverse::Arm(l) => {
                let mut arm = [0.0; M];
                arm.copy_from_slice(&v[P..]);
                let mut out = [0.0; N];
                out[P..].copy_from_slice(&cholesky_solve(l, &arm));
                out
            }
            WeightInverse::Zero => [0.0; N],
        }
    }
}

/// The weight at one state.
pub(crate) struct Weight<const N: usize, const P: usize, const M: usize> {
    /// `W⁻¹`.
    pub(crate) inverse: WeightInverse<N, P, M>,
    /// The `Y` of `d/dt W⁻¹ = −W⁻¹ Y W⁻¹`: `Ẇ` (or `Ḣ_m`'s block for (3.19)), applied on demand
    /// rather than formed as a product.
    pub(crate) w_dot: [[f64; N]; N],
    /// The arm weight k of (4.3) at this state: 1 when W = H was substituted; under (3.19),
    /// which does not use it, the law's value.
    pub(crate) k: f64,
    /// k made W indefinite and W = H was used instead.
    pub(crate) clamped: bool,
}

impl<const N: usize, const P: usize, const M: usize> Weight<N, P, M> {
    /// `W`, `W⁻¹` and `Ẇ` at a state moving with `qd`.
    pub(crate) fn new<const T: usize, S: Model<N, P, M, T>>(
        law: &WeightLaw,
        weighting: Weighting,
        model: &S,
        payload: Option<&crate::Payload>,
        qd: &[f64; N],
    ) -> Self {
        let h = crate::payload::mass_matrix(model, payload);
        let h_dot = crate::payload::mass_matrix_dot(model, payload, qd);
        // k is reported in the step's status under either weighting.
        let (k, k_dot) = arm_weight(law, model, qd);
        match weighting {
            Weighting::Thesis => {
                // W of (4.2): the arm block scaled by k.
                let (mut w, mut w_dot) = (h, h_dot);
                for i in P..N {
                    for c in P..N {
                        w[i][c] = k * h[i][c];
                        w_dot[i][c] = k * h_dot[i][c] + k_dot * h[i][c];
                    }
                }
                // A small k (the tip moving inwards fast) can make W indefinite; then W = H.
                match cholesky(&w, 0.0) {
                    Some(l) => Weight {
                        inverse: WeightInverse::Full(l),
                        w_dot,
                        k,
                        clamped: false,
                    },
                    None => Weight {
                        inverse: cholesky(&h, 0.0).map_or(WeightInverse::Zero, WeightInverse::Full),
                        w_dot: h_dot,
                        k: 1.0,
                        clamped: true,
                    },
                }
            }
            Weighting::DynamicallyConsistent => {
                // W⁻¹ = [0 0; 0 H_m⁻¹] (3.19). With W⁻¹ zero outside the arm block,
                // −W⁻¹ [0 0; 0 Ḣ_m] W⁻¹ is the block −H_m⁻¹ Ḣ_m H_m⁻¹, the derivative of H_m⁻¹.
                let (mut hm, mut w_dot) = ([[0.0; M]; M], [[0.0; N]; N]);
                for i in 0..M {
                    for c in 0..M {
                        hm[i][c] = h[P + i][P + c];
                        w_dot[P + i][P + c] = h_dot[P + i][P + c];
                    }
                }
                let inverse = cholesky(&hm, 0.0).map_or(WeightInverse::Zero, WeightInverse::Arm);
                Weight {
                    inverse,
                    w_dot,
                    k,
                    clamped: false,
                }
            }
        }
    }

    /// `(d/dt W⁻¹) v = −W⁻¹ (Y (W⁻¹ v))`.
    pub(crate) fn inverse_dot(&self, v: &[f64; N]) -> [f64; N] {
        crate::linalg::neg(
            &self
                .inverse
                .apply(&mat_vec(&self.w_dot, &self.inverse.apply(v))),
        )
    }
}

/// The weight law's k of (4.3) and its rate k̇ at a state moving with `qd`.
fn arm_weight<
    const N: usize,
    const P: usize,
    const M: usize,
    const T: usize,
    S: Model<N, P, M, T>,
>(
    law: &WeightLaw,
    model: &S,
    qd: &[f64; N],
) -> (f64, f64) {
    // The distance arm base → tip and its rate, (4.3).
    let d = model.reach();
    let l = math::sqrt(dot(&d, &d));
    let d_dot = mat_vec(&model.reach_jacobian(), qd);
    // d̈ and l̈ without the q̈ terms (as J̇ q̇ is the q̈-free part of ẍ): the weight's dependence
    // on l̇ then enters Ẇ like everything else, exactly along q̈ = 0.
    let d_ddot = model.reach_dot_qd(qd);
    let (l_dot, l_ddot) = if l > 0.0 {
        let l_dot = dot(&d, &d_dot) / l;
        (
            l_dot,
            (dot(&d_dot, &d_dot) + dot(&d, &d_ddot) - l_dot * l_dot) / l,
        )
    } else {
        (0.0, 0.0)
    };
    let (k, dk_dl, dk_dl_dot) = law.k(l, l_dot);
    (k, dk_dl * l_dot + dk_dl_dot * l_ddot)
}

#[cfg(test)]
mod tests {
    use super::WeightLaw;

    #[test]
    fn weight_law_and_its_partial_derivatives() {
        let law = WeightLaw {
            a: 2.0,
            b: 0.5,
            c: 3.0,
        };
        let (l, l_dot) = (0.7, -0.2);
        let (k, dk_dl, dk_dl_dot) = law.k(l, l_dot);
        // (4.3) by hand.
        let expected =
            (2.0 * l * l + 0.5) * ((3.0 * l_dot).atan() / core::f64::consts::FRAC_PI_2 + 1.0);
        assert!((k - expected).abs() < 1e-14);
        // The partial derivatives against central differences.
        let h = 1e-6;
        let fd_l = (law.k(l + h, l_dot).0 - law.k(l - h, l_dot).0) / (2.0 * h);
        let fd_ld = (law.k(l, l_dot + h).0 - law.k(l, l_dot - h).0) / (2.0 * h);
        assert!((dk_dl - fd_l).abs() < 1e-8);
        assert!((dk_dl_dot - fd_ld).abs() < 1e-8);
        // l̇ = 0 and c = 0 leave the distance factor alone: k = a l² + b.
        let still = WeightLaw {
            a: 2.0,
            b: 0.5,
            c: 0.0,
        };
        assert_eq!(still.k(l, 5.0).0, 2.0 * l * l + 0.5);
    }
}
