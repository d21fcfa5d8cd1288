//! What the emitted crate computes: every function, its arguments, shape, documentation and
//! expressions, all in the description's own joint coordinates.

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

/// One emitted function.
#[derive(Clone, Debug)]
pub struct Function {
    /// Its name in the emitted crate.
    pub name: &'static str,
    /// Its doc comment (Markdown), naming the thesis equation.
    pub doc: String,
    /// Arguments.
    pub args: Args,
    /// Output rows, and the emitted constant naming their count.
    pub rows: (usize, &'static str),
    /// Columns of a matrix output (`None` for a vector), and their constant.
    pub cols: Option<(usize, &'static str)>,
    /// The outputs, row-major.
    pub outputs: Vec<Expr>,
}

impl Function {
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
            robot.base.translation[..dims]
                .iter()
                .map(|x| Expr::constant(x.clone()))
                .collect()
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

/// `Ẋ = Σ_k ∂X/∂q_k q̇_k` of a matrix that depends on q only.
fn time_derivative(m: &[Vec<Expr>]) -> Vec<Expr> {
    m.iter()
        .flatten()
        .map(|e| {
            e.time_derivative()
                .expect("kinematic and inertia terms hold no accelerations")
        })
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
            name: "forward_kinematics",
            doc: format!("Task-point position `x(q)` in the world frame, m, as in (2.3) (TASK entries: world x, y{}).\n\n{note}", if task == 3 { ", z" } else { "" }),
            args: Args::Q,
            rows: (task, "TASK"),
            cols: None,
            outputs: d.task.position.clone(),
        },
        Function {
            name: "jacobian",
            doc: format!("Task Jacobian `J = ∂x/∂q` (2.4), TASK × N; in non-relative coordinates `J_nr = J_r P` (2.26).\n\n{note}"),
            args: Args::Q,
            rows: (task, "TASK"),
            cols: Some((n, "N")),
            outputs: flat(&d.task.jacobian),
        },
        Function {
            name: "jacobian_dot_qd",
            doc: "`J̇ q̇`, the velocity-product term of `ẍ = J q̈ + J̇ q̇` that (3.2) subtracts, TASK entries, m/s².".into(),
            args: Args::QQd,
            rows: (task, "TASK"),
            cols: None,
            outputs: d.task.jacobian_dot_qd.clone(),
        },
        Function {
            name: "jacobian_dot",
            doc: "`J̇ = Σ_k ∂J/∂q_k q̇_k`, TASK × N: the exact time derivative the null-space term `Ṅ q̇` of (3.2) needs.".into(),
            args: Args::QQd,
            rows: (task, "TASK"),
            cols: Some((n, "N")),
            outputs: time_derivative(&d.task.jacobian),
        },
        Function {
            name: "arm_base",
            doc: "The arm base (origin of frame P, on the platform) in task coordinates, m: the weight law (4.3) measures `l` from it to the tip.".into(),
            args: Args::Q,
            rows: (task, "TASK"),
            cols: None,
            outputs: d.arm_base.clone(),
        },
        Function {
            name: "arm_base_jacobian",
            doc: "`∂(arm base)/∂q`, TASK × N, for `l̇` in (4.3).".into(),
            args: Args::Q,
            rows: (task, "TASK"),
            cols: Some((n, "N")),
            outputs: flat(&jacobian_of(&d.arm_base, n)),
        },
        Function {
            name: "arm_base_dot_qd",
            doc: "`J̇_base q̇`, the velocity-product term of the arm base's acceleration, for `l̈` in `Ẇ` (4.3).".into(),
            args: Args::QQd,
            rows: (task, "TASK"),
            cols: None,
            outputs: velocity_product(&jacobian_of(&d.arm_base, n)),
        },
        Function {
            name: "h_pm",
            doc: "Arm–platform inertia coupling `H_pm = H21` (2.16), M × P, summed over the arm links only.".into(),
            args: Args::Q,
            rows: (m, "M"),
            cols: Some((p, "P")),
            outputs: flat(&d.reduced.h_pm),
        },
        Function {
            name: "h_m",
            doc: "Arm inertia matrix `H_m = H22` (2.11), M × M: the fixed-base arm's.".into(),
            args: Args::Q,
            rows: (m, "M"),
            cols: Some((m, "M")),
            outputs: flat(&d.reduced.h_m),
        },
        Function {
            name: "c_pmm",
            doc: "Coriolis and centrifugal matrix `C_pmm = [C21 C22]` (2.19, 2.23, 2.24), M × N, from the symmetric Christoffel symbols `½(∂H_ij/∂q_k + ∂H_ik/∂q_j − ∂H_jk/∂q_i)` (erratum of 2.18); in non-relative coordinates `Pᵀ C_r P` (erratum of 2.31).".into(),
            args: Args::QQd,
            rows: (m, "M"),
            cols: Some((n, "N")),
            outputs: flat(&d.reduced.c_pmm),
        },
        Function {
            name: "c_pmm_qd",
            doc: format!("`C_pmm q̇` (2.24), M entries.\n\n{units}"),
            args: Args::QQd,
            rows: (m, "M"),
            cols: None,
            outputs: d.reduced.c_pmm_qd.clone(),
        },
        Function { name: "g_m", doc: g_m_doc, args: Args::Q, rows: (m, "M"), cols: None, outputs: d.reduced.g_m.clone() },
        Function {
            name: "arm_torque",
            doc: format!("Arm torques of the combined controller (3.8): `τ_m = [H_pm H_m] q̈ + C_pmm q̇ + g_m` (2.24), M entries, for the full acceleration `q̈ = [q̈_p; q̈_m]`.\n\n{units}"),
            args: Args::QQdQdd,
            rows: (m, "M"),
            cols: None,
            outputs: arm,
        },
        Function {
            name: "mass_matrix",
            doc: "The full model's inertia matrix `H` (2.6, 2.12), N × N, for simulation and full torque control.".into(),
            args: Args::Q,
            rows: (n, "N"),
            cols: Some((n, "N")),
            outputs: flat(&d.full.h),
        },
        Function {
            name: "mass_matrix_dot",
            doc: "`Ḣ = Σ_k ∂H/∂q_k q̇_k`, N × N: the exact time derivative of the full inertia matrix, for `Ẇ` of the weight (4.2).".into(),
            args: Args::QQd,
            rows: (n, "N"),
            cols: Some((n, "N")),
            outputs: time_derivative(&d.full.h),
        },
        Function {
            name: "coriolis_qd",
            doc: format!("The full model's `C q̇` (2.6), N entries.\n\n{units}"),
            args: Args::QQd,
            rows: (n, "N"),
            cols: None,
            outputs: d.full.c_qd.clone(),
        },
        Function {
            name: "gravity",
            doc: format!("The full model's gravity terms `g` (2.6), from the potential energy, N entries.{}\n\n{units}", zero_note(&d.full.g)),
            args: Args::Q,
            rows: (n, "N"),
            cols: None,
            outputs: d.full.g.clone(),
        },
    ]
}
