//! The simulated robot: the platform as its identified velocity loop (2.1), or driven by
//! torques through the full model (2.6); the arm integrated with its dynamics on the moving
//! platform (2.24); external loads; fixed-step RK4 with the input held over a control period.
//!
//! Generic over the robot `R` (any generated crate, [`Robot`]); the contacts of the thesis's
//! runs (surfaces, posts, forces along a link) act on the thesis arm's planar geometry and
//! exist for `xr4000_arm4` only.

use crate::geometry::{self, Point};
use crate::linalg::{mat_vec, norm, solve_spd};
use crate::robot::Robot;
use crate::trajectory::Task;
use core::marker::PhantomData;

/// The arm links' radius for contacts (the nominal inertias' 15 mm rods), m.
pub const LINK_RADIUS: f64 = 0.015;

/// The platform's own velocity loop: the actual velocity follows the reference delayed by
/// `delay`, through a PI loop (a double pole at `bandwidth / 2`) whose acceleration saturates
/// at `saturation` (2.1). External forces on the platform act through its inertia and are
/// rejected by the loop's integrator; the arm's reaction is not modelled, as identified on the
/// real robot ("the arm's reaction force does not measurably disturb the platform").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlatformLoop<const P: usize> {
    /// Pure delay, s.
    pub delay: f64,
    /// Acceleration saturation per DoF (m/s², 1/s²).
    pub saturation: [f64; P],
    /// Velocity limit per DoF (m/s, 1/s).
    pub speed_limit: [f64; P],
    /// ω of the PI velocity loop below saturation (poles at ω/2), 1/s; infinite for the
    /// ideal loop.
    pub bandwidth: f64,
}

impl PlatformLoop<{ xr4000_arm4::P }> {
    /// The identified XR4000 loop of the thesis's runs: [`PlatformLoop::of`] the thesis robot.
    #[must_use]
    pub fn identified() -> Self {
        Self::of::<xr4000_arm4::State, { xr4000_arm4::N }, { xr4000_arm4::M }, { xr4000_arm4::TASK }>(
        )
    }
}

impl<const P: usize> PlatformLoop<P> {
    /// The loop of robot `R`: its description's delay, its platform joints' acceleration
    /// limits as the saturation and their velocity limits as the top speeds (none where the
    /// description gives none); below saturation a PI loop with poles at 50 rad/s. For the
    /// XR4000 this is the identified loop (2.1): 0.35 s delay, a_sat = (3.15, 3.15, 3.53), top
    /// speed 1.5 m/s (the thesis identified a tracking loop, not its bandwidth).
    #[must_use]
    pub fn of<R, const N: usize, const M: usize, const T: usize>() -> Self
    where
        R: Robot<N, P, M, T>,
    {
        Self {
            delay: R::DELAY,
            saturation: core::array::from_fn(|i| R::ACCELERATION_LIMITS[i]),
            speed_limit: core::array::from_fn(|i| R::VELOCITY_LIMITS[i]),
            bandwidth: 100.0,
        }
    }

    /// An ideal loop for the thesis's §5.1 comparison of control structures, whose
    /// trajectories no real platform can follow: no delay, no saturation, and the velocity
    /// reaches each period's reference by the period's end (an infinite `bandwidth`: constant
    /// acceleration over the period, which is the controller's own q̈_pc).
    #[must_use]
    pub fn ideal() -> Self {
        Self {
            delay: 0.0,
            saturation: [f64::INFINITY; P],
            speed_limit: [f64::INFINITY; P],
            bandwidth: f64::INFINITY,
        }
    }
}

/// How the platform is actuated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Drive<const P: usize> {
    /// Velocity-commanded through its own loop (velocity and combined control).
    Velocity(PlatformLoop<P>),
    /// Torque-driven through the full model (full torque control, 5.2).
    Torque,
    /// Held still: the fixed-base arm.
    Locked,
}

/// A joint's friction: viscous `kv q̇` and Coulomb `ks sign(q̇)` (5.2.1), the sign smoothed
/// as `tanh(q̇ / FRICTION_BAND)`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JointFriction {
    /// N·m·s/rad.
    pub kv: f64,
    /// N·m.
    pub ks: f64,
}

/// The smoothing band of the Coulomb term, rad/s. Near rest the term acts as a damper of
/// `ks / FRICTION_BAND` (2 N·m·s/rad for ks = 0.05); with the lightest link (q7,
/// `(H_m⁻¹)₇₇` ≈ 1900 per kg·m²) and 0.5 ms steps a band below about 0.017 rad/s would put
/// RK4 beyond its stability limit and make joints chatter instead of sticking.
/// `tests/plant.rs` checks that halving the step leaves the AIAE and the peak joint speed put.
pub const FRICTION_BAND: f64 = 0.025;

impl JointFriction {
    /// The friction torque at joint velocity `v` (opposing it).
    #[must_use]
    pub fn torque(&self, v: f64) -> f64 {
        self.kv * v + self.ks * (v / FRICTION_BAND).tanh()
    }
}

/// An external load.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Load {
    /// A constant force (N, world frame) on the tool point from time `from` until `until`,
    /// `τ_ext = J_posᵀ f` with the position rows of the task Jacobian (a planar task's two
    /// rows read x and y of it). Any robot.
    Tool {
        force: [f64; 3],
        from: f64,
        until: f64,
    },
    /// A constant force (N, world frame) at a point of the thesis robot from time `from` on.
    Force {
        point: Point,
        force: [f64; 2],
        from: f64,
    },
    /// The thesis robot's tool tip against an object filling the half-plane `(x − origin)·normal > 0`:
    /// a spring-damper along `normal`. With `grip` µ > 0 the surface also pulls the tip back
    /// towards `origin` along the surface with the same spring, capped at µ times the normal
    /// force: an indentation that holds until the pull reaches the friction limit. The anchor
    /// does not move, so once the tip has slipped the capped pull keeps pointing back to
    /// `origin` (right for a push that slides one way, as here; not a general friction
    /// model). With µ = 0 the surface is frictionless.
    Surface {
        origin: [f64; 2],
        normal: [f64; 2],
        stiffness: f64,
        damping: f64,
        grip: f64,
    },
    /// A round obstacle the thesis arm's links can press against (not sensed by the sonars).
    Post {
        centre: [f64; 2],
        radius: f64,
        stiffness: f64,
        damping: f64,
    },
}

/// The thesis robot's joint coordinates: the planar contacts are defined on its geometry.
fn thesis<const N: usize>(q: &[f64; N]) -> &geometry::Q {
    q.as_slice()
        .try_into()
        .expect("the planar contacts act on the thesis robot (xr4000_arm4) only")
}

/// A generalised force of the thesis robot as one of an N-joint robot (the same N).
fn widen<const N: usize>(tau: geometry::Q) -> [f64; N] {
    core::array::from_fn(|i| tau[i])
}

impl Load {
    /// The generalised force `Σ Jᵀ F` of this load on robot `R` and the total force it exerts
    /// (world, N; z = 0 for the planar loads).
    #[must_use]
    pub fn evaluate<R, const N: usize, const P: usize, const M: usize, const T: usize>(
        &self,
        t: f64,
        q: &[f64; N],
        qd: &[f64; N],
    ) -> ([f64; N], [f64; 3])
    where
        R: Robot<N, P, M, T>,
    {
        let (tau, force) = match *self {
            Load::Tool { force, from, until } => {
                if t < from || t >= until {
                    return ([0.0; N], [0.0; 3]);
                }
                let j = R::new(q).jacobian();
                let rows = R::Pose::POINT;
                let tau = core::array::from_fn(|c| (0..rows).map(|r| j[r][c] * force[r]).sum());
                return (tau, force);
            }
            _ => self.evaluate_planar(t, thesis(q), thesis(qd)),
        };
        (widen(tau), [force[0], force[1], 0.0])
    }

    /// The planar loads on the thesis robot.
    fn evaluate_planar(
        &self,
        t: f64,
        q: &geometry::Q,
        qd: &geometry::Q,
    ) -> (geometry::Q, [f64; 2]) {
        const N: usize = xr4000_arm4::N;
        const M: usize = xr4000_arm4::M;
        match *self {
            // Not planar: `evaluate` applies it.
            Load::Tool { .. } => ([0.0; N], [0.0; 2]),
            Load::Force { point, force, from } => {
                if t < from {
                    return ([0.0; N], [0.0; 2]);
                }
                (geometry::generalised_force(q, point, force), force)
            }
            Load::Surface {
                origin,
                normal,
                stiffness,
                damping,
                grip,
            } => {
                let tip = Point::tip();
                let x = geometry::position(q, tip);
                let depth = (x[0] - origin[0]) * normal[0] + (x[1] - origin[1]) * normal[1];
                let (mut tau, mut force) = contact(q, qd, tip, normal, depth, stiffness, damping);
                if grip > 0.0 && depth > 0.0 {
                    let along = [-normal[1], normal[0]];
                    let slip = (x[0] - origin[0]) * along[0] + (x[1] - origin[1]) * along[1];
                    let v = mat_vec(&geometry::jacobian(q, tip), qd);
                    let limit = grip * norm(force);
                    let pull = (-(stiffness * slip
                        + damping * (v[0] * along[0] + v[1] * along[1])))
                        .clamp(-limit, limit);
                    let f = [pull * along[0], pull * along[1]];
                    for (a, b) in tau.iter_mut().zip(geometry::generalised_force(q, tip, f)) {
                        *a += b;
                    }
                    force = [force[0] + f[0], force[1] + f[1]];
                }
                (tau, force)
            }
            Load::Post {
                centre,
                radius,
                stiffness,
                damping,
            } => {
                let mut tau = [0.0; N];
                let mut total = [0.0; 2];
                for link in 0..M {
                    let (point, p) = geometry::nearest_on_link(q, link, centre);
                    let d = [p[0] - centre[0], p[1] - centre[1]];
                    let distance = norm(d);
                    let depth = radius + LINK_RADIUS - distance;
                    if depth > 0.0 && distance > 0.0 {
                        // The link is pushed out along −normal, away from the post's centre.
                        let normal = [-d[0] / distance, -d[1] / distance];
                        let (t_link, f) = contact(q, qd, point, normal, depth, stiffness, damping);
                        for (a, b) in tau.iter_mut().zip(t_link) {
                            *a += b;
                        }
                        total = [total[0] + f[0], total[1] + f[1]];
                    }
                }
                (tau, total)
            }
        }
    }
}

/// A one-sided spring-damper contact: penetration `depth` along `normal` (pointing into the
/// obstacle) gives the force `−(k·depth + c·rate)⁺ normal` on the robot at `point`.
fn contact(
    q: &geometry::Q,
    qd: &geometry::Q,
    point: Point,
    normal: [f64; 2],
    depth: f64,
    k: f64,
    c: f64,
) -> (geometry::Q, [f64; 2]) {
    if depth <= 0.0 {
        return ([0.0; xr4000_arm4::N], [0.0; 2]);
    }
    let j = geometry::jacobian(q, point);
    let v = mat_vec(&j, qd);
    let rate = v[0] * normal[0] + v[1] * normal[1];
    let push = (k * depth + c * rate).max(0.0);
    let force = [-push * normal[0], -push * normal[1]];
    (geometry::generalised_force(q, point, force), force)
}

/// What the controller sends for one period (zero-order hold).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Input<const N: usize, const P: usize> {
    /// The platform's velocity reference (used when the platform is velocity-driven).
    pub platform_velocity: [f64; P],
    /// Joint torques: the arm's always, the platform's when it is torque-driven.
    pub torque: [f64; N],
}

/// Which model the plant's arm rows come from when the platform is velocity-driven.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArmRows {
    /// The reduced model (2.24), `H_m q̈_m = τ_m − H_pm q̈_p − C_pmm q̇ − g_m`: the same
    /// functions the controller's torque law (3.8) is written with (the thesis's runs).
    Reduced,
    /// The full model's arm rows (2.6), `H_mm q̈_m = τ_m − H_mp q̈_p − (C q̇ + g)_m`, from
    /// `mass_matrix`, `coriolis_qd` and `gravity`: a lowering of the model independent of the
    /// controller's (the generic scenarios).
    Full,
}

/// The extremes of the motion over a run, taken after every RK4 step (not only at the
/// control samples), joint by joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extremes<const N: usize> {
    /// The smallest coordinate reached, rad or m.
    pub q_min: [f64; N],
    /// The largest coordinate reached, rad or m.
    pub q_max: [f64; N],
    /// The largest speed |q̇|, rad/s or m/s.
    pub speed: [f64; N],
    /// The largest joint force |τ| applied, N·m or N (the platform's only when torque-driven).
    pub torque: [f64; N],
}

impl<const N: usize> Extremes<N> {
    /// At rest at `q`.
    #[must_use]
    pub fn at(q: &[f64; N]) -> Self {
        Self {
            q_min: *q,
            q_max: *q,
            speed: [0.0; N],
            torque: [0.0; N],
        }
    }

    fn record(&mut self, q: &[f64; N], qd: &[f64; N]) {
        for i in 0..N {
            self.q_min[i] = self.q_min[i].min(q[i]);
            self.q_max[i] = self.q_max[i].max(q[i]);
            self.speed[i] = self.speed[i].max(qd[i].abs());
        }
    }
}

/// The robot's state and the plant's memory (the platform loop's delay line).
#[derive(Clone, Debug)]
pub struct Plant<R, const N: usize, const P: usize, const M: usize, const T: usize> {
    /// Simulated time, s.
    pub t: f64,
    /// Joint coordinates.
    pub q: [f64; N],
    /// Joint velocities.
    pub qd: [f64; N],
    /// How the platform is driven.
    pub drive: Drive<P>,
    /// Where the arm rows come from under a velocity-driven platform.
    pub arm_rows: ArmRows,
    /// The arm joints' true friction (the controller does not know it).
    pub friction: [JointFriction; M],
    /// External loads.
    pub loads: Vec<Load>,
    /// The extremes of the motion so far.
    pub extremes: Extremes<N>,
    period: f64,
    history: Vec<[f64; P]>,
    /// The platform velocity at the start of the current period (for the ideal loop).
    period_start_velocity: [f64; P],
    /// The platform loop's integrator, ∫(reference − velocity).
    loop_integral: [f64; P],
    robot: PhantomData<fn() -> R>,
}

/// The plant could not continue: its mass matrix stopped being positive definite, or a
/// state became non-finite (an unstable closed loop).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diverged {
    /// When, s.
    pub t: f64,
}

impl<R, const N: usize, const P: usize, const M: usize, const T: usize> Plant<R, N, P, M, T>
where
    R: Robot<N, P, M, T>,
{
    /// A plant at rest at `q`, controlled every `period` seconds, its arm rows from the
    /// reduced model.
    #[must_use]
    pub fn new(q: [f64; N], drive: Drive<P>, period: f64) -> Self {
        Self {
            t: 0.0,
            q,
            qd: [0.0; N],
            drive,
            arm_rows: ArmRows::Reduced,
            friction: [JointFriction::default(); M],
            loads: Vec::new(),
            extremes: Extremes::at(&q),
            period,
            history: Vec::new(),
            period_start_velocity: [0.0; P],
            loop_integral: [0.0; P],
            robot: PhantomData,
        }
    }

    /// The total external force now, summed over loads (world, N).
    #[must_use]
    pub fn load_force(&self) -> [f64; 3] {
        self.loads.iter().fold([0.0; 3], |acc, l| {
            let f = l.evaluate::<R, N, P, M, T>(self.t, &self.q, &self.qd).1;
            core::array::from_fn(|i| acc[i] + f[i])
        })
    }

    /// Advances one control period with `input` held, in `substeps` RK4 steps.
    pub fn advance(&mut self, input: &Input<N, P>, substeps: usize) -> Result<(), Diverged> {
        self.history.push(input.platform_velocity);
        self.period_start_velocity.copy_from_slice(&self.qd[..P]);
        let driven = match self.drive {
            Drive::Torque => 0,
            Drive::Velocity(_) | Drive::Locked => P,
        };
        for (peak, tau) in self
            .extremes
            .torque
            .iter_mut()
            .zip(&input.torque)
            .skip(driven)
        {
            *peak = peak.max(tau.abs());
        }
        let h = self.period / substeps as f64;
        for _ in 0..substeps {
            let reference = self.delayed_reference(self.t + 0.5 * h);
            let t = self.t;
            let f = |t: f64, x: &Motion<N, P>| {
                self.derivative(t, x, input, &reference)
                    .ok_or(Diverged { t })
            };
            let x0 = Motion {
                q: self.q,
                qd: self.qd,
                z: self.loop_integral,
            };
            let k1 = f(t, &x0)?;
            let k2 = f(t + 0.5 * h, &x0.step(0.5 * h, &k1))?;
            let k3 = f(t + 0.5 * h, &x0.step(0.5 * h, &k2))?;
            let k4 = f(t + h, &x0.step(h, &k3))?;
            let k = Motion {
                q: core::array::from_fn(|i| {
                    (k1.q[i] + 2.0 * k2.q[i] + 2.0 * k3.q[i] + k4.q[i]) / 6.0
                }),
                qd: core::array::from_fn(|i| {
                    (k1.qd[i] + 2.0 * k2.qd[i] + 2.0 * k3.qd[i] + k4.qd[i]) / 6.0
                }),
                z: core::array::from_fn(|i| {
                    (k1.z[i] + 2.0 * k2.z[i] + 2.0 * k3.z[i] + k4.z[i]) / 6.0
                }),
            };
            let x = x0.step(h, &k);
            (self.q, self.qd, self.loop_integral) = (x.q, x.qd, x.z);
            self.t += h;
            if !self.q.iter().chain(&self.qd).all(|x| x.is_finite()) {
                return Err(Diverged { t: self.t });
            }
            self.extremes.record(&self.q, &self.qd);
        }
        Ok(())
    }

    /// The platform velocity reference in force at time `t`: the one sent a delay earlier.
    fn delayed_reference(&self, t: f64) -> [f64; P] {
        let Drive::Velocity(platform) = self.drive else {
            return [0.0; P];
        };
        let sent = ((t - platform.delay) / self.period).floor();
        if sent < 0.0 || self.history.is_empty() {
            return [0.0; P];
        }
        self.history[(sent as usize).min(self.history.len() - 1)]
    }

    /// The time derivative of the plant's state, or `None` when a mass matrix is not positive
    /// definite.
    fn derivative(
        &self,
        t: f64,
        x: &Motion<N, P>,
        input: &Input<N, P>,
        reference: &[f64; P],
    ) -> Option<Motion<N, P>> {
        let (q, qd) = (&x.q, &x.qd);
        let mut tau = input.torque;
        let mut external = [0.0; N];
        for load in &self.loads {
            let (extra, _) = load.evaluate::<R, N, P, M, T>(t, q, qd);
            for (a, b) in external.iter_mut().zip(extra) {
                *a += b;
            }
        }
        for i in 0..N {
            tau[i] += external[i];
        }
        for (i, f) in self.friction.iter().enumerate() {
            tau[P + i] -= f.torque(qd[P + i]);
        }
        let state = R::new(q);
        let mut z = [0.0; P];
        let qdd = match self.drive {
            Drive::Torque => {
                // H q̈ = τ + τ_ext − C q̇ − g (2.6).
                let c = state.coriolis_qd(qd);
                let g = state.gravity();
                let rhs: [f64; N] = core::array::from_fn(|i| tau[i] - c[i] - g[i]);
                solve_spd(&state.mass_matrix(), &rhs)?
            }
            Drive::Velocity(_) | Drive::Locked => {
                let qdd_p = match self.drive {
                    Drive::Velocity(platform) => {
                        let (a, dz) =
                            self.platform_loop(&platform, x, reference, &state, &external)?;
                        z = dz;
                        a
                    }
                    _ => [0.0; P],
                };
                let arm: [f64; M] = core::array::from_fn(|i| tau[P + i]);
                let qdd_m = self.arm_rows.arm_acceleration(&state, qd, &qdd_p, &arm)?;
                core::array::from_fn(|i| if i < P { qdd_p[i] } else { qdd_m[i - P] })
            }
        };
        Some(Motion { q: *qd, qd: qdd, z })
    }

    /// The platform's acceleration under its velocity loop and the integrator's rate. A
    /// finite loop is a PI on the velocity error (double pole at `bandwidth / 2`, the
    /// integrator frozen while saturated); external forces on the platform act through its
    /// inertia as a disturbance the integrator rejects. The ideal loop reaches each period's
    /// reference at the period's end and ignores disturbances.
    fn platform_loop(
        &self,
        platform: &PlatformLoop<P>,
        x: &Motion<N, P>,
        reference: &[f64; P],
        state: &R,
        external: &[f64; N],
    ) -> Option<([f64; P], [f64; P])> {
        let mut acceleration = [0.0; P];
        let mut dz = [0.0; P];
        if !platform.bandwidth.is_finite() {
            for i in 0..P {
                acceleration[i] = (reference[i] - self.period_start_velocity[i]) / self.period;
            }
            return Some((acceleration, dz));
        }
        // The full mass matrix only when a force acts on the platform (most runs have none).
        let f_p: [f64; P] = core::array::from_fn(|i| external[i]);
        let disturbance = if f_p.iter().any(|f| *f != 0.0) {
            let h = state.mass_matrix();
            let h_pp: [[f64; P]; P] = core::array::from_fn(|r| core::array::from_fn(|c| h[r][c]));
            solve_spd(&h_pp, &f_p)?
        } else {
            [0.0; P]
        };
        let w = platform.bandwidth;
        for i in 0..P {
            let target = reference[i].clamp(-platform.speed_limit[i], platform.speed_limit[i]);
            let error = target - x.qd[i];
            let wanted = w * error + 0.25 * w * w * x.z[i];
            let limit = platform.saturation[i];
            acceleration[i] = wanted.clamp(-limit, limit) + disturbance[i];
            // Anti-windup: no integration while the command pushes further into saturation.
            let saturated = wanted.abs() > limit && wanted.signum() == error.signum();
            dz[i] = if saturated { 0.0 } else { error };
        }
        Some((acceleration, dz))
    }
}

impl ArmRows {
    /// The arm's acceleration on a platform that moves with `qdd_p`, under the arm torques
    /// `tau_m`, from these rows: (2.24) `H_m q̈_m = τ_m − H_pm q̈_p − C_pmm q̇ − g_m` or (2.6)
    /// `H_mm q̈_m = τ_m − H_mp q̈_p − (C q̇ + g)_m`, solved for `q̈_m`; `None` when the arm's
    /// inertia is not positive definite.
    #[must_use]
    pub fn arm_acceleration<R, const N: usize, const P: usize, const M: usize, const T: usize>(
        self,
        state: &R,
        qd: &[f64; N],
        qdd_p: &[f64; P],
        tau_m: &[f64; M],
    ) -> Option<[f64; M]>
    where
        R: Robot<N, P, M, T>,
    {
        match self {
            ArmRows::Reduced => {
                let coupling = mat_vec(&state.h_pm(), qdd_p);
                let c = state.c_pmm_qd(qd);
                let g = state.g_m();
                let rhs: [f64; M] = core::array::from_fn(|i| tau_m[i] - coupling[i] - c[i] - g[i]);
                solve_spd(&state.h_m(), &rhs)
            }
            ArmRows::Full => {
                let h = state.mass_matrix();
                let c = state.coriolis_qd(qd);
                let g = state.gravity();
                let rhs: [f64; M] = core::array::from_fn(|i| {
                    let coupling: f64 = (0..P).map(|j| h[P + i][j] * qdd_p[j]).sum();
                    tau_m[i] - coupling - c[P + i] - g[P + i]
                });
                let h_mm: [[f64; M]; M] =
                    core::array::from_fn(|r| core::array::from_fn(|c| h[P + r][P + c]));
                solve_spd(&h_mm, &rhs)
            }
        }
    }
}

/// The plant's integrated state: joints and the platform loop's integrator.
#[derive(Clone, Copy, Debug)]
struct Motion<const N: usize, const P: usize> {
    q: [f64; N],
    qd: [f64; N],
    z: [f64; P],
}

impl<const N: usize, const P: usize> Motion<N, P> {
    /// `self + h · rate`.
    fn step(&self, h: f64, rate: &Self) -> Self {
        Motion {
            q: core::array::from_fn(|i| self.q[i] + h * rate.q[i]),
            qd: core::array::from_fn(|i| self.qd[i] + h * rate.qd[i]),
            z: core::array::from_fn(|i| self.z[i] + h * rate.z[i]),
        }
    }
}
