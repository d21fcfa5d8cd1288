//! Saturation compensation through the null space (4.4)–(4.10): a joint that would exceed its
//! velocity or acceleration limit is held at it by a null-space motion that leaves the task
//! unchanged; when the null space runs out, every joint is scaled down uniformly.

// Matrix algorithms read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use crate::linalg::{add, cholesky, cholesky_solve, mat_vec};

/// How a saturation compensation ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Saturation {
    /// Joints held at a limit by null-space compensation.
    pub compensated: usize,
    /// `S N` lost rank and every joint was scaled down uniformly instead (the task is then
    /// slowed, not kept).
    pub scaled: bool,
}

/// Keeps `v` within `[lower, upper]` per joint through the null space, (4.4)–(4.6):
/// `v_comp = −(SN)ᵀ[(SN)(SN)ᵀ]⁻¹ S v_over`, `v ← v + N v_comp`, repeated when another joint
/// saturates; when `S N` loses rank, uniform scaling. The task part `J v` is unchanged by the
/// compensation since `J N = 0`. Works for velocities (4.6) and, with the limits of
/// (4.9)–(4.10), accelerations (4.8); a jammed joint has both limits 0.
#[must_use]
pub fn saturate<const N: usize>(
    v: &[f64; N],
    null: &[[f64; N]; N],
    lower: &[f64; N],
    upper: &[f64; N],
) -> ([f64; N], Saturation) {
    let tolerance = 1e-12;
    let mut out = *v;
    let mut selected = [false; N];
    // The limit each selected joint is held at, decided once when it first saturates.
    let mut held = [0.0; N];
    for _ in 0..N {
        let mut changed = false;
        for i in 0..N {
            if !selected[i] && (out[i] > upper[i] + tolerance || out[i] < lower[i] - tolerance) {
                selected[i] = true;
                held[i] = if out[i] > upper[i] {
                    upper[i]
                } else {
                    lower[i]
                };
                changed = true;
            }
        }
        if !changed {
            return (
                out,
                Saturation {
                    compensated: selected.iter().filter(|s| **s).count(),
                    scaled: false,
                },
            );
        }
        // Excess of every selected joint over its limit (4.5); the target is the limit it broke
        // (or is held at).
        let rows: [usize; N] = {
            let mut rows = [0; N];
            let mut k = 0;
            for i in 0..N {
                if selected[i] {
                    rows[k] = i;
                    k += 1;
                }
            }
            rows
        };
        let k = selected.iter().filter(|s| **s).count();
        // Each pass solves from the original v with the enlarged set, so that every selected
        // joint lands exactly on its limit: S(v + N v_comp) = S v − S v_over = the limits.
        let mut over = [0.0; N];
        for (r, &i) in rows.iter().take(k).enumerate() {
            over[r] = v[i] - held[i];
        }
        // G = (SN)(SN)ᵀ on the first k rows: G_ab = Σ_c N[i_a][c] N[i_b][c].
        let mut gram = [[0.0; N]; N];
        for a in 0..k {
            for b in 0..k {
                gram[a][b] = (0..N).map(|c| null[rows[a]][c] * null[rows[b]][c]).sum();
            }
        }
        // Pad the unused block with the identity so that the factorisation sees a k×k system.
        for a in k..N {
            gram[a][a] = 1.0;
        }
        let trace: f64 = (0..k).map(|a| gram[a][a]).sum();
        let factor = cholesky(&gram, 0.0)
            .filter(|l| (0..k).all(|a| l[a][a] * l[a][a] > 1e-12 * trace.max(1e-300)));
        let Some(l) = factor else {
            return (
                scale_into(v, lower, upper),
                Saturation {
                    compensated: 0,
                    scaled: true,
                },
            );
        };
        // y = G⁻¹ S v_over; v_comp = −(SN)ᵀ y; v ← v_base + N v_comp.
        let y = cholesky_solve(&l, &over);
        let mut comp = [0.0; N];
        for c in 0..N {
            comp[c] = -(0..k).map(|a| null[rows[a]][c] * y[a]).sum::<f64>();
        }
        let correction = mat_vec(null, &comp);
        out = add(v, &correction);
    }
    (
        scale_into(v, lower, upper),
        Saturation {
            compensated: 0,
            scaled: true,
        },
    )
}

/// Uniform scaling of `v` into the box (limits straddling zero), or zero if impossible.
fn scale_into<const N: usize>(v: &[f64; N], lower: &[f64; N], upper: &[f64; N]) -> [f64; N] {
    let mut s: f64 = 1.0;
    for i in 0..N {
        if v[i] > upper[i] {
            s = s.min(if v[i] > 0.0 {
                (upper[i] / v[i]).max(0.0)
            } else {
                0.0
            });
        } else if v[i] < lower[i] {
            s = s.min(if v[i] < 0.0 {
                (lower[i] / v[i]).max(0.0)
            } else {
                0.0
            });
        }
    }
    let mut out = *v;
    for o in &mut out {
        *o *= s;
    }
    out
}

/// The acceleration limits of (4.9)–(4.10): a joint at (or beyond) its velocity limit may not
/// accelerate further in that direction.
#[must_use]
pub fn acceleration_limits<const N: usize>(
    qd: &[f64; N],
    velocity_lower: &[f64; N],
    velocity_upper: &[f64; N],
    acceleration_lower: &[f64; N],
    acceleration_upper: &[f64; N],
) -> ([f64; N], [f64; N]) {
    let (mut lower, mut upper) = (*acceleration_lower, *acceleration_upper);
    for i in 0..N {
        if qd[i] >= velocity_upper[i] {
            upper[i] = 0.0;
        }
        if qd[i] <= velocity_lower[i] {
            lower[i] = 0.0;
        }
    }
    (lower, upper)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{CartArm, Rng};
    use crate::{Config, Model, WeightLaw, Weighting, inverse_terms};

    #[test]
    fn saturated_joints_are_held_at_their_limits_and_the_task_is_kept() {
        // The cart with its 2R arm: one redundant DoF. A velocity that breaks one joint's limit
        // is brought back to it through N, and J v does not change (J N = 0).
        let config = Config {
            kp: [0.0; 2],
            kd: [0.0; 2],
            kn: [0.0; 3],
            weight: WeightLaw {
                a: 0.0,
                b: 1.0,
                c: 0.0,
            },
            weighting: Weighting::Thesis,
            singular_threshold: 1e-4,
            impedance: None,
            posture: crate::Posture::OFF,
            heading: crate::Heading::OFF,
            hold: crate::Hold::DEFAULT,
            limits: crate::Limits::OFF,
            payload: None,
        };
        let mut rng = Rng::new(21);
        let (mut compensated, mut scaled) = (0, 0);
        for _ in 0..300 {
            let q = [
                rng.uniform(-1.0, 1.0),
                rng.uniform(-1.5, 1.5),
                rng.uniform(0.4, 2.6),
            ];
            let model = CartArm::new(&q);
            let null = inverse_terms(&config, &model, &[0.0; 3]).null;
            let v: [f64; 3] = rng.array(-1.0, 1.0);
            let (lower, upper) = ([-0.5; 3], [0.5; 3]);
            let (out, how) = saturate(&v, &null, &lower, &upper);
            for i in 0..3 {
                assert!(
                    out[i] <= upper[i] + 1e-9 && out[i] >= lower[i] - 1e-9,
                    "{out:?}"
                );
            }
            let j = model.jacobian();
            if how.scaled {
                scaled += 1;
                // Uniform scaling keeps the direction: out = s v.
                let s = out[0] / v[0];
                assert!((0..3).all(|i| (out[i] - s * v[i]).abs() < 1e-12));
            } else {
                compensated += usize::from(how.compensated > 0);
                // A joint that broke its limit is held exactly on it (4.5): S(v + N v_comp) is
                // the limit.
                for i in 0..3 {
                    let broken = if v[i] > upper[i] {
                        Some(upper[i])
                    } else if v[i] < lower[i] {
                        Some(lower[i])
                    } else {
                        None
                    };
                    if let Some(limit) = broken {
                        assert!(
                            (out[i] - limit).abs() < 1e-9,
                            "joint {i}: {} not on {limit}",
                            out[i]
                        );
                    }
                }
                for r in 0..2 {
                    let (a, b): (f64, f64) = (
                        (0..3).map(|k| j[r][k] * v[k]).sum(),
                        (0..3).map(|k| j[r][k] * out[k]).sum(),
                    );
                    assert!((a - b).abs() < 1e-9, "task velocity changed: {a} → {b}");
                }
            }
        }
        // Both branches were exercised.
        assert!(
            compensated > 20 && scaled > 20,
            "{compensated} compensated, {scaled} scaled"
        );
    }

    #[test]
    fn acceleration_limits_close_the_direction_of_a_reached_velocity_limit() {
        let (lower, upper) = acceleration_limits(
            &[1.0, -1.0, 0.2],
            &[-1.0; 3],
            &[1.0; 3],
            &[-3.0; 3],
            &[3.0; 3],
        );
        assert_eq!((lower, upper), ([-3.0, 0.0, -3.0], [0.0, 3.0, 3.0]));
    }
}
