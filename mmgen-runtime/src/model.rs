//! The interface between one robot's emitted model and the controller written once for all.

use crate::TaskError;

/// A robot's model at one joint configuration, as the controller of chapters 3–4 uses it.
///
/// Each crate emitted by mmgen implements it for its `State` (the joint coordinates with every
/// sine and cosine of the model computed once), with the robot's dimensions as the constant
/// parameters:
///
/// - `N = P + M` joint coordinates (rad or m), the platform's `P` first, then the arm's `M`;
/// - `T` task coordinates: 2 for a planar point (x, y), 3 for a spatial point (x, y, z) or a
///   planar pose (x, y, heading), 6 for a pose (x, y, z and the orientation).
///
/// Every array is row-major, `[[f64; COLS]; ROWS]`, in the robot's own joint coordinates, SI
/// units. The methods are the emitted model's: what each computes and which thesis equation
/// it is lies with the emitted function of the same name.
///
/// # Tasks and platforms
/// The task is described by [`Model::Pose`] and its [`TaskError::error`]: a point
/// (`[f64; T]`), a [`PlanarPose`](crate::PlanarPose) or a [`Pose`](crate::Pose). The
/// platform's command is [`Model::PlatformCommand`] rather than fixed to its P joint
/// velocities, so a differential drive ((v, ω) for x, y, yaw) fits the controller's types as
/// they are: a differential-drive robot's model is [`Differential`](crate::Differential), in
/// its quasi-velocities u, with `(v, ω)` for its command.
pub trait Model<const N: usize, const P: usize, const M: usize, const T: usize>: Sized {
    /// The task's pose, as the emitted `task_pose` gives it: `[f64; T]` for a point task,
    /// [`PlanarPose`](crate::PlanarPose) or [`Pose`](crate::Pose) for the others.
    type Pose: TaskError<T>;

    /// What the platform's velocity loop takes: `[f64; P]`, its joint velocities, for a
    /// platform that moves in every coordinate it has (the thesis's XR4000); a differential
    /// drive takes (v, ω).
    type PlatformCommand: Copy + core::fmt::Debug + PartialEq + AsRef<[f64]> + AsMut<[f64]>;

    /// The rate of the platform command for the commanded joint acceleration `qdd`, which
    /// (3.7) integrates into the velocity reference: `q̈_p`, the first P entries, for a platform
    /// commanded in its joint coordinates.
    fn platform_command_rate(&self, qdd: &[f64; N]) -> Self::PlatformCommand;

    /// The platform command `world` (in the platform's joint coordinates: world-frame
    /// velocities for x, y, yaw) in the platform's body frame, rotated by the yaw of this
    /// state. The default, for a platform that does not turn, returns it unchanged.
    #[inline]
    fn platform_body_velocity(&self, world: &Self::PlatformCommand) -> Self::PlatformCommand {
        *world
    }

    /// The platform's heading θ (rad) when its velocities are a differential drive's
    /// `(v, ω, …)` ([`Differential`](crate::Differential)), for the
    /// [`Heading`](crate::Heading) law; `None` (the default) for a platform commanded in its
    /// joint coordinates.
    #[inline]
    fn platform_heading(&self) -> Option<f64> {
        None
    }

    /// The inertial parameters the dynamics take at run time: `()` for a model specialised to
    /// its description's numbers (the default form), the emitted `Parameters` (the base
    /// parameters β) for one generated with `[model] parameters = "runtime"`. Its `Default` is
    /// the description's values.
    type Parameters: Copy + Default + core::fmt::Debug + PartialEq;

    /// The model at joint coordinates `q` (rad or m), with its trigonometry computed once, and
    /// the description's inertial parameters.
    fn new(q: &[f64; N]) -> Self;

    /// The model at `q` with the inertial parameters `parameters`. The default, for a model
    /// without runtime parameters (`Parameters = ()`), is [`Model::new`]: a hand-written
    /// model whose `Parameters` carry anything must override it, or the controller's
    /// parameters are dropped.
    #[inline]
    fn with_parameters(q: &[f64; N], parameters: &Self::Parameters) -> Self {
        let _ = parameters;
        Self::new(q)
    }

    /// The joint coordinates the model was built at.
    fn q(&self) -> &[f64; N];

    /// The task pose `x(q)` (2.3).
    fn pose(&self) -> Self::Pose;

    /// The task error `e = r ⊖ x` of (3.3) between a reference pose and the current one, in
    /// task coordinates: the pose type's [`TaskError::error`].
    #[inline]
    fn task_error(reference: &Self::Pose, pose: &Self::Pose) -> [f64; T] {
        TaskError::error(reference, pose)
    }

    /// The task Jacobian `J` (2.4), T × N: the point's velocity rows, then the heading's or
    /// the angular velocity's (world frame).
    fn jacobian(&self) -> [[f64; N]; T];

    /// `J̇`, T × N.
    fn jacobian_dot(&self, qd: &[f64; N]) -> [[f64; N]; T];

    /// `J̇ q̇`, the velocity-product term of `ẍ = J q̈ + J̇ q̇`.
    fn jacobian_dot_qd(&self, qd: &[f64; N]) -> [f64; T];

    /// The vector from the arm base (on the platform) to the tool point, m, for the weight
    /// law's distance `l` of (4.3), in the task's position rows; zero in the orientation rows.
    fn reach(&self) -> [f64; T];

    /// `∂ reach / ∂q`, T × N.
    fn reach_jacobian(&self) -> [[f64; N]; T];

    /// The velocity-product term of the reach's acceleration.
    fn reach_dot_qd(&self, qd: &[f64; N]) -> [f64; T];

    /// The full inertia matrix `H` (2.6), N × N.
    fn mass_matrix(&self) -> [[f64; N]; N];

    /// `Ḣ`, N × N.
    fn mass_matrix_dot(&self, qd: &[f64; N]) -> [[f64; N]; N];

    /// The full model's `C q̇` (2.6).
    fn coriolis_qd(&self, qd: &[f64; N]) -> [f64; N];

    /// The full model's gravity terms `g` (2.6).
    fn gravity(&self) -> [f64; N];

    /// The arm's inertia matrix `H_m = H22` (2.11), M × M.
    fn h_m(&self) -> [[f64; M]; M];

    /// The arm torques `[H_pm H_m] q̈ + C_pmm q̇ + g_m` (3.8) of the reduced model (2.24).
    fn arm_torque(&self, qd: &[f64; N], qdd: &[f64; N]) -> [f64; M];

    /// The arm torques of a payload on the task link per unit of its ten standard parameters
    /// ([`Payload`](crate::Payload)), M × 10: what [`Config::payload`](crate::Config::payload)
    /// adds to (3.8). Every emitted model has it; the default, for a model written by hand
    /// without it, is zero, and a payload then changes nothing.
    fn payload_regressor(&self, qd: &[f64; N], qdd: &[f64; N]) -> [[f64; 10]; M] {
        let _ = (qd, qdd);
        [[0.0; 10]; M]
    }

    /// The task link's body Jacobian, 6 × N (its origin's velocity, then its angular
    /// velocity, in its own frame): a payload's share of H is `Jᵀ M J`. Every emitted model
    /// has it; the default is zero (see [`Model::payload_regressor`]).
    fn payload_jacobian(&self) -> [[f64; N]; 6] {
        [[0.0; N]; 6]
    }

    /// `J̇` of [`Model::payload_jacobian`], 6 × N; the default is zero.
    fn payload_jacobian_dot(&self, qd: &[f64; N]) -> [[f64; N]; 6] {
        let _ = qd;
        [[0.0; N]; 6]
    }

    /// Joint position lower limits, rad or m; −∞ (the default) where a joint has none. With
    /// the other limits, what [`Combined::step`](crate::Combined::step) checks a measurement
    /// against before it trusts it (the safe hold).
    const LOWER_LIMITS: [f64; N] = [f64::NEG_INFINITY; N];

    /// Joint position upper limits, rad or m; +∞ (the default) where a joint has none.
    const UPPER_LIMITS: [f64; N] = [f64::INFINITY; N];

    /// Joint speed limits (magnitudes), rad/s or m/s; +∞ (the default) where a joint has none.
    const VELOCITY_LIMITS: [f64; N] = [f64::INFINITY; N];

    /// Joint acceleration limits (magnitudes), rad/s² or m/s²; +∞ (the default) where a joint
    /// has none. For the platform, the saturation `a_sat` of its velocity loop (2.1): the
    /// safe hold brakes its velocity reference at this rate.
    const ACCELERATION_LIMITS: [f64; N] = [f64::INFINITY; N];

    /// Joint torque (or force) limits (magnitudes), N·m or N; +∞ (the default) where a joint
    /// has none. The arm's are kept by [`Combined::step`](crate::Combined::step) through the
    /// model's arm rows (3.8); the platform's (velocity-controlled) entries are not used.
    const TORQUE_LIMITS: [f64; N] = [f64::INFINITY; N];
}

/// `Model::Parameters` of an emitted crate: `()`, or the type named. Not a public interface.
#[doc(hidden)]
#[macro_export]
macro_rules! __parameters_type {
    () => {
        ()
    };
    ($type:ident) => {
        $type
    };
}

/// `impl Model for State` of an emitted crate: the same delegation for every robot. Each method
/// is the emitted (inherent) function of the same name; the pose is the crate's `task_pose`
/// (of its `TaskPose` type alias), the weight law's reach the tool point less the arm base (`POINT`
/// position rows of the `TASK`), and the platform is commanded in its joint coordinates,
/// `[f64; P]`, at the rate `q̈_p`. The optional `limits = <module>` names the module holding
/// the crate's `LOWER_LIMITS`, `UPPER_LIMITS`, `VELOCITY_LIMITS`, `ACCELERATION_LIMITS` and
/// `TORQUE_LIMITS` for
/// the trait's constants; without it they keep their defaults (no limits). The optional
/// `parameters = <type>` names the crate's `Parameters` (runtime parameters). Not a public
/// interface: emitted code reaches it as
/// `mmgen_runtime::__private::impl_model!`.
#[doc(hidden)]
#[macro_export]
macro_rules! __impl_model {
    ($state:ident, $n:ident, $p:ident, $m:ident, $t:ident, $point:ident, $pose:ident $(, limits = $($limits:ident)::+)? $(, parameters = $params:ident)?) => {
        /// The controller's view of the model (`mmgen_runtime::Model`): every method is the
        /// emitted function of the same name.
        impl $crate::Model<$n, $p, $m, $t> for $state {
            type Pose = $pose;
            type PlatformCommand = [f64; $p];
            type Parameters = $crate::__parameters_type!($($params)?);

            $(
                #[inline]
                fn with_parameters(q: &[f64; $n], parameters: &$params) -> Self {
                    $state::with_parameters(q, parameters)
                }
            )?

            $(
                const LOWER_LIMITS: [f64; $n] = $($limits::)+LOWER_LIMITS;
                const UPPER_LIMITS: [f64; $n] = $($limits::)+UPPER_LIMITS;
                const VELOCITY_LIMITS: [f64; $n] = $($limits::)+VELOCITY_LIMITS;
                const ACCELERATION_LIMITS: [f64; $n] = $($limits::)+ACCELERATION_LIMITS;
                const TORQUE_LIMITS: [f64; $n] = $($limits::)+TORQUE_LIMITS;
            )?

            #[inline]
            fn platform_command_rate(&self, qdd: &[f64; $n]) -> [f64; $p] {
                $crate::__private::head(qdd)
            }

            #[inline]
            fn platform_body_velocity(&self, world: &[f64; $p]) -> [f64; $p] {
                $state::platform_body_velocity(self, world)
            }

            #[inline]
            fn new(q: &[f64; $n]) -> Self {
                $state::new(q)
            }

            #[inline]
            fn q(&self) -> &[f64; $n] {
                $state::q(self)
            }

            #[inline]
            fn pose(&self) -> $pose {
                self.task_pose()
            }

            #[inline]
            fn jacobian(&self) -> [[f64; $n]; $t] {
                $state::jacobian(self)
            }

            #[inline]
            fn jacobian_dot(&self, qd: &[f64; $n]) -> [[f64; $n]; $t] {
                $state::jacobian_dot(self, qd)
            }

            #[inline]
            fn jacobian_dot_qd(&self, qd: &[f64; $n]) -> [f64; $t] {
                $state::jacobian_dot_qd(self, qd)
            }

            #[inline]
            fn reach(&self) -> [f64; $t] {
                $crate::__private::reach::<$point, $t>(&self.forward_kinematics(), &self.arm_base())
            }

            #[inline]
            fn reach_jacobian(&self) -> [[f64; $n]; $t] {
                $crate::__private::reach_rows::<$point, $t, $n>(
                    &$state::jacobian(self),
                    &self.arm_base_jacobian(),
                )
            }

            #[inline]
            fn reach_dot_qd(&self, qd: &[f64; $n]) -> [f64; $t] {
                $crate::__private::reach_rate::<$point, $t>(
                    &$state::jacobian_dot_qd(self, qd),
                    &self.arm_base_dot_qd(qd),
                )
            }

            #[inline]
            fn mass_matrix(&self) -> [[f64; $n]; $n] {
                $state::mass_matrix(self)
            }

            #[inline]
            fn mass_matrix_dot(&self, qd: &[f64; $n]) -> [[f64; $n]; $n] {
                $state::mass_matrix_dot(self, qd)
            }

            #[inline]
            fn coriolis_qd(&self, qd: &[f64; $n]) -> [f64; $n] {
                $state::coriolis_qd(self, qd)
            }

            #[inline]
            fn gravity(&self) -> [f64; $n] {
                $state::gravity(self)
            }

            #[inline]
            fn h_m(&self) -> [[f64; $m]; $m] {
                $state::h_m(self)
            }

            #[inline]
            fn arm_torque(&self, qd: &[f64; $n], qdd: &[f64; $n]) -> [f64; $m] {
                $state::arm_torque(self, qd, qdd)
            }

            #[inline]
            fn payload_regressor(&self, qd: &[f64; $n], qdd: &[f64; $n]) -> [[f64; 10]; $m] {
                $state::payload_regressor(self, qd, qdd)
            }

            #[inline]
            fn payload_jacobian(&self) -> [[f64; $n]; 6] {
                $state::payload_jacobian(self)
            }

            #[inline]
            fn payload_jacobian_dot(&self, qd: &[f64; $n]) -> [[f64; $n]; 6] {
                $state::payload_jacobian_dot(self, qd)
            }
        }
    };
}

/// `N = P + M`, checked when the controller is instantiated for a model.
pub(crate) struct Dims<const N: usize, const P: usize, const M: usize>;

impl<const N: usize, const P: usize, const M: usize> Dims<N, P, M> {
    pub(crate) const CHECK: () = assert!(N == P + M, "N must equal P + M");
}
