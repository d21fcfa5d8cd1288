//! The generic scenarios on the URDF robots, against bounds reasoned from the scenario and the
//! controller's gains, and the robot table against the descriptions.

use sim::generic::{self, Generic};
use sim::robot::{self, Robot, Visit};
use sim::run::{Log, Stop, simulate};
use toml::de::{DeTable, DeValue};
use ur5_ridgeback::{M, N, P, TASK};

type Ur5 = ur5_ridgeback::State;

fn run_ur5(scenario: Generic) -> Vec<Log<Ur5, N, P, M, TASK>> {
    scenario
        .setups::<Ur5, N, P, M, TASK>()
        .iter()
        .map(|s| simulate(s, || {}))
        .collect()
}

/// The tool's heading, the direction of its x axis about world z, rad.
fn heading(q: &[f64; N]) -> f64 {
    let r = ur5_ridgeback::tool_rotation(q);
    r[1][0].atan2(r[0][0])
}

#[test]
fn the_ur5_tracks_the_circle_holding_and_turning_its_tool() {
    // The largest acceleration the controller's model does not foresee is the platform's: it
    // follows its reference 0.35 s late, and at the start of the ramp it has not begun to move
    // while the reference accelerates along the circle at r θ̈_max = 0.1 m · (1.5 ω / 0.8 s)
    // = 0.147 m/s² (ω = 2π/8 s). The task loop turns an unforeseen acceleration a into an
    // error of about a / K_p = 0.147 / 400 m = 0.37 mm before it has passed; the arm takes it
    // up. Likewise the turn's largest angular acceleration (A/2)(2π/T)² = 0.154 rad/s² gives
    // 0.154 / 400 rad = 0.022°. Bounds: 0.5 mm and 0.03°; measured 0.17 mm and under 10⁻⁴°.
    let [hold, turn] = <[_; 2]>::try_from(run_ur5(Generic::Circle)).unwrap();
    for log in [&hold, &turn] {
        assert!(log.stop.is_none(), "{}: {:?}", log.setup.name, log.stop);
        assert!(
            log.max_error() < 0.5e-3,
            "{}: {} m",
            log.setup.name,
            log.max_error()
        );
        let worst = log
            .samples
            .iter()
            .map(|s| s.orientation_error.abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 0.03f64.to_radians(),
            "{}: {worst} rad",
            log.setup.name
        );
    }
    // The tool went round: half way (θ = π at t = ramp/2 + T/2 = 4.4 s) it is the diameter,
    // 0.2 m, across from where it started.
    let half = hold.samples.iter().find(|s| s.t >= 4.4).unwrap();
    let across = (half.x[0] - hold.samples[0].x[0]).abs();
    assert!((across - 0.2).abs() < 1e-3, "{across} m");
    // The turning run's tool turned by A = 0.5 rad at T/2 = 4 s and back at T = 8 s; the
    // held one kept its heading.
    let at = |log: &Log<Ur5, N, P, M, TASK>, t: f64| {
        let s = log.samples.iter().find(|s| s.t >= t).unwrap();
        heading(&s.q) - heading(&log.samples[0].q)
    };
    assert!((at(&turn, 4.0) - 0.5).abs() < 1e-3, "{}", at(&turn, 4.0));
    assert!(at(&turn, 8.0).abs() < 1e-3, "{}", at(&turn, 8.0));
    assert!(at(&hold, 4.0).abs() < 1e-3, "{}", at(&hold, 4.0));
}

#[test]
fn the_limits_run_aims_past_the_limits_of_two_joints_and_measures_every_step() {
    // The UR5's shoulder pan and wrist 3 have the URDF's ±2π limits and start at 0: each
    // starts 0.3 rad below +2π (the nearer limit, on a tie the upper) and is driven to 0.5 rad
    // above it.
    // As the URDF writes it, 12 digits: not `TAU`.
    #[allow(clippy::approx_constant)]
    let two_pi = 6.28318530718;
    let (q0, rest) = generic::beyond_limits::<Ur5, N, P, M, TASK>();
    for joint in [3, 8] {
        assert!((q0[joint] - (two_pi - 0.3)).abs() < 1e-12, "{q0:?}");
        assert!((rest[joint] - (two_pi + 0.5)).abs() < 1e-12, "{rest:?}");
    }
    let rest_posture = ur5_ridgeback::CONFIG.posture.rest;
    for joint in [4, 5, 6, 7] {
        assert_eq!(
            (q0[joint], rest[joint]),
            (rest_posture[joint], rest_posture[joint])
        );
    }
    // The Panda's joint 7 starts at 0.7854, nearer its upper limit 2.8973 than its lower
    // −2.8973.
    type Panda = panda_mobile::State;
    let (q0, rest) = generic::beyond_limits::<Panda, 10, 3, 7, 6>();
    assert!((q0[9] - 2.5973).abs() < 1e-12 && (rest[9] - 3.3973).abs() < 1e-12);
    // The extremes are taken on every RK4 step, so they bound every control sample.
    let log = run_ur5(Generic::Limits).remove(0);
    assert!(log.stop.is_none(), "{:?}", log.stop);
    let x = &log.extremes;
    for s in &log.samples {
        for i in 0..N {
            assert!(x.q_min[i] <= s.q[i] && s.q[i] <= x.q_max[i]);
            assert!(s.qd[i].abs() <= x.speed[i]);
            assert!(s.input.torque[i].abs() <= x.torque[i] || i < P);
        }
    }
    // Until the joints reach their limits (at about 2.6 s) the pose is held while the null
    // space turns them: the platform turns under the arm at up to K_r² · 0.8 rad =
    // 0.2 rad/s², which it does 0.35 s late, 0.5 m from the tool: 0.1 m/s² unforeseen,
    // 0.25 mm over K_p = 400 /s². Bound 1 mm; measured 0.04 mm.
    let before = log
        .samples
        .iter()
        .filter(|s| s.t < 2.0)
        .map(|s| sim::linalg::norm(s.error()))
        .fold(0.0, f64::max);
    assert!(before < 1e-3, "{before} m");
    // Then the controller keeps the limits: the joints stop on them, the realistic plant
    // (held torques, friction, the platform's delay) straying past by a fraction of a
    // milliradian (measured 33 and 245 µrad). Both joints turn about the vertical as the
    // platform does, so on the limits only the platform, 0.35 s late, keeps the orientation:
    // the error grows (measured 93 mm), the run goes on.
    for joint in [3, 8] {
        assert!(x.q_max[joint] - two_pi < 1e-3, "{}", x.q_max[joint]);
        assert!(
            x.q_max[joint] > two_pi - 1e-3,
            "joint {joint} did not reach its limit"
        );
    }
    assert!(log.max_error() < 0.1, "{} m", log.max_error());
    // One row per arm joint in the table.
    let table = sim::report::limits_table(&log);
    assert_eq!(table.lines().count(), 2 + M, "{table}");
}

/// Every generic run of one robot.
struct EveryRun;

impl Visit for EveryRun {
    type Output = Vec<(String, Option<Stop>)>;

    fn visit<R, const N: usize, const P: usize, const M: usize, const T: usize>(
        self,
    ) -> Self::Output
    where
        R: Robot<N, P, M, T>,
    {
        Generic::ALL
            .iter()
            .flat_map(|g| g.setups::<R, N, P, M, T>())
            .map(|setup| {
                let log = simulate(&setup, || {});
                (format!("{} {}", R::NAME, setup.name), log.stop)
            })
            .collect()
    }
}

#[test]
fn no_generic_run_of_any_robot_diverges() {
    // Losing the task ends a run (the URDF robots' push as configured loses it: their posture
    // law hands the pushed task to the platform, whose integrated velocity reference runs
    // away), but the plant itself stays finite and its mass matrix positive definite.
    for name in robot::NAMES {
        for (run, stop) in robot::with_robot(name, EveryRun).unwrap() {
            assert!(!matches!(stop, Some(Stop::Diverged(_))), "{run}: {stop:?}");
        }
    }
}

/// The robot table's numbers that the crates do not emit.
struct Delay;

impl Visit for Delay {
    type Output = f64;

    fn visit<R, const N: usize, const P: usize, const M: usize, const T: usize>(self) -> f64
    where
        R: Robot<N, P, M, T>,
    {
        R::DELAY
    }
}

#[test]
fn the_table_s_delays_are_the_descriptions() {
    for name in robot::NAMES {
        let path = format!("{}/../robots/{name}.toml", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(&path).unwrap();
        let doc = DeTable::parse(&text).unwrap();
        let DeValue::Table(platform) = doc.get_ref()["platform"].get_ref() else {
            panic!("{path}: [platform]")
        };
        let DeValue::Float(delay) = platform["delay"].get_ref() else {
            panic!("{path}: platform.delay as a number")
        };
        let delay: f64 = delay.as_str().parse().unwrap();
        assert_eq!(robot::with_robot(name, Delay), Some(delay), "{name}");
    }
}

#[test]
fn the_thesis_robot_in_relative_angles_moves_as_in_absolute_ones() {
    // The same robot in two sets of coordinates (q_r = P q_nr, 2.25), each crate derived on its
    // own: started in the same posture, the tool's path under the push is the same. The
    // controller is invariant here: its weight blocks are inertias, K_n = 1 on every joint.
    use sim::run::Setup;
    fn tool_path<R, const N: usize, const P: usize, const M: usize, const T: usize>(
        setups: Vec<Setup<R, N, P, M, T>>,
    ) -> Vec<Vec<[f64; 3]>>
    where
        R: Robot<N, P, M, T>,
    {
        setups
            .iter()
            .map(|s| simulate(s, || {}).samples.iter().map(|s| s.x).collect())
            .collect()
    }
    let absolute = tool_path(Generic::Push.setups::<xr4000_arm4::State, 7, 3, 4, 2>());
    let relative = tool_path(Generic::Push.setups::<xr4000_arm4_relative::State, 7, 3, 4, 2>());
    assert_eq!(absolute.len(), relative.len());
    for (a, b) in absolute.iter().zip(&relative) {
        assert_eq!(a.len(), b.len());
        let apart = a
            .iter()
            .zip(b)
            .map(|(p, q)| (0..3).map(|i| (p[i] - q[i]).abs()).fold(0.0, f64::max))
            .fold(0.0, f64::max);
        // The push moves the tool by 22 mm: the paths agree to a micrometre.
        assert!(apart < 1e-6, "{apart} m apart");
    }
}
