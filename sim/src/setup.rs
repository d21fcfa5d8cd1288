//! Initial configurations: the arm placed so its tip is at a given point.

use crate::linalg::solve_spd;
use xr4000_arm4::{N, P, TASK};

/// Arm angles (absolute, from the platform) near `seed` that put the tip at `target`, the
/// platform held at `platform`: damped Newton steps on the arm joints, the minimum-norm
/// correction each time, so the solution stays on the seed's branch. `None` if it does not
/// converge to 1e-12 m (the target out of reach).
#[must_use]
pub fn place_tip(platform: [f64; P], seed: [f64; N - P], target: [f64; TASK]) -> Option<[f64; N]> {
    let mut q = [0.0; N];
    q[..P].copy_from_slice(&platform);
    q[P..].copy_from_slice(&seed);
    for _ in 0..200 {
        let x = xr4000_arm4::forward_kinematics(&q);
        let e = [target[0] - x[0], target[1] - x[1]];
        if e[0].hypot(e[1]) < 1e-12 {
            return Some(q);
        }
        let j = xr4000_arm4::jacobian(&q);
        // Δq_m = J_mᵀ (J_m J_mᵀ + λ I)⁻¹ e.
        let mut a = [[0.0; TASK]; TASK];
        for r in 0..TASK {
            for c in 0..TASK {
                a[r][c] = (P..N).map(|k| j[r][k] * j[c][k]).sum::<f64>()
                    + if r == c { 1e-9 } else { 0.0 };
            }
        }
        let y = solve_spd(&a, &e)?;
        for k in P..N {
            q[k] += j[0][k] * y[0] + j[1][k] * y[1];
        }
    }
    None
}
