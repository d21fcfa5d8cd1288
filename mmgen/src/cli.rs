//! The `mmgen` command line. The binary is a thin wrapper around [`run`], so tests can drive
//! the exact code path users run, in process.
//!
//! Exit codes: 0 success; 2 invalid input (unreadable or invalid description, bad usage).

use std::ffi::OsString;
use std::io::Write;

use clap::{Arg, Command, value_parser};

use crate::robot::Robot;

/// Exit code for invalid input: an unreadable or invalid description, or bad usage.
pub const EXIT_INVALID: u8 = 2;

fn command() -> Command {
    Command::new("mmgen")
        .about("Derives exact mobile-manipulator models and emits no_std controller crates")
        .version(env!("CARGO_PKG_VERSION"))
        .subcommand_required(true)
        .subcommand(
            Command::new("check")
                .about("Validate a robot description and print its summary (n, p, m, joints, P)")
                .arg(
                    Arg::new("file")
                        .help("robot description, e.g. robots/xr4000_arm4.toml")
                        .required(true)
                        .value_parser(value_parser!(std::path::PathBuf)),
                ),
        )
}

/// Reads and validates a description file. On failure the rendered errors are the `Err`.
pub fn load(path: &std::path::Path) -> Result<Robot, String> {
    let shown = path.display().to_string();
    let source =
        std::fs::read_to_string(path).map_err(|e| format!("error: cannot read {shown}: {e}"))?;
    Robot::from_toml(&shown, &source).map_err(|d| d.to_string())
}

/// Runs the command line with `args` (including the program name), writing to `out` and
/// `err`; returns the process exit code.
pub fn run<I, T>(args: I, out: &mut dyn Write, err: &mut dyn Write) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let matches = match command().try_get_matches_from(args) {
        Ok(m) => m,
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
    match matches.subcommand() {
        Some(("check", sub)) => {
            let path = sub
                .get_one::<std::path::PathBuf>("file")
                .expect("required by clap");
            match load(path) {
                Ok(robot) => {
                    let _ = write!(out, "{robot}");
                    let _ = writeln!(out, "{}: ok", path.display());
                    0
                }
                Err(rendered) => {
                    let _ = writeln!(err, "{rendered}");
                    EXIT_INVALID
                }
            }
        }
        _ => unreachable!("clap requires a subcommand"),
    }
}
