//! The `diaco` binary: the command line, and the desktop app when no subcommand is given.

use std::process::ExitCode;

use clap::Parser as _;

fn main() -> ExitCode {
    quiet_headless_vulkan();
    let cli = diaco::cli::Cli::parse();
    match diaco::cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error}");
            error.exit_code()
        }
    }
}

/// Mesa's Vulkan device-select layer asks the desktop session's compositor which GPU drives the
/// display; on a machine without a session (a server, CI) it prints "error: XDG_RUNTIME_DIR is
/// invalid or not set in the environment." twice, which reads as a failure of `render`. With no
/// session there is no display to match, so the layer is switched off for this process
/// (`NODEVICE_SELECT=1`, Mesa's own switch); a user's own setting is kept.
fn quiet_headless_vulkan() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none()
        && std::env::var_os("NODEVICE_SELECT").is_none()
    {
        #[allow(
            unsafe_code,
            reason = "the one environment change, before any thread exists"
        )]
        // SAFETY: the first statement of `main`: no other thread exists yet that could read the
        // environment while it changes.
        unsafe {
            std::env::set_var("NODEVICE_SELECT", "1");
        }
    }
}
