//! Completion by context. What the text before the cursor opens (braces,
//! parentheses, annotation blocks, a declaration's header) tells the
//! context:
//!
//! - import and using declarations (section 15.1): the packages and modules
//!   on the search paths, after a module the names it exports and `*`;
//! - after `m::` the declarations a module exports, after `value.` the
//!   members of its type (struct fields, vector components, the fields of
//!   the material types);
//! - inside `[[ ... ]]` the annotations in scope (14);
//! - inside a call's parentheses `name:` for the parameters of the
//!   overloads that still match the arguments typed so far (12.4);
//! - the names in scope, then the keywords and built-in types that may
//!   stand there: declarations at module level (with snippets of a
//!   material and a function), statements in a body, expressions, and
//!   parameters.
//!
//! Where the type the position expects is known (an argument of a known
//! parameter, a typed variable's initializer, a `return`, an assignment's
//! right side), candidates of that type (or one that converts to it,
//! 6.7.2 and 9) get a higher [`Completion::relevance`] and come first.

use crate::db::Db;
use crate::hir::infer::{file_types, member_type};
use crate::hir::resolve::{Definition, file_names};
use crate::hir::signatures::{
    Signature, constant_type, constructors, describe_type, function_signature, item_type,
    struct_fields,
};
use crate::hir::{ItemKind, item_name_range, module_items};
use crate::input::{SourceFile, Workspace};
use crate::modules::{ModuleRef, file_location, module_exports, module_imports};
use crate::syntax::{field, kind};
use crate::types::{ItemRef, Type};

use super::{SymbolKind, type_at};

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Completion {
    pub label: String,
    pub kind: CompletionKind,
    /// A type or what the name is.
    pub detail: Option<String>,
    /// What to insert instead of the label: for [`CompletionKind::Snippet`]
    /// in LSP snippet syntax (`${1:name}`; [`plain_text`] drops the
    /// placeholders).
    pub insert_text: Option<String>,
    /// How well the candidate fits the type expected at the cursor: 2 for
    /// that type, 1 for a type that converts to it implicitly, 0 otherwise
    /// or where nothing is expected. The list is sorted by it, highest
    /// first, and keeps its order within one relevance.
    pub relevance: u8,
    /// The module-level declaration the candidate names, for resolving
    /// its details later ([`resolve`]).
    pub declaration: Option<CompletionDeclaration>,
    /// The declaration, for ranking by type.
    item: Option<ItemRef>,
    /// A local's declared type or a member's type, for ranking.
    local_type: Option<Type>,
}

/// A declaration as completion items carry it: the module's qualified
/// name, the declaration's name and which overload of that name (0 for the
/// first in source order).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompletionDeclaration {
    pub module: String,
    pub name: String,
    pub overload: usize,
}

/// What [`resolve`] adds to an item: the signature or type, and markdown
/// from the declaration's annotations (display name, description).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompletionDetails {
    pub detail: Option<String>,
    pub documentation: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CompletionKind {
    Symbol(SymbolKind),
    Member,
    Keyword,
    /// `name:` inside a call.
    NamedArgument,
    /// A package (a folder on the search paths) in an import path.
    Package,
    /// A module in an import path.
    Module,
    /// A declaration skeleton; `insert_text` holds it in snippet syntax.
    Snippet,
}

impl Completion {
    fn new(label: impl Into<String>, kind: CompletionKind) -> Self {
        Completion {
            label: label.into(),
            kind,
            detail: None,
            insert_text: None,
            relevance: 0,
            declaration: None,
            item: None,
            local_type: None,
        }
    }

    fn with_detail(mut self, detail: Option<String>) -> Self {
        self.detail = detail;
        self
    }
}

/// A snippet without its placeholders: `${1:name}` becomes `name`, `$1`,
/// `${2}` and `$0` nothing, `\$` a dollar sign; for clients without
/// snippet support.
pub fn plain_text(snippet: &str) -> String {
    let mut out = String::new();
    let mut chars = snippet.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                if let Some(next) = chars.next() {
                    out.push(next);
                }
            }
            '$' if chars.peek() == Some(&'{') => {
                chars.next();
                while chars.peek().is_some_and(char::is_ascii_digit) {
                    chars.next();
                }
                if chars.peek() == Some(&':') {
                    chars.next();
                }
                // The default, up to the matching brace (defaults may nest
                // parentheses but no braces here).
                let mut depth = 0;
                for c in chars.by_ref() {
                    match c {
                        '{' => depth += 1,
                        '}' if depth == 0 => break,
                        '}' => depth -= 1,
                        _ => {}
                    }
                    out.push(c);
                }
            }
            '$' if chars.peek().is_some_and(char::is_ascii_digit) => {
                while chars.peek().is_some_and(char::is_ascii_digit) {
                    chars.next();
                }
            }
            _ => out.push(c),
        }
    }
    out
}

/// The skeletons offered where a module-level declaration may start. Both
/// are valid MDL once `::df` is imported (the material's default BSDF).
pub const SNIPPETS: [(&str, &str, &str); 2] = [
    (
        "export material",
        "a material definition (13)",
        "export material ${1:name}(${2}) = material(\n    surface: material_surface(\n        scattering: ${3:df::diffuse_reflection_bsdf()}\n    )\n);",
    ),
    (
        "export function",
        "a function definition (12)",
        "export ${1:float} ${2:name}(${3}) {\n    return ${4:0.0};\n}",
    ),
];

pub fn completions(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Vec<Completion> {
    let text = file.text(db);
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let partial = before
        .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_')
        .len();
    let head = &before[..partial];
    let scan = Scan::of(head);
    let context = match scan.context(head) {
        // After `m::`, the context of the qualified name's start.
        context
            if head.ends_with("::")
                && !matches!(
                    context,
                    Context::Import { .. } | Context::UsingNames { .. } | Context::UsingImport
                ) =>
        {
            let start = head
                .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_' || c == ':')
                .len();
            Scan::of(&head[..start]).context(&head[..start])
        }
        context => context,
    };
    let mut found = match context {
        Context::Import { path, using } => import_candidates(db, workspace, file, &path, using),
        Context::UsingNames { path } => module_at_path(db, workspace, file, &path)
            .map(|module| exported_names(db, workspace, module, true))
            .unwrap_or_default(),
        _ if head.ends_with("::") => {
            let qualifier = &head[..head.len() - 2];
            let start = qualifier
                .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_' || c == ':')
                .len();
            let qualifier = qualifier[start..].trim_start_matches("::");
            let mut found = module_members(db, workspace, file, qualifier);
            let type_kinds = |c: &Completion| {
                matches!(
                    c.kind,
                    CompletionKind::Symbol(SymbolKind::Item(
                        ItemKind::Struct | ItemKind::Enum | ItemKind::Typedef
                    ))
                )
            };
            if matches!(
                context,
                Context::Parameter | Context::Types | Context::TopLevel { .. }
            ) {
                // Where a type stands: `m::T`.
                found.retain(type_kinds);
            } else if context == Context::Annotation {
                found.retain(|c| {
                    c.kind == CompletionKind::Symbol(SymbolKind::Item(ItemKind::Annotation))
                });
            } else {
                found.retain(|c| {
                    c.kind != CompletionKind::Symbol(SymbolKind::Item(ItemKind::Annotation))
                });
            }
            found
        }
        _ if head.ends_with('.')
            && !head.ends_with("..")
            && head.len() > 1
            && !is_number_end(&head[..head.len() - 1]) =>
        {
            match type_at(db, workspace, file, head.len() - 2) {
                Some(ty) => members(db, workspace, &ty),
                None => Vec::new(),
            }
        }
        Context::Annotation => {
            let mut found: Vec<Completion> = scope_candidates(db, workspace, file, offset)
                .into_iter()
                .filter(|c| {
                    c.kind == CompletionKind::Symbol(SymbolKind::Item(ItemKind::Annotation))
                })
                .collect();
            found.extend(qualified_annotations(db, workspace, file));
            found
        }
        Context::TopLevel { after_export } => {
            let mut found: Vec<Completion> = if after_export {
                Vec::new()
            } else {
                SNIPPETS
                    .iter()
                    .map(|(label, detail, body)| {
                        let mut snippet = Completion::new(*label, CompletionKind::Snippet)
                            .with_detail(Some(detail.to_string()));
                        snippet.insert_text = Some(body.to_string());
                        snippet
                    })
                    .collect()
            };
            let words: &[&str] = if after_export {
                &TOP_LEVEL_KEYWORDS[1..]
            } else {
                &TOP_LEVEL_KEYWORDS
            };
            found.extend(keywords(words));
            found.extend(type_names(db, workspace, file, offset));
            found.extend(keywords(&TYPES));
            found
        }
        Context::Statement { in_switch } => {
            let mut found = if in_switch {
                keywords(&["case", "default"])
            } else {
                Vec::new()
            };
            found.extend(keywords(&STATEMENT_KEYWORDS));
            if after_if_without_else(db, file, head, scan.segment_start()) {
                found.insert(0, Completion::new("else", CompletionKind::Keyword));
            }
            found.extend(values(db, workspace, file, offset));
            found.extend(keywords(&TYPES));
            found
        }
        Context::Parameter => {
            let mut found = keywords(&["uniform", "varying"]);
            found.extend(type_names(db, workspace, file, offset));
            found.extend(keywords(&TYPES));
            found
        }
        Context::Types => {
            let mut found = type_names(db, workspace, file, offset);
            found.extend(keywords(&TYPES));
            found
        }
        Context::UsingImport => keywords(&["import"]),
        Context::Expression { in_material, call } => {
            let mut found = Vec::new();
            if let Some(mut call) = call
                && call.current_is_bare
            {
                call.resolve(db, workspace, file);
                found.extend(call.named_arguments());
            }
            found.extend(values(db, workspace, file, offset));
            found.extend(keywords(&["true", "false"]));
            if in_material {
                found.extend(keywords(&["let"]));
            }
            found.extend(keywords(&TYPES));
            found
        }
        Context::Nothing => Vec::new(),
    };
    if let Some(expected) = expected_type(db, workspace, file, head, &scan) {
        for candidate in &mut found {
            candidate.relevance = candidate_relevance(db, workspace, candidate, &expected);
        }
        // Named arguments stay first: they are no values.
        found.sort_by_key(|candidate| {
            (
                candidate.kind != CompletionKind::NamedArgument,
                std::cmp::Reverse(candidate.relevance),
            )
        });
    }
    found
}

/// Whether the statement before `start` is an `if` statement without an
/// `else` (11.3), so that `else` may come next.
fn after_if_without_else(db: &dyn Db, file: SourceFile, head: &str, start: usize) -> bool {
    let end = head[..start].trim_end().len();
    if end == 0 {
        return false;
    }
    let root = crate::syntax::parse_file(db, file).tree.root_node();
    let Some(node) = root.descendant_for_byte_range(end - 1, end) else {
        return false;
    };
    std::iter::successors(Some(node), |n| n.parent())
        .take_while(|n| n.end_byte() == end)
        .any(|n| {
            n.kind() == kind::IF_STATEMENT && n.child_by_field_name(field::ALTERNATIVE).is_none()
        })
}

/// Whether the text ends with a number literal (`1.` starts a float, not
/// a member selection), rather than a name such as `v2`.
fn is_number_end(text: &str) -> bool {
    let token = &text[text
        .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_')
        .len()..];
    token.starts_with(|c: char| c.is_ascii_digit())
}

/// The module-level keywords (5.6) that start a declaration, `export`
/// first (the context after `export` offers the rest).
const TOP_LEVEL_KEYWORDS: [&str; 9] = [
    "export",
    "import",
    "using",
    "material",
    "struct",
    "enum",
    "typedef",
    "annotation",
    "const",
];

/// The keywords that start a statement (section 11).
const STATEMENT_KEYWORDS: [&str; 8] = [
    "if", "for", "while", "do", "switch", "return", "break", "continue",
];

/// The built-in type names of MDL 1.4 (5.5, 6).
const TYPES: [&str; 34] = [
    "bool",
    "bool2",
    "bool3",
    "bool4",
    "int",
    "int2",
    "int3",
    "int4",
    "float",
    "float2",
    "float3",
    "float4",
    "double",
    "double2",
    "double3",
    "double4",
    "float2x2",
    "float3x3",
    "float4x4",
    "color",
    "string",
    "texture_2d",
    "texture_3d",
    "texture_cube",
    "texture_ptex",
    "light_profile",
    "bsdf_measurement",
    "bsdf",
    "edf",
    "vdf",
    "material",
    "material_surface",
    "material_volume",
    "material_geometry",
];

fn keywords(words: &[&str]) -> Vec<Completion> {
    words
        .iter()
        .map(|word| Completion::new(*word, CompletionKind::Keyword))
        .collect()
}

/// What the text before the cursor has open: braces, parentheses,
/// brackets and annotation blocks, and where the current statement or
/// argument of each level starts. Comments and strings are skipped.
struct Scan {
    /// The open groups, outermost first: the opener and its offset.
    open: Vec<(Open, usize)>,
    /// Where the current segment (statement, argument) starts, for the
    /// module level and then for each open group.
    starts: Vec<usize>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Open {
    Brace,
    /// `let {`: variable declarations.
    Let,
    Paren,
    Bracket,
    Annotation,
}

#[derive(Clone, Debug, PartialEq, Eq)]
enum Context {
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
    fn of(text: &str) -> Scan {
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

    fn push(&mut self, open: Open, at: usize, start: usize) {
        self.open.push((open, at));
        self.starts.push(start);
    }

    fn pop(&mut self, after: usize) {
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

    fn innermost(&self) -> Option<Open> {
        self.open.last().map(|(open, _)| *open)
    }

    fn segment_start(&self) -> usize {
        *self.starts.last().expect("a level")
    }

    /// The current segment of the innermost level, trimmed.
    fn segment<'a>(&self, text: &'a str) -> &'a str {
        text[*self.starts.last().expect("a level")..].trim()
    }

    /// The module-level declaration's text so far.
    fn declaration<'a>(&self, text: &'a str) -> &'a str {
        text[self.starts[0]..].trim()
    }

    fn context(&self, text: &str) -> Context {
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

/// The call whose argument list holds the cursor: the callee as written
/// and the arguments typed before the cursor's.
#[derive(Clone, Debug, PartialEq, Eq)]
struct CallContext {
    callee: std::ops::Range<usize>,
    /// The complete arguments before the cursor's: the name of a named
    /// argument, the range of a positional one.
    arguments: Vec<Argument>,
    /// The argument at the cursor is a bare (partial) word, where `name:`
    /// may start.
    current_is_bare: bool,
    /// `name:` of the argument at the cursor.
    current_name: Option<String>,
    /// Filled by [`CallContext::resolve`]: the overloads that still match.
    matching: Vec<Signature>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
enum Argument {
    Named(String),
    Positional(std::ops::Range<usize>),
}

impl CallContext {
    fn of(text: &str, scan: &Scan) -> Option<CallContext> {
        let (_, paren) = *scan.open.last()?;
        let name_end = text[..paren].trim_end().len();
        let name_start = text[..name_end]
            .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_' || c == ':')
            .len();
        if name_start == name_end {
            return None;
        }
        // The arguments before the cursor's, split at top-level commas.
        let mut arguments = Vec::new();
        let mut depth = 0usize;
        let mut start = paren + 1;
        let bytes = text.as_bytes();
        let mut i = paren + 1;
        let mut segments = Vec::new();
        while i < bytes.len() {
            match bytes[i] {
                b'(' | b'[' | b'{' => depth += 1,
                b')' | b']' | b'}' => depth = depth.saturating_sub(1),
                b'"' => {
                    i += 1;
                    while i < bytes.len() && bytes[i] != b'"' {
                        i += if bytes[i] == b'\\' { 2 } else { 1 };
                    }
                }
                b',' if depth == 0 => {
                    segments.push(start..i);
                    start = i + 1;
                }
                _ => {}
            }
            i += 1;
        }
        let named = |range: &std::ops::Range<usize>| -> Option<String> {
            let argument = text[range.clone()].trim_start();
            let name_length = argument
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(argument.len());
            let rest = argument[name_length..].trim_start();
            (name_length > 0 && rest.starts_with(':') && !rest.starts_with("::"))
                .then(|| argument[..name_length].to_string())
        };
        for range in segments {
            arguments.push(match named(&range) {
                Some(name) => Argument::Named(name),
                None => {
                    let argument = &text[range.clone()];
                    let lead = argument.len() - argument.trim_start().len();
                    let trail = argument.len() - argument.trim_end().len();
                    Argument::Positional(range.start + lead..range.end - trail)
                }
            });
        }
        let current = text[start..].trim();
        Some(CallContext {
            callee: name_start..name_end,
            arguments,
            current_is_bare: current.is_empty(),
            current_name: named(&(start..text.len())),
            matching: Vec::new(),
        })
    }

    /// Keeps the overloads of the callee that accept the arguments typed so
    /// far (section 12.4): no more positional arguments than parameters,
    /// each converting to its parameter's type, and named arguments that
    /// the overload has.
    fn resolve(&mut self, db: &dyn Db, workspace: Workspace, file: SourceFile) {
        let overloads = callee_overloads(db, workspace, file, &self.callee);
        let types = file_types(db, workspace, file);
        let text = file.text(db);
        let argument_types: Vec<Option<Type>> = self
            .arguments
            .iter()
            .map(|argument| match argument {
                Argument::Named(_) => None,
                Argument::Positional(range) => Some(
                    types
                        .type_of(range)
                        .cloned()
                        .or_else(|| literal_type(&text[range.clone()]))
                        .unwrap_or(Type::Unknown),
                ),
            })
            .collect();
        self.matching = overloads
            .into_iter()
            .filter(|signature| {
                let mut position = 0;
                for (argument, ty) in self.arguments.iter().zip(&argument_types) {
                    match (argument, ty) {
                        (Argument::Named(name), _) => {
                            if !signature.parameters.iter().any(|p| p.name == *name) {
                                return false;
                            }
                        }
                        (Argument::Positional(_), Some(ty)) => {
                            let Some(parameter) = signature.parameters.get(position) else {
                                return false;
                            };
                            if !ty.converts_to(&parameter.ty) {
                                return false;
                            }
                            position += 1;
                        }
                        (Argument::Positional(_), None) => {}
                    }
                }
                self.current_name.is_none()
                    || signature
                        .parameters
                        .iter()
                        .any(|p| Some(&p.name) == self.current_name.as_ref())
            })
            .collect();
    }

    fn positional_count(&self) -> usize {
        self.arguments
            .iter()
            .filter(|argument| matches!(argument, Argument::Positional(_)))
            .count()
    }

    /// `name:` for each parameter of the matching overloads that no
    /// argument sets yet, in the overloads' order.
    fn named_arguments(&self) -> Vec<Completion> {
        let positional = self.positional_count();
        let mut found: Vec<Completion> = Vec::new();
        for signature in &self.matching {
            for parameter in signature.parameters.iter().skip(positional) {
                let label = format!("{}:", parameter.name);
                if self.arguments.iter().any(
                    |argument| matches!(argument, Argument::Named(name) if *name == parameter.name),
                ) || found.iter().any(|c| c.label == label)
                {
                    continue;
                }
                found.push(Completion::new(label, CompletionKind::NamedArgument));
            }
        }
        found
    }

    /// The type of the parameter the argument at the cursor binds, where
    /// the matching overloads agree on it.
    fn expected(&self) -> Option<Type> {
        // A positional argument after a named one binds nothing (12.4).
        if self.current_name.is_none()
            && self
                .arguments
                .iter()
                .any(|argument| matches!(argument, Argument::Named(_)))
        {
            return None;
        }
        let mut types = self.matching.iter().filter_map(|signature| {
            match &self.current_name {
                Some(name) => signature.parameters.iter().find(|p| p.name == *name),
                None => signature.parameters.get(self.positional_count()),
            }
            .map(|parameter| parameter.ty.clone())
        });
        let first = types.next()?;
        types.all(|ty| ty == first).then_some(first)
    }
}

/// The type of a literal argument, where the tree of the half-typed call
/// has none.
fn literal_type(text: &str) -> Option<Type> {
    let text = text.trim();
    match text {
        "true" | "false" => return Some(Type::BOOL),
        _ => {}
    }
    if text.starts_with('"') {
        return Some(Type::String);
    }
    let number = text.trim_end_matches(['f', 'F', 'd', 'D']);
    if !number.is_empty()
        && number.bytes().all(|b| b.is_ascii_digit())
        && number.len() == text.len()
    {
        return Some(Type::INT);
    }
    if number.parse::<f64>().is_ok()
        && number
            .bytes()
            .next()
            .is_some_and(|b| b.is_ascii_digit() || b == b'.')
    {
        return Some(if text.ends_with(['d', 'D']) {
            Type::DOUBLE
        } else {
            Type::FLOAT
        });
    }
    None
}

/// The signatures a call of the name at `range` may resolve to: the
/// overloads of a function or annotation, a variant, or the constructors
/// of a type.
fn callee_overloads(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    range: &std::ops::Range<usize>,
) -> Vec<Signature> {
    let text = file.text(db);
    if let Some(ty) = Type::builtin(&text[range.clone()]) {
        return constructors(db, workspace, &ty).unwrap_or_default();
    }
    let name = &text[range.clone()];
    let simple = name.rsplit("::").next().unwrap_or(name);
    let resolved = file_names(db, workspace, file)
        .references
        .iter()
        .find(|reference| reference.range.end == range.end && reference.range.start >= range.start)
        .and_then(|reference| reference.resolution.as_ref().ok())
        .and_then(|definition| match definition {
            Definition::Item { file, index } => Some(ItemRef {
                file: *file,
                index: *index,
            }),
            _ => None,
        })
        .or_else(|| {
            // The half-typed call may not have parsed: the name among the
            // module's declarations and the unqualified imports, or what
            // the module of its qualifier exports.
            match name.trim_start_matches("::").rsplit_once("::") {
                Some((qualifier, _)) => module_members(db, workspace, file, qualifier)
                    .into_iter()
                    .find(|candidate| candidate.label == simple)
                    .and_then(|candidate| candidate.item),
                None => scope_items(db, workspace, file, range.start)
                    .into_iter()
                    .find(|(entry, _)| entry == simple)
                    .map(|(_, item)| item),
            }
        });
    let Some(item) = resolved else {
        return Vec::new();
    };
    let items = module_items(db, item.file);
    let Some(declaration) = items.items.get(item.index) else {
        return Vec::new();
    };
    match declaration.kind {
        ItemKind::Function | ItemKind::Annotation => items
            .indexed_named(&declaration.name)
            .filter(|(_, other)| other.kind == declaration.kind)
            .filter_map(|(index, _)| {
                function_signature(
                    db,
                    workspace,
                    ItemRef {
                        file: item.file,
                        index,
                    },
                )
            })
            .collect(),
        ItemKind::Variant => function_signature(db, workspace, item)
            .into_iter()
            .collect(),
        ItemKind::Struct | ItemKind::Typedef => {
            constructors(db, workspace, &item_type(db, workspace, item)).unwrap_or_default()
        }
        _ => Vec::new(),
    }
}

/// The type the cursor's position expects, where it is known.
fn expected_type(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    head: &str,
    scan: &Scan,
) -> Option<Type> {
    let offset = head.len();
    // What stands before a qualified name or a member selection typed so
    // far (`return m::`, `x = p.`).
    let segment = match scan.segment(head) {
        segment if segment.ends_with("::") || segment.ends_with('.') => segment
            .trim_end_matches(|c: char| {
                c.is_ascii_alphanumeric() || c == '_' || c == ':' || c == '.'
            })
            .trim_end(),
        segment => segment,
    };
    if scan.innermost() == Some(Open::Paren)
        && let Some(mut call) = CallContext::of(head, scan)
    {
        call.resolve(db, workspace, file);
        if let Some(ty) = call.expected() {
            return Some(ty);
        }
    }
    // `return |`: the enclosing function's result type.
    if segment == "return" {
        return declared_result(db, workspace, file, scan.declaration(head), offset);
    }
    let left = segment.strip_suffix('=').map(str::trim_end)?;
    if left.ends_with(['=', '!', '<', '>']) {
        return None;
    }
    let left = left
        .trim_end_matches(['+', '-', '*', '/', '%', '&', '|', '^'])
        .trim_end();
    let words: Vec<&str> = left
        .split_whitespace()
        .filter(|word| !matches!(*word, "const" | "uniform" | "varying" | "export"))
        .collect();
    match words.as_slice() {
        // `T name = |` (a variable, constant or parameter default).
        [ty, _name] => named_type(db, workspace, file, ty, offset),
        // `name = |`: an assignment to a local, or a function's `= body`.
        [name] => {
            if scan.open.is_empty() && scan.declaration(head).contains('(') {
                return declared_result(db, workspace, file, scan.declaration(head), offset);
            }
            local_type(db, workspace, file, name, offset)
        }
        _ if scan.open.is_empty() && left.ends_with(')') => {
            declared_result(db, workspace, file, scan.declaration(head), offset)
        }
        _ => None,
    }
}

/// The result type of the function whose header `declaration` begins.
fn declared_result(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    declaration: &str,
    offset: usize,
) -> Option<Type> {
    let header = &declaration[..declaration.find('(')?];
    let words: Vec<&str> = header
        .split_whitespace()
        .filter(|word| !matches!(*word, "export" | "declarative" | "uniform" | "varying"))
        .collect();
    match words.as_slice() {
        [ty, _name] => named_type(db, workspace, file, ty, offset),
        _ => None,
    }
}

/// The type a type name written at `offset` denotes: a built-in type, or
/// a struct, enum or typedef in scope.
fn named_type(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    name: &str,
    offset: usize,
) -> Option<Type> {
    if let Some(ty) = Type::builtin(name) {
        return Some(ty);
    }
    let is_type = |item: &ItemRef| {
        matches!(
            module_items(db, item.file).items[item.index].kind,
            ItemKind::Struct | ItemKind::Enum | ItemKind::Typedef
        )
    };
    let item = match name.trim_start_matches("::").rsplit_once("::") {
        // `m::T`: a type that the module imported with that qualifier
        // exports.
        Some((qualifier, simple)) => module_members(db, workspace, file, qualifier)
            .into_iter()
            .filter(|candidate| candidate.label == simple)
            .find_map(|candidate| candidate.item.filter(is_type))?,
        None => {
            scope_items(db, workspace, file, offset)
                .into_iter()
                .find(|(entry, item)| entry == name && is_type(item))?
                .1
        }
    };
    Some(item_type(db, workspace, item))
}

/// The declared type of the innermost local of that name visible at
/// `offset`.
fn local_type(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    name: &str,
    offset: usize,
) -> Option<Type> {
    let names = file_names(db, workspace, file);
    let local = names
        .locals
        .iter()
        .filter(|local| {
            local.name == name
                && local.scope.start <= offset
                && offset <= local.scope.end
                && local.name_range.end <= offset
        })
        .min_by_key(|local| local.scope.len())?;
    file_types(db, workspace, file)
        .declared_types
        .iter()
        .find(|(range, _)| *range == local.name_range)
        .map(|(_, ty)| ty.clone())
}

/// The module-level declarations visible at `offset` by their simple
/// names: the module's own made so far and those imported unqualified.
fn scope_items(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Vec<(String, ItemRef)> {
    let mut found = Vec::new();
    for (index, item) in module_items(db, file).items.iter().enumerate() {
        if item_name_range(db, file, index).start < offset {
            found.push((item.name.clone(), ItemRef { file, index }));
        }
    }
    for import in module_imports(db, workspace, file) {
        if import.unqualified
            && let Ok(ModuleRef::File(target)) = import.target
        {
            for (name, declarations) in &module_exports(db, workspace, target).names {
                if crate::modules::import_brings(db, workspace, import, name) {
                    for declaration in declarations {
                        found.push((
                            name.clone(),
                            ItemRef {
                                file: declaration.origin,
                                index: declaration.item,
                            },
                        ));
                    }
                }
            }
        }
    }
    found
}

/// The types a candidate's value may have: a local's declared type, a
/// constant's or enum value's type, the results of a function's
/// overloads, the type a constructor (a type name) makes.
fn candidate_types(db: &dyn Db, workspace: Workspace, candidate: &Completion) -> Vec<Type> {
    match &candidate.kind {
        CompletionKind::Keyword => match candidate.label.as_str() {
            "true" | "false" => vec![Type::BOOL],
            word => Type::builtin(word).into_iter().collect(),
        },
        CompletionKind::Member => candidate.local_type.clone().into_iter().collect(),
        CompletionKind::Symbol(_) => {
            let Some(item) = candidate.item else {
                return candidate.local_type.clone().into_iter().collect();
            };
            let file = item.file;
            let items = module_items(db, file);
            let name = &items.items[item.index].name;
            items
                .indexed_named(name)
                .filter_map(|(index, item)| {
                    let reference = ItemRef { file, index };
                    Some(match item.kind {
                        ItemKind::Function | ItemKind::Variant => {
                            function_signature(db, workspace, reference)?.result
                        }
                        ItemKind::Constant => constant_type(db, workspace, reference),
                        ItemKind::EnumValue => Type::Enum(ItemRef {
                            file,
                            index: item.parent?,
                        }),
                        ItemKind::Struct | ItemKind::Typedef => item_type(db, workspace, reference),
                        _ => return None,
                    })
                })
                .collect()
        }
        _ => Vec::new(),
    }
}

fn candidate_relevance(
    db: &dyn Db,
    workspace: Workspace,
    candidate: &Completion,
    expected: &Type,
) -> u8 {
    if !expected.is_known() {
        return 0;
    }
    candidate_types(db, workspace, candidate)
        .iter()
        .filter(|ty| ty.is_known())
        .map(|ty| {
            if ty == expected {
                2
            } else if ty.converts_to(expected) {
                1
            } else {
                0
            }
        })
        .max()
        .unwrap_or(0)
}

/// The file of the module of that qualified name (`::a::m`).
fn module_file(db: &dyn Db, workspace: Workspace, module: &str) -> Option<SourceFile> {
    crate::modules::file_locations(db, workspace)
        .iter()
        .filter(|(_, location)| location.module_name() == module)
        .min_by_key(|(_, location)| location.root)
        .map(|(file, _)| *file)
}

/// How a completion item names a module-level declaration.
fn declaration_of(
    db: &dyn Db,
    workspace: Workspace,
    item: ItemRef,
) -> Option<CompletionDeclaration> {
    let location = file_location(db, workspace, item.file)?;
    let items = module_items(db, item.file);
    let declaration = items.items.get(item.index)?;
    let overload = items
        .indexed_named(&declaration.name)
        .position(|(index, _)| index == item.index)?;
    Some(CompletionDeclaration {
        module: location.module_name(),
        name: declaration.name.clone(),
        overload,
    })
}

/// The detail and documentation of a declaration that a completion item
/// carries: its signature or type, and what its display name and
/// description annotations say (section 18), as markdown.
pub fn resolve(
    db: &dyn Db,
    workspace: Workspace,
    declaration: &CompletionDeclaration,
) -> Option<CompletionDetails> {
    let file = module_file(db, workspace, &declaration.module)?;
    let items = module_items(db, file);
    let (index, _) = items
        .indexed_named(&declaration.name)
        .nth(declaration.overload)?;
    let symbol = super::describe(
        db,
        workspace,
        file,
        &declaration.name,
        item_name_range(db, file, index),
        &Definition::Item { file, index },
    );
    let overloads = items
        .indexed_named(&declaration.name)
        .filter(|(_, item)| item.kind == ItemKind::Function)
        .count();
    let detail = symbol.detail.map(|detail| {
        if overloads > 1 {
            format!("{detail} (+{} overloads)", overloads - 1)
        } else {
            detail
        }
    });
    let notes = super::hover_notes::item_notes(db, workspace, ItemRef { file, index });
    Some(CompletionDetails {
        detail,
        documentation: (!notes.is_empty()).then(|| notes.join("\n\n")),
    })
}

/// A declaration as a completion candidate.
fn item_candidate(
    db: &dyn Db,
    workspace: Workspace,
    label: &str,
    item: ItemRef,
    overloads: usize,
) -> Completion {
    let kind = module_items(db, item.file).items[item.index].kind;
    let mut candidate = Completion::new(label, CompletionKind::Symbol(SymbolKind::Item(kind)))
        .with_detail(Some(if overloads > 1 && kind == ItemKind::Function {
            format!("{} ({overloads} overloads)", kind.describe())
        } else {
            kind.describe().to_string()
        }));
    candidate.declaration = declaration_of(db, workspace, item);
    candidate.item = Some(item);
    candidate
}

/// The names in scope at `offset` that a value may be: locals (innermost
/// first), the module's declarations so far, the names imported
/// unqualified, and the import qualifiers; annotations aside.
///
/// A function without other overloads is left out of its own body and
/// defaults: function calls must not be recursive (section 12).
fn values(db: &dyn Db, workspace: Workspace, file: SourceFile, offset: usize) -> Vec<Completion> {
    let items = module_items(db, file);
    let enclosing = (0..items.items.len()).find(|&index| {
        matches!(
            items.items[index].kind,
            ItemKind::Function | ItemKind::Variant
        ) && crate::hir::item_range(db, file, index).contains(&offset)
    });
    scope_candidates(db, workspace, file, offset)
        .into_iter()
        .filter(|c| c.kind != CompletionKind::Symbol(SymbolKind::Item(ItemKind::Annotation)))
        .filter(|c| {
            let Some(enclosing) = enclosing else {
                return true;
            };
            let name = &items.items[enclosing].name;
            c.item
                .is_none_or(|item| item.file != file || item.index != enclosing)
                || items.indexed_named(name).count() > 1
        })
        .collect()
}

/// The type names in scope at `offset`: structs, enums and typedefs, and
/// the import qualifiers (for `m::T`).
fn type_names(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Vec<Completion> {
    scope_candidates(db, workspace, file, offset)
        .into_iter()
        .filter(|c| {
            matches!(
                c.kind,
                CompletionKind::Symbol(SymbolKind::Item(
                    ItemKind::Struct | ItemKind::Enum | ItemKind::Typedef
                )) | CompletionKind::Symbol(SymbolKind::External)
            )
        })
        .collect()
}

/// Everything [`super::scope_at`] sees, as candidates with their
/// declarations and the locals' types.
fn scope_candidates(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Vec<Completion> {
    let names = file_names(db, workspace, file);
    let types = file_types(db, workspace, file);
    let items = scope_items(db, workspace, file, offset);
    let mut found: Vec<Completion> = Vec::new();
    for entry in super::scope_at(db, workspace, file, offset) {
        let mut candidate = Completion::new(
            entry.name.clone(),
            CompletionKind::Symbol(entry.kind.clone()),
        );
        match &entry.kind {
            SymbolKind::Local(_) => {
                let local = names
                    .locals
                    .iter()
                    .filter(|local| {
                        local.name == entry.name
                            && local.scope.start <= offset
                            && offset <= local.scope.end
                            && local.name_range.end <= offset
                    })
                    .min_by_key(|local| local.scope.len());
                candidate.local_type = local.and_then(|local| {
                    types
                        .declared_types
                        .iter()
                        .find(|(range, _)| *range == local.name_range)
                        .map(|(_, ty)| ty.clone())
                });
                candidate.detail = candidate
                    .local_type
                    .as_ref()
                    .map(|ty| describe_type(db, ty));
            }
            SymbolKind::Item(_) => {
                let overloads: Vec<ItemRef> = items
                    .iter()
                    .filter(|(name, _)| *name == entry.name)
                    .map(|(_, item)| *item)
                    .collect();
                if let Some(first) = overloads.first() {
                    candidate = item_candidate(db, workspace, &entry.name, *first, overloads.len());
                }
            }
            SymbolKind::External => {
                candidate.detail = Some("module".to_string());
            }
        }
        found.push(candidate);
    }
    found
}

/// `m::name` for the annotations of the modules imported with a
/// qualifier (`import ::anno::*;` gives `anno::display_name`).
fn qualified_annotations(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<Completion> {
    let mut found: Vec<Completion> = Vec::new();
    for import in module_imports(db, workspace, file) {
        let qualifier = import.path.qualifier();
        if qualifier.is_empty() {
            continue;
        }
        for mut candidate in module_members(db, workspace, file, &qualifier) {
            if candidate.kind == CompletionKind::Symbol(SymbolKind::Item(ItemKind::Annotation)) {
                candidate.label = format!("{qualifier}::{}", candidate.label);
                if !found.iter().any(|c| c.label == candidate.label) {
                    found.push(candidate);
                }
            }
        }
    }
    found
}

/// What the module imported with that qualifier exports.
fn module_members(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    qualifier: &str,
) -> Vec<Completion> {
    let mut found: Vec<Completion> = Vec::new();
    for import in module_imports(db, workspace, file)
        .iter()
        .filter(|import| import.path.qualifier().trim_start_matches("::") == qualifier)
    {
        let Ok(ModuleRef::File(target)) = import.target else {
            continue;
        };
        for (name, declarations) in &module_exports(db, workspace, target).names {
            if !crate::modules::import_brings(db, workspace, import, name) {
                continue;
            }
            let Some(first) = declarations.first() else {
                continue;
            };
            if found.iter().any(|c: &Completion| c.label == *name) {
                continue;
            }
            found.push(item_candidate(
                db,
                workspace,
                name,
                ItemRef {
                    file: first.origin,
                    index: first.item,
                },
                declarations.len(),
            ));
        }
    }
    found
}

/// The names a module exports, and `*` where `wildcard`.
fn exported_names(
    db: &dyn Db,
    workspace: Workspace,
    module: SourceFile,
    wildcard: bool,
) -> Vec<Completion> {
    let mut found: Vec<Completion> = module_exports(db, workspace, module)
        .names
        .iter()
        .filter_map(|(name, declarations)| {
            let first = declarations.first()?;
            Some(item_candidate(
                db,
                workspace,
                name,
                ItemRef {
                    file: first.origin,
                    index: first.item,
                },
                declarations.len(),
            ))
        })
        .collect();
    if wildcard {
        found.push(
            Completion::new("*", CompletionKind::Keyword)
                .with_detail(Some("every exported name".to_string())),
        );
    }
    found
}

/// The directories an import path typed so far (`::a::`, `a::`, `.::`,
/// `..::a::`) stands for, as canonical directory paths with a trailing
/// slash, in the order file resolution tries them (section 2.2), or
/// `None` where the text is no path prefix.
fn path_directories(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    path: &str,
) -> Option<Vec<String>> {
    let current = file_location(db, workspace, file)
        .map(|location| location.directory().to_string())
        .unwrap_or_else(|| "/".to_string());
    let (bases, rest) = if let Some(rest) = path.strip_prefix(".::") {
        (vec![current], rest)
    } else if path.starts_with("..::") {
        let mut rest = path;
        let mut directory = current;
        while let Some(after) = rest.strip_prefix("..::") {
            rest = after;
            let trimmed = directory.trim_end_matches('/');
            directory = trimmed[..=trimmed.rfind('/')?].to_string();
        }
        (vec![directory], rest)
    } else if let Some(rest) = path.strip_prefix("::") {
        (vec!["/".to_string()], rest)
    } else {
        // A weak relative path: beside the module, then from the roots.
        let mut bases = vec![current];
        if bases[0] != "/" {
            bases.push("/".to_string());
        }
        (bases, path)
    };
    if !rest.is_empty() && !rest.ends_with("::") {
        return None;
    }
    let segments: Vec<&str> = rest.split("::").filter(|s| !s.is_empty()).collect();
    Some(
        bases
            .into_iter()
            .map(|base| {
                let mut directory = base;
                for segment in &segments {
                    directory.push_str(segment);
                    directory.push('/');
                }
                directory
            })
            .collect(),
    )
}

/// In an import or using declaration: the packages and modules in the
/// package typed so far, and after a module (in an import declaration)
/// the names it exports and `*`.
fn import_candidates(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    path: &str,
    using: bool,
) -> Vec<Completion> {
    let Some(directories) = path_directories(db, workspace, file, path) else {
        return Vec::new();
    };
    let own = file_location(db, workspace, file).map(|location| location.canonical.clone());
    let mut found: Vec<Completion> = Vec::new();
    if !using
        && path.ends_with("::")
        && let Some(module) = module_at_path(db, workspace, file, &path[..path.len() - 2])
    {
        found.extend(exported_names(db, workspace, module, true));
    }
    let mut packages: Vec<String> = Vec::new();
    let mut modules: Vec<String> = Vec::new();
    for root in workspace.roots(db) {
        for canonical in root.files.keys() {
            for directory in &directories {
                let Some(rest) = canonical.strip_prefix(directory.as_str()) else {
                    continue;
                };
                if let Some((package, _)) = rest.split_once('/') {
                    if !packages.iter().any(|p| p == package) {
                        packages.push(package.to_string());
                    }
                } else if let Some(module) = rest.strip_suffix(".mdl")
                    && Some(canonical) != own.as_ref()
                    && !modules.iter().any(|m| m == module)
                {
                    modules.push(module.to_string());
                }
            }
        }
    }
    packages.sort();
    modules.sort();
    found.extend(packages.into_iter().map(|package| {
        Completion::new(package, CompletionKind::Package).with_detail(Some("package".to_string()))
    }));
    found.extend(modules.into_iter().map(|module| {
        Completion::new(module, CompletionKind::Module).with_detail(Some("module".to_string()))
    }));
    found
}

/// The module file a complete import path (`::a::m`, `m`, `..::m`) names.
fn module_at_path(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    path: &str,
) -> Option<SourceFile> {
    let split = path.rfind("::").map_or(0, |at| at + 2);
    let (package, module) = path.split_at(split);
    if module.is_empty() {
        return None;
    }
    let directories = path_directories(db, workspace, file, package)?;
    for directory in directories {
        let wanted = format!("{directory}{module}.mdl");
        for root in workspace.roots(db) {
            if let Some(found) = root.files.get(&wanted) {
                return Some(*found);
            }
        }
    }
    None
}

/// The members of a value of type `ty`.
fn members(db: &dyn Db, workspace: Workspace, ty: &Type) -> Vec<Completion> {
    let names: Vec<String> = match ty {
        Type::Struct(item) => struct_fields(db, workspace, *item)
            .iter()
            .map(|field| field.name.clone())
            .collect(),
        Type::Vector(_, n) => ["x", "y", "z", "w"][..usize::from(*n)]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        Type::Material => [
            "thin_walled",
            "surface",
            "backface",
            "ior",
            "volume",
            "geometry",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        Type::MaterialSurface => vec!["scattering".into(), "emission".into()],
        Type::MaterialEmission => vec!["emission".into(), "intensity".into(), "mode".into()],
        Type::MaterialVolume => vec![
            "scattering".into(),
            "absorption_coefficient".into(),
            "scattering_coefficient".into(),
        ],
        Type::MaterialGeometry => vec![
            "displacement".into(),
            "cutout_opacity".into(),
            "normal".into(),
        ],
        _ => Vec::new(),
    };
    names
        .into_iter()
        .map(|name| {
            let member = member_type(db, workspace, ty, &name);
            let detail = member.as_ref().map(|t| describe_type(db, t));
            let mut candidate = Completion::new(name, CompletionKind::Member).with_detail(detail);
            candidate.local_type = member;
            candidate
        })
        .collect()
}
