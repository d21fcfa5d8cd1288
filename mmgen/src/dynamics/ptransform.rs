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

/// Which rows of a quantity a transform maps. P is block diagonal — the platform's identity
/// block and the arm's block — for every convention, so these are the row sets P maps on
/// their own.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Block {
    /// All n rows.
    Whole,
    /// The arm's rows p..n.
    Arm,
}

/// The transform for one robot.
pub struct PTransform {
    p: Vec<Vec<i64>>,
    /// The platform's DoF: the arm block starts here.
    platform: usize,
}

impl PTransform {
    /// P of the robot's convention.
    pub fn new(robot: &Robot) -> Self {
        let p = robot
            .p_matrix()
            .iter()
            .map(|row| row.iter().map(|&x| i64::from(x)).collect())
            .collect();
        Self {
            p,
            platform: robot.p(),
        }
    }

    /// The row indices of `block`.
    fn range(&self, block: Block) -> Range<usize> {
        match block {
            Block::Whole => 0..self.p.len(),
            Block::Arm => self.platform..self.p.len(),
        }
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

    /// `L[rows, rows] · X(P q) · P` for X holding the rows `rows` of `block` of an n-column
    /// matrix (or `L[rows, rows] · X(P q)` without `right`), with `L = Pᵀ` or `P`.
    pub fn rows(&self, x: &Matrix, block: Block, left: Left, right: bool) -> Matrix {
        let rows = self.range(block);
        let x: Matrix = x
            .iter()
            .map(|row| row.iter().map(|e| self.substitute(e)).collect())
            .collect();
        let n = self.p.len();
        let l = |i: usize, k: usize| match left {
            Left::Transpose => self.p[k][i],
            Left::PrintedP => self.p[i][k],
        };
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

    /// A vector of the row quantities of `block` (`g`, `C q̇`): `L[rows, rows] · v(P q, P q̇)`.
    pub fn vector(&self, v: &[Expr], block: Block, left: Left) -> Vec<Expr> {
        let column: Matrix = v.iter().map(|e| vec![e.clone()]).collect();
        self.rows(&column, block, left, false)
            .into_iter()
            .map(|mut row| row.remove(0))
            .collect()
    }

    /// The full model in the robot's coordinates.
    pub fn full(&self, model: &FullModel) -> FullModel {
        FullModel {
            h: self.rows(&model.h, Block::Whole, Left::Transpose, true),
            c: self.rows(&model.c, Block::Whole, Left::Transpose, true),
            c_qd: self.vector(&model.c_qd, Block::Whole, Left::Transpose),
            g: self.vector(&model.g, Block::Whole, Left::Transpose),
        }
    }

    /// The reduced model in the robot's coordinates (claims carried over unchanged).
    pub fn reduced(&self, model: &ReducedModel) -> ReducedModel {
        let p = model.p;
        let h = self.rows(&model.h_rows(), Block::Arm, Left::Transpose, true);
        ReducedModel {
            h_pm: h.iter().map(|row| row[..p].to_vec()).collect(),
            h_m: h.iter().map(|row| row[p..].to_vec()).collect(),
            c_pmm: self.rows(&model.c_pmm, Block::Arm, Left::Transpose, true),
            c_pmm_qd: self.vector(&model.c_pmm_qd, Block::Arm, Left::Transpose),
            g_m: self.vector(&model.g_m, Block::Arm, Left::Transpose),
            ..model.clone()
        }
    }
}
