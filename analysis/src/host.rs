//! The host's handle on the analysis: it sets inputs (file texts, search
//! roots) and asks for answers. The analysis itself never touches disk.

use std::collections::BTreeMap;
use std::ops::Range;

use salsa::Setter;
use tree_sitter::{InputEdit, Point};

pub use crate::archive::ArchiveListing;
use crate::archive::ArchiveProblem;
use crate::check::file_diagnostics;
use crate::db::{ExecutionLog, RootDatabase};
use crate::diagnostic::Diagnostic;
use crate::input::{SearchRoot, SourceFile, Workspace};
use crate::modules::{STANDARD_ROOT_NAME, StdModule};
use crate::syntax::{ParsedFile, parse_incrementally};

pub use crate::modules::FileLocation;

/// A file known to the analysis.
pub type FileId = SourceFile;

pub struct AnalysisHost {
    db: RootDatabase,
    workspace: Workspace,
    /// The standard modules, always the first search root.
    standard_root: SearchRoot,
}

impl Default for AnalysisHost {
    fn default() -> Self {
        Self::new()
    }
}

impl AnalysisHost {
    pub fn new() -> Self {
        Self::with_database(RootDatabase::default())
    }

    /// A host whose database records the queries it executes, for tests
    /// of what an edit recomputes.
    pub fn logging_executions() -> (Self, ExecutionLog) {
        let (db, log) = RootDatabase::logging_executions();
        (Self::with_database(db), log)
    }

    fn with_database(db: RootDatabase) -> Self {
        let mut files = BTreeMap::new();
        for module in StdModule::ALL {
            if let Some(source) = module.source() {
                let file = SourceFile::new(&db, source.to_string(), ParsedFile::of(source));
                files.insert(module.canonical_path(), file);
            }
        }
        let standard_root = SearchRoot {
            name: STANDARD_ROOT_NAME.to_string(),
            files,
        };
        let workspace = Workspace::new(&db, vec![standard_root.clone()], Vec::new());
        AnalysisHost {
            db,
            workspace,
            standard_root,
        }
    }

    /// A new file with its text; it takes part in module resolution once a
    /// search root lists it.
    pub fn add_file(&mut self, text: String) -> FileId {
        let syntax = ParsedFile::of(&text);
        SourceFile::new(&self.db, text, syntax)
    }

    /// Replaces the whole text of a file (and parses it from scratch).
    pub fn set_file_text(&mut self, file: FileId, text: String) {
        let syntax = ParsedFile::of(&text);
        file.set_text(&mut self.db).to(text);
        file.set_syntax(&mut self.db).to(syntax);
    }

    /// Empties a file that no host will ask about again (a document that
    /// only the client held, now closed), and lets go of what was computed
    /// from its text: salsa keeps a query's last result until the query
    /// runs again, so the file's diagnostics run once more, on nothing,
    /// which drops its units and every result of theirs.
    pub fn forget_file(&mut self, file: FileId) {
        self.set_file_text(file, String::new());
        let _ = self.diagnostics(file);
    }

    /// Replaces the bytes `range` of the file's text by `replacement`,
    /// reparsing incrementally from the old tree. Panics if the range is
    /// not on character boundaries of the current text.
    pub fn edit_file(&mut self, file: FileId, range: Range<usize>, replacement: &str) {
        let old_text = file.text(&self.db);
        let mut new_text = String::with_capacity(old_text.len() + replacement.len());
        new_text.push_str(&old_text[..range.start]);
        new_text.push_str(replacement);
        new_text.push_str(&old_text[range.end..]);
        let edit = InputEdit {
            start_byte: range.start,
            old_end_byte: range.end,
            new_end_byte: range.start + replacement.len(),
            start_position: point_at(old_text, range.start),
            old_end_position: point_at(old_text, range.end),
            new_end_position: point_at(&new_text, range.start + replacement.len()),
        };
        let mut old_tree = file.syntax(&self.db).tree.clone();
        old_tree.edit(&edit);
        let tree = parse_incrementally(&new_text, Some(&old_tree));
        file.set_text(&mut self.db).to(new_text);
        file.set_syntax(&mut self.db).to(ParsedFile { tree });
    }

    /// The semantic model as a compiler reads it.
    pub fn program(&self) -> crate::program::Program<'_> {
        crate::program::Program {
            db: &self.db,
            workspace: self.workspace,
        }
    }

    pub fn file_text(&self, file: FileId) -> &str {
        file.text(&self.db)
    }

    /// The search roots in priority order: each a name (its directory, for
    /// messages) and its files by canonical path (`/a/b/m.mdl`). The
    /// standard modules come before them all.
    pub fn set_search_roots(&mut self, roots: Vec<(String, BTreeMap<String, FileId>)>) {
        let roots = std::iter::once(self.standard_root.clone())
            .chain(
                roots
                    .into_iter()
                    .map(|(name, files)| SearchRoot { name, files }),
            )
            .collect();
        self.workspace.set_roots(&mut self.db).to(roots);
    }

    /// The resource files (textures, light profiles, measurements, images)
    /// below each search root set by [`Self::set_search_roots`], in the
    /// same order, by canonical path (`/a/b/tex.png`).
    pub fn set_resource_files(
        &mut self,
        resources: Vec<BTreeMap<String, crate::input::ResourceFile>>,
    ) {
        let resources = std::iter::once(BTreeMap::new()).chain(resources).collect();
        self.workspace.set_resources(&mut self.db).to(resources);
    }

    /// A path for messages: the search root's name and the canonical path
    /// (`<standard modules>/df.mdl` for a standard module).
    pub fn file_path(&self, file: FileId) -> Option<String> {
        let location = self.file_location(file)?;
        let root = &self.workspace.roots(&self.db)[location.root];
        Some(format!("{}{}", root.name, location.canonical))
    }

    pub fn file_location(&self, file: FileId) -> Option<&FileLocation> {
        crate::modules::file_location(&self.db, self.workspace, file)
    }

    /// The symbol at a byte offset of the file: a use of a name or a
    /// declaration's name.
    pub fn symbol_at(&self, file: FileId, offset: usize) -> Option<crate::ide::SymbolInfo> {
        crate::ide::symbol_at(&self.db, self.workspace, file, offset)
    }

    /// The type at a byte offset, as MDL writes it.
    pub fn type_at(&self, file: FileId, offset: usize) -> Option<String> {
        crate::ide::type_at(&self.db, self.workspace, file, offset)
            .map(|ty| crate::hir::signatures::describe_type(&self.db, &ty))
    }

    /// The `anno::enable_if` conditions of the parameters of the function
    /// or material `name` declared in `file` (its first declaration of
    /// that name), each evaluated (section 18) for the `given` argument
    /// values by parameter name; the other parameters take their defaults.
    pub fn enable_if_conditions(
        &self,
        file: FileId,
        name: &str,
        given: &std::collections::HashMap<String, crate::hir::enable_if::ArgumentValue>,
    ) -> Vec<crate::hir::enable_if::EvaluatedCondition> {
        let items = crate::hir::module_items(&self.db, file);
        let Some((index, _)) = items
            .indexed_named(name)
            .find(|(_, item)| item.kind == crate::hir::ItemKind::Function)
        else {
            return Vec::new();
        };
        crate::hir::enable_if::evaluate_item_conditions(
            &self.db,
            self.workspace,
            crate::types::ItemRef { file, index },
            given,
        )
    }

    /// The module-level declarations of a file in source order, for an
    /// outline; enum values follow their enum with `parent` set.
    pub fn outline(&self, file: FileId) -> Vec<crate::ide::outline::OutlineEntry> {
        crate::ide::outline::outline(&self.db, self.workspace, file)
    }

    /// The files of the search roots the host set (the standard modules'
    /// aside), each once.
    fn user_files(&self) -> Vec<FileId> {
        let mut files: Vec<FileId> = self
            .workspace
            .roots(&self.db)
            .iter()
            .skip(1)
            .flat_map(|root| root.files.values().copied())
            .collect();
        files.sort_by_key(|file| format!("{file:?}"));
        files.dedup();
        files
    }

    /// Every place that names what the name at `offset` names, its
    /// declarations included, across the search roots' files.
    pub fn references(&self, file: FileId, offset: usize) -> Vec<(FileId, Range<usize>)> {
        let Some((target, _)) =
            crate::ide::references::target_at(&self.db, self.workspace, file, offset)
        else {
            return Vec::new();
        };
        let mut files = self.user_files();
        if !files.contains(&file) {
            files.push(file);
        }
        crate::ide::references::references(&self.db, self.workspace, &files, &target)
    }

    /// The edits that rename what the name at `offset` names, or why that
    /// is refused.
    pub fn rename(
        &self,
        file: FileId,
        offset: usize,
        new_name: &str,
    ) -> Result<Vec<(FileId, Range<usize>)>, String> {
        let (target, _) = crate::ide::references::target_at(&self.db, self.workspace, file, offset)
            .ok_or_else(|| "there is no name to rename here".to_string())?;
        if let Some(problem) =
            crate::ide::references::rename_problem(&self.db, self.workspace, &target, new_name)
        {
            return Err(problem);
        }
        Ok(self.references(file, offset))
    }

    /// The name at `offset` that a rename would change, if one may be.
    pub fn rename_range(&self, file: FileId, offset: usize) -> Option<Range<usize>> {
        let (target, name) =
            crate::ide::references::target_at(&self.db, self.workspace, file, offset)?;
        if crate::modules::standard_module(&self.db, self.workspace, target.file()).is_some() {
            return None;
        }
        self.references(file, offset)
            .into_iter()
            .find(|(in_file, range)| {
                *in_file == file && range.start <= offset && offset <= range.end
            })
            .map(|(_, range)| range)
            .filter(|range| range.len() == name.len())
    }

    /// The file's imports that resolve to a module file: the package
    /// path's range and the module.
    pub fn import_targets(&self, file: FileId) -> Vec<(Range<usize>, FileId)> {
        crate::modules::module_imports(&self.db, self.workspace, file)
            .iter()
            .filter_map(|import| match import.target {
                Ok(crate::modules::ModuleRef::File(target)) => {
                    Some((import.path_range.clone(), target))
                }
                _ => None,
            })
            .collect()
    }

    /// The file's unused imports (the `unused-import` hints, section 15.1)
    /// for a "remove unused import" fix: (the diagnostic's range, the range
    /// to delete). The deletion takes the whole line of a declaration alone
    /// on its line, or one name of a list with its comma.
    pub fn unused_import_removals(&self, file: FileId) -> Vec<(Range<usize>, Range<usize>)> {
        if crate::check::newer_than_checked(&self.db, file) {
            return Vec::new();
        }
        crate::check::unused_imports(&self.db, self.workspace, file)
            .iter()
            .map(|unused| (unused.range.clone(), unused.removal.clone()))
            .collect()
    }

    /// The resource paths of the file that resolve (section 2.2): the
    /// string literal's range, the search root's index (0 is the standard
    /// modules') and the canonical path.
    pub fn resource_targets(&self, file: FileId) -> Vec<(Range<usize>, usize, String)> {
        crate::check::resource_targets(&self.db, self.workspace, file)
    }

    /// The overloads of the call around `offset`, the resolved one and the
    /// parameter at the cursor.
    pub fn signature_help(
        &self,
        file: FileId,
        offset: usize,
    ) -> Option<crate::ide::signature_help::SignatureHelp> {
        crate::ide::signature_help::signature_help(&self.db, self.workspace, file, offset)
    }

    /// Where each line of the file starts (memoized per text).
    pub fn line_index(&self, file: FileId) -> &crate::line_index::LineIndex {
        crate::line_index::line_index(&self.db, file)
    }

    /// The file's syntax tree as text ([`crate::syntax::render_tree`]).
    pub fn syntax_tree_text(&self, file: FileId) -> String {
        crate::syntax::render_tree(&file.syntax(&self.db).tree, self.file_text(file))
    }

    /// The foldable blocks, lists and comments of the file.
    pub fn folds(&self, file: FileId) -> Vec<crate::ide::structure::Fold> {
        crate::ide::structure::folds(&self.db, file)
    }

    /// The syntax nodes' ranges around `offset`, innermost first.
    pub fn selection_ranges(&self, file: FileId, offset: usize) -> Vec<Range<usize>> {
        crate::ide::structure::selection_ranges(&self.db, file, offset)
    }

    /// The keyword or name at `offset`, and its range.
    pub fn word_at(&self, file: FileId, offset: usize) -> Option<(String, Range<usize>)> {
        crate::ide::structure::word_at(&self.db, file, offset)
    }

    /// The fields of the struct declared at `range`.
    pub fn struct_fields(
        &self,
        file: FileId,
        range: Range<usize>,
    ) -> Vec<crate::ide::structure::StructField> {
        crate::ide::structure::struct_fields(&self.db, file, range)
    }

    /// The struct field or vector component under `offset`, for hover.
    pub fn field_hover(
        &self,
        file: FileId,
        offset: usize,
    ) -> Option<crate::ide::structure::FieldHover> {
        crate::ide::structure::field_hover(&self.db, self.workspace, file, offset)
    }

    /// The edits that format the file (`docs/formatting.md`), or only
    /// those that touch `range`: byte ranges of its text with their
    /// replacements, sorted and non-overlapping. A file with syntax errors
    /// gets the first error instead.
    pub fn format_edits(
        &self,
        file: FileId,
        range: Option<Range<usize>>,
    ) -> Result<Vec<(Range<usize>, String)>, crate::format::FormatError> {
        crate::format::format_edits(self.file_text(file), range)
    }

    /// What the module offers importers, for `mdl-lsp inspect`.
    pub fn module_summary(&self, file: FileId) -> crate::ide::inspect::ModuleSummary {
        crate::ide::inspect::module_summary(&self.db, self.workspace, file)
    }

    /// The file of a module named `::a::b` (or `a::b`), if a search root
    /// lists it.
    pub fn module_file(&self, name: &str) -> Option<FileId> {
        crate::modules::module_file(&self.db, self.workspace, name)
    }

    /// What to offer at a byte offset, by context (`ide::completion`):
    /// import paths, module members after `m::`, members after `value.`,
    /// annotations, named arguments, the names in scope and the keywords
    /// of the position, those of the expected type first.
    pub fn completions(
        &self,
        file: FileId,
        offset: usize,
    ) -> Vec<crate::ide::completion::Completion> {
        crate::ide::completion::completions(&self.db, self.workspace, file, offset)
    }

    /// The signature and the annotations' documentation of the declaration
    /// a completion item names (`completionItem/resolve`).
    pub fn resolve_completion(
        &self,
        declaration: &crate::ide::completion::CompletionDeclaration,
    ) -> Option<crate::ide::completion::CompletionDetails> {
        crate::ide::completion::resolve(&self.db, self.workspace, declaration)
    }

    /// What every name of the file is, for semantic highlighting.
    pub fn semantic_tokens(&self, file: FileId) -> Vec<crate::ide::semantic::Token> {
        crate::ide::semantic::semantic_tokens(&self.db, self.workspace, file)
    }

    /// What the annotations of the symbol at a byte offset say: display
    /// name, description, ranges, deprecation, a parameter's enable_if.
    pub fn hover_notes(&self, file: FileId, offset: usize) -> Vec<String> {
        crate::ide::hover_notes::hover_notes(&self.db, self.workspace, file, offset)
    }

    /// Parameter names for the positional arguments of the resolved calls
    /// in `range`: (the argument's start, the parameter's name).
    pub fn parameter_hints(&self, file: FileId, range: Range<usize>) -> Vec<(usize, String)> {
        crate::ide::arguments::parameter_hints(&self.db, self.workspace, file, range)
    }

    /// The inlay hints of the calls and declarations in `range`, sorted by
    /// offset (`ide::inlay_hints`).
    pub fn inlay_hints(
        &self,
        file: FileId,
        range: Range<usize>,
    ) -> Vec<crate::ide::inlay_hints::InlayHintData> {
        crate::ide::inlay_hints::inlay_hints(&self.db, self.workspace, file, range)
    }

    /// Module-level declarations of the search roots' files whose names
    /// contain the query's characters in order.
    pub fn workspace_symbols(&self, query: &str) -> Vec<crate::ide::outline::WorkspaceSymbol> {
        crate::ide::outline::workspace_symbols(&self.db, &self.user_files(), query)
    }

    /// The MDL 1.4 section that specifies the declaration at `range` of a
    /// standard module (`None` for other files).
    pub fn spec_section(&self, file: FileId, range: Range<usize>) -> Option<String> {
        crate::ide::spec_sections::declaration_section(&self.db, self.workspace, file, range)
    }

    /// For the function whose name is at `name_range`: the name ranges of
    /// its first declaration and of the declaration with its body
    /// (section 12: a prototype may come first).
    pub fn function_declarations(
        &self,
        file: FileId,
        name_range: Range<usize>,
    ) -> Option<(Range<usize>, Option<Range<usize>>)> {
        crate::ide::function_declarations(&self.db, self.workspace, file, name_range)
    }

    /// The declaration of the struct or enum type of what is at `offset`
    /// (a name or an expression): its file and name range.
    pub fn type_definition(&self, file: FileId, offset: usize) -> Option<(FileId, Range<usize>)> {
        crate::ide::type_definition(&self.db, self.workspace, file, offset)
    }

    /// For the resolved call around `offset`: its positional arguments with
    /// the parameter names they bind, as (argument range, name).
    pub fn positional_arguments(&self, file: FileId, offset: usize) -> Vec<(Range<usize>, String)> {
        crate::ide::arguments::positional_arguments(&self.db, self.workspace, file, offset)
    }

    /// The colour literals of the file: each call's range and its colour.
    pub fn color_literals(&self, file: FileId) -> Vec<(Range<usize>, [f32; 3])> {
        crate::ide::colors::color_literals(&self.db, file)
    }

    /// The edit that makes `value` the default of a material's parameter:
    /// the preview's write-back of a value moved in its panel.
    pub fn parameter_default_edit(
        &self,
        file: FileId,
        material: &str,
        parameter: &str,
        value: &crate::ide::parameter_edit::EditedValue,
    ) -> Result<crate::ide::parameter_edit::SourceEdit, String> {
        crate::ide::parameter_edit::parameter_default_edit(
            &self.program(),
            file,
            material,
            parameter,
            value,
        )
    }

    /// The quick fixes of the diagnostic `code` reported at `range`.
    pub fn fixes(
        &self,
        file: FileId,
        code: &str,
        range: Range<usize>,
    ) -> Vec<crate::diagnostic::Fix> {
        crate::check::fixes(&self.db, self.workspace, file, code, range)
    }

    /// One fix of every diagnostic of `code` in the file, where it has one.
    pub fn fix_all(&self, file: FileId, code: &str) -> Option<crate::diagnostic::Fix> {
        crate::check::fix_all(&self.db, self.workspace, file, code)
    }

    /// The names visible at a byte offset.
    pub fn scope_at(&self, file: FileId, offset: usize) -> Vec<crate::ide::ScopeEntry> {
        crate::ide::scope_at(&self.db, self.workspace, file, offset)
    }

    /// The body IR of each top-level declaration of a file, with where
    /// the declaration starts in the file (the body's offsets are its own,
    /// relative to that start).
    pub fn bodies(&self, file: FileId) -> Vec<(usize, &crate::hir::body::Body)> {
        crate::syntax::units::units_with_starts(&self.db, file)
            .map(|(unit, start)| (start, crate::hir::body::unit_body(&self.db, unit)))
            .collect()
    }

    /// Opens an archive's bytes (section 24) and adds its manifest and
    /// modules as files. The host then lists the modules in the archive's
    /// search root like any other file, and asks for
    /// [`Self::archive_diagnostics`].
    pub fn open_archive(
        &mut self,
        root: usize,
        file_name: &str,
        bytes: &[u8],
    ) -> Result<ArchiveListing, ArchiveProblem> {
        self.open_archive_from(root, file_name, std::io::Cursor::new(bytes))
    }

    /// [`Self::open_archive`] over a reader of the archive, which is read
    /// only as far as its directory, MANIFEST and modules need: textures
    /// inside an archive are never read.
    pub fn open_archive_from(
        &mut self,
        root: usize,
        file_name: &str,
        reader: impl std::io::Read + std::io::Seek,
    ) -> Result<ArchiveListing, ArchiveProblem> {
        let contents = crate::archive::open_archive_from(file_name, reader)?;
        let manifest = self.add_file(contents.manifest);
        let modules = contents
            .modules
            .into_iter()
            .map(|(canonical, text)| (canonical, self.add_file(text)))
            .collect();
        Ok(ArchiveListing {
            root,
            name: file_name.to_string(),
            manifest,
            modules,
            problems: contents.problems,
        })
    }

    /// The archive's problems: container rules, the manifest against the
    /// modules, and modules that the search root also holds outside the
    /// archive (24.1.3). All are located in the manifest.
    pub fn archive_diagnostics(&self, archive: &ArchiveListing) -> Vec<Diagnostic> {
        crate::archive::listing_diagnostics(&self.db, self.workspace, archive)
    }

    /// Warnings for the archive's dependencies that the installed archives
    /// do not satisfy, and for imports from other archives that no
    /// dependency declares (24.2.2).
    pub fn archive_dependency_diagnostics(
        &self,
        archive: &ArchiveListing,
        installed: &[ArchiveListing],
    ) -> Vec<Diagnostic> {
        crate::archive::dependency_diagnostics(&self.db, self.workspace, archive, installed)
    }

    /// Every diagnostic of the file, sorted by position.
    pub fn diagnostics(&self, file: FileId) -> &[Diagnostic] {
        file_diagnostics(&self.db, self.workspace, file)
    }
}

/// The tree-sitter point (row, byte column) of a byte offset.
fn point_at(text: &str, offset: usize) -> Point {
    let before = &text[..offset];
    let row = before.matches('\n').count();
    Point::new(
        row,
        offset - before.rfind('\n').map_or(0, |newline| newline + 1),
    )
}
