//! `mdl-lsp`: the MDL language server (without a subcommand, or with
//! `--stdio`) and its command-line tools.

mod check_command;
mod cli;
mod fmt_command;
mod inspect_command;
mod line_index;
mod lsp;
mod parse_command;

use std::process::ExitCode;

fn main() -> ExitCode {
    cli::run()
}
