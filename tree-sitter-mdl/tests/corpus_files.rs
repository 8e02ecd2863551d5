//! Every `.mdl` file of the shared corpus of real MDL parses without an
//! ERROR or MISSING node: files of version 1.4 and older because the grammar
//! targets 1.4, newer ones because their syntax is covered too.

mod support;

use support::corpus::{corpus_root, mdl_files};

#[test]
fn every_corpus_file_parses_without_syntax_errors() {
    let Some(root) = corpus_root() else {
        assert!(
            std::env::var_os("MDL_REQUIRE_CORPUS").is_none(),
            "MDL_REQUIRE_CORPUS is set but no corpus was found"
        );
        eprintln!("no ../shared/corpus: the corpus check did not run");
        return;
    };
    let files = mdl_files(&root);
    assert!(!files.is_empty(), "no .mdl files under {}", root.display());
    let failures: Vec<String> = files
        .iter()
        .filter_map(|(path, text)| {
            let problems = support::syntax_problems(&support::parse(text));
            (!problems.is_empty()).then(|| {
                format!(
                    "{}: {}",
                    path.strip_prefix(&root).unwrap_or(path).display(),
                    problems.join(", ")
                )
            })
        })
        .collect();
    assert!(
        failures.is_empty(),
        "files with syntax errors:\n{}",
        failures.join("\n")
    );
    eprintln!("{} corpus files parsed cleanly", files.len());
}

#[test]
fn corpus_files_keep_their_top_level_declarations_distinct() {
    let Some(root) = corpus_root() else { return };
    for (path, text) in mdl_files(&root) {
        let tree = support::parse(&text);
        let root_node = tree.root_node();
        let mut cursor = root_node.walk();
        for item in root_node.named_children(&mut cursor) {
            // A module-level variable would mean a function was misread.
            assert_ne!(
                item.kind(),
                "variable_declaration",
                "{} line {}",
                path.display(),
                item.start_position().row + 1
            );
        }
    }
}
