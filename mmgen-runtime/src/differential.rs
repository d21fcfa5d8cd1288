//! Differential-drive platforms: the model of a robot whose base rolls on two wheels in its
//! quasi-velocities ([`Differential`], which documents the derivation), the drive's geometry
//! and limits ([`Drive`]), and the heading law for the direction it cannot move in
//! ([`Heading`]).

use crate::Model;
use crate::linalg::{dot, mat_vec};
use crate::math;

/// A differential drive's geometry and limits.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Drive {
    /// `x_a`, m: the wheel axle's midpoint on the platform frame's x axis, forward positive (0
    /// when the platform frame is at the axle; −0.2 when the frame is 0.2 m ahead of it).
    pub axle: f64,
    /// The wheels' radius, m.
    pub wheel_radius: f64,
    /// The distance between the two wheels' contact points, m.
    pub track: f64,
    /// `|v| ≤ velocity[0]` (m/s), `|ω| ≤ velocity[1]` (rad/s); +∞ where none is given.
    pub velocity: [f64; 2],
    /// `|v̇| ≤ acceleration[0]` (m/s²), `|ω̇| ≤ acceleration[1]` (rad/s²); +∞ where none is
    /// given.
    pub acceleration: [f64; 2],
}

/// A 3 × 2 matrix of the platform's joint velocities per (v, ω).
type Columns = [[f64; 2]; 3];

impl Drive {
    /// `S` and `∂S/∂θ` at the heading whose sine and cosine are `s` and `c`: the one place
    /// the rolling map is written (`Ṡ = ω ∂S/∂θ`).
    fn columns(&self, s: f64, c: f64) -> (Columns, Columns) {
        let a = self.axle;
        (
            [[c, a * s], [s, -a * c], [0.0, 1.0]],
            [[-s, a * c], [c, a * s], [0.0, 0.0]],
        )
    }

    /// `ν = S⁺ q̇_p` with S given: its columns are orthogonal, `SᵀS = diag(1, 1 + x_a²)`.
    fn least_squares(&self, s: &Columns, qd_p: &[f64; 3]) -> [f64; 2] {
        let norm = [1.0, 1.0 + self.axle * self.axle];
        core::array::from_fn(|j| (0..3).map(|i| s[i][j] * qd_p[i]).sum::<f64>() / norm[j])
    }

    /// `S(θ)`, 3 × 2: `q̇_p = S ν`.
    #[must_use]
    pub fn s(&self, theta: f64) -> [[f64; 2]; 3] {
        let (s, c) = math::sin_cos(theta);
        self.columns(s, c).0
    }

    /// `q̇_p = S(θ) ν`: the platform's joint velocities (world ẋ, ẏ, θ̇) of `nu = (v, ω)`.
    #[must_use]
    pub fn joint_velocity(&self, theta: f64, nu: &[f64; 2]) -> [f64; 3] {
        mat_vec(&self.s(theta), nu)
    }

    /// `Ṡ ν = ω (∂S/∂θ) ν`, the drift of the platform's acceleration: `q̈_p = S ν̇ + Ṡ ν`.
    #[must_use]
    pub fn drift(&self, theta: f64, nu: &[f64; 2]) -> [f64; 3] {
        let (s, c) = math::sin_cos(theta);
        mat_vec(&self.columns(s, c).1, nu).map(|x| nu[1] * x)
    }

    /// `ν = S⁺ q̇_p` (least squares): the (v, ω) of joint velocities, exact when they keep the
    /// rolling constraint. S's columns are orthogonal, so `v = cos θ ẋ + sin θ ẏ` and
    /// `ω = (x_a (sin θ ẋ − cos θ ẏ) + θ̇) / (1 + x_a²)`.
    #[must_use]
    pub fn quasi_velocity(&self, theta: f64, qd_p: &[f64; 3]) -> [f64; 2] {
        self.least_squares(&self.s(theta), qd_p)
    }

    /// The braking deceleration of the platform frame's origin (world x, y), for the mobility
    /// region (4.11)–(4.13) of a differential drive: v and ω each braked at its acceleration
    /// limit, `Ö = −a_v sgn(v) e + x_a a_ω sgn(ω) e⊥` (e the heading, e⊥ its left normal; the
    /// terms in v ω and ω² of the rolling path neglected, as (4.13) takes the braking of the
    /// holonomic box along a straight line). It replaces [`crate::braking_deceleration`]'s box:
    /// with the platform's world velocity [`Drive::joint_velocity`] and it,
    /// [`crate::mobility_kappa`] gives the κ by which to scale (v, ω). Zero where a limit is
    /// infinite or a rate is zero. At the axle (x_a = 0) the braking is along the heading and
    /// exact but for the path's curvature; with an offset, v and ω stop at different times
    /// (|v|/a_v, |ω|/a_ω) while (4.11) brakes the whole velocity at one constant deceleration,
    /// so κ is then an approximation.
    #[must_use]
    pub fn braking_deceleration(&self, theta: f64, nu: &[f64; 2]) -> [f64; 2] {
        let finite = |a: f64| if a.is_finite() { a } else { 0.0 };
        let sign = |x: f64| if x == 0.0 { 0.0 } else { x.signum() };
        // S applied to the braking (v̇, ω̇): the drift's terms in v ω and ω² left out.
        let braking: [f64; 2] =
            core::array::from_fn(|i| -finite(self.acceleration[i]) * sign(nu[i]));
        let o = self.joint_velocity(theta, &braking);
        [o[0], o[1]]
    }

    /// The wheel speeds (left, right), rad/s, that give `command = (v, ω)`:
    /// `(v ∓ ω b/2) / r` with b the track and r the wheel radius.
    #[must_use]
    pub fn wheel_speeds(&self, command: &[f64; 2]) -> [f64; 2] {
        let half = 0.5 * self.track * command[1];
        [
            (command[0] - half) / self.wheel_radius,
            (command[0] + half) / self.wheel_radius,
        ]
    }

    /// `(v, ω)` of the wheel speeds (left, right), rad/s: odometry, the inverse of
    /// [`Drive::wheel_speeds`].
    #[must_use]
    pub fn from_wheels(&self, wheels: &[f64; 2]) -> [f64; 2] {
        let (l, r) = (wheels[0] * self.wheel_radius, wheels[1] * self.wheel_radius);
        [0.5 * (l + r), (r - l) / self.track]
    }
}

/// A robot model (in the joint coordinates x, y, θ, q_m) whose platform is a differential
/// drive: what [`Differential`] needs. Each crate mmgen emits for `[platform] kind =
/// "differential"` implements it for its `State`.
pub trait DifferentialDrive<const N: usize, const P: usize, const M: usize, const T: usize>:
    Model<N, P, M, T>
{
    /// The drive's geometry and limits.
    const DRIVE: Drive;
}

/// The model `S` of a differential-drive robot in its quasi-velocities
/// `u = (v, ω, v⊥ = 0, q̇_m)`. Build it with [`Model::new`] at the joint coordinates
/// `q = (x, y, θ, q_m)`; every `qd` its methods take is u, every `qdd` is u̇.
///
/// # The velocity map
/// The platform's coordinates are x, y (m, world frame) and the heading θ (rad, about world
/// z) of its frame, the joint coordinates `q = (x, y, θ, q_m)` of the holonomic model the
/// robot's crate emits. The wheels' axle midpoint A lies on the platform frame's x axis, at
/// `x_a` ([`Drive::axle`], forward positive: 0 when the frame is at the axle). A rolls without
/// slipping: its velocity is `v (cos θ, sin θ)`, and the frame turns at ω. The frame's origin
/// O = A − x_a (cos θ, sin θ) then moves at
///
/// ```text
/// q̇_p = S(θ) ν,   ν = (v, ω),   S(θ) = [ cos θ   x_a sin θ ]
///                                      [ sin θ  −x_a cos θ ]
///                                      [   0         1     ]
/// ```
///
/// and the whole robot at `q̇ = T(q) u`, `u = (ν, q̇_m)`, `T = diag(S, I)`. Differentiating,
/// `q̈ = T u̇ + Ṫ u` with `Ṫ u = (Ṡ ν, 0)`, `Ṡ = ω [[−sin θ, x_a cos θ], [cos θ, x_a sin θ],
/// [0, 0]]`: the unicycle's drift, `Ṡ ν = (−ω v sin θ + x_a ω² cos θ, ω v cos θ + x_a ω² sin θ, 0)`.
///
/// # The model in u
/// This is the robot's model seen in u. Its velocities are
/// `u = (v, ω, v⊥, q̇_m)` — N entries, like `q̇`, so that the controller's vectors keep
/// their sizes — where the third, v⊥, is the rolling constraint's slot: the axle's sideways
/// speed, zero. Its column of T is zero, so nothing in the model depends on it, and the
/// model gives it a unit weight decoupled from everything: the weighted inverse's row of a
/// coordinate that the task does not see and that no other coordinate is coupled to is zero,
/// the posture and heading laws give it no secondary, and the limits never bind it, so every
/// acceleration the controller resolves has `v̇⊥ = 0` — provided u's slot is measured as 0 and
/// a null-space reference, if one is given, has 0 there (the null-space terms of (3.4) pass the
/// slot's own entries through). A non-zero value would command nothing either: T ignores the
/// slot. Pass it as 0. In that layout, with
/// `T̄ = [S 0; 0 I]` (N × N, the zero column the slot's):
///
/// | method | in u |
/// |---|---|
/// | `jacobian` | `J_u = J T̄` (the task's velocity `ẋ = J_u u`) |
/// | `jacobian_dot_qd` | `(J T)˙ u = J̇ q̇ + J Ṫ u` with `q̇ = T u`: `ẍ = J_u u̇ + (J T)˙ u` |
/// | `jacobian_dot` | `(J T)˙ = J̇ T̄ + J Ṫ̄` |
/// | `mass_matrix` | `T̄ᵀ H T̄`, the slot's diagonal 1: the weight of (4.2) becomes `Tᵀ W T` |
/// | `mass_matrix_dot` | its rate, `Ṫ̄ᵀ H T̄ + T̄ᵀ Ḣ T̄ + T̄ᵀ H Ṫ̄` |
/// | `coriolis_qd`, `gravity` | `T̄ᵀ (C q̇ + H Ṫ u)`, `T̄ᵀ g`: `T̄ᵀ(H q̈ + C q̇ + g)` in u |
/// | `arm_torque(u, u̇)` | the arm rows (2.24) at `q̇ = T u`, `q̈ = T u̇ + Ṫ u` |
///
/// The arm rows need no projection: the rolling constraint's force acts on the platform only
/// (it has no arm component), so the arm's drives see `τ_m = H_pm q̈_p + H_m q̈_m + C_pmm q̇ + g_m`
/// with the constrained platform acceleration `q̈_p = S ν̇ + Ṡ ν`, that is
/// `τ_m = H_pm S ν̇ + H_m q̈_m + (C_pmm q̇ + H_pm Ṡ ν) + g_m`.
///
/// Every method is composed at run time from the emitted model in the joint coordinates and T
/// (two non-trivial columns: a few dozen operations). mmgen's symbolic engine derives the same
/// model exactly (`mmgen::VelocityMap`); the tests prove `(J T)˙ u = J̇ q̇ + J Ṫ u` with it and
/// check every method against it and against an independent Newton–Euler.
///
/// With that, the combined controller of (3.2)–(3.8) runs in u unchanged: the generalised
/// inverse of `J T` in the metric `Tᵀ W T`, (3.7) integrating the platform's commanded
/// `(v̇, ω̇)` into its `(v, ω)` reference ([`Model::PlatformCommand`] is `[f64; 2]`, already in
/// the body frame), (3.8) the arm torques at the constrained acceleration, and the limits in
/// u: |v| and |ω| and their rates ([`Drive::velocity`], [`Drive::acceleration`]) bound the
/// platform's command like a holonomic platform's joint limits, and the safe hold brakes v and ω
/// at their acceleration limits.
///
/// # The measured velocity
/// The controller takes the platform's measured (v, ω) — odometry, the wheels' speeds through
/// [`Drive::from_wheels`] — as u's first two entries. A velocity measured in the joint
/// coordinates maps to ν by [`Drive::quasi_velocity`] (`ν = S⁺ q̇_p`, exact for a q̇_p that
/// keeps the constraint).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Differential<S> {
    model: S,
    drive: Drive,
    /// θ, and `S(θ)` and `∂S/∂θ` there ([`Drive::columns`]).
    theta: f64,
    s: Columns,
    s_theta: Columns,
}

impl<S> Differential<S> {
    /// The holonomic model it wraps, in the joint coordinates.
    pub fn joint_model(&self) -> &S {
        &self.model
    }

    /// `q̇ = T u`.
    #[must_use]
    pub fn joint_velocity<const N: usize>(&self, u: &[f64; N]) -> [f64; N] {
        let mut qd = *u;
        qd[..3].copy_from_slice(&mat_vec(&self.s, &[u[0], u[1]]));
        qd
    }

    /// `q̈ = T u̇ + Ṫ u`.
    #[must_use]
    pub fn joint_acceleration<const N: usize>(&self, u: &[f64; N], ud: &[f64; N]) -> [f64; N] {
        let mut qdd = self.joint_velocity(ud);
        let drift = self.drift(u);
        for i in 0..2 {
            qdd[i] += drift[i];
        }
        qdd
    }

    /// `Ṡ ν = ω (∂S/∂θ) ν`'s x and y entries (its θ entry is 0).
    fn drift<const N: usize>(&self, u: &[f64; N]) -> [f64; 2] {
        let d = mat_vec(&self.s_theta, &[u[0], u[1]]);
        [u[1] * d[0], u[1] * d[1]]
    }

    /// `u` of joint velocities `qd`: ν = S⁺ q̇_p ([`Drive::quasi_velocity`]), the slot 0, the
    /// arm's unchanged.
    #[must_use]
    pub fn quasi_velocity<const N: usize>(&self, qd: &[f64; N]) -> [f64; N] {
        let nu = self.drive.least_squares(&self.s, &[qd[0], qd[1], qd[2]]);
        let mut u = *qd;
        u[0] = nu[0];
        u[1] = nu[1];
        u[2] = 0.0;
        u
    }

    /// `A C̄` of a matrix `A` with N columns in the joint coordinates and `C̄ = [C 0; 0 I]` (with
    /// `zero_arm` the arm's block 0 too).
    fn times<const N: usize, const R: usize>(
        a: &[[f64; N]; R],
        c: &Columns,
        scale: f64,
        zero_arm: bool,
    ) -> [[f64; N]; R] {
        let mut out = if zero_arm { [[0.0; N]; R] } else { *a };
        for (o, row) in out.iter_mut().zip(a) {
            for j in 0..2 {
                o[j] = scale * (0..3).map(|i| row[i] * c[i][j]).sum::<f64>();
            }
            o[2] = 0.0;
        }
        out
    }

    /// `A T̄` of a matrix `A` with N columns in the joint coordinates.
    fn right<const N: usize, const R: usize>(&self, a: &[[f64; N]; R]) -> [[f64; N]; R] {
        Self::times(a, &self.s, 1.0, false)
    }

    /// `A Ṫ̄ = ω A (∂T̄/∂θ)`: only the platform's two columns are non-zero.
    fn right_dot<const N: usize, const R: usize>(
        &self,
        a: &[[f64; N]; R],
        u: &[f64; N],
    ) -> [[f64; N]; R] {
        Self::times(a, &self.s_theta, u[1], true)
    }

    /// `T̄ᵀ v` of a vector in the joint coordinates' rows (forces).
    fn left_vec<const N: usize>(&self, f: &[f64; N]) -> [f64; N] {
        let [row] = self.right(&[*f]);
        row
    }

    /// `J̇ q̇ + J Ṫ u`, with `J` and its `J̇ q̇` given.
    fn rate<const N: usize, const R: usize>(
        &self,
        a: &[[f64; N]; R],
        a_dot_qd: &[f64; R],
        u: &[f64; N],
    ) -> [f64; R] {
        let d = self.drift(u);
        core::array::from_fn(|r| a_dot_qd[r] + a[r][0] * d[0] + a[r][1] * d[1])
    }
}

fn transpose<const N: usize>(a: &[[f64; N]; N]) -> [[f64; N]; N] {
    core::array::from_fn(|r| core::array::from_fn(|c| a[c][r]))
}

/// The platform's entries in u: v and ω bounded by the drive, the slot and the position
/// entries (x, y, θ have no box limits) unbounded.
const fn platform_limits<const N: usize>(
    inner: [f64; N],
    drive: [f64; 2],
    unbounded: f64,
) -> [f64; N] {
    let mut out = inner;
    out[0] = drive[0];
    out[1] = drive[1];
    out[2] = unbounded;
    out
}

const fn unbounded<const N: usize>(inner: [f64; N], value: f64) -> [f64; N] {
    let mut out = inner;
    out[0] = value;
    out[1] = value;
    out[2] = value;
    out
}

impl<S, const N: usize, const M: usize, const T: usize> Model<N, 3, M, T> for Differential<S>
where
    S: DifferentialDrive<N, 3, M, T>,
{
    type Pose = S::Pose;
    /// `(v, ω)`: the drive's forward speed (m/s) and turning rate (rad/s), body frame.
    type PlatformCommand = [f64; 2];
    type Parameters = S::Parameters;

    // Position limits are the joint coordinates' (x, y, θ none); the rest are u's.
    const LOWER_LIMITS: [f64; N] = unbounded(S::LOWER_LIMITS, f64::NEG_INFINITY);
    const UPPER_LIMITS: [f64; N] = unbounded(S::UPPER_LIMITS, f64::INFINITY);
    const VELOCITY_LIMITS: [f64; N] =
        platform_limits(S::VELOCITY_LIMITS, S::DRIVE.velocity, f64::INFINITY);
    const ACCELERATION_LIMITS: [f64; N] =
        platform_limits(S::ACCELERATION_LIMITS, S::DRIVE.acceleration, f64::INFINITY);
    const TORQUE_LIMITS: [f64; N] = unbounded(S::TORQUE_LIMITS, f64::INFINITY);

    #[inline]
    fn platform_command_rate(&self, qdd: &[f64; N]) -> [f64; 2] {
        [qdd[0], qdd[1]]
    }

    #[inline]
    fn platform_heading(&self) -> Option<f64> {
        Some(self.theta)
    }

    #[inline]
    fn new(q: &[f64; N]) -> Self {
        Self::with_parameters(q, &S::Parameters::default())
    }

    #[inline]
    fn with_parameters(q: &[f64; N], parameters: &Self::Parameters) -> Self {
        let (sin, cos) = math::sin_cos(q[2]);
        let (s, s_theta) = S::DRIVE.columns(sin, cos);
        Self {
            model: S::with_parameters(q, parameters),
            drive: S::DRIVE,
            theta: q[2],
            s,
            s_theta,
        }
    }

    #[inline]
    fn q(&self) -> &[f64; N] {
        self.model.q()
    }

    #[inline]
    fn pose(&self) -> S::Pose {
        self.model.pose()
    }

    fn jacobian(&self) -> [[f64; N]; T] {
        self.right(&self.model.jacobian())
    }

    fn jacobian_dot(&self, qd: &[f64; N]) -> [[f64; N]; T] {
        let j_dot = self.right(&self.model.jacobian_dot(&self.joint_velocity(qd)));
        let j_t_dot = self.right_dot(&self.model.jacobian(), qd);
        core::array::from_fn(|r| core::array::from_fn(|c| j_dot[r][c] + j_t_dot[r][c]))
    }

    fn jacobian_dot_qd(&self, qd: &[f64; N]) -> [f64; T] {
        let q_dot = self.joint_velocity(qd);
        self.rate(
            &self.model.jacobian(),
            &self.model.jacobian_dot_qd(&q_dot),
            qd,
        )
    }

    fn reach(&self) -> [f64; T] {
        self.model.reach()
    }

    fn reach_jacobian(&self) -> [[f64; N]; T] {
        self.right(&self.model.reach_jacobian())
    }

    fn reach_dot_qd(&self, qd: &[f64; N]) -> [f64; T] {
        let q_dot = self.joint_velocity(qd);
        self.rate(
            &self.model.reach_jacobian(),
            &self.model.reach_dot_qd(&q_dot),
            qd,
        )
    }

    fn mass_matrix(&self) -> [[f64; N]; N] {
        let h = self.model.mass_matrix();
        let mut out = self.right(&transpose(&self.right(&h)));
        // Symmetric: T̄ᵀ H T̄ (the inner product's transpose is its own). The slot: decoupled.
        out[2] = [0.0; N];
        out[2][2] = 1.0;
        out
    }

    fn mass_matrix_dot(&self, qd: &[f64; N]) -> [[f64; N]; N] {
        let h = self.model.mass_matrix();
        let h_dot = self.model.mass_matrix_dot(&self.joint_velocity(qd));
        // T̄ᵀ Ḣ T̄ + A + Aᵀ with A = T̄ᵀ H Ṫ̄ (Ṫ̄ᵀ H T̄ = Aᵀ, H symmetric).
        let inner = self.right(&transpose(&self.right(&h_dot)));
        let a = self.right(&transpose(&self.right_dot(&h, qd)));
        // `a` is (H Ṫ̄)ᵀ T̄ = Ṫ̄ᵀ H T̄ = Aᵀ.
        let mut out: [[f64; N]; N] =
            core::array::from_fn(|r| core::array::from_fn(|c| inner[r][c] + a[r][c] + a[c][r]));
        out[2] = [0.0; N];
        out
    }

    fn coriolis_qd(&self, qd: &[f64; N]) -> [f64; N] {
        let q_dot = self.joint_velocity(qd);
        let mut f = self.model.coriolis_qd(&q_dot);
        let h = self.model.mass_matrix();
        let d = self.drift(qd);
        for (fi, row) in f.iter_mut().zip(&h) {
            *fi += row[0] * d[0] + row[1] * d[1];
        }
        self.left_vec(&f)
    }

    fn gravity(&self) -> [f64; N] {
        self.left_vec(&self.model.gravity())
    }

    #[inline]
    fn h_m(&self) -> [[f64; M]; M] {
        self.model.h_m()
    }

    fn arm_torque(&self, qd: &[f64; N], qdd: &[f64; N]) -> [f64; M] {
        self.model
            .arm_torque(&self.joint_velocity(qd), &self.joint_acceleration(qd, qdd))
    }

    fn payload_regressor(&self, qd: &[f64; N], qdd: &[f64; N]) -> [[f64; 10]; M] {
        self.model
            .payload_regressor(&self.joint_velocity(qd), &self.joint_acceleration(qd, qdd))
    }

    fn payload_jacobian(&self) -> [[f64; N]; 6] {
        self.right(&self.model.payload_jacobian())
    }

    fn payload_jacobian_dot(&self, qd: &[f64; N]) -> [[f64; N]; 6] {
        let j = self.model.payload_jacobian();
        let j_dot = self.right(&self.model.payload_jacobian_dot(&self.joint_velocity(qd)));
        let j_t_dot = self.right_dot(&j, qd);
        core::array::from_fn(|r| core::array::from_fn(|c| j_dot[r][c] + j_t_dot[r][c]))
    }
}

/// The heading law: the secondary acceleration that turns a differential drive towards where
/// its task is going, so that motion it cannot make (sideways) is taken by the arm and by
/// turning, and the drive can then take it by rolling.
///
/// The base turns to face the *look-ahead point*: the task point moved a look-ahead time τ
/// ([`Heading::look_ahead`]) along its reference velocity, seen from the platform,
/// `d = (x − o)_xy + τ ṙ_xy` (`o` the arm's base, `x` the tool point: the model's reach, its
/// world x and y). The wanted heading puts d at the bearing β the tool has at the arm's rest
/// posture ([`Heading::bearing`], in the platform frame): `ψ* = atan2(d_y, d_x) − β`, and the
/// base turns to it critically damped at the rate K_h:
///
/// ```text
/// ω̇* = K_h² wrap(ψ* − θ) − 2 K_h ω
/// ```
///
/// With the task at rest the base faces the tool (the arm stays near its rest); moving, it
/// turns into the task's motion as a pure-pursuit vehicle does its look-ahead point, so that
/// driving forward follows it. Where |d| is below 5 cm (the task point above the platform) the
/// wanted heading fades to the current one.
///
/// It enters the controller as the secondary acceleration of [`crate::Posture`]'s law (its
/// ω̇ entry, the forward acceleration v̇* the least-squares share of what remains of the task),
/// projected into the null space of `J T`, so the task stays exact; the arm's rest posture
/// shares the same secondary. Only a model with a heading
/// ([`Model::platform_heading`]: [`Differential`]) uses it.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Heading {
    /// K_h, 1/s; zero turns the law off.
    pub gain: f64,
    /// τ, s: how far ahead along the task's motion the base looks.
    pub look_ahead: f64,
    /// β, rad: the tool's bearing from the arm's base at the rest posture, platform frame
    /// (0: straight ahead).
    pub bearing: f64,
}

/// Below this |d| (m) the wanted heading fades to the current one.
const NEAR: f64 = 0.05;

impl Heading {
    /// No heading law.
    pub const OFF: Self = Self {
        gain: 0.0,
        look_ahead: 0.0,
        bearing: 0.0,
    };

    /// `ω̇*` at heading `theta` turning at `omega`, with the tool at `reach` from the arm's
    /// base and the task moving at `task_velocity` (world x, y).
    #[must_use]
    pub fn acceleration(
        &self,
        theta: f64,
        omega: f64,
        reach: &[f64; 2],
        task_velocity: &[f64; 2],
    ) -> f64 {
        let k = self.gain;
        let d = [
            reach[0] + self.look_ahead * task_velocity[0],
            reach[1] + self.look_ahead * task_velocity[1],
        ];
        let distance = math::sqrt(dot(&d, &d));
        let error = if distance > 0.0 {
            let fade = if distance < NEAR {
                distance / NEAR
            } else {
                1.0
            };
            fade * crate::pose::wrap(math::atan2(d[1], d[0]) - self.bearing - theta)
        } else {
            0.0
        };
        k * k * error - 2.0 * k * omega
    }
}

/// [`Heading::OFF`].
impl Default for Heading {
    fn default() -> Self {
        Self::OFF
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DRIVE: Drive = Drive {
        axle: -0.3,
        wheel_radius: 0.1,
        track: 0.5,
        velocity: [1.0, 2.0],
        acceleration: [1.0, 2.0],
    };

    #[test]
    fn the_frame_origin_moves_as_the_rolling_axle_and_the_turn_give() {
        // O = A − x_a (cos θ, sin θ): differentiate A's path numerically.
        let (theta, nu) = (0.7, [0.4, -0.9]);
        let origin = |t: f64| {
            // A moves along its heading at v while turning at ω (constant over t).
            let th = theta + nu[1] * t;
            let ax = if nu[1] == 0.0 {
                nu[0] * t * theta.cos()
            } else {
                nu[0] / nu[1] * (th.sin() - theta.sin())
            };
            let ay = nu[0] / nu[1] * (theta.cos() - th.cos());
            [ax - DRIVE.axle * th.cos(), ay - DRIVE.axle * th.sin(), th]
        };
        let h = 1e-5;
        let (p, m, z) = (origin(h), origin(-h), origin(0.0));
        let qd = DRIVE.joint_velocity(theta, &nu);
        let drift = DRIVE.drift(theta, &nu);
        for i in 0..3 {
            let fd = (p[i] - m[i]) / (2.0 * h);
            assert!((fd - qd[i]).abs() < 1e-9, "{i}: {fd} vs {}", qd[i]);
            // ν constant: q̈_p is the drift alone.
            let fdd = (p[i] - 2.0 * z[i] + m[i]) / (h * h);
            assert!((fdd - drift[i]).abs() < 1e-4, "{i}: {fdd} vs {}", drift[i]);
        }
        let back = DRIVE.quasi_velocity(theta, &qd);
        assert!((back[0] - nu[0]).abs() < 1e-15 && (back[1] - nu[1]).abs() < 1e-15);
    }

    #[test]
    fn braking_opposes_the_motion_along_the_heading() {
        // Facing x at the axle (x_a = 0): straight back along x at a_v.
        let at_axle = Drive { axle: 0.0, ..DRIVE };
        assert_eq!(at_axle.braking_deceleration(0.0, &[0.5, 0.2]), [-1.0, 0.0]);
        // Facing y, reversing and turning right, the frame 0.3 m ahead of the axle:
        // −a_v sgn(v) e = (0, 1); x_a a_ω sgn(ω) e⊥ = (−0.3)(2)(−1)(−1, 0) = (−0.6, 0).
        let b = DRIVE.braking_deceleration(core::f64::consts::FRAC_PI_2, &[-0.5, -1.0]);
        assert!(
            (b[0] + 0.6).abs() < 1e-15 && (b[1] - 1.0).abs() < 1e-15,
            "{b:?}"
        );
        // It opposes the frame's velocity whatever the state, at the axle.
        for (theta, nu) in [(0.3, [0.4, -0.7]), (2.5, [-0.2, 0.1]), (-1.0, [1.0, 0.0])] {
            let v = at_axle.joint_velocity(theta, &nu);
            let a = at_axle.braking_deceleration(theta, &nu);
            assert!(v[0] * a[0] + v[1] * a[1] < 0.0);
        }
        // No limit, no braking model.
        let free = Drive {
            acceleration: [f64::INFINITY; 2],
            ..DRIVE
        };
        assert_eq!(free.braking_deceleration(0.3, &[0.4, 0.2]), [0.0, 0.0]);
    }

    #[test]
    fn wheel_speeds_and_odometry_are_inverse() {
        // Turning on the spot at 1 rad/s: the wheels at ∓ (0.25 m/s) / 0.1 m.
        assert_eq!(DRIVE.wheel_speeds(&[0.0, 1.0]), [-2.5, 2.5]);
        let nu = [0.3, -0.4];
        let back = DRIVE.from_wheels(&DRIVE.wheel_speeds(&nu));
        assert!((back[0] - nu[0]).abs() < 1e-15 && (back[1] - nu[1]).abs() < 1e-15);
    }

    #[test]
    fn the_heading_law_faces_the_look_ahead_point_and_damps() {
        let law = Heading {
            gain: 2.0,
            look_ahead: 2.0,
            bearing: 0.0,
        };
        // The tool 0.5 m ahead, moving sideways at 0.25 m/s: the look-ahead point at
        // (0.5, 0.5), 45° to the left.
        let a = law.acceleration(0.0, 0.0, &[0.5, 0.0], &[0.0, 0.25]);
        assert!(
            (a - 4.0 * core::f64::consts::FRAC_PI_4).abs() < 1e-12,
            "{a}"
        );
        // Facing it already, turning at 0.5 rad/s: damping only, −2 K_h ω.
        let a = law.acceleration(core::f64::consts::FRAC_PI_4, 0.5, &[0.5, 0.0], &[0.0, 0.25]);
        assert!((a + 2.0).abs() < 1e-12, "{a}");
        // A bearing of 90° (an arm working to the left): the same point is straight ahead
        // of the arm when the base faces −45°.
        let side = Heading {
            bearing: core::f64::consts::FRAC_PI_2,
            ..law
        };
        let a = side.acceleration(
            -core::f64::consts::FRAC_PI_4,
            0.0,
            &[0.5, 0.0],
            &[0.0, 0.25],
        );
        assert!(a.abs() < 1e-12, "{a}");
        // The shorter way round: the point behind and a little to the right, the base
        // turns right.
        let a = law.acceleration(0.0, 0.0, &[-1.0, -0.01], &[0.0, 0.0]);
        assert!(a < -12.0, "{a}");
        // The point above the platform: faded out.
        let a = law.acceleration(0.0, 0.0, &[0.01, 0.0], &[0.0, 0.0]);
        assert_eq!(a, 0.0);
    }
}
