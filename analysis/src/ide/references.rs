//! References and renaming: every place that names the same declaration
//! as the name under the cursor, across the files given.

use std::ops::Range;

use crate::db::Db;
use crate::hir::resolve::{Definition, file_names};
use crate::hir::{ItemKind, item_name_range, module_items};
use crate::input::{SourceFile, Workspace};
use crate::modules::{ImportedNames, ModuleRef, module_exports, module_imports};

/// What references share: a local of one file, or module-level items (all
/// overloads of a function or annotation, which are one name).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Target {
    Local {
        file: SourceFile,
        name_range: Range<usize>,
    },
    Items {
        file: SourceFile,
        indices: Vec<usize>,
    },
}

impl Target {
    pub fn file(&self) -> SourceFile {
        match self {
            Target::Local { file, .. } | Target::Items { file, .. } => *file,
        }
    }
}

/// The target of the name at `offset` and the name's simple spelling.
pub fn target_at(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Option<(Target, String)> {
    let names = file_names(db, workspace, file);
    let contains = |range: &Range<usize>| range.start <= offset && offset <= range.end;
    if let Some(reference) = names
        .references
        .iter()
        .filter(|r| contains(&r.range))
        .min_by_key(|r| r.range.len())
    {
        let simple = reference
            .name
            .rsplit("::")
            .next()
            .unwrap_or(&reference.name);
        return match reference.resolution.as_ref().ok()? {
            Definition::Local { name_range, .. } => Some((
                Target::Local {
                    file,
                    name_range: name_range.clone(),
                },
                simple.to_string(),
            )),
            Definition::Item { file, index } => {
                Some((items_target(db, *file, *index), simple.to_string()))
            }
            Definition::External => None,
        };
    }
    if let Some(local) = names
        .locals
        .iter()
        .find(|local| contains(&local.name_range))
    {
        return Some((
            Target::Local {
                file,
                name_range: local.name_range.clone(),
            },
            local.name.clone(),
        ));
    }
    if let Some(found) = imported_name_at(db, workspace, file, offset) {
        return Some(found);
    }
    let items = module_items(db, file);
    let index =
        (0..items.items.len()).find(|&index| contains(&item_name_range(db, file, index)))?;
    Some((
        items_target(db, file, index),
        items.items[index].name.clone(),
    ))
}

/// The declaration a name of an import declaration at `offset` brings in
/// (`using ::m import name;`, `import ::m::name;`).
fn imported_name_at(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Option<(Target, String)> {
    module_imports(db, workspace, file)
        .iter()
        .find_map(|import| {
            let Ok(ModuleRef::File(target)) = import.target else {
                return None;
            };
            let ImportedNames::Names(names) = &import.names else {
                return None;
            };
            let (name, _) = names
                .iter()
                .find(|(_, range)| range.start <= offset && offset <= range.end)?;
            let exported = module_exports(db, workspace, target)
                .names
                .get(name)?
                .first()?;
            Some((
                items_target(db, exported.origin, exported.item),
                name.clone(),
            ))
        })
}

/// An item, with the other overloads of its name if it has some.
fn items_target(db: &dyn Db, file: SourceFile, index: usize) -> Target {
    let items = module_items(db, file);
    let item = &items.items[index];
    let indices = if matches!(item.kind, ItemKind::Function | ItemKind::Annotation) {
        items
            .indexed_named(&item.name)
            .filter(|(_, other)| other.kind == item.kind)
            .map(|(index, _)| index)
            .collect()
    } else {
        vec![index]
    };
    Target::Items { file, indices }
}

/// Every place that names the target, declarations included, in `files`:
/// the simple names only (`m::f` gives the range of `f`), sorted.
pub fn references(
    db: &dyn Db,
    workspace: Workspace,
    files: &[SourceFile],
    target: &Target,
) -> Vec<(SourceFile, Range<usize>)> {
    let mut found = Vec::new();
    match target {
        Target::Local { file, name_range } => {
            found.push((*file, name_range.clone()));
            for reference in &file_names(db, workspace, *file).references {
                if let Ok(Definition::Local {
                    name_range: declared,
                    ..
                }) = &reference.resolution
                    && declared == name_range
                {
                    found.push((*file, simple_part(&reference.name, &reference.range)));
                }
            }
        }
        Target::Items { file, indices } => {
            for index in indices {
                found.push((*file, item_name_range(db, *file, *index)));
            }
            for &other in files {
                for reference in &file_names(db, workspace, other).references {
                    if let Ok(Definition::Item {
                        file: declared,
                        index,
                    }) = &reference.resolution
                        && declared == file
                        && indices.contains(index)
                    {
                        found.push((other, simple_part(&reference.name, &reference.range)));
                    }
                }
                found.extend(
                    imported_names(db, workspace, other, *file, indices)
                        .map(|range| (other, range)),
                );
            }
        }
    }
    found.sort_by_key(|(file, range)| (format!("{file:?}"), range.start));
    found.dedup();
    found
}

/// The names of `file`'s imports (`import ::m::name;`, `using ::m import
/// name;`, section 15.1) that bring in one of the items `indices` of
/// `declared`, directly or through a module that re-exports them.
fn imported_names<'a>(
    db: &'a dyn Db,
    workspace: Workspace,
    file: SourceFile,
    declared: SourceFile,
    indices: &'a [usize],
) -> impl Iterator<Item = Range<usize>> + 'a {
    module_imports(db, workspace, file)
        .iter()
        .filter_map(move |import| {
            let Ok(ModuleRef::File(target)) = import.target else {
                return None;
            };
            let ImportedNames::Names(names) = &import.names else {
                return None;
            };
            let exports = module_exports(db, workspace, target);
            Some(
                names
                    .iter()
                    .filter(move |(name, _)| {
                        exports.names.get(name).is_some_and(|declarations| {
                            declarations.iter().any(|exported| {
                                exported.origin == declared && indices.contains(&exported.item)
                            })
                        })
                    })
                    .map(|(_, range)| range.clone()),
            )
        })
        .flatten()
}

/// The range of the last segment of a possibly qualified name.
fn simple_part(name: &str, range: &Range<usize>) -> Range<usize> {
    let simple = name.rsplit("::").next().unwrap_or(name);
    range.end - simple.len()..range.end
}

/// Why a rename is refused, if it is: the target is a standard module's,
/// the new name is no identifier or a reserved word, or it would clash
/// with a declaration of the same scope.
pub fn rename_problem(
    db: &dyn Db,
    workspace: Workspace,
    target: &Target,
    new_name: &str,
) -> Option<String> {
    if crate::modules::standard_module(db, workspace, target.file()).is_some() {
        return Some("the standard modules' declarations cannot be renamed".to_string());
    }
    let is_identifier = new_name
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && new_name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !is_identifier {
        return Some(format!("`{new_name}` is not an MDL identifier"));
    }
    // A keyword does not parse as a name; a word reserved for the future
    // parses but is reported.
    let probe_text = format!("mdl 1.4;\nconst int {new_name} = 1;\n");
    let probe = crate::syntax::parse(&probe_text);
    if !crate::syntax::syntax_diagnostics(&probe, &probe_text).is_empty() {
        return Some(format!(
            "`{new_name}` is a reserved word of MDL (section 5.6)"
        ));
    }
    match target {
        Target::Items { file, .. } => module_items(db, *file)
            .named(new_name)
            .next()
            .map(|_| format!("the module already declares `{new_name}`")),
        Target::Local { file, name_range } => {
            let names = file_names(db, workspace, *file);
            let scope = names
                .locals
                .iter()
                .find(|local| local.name_range == *name_range)
                .map(|local| local.scope.clone())?;
            names
                .locals
                .iter()
                .any(|local| local.name == new_name && local.scope == scope)
                .then(|| format!("`{new_name}` is declared in the same scope already"))
        }
    }
}
