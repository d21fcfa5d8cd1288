//! The simulated robot: the platform as its identified velocity loop (2.1), or driven by
//! torques through the full model (2.6); the arm integrated with its dynamics on the moving
//! platform (2.24); external loads; fixed-step RK4 with the input held over a control period.

use crate::geometry::{self, PLATFORM_RADIUS, Point};
use crate::linalg::{mat_vec, norm, solve_spd};
use xr4000_arm4::{ACCELERATION_LIMITS, M, N, P, State, VELOCITY_LIMITS};

/// The pure delay of the XR4000's velocity loop on every DoF, s (2.1).
pub const PLATFORM_DELAY: f64 = 0.35;
/// The arm links' radius for contacts (the nominal inertias' 15 mm rods), m.
pub const LINK_RADIUS: f64 = 0.015;

/// The platform's own velocity loop: the actual velocity follows the reference delayed by
/// `delay`, through a first-order loop of `bandwidth` whose acceleration saturates at
/// `saturation` (2.1). External forces on the platform and the arm's reaction are rejected
/// by this loop, as identified on the real robot ("the arm's reaction force does not
/// measurably disturb the platform").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlatformLoop {
    /// Pure delay, s.
    pub delay: f64,
    /// Acceleration saturation per DoF (m/s², 1/s²).
    pub saturation: [f64; P],
    /// Velocity limit per DoF (m/s, 1/s).
    pub speed_limit: [f64; P],
    /// Bandwidth of the velocity loop below saturation, 1/s.
    pub bandwidth: f64,
}

impl PlatformLoop {
    /// The identified XR4000 loop (2.1): 0.35 s delay, a_sat = (3.15, 3.15, 3.53), top speed
    /// 1.5 m/s; below saturation a 10 ms first-order lag (the thesis identified a tracking
    /// loop, not its bandwidth).
    #[must_use]
    pub fn identified() -> Self {
        Self {
            delay: PLATFORM_DELAY,
            saturation: core::array::from_fn(|i| ACCELERATION_LIMITS[i]),
            speed_limit: core::array::from_fn(|i| VELOCITY_LIMITS[i]),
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
pub enum Drive {
    /// Velocity-commanded through its own loop (velocity and combined control).
    Velocity(PlatformLoop),
    /// Torque-driven through the full model (full torque control, 5.2).
    Torque,
    /// Held still: the fixed-base arm.
    Locked,
}

/// A joint's friction: viscous `kv q̇` and Coulomb `ks sign(q̇)` (5.2.1), the sign smoothed
/// over `|q̇| < 1 mrad/s` so the integrator sees a continuous force.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct JointFriction {
    /// N·m·s/rad.
    pub kv: f64,
    /// N·m.
    pub ks: f64,
}

/// An external load.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Load {
    /// A constant force (N, world frame) at a point of the robot from time `from` on.
    Force {
        point: Point,
        force: [f64; 2],
        from: f64,
    },
    /// The tool tip against an object filling the half-plane `(x − origin)·normal > 0`:
    /// a spring-damper along `normal`. A `sticky` surface also holds the tip at `origin`
    /// along the surface with the same spring while in contact (an indentation that does not
    /// slip); otherwise the surface is frictionless.
    Surface {
        origin: [f64; 2],
        normal: [f64; 2],
        stiffness: f64,
        damping: f64,
        sticky: bool,
    },
    /// A round obstacle the arm's links can press against (not sensed by the sonars).
    Post {
        centre: [f64; 2],
        radius: f64,
        stiffness: f64,
        damping: f64,
    },
}

impl Load {
    /// The generalised force `Σ Jᵀ F` of this load and the total force it exerts (world).
    #[must_use]
    pub fn evaluate(&self, t: f64, q: &[f64; N], qd: &[f64; N]) -> ([f64; N], [f64; 2]) {
        match *self {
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
                sticky,
            } => {
                let tip = Point::tip();
                let x = geometry::position(q, tip);
                let depth = (x[0] - origin[0]) * normal[0] + (x[1] - origin[1]) * normal[1];
                let (mut tau, mut force) = contact(q, qd, tip, normal, depth, stiffness, damping);
                if sticky && depth > 0.0 {
                    let along = [-normal[1], normal[0]];
                    let slip = (x[0] - origin[0]) * along[0] + (x[1] - origin[1]) * along[1];
                    let v = mat_vec(&geometry::jacobian(q, tip), qd);
                    let pull = -(stiffness * slip + damping * (v[0] * along[0] + v[1] * along[1]));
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
    q: &[f64; N],
    qd: &[f64; N],
    point: Point,
    normal: [f64; 2],
    depth: f64,
    k: f64,
    c: f64,
) -> ([f64; N], [f64; 2]) {
    if depth <= 0.0 {
        return ([0.0; N], [0.0; 2]);
    }
    let j = geometry::jacobian(q, point);
    let v = mat_vec(&j, qd);
    let rate = v[0] * normal[0] + v[1] * normal[1];
    let push = (k * depth + c * rate).max(0.0);
    let force = [-push * normal[0], -push * normal[1]];
    (geometry::generalised_force(q, point, force), force)
}

/// Whether a point (an obstacle) lies inside the platform's outline.
#[must_use]
pub fn inside_platform(q: &[f64; N], point: [f64; 2]) -> bool {
    norm([point[0] - q[0], point[1] - q[1]]) < PLATFORM_RADIUS
}

/// What the controller sends for one period (zero-order hold).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Input {
    /// The platform's velocity reference (used when the platform is velocity-driven).
    pub platform_velocity: [f64; P],
    /// Joint torques: the arm's always, the platform's when it is torque-driven.
    pub torque: [f64; N],
}

/// The robot's state and the plant's memory (the platform loop's delay line).
#[derive(Clone, Debug)]
pub struct Plant {
    /// Simulated time, s.
    pub t: f64,
    /// Joint coordinates.
    pub q: [f64; N],
    /// Joint velocities.
    pub qd: [f64; N],
    /// How the platform is driven.
    pub drive: Drive,
    /// The arm joints' true friction (the controller does not know it).
    pub friction: [JointFriction; M],
    /// External loads.
    pub loads: Vec<Load>,
    period: f64,
    history: Vec<[f64; P]>,
    /// The platform velocity at the start of the current period (for the ideal loop).
    period_start_velocity: [f64; P],
}

/// The plant could not continue: its mass matrix stopped being positive definite, or a
/// state became non-finite (an unstable closed loop).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diverged {
    /// When, s.
    pub t: f64,
}

impl Plant {
    /// A plant at rest at `q`, controlled every `period` seconds.
    #[must_use]
    pub fn new(q: [f64; N], drive: Drive, period: f64) -> Self {
        Self {
            t: 0.0,
            q,
            qd: [0.0; N],
            drive,
            friction: [JointFriction::default(); M],
            loads: Vec::new(),
            period,
            history: Vec::new(),
            period_start_velocity: [0.0; P],
        }
    }

    /// The total external force now, summed over loads (world, N).
    #[must_use]
    pub fn load_force(&self) -> [f64; 2] {
        self.loads.iter().fold([0.0; 2], |acc, l| {
            let f = l.evaluate(self.t, &self.q, &self.qd).1;
            [acc[0] + f[0], acc[1] + f[1]]
        })
    }

    /// Advances one control period with `input` held, in `substeps` RK4 steps.
    pub fn advance(&mut self, input: &Input, substeps: usize) -> Result<(), Diverged> {
        self.history.push(input.platform_velocity);
        self.period_start_velocity.copy_from_slice(&self.qd[..P]);
        let h = self.period / substeps as f64;
        for _ in 0..substeps {
            let reference = self.delayed_reference(self.t + 0.5 * h);
            let f = |t: f64, q: &[f64; N], qd: &[f64; N]| {
                self.acceleration(t, q, qd, input, &reference)
            };
            let (t, q0, v0) = (self.t, self.q, self.qd);
            let a1 = f(t, &q0, &v0).ok_or(Diverged { t })?;
            let (q1, v1) = (axpy(&q0, 0.5 * h, &v0), axpy(&v0, 0.5 * h, &a1));
            let a2 = f(t + 0.5 * h, &q1, &v1).ok_or(Diverged { t })?;
            let (q2, v2) = (axpy(&q0, 0.5 * h, &v1), axpy(&v0, 0.5 * h, &a2));
            let a3 = f(t + 0.5 * h, &q2, &v2).ok_or(Diverged { t })?;
            let (q3, v3) = (axpy(&q0, h, &v2), axpy(&v0, h, &a3));
            let a4 = f(t + h, &q3, &v3).ok_or(Diverged { t })?;
            for i in 0..N {
                self.q[i] += h / 6.0 * (v0[i] + 2.0 * v1[i] + 2.0 * v2[i] + v3[i]);
                self.qd[i] += h / 6.0 * (a1[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]);
            }
            self.t += h;
            if !self.q.iter().chain(&self.qd).all(|x| x.is_finite()) {
                return Err(Diverged { t: self.t });
            }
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

    /// q̈ at a state, or `None` when the mass matrix is not positive definite.
    fn acceleration(
        &self,
        t: f64,
        q: &[f64; N],
        qd: &[f64; N],
        input: &Input,
        reference: &[f64; P],
    ) -> Option<[f64; N]> {
        let mut tau = input.torque;
        for load in &self.loads {
            let (extra, _) = load.evaluate(t, q, qd);
            for (a, b) in tau.iter_mut().zip(extra) {
                *a += b;
            }
        }
        for (i, f) in self.friction.iter().enumerate() {
            let v = qd[P + i];
            tau[P + i] -= f.kv * v + f.ks * (v / 1e-3).tanh();
        }
        let state = State::new(q);
        match self.drive {
            Drive::Torque => {
                // H q̈ = τ + τ_ext − C q̇ − g (2.6).
                let c = state.coriolis_qd(qd);
                let g = state.gravity();
                let rhs: [f64; N] = core::array::from_fn(|i| tau[i] - c[i] - g[i]);
                solve_spd(&state.mass_matrix(), &rhs)
            }
            Drive::Velocity(_) | Drive::Locked => {
                let qdd_p: [f64; P] = match self.drive {
                    Drive::Velocity(platform) => core::array::from_fn(|i| {
                        let target =
                            reference[i].clamp(-platform.speed_limit[i], platform.speed_limit[i]);
                        let wanted = if platform.bandwidth.is_finite() {
                            platform.bandwidth * (target - qd[i])
                        } else {
                            (target - self.period_start_velocity[i]) / self.period
                        };
                        wanted.clamp(-platform.saturation[i], platform.saturation[i])
                    }),
                    _ => [0.0; P],
                };
                // H_m q̈_m = τ_m − H_pm q̈_p − C_pmm q̇ − g_m (2.24).
                let h_pm = state.h_pm();
                let c = state.c_pmm_qd(qd);
                let g = state.g_m();
                let coupling = mat_vec(&h_pm, &qdd_p);
                let rhs: [f64; M] =
                    core::array::from_fn(|i| tau[P + i] - coupling[i] - c[i] - g[i]);
                let qdd_m = solve_spd(&state.h_m(), &rhs)?;
                Some(core::array::from_fn(|i| {
                    if i < P { qdd_p[i] } else { qdd_m[i - P] }
                }))
            }
        }
    }
}

fn axpy(x: &[f64; N], a: f64, y: &[f64; N]) -> [f64; N] {
    core::array::from_fn(|i| x[i] + a * y[i])
}
