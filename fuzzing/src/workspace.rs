//! The workspace a target's module lives in, made once per process: the
//! 2025 corpus as a search root where it is present (so that imports of
//! `::base` and `::nvidia::core_definitions` resolve and cross-module
//! answers are exercised), and a scratch root holding the module that
//! each input replaces.

use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

use mdl_analysis::FileId;
use mdl_loader::{LoadOptions, Workspace};

pub struct FuzzedModule {
    pub workspace: Workspace,
    pub path: PathBuf,
    pub file: FileId,
}

/// The search root the targets load besides their own:
/// `MDL_FUZZ_SEARCH_ROOT`, else the shared 2025 corpus where it exists.
fn corpus_root() -> Option<PathBuf> {
    if let Some(root) = std::env::var_os("MDL_FUZZ_SEARCH_ROOT") {
        return Some(PathBuf::from(root));
    }
    let shared = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../shared/corpus/mdl-sdk-2025"
    ));
    shared.is_dir().then_some(shared)
}

/// Runs `body` with the module of the process' workspace, its text
/// replaced by `text` (and what that imports read).
pub fn with_module<T>(name: &str, text: String, body: impl FnOnce(&mut FuzzedModule) -> T) -> T {
    static MODULES: OnceLock<Mutex<Vec<(String, FuzzedModule)>>> = OnceLock::new();
    let modules = MODULES.get_or_init(Default::default);
    let mut modules = modules.lock().unwrap_or_else(|poison| poison.into_inner());
    if !modules.iter().any(|(made, _)| made == name) {
        modules.push((name.to_string(), make(name)));
    }
    let (_, module) = modules
        .iter_mut()
        .find(|(made, _)| made == name)
        .expect("made above");
    // Text the loader cannot take (it reads what the module imports) is
    // left as it is: the analysis gets the text anyway.
    if module
        .workspace
        .set_text(&module.path, text.clone())
        .is_err()
    {
        module.workspace.host.set_file_text(module.file, text);
    }
    body(module)
}

fn make(name: &str) -> FuzzedModule {
    let root = crate::input::scratch_folder(name);
    let path = root.join("fuzzed.mdl");
    std::fs::write(&path, "mdl 1.4;\n").expect("the scratch module can be written");
    let mut include: Vec<PathBuf> = corpus_root().into_iter().collect();
    include.push(root);
    let mut workspace = mdl_loader::load(&LoadOptions {
        include,
        paths: vec![path.clone()],
    })
    .expect("the fuzz workspace loads");
    let file = workspace
        .module(&path.to_string_lossy())
        .expect("the scratch module is in the workspace");
    FuzzedModule {
        workspace,
        path,
        file,
    }
}
