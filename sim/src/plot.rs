//! The thesis-style figures, drawn with plotters into PNG files: task error against time per
//! scheme, force against time, and a top view with the platform and the arm drawn.

use crate::geometry::{self, PLATFORM_RADIUS};
use crate::linalg::norm;
use crate::plant::Load;
use crate::run::Log;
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

fn label(log: &Log) -> String {
    let mut text = log.setup.scheme.name().to_string();
    if log.setup.name.contains("obstacles-arm") {
        text.push_str(", arm obstacle");
    }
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
pub fn time_series(
    path: &Path,
    title: &str,
    y_label: &str,
    logs: &[Log],
    signal: impl Fn(&crate::run::Sample) -> f64,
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
    if smallest.is_finite() && y_max > 20.0 * smallest {
        let floor = y_max * 1e-3;
        let mut chart = builder
            .build_cartesian_2d(0.0..t_end, (floor..y_max).log_scale())
            .map_err(err)?;
        lines(
            &mut chart,
            &format!("{y_label}, log scale (floor: peak/1000)"),
            logs,
            &|s| signal(s).max(floor),
            SeriesLabelPosition::LowerRight,
        )?;
    } else {
        let mut chart = builder
            .build_cartesian_2d(0.0..t_end, 0.0..y_max)
            .map_err(err)?;
        lines(
            &mut chart,
            y_label,
            logs,
            &signal,
            SeriesLabelPosition::UpperRight,
        )?;
    }
    root.present().map_err(err)
}

/// Axes, one line per run and the legend, on a linear or a logarithmic y axis.
fn lines<'a, Y>(
    chart: &mut ChartContext<'a, BitMapBackend<'a>, Cartesian2d<RangedCoordf64, Y>>,
    y_label: &str,
    logs: &[Log],
    signal: &dyn Fn(&crate::run::Sample) -> f64,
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
    for (i, log) in logs.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let every = log.samples.len().div_ceil(4000).max(1);
        chart
            .draw_series(LineSeries::new(
                log.samples.iter().step_by(every).map(|s| (s.t, signal(s))),
                colour.stroke_width(2),
            ))
            .map_err(err)?
            .label(label(log))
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

/// The task error |e| in mm against time.
pub fn error(path: &Path, title: &str, logs: &[Log]) -> Result<(), PlotError> {
    time_series(path, title, "|e| [mm]", logs, |s| norm(s.error()) * 1e3)
}

/// The external force's magnitude against time.
pub fn force(path: &Path, title: &str, logs: &[Log]) -> Result<(), PlotError> {
    time_series(path, title, "|F| [N]", logs, |s| norm(s.force))
}

/// A top view per run, side by side: reference (blue), tip path (green), platform-centre path
/// (grey), obstacles, and the robot — platform outline and arm — at the given times.
pub fn top_view(path: &Path, title: &str, logs: &[Log], times: &[f64]) -> Result<(), PlotError> {
    register_font();
    let width = 560 * logs.len() as u32;
    let root = BitMapBackend::new(path, (width.max(760), 640)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(err)?;
    let panels = root.split_evenly((1, logs.len().max(1)));
    for (panel, log) in panels.iter().zip(logs) {
        let mut xs: Vec<f64> = Vec::new();
        let mut ys: Vec<f64> = Vec::new();
        for i in 0..=200 {
            let r = log
                .setup
                .trajectory
                .at(log.setup.duration * f64::from(i) / 200.0)
                .r;
            xs.push(r[0]);
            ys.push(r[1]);
        }
        for s in &log.samples {
            for p in [s.x, s.r, [s.q[0], s.q[1]]] {
                xs.push(p[0]);
                ys.push(p[1]);
            }
        }
        let pad = PLATFORM_RADIUS + 0.15;
        let (x0, x1) = (
            xs.iter().copied().fold(f64::INFINITY, f64::min) - pad,
            xs.iter().copied().fold(f64::NEG_INFINITY, f64::max) + pad,
        );
        let (y0, y1) = (
            ys.iter().copied().fold(f64::INFINITY, f64::min) - pad,
            ys.iter().copied().fold(f64::NEG_INFINITY, f64::max) + pad,
        );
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
            .y_desc("y [m]")
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(err)?;
        let every = log.samples.len().div_ceil(3000).max(1);
        let blue = RGBColor(31, 119, 180);
        let green = RGBColor(44, 160, 44);
        // The whole reference, also where a run stopped early.
        let reference = (0..=2000)
            .map(|i| {
                log.setup
                    .trajectory
                    .at(log.setup.duration * f64::from(i) / 2000.0)
                    .r
            })
            .map(|r| (r[0], r[1]));
        chart
            .draw_series(LineSeries::new(reference, blue.stroke_width(2)))
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                log.samples.iter().step_by(every).map(|s| (s.x[0], s.x[1])),
                green.stroke_width(2),
            ))
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                log.samples.iter().step_by(every).map(|s| (s.q[0], s.q[1])),
                RGBColor(130, 130, 130).stroke_width(1),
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
        for load in &log.setup.loads {
            match *load {
                Load::Post { centre, radius, .. } => {
                    let ring: Vec<(f64, f64)> = (0..=48)
                        .map(|i| f64::from(i) / 48.0 * std::f64::consts::TAU)
                        .map(|a| (centre[0] + radius * a.cos(), centre[1] + radius * a.sin()))
                        .collect();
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
                Load::Force { .. } => {}
            }
        }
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
            let ring: Vec<(f64, f64)> = (0..=64)
                .map(|i| f64::from(i) / 64.0 * std::f64::consts::TAU)
                .map(|a| {
                    (
                        s.q[0] + PLATFORM_RADIUS * a.cos(),
                        s.q[1] + PLATFORM_RADIUS * a.sin(),
                    )
                })
                .collect();
            chart
                .draw_series(std::iter::once(PathElement::new(
                    ring,
                    BLACK.mix(shade).stroke_width(1),
                )))
                .map_err(err)?;
            let heading = [
                (s.q[0], s.q[1]),
                (
                    s.q[0] + PLATFORM_RADIUS * s.q[2].cos(),
                    s.q[1] + PLATFORM_RADIUS * s.q[2].sin(),
                ),
            ];
            chart
                .draw_series(std::iter::once(PathElement::new(
                    heading.to_vec(),
                    BLACK.mix(shade).stroke_width(1),
                )))
                .map_err(err)?;
            let mut arm = vec![(s.q[0], s.q[1])];
            arm.extend(geometry::joints(&s.q).iter().map(|p| (p[0], p[1])));
            let red = RGBColor(214, 39, 40).mix(shade);
            chart
                .draw_series(std::iter::once(PathElement::new(
                    arm.clone(),
                    red.stroke_width(3),
                )))
                .map_err(err)?;
            chart
                .draw_series(arm.iter().skip(1).map(|&p| Circle::new(p, 3, red.filled())))
                .map_err(err)?;
            for load in &log.setup.loads {
                if let Load::Force { point, force, from } = *load
                    && s.t >= from
                {
                    let p = geometry::position(&s.q, point);
                    let tail = (p[0] - 0.02 * force[0], p[1] - 0.02 * force[1]);
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![tail, (p[0], p[1])],
                            RGBColor(255, 127, 14).stroke_width(3),
                        )))
                        .map_err(err)?;
                }
            }
        }
    }
    root.present().map_err(err)
}
