//! The composite rigid body algorithm (Walker and Orin 1982) in link frames, on any
//! [`Scalar`]: the inertia matrix H of a state, in relative coordinates.
//!
//! Each link's body about its frame origin is `(m, h = m c, I_o = I_c + m(|c|²E − c cᵀ))`.
//! From the tip down, a link's composite is moved into its parent's frame — `h ← R h + m p`,
//! `I ← R I Rᵀ − [h']×[p]× − [p]×[h']× − m [p]×[p]×` with `h' = R h` — and added there. Joint
//! j's motion in its link frame is `(ω, v) = (z, z × d)` (revolute) or `(0, z)` (prismatic);
//! the composite's momentum under it is `K = I ω + h × v`, `L = m v + ω × h`, so
//! `H_jj = ω·K + v·L`, and moving `(K, L)` down the chain (`L ← R L`, `K ← R K + p × L`) gives
//! `H_ij = ω_i·K + v_i·L` for every i < j.

use super::chain::{
    JointInput, Link, M3, V3, add, cross, dot, local, mat_add, mat_scale, mat_sub, mm, mv, scale,
    skew_product, transpose,
};
use super::scalar::Scalar;
use crate::robot::JointKind;

/// H (relative coordinates, n × n) of `links` at `inputs`.
pub fn inertia_matrix<S: Scalar>(links: &[Link<S>], inputs: &[JointInput<S>]) -> Vec<Vec<S>> {
    let n = links.len();
    let frames: Vec<(M3<S>, V3<S>)> = links.iter().zip(inputs).map(|(l, i)| local(l, i)).collect();
    // Composite bodies about each link's origin, link axes.
    let mut bodies: Vec<(S, V3<S>, M3<S>)> = links.iter().map(|l| l.body.at_origin()).collect();
    for i in (1..n).rev() {
        let (r, p) = &frames[i];
        let (m, h, io) = bodies[i].clone();
        let h_rot = mv(r, &h);
        let i_rot = mm(&mm(r, &io), &transpose(r));
        let shifted = mat_sub(
            &mat_sub(
                &mat_sub(&i_rot, &skew_product(&h_rot, p)),
                &skew_product(p, &h_rot),
            ),
            &mat_scale(&m, &skew_product(p, p)),
        );
        let h_parent = add(&h_rot, &scale(&m, p));
        let parent = &mut bodies[i - 1];
        parent.0 = parent.0.add(&m);
        parent.1 = add(&parent.1, &h_parent);
        parent.2 = mat_add(&parent.2, &shifted);
    }
    let motion = |j: usize| -> (V3<S>, V3<S>) {
        let l = &links[j];
        match l.kind {
            JointKind::Revolute => (l.axis.clone(), cross(&l.axis, &l.offset)),
            JointKind::Prismatic => ([S::zero(), S::zero(), S::zero()], l.axis.clone()),
        }
    };
    let mut h = vec![vec![S::zero(); n]; n];
    for j in 0..n {
        let (m, hj, io) = &bodies[j];
        let (w, v) = motion(j);
        let mut k = add(&mv(io, &w), &cross(hj, &v));
        let mut lin = add(&scale(m, &v), &cross(&w, hj));
        h[j][j] = dot(&w, &k).add(&dot(&v, &lin));
        for i in (0..j).rev() {
            let (r, p) = &frames[i + 1];
            lin = mv(r, &lin);
            k = add(&mv(r, &k), &cross(p, &lin));
            let (wi, vi) = motion(i);
            let hij = dot(&wi, &k).add(&dot(&vi, &lin));
            h[i][j] = hij.clone();
            h[j][i] = hij;
        }
    }
    h
}
