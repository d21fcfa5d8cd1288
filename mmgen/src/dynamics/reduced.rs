//! The thesis's reduced model, (2.8)–(2.24): the arm rows only, from the fixed-base arm model
//! plus what the platform adds.
//!
//! `[H_pm H_m] q̈ + C_pmm q̇ + g_m = τ_m` (2.24), with
//! - `H_m = H22` (2.11) from the fixed-base arm model (the arm on frame p),
//! - `H_pm = H21` (2.16) over the arm links only,
//! - `C22 = C_m + Σ_k h_ijk q̇_k` over the platform DoF k (2.19), `C21 = [Σ_k h_ijk q̇_k]`
//!   (2.23), with the symmetric Christoffel symbols (erratum of 2.18),
//! - `g2` (2.10): the fixed-base arm's gravity with the field expressed in frame p.
//!
//! The thesis's structural claims are *checked* on the robot at hand and reported in
//! [`Claims`]; where one fails, the extra terms are derived rather than dropped.

use super::body::Body;
use super::christoffel::{InertiaDerivatives, Symbol, times_qd};
use super::gravity::gravity_terms;
use super::inertia::inertia_block;
use crate::kinematics::{Coordinates, Kinematics, Span};
use crate::robot::{JointKind, Robot};
use crate::sym::Matrix;
use crate::sym::matrix::{constant_vec, mat_vec, transpose};
use crate::sym::{Expr, Var};

/// Which of the thesis's structural claims hold for this robot (each checked exactly).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Claims {
    /// (2.11): the arm block of H computed in the world equals the fixed-base arm's H_m.
    pub h22_is_fixed_base: bool,
    /// (2.19): for each translational platform DoF k, `h_ijk = 0` for all arm rows and columns
    /// (with the symbol in use); the DoF indices where this fails.
    pub translational_symbols_nonzero: Vec<usize>,
    /// (2.10): gravity seen from the platform frame does not depend on the platform's
    /// coordinates, so `g2 = g_m(q_m)`.
    pub gravity_platform_independent: bool,
}

/// The arm rows of the model (m rows), in relative coordinates unless transformed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ReducedModel {
    /// p.
    pub p: usize,
    /// m.
    pub m: usize,
    /// H_pm = H21, m × p (2.16).
    pub h_pm: Matrix,
    /// H_m = H22, m × m (2.11).
    pub h_m: Matrix,
    /// C_pmm = [C21 C22], m × n (2.19, 2.23, 2.24).
    pub c_pmm: Matrix,
    /// C_pmm q̇, m.
    pub c_pmm_qd: Vec<Expr>,
    /// g2, m (2.10).
    pub g_m: Vec<Expr>,
    /// What was checked of the thesis's claims.
    pub claims: Claims,
}

impl ReducedModel {
    /// Derives the reduced model in relative coordinates.
    ///
    /// With [`Symbol::AsadaSlotine`] this follows the printed thesis literally, dropping the
    /// translational platform DoF from C22 as (2.19) does, to demonstrate the erratum; with
    /// [`Symbol::Christoffel`] every platform DoF enters (the translational ones are zero
    /// exactly when [`Claims::translational_symbols_nonzero`] is empty).
    pub fn derive(robot: &Robot, symbol: Symbol) -> Self {
        let whole = Kinematics::new(robot, Span::Whole, Coordinates::Relative);
        let arm = Kinematics::new(robot, Span::ArmOnFixedPlatform, Coordinates::Relative);
        let bodies = Body::of_robot(robot);
        let mut model = Self::derive_from(robot, &bodies, &whole, &arm, symbol);
        let (n, p) = (robot.n(), robot.p());
        model.claims.h22_is_fixed_base =
            inertia_block(&bodies, &whole, p..n, p..n, p..n) == model.h_m;
        model
    }

    /// [`ReducedModel::derive`] for `bodies` (indexed by joint) about the points the
    /// relative-coordinate kinematics track, whole ([`Span::Whole`]) and of the arm alone
    /// ([`Span::ArmOnFixedPlatform`]), derived already (the regressor derives many bodies on one
    /// chain). The claim
    /// [`Claims::h22_is_fixed_base`] is left unchecked (`false`): it needs a block of H the
    /// model itself does not, and [`ReducedModel::derive`] checks it.
    pub(crate) fn derive_from(
        robot: &Robot,
        bodies: &[Body],
        whole: &Kinematics,
        arm: &Kinematics,
        symbol: Symbol,
    ) -> Self {
        let (n, p) = (robot.n(), robot.p());
        let m = n - p;

        // (2.11): H22 = H_m, the fixed-base arm model.
        let h_m = inertia_block(bodies, arm, p..n, p..n, p..n);
        // (2.16): H21 over the arm links only.
        let h_pm = inertia_block(bodies, whole, p..n, p..n, 0..p);
        // The arm links' share of the platform block; only its derivatives by arm coordinates
        // enter the arm rows of C, and the platform links' share has none.
        let h_pp_arm = inertia_block(bodies, whole, p..n, 0..p, 0..p);

        // The arm links' part of H, assembled: [[H11_arm, H_pmᵀ], [H_pm, H_m]].
        let assembled: Matrix = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| match (i < p, j < p) {
                        (true, true) => h_pp_arm[i][j].clone(),
                        (true, false) => h_pm[j - p][i].clone(),
                        (false, true) => h_pm[i - p][j].clone(),
                        (false, false) => h_m[i - p][j - p].clone(),
                    })
                    .collect()
            })
            .collect();
        let d = InertiaDerivatives::new(&assembled);
        let translational: Vec<usize> = (0..p)
            .filter(|&k| robot.joints[k].kind == JointKind::Prismatic)
            .collect();
        let translational_symbols_nonzero = translational
            .iter()
            .copied()
            .filter(|&k| (p..n).any(|i| (p..n).any(|j| !d.symbol(symbol, i, j, k).is_zero())))
            .collect();

        let term = |i: usize, j: usize, k: usize| d.symbol(symbol, i, j, k).mul_var(Var::Qd(k));
        let c_pmm: Matrix = (p..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        if j < p {
                            // (2.23): C21_ij = Σ_k h_ijk q̇_k over all k.
                            (0..n).map(|k| term(i, j, k)).sum()
                        } else {
                            // (2.19): C22 = C_m (arm k, from H_m alone) + the platform's DoF.
                            let c_m: Expr = (p..n).map(|k| term(i, j, k)).sum();
                            let platform: Expr = (0..p)
                                .filter(|k| {
                                    symbol == Symbol::Christoffel || !translational.contains(k)
                                })
                                .map(|k| term(i, j, k))
                                .sum();
                            c_m + platform
                        }
                    })
                    .collect()
            })
            .collect();
        let c_pmm_qd = c_pmm.iter().map(|row| times_qd(row)).collect();

        // (2.10): gravity in the platform frame, g^(p) = R_pᵀ g.
        let r_p = if p == 0 {
            robot.base.rotation.clone()
        } else {
            whole.rotation[p - 1].clone()
        };
        let g_p = mat_vec(&transpose(&r_p), &constant_vec(&robot.gravity));
        let gravity_platform_independent = g_p.iter().all(Expr::is_joint_independent);
        let g_m = gravity_terms(bodies, arm, p..n, &g_p, p..n);

        Self {
            p,
            m,
            h_pm,
            h_m,
            c_pmm,
            c_pmm_qd,
            g_m,
            claims: Claims {
                h22_is_fixed_base: false,
                translational_symbols_nonzero,
                gravity_platform_independent,
            },
        }
    }

    /// The arm rows `[H_pm H_m]`, m × n.
    pub fn h_rows(&self) -> Matrix {
        self.h_pm
            .iter()
            .zip(&self.h_m)
            .map(|(a, b)| a.iter().chain(b).cloned().collect())
            .collect()
    }
}
