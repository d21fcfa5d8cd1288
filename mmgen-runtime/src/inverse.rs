//! The weighted generalised inverse `J# = W⁻¹Jᵀ(J W⁻¹ Jᵀ)⁻¹` (3.5), the null-space projector
//! `N = I − J# J` (3.6), and their exact time derivatives for the `Ṅ` terms of (3.2) and (3.4).

// Matrix algorithms read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use crate::Model;
use crate::combined::{Config, Status};
use crate::limits::LimitStatus;
use crate::linalg::{add, damped_inverse, mat_t_vec, mat_vec, neg, sub};
use crate::model::Dims;
use crate::weight::Weight;

/// The weighted generalised inverse and its ingredients at one state, applied to vectors on
/// demand (no N × N product is formed).
pub(crate) struct Inverse<const N: usize, const P: usize, const M: usize, const T: usize> {
    weight: Weight<N, P, M>,
    /// `W⁻¹ Jᵀ`, N × T, used by every product below.
    w_inv_jt: [[f64; T]; N],
    /// `(J W⁻¹ Jᵀ)⁻¹`, damped near singularity.
    a_inv: [[f64; T]; T],
    pub(crate) j: [[f64; N]; T],
    pub(crate) j_dot: [[f64; N]; T],
    pub(crate) singular_threshold: f64,
    /// The trace of `J W⁻¹ Jᵀ`.
    pub(crate) a_trace: f64,
    pub(crate) status: Status<N>,
}

impl<const N: usize, const P: usize, const M: usize, const T: usize> Inverse<N, P, M, T> {
    pub(crate) fn new<S: Model<N, P, M, T>>(
        config: &Config<N, T>,
        model: &S,
        qd: &[f64; N],
    ) -> Self {
        // Every algorithm but saturation goes through here: a model whose N ≠ P + M fails to
        // compile rather than index out of bounds.
        let () = Dims::<N, P, M>::CHECK;
        let j = model.jacobian();
        let j_dot = model.jacobian_dot(qd);
        let weight = Weight::new(
            &config.weight,
            config.weighting,
            model,
            config.payload.as_ref(),
            qd,
        );
        // W⁻¹ Jᵀ and A = J W⁻¹ Jᵀ.
        let mut w_inv_jt = [[0.0; T]; N];
        for r in 0..T {
            let column = weight.inverse.apply(&j[r]);
            for i in 0..N {
                w_inv_jt[i][r] = column[i];
            }
        }
        let mut a = [[0.0; T]; T];
        for r in 0..T {
            for c in 0..T {
                a[r][c] = (0..N).map(|i| j[r][i] * w_inv_jt[i][c]).sum();
            }
        }
        let (a_inv, singular) = damped_inverse(&a, config.singular_threshold);
        let a_trace = (0..T).map(|r| a[r][r]).sum();
        let status = Status {
            singular,
            weight_clamped: weight.clamped,
            k: weight.k,
            fault: None,
            limits: LimitStatus::NONE,
        };
        Inverse {
            weight,
            w_inv_jt,
            a_inv,
            j,
            j_dot,
            singular_threshold: config.singular_threshold,
            a_trace,
            status,
        }
    }

    /// `W⁻¹ v`.
    pub(crate) fn w_inv(&self, v: &[f64; N]) -> [f64; N] {
        self.weight.inverse.apply(v)
    }

    /// `J# u = W⁻¹ Jᵀ A⁻¹ u` (3.5).
    pub(crate) fn pinv(&self, u: &[f64; T]) -> [f64; N] {
        mat_vec(&self.w_inv_jt, &mat_vec(&self.a_inv, u))
    }

    /// `N v = v − J# J v` (3.6).
    pub(crate) fn null(&self, v: &[f64; N]) -> [f64; N] {
        sub(v, &self.pinv(&mat_vec(&self.j, v)))
    }

    /// `d/dt (J#) u`, exactly: `Ẇ⁻¹ Jᵀ A⁻¹ u + W⁻¹ J̇ᵀ A⁻¹ u + W⁻¹ Jᵀ (d/dt A⁻¹) u` with
    /// `d/dt A⁻¹ = −A⁻¹ Ȧ A⁻¹`, `Ȧ = J̇ W⁻¹ Jᵀ + J Ẇ⁻¹ Jᵀ + J W⁻¹ J̇ᵀ`.
    fn pinv_dot(&self, u: &[f64; T]) -> [f64; N] {
        let a_inv_u = mat_vec(&self.a_inv, u);
        let jt_a = mat_t_vec(&self.j, &a_inv_u);
        let w_inv_dot_jt_a = self.weight.inverse_dot(&jt_a);
        let w_inv_jdt_a = self.weight.inverse.apply(&mat_t_vec(&self.j_dot, &a_inv_u));
        // Ȧ A⁻¹ u = J̇ W⁻¹ Jᵀ A⁻¹ u + J Ẇ⁻¹ Jᵀ A⁻¹ u + J W⁻¹ J̇ᵀ A⁻¹ u.
        let y1 = mat_vec(&self.j_dot, &mat_vec(&self.w_inv_jt, &a_inv_u));
        let y2 = mat_vec(&self.j, &w_inv_dot_jt_a);
        let y3 = mat_vec(&self.j, &w_inv_jdt_a);
        let a_inv_dot_u = mat_vec(&self.a_inv, &add(&add(&y1, &y2), &y3));
        let term3 = mat_vec(&self.w_inv_jt, &a_inv_dot_u);
        sub(&add(&w_inv_dot_jt_a, &w_inv_jdt_a), &term3)
    }

    /// `Ṅ v = −(d/dt J#) J v − J# J̇ v`.
    pub(crate) fn null_dot(&self, v: &[f64; N]) -> [f64; N] {
        let a = self.pinv_dot(&mat_vec(&self.j, v));
        let b = self.pinv(&mat_vec(&self.j_dot, v));
        neg(&add(&a, &b))
    }
}

/// The generalised inverse's terms at a state, as matrices: for analysis and tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseTerms<const N: usize, const T: usize> {
    /// `J# = W⁻¹ Jᵀ (J W⁻¹ Jᵀ)⁻¹` (3.5), N × T.
    pub pinv: [[f64; T]; N],
    /// `N = I − J# J` (3.6), N × N.
    pub null: [[f64; N]; N],
    /// `Ṅ`, exact (from the model's `J̇` and `Ḣ`), N × N.
    pub null_dot: [[f64; N]; N],
    /// Diagnostics.
    pub status: Status<N>,
}

/// `J#`, `N` and `Ṅ` (3.5)–(3.6) at the state `model` moving with `qd` (rad/s or m/s).
#[must_use]
pub fn inverse_terms<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    config: &Config<N, T>,
    model: &S,
    qd: &[f64; N],
) -> InverseTerms<N, T>
where
    S: Model<N, P, M, T>,
{
    let inv = Inverse::new(config, model, qd);
    let mut pinv = [[0.0; T]; N];
    for c in 0..T {
        let mut e = [0.0; T];
        e[c] = 1.0;
        let column = inv.pinv(&e);
        for r in 0..N {
            pinv[r][c] = column[r];
        }
    }
    let (mut null, mut null_dot) = ([[0.0; N]; N], [[0.0; N]; N]);
    for c in 0..N {
        let mut e = [0.0; N];
        e[c] = 1.0;
        let (column, column_dot) = (inv.null(&e), inv.null_dot(&e));
        for r in 0..N {
            null[r][c] = column[r];
            null_dot[r][c] = column_dot[r];
        }
    }
    InverseTerms {
        pinv,
        null,
        null_dot,
        status: inv.status,
    }
}
