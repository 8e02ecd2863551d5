//! Module-level names (sections 14, 15.1-15.3): imported names must be
//! exported by their module, an unqualified name comes from one module
//! only, module-level declarations do not clash, and overloads are
//! exported all together or not at all.

use std::collections::BTreeMap;
use std::ops::Range;

use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::hir::{Item, ItemKind, item_name_range, module_items};
use crate::input::{SourceFile, Workspace};
use crate::modules::{
    FileLocation, Import, ImportedNames, ModuleRef, file_location, module_exports, module_imports,
};

pub fn check(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<Diagnostic> {
    let mut diagnostics = Vec::new();
    let imports = module_imports(db, workspace, file);
    check_imported_names(db, workspace, imports, &mut diagnostics);
    let unqualified = check_unqualified_imports(db, workspace, file, imports, &mut diagnostics);
    check_declarations(db, workspace, file, &unqualified, &mut diagnostics);
    diagnostics
}

fn module_name(db: &dyn Db, workspace: Workspace, import: &Import) -> String {
    match import.target {
        Ok(ModuleRef::File(target)) => file_location(db, workspace, target)
            .map_or_else(|| import.path.to_string(), FileLocation::module_name),
        _ => import.path.to_string(),
    }
}

/// Section 15.1: `import m::a` and `using m import a` need `m` to export `a`.
fn check_imported_names(
    db: &dyn Db,
    workspace: Workspace,
    imports: &[Import],
    out: &mut Vec<Diagnostic>,
) {
    for import in imports {
        if import.exported && !import.unqualified {
            out.push(Diagnostic::error(
                "export-qualified-import",
                import.declaration_range.clone(),
                "only unqualified imports can be exported again: write `export using m import name;` (MDL 1.4 section 15.2)",
            ));
        }
        let (Ok(ModuleRef::File(target)), ImportedNames::Names(names)) =
            (&import.target, &import.names)
        else {
            continue;
        };
        let exports = module_exports(db, workspace, *target);
        if !exports.complete {
            continue;
        }
        for (name, range) in names {
            if exports.names.contains_key(name) {
                continue;
            }
            let module = module_name(db, workspace, import);
            let declared = module_items(db, *target).indexed_named(name).next();
            out.push(match declared {
                Some((index, _)) => Diagnostic::error(
                    "not-exported",
                    range.clone(),
                    format!(
                        "`{module}` declares `{name}` but does not export it (MDL 1.4 section 15.2)"
                    ),
                )
                .with_related(
                    *target,
                    item_name_range(db, *target, index),
                    format!("`{name}` is declared here without `export`"),
                ),
                None => Diagnostic::error(
                    "unknown-import",
                    range.clone(),
                    format!("`{module}` has no declaration named `{name}` (MDL 1.4 section 15.1)"),
                ),
            });
        }
    }
}

/// An unqualified name and where it came from.
struct UnqualifiedSource {
    module: SourceFile,
    module_name: String,
    range: Range<usize>,
    /// Whether every declaration it names is a function.
    functions_only: bool,
}

/// Section 15.1: "It is an error if a declaration of the same name is
/// imported in the unqualified form from two different modules."
fn check_unqualified_imports(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    imports: &[Import],
    out: &mut Vec<Diagnostic>,
) -> BTreeMap<String, UnqualifiedSource> {
    let mut sources: BTreeMap<String, UnqualifiedSource> = BTreeMap::new();
    for import in imports.iter().filter(|import| import.unqualified) {
        let Ok(ModuleRef::File(target)) = import.target else {
            continue;
        };
        let exports = module_exports(db, workspace, target);
        let names: Vec<(String, Range<usize>)> = match &import.names {
            ImportedNames::All => exports
                .names
                .keys()
                .map(|name| (name.clone(), import.path_range.clone()))
                .collect(),
            // Importing an enum type brings its values (sections 9, 15.1),
            // which may clash like any other name.
            ImportedNames::Names(names) => names
                .iter()
                .flat_map(|(name, range)| {
                    let values: Vec<(String, Range<usize>)> = exports
                        .names
                        .get(name)
                        .into_iter()
                        .flatten()
                        .filter(|declaration| declaration.kind == ItemKind::Enum)
                        .flat_map(|declaration| {
                            module_items(db, declaration.origin)
                                .values_of(declaration.item)
                                .map(|(_, item)| (item.name.clone(), range.clone()))
                                .collect::<Vec<_>>()
                        })
                        .collect();
                    std::iter::once((name.clone(), range.clone())).chain(values)
                })
                .collect(),
        };
        for (name, range) in names {
            let Some(declarations) = exports.names.get(&name) else {
                continue;
            };
            let functions_only = declarations.iter().all(|d| d.kind == ItemKind::Function);
            match sources.get(&name) {
                Some(first) if first.module != target => {
                    out.push(
                        Diagnostic::error(
                            "conflicting-unqualified-import",
                            range.clone(),
                            format!(
                                "`{name}` is already imported unqualified from `{}`; a name can be imported unqualified from one module only (MDL 1.4 section 15.1)",
                                first.module_name
                            ),
                        )
                        .with_related(file, first.range.clone(), format!("`{name}` first imported here")),
                    );
                }
                Some(_) => {}
                None => {
                    sources.insert(
                        name,
                        UnqualifiedSource {
                            module: target,
                            module_name: module_name(db, workspace, import),
                            range,
                            functions_only,
                        },
                    );
                }
            }
        }
    }
    sources
}

/// Whether two module-level declarations of one name may coexist.
fn may_share_name(first: ItemKind, second: ItemKind) -> bool {
    first == second && first.is_overloadable()
}

fn check_declarations(
    db: &dyn Db,
    _workspace: Workspace,
    file: SourceFile,
    unqualified: &BTreeMap<String, UnqualifiedSource>,
    out: &mut Vec<Diagnostic>,
) {
    let items = &module_items(db, file).items;
    let mut first_of: BTreeMap<&str, (usize, &Item)> = BTreeMap::new();
    for (index, item) in items.iter().enumerate() {
        let here = || item_name_range(db, file, index);
        match first_of.get(item.name.as_str()).copied() {
            None => {
                first_of.insert(&item.name, (index, item));
                if let Some(source) = unqualified.get(&item.name)
                    && !(source.functions_only && item.kind == ItemKind::Function)
                {
                    out.push(
                        Diagnostic::error(
                            "redeclaration",
                            here(),
                            format!(
                                "`{}` is imported unqualified from `{}`; only functions may add overloads to an imported name (MDL 1.4 section 15.3)",
                                item.name, source.module_name
                            ),
                        )
                        .with_related(file, source.range.clone(), "imported here"),
                    );
                }
            }
            Some((first_index, first)) if !may_share_name(first.kind, item.kind) => {
                out.push(
                    Diagnostic::error(
                        "redeclaration",
                        here(),
                        format!(
                            "`{}` is already declared as {} in this module (MDL 1.4 section 15)",
                            item.name,
                            first.kind.describe_with_article()
                        ),
                    )
                    .with_related(
                        file,
                        item_name_range(db, file, first_index),
                        "first declared here",
                    ),
                );
            }
            Some((first_index, first))
                if first.exported != item.exported && item.kind == ItemKind::Function =>
            {
                out.push(
                    Diagnostic::error(
                        "mixed-export-overloads",
                        here(),
                        format!(
                            "the overloads of `{}` must all be exported or none: this one is {}, the first is {} (MDL 1.4 section 15.2)",
                            item.name,
                            if item.exported { "exported" } else { "not exported" },
                            if first.exported { "exported" } else { "not" }
                        ),
                    )
                    .with_related(file, item_name_range(db, file, first_index), "first declared here"),
                );
            }
            Some(_) => {}
        }
    }
}
