//! The UR5 on a differential-drive base (`robots/ur5_differential.toml`): the combined
//! controller in the drive's quasi-velocities (`ur5_differential::Combined`, on
//! [`mmgen_runtime::Differential`]) along chapter 5's large circle (5.2.2: r = 0.5 m, T = 50 s)
//! and along a sideways line, which the base cannot follow directly: the heading law turns it
//! towards the line while the arm takes the motion.
//!
//! The plant: the drive's velocity loop on (v, ω) — the reference delayed by the
//! description's 0.35 s, followed at [`BANDWIDTH`] and saturated at the drive's acceleration
//! limits — and the arm integrated through the crate's arm rows (2.24) in the joint
//! coordinates, with the platform's joint motion `q̇_p = S(θ) ν`, `q̈_p = S ν̇ + Ṡ ν` of the
//! rolling wheels; RK4 in [`SUBSTEPS`] steps a control period, each command held over its
//! period. The controller measures q and (v, ω, 0, q̇_m) exactly.

use crate::trajectory::Trajectory;
use mmgen_runtime::{DifferentialDrive, Reference};
use std::collections::VecDeque;
use std::path::Path;
use ur5_differential as robot;

const N: usize = robot::N;
const P: usize = robot::P;
const M: usize = robot::M;

/// The drive loop's bandwidth below saturation, 1/s: the actual (v, ω) approaches the delayed
/// reference as `ν̇ = BANDWIDTH (ν_ref − ν)`, clamped to the acceleration limits.
pub const BANDWIDTH: f64 = 50.0;
/// The platform loop's pure delay, s: the description's `[platform] delay`.
pub const DELAY: f64 = 0.35;
/// RK4 steps per control period.
pub const SUBSTEPS: usize = 4;
/// The ramp of the circle's angular speed, s (a tenth of its period), and the time after which
/// the tracking error is reported.
pub const RAMP: f64 = 5.0;

/// The arm's starting posture: the description's rest (its posture law's).
pub const START: [f64; M] = crate::robot::arm::<N, M>(&robot::CONFIG.posture.rest);

/// A run: which path, for how long.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup {
    /// The name of its files.
    pub name: &'static str,
    /// The tool point's path (set from the start by [`Setup::trajectory`]).
    pub path: Path2,
    /// Simulated time, s.
    pub duration: f64,
}

/// The two paths.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Path2 {
    /// Chapter 5's large circle (5.2.2): r = 0.5 m, T = 50 s, started at the tool and
    /// counter-clockwise, its centre 0.5 m ahead of the tool (the base faces world x).
    Circle,
    /// 1 m sideways (world +y, across the base's heading) in 10 s, rest to rest (a quintic:
    /// 0.19 m/s at most), then held.
    Sideways,
}

impl Setup {
    /// The circle, one lap and a ramp.
    pub const CIRCLE: Setup = Setup {
        name: "differential_circle",
        path: Path2::Circle,
        duration: 55.0,
    };
    /// The sideways line, and 5 s held at its end.
    pub const SIDEWAYS: Setup = Setup {
        name: "differential_sideways",
        path: Path2::Sideways,
        duration: 15.0,
    };

    /// The path from the tool's starting point `x0`.
    #[must_use]
    pub fn trajectory(&self, x0: [f64; 3]) -> Trajectory {
        match self.path {
            Path2::Circle => Trajectory::Circle {
                centre: [x0[0] + 0.5, x0[1], x0[2]],
                radius: 0.5,
                period: 50.0,
                start: core::f64::consts::PI,
                ramp: RAMP,
            },
            Path2::Sideways => Trajectory::Move {
                from: x0,
                to: [x0[0], x0[1] + 1.0, x0[2]],
                duration: 10.0,
            },
        }
    }
}

/// One control period.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Joint coordinates (x, y, θ, q_m).
    pub q: [f64; N],
    /// Quasi-velocities (v, ω, 0, q̇_m).
    pub u: [f64; N],
    /// The tool point, m.
    pub x: [f64; 3],
    /// The reference point, m.
    pub r: [f64; 3],
    /// The (v, ω) reference sent this period.
    pub command: [f64; 2],
    /// The wheels' speeds (left, right) of that command, rad/s.
    pub wheels: [f64; 2],
    /// The arm torques sent, N·m.
    pub torque: [f64; M],
    /// The limits the step kept: the task's scale (1 when nothing binds).
    pub task_scale: f64,
    /// The controller held (a fault).
    pub fault: bool,
}

impl Sample {
    /// |r − x|, m.
    #[must_use]
    pub fn error(&self) -> f64 {
        let e: [f64; 3] = core::array::from_fn(|i| self.r[i] - self.x[i]);
        (e[0] * e[0] + e[1] * e[1] + e[2] * e[2]).sqrt()
    }
}

/// The plant's state: q, u (the actual (v, ω) in its first two entries).
type State = ([f64; N], [f64; N]);

/// `(q̇, u̇)` of the plant at `state` under the held torques and the delayed (v, ω) reference.
fn derivative(state: &State, reference: &[f64; 2], torque: &[f64; M]) -> State {
    let (q, u) = state;
    let drive = <robot::State as DifferentialDrive<N, P, M, 6>>::DRIVE;
    let nu = [u[0], u[1]];
    // The drive's loop: first order towards the reference, saturated.
    let nud: [f64; 2] = core::array::from_fn(|i| {
        (BANDWIDTH * (reference[i] - nu[i])).clamp(-drive.acceleration[i], drive.acceleration[i])
    });
    // The rolling wheels' joint motion.
    let vel = drive.joint_velocity(q[2], &nu);
    let drift = drive.drift(q[2], &nu);
    let rolled = drive.joint_velocity(q[2], &nud);
    let acc_p: [f64; P] = core::array::from_fn(|i| rolled[i] + drift[i]);
    let mut qd = *u;
    qd[..P].copy_from_slice(&vel);
    let joint = robot::State::new(q);
    let qdd_m = mmgen_runtime::arm_acceleration(&joint, &qd, &acc_p, torque);
    let mut ud = [0.0; N];
    ud[..2].copy_from_slice(&nud);
    ud[P..].copy_from_slice(&qdd_m);
    (qd, ud)
}

fn rk4(state: &State, dt: f64, f: impl Fn(&State) -> State) -> State {
    let at = |s: &State, d: &State, h: f64| -> State {
        (
            core::array::from_fn(|i| s.0[i] + h * d.0[i]),
            core::array::from_fn(|i| s.1[i] + h * d.1[i]),
        )
    };
    let k1 = f(state);
    let k2 = f(&at(state, &k1, dt / 2.0));
    let k3 = f(&at(state, &k2, dt / 2.0));
    let k4 = f(&at(state, &k3, dt));
    let sum = |a: f64, b: f64, c: f64, d: f64| dt / 6.0 * (a + 2.0 * b + 2.0 * c + d);
    (
        core::array::from_fn(|i| state.0[i] + sum(k1.0[i], k2.0[i], k3.0[i], k4.0[i])),
        core::array::from_fn(|i| state.1[i] + sum(k1.1[i], k2.1[i], k3.1[i], k4.1[i])),
    )
}

/// Runs `setup` from rest with the description's controller: the platform at the origin
/// facing world x, the arm at [`START`].
#[must_use]
pub fn simulate(setup: &Setup) -> Vec<Sample> {
    simulate_with(setup, robot::CONFIG)
}

/// [`simulate`] with the controller configuration `config`.
#[must_use]
pub fn simulate_with(setup: &Setup, config: robot::Config) -> Vec<Sample> {
    let dt = 1.0 / robot::RATE;
    let mut q = [0.0; N];
    q[P..].copy_from_slice(&START);
    let mut u = [0.0; N];
    let x0 = robot::forward_kinematics(&q);
    let path = setup.trajectory(x0);
    let r0 = robot::tool_rotation(&q);
    let mut controller = robot::Combined::new(config, [0.0; 2]);
    let delay = (DELAY / dt).round() as usize;
    let mut pending: VecDeque<[f64; 2]> = core::iter::repeat_n([0.0; 2], delay).collect();
    let periods = (setup.duration / dt).round() as usize;
    let mut samples = Vec::with_capacity(periods);
    let drive = <robot::State as DifferentialDrive<N, P, M, 6>>::DRIVE;
    for k in 0..periods {
        let t = k as f64 * dt;
        let point = path.at(t);
        let reference = Reference {
            r: mmgen_runtime::Pose {
                position: point.p,
                rotation: r0,
            },
            rd: [point.v[0], point.v[1], point.v[2], 0.0, 0.0, 0.0],
            rdd: [point.a[0], point.a[1], point.a[2], 0.0, 0.0, 0.0],
        };
        let command = controller.step(&q, &u, &reference, None, dt);
        pending.push_back(command.platform_velocity);
        let applied = pending.pop_front().unwrap_or([0.0; 2]);
        samples.push(Sample {
            t,
            q,
            u,
            x: robot::forward_kinematics(&q),
            r: point.p,
            command: command.platform_velocity,
            wheels: drive.wheel_speeds(&command.platform_velocity),
            torque: command.arm_torque,
            task_scale: command.status.limits.task_scale,
            fault: command.status.fault.is_some(),
        });
        let mut state = (q, u);
        for _ in 0..SUBSTEPS {
            state = rk4(&state, dt / SUBSTEPS as f64, |s| {
                derivative(s, &applied, &command.arm_torque)
            });
        }
        (q, u) = state;
    }
    samples
}

/// What a run showed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// RMS and largest |e| after the start (`RAMP`), m.
    pub rms: f64,
    /// See `rms`.
    pub max: f64,
    /// The largest commanded |v| and |ω|, and their largest rates, over the run.
    pub peak_command: [f64; 2],
    /// See `peak_command`: |Δv|/Δt and |Δω|/Δt.
    pub peak_rate: [f64; 2],
    /// The heading at the end, rad.
    pub final_heading: f64,
    /// The length of the platform's path, m.
    pub travel: f64,
    /// The arm's largest distance from its rest posture, ‖q_m − q_rest‖ (rad).
    pub arm_excursion: f64,
    /// Any period held (a fault).
    pub faulted: bool,
}

/// The summary of a run's samples.
#[must_use]
pub fn summarise(samples: &[Sample]) -> Summary {
    let after: Vec<f64> = samples
        .iter()
        .filter(|s| s.t >= RAMP)
        .map(Sample::error)
        .collect();
    let rms = (after.iter().map(|e| e * e).sum::<f64>() / after.len().max(1) as f64).sqrt();
    let max = after.iter().copied().fold(0.0, f64::max);
    let mut peak_command = [0.0f64; 2];
    let mut peak_rate = [0.0f64; 2];
    for w in samples.windows(2) {
        for i in 0..2 {
            peak_command[i] = peak_command[i].max(w[1].command[i].abs());
            peak_rate[i] =
                peak_rate[i].max(((w[1].command[i] - w[0].command[i]) / (w[1].t - w[0].t)).abs());
        }
    }
    let travel = samples
        .windows(2)
        .map(|w| (w[1].q[0] - w[0].q[0]).hypot(w[1].q[1] - w[0].q[1]))
        .sum();
    Summary {
        rms,
        max,
        peak_command,
        peak_rate,
        final_heading: samples.last().map_or(0.0, |s| s.q[2]),
        travel,
        arm_excursion: samples
            .iter()
            .map(|s| {
                (0..M)
                    .map(|i| (s.q[P + i] - START[i]).powi(2))
                    .sum::<f64>()
                    .sqrt()
            })
            .fold(0.0, f64::max),
        faulted: samples.iter().any(|s| s.fault),
    }
}

/// The CSV of a run: t, q, u, the tool point, the reference, the command and wheel speeds.
#[must_use]
pub fn to_csv(samples: &[Sample]) -> String {
    let mut out = String::from("t,x,y,theta");
    for i in 1..=M {
        out.push_str(&format!(",q{i}"));
    }
    out.push_str(",v,omega");
    for i in 1..=M {
        out.push_str(&format!(",qd{i}"));
    }
    out.push_str(",tool_x,tool_y,tool_z,ref_x,ref_y,ref_z,error,cmd_v,cmd_omega,wheel_left,wheel_right,task_scale\n");
    for s in samples {
        let mut row = vec![s.t, s.q[0], s.q[1], s.q[2]];
        row.extend_from_slice(&s.q[P..]);
        row.extend_from_slice(&[s.u[0], s.u[1]]);
        row.extend_from_slice(&s.u[P..]);
        row.extend_from_slice(&s.x);
        row.extend_from_slice(&s.r);
        row.push(s.error());
        row.extend_from_slice(&s.command);
        row.extend_from_slice(&s.wheels);
        row.push(s.task_scale);
        let text: Vec<String> = row.iter().map(|x| format!("{x}")).collect();
        out.push_str(&text.join(","));
        out.push('\n');
    }
    out
}

/// The summary line of a run.
#[must_use]
pub fn describe(setup: &Setup, s: &Summary) -> String {
    let drive = <robot::State as DifferentialDrive<N, P, M, 6>>::DRIVE;
    format!(
        "{}: tracking error after {RAMP} s RMS {:.2} µm, max {:.2} µm; commanded |v| ≤ {:.3} m/s (limit {}), |ω| ≤ {:.3} rad/s (limit {}), |v̇| ≤ {:.3} m/s² (limit {}), |ω̇| ≤ {:.3} rad/s² (limit {}); heading at the end {:.1}°; the platform travelled {:.2} m; the arm at most {:.3} rad from its rest{}",
        setup.name,
        1e6 * s.rms,
        1e6 * s.max,
        s.peak_command[0],
        drive.velocity[0],
        s.peak_command[1],
        drive.velocity[1],
        s.peak_rate[0],
        drive.acceleration[0],
        s.peak_rate[1],
        drive.acceleration[1],
        s.final_heading.to_degrees(),
        s.travel,
        s.arm_excursion,
        if s.faulted {
            "; the controller held"
        } else {
            ""
        },
    )
}

/// Runs both paths and writes their CSV and plots into `out`; the summary text.
///
/// # Errors
/// A file that cannot be written, or a plot that fails.
pub fn run(out: &Path) -> Result<String, String> {
    let mut text = String::new();
    for setup in [Setup::CIRCLE, Setup::SIDEWAYS] {
        let samples = simulate(&setup);
        let summary = summarise(&samples);
        let file = out.join(format!("{}.csv", setup.name));
        std::fs::write(&file, to_csv(&samples)).map_err(|e| format!("{}: {e}", file.display()))?;
        crate::plot::differential(out, setup.name, &samples)?;
        text.push_str(&describe(&setup, &summary));
        text.push('\n');
    }
    Ok(text)
}
