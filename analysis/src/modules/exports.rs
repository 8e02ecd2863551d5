//! What a module exports (section 15.2): its own declarations marked
//! `export`, and the names it re-exports with `export using ... import`.

use std::collections::BTreeMap;

use super::{ImportedNames, ModuleRef, module_imports};
use crate::db::Db;
use crate::hir::{ItemKind, module_items};
use crate::input::{SourceFile, Workspace};

/// A declaration as seen through an export: where it is declared.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Exported {
    pub origin: SourceFile,
    /// Index into the origin's [`crate::hir::ModuleItems`].
    pub item: usize,
    pub kind: ItemKind,
}

#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct ModuleExports {
    pub names: BTreeMap<String, Vec<Exported>>,
    /// False when a re-export comes from a module whose exports are not
    /// known (a standard module, or one that did not resolve): then a name
    /// missing from `names` may still be exported.
    pub complete: bool,
}

#[salsa::tracked(returns(ref), cycle_initial = |_, _, _, _, _| ModuleExports::default())]
pub fn module_exports(db: &dyn Db, workspace: Workspace, file: SourceFile) -> ModuleExports {
    let mut exports = ModuleExports {
        names: BTreeMap::new(),
        complete: true,
    };
    for (index, item) in module_items(db, file).items.iter().enumerate() {
        if item.exported {
            exports
                .names
                .entry(item.name.clone())
                .or_default()
                .push(Exported {
                    origin: file,
                    item: index,
                    kind: item.kind,
                });
        }
    }
    for import in module_imports(db, workspace, file) {
        if !(import.exported && import.unqualified) {
            continue;
        }
        let Ok(ModuleRef::File(target)) = import.target else {
            exports.complete = false;
            continue;
        };
        let target_exports = module_exports(db, workspace, target);
        exports.complete &= target_exports.complete;
        let mut add = |name: &String, declarations: &Vec<Exported>| {
            let entry = exports.names.entry(name.clone()).or_default();
            for declaration in declarations {
                if !entry.contains(declaration) {
                    entry.push(declaration.clone());
                }
            }
        };
        match &import.names {
            ImportedNames::All => target_exports
                .names
                .iter()
                .for_each(|(name, decls)| add(name, decls)),
            ImportedNames::Names(_) => {
                for (name, declarations) in &target_exports.names {
                    if super::import_brings(db, workspace, import, name) {
                        add(name, declarations);
                    }
                }
            }
        }
    }
    exports
}
