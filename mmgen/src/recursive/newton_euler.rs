//! Recursive Newton–Euler in link frames (Luh, Walker and Paul 1980), on any [`Scalar`]:
//! the joint forces `τ = H q̈ + C q̇ + g` of a state, in relative coordinates.
//!
//! Forward, per link i with `(R, p)` its frame in the parent's, axis `a` through the point `b`
//! (parent frame), `z = Rᵀ a` and `d` the link origin from that point (link frame):
//!
//! - revolute: `ω = Rᵀ(ω₋ + a q̇)`, `ω̇ = Rᵀ(ω̇₋ + a q̈ + ω₋ × a q̇)`, the origin's acceleration
//!   `α = Rᵀ α_b + ω̇ × d + ω × (ω × d)` with `α_b = α₋ + ω̇₋ × b + ω₋ × (ω₋ × b)`;
//! - prismatic: `ω = Rᵀ ω₋`, `ω̇ = Rᵀ ω̇₋`,
//!   `α = Rᵀ(α₋ + ω̇₋ × p + ω₋ × (ω₋ × p) + 2 ω₋ × a q̇ + a q̈)`;
//!
//! starting from rest with `α = −g` (gravity as an upward acceleration of the world). Then each
//! body's wrench `(F, N)` about its link origin ([`wrench`]), and backward:
//! `f = F + R₊ f₊`, `n = N + R₊ n₊ + p₊ × R₊ f₊`, and the joint force
//! `τ = z · (n + d × f)` (revolute) or `z · f` (prismatic).

use super::chain::{Body, JointInput, Link, M3, V3, add, cross, dot, local, mtv, mv, scale};
use super::scalar::Scalar;
use crate::robot::JointKind;
use crate::sym::{Expr, Rational};

/// `τ` of links `links` (relative coordinates) at joint inputs `inputs` with velocities `qd`
/// and accelerations `qdd`, in a gravity field `gravity` given in the first link's parent frame
/// (`None`: no gravity).
pub fn inverse_dynamics<S: Scalar>(
    links: &[Link<S>],
    inputs: &[JointInput<S>],
    qd: &[S],
    qdd: &[S],
    gravity: Option<&V3<S>>,
) -> Vec<S> {
    let n = links.len();
    let zero = || [S::zero(), S::zero(), S::zero()];
    let motions = forward(links, inputs, qd, qdd, gravity);
    let forces: Vec<(V3<S>, V3<S>)> = links
        .iter()
        .zip(&motions)
        .map(|(link, motion)| wrench(&link.body, motion))
        .collect();
    let frames: Vec<&Motion<S>> = motions.iter().collect();
    let mut tau = vec![S::zero(); n];
    let (mut f, mut m): (V3<S>, V3<S>) = (zero(), zero());
    for i in (0..n).rev() {
        let link = &links[i];
        let (force, moment) = &forces[i];
        let (f_child, m_child) = match frames.get(i + 1) {
            Some(Motion { r, p, .. }) => {
                let rf = mv(r, &f);
                (rf.clone(), add(&mv(r, &m), &cross(p, &rf)))
            }
            None => (zero(), zero()),
        };
        f = add(force, &f_child);
        m = add(moment, &m_child);
        tau[i] = match link.kind {
            JointKind::Revolute => dot(&link.axis, &add(&m, &cross(&link.offset, &f))),
            JointKind::Prismatic => dot(&link.axis, &f),
        };
    }
    tau
}

/// The wrench `(F, N)` at a link's origin, its frame, that moves `body` with `motion`:
///
/// - about the centre: `α_c = α + ω̇ × c + ω × (ω × c)`, `F = m α_c`,
///   `N = I ω̇ + ω × I ω + c × F`;
/// - about the origin (standard parameters): `F = m α + ω̇ × h + ω × (ω × h)`,
///   `N = I_o ω̇ + ω × I_o ω + h × α`.
pub fn wrench<S: Scalar>(body: &Body<S>, motion: &Motion<S>) -> (V3<S>, V3<S>) {
    let Motion { w, wd, acc, .. } = motion;
    match body {
        Body::Centre { mass, com, inertia } => {
            let acc_c = add(acc, &add(&cross(wd, com), &cross(w, &cross(w, com))));
            let force = scale(mass, &acc_c);
            let moment = add(&mv(inertia, wd), &cross(w, &mv(inertia, w)));
            let moment = add(&moment, &cross(com, &force));
            (force, moment)
        }
        Body::Origin {
            mass,
            first,
            inertia,
        } => {
            let force = add(
                &scale(mass, acc),
                &add(&cross(wd, first), &cross(w, &cross(w, first))),
            );
            let moment = add(
                &add(&mv(inertia, wd), &cross(w, &mv(inertia, w))),
                &cross(first, acc),
            );
            (force, moment)
        }
    }
}

/// One link's frame and motion from the forward pass, in its own frame.
pub struct Motion<S> {
    /// The link frame's rotation in its parent's.
    pub r: M3<S>,
    /// Its origin in its parent's frame.
    pub p: V3<S>,
    /// ω.
    pub w: V3<S>,
    /// ω̇.
    pub wd: V3<S>,
    /// The origin's acceleration α, gravity included as an upward acceleration of the world.
    pub acc: V3<S>,
}

/// The forward pass of the module documentation: every link's frame, ω, ω̇ and α.
pub fn forward<S: Scalar>(
    links: &[Link<S>],
    inputs: &[JointInput<S>],
    qd: &[S],
    qdd: &[S],
    gravity: Option<&V3<S>>,
) -> Vec<Motion<S>> {
    let zero = || [S::zero(), S::zero(), S::zero()];
    let two = S::constant(&Expr::constant(Rational::integer(2)));
    let (mut w, mut wd) = (zero(), zero());
    let mut acc = gravity.map_or_else(zero, |g| core::array::from_fn(|i| g[i].neg()));
    let mut motions = Vec::with_capacity(links.len());
    for (i, link) in links.iter().enumerate() {
        let (r, p) = local(link, &inputs[i]);
        let a_qd = scale(&qd[i], &link.axis_parent);
        let a_qdd = scale(&qdd[i], &link.axis_parent);
        match link.kind {
            JointKind::Revolute => {
                let b = &link.before_t;
                let acc_b = add(&acc, &add(&cross(&wd, b), &cross(&w, &cross(&w, b))));
                let w_new = mtv(&r, &add(&w, &a_qd));
                let wd_new = mtv(&r, &add(&add(&wd, &a_qdd), &cross(&w, &a_qd)));
                let d = &link.offset;
                acc = add(
                    &mtv(&r, &acc_b),
                    &add(&cross(&wd_new, d), &cross(&w_new, &cross(&w_new, d))),
                );
                (w, wd) = (w_new, wd_new);
            }
            JointKind::Prismatic => {
                let transport = add(&cross(&wd, &p), &cross(&w, &cross(&w, &p)));
                let coriolis = scale(&two, &cross(&w, &a_qd));
                acc = mtv(&r, &add(&add(&acc, &transport), &add(&coriolis, &a_qdd)));
                w = mtv(&r, &w);
                wd = mtv(&r, &wd);
            }
        }
        motions.push(Motion {
            r,
            p,
            w: w.clone(),
            wd: wd.clone(),
            acc: acc.clone(),
        });
    }
    motions
}
