//! The `sim` binary: one scenario end to end, and usage errors.

use std::process::{Command, Output};

/// Runs `sim` with `args`; panics with its stderr unless it succeeds.
fn sim_ok(args: &[&std::ffi::OsStr]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_sim"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

#[test]
fn a_scenario_writes_its_files_and_summary() {
    let dir = std::env::temp_dir().join(format!("sim-cli-{}", std::process::id()));
    let out = sim_ok(&["--out".as_ref(), dir.as_os_str(), "circle-fast".as_ref()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("circle-fast") && stdout.contains("AIAE"),
        "{stdout}"
    );
    for file in [
        "circle-fast-error.png",
        "circle-fast-top.png",
        "circle-T0.1-velocity.csv",
        "circle-T0.1-combined.csv",
        "circle-T0.1-torque.csv",
    ] {
        assert!(dir.join(file).is_file(), "{file}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unknown_scenario_is_a_usage_error() {
    let out = Command::new(env!("CARGO_BIN_EXE_sim"))
        .arg("circle-medium")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("circle-medium"));
}

#[test]
fn a_urdf_robot_runs_the_generic_scenarios_and_writes_their_files() {
    let dir = std::env::temp_dir().join(format!("sim-cli-ur5-{}", std::process::id()));
    let args = ["--robot", "ur5_ridgeback", "--short", "all", "--out"];
    let mut args: Vec<&std::ffi::OsStr> = args.iter().map(|a| a.as_ref()).collect();
    args.push(dir.as_os_str());
    let out = sim_ok(&args);
    let stdout = String::from_utf8_lossy(&out.stdout);
    for text in [
        "circle on ur5_ridgeback",
        "push on ur5_ridgeback",
        "obstacle on ur5_ridgeback",
        "limits on ur5_ridgeback",
        "past upper",
    ] {
        assert!(stdout.contains(text), "{text}: {stdout}");
    }
    // No chapter-5 scenario on another robot, and no AIAE table.
    assert!(!stdout.contains("AIAE (5.3)"), "{stdout}");
    assert!(!dir.join("circle-T1-combined.csv").exists());
    // A pose task: the side view and the orientation error besides the error, top view and
    // joints; the push's force.
    let robot = dir.join("ur5_ridgeback");
    for file in [
        "circle-hold.csv",
        "circle-turn.csv",
        "push.csv",
        "push-hold.csv",
        "obstacle.csv",
        "limits.csv",
        "circle-error.png",
        "circle-top.png",
        "circle-side.png",
        "circle-orientation.png",
        "circle-joints.png",
        "push-force.png",
        "limits-joints.png",
    ] {
        assert!(robot.join(file).is_file(), "{file}");
    }
    let csv = std::fs::read_to_string(robot.join("circle-turn.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.contains(",x,y,z,rx,ry,rz,ex,ey,ez,e,e_rot,fx,fy,fz,"),
        "{header}"
    );
    // --short: 2 s at 500 Hz, the header and 1001 rows.
    assert_eq!(csv.lines().count(), 1002);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unknown_robot_is_a_usage_error_naming_the_known_ones() {
    let out = Command::new(env!("CARGO_BIN_EXE_sim"))
        .args(["--robot", "ur10_husky", "all"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    for name in ["ur10_husky", "xr4000_arm4", "ur5_ridgeback", "panda_mobile"] {
        assert!(stderr.contains(name), "{name}: {stderr}");
    }
}

#[test]
fn a_chapter_5_scenario_on_another_robot_is_a_usage_error() {
    let out = Command::new(env!("CARGO_BIN_EXE_sim"))
        .args(["--robot", "panda_mobile", "circle-fast"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("xr4000_arm4"));
}
