//! The hosts' side of the analysis' inputs: MDL files, archives and
//! resources found and read on disk without following them into FIFOs,
//! devices or loops (`files`), and the workspace the command-line tools of
//! the server and the preview load from their arguments (`workspace`). The
//! analysis itself does no I/O.

pub mod files;
pub mod workspace;

pub use workspace::{LoadOptions, LoadedFile, Workspace, is_module_name, load};
