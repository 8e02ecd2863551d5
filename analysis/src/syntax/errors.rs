//! Diagnostics from the syntax tree alone: ERROR and MISSING nodes, and
//! reserved words used as names.

use tree_sitter::{Node, Tree};

use super::version::{MdlVersion, declared_version};
use crate::diagnostic::Diagnostic;

/// The longest piece of source text quoted in a message.
const MAX_QUOTED_CHARS: usize = 32;

/// Every syntax error of the tree, in source order, one per ERROR or
/// MISSING node, plus reserved words used as names in modules whose
/// version (1.4 or older, or none declared) reserves them.
pub fn syntax_diagnostics(tree: &Tree, text: &str) -> Vec<Diagnostic> {
    let reserves_future_words =
        declared_version(tree, text).is_none_or(|version| version <= MdlVersion::V1_4);
    let mut diagnostics = Vec::new();
    walk_syntax(tree, text, reserves_future_words, &mut diagnostics);
    diagnostics
}

/// The ERROR and MISSING nodes only. Subtrees without an error are not
/// visited, which makes this cheap on a module without mistakes.
pub fn syntax_error_diagnostics(tree: &Tree, text: &str) -> Vec<Diagnostic> {
    let mut diagnostics = Vec::new();
    walk_syntax(tree, text, false, &mut diagnostics);
    diagnostics
}

fn walk_syntax(tree: &Tree, text: &str, reserved_words: bool, diagnostics: &mut Vec<Diagnostic>) {
    super::walk::preorder(tree, |node| {
        // An ERROR node is reported once, as a whole: what it swallowed is
        // not reported again.
        if node.is_error() {
            diagnostics.push(unexpected_input(node, text));
            return false;
        }
        if node.is_missing() {
            diagnostics.push(missing_token(node));
        } else if reserved_words && node.kind() == "reserved_identifier" {
            diagnostics.push(reserved_word_as_name(node, text));
        }
        reserved_words || node.has_error()
    });
}

fn unexpected_input(error: Node, text: &str) -> Diagnostic {
    let first = first_leaf(error);
    let single_line = error.start_position().row == error.end_position().row;
    let range = if single_line || first == error {
        error.byte_range()
    } else {
        first.byte_range()
    };
    let token = &text[first.byte_range()];
    if error.named_child_count() == 0
        && first.child_count() == 0
        && error.byte_range() == first.byte_range()
        && tree_sitter_mdl::FUTURE_RESERVED_WORDS.contains(&token)
    {
        return reserved_word(first.byte_range(), token, "cannot be used here");
    }
    let message = if token.is_empty() {
        "unexpected input".to_string()
    } else if is_keyword(first, token) {
        format!("unexpected keyword `{}`", quote(token))
    } else {
        format!("unexpected `{}`", quote(token))
    };
    Diagnostic::error("syntax-error", range, message)
}

fn missing_token(node: Node) -> Diagnostic {
    let message = if node.is_named() {
        format!("expected {}", describe_named_kind(node.kind()))
    } else {
        format!("expected `{}`", node.kind())
    };
    Diagnostic::error(
        "missing-token",
        node.start_byte()..node.start_byte(),
        message,
    )
}

/// The diagnostic for a reserved word used as a name (section 5.6).
pub fn reserved_word_as_name(node: Node, text: &str) -> Diagnostic {
    reserved_word(
        node.byte_range(),
        &text[node.byte_range()],
        "cannot be used as a name",
    )
}

fn reserved_word(range: std::ops::Range<usize>, word: &str, what: &str) -> Diagnostic {
    Diagnostic::error(
        "reserved-word",
        range,
        format!("`{word}` is reserved for future use and {what} (MDL 1.4 section 5.6)"),
    )
}

fn first_leaf(node: Node) -> Node {
    let mut current = node;
    while let Some(child) = current.child(0) {
        current = child;
    }
    current
}

fn is_keyword(node: Node, token: &str) -> bool {
    !node.is_named()
        && node.kind() == token
        && token.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

fn describe_named_kind(kind: &str) -> String {
    match kind {
        "identifier" | "reserved_identifier" => "a name".to_string(),
        "type_identifier" => "a type name".to_string(),
        "float_literal" => "a floating-point literal".to_string(),
        "integer_literal" => "an integer literal".to_string(),
        "string_literal" => "a string literal".to_string(),
        other => format!("a {}", other.replace('_', " ")),
    }
}

fn quote(token: &str) -> String {
    let first_line = token.lines().next().unwrap_or("");
    if first_line.chars().count() > MAX_QUOTED_CHARS {
        let head: String = first_line.chars().take(MAX_QUOTED_CHARS).collect();
        format!("{head}…")
    } else {
        first_line.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::parse;

    fn diagnostics(text: &str) -> Vec<(String, &'static str, String)> {
        let tree = parse(text);
        syntax_diagnostics(&tree, text)
            .into_iter()
            .map(|d| (text[d.range.clone()].to_string(), d.code, d.message))
            .collect()
    }

    #[test]
    fn a_clean_module_has_no_syntax_diagnostics() {
        assert!(diagnostics("mdl 1.4;\nexport float f(float x) = x;\n").is_empty());
    }

    #[test]
    fn a_missing_token_is_reported_where_it_belongs() {
        let text = "float f() {\n  float x = 1.0\n  return x;\n}\n";
        let tree = parse(text);
        let found = syntax_diagnostics(&tree, text);
        assert_eq!(found.len(), 1);
        assert_eq!(found[0].code, "missing-token");
        assert_eq!(found[0].message, "expected `;`");
        let after_literal = text.find("1.0").unwrap() + 3;
        assert_eq!(found[0].range, after_literal..after_literal);
    }

    #[test]
    fn unexpected_input_quotes_the_token() {
        assert_eq!(
            diagnostics("float f() {\n  x = 1 2;\n}\n"),
            vec![(
                "2".to_string(),
                "syntax-error",
                "unexpected `2`".to_string()
            )]
        );
        assert_eq!(
            diagnostics("float f() = 1 @ 2;\n")
                .first()
                .map(|d| d.2.clone()),
            Some("unexpected `@`".to_string())
        );
    }

    #[test]
    fn keywords_out_of_place_are_named_as_keywords() {
        let found = diagnostics("float f() {\n  float y = x +\n  return y;\n}\n");
        assert_eq!(found[0].1, "syntax-error");
        assert_eq!(found[0].2, "unexpected keyword `return`");
    }

    #[test]
    fn reserved_words_as_names_are_errors_in_1_4_modules() {
        // Section 5.6: "Using them results in an error."
        let found = diagnostics("mdl 1.4;\nfloat f(float lambda) = lambda;\n");
        assert_eq!(found.len(), 2);
        assert!(
            found
                .iter()
                .all(|d| d.0 == "lambda" && d.1 == "reserved-word")
        );
        assert!(found[0].2.contains("section 5.6"));
        assert_eq!(diagnostics("float class();\n")[0].1, "reserved-word");
    }

    #[test]
    fn newer_modules_may_use_future_words_as_the_mdl_sdk_accepts() {
        // The 2025 MDL SDK's base.mdl (MDL 1.7) names a parameter `lambda`.
        assert!(diagnostics("mdl 1.7;\nfloat f(float lambda) = lambda;\n").is_empty());
    }

    #[test]
    fn a_reserved_word_where_no_name_may_stand_is_still_reported() {
        let found = diagnostics("import class::x;\n");
        assert_eq!(found[0].0, "class");
        assert_eq!(found[0].1, "reserved-word");
    }

    #[test]
    fn one_error_node_gives_one_diagnostic() {
        let found = diagnostics("float f() = ((((( ;\nfloat g();\n");
        assert!(!found.is_empty());
        assert!(found.len() <= 2, "{found:?}");
    }

    #[test]
    fn long_tokens_are_shortened_in_messages() {
        let text = format!("float f() = 1 {};\n", "x".repeat(100));
        let found = diagnostics(&text);
        assert!(found[0].2.chars().count() < 60, "{}", found[0].2);
    }
}
