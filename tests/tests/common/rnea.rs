//! An independent numeric model: textbook recursive Newton–Euler (Luh–Walker–Paul, in world
//! coordinates) over the same description, in plain f64. It shares no code with mmgen's
//! symbolic path beyond reading the description.
//!
//! Joint torques for relative coordinates come from the recursion; for a description with
//! absolute arm angles, the relative angles are their differences and the generalised forces
//! follow by virtual work, τ_nr = Pᵀ τ_r.
//!
//! The parameters are converted to f64 once ([`Params`]) and the recursion works on fixed-size
//! arrays, so that benchmarks against it measure arithmetic, not conversions or allocation.

#![allow(clippy::needless_range_loop)]

use mmgen::{AngleConvention, DhConvention, JointKind, Robot};

type V3 = [f64; 3];
type M3 = [[f64; 3]; 3];

/// The most joints the baseline handles.
const MAX: usize = 16;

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

/// One joint and its link, in f64.
#[derive(Clone)]
struct Joint {
    revolute: bool,
    alpha: f64,
    a: f64,
    theta: f64,
    d: f64,
    mass: f64,
    com: V3,
    inertia: M3,
}

/// The unit bodies of the ten standard parameters (XX, XY, XZ, YY, YZ, ZZ about the frame's
/// origin, MX, MY, MZ, M), each as (mass, centre of mass, inertia about it) and whether the
/// unit mass's torques are to be subtracted: an inertia entry is a massless body with that
/// entry; a first moment a unit mass at a unit offset with `I_C = −(|c|² 1 − c cᵀ)` (so that
/// `I_O = 0`), less the unit mass; M the unit point mass. Newton–Euler is linear in (m, m·c,
/// I_O), so each body's torques are its parameter's regressor column.
pub fn unit_bodies() -> [((f64, V3, M3), bool); 10] {
    let zero = [[0.0; 3]; 3];
    core::array::from_fn(|k| match k {
        0..=5 => {
            let (a, b) = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)][k];
            let mut e = zero;
            (e[a][b], e[b][a]) = (1.0, 1.0);
            ((0.0, [0.0; 3], e), false)
        }
        6..=8 => {
            let axis = k - 6;
            let mut c = [0.0; 3];
            c[axis] = 1.0;
            let mut i_c = zero;
            for d in (0..3).filter(|&d| d != axis) {
                i_c[d][d] = -1.0;
            }
            ((1.0, c, i_c), true)
        }
        _ => ((1.0, [0.0; 3], zero), false),
    })
}

/// A description's parameters in f64.
#[derive(Clone)]
pub struct Params {
    n: usize,
    p: usize,
    absolute: bool,
    standard: bool,
    base_rot: M3,
    base_origin: V3,
    gravity: V3,
    joints: Vec<Joint>,
    tool_link: usize,
    tool_offset: V3,
    task_dim: usize,
}

impl Params {
    pub fn new(robot: &Robot) -> Self {
        let v = |x: &[mmgen::Rational; 3]| x.each_ref().map(|c| c.to_f64());
        // Constants of a DH description are rationals: read them as such.
        let e = |x: &[mmgen::Expr; 3]| {
            x.each_ref().map(|c| {
                c.as_constant()
                    .expect("a DH description's constants are rational")
                    .to_f64()
            })
        };
        let angles = &robot.constant_angles;
        Self {
            n: robot.n(),
            p: robot.p(),
            absolute: robot.convention == AngleConvention::Absolute,
            standard: robot.dh == DhConvention::Standard,
            base_rot: robot.base.rotation.each_ref().map(e),
            base_origin: e(&robot.base.translation),
            gravity: v(&robot.gravity),
            joints: robot
                .joints
                .iter()
                .map(|j| {
                    let dh = j.dh().expect("this baseline takes DH rows");
                    Joint {
                        revolute: j.kind == JointKind::Revolute,
                        alpha: dh.alpha.radians(angles),
                        a: dh.a.to_f64(),
                        theta: dh.theta.radians(angles),
                        d: dh.d.to_f64(),
                        mass: j.link.mass.to_f64(),
                        com: e(&j.link.com),
                        inertia: j.link.inertia.each_ref().map(e),
                    }
                })
                .collect(),
            tool_link: robot.task.link,
            tool_offset: e(&robot.task.offset),
            task_dim: robot.task.kind.point_dim(),
        }
    }

    /// The same chain with every body removed but one on `link`: mass, centre of mass and
    /// inertia about it (link frame), any values (a negative inertia too: the recursion is
    /// linear in them).
    pub fn with_only_body(&self, link: usize, mass: f64, com: V3, inertia: M3) -> Self {
        let mut alone = self.clone();
        for (i, j) in alone.joints.iter_mut().enumerate() {
            (j.mass, j.com, j.inertia) = if i == link {
                (mass, com, inertia)
            } else {
                (0.0, [0.0; 3], [[0.0; 3]; 3])
            };
        }
        alone
    }

    /// The body on `link`: mass, centre of mass and inertia about it (link frame).
    pub fn body(&self, link: usize) -> (f64, V3, M3) {
        let j = &self.joints[link];
        (j.mass, j.com, j.inertia)
    }

    /// The same chain with the body on `link` replaced.
    pub fn with_body(&self, link: usize, mass: f64, com: V3, inertia: M3) -> Self {
        let mut with = self.clone();
        let j = &mut with.joints[link];
        (j.mass, j.com, j.inertia) = (mass, com, inertia);
        with
    }

    /// The arm rows' regressor column of standard parameter `k` (0..10: XX, XY, XZ, YY, YZ,
    /// ZZ about the link frame's origin, MX, MY, MZ, M) of the body on `link`, by the
    /// linearity of Newton–Euler in (m, m·c, I_O): a unit body for each, a first moment as a
    /// unit mass at a unit offset (with I_C = −(|c|² 1 − c cᵀ), so I_O = 0) less the unit mass.
    pub fn standard_column(
        &self,
        link: usize,
        k: usize,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Vec<f64> {
        let torque = |(mass, com, inertia): (f64, V3, M3)| {
            self.with_only_body(link, mass, com, inertia)
                .inverse_dynamics(q, qd, qdd, 1.0)[self.p..]
                .to_vec()
        };
        let (body, less_unit_mass) = unit_bodies()[k];
        let with = torque(body);
        if !less_unit_mass {
            return with;
        }
        let mass = torque(unit_bodies()[9].0);
        with.iter().zip(mass).map(|(a, b)| a - b).collect()
    }

    /// The description's standard parameters of the body on `link`, in the order of
    /// [`Params::standard_column`]: the parallel-axis theorem, `I_O = I_C + m (|c|² 1 − c cᵀ)`.
    pub fn standard_parameters(&self, link: usize) -> [f64; 10] {
        let j = &self.joints[link];
        let (m, c, i) = (j.mass, j.com, j.inertia);
        let c2 = dot(c, c);
        let io = |a: usize, b: usize| i[a][b] + m * (if a == b { c2 } else { 0.0 } - c[a] * c[b]);
        [
            io(0, 0),
            io(0, 1),
            io(0, 2),
            io(1, 1),
            io(1, 2),
            io(2, 2),
            m * c[0],
            m * c[1],
            m * c[2],
            m,
        ]
    }

    /// Relative coordinates from the description's own (absolute arm angles are differences).
    fn to_relative(&self, x: &[f64]) -> [f64; MAX] {
        let mut r = [0.0; MAX];
        for i in 0..self.n {
            r[i] = if self.absolute && i > self.p {
                x[i] - x[i - 1]
            } else {
                x[i]
            };
        }
        r
    }

    /// τ_nr = Pᵀ τ_r for row i.
    fn force(&self, tau: &[f64; MAX], i: usize) -> f64 {
        if self.absolute && i >= self.p && i + 1 < self.n {
            tau[i] - tau[i + 1]
        } else {
            tau[i]
        }
    }

    /// World frames of every link, each joint's axis and a point on it (relative q).
    fn frames(&self, q: &[f64; MAX]) -> ([M3; MAX], [V3; MAX], [V3; MAX], [V3; MAX]) {
        let (mut r, mut o) = (self.base_rot, self.base_origin);
        let (mut rot, mut origin, mut axis, mut axis_point) = (
            [[[0.0; 3]; 3]; MAX],
            [[0.0; 3]; MAX],
            [[0.0; 3]; MAX],
            [[0.0; 3]; MAX],
        );
        for (i, j) in self.joints.iter().enumerate() {
            let (theta, d) = if j.revolute {
                (q[i] + j.theta, j.d)
            } else {
                (j.theta, q[i] + j.d)
            };
            if self.standard {
                // Joint i moves about/along z of frame i−1, through its origin.
                axis[i] = col(&r, 2);
                axis_point[i] = o;
                o = add(o, mv(&r, [j.a * theta.cos(), j.a * theta.sin(), d]));
                r = mm(&mm(&r, &rot_z(theta)), &rot_x(j.alpha));
            } else {
                o = add(o, mv(&r, [j.a, 0.0, 0.0]));
                r = mm(&r, &rot_x(j.alpha));
                o = add(o, mv(&r, [0.0, 0.0, d]));
                r = mm(&r, &rot_z(theta));
                axis[i] = col(&r, 2);
                axis_point[i] = o;
            }
            rot[i] = r;
            origin[i] = o;
        }
        (rot, origin, axis, axis_point)
    }

    /// Inverse dynamics in relative coordinates, with gravity scaled by `gravity` (0 or 1).
    fn rnea_relative(
        &self,
        q: &[f64; MAX],
        qd: &[f64; MAX],
        qdd: &[f64; MAX],
        gravity: f64,
    ) -> [f64; MAX] {
        let n = self.n;
        let (rot, origin, axis, axis_point) = self.frames(q);
        // Forward: ω, ω̇ of each link and the acceleration of the point on its joint axis.
        let (mut w, mut wd) = ([0.0; 3], [0.0; 3]);
        // The base accelerates upwards: gravity as a fictitious force.
        let mut a_ref = scale(-gravity, self.gravity);
        let mut ref_point = axis_point[0];
        let (mut ws, mut wds, mut a_refs) = ([[0.0; 3]; MAX], [[0.0; 3]; MAX], [[0.0; 3]; MAX]);
        for i in 0..n {
            let (z, p_i) = (axis[i], axis_point[i]);
            // The previous link's acceleration carried to this joint's axis point.
            let r = sub(p_i, ref_point);
            let mut a = add(a_ref, add(cross(wd, r), cross(w, cross(w, r))));
            if self.joints[i].revolute {
                let w_prev = w;
                w = add(w, scale(qd[i], z));
                wd = add(add(wd, scale(qdd[i], z)), scale(qd[i], cross(w_prev, z)));
            } else {
                a = add(a, add(scale(qdd[i], z), scale(2.0 * qd[i], cross(w, z))));
            }
            (ws[i], wds[i], a_refs[i]) = (w, wd, a);
            a_ref = a;
            ref_point = p_i;
        }
        // Backward: forces and moments about each joint's axis point.
        let mut tau = [0.0; MAX];
        let (mut f_next, mut n_next, mut p_next) = ([0.0; 3], [0.0; 3], [0.0; 3]);
        for i in (0..n).rev() {
            let j = &self.joints[i];
            let c = add(origin[i], mv(&rot[i], j.com));
            let i_world = mm(&mm(&rot[i], &j.inertia), &tr(&rot[i]));
            let p_i = axis_point[i];
            let rc = sub(c, p_i);
            let a_c = add(
                a_refs[i],
                add(cross(wds[i], rc), cross(ws[i], cross(ws[i], rc))),
            );
            let force = scale(j.mass, a_c);
            let moment = add(mv(&i_world, wds[i]), cross(ws[i], mv(&i_world, ws[i])));
            let f_i = add(force, f_next);
            let mut n_i = add(moment, cross(rc, force));
            if i + 1 < n {
                n_i = add(n_i, add(n_next, cross(sub(p_next, p_i), f_next)));
            }
            tau[i] = if j.revolute {
                dot(n_i, axis[i])
            } else {
                dot(f_i, axis[i])
            };
            (f_next, n_next, p_next) = (f_i, n_i, p_i);
        }
        tau
    }

    /// Inverse dynamics τ(q, q̇, q̈) in the description's own coordinates. Velocities and
    /// accelerations map like positions (P is constant).
    pub fn inverse_dynamics(&self, q: &[f64], qd: &[f64], qdd: &[f64], gravity: f64) -> Vec<f64> {
        let tau = self.rnea_relative(
            &self.to_relative(q),
            &self.to_relative(qd),
            &self.to_relative(qdd),
            gravity,
        );
        (0..self.n).map(|i| self.force(&tau, i)).collect()
    }

    /// The arm torques τ_m written into `out` without allocating (the benchmark baseline).
    pub fn arm_torque_into(&self, q: &[f64], qd: &[f64], qdd: &[f64], out: &mut [f64]) {
        let tau = self.rnea_relative(
            &self.to_relative(q),
            &self.to_relative(qd),
            &self.to_relative(qdd),
            1.0,
        );
        for (k, i) in (self.p..self.n).enumerate() {
            out[k] = self.force(&tau, i);
        }
    }

    /// H by n recursions with unit accelerations (the CRBA's result by the RNEA's route),
    /// written into `out` row-major without allocating.
    pub fn mass_matrix_into(&self, q: &[f64], out: &mut [f64]) {
        let (q, zero) = (self.to_relative(q), [0.0; MAX]);
        for j in 0..self.n {
            // A unit acceleration of coordinate j in the description's coordinates.
            let mut e = [0.0; MAX];
            e[j] = 1.0;
            let tau = self.rnea_relative(&q, &zero, &self.to_relative(&e), 0.0);
            for i in 0..self.n {
                out[i * self.n + j] = self.force(&tau, i);
            }
        }
    }

    /// The task point's world position (forward kinematics only).
    pub fn task_position(&self, q: &[f64]) -> Vec<f64> {
        let (rot, origin, _, _) = self.frames(&self.to_relative(q));
        let l = self.tool_link;
        add(origin[l], mv(&rot[l], self.tool_offset))[..self.task_dim].to_vec()
    }

    /// The task link's rotation, world ← link (forward kinematics only).
    pub fn tool_rotation(&self, q: &[f64]) -> M3 {
        self.link_rotation(q, self.tool_link)
    }

    /// Link `link`'s rotation (0-based joint index), world ← link.
    pub fn link_rotation(&self, q: &[f64], link: usize) -> M3 {
        let (rot, _, _, _) = self.frames(&self.to_relative(q));
        rot[link]
    }
}

/// Inverse dynamics τ(q, q̇, q̈) in the description's own coordinates.
pub fn inverse_dynamics(
    robot: &Robot,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: f64,
) -> Vec<f64> {
    Params::new(robot).inverse_dynamics(q, qd, qdd, gravity)
}

/// H (row-major n × n), C q̇ and g from the recursion, in the description's coordinates.
pub fn model(robot: &Robot, q: &[f64], qd: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>, Vec<f64>) {
    let params = Params::new(robot);
    let n = robot.n();
    let zero = vec![0.0; n];
    let mut flat = vec![0.0; n * n];
    params.mass_matrix_into(q, &mut flat);
    let h = flat.chunks(n).map(<[f64]>::to_vec).collect();
    let c_qd = params.inverse_dynamics(q, qd, &zero, 0.0);
    let g = params.inverse_dynamics(q, &zero, &zero, 1.0);
    (h, c_qd, g)
}

/// The task link's rotation, world ← link, numerically (forward kinematics only).
pub fn tool_rotation(robot: &Robot, q: &[f64]) -> M3 {
    Params::new(robot).tool_rotation(q)
}

/// The task point's world position, numerically (forward kinematics only).
pub fn task_position(robot: &Robot, q: &[f64]) -> Vec<f64> {
    Params::new(robot).task_position(q)
}
