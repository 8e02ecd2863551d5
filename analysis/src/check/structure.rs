//! The shape of a module (sections 4, 6.2, 11.3, 15.1): the version
//! declaration first, then imports, then the module annotation, then
//! declarations; no variables at module level; `export` only there; and
//! no syntax that only later MDL versions have.

use crate::syntax::{NodeExt, field, kind};
use std::ops::Range;

use tree_sitter::{Node, Tree};

use super::CHECKED_VERSION;
use crate::diagnostic::{Diagnostic, Fix};
use crate::input::SourceFile;
use crate::syntax::MdlVersion;

pub fn version_declaration_range(tree: &Tree) -> Option<Range<usize>> {
    let root = tree.root_node();
    let mut cursor = root.walk();
    root.named_children(&mut cursor)
        .find(|item| item.node_kind() == kind::VERSION_DECLARATION)
        .map(|item| item.byte_range())
}

/// `package_file`: the file is a `package.pkg` (section 15.7), which holds
/// a version, imports and the package annotation only.
pub fn check(
    file: SourceFile,
    tree: &Tree,
    text: &str,
    version: Option<MdlVersion>,
    package_file: bool,
) -> Vec<Diagnostic> {
    let mut diagnostics = Vec::new();
    check_module_order(file, tree, text, version, &mut diagnostics);
    let root = tree.root_node();
    let mut cursor = root.walk();
    for item in root.named_children(&mut cursor) {
        match (item.node_kind(), package_file) {
            ("package_annotation", false) => diagnostics.push(Diagnostic::error(
                "package-annotation-in-module",
                item.byte_range(),
                "package annotations belong in the package's `package.pkg` file; a module has `module [[ ... ]];` (MDL 1.4 sections 15.6 and 15.7)",
            )),
            ("module_annotation", true) => diagnostics.push(Diagnostic::error(
                "module-annotation-in-package",
                item.byte_range(),
                "a `package.pkg` file annotates its package with `package [[ ... ]];` (MDL 1.4 section 15.7)",
            )),
            ("version_declaration" | "import_declaration" | "using_declaration" | "package_annotation" | "comment", true)
            | (_, false) => {}
            (_, true) if !item.is_error() => diagnostics.push(Diagnostic::error(
                "declaration-in-package",
                item.byte_range(),
                "a `package.pkg` file holds a version, imports and the package annotation only (MDL 1.4 section 15.7)",
            )),
            _ => {}
        }
    }
    diagnostics
}

/// Where a module-level item may stand, in the order of Appendix A.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Stage {
    Start,
    Version,
    Imports,
    ModuleAnnotation,
    Declarations,
}

fn check_module_order(
    file: SourceFile,
    tree: &Tree,
    text: &str,
    version: Option<MdlVersion>,
    out: &mut Vec<Diagnostic>,
) {
    let root = tree.root_node();
    let mut cursor = root.walk();
    let items: Vec<Node> = root
        .named_children(&mut cursor)
        .filter(|item| item.node_kind() != kind::COMMENT && !item.is_error())
        .collect();
    let mut stage = Stage::Start;
    let mut first_version: Option<Range<usize>> = None;
    let mut first_module_annotation: Option<Range<usize>> = None;
    for item in &items {
        match item.node_kind() {
            kind::VERSION_DECLARATION => {
                if first_version.is_some() {
                    out.push(Diagnostic::error(
                        "duplicate-version",
                        item.byte_range(),
                        "a module has one version declaration (MDL 1.4 section 4.1)",
                    ));
                    continue;
                }
                first_version = Some(item.byte_range());
                if stage > Stage::Start {
                    out.push(Diagnostic::error(
                        "version-not-first",
                        item.byte_range(),
                        "the version declaration must come first in a module, before any import or declaration (MDL 1.4 section 4.1)",
                    ));
                }
                check_version_number(*item, text, out);
                stage = stage.max(Stage::Version);
            }
            kind::IMPORT_DECLARATION | kind::USING_DECLARATION => {
                if stage > Stage::Imports {
                    out.push(Diagnostic::error(
                        "import-after-declaration",
                        item.byte_range(),
                        "imports must come before the module annotation and all declarations (MDL 1.4 section 15.1)",
                    ));
                }
                stage = stage.max(Stage::Imports);
            }
            kind::MODULE_ANNOTATION => {
                if let Some(first) = &first_module_annotation {
                    out.push(
                        Diagnostic::error(
                            "duplicate-module-annotation",
                            item.byte_range(),
                            "a module has at most one module annotation block (MDL 1.4 section 15.6)",
                        )
                        .with_related(file, first.clone(), "the first module annotation"),
                    );
                } else if stage > Stage::ModuleAnnotation {
                    out.push(Diagnostic::error(
                        "misplaced-module-annotation",
                        item.byte_range(),
                        "the module annotation must come after the imports and before all declarations (MDL 1.4 section 15.6)",
                    ));
                }
                first_module_annotation.get_or_insert(item.byte_range());
                stage = stage.max(Stage::ModuleAnnotation);
            }
            kind::PACKAGE_ANNOTATION => {}
            kind::VARIABLE_DECLARATION => {
                out.push(Diagnostic::error(
                    "global-variable",
                    item.byte_range(),
                    "MDL has no global variables; declare a constant with `const` instead (MDL 1.4 sections 4.3 and 6.2)",
                ));
                stage = Stage::Declarations;
            }
            _ => stage = Stage::Declarations,
        }
    }
    if first_version.is_none() && version.is_none() {
        let range = items
            .first()
            .map_or(0..0, |item| item.start_byte()..item.start_byte());
        out.push(Diagnostic::error(
            "missing-version",
            range,
            format!("a module must start with its MDL version declaration, such as `mdl {CHECKED_VERSION};` (MDL 1.4 section 4.1)"),
        ));
    }
}

/// The fix of `missing-version`: the version declaration at the start.
pub(crate) fn missing_version_fixes() -> Vec<Fix> {
    vec![Fix::insert(
        format!("Insert `mdl {CHECKED_VERSION};`"),
        0,
        format!("mdl {CHECKED_VERSION};\n"),
    )]
}

/// The version number of the first version declaration, `1.4` in
/// `mdl 1.4;`.
pub fn version_number_range(tree: &Tree) -> Option<Range<usize>> {
    let root = tree.root_node();
    let mut cursor = root.walk();
    let declaration = root
        .named_children(&mut cursor)
        .find(|item| item.node_kind() == kind::VERSION_DECLARATION)?;
    Some(declaration.field(field::VERSION)?.byte_range())
}

fn check_version_number(declaration: Node, text: &str, out: &mut Vec<Diagnostic>) {
    let Some(literal) = declaration.field(field::VERSION) else {
        return;
    };
    let written = &text[literal.byte_range()];
    let message = match MdlVersion::parse(written) {
        None => format!(
            "`{written}` is no MDL version: write the major and minor number, such as `{CHECKED_VERSION}` (MDL 1.4 section 4.1)"
        ),
        Some(version) if version.major == 0 => {
            format!("there is no MDL {version}: the first version is 1.0")
        }
        Some(_) => return,
    };
    out.push(Diagnostic::error(
        "invalid-version",
        literal.byte_range(),
        message,
    ));
}

/// Syntax of MDL versions after 1.4 that the grammar accepts: the node's
/// description ("... are") and the range to report.
fn newer_feature(node: Node, text: &str) -> Option<(&'static str, Range<usize>)> {
    let keyword = || {
        node.child(0)
            .map_or(node.byte_range(), |first| first.byte_range())
    };
    let child = |name| node.field(name).map(|child| child.byte_range());
    match node.node_kind() {
        kind::CAST_EXPRESSION => Some(("cast expressions are", keyword())),
        kind::AUTO_TYPE => Some(("the `auto` type is", node.byte_range())),
        kind::DECLARATIVE_KEYWORD => Some((
            "declarative functions and structures are",
            node.byte_range(),
        )),
        kind::STRUCT_CATEGORY_DECLARATION => Some(("structure categories are", keyword())),
        kind::OPERATOR_CALL => Some(("operator functions are", keyword())),
        kind::UNICODE_IDENTIFIER => Some(("quoted module names are", node.byte_range())),
        "builtin_type" if &text[node.byte_range()] == "hair_bsdf" => {
            Some(("the `hair_bsdf` type is", node.byte_range()))
        }
        kind::STRUCT_DECLARATION => {
            child(field::CATEGORY).map(|range| ("structure categories are", range))
        }
        kind::ANNOTATION_DECLARATION => child(field::ANNOTATIONS)
            .map(|range| ("annotations on annotation declarations are", range)),
        "," if node
            .next_sibling()
            .is_some_and(|next| matches!(next.node_kind(), ")" | "}" | "]]")) =>
        {
            Some(("trailing commas are", node.byte_range()))
        }
        _ => None,
    }
}

/// The checks of one node: later versions' syntax, `export` placement and
/// `return` values.
pub fn check_node(node: Node, text: &str, out: &mut Vec<Diagnostic>) {
    if let Some((feature, range)) = newer_feature(node, text) {
        out.push(Diagnostic::error(
            "newer-syntax",
            range,
            format!("{feature} not part of MDL {CHECKED_VERSION}, only of later versions"),
        ));
    }
    match node.node_kind() {
        "export_keyword"
            if node
                .parent()
                .and_then(|p| p.parent())
                .is_some_and(|pp| pp.node_kind() != kind::SOURCE_FILE) =>
        {
            out.push(Diagnostic::error(
                "local-export",
                node.byte_range(),
                "only module-level declarations can be exported (MDL 1.4 section 15.2)",
            ));
        }
        kind::RETURN_STATEMENT if node.field(field::VALUE).is_none() && !node.has_error() => {
            out.push(Diagnostic::error(
                "return-without-value",
                node.byte_range(),
                "a return statement needs a value: MDL functions always return one (MDL 1.4 section 11.3)",
            ));
        }
        _ => {}
    }
}
