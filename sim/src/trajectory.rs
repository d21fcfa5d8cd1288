//! Task references: circles started smoothly, and point-to-point moves.

use xr4000_arm4::Reference;

/// A task-space reference trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Trajectory {
    /// A circle of `radius` about `centre`, counter-clockwise with `period`, starting at the
    /// angle `start` (rad); the angular speed rises from 0 over `ramp` seconds along a
    /// smoothstep, so the reference starts at rest and its acceleration stays bounded.
    Circle {
        centre: [f64; 2],
        radius: f64,
        period: f64,
        start: f64,
        ramp: f64,
    },
    /// From `from` to `to` in `duration` seconds along a quintic (rest to rest), then held.
    Move {
        from: [f64; 2],
        to: [f64; 2],
        duration: f64,
    },
}

impl Trajectory {
    /// The reference at time `t`.
    #[must_use]
    pub fn at(&self, t: f64) -> Reference {
        match *self {
            Trajectory::Circle {
                centre,
                radius,
                period,
                start,
                ramp,
            } => {
                let omega = 2.0 * core::f64::consts::PI / period;
                // θ̇ = ω s(t/ramp) with s(u) = 3u² − 2u³, so θ = ω ramp (u³ − u⁴/2) on the ramp.
                let (theta, theta_d, theta_dd) = if t < ramp {
                    let u = t / ramp;
                    (
                        omega * ramp * (u.powi(3) - 0.5 * u.powi(4)),
                        omega * (3.0 * u * u - 2.0 * u.powi(3)),
                        omega * (6.0 * u - 6.0 * u * u) / ramp,
                    )
                } else {
                    (omega * (0.5 * ramp + t - ramp), omega, 0.0)
                };
                let (s, c) = (start + theta).sin_cos();
                Reference {
                    r: [centre[0] + radius * c, centre[1] + radius * s],
                    rd: [-radius * theta_d * s, radius * theta_d * c],
                    rdd: [
                        -radius * theta_dd * s - radius * theta_d * theta_d * c,
                        radius * theta_dd * c - radius * theta_d * theta_d * s,
                    ],
                }
            }
            Trajectory::Move { from, to, duration } => {
                let u = (t / duration).clamp(0.0, 1.0);
                let held = t >= duration;
                // s(u) = 10u³ − 15u⁴ + 6u⁵.
                let s = u.powi(3) * (10.0 - 15.0 * u + 6.0 * u * u);
                let sd = if held {
                    0.0
                } else {
                    30.0 * u * u * (1.0 - u) * (1.0 - u) / duration
                };
                let sdd = if held {
                    0.0
                } else {
                    60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (duration * duration)
                };
                let d = [to[0] - from[0], to[1] - from[1]];
                Reference {
                    r: [from[0] + s * d[0], from[1] + s * d[1]],
                    rd: [sd * d[0], sd * d[1]],
                    rdd: [sdd * d[0], sdd * d[1]],
                }
            }
        }
    }

    /// When a circle's angle has advanced by 2π from its start, ramp included: T + ramp/2
    /// (0 for a move).
    #[must_use]
    pub fn lap(&self) -> f64 {
        match *self {
            Trajectory::Circle { period, ramp, .. } => ramp + period - 0.5 * ramp,
            Trajectory::Move { .. } => 0.0,
        }
    }
}
