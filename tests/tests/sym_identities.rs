//! The symbolic engine's identities, one line each: both sides are built independently and
//! must have identical canonical forms.

use mmgen::{Angle, Expr, Rational, Var};

fn q(i: usize) -> Angle {
    Angle::joint(i).unwrap()
}
fn c(a: Angle) -> Expr {
    Expr::cos(a)
}
fn s(a: Angle) -> Expr {
    Expr::sin(a)
}
fn v(x: Var) -> Expr {
    Expr::var(x).unwrap()
}
fn k(n: i128, d: i128) -> Expr {
    Expr::constant(Rational::new(n, d).unwrap())
}

macro_rules! identities {
    ($($name:ident: $lhs:expr => $rhs:expr;)*) => {
        $(
            #[test]
            fn $name() {
                let (lhs, rhs): (Expr, Expr) = ($lhs, $rhs);
                assert_eq!(lhs, rhs, "\n  lhs = {lhs}\n  rhs = {rhs}");
            }
        )*
    };
}

identities! {
    pythagoras: s(q(0)).pow(2) + c(q(0)).pow(2) => Expr::one();
    pythagoras_of_a_sum: s(q(2).plus(q(3)).unwrap()).pow(2) + c(q(2).plus(q(3)).unwrap()).pow(2) - Expr::one() => Expr::zero();
    derivative_of_sin: s(q(0)).diff(Var::Q(0)) => c(q(0));
    derivative_of_cos: c(q(0)).diff(Var::Q(0)) => -s(q(0));
    derivative_of_other_joint_is_zero: s(q(0)).diff(Var::Q(1)) => Expr::zero();
    chain_rule: s(q(0).plus(q(0)).unwrap().plus(q(1)).unwrap()).diff(Var::Q(0)) => c(q(0).plus(q(0)).unwrap().plus(q(1)).unwrap()).scale(Rational::integer(2));
    product_rule: (s(q(0)) * c(q(1)) * v(Var::Q(4))).diff(Var::Q(0)) => c(q(0)) * c(q(1)) * v(Var::Q(4));
    product_rule_both_factors: (s(q(0)) * c(q(0))).diff(Var::Q(0)) => c(q(0)).pow(2) - s(q(0)).pow(2);
    power_rule: v(Var::Q(4)).pow(3).diff(Var::Q(4)) => v(Var::Q(4)).pow(2).scale(Rational::integer(3));
    cos_of_sum: c(q(2).plus(q(3)).unwrap()) - (c(q(2)) * c(q(3)) - s(q(2)) * s(q(3))) => Expr::zero();
    sin_of_sum: s(q(2).plus(q(3)).unwrap()) => s(q(2)) * c(q(3)) + c(q(2)) * s(q(3));
    cos_of_difference: c(q(4).minus(q(3)).unwrap()) => c(q(4)) * c(q(3)) + s(q(4)) * s(q(3));
    double_angle: c(q(0)).pow(2) - s(q(0)).pow(2) => c(q(0).plus(q(0)).unwrap());
    even_cos: c(q(0).negated()) => c(q(0));
    odd_sin: s(q(0).negated()) => -s(q(0));
    quarter_turn_offset: c(q(2).plus(Angle::quarter_turns(2)).unwrap()) => -c(q(2));
    sin_shift: s(q(1).plus(Angle::quarter_turns(1)).unwrap()) => c(q(1));
    cos_minus_half_pi: c(Angle::quarter_turns(-1)) => Expr::zero();
    binomial: (v(Var::Q(4)) + v(Var::Q(5))).pow(2) => v(Var::Q(4)).pow(2) + k(2, 1) * v(Var::Q(4)) * v(Var::Q(5)) + v(Var::Q(5)).pow(2);
    rational_coefficients: k(23, 125) * k(5, 23) => k(1, 25);
    substitution_of_an_absolute_angle: c(q(1)).substitute_linear(&[vec![1, 0], vec![-1, 1]]).unwrap() => c(q(1).minus(q(0)).unwrap());
    substitution_of_a_velocity: v(Var::Qd(1)).substitute_linear(&[vec![1, 0], vec![-1, 1]]).unwrap() => v(Var::Qd(1)) - v(Var::Qd(0));
    substitution_of_a_prismatic_square: v(Var::Q(1)).pow(2).substitute_linear(&[vec![1, 0], vec![1, 1]]).unwrap() => (v(Var::Q(0)) + v(Var::Q(1))).pow(2);
    time_derivative_of_a_product_of_trig_terms:
        (s(q(0)) * c(q(1))).time_derivative().unwrap()
        => c(q(0)) * c(q(1)) * v(Var::Qd(0)) - s(q(0)) * s(q(1)) * v(Var::Qd(1));
    time_derivative_of_a_velocity: (v(Var::Qd(2)) * v(Var::Q(4))).time_derivative().unwrap()
        => v(Var::Qdd(2)) * v(Var::Q(4)) + v(Var::Qd(2)) * v(Var::Qd(4));
    commutativity: s(q(0)) * v(Var::Qd(3)) * c(q(2)) => c(q(2)) * (v(Var::Qd(3)) * s(q(0)));
    distributivity: (s(q(0)) + c(q(1))) * v(Var::Qd(1)) => s(q(0)) * v(Var::Qd(1)) + v(Var::Qd(1)) * c(q(1));
}

#[test]
fn canonical_forms_are_the_same_bytes_whatever_the_construction_order() {
    let a = s(q(0)) * c(q(2).plus(q(3)).unwrap()) * v(Var::Qd(1)) + k(3, 7) * c(q(1));
    let b = k(3, 7) * c(q(1)) + v(Var::Qd(1)) * (c(q(3).plus(q(2)).unwrap()) * s(q(0)));
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    assert_eq!(a.to_string(), b.to_string());
}

#[test]
fn accelerations_have_no_time_derivative() {
    assert!(v(Var::Qdd(0)).time_derivative().is_err());
}

#[test]
fn display_uses_thesis_notation() {
    let e = k(23, 125) * c(q(2).plus(q(3)).unwrap())
        + k(-1, 3) * s(q(4).minus(q(3)).unwrap()) * v(Var::Qd(3)).pow(2)
        - k(1, 2);
    assert_eq!(e.to_string(), "-0.5 + 0.184 c34 + 1/3 sin(q4 - q5) q̇4^2");
}
