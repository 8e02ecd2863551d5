//! The workspace of a command-line tool: search roots from the command
//! line (`-I`), the environment (`MDL_SYSTEM_PATH`, `MDL_USER_PATH`) and
//! the named paths, listed on disk, with only the named modules and what
//! they import read into the analysis.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use mdl_analysis::{AnalysisHost, Diagnostic, FileId};

use crate::files;

/// What a tool was asked to look at.
pub struct LoadOptions {
    /// `-I` directories, in order.
    pub include: Vec<PathBuf>,
    /// Files, directories and archives named on the command line.
    pub paths: Vec<PathBuf>,
}

/// A file loaded from disk: where it is, how to name it in output.
pub struct LoadedFile {
    pub id: FileId,
    pub display: String,
}

pub struct Workspace {
    pub host: AnalysisHost,
    pub files: HashMap<PathBuf, LoadedFile>,
    /// The files to report, in the order the command line named them.
    pub reported: Vec<PathBuf>,
    /// The diagnostics of the archives under the named paths, each with
    /// the file (a MANIFEST) it is located in.
    pub archive_findings: Vec<(LoadedFile, Diagnostic)>,
    /// Modules listed but not read yet: no import has reached them.
    unread: HashMap<FileId, PathBuf>,
    /// The resources by root, as the analysis has them (heads read only
    /// for those referenced), and where each lies.
    resources: Vec<BTreeMap<String, mdl_analysis::input::ResourceFile>>,
    /// Where each listed resource lies, by the index of its search root
    /// among the host's roots (the standard modules' not counted) and its
    /// canonical path.
    pub resource_paths: HashMap<(usize, String), PathBuf>,
}

impl Workspace {
    /// Where a file of the workspace lies on disk, and how output names it.
    pub fn loaded(&self, file: FileId) -> Option<(&Path, &LoadedFile)> {
        self.files
            .iter()
            .find(|(_, loaded)| loaded.id == file)
            .map(|(path, loaded)| (path.as_path(), loaded))
    }

    /// The module a tool names: a file (loaded with the workspace), or a
    /// qualified name (`::nvidia::core_definitions`) on the search roots;
    /// read with what it imports.
    pub fn module(&mut self, named: &str) -> Result<FileId, String> {
        let file = if is_module_name(named) {
            self.host.module_file(named).ok_or_else(|| {
                format!("no search path holds the module `{named}` (give search paths with -I)")
            })?
        } else {
            let path = std::fs::canonicalize(named)
                .map_err(|error| format!("cannot read {named}: {error}"))?;
            self.files
                .get(&path)
                .map(|file| file.id)
                .ok_or_else(|| format!("{named} is not a module of the workspace"))?
        };
        self.reach(vec![file])?;
        Ok(file)
    }

    /// Gives a module the text an editor has for it, unsaved edits
    /// included, and reads what that text imports.
    pub fn set_text(&mut self, path: &Path, text: String) -> Result<(), String> {
        let file = self.file_at(path)?;
        self.unread.remove(&file);
        self.host.set_file_text(file, text);
        self.reach(vec![file])
    }

    /// Gives a module the text of its file again (its editor closed it).
    pub fn reload(&mut self, path: &Path) -> Result<(), String> {
        let file = self.file_at(path)?;
        self.unread.remove(&file);
        self.host.set_file_text(file, read_text(path, false)?);
        self.reach(vec![file])
    }

    fn file_at(&self, path: &Path) -> Result<FileId, String> {
        let canonical = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        self.files
            .get(&canonical)
            .map(|file| file.id)
            .ok_or_else(|| format!("{} lies on none of the search paths", path.display()))
    }

    /// Reads `files`, what they import (transitively) and the resources
    /// those modules reference, where not read already.
    pub fn reach(&mut self, files: Vec<FileId>) -> Result<(), String> {
        let reached = read_imported_modules(&mut self.host, files, &mut self.unread)?;
        read_referenced_resources(
            &mut self.host,
            &reached,
            &mut self.resources,
            &self.resource_paths,
        )
    }
}

/// The search roots in priority order: `-I` directories, then
/// `MDL_SYSTEM_PATH` and `MDL_USER_PATH` (the MDL SDK's convention), then
/// every named directory and the directory of every named file that lies
/// under none of them.
pub fn load(options: &LoadOptions) -> Result<Workspace, String> {
    let mut roots: Vec<PathBuf> = options
        .include
        .iter()
        .map(|root| {
            std::fs::canonicalize(root)
                .map_err(|error| format!("cannot use search path {}: {error}", root.display()))
        })
        .collect::<Result<_, _>>()?;
    // Environment entries often name optional folders: a missing one is
    // noted, not fatal.
    for variable in ["MDL_SYSTEM_PATH", "MDL_USER_PATH"] {
        let Some(value) = std::env::var_os(variable) else {
            continue;
        };
        for entry in std::env::split_paths(&value).filter(|path| !path.as_os_str().is_empty()) {
            match std::fs::canonicalize(&entry) {
                Ok(root) => roots.push(root),
                Err(error) => eprintln!(
                    "note: {variable} entry {} is ignored: {error}",
                    entry.display()
                ),
            }
        }
    }

    let mut reported = Vec::new();
    let mut displays = HashMap::new();
    // Archives are reported when they lie under a named directory or are
    // named themselves.
    let mut archive_scopes: Vec<PathBuf> = Vec::new();
    for named in &options.paths {
        let is_archive = named.extension().is_some_and(|ext| ext == "mdr");
        if named.is_dir() || is_archive {
            let absolute = std::fs::canonicalize(named)
                .map_err(|error| format!("cannot read {}: {error}", named.display()))?;
            let root = if is_archive {
                absolute.parent().map(Path::to_path_buf).unwrap_or_default()
            } else {
                absolute.clone()
            };
            if !roots.iter().any(|known| root.starts_with(known)) {
                roots.push(root);
            }
            displays.insert(absolute.clone(), named.display().to_string());
            archive_scopes.push(absolute);
            if is_archive {
                continue;
            }
        }
        let found = files::expand(named)
            .map_err(|error| format!("cannot read {}: {error}", named.display()))?;
        let named_dir = named.is_dir().then(|| named.clone());
        for path in found {
            let absolute = std::fs::canonicalize(&path)
                .map_err(|error| format!("cannot read {}: {error}", path.display()))?;
            if !roots.iter().any(|root| absolute.starts_with(root)) {
                let own_root = match &named_dir {
                    Some(dir) => std::fs::canonicalize(dir)
                        .map_err(|error| format!("cannot read {}: {error}", dir.display()))?,
                    None => absolute.parent().map(Path::to_path_buf).unwrap_or_default(),
                };
                roots.push(own_root);
            }
            displays
                .entry(absolute.clone())
                .or_insert_with(|| path.display().to_string());
            if !reported.contains(&absolute) {
                reported.push(absolute);
            }
        }
    }

    let mut host = AnalysisHost::new();
    let mut loaded: HashMap<PathBuf, LoadedFile> = HashMap::new();
    let mut listings = Vec::new();
    let mut resources = Vec::new();
    let mut archives = Vec::new();
    let mut other_archives = Vec::new();
    let mut archive_findings = Vec::new();
    // Only the named files and what they import are read: the other
    // modules of the roots are listed with no text until an import
    // reaches them (`read_imported_modules`).
    let mut unread: HashMap<FileId, PathBuf> = HashMap::new();
    let mut package_files = Vec::new();
    // Resources are listed with their sizes; the heads of those that the
    // reached modules reference are read afterwards (`read_referenced_resources`).
    let mut resource_paths: HashMap<(usize, String), PathBuf> = HashMap::new();
    for (root_index, root) in roots.iter().enumerate() {
        let mut listing = BTreeMap::new();
        let paths = files::mdl_files_under(root)
            .map_err(|error| format!("cannot list {}: {error}", root.display()))?;
        for path in paths {
            let Some(canonical) = canonical_path(root, &path) else {
                continue;
            };
            let absolute = std::fs::canonicalize(&path).unwrap_or(path.clone());
            let file = match loaded.get(&absolute) {
                Some(file) => file.id,
                None => {
                    let named = reported.contains(&absolute);
                    let text = if named {
                        read_text(&path, true)?
                    } else {
                        String::new()
                    };
                    let id = host.add_file(text);
                    if !named {
                        unread.insert(id, path.clone());
                    }
                    if path.file_name().is_some_and(|name| name == "package.pkg") {
                        package_files.push(id);
                    }
                    let display = displays
                        .get(&absolute)
                        .cloned()
                        .unwrap_or_else(|| path.display().to_string());
                    loaded.insert(absolute, LoadedFile { id, display });
                    id
                }
            };
            listing.insert(canonical, file);
        }
        // Section 24.1.3: archives are installed at the top level of a
        // search root; their modules join the root's listing.
        for path in files::top_level_archives(root)
            .map_err(|error| format!("cannot list {}: {error}", root.display()))?
        {
            let file_name = path
                .file_name()
                .and_then(|name| name.to_str())
                .unwrap_or_default()
                .to_string();
            let file = files::open_regular_file(&path)
                .map_err(|error| format!("cannot read {}: {error}", path.display()))?;
            let report = archive_scopes.iter().any(|scope| path.starts_with(scope));
            let display = displays
                .iter()
                .find(|(absolute, _)| **absolute == path)
                .map(|(_, shown)| shown.clone())
                .or_else(|| {
                    let scope = archive_scopes
                        .iter()
                        .find(|scope| path.starts_with(scope))?;
                    let shown = displays.get(scope)?;
                    Some(format!(
                        "{shown}/{}",
                        path.strip_prefix(scope).ok()?.display()
                    ))
                })
                .unwrap_or_else(|| path.display().to_string());
            match host.open_archive_from(root_index, &file_name, std::io::BufReader::new(file)) {
                Ok(archive) => {
                    for (canonical, id) in &archive.modules {
                        listing.entry(canonical.clone()).or_insert(*id);
                    }
                    if report {
                        archives.push((display, archive));
                    } else {
                        other_archives.push(archive);
                    }
                }
                Err(problem) if report => {
                    let id = host.add_file(String::new());
                    let diagnostic = Diagnostic {
                        code: problem.code,
                        severity: problem.severity,
                        message: problem.message,
                        range: 0..0,
                        related: Vec::new(),
                    };
                    archive_findings.push((LoadedFile { id, display }, diagnostic));
                }
                Err(_) => {}
            }
        }
        listings.push((root.display().to_string(), listing));
        let mut resource_listing = BTreeMap::new();
        for path in files::resource_files_under(root)
            .map_err(|error| format!("cannot list {}: {error}", root.display()))?
        {
            let Some(canonical) = canonical_path(root, &path) else {
                continue;
            };
            let size = std::fs::metadata(&path)
                .map_err(|error| format!("cannot read {}: {error}", path.display()))?
                .len();
            resource_paths.insert((root_index, canonical.clone()), path);
            resource_listing.insert(
                canonical,
                mdl_analysis::input::ResourceFile {
                    size,
                    head: Vec::new(),
                },
            );
        }
        resources.push(resource_listing);
    }
    // Materials import `::base` without shipping it: where no search path
    // holds it, an installed copy is the last search root.
    if !listings
        .iter()
        .any(|(_, listing)| listing.contains_key("/base.mdl"))
        && let Some(base) = files::installed_base_module()
    {
        let text = read_text(&base, false)?;
        let id = host.add_file(text);
        let folder = base.parent().map(Path::to_path_buf).unwrap_or_default();
        loaded.insert(
            base.clone(),
            LoadedFile {
                id,
                display: base.display().to_string(),
            },
        );
        listings.push((
            folder.display().to_string(),
            BTreeMap::from([("/base.mdl".to_string(), id)]),
        ));
        resources.push(BTreeMap::new());
    }
    host.set_search_roots(listings);
    host.set_resource_files(resources.clone());
    let named: Vec<FileId> = reported
        .iter()
        .filter_map(|path| loaded.get(path).map(|file| file.id))
        .chain(package_files)
        .collect();

    let installed: Vec<_> = archives
        .iter()
        .map(|(_, archive)| archive.clone())
        .chain(other_archives)
        .collect();
    for (display, archive) in &archives {
        let manifest = LoadedFile {
            id: archive.manifest,
            display: format!("{display}/MANIFEST"),
        };
        let dependencies = host.archive_dependency_diagnostics(archive, &installed);
        for diagnostic in host
            .archive_diagnostics(archive)
            .into_iter()
            .chain(dependencies)
        {
            archive_findings.push((
                LoadedFile {
                    id: manifest.id,
                    display: manifest.display.clone(),
                },
                diagnostic,
            ));
        }
    }
    let mut workspace = Workspace {
        host,
        files: loaded,
        reported,
        archive_findings,
        unread,
        resources,
        resource_paths,
    };
    workspace.reach(named)?;
    Ok(workspace)
}

/// Reads the modules that `named` import, transitively, into the files
/// listed without text; returns every module reached, `named` included.
fn read_imported_modules(
    host: &mut AnalysisHost,
    named: Vec<FileId>,
    unread: &mut HashMap<FileId, PathBuf>,
) -> Result<Vec<FileId>, String> {
    let mut reached: std::collections::HashSet<FileId> = named.iter().copied().collect();
    let mut pending = named;
    while let Some(file) = pending.pop() {
        if let Some(path) = unread.remove(&file) {
            host.set_file_text(file, read_text(&path, false)?);
        }
        for (_, target) in host.import_targets(file) {
            if reached.insert(target) {
                pending.push(target);
            }
        }
    }
    Ok(reached.into_iter().collect())
}

/// Reads the heads of the resources that the reached modules reference,
/// the only resources whose contents the checks read.
fn read_referenced_resources(
    host: &mut AnalysisHost,
    reached: &[FileId],
    resources: &mut [BTreeMap<String, mdl_analysis::input::ResourceFile>],
    paths: &HashMap<(usize, String), PathBuf>,
) -> Result<(), String> {
    let mut changed = false;
    for file in reached {
        for (_, root, canonical) in host.resource_targets(*file) {
            // Root 0 of the analysis is its standard modules'.
            let Some(index) = root.checked_sub(1) else {
                continue;
            };
            let (Some(path), Some(listed)) = (
                paths.get(&(index, canonical.clone())),
                resources
                    .get_mut(index)
                    .and_then(|listing| listing.get_mut(&canonical)),
            ) else {
                continue;
            };
            if listed.head.is_empty() && listed.size > 0 {
                *listed = files::read_resource(path)
                    .map_err(|error| format!("cannot read {}: {error}", path.display()))?;
                changed = true;
            }
        }
    }
    if changed {
        host.set_resource_files(resources.to_vec());
    }
    Ok(())
}

/// Reads a file. A file that is not valid UTF-8 is an error when it is to
/// be reported, and is read lossily when it is only on a search path.
fn read_text(path: &Path, reported: bool) -> Result<String, String> {
    let bytes = files::read_module(path)
        .map_err(|error| format!("cannot read {}: {error}", path.display()))?;
    match String::from_utf8(bytes) {
        Ok(text) => Ok(text),
        Err(error) if reported => Err(format!(
            "{} is not UTF-8 text (byte {} is invalid); MDL source files are UTF-8 (MDL 1.4 section 5.1)",
            path.display(),
            error.utf8_error().valid_up_to()
        )),
        Err(error) => Ok(String::from_utf8_lossy(error.as_bytes()).into_owned()),
    }
}

/// `/a/b/m.mdl` for `<root>/a/b/m.mdl`.
pub fn canonical_path(root: &Path, path: &Path) -> Option<String> {
    let relative = path.strip_prefix(root).ok()?;
    let names: Vec<String> = relative
        .components()
        .map(|component| component.as_os_str().to_str().map(str::to_string))
        .collect::<Option<_>>()?;
    Some(format!("/{}", names.join("/")))
}

/// Whether a tool's argument names a module (`::a::b`) rather than a file.
pub fn is_module_name(named: &str) -> bool {
    named.starts_with("::") && !Path::new(named).exists()
}
