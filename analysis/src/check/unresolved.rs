//! Names that resolve to nothing (sections 4, 12, 14, 15.1), locals
//! declared twice in one scope, and locals that nothing uses.

use crate::db::Db;
use crate::diagnostic::{Diagnostic, Fix};
use crate::hir::resolve::{
    Definition, LocalDeclaration, LocalKind, Reference, Unresolved, UseKind, file_names,
    is_type_item,
};
use crate::hir::{ItemKind, item_name_range, module_items};
use crate::input::{SourceFile, Workspace};

/// Sections 6 and 10: a name in a type position names a type (a struct, an
/// enum, a typedef, or a local one of those), not a function, a value or
/// an annotation.
fn not_a_type(
    db: &dyn Db,
    file: SourceFile,
    reference: &Reference,
    definition: &Definition,
) -> Option<Diagnostic> {
    let (what, related) = match definition {
        Definition::Local { kind, .. } if *kind == LocalKind::Type => return None,
        Definition::Local { name_range, kind } => {
            let what = match kind {
                LocalKind::Parameter => "a parameter",
                LocalKind::Constant => "a constant",
                LocalKind::EnumValue => "an enum value",
                _ => "a variable",
            };
            (what.to_string(), (file, name_range.clone()))
        }
        Definition::Item {
            file: origin,
            index,
        } => {
            let item = module_items(db, *origin).items.get(*index)?;
            if is_type_item(item.kind) {
                return None;
            }
            (
                item.kind.describe_with_article(),
                (*origin, item_name_range(db, *origin, *index)),
            )
        }
        Definition::External => return None,
    };
    Some(
        Diagnostic::error(
            "not-a-type",
            reference.range.clone(),
            format!(
                "`{}` is {what}, not a type (MDL 1.4 sections 6, 10)",
                reference.name
            ),
        )
        .with_related(related.0, related.1, "declared here"),
    )
}

pub fn check(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<Diagnostic> {
    let names = file_names(db, workspace, file);
    let mut diagnostics = Vec::new();
    for reference in &names.references {
        let unresolved = match &reference.resolution {
            Ok(definition) => {
                if reference.use_kind == UseKind::Type
                    && let Some(diagnostic) = not_a_type(db, file, reference, definition)
                {
                    diagnostics.push(diagnostic);
                }
                if reference.use_kind == UseKind::Annotation
                    && let Definition::Item {
                        file: origin,
                        index,
                    } = definition
                    && let Some(item) = module_items(db, *origin).items.get(*index)
                    && item.kind != ItemKind::Annotation
                {
                    // NVIDIA's compiler rejects such a call; an unknown
                    // annotation name stays a warning, as it has it.
                    diagnostics.push(
                        Diagnostic::error(
                            "not-an-annotation",
                            reference.range.clone(),
                            format!(
                                "`{}` is {}, not an annotation: an annotation block holds annotations only (MDL 1.4 section 14)",
                                reference.name,
                                item.kind.describe_with_article()
                            ),
                        )
                        .with_related(*origin, item_name_range(db, *origin, *index), "declared here"),
                    );
                }
                continue;
            }
            Err(unresolved) => unresolved,
        };
        let name = &reference.name;
        let range = reference.range.clone();
        diagnostics.push(match (unresolved, reference.use_kind) {
            (Unresolved::Unknown, UseKind::Annotation) => Diagnostic::warning(
                "unknown-annotation",
                range,
                format!("no annotation `{name}` is declared or imported; the annotation is ignored (MDL 1.4 section 14)"),
            ),
            (Unresolved::Unknown, use_kind) => {
                let visible = crate::hir::scope::scope_at(db, workspace, file, range.start);
                let hint = crate::diagnostic_hint::closest(name, visible.iter().map(|entry| entry.name.as_str()))
                    .map(|near| format!("; did you mean `{near}`?"))
                    .unwrap_or_default();
                Diagnostic::error(
                    "unknown-name",
                    range,
                    format!(
                        "cannot find {} `{name}` in this scope{hint}",
                        if use_kind == UseKind::Type { "type" } else { "name" }
                    ),
                )
            }
            // Section 14: "Annotations must be declared before they are
            // used. An unknown ... annotation shall issue a warning and will
            // be suppressed."
            (Unresolved::DeclaredLater { index }, UseKind::Annotation) => Diagnostic::warning(
                "unknown-annotation",
                range,
                format!("the annotation `{name}` is declared further down; annotations must be declared before use, so it is ignored here (MDL 1.4 section 14)"),
            )
            .with_related(file, crate::hir::item_name_range(db, file, *index), "declared here"),
            (Unresolved::DeclaredLater { index }, _) => Diagnostic::error(
                "used-before-declaration",
                range,
                format!("`{name}` is used before its declaration; declare it further up"),
            )
            .with_related(file, crate::hir::item_name_range(db, file, *index), "declared here"),
            (Unresolved::ModuleNotImported { qualifier }, use_kind) => {
                let message = format!(
                    "`{qualifier}` is not an imported module: add `import {qualifier}::*;` (MDL 1.4 section 15.1)"
                );
                if use_kind == UseKind::Annotation {
                    Diagnostic::warning("unknown-annotation", range, message)
                } else {
                    Diagnostic::error("module-not-imported", range, message)
                }
            }
            (Unresolved::NotInModule { qualifier }, use_kind) => {
                let simple = name.rsplit("::").next().unwrap_or(name);
                let message = format!("`{qualifier}` has no exported declaration named `{simple}`");
                if use_kind == UseKind::Annotation {
                    Diagnostic::warning("unknown-annotation", range, message)
                } else {
                    Diagnostic::error("unknown-name", range, message)
                }
            }
            (Unresolved::NotImportedFrom { qualifier }, use_kind) => {
                let simple = name.rsplit("::").next().unwrap_or(name);
                let message = format!(
                    "`{simple}` is not imported from `{qualifier}`: import it with `import {qualifier}::{simple};` or `import {qualifier}::*;` (MDL 1.4 section 15.1)"
                );
                if use_kind == UseKind::Annotation {
                    Diagnostic::warning("unknown-annotation", range, message)
                } else {
                    Diagnostic::error("not-imported", range, message)
                }
            }
        });
    }
    for &(second, first) in &names.redeclared_locals {
        let (second, first) = (&names.locals[second], &names.locals[first]);
        let message = if first.kind == LocalKind::Parameter && second.kind == LocalKind::Parameter {
            format!(
                "`{}` is already a parameter of this function (MDL 1.4 section 12)",
                second.name
            )
        } else if first.kind == LocalKind::Parameter {
            format!(
                "`{}` is a parameter; the function body cannot declare it again (MDL 1.4 section 12)",
                second.name
            )
        } else {
            format!("`{}` is already declared in this scope", second.name)
        };
        diagnostics.push(
            Diagnostic::error("redeclaration", second.name_range.clone(), message).with_related(
                file,
                first.name_range.clone(),
                "first declared here",
            ),
        );
    }
    // A local of a nested block named like a parameter hides it there
    // (the same scope would be a redeclaration, reported above).
    let mut parameters: std::collections::HashMap<&str, Vec<&LocalDeclaration>> =
        std::collections::HashMap::new();
    for parameter in names
        .locals
        .iter()
        .filter(|local| local.kind == LocalKind::Parameter)
    {
        parameters
            .entry(&parameter.name)
            .or_default()
            .push(parameter);
    }
    for local in names
        .locals
        .iter()
        .filter(|local| matches!(local.kind, LocalKind::Variable | LocalKind::Constant))
    {
        let candidates = parameters
            .get(local.name.as_str())
            .map_or(&[][..], |v| v.as_slice());
        if let Some(parameter) = candidates.iter().find(|parameter| {
            parameter.scope != local.scope
                && parameter.scope.start <= local.scope.start
                && local.scope.end <= parameter.scope.end
        }) {
            diagnostics.push(
                Diagnostic::warning(
                    "shadowed-parameter",
                    local.name_range.clone(),
                    format!(
                        "`{}` hides the parameter of that name in this block",
                        local.name
                    ),
                )
                .with_related(file, parameter.name_range.clone(), "the parameter"),
            );
        }
    }
    // A name declared twice is one mistake: its uses may bind to either
    // declaration, so neither is reported as unused.
    let redeclared: std::collections::HashSet<usize> = names
        .redeclared_locals
        .iter()
        .flat_map(|&(second, first)| [second, first])
        .collect();
    for (_, local) in names.locals.iter().enumerate().filter(|(index, local)| {
        !local.used && !local.exempt_from_unused && !redeclared.contains(index)
    }) {
        let range = local.name_range.clone();
        let hint = "annotate it with `anno::unused()` if that is intended";
        diagnostics.push(match local.kind {
            LocalKind::Parameter => Diagnostic::warning(
                "unused-parameter",
                range,
                format!("the parameter `{}` is never used; {hint}", local.name),
            ),
            LocalKind::Variable | LocalKind::Constant => Diagnostic::warning(
                "unused-variable",
                range,
                format!("`{}` is declared but never used; {hint}", local.name),
            ),
            _ => continue,
        });
    }
    diagnostics
}

/// The fix of `module-not-imported` on `written` (`m::name`): import the
/// module the qualifier names, when the search roots have it.
pub(crate) fn module_not_imported_fixes(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    written: &str,
) -> Vec<Fix> {
    let qualifier = written
        .rsplit_once("::")
        .map_or(written, |(qualifier, _)| qualifier)
        .trim_start_matches("::");
    if crate::modules::module_file(db, workspace, qualifier).is_none() {
        return Vec::new();
    }
    let at = crate::syntax::import_insertion(&crate::syntax::parse_file(db, file).tree);
    vec![Fix::insert(
        format!("Add `import ::{qualifier}::*;`"),
        at,
        format!("\nimport ::{qualifier}::*;"),
    )]
}

/// The fixes of `unknown-name` on a simple name: from each of the first
/// five modules that export it, a using declaration, or an import that
/// the name is then written qualified with.
pub(crate) fn unknown_name_fixes(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    written: &str,
) -> Vec<Fix> {
    if written.contains("::") {
        return Vec::new();
    }
    let at = crate::syntax::import_insertion(&crate::syntax::parse_file(db, file).tree);
    let mut fixes = Vec::new();
    for module in crate::modules::modules_exporting(db, workspace, written)
        .into_iter()
        .take(5)
    {
        fixes.push(Fix::insert(
            format!("Add `using {module} import {written};`"),
            at,
            format!("\nusing {module} import {written};"),
        ));
        fixes.push(Fix::insert(
            format!(
                "Add `import {module}::{written};` (then write `{}::{written}`)",
                module.trim_start_matches("::")
            ),
            at,
            format!("\nimport {module}::{written};"),
        ));
    }
    fixes
}
