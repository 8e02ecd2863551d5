//! What the corpus tests share: finding `../shared/corpus` and walking
//! the exported materials of its search roots.

use std::path::{Path, PathBuf};

use mdl_analysis::FileId;
use mdl_loader::{LoadOptions, Workspace};

/// The corpora's versions, each a search root under the corpus folder.
pub const VERSIONS: [&str; 2] = ["mdl-sdk-2019", "mdl-sdk-2025"];

/// `../shared/corpus`, where it exists; its absence fails a run that sets
/// `MDL_REQUIRE_CORPUS`.
pub fn corpus() -> Option<PathBuf> {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/corpus");
    if corpus.is_dir() {
        return Some(corpus);
    }
    assert!(
        std::env::var_os("MDL_REQUIRE_CORPUS").is_none(),
        "MDL_REQUIRE_CORPUS is set but {} is missing",
        corpus.display()
    );
    eprintln!("skipped: no corpus at {}", corpus.display());
    None
}

/// The workspace of one search root, loaded as `mdl-lsp check` loads it.
pub fn load_root(root: &Path) -> Workspace {
    mdl_loader::load(&LoadOptions {
        include: vec![root.to_path_buf()],
        paths: vec![root.to_path_buf()],
    })
    .expect("the corpus loads")
}

/// Each module of the root's workspace with its qualified name and the
/// materials it exports.
pub fn modules(workspace: &Workspace) -> Vec<(FileId, String, Vec<String>)> {
    workspace
        .reported
        .iter()
        .map(|path| {
            let file = workspace.files[path].id;
            let module = workspace
                .host
                .program()
                .module_name(file)
                .unwrap_or_default();
            let materials = mdl_preview::compile::exported_materials(&workspace.host, file);
            (file, module, materials)
        })
        .collect()
}
