//! The command line: subcommands and their arguments.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand, ValueEnum};

#[derive(Parser)]
#[command(
    name = "mdl-lsp",
    version,
    about = "Language server and tools for NVIDIA's Material Definition Language"
)]
struct Cli {
    /// Serve the Language Server Protocol over standard input and output
    /// (also what `mdl-lsp` without a subcommand does).
    #[arg(long)]
    stdio: bool,
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Clone, Copy, ValueEnum)]
pub enum OutputFormat {
    /// Messages with the source line and a caret, on standard error.
    Human,
    /// One JSON array of diagnostics on standard output.
    Json,
}

#[derive(Subcommand)]
enum Command {
    /// Check MDL files and report their diagnostics (exit 1 if any is an error).
    Check {
        /// A search path, searched in the order given (repeatable).
        #[arg(short = 'I', value_name = "DIR")]
        include: Vec<PathBuf>,
        /// How to print the diagnostics.
        #[arg(long, value_enum, default_value = "human")]
        format: OutputFormat,
        /// Print hints too (`unused-import`); by default only errors and
        /// warnings are printed.
        #[arg(long)]
        hints: bool,
        /// The files to check; a directory stands for its `.mdl` files.
        #[arg(required = true)]
        paths: Vec<PathBuf>,
    },
    /// Print what a module exports: materials, functions, types, constants
    /// and annotations, with parameters, defaults, annotations and
    /// enable_if values (JSON documented in docs/inspect.md).
    Inspect {
        /// A search path, searched in the order given (repeatable).
        #[arg(short = 'I', value_name = "DIR")]
        include: Vec<PathBuf>,
        /// How to print the summary: text, or one JSON object on standard
        /// output.
        #[arg(long, value_enum, default_value = "human")]
        format: OutputFormat,
        /// A module file, or a module's qualified name (`::pkg::module`)
        /// found on the search paths.
        module: String,
    },
    /// Format MDL files in place (docs/formatting.md); with --check, print
    /// the diff of what would change instead (exit 1 if anything would).
    Fmt {
        /// Write nothing: print a unified diff of each file that would
        /// change, and exit 1 if any would.
        #[arg(long)]
        check: bool,
        /// The files to format; a directory stands for its `.mdl` files,
        /// `-` for standard input (formatted to standard output).
        #[arg(required = true)]
        paths: Vec<PathBuf>,
    },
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
    let Some(command) = cli.command else {
        return crate::lsp::serve();
    };
    if cli.stdio {
        eprintln!("error: --stdio serves the language server and takes no subcommand");
        return ExitCode::from(EXIT_FAILURE);
    }
    match command {
        Command::Check {
            include,
            format,
            hints,
            paths,
        } => crate::check_command::run(crate::check_command::CheckOptions {
            include,
            format,
            hints,
            paths,
        }),
        Command::Inspect {
            include,
            format,
            module,
        } => crate::inspect_command::run(crate::inspect_command::InspectOptions {
            include,
            format,
            module,
        }),
        Command::Fmt { check, paths } => {
            crate::fmt_command::run(crate::fmt_command::FmtOptions { check, paths })
        }
        Command::Parse { tree, files } => crate::parse_command::run(&files, tree),
    }
}
