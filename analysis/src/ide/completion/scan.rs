//! The scanner: what the text before the cursor opens (braces,
//! parentheses, annotation blocks, a declaration's header), and so the
//! context a completion is asked in.

use super::call_context::CallContext;
use crate::types::Type;

/// What the text before the cursor has open: braces, parentheses,
/// brackets and annotation blocks, and where the current statement or
/// argument of each level starts. Comments and strings are skipped.
pub(super) struct Scan {
    /// The open groups, outermost first: the opener and its offset.
    pub(super) open: Vec<(Open, usize)>,
    /// Where the current segment (statement, argument) starts, for the
    /// module level and then for each open group.
    pub(super) starts: Vec<usize>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Open {
    Brace,
    /// `let {`: variable declarations.
    Let,
    Paren,
    Bracket,
    Annotation,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Context {
    Import {
        path: String,
        using: bool,
    },
    UsingNames {
        path: String,
    },
    /// `using ::m |`: the keyword `import` comes next.
    UsingImport,
    Annotation,
    TopLevel {
        after_export: bool,
    },
    /// `in_switch`: directly in a switch body (11.6), where `case` and
    /// `default` may stand.
    Statement {
        in_switch: bool,
    },
    Parameter,
    Types,
    Expression {
        in_material: bool,
        call: Option<CallContext>,
    },
    Nothing,
}

impl Scan {
    pub(super) fn of(text: &str) -> Scan {
        let bytes = text.as_bytes();
        let mut scan = Scan {
            open: Vec::new(),
            starts: vec![0],
        };
        let mut i = 0;
        while i < bytes.len() {
            let c = bytes[i];
            let next = bytes.get(i + 1).copied();
            match c {
                b'/' if next == Some(b'/') || next == Some(b'*') => {
                    let end = if next == Some(b'/') {
                        text[i..].find('\n').map_or(bytes.len(), |n| i + n)
                    } else {
                        text[i + 2..]
                            .find("*/")
                            .map_or(bytes.len(), |n| i + 2 + n + 2)
                    };
                    // A comment before a segment's first word is not part
                    // of it.
                    let start = scan.starts.last_mut().expect("a level");
                    if text[*start..i].trim().is_empty() {
                        *start = end;
                    }
                    i = end;
                    continue;
                }
                b'"' => {
                    i += 1;
                    while i < bytes.len() && bytes[i] != b'"' && bytes[i] != b'\n' {
                        i += if bytes[i] == b'\\' { 2 } else { 1 };
                    }
                }
                b'{' => {
                    let before = text[..i].trim_end();
                    let after_let = before.ends_with("let")
                        && !before[..before.len() - 3]
                            .ends_with(|c: char| c.is_ascii_alphanumeric() || c == '_');
                    let open = if after_let { Open::Let } else { Open::Brace };
                    scan.push(open, i, i + 1);
                }
                b'(' => scan.push(Open::Paren, i, i + 1),
                b'[' if next == Some(b'[') => {
                    scan.push(Open::Annotation, i, i + 2);
                    i += 1;
                }
                b'[' => scan.push(Open::Bracket, i, i + 1),
                b'}' | b')' => scan.pop(i + 1),
                b']' if next == Some(b']') && scan.innermost() == Some(Open::Annotation) => {
                    scan.pop(i + 2);
                    i += 1;
                }
                b']' => scan.pop(i + 1),
                b';' => *scan.starts.last_mut().expect("a level") = i + 1,
                b',' if scan
                    .innermost()
                    .is_some_and(|open| !matches!(open, Open::Brace | Open::Let)) =>
                {
                    *scan.starts.last_mut().expect("a level") = i + 1;
                }
                _ => {}
            }
            i += 1;
        }
        scan
    }

    pub(super) fn push(&mut self, open: Open, at: usize, start: usize) {
        self.open.push((open, at));
        self.starts.push(start);
    }

    pub(super) fn pop(&mut self, after: usize) {
        let Some((open, _)) = self.open.pop() else {
            return;
        };
        self.starts.pop();
        // A closed body ends a statement or declaration; a closed
        // parenthesis or let block does not.
        if open == Open::Brace && self.innermost().is_none_or(|open| open == Open::Brace) {
            *self.starts.last_mut().expect("a level") = after;
        }
    }

    pub(super) fn innermost(&self) -> Option<Open> {
        self.open.last().map(|(open, _)| *open)
    }

    pub(super) fn segment_start(&self) -> usize {
        *self.starts.last().expect("a level")
    }

    /// The current segment of the innermost level, trimmed.
    pub(super) fn segment<'a>(&self, text: &'a str) -> &'a str {
        text[*self.starts.last().expect("a level")..].trim()
    }

    /// The module-level declaration's text so far.
    pub(super) fn declaration<'a>(&self, text: &'a str) -> &'a str {
        text[self.starts[0]..].trim()
    }

    pub(super) fn context(&self, text: &str) -> Context {
        let segment = self.segment(text);
        let declaration = self.declaration(text);
        let words: Vec<&str> = declaration.split_whitespace().collect();
        let exported = words.first() == Some(&"export");
        let first = words.get(usize::from(exported)).copied().unwrap_or("");
        let in_material = first == "material";
        // The parameter list of a function or material: the first
        // parenthesis of the declaration, before any `=`.
        let first_paren = text[self.starts[0]..]
            .find('(')
            .map(|at| at + self.starts[0])
            .filter(|at| !text[self.starts[0]..*at].contains('='));
        let in_parameters = self.open.len() == 1
            && self.open[0].0 == Open::Paren
            && Some(self.open[0].1) == first_paren
            && first != "import"
            && first != "using";
        let call = || CallContext::of(text, self);
        match self.innermost() {
            None => {
                if first == "import" {
                    let after = declaration
                        .rsplit([',', ' ', '\t', '\n'])
                        .next()
                        .unwrap_or("");
                    let path = if after == "import" { "" } else { after };
                    return Context::Import {
                        path: path.to_string(),
                        using: false,
                    };
                }
                if first == "using" {
                    let rest: Vec<&str> = words[usize::from(exported) + 1..].to_vec();
                    return match rest.as_slice() {
                        [] => Context::Import {
                            path: String::new(),
                            using: true,
                        },
                        [path] if !text.ends_with(char::is_whitespace) => Context::Import {
                            path: path.to_string(),
                            using: true,
                        },
                        [_] => Context::UsingImport,
                        [path, "import", ..] => Context::UsingNames {
                            path: path.to_string(),
                        },
                        _ => Context::Nothing,
                    };
                }
                if segment.is_empty() {
                    return Context::TopLevel {
                        after_export: false,
                    };
                }
                if segment == "export" {
                    return Context::TopLevel { after_export: true };
                }
                if segment.contains('=') {
                    return Context::Expression {
                        in_material,
                        call: None,
                    };
                }
                if segment.split_whitespace().all(|word| {
                    matches!(
                        word,
                        "export" | "const" | "uniform" | "varying" | "declarative"
                    )
                }) {
                    return Context::Types;
                }
                Context::Nothing
            }
            Some(Open::Annotation) => Context::Annotation,
            Some(Open::Paren) if in_parameters => {
                // A parameter list: a parameter's default is an expression.
                if segment.contains('=') {
                    Context::Expression {
                        in_material,
                        call: None,
                    }
                } else if segment.is_empty() {
                    Context::Parameter
                } else if segment
                    .split_whitespace()
                    .all(|word| matches!(word, "uniform" | "varying"))
                {
                    Context::Types
                } else {
                    Context::Nothing
                }
            }
            Some(Open::Paren) => Context::Expression {
                in_material,
                call: call(),
            },
            Some(Open::Let) => {
                if segment.contains('=') {
                    Context::Expression {
                        in_material,
                        call: None,
                    }
                } else if segment.is_empty() {
                    Context::Types
                } else {
                    Context::Nothing
                }
            }
            Some(Open::Bracket) => Context::Expression {
                in_material,
                call: None,
            },
            Some(Open::Brace) => {
                if self.open.len() == 1 && (first == "struct" || first == "enum") {
                    return if first == "struct" && !segment.contains('=') {
                        Context::Types
                    } else if first == "struct" {
                        Context::Expression {
                            in_material,
                            call: None,
                        }
                    } else {
                        Context::Nothing
                    };
                }
                let (_, brace) = *self.open.last().expect("an open group");
                let in_switch = text[self.starts[self.starts.len() - 2]..brace]
                    .trim_start()
                    .starts_with("switch");
                let segment_words: Vec<&str> = segment.split_whitespace().collect();
                // `case 1:` and `default:` end where a statement starts.
                if in_switch
                    && (segment_words.first() == Some(&"case") || segment == "default:")
                    && segment.ends_with(':')
                    && !segment.ends_with("::")
                {
                    return Context::Statement { in_switch };
                }
                let opens_with_type = segment_words.first().is_some_and(|word| {
                    Type::builtin(word).is_some()
                        || *word == "uniform"
                        || *word == "varying"
                        || *word == "const"
                });
                if segment.contains('=')
                    || segment_words.first() == Some(&"return")
                    || segment_words.first() == Some(&"case")
                {
                    return Context::Expression {
                        in_material,
                        call: None,
                    };
                }
                if segment.is_empty()
                    || segment == "else"
                    || segment == "do"
                    || segment.ends_with(')')
                        && ["if", "for", "while"]
                            .iter()
                            .any(|keyword| segment.starts_with(keyword))
                {
                    return Context::Statement { in_switch };
                }
                if opens_with_type {
                    return Context::Nothing;
                }
                Context::Expression {
                    in_material,
                    call: None,
                }
            }
        }
    }
}
