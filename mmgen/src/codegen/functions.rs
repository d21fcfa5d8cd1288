//! What the emitted crate computes: the catalogue of emitted functions (which module each
//! lives in, its arguments and shape), with documentation and expressions, all in the
//! description's own joint coordinates.

use crate::dynamics::{FullModel, PTransform, ReducedModel, Symbol};
use crate::identification::{
    BaseParameters, Column, Standard, StandardId, link_columns, standard_regressor,
};
use crate::kinematics::{
    Coordinates, Kinematics, Span, Task, jacobian_of, time_derivative, velocity_product,
};
use crate::robot::{ParameterForm, Robot, TaskKind};
use crate::sym::{Expr, Var};

/// The arguments a function takes besides the state (q).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Args {
    /// `q` only.
    Q,
    /// `q`, `q̇`.
    QQd,
    /// `q`, `q̇`, `q̈`.
    QQdQdd,
}

/// A dimension of the emitted arrays, named by the crate constant that holds it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Dim {
    /// `N`, the joint coordinates.
    N,
    /// `P`, the platform's.
    P,
    /// `M`, the arm's.
    M,
    /// `TASK`, the task coordinates.
    Task,
    /// `POINT`, the tool point's world coordinates in the task (2 or 3).
    Point,
    /// 3, the dimension of space (a rotation matrix's rows and columns).
    Space,
    /// `NB`, the base parameters.
    Base,
    /// 10, a body's standard parameters (a payload's).
    Standard,
    /// 6, a body's twist: linear then angular velocity.
    Twist,
}

impl Dim {
    /// The emitted constant's name (`None` for the literal sizes: 3 of space, 10 of a body's
    /// parameters, 6 of a twist).
    pub fn constant(self) -> Option<&'static str> {
        match self {
            Dim::N => Some("N"),
            Dim::P => Some("P"),
            Dim::M => Some("M"),
            Dim::Task => Some("TASK"),
            Dim::Point => Some("POINT"),
            Dim::Space | Dim::Standard | Dim::Twist => None,
            Dim::Base => Some("NB"),
        }
    }

    /// The literal size of a dimension without a constant.
    pub fn literal(self) -> Option<usize> {
        match self {
            Dim::Space => Some(3),
            Dim::Standard => Some(10),
            Dim::Twist => Some(6),
            _ => None,
        }
    }
}

/// The emitted module a function lives in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Module {
    /// Task-point kinematics.
    Kinematics,
    /// The reduced arm model.
    Model,
    /// The full model.
    Full,
    /// Identification: the base regressor and the payload's.
    Identification,
}

impl Module {
    /// Every function module, in the order rustfmt sorts `mod` items.
    pub const ALL: [Module; 4] = [
        Module::Full,
        Module::Identification,
        Module::Kinematics,
        Module::Model,
    ];

    /// The module's (and its file's) name.
    pub fn name(self) -> &'static str {
        match self {
            Module::Kinematics => "kinematics",
            Module::Model => "model",
            Module::Full => "full",
            Module::Identification => "identification",
        }
    }

    /// The module's documentation.
    pub fn doc(self) -> &'static str {
        match self {
            Module::Kinematics => {
                "Task-point kinematics: forward kinematics (2.3), Jacobian (2.4), J̇ and J̇ q̇, and the arm base for the weight law (4.3)."
            }
            Module::Model => {
                "The thesis's reduced arm model (2.24): H_pm, H_m, C_pmm, g_m, and the arm torques of (3.8)."
            }
            Module::Full => {
                "The full model (2.6), for simulation and the full torque-control baseline."
            }
            Module::Identification => {
                "Identification: the arm torques (3.8) as `base_regressor · BASE_PARAMETERS`, exactly, and a payload's as `payload_regressor · π`."
            }
        }
    }
}

/// Every emitted function, in emission order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[allow(missing_docs)] // Each variant is the function of the same name, documented where emitted.
pub enum FunctionId {
    ForwardKinematics,
    ToolRotation,
    Jacobian,
    JacobianDotQd,
    JacobianDot,
    ArmBase,
    ArmBaseJacobian,
    ArmBaseDotQd,
    HPm,
    HM,
    CPmm,
    CPmmQd,
    GM,
    ArmTorque,
    MassMatrix,
    MassMatrixDot,
    CoriolisQd,
    Gravity,
    InverseDynamics,
    BaseRegressor,
    PayloadRegressor,
    PayloadJacobian,
    PayloadJacobianDot,
}

impl FunctionId {
    /// The function's name in the emitted crate.
    pub fn name(self) -> &'static str {
        match self {
            FunctionId::ForwardKinematics => "forward_kinematics",
            FunctionId::ToolRotation => "tool_rotation",
            FunctionId::Jacobian => "jacobian",
            FunctionId::JacobianDotQd => "jacobian_dot_qd",
            FunctionId::JacobianDot => "jacobian_dot",
            FunctionId::ArmBase => "arm_base",
            FunctionId::ArmBaseJacobian => "arm_base_jacobian",
            FunctionId::ArmBaseDotQd => "arm_base_dot_qd",
            FunctionId::HPm => "h_pm",
            FunctionId::HM => "h_m",
            FunctionId::CPmm => "c_pmm",
            FunctionId::CPmmQd => "c_pmm_qd",
            FunctionId::GM => "g_m",
            FunctionId::ArmTorque => "arm_torque",
            FunctionId::MassMatrix => "mass_matrix",
            FunctionId::MassMatrixDot => "mass_matrix_dot",
            FunctionId::CoriolisQd => "coriolis_qd",
            FunctionId::Gravity => "gravity",
            FunctionId::InverseDynamics => "inverse_dynamics",
            FunctionId::BaseRegressor => "base_regressor",
            FunctionId::PayloadRegressor => "payload_regressor",
            FunctionId::PayloadJacobian => "payload_jacobian",
            FunctionId::PayloadJacobianDot => "payload_jacobian_dot",
        }
    }

    /// A function of the inertial parameters: it takes them as an argument (the emitted
    /// `Parameters`) in a model generated with runtime parameters.
    pub fn is_dynamics(self) -> bool {
        use FunctionId::*;
        matches!(
            self,
            HPm | HM
                | CPmm
                | CPmmQd
                | GM
                | ArmTorque
                | MassMatrix
                | MassMatrixDot
                | CoriolisQd
                | Gravity
                | InverseDynamics
        )
    }

    /// The emitted module it lives in.
    pub fn module(self) -> Module {
        use FunctionId::*;
        match self {
            ForwardKinematics | ToolRotation | Jacobian | JacobianDotQd | JacobianDot | ArmBase
            | ArmBaseJacobian | ArmBaseDotQd => Module::Kinematics,
            MassMatrix | MassMatrixDot | CoriolisQd | Gravity | InverseDynamics => Module::Full,
            HPm | HM | CPmm | CPmmQd | GM | ArmTorque => Module::Model,
            BaseRegressor | PayloadRegressor | PayloadJacobian | PayloadJacobianDot => {
                Module::Identification
            }
        }
    }
}

/// One emitted function.
#[derive(Clone, Debug)]
pub struct Function {
    /// Which function it is.
    pub id: FunctionId,
    /// Its doc comment (Markdown), naming the thesis equation.
    pub doc: String,
    /// Arguments.
    pub args: Args,
    /// Output rows, and their count.
    pub rows: (Dim, usize),
    /// Columns of a matrix output (`None` for a vector), and their count.
    pub cols: Option<(Dim, usize)>,
    /// The outputs, row-major: the result itself, or its pieces under `compose`.
    pub outputs: Vec<Expr>,
    /// How the result is assembled from the outputs when they are not the result itself.
    pub compose: Option<Compose>,
    /// For a regressor, the standard parameter each output column is the regressor of (its
    /// body's joint and which); for a dynamics function of a model with runtime parameters,
    /// the standard parameter each base parameter of its `Parameters` argument stands in for
    /// (the base set's kept ones, in β's order); empty for the other functions, which take no
    /// parameters.
    pub parameters: Vec<StandardId>,
    /// For a dynamics function of a specialised model, the base parameters' kept standard
    /// parameters with β's exact values: the arm-row bodies of a second recursive lowering
    /// (whose arm rows are exactly the description's, as β of its own bodies); empty
    /// otherwise.
    pub regrouped: Vec<(StandardId, Expr)>,
}

/// A result the emitted function assembles from its lowered outputs by a runtime routine: the
/// heading row of a planar-pose task on a tilting tool (see [`crate::kinematics::Task`]),
/// whose pieces are polynomials and the row itself is not. The outputs are, in order:
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compose {
    /// The point's 2 rows of J (2 × N), J_A (3 × N), the tool's x axis r₀ (3).
    HeadingJacobian,
    /// The point's 2 entries of J̇ q̇, ω (3), J̇_A q̇ (3), r₀ (3).
    HeadingJacobianDotQd,
    /// The point's 2 rows of J̇ (2 × N), J_A (3 × N), J̇_A (3 × N), ω (3), r₀ (3).
    HeadingJacobianDot,
}

impl Function {
    /// The function's name in the emitted crate.
    pub fn name(&self) -> &'static str {
        self.id.name()
    }

    /// `true` when the function takes the base parameters as an argument (see
    /// [`Function::parameters`]).
    pub fn takes_parameters(&self) -> bool {
        self.id.is_dynamics() && !self.parameters.is_empty()
    }

    /// `true` when every output is identically zero.
    pub fn is_zero(&self) -> bool {
        self.outputs.iter().all(Expr::is_zero)
    }
}

/// Everything derived for one robot, in its own coordinates.
#[derive(Clone, Debug)]
pub struct Derived {
    /// Task kinematics.
    pub task: Task,
    /// The reduced model (2.24).
    pub reduced: ReducedModel,
    /// The full model.
    pub full: FullModel,
    /// The arm base (origin of frame p) in task coordinates, for the weight law's distance
    /// `l` of (4.3).
    pub arm_base: Vec<Expr>,
    /// The arm rows' base parameters and their regressor.
    pub base: BaseParameters,
    /// The task link's ten regressor columns (in [`Standard::ALL`]'s order): a payload's.
    pub payload: Vec<Column>,
    /// The task link's body Jacobian, 6 × N: its origin's velocity, then its angular
    /// velocity, per unit joint rate, in the link's frame (a payload's share of H is
    /// `Jᵀ M J` with M its spatial inertia there).
    pub payload_jacobian: Vec<Vec<Expr>>,
}

impl Derived {
    /// Derives the task kinematics, the reduced model by the thesis's method (relative
    /// coordinates, then the P transform) and the full model (directly in the robot's
    /// coordinates).
    pub fn new(robot: &Robot) -> Self {
        // The regressor's derivation is independent of the rest: on a second thread.
        std::thread::scope(|scope| {
            let columns = scope.spawn(|| standard_regressor(robot));
            let derived = Self::models(robot);
            // A panic there is a bug in the derivation, surfaced as one.
            match columns.join() {
                Ok(columns) => derived.regressor(robot, columns),
                Err(panic) => std::panic::resume_unwind(panic),
            }
        })
    }

    /// Everything but the regressor's parts, which are left empty.
    fn models(robot: &Robot) -> Self {
        let kinematics = Kinematics::new(robot, Span::Whole, Coordinates::Robot);
        let task = Task::new(robot, &kinematics);
        let reduced =
            PTransform::new(robot).reduced(&ReducedModel::derive(robot, Symbol::Christoffel));
        let full = FullModel::derive(robot, &kinematics, Symbol::Christoffel);
        let dims = robot.task.kind.point_dim();
        let arm_base = if robot.p() == 0 {
            robot.base.translation[..dims].to_vec()
        } else {
            kinematics.origin[robot.p() - 1][..dims].to_vec()
        };
        // Kinematics that track the link origins (every centre of mass at its origin).
        let mut origins = robot.clone();
        for joint in &mut origins.joints {
            joint.link.com = Default::default();
        }
        let link = robot.task.link;
        let at_origins = Kinematics::new(&origins, Span::Whole, Coordinates::Robot);
        let payload_jacobian = (0..3)
            .map(|r| {
                at_origins.j_lin_body[link]
                    .iter()
                    .map(|c| c[r].clone())
                    .collect()
            })
            .chain((0..3).map(|r| {
                at_origins.j_ang_body[link]
                    .iter()
                    .map(|c| c[r].clone())
                    .collect()
            }))
            .collect();
        Self {
            task,
            reduced,
            full,
            arm_base,
            base: BaseParameters::from_columns(Vec::new()),
            payload: Vec::new(),
            payload_jacobian,
        }
    }

    /// With the base parameters and the payload's columns from the standard regressor
    /// `columns`.
    fn regressor(self, robot: &Robot, columns: Vec<Column>) -> Self {
        let payload: Vec<Column> = columns
            .iter()
            .filter(|c| c.link == robot.task.link)
            .cloned()
            .collect();
        // A task link on the platform (an arm without joints) has no column of its own.
        let payload = if payload.is_empty() {
            link_columns(robot, robot.task.link)
        } else {
            payload
        };
        Self {
            base: BaseParameters::from_columns(columns),
            payload,
            ..self
        }
    }
}

fn flat(m: &[Vec<Expr>]) -> Vec<Expr> {
    m.iter().flatten().cloned().collect()
}

/// `[H_pm H_m] q̈ + C_pmm q̇ + g_m` (3.8), one expression per arm row.
pub fn arm_torque(reduced: &ReducedModel) -> Vec<Expr> {
    reduced
        .h_rows()
        .iter()
        .zip(&reduced.c_pmm_qd)
        .zip(&reduced.g_m)
        .map(|((row, c), g)| {
            let h: Expr = row
                .iter()
                .enumerate()
                .map(|(j, e)| e.mul_var(Var::Qdd(j)))
                .sum();
            h + c + g
        })
        .collect()
}

/// `H q̈ + C q̇ + g` of the full model (2.6).
fn inverse_dynamics(full: &FullModel) -> Vec<Expr> {
    full.h
        .iter()
        .zip(&full.c_qd)
        .zip(&full.g)
        .map(|((row, c), g)| {
            let h: Expr = row
                .iter()
                .enumerate()
                .map(|(j, e)| e.mul_var(Var::Qdd(j)))
                .sum();
            h + c + g
        })
        .collect()
}

fn convention_note(robot: &Robot) -> &'static str {
    match robot.convention {
        crate::robot::AngleConvention::Absolute => {
            "Joint coordinates are the description's: arm angles measured from the platform (absolute, thesis 2.5.1); the relative-angle model was mapped by the P transform (2.25)–(2.32)."
        }
        crate::robot::AngleConvention::Relative => {
            "Joint coordinates are relative (standard DH) angles."
        }
    }
}

/// The emitted functions, in emission order.
pub fn functions(robot: &Robot, d: &Derived) -> Vec<Function> {
    let n = robot.n();
    let (task, point) = (robot.task.kind.dim(), robot.task.kind.point_dim());
    let note = convention_note(robot);
    let plain = |rows: (Dim, usize), cols: Option<(Dim, usize)>, outputs: Vec<Expr>| {
        (rows, cols, outputs, None)
    };
    let rows_doc = task_rows_doc(robot);
    // A heading row the emitted code combines from its pieces: the outputs and how.
    let composed = |compose: Compose, parts: Vec<Expr>| {
        move |plain: Vec<Expr>| match d.task.heading {
            Some(_) => (plain.into_iter().chain(parts).collect(), Some(compose)),
            None => (plain, None),
        }
    };
    let h = d.task.heading.as_ref();
    let pieces =
        |f: &dyn Fn(&crate::kinematics::Heading) -> Vec<Expr>| h.map(f).unwrap_or_default();
    let (j, j_compose) = composed(
        Compose::HeadingJacobian,
        pieces(&|h| {
            flat(&h.angular)
                .into_iter()
                .chain(h.x_axis.clone())
                .collect()
        }),
    )(flat(&d.task.jacobian));
    let (jdqd, jdqd_compose) = composed(
        Compose::HeadingJacobianDotQd,
        pieces(&|h| {
            h.omega
                .iter()
                .chain(&h.alpha)
                .chain(&h.x_axis)
                .cloned()
                .collect()
        }),
    )(d.task.jacobian_dot_qd.clone());
    let (jdot, jdot_compose) = composed(
        Compose::HeadingJacobianDot,
        pieces(&|h| {
            flat(&h.angular)
                .into_iter()
                .chain(flat(&h.angular_dot))
                .chain(h.omega.iter().chain(&h.x_axis).cloned())
                .collect()
        }),
    )(flat(&d.task.jacobian_dot));
    let kinematic = [
        (
            FunctionId::ForwardKinematics,
            format!("The tool point `x(q)` in the world frame, m, as in (2.3): POINT entries, world x, y{}.\n\n{note}", if point == 3 { ", z" } else { "" }),
            Args::Q,
            plain((Dim::Point, point), None, d.task.position.clone()),
        ),
        (
            FunctionId::ToolRotation,
            "The tool's orientation `R`, world ← tool, row-major: its columns are the tool's x, y and z axes in world coordinates. The tool frame is the task link's, turned by the fixed rotation to a URDF's tip.".into(),
            Args::Q,
            plain((Dim::Space, 3), Some((Dim::Space, 3)), flat(&d.task.rotation.iter().map(|r| r.to_vec()).collect::<Vec<_>>())),
        ),
        (
            FunctionId::Jacobian,
            format!("Task Jacobian `J` (2.4), TASK × N, {rows_doc}; in non-relative coordinates `J_nr = J_r P` (2.26).\n\n{note}"),
            Args::Q,
            ((Dim::Task, task), Some((Dim::N, n)), j, j_compose),
        ),
        (
            FunctionId::JacobianDotQd,
            "`J̇ q̇`, the velocity-product term of `ẍ = J q̈ + J̇ q̇` that (3.2) subtracts, TASK entries in the rows of `jacobian` (m/s², rad/s²).".into(),
            Args::QQd,
            ((Dim::Task, task), None, jdqd, jdqd_compose),
        ),
        (
            FunctionId::JacobianDot,
            "`J̇ = Σ_k ∂J/∂q_k q̇_k`, TASK × N: the exact time derivative the null-space term `Ṅ q̇` of (3.2) needs.".into(),
            Args::QQd,
            ((Dim::Task, task), Some((Dim::N, n)), jdot, jdot_compose),
        ),
        (
            FunctionId::ArmBase,
            "The arm base (origin of frame P, on the platform) in the world frame, POINT entries, m: the weight law (4.3) measures `l` from it to the tool point.".into(),
            Args::Q,
            plain((Dim::Point, point), None, d.arm_base.clone()),
        ),
        (
            FunctionId::ArmBaseJacobian,
            "`∂(arm base)/∂q`, POINT × N, for `l̇` in (4.3).".into(),
            Args::Q,
            plain((Dim::Point, point), Some((Dim::N, n)), flat(&jacobian_of(&d.arm_base, n))),
        ),
        (
            FunctionId::ArmBaseDotQd,
            "`J̇_base q̇`, the velocity-product term of the arm base's acceleration, for `l̈` in `Ẇ` (4.3).".into(),
            Args::QQd,
            plain((Dim::Point, point), None, velocity_product(&jacobian_of(&d.arm_base, n))),
        ),
    ];
    let mut all: Vec<Function> = kinematic
        .into_iter()
        .map(|(id, doc, args, (rows, cols, outputs, compose))| Function {
            id,
            doc,
            args,
            rows,
            cols,
            outputs,
            compose,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        })
        .collect();
    all.extend(dynamics(robot, d));
    all.extend(identification(robot, d));
    let kept = d.base.kept();
    let regrouped: Vec<(StandardId, Expr)> =
        kept.iter().copied().zip(d.base.values(robot)).collect();
    for f in all.iter_mut().filter(|f| f.id.is_dynamics()) {
        match robot.parameters {
            ParameterForm::Runtime => f.parameters.clone_from(&kept),
            ParameterForm::Specialised => f.regrouped.clone_from(&regrouped),
        }
    }
    all
}

/// The identification functions, in emission order.
fn identification(robot: &Robot, d: &Derived) -> Vec<Function> {
    let m = robot.m();
    let nb = d.base.len();
    let base: Vec<Expr> = flat(&d.base.regressor);
    let payload: Vec<Expr> = (0..m)
        .flat_map(|r| d.payload.iter().map(move |c| c.torques[r].clone()))
        .collect();
    let link = &robot.joints[robot.task.link].name;
    vec![
        Function {
            id: FunctionId::BaseRegressor,
            doc: "The base regressor `Y_β(q, q̇, q̈)`, M × NB: the arm torques (3.8) are `base_regressor(q, q̇, q̈) · BASE_PARAMETERS` exactly, and linear least squares over measured torques identifies the base parameters. Column s is the regressor column of β_s's own standard parameter (see [`BASE_PARAMETERS`](super::BASE_PARAMETERS)); rows are the arm's, for the full acceleration `q̈ = [q̈_p; q̈_m]`, so the platform's motion excites the arm rows too.\n\nRows are generalised forces per unit of each parameter (kg, kg·m, kg·m²).".into(),
            args: Args::QQdQdd,
            rows: (Dim::M, m),
            cols: Some((Dim::Base, nb)),
            outputs: base,
            compose: None,
            parameters: d.base.kept(),
            regrouped: Vec::new(),
        },
        Function {
            id: FunctionId::PayloadRegressor,
            doc: format!(
                "The payload regressor, M × 10: the arm torques of a rigid payload fixed to the task link (`{link}`) per unit of its ten standard parameters `π = [XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M]` (inertia about the link frame's origin, first moments m·c, mass; in that frame's axes, kg·m², kg·m, kg), so the model with the payload is `arm_torque + payload_regressor · π` ((3.8) with the payload's body added to the link's)."
            ),
            args: Args::QQdQdd,
            rows: (Dim::M, m),
            cols: Some((Dim::Standard, Standard::ALL.len())),
            outputs: payload,
            compose: None,
            parameters: d.payload.iter().map(|c| (c.link, c.parameter)).collect(),
            regrouped: Vec::new(),
        },
        Function {
            id: FunctionId::PayloadJacobian,
            doc: format!("The task link's (`{link}`) body Jacobian, 6 × N: its frame origin's velocity (rows 0–2, m/s) and its angular velocity (rows 3–5, rad/s) per unit joint rate, in the link's own frame. A payload with spatial inertia `M = [[m 1, −S(h)], [S(h), I_O]]` (mass m, first moment h = m·c and inertia I_O about the origin, the link's axes) adds `Jᵀ M J` to the inertia matrix H (2.6, 2.12): what the controller's weight (4.2) takes."),
            args: Args::Q,
            rows: (Dim::Twist, 6),
            cols: Some((Dim::N, robot.n())),
            outputs: flat(&d.payload_jacobian),
            compose: None,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        },
        Function {
            id: FunctionId::PayloadJacobianDot,
            doc: "`J̇` of [`payload_jacobian`](super::payload_jacobian), 6 × N, exact: a payload adds `J̇ᵀ M J + Jᵀ M J̇` to Ḣ.".into(),
            args: Args::QQd,
            rows: (Dim::Twist, 6),
            cols: Some((Dim::N, robot.n())),
            outputs: flat(&time_derivative(&d.payload_jacobian, robot.n())),
            compose: None,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        },
    ]
}

/// What the rows of `jacobian` are, for its doc.
fn task_rows_doc(robot: &Robot) -> &'static str {
    match robot.task.kind {
        TaskKind::Planar => "rows world x, y of the tool point (`∂x/∂q`)",
        TaskKind::Position => "rows world x, y, z of the tool point (`∂x/∂q`)",
        TaskKind::PlanarPose => {
            "rows world x, y of the tool point (`∂x/∂q`), then the heading `ψ = atan2(R₁₀, R₀₀)`'s `∂ψ/∂q = (R₀₀ ∂R₁₀/∂q − R₁₀ ∂R₀₀/∂q) / (R₀₀² + R₁₀²)`, undefined where the tool's x axis is vertical"
        }
        TaskKind::Pose => {
            "rows world x, y, z of the tool point's linear velocity (`∂x/∂q`), then the tool's angular velocity in the world frame (the geometric Jacobian, `ω = J_A q̇` of (2.12))"
        }
    }
}

/// The dynamics functions, in emission order.
fn dynamics(robot: &Robot, d: &Derived) -> Vec<Function> {
    let (n, p, m) = (robot.n(), robot.p(), robot.m());
    let units = "Rows are generalised forces: N·m for revolute joints, N for prismatic ones.";
    let zero_note = |f: &[Expr]| {
        if f.iter().all(Expr::is_zero) {
            "\n\nIdentically zero for this robot."
        } else {
            ""
        }
    };
    let g_m_doc = format!(
        "Arm gravity terms `g_m = g2` (2.10), M entries.{}\n\n{units}",
        zero_note(&d.reduced.g_m)
    );
    let arm = arm_torque(&d.reduced);
    vec![
        Function {
            id: FunctionId::HPm,
            doc: "Arm–platform inertia coupling `H_pm = H21` (2.16), M × P, summed over the arm links only.".into(),
            args: Args::Q,
            rows: (Dim::M, m),
            cols: Some((Dim::P, p)),
            outputs: flat(&d.reduced.h_pm),
            compose: None,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        },
        Function {
            id: FunctionId::HM,
            doc: "Arm inertia matrix `H_m = H22` (2.11), M × M: the fixed-base arm's.".into(),
            args: Args::Q,
            rows: (Dim::M, m),
            cols: Some((Dim::M, m)),
            outputs: flat(&d.reduced.h_m),
            compose: None,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        },
        Function {
            id: FunctionId::CPmm,
            doc: "Coriolis and centrifugal matrix `C_pmm = [C21 C22]` (2.19, 2.23, 2.24), M × N, from the symmetric Christoffel symbols `½(∂H_ij/∂q_k + ∂H_ik/∂q_j − ∂H_jk/∂q_i)` (erratum of 2.18); in non-relative coordinates `Pᵀ C_r P` (erratum of 2.31).".into(),
            args: Args::QQd,
            rows: (Dim::M, m),
            cols: Some((Dim::N, n)),
            outputs: flat(&d.reduced.c_pmm),
            compose: None,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        },
        Function {
            id: FunctionId::CPmmQd,
            doc: format!("`C_pmm q̇` (2.24), M entries.\n\n{units}"),
            args: Args::QQd,
            rows: (Dim::M, m),
            cols: None,
            outputs: d.reduced.c_pmm_qd.clone(),
            compose: None,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        },
        Function { id: FunctionId::GM, doc: g_m_doc, args: Args::Q, rows: (Dim::M, m), cols: None, outputs: d.reduced.g_m.clone(), compose: None, parameters: Vec::new(), regrouped: Vec::new() },
        Function {
            id: FunctionId::ArmTorque,
            doc: format!("Arm torques of the combined controller (3.8): `τ_m = [H_pm H_m] q̈ + C_pmm q̇ + g_m` (2.24), M entries, for the full acceleration `q̈ = [q̈_p; q̈_m]`.\n\n{units}"),
            args: Args::QQdQdd,
            rows: (Dim::M, m),
            cols: None,
            outputs: arm,
            compose: None,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        },
        Function {
            id: FunctionId::MassMatrix,
            doc: "The full model's inertia matrix `H` (2.6, 2.12), N × N, for simulation and full torque control.".into(),
            args: Args::Q,
            rows: (Dim::N, n),
            cols: Some((Dim::N, n)),
            outputs: flat(&d.full.h),
            compose: None,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        },
        Function {
            id: FunctionId::MassMatrixDot,
            doc: "`Ḣ = Σ_k ∂H/∂q_k q̇_k`, N × N: the exact time derivative of the full inertia matrix, for `Ẇ` of the weight (4.2).".into(),
            args: Args::QQd,
            rows: (Dim::N, n),
            cols: Some((Dim::N, n)),
            outputs: flat(&time_derivative(&d.full.h, n)),
            compose: None,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        },
        Function {
            id: FunctionId::CoriolisQd,
            doc: format!("The full model's `C q̇` (2.6), N entries.\n\n{units}"),
            args: Args::QQd,
            rows: (Dim::N, n),
            cols: None,
            outputs: d.full.c_qd.clone(),
            compose: None,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        },
        Function {
            id: FunctionId::Gravity,
            doc: format!("The full model's gravity terms `g` (2.6), from the potential energy, N entries.{}\n\n{units}", zero_note(&d.full.g)),
            args: Args::Q,
            rows: (Dim::N, n),
            cols: None,
            outputs: d.full.g.clone(),
            compose: None,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        },
        Function {
            id: FunctionId::InverseDynamics,
            doc: format!("The full model's inverse dynamics `τ = H q̈ + C q̇ + g` (2.6), N entries: every joint's force for the acceleration `q̈`, the platform's rows included (what a recursive Newton–Euler computes; [`arm_torque`](super::arm_torque) is its last M rows).\n\n{units}"),
            args: Args::QQdQdd,
            rows: (Dim::N, n),
            cols: None,
            outputs: inverse_dynamics(&d.full),
            compose: None,
            parameters: Vec::new(),
            regrouped: Vec::new(),
        },
    ]
}
