//! Unused imports (section 15.1): an import declaration, or one name of a
//! multi-name `import a::x, b::y;` or `using m import a, b;`, that brings
//! nothing into scope that the module uses. A hint, tagged unnecessary by
//! the server, with the text to delete for a quick fix.
//!
//! An import is used when a name the module uses (anywhere: bodies,
//! parameter types and defaults, annotations, return types, struct fields,
//! enum values) could come through it: `m::x` through the imports of `m`
//! that bring `x`, and an unqualified `x` through the `using` imports that
//! bring it, unless a local or the module's own declaration of `x` is meant.
//! Every import that brings a used name counts (two imports that bring the
//! same overloads are both used). Never reported: `export` imports
//! (re-exports, section 15.2), imports that do not resolve (they have their
//! error), and modules with syntax errors (names in broken code are not
//! resolved). Conservatively, a misspelt `m::y` that `m` does not declare
//! uses every `m::*` of the module, an unknown unqualified name uses every
//! `using m import *`, and the names in `anno::enable_if` conditions
//! (section 18) use the imports that bring them.

use crate::syntax::{NodeExt, field, kind};
use std::ops::Range;

use crate::db::Db;
use crate::diagnostic::{Diagnostic, Fix};
use std::collections::BTreeSet;

use crate::hir::resolve::{Definition, Unresolved, unit_names};
use crate::input::{SourceFile, Workspace};
use crate::modules::{Import, ImportedNames, ModuleRef, module_exports, module_imports};
use crate::syntax::parse_file;
use crate::syntax::units::{Unit, file_units, unit_tree};

/// An unused import or imported name.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct UnusedImport {
    /// What the diagnostic covers: the declaration, or the one name.
    pub range: Range<usize>,
    /// What to delete to remove it: the declaration with its line when
    /// nothing else is on that line, or the name with its comma.
    pub removal: Range<usize>,
    pub message: String,
}

/// The unused imports of a file, in source order.
#[salsa::tracked(returns(ref))]
pub fn unused_imports(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<UnusedImport> {
    let tree = &parse_file(db, file).tree;
    if tree.root_node().has_error()
        || crate::modules::standard_module(db, workspace, file).is_some()
    {
        return Vec::new();
    }
    let text = file.text(db);
    let imports = module_imports(db, workspace, file);
    // Per import, per part (one for `*`, else one per listed name).
    let mut used: Vec<Vec<bool>> = imports
        .iter()
        .map(|import| match &import.names {
            ImportedNames::All => vec![false],
            ImportedNames::Names(names) => vec![false; names.len()],
        })
        .collect();
    let mut mark = |qualifier: &str, simple: &str, how: Use| {
        for (import, used) in imports.iter().zip(used.iter_mut()) {
            let Ok(target) = import.target else {
                continue;
            };
            let form = if qualifier.is_empty() {
                import.unqualified
            } else {
                import.path.qualifier() == qualifier
            };
            if !form {
                continue;
            }
            match (&import.names, how) {
                (ImportedNames::All, Use::Resolved) => {
                    if exports(db, workspace, target, simple) {
                        used[0] = true;
                    }
                }
                (ImportedNames::All, Use::Unresolved) => used[0] = true,
                (ImportedNames::Names(_), Use::Unresolved) => {}
                (ImportedNames::Names(names), Use::Resolved) => {
                    for (index, (listed, _)) in names.iter().enumerate() {
                        if listed == simple || is_value_of(db, workspace, import, listed, simple) {
                            used[index] = true;
                        }
                    }
                }
            }
        }
    };
    // Per declaration, so that an edit inside one body (which keeps the
    // names it uses) leaves this result as it was.
    for unit in file_units(db, file) {
        for (qualifier, simple, how) in unit_name_uses(db, workspace, *unit) {
            mark(qualifier, simple, *how);
        }
    }

    let mut found = Vec::new();
    let mut at = 0;
    while at < imports.len() {
        // The imports of one declaration (`import a::x, b::y;`) are adjacent.
        let declaration = imports[at].declaration_range.clone();
        let end = at
            + imports[at..]
                .iter()
                .take_while(|import| import.declaration_range == declaration)
                .count();
        let group = &imports[at..end];
        let group_used = &used[at..end];
        at = end;
        if group.iter().any(|import| import.exported) {
            continue;
        }
        // Each part: its range, and whether it may be reported.
        let mut parts: Vec<(Range<usize>, bool)> = Vec::new();
        for (import, used) in group.iter().zip(group_used) {
            let eligible = match import.target {
                Ok(ModuleRef::File(target)) => target != file,
                Ok(ModuleRef::Standard(_)) => true,
                Err(_) => false,
            };
            match &import.names {
                ImportedNames::Names(names) if import.unqualified => {
                    for ((_, range), used) in names.iter().zip(used) {
                        parts.push((range.clone(), eligible && !used));
                    }
                }
                _ => parts.push((qualified_import_range(tree, import), eligible && !used[0])),
            }
        }
        if parts.iter().all(|(_, unused)| *unused) {
            let message = match parts.as_slice() {
                [(range, _)] => format!(
                    "`{}` is imported but nothing in this module uses it (MDL 1.4 section 15.1)",
                    &text[range.clone()]
                ),
                _ => "nothing in this module uses the names this declaration imports (MDL 1.4 section 15.1)"
                    .to_string(),
            };
            found.push(UnusedImport {
                range: declaration.clone(),
                removal: declaration_removal(text, &declaration),
                message,
            });
            continue;
        }
        for (range, unused) in parts {
            if unused {
                found.push(UnusedImport {
                    message: format!(
                        "`{}` is imported but nothing in this module uses it (MDL 1.4 section 15.1)",
                        &text[range.clone()]
                    ),
                    removal: list_item_removal(text, &range),
                    range,
                });
            }
        }
    }
    found
}

/// The fix of the `unused-import` hint reported at `range`: the
/// declaration, or the name of its list, removed with its separator.
pub(crate) fn unused_import_fixes(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    range: Range<usize>,
) -> Vec<Fix> {
    let text = file.text(db);
    unused_imports(db, workspace, file)
        .iter()
        .filter(|unused| unused.range == range)
        .map(|unused| Fix {
            title: format!(
                "Remove the unused import `{}`",
                text.get(range.clone()).unwrap_or_default().trim()
            ),
            edits: vec![(unused.removal.clone(), String::new())],
        })
        .collect()
}

/// Every unused import of the file removed at once, when there are
/// several and their removals do not overlap.
pub(crate) fn remove_all_unused_imports(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
) -> Option<Fix> {
    let unused = unused_imports(db, workspace, file);
    let disjoint = unused
        .windows(2)
        .all(|pair| pair[0].removal.end <= pair[1].removal.start);
    (unused.len() > 1 && disjoint).then(|| Fix {
        title: format!("Remove all {} unused imports", unused.len()),
        edits: unused
            .iter()
            .map(|unused| (unused.removal.clone(), String::new()))
            .collect(),
    })
}

/// The `unused-import` hints of a file.
pub fn check(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<Diagnostic> {
    unused_imports(db, workspace, file)
        .iter()
        .map(|unused| Diagnostic::hint("unused-import", unused.range.clone(), &unused.message))
        .collect()
}

/// The names that one declaration uses that an import could bring:
/// (qualifier, simple name, how), each once.
#[salsa::tracked(returns(ref))]
fn unit_name_uses<'db>(
    db: &'db dyn Db,
    workspace: Workspace,
    unit: Unit<'db>,
) -> BTreeSet<(String, String, Use)> {
    let file = *unit.file(db);
    let mut uses = BTreeSet::new();
    for reference in &unit_names(db, workspace, unit).references {
        let how = match &reference.resolution {
            Ok(Definition::Local { .. }) => continue,
            Ok(Definition::Item { file: origin, .. }) if *origin == file => continue,
            Ok(_) => Use::Resolved,
            Err(Unresolved::NotInModule { .. } | Unresolved::Unknown) => Use::Unresolved,
            Err(_) => continue,
        };
        let (qualifier, simple) = split_name(&reference.name);
        uses.insert((qualifier, simple, how));
    }
    let parsed = unit_tree(db, unit);
    for (qualifier, simple) in enable_if_names(&parsed.tree, unit.text(db)) {
        uses.insert((qualifier, simple, Use::Resolved));
    }
    uses
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum Use {
    /// The name resolved to an imported declaration.
    Resolved,
    /// The name did not resolve: any wildcard import might be meant.
    Unresolved,
}

/// `::a::m::x` as (`a::m`, `x`); `x` and `::x` have no qualifier.
fn split_name(name: &str) -> (String, String) {
    let segments: Vec<&str> = name
        .split("::")
        .map(|segment| segment.trim().trim_matches('\''))
        .collect();
    let (simple, qualifier) = segments.split_last().unwrap_or((&"", &[]));
    let qualifier: Vec<&str> = qualifier
        .iter()
        .copied()
        .skip_while(|segment| segment.is_empty())
        .collect();
    (qualifier.join("::"), simple.to_string())
}

/// Whether the module declares or re-exports `name` (or may: a module
/// whose declarations are not all known).
fn exports(db: &dyn Db, workspace: Workspace, target: ModuleRef, name: &str) -> bool {
    match target {
        ModuleRef::Standard(_) => true,
        ModuleRef::File(target) => {
            let exports = module_exports(db, workspace, target);
            !exports.complete || exports.names.contains_key(name)
        }
    }
}

/// Whether `name` is a value of the enum `listed` that the import names
/// (importing an enum type imports its values).
fn is_value_of(
    db: &dyn Db,
    workspace: Workspace,
    import: &Import,
    listed: &str,
    name: &str,
) -> bool {
    let Ok(ModuleRef::File(target)) = import.target else {
        return false;
    };
    let exports = module_exports(db, workspace, target);
    exports.names.get(name).is_some_and(|declarations| {
        declarations.iter().any(|declaration| {
            let items = &crate::hir::module_items(db, declaration.origin).items;
            items[declaration.item]
                .parent
                .is_some_and(|parent| items[parent].name == listed)
        })
    })
}

/// The names in the string arguments of `enable_if` annotations, as
/// (qualifier, simple name): the conditions are MDL expressions.
fn enable_if_names(tree: &tree_sitter::Tree, text: &str) -> Vec<(String, String)> {
    let mut names = Vec::new();
    crate::syntax::preorder(tree, |node| {
        if node.node_kind() == kind::ANNOTATION
            && node
                .field(field::NAME)
                .is_some_and(|name| text[name.byte_range()].ends_with("enable_if"))
            && let Some(arguments) = node.field(field::ARGUMENTS)
        {
            let condition = &text[arguments.byte_range()];
            let mut rest = condition;
            while let Some(start) =
                rest.find(|c: char| c.is_ascii_alphabetic() || c == '_' || c == ':')
            {
                let word_len = rest[start..]
                    .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == ':'))
                    .unwrap_or(rest.len() - start);
                let word = &rest[start..start + word_len];
                names.push(split_name(word));
                rest = &rest[start + word_len..];
            }
            return false;
        }
        true
    });
    names
}

/// The range of the `qualified_import` of an import declaration.
fn qualified_import_range(tree: &tree_sitter::Tree, import: &Import) -> Range<usize> {
    let root = tree.root_node();
    root.descendant_for_byte_range(import.path_range.start, import.path_range.start)
        .and_then(|node| {
            crate::syntax::ancestors(root, node)
                .into_iter()
                .rev()
                .find(|n| n.node_kind() == kind::QUALIFIED_IMPORT)
        })
        .map_or(import.path_range.clone(), |node| node.byte_range())
}

/// A whole declaration: with its line when nothing else is on it, else
/// with the blanks after it.
pub(crate) fn declaration_removal(text: &str, range: &Range<usize>) -> Range<usize> {
    let line_start = text[..range.start].rfind('\n').map_or(0, |at| at + 1);
    let after = &text[range.end..];
    let newline = after.find('\n');
    let rest = &after[..newline.unwrap_or(after.len())];
    if text[line_start..range.start].trim().is_empty() && rest.trim().is_empty() {
        return line_start..range.end + newline.map_or(after.len(), |at| at + 1);
    }
    let blanks = rest.len() - rest.trim_start_matches([' ', '\t']).len();
    range.start..range.end + blanks
}

/// One name of a list: with the comma after it (and the blanks after
/// that), or for the last one with the comma before it.
pub(crate) fn list_item_removal(text: &str, range: &Range<usize>) -> Range<usize> {
    let after = &text[range.end..];
    let blanks = after.len() - after.trim_start().len();
    if let Some(after_comma) = after[blanks..].strip_prefix(',') {
        let spaces = after_comma.len() - after_comma.trim_start_matches([' ', '\t']).len();
        return range.start..range.end + blanks + 1 + spaces;
    }
    let before = text[..range.start].trim_end();
    match before.strip_suffix(',') {
        Some(kept) => kept.len()..range.end,
        None => range.clone(),
    }
}
