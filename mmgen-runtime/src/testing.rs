//! A hand-written model for the runtime's own tests, and a small deterministic random source.
//!
//! [`CartArm`]: a cart sliding along world x (prismatic q1, m) carrying a two-link arm that
//! turns in the vertical x–z plane (revolute q2, q3, rad, relative angles, zero along +x),
//! gravity 9.81 m/s² along −z, the task the tip's (x, z). Its H, C q̇ and g are the textbook
//! ones, derived by hand from the kinetic and potential energy (not by mmgen):
//!
//! - link i: mass mᵢ, length lᵢ, centre of mass at lcᵢ along the link, inertia Iᵢ about it;
//! - `H11 = m0 + m1 + m2`, `H12 = −(m1 lc1 + m2 l1) s2 − m2 lc2 s23`, `H13 = −m2 lc2 s23`,
//!   `H22 = I1 + I2 + m1 lc1² + m2 (l1² + lc2² + 2 l1 lc2 c3)`, `H23 = I2 + m2 (lc2² + l1 lc2 c3)`,
//!   `H33 = I2 + m2 lc2²` (s2 = sin q2, s23 = sin(q2 + q3), …);
//! - `C q̇ = (−(m1 lc1 + m2 l1) c2 q̇2² − m2 lc2 c23 (q̇2 + q̇3)², −h (2 q̇2 q̇3 + q̇3²), h q̇2²)`
//!   with `h = m2 l1 lc2 s3`;
//! - `g = (0, (m1 lc1 + m2 l1) g0 c2 + m2 lc2 g0 c23, m2 lc2 g0 c23)`;
//! - limits for the safe hold: positions `[−11, 12]` m, `[−10.5, 10.75]` rad,
//!   `[−10.25, 10.5]` rad; speeds 12 m/s, 10.5 rad/s, 11 rad/s; the cart's acceleration
//!   2.5 m/s².

use crate::{Config, Hold, Model, WeightLaw, Weighting};

/// A linear congruential generator (Knuth's MMIX constants): deterministic test data.
pub(crate) struct Rng(u64);

impl Rng {
    pub(crate) fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// Uniform in `[lo, hi)`.
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }

    pub(crate) fn array<const K: usize>(&mut self, lo: f64, hi: f64) -> [f64; K] {
        core::array::from_fn(|_| self.uniform(lo, hi))
    }
}

/// The controller configuration of the tests on [`CartArm`]: critically damped task gains
/// (K_d² = 4 K_p, ω = 10 /s), the thesis's weight, the default hold.
pub(crate) fn config() -> Config<3, 2> {
    Config {
        kp: [100.0, 100.0],
        kd: [20.0, 20.0],
        kn: [5.0; 3],
        weight: WeightLaw {
            a: 2.0,
            b: 1.0,
            c: 1.0,
        },
        weighting: Weighting::Thesis,
        singular_threshold: 1e-4,
        impedance: None,
        posture: crate::Posture::OFF,
        heading: crate::Heading::OFF,
        hold: Hold::DEFAULT,
        limits: crate::Limits::OFF,
        payload: None,
    }
}

const M0: f64 = 20.0;
const M1: f64 = 2.0;
const M2: f64 = 1.5;
const L1: f64 = 0.6;
const L2: f64 = 0.5;
const LC1: f64 = 0.3;
const LC2: f64 = 0.2;
const I1: f64 = 0.06;
const I2: f64 = 0.03;
const G0: f64 = 9.81;

/// The cart with its 2R arm at one configuration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct CartArm {
    q: [f64; 3],
    s2: f64,
    c2: f64,
    s3: f64,
    c3: f64,
    s23: f64,
    c23: f64,
}

impl Model<3, 1, 2, 2> for CartArm {
    type Pose = [f64; 2];
    type PlatformCommand = [f64; 1];
    type Parameters = ();

    // Wide enough for every random state the other tests draw (|q| ≤ 10, |q̇| ≤ 20 within
    // twice the speed limits), and different per joint and side, so that a test of the safe
    // hold sees which limit was used.
    const LOWER_LIMITS: [f64; 3] = [-11.0, -10.5, -10.25];
    const UPPER_LIMITS: [f64; 3] = [12.0, 10.75, 10.5];
    const VELOCITY_LIMITS: [f64; 3] = [12.0, 10.5, 11.0];
    const ACCELERATION_LIMITS: [f64; 3] = [2.5, 40.0, 50.0];

    fn platform_command_rate(&self, qdd: &[f64; 3]) -> [f64; 1] {
        [qdd[0]]
    }

    fn new(q: &[f64; 3]) -> Self {
        let (s2, c2) = q[1].sin_cos();
        let (s3, c3) = q[2].sin_cos();
        let (s23, c23) = (q[1] + q[2]).sin_cos();
        Self {
            q: *q,
            s2,
            c2,
            s3,
            c3,
            s23,
            c23,
        }
    }

    fn q(&self) -> &[f64; 3] {
        &self.q
    }

    fn pose(&self) -> [f64; 2] {
        [
            self.q[0] + L1 * self.c2 + L2 * self.c23,
            L1 * self.s2 + L2 * self.s23,
        ]
    }

    fn task_error(reference: &[f64; 2], pose: &[f64; 2]) -> [f64; 2] {
        [reference[0] - pose[0], reference[1] - pose[1]]
    }

    fn jacobian(&self) -> [[f64; 3]; 2] {
        [
            [1.0, -L1 * self.s2 - L2 * self.s23, -L2 * self.s23],
            [0.0, L1 * self.c2 + L2 * self.c23, L2 * self.c23],
        ]
    }

    fn jacobian_dot(&self, qd: &[f64; 3]) -> [[f64; 3]; 2] {
        let w23 = qd[1] + qd[2];
        [
            [
                0.0,
                -L1 * self.c2 * qd[1] - L2 * self.c23 * w23,
                -L2 * self.c23 * w23,
            ],
            [
                0.0,
                -L1 * self.s2 * qd[1] - L2 * self.s23 * w23,
                -L2 * self.s23 * w23,
            ],
        ]
    }

    fn jacobian_dot_qd(&self, qd: &[f64; 3]) -> [f64; 2] {
        let w23 = qd[1] + qd[2];
        [
            -L1 * self.c2 * qd[1] * qd[1] - L2 * self.c23 * w23 * w23,
            -L1 * self.s2 * qd[1] * qd[1] - L2 * self.s23 * w23 * w23,
        ]
    }

    // The arm base is the cart's pivot, (q1, 0).
    fn reach(&self) -> [f64; 2] {
        let x = self.pose();
        [x[0] - self.q[0], x[1]]
    }

    fn reach_jacobian(&self) -> [[f64; 3]; 2] {
        let mut j = self.jacobian();
        j[0][0] = 0.0;
        j
    }

    fn reach_dot_qd(&self, qd: &[f64; 3]) -> [f64; 2] {
        self.jacobian_dot_qd(qd)
    }

    fn mass_matrix(&self) -> [[f64; 3]; 3] {
        let h12 = -(M1 * LC1 + M2 * L1) * self.s2 - M2 * LC2 * self.s23;
        let h13 = -M2 * LC2 * self.s23;
        let h22 = I1 + I2 + M1 * LC1 * LC1 + M2 * (L1 * L1 + LC2 * LC2 + 2.0 * L1 * LC2 * self.c3);
        let h23 = I2 + M2 * (LC2 * LC2 + L1 * LC2 * self.c3);
        let h33 = I2 + M2 * LC2 * LC2;
        [[M0 + M1 + M2, h12, h13], [h12, h22, h23], [h13, h23, h33]]
    }

    fn mass_matrix_dot(&self, qd: &[f64; 3]) -> [[f64; 3]; 3] {
        let w23 = qd[1] + qd[2];
        let h12 = -(M1 * LC1 + M2 * L1) * self.c2 * qd[1] - M2 * LC2 * self.c23 * w23;
        let h13 = -M2 * LC2 * self.c23 * w23;
        let h22 = -2.0 * M2 * L1 * LC2 * self.s3 * qd[2];
        let h23 = -M2 * L1 * LC2 * self.s3 * qd[2];
        [[0.0, h12, h13], [h12, h22, h23], [h13, h23, 0.0]]
    }

    fn coriolis_qd(&self, qd: &[f64; 3]) -> [f64; 3] {
        let w23 = qd[1] + qd[2];
        let h = M2 * L1 * LC2 * self.s3;
        [
            -(M1 * LC1 + M2 * L1) * self.c2 * qd[1] * qd[1] - M2 * LC2 * self.c23 * w23 * w23,
            -h * (2.0 * qd[1] * qd[2] + qd[2] * qd[2]),
            h * qd[1] * qd[1],
        ]
    }

    fn gravity(&self) -> [f64; 3] {
        let g3 = M2 * LC2 * G0 * self.c23;
        [0.0, (M1 * LC1 + M2 * L1) * G0 * self.c2 + g3, g3]
    }

    fn h_m(&self) -> [[f64; 2]; 2] {
        let h = self.mass_matrix();
        [[h[1][1], h[1][2]], [h[2][1], h[2][2]]]
    }

    fn arm_torque(&self, qd: &[f64; 3], qdd: &[f64; 3]) -> [f64; 2] {
        let (h, c, g) = (self.mass_matrix(), self.coriolis_qd(qd), self.gravity());
        core::array::from_fn(|i| {
            (0..3).map(|k| h[1 + i][k] * qdd[k]).sum::<f64>() + c[1 + i] + g[1 + i]
        })
    }
}

/// Forward dynamics of the cart-arm: `H q̈ = τ − C q̇ − g`, by nalgebra's LU.
pub(crate) fn forward_dynamics(q: &[f64; 3], qd: &[f64; 3], tau: &[f64; 3]) -> [f64; 3] {
    let m = CartArm::new(q);
    let (h, c, g) = (m.mass_matrix(), m.coriolis_qd(qd), m.gravity());
    let a = nalgebra::SMatrix::<f64, 3, 3>::from_fn(|r, k| h[r][k]);
    let b = nalgebra::SVector::<f64, 3>::from_fn(|r, _| tau[r] - c[r] - g[r]);
    let x = a.lu().solve(&b).expect("H is positive definite");
    [x[0], x[1], x[2]]
}

#[cfg(test)]
mod tests {
    //! The hand-written model's pieces against each other: J and J̇ against finite differences
    //! of the pose, Ḣ against finite differences of H, and H, C q̇, g together against the
    //! energy balance of the free motion, which a wrong term breaks.
    use super::*;

    #[test]
    fn jacobian_and_its_derivative_match_finite_differences() {
        let mut rng = Rng::new(1);
        for _ in 0..50 {
            let q: [f64; 3] = rng.array(-2.0, 2.0);
            let qd: [f64; 3] = rng.array(-1.0, 1.0);
            let m = CartArm::new(&q);
            let (j, jd) = (m.jacobian(), m.jacobian_dot(&qd));
            let h = 1e-6;
            for c in 0..3 {
                let (mut qp, mut qm) = (q, q);
                qp[c] += h;
                qm[c] -= h;
                let (xp, xm) = (CartArm::new(&qp).pose(), CartArm::new(&qm).pose());
                for r in 0..2 {
                    assert!(((xp[r] - xm[r]) / (2.0 * h) - j[r][c]).abs() < 1e-8);
                }
            }
            // J̇ = d/dt J along q̇.
            let step: [f64; 3] = core::array::from_fn(|i| q[i] + h * qd[i]);
            let back: [f64; 3] = core::array::from_fn(|i| q[i] - h * qd[i]);
            let (jp, jm) = (
                CartArm::new(&step).jacobian(),
                CartArm::new(&back).jacobian(),
            );
            let jdqd = m.jacobian_dot_qd(&qd);
            for r in 0..2 {
                let mut product = 0.0;
                for c in 0..3 {
                    assert!(((jp[r][c] - jm[r][c]) / (2.0 * h) - jd[r][c]).abs() < 1e-8);
                    product += jd[r][c] * qd[c];
                }
                assert!((product - jdqd[r]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn the_free_motion_conserves_energy() {
        // E = ½ q̇ᵀ H q̇ + V with V = (m1 lc1 s2 + m2 (l1 s2 + lc2 s23)) g0: constant without
        // torques if H, C q̇ and g belong together. RK4 at 0.1 ms over 2 s.
        let energy = |q: &[f64; 3], qd: &[f64; 3]| {
            let m = CartArm::new(q);
            let h = m.mass_matrix();
            let kinetic: f64 = (0..3)
                .map(|i| (0..3).map(|k| 0.5 * qd[i] * h[i][k] * qd[k]).sum::<f64>())
                .sum();
            let (s2, s23) = (q[1].sin(), (q[1] + q[2]).sin());
            kinetic + (M1 * LC1 * s2 + M2 * (L1 * s2 + LC2 * s23)) * G0
        };
        let (mut q, mut qd) = ([0.0, 0.4, -0.7], [0.3, 1.0, -2.0]);
        let e0 = energy(&q, &qd);
        let dt = 1e-4;
        let f = |q: &[f64; 3], qd: &[f64; 3]| forward_dynamics(q, qd, &[0.0; 3]);
        for _ in 0..20_000 {
            let axpy = |x: &[f64; 3], y: &[f64; 3], s: f64| -> [f64; 3] {
                core::array::from_fn(|i| x[i] + s * y[i])
            };
            let (k1q, k1v) = (qd, f(&q, &qd));
            let (k2q, k2v) = (
                axpy(&qd, &k1v, dt / 2.0),
                f(&axpy(&q, &k1q, dt / 2.0), &axpy(&qd, &k1v, dt / 2.0)),
            );
            let (k3q, k3v) = (
                axpy(&qd, &k2v, dt / 2.0),
                f(&axpy(&q, &k2q, dt / 2.0), &axpy(&qd, &k2v, dt / 2.0)),
            );
            let (k4q, k4v) = (
                axpy(&qd, &k3v, dt),
                f(&axpy(&q, &k3q, dt), &axpy(&qd, &k3v, dt)),
            );
            q = core::array::from_fn(|i| {
                q[i] + dt / 6.0 * (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i])
            });
            qd = core::array::from_fn(|i| {
                qd[i] + dt / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i])
            });
        }
        assert!(
            (energy(&q, &qd) - e0).abs() < 1e-8 * e0.abs().max(1.0),
            "{} vs {e0}",
            energy(&q, &qd)
        );
    }

    #[test]
    fn coriolis_is_the_lagrangian_of_the_mass_matrix() {
        // C q̇ = Ḣ q̇ − ½ ∂(q̇ᵀ H q̇)/∂q (2.5), with both derivatives of H by central differences:
        // this fixes every component of C q̇, including those orthogonal to q̇ that the energy
        // balance cannot see.
        let mut rng = Rng::new(4);
        for _ in 0..50 {
            let (q, qd): ([f64; 3], [f64; 3]) = (rng.array(-2.0, 2.0), rng.array(-1.0, 1.0));
            let h = 1e-6;
            let at =
                |dq: [f64; 3]| CartArm::new(&core::array::from_fn(|i| q[i] + dq[i])).mass_matrix();
            let quad = |m: &[[f64; 3]; 3]| {
                (0..3)
                    .map(|i| (0..3).map(|k| qd[i] * m[i][k] * qd[k]).sum::<f64>())
                    .sum::<f64>()
            };
            let (hp, hm) = (
                at(core::array::from_fn(|i| h * qd[i])),
                at(core::array::from_fn(|i| -h * qd[i])),
            );
            let cqd = CartArm::new(&q).coriolis_qd(&qd);
            for r in 0..3 {
                let h_dot_qd: f64 = (0..3)
                    .map(|k| (hp[r][k] - hm[r][k]) / (2.0 * h) * qd[k])
                    .sum();
                let mut e = [0.0; 3];
                e[r] = h;
                let grad = (quad(&at(e)) - quad(&at(core::array::from_fn(|i| -e[i])))) / (2.0 * h);
                let expected = h_dot_qd - 0.5 * grad;
                assert!(
                    (cqd[r] - expected).abs() < 1e-7,
                    "row {r}: {} vs {expected}",
                    cqd[r]
                );
            }
        }
    }

    #[test]
    fn mass_matrix_dot_is_the_derivative_along_qd() {
        let mut rng = Rng::new(2);
        let (q, qd): ([f64; 3], [f64; 3]) = (rng.array(-2.0, 2.0), rng.array(-1.0, 1.0));
        let h = 1e-6;
        let (hp, hm) = (
            CartArm::new(&core::array::from_fn(|i| q[i] + h * qd[i])).mass_matrix(),
            CartArm::new(&core::array::from_fn(|i| q[i] - h * qd[i])).mass_matrix(),
        );
        let hd = CartArm::new(&q).mass_matrix_dot(&qd);
        for r in 0..3 {
            for c in 0..3 {
                assert!(((hp[r][c] - hm[r][c]) / (2.0 * h) - hd[r][c]).abs() < 1e-8);
            }
        }
    }
}
