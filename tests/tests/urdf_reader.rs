//! The URDF reader: real robots read exactly, their chains, and one located error per mistake.

use mmgen::{Rational, Urdf, UrdfJointKind};

const UR5: &str = include_str!("../../robots/urdf/ur5_robot.urdf");
const PANDA: &str = include_str!("../../robots/urdf/panda.urdf");

fn decimal(text: &str) -> Rational {
    Rational::parse_decimal(text).unwrap()
}

fn names<'a>(urdf: &'a Urdf, joints: &[usize]) -> Vec<&'a str> {
    joints
        .iter()
        .map(|&j| urdf.joints[j].name.value.as_str())
        .collect()
}

#[test]
fn ur5_chain_world_to_tool0_is_the_six_revolute_joints() {
    let urdf = Urdf::parse("ur5_robot.urdf", UR5).unwrap();
    assert_eq!(urdf.name.as_ref().unwrap().value, "ur5");
    assert_eq!(urdf.root().name.value, "world");
    let chain = urdf.chain(None, "tool0").unwrap();
    assert_eq!(
        names(&urdf, &chain.joints),
        [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint"
        ]
    );
    assert!(
        chain
            .joints
            .iter()
            .all(|&j| urdf.joints[j].kind.value == UrdfJointKind::Revolute)
    );
    let link = |name: &str| {
        urdf.links
            .iter()
            .position(|l| l.name.value == name)
            .unwrap()
    };
    assert_eq!(urdf.links[chain.links[0]].name.value, "world");
    assert_eq!(chain.tip, link("tool0"));
    // Off the path: ee_link on wrist_3_link, `base` on base_link; path links on themselves.
    assert_eq!(chain.attached[link("ee_link")], Some(link("wrist_3_link")));
    assert_eq!(chain.attached[link("base")], Some(link("base_link")));
    assert_eq!(
        chain.attached[link("forearm_link")],
        Some(link("forearm_link"))
    );
    // From base_link, `world` lies above the root.
    let from_base = urdf.chain(Some("base_link"), "tool0").unwrap();
    assert_eq!(from_base.joints, chain.joints);
    assert_eq!(from_base.attached[link("world")], None);
}

#[test]
fn ur5_values_are_the_exact_decimal_text() {
    let urdf = Urdf::parse("ur5_robot.urdf", UR5).unwrap();
    // <origin rpy="0.0 1.57079632679 0.0" xyz="0.0 0.13585 0.0"/>: the 12-digit quarter turn
    // as written, not π/2, and located at its own text.
    let lift = urdf.joint("shoulder_lift_joint").unwrap();
    let pitch = &lift.origin.rpy[1];
    assert_eq!(
        pitch.value,
        Rational::new(157_079_632_679, 100_000_000_000).unwrap()
    );
    assert_eq!(&UR5[pitch.span.clone()], "1.57079632679");
    assert_eq!(lift.origin.rpy[0].value, Rational::ZERO);
    assert_eq!(
        lift.origin.xyz[1].value,
        Rational::new(13585, 100_000).unwrap()
    );
    assert_eq!(
        lift.axis.each_ref().map(|c| c.value.clone()),
        [0i64, 1, 0].map(Rational::from)
    );
    let limit = lift.limit.as_ref().unwrap();
    assert_eq!(
        limit.lower.as_ref().unwrap().value,
        decimal("-6.28318530718")
    );
    assert_eq!(limit.effort.as_ref().unwrap().value, Rational::from(150i64));
    assert_eq!(
        limit.velocity.as_ref().unwrap().value,
        Rational::new(315, 100).unwrap()
    );
    // <mass value="8.393"/> and <origin … xyz="0.0 0.0 0.28"/> of upper_arm_link.
    let arm = urdf
        .link("upper_arm_link")
        .unwrap()
        .inertial
        .as_ref()
        .unwrap();
    assert_eq!(arm.mass.value, Rational::new(8393, 1000).unwrap());
    assert_eq!(arm.origin.xyz[2].value, Rational::new(28, 100).unwrap());
    assert_eq!(arm.inertia.ixx.value, decimal("0.22689067591"));
    assert_eq!(
        arm.inertia.izz.value,
        Rational::new(151_074, 10_000_000).unwrap()
    );
    // <link name="world"/> has no inertial: massless.
    assert!(urdf.link("world").unwrap().inertial.is_none());
}

#[test]
fn panda_chain_and_the_hand_off_the_path() {
    let urdf = Urdf::parse("panda.urdf", PANDA).unwrap();
    let chain = urdf.chain(Some("panda_link0"), "panda_link8").unwrap();
    let expected: Vec<String> = (1..=7).map(|i| format!("panda_joint{i}")).collect();
    assert_eq!(names(&urdf, &chain.joints), expected);
    let link = |name: &str| {
        urdf.links
            .iter()
            .position(|l| l.name.value == name)
            .unwrap()
    };
    let link8 = Some(link("panda_link8"));
    // panda_hand hangs (fixed) from panda_link8; its fingers (prismatic, frozen) and its tcp
    // from panda_hand, so from panda_link8 on the path.
    for off in [
        "panda_hand",
        "panda_leftfinger",
        "panda_rightfinger",
        "panda_hand_tcp",
    ] {
        assert_eq!(chain.attached[link(off)], link8, "{off}");
    }
    assert_eq!(
        urdf.joint("panda_finger_joint1").unwrap().kind.value,
        UrdfJointKind::Prismatic
    );
    // xyz="2.7518e-02 3.9252e-02 -6.6502e-02": scientific notation, exactly.
    let link3 = urdf.link("panda_link3").unwrap().inertial.as_ref().unwrap();
    assert_eq!(
        link3.origin.xyz[0].value,
        Rational::new(27518, 1_000_000).unwrap()
    );
    assert_eq!(
        link3.origin.xyz[2].value,
        Rational::new(-66502, 1_000_000).unwrap()
    );
    // rpy="-1.5707963267948966 0 0" of panda_joint2, all 17 digits.
    let joint2 = urdf.joint("panda_joint2").unwrap();
    assert_eq!(joint2.origin.rpy[0].value, decimal("-1.5707963267948966"));
    assert_eq!(
        urdf.link("panda_hand")
            .unwrap()
            .inertial
            .as_ref()
            .unwrap()
            .mass
            .value,
        Rational::new(73, 100).unwrap()
    );
}

#[test]
fn defaults_follow_the_urdf_spec() {
    let source = "<robot name=\"r\">\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n  \
                  <joint name=\"j\" type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint>\n</robot>\n";
    let urdf = Urdf::parse("r.urdf", source).unwrap();
    let joint = urdf.joint("j").unwrap();
    assert_eq!(
        joint.axis.each_ref().map(|c| c.value.clone()),
        [1i64, 0, 0].map(Rational::from)
    );
    assert!(
        joint
            .origin
            .xyz
            .iter()
            .chain(&joint.origin.rpy)
            .all(|c| c.value.is_zero())
    );
    assert!(joint.limit.is_none());
    assert_eq!(joint.kind.value.movable(), Some(mmgen::JointKind::Revolute));
    let chain = urdf.chain(None, "b").unwrap();
    assert_eq!(chain.joints, [0]);
    assert_eq!(chain.links, [0, 1]);
}

/// A robot of the given body lines, which start on line 2.
fn robot(body: &str) -> String {
    format!("<robot name=\"r\">\n{body}</robot>\n")
}

const LINKS_AB: &str = "  <link name=\"a\"/>\n  <link name=\"b\"/>\n";

/// Each malformed input ⇒ the first line of its rendered diagnostic.
fn malformed() -> Vec<(&'static str, String, &'static str)> {
    let joint = |attrs: &str, inner: &str| format!("{LINKS_AB}  <joint {attrs}>{inner}</joint>\n");
    let ab = "<parent link=\"a\"/><child link=\"b\"/>";
    let inertial = |inner: &str| {
        robot(&format!(
            "  <link name=\"a\">\n    <inertial>{inner}</inertial>\n  </link>\n"
        ))
    };
    vec![
        (
            "xml syntax",
            "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n".into(),
            "bad.urdf:3:1: error: XML syntax: expected 'link' tag, not 'robot'",
        ),
        (
            "not a robot",
            "<?xml version=\"1.0\"?>\n<sdf version=\"1.6\"/>\n".into(),
            "bad.urdf:2:2: error: the root element is <sdf>, not <robot>: this is not a URDF",
        ),
        (
            "bad number",
            inertial(
                "<mass value=\"1.2.3\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>",
            ),
            "bad.urdf:3:28: error: mass of link `a` (1.2.3) is not a decimal number",
        ),
        (
            "digit separator",
            robot(&joint(
                "name=\"j\" type=\"fixed\"",
                &format!("{ab}<origin xyz=\"1_0 0 0\"/>"),
            )),
            "bad.urdf:4:80: error: xyz of joint `j`[0] (1_0) is not a decimal number",
        ),
        (
            "two numbers for three",
            robot(&joint(
                "name=\"j\" type=\"fixed\"",
                &format!("{ab}<origin rpy=\"0 1\"/>"),
            )),
            "bad.urdf:4:80: error: rpy of joint `j` must have 3 numbers, found 2",
        ),
        (
            "missing joint type",
            robot(&joint("name=\"j\"", ab)),
            "bad.urdf:4:4: error: missing attribute `type` in joint `j`",
        ),
        (
            "missing parent",
            robot(&joint("name=\"j\" type=\"fixed\"", "<child link=\"b\"/>")),
            "bad.urdf:4:4: error: missing <parent> in the <joint> of joint `j`",
        ),
        (
            "missing child link attribute",
            robot(&joint(
                "name=\"j\" type=\"fixed\"",
                "<parent link=\"a\"/><child/>",
            )),
            "bad.urdf:4:51: error: missing attribute `link` in the <child> of joint `j`",
        ),
        (
            "unknown joint type",
            robot(&joint("name=\"j\" type=\"revolut\"", ab)),
            "bad.urdf:4:25: error: unknown joint type \"revolut\", expected \"revolute\", \"continuous\", \"prismatic\" or \"fixed\"",
        ),
        (
            "floating joint",
            robot(&joint("name=\"j\" type=\"floating\"", ab)),
            "bad.urdf:4:25: error: unsupported joint type \"floating\"",
        ),
        (
            "zero axis",
            robot(&joint(
                "name=\"j\" type=\"revolute\"",
                &format!("{ab}<axis xyz=\"0 0.0 0e3\"/>"),
            )),
            "bad.urdf:4:81: error: the axis of joint `j` is zero",
        ),
        (
            "negative mass",
            inertial(
                "<mass value=\"-1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>",
            ),
            "bad.urdf:3:28: error: mass of link `a` must be ≥ 0, got -1",
        ),
        (
            "inertia not psd",
            inertial(
                "<mass value=\"1\"/><inertia ixx=\"1\" ixy=\"2\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>",
            ),
            "bad.urdf:3:33: error: the inertia of link `a` is not positive semi-definite",
        ),
        (
            "inertia triangle",
            inertial(
                "<mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"3\"/>",
            ),
            "bad.urdf:3:33: error: the inertia of link `a` violates the triangle inequality",
        ),
        (
            "missing link",
            robot(&joint(
                "name=\"j\" type=\"fixed\"",
                "<parent link=\"a\"/><child link=\"c\"/>",
            )),
            "bad.urdf:4:63: error: child link `c` does not exist",
        ),
        (
            "two parents",
            robot(&format!(
                "{LINKS_AB}  <link name=\"c\"/>\n  <joint name=\"j1\" type=\"fixed\">{ab}</joint>\n  <joint name=\"j2\" type=\"fixed\"><parent link=\"c\"/><child link=\"b\"/></joint>\n"
            )),
            "bad.urdf:6:64: error: link `b` has two parents: joints `j1` and `j2`",
        ),
        (
            "loop",
            robot(&format!(
                "  <link name=\"c\"/>\n{LINKS_AB}  <joint name=\"j1\" type=\"fixed\">{ab}</joint>\n  <joint name=\"j2\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n"
            )),
            "bad.urdf:5:3: error: the joints form a loop: j1 → j2 → j1",
        ),
        (
            "two roots",
            robot(LINKS_AB),
            "bad.urdf:3:15: error: more than one root link: `a` and `b` are no joint's child",
        ),
    ]
}

#[test]
fn each_mistake_is_one_located_error() {
    for (case, source, expected) in malformed() {
        let err = Urdf::parse("bad.urdf", &source).expect_err(case);
        let rendered = err.to_string();
        assert!(rendered.starts_with(expected), "{case}:\n{rendered}");
        if std::env::var_os("SHOW").is_some() {
            println!("{rendered}\n");
        }
        assert_eq!(err.items.len(), 1, "{case}:\n{rendered}");
    }
}

#[test]
fn malformed_inputs_never_panic() {
    // Every case, and every prefix of every case (truncated files), is an error value.
    for (case, source, _) in malformed() {
        assert!(Urdf::parse("bad.urdf", &source).is_err(), "{case}");
        for end in (0..source.len()).filter(|&i| source.is_char_boundary(i)) {
            let _ = Urdf::parse("bad.urdf", &source[..end]);
        }
    }
    for end in (0..UR5.len()).step_by(97) {
        assert!(Urdf::parse("ur5.urdf", &UR5[..end]).is_err());
    }
}

#[test]
fn every_problem_is_reported() {
    let source = robot(
        "  <link name=\"a\"><inertial><mass value=\"-2\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>\n  <link name=\"b\"/>\n  <joint name=\"j\" type=\"hinge\"><parent link=\"a\"/><child link=\"bb\"/></joint>\n",
    );
    let err = Urdf::parse("bad.urdf", &source).unwrap_err();
    let messages: Vec<&str> = err.items.iter().map(|d| d.message.as_str()).collect();
    assert_eq!(messages.len(), 3, "{err}");
    assert!(messages[0].starts_with("mass of link `a` must be ≥ 0"));
    assert!(messages[1].starts_with("unknown joint type \"hinge\""));
    assert_eq!(messages[2], "child link `bb` does not exist");
    assert_eq!(err.items[2].help.as_deref(), Some("did you mean `b`?"));
}

#[test]
fn chain_errors_name_the_link_and_suggest() {
    let urdf = Urdf::parse("ur5_robot.urdf", UR5).unwrap();
    let err = urdf.chain(None, "tool1").unwrap_err().to_string();
    assert!(
        err.starts_with(
            "ur5_robot.urdf:6:2: error: the tip link `tool1` is not a link of this robot"
        ),
        "{err}"
    );
    assert!(err.contains("= help: did you mean `tool0`?"), "{err}");
    let err = urdf.chain(None, "wrist_3_joint").unwrap_err().to_string();
    assert!(
        err.contains("`wrist_3_joint` is a joint; its child link is `wrist_3_link`"),
        "{err}"
    );
    let err = urdf
        .chain(Some("wrist_1_link"), "shoulder_link")
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("ur5_robot.urdf:69:15: error: the tip link `shoulder_link` is not below the root link `wrist_1_link`"), "{err}");
}
