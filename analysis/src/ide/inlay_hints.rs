//! Inlay hints: what the text leaves implicit. Parameter names of
//! positional arguments (`ide::arguments::parameter_hints`), the sizes that a
//! call binds to size-deferred array parameters (sections 7 and 12.5), and
//! the inferred type of `auto` variables with their uniform or varying
//! property, and the property that section 6.3 infers for variables
//! declared without `uniform` or `varying` (MDL 1.4's auto-typed ones).

use crate::syntax::{NodeExt, field, kind};
use std::ops::Range;

use tree_sitter::Node;

use crate::db::Db;
use crate::hir::infer::file_types;
use crate::hir::signatures::{describe_type, function_signature};
use crate::hir::uniformity::file_local_frequencies;
use crate::input::{SourceFile, Workspace};
use crate::syntax::parse_file;
use crate::types::{ArraySize, Type};

/// The inlay hints of the calls and declarations in `range`, sorted by
/// offset: parameter names before positional arguments (`name:`), sizes
/// bound to size-deferred array parameters after their arguments
/// (`n = 3`, section 12.5), and the inferred type of `auto` variables
/// after their names, with the uniform or varying property when it is
/// known (`: varying float3`, section 6.3).
pub fn inlay_hints(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    range: Range<usize>,
) -> Vec<InlayHintData> {
    let mut hints: Vec<InlayHintData> =
        crate::ide::arguments::parameter_hints(db, workspace, file, range.clone())
            .into_iter()
            .map(|(offset, name)| InlayHintData {
                offset,
                label: format!("{name}:"),
                kind: InlayHintKind::Parameter,
                before: true,
            })
            .collect();
    hints.extend(deferred_size_hints(db, workspace, file, range.clone()));
    hints.extend(auto_type_hints(db, workspace, file, range));
    hints.sort();
    hints
}

/// What a hint says, in the terms of the LSP's inlay hint kinds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum InlayHintKind {
    /// A parameter name before an argument, or a size identifier bound by
    /// an argument after it (12.5: the size is a read-only parameter of
    /// the call).
    Parameter,
    /// An inferred type after a variable's name.
    Type,
}

/// One hint: where it goes (a byte offset) and its text, shown as is.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct InlayHintData {
    pub offset: usize,
    pub label: String,
    pub kind: InlayHintKind,
    /// Whether the hint stands before the text at `offset` (a parameter
    /// name, an inferred `varying`) rather than after the text that ends
    /// there.
    pub before: bool,
}

/// At each resolved call in `range`, for each size identifier of the
/// callee's size-deferred array parameters (`float[<n>] a`), the size the
/// call binds (section 12.5), after the argument that binds it: `n = 3` for
/// a `float[3]` argument, `n = m` for an argument of size-deferred type
/// `float[m]`. Parameters left to their defaults get none.
pub fn deferred_size_hints(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    range: Range<usize>,
) -> Vec<InlayHintData> {
    let types = file_types(db, workspace, file);
    let root = parse_file(db, file).tree.root_node();
    let text = file.text(db);
    let mut hints = Vec::new();
    for call in types
        .calls
        .iter()
        .filter(|call| range.start <= call.range.start && call.range.end <= range.end)
    {
        let Some(signature) = function_signature(db, workspace, call.callee) else {
            continue;
        };
        if !signature
            .parameters
            .iter()
            .any(|parameter| deferred_size(&parameter.ty).is_some())
        {
            continue;
        }
        let Some(arguments) = call_arguments(root, &call.range) else {
            continue;
        };
        // The argument bound to each parameter: positional ones in order,
        // named ones by name.
        let mut bound: Vec<Option<Node>> = vec![None; signature.parameters.len()];
        let mut cursor = arguments.walk();
        for (position, argument) in arguments.named_children(&mut cursor).enumerate() {
            if argument.node_kind() == kind::NAMED_ARGUMENT {
                let (Some(name), Some(value)) =
                    (argument.field(field::NAME), argument.field(field::VALUE))
                else {
                    continue;
                };
                if let Some(index) = signature
                    .parameters
                    .iter()
                    .position(|parameter| parameter.name == text[name.byte_range()])
                {
                    bound[index] = Some(value);
                }
            } else if let Some(slot) = bound.get_mut(position) {
                *slot = Some(argument);
            }
        }
        let mut seen: Vec<&str> = Vec::new();
        for (parameter, argument) in signature.parameters.iter().zip(&bound) {
            let Some(size) = deferred_size(&parameter.ty) else {
                continue;
            };
            // The first parameter with the identifier declares it (`<n>`).
            if seen.contains(&size) {
                continue;
            }
            seen.push(size);
            let Some(argument) = argument else {
                continue;
            };
            let value = match types.type_of(&argument.byte_range()) {
                Some(Type::Array(_, ArraySize::Immediate(count))) => count.to_string(),
                Some(Type::Array(_, ArraySize::Deferred(name))) if name != size => name.clone(),
                _ => continue,
            };
            hints.push(InlayHintData {
                offset: argument.end_byte(),
                label: format!("{size} = {value}"),
                kind: InlayHintKind::Parameter,
                before: false,
            });
        }
    }
    hints.sort();
    hints
}

/// After the name of each `auto` variable in `range` (`auto x = e;`), its
/// type as its initializer gives it, with the uniform or varying property
/// that section 6.3 infers for it when that is known: `: varying float3`.
/// With a modifier written (`uniform auto`), the type alone.
pub fn auto_type_hints(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    range: Range<usize>,
) -> Vec<InlayHintData> {
    let types = file_types(db, workspace, file);
    let tree = &parse_file(db, file).tree;
    let mut frequencies = None;
    let mut hints = Vec::new();
    crate::syntax::preorder(tree, |node| {
        if node.end_byte() < range.start || node.start_byte() > range.end || node.is_error() {
            return false;
        }
        if node.node_kind() != kind::VARIABLE_DECLARATION {
            return true;
        }
        let Some(ty) = node.field(field::TYPE) else {
            return true;
        };
        let (written, simple) = match ty.node_kind() {
            kind::FREQUENCY_QUALIFIED_TYPE => (true, ty.field(field::TYPE)),
            _ => (false, Some(ty)),
        };
        let Some(simple) = simple else {
            return true;
        };
        if simple.node_kind() != kind::AUTO_TYPE {
            // Section 6.3: without `uniform` or `varying` the variable is
            // auto-typed; its uses decide its property.
            if !written {
                let known: &Vec<_> =
                    frequencies.get_or_insert_with(|| file_local_frequencies(db, workspace, file));
                let mut cursor = node.walk();
                let names = node
                    .fields(field::DECLARATOR, &mut cursor)
                    .filter_map(|declarator| declarator.field(field::NAME));
                let properties: Vec<&str> = names
                    .filter(|name| range.start <= name.end_byte() && name.end_byte() <= range.end)
                    .filter_map(|name| {
                        known
                            .iter()
                            .find(|(known, _)| *known == name.byte_range())
                            .map(|(_, frequency)| frequency.keyword())
                    })
                    .collect();
                // One declaration, one type: its declarators share it.
                if let Some(first) = properties.first()
                    && properties.iter().all(|property| property == first)
                {
                    hints.push(InlayHintData {
                        offset: ty.start_byte(),
                        label: first.to_string(),
                        kind: InlayHintKind::Type,
                        before: true,
                    });
                }
            }
            return true;
        }
        let mut cursor = node.walk();
        for declarator in node.fields(field::DECLARATOR, &mut cursor) {
            let (Some(name), Some(value)) = (
                declarator.field(field::NAME),
                declarator.field(field::VALUE),
            ) else {
                continue;
            };
            if !(range.start <= name.end_byte() && name.end_byte() <= range.end) {
                continue;
            }
            let Some(value_type) = types
                .type_of(&value.byte_range())
                .filter(|ty| ty.is_known())
            else {
                continue;
            };
            let property = if written {
                None
            } else {
                let known: &Vec<_> =
                    frequencies.get_or_insert_with(|| file_local_frequencies(db, workspace, file));
                known
                    .iter()
                    .find(|(range, _)| *range == name.byte_range())
                    .map(|(_, frequency)| frequency.keyword())
            };
            let described = describe_type(db, value_type);
            hints.push(InlayHintData {
                offset: name.end_byte(),
                label: match property {
                    Some(property) => format!(": {property} {described}"),
                    None => format!(": {described}"),
                },
                kind: InlayHintKind::Type,
                before: false,
            });
        }
        true
    });
    hints.sort();
    hints
}

/// The size identifier of a size-deferred array type.
fn deferred_size(ty: &Type) -> Option<&str> {
    match ty {
        Type::Array(_, ArraySize::Deferred(name)) => Some(name),
        _ => None,
    }
}

/// The argument list of the call whose callee name spans `name`.
fn call_arguments<'tree>(root: Node<'tree>, name: &Range<usize>) -> Option<Node<'tree>> {
    root.descendant_for_byte_range(name.start, name.end)
        .and_then(|node| crate::ide::arguments::enclosing_call(root, node))
        .and_then(|call| call.field(field::ARGUMENTS))
}
