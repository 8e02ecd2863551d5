//! Every query file compiles against the grammar, uses only capture names
//! that its editor knows, and the highlights give the expected captures.
//! (`tree-sitter test` compiles the queries but does not check the names.)

mod support;

use std::collections::BTreeSet;

use streaming_iterator::StreamingIterator;
use tree_sitter::{Point, Query, QueryCursor, Tree};

/// nvim-treesitter's standard capture names (CONTRIBUTING.md); a capture
/// may add a suffix (`@type.builtin.material`), which Neovim falls back from.
const NVIM_HIGHLIGHTS: &[&str] = &[
    "variable",
    "variable.builtin",
    "variable.parameter",
    "variable.member",
    "constant",
    "constant.builtin",
    "module",
    "module.builtin",
    "label",
    "string",
    "string.escape",
    "string.special",
    "character",
    "character.special",
    "boolean",
    "number",
    "number.float",
    "type",
    "type.builtin",
    "type.definition",
    "attribute",
    "attribute.builtin",
    "property",
    "function",
    "function.builtin",
    "function.call",
    "function.method",
    "constructor",
    "operator",
    "keyword",
    "keyword.function",
    "keyword.operator",
    "keyword.import",
    "keyword.type",
    "keyword.modifier",
    "keyword.repeat",
    "keyword.return",
    "keyword.conditional",
    "keyword.conditional.ternary",
    "keyword.directive",
    "punctuation.delimiter",
    "punctuation.bracket",
    "punctuation.special",
    "comment",
    "comment.documentation",
    "spell",
    "nospell",
];

/// Helix's theme scopes (book/src/themes.md), with the same fallback rule.
const HELIX_HIGHLIGHTS: &[&str] = &[
    "attribute",
    "type",
    "type.builtin",
    "type.enum.variant",
    "constructor",
    "constant",
    "constant.builtin",
    "constant.builtin.boolean",
    "constant.character.escape",
    "constant.numeric.integer",
    "constant.numeric.float",
    "string",
    "comment",
    "comment.block.documentation",
    "variable",
    "variable.builtin",
    "variable.parameter",
    "variable.other.member",
    "label",
    "punctuation.delimiter",
    "punctuation.bracket",
    "punctuation.special",
    "keyword",
    "keyword.control.conditional",
    "keyword.control.repeat",
    "keyword.control.import",
    "keyword.control.return",
    "keyword.operator",
    "keyword.storage.type",
    "keyword.storage.modifier",
    "operator",
    "function",
    "function.builtin",
    "namespace",
    "special",
];

struct QueryFile {
    path: &'static str,
    source: &'static str,
    known_captures: &'static [&'static str],
}

fn query_files() -> Vec<QueryFile> {
    use tree_sitter_mdl as mdl;
    vec![
        QueryFile {
            path: "highlights.scm",
            source: mdl::HIGHLIGHTS_QUERY,
            known_captures: NVIM_HIGHLIGHTS,
        },
        QueryFile {
            path: "locals.scm",
            source: mdl::LOCALS_QUERY,
            known_captures: &["local.scope", "local.definition", "local.reference"],
        },
        QueryFile {
            path: "injections.scm",
            source: mdl::INJECTIONS_QUERY,
            known_captures: &["injection.content", "injection.language"],
        },
        QueryFile {
            path: "folds.scm",
            source: mdl::FOLDS_QUERY,
            known_captures: &["fold"],
        },
        QueryFile {
            path: "indents.scm",
            source: mdl::INDENTS_QUERY,
            known_captures: &[
                "indent.begin",
                "indent.end",
                "indent.align",
                "indent.dedent",
                "indent.branch",
                "indent.ignore",
                "indent.auto",
                "indent.zero",
            ],
        },
        QueryFile {
            path: "textobjects.scm",
            source: mdl::TEXTOBJECTS_QUERY,
            known_captures: &[
                "function.outer",
                "function.inner",
                "class.outer",
                "class.inner",
                "parameter.outer",
                "parameter.inner",
                "call.outer",
                "call.inner",
                "conditional.outer",
                "conditional.inner",
                "loop.outer",
                "loop.inner",
                "block.outer",
                "block.inner",
                "return.outer",
                "return.inner",
                "comment.outer",
                "attribute.outer",
                "attribute.inner",
                "statement.outer",
                "number.inner",
                "assignment.outer",
                "assignment.inner",
                "assignment.lhs",
                "assignment.rhs",
            ],
        },
        QueryFile {
            path: "helix/highlights.scm",
            source: mdl::helix::HIGHLIGHTS_QUERY,
            known_captures: HELIX_HIGHLIGHTS,
        },
        QueryFile {
            path: "helix/locals.scm",
            source: mdl::helix::LOCALS_QUERY,
            known_captures: &["local.scope", "local.definition", "local.reference"],
        },
        QueryFile {
            path: "helix/indents.scm",
            source: mdl::helix::INDENTS_QUERY,
            known_captures: &[
                "indent",
                "outdent",
                "indent.always",
                "outdent.always",
                "align",
                "anchor",
                "extend",
            ],
        },
        QueryFile {
            path: "helix/textobjects.scm",
            source: mdl::helix::TEXTOBJECTS_QUERY,
            known_captures: &[
                "function.inside",
                "function.around",
                "class.inside",
                "class.around",
                "parameter.inside",
                "parameter.around",
                "comment.inside",
                "comment.around",
                "entry.inside",
                "entry.around",
            ],
        },
    ]
}

fn compile(file: &QueryFile) -> Query {
    Query::new(&tree_sitter_mdl::LANGUAGE.into(), file.source)
        .unwrap_or_else(|error| panic!("queries/{}: {error}", file.path))
}

fn is_known(capture: &str, known: &[&str]) -> bool {
    // Captures starting with `_` only feed predicates.
    capture.starts_with('_')
        || known.iter().any(|name| {
            capture == *name
                || capture
                    .strip_prefix(name)
                    .is_some_and(|rest| rest.starts_with('.'))
        })
}

#[test]
fn every_query_file_compiles_and_uses_known_capture_names() {
    for file in query_files() {
        let query = compile(&file);
        let unknown: Vec<&str> = query
            .capture_names()
            .iter()
            .copied()
            .filter(|c| !is_known(c, file.known_captures))
            .collect();
        assert!(
            unknown.is_empty(),
            "queries/{} uses unknown captures {unknown:?}",
            file.path
        );
    }
}

#[test]
fn every_query_file_on_disk_is_exported_by_the_crate() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../queries");
    let exported: BTreeSet<String> = query_files().iter().map(|f| f.path.to_string()).collect();
    for sub in ["", "helix"] {
        for entry in std::fs::read_dir(dir.join(sub)).expect("the queries folder") {
            let path = entry.expect("a directory entry").path();
            if path.extension().is_some_and(|ext| ext == "scm") {
                let name = path
                    .strip_prefix(&dir)
                    .unwrap()
                    .to_string_lossy()
                    .into_owned();
                assert!(
                    exported.contains(&name),
                    "queries/{name} is not exported and not tested"
                );
            }
        }
    }
}

/// The capture a highlighter shows at `point`: the innermost captured node
/// wins, and among captures of one node the later pattern (Neovim's and
/// Helix's rule).
fn highlight_at(query: &Query, tree: &Tree, text: &str, point: Point) -> Option<String> {
    let mut cursor = QueryCursor::new();
    let mut matches = cursor.matches(query, tree.root_node(), text.as_bytes());
    let mut best: Option<(usize, usize, String)> = None;
    while let Some(found) = matches.next() {
        for capture in found.captures() {
            let node = capture.node;
            let name = query.capture_names()[capture.index as usize];
            if name.starts_with('_')
                || node.start_position() > point
                || node.end_position() <= point
            {
                continue;
            }
            let size = node.byte_range().len();
            let better = match &best {
                None => true,
                Some((best_size, best_pattern, _)) => {
                    size < *best_size
                        || (size == *best_size && found.pattern_index >= *best_pattern)
                }
            };
            if better {
                best = Some((size, found.pattern_index, name.to_string()));
            }
        }
    }
    best.map(|(_, _, name)| name)
}

const SAMPLE: &str = r#"mdl 1.4;
import ::df::*;
export enum wrap_mode { clamp, repeat };
struct layer { color tint = color(1.0); };
export material glossy(uniform float roughness = 0.5 [[ anno::hard_range(0.0, 1.0) ]]) = let {
    bsdf b = df::simple_glossy_bsdf(roughness_u: roughness, mode: df::scatter_reflect);
} in material(surface: material_surface(scattering: b));
"#;

fn point_of(text: &str, needle: &str) -> Point {
    let offset = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle:?} is in the sample"));
    let row = text[..offset].matches('\n').count();
    let column = offset - text[..offset].rfind('\n').map_or(0, |n| n + 1);
    Point::new(row, column)
}

fn assert_highlights(file: &QueryFile, expected: &[(&str, &str)]) {
    let query = compile(file);
    let tree = support::parse(SAMPLE);
    for (needle, capture) in expected {
        let got = highlight_at(&query, &tree, SAMPLE, point_of(SAMPLE, needle));
        assert_eq!(
            got.as_deref(),
            Some(*capture),
            "queries/{} at {needle:?}",
            file.path
        );
    }
}

#[test]
fn neovim_highlights_distinguish_mdl_categories() {
    let files = query_files();
    assert_highlights(
        &files[0],
        &[
            ("df::*", "module.builtin"),
            ("wrap_mode", "type.definition"),
            ("clamp", "constant"),
            ("tint", "variable.member"),
            ("material glossy", "type.builtin.material"),
            ("glossy", "function.material"),
            ("roughness =", "variable.parameter"),
            ("hard_range", "attribute.builtin"),
            ("bsdf b", "type.builtin.df"),
            ("simple_glossy_bsdf", "function.builtin.df"),
            ("roughness_u", "variable.parameter"),
            ("uniform", "keyword.modifier"),
            ("let", "keyword.operator"),
        ],
    );
}

#[test]
fn helix_highlights_distinguish_mdl_categories() {
    let files = query_files();
    let helix = files
        .iter()
        .find(|f| f.path == "helix/highlights.scm")
        .unwrap();
    assert_highlights(
        helix,
        &[
            ("df::*", "namespace.builtin"),
            ("wrap_mode", "type"),
            ("clamp", "type.enum.variant"),
            ("tint", "variable.other.member"),
            ("material glossy", "type.builtin.material"),
            ("glossy", "function.material"),
            ("roughness =", "variable.parameter"),
            ("hard_range", "attribute.builtin"),
            ("bsdf b", "type.builtin.df"),
            ("simple_glossy_bsdf", "function.builtin.df"),
            ("uniform", "keyword.storage.modifier"),
            ("0.5", "constant.numeric.float"),
            ("import", "keyword.control.import"),
        ],
    );
}
