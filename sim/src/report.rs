//! What a scenario leaves behind: CSV of every run, its figures, a summary, the AIAE table
//! (5.3) beside the thesis's numbers, and the limits table of the generic limits run.

use crate::generic::Generic;
use crate::geometry;
use crate::linalg::norm;
use crate::plant::Load;
use crate::plot::{self, Overlay, View};
use crate::robot::Robot;
use crate::run::{Log, Sample};
use crate::scenarios::{self, Scenario};
use crate::trajectory::Task;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The files every scenario writes: a CSV per run, the task error against time, the top view
/// with the robot at `times`, the force when there is one.
fn write_common<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    dir: &Path,
    (name, about): (&str, &str),
    logs: &[Log<R, N, P, M, T>],
    (times, has_force): (&[f64], bool),
    overlay: &dyn Fn(&Log<R, N, P, M, T>, &Sample<N, P>) -> Overlay,
) -> Result<Vec<PathBuf>, String>
where
    R: Robot<N, P, M, T>,
{
    let mut files = Vec::new();
    for log in logs {
        crate::csv::write(dir, log).map_err(|e| format!("{}: {e}", dir.display()))?;
        files.push(dir.join(format!("{}.csv", log.setup.name)));
    }
    let error = dir.join(format!("{name}-error.png"));
    plot::error(&error, &format!("{name}: task error, {about}"), logs)?;
    files.push(error);
    let top = dir.join(format!("{name}-top.png"));
    let listed: Vec<String> = times.iter().map(|t| format!("{t}")).collect();
    let title = format!("{name}: top view, robot at t = {} s", listed.join(", "));
    plot::path_view(&top, &title, logs, View::Top, times, overlay)?;
    files.push(top);
    if has_force {
        let force = dir.join(format!("{name}-force.png"));
        plot::force(
            &force,
            &format!("{name}: external force on the robot"),
            logs,
        )?;
        files.push(force);
    }
    Ok(files)
}

/// The thesis arm and the forces on its links, drawn at a snapshot of the top view.
fn thesis_overlay(log: &scenarios::Log, s: &scenarios::Sample) -> Overlay {
    let mut arm = vec![(s.q[0], s.q[1])];
    arm.extend(geometry::joints(&s.q).iter().map(|p| (p[0], p[1])));
    let arrows = log
        .setup
        .loads
        .iter()
        .filter_map(|load| match *load {
            Load::Force { point, force, from } if s.t >= from => {
                let p = geometry::position(&s.q, point);
                Some(plot::arrow((p[0], p[1]), [force[0], force[1], 0.0]))
            }
            _ => None,
        })
        .collect();
    Overlay { arm, arrows }
}

/// Writes the runs' CSV files and the chapter-5 scenario's figures into `dir`; returns the
/// files.
pub fn write(
    dir: &Path,
    scenario: Scenario,
    logs: &[scenarios::Log],
) -> Result<Vec<PathBuf>, String> {
    write_common(
        dir,
        (scenario.name(), scenario.about()),
        logs,
        (&scenario.snapshots(), scenario.has_force()),
        &thesis_overlay,
    )
}

/// Writes the runs' CSV files and the generic scenario's figures into `dir`: besides those of
/// every scenario, the side view (x–z) for a spatial tool point, the orientation error for an
/// oriented task, and the arm's joints against their limits.
pub fn write_generic<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    dir: &Path,
    scenario: Generic,
    logs: &[Log<R, N, P, M, T>],
) -> Result<Vec<PathBuf>, String>
where
    R: Robot<N, P, M, T>,
{
    let name = scenario.name();
    let times = scenario.snapshots();
    // The arm as the line from the platform's centre to the tool.
    let reach = |_: &Log<R, N, P, M, T>, s: &Sample<N, P>| Overlay {
        arm: vec![(s.q[0], s.q[1]), (s.x[0], s.x[1])],
        arrows: Vec::new(),
    };
    let mut files = write_common(
        dir,
        (name, scenario.about()),
        logs,
        (&times, scenario.has_force()),
        &reach,
    )?;
    if R::Pose::POINT == 3 {
        let side = dir.join(format!("{name}-side.png"));
        let title = format!("{name}: side view (x–z), tool and reference");
        plot::path_view(&side, &title, logs, View::Side, &[], &|_, _| {
            Overlay::default()
        })?;
        files.push(side);
    }
    if R::Pose::ORIENTED {
        let path = dir.join(format!("{name}-orientation.png"));
        plot::orientation(&path, &format!("{name}: orientation error"), logs)?;
        files.push(path);
    }
    let path = dir.join(format!("{name}-joints.png"));
    let title = format!("{name}: {} arm joints, limits dashed", R::NAME);
    plot::joints(&path, &title, logs)?;
    files.push(path);
    Ok(files)
}

/// The platform's net displacement and the length of its path, m.
fn platform_travel<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    log: &Log<R, N, P, M, T>,
) -> (f64, f64) {
    let (first, last) = (&log.samples[0], log.last());
    let net = norm([last.q[0] - first.q[0], last.q[1] - first.q[1]]);
    let path = log
        .samples
        .windows(2)
        .map(|w| norm([w[1].q[0] - w[0].q[0], w[1].q[1] - w[0].q[1]]))
        .sum();
    (net, path)
}

/// The largest |external force| over the run, N.
fn peak_force<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    log: &Log<R, N, P, M, T>,
) -> f64 {
    log.samples
        .iter()
        .map(|s| norm(s.force))
        .fold(0.0, f64::max)
}

/// One line per run: AIAE, largest error, where the platform ended up, the force at the end.
#[must_use]
pub fn summary(scenario: Scenario, logs: &[scenarios::Log]) -> String {
    let mut out = format!("{} — {}\n", scenario.name(), scenario.about());
    for log in logs {
        let (net, path) = platform_travel(log);
        let _ = write!(
            out,
            "  {:12} AIAE {:>10}   max |e| {:7.2} mm   platform net {:5.3} m, path {:5.3} m   |F| peak {:6.1} N, at end {:6.1} N",
            log.setup.scheme.name(),
            format_mm(log.aiae()),
            log.max_error() * 1e3,
            net,
            path,
            peak_force(log),
            norm(log.last().force),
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

/// One line per run of a generic scenario on `R`: AIAE and largest position error, the
/// largest orientation error (oriented tasks), the platform's travel, the peak force, the
/// obstacle's closest approach, a safe hold or an early stop; then, for the limits run, the
/// limits table.
#[must_use]
pub fn summary_generic<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    scenario: Generic,
    logs: &[Log<R, N, P, M, T>],
) -> String
where
    R: Robot<N, P, M, T>,
{
    let mut out = format!(
        "{} on {} — {}\n",
        scenario.name(),
        R::NAME,
        scenario.about()
    );
    for log in logs {
        let (net, path) = platform_travel(log);
        let _ = write!(
            out,
            "  {:15} AIAE {:>10}   max |e| {:7.2} mm",
            log.setup.legend,
            format_mm(log.aiae()),
            log.max_error() * 1e3,
        );
        if R::Pose::ORIENTED {
            let worst = log
                .samples
                .iter()
                .map(|s| s.orientation_error.abs())
                .fold(0.0, f64::max);
            let _ = write!(out, "   max orientation error {:8.4}°", worst.to_degrees());
        }
        let _ = write!(
            out,
            "   platform net {net:5.3} m, path {path:5.3} m   |F| peak {:5.1} N",
            peak_force(log)
        );
        if let Some(clearance) = closest_approach(log) {
            let _ = write!(out, "   obstacle at least {clearance:5.3} m from the ring");
        }
        if log.setup.config.limits.any() {
            // The overshoot on the realistic plant, every RK4 step: the worst of any arm joint.
            let uses = limit_use(log);
            let worst = |f: fn(&JointLimitUse) -> f64| uses.iter().map(f).fold(0.0, f64::max);
            let _ = write!(
                out,
                "   past a limit {:.1} µrad (µm), |q̇|/limit {:.3}, |τ|/limit {:.3}",
                1e6 * worst(|u| u.past_lower.max(u.past_upper)),
                worst(|u| u.speed_ratio),
                worst(|u| u.torque_ratio),
            );
            let active = log.samples.iter().filter(|s| s.limits.any()).count();
            let scale = log
                .samples
                .iter()
                .map(|s| s.limits.task_scale)
                .fold(1.0, f64::min);
            let _ = write!(
                out,
                "   limits active {:4.1} % of periods, task scale ≥ {scale:.3}",
                100.0 * active as f64 / log.samples.len().max(1) as f64
            );
        }
        if let Some((t, fault)) = log.samples.iter().find_map(|s| s.fault.map(|f| (s.t, f))) {
            let _ = write!(out, "   safe hold from t = {t:.2} s: {fault:?}");
        }
        if let Some(stop) = &log.stop {
            let _ = write!(out, "   {stop}");
        }
        out.push('\n');
    }
    if scenario == Generic::Limits {
        for log in logs {
            out.push_str(&limits_table(log));
        }
    }
    out
}

/// The closest any sensed obstacle came to the platform's sensor ring over the run, m (`None`
/// without obstacles); negative inside the ring.
#[must_use]
pub fn closest_approach<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    log: &Log<R, N, P, M, T>,
) -> Option<f64>
where
    R: Robot<N, P, M, T>,
{
    log.setup.obstacles.iter().fold(None, |worst, o| {
        let nearest = log
            .samples
            .iter()
            .map(|s| norm([o[0] - s.q[0], o[1] - s.q[1]]) - R::PLATFORM_RADIUS)
            .fold(f64::INFINITY, f64::min);
        Some(worst.map_or(nearest, |w: f64| w.min(nearest)))
    })
}

/// How far a run took each joint past its position limits and how close to its velocity and
/// torque limits, from [`Log::extremes`] (every RK4 step): per joint, the worst overshoot past
/// the lower and the upper limit (rad or m, 0 within them), and the largest |q̇| and |τ| over
/// their limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimitUse {
    /// The joint, 0-based in `q`.
    pub joint: usize,
    /// How far below its lower limit it went (0 if never).
    pub past_lower: f64,
    /// How far above its upper limit it went (0 if never).
    pub past_upper: f64,
    /// max |q̇| / its velocity limit (0 without one).
    pub speed_ratio: f64,
    /// max |τ| / its torque limit (0 without one).
    pub torque_ratio: f64,
}

/// [`JointLimitUse`] of every arm joint of a run.
#[must_use]
pub fn limit_use<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    log: &Log<R, N, P, M, T>,
) -> Vec<JointLimitUse>
where
    R: Robot<N, P, M, T>,
{
    let x = &log.extremes;
    let ratio = |value: f64, limit: f64| {
        if limit.is_finite() {
            value / limit
        } else {
            0.0
        }
    };
    (P..N)
        .map(|joint| JointLimitUse {
            joint,
            past_lower: (R::LOWER_LIMITS[joint] - x.q_min[joint]).max(0.0),
            past_upper: (x.q_max[joint] - R::UPPER_LIMITS[joint]).max(0.0),
            speed_ratio: ratio(x.speed[joint], R::VELOCITY_LIMITS[joint]),
            torque_ratio: ratio(x.torque[joint], R::TORQUE_LIMITS[joint]),
        })
        .collect()
}

/// The limits table of a run: per arm joint its limits, the range it covered, the overshoot
/// past each limit, and the largest speed and torque over their limits.
#[must_use]
pub fn limits_table<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    log: &Log<R, N, P, M, T>,
) -> String
where
    R: Robot<N, P, M, T>,
{
    let mut out = format!(
        "  {}: joint limits, measured on every RK4 step (rad or m; past a limit in µrad or µm)\n    joint     lower     upper     min q     max q  past lower  past upper  |q̇|/limit  |τ|/limit\n",
        log.setup.name
    );
    let number = |v: f64| {
        if v.is_finite() {
            format!("{v:9.3}")
        } else {
            format!("{:>9}", "none")
        }
    };
    let x = &log.extremes;
    for u in limit_use(log) {
        let j = u.joint;
        let _ = writeln!(
            out,
            "    q{:<4} {} {} {} {}  {:10.1}  {:10.1}  {:9.3}  {:9.3}",
            j + 1,
            number(R::LOWER_LIMITS[j]),
            number(R::UPPER_LIMITS[j]),
            number(x.q_min[j]),
            number(x.q_max[j]),
            1e6 * u.past_lower,
            1e6 * u.past_upper,
            u.speed_ratio,
            u.torque_ratio,
        );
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
pub fn table_logs<'a>(
    small: &'a [scenarios::Log],
    large: &'a [scenarios::Log],
    obstacles: &'a [scenarios::Log],
) -> [&'a scenarios::Log; 6] {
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
pub fn aiae_table(rows: &[&scenarios::Log; 6]) -> String {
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
