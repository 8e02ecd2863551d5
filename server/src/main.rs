//! `mdl-lsp`: the MDL language server and its command-line tools.

mod check_command;
mod cli;
mod files;
mod inspect_command;
mod line_index;
mod parse_command;

use std::process::ExitCode;

fn main() -> ExitCode {
    cli::run()
}
