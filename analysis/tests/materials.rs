//! The material rules of MDL 1.4 section 13: the spec's examples of 13.4 to
//! 13.9 check clean, and each restriction is reported once (as fixtures,
//! `tests/common/fixture.rs`, except the spec's literal text, which is
//! checked as written and reordered).

mod common;

use common::check;
use common::fixture::check_fixture;

fn module(body: &str) -> String {
    format!("mdl 1.4;\nimport ::df::*;\nimport ::state::*;\n{body}\n")
}

/// Checks the fixture of a module of `body`'s lines, and their marks,
/// after the version and the imports of [`module`].
#[track_caller]
fn check_module(body: &str) {
    check_fixture(&module(body));
}

#[test]
fn the_examples_of_sections_13_4_to_13_8() {
    // The examples of 13.7 and 13.8 call `fresnel_layer` and
    // `specular_bsdf` unqualified, as after `using ::df import *;`. They
    // also declare `float ior = 1.5` before `material base`, which the rule
    // of section 12 (defaults after the parameters without) forbids; the
    // literal text gets exactly that error, and with the order swapped the
    // examples are clean.
    let literal = format!(
        "using ::df import *;\n{}",
        module(
            "material green_material_instance()\n\
         = material(\n    surface : material_surface(\n        scattering : df::diffuse_reflection_bsdf(\n            tint : color( 0.5, 1.0, 0.5)\n        )\n    )\n);\n\
         material diffuse_material( color tint = color( 1.0))\n\
         = material(\n  surface : material_surface(\n    scattering : df::diffuse_reflection_bsdf(\n      tint : tint\n    )\n  )\n);\n\
         material green_material( )\n= diffuse_material( color( 0.5, 1.0, 0.5));\n\
         material green_variant( * )\n    = diffuse_material( color( 0.5, 1.0, 0.5 ) );\n\
         material light_green_material( * )\n    = green_variant( color( 0.7, 1.0, 0.7 ) );\n\
         material thin_walled_material( material base)\n    = material(\n        thin_walled : true,\n        surface      : base.surface,\n        volume       : base.volume,\n        geometry     : base.geometry\n    );\n\
         material add_clear_coat( float    ior = 1.5,\n                        material base )\n    = material(\n        volume   : base.volume,\n        geometry : base.geometry,\n        surface  : material_surface(\n            emission : base.surface.emission,\n            scattering : fresnel_layer(\n                layer : specular_bsdf(),\n                base  : base.surface.scattering,\n                ior   : ior\n            )\n        )\n    );\n\
         material add_clear_coat_let( float   ior = 1.5,\n                        material base)\n= let {\n    bsdf coat = specular_bsdf();\n    bsdf coated_scattering = fresnel_layer(\n        layer : coat,\n        base  : base.surface.scattering,\n        ior   : ior\n    );\n    material_surface coated_surface(\n        emission : base.surface.emission,\n        scattering : coated_scattering\n    );\n} in\nmaterial(\n    volume : base.volume,\n    geometry : base.geometry,\n    surface  : coated_surface\n);",
        )
    );
    let literal = literal.replacen(
        "using ::df import *;\nmdl 1.4;\n",
        "mdl 1.4;\nusing ::df import *;\n",
        1,
    );
    assert_eq!(
        check(&literal),
        vec![
            ("default-before-required", "base".to_string()),
            ("default-before-required", "base".to_string())
        ]
    );
    let reordered = literal
        .replace(
            "float    ior = 1.5,\n                        material base )",
            "material base,\n                        float    ior = 1.5 )",
        )
        .replace(
            "float   ior = 1.5,\n                        material base)",
            "material base,\n                        float   ior = 1.5)",
        );
    assert_eq!(check(&reordered), vec![]);
}

#[test]
fn functions_cannot_use_the_material_types_section_13() {
    check_module(
        "bsdf make() { return df::diffuse_reflection_bsdf(); }
//@0 ^^^^ error[material-type-in-function]
",
    );
    check_module(
        "float f(material m) { return 1.0; }
//      ^^^^^^^^ error[material-type-in-function]
",
    );
    check_module(
        "float f() {
  material_surface s = material_surface();
//^^^^^^^^^^^^^^^^ error[material-type-in-function]
  return 1.0;
}
",
    );
    // Structs and arrays that hold them are restricted alike (13.1).
    check_module(
        "struct layered { bsdf top; float weight; };
float f(layered l) { return l.weight; }
//      ^^^^^^^ error[material-type-in-function]
",
    );
    check_module(
        "float f(edf[2] e) { return 1.0; }
//      ^^^^^^ error[material-type-in-function]
",
    );
    // A distribution function called in a function body: one error for
    // the outermost value.
    check_module(
        "float f() {
  df::weighted_layer(weight: 0.5, layer: df::specular_bsdf());
//^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^^ error[material-type-in-function]
  return 1.0;
}
",
    );
}

#[test]
fn material_parameters_may_be_materials_but_not_their_parts_section_13_5() {
    check_module(
        "material m(bsdf scattering) = material(surface: material_surface(scattering: scattering));
//         ^^^^ error[material-parameter-type]
",
    );
    check_module(
        "material m(material_geometry g) = material(geometry: g);
//         ^^^^^^^^^^^^^^^^^ error[material-parameter-type]
",
    );
    check_module(
        "material m(material base, float w = 1.0) = base;
",
    );
}

#[test]
fn a_material_definition_is_an_expression_section_13_5() {
    check_module(
        "material m() { return material(); }
//           ^^^^^^^^^^^^^^^^^^^^^^ error[material-body]
",
    );
}

#[test]
fn let_variables_are_read_only_section_13_8() {
    check_module(
        "material m(float w = 0.5) = let {
  float a = w;
  float b = (a = 2.0);
//           ^ error[let-variable-assignment]
} in material();
",
    );
}

#[test]
fn functions_have_statement_bodies_in_mdl_1_4_sections_12_and_13_5() {
    check_module(
        "float sq(float x) = x * x;
//                  ^^^^^ error[newer-syntax]
",
    );
    // Variants and materials keep `=`.
    check_module(
        "float g(float a = 1.0) { return a; }
float v(*) = g(a: 2.0);
material m() = material();
",
    );
}

#[test]
fn let_expressions_belong_to_materials_and_variants_sections_12_7_and_13_8() {
    check_module(
        "float f() { return let float a = 1.0; in a; }
//                 ^^^ error[let-outside-material]
",
    );
    check_module(
        "float g(float a = 1.0) { return a; }
float v(*) = let { float t = 2.0; } in g(a: t);
",
    );
}

#[test]
fn a_function_variant_s_let_variables_have_parameter_types_section_12_7() {
    check_module(
        "float g(float a = 1.0) { return a; }
float v(*) = let { bsdf b = df::specular_bsdf(); } in g(a: 2.0);
//                 ^^^^ error[material-type-in-function]
",
    );
    // A material variant's let may hold any type (13.8).
    check_module(
        "material base(color tint = color(1.0)) = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint)));\n\
             material v(*) = let { color c = color(0.5); } in base(tint: c);",
    );
}
