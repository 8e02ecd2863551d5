//! Answers about a position in a file, for the language server: the symbol
//! under the cursor and where it is declared, the type there, and the
//! names in scope there.

use crate::syntax::{NodeExt, field, kind};
pub mod arguments;
pub mod colors;
pub mod completion;
pub mod hover_notes;
pub mod inlay_hints;
pub mod inspect;
pub mod outline;
pub mod parameter_edit;
pub mod references;
pub mod semantic;
pub mod signature_help;
pub mod spec_sections;
pub mod structure;

use std::ops::Range;

pub use crate::hir::scope::{ScopeEntry, scope_at};
pub use crate::symbol_kinds::{ItemKind, LocalKind, SymbolKind};

use crate::db::Db;
use crate::hir::infer::file_types;
use crate::hir::resolve::{Definition, file_names};
use crate::hir::signatures::{constant_type, describe_type, function_signature, item_type};
use crate::hir::{item_name_range, module_items};
use crate::input::{SourceFile, Workspace};
use crate::types::{ItemRef, Type};

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SymbolInfo {
    pub name: String,
    /// The name under the cursor.
    pub range: Range<usize>,
    pub kind: SymbolKind,
    /// Where the symbol is declared.
    pub declaration: Option<(SourceFile, Range<usize>)>,
    /// Its type, or a function's signature, as MDL writes it.
    pub detail: Option<String>,
    /// A constant's or enum value's value, as MDL writes it (section 6.5).
    pub value: Option<String>,
    /// A function's or material's declaration as its source writes it,
    /// without the body and the annotations: return type, name and the
    /// parameters with their defaults.
    pub declaration_text: Option<String>,
}

/// The symbol at `offset`: a use of a name, or a declaration's name.
pub fn symbol_at(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Option<SymbolInfo> {
    let names = file_names(db, workspace, file);
    let contains = |range: &Range<usize>| range.start <= offset && offset <= range.end;
    if let Some(reference) = names
        .references
        .iter()
        .filter(|r| contains(&r.range))
        .min_by_key(|r| r.range.len())
    {
        let resolution = reference.resolution.as_ref().ok()?;
        // A call names the overload that section 12.4 chose, which need
        // not be the first declaration the name resolves to.
        let called = file_types(db, workspace, file)
            .calls
            .iter()
            .find(|call| call.range == reference.range)
            .map(|call| Definition::Item {
                file: call.callee.file,
                index: call.callee.index,
            });
        let resolution = called.as_ref().unwrap_or(resolution);
        return Some(describe(
            db,
            workspace,
            file,
            &reference.name,
            reference.range.clone(),
            resolution,
        ));
    }
    if let Some(local) = names
        .locals
        .iter()
        .find(|local| contains(&local.name_range))
    {
        let definition = Definition::Local {
            name_range: local.name_range.clone(),
            kind: local.kind,
        };
        return Some(describe(
            db,
            workspace,
            file,
            &local.name,
            local.name_range.clone(),
            &definition,
        ));
    }
    let items = module_items(db, file);
    let (index, item, name_range) = items
        .items
        .iter()
        .enumerate()
        .map(|(index, item)| (index, item, item_name_range(db, file, index)))
        .find(|(_, _, name_range)| contains(name_range))?;
    let definition = Definition::Item { file, index };
    Some(describe(
        db,
        workspace,
        file,
        &item.name,
        name_range,
        &definition,
    ))
}

fn describe(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    name: &str,
    range: Range<usize>,
    definition: &Definition,
) -> SymbolInfo {
    match definition {
        Definition::Local { name_range, kind } => {
            let detail = file_types(db, workspace, file)
                .declared_types
                .iter()
                .find(|(declared, _)| declared == name_range)
                .map(|(_, ty)| describe_type(db, ty));
            SymbolInfo {
                name: name.to_string(),
                range,
                kind: SymbolKind::Local(*kind),
                declaration: Some((file, name_range.clone())),
                detail,
                value: None,
                declaration_text: None,
            }
        }
        Definition::Item {
            file: origin,
            index,
        } => {
            let item = &module_items(db, *origin).items[*index];
            let reference = ItemRef {
                file: *origin,
                index: *index,
            };
            let simple_name = item.name.clone();
            let detail = match item.kind {
                ItemKind::Function => {
                    function_signature(db, workspace, reference).map(|signature| {
                        format!(
                            "{} {}",
                            describe_type(db, &signature.result),
                            signature.describe(db, &simple_name)
                        )
                    })
                }
                ItemKind::Constant => {
                    Some(describe_type(db, &constant_type(db, workspace, reference)))
                }
                ItemKind::EnumValue => item
                    .parent
                    .map(|parent| module_items(db, *origin).items[parent].name.clone()),
                ItemKind::Struct | ItemKind::Enum | ItemKind::Typedef => {
                    Some(describe_type(db, &item_type(db, workspace, reference)))
                }
                _ => None,
            };
            SymbolInfo {
                name: name.to_string(),
                range,
                kind: SymbolKind::Item(item.kind),
                declaration: Some((*origin, item_name_range(db, *origin, *index))),
                detail,
                value: matches!(item.kind, ItemKind::Constant | ItemKind::EnumValue)
                    .then(|| crate::hir::const_eval::item_value(db, workspace, *origin, *index))
                    .flatten()
                    .map(|value| value.to_string()),
                declaration_text: matches!(
                    item.kind,
                    ItemKind::Function | ItemKind::Variant | ItemKind::Struct | ItemKind::Enum
                )
                .then(|| declaration_text(db, workspace, *origin, *index))
                .flatten(),
            }
        }
        Definition::External => SymbolInfo {
            name: name.to_string(),
            range,
            kind: SymbolKind::External,
            declaration: None,
            detail: None,
            value: None,
            declaration_text: None,
        },
    }
}

/// The declaration of item `index` of `file` as written, with the
/// annotation blocks and comments left out and the common indentation
/// removed: of a function or variant its header (from the return type to
/// the parameter list and `uniform`/`varying`), of a struct or enum the
/// whole declaration.
fn declaration_text(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    index: usize,
) -> Option<String> {
    let item = ItemRef { file, index };
    let (context, node) = [
        "function_declaration",
        "function_variant",
        "struct_declaration",
        "enum_declaration",
    ]
    .into_iter()
    .find_map(|kind| crate::hir::item_syntax(db, workspace, item, kind))?;
    let text = context.text;
    let (start, end) = match node.node_kind() {
        kind::FUNCTION_DECLARATION => (
            node.field(field::RETURN_TYPE)?.start_byte(),
            node.field(field::FREQUENCY)
                .or_else(|| node.field(field::PARAMETERS))?
                .end_byte(),
        ),
        kind::FUNCTION_VARIANT => (
            node.field(field::RETURN_TYPE)?.start_byte(),
            node.field(field::NAME)?.end_byte(),
        ),
        _ => {
            let mut start = node.start_byte();
            let mut cursor = node.walk();
            if let Some(export) = node
                .children(&mut cursor)
                .find(|child| child.node_kind() == kind::EXPORT_KEYWORD)
            {
                start = export.end_byte();
            }
            (start, node.end_byte())
        }
    };
    let start = text.get(start..end)?.len() - text.get(start..end)?.trim_start().len() + start;
    let mut cuts = Vec::new();
    crate::syntax::preorder_from(node, |inner| {
        if inner.end_byte() <= start || inner.start_byte() >= end {
            return inner.start_byte() < end;
        }
        if inner.node_kind() == kind::ANNOTATION_BLOCK || inner.node_kind() == kind::COMMENT {
            cuts.push(inner.byte_range());
            return false;
        }
        true
    });
    let mut header = String::new();
    let mut at = start;
    for cut in cuts {
        header.push_str(text.get(at..cut.start)?);
        at = cut.end;
    }
    header.push_str(text.get(at..end)?);
    if node.node_kind() == kind::FUNCTION_VARIANT {
        header.push_str("(*)");
    }
    let lines: Vec<&str> = header
        .lines()
        .map(str::trim_end)
        .filter(|line| !line.trim().is_empty())
        .collect();
    let closes = |line: &str| line.trim_start().starts_with([')', '}']);
    let indent = lines
        .iter()
        .skip(1)
        .filter(|line| !closes(line))
        .map(|line| line.len() - line.trim_start().len())
        .min()
        .unwrap_or(0);
    let mut out = lines.first()?.to_string();
    for line in &lines[1..] {
        out.push('\n');
        let trimmed = line.trim_start();
        // Lines keep their indentation relative to the least indented
        // one; the parameters and fields stand one level in.
        if !closes(line) {
            let relative = (line.len() - trimmed.len()).saturating_sub(indent);
            out.push_str(&" ".repeat(4 + relative));
        }
        out.push_str(trimmed);
    }
    Some(out)
}

/// The type of the innermost expression at `offset`, or of the parameter
/// or variable declared there.
pub fn type_at(db: &dyn Db, workspace: Workspace, file: SourceFile, offset: usize) -> Option<Type> {
    let types = file_types(db, workspace, file);
    if let Some((_, ty)) = types
        .declared_types
        .iter()
        .find(|(range, _)| range.start <= offset && offset <= range.end)
    {
        return Some(ty.clone());
    }
    types.type_at(offset).cloned()
}

/// The declarations of the function whose name is at `name_range` in
/// `file` that have its parameter types: a function may be declared by a
/// prototype first and defined with its body later (section 12). Returns
/// the name ranges of the first declaration and of the one with the body.
pub fn function_declarations(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    name_range: Range<usize>,
) -> Option<(Range<usize>, Option<Range<usize>>)> {
    let items = &module_items(db, file).items;
    let index = (0..items.len()).find(|&index| {
        items[index].kind == ItemKind::Function && item_name_range(db, file, index) == name_range
    })?;
    let signature = function_signature(db, workspace, ItemRef { file, index })?;
    let has_body = |index: usize| {
        crate::hir::item_syntax(
            db,
            workspace,
            ItemRef { file, index },
            "function_declaration",
        )
        .is_some_and(|(_, node)| node.field(field::BODY).is_some())
    };
    let same: Vec<usize> = (0..items.len())
        .filter(|&other| {
            items[other].kind == ItemKind::Function
                && items[other].name == items[index].name
                && function_signature(db, workspace, ItemRef { file, index: other }).is_some_and(
                    |other| crate::hir::signatures::same_parameters(&other, &signature),
                )
        })
        .collect();
    let first = *same.first()?;
    let with_body = same.iter().copied().find(|&other| has_body(other));
    Some((
        item_name_range(db, file, first),
        with_body.map(|other| item_name_range(db, file, other)),
    ))
}

/// The declaration of the struct or enum type of what is at `offset` (a
/// name or an expression, or an array of such a type): its file and name
/// range.
pub fn type_definition(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Option<(SourceFile, Range<usize>)> {
    let item = match type_at(db, workspace, file, offset)? {
        Type::Struct(item) | Type::Enum(item) => item,
        Type::Array(element, _) => match *element {
            Type::Struct(item) | Type::Enum(item) => item,
            _ => return None,
        },
        _ => return None,
    };
    Some((item.file, item_name_range(db, item.file, item.index)))
}
