//! The null-space posture law: with no null-space reference of its own, the controller takes
//! the arm to a rest posture through the null space of (3.2) while the task stays exact. Only
//! the arm's joints have a rest: a posture on the platform's coordinates would pin the
//! platform to a place in the world. The arm's return is a secondary joint acceleration
//! (critically damped at the rate K_r), the platform takes up the task in its place, and N
//! projects the two, so `J q̈ + J̇ q̇ = ẍ_c` holds exactly whatever the posture asks.
//!
//! A velocity-level reference φ̇ = K_r (q_rest − q) through (3.4) is too weak under the thesis's
//! weight (4.2): the weighted inverse keeps handing the light arm its share of the task
//! velocity, and a first-order pull back leaves a deviation of about that share over K_r
//! (1.4 rad on the chapter-5 circle at K_r = 10 /s).

/// The posture law's gain and rest posture. Indexed like `q`; the platform's P first entries
/// of `rest` are not used.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Posture<const N: usize> {
    /// K_r, 1/s: the rate at which the null-space motion closes the distance to the rest
    /// posture. Zero turns the law off.
    pub gain: f64,
    /// q_rest, rad or m, indexed like q (the platform's entries unused).
    #[cfg_attr(feature = "serde", serde(with = "crate::serde_array"))]
    pub rest: [f64; N],
}

impl<const N: usize> Posture<N> {
    /// No posture law: the null-space reference is zero, as in the thesis's chapter 5.
    pub const OFF: Self = Self {
        gain: 0.0,
        rest: [0.0; N],
    };

    /// The secondary joint acceleration q̈* the controller projects into the null space,
    /// `q̈ = J#u + N(q̈* − J#u)` (u = ẍ_c − J̇ q̇, so the task is exact whatever q̈*): the arm
    /// returns to its rest critically damped at the rate K_r,
    /// `q̈*_m = K_r² (q_rest − q)_m − 2 K_r q̇_m`, and the platform takes what remains of the
    /// task, `q̈*_p = J_p⁺ (u − J_m q̈*_m) − (I − J_p⁺ J_p) K_n q̇_p` (least squares, its own
    /// null-space motion damped by K_n). Where the platform can realise the task alone
    /// (J_p of full row rank, a planar task) N passes q̈* whole and the arm follows its law
    /// exactly; otherwise (a pose task on a 3-coordinate base) as nearly as the null space
    /// allows in the metric W of (3.6).
    ///
    /// For a differential drive (velocities `(v, ω, v⊥, q̇_m)`,
    /// [`Differential`](crate::Differential)) `turning` is the [`Heading`](crate::Heading)
    /// law's `ω̇*`: the platform's secondary is then `(v̇*, ω̇*, 0)`, with `v̇*` the forward
    /// column's least-squares share of `u − J_m q̈*_m − J_ω ω̇*`; with the posture law off
    /// (K_r = 0) the arm's secondary is the damping `−K_n q̇_m`.
    #[must_use]
    pub fn acceleration<const P: usize, const T: usize>(
        &self,
        j: &[[f64; N]; T],
        u: &[f64; T],
        q: &[f64; N],
        qd: &[f64; N],
        kn: &[f64; N],
        turning: Option<f64>,
    ) -> [f64; N] {
        let k = self.gain;
        let mut out = [0.0; N];
        for i in P..N {
            out[i] = k * k * (self.rest[i] - q[i]) - 2.0 * k * qd[i];
        }
        if P == 0 {
            return out;
        }
        if let Some(omega_dd) = turning.filter(|_| P >= 2) {
            if k == 0.0 {
                // The posture law off: the arm's null-space motion damped, as by (3.4) with
                // φ̇ = 0.
                for i in P..N {
                    out[i] = -kn[i] * qd[i];
                }
            }
            out[1] = omega_dd;
            let rest_of_task = crate::linalg::sub(u, &crate::linalg::mat_vec(j, &out));
            let (mut num, mut den) = (0.0, 0.0);
            for (row, r) in j.iter().zip(&rest_of_task) {
                num += row[0] * r;
                den += row[0] * row[0];
            }
            out[0] = if den > 0.0 { num / den } else { 0.0 };
            return out;
        }
        // What the platform must do: u − J_m q̈*_m (out's platform entries are still zero).
        let rest_of_task = crate::linalg::sub(u, &crate::linalg::mat_vec(j, &out));
        let pinv = platform_pinv::<N, P, T>(j);
        let qdd_p: [f64; P] = core::array::from_fn(|r| crate::linalg::dot(&pinv[r], &rest_of_task));
        // (I − J_p⁺ J_p)(−K_n q̇_p): damping of the platform's motion the task does not see.
        let damp: [f64; P] = core::array::from_fn(|i| -kn[i] * qd[i]);
        let seen: [f64; T] = core::array::from_fn(|r| (0..P).map(|c| j[r][c] * damp[c]).sum());
        for i in 0..P {
            out[i] = qdd_p[i] + damp[i] - crate::linalg::dot(&pinv[i], &seen);
        }
        out
    }
}

/// `J_p⁺ = (J_pᵀ J_p + δ)⁻¹ J_pᵀ`, P × T, of the platform's columns of `j`: least squares,
/// damped where J_pᵀ J_p is singular (more platform coordinates than the task has rows).
fn platform_pinv<const N: usize, const P: usize, const T: usize>(
    j: &[[f64; N]; T],
) -> [[f64; T]; P] {
    let mut a = [[0.0; P]; P];
    for r in 0..P {
        for c in 0..P {
            a[r][c] = (0..T).map(|k| j[k][r] * j[k][c]).sum();
        }
    }
    let (a_inv, _) = crate::linalg::damped_inverse(&a, crate::DEFAULT_SINGULAR_THRESHOLD);
    core::array::from_fn(|r| core::array::from_fn(|c| (0..P).map(|k| a_inv[r][k] * j[c][k]).sum()))
}

/// [`Posture::OFF`].
impl<const N: usize> Default for Posture<N> {
    fn default() -> Self {
        Self::OFF
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_arm_returns_to_rest_and_the_platform_takes_the_task() {
        let posture = Posture {
            gain: 2.0,
            rest: [9.0, 0.5, -1.0],
        };
        // A cart along x carrying two joints; one task row, x, with the cart's column 1.
        let j = [[1.0, 0.5, 0.3]];
        let (q, qd) = ([3.0, 0.0, 0.0], [0.2, 0.25, -0.5]);
        let a = posture.acceleration::<1, 1>(&j, &[0.7], &q, &qd, &[5.0; 3], None);
        // Arm: K_r² (rest − q) − 2 K_r q̇ = 4·0.5 − 4·0.25 = 1 and 4·(−1) + 4·0.5 = −2.
        assert_eq!(&a[1..], &[1.0, -2.0]);
        // Cart: the task's 0.7 less the arm's 0.5·1 + 0.3·(−2) = −0.1, so 0.8 (J_p = 1, no
        // task-free platform motion to damp).
        assert!((a[0] - 0.8).abs() < 1e-12, "{a:?}");
        let x: f64 = (0..3).map(|k| j[0][k] * a[k]).sum();
        assert!((x - 0.7).abs() < 1e-12);
    }

    #[test]
    fn with_a_heading_the_drive_turns_as_asked_and_rolls_the_least_squares_share() {
        // A differential drive (v, ω, v⊥) with two arm joints; two task rows.
        let posture = Posture {
            gain: 2.0,
            rest: [0.0, 0.0, 0.0, 0.5, -1.0],
        };
        let j = [[1.0, 0.2, 0.0, 0.5, 0.3], [0.0, 0.8, 0.0, 0.1, -0.4]];
        let (q, qd) = ([0.0; 5], [0.3, 0.1, 0.0, 0.25, -0.5]);
        let a = posture.acceleration::<3, 2>(&j, &[0.7, -0.2], &q, &qd, &[5.0; 5], Some(0.7));
        // Arm as without the heading: 1 and −2. ω̇ = 0.7 as asked; the slot 0. v̇: the v column
        // (1, 0) against what is left, u − J (0, 0.7, 0, 1, −2) = (0.7 − 0.04, −0.2 − 1.46),
        // so 0.66.
        let want = [0.66, 0.7, 0.0, 1.0, -2.0];
        assert!(
            a.iter().zip(&want).all(|(x, y)| (x - y).abs() < 1e-12),
            "{a:?}"
        );
        // The posture law off: the arm damped, −K_n q̇_m = (−1.25, 2.5); v̇ then
        // 0.7 − (0.14 − 0.625 + 0.75) = 0.435.
        let off = Posture {
            gain: 0.0,
            ..posture
        };
        let a = off.acceleration::<3, 2>(&j, &[0.7, -0.2], &q, &qd, &[5.0; 5], Some(0.7));
        let want = [0.435, 0.7, 0.0, -1.25, 2.5];
        assert!(
            a.iter().zip(&want).all(|(x, y)| (x - y).abs() < 1e-12),
            "{a:?}"
        );
    }
}
