//! `mdl-lsp`: the MDL language server (`lsp`) and its command-line tools
//! (`cli`). The binary is `cli::run`; the library exists so that the fuzz
//! targets (`fuzzing/`) drive the same server in one process.

mod check_command;
pub mod cli;
mod fmt_command;
mod inspect_command;
mod line_index;
pub mod lsp;
mod memory;
mod parse_command;
