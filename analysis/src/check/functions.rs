//! Function declarations (section 12): parameters with defaults after
//! those without, repeated declarations (defaults on the first only, one
//! definition and at least one, one return type per parameter list), and
//! no recursion, direct or through other functions.

use crate::syntax::{NodeExt, field, kind};
use std::collections::{BTreeMap, BTreeSet};

use tree_sitter::Node;

use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::hir::infer::file_types;
use crate::hir::signatures::{Signature, describe_type, function_signature};
use crate::hir::{ItemKind, item_name_range, item_range, module_items};
use crate::input::{SourceFile, Workspace};
use crate::syntax::parse_file;
use crate::types::{ItemRef, Type};

pub fn check(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<Diagnostic> {
    let mut diagnostics = Vec::new();
    let root = parse_file(db, file).tree.root_node();
    let mut cursor = root.walk();
    for item in root.named_children(&mut cursor) {
        if matches!(
            item.node_kind(),
            kind::FUNCTION_DECLARATION | kind::ANNOTATION_DECLARATION
        ) && let Some(parameters) = item.field(field::PARAMETERS)
        {
            check_default_order(parameters, &mut diagnostics);
        }
    }
    let canonical = check_repeated_declarations(db, workspace, file, &mut diagnostics);
    check_recursion(db, workspace, file, &canonical, &mut diagnostics);
    diagnostics
}

/// Section 12: "Parameters with default initializer must follow parameters
/// without initializer."
fn check_default_order(parameters: Node, out: &mut Vec<Diagnostic>) {
    let mut cursor = parameters.walk();
    let mut defaulted = None;
    for parameter in parameters
        .named_children(&mut cursor)
        .filter(|n| n.node_kind() == kind::PARAMETER)
    {
        let has_default = parameter.field(field::DEFAULT).is_some()
            || parameter.field(field::ARGUMENTS).is_some();
        match (has_default, defaulted) {
            (true, None) => defaulted = Some(parameter),
            (false, Some(_)) => {
                let name = parameter.field(field::NAME).unwrap_or(parameter);
                out.push(Diagnostic::error(
                    "default-before-required",
                    name.byte_range(),
                    "a parameter without a default cannot follow one with a default (MDL 1.4 section 12)",
                ));
                return;
            }
            _ => {}
        }
    }
}

/// Groups the module's function declarations by name and parameter types
/// (typedefs resolved, so a typedef name does not make a new overload,
/// section 10). Returns, for every declaration, the first of its group.
fn check_repeated_declarations(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    out: &mut Vec<Diagnostic>,
) -> BTreeMap<usize, usize> {
    let items = &module_items(db, file).items;
    let root = parse_file(db, file).tree.root_node();
    let mut canonical = BTreeMap::new();
    // The first declaration with a body of each group, by the group's
    // first declaration: kept as the declarations go by, so that a module
    // of many functions is checked in linear time.
    let mut definitions: BTreeMap<usize, usize> = BTreeMap::new();
    let mut groups: BTreeMap<&str, Vec<(usize, Signature)>> = BTreeMap::new();
    let node_of = |index: usize| {
        let range = item_range(db, file, index);
        root.descendant_for_byte_range(range.start, range.end)
            .map(|mut node| {
                while node.node_kind() != kind::FUNCTION_DECLARATION {
                    match node.parent() {
                        Some(parent) => node = parent,
                        None => break,
                    }
                }
                node
            })
    };
    let has_body = |index: usize| {
        node_of(index)
            .and_then(|node| node.field(field::BODY))
            .is_some()
    };
    for (index, item) in items
        .iter()
        .enumerate()
        .filter(|(_, item)| item.kind == ItemKind::Function)
    {
        let Some(signature) = function_signature(db, workspace, ItemRef { file, index }) else {
            continue;
        };
        let body = has_body(index);
        if signature.parameters.iter().any(|p| !p.ty.is_known()) {
            canonical.insert(index, index);
            if body {
                definitions.insert(index, index);
            }
            continue;
        }
        let group = groups.entry(item.name.as_str()).or_default();
        let first = group
            .iter()
            .find(|(_, known)| crate::hir::signatures::same_parameters(known, &signature))
            .map(|(first, known)| (*first, known.clone()));
        match first {
            None => {
                // Section 13: materials are not overloaded; NVIDIA's
                // compiler rejects a second material of a name.
                let material = group.iter().find(|(_, known)| {
                    known.result == Type::Material || signature.result == Type::Material
                });
                if let Some((other, _)) = material {
                    out.push(
                        Diagnostic::error(
                            "material-overload",
                            item_name_range(db, file, index),
                            format!(
                                "`{}` is declared already with other parameters, and materials cannot be overloaded (MDL 1.4 section 13)",
                                item.name
                            ),
                        )
                        .with_related(file, item_name_range(db, file, *other), "first declared here"),
                    );
                }
                canonical.insert(index, index);
                if body {
                    definitions.insert(index, index);
                }
                group.push((index, signature));
            }
            Some((first, first_signature)) => {
                canonical.insert(index, first);
                let earlier_definition = definitions.get(&first).copied();
                if body {
                    definitions.entry(first).or_insert(index);
                }
                let here = item_name_range(db, file, index);
                let there = item_name_range(db, file, first);
                if first_signature.result != signature.result
                    && first_signature.result.is_known()
                    && signature.result.is_known()
                {
                    out.push(
                        Diagnostic::error(
                            "conflicting-return-type",
                            here.clone(),
                            format!(
                                "`{}` is declared with these parameters already, returning `{}`; overloads cannot differ only in their return type (MDL 1.4 section 12.3)",
                                items[index].name,
                                describe_type(db, &first_signature.result)
                            ),
                        )
                        .with_related(file, there.clone(), "first declared here"),
                    );
                    continue;
                }
                // The first declaration carries the annotations; NVIDIA's
                // compiler rejects them on a later one.
                if let Some(annotations) = node_of(index).and_then(|node| {
                    node.field(field::ANNOTATIONS)
                        .or_else(|| node.field(field::RETURN_ANNOTATIONS))
                }) {
                    out.push(
                        Diagnostic::error(
                            "redeclaration-annotation",
                            annotations.byte_range(),
                            format!(
                                "`{}` is declared already: annotate its first declaration, not a later one (MDL 1.4 sections 12 and 14)",
                                items[index].name
                            ),
                        )
                        .with_related(file, there.clone(), "first declared here"),
                    );
                }
                // Section 12: named arguments make the parameter names
                // part of a declaration; a repeated declaration is the
                // same declaration.
                if let Some(position) = signature
                    .parameters
                    .iter()
                    .zip(&first_signature.parameters)
                    .position(|(here, there)| here.name != there.name)
                {
                    let parameter_name = node_of(index)
                        .and_then(|node| node.field(field::PARAMETERS))
                        .and_then(|list| {
                            let mut cursor = list.walk();
                            list.named_children(&mut cursor)
                                .filter(|n| n.node_kind() == kind::PARAMETER)
                                .nth(position)
                        })
                        .and_then(|parameter| parameter.field(field::NAME))
                        .map_or(here.clone(), |name| name.byte_range());
                    out.push(
                        Diagnostic::error(
                            "parameter-name-mismatch",
                            parameter_name,
                            format!(
                                "this declaration of `{}` names its parameter `{}`, the first one `{}`: named arguments need one name (MDL 1.4 section 12)",
                                items[index].name,
                                signature.parameters[position].name,
                                first_signature.parameters[position].name
                            ),
                        )
                        .with_related(file, there.clone(), "first declared here"),
                    );
                }
                if body && let Some(earlier) = earlier_definition {
                    out.push(
                        Diagnostic::error(
                            "duplicate-definition",
                            here.clone(),
                            format!("`{}` with these parameters is defined already; the definition must be unique (MDL 1.4 section 12)", items[index].name),
                        )
                        .with_related(file, item_name_range(db, file, earlier), "first defined here"),
                    );
                }
                if signature.parameters.iter().any(|p| p.has_default) {
                    out.push(
                        Diagnostic::error(
                            "repeated-default",
                            here,
                            "only the first declaration of a function may give default initializers (MDL 1.4 section 12)",
                        )
                        .with_related(file, there, "first declared here"),
                    );
                }
            }
        }
    }
    check_definitions_exist(db, workspace, file, &canonical, &definitions, out);
    canonical
}

/// Section 12: a function declared without a body is defined later in the
/// module ("a separate function definition can occur later in the source
/// file"). The standard modules only declare: their functions are built in.
fn check_definitions_exist(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    canonical: &BTreeMap<usize, usize>,
    definitions: &BTreeMap<usize, usize>,
    out: &mut Vec<Diagnostic>,
) {
    // A package file may not declare anything (15.7), which is reported
    // already.
    let exempt = crate::modules::standard_module(db, workspace, file).is_some()
        || crate::modules::file_location(db, workspace, file)
            .is_some_and(|location| location.canonical.ends_with("/package.pkg"));
    if exempt {
        return;
    }
    let items = &module_items(db, file).items;
    for (&index, _) in canonical.iter().filter(|(index, first)| index == first) {
        // A parameter of unknown type is reported already, and the
        // declarations it belongs with cannot be told.
        let signature = function_signature(db, workspace, ItemRef { file, index });
        if signature.is_none_or(|s| s.parameters.iter().any(|p| !p.ty.is_known())) {
            continue;
        }
        if !definitions.contains_key(&index) {
            out.push(Diagnostic::error(
                "missing-definition",
                item_name_range(db, file, index),
                format!(
                    "`{}` is declared but never defined: give it a body here or in a later declaration (MDL 1.4 section 12)",
                    items[index].name
                ),
            ));
        }
    }
}

/// Section 12: "Function calls are not allowed to be recursive."
fn check_recursion(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    canonical: &BTreeMap<usize, usize>,
    out: &mut Vec<Diagnostic>,
) {
    let id = |item: ItemRef| canonical.get(&item.index).copied().unwrap_or(item.index);
    let calls = &file_types(db, workspace, file).calls;
    let mut edges: BTreeMap<usize, BTreeSet<usize>> = BTreeMap::new();
    for call in calls {
        if let Some(caller) = call.caller
            && call.callee.file == file
        {
            edges.entry(id(caller)).or_default().insert(id(call.callee));
        }
    }
    let reaches = |from: usize, to: usize| -> bool {
        let mut seen = BTreeSet::new();
        let mut pending = vec![from];
        while let Some(node) = pending.pop() {
            if node == to {
                return true;
            }
            if seen.insert(node) {
                pending.extend(edges.get(&node).into_iter().flatten().copied());
            }
        }
        false
    };
    let items = &module_items(db, file).items;
    for call in calls {
        let (Some(caller), true) = (call.caller, call.callee.file == file) else {
            continue;
        };
        let (caller, callee) = (id(caller), id(call.callee));
        if reaches(callee, caller) {
            let message = if caller == callee {
                format!(
                    "`{}` calls itself; MDL functions cannot be recursive (MDL 1.4 section 12)",
                    items[caller].name
                )
            } else {
                format!(
                    "`{}` calls `{}`, which calls `{}` again; MDL functions cannot be recursive (MDL 1.4 section 12)",
                    items[caller].name, items[callee].name, items[caller].name
                )
            };
            out.push(Diagnostic::error("recursion", call.range.clone(), message));
        }
    }
}
