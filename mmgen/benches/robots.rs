//! Derivation time of every description in `robots/` (release): the whole model
//! ([`mmgen::codegen::Derived`]: task kinematics, reduced and full model) and the CLI's whole job
//! in memory (derive, emit and format every file).
//! Run with `cargo bench -p mmgen --bench robots`.

use divan::{Bencher, black_box};
use mmgen::Robot;

fn main() {
    divan::main();
}

/// Every description in `robots/`, by name.
const ROBOTS: &[&str] = &[
    "arm4_fixed",
    "planar2r_vertical",
    "puma560_xr4000",
    "scara_lift",
    "xr4000_arm4",
    "xr4000_arm4_relative",
];

fn load(name: &str) -> (Robot, String) {
    let source = format!("robots/{name}.toml");
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../");
    let text = std::fs::read_to_string(format!("{path}{source}")).expect("readable description");
    let robot = Robot::from_toml(&source, &text).expect("valid description");
    (robot, source)
}

#[divan::bench(args = ROBOTS, sample_count = 10)]
fn derive(b: Bencher, name: &str) {
    let (robot, _) = load(name);
    b.bench(|| mmgen::codegen::Derived::new(black_box(&robot)));
}

#[divan::bench(args = ROBOTS, sample_count = 10)]
fn generate(b: Bencher, name: &str) {
    let (robot, source) = load(name);
    b.bench(|| mmgen::codegen::generate(black_box(&robot), &source).unwrap());
}
