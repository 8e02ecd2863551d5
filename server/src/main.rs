//! `mdl-lsp`: the MDL language server and its command-line tools.

mod cli;
mod parse_command;

use std::process::ExitCode;

fn main() -> ExitCode {
    cli::run()
}
