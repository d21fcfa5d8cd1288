//! Rotation matrices for orientation tasks: building a desired orientation, and the rotation
//! vector (the logarithm of SO(3)) that measures an orientation error.
//!
//! A rotation is a row-major `[[f64; 3]; 3]`, `R` mapping a frame's coordinates to the world's
//! (world ← frame): its columns are the frame's x, y and z axes in world coordinates, as the
//! emitted `tool_rotation` gives them.

use crate::math::{atan2, sin_cos, sqrt};

/// A rotation matrix, row-major, world ← frame.
pub type Rotation = [[f64; 3]; 3];

/// The identity rotation.
pub const IDENTITY: Rotation = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// The rotation by `angle` (rad) about `axis` (any length; the identity for a zero axis), by
/// Rodrigues's formula `R = I + sin θ [u]× + (1 − cos θ) [u]×²`.
#[must_use]
pub fn from_axis_angle(axis: &[f64; 3], angle: f64) -> Rotation {
    let norm = sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    if norm == 0.0 {
        return IDENTITY;
    }
    let [x, y, z] = axis.map(|a| a / norm);
    let (s, c) = sin_cos(angle);
    let v = 1.0 - c;
    [
        [c + x * x * v, x * y * v - z * s, x * z * v + y * s],
        [y * x * v + z * s, c + y * y * v, y * z * v - x * s],
        [z * x * v - y * s, z * y * v + x * s, c + z * z * v],
    ]
}

/// The rotation whose rotation vector is `v` (axis `v/|v|`, angle `|v|`, rad): the inverse of
/// [`rotation_vector`] for angles below π.
#[must_use]
pub fn from_rotation_vector(v: &[f64; 3]) -> Rotation {
    from_axis_angle(v, sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
}

/// Roll, pitch, yaw (rad) as URDF reads them: `Rz(yaw) · Ry(pitch) · Rx(roll)`, fixed world
/// axes x, then y, then z.
#[must_use]
pub fn from_rpy(roll: f64, pitch: f64, yaw: f64) -> Rotation {
    let (sr, cr) = sin_cos(roll);
    let (sp, cp) = sin_cos(pitch);
    let (sy, cy) = sin_cos(yaw);
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// `a · b`.
#[must_use]
pub fn mul(a: &Rotation, b: &Rotation) -> Rotation {
    core::array::from_fn(|r| core::array::from_fn(|c| (0..3).map(|k| a[r][k] * b[k][c]).sum()))
}

/// `Rᵀ`, the inverse rotation.
#[must_use]
pub fn transpose(r: &Rotation) -> Rotation {
    core::array::from_fn(|i| core::array::from_fn(|j| r[j][i]))
}

/// The rotation vector `θ u` of `r` (axis u, angle θ ∈ [0, π], rad): the orientation error
/// of a pose task is that of `R_d Rᵀ`, the rotation taking the current orientation to the
/// desired one, in world coordinates.
///
/// Through the unit quaternion (Shepperd's method: the largest of w, x, y, z is taken from a
/// square root, the others from sums and differences, so no branch loses precision), with
/// w ≥ 0, and `θ u = 2 atan2(|v|, w) v / |v|`: continuous for every angle below π. At exactly
/// π (w = 0) the axis's sign is the branch's: the component taken from a square root (that of
/// the largest diagonal entry of `r`) is positive, so a half turn always gives the same vector.
#[must_use]
pub fn rotation_vector(r: &Rotation) -> [f64; 3] {
    let [x, y, z, w] = quaternion(r);
    let s = sqrt(x * x + y * y + z * z);
    // atan2(s, w)/s → 1/w as s → 0, with no cancellation for any s > 0.
    let f = if s == 0.0 {
        2.0 / w
    } else {
        2.0 * atan2(s, w) / s
    };
    [f * x, f * y, f * z]
}

/// The unit quaternion `[x, y, z, w]` of `r`, with `w ≥ 0`.
fn quaternion(r: &Rotation) -> [f64; 4] {
    let trace = r[0][0] + r[1][1] + r[2][2];
    let q = if trace >= r[0][0] && trace >= r[1][1] && trace >= r[2][2] {
        // w ≥ ½.
        let w = 0.5 * sqrt(1.0 + trace);
        let k = 0.25 / w;
        [
            (r[2][1] - r[1][2]) * k,
            (r[0][2] - r[2][0]) * k,
            (r[1][0] - r[0][1]) * k,
            w,
        ]
    } else if r[0][0] >= r[1][1] && r[0][0] >= r[2][2] {
        let x = 0.5 * sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]);
        let k = 0.25 / x;
        [
            x,
            (r[0][1] + r[1][0]) * k,
            (r[0][2] + r[2][0]) * k,
            (r[2][1] - r[1][2]) * k,
        ]
    } else if r[1][1] >= r[2][2] {
        let y = 0.5 * sqrt(1.0 - r[0][0] + r[1][1] - r[2][2]);
        let k = 0.25 / y;
        [
            (r[0][1] + r[1][0]) * k,
            y,
            (r[1][2] + r[2][1]) * k,
            (r[0][2] - r[2][0]) * k,
        ]
    } else {
        let z = 0.5 * sqrt(1.0 - r[0][0] - r[1][1] + r[2][2]);
        let k = 0.25 / z;
        [
            (r[0][2] + r[2][0]) * k,
            (r[1][2] + r[2][1]) * k,
            z,
            (r[1][0] - r[0][1]) * k,
        ]
    };
    if q[3] < 0.0 { q.map(|c| -c) } else { q }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Rng;
    use core::f64::consts::PI;

    fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }

    fn unit(rng: &mut Rng) -> [f64; 3] {
        let v: [f64; 3] = rng.array(-1.0, 1.0);
        let n = sqrt(v.iter().map(|x| x * x).sum());
        v.map(|x| x / n)
    }

    #[test]
    fn elementary_rotations_by_hand() {
        // A quarter turn about z takes x to y: its first column is (0, 1, 0).
        let r = from_axis_angle(&[0.0, 0.0, 2.0], PI / 2.0);
        assert!(close(
            r.as_flattened(),
            &[0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0],
            1e-15
        ));
        // Yaw alone is the same rotation; roll alone turns y to z.
        assert!(close(
            from_rpy(0.0, 0.0, PI / 2.0).as_flattened(),
            r.as_flattened(),
            1e-15
        ));
        let roll = from_rpy(PI / 2.0, 0.0, 0.0);
        assert!(close(
            &[roll[0][1], roll[1][1], roll[2][1]],
            &[0.0, 0.0, 1.0],
            1e-15
        ));
        assert_eq!(from_axis_angle(&[0.0; 3], 1.0), IDENTITY);
        assert_eq!(rotation_vector(&IDENTITY), [0.0; 3]);
    }

    #[test]
    fn rotation_vector_inverts_the_axis_angle_below_a_half_turn() {
        let mut rng = Rng::new(31);
        for i in 0..2000 {
            let axis = unit(&mut rng);
            // Tiny, ordinary and nearly-half-turn angles.
            let angle = match i % 4 {
                0 => rng.uniform(0.0, 1e-7),
                1 => rng.uniform(PI - 1e-6, PI - 1e-12),
                _ => rng.uniform(0.0, PI),
            };
            let v = rotation_vector(&from_axis_angle(&axis, angle));
            let expected = axis.map(|a| a * angle);
            assert!(close(&v, &expected, 1e-9), "{axis:?} {angle}: {v:?}");
            let back = from_rotation_vector(&v);
            assert!(close(
                back.as_flattened(),
                from_axis_angle(&axis, angle).as_flattened(),
                1e-12
            ));
        }
    }

    #[test]
    fn a_half_turn_has_a_deterministic_axis_and_the_error_is_continuous_up_to_it() {
        // At exactly π the axis is ±u: the same input gives the same answer, of length π, with
        // the component the quaternion branch takes from a square root positive.
        for axis in [
            [1.0, 0.0, 0.0],
            [0.0, -1.0, 0.0],
            [0.0, 0.0, -1.0],
            [-1.0, 2.0, -2.0],
        ] {
            let r = from_axis_angle(&axis, PI);
            let v = rotation_vector(&r);
            let n = sqrt(v.iter().map(|x| x * x).sum());
            assert!((n - PI).abs() < 1e-12, "{v:?}");
            let u: [f64; 3] = axis.map(|a| a / sqrt(axis.iter().map(|x| x * x).sum()));
            let along: f64 = (0..3).map(|k| v[k] * u[k]).sum();
            assert!((along.abs() - PI).abs() < 1e-9, "{v:?} is along ±{u:?}");
        }
        // Approaching π from below the error's direction does not flip.
        let axis = [0.3, -0.4, 0.5];
        let mut last = rotation_vector(&from_axis_angle(&axis, 3.0));
        for k in 1..=1000 {
            let angle = 3.0 + (PI - 1e-9 - 3.0) * f64::from(k) / 1000.0;
            let v = rotation_vector(&from_axis_angle(&axis, angle));
            assert!(close(&v, &last, 1e-3), "jump at {angle}: {last:?} → {v:?}");
            last = v;
        }
    }

    #[test]
    fn exact_half_turns_follow_the_documented_sign_rule() {
        // R = 2uuᵀ − I, w = 0 exactly: the component taken from a square root is positive.
        let h = core::f64::consts::FRAC_1_SQRT_2 * PI;
        let cases: [(Rotation, [f64; 3]); 5] = [
            (
                [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]],
                [PI, 0.0, 0.0],
            ),
            (
                [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]],
                [0.0, PI, 0.0],
            ),
            (
                [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]],
                [0.0, 0.0, PI],
            ),
            // About (1, 1, 0)/√2 and (−1, 1, 0)/√2: the x branch, so x > 0.
            (
                [[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]],
                [h, h, 0.0],
            ),
            (
                [[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]],
                [h, -h, 0.0],
            ),
        ];
        for (r, expected) in cases {
            let v = rotation_vector(&r);
            assert!(close(&v, &expected, 1e-15), "{r:?}: {v:?} vs {expected:?}");
        }
    }

    #[test]
    fn the_error_is_continuous_across_quaternion_branches() {
        // Sweeps of random axes from 0 to just below π pass through the w, x, y and z
        // branches; no step may jump.
        let mut rng = Rng::new(33);
        for _ in 0..200 {
            let axis = unit(&mut rng);
            let mut last = [0.0; 3];
            for k in 1..=400 {
                let angle = (PI - 1e-9) * f64::from(k) / 400.0;
                let v = rotation_vector(&from_axis_angle(&axis, angle));
                assert!(
                    close(&v, &last, 1e-2),
                    "jump at {angle} about {axis:?}: {last:?} → {v:?}"
                );
                assert!(close(&v, &axis.map(|a| a * angle), 1e-9));
                last = v;
            }
        }
    }

    #[test]
    fn products_and_transposes() {
        let mut rng = Rng::new(32);
        for _ in 0..100 {
            let (a, b) = (unit(&mut rng), unit(&mut rng));
            let (ra, rb) = (from_axis_angle(&a, 0.7), from_axis_angle(&b, -1.2));
            let p = mul(&ra, &transpose(&ra));
            assert!(close(p.as_flattened(), IDENTITY.as_flattened(), 1e-15));
            // Rotations about one axis add their angles.
            let twice = mul(&ra, &from_axis_angle(&a, 0.5));
            assert!(close(
                twice.as_flattened(),
                from_axis_angle(&a, 1.2).as_flattened(),
                1e-14
            ));
            // det = +1 after a product.
            let m = mul(&ra, &rb);
            let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
                - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
                + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
            assert!((det - 1.0).abs() < 1e-14);
        }
    }
}
