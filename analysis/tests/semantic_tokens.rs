//! Semantic tokens: what each name is, with its modifiers.

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;
use mdl_analysis::ide::semantic::{DECLARATION, DEFAULT_LIBRARY, DEPRECATED, READONLY, TokenKind};

#[test]
fn names_are_classified_with_their_modifiers() {
    let text = "mdl 1.4;\nimport ::df::*;\nimport ::anno::*;\n\
        struct pair { float a; };\n\
        const int K = 2;\n\
        float old() [[ anno::deprecated() ]] { return 1.0; }\n\
        float twice(pair p) { float w = p.a * K; return w + old(); }\n\
        export material m(color tint = color(1.0)) = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint)));\n";
    let mut host = AnalysisHost::new();
    let file = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    let tokens: Vec<(String, TokenKind, u32)> = host
        .semantic_tokens(file)
        .into_iter()
        .map(|token| (text[token.range].to_string(), token.kind, token.modifiers))
        .collect();
    let find = |name: &str, nth: usize| -> (TokenKind, u32) {
        tokens
            .iter()
            .filter(|(n, _, _)| n == name)
            .nth(nth)
            .map(|(_, kind, modifiers)| (*kind, *modifiers))
            .unwrap_or_else(|| panic!("no token {name} #{nth} in {tokens:?}"))
    };
    assert_eq!(find("pair", 0), (TokenKind::Struct, DECLARATION));
    assert_eq!(find("pair", 1), (TokenKind::Struct, 0));
    assert_eq!(find("a", 0), (TokenKind::Property, DECLARATION));
    assert_eq!(find("a", 1), (TokenKind::Property, 0));
    assert_eq!(find("K", 1), (TokenKind::Variable, READONLY));
    assert_eq!(find("old", 1).1 & DEPRECATED, DEPRECATED);
    assert_eq!(find("p", 0), (TokenKind::Parameter, DECLARATION));
    assert_eq!(find("w", 1), (TokenKind::Variable, 0));
    assert_eq!(find("m", 0), (TokenKind::Material, DECLARATION));
    assert_eq!(find("twice", 0), (TokenKind::Function, DECLARATION));
    assert_eq!(find("df", 0).0, TokenKind::Namespace);
    assert_eq!(
        find("diffuse_reflection_bsdf", 0),
        (TokenKind::Function, DEFAULT_LIBRARY)
    );
    assert_eq!(
        find("deprecated", 0),
        (TokenKind::Annotation, DEFAULT_LIBRARY)
    );
    // Sorted and never overlapping.
    let ranges: Vec<_> = host
        .semantic_tokens(file)
        .into_iter()
        .map(|t| t.range)
        .collect();
    assert!(ranges.windows(2).all(|pair| pair[0].end <= pair[1].start));
}
