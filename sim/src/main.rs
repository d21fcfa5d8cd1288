//! `sim`: runs the thesis's chapter-5 experiments on `xr4000_arm4`, and the generic scenarios
//! on any robot of the table, and writes CSV, plots, the AIAE table and the limits table.

use clap::builder::PossibleValuesParser;
use clap::error::ErrorKind;
use clap::{Arg, ArgAction, Command};
use indicatif::{ProgressBar, ProgressStyle};
use sim::generic::Generic;
use sim::report;
use sim::robot::{self, Robot, Visit};
use sim::run::{Log, Setup, simulate};
use sim::scenarios::{self, Scenario};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// `--short`: every run ends after this many simulated seconds (a smoke test of the whole
/// pipeline: runs, CSV, figures).
const SHORT: f64 = 2.0;

fn cli() -> Command {
    let mut command = Command::new("sim")
        .about("Closed-loop simulation: the thesis's chapter-5 experiments on xr4000_arm4, and generic scenarios on any generated robot")
        .arg(Arg::new("out").long("out").value_name("DIR").default_value("results").help("Where CSV files and plots go (the generic scenarios' in DIR/<robot>/)").global(true))
        .arg(
            Arg::new("robot")
                .long("robot")
                .value_name("NAME")
                .default_value(robot::DEFAULT)
                .value_parser(PossibleValuesParser::new(robot::NAMES))
                .help("The generated crate to simulate (the chapter-5 scenarios are xr4000_arm4's)")
                .global(true),
        )
        .arg(
            Arg::new("short")
                .long("short")
                .action(ArgAction::SetTrue)
                .help(format!("End every run after {SHORT} s (a quick check that everything runs)"))
                .global(true),
        )
        .subcommand_required(true)
        .subcommand(Command::new("all").about("Every scenario of the robot (for xr4000_arm4 chapter 5's first, then the AIAE table), then the generic ones"))
        .subcommand(Command::new("generic").about("The generic scenarios: circle, push, obstacle, limits"))
        .subcommand(Command::new("robots").about("Lists the robots --robot knows, one a line"))
        .subcommand(Command::new("differential").about("The UR5 on a differential-drive base (ur5_differential): chapter 5's large circle and a sideways line the base cannot follow directly (also part of `all`)"))
        .subcommand(Command::new("identify").about("Identification: xr4000_arm4's and ur5_ridgeback's base parameters estimated from the torques of perturbed twins along exciting trajectories, and the controller run with the identified parameters (also part of `all`)"));
    for scenario in Scenario::ALL {
        command = command.subcommand(Command::new(scenario.name()).about(scenario.about()));
    }
    for scenario in Generic::ALL {
        command = command.subcommand(Command::new(scenario.name()).about(scenario.about()));
    }
    command
}

/// Prints to stdout; a closed pipe (`sim all | head`) is not an error worth a panic: the
/// rest of the text is dropped, the files are still written.
fn say(text: &str) {
    use std::io::Write as _;
    let _ = std::io::stdout().lock().write_all(text.as_bytes());
}

/// What to run: chapter-5 scenarios (the thesis robot only), generic ones on the robot.
struct Plan {
    chapter5: Vec<Scenario>,
    generic: Vec<Generic>,
    out: PathBuf,
    short: bool,
}

/// The progress bar over every period of every run.
fn progress(periods: u64) -> ProgressBar {
    ProgressBar::new(periods).with_style(
        ProgressStyle::with_template(
            "{msg:28} [{bar:40}] {percent:>3}% simulated, {elapsed} elapsed, ETA {eta}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    )
}

/// The control periods of a set of runs.
fn periods<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    setups: &[Setup<R, N, P, M, T>],
) -> u64
where
    R: Robot<N, P, M, T>,
{
    setups
        .iter()
        .map(|s| (s.duration * R::RATE).round() as u64)
        .sum()
}

/// Runs every setup, advancing the bar.
fn run<R, const N: usize, const P: usize, const M: usize, const T: usize>(
    bar: &ProgressBar,
    setups: &[Setup<R, N, P, M, T>],
) -> Vec<Log<R, N, P, M, T>>
where
    R: Robot<N, P, M, T>,
{
    setups
        .iter()
        .map(|setup| {
            bar.set_message(setup.name.clone());
            let mut pending = 0;
            let log = simulate(setup, || {
                pending += 1;
                if pending == 250 {
                    bar.inc(pending);
                    pending = 0;
                }
            });
            bar.inc(pending);
            log
        })
        .collect()
}

/// The setups of each scenario, shortened under `--short`.
fn shorten<S, R, const N: usize, const P: usize, const M: usize, const T: usize>(
    scenarios: &[S],
    setups: impl Fn(S) -> Vec<Setup<R, N, P, M, T>>,
    short: bool,
) -> Vec<(S, Vec<Setup<R, N, P, M, T>>)>
where
    S: Copy,
{
    scenarios
        .iter()
        .map(|&s| {
            let mut runs = setups(s);
            if short {
                for run in &mut runs {
                    run.duration = run.duration.min(SHORT);
                }
            }
            (s, runs)
        })
        .collect()
}

fn create(dir: &Path) -> Result<(), ExitCode> {
    std::fs::create_dir_all(dir).map_err(|e| {
        eprintln!("error: cannot create {}: {e}", dir.display());
        ExitCode::from(2)
    })
}

impl Visit for Plan {
    type Output = ExitCode;

    fn visit<R, const N: usize, const P: usize, const M: usize, const T: usize>(self) -> ExitCode
    where
        R: Robot<N, P, M, T>,
    {
        let robot_dir = self.out.join(R::NAME);
        for dir in [&self.out, &robot_dir] {
            if let Err(code) = create(dir) {
                return code;
            }
        }
        let chapter5 = shorten(&self.chapter5, Scenario::setups, self.short);
        let generic = shorten(&self.generic, |g| g.setups::<R, N, P, M, T>(), self.short);
        let total = chapter5.iter().map(|(_, v)| periods(v)).sum::<u64>()
            + generic.iter().map(|(_, v)| periods(v)).sum::<u64>();
        let bar = progress(total);
        let fail = |bar: &ProgressBar, e: String| {
            bar.abandon();
            eprintln!("error: {e}");
            ExitCode::from(2)
        };
        let mut finished: Vec<(Scenario, Vec<scenarios::Log>)> = Vec::new();
        let mut files = 0;
        for (scenario, runs) in chapter5 {
            let logs = run(&bar, &runs);
            bar.suspend(|| say(&report::summary(scenario, &logs)));
            match report::write(&self.out, scenario, &logs) {
                Ok(written) => files += written.len(),
                Err(e) => return fail(&bar, e),
            }
            finished.push((scenario, logs));
        }
        let mut generic_files = 0;
        for (scenario, runs) in generic {
            let logs = run(&bar, &runs);
            bar.suspend(|| say(&report::summary_generic(scenario, &logs)));
            match report::write_generic(&robot_dir, scenario, &logs) {
                Ok(written) => generic_files += written.len(),
                Err(e) => return fail(&bar, e),
            }
        }
        bar.finish_and_clear();
        let find = |s: Scenario| {
            finished
                .iter()
                .find(|(f, _)| *f == s)
                .map(|(_, l)| l.as_slice())
        };
        if let (Some(small), Some(large), Some(obstacles)) = (
            find(Scenario::SmallCircle),
            find(Scenario::LargeCircle),
            find(Scenario::Obstacles),
        ) {
            say(&format!(
                "\n{}\n",
                report::aiae_table(&report::table_logs(small, large, obstacles))
            ));
        }
        if !self.chapter5.is_empty() {
            say(&format!("{files} files in {}\n", self.out.display()));
        }
        if !self.generic.is_empty() {
            say(&format!(
                "{generic_files} files in {}\n",
                robot_dir.display()
            ));
        }
        ExitCode::SUCCESS
    }
}

fn main() -> ExitCode {
    let matches = cli().get_matches();
    let (name, sub) = matches.subcommand().expect("a subcommand is required");
    if name == "robots" {
        say(&format!("{}\n", robot::NAMES.join("\n")));
        return ExitCode::SUCCESS;
    }
    let robot = sub.get_one::<String>("robot").expect("defaulted");
    let thesis = robot == robot::DEFAULT;
    let out = PathBuf::from(sub.get_one::<String>("out").expect("defaulted"));
    if name == "identify" || (name == "all" && thesis) {
        if !thesis {
            cli()
                .error(
                    ErrorKind::InvalidSubcommand,
                    "`identify` is a fixed scenario (xr4000_arm4 and ur5_ridgeback against their perturbed twins): leave out --robot",
                )
                .exit();
        }
        if let Err(code) = create(&out) {
            return code;
        }
        match sim::identify::run(&out) {
            Ok(text) => say(&format!("{text}\n")),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        }
        if name == "identify" {
            return ExitCode::SUCCESS;
        }
    }
    if name == "differential" || (name == "all" && thesis) {
        if !thesis {
            cli()
                .error(
                    ErrorKind::InvalidSubcommand,
                    "`differential` is a fixed scenario (ur5_differential): leave out --robot",
                )
                .exit();
        }
        if let Err(code) = create(&out) {
            return code;
        }
        match sim::differential::run(&out) {
            Ok(text) => say(&text),
            Err(e) => {
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        }
        if name == "differential" {
            return ExitCode::SUCCESS;
        }
    }
    let chapter5: Vec<Scenario> = match name {
        "all" if thesis => Scenario::ALL.to_vec(),
        _ => Scenario::ALL
            .into_iter()
            .filter(|s| s.name() == name)
            .collect(),
    };
    if !chapter5.is_empty() && !thesis {
        cli()
            .error(
                ErrorKind::InvalidSubcommand,
                format!(
                    "`{name}` is a chapter-5 scenario of {}; on {robot} run `all`, `generic` or one of {}",
                    robot::DEFAULT,
                    Generic::ALL.map(Generic::name).join(", ")
                ),
            )
            .exit();
    }
    let generic: Vec<Generic> = match name {
        "all" | "generic" => Generic::ALL.to_vec(),
        _ => Generic::ALL
            .into_iter()
            .filter(|s| s.name() == name)
            .collect(),
    };
    let plan = Plan {
        chapter5,
        generic,
        out,
        short: sub.get_flag("short"),
    };
    robot::with_robot(robot, plan).expect("clap accepts only the robots of the table")
}
