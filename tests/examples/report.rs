//! The README's report of the emitted code: per robot in `robots/` and per emitted function,
//! the operation counts (mmgen's own, as `mmgen stats` prints them) and the ns per call of the
//! free function (which computes its own sines and cosines) on 1000 random states, the median
//! of 15 rounds; also `State::new` and `forward_dynamics`.
//!
//! `cargo run --release -p mmgen-tests --example report` prints the tables;
//! `… -- --write README.md` replaces the README's text between `<!-- report:begin -->` and
//! `<!-- report:end -->` with them. Times depend on the machine and its load; the counts do not.

mod timing;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use timing::{states, time};

const BEGIN: &str = "<!-- report:begin -->";
const END: &str = "<!-- report:end -->";

/// ns per call of every function of one emitted crate.
macro_rules! timings {
    ($k:ident $(, $p:expr)?) => {{
        let s = states::<{ $k::N }>(1000, $k::P > 0);
        let tau = [0.5; $k::N];
        vec![
            ("State::new", time(&s, |(q, _, _)| $k::State::new(q))),
            (
                "forward_kinematics",
                time(&s, |(q, _, _)| $k::forward_kinematics(q)),
            ),
            ("tool_rotation", time(&s, |(q, _, _)| $k::tool_rotation(q))),
            ("jacobian", time(&s, |(q, _, _)| $k::jacobian(q))),
            (
                "jacobian_dot_qd",
                time(&s, |(q, qd, _)| $k::jacobian_dot_qd(q, qd)),
            ),
            (
                "jacobian_dot",
                time(&s, |(q, qd, _)| $k::jacobian_dot(q, qd)),
            ),
            ("arm_base", time(&s, |(q, _, _)| $k::arm_base(q))),
            (
                "arm_base_jacobian",
                time(&s, |(q, _, _)| $k::arm_base_jacobian(q)),
            ),
            (
                "arm_base_dot_qd",
                time(&s, |(q, qd, _)| $k::arm_base_dot_qd(q, qd)),
            ),
            ("h_pm", time(&s, |(q, _, _)| $k::h_pm(q $(, $p)?))),
            ("h_m", time(&s, |(q, _, _)| $k::h_m(q $(, $p)?))),
            ("c_pmm", time(&s, |(q, qd, _)| $k::c_pmm(q, qd $(, $p)?))),
            ("c_pmm_qd", time(&s, |(q, qd, _)| $k::c_pmm_qd(q, qd $(, $p)?))),
            ("g_m", time(&s, |(q, _, _)| $k::g_m(q $(, $p)?))),
            (
                "arm_torque",
                time(&s, |(q, qd, qdd)| $k::arm_torque(q, qd, qdd $(, $p)?)),
            ),
            ("mass_matrix", time(&s, |(q, _, _)| $k::mass_matrix(q $(, $p)?))),
            (
                "mass_matrix_dot",
                time(&s, |(q, qd, _)| $k::mass_matrix_dot(q, qd $(, $p)?)),
            ),
            ("coriolis_qd", time(&s, |(q, qd, _)| $k::coriolis_qd(q, qd $(, $p)?))),
            ("gravity", time(&s, |(q, _, _)| $k::gravity(q $(, $p)?))),
            (
                "inverse_dynamics",
                time(&s, |(q, qd, qdd)| $k::inverse_dynamics(q, qd, qdd $(, $p)?)),
            ),
            (
                "forward_dynamics",
                time(&s, |(q, qd, _)| $k::forward_dynamics(q, qd, &tau $(, $p)?)),
            ),
        ]
    }};
}

/// One crate's ns per call, by function.
type Timings = Vec<(&'static str, f64)>;

/// The robots' names.
macro_rules! list {
    ($($k:ident),*) => {
        [$(stringify!($k)),*]
    };
}

/// Each robot's name and its crate's timings.
macro_rules! all_timings {
    ($($k:ident),*) => {
        vec![$((stringify!($k), timings!($k))),*]
    };
}

/// The robots of `robots/`, each with its crate's timings; an error when the list of crates
/// and the directory differ (a robot added without its crate here would go unreported).
fn robots() -> Result<Vec<(&'static str, Timings)>, String> {
    let dir = root().join("robots");
    let mut on_disk: Vec<String> = std::fs::read_dir(&dir)
        .map_err(|e| format!("cannot read {}: {e}", dir.display()))?
        .filter_map(|e| {
            let name = e.ok()?.file_name().into_string().ok()?;
            name.strip_suffix(".toml").map(str::to_owned)
        })
        .collect();
    on_disk.sort();
    let mut listed: Vec<&str> = each_robot!(list).to_vec();
    listed.push(RUNTIME);
    listed.sort_unstable();
    if on_disk != listed {
        return Err(format!(
            "robots/ holds {on_disk:?} but the report times {listed:?}: add the crate to each_robot! (tests/examples/timing/mod.rs)"
        ));
    }
    let mut all = each_robot!(all_timings);
    // Its free dynamics functions take the base parameters: the description's, hidden from
    // the optimiser so that they do not fold back into constants.
    let parameters = std::hint::black_box(xr4000_arm4_runtime::Parameters::DESCRIPTION);
    all.push((RUNTIME, timings!(xr4000_arm4_runtime, &parameters)));
    Ok(all)
}

/// The robot generated with runtime parameters (`[model] parameters = "runtime"`).
const RUNTIME: &str = "xr4000_arm4_runtime";

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The target's vector and FMA features, as this build was compiled.
fn target() -> String {
    let features = [
        ("sse2", cfg!(target_feature = "sse2")),
        ("avx", cfg!(target_feature = "avx")),
        ("avx2", cfg!(target_feature = "avx2")),
        ("fma", cfg!(target_feature = "fma")),
        ("avx512f", cfg!(target_feature = "avx512f")),
    ];
    let on: Vec<&str> = features.iter().filter(|f| f.1).map(|f| f.0).collect();
    format!(
        "{} with {}; sines {}",
        std::env::consts::ARCH,
        if on.is_empty() {
            "no vector features".to_owned()
        } else {
            on.join(", ")
        },
        if mmgen_runtime::trig::KERNEL {
            "by the vectorised kernel"
        } else {
            "by libm, per angle"
        }
    )
}

fn report() -> Result<String, String> {
    let mut out = String::new();
    let mut summary = String::new();
    let mut details = String::new();
    let _ = writeln!(
        summary,
        "| robot | n | `arm_torque` mul / add (fma) | sin_cos | ns | `inverse_dynamics` mul / add (fma) | ns | `mass_matrix` ns | `forward_dynamics` ns |\n|---|---|---|---|---|---|---|---|---|"
    );
    for (name, times) in robots()? {
        let path = root().join("robots").join(format!("{name}.toml"));
        let robot = mmgen::Robot::from_path(&path).map_err(|e| format!("{name}: {e}"))?;
        let generated = mmgen::codegen::generate(&robot, &format!("robots/{name}.toml"))
            .map_err(|e| format!("{name}: {e}"))?;
        let ns = |f: &str| times.iter().find(|t| t.0 == f).map_or(f64::NAN, |t| t.1);
        let count = |f: &str| generated.stats.iter().find(|s| s.id.name() == f);
        let ops = |f: &str| {
            count(f).map_or(String::new(), |s| {
                let c = &s.standalone;
                format!("{} / {} ({})", c.mul, c.add, c.fused)
            })
        };
        let _ = writeln!(
            summary,
            "| {name} | {} | {} | {} | {:.0} | {} | {:.0} | {:.0} | {:.0} |",
            robot.n(),
            ops("arm_torque"),
            count("arm_torque").map_or(0, |s| s.standalone.trig),
            ns("arm_torque"),
            ops("inverse_dynamics"),
            ns("inverse_dynamics"),
            ns("mass_matrix"),
            ns("forward_dynamics"),
        );
        let _ = writeln!(
            details,
            "<details><summary>{name}: every function</summary>\n\n| function | mul | add | fma | neg | sin_cos | ns/call |\n|---|---|---|---|---|---|---|"
        );
        for (f, t) in &times {
            match count(f) {
                Some(s) => {
                    let c = &s.standalone;
                    let zero = if s.zero { " (zero)" } else { "" };
                    let _ = writeln!(
                        details,
                        "| `{f}`{zero} | {} | {} | {} | {} | {} | {t:.1} |",
                        c.mul, c.add, c.fused, c.neg, c.trig
                    );
                }
                None => {
                    let _ = writeln!(details, "| `{f}` | | | | | | {t:.1} |");
                }
            }
        }
        let _ = writeln!(details, "\n</details>\n");
    }
    let _ = writeln!(
        out,
        "Measured by `cargo run --release -p mmgen-tests --example report` ({}; the free \
         functions, 1000 random states, median of 15 rounds; counts of the free function, \
         `fma` the multiply-add pairs among the multiplications and additions):\n",
        target()
    );
    out.push_str(&summary);
    out.push('\n');
    out.push_str(&details);
    Ok(out)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let write = match args.as_slice() {
        [] => None,
        [flag, path] if flag == "--write" => Some(PathBuf::from(path)),
        _ => {
            eprintln!("usage: report [--write README.md]");
            return ExitCode::from(2);
        }
    };
    let text = match report() {
        Ok(text) => text,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let Some(path) = write else {
        print!("{text}");
        return ExitCode::SUCCESS;
    };
    let readme = match std::fs::read_to_string(&path) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
    };
    let (Some(begin), Some(end)) = (readme.find(BEGIN), readme.find(END)) else {
        eprintln!(
            "error: {} has no `{BEGIN}` … `{END}` section",
            path.display()
        );
        return ExitCode::FAILURE;
    };
    if end < begin {
        eprintln!("error: {}: `{END}` before `{BEGIN}`", path.display());
        return ExitCode::FAILURE;
    }
    let updated = format!("{}{BEGIN}\n{text}{}", &readme[..begin], &readme[end..]);
    if let Err(e) = std::fs::write(&path, updated) {
        eprintln!("error: cannot write {}: {e}", path.display());
        return ExitCode::FAILURE;
    }
    eprintln!("updated {}", path.display());
    ExitCode::SUCCESS
}
