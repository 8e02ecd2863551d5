//! Positional arguments and the parameters they bind (section 12.4): the
//! parameter-name hints before them and the code action that names them.

use std::ops::Range;

use tree_sitter::Node;

use crate::db::Db;
use crate::hir::infer::file_types;
use crate::hir::signatures::function_signature;
use crate::input::{SourceFile, Workspace};
use crate::syntax::{NodeExt, ancestors, field, kind};

/// Parameter names for the positional arguments of the resolved calls
/// in `range`: (the argument's start, the parameter's name), sorted. An
/// argument that already says the name (`f(x)` for parameter `x`) has
/// none.
pub fn parameter_hints(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    range: Range<usize>,
) -> Vec<(usize, String)> {
    let types = file_types(db, workspace, file);
    let root = file.syntax(db).tree.root_node();
    let text = file.text(db);
    let mut hints = Vec::new();
    for call in types
        .calls
        .iter()
        .filter(|call| range.start <= call.range.start && call.range.end <= range.end)
    {
        let Some(call_node) = root
            .descendant_for_byte_range(call.range.start, call.range.end)
            .and_then(|node| enclosing_call(root, node))
        else {
            continue;
        };
        for (argument, parameter) in bound_parameters(db, workspace, call.callee, call_node) {
            if text[argument.byte_range()] != parameter {
                hints.push((argument.start_byte(), parameter));
            }
        }
    }
    hints.sort();
    hints
}

/// For the resolved call around `offset`: its positional arguments with
/// the parameter names they bind, as (argument range, name).
pub fn positional_arguments(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Vec<(Range<usize>, String)> {
    let root = file.syntax(db).tree.root_node();
    let Some(call) = root
        .descendant_for_byte_range(offset, offset)
        .and_then(|node| enclosing_call(root, node))
    else {
        return Vec::new();
    };
    let Some(function) = call.field(field::FUNCTION) else {
        return Vec::new();
    };
    let types = file_types(db, workspace, file);
    let Some(callee) = types
        .calls
        .iter()
        .find(|c| c.range == function.byte_range())
        .map(|c| c.callee)
    else {
        return Vec::new();
    };
    bound_parameters(db, workspace, callee, call)
        .into_iter()
        .map(|(argument, parameter)| (argument.byte_range(), parameter))
        .collect()
}

/// The innermost call expression that `node` is part of.
pub(crate) fn enclosing_call<'tree>(root: Node<'tree>, node: Node<'tree>) -> Option<Node<'tree>> {
    ancestors(root, node)
        .into_iter()
        .rev()
        .find(|n| n.node_kind() == kind::CALL_EXPRESSION)
}

/// The positional arguments of `call` (those before the first named one)
/// with the names of the parameters of `callee` they bind.
fn bound_parameters<'tree>(
    db: &dyn Db,
    workspace: Workspace,
    callee: crate::types::ItemRef,
    call: Node<'tree>,
) -> Vec<(Node<'tree>, String)> {
    let Some(signature) = function_signature(db, workspace, callee) else {
        return Vec::new();
    };
    let Some(arguments) = call.field(field::ARGUMENTS) else {
        return Vec::new();
    };
    let mut cursor = arguments.walk();
    arguments
        .named_children(&mut cursor)
        .take_while(|argument| argument.node_kind() != kind::NAMED_ARGUMENT)
        .zip(&signature.parameters)
        .map(|(argument, parameter)| (argument, parameter.name.clone()))
        .collect()
}
