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
