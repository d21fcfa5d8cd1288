//! An independent numeric model: textbook recursive Newton–Euler (Luh–Walker–Paul, in world
//! coordinates) over the same description, in plain f64. It shares no code with mmgen's
//! symbolic path beyond reading the description.
//!
//! Joint torques for relative coordinates come from the recursion; for a description with
//! absolute arm angles, the relative angles are their differences and the generalised forces
//! follow by virtual work, τ_nr = Pᵀ τ_r.

#![allow(clippy::needless_range_loop)]

use mmgen::Robot;
use mmgen::robot::{AngleConvention, DhConvention, JointKind};

type V3 = [f64; 3];
type M3 = [[f64; 3]; 3];

fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn scale(s: f64, a: V3) -> V3 {
    [s * a[0], s * a[1], s * a[2]]
}
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn mv(m: &M3, v: V3) -> V3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}
fn mm(a: &M3, b: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}
fn tr(a: &M3) -> M3 {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = a[j][i];
        }
    }
    r
}
fn col(m: &M3, j: usize) -> V3 {
    [m[0][j], m[1][j], m[2][j]]
}

fn rot_z(t: f64) -> M3 {
    let (s, c) = t.sin_cos();
    [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
}
fn rot_x(t: f64) -> M3 {
    let (s, c) = t.sin_cos();
    [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]
}

/// Frames of every link in the world: rotation, origin; plus each joint's axis and a point on it.
struct Frames {
    rot: Vec<M3>,
    origin: Vec<V3>,
    axis: Vec<V3>,
    axis_point: Vec<V3>,
}

fn frames(robot: &Robot, q: &[f64]) -> Frames {
    let mut r: M3 = robot.base.rotation.map(|row| row.map(|x| x.to_f64()));
    let mut o: V3 = robot.base.translation.map(|x| x.to_f64());
    let mut f = Frames {
        rot: vec![],
        origin: vec![],
        axis: vec![],
        axis_point: vec![],
    };
    for (i, j) in robot.joints.iter().enumerate() {
        let (theta, d) = match j.kind {
            JointKind::Revolute => (q[i] + j.theta.radians(), j.d.to_f64()),
            JointKind::Prismatic => (j.theta.radians(), q[i] + j.d.to_f64()),
        };
        let (alpha, a) = (j.alpha.radians(), j.a.to_f64());
        match robot.dh {
            DhConvention::Standard => {
                // Joint i moves about/along z of frame i−1, through its origin.
                f.axis.push(col(&r, 2));
                f.axis_point.push(o);
                o = add(o, mv(&r, [a * theta.cos(), a * theta.sin(), d]));
                r = mm(&mm(&r, &rot_z(theta)), &rot_x(alpha));
            }
            DhConvention::Modified => {
                o = add(o, mv(&r, [a, 0.0, 0.0]));
                r = mm(&r, &rot_x(alpha));
                o = add(o, mv(&r, [0.0, 0.0, d]));
                r = mm(&r, &rot_z(theta));
                f.axis.push(col(&r, 2));
                f.axis_point.push(o);
            }
        }
        f.rot.push(r);
        f.origin.push(o);
    }
    f
}

/// Relative coordinates from the description's own (absolute arm angles are differences).
fn to_relative(robot: &Robot, x: &[f64]) -> Vec<f64> {
    let p = robot.p();
    (0..x.len())
        .map(|i| {
            if robot.convention == AngleConvention::Absolute && i > p {
                x[i] - x[i - 1]
            } else {
                x[i]
            }
        })
        .collect()
}

/// Generalised forces in the description's coordinates from relative ones: τ_nr = Pᵀ τ_r.
fn from_relative_forces(robot: &Robot, tau: &[f64]) -> Vec<f64> {
    let p = robot.p();
    let n = tau.len();
    (0..n)
        .map(|i| {
            if robot.convention == AngleConvention::Absolute && i >= p && i + 1 < n {
                tau[i] - tau[i + 1]
            } else {
                tau[i]
            }
        })
        .collect()
}

/// Inverse dynamics in relative coordinates, with gravity scaled by `gravity` (0 or 1).
fn rnea_relative(robot: &Robot, q: &[f64], qd: &[f64], qdd: &[f64], gravity: f64) -> Vec<f64> {
    let n = robot.n();
    let f = frames(robot, q);
    let g: V3 = robot.gravity.map(|x| x.to_f64() * gravity);
    // Forward: ω, ω̇ of each link and the acceleration of the point on its joint axis.
    let (mut w, mut wd) = ([0.0; 3], [0.0; 3]);
    let mut a_ref = scale(-1.0, g); // the base accelerates upwards: gravity as a fictitious force
    let mut ref_point = f.axis_point[0];
    let mut ws = Vec::new();
    let mut wds = Vec::new();
    let mut a_refs = Vec::new();
    for i in 0..n {
        let z = f.axis[i];
        let p_i = f.axis_point[i];
        // The previous link's acceleration carried to this joint's axis point.
        let r = sub(p_i, ref_point);
        let mut a = add(a_ref, add(cross(wd, r), cross(w, cross(w, r))));
        match robot.joints[i].kind {
            JointKind::Revolute => {
                let w_prev = w;
                w = add(w, scale(qd[i], z));
                wd = add(add(wd, scale(qdd[i], z)), scale(qd[i], cross(w_prev, z)));
            }
            JointKind::Prismatic => {
                a = add(a, add(scale(qdd[i], z), scale(2.0 * qd[i], cross(w, z))));
            }
        }
        ws.push(w);
        wds.push(wd);
        a_refs.push(a);
        a_ref = a;
        ref_point = p_i;
    }
    // Backward: forces and moments about each joint's axis point.
    let mut tau = vec![0.0; n];
    let (mut f_next, mut n_next, mut p_next) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    for i in (0..n).rev() {
        let link = &robot.joints[i].link;
        let m = link.mass.to_f64();
        let c = add(f.origin[i], mv(&f.rot[i], link.com.map(|x| x.to_f64())));
        let i_local: M3 = link.inertia.matrix().map(|row| row.map(|x| x.to_f64()));
        let i_world = mm(&mm(&f.rot[i], &i_local), &tr(&f.rot[i]));
        let p_i = f.axis_point[i];
        let rc = sub(c, p_i);
        let a_c = add(
            a_refs[i],
            add(cross(wds[i], rc), cross(ws[i], cross(ws[i], rc))),
        );
        let force = scale(m, a_c);
        let moment = add(mv(&i_world, wds[i]), cross(ws[i], mv(&i_world, ws[i])));
        let f_i = add(force, f_next);
        let n_i = if i + 1 < n {
            add(
                add(moment, cross(rc, force)),
                add(n_next, cross(sub(p_next, p_i), f_next)),
            )
        } else {
            add(moment, cross(rc, force))
        };
        tau[i] = match robot.joints[i].kind {
            JointKind::Revolute => dot(n_i, f.axis[i]),
            JointKind::Prismatic => dot(f_i, f.axis[i]),
        };
        f_next = f_i;
        n_next = n_i;
        p_next = p_i;
    }
    tau
}

/// Velocity of the relative coordinates for a velocity in the description's coordinates
/// (P is constant, so the same map as for positions).
fn rel(robot: &Robot, x: &[f64]) -> Vec<f64> {
    to_relative(robot, x)
}

/// Inverse dynamics τ(q, q̇, q̈) in the description's own coordinates.
pub fn inverse_dynamics(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: f64,
) -> Vec<f64> {
    let tau = rnea_relative(
        robot,
        &rel(robot, q),
        &rel(robot, qd),
        &rel(robot, qdd),
        gravity,
    );
    from_relative_forces(robot, &tau)
}

/// H (row-major n × n), C q̇ and g from the recursion, in the description's coordinates.
pub fn model(robot: &Robot, q: &[f64], qd: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>, Vec<f64>) {
    let n = robot.n();
    let zero = vec![0.0; n];
    let mut h = vec![vec![0.0; n]; n];
    for j in 0..n {
        let mut e = zero.clone();
        e[j] = 1.0;
        let column = inverse_dynamics(robot, q, &zero, &e, 0.0);
        for i in 0..n {
            h[i][j] = column[i];
        }
    }
    let c_qd = inverse_dynamics(robot, q, qd, &zero, 0.0);
    let g = inverse_dynamics(robot, q, &zero, &zero, 1.0);
    (h, c_qd, g)
}

/// The task point's world position, numerically (forward kinematics only).
pub fn task_position(robot: &Robot, q: &[f64]) -> Vec<f64> {
    let f = frames(robot, &to_relative(robot, q));
    let l = robot.task.link;
    let p = add(
        f.origin[l],
        mv(&f.rot[l], robot.task.offset.map(|x| x.to_f64())),
    );
    p[..robot.task.kind.dim()].to_vec()
}
