//! Modules and packages as candidates (15.1): those on the search paths
//! after `import` and `using`, and the names a module exports after
//! `m::`.

use super::{Completion, CompletionKind, item_candidate};
use crate::db::Db;
use crate::input::{SourceFile, Workspace};
use crate::modules::{ModuleRef, file_location, module_exports, module_imports};
use crate::types::ItemRef;

/// The file of the module of that qualified name (`::a::m`).
pub(super) fn module_file(db: &dyn Db, workspace: Workspace, module: &str) -> Option<SourceFile> {
    crate::modules::file_locations(db, workspace)
        .iter()
        .filter(|(_, location)| location.module_name() == module)
        .min_by_key(|(_, location)| location.root)
        .map(|(file, _)| *file)
}

/// What the module imported with that qualifier exports.
pub(super) fn module_members(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    qualifier: &str,
) -> Vec<Completion> {
    let mut found: Vec<Completion> = Vec::new();
    for import in module_imports(db, workspace, file)
        .iter()
        .filter(|import| import.path.qualifier().trim_start_matches("::") == qualifier)
    {
        let Ok(ModuleRef::File(target)) = import.target else {
            continue;
        };
        for (name, declarations) in &module_exports(db, workspace, target).names {
            if !crate::modules::import_brings(db, workspace, import, name) {
                continue;
            }
            let Some(first) = declarations.first() else {
                continue;
            };
            if found.iter().any(|c: &Completion| c.label == *name) {
                continue;
            }
            found.push(item_candidate(
                db,
                workspace,
                name,
                ItemRef {
                    file: first.origin,
                    index: first.item,
                },
                declarations.len(),
            ));
        }
    }
    found
}

/// The names a module exports, and `*` where `wildcard`.
pub(super) fn exported_names(
    db: &dyn Db,
    workspace: Workspace,
    module: SourceFile,
    wildcard: bool,
) -> Vec<Completion> {
    let mut found: Vec<Completion> = module_exports(db, workspace, module)
        .names
        .iter()
        .filter_map(|(name, declarations)| {
            let first = declarations.first()?;
            Some(item_candidate(
                db,
                workspace,
                name,
                ItemRef {
                    file: first.origin,
                    index: first.item,
                },
                declarations.len(),
            ))
        })
        .collect();
    if wildcard {
        found.push(
            Completion::new("*", CompletionKind::Keyword)
                .with_detail(Some("every exported name".to_string())),
        );
    }
    found
}

/// The directories an import path typed so far (`::a::`, `a::`, `.::`,
/// `..::a::`) stands for, as canonical directory paths with a trailing
/// slash, in the order file resolution tries them (section 2.2), or
/// `None` where the text is no path prefix.
pub(super) fn path_directories(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    path: &str,
) -> Option<Vec<String>> {
    let current = file_location(db, workspace, file)
        .map(|location| location.directory().to_string())
        .unwrap_or_else(|| "/".to_string());
    let (bases, rest) = if let Some(rest) = path.strip_prefix(".::") {
        (vec![current], rest)
    } else if path.starts_with("..::") {
        let mut rest = path;
        let mut directory = current;
        while let Some(after) = rest.strip_prefix("..::") {
            rest = after;
            let trimmed = directory.trim_end_matches('/');
            directory = trimmed[..=trimmed.rfind('/')?].to_string();
        }
        (vec![directory], rest)
    } else if let Some(rest) = path.strip_prefix("::") {
        (vec!["/".to_string()], rest)
    } else {
        // A weak relative path: beside the module, then from the roots.
        let mut bases = vec![current];
        if bases[0] != "/" {
            bases.push("/".to_string());
        }
        (bases, path)
    };
    if !rest.is_empty() && !rest.ends_with("::") {
        return None;
    }
    let segments: Vec<&str> = rest.split("::").filter(|s| !s.is_empty()).collect();
    Some(
        bases
            .into_iter()
            .map(|base| {
                let mut directory = base;
                for segment in &segments {
                    directory.push_str(segment);
                    directory.push('/');
                }
                directory
            })
            .collect(),
    )
}

/// In an import or using declaration: the packages and modules in the
/// package typed so far, and after a module (in an import declaration)
/// the names it exports and `*`.
pub(super) fn import_candidates(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    path: &str,
    using: bool,
) -> Vec<Completion> {
    let Some(directories) = path_directories(db, workspace, file, path) else {
        return Vec::new();
    };
    let own = file_location(db, workspace, file).map(|location| location.canonical.clone());
    let mut found: Vec<Completion> = Vec::new();
    if !using
        && path.ends_with("::")
        && let Some(module) = module_at_path(db, workspace, file, &path[..path.len() - 2])
    {
        found.extend(exported_names(db, workspace, module, true));
    }
    let mut packages: Vec<String> = Vec::new();
    let mut modules: Vec<String> = Vec::new();
    for root in workspace.roots(db) {
        for canonical in root.files.keys() {
            for directory in &directories {
                let Some(rest) = canonical.strip_prefix(directory.as_str()) else {
                    continue;
                };
                if let Some((package, _)) = rest.split_once('/') {
                    if !packages.iter().any(|p| p == package) {
                        packages.push(package.to_string());
                    }
                } else if let Some(module) = rest.strip_suffix(".mdl")
                    && Some(canonical) != own.as_ref()
                    && !modules.iter().any(|m| m == module)
                {
                    modules.push(module.to_string());
                }
            }
        }
    }
    packages.sort();
    modules.sort();
    found.extend(packages.into_iter().map(|package| {
        Completion::new(package, CompletionKind::Package).with_detail(Some("package".to_string()))
    }));
    found.extend(modules.into_iter().map(|module| {
        Completion::new(module, CompletionKind::Module).with_detail(Some("module".to_string()))
    }));
    found
}

/// The module file a complete import path (`::a::m`, `m`, `..::m`) names.
pub(super) fn module_at_path(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    path: &str,
) -> Option<SourceFile> {
    let split = path.rfind("::").map_or(0, |at| at + 2);
    let (package, module) = path.split_at(split);
    if module.is_empty() {
        return None;
    }
    let directories = path_directories(db, workspace, file, package)?;
    for directory in directories {
        let wanted = format!("{directory}{module}.mdl");
        for root in workspace.roots(db) {
            if let Some(found) = root.files.get(&wanted) {
                return Some(*found);
            }
        }
    }
    None
}
