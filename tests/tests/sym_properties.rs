//! Property tests of the symbolic engine against independent f64 computations: a naive
//! evaluation of the same construction tree, central finite differences, and the lowered SSA
//! program.

use proptest::prelude::*;

use mmgen::lower::lower;
use mmgen::{Angle, Expr, Point, Rational, Var};

/// Joints 0..4 enter as angles, 4 and 5 as prismatic coordinates.
const ANGLES: usize = 4;

/// A construction, evaluated two independent ways.
#[derive(Clone, Debug)]
enum Tree {
    Const(i8, u8),
    Var(Var),
    Cos(Vec<(usize, i8)>),
    Sin(Vec<(usize, i8)>),
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    Pow(Box<Tree>, u32),
}

fn var_strategy(accelerations: bool) -> BoxedStrategy<Var> {
    let mut options = vec![
        (4usize..6).prop_map(Var::Q).boxed(),
        (0usize..6).prop_map(Var::Qd).boxed(),
    ];
    if accelerations {
        options.push((0usize..6).prop_map(Var::Qdd).boxed());
    }
    proptest::strategy::Union::new(options).boxed()
}

fn tree(accelerations: bool) -> impl Strategy<Value = Tree> {
    let angle = prop::collection::vec((0..=ANGLES, -2i8..=2), 1..3);
    let leaf = prop_oneof![
        (-9i8..=9, 1u8..=8).prop_map(|(n, d)| Tree::Const(n, d)),
        var_strategy(accelerations).prop_map(Tree::Var),
        angle.clone().prop_map(Tree::Cos),
        angle.prop_map(Tree::Sin),
    ];
    leaf.prop_recursive(4, 24, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Add(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Sub(Box::new(a), Box::new(b))),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Mul(Box::new(a), Box::new(b))),
            (inner, 0u32..4).prop_map(|(a, n)| Tree::Pow(Box::new(a), n)),
        ]
    })
}

/// An angle from (joint, coefficient) parts; joint index `ANGLES` stands for a constant
/// quarter-turn offset `k·π/2`.
fn angle_of(parts: &[(usize, i8)]) -> Angle {
    parts.iter().fold(Angle::ZERO, |acc, &(j, k)| {
        if j == ANGLES {
            return acc.plus_quarter_turns(i64::from(k));
        }
        let mut a = Angle::ZERO;
        for _ in 0..k.unsigned_abs() {
            a = a.plus(Angle::joint(j).unwrap()).unwrap();
        }
        if k < 0 {
            acc.minus(a).unwrap()
        } else {
            acc.plus(a).unwrap()
        }
    })
}

fn build(t: &Tree) -> Expr {
    match t {
        Tree::Const(n, d) => Expr::constant(Rational::new(i128::from(*n), i128::from(*d)).unwrap()),
        Tree::Var(v) => Expr::var(*v).unwrap(),
        Tree::Cos(a) => Expr::cos(angle_of(a)),
        Tree::Sin(a) => Expr::sin(angle_of(a)),
        Tree::Add(a, b) => build(a) + build(b),
        Tree::Sub(a, b) => build(a) - build(b),
        Tree::Mul(a, b) => build(a) * build(b),
        Tree::Pow(a, n) => build(a).pow(*n),
    }
}

/// Naive f64 evaluation of the tree, and a bound on the magnitudes it adds (for tolerances).
fn naive(t: &Tree, p: &Point<'_>) -> (f64, f64) {
    let angle = |a: &[(usize, i8)]| {
        a.iter()
            .map(|&(j, k)| {
                if j == ANGLES {
                    f64::from(k) * core::f64::consts::FRAC_PI_2
                } else {
                    f64::from(k) * p.value(Var::Q(j))
                }
            })
            .sum::<f64>()
    };
    match t {
        Tree::Const(n, d) => {
            let x = f64::from(*n) / f64::from(*d);
            (x, x.abs())
        }
        Tree::Var(v) => (p.value(*v), p.value(*v).abs()),
        Tree::Cos(a) => (angle(a).cos(), 1.0),
        Tree::Sin(a) => (angle(a).sin(), 1.0),
        Tree::Add(a, b) | Tree::Sub(a, b) => {
            let ((x, mx), (y, my)) = (naive(a, p), naive(b, p));
            (
                if matches!(t, Tree::Add(..)) {
                    x + y
                } else {
                    x - y
                },
                mx + my,
            )
        }
        Tree::Mul(a, b) => {
            let ((x, mx), (y, my)) = (naive(a, p), naive(b, p));
            (x * y, mx * my)
        }
        Tree::Pow(a, n) => {
            let (x, m) = naive(a, p);
            (x.powi(*n as i32), m.powi(*n as i32))
        }
    }
}

fn state() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    let v = || prop::collection::vec(-2.0f64..2.0, 6);
    (v(), v(), v())
}

fn close(a: f64, b: f64, scale: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * (1.0 + scale)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn canonical_form_evaluates_like_the_construction(t in tree(true), (q, qd, qdd) in state()) {
        let p = Point { angles: &[], q: &q, qd: &qd, qdd: &qdd };
        let (expected, scale) = naive(&t, &p);
        let got = build(&t).eval(&p);
        prop_assert!(close(got, expected, scale, 1e-12), "{got} vs {expected} (scale {scale})");
    }

    #[test]
    fn partial_derivatives_match_central_differences(t in tree(true), (q, qd, qdd) in state(), j in 0usize..6) {
        let e = build(&t);
        let h = 1e-5;
        let at = |dq: f64| {
            let mut q2 = q.clone();
            q2[j] += dq;
            let (x, m) = naive(&t, &Point { angles: &[], q: &q2, qd: &qd, qdd: &qdd });
            (x, m)
        };
        let ((plus, m1), (minus, m2)) = (at(h), at(-h));
        let fd = (plus - minus) / (2.0 * h);
        let d = e.diff(Var::Q(j)).eval(&Point { angles: &[], q: &q, qd: &qd, qdd: &qdd });
        // Central differences err by O(h²·f''') plus rounding O(ε·|f|/h).
        let scale = m1.max(m2) * 50.0;
        prop_assert!(close(d, fd, scale, 1e-6), "∂/∂q{j}: {d} vs {fd}");
    }

    #[test]
    fn time_derivative_matches_differences_along_a_trajectory(t in tree(false), (q, qd, qdd) in state()) {
        // q(t) = q + q̇ t + ½ q̈ t², q̇(t) = q̇ + q̈ t.
        let e = build(&t);
        let h = 1e-5;
        let at = |s: f64| {
            let qs: Vec<f64> = (0..6).map(|i| q[i] + qd[i] * s + 0.5 * qdd[i] * s * s).collect();
            let qds: Vec<f64> = (0..6).map(|i| qd[i] + qdd[i] * s).collect();
            naive(&t, &Point { angles: &[], q: &qs, qd: &qds, qdd: &[] })
        };
        let ((plus, m1), (minus, m2)) = (at(h), at(-h));
        let fd = (plus - minus) / (2.0 * h);
        let d = e.time_derivative().unwrap().eval(&Point { angles: &[], q: &q, qd: &qd, qdd: &qdd });
        prop_assert!(close(d, fd, m1.max(m2) * 50.0, 1e-6), "d/dt: {d} vs {fd}");
    }

    #[test]
    fn linear_substitution_is_evaluation_at_the_mapped_point(
        t in tree(true),
        (q, qd, qdd) in state(),
        p in prop::collection::vec(prop::collection::vec(-1i64..=1, 6), 6),
    ) {
        let e = build(&t);
        let map = |x: &[f64]| -> Vec<f64> { (0..6).map(|i| (0..6).map(|j| p[i][j] as f64 * x[j]).sum()).collect() };
        let (pq, pqd, pqdd) = (map(&q), map(&qd), map(&qdd));
        let expected = e.eval(&Point { angles: &[], q: &pq, qd: &pqd, qdd: &pqdd });
        // Expansion can cancel heavily: bound the expanded terms by evaluating the magnitudes
        // at |P|·|x|.
        let map_abs = |x: &[f64]| -> Vec<f64> { (0..6).map(|i| (0..6).map(|j| (p[i][j] as f64 * x[j]).abs()).sum()).collect() };
        let (aq, aqd, aqdd) = (map_abs(&q), map_abs(&qd), map_abs(&qdd));
        let (_, scale) = naive(&t, &Point { angles: &[], q: &aq, qd: &aqd, qdd: &aqdd });
        let got = e.substitute_linear(&p).unwrap().eval(&Point { angles: &[], q: &q, qd: &qd, qdd: &qdd });
        prop_assert!(close(got, expected, scale, 1e-12), "{got} vs {expected}");
    }

    #[test]
    fn lowered_program_evaluates_like_the_expression(ts in prop::collection::vec(tree(true), 1..4), (q, qd, qdd) in state()) {
        let exprs: Vec<Expr> = ts.iter().map(build).collect();
        let program = lower(&exprs.iter().collect::<Vec<_>>());
        let p = Point { angles: &[], q: &q, qd: &qd, qdd: &qdd };
        let got = program.eval(&p);
        for (i, (e, t)) in exprs.iter().zip(&ts).enumerate() {
            let (_, scale) = naive(t, &p);
            let expected = e.eval(&p);
            prop_assert!(close(got[i], expected, scale, 1e-12), "output {i}: {} vs {expected}", got[i]);
            prop_assert_eq!(program.outputs[i].is_none(), e.is_zero());
        }
        // Deterministic: the same construction lowers to the same program.
        let again: Vec<Expr> = ts.iter().map(build).collect();
        prop_assert_eq!(lower(&again.iter().collect::<Vec<_>>()), program);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, failure_persistence: None, ..ProptestConfig::default() })]

    /// Canonicity itself: equal functions built different ways have identical representations.
    #[test]
    fn equal_functions_have_identical_representations(
        a in tree(true), b in tree(true), c in tree(true), x in prop::collection::vec((0..ANGLES, -2i8..=2), 1..3),
    ) {
        let (ea, eb, ec) = (build(&a), build(&b), build(&c));
        prop_assert_eq!(&ea * &(&eb + &ec), &(&ea * &eb) + &(&ea * &ec), "distributivity");
        prop_assert_eq!(&ea * &eb, &eb * &ea, "commutativity");
        prop_assert_eq!(&(&ea * &eb) * &ec, &ea * &(&eb * &ec), "associativity");
        prop_assert_eq!(&(&ea + &eb) - &eb, ea.clone(), "cancellation");
        let angle = angle_of(&x);
        let one = &Expr::sin(angle).pow(2) + &Expr::cos(angle).pow(2);
        prop_assert_eq!(&ea * &one, ea.clone(), "sin² + cos² = 1");
        prop_assert!((&ea - &ea).is_zero());
    }
}
