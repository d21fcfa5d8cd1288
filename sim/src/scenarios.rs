//! The experiments of chapter 5 (digest §6) as run setups, on the thesis robot
//! `xr4000_arm4`, and the generic types instantiated for it.

use crate::control::Scheme;
use crate::geometry::{self, Point};
use crate::plant::{JointFriction, Load, PlatformLoop};
use crate::setup::place_tip;
use crate::trajectory::Trajectory;
use core::f64::consts::PI;
use xr4000_arm4::{CONFIG, Config, Hold, Limits, M, N, P, TASK, WeightLaw};

/// The thesis robot's model.
pub type Thesis = xr4000_arm4::State;
/// A run of the thesis robot.
pub type Setup = crate::run::Setup<Thesis, N, P, M, TASK>;
/// A finished run of the thesis robot.
pub type Log = crate::run::Log<Thesis, N, P, M, TASK>;
/// A recorded period of the thesis robot.
pub type Sample = crate::run::Sample<N, P>;
/// The thesis robot's plant.
pub type Plant = crate::plant::Plant<Thesis, N, P, M, TASK>;
/// What the controller sends the thesis robot for a period.
pub type Input = crate::plant::Input<N, P>;

/// A scenario: one experiment of chapter 5, run under one or more schemes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scenario {
    /// 5.1.1: circle r = 1 m, period 1 s.
    CircleSlow,
    /// 5.1.1: circle r = 1 m, period 0.1 s.
    CircleFast,
    /// 5.1.2: the tip pushed 5 cm into a 5000 N/m object.
    TipForce,
    /// 5.1.3: 10 N on the end of arm segment 2.
    SegmentForce,
    /// 5.1.3: 10 N on the platform.
    PlatformForce,
    /// 5.2.2: circle r = 0.15 m, T = 20 s, fixed-base arm vs mobile manipulator.
    SmallCircle,
    /// 5.2.2: circle r = 0.5 m, T = 50 s, fixed-base arm vs mobile manipulator.
    LargeCircle,
    /// 5.2.3: the large circle among obstacles near the platform, then also near the arm.
    Obstacles,
    /// 5.2.4: a circle partly inside a stiff wall.
    Wall,
}

impl Scenario {
    /// Every scenario, in the thesis's order.
    pub const ALL: [Scenario; 9] = [
        Scenario::CircleSlow,
        Scenario::CircleFast,
        Scenario::TipForce,
        Scenario::SegmentForce,
        Scenario::PlatformForce,
        Scenario::SmallCircle,
        Scenario::LargeCircle,
        Scenario::Obstacles,
        Scenario::Wall,
    ];

    /// The subcommand name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Scenario::CircleSlow => "circle-slow",
            Scenario::CircleFast => "circle-fast",
            Scenario::TipForce => "tip-force",
            Scenario::SegmentForce => "segment-force",
            Scenario::PlatformForce => "platform-force",
            Scenario::SmallCircle => "small-circle",
            Scenario::LargeCircle => "large-circle",
            Scenario::Obstacles => "obstacles",
            Scenario::Wall => "wall",
        }
    }

    /// One line on what it reproduces.
    #[must_use]
    pub fn about(self) -> &'static str {
        match self {
            Scenario::CircleSlow => {
                "5.1.1, fig. 5.1: circle r = 1 m, T = 1 s; velocity vs combined vs torque control"
            }
            Scenario::CircleFast => {
                "5.1.1, fig. 5.2: circle r = 1 m, T = 0.1 s; velocity vs combined vs torque control"
            }
            Scenario::TipForce => "5.1.2, figs. 5.3-5.4: tip pushed 5 cm into a 5000 N/m object",
            Scenario::SegmentForce => "5.1.3, figs. 5.5-5.9: 10 N on the end of arm segment 2",
            Scenario::PlatformForce => "5.1.3, figs. 5.10-5.12: 10 N on the platform",
            Scenario::SmallCircle => {
                "5.2.2, figs. 5.14-5.15: circle r = 0.15 m, T = 20 s, fixed-base arm vs mobile manipulator"
            }
            Scenario::LargeCircle => {
                "5.2.2, figs. 5.16-5.17: circle r = 0.5 m, T = 50 s, fixed-base arm vs mobile manipulator"
            }
            Scenario::Obstacles => {
                "5.2.3, figs. 5.18-5.23: the r = 0.5 m circle among obstacles (d_soi 0.4 m, K_s 0.1)"
            }
            Scenario::Wall => "5.2.4, figs. 5.24-5.25: a circle partly inside a stiff wall",
        }
    }

    /// When the top view draws the robot, s.
    #[must_use]
    pub fn snapshots(self) -> Vec<f64> {
        match self {
            Scenario::CircleSlow => vec![0.0, 1.0, 2.0, 3.0],
            Scenario::CircleFast => vec![0.0, 0.5, 1.0],
            Scenario::TipForce => vec![0.0, 5.0],
            Scenario::SegmentForce | Scenario::PlatformForce => vec![0.0, 2.0, 100.0],
            Scenario::SmallCircle => vec![0.0, 7.0, 14.0, 21.0],
            Scenario::LargeCircle | Scenario::Obstacles | Scenario::Wall => {
                vec![0.0, 13.0, 26.0, 39.0, 52.5]
            }
        }
    }

    /// Whether the runs carry external loads worth a force plot.
    #[must_use]
    pub fn has_force(self) -> bool {
        matches!(
            self,
            Scenario::TipForce | Scenario::Obstacles | Scenario::Wall
        )
    }

    /// The runs of this scenario.
    #[must_use]
    pub fn setups(self) -> Vec<Setup> {
        match self {
            Scenario::CircleSlow => circle(1.0, 1.0, 3.0),
            Scenario::CircleFast => circle(0.1, 0.3, 1.0),
            Scenario::TipForce => tip_force(),
            Scenario::SegmentForce => held(Point::link_end(1), "segment"),
            Scenario::PlatformForce => held(Point::PlatformCentre, "platform"),
            Scenario::SmallCircle => real_circle(
                0.15,
                20.0,
                0.45,
                0.0,
                &[Scheme::FixedBase, Scheme::Combined],
                "small-circle",
            ),
            Scenario::LargeCircle => real_circle(
                0.5,
                50.0,
                0.4,
                -0.5 * PI,
                &[Scheme::FixedBase, Scheme::Combined],
                "large-circle",
            ),
            Scenario::Obstacles => obstacles(),
            Scenario::Wall => wall(),
        }
    }
}

/// The real arm's belt friction in the §5.2 runs, which the controller does not compensate
/// (the thesis under-compensates it, 5.2.1): nominal, the thesis gives no values.
pub const ARM_FRICTION: JointFriction = JointFriction { kv: 0.01, ks: 0.05 };

/// The simulation comparison's three schemes (5.1).
const COMPARED: [Scheme; 3] = [Scheme::Velocity, Scheme::Combined, Scheme::Torque];

/// The arm's starting shape: an elbow-up posture reaching forward, absolute angles.
pub const SEED: [f64; M] = [0.9, 0.3, -0.3, -0.9];

/// The null-space gain of the simulation comparison (5.1): the thesis gives only the real
/// system's K_n = 1; with it a 10 N push on the 0.5 kg second link swings the arm at tens of
/// rad/s (null-space velocity ≈ H⁻¹τ/K_n), so the arm DoF get 30 (diagonal K_n, 3.2.2).
pub const COMPARISON_KN: [f64; N] = [1.0, 1.0, 1.0, 30.0, 30.0, 30.0, 30.0];

/// The controller of every chapter-5 run before its changes: the description's, as the
/// thesis ran it (its §5.2 runs use it as it is), without the limits the thesis's controller
/// did not keep (`Limits::OFF`). The one place the chapter-5 runs read `CONFIG`.
pub const THESIS_CONFIG: Config = Config {
    limits: Limits::OFF,
    ..CONFIG
};

/// The comparison's controller: the description's, with [`COMPARISON_KN`], and the safe hold
/// checking only for non-finite measurements: the thesis's comparison has no joint limits,
/// and its 0.1 s circle drives the platform far beyond its 1.5 m/s top speed (with the
/// default speed check the combined run would latch a fault and hold).
#[must_use]
pub fn comparison() -> Config {
    Config {
        kn: COMPARISON_KN,
        hold: Hold::NON_FINITE_ONLY,
        ..THESIS_CONFIG
    }
}

/// The weight law of the r = 1 m circles: the whole robot must run round the circle, so the
/// platform (ideal in this comparison, 180 kg) takes most of the task, k ≈ 600 … 1000. With
/// the real platform's 0.35 s delay such a share is unstable: the delayed platform then
/// carries much of the task loop's correction (the §5.2 runs use the description's a = 50).
pub const CIRCLE_WEIGHT: WeightLaw = WeightLaw {
    a: 2000.0,
    b: 10.0,
    c: 5.0,
};

/// The comparison's controller with the weight W = H (k = 1 in (4.2)), which the thesis
/// uses for the force experiments of 5.1.2–5.1.3 (close to dynamically consistent).
#[must_use]
pub fn inertia_weighted() -> Config {
    Config {
        weight: WeightLaw {
            a: 0.0,
            b: 1.0,
            c: 0.0,
        },
        ..comparison()
    }
}

/// The platform at the origin, the tip at `tip`.
fn start(tip: [f64; 2]) -> [f64; N] {
    place_tip([0.0; 3], SEED, tip).expect("the scenarios' start points are within reach")
}

/// The same experiment under the three compared schemes (5.1), named `<prefix>-<scheme>`.
fn compared(
    prefix: &str,
    platform: PlatformLoop<P>,
    q0: [f64; N],
    trajectory: Trajectory,
    duration: f64,
    config: Config,
    loads: Vec<Load>,
) -> Vec<Setup> {
    let template = Setup {
        config,
        loads,
        ..Setup::new(
            String::new(),
            Scheme::Combined,
            platform,
            q0,
            trajectory,
            duration,
        )
    };
    COMPARED
        .iter()
        .map(|&scheme| Setup {
            name: format!("{prefix}-{}", scheme.name()),
            legend: scheme.name().into(),
            scheme,
            ..template.clone()
        })
        .collect()
}

fn circle(period: f64, ramp: f64, duration: f64) -> Vec<Setup> {
    let q0 = start([0.75, 0.0]);
    let tip = xr4000_arm4::forward_kinematics(&q0);
    let trajectory = Trajectory::Circle {
        centre: [tip[0] - 1.0, tip[1], 0.0],
        radius: 1.0,
        period,
        start: 0.0,
        ramp,
    };
    let config = Config {
        weight: CIRCLE_WEIGHT,
        ..comparison()
    };
    let mut runs = compared(
        &format!("circle-T{period}"),
        PlatformLoop::ideal(),
        q0,
        trajectory,
        duration,
        config,
        Vec::new(),
    );
    for run in &mut runs {
        // Run to the end whatever the error, to compare the schemes' errors.
        run.lost_error = f64::INFINITY;
    }
    runs
}

/// How long the tip pushes, s.
pub const TIP_FORCE_DURATION: f64 = 5.0;

/// The null-space posture gain of the push (1/s): all three schemes hold the arm's starting
/// posture, φ̇ = K (q₀ − q) in (3.4)/(5.1). Without it velocity control's joint integrators,
/// winding up against the object, let the redundant arm buckle (q6, q7 snap through at
/// tens of rad/s) and the push becomes a stick–slip cycle.
pub const TIP_FORCE_POSTURE: f64 = 5.0;

fn tip_force() -> Vec<Setup> {
    let q0 = start([0.75, 0.0]);
    let tip = xr4000_arm4::forward_kinematics(&q0);
    let trajectory = Trajectory::Move {
        from: [tip[0], tip[1], 0.0],
        to: [tip[0] + 0.05, tip[1], 0.0],
        duration: 0.5,
    };
    let object = Load::Surface {
        origin: tip,
        normal: [1.0, 0.0],
        stiffness: 5000.0,
        damping: 20.0,
        grip: 0.5,
    };
    let mut runs = compared(
        "tip-force",
        PlatformLoop::identified(),
        q0,
        trajectory,
        TIP_FORCE_DURATION,
        inertia_weighted(),
        vec![object],
    );
    for run in &mut runs {
        run.posture = Some(TIP_FORCE_POSTURE);
    }
    runs
}

/// A 10 N force, fixed in the world along the normal of the arm's second segment at t = 0,
/// applied from 0.5 s for 100 s while the tip reference stays put.
fn held(point: Point, what: &str) -> Vec<Setup> {
    let q0 = start([0.75, 0.0]);
    let tip = xr4000_arm4::forward_kinematics(&q0);
    let tip = [tip[0], tip[1], 0.0];
    let trajectory = Trajectory::Move {
        from: tip,
        to: tip,
        duration: 1.0,
    };
    let angle = q0[2] + q0[4];
    let force = [10.0 * angle.sin(), -10.0 * angle.cos()];
    let load = Load::Force {
        point,
        force,
        from: 0.5,
    };
    compared(
        &format!("{what}-force"),
        PlatformLoop::identified(),
        q0,
        trajectory,
        100.0,
        inertia_weighted(),
        vec![load],
    )
}

/// A circle of `radius` and `period` about a point `reach` ahead of the arm base, started at
/// angle `start`; the run ends when the angle has gone once round, the 10 % ramp included.
fn real_circle(
    radius: f64,
    period: f64,
    reach: f64,
    start_angle: f64,
    schemes: &[Scheme],
    name: &str,
) -> Vec<Setup> {
    let base = [geometry::BASE_OFFSET, 0.0];
    let centre = [base[0] + reach, base[1]];
    let tip = [
        centre[0] + radius * start_angle.cos(),
        centre[1] + radius * start_angle.sin(),
    ];
    let q0 = start(tip);
    let trajectory = Trajectory::Circle {
        centre: [centre[0], centre[1], 0.0],
        radius,
        period,
        start: start_angle,
        ramp: 0.1 * period,
    };
    let duration = trajectory.lap();
    schemes
        .iter()
        .map(|&s| {
            let mut setup = Setup::new(
                format!("{name}-{}", s.name()),
                s,
                PlatformLoop::identified(),
                q0,
                trajectory,
                duration,
            );
            setup.friction = [ARM_FRICTION; M];
            setup.config = THESIS_CONFIG;
            setup
        })
        .collect()
}

fn obstacles() -> Vec<Setup> {
    let mut runs = real_circle(0.5, 50.0, 0.4, -0.5 * PI, &[Scheme::Combined], "obstacles");
    let mut platform_only = runs.remove(0);
    platform_only.obstacles = obstacle_points();
    let mut with_arm = platform_only.clone();
    with_arm.name = "obstacles-arm-combined".into();
    with_arm.legend.push_str(", arm obstacle");
    with_arm.loads.push(Load::Post {
        centre: ARM_POST,
        radius: 0.05,
        stiffness: 1000.0,
        damping: 10.0,
    });
    platform_only.name = "obstacles-platform-combined".into();
    vec![platform_only, with_arm]
}

/// An unsensed post (radius 5 cm, 1000 N/m) in the arm's way (5.2.3, "obstacles near the
/// platform and the arm"), clear of the tip's path and of the platform's: the arm's links
/// run into it while the tip goes round. (Posts deeper inside the arm's sweep, where it
/// cannot yield in its null space, block it and the trajectory is lost.)
pub const ARM_POST: [f64; 2] = [0.55, -0.35];

/// Points the sonars see: a wall to one side of the platform and two posts.
#[must_use]
pub fn obstacle_points() -> Vec<[f64; 2]> {
    let mut points: Vec<[f64; 2]> = (0..25)
        .map(|i| [-0.6 + 0.05 * f64::from(i), -0.55])
        .collect();
    points.extend([[0.65, -0.1], [-0.1, 0.5]]);
    points
}

/// The wall's stiffness (5.2.4: "a very stiff object"), N/m.
pub const WALL_STIFFNESS: f64 = 20_000.0;

fn wall() -> Vec<Setup> {
    let mut runs = real_circle(0.5, 50.0, 0.4, -0.5 * PI, &[Scheme::Combined], "wall");
    let mut setup = runs.remove(0);
    let Trajectory::Circle { centre, .. } = setup.trajectory else {
        unreachable!()
    };
    let face = centre[1] + 0.47;
    setup.loads.push(Load::Surface {
        origin: [centre[0], face],
        normal: [0.0, 1.0],
        stiffness: WALL_STIFFNESS,
        damping: 100.0,
        grip: 0.0,
    });
    // The platform's sonars see the wall too (4.1), every 5 cm along its face.
    setup.obstacles = (0..60)
        .map(|i| [-1.0 + 0.05 * f64::from(i), face])
        .collect();
    vec![setup]
}
