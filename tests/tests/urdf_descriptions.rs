//! Descriptions whose chain comes from a URDF (`[urdf]`): malformed URDFs give one located
//! message each; URDF defaults; a fixed child at an angle that is no quarter turn is lumped
//! exactly; such an angle keeps the model's numbers small; one robot written as DH rows, as
//! `origin`/`axis` joints and as a URDF gives one model; and `mmgen check` lists the angles it
//! read as quarter turns.
//!
//! Expected values are derived by hand here (or by the independent models of `common`), never
//! taken from mmgen's output.

// Matrix code reads best with explicit indices.
#![allow(clippy::needless_range_loop)]

mod common;

use std::path::{Path, PathBuf};

use mmgen::{Geometry, Link, Rational, Robot};

fn run(args: &[&str]) -> (u8, String, String) {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = mmgen::cli::run(args.iter().copied(), &mut out, &mut err);
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

fn decimal(text: &str) -> Rational {
    Rational::parse_decimal(text).unwrap()
}

/// A directory of its own for one test's files, under the target's scratch space.
fn scratch(case: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("urdf_descriptions")
        .join(case);
    std::fs::create_dir_all(&dir).unwrap();
    for (name, text) in files {
        std::fs::write(dir.join(name), text).unwrap();
    }
    dir
}

/// The robot of description `toml` whose `[urdf] file` is `robot.urdf`, holding `urdf`.
/// The robot of a description beside its URDF; without `files` (where the URDF lies differs
/// from case to case, the model does not).
fn load(case: &str, toml: &str, urdf: &str) -> Robot {
    let dir = scratch(case, &[("robot.toml", toml), ("robot.urdf", urdf)]);
    let robot = Robot::from_path(&dir.join("robot.toml")).unwrap_or_else(|e| panic!("{case}: {e}"));
    Robot {
        files: Vec::new(),
        ..robot
    }
}

// ---------------------------------------------------------------------------------------------
// 1. Malformed URDFs through a description.

const INVALID: &str = "descriptions/urdf_invalid";

/// Line and column (1-based, columns in characters) of a byte offset, counted here.
fn line_col(source: &str, offset: usize) -> (usize, usize) {
    let before = &source[..offset];
    let line = before.chars().filter(|&c| c == '\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, source[line_start..offset].chars().count() + 1)
}

/// Each case of `descriptions/urdf_invalid/`: the description, the file its one message must
/// be located in, the text it must point at (and which occurrence of it), and what it must say.
/// Every URDF there is `good.urdf` with one mistake.
const MALFORMED: &[(&str, &str, &str, usize, &str)] = &[
    // [limits] keys are joint names: a misspelt one is located at its key.
    (
        "limits_unknown_joint",
        "limits_unknown_joint.toml",
        "shoulderr",
        0,
        "unknown key `shoulderr` in [limits] (joint names)",
    ),
    // A lower limit above the URDF's upper one: located at the description's table.
    (
        "limits_lower_above_upper",
        "limits_lower_above_upper.toml",
        "{ lower = 1.5 }",
        0,
        "with these limits joint `shoulder` has lower (1.5) > upper (1)",
    ),
    // A tip the URDF does not have is the description's mistake: located at its name.
    (
        "missing_tip_link",
        "missing_tip_link.toml",
        "\"tol\"",
        0,
        "the tip link `tol` is not a link of this robot",
    ),
    // wrist's child is `base`: base → upper → base. Located at the first joint of the loop.
    (
        "loop",
        "loop.urdf",
        "<joint name=\"shoulder\"",
        0,
        "the joints form a loop",
    ),
    // `brace` holds `tool` too: located at its <child>, the third `tool` of the file.
    (
        "two_parents",
        "two_parents.urdf",
        "tool\"/>",
        2,
        "link `tool` has two parents: joints `wrist` and `brace`",
    ),
    (
        "bad_number",
        "bad_number.urdf",
        "0,1",
        0,
        "is not a decimal number",
    ),
    (
        "unknown_joint_type",
        "unknown_joint_type.urdf",
        "revolut\"",
        0,
        "unknown joint type \"revolut\"",
    ),
    (
        "zero_axis",
        "zero_axis.urdf",
        "0 0 0\"",
        0,
        "the axis of joint `shoulder` is zero",
    ),
    (
        "negative_mass",
        "negative_mass.urdf",
        "-1.2",
        0,
        "mass of link `upper` must be ≥ 0",
    ),
    // ixx + iyy = 0.04 < izz = 0.05. Located at the <inertia> element's name.
    (
        "inertia_triangle_inequality",
        "inertia_triangle_inequality.urdf",
        "inertia ixx",
        0,
        "the inertia of link `upper` violates the triangle inequality",
    ),
    // A `kn` of one gain per joint of the chain the URDF would give: the URDF's mistake is the
    // one to report, not a count against a chain that could not be read.
    (
        "kn_per_joint_over_a_bad_urdf",
        "bad_number.urdf",
        "0,1",
        0,
        "is not a decimal number",
    ),
];

#[test]
fn every_malformed_urdf_exits_2_with_one_message_located_in_the_urdf() {
    // Every description of the directory is a case here (good.toml is the control).
    let mut on_disk: Vec<String> = std::fs::read_dir(INVALID)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .filter(|s| s != "good")
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = MALFORMED.iter().map(|c| c.0.to_owned()).collect();
    listed.sort();
    assert_eq!(on_disk, listed);
    assert!(MALFORMED.len() >= 9);

    for &(case, located_in, needle, occurrence, says) in MALFORMED {
        let path = format!("{INVALID}/{case}.toml");
        let (code, out, err) = run(&["mmgen", "check", &path]);
        assert_eq!(code, 2, "{case}: exit code\n{err}");
        assert!(out.is_empty(), "{case}: printed a summary\n{out}");
        let file = format!("{INVALID}/{located_in}");
        let source = std::fs::read_to_string(&file).unwrap();
        let (offset, _) = source
            .match_indices(needle)
            .nth(occurrence)
            .unwrap_or_else(|| panic!("{case}: no {needle:?} #{occurrence} in {file}"));
        let (line, col) = line_col(&source, offset);
        let first = err.lines().next().unwrap_or("");
        let expected = format!("{file}:{line}:{col}: error: ");
        assert!(
            first.starts_with(&expected),
            "{case}: expected {expected}…, got\n{err}"
        );
        assert!(first.contains(says), "{case}: {first}");
        // One mistake, one message: nothing reported as a consequence of it.
        assert_eq!(err.matches(": error: ").count(), 1, "{case}:\n{err}");
        assert!(
            err.trim_end().ends_with("is invalid: 1 error"),
            "{case}:\n{err}"
        );
        insta::assert_snapshot!(case, err);
    }
}

#[test]
fn the_urdf_the_malformed_cases_break_is_valid() {
    let path = format!("{INVALID}/good.toml");
    let (code, out, err) = run(&["mmgen", "check", &path]);
    assert_eq!((code, err.as_str()), (0, ""), "{out}");
    assert!(out.ends_with(": ok\n"), "{out}");
    // And the `kn` of the `kn` case fits the chain it gives: a platform slide and the shoulder.
    let source = std::fs::read_to_string(format!("{INVALID}/kn_per_joint_over_a_bad_urdf.toml"))
        .unwrap()
        .replace("bad_number.urdf", "good.urdf");
    let robot = Robot::from_toml(&format!("{INVALID}/kn_control.toml"), &source)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(robot.n(), 2);
    assert_eq!(
        robot.controller.kn,
        [Rational::from(1i64), Rational::from(2i64)]
    );
    // Over a URDF that reads, the gains are still counted against its chain.
    let three = source.replace("kn = [1, 2]", "kn = [1, 2, 3]");
    let err = Robot::from_toml(&format!("{INVALID}/kn_control.toml"), &three)
        .unwrap_err()
        .to_string();
    assert!(err.contains("kn must have 2 entries, found 3"), "{err}");
}

/// A pendulum whose <axis> is missing, swinging a bob with an <inertial>, and a prismatic
/// slide carrying a link without one.
fn defaults_urdf(axis: &str) -> String {
    format!(
        r#"<robot name="defaults">
  <link name="base"/>
  <link name="bob">
    <inertial>
      <origin xyz="0 0.1 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/>
    </inertial>
  </link>
  <link name="ghost"/>
  <joint name="swing" type="continuous">
    <parent link="base"/><child link="bob"/>
    <origin xyz="0 0 0.5"/>{axis}
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="bob"/><child link="ghost"/>
    <origin xyz="0 0.3 0"/><axis xyz="0 0 2"/>
    <limit lower="0" upper="0.2" effort="1" velocity="1"/>
  </joint>
</robot>"#
    )
}

const DEFAULTS_TOML: &str = r#"
name = "defaults"
[urdf]
file = "robot.urdf"
tip = "ghost"
[platform]
dof = 0
[task]
kind = "position"
"#;

/// The rotation and translation of a joint given the URDF way, `T = before · Z(q) · after`.
fn frames(robot: &Robot, joint: usize) -> (&mmgen::Frame, &mmgen::Frame) {
    match &robot.joints[joint].geometry {
        Geometry::Frames { before, after } => (before, after),
        Geometry::Dh(_) => panic!("joint {joint} is a DH row"),
    }
}

fn constants<const N: usize>(v: &[mmgen::Expr; N]) -> [Rational; N] {
    core::array::from_fn(|i| v[i].as_constant().unwrap())
}

#[test]
fn limits_by_joint_name_replace_or_add_to_the_urdfs() {
    // good.urdf's shoulder has lower −1, upper 1, effort 10, velocity 1; the platform's x
    // none. [limits] adds a velocity and an acceleration to x, an acceleration to the
    // shoulder and replaces its velocity; the rest stay the URDF's.
    let dir = Path::new(INVALID);
    let toml = std::fs::read_to_string(dir.join("good.toml")).unwrap()
        + "\n[limits]\nx = { velocity = 1.1, acceleration = 0.5 }\nshoulder = { velocity = 2, acceleration = 5 }\n";
    let urdf = std::fs::read_to_string(dir.join("good.urdf")).unwrap();
    let robot = load(
        "limits_by_name",
        &toml.replace("good.urdf", "robot.urdf"),
        &urdf,
    );
    let show = |x: &Option<mmgen::Exact>| x.as_ref().map(|x| x.to_f64());
    let [x, shoulder] = [0, 1].map(|i| &robot.joints[i].limits);
    assert_eq!(
        [x.velocity.clone(), x.acceleration.clone(), x.lower.clone()]
            .each_ref()
            .map(show),
        [Some(1.1), Some(0.5), None]
    );
    assert_eq!(
        [
            &shoulder.lower,
            &shoulder.upper,
            &shoulder.velocity,
            &shoulder.acceleration,
            &shoulder.torque
        ]
        .map(show),
        [Some(-1.0), Some(1.0), Some(2.0), Some(5.0), Some(10.0)]
    );
}

#[test]
fn a_missing_axis_is_x_and_a_missing_inertial_is_massless() {
    let missing = load("defaults_missing", DEFAULTS_TOML, &defaults_urdf(""));
    let written = load(
        "defaults_written",
        DEFAULTS_TOML,
        &defaults_urdf(r#"<axis xyz="1 0 0"/>"#),
    );
    let no_xyz = load("defaults_no_xyz", DEFAULTS_TOML, &defaults_urdf("<axis/>"));
    assert_eq!(missing, written);
    assert_eq!(no_xyz, written);
    let (int, dec) = (|x: i64| Rational::from(x), decimal);

    // The swing turns about the z of `before`, which must be x of the base; at q = 0 the link
    // frame is the joint frame (before · after = identity), at (0, 0, 0.5).
    let (before, after) = frames(&missing, 0);
    let rows = |m: &[[mmgen::Expr; 3]; 3]| m.each_ref().map(constants);
    let z_of_before: [Rational; 3] = rows(&before.rotation).map(|row| row[2].clone());
    assert_eq!(z_of_before, [int(1), int(0), int(0)]);
    let product = mmgen::matrix::mat_mul(&before.rotation, &after.rotation);
    let identity = [[1, 0, 0], [0, 1, 0], [0, 0, 1]].map(|r| r.map(int));
    assert_eq!(rows(&product), identity);
    assert_eq!(constants(&before.translation), [int(0), int(0), dec("0.5")]);
    // The slide moves along (0, 0, 2), normalised.
    let (before, _) = frames(&missing, 1);
    let z_of_before: [Rational; 3] = rows(&before.rotation).map(|row| row[2].clone());
    assert_eq!(z_of_before, [int(0), int(0), int(1)]);

    // The ghost has no <inertial>: a massless link.
    assert_eq!(missing.joints[1].link, Link::default());
    assert_eq!(missing.joints[0].link.mass, dec("1.5"));

    // The model, by hand: about x, the bob's inertia is ixx plus m·d² for its centre 0.1 off
    // the axis: 0.1 + 1.5 · 0.01 = 0.115 (about y it would be 0.2, about z 0.315). The ghost
    // adds nothing, so the slide has no inertia and no coupling.
    let model = mmgen::FullModel::derive(
        &missing,
        &mmgen::Kinematics::new(&missing, mmgen::Span::Whole, mmgen::Coordinates::Robot),
        mmgen::Symbol::Christoffel,
    );
    assert_eq!(model.h[0][0].as_constant(), Some(dec("0.115")));
    for (i, j) in [(0, 1), (1, 0), (1, 1)] {
        assert!(model.h[i][j].is_zero(), "H[{i}][{j}] = {}", model.h[i][j]);
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Lumping at an angle that is no quarter turn.

type V3 = [f64; 3];
type M3 = [[f64; 3]; 3];

/// URDF's `Rz(y)·Ry(p)·Rx(r)`, multiplied out.
fn rpy(r: f64, p: f64, y: f64) -> M3 {
    let (sr, cr, sp, cp, sy, cy) = (r.sin(), r.cos(), p.sin(), p.cos(), y.sin(), y.cos());
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

fn mul(a: &M3, b: &M3) -> M3 {
    let mut out = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                out[i][j] += a[i][k] * b[k][j];
            }
        }
    }
    out
}

fn apply(a: &M3, v: V3) -> V3 {
    core::array::from_fn(|i| (0..3).map(|k| a[i][k] * v[k]).sum())
}

/// `R I Rᵀ` for the tensor (ixx, ixy, ixz, iyy, iyz, izz) given in axes turned by R.
fn turned(r: &M3, [ixx, ixy, ixz, iyy, iyz, izz]: [f64; 6]) -> M3 {
    let i = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]];
    let rt: M3 = core::array::from_fn(|a| core::array::from_fn(|b| r[b][a]));
    mul(&mul(r, &i), &rt)
}

/// A hinged arm with a gadget welded on at roll, pitch, yaw = (0.3, 0.649, −1.1), both with
/// their inertial frames turned too. Six distinct angles (0.25 and −0.4 are used twice).
const WELDED: &str = r#"<robot name="welded">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <origin xyz="0.1 -0.02 0.05" rpy="0.25 0 -0.4"/>
      <mass value="2.35"/>
      <inertia ixx="0.03" ixy="0.001" ixz="-0.002" iyy="0.025" iyz="0.0015" izz="0.02"/>
    </inertial>
  </link>
  <link name="gadget">
    <inertial>
      <origin xyz="0.03 0.04 -0.01" rpy="-0.4 0.25 1.3"/>
      <mass value="0.815"/>
      <inertia ixx="0.004" ixy="-0.0003" ixz="0.0002" iyy="0.006" iyz="0.0001" izz="0.005"/>
    </inertial>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="weld" type="fixed">
    <parent link="arm"/><child link="gadget"/>
    <origin xyz="0.2 0.05 -0.07" rpy="0.3 0.649 -1.1"/>
  </joint>
</robot>"#;

const WELDED_TOML: &str = r#"
name = "welded"
[urdf]
file = "robot.urdf"
tip = "gadget"
[platform]
dof = 0
[task]
kind = "position"
"#;

/// The same arm and gadget as `[[joint]]` tables.
const WELDED_JOINTS: &str = r#"
name = "welded"
[platform]
dof = 0
[task]
kind = "position"
link = "weld"

[[joint]]
name = "hinge"
type = "revolute"
origin = { xyz = [0, 0, 0.5] }
axis = [0, 0, 1]
mass = 2.35
com = [0.1, -0.02, 0.05]
inertia = { xx = 0.03, xy = 0.001, xz = -0.002, yy = 0.025, yz = 0.0015, zz = 0.02 }
inertia_rpy = [0.25, 0, -0.4]

[[joint]]
name = "weld"
type = "fixed"
origin = { xyz = [0.2, 0.05, -0.07], rpy = [0.3, 0.649, -1.1] }
mass = 0.815
com = [0.03, 0.04, -0.01]
inertia = { xx = 0.004, xy = -0.0003, xz = 0.0002, yy = 0.006, yz = 0.0001, zz = 0.005 }
inertia_rpy = [-0.4, 0.25, 1.3]
"#;

/// Mass, centre of mass and inertia about it of `WELDED`'s arm and gadget as one body in the
/// arm's frame, by hand.
fn welded_by_hand() -> (f64, V3, M3) {
    let (m_a, c_a) = (2.35, [0.1, -0.02, 0.05]);
    let i_a = turned(
        &rpy(0.25, 0.0, -0.4),
        [0.03, 0.001, -0.002, 0.025, 0.0015, 0.02],
    );
    // The gadget's frame in the arm's is (R_w, p_w): its centre p_w + R_w c, its tensor turned
    // by R_w · R_inertial.
    let r_w = rpy(0.3, 0.649, -1.1);
    let m_g = 0.815;
    let offset = apply(&r_w, [0.03, 0.04, -0.01]);
    let c_g = [0.2 + offset[0], 0.05 + offset[1], -0.07 + offset[2]];
    let i_g = turned(
        &mul(&r_w, &rpy(-0.4, 0.25, 1.3)),
        [0.004, -0.0003, 0.0002, 0.006, 0.0001, 0.005],
    );
    let m = m_a + m_g;
    let c: V3 = core::array::from_fn(|k| (m_a * c_a[k] + m_g * c_g[k]) / m);
    // Parallel axes: about the common centre, a part of mass m_k at offset d adds
    // m_k (d_y² + d_z²) to I_xx, −m_k d_x d_y to I_xy, and so on.
    let mut inertia = [[0.0; 3]; 3];
    for (mk, ck, ik) in [(m_a, c_a, i_a), (m_g, c_g, i_g)] {
        let [dx, dy, dz] = [ck[0] - c[0], ck[1] - c[1], ck[2] - c[2]];
        let shift = [
            [dy * dy + dz * dz, -dx * dy, -dx * dz],
            [-dx * dy, dx * dx + dz * dz, -dy * dz],
            [-dx * dz, -dy * dz, dx * dx + dy * dy],
        ];
        for i in 0..3 {
            for j in 0..3 {
                inertia[i][j] += ik[i][j] + mk * shift[i][j];
            }
        }
    }
    (m, c, inertia)
}

/// `|a − b| ≤ rel · max(|a|, |b|)` entrywise.
fn assert_relative(a: &[f64], b: &[f64], rel: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let scale = x.abs().max(y.abs());
        assert!((x - y).abs() <= rel * scale, "{what}[{i}]: {x} vs {y}");
    }
}

#[test]
fn a_fixed_child_at_an_odd_angle_is_merged_exactly_by_the_parallel_axis_theorem() {
    let robot = load("welded", WELDED_TOML, WELDED);
    assert_eq!(robot.n(), 1);
    let mut angles = robot.constant_angle_values();
    angles.sort_by(f64::total_cmp);
    assert_eq!(angles, [-1.1, -0.4, 0.25, 0.3, 0.649, 1.3]);
    assert!(robot.roundings.is_empty());

    let link = &robot.joints[0].link;
    // 2.35 + 0.815, exactly.
    assert_eq!(link.mass, decimal("3.165"));
    let values = robot.constant_angle_values();
    let point = mmgen::Point {
        angles: &values,
        ..Default::default()
    };
    let eval = |e: &mmgen::Expr| {
        assert!(e.is_joint_independent(), "{e}");
        e.eval(&point)
    };
    let (mass, com, inertia) = welded_by_hand();
    assert!((link.mass.to_f64() - mass).abs() <= 1e-15 * mass);
    assert_relative(
        &link.com.each_ref().map(eval),
        &com,
        1e-14,
        "centre of mass",
    );
    let got: Vec<f64> = link.inertia.iter().flatten().map(eval).collect();
    assert_relative(&got, inertia.as_flattened(), 1e-14, "inertia");
    // The tool is at the gadget's origin: the weld's translation in the arm's frame, exactly.
    assert_eq!(robot.task.link, 0);
    assert_eq!(
        constants(&robot.task.offset),
        [decimal("0.2"), decimal("0.05"), decimal("-0.07")]
    );

    // Written as [[joint]] tables, the same body, exactly, in the same angle symbols.
    let joints = Robot::from_toml("welded.toml", WELDED_JOINTS).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(joints.constant_angles, robot.constant_angles);
    assert_eq!(joints.joints[0].link, *link);
}

// ---------------------------------------------------------------------------------------------
// 3. A joint at 0.649 rad: the angle is a symbol, so the numbers stay small.

/// A 3R arm on a platform slide whose second joint's frame is pitched by `pitch` (as written)
/// about y, and turns about its x: the pitch does not commute with the joint's own rotation, so
/// it cannot fold into the joint's angle.
fn bent_arm(pitch: &str) -> String {
    format!(
        r#"<robot name="bent">
  <link name="base"/>
  <link name="l1">
    <inertial>
      <origin xyz="0.01 0.02 0.1"/>
      <mass value="3.2"/>
      <inertia ixx="0.05" ixy="0.002" ixz="-0.001" iyy="0.04" iyz="0.003" izz="0.03"/>
    </inertial>
  </link>
  <link name="l2">
    <inertial>
      <origin xyz="0.15 0.01 -0.02"/>
      <mass value="2.1"/>
      <inertia ixx="0.01" ixy="-0.001" ixz="0.0005" iyy="0.03" iyz="0.0002" izz="0.025"/>
    </inertial>
  </link>
  <link name="l3">
    <inertial>
      <origin xyz="0.12 -0.01 0.005"/>
      <mass value="0.9"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0" iyy="0.008" iyz="-0.0002" izz="0.007"/>
    </inertial>
  </link>
  <link name="tool"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0 0.2" rpy="0 {pitch} 0"/><axis xyz="1 0 0"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="l3"/><child link="tool"/>
    <origin xyz="0.25 0 0"/>
  </joint>
</robot>"#
    )
}

const BENT_TOML: &str = r#"
name = "bent"
gravity = [0, 0, -9.81]
[urdf]
file = "robot.urdf"
tip = "tool"
[platform]
motions = ["x"]
[task]
kind = "position"
"#;

fn full_model(robot: &Robot) -> mmgen::FullModel {
    mmgen::FullModel::derive(
        robot,
        &mmgen::Kinematics::new(robot, mmgen::Span::Whole, mmgen::Coordinates::Robot),
        mmgen::Symbol::Christoffel,
    )
}

/// The largest coefficient in bits and the number of terms, over H, C q̇ and g.
#[derive(Debug)]
struct Size {
    bits: [u64; 3],
    terms: [usize; 3],
}

fn size(model: &mmgen::FullModel) -> Size {
    let parts: [Vec<&mmgen::Expr>; 3] = [
        model.h.iter().flatten().collect(),
        model.c_qd.iter().collect(),
        model.g.iter().collect(),
    ];
    Size {
        bits: parts
            .each_ref()
            .map(|p| p.iter().map(|e| e.max_coefficient_bits()).max().unwrap()),
        terms: parts
            .each_ref()
            .map(|p| p.iter().map(|e| e.term_count()).sum()),
    }
}

#[test]
fn a_joint_at_0_649_rad_keeps_the_coefficients_as_small_as_at_a_quarter_turn() {
    let straight = load("bent_0", BENT_TOML, &bent_arm("0"));
    let bent_xml = bent_arm("0.649");
    let bent = load("bent_0649", BENT_TOML, &bent_xml);
    assert!(straight.constant_angles.is_empty());
    assert_eq!(bent.constant_angle_values(), [0.649]);
    let (straight_model, bent_model) = (full_model(&straight), full_model(&bent));
    let (s, b) = (size(&straight_model), size(&bent_model));
    println!(
        "pitch 0:     max coefficient bits (H, C q̇, g) {:?}, terms {:?}",
        s.bits, s.terms
    );
    println!(
        "pitch 0.649: max coefficient bits (H, C q̇, g) {:?}, terms {:?}",
        b.bits, b.terms
    );
    for k in 0..3 {
        // cos φ and sin φ are symbols: φ adds factors ½ of the product-to-sum formulas, never
        // the 50-odd bits of a rational cos 0.649.
        assert!(b.bits[k] <= s.bits[k] + 4, "{k}: {b:?} vs {s:?}");
        assert!(b.bits[k] <= 64, "{k}: {b:?}");
        // More terms (the Fourier slots of φ), but not without bound: cos φ, sin φ and their
        // products with the joint terms.
        assert!(b.terms[k] > s.terms[k], "{k}: {b:?} vs {s:?}");
        assert!(b.terms[k] <= 4 * s.terms[k], "{k}: {b:?} vs {s:?}");
    }

    // H, C q̇ and g against the independent numeric model of the same URDF text.
    let reference = common::urdf_model::UrdfModel::new(
        &bent_xml,
        "base",
        "tool",
        common::urdf_model::PlatformSpec {
            motions: vec![common::urdf_model::Motion::X],
            ..common::urdf_model::PlatformSpec::fixed()
        },
        [0.0, 0.0, -9.81],
        [0.0; 3],
    )
    .unwrap();
    let angles = bent.constant_angle_values();
    let mut rng = common::Rng::new(649);
    for _ in 0..50 {
        let (q, qd) = (rng.vector(4, -3.0, 3.0), rng.vector(4, -2.0, 2.0));
        let point = mmgen::Point {
            angles: &angles,
            q: &q,
            qd: &qd,
            qdd: &[],
        };
        let h: Vec<f64> = bent_model
            .h
            .iter()
            .flatten()
            .map(|e| e.eval(&point))
            .collect();
        let expected: Vec<f64> = reference.mass_matrix(&q).concat();
        common::assert_close(&h, &expected, 1e-12, "H");
        let c: Vec<f64> = bent_model.c_qd.iter().map(|e| e.eval(&point)).collect();
        common::assert_close(&c, &reference.coriolis_qd(&q, &qd), 1e-12, "C q̇");
        let g: Vec<f64> = bent_model.g.iter().map(|e| e.eval(&point)).collect();
        common::assert_close(&g, &reference.gravity(&q), 1e-12, "g");
    }
}

// ---------------------------------------------------------------------------------------------
// 4. One robot written three ways.

const THREE_WAYS: &str = "descriptions/three_ways";

fn three_ways(stem: &str) -> Robot {
    Robot::from_path(Path::new(&format!("{THREE_WAYS}/{stem}.toml")))
        .unwrap_or_else(|e| panic!("{stem}: {e}"))
}

fn task_position(robot: &Robot) -> Vec<mmgen::Expr> {
    let kinematics = mmgen::Kinematics::new(robot, mmgen::Span::Whole, mmgen::Coordinates::Robot);
    mmgen::TaskKinematics::new(robot, &kinematics).position
}

fn assert_same_expr(a: &mmgen::Expr, b: &mmgen::Expr, what: &str) {
    assert!(a == b, "{what}:\n{a}\nvs\n{b}");
}

fn assert_same_model(a: &mmgen::FullModel, b: &mmgen::FullModel, what: &str) {
    let n = a.h.len();
    assert_eq!(b.h.len(), n, "{what}: n");
    for i in 0..n {
        for j in 0..n {
            assert_same_expr(&a.h[i][j], &b.h[i][j], &format!("{what}: H[{i}][{j}]"));
        }
        assert_same_expr(&a.c_qd[i], &b.c_qd[i], &format!("{what}: (C q̇)[{i}]"));
        assert_same_expr(&a.g[i], &b.g[i], &format!("{what}: g[{i}]"));
    }
}

/// DH rows, `origin`/`axis` joints and a URDF of the same robot with the same link frames: the
/// same model, exactly. The URDF writes π/2 as 1.5707963267949 (3.4·10⁻¹⁵ rad off; a URDF
/// cannot write it exactly), which the reader rounds to the quarter turn, so that model is
/// exact too; against the independent numeric model, which takes 1.5707963267949 as written,
/// it agrees to 1e-12.
#[test]
fn one_robot_as_dh_rows_as_origins_and_axes_and_as_a_urdf_is_one_model() {
    let (dh, frames, urdf) = (three_ways("dh"), three_ways("frames"), three_ways("urdf"));
    for robot in [&dh, &frames, &urdf] {
        assert_eq!((robot.n(), robot.p()), (7, 3), "{}", robot.name);
        assert!(robot.constant_angles.is_empty(), "{}", robot.name);
    }
    for stem in ["dh", "frames", "urdf"] {
        let (code, out, err) = run(&["mmgen", "check", &format!("{THREE_WAYS}/{stem}.toml")]);
        assert_eq!((code, err.as_str()), (0, ""), "{out}");
    }
    assert!(dh.roundings.is_empty() && frames.roundings.is_empty());
    // The four quarter turns of arm.urdf, each where it is written.
    let source = std::fs::read_to_string(format!("{THREE_WAYS}/arm.urdf")).unwrap();
    let robot_element = source.find("<robot").unwrap();
    let written: Vec<(usize, usize)> = source[robot_element..]
        .match_indices("1.5707963267949")
        .map(|(i, _)| {
            let i = robot_element + i;
            let sign = usize::from(source[..i].ends_with('-'));
            line_col(&source, i - sign)
        })
        .collect();
    let rounded: Vec<(usize, usize)> = urdf
        .roundings
        .iter()
        .map(|r| {
            let (file, at) = r.location.split_once(".urdf:").unwrap();
            assert_eq!(file, format!("{THREE_WAYS}/arm"));
            let (line, col) = at.split_once(':').unwrap();
            (line.parse().unwrap(), col.parse().unwrap())
        })
        .collect();
    assert_eq!(rounded, written);
    let turns: Vec<i64> = urdf.roundings.iter().map(|r| r.quarter_turns).collect();
    assert_eq!(turns, [-1, -1, 1, 1]);
    for r in &urdf.roundings {
        // 1.5707963267949 − 1.57079632679489661923132169163975… = 3.3807686783083602…·10⁻¹⁵
        // (in f64 arithmetic the difference would be 8 ulps of π/2, 3.55·10⁻¹⁵).
        let off = r.size() * r.quarter_turns as f64;
        assert!(
            (off - 3.380_768_678_308_36e-15).abs() < 1e-30,
            "{}: {off:e}",
            r.what
        );
    }

    let model = full_model(&dh);
    assert_same_model(&full_model(&frames), &model, "origin/axis vs DH");
    assert_same_model(&full_model(&urdf), &model, "URDF vs DH");
    let position = task_position(&dh);
    assert_eq!(
        task_position(&frames),
        position,
        "task position, origin/axis"
    );
    assert_eq!(task_position(&urdf), position, "task position, URDF");

    // The origin/axis joints with π/2 written as a URDF would: rounded, the same model again.
    let toml = std::fs::read_to_string(format!("{THREE_WAYS}/frames.toml")).unwrap();
    let decimals = toml
        .replace("\"-pi/2\"", "-1.5707963267949")
        .replace("\"pi/2\"", "1.5707963267949");
    assert_ne!(decimals, toml);
    let rounded_frames = Robot::from_toml(&format!("{THREE_WAYS}/frames_decimal.toml"), &decimals)
        .unwrap_or_else(|e| panic!("{e}"));
    // Two in each of x, y and elbow, one in each of pan and lift.
    assert_eq!(rounded_frames.roundings.len(), 8);
    assert_same_model(
        &full_model(&rounded_frames),
        &model,
        "decimal origins vs DH",
    );

    // Numerically: the independent URDF model of arm.urdf (angles as written) and the DH
    // Newton–Euler baseline of dh.toml.
    use common::urdf_model::{Motion, PlatformSpec, UrdfModel};
    let reference = UrdfModel::new(
        &source,
        "platform",
        "wrist",
        PlatformSpec {
            motions: vec![Motion::X, Motion::Y, Motion::Yaw],
            mount_xyz: [0.2, 0.0, 0.3],
            mount_rpy: [0.0; 3],
            body: None,
        },
        [0.0, 0.0, -9.81],
        [0.05, 0.0, 0.1],
    )
    .unwrap();
    let mass = common::total_mass(&dh);
    let mut rng = common::Rng::new(0x3_ae5);
    for _ in 0..50 {
        let (q, qd) = (rng.vector(7, -3.0, 3.0), rng.vector(7, -2.0, 2.0));
        let point = mmgen::Point {
            q: &q,
            qd: &qd,
            ..Default::default()
        };
        let eval = |v: &[mmgen::Expr]| -> Vec<f64> { v.iter().map(|e| e.eval(&point)).collect() };
        let h: Vec<f64> = model.h.iter().flat_map(|row| eval(row)).collect();
        let (c, g, x) = (eval(&model.c_qd), eval(&model.g), eval(&position));
        // Entries that vanish are compared at the scale of the recursion's intermediate
        // forces, as in tests/dynamics.rs: 10⁻³ of the total mass, times 4 m/s² for C q̇ and
        // 9.81 m/s² for g (the pan's g is exactly 0 here, the recursion's 2·10⁻¹⁴).
        let close = |a: &[f64], b: &[f64], floor: f64, what: &str| {
            common::assert_close_floor(a, b, 1e-12, floor, what);
        };
        let (h_dh, c_dh, g_dh) = common::rnea::model(&dh, &q, &qd);
        for (name, h_ref, c_ref, g_ref, x_ref) in [
            (
                "URDF",
                reference.mass_matrix(&q).concat(),
                reference.coriolis_qd(&q, &qd),
                reference.gravity(&q),
                reference.tool_point(&q).to_vec(),
            ),
            (
                "DH",
                h_dh.concat(),
                c_dh,
                g_dh,
                common::rnea::task_position(&dh, &q),
            ),
        ] {
            close(&h, &h_ref, 1e-3 * mass, &format!("H, {name}"));
            close(&c, &c_ref, 4e-3 * mass, &format!("C q̇, {name}"));
            close(&g, &g_ref, 9.81e-3 * mass, &format!("g, {name}"));
            close(&x, &x_ref, 1.0, &format!("task, {name}"));
        }
    }
}

/// `mmgen check` lists the angles it read as quarter turns, as the documentation of
/// `Rounding` and robots/ur5_ridgeback.toml say: each where it is written, with what it was
/// read as and by how much it was off.
#[test]
fn mmgen_check_lists_each_angle_read_as_a_quarter_turn() {
    let urdf = three_ways("urdf");
    let (code, out, err) = run(&["mmgen", "check", &format!("{THREE_WAYS}/urdf.toml")]);
    assert_eq!((code, err.as_str()), (0, ""));
    let listed: Vec<&str> = out.lines().filter(|l| l.contains("arm.urdf:")).collect();
    assert_eq!(listed.len(), 4, "{out}");
    for (line, rounding) in listed.iter().zip(&urdf.roundings) {
        let line = line.trim_start();
        assert!(line.starts_with(&rounding.location), "{line}");
        let (written, read_as, off) = match rounding.quarter_turns {
            1 => ("1.5707963267949", "π/2", "3.4e-15"),
            _ => ("-1.5707963267949", "−π/2", "−3.4e-15"),
        };
        assert!(
            line.contains(&format!("{written} read as {read_as} ({off} rad)")),
            "{line}"
        );
    }
    // Nothing to list where every quarter turn is exact.
    let (_, out, _) = run(&["mmgen", "check", &format!("{THREE_WAYS}/dh.toml")]);
    assert!(!out.contains("quarter turn"), "{out}");
}

/// An angle and its opposite share one symbol, so that frames at +θ and −θ cancel exactly:
/// two fixed joints pitched by 0.3 and −0.3 rad before a joint are no transform at all.
#[test]
fn opposite_constant_angles_cancel_exactly() {
    let arm = |welds: &str| {
        format!(
            r#"
name = "welds"
[platform]
dof = 1
[task]
kind = "position"
offset = [0.2, 0, 0]
[[joint]]
name = "x"
type = "prismatic"
axis = [1, 0, 0]
mass = 1
com = [0, 0, 0]
inertia = {{ xx = 0.1, yy = 0.1, zz = 0.1 }}
{welds}
[[joint]]
name = "swing"
type = "revolute"
origin = {{ xyz = [0, 0, 0.5], rpy = [0.2, 0, 0] }}
axis = [0, 0, 1]
mass = 2
com = [0.1, 0, 0]
inertia = {{ xx = 0.01, yy = 0.02, zz = 0.02 }}
"#
        )
    };
    let welds = r#"
[[joint]]
name = "up"
type = "fixed"
origin = { rpy = [0, 0.3, 0] }
mass = 0
[[joint]]
name = "down"
type = "fixed"
origin = { rpy = [0, -0.3, 0] }
mass = 0
"#;
    let plain = Robot::from_toml("plain.toml", &arm("")).unwrap();
    let welded = Robot::from_toml("welded.toml", &arm(welds)).unwrap();
    // One symbol for 0.3 and −0.3 (φ1), and one for the swing's 0.2 roll (φ1 of `plain`, φ2
    // here): the swing's frame holds no trace of φ1, only its own roll.
    assert_eq!(welded.constant_angles.len(), 2);
    let text = |r: &Robot| match &r.joints[1].geometry {
        mmgen::Geometry::Frames { before, .. } => before
            .rotation
            .iter()
            .flatten()
            .map(|e| e.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        mmgen::Geometry::Dh(_) => panic!("the swing is given the URDF way"),
    };
    assert!(!text(&welded).contains("φ1"), "{}", text(&welded));
    assert_eq!(text(&welded), text(&plain).replace("φ1", "φ2"));
    assert_eq!(welded.joints[0], plain.joints[0]);
    assert_eq!(welded.joints[1].link, plain.joints[1].link);
}
