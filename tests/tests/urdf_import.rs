//! `mmgen import`: the printed description reads back to the same model as the `[urdf]` form
//! of the same chain on the same platform — joints, link bodies, base, task, constant angles
//! and roundings — for the UR5 and the Panda and for robots that exercise the corners (names
//! that are not identifiers, continuous and off-chain joints, tilted axes, turned inertias).

use mmgen::{Robot, Rounding};

fn run(args: &[&str]) -> (u8, String, String) {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = mmgen::cli::run(args.iter().copied(), &mut out, &mut err);
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

/// `mmgen import urdf --tip tip [extra…]`, which must succeed; its output, read back.
fn import(urdf: &str, tip: &str, extra: &[&str]) -> (String, Robot) {
    let mut args = vec!["mmgen", "import", urdf, "--tip", tip];
    args.extend_from_slice(extra);
    let (code, out, err) = run(&args);
    assert_eq!((code, err.as_str()), (0, ""), "{args:?}");
    let robot = Robot::from_toml("imported.toml", &out).unwrap_or_else(|e| panic!("{e}\n{out}"));
    (out, robot)
}

/// A description with an `[urdf]` table, at `at` (its `file` is relative to that).
fn urdf_form(
    at: &str,
    name: &str,
    file: &str,
    root: Option<&str>,
    tip: &str,
    platform: &str,
) -> Robot {
    let root = root.map_or(String::new(), |r| format!("root = \"{r}\"\n"));
    let text = format!(
        "name = \"{name}\"\ngravity = [0, 0, -9.81]\n\n[urdf]\nfile = \"{file}\"\n{root}tip = \"{tip}\"\n\n[platform]\n{platform}\n\n[task]\nkind = \"position\"\n"
    );
    Robot::from_toml(at, &text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// What a rounding is, without where it was written (the two forms write it in two files).
fn rounded(r: &[Rounding]) -> Vec<(mmgen::ConstantAngle, i64)> {
    r.iter()
        .map(|r| (r.angle.clone(), r.quarter_turns))
        .collect()
}

fn assert_same_model(imported: &Robot, expected: &Robot) {
    assert_eq!(imported.joints, expected.joints);
    assert_eq!(imported.base, expected.base);
    assert_eq!(imported.task, expected.task);
    assert_eq!(imported.platform, expected.platform);
    assert_eq!(imported.constant_angles, expected.constant_angles);
    assert_eq!(rounded(&imported.roundings), rounded(&expected.roundings));
    // And everything else: the whole robot but where the roundings were written and the files
    // read (the [urdf] form also read its URDF).
    let mut located = imported.clone();
    located.roundings = expected.roundings.clone();
    located.files = expected.files.clone();
    assert_eq!(&located, expected);
}

const UR5: &str = "../robots/urdf/ur5_robot.urdf";
const PANDA: &str = "../robots/urdf/panda.urdf";

#[test]
fn the_ur5_on_a_platform_reads_back_as_its_urdf_form() {
    let (_, imported) = import(
        UR5,
        "tool0",
        &["--root", "world", "--dof", "3", "--name", "ur5_ridgeback"],
    );
    let expected = urdf_form(
        "../robots/check.toml",
        "ur5_ridgeback",
        "urdf/ur5_robot.urdf",
        Some("world"),
        "tool0",
        "dof = 3",
    );
    assert_same_model(&imported, &expected);
    assert_eq!((imported.n(), imported.p()), (9, 3));
    // Its 12-digit quarter turns are read as quarter turns by both.
    assert_eq!(imported.roundings.len(), expected.roundings.len());
    assert!(imported.roundings.len() >= 4, "{:?}", imported.roundings);
    assert!(imported.constant_angles.is_empty());
}

#[test]
fn the_ur5_reads_back_on_every_platform() {
    for (flags, platform) in [
        (&["--dof", "0"][..], "dof = 0"),
        (&["--dof", "1"], "dof = 1"),
        (&["--motions", "x,yaw"], "motions = [\"x\", \"yaw\"]"),
        (&["--motions", "y"], "motions = [\"y\"]"),
        (&[], "dof = 3"),
    ] {
        let mut extra = vec!["--name", "ur5"];
        extra.extend_from_slice(flags);
        let (_, imported) = import(UR5, "tool0", &extra);
        let expected = urdf_form(
            "../robots/check.toml",
            "ur5",
            "urdf/ur5_robot.urdf",
            None,
            "tool0",
            platform,
        );
        assert_same_model(&imported, &expected);
    }
    // From base_link (`world` above it is left out) to ee_link, on a branch beside tool0.
    let (_, imported) = import(UR5, "ee_link", &["--root", "base_link"]);
    let expected = urdf_form(
        "../robots/check.toml",
        "ur5",
        "urdf/ur5_robot.urdf",
        Some("base_link"),
        "ee_link",
        "dof = 3",
    );
    assert_same_model(&imported, &expected);
}

#[test]
fn the_panda_reads_back_with_its_constant_angle() {
    for (flags, platform) in [
        (&["--dof", "3"][..], "dof = 3"),
        (&["--motions", "y,yaw"], "motions = [\"y\", \"yaw\"]"),
    ] {
        let mut extra = vec!["--root", "panda_link0"];
        extra.extend_from_slice(flags);
        let (text, imported) = import(PANDA, "panda_link8", &extra);
        let expected = urdf_form(
            "../robots/check.toml",
            "panda",
            "urdf/panda.urdf",
            Some("panda_link0"),
            "panda_link8",
            platform,
        );
        assert_same_model(&imported, &expected);
        // The hand's −π/4 yaw is a constant-angle symbol of both, written as the URDF writes it.
        assert_eq!(imported.constant_angles.len(), 1);
        assert!(
            text.contains("origin = { rpy = [0, 0, -0.7853981633974483] }"),
            "{text}"
        );
        // `mmgen check` lists it with its value.
        let summary = expected.to_string();
        assert!(
            summary.contains("\n  φ1 = -0.7853981633974483 rad\n"),
            "{summary}"
        );
        assert!(!summary.contains("DH convention"), "{summary}");
        // The fingers are frozen: seven arm joints, and the task on panda_joint8's frame.
        assert_eq!(imported.m(), 7);
        assert!(text.contains("link = \"panda_joint8\""), "{text}");
    }
}

#[test]
fn the_ur5_import_reads_as_a_reviewable_description() {
    let (text, _) = import(UR5, "tool0", &["--root", "world"]);
    insta::assert_snapshot!("ur5_import", text);
}

/// A small URDF with the corners of the format, written to a scratch directory.
const CORNERS: &str = r#"<?xml version="1.0"?>
<robot name="Corner-Case 2">
  <link name="base-plate">
    <inertial>
      <origin xyz="0.1 0 -0.05" rpy="0 0 0.3"/>
      <mass value="20"/>
      <inertia ixx="1" ixy="0.1" ixz="0" iyy="2" iyz="0" izz="2.5"/>
    </inertial>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0.25 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.15 0 0"/>
      <mass value="1.5e0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="wheel">
    <inertial>
      <mass value="3"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <link name="massless"/>
  <link name="tool"/>
  <joint name="1st joint" type="continuous">
    <parent link="base-plate"/>
    <child link="link1"/>
    <origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/>
    <limit effort="40" velocity="2" lower="-1" upper="1"/>
  </joint>
  <joint name="wheel_joint" type="continuous">
    <parent link="base-plate"/>
    <child link="wheel"/>
    <origin xyz="0 0.3 0" rpy="1.5707963 0 0"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.4" rpy="0 0.5 0"/>
    <axis xyz="1 1 0"/>
    <limit effort="100" velocity="0.5" lower="0" upper="0.3"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="link2"/>
    <child link="massless"/>
    <origin xyz="0.3 0 0"/>
    <axis xyz="0 3 4"/>
    <limit effort="10" velocity="1.5"/>
  </joint>
  <joint name="tool.joint" type="fixed">
    <parent link="massless"/>
    <child link="tool"/>
    <origin xyz="0.05 0 0" rpy="0 0 -0.3"/>
  </joint>
</robot>
"#;

fn scratch(name: &str, files: &[(&str, &str)]) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("mmgen-import-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (file, text) in files {
        std::fs::write(dir.join(file), text).unwrap();
    }
    dir
}

#[test]
fn corner_cases_read_back_exactly() {
    let dir = scratch("corners", &[("corners.urdf", CORNERS)]);
    let urdf = dir.join("corners.urdf");
    let (text, imported) = import(urdf.to_str().unwrap(), "tool", &["--dof", "2"]);
    let expected = urdf_form(
        dir.join("check.toml").to_str().unwrap(),
        "corner_case_2",
        "corners.urdf",
        None,
        "tool",
        "dof = 2",
    );
    // The joints' names are identifiers already but for the one with a space, which is fixed
    // (its name is not in the model).
    let names: Vec<&str> = imported.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["x", "y", "_1st_joint", "slide", "elbow"]);
    // The URDF form keeps the URDF's name for the movable joint; otherwise the two are one model.
    let mut renamed = expected.clone();
    renamed.joints[2].name = "_1st_joint".into();
    assert_same_model(&imported, &renamed);
    // The tilted axes and turned inertias are constant-angle symbols, the near quarter turn of
    // the (frozen) wheel a rounding.
    assert!(
        imported.constant_angles.len() >= 5,
        "{:?}",
        imported.constant_angles
    );
    assert_eq!(imported.roundings.len(), 1);
    // A continuous joint has no position limits, whatever <limit> says.
    assert!(
        text.contains("limits = { velocity = 2, torque = 40 }"),
        "{text}"
    );
    assert!(text.contains("name = \"base_plate\""), "{text}");
    assert!(text.contains("name = \"tool_joint\""), "{text}");
    assert!(
        text.contains("continuous off the chain, frozen at zero"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn names_are_identifiers_and_unique() {
    // A URDF joint named like a platform motion, and two joints that become one identifier.
    let urdf = r#"<robot name="r">
  <link name="a"/><link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="c"/><link name="d"/>
  <joint name="x" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint>
  <joint name="j-1" type="fixed"><parent link="b"/><child link="c"/></joint>
  <joint name="j.1" type="fixed"><parent link="c"/><child link="d"/></joint>
</robot>"#;
    let dir = scratch("names", &[("r.urdf", urdf)]);
    let (text, robot) = import(dir.join("r.urdf").to_str().unwrap(), "d", &[]);
    let names: Vec<&str> = robot.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["x", "y", "yaw", "x_2"]);
    assert!(
        text.contains("name = \"j_1\"") && text.contains("name = \"j_1_2\""),
        "{text}"
    );
    assert!(text.contains("link = \"j_1_2\""), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_imports_exit_2_with_located_messages() {
    let (code, out, err) = run(&["mmgen", "import", UR5, "--tip", "tool1"]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert!(
        err.starts_with(&format!("{UR5}:"))
            && err.contains("error: the tip link `tool1` is not a link of this robot"),
        "{err}"
    );
    assert!(err.contains("did you mean `tool0`?"), "{err}");
    let (code, _, err) = run(&[
        "mmgen", "import", UR5, "--tip", "tool0", "--root", "tool0_x",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("the root link `tool0_x` is not a link"),
        "{err}"
    );
    let (code, _, err) = run(&["mmgen", "import", UR5, "--tip", "world", "--root", "tool0"]);
    assert_eq!(code, 2);
    assert!(err.contains("is not below the root link"), "{err}");
    for (flags, message) in [
        (&["--motions", "x,z"][..], "unknown platform motion `z`"),
        (&["--motions", "yaw,x"], "`x` is repeated or out of order"),
        (&["--name", "UR5"], "`UR5` is not a lowercase identifier"),
        (&["--dof", "4"], "4"),
        (&["--dof", "2", "--motions", "x"], "cannot be used with"),
    ] {
        let mut args = vec!["mmgen", "import", UR5, "--tip", "tool0"];
        args.extend_from_slice(flags);
        let (code, out, err) = run(&args);
        assert_eq!((code, out.as_str()), (2, ""), "{flags:?}: {err}");
        assert!(err.contains(message), "{flags:?}: {err}");
    }
    // A TOML description is not a URDF: a located XML error.
    let (code, _, err) = run(&[
        "mmgen",
        "import",
        "../robots/xr4000_arm4.toml",
        "--tip",
        "a",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.starts_with("../robots/xr4000_arm4.toml:1:1: error: XML syntax"),
        "{err}"
    );
    let (code, _, err) = run(&["mmgen", "import", "no/such.urdf", "--tip", "a"]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read no/such.urdf"), "{err}");
}

#[test]
fn an_import_that_does_not_read_back_is_printed_and_reported() {
    // With no platform and the tip on the root, the tool is fixed to the world: the text is
    // printed for editing, and the problem reported against it.
    let (code, out, err) = run(&[
        "mmgen",
        "import",
        PANDA,
        "--tip",
        "panda_link0",
        "--dof",
        "0",
    ]);
    assert_eq!(code, 2);
    assert!(out.contains("[[joint]]"), "{out}");
    assert!(err.contains("does not read back as it stands"), "{err}");
    assert!(err.contains("panda.toml:"), "{err}");
}
