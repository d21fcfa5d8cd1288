//! The `sim` binary: one scenario end to end, and usage errors.

use std::process::Command;

#[test]
fn a_scenario_writes_its_files_and_summary() {
    let dir = std::env::temp_dir().join(format!("sim-cli-{}", std::process::id()));
    let out = Command::new(env!("CARGO_BIN_EXE_sim"))
        .args(["--out", dir.to_str().unwrap(), "circle-fast"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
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
