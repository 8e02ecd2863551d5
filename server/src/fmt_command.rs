//! `mdl-lsp fmt`: formats MDL files in place, or with `--check` prints
//! what would change (`docs/formatting.md`).

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use mdl_analysis::format::format;

use crate::cli::EXIT_FAILURE;

pub struct FmtOptions {
    pub check: bool,
    pub paths: Vec<PathBuf>,
}

/// What became of the files so far.
#[derive(Default)]
struct Outcome {
    /// With `--check`: a file would change.
    unformatted: bool,
    /// A syntax error, or a file that could not be read or written.
    failed: bool,
    /// Standard output failed (a closed pipe): said once, then not used.
    stdout_failed: bool,
}

impl Outcome {
    fn stdout_error(&mut self, error: &std::io::Error) {
        if !self.stdout_failed {
            eprintln!("error: cannot write to standard output: {error}");
        }
        self.stdout_failed = true;
        self.failed = true;
    }
}

pub fn run(options: FmtOptions) -> ExitCode {
    let mut outcome = Outcome::default();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for path in &options.paths {
        if path.as_os_str() == "-" {
            format_stdin(options.check, &mut out, &mut outcome);
            continue;
        }
        let files = match expand(path) {
            Ok(files) => files,
            Err(error) => {
                eprintln!("error: {}: {error}", path.display());
                outcome.failed = true;
                continue;
            }
        };
        for file in files {
            format_file(&file, options.check, &mut out, &mut outcome);
        }
    }
    if let Err(error) = out.flush() {
        outcome.stdout_error(&error);
    }
    if outcome.failed {
        ExitCode::from(EXIT_FAILURE)
    } else if outcome.unformatted {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

/// A named file as it is, a directory as its `.mdl` files (recursively,
/// in path order).
fn expand(path: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut files = mdl_loader::files::expand(path)?;
    if path.is_dir() {
        files.retain(|file| file.extension().is_some_and(|ext| ext == "mdl"));
    }
    Ok(files)
}

fn format_file(path: &Path, check: bool, out: &mut impl Write, outcome: &mut Outcome) {
    let text = match mdl_loader::files::read_module(path).map(String::from_utf8) {
        Ok(Ok(text)) => text,
        Ok(Err(_)) => {
            eprintln!("error: {}: not UTF-8", path.display());
            outcome.failed = true;
            return;
        }
        Err(error) => {
            eprintln!("error: {}: cannot read: {error}", path.display());
            outcome.failed = true;
            return;
        }
    };
    let display = path.display().to_string();
    let Some(formatted) = format_text(&display, &text, outcome) else {
        return;
    };
    if formatted == text {
        return;
    }
    if check {
        outcome.unformatted = true;
        print_diff(out, &display, &text, &formatted, outcome);
    } else if let Err(error) = write_atomically(path, &formatted) {
        eprintln!("error: {display}: cannot write: {error}");
        outcome.failed = true;
    }
}

fn format_stdin(check: bool, out: &mut impl Write, outcome: &mut Outcome) {
    let mut text = String::new();
    if let Err(error) = std::io::stdin().read_to_string(&mut text) {
        eprintln!("error: <stdin>: cannot read: {error}");
        outcome.failed = true;
        return;
    }
    let Some(formatted) = format_text("<stdin>", &text, outcome) else {
        return;
    };
    if !check {
        if let Err(error) = out.write_all(formatted.as_bytes()) {
            outcome.stdout_error(&error);
        }
    } else if formatted != text {
        outcome.unformatted = true;
        print_diff(out, "<stdin>", &text, &formatted, outcome);
    }
}

/// The formatted text, or `None` after reporting its syntax error.
fn format_text(display: &str, text: &str, outcome: &mut Outcome) -> Option<String> {
    match format(text) {
        Ok(formatted) => Some(formatted),
        Err(error) => {
            eprintln!(
                "{display}:{}:{}: {}",
                error.line, error.column, error.message
            );
            outcome.failed = true;
            None
        }
    }
}

fn print_diff(out: &mut impl Write, display: &str, old: &str, new: &str, outcome: &mut Outcome) {
    if outcome.stdout_failed {
        return;
    }
    let diff = similar::TextDiff::configure()
        .algorithm(similar::Algorithm::Myers)
        .timeout(std::time::Duration::from_secs(1))
        .diff_lines(old, new);
    let mut unified = diff.unified_diff();
    unified.context_radius(3).header(display, display);
    if let Err(error) = write!(out, "{unified}") {
        outcome.stdout_error(&error);
    }
}

/// Replaces the file's contents: a temporary file in the same directory,
/// with the original's permissions, renamed over it.
/// A symbolic link's target is written, the link stays.
fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    let path = &std::fs::canonicalize(path)?;
    let permissions = std::fs::metadata(path)?.permissions();
    let directory = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    let name = path
        .file_name()
        .map_or_else(|| "file".into(), |name| name.to_string_lossy().into_owned());
    let mut attempt = 0;
    let (temporary, mut file) = loop {
        let candidate = directory.join(format!(
            ".{name}.mdl-lsp-fmt.{}.{attempt}.tmp",
            std::process::id()
        ));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&candidate)
        {
            Ok(file) => break (candidate, file),
            Err(error) if error.kind() == std::io::ErrorKind::AlreadyExists && attempt < 100 => {
                attempt += 1;
            }
            Err(error) => return Err(error),
        }
    };
    let written = file
        .write_all(text.as_bytes())
        .and_then(|()| file.sync_all())
        .and_then(|()| std::fs::set_permissions(&temporary, permissions))
        .and_then(|()| std::fs::rename(&temporary, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&temporary);
    }
    written
}
