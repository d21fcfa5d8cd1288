//! mmgen's side of the peer comparisons (`bench/pinocchio/run.sh`): draws the states, writes
//! them for the peer's harness (`q, q̇, q̈` per line, the robot's joint order, in the
//! description's coordinates), and times the emitted crate of ROBOT on them, each function
//! called as a user calls it once per state (the free function, which computes its own sines
//! and cosines, as the peers' functions do): `arm_torque` (the arm's rows of the inverse
//! dynamics, 3.8), `inverse_dynamics` (`H q̈ + C q̇ + g`, all N rows, what Pinocchio's RNEA
//! computes), `mass_matrix` (CRBA's) and `forward_dynamics` (ABA's, at τ = 0.5). Prints ns
//! per call and, for the cross-check, the first state's torques (`mmgen tau0`), then its mass
//! matrix (`mmgen h0`, row-major) and forward dynamics (`mmgen qdd0`).
//!
//! `cargo run --release -p mmgen-tests --example peer -- ROBOT STATES.csv`

mod timing;

use std::io::Write as _;
use std::process::ExitCode;
use timing::{states, time};

/// A function of the state `(q, q̇, q̈)` (or `(q, q̇, τ)`) with R values.
type OfState<const N: usize, const R: usize> = fn(&[f64; N], &[f64; N], &[f64; N]) -> [f64; R];

/// One robot's functions, as the emitted crate has them.
struct Functions<const N: usize, const M: usize> {
    arm_torque: OfState<N, M>,
    inverse_dynamics: OfState<N, N>,
    mass_matrix: fn(&[f64; N]) -> [[f64; N]; N],
    forward_dynamics: OfState<N, N>,
}

/// Writes the states to `path` and prints the times and the first state's torques.
fn run<const N: usize, const M: usize>(
    f: &Functions<N, M>,
    platform: bool,
    path: &str,
) -> ExitCode {
    let samples = states::<N>(1000, platform);
    let mut text = String::new();
    for (q, qd, qdd) in &samples {
        let row: Vec<String> = q
            .iter()
            .chain(qd)
            .chain(qdd)
            .map(|x| format!("{x:.17e}"))
            .collect();
        text.push_str(&row.join(","));
        text.push('\n');
    }
    if let Err(e) = std::fs::write(path, text) {
        eprintln!("error: cannot write {path}: {e}");
        return ExitCode::from(2);
    }
    let tau = [0.5; N];
    let mut out = std::io::stdout().lock();
    let rows = [
        (
            "arm_torque",
            time(&samples, |(q, qd, qdd)| (f.arm_torque)(q, qd, qdd)),
        ),
        (
            "inverse_dynamics",
            time(&samples, |(q, qd, qdd)| (f.inverse_dynamics)(q, qd, qdd)),
        ),
        (
            "mass_matrix",
            time(&samples, |(q, _, _)| (f.mass_matrix)(q)),
        ),
        (
            "forward_dynamics",
            time(&samples, |(q, qd, _)| (f.forward_dynamics)(q, qd, &tau)),
        ),
    ];
    for (name, ns) in rows {
        let _ = writeln!(out, "mmgen {name:16} {ns:9.1} ns");
    }
    let (q, qd, qdd) = &samples[0];
    let t0 = (f.inverse_dynamics)(q, qd, qdd);
    let _ = writeln!(
        out,
        "mmgen tau0 {}",
        t0.map(|x| format!("{x:.17e}")).join(" ")
    );
    // Also the first state's mass matrix (row-major) and forward dynamics, for the peer's
    // CRBA and ABA.
    let h0 = (f.mass_matrix)(q);
    let _ = writeln!(
        out,
        "mmgen h0 {}",
        h0.iter()
            .flatten()
            .map(|x| format!("{x:.17e}"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    let qdd0 = (f.forward_dynamics)(q, qd, &tau);
    let _ = writeln!(
        out,
        "mmgen qdd0 {}",
        qdd0.map(|x| format!("{x:.17e}")).join(" ")
    );
    ExitCode::SUCCESS
}

/// The robots of `robots/`, by name.
macro_rules! robots {
    ($robot:expr, $path:expr, $($name:ident),* $(,)?) => {
        match $robot {
            $(stringify!($name) => run(
                &Functions {
                    arm_torque: $name::arm_torque,
                    inverse_dynamics: $name::inverse_dynamics,
                    mass_matrix: $name::mass_matrix,
                    forward_dynamics: $name::forward_dynamics,
                },
                $name::P > 0,
                $path,
            ),)*
            other => {
                eprintln!("error: no robot {other:?}; one of: {}", [$(stringify!($name)),*].join(", "));
                ExitCode::from(2)
            }
        }
    };
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [robot, path] = args.as_slice() else {
        eprintln!("usage: peer ROBOT STATES.csv");
        return ExitCode::from(2);
    };
    each_robot!(robots, robot.as_str(), path)
}
