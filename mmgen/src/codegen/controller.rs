//! The emitted `controller` module: the runtime's controller of chapters 3–4 for this robot —
//! aliases of `mmgen_runtime`'s generic types with the robot's dimensions, re-exports of its
//! functions, and the description's limits, friction and gains as constants. No algorithm is
//! emitted: it lives once, in `mmgen-runtime`.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::emit::{NonFinite, literal};
use super::functions::Derived;
use crate::robot::Robot;
use crate::sym::{Point, Rational};

/// The runtime's items that the module re-exports unchanged (generic over the dimensions,
/// which the arguments fix).
const REEXPORTS: [&str; 24] = [
    "Active",
    "Bound",
    "Fault",
    "Friction",
    "Heading",
    "Hold",
    "Limits",
    "PlanarPose",
    "Pose",
    "Posture",
    "Saturation",
    "Side",
    "WeightLaw",
    "Weighting",
    "acceleration_limits",
    "braking_deceleration",
    "friction_compensation",
    "inverse_terms",
    "mobility_kappa",
    "obstacle_velocity",
    "rotation",
    "saturate",
    "torque_control",
    "velocity_control",
];

/// `(alias, the runtime type it names)`, with the robot's dimensions; for a differential
/// drive the controller's model is [`mmgen_runtime::Differential`], in the quasi-velocities.
fn aliases(differential: bool) -> [(&'static str, TokenStream, &'static str); 9] {
    let (model, command) = if differential {
        (quote!(Differential), quote!([f64; 2]))
    } else {
        (quote!(State), quote!([f64; P]))
    };
    [
        (
            "Combined",
            quote!(::mmgen_runtime::Combined<#model, N, P, M, TASK>),
            if differential {
                "The combined velocity/torque controller (3.2)–(3.8) for this robot, in the differential drive's quasi-velocities u = (v, ω, v⊥ = 0, q̇_m) ([`Differential`]): `Combined::new(CONFIG, [0.0; 2])`, then every control period `step(&q, &u, &reference, None, dt)` with q = (x, y, θ, q_m) and the measured (v, ω) (odometry) in u gives the drive's (v, ω) reference (3.7) and the arm torques (3.8), or the safe hold once a measurement is bad (see [`Fault`]); the methods are [`mmgen_runtime::Combined`]'s."
            } else {
                "The combined velocity/torque controller (3.2)–(3.8) for this robot: `Combined::new(CONFIG, [0.0; P])`, then every control period `step(&q, &qd, &reference, None, dt)` gives the platform velocity reference (3.7) and the arm torques (3.8), or the safe hold once a measurement is bad (non-finite, or beyond the limits below: see [`Fault`]); the methods are [`mmgen_runtime::Combined`]'s."
            },
        ),
        (
            "Command",
            quote!(::mmgen_runtime::Command<#command, N, M>),
            if differential {
                "One step's commands: the drive's (v, ω) (3.7), arm torques (3.8)."
            } else {
                "One step's commands: platform velocity (3.7), arm torques (3.8)."
            },
        ),
        (
            "Config",
            quote!(::mmgen_runtime::Config<N, TASK>),
            "Controller configuration; [`CONFIG`] holds the description's.",
        ),
        (
            "Impedance",
            quote!(::mmgen_runtime::Impedance<TASK>),
            "Task-space stiffness and damping of (3.2.2).",
        ),
        (
            "InverseTerms",
            quote!(::mmgen_runtime::InverseTerms<N, TASK>),
            "`J#`, `N` and `Ṅ` (3.5)–(3.6) at a state.",
        ),
        (
            "LimitStatus",
            quote!(::mmgen_runtime::LimitStatus<N>),
            "What the limits did in one step: the task's scale and every active limit.",
        ),
        (
            "NullReference",
            quote!(::mmgen_runtime::NullReference<N>),
            "The null-space reference of (3.4).",
        ),
        (
            "Reference",
            quote!(::mmgen_runtime::Reference<TaskPose, TASK>),
            "The task reference r, ṙ, r̈: a [`TaskPose`] and its velocity and acceleration in the rows of [`jacobian`](crate::jacobian) (m/s, rad/s; per second more).",
        ),
        (
            "Status",
            quote!(::mmgen_runtime::Status<N>),
            "What a controller step found: singularity, weight, fault and limits.",
        ),
    ]
}

/// A literal of either sign.
fn signed(x: f64) -> Result<TokenStream, NonFinite> {
    let lit = literal(x.abs())?;
    Ok(if x < 0.0 { quote!(-#lit) } else { lit })
}

/// A limit's literal: absent, or beyond f64's range, is no limit at all (`f64::INFINITY`).
fn bound(x: Option<f64>) -> TokenStream {
    match x.map(literal) {
        Some(Ok(v)) => v,
        Some(Err(NonFinite)) | None => quote!(f64::INFINITY),
    }
}

/// The heading law's bearing β: the tool's direction from the arm's base (the platform
/// frame's origin, as the weight law's reach) at the rest posture with the platform at the
/// origin, rad. Zero where the tool is above the platform (no direction).
fn rest_bearing(robot: &Robot, derived: &Derived) -> f64 {
    let q: Vec<f64> = core::iter::repeat_n(0.0, robot.p())
        .chain(robot.rest())
        .collect();
    let angles = robot.constant_angle_values();
    let point = Point {
        angles: &angles,
        q: &q,
        ..Point::default()
    };
    let at = |e: &[crate::sym::Expr], i: usize| e.get(i).map_or(0.0, |x| x.eval(&point));
    let (x, y) = (
        at(&derived.task.position, 0) - at(&derived.arm_base, 0),
        at(&derived.task.position, 1) - at(&derived.arm_base, 1),
    );
    if x.hypot(y) > 0.0 { y.atan2(x) } else { 0.0 }
}

/// The `controller` module's body.
pub(super) fn controller_module(
    robot: &Robot,
    derived: &Derived,
) -> Result<TokenStream, NonFinite> {
    let f = |x: &Rational| literal(x.to_f64());
    let all = |xs: &[Rational]| xs.iter().map(f).collect::<Result<Vec<_>, _>>();
    let c = &robot.controller;
    let (kp, kd, kn) = (all(&c.kp)?, all(&c.kd)?, all(&c.kn)?);
    let (a, b, cc) = (f(&c.weight.a)?, f(&c.weight.b)?, f(&c.weight.c)?);
    // The arm joints' friction from the description (5.2.1); zero where none is given.
    let friction = robot.joints[robot.p()..]
        .iter()
        .map(|j| {
            let (kv, ks, kl) = match &j.friction {
                Some(fr) => (f(&fr.kv)?, f(&fr.ks)?, f(&fr.kl)?),
                None => (quote!(0.0), quote!(0.0), quote!(0.0)),
            };
            Ok(quote!(Friction { kv: #kv, ks: #ks, kl: #kl }))
        })
        .collect::<Result<Vec<_>, NonFinite>>()?;
    let limit = |x: &Option<crate::robot::Exact>| bound(x.as_ref().map(|v| v.to_f64()));
    // Position limits have either sign; beyond f64 (or absent) they are no limit.
    let position = |x: &Option<crate::robot::Exact>, none: TokenStream| match x
        .as_ref()
        .map(|v| signed(v.to_f64()))
    {
        Some(Ok(lit)) => lit,
        Some(Err(NonFinite)) | None => none,
    };
    let lower = robot
        .joints
        .iter()
        .map(|j| position(&j.limits.lower, quote!(f64::NEG_INFINITY)));
    let upper = robot
        .joints
        .iter()
        .map(|j| position(&j.limits.upper, quote!(f64::INFINITY)));
    let velocity = robot.joints.iter().map(|j| limit(&j.limits.velocity));
    let acceleration = robot.joints.iter().map(|j| limit(&j.limits.acceleration));
    let torque = robot.joints.iter().map(|j| limit(&j.limits.torque));
    let (rate, d_soi, k_s) = (f(&c.rate)?, f(&c.obstacles.d_soi)?, f(&c.obstacles.k_s)?);
    // Indexed like q: the platform's entries are not used by the law.
    let posture_gain = f(&c.posture_gain)?;
    let rest_values: Vec<f64> = core::iter::repeat_n(0.0, robot.p())
        .chain(robot.rest())
        .collect();
    let rest = rest_values
        .iter()
        .map(|&x| signed(x))
        .collect::<Result<Vec<_>, _>>()?;
    let show = |xs: &[Rational]| {
        xs.iter()
            .map(|x| x.to_f64().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let config_doc = format!(
        " The description's controller configuration: K_p = [{}] (1/s²) and K_d = [{}] (1/s) of (3.3), K_n = [{}] (1/s) of (3.4), the weight law (4.3) a = {}, b = {}, c = {}; the thesis's weight (4.2), no impedance; the posture law with K_r = {} (1/s; 0: off) towards the arm's rest posture [{}]; the default safe hold on a bad measurement (`Hold::DEFAULT`); every limit below kept (`Limits::ALL`).",
        show(&c.kp),
        show(&c.kd),
        show(&c.kn),
        c.weight.a.to_f64(),
        c.weight.b.to_f64(),
        c.weight.c.to_f64(),
        c.posture_gain.to_f64(),
        robot
            .rest()
            .iter()
            .map(f64::to_string)
            .collect::<Vec<_>>()
            .join(", ")
    );
    let bearing_value = rest_bearing(robot, derived);
    let (heading, drive) = match &robot.platform.drive {
        None => (quote!(Heading::OFF), quote!()),
        Some(d) => {
            let (k_h, look_ahead) = (f(&c.heading_gain)?, f(&c.look_ahead)?);
            let bearing = signed(bearing_value)?;
            let limit = |x: &Option<Rational>| bound(x.as_ref().map(Rational::to_f64));
            let (axle, radius, track) =
                (signed(d.axle.to_f64())?, f(&d.wheel_radius)?, f(&d.track)?);
            let (v, w) = (limit(&d.velocity[0]), limit(&d.velocity[1]));
            let (av, aw) = (limit(&d.acceleration[0]), limit(&d.acceleration[1]));
            let doc = format!(
                " The differential drive from the description: the wheel axle's midpoint at x_a = {} m on the platform frame's x axis (forward positive), wheel radius {} m, track {} m; |v| ≤ {} m/s, |ω| ≤ {} rad/s, |v̇| ≤ {} m/s², |ω̇| ≤ {} rad/s² (inf: none). [`Differential`] is the model in its quasi-velocities; `DRIVE.wheel_speeds(&command.platform_velocity)` gives the wheels' speeds.",
                d.axle.to_f64(),
                d.wheel_radius.to_f64(),
                d.track.to_f64(),
                d.velocity[0]
                    .as_ref()
                    .map_or(f64::INFINITY, Rational::to_f64),
                d.velocity[1]
                    .as_ref()
                    .map_or(f64::INFINITY, Rational::to_f64),
                d.acceleration[0]
                    .as_ref()
                    .map_or(f64::INFINITY, Rational::to_f64),
                d.acceleration[1]
                    .as_ref()
                    .map_or(f64::INFINITY, Rational::to_f64),
            );
            (
                quote!(Heading { gain: #k_h, look_ahead: #look_ahead, bearing: #bearing }),
                quote! {
                    #[doc = #doc]
                    pub const DRIVE: ::mmgen_runtime::Drive = ::mmgen_runtime::Drive {
                        axle: #axle,
                        wheel_radius: #radius,
                        track: #track,
                        velocity: [#v, #w],
                        acceleration: [#av, #aw],
                    };

                    /// This robot's model in the drive's quasi-velocities u = (v, ω, v⊥ = 0,
                    /// q̇_m), q̇ = T(q) u: what [`Combined`] runs on
                    /// ([`mmgen_runtime::Differential`] documents the map and every method).
                    pub type Differential = ::mmgen_runtime::Differential<State>;

                    impl ::mmgen_runtime::DifferentialDrive<N, P, M, TASK> for State {
                        const DRIVE: ::mmgen_runtime::Drive = DRIVE;
                    }
                },
            )
        }
    };
    let config_doc = match &robot.platform.drive {
        Some(_) => format!(
            "{config_doc} A differential drive: the heading law (`Heading`) with K_h = {} (1/s), look-ahead τ = {} s and the tool's bearing at rest β = {:.6} rad.",
            c.heading_gain.to_f64(),
            c.look_ahead.to_f64(),
            bearing_value
        ),
        None => config_doc,
    };
    let differential = robot.platform.drive.is_some();
    let limits_doc = if differential {
        " Joint position lower limits from the description (rad or m; −∞ where none). These and the velocity, acceleration and torque limits are also `State`'s `Model` constants, in the joint coordinates; [`Combined`] runs on [`Differential`], whose limits are the arm's entries of these and, for the platform, [`DRIVE`]'s on v and ω (a differential platform's x, y and θ have none of their own: their entries here are infinite)."
    } else {
        " Joint position lower limits from the description (rad or m; −∞ where none). These and the velocity, acceleration and torque limits are also `State`'s `Model` constants, which [`Combined`] keeps (its `step`, with [`Limits`]) and its safe hold checks measurements against and brakes the platform by."
    };
    let reexports = REEXPORTS.iter().map(|name| format_ident!("{}", name));
    let aliases = aliases(differential)
        .into_iter()
        .map(|(name, target, doc)| {
            let name = format_ident!("{}", name);
            let doc = format!(" {doc}");
            quote! {
                #[doc = #doc]
                pub type #name = #target;
            }
        });
    Ok(quote! {
        //! The controller of chapters 3–4 for this robot: `mmgen_runtime`'s algorithms with this
        //! robot's dimensions, and the description's limits, friction and gains.
        // Limits are the description's numbers as written, which can be ±2π to 12 digits.
        #![allow(clippy::approx_constant)]

        use super::{M, N, P, State, TASK, TaskPose};

        pub use ::mmgen_runtime::{#(#reexports),*};

        #(#aliases)*

        #[doc = #config_doc]
        pub const CONFIG: Config = Config {
            kp: [#(#kp),*],
            kd: [#(#kd),*],
            kn: [#(#kn),*],
            weight: WeightLaw { a: #a, b: #b, c: #cc },
            weighting: Weighting::Thesis,
            singular_threshold: ::mmgen_runtime::DEFAULT_SINGULAR_THRESHOLD,
            impedance: None,
            posture: Posture { gain: #posture_gain, rest: [#(#rest),*] },
            heading: #heading,
            hold: Hold::DEFAULT,
            limits: Limits::ALL,
            payload: None,
        };

        #[doc = #limits_doc]
        pub const LOWER_LIMITS: [f64; N] = [#(#lower),*];
        /// Joint position upper limits from the description (rad or m; +∞ where none).
        pub const UPPER_LIMITS: [f64; N] = [#(#upper),*];
        /// Joint velocity limits from the description (rad/s or m/s; infinite where none),
        /// for [`saturate`]; for the platform, its top speeds of (2.1).
        pub const VELOCITY_LIMITS: [f64; N] = [#(#velocity),*];
        /// Joint acceleration limits (rad/s² or m/s²; infinite where none); for the platform,
        /// the saturation `a_sat` of its velocity loop (2.1), for [`braking_deceleration`].
        pub const ACCELERATION_LIMITS: [f64; N] = [#(#acceleration),*];
        /// Joint torque or force limits (N·m or N; infinite where none); the arm's are kept
        /// through the model's arm rows (3.8).
        pub const TORQUE_LIMITS: [f64; N] = [#(#torque),*];
        /// The control loop rate from the description, Hz.
        pub const RATE: f64 = #rate;
        /// The obstacle sphere of influence d_soi of (4.1), m.
        pub const D_SOI: f64 = #d_soi;
        /// The obstacle repulsion gain K_s of (4.1), 1/s.
        pub const K_S: f64 = #k_s;
        /// The arm joints' friction parameters from the description (5.2.1), for
        /// [`friction_compensation`]; zero for joints that give none.
        pub const FRICTION: [Friction; M] = [#(#friction),*];

        #drive
    })
}
