//! What a scenario leaves behind: CSV of every run, its figures, a summary, and the AIAE
//! table (5.3) beside the thesis's numbers.

use crate::linalg::norm;
use crate::run::Log;
use crate::scenarios::Scenario;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Writes the runs' CSV files and the scenario's figures into `dir`; returns the files.
pub fn write(dir: &Path, scenario: Scenario, logs: &[Log]) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for log in logs {
        crate::csv::write(dir, log).map_err(|e| format!("{}: {e}", dir.display()))?;
        files.push(dir.join(format!("{}.csv", log.setup.name)));
    }
    let name = scenario.name();
    let error = dir.join(format!("{name}-error.png"));
    crate::plot::error(
        &error,
        &format!("{name}: task error, {}", scenario.about()),
        logs,
    )?;
    files.push(error);
    let top = dir.join(format!("{name}-top.png"));
    let times: Vec<String> = scenario
        .snapshots()
        .iter()
        .map(|t| format!("{t}"))
        .collect();
    let title = format!("{name}: top view, robot at t = {} s", times.join(", "));
    crate::plot::top_view(&top, &title, logs, &scenario.snapshots())?;
    files.push(top);
    if scenario.has_force() {
        let force = dir.join(format!("{name}-force.png"));
        crate::plot::force(
            &force,
            &format!("{name}: external force on the robot"),
            logs,
        )?;
        files.push(force);
    }
    Ok(files)
}

/// One line per run: AIAE, largest error, where the platform ended up, the force at the end.
#[must_use]
pub fn summary(scenario: Scenario, logs: &[Log]) -> String {
    let mut out = format!("{} — {}\n", scenario.name(), scenario.about());
    for log in logs {
        let (first, last) = (&log.samples[0], log.last());
        let net = norm([last.q[0] - first.q[0], last.q[1] - first.q[1]]);
        let path: f64 = log
            .samples
            .windows(2)
            .map(|w| norm([w[1].q[0] - w[0].q[0], w[1].q[1] - w[0].q[1]]))
            .sum();
        let peak = log
            .samples
            .iter()
            .map(|s| norm(s.force))
            .fold(0.0, f64::max);
        let _ = write!(
            out,
            "  {:12} AIAE {:>10}   max |e| {:7.2} mm   platform net {:5.3} m, path {:5.3} m   |F| peak {:6.1} N, at end {:6.1} N",
            log.setup.scheme.name(),
            format_mm(log.aiae()),
            log.max_error() * 1e3,
            net,
            path,
            peak,
            norm(last.force),
        );
        if log.setup.name.contains("obstacles-arm") {
            out.push_str("   (with the arm obstacle)");
        }
        if let Some(stop) = &log.stop {
            let _ = write!(out, "   {stop}");
        }
        out.push('\n');
    }
    out
}

fn format_mm(aiae: f64) -> String {
    if aiae.is_finite() {
        format!("{:.2} mm", aiae * 1e3)
    } else {
        "failed".into()
    }
}

/// The thesis's AIAE figures (5.2.2–5.2.3), m; `None` where it reports a failure.
pub const THESIS: [(&str, Option<f64>); 6] = [
    ("fixed-base arm, circle r = 0.15 m, T = 20 s", Some(7.5e-3)),
    ("mobile manipulator, same circle", Some(8.5e-3)),
    ("fixed-base arm, circle r = 0.50 m, T = 50 s", None),
    ("mobile manipulator, r = 0.50 m, T = 50 s", Some(7.5e-3)),
    ("... with obstacles near the platform", Some(9.0e-3)),
    (
        "... with obstacles near the platform and the arm",
        Some(6.0e-3),
    ),
];

/// The logs, in [`THESIS`] order, from the small-circle, large-circle and obstacles runs.
#[must_use]
pub fn table_logs<'a>(small: &'a [Log], large: &'a [Log], obstacles: &'a [Log]) -> [&'a Log; 6] {
    [
        &small[0],
        &small[1],
        &large[0],
        &large[1],
        &obstacles[0],
        &obstacles[1],
    ]
}

/// The AIAE table (5.3), ours beside the thesis's.
#[must_use]
pub fn aiae_table(rows: &[&Log; 6]) -> String {
    let mut out =
        String::from("AIAE (5.3)                                         thesis      here\n");
    for ((what, thesis), log) in THESIS.iter().zip(rows) {
        let theirs = thesis.map_or("fails".to_string(), |v| format!("{:.1} mm", v * 1e3));
        let ours = match &log.stop {
            Some(stop) => format!("fails: {stop}"),
            None => format!("{:.1} mm", log.aiae() * 1e3),
        };
        let _ = writeln!(out, "  {what:48} {theirs:>9}   {ours}");
    }
    out
}
