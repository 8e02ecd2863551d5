//! A material from MDL for the commands (`--mdl`): the workspace loaded
//! from the search paths as `mdl-lsp check` loads it (`-I`,
//! `MDL_SYSTEM_PATH`, `MDL_USER_PATH`, the module's own folder), the
//! module compiled (`compile`), its measured data found on disk, and the
//! compiler's messages rendered like rustc's with their MDL lines.

use std::collections::HashMap;
use std::path::PathBuf;

use codespan_reporting::diagnostic::{Diagnostic, Label};
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term::{self, termcolor};
use mdl_analysis::{FileId, Severity};
use mdl_loader::{LoadOptions, Workspace};

use crate::compile::{CompileMessage, Compiled};

/// What names the material: the module (a file or `::a::b`) and, where it
/// exports several, the material.
pub struct MdlSource {
    pub include: Vec<PathBuf>,
    pub module: String,
    pub name: Option<String>,
}

/// A compiled material with its warnings, rendered.
pub struct LoadedMaterial {
    pub compiled: Compiled,
    pub warnings: String,
}

/// Why no material was loaded.
#[derive(Debug)]
pub enum LoadError {
    /// The search paths or the module could not be read.
    Workspace(String),
    /// The module does not compile: the messages, rendered.
    Compile(String),
}

/// Loads and compiles the material.
pub fn load(source: &MdlSource) -> Result<LoadedMaterial, LoadError> {
    let (workspace, file) = open(source).map_err(LoadError::Workspace)?;
    compile_in(&workspace, file, source.name.as_deref())
}

/// Compiles a material of a module of a loaded workspace (the one module
/// exports where `name` is `None`), its resources found on disk.
pub fn compile_in(
    workspace: &Workspace,
    file: FileId,
    name: Option<&str>,
) -> Result<LoadedMaterial, LoadError> {
    let mut compiled = crate::compile::compile(&workspace.host, file, name)
        .map_err(|errors| LoadError::Compile(render(workspace, &errors)))?;
    let mut warnings = render(workspace, &compiled.warnings);
    resolve_resources(workspace, file, &mut compiled);
    for warning in crate::resources::invalidate_unreadable(&mut compiled.material) {
        warnings.push_str(&warning);
        warnings.push_str("\n\n");
    }
    Ok(LoadedMaterial { compiled, warnings })
}

/// The workspace and the module's file in it.
pub fn open(source: &MdlSource) -> Result<(Workspace, FileId), String> {
    let paths = if mdl_loader::is_module_name(&source.module) {
        Vec::new()
    } else {
        vec![PathBuf::from(&source.module)]
    };
    let mut workspace = mdl_loader::load(&LoadOptions {
        include: source.include.clone(),
        paths,
    })?;
    let file = workspace.module(&source.module)?;
    Ok((workspace, file))
}

/// Measured data named relative to the module (2.2) is found beside it;
/// a path from a search root's top (`/a/b.mbsdf`) in the first root that
/// holds it.
fn resolve_resources(workspace: &Workspace, file: FileId, compiled: &mut Compiled) {
    if let Some(directory) = workspace.loaded(file).and_then(|(path, _)| path.parent()) {
        compiled.material.resolve_resource_paths(directory);
    }
    // The first search root that holds a path wins (2.2).
    let mut by_root: Vec<_> = workspace.resource_paths.iter().collect();
    by_root.sort_by_key(|((root, _), _)| *root);
    let mut rooted: HashMap<&str, &PathBuf> = HashMap::new();
    for ((_, canonical), path) in by_root {
        rooted.entry(canonical.as_str()).or_insert(path);
    }
    compiled.material.visit_resource_paths(&mut |path| {
        if let Some(found) = rooted.get(path.as_str()) {
            *path = found.to_string_lossy().into_owned();
        }
    });
}

/// The messages as rustc renders its own: severity, message, the MDL
/// lines they point at.
pub fn render(workspace: &Workspace, messages: &[CompileMessage]) -> String {
    let mut files = SimpleFiles::new();
    let mut ids = HashMap::new();
    let mut source_of = |file: FileId| {
        *ids.entry(file).or_insert_with(|| {
            let name = workspace
                .loaded(file)
                .map(|(_, loaded)| loaded.display.clone())
                .or_else(|| workspace.host.file_path(file))
                .unwrap_or_else(|| "<module>".to_string());
            files.add(name, workspace.host.file_text(file).to_string())
        })
    };
    let reports: Vec<Diagnostic<usize>> = messages
        .iter()
        .map(|message| {
            let source = source_of(message.file);
            let report = match message.severity {
                Severity::Error => Diagnostic::error(),
                _ => Diagnostic::warning(),
            };
            report
                .with_message(&message.message)
                .with_labels(vec![Label::primary(source, message.range.clone())])
        })
        .collect();
    let mut buffer = termcolor::Buffer::no_color();
    let config = term::Config::default();
    for report in &reports {
        let _ = term::emit_to_write_style(&mut buffer, &config, &files, report);
    }
    String::from_utf8_lossy(buffer.as_slice()).into_owned()
}
