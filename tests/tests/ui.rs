//! `mobile_manipulator!` diagnostics (trybuild): one broken rule per file under `tests/ui/`,
//! with the compiler's message checked in beside it; and user crates that compile and run.

use std::path::PathBuf;
use std::process::Command;

#[test]
fn ui() {
    place_fixtures();
    let t = trybuild::TestCases::new();
    t.compile_fail("ui/*.rs");
    t.pass("ui/pass/*.rs");
}

/// The description files the pass cases read, copied beside the manifest of the crate trybuild
/// generates. The macro resolves `path` against that crate's `CARGO_MANIFEST_DIR`,
/// `<target>/tests/trybuild/mmgen-tests/`, which moves with the target directory, so no
/// relative path from there back into the checkout works for every `CARGO_TARGET_DIR`.
fn place_fixtures() {
    let robots = trybuild_project_dir().join("robots");
    std::fs::create_dir_all(robots.join("urdf")).unwrap();
    let checkout = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../robots");
    for name in [
        "xr4000_arm4.toml",
        "ur5_ridgeback.toml",
        "urdf/ur5_robot.urdf",
    ] {
        std::fs::copy(checkout.join(name), robots.join(name)).unwrap();
    }
}

/// Where trybuild builds: it asks `cargo metadata` for the target directory (so the
/// environment, a config file or the default decide), and appends `tests/trybuild/<package>`.
fn trybuild_project_dir() -> PathBuf {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let output = Command::new(cargo)
        .args(["metadata", "--no-deps", "--format-version=1"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(output.status.success(), "cargo metadata failed");
    let metadata: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let target = metadata["target_directory"].as_str().unwrap();
    PathBuf::from(target)
        .join("tests/trybuild")
        .join(env!("CARGO_PKG_NAME"))
}
