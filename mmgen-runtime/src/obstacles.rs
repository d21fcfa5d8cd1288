//! The platform's obstacle repulsion (4.1), a null-space velocity away from the points its
//! sensors see within the sphere of influence.

use crate::math;

/// Platform obstacle repulsion (4.1): `φ̇_p = −Σ w_i K_s (d_soi/‖d_i‖ − 1) d_i/‖d_i‖` over the
/// obstacles closer than `d_soi` (the readings d_i: vectors from the sensor to each measured
/// point, m; for a ring of sonars on the rim, from the rim),
/// with `w_i = (d_soi − ‖d_i‖)/Σ_j (d_soi − ‖d_j‖)`: the velocity is independent of how many
/// readings see the same point.
#[must_use]
pub fn obstacle_velocity(obstacles: &[[f64; 2]], d_soi: f64, k_s: f64) -> [f64; 2] {
    let distance = |d: &[f64; 2]| math::sqrt(d[0] * d[0] + d[1] * d[1]);
    let total: f64 = obstacles
        .iter()
        .map(distance)
        .filter(|&r| r > 0.0 && r < d_soi)
        .map(|r| d_soi - r)
        .sum();
    let mut out = [0.0; 2];
    if total <= 0.0 {
        return out;
    }
    for d in obstacles {
        let r = distance(d);
        if r > 0.0 && r < d_soi {
            let w = (d_soi - r) / total;
            let push = w * k_s * (d_soi / r - 1.0);
            out[0] -= push * d[0] / r;
            out[1] -= push * d[1] / r;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn repulsion_by_hand_and_independent_of_repeated_readings() {
        // One point 0.2 m ahead along x, d_soi = 0.4, K_s = 0.1: φ̇ = −0.1 (0.4/0.2 − 1) x̂.
        let one = obstacle_velocity(&[[0.2, 0.0]], 0.4, 0.1);
        assert!((one[0] + 0.1).abs() < 1e-15 && one[1] == 0.0);
        // The same point seen by three sonars pushes as hard as seen by one (w_i sums to 1).
        let three = obstacle_velocity(&[[0.2, 0.0]; 3], 0.4, 0.1);
        assert!((three[0] - one[0]).abs() < 1e-15);
        // Beyond d_soi, nothing.
        assert_eq!(obstacle_velocity(&[[0.5, 0.0]], 0.4, 0.1), [0.0, 0.0]);
    }
}
