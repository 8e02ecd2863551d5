//! MDL archives (Appendix C): `.mdr` files that carry a package, a module,
//! or a package with its lead module, plus a MANIFEST. The host hands over
//! the archive's bytes or a reader of them; this module reads the MANIFEST
//! and the modules (each within a bound), refuses entry names that could
//! leave the archive's folder, checks the container rules (24.1), and
//! checks the manifest (24.2) against what the archive holds.

mod container;
mod listing;
mod manifest;

pub use container::{
    ArchiveContents, ArchiveProblem, MARKER, MAX_MANIFEST_BYTES, MAX_MODULE_BYTES,
    MAX_MODULES_BYTES, open_archive, open_archive_from, unsafe_entry_name,
};
pub use listing::{ArchiveListing, dependency_diagnostics, listing_diagnostics};
pub use manifest::{ManifestField, manifest_diagnostics, parse_manifest};
