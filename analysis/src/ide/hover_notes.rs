//! What hover adds to a symbol from its annotations (section 18): the
//! display name, the description, ranges, deprecation, and for a
//! parameter its `enable_if` condition with the value for the defaults.

use crate::syntax::{NodeExt, field, kind};
use std::collections::HashMap;

use tree_sitter::Node;

use crate::db::Db;
use crate::hir::annotations::{AnnotationUse, annotation_uses, string_argument};
use crate::hir::enable_if::evaluate_item_conditions;
use crate::hir::{ItemKind, SyntaxContext, item_name_range, item_syntax, module_items};
use crate::input::{SourceFile, Workspace};
use crate::types::ItemRef;

use super::{SymbolKind, symbol_at};

pub fn hover_notes(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Vec<String> {
    let Some(symbol) = symbol_at(db, workspace, file, offset) else {
        return Vec::new();
    };
    let Some((declared_in, name_range)) = symbol.declaration else {
        return Vec::new();
    };
    match symbol.kind {
        SymbolKind::Item(_) => {
            let items = module_items(db, declared_in);
            let Some(index) = (0..items.items.len())
                .find(|&index| item_name_range(db, declared_in, index) == name_range)
            else {
                return Vec::new();
            };
            item_notes(
                db,
                workspace,
                ItemRef {
                    file: declared_in,
                    index,
                },
            )
        }
        SymbolKind::Local(crate::hir::resolve::LocalKind::Parameter) => {
            parameter_notes(db, workspace, declared_in, name_range)
        }
        _ => Vec::new(),
    }
}

/// What the standard annotations of a module-level function, variant,
/// struct or enum declaration say (hover and completion details).
pub fn item_notes(db: &dyn Db, workspace: Workspace, item: ItemRef) -> Vec<String> {
    let Some(declaration) = module_items(db, item.file).items.get(item.index) else {
        return Vec::new();
    };
    let node_kind = match declaration.kind {
        ItemKind::Function => kind::FUNCTION_DECLARATION,
        ItemKind::Variant => kind::FUNCTION_VARIANT,
        ItemKind::Struct => kind::STRUCT_DECLARATION,
        ItemKind::Enum => kind::ENUM_DECLARATION,
        _ => return Vec::new(),
    };
    let Some((context, node)) = item_syntax(db, workspace, item, node_kind) else {
        return Vec::new();
    };
    notes(db, workspace, context, node.field(field::ANNOTATIONS))
}

fn parameter_notes(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    name_range: std::ops::Range<usize>,
) -> Vec<String> {
    let context = SyntaxContext::of_file(db, workspace, file);
    let root = crate::syntax::parse_file(db, file).tree.root_node();
    let Some(name) = root.descendant_for_byte_range(name_range.start, name_range.end) else {
        return Vec::new();
    };
    let Some(parameter) = name.parent().filter(|p| p.node_kind() == kind::PARAMETER) else {
        return Vec::new();
    };
    let mut found = notes(db, workspace, context, parameter.field(field::ANNOTATIONS));
    // The enable_if value: of the function the parameter belongs to.
    let function = crate::syntax::ancestors(root, parameter)
        .into_iter()
        .rev()
        .find(|n| n.node_kind() == kind::FUNCTION_DECLARATION);
    if let Some(function) = function
        && let Some(function_name) = function.field(field::NAME)
    {
        let items = module_items(db, file);
        let index = (0..items.items.len())
            .find(|&index| item_name_range(db, file, index) == function_name.byte_range());
        if let Some(index) = index {
            let parameter_name = &context.text[name.byte_range()];
            for condition in
                evaluate_item_conditions(db, workspace, ItemRef { file, index }, &HashMap::new())
                    .into_iter()
                    .filter(|condition| condition.parameter == parameter_name)
            {
                found.push(format!(
                    "enabled if `{}`: {} for the defaults",
                    condition.condition,
                    condition.value.as_str()
                ));
            }
        }
    }
    found
}

fn notes(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    block: Option<Node>,
) -> Vec<String> {
    let Some(block) = block else {
        return Vec::new();
    };
    annotation_uses(db, workspace, context, block)
        .iter()
        .filter(|annotation| annotation.standard)
        .filter_map(note)
        .collect()
}

fn note(annotation: &AnnotationUse) -> Option<String> {
    let value = |parameter: &str| {
        annotation
            .argument(parameter)
            .and_then(|argument| argument.value.as_ref())
            .map(|value| value.to_string())
    };
    Some(match annotation.name.as_str() {
        "display_name" => format!("**{}**", string_argument(annotation, "name")?),
        "description" => string_argument(annotation, "description")?.to_string(),
        "hard_range" => format!("range {} to {}", value("min")?, value("max")?),
        "soft_range" => format!("suggested range {} to {}", value("min")?, value("max")?),
        "deprecated" => match string_argument(annotation, "description") {
            Some(why) if !why.is_empty() => format!("deprecated: {why}"),
            _ => "deprecated".to_string(),
        },
        "in_group" => format!("group: {}", string_argument(annotation, "group")?),
        _ => return None,
    })
}
