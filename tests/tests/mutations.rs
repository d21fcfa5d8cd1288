//! Randomised robustness: mutations of the thesis robot's description never make the reader
//! panic, and every rejection is a located, renderable message.

use proptest::prelude::*;

use mmgen::Robot;

const SOURCE: &str = include_str!("../../robots/xr4000_arm4.toml");

/// Values that stress the number reader and validation.
const VALUES: &[&str] = &[
    "-1",
    "0",
    "1",
    "-0.0",
    "1e308",
    "1e-400",
    "inf",
    "-inf",
    "nan",
    "\"pi\"",
    "\"-pi/2\"",
    "\"1/0\"",
    "\"((\"",
    "170141183460469231731687303715884105727",
    "99999999999999999999999999999999999999999",
    "0x7f",
    "true",
    "[]",
    "[1, 2]",
    "{}",
    "\"\"",
    "\"2^99999\"",
    "\"0.1^-99\"",
    "\"pi^2147483647 * pi\"",
    "\"pi^-2147483647 / pi^2\"",
    "0e99999999999",
    "1e-99999999999999999999",
    "\"-\\u0070i/tau\"",
    "1.5708",
    "90",
    "\"absolute\"",
    "\"prismatic\"",
    "\"q9\"",
    "-9.81",
    "[[0, 0, 1], [-1, 0, 0], [0, -1, 0]]",
    "0.16249999999999998",
];

/// Valid numbers whose exact products run far beyond 128-bit rationals, as CAD exports and
/// xacro write them.
const LONG_NUMBERS: &[&str] = &[
    "0.16249999999999998",
    "1.2345678901234567e-3",
    "0.18399999999999997",
    "\"0.16249999999999998 * 0.18399999999999997^2 / 12\"",
    "123456789.12345678901234567890123456789",
    "9.8099999999999987",
];

/// Keys that exist somewhere in the schema, plus near-misses.
const KEYS: &[&str] = &[
    "name",
    "type",
    "alpha",
    "a",
    "theta",
    "d",
    "mass",
    "com",
    "inertia",
    "limits",
    "friction",
    "dof",
    "delay",
    "convention",
    "kind",
    "link",
    "offset",
    "kp",
    "kd",
    "kn",
    "rate",
    "xx",
    "mas",
    "joint",
    "[[joint]]",
    "[task]",
    "[platform]",
    "[arm]",
    "[base]",
    "rotation",
    "velocity",
];

#[derive(Clone, Debug)]
enum Mutation {
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
    ReplaceValue(usize, usize),
    ReplaceKey(usize, usize),
    InsertByte(usize, u8),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::DeleteLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        (any::<usize>(), 0..VALUES.len()).prop_map(|(l, v)| Mutation::ReplaceValue(l, v)),
        (any::<usize>(), 0..KEYS.len()).prop_map(|(l, k)| Mutation::ReplaceKey(l, k)),
        (any::<usize>(), any::<u8>()).prop_map(|(p, b)| Mutation::InsertByte(p, b)),
        any::<usize>().prop_map(Mutation::Truncate),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let n = lines.len();
    if n == 0 {
        return text.to_owned();
    }
    match *m {
        Mutation::DeleteLine(i) => {
            lines.remove(i % n);
        }
        Mutation::DuplicateLine(i) => {
            let line = lines[i % n].clone();
            lines.insert(i % n, line);
        }
        Mutation::SwapLines(a, b) => lines.swap(a % n, b % n),
        Mutation::ReplaceValue(i, v) => {
            let line = &mut lines[i % n];
            if let Some(eq) = line.find('=') {
                *line = format!("{}= {}", &line[..eq], VALUES[v]);
            }
        }
        Mutation::ReplaceKey(i, k) => {
            let line = &mut lines[i % n];
            if let Some(eq) = line.find('=') {
                *line = format!("{} {}", KEYS[k], &line[eq..]);
            } else {
                *line = KEYS[k].to_owned();
            }
        }
        Mutation::InsertByte(p, b) => {
            let mut bytes = lines.join("\n").into_bytes();
            let at = p % (bytes.len() + 1);
            bytes.insert(at, b);
            return String::from_utf8_lossy(&bytes).into_owned();
        }
        Mutation::Truncate(p) => {
            let joined = lines.join("\n");
            let mut at = p % (joined.len() + 1);
            while !joined.is_char_boundary(at) {
                at -= 1;
            }
            return joined[..at].to_owned();
        }
    }
    lines.join("\n")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10_000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_descriptions_never_panic(mutations in prop::collection::vec(mutation(), 1..4)) {
        let mut text = SOURCE.to_owned();
        for m in &mutations {
            text = apply(&text, m);
        }
        match Robot::from_toml("mutated.toml", &text) {
            Ok(robot) => {
                // A description that still reads must be internally consistent.
                prop_assert!(robot.m() >= 1 && robot.p() + robot.m() == robot.n());
                prop_assert!(robot.task.link >= robot.p() && robot.task.link < robot.n());
                let _ = robot.to_string();
            }
            Err(diagnostics) => {
                prop_assert!(!diagnostics.items.is_empty());
                let rendered = diagnostics.to_string();
                let lines = text.lines().count().max(1);
                for item in &diagnostics.items {
                    let (line, col) = diagnostics.line_col(item);
                    prop_assert!(line >= 1 && line <= lines + 1 && col >= 1, "{rendered}");
                }
                prop_assert!(rendered.starts_with("mutated.toml:"), "{rendered}");
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, failure_persistence: None, ..ProptestConfig::default() })]

    /// Mutants that still validate go all the way through derivation and emission, without a
    /// panic (the derivation has no failure mode left).
    #[test]
    fn valid_mutants_derive_and_emit(mutations in prop::collection::vec(mutation(), 1..3)) {
        let mut text = SOURCE.to_owned();
        for m in &mutations {
            text = apply(&text, m);
        }
        if let Ok(robot) = Robot::from_toml("mutated.toml", &text) {
            prop_assert!(emits_or_refuses_cleanly(&robot)?);
        }
    }
}

/// A valid robot either emits (every file with mmgen's header) or is refused with an error
/// value: only a constant beyond f64's range may stop it (`a = 1e308`, say).
fn emits_or_refuses_cleanly(robot: &Robot) -> Result<bool, TestCaseError> {
    match mmgen::codegen::generate(robot, "robots/mutated.toml") {
        Ok(generated) => Ok(generated.files.iter().all(|f| {
            f.contents.starts_with("// @generated") || f.contents.starts_with("# @generated")
        })),
        Err(e @ mmgen::codegen::EmitError::NonFinite { .. }) => {
            prop_assert!(
                e.to_string().starts_with("robots/mutated.toml: error: "),
                "{e}"
            );
            Ok(true)
        }
        Err(e) => Err(TestCaseError::fail(e.to_string())),
    }
}

/// Replaces the value of numeric line `line` (modulo the line count) with `LONG_NUMBERS[value]`.
fn lengthen(text: &str, line: usize, value: usize) -> String {
    let numeric: Vec<usize> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| {
            l.split_once('=').is_some_and(|(_, v)| {
                let v = v.split('#').next().unwrap_or("").trim();
                v.parse::<f64>().is_ok_and(|x| x != 0.0)
            })
        })
        .map(|(i, _)| i)
        .collect();
    let target = numeric[line % numeric.len()];
    text.lines()
        .enumerate()
        .map(|(i, l)| match l.split_once('=') {
            Some((key, _)) if i == target => format!("{key}= {}", LONG_NUMBERS[value]),
            _ => l.to_owned(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, failure_persistence: None, ..ProptestConfig::default() })]

    /// Numbers of 17 and more significant digits in place of the description's values: mostly
    /// valid, so these exercise the big-integer coefficients through derivation and emission.
    #[test]
    fn long_number_mutants_derive_and_emit(
        replacements in prop::collection::vec((any::<usize>(), 0..LONG_NUMBERS.len()), 1..5)
    ) {
        let mut text = SOURCE.to_owned();
        for &(line, value) in &replacements {
            text = lengthen(&text, line, value);
        }
        if let Ok(robot) = Robot::from_toml("mutated.toml", &text) {
            prop_assert!(emits_or_refuses_cleanly(&robot)?);
        }
    }
}
