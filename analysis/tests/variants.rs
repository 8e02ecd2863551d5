//! Function and material variants (MDL 1.4 sections 12.6, 12.7, 13.6):
//! their signatures, calls of them, and their rules, as fixtures
//! (`tests/common/fixture.rs`).

mod common;

use common::fixture::check_fixture;
use common::{check, check_files};

const EXAMPLE: &str = "mdl 1.4;
float example_function( float a, color b = color(0), bool c = false) { return c ? a : 0.0; }
float example_variant(*) = example_function( c: true);
";

#[test]
fn the_example_of_section_12_6_and_calls_of_it() {
    check_fixture(EXAMPLE);
    // The variant has the signature `example_variant(float a, color b =
    // color(0), bool c = true)`: `a` is still required.
    check_fixture(&format!(
        "{EXAMPLE}float use() {{ return example_variant(1.0) + example_variant(a: 2.0, c: false); }}
float wrong() {{ return example_variant(); }}
//                     ^^^^^^^^^^^^^^^^^ error[missing-argument]
float wrong_type() {{ return example_variant(\"one\"); }}
//                                          ^^^^^ error[argument-type-mismatch]
"
    ));
}

#[test]
fn variants_of_variants_keep_the_parameters_section_13_6() {
    check_fixture(
        "mdl 1.4;
import ::df::*;
material diffuse_material( color tint = color( 1.0)) = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint)));
material green_material( * ) = diffuse_material( color( 0.5, 1.0, 0.5 ) );
material light_green_material( * ) = green_material( color( 0.7, 1.0, 0.7 ) );
material use() = light_green_material(tint: color(0.1));
material wrong() = light_green_material(shade: color(0.1));
//                                      ^^^^^ error[unknown-parameter]
",
    );
}

#[test]
fn a_variant_keeps_defaults_after_the_required_parameters_section_12_6() {
    check_fixture(
        "mdl 1.4;
float g(float a, float b, float c = 1.0) { return a + b + c; }
float v(*) = g(a: 2.0);
//             ^^^^^^ error[variant-default-order]
float w(*) = g(b: 2.0);
float x(*) = g(1.0, 2.0);
",
    );
}

#[test]
fn variants_are_not_overloaded_section_12_6() {
    check_fixture(
        "mdl 1.4;
float g(float a = 1.0) { return a; }
float v(*) = g(a: 2.0);
float v(*) = g(a: 3.0);
//    ^ error[redeclaration]
float v(int i) { return 1.0; }
//    ^ error[redeclaration]
",
    );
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
