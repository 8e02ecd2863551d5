//! Replays inputs on stable, outside libFuzzer, with a full backtrace
//! where one breaks its target:
//!
//!   cargo run -p mdl-fuzzing --example replay -- TARGET FILE...

fn main() -> std::process::ExitCode {
    let mut arguments = std::env::args().skip(1);
    let (Some(target), files) = (arguments.next(), arguments.collect::<Vec<_>>()) else {
        eprintln!("usage: replay TARGET FILE...");
        return std::process::ExitCode::from(2);
    };
    for file in files {
        let bytes = match std::fs::read(&file) {
            Ok(bytes) => bytes,
            Err(error) => {
                eprintln!("error: {file}: {error}");
                return std::process::ExitCode::from(2);
            }
        };
        let started = std::time::Instant::now();
        mdl_fuzzing::run(&target, &bytes);
        eprintln!("{target} {file}: held, {:?}", started.elapsed());
    }
    std::process::ExitCode::SUCCESS
}
