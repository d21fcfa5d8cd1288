//! The combined velocity/torque controller of chapter 3, (3.2)–(3.8), with the weighted
//! generalised inverse (3.5)–(3.6), the arm weight of (4.2)–(4.3), and the two baselines of
//! chapter 5: velocity control (5.1) and full torque control (5.2).
//!
//! Fixed sizes, no allocation, no panics: every loop runs over the compile-time dimensions,
//! a near-singular `J W⁻¹ Jᵀ` is damped rather than inverted (and reported in [`Status`]), and
//! finite inputs give finite outputs.

// Matrix algorithms read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use super::math;
use super::{M, N, P, State, TASK};

/// The arm weight law `k = (a l² + b)(arctan(c l̇)/(π/2) + 1)` of (4.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WeightLaw {
    /// a, 1/m².
    pub a: f64,
    /// b (> 0).
    pub b: f64,
    /// c, s/m.
    pub c: f64,
}

impl WeightLaw {
    /// `k(l, l̇)` with its partial derivatives `∂k/∂l` and `∂k/∂l̇` (for `k̇` in `Ẇ`).
    #[must_use]
    pub fn k(&self, l: f64, l_dot: f64) -> (f64, f64, f64) {
        let half_pi = core::f64::consts::FRAC_PI_2;
        let speed = math::atan(self.c * l_dot) / half_pi + 1.0;
        let distance = self.a * l * l + self.b;
        let d_speed = self.c / (1.0 + self.c * self.c * l_dot * l_dot) / half_pi;
        (distance * speed, 2.0 * self.a * l * speed, distance * d_speed)
    }
}

/// Which weight the generalised inverse (3.5) uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Weighting {
    /// `W = [H_p H_mp; H_pm k·H_m]` (4.2), with the printed `k·H_p` read as the arm block.
    Thesis,
    /// `W⁻¹ = [0 0; 0 H_m⁻¹]` (3.19): dynamically consistent, platform and arm decoupled;
    /// for analysis (a tip force then causes no null-space acceleration, (3.17)).
    DynamicallyConsistent,
}

/// Controller configuration; [`Config::default`] holds the description's values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Task stiffness K_p of (3.3), diagonal, 1/s².
    pub kp: [f64; TASK],
    /// Task damping K_d of (3.3), diagonal, 1/s.
    pub kd: [f64; TASK],
    /// Null-space gain K_n of (3.4), diagonal (3.2.2), 1/s.
    pub kn: [f64; N],
    /// The arm weight law (4.3).
    pub weight: WeightLaw,
    /// The weight of the generalised inverse.
    pub weighting: Weighting,
    /// `J W⁻¹ Jᵀ` counts as singular when its smallest Cholesky pivot² falls below this
    /// fraction of its trace; it is then damped by that amount.
    pub singular_threshold: f64,
    /// Configuration-independent impedance (3.2.2): when set, `K_d = M_m⁻¹ D` and
    /// `K_p = M_m⁻¹ K` with `M_m = (J_m H_m⁻¹ J_mᵀ)⁻¹`, replacing `kp` and `kd`.
    pub impedance: Option<Impedance>,
}

/// Desired task-space stiffness and damping of (3.2.2), diagonal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impedance {
    /// K, N/m.
    pub stiffness: [f64; TASK],
    /// D, N·s/m.
    pub damping: [f64; TASK],
}

/// The task reference: position, velocity, acceleration (m, m/s, m/s²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// r.
    pub r: [f64; TASK],
    /// ṙ.
    pub rd: [f64; TASK],
    /// r̈.
    pub rdd: [f64; TASK],
}

/// The null-space reference φ, φ̇, φ̈ of (3.4), joint coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NullReference {
    /// φ̇ (rad/s or m/s per joint); (3.4) needs only the velocity and acceleration.
    pub phid: [f64; N],
    /// φ̈.
    pub phidd: [f64; N],
}

/// What a controller step found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Status {
    /// `J W⁻¹ Jᵀ` was near singular (a lower bound of its smallest eigenvalue fell below
    /// `singular_threshold` times its trace) and was damped.
    pub singular: bool,
    /// The arm weight k of (4.3) made W indefinite (k below the bound set by the
    /// platform–arm coupling); W = H (k = 1) was used instead.
    pub weight_clamped: bool,
    /// The arm weight k used.
    pub k: f64,
}

/// One step's commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    /// The platform's velocity reference q̇_pc (3.7).
    pub platform_velocity: [f64; P],
    /// The arm torques τ_mc (3.8).
    pub arm_torque: [f64; M],
    /// The commanded joint acceleration q̈_c (3.2).
    pub acceleration: [f64; N],
    /// Diagnostics.
    pub status: Status,
}

fn mat_vec<const R: usize, const C: usize>(a: &[[f64; C]; R], v: &[f64; C]) -> [f64; R] {
    let mut out = [0.0; R];
    for (o, row) in out.iter_mut().zip(a) {
        *o = row.iter().zip(v).map(|(x, y)| x * y).sum();
    }
    out
}

fn mat_t_vec<const R: usize, const C: usize>(a: &[[f64; C]; R], v: &[f64; R]) -> [f64; C] {
    let mut out = [0.0; C];
    for (row, x) in a.iter().zip(v) {
        for (o, y) in out.iter_mut().zip(row) {
            *o += y * x;
        }
    }
    out
}

fn add<const K: usize>(a: &[f64; K], b: &[f64; K]) -> [f64; K] {
    let mut out = *a;
    for (o, y) in out.iter_mut().zip(b) {
        *o += y;
    }
    out
}

fn sub<const K: usize>(a: &[f64; K], b: &[f64; K]) -> [f64; K] {
    let mut out = *a;
    for (o, y) in out.iter_mut().zip(b) {
        *o -= y;
    }
    out
}

/// The Cholesky factor L (A = L Lᵀ) of a symmetric matrix, with `shift` added to its
/// diagonal; `None` when a pivot is not positive.
fn cholesky<const K: usize>(a: &[[f64; K]; K], shift: f64) -> Option<[[f64; K]; K]> {
    let mut l = [[0.0; K]; K];
    for i in 0..K {
        for j in 0..=i {
            let mut s = a[i][j] + if i == j { shift } else { 0.0 };
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                if s.is_nan() || s <= 0.0 {
                    return None;
                }
                l[i][i] = math::sqrt(s);
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    Some(l)
}

/// `A⁻¹ b` from A's Cholesky factor.
fn cholesky_solve<const K: usize>(l: &[[f64; K]; K], b: &[f64; K]) -> [f64; K] {
    let mut y = *b;
    for i in 0..K {
        for k in 0..i {
            y[i] -= l[i][k] * y[k];
        }
        y[i] /= l[i][i];
    }
    for i in (0..K).rev() {
        for k in i + 1..K {
            y[i] -= l[k][i] * y[k];
        }
        y[i] /= l[i][i];
    }
    y
}

/// `A⁻¹` from A's Cholesky factor.
fn cholesky_inverse<const K: usize>(l: &[[f64; K]; K]) -> [[f64; K]; K] {
    let mut inv = [[0.0; K]; K];
    for j in 0..K {
        let mut e = [0.0; K];
        e[j] = 1.0;
        let column = cholesky_solve(l, &e);
        for i in 0..K {
            inv[i][j] = column[i];
        }
    }
    inv
}

/// The inverse of `J W⁻¹ Jᵀ`, damped smoothly near singularity. `μ = det / trace^(K−1)` is a
/// lower bound of the smallest eigenvalue (the others are at most the trace); below
/// `ε·trace` the matrix is damped by `δ = ε·trace·(1 − μ/(ε·trace))²`, which rises from 0 at
/// the threshold to `ε·trace` at a singularity, so the command does not jump.
fn damped_inverse<const K: usize>(a: &[[f64; K]; K], threshold: f64) -> ([[f64; K]; K], bool) {
    let trace: f64 = (0..K).map(|i| a[i][i]).sum();
    let scale = threshold * trace.abs().max(f64::MIN_POSITIVE);
    let lower_bound = match cholesky(a, 0.0) {
        Some(l) => {
            let det: f64 = (0..K).map(|i| l[i][i] * l[i][i]).product();
            let mut others = 1.0;
            for _ in 1..K {
                others *= trace;
            }
            det / others
        }
        None => 0.0,
    };
    let delta = if lower_bound >= scale {
        0.0
    } else {
        let r = 1.0 - lower_bound / scale;
        scale * r * r
    };
    match cholesky(a, delta) {
        Some(l) => (cholesky_inverse(&l), delta > 0.0),
        None => ([[0.0; K]; K], true),
    }
}

/// The weighted generalised inverse and its ingredients at one state.
/// `W⁻¹` as a Cholesky factor, applied by two triangular solves (as cheap as a product with
/// an explicit inverse, without forming it).
// Stack-only (no allocator to box into); the enum lives for one control step.
#[allow(clippy::large_enum_variant)]
enum WeightInverse {
    /// `W = L Lᵀ` (4.2).
    Full([[f64; N]; N]),
    /// `W⁻¹ = [0 0; 0 H_m⁻¹]` with `H_m = L Lᵀ` (3.19).
    Arm([[f64; M]; M]),
    /// The factorisation failed (a non-finite state): `W⁻¹` taken as zero.
    Zero,
}

impl WeightInverse {
    fn apply(&self, v: &[f64; N]) -> [f64; N] {
        match self {
            WeightInverse::Full(l) => cholesky_solve(l, v),
            WeightInverse::Arm(l) => {
                let mut arm = [0.0; M];
                arm.copy_from_slice(&v[P..]);
                let mut out = [0.0; N];
                out[P..].copy_from_slice(&cholesky_solve(l, &arm));
                out
            }
            WeightInverse::Zero => [0.0; N],
        }
    }
}

struct Inverse {
    w_inv: WeightInverse,
    /// `W⁻¹ Jᵀ`, N × TASK, used by every product below.
    w_inv_jt: [[f64; TASK]; N],
    /// The `Y` of `d/dt W⁻¹ = −W⁻¹ Y W⁻¹`: `Ẇ` (or `Ḣ_m`'s block for (3.19)), applied on
    /// demand rather than formed as a product.
    w_dot: [[f64; N]; N],
    a_inv: [[f64; TASK]; TASK],
    j: [[f64; N]; TASK],
    j_dot: [[f64; N]; TASK],
    status: Status,
}

impl Inverse {
    fn new(config: &Config, state: &State, qd: &[f64; N]) -> Self {
        let j = state.jacobian();
        let j_dot = state.jacobian_dot(qd);
        let h = state.mass_matrix();
        let h_dot = state.mass_matrix_dot(qd);
        // The weight law's distance arm base → tip and its rate, (4.3).
        let (tip, base) = (state.forward_kinematics(), state.arm_base());
        let d = sub(&tip, &base);
        let l = math::sqrt(d.iter().map(|x| x * x).sum());
        let rel_j: [[f64; N]; TASK] = {
            let jb = state.arm_base_jacobian();
            let mut out = j;
            for (o, b) in out.iter_mut().zip(&jb) {
                *o = sub(o, b);
            }
            out
        };
        let d_dot = mat_vec(&rel_j, qd);
        // d̈ and l̈ without the q̈ terms (as J̇ q̇ is the q̈-free part of ẍ): the weight's
        // dependence on l̇ then enters Ẇ like everything else, exactly along q̈ = 0.
        let d_ddot = sub(&state.jacobian_dot_qd(qd), &state.arm_base_dot_qd(qd));
        let dot = |a: &[f64; TASK], b: &[f64; TASK]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        let (l_dot, l_ddot) = if l > 0.0 {
            let l_dot = dot(&d, &d_dot) / l;
            (l_dot, (dot(&d_dot, &d_dot) + dot(&d, &d_ddot) - l_dot * l_dot) / l)
        } else {
            (0.0, 0.0)
        };
        let (k, dk_dl, dk_dl_dot) = config.weight.k(l, l_dot);
        let k_dot = dk_dl * l_dot + dk_dl_dot * l_ddot;
        let (w_inv, w_dot, weight_clamped) = match config.weighting {
            Weighting::Thesis => {
                // W of (4.2): the arm block scaled by k.
                let (mut w, mut w_dot) = (h, h_dot);
                for i in P..N {
                    for c in P..N {
                        w[i][c] = k * h[i][c];
                        w_dot[i][c] = k * h_dot[i][c] + k_dot * h[i][c];
                    }
                }
                // A small k (the tip moving inwards fast) can make W indefinite; then W = H.
                match cholesky(&w, 0.0) {
                    Some(l) => (WeightInverse::Full(l), w_dot, false),
                    None => (cholesky(&h, 0.0).map_or(WeightInverse::Zero, WeightInverse::Full), h_dot, true),
                }
            }
            Weighting::DynamicallyConsistent => {
                // W⁻¹ = [0 0; 0 H_m⁻¹] (3.19). With W⁻¹ zero outside the arm block,
                // −W⁻¹ [0 0; 0 Ḣ_m] W⁻¹ is the block −H_m⁻¹ Ḣ_m H_m⁻¹, the derivative of H_m⁻¹.
                let (mut hm, mut w_dot) = ([[0.0; M]; M], [[0.0; N]; N]);
                for i in 0..M {
                    for c in 0..M {
                        hm[i][c] = h[P + i][P + c];
                        w_dot[P + i][P + c] = h_dot[P + i][P + c];
                    }
                }
                (cholesky(&hm, 0.0).map_or(WeightInverse::Zero, WeightInverse::Arm), w_dot, false)
            }
        };
        // W⁻¹ Jᵀ and A = J W⁻¹ Jᵀ.
        let mut w_inv_jt = [[0.0; TASK]; N];
        for r in 0..TASK {
            let column = w_inv.apply(&j[r]);
            for i in 0..N {
                w_inv_jt[i][r] = column[i];
            }
        }
        let mut a = [[0.0; TASK]; TASK];
        for r in 0..TASK {
            for c in 0..TASK {
                a[r][c] = (0..N).map(|i| j[r][i] * w_inv_jt[i][c]).sum();
            }
        }
        let (a_inv, singular) = damped_inverse(&a, config.singular_threshold);
        let k = if weight_clamped { 1.0 } else { k };
        Inverse { w_inv, w_inv_jt, w_dot, a_inv, j, j_dot, status: Status { singular, weight_clamped, k } }
    }

    /// `(d/dt W⁻¹) v = −W⁻¹ (Y (W⁻¹ v))`.
    fn w_inv_dot(&self, v: &[f64; N]) -> [f64; N] {
        let y = self.w_inv.apply(&mat_vec(&self.w_dot, &self.w_inv.apply(v)));
        let mut out = [0.0; N];
        for (o, x) in out.iter_mut().zip(&y) {
            *o = -x;
        }
        out
    }

    /// `J# u = W⁻¹ Jᵀ A⁻¹ u` (3.5).
    fn pinv(&self, u: &[f64; TASK]) -> [f64; N] {
        mat_vec(&self.w_inv_jt, &mat_vec(&self.a_inv, u))
    }

    /// `N v = v − J# J v` (3.6).
    fn null(&self, v: &[f64; N]) -> [f64; N] {
        sub(v, &self.pinv(&mat_vec(&self.j, v)))
    }

    /// `d/dt (J#) u`, exactly: `Ẇ⁻¹ Jᵀ A⁻¹ u + W⁻¹ J̇ᵀ A⁻¹ u + W⁻¹ Jᵀ (d/dt A⁻¹) u` with
    /// `d/dt A⁻¹ = −A⁻¹ Ȧ A⁻¹`, `Ȧ = J̇ W⁻¹ Jᵀ + J Ẇ⁻¹ Jᵀ + J W⁻¹ J̇ᵀ`.
    fn pinv_dot(&self, u: &[f64; TASK]) -> [f64; N] {
        let a_inv_u = mat_vec(&self.a_inv, u);
        let jt_a = mat_t_vec(&self.j, &a_inv_u);
        let w_inv_dot_jt_a = self.w_inv_dot(&jt_a);
        let w_inv_jdt_a = self.w_inv.apply(&mat_t_vec(&self.j_dot, &a_inv_u));
        // Ȧ A⁻¹ u = J̇ W⁻¹ Jᵀ A⁻¹ u + J Ẇ⁻¹ Jᵀ A⁻¹ u + J W⁻¹ J̇ᵀ A⁻¹ u.
        let y1 = mat_vec(&self.j_dot, &mat_vec(&self.w_inv_jt, &a_inv_u));
        let y2 = mat_vec(&self.j, &w_inv_dot_jt_a);
        let y3 = mat_vec(&self.j, &w_inv_jdt_a);
        let a_inv_dot_u = mat_vec(&self.a_inv, &add(&add(&y1, &y2), &y3));
        let term3 = mat_vec(&self.w_inv_jt, &a_inv_dot_u);
        sub(&add(&w_inv_dot_jt_a, &w_inv_jdt_a), &term3)
    }

    /// `Ṅ v = −(d/dt J#) J v − J# J̇ v`.
    fn null_dot(&self, v: &[f64; N]) -> [f64; N] {
        let a = self.pinv_dot(&mat_vec(&self.j, v));
        let b = self.pinv(&mat_vec(&self.j_dot, v));
        let s = add(&a, &b);
        let mut out = [0.0; N];
        for (o, x) in out.iter_mut().zip(&s) {
            *o = -x;
        }
        out
    }
}

/// `M_m⁻¹ = J_m H_m⁻¹ J_mᵀ` (3.2.2), the arm's task-space mobility.
fn arm_mobility(state: &State, j: &[[f64; N]; TASK]) -> [[f64; TASK]; TASK] {
    let h = state.h_m();
    let mut out = [[0.0; TASK]; TASK];
    let Some(l) = cholesky(&h, 0.0) else { return out };
    for c in 0..TASK {
        let mut jm = [0.0; M];
        jm.copy_from_slice(&j[c][P..]);
        let y = cholesky_solve(&l, &jm);
        for r in 0..TASK {
            out[r][c] = (0..M).map(|i| j[r][P + i] * y[i]).sum();
        }
    }
    out
}


/// The generalised inverse's terms at a state, as matrices: for analysis and tests.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseTerms {
    /// `J# = W⁻¹ Jᵀ (J W⁻¹ Jᵀ)⁻¹` (3.5), N × TASK.
    pub pinv: [[f64; TASK]; N],
    /// `N = I − J# J` (3.6), N × N.
    pub null: [[f64; N]; N],
    /// `Ṅ`, exact (from the symbolic `J̇` and `Ḣ`), N × N.
    pub null_dot: [[f64; N]; N],
    /// Diagnostics.
    pub status: Status,
}

/// `J#`, `N` and `Ṅ` at a state (3.5)–(3.6).
#[must_use]
pub fn inverse_terms(config: &Config, state: &State, qd: &[f64; N]) -> InverseTerms {
    let inv = Inverse::new(config, state, qd);
    let mut pinv = [[0.0; TASK]; N];
    for c in 0..TASK {
        let mut e = [0.0; TASK];
        e[c] = 1.0;
        let column = inv.pinv(&e);
        for r in 0..N {
            pinv[r][c] = column[r];
        }
    }
    let (mut null, mut null_dot) = ([[0.0; N]; N], [[0.0; N]; N]);
    for c in 0..N {
        let mut e = [0.0; N];
        e[c] = 1.0;
        let (column, column_dot) = (inv.null(&e), inv.null_dot(&e));
        for r in 0..N {
            null[r][c] = column[r];
            null_dot[r][c] = column_dot[r];
        }
    }
    InverseTerms { pinv, null, null_dot, status: inv.status }
}

/// The combined controller: holds its configuration and the integrated platform velocity
/// reference (3.7).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Combined {
    /// The configuration.
    pub config: Config,
    /// The platform velocity reference q̇_pc, integrated from q̈_pc.
    pub platform_velocity: [f64; P],
}

impl Combined {
    /// A controller whose platform velocity reference starts at `platform_velocity`.
    #[must_use]
    pub fn new(config: Config, platform_velocity: [f64; P]) -> Self {
        Self { config, platform_velocity }
    }

    /// The commanded acceleration `q̈_c` of (3.2)–(3.4) at a state, without side effects.
    #[must_use]
    pub fn acceleration(
        &self,
        state: &State,
        qd: &[f64; N],
        reference: &Reference,
        null: Option<&NullReference>,
    ) -> ([f64; N], Status) {
        let inv = Inverse::new(&self.config, state, qd);
        let x = state.forward_kinematics();
        let xd = mat_vec(&inv.j, qd);
        // ẍ_c = r̈ + K_d ė + K_p e (3.3); with an impedance, K_d ė + K_p e = M_m⁻¹ (D ė + K e).
        let mut xdd_c = [0.0; TASK];
        let mut feedback = [0.0; TASK];
        for i in 0..TASK {
            let (e, ed) = (reference.r[i] - x[i], reference.rd[i] - xd[i]);
            feedback[i] = match &self.config.impedance {
                Some(z) => z.damping[i] * ed + z.stiffness[i] * e,
                None => self.config.kd[i] * ed + self.config.kp[i] * e,
            };
        }
        if self.config.impedance.is_some() {
            feedback = mat_vec(&arm_mobility(state, &inv.j), &feedback);
        }
        for i in 0..TASK {
            xdd_c[i] = reference.rdd[i] + feedback[i];
        }
        // J# (ẍ_c − J̇ q̇).
        let task = inv.pinv(&sub(&xdd_c, &mat_vec(&inv.j_dot, qd)));
        // Φ̈ = N φ̈ + Ṅ φ̇ + K_n ė_n with ė_n = N(φ̇ − q̇) (3.4); without a reference φ̇ = φ̈ = 0.
        let (phid, mut big_phi) = match null {
            Some(n) => (n.phid, add(&inv.null(&n.phidd), &inv.null_dot(&n.phid))),
            None => ([0.0; N], [0.0; N]),
        };
        let e_n = inv.null(&sub(&phid, qd));
        for (o, (k, e)) in big_phi.iter_mut().zip(self.config.kn.iter().zip(&e_n)) {
            *o += k * e;
        }
        // N(Φ̈ − Ṅ q̇) (3.2).
        let null_part = inv.null(&sub(&big_phi, &inv.null_dot(qd)));
        (add(&task, &null_part), inv.status)
    }

    /// One control step: the platform velocity reference (3.7) and the arm torques (3.8).
    pub fn step(
        &mut self,
        q: &[f64; N],
        qd: &[f64; N],
        reference: &Reference,
        null: Option<&NullReference>,
        dt: f64,
    ) -> Command {
        let state = State::new(q);
        let (qdd, status) = self.acceleration(&state, qd, reference, null);
        for (v, a) in self.platform_velocity.iter_mut().zip(&qdd) {
            *v += a * dt;
        }
        Command {
            platform_velocity: self.platform_velocity,
            arm_torque: state.arm_torque(qd, &qdd),
            acceleration: qdd,
            status,
        }
    }
}

/// Velocity control (5.1): `q̇_c = J#(ṙ + K e) + N φ̇`, every joint velocity-commanded.
/// `gain` is this law's own position gain in 1/s (not the K_p of (3.3), which is in 1/s²); for
/// a discrete loop at rate f keep it well below f.
#[must_use]
pub fn velocity_control(
    config: &Config,
    state: &State,
    qd: &[f64; N],
    reference: &Reference,
    gain: &[f64; TASK],
    phid: Option<&[f64; N]>,
) -> ([f64; N], Status) {
    let inv = Inverse::new(config, state, qd);
    let x = state.forward_kinematics();
    let mut v = [0.0; TASK];
    for i in 0..TASK {
        v[i] = reference.rd[i] + gain[i] * (reference.r[i] - x[i]);
    }
    let null = inv.null(phid.unwrap_or(&[0.0; N]));
    (add(&inv.pinv(&v), &null), inv.status)
}

/// Full torque control (5.2): `τ = H q̈_c + C q̇ + g` for every joint, platform included, with
/// the thesis's weight for this baseline, W = H (k = 1).
#[must_use]
pub fn torque_control(
    config: &Config,
    state: &State,
    qd: &[f64; N],
    reference: &Reference,
    null: Option<&NullReference>,
) -> ([f64; N], Status) {
    let weight = WeightLaw { a: 0.0, b: 1.0, c: 0.0 };
    let controller = Combined::new(Config { weight, weighting: Weighting::Thesis, ..*config }, [0.0; P]);
    let (qdd, status) = controller.acceleration(state, qd, reference, null);
    let h = state.mass_matrix();
    let c = state.coriolis_qd(qd);
    let g = state.gravity();
    (add(&add(&mat_vec(&h, &qdd), &c), &g), status)
}

/// How a saturation compensation ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Saturation {
    /// Joints held at a limit by null-space compensation.
    pub compensated: usize,
    /// `S N` lost rank and every joint was scaled down uniformly instead (the task is then
    /// slowed, not kept).
    pub scaled: bool,
}

/// Keeps `v` within `[lower, upper]` per joint through the null space, (4.4)–(4.6):
/// `v_comp = −(SN)ᵀ[(SN)(SN)ᵀ]⁻¹ S v_over`, `v ← v + N v_comp`, repeated when another joint
/// saturates; when `S N` loses rank, uniform scaling. The task part `J v` is unchanged by the
/// compensation since `J N = 0`. Works for velocities (4.6) and, with the limits of
/// (4.9)–(4.10), accelerations (4.8); a jammed joint has both limits 0.
#[must_use]
pub fn saturate(v: &[f64; N], null: &[[f64; N]; N], lower: &[f64; N], upper: &[f64; N]) -> ([f64; N], Saturation) {
    let tolerance = 1e-12;
    let mut out = *v;
    let mut selected = [false; N];
    // The limit each selected joint is held at, decided once when it first saturates.
    let mut held = [0.0; N];
    for _ in 0..N {
        let mut changed = false;
        for i in 0..N {
            if !selected[i] && (out[i] > upper[i] + tolerance || out[i] < lower[i] - tolerance) {
                selected[i] = true;
                held[i] = if out[i] > upper[i] { upper[i] } else { lower[i] };
                changed = true;
            }
        }
        if !changed {
            return (out, Saturation { compensated: selected.iter().filter(|s| **s).count(), scaled: false });
        }
        // Excess of every selected joint over its limit (4.5); the target is the limit it broke
        // (or is held at).
        let rows: [usize; N] = {
            let mut rows = [0; N];
            let mut k = 0;
            for i in 0..N {
                if selected[i] {
                    rows[k] = i;
                    k += 1;
                }
            }
            rows
        };
        let k = selected.iter().filter(|s| **s).count();
        // Each pass solves from the original v with the enlarged set, so that every selected
        // joint lands exactly on its limit: S(v + N v_comp) = S v − S v_over = the limits.
        let mut over = [0.0; N];
        for (r, &i) in rows.iter().take(k).enumerate() {
            over[r] = v[i] - held[i];
        }
        // G = (SN)(SN)ᵀ on the first k rows: G_ab = Σ_c N[i_a][c] N[i_b][c].
        let mut gram = [[0.0; N]; N];
        for a in 0..k {
            for b in 0..k {
                gram[a][b] = (0..N).map(|c| null[rows[a]][c] * null[rows[b]][c]).sum();
            }
        }
        // Pad the unused block with the identity so that the factorisation sees a k×k system.
        for a in k..N {
            gram[a][a] = 1.0;
        }
        let trace: f64 = (0..k).map(|a| gram[a][a]).sum();
        let factor = cholesky(&gram, 0.0).filter(|l| (0..k).all(|a| l[a][a] * l[a][a] > 1e-12 * trace.max(1e-300)));
        let Some(l) = factor else {
            return (scale_into(v, lower, upper), Saturation { compensated: 0, scaled: true });
        };
        // y = G⁻¹ S v_over; v_comp = −(SN)ᵀ y; v ← v_base + N v_comp.
        let y = cholesky_solve(&l, &over);
        let mut comp = [0.0; N];
        for c in 0..N {
            comp[c] = -(0..k).map(|a| null[rows[a]][c] * y[a]).sum::<f64>();
        }
        let correction = mat_vec(null, &comp);
        out = add(v, &correction);
    }
    (scale_into(v, lower, upper), Saturation { compensated: 0, scaled: true })
}

/// Uniform scaling of `v` into the box (limits straddling zero), or zero if impossible.
fn scale_into(v: &[f64; N], lower: &[f64; N], upper: &[f64; N]) -> [f64; N] {
    let mut s: f64 = 1.0;
    for i in 0..N {
        if v[i] > upper[i] {
            s = s.min(if v[i] > 0.0 { (upper[i] / v[i]).max(0.0) } else { 0.0 });
        } else if v[i] < lower[i] {
            s = s.min(if v[i] < 0.0 { (lower[i] / v[i]).max(0.0) } else { 0.0 });
        }
    }
    let mut out = *v;
    for o in &mut out {
        *o *= s;
    }
    out
}

/// The acceleration limits of (4.9)–(4.10): a joint at (or beyond) its velocity limit may not
/// accelerate further in that direction.
#[must_use]
pub fn acceleration_limits(
    qd: &[f64; N],
    velocity_lower: &[f64; N],
    velocity_upper: &[f64; N],
    acceleration_lower: &[f64; N],
    acceleration_upper: &[f64; N],
) -> ([f64; N], [f64; N]) {
    let (mut lower, mut upper) = (*acceleration_lower, *acceleration_upper);
    for i in 0..N {
        if qd[i] >= velocity_upper[i] {
            upper[i] = 0.0;
        }
        if qd[i] <= velocity_lower[i] {
            lower[i] = 0.0;
        }
    }
    (lower, upper)
}

/// Platform obstacle repulsion (4.1): `φ̇_p = −Σ w_i K_s (d_soi/‖d_i‖ − 1) d_i/‖d_i‖` over the
/// obstacles closer than `d_soi` (the readings d_i: vectors from the sensor to each measured
/// point, m; for a ring of sonars on the rim, from the rim),
/// with `w_i = (d_soi − ‖d_i‖)/Σ_j (d_soi − ‖d_j‖)`: the velocity is independent of how many
/// readings see the same point.
#[must_use]
pub fn obstacle_velocity(obstacles: &[[f64; 2]], d_soi: f64, k_s: f64) -> [f64; 2] {
    let distance = |d: &[f64; 2]| math::sqrt(d[0] * d[0] + d[1] * d[1]);
    let total: f64 = obstacles.iter().map(distance).filter(|&r| r > 0.0 && r < d_soi).map(|r| d_soi - r).sum();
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

/// The largest deceleration along `v` that the per-axis box `|a_x| ≤ box_x`, `|a_y| ≤ box_y`
/// allows, as a vector opposing `v` (4.13).
#[must_use]
pub fn braking_deceleration(v: &[f64; 2], acceleration_box: &[f64; 2]) -> [f64; 2] {
    // The speed by a scaled norm, so that huge components do not overflow.
    let m = v[0].abs().max(v[1].abs());
    if !(m > 0.0 && m.is_finite()) {
        return [0.0; 2];
    }
    let speed = m * math::sqrt((v[0] / m) * (v[0] / m) + (v[1] / m) * (v[1] / m));
    let (ux, uy) = (v[0] / speed, v[1] / speed);
    let mut s = f64::INFINITY;
    if ux != 0.0 {
        s = s.min(acceleration_box[0] / ux.abs());
    }
    if uy != 0.0 {
        s = s.min(acceleration_box[1] / uy.abs());
    }
    [-s * ux, -s * uy]
}

/// The mobility-region speed factor κ of (4.11)–(4.12): the largest κ ∈ [0, 1] for which the
/// platform, braking at `deceleration` from `κ v_p` until it stops, stays within `l_max` of the
/// tip moving at `tip_velocity` (`offset` = platform − tip, m). Along the braking path
/// `g(t) = |offset + w t + ½ a t²|² − L²` with `w = κ v_p − ẋ` is the quartic (4.11).
///
/// The thesis's test comes first: a positive discriminant at κ = 1 (4.12) means two real roots
/// t₁ < 0 < t₄, so the path stays inside until t₄ and κ = 1 — provided braking ends before t₄.
/// **Departure from the thesis:** its criterion looks at the whole parabola and misses a
/// platform that leaves the region once, during braking, and never re-enters; here κ is then
/// bisected on the exact maximum of g over the braking interval (its end points and the
/// roots of g′ inside). 0 means the platform is already outside.
#[must_use]
pub fn mobility_kappa(offset: &[f64; 2], platform_velocity: &[f64; 2], tip_velocity: &[f64; 2], deceleration: &[f64; 2], l_max: f64) -> f64 {
    let dot = |x: &[f64; 2], y: &[f64; 2]| x[0] * y[0] + x[1] * y[1];
    let a2 = dot(deceleration, deceleration);
    if !(a2 > 0.0 && a2.is_finite()) {
        // No braking model (the platform at rest, or no deceleration available): no limit.
        return 1.0;
    }
    let t_stop = math::sqrt(dot(platform_velocity, platform_velocity) / a2);
    let coefficients = |kappa: f64| {
        let w = [kappa * platform_velocity[0] - tip_velocity[0], kappa * platform_velocity[1] - tip_velocity[1]];
        [0.25 * a2, dot(&w, deceleration), dot(&w, &w) + dot(offset, deceleration), 2.0 * dot(offset, &w), dot(offset, offset) - l_max * l_max]
    };
    let inside = |kappa: f64| braking_maximum(&coefficients(kappa), kappa * t_stop) <= 0.0;
    let c1 = coefficients(1.0);
    let at_stop = |c: &[f64; 5], t: f64| (((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4];
    if quartic_discriminant(offset, platform_velocity, tip_velocity, deceleration, l_max, 1.0) > 0.0 && at_stop(&c1, t_stop) <= 0.0 {
        return 1.0;
    }
    if inside(1.0) {
        return 1.0;
    }
    if !inside(0.0) {
        return 0.0;
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if inside(mid) { lo = mid } else { hi = mid }
    }
    lo
}

/// The maximum of the quartic `c₀t⁴ + c₁t³ + c₂t² + c₃t + c₄` over `[0, t_end]`: at an end
/// point or a root of its derivative, found by bisection between the roots of the second
/// derivative (where the derivative is monotonic).
fn braking_maximum(c: &[f64; 5], t_end: f64) -> f64 {
    let g = |t: f64| (((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4];
    let dg = |t: f64| ((4.0 * c[0] * t + 3.0 * c[1]) * t + 2.0 * c[2]) * t + c[3];
    let mut best = g(0.0).max(g(t_end));
    // Roots of g″ = 12c₀t² + 6c₁t + 2c₂ split [0, t_end] into pieces where g′ is monotonic.
    let mut cuts = [0.0, t_end, t_end, t_end];
    let (qa, qb, qc) = (12.0 * c[0], 6.0 * c[1], 2.0 * c[2]);
    let disc = qb * qb - 4.0 * qa * qc;
    if qa != 0.0 && disc >= 0.0 {
        let root = math::sqrt(disc);
        for (k, r) in [(-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)].into_iter().enumerate() {
            cuts[k + 1] = r.clamp(0.0, t_end);
        }
    }
    let (x, y) = (cuts[1].min(cuts[2]), cuts[1].max(cuts[2]));
    cuts = [0.0, x, y, t_end];
    for piece in cuts.windows(2) {
        let (mut lo, mut hi) = (piece[0], piece[1]);
        if hi <= lo || dg(lo) * dg(hi) > 0.0 {
            continue;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if (dg(mid) > 0.0) == (dg(lo) > 0.0) { lo = mid } else { hi = mid }
        }
        best = best.max(g(0.5 * (lo + hi)));
    }
    best
}

/// `−Δ` of the quartic `a t⁴ + b t³ + c t² + d t + e` of (4.11) at κ (sign chosen as in the
/// thesis: positive when there are two real roots and two complex ones).
fn quartic_discriminant(offset: &[f64; 2], vp: &[f64; 2], vt: &[f64; 2], acc: &[f64; 2], l_max: f64, kappa: f64) -> f64 {
    let w = [kappa * vp[0] - vt[0], kappa * vp[1] - vt[1]];
    let dot = |x: &[f64; 2], y: &[f64; 2]| x[0] * y[0] + x[1] * y[1];
    let a = 0.25 * dot(acc, acc);
    let b = dot(&w, acc);
    let c = dot(&w, &w) + dot(offset, acc);
    let d = 2.0 * dot(offset, &w);
    let e = dot(offset, offset) - l_max * l_max;
    let delta = 256.0 * a * a * a * e * e * e - 192.0 * a * a * b * d * e * e - 128.0 * a * a * c * c * e * e
        + 144.0 * a * a * c * d * d * e
        - 27.0 * a * a * d * d * d * d
        + 144.0 * a * b * b * c * e * e
        - 6.0 * a * b * b * d * d * e
        - 80.0 * a * b * c * c * d * e
        + 18.0 * a * b * c * d * d * d
        + 16.0 * a * c * c * c * c * e
        - 4.0 * a * c * c * c * d * d
        - 27.0 * b * b * b * b * e * e
        + 18.0 * b * b * b * c * d * e
        - 4.0 * b * b * b * d * d * d
        - 4.0 * b * b * c * c * c * e
        + b * b * c * c * d * d;
    -delta
}

/// Joint friction of thesis 5.2.1: viscous `k_v q̇`, Coulomb `k_s sign(q̇)`, stiction `k_l`.
#[derive(Clone, Copy, Debug, PartialEq)]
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
pub fn friction_compensation(tau: &[f64; M], qd_arm: &[f64; M], friction: &[Friction; M], rest: f64) -> [f64; M] {
    let sign = |x: f64| if x > 0.0 { 1.0 } else if x < 0.0 { -1.0 } else { 0.0 };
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
