//! The command line: subcommands and their arguments.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "mdl-lsp",
    version,
    about = "Language server and tools for NVIDIA's Material Definition Language"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Parse MDL files and report their syntax errors (exit 1 if any).
    Parse {
        /// Also print each file's syntax tree.
        #[arg(long)]
        tree: bool,
        /// The files to parse; a directory stands for its `.mdl` files.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
}

/// Exit status for usage and I/O failures.
pub const EXIT_FAILURE: u8 = 2;

pub fn run() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) => {
            let _ = error.print();
            return if error.use_stderr() {
                ExitCode::from(EXIT_FAILURE)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    match cli.command {
        Command::Parse { tree, files } => crate::parse_command::run(&files, tree),
    }
}
