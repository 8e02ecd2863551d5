//! MDL archives (Appendix C): `.mdr` files that carry a package, a module,
//! or a package with its lead module, plus a MANIFEST. The host reads the
//! archive's bytes; this module opens them in memory, checks the container
//! rules (24.1), and checks the manifest (24.2) against what the archive
//! holds.

mod container;
mod manifest;

pub use container::{ArchiveContents, ArchiveProblem, MARKER, open_archive};
pub use manifest::{ManifestField, manifest_diagnostics, parse_manifest};
