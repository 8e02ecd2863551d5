//! Architecture invariant: the node kinds and field names the analysis
//! uses come from `analysis/src/syntax/kinds.rs`, generated from the
//! grammar's `tree-sitter-mdl/src/node-types.json`, so that a renamed node
//! fails to compile instead of silently matching nothing. This test makes
//! the file from node-types.json and compares (`UPDATE_EXPECT=1` writes
//! it), and checks that no kind, keyword or field is written as a string
//! where one is compared.

mod common;

use std::collections::BTreeSet;

fn constant(name: &str) -> String {
    name.to_uppercase()
}

fn generated() -> String {
    let types: serde_json::Value =
        serde_json::from_str(include_str!("../../tree-sitter-mdl/src/node-types.json")).unwrap();
    let mut named = BTreeSet::new();
    let mut tokens = BTreeSet::new();
    let mut fields = BTreeSet::new();
    for node in types.as_array().unwrap() {
        let name = node["type"].as_str().unwrap();
        let word = name
            .chars()
            .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_');
        if node["named"].as_bool().unwrap() {
            named.insert(name.to_string());
        } else if word {
            tokens.insert(name.to_string());
        }
        if let Some(node_fields) = node["fields"].as_object() {
            fields.extend(node_fields.keys().cloned());
        }
    }
    let mut out = String::from(
        "//! The grammar's node kinds, keyword tokens and field names, generated\n\
         //! from `tree-sitter-mdl/src/node-types.json` by\n\
         //! `analysis/tests/syntax_kinds.rs` (`UPDATE_EXPECT=1 cargo test -p\n\
         //! mdl-analysis --test syntax_kinds` writes it again). Do not edit.\n",
    );
    let mut module = |title: &str, name: &str, values: &BTreeSet<String>| {
        out.push_str(&format!("\n/// {title}\npub mod {name} {{\n"));
        for value in values {
            out.push_str(&format!(
                "    pub const {}: &str = \"{value}\";\n",
                constant(value)
            ));
        }
        out.push_str("}\n");
    };
    module("Named node kinds.", "kind", &named);
    module(
        "Keyword and word tokens (anonymous nodes).",
        "token",
        &tokens,
    );
    // tree-sitter numbers the fields from one in the order of their names.
    out.push_str("\n/// Field names, with the ids the grammar gives them.\npub mod field {\n    use crate::syntax::Field;\n\n");
    for (index, value) in fields.iter().enumerate() {
        out.push_str(&format!(
            "    pub const {}: Field = Field::new({}, \"{value}\");\n",
            constant(value),
            index + 1
        ));
    }
    out.push_str("}\n");
    out
}

#[test]
fn the_kinds_are_those_of_the_grammar() {
    expect_test::expect_file!["../src/syntax/kinds.rs"].assert_eq(&generated());
}

/// The ids written beside the field names are those the parser gives.
#[test]
fn the_field_ids_are_those_of_the_parser() {
    let language: tree_sitter::Language = tree_sitter_mdl::LANGUAGE.into();
    let generated = generated();
    let fields = generated.split("pub mod field {").nth(1).unwrap();
    let mut count = 0;
    for line in fields.lines() {
        let Some(arguments) = line.split("Field::new(").nth(1) else {
            continue;
        };
        let (id, name) = arguments.split_once(", ").unwrap();
        let name = name.trim_end_matches(");").trim_matches('"');
        let id: u16 = id.parse().unwrap();
        assert_eq!(
            language.field_id_for_name(name).map(|id| id.get()),
            Some(id),
            "{name}"
        );
        count += 1;
    }
    assert_eq!(count, language.field_count(), "every field of the parser");
}

/// Where the analysis compares a node's kind or asks for a field, it
/// names a constant, not a string; and it asks by id (`NodeExt`), never
/// by name, which tree-sitter looks up anew at every call.
#[test]
fn no_kind_or_field_is_written_as_a_string_where_it_is_compared() {
    let mut offending = Vec::new();
    for (path, text) in common::crate_sources("src") {
        for (number, line) in text.lines().enumerate() {
            // Punctuation tokens (`-`, `=`, `,`) are compared as
            // written: they have no names to rename.
            let compared = ["kind() == \"", "kind() != \"", "child_by_field_name(\""];
            let named = compared.iter().any(|pattern| {
                line.match_indices(pattern).any(|(at, _)| {
                    line[at + pattern.len()..]
                        .starts_with(|c: char| c.is_ascii_lowercase() || c == '_')
                })
            });
            let by_name = [".kind()", "child_by_field_name(", "children_by_field_name("]
                .iter()
                .any(|call| line.contains(call));
            if named || by_name {
                offending.push(format!(
                    "{}:{}: {}",
                    path.display(),
                    number + 1,
                    line.trim()
                ));
            }
        }
    }
    assert!(offending.is_empty(), "{}", offending.join("\n"));
}
