//! Section 5.6: reserved words never parse as identifiers. Words reserved
//! for future use become `reserved_identifier` where a name may stand, so
//! the analysis can report them at the token; words with a meaning are
//! syntax errors there.

mod support;

use support::{all_nodes, parse};

fn grammar_word_list(name: &str) -> Vec<String> {
    let grammar = include_str!("../grammar.js");
    let start = grammar
        .find(&format!("const {name} = ["))
        .unwrap_or_else(|| panic!("grammar.js defines {name}"));
    let list = &grammar[start..];
    let list = &list[..list.find("];").expect("the list ends")];
    // The words are the quoted pieces: every other piece between quotes.
    list.split('\'')
        .enumerate()
        .filter(|(index, _)| index % 2 == 1)
        .map(|(_, word)| word.to_string())
        .collect()
}

fn identifiers_named<'a>(
    tree: &'a tree_sitter::Tree,
    text: &str,
    word: &str,
) -> Vec<tree_sitter::Node<'a>> {
    all_nodes(tree)
        .into_iter()
        .filter(|node| {
            matches!(node.kind(), "identifier" | "type_identifier")
                && &text[node.byte_range()] == word
        })
        .collect()
}

/// Section 5.6's second table, as the spec lists it.
const SPEC_FUTURE_WORDS: &[&str] = &[
    "auto",
    "catch",
    "char",
    "class",
    "const_cast",
    "delete",
    "dynamic_cast",
    "explicit",
    "extern",
    "external",
    "foreach",
    "friend",
    "goto",
    "graph",
    "half",
    "half2",
    "half2x2",
    "half2x3",
    "half2x4",
    "half3",
    "half3x2",
    "half3x3",
    "half3x4",
    "half4",
    "half4x2",
    "half4x3",
    "half4x4",
    "inline",
    "inout",
    "lambda",
    "long",
    "mutable",
    "namespace",
    "native",
    "new",
    "operator",
    "out",
    "phenomenon",
    "private",
    "protected",
    "public",
    "reinterpret_cast",
    "sampler",
    "shader",
    "short",
    "signed",
    "sizeof",
    "static",
    "static_cast",
    "technique",
    "template",
    "this",
    "throw",
    "try",
    "typeid",
    "typename",
    "union",
    "unsigned",
    "virtual",
    "void",
    "volatile",
    "wchar_t",
];

#[test]
fn the_grammar_and_the_crate_reserve_every_future_word_of_the_spec() {
    let mut spec_words: Vec<String> = SPEC_FUTURE_WORDS.iter().map(|w| w.to_string()).collect();
    spec_words.sort();
    let mut grammar_words = grammar_word_list("FUTURE_RESERVED");
    grammar_words.sort();
    assert_eq!(grammar_words, spec_words, "grammar.js");
    let mut crate_words: Vec<String> = tree_sitter_mdl::FUTURE_RESERVED_WORDS
        .iter()
        .map(|w| w.to_string())
        .collect();
    crate_words.sort();
    assert_eq!(
        crate_words, spec_words,
        "tree_sitter_mdl::FUTURE_RESERVED_WORDS"
    );
}

#[test]
fn future_words_become_reserved_identifiers_in_every_name_position() {
    for word in SPEC_FUTURE_WORDS
        .iter()
        .filter(|w| !matches!(**w, "auto" | "operator"))
    {
        let text = format!(
            "struct {word} {{ int {word}; }};\nenum e {{ {word} }};\nfloat {word}(float {word}) {{ float {word} = {word}; return {word}; }}\n"
        );
        let tree = parse(&text);
        assert!(
            identifiers_named(&tree, &text, word).is_empty(),
            "`{word}` parsed as an identifier"
        );
        let reserved = all_nodes(&tree)
            .into_iter()
            .filter(|n| n.kind() == "reserved_identifier")
            .count();
        assert_eq!(reserved, 8, "`{word}` in {text}");
        assert!(
            !tree.root_node().has_error(),
            "`{word}` as a name should leave no syntax error"
        );
    }
}

#[test]
fn words_with_a_meaning_are_never_identifiers() {
    let mut words = grammar_word_list("KEYWORDS_1_4");
    words.extend(grammar_word_list("OTHER_BUILTIN_TYPES"));
    words.extend(["float", "int2", "double4x3", "bool3"].map(String::from));
    for word in &words {
        for text in [
            format!("float f() {{ int {word} = 1; }}\n"),
            format!("float f(float {word});\n"),
            format!("struct s {{ int {word}; }};\n"),
            format!("float f() = {word}_suffix + {word};\n"),
        ] {
            let tree = parse(&text);
            assert!(
                identifiers_named(&tree, &text, word).is_empty(),
                "`{word}` parsed as an identifier in {text}"
            );
        }
    }
}

#[test]
fn words_that_merely_start_with_a_keyword_are_identifiers() {
    let text = "float floaty(int iffy, color colors, bool material_x) = iffy + letter + in_out;\n";
    let tree = parse(text);
    assert!(!tree.root_node().has_error());
    for word in ["floaty", "iffy", "colors", "material_x", "letter", "in_out"] {
        assert!(
            !identifiers_named(&tree, text, word).is_empty(),
            "`{word}` should be an identifier"
        );
    }
}

#[test]
fn contextual_words_of_newer_versions_stay_names_elsewhere() {
    // `cast`, `declarative` and `struct_category` only became words in
    // MDL 1.6 to 1.9; a 1.4 module may use them as names.
    let text = "float declarative(float struct_category) = struct_category;\n";
    let tree = parse(text);
    assert!(
        !tree.root_node().has_error(),
        "{}",
        tree.root_node().to_sexp()
    );
}

#[test]
fn the_matrices_of_bool_and_int_are_reserved_as_in_nvidias_compiler() {
    // Not in section 5.6, but reserved by the MDL SDK's scanner.
    let expected: Vec<String> = ["bool", "int"]
        .iter()
        .flat_map(|base| {
            (2..=4)
                .flat_map(move |columns| (2..=4).map(move |rows| format!("{base}{columns}x{rows}")))
        })
        .collect();
    assert_eq!(tree_sitter_mdl::SDK_RESERVED_WORDS, expected);
    for word in tree_sitter_mdl::SDK_RESERVED_WORDS {
        let text =
            format!("float {word}(float {word}) {{ float {word} = {word}; return {word}; }}\n");
        let tree = parse(&text);
        assert!(
            identifiers_named(&tree, &text, word).is_empty(),
            "`{word}` parsed as an identifier"
        );
        let reserved = all_nodes(&tree)
            .into_iter()
            .filter(|n| n.kind() == "reserved_identifier")
            .count();
        assert_eq!(reserved, 5, "`{word}` in {text}");
        assert!(!tree.root_node().has_error(), "{text}");
    }
}
