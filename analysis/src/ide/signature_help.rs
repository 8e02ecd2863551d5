//! Signature help: the overloads of the function called around the
//! cursor, the one the call resolves to (section 12.4), and the parameter
//! the cursor is at, named arguments included.

use crate::db::Db;
use crate::hir::infer::file_types;
use crate::hir::resolve::{Definition, file_names};
use crate::hir::signatures::{describe_type, function_signature};
use crate::hir::{ItemKind, module_items};
use crate::input::{SourceFile, Workspace};
use crate::syntax::parse_file;
use crate::syntax::{NodeExt, field, kind};
use crate::types::ItemRef;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SignatureHelp {
    /// Each overload: its label (`float f(float a, int b = ...)`) and the
    /// byte ranges of its parameters within the label.
    pub signatures: Vec<(String, Vec<std::ops::Range<usize>>)>,
    pub active_signature: usize,
    pub active_parameter: Option<usize>,
}

pub fn signature_help(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Option<SignatureHelp> {
    let text = file.text(db);
    let root = parse_file(db, file).tree.root_node();
    // The innermost call whose parentheses hold the cursor.
    let leaf = root.descendant_for_byte_range(offset, offset)?;
    let call = crate::syntax::ancestors(root, leaf)
        .into_iter()
        .rev()
        .find(|node| {
            node.node_kind() == kind::CALL_EXPRESSION
                && node.field(field::ARGUMENTS).is_some_and(|arguments| {
                    arguments.start_byte() < offset
                        && (offset < arguments.end_byte()
                            || arguments
                                .child(arguments.child_count().saturating_sub(1))
                                .is_some_and(|c| c.is_missing()))
                })
        })?;
    let function = call.field(field::FUNCTION)?;
    let arguments = call.field(field::ARGUMENTS)?;
    let Some(Ok(Definition::Item {
        file: origin,
        index,
    })) = file_names(db, workspace, file)
        .reference_at(&function.byte_range())
        .map(|reference| &reference.resolution)
    else {
        return None;
    };
    let items = module_items(db, *origin);
    let item = items.items.get(*index)?;
    let overloads: Vec<ItemRef> = match item.kind {
        ItemKind::Function | ItemKind::Annotation => items
            .indexed_named(&item.name)
            .filter(|(_, other)| other.kind == item.kind)
            .map(|(index, _)| ItemRef {
                file: *origin,
                index,
            })
            .collect(),
        ItemKind::Variant => vec![ItemRef {
            file: *origin,
            index: *index,
        }],
        _ => return None,
    };
    let name = item.name.clone();
    let signatures: Vec<_> = overloads
        .iter()
        .filter_map(|overload| Some((*overload, function_signature(db, workspace, *overload)?)))
        .collect();
    // The argument the cursor is in: commas before it, or its name.
    let mut cursor = arguments.walk();
    let mut position = 0;
    let mut named = None;
    for child in arguments.children(&mut cursor) {
        if child.start_byte() >= offset {
            break;
        }
        if child.node_kind() == "," {
            position += 1;
            named = None;
        } else if child.node_kind() == kind::NAMED_ARGUMENT && child.end_byte() >= offset {
            named = child
                .field(field::NAME)
                .map(|n| text[n.byte_range()].to_string());
        }
    }
    let resolved = file_types(db, workspace, file)
        .calls
        .iter()
        .find(|c| c.range == function.byte_range())
        .map(|c| c.callee);
    let active_signature = signatures
        .iter()
        .position(|(item, _)| Some(*item) == resolved)
        .or_else(|| {
            signatures
                .iter()
                .position(|(_, s)| s.parameters.len() > position)
        })
        .unwrap_or(0);
    let labels: Vec<(String, Vec<std::ops::Range<usize>>)> = signatures
        .iter()
        .map(|(_, signature)| {
            let mut label = format!("{} {name}(", describe_type(db, &signature.result));
            let mut ranges = Vec::new();
            for (i, parameter) in signature.parameters.iter().enumerate() {
                if i > 0 {
                    label.push_str(", ");
                }
                let start = label.len();
                label.push_str(&format!(
                    "{} {}",
                    describe_type(db, &parameter.ty),
                    parameter.name
                ));
                if parameter.has_default {
                    label.push_str(" = ...");
                }
                ranges.push(start..label.len());
            }
            label.push(')');
            (label, ranges)
        })
        .collect();
    let active_parameter = match &named {
        Some(name) => signatures
            .get(active_signature)
            .and_then(|(_, s)| s.parameters.iter().position(|p| p.name == *name)),
        None => Some(position),
    };
    Some(SignatureHelp {
        signatures: labels,
        active_signature,
        active_parameter,
    })
}
