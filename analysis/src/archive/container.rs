//! The archive container (section 24.1): the 8-byte marker, a ZIP file
//! whose first entry is an uncompressed MANIFEST, entries laid out under
//! the package path that the archive's file name spells.

use std::io::{Cursor, Read, Seek, SeekFrom};

use zip::{CompressionMethod, ZipArchive};

use crate::diagnostic::Severity;

/// Section 24.1.4: the marker block before the ZIP data.
pub const MARKER: [u8; 8] = [0x4D, 0x44, 0x52, 0x00, 0x00, 0x01, 0x00, 0x00];

/// A problem with an archive as a whole, reported against its file.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ArchiveProblem {
    pub code: &'static str,
    pub severity: Severity,
    pub message: String,
}

impl ArchiveProblem {
    fn error(code: &'static str, message: impl Into<String>) -> Self {
        ArchiveProblem {
            code,
            severity: Severity::Error,
            message: message.into(),
        }
    }
}

/// What an archive holds.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ArchiveContents {
    pub manifest: String,
    /// The MDL modules, by canonical path below the search root
    /// (`/parent/m.mdl`), with their texts.
    pub modules: Vec<(String, String)>,
    /// Every other file, by canonical path.
    pub resources: Vec<String>,
    /// Rule violations that still let the archive be read.
    pub problems: Vec<ArchiveProblem>,
}

/// File extensions of the texture formats of section 2.3, which archives
/// store uncompressed (24.1.4).
const TEXTURE_EXTENSIONS: &[&str] = &[
    "png", "jpg", "jpeg", "exr", "ptx", "hdr", "tif", "tiff", "dds", "bmp", "gif", "tga",
];

fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The most text that one module of an archive may inflate to. Shipped
/// modules are below a megabyte; the bound keeps an archive of a few
/// bytes from making its host hold gigabytes.
pub const MAX_MODULE_BYTES: u64 = 16 << 20;

/// The most that all modules of one archive may inflate to together.
pub const MAX_MODULES_BYTES: u64 = 64 << 20;

/// The most that a MANIFEST may inflate to.
pub const MAX_MANIFEST_BYTES: u64 = 1 << 20;

/// Why an entry name cannot be used as a path below a search root, or
/// `None` when it can. Entry names are relative paths of package names
/// and a file name separated by `/` (24.1.1); anything a file system could
/// read as leaving the archive's folder is refused, whatever the host's
/// platform: absolute names, `.` and `..`, empty components, drive
/// letters and other colons, backslashes and NULs.
pub fn unsafe_entry_name(name: &str) -> Option<&'static str> {
    if name.contains('\0') {
        Some("holds a NUL character")
    } else if name.contains('\\') {
        Some("holds a backslash, which a file system may read as a directory separator")
    } else if name.starts_with('/') {
        Some("is an absolute path")
    } else if name.contains(':') {
        Some("holds a colon, which a file system may read as a drive letter or a stream name")
    } else if name
        .split('/')
        .any(|component| component.is_empty() || component == "." || component == "..")
    {
        Some("has an empty, `.` or `..` path component")
    } else {
        None
    }
}

/// Opens an archive from its bytes; see [`open_archive_from`].
pub fn open_archive(file_name: &str, bytes: &[u8]) -> Result<ArchiveContents, ArchiveProblem> {
    open_archive_from(file_name, Cursor::new(bytes))
}

/// The ZIP data of an archive: its reader with the marker block cut off,
/// so that the ZIP reader's offsets start at the ZIP data.
struct AfterMarker<R> {
    inner: R,
}

impl<R: Read> Read for AfterMarker<R> {
    fn read(&mut self, buffer: &mut [u8]) -> std::io::Result<usize> {
        self.inner.read(buffer)
    }
}

impl<R: Seek> Seek for AfterMarker<R> {
    fn seek(&mut self, position: SeekFrom) -> std::io::Result<u64> {
        let offset = MARKER.len() as u64;
        let position = match position {
            SeekFrom::Start(at) => SeekFrom::Start(at.checked_add(offset).ok_or_else(|| {
                std::io::Error::new(std::io::ErrorKind::InvalidInput, "seek past the end")
            })?),
            other => other,
        };
        let at = self.inner.seek(position)?;
        at.checked_sub(offset).ok_or_else(|| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "seek into the marker block",
            )
        })
    }
}

/// Reads at most `limit` bytes of an entry; `None` when it holds more.
fn read_bounded(entry: impl Read, limit: u64) -> std::io::Result<Option<Vec<u8>>> {
    let mut data = Vec::new();
    entry.take(limit + 1).read_to_end(&mut data)?;
    Ok((data.len() as u64 <= limit).then_some(data))
}

/// The problem of an entry that inflates past `limit`, the bound it was
/// read with.
fn too_large(name: &str, limit: u64) -> ArchiveProblem {
    let what = if name == "MANIFEST" {
        format!(
            "the MANIFEST inflates to more than {} MiB",
            MAX_MANIFEST_BYTES >> 20
        )
    } else if limit < MAX_MODULE_BYTES {
        format!(
            "`{name}` takes the archive's modules past {} MiB together",
            MAX_MODULES_BYTES >> 20
        )
    } else {
        format!(
            "`{name}` inflates to more than {} MiB",
            MAX_MODULE_BYTES >> 20
        )
    };
    ArchiveProblem::error(
        "archive-too-large",
        format!("{what}, more than this checker reads; it is left out"),
    )
}

/// Opens an archive. `file_name` is the archive's file name
/// (`parent.m.mdr`), which names the package it must hold (24.1.2). Only
/// the MANIFEST and the modules are read, each within a bound; other
/// entries are listed by name. An archive that cannot be read at all
/// gives `Err`.
pub fn open_archive_from(
    file_name: &str,
    mut reader: impl Read + Seek,
) -> Result<ArchiveContents, ArchiveProblem> {
    let Some(stem) = file_name.strip_suffix(".mdr") else {
        return Err(ArchiveProblem::error(
            "archive-name",
            "an MDL archive's file name ends in `.mdr` (MDL 1.4 section 24.1.2)",
        ));
    };
    let package: Vec<&str> = stem.split('.').collect();
    if let Some(bad) = package.iter().find(|name| !is_identifier(name)) {
        return Err(ArchiveProblem::error(
            "archive-name",
            format!(
                "the archive name `{file_name}` spells the package path with `.` between package names, and `{bad}` is no MDL identifier (MDL 1.4 section 24.1.2)"
            ),
        ));
    }
    let mut marker = [0; MARKER.len()];
    let marked = reader.seek(SeekFrom::Start(0)).is_ok()
        && reader.read_exact(&mut marker).is_ok()
        && marker == MARKER;
    if !marked {
        return Err(ArchiveProblem::error(
            "archive-invalid",
            "this is no MDL archive: it does not start with the marker block 4D 44 52 00 00 01 00 00 (MDL 1.4 section 24.1.4)",
        ));
    }
    let mut zip = ZipArchive::new(AfterMarker { inner: reader }).map_err(|error| {
        ArchiveProblem::error(
            "archive-invalid",
            format!("the archive's ZIP data cannot be read: {error} (MDL 1.4 section 24.1.4)"),
        )
    })?;

    let mut problems = Vec::new();
    let mut manifest = None;
    let mut modules = Vec::new();
    let mut resources = Vec::new();
    let package_dir = package.join("/");
    let mut modules_bytes = 0u64;
    for index in 0..zip.len() {
        let mut entry = zip.by_index(index).map_err(|error| {
            ArchiveProblem::error(
                "archive-invalid",
                format!("entry {index} of the archive cannot be read: {error}"),
            )
        })?;
        if entry.is_dir() {
            continue;
        }
        let name = entry
            .name()
            .map_err(|error| {
                ArchiveProblem::error(
                    "archive-invalid",
                    format!("entry {index} has no valid name: {error}"),
                )
            })?
            .into_owned();
        if let Some(reason) = unsafe_entry_name(&name) {
            problems.push(ArchiveProblem::error(
                "archive-entry-name",
                format!("the entry `{}` {reason}: entries are relative paths of `/`-separated names (MDL 1.4 section 24.1.1); it is left out", name.escape_debug()),
            ));
            continue;
        }
        if entry.version_needed() > 20 {
            problems.push(ArchiveProblem::error(
                "archive-invalid",
                format!("`{name}` needs ZIP version {}.{} to extract; archives may need 2.0 at most (MDL 1.4 section 24.1.4)", entry.version_needed() / 10, entry.version_needed() % 10),
            ));
        }
        let stored = entry.compression() == CompressionMethod::Stored;
        let extension = name
            .rsplit_once('.')
            .map_or("", |(_, extension)| extension)
            .to_ascii_lowercase();
        // Only the MANIFEST and the modules are read; other entries are
        // resources, which the analysis knows by name.
        let bound = if name == "MANIFEST" {
            Some(MAX_MANIFEST_BYTES)
        } else if extension == "mdl" {
            Some(MAX_MODULE_BYTES.min(MAX_MODULES_BYTES - modules_bytes))
        } else {
            None
        };
        let data = match bound {
            None => Vec::new(),
            Some(limit) => match read_bounded(&mut entry, limit) {
                Ok(Some(data)) => data,
                Ok(None) => {
                    let problem = too_large(&name, limit);
                    if name == "MANIFEST" {
                        return Err(problem);
                    }
                    problems.push(problem);
                    continue;
                }
                Err(error) => {
                    return Err(ArchiveProblem::error(
                        "archive-invalid",
                        format!("`{name}` cannot be extracted: {error}"),
                    ));
                }
            },
        };
        if extension == "mdl" {
            modules_bytes += data.len() as u64;
        }
        if name == "MANIFEST" {
            if index != 0 {
                problems.push(ArchiveProblem::error(
                    "archive-layout",
                    "the MANIFEST must be the first file of the archive (MDL 1.4 section 24.2)",
                ));
            }
            if !stored {
                problems.push(ArchiveProblem::error(
                    "archive-compression",
                    "the MANIFEST must be stored without compression (MDL 1.4 section 24.2)",
                ));
            }
            manifest = Some(String::from_utf8(data).map_err(|_| {
                ArchiveProblem::error(
                    "manifest-syntax",
                    "the MANIFEST is not UTF-8 text (MDL 1.4 section 24.2)",
                )
            })?);
            continue;
        }
        let inside =
            name == format!("{package_dir}.mdl") || name.starts_with(&format!("{package_dir}/"));
        if !inside {
            problems.push(ArchiveProblem::error(
                "archive-layout",
                format!("`{name}` lies outside `{package_dir}/`: an archive named `{file_name}` holds the package `{}` and its lead module only (MDL 1.4 section 24.1.2)", package.join("::")),
            ));
        }
        if extension == "mdl" {
            let directories: Vec<&str> = name.split('/').collect();
            if let Some(bad) = directories[..directories.len() - 1]
                .iter()
                .find(|dir| !is_identifier(dir))
            {
                problems.push(ArchiveProblem::error(
                    "archive-layout",
                    format!("`{name}` lies in the directory `{bad}`, which is no MDL package name (MDL 1.4 section 24.1.1)"),
                ));
            }
            match String::from_utf8(data) {
                Ok(text) => modules.push((format!("/{name}"), text)),
                Err(_) => problems.push(ArchiveProblem::error(
                    "archive-invalid",
                    format!("`{name}` is not UTF-8 text"),
                )),
            }
        } else {
            if TEXTURE_EXTENSIONS.contains(&extension.as_str()) && !stored {
                problems.push(ArchiveProblem::error(
                    "archive-compression",
                    format!("the texture `{name}` must be stored without compression (MDL 1.4 section 24.1.4)"),
                ));
            }
            resources.push(format!("/{name}"));
        }
    }
    let manifest = manifest.ok_or_else(|| {
        ArchiveProblem::error(
            "manifest-missing",
            "the archive has no MANIFEST (MDL 1.4 section 24.1.1)",
        )
    })?;
    Ok(ArchiveContents {
        manifest,
        modules,
        resources,
        problems,
    })
}
