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

mod call_context;
mod expected_type;
mod modules;
mod scan;

use expected_type::{candidate_relevance, expected_type};
use modules::{exported_names, import_candidates, module_at_path, module_file, module_members};
use scan::{Context, Scan};

use crate::db::Db;
use crate::hir::infer::{file_types, member_type};
use crate::hir::resolve::{Definition, file_names};
use crate::hir::signatures::{describe_type, struct_fields};
use crate::hir::{ItemKind, item_name_range, module_items};
use crate::input::{SourceFile, Workspace};
use crate::modules::{ModuleRef, file_location, module_exports, module_imports};
use crate::syntax::{NodeExt, field, kind};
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
    crate::syntax::ancestors(root, node)
        .into_iter()
        .rev()
        .take_while(|n| n.end_byte() == end)
        .any(|n| n.node_kind() == kind::IF_STATEMENT && n.field(field::ALTERNATIVE).is_none())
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
