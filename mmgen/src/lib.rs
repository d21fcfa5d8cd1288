//! mmgen turns a mobile-manipulator description into an exact symbolic model and, from it, a
//! specialised `no_std` controller crate, following D. Omrčen, *Combined velocity and torque
//! control of a mobile robotic manipulator* (Univ. of Ljubljana, 2005).
//!
//! The modules follow the data path and stay private; this root is the surface, in the same
//! order: descriptions ([`Robot`], parse → validate), the exact symbolic engine ([`Expr`] over
//! [`Rational`]), kinematics ([`Kinematics`]), dynamics ([`FullModel`], [`ReducedModel`], the
//! [`PTransform`]), then [`codegen`] (the emitted crate, and writing it) and, behind the default
//! `cli` feature, the command line in [`cli`]. The proc-macro crate depends on mmgen without
//! that feature, so it does not build clap.
//!
//! ```
//! let robot = mmgen::Robot::from_toml("arm.toml", include_str!("../../robots/arm4_fixed.toml"))
//!     .unwrap();
//! let generated = mmgen::codegen::generate(&robot, "robots/arm4_fixed.toml").unwrap();
//! assert!(generated.files.iter().any(|f| f.path == "src/lib.rs"));
//! ```

#![warn(missing_docs)]
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

#[cfg(feature = "cli")]
pub mod cli;
pub mod codegen;
mod dynamics;
mod identification;
mod kinematics;
mod recursive;
mod robot;
mod sym;

// Descriptions: the validated model, its parts, and why a description is refused.
pub use robot::{
    AngleConvention, ConstAngle, ConstantAngle, Controller, Dh, DhConvention, Diagnostic,
    Diagnostics, Exact, ExprError, Frame, Friction, Geometry, Inertia, Joint, JointKind, Limits,
    Link, LoadError, Obstacles, ParameterForm, Platform, QuarterTurns, Robot, Rounding, Task,
    TaskKind, WeightLaw, parse_expression,
};

// URDF files, read exactly and located, and the chain root → tip; not yet a description.
pub use robot::{
    Located, Urdf, UrdfChain, UrdfInertia, UrdfInertial, UrdfJoint, UrdfJointKind, UrdfLimit,
    UrdfLink, UrdfOrigin,
};

// The symbolic engine: exact rationals, canonical expressions, their vectors and matrices, the
// quasi-velocities of a constrained platform, and the lowering to straight-line programs.
pub use sym::{
    Angle, DecimalError, Expr, InU, MAX_COEFFICIENT, MAX_CONSTANT_ANGLES, MAX_DECIMAL_EXPONENT,
    MAX_JOINTS, Mat3, Matrix, Point, QuasiError, Rational, SubstitutionError, TimeDerivativeError,
    Var, Vec3, VelocityMap, lower, matrix,
};

// Kinematics: frames, Jacobians and the task point.
pub use kinematics::{
    Coordinates, Kinematics, Span, Task as TaskKinematics, jacobian_of, velocity_product,
};

// Dynamics: the full model, the thesis's reduced model and the P transform.
pub use dynamics::{Block, Claims, FullModel, Left, PTransform, ReducedModel, Symbol};

// Identification: the standard parameters, the arm rows' regressor and the exact base
// parameters.
pub use identification::{
    BaseParameters, Column, Standard, StandardId, link_columns, standard_regressor,
};

// The recursive path (Newton–Euler, composite bodies) in canonical form, to prove it equal to
// the Lagrange model.
pub use recursive::canonical_outputs;
