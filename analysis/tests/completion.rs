//! Completion by context, on fixtures with a `$0` cursor marker.

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;

/// The labels offered at `$0` in `/m.mdl`, beside a library `/lib.mdl`.
fn labels(fixture: &str) -> Vec<String> {
    let at = fixture.find("$0").expect("a $0 marker");
    let text = fixture.replace("$0", "");
    let mut host = AnalysisHost::new();
    let library = host.add_file(
        "mdl 1.4;\nexport struct pair { float a; int b = 2; };\nexport float helper() { return 1.0; }\nfloat hidden() { return 0.0; }\n"
            .to_string(),
    );
    let file = host.add_file(text);
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([
            ("/lib.mdl".to_string(), library),
            ("/m.mdl".to_string(), file),
        ]),
    )]);
    host.completions(file, at)
        .into_iter()
        .map(|completion| completion.label)
        .collect()
}

#[test]
fn after_a_module_qualifier_its_exports() {
    let found = labels("mdl 1.4;\nimport ::lib::*;\nfloat f() { return lib::$0; }\n");
    assert!(found.contains(&"helper".to_string()), "{found:?}");
    assert!(found.contains(&"pair".to_string()), "{found:?}");
    assert!(!found.contains(&"hidden".to_string()), "{found:?}");
    // The standard modules too, and a partly typed name.
    let found = labels(
        "mdl 1.4;\nimport ::df::*;\nexport material m() = material(surface: material_surface(scattering: df::diff$0));\n",
    );
    assert!(
        found.contains(&"diffuse_reflection_bsdf".to_string()),
        "{found:?}"
    );
}

#[test]
fn after_a_dot_the_members_of_the_type() {
    let found = labels("mdl 1.4;\nimport ::lib::*;\nfloat f(lib::pair p) { return p.$0a; }\n");
    assert_eq!(found, ["a", "b"]);
    let found = labels("mdl 1.4;\nfloat f(float3 v) { return v.$0x; }\n");
    assert_eq!(found, ["x", "y", "z"]);
    let found =
        labels("mdl 1.4;\nexport material m(material base) = material(surface: base.$0surface);\n");
    assert!(
        found.contains(&"thin_walled".to_string()) && found.contains(&"geometry".to_string()),
        "{found:?}"
    );
}

#[test]
fn elsewhere_the_names_in_scope() {
    let found = labels("mdl 1.4;\nimport ::lib::*;\nfloat f(float width) { return $0; }\n");
    assert!(found.contains(&"width".to_string()), "{found:?}");
    assert!(found.contains(&"f".to_string()), "{found:?}");
}

#[test]
fn inside_a_call_the_parameters_not_set_yet_as_named_arguments() {
    let found = labels(
        "mdl 1.4;\nfloat mix(float a, float b, float t = 0.5) { return a + b * t; }\nfloat f() { return mix(a: 1.0, $0); }\n",
    );
    assert_eq!(&found[..2], ["b:", "t:"], "{found:?}");
    assert!(!found.contains(&"a:".to_string()));
}
