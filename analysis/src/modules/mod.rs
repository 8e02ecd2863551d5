//! Modules and packages (sections 2.2 and 15): where each file sits on the
//! search paths, what its import declarations name, and which module each
//! import resolves to.

mod exports;
pub mod file_resolution;
mod import_path;
mod imports;

pub use exports::{Exported, ModuleExports, module_exports};
pub use import_path::{ImportPath, PathPrefix};
pub use imports::{Import, ImportError, ImportedNames, ModuleRef, import_brings, module_imports};

use std::collections::HashMap;

use crate::db::Db;
use crate::input::{SourceFile, Workspace};
use file_resolution::FileListing;

/// The name of the search root that holds the standard modules; it comes
/// first, though imports find the standard modules by name anyway.
pub const STANDARD_ROOT_NAME: &str = "<standard modules>";

/// The standard modules of section 16. An import that names one of them
/// always refers to it, whatever the search paths hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum StdModule {
    Std,
    Limits,
    Anno,
    State,
    Math,
    Tex,
    Debug,
    Df,
    /// Scene data lookup, added after MDL 1.4.
    Scene,
    /// `::nvidia::baking`: not of the specification, but built into
    /// NVIDIA's MDL SDK beside `::anno` and `::df`, and imported by the
    /// materials it ships.
    NvidiaBaking,
}

impl StdModule {
    pub const ALL: [StdModule; 10] = [
        StdModule::Std,
        StdModule::Limits,
        StdModule::Anno,
        StdModule::State,
        StdModule::Math,
        StdModule::Tex,
        StdModule::Debug,
        StdModule::Df,
        StdModule::Scene,
        StdModule::NvidiaBaking,
    ];

    pub fn name(self) -> &'static str {
        match self {
            StdModule::Std => "std",
            StdModule::Limits => "limits",
            StdModule::Anno => "anno",
            StdModule::State => "state",
            StdModule::Math => "math",
            StdModule::Tex => "tex",
            StdModule::Debug => "debug",
            StdModule::Df => "df",
            StdModule::Scene => "scene",
            StdModule::NvidiaBaking => "nvidia::baking",
        }
    }

    /// The module's canonical path in the standard root: `/df.mdl`,
    /// `/nvidia/baking.mdl`.
    pub fn canonical_path(self) -> String {
        format!("/{}.mdl", self.name().replace("::", "/"))
    }

    pub fn from_name(name: &str) -> Option<StdModule> {
        StdModule::ALL
            .into_iter()
            .find(|module| module.name() == name)
    }

    /// When a later MDL version added a standard annotation (section 26
    /// lists what 1.4 added). Functions say so with an `added_in`
    /// annotation in the module source, but annotations on annotation
    /// declarations are newer syntax than MDL 1.4, so these are listed here.
    pub fn annotation_added_in(self, name: &str) -> Option<crate::syntax::MdlVersion> {
        match (self, name) {
            (StdModule::Anno, "ui_order" | "enable_if" | "thumbnail" | "usage") => {
                Some(crate::syntax::MdlVersion::V1_4)
            }
            _ => None,
        }
    }

    /// Whether the constant's value is the renderer's to choose (sections
    /// 6.11 and 19.1): the source gives it some value so that it has a type,
    /// but constant evaluation must not rely on that value, or a module
    /// written for another renderer's value would get false errors.
    pub fn constant_is_implementation_defined(self, name: &str) -> bool {
        matches!(
            (self, name),
            (StdModule::State, "WAVELENGTH_BASE_MAX")
                | (StdModule::Limits, "WAVELENGTH_MIN" | "WAVELENGTH_MAX")
        )
    }

    /// The module's MDL source, written from the specification; `None`
    /// for `scene`, which came after MDL 1.4.
    pub fn source(self) -> Option<&'static str> {
        Some(match self {
            StdModule::Std => include_str!("../../std/std.mdl"),
            StdModule::Limits => include_str!("../../std/limits.mdl"),
            StdModule::Anno => include_str!("../../std/anno.mdl"),
            StdModule::State => include_str!("../../std/state.mdl"),
            StdModule::Math => include_str!("../../std/math.mdl"),
            StdModule::Tex => include_str!("../../std/tex.mdl"),
            StdModule::Debug => include_str!("../../std/debug.mdl"),
            StdModule::Df => include_str!("../../std/df.mdl"),
            StdModule::NvidiaBaking => include_str!("../../std/nvidia/baking.mdl"),
            StdModule::Scene => return None,
        })
    }
}

/// Where a file sits: its search root (an index into the workspace's
/// roots) and its canonical path below it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct FileLocation {
    pub root: usize,
    pub canonical: String,
}

impl FileLocation {
    /// The directory of the file as a canonical path with a trailing slash.
    pub fn directory(&self) -> &str {
        &self.canonical[..=self.canonical.rfind('/').unwrap_or(0)]
    }

    /// The module's fully qualified name, `::a::b::m` for `/a/b/m.mdl`.
    pub fn module_name(&self) -> String {
        let without_extension = self
            .canonical
            .strip_suffix(".mdl")
            .unwrap_or(&self.canonical);
        without_extension.replace('/', "::")
    }
}

/// Where every file of the workspace sits. The first root that lists a
/// file wins, as in file resolution.
#[salsa::tracked(returns(ref))]
pub fn file_locations(db: &dyn Db, workspace: Workspace) -> HashMap<SourceFile, FileLocation> {
    let mut locations = HashMap::new();
    for (root, search_root) in workspace.roots(db).iter().enumerate() {
        for (canonical, file) in &search_root.files {
            locations.entry(*file).or_insert_with(|| FileLocation {
                root,
                canonical: canonical.clone(),
            });
        }
    }
    locations
}

pub fn file_location(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Option<&FileLocation> {
    file_locations(db, workspace).get(&file)
}

/// The standard module that `file` is, if it is one (in the standard root
/// that `AnalysisHost` puts first).
pub fn standard_module(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Option<StdModule> {
    let location = file_location(db, workspace, file)?;
    if workspace.roots(db)[location.root].name != STANDARD_ROOT_NAME {
        return None;
    }
    StdModule::ALL
        .into_iter()
        .find(|module| module.canonical_path() == location.canonical)
}

/// The workspace's search roots seen as a [`FileListing`].
pub(crate) struct WorkspaceListing<'db> {
    pub roots: &'db [crate::input::SearchRoot],
}

impl FileListing for WorkspaceListing<'_> {
    fn root_count(&self) -> usize {
        self.roots.len()
    }

    fn contains(&self, root: usize, canonical: &str) -> bool {
        self.roots[root].files.contains_key(canonical)
    }
}

/// The file of the module `name` (`a::b` or `::a::b`) on the search roots,
/// the first root's where several have it.
pub fn module_file(db: &dyn Db, workspace: Workspace, name: &str) -> Option<SourceFile> {
    let wanted = format!("::{}", name.trim_start_matches("::"));
    file_locations(db, workspace)
        .iter()
        .filter(|(_, location)| location.module_name() == wanted)
        .min_by_key(|(_, location)| location.root)
        .map(|(file, _)| *file)
}

/// The modules on the search paths (the standard ones included) that
/// export a declaration of that name, by qualified name, sorted.
pub fn modules_exporting(db: &dyn Db, workspace: Workspace, name: &str) -> Vec<String> {
    let mut found: Vec<String> = file_locations(db, workspace)
        .iter()
        .filter(|(file, location)| {
            location.canonical.ends_with(".mdl")
                && module_exports(db, workspace, **file)
                    .names
                    .contains_key(name)
        })
        .map(|(_, location)| location.module_name())
        .collect();
    found.sort();
    found.dedup();
    found
}
