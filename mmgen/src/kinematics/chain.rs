//! Forward kinematics of the chain and the link Jacobians of (2.12), symbolically.

use super::dh::joint_transform;
use crate::robot::{Robot, TaskKind};
use crate::sym::matrix::{Mat3, Vec3, cross, mat_mul, mat_vec, transpose, vec_add, vec_sub};
use crate::sym::{Expr, Var};

/// Which joint coordinates expressions are written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coordinates {
    /// Relative (standard DH) angles q_r.
    Relative,
    /// The description's own convention q_nr, related by `q_r = P q_nr` (2.25); for a relative
    /// description the same as [`Coordinates::Relative`].
    Robot,
}

/// Which part of the chain, and in which base frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Span {
    /// All joints, with the description's base transform: positions in the world frame.
    Whole,
    /// The arm joints only, on a fixed base at frame p: the fixed-base arm model of (2.9).
    ArmOnFixedPlatform,
}

/// Symbolic kinematics of a chain: per link its frame, centre of mass and Jacobians.
///
/// Links are indexed by their joint's global 0-based index; `links` holds those of the chain
/// in order (all joints, or the arm joints only).
#[derive(Clone, Debug)]
pub struct Kinematics {
    /// n, the number of generalised coordinates of the robot (columns of every Jacobian).
    pub n: usize,
    /// Global index of the first joint in the chain (0, or p for the arm alone).
    pub first: usize,
    /// The coordinates every expression is written in.
    pub coordinates: Coordinates,
    /// Per link: the rotation of its frame in the base frame.
    pub rotation: Vec<Mat3>,
    /// Per link: its frame's origin in the base frame, m.
    pub origin: Vec<Vec3>,
    /// Per link: its centre of mass in the base frame, m.
    pub com: Vec<Vec3>,
    /// Per link, per column j < n: `∂com/∂q_j`, the linear Jacobian J_L of (2.12), m.
    pub j_lin: Vec<Vec<Vec3>>,
    /// Per link, per column j < n: the angular Jacobian J_A of (2.12) (ω = J_A q̇), in the
    /// base frame: the axes of the revolute joints up to the link (relative coordinates),
    /// times P in the robot's coordinates (`ω = J_A,r q̇_r = J_A,r P q̇_nr`).
    pub j_ang: Vec<Vec<Vec3>>,
    /// Per link, per column: `Rᵀ J_L`, the centre of mass's velocity Jacobian in the link's own
    /// frame. Built recursively from the joint transforms, so an entry involves only the joints
    /// between the column's joint and the link, never the base or the joints before: the form
    /// the inertia matrix is summed in (by the dynamics), whose terms are invariant under
    /// the frame.
    pub j_lin_body: Vec<Vec<Vec3>>,
    /// Per link, per column: `Rᵀ J_A`, the angular Jacobian in the link's own frame.
    pub j_ang_body: Vec<Vec<Vec3>>,
}

fn map_vec(v: &Vec3, f: &impl Fn(&Expr) -> Expr) -> Vec3 {
    core::array::from_fn(|i| f(&v[i]))
}

fn map_mat(m: &Mat3, f: &impl Fn(&Expr) -> Expr) -> Mat3 {
    core::array::from_fn(|i| map_vec(&m[i], f))
}

impl Kinematics {
    /// Derives the kinematics of `span` of `robot` in `coordinates`.
    pub fn new(robot: &Robot, span: Span, coordinates: Coordinates) -> Self {
        let n = robot.n();
        let first = match span {
            Span::Whole => 0,
            Span::ArmOnFixedPlatform => robot.p(),
        };
        let (mut r, mut o) = match span {
            Span::Whole => (robot.base.rotation.clone(), robot.base.translation.clone()),
            Span::ArmOnFixedPlatform => {
                let identity = crate::robot::Frame::identity();
                (identity.rotation, identity.translation)
            }
        };
        let p: Vec<Vec<i64>> = robot
            .p_matrix()
            .iter()
            .map(|row| row.iter().map(|&x| i64::from(x)).collect())
            .collect();
        let to_coordinates = |e: &Expr| match coordinates {
            Coordinates::Relative => e.clone(),
            // P is the robot's own (square, at most MAX_JOINTS wide): only the key capacity
            // can be exceeded.
            Coordinates::Robot => e
                .substitute_linear(&p)
                .unwrap_or_else(|_| crate::sym::capacity_overflow()),
        };
        let mut k = Kinematics {
            n,
            first,
            coordinates,
            rotation: Vec::new(),
            origin: Vec::new(),
            com: Vec::new(),
            j_lin: Vec::new(),
            j_ang: Vec::new(),
            j_lin_body: Vec::new(),
            j_ang_body: Vec::new(),
        };
        // Body-frame columns of the previous link (relative coordinates): per joint j so far,
        // its axis z_j and the vector r_j from a point of that axis to the link's origin, both
        // in the link's frame. The base frame enters with the first link.
        let base = match span {
            Span::Whole => robot.base.clone(),
            Span::ArmOnFixedPlatform => crate::robot::Frame::identity(),
        };
        let mut z_body: Vec<Vec3> = Vec::new();
        let mut r_body: Vec<Vec3> = Vec::new();
        let zero = || [Expr::zero(), Expr::zero(), Expr::zero()];
        // Joint axes in relative coordinates (zero for prismatic joints and those off the chain).
        let mut axes: Vec<Vec3> = (0..n).map(|_| zero()).collect();
        for (i, joint) in robot.joints.iter().enumerate().skip(first) {
            let revolute = joint.kind == crate::robot::JointKind::Revolute;
            // T_world,i = T_world,i−1 · T_i, in relative coordinates; the joint turns about
            // the z axis of its `before` frame.
            let (t, axis, point) = joint_transform(joint, i, robot.dh);
            if revolute {
                axes[i] = mat_vec(&r, &axis);
            }
            // This link's frame in the previous one's (in the base's for the first link).
            let (local, axis, point) = if i == first {
                (
                    base.then(&t),
                    mat_vec(&base.rotation, &axis),
                    base.point(&point),
                )
            } else {
                (t.clone(), axis, point)
            };
            let rt = transpose(&local.rotation);
            for (z, rj) in z_body.iter_mut().zip(r_body.iter_mut()) {
                *z = mat_vec(&rt, z);
                *rj = mat_vec(&rt, &vec_add(rj, &local.translation));
            }
            z_body.push(mat_vec(&rt, &axis));
            r_body.push(mat_vec(&rt, &vec_sub(&local.translation, &point)));
            o = vec_add(&o, &mat_vec(&r, &t.translation));
            r = mat_mul(&r, &t.rotation);
            let com_r = vec_add(&o, &mat_vec(&r, &joint.link.com));
            let (rotation, origin, com) = (
                map_mat(&r, &to_coordinates),
                map_vec(&o, &to_coordinates),
                map_vec(&com_r, &to_coordinates),
            );
            let j_lin = (0..n)
                .map(|j| map_vec(&com, &|e| e.diff(Var::Q(j))))
                .collect();
            // ω = Σ_{j ≤ i} axis_j q̇_r,j; in the robot's coordinates column k is Σ_j axis_j P_jk.
            let j_ang = (0..n)
                .map(|k| {
                    let mut column = zero();
                    for j in first..=i {
                        let weight = match coordinates {
                            Coordinates::Relative => i64::from(j == k),
                            Coordinates::Robot => p[j][k],
                        };
                        if weight != 0 {
                            let w = crate::sym::Rational::from(weight);
                            for (c, a) in column.iter_mut().zip(&axes[j]) {
                                *c = &*c + &to_coordinates(a).scale(w.clone());
                            }
                        }
                    }
                    column
                })
                .collect();
            // Relative-coordinate columns: revolute j moves the centre by z_j × (r_j + c) and
            // turns the link about z_j; prismatic j moves it along z_j.
            let columns: Vec<(Vec3, Vec3)> = (first..=i)
                .map(|j| {
                    let (z, rj) = (&z_body[j - first], &r_body[j - first]);
                    if robot.joints[j].kind == crate::robot::JointKind::Revolute {
                        (cross(z, &vec_add(rj, &joint.link.com)), z.clone())
                    } else {
                        (z.clone(), zero())
                    }
                })
                .collect();
            let (j_lin_body, j_ang_body): (Vec<Vec3>, Vec<Vec3>) = (0..n)
                .map(|kk| {
                    let (mut lin, mut ang) = (zero(), zero());
                    for j in first..=i {
                        let weight = match coordinates {
                            Coordinates::Relative => i64::from(j == kk),
                            Coordinates::Robot => p[j][kk],
                        };
                        if weight != 0 {
                            let w = crate::sym::Rational::from(weight);
                            let (l, a) = &columns[j - first];
                            for c in 0..3 {
                                lin[c] = &lin[c] + &to_coordinates(&l[c]).scale(w.clone());
                                ang[c] = &ang[c] + &to_coordinates(&a[c]).scale(w.clone());
                            }
                        }
                    }
                    (lin, ang)
                })
                .unzip();
            k.j_lin_body.push(j_lin_body);
            k.j_ang_body.push(j_ang_body);
            k.rotation.push(rotation);
            k.origin.push(origin);
            k.com.push(com);
            k.j_lin.push(j_lin);
            k.j_ang.push(j_ang);
        }
        k
    }

    /// The chain's links, as global joint indices.
    pub fn links(&self) -> core::ops::Range<usize> {
        self.first..self.first + self.rotation.len()
    }

    /// The position in the base frame of a point given in link `link`'s frame.
    pub fn point(&self, link: usize, local: &Vec3) -> Vec3 {
        let l = link - self.first;
        vec_add(&self.origin[l], &mat_vec(&self.rotation[l], local))
    }
}

/// The task: the tool point's forward kinematics, the tool's rotation, the task Jacobian, J̇ q̇
/// and J̇ (for (3.2)), in world coordinates.
///
/// Every task row is a trig polynomial except the heading row of a planar-pose task on a robot
/// whose tool can tilt out of the floor plane. With ω = J_A q̇ the tool's angular velocity and
/// r₀ = (R₀₀, R₁₀, R₂₀) its x axis, the heading ψ = atan2(R₁₀, R₀₀) has the rate
/// `ψ̇ = ω_z − R₂₀ (R₀₀ ω_x + R₁₀ ω_y) / D`, `D = R₀₀² + R₁₀²` (from `ṙ₀ = ω × r₀`), a rational
/// function whose canonical numerator over D would be far larger than its pieces. There
/// [`Task::heading`] holds the pieces, J_A, J̇_A, ω, J̇_A q̇ and r₀, and the emitted code
/// combines them numerically; where R₂₀ is identically zero (every axis vertical, as on the
/// thesis's robot) ψ̇ = ω_z exactly and the heading row is J_A's z row.
#[derive(Clone, Debug)]
pub struct Task {
    /// The tool point's world coordinates: x, y (planar kinds) or x, y, z, m.
    pub position: Vec<Expr>,
    /// The tool's rotation, world ← tool frame (the task link's, turned by the fixed rotation
    /// to a URDF's tip).
    pub rotation: Mat3,
    /// `J`, row-major rows × n: `∂x/∂q` for the point's rows, then the heading's row (unless
    /// [`Task::heading`] is set) or the angular velocity's three rows (`ω = J_A q̇`, world
    /// frame).
    pub jacobian: Vec<Vec<Expr>>,
    /// `J̇ q̇`, the velocity-product term of ẍ = J q̈ + J̇ q̇, in the rows of `jacobian`.
    pub jacobian_dot_qd: Vec<Expr>,
    /// `J̇ = Σ_k ∂J/∂q_k q̇_k`, in the rows of `jacobian`.
    pub jacobian_dot: Vec<Vec<Expr>>,
    /// The pieces of a heading row that is not a polynomial.
    pub heading: Option<Heading>,
}

/// What the heading row of a planar-pose task on a tilting tool is computed from.
#[derive(Clone, Debug)]
pub struct Heading {
    /// `J_A`, the tool's angular Jacobian (world frame), 3 × n.
    pub angular: Vec<Vec<Expr>>,
    /// `J̇_A`, 3 × n.
    pub angular_dot: Vec<Vec<Expr>>,
    /// `ω = J_A q̇`.
    pub omega: Vec<Expr>,
    /// `J̇_A q̇`.
    pub alpha: Vec<Expr>,
    /// The tool's x axis in the world, r₀ = (R₀₀, R₁₀, R₂₀).
    pub x_axis: Vec<Expr>,
}

impl Task {
    /// Derives the task quantities from whole-chain kinematics (derived afresh, in the same
    /// coordinates, when `kinematics` spans only the arm).
    pub fn new(robot: &Robot, kinematics: &Kinematics) -> Self {
        if kinematics.first != 0 {
            return Self::new(
                robot,
                &Kinematics::new(robot, Span::Whole, kinematics.coordinates),
            );
        }
        let n = kinematics.n;
        let link = robot.task.link;
        let point = kinematics.point(link, &robot.task.offset);
        let rotation = mat_mul(&kinematics.rotation[link], &robot.task.rotation);
        let position: Vec<Expr> = point[..robot.task.kind.point_dim()].to_vec();
        let mut jacobian = jacobian_of(&position, n);
        // ω = J_A q̇ of the task link (2.12), world frame, in the robot's coordinates.
        let angular: Vec<Vec<Expr>> = (0..3)
            .map(|c| {
                (0..n)
                    .map(|j| kinematics.j_ang[link][j][c].clone())
                    .collect()
            })
            .collect();
        let mut heading = None;
        match robot.task.kind {
            TaskKind::Planar | TaskKind::Position => {}
            TaskKind::Pose => jacobian.extend(angular),
            // ψ̇ = ω_z when the tool's x axis never leaves the floor plane (R₂₀ = 0).
            TaskKind::PlanarPose if rotation[2][0].is_zero() => {
                jacobian.push(angular[2].clone());
            }
            TaskKind::PlanarPose => {
                heading = Some(Heading {
                    angular_dot: time_derivative(&angular, n),
                    omega: velocity(&angular),
                    alpha: velocity_product(&angular),
                    x_axis: (0..3).map(|r| rotation[r][0].clone()).collect(),
                    angular,
                });
            }
        }
        Task {
            jacobian_dot_qd: velocity_product(&jacobian),
            jacobian_dot: time_derivative(&jacobian, n),
            position,
            rotation,
            jacobian,
            heading,
        }
    }
}

/// `J q̇`, one entry per row of `jacobian`.
fn velocity(jacobian: &[Vec<Expr>]) -> Vec<Expr> {
    jacobian
        .iter()
        .map(|row| {
            row.iter()
                .enumerate()
                .map(|(j, e)| e.mul_var(Var::Qd(j)))
                .sum()
        })
        .collect()
}

/// `Ẋ = Σ_k ∂X/∂q_k q̇_k` of a matrix of the robot's `n` joints that depends on q only (the
/// kinematic and inertia terms), built directly so that no velocity term can be mistaken for
/// one to differentiate.
pub fn time_derivative(m: &[Vec<Expr>], n: usize) -> Vec<Vec<Expr>> {
    m.iter()
        .map(|row| {
            row.iter()
                .map(|e| (0..n).map(|k| e.diff(Var::Q(k)).mul_var(Var::Qd(k))).sum())
                .collect()
        })
        .collect()
}

/// `∂x/∂q`, one row per entry of `x`, over `n` coordinates.
pub fn jacobian_of(x: &[Expr], n: usize) -> Vec<Vec<Expr>> {
    x.iter()
        .map(|e| (0..n).map(|j| e.diff(Var::Q(j))).collect())
        .collect()
}

/// `J̇ q̇ = Σ_k ∂(J q̇)/∂q_k q̇_k` for a Jacobian `J(q)`: the q̈-free part of `d/dt (J q̇)`.
pub fn velocity_product(jacobian: &[Vec<Expr>]) -> Vec<Expr> {
    jacobian
        .iter()
        .zip(velocity(jacobian))
        .map(|(row, velocity)| {
            (0..row.len())
                .map(|k| velocity.diff(Var::Q(k)).mul_var(Var::Qd(k)))
                .sum()
        })
        .collect()
}
