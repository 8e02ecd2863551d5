//! `mdl-lsp`: the MDL language server (without a subcommand, or with
//! `--stdio`) and its command-line tools.

use std::process::ExitCode;

fn main() -> ExitCode {
    mdl_lsp::cli::run()
}
