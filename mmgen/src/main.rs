//! The `mmgen` binary; all logic is in [`mmgen::cli`].

use std::process::ExitCode;

fn main() -> ExitCode {
    let code = mmgen::cli::run(
        std::env::args_os(),
        &mut std::io::stdout(),
        &mut std::io::stderr(),
    );
    ExitCode::from(code)
}
