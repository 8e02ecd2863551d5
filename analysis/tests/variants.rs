//! Function and material variants (MDL 1.4 sections 12.6, 12.7, 13.6):
//! their signatures, calls of them, and their rules.

mod common;

use common::{check, check_files};

const EXAMPLE: &str = "mdl 1.4;\n\
    float example_function( float a, color b = color(0), bool c = false) { return c ? a : 0.0; }\n\
    float example_variant(*) = example_function( c: true);\n";

#[test]
fn the_example_of_section_12_6_and_calls_of_it() {
    assert_eq!(check(EXAMPLE), vec![]);
    // The variant has the signature `example_variant(float a, color b =
    // color(0), bool c = true)`: `a` is still required.
    let calls = format!(
        "{EXAMPLE}float use() {{ return example_variant(1.0) + example_variant(a: 2.0, c: false); }}\n\
         float wrong() {{ return example_variant(); }}\n\
         float wrong_type() {{ return example_variant(\"one\"); }}\n"
    );
    assert_eq!(
        check(&calls),
        vec![
            ("missing-argument", "example_variant()".to_string()),
            ("argument-type-mismatch", "\"one\"".to_string()),
        ]
    );
}

#[test]
fn variants_of_variants_keep_the_parameters_section_13_6() {
    let text = "mdl 1.4;\nimport ::df::*;\n\
        material diffuse_material( color tint = color( 1.0)) = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint)));\n\
        material green_material( * ) = diffuse_material( color( 0.5, 1.0, 0.5 ) );\n\
        material light_green_material( * ) = green_material( color( 0.7, 1.0, 0.7 ) );\n\
        material use() = light_green_material(tint: color(0.1));\n\
        material wrong() = light_green_material(shade: color(0.1));\n";
    assert_eq!(
        check(text),
        vec![("unknown-parameter", "shade".to_string())]
    );
}

#[test]
fn a_variant_keeps_defaults_after_the_required_parameters_section_12_6() {
    let text = "mdl 1.4;\n\
        float g(float a, float b, float c = 1.0) { return a + b + c; }\n\
        float v(*) = g(a: 2.0);\n\
        float w(*) = g(b: 2.0);\n\
        float x(*) = g(1.0, 2.0);\n";
    assert_eq!(
        check(text),
        vec![("variant-default-order", "a: 2.0".to_string())]
    );
}

#[test]
fn variants_are_not_overloaded_section_12_6() {
    let text = "mdl 1.4;\n\
        float g(float a = 1.0) { return a; }\n\
        float v(*) = g(a: 2.0);\n\
        float v(*) = g(a: 3.0);\n\
        float v(int i) { return 1.0; }\n";
    let codes: Vec<&str> = check(text).iter().map(|(code, _)| *code).collect();
    assert_eq!(codes, ["redeclaration", "redeclaration"]);
}

#[test]
fn variants_that_call_themselves_neither_hang_nor_panic() {
    let _ = check("mdl 1.4;\nfloat v(*) = v();\n");
    let _ = check_files(&[
        (
            "/a.mdl",
            "mdl 1.4;\nimport ::b::*;\nexport float f(float x = 1.0) { return x; }\nexport float va(*) = b::vb();\n",
        ),
        (
            "/b.mdl",
            "mdl 1.4;\nimport ::a::*;\nexport float vb(*) = a::va();\n",
        ),
    ]);
}
