//! Every recorded signal of a run as CSV.

use crate::run::Log;
use std::fmt::Write as _;
use std::io;
use std::path::Path;

/// At most this many rows per file: longer runs are written every k-th period.
pub const MAX_ROWS: usize = 10_000;

/// The CSV text of a run: time, joint coordinates and velocities, task point, reference,
/// error, external force, the platform velocity reference sent, joint torques, the null-space
/// repulsion (4.1), the arm weight k (4.3) and the singularity flag.
#[must_use]
pub fn to_csv(log: &Log) -> String {
    let mut out = String::from("t");
    for prefix in ["q", "qd"] {
        for i in 1..=xr4000_arm4::N {
            let _ = write!(out, ",{prefix}{i}");
        }
    }
    out.push_str(",x,y,rx,ry,ex,ey,e,fx,fy,vref_x,vref_y,vref_phi");
    for i in 1..=xr4000_arm4::N {
        let _ = write!(out, ",tau{i}");
    }
    out.push_str(",repulsion_x,repulsion_y,k,singular\n");
    let every = log.samples.len().div_ceil(MAX_ROWS).max(1);
    for s in log.samples.iter().step_by(every) {
        let e = s.error();
        let _ = write!(out, "{:.4}", s.t);
        for v in s.q.iter().chain(&s.qd).chain(&s.x).chain(&s.r).chain(&e) {
            let _ = write!(out, ",{v:.9}");
        }
        let _ = write!(out, ",{:.9}", e[0].hypot(e[1]));
        for v in s
            .force
            .iter()
            .chain(&s.input.platform_velocity)
            .chain(&s.input.torque)
            .chain(&s.repulsion)
        {
            let _ = write!(out, ",{v:.9}");
        }
        let _ = writeln!(out, ",{:.6},{}", s.k, u8::from(s.singular));
    }
    out
}

/// Writes `<dir>/<run name>.csv`.
pub fn write(dir: &Path, log: &Log) -> io::Result<()> {
    std::fs::write(dir.join(format!("{}.csv", log.setup.name)), to_csv(log))
}
