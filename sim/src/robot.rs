//! The robots the simulation runs: each generated crate's `State` (the runtime's [`Model`])
//! with what the simulation needs beyond that trait, and the run-time choice among them.
//!
//! Everything the crates emit comes from their constants and functions (`CONFIG`, `RATE`,
//! `FRICTION`, `D_SOI`, `K_S`, the reduced model's `h_pm`, `c_pmm_qd`,
//! `g_m`). Two numbers the crates do not emit are written here, from the descriptions: the
//! platform's velocity-loop delay (`[platform] delay`, which mmgen reads but does not emit;
//! `tests/robots.rs` checks the table against `robots/*.toml`) and the radius of the ring of
//! range sensors the obstacle repulsion (4.1) reads from (the platform's outline).

use crate::trajectory::Task;
use mmgen_runtime::{Config, Friction, Model};

/// A generated robot crate as the simulation uses it. `N = P + M` joints, `T` task
/// coordinates, as in [`Model`]; the platform commanded in its joint coordinates, as every
/// emitted model's is.
pub trait Robot<const N: usize, const P: usize, const M: usize, const T: usize>:
    Model<N, P, M, T, Pose: Task<T>, PlatformCommand = [f64; P]> + Clone + core::fmt::Debug + 'static
{
    /// The crate's name, for `--robot`.
    const NAME: &'static str;
    /// The description's controller configuration.
    const CONFIG: Config<N, T>;
    /// The control rate, Hz.
    const RATE: f64;
    /// The arm joints' friction (5.2.1).
    const FRICTION: [Friction; M];
    /// d_soi of (4.1), m.
    const D_SOI: f64;
    /// K_s of (4.1), 1/s.
    const K_S: f64;
    /// The pure delay of the platform's velocity loop, s (2.1): the description's.
    const DELAY: f64;
    /// The radius of the platform's outline, m: the sensors of (4.1) sit on a ring of this
    /// radius about the platform's centre.
    const PLATFORM_RADIUS: f64;
    /// The arm posture the generic scenarios start from (the platform at the origin).
    const START: [f64; M];
    /// The force the generic push applies to the tool, N: one the robot holds when its null
    /// space is held (the push-hold run; `generic` says why per robot).
    const PUSH: f64;

    /// The tool point at `q` (world, m; z = 0 for a planar tool point): the crate's free
    /// `forward_kinematics`, which computes its own trigonometry (the thesis's runs record it).
    fn tool_point(q: &[f64; N]) -> [f64; 3];

    /// H_pm = H21 (2.16), M × P: the reduced model, for the plant of the thesis's runs.
    fn h_pm(&self) -> [[f64; P]; M];
    /// C_pmm q̇ (2.23).
    fn c_pmm_qd(&self, qd: &[f64; N]) -> [f64; M];
    /// g_m (2.10).
    fn g_m(&self) -> [f64; M];
}

/// The last M entries of `q`: the arm's part of a joint vector.
#[must_use]
pub const fn arm<const N: usize, const M: usize>(q: &[f64; N]) -> [f64; M] {
    let mut out = [0.0; M];
    let mut i = 0;
    while i < M {
        out[i] = q[N - M + i];
        i += 1;
    }
    out
}

/// What runs on the robot chosen at run time: `visit` is instantiated once per robot.
pub trait Visit {
    /// What a visit returns.
    type Output;
    /// Runs on the robot `R`.
    fn visit<R, const N: usize, const P: usize, const M: usize, const T: usize>(
        self,
    ) -> Self::Output
    where
        R: Robot<N, P, M, T>;
}

/// The robot table: one entry per crate, with the two numbers the crate does not emit, the
/// arm's starting posture and the size of the generic push.
///
/// Not in it: `arm4_fixed` (no platform) and `scara_lift` and `planar2r_vertical`, whose
/// rest postures (the descriptions' default of 0, a stretched arm, which their posture law
/// pulls to) are singular for the arm in the direction the delayed platform must take: from
/// there every generic run loses the task within 1 to 3 s.
macro_rules! robots {
    ($($krate:ident {
        delay: $delay:expr,
        radius: $radius:expr,
        start: $start:expr,
        push: $push:expr $(,)?
    }),* $(,)?) => {
        $(
            impl Robot<{ $krate::N }, { $krate::P }, { $krate::M }, { $krate::TASK }>
                for $krate::State
            {
                const NAME: &'static str = stringify!($krate);
                const CONFIG: $krate::Config = $krate::CONFIG;
                const RATE: f64 = $krate::RATE;
                const FRICTION: [Friction; $krate::M] = $krate::FRICTION;
                const D_SOI: f64 = $krate::D_SOI;
                const K_S: f64 = $krate::K_S;
                const DELAY: f64 = $delay;
                const PLATFORM_RADIUS: f64 = $radius;
                const START: [f64; $krate::M] = $start;
                const PUSH: f64 = $push;

                fn tool_point(q: &[f64; $krate::N]) -> [f64; 3] {
                    let x = $krate::forward_kinematics(q);
                    core::array::from_fn(|i| x.get(i).copied().unwrap_or(0.0))
                }

                fn h_pm(&self) -> [[f64; $krate::P]; $krate::M] {
                    $krate::State::h_pm(self)
                }

                fn c_pmm_qd(&self, qd: &[f64; $krate::N]) -> [f64; $krate::M] {
                    $krate::State::c_pmm_qd(self, qd)
                }

                fn g_m(&self) -> [f64; $krate::M] {
                    $krate::State::g_m(self)
                }
            }
        )*

        /// The robots `--robot` knows, the thesis's first (the default).
        pub const NAMES: &[&str] = &[$(stringify!($krate)),*];

        /// Runs `visitor` on the robot called `name`; `None` for an unknown name.
        pub fn with_robot<V: Visit>(name: &str, visitor: V) -> Option<V::Output> {
            match name {
                $(
                    stringify!($krate) => Some(visitor.visit::<
                        $krate::State,
                        { $krate::N },
                        { $krate::P },
                        { $krate::M },
                        { $krate::TASK },
                    >()),
                )*
                _ => None,
            }
        }
    };
}

robots! {
    // The thesis robot: the round XR4000 (Ø 0.64 m, 2.1), the arm in chapter 5's elbow-up
    // posture reaching forward (its posture law is off, and its rest, all zero, is the
    // stretched arm).
    xr4000_arm4 {
        delay: 0.35,
        radius: crate::geometry::PLATFORM_RADIUS,
        start: crate::scenarios::SEED,
        push: 0.5,
    },
    // A 0.96 × 0.79 m box (nominal Ridgeback): the ring through its corners.
    ur5_ridgeback {
        delay: 0.35,
        radius: 0.62,
        start: arm(&ur5_ridgeback::CONFIG.posture.rest),
        push: 25.0,
    },
    // A 0.6 × 0.6 m box: the ring through its corners.
    panda_mobile {
        delay: 0.35,
        radius: 0.43,
        start: arm(&panda_mobile::CONFIG.posture.rest),
        push: 20.0,
    },
    // The XR4000 again.
    puma560_xr4000 {
        delay: 0.35,
        radius: crate::geometry::PLATFORM_RADIUS,
        start: arm(&puma560_xr4000::CONFIG.posture.rest),
        push: 5.0,
    },
    // The thesis robot in relative arm angles: chapter 5's posture, each angle from the last.
    xr4000_arm4_relative {
        delay: 0.35,
        radius: crate::geometry::PLATFORM_RADIUS,
        start: [0.9, -0.6, -0.6, -0.6],
        push: 0.5,
    },
}

/// The default robot: the thesis's.
pub const DEFAULT: &str = NAMES[0];
