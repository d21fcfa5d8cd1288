//! The joint limits the combined controller keeps, as bounds on the next period's joint
//! accelerations: position (kept viable in discrete time), velocity and acceleration per
//! joint, after A. Del Prete, "Joint position and velocity bounds in discrete-time
//! acceleration/torque control of robot manipulators", IEEE RA-L 3(1), 2018.
//!
//! # The discrete step
//! The controller's acceleration `a` is held over the period `Δt` (zero-order hold), so from
//! position `q` and velocity `v` the next sample is exactly
//!
//! ```text
//! q⁺ = q + Δt v + ½ Δt² a,        v⁺ = v + Δt a.
//! ```
//!
//! Each limit becomes an interval of `a` (upper limits shown; lower ones mirror them):
//!
//! | limit | bound on `a` |
//! |---|---|
//! | acceleration `ā` | `a ≤ ā` |
//! | velocity `v̄` | `a ≤ (v̄ − v)/Δt` |
//! | position `q̄`, this sample | `a ≤ 2(q̄ − q − Δt v)/Δt²` |
//! | position `q̄`, every later one (viability) | `a ≤ −v/Δt − A/2 + ½√(A² − 4Av/Δt + 8A(q̄ − q)/Δt²)` |
//!
//! The last is the discrete-time viability of the position limit: after the step the joint
//! must still be able to stop before `q̄` braking at `A`, `(v⁺)² ≤ 2A(q̄ − q⁺)` when `v⁺ ≥ 0`.
//! Substituting the step makes it a quadratic in `a`; the bound is its upper root (below its
//! lower root `v⁺` is negative and only the sample's own position bound applies, which the
//! table keeps). The set is invariant under the discrete step: from a state with
//! `v² ≤ 2A(q̄ − q)`, braking at exactly `−A` gives `(v⁺)² − 2A(q̄ − q⁺) = v² − 2A(q̄ − q)`, so
//! `a = −A` always satisfies the bound, and a joint that is viable now stays viable with an
//! acceleration in `[−A, A]`, sample after sample. Between samples the held acceleration `a`
//! draws a parabola whose top can lie up to `|a| Δt²/8` past both samples (5 µrad at
//! 10 rad/s² and 500 Hz); the guarantee is the samples'.
//!
//! `A` is [`Limits::braking`] (0.9) times the joint's acceleration limit when the model gives
//! one, and otherwise times what the torque limits allow it alone at this state,
//! [`braking_acceleration`]; without either the joint can stop at once and only the sample's
//! position bound applies. The fraction is the reserve for what the discrete model does not
//! see: a real arm under held torques accelerates a little differently within a period than
//! at its start, and a state pushed just outside the viable set is brought back by braking
//! harder than `A`, up to the limit itself. Braking at exactly the limit (`braking = 1`)
//! leaves no reserve: in `tests/limits.rs` the Panda's joint 1, braking from 1.7 rad/s on the
//! full dynamics with its velocity 2·10⁻⁴ rad/s above the discrete prediction per period,
//! passed its limit by 1 mrad; with 0.9 it stays inside.
//!
//! # When the bounds conflict
//! A state outside the viable set (a joint started at its limit moving towards it, or faster
//! than its velocity limit) can leave no acceleration that satisfies everything. The bounds
//! are then applied in order of priority, each only as far as the earlier ones allow:
//! acceleration, velocity, position. A joint too fast for its position limit thus brakes at
//! its acceleration limit, and the overshoot is the least the limit allows. A joint measured
//! past a limit (after such an overshoot, or as a real plant leaves it by micro-radians) is
//! returned onto it by the next sample: the sample's bound `2(q̄ − q − Δt v)/Δt²` asks for
//! exactly that, and it ranks below the acceleration limit, so a return the limit does not
//! allow takes longer. (Keeping such a joint only from going further, or pulling it back
//! gently, was tried and measured worse: on the simulated UR5 with its platform's delay, a
//! disturbance then ratchets the joint out, 0.6 mrad past its limit against 16 µrad.)

/// Which of the model's limits [`Combined::step`](crate::Combined::step) keeps: each kind
/// on or off. [`Limits::ALL`] in every emitted `CONFIG`; [`Limits::OFF`] reproduces the
/// thesis's controller, which knows none (the chapter-5 simulation runs so).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default))]
pub struct Limits {
    /// [`Model::LOWER_LIMITS`](crate::Model::LOWER_LIMITS) and
    /// [`UPPER_LIMITS`](crate::Model::UPPER_LIMITS), kept viable (the module's table).
    pub position: bool,
    /// [`Model::VELOCITY_LIMITS`](crate::Model::VELOCITY_LIMITS).
    pub velocity: bool,
    /// [`Model::ACCELERATION_LIMITS`](crate::Model::ACCELERATION_LIMITS). They bound the
    /// commanded acceleration, feedback against a disturbance included: an arm whose
    /// acceleration limits are its trajectory generator's (Franka's published ones) cannot
    /// push back harder than them (in the simulation the Panda, keeping them, yields to 20 N at
    /// its flange; without them, it holds within 15 mm). Turn them off to leave the bound to
    /// the torque limits; the position limits' braking still counts on them.
    pub acceleration: bool,
    /// [`Model::TORQUE_LIMITS`](crate::Model::TORQUE_LIMITS) of the arm joints, as linear
    /// bounds on the joint accelerations through the model's arm rows (3.8).
    pub torque: bool,
    /// The fraction of a joint's acceleration (or torque-given) limit that the viability of
    /// its position limits counts on for braking, in (0, 1]: the rest is the reserve (the
    /// module's doc). 0.9 in [`Limits::ALL`]; a value outside (0, 1], or NaN, is taken as
    /// 0.9.
    pub braking: f64,
}

impl Limits {
    /// Every limit kept.
    pub const ALL: Limits = Limits {
        position: true,
        velocity: true,
        acceleration: true,
        torque: true,
        braking: 0.9,
    };

    /// None kept: the thesis's controller.
    pub const OFF: Limits = Limits {
        position: false,
        velocity: false,
        acceleration: false,
        torque: false,
        braking: 0.9,
    };

    /// Whether any limit is kept.
    #[must_use]
    pub const fn any(&self) -> bool {
        self.position || self.velocity || self.acceleration || self.torque
    }
}

impl Default for Limits {
    /// [`Limits::ALL`]: a configuration file that says nothing keeps every limit.
    fn default() -> Self {
        Limits::ALL
    }
}

/// Which end of a limit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The lower limit (or −limit of a magnitude).
    Lower,
    /// The upper limit.
    Upper,
}

/// Which limit set a joint's acceleration bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bound {
    /// The position limit: this sample's, or the viability of the later ones.
    Position,
    /// The velocity limit.
    Velocity,
    /// The acceleration limit.
    Acceleration,
}

/// A limit that held a joint this step: its acceleration was set to the bound `bound` gave
/// on side `side`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Active {
    /// The limit that set the bound.
    pub bound: Bound,
    /// Its side.
    pub side: Side,
}

/// What the limits did in one step ([`Status::limits`](crate::Status::limits)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LimitStatus<const N: usize> {
    /// The task's scale `s` of the saturation in the null space: 1 when the task was kept,
    /// less when it had to be slowed to keep the limits (its commanded acceleration `u` of
    /// (3.2) scaled by `s`), 0 when nothing of it could be kept.
    pub task_scale: f64,
    /// Per joint, the limit its acceleration was held at this step, if any: held through the
    /// null space, or the one that stopped the scale (the task's or the secondary's) short of 1.
    pub joints: [Option<Active>; N],
    /// Per joint, the torque limit held, if any (for the arm joints; the platform's entries
    /// are always `None`).
    pub torques: [Option<Side>; N],
    /// The scale σ of the secondary acceleration (the posture law's, or the null-space
    /// reference's of (3.4)): it gives way before the task, so σ < 1 with `task_scale` 1,
    /// and σ = 0 whenever the task is scaled.
    pub secondary_scale: f64,
    /// Not even the task's acceleration held at zero fits the limits (a joint braking for its
    /// position limit faster than the null space can follow): the task was released for
    /// this step, the acceleration the nearest to the law's that keeps every limit
    /// (`task_scale` 0; the task's error then grows until the braking is over).
    pub released: bool,
    /// The limits conflict at this state (say the torque limits cannot hold the arm's
    /// weight while it brakes for a position limit): the last resort, each joint's
    /// acceleration clamped into its interval and each torque to its limit, the task dropped
    /// (`task_scale` 0). The commanded acceleration and the torques then disagree.
    pub clamped: bool,
}

impl<const N: usize> LimitStatus<N> {
    /// No limit was active: the task kept in full.
    pub const NONE: LimitStatus<N> = LimitStatus {
        task_scale: 1.0,
        joints: [None; N],
        torques: [None; N],
        secondary_scale: 1.0,
        released: false,
        clamped: false,
    };

    /// Whether any limit was active.
    #[must_use]
    pub fn any(&self) -> bool {
        self.task_scale < 1.0
            || self.secondary_scale < 1.0
            || self.released
            || self.clamped
            || self.joints.iter().any(Option::is_some)
            || self.torques.iter().any(Option::is_some)
    }
}

/// One joint's acceleration interval for the next period and what set each end (`None`:
/// unbounded there).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    /// The lowest acceleration allowed.
    pub lower: f64,
    /// The highest acceleration allowed.
    pub upper: f64,
    /// The limit that set `lower`.
    pub lower_by: Option<Bound>,
    /// The limit that set `upper`.
    pub upper_by: Option<Bound>,
}

impl Interval {
    /// No bound at all.
    pub const FREE: Interval = Interval {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        lower_by: None,
        upper_by: None,
    };

    /// Narrows the interval to `[lower, upper]` as far as it stays non-empty: each end moves
    /// at most onto the other, so earlier (higher-priority) bounds win a conflict.
    fn narrow(&mut self, lower: f64, upper: f64, by: Bound) {
        if upper < self.upper {
            self.upper = upper.max(self.lower);
            self.upper_by = Some(by);
        }
        if lower > self.lower {
            self.lower = lower.min(self.upper);
            self.lower_by = Some(by);
        }
    }
}

/// One joint's limits and state for [`joint_interval`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// Position, rad or m.
    pub q: f64,
    /// Velocity, rad/s or m/s.
    pub v: f64,
    /// Position limits (±∞: none).
    pub lower: f64,
    /// Upper position limit.
    pub upper: f64,
    /// Speed limit, a magnitude (∞: none).
    pub velocity: f64,
    /// Acceleration limit, a magnitude (∞: none).
    pub acceleration: f64,
    /// The braking acceleration `A` before the upper position limit (a deceleration, ≥ 0),
    /// the reserve already taken off (∞: stops at once).
    pub braking_upper: f64,
    /// The same before the lower position limit.
    pub braking_lower: f64,
}

/// The acceleration interval that keeps one joint within the kinds of `limits` for the period
/// `dt` (s) and, for the position limits, every period after (the module's table).
#[must_use]
pub fn joint_interval(joint: &Joint, limits: &Limits, dt: f64) -> Interval {
    let mut out = Interval::FREE;
    let Joint { q, v, .. } = *joint;
    if limits.acceleration && joint.acceleration < f64::INFINITY {
        out.narrow(-joint.acceleration, joint.acceleration, Bound::Acceleration);
    }
    if limits.velocity && joint.velocity < f64::INFINITY {
        out.narrow(
            (-joint.velocity - v) / dt,
            (joint.velocity - v) / dt,
            Bound::Velocity,
        );
    }
    if limits.position {
        let upper = if joint.upper < f64::INFINITY {
            let sample = 2.0 * (joint.upper - q - dt * v) / (dt * dt);
            sample.min(viable(joint.upper - q, v, joint.braking_upper, dt))
        } else {
            f64::INFINITY
        };
        let lower = if joint.lower > f64::NEG_INFINITY {
            let sample = 2.0 * (joint.lower - q - dt * v) / (dt * dt);
            sample.max(-viable(q - joint.lower, -v, joint.braking_lower, dt))
        } else {
            f64::NEG_INFINITY
        };
        out.narrow(lower, upper, Bound::Position);
    }
    out
}

/// The highest acceleration after which a joint `room` short of its limit, approaching it at
/// `v`, can still stop before it braking at `braking`: either it still approaches (`v⁺ ≥ 0`)
/// and stays within the stopping distance, below the upper root of
/// `(v + Δt a)² = 2A(room − Δt v − ½Δt² a)`, or it no longer does (`v⁺ ≤ 0`, `a ≤ −v/Δt`),
/// which needs no stopping distance; the larger of the two (the sample's own position bound
/// applies besides, in the caller). Without a real root (a joint too fast to stop, or already
/// past the limit) only the second remains.
fn viable(room: f64, v: f64, braking: f64, dt: f64) -> f64 {
    let a = braking;
    if a >= f64::INFINITY || a.is_nan() {
        return f64::INFINITY;
    }
    let turned = -v / dt;
    let radicand = a * a - 4.0 * a * v / dt + 8.0 * a * room / (dt * dt);
    if radicand < 0.0 {
        return turned;
    }
    (-v / dt - 0.5 * a + 0.5 * crate::math::sqrt(radicand)).max(turned)
}

/// The braking acceleration joint `i` has from the torque limits alone at one state, towards
/// one side, for the viability bound of a joint whose model gives no acceleration limit: the
/// largest `A` with `|b_r + direction·h_r,i·A| ≤ τ̄_r` on every arm row `r`, the other joints'
/// accelerations zero (`direction` −1 to brake before the upper limit, +1 before the lower).
/// `rows` are the model's arm rows of `H` (`τ = H_arm q̈ + b`, (3.8)), `bias` is `b`, the
/// torques at `q̈ = 0`. 0 when a row is already past its limit at `q̈ = 0` (the arm cannot
/// even hold itself: every joint then counts on no braking at all). It varies along a
/// braking motion, so the viability it gives is exact only to the extent it does not: give
/// acceleration limits where they are known.
#[must_use]
pub fn braking_acceleration<const N: usize, const M: usize>(
    rows: &[[f64; N]; M],
    bias: &[f64; M],
    torque: &[f64; M],
    i: usize,
    direction: f64,
) -> f64 {
    let mut out = f64::INFINITY;
    for r in 0..M {
        if torque[r] == f64::INFINITY {
            continue;
        }
        if bias[r].abs() > torque[r] {
            return 0.0;
        }
        let g = direction * rows[r][i];
        if g > 0.0 {
            out = out.min((torque[r] - bias[r]) / g);
        } else if g < 0.0 {
            out = out.min((torque[r] + bias[r]) / -g);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Rng;

    const DT: f64 = 0.002;

    fn joint(q: f64, v: f64) -> Joint {
        Joint {
            q,
            v,
            lower: -1.0,
            upper: 1.0,
            velocity: 2.0,
            acceleration: 10.0,
            braking_upper: 10.0,
            braking_lower: 10.0,
        }
    }

    /// Exact ZOH step.
    fn step(q: f64, v: f64, a: f64) -> (f64, f64) {
        (q + DT * v + 0.5 * DT * DT * a, v + DT * a)
    }

    #[test]
    fn viable_states_stay_viable_and_inside_under_any_allowed_acceleration() {
        // From random viable states, any acceleration in the interval, step after step:
        // positions within the limits at every sample, speeds within the limit, and the
        // position limits' own bounds, before the priorities narrow them, leave −A allowed
        // towards the upper limit and +A towards the lower (so nothing was given up to fit).
        let mut rng = Rng::new(5);
        for _ in 0..2000 {
            let (mut q, mut v) = (rng.uniform(-1.0, 1.0), rng.uniform(-2.0, 2.0));
            // Only viable starts: v² ≤ 2A·room on the side it moves to.
            let room = if v > 0.0 { 1.0 - q } else { q + 1.0 };
            if v * v > 2.0 * 10.0 * room {
                continue;
            }
            for _ in 0..400 {
                let raw_upper =
                    (2.0 * (1.0 - q - DT * v) / (DT * DT)).min(viable(1.0 - q, v, 10.0, DT));
                let raw_lower =
                    (2.0 * (-1.0 - q - DT * v) / (DT * DT)).max(-viable(q + 1.0, -v, 10.0, DT));
                assert!(
                    raw_upper >= -10.0 - 1e-9 && raw_lower <= 10.0 + 1e-9,
                    "{q} {v}: {raw_lower} {raw_upper}"
                );
                let i = joint_interval(&joint(q, v), &Limits::ALL, DT);
                assert!(
                    i.lower <= i.upper && i.lower >= -10.0 - 1e-9 && i.upper <= 10.0 + 1e-9,
                    "{q} {v}: {i:?}"
                );
                let a = match rng.uniform(0.0, 3.0) as u32 {
                    0 => i.lower,
                    1 => i.upper,
                    _ => rng.uniform(i.lower, i.upper),
                };
                (q, v) = step(q, v, a);
                assert!((-1.0 - 1e-12..=1.0 + 1e-12).contains(&q), "{q}");
                assert!(v.abs() <= 2.0 + 1e-12, "{v}");
            }
        }
    }

    #[test]
    fn the_viability_bound_is_the_root_of_the_stopping_condition() {
        // Hand-derived: at room d and speed v the bound a* satisfies
        // (v + Δt a*)² = 2A(d − Δt v − ½Δt² a*) exactly, and braking at −A from the boundary
        // v² = 2Ad stays on it.
        for (room, v) in [(0.5, 1.0), (0.1, 1.9), (0.01, 0.3), (0.2, -1.0)] {
            let a = viable(room, v, 10.0, DT);
            let lhs = (v + DT * a).powi(2);
            let rhs = 2.0 * 10.0 * (room - DT * v - 0.5 * DT * DT * a);
            assert!((lhs - rhs).abs() < 1e-9, "{room} {v}: {lhs} vs {rhs}");
        }
        let v: f64 = 1.5;
        let room = v * v / 20.0;
        assert!((viable(room, v, 10.0, DT) + 10.0).abs() < 1e-9);
    }

    #[test]
    fn a_joint_at_its_limit_moving_towards_it_brakes_at_its_acceleration_limit() {
        // q = q̄, v = 1 rad/s: no acceleration keeps it inside; the interval is [−A, −A] (the
        // acceleration limit outranks the position one), and braking so it overshoots by
        // v²/(2A) at most (the parabola's top), then returns onto the limit, at the
        // acceleration limit, with the law asking for nothing (a = 0 where allowed).
        let (mut q, mut v) = (1.0, 1.0);
        let mut peak: f64 = q;
        for _ in 0..200 {
            let i = joint_interval(&joint(q, v), &Limits::ALL, DT);
            assert!(i.upper <= i.lower + 1e-12 || v <= 0.0 || q <= 1.0);
            if v > 0.0 {
                assert_eq!((i.lower, i.upper), (-10.0, -10.0));
                assert_eq!(i.upper_by, Some(Bound::Position));
            }
            (q, v) = step(q, v, i.upper.min(i.lower.max(0.0)));
            peak = peak.max(q);
        }
        assert!(peak <= 1.0 + 1.0 / 20.0 + 1e-12, "{peak}");
        for _ in 0..200 {
            let i = joint_interval(&joint(q, v), &Limits::ALL, DT);
            (q, v) = step(q, v, i.upper.min(i.lower.max(0.0)));
            assert!(q <= peak, "{q} went further");
        }
        assert!(q < 1.0 + 1e-6, "{q} did not come back");
    }

    #[test]
    fn each_kind_alone() {
        // Velocity only: (v̄ − v)/Δt. Acceleration only: ±ā. Position only with braking A.
        let j = joint(0.0, 1.0);
        let only = |l: Limits| joint_interval(&j, &l, DT);
        let velocity = only(Limits {
            velocity: true,
            ..Limits::OFF
        });
        assert_eq!((velocity.lower, velocity.upper), (-1500.0, 500.0));
        let acceleration = only(Limits {
            acceleration: true,
            ..Limits::OFF
        });
        assert_eq!((acceleration.lower, acceleration.upper), (-10.0, 10.0));
        let position = only(Limits {
            position: true,
            ..Limits::OFF
        });
        assert!(position.upper > 10.0 && position.upper_by == Some(Bound::Position));
        assert_eq!(only(Limits::OFF), Interval::FREE);
    }

    #[test]
    fn braking_from_the_torque_limits() {
        // Before the upper limit (a = −A). Row 0: |3 − 2A| ≤ 10 → A ≤ 6.5; row 1:
        // |−1 − 0.5A| ≤ 4 → A ≤ 6; joint 1 only on row 1: |−1 − A| ≤ 4 → A ≤ 3.
        let rows = [[2.0, 0.0], [0.5, 1.0]];
        let (bias, torque) = ([3.0, -1.0], [10.0, 4.0]);
        assert_eq!(braking_acceleration(&rows, &bias, &torque, 0, -1.0), 6.0);
        assert_eq!(braking_acceleration(&rows, &bias, &torque, 1, -1.0), 3.0);
        // Before the lower limit (a = +A): |3 + 2A| ≤ 10 → 3.5; |−1 + 0.5A| ≤ 4 → 10.
        assert_eq!(braking_acceleration(&rows, &bias, &torque, 0, 1.0), 3.5);
        // Gravity beyond the limit: no braking left.
        assert_eq!(
            braking_acceleration(&rows, &[11.0, 0.0], &torque, 0, -1.0),
            0.0
        );
    }

    #[test]
    fn a_joint_at_rest_just_past_its_limit_is_returned_onto_it_by_the_next_sample() {
        // q = q̄ + 10⁻⁵ at rest: the bound is the sample's, 2(q̄ − q)/Δt² = −5 rad/s², whatever
        // limits are kept (not −∞, nor the velocity limit's −v̄/Δt: the viability of a joint
        // past its limit allows turning back, a ≤ −v/Δt = 0).
        for (velocity, acceleration) in [
            (f64::INFINITY, f64::INFINITY),
            (2.6, f64::INFINITY),
            (2.6, 12.5),
        ] {
            let j = Joint {
                q: 1.0 + 1e-5,
                v: 0.0,
                velocity,
                acceleration,
                ..joint(0.0, 0.0)
            };
            let i = joint_interval(&j, &Limits::ALL, DT);
            assert!((i.upper + 5.0).abs() < 1e-6, "{i:?}");
            assert!(i.lower <= i.upper && i.lower.is_finite());
        }
    }
}
