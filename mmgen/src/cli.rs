//! The `mmgen` command line. The binary is a thin wrapper around [`run`], so tests can drive
//! the exact code path users run, in process.
//!
//! Exit codes: 0 success; 1 `--check` found generated files out of date; 2 invalid input
//! (unreadable or invalid description, bad usage) or an I/O failure.

use std::ffi::OsString;
use std::io::Write;

use clap::{Arg, Command, value_parser};

use crate::robot::Robot;
use crate::robot::urdf::export;
use crate::robot::urdf::import::Motion;

/// Exit code for invalid input: an unreadable or invalid description, or bad usage.
pub const EXIT_INVALID: u8 = 2;
/// Exit code of `--check` when generated files are out of date.
pub const EXIT_DRIFT: u8 = 1;

fn file_arg() -> Arg {
    Arg::new("file")
        .help("robot description, e.g. robots/xr4000_arm4.toml")
        .required(true)
        .value_parser(value_parser!(std::path::PathBuf))
}

fn command() -> Command {
    Command::new("mmgen")
        .about("Derives exact mobile-manipulator models and emits no_std controller crates")
        .long_about(
            "Derives exact mobile-manipulator models and emits no_std controller crates.\n\n\
             mmgen FILE writes the crate to generated/<robot name>/ (see --out); with --check it \
             writes nothing and exits 1 if any generated file is out of date.",
        )
        .version(env!("CARGO_PKG_VERSION"))
        .args_conflicts_with_subcommands(true)
        .arg(
            Arg::new("file")
                .help("robot description to generate the crate for, e.g. robots/xr4000_arm4.toml")
                .value_parser(value_parser!(std::path::PathBuf)),
        )
        .arg(
            Arg::new("out")
                .long("out")
                .value_name("DIR")
                .help("directory that holds the generated crates")
                .default_value("generated")
                .value_parser(value_parser!(std::path::PathBuf)),
        )
        .arg(
            Arg::new("runtime")
                .long("runtime")
                .value_name("DIR")
                .help("the mmgen-runtime crate the emitted Cargo.toml names by path (default: the one beside the output directory, else by version alone)")
                .value_parser(value_parser!(std::path::PathBuf)),
        )
        .arg(
            Arg::new("check")
                .long("check")
                .help("write nothing; exit 1 if the generated crate is out of date")
                .action(clap::ArgAction::SetTrue),
        )
        .subcommand(
            Command::new("stats")
                .about("Print the operation count of every emitted function")
                .arg(file_arg()),
        )
        .subcommand(
            Command::new("check")
                .about("Validate a robot description and print its summary (n, p, m, joints, P)")
                .arg(file_arg()),
        )
        .subcommand(
            Command::new("params")
                .about("Print the arm rows' base parameters: each as its exact regrouping of the standard parameters, and its value")
                .arg(file_arg()),
        )
        .subcommand(
            Command::new("import")
                .about("Print the self-contained TOML description of a URDF's chain on a platform, for review and editing")
                .arg(
                    Arg::new("file")
                        .help("the URDF, e.g. robots/urdf/ur5_robot.urdf")
                        .required(true)
                        .value_parser(value_parser!(std::path::PathBuf)),
                )
                .arg(
                    Arg::new("tip")
                        .long("tip")
                        .value_name("LINK")
                        .required(true)
                        .help("the link that carries the tool: the chain runs from the root down to it"),
                )
                .arg(
                    Arg::new("root")
                        .long("root")
                        .value_name("LINK")
                        .help("the link the platform moves (default: the URDF's root link)"),
                )
                .arg(
                    Arg::new("dof")
                        .long("dof")
                        .value_name("N")
                        .help("platform motions: the first N of x, y, yaw [default: 3]")
                        .value_parser(value_parser!(u8).range(0..=3))
                        .conflicts_with("motions"),
                )
                .arg(
                    Arg::new("motions")
                        .long("motions")
                        .value_name("LIST")
                        .help("platform motions, a subset of x,y,yaw in that order, e.g. x,yaw"),
                )
                .arg(
                    Arg::new("name")
                        .long("name")
                        .value_name("NAME")
                        .help("the robot's name (default: the URDF's robot name, lowercase)"),
                ),
        )
}

/// The description's path as generated headers show it: relative to `root` (the directory
/// that holds the output directory, normally the workspace root), so that `robots/x.toml`,
/// `./robots/x.toml` and `../robots/x.toml` from a subdirectory all give `robots/x.toml`;
/// failing that (a description outside the workspace), the path as given without `.`
/// components, `/`-separated: `/home/me/arm.toml`, never `//home/me/arm.toml`.
pub(crate) fn display_source(path: &std::path::Path, root: &std::path::Path) -> String {
    use std::path::Component;
    let join = |p: &std::path::Path| {
        let mut shown = String::new();
        for c in p.components() {
            match c {
                Component::CurDir => {}
                Component::RootDir => shown.push('/'),
                Component::Prefix(prefix) => shown.push_str(&prefix.as_os_str().to_string_lossy()),
                Component::ParentDir | Component::Normal(_) => {
                    if !shown.is_empty() && !shown.ends_with('/') {
                        shown.push('/');
                    }
                    shown.push_str(&c.as_os_str().to_string_lossy());
                }
            }
        }
        shown
    };
    let root = if root.as_os_str().is_empty() {
        std::path::Path::new(".")
    } else {
        root
    };
    if let (Ok(file), Ok(root)) = (path.canonicalize(), root.canonicalize())
        && let Ok(relative) = file.strip_prefix(&root)
    {
        return join(relative);
    }
    join(path)
}

/// The directory holding `out_dir` (the root generated headers are relative to).
fn root_of(out_dir: &std::path::Path) -> std::path::PathBuf {
    out_dir.parent().map_or_else(
        || std::path::PathBuf::from("."),
        std::path::Path::to_path_buf,
    )
}

/// How a crate written to `out_dir` reaches `mmgen-runtime`: by path to `runtime` when one is
/// given, or to the runtime beside `out_dir` (the mmgen workspace's `generated/`), else by
/// version alone. `Err` is the message for a `runtime` that is not the runtime crate.
fn runtime_source(
    out_dir: &std::path::Path,
    crate_name: &str,
    runtime: Option<&std::path::Path>,
) -> Result<crate::codegen::RuntimeSource, String> {
    let Some(runtime) = runtime else {
        let beside = root_of(out_dir).join("mmgen-runtime").join("Cargo.toml");
        return Ok(if beside.is_file() {
            crate::codegen::RuntimeSource::workspace()
        } else {
            crate::codegen::RuntimeSource::Version
        });
    };
    let target = runtime
        .join("Cargo.toml")
        .canonicalize()
        .ok()
        .and_then(|manifest| manifest.parent().map(std::path::Path::to_path_buf))
        .ok_or_else(|| {
            format!(
                "error: --runtime {}: no mmgen-runtime crate there (no Cargo.toml)",
                runtime.display()
            )
        })?;
    let from = resolved(&out_dir.join(crate_name))
        .ok_or_else(|| format!("error: cannot resolve {}", out_dir.display()))?;
    Ok(crate::codegen::RuntimeSource::Path(relative(
        &from, &target,
    )))
}

/// `path` made absolute with its longest existing ancestor's symbolic links resolved (the rest
/// need not exist yet), so that it compares with canonical paths.
fn resolved(path: &std::path::Path) -> Option<std::path::PathBuf> {
    let absolute = std::path::absolute(path).ok()?;
    let mut existing = absolute.as_path();
    let mut rest = Vec::new();
    loop {
        if let Ok(canonical) = existing.canonicalize() {
            return Some(rest.iter().rev().fold(canonical, |p, c| p.join(c)));
        }
        rest.push(existing.file_name()?.to_os_string());
        existing = existing.parent()?;
    }
}

/// The `/`-separated path from directory `from` to `to`, both absolute.
fn relative(from: &std::path::Path, to: &std::path::Path) -> String {
    let (a, b): (Vec<_>, Vec<_>) = (from.components().collect(), to.components().collect());
    let common = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let mut parts: Vec<String> = vec!["..".to_owned(); a.len() - common];
    parts.extend(
        b[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    if parts.is_empty() {
        ".".to_owned()
    } else {
        parts.join("/")
    }
}

/// `mmgen FILE [--out DIR] [--runtime DIR] [--check]`.
fn generate(
    path: &std::path::Path,
    out_dir: &std::path::Path,
    runtime_dir: Option<&std::path::Path>,
    check: bool,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> u8 {
    let start = std::time::Instant::now();
    let robot = match Robot::from_path(path) {
        Ok(robot) => robot,
        Err(e) => return fail(err, e),
    };
    let source = display_source(path, &root_of(out_dir));
    let runtime = match runtime_source(out_dir, &robot.name, runtime_dir) {
        Ok(runtime) => runtime,
        Err(message) => return fail(err, message),
    };
    let generated = match crate::codegen::generate_with(&robot, &source, &runtime) {
        Ok(generated) => generated,
        Err(e) => return fail(err, e),
    };
    let outcome = match crate::codegen::write::ensure_crate(&generated, out_dir, check) {
        Ok(outcome) => outcome,
        Err(e) => {
            let _ = writeln!(
                err,
                "error: cannot write {}: {e}",
                out_dir.join(&robot.name).display()
            );
            return EXIT_INVALID;
        }
    };
    let elapsed = start.elapsed();
    let arm = generated
        .stats
        .iter()
        .find(|s| s.id == crate::codegen::FunctionId::ArmTorque)
        .map(|s| s.standalone);
    let ops = arm.map_or(String::new(), |o| {
        format!(
            "; arm_torque {} mul, {} add, {} sin_cos",
            o.mul, o.add, o.trig
        )
    });
    let dir = out_dir.join(&robot.name);
    if check {
        if outcome.stale.is_empty() && outcome.extra.is_empty() {
            let _ = writeln!(
                out,
                "{}: {} is up to date ({} files) in {:.1?}{ops}",
                robot.name,
                dir.display(),
                generated.files.len(),
                elapsed
            );
            return 0;
        }
        for path in &outcome.stale {
            let _ = writeln!(err, "error: {} is out of date", path.display());
        }
        for path in &outcome.extra {
            let _ = writeln!(
                err,
                "error: {} is not produced by the generator",
                path.display()
            );
        }
        // The command as the user can run it from here: the description's path as given.
        let mut flags = String::new();
        if out_dir != std::path::Path::new("generated") {
            flags.push_str(&format!(" --out {}", out_dir.display()));
        }
        if let Some(runtime) = runtime_dir {
            flags.push_str(&format!(" --runtime {}", runtime.display()));
        }
        let given = path.display();
        let _ = writeln!(
            err,
            "help: run `mmgen {given}{flags}` (cargo run --release -p mmgen -- {given}{flags}) to regenerate"
        );
        return EXIT_DRIFT;
    }
    let _ = writeln!(
        out,
        "{}: {} ({} files, {} written, {} removed) in {:.1?}{ops}",
        robot.name,
        dir.display(),
        generated.files.len(),
        outcome.written.len(),
        outcome.extra.len(),
        elapsed
    );
    if runtime == crate::codegen::RuntimeSource::Version {
        let _ = writeln!(
            out,
            "note: {} names mmgen-runtime by version alone: rerun with `--runtime <path to mmgen-runtime>` to name it by path, or give the workspace that uses the crate a `[patch.crates-io]` entry `mmgen-runtime = {{ path = \"…\" }}` (edits to the generated Cargo.toml are overwritten by the next run)",
            dir.join("Cargo.toml").display()
        );
    }
    0
}

/// Whether the command line names more than one description file (clap reads the second as
/// an unknown subcommand, which would be a confusing message).
fn several_descriptions(args: &[OsString]) -> bool {
    let files = args
        .iter()
        .skip(1)
        .filter(|a| {
            let path = std::path::Path::new(a);
            path.extension().is_some_and(|e| e == "toml" || e == "urdf") || path.is_file()
        })
        .count();
    files > 1
}

/// Prints an error and gives the invalid-input exit code.
fn fail(err: &mut dyn Write, e: impl core::fmt::Display) -> u8 {
    let _ = writeln!(err, "{e}");
    EXIT_INVALID
}

/// Runs the command line with `args` (including the program name), writing to `out` and
/// `err`; returns the process exit code.
pub fn run<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let args: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let matches = match command().try_get_matches_from(&args) {
        Ok(m) => m,
        Err(_) if several_descriptions(&args) => {
            let _ = writeln!(
                err,
                "error: mmgen takes one description at a time; run it once per file, e.g. `for f in robots/*.toml; do mmgen \"$f\"; done`"
            );
            return EXIT_INVALID;
        }
        Err(e) => {
            let rendered = e.render().to_string();
            return if e.use_stderr() {
                let _ = write!(err, "{rendered}");
                EXIT_INVALID
            } else {
                let _ = write!(out, "{rendered}");
                0
            };
        }
    };
    let file = |m: &clap::ArgMatches| m.get_one::<std::path::PathBuf>("file").cloned();
    match matches.subcommand() {
        Some(("stats", sub)) => match file(sub) {
            Some(path) => stats(&path, out, err),
            None => usage(err),
        },
        Some(("check", sub)) => match file(sub) {
            Some(path) => check(&path, out, err),
            None => usage(err),
        },
        Some(("params", sub)) => match file(sub) {
            Some(path) => params(&path, out, err),
            None => usage(err),
        },
        Some(("import", sub)) => match file(sub) {
            Some(path) => import(&path, sub, out, err),
            None => usage(err),
        },
        _ => match file(&matches) {
            Some(path) => {
                let out_dir = matches
                    .get_one::<std::path::PathBuf>("out")
                    .map_or_else(|| std::path::PathBuf::from("generated"), Clone::clone);
                let runtime = matches.get_one::<std::path::PathBuf>("runtime");
                generate(
                    &path,
                    &out_dir,
                    runtime.map(std::path::PathBuf::as_path),
                    matches.get_flag("check"),
                    out,
                    err,
                )
            }
            None => usage(err),
        },
    }
}

/// `mmgen` without a description.
fn usage(err: &mut dyn Write) -> u8 {
    let _ = write!(err, "{}", command().render_usage());
    let _ = writeln!(
        err,
        "\nerror: give a robot description, e.g. `mmgen robots/xr4000_arm4.toml`, or a subcommand (check, stats, params, import)"
    );
    EXIT_INVALID
}

/// `mmgen stats FILE`.
fn stats(path: &std::path::Path, out: &mut dyn Write, err: &mut dyn Write) -> u8 {
    match Robot::from_path(path) {
        Ok(robot) => {
            let source = display_source(path, std::path::Path::new("."));
            match crate::codegen::generate(&robot, &source) {
                Ok(generated) => {
                    let _ = write!(out, "{}", generated.stats_table());
                    0
                }
                Err(e) => fail(err, e),
            }
        }
        Err(e) => fail(err, e),
    }
}

/// `mmgen params FILE`: the base parameters, exactly.
fn params(path: &std::path::Path, out: &mut dyn Write, err: &mut dyn Write) -> u8 {
    match Robot::from_path(path) {
        Ok(robot) => {
            let base = crate::identification::BaseParameters::new(&robot);
            let _ = write!(out, "{}", base.describe(&robot));
            0
        }
        Err(e) => fail(err, e),
    }
}

/// `mmgen check FILE`: the summary and the thesis claims, checked exactly.
fn check(path: &std::path::Path, out: &mut dyn Write, err: &mut dyn Write) -> u8 {
    let robot = match Robot::from_path(path) {
        Ok(robot) => robot,
        Err(e) => return fail(err, e),
    };
    let _ = write!(out, "{robot}");
    let claims =
        crate::dynamics::ReducedModel::derive(&robot, crate::dynamics::Symbol::Christoffel).claims;
    let mark = |ok: bool| {
        if ok {
            "holds"
        } else {
            "does not hold: extra terms derived"
        }
    };
    let _ = writeln!(out, "thesis claims, checked exactly:");
    let _ = writeln!(
        out,
        "  H22 = H_m, the fixed-base arm's (2.11): {}",
        mark(claims.h22_is_fixed_base)
    );
    let _ = writeln!(
        out,
        "  h_ijk = 0 for translational platform DoF (2.19): {}",
        mark(claims.translational_symbols_nonzero.is_empty())
    );
    let _ = writeln!(
        out,
        "  g2 = g_m(q_m), horizontal platform (2.10): {}",
        mark(claims.gravity_platform_independent)
    );
    let _ = writeln!(out, "{}: ok", path.display());
    0
}

/// `--motions x,y,yaw`: a subset of the platform motions, in that order.
fn motions(list: &str) -> Result<Vec<Motion>, String> {
    let mut out: Vec<Motion> = Vec::new();
    for item in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let Some(m) = Motion::ALL.into_iter().find(|m| m.name() == item) else {
            return Err(format!(
                "error: --motions: unknown platform motion `{item}`, expected x, y or yaw"
            ));
        };
        if out.last().is_some_and(|&last| last as u8 >= m as u8) {
            return Err(format!(
                "error: --motions: `{item}` is repeated or out of order; list each motion once, in the order x, y, yaw"
            ));
        }
        out.push(m);
    }
    Ok(out)
}

/// `mmgen import FILE.urdf --tip LINK [--root LINK] [--dof N | --motions LIST] [--name NAME]`:
/// the description, on `out`; then it is read back, and any problem with it as it stands is
/// reported (exit 2), so that the printed text is never silently unusable.
fn import(
    path: &std::path::Path,
    matches: &clap::ArgMatches,
    out: &mut dyn Write,
    err: &mut dyn Write,
) -> u8 {
    let arg = |id: &str| matches.get_one::<String>(id).map(String::as_str);
    let tip = arg("tip").unwrap_or_default();
    let root = arg("root");
    let mut command = format!("mmgen import {} --tip {tip}", path.display());
    if let Some(root) = root {
        command.push_str(&format!(" --root {root}"));
    }
    let chosen = match (arg("motions"), matches.get_one::<u8>("dof")) {
        (Some(list), _) => {
            command.push_str(&format!(" --motions {list}"));
            motions(list)
        }
        (None, dof) => {
            let dof = dof.copied().unwrap_or(3);
            if matches.get_one::<u8>("dof").is_some() {
                command.push_str(&format!(" --dof {dof}"));
            }
            Ok(Motion::ALL[..usize::from(dof)].to_vec())
        }
    };
    let chosen = match chosen {
        Ok(m) => m,
        Err(message) => return fail(err, message),
    };
    let urdf = match crate::robot::Urdf::from_path(path) {
        Ok(urdf) => urdf,
        Err(e) => return fail(err, e),
    };
    let chain = match urdf.chain(root, tip) {
        Ok(chain) => chain,
        Err(e) => return fail(err, e),
    };
    let name = match arg("name") {
        Some(name) if crate::robot::is_identifier(name, true) => {
            command.push_str(&format!(" --name {name}"));
            name.to_owned()
        }
        Some(name) => {
            return fail(
                err,
                format!(
                    "error: --name `{name}` is not a lowercase identifier: it names the generated crate; use [a-z][a-z0-9_]*"
                ),
            );
        }
        None => {
            let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned());
            urdf.identifier_name(stem.as_deref().unwrap_or("robot"))
        }
    };
    let settings = export::Settings {
        name: &name,
        motions: &chosen,
        command: &command,
    };
    let text = export::description(&urdf, &chain, &settings);
    let _ = write!(out, "{text}");
    match Robot::from_toml(&format!("{name}.toml"), &text) {
        Ok(_) => 0,
        Err(e) => fail(
            err,
            format!(
                "error: the imported description (printed above, shown here as {name}.toml) does not read back as it stands; edit it before use:\n{e}"
            ),
        ),
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::display_source;

    #[test]
    fn header_paths_are_clean() {
        let root = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
        let inside = root.join("robots/xr4000_arm4.toml");
        for (path, expected) in [
            (inside.as_path(), "robots/xr4000_arm4.toml"),
            (Path::new("/no/such/dir/arm.toml"), "/no/such/dir/arm.toml"),
            (Path::new("./no/such/./arm.toml"), "no/such/arm.toml"),
            (Path::new("../no/such/arm.toml"), "../no/such/arm.toml"),
        ] {
            assert_eq!(display_source(path, root), expected, "{}", path.display());
        }
    }
}
