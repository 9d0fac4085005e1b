//! `diaco-fuzz TARGET`: the AFL harness of one `diaco::fuzz` target, reading inputs from AFL.
//! `diaco-fuzz list` prints the targets, a line each: the name and its seed file endings.
//! Run it through `scripts/fuzz.sh TARGET SECONDS`.

use std::process::ExitCode;

fn main() -> ExitCode {
    let argument = std::env::args().nth(1);
    if argument.as_deref() == Some("list") {
        for target in diaco::fuzz::TARGETS {
            println!("{} {}", target.name, target.seeds.join(" "));
        }
        return ExitCode::SUCCESS;
    }
    let Some(target) = argument.and_then(|name| diaco::fuzz::target(&name)) else {
        let names: Vec<&str> = diaco::fuzz::TARGETS.iter().map(|t| t.name).collect();
        eprintln!("usage: diaco-fuzz TARGET | list (TARGET one of {})", names.join(", "));
        return ExitCode::from(2);
    };
    afl::fuzz!(|data: &[u8]| {
        (target.run)(data);
    });
    ExitCode::SUCCESS
}
