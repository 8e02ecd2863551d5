//! The architecture invariants of docs/architecture.md that a test can
//! check by reading the crates' manifests and sources.

const SERVER_MANIFEST: &str = include_str!("../Cargo.toml");
const HOST: &str = include_str!("../../analysis/src/host.rs");

/// Architecture invariant: the server never sees tree-sitter. Its crate
/// does not depend on it, and the analysis' host hands out no syntax tree:
/// folds, selection ranges, the word at the cursor, field hover, import
/// insertion and struct fields are answers of `analysis/src/ide`.
#[test]
fn the_server_never_sees_tree_sitter() {
    let dependencies: Vec<&str> = SERVER_MANIFEST
        .lines()
        .map(str::trim)
        .filter(|line| line.starts_with("tree-sitter") || line.starts_with("tree_sitter"))
        .collect();
    assert!(
        dependencies.is_empty(),
        "server/Cargo.toml depends on tree-sitter: {dependencies:?}"
    );
    no_server_source_names("tree_sitter::");
    assert!(
        !HOST.contains("-> &tree_sitter::Tree") && !HOST.contains("pub fn syntax_tree("),
        "AnalysisHost hands out a syntax tree"
    );
}

/// Asserts that no source of the server contains `path`.
fn no_server_source_names(path: &str) {
    for source in server_sources() {
        let text = std::fs::read_to_string(&source).unwrap();
        assert!(!text.contains(path), "{} names {path}", source.display());
    }
}

fn server_sources() -> Vec<std::path::PathBuf> {
    let mut found = Vec::new();
    let mut pending = vec![std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src")];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|ext| ext == "rs") {
                found.push(path);
            }
        }
    }
    assert!(found.len() > 10, "the server's sources: {found:?}");
    found
}

/// Architecture invariant: quick fixes live next to the diagnostic they
/// fix, in the analysis (`check::fixes`), not in the server: the server's
/// sources name no code that has a fix.
#[test]
fn the_server_names_no_code_it_fixes() {
    for source in server_sources() {
        let text = std::fs::read_to_string(&source).unwrap();
        for code in mdl_analysis::check::FIXED_CODES {
            assert!(
                !text.contains(&format!("\"{code}\"")),
                "{} names the diagnostic code `{code}`",
                source.display()
            );
        }
    }
}

/// Architecture invariant: the IDE API returns plain data, not the
/// semantic model's types: the server reads the analysis' answers without
/// naming `mdl_analysis::hir` (the kinds of declarations and locals it
/// maps to the protocol's come from `mdl_analysis::ide`).
#[test]
fn the_server_names_no_semantic_model_type() {
    no_server_source_names("mdl_analysis::hir");
}
