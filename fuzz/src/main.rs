//! `diaco-fuzz TARGET`: the AFL harness of one `diaco::fuzz` target, reading inputs from AFL.
//! Run it through `scripts/fuzz.sh TARGET SECONDS`.

use std::process::ExitCode;

fn main() -> ExitCode {
    let Some(target) = std::env::args().nth(1).and_then(|name| diaco::fuzz::target(&name)) else {
        let names: Vec<&str> = diaco::fuzz::TARGETS.iter().map(|t| t.name).collect();
        eprintln!("usage: diaco-fuzz TARGET (one of {})", names.join(", "));
        return ExitCode::from(2);
    };
    afl::fuzz!(|data: &[u8]| {
        (target.run)(data);
    });
    ExitCode::SUCCESS
}
