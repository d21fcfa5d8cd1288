//! The mobility region (4.11)–(4.13): the platform's speed is scaled by κ so that, braking at
//! its largest deceleration, it stays within reach (`L_max`) of the tip.

use crate::math;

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
pub fn mobility_kappa(
    offset: &[f64; 2],
    platform_velocity: &[f64; 2],
    tip_velocity: &[f64; 2],
    deceleration: &[f64; 2],
    l_max: f64,
) -> f64 {
    let dot = |x: &[f64; 2], y: &[f64; 2]| x[0] * y[0] + x[1] * y[1];
    let a2 = dot(deceleration, deceleration);
    if !(a2 > 0.0 && a2.is_finite()) {
        // No braking model (the platform at rest, or no deceleration available): no limit.
        return 1.0;
    }
    let t_stop = math::sqrt(dot(platform_velocity, platform_velocity) / a2);
    let coefficients = |kappa: f64| {
        let w = [
            kappa * platform_velocity[0] - tip_velocity[0],
            kappa * platform_velocity[1] - tip_velocity[1],
        ];
        [
            0.25 * a2,
            dot(&w, deceleration),
            dot(&w, &w) + dot(offset, deceleration),
            2.0 * dot(offset, &w),
            dot(offset, offset) - l_max * l_max,
        ]
    };
    let inside = |kappa: f64| braking_maximum(&coefficients(kappa), kappa * t_stop) <= 0.0;
    let c1 = coefficients(1.0);
    let at_stop = |c: &[f64; 5], t: f64| (((c[0] * t + c[1]) * t + c[2]) * t + c[3]) * t + c[4];
    if quartic_discriminant(
        offset,
        platform_velocity,
        tip_velocity,
        deceleration,
        l_max,
        1.0,
    ) > 0.0
        && at_stop(&c1, t_stop) <= 0.0
    {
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
        for (k, r) in [(-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa)]
            .into_iter()
            .enumerate()
        {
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
            if (dg(mid) > 0.0) == (dg(lo) > 0.0) {
                lo = mid
            } else {
                hi = mid
            }
        }
        best = best.max(g(0.5 * (lo + hi)));
    }
    best
}

/// `−Δ` of the quartic `a t⁴ + b t³ + c t² + d t + e` of (4.11) at κ (sign chosen as in the
/// thesis: positive when there are two real roots and two complex ones).
fn quartic_discriminant(
    offset: &[f64; 2],
    vp: &[f64; 2],
    vt: &[f64; 2],
    acc: &[f64; 2],
    l_max: f64,
    kappa: f64,
) -> f64 {
    let w = [kappa * vp[0] - vt[0], kappa * vp[1] - vt[1]];
    let dot = |x: &[f64; 2], y: &[f64; 2]| x[0] * y[0] + x[1] * y[1];
    let a = 0.25 * dot(acc, acc);
    let b = dot(&w, acc);
    let c = dot(&w, &w) + dot(offset, acc);
    let d = 2.0 * dot(offset, &w);
    let e = dot(offset, offset) - l_max * l_max;
    let delta = 256.0 * a * a * a * e * e * e
        - 192.0 * a * a * b * d * e * e
        - 128.0 * a * a * c * c * e * e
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The largest κ on a grid for which braking from κ v_p keeps |offset + w t + ½ a t²| ≤ L
    /// at every sampled instant until the platform stops: a brute force of (4.11).
    fn brute_force(
        offset: &[f64; 2],
        vp: &[f64; 2],
        vt: &[f64; 2],
        acc: &[f64; 2],
        l_max: f64,
    ) -> f64 {
        let a2 = acc[0] * acc[0] + acc[1] * acc[1];
        let mut best = 0.0;
        for step in 0..=1000 {
            let kappa = f64::from(step) / 1000.0;
            let t_stop = kappa * (vp[0] * vp[0] + vp[1] * vp[1]).sqrt() / a2.sqrt();
            let inside = (0..=2000).all(|i| {
                let t = t_stop * f64::from(i) / 2000.0;
                let p = [
                    offset[0] + (kappa * vp[0] - vt[0]) * t + 0.5 * acc[0] * t * t,
                    offset[1] + (kappa * vp[1] - vt[1]) * t + 0.5 * acc[1] * t * t,
                ];
                p[0] * p[0] + p[1] * p[1] <= l_max * l_max
            });
            if inside {
                best = kappa;
            }
        }
        best
    }

    #[test]
    fn kappa_agrees_with_a_brute_force_of_the_braking_path() {
        // Limited by hand: 0.5 m ahead of the tip moving away at 3 m/s, braking at 3.15 m/s²
        // for 0.3 m more: κ² 9/(2·3.15) = 0.3, κ ≈ 0.458.
        let cases = [
            ([0.5, 0.0], [3.0, 0.0], [0.0, 0.0], 0.8, Some(0.458)),
            ([0.0, 0.3], [1.0, 2.0], [0.5, 0.0], 0.7, None),
            ([-0.2, 0.4], [-2.5, 1.0], [0.3, 0.3], 0.9, None),
            ([0.3, 0.0], [1.0, 0.0], [0.0, 0.0], 0.8, Some(1.0)),
            // Already outside: no speed is admissible.
            ([1.0, 0.0], [1.0, 0.0], [0.0, 0.0], 0.8, Some(0.0)),
        ];
        let mut limited = 0;
        for (offset, vp, vt, l_max, by_hand) in cases {
            let acc = braking_deceleration(&vp, &[3.15, 3.15]);
            let kappa = mobility_kappa(&offset, &vp, &vt, &acc, l_max);
            let expected = brute_force(&offset, &vp, &vt, &acc, l_max);
            assert!(
                (kappa - expected).abs() <= 2e-3,
                "{offset:?} {vp:?}: κ = {kappa}, brute force {expected}"
            );
            if let Some(hand) = by_hand {
                assert!(
                    (kappa - hand).abs() <= 1e-3,
                    "{offset:?} {vp:?}: κ = {kappa}, by hand {hand}"
                );
            }
            limited += usize::from(kappa > 0.0 && kappa < 1.0);
        }
        assert!(limited >= 2, "only {limited} cases limited the speed");
    }

    #[test]
    fn braking_deceleration_saturates_the_first_axis_of_the_box() {
        // Along (3, 4)/5 the x axis allows 1/0.6, the y axis 2/0.8 = 2.5: x limits.
        let a = braking_deceleration(&[3.0, 4.0], &[1.0, 2.0]);
        assert!((a[0] + 1.0).abs() < 1e-15 && (a[1] + 4.0 / 3.0).abs() < 1e-15);
        assert_eq!(braking_deceleration(&[0.0, 0.0], &[1.0, 1.0]), [0.0, 0.0]);
    }
}
