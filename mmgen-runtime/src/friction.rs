//! Joint friction and its compensation, thesis 5.2.1.

/// Joint friction of thesis 5.2.1: viscous `k_v q̇`, Coulomb `k_s sign(q̇)`, stiction `k_l`.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Friction {
    /// k_v, N·m·s/rad (N·s/m).
    pub kv: f64,
    /// k_s, N·m (N).
    pub ks: f64,
    /// k_l, N·m (N).
    pub kl: f64,
}

/// Friction compensation (5.2.1): `τ_comp = τ + τ_v + τ_s + τ_l` with `τ_v = k_v q̇`,
/// `τ_s = k_s sign(q̇)`, and the stiction `τ_l = k_l sign(τ)` while the joint is at rest
/// (`|q̇| ≤ rest`).
#[must_use]
pub fn friction_compensation<const M: usize>(
    tau: &[f64; M],
    qd_arm: &[f64; M],
    friction: &[Friction; M],
    rest: f64,
) -> [f64; M] {
    let sign = |x: f64| {
        if x > 0.0 {
            1.0
        } else if x < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    let mut out = *tau;
    for i in 0..M {
        let f = &friction[i];
        out[i] += f.kv * qd_arm[i];
        if qd_arm[i].abs() > rest {
            out[i] += f.ks * sign(qd_arm[i]);
        } else {
            out[i] += f.kl * sign(tau[i]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn viscous_coulomb_and_stiction_by_hand() {
        let f = [Friction {
            kv: 0.1,
            ks: 0.5,
            kl: 0.8,
        }; 3];
        // Moving: τ + k_v q̇ + k_s sign(q̇); at rest: τ + k_l sign(τ).
        let out = friction_compensation(&[1.0, 1.0, -2.0], &[2.0, -0.001, 0.0], &f, 0.01);
        assert_eq!(out, [1.0 + 0.2 + 0.5, 1.0 - 0.0001 + 0.8, -2.0 - 0.8]);
    }
}
