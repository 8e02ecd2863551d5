//! Import diagnostics (sections 2.2 and 15.1): modules that cannot be
//! found or are shadowed, imports that name no declaration, a module that
//! imports itself, and cycles in the import graph.

use std::collections::{HashMap, VecDeque};

use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::input::{SourceFile, Workspace};
use crate::modules::PathPrefix;
use crate::modules::file_resolution::FileResolutionError;
use crate::modules::{FileLocation, Import, ImportError, ModuleRef, file_location, module_imports};

pub fn check(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<Diagnostic> {
    let roots = workspace.roots(db);
    let mut diagnostics = Vec::new();
    let version = *crate::syntax::file_version(db, file);
    for import in module_imports(db, workspace, file) {
        // Relative package paths came with MDL 1.3 (section 2.2's strict
        // relative paths).
        if version.is_some_and(|v| v < crate::syntax::MdlVersion { major: 1, minor: 3 })
            && matches!(
                import.path.prefix,
                PathPrefix::Current | PathPrefix::Parent(_)
            )
        {
            diagnostics.push(Diagnostic::error(
                "newer-syntax",
                import.path_range.clone(),
                "relative imports (`.::`, `..::`) are not part of this module's MDL version, only of MDL 1.3 and later (MDL 1.4 section 2.2)",
            ));
        }
        match &import.target {
            Err(error) => {
                diagnostics.push(unresolved(import, error, |root| roots[root].name.clone()))
            }
            Ok(ModuleRef::File(target)) if *target == file => diagnostics.push(Diagnostic::error(
                "self-import",
                import.path_range.clone(),
                "a module must not import itself (MDL 1.4 section 15.1)",
            )),
            Ok(ModuleRef::File(target)) => {
                if let Some(cycle) = path_back_to(db, workspace, *target, file) {
                    diagnostics.push(cycle_diagnostic(db, workspace, file, import, &cycle));
                }
                if let Some(diagnostic) = broken_module(db, workspace, import, *target) {
                    diagnostics.push(diagnostic);
                }
            }
            Ok(ModuleRef::Standard(_)) => {}
        }
    }
    diagnostics
}

/// An imported module that does not parse: its declarations may be
/// missing here, which an editor user should hear at the import (the MDL
/// SDK rejects the importing module too). Only syntax errors count, so
/// modules importing each other cannot make this recurse.
fn broken_module(
    db: &dyn Db,
    workspace: Workspace,
    import: &Import,
    target: SourceFile,
) -> Option<Diagnostic> {
    let tree = &crate::syntax::parse_file(db, target).tree;
    if !tree.root_node().has_error() {
        return None;
    }
    let first = crate::syntax::syntax_error_diagnostics(tree, target.text(db))
        .into_iter()
        .next()?;
    let module = file_location(db, workspace, target)
        .map_or_else(|| import.path.to_string(), FileLocation::module_name);
    Some(
        Diagnostic::error(
            "imported-module-errors",
            import.path_range.clone(),
            format!("the imported module `{module}` has syntax errors, so some of its declarations may be missing"),
        )
        .with_related(target, first.range, first.message),
    )
}

fn unresolved(
    import: &Import,
    error: &ImportError,
    root_name: impl Fn(usize) -> String,
) -> Diagnostic {
    use FileResolutionError::*;
    let range = import.path_range.clone();
    let module = &import.path;
    match error {
        ImportError::NoDeclarationNamed => Diagnostic::error(
            "incomplete-import",
            import.declaration_range.clone(),
            "an import names a declaration of a module, `m::name`, or all of them, `m::*` (MDL 1.4 section 15.1)",
        ),
        ImportError::Unresolved(NotFound { .. })
            if matches!(module.prefix, PathPrefix::Weak | PathPrefix::Absolute)
                && module.segments == ["base"] =>
        {
            Diagnostic::error(
                "module-not-found",
                range,
                format!(
                    "cannot find module `{module}`: no search path holds `base.mdl`, and none of the MDL SDK's or Omniverse's install places does either; \
                     `base.mdl` ships with the MDL SDK (and is built into Omniverse's compiler): point `-I DIR`, `MDL_SYSTEM_PATH` or the server's \
                     `mdl.searchPaths` at a folder that holds it (MDL 1.4 sections 2.2 and 15.1)"
                ),
            )
        }
        ImportError::Unresolved(NotFound { canonical }) => Diagnostic::error(
            "module-not-found",
            range,
            format!(
                "cannot find module `{module}`: no search path holds `{canonical}` (MDL 1.4 sections 2.2 and 15.1)"
            ),
        ),
        ImportError::Unresolved(ShadowedStrictRelative {
            canonical,
            found_root,
        }) => Diagnostic::error(
            "module-shadowed",
            range,
            format!(
                "`{module}` is shadowed: the search path `{}` holds `{canonical}` too and takes precedence over the one beside this module; import it with an absolute path (MDL 1.4 section 2.2, check 1)",
                root_name(*found_root)
            ),
        ),
        ImportError::Unresolved(ShadowedInCurrentDirectory {
            canonical,
            found_root,
        }) => Diagnostic::error(
            "module-shadowed",
            range,
            format!(
                "`{module}` is shadowed: this module's directory holds `{canonical}`, but the search path `{}` holds another one that takes precedence (MDL 1.4 section 2.2, check 2)",
                root_name(*found_root)
            ),
        ),
        ImportError::Unresolved(AboveSearchRoot) => Diagnostic::error(
            "invalid-import-path",
            range,
            format!(
                "`{module}` goes up more packages than this module is nested in (MDL 1.4 section 15.1)"
            ),
        ),
        ImportError::Unresolved(MalformedPath | RelativeWithoutModule) => Diagnostic::error(
            "invalid-import-path",
            range,
            format!("`{module}` is no valid package path (MDL 1.4 section 15.1)"),
        ),
    }
}

/// The shortest chain of imports from `start` back to `goal`, as the
/// modules along it (`start` first, the module that imports `goal` last).
fn path_back_to(
    db: &dyn Db,
    workspace: Workspace,
    start: SourceFile,
    goal: SourceFile,
) -> Option<Vec<SourceFile>> {
    let mut came_from: HashMap<SourceFile, Option<SourceFile>> = HashMap::from([(start, None)]);
    let mut queue = VecDeque::from([start]);
    while let Some(module) = queue.pop_front() {
        for import in module_imports(db, workspace, module) {
            let Ok(ModuleRef::File(next)) = import.target else {
                continue;
            };
            if next == goal {
                let mut chain = vec![module];
                while let Some(Some(previous)) = came_from.get(chain.last().unwrap()) {
                    chain.push(*previous);
                }
                chain.reverse();
                return Some(chain);
            }
            if next != module && !came_from.contains_key(&next) {
                came_from.insert(next, Some(module));
                queue.push_back(next);
            }
        }
    }
    None
}

fn cycle_diagnostic(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    import: &Import,
    cycle: &[SourceFile],
) -> Diagnostic {
    let name = |file: &SourceFile| {
        file_location(db, workspace, *file)
            .map_or_else(|| "?".to_string(), FileLocation::module_name)
    };
    let chain: Vec<String> = cycle
        .iter()
        .map(|file| format!("`{}`", name(file)))
        .collect();
    let message = format!(
        "importing `{}` makes an import cycle: {} imports this module again (MDL 1.4 section 15.1)",
        import.path,
        chain.join(" imports ")
    );
    let last = *cycle.last().expect("a cycle has a module");
    let closing = module_imports(db, workspace, last)
        .iter()
        .find(|back| back.target == Ok(ModuleRef::File(file)))
        .map(|back| back.path_range.clone());
    let diagnostic = Diagnostic::error("import-cycle", import.path_range.clone(), message);
    match closing {
        Some(range) => diagnostic.with_related(last, range, "the import that closes the cycle"),
        None => diagnostic,
    }
}
