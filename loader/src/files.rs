//! Finding MDL files on disk: the host's side of the analysis' inputs.

use std::path::{Path, PathBuf};

/// The `.mdl` and `package.pkg` files below `dir`, recursively, sorted by
/// path so that every run sees them in the same order.
pub fn mdl_files_under(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut found = regular_files_under(dir, &|path| {
        path.extension().is_some_and(|ext| ext == "mdl")
            || path.file_name().is_some_and(|name| name == "package.pkg")
    })?;
    found.sort();
    Ok(found)
}

/// The extensions of the files that MDL references as resources (sections
/// 2.3-2.5 and 18).
pub const RESOURCE_EXTENSIONS: [&str; 7] = ["png", "jpg", "jpeg", "exr", "ptx", "ies", "mbsdf"];

/// The resource files below `dir` (textures, light profiles, BSDF
/// measurements), recursively, sorted.
pub fn resource_files_under(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut found = regular_files_under(dir, &|path| {
        path.extension()
            .and_then(|ext| ext.to_str())
            .is_some_and(|ext| RESOURCE_EXTENSIONS.contains(&ext.to_ascii_lowercase().as_str()))
    })?;
    found.sort();
    Ok(found)
}

/// How deep a search root's folders are walked.
pub const MAX_FOLDER_DEPTH: usize = 64;

/// The regular files below `dir` that `accept` takes, recursively. Links
/// are followed, but each folder is walked once (by its canonical path),
/// so links that form a loop end; FIFOs, sockets and devices are never
/// listed, since reading one would block or never end.
fn regular_files_under(
    dir: &Path,
    accept: &dyn Fn(&Path) -> bool,
) -> std::io::Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    let mut visited = std::collections::HashSet::new();
    if let Ok(canonical) = std::fs::canonicalize(dir) {
        visited.insert(canonical);
    }
    collect(dir, accept, 0, &mut visited, &mut found)?;
    Ok(found)
}

fn collect(
    dir: &Path,
    accept: &dyn Fn(&Path) -> bool,
    depth: usize,
    visited: &mut std::collections::HashSet<PathBuf>,
    found: &mut Vec<PathBuf>,
) -> std::io::Result<()> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)?
        .map(|entry| entry.map(|entry| entry.path()))
        .collect::<Result<_, _>>()?;
    entries.sort();
    for entry in entries {
        // A dangling link or an entry gone meanwhile is no file.
        let Ok(metadata) = std::fs::metadata(&entry) else {
            continue;
        };
        if metadata.is_dir() {
            let fresh =
                std::fs::canonicalize(&entry).is_ok_and(|canonical| visited.insert(canonical));
            // An unreadable folder below the root is left out.
            if fresh && depth < MAX_FOLDER_DEPTH {
                let _ = collect(&entry, accept, depth + 1, visited, found);
            }
        } else if metadata.is_file() && accept(&entry) {
            found.push(entry);
        }
    }
    Ok(())
}

/// A resource file's size and first bytes, as the analysis takes them.
pub fn read_resource(path: &Path) -> std::io::Result<mdl_analysis::input::ResourceFile> {
    use std::io::Read;
    let file = open_regular_file(path)?;
    let size = file.metadata()?.len();
    let mut head = Vec::new();
    file.take(mdl_analysis::input::RESOURCE_HEAD_BYTES as u64)
        .read_to_end(&mut head)?;
    Ok(mdl_analysis::input::ResourceFile { size, head })
}

/// Opens a file for reading only when it is a regular file: a FIFO, a
/// device or a directory under a file's name would block the reader or
/// feed it for ever.
pub fn open_regular_file(path: &Path) -> std::io::Result<std::fs::File> {
    if !std::fs::metadata(path)?.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        ));
    }
    let file = std::fs::File::open(path)?;
    // The name may have been replaced between the two looks.
    if !file.metadata()?.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        ));
    }
    Ok(file)
}

/// The largest module read from disk. The largest shipped modules are a
/// few hundred kilobytes; past this a file is an error, not gigabytes held.
pub const MAX_MODULE_BYTES: u64 = 64 << 20;

/// A module's bytes: a regular file of at most [`MAX_MODULE_BYTES`].
pub fn read_module(path: &Path) -> std::io::Result<Vec<u8>> {
    use std::io::Read;
    let file = open_regular_file(path)?;
    let mut bytes = Vec::new();
    file.take(MAX_MODULE_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_MODULE_BYTES {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "the file is larger than {} MiB, more than any module",
                MAX_MODULE_BYTES >> 20
            ),
        ));
    }
    Ok(bytes)
}

/// A file as named, or a directory's `.mdl` files.
pub fn expand(path: &Path) -> std::io::Result<Vec<PathBuf>> {
    if path.is_dir() {
        mdl_files_under(path)
    } else if std::fs::metadata(path)?.is_file() {
        Ok(vec![path.to_path_buf()])
    } else {
        Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        ))
    }
}

/// The `.mdr` files directly in a search root, sorted.
pub fn top_level_archives(root: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(root)?
        .filter_map(|entry| entry.ok().map(|entry| entry.path()))
        .filter(|path| path.is_file() && path.extension().is_some_and(|ext| ext == "mdr"))
        .collect();
    found.sort();
    Ok(found)
}

/// The folders where NVIDIA's installers put `base.mdl`, searched in this
/// order when no search path holds it (`docs/server.md`): the MDL SDK's
/// default system and user paths, then the MDL folders of the Omniverse
/// Kit applications that the Omniverse launcher installed, newest name
/// first.
pub fn base_module_install_places() -> Vec<PathBuf> {
    let variable = |name: &str| std::env::var_os(name).map(PathBuf::from);
    let mut places = Vec::new();
    if cfg!(windows) {
        places
            .extend(variable("PROGRAMDATA").map(|dir| dir.join("NVIDIA Corporation").join("mdl")));
        places.extend(variable("USERPROFILE").map(|dir| dir.join("Documents").join("mdl")));
    } else if cfg!(target_os = "macos") {
        places.push(PathBuf::from(
            "/Library/Application Support/NVIDIA Corporation/mdl",
        ));
        places.extend(variable("HOME").map(|dir| dir.join("Documents").join("mdl")));
    } else {
        places.push(PathBuf::from("/opt/nvidia/mdl"));
        places.extend(variable("HOME").map(|dir| dir.join("Documents").join("mdl")));
    }
    let launcher = if cfg!(windows) {
        variable("LOCALAPPDATA").map(|dir| dir.join("ov").join("pkg"))
    } else {
        variable("HOME").map(|dir| dir.join(".local").join("share").join("ov").join("pkg"))
    };
    if let Some(Ok(entries)) = launcher.map(std::fs::read_dir) {
        let mut applications: Vec<PathBuf> = entries
            .filter_map(|entry| entry.ok().map(|entry| entry.path()))
            .collect();
        applications.sort();
        places.extend(
            applications
                .into_iter()
                .rev()
                .map(|application| application.join("kit").join("mdl").join("core").join("mdl")),
        );
    }
    places
}

/// The first `base.mdl` of [`base_module_install_places`] that is the
/// module itself. Some installations hold a stub of a few lines that
/// forwards to a `::base` built into their compiler; a file that does not
/// declare the module's `perlin_noise_texture` is such a stub, and skipped.
pub fn installed_base_module() -> Option<PathBuf> {
    use std::io::Read;
    base_module_install_places().into_iter().find_map(|place| {
        let path = place.join("base.mdl");
        let file = open_regular_file(&path).ok()?;
        let mut text = String::new();
        file.take(8 << 20).read_to_string(&mut text).ok()?;
        text.contains("perlin_noise_texture").then_some(path)
    })
}
