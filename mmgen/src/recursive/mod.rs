//! The model's dynamics by recursive algorithms: a second lowering path, next to the canonical
//! Lagrange form, for the functions whose canonical expansion a recursion shares better.
//!
//! The algorithms — Newton–Euler ([`newton_euler`]) and the composite rigid body algorithm
//! ([`composite`]) — are written once over a [`Scalar`] and run on:
//!
//! - [`Traced`] values, which record the program to emit, dropping every operation on the
//!   exact zeros and ones of the frames (a *customised symbolic* Newton–Euler, Khalil and
//!   Kleinfinger 1987);
//! - canonical [`Expr`]s, which gives the same functions in the canonical form, so a test can
//!   compare them exactly with the Lagrange derivation (the model of record).
//!
//! In the description's coordinates (`q_r = P q_nr`, 2.25): `q̇_r = P q̇_nr`, `τ_nr = Pᵀ τ_r`,
//! `H_nr = Pᵀ H_r P`. Ḣ is the derivative of H along q̇ by dual numbers, and the Christoffel
//! matrix is `C = ½ ∂(C q̇)/∂q̇` (the symbols `c_ijk` are symmetric in j, k), one dual pass of
//! Newton–Euler per column.

mod chain;
mod composite;
mod newton_euler;
mod regressor;
mod scalar;

use std::cell::RefCell;
use std::rc::Rc;

use chain::{Body, JointInput, Link, links, links_with};
pub use scalar::{Dual, Scalar, Traced};

use crate::codegen::FunctionId;
use crate::codegen::functions::Function;
use crate::identification::{Standard, StandardId};
use crate::robot::{JointKind, Robot};
use crate::sym::lower::{Program, Tape, TrigMode, Value};
use crate::sym::matrix::constant_vec;
use crate::sym::{Angle, Expr, Rational, Var};

/// The functions this path computes: every dynamics function (which is what a function with
/// runtime parameters must be lowered by: the canonical form holds no parameters), the
/// regressors and the payload's body Jacobian.
pub fn covers(id: FunctionId) -> bool {
    use FunctionId::*;
    id.is_dynamics()
        || matches!(
            id,
            BaseRegressor | PayloadRegressor | PayloadJacobian | PayloadJacobianDot
        )
}

/// A state's inputs on scalar type S, in the description's coordinates.
pub struct State<S> {
    /// Per joint, cos and sin of the relative angle, or the prismatic coordinate.
    pub joints: Vec<JointInput<S>>,
    /// q̇_nr.
    pub qd: Vec<S>,
    /// q̈_nr.
    pub qdd: Vec<S>,
}

fn p_matrix(robot: &Robot) -> Vec<Vec<i64>> {
    robot
        .p_matrix()
        .iter()
        .map(|row| row.iter().map(|&x| i64::from(x)).collect())
        .collect()
}

fn int<S: Scalar>(k: i64) -> S {
    S::constant(&Expr::constant(Rational::from(k)))
}

/// `P x` (x in the description's coordinates → relative).
fn to_relative<S: Scalar>(p: &[Vec<i64>], x: &[S]) -> Vec<S> {
    p.iter()
        .map(|row| {
            row.iter().zip(x).fold(S::zero(), |acc, (&w, xi)| match w {
                0 => acc,
                1 => acc.add(xi),
                -1 => acc.sub(xi),
                w => acc.add(&int::<S>(w).mul(xi)),
            })
        })
        .collect()
}

/// `Pᵀ y` (generalised forces, relative → the description's coordinates).
fn from_relative<S: Scalar>(p: &[Vec<i64>], y: &[S]) -> Vec<S> {
    let n = p.len();
    (0..n)
        .map(|k| {
            (0..n).fold(S::zero(), |acc, i| match p[i][k] {
                0 => acc,
                1 => acc.add(&y[i]),
                -1 => acc.sub(&y[i]),
                w => acc.add(&int::<S>(w).mul(&y[i])),
            })
        })
        .collect()
}

/// `Pᵀ H P`.
fn congruence<S: Scalar>(p: &[Vec<i64>], h: &[Vec<S>]) -> Vec<Vec<S>> {
    let n = p.len();
    let cols: Vec<Vec<S>> = (0..n)
        .map(|j| from_relative(p, &h.iter().map(|row| row[j].clone()).collect::<Vec<_>>()))
        .collect();
    // cols[j][k] = (Pᵀ H)[k][j]; now multiply by P on the right.
    let rows: Vec<Vec<S>> = (0..n)
        .map(|k| (0..n).map(|j| cols[j][k].clone()).collect())
        .collect();
    times_p(p, &rows)
}

fn gravity<S: Scalar>(robot: &Robot) -> [S; 3] {
    let g = constant_vec(&robot.gravity);
    core::array::from_fn(|i| S::constant(&g[i]))
}

/// The outputs of function `f` (row-major, as the catalogue lays them out) at `state`, or
/// `None` for a function this path does not compute.
///
/// The arm rows of the dynamics (and, by symmetry, H's arm columns) are those of `arm`'s
/// bodies when it is given (the runtime parameters': see [`runtime_chain`]); H's platform
/// block and the platform rows of C q̇ and g are the description's, and the platform rows of
/// the inverse dynamics are `H_pp q̈_p + c_p + g_p` of the description plus `H_pm q̈_m` of
/// `arm`. Without `arm`, all are the description's.
pub fn outputs<S: Scalar>(
    robot: &Robot,
    f: &Function,
    state: &State<S>,
    arm: Option<&[Link<S>]>,
) -> Option<Vec<S>> {
    use FunctionId::*;
    let id = f.id;
    let (n, p) = (robot.n(), robot.p());
    let pm = p_matrix(robot);
    let chain: Vec<Link<S>> = links(robot, 0);
    let arm_chain: &[Link<S>] = arm.unwrap_or(&chain);
    let zeros = || vec![S::zero(); n];
    let qd = to_relative(&pm, &state.qd);
    let qdd = to_relative(&pm, &state.qdd);
    let g = gravity::<S>(robot);
    // Relative-coordinate joint forces: the arm rows of `arm_chain`, the platform rows of the
    // description (computed once when they are the same chain).
    let tau_rows = |qd: &[S], qdd: &[S], g: Option<&[S; 3]>| -> Vec<S> {
        let mut t = newton_euler::inverse_dynamics(arm_chain, &state.joints, qd, qdd, g);
        if arm.is_some() && p > 0 {
            let platform = newton_euler::inverse_dynamics(&chain, &state.joints, qd, qdd, g);
            t[..p].clone_from_slice(&platform[..p]);
        }
        t
    };
    let tau = |qd: &[S], qdd: &[S], g: Option<&[S; 3]>| from_relative(&pm, &tau_rows(qd, qdd, g));
    // Relative-coordinate H of `arm_chain` in its arm rows and columns, the description's
    // platform block.
    let h_rel = |joints: &[JointInput<S>]| -> Vec<Vec<S>> {
        let mut h = composite::inertia_matrix(arm_chain, joints);
        if arm.is_some() {
            platform_block(&mut h, composite::inertia_matrix(&chain, joints), p);
        }
        h
    };
    let h = || congruence(&pm, &h_rel(&state.joints));
    let block = |m: &[Vec<S>], cols: core::ops::Range<usize>| -> Vec<S> {
        m[p..]
            .iter()
            .flat_map(|row| row[cols.clone()].to_vec())
            .collect()
    };
    // The chain on dual numbers: `arm`'s bodies as constants of the derivative.
    let dual_chain = || -> Vec<Link<Dual<S>>> {
        match arm {
            None => links(robot, 0),
            Some(arm) => links_with(robot, 0, |i| arm[i].body.map(Dual::of_constant)),
        }
    };
    Some(match id {
        MassMatrix => h().into_iter().flatten().collect(),
        HPm => block(&h(), 0..p),
        HM => block(&h(), p..n),
        Gravity => tau(&zeros(), &zeros(), Some(&g)),
        GM => tau(&zeros(), &zeros(), Some(&g))[p..].to_vec(),
        CoriolisQd => tau(&qd, &zeros(), None),
        CPmmQd => tau(&qd, &zeros(), None)[p..].to_vec(),
        ArmTorque => tau(&qd, &qdd, Some(&g))[p..].to_vec(),
        InverseDynamics => {
            let mut t = tau_rows(&qd, &qdd, Some(&g));
            if arm.is_some() && p > 0 {
                // The platform rows: the description's with the arm at rest, `H_pp q̈_p +
                // c_p + g_p`, plus `H_pm q̈_m` of the arm rows' H (its transpose).
                let mut at_rest = qdd.clone();
                for x in &mut at_rest[p..] {
                    *x = S::zero();
                }
                let platform =
                    newton_euler::inverse_dynamics(&chain, &state.joints, &qd, &at_rest, Some(&g));
                let arm_h = composite::inertia_matrix(arm_chain, &state.joints);
                for (i, ti) in t.iter_mut().enumerate().take(p) {
                    *ti = (p..n).fold(platform[i].clone(), |acc, j| {
                        acc.add(&arm_h[j][i].mul(&qdd[j]))
                    });
                }
            }
            from_relative(&pm, &t)
        }
        MassMatrixDot => {
            // H along the trajectory: each input carries its rate.
            let dual = dual_along_qd(&state.joints, &qd);
            let dchain = dual_chain();
            let mut hd = composite::inertia_matrix(&dchain, &dual);
            if arm.is_some() {
                let nominal = composite::inertia_matrix(&links::<Dual<S>>(robot, 0), &dual);
                platform_block(&mut hd, nominal, p);
            }
            let rates: Vec<Vec<S>> = hd
                .into_iter()
                .map(|row| row.into_iter().map(|x| x.d).collect())
                .collect();
            congruence(&pm, &rates).into_iter().flatten().collect()
        }
        CPmm => {
            // C = ½ ∂(C q̇)/∂q̇, column k by seeding q̇_nr,k (so q̇_r moves along P e_k).
            let dchain = dual_chain();
            let joints: Vec<JointInput<Dual<S>>> =
                state.joints.iter().map(constant_input).collect();
            let half = S::constant(&Expr::constant(Rational::HALF));
            let columns: Vec<Vec<S>> = (0..n)
                .map(|k| {
                    let seeded: Vec<Dual<S>> = (0..n)
                        .map(|i| Dual {
                            v: qd[i].clone(),
                            d: int::<S>(pm[i][k]),
                        })
                        .collect();
                    let none = vec![Dual::<S>::zero(); n];
                    let t = newton_euler::inverse_dynamics(&dchain, &joints, &seeded, &none, None);
                    let d: Vec<S> = t.into_iter().map(|x| x.d).collect();
                    from_relative(&pm, &d)
                        .into_iter()
                        .map(|x| half.mul(&x))
                        .collect()
                })
                .collect();
            (p..n)
                .flat_map(|i| columns.iter().map(move |col| col[i].clone()))
                .collect()
        }
        BaseRegressor | PayloadRegressor => {
            // Every column in relative coordinates, then `Pᵀ` (block diagonal: the arm rows
            // map among themselves).
            let columns = regressor::regressor(
                &chain,
                &state.joints,
                &qd,
                &qdd,
                Some(&g),
                p..n,
                &f.parameters,
            );
            let columns: Vec<Vec<S>> = columns
                .iter()
                .map(|c| from_relative(&pm, c)[p..].to_vec())
                .collect();
            (0..n - p)
                .flat_map(|r| columns.iter().map(move |c| c[r].clone()))
                .collect()
        }
        PayloadJacobian => {
            let j = regressor::body_jacobian(&chain, &state.joints, robot.task.link);
            times_p(&pm, &j).into_iter().flatten().collect()
        }
        PayloadJacobianDot => {
            // Along the trajectory: each input carries its rate.
            let dual = dual_along_qd(&state.joints, &qd);
            let dchain: Vec<Link<Dual<S>>> = links(robot, 0);
            let j = regressor::body_jacobian(&dchain, &dual, robot.task.link);
            let rates: Vec<Vec<S>> = j
                .into_iter()
                .map(|row| row.into_iter().map(|x| x.d).collect())
                .collect();
            times_p(&pm, &rates).into_iter().flatten().collect()
        }
        _ => return None,
    })
}

/// `h` with its leading `p × p` block (the platform's) from `nominal`.
fn platform_block<T: Clone>(h: &mut [Vec<T>], nominal: Vec<Vec<T>>, p: usize) {
    for (row, nominal) in h.iter_mut().zip(nominal).take(p) {
        row[..p].clone_from_slice(&nominal[..p]);
    }
}

/// `X P`: a matrix's relative-coordinate columns combined into the description's; each row
/// is `Pᵀ` of the row, as for a force.
fn times_p<S: Scalar>(p: &[Vec<i64>], x: &[Vec<S>]) -> Vec<Vec<S>> {
    x.iter().map(|row| from_relative(p, row)).collect()
}

fn constant_input<S: Scalar>(j: &JointInput<S>) -> JointInput<Dual<S>> {
    let c = Dual::of_constant;
    match j {
        JointInput::Revolute(co, si) => JointInput::Revolute(c(co), c(si)),
        JointInput::Prismatic(q) => JointInput::Prismatic(c(q)),
    }
}

/// The inputs as dual numbers carrying their time derivatives: `ċ = −s q̇`, `ṡ = c q̇`,
/// `q̇` (relative rates `qd`).
fn dual_along_qd<S: Scalar>(joints: &[JointInput<S>], qd: &[S]) -> Vec<JointInput<Dual<S>>> {
    joints
        .iter()
        .zip(qd)
        .map(|(j, r)| match j {
            JointInput::Revolute(c, s) => JointInput::Revolute(
                Dual {
                    v: c.clone(),
                    d: s.mul(r).neg(),
                },
                Dual {
                    v: s.clone(),
                    d: c.mul(r),
                },
            ),
            JointInput::Prismatic(q) => JointInput::Prismatic(Dual {
                v: q.clone(),
                d: r.clone(),
            }),
        })
        .collect()
}

/// The relative angle of joint i in the description's coordinates: `Σ_k P_ik q_k`.
fn relative_angle(p: &[Vec<i64>], i: usize) -> Angle {
    let mut a = Angle::ZERO;
    for (k, &w) in p[i].iter().enumerate() {
        for _ in 0..w.unsigned_abs() {
            let q = Angle::robot_joint(k);
            a = if w > 0 { a.plus(q) } else { a.minus(q) }.unwrap_or(a);
        }
    }
    a
}

/// The state as canonical expressions: `cos`, `sin` of the relative angles, `q`, `q̇`, `q̈`.
pub fn symbolic_state(robot: &Robot) -> State<Expr> {
    let pm = p_matrix(robot);
    let var = |v: Var| Expr::one().mul_var(v);
    State {
        joints: robot
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| match j.kind {
                JointKind::Revolute => {
                    let a = relative_angle(&pm, i);
                    JointInput::Revolute(Expr::cos(a), Expr::sin(a))
                }
                JointKind::Prismatic => {
                    // A prismatic coordinate is its own relative coordinate (P is the identity
                    // on prismatic joints).
                    JointInput::Prismatic(var(Var::Q(i)))
                }
            })
            .collect(),
        qd: (0..robot.n()).map(|i| var(Var::Qd(i))).collect(),
        qdd: (0..robot.n()).map(|i| var(Var::Qdd(i))).collect(),
    }
}

/// The program computing function `f` recursively, trigonometry as `mode` says; `None` for a
/// function this path does not compute. A function with runtime parameters is traced with the
/// base parameters as inputs; any other on the description's bodies.
pub fn program(robot: &Robot, f: &Function, mode: TrigMode) -> Option<Program> {
    if !covers(f.id) {
        return None;
    }
    if f.takes_parameters() {
        return trace(robot, f, mode, Bodies::Inputs(&f.parameters));
    }
    trace(robot, f, mode, Bodies::Description)
}

/// A dynamics function of a specialised model traced on the base parameters' bodies instead
/// (kept standard parameters at β's exact values, the others zero: [`runtime_chain`]): its arm
/// rows are exactly the same polynomials, and often cheaper, the regrouping having merged what
/// the bodies spread over several parameters. `None` where `f` has no such bodies.
pub fn regrouped_program(robot: &Robot, f: &Function, mode: TrigMode) -> Option<Program> {
    if !covers(f.id) || f.regrouped.is_empty() {
        return None;
    }
    trace(robot, f, mode, Bodies::Regrouped(&f.regrouped))
}

/// The arm rows' bodies a program is traced with.
enum Bodies<'a> {
    /// The description's.
    Description,
    /// The base parameters as inputs, in the kept standard parameters of the list.
    Inputs(&'a [StandardId]),
    /// The base parameters at these exact values, in their kept standard parameters.
    Regrouped(&'a [(StandardId, Expr)]),
}

fn trace(robot: &Robot, f: &Function, mode: TrigMode, bodies: Bodies<'_>) -> Option<Program> {
    let tape = Rc::new(RefCell::new(Tape::new(mode)));
    let values: Vec<Value> = {
        let pm = p_matrix(robot);
        let on = |v: Value| match v {
            Value::Const(e) => Traced::Const(e),
            v => Traced::On(tape.clone(), v),
        };
        let input = |v: Var| {
            let x = tape.borrow_mut().input(v);
            on(x)
        };
        let joints = robot
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| match j.kind {
                JointKind::Revolute => {
                    let (c, s) = tape.borrow_mut().angle(relative_angle(&pm, i));
                    JointInput::Revolute(on(c), on(s))
                }
                JointKind::Prismatic => JointInput::Prismatic(input(Var::Q(i))),
            })
            .collect();
        let state = State {
            joints,
            qd: (0..robot.n()).map(|i| input(Var::Qd(i))).collect(),
            qdd: (0..robot.n()).map(|i| input(Var::Qdd(i))).collect(),
        };
        let arm = match bodies {
            Bodies::Description => None,
            Bodies::Inputs(kept) => Some(runtime_chain(robot, kept, |k| {
                let x = tape.borrow_mut().parameter(k);
                on(x)
            })),
            Bodies::Regrouped(values) => {
                let kept: Vec<StandardId> = values.iter().map(|(s, _)| *s).collect();
                Some(runtime_chain(robot, &kept, |k| {
                    Traced::Const(values[k].1.clone())
                }))
            }
        };
        outputs(robot, f, &state, arm.as_deref())?
            .iter()
            .map(Traced::value)
            .collect()
    };
    let tape = Rc::try_unwrap(tape).ok()?.into_inner();
    Some(tape.finish(&values))
}

/// Function `f` computed by this path in canonical form: the same algorithm the emitted
/// program records, run on exact expressions, so that it can be compared term by term with
/// the Lagrange derivation. `None` for a function this path does not compute.
pub fn canonical_outputs(robot: &Robot, f: &Function) -> Option<Vec<Expr>> {
    outputs(robot, f, &symbolic_state(robot), None)
}

/// The chain whose bodies carry the base parameters: base parameter β_k (`parameter(k)`) in
/// the standard parameter `kept[k]` it stands in for, every other standard parameter zero.
/// Its arm rows are exactly the arm rows at the parameters the β come from: each β_k is its
/// kept parameter plus a combination of eliminated ones, and the arm rows are `Y_β β`
/// ([`crate::BaseParameters`]). Its platform rows are not (the eliminated parameters act
/// there), so [`outputs`] takes those from the description.
pub fn runtime_chain<S: Scalar>(
    robot: &Robot,
    kept: &[StandardId],
    parameter: impl Fn(usize) -> S,
) -> Vec<Link<S>> {
    links_with(robot, 0, |i| {
        Body::from_standard(core::array::from_fn(|s| {
            let at = (i, Standard::ALL[s]);
            kept.iter()
                .position(|&k| k == at)
                .map_or_else(S::zero, &parameter)
        }))
    })
}
