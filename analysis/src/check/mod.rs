//! All diagnostics of one file: syntax, module structure, literals and
//! imports. Modules that declare a version newer than 1.4 get only their
//! syntax errors and one warning, until newer versions are supported: a
//! false error is worse than none.

use crate::syntax::kind;
mod annotations;
mod constants;
mod declarations;
mod flow;
pub(crate) mod functions;
mod imports;
mod lints;
mod literals;
mod materials;
mod names;
mod resources;
mod structure;
mod tileset;
mod unresolved;
mod unused_import;

pub use tileset::{ResolvedTile, ResolvedTileset};

pub use unused_import::{UnusedImport, unused_imports};

use crate::db::Db;
use crate::diagnostic::{Diagnostic, Fix};
use crate::input::{SourceFile, Workspace};
use crate::syntax::{
    MdlVersion, NodeExt, file_version, parse_file, reserved_word_as_name, syntax_error_diagnostics,
};

/// The newest version whose rules are checked.
pub const CHECKED_VERSION: MdlVersion = MdlVersion::V1_4;

#[salsa::tracked(returns(ref))]
pub fn file_diagnostics(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<Diagnostic> {
    let text = file.text(db);
    let tree = &parse_file(db, file).tree;
    let version = *file_version(db, file);
    // Reserved words as names are reported with the other node checks for
    // the modules whose version reserves them.
    let mut diagnostics = syntax_error_diagnostics(tree, text);
    diagnostics.extend(crate::syntax::nested_comments(tree, text));
    if let Some(version) = version.filter(|version| *version > CHECKED_VERSION) {
        let range = structure::version_declaration_range(tree).unwrap_or(0..0);
        if !version.is_defined() {
            // NVIDIA's compiler refuses a version that no specification
            // defines, as it refuses the module.
            diagnostics.push(Diagnostic::error(
                "invalid-version",
                structure::version_number_range(tree).unwrap_or(range),
                format!(
                    "there is no MDL {version}: the MDL specifications define versions 1.0 to {} (MDL 1.4 section 4.1)",
                    MdlVersion::NEWEST_DEFINED
                ),
            ));
        } else {
            diagnostics.push(Diagnostic::warning(
                "unsupported-version",
                range,
                format!(
                    "MDL {version} is newer than MDL {CHECKED_VERSION}, the version this checker knows: \
                     only the syntax of this module is checked"
                ),
            ));
        }
    } else {
        let package_file = crate::modules::file_location(db, workspace, file)
            .is_some_and(|location| location.canonical.ends_with("/package.pkg"));
        diagnostics.extend(structure::check(file, tree, text, version, package_file));
        diagnostics.extend(node_checks(db, workspace, file));
        diagnostics.extend(imports::check(db, workspace, file));
        diagnostics.extend(unused_import::check(db, workspace, file));
        diagnostics.extend(names::check(db, workspace, file));
        diagnostics.extend(functions::check(db, workspace, file));
        diagnostics.extend(unresolved::check(db, workspace, file));
        diagnostics.extend(file_unit_diagnostics(db, workspace, file));
        diagnostics.extend(crate::hir::uniformity::file_uniformity_diagnostics(
            db, workspace, file,
        ));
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

/// The checks that run per unit (the material rules, the annotations'
/// meaning, resources), joined for the file: an edit re-runs those of the
/// edited declaration only.
fn file_unit_diagnostics(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<Diagnostic> {
    // The standard modules declare the distribution functions and
    // annotations themselves.
    if crate::modules::standard_module(db, workspace, file).is_some() {
        return Vec::new();
    }
    crate::hir::located_unit_diagnostics(db, file, |unit| unit_diagnostics(db, workspace, unit))
}

#[salsa::tracked(returns(ref))]
fn unit_diagnostics<'db>(
    db: &'db dyn Db,
    workspace: Workspace,
    unit: crate::syntax::units::Unit<'db>,
) -> Vec<Diagnostic> {
    let context = crate::hir::SyntaxContext::of_unit(db, workspace, unit);
    let tree = &crate::syntax::units::unit_tree(db, unit).tree;
    let types = crate::hir::infer::unit_types(db, workspace, unit);
    let mut out = materials::check_unit(db, workspace, context, tree, types);
    out.extend(annotations::check_unit(db, workspace, context, tree));
    out.extend(resources::check_unit(db, workspace, context, tree, types));
    out
}

/// The resource paths of a file that resolve, for document links: the
/// literal's range, the search root's index and the canonical path.
pub fn resource_targets(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
) -> Vec<(std::ops::Range<usize>, usize, String)> {
    let context = crate::hir::SyntaxContext::of_file(db, workspace, file);
    resources::resolved_paths(db, workspace, context, &parse_file(db, file).tree)
}

/// Where a resource path written in `file` resolves (section 2.2): the
/// search root's index and the canonical path.
pub fn resolve_resource(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    path: &str,
) -> Option<(usize, String)> {
    resources::resolve_path(db, workspace, file, path)
}

/// The tiles of a uv-tileset written in `file` (2.3): see
/// [`resources::resolve_tileset`].
pub fn resolve_tileset(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    path: &str,
    frame: Option<u32>,
) -> Option<ResolvedTileset> {
    resources::resolve_tileset(db, workspace, file, path, frame)
}

/// The node kinds that the node checks look at, by kind id.
fn interesting_kinds() -> &'static [bool] {
    static KINDS: std::sync::OnceLock<Vec<bool>> = std::sync::OnceLock::new();
    KINDS.get_or_init(|| {
        let language: tree_sitter::Language = tree_sitter_mdl::LANGUAGE.into();
        let mut table = vec![false; language.node_kind_count()];
        let named = [
            "integer_literal",
            "escape_sequence",
            "export_keyword",
            "return_statement",
            "constant_declaration",
            "enumerator",
            "array_type",
            "switch_body",
            "annotation",
            "cast_expression",
            "auto_type",
            "declarative_keyword",
            "struct_category_declaration",
            "operator_call",
            "unicode_identifier",
            "builtin_type",
            "struct_declaration",
            "annotation_declaration",
            "reserved_identifier",
            "function_declaration",
            "field_declaration",
            "expression_statement",
            "function_variant",
            "if_statement",
            "while_statement",
            "for_statement",
            "do_statement",
            "binary_expression",
        ];
        for kind in named {
            table[usize::from(language.id_for_node_kind(kind, true))] = true;
        }
        table[usize::from(language.id_for_node_kind(",", false))] = true;
        table
    })
}

/// The checks that look at single nodes, per top-level declaration: an
/// edit inside one body walks that declaration again, not the file.
fn node_checks(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<Diagnostic> {
    crate::hir::located_unit_diagnostics(db, file, |unit| unit_node_checks(db, workspace, unit))
}

/// The node checks of one unit, in one walk of its tree (each walk of a
/// large module costs milliseconds), calling them only for the kinds they
/// look at. ERROR subtrees are skipped; their syntax error is reported
/// already.
#[salsa::tracked(returns(ref))]
fn unit_node_checks<'db>(
    db: &'db dyn Db,
    workspace: Workspace,
    unit: crate::syntax::units::Unit<'db>,
) -> Vec<Diagnostic> {
    let text = unit.text(db);
    let context = crate::hir::constant::ConstantContext {
        db,
        workspace,
        file: *unit.file(db),
        text,
        names: crate::hir::resolve::unit_names(db, workspace, unit),
        unit: *unit.ordinal(db),
        types: crate::hir::infer::unit_types(db, workspace, unit),
    };
    let interesting = interesting_kinds();
    let mut diagnostics = Vec::new();
    let tree = &crate::syntax::units::unit_tree(db, unit).tree;
    crate::syntax::preorder_with_ancestors(tree, |node, ancestors| {
        if node.is_error() {
            return false;
        }
        if interesting
            .get(usize::from(node.kind_id()))
            .copied()
            .unwrap_or(false)
        {
            if node.node_kind() == kind::RESERVED_IDENTIFIER {
                diagnostics.push(reserved_word_as_name(node, text));
            }
            structure::check_node(node, text, &mut diagnostics);
            literals::check_node(node, ancestors, text, &mut diagnostics);
            constants::check_node(&context, node, &mut diagnostics);
            flow::check_node(&context, node, &mut diagnostics);
            declarations::check_node(&context, node, ancestors, &mut diagnostics);
            lints::check_node(node, text, &mut diagnostics);
        }
        true
    });
    diagnostics
}

/// The codes whose diagnostics have quick fixes ([`fixes`]).
pub const FIXED_CODES: [&str; 4] = [
    "missing-version",
    "module-not-imported",
    "unknown-name",
    "unused-import",
];

/// The quick fixes of the diagnostic `code` reported at `range`: each
/// code's handler stands next to the check that reports it. None for a
/// module of a version the checks do not know.
pub fn fixes(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    code: &str,
    range: std::ops::Range<usize>,
) -> Vec<Fix> {
    if newer_than_checked(db, file) {
        return Vec::new();
    }
    let written = file.text(db).get(range.clone()).unwrap_or_default();
    match code {
        "missing-version" => structure::missing_version_fixes(),
        "module-not-imported" => {
            unresolved::module_not_imported_fixes(db, workspace, file, written)
        }
        "unknown-name" => unresolved::unknown_name_fixes(db, workspace, file, written),
        "unused-import" => unused_import::unused_import_fixes(db, workspace, file, range),
        _ => Vec::new(),
    }
}

/// One fix of every diagnostic of `code` in the file at once, where the
/// code has one (`unused-import`: all unused imports removed).
pub fn fix_all(db: &dyn Db, workspace: Workspace, file: SourceFile, code: &str) -> Option<Fix> {
    if newer_than_checked(db, file) {
        return None;
    }
    match code {
        "unused-import" => unused_import::remove_all_unused_imports(db, workspace, file),
        _ => None,
    }
}

/// Whether the module declares a version newer than the checks know: it
/// gets no findings and no fixes.
pub(crate) fn newer_than_checked(db: &dyn Db, file: SourceFile) -> bool {
    crate::syntax::file_version(db, file).is_some_and(|version| version > CHECKED_VERSION)
}
