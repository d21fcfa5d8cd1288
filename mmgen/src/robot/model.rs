//! The validated robot description: plain values, every number exact, SI units and radians.

use super::exact::Exact;
use crate::sym::Rational;

/// Which Denavit–Hartenberg convention the joint table uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DhConvention {
    /// `T_i = Rot_z(θ_i) Trans_z(d_i) Trans_x(a_i) Rot_x(α_i)`; link i's frame sits at joint
    /// i + 1 (the thesis's table, section 2.3).
    Standard,
    /// Craig's convention, `T_i = Rot_x(α_i) Trans_x(a_i) Rot_z(θ_i) Trans_z(d_i)`; link i's
    /// frame sits at joint i.
    Modified,
}

/// What a joint's variable moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// The variable adds to θ (radians).
    Revolute,
    /// The variable adds to d (metres).
    Prismatic,
}

/// How the arm's joint angles are measured (thesis 2.5.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AngleConvention {
    /// Each arm angle is measured from the previous link (standard DH).
    Relative,
    /// Each arm angle is measured from the platform, as on the thesis's belt-driven arm;
    /// the relative angles follow by the P transform of (2.25) and (2.32).
    Absolute,
}

/// Which components of the task point's world position form the task space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskKind {
    /// World x and y: an arm moving in the floor plane, as in (2.3).
    Planar,
    /// World x, y and z.
    Position,
}

impl TaskKind {
    /// The dimension of the task space.
    pub const fn dim(self) -> usize {
        match self {
            Self::Planar => 2,
            Self::Position => 3,
        }
    }
}

/// A constant angle `k · π/2`, kept as `k mod 4` so its sine and cosine are exact integers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct QuarterTurns(u8);

impl QuarterTurns {
    /// `k · π/2` for any integer `k`.
    pub const fn new(k: i64) -> Self {
        Self(k.rem_euclid(4) as u8)
    }

    /// `k mod 4`.
    pub const fn count(self) -> u8 {
        self.0
    }

    /// The exact cosine: 1, 0, −1 or 0.
    pub const fn cos(self) -> i8 {
        [1, 0, -1, 0][self.0 as usize]
    }

    /// The exact sine: 0, 1, 0 or −1.
    pub const fn sin(self) -> i8 {
        [0, 1, 0, -1][self.0 as usize]
    }

    /// The angle in radians.
    pub fn radians(self) -> f64 {
        f64::from(self.0) * core::f64::consts::FRAC_PI_2
    }
}

/// The inertia tensor of a link about its centre of mass, in the link's frame (kg·m²).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
#[allow(missing_docs)]
pub struct Inertia {
    pub xx: Rational,
    pub yy: Rational,
    pub zz: Rational,
    pub xy: Rational,
    pub xz: Rational,
    pub yz: Rational,
}

impl Inertia {
    /// The symmetric 3×3 matrix, row-major.
    pub fn matrix(&self) -> [[Rational; 3]; 3] {
        [
            [self.xx.clone(), self.xy.clone(), self.xz.clone()],
            [self.xy.clone(), self.yy.clone(), self.yz.clone()],
            [self.xz.clone(), self.yz.clone(), self.zz.clone()],
        ]
    }
}

/// The rigid body a joint moves (thesis: link i rides on joint i).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Link {
    /// Mass in kg, ≥ 0.
    pub mass: Rational,
    /// Centre of mass in the link's frame, m.
    pub com: [Rational; 3],
    /// Inertia about the centre of mass, in the link's frame, kg·m².
    pub inertia: Inertia,
}

/// Optional per-joint limits, all ≥ 0 (a limit of 0 models a jammed joint). Velocity in m/s or
/// rad/s, acceleration in m/s² or rad/s², torque in N or N·m. For platform joints the
/// acceleration limit is the velocity loop's saturation `a_sat` of (2.1). Exact, and they may
/// hold π (`velocity = "pi/2"`): they only ever become `f64` constants of the controller.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
#[allow(missing_docs)]
pub struct Limits {
    pub velocity: Option<Exact>,
    pub acceleration: Option<Exact>,
    pub torque: Option<Exact>,
}

/// Joint friction of thesis 5.2.1: viscous `k_v q̇`, Coulomb `k_s sign(q̇)`, stiction `k_l`.
#[derive(Clone, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub struct Friction {
    pub kv: Rational,
    pub ks: Rational,
    pub kl: Rational,
}

/// One joint of the chain with the link it moves.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Joint {
    /// Unique name, used in messages and to name the task link.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// DH twist α (a quarter-turn multiple).
    pub alpha: QuarterTurns,
    /// DH length a, m.
    pub a: Rational,
    /// DH θ: the constant angle of a prismatic joint, the offset added to q of a revolute one.
    pub theta: QuarterTurns,
    /// DH d, m: the constant offset of a revolute joint, the offset added to q of a prismatic one.
    pub d: Rational,
    /// The link this joint moves.
    pub link: Link,
    /// Optional limits.
    pub limits: Limits,
    /// Optional friction model.
    pub friction: Option<Friction>,
}

/// The base: DH frame 0 expressed in the world frame (z up).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Base {
    /// Rotation, row-major; its columns are frame 0's axes in world coordinates. Exactly
    /// orthonormal with determinant +1.
    pub rotation: [[Rational; 3]; 3],
    /// Position of frame 0's origin in the world, m.
    pub translation: [Rational; 3],
}

impl Default for Base {
    fn default() -> Self {
        let (o, z) = (|| Rational::ONE, || Rational::ZERO);
        Self {
            rotation: [[o(), z(), z()], [z(), o(), z()], [z(), z(), o()]],
            translation: [z(), z(), z()],
        }
    }
}

/// The platform part of the chain and its velocity loop (2.1).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Platform {
    /// p: the number of leading joints that form the platform.
    pub dof: usize,
    /// Pure delay of the platform's velocity loop per DoF, s (the thesis: 0.35 s on each).
    pub delay: Vec<Rational>,
}

/// The task point and task space.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Task {
    /// Which world components are controlled.
    pub kind: TaskKind,
    /// Index (0-based) of the joint whose link carries the tool.
    pub link: usize,
    /// The tool point in that link's frame, m.
    pub offset: [Rational; 3],
}

/// Platform obstacle repulsion parameters of (4.1).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Obstacles {
    /// Sphere of influence d_soi, m.
    pub d_soi: Rational,
    /// Repulsion gain K_s, 1/s.
    pub k_s: Rational,
}

/// The arm weight law k = (a l² + b)(arctan(c l̇)/(π/2) + 1) of (4.3).
#[derive(Clone, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub struct WeightLaw {
    pub a: Rational,
    pub b: Rational,
    pub c: Rational,
}

/// Controller defaults (chapters 3–5).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Controller {
    /// Task stiffness K_p of (3.3), one diagonal entry per task dimension, 1/s².
    pub kp: Vec<Rational>,
    /// Task damping K_d of (3.3), one diagonal entry per task dimension, 1/s.
    pub kd: Vec<Rational>,
    /// Null-space gain K_n of (3.4), one diagonal entry per joint (3.2.2), 1/s.
    pub kn: Vec<Rational>,
    /// Control loop rate, Hz.
    pub rate: Rational,
    /// Obstacle repulsion (4.1).
    pub obstacles: Obstacles,
    /// Arm weight law (4.3).
    pub weight: WeightLaw,
}

/// A validated mobile-manipulator description.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Robot {
    /// Identifier-like name; names the generated crate.
    pub name: String,
    /// DH convention of the joint table.
    pub dh: DhConvention,
    /// Gravitational acceleration in the world frame, m/s².
    pub gravity: [Rational; 3],
    /// Frame 0 in the world.
    pub base: Base,
    /// The chain, platform joints first.
    pub joints: Vec<Joint>,
    /// Platform DoF and velocity loop.
    pub platform: Platform,
    /// Arm joint-angle convention.
    pub convention: AngleConvention,
    /// Task point.
    pub task: Task,
    /// Controller defaults.
    pub controller: Controller,
}

impl Robot {
    /// n = p + m, the number of generalised coordinates.
    pub fn n(&self) -> usize {
        self.joints.len()
    }

    /// p, the platform DoF.
    pub fn p(&self) -> usize {
        self.platform.dof
    }

    /// m, the arm DoF.
    pub fn m(&self) -> usize {
        self.n() - self.p()
    }

    /// The constant matrix P of (2.25), `q_r = P q_nr`, row-major n × n.
    ///
    /// Relative convention: the identity. Absolute convention (2.32): the identity with −1 on
    /// the sub-diagonal of the arm block below its first row, since each relative arm angle is
    /// the difference of two consecutive absolute ones: `q_r,i = q_nr,i − q_nr,i−1`.
    pub fn p_matrix(&self) -> Vec<Vec<i8>> {
        let n = self.n();
        let mut p = vec![vec![0i8; n]; n];
        for (i, row) in p.iter_mut().enumerate() {
            row[i] = 1;
            if self.convention == AngleConvention::Absolute && i > self.p() {
                row[i - 1] = -1;
            }
        }
        p
    }
}
