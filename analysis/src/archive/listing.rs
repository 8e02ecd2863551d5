//! An archive opened in the analysis: its manifest and modules as files,
//! and the diagnostics that need the workspace around it (24.1.3, 24.2.2).

use crate::FileId;
use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::input::{SourceFile, Workspace};

use super::ArchiveProblem;

/// An opened archive: its manifest and modules as files of the analysis.
#[derive(Clone, Debug)]
pub struct ArchiveListing {
    /// The index of its search root among the host's roots.
    pub root: usize,
    pub name: String,
    pub manifest: FileId,
    /// The modules by canonical path, as the search root lists them.
    pub modules: Vec<(String, FileId)>,
    /// Container rule violations found while opening it.
    pub problems: Vec<ArchiveProblem>,
}

/// The archive's problems: container rules, the manifest against the
/// modules, and modules that the search root also holds outside the
/// archive (24.1.3). All are located in the manifest.
pub fn listing_diagnostics(
    db: &dyn Db,
    workspace: Workspace,
    archive: &ArchiveListing,
) -> Vec<Diagnostic> {
    let mut diagnostics: Vec<Diagnostic> = archive
        .problems
        .iter()
        .map(|problem| Diagnostic {
            code: problem.code,
            severity: problem.severity,
            message: problem.message.clone(),
            range: 0..0,
            related: Vec::new(),
        })
        .collect();
    let modules: Vec<SourceFile> = archive.modules.iter().map(|(_, file)| *file).collect();
    diagnostics.extend(
        super::manifest_diagnostics(db, workspace, archive.manifest, modules)
            .iter()
            .cloned(),
    );
    // Host roots come after the standard modules' root.
    if let Some(root) = workspace.roots(db).get(archive.root + 1) {
        for (canonical, file) in &archive.modules {
            if root
                .files
                .get(canonical)
                .is_some_and(|listed| listed != file)
            {
                diagnostics.push(Diagnostic::error(
                    "archive-duplicate-content",
                    0..0,
                    format!("the search root holds `{canonical}` beside the archive that contains it; an archive's contents must not be duplicated in its search root (MDL 1.4 section 24.1.3)"),
                ));
            }
        }
    }
    diagnostics
}

/// Warnings for the archive's dependencies that the installed archives
/// do not satisfy (24.2.2): a dependency `name 1.2.3` needs an archive
/// `name.mdr` of a compatible version (the same major version, and not
/// older).
pub fn dependency_diagnostics(
    db: &dyn Db,
    workspace: Workspace,
    archive: &ArchiveListing,
    installed: &[ArchiveListing],
) -> Vec<Diagnostic> {
    let version_of = |listing: &ArchiveListing| -> Option<semver::Version> {
        let (fields, _) = super::parse_manifest(listing.manifest.text(db));
        fields
            .iter()
            .find(|field| field.key == "version")
            .and_then(|field| semver::Version::parse(&field.value).ok())
    };
    let (fields, _) = super::parse_manifest(archive.manifest.text(db));
    let mut diagnostics = Vec::new();
    for field in fields.iter().filter(|field| field.key == "dependency") {
        let Some((name, required)) = field.value.split_once(' ') else {
            continue;
        };
        let Ok(requirement) = semver::VersionReq::parse(&format!("^{required}")) else {
            continue;
        };
        let found = installed
            .iter()
            .find(|other| other.name.strip_suffix(".mdr") == Some(name));
        let message = match found.map(version_of) {
            None => format!(
                "the dependency `{name}` is not installed: no search root holds `{name}.mdr` (MDL 1.4 section 24.2.2)"
            ),
            Some(Some(version)) if requirement.matches(&version) => continue,
            Some(Some(version)) => format!(
                "the dependency `{name}` needs version {required} or a later compatible one, and the installed archive is {version} (MDL 1.4 section 24.2.2)"
            ),
            Some(None) => format!(
                "the installed `{name}.mdr` has no valid version to compare with {required}"
            ),
        };
        diagnostics.push(Diagnostic::warning(
            "archive-dependency",
            field.value_range.clone(),
            message,
        ));
    }
    // Section 24.2.2: "a warning ... if dependencies are detected that
    // are missing in the manifest": a module of this archive imports
    // one of another archive that no `dependency` names.
    let declared: Vec<&str> = fields
        .iter()
        .filter(|field| field.key == "dependency")
        .filter_map(|field| field.value.split_once(' ').map(|(name, _)| name))
        .collect();
    let mut reported = Vec::new();
    for (_, module) in &archive.modules {
        for import in crate::modules::module_imports(db, workspace, *module) {
            let Ok(crate::modules::ModuleRef::File(target)) = import.target else {
                continue;
            };
            let Some(other) = installed.iter().find(|other| {
                other.name != archive.name && other.modules.iter().any(|(_, id)| *id == target)
            }) else {
                continue;
            };
            let name = other.name.trim_end_matches(".mdr");
            if declared.contains(&name) || reported.contains(&name) {
                continue;
            }
            reported.push(name);
            diagnostics.push(Diagnostic::warning(
                "archive-dependency",
                0..0,
                format!(
                    "modules of this archive import `{}` from `{name}.mdr`, but the manifest declares no `dependency` on `{name}` (MDL 1.4 section 24.2.2)",
                    import.path
                ),
            ));
        }
    }
    diagnostics
}
