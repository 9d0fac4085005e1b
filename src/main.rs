//! The `diaco` binary: the command line, and the desktop app when no subcommand is given.

use std::process::ExitCode;

use clap::Parser as _;

fn main() -> ExitCode {
    let cli = diaco::cli::Cli::parse();
    match diaco::cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            error.exit_code()
        }
    }
}
