//! The runtime's null-space posture law (`Config::posture`: the arm's secondary acceleration
//! `K_r² (q_rest − q) − 2 K_r q̇`, the platform taking the task, projected by N) on the thesis
//! robot, over the chapter-5 circle
//! (5.1.1: r = 1 m, T = 1 s, the ideal platform of the comparison), run for 10 s: nine and a
//! half laps, so that a drift of the arm would show.
//!
//! The rest posture is the arm's starting one, K_r = 10 /s (the arm's return is critically
//! damped at that rate; K_r·dt = 0.02 at 500 Hz). The law takes the arm to its rest through
//! the null space and hands the task to the platform, which on this planar task (J_p of full
//! row rank) can take it all: the arm then follows its own law exactly and deviates from the
//! rest only by what holding each command for a period leaves.
//!
//! (A velocity-level reference φ̇ = K_r (q_rest − q) through (3.4), tried first, left the arm
//! 1.37 rad from its rest here: under the circle's weight (k ≈ 600) the weighted inverse keeps
//! giving the light arm its share of the task velocity, and a first-order pull back settles
//! at about that share over K_r.)

use sim::control::Scheme;
use sim::run::simulate;
use sim::scenarios::{CIRCLE_WEIGHT, Log, Scenario};
use xr4000_arm4::{Config, N, P, Posture};

/// K_r, 1/s (see the module doc).
const GAIN: f64 = 10.0;

/// The arm's largest deviation from the rest posture (its starting one) over a run, rad.
fn posture_deviation(log: &Log) -> f64 {
    log.samples
        .iter()
        .flat_map(|s| (P..N).map(move |i| (s.q[i] - log.setup.q0[i]).abs()))
        .fold(0.0, f64::max)
}

/// The combined-control run of the 1 s circle for 10 s, with the circle's weight law and the
/// posture law at `gain` (0: off).
fn circle(gain: f64) -> Log {
    let mut setup = Scenario::CircleSlow
        .setups()
        .into_iter()
        .find(|s| s.scheme == Scheme::Combined)
        .expect("the circle runs under combined control");
    setup.duration = 10.0;
    setup.config = Config {
        weight: CIRCLE_WEIGHT,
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

#[test]
fn the_posture_law_holds_the_arm_at_rest_over_the_circle_and_keeps_the_task() {
    let (off, on) = (circle(0.0), circle(GAIN));
    let (d_off, d_on) = (posture_deviation(&off), posture_deviation(&on));
    println!(
        "deviation from rest: {d_off:.3e} rad off, {d_on:.3e} rad on; max task error {:.3e} m off, {:.3e} m on",
        off.max_error(),
        on.max_error()
    );
    // The bound: within 0.01 rad of the rest over the 10 s (measured 3.9·10⁻³ rad;
    // 1.95 rad without the law).
    assert!(
        d_on < 0.01,
        "deviation {d_on} rad with the law ({d_off} rad without)"
    );
    // The task stays exact in continuous time (J N = 0); what the 2 ms hold of each command
    // leaves grows with the motion of the joints doing the task, and the 180 kg platform now
    // carries the whole circle (40 m/s² centripetal): 0.083 mm → 0.27 mm measured. Both stay
    // under 1 mm, a thousandth of the radius.
    assert!(
        on.max_error() < 1e-3 && off.max_error() < 1e-3,
        "{} m, {} m",
        on.max_error(),
        off.max_error()
    );
}
