//! Fixtures as one text, in rust-analyzer's style:
//!
//! ```text
//! //- /a.mdl
//! mdl 1.4;
//! export float f(float class);
//! //                   ^^^^^ error[reserved-word]
//! //- @1 /pkg/wood.png
//! PNG bytes as text
//! ```
//!
//! `//- PATH` starts a file (`@N` before the path puts it in search root N,
//! 0 by default; a path not ending in `.mdl` or `.pkg` is a resource file
//! with that text as its bytes); a text without any header is `/m.mdl`.
//! `$0` marks the cursor and is removed. A comment line of `^` marks the
//! columns of the line above it (the closest one that is no mark) and
//! names what is expected there: `error[code]`, `warning[code]`,
//! `hint[code]`. A mark of the first two columns, which `//` covers,
//! names its column: `//@0 ^^^^ error[code]`. Marks stay in the text, as
//! the comments they are.

use std::collections::BTreeMap;
use std::ops::Range;

use mdl_analysis::{AnalysisHost, FileId, Severity};

pub struct Fixture {
    /// (root, path, text) in the order given.
    pub files: Vec<(usize, String, String)>,
    /// The file (its index in `files`) and offset of `$0`.
    pub cursor: Option<(usize, usize)>,
    pub marks: Vec<Mark>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Mark {
    pub file: usize,
    pub range: Range<usize>,
    pub severity: SeverityName,
    pub code: String,
}

/// A severity as marks write it, ordered for stable output.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum SeverityName {
    Error,
    Warning,
    Information,
    Hint,
}

impl SeverityName {
    pub fn of(severity: Severity) -> Self {
        match severity {
            Severity::Error => SeverityName::Error,
            Severity::Warning => SeverityName::Warning,
            Severity::Information => SeverityName::Information,
            Severity::Hint => SeverityName::Hint,
        }
    }

    fn parse(word: &str) -> Option<Self> {
        Some(match word {
            "error" => SeverityName::Error,
            "warning" => SeverityName::Warning,
            "information" => SeverityName::Information,
            "hint" => SeverityName::Hint,
            _ => return None,
        })
    }

    fn word(self) -> &'static str {
        match self {
            SeverityName::Error => "error",
            SeverityName::Warning => "warning",
            SeverityName::Information => "information",
            SeverityName::Hint => "hint",
        }
    }
}

impl Fixture {
    pub fn parse(text: &str) -> Fixture {
        let mut files: Vec<(usize, String, String)> = Vec::new();
        if !text.starts_with("//- ") {
            files.push((0, "/m.mdl".to_string(), String::new()));
        }
        for line in text.split_inclusive('\n') {
            if let Some(header) = line.strip_prefix("//- ") {
                let header = header.trim();
                let (root, path) = match header.strip_prefix('@') {
                    Some(rest) => {
                        let (root, path) = rest.split_once(' ').expect("`//- @N PATH`");
                        (root.parse().expect("a root number"), path.trim())
                    }
                    None => (0, header),
                };
                files.push((root, path.to_string(), String::new()));
                continue;
            }
            files.last_mut().unwrap().2.push_str(line);
        }
        let mut cursor = None;
        for (index, (_, _, text)) in files.iter_mut().enumerate() {
            if let Some(at) = text.find("$0") {
                text.replace_range(at..at + 2, "");
                cursor = Some((index, at));
            }
        }
        let marks = files
            .iter()
            .enumerate()
            .flat_map(|(index, (_, _, text))| marks_of(index, text))
            .collect();
        Fixture {
            files,
            cursor,
            marks,
        }
    }

    /// A host with the fixture's files in their roots, and each file's id
    /// (resource files have none).
    pub fn host(&self) -> (AnalysisHost, Vec<Option<FileId>>) {
        let mut host = AnalysisHost::new();
        let roots = self
            .files
            .iter()
            .map(|(root, _, _)| root + 1)
            .max()
            .unwrap_or(1);
        let mut listings = vec![BTreeMap::new(); roots];
        let mut resources = vec![BTreeMap::new(); roots];
        let mut ids = Vec::new();
        for (root, path, text) in &self.files {
            if path.ends_with(".mdl") || path.ends_with(".pkg") {
                let id = host.add_file(text.clone());
                listings[*root].insert(path.clone(), id);
                ids.push(Some(id));
            } else {
                resources[*root].insert(
                    path.clone(),
                    mdl_analysis::input::ResourceFile {
                        size: text.len() as u64,
                        head: text.as_bytes().to_vec(),
                    },
                );
                ids.push(None);
            }
        }
        host.set_search_roots(
            listings
                .into_iter()
                .enumerate()
                .map(|(index, listing)| (format!("/root{index}"), listing))
                .collect(),
        );
        host.set_resource_files(resources);
        (host, ids)
    }

    /// The fixture's text again with `found` as its marks: what a failing
    /// check shows, to compare with or paste.
    pub fn render(&self, found: &[Mark]) -> String {
        let mut out = String::new();
        for (index, (root, path, text)) in self.files.iter().enumerate() {
            if self.files.len() > 1 || path != "/m.mdl" {
                let root = if *root == 0 {
                    String::new()
                } else {
                    format!("@{root} ")
                };
                out.push_str(&format!("//- {root}{path}\n"));
            }
            let mut offset = 0;
            for line in text.split_inclusive('\n') {
                let end = offset + line.len();
                if !is_mark_line(line) {
                    out.push_str(line);
                    if !line.ends_with('\n') {
                        out.push('\n');
                    }
                    for mark in found.iter().filter(|mark| {
                        mark.file == index
                            && offset <= mark.range.start
                            && mark.range.start < end.max(offset + 1)
                    }) {
                        let column = mark.range.start - offset;
                        let width = (mark.range.end.min(end) - mark.range.start).max(1);
                        let indent = if column < 2 {
                            format!("@{column} ")
                        } else {
                            " ".repeat(column - 2)
                        };
                        out.push_str(&format!(
                            "//{indent}{} {}[{}]\n",
                            "^".repeat(width),
                            mark.severity.word(),
                            mark.code
                        ));
                    }
                }
                offset = end;
            }
        }
        out
    }
}

fn is_mark_line(line: &str) -> bool {
    line.trim_start().strip_prefix("//").is_some_and(|rest| {
        let rest = rest.trim_start();
        let rest = match rest.strip_prefix('@') {
            Some(column) => column
                .trim_start_matches(|c: char| c.is_ascii_digit())
                .trim_start(),
            None => rest,
        };
        rest.starts_with('^')
    })
}

/// The marks of one file's text.
fn marks_of(file: usize, text: &str) -> Vec<Mark> {
    let mut marks = Vec::new();
    let mut marked_line: Option<usize> = None;
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        if is_mark_line(line) {
            let start = marked_line.expect("a mark needs a line above it");
            let carets = line.find('^').unwrap();
            let width = line[carets..].chars().take_while(|c| *c == '^').count();
            let rest = line[carets + width..].trim();
            // `//@N ^^^`: the column is N.
            let column = line
                .trim_start()
                .strip_prefix("//@")
                .and_then(|after| after.split_whitespace().next())
                .map_or(carets, |column| {
                    column.parse().expect("`//@N` names a column")
                });
            let (word, code) = rest
                .split_once('[')
                .map(|(word, code)| (word, code.trim_end_matches(']')))
                .unwrap_or_else(|| panic!("a mark names `severity[code]`: {line}"));
            marks.push(Mark {
                file,
                range: start + column..start + column + width,
                severity: SeverityName::parse(word.trim())
                    .unwrap_or_else(|| panic!("no severity `{word}` in {line}")),
                code: code.to_string(),
            });
        } else {
            marked_line = Some(offset);
        }
        offset += line.len();
    }
    marks
}

/// Checks a fixture: the diagnostics of its modules, the `unused-` ones
/// aside unless marked, are exactly its marks (a mark's range may cover
/// the start of a longer diagnostic's range on its line).
#[track_caller]
pub fn check_fixture(text: &str) {
    check_marks(text, false);
}

/// As [`check_fixture`], with the `unused-` diagnostics too: all of the
/// modules' diagnostics are exactly the marks.
#[track_caller]
pub fn check_every_diagnostic(text: &str) {
    check_marks(text, true);
}

#[track_caller]
fn check_marks(text: &str, unused_too: bool) {
    let fixture = Fixture::parse(text);
    let (host, ids) = fixture.host();
    let mut found = Vec::new();
    for (index, id) in ids.iter().enumerate() {
        let Some(id) = id else { continue };
        let file_text = &fixture.files[index].2;
        for diagnostic in host.diagnostics(*id) {
            let marked = fixture.marks.iter().any(|mark| {
                mark.file == index
                    && mark.code == diagnostic.code
                    && mark.range.start == diagnostic.range.start
            });
            if diagnostic.code.starts_with("unused-") && !marked && !unused_too {
                continue;
            }
            // Marks end at their line's end.
            let line_end = file_text[diagnostic.range.start..]
                .find('\n')
                .map_or(file_text.len(), |end| diagnostic.range.start + end);
            let end = diagnostic
                .range
                .end
                .min(line_end)
                .max(diagnostic.range.start + 1);
            found.push(Mark {
                file: index,
                range: diagnostic.range.start..end,
                severity: SeverityName::of(diagnostic.severity),
                code: diagnostic.code.to_string(),
            });
        }
    }
    let key = |mark: &Mark| {
        (
            mark.file,
            mark.range.start,
            mark.range.end,
            mark.severity,
            mark.code.clone(),
        )
    };
    let mut expected = fixture.marks.clone();
    expected.sort_by_key(key);
    found.sort_by_key(key);
    if expected != found {
        panic!(
            "the diagnostics differ from the marks.\nexpected:\n{}\nfound:\n{}",
            fixture.render(&expected),
            fixture.render(&found)
        );
    }
}
