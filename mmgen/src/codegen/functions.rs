//! What the emitted crate computes: the catalogue of emitted functions (which module each
//! lives in, its arguments and shape), with documentation and expressions, all in the
//! description's own joint coordinates.

use crate::dynamics::{FullModel, PTransform, ReducedModel, Symbol};
use crate::kinematics::{Coordinates, Kinematics, Span, Task, jacobian_of, velocity_product};
use crate::robot::Robot;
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
}

impl Dim {
    /// The emitted constant's name.
    pub fn constant(self) -> &'static str {
        match self {
            Dim::N => "N",
            Dim::P => "P",
            Dim::M => "M",
            Dim::Task => "TASK",
        }
    }

    /// Its value for `robot`.
    pub fn size(self, robot: &Robot) -> usize {
        match self {
            Dim::N => robot.n(),
            Dim::P => robot.p(),
            Dim::M => robot.m(),
            Dim::Task => robot.task.kind.dim(),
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
}

impl Module {
    /// Every function module, in the order rustfmt sorts `mod` items.
    pub const ALL: [Module; 3] = [Module::Full, Module::Kinematics, Module::Model];

    /// The module's (and its file's) name.
    pub fn name(self) -> &'static str {
        match self {
            Module::Kinematics => "kinematics",
            Module::Model => "model",
            Module::Full => "full",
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
        }
    }
}

/// Every emitted function, in emission order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[allow(missing_docs)] // Each variant is the function of the same name, documented where emitted.
pub enum FunctionId {
    ForwardKinematics,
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
}

impl FunctionId {
    /// The function's name in the emitted crate.
    pub fn name(self) -> &'static str {
        match self {
            FunctionId::ForwardKinematics => "forward_kinematics",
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
        }
    }

    /// The emitted module it lives in.
    pub fn module(self) -> Module {
        use FunctionId::*;
        match self {
            ForwardKinematics | Jacobian | JacobianDotQd | JacobianDot | ArmBase
            | ArmBaseJacobian | ArmBaseDotQd => Module::Kinematics,
            MassMatrix | MassMatrixDot | CoriolisQd | Gravity => Module::Full,
            HPm | HM | CPmm | CPmmQd | GM | ArmTorque => Module::Model,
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
    /// The outputs, row-major.
    pub outputs: Vec<Expr>,
}

impl Function {
    /// The function's name in the emitted crate.
    pub fn name(&self) -> &'static str {
        self.id.name()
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
}

impl Derived {
    /// Derives the task kinematics, the reduced model by the thesis's method (relative
    /// coordinates, then the P transform) and the full model (directly in the robot's
    /// coordinates).
    pub fn new(robot: &Robot) -> Self {
        let kinematics = Kinematics::new(robot, Span::Whole, Coordinates::Robot);
        let task = Task::new(robot, &kinematics);
        let reduced =
            PTransform::new(robot).reduced(&ReducedModel::derive(robot, Symbol::Christoffel));
        let full = FullModel::derive(robot, &kinematics, Symbol::Christoffel);
        let dims = task.position.len();
        let arm_base = if robot.p() == 0 {
            robot.base.translation[..dims].to_vec()
        } else {
            kinematics.origin[robot.p() - 1][..dims].to_vec()
        };
        Self {
            task,
            reduced,
            full,
            arm_base,
        }
    }
}

fn flat(m: &[Vec<Expr>]) -> Vec<Expr> {
    m.iter().flatten().cloned().collect()
}

/// `Ẋ = Σ_k ∂X/∂q_k q̇_k` of a matrix of the robot's `n` joints that depends on q only (the
/// kinematic and inertia terms), built directly so that no velocity term can be mistaken for
/// one to differentiate.
fn time_derivative(m: &[Vec<Expr>], n: usize) -> Vec<Expr> {
    m.iter()
        .flatten()
        .map(|e| (0..n).map(|k| e.diff(Var::Q(k)).mul_var(Var::Qd(k))).sum())
        .collect()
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
    let (n, p, m) = (robot.n(), robot.p(), robot.m());
    let task = d.task.position.len();
    let units = "Rows are generalised forces: N·m for revolute joints, N for prismatic ones.";
    let note = convention_note(robot);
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
            id: FunctionId::ForwardKinematics,
            doc: format!("Task-point position `x(q)` in the world frame, m, as in (2.3) (TASK entries: world x, y{}).\n\n{note}", if task == 3 { ", z" } else { "" }),
            args: Args::Q,
            rows: (Dim::Task, task),
            cols: None,
            outputs: d.task.position.clone(),
        },
        Function {
            id: FunctionId::Jacobian,
            doc: format!("Task Jacobian `J = ∂x/∂q` (2.4), TASK × N; in non-relative coordinates `J_nr = J_r P` (2.26).\n\n{note}"),
            args: Args::Q,
            rows: (Dim::Task, task),
            cols: Some((Dim::N, n)),
            outputs: flat(&d.task.jacobian),
        },
        Function {
            id: FunctionId::JacobianDotQd,
            doc: "`J̇ q̇`, the velocity-product term of `ẍ = J q̈ + J̇ q̇` that (3.2) subtracts, TASK entries, m/s².".into(),
            args: Args::QQd,
            rows: (Dim::Task, task),
            cols: None,
            outputs: d.task.jacobian_dot_qd.clone(),
        },
        Function {
            id: FunctionId::JacobianDot,
            doc: "`J̇ = Σ_k ∂J/∂q_k q̇_k`, TASK × N: the exact time derivative the null-space term `Ṅ q̇` of (3.2) needs.".into(),
            args: Args::QQd,
            rows: (Dim::Task, task),
            cols: Some((Dim::N, n)),
            outputs: time_derivative(&d.task.jacobian, n),
        },
        Function {
            id: FunctionId::ArmBase,
            doc: "The arm base (origin of frame P, on the platform) in task coordinates, m: the weight law (4.3) measures `l` from it to the tip.".into(),
            args: Args::Q,
            rows: (Dim::Task, task),
            cols: None,
            outputs: d.arm_base.clone(),
        },
        Function {
            id: FunctionId::ArmBaseJacobian,
            doc: "`∂(arm base)/∂q`, TASK × N, for `l̇` in (4.3).".into(),
            args: Args::Q,
            rows: (Dim::Task, task),
            cols: Some((Dim::N, n)),
            outputs: flat(&jacobian_of(&d.arm_base, n)),
        },
        Function {
            id: FunctionId::ArmBaseDotQd,
            doc: "`J̇_base q̇`, the velocity-product term of the arm base's acceleration, for `l̈` in `Ẇ` (4.3).".into(),
            args: Args::QQd,
            rows: (Dim::Task, task),
            cols: None,
            outputs: velocity_product(&jacobian_of(&d.arm_base, n)),
        },
        Function {
            id: FunctionId::HPm,
            doc: "Arm–platform inertia coupling `H_pm = H21` (2.16), M × P, summed over the arm links only.".into(),
            args: Args::Q,
            rows: (Dim::M, m),
            cols: Some((Dim::P, p)),
            outputs: flat(&d.reduced.h_pm),
        },
        Function {
            id: FunctionId::HM,
            doc: "Arm inertia matrix `H_m = H22` (2.11), M × M: the fixed-base arm's.".into(),
            args: Args::Q,
            rows: (Dim::M, m),
            cols: Some((Dim::M, m)),
            outputs: flat(&d.reduced.h_m),
        },
        Function {
            id: FunctionId::CPmm,
            doc: "Coriolis and centrifugal matrix `C_pmm = [C21 C22]` (2.19, 2.23, 2.24), M × N, from the symmetric Christoffel symbols `½(∂H_ij/∂q_k + ∂H_ik/∂q_j − ∂H_jk/∂q_i)` (erratum of 2.18); in non-relative coordinates `Pᵀ C_r P` (erratum of 2.31).".into(),
            args: Args::QQd,
            rows: (Dim::M, m),
            cols: Some((Dim::N, n)),
            outputs: flat(&d.reduced.c_pmm),
        },
        Function {
            id: FunctionId::CPmmQd,
            doc: format!("`C_pmm q̇` (2.24), M entries.\n\n{units}"),
            args: Args::QQd,
            rows: (Dim::M, m),
            cols: None,
            outputs: d.reduced.c_pmm_qd.clone(),
        },
        Function { id: FunctionId::GM, doc: g_m_doc, args: Args::Q, rows: (Dim::M, m), cols: None, outputs: d.reduced.g_m.clone() },
        Function {
            id: FunctionId::ArmTorque,
            doc: format!("Arm torques of the combined controller (3.8): `τ_m = [H_pm H_m] q̈ + C_pmm q̇ + g_m` (2.24), M entries, for the full acceleration `q̈ = [q̈_p; q̈_m]`.\n\n{units}"),
            args: Args::QQdQdd,
            rows: (Dim::M, m),
            cols: None,
            outputs: arm,
        },
        Function {
            id: FunctionId::MassMatrix,
            doc: "The full model's inertia matrix `H` (2.6, 2.12), N × N, for simulation and full torque control.".into(),
            args: Args::Q,
            rows: (Dim::N, n),
            cols: Some((Dim::N, n)),
            outputs: flat(&d.full.h),
        },
        Function {
            id: FunctionId::MassMatrixDot,
            doc: "`Ḣ = Σ_k ∂H/∂q_k q̇_k`, N × N: the exact time derivative of the full inertia matrix, for `Ẇ` of the weight (4.2).".into(),
            args: Args::QQd,
            rows: (Dim::N, n),
            cols: Some((Dim::N, n)),
            outputs: time_derivative(&d.full.h, n),
        },
        Function {
            id: FunctionId::CoriolisQd,
            doc: format!("The full model's `C q̇` (2.6), N entries.\n\n{units}"),
            args: Args::QQd,
            rows: (Dim::N, n),
            cols: None,
            outputs: d.full.c_qd.clone(),
        },
        Function {
            id: FunctionId::Gravity,
            doc: format!("The full model's gravity terms `g` (2.6), from the potential energy, N entries.{}\n\n{units}", zero_note(&d.full.g)),
            args: Args::Q,
            rows: (Dim::N, n),
            cols: None,
            outputs: d.full.g.clone(),
        },
    ]
}
