//! The thesis's qualitative claims of chapter 5, asserted on the simulated experiments.

use sim::linalg::norm;
use sim::run::simulate;
use sim::scenarios::{Log, Scenario};

fn run(scenario: Scenario) -> Vec<Log> {
    scenario
        .setups()
        .iter()
        .map(|s| simulate(s, || {}))
        .collect()
}

fn platform_moved(log: &Log) -> f64 {
    let (a, b) = (&log.samples[0], log.last());
    norm([b.q[0] - a.q[0], b.q[1] - a.q[1]])
}

#[test]
fn at_a_period_of_0_1_s_velocity_control_is_far_worse_than_combined_and_torque() {
    let [velocity, combined, torque] = <[Log; 3]>::try_from(run(Scenario::CircleFast)).unwrap();
    let ratio = velocity.aiae() / combined.aiae().max(torque.aiae());
    // 5.1.1: "much larger"; here about 50×.
    assert!(ratio > 20.0, "velocity / combined AIAE = {ratio}");
    let pair = combined.aiae() / torque.aiae();
    assert!(
        (0.5..2.0).contains(&pair),
        "combined / torque AIAE = {pair}"
    );
}

#[test]
fn at_a_period_of_1_s_all_three_stay_within_a_centimetre() {
    for log in run(Scenario::CircleSlow) {
        assert!(
            log.stop.is_none() && log.max_error() < 0.01,
            "{}: {} m",
            log.setup.name,
            log.max_error()
        );
    }
}

#[test]
fn a_platform_force_moves_the_torque_controlled_platform_only() {
    let [velocity, combined, torque] = <[Log; 3]>::try_from(run(Scenario::PlatformForce)).unwrap();
    // 5.1.3: combined = velocity control, the platform's own loop rejects the force (its
    // integrator holds the offset at 4F/(m ω²) ≈ 20 µm, tests/plant.rs).
    assert!(platform_moved(&combined) < 1e-3 && platform_moved(&velocity) < 1e-3);
    assert!(
        platform_moved(&torque) > 0.1,
        "torque-controlled platform moved {} m",
        platform_moved(&torque)
    );
    // The tip stays on target under all three.
    for log in [&velocity, &combined, &torque] {
        assert!(log.max_error() < 1e-3, "{}", log.setup.name);
    }
}

#[test]
fn a_force_on_segment_2_is_resisted_by_velocity_control_and_yielded_to_by_the_others() {
    let [velocity, combined, torque] = <[Log; 3]>::try_from(run(Scenario::SegmentForce)).unwrap();
    let posture_change = |log: &Log| {
        (3..7)
            .map(|i| (log.last().q[i] - log.samples[0].q[i]).abs())
            .fold(0.0, f64::max)
    };
    // Velocity control: the local loops hold the posture (a 2° give until their integrators
    // take the load); combined and torque: the arm yields by far more.
    let (v, c, t) = (
        posture_change(&velocity),
        posture_change(&combined),
        posture_change(&torque),
    );
    assert!(v < 0.05, "velocity control is rigid: {v} rad");
    assert!(
        c > 5.0 * v && t > 5.0 * v,
        "the arm yields: {c}, {t} rad against {v}"
    );
    // Combined: the platform drifts a little; torque: the whole system yields.
    assert!(platform_moved(&velocity) < 1e-3);
    assert!(platform_moved(&torque) > 2.0 * platform_moved(&combined));
}

#[test]
fn pushing_into_an_object_velocity_control_is_stiff_the_others_compliant() {
    let [velocity, combined, torque] = <[Log; 3]>::try_from(run(Scenario::TipForce)).unwrap();
    let (fv, fc, ft) = (
        norm(velocity.last().force),
        norm(combined.last().force),
        norm(torque.last().force),
    );
    assert!(fv > 5.0 * fc.max(ft), "forces {fv} {fc} {ft}");
    let error = |log: &Log| norm(log.last().error());
    assert!(error(&velocity) < 0.5 * error(&combined).min(error(&torque)));
}

#[test]
fn the_fixed_base_arm_loses_the_large_circle_and_the_mobile_manipulator_tracks_it() {
    let [fixed, mobile] = <[Log; 2]>::try_from(run(Scenario::LargeCircle)).unwrap();
    assert!(
        matches!(fixed.stop, Some(sim::run::Stop::Lost { .. })),
        "{:?}",
        fixed.stop
    );
    assert!(mobile.stop.is_none());
    assert!(mobile.aiae() < 0.012, "mobile AIAE {} m", mobile.aiae());
    // In the same class as the small circle inside the arm's workspace (5.2.2).
    let small = run(Scenario::SmallCircle);
    let ratio = mobile.aiae() / small[1].aiae();
    assert!((0.5..2.0).contains(&ratio), "{ratio}");
}

#[test]
fn obstacles_change_the_platform_path_but_not_the_error_class() {
    let free = run(Scenario::LargeCircle).remove(1);
    let avoiding = run(Scenario::Obstacles).remove(0);
    let apart = free
        .samples
        .iter()
        .zip(&avoiding.samples)
        .map(|(a, b)| norm([a.q[0] - b.q[0], a.q[1] - b.q[1]]))
        .fold(0.0, f64::max);
    assert!(apart > 0.05, "platform paths differ by at most {apart} m");
    let ratio = avoiding.aiae() / free.aiae();
    assert!((0.5..2.0).contains(&ratio), "AIAE ratio {ratio}");
    // The repulsion (4.1) was active.
    assert!(avoiding.samples.iter().any(|s| norm(s.repulsion) > 0.01));
}

#[test]
fn an_unsensed_obstacle_at_the_arm_is_pushed_against_and_yielded_to() {
    let [free, touching] = <[Log; 2]>::try_from(run(Scenario::Obstacles)).unwrap();
    assert!(touching.stop.is_none(), "{:?}", touching.stop);
    let peak = touching
        .samples
        .iter()
        .map(|s| norm(s.force))
        .fold(0.0, f64::max);
    assert!(peak > 10.0, "the links press on the post: {peak} N");
    // 5.2.3: the error stays in the same class.
    let ratio = touching.aiae() / free.aiae();
    assert!((0.5..2.0).contains(&ratio), "AIAE ratio {ratio}");
}

#[test]
fn along_a_wall_the_tip_presses_and_slides_and_the_error_stays_in_class() {
    let wall = run(Scenario::Wall).remove(0);
    let free = run(Scenario::LargeCircle).remove(1);
    assert!(wall.stop.is_none());
    let sim::plant::Load::Surface { origin, .. } = wall.setup.loads[0] else {
        panic!("the wall")
    };
    let contact =
        wall.samples.iter().filter(|s| norm(s.force) > 0.0).count() as f64 / xr4000_arm4::RATE;
    assert!(contact > 2.0, "in contact for {contact} s");
    // The tip stays at the face (a stiff wall: under a millimetre in).
    assert!(wall.samples.iter().all(|s| s.x[1] < origin[1] + 1e-3));
    // The platform never reaches the wall.
    assert!(
        wall.samples
            .iter()
            .all(|s| s.q[1] + sim::geometry::PLATFORM_RADIUS < origin[1])
    );
    let ratio = wall.aiae() / free.aiae();
    assert!((0.5..3.0).contains(&ratio), "AIAE ratio {ratio}");
}
