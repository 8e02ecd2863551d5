//! Import declarations (section 15.1) and what they resolve to.

use crate::syntax::{NodeExt, field, kind};
use std::ops::Range;

use super::file_resolution::{CurrentModule, FileResolutionError, resolve_file_path};
use super::import_path::{ImportPath, PathPrefix, path_parts};
use super::{StdModule, WorkspaceListing, file_location};
use crate::db::Db;
use crate::input::{SourceFile, Workspace};
use crate::syntax::parse_file;

/// A module an import can refer to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModuleRef {
    Standard(StdModule),
    File(SourceFile),
}

/// What an import brings in from its module.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum ImportedNames {
    /// `m::*` or `using m import *`.
    All,
    /// `m::a`, or `using m import a, b`, with the names' ranges.
    Names(Vec<(String, Range<usize>)>),
}

/// One imported module: a `qualified_import` of an import declaration, or
/// a using declaration.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Import {
    /// The range of the module's package path in the importing file.
    pub path_range: Range<usize>,
    /// The range of the whole declaration.
    pub declaration_range: Range<usize>,
    pub path: ImportPath,
    pub names: ImportedNames,
    /// `using ... import`: the names become usable unqualified.
    pub unqualified: bool,
    /// `export using ... import`.
    pub exported: bool,
    pub target: Result<ModuleRef, ImportError>,
}

/// Why an import does not name a module.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum ImportError {
    /// `import m;`: a qualified import needs `m::*` or `m::name`.
    NoDeclarationNamed,
    /// The file path could not be resolved (section 2.2).
    Unresolved(FileResolutionError),
}

/// The imports of a file in source order, each resolved. Only the search
/// root listing and the file's own syntax are read, so editing another
/// file's text leaves this untouched.
#[salsa::tracked(returns(ref))]
pub fn module_imports(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<Import> {
    let text = file.text(db);
    let tree = &parse_file(db, file).tree;
    let location = file_location(db, workspace, file);
    let listing = WorkspaceListing {
        roots: workspace.roots(db),
    };
    let current = location.map(|location| CurrentModule {
        root: location.root,
        directory: location.directory(),
    });
    let resolve = |path: &ImportPath| -> Result<ModuleRef, ImportError> {
        if matches!(path.prefix, PathPrefix::Weak | PathPrefix::Absolute)
            && let Some(module) = StdModule::from_name(&path.segments.join("::"))
        {
            return Ok(standard_module_file(listing.roots, module)
                .map_or(ModuleRef::Standard(module), ModuleRef::File));
        }
        let resolved = resolve_file_path(&listing, current, &path.file_path())
            .map_err(ImportError::Unresolved)?;
        Ok(ModuleRef::File(
            listing.roots[resolved.root].files[&resolved.canonical],
        ))
    };

    let mut imports = Vec::new();
    let root = tree.root_node();
    let mut cursor = root.walk();
    for item in root.named_children(&mut cursor) {
        match item.node_kind() {
            kind::IMPORT_DECLARATION => {
                let mut item_cursor = item.walk();
                for qualified in item
                    .named_children(&mut item_cursor)
                    .filter(|n| n.node_kind() == kind::QUALIFIED_IMPORT)
                {
                    let (prefix, mut parts) = path_parts(qualified, text);
                    let Some((last, last_range)) = parts.pop() else {
                        continue;
                    };
                    let names = match last {
                        None => ImportedNames::All,
                        Some(name) => ImportedNames::Names(vec![(name, last_range.clone())]),
                    };
                    let path = ImportPath {
                        prefix,
                        segments: parts.iter().filter_map(|(name, _)| name.clone()).collect(),
                    };
                    let path_end = parts
                        .last()
                        .map_or(last_range.start, |(_, range)| range.end);
                    let target = if path.segments.is_empty()
                        || parts.iter().any(|(name, _)| name.is_none())
                    {
                        Err(ImportError::NoDeclarationNamed)
                    } else {
                        resolve(&path)
                    };
                    imports.push(Import {
                        path_range: qualified.start_byte()..path_end.max(qualified.start_byte()),
                        declaration_range: item.byte_range(),
                        path,
                        names,
                        unqualified: false,
                        exported: has_export(item),
                        target,
                    });
                }
            }
            kind::USING_DECLARATION => {
                let Some(module) = item.field(field::MODULE) else {
                    continue;
                };
                let (prefix, parts) = path_parts(module, text);
                let path = ImportPath {
                    prefix,
                    segments: parts.into_iter().filter_map(|(name, _)| name).collect(),
                };
                let mut names_cursor = item.walk();
                let names: Vec<(String, Range<usize>)> = item
                    .fields(field::NAME, &mut names_cursor)
                    .map(|name| (text[name.byte_range()].to_string(), name.byte_range()))
                    .collect();
                let target = resolve(&path);
                imports.push(Import {
                    path_range: module.byte_range(),
                    declaration_range: item.byte_range(),
                    names: if names.is_empty() {
                        ImportedNames::All
                    } else {
                        ImportedNames::Names(names)
                    },
                    path,
                    unqualified: true,
                    exported: has_export(item),
                    target,
                });
            }
            _ => {}
        }
    }
    imports
}

/// The source of a standard module, when the workspace carries them as
/// its first root (the host puts them there).
fn standard_module_file(
    roots: &[crate::input::SearchRoot],
    module: StdModule,
) -> Option<SourceFile> {
    let root = roots
        .first()
        .filter(|root| root.name == super::STANDARD_ROOT_NAME)?;
    root.files.get(&module.canonical_path()).copied()
}

/// Whether the import makes `name` accessible: everything for `*`, else
/// the names it lists and the values of the enums among them (importing
/// an enum type imports its values, as the MDL SDK's modules rely on).
pub fn import_brings(db: &dyn Db, workspace: Workspace, import: &Import, name: &str) -> bool {
    let ImportedNames::Names(names) = &import.names else {
        return true;
    };
    if names.iter().any(|(listed, _)| listed == name) {
        return true;
    }
    let Ok(ModuleRef::File(target)) = import.target else {
        return false;
    };
    let exports = super::module_exports(db, workspace, target);
    let Some(declarations) = exports.names.get(name) else {
        return false;
    };
    declarations.iter().any(|declaration| {
        let items = &crate::hir::module_items(db, declaration.origin).items;
        items[declaration.item].parent.is_some_and(|parent| {
            names
                .iter()
                .any(|(listed, _)| *listed == items[parent].name)
        })
    })
}

fn has_export(declaration: tree_sitter::Node) -> bool {
    declaration
        .child(0)
        .is_some_and(|first| first.node_kind() == kind::EXPORT_KEYWORD)
}
