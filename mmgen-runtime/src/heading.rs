//! The heading row of a planar-pose task on a tool that can tilt out of the floor plane,
//! combined numerically from the tool's angular kinematics (the emitted code's pieces are
//! polynomials; the row itself is rational).
//!
//! With r₀ = (R₀₀, R₁₀, R₂₀) the tool's x axis, ω its angular velocity (world frame) and
//! `ṙ₀ = ω × r₀`, the heading ψ = atan2(R₁₀, R₀₀) has
//!
//! ```text
//! ψ̇ = (R₀₀ Ṙ₁₀ − R₁₀ Ṙ₀₀) / D = ω_z − R₂₀ u / D,   u = R₀₀ ω_x + R₁₀ ω_y,   D = R₀₀² + R₁₀²,
//! ψ̈ = α_z − (Ṙ₂₀ u + R₂₀ u̇) / D + R₂₀ u Ḋ / D²,    Ḋ = 2 (R₀₀ Ṙ₀₀ + R₁₀ Ṙ₁₀),
//! ```
//!
//! per column of J_A for the Jacobian row and its derivative. D vanishes only where the tool's
//! x axis is vertical, where the heading is undefined: there D is kept at least ε² (ε the
//! `f64` epsilon, so that D² stays a normal number) and the row stays finite (the task is
//! singular, and the controller damps it).

/// The least D used: ε², whose square is still a normal `f64`.
const D_FLOOR: f64 = f64::EPSILON * f64::EPSILON;

/// `(ω × r₀, D, Ḋ)`.
fn rates(omega: &[f64; 3], r0: &[f64; 3]) -> ([f64; 3], f64, f64) {
    let rd = [
        omega[1] * r0[2] - omega[2] * r0[1],
        omega[2] * r0[0] - omega[0] * r0[2],
        omega[0] * r0[1] - omega[1] * r0[0],
    ];
    let d = f64::max(r0[0] * r0[0] + r0[1] * r0[1], D_FLOOR);
    (rd, d, 2.0 * (r0[0] * rd[0] + r0[1] * rd[1]))
}

/// The heading's Jacobian row `∂ψ/∂q` from the angular Jacobian `ja` (3 × N, world frame) and
/// the tool's x axis `r0`.
#[must_use]
pub fn heading_jacobian<const N: usize>(ja: &[[f64; N]; 3], r0: &[f64; 3]) -> [f64; N] {
    let d = f64::max(r0[0] * r0[0] + r0[1] * r0[1], D_FLOOR);
    let k = r0[2] / d;
    core::array::from_fn(|j| ja[2][j] - k * (r0[0] * ja[0][j] + r0[1] * ja[1][j]))
}

/// The heading's `J̇ q̇` entry from ω = J_A q̇, α = J̇_A q̇ and the tool's x axis `r0`.
#[must_use]
pub fn heading_jacobian_dot_qd(omega: &[f64; 3], alpha: &[f64; 3], r0: &[f64; 3]) -> f64 {
    let (rd, d, d_dot) = rates(omega, r0);
    let u = r0[0] * omega[0] + r0[1] * omega[1];
    let u_dot = r0[0] * alpha[0] + r0[1] * alpha[1] + rd[0] * omega[0] + rd[1] * omega[1];
    alpha[2] - (rd[2] * u + r0[2] * u_dot) / d + r0[2] * u * d_dot / (d * d)
}

/// The heading's `J̇` row from J_A (`ja`), J̇_A (`ja_dot`), ω = J_A q̇ and the tool's x axis.
#[must_use]
pub fn heading_jacobian_dot<const N: usize>(
    ja: &[[f64; N]; 3],
    ja_dot: &[[f64; N]; 3],
    omega: &[f64; 3],
    r0: &[f64; 3],
) -> [f64; N] {
    let (rd, d, d_dot) = rates(omega, r0);
    core::array::from_fn(|j| {
        let u = r0[0] * ja[0][j] + r0[1] * ja[1][j];
        let u_dot =
            r0[0] * ja_dot[0][j] + r0[1] * ja_dot[1][j] + rd[0] * ja[0][j] + rd[1] * ja[1][j];
        ja_dot[2][j] - (rd[2] * u + r0[2] * u_dot) / d + r0[2] * u * d_dot / (d * d)
    })
}

#[cfg(test)]
mod tests {
    //! A tool whose orientation is R(t) = Rz(a t) · Ry(b t) · Rx(c t) for one joint moving at
    //! unit speed: ψ = a t exactly (the heading of Rz(ψ) Ry(θ) Rx(φ) is ψ while |θ| < π/2),
    //! so ψ̇ = a and ψ̈ = 0 whatever the tilt.
    use super::*;
    use crate::rotation::{from_rpy, mul, transpose};

    fn vee_of_rate(t: f64, [a, b, c]: [f64; 3]) -> [f64; 3] {
        // ω from Ṙ Rᵀ by a central difference.
        let h = 1e-6;
        let (rp, rm, r) = (
            from_rpy(c * (t + h), b * (t + h), a * (t + h)),
            from_rpy(c * (t - h), b * (t - h), a * (t - h)),
            from_rpy(c * t, b * t, a * t),
        );
        let rd: [[f64; 3]; 3] =
            core::array::from_fn(|i| core::array::from_fn(|j| (rp[i][j] - rm[i][j]) / (2.0 * h)));
        let w = mul(&rd, &transpose(&r));
        [w[2][1], w[0][2], w[1][0]]
    }

    #[test]
    fn the_heading_rate_of_a_turning_tilting_tool() {
        let rates = [0.7, 0.4, -0.9];
        for t in [0.1, 0.5, 1.0, 1.3] {
            let r = from_rpy(rates[2] * t, rates[1] * t, rates[0] * t);
            let r0 = [r[0][0], r[1][0], r[2][0]];
            let omega = vee_of_rate(t, rates);
            // One joint: J_A's single column is ω.
            let ja = [[omega[0]], [omega[1]], [omega[2]]];
            assert!((heading_jacobian(&ja, &r0)[0] - rates[0]).abs() < 1e-8);
            // α by a central difference of ω; ψ̈ = 0.
            let h = 1e-5;
            let (wp, wm) = (vee_of_rate(t + h, rates), vee_of_rate(t - h, rates));
            let alpha: [f64; 3] = core::array::from_fn(|i| (wp[i] - wm[i]) / (2.0 * h));
            assert!(heading_jacobian_dot_qd(&omega, &alpha, &r0).abs() < 1e-5);
            let ja_dot = [[alpha[0]], [alpha[1]], [alpha[2]]];
            let row = heading_jacobian_dot(&ja, &ja_dot, &omega, &r0);
            assert!((row[0] - heading_jacobian_dot_qd(&omega, &alpha, &r0)).abs() < 1e-12);
        }
        // A vertical x axis: finite.
        let up = [0.0, 0.0, 1.0];
        assert!(heading_jacobian(&[[1.0], [2.0], [3.0]], &up)[0].is_finite());
        assert!(heading_jacobian_dot_qd(&[1.0; 3], &[1.0; 3], &up).is_finite());
    }
}
