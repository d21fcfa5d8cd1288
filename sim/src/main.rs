//! `sim`: runs the thesis's chapter-5 experiments and writes CSV, plots and the AIAE table.

use clap::{Arg, Command};
use indicatif::{ProgressBar, ProgressStyle};
use sim::report;
use sim::run::{Log, simulate};
use sim::scenarios::Scenario;
use std::path::PathBuf;
use std::process::ExitCode;

fn cli() -> Command {
    let mut command = Command::new("sim")
        .about("Closed-loop simulation of the thesis's chapter-5 experiments on the generated xr4000_arm4 crate")
        .arg(Arg::new("out").long("out").value_name("DIR").default_value("results").help("Where CSV files and plots go").global(true))
        .subcommand_required(true)
        .subcommand(Command::new("all").about("Every scenario, then the AIAE table"));
    for scenario in Scenario::ALL {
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

fn main() -> ExitCode {
    let matches = cli().get_matches();
    let (name, sub) = matches.subcommand().expect("a subcommand is required");
    let out = PathBuf::from(sub.get_one::<String>("out").expect("defaulted"));
    let scenarios: Vec<Scenario> = if name == "all" {
        Scenario::ALL.to_vec()
    } else {
        Scenario::ALL
            .into_iter()
            .filter(|s| s.name() == name)
            .collect()
    };
    if let Err(e) = std::fs::create_dir_all(&out) {
        eprintln!("error: cannot create {}: {e}", out.display());
        return ExitCode::from(2);
    }
    let setups: Vec<(Scenario, Vec<sim::run::Setup>)> =
        scenarios.iter().map(|&s| (s, s.setups())).collect();
    let periods: u64 = setups
        .iter()
        .flat_map(|(_, v)| v)
        .map(|s| (s.duration * xr4000_arm4::RATE).round() as u64)
        .sum();
    let bar = ProgressBar::new(periods).with_style(
        ProgressStyle::with_template(
            "{msg:28} [{bar:40}] {percent:>3}% simulated, {elapsed} elapsed, ETA {eta}",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    let mut finished: Vec<(Scenario, Vec<Log>)> = Vec::new();
    let mut files = 0;
    for (scenario, runs) in setups {
        let mut logs = Vec::new();
        for setup in &runs {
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
            logs.push(log);
        }
        bar.suspend(|| say(&report::summary(scenario, &logs)));
        match report::write(&out, scenario, &logs) {
            Ok(written) => files += written.len(),
            Err(e) => {
                bar.abandon();
                eprintln!("error: {e}");
                return ExitCode::from(2);
            }
        }
        finished.push((scenario, logs));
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
    say(&format!("{files} files in {}\n", out.display()));
    ExitCode::SUCCESS
}
