//! One joint's homogeneous transform from its DH parameters, symbolically.

use crate::robot::{DhConvention, Joint, JointKind};
use crate::sym::matrix::{Mat3, Vec3};
use crate::sym::{Angle, Expr, Rational, Var};

/// The rotation and translation of frame i in frame i−1 for joint `index` (0-based), in the
/// relative joint coordinate q_index.
///
/// Standard: `T_i = Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α)`;
/// modified: `T_i = Rot_x(α) Trans_x(a) Rot_z(θ) Trans_z(d)`. The joint variable adds to θ
/// (revolute) or d (prismatic); the other of the two is the constant given.
pub fn joint_transform(joint: &Joint, index: usize, dh: DhConvention) -> (Mat3, Vec3) {
    let theta = match joint.kind {
        JointKind::Revolute => {
            Angle::robot_joint(index).plus_quarter_turns(i64::from(joint.theta.count()))
        }
        JointKind::Prismatic => Angle::quarter_turns(i64::from(joint.theta.count())),
    };
    let d = match joint.kind {
        JointKind::Revolute => Expr::constant(joint.d.clone()),
        JointKind::Prismatic => {
            Expr::one().mul_var(Var::Q(index)) + Expr::constant(joint.d.clone())
        }
    };
    let (ct, st) = (Expr::cos(theta), Expr::sin(theta));
    let int = |x: i8| Expr::constant(Rational::from(i64::from(x)));
    let (ca, sa) = (int(joint.alpha.cos()), int(joint.alpha.sin()));
    let a = Expr::constant(joint.a.clone());
    let zero = Expr::zero;
    match dh {
        DhConvention::Standard => (
            [
                [ct.clone(), -(&st * &ca), &st * &sa],
                [st.clone(), &ct * &ca, -(&ct * &sa)],
                [zero(), sa.clone(), ca.clone()],
            ],
            [&a * &ct, &a * &st, d],
        ),
        DhConvention::Modified => (
            [
                [ct.clone(), -&st, zero()],
                [&st * &ca, &ct * &ca, -&sa],
                [&st * &sa, &ct * &sa, ca.clone()],
            ],
            [a, -(&sa * &d), &ca * &d],
        ),
    }
}
