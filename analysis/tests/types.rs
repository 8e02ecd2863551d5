//! Typing and overload resolution through the host. Each test names the
//! spec section whose rule it checks.

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;

fn check(text: &str) -> Vec<(&'static str, String)> {
    let mut host = AnalysisHost::new();
    let id = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), id)]),
    )]);
    host.diagnostics(id)
        .iter()
        .filter(|d| !d.code.starts_with("unused-"))
        .map(|d| (d.code, text[d.range.clone()].to_string()))
        .collect()
}

#[test]
fn the_first_overload_example_of_section_12_4() {
    let text = "mdl 1.4;\nusing ::std import max;\n\
        int foo(float x) { return 1; }\nint foo(double x) { return 2; }\n\
        int bar(int a, int b) { return 3; }\nint bar(float a, double b) { return 4; }\nint bar(double b, float c) { return 5; }\n\
        float max(int a, float b) { return 6.0; }\n\
        int overload_resolution_example() {\n\
          foo(1);\n  foo(1.0f);\n  foo(1.0d);\n  bar(1, 1);\n  bar(1.0f, 1.0f);\n  max(1, 1);\n  max(1, 1.0f);\n  return 0;\n}\n";
    assert_eq!(check(text), vec![("ambiguous-call", "bar".to_string())]);
}

#[test]
fn the_named_argument_example_of_section_12_4() {
    let text = "mdl 1.4;\nint foo(int a = 0, float b = 0) { return 1; }\nint foo(float b = 0, float a = 0) { return 2; }\n\
        int overload_resolution_example() {\n\
          foo();\n  foo(1);\n  foo(1.0f);\n  foo(a: 1);\n  foo(1, b: 1.0f);\n  foo(a: 1, b: 1.0f);\n  return 0;\n}\n";
    assert_eq!(
        check(text),
        vec![("ambiguous-call", "foo".to_string())],
        "only `foo()` is ambiguous"
    );
}

#[test]
fn a_single_candidate_reports_the_argument_at_fault_section_12_4() {
    let found = check("mdl 1.4;\nfloat f(float x) { return x; }\nfloat g() { return f(1.0d); }\n");
    assert_eq!(
        found,
        vec![("argument-type-mismatch", "1.0d".to_string())],
        "a double where a float is needed"
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float x) { return x; }\nfloat g() { return f(1.0, 2.0); }\n"),
        vec![("too-many-arguments", "f(1.0, 2.0)".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float x) { return x; }\nfloat g() { return f(); }\n"),
        vec![("missing-argument", "f()".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float x) { return x; }\nfloat g() { return f(y: 1.0); }\n"),
        vec![("unknown-parameter", "y".to_string())]
    );
    assert_eq!(
        check(
            "mdl 1.4;\nfloat f(float x, float y = 0.0) { return x; }\nfloat g() { return f(x: 1.0, 2.0); }\n"
        ),
        vec![("positional-after-named", "2.0".to_string())]
    );
}

#[test]
fn no_matching_overload_lists_every_candidate() {
    let text = "mdl 1.4;\nint f(int a) { return a; }\nint f(string s) { return 0; }\nint g() { return f(color(1.0)); }\n";
    let mut host = AnalysisHost::new();
    let id = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/r".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), id)]),
    )]);
    let diagnostic = host
        .diagnostics(id)
        .iter()
        .find(|d| d.code == "no-matching-overload")
        .expect("a no-matching-overload diagnostic");
    assert!(
        diagnostic
            .message
            .contains("no overload of `f` takes (color)"),
        "{}",
        diagnostic.message
    );
    assert_eq!(diagnostic.related.len(), 2);
    assert!(
        diagnostic.related[0].message.contains("f(int a)"),
        "{}",
        diagnostic.related[0].message
    );
}

#[test]
fn standard_library_calls_are_checked_section_20() {
    assert_eq!(
        check(
            "mdl 1.4;\nimport ::math::*;\nfloat f(float3 v) { return math::length(v) + math::max(1, 2.0); }\n"
        ),
        vec![]
    );
    assert_eq!(
        check("mdl 1.4;\nimport ::math::*;\nfloat f() { return math::sin(\"x\"); }\n"),
        vec![("no-matching-overload", "math::sin".to_string())]
    );
    assert_eq!(
        check(
            "mdl 1.4;\nimport ::df::*;\nmaterial b() = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: 0.5)));\n"
        ),
        vec![("argument-type-mismatch", "0.5".to_string())],
        "no implicit conversion from float to color (6.11.2)"
    );
}

#[test]
fn standard_modules_follow_the_callers_version_section_15_4() {
    // MDL 1.4 changed fresnel_layer's ior from color to float.
    let call = "import ::df::*;\nmaterial b() = material(surface: material_surface(scattering: df::fresnel_layer(ior: color(1.5), layer: df::specular_bsdf())));\n";
    assert_eq!(check(&format!("mdl 1.2;\n{call}")), vec![]);
    assert_eq!(
        check(&format!("mdl 1.4;\n{call}")),
        vec![("argument-type-mismatch", "color(1.5)".to_string())]
    );
}

#[test]
fn what_mdl_1_4_added_is_not_seen_by_older_modules_section_26() {
    // Section 26 lists what 1.4 added: the debug module, fresnel_factor,
    // the color mixers and layerers, and four annotations.
    let text = "import ::debug::*;
import ::df::*;
import ::anno::*;
        material b() = material(surface: material_surface(scattering: df::fresnel_factor(color(1.5), color(0.1))));
        export float f(float x = 1.0 [[ anno::ui_order(1), anno::hidden() ]]) { debug::breakpoint(); return x; }
";
    assert_eq!(check(&format!("mdl 1.4;\n{text}")), vec![]);
    assert_eq!(
        check(&format!("mdl 1.3;\n{text}")),
        vec![
            ("not-in-version", "df::fresnel_factor".to_string()),
            ("annotation-not-in-version", "anno::ui_order".to_string()),
            ("not-in-version", "debug::breakpoint".to_string()),
        ]
    );
}

#[test]
fn return_values_convert_implicitly_section_11_3() {
    assert_eq!(
        check("mdl 1.4;\nfloat f() { return 1.0d; }\n"),
        vec![("return-type-mismatch", "1.0d".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\ndouble f() { return 1; }\nfloat g() { return 2; }\n"),
        vec![]
    );
    assert_eq!(
        check("mdl 1.4;\ncolor f() { return 0.5; }\n"),
        vec![("return-type-mismatch", "0.5".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nmaterial m() = 1.0;\n"),
        vec![("return-type-mismatch", "1.0".to_string())]
    );
}

#[test]
fn initialization_is_construction_but_assignment_is_not_section_6_2() {
    // `float x = 1.0d;` is a legal explicit conversion; assigning is not.
    assert_eq!(
        check("mdl 1.4;\nfloat f() { float x = 1.0d; return x; }\n"),
        vec![]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f() { float x; x = 1.0d; return x; }\n"),
        vec![("assignment-type-mismatch", "1.0d".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nint f() { int x = 1; x += 2; x = x % 3; return x; }\n"),
        vec![]
    );
    assert_eq!(
        check("mdl 1.4;\nint f() { 1 = 2; return 0; }\n"),
        vec![("not-an-lvalue", "1".to_string())]
    );
}

#[test]
fn operators_follow_the_type_rules_section_6() {
    assert_eq!(
        check("mdl 1.4;\nfloat3 f(float3 x) { return x - 1; }\n"),
        vec![],
        "the example of 6.8.4"
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float a) { return a % 2.0; }\n"),
        vec![("no-matching-operator", "%".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\ncolor f(color c) { return 0.5 / c; }\n"),
        vec![("no-matching-operator", "/".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\ncolor f(color c) { return c / 2 + c * 0.5; }\n"),
        vec![]
    );
    assert_eq!(
        check("mdl 1.4;\nbool f(int a) { return a && true; }\n"),
        vec![("no-matching-operator", "&&".to_string())]
    );
    assert_eq!(
        check(
            "mdl 1.4;\nfloat2 f(float3x2 m, float3 v) { return m * v; }\nfloat3 g(float3x2 m, float3 v) { return m * v; }\n"
        ),
        vec![("return-type-mismatch", "m * v".to_string())],
        "a 3-column, 2-row matrix times a float3 is a float2 (6.9.4)"
    );
}

#[test]
fn members_of_vectors_structs_and_materials_sections_6_8_3_8_13() {
    assert_eq!(
        check("mdl 1.4;\nfloat f(float2 v) { return v.x + v.y; }\n"),
        vec![]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float2 v) { return v.z; }\n"),
        vec![("unknown-member", "z".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(color c) { return c.x; }\n"),
        vec![("unknown-member", "x".to_string())]
    );
    let text = "mdl 1.4;\nstruct pair { float a; color b = color(0.0); };\nfloat f(pair p) { return p.a; }\ncolor g(pair p) { return p.c; }\n\
        material h(material m) = material(ior: m.surface.emission.intensity + m.ior);\n";
    assert_eq!(check(text), vec![("unknown-member", "c".to_string())]);
}

#[test]
fn subscripts_apply_to_arrays_vectors_and_matrices_section_7_4() {
    assert_eq!(
        check(
            "mdl 1.4;\nfloat f(float[<n>] a, float3 v, float3x3 m) { return a[0] + v[1] + m[2].x; }\n"
        ),
        vec![]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float a) { return a[0]; }\n"),
        vec![("not-indexable", "a[0]".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float3 v) { return v[0.5]; }\n"),
        vec![("index-not-int", "0.5".to_string())]
    );
}

#[test]
fn enum_values_convert_to_int_section_9() {
    let text = "mdl 1.4;\nenum detail { low, medium = 5, high };\nint f(detail d = medium) { return d + 1; }\nint g() { return f(high) + low; }\nfloat h(int i) { return i; }\nfloat k() { return h(high); }\n";
    assert_eq!(check(text), vec![]);
}

#[test]
fn arrays_pass_to_size_deferred_parameters_section_7_3() {
    let text = "mdl 1.4;\nfloat sum(float[<n>] values) { return values[0]; }\nfloat f() { float[4] w(.2, .3, .5, 1.4); return sum(w) + sum(float[](1.0, 2.0)); }\n\
        float g() { return sum(1.0); }\n";
    assert_eq!(
        check(text),
        vec![("argument-type-mismatch", "1.0".to_string())]
    );
}

#[test]
fn defaults_follow_required_parameters_section_12() {
    assert_eq!(
        check(
            "mdl 1.4;\nfloat function_example(float a, float b = 0.0, float c = b) { return a; }\n"
        ),
        vec![]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float a = 0.0, float b) { return a + b; }\n"),
        vec![("default-before-required", "b".to_string())]
    );
}

#[test]
fn repeated_declarations_section_12() {
    // "It is not an error to have the same function declaration more than
    // once in an MDL file if only the first declaration uses default
    // initializers. The function definition must be unique."
    assert_eq!(
        check(
            "mdl 1.4;\nfloat f(float a = 1.0);\nfloat f(float a);\nfloat f(float a) { return a; }\n"
        ),
        vec![]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float a);\nfloat f(float a = 1.0) { return a; }\n"),
        vec![("repeated-default", "f".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float a) { return a; }\nfloat f(float a) { return 2.0 * a; }\n"),
        vec![("duplicate-definition", "f".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float a) { return a; }\nint f(float b) { return 1; }\n"),
        vec![("conflicting-return-type", "f".to_string())],
        "overloads differ by more than the return type or parameter names (12.3)"
    );
}

#[test]
fn a_typedef_name_does_not_make_a_new_overload_section_10() {
    assert_eq!(
        check(
            "mdl 1.4;\ntypedef float real;\nfloat f(float a) { return a; }\nfloat f(real a) { return a; }\n"
        ),
        vec![("duplicate-definition", "f".to_string())]
    );
    // The example of section 10 itself; its empty bodies stand for code
    // and also lack a return.
    let findings = check(
        "mdl 1.4;\ntypedef int number;\nint overload_example( number x) {}\nint overload_example( int    x) {} // error -- redefinition of my_function\n",
    );
    let redefinitions: Vec<_> = findings
        .iter()
        .filter(|(code, _)| *code != "missing-return")
        .collect();
    assert_eq!(
        redefinitions,
        vec![&("duplicate-definition", "overload_example".to_string())]
    );
}

#[test]
fn functions_cannot_be_recursive_section_12() {
    assert_eq!(
        check("mdl 1.4;\nint fact(int n) { return n <= 1 ? 1 : n * fact(n - 1); }\n"),
        vec![("recursion", "fact".to_string())]
    );
    let found = check(
        "mdl 1.4;\nint odd(int n);\nint even(int n) { return n == 0 ? 1 : odd(n - 1); }\nint odd(int n) { return n == 0 ? 0 : even(n - 1); }\n",
    );
    assert_eq!(
        found,
        vec![
            ("recursion", "odd".to_string()),
            ("recursion", "even".to_string())
        ]
    );
    assert_eq!(
        check("mdl 1.4;\nint g(int n) { return n; }\nint f(int n) { return g(g(n)); }\n"),
        vec![]
    );
}

#[test]
fn break_and_continue_need_a_loop_section_11_3() {
    assert_eq!(
        check("mdl 1.4;\nint f() { break; return 0; }\n"),
        vec![("break-outside-loop", "break;".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nint f(int x) { switch (x) { case 0: continue; } return 0; }\n"),
        vec![("continue-outside-loop", "continue;".to_string())]
    );
    assert_eq!(
        check(
            "mdl 1.4;\nint f(int x) { while (x > 0) { switch (x) { case 1: break; default: continue; } x--; } return x; }\n"
        ),
        vec![]
    );
}

#[test]
fn switches_select_on_int_with_constant_labels_section_11_2() {
    let text = "mdl 1.4;\nenum mode { a, b };\nconst int K = 3;\nint f(mode m, int y) {\n  switch (m) { case a: return 1; case b: return 2; }\n  \
        switch (y) { case K: return 3; case K + 1: return 4; case -1: return 5; }\n  return 0;\n}\n";
    assert_eq!(check(text), vec![]);
    assert_eq!(
        check("mdl 1.4;\nint f(float x) { switch (x) { case 0: break; } return 0; }\n"),
        vec![("switch-not-int", "(x)".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nint f(int x, int y) { switch (x) { case y: break; } return 0; }\n"),
        vec![("non-constant-case-label", "y".to_string())]
    );
}

#[test]
fn built_in_constructors_sections_6_7_1_6_8_1_6_11_1() {
    let text = "mdl 1.4;\nfloat f() {\n  bool b1 = true;\n  int i0 = 0, i4 = 4;\n  float s2 = 2.0, s3 = 3.0;\n  float4 v4(b1, s2, s3, i4);\n  float3 v3(i0, b1, s2);\n  bool3 vb3(v3);\n  \
        float3 n = float3(x: 1.0, y: 2.0, z: 3.0);\n  color c = color(float3(0.5)) + color(1.0, 0.5, 0.2) + color(0.3);\n  float3 back = float3(c);\n  int i = int(2.5d);\n  \
        return v4.x + vb3.x + n.y + back.z + i;\n}\n";
    assert_eq!(check(text), vec![]);
    assert_eq!(
        check("mdl 1.4;\nfloat3 f() { return float3(1.0, 2.0); }\n"),
        vec![("no-matching-overload", "float3".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat2 f(color c) { return float2(c); }\n"),
        vec![("no-matching-overload", "float2".to_string())],
        "only float3 converts from color"
    );
    assert_eq!(
        check("mdl 1.4;\ncolor f() { return color(1.0, 2.0); }\n"),
        vec![("no-matching-overload", "color".to_string())]
    );
}

#[test]
fn struct_constructors_section_8_1() {
    let text = "mdl 1.4;\nstruct polygon { int sides; color fill_color = color(1,1,1); color edge_color = color(0,0,0); };\n\
        polygon f() {\n  polygon triangle(3, color(1, 0, 0), color(0.5, 0.5, 0.5));\n  polygon nogon;\n  polygon copy(triangle);\n  \
        return polygon(sides: 4, edge_color: color(1.0));\n}\n";
    assert_eq!(check(text), vec![]);
    let found = check(
        "mdl 1.4;\nstruct polygon { int sides; color fill_color = color(1); };\npolygon f() { return polygon(sides: 4, fill: color(0.0)); }\n",
    );
    assert_eq!(found, vec![("no-matching-overload", "polygon".to_string())]);
}

#[test]
fn material_constructors_take_their_fields_by_name_section_13() {
    let text = "mdl 1.4;\nimport ::df::*;\nmaterial m(color tint = color(0.5)) = material(\n  thin_walled: false,\n  \
        surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint), emission: material_emission(intensity: color(0.0))),\n  \
        volume: material_volume(absorption_coefficient: color(0.1)),\n  geometry: material_geometry(cutout_opacity: 1.0)\n);\n";
    assert_eq!(check(text), vec![]);
    assert_eq!(
        check("mdl 1.4;\nmaterial m() = material(surfaces: material_surface());\n"),
        vec![("no-matching-overload", "material".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nmaterial m() = material(ior: 1.5);\n"),
        vec![("no-matching-overload", "material".to_string())],
        "ior is a color, and a float does not convert to color (6.11.2)"
    );
}

#[test]
fn constants_are_initialized_with_constant_expressions_sections_6_5_and_6_6() {
    let text = "mdl 1.4;\nimport ::math::*;\nconst float example_constant = 2 * 3.14159;\nenum e { a = 1, b = a + 1 };\n\
        const int k = b * 3 - (1 << 2);\nconst float s = math::sin(0.5) + float(k);\nconst float3 v = float3(1.0, 2.0, 3.0);\nconst color c = color(v);\n";
    assert_eq!(check(text), vec![]);
    assert_eq!(
        check("mdl 1.4;\nfloat f() { return 1.0; }\nconst float k = f();\n"),
        vec![("non-constant-initializer", "f".to_string())],
        "user functions are not constant"
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float x) { const float k = x * 2.0; return k; }\n"),
        vec![("non-constant-initializer", "x".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f() { return 1.0; }\nenum e { a = 1, b = int(f()) };\n"),
        vec![("non-constant-initializer", "f".to_string())]
    );
}

#[test]
fn division_by_zero_in_a_constant_is_an_error_section_6_5() {
    assert_eq!(
        check("mdl 1.4;\nconst int k = 1 / 0;\n"),
        vec![("division-by-zero", "0".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nconst int z = 2 - 2;\nconst int k = 7 % z;\n"),
        vec![("division-by-zero", "z".to_string())]
    );
    assert_eq!(check("mdl 1.4;\nconst int k = 1 / 2;\n"), vec![]);
}

#[test]
fn array_sizes_are_constant_and_not_negative_section_7() {
    let text = "mdl 1.4;\nconst int N = 4;\nenum e { two = 2 };\nfloat f(float[<n>] a) {\n  float[N * 2] b;\n  float[two] c;\n  float[n] d;\n  return a[0] + b[0] + c[0] + d[0];\n}\n";
    assert_eq!(check(text), vec![]);
    assert_eq!(
        check("mdl 1.4;\nfloat f(int n) { float[n] b; return b[0]; }\n"),
        vec![("non-constant-array-size", "n".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nconst int N = 2;\ntypedef float[N - 3] bad;\n"),
        vec![("negative-array-size", "N - 3".to_string())]
    );
}

#[test]
fn case_labels_are_constant_and_distinct_section_11_2() {
    assert_eq!(
        check(
            "mdl 1.4;\nenum e { a, b = 3, c };\nint f(int x) { switch (x) { case a: return 1; case 0: return 2; case c: return 3; case 4: return 4; } return 0; }\n"
        ),
        vec![
            ("duplicate-case-label", "0".to_string()),
            ("duplicate-case-label", "4".to_string())
        ]
    );
    assert_eq!(
        check(
            "mdl 1.4;\nint g() { return 1; }\nint f(int x) { switch (x) { case g(): break; } return 0; }\n"
        ),
        vec![("non-constant-case-label", "g".to_string())]
    );
}

#[test]
fn annotation_arguments_are_constant_section_14_1() {
    let found = check(
        "mdl 1.4;\nimport ::anno::*;\nfloat g() { return 0.5; }\nfloat f(float x = 0.5 [[ anno::hard_range(0.0, g()) ]]) { return x; }\n",
    );
    assert_eq!(
        found,
        vec![("non-constant-annotation-argument", "g".to_string())]
    );
}

#[test]
fn matrix_and_resource_constructors_sections_6_9_1_6_12_1() {
    let text = "mdl 1.4;\nimport ::tex::*;\nfloat3x3 f() { return float3x3(1.0); }\nfloat4x3 g(float3 c) { return float4x3(c, c, c, c); }\nfloat3x2 h() { return float3x2(1.0, 0.0, 0.0, 1.0, 0.0, 0.0); }\n\
        double3x2 k(float3x2 m) { return double3x2(m); }\n\
        export material m(uniform texture_2d t = texture_2d(\"\", tex::gamma_srgb), uniform light_profile l = light_profile(\"\")) = material();\n";
    assert_eq!(check(text), vec![]);
    assert_eq!(
        check("mdl 1.4;\nfloat3x2 f(float3 c) { return float3x2(c, c); }\n"),
        vec![("no-matching-overload", "float3x2".to_string())]
    );
    assert_eq!(
        check(
            "mdl 1.4;\nexport material m(uniform texture_2d t = texture_2d(1.0)) = material();\n"
        ),
        vec![("no-matching-overload", "texture_2d".to_string())]
    );
}

#[test]
fn annotations_resolve_like_functions_and_mismatches_are_warnings_section_14() {
    let text = "mdl 1.4;\nimport ::anno::*;\nannotation annotation_example(float f, string s = \"\");\n\
        material m(color p = color(0) [[ annotation_example(1.5, s: \"a string\"), anno::hard_range(0.0, 1.0), anno::display_name(\"P\") ]]) = material();\n";
    assert_eq!(check(text), vec![]);
    let found = check(
        "mdl 1.4;\nimport ::anno::*;\nfloat f(float x = 0.5 [[ anno::display_name(1.0), anno::hard_range(0.0) ]]) { return x; }\n",
    );
    assert_eq!(
        found,
        vec![
            ("annotation-mismatch", "1.0".to_string()),
            ("annotation-mismatch", "anno::hard_range".to_string()),
        ]
    );
}

#[test]
fn size_identifiers_bind_one_size_per_call_section_12_5() {
    // "both arguments need to be of the same type, and here in particular
    // of the same array size"
    let text = "mdl 1.4;\nfloat inner_product(float[<n>] a, float[n] b) { return a[0] * b[0]; }\n\
        float f() { return inner_product(float[](1.0, 2.0), float[](3.0, 4.0)); }\nfloat g() { return inner_product(float[](1.0, 2.0), float[](3.0)); }\n";
    assert_eq!(
        check(text),
        vec![("array-size-mismatch", "float[](3.0)".to_string())]
    );
}

#[test]
fn the_conditional_operator_section_6_4() {
    assert_eq!(
        check("mdl 1.4;\nfloat f(bool b) { return b ? 1 : 0.5; }\n"),
        vec![]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(int i) { return i ? 1.0 : 0.5; }\n"),
        vec![("condition-not-bool", "i".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\ncolor f(bool b) { return b ? color(1.0) : 0.5; }\n"),
        vec![(
            "conditional-type-mismatch",
            "b ? color(1.0) : 0.5".to_string()
        )]
    );
}

#[test]
fn initializers_construct_the_declared_type_section_6_2() {
    let text = "mdl 1.4;\nfloat f() {\n  float x = 1.0d;\n  color c = 0.5;\n  float3 v = 1;\n  float3 w(1.0, 2.0, 3.0);\n  int i = 2.7;\n  return x + v.x + w.y + i + c == color(0.5) ? 1.0 : 0.0;\n}\n";
    assert!(
        check(text)
            .iter()
            .all(|(code, _)| *code != "initializer-type-mismatch"),
        "{:?}",
        check(text)
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f() { float x = \"one\"; return x; }\n"),
        vec![("initializer-type-mismatch", "\"one\"".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f() { float3 v(1.0, 2.0); return v.x; }\n"),
        vec![("no-matching-overload", "float3".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f(float x = \"none\") { return x; }\n"),
        vec![("initializer-type-mismatch", "\"none\"".to_string())],
        "defaults are initializations too"
    );
}

#[test]
fn size_identifiers_and_constants_are_read_only() {
    assert_eq!(
        check("mdl 1.4;\nint f(float[<n>] a) { n = 2; return n; }\n"),
        vec![("not-an-lvalue", "n".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nint f() { const int k = 1; k = 2; return k; }\n"),
        vec![("not-an-lvalue", "k".to_string())]
    );
}

#[test]
fn the_array_constructor_examples_of_section_7_1_and_7_2() {
    let text = "mdl 1.4;\nfloat sum_array(float[<n>] a) { return a[0]; }\n\
        float array_examples(float[<count>] values) {\n\
          int[4] channels(0, 1, 2, 3);\n  int[4] channels2 = int[](0, 1, 2, 3);\n\
          float[3] weights = float[3]();\n  float[3] weights2;\n  float[3] copy = float[3](weights);\n\
          float sum = sum_array(float[count]());\n\
          return sum + sum_array(float[count](values)) + channels[0] + channels2[0] + weights2[0] + copy[0];\n}\n";
    assert_eq!(check(text), vec![]);
}

#[test]
fn array_constructors_take_positional_values_of_the_element_type_section_7_1() {
    assert_eq!(
        check("mdl 1.4;\nfloat f() { float[2] a = float[2](1.0, 2.0, 3.0); return a[0]; }\n"),
        vec![("array-constructor-arity", "float[2]".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f() { float[2] a = float[2](x: 1.0, y: 2.0); return a[0]; }\n"),
        vec![("named-array-constructor-argument", "x".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f() { float[] a = float[](1.0, \"two\"); return a[0]; }\n"),
        vec![("array-element-type-mismatch", "\"two\"".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nfloat f() { int[2] a(1, 2.5d); return a[0]; }\n"),
        vec![("array-element-type-mismatch", "2.5d".to_string())]
    );
    assert_eq!(
        check(
            "mdl 1.4;\nfloat f(float[<n>] v) { float[n] a = float[n](1.0, 2.0); return a[0] + v[0]; }\n"
        ),
        vec![("array-constructor-arity", "float[n]".to_string())]
    );
}

#[test]
fn only_functions_and_types_can_be_called_section_12() {
    assert_eq!(
        check(
            "mdl 1.4;\nconst int K = 1;\nfloat f(float x) {\n  float y = x(1.0);\n  return y + K(2);\n}\n"
        ),
        vec![
            ("not-callable", "x".to_string()),
            ("not-callable", "K".to_string())
        ]
    );
    // A local struct type is called to construct a value.
    assert_eq!(
        check(
            "mdl 1.4;\nfloat f() {\n  struct pair { float a; };\n  pair p = pair(1.0);\n  return p.a;\n}\n"
        ),
        vec![]
    );
}

#[test]
fn functions_and_types_are_not_values_section_6() {
    assert_eq!(
        check(
            "mdl 1.4;\nstruct p { float a; };\nfloat g() { return 1.0; }\nfloat f() {\n  float z = g;\n  float w = p;\n  return z + w + g();\n}\n"
        ),
        vec![
            ("not-a-value", "g".to_string()),
            ("not-a-value", "p".to_string())
        ]
    );
}

#[test]
fn case_labels_are_integral_constants_section_11_2() {
    assert_eq!(
        check(
            "mdl 1.4;\nenum e { a, b };\nint f(int k, e m) {\n  switch (k) { case 1.5: return 1; case a: return 2; }\n  switch (m) { case b: return 3; case 0: return 4; case \"c\": return 5; }\n  return 0;\n}\n"
        ),
        vec![
            ("case-label-type", "1.5".to_string()),
            ("case-label-type", "\"c\"".to_string())
        ]
    );
}

#[test]
fn the_function_variant_examples_of_section_12_6() {
    // "it is legal for the call in a function variant to not provide
    // arguments for parameters that have no initializers".
    let text = "mdl 1.4;\n\
        float example_function(float a, color b = color(0), bool c = false) { return c ? a : 0.0; }\n\
        float example_variant(*) = example_function(c: true);\n\
        float shared(*) = let { bool t = true; } in example_function(c: t);\n\
        float twice(*) = example_variant(b: color(1.0));\n\
        float f() { return example_function(1.0) + example_variant(a: 2.0) + twice(3.0) + shared(4.0); }\n";
    assert_eq!(check(text), vec![]);
}

#[test]
fn function_variants_are_calls_with_the_callee_return_type_section_12_6() {
    let base = "mdl 1.4;\nfloat g(float a = 1.0) { return a; }\n";
    assert_eq!(
        check(&format!("{base}float v(*) = g() + 1.0;\n")),
        vec![("variant-not-call", "g() + 1.0".to_string())]
    );
    assert_eq!(
        check(&format!("{base}int v(*) = g(a: 2.0);\n")),
        vec![("variant-return-type", "g(a: 2.0)".to_string())]
    );
    assert_eq!(
        check(&format!(
            "{base}float[2] h(float[2] x = float[2]()) {{ return x; }}\nfloat[<n>] v(*) = h();\n"
        )),
        vec![("variant-deferred-return", "<n>".to_string())]
    );
    // Outside a variant, a parameter without default still needs an argument.
    assert_eq!(
        check("mdl 1.4;\nfloat g(float a) { return a; }\nfloat f() { return g(); }\n"),
        vec![("missing-argument", "g()".to_string())]
    );
}

#[test]
fn the_array_declaration_examples_of_section_7() {
    let text = "mdl 1.4;\n\
        float sum_array(float[<count>] values) { return values[0]; }\n\
        float inner_product(float[<n>] a, float[n] b) { return a[0] * b[0]; }\n\
        float f() {\n  int[4] channels;\n  float[3] weights;\n  bool[7] layer_active;\n\
          return sum_array(weights) + inner_product(weights, weights) + channels[0] + (layer_active[0] ? 1.0 : 0.0);\n}\n";
    assert_eq!(check(text), vec![]);
    // "Two size-immediate arrays have the same type only if both the type
    // of array element and their sizes are the same."
    assert_eq!(
        check("mdl 1.4;\nfloat f() {\n  float[3] a;\n  float[4] b = a;\n  return b[0];\n}\n"),
        vec![("initializer-type-mismatch", "a".to_string())]
    );
}

#[test]
fn the_structure_examples_of_section_8() {
    let text = "mdl 1.4;\n\
        struct color_pair {\n  color dark = color(0.2, 0.2, 0.2);\n  color bright = color(1.0, 0.2, 0.1);\n};\n\
        struct polygon {\n  int sides;\n  color fill_color = color(1,1,1);\n  color edge_color = color(0,0,0);\n};\n\
        color f() {\n  color_pair checkerboard;\n\
          polygon triangle( 3, color(1, 0, 0), color(0.5, 0.5, 0.5));\n  polygon nogon;\n\
          polygon copy = polygon(triangle);\n  polygon named = polygon(sides: 4, edge_color: color(1));\n\
          checkerboard.dark    = color(0.2, 0.2, 0.2);\n  checkerboard.bright = color(1.0, 0.2, 0.1);\n\
          color tile_color = checkerboard.dark;\n\
          return tile_color + nogon.fill_color + copy.edge_color + named.fill_color;\n}\n";
    assert_eq!(check(text), vec![]);
    // The field constructor's parameters are the fields, and `sides` has
    // no default; the default and copy constructors do not take
    // `fill_color` either.
    assert_eq!(
        check(
            "mdl 1.4;\nstruct polygon { int sides; color fill_color = color(1); };\npolygon p() { return polygon(fill_color: color(0)); }\n"
        ),
        vec![("no-matching-overload", "polygon".to_string())]
    );
}

#[test]
fn the_enumeration_examples_of_section_9() {
    let text = "mdl 1.4;\n\
        enum detail { low, medium, high };\n\
        enum bool_states {\n  on    = 1,\n  yes   = 1,\n  off   = 0,\n  no    = 0\n};\n\
        enum foo {\n  a = 2,\n  b = 1,\n  c    // c will implicitly be assigned the value 2\n};\n\
        int f(detail d = detail()) {\n  int x = high + on + c;\n  detail e = medium;\n  return x + d + e;\n}\n";
    assert_eq!(check(text), vec![]);
    // An int does not convert to an enum implicitly.
    assert_eq!(
        check("mdl 1.4;\nenum detail { low, medium, high };\ndetail f() { return 1; }\n"),
        vec![("return-type-mismatch", "1".to_string())]
    );
}

#[test]
fn the_size_deferred_parameter_examples_of_section_12_5() {
    // The examples, with the accumulator the first one leaves undeclared
    // and `local_variable_example`'s elided rest.
    let text = "mdl 1.4;\n\
        float sum_array( float[<count>] values) {\n  float result = 0.0;\n  for (int i = 0; i < count; ++i)\n    result += values[i];\n  return result;\n}\n\
        float inner_product( float[<n>] a, float[<m>] b) {\n  if (n != m)\n    return 0.0;\n  float result = 0.0;\n  for (int i = 0; i < n; ++i)\n    result += a[i] * b[i];\n  return result;\n}\n\
        float inner_product( float[<n>] a, float[n] b) {\n  float result = 0.0;\n  for (int i = 0; i < n; ++i)\n    result += a[i] * b[i];\n  return result;\n}\n\
        float inner_product( float[2] a, float[2] b) {\n  return a[0]*b[0] + a[1]*b[1];\n}\n\
        int[n] id( int[<n>] a) {\n  return a;\n}\n\
        int local_variable_example( int[<n>] a) {\n  int[n] b = a;\n  float[n] c;\n  return b[0] + int(c[0]);\n}\n\
        float[n] scale( int[<n>] a, float s) {\n  float[n] result;\n  for (int i = 0; i < n; ++i)\n    result[i] = s * a[i];\n  return result;\n}\n\
        float magic_sum( float[<n>] a) {\n  float[3] b( 0, 1, 2);\n  return sum_array(a) + sum_array(b);\n}\n\
        float initializer_example( float[<n>] a = float[] (1.0)) {\n  return sum_array(a);\n}\n\
        float use() {\n  float[4] weights( .2, .3, .5, 1.4 );\n  float total_weight = sum_array(weights);\n\
          float result = initializer_example( float[] (3.0, 4.0, 5.0));\n\
          return total_weight + result + inner_product(weights, weights) + inner_product(float[2](1.0, 2.0), float[2](3.0, 4.0)) + scale(id(int[](1, 2)), 2.0)[0];\n}\n";
    assert_eq!(check(text), vec![]);
    // The size identifier of a return type must come from a parameter.
    assert_eq!(
        codes(&check("mdl 1.4;\nint[k] id(int[<n>] a) { return a; }\n")),
        vec!["unknown-name"]
    );
}

fn codes(findings: &[(&'static str, String)]) -> Vec<&'static str> {
    findings.iter().map(|(code, _)| *code).collect()
}

#[test]
fn size_deferred_arrays_do_not_convert_to_size_immediate_ones_section_12_5() {
    assert_eq!(
        check(
            "mdl 1.4;\nfloat two(float[2] a) { return a[0]; }\nfloat f(float[<n>] v) { return two(v); }\n"
        ),
        vec![("argument-type-mismatch", "v".to_string())]
    );
}

#[test]
fn the_function_examples_of_sections_12_1_to_12_3() {
    let text = "mdl 1.4;\nimport ::state::*;\n\
        float function_example( float a, float b = 0.0, float c = b );\n\
        float function_example( float a, float b, float c) { return a + b + c; }\n\
        float3 uniform_function_example( float3 param) uniform;\n\
        float3 uniform_function_example( float3 param) uniform { return param; }\n\
        float3 varying_function_example( float3 param) varying {\n  return param + state::normal();\n}\n\
        double use() {\n  double d = function_example( 5.0);\n  double e = function_example( 5.0, 0.0, 0.0);\n\
          double d1 = function_example( a: 5.0);\n  double d2 = function_example( b: 0.0, a: 5.0);\n  double d3 = function_example( c: 0.0, a: 5.0);\n\
          return d + e + d1 + d2 + d3;\n}\n";
    assert_eq!(check(text), vec![]);
    // A default may only name parameters declared before it.
    assert_eq!(
        codes(&check(
            "mdl 1.4;\nfloat g(float a = b, float b = 0.0) { return a + b; }\n"
        )),
        vec!["unknown-name"]
    );
}

#[test]
fn the_control_flow_examples_of_section_11() {
    let text = "mdl 1.4;\nint f(int x, int n) {\n\
        for (int i=0; i<10; i++) {\n    // ...\n}\n\
        while (x<n) {           // a while loop\n    if (x==0) break;\n    x++;\n}\n\
        do {                   // a do loop\n    x++;\n} while (x<n);\n\
        if (x<n) {\n    x = 1;\n} else {\n    x = 2;\n}\n\
        switch (x) {\n    case 0:\n        break;\n    case 1:\n        break;\n    case 2:\n        break;\n    default:\n        break;\n}\n\
        typedef int number;\n  struct local_pair { number a; number b; };\n  enum local_mode { one, two };\n  const int K = 2;\n\
        local_pair p(K, two);\n  return p.a + p.b;\n}\n";
    assert_eq!(check(text), vec![]);
}

#[test]
fn the_type_examples_of_section_6() {
    let text = "mdl 1.4;\nimport ::state::*;\n\
        const float example_constant = 2 * 3.14159;\n\
        float intensity(float wavelength) { return wavelength / 1000.0; }\n\
        color create_color() {\n\
          float[state::WAVELENGTH_BASE_MAX] wavelengths = state::wavelength_base();\n\
          float[state::WAVELENGTH_BASE_MAX] values;\n\
          for ( int i = 0; i < state::WAVELENGTH_BASE_MAX; ++i) {\n    values[i] = intensity( wavelengths[i]);\n  }\n\
          return color( wavelengths, values);\n}\n\
        float use() {\n\
          float3 a = float3(0.3, 0.1, 0.7);\n  float3 b = float3(x: 0.3, y: 0.1, z: 0.7);\n\
          float x(0.0);\n  float y = float(0.0);\n  float z = 0.0;\n\
          float x5(5);\n  int   y5(x5);\n  bool  z5(x5);\n\
          float3 f3;\n  int2   i2;\n  bool4  b4;\n\
          bool   b1 = true;\n  int    i0 = 0,   i4 = 4;\n  float  s2 = 2.0, s3 = 3.0;\n\
          float4 v4(b1, s2, s3, i4);\n  float3 v3(i0, b1, s2);\n  bool3  vb3(v3);\n\
          float4 v = v4;\n  float sum = 0.0;\n  for (int i=0; i<4; i++)\n    sum += v[i];\n\
          float3 x3(1, 2, 3);\n  float3 y3 = x3 - 1;\n\
          float3 col0(1.0, 0.0, 0.0);\n  float3 col1(0.0, 1.0, 0.0);\n  float3 col2(0.0, 0.0, 1.0);\n  float3 col3(0.0, 0.5, 0.0);\n\
          float4x3 mat(col0, col1, col2, col3);\n\
          float4x3 mat2(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.5, 0.0);\n\
          float3 col;\n  float element;\n  col = mat[1];\n  element = mat2[3][1];\n\
          float3x2 m32(float2(1.0), float2(2.0), float2(3.0));\n  float3x2 copied = float3x2(double3x2(m32));\n\
          return a.x + b.y + x + y + z + y5 + (z5 ? 1.0 : 0.0) + f3.x + i2.y + (b4.w ? 1.0 : 0.0) + vb3.x + sum + y3.z\n\
            + col.y + element + copied[0][1] + example_constant + average(create_color());\n}\n";
    let findings = check(&text.replace("average(", "math::average(").replace(
        "import ::state::*;\n",
        "import ::state::*;\nimport ::math::*;\n",
    ));
    assert_eq!(findings, vec![]);
    // "The dimension of the vectors must be the same as the size of
    // columns in the matrix" (6.9.2).
    assert_eq!(
        codes(&check(
            "mdl 1.4;\nfloat4x3 m() { return float4x3(float2(1.0), float2(1.0), float2(1.0), float2(1.0)); }\n"
        )),
        vec!["no-matching-overload"]
    );
}

#[test]
fn the_uv_tile_parameters_are_new_in_mdl_1_4_section_26() {
    let call = "import ::tex::*;\nint w(uniform texture_2d t) { return tex::width(t, int2(0, 1)) + tex::height(t); }\n";
    assert_eq!(check(&format!("mdl 1.4;\n{call}")), vec![]);
    assert_eq!(
        codes(&check(&format!("mdl 1.3;\n{call}"))),
        vec!["no-matching-overload"]
    );
}

#[test]
fn a_declared_function_is_defined_in_the_module_section_12() {
    assert_eq!(
        check(
            "mdl 1.4;\nfloat f(float x);\nfloat g(float x);\nfloat g(float x) { return x; }\nfloat h() { return f(1.0) + g(2.0); }\n"
        ),
        vec![("missing-definition", "f".to_string())]
    );
    // An unknown parameter type is one error, not two.
    assert_eq!(
        codes(&check("mdl 1.4;\nfloat f(missing_type x);\n")),
        vec!["unknown-name"]
    );
}

#[test]
fn wavelength_constants_are_the_renderers_sections_6_11_and_19_1() {
    // `state::WAVELENGTH_BASE_MAX` and the `limits` wavelength range are
    // "provided by the renderer implementation": code written for a
    // renderer with three base wavelengths is valid MDL, so the checker
    // must not assume any one count.
    let text = "mdl 1.4;\nimport ::state::*;\nimport ::limits::*;\n\
        float first_two() {\n\
          float[3] three = state::wavelength_base();\n\
          float[limits::WAVELENGTH_MAX > 700.0 ? 2 : 1] sized;\n\
          return three[0] + three[1] + sized[0];\n}\n";
    assert_eq!(check(text), vec![]);
}
