//! The combined controller on the true robot with the nominal, the identified and the true
//! base parameters (`sim identify`'s closed loop).
//!
//! The controller is `xr4000_arm4_runtime`'s [`Combined`](xr4000_arm4_runtime::Combined): the
//! thesis robot's model generated with runtime parameters, so the estimate β̂ applies by
//! setting `Combined::parameters`, without regenerating. The plant is the true robot,
//! `xr4000_arm4_perturbed`: its arm accelerations are its own model's (2.24) under the
//! commanded torques (`arm_acceleration` of its description), the platform follows the
//! commanded acceleration exactly (an ideal velocity loop, so that the only difference between
//! the runs is the arm model). The tool follows a circle of radius [`RADIUS`] in [`PERIOD`]
//! seconds; with the true parameters the loop is `ë + K_d ė + K_p e = 0` up to the time step,
//! so the tracking error left over measures the model's error.

use mmgen_runtime::Model;
use xr4000_arm4_perturbed as truth;
use xr4000_arm4_runtime as model;

use crate::trajectory::{Task, Trajectory};

const N: usize = model::N;
const P: usize = model::P;
const NB: usize = model::NB;

/// The circle's radius, m.
pub const RADIUS: f64 = 0.3;
/// Its period, s.
pub const PERIOD: f64 = 2.0;
/// The run: the ramp of one period, then two laps, s.
pub const DURATION: f64 = 3.0 * PERIOD;
/// Integration steps per control period (semi-implicit Euler, torques held).
const SUBSTEPS: usize = 10;

/// One closed-loop run's tracking error after the ramp, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tracking {
    /// RMS of |e|.
    pub rms: f64,
    /// max |e|.
    pub max: f64,
}

/// The tracking error of the controller with base parameters `parameters` (`None`: the
/// description's) on the true robot.
#[must_use]
pub fn track(parameters: Option<[f64; NB]>) -> Tracking {
    let rate = model::RATE;
    let dt = 1.0 / rate;
    let mut q: [f64; N] = [0.0, 0.0, 0.0, 0.9, 0.3, -0.3, -0.9];
    let mut qd = [0.0; N];
    let tip = model::forward_kinematics(&q);
    let trajectory = Trajectory::Circle {
        centre: [tip[0] - RADIUS, tip[1], 0.0],
        radius: RADIUS,
        period: PERIOD,
        start: 0.0,
        ramp: PERIOD,
    };
    let mut controller = model::Combined::new(model::CONFIG, [0.0; P]);
    controller.parameters = parameters.map(|base| model::Parameters { base });
    let start = model::State::new(&q).pose();
    let steps = (DURATION * rate).round() as usize;
    let (mut sum, mut count, mut max) = (0.0, 0usize, 0.0f64);
    for step in 0..=steps {
        let t = step as f64 * dt;
        let reference = Task::reference(&start, &trajectory.at(t), &[0.0; 3]);
        let x = model::forward_kinematics(&q);
        let e = (reference.r[0] - x[0]).hypot(reference.r[1] - x[1]);
        if t >= PERIOD {
            sum += e * e;
            count += 1;
            max = max.max(e);
        }
        let command = controller.step(&q, &qd, &reference, None, dt);
        let platform: [f64; P] = core::array::from_fn(|i| command.acceleration[i]);
        let h = dt / SUBSTEPS as f64;
        for _ in 0..SUBSTEPS {
            let arm = truth::arm_acceleration(&q, &qd, &platform, &command.arm_torque);
            for i in 0..N {
                qd[i] += h * if i < P { platform[i] } else { arm[i - P] };
                q[i] += h * qd[i];
            }
        }
    }
    Tracking {
        rms: (sum / count.max(1) as f64).sqrt(),
        max,
    }
}
