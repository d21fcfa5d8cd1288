//! Configuration-independent impedance (3.2.2): with the arm's task-space inertia
//! `M_m = (J_m H_m⁻¹ J_mᵀ)⁻¹`, the gains `K_d = M_m⁻¹ D` and `K_p = M_m⁻¹ K` make the tip
//! behave as a spring K and damper D whatever the configuration.

// Matrix algorithms read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use crate::Model;
use crate::linalg::{cholesky, cholesky_solve};
use crate::model::Dims;

/// Desired task-space stiffness and damping of (3.2.2), diagonal.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Impedance<const T: usize> {
    /// K, N/m.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub stiffness: [f64; T],
    /// D, N·s/m.
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub damping: [f64; T],
}

/// `M_m⁻¹ = J_m H_m⁻¹ J_mᵀ` (3.2.2), the arm's task-space mobility, with `J_m` the arm columns
/// of `j`; zero when `H_m` cannot be factored (a non-finite state).
pub(crate) fn arm_mobility<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    model: &S,
    payload: Option<&crate::Payload>,
    j: &[[f64; N]; T],
) -> [[f64; T]; T]
where
    S: Model<N, P, M, T>,
{
    let () = Dims::<N, P, M>::CHECK;
    let mut out = [[0.0; T]; T];
    let Some(l) = cholesky(&crate::payload::h_m(model, payload), 0.0) else {
        return out;
    };
    for c in 0..T {
        let mut jm = [0.0; M];
        jm.copy_from_slice(&j[c][P..]);
        let y = cholesky_solve(&l, &jm);
        for r in 0..T {
            out[r][c] = (0..M).map(|i| j[r][P + i] * y[i]).sum();
        }
    }
    out
}
