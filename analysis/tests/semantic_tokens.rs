//! Semantic tokens: what each name is, with its modifiers.

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;
use mdl_analysis::ide::semantic::{
    DECLARATION, DEFAULT_LIBRARY, DEPRECATED, READONLY, TokenKind, UNIFORM, VARYING,
};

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

/// The tokens of a module `/m.mdl`: (text, kind, modifiers).
fn tokens_of(text: &str) -> Vec<(String, TokenKind, u32)> {
    let mut host = AnalysisHost::new();
    let file = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    host.semantic_tokens(file)
        .into_iter()
        .map(|token| (text[token.range].to_string(), token.kind, token.modifiers))
        .collect()
}

fn frequency_of(tokens: &[(String, TokenKind, u32)], name: &str, nth: usize) -> u32 {
    tokens
        .iter()
        .filter(|(n, _, _)| n == name)
        .nth(nth)
        .map(|(_, _, modifiers)| modifiers & (UNIFORM | VARYING))
        .unwrap_or_else(|| panic!("no token {name} #{nth} in {tokens:?}"))
}

#[test]
fn declared_uniform_and_varying_are_modifiers_sections_6_3_and_12_2() {
    let text = "mdl 1.4;\nimport ::state::*;\n\
        uniform float u_of(uniform float a, varying float b, float c) {\n  uniform float l = a;\n  varying float3 n = state::normal();\n  return l + b + c + n.x;\n}\n\
        varying float v_of() { return 1.0; }\n\
        float plain(float c) { return c; }\n";
    let tokens = tokens_of(text);
    assert_eq!(frequency_of(&tokens, "u_of", 0), UNIFORM);
    assert_eq!(frequency_of(&tokens, "v_of", 0), VARYING);
    assert_eq!(frequency_of(&tokens, "a", 0), UNIFORM);
    assert_eq!(frequency_of(&tokens, "a", 1), UNIFORM);
    assert_eq!(frequency_of(&tokens, "b", 0), VARYING);
    assert_eq!(frequency_of(&tokens, "b", 1), VARYING);
    assert_eq!(frequency_of(&tokens, "l", 0), UNIFORM);
    assert_eq!(frequency_of(&tokens, "l", 1), UNIFORM);
    assert_eq!(frequency_of(&tokens, "n", 0), VARYING);
    // `state::normal` is a varying function (section 19.2): it returns a
    // varying value.
    assert_eq!(frequency_of(&tokens, "normal", 0), VARYING);
    // An unmodified parameter takes each call's property: not known.
    assert_eq!(frequency_of(&tokens, "c", 0), 0);
    assert_eq!(frequency_of(&tokens, "c", 2), 0);
    // An unmodified function of unmodified parameters that calls nothing
    // varying returns what its arguments are: not known either.
    assert_eq!(frequency_of(&tokens, "plain", 0), 0);
}

#[test]
fn inferred_properties_are_modifiers_where_known_section_6_3() {
    let text = "mdl 1.9;\nimport ::state::*;\n\
        float3 f(float3 p, float s) {\n  auto k = 2.0;\n  auto n = state::normal();\n  float3 q = p;\n  float t = s;\n  p = n;\n  return k * n * q * t + p;\n}\n\
        float3 g() { return state::normal(); }\n";
    let tokens = tokens_of(text);
    // Only uniform values reach `k`, and a varying one `n` (6.3).
    assert_eq!(frequency_of(&tokens, "k", 0), UNIFORM);
    assert_eq!(frequency_of(&tokens, "k", 1), UNIFORM);
    assert_eq!(frequency_of(&tokens, "n", 0), VARYING);
    assert_eq!(frequency_of(&tokens, "n", 2), VARYING);
    // `q` takes `p`'s value, and `p` becomes varying by `p = n`.
    assert_eq!(frequency_of(&tokens, "p", 0), VARYING);
    assert_eq!(frequency_of(&tokens, "q", 0), VARYING);
    // `t` takes the unmodified parameter `s`: the call decides.
    assert_eq!(frequency_of(&tokens, "s", 0), 0);
    assert_eq!(frequency_of(&tokens, "t", 0), 0);
    // `g` calls a varying function, so it is varying (12.2).
    assert_eq!(frequency_of(&tokens, "g", 0), VARYING);
    assert_eq!(frequency_of(&tokens, "f", 0), VARYING);
}
