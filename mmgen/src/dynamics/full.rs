//! The full model by Lagrange, (2.5)–(2.6): `H(q) q̈ + C(q̇, q) q̇ + g(q) = τ`, all n rows.

use super::body::Body;
use super::christoffel::{InertiaDerivatives, Symbol, coriolis_row, times_qd};
use super::gravity::gravity_terms;
use super::inertia::inertia_block;
use crate::kinematics::{Kinematics, Span};
use crate::robot::Robot;
use crate::sym::Expr;
use crate::sym::Matrix;
use crate::sym::matrix::constant_vec;

/// The whole robot's model, every row.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FullModel {
    /// H, n × n, (2.12) over all links (kg, kg·m, kg·m²).
    pub h: Matrix,
    /// C, n × n, from the chosen three-index symbol: `C_ij = Σ_k h_ijk q̇_k`.
    pub c: Matrix,
    /// C q̇, n.
    pub c_qd: Vec<Expr>,
    /// g, n, from the potential energy.
    pub g: Vec<Expr>,
}

impl FullModel {
    /// Derives the full model from whole-chain kinematics (in whatever coordinates those use;
    /// derived afresh when `kinematics` spans only the arm).
    pub fn derive(robot: &Robot, kinematics: &Kinematics, symbol: Symbol) -> Self {
        if kinematics.first != 0 {
            let whole = Kinematics::new(robot, Span::Whole, kinematics.coordinates);
            return Self::derive(robot, &whole, symbol);
        }
        let n = robot.n();
        let bodies = Body::of_robot(robot);
        let h = inertia_block(&bodies, kinematics, 0..n, 0..n, 0..n);
        let derivatives = InertiaDerivatives::new(&h);
        let c: Matrix = (0..n)
            .map(|i| coriolis_row(&derivatives, symbol, i, n))
            .collect();
        let c_qd = c.iter().map(|row| times_qd(row)).collect();
        let g = gravity_terms(
            &bodies,
            kinematics,
            0..n,
            &constant_vec(&robot.gravity),
            0..n,
        );
        Self { h, c, c_qd, g }
    }
}
