//! Every diagnostic code that the analysis emits is documented in
//! `docs/diagnostics.md`, and every documented code is emitted somewhere.

mod common;

use std::collections::BTreeSet;
use std::path::Path;

fn emitted_codes() -> BTreeSet<String> {
    let mut codes = BTreeSet::new();
    for (_, source) in common::crate_sources("src") {
        // Every constructor and helper names the code first:
        // `Diagnostic::error("code", ...)`, `self.error("code", ...)`,
        // `error("code", ...)`.
        for constructor in ["error(", "warning(", "hint("] {
            for (at, _) in source.match_indices(constructor) {
                let rest = source[at + constructor.len()..].trim_start();
                if let Some(quoted) = rest.strip_prefix('"') {
                    let code = &quoted[..quoted.find('"').unwrap()];
                    // Codes are kebab-case; other helpers take a message.
                    if code
                        .bytes()
                        .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-')
                    {
                        codes.insert(code.to_string());
                    }
                }
            }
        }
    }
    codes
}

fn documented_codes() -> BTreeSet<String> {
    let catalogue = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/diagnostics.md"),
    )
    .unwrap();
    catalogue
        .lines()
        .filter_map(|line| line.strip_prefix("### `"))
        .map(|rest| rest[..rest.find('`').unwrap()].to_string())
        .collect()
}

#[test]
fn every_emitted_code_is_documented_and_every_documented_code_is_emitted() {
    let emitted = emitted_codes();
    let documented = documented_codes();
    assert!(emitted.len() > 15, "found only {emitted:?}");
    let undocumented: Vec<_> = emitted.difference(&documented).collect();
    let unused: Vec<_> = documented.difference(&emitted).collect();
    assert!(
        undocumented.is_empty(),
        "codes missing from docs/diagnostics.md: {undocumented:?}"
    );
    assert!(
        unused.is_empty(),
        "documented codes that nothing emits: {unused:?}"
    );
}

/// The language server links each diagnostic to `diagnostics.md#code`, so
/// every entry needs that anchor right above its heading.
#[test]
fn every_documented_code_has_its_link_anchor() {
    let catalogue = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/diagnostics.md"),
    )
    .unwrap();
    let lines: Vec<&str> = catalogue.lines().collect();
    for (index, line) in lines.iter().enumerate() {
        let Some(rest) = line.strip_prefix("### `") else {
            continue;
        };
        let code = &rest[..rest.find('`').unwrap()];
        let anchor = format!("<a id=\"{code}\"></a>");
        assert!(
            index > 0 && lines[index - 1] == anchor,
            "`{code}` lacks the line {anchor} above its heading"
        );
    }
}

/// One marked line of an example: `// error[code] at `text``, where the
/// code defaults to the entry's and `at` is optional.
#[derive(Debug)]
struct Mark {
    line: usize,
    severity: mdl_analysis::Severity,
    code: String,
    at: Option<String>,
}

fn marks_of(example: &str, entry_code: &str) -> Vec<Mark> {
    let mut marks = Vec::new();
    for (line, text) in example.lines().enumerate() {
        let Some(comment) = text.find("// ").map(|at| &text[at + 3..]) else {
            continue;
        };
        let (severity, rest) = if let Some(rest) = comment.strip_prefix("error") {
            (mdl_analysis::Severity::Error, rest)
        } else if let Some(rest) = comment.strip_prefix("warning") {
            (mdl_analysis::Severity::Warning, rest)
        } else if let Some(rest) = comment.strip_prefix("hint") {
            (mdl_analysis::Severity::Hint, rest)
        } else {
            continue;
        };
        let (code, rest) = match rest.strip_prefix('[') {
            Some(rest) => {
                let end = rest.find(']').unwrap();
                (rest[..end].to_string(), &rest[end + 1..])
            }
            None => (entry_code.to_string(), rest),
        };
        // Words after the mark that only describe it, such as "twice".
        if !rest.is_empty() && !rest.starts_with([' ', ':', ',', ';']) {
            continue;
        }
        let at = rest
            .trim_start_matches([',', ' '])
            .strip_prefix("at `")
            .and_then(|quoted| quoted.find('`').map(|end| quoted[..end].to_string()));
        marks.push(Mark {
            line,
            severity,
            code,
            at,
        });
    }
    marks
}

/// Every example of `docs/diagnostics.md` whose lines carry marks
/// (`// error[code]`, `// warning at `x``, or `^ error[code]` under the
/// line) gives those diagnostics there. An example is a fixture (`tests/common/fixture.rs`): one
/// module, or several files after `//- PATH` headers.
#[test]
fn the_examples_of_the_catalogue_give_the_diagnostics_they_mark() {
    let catalogue = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/diagnostics.md"),
    )
    .unwrap();
    let mut entry = String::new();
    let mut failures = Vec::new();
    let mut checked = 0;
    let mut lines = catalogue.lines();
    while let Some(line) = lines.next() {
        if let Some(rest) = line.strip_prefix("### `") {
            entry = rest[..rest.find('`').unwrap()].to_string();
            continue;
        }
        if line != "```mdl" {
            continue;
        }
        let example: Vec<&str> = lines.by_ref().take_while(|line| *line != "```").collect();
        let example = example.join("\n") + "\n";
        let fixture = common::fixture::Fixture::parse(&example);
        let (host, ids) = fixture.host();
        for (index, (_, path, text)) in fixture.files.iter().enumerate() {
            let Some(id) = ids[index] else { continue };
            let diagnostics = host.diagnostics(id);
            let line_of = |offset: usize| text[..offset].matches('\n').count();
            // Marks under the line, as in the fixtures of the tests.
            for mark in fixture.marks.iter().filter(|mark| mark.file == index) {
                checked += 1;
                let found = diagnostics.iter().any(|d| {
                    d.code == mark.code
                        && common::fixture::SeverityName::of(d.severity) == mark.severity
                        && d.range.start == mark.range.start
                });
                if !found {
                    failures.push(format!(
                        "`{entry}`: {path} expects {:?}[{}] at byte {}\n{example}",
                        mark.severity, mark.code, mark.range.start
                    ));
                }
            }
            for mark in marks_of(text, &entry) {
                let found = diagnostics.iter().any(|d| {
                    d.code == mark.code
                        && d.severity == mark.severity
                        && line_of(d.range.start) == mark.line
                        && mark
                            .at
                            .as_ref()
                            .is_none_or(|at| text[d.range.clone()].contains(at.as_str()))
                });
                checked += 1;
                if !found {
                    let got: Vec<String> = diagnostics
                        .iter()
                        .map(|d| {
                            format!(
                                "{:?}[{}] line {} `{}`",
                                d.severity,
                                d.code,
                                line_of(d.range.start) + 1,
                                &text[d.range.clone()]
                            )
                        })
                        .collect();
                    failures.push(format!(
                        "`{entry}`: {path} line {} expects {:?}[{}]{}; got {got:?}\n{example}",
                        mark.line + 1,
                        mark.severity,
                        mark.code,
                        mark.at
                            .as_ref()
                            .map(|at| format!(" at `{at}`"))
                            .unwrap_or_default()
                    ));
                }
            }
        }
    }
    assert!(checked > 110, "only {checked} marks");
    assert!(
        failures.is_empty(),
        "{} of {checked} marks fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
