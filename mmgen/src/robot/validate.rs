//! The rules a description must satisfy beyond each value's own type and range: physical
//! consistency of inertias and rotations, and the rules that relate several values.

use core::ops::Range;

use super::diagnostic::Diagnostic;
use super::draft::Draft;
use super::model::*;
use super::reader::Reader;
use crate::sym::{Expr, Rational};

/// The 2×2 principal minors and the determinant of a symmetric 3×3 matrix, exactly.
fn minors(m: &[[Rational; 3]; 3]) -> [Rational; 4] {
    let minor = |i: usize, j: usize| &m[i][i] * &m[j][j] - &m[i][j] * &m[i][j];
    let cofactor =
        |a: usize, b: usize, c: usize, d: usize| &m[1][a] * &m[2][b] - &m[1][c] * &m[2][d];
    let det = &m[0][0] * &cofactor(1, 2, 2, 1) - &m[0][1] * &cofactor(0, 2, 2, 0)
        + &m[0][2] * &cofactor(0, 1, 1, 0);
    [minor(0, 1), minor(0, 2), minor(1, 2), det]
}

/// Exact positive semi-definiteness of a symmetric 3×3 matrix: every principal minor ≥ 0.
fn is_psd(m: &[[Rational; 3]; 3]) -> bool {
    (0..3).all(|i| m[i][i].signum() >= 0) && minors(m).iter().all(|x| x.signum() >= 0)
}

/// Why an inertia tensor is not physically realisable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum InertiaFault {
    /// Not positive semi-definite: some axis has a negative moment.
    NotPsd,
    /// Positive semi-definite, but principal moments with `I1 + I2 < I3`.
    Triangle,
}

/// Whether an inertia tensor is physically realisable, exactly: positive semi-definite, and its
/// principal moments satisfy the triangle inequality `I1 + I2 ≥ I3`. The second holds iff
/// `Σ = ½ tr(I)·1 − I` (the mass distribution's second moment) is positive semi-definite,
/// which is checked exactly without computing eigenvalues. Both checks are invariant under
/// rotation, so the frame the tensor is given in does not matter. Shared by the TOML and the
/// URDF front ends.
pub(crate) fn inertia_fault(inertia: &Inertia) -> Option<InertiaFault> {
    let m = inertia.matrix();
    let half_trace = &(&(&m[0][0] + &m[1][1]) + &m[2][2]) * &Rational::HALF;
    let second_moment: [[Rational; 3]; 3] = core::array::from_fn(|i| {
        core::array::from_fn(|j| {
            let diag = if i == j {
                half_trace.clone()
            } else {
                Rational::ZERO
            };
            &diag - &m[i][j]
        })
    });
    if !is_psd(&m) {
        Some(InertiaFault::NotPsd)
    } else if !is_psd(&second_moment) {
        Some(InertiaFault::Triangle)
    } else {
        None
    }
}

/// Checks that an inertia tensor is physically realisable (see [`inertia_fault`]).
pub(crate) fn inertia(
    r: &mut Reader<'_>,
    inertia: &Inertia,
    span: Range<usize>,
    what: &str,
) -> bool {
    match inertia_fault(inertia) {
        None => true,
        Some(InertiaFault::NotPsd) => {
            r.errors.push(
                Diagnostic::new(span, format!("the inertia tensor of {what} is not positive semi-definite"))
                    .with_help("give the inertia about the centre of mass in kg·m²; products of inertia (xy, xz, yz) enter with their sign as matrix entries"),
            );
            false
        }
        Some(InertiaFault::Triangle) => {
            r.errors.push(
                Diagnostic::new(
                    span,
                    format!("the inertia tensor of {what} violates the triangle inequality"),
                )
                .with_help("no rigid body has principal moments with I1 + I2 < I3"),
            );
            false
        }
    }
}

/// Checks that the base rotation is exactly orthonormal with determinant +1.
pub(crate) fn rotation(r: &mut Reader<'_>, m: &[[Rational; 3]; 3], span: Range<usize>) -> bool {
    let orthonormal = (0..3).all(|i| {
        (0..3).all(|j| {
            let dot = m[i]
                .iter()
                .zip(&m[j])
                .fold(Rational::ZERO, |acc, (a, b)| &acc + &(a * b));
            dot == if i == j {
                Rational::ONE
            } else {
                Rational::ZERO
            }
        })
    });
    let [.., det] = minors(m);
    let message = match (orthonormal, det == Rational::ONE) {
        (true, true) => return true,
        (true, false) => "the base rotation is a reflection (determinant −1), not a rotation",
        (false, _) => "the base rotation is not orthonormal (R Rᵀ ≠ I exactly)",
    };
    r.errors.push(
        Diagnostic::new(span, message)
            .with_help("rows of exact numbers, e.g. [[0, 0, 1], [-1, 0, 0], [0, -1, 0]]; columns are frame 0's axes in the world"),
    );
    false
}

/// The rules that relate several values. Rules whose inputs failed to read are skipped, so a
/// single mistake is not reported twice.
pub(crate) fn cross(r: &mut Reader<'_>, draft: &Draft) {
    let robot = &draft.robot;
    let spans = &draft.spans;
    let n = robot.n();

    // Duplicate joint names.
    for (i, joint) in robot.joints.iter().enumerate() {
        if !draft.names_ok[i] {
            continue;
        }
        let earlier = robot.joints[..i].iter().zip(&draft.names_ok);
        if let Some(first) = earlier
            .clone()
            .position(|(j, &ok)| ok && j.name == joint.name)
        {
            let span = spans.joints[i]
                .name
                .clone()
                .unwrap_or_else(|| spans.joints[i].table.clone());
            r.errors.push(
                Diagnostic::new(span, format!("duplicate joint name \"{}\"", joint.name))
                    .with_help(format!(
                        "joint {} already has this name; names must be unique",
                        first + 1
                    )),
            );
        }
    }

    if n > crate::sym::MAX_JOINTS {
        let span = spans
            .joints
            .get(crate::sym::MAX_JOINTS)
            .map_or(0..0, |j| j.table.clone());
        r.errors.push(
            Diagnostic::new(
                span,
                format!(
                    "the chain has {n} joints; mmgen supports at most {}",
                    crate::sym::MAX_JOINTS
                ),
            )
            .with_help("the symbolic engine's keys are sized for 16 joints"),
        );
        return;
    }
    if n == 0 || !draft.dof_ok {
        return;
    }
    let p = robot.p();
    let dof_span = spans.dof.clone().unwrap_or(0..0);
    if p > n {
        r.errors.push(
            Diagnostic::new(
                dof_span,
                format!("the platform has {p} DoF but the chain has only {n} joints"),
            )
            .with_help("the platform is the first `dof` joints of the chain"),
        );
        return;
    }
    if p == n {
        r.errors.push(
            Diagnostic::new(
                dof_span,
                format!("the platform takes all {n} joints, leaving the arm with none (m = 0)"),
            )
            .with_help(
                "a mobile manipulator needs at least one arm joint after the platform joints",
            ),
        );
        return;
    }

    // Absolute arm angles: revolute joints about parallel axes only.
    if robot.convention == AngleConvention::Absolute {
        let conv_span = spans.convention.clone().unwrap_or(0..0);
        for i in p..n {
            let joint = &robot.joints[i];
            if !draft.joints_ok[i] {
                continue;
            }
            if joint.kind == JointKind::Prismatic {
                let span = spans.joints[i]
                    .kind
                    .clone()
                    .unwrap_or_else(|| spans.joints[i].table.clone());
                r.errors.push(
                    Diagnostic::new(span, format!("arm joint `{}` is prismatic, but the arm convention is \"absolute\"", joint.name))
                        .with_help("absolute angles (thesis 2.5.1) are defined for revolute arm joints only; use convention = \"relative\""),
                );
            }
            // Standard DH: α_i twists joint i+1's axis relative to joint i's; modified DH: α_i
            // twists joint i's axis relative to joint i−1's.
            let twist_between = match robot.dh {
                DhConvention::Standard => i + 1 < n,
                DhConvention::Modified => i > p,
            };
            let Some(dh) = joint.dh() else {
                let span = spans.joints[i].table.clone();
                r.errors.push(
                    Diagnostic::new(span, format!("the arm convention is \"absolute\", but arm joint `{}` is not a DH row", joint.name))
                        .with_help("absolute angles (thesis 2.5.1) are defined for a DH table of parallel axes; use convention = \"relative\""),
                );
                continue;
            };
            if twist_between && (dh.alpha.quarter.count() != 0 || dh.alpha.symbol.is_some()) {
                let span = spans.joints[i].alpha.clone().unwrap_or(conv_span.clone());
                r.errors.push(
                    Diagnostic::new(span, format!("the arm convention is \"absolute\", but alpha of arm joint `{}` makes its neighbouring axes non-parallel", joint.name))
                        .with_help("absolute angles are sums of relative ones only for parallel axes (alpha = 0 within the arm)"),
                );
            }
        }
    }

    // The task point must ride on the arm and move with it.
    if draft.task_ok {
        let link = robot.task.link;
        let span = spans
            .task_link
            .clone()
            .or(spans.task_section.clone())
            .unwrap_or(0..0);
        if link < p {
            r.errors.push(
                Diagnostic::new(
                    span,
                    format!(
                        "the tool is on platform link `{}`: zero-length task chain",
                        robot.joints[link].name
                    ),
                )
                .with_help("the task point must be on an arm link, so that the arm moves it"),
            );
        } else if (p..=link).all(|i| draft.joints_ok[i]) {
            let all_revolute = (p..=link).all(|i| robot.joints[i].kind == JointKind::Revolute);
            let lengths_zero = (p..=link).all(|i| {
                // Only DH rows are checked here; frames given the URDF way are taken as given.
                let Some(j) = robot.joints[i].dh() else {
                    return false;
                };
                // The first arm joint's d runs along its own axis (both conventions), and in
                // modified DH its a places that axis; neither moves the tool when it turns.
                let a_counts = !(robot.dh == DhConvention::Modified && i == p);
                let d_counts = i != p;
                (!a_counts || j.a.is_zero()) && (!d_counts || j.d.is_zero())
            });
            if all_revolute && lengths_zero && robot.task.offset.iter().all(Expr::is_zero) {
                r.errors.push(
                    Diagnostic::new(span, "zero-length task chain: the task point lies on the first arm axis, so the arm cannot move it")
                        .with_help("give the arm links their lengths (a, d) or the tool an `offset`"),
                );
            }
        }
    }
}
