//! `mdl-lsp parse`: the syntax tree and syntax errors of files.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use codespan_reporting::diagnostic::{Diagnostic as Report, Label, Severity as ReportSeverity};
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term::{self, termcolor};
use mdl_analysis::{Diagnostic, Severity, syntax};

use crate::cli::EXIT_FAILURE;

pub fn run(files: &[PathBuf], print_tree: bool) -> ExitCode {
    let mut sources = SimpleFiles::new();
    let mut reports = Vec::new();
    let mut io_failure = false;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut paths = Vec::new();
    for path in files {
        match mdl_loader::files::expand(path) {
            Ok(found) => paths.extend(found),
            Err(error) => {
                eprintln!("error: cannot read {}: {error}", path.display());
                io_failure = true;
            }
        }
    }
    for path in &paths {
        let text = match std::fs::read_to_string(path) {
            Ok(text) => text,
            Err(error) => {
                eprintln!("error: cannot read {}: {error}", path.display());
                io_failure = true;
                continue;
            }
        };
        let tree = syntax::parse(&text);
        if print_tree {
            let _ = writeln!(out, "{}", syntax::render_tree(&tree, &text));
        }
        let diagnostics = syntax::syntax_diagnostics(&tree, &text);
        let file_id = sources.add(path.display().to_string(), text);
        reports.extend(diagnostics.into_iter().map(|d| to_report(file_id, d)));
    }
    let colour = if std::io::stderr().is_terminal() {
        termcolor::ColorChoice::Auto
    } else {
        termcolor::ColorChoice::Never
    };
    let writer = termcolor::StandardStream::stderr(colour);
    let config = term::Config::default();
    let mut writer = writer.lock();
    for report in &reports {
        let _ = term::emit_to_write_style(&mut writer, &config, &sources, report);
    }
    let errors = reports
        .iter()
        .filter(|report| report.severity == ReportSeverity::Error)
        .count();
    if errors > 0 {
        let _ = writeln!(
            writer,
            "{errors} syntax error{} in {} file{}",
            if errors == 1 { "" } else { "s" },
            paths.len(),
            if paths.len() == 1 { "" } else { "s" }
        );
    }
    if io_failure {
        ExitCode::from(EXIT_FAILURE)
    } else if errors > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

fn to_report(file_id: usize, diagnostic: Diagnostic) -> Report<usize> {
    let severity = match diagnostic.severity {
        Severity::Error => ReportSeverity::Error,
        Severity::Warning => ReportSeverity::Warning,
        Severity::Information => ReportSeverity::Note,
        Severity::Hint => ReportSeverity::Help,
    };
    Report::new(severity)
        .with_code(diagnostic.code)
        .with_message(diagnostic.message)
        .with_labels(vec![Label::primary(file_id, diagnostic.range)])
}
