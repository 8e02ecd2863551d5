//! Uniform and varying values (MDL 1.4 sections 6.3, 8, 12.2 and 13.9):
//! the spec's examples with their stated outcomes, each rule's error, and
//! the cases that must stay free of errors because the property is not
//! known (auto-typed parameters take it from each call).

mod common;

use common::check;

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;

fn module(body: &str) -> String {
    format!("mdl 1.4;\nimport ::state::*;\nimport ::df::*;\nimport ::math::*;\n{body}\n")
}

#[test]
fn the_examples_of_section_6_3() {
    // "uniform float x = 0.0; varying float y = x;" is fine.
    assert_eq!(
        check(&module(
            "float f() {\n  uniform float x = 0.0;\n  varying float y = x;\n  return y;\n}"
        )),
        vec![]
    );
    // "uniform float3 y = x; // ! error, because varying x cannot be
    // assigned to uniform" -- x becomes varying by a later assignment.
    assert_eq!(
        check(&module(
            "float3 f() {\n  float3 x = 0.0;\n  uniform float3 y = x;\n  x = state::normal();\n  return y;\n}"
        )),
        vec![("varying-to-uniform", "x".to_string())]
    );
}

#[test]
fn the_became_varying_place_is_a_related_location_section_6_3() {
    let text = module(
        "float3 f() {\n  float3 x = 0.0;\n  uniform float3 y = x;\n  x = state::normal();\n  return y;\n}",
    );
    let mut host = AnalysisHost::new();
    let file = host.add_file(text.clone());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    let diagnostic = host
        .diagnostics(file)
        .iter()
        .find(|d| d.code == "varying-to-uniform")
        .unwrap();
    assert_eq!(diagnostic.related.len(), 1);
    assert_eq!(
        &text[diagnostic.related[0].range.clone()],
        "state::normal()"
    );
}

#[test]
fn the_examples_of_section_12_2() {
    assert_eq!(
        check(&module(
            "float3 uniform_function_example( float3 param) uniform;\n\
             float3 varying_function_example( float3 param) varying {\n    return param + state::normal();\n}\n\
             float3 uniform_function_example( float3 param) uniform { return param; }"
        )),
        vec![]
    );
    // `sin` is uniform: a uniform argument gives a uniform result, a
    // varying one a varying result.
    assert_eq!(
        check(&module(
            "float f() {\n  uniform float u = math::sin(1.0);\n  varying float v = math::sin(state::normal().x);\n  return u + v;\n}"
        )),
        vec![]
    );
    assert_eq!(
        check(&module(
            "float f() {\n  uniform float u = math::sin(state::normal().x);\n  return u;\n}"
        )),
        vec![(
            "varying-to-uniform",
            "math::sin(state::normal().x)".to_string()
        )]
    );
}

#[test]
fn an_auto_typed_return_follows_the_two_conditions_of_section_12_2() {
    // Condition 2: the body calls something varying.
    assert_eq!(
        check(&module(
            "float shade() { return state::normal().x; }\n\
             float f() { uniform float u = shade(); return u; }"
        )),
        vec![("varying-to-uniform", "shade()".to_string())]
    );
    // Condition 1: a varying argument for an auto-typed parameter.
    assert_eq!(
        check(&module(
            "float twice(float a) { return 2.0 * a; }\n\
             float f() {\n  uniform float u = twice(1.0);\n  uniform float w = twice(state::normal().x);\n  return u + w;\n}"
        )),
        vec![("varying-to-uniform", "twice(state::normal().x)".to_string())]
    );
    // A parameter declared varying makes the result varying whatever the
    // argument.
    assert_eq!(
        check(&module(
            "float pass(varying float a) { return a; }\n\
             float f() { uniform float u = pass(1.0); return u; }"
        )),
        vec![("varying-to-uniform", "pass(1.0)".to_string())]
    );
}

#[test]
fn a_varying_argument_for_a_uniform_parameter_is_an_error_section_12_2() {
    assert_eq!(
        check(&module(
            "float scale(uniform float s, float v) { return s * v; }\n\
             float f() { return scale(state::normal().x, 1.0) + scale(v: state::normal().y, s: 2.0); }"
        )),
        vec![("varying-argument", "state::normal().x".to_string())]
    );
    assert_eq!(
        check(&module(
            "float scale(uniform float s, float v) { return s * v; }\n\
             float f() { return scale(v: 1.0, s: state::normal().y); }"
        )),
        vec![("varying-argument", "state::normal().y".to_string())]
    );
    // A standard function's uniform parameter (tex::width takes a uniform
    // texture): a texture parameter of a material is fine.
    assert_eq!(
        check(
            "mdl 1.4;\nimport ::tex::*;\nint w(uniform texture_2d t) { return tex::width(t); }\n"
        ),
        vec![]
    );
}

#[test]
fn a_uniform_default_must_be_uniform_section_12_2() {
    assert_eq!(
        check(&module(
            "float f(uniform float s = state::normal().x) { return s; }"
        )),
        vec![("varying-to-uniform", "state::normal().x".to_string())]
    );
    assert_eq!(
        check(&module(
            "float f(float s = state::normal().x) { return s; }"
        )),
        vec![]
    );
}

#[test]
fn a_uniform_function_calls_nothing_varying_section_12_2() {
    assert_eq!(
        check(&module(
            "float3 f(float3 p) uniform { return p + state::normal(); }"
        )),
        vec![(
            "varying-call-in-uniform-function",
            "state::normal()".to_string()
        )]
    );
    assert_eq!(
        check(&module(
            "float g() varying { return 1.0; }\nfloat f() uniform { return g(); }"
        )),
        vec![("varying-call-in-uniform-function", "g()".to_string())]
    );
}

#[test]
fn a_uniform_return_type_needs_a_uniform_value_section_12_2() {
    assert_eq!(
        check(&module("uniform float f() { return state::normal().x; }")),
        vec![("varying-return", "state::normal().x".to_string())]
    );
    assert_eq!(
        check(&module("uniform float f(float x) { return x; }")),
        vec![]
    );
}

#[test]
fn auto_typed_parameters_take_the_property_of_the_call() {
    // Inside the body an auto-typed parameter may be either: nothing is
    // reported for it, so a function usable with uniform arguments is not
    // rejected.
    assert_eq!(
        check(&module(
            "float f(float a) {\n  uniform float u = a;\n  return u;\n}\n\
             material m(color tint = color(1.0)) = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint)));"
        )),
        vec![]
    );
}

#[test]
fn the_material_switch_of_section_13_9() {
    assert_eq!(
        check(&module(
            "material switch_material( uniform bool condition,\n                          material      m1,\n                          material      m2)\n= condition ? m1 : m2;"
        )),
        vec![]
    );
    assert_eq!(
        check(&module(
            "material switch_material(material m1, material m2)\n= state::normal().x > 0.0 ? m1 : m2;"
        )),
        vec![(
            "varying-material-condition",
            "state::normal().x > 0.0".to_string()
        )]
    );
    assert_eq!(
        check(&module(
            "material pick(material m) = material(surface: material_surface(scattering: m.surface.scattering));\n\
             material switched(color c) = material(surface: material_surface(\n  scattering: state::normal().x > 0.0 ? df::diffuse_reflection_bsdf(tint: c) : df::specular_bsdf()));"
        )),
        vec![(
            "varying-material-condition",
            "state::normal().x > 0.0".to_string()
        )]
    );
    // A color conditional may have a varying condition.
    assert_eq!(
        check(&module(
            "color c() { return state::normal().x > 0.0 ? color(1.0) : color(0.0); }"
        )),
        vec![]
    );
}

#[test]
fn a_struct_modifier_conflicts_with_a_field_modifier_section_8() {
    assert_eq!(
        check(&module(
            "struct sample { varying float v; uniform int n; float a; };\n\
             float f(uniform sample s, varying sample t) { return s.a + t.a; }"
        )),
        vec![
            ("struct-frequency-conflict", "uniform".to_string()),
            ("struct-frequency-conflict", "varying".to_string()),
        ]
    );
    assert_eq!(
        check(&module(
            "struct sample { uniform float v; float a; };\nfloat f(uniform sample s) { return s.a; }"
        )),
        vec![]
    );
}

#[test]
fn let_variables_and_loops_carry_the_property_sections_6_3_and_13_5() {
    assert_eq!(
        check(&module(
            "float f() {\n  float acc = 0.0;\n  for (int i = 0; i < 3; ++i) { uniform float u = acc; acc += state::normal().x; }\n  return acc;\n}"
        )),
        vec![("varying-to-uniform", "acc".to_string())]
    );
    assert_eq!(
        check(&module(
            "material pick(material a, material b) = let { bool c = state::normal().x > 0.0; } in c ? a : b;"
        )),
        vec![("varying-material-condition", "c".to_string())]
    );
}

#[test]
fn the_state_functions_are_uniform_or_varying_as_section_19_lists() {
    let host = AnalysisHost::new();
    let state = host
        .module_file("::state")
        .expect("the standard module state");
    let summary = host.module_summary(state);
    let frequency = |name: &str| {
        summary
            .functions
            .iter()
            .find(|f| f.name == name)
            .map(|f| f.frequency)
            .unwrap_or_else(|| panic!("state::{name}"))
    };
    for name in [
        "position",
        "normal",
        "geometry_normal",
        "motion",
        "texture_space_max",
        "texture_coordinate",
        "texture_tangent_u",
        "texture_tangent_v",
        "tangent_space",
        "geometry_tangent_u",
        "geometry_tangent_v",
        "direction",
        "animation_time",
    ] {
        assert_eq!(frequency(name), "varying", "state::{name}");
    }
    for name in [
        "object_id",
        "wavelength_base",
        "wavelength_min",
        "wavelength_max",
        "transform",
        "transform_point",
        "meters_per_scene_unit",
        "scene_units_per_meter",
    ] {
        assert_eq!(frequency(name), "uniform", "state::{name}");
    }
    // Section 20: every math function is uniform.
    let math = host.module_summary(host.module_file("::math").unwrap());
    assert!(math.functions.len() > 100);
    assert!(math.functions.iter().all(|f| f.frequency == "uniform"));
}
