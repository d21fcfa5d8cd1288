//! A rigid payload on the task link, applied to the model at run time: to the arm torques
//! (3.8) by the emitted `payload_regressor`, and to the inertia matrix of the weight (4.2) by
//! the task link's body Jacobian (`payload_jacobian`).

// Matrix algorithms read best with explicit indices.
#![allow(clippy::needless_range_loop)]

use crate::Model;

/// A rigid payload fixed to the task link, by its ten standard parameters in the link's frame
/// (the emitted `payload_regressor`'s order): the inertia about the frame's origin `XX, XY,
/// XZ, YY, YZ, ZZ` (kg·m², tensor entries), the first moments `MX, MY, MZ = m·c` (kg·m) and
/// the mass `M` (kg).
///
/// **Which frame.** The task link's: the frame of the moving link that carries the tool (the
/// description's `[task] link`), not the tool frame. For a URDF chain whose tip is a fixed
/// child (`panda_mobile`'s `panda_link8`, a hand), that is the last moving joint's link
/// (`panda_link7`), into which the fixed links are merged: give the payload's centre and
/// inertia in that frame.
///
/// ```
/// use mmgen_runtime::Payload;
/// // 0.5 kg, its centre 0.1 m along the link's z axis, a small sphere's inertia.
/// let p = Payload::new(0.5, [0.0, 0.0, 0.1], [[2e-4, 0.0, 0.0], [0.0, 2e-4, 0.0], [0.0, 0.0, 2e-4]]);
/// assert_eq!(p.parameters[9], 0.5); // M
/// assert_eq!(p.parameters[8], 0.05); // MZ
/// assert!((p.parameters[0] - (2e-4 + 0.5 * 0.01)).abs() < 1e-15); // XX about the origin
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Payload {
    /// `[XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M]`.
    pub parameters: [f64; 10],
}

impl Payload {
    /// A payload of `mass` (kg) with its centre of mass at `com` and the inertia `inertia`
    /// about that centre (both in the task link's frame; m, kg·m²): the parallel-axis theorem,
    /// `I_O = I_C + m (|c|² 1 − c cᵀ)`. `inertia` is read as symmetric: its upper triangle.
    #[must_use]
    pub fn new(mass: f64, com: [f64; 3], inertia: [[f64; 3]; 3]) -> Self {
        let c2 = com[0] * com[0] + com[1] * com[1] + com[2] * com[2];
        let about_origin = |a: usize, b: usize| {
            let shift = if a == b { c2 } else { 0.0 } - com[a] * com[b];
            inertia[a][b] + mass * shift
        };
        Self {
            parameters: [
                about_origin(0, 0),
                about_origin(0, 1),
                about_origin(0, 2),
                about_origin(1, 1),
                about_origin(1, 2),
                about_origin(2, 2),
                mass * com[0],
                mass * com[1],
                mass * com[2],
                mass,
            ],
        }
    }

    /// Its spatial inertia about the link frame's origin, for twists ordered (v, ω):
    /// `[[m 1, −S(h)], [S(h), I_O]]` with `S(h)` the cross-product matrix of `h = m·c`.
    #[must_use]
    pub fn spatial_inertia(&self) -> [[f64; 6]; 6] {
        let [xx, xy, xz, yy, yz, zz, hx, hy, hz, m] = self.parameters;
        let s = [[0.0, -hz, hy], [hz, 0.0, -hx], [-hy, hx, 0.0]];
        let i_o = [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]];
        let mut out = [[0.0; 6]; 6];
        for a in 0..3 {
            out[a][a] = m;
            for b in 0..3 {
                out[a][b + 3] = -s[a][b];
                out[a + 3][b] = s[a][b];
                out[a + 3][b + 3] = i_o[a][b];
            }
        }
        out
    }

    /// Its arm torques at `model` for `qd`, `qdd`: `payload_regressor · π`, to add to (3.8).
    #[must_use]
    pub fn arm_torque<S, const N: usize, const P: usize, const M: usize, const T: usize>(
        &self,
        model: &S,
        qd: &[f64; N],
        qdd: &[f64; N],
    ) -> [f64; M]
    where
        S: Model<N, P, M, T>,
    {
        let y = model.payload_regressor(qd, qdd);
        core::array::from_fn(|r| (0..10).map(|k| y[r][k] * self.parameters[k]).sum())
    }

    /// Its share of the inertia matrix H at `model`: `Jᵀ M J`, J the task link's body Jacobian.
    #[must_use]
    pub fn mass_matrix<S, const N: usize, const P: usize, const M: usize, const T: usize>(
        &self,
        model: &S,
    ) -> [[f64; N]; N]
    where
        S: Model<N, P, M, T>,
    {
        let j = model.payload_jacobian();
        let mj = self.times(&j);
        congruence(&j, &mj)
    }

    /// Its share of Ḣ: `J̇ᵀ M J + Jᵀ M J̇`.
    #[must_use]
    pub fn mass_matrix_dot<S, const N: usize, const P: usize, const M: usize, const T: usize>(
        &self,
        model: &S,
        qd: &[f64; N],
    ) -> [[f64; N]; N]
    where
        S: Model<N, P, M, T>,
    {
        let (j, j_dot) = (model.payload_jacobian(), model.payload_jacobian_dot(qd));
        let mj = self.times(&j);
        let a = congruence(&j_dot, &mj);
        core::array::from_fn(|r| core::array::from_fn(|c| a[r][c] + a[c][r]))
    }

    /// `M J`, 6 × N.
    fn times<const N: usize>(&self, j: &[[f64; N]; 6]) -> [[f64; N]; 6] {
        let m = self.spatial_inertia();
        core::array::from_fn(|r| core::array::from_fn(|c| (0..6).map(|k| m[r][k] * j[k][c]).sum()))
    }
}

/// `Aᵀ B` for 6 × N matrices.
fn congruence<const N: usize>(a: &[[f64; N]; 6], b: &[[f64; N]; 6]) -> [[f64; N]; N] {
    core::array::from_fn(|r| core::array::from_fn(|c| (0..6).map(|k| a[k][r] * b[k][c]).sum()))
}

/// `H` with an optional payload.
pub(crate) fn mass_matrix<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    model: &S,
    payload: Option<&Payload>,
) -> [[f64; N]; N]
where
    S: Model<N, P, M, T>,
{
    let mut h = model.mass_matrix();
    if let Some(p) = payload {
        let extra = p.mass_matrix(model);
        for (row, e) in h.iter_mut().zip(&extra) {
            for (x, y) in row.iter_mut().zip(e) {
                *x += y;
            }
        }
    }
    h
}

/// `Ḣ` with an optional payload.
pub(crate) fn mass_matrix_dot<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    model: &S,
    payload: Option<&Payload>,
    qd: &[f64; N],
) -> [[f64; N]; N]
where
    S: Model<N, P, M, T>,
{
    let mut h_dot = model.mass_matrix_dot(qd);
    if let Some(p) = payload {
        let extra = p.mass_matrix_dot(model, qd);
        for (row, e) in h_dot.iter_mut().zip(&extra) {
            for (x, y) in row.iter_mut().zip(e) {
                *x += y;
            }
        }
    }
    h_dot
}

/// `H_m` (2.11) with an optional payload: the arm block of its share of H added.
pub(crate) fn h_m<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    model: &S,
    payload: Option<&Payload>,
) -> [[f64; M]; M]
where
    S: Model<N, P, M, T>,
{
    let mut h_m = model.h_m();
    if let Some(p) = payload {
        let extra = p.mass_matrix(model);
        for r in 0..M {
            for c in 0..M {
                h_m[r][c] += extra[P + r][P + c];
            }
        }
    }
    h_m
}

/// The arm torques (3.8) with an optional payload.
pub(crate) fn arm_torque<S, const N: usize, const P: usize, const M: usize, const T: usize>(
    model: &S,
    payload: Option<&Payload>,
    qd: &[f64; N],
    qdd: &[f64; N],
) -> [f64; M]
where
    S: Model<N, P, M, T>,
{
    let mut tau = model.arm_torque(qd, qdd);
    if let Some(p) = payload {
        for (t, x) in tau.iter_mut().zip(p.arm_torque(model, qd, qdd)) {
            *t += x;
        }
    }
    tau
}
