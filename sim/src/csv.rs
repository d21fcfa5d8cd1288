//! Every recorded signal of a run as CSV.

use crate::robot::Robot;
use crate::run::Log;
use crate::trajectory::Task;
use std::fmt::Write as _;
use std::io;
use std::path::Path;

/// At most this many rows per file: longer runs are written every k-th period.
pub const MAX_ROWS: usize = 10_000;

/// The CSV text of a run: time, joint coordinates and velocities, task point, reference,
/// error (in the task's POINT coordinates: x, y or x, y, z), for an oriented task the
/// orientation error `e_rot` (rad: the rotation angle, or the wrapped heading error), external
/// force, the platform velocity reference sent, joint torques, the null-space repulsion (4.1),
/// the arm weight k (4.3) and the singularity flag; when the controller keeps limits, also the
/// task's and the secondary's scales and the number of joints held at a limit
/// (`task_scale,secondary_scale,limits_active`; a joint counts once, box or torque).
#[must_use]
pub fn to_csv<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    log: &Log<R, N, P, M, T>,
) -> String
where
    R: Robot<N, P, M, T>,
{
    let point = R::Pose::POINT;
    let axes = &["x", "y", "z"][..point];
    let mut out = String::from("t");
    for prefix in ["q", "qd"] {
        for i in 1..=N {
            let _ = write!(out, ",{prefix}{i}");
        }
    }
    for prefix in ["", "r", "e"] {
        for axis in axes {
            let _ = write!(out, ",{prefix}{axis}");
        }
    }
    out.push_str(",e");
    if R::Pose::ORIENTED {
        out.push_str(",e_rot");
    }
    for axis in axes {
        let _ = write!(out, ",f{axis}");
    }
    if P == 3 {
        out.push_str(",vref_x,vref_y,vref_phi");
    } else {
        for i in 1..=P {
            let _ = write!(out, ",vref{i}");
        }
    }
    for i in 1..=N {
        let _ = write!(out, ",tau{i}");
    }
    out.push_str(",repulsion_x,repulsion_y,k,singular");
    let limited = log.setup.config.limits.any();
    if limited {
        out.push_str(",task_scale,secondary_scale,limits_active");
    }
    out.push('\n');
    let every = log.samples.len().div_ceil(MAX_ROWS).max(1);
    for s in log.samples.iter().step_by(every) {
        let e = s.error();
        let _ = write!(out, "{:.4}", s.t);
        let (x, r, e) = (&s.x[..point], &s.r[..point], &e[..point]);
        for v in s.q.iter().chain(&s.qd).chain(x).chain(r).chain(e) {
            let _ = write!(out, ",{v:.9}");
        }
        let _ = write!(out, ",{:.9}", crate::linalg::norm(s.error()));
        if R::Pose::ORIENTED {
            let _ = write!(out, ",{:.9}", s.orientation_error);
        }
        for v in s.force[..point]
            .iter()
            .chain(&s.input.platform_velocity)
            .chain(&s.input.torque)
            .chain(&s.repulsion)
        {
            let _ = write!(out, ",{v:.9}");
        }
        let _ = write!(out, ",{:.6},{}", s.k, u8::from(s.singular));
        if limited {
            let l = &s.limits;
            let active = (0..N)
                .filter(|&i| l.joints[i].is_some() || l.torques[i].is_some())
                .count();
            let _ = write!(
                out,
                ",{:.6},{:.6},{active}",
                l.task_scale, l.secondary_scale
            );
        }
        out.push('\n');
    }
    out
}

/// Writes `<dir>/<run name>.csv`.
pub fn write<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    dir: &Path,
    log: &Log<R, N, P, M, T>,
) -> io::Result<()>
where
    R: Robot<N, P, M, T>,
{
    std::fs::write(dir.join(format!("{}.csv", log.setup.name)), to_csv(log))
}
