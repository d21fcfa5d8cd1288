//! The null-space posture law: with no null-space reference of its own, the controller pulls
//! the arm towards a rest posture through the null space of (3.4), `φ̇ = K_r (q_rest − q)` on
//! the arm joints. Only the arm's: a posture on the platform's coordinates would pin the
//! platform to a place in the world.

use crate::NullReference;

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

    /// The null-space reference of (3.4) at `q`, `qd` for a robot whose first `p` coordinates
    /// are the platform's: `φ̇ = K_r (q_rest − q)` and `φ̈ = −K_r q̇` on the arm joints, zero on
    /// the platform's.
    #[must_use]
    pub fn reference(&self, p: usize, q: &[f64; N], qd: &[f64; N]) -> NullReference<N> {
        let mut r = NullReference {
            phid: [0.0; N],
            phidd: [0.0; N],
        };
        for i in p..N {
            r.phid[i] = self.gain * (self.rest[i] - q[i]);
            r.phidd[i] = -self.gain * qd[i];
        }
        r
    }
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
    fn the_reference_is_the_rest_error_on_the_arm_only() {
        let posture = Posture {
            gain: 2.0,
            rest: [9.0, 0.5, -1.0],
        };
        let r = posture.reference(1, &[3.0, 0.0, 0.0], &[1.0, 0.25, -0.5]);
        assert_eq!(r.phid, [0.0, 1.0, -2.0]);
        assert_eq!(r.phidd, [0.0, -0.5, 1.0]);
        assert_eq!(
            Posture::<3>::OFF.reference(1, &[1.0; 3], &[1.0; 3]).phid,
            [0.0; 3]
        );
    }
}
