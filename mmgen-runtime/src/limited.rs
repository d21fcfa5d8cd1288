//! The limits of one control step: the model's limits turned into the constraints on the next
//! joint acceleration ([`crate::limits`]), and the law's acceleration brought within them by
//! the saturation in the null space ([`crate::sns`]).

use crate::Model;
use crate::combined::Law;
use crate::limits::{Active, Interval, Joint, LimitStatus, Limits, Side, braking_acceleration};
use crate::payload::{self, Payload};
use crate::sns::{Constraints, Scaled, Solution, solve};

/// The law's acceleration within `limits` at the state `model` moving with `qd`, the platform
/// commanded at `platform_velocity` (its joint coordinates), for a period `dt` (s, positive).
///
/// The platform's velocity limits bound its command (`q̇_pc + Δt q̈_p`, what its velocity
/// loop is asked for), the arm's its measured velocity. When the law's acceleration already
/// keeps every limit it is returned unchanged, bit for bit.
pub(crate) fn keep<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    limits: &Limits,
    model: &S,
    payload: Option<&Payload>,
    qd: &[f64; N],
    platform_velocity: &[f64],
    law: &Law<N, P, M, T>,
    dt: f64,
) -> ([f64; N], LimitStatus<N>)
where
    S: Model<N, P, M, T>,
{
    let torque: [f64; M] = core::array::from_fn(|r| S::TORQUE_LIMITS[P + r]);
    let any_torque = limits.torque && torque.iter().any(|t| *t < f64::INFINITY);
    // The arm rows of H and the torques at q̈ = 0 (3.8), for the torque rows and for the
    // braking of joints without an acceleration limit.
    let needs_rows = any_torque
        || (limits.position
            && (0..N).any(|i| {
                S::ACCELERATION_LIMITS[i] == f64::INFINITY
                    && (S::LOWER_LIMITS[i] > f64::NEG_INFINITY
                        || S::UPPER_LIMITS[i] < f64::INFINITY)
            }));
    let (mut rows, mut bias) = ([[0.0; N]; M], [0.0; M]);
    if needs_rows {
        let h = payload::mass_matrix(model, payload);
        rows = core::array::from_fn(|r| h[P + r]);
        bias = payload::arm_torque(model, payload, qd, &[0.0; N]);
    }
    let q = model.q();
    // The reserve: a fraction outside (0, 1] (or NaN) is taken as the default's.
    let fraction = if limits.braking > 0.0 && limits.braking <= 1.0 {
        limits.braking
    } else {
        Limits::ALL.braking
    };
    let joints: [Interval; N] = core::array::from_fn(|i| {
        let acceleration = S::ACCELERATION_LIMITS[i];
        let braking = |direction: f64| {
            fraction
                * if acceleration < f64::INFINITY {
                    acceleration
                } else if needs_rows {
                    braking_acceleration(&rows, &bias, &torque, i, direction)
                } else {
                    f64::INFINITY
                }
        };
        let joint = Joint {
            q: q[i],
            v: if i < P && i < platform_velocity.len() {
                platform_velocity[i]
            } else {
                qd[i]
            },
            lower: S::LOWER_LIMITS[i],
            upper: S::UPPER_LIMITS[i],
            velocity: S::VELOCITY_LIMITS[i],
            acceleration,
            braking_upper: braking(-1.0),
            braking_lower: braking(1.0),
        };
        crate::limits::joint_interval(&joint, limits, dt)
    });
    let constraints = Constraints {
        joints,
        rows,
        bias,
        torque: if any_torque {
            torque
        } else {
            [f64::INFINITY; M]
        },
    };
    if constraints.hold(&law.qdd) {
        return (law.qdd, LimitStatus::NONE);
    }
    // The task kept, the secondary scaled; else the task scaled, the secondary dropped; else
    // the task released, the law's acceleration scaled.
    let mut solution = None;
    let mut scaled = Scaled::Secondary;
    for mode in [Scaled::Secondary, Scaled::Task, Scaled::Released] {
        let secondary = if mode == Scaled::Released {
            &law.qdd
        } else {
            &law.secondary
        };
        solution = solve(&law.inv, &constraints, &law.u, secondary, mode);
        scaled = mode;
        if solution.is_some() {
            break;
        }
    }
    match solution {
        // The boxes to the last bit: the solution meets them to the tolerance of `sns`, so
        // the clamp moves it by rounding only; by more, and the status says so.
        Some(solution) => {
            let mut status = report::<N, M>(&solution, &constraints, scaled);
            let qdd = core::array::from_fn(|i| {
                let j = &constraints.joints[i];
                let x = solution.qdd[i].max(j.lower).min(j.upper);
                if (x - solution.qdd[i]).abs() > 1e-9 * (1.0 + x.abs()) {
                    status.clamped = true;
                }
                x
            });
            (qdd, status)
        }
        None => {
            // The last resort: every acceleration into its interval, the task dropped.
            let qdd = core::array::from_fn(|i| {
                law.qdd[i]
                    .max(constraints.joints[i].lower)
                    .min(constraints.joints[i].upper)
            });
            let mut status = LimitStatus::NONE;
            status.task_scale = 0.0;
            status.secondary_scale = 0.0;
            status.clamped = true;
            for i in 0..N {
                let j = &constraints.joints[i];
                let side = if law.qdd[i] > j.upper {
                    Side::Upper
                } else if law.qdd[i] < j.lower {
                    Side::Lower
                } else {
                    continue;
                };
                let by = match side {
                    Side::Lower => j.lower_by,
                    Side::Upper => j.upper_by,
                };
                status.joints[i] = by.map(|bound| Active { bound, side });
            }
            (qdd, status)
        }
    }
}

/// The status of an SNS solution: its held constraints and the one that limited its scale.
fn report<const N: usize, const M: usize>(
    solution: &Solution<N>,
    constraints: &Constraints<N, M>,
    scaled: Scaled,
) -> LimitStatus<N> {
    let mut status = LimitStatus::NONE;
    match scaled {
        Scaled::Secondary => status.secondary_scale = solution.scale,
        Scaled::Task => {
            status.task_scale = solution.scale;
            status.secondary_scale = 0.0;
        }
        Scaled::Released => {
            status.task_scale = 0.0;
            status.secondary_scale = 0.0;
            status.released = true;
        }
    }
    let held = &solution.held;
    let active = held.index[..held.count]
        .iter()
        .zip(&held.side)
        .map(|(c, s)| (*c, *s))
        .chain(solution.limiting);
    for (c, side) in active {
        if c < N {
            let j = &constraints.joints[c];
            let by = match side {
                Side::Lower => j.lower_by,
                Side::Upper => j.upper_by,
            };
            status.joints[c] = by.map(|bound| Active { bound, side });
        } else {
            // Torque row r is arm joint r, joint P + r of q: N − M = P.
            status.torques[c - N + (N - M)] = Some(side);
        }
    }
    status
}
