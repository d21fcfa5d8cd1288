//! The validated robot description: plain values, every number exact, SI units and radians.

use super::exact::Exact;
use crate::sym::{Angle, Expr, Mat3, Rational, Vec3};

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

/// How the emitted dynamics hold the inertial parameters (`[model] parameters`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ParameterForm {
    /// Folded into the code as constants: the description's numbers (the default).
    #[default]
    Specialised,
    /// The arm rows' base parameters β are an argument of every dynamics function (the
    /// emitted `Parameters`), so identified values apply without regenerating.
    Runtime,
}

/// What the task controls: which components of the tool point's world position, and whether
/// the tool's orientation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskKind {
    /// World x and y: an arm moving in the floor plane, as in (2.3).
    Planar,
    /// World x, y and z.
    Position,
    /// World x, y and the tool's heading about world z, `atan2(R₁₀, R₀₀)` of the tool
    /// rotation R (world ← tool): the direction of the tool's x axis in the floor plane.
    PlanarPose,
    /// World x, y, z and the tool's orientation: 6 task coordinates, the point's linear
    /// velocity then the tool's angular velocity, both in the world frame.
    Pose,
}

impl TaskKind {
    /// The dimension of the task space.
    pub const fn dim(self) -> usize {
        match self {
            Self::Planar => 2,
            Self::Position | Self::PlanarPose => 3,
            Self::Pose => 6,
        }
    }

    /// How many world coordinates of the tool point the task holds: 2 in the floor plane
    /// (x, y), 3 in space.
    pub const fn point_dim(self) -> usize {
        match self {
            Self::Planar | Self::PlanarPose => 2,
            Self::Position | Self::Pose => 3,
        }
    }

    /// The description's name of the kind.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Planar => "planar",
            Self::Position => "position",
            Self::PlanarPose => "planar_pose",
            Self::Pose => "pose",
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

/// An inertia tensor about a body's centre of mass (kg·m²), as a description writes it.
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

/// The rigid body a joint moves (thesis: link i rides on joint i), with everything merged into
/// it exactly (fixed links, and links off the chain frozen at zero).
///
/// The centre of mass and the inertia are constant expressions: rationals, or — where a body
/// was given in a frame at a constant angle other than a quarter turn — exact expressions in
/// the robot's constant angles ([`Robot::constant_angles`]).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Link {
    /// Mass in kg, ≥ 0.
    pub mass: Rational,
    /// Centre of mass in the link's frame, m.
    pub com: Vec3,
    /// Inertia about the centre of mass, in the link's frame axes, kg·m², row-major.
    pub inertia: Mat3,
}

impl Link {
    /// A body given by rationals in the link's own axes.
    pub fn new(mass: Rational, com: &[Rational; 3], inertia: &Inertia) -> Self {
        Self {
            mass,
            com: crate::sym::matrix::constant_vec(com),
            inertia: crate::sym::matrix::constant_mat(&inertia.matrix()),
        }
    }
}

/// Optional per-joint limits. Position limits `lower ≤ upper` of any sign; the rest ≥ 0 (a limit of 0 models a jammed joint). Velocity in m/s or
/// rad/s, acceleration in m/s² or rad/s², torque in N or N·m. For platform joints the
/// acceleration limit is the velocity loop's saturation `a_sat` of (2.1). Exact, and they may
/// hold π (`velocity = "pi/2"`): they only ever become `f64` constants of the controller.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
#[allow(missing_docs)]
pub struct Limits {
    /// Position limits, rad or m (any sign; `lower ≤ upper`).
    pub lower: Option<Exact>,
    pub upper: Option<Exact>,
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

/// A constant angle of a description, `k·π/2 + φ`: a quarter-turn part, exact as integers, and
/// optionally one of the robot's constant-angle symbols φ ([`Robot::constant_angles`]), exact as
/// a symbol of the canonical form.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ConstAngle {
    /// The quarter turns k.
    pub quarter: QuarterTurns,
    /// The constant-angle symbol φ (an index into [`Robot::constant_angles`]), if any.
    pub symbol: Option<usize>,
    /// `true` for `k·π/2 − φ`: an angle and its opposite share one symbol, so that frames at
    /// `+θ` and `−θ` cancel exactly.
    pub negated: bool,
}

impl ConstAngle {
    /// `k · π/2`.
    pub const fn quarter_turns(k: i64) -> Self {
        Self {
            quarter: QuarterTurns::new(k),
            symbol: None,
            negated: false,
        }
    }

    /// The angle of the symbolic engine.
    pub fn angle(self) -> Angle {
        let base = self.symbol.and_then(Angle::constant).unwrap_or(Angle::ZERO);
        let base = if self.negated { base.negated() } else { base };
        base.plus_quarter_turns(i64::from(self.quarter.count()))
    }

    /// Its exact cosine.
    pub fn cos(self) -> Expr {
        Expr::cos(self.angle())
    }

    /// Its exact sine.
    pub fn sin(self) -> Expr {
        Expr::sin(self.angle())
    }

    /// Its value in radians, given the robot's constant angles.
    pub fn radians(self, angles: &[ConstantAngle]) -> f64 {
        let phi = self.symbol.map_or(0.0, |f| angles[f].radians());
        self.quarter.radians() + if self.negated { -phi } else { phi }
    }
}

/// What one of the robot's constant-angle symbols φ stands for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ConstantAngle {
    /// An angle written in the description (or URDF), exactly.
    Value(Exact),
    /// `atan2(y, x)`: the azimuth of a joint axis, so that `cos φ = x / √(x² + y²)`.
    Direction {
        /// The sine's numerator.
        y: Rational,
        /// The cosine's numerator.
        x: Rational,
    },
    /// `atan2(√h, z)`: the inclination of a joint axis `(x, y, z)` from z, `h = x² + y²`
    /// (when `√h` is not rational).
    Inclination {
        /// `x² + y²`.
        horizontal_squared: Rational,
        /// The axis's z.
        z: Rational,
    },
}

impl ConstantAngle {
    /// The nearest `f64` of the angle, radians.
    pub fn radians(&self) -> f64 {
        match self {
            Self::Value(v) => v.to_f64(),
            Self::Direction { y, x } => y.to_f64().atan2(x.to_f64()),
            Self::Inclination {
                horizontal_squared,
                z,
            } => horizontal_squared.to_f64().sqrt().atan2(z.to_f64()),
        }
    }
}

/// A constant angle within 10⁻⁶ of a quarter-turn multiple, read as that multiple (URDFs write
/// π/2 as `1.57079632679`): `mmgen check` lists each with its size.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Rounding {
    /// Where it was written, `file:line:col`.
    pub location: String,
    /// What the angle is (`roll of joint "elbow_joint"`).
    pub what: String,
    /// The angle as written.
    pub angle: ConstantAngle,
    /// The multiple of π/2 it was read as.
    pub quarter_turns: i64,
}

/// π/2 to 37 decimals, so that `written − k·π/2` keeps its digits when the two nearly cancel.
const HALF_PI: &str = "1.5707963267948966192313216916397514421";

impl Rounding {
    /// `written − k·π/2`, radians. For an angle written as a number (or a multiple of π) the
    /// difference is taken exactly, then rounded once: in `f64` it would be a few ulps of π/2
    /// (`1.5707963267949 − π/2` is 3.38·10⁻¹⁵, not the 3.55·10⁻¹⁵ of `f64` subtraction).
    pub fn size(&self) -> f64 {
        let k = Rational::from(self.quarter_turns);
        match &self.angle {
            ConstantAngle::Value(v) if v.pi_power == 0 => {
                if let Ok(half_pi) = Rational::parse_decimal(HALF_PI) {
                    return (&v.value - &(&k * &half_pi)).to_f64();
                }
            }
            // (x − k/2)·π, exactly up to the last multiplication.
            ConstantAngle::Value(v) if v.pi_power == 1 => {
                return (&v.value - &(&k * &Rational::HALF)).to_f64() * core::f64::consts::PI;
            }
            _ => {}
        }
        self.angle.radians() - self.quarter_turns as f64 * core::f64::consts::FRAC_PI_2
    }
}

/// A constant rigid transform `(R, p)`, exact: the rotation's and translation's entries are
/// constant expressions (rationals, or exact in the robot's constant angles).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    /// Rotation, row-major: its columns are the frame's axes in the outer frame.
    pub rotation: Mat3,
    /// The frame's origin in the outer frame, m.
    pub translation: Vec3,
}

impl Default for Frame {
    fn default() -> Self {
        Self::identity()
    }
}

impl Frame {
    /// The identity.
    pub fn identity() -> Self {
        let (o, z) = (Expr::one, Expr::zero);
        Self {
            rotation: [[o(), z(), z()], [z(), o(), z()], [z(), z(), o()]],
            translation: [z(), z(), z()],
        }
    }

    /// `self · other`.
    pub fn then(&self, other: &Frame) -> Frame {
        use crate::sym::matrix::{mat_mul, mat_vec, vec_add};
        Frame {
            rotation: mat_mul(&self.rotation, &other.rotation),
            translation: vec_add(
                &self.translation,
                &mat_vec(&self.rotation, &other.translation),
            ),
        }
    }

    /// A point given in this frame, in the outer frame.
    pub fn point(&self, local: &Vec3) -> Vec3 {
        use crate::sym::matrix::{mat_vec, vec_add};
        vec_add(&self.translation, &mat_vec(&self.rotation, local))
    }
}

/// The Denavit–Hartenberg parameters of a joint given as a DH row.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Dh {
    /// DH twist α.
    pub alpha: ConstAngle,
    /// DH length a, m.
    pub a: Rational,
    /// DH θ: the constant angle of a prismatic joint, the offset added to q of a revolute one.
    pub theta: ConstAngle,
    /// DH d, m: the constant offset of a revolute joint, the offset added to q of a prismatic one.
    pub d: Rational,
}

/// How a joint's frame follows from its parent's.
#[derive(Clone, Debug, PartialEq, Eq)]
#[allow(
    clippy::large_enum_variant,
    reason = "a description holds a few joints, built once: boxing would buy nothing"
)]
pub enum Geometry {
    /// A DH row, in the robot's [`DhConvention`].
    Dh(Dh),
    /// `T_i = before · Z(q_i) · after`, with `Z` the rotation about (revolute) or translation
    /// along (prismatic) the z axis: the URDF way (`before` = origin · a frame taking z to the
    /// axis, `after` = that frame's inverse), with any fixed joints before it folded in.
    Frames {
        /// The constant transform before the motion.
        before: Frame,
        /// The constant transform after it.
        after: Frame,
    },
}

/// One joint of the chain with the link it moves.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Joint {
    /// Unique name, used in messages and to name the task link.
    pub name: String,
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Its frame relative to the previous joint's.
    pub geometry: Geometry,
    /// The link this joint moves.
    pub link: Link,
    /// Optional limits.
    pub limits: Limits,
    /// Optional friction model.
    pub friction: Option<Friction>,
}

impl Joint {
    /// Its DH row, if it was given as one.
    pub fn dh(&self) -> Option<&Dh> {
        match &self.geometry {
            Geometry::Dh(dh) => Some(dh),
            Geometry::Frames { .. } => None,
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
    /// `Some` for a differential drive (`kind = "differential"`): the platform's coordinates
    /// are x, y and the yaw, and it moves only as its wheels roll, `q̇_p = S(θ) (v, ω)`.
    pub drive: Option<Drive>,
}

/// A differential drive: the rolling constraint's geometry and its (v, ω) limits.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Drive {
    /// `x_a`, m: the wheel axle's midpoint on the platform frame's x axis, forward positive.
    pub axle: Rational,
    /// The wheels' radius, m.
    pub wheel_radius: Rational,
    /// The distance between the wheels' contact points, m.
    pub track: Rational,
    /// |v| (m/s) and |ω| (rad/s) limits, where given.
    pub velocity: [Option<Rational>; 2],
    /// |v̇| (m/s²) and |ω̇| (rad/s²) limits, where given.
    pub acceleration: [Option<Rational>; 2],
}

/// The task point and task space.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Task {
    /// Which world components are controlled.
    pub kind: TaskKind,
    /// Index (0-based) of the joint whose link carries the tool.
    pub link: usize,
    /// The tool point in that link's frame, m (a constant expression: a tool on a fixed child
    /// link at a constant angle is exact in that angle).
    pub offset: Vec3,
    /// The tool frame's orientation in that link's frame (the identity, or the rotation of
    /// the fixed links between it and a URDF's tip): the orientation a pose task controls.
    pub rotation: Mat3,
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
    /// The null-space posture law's rate K_r (1/s): the arm returns to its rest critically
    /// damped, `q̈*_m = K_r² (q_rest − q)_m − 2 K_r q̇_m`, through the null space;
    /// zero turns it off.
    pub posture_gain: Rational,
    /// The heading law's rate K_h (1/s) of a differential drive: the base turns towards the
    /// task's motion, critically damped (`mmgen_runtime::Heading`); zero turns it off. Not
    /// used by a holonomic platform.
    pub heading_gain: Rational,
    /// The heading law's look-ahead time τ (s): the base faces the task point moved τ along its
    /// reference velocity.
    pub look_ahead: Rational,
    /// The arm's rest posture, one entry per arm joint (rad or m); `None`: each joint's
    /// mid-range where it has both position limits, else 0 ([`Robot::rest`]).
    pub rest: Option<Vec<Rational>>,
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
    /// Frame 0 in the world (z up); exactly a rotation.
    pub base: Frame,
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
    /// Whether the dynamics take their inertial parameters at run time.
    pub parameters: ParameterForm,
    /// The constant-angle symbols φ the model's expressions may hold (0-based).
    pub constant_angles: Vec<ConstantAngle>,
    /// Constant angles read as the nearest quarter turn.
    pub roundings: Vec<Rounding>,
    /// The other files the description was read from (its URDF), as found: what a build
    /// that embeds the model must watch.
    pub files: Vec<std::path::PathBuf>,
}

impl Robot {
    /// n = p + m, the number of generalised coordinates.
    pub fn n(&self) -> usize {
        self.joints.len()
    }

    /// A differential drive's velocity map `q̇ = T(q) u`, exact (`None` for a holonomic
    /// platform): `u = (v, ω, v⊥, q̇_m)` in the velocity slots, the drive on the first three
    /// joints (x, y, θ) with its axle offset ([`crate::VelocityMap::differential`]).
    pub fn velocity_map(&self) -> Option<crate::sym::VelocityMap> {
        let drive = self.platform.drive.as_ref()?;
        crate::sym::VelocityMap::differential(self.n(), &drive.axle).ok()
    }

    /// The values of the constant angles, radians: what a [`crate::Point`] evaluates them at,
    /// and the emitted constants follow from.
    pub fn constant_angle_values(&self) -> Vec<f64> {
        self.constant_angles
            .iter()
            .map(ConstantAngle::radians)
            .collect()
    }

    /// p, the platform DoF.
    pub fn p(&self) -> usize {
        self.platform.dof
    }

    /// The arm's rest posture for the posture law: the description's `rest`, or each arm
    /// joint's mid-range where it has both position limits, else 0 (rad or m).
    pub fn rest(&self) -> Vec<f64> {
        match &self.controller.rest {
            Some(rest) => rest.iter().map(Rational::to_f64).collect(),
            None => self.joints[self.p()..]
                .iter()
                .map(|j| match (&j.limits.lower, &j.limits.upper) {
                    (Some(lo), Some(hi)) => 0.5 * (lo.to_f64() + hi.to_f64()),
                    _ => 0.0,
                })
                .collect(),
        }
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
