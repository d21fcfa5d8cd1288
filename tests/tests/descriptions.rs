//! Robot descriptions through the CLI: every validation rule has a malformed file whose
//! rendered message is snapshotted; valid files pass; the thesis robot's P is (2.32).

use std::path::{Path, PathBuf};

use mmgen::{Rational, Robot};

fn run(args: &[&str]) -> (u8, String, String) {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = mmgen::cli::run(args.iter().copied(), &mut out, &mut err);
    (
        code,
        String::from_utf8(out).unwrap(),
        String::from_utf8(err).unwrap(),
    )
}

/// Files of `dir` (relative to this crate) ending in `.toml`, sorted, as relative paths.
fn descriptions(dir: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

fn workspace(path: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(path)
        .display()
        .to_string()
}

#[test]
fn every_invalid_description_exits_2_with_a_located_message() {
    let files = descriptions("descriptions/invalid");
    assert!(files.len() >= 20, "only {} malformed cases", files.len());
    for file in files {
        let path = file.to_str().unwrap();
        let (code, out, err) = run(&["mmgen", "check", path]);
        assert_eq!(code, 2, "{path}: exit code");
        assert!(
            out.is_empty(),
            "{path}: printed a summary for an invalid file"
        );
        // rustc style: `file:line:col: error: …`, then the quoted line.
        let first = err.lines().next().unwrap_or("");
        let rest = first
            .strip_prefix(&format!("{path}:"))
            .unwrap_or_else(|| panic!("{path}: {first}"));
        let mut parts = rest.splitn(3, ':');
        let line: usize = parts.next().unwrap().parse().unwrap();
        let col: usize = parts.next().unwrap().parse().unwrap();
        assert!(line >= 1 && col >= 1);
        assert!(parts.next().unwrap().starts_with(" error: "), "{first}");
        let stem = file.file_stem().unwrap().to_str().unwrap();
        insta::assert_snapshot!(stem, err);
    }
}

#[test]
fn all_problems_in_a_file_are_reported_together() {
    let (code, _, err) = run(&[
        "mmgen",
        "check",
        "descriptions/invalid/several_errors_reported_together.toml",
    ]);
    assert_eq!(code, 2);
    assert_eq!(err.matches(": error: ").count(), 3, "{err}");
    assert!(err.contains("3 errors"));
}

#[test]
fn valid_descriptions_pass() {
    let mut files = descriptions("descriptions/valid");
    files.extend(descriptions("../robots"));
    assert!(files.len() >= 2);
    for file in files {
        let path = file.to_str().unwrap();
        let (code, out, err) = run(&["mmgen", "check", path]);
        assert_eq!((code, err.as_str()), (0, ""), "{path}");
        assert!(out.ends_with(": ok\n"), "{out}");
    }
}

/// P of (2.32), written out from the thesis: identity, with q_r5 = q_nr5 − q_nr4,
/// q_r6 = q_nr6 − q_nr5, q_r7 = q_nr7 − q_nr6.
const P_2_32: [[i8; 7]; 7] = [
    [1, 0, 0, 0, 0, 0, 0],
    [0, 1, 0, 0, 0, 0, 0],
    [0, 0, 1, 0, 0, 0, 0],
    [0, 0, 0, 1, 0, 0, 0],
    [0, 0, 0, -1, 1, 0, 0],
    [0, 0, 0, 0, -1, 1, 0],
    [0, 0, 0, 0, 0, -1, 1],
];

#[test]
fn xr4000_check_prints_the_p_matrix_of_2_32() {
    let path = workspace("robots/xr4000_arm4.toml");
    let (code, out, err) = run(&["mmgen", "check", &path]);
    assert_eq!((code, err.as_str()), (0, ""));
    assert!(out.contains("n = 7 (p = 3 platform, m = 4 arm)"), "{out}");
    let rows: Vec<Vec<i8>> = out
        .lines()
        .skip_while(|l| !l.starts_with("P "))
        .skip(1)
        .take(7)
        .map(|l| {
            l.trim()
                .trim_start_matches('[')
                .trim_end_matches(']')
                .split_whitespace()
                .map(|x| x.parse().unwrap())
                .collect()
        })
        .collect();
    let expected: Vec<Vec<i8>> = P_2_32.iter().map(|r| r.to_vec()).collect();
    assert_eq!(rows, expected, "{out}");
    let robot = mmgen::Robot::from_path(Path::new(&path)).unwrap();
    assert_eq!(robot.p_matrix(), expected);
}

#[test]
fn xr4000_numbers_are_kept_exact() {
    let robot = mmgen::Robot::from_path(Path::new(&workspace("robots/xr4000_arm4.toml"))).unwrap();
    let dec = |s: &str| Rational::parse_decimal(s).unwrap();
    let c = |e: &mmgen::Expr| e.as_constant().unwrap();
    let q4 = &robot.joints[3];
    assert_eq!(q4.dh().unwrap().a, dec("0.184"));
    // m L² / 12 and m r² / 2 for link 4, multiplied out by hand: 0.9 · 0.033856 / 12 and
    // 0.9 · 0.000225 / 2.
    assert_eq!(c(&q4.link.inertia[1][1]), dec("0.0025392"));
    assert_eq!(c(&q4.link.inertia[0][0]), dec("0.00010125"));
    assert_eq!(c(&robot.joints[2].link.com[2]), dec("-0.405"));
    assert_eq!(robot.gravity[2], dec("-9.81"));
    assert_eq!(robot.joints[0].dh().unwrap().alpha.quarter.count(), 3); // −π/2
    assert_eq!(robot.joints[2].dh().unwrap().theta.quarter.count(), 2); // π offset on joint 3
    // 0.05 · 0.203² / 12 = 0.00206045 / 12, which has no finite decimal expansion.
    assert_eq!(
        c(&robot.joints[6].link.inertia[2][2]),
        Rational::new(206_045, 1_200_000_000).unwrap()
    );
}

#[test]
fn unreadable_files_and_bad_usage_exit_2() {
    let (code, _, err) = run(&["mmgen", "check", "descriptions/no_such_file.toml"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("cannot read descriptions/no_such_file.toml"),
        "{err}"
    );
    let (code, _, err) = run(&["mmgen", "check"]);
    assert_eq!(code, 2);
    assert!(err.contains("<file>"), "{err}");
    let (code, _, _) = run(&["mmgen", "frobnicate"]);
    assert_eq!(code, 2);
    let (code, out, _) = run(&["mmgen", "--help"]);
    assert_eq!(code, 0);
    assert!(out.contains("check"));
}

#[test]
fn from_toml_reports_the_given_file_name() {
    let err = Robot::from_toml("inline.toml", "name = 1").unwrap_err();
    assert!(
        err.to_string()
            .contains("inline.toml:1:8: error: robot name must be a string, found an integer"),
        "{err}"
    );
}

#[test]
fn the_readme_example_is_a_valid_description() {
    let readme = std::fs::read_to_string(workspace("README.md")).unwrap();
    let start = readme.find("```toml\n").expect("README has a toml example") + "```toml\n".len();
    let len = readme[start..].find("```").unwrap();
    let robot = Robot::from_toml("README.md", &readme[start..start + len])
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((robot.n(), robot.p(), robot.m()), (3, 1, 2));
}

#[test]
fn a_urdf_platform_moves_as_the_same_joints_written_as_tables() {
    // x, y and yaw of an [urdf] description are the [[joint]] tables with axes [1, 0, 0],
    // [0, 1, 0] and [0, 0, 1]: the same frames, so the two forms give one model.
    let tables = r#"
name = "slides"
[platform]
dof = 3
[task]
kind = "position"
[[joint]]
name = "x"
type = "prismatic"
axis = [1, 0, 0]
mass = 0
[[joint]]
name = "y"
type = "prismatic"
axis = [0, 1, 0]
mass = 0
[[joint]]
name = "yaw"
type = "revolute"
axis = [0, 0, 1]
mass = 0
[[joint]]
name = "arm"
type = "revolute"
axis = [0, 0, 1]
mass = 0
"#;
    let tables = Robot::from_toml("slides.toml", tables).unwrap_or_else(|e| panic!("{e}"));
    let urdf = Robot::from_path(Path::new(&workspace("robots/ur5_ridgeback.toml"))).unwrap();
    for (a, b) in tables.joints.iter().zip(&urdf.joints).take(3) {
        assert_eq!(
            (&a.name, a.kind, &a.geometry),
            (&b.name, b.kind, &b.geometry)
        );
    }
}

#[test]
fn the_readme_urdf_example_is_a_valid_description() {
    let readme = std::fs::read_to_string(workspace("README.md")).unwrap();
    let example = readme
        .split("```toml\n")
        .skip(1)
        .map(|block| &block[..block.find("```").unwrap()])
        .find(|block| block.contains("[urdf]"))
        .expect("README has an [urdf] example");
    // Its `file` is relative to a description in robots/.
    let robot =
        Robot::from_toml("../robots/readme.toml", example).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((robot.n(), robot.p(), robot.m()), (9, 3, 6));
}

#[test]
fn a_joint_that_fails_to_read_keeps_its_name_for_later_rules() {
    // One mistake (a misspelt joint type) must give one error: the task link and the duplicate
    // check still see the joint's real name.
    let source = std::fs::read_to_string("descriptions/valid/planar_1p2r.toml").unwrap();
    let broken = source.replacen(
        "type = \"revolute\"\nalpha = 0\na = 0.4",
        "type = \"revolut\"\nalpha = 0\na = 0.4",
        1,
    );
    assert_ne!(broken, source);
    let err = Robot::from_toml("broken.toml", &broken).unwrap_err();
    assert_eq!(err.items.len(), 1, "{err}");
    assert!(
        err.items[0]
            .message
            .contains("unknown joint type \"revolut\""),
        "{err}"
    );
}

#[test]
fn limits_may_use_pi_and_stay_non_negative() {
    let source = std::fs::read_to_string(workspace("robots/xr4000_arm4.toml")).unwrap();
    let with_pi = source.replacen(
        "limits = { velocity = 1.5,",
        "limits = { velocity = \"pi/2\",",
        1,
    );
    assert_ne!(with_pi, source);
    let robot =
        Robot::from_toml("robots/xr4000_arm4.toml", &with_pi).unwrap_or_else(|e| panic!("{e}"));
    let generated = mmgen::codegen::generate(&robot, "robots/xr4000_arm4.toml").unwrap();
    let controller = generated
        .files
        .iter()
        .find(|f| f.path == "src/controller.rs")
        .unwrap();
    // π/2 as the nearest f64, the first velocity limit.
    let limits = controller
        .contents
        .split("pub const VELOCITY_LIMITS: [f64; N] = [")
        .nth(1)
        .unwrap();
    let first = limits.split(',').next().unwrap().trim();
    assert_eq!(
        first.parse::<f64>().unwrap(),
        std::f64::consts::FRAC_PI_2,
        "{first}"
    );
    // A negative multiple of π is refused where it is written.
    let negative = source.replacen(
        "limits = { velocity = 1.5,",
        "limits = { velocity = \"-pi\",",
        1,
    );
    let err = Robot::from_toml("robots/xr4000_arm4.toml", &negative)
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("robots/xr4000_arm4.toml:56:23: error: velocity limit of joint `x` must be ≥ 0, got \"-pi\""), "{err}");
}

#[test]
fn a_urdf_given_as_a_description_shows_the_urdf_table_to_write() {
    let (code, out, err) = run(&["mmgen", "check", "../robots/urdf/ur5_robot.urdf"]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert!(
        err.starts_with(
            "../robots/urdf/ur5_robot.urdf:1:1: error: this is a URDF, not a TOML description"
        ),
        "{err}"
    );
    // The [urdf] form, filled in from the URDF, and `mmgen import`.
    for part in [
        "file = \"ur5_robot.urdf\"",
        "root = \"world\"",
        "tip = \"ee_link\"",
        "dof = 3",
        "`mmgen import ../robots/urdf/ur5_robot.urdf --tip ee_link`",
    ] {
        assert!(err.contains(part), "{part}: {err}");
    }
    // The snippet is a description: with the path made relative to the tests, it reads.
    let snippet: String = err
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("name = "))
        .take_while(|l| !l.trim().is_empty())
        .map(|l| format!("{}\n", l.trim()))
        .collect();
    let robot = Robot::from_toml("../robots/urdf/check.toml", &snippet)
        .unwrap_or_else(|e| panic!("{e}\n{snippet}"));
    assert_eq!((robot.p(), robot.m()), (3, 6));
    // XML that is not a URDF is named too, not reported as a TOML syntax error.
    let err = Robot::from_toml("launch.toml", "<launch>\n</launch>\n").unwrap_err();
    assert!(
        err.to_string()
            .starts_with("launch.toml:1:1: error: this is XML, not a TOML description"),
        "{err}"
    );
}

#[test]
fn the_posture_law_keys_are_checked_where_written() {
    let robots = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots");
    let source =
        std::fs::read_to_string(robots.join("ur5_ridgeback.toml")).expect("the UR5 description");
    let with = |from: &str, to: &str| {
        assert!(source.contains(from), "{from}");
        let text = source.replacen(from, to, 1);
        Robot::from_toml_in("robots/ur5_ridgeback.toml", &text, &robots)
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    let rest = "rest = [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]";
    let err = with(rest, "rest = [0, -1.5708, 1.5708]").unwrap_err();
    assert!(err.contains("rest must have 6"), "{err}");
    let err = with(rest, "rest = [0, -1.5708, 1.5708, -1.5708, -1.5708, 7]").unwrap_err();
    assert!(
        err.contains("the rest posture of joint `wrist_3_joint` (7) is outside its limits"),
        "{err}"
    );
    let err = with("kd = 40\n", "kd = 40\nposture_gain = -1\n").unwrap_err();
    assert!(err.contains("posture gain must be ≥ 0"), "{err}");
    assert_eq!(with("kd = 40\n", "kd = 40\nposture_gain = 0\n"), Ok(()));
}
