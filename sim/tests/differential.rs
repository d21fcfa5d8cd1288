//! The UR5 on a differential-drive base (`sim differential`): both paths are tracked with the
//! drive within its limits, the base turns into the sideways line, and without the heading law
//! the same line is not tracked.

use sim::differential::{Setup, Summary, simulate, simulate_with, summarise};
use ur5_differential::{CONFIG, DRIVE, Heading};

fn within_limits(s: &Summary) {
    for i in 0..2 {
        assert!(
            s.peak_command[i] <= DRIVE.velocity[i] * (1.0 + 1e-9),
            "{s:?}"
        );
        // The rate of the reference between samples: the step keeps |Δν/Δt| ≤ the limit.
        assert!(
            s.peak_rate[i] <= DRIVE.acceleration[i] * (1.0 + 1e-6),
            "{s:?}"
        );
    }
    assert!(!s.faulted, "{s:?}");
}

#[test]
fn the_circle_is_tracked_within_the_drive_s_limits() {
    let s = summarise(&simulate(&Setup::CIRCLE));
    within_limits(&s);
    // An exact model and measured (v, ω): what is left is the 0.35 s delay's, compensated by
    // the arm.
    assert!(s.rms < 1e-5 && s.max < 1e-4, "{s:?}");
    // The platform took part: it drove and turned.
    assert!(s.travel > 1.0 && s.final_heading.abs() > 1.0, "{s:?}");
}

#[test]
fn the_sideways_line_is_taken_by_the_arm_while_the_base_turns() {
    let on = summarise(&simulate(&Setup::SIDEWAYS));
    within_limits(&on);
    assert!(on.rms < 1e-5 && on.max < 1e-4, "{on:?}");
    // The base turned towards the line (world y) by more than 45°.
    assert!(on.final_heading > 0.8, "{on:?}");
    // Without the heading law the base hardly turns, the arm stretches out and the task is
    // lost by three orders of magnitude.
    let config = ur5_differential::Config {
        heading: Heading::OFF,
        ..CONFIG
    };
    let off = summarise(&simulate_with(&Setup::SIDEWAYS, config));
    assert!(off.final_heading < 0.3, "{off:?}");
    assert!(off.rms > 1000.0 * on.rms, "{off:?} against {on:?}");
    assert!(
        off.arm_excursion > 2.0 * on.arm_excursion,
        "{off:?} against {on:?}"
    );
}

#[test]
fn the_plant_s_delay_is_the_description_s() {
    use toml::de::{DeTable, DeValue};
    let text = include_str!("../../robots/ur5_differential.toml");
    let doc = DeTable::parse(text).unwrap();
    let DeValue::Table(platform) = doc.get_ref()["platform"].get_ref() else {
        panic!("[platform]")
    };
    let DeValue::Float(delay) = platform["delay"].get_ref() else {
        panic!("platform.delay as a number")
    };
    let delay: f64 = delay.as_str().parse().unwrap();
    assert_eq!(delay, sim::differential::DELAY);
}
