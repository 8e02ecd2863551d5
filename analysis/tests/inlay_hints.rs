//! Inlay hints (`AnalysisHost::inlay_hints`): parameter names of
//! positional arguments, sizes bound to size-deferred array parameters
//! (MDL 1.4 sections 7 and 12.5), the inferred type and uniform or
//! varying property of `auto` variables, and the property of variables
//! declared without a modifier (section 6.3).

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;
use mdl_analysis::ide::inlay_hints::InlayHintKind;

/// The hints of the module `/m.mdl`: (the text before the hint's offset
/// on its line, the label, the kind).
fn hints(text: &str) -> Vec<(String, String, InlayHintKind)> {
    let mut host = AnalysisHost::new();
    let file = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    host.inlay_hints(file, 0..text.len())
        .into_iter()
        .map(|hint| {
            let line_start = text[..hint.offset].rfind('\n').map_or(0, |at| at + 1);
            (
                text[line_start..hint.offset].to_string(),
                hint.label,
                hint.kind,
            )
        })
        .collect()
}

fn labels(text: &str) -> Vec<String> {
    hints(text).into_iter().map(|(_, label, _)| label).collect()
}

const SUM: &str = "float sum(float[<count>] values, float scale = 1.0) { return count * scale; }\n";

#[test]
fn positional_arguments_get_their_parameter_names() {
    let text = format!(
        "mdl 1.4;\n{SUM}float f(float scale) {{ return sum(float[](1.0), scale) + sum(values: float[](1.0)); }}\n"
    );
    let found = hints(&text);
    let names: Vec<_> = found
        .iter()
        .filter(|(_, label, _)| label.ends_with(':'))
        .collect();
    // `scale` says its name already; named arguments need none.
    assert_eq!(names.len(), 1, "{found:?}");
    assert!(names[0].0.ends_with("return sum("), "{found:?}");
    assert_eq!(names[0].1, "values:");
    assert_eq!(names[0].2, InlayHintKind::Parameter);
}

#[test]
fn a_call_shows_the_size_it_binds_after_the_argument_section_12_5() {
    // The example of 12.5: `sum_array(weights)` binds `count` to 4.
    let text = format!(
        "mdl 1.4;\n{SUM}float f() {{\n  float[4] weights(.2, .3, .5, 1.4);\n  return sum(weights) + sum(values: float[](1.0, 2.0));\n}}\n"
    );
    let found: Vec<_> = hints(&text)
        .into_iter()
        .filter(|(_, label, kind)| !label.ends_with(':') && *kind == InlayHintKind::Parameter)
        .collect();
    assert_eq!(
        found,
        [
            (
                "  return sum(weights".to_string(),
                "count = 4".to_string(),
                InlayHintKind::Parameter
            ),
            (
                "  return sum(weights) + sum(values: float[](1.0, 2.0)".to_string(),
                "count = 2".to_string(),
                InlayHintKind::Parameter
            ),
        ]
    );
}

#[test]
fn a_size_identifier_is_bound_once_and_a_deferred_argument_names_its_own() {
    // 12.5: `float[<n>] a, float[n] b` share `n`, declared by `a`.
    let text = "mdl 1.4;\nfloat inner(float[<n>] a, float[n] b) { return a[0] * b[0]; }\n\
        float outer(float[<m>] v) { return inner(v, v) + inner(float[](1.0, 2.0), float[](3.0, 4.0)); }\n";
    let sizes: Vec<String> = labels(text)
        .into_iter()
        .filter(|label| label.contains(" = "))
        .collect();
    assert_eq!(sizes, ["n = m", "n = 2"]);
}

#[test]
fn auto_variables_show_their_type_and_property_section_6_3() {
    let text = "mdl 1.9;\nimport ::state::*;\n\
        float3 f(float s) {\n  auto n = state::normal();\n  auto k = 2.0;\n  auto t = s * 2.0;\n  uniform auto u = 1;\n  return n * k * t * u;\n}\n";
    let found: Vec<_> = hints(text)
        .into_iter()
        .filter(|(_, _, kind)| *kind == InlayHintKind::Type)
        .map(|(before, label, _)| (before.trim().to_string(), label))
        .collect();
    let expected = [
        ("auto n", ": varying float3"),
        ("auto k", ": uniform float"),
        // `s` is an unmodified parameter: its property is the call's.
        ("auto t", ": float"),
        ("uniform auto u", ": int"),
    ];
    assert_eq!(
        found,
        expected
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect::<Vec<_>>()
    );
}

#[test]
fn only_the_hints_in_the_range_are_given() {
    let text = format!(
        "mdl 1.4;\n{SUM}float f() {{ return sum(float[](1.0)); }}\nfloat g() {{ return sum(float[](1.0, 2.0)); }}\n"
    );
    let mut host = AnalysisHost::new();
    let file = host.add_file(text.clone());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    let g = text.find("float g").unwrap();
    let labels: Vec<String> = host
        .inlay_hints(file, g..text.len())
        .into_iter()
        .map(|hint| hint.label)
        .collect();
    assert_eq!(labels, ["values:", "count = 2"]);
}

#[test]
fn variables_without_a_modifier_show_the_property_their_uses_give_section_6_3() {
    // The example of section 6.3, without its error: `x` becomes varying
    // by the assignment of `state::normal()`, `k` stays uniform, and `y`
    // has its modifier written.
    let text = "mdl 1.4;\nimport ::state::*;\n\
        float3 f() {\n  float3 x = 0.0;\n  float k = 2.0;\n  varying float3 y = x;\n  x = state::normal();\n  return x * k + y;\n}\n";
    let found: Vec<_> = hints(text)
        .into_iter()
        .filter(|(_, _, kind)| *kind == InlayHintKind::Type)
        .map(|(before, label, _)| (before.trim().to_string(), label))
        .collect();
    assert_eq!(
        found,
        [
            (String::new(), "varying".to_string()),
            (String::new(), "uniform".to_string()),
        ]
    );
}
