//! The runtime's null-space posture law (`Config::posture`, `φ̇ = K_r (q_rest − q)` and
//! `φ̈ = −K_r q̇` on the arm joints in (3.4)) on the thesis robot, over the chapter-5 circle
//! (5.1.1: r = 1 m, T = 1 s, the ideal platform of the comparison), run for 10 s: nine and a
//! half laps, so that a drift of the arm would show.
//!
//! The rest posture is the arm's starting one. K_r = 10 /s: with this reference the
//! null-space loop of (3.4) has its poles at −K_n and −K_r (for a scalar K_n; the φ̈ term
//! cancels the reference's own rate), so K_r a third of the comparison's arm K_n = 30 keeps
//! the posture loop slower than the null-space velocity loop it commands, and K_r·dt = 0.02
//! at 500 Hz.
//!
//! # Why the description's weight cannot hold the arm to 0.01 rad
//! Under the weight (4.2) the posture pull is projected by the W-orthogonal N of (3.6). To
//! restore a joint while the tip stays on the reference the platform must move, and W charges
//! the 180 kg platform against the arm block k·H_m: the projection passes only a small
//! fraction of the pull in those directions (an eigenvalue of N's arm block of 0.06 at the
//! circle's starting k ≈ 600), and the W-weighted J# keeps giving the tip's velocity to the light last
//! link (5.6 rad/s of q7 per m/s of tip). Held against that, the arm settles at a deviation
//! δ ≈ c·|ṙ| / (k·K_r): first order in 1/k, because the arm rows of the W-optimality
//! condition read k·H_m·K_r·δ = J_mᵀλ − H_pm·q̇_p, whose right side does not grow with k.
//! With the circle's k ≈ 600 the arm leaves its rest by 1.37 rad at K_r = 10 /s and still by
//! 0.46 rad at K_r = 400 /s (K_r·dt = 0.8, the edge of what a 500 Hz loop can run); 0.01 rad
//! needs k ≈ 3·10⁶ at K_r = 10 /s, an arm weighted as if rigid. The tests below measure the
//! on/off difference under the circle's weight, the 1/k law, and the 0.01 rad under a weight
//! that large.

use sim::control::Scheme;
use sim::linalg::norm;
use sim::run::{Log, simulate};
use sim::scenarios::{CIRCLE_WEIGHT, Scenario};
use xr4000_arm4::{Config, N, P, Posture, WeightLaw};

/// K_r, 1/s (see the module doc).
const GAIN: f64 = 10.0;

/// The arm's largest deviation from the rest posture (its starting one) over a run, rad.
fn posture_deviation(log: &Log) -> f64 {
    log.samples
        .iter()
        .flat_map(|s| (P..N).map(move |i| (s.q[i] - log.setup.q0[i]).abs()))
        .fold(0.0, f64::max)
}

/// The combined-control run of the 1 s circle for 10 s, with the circle's weight law scaled
/// by `weight_factor` (k scales with it) and the posture law at `gain` (0: off).
fn circle(weight_factor: f64, gain: f64) -> Log {
    let mut setup = Scenario::CircleSlow
        .setups()
        .into_iter()
        .find(|s| s.scheme == Scheme::Combined)
        .expect("the circle runs under combined control");
    setup.duration = 10.0;
    setup.config = Config {
        weight: WeightLaw {
            a: CIRCLE_WEIGHT.a * weight_factor,
            b: CIRCLE_WEIGHT.b * weight_factor,
            ..CIRCLE_WEIGHT
        },
        posture: Posture {
            gain,
            rest: setup.q0,
        },
        ..setup.config
    };
    let log = simulate(&setup, || {});
    assert!(log.stop.is_none(), "{}: {:?}", setup.name, log.stop);
    assert!(log.samples.iter().all(|s| !s.singular));
    log
}

/// The task error with the posture law on may exceed the one with it off by at most this
/// fraction of the latter. J N = 0, so the posture law leaves the task-error dynamics (3.11)
/// as they are: on the exact model and the ideal plant the error of both runs is the residual
/// of holding each command for a period, which depends on the reference (the same in both)
/// and a little on the joint motion (not the same). A posture pull leaking into the task
/// rows would show at the scale of |J| K_n K_r δ / K_p, about a millimetre for δ = 0.006 rad
/// (0.5 m · 30 /s · 10 /s · δ / 1000 /s²), over a hundred times this allowance.
const TASK_ERROR_ALLOWANCE: f64 = 0.1;

fn assert_task_error_kept(on: &Log, off: &Log) {
    let (e_on, e_off) = (on.max_error(), off.max_error());
    assert!(
        e_on <= e_off * (1.0 + TASK_ERROR_ALLOWANCE),
        "max task error {e_on} m with the posture law, {e_off} m without"
    );
    // And the tip ends where the reference does, within the same residual.
    assert!(norm(on.last().error()) <= e_off * (1.0 + TASK_ERROR_ALLOWANCE));
}

#[test]
fn under_the_circle_weight_the_posture_law_pulls_the_arm_back_without_disturbing_the_task() {
    let (off, on) = (circle(1.0, 0.0), circle(1.0, GAIN));
    // Measured: the arm leaves its rest posture by 1.95 rad without the law (it stretches as
    // the platform spins), 1.37 rad with it; max task error 0.083 mm off, 0.044 mm on.
    let (d_off, d_on) = (posture_deviation(&off), posture_deviation(&on));
    assert!(
        d_on < d_off,
        "deviation {d_on} rad with the law, {d_off} rad without"
    );
    assert_task_error_kept(&on, &off);
}

#[test]
fn the_arm_deviation_falls_as_1_over_k_and_reaches_0_01_rad_with_a_heavy_arm_weight() {
    // k ≈ 3·10⁵ and 3·10⁶ (the circle's ≈ 600, times 500 and 5000).
    let (heavy, heavier) = (circle(500.0, GAIN), circle(5000.0, GAIN));
    let (d, d_heavier) = (posture_deviation(&heavy), posture_deviation(&heavier));
    // First order in 1/k (module doc); 10 % for the neglected orders (measured 1.5 %).
    let ratio = d / d_heavier;
    assert!(
        (ratio - 10.0).abs() < 1.0,
        "deviation {d} rad at k × 500, {d_heavier} rad at k × 5000: ratio {ratio}"
    );
    // Measured 0.0061 rad, the largest at t ≈ 2.4 s (the second lap), not growing after.
    assert!(d_heavier < 0.01, "{d_heavier} rad");
    // Without the law the arm drifts even under this weight (0.47 rad by 10 s); the tip's
    // error is kept (0.0420 mm off, 0.0425 mm on).
    let off = circle(5000.0, 0.0);
    assert!(posture_deviation(&off) > 10.0 * d_heavier);
    assert_task_error_kept(&heavier, &off);
}
