//! Typing and overload resolution through the host, as fixtures
//! (`tests/common/fixture.rs`: the diagnostics, the `unused-` lints aside,
//! are exactly the marks); `check` gives the (code, text) findings where a
//! test asserts something other than the whole list. Each test names the
//! spec section whose rule it checks.

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;

mod common;

use common::fixture::check_fixture;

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
    check_fixture(
        "mdl 1.4;
using ::std import max;
int foo(float x) { return 1; }
int foo(double x) { return 2; }
int bar(int a, int b) { return 3; }
int bar(float a, double b) { return 4; }
int bar(double b, float c) { return 5; }
float max(int a, float b) { return 6.0; }
int overload_resolution_example() {
foo(1);
  foo(1.0f);
  foo(1.0d);
  bar(1, 1);
  bar(1.0f, 1.0f);
//^^^ error[ambiguous-call]
  max(1, 1);
  max(1, 1.0f);
  return 0;
}
",
    );
}

#[test]
fn the_named_argument_example_of_section_12_4() {
    // Only `foo()` is ambiguous.
    check_fixture(
        "mdl 1.4;
int foo(int a = 0, float b = 0) { return 1; }
int foo(float b = 0, float a = 0) { return 2; }
int overload_resolution_example() {
foo();
//@0 ^^^ error[ambiguous-call]
  foo(1);
  foo(1.0f);
  foo(a: 1);
  foo(1, b: 1.0f);
  foo(a: 1, b: 1.0f);
  return 0;
}
",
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
    check_fixture(
        "mdl 1.4;
float f(float x) { return x; }
float g() { return f(1.0, 2.0); }
//                 ^^^^^^^^^^^ error[too-many-arguments]
",
    );
    check_fixture(
        "mdl 1.4;
float f(float x) { return x; }
float g() { return f(); }
//                 ^^^ error[missing-argument]
",
    );
    check_fixture(
        "mdl 1.4;
float f(float x) { return x; }
float g() { return f(y: 1.0); }
//                   ^ error[unknown-parameter]
",
    );
    check_fixture(
        "mdl 1.4;
float f(float x, float y = 0.0) { return x; }
float g() { return f(x: 1.0, 2.0); }
//                           ^^^ error[positional-after-named]
",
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
    check_fixture(
        "mdl 1.4;
import ::math::*;
float f(float3 v) { return math::length(v) + math::max(1, 2.0); }
",
    );
    check_fixture(
        "mdl 1.4;
import ::math::*;
float f() { return math::sin(\"x\"); }
//                 ^^^^^^^^^ error[no-matching-overload]
",
    );
    // No implicit conversion from float to color (6.11.2).
    check_fixture(
        "mdl 1.4;
import ::df::*;
material b() = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: 0.5)));
//                                                                                              ^^^ error[argument-type-mismatch]
",
    );
}

#[test]
fn standard_modules_follow_the_callers_version_section_15_4() {
    // MDL 1.4 changed fresnel_layer's ior from color to float.
    check_fixture(
        "mdl 1.2;
import ::df::*;
material b() = material(surface: material_surface(scattering: df::fresnel_layer(ior: color(1.5), layer: df::specular_bsdf())));
",
    );
    check_fixture(
        "mdl 1.4;
import ::df::*;
material b() = material(surface: material_surface(scattering: df::fresnel_layer(ior: color(1.5), layer: df::specular_bsdf())));
//                                                                                   ^^^^^^^^^^ error[argument-type-mismatch]
",
    );
}

#[test]
fn what_mdl_1_4_added_is_not_seen_by_older_modules_section_26() {
    // Section 26 lists what 1.4 added: the debug module, fresnel_factor,
    // the color mixers and layerers, and four annotations.
    check_fixture(
        "mdl 1.4;
import ::debug::*;
import ::df::*;
import ::anno::*;
        material b() = material(surface: material_surface(scattering: df::fresnel_factor(color(1.5), color(0.1))));
        export float f(float x = 1.0 [[ anno::ui_order(1), anno::hidden() ]]) { debug::breakpoint(); return x; }
",
    );
    check_fixture(
        "mdl 1.3;
import ::debug::*;
import ::df::*;
import ::anno::*;
        material b() = material(surface: material_surface(scattering: df::fresnel_factor(color(1.5), color(0.1))));
//                                                                    ^^^^^^^^^^^^^^^^^^ error[not-in-version]
        export float f(float x = 1.0 [[ anno::ui_order(1), anno::hidden() ]]) { debug::breakpoint(); return x; }
//                                      ^^^^^^^^^^^^^^ warning[annotation-not-in-version]
//                                                                              ^^^^^^^^^^^^^^^^^ error[not-in-version]
",
    );
}

#[test]
fn return_values_convert_implicitly_section_11_3() {
    check_fixture(
        "mdl 1.4;
float f() { return 1.0d; }
//                 ^^^^ error[return-type-mismatch]
",
    );
    check_fixture(
        "mdl 1.4;
double f() { return 1; }
float g() { return 2; }
",
    );
    check_fixture(
        "mdl 1.4;
color f() { return 0.5; }
//                 ^^^ error[return-type-mismatch]
",
    );
    check_fixture(
        "mdl 1.4;
material m() = 1.0;
//             ^^^ error[return-type-mismatch]
",
    );
}

#[test]
fn initialization_is_construction_but_assignment_is_not_section_6_2() {
    // `float x = 1.0d;` is a legal explicit conversion; assigning is not.
    check_fixture(
        "mdl 1.4;
float f() { float x = 1.0d; return x; }
",
    );
    check_fixture(
        "mdl 1.4;
float f() { float x; x = 1.0d; return x; }
//                       ^^^^ error[assignment-type-mismatch]
",
    );
    check_fixture(
        "mdl 1.4;
int f() { int x = 1; x += 2; x = x % 3; return x; }
",
    );
    check_fixture(
        "mdl 1.4;
int f() { 1 = 2; return 0; }
//        ^ error[not-an-lvalue]
",
    );
}

#[test]
fn operators_follow_the_type_rules_section_6() {
    // The example of 6.8.4.
    check_fixture(
        "mdl 1.4;
float3 f(float3 x) { return x - 1; }
",
    );
    check_fixture(
        "mdl 1.4;
float f(float a) { return a % 2.0; }
//                          ^ error[no-matching-operator]
",
    );
    check_fixture(
        "mdl 1.4;
color f(color c) { return 0.5 / c; }
//                            ^ error[no-matching-operator]
",
    );
    check_fixture(
        "mdl 1.4;
color f(color c) { return c / 2 + c * 0.5; }
",
    );
    check_fixture(
        "mdl 1.4;
bool f(int a) { return a && true; }
//                       ^^ error[no-matching-operator]
",
    );
    // A 3-column, 2-row matrix times a float3 is a float2 (6.9.4).
    check_fixture(
        "mdl 1.4;
float2 f(float3x2 m, float3 v) { return m * v; }
float3 g(float3x2 m, float3 v) { return m * v; }
//                                      ^^^^^ error[return-type-mismatch]
",
    );
}

#[test]
fn members_of_vectors_structs_and_materials_sections_6_8_3_8_13() {
    check_fixture(
        "mdl 1.4;
float f(float2 v) { return v.x + v.y; }
",
    );
    check_fixture(
        "mdl 1.4;
float f(float2 v) { return v.z; }
//                           ^ error[unknown-member]
",
    );
    check_fixture(
        "mdl 1.4;
float f(color c) { return c.x; }
//                          ^ error[unknown-member]
",
    );
    check_fixture(
        "mdl 1.4;
struct pair { float a; color b = color(0.0); };
float f(pair p) { return p.a; }
color g(pair p) { return p.c; }
//                         ^ error[unknown-member]
material h(material m) = material(ior: m.surface.emission.intensity + m.ior);
",
    );
}

#[test]
fn subscripts_apply_to_arrays_vectors_and_matrices_section_7_4() {
    check_fixture(
        "mdl 1.4;
float f(float[<n>] a, float3 v, float3x3 m) { return a[0] + v[1] + m[2].x; }
",
    );
    check_fixture(
        "mdl 1.4;
float f(float a) { return a[0]; }
//                        ^^^^ error[not-indexable]
",
    );
    check_fixture(
        "mdl 1.4;
float f(float3 v) { return v[0.5]; }
//                           ^^^ error[index-not-int]
",
    );
}

#[test]
fn enum_values_convert_to_int_section_9() {
    check_fixture(
        "mdl 1.4;
enum detail { low, medium = 5, high };
int f(detail d = medium) { return d + 1; }
int g() { return f(high) + low; }
float h(int i) { return i; }
float k() { return h(high); }
",
    );
}

#[test]
fn arrays_pass_to_size_deferred_parameters_section_7_3() {
    check_fixture(
        "mdl 1.4;
float sum(float[<n>] values) { return values[0]; }
float f() { float[4] w(.2, .3, .5, 1.4); return sum(w) + sum(float[](1.0, 2.0)); }
float g() { return sum(1.0); }
//                     ^^^ error[argument-type-mismatch]
",
    );
}

#[test]
fn defaults_follow_required_parameters_section_12() {
    check_fixture(
        "mdl 1.4;
float function_example(float a, float b = 0.0, float c = b) { return a; }
",
    );
    check_fixture(
        "mdl 1.4;
float f(float a = 0.0, float b) { return a + b; }
//                           ^ error[default-before-required]
",
    );
}

#[test]
fn repeated_declarations_section_12() {
    // "It is not an error to have the same function declaration more than
    // once in an MDL file if only the first declaration uses default
    // initializers. The function definition must be unique."
    check_fixture(
        "mdl 1.4;
float f(float a = 1.0);
float f(float a);
float f(float a) { return a; }
",
    );
    check_fixture(
        "mdl 1.4;
float f(float a);
float f(float a = 1.0) { return a; }
//    ^ error[repeated-default]
",
    );
    check_fixture(
        "mdl 1.4;
float f(float a) { return a; }
float f(float a) { return 2.0 * a; }
//    ^ error[duplicate-definition]
",
    );
    // Overloads differ by more than the return type or parameter names (12.3).
    check_fixture(
        "mdl 1.4;
float f(float a) { return a; }
int f(float b) { return 1; }
//  ^ error[conflicting-return-type]
",
    );
}

#[test]
fn a_typedef_name_does_not_make_a_new_overload_section_10() {
    check_fixture(
        "mdl 1.4;
typedef float real;
float f(float a) { return a; }
float f(real a) { return a; }
//    ^ error[duplicate-definition]
",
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
    check_fixture(
        "mdl 1.4;
int fact(int n) { return n <= 1 ? 1 : n * fact(n - 1); }
//                                        ^^^^ error[recursion]
",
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
    check_fixture(
        "mdl 1.4;
int g(int n) { return n; }
int f(int n) { return g(g(n)); }
",
    );
}

#[test]
fn break_and_continue_need_a_loop_section_11_3() {
    check_fixture(
        "mdl 1.4;
int f() { break; return 0; }
//        ^^^^^^ error[break-outside-loop]
",
    );
    check_fixture(
        "mdl 1.4;
int f(int x) { switch (x) { case 0: continue; } return 0; }
//                                  ^^^^^^^^^ error[continue-outside-loop]
",
    );
    check_fixture(
        "mdl 1.4;
int f(int x) { while (x > 0) { switch (x) { case 1: break; default: continue; } x--; } return x; }
",
    );
}

#[test]
fn switches_select_on_int_with_constant_labels_section_11_2() {
    check_fixture(
        "mdl 1.4;
enum mode { a, b };
const int K = 3;
int f(mode m, int y) {
  switch (m) { case a: return 1; case b: return 2; }
  switch (y) { case K: return 3; case K + 1: return 4; case -1: return 5; }
  return 0;
}
",
    );
    check_fixture(
        "mdl 1.4;
int f(float x) { switch (x) { case 0: break; } return 0; }
//                      ^^^ error[switch-not-int]
",
    );
    check_fixture(
        "mdl 1.4;
int f(int x, int y) { switch (x) { case y: break; } return 0; }
//                                      ^ error[non-constant-case-label]
",
    );
}

#[test]
fn built_in_constructors_sections_6_7_1_6_8_1_6_11_1() {
    check_fixture(
        "mdl 1.4;
float f() {
  bool b1 = true;
  int i0 = 0, i4 = 4;
  float s2 = 2.0, s3 = 3.0;
  float4 v4(b1, s2, s3, i4);
  float3 v3(i0, b1, s2);
  bool3 vb3(v3);
  float3 n = float3(x: 1.0, y: 2.0, z: 3.0);
  color c = color(float3(0.5)) + color(1.0, 0.5, 0.2) + color(0.3);
  float3 back = float3(c);
  int i = int(2.5d);
  return v4.x + vb3.x + n.y + back.z + i;
}
",
    );
    check_fixture(
        "mdl 1.4;
float3 f() { return float3(1.0, 2.0); }
//                  ^^^^^^ error[no-matching-overload]
",
    );
    // Only float3 converts from color.
    check_fixture(
        "mdl 1.4;
float2 f(color c) { return float2(c); }
//                         ^^^^^^ error[no-matching-overload]
",
    );
    check_fixture(
        "mdl 1.4;
color f() { return color(1.0, 2.0); }
//                 ^^^^^ error[no-matching-overload]
",
    );
}

#[test]
fn struct_constructors_section_8_1() {
    check_fixture(
        "mdl 1.4;
struct polygon { int sides; color fill_color = color(1,1,1); color edge_color = color(0,0,0); };
polygon f() {
  polygon triangle(3, color(1, 0, 0), color(0.5, 0.5, 0.5));
  polygon nogon;
  polygon copy(triangle);
  return polygon(sides: 4, edge_color: color(1.0));
}
",
    );
    let found = check(
        "mdl 1.4;\nstruct polygon { int sides; color fill_color = color(1); };\npolygon f() { return polygon(sides: 4, fill: color(0.0)); }\n",
    );
    assert_eq!(found, vec![("no-matching-overload", "polygon".to_string())]);
}

#[test]
fn material_constructors_take_their_fields_by_name_section_13() {
    check_fixture(
        "mdl 1.4;
import ::df::*;
material m(color tint = color(0.5)) = material(
  thin_walled: false,
  surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint), emission: material_emission(intensity: color(0.0))),
  volume: material_volume(absorption_coefficient: color(0.1)),
  geometry: material_geometry(cutout_opacity: 1.0)
);
",
    );
    check_fixture(
        "mdl 1.4;
material m() = material(surfaces: material_surface());
//             ^^^^^^^^ error[no-matching-overload]
",
    );
    // Ior is a color, and a float does not convert to color (6.11.2).
    check_fixture(
        "mdl 1.4;
material m() = material(ior: 1.5);
//             ^^^^^^^^ error[no-matching-overload]
",
    );
}

#[test]
fn constants_are_initialized_with_constant_expressions_sections_6_5_and_6_6() {
    check_fixture(
        "mdl 1.4;
import ::math::*;
const float example_constant = 2 * 3.14159;
enum e { a = 1, b = a + 1 };
const int k = b * 3 - (1 << 2);
const float s = math::sin(0.5) + float(k);
const float3 v = float3(1.0, 2.0, 3.0);
const color c = color(v);
",
    );
    // User functions are not constant.
    check_fixture(
        "mdl 1.4;
float f() { return 1.0; }
const float k = f();
//              ^ error[non-constant-initializer]
",
    );
    check_fixture(
        "mdl 1.4;
float f(float x) { const float k = x * 2.0; return k; }
//                                 ^ error[non-constant-initializer]
",
    );
    check_fixture(
        "mdl 1.4;
float f() { return 1.0; }
enum e { a = 1, b = int(f()) };
//                      ^ error[non-constant-initializer]
",
    );
}

#[test]
fn division_by_zero_in_a_constant_is_an_error_section_6_5() {
    check_fixture(
        "mdl 1.4;
const int k = 1 / 0;
//                ^ error[division-by-zero]
",
    );
    check_fixture(
        "mdl 1.4;
const int z = 2 - 2;
const int k = 7 % z;
//                ^ error[division-by-zero]
",
    );
    check_fixture(
        "mdl 1.4;
const int k = 1 / 2;
",
    );
}

#[test]
fn array_sizes_are_constant_and_not_negative_section_7() {
    check_fixture(
        "mdl 1.4;
const int N = 4;
enum e { two = 2 };
float f(float[<n>] a) {
  float[N * 2] b;
  float[two] c;
  float[n] d;
  return a[0] + b[0] + c[0] + d[0];
}
",
    );
    check_fixture(
        "mdl 1.4;
float f(int n) { float[n] b; return b[0]; }
//                     ^ error[non-constant-array-size]
",
    );
    check_fixture(
        "mdl 1.4;
const int N = 2;
typedef float[N - 3] bad;
//            ^^^^^ error[negative-array-size]
",
    );
}

#[test]
fn case_labels_are_constant_and_distinct_section_11_2() {
    check_fixture(
        "mdl 1.4;
enum e { a, b = 3, c };
int f(int x) { switch (x) { case a: return 1; case 0: return 2; case c: return 3; case 4: return 4; } return 0; }
//                                                 ^ error[duplicate-case-label]
//                                                                                     ^ error[duplicate-case-label]
",
    );
    check_fixture(
        "mdl 1.4;
int g() { return 1; }
int f(int x) { switch (x) { case g(): break; } return 0; }
//                               ^ error[non-constant-case-label]
",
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
    check_fixture(
        "mdl 1.4;
import ::tex::*;
float3x3 f() { return float3x3(1.0); }
float4x3 g(float3 c) { return float4x3(c, c, c, c); }
float3x2 h() { return float3x2(1.0, 0.0, 0.0, 1.0, 0.0, 0.0); }
double3x2 k(float3x2 m) { return double3x2(m); }
export material m(uniform texture_2d t = texture_2d(\"\", tex::gamma_srgb), uniform light_profile l = light_profile(\"\")) = material();
",
    );
    check_fixture(
        "mdl 1.4;
float3x2 f(float3 c) { return float3x2(c, c); }
//                            ^^^^^^^^ error[no-matching-overload]
",
    );
    check_fixture(
        "mdl 1.4;
export material m(uniform texture_2d t = texture_2d(1.0)) = material();
//                                       ^^^^^^^^^^ error[no-matching-overload]
",
    );
}

#[test]
fn annotations_resolve_like_functions_and_mismatches_are_warnings_section_14() {
    check_fixture(
        "mdl 1.4;
import ::anno::*;
annotation annotation_example(float f, string s = \"\");
material m(color p = color(0) [[ annotation_example(1.5, s: \"a string\"), anno::hard_range(0.0, 1.0), anno::display_name(\"P\") ]]) = material();
",
    );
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
    check_fixture(
        "mdl 1.4;
float inner_product(float[<n>] a, float[n] b) { return a[0] * b[0]; }
float f() { return inner_product(float[](1.0, 2.0), float[](3.0, 4.0)); }
float g() { return inner_product(float[](1.0, 2.0), float[](3.0)); }
//                                                  ^^^^^^^^^^^^ error[array-size-mismatch]
",
    );
}

#[test]
fn the_conditional_operator_section_6_4() {
    check_fixture(
        "mdl 1.4;
float f(bool b) { return b ? 1 : 0.5; }
",
    );
    check_fixture(
        "mdl 1.4;
float f(int i) { return i ? 1.0 : 0.5; }
//                      ^ error[condition-not-bool]
",
    );
    check_fixture(
        "mdl 1.4;
color f(bool b) { return b ? color(1.0) : 0.5; }
//                       ^^^^^^^^^^^^^^^^^^^^ error[conditional-type-mismatch]
",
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
    check_fixture(
        "mdl 1.4;
int f(float[<n>] a) { n = 2; return n; }
//                    ^ error[not-an-lvalue]
",
    );
    check_fixture(
        "mdl 1.4;
int f() { const int k = 1; k = 2; return k; }
//                         ^ error[not-an-lvalue]
",
    );
}

#[test]
fn the_array_constructor_examples_of_section_7_1_and_7_2() {
    check_fixture(
        "mdl 1.4;
float sum_array(float[<n>] a) { return a[0]; }
float array_examples(float[<count>] values) {
int[4] channels(0, 1, 2, 3);
  int[4] channels2 = int[](0, 1, 2, 3);
float[3] weights = float[3]();
  float[3] weights2;
  float[3] copy = float[3](weights);
float sum = sum_array(float[count]());
return sum + sum_array(float[count](values)) + channels[0] + channels2[0] + weights2[0] + copy[0];
}
",
    );
}

#[test]
fn array_constructors_take_positional_values_of_the_element_type_section_7_1() {
    check_fixture(
        "mdl 1.4;
float f() { float[2] a = float[2](1.0, 2.0, 3.0); return a[0]; }
//                       ^^^^^^^^ error[array-constructor-arity]
",
    );
    check_fixture(
        "mdl 1.4;
float f() { float[2] a = float[2](x: 1.0, y: 2.0); return a[0]; }
//                                ^ error[named-array-constructor-argument]
",
    );
    check_fixture(
        "mdl 1.4;
float f() { float[] a = float[](1.0, \"two\"); return a[0]; }
//                                   ^^^^^ error[array-element-type-mismatch]
",
    );
    check_fixture(
        "mdl 1.4;
float f() { int[2] a(1, 2.5d); return a[0]; }
//                      ^^^^ error[array-element-type-mismatch]
",
    );
    check_fixture(
        "mdl 1.4;
float f(float[<n>] v) { float[n] a = float[n](1.0, 2.0); return a[0] + v[0]; }
//                                   ^^^^^^^^ error[array-constructor-arity]
",
    );
}

#[test]
fn only_functions_and_types_can_be_called_section_12() {
    check_fixture(
        "mdl 1.4;
const int K = 1;
float f(float x) {
  float y = x(1.0);
//          ^ error[not-callable]
  return y + K(2);
//           ^ error[not-callable]
}
",
    );
    // A local struct type is called to construct a value.
    check_fixture(
        "mdl 1.4;
float f() {
  struct pair { float a; };
  pair p = pair(1.0);
  return p.a;
}
",
    );
}

#[test]
fn functions_and_types_are_not_values_section_6() {
    check_fixture(
        "mdl 1.4;
struct p { float a; };
float g() { return 1.0; }
float f() {
  float z = g;
//          ^ error[not-a-value]
  float w = p;
//          ^ error[not-a-value]
  return z + w + g();
}
",
    );
}

#[test]
fn case_labels_are_integral_constants_section_11_2() {
    check_fixture(
        "mdl 1.4;
enum e { a, b };
int f(int k, e m) {
  switch (k) { case 1.5: return 1; case a: return 2; }
//                  ^^^ error[case-label-type]
  switch (m) { case b: return 3; case 0: return 4; case \"c\": return 5; }
//                                                      ^^^ error[case-label-type]
  return 0;
}
",
    );
}

#[test]
fn the_function_variant_examples_of_section_12_6() {
    // "it is legal for the call in a function variant to not provide
    // arguments for parameters that have no initializers".
    check_fixture(
        "mdl 1.4;
float example_function(float a, color b = color(0), bool c = false) { return c ? a : 0.0; }
float example_variant(*) = example_function(c: true);
float shared(*) = let { bool t = true; } in example_function(c: t);
float twice(*) = example_variant(b: color(1.0));
float f() { return example_function(1.0) + example_variant(a: 2.0) + twice(3.0) + shared(4.0); }
",
    );
}

#[test]
fn function_variants_are_calls_with_the_callee_return_type_section_12_6() {
    check_fixture(
        "mdl 1.4;
float g(float a = 1.0) { return a; }
float v(*) = g() + 1.0;
//           ^^^^^^^^^ error[variant-not-call]
",
    );
    check_fixture(
        "mdl 1.4;
float g(float a = 1.0) { return a; }
int v(*) = g(a: 2.0);
//         ^^^^^^^^^ error[variant-return-type]
",
    );
    check_fixture(
        "mdl 1.4;
float g(float a = 1.0) { return a; }
float[2] h(float[2] x = float[2]()) { return x; }
float[<n>] v(*) = h();
//    ^^^ error[variant-deferred-return]
",
    );
    // Outside a variant, a parameter without default still needs an argument.
    check_fixture(
        "mdl 1.4;
float g(float a) { return a; }
float f() { return g(); }
//                 ^^^ error[missing-argument]
",
    );
}

#[test]
fn the_array_declaration_examples_of_section_7() {
    check_fixture(
        "mdl 1.4;
float sum_array(float[<count>] values) { return values[0]; }
float inner_product(float[<n>] a, float[n] b) { return a[0] * b[0]; }
float f() {
  int[4] channels;
  float[3] weights;
  bool[7] layer_active;
return sum_array(weights) + inner_product(weights, weights) + channels[0] + (layer_active[0] ? 1.0 : 0.0);
}
",
    );
    // "Two size-immediate arrays have the same type only if both the type
    // of array element and their sizes are the same."
    check_fixture(
        "mdl 1.4;
float f() {
  float[3] a;
  float[4] b = a;
//             ^ error[initializer-type-mismatch]
  return b[0];
}
",
    );
}

#[test]
fn the_structure_examples_of_section_8() {
    check_fixture(
        "mdl 1.4;
struct color_pair {
  color dark = color(0.2, 0.2, 0.2);
  color bright = color(1.0, 0.2, 0.1);
};
struct polygon {
  int sides;
  color fill_color = color(1,1,1);
  color edge_color = color(0,0,0);
};
color f() {
  color_pair checkerboard;
polygon triangle( 3, color(1, 0, 0), color(0.5, 0.5, 0.5));
  polygon nogon;
polygon copy = polygon(triangle);
  polygon named = polygon(sides: 4, edge_color: color(1));
checkerboard.dark    = color(0.2, 0.2, 0.2);
  checkerboard.bright = color(1.0, 0.2, 0.1);
color tile_color = checkerboard.dark;
return tile_color + nogon.fill_color + copy.edge_color + named.fill_color;
}
",
    );
    // The field constructor's parameters are the fields, and `sides` has
    // no default; the default and copy constructors do not take
    // `fill_color` either.
    check_fixture(
        "mdl 1.4;
struct polygon { int sides; color fill_color = color(1); };
polygon p() { return polygon(fill_color: color(0)); }
//                   ^^^^^^^ error[no-matching-overload]
",
    );
}

#[test]
fn the_enumeration_examples_of_section_9() {
    check_fixture(
        "mdl 1.4;
enum detail { low, medium, high };
enum bool_states {
  on    = 1,
  yes   = 1,
  off   = 0,
  no    = 0
};
enum foo {
  a = 2,
  b = 1,
  c    // c will implicitly be assigned the value 2
};
int f(detail d = detail()) {
  int x = high + on + c;
  detail e = medium;
  return x + d + e;
}
",
    );
    // An int does not convert to an enum implicitly.
    check_fixture(
        "mdl 1.4;
enum detail { low, medium, high };
detail f() { return 1; }
//                  ^ error[return-type-mismatch]
",
    );
}

#[test]
fn the_size_deferred_parameter_examples_of_section_12_5() {
    // The examples, with the accumulator the first one leaves undeclared
    // and `local_variable_example`'s elided rest.
    check_fixture(
        "mdl 1.4;
float sum_array( float[<count>] values) {
  float result = 0.0;
  for (int i = 0; i < count; ++i)
    result += values[i];
  return result;
}
float inner_product( float[<n>] a, float[<m>] b) {
  if (n != m)
    return 0.0;
  float result = 0.0;
  for (int i = 0; i < n; ++i)
    result += a[i] * b[i];
  return result;
}
float inner_product( float[<n>] a, float[n] b) {
  float result = 0.0;
  for (int i = 0; i < n; ++i)
    result += a[i] * b[i];
  return result;
}
float inner_product( float[2] a, float[2] b) {
  return a[0]*b[0] + a[1]*b[1];
}
int[n] id( int[<n>] a) {
  return a;
}
int local_variable_example( int[<n>] a) {
  int[n] b = a;
  float[n] c;
  return b[0] + int(c[0]);
}
float[n] scale( int[<n>] a, float s) {
  float[n] result;
  for (int i = 0; i < n; ++i)
    result[i] = s * a[i];
  return result;
}
float magic_sum( float[<n>] a) {
  float[3] b( 0, 1, 2);
  return sum_array(a) + sum_array(b);
}
float initializer_example( float[<n>] a = float[] (1.0)) {
  return sum_array(a);
}
float use() {
  float[4] weights( .2, .3, .5, 1.4 );
  float total_weight = sum_array(weights);
float result = initializer_example( float[] (3.0, 4.0, 5.0));
return total_weight + result + inner_product(weights, weights) + inner_product(float[2](1.0, 2.0), float[2](3.0, 4.0)) + scale(id(int[](1, 2)), 2.0)[0];
}
",
    );
    // The size identifier of a return type must come from a parameter.
    check_fixture(
        "mdl 1.4;
int[k] id(int[<n>] a) { return a; }
//  ^ error[unknown-name]
",
    );
}

#[test]
fn size_deferred_arrays_do_not_convert_to_size_immediate_ones_section_12_5() {
    check_fixture(
        "mdl 1.4;
float two(float[2] a) { return a[0]; }
float f(float[<n>] v) { return two(v); }
//                                 ^ error[argument-type-mismatch]
",
    );
}

#[test]
fn the_function_examples_of_sections_12_1_to_12_3() {
    check_fixture(
        "mdl 1.4;
import ::state::*;
float function_example( float a, float b = 0.0, float c = b );
float function_example( float a, float b, float c) { return a + b + c; }
float3 uniform_function_example( float3 param) uniform;
float3 uniform_function_example( float3 param) uniform { return param; }
float3 varying_function_example( float3 param) varying {
  return param + state::normal();
}
double use() {
  double d = function_example( 5.0);
  double e = function_example( 5.0, 0.0, 0.0);
double d1 = function_example( a: 5.0);
  double d2 = function_example( b: 0.0, a: 5.0);
  double d3 = function_example( c: 0.0, a: 5.0);
return d + e + d1 + d2 + d3;
}
",
    );
    // A default may only name parameters declared before it.
    check_fixture(
        "mdl 1.4;
float g(float a = b, float b = 0.0) { return a + b; }
//                ^ error[unknown-name]
",
    );
}

#[test]
fn the_control_flow_examples_of_section_11() {
    check_fixture(
        "mdl 1.4;
int f(int x, int n) {
for (int i=0; i<10; i++) {
    // ...
}
while (x<n) {           // a while loop
    if (x==0) break;
    x++;
}
do {                   // a do loop
    x++;
} while (x<n);
if (x<n) {
    x = 1;
} else {
    x = 2;
}
switch (x) {
    case 0:
        break;
    case 1:
        break;
    case 2:
        break;
    default:
        break;
}
typedef int number;
  struct local_pair { number a; number b; };
  enum local_mode { one, two };
  const int K = 2;
local_pair p(K, two);
  return p.a + p.b;
}
",
    );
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
    check_fixture(
        "mdl 1.4;
float4x3 m() { return float4x3(float2(1.0), float2(1.0), float2(1.0), float2(1.0)); }
//                    ^^^^^^^^ error[no-matching-overload]
",
    );
}

#[test]
fn the_uv_tile_parameters_are_new_in_mdl_1_4_section_26() {
    check_fixture(
        "mdl 1.4;
import ::tex::*;
int w(uniform texture_2d t) { return tex::width(t, int2(0, 1)) + tex::height(t); }
",
    );
    check_fixture(
        "mdl 1.3;
import ::tex::*;
int w(uniform texture_2d t) { return tex::width(t, int2(0, 1)) + tex::height(t); }
//                                   ^^^^^^^^^^ error[no-matching-overload]
",
    );
}

#[test]
fn a_declared_function_is_defined_in_the_module_section_12() {
    check_fixture(
        "mdl 1.4;
float f(float x);
//    ^ error[missing-definition]
float g(float x);
float g(float x) { return x; }
float h() { return f(1.0) + g(2.0); }
",
    );
    // An unknown parameter type is one error, not two.
    check_fixture(
        "mdl 1.4;
float f(missing_type x);
//      ^^^^^^^^^^^^ error[unknown-name]
",
    );
}

#[test]
fn wavelength_constants_are_the_renderers_sections_6_11_and_19_1() {
    // `state::WAVELENGTH_BASE_MAX` and the `limits` wavelength range are
    // "provided by the renderer implementation": code written for a
    // renderer with three base wavelengths is valid MDL, so the checker
    // must not assume any one count.
    check_fixture(
        "mdl 1.4;
import ::state::*;
import ::limits::*;
float first_two() {
float[3] three = state::wavelength_base();
float[limits::WAVELENGTH_MAX > 700.0 ? 2 : 1] sized;
return three[0] + three[1] + sized[0];
}
",
    );
}
