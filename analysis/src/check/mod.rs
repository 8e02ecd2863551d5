//! All diagnostics of one file: syntax, module structure, literals and
//! imports. Modules that declare a version newer than 1.4 get only their
//! syntax errors and one warning, until newer versions are supported: a
//! false error is worse than none.

mod constants;
mod functions;
mod imports;
mod literals;
mod names;
mod structure;
mod unresolved;

use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::input::{SourceFile, Workspace};
use crate::syntax::{MdlVersion, file_version, parse_file, syntax_diagnostics};

/// The newest version whose rules are checked.
pub const CHECKED_VERSION: MdlVersion = MdlVersion::V1_4;

#[salsa::tracked(returns(ref))]
pub fn file_diagnostics(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<Diagnostic> {
    let text = file.text(db);
    let tree = &parse_file(db, file).tree;
    let mut diagnostics = syntax_diagnostics(tree, text);
    let version = *file_version(db, file);
    if let Some(version) = version.filter(|version| *version > CHECKED_VERSION) {
        let range = structure::version_declaration_range(tree).unwrap_or(0..0);
        diagnostics.push(Diagnostic::warning(
            "unsupported-version",
            range,
            format!(
                "MDL {version} is newer than MDL {CHECKED_VERSION}, the version this checker knows: \
                 only the syntax of this module is checked"
            ),
        ));
    } else {
        diagnostics.extend(structure::check(file, tree, text, version));
        diagnostics.extend(literals::check(tree, text));
        diagnostics.extend(imports::check(db, workspace, file));
        diagnostics.extend(names::check(db, workspace, file));
        diagnostics.extend(functions::check(db, workspace, file));
        diagnostics.extend(constants::check(db, workspace, file));
        diagnostics.extend(unresolved::check(db, workspace, file));
        diagnostics.extend(
            crate::hir::infer::file_types(db, workspace, file)
                .diagnostics
                .iter()
                .cloned(),
        );
    }
    diagnostics.sort_by(|a, b| {
        (a.range.start, a.range.end, a.code).cmp(&(b.range.start, b.range.end, b.code))
    });
    diagnostics
}
