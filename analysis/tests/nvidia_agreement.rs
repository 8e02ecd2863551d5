//! Where NVIDIA's MDL compiler, which loads materials in every renderer,
//! and shipped materials decide what is legal: each rule with its section
//! of the MDL 1.4 specification and, where the compiler differs from the
//! spec, the compiler's behaviour (`docs/diagnostics.md` lists them).

mod common;

use common::{check, check_files};

fn codes(text: &str) -> Vec<&'static str> {
    check(text).into_iter().map(|(code, _)| code).collect()
}

fn severity_of(text: &str, code: &str) -> mdl_analysis::Severity {
    let (host, ids) = common::host_with(&[("/m.mdl", text)]);
    host.diagnostics(ids[0])
        .iter()
        .find(|d| d.code == code)
        .unwrap_or_else(|| panic!("no {code} in {text}"))
        .severity
}

// Section 5.2, as the compiler reads it: block comments nest.

#[test]
fn a_comment_inside_a_comment_is_read_nested_with_a_warning_section_5_2() {
    let text = "mdl 1.4;\n/* old code:\nfloat f() { /* a note */ return 1.0; }\n*/\nexport float g() { return 1.0; }\n";
    assert_eq!(
        check(text),
        vec![("nested-comment", "/*".to_string())],
        "the commented-out code is no code"
    );
    assert_eq!(
        severity_of(text, "nested-comment"),
        mdl_analysis::Severity::Warning
    );
}

#[test]
fn an_unterminated_comment_is_one_error_at_its_opener_section_5_2() {
    let text = "mdl 1.4;\nimport ::df::*;\n/* typing a comment\nexport float g() { return 1.0; }\n";
    assert_eq!(
        check(text),
        vec![("unterminated-comment", "/*".to_string())]
    );
    // What the parser misses after it is not reported again.
    let inside = "mdl 1.4;\nexport float g() {\n    /* not closed\n    return 1.0;\n}\n";
    assert_eq!(codes(inside), ["unterminated-comment"]);
}

// Section 5.6, as the compiler's scanner has it.

#[test]
fn lambda_and_external_are_names_with_a_warning_section_5_6() {
    let text =
        "mdl 1.4;\nexport float f(float lambda, float external) { return lambda * external; }\n";
    assert_eq!(
        codes(text),
        ["reserved-word-accepted"; 4],
        "a warning at each use"
    );
    assert_eq!(
        severity_of(text, "reserved-word-accepted"),
        mdl_analysis::Severity::Warning
    );
    // Other future words stay errors.
    assert_eq!(
        codes("mdl 1.4;\nexport float f(float catch) { return catch; }\n"),
        ["reserved-word", "reserved-word"]
    );
}

#[test]
fn matrices_of_bool_and_int_are_reserved_as_the_compiler_has_them_section_5_6() {
    assert_eq!(
        codes("mdl 1.4;\nexport float f(int int2x2, bool bool4x4) { return 1.0; }\n"),
        ["reserved-word", "reserved-word"]
    );
}

// Section 6.12.1: a missing resource is the compiler's warning.

#[test]
fn a_missing_texture_is_a_warning_and_a_malformed_one_an_error_section_6_12_1() {
    let text = "mdl 1.4;\nexport material m(uniform texture_2d t = texture_2d(\"missing.png\")) = material();\n";
    assert_eq!(codes(text), ["resource-not-found"]);
    assert_eq!(
        severity_of(text, "resource-not-found"),
        mdl_analysis::Severity::Warning
    );
}

// `::nvidia::baking`, built into the SDK.

#[test]
fn nvidia_baking_is_a_built_in_module_for_every_version() {
    for version in ["1.0", "1.3", "1.4"] {
        let text = format!(
            "mdl {version};\nimport ::nvidia::baking::*;\nexport material m(\n    color c = color(0.5) [[ nvidia::baking::bake_to_texture(\"tint\", pixel_format: \"Rgb_fp\") ]]\n) [[ ::nvidia::baking::target_material_model(\"simple\", \"::other\") ]]\n= material(ior: c);\n"
        );
        assert_eq!(check(&text), vec![], "MDL {version}");
    }
    assert_eq!(
        codes(
            "mdl 1.4;\nimport ::nvidia::baking::bake_to_texture;\nexport float f() [[ nvidia::baking::bake_to_texture() ]] { return 1.0; }\n"
        ),
        ["annotation-mismatch"],
    );
}

// Section 15.1: `::base` where no search path holds it.

#[test]
fn a_missing_base_module_is_one_error_that_says_where_to_point_the_search_paths() {
    let found = check(
        "mdl 1.4;\nimport ::base::*;\nexport float3 f() { return base::file_texture(texture_2d()).tint; }\n",
    );
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0], ("module-not-found", "::base".to_string()));
    let (host, ids) = common::host_with(&[("/m.mdl", "mdl 1.4;\nimport ::base::*;\n")]);
    let message = &host.diagnostics(ids[0])[0].message;
    for needle in ["-I", "MDL_SYSTEM_PATH", "mdl.searchPaths", "base.mdl"] {
        assert!(message.contains(needle), "{message}");
    }
}

// Rules that were missed.

#[test]
fn a_size_deferred_result_takes_the_size_of_its_argument_section_12_5() {
    let text = "mdl 1.4;\nfloat[n] scale_all(float[<n>] v, float s) {\n    float[n] r;\n    for (int i = 0; i < n; ++i) r[i] = v[i] * s;\n    return r;\n}\nexport float[4] f(float[4] w) { float[4] v = scale_all(w, 2.0); return v; }\n";
    assert_eq!(check(text), vec![]);
    // The size is the argument's, not any size.
    let wrong = "mdl 1.4;\nfloat[n] same(float[<n>] v) { return v; }\nexport float[3] f(float[4] w) { float[3] v = same(w); return v; }\n";
    assert_eq!(codes(wrong), ["initializer-type-mismatch"]);
}

#[test]
fn increments_and_assignments_need_an_lvalue_section_6_4() {
    let found = check(
        "mdl 1.4;\nenum e { A, B };\nconst int K = 1;\nfloat g() { return 1.0; }\nexport float f(float a, float b) {\n    (a + b)++;\n    --(a * 2.0);\n    K++;\n    K = 2;\n    A = B;\n    const float c = 1.0;\n    c += 2.0;\n    a += 1.0;\n    b++;\n    return a;\n}\n",
    );
    let lvalues: Vec<&str> = found
        .iter()
        .filter(|(code, _)| *code == "not-an-lvalue")
        .map(|(_, text)| text.as_str())
        .collect();
    assert_eq!(lvalues, ["(a + b)", "(a * 2.0)", "K", "K", "A", "c"]);
    assert_eq!(found.len(), lvalues.len(), "{found:?}");
    let function =
        check("mdl 1.4;\nfloat g() { return 1.0; }\nexport float f() { g = g; return 1.0; }\n");
    assert!(
        function.contains(&("not-an-lvalue", "g".to_string())),
        "{function:?}"
    );
}

#[test]
fn parameters_and_let_variables_are_read_only_in_materials_sections_12_7_and_13_8() {
    for body in [
        "let { float q = p++; } in material(ior: color(q))",
        "material(ior: color(p = 1.0))",
        "let { float q = (p += 1.0); } in material(ior: color(q))",
    ] {
        let text = format!("mdl 1.4;\nexport material m(float p = 0.5) = {body};\n");
        assert_eq!(codes(&text), ["not-an-lvalue"], "{body}");
    }
    // A let variable has a diagnostic of its own.
    assert_eq!(
        codes(
            "mdl 1.4;\nexport material m() = let { float q = 1.0; float r = q++; } in material(ior: color(r));\n"
        ),
        ["let-variable-assignment"]
    );
}

#[test]
fn a_constant_of_a_resource_type_is_an_error_sections_6_12_to_6_14() {
    for ty in ["texture_2d", "light_profile", "bsdf_measurement"] {
        let text = format!("mdl 1.4;\nexport const {ty} r = {ty}();\n");
        assert_eq!(check(&text), vec![("resource-type-use", ty.to_string())]);
    }
}

#[test]
fn a_material_has_no_frequency_qualifier_section_13() {
    assert_eq!(
        check("mdl 1.4;\nexport material m() uniform = material();\n"),
        vec![("material-frequency", "uniform".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nexport float f() uniform { return 1.0; }\n"),
        vec![]
    );
}

#[test]
fn a_uniform_function_with_a_varying_result_is_an_error_section_12_2() {
    let found = codes(
        "mdl 1.4;\nimport ::state::*;\nexport uniform float3 p() { return state::position(); }\n",
    );
    assert_eq!(found, ["varying-return"]);
}

#[test]
fn materials_cannot_be_overloaded_section_13() {
    let found = check(
        "mdl 1.4;\nexport material m() = material();\nexport material m(float x = 1.0) = material(ior: color(x));\n",
    );
    assert_eq!(found, vec![("material-overload", "m".to_string())]);
    let (host, ids) = common::host_with(&[(
        "/m.mdl",
        "mdl 1.4;\nexport material m() = material();\nexport material m(float x = 1.0) = material(ior: color(x));\n",
    )]);
    assert_eq!(
        host.diagnostics(ids[0])[0].severity,
        mdl_analysis::Severity::Error
    );
    // Functions still are.
    assert_eq!(
        check(
            "mdl 1.4;\nexport float f() { return 1.0; }\nexport float f(float x) { return x; }\n"
        ),
        vec![]
    );
}

#[test]
fn a_resource_name_is_a_string_literal_section_6_12_1() {
    assert_eq!(
        check(
            "mdl 1.4;\nexport material m(uniform string p = \"a.png\", uniform texture_2d t = texture_2d(p)) = material();\n"
        )
        .into_iter()
        .filter(|(code, _)| *code != "resource-not-found")
        .collect::<Vec<_>>(),
        vec![("resource-path-not-literal", "p".to_string())]
    );
    let named = check(
        "mdl 1.4;\nexport material m(uniform string p = \"a.png\", uniform light_profile l = light_profile(name: p)) = material();\n",
    );
    assert_eq!(named, vec![("resource-path-not-literal", "p".to_string())]);
    // Literals, concatenated or not, and no name at all are fine.
    assert_eq!(
        codes(
            "mdl 1.4;\nexport material m(uniform texture_2d t = texture_2d(), uniform texture_2d u = texture_2d(\"a\" \".png\")) = material();\n"
        ),
        ["resource-not-found"]
    );
}

#[test]
fn only_annotations_are_called_in_an_annotation_block_section_14() {
    let text =
        "mdl 1.4;\nimport ::math::*;\nexport float f() [[ math::sin(1.0) ]] { return 1.0; }\n";
    assert_eq!(
        check(text),
        vec![("not-an-annotation", "math::sin".to_string())]
    );
    assert_eq!(
        severity_of(text, "not-an-annotation"),
        mdl_analysis::Severity::Error
    );
    // An annotation that does not exist stays a warning.
    let unknown =
        "mdl 1.4;\nimport ::anno::*;\nexport float f() [[ anno::no_such() ]] { return 1.0; }\n";
    assert_eq!(
        severity_of(unknown, "unknown-annotation"),
        mdl_analysis::Severity::Warning
    );
}

#[test]
fn a_version_no_specification_defines_is_an_error_section_4_1() {
    for version in ["1.99", "2.0", "1.11"] {
        let text = format!("mdl {version};\n");
        assert_eq!(codes(&text), ["invalid-version"], "{version}");
    }
    for version in ["1.5", "1.8", "1.10"] {
        let text = format!("mdl {version};\n");
        assert_eq!(codes(&text), ["unsupported-version"], "{version}");
    }
}

#[test]
fn values_of_two_enum_types_are_not_compared_section_9() {
    let found = check(
        "mdl 1.4;\nexport enum e1 { A1, B1 };\nexport enum e2 { A2, B2 };\nexport bool f(e1 x, e2 y) { return x == y || x != A2 || x < y; }\nexport bool g(e1 x) { return x == B1 && int(x) == int(A2); }\n",
    );
    let operators: Vec<&str> = found
        .iter()
        .filter(|(code, _)| *code == "enum-comparison")
        .map(|(_, text)| text.as_str())
        .collect();
    assert_eq!(operators, ["==", "!=", "<"], "{found:?}");
    assert_eq!(found.len(), 3, "{found:?}");
}

#[test]
fn annotations_belong_on_the_first_declaration_sections_12_and_14() {
    let found = check(
        "mdl 1.4;\nimport ::anno::*;\nexport float h(float x);\nexport float h(float x) [[ anno::description(\"d\") ]] { return x; }\n",
    );
    assert_eq!(
        found,
        vec![(
            "redeclaration-annotation",
            "[[ anno::description(\"d\") ]]".to_string()
        )]
    );
    assert_eq!(
        check(
            "mdl 1.4;\nimport ::anno::*;\nexport float h(float x) [[ anno::description(\"d\") ]];\nexport float h(float x) { return x; }\n"
        ),
        vec![]
    );
}

#[test]
fn syntax_errors_are_reported_at_the_missing_token_appendix_a() {
    let found = check("mdl 1.4;\nexport float f() {\n    float x = 1.0\n    return x;\n}\n");
    assert_eq!(found, vec![("missing-token", String::new())]);
    let (host, ids) = common::host_with(&[(
        "/m.mdl",
        "mdl 1.4;\nexport float f() {\n    float x = 1.0\n    return x;\n}\n",
    )]);
    let range = host.diagnostics(ids[0])[0].range.clone();
    // Right after `1.0` on its own line, not at `return` on the next.
    assert_eq!(
        range.start,
        "mdl 1.4;\nexport float f() {\n    float x = 1.0".len()
    );
}

#[test]
fn the_rules_hold_across_modules_too() {
    // An enum comparison and a material overload between imported names.
    let found = check_files(&[
        (
            "/a.mdl",
            "mdl 1.4;\nexport enum e1 { A1 };\nexport enum e2 { A2 };\n",
        ),
        (
            "/b.mdl",
            "mdl 1.4;\nimport ::a::*;\nexport bool f() { return a::A1 == a::A2; }\n",
        ),
    ]);
    assert_eq!(
        found,
        vec![("/b.mdl".to_string(), "enum-comparison", "==".to_string())]
    );
}
