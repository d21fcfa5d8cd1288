//! Vectors and matrices of expressions, row-major: the 3-vectors and 3×3 rotations of the
//! kinematics, and the n × n matrices of the dynamics.

use super::Rational;
use super::expr::Expr;

/// A matrix of expressions, row-major (the n × n inertia matrix, its blocks, C).
pub type Matrix = Vec<Vec<Expr>>;

/// A 3-vector of expressions.
pub type Vec3 = [Expr; 3];
/// A 3×3 matrix of expressions, row-major.
pub type Mat3 = [[Expr; 3]; 3];

/// The constant matrix with rational entries.
pub fn constant_mat(m: &[[Rational; 3]; 3]) -> Mat3 {
    core::array::from_fn(|i| core::array::from_fn(|j| Expr::constant(m[i][j].clone())))
}

/// The constant vector with rational entries.
pub fn constant_vec(v: &[Rational; 3]) -> Vec3 {
    core::array::from_fn(|i| Expr::constant(v[i].clone()))
}

/// `a · b`.
pub fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    core::array::from_fn(|i| core::array::from_fn(|j| (0..3).map(|k| &a[i][k] * &b[k][j]).sum()))
}

/// `a · v`.
pub fn mat_vec(a: &Mat3, v: &Vec3) -> Vec3 {
    core::array::from_fn(|i| (0..3).map(|k| &a[i][k] * &v[k]).sum())
}

/// `aᵀ`.
pub fn transpose(a: &Mat3) -> Mat3 {
    core::array::from_fn(|i| core::array::from_fn(|j| a[j][i].clone()))
}

/// `a + b`.
pub fn vec_add(a: &Vec3, b: &Vec3) -> Vec3 {
    core::array::from_fn(|i| &a[i] + &b[i])
}

/// `a · b` (dot product).
pub fn dot(a: &Vec3, b: &Vec3) -> Expr {
    (0..3).map(|i| &a[i] * &b[i]).sum()
}

/// `a − b`.
pub fn vec_sub(a: &Vec3, b: &Vec3) -> Vec3 {
    core::array::from_fn(|i| &a[i] - &b[i])
}

/// `a × b`.
pub fn cross(a: &Vec3, b: &Vec3) -> Vec3 {
    [
        &(&a[1] * &b[2]) - &(&a[2] * &b[1]),
        &(&a[2] * &b[0]) - &(&a[0] * &b[2]),
        &(&a[0] * &b[1]) - &(&a[1] * &b[0]),
    ]
}
