//! Symbolic-engine operations at dynamics size: a 7-link planar chain like the thesis robot's.
//! Run with `cargo bench -p mmgen --bench sym`.

use divan::{Bencher, black_box};
use mmgen::lower::lower;
use mmgen::{Angle, Expr, Rational, Var};

fn main() {
    divan::main();
}

const N: usize = 7;

fn length(i: usize) -> Expr {
    // 0.184 m, 0.203 m, … : distinct exact lengths so no terms merge by accident.
    Expr::constant(Rational::new(184 + 7 * i as i128, 1000).unwrap())
}

/// Cumulative angle q1 + … + q_{i+1} of a relative-angle planar chain.
fn cumulative(i: usize) -> Angle {
    (0..=i).fold(Angle::ZERO, |a, j| {
        a.plus(Angle::joint(j).unwrap()).unwrap()
    })
}

/// x and y of the centre of mass of link `i` (at half its length).
fn com(i: usize) -> (Expr, Expr) {
    let half = Expr::constant(Rational::new(1, 2).unwrap());
    let mut x = Expr::zero();
    let mut y = Expr::zero();
    for j in 0..=i {
        let l = if j == i {
            &length(j) * &half
        } else {
            length(j)
        };
        x = x + &l * &Expr::cos(cumulative(j));
        y = y + &l * &Expr::sin(cumulative(j));
    }
    (x, y)
}

/// The tip's x Jacobian entry ∂x/∂q1: a sum of seven cosines of angle sums.
fn jacobian_entry() -> Expr {
    com(N - 1).0.diff(Var::Q(0))
}

/// H_11 by (2.12) for unit masses: Σ_i (∂x_i/∂q1)² + (∂y_i/∂q1)².
fn h_entry() -> Expr {
    (0..N)
        .map(|i| {
            let (x, y) = com(i);
            let (jx, jy) = (x.diff(Var::Q(0)), y.diff(Var::Q(0)));
            &jx * &jx + &jy * &jy
        })
        .sum()
}

#[divan::bench]
fn square_jacobian_entry(b: Bencher) {
    let j = jacobian_entry();
    b.bench(|| black_box(&j) * black_box(&j));
}

#[divan::bench]
fn differentiate_h_entry(b: Bencher) {
    let h = h_entry();
    b.bench(|| black_box(&h).diff(Var::Q(2)));
}

#[divan::bench]
fn time_derivative_of_h_entry(b: Bencher) {
    let h = h_entry();
    b.bench(|| black_box(&h).time_derivative().unwrap());
}

#[divan::bench]
fn build_h_entry(b: Bencher) {
    b.bench(h_entry);
}

#[divan::bench]
fn absolute_angle_substitution_of_h_entry(b: Bencher) {
    let h = h_entry();
    let p: Vec<Vec<i64>> = (0..N)
        .map(|i| {
            (0..N)
                .map(|j| {
                    if i == j {
                        1
                    } else if j + 1 == i {
                        -1
                    } else {
                        0
                    }
                })
                .collect()
        })
        .collect();
    b.bench(|| black_box(&h).substitute_linear(&p));
}

#[divan::bench]
fn lower_h_entry_and_jacobian(b: Bencher) {
    let (h, j) = (h_entry(), jacobian_entry());
    b.bench(|| lower(&[black_box(&h), black_box(&j)]));
}
