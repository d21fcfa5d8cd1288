//! Task references: a path of the tool point (circles started smoothly, point-to-point moves)
//! and a turn of the tool about world z, read by each task kind ([`Task`]) as its
//! [`Reference`].

use mmgen_runtime::rotation::{self, Rotation};
use mmgen_runtime::{PlanarPose, Pose, Reference, TaskError};

/// The tool point's place on a path at one instant, world frame: position (m), velocity (m/s)
/// and acceleration (m/s²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathPoint {
    /// Position, m.
    pub p: [f64; 3],
    /// Velocity, m/s.
    pub v: [f64; 3],
    /// Acceleration, m/s².
    pub a: [f64; 3],
}

/// A path of the tool point, world frame (a planar task reads x and y).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Trajectory {
    /// A circle of `radius` about `centre` in the horizontal plane through it,
    /// counter-clockwise seen from above with `period`, starting at the angle `start` (rad);
    /// the angular speed rises from 0 over `ramp` seconds along a smoothstep, so the reference
    /// starts at rest and its acceleration stays bounded.
    Circle {
        centre: [f64; 3],
        radius: f64,
        period: f64,
        start: f64,
        ramp: f64,
    },
    /// From `from` to `to` in `duration` seconds along a quintic (rest to rest), then held.
    Move {
        from: [f64; 3],
        to: [f64; 3],
        duration: f64,
    },
}

impl Trajectory {
    /// The path at time `t`.
    #[must_use]
    pub fn at(&self, t: f64) -> PathPoint {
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
                PathPoint {
                    p: [centre[0] + radius * c, centre[1] + radius * s, centre[2]],
                    v: [-radius * theta_d * s, radius * theta_d * c, 0.0],
                    a: [
                        -radius * theta_dd * s - radius * theta_d * theta_d * c,
                        radius * theta_dd * c - radius * theta_d * theta_d * s,
                        0.0,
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
                let d: [f64; 3] = core::array::from_fn(|i| to[i] - from[i]);
                PathPoint {
                    p: core::array::from_fn(|i| from[i] + s * d[i]),
                    v: core::array::from_fn(|i| sd * d[i]),
                    a: core::array::from_fn(|i| sdd * d[i]),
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

/// A turn of the tool about world z away from its starting orientation:
/// `ψ(t) = A (1 − cos 2πt/T) / 2`, from rest at 0 to A at T/2 and back at T, for tasks with an
/// orientation (a heading or a full rotation); point tasks ignore it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turn {
    /// A, the largest angle, rad (0: the orientation held).
    pub amplitude: f64,
    /// T, s.
    pub period: f64,
}

impl Turn {
    /// No turn: the starting orientation held.
    pub const HOLD: Turn = Turn {
        amplitude: 0.0,
        period: 1.0,
    };

    /// ψ, ψ̇, ψ̈ at time `t` (rad, rad/s, rad/s²).
    #[must_use]
    pub fn at(&self, t: f64) -> [f64; 3] {
        if self.amplitude == 0.0 {
            return [0.0; 3];
        }
        let w = 2.0 * core::f64::consts::PI / self.period;
        let (s, c) = (w * t).sin_cos();
        let half = 0.5 * self.amplitude;
        [half * (1.0 - c), half * w * s, half * w * w * c]
    }
}

/// What the simulation needs of a task's pose type beyond its error (3.3): where the tool
/// point is, how a path and a turn become a reference, and the orientation part of an error.
pub trait Task<const T: usize>: TaskError<T> {
    /// The tool point's coordinates in the task: 2 (x, y) or 3 (x, y, z).
    const POINT: usize;
    /// Whether the task controls an orientation (a heading or a full rotation).
    const ORIENTED: bool;

    /// The tool point, world frame, m; z = 0 where the task has none.
    fn position(&self) -> [f64; 3];

    /// The reference on `path`, the orientation that of `start` turned about world z by
    /// `turn` (ψ, ψ̇, ψ̈ of [`Turn::at`]).
    fn reference(start: &Self, path: &PathPoint, turn: &[f64; 3]) -> Reference<Self, T>;

    /// The orientation part of a task error `e` (from [`TaskError::error`]), rad: the angle of
    /// the rotation error, the wrapped heading error; 0 for a point task.
    fn orientation_error(e: &[f64; T]) -> f64;
}

/// The first K entries of a 3-vector.
fn head<const K: usize>(v: &[f64; 3]) -> [f64; K] {
    core::array::from_fn(|i| v[i])
}

/// A planar point (x, y) or a spatial one (x, y, z): the path's first K coordinates.
macro_rules! point_task {
    ($k:literal) => {
        impl Task<$k> for [f64; $k] {
            const POINT: usize = $k;
            const ORIENTED: bool = false;

            fn position(&self) -> [f64; 3] {
                core::array::from_fn(|i| if i < $k { self[i] } else { 0.0 })
            }

            fn reference(_: &Self, path: &PathPoint, _: &[f64; 3]) -> Reference<Self, $k> {
                Reference {
                    r: head(&path.p),
                    rd: head(&path.v),
                    rdd: head(&path.a),
                }
            }

            fn orientation_error(_: &[f64; $k]) -> f64 {
                0.0
            }
        }
    };
}

point_task!(2);
point_task!(3);

/// x, y and the heading: the heading turned by ψ, its rates ψ̇, ψ̈ in the third row.
impl Task<3> for PlanarPose {
    const POINT: usize = 2;
    const ORIENTED: bool = true;

    fn position(&self) -> [f64; 3] {
        [self.position[0], self.position[1], 0.0]
    }

    fn reference(start: &Self, path: &PathPoint, turn: &[f64; 3]) -> Reference<Self, 3> {
        Reference {
            r: PlanarPose {
                position: head(&path.p),
                heading: start.heading + turn[0],
            },
            rd: [path.v[0], path.v[1], turn[1]],
            rdd: [path.a[0], path.a[1], turn[2]],
        }
    }

    fn orientation_error(e: &[f64; 3]) -> f64 {
        e[2]
    }
}

/// Position and orientation: `R_r = Rz(ψ) R_start`, so ω = ψ̇ ẑ and ω̇ = ψ̈ ẑ (world frame).
impl Task<6> for Pose {
    const POINT: usize = 3;
    const ORIENTED: bool = true;

    fn position(&self) -> [f64; 3] {
        self.position
    }

    fn reference(start: &Self, path: &PathPoint, turn: &[f64; 3]) -> Reference<Self, 6> {
        let turned: Rotation = rotation::mul(
            &rotation::from_axis_angle(&[0.0, 0.0, 1.0], turn[0]),
            &start.rotation,
        );
        let (v, a) = (path.v, path.a);
        Reference {
            r: Pose {
                position: path.p,
                rotation: turned,
            },
            rd: [v[0], v[1], v[2], 0.0, 0.0, turn[1]],
            rdd: [a[0], a[1], a[2], 0.0, 0.0, turn[2]],
        }
    }

    fn orientation_error(e: &[f64; 6]) -> f64 {
        (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]).sqrt()
    }
}

#[cfg(test)]
mod tests {
    // Rows of a pose and its rates, read side by side.
    #![allow(clippy::needless_range_loop)]
    use super::*;

    #[test]
    fn each_reference_s_rates_are_the_derivatives_of_its_pose() {
        // Central differences of the reference's pose against its rd, and of rd against rdd,
        // for a circle with a turn: position rows, the heading and the angular velocity (the
        // rotation vector of R(t + h) R(t − h)ᵀ over 2h).
        let path = Trajectory::Circle {
            centre: [0.4, -0.1, 0.8],
            radius: 0.1,
            period: 8.0,
            start: 0.3,
            ramp: 0.8,
        };
        let turn = Turn {
            amplitude: 0.5,
            period: 8.0,
        };
        let start = Pose {
            position: [0.5, -0.1, 0.8],
            rotation: rotation::from_rpy(3.0, 0.2, -0.4),
        };
        let planar = PlanarPose {
            position: [0.5, -0.1],
            heading: 1.0,
        };
        let h = 1e-5;
        for t in [0.3, 1.7, 4.0, 6.5] {
            let at = |t: f64| Pose::reference(&start, &path.at(t), &turn.at(t));
            let (a, b, now) = (at(t - h), at(t + h), at(t));
            let omega = rotation::rotation_vector(&rotation::mul(
                &b.r.rotation,
                &rotation::transpose(&a.r.rotation),
            ));
            for i in 0..3 {
                let v = (b.r.position[i] - a.r.position[i]) / (2.0 * h);
                assert!(
                    (v - now.rd[i]).abs() < 1e-8,
                    "t = {t}: v{i} {v} vs {}",
                    now.rd[i]
                );
                assert!(
                    (omega[i] / (2.0 * h) - now.rd[3 + i]).abs() < 1e-8,
                    "t = {t}: ω{i}"
                );
            }
            for i in 0..6 {
                let acc = (b.rd[i] - a.rd[i]) / (2.0 * h);
                assert!((acc - now.rdd[i]).abs() < 1e-7, "t = {t}: row {i}");
            }
            let at = |t: f64| PlanarPose::reference(&planar, &path.at(t), &turn.at(t));
            let rate = (at(t + h).r.heading - at(t - h).r.heading) / (2.0 * h);
            assert!((rate - at(t).rd[2]).abs() < 1e-8, "t = {t}: ψ̇");
        }
        // The turn: 0 at the start, A at half its period, back at its period.
        assert_eq!(turn.at(0.0)[0], 0.0);
        assert!((turn.at(4.0)[0] - 0.5).abs() < 1e-15);
        assert!(turn.at(8.0)[0].abs() < 1e-15);
        assert_eq!(Turn::HOLD.at(3.0), [0.0; 3]);
    }
}
