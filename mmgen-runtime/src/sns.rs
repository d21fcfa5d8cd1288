//! Saturation in the null space: the task kept while the null space allows, then scaled,
//! after F. Flacco, A. De Luca and O. Khatib, "Control of redundant robots under hard joint
//! constraints: saturation in the null space", IEEE T-RO 31(3), 2015, on the acceleration
//! level and with general linear constraints (the torque rows) beside the joint boxes.
//!
//! # The algorithm
//! The controller's law is `q̈ = q̈₀ + J#(u − J q̈₀)`: the secondary acceleration `q̈₀` (the
//! posture law, or the thesis's null-space term of (3.4)) corrected by the weighted inverse
//! (3.5) so that `J q̈ = u = ẍ_c − J̇ q̇` (3.2). That is the acceleration nearest `q̈₀` in
//! the weight's norm with the task met. With a set `S` of constraints held at a bound,
//! `A_S q̈ = b_S`, and the task scaled by `s`, the nearest one is
//!
//! ```text
//! q̈_S = q̈₀ + W⁻¹A_Sᵀ G⁻¹(b_S − A_S q̈₀),   G = A_S W⁻¹ A_Sᵀ,
//! X = W⁻¹ − W⁻¹A_Sᵀ G⁻¹ A_S W⁻¹            (the weighted projector onto A_S q̈ = 0, times W⁻¹),
//! q̈(s) = q̈_S + X Jᵀ(J X Jᵀ)⁻¹(s u − J q̈_S),
//! ```
//!
//! affine in `s` and in the secondary acceleration. With `S` empty it is the law itself; with
//! joint boxes only and `W = I` it is Flacco's `q̈_N + (J W_S)#(s u − J q̈_N)`.
//!
//! The task comes first, the secondary acceleration second: the loop below runs first with
//! the task kept (`s = 1`) and the secondary scaled by `σ = λ` (`q̈₀ = σ q̈*`), and only if
//! no held set keeps the task even without the secondary (σ = 0 infeasible), with the
//! secondary dropped and the task scaled, `s = λ`. Either way `q̈(λ) = base + λ·dir`.
//! Starting from `S = ∅`, `λ = 1`:
//!
//! 1. if every constraint outside `S` holds at `λ = 1`, that is the answer;
//! 2. otherwise the largest `λ ∈ [0, 1]` at which they all hold (if any) is a candidate, kept
//!    when it beats the best so far;
//! 3. the most critical constraint, the first to leave its bounds as `λ` grows (or one that
//!    no `λ ≤ 1` satisfies), joins `S` at the bound it leaves through, and the loop repeats;
//! 4. when `J X Jᵀ` loses rank (the null space is used up) or a constraint cannot be held
//!    independently of `S`, the best candidate is the answer.
//!
//! When not even `s = 0` can be held (a joint braking for its position limit faster than
//! the null space can follow with the task's acceleration held at zero), the task is
//! released: the same loop without the task's rows and without a scale, holding one broken
//! constraint after another at its bound, the acceleration the nearest to the law's own
//! `q̈₁` with them held (in the Euclidean norm: a broken joint box is clamped, the other
//! joints keep the law's accelerations; with torque rows a feasible point, not always the
//! nearest, since a held constraint is never released).
//! The thesis's uniform scaling of (4.4)–(4.6) is the case where `S` stays empty and the
//! whole command, rather than the task, is scaled.

// Matrix algorithms read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use crate::inverse::Inverse;
use crate::limits::{Interval, Side};
use crate::linalg::{add, cholesky, cholesky_solve, damped_inverse, dot, mat_vec, sub};

/// The constraints on the next joint acceleration: a box per joint, then a torque row per arm
/// joint, `τ_r = rows_r · q̈ + bias_r` within `±torque_r` (3.8).
pub(crate) struct Constraints<const N: usize, const M: usize> {
    pub(crate) joints: [Interval; N],
    pub(crate) rows: [[f64; N]; M],
    pub(crate) bias: [f64; M],
    pub(crate) torque: [f64; M],
}

impl<const N: usize, const M: usize> Constraints<N, M> {
    const COUNT: usize = N + M;

    fn value(&self, c: usize, qdd: &[f64; N]) -> f64 {
        if c < N {
            qdd[c]
        } else {
            dot(&self.rows[c - N], qdd)
        }
    }

    fn row(&self, c: usize) -> [f64; N] {
        if c < N {
            let mut e = [0.0; N];
            e[c] = 1.0;
            e
        } else {
            self.rows[c - N]
        }
    }

    /// The interval of constraint `c`'s value.
    fn bounds(&self, c: usize) -> (f64, f64) {
        if c < N {
            (self.joints[c].lower, self.joints[c].upper)
        } else {
            let r = c - N;
            (
                -self.torque[r] - self.bias[r],
                self.torque[r] - self.bias[r],
            )
        }
    }

    /// Whether `qdd` satisfies every constraint to the tolerance.
    pub(crate) fn hold(&self, qdd: &[f64; N]) -> bool {
        (0..Self::COUNT).all(|c| {
            let (lo, hi) = self.bounds(c);
            let v = self.value(c, qdd);
            v >= lo - tolerance(lo) && v <= hi + tolerance(hi)
        })
    }
}

/// The slack allowed on a bound: rounding, not a margin. Relative to the bound, 10⁻¹², at
/// least 10⁻¹² (a velocity bound `(v̄ − v)/Δt` is a thousand times the accelerations it
/// bounds, so a looser slack would let the last bits of a held joint move the task).
fn tolerance(bound: f64) -> f64 {
    1e-12 * bound.abs().max(1.0)
}

/// The constraints held at a bound: at most N (the stacked rows of `[J; A_S]`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Held<const N: usize> {
    pub(crate) index: [usize; N],
    pub(crate) side: [Side; N],
    pub(crate) count: usize,
}

impl<const N: usize> Held<N> {
    const EMPTY: Held<N> = Held {
        index: [0; N],
        side: [Side::Lower; N],
        count: 0,
    };

    fn contains(&self, c: usize) -> bool {
        self.index[..self.count].contains(&c)
    }
}

/// The SNS result: the acceleration, the scale `λ` and the constraints that set it: those
/// held, and the one that stopped the scale short of 1 (if it was).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Solution<const N: usize> {
    pub(crate) qdd: [f64; N],
    pub(crate) scale: f64,
    pub(crate) held: Held<N>,
    pub(crate) limiting: Option<(usize, Side)>,
}

/// What the scale `λ` of [`solve`] scales.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Scaled {
    /// The secondary acceleration (`σ = λ`), the task kept (`s = 1`).
    Secondary,
    /// The task (`s = λ`), the secondary dropped (`σ = 0`).
    Task,
    /// Neither: the task released (no `J q̈` rows at all), `q̈ = q̈₁ + K(b_S − A_S q̈₁)` with
    /// `K = A_Sᵀ(A_S A_Sᵀ)⁻¹`, the nearest to `secondary` (`q̈₁`, the law's acceleration) in
    /// the Euclidean norm with `S` held; nothing scaled. Constraints join `S` and never leave
    /// it, so with torque rows it keeps every constraint but is not always the nearest point
    /// that does.
    Released,
}

/// `q̈(λ) = base + λ·dir` for the held set, or `None` when it cannot be held with the task
/// (a held row dependent on the others, or `J X Jᵀ` singular where `J W⁻¹ Jᵀ` is not).
/// With `K = W⁻¹A_Sᵀ G⁻¹` and `Π v = v − X Jᵀ(J X Jᵀ)⁻¹ J v`:
/// `q̈ = Π(K b_S) + s X Jᵀ(J X Jᵀ)⁻¹ u + σ Π(q̈* − K A_S q̈*)`.
fn affine<const N: usize, const P: usize, const M: usize, const T: usize>(
    inv: &Inverse<N, P, M, T>,
    constraints: &Constraints<N, M>,
    held: &Held<N>,
    u: &[f64; T],
    secondary: &[f64; N],
    scaled: Scaled,
) -> Option<([f64; N], [f64; N])> {
    let k = held.count;
    let mut rows = [[0.0; N]; N];
    let mut w_inv_rows = [[0.0; N]; N];
    for a in 0..k {
        rows[a] = constraints.row(held.index[a]);
        // Released, the nearest in the plain Euclidean norm: a held joint box then moves that
        // joint alone (the clamp), where the weight's norm would move the others with it and
        // cost the task more (on the UR5's limits run, 183 mm of error against 42 mm).
        w_inv_rows[a] = if scaled == Scaled::Released {
            rows[a]
        } else {
            inv.w_inv(&rows[a])
        };
    }
    // G = A_S W⁻¹ A_Sᵀ, the unused block the identity.
    let mut gram = [[0.0; N]; N];
    for a in 0..N {
        for b in 0..N {
            gram[a][b] = if a < k && b < k {
                dot(&rows[a], &w_inv_rows[b])
            } else if a == b {
                1.0
            } else {
                0.0
            };
        }
    }
    let trace: f64 = (0..k).map(|a| gram[a][a]).sum();
    let l = cholesky(&gram, 0.0)?;
    if (0..k).any(|a| l[a][a] * l[a][a] <= 1e-12 * trace) {
        return None;
    }
    // K r = W⁻¹A_Sᵀ G⁻¹ r for an r of the held rows.
    let k_times = |r: &[f64; N]| -> [f64; N] {
        let y = cholesky_solve(&l, r);
        let mut out = [0.0; N];
        for a in 0..k {
            for i in 0..N {
                out[i] += w_inv_rows[a][i] * y[a];
            }
        }
        out
    };
    let mut targets = [0.0; N];
    let mut held_secondary = [0.0; N];
    for a in 0..k {
        let (lo, hi) = constraints.bounds(held.index[a]);
        targets[a] = match held.side[a] {
            Side::Lower => lo,
            Side::Upper => hi,
        };
        held_secondary[a] = dot(&rows[a], secondary);
    }
    if scaled == Scaled::Released {
        let nearest = add(secondary, &k_times(&sub(&targets, &held_secondary)));
        return Some((nearest, [0.0; N]));
    }
    // X Jᵀ, column by column, and J X Jᵀ.
    let mut x_jt = [[0.0; T]; N];
    for r in 0..T {
        let w = inv.w_inv(&inv.j[r]);
        let mut aw = [0.0; N];
        for a in 0..k {
            aw[a] = dot(&rows[a], &w);
        }
        let column = sub(&w, &k_times(&aw));
        for i in 0..N {
            x_jt[i][r] = column[i];
        }
    }
    let mut a_j = [[0.0; T]; T];
    for r in 0..T {
        for c in 0..T {
            a_j[r][c] = (0..N).map(|i| inv.j[r][i] * x_jt[i][c]).sum();
        }
    }
    let (a_inv, singular) = damped_inverse(&a_j, inv.singular_threshold);
    // The null space used up: J X Jᵀ singular where J W⁻¹ Jᵀ is not, or, when that was damped
    // already, J X Jᵀ vanishing against it (the damping would otherwise amplify rounding).
    let trace = |m: &[[f64; T]; T]| (0..T).map(|r| m[r][r]).sum::<f64>();
    if k > 0 && ((singular && !inv.status.singular) || trace(&a_j) <= 1e-9 * inv.a_trace) {
        return None;
    }
    let gain = |v: &[f64; T]| mat_vec(&x_jt, &mat_vec(&a_inv, v));
    let project = |v: &[f64; N]| sub(v, &gain(&mat_vec(&inv.j, v)));
    let zero = project(&k_times(&targets));
    let task = gain(u);
    let second = project(&sub(secondary, &k_times(&held_secondary)));
    Some(match scaled {
        Scaled::Secondary => (add(&zero, &task), second),
        Scaled::Task | Scaled::Released => (zero, task),
    })
}

/// The SNS loop of the module's doc; `None` when no held set and scale satisfies every
/// constraint (they conflict at this state).
pub(crate) fn solve<const N: usize, const P: usize, const M: usize, const T: usize>(
    inv: &Inverse<N, P, M, T>,
    constraints: &Constraints<N, M>,
    u: &[f64; T],
    secondary: &[f64; N],
    scaled: Scaled,
) -> Option<Solution<N>> {
    let mut held = Held::EMPTY;
    let mut best: Option<Solution<N>> = None;
    for _ in 0..=N {
        let Some((base, dir)) = affine(inv, constraints, &held, u, secondary, scaled) else {
            break;
        };
        // The scales at which every free constraint holds, and the first to leave.
        let (mut s_lo, mut s_hi) = (0.0_f64, 1.0_f64);
        let mut critical: Option<(usize, f64, Side)> = None;
        for c in 0..Constraints::<N, M>::COUNT {
            if held.contains(c) {
                continue;
            }
            let (lo, hi) = constraints.bounds(c);
            if lo == f64::NEG_INFINITY && hi == f64::INFINITY {
                continue;
            }
            let (b, d) = (constraints.value(c, &base), constraints.value(c, &dir));
            // Satisfied at λ = 1 to the rounding slack: then it needs no holding.
            let at_one = b + d;
            let holds = at_one >= lo - tolerance(lo) && at_one <= hi + tolerance(hi);
            // The scales [enter, exit] at which it holds exactly, and the side it leaves by
            // as λ grows.
            let (enter, exit, towards) = if d > 0.0 {
                ((lo - b) / d, (hi - b) / d, Side::Upper)
            } else if d < 0.0 {
                ((hi - b) / d, (lo - b) / d, Side::Lower)
            } else if holds {
                continue;
            } else {
                (f64::INFINITY, f64::NEG_INFINITY, Side::Lower)
            };
            let (enter, exit) = if holds {
                (enter.min(1.0), exit.max(1.0))
            } else {
                (enter, exit)
            };
            s_lo = s_lo.max(enter);
            s_hi = s_hi.min(exit);
            // It needs holding when λ = 1 breaks it: through the side it leaves by as λ
            // grows (exit < 1, the more critical the sooner), or, when no λ ≤ 1 reaches it,
            // through the side it is broken on (first of all).
            let (key, side) = if holds {
                continue;
            } else if exit < 1.0 && enter <= exit {
                (exit, towards)
            } else {
                let broken = if at_one < lo {
                    Side::Lower
                } else {
                    Side::Upper
                };
                (f64::NEG_INFINITY, broken)
            };
            if critical.is_none_or(|(_, e, _)| key < e) {
                critical = Some((c, key, side));
            }
        }
        let Some((c, _, side)) = critical else {
            return Some(Solution {
                qdd: add(&base, &dir),
                scale: 1.0,
                held,
                limiting: None,
            });
        };
        if s_lo <= s_hi && best.is_none_or(|b| s_hi > b.scale) {
            let mut qdd = dir;
            for i in 0..N {
                qdd[i] = base[i] + s_hi * dir[i];
            }
            best = Some(Solution {
                qdd,
                scale: s_hi,
                held,
                limiting: Some((c, side)),
            });
        }
        if held.count == N {
            break;
        }
        held.index[held.count] = c;
        held.side[held.count] = side;
        held.count += 1;
    }
    best
}

#[cfg(test)]
mod tests {
    //! The loop on the cart with its 2R arm ([`crate::testing::CartArm`]): one redundant DoF,
    //! random states, boxes and torque bounds, checked against the constraints themselves.
    use super::*;
    use crate::Model;
    use crate::limits::Interval;
    use crate::testing::{CartArm, Rng, config};

    fn random_constraints(rng: &mut Rng, model: &CartArm, qd: &[f64; 3]) -> Constraints<3, 2> {
        let joints = core::array::from_fn(|_| {
            let (a, b) = (rng.uniform(-3.0, 1.0), rng.uniform(-1.0, 3.0));
            Interval {
                lower: a.min(b),
                upper: a.max(b),
                lower_by: None,
                upper_by: None,
            }
        });
        let h = model.mass_matrix();
        Constraints {
            joints,
            rows: [h[1], h[2]],
            bias: model.arm_torque(qd, &[0.0; 3]),
            torque: rng.array(5.0, 40.0),
        }
    }

    /// A random regular state of the cart (elbow bent), its inverse, random constraints and a
    /// random task acceleration.
    fn random_case(
        rng: &mut Rng,
        config: &crate::Config<3, 2>,
    ) -> (Inverse<3, 1, 2, 2>, Constraints<3, 2>, [f64; 2]) {
        let q = [
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.5, 1.5),
            rng.uniform(0.4, 2.6),
        ];
        let qd: [f64; 3] = rng.array(-1.0, 1.0);
        let model = CartArm::new(&q);
        let inv = Inverse::new(config, &model, &qd);
        let constraints = random_constraints(rng, &model, &qd);
        (inv, constraints, rng.array(-5.0, 5.0))
    }

    #[test]
    fn solutions_keep_every_constraint_and_scale_only_the_task() {
        let mut rng = Rng::new(31);
        let config = config();
        let (mut kept, mut scaled, mut none) = (0, 0, 0);
        for _ in 0..3000 {
            let (inv, constraints, u) = random_case(&mut rng, &config);
            let secondary: [f64; 3] = rng.array(-2.0, 2.0);
            for scaled_what in [Scaled::Secondary, Scaled::Task, Scaled::Released] {
                let Some(s) = solve(&inv, &constraints, &u, &secondary, scaled_what) else {
                    none += 1;
                    continue;
                };
                assert!((0.0..=1.0).contains(&s.scale));
                assert!(constraints.hold(&s.qdd), "{s:?}");
                // The task: J q̈ = u when it is kept, s·u when it is scaled; released, none.
                let task_scale = match scaled_what {
                    Scaled::Secondary => 1.0,
                    Scaled::Task => s.scale,
                    Scaled::Released => continue,
                };
                for r in 0..2 {
                    let got = dot(&inv.j[r], &s.qdd);
                    assert!(
                        (got - task_scale * u[r]).abs() < 1e-9 * (1.0 + u[r].abs()),
                        "{got} vs {}",
                        task_scale * u[r]
                    );
                }
                // Held constraints sit on their bounds.
                for a in 0..s.held.count {
                    let c = s.held.index[a];
                    let (lo, hi) = constraints.bounds(c);
                    let v = constraints.value(c, &s.qdd);
                    let bound = if s.held.side[a] == Side::Lower {
                        lo
                    } else {
                        hi
                    };
                    assert!((v - bound).abs() < 1e-9 * (1.0 + bound.abs()));
                }
                if scaled_what == Scaled::Task {
                    if s.scale < 1.0 {
                        scaled += 1;
                    } else {
                        kept += 1;
                    }
                }
            }
        }
        // Every branch ran.
        assert!(
            kept > 100 && scaled > 100 && none > 100,
            "{kept} {scaled} {none}"
        );
    }

    /// The largest task scale any acceleration allows, found independently: on the cart the
    /// accelerations of scale `s` are the line `s p + z n` (`p` any solution of `J p = u`,
    /// `n = j₀ × j₁`), each constraint an interval of `z`; a grid and bisection on `s` for the
    /// largest with a common point (`None`: none on the grid).
    fn largest_scale(j: &[[f64; 3]; 2], u: &[f64; 2], c: &Constraints<3, 2>) -> Option<f64> {
        let n = [
            j[0][1] * j[1][2] - j[0][2] * j[1][1],
            j[0][2] * j[1][0] - j[0][0] * j[1][2],
            j[0][0] * j[1][1] - j[0][1] * j[1][0],
        ];
        // p = Jᵀ(J Jᵀ)⁻¹ u.
        let g = [
            [dot(&j[0], &j[0]), dot(&j[0], &j[1])],
            [dot(&j[1], &j[0]), dot(&j[1], &j[1])],
        ];
        let det = g[0][0] * g[1][1] - g[0][1] * g[1][0];
        let y = [
            (g[1][1] * u[0] - g[0][1] * u[1]) / det,
            (g[0][0] * u[1] - g[1][0] * u[0]) / det,
        ];
        let p: [f64; 3] = core::array::from_fn(|i| j[0][i] * y[0] + j[1][i] * y[1]);
        let feasible = |s: f64| {
            let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
            for k in 0..Constraints::<3, 2>::COUNT {
                let (a, b) = c.bounds(k);
                let (v, w) = (s * c.value(k, &p), c.value(k, &n));
                if w.abs() < 1e-12 {
                    if v < a - 1e-9 || v > b + 1e-9 {
                        return false;
                    }
                } else {
                    let (z1, z2) = ((a - v) / w, (b - v) / w);
                    lo = lo.max(z1.min(z2));
                    hi = hi.min(z1.max(z2));
                }
            }
            lo <= hi + 1e-12
        };
        // The feasible scales are an interval (the projection of a convex set), which need
        // not hold 0: its largest point from a grid, then bisection above it.
        if feasible(1.0) {
            return Some(1.0);
        }
        let grid = (0..=2000).rev().map(|k| f64::from(k) / 2000.0);
        let mut a = grid.clone().find(|s| feasible(*s))?;
        let mut b = (a + 1.0 / 2000.0).min(1.0);
        for _ in 0..60 {
            let m = 0.5 * (a + b);
            if feasible(m) { a = m } else { b = m }
        }
        Some(a)
    }

    #[test]
    fn the_task_scale_is_never_beyond_the_largest_possible_and_mostly_reaches_it() {
        let mut rng = Rng::new(33);
        let config = config();
        let (mut reached, mut total) = (0, 0);
        let mut short = 0.0;
        for _ in 0..3000 {
            let (inv, constraints, u) = random_case(&mut rng, &config);
            let best = largest_scale(&inv.j, &u, &constraints);
            let found = solve(&inv, &constraints, &u, &[0.0; 3], Scaled::Task);
            // Feasible scales narrower than the grid's step are skipped: the solution itself
            // is checked against the constraints in the test above.
            if let (Some(s), Some(b)) = (found, best) {
                assert!(s.scale <= b + 1e-6, "{} beyond the largest {b}", s.scale);
                total += 1;
                reached += usize::from(s.scale >= b - 1e-6);
                short += b - s.scale;
            }
        }
        // SNS is a greedy choice of what to hold, not an optimisation (Flacco et al. give an
        // optimal variant): it need not reach the largest scale. On these random boxes (many
        // not holding 0) it reaches it in 76 % of the cases (88 % when every box holds 0), and
        // falls short by 0.029 on average.
        let mean_short = short / f64::from(u32::try_from(total).unwrap_or(u32::MAX));
        assert!(
            total > 1000 && reached * 100 >= total * 70 && mean_short < 0.05,
            "{reached} of {total}, mean shortfall {mean_short}"
        );
    }

    #[test]
    fn with_no_constraint_binding_the_law_is_returned() {
        // Wide boxes, no torque bounds: the loop's first pass is q̈₀ + J#(u − J q̈₀).
        let mut rng = Rng::new(32);
        let config = config();
        for _ in 0..200 {
            let q = [0.1, rng.uniform(-1.0, 1.0), rng.uniform(0.5, 2.5)];
            let model = CartArm::new(&q);
            let inv = Inverse::new(&config, &model, &[0.0; 3]);
            let constraints = Constraints {
                joints: [Interval::FREE; 3],
                rows: [[0.0; 3]; 2],
                bias: [0.0; 2],
                torque: [f64::INFINITY; 2],
            };
            let u: [f64; 2] = rng.array(-5.0, 5.0);
            let secondary: [f64; 3] = rng.array(-2.0, 2.0);
            let s = solve(&inv, &constraints, &u, &secondary, Scaled::Secondary).unwrap();
            let law = add(
                &secondary,
                &inv.pinv(&sub(&u, &mat_vec(&inv.j, &secondary))),
            );
            assert_eq!(s.scale, 1.0);
            assert_eq!(s.held.count, 0);
            for i in 0..3 {
                assert!((s.qdd[i] - law[i]).abs() < 1e-10 * (1.0 + law[i].abs()));
            }
        }
    }
}
