//! The thesis-style figures, drawn with plotters into PNG files, for any robot: signals
//! against time per run (task error, orientation error, force), the tool's path against the
//! reference seen from above (with the platform, and the thesis arm where it is drawn) and
//! from the side, and the arm's joints against their limits.

use crate::linalg::norm;
use crate::plant::Load;
use crate::robot::Robot;
use crate::run::{Log, Sample};
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

/// DejaVu Sans, compiled in (Bitstream Vera licence, `fonts/LICENSE-DejaVu.txt`), so text
/// renders without system fonts.
const FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// A plotting failure, as text.
pub type PlotError = String;

fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The font is compiled in and known to parse; a failure would show as missing text.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

const COLOURS: [RGBColor; 4] = [
    RGBColor(214, 39, 40),
    RGBColor(31, 119, 180),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
];
const BLUE: RGBColor = RGBColor(31, 119, 180);
const GREEN: RGBColor = RGBColor(44, 160, 44);
const RED: RGBColor = RGBColor(214, 39, 40);
const GREY: RGBColor = RGBColor(130, 130, 130);
const ORANGE: RGBColor = RGBColor(255, 127, 14);

fn label<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    log: &Log<R, N, P, M, T>,
) -> String {
    let mut text = log.setup.legend.clone();
    if let Some(stop) = &log.stop {
        text.push_str(&format!(" ({stop})"));
    }
    text
}

fn err<E: std::fmt::Debug>(e: E) -> PlotError {
    format!("{e:?}")
}

/// A signal of every run against time, one line per run.
///
/// When the runs' peaks differ by more than 20× the axis is logarithmic (values below a
/// thousandth of the largest peak are drawn at that floor), so that small errors beside a
/// large one stay visible.
pub fn time_series<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    path: &Path,
    title: &str,
    y_label: &str,
    logs: &[Log<R, N, P, M, T>],
    signal: impl Fn(&Sample<N, P>) -> f64,
) -> Result<(), PlotError> {
    register_font();
    let root = BitMapBackend::new(path, (1000, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let t_end = logs.iter().map(|l| l.setup.duration).fold(0.0, f64::max);
    let peaks: Vec<f64> = logs
        .iter()
        .map(|l| {
            l.samples
                .iter()
                .map(&signal)
                .filter(|v| v.is_finite())
                .fold(0.0, f64::max)
        })
        .collect();
    let y_max = peaks.iter().copied().fold(0.0, f64::max);
    let y_max = if y_max > 0.0 { y_max * 1.08 } else { 1.0 };
    let smallest = peaks
        .iter()
        .copied()
        .filter(|p| *p > 0.0)
        .fold(f64::INFINITY, f64::min);
    let mut builder = ChartBuilder::on(&root);
    builder
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(70);
    let labels: Vec<String> = logs.iter().map(label).collect();
    let series = |l: &Log<R, N, P, M, T>| -> Vec<(f64, f64)> {
        let every = l.samples.len().div_ceil(4000).max(1);
        l.samples
            .iter()
            .step_by(every)
            .map(|s| (s.t, signal(s)))
            .collect()
    };
    let lines_of: Vec<Vec<(f64, f64)>> = logs.iter().map(series).collect();
    if smallest.is_finite() && y_max > 20.0 * smallest {
        let floor = y_max * 1e-3;
        let mut chart = builder
            .build_cartesian_2d(0.0..t_end, (floor..y_max).log_scale())
            .map_err(err)?;
        let floored: Vec<Vec<(f64, f64)>> = lines_of
            .iter()
            .map(|l| l.iter().map(|&(t, v)| (t, v.max(floor))).collect())
            .collect();
        lines(
            &mut chart,
            &format!("{y_label}, log scale (floor: peak/1000)"),
            &floored,
            &labels,
            SeriesLabelPosition::LowerRight,
        )?;
    } else {
        let mut chart = builder
            .build_cartesian_2d(0.0..t_end, 0.0..y_max)
            .map_err(err)?;
        lines(
            &mut chart,
            y_label,
            &lines_of,
            &labels,
            SeriesLabelPosition::UpperRight,
        )?;
    }
    root.present().map_err(err)
}

/// Axes, one line per run and the legend, on a linear or a logarithmic y axis.
fn lines<'a, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'a>, Cartesian2d<RangedCoordf64, Y>>,
    y_label: &str,
    series: &[Vec<(f64, f64)>],
    labels: &[String],
    legend: SeriesLabelPosition,
) -> Result<(), PlotError>
where
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(y_label)
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(err)?;
    for (i, (points, text)) in series.iter().zip(labels).enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(
                points.iter().copied(),
                colour.stroke_width(2),
            ))
            .map_err(err)?
            .label(text.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
            });
    }
    chart
        .configure_series_labels()
        .position(legend)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()
        .map_err(err)
}

/// The task position error |e| in mm against time.
pub fn error<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    path: &Path,
    title: &str,
    logs: &[Log<R, N, P, M, T>],
) -> Result<(), PlotError> {
    time_series(path, title, "|e| [mm]", logs, |s| norm(s.error()) * 1e3)
}

/// The orientation error's magnitude in degrees against time: the angle of the rotation
/// error, or the wrapped heading error's.
pub fn orientation<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    path: &Path,
    title: &str,
    logs: &[Log<R, N, P, M, T>],
) -> Result<(), PlotError> {
    time_series(path, title, "orientation error [°]", logs, |s| {
        s.orientation_error.abs().to_degrees()
    })
}

/// Signed signals against one time axis (the identification's torque residuals), one line
/// each, on a linear axis symmetric about zero.
pub fn signals(
    path: &Path,
    title: &str,
    y_label: &str,
    t: &[f64],
    series: &[(String, Vec<f64>)],
) -> Result<(), PlotError> {
    register_font();
    let root = BitMapBackend::new(path, (1000, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let t_end = t.last().copied().unwrap_or(1.0);
    let peak = series
        .iter()
        .flat_map(|(_, v)| v.iter())
        .filter(|v| v.is_finite())
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let y_max = if peak > 0.0 { peak * 1.08 } else { 1.0 };
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, -y_max..y_max)
        .map_err(err)?;
    let lines_of: Vec<Vec<(f64, f64)>> = series
        .iter()
        .map(|(_, v)| t.iter().copied().zip(v.iter().copied()).collect())
        .collect();
    let labels: Vec<String> = series.iter().map(|(l, _)| l.clone()).collect();
    lines(
        &mut chart,
        y_label,
        &lines_of,
        &labels,
        SeriesLabelPosition::UpperRight,
    )?;
    root.present().map_err(err)
}

/// The external force's magnitude against time.
pub fn force<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    path: &Path,
    title: &str,
    logs: &[Log<R, N, P, M, T>],
) -> Result<(), PlotError> {
    time_series(path, title, "|F| [N]", logs, |s| norm(s.force))
}

/// Which plane a path view shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// From above: world x–y, with the platform.
    Top,
    /// From the side: world x–z, the tool only.
    Side,
}

impl View {
    /// The world axes (0 = x, 1 = y, 2 = z) drawn across and up.
    fn axes(self) -> (usize, usize) {
        match self {
            View::Top => (0, 1),
            View::Side => (0, 2),
        }
    }
}

/// What a robot-specific drawing adds to the top view at a snapshot: the arm as a polyline
/// and force arrows (tail, head), world x–y.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Overlay {
    /// The arm: base, then each joint, m.
    pub arm: Vec<(f64, f64)>,
    /// Forces drawn as arrows from tail to head, m.
    pub arrows: Vec<[(f64, f64); 2]>,
}

/// A path view per run, side by side, at equal scales: the reference (blue), the tool path
/// (green) and, from above, the platform-centre path (grey), the sensed obstacles (dots), the
/// contacts, and the robot at the given times: platform outline and heading, the forces on
/// the tool, and what `overlay` adds (the thesis arm).
pub fn path_view<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    path: &Path,
    title: &str,
    logs: &[Log<R, N, P, M, T>],
    view: View,
    times: &[f64],
    overlay: &dyn Fn(&Log<R, N, P, M, T>, &Sample<N, P>) -> Overlay,
) -> Result<(), PlotError>
where
    R: Robot<N, P, M, T>,
{
    register_font();
    let (a, b) = view.axes();
    let top = view == View::Top;
    let width = 560 * logs.len() as u32;
    let root = BitMapBackend::new(path, (width.max(760), 640)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
    let panels = root.split_evenly((1, logs.len().max(1)));
    let radius = R::PLATFORM_RADIUS;
    for (panel, log) in panels.iter().zip(logs) {
        let reference_at = |i: u32, of: u32| {
            let p = log
                .setup
                .trajectory
                .at(log.setup.duration * f64::from(i) / f64::from(of))
                .p;
            (p[a], p[b])
        };
        let mut points: Vec<(f64, f64)> = (0..=200).map(|i| reference_at(i, 200)).collect();
        for s in &log.samples {
            points.push((s.x[a], s.x[b]));
            points.push((s.r[a], s.r[b]));
            if top {
                points.push((s.q[0], s.q[1]));
            }
        }
        let pad = if top { radius + 0.15 } else { 0.05 };
        let (x0, x1, y0, y1) = points.iter().fold(
            (
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ),
            |(x0, x1, y0, y1), &(x, y)| (x0.min(x), x1.max(x), y0.min(y), y1.max(y)),
        );
        let (x0, x1, y0, y1) = (x0 - pad, x1 + pad, y0 - pad, y1 + pad);
        // Equal scales: the plotting area is about (panel width − 80) × (height − 110) pixels.
        let (w, h) = panel.dim_in_pixel();
        let aspect = (f64::from(w) - 80.0) / (f64::from(h) - 110.0);
        let half_y = (0.5 * (y1 - y0)).max(0.5 * (x1 - x0) / aspect);
        let half = half_y * aspect;
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        let mut chart = ChartBuilder::on(panel)
            .caption(label(log), ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(cx - half..cx + half, cy - half_y..cy + half_y)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("x [m]")
            .y_desc(if top { "y [m]" } else { "z [m]" })
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(err)?;
        let every = log.samples.len().div_ceil(3000).max(1);
        // The whole reference, also where a run stopped early.
        chart
            .draw_series(LineSeries::new(
                (0..=2000).map(|i| reference_at(i, 2000)),
                BLUE.stroke_width(2),
            ))
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                log.samples.iter().step_by(every).map(|s| (s.x[a], s.x[b])),
                GREEN.stroke_width(2),
            ))
            .map_err(err)?;
        if !top {
            continue;
        }
        chart
            .draw_series(LineSeries::new(
                log.samples.iter().step_by(every).map(|s| (s.q[0], s.q[1])),
                GREY.stroke_width(1),
            ))
            .map_err(err)?;
        chart
            .draw_series(
                log.setup
                    .obstacles
                    .iter()
                    .map(|o| Circle::new((o[0], o[1]), 3, BLACK.filled())),
            )
            .map_err(err)?;
        draw_contacts(&mut chart, &log.setup.loads)?;
        let t_last = log.samples.last().map_or(0.0, |s| s.t);
        for (k, &t) in times.iter().enumerate() {
            let Some(s) = log.samples.iter().find(|s| s.t >= t.min(t_last)) else {
                continue;
            };
            let shade = if times.len() > 1 {
                0.35 + 0.65 * k as f64 / (times.len() - 1) as f64
            } else {
                1.0
            };
            draw_platform(&mut chart, &s.q, radius, shade)?;
            let mut extra = overlay(log, s);
            for load in &log.setup.loads {
                if let Load::Tool { force, from, until } = *load
                    && s.t >= from
                    && s.t < until
                {
                    extra.arrows.push(arrow((s.x[0], s.x[1]), force));
                }
            }
            let red = RED.mix(shade);
            if !extra.arm.is_empty() {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        extra.arm.clone(),
                        red.stroke_width(3),
                    )))
                    .map_err(err)?;
                chart
                    .draw_series(
                        extra
                            .arm
                            .iter()
                            .skip(1)
                            .map(|&p| Circle::new(p, 3, red.filled())),
                    )
                    .map_err(err)?;
            }
            for line in &extra.arrows {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        line.to_vec(),
                        ORANGE.stroke_width(3),
                    )))
                    .map_err(err)?;
            }
        }
    }
    root.present().map_err(err)
}

/// An arrow for the force `force` (N) acting at `at`, 2 cm per newton, world x–y.
#[must_use]
pub fn arrow(at: (f64, f64), force: [f64; 3]) -> [(f64, f64); 2] {
    [(at.0 - 0.02 * force[0], at.1 - 0.02 * force[1]), at]
}

type Chart<'a> = ChartContext<'a, BitMapBackend<'a>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The posts and surfaces of the loads, world x–y.
fn draw_contacts(chart: &mut Chart<'_>, loads: &[Load]) -> Result<(), PlotError> {
    for load in loads {
        match *load {
            Load::Post { centre, radius, .. } => {
                let ring = ring((centre[0], centre[1]), radius, 48);
                chart
                    .draw_series(std::iter::once(Polygon::new(ring, BLACK.mix(0.5).filled())))
                    .map_err(err)?;
            }
            Load::Surface { origin, normal, .. } => {
                let along = [-normal[1], normal[0]];
                let ends =
                    [-3.0, 3.0].map(|s| (origin[0] + s * along[0], origin[1] + s * along[1]));
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        ends.to_vec(),
                        BLACK.stroke_width(3),
                    )))
                    .map_err(err)?;
            }
            Load::Force { .. } | Load::Tool { .. } => {}
        }
    }
    Ok(())
}

/// A circle of `radius` about `centre` as `segments` chords.
fn ring(centre: (f64, f64), radius: f64, segments: u32) -> Vec<(f64, f64)> {
    (0..=segments)
        .map(|i| f64::from(i) / f64::from(segments) * std::f64::consts::TAU)
        .map(|a| (centre.0 + radius * a.cos(), centre.1 + radius * a.sin()))
        .collect()
}

/// The platform's outline at `q` (x, y, and the heading q₃ where there is one).
fn draw_platform<const N: usize>(
    chart: &mut Chart<'_>,
    q: &[f64; N],
    radius: f64,
    shade: f64,
) -> Result<(), PlotError> {
    let centre = (q[0], q[1]);
    chart
        .draw_series(std::iter::once(PathElement::new(
            ring(centre, radius, 64),
            BLACK.mix(shade).stroke_width(1),
        )))
        .map_err(err)?;
    if N > 2 {
        let heading = [
            centre,
            (q[0] + radius * q[2].cos(), q[1] + radius * q[2].sin()),
        ];
        chart
            .draw_series(std::iter::once(PathElement::new(
                heading.to_vec(),
                BLACK.mix(shade).stroke_width(1),
            )))
            .map_err(err)?;
    }
    Ok(())
}

/// The arm's joints against time, one panel per joint, every run a line, with the joint's
/// position limits as dashed lines where it has them (the axis then spans them).
pub fn joints<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    path: &Path,
    title: &str,
    logs: &[Log<R, N, P, M, T>],
) -> Result<(), PlotError>
where
    R: Robot<N, P, M, T>,
{
    register_font();
    let columns = M.div_ceil(2).max(1);
    let rows = M.div_ceil(columns).max(1);
    let root = BitMapBackend::new(path, (420 * columns as u32, 340 * rows as u32 + 40))
        .into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
    let panels = root.split_evenly((rows, columns));
    let t_end = logs.iter().map(|l| l.setup.duration).fold(0.0, f64::max);
    for (i, panel) in panels.iter().enumerate().take(M) {
        let joint = P + i;
        let (lower, upper) = (R::LOWER_LIMITS[joint], R::UPPER_LIMITS[joint]);
        let values = logs
            .iter()
            .flat_map(|l| l.samples.iter().map(move |s| s.q[joint]))
            .chain([lower, upper].into_iter().filter(|v| v.is_finite()));
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        let pad = (0.08 * (hi - lo)).max(0.05);
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("q{} [rad or m]", joint + 1), ("sans-serif", 15))
            .margin(8)
            .x_label_area_size(30)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..t_end, lo - pad..hi + pad)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(err)?;
        for limit in [lower, upper].into_iter().filter(|v| v.is_finite()) {
            let dashes = (0..40).map(|k| {
                let t = t_end * f64::from(k) / 40.0;
                PathElement::new(
                    vec![(t, limit), (t + 0.6 * t_end / 40.0, limit)],
                    BLACK.stroke_width(2),
                )
            });
            chart.draw_series(dashes).map_err(err)?;
        }
        for (k, log) in logs.iter().enumerate() {
            let colour = COLOURS[k % COLOURS.len()];
            let every = log.samples.len().div_ceil(2000).max(1);
            let series = chart
                .draw_series(LineSeries::new(
                    log.samples.iter().step_by(every).map(|s| (s.t, s.q[joint])),
                    colour.stroke_width(2),
                ))
                .map_err(err)?;
            if i == 0 {
                series.label(label(log)).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
                });
            }
        }
        if i == 0 {
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .label_font(("sans-serif", 12))
                .draw()
                .map_err(err)?;
        }
    }
    root.present().map_err(err)
}

/// The figures of a differential-drive run ([`crate::differential`]): `<name>_path.png`, the
/// tool's path, the reference and the platform's path seen from above, with the platform's
/// heading every two seconds; `<name>_error.png`, |e| in mm; `<name>_drive.png`, the (v, ω)
/// reference; `<name>_heading.png`, the platform's heading.
///
/// # Errors
/// A figure that cannot be drawn or written.
pub fn differential(
    dir: &Path,
    name: &str,
    samples: &[crate::differential::Sample],
) -> Result<(), PlotError> {
    register_font();
    let t: Vec<f64> = samples.iter().map(|s| s.t).collect();
    let series = |f: &dyn Fn(&crate::differential::Sample) -> f64| -> Vec<f64> {
        samples.iter().map(f).collect()
    };
    signals(
        &dir.join(format!("{name}_error.png")),
        &format!("{name}: task position error"),
        "|e| [mm]",
        &t,
        &[("|r − x|".to_owned(), series(&|s| 1e3 * s.error()))],
    )?;
    signals(
        &dir.join(format!("{name}_drive.png")),
        &format!("{name}: the drive's reference"),
        "v [m/s], ω [rad/s]",
        &t,
        &[
            ("v".to_owned(), series(&|s| s.command[0])),
            ("ω".to_owned(), series(&|s| s.command[1])),
        ],
    )?;
    signals(
        &dir.join(format!("{name}_heading.png")),
        &format!("{name}: the platform's heading"),
        "θ [rad]",
        &t,
        &[("θ".to_owned(), series(&|s| s.q[2]))],
    )?;
    // The path from above.
    let path = dir.join(format!("{name}_path.png"));
    let root = BitMapBackend::new(&path, (900, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let points = |f: &dyn Fn(&crate::differential::Sample) -> (f64, f64)| -> Vec<(f64, f64)> {
        samples.iter().map(f).collect()
    };
    let tool = points(&|s| (s.x[0], s.x[1]));
    let reference = points(&|s| (s.r[0], s.r[1]));
    let platform = points(&|s| (s.q[0], s.q[1]));
    let all = tool.iter().chain(&reference).chain(&platform);
    let (mut lo, mut hi) = (
        (f64::INFINITY, f64::INFINITY),
        (f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for &(x, y) in all {
        lo = (lo.0.min(x), lo.1.min(y));
        hi = (hi.0.max(x), hi.1.max(y));
    }
    // A square view with a margin, so that the axes have one scale.
    let half = 0.5 * (hi.0 - lo.0).max(hi.1 - lo.1) + 0.15;
    let centre = (0.5 * (lo.0 + hi.0), 0.5 * (lo.1 + hi.1));
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{name}: from above"), ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(60)
        .build_cartesian_2d(
            centre.0 - half..centre.0 + half,
            centre.1 - half..centre.1 + half,
        )
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("x [m]")
        .y_desc("y [m]")
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(err)?;
    for (line, colour, text) in [
        (&reference, GREY, "reference"),
        (&tool, BLUE, "tool"),
        (&platform, GREEN, "platform frame"),
    ] {
        chart
            .draw_series(LineSeries::new(
                line.iter().copied(),
                colour.stroke_width(2),
            ))
            .map_err(err)?
            .label(text)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(2))
            });
    }
    // The heading every 2 s: a 0.15 m arrow from the platform frame.
    let every = samples
        .windows(2)
        .next()
        .map_or(1, |w| ((2.0 / (w[1].t - w[0].t)).round() as usize).max(1));
    for s in samples.iter().step_by(every) {
        let (x, y, th) = (s.q[0], s.q[1], s.q[2]);
        chart
            .draw_series(core::iter::once(PathElement::new(
                vec![(x, y), (x + 0.15 * th.cos(), y + 0.15 * th.sin())],
                ORANGE.stroke_width(2),
            )))
            .map_err(err)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()
        .map_err(err)?;
    root.present().map_err(err)
}
