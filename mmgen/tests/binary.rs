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
fn params_prints_the_thesis_robots_twelve_base_parameters() {
    let out = mmgen(&["params", "robots/xr4000_arm4.toml"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.starts_with("12 base parameters of the arm rows"),
        "{text}"
    );
    // β1 regroups the masses of the links beyond joint q4 at a₄² = 0.184².
    assert!(
        text.contains(
            "β1 = ZZ[q4] − 0.033856 M[q4] − 0.033856 M[q5] − 0.033856 M[q6] − 0.033856 M[q7]"
        ),
        "{text}"
    );
    assert!(text.contains("β12 = MY[q7]"), "{text}");
}

#[test]
fn params_rejects_invalid_files_with_exit_2() {
    for args in [
        &["params", "tests/descriptions/invalid/toml_syntax.toml"][..],
        &["params", "no/such/file.toml"],
        &["params"],
    ] {
        let out = mmgen(args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(out.stdout.is_empty(), "{args:?}");
    }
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

/// A scratch copy of the thesis robot's description and generated crate, laid out like the
/// repository, in a fresh temporary directory.
fn scratch(name: &str) -> std::path::PathBuf {
    let root = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    let dir = std::env::temp_dir().join(format!("mmgen-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    std::fs::create_dir_all(dir.join("generated/xr4000_arm4/src")).unwrap();
    // The runtime's manifest beside generated/ tells mmgen it writes into the mmgen workspace
    // (the emitted Cargo.toml then names the runtime by path).
    std::fs::create_dir_all(dir.join("mmgen-runtime")).unwrap();
    std::fs::copy(
        root.join("mmgen-runtime/Cargo.toml"),
        dir.join("mmgen-runtime/Cargo.toml"),
    )
    .unwrap();
    std::fs::copy(
        root.join("robots/xr4000_arm4.toml"),
        dir.join("robots/xr4000_arm4.toml"),
    )
    .unwrap();
    std::fs::copy(
        root.join("generated/xr4000_arm4/Cargo.toml"),
        dir.join("generated/xr4000_arm4/Cargo.toml"),
    )
    .unwrap();
    for entry in std::fs::read_dir(root.join("generated/xr4000_arm4/src")).unwrap() {
        let path = entry.unwrap().path();
        std::fs::copy(
            &path,
            dir.join("generated/xr4000_arm4/src")
                .join(path.file_name().unwrap()),
        )
        .unwrap();
    }
    dir
}

fn mmgen_in(dir: &std::path::Path, args: &[&str]) -> (Option<i32>, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_mmgen"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn snapshot_dir(dir: &std::path::Path) -> Vec<(std::path::PathBuf, Vec<u8>)> {
    let mut files = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                files.push((p.clone(), std::fs::read(&p).unwrap()));
            }
        }
    }
    files.sort();
    files
}

#[test]
fn check_detects_an_edited_mass_and_regeneration_fixes_it() {
    let dir = scratch("drift");
    let (code, out, err) = mmgen_in(&dir, &["robots/xr4000_arm4.toml", "--check"]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(out.contains("up to date"), "{out}");
    // Edit link 4's mass.
    let path = dir.join("robots/xr4000_arm4.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("mass = 0.900", "mass = 0.950");
    std::fs::write(&path, text).unwrap();
    let before = snapshot_dir(&dir.join("generated"));
    let (code, _, err) = mmgen_in(&dir, &["robots/xr4000_arm4.toml", "--check"]);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("generated/xr4000_arm4/src/model.rs is out of date"),
        "{err}"
    );
    assert!(
        err.contains("cargo run --release -p mmgen -- robots/xr4000_arm4.toml"),
        "{err}"
    );
    assert_eq!(
        snapshot_dir(&dir.join("generated")),
        before,
        "--check must not write"
    );
    // Regenerate: then it is up to date again, and no temporary files are left behind.
    let (code, out, err) = mmgen_in(&dir, &["robots/xr4000_arm4.toml"]);
    assert_eq!(code, Some(0), "{err}");
    assert!(
        out.contains("written") && out.contains("arm_torque"),
        "{out}"
    );
    let (code, _, _) = mmgen_in(&dir, &["robots/xr4000_arm4.toml", "--check"]);
    assert_eq!(code, Some(0));
    assert!(
        snapshot_dir(&dir)
            .iter()
            .all(|(p, _)| !p.to_string_lossy().contains("mmgen-tmp"))
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn invalid_input_exits_2_and_touches_nothing() {
    let dir = scratch("invalid");
    let path = dir.join("robots/xr4000_arm4.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("mass = 0.900", "mass = -0.900");
    std::fs::write(&path, text).unwrap();
    let before = snapshot_dir(&dir.join("generated"));
    for args in [
        &["robots/xr4000_arm4.toml"][..],
        &["robots/xr4000_arm4.toml", "--check"],
        &["stats", "robots/xr4000_arm4.toml"],
    ] {
        let (code, _, err) = mmgen_in(&dir, args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(
            err.contains("robots/xr4000_arm4.toml:") && err.contains("must be ≥ 0"),
            "{err}"
        );
        assert!(!err.contains("panicked"));
    }
    assert_eq!(snapshot_dir(&dir.join("generated")), before);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn stale_files_in_a_generated_crate_are_reported_and_removed() {
    let dir = scratch("stale");
    std::fs::write(
        dir.join("generated/xr4000_arm4/src/old.rs"),
        "// @generated by `mmgen robots/xr4000_arm4.toml`. Do not edit.\n// an old module",
    )
    .unwrap();
    // A file without the header is someone else's: left alone, not reported.
    std::fs::write(dir.join("generated/xr4000_arm4/NOTES.md"), "mine").unwrap();
    let (code, _, err) = mmgen_in(&dir, &["robots/xr4000_arm4.toml", "--check"]);
    assert_eq!(code, Some(1));
    assert!(
        err.contains("old.rs is not produced by the generator"),
        "{err}"
    );
    let (code, _, _) = mmgen_in(&dir, &["robots/xr4000_arm4.toml"]);
    assert_eq!(code, Some(0));
    assert!(!dir.join("generated/xr4000_arm4/src/old.rs").exists());
    assert!(dir.join("generated/xr4000_arm4/NOTES.md").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_wrong_out_directory_does_not_overwrite_foreign_files() {
    let dir = scratch("foreign");
    // `--out` pointing at a directory whose `xr4000_arm4/Cargo.toml` is someone else's.
    let foreign = dir.join("elsewhere/xr4000_arm4");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("Cargo.toml"), "[package]\nname = \"mine\"\n").unwrap();
    let (code, _, err) = mmgen_in(&dir, &["robots/xr4000_arm4.toml", "--out", "elsewhere"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("was not generated by mmgen"), "{err}");
    assert_eq!(
        std::fs::read_to_string(foreign.join("Cargo.toml")).unwrap(),
        "[package]\nname = \"mine\"\n"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn headers_do_not_depend_on_how_the_path_is_written() {
    let dir = scratch("paths");
    for args in [
        &["./robots/xr4000_arm4.toml", "--check"][..],
        &["robots/../robots/xr4000_arm4.toml", "--check"],
    ] {
        let (code, out, err) = mmgen_in(&dir, args);
        assert_eq!(code, Some(0), "{args:?}: {out}{err}");
    }
    // From a subdirectory, with --out pointing back at the workspace's generated/.
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    let (code, out, err) = mmgen_in(
        &dir.join("sub"),
        &[
            "../robots/xr4000_arm4.toml",
            "--out",
            "../generated",
            "--check",
        ],
    );
    assert_eq!(code, Some(0), "{out}{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn numbers_of_17_significant_digits_derive_and_emit() {
    let dir = scratch("precise");
    let path = dir.join("robots/xr4000_arm4.toml");
    // CAD-style values with 16–17 significant digits; once they overflowed 128-bit rationals.
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("mass = 0.900", "mass = 1.2345678901723")
        .replace(
            "a = 0.184\ntheta = 0\nd = 0\nmass = 0.500",
            "a = 0.1234567890123456\ntheta = 0\nd = 0\nmass = 0.51234567893",
        )
        .replace(
            "com = [\"-0.184 / 2\", 0, 0]",
            "com = [-0.0617283945061234, 0.00123456789, 0.0113456789]",
        );
    std::fs::write(&path, text).unwrap();
    let (code, out, err) = mmgen_in(&dir, &["robots/xr4000_arm4.toml"]);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(out.contains("written"), "{out}");
    let torque = std::fs::read_to_string(dir.join("generated/xr4000_arm4/src/lib.rs")).unwrap();
    assert!(torque.starts_with("// @generated by `mmgen robots/xr4000_arm4.toml`"));
    let (code, out, err) = mmgen_in(&dir, &["robots/xr4000_arm4.toml", "--check"]);
    assert_eq!(code, Some(0), "{out}{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_description_outside_the_workspace_gets_a_clean_header_path() {
    let dir = scratch("outside");
    let description = dir.join("robots/xr4000_arm4.toml");
    let out = dir.join("elsewhere/generated");
    // From the workspace root, with the description and the output both elsewhere.
    let (code, stdout, err) = mmgen_in(
        std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")),
        &[
            description.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(code, Some(0), "{stdout}{err}");
    let lib = std::fs::read_to_string(out.join("xr4000_arm4/src/lib.rs")).unwrap();
    let first = lib.lines().next().unwrap();
    assert_eq!(
        first,
        format!(
            "// @generated by `mmgen {}`. Do not edit.",
            description.display()
        )
    );
    assert!(!first["// ".len()..].contains("//"), "{first}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_crate_written_outside_the_workspace_names_the_runtime_by_version() {
    let dir = scratch("outside-version");
    let out_dir = std::env::temp_dir().join(format!("mmgen-outside-out-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out_dir);
    let (code, out, err) = mmgen_in(
        &dir,
        &[
            "robots/xr4000_arm4.toml",
            "--out",
            out_dir.to_str().unwrap(),
        ],
    );
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(out.contains("by version alone"), "{out}");
    let manifest = std::fs::read_to_string(out_dir.join("xr4000_arm4/Cargo.toml")).unwrap();
    assert!(
        manifest.contains("mmgen-runtime = { version = \"="),
        "{manifest}"
    );
    assert!(!manifest.contains("path ="), "{manifest}");
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&out_dir);
}

#[test]
fn runtime_names_the_runtime_by_a_path_relative_to_the_crate() {
    let dir = scratch("runtime-flag");
    let out_dir = dir.join("far/away/crates");
    let runtime = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../mmgen-runtime"));
    let args = [
        "robots/xr4000_arm4.toml",
        "--out",
        out_dir.to_str().unwrap(),
        "--runtime",
        runtime.to_str().unwrap(),
    ];
    let (code, out, err) = mmgen_in(&dir, &args);
    assert_eq!(code, Some(0), "{out}{err}");
    assert!(!out.contains("by version alone"), "{out}");
    let crate_dir = out_dir.join("xr4000_arm4");
    let manifest = std::fs::read_to_string(crate_dir.join("Cargo.toml")).unwrap();
    let line = manifest
        .lines()
        .find(|l| l.starts_with("mmgen-runtime = { path = \""))
        .unwrap_or_else(|| panic!("{manifest}"));
    let relative = line["mmgen-runtime = { path = \"".len()..]
        .split('"')
        .next()
        .unwrap();
    assert!(relative.starts_with(".."), "{relative}");
    // The relative path, followed from the crate, is the runtime.
    assert_eq!(
        crate_dir.join(relative).canonicalize().unwrap(),
        runtime.canonicalize().unwrap()
    );
    // The same flags check clean; a directory that is not the runtime is a clear error.
    let mut check = args.to_vec();
    check.push("--check");
    let (code, out, err) = mmgen_in(&dir, &check);
    assert_eq!(code, Some(0), "{out}{err}");
    let (code, _, err) = mmgen_in(
        &dir,
        &[
            "robots/xr4000_arm4.toml",
            "--out",
            out_dir.to_str().unwrap(),
            "--runtime",
            "robots",
        ],
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("no mmgen-runtime crate there"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn two_descriptions_at_once_are_refused_with_a_plain_message() {
    let out = mmgen(&[
        "robots/xr4000_arm4.toml",
        "robots/scara_lift.toml",
        "--check",
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("one description at a time"), "{stderr}");
    assert!(!stderr.contains("subcommand"), "{stderr}");
}

#[test]
fn numbers_too_large_for_f64_are_an_error_not_a_panic() {
    let dir = scratch("huge");
    let path = dir.join("robots/xr4000_arm4.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    // Link 4's length, 1e308 m: valid, exact, but its square in the model has no f64.
    let huge = text.replacen("a = 0.184", "a = 1e308", 1);
    assert_ne!(huge, text);
    std::fs::write(&path, huge).unwrap();
    let before = snapshot_dir(&dir.join("generated"));
    let (code, out, err) = mmgen_in(&dir, &["robots/xr4000_arm4.toml"]);
    assert_eq!(code, Some(2), "{out}{err}");
    assert!(err.contains("beyond the range of f64"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // Nothing half-written.
    assert_eq!(snapshot_dir(&dir.join("generated")), before);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_of_a_urdf_robot_lists_its_roundings() {
    // As a user runs it from the workspace root: the URDF's locations relative as given.
    let out = mmgen(&["check", "robots/ur5_ridgeback.toml"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    insta::assert_snapshot!("check_ur5_ridgeback", stdout);
}

#[test]
fn a_urdf_given_as_the_description_is_named_and_writes_nothing() {
    let dir = scratch("urdf-given");
    std::fs::create_dir_all(dir.join("robots/urdf")).unwrap();
    let root = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    std::fs::copy(
        root.join("robots/urdf/panda.urdf"),
        dir.join("robots/urdf/panda.urdf"),
    )
    .unwrap();
    let before = snapshot_dir(&dir.join("generated"));
    for args in [
        &["robots/urdf/panda.urdf"][..],
        &["check", "robots/urdf/panda.urdf"],
        &["stats", "robots/urdf/panda.urdf"],
    ] {
        let (code, out, err) = mmgen_in(&dir, args);
        assert_eq!(code, Some(2), "{args:?}: {out}{err}");
        assert!(
            err.starts_with(
                "robots/urdf/panda.urdf:1:1: error: this is a URDF, not a TOML description"
            ),
            "{err}"
        );
        assert!(
            err.contains("[urdf]\n") && err.contains("mmgen import robots/urdf/panda.urdf --tip"),
            "{err}"
        );
    }
    assert_eq!(snapshot_dir(&dir.join("generated")), before);
    let _ = std::fs::remove_dir_all(&dir);
}
