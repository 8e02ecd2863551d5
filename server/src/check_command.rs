//! `mdl-lsp check`: every diagnostic of the named files, for people (like
//! rustc) or for scripts (JSON). Modules they import are analysed but not
//! reported.

use std::collections::HashMap;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use codespan_reporting::diagnostic::{Diagnostic as Report, Label, Severity as ReportSeverity};
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term::{self, termcolor};
use mdl_analysis::{Diagnostic, FileId, Severity};
use mdl_loader::{LoadOptions, LoadedFile, Workspace};
use serde::Serialize;

use crate::cli::{EXIT_FAILURE, OutputFormat};
use crate::line_index::LineIndex;

pub struct CheckOptions {
    pub include: Vec<PathBuf>,
    pub format: OutputFormat,
    /// Report hints too; by default only errors, warnings and information.
    pub hints: bool,
    pub paths: Vec<PathBuf>,
}

pub fn run(options: CheckOptions) -> ExitCode {
    let workspace = match mdl_loader::load(&LoadOptions {
        include: options.include.clone(),
        paths: options.paths.clone(),
    }) {
        Ok(workspace) => workspace,
        Err(message) => {
            eprintln!("error: {message}");
            return ExitCode::from(EXIT_FAILURE);
        }
    };
    let mut findings = Vec::new();
    for path in &workspace.reported {
        let file = &workspace.files[path];
        for diagnostic in workspace.host.diagnostics(file.id) {
            if options.hints || diagnostic.severity != Severity::Hint {
                findings.push((file, diagnostic));
            }
        }
    }
    for (file, diagnostic) in &workspace.archive_findings {
        findings.push((file, diagnostic));
    }
    let errors = findings
        .iter()
        .filter(|(_, diagnostic)| diagnostic.severity == Severity::Error)
        .count();
    let printed = match options.format {
        OutputFormat::Human => print_human(&workspace, &findings, errors),
        OutputFormat::Json => print_json(&workspace, &findings),
    };
    if let Err(error) = printed {
        eprintln!("error: cannot write the report: {error}");
        return ExitCode::from(EXIT_FAILURE);
    }
    if errors > 0 {
        ExitCode::FAILURE
    } else {
        ExitCode::SUCCESS
    }
}

fn severity_name(severity: Severity) -> &'static str {
    match severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
        Severity::Information => "information",
        Severity::Hint => "hint",
    }
}

fn print_human(
    workspace: &Workspace,
    findings: &[(&LoadedFile, &Diagnostic)],
    errors: usize,
) -> std::io::Result<()> {
    let mut sources = SimpleFiles::new();
    let mut source_ids = HashMap::new();
    let mut source_of = |file: FileId, display: &str| -> usize {
        *source_ids.entry(file).or_insert_with(|| {
            sources.add(
                display.to_string(),
                workspace.host.file_text(file).to_string(),
            )
        })
    };
    let display_of: HashMap<FileId, &str> = workspace
        .files
        .values()
        .chain(workspace.archive_findings.iter().map(|(file, _)| file))
        .map(|loaded| (loaded.id, loaded.display.as_str()))
        .collect();
    let mut reports = Vec::new();
    // A mistake repeated a thousand times reads no better in full: the
    // first few of each code per file are shown, the rest counted.
    let mut shown: HashMap<(FileId, &str), usize> = HashMap::new();
    let mut omitted: Vec<(&str, &str, usize)> = Vec::new();
    for (file, diagnostic) in findings {
        let count = shown.entry((file.id, diagnostic.code)).or_default();
        *count += 1;
        if *count > MAX_SHOWN_PER_CODE {
            match omitted
                .iter_mut()
                .find(|(display, code, _)| *display == file.display && *code == diagnostic.code)
            {
                Some((_, _, more)) => *more += 1,
                None => omitted.push((&file.display, diagnostic.code, 1)),
            }
            continue;
        }
        let id = source_of(file.id, &file.display);
        let mut labels = vec![Label::primary(id, diagnostic.range.clone())];
        for related in &diagnostic.related {
            let fallback = workspace
                .host
                .file_path(related.file)
                .unwrap_or_else(|| "?".to_string());
            let related_id = source_of(
                related.file,
                display_of.get(&related.file).copied().unwrap_or(&fallback),
            );
            labels.push(
                Label::secondary(related_id, related.range.clone())
                    .with_message(related.message.clone()),
            );
        }
        let severity = match diagnostic.severity {
            Severity::Error => ReportSeverity::Error,
            Severity::Warning => ReportSeverity::Warning,
            Severity::Information => ReportSeverity::Note,
            Severity::Hint => ReportSeverity::Help,
        };
        reports.push(
            Report::new(severity)
                .with_code(diagnostic.code)
                .with_message(diagnostic.message.clone())
                .with_labels(labels),
        );
    }
    let colour = if std::io::stderr().is_terminal() {
        termcolor::ColorChoice::Auto
    } else {
        termcolor::ColorChoice::Never
    };
    // One write per 64 KiB, not per styled piece of text.
    let stream = termcolor::BufferWriter::stderr(colour);
    let mut writer = stream.buffer();
    let config = term::Config::default();
    for report in &reports {
        term::emit_to_write_style(&mut writer, &config, &sources, report)
            .map_err(|error| std::io::Error::other(error.to_string()))?;
        if writer.as_slice().len() > 64 << 10 {
            stream.print(&writer)?;
            writer.clear();
        }
    }
    for (display, code, more) in omitted {
        writeln!(
            writer,
            "note: {more} more `{code}` diagnostic{} in {display} not shown (`--format json` lists every one)",
            plural(more)
        )?;
    }
    let warnings = findings
        .iter()
        .filter(|(_, d)| d.severity == Severity::Warning)
        .count();
    let files = workspace.reported.len();
    writeln!(
        writer,
        "checked {files} file{}: {errors} error{}, {warnings} warning{}",
        plural(files),
        plural(errors),
        plural(warnings)
    )?;
    stream.print(&writer)
}

/// How many diagnostics of one code in one file the human output shows.
const MAX_SHOWN_PER_CODE: usize = 20;

fn plural(count: usize) -> &'static str {
    if count == 1 { "" } else { "s" }
}

#[derive(Serialize)]
struct JsonPosition {
    line: usize,
    column: usize,
}

#[derive(Serialize)]
struct JsonRange {
    start: JsonPosition,
    end: JsonPosition,
}

#[derive(Serialize)]
struct JsonRelated {
    file: String,
    range: JsonRange,
    message: String,
}

#[derive(Serialize)]
struct JsonDiagnostic {
    file: String,
    severity: &'static str,
    code: &'static str,
    message: String,
    range: JsonRange,
    related: Vec<JsonRelated>,
}

fn print_json(
    workspace: &Workspace,
    findings: &[(&LoadedFile, &Diagnostic)],
) -> std::io::Result<()> {
    let display_of: HashMap<FileId, &str> = workspace
        .files
        .values()
        .chain(workspace.archive_findings.iter().map(|(file, _)| file))
        .map(|loaded| (loaded.id, loaded.display.as_str()))
        .collect();
    // One index per file, not one per position.
    let indexes: std::cell::RefCell<HashMap<FileId, LineIndex>> = Default::default();
    let range_in = |file: FileId, range: &std::ops::Range<usize>| {
        let mut indexes = indexes.borrow_mut();
        let index = indexes
            .entry(file)
            .or_insert_with(|| LineIndex::new(workspace.host.file_text(file)));
        let (start_line, start_column) = index.line_column(range.start);
        let (end_line, end_column) = index.line_column(range.end);
        JsonRange {
            start: JsonPosition {
                line: start_line,
                column: start_column,
            },
            end: JsonPosition {
                line: end_line,
                column: end_column,
            },
        }
    };
    let diagnostics: Vec<JsonDiagnostic> = findings
        .iter()
        .map(|(file, diagnostic)| JsonDiagnostic {
            file: file.display.clone(),
            severity: severity_name(diagnostic.severity),
            code: diagnostic.code,
            message: diagnostic.message.clone(),
            range: range_in(file.id, &diagnostic.range),
            related: diagnostic
                .related
                .iter()
                .map(|related| JsonRelated {
                    file: display_of.get(&related.file).map_or_else(
                        || {
                            workspace
                                .host
                                .file_path(related.file)
                                .unwrap_or_else(|| "?".to_string())
                        },
                        |shown| shown.to_string(),
                    ),
                    range: range_in(related.file, &related.range),
                    message: related.message.clone(),
                })
                .collect(),
        })
        .collect();
    let mut out = std::io::BufWriter::with_capacity(64 << 10, std::io::stdout().lock());
    serde_json::to_writer_pretty(&mut out, &diagnostics).map_err(std::io::Error::other)?;
    writeln!(out)?;
    out.flush()
}
