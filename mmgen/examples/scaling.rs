//! Prints the term counts of the derived models for the scaling series and the PUMA, to put
//! beside the derivation benchmarks: `cargo run --release -p mmgen --example scaling`.

use mmgen::{
    Coordinates, Expr, FullModel, Kinematics, Matrix, PTransform, ReducedModel, Robot, Span, Symbol,
};

#[path = "../benches/support/planar.rs"]
mod planar;

fn terms(m: &Matrix) -> usize {
    m.iter().flatten().map(Expr::term_count).sum()
}

fn vterms(v: &[Expr]) -> usize {
    v.iter().map(Expr::term_count).sum()
}

fn report(name: &str, robot: &Robot) {
    let t = std::time::Instant::now();
    let reduced = PTransform::new(robot).reduced(&ReducedModel::derive(robot, Symbol::Christoffel));
    let t_reduced = t.elapsed();
    let t = std::time::Instant::now();
    let full = FullModel::derive(
        robot,
        &Kinematics::new(robot, Span::Whole, Coordinates::Robot),
        Symbol::Christoffel,
    );
    let t_full = t.elapsed();
    println!(
        "{name:<16} {:>2} {:>2} | {:>6} {:>6} {:>6} {:>4} | {:>6} {:>6} {:>5} | {:>10.2?} {:>10.2?}",
        robot.n(),
        robot.m(),
        terms(&reduced.h_pm),
        terms(&reduced.h_m),
        vterms(&reduced.c_pmm_qd),
        vterms(&reduced.g_m),
        terms(&full.h),
        vterms(&full.c_qd),
        vterms(&full.g),
        t_reduced,
        t_full,
    );
}

fn main() {
    println!(
        "terms: reduced H_pm, H_m, C_pmm q̇, g_m | full H, C q̇, g | one-shot time reduced, full"
    );
    println!(
        "{:<16} {:>2} {:>2} | {:>6} {:>6} {:>6} {:>4} | {:>6} {:>6} {:>5} |",
        "robot", "n", "m", "H_pm", "H_m", "Cq̇", "g_m", "H", "Cq̇", "g"
    );
    for m in 2..=10 {
        let robot = Robot::from_toml("planar", &planar::planar_arm(m)).unwrap();
        report(&format!("planar m={m}"), &robot);
    }
    for name in ["xr4000_arm4", "puma560_xr4000"] {
        let path = format!("{}/../robots/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        report(
            name,
            &mmgen::Robot::from_path(std::path::Path::new(&path)).unwrap(),
        );
    }
}
