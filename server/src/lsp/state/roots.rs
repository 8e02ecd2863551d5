//! The search roots and what they hold: which directories, their modules
//! (archives' modules included) and resource files, listed again when the
//! configuration or the disk changes. Open documents take precedence over
//! the disk: an open buffer is what importers see, even before it is saved.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use mdl_analysis::input::ResourceFile;
use mdl_analysis::{ArchiveListing, FileId};
use tower_lsp_server::ls_types::{FileChangeType, FileEvent};

use super::State;
use mdl_loader::files;

/// What identifies a version of a file on disk without reading it.
pub(super) type Stamp = (Option<SystemTime>, u64);

fn stamp_of(path: &Path) -> Option<Stamp> {
    let metadata = std::fs::metadata(path).ok()?;
    Some((metadata.modified().ok(), metadata.len()))
}

/// An archive opened for a search root, kept while the file is unchanged.
pub(super) struct LoadedArchive {
    stamp: Stamp,
    listing: ArchiveListing,
}

/// The listings made so far by an indexing in progress.
#[derive(Default)]
pub(super) struct Indexing {
    listings: Vec<(String, BTreeMap<String, FileId>)>,
    resources: Vec<BTreeMap<String, ResourceFile>>,
    modules: usize,
    archives: usize,
    problems: Vec<String>,
}

/// What an indexing found, for the log and the progress report.
#[derive(Debug, Default)]
pub struct IndexSummary {
    pub roots: usize,
    pub modules: usize,
    pub archives: usize,
    pub resources: usize,
    /// Archives that could not be opened, and the like.
    pub problems: Vec<String>,
}

impl State {
    /// The configured search paths, the environment's (`MDL_SYSTEM_PATH`,
    /// `MDL_USER_PATH`), the workspace folders, and the directories of
    /// opened files under none of them; each once, in that order.
    fn compute_roots(&mut self) {
        let mut roots = self.configured.clone();
        for variable in ["MDL_SYSTEM_PATH", "MDL_USER_PATH"] {
            if let Some(value) = std::env::var_os(variable) {
                roots.extend(std::env::split_paths(&value).filter(|p| !p.as_os_str().is_empty()));
            }
        }
        roots.extend(self.folders.iter().cloned());
        roots.extend(self.own_directories.iter().cloned());
        self.roots.clear();
        for root in roots {
            if let Ok(root) = std::fs::canonicalize(&root)
                && !self.roots.contains(&root)
            {
                self.roots.push(root);
            }
        }
    }

    /// Lists every search root again, at once.
    pub(super) fn reindex(&mut self) -> IndexSummary {
        let roots = self.begin_indexing();
        for index in 0..roots.len() {
            self.index_root(index);
        }
        self.finish_indexing()
    }

    /// Starts listing the roots again; the server reports progress between
    /// the roots ([`Self::index_root`]) and hands the result to the
    /// analysis with [`Self::finish_indexing`].
    pub fn begin_indexing(&mut self) -> Vec<PathBuf> {
        self.compute_roots();
        self.materialize_standard_modules();
        self.indexing = Some(Indexing::default());
        self.roots.clone()
    }

    /// Lists the modules, archives and resources of root `index`.
    pub fn index_root(&mut self, index: usize) {
        let Some(root) = self.roots.get(index).cloned() else {
            return;
        };
        let mut indexing = self.indexing.take().unwrap_or_default();
        let mut listing = BTreeMap::new();
        for path in files::mdl_files_under(&root).unwrap_or_default() {
            let Some(canonical) = mdl_loader::workspace::canonical_path(&root, &path) else {
                continue;
            };
            let path = std::fs::canonicalize(&path).unwrap_or(path);
            let id = match self.by_path.get(&path) {
                Some(id) => *id,
                None => {
                    let text = read_text_lossily(&path);
                    let id = self.host.add_file(text);
                    self.by_path.insert(path.clone(), id);
                    self.paths.insert(id, path.clone());
                    id
                }
            };
            listing.insert(canonical, id);
        }
        indexing.modules += listing.len();
        // Section 24.1.3: archives lie at the top level of a search root,
        // and the root's own files take precedence over their modules.
        for path in files::top_level_archives(&root).unwrap_or_default() {
            match self.archive(index, &path) {
                Ok(archive) => {
                    indexing.archives += 1;
                    for (canonical, id) in &archive.modules {
                        listing.entry(canonical.clone()).or_insert(*id);
                    }
                }
                Err(problem) => indexing
                    .problems
                    .push(format!("{}: {problem}", path.display())),
            }
        }
        let mut resources = BTreeMap::new();
        for path in files::resource_files_under(&root).unwrap_or_default() {
            let Some(canonical) = mdl_loader::workspace::canonical_path(&root, &path) else {
                continue;
            };
            if let Some(resource) = self.resource(&path) {
                resources.insert(canonical, resource);
            }
        }
        indexing
            .listings
            .push((root.display().to_string(), listing));
        indexing.resources.push(resources);
        self.indexing = Some(indexing);
    }

    /// Hands the listings to the analysis.
    pub fn finish_indexing(&mut self) -> IndexSummary {
        let mut indexing = self.indexing.take().unwrap_or_default();
        self.add_installed_base_module(&mut indexing);
        let summary = IndexSummary {
            roots: indexing.listings.len(),
            modules: indexing.modules,
            archives: indexing.archives,
            resources: indexing.resources.iter().map(BTreeMap::len).sum(),
            problems: indexing.problems,
        };
        self.listings = indexing.listings;
        self.host.set_resource_files(indexing.resources);
        self.publish_listings();
        summary
    }

    /// Materials import `::base` without shipping it: where no search root
    /// holds it, an installed copy (`files::installed_base_module`) is the
    /// last root, listing that module alone.
    fn add_installed_base_module(&mut self, indexing: &mut Indexing) {
        if indexing
            .listings
            .iter()
            .any(|(_, listing)| listing.contains_key("/base.mdl"))
        {
            return;
        }
        let Some(path) = files::installed_base_module() else {
            return;
        };
        let id = match self.by_path.get(&path) {
            Some(id) => *id,
            None => {
                let id = self.host.add_file(read_text_lossily(&path));
                self.by_path.insert(path.clone(), id);
                self.paths.insert(id, path.clone());
                id
            }
        };
        let folder = path.parent().unwrap_or(&path).display().to_string();
        indexing
            .listings
            .push((folder, BTreeMap::from([("/base.mdl".to_string(), id)])));
        indexing.resources.push(BTreeMap::new());
    }

    /// The roots' listings with the open documents that the disk does not
    /// list (new, unsaved files) added, to the analysis.
    pub(super) fn publish_listings(&mut self) {
        let mut listings = self.listings.clone();
        for path in self.open.keys() {
            let Some(&id) = self.by_path.get(path) else {
                continue;
            };
            if self.read_only.contains_key(&id) {
                continue;
            }
            if let Some((index, root)) = self
                .roots
                .iter()
                .enumerate()
                .find(|(_, root)| path.starts_with(root))
                && let Some(canonical) = mdl_loader::workspace::canonical_path(root, path)
                && let Some((_, listing)) = listings.get_mut(index)
            {
                listing.entry(canonical).or_insert(id);
            }
        }
        self.host.set_search_roots(listings);
    }

    /// The archive at `path` in root `index`, opened again only when the
    /// file changed; its modules are written out read-only so that
    /// navigation can open them.
    fn archive(&mut self, index: usize, path: &Path) -> Result<ArchiveListing, String> {
        let stamp = stamp_of(path).ok_or("the archive cannot be read")?;
        if let Some(loaded) = self.archives.get(path)
            && loaded.stamp == stamp
            && loaded.listing.root == index
        {
            return Ok(loaded.listing.clone());
        }
        let file = files::open_regular_file(path).map_err(|error| error.to_string())?;
        let name = path
            .file_name()
            .and_then(|name| name.to_str())
            .unwrap_or_default();
        let listing = self
            .host
            .open_archive_from(index, name, std::io::BufReader::new(file))
            .map_err(|problem| problem.message)?;
        let folder = format!(
            "archives/{}-{:016x}",
            name.trim_end_matches(".mdr"),
            path_hash(path)
        );
        // Entries left out of the archive change what importers see, so
        // the client's log says why.
        for problem in &listing.problems {
            if matches!(problem.code, "archive-entry-name" | "archive-too-large") {
                self.problems
                    .push(format!("{}: {}", path.display(), problem.message));
            }
        }
        for (canonical, id) in &listing.modules {
            let relative = format!("{folder}/{}", canonical.trim_start_matches('/'));
            let text = self.host.file_text(*id).to_string();
            self.add_read_only(
                *id,
                &relative,
                &text,
                format!("{canonical} (archive {name})"),
            );
        }
        self.archives.insert(
            path.to_path_buf(),
            LoadedArchive {
                stamp,
                listing: listing.clone(),
            },
        );
        Ok(listing)
    }

    /// A resource's size and head, read again only when the file changed.
    fn resource(&mut self, path: &Path) -> Option<ResourceFile> {
        let stamp = stamp_of(path)?;
        if let Some((known, resource)) = self.resources.get(path)
            && *known == stamp
        {
            return Some(resource.clone());
        }
        let resource = files::read_resource(path).ok()?;
        self.resources
            .insert(path.to_path_buf(), (stamp, resource.clone()));
        Some(resource)
    }

    /// `workspace/didChangeWatchedFiles`: a changed module that is not
    /// open is read again; created and deleted files, archives and
    /// resources make the roots be listed again. Returns the summary when
    /// it listed them.
    pub fn files_changed(&mut self, changes: &[FileEvent]) -> Option<IndexSummary> {
        let mut relist = false;
        for change in changes {
            let Some(path) = Self::path_of(&change.uri) else {
                continue;
            };
            let is_module = path.extension().is_some_and(|ext| ext == "mdl");
            if change.typ == FileChangeType::CHANGED && is_module {
                if self.open.contains_key(&path) {
                    continue;
                }
                match self.by_path.get(&path) {
                    Some(&id) if !self.read_only.contains_key(&id) => {
                        match files::read_module(&path) {
                            Ok(bytes) => self
                                .host
                                .set_file_text(id, String::from_utf8_lossy(&bytes).into_owned()),
                            Err(_) => relist = true,
                        }
                    }
                    Some(_) => {}
                    None => relist = true,
                }
            } else {
                relist = true;
            }
        }
        relist.then(|| self.reindex())
    }
}

/// A file's text; one that is not UTF-8 is read lossily (the analysis then
/// reports what it makes of it), and one that cannot be read is empty.
fn read_text_lossily(path: &Path) -> String {
    files::read_module(path)
        .map(|bytes| String::from_utf8_lossy(&bytes).into_owned())
        .unwrap_or_default()
}

fn path_hash(path: &Path) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    path.hash(&mut hasher);
    hasher.finish()
}
