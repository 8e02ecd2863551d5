//! The type the position expects (an argument of a known parameter, a
//! typed variable's initializer, a `return`, an assignment's right side),
//! and how well each candidate fits it (6.7.2, 9).

use super::call_context::CallContext;
use super::modules::module_members;
use super::scan::{Open, Scan};
use super::{Completion, CompletionKind, scope_items};
use crate::db::Db;
use crate::hir::infer::file_types;
use crate::hir::resolve::file_names;
use crate::hir::signatures::{constant_type, function_signature, item_type};
use crate::hir::{ItemKind, module_items};
use crate::input::{SourceFile, Workspace};
use crate::types::{ItemRef, Type};

/// The type the cursor's position expects, where it is known.
pub(super) fn expected_type(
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
pub(super) fn declared_result(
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
pub(super) fn named_type(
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
pub(super) fn local_type(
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

/// The types a candidate's value may have: a local's declared type, a
/// constant's or enum value's type, the results of a function's
/// overloads, the type a constructor (a type name) makes.
pub(super) fn candidate_types(
    db: &dyn Db,
    workspace: Workspace,
    candidate: &Completion,
) -> Vec<Type> {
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

pub(super) fn candidate_relevance(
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
