//! The real `mmgen` binary: exit codes and no panics, as a user sees them.

use std::process::Command;

fn mmgen(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_mmgen"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .expect("the mmgen binary runs")
}

#[test]
fn check_accepts_the_thesis_robot() {
    let out = mmgen(&["check", "robots/xr4000_arm4.toml"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&out.stdout).contains("robots/xr4000_arm4.toml: ok"));
}

#[test]
fn check_rejects_invalid_files_with_exit_2_and_no_backtrace() {
    for args in [
        &[
            "check",
            "tests/descriptions/invalid/several_errors_reported_together.toml",
        ][..],
        &["check", "tests/descriptions/invalid/toml_syntax.toml"],
        &["check", "no/such/file.toml"],
        &["check"],
    ] {
        let out = mmgen(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(
            !stderr.contains("panicked") && !stderr.contains("backtrace"),
            "{stderr}"
        );
    }
}
