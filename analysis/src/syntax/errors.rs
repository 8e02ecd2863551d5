//! Diagnostics from the syntax tree alone: ERROR and MISSING nodes,
//! comments and strings never closed, and reserved words used as names.

use crate::syntax::{NodeExt, kind};
use std::ops::Range;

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
    with_unclosed_comments_and_strings(tree, text, diagnostics)
}

/// The ERROR and MISSING nodes and the comments that are never closed.
/// Subtrees without an error are not visited, which makes this cheap on a
/// module without mistakes.
pub fn syntax_error_diagnostics(tree: &Tree, text: &str) -> Vec<Diagnostic> {
    let mut diagnostics = Vec::new();
    walk_syntax(tree, text, false, &mut diagnostics);
    with_unclosed_comments_and_strings(tree, text, diagnostics)
}

/// An unterminated comment is the one mistake from its `/*` on: what the
/// parser then misses at the end of the file (a `}`, a `;`) follows from
/// it and is not reported again. So is an unterminated string on its line.
fn with_unclosed_comments_and_strings(
    tree: &Tree,
    text: &str,
    mut diagnostics: Vec<Diagnostic>,
) -> Vec<Diagnostic> {
    let unterminated = super::comments::unterminated_comments(tree, text);
    if let Some(first) = unterminated.first() {
        let from = first.range.start;
        diagnostics.retain(|diagnostic| diagnostic.range.start < from);
        diagnostics.extend(unterminated.into_iter().take(1));
    }
    // A string never closed ends at its line's end; the `;` or `)` the
    // parser then misses right there follows from it.
    for string in unterminated_strings(tree, text) {
        diagnostics.retain(|diagnostic| {
            !(diagnostic.code == "missing-token" && diagnostic.range.start == string.end)
        });
        diagnostics.push(Diagnostic::error(
            "unterminated-string",
            string.start..string.start + 1,
            "this string is never closed: a string literal ends on its line, with a `\"` (MDL 1.4 section 5.7.5)",
        ));
    }
    diagnostics.sort_by_key(|diagnostic| diagnostic.range.start);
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
        } else if reserved_words && node.node_kind() == kind::RESERVED_IDENTIFIER {
            diagnostics.push(reserved_word_as_name(node, text));
        }
        reserved_words || node.has_error()
    });
}

/// The string literals that their line ends before a closing quote (the
/// grammar's scanner ends them there, 5.7.5): the range of each, from its
/// opening quote to its line's end.
fn unterminated_strings(tree: &Tree, text: &str) -> Vec<Range<usize>> {
    let root = tree.root_node();
    let mut found = Vec::new();
    let mut from = 0;
    while let Some(at) = text[from..].find('"').map(|at| at + from) {
        let literal = root
            .descendant_for_byte_range(at, at + 1)
            .filter(|quote| quote.node_kind() == "\"")
            .and_then(|quote| quote.parent())
            .filter(|literal| {
                literal.node_kind() == kind::STRING_LITERAL && literal.start_byte() == at
            });
        match literal {
            Some(literal) => {
                let range = literal.byte_range();
                if range.len() < 2 || !text[range.clone()].ends_with('"') {
                    found.push(range.clone());
                }
                from = range.end.max(at + 1);
            }
            // A quote in a comment, or the closing one of a string.
            None => from = at + 1,
        }
    }
    found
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
        && (tree_sitter_mdl::FUTURE_RESERVED_WORDS.contains(&token)
            || tree_sitter_mdl::SDK_RESERVED_WORDS.contains(&token))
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
        format!("expected {}", describe_named_kind(node.node_kind()))
    } else {
        format!("expected `{}`", node.node_kind())
    };
    Diagnostic::error(
        "missing-token",
        node.start_byte()..node.start_byte(),
        message,
    )
}

/// Words of section 5.6's list that NVIDIA's compiler does not reserve
/// (its scanner's keyword table lacks them), and that shipped modules use
/// as names: accepted with a warning.
const ACCEPTED_RESERVED_WORDS: [&str; 2] = ["lambda", "external"];

/// The diagnostic for a reserved word used as a name (section 5.6).
pub fn reserved_word_as_name(node: Node, text: &str) -> Diagnostic {
    let word = &text[node.byte_range()];
    if ACCEPTED_RESERVED_WORDS.contains(&word) {
        return Diagnostic::warning(
            "reserved-word-accepted",
            node.byte_range(),
            format!(
                "`{word}` is reserved for future use (MDL 1.4 section 5.6), but NVIDIA's compiler \
                 accepts it as a name; other tools may not"
            ),
        );
    }
    reserved_word(node.byte_range(), word, "cannot be used as a name")
}

fn reserved_word(range: Range<usize>, word: &str, what: &str) -> Diagnostic {
    if tree_sitter_mdl::SDK_RESERVED_WORDS.contains(&word) {
        return Diagnostic::error(
            "reserved-word",
            range,
            format!(
                "`{word}` is reserved by NVIDIA's MDL compiler and {what}: it rejects the name \
                 though MDL 1.4 section 5.6 does not list it"
            ),
        );
    }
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
        && node.node_kind() == token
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
        let found = diagnostics("mdl 1.4;\nfloat f(float catch) = catch;\n");
        assert_eq!(found.len(), 2);
        assert!(
            found
                .iter()
                .all(|d| d.0 == "catch" && d.1 == "reserved-word")
        );
        assert!(found[0].2.contains("section 5.6"));
        assert_eq!(diagnostics("float class();\n")[0].1, "reserved-word");
    }

    #[test]
    fn lambda_and_external_are_accepted_with_a_warning_as_nvidias_compiler_does() {
        // Section 5.6 reserves them; the MDL SDK's scanner does not, and a
        // 1.4 revision of the SDK's base.mdl names a parameter `lambda`.
        let found =
            diagnostics("mdl 1.4;\nfloat f(float lambda, float external) = lambda + external;\n");
        assert_eq!(found.len(), 4, "{found:?}");
        for (word, code, message) in &found {
            assert!(word == "lambda" || word == "external");
            assert_eq!(*code, "reserved-word-accepted");
            assert!(message.contains("section 5.6") && message.contains("NVIDIA"));
        }
    }

    #[test]
    fn matrices_of_bool_and_int_are_reserved_as_in_nvidias_compiler() {
        for word in ["bool2x2", "int3x4", "int4x4"] {
            let found = diagnostics(&format!("mdl 1.4;\nfloat f(float {word}) = {word};\n"));
            assert_eq!(found.len(), 2, "{found:?}");
            assert!(found.iter().all(|d| d.0 == word && d.1 == "reserved-word"));
            assert!(
                found[0].2.contains("NVIDIA's MDL compiler"),
                "{}",
                found[0].2
            );
        }
    }

    #[test]
    fn an_unterminated_comment_is_one_error_at_its_opener_section_5_2() {
        let text = "mdl 1.4;\nfloat f() {\n  /* not closed\n  return 1.0;\n}\nfloat g();\n";
        let found = diagnostics(text);
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(found[0].0, "/*");
        assert_eq!(found[0].1, "unterminated-comment");
        assert!(found[0].2.contains("section 5.2"));
        let nested = diagnostics("mdl 1.4;\n/* a /* b */\nfloat g();\n");
        assert_eq!(nested.len(), 1, "{nested:?}");
        assert!(nested[0].2.contains("nested") && nested[0].2.contains("1 `*/` is missing"));
        // Markers inside strings and line comments open nothing.
        assert!(diagnostics("mdl 1.4;\nstring s() = \"/*\"; // /*\n").is_empty());
    }

    #[test]
    fn an_unterminated_string_is_one_error_at_its_quote_section_5_7_5() {
        let text = "mdl 1.4;\nexport string f() = \"abc;\nexport float g();\n";
        let found = diagnostics(text);
        assert_eq!(found.len(), 1, "{found:?}");
        assert_eq!(found[0].0, "\"");
        assert_eq!(found[0].1, "unterminated-string");
        assert!(found[0].2.contains("5.7.5"));
        // Closed strings, quotes in comments and escaped quotes are fine.
        assert!(diagnostics("mdl 1.4;\n// \"\nexport string f() = \"a\\\"b\" \"\";\n").is_empty());
        // A quote alone at the end of the file.
        assert_eq!(
            diagnostics("mdl 1.4;\nexport string f() = \"")[0].1,
            "unterminated-string"
        );
    }

    #[test]
    fn a_comment_inside_a_comment_is_a_warning_section_5_2() {
        let text = "mdl 1.4;\n/* old code: /* a note */ float f(); */\nfloat g();\n";
        let tree = parse(text);
        assert!(syntax_diagnostics(&tree, text).is_empty());
        let warnings = crate::syntax::nested_comments(&tree, text);
        assert_eq!(warnings.len(), 1);
        assert_eq!(warnings[0].code, "nested-comment");
        assert_eq!(warnings[0].range.start, text.find("/* a note").unwrap());
        assert!(warnings[0].message.contains("section 5.2"));
        // A comment is closed by its own `*/` whatever follows.
        assert!(
            crate::syntax::nested_comments(&parse("/* a */ /* b */\n"), "/* a */ /* b */\n")
                .is_empty()
        );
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
