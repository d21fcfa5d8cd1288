//! The P transform for non-relative joint coordinates, (2.25)–(2.32): `q_r = P q_nr`.
//!
//! `J_nr = J_r(P q) P` (2.26), `H_nr = Pᵀ H_r(P q) P` (2.27), `g_nr = Pᵀ g_r(P q)` (2.30), and
//! `C_nr = Pᵀ C_r(P q̇, P q) P` — **erratum of (2.31)**, which prints `P` on the left.

use core::ops::Range;

use super::full::FullModel;
use super::reduced::ReducedModel;
use crate::robot::Robot;
use crate::sym::Expr;
use crate::sym::Matrix;

/// Which matrix multiplies the velocity terms from the left.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Left {
    /// `Pᵀ`, the correct form.
    Transpose,
    /// `P`, as printed in (2.31); kept to demonstrate the erratum.
    PrintedP,
}

/// The transform for one robot.
pub struct PTransform {
    p: Vec<Vec<i64>>,
}

impl PTransform {
    /// P of the robot's convention.
    pub fn new(robot: &Robot) -> Self {
        let p = robot
            .p_matrix()
            .iter()
            .map(|row| row.iter().map(|&x| i64::from(x)).collect())
            .collect();
        Self { p }
    }

    /// `q_r → P q_nr` in an expression (q, q̇ and q̈ alike).
    ///
    /// # Panics
    /// Beyond the expressions' key capacity ([`Expr`]): P is the robot's own, square and at most
    /// MAX_JOINTS wide, so only a transformed angle coefficient beyond ±127 could fail.
    pub fn substitute(&self, e: &Expr) -> Expr {
        e.substitute_linear(&self.p)
            .unwrap_or_else(|_| crate::sym::capacity_overflow())
    }

    /// `L[rows, rows] · X(P q) · P` for X holding the rows `rows` of an n-column matrix (or
    /// `L[rows, rows] · X(P q)` without `right`), with `L = Pᵀ` or `P`. P must not couple `rows`
    /// with the other coordinates (it is block diagonal, platform and arm, for every
    /// convention mmgen supports).
    pub fn rows(&self, x: &Matrix, rows: Range<usize>, left: Left, right: bool) -> Matrix {
        let x: Matrix = x
            .iter()
            .map(|row| row.iter().map(|e| self.substitute(e)).collect())
            .collect();
        let n = self.p.len();
        let l = |i: usize, k: usize| match left {
            Left::Transpose => self.p[k][i],
            Left::PrintedP => self.p[i][k],
        };
        for i in rows.clone() {
            for k in (0..n).filter(|k| !rows.contains(k)) {
                assert!(
                    self.p[i][k] == 0 && self.p[k][i] == 0,
                    "P couples coordinates {i} and {k}"
                );
            }
        }
        // Right factor: (X P)_{rj} = Σ_k X_rk P_kj.
        let xp: Matrix = if right {
            x.iter()
                .map(|row| {
                    (0..n)
                        .map(|j| {
                            (0..n)
                                .filter(|&k| self.p[k][j] != 0)
                                .map(|k| row[k].scale(crate::sym::Rational::from(self.p[k][j])))
                                .sum()
                        })
                        .collect()
                })
                .collect()
        } else {
            x
        };
        rows.clone()
            .map(|i| {
                (0..xp[0].len())
                    .map(|j| {
                        rows.clone()
                            .filter(|&k| l(i, k) != 0)
                            .map(|k| {
                                xp[k - rows.start][j].scale(crate::sym::Rational::from(l(i, k)))
                            })
                            .sum()
                    })
                    .collect()
            })
            .collect()
    }

    /// A vector of row quantities (`g`, `C q̇`): `L[rows, rows] · v(P q, P q̇)`.
    pub fn vector(&self, v: &[Expr], rows: Range<usize>, left: Left) -> Vec<Expr> {
        let column: Matrix = v.iter().map(|e| vec![e.clone()]).collect();
        self.rows(&column, rows, left, false)
            .into_iter()
            .map(|mut row| row.remove(0))
            .collect()
    }

    /// The full model in the robot's coordinates.
    pub fn full(&self, model: &FullModel) -> FullModel {
        let n = self.p.len();
        FullModel {
            h: self.rows(&model.h, 0..n, Left::Transpose, true),
            c: self.rows(&model.c, 0..n, Left::Transpose, true),
            c_qd: self.vector(&model.c_qd, 0..n, Left::Transpose),
            g: self.vector(&model.g, 0..n, Left::Transpose),
        }
    }

    /// The reduced model in the robot's coordinates (claims carried over unchanged).
    pub fn reduced(&self, model: &ReducedModel) -> ReducedModel {
        let (p, n) = (model.p, model.p + model.m);
        let h = self.rows(&model.h_rows(), p..n, Left::Transpose, true);
        ReducedModel {
            h_pm: h.iter().map(|row| row[..p].to_vec()).collect(),
            h_m: h.iter().map(|row| row[p..].to_vec()).collect(),
            c_pmm: self.rows(&model.c_pmm, p..n, Left::Transpose, true),
            c_pmm_qd: self.vector(&model.c_pmm_qd, p..n, Left::Transpose),
            g_m: self.vector(&model.g_m, p..n, Left::Transpose),
            ..model.clone()
        }
    }
}
