//! Derivation times (release): the reduced and the full model of the thesis robot, a scaling
//! series of planar arms on the platform, and the PUMA 560 on the platform.
//! Run with `cargo bench -p mmgen --bench derive`.

use divan::{Bencher, black_box};
use mmgen::{Coordinates, FullModel, Kinematics, PTransform, ReducedModel, Robot, Span, Symbol};

#[path = "support/planar.rs"]
mod planar;

fn main() {
    divan::main();
}

fn load(text: &str) -> Robot {
    Robot::from_toml("bench.toml", text).expect("valid bench robot")
}

fn xr4000() -> Robot {
    load(include_str!("../../robots/xr4000_arm4.toml"))
}

fn puma() -> Robot {
    load(include_str!("../../robots/puma560_xr4000.toml"))
}

fn reduced(robot: &Robot) -> ReducedModel {
    PTransform::new(robot).reduced(&ReducedModel::derive(robot, Symbol::Christoffel))
}

fn full(robot: &Robot) -> FullModel {
    FullModel::derive(
        robot,
        &Kinematics::new(robot, Span::Whole, Coordinates::Robot),
        Symbol::Christoffel,
    )
}

#[divan::bench]
fn xr4000_reduced(b: Bencher) {
    let robot = xr4000();
    b.bench(|| reduced(black_box(&robot)));
}

#[divan::bench]
fn xr4000_full(b: Bencher) {
    let robot = xr4000();
    b.bench(|| full(black_box(&robot)));
}

#[divan::bench(args = [2, 3, 4, 5, 6, 7, 8, 9, 10])]
fn planar_reduced(b: Bencher, m: usize) {
    let robot = load(&planar::planar_arm(m));
    b.bench(|| reduced(black_box(&robot)));
}

#[divan::bench(args = [2, 3, 4, 5, 6, 7, 8, 9, 10])]
fn planar_full(b: Bencher, m: usize) {
    let robot = load(&planar::planar_arm(m));
    b.bench(|| full(black_box(&robot)));
}

#[divan::bench(sample_count = 10)]
fn puma_reduced(b: Bencher) {
    let robot = puma();
    b.bench(|| reduced(black_box(&robot)));
}

#[divan::bench(sample_count = 10)]
fn puma_full(b: Bencher) {
    let robot = puma();
    b.bench(|| full(black_box(&robot)));
}

/// What `mobile_manipulator!(path = "robots/xr4000_arm4.toml")` does at compile time: parse,
/// derive, emit the tokens.
#[divan::bench(sample_count = 20)]
fn xr4000_macro_expansion(b: Bencher) {
    let text = include_str!("../../robots/xr4000_arm4.toml");
    b.bench(|| {
        let robot = Robot::from_toml("robots/xr4000_arm4.toml", black_box(text)).expect("valid");
        mmgen::codegen::macro_expansion(&robot, "robots/xr4000_arm4.toml", None, None).unwrap()
    });
}

/// The CLI's whole job in memory: parse, derive, emit and format every file.
#[divan::bench(sample_count = 20)]
fn xr4000_generate_crate(b: Bencher) {
    let text = include_str!("../../robots/xr4000_arm4.toml");
    b.bench(|| {
        let robot = Robot::from_toml("robots/xr4000_arm4.toml", black_box(text)).expect("valid");
        mmgen::codegen::generate(&robot, "robots/xr4000_arm4.toml").unwrap()
    });
}
