//! The regressor by Newton–Euler (Atkeson, An and Hollerbach 1986; Khalil and Dombre §9.3):
//! the joint forces per unit of one body's standard parameter, on any [`Scalar`].
//!
//! After the forward pass ([`forward`]: ω, ω̇ and the origin's acceleration α of every link, in
//! its own frame), the wrench at link j's origin that a unit of each parameter needs is the
//! standard-form [`wrench`] of a body with that parameter one and the others zero:
//!
//! - M: `F = α`, `N = 0`;
//! - MX, MY, MZ (`h = e_a`): `F = ω̇ × h + ω × (ω × h)`, `N = h × α`;
//! - an inertia entry (`E`, the symmetric unit matrix of that entry): `F = 0`,
//!   `N = E ω̇ + ω × (E ω)`.
//!
//! Joint i ≤ j carries `τ_i = V_i · F + Ω_i · N`, with `(V_i, Ω_i)` the velocity of j's origin
//! and the angular velocity per unit q̇_i (relative coordinates), in j's frame: `(z × d, z)` at
//! i = j for a revolute joint (`(z, 0)` prismatic), then `Ω ← Rᵀ Ω`, `V ← Rᵀ (V + Ω × p)` link
//! by link outward. Each pair (i, j) is computed once and serves all ten parameters.

use super::chain::{Body, JointInput, Link, V3, add, cross, dot, local, mtv};
use super::newton_euler::{Motion, forward, wrench};
use super::scalar::Scalar;
use crate::identification::{Standard, StandardId};
use crate::robot::JointKind;
use crate::sym::{Expr, Rational};

/// The body of one unit of `parameter`, every other standard parameter zero.
fn unit<S: Scalar>(parameter: Standard) -> Body<S> {
    Body::from_standard(core::array::from_fn(|k| {
        if Standard::ALL[k] == parameter {
            S::constant(&Expr::constant(Rational::ONE))
        } else {
            S::zero()
        }
    }))
}

/// The relative-coordinate joint forces of rows `rows` (n entries, zero outside `rows`) for
/// each standard parameter in `columns` (a link index into `links`, which start at joint 0).
pub fn regressor<S: Scalar>(
    links: &[Link<S>],
    inputs: &[JointInput<S>],
    qd: &[S],
    qdd: &[S],
    gravity: Option<&V3<S>>,
    rows: core::ops::Range<usize>,
    columns: &[StandardId],
) -> Vec<Vec<S>> {
    let n = links.len();
    let motions = forward(links, inputs, qd, qdd, gravity);
    let wrenches: Vec<(V3<S>, V3<S>)> = columns
        .iter()
        .map(|&(link, parameter)| wrench(&unit(parameter), &motions[link]))
        .collect();
    let mut out: Vec<Vec<S>> = columns.iter().map(|_| vec![S::zero(); n]).collect();
    let last = columns.iter().map(|c| c.0).max().unwrap_or(0);
    for i in rows {
        let (mut v, mut w) = pair(&links[i]);
        for (j, motion) in motions.iter().enumerate().take(last + 1).skip(i) {
            if j > i {
                let Motion { r, p, .. } = motion;
                v = mtv(r, &add(&v, &cross(&w, p)));
                w = mtv(r, &w);
            }
            for (k, &(at, _)) in columns.iter().enumerate() {
                if at == j {
                    let (f, m) = &wrenches[k];
                    out[k][i] = dot(&v, f).add(&dot(&w, m));
                }
            }
        }
    }
    out
}

/// `(V_i, Ω_i)` of the module documentation for every column i ≤ `link`: the body Jacobian of
/// `link`'s origin in its own frame, relative coordinates, six rows (V then Ω) of n columns.
pub fn body_jacobian<S: Scalar>(
    links: &[Link<S>],
    inputs: &[JointInput<S>],
    link: usize,
) -> Vec<Vec<S>> {
    let n = links.len();
    let frames: Vec<_> = links
        .iter()
        .zip(inputs)
        .take(link + 1)
        .map(|(l, input)| local(l, input))
        .collect();
    let mut rows: Vec<Vec<S>> = (0..6).map(|_| vec![S::zero(); n]).collect();
    for i in 0..=link {
        let (mut v, mut w) = pair(&links[i]);
        for (r, p) in &frames[i + 1..] {
            v = mtv(r, &add(&v, &cross(&w, p)));
            w = mtv(r, &w);
        }
        for k in 0..3 {
            rows[k][i] = v[k].clone();
            rows[k + 3][i] = w[k].clone();
        }
    }
    rows
}

/// `(V, Ω)` of joint i's own link per unit rate: `(z × d, z)` revolute, `(z, 0)` prismatic.
fn pair<S: Scalar>(link: &Link<S>) -> (V3<S>, V3<S>) {
    match link.kind {
        JointKind::Revolute => (cross(&link.axis, &link.offset), link.axis.clone()),
        JointKind::Prismatic => (link.axis.clone(), [S::zero(), S::zero(), S::zero()]),
    }
}
