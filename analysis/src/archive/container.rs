//! The archive container (section 24.1): the 8-byte marker, a ZIP file
//! whose first entry is an uncompressed MANIFEST, entries laid out under
//! the package path that the archive's file name spells.

use std::io::{Cursor, Read};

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

/// Opens an archive from its bytes. `file_name` is the archive's file name
/// (`parent.m.mdr`), which names the package it must hold (24.1.2). An
/// archive that cannot be read at all gives `Err`.
pub fn open_archive(file_name: &str, bytes: &[u8]) -> Result<ArchiveContents, ArchiveProblem> {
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
    if bytes.len() < MARKER.len() || bytes[..MARKER.len()] != MARKER {
        return Err(ArchiveProblem::error(
            "archive-invalid",
            "this is no MDL archive: it does not start with the marker block 4D 44 52 00 00 01 00 00 (MDL 1.4 section 24.1.4)",
        ));
    }
    let mut zip = ZipArchive::new(Cursor::new(&bytes[MARKER.len()..])).map_err(|error| {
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
        if entry.version_needed() > 20 {
            problems.push(ArchiveProblem::error(
                "archive-invalid",
                format!("`{name}` needs ZIP version {}.{} to extract; archives may need 2.0 at most (MDL 1.4 section 24.1.4)", entry.version_needed() / 10, entry.version_needed() % 10),
            ));
        }
        let stored = entry.compression() == CompressionMethod::Stored;
        let mut data = Vec::new();
        entry.read_to_end(&mut data).map_err(|error| {
            ArchiveProblem::error(
                "archive-invalid",
                format!("`{name}` cannot be extracted: {error}"),
            )
        })?;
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
        let extension = name
            .rsplit_once('.')
            .map_or("", |(_, extension)| extension)
            .to_ascii_lowercase();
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
