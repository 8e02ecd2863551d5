//! The MDL compiler (`preview/src/compile`): MDL modules compiled to the
//! material model, their inputs as constants, parameters or WGSL functions
//! of the shading state, and every compiled material's shader validated
//! by naga (`compile` validates it). Section numbers are MDL 1.4's.

use std::collections::BTreeMap;

use expect_test::expect;
use mdl_analysis::{AnalysisHost, Severity};
use mdl_preview::compile::{CompileMessage, Compiled, compile, exported_materials};
use mdl_preview::material::{Bsdf, Input, ParameterValue, Value};

/// Compiles `name` of the module `/m.mdl` holding `text`, on a search
/// root of its own beside the standard modules.
fn compile_module(
    text: &str,
    name: Option<&str>,
) -> (AnalysisHost, Result<Compiled, Vec<CompileMessage>>) {
    let mut host = AnalysisHost::new();
    let file = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/fixture".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    let compiled = compile(&host, file, name);
    (host, compiled)
}

fn compiled(text: &str, name: &str) -> Compiled {
    let (_, result) = compile_module(text, Some(name));
    match result {
        Ok(compiled) => compiled,
        Err(errors) => panic!("{name} does not compile: {errors:#?}"),
    }
}

fn function_body<'a>(compiled: &'a Compiled, input: &Input) -> &'a str {
    let Input::Function { function } = input else {
        panic!("{input:?} is not a function");
    };
    &compiled
        .material
        .function(function)
        .expect("a declared function")
        .body
}

#[test]
fn parameters_stay_parameters_of_the_buffer_with_their_annotations() {
    // Section 13 (materials), 18 (standard annotations).
    let compiled = compiled(
        "mdl 1.4;\nimport ::df::*;\nimport ::anno::*;\n\
         export material m(\n\
             color tint = color(0.8, 0.2, 0.1) [[ anno::display_name(\"Tint\"), anno::hard_range(color(0.0), color(1.0)), anno::in_group(\"Base\") ]],\n\
             float roughness = 0.5 [[ anno::soft_range(0.0, 1.0), anno::ui_order(2) ]],\n\
             bool coat = true\n\
         ) = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint, roughness: roughness)));\n",
        "m",
    );
    let Bsdf::DiffuseReflection { tint, roughness } = &compiled.material.surface.scattering else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    assert_eq!(
        tint,
        &Input::Parameter {
            parameter: "tint".into()
        }
    );
    assert_eq!(
        roughness,
        &Input::Parameter {
            parameter: "roughness".into()
        }
    );
    let parameters = &compiled.material.parameters;
    assert_eq!(parameters.len(), 3);
    assert_eq!(parameters[0].value, ParameterValue::Color([0.8, 0.2, 0.1]));
    assert_eq!(parameters[0].display_name.as_deref(), Some("Tint"));
    assert_eq!(parameters[0].range, Some([0.0, 1.0]));
    assert_eq!(parameters[0].group, vec!["Base".to_string()]);
    assert_eq!(parameters[1].soft_range, Some([0.0, 1.0]));
    assert_eq!(parameters[1].order, Some(2));
    assert_eq!(parameters[2].value, ParameterValue::Bool(true));
    assert!(compiled.warnings.is_empty(), "{:?}", compiled.warnings);
}

#[test]
fn expressions_of_parameters_become_functions_that_read_the_buffer() {
    // Section 10 (let), 6.7 (operators), 6.8 (?:).
    let compiled = compiled(
        "mdl 1.4;\nimport ::df::*;\n\
         export material m(color tint = color(0.5), float roughness = 0.3, bool coat = true)\n\
         = let {\n\
             bsdf base = df::diffuse_reflection_bsdf(tint: tint * 0.9);\n\
             float w = coat ? 1.0 : 0.0;\n\
         } in material(surface: material_surface(scattering: df::fresnel_layer(\n\
             ior: 1.5, weight: w,\n\
             layer: df::microfacet_ggx_smith_bsdf(roughness_u: roughness * roughness),\n\
             base: base)));\n",
        "m",
    );
    let Bsdf::FresnelLayer {
        ior,
        weight,
        layer,
        base,
        ..
    } = &compiled.material.surface.scattering
    else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    assert_eq!(ior, &Input::Constant(Value::Float(1.5)));
    expect!["return select(0.0, 1.0, (params[2].x != 0.0));"]
        .assert_eq(function_body(&compiled, weight));
    let Bsdf::DiffuseReflection { tint, .. } = base.as_ref() else {
        panic!("{base:?}")
    };
    expect!["return (params[0].xyz * 0.9);"].assert_eq(function_body(&compiled, tint));
    let Bsdf::MicrofacetGgxSmith {
        roughness_u, tint, ..
    } = layer.as_ref()
    else {
        panic!("{layer:?}")
    };
    expect!["return (params[1].x * params[1].x);"].assert_eq(function_body(&compiled, roughness_u));
    // The default tint of the BSDF (21.1.5).
    assert_eq!(tint, &Input::Constant(Value::Color([1.0; 3])));
}

#[test]
fn functions_with_known_arguments_run_when_the_material_compiles() {
    // Section 12 (functions): loops, if, switch, early return, arrays and
    // structs, folded to a constant.
    let compiled = compiled(
        "mdl 1.4;\nimport ::df::*;\nimport ::math::*;\n\
         struct pair { float b; float a = 1.0; };\n\
         float sum(int n) {\n\
             float[4] values(0.1, 0.2, 0.3, 0.4);\n\
             float total = 0.0;\n\
             for (int i = 0; i < n; ++i) { if (i == 3) break; total += values[i]; }\n\
             switch (n) { case 1: case 2: total *= 2.0; break; default: total += 0.0; }\n\
             pair p(b: total);\n\
             p.a = 0.5;\n\
             if (n < 0) return 0.0;\n\
             return p.a * p.b + math::max(0.0, -1.0);\n\
         }\n\
         export material m() = material(surface: material_surface(\n\
             scattering: df::diffuse_reflection_bsdf(tint: color(sum(3), sum(2), sum(1)))));\n",
        "m",
    );
    let Bsdf::DiffuseReflection {
        tint: Input::Constant(Value::Color(rgb)),
        ..
    } = &compiled.material.surface.scattering
    else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    let expected = [0.5 * 0.6, 0.5 * 0.6, 0.5 * 0.2];
    for (got, want) in rgb.iter().zip(expected) {
        assert!((got - want).abs() < 1e-6, "{rgb:?} against {expected:?}");
    }
}

#[test]
fn the_shading_state_becomes_wgsl_of_the_state() {
    // Section 19 (state), 20.2 (math).
    let compiled = compiled(
        "mdl 1.4;\nimport ::df::*;\nimport ::math::*;\nimport ::state::*;\n\
         float stripes(float scale) { return math::frac(state::texture_coordinate(0).x * scale) < 0.5 ? 1.0 : 0.2; }\n\
         export material m(float scale = 8.0) = material(surface: material_surface(\n\
             scattering: df::diffuse_reflection_bsdf(tint: color(stripes(scale)) * math::lerp(color(1.0), color(0.2, 0.4, 0.8), 0.5))),\n\
             geometry: material_geometry(normal: state::normal()));\n",
        "m",
    );
    let Bsdf::DiffuseReflection { tint, .. } = &compiled.material.surface.scattering else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    expect!["return (vec3<f32>(select(0.2, 1.0, (fract((state.texture_coordinate.x * params[0].x)) < 0.5))) * vec3<f32>(0.6, 0.7, 0.9));"]
    .assert_eq(function_body(&compiled, tint));
    // The state's own normal is the model's default.
    assert_eq!(compiled.material.geometry.normal, None);
}

#[test]
fn materials_that_instantiate_materials_are_inlined() {
    // Section 13.5 (material definitions as instances), 13.6.
    let compiled = compiled(
        "mdl 1.4;\nimport ::df::*;\n\
         export material base_material(color tint = color(1.0), float roughness = 0.0) = material(\n\
             surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint, roughness: roughness)));\n\
         export material coated(material base = base_material(tint: color(0.2)), float coat = 0.5) = material(\n\
             surface: material_surface(scattering: df::weighted_layer(weight: coat, layer: df::specular_bsdf(), base: base.surface.scattering)),\n\
             ior: base.ior);\n\
         export material red(color c = color(1.0, 0.0, 0.0)) = base_material(tint: c * 0.5);\n",
        "red",
    );
    let Bsdf::DiffuseReflection { tint, .. } = &compiled.material.surface.scattering else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    expect!["return (params[0].xyz * 0.5);"].assert_eq(function_body(&compiled, tint));
    let coated = self::compiled(
        "mdl 1.4;\nimport ::df::*;\n\
         export material base_material(color tint = color(1.0)) = material(\n\
             surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint)));\n\
         export material coated(material base = base_material(tint: color(0.2)), float coat = 0.5) = material(\n\
             surface: material_surface(scattering: df::weighted_layer(weight: coat, layer: df::specular_bsdf(), base: base.surface.scattering)));\n",
        "coated",
    );
    let Bsdf::WeightedLayer { weight, base, .. } = &coated.material.surface.scattering else {
        panic!("{:?}", coated.material.surface.scattering);
    };
    assert_eq!(
        weight,
        &Input::Parameter {
            parameter: "coat".into()
        }
    );
    assert_eq!(
        base.as_ref(),
        &Bsdf::DiffuseReflection {
            tint: Input::Constant(Value::Color([0.2; 3])),
            roughness: Input::Constant(Value::Float(0.0))
        }
    );
    // The material-typed parameter is not one of the buffer's.
    assert_eq!(coated.material.parameters.len(), 1);
}

#[test]
fn a_conditional_between_distribution_functions_selects_at_run_time() {
    // Section 13.9: a `?:` of BSDFs or materials on a uniform condition.
    // Both operands are compiled, under a normalized mix whose weights
    // are 1 and 0 as the parameter holds or not, so the window switches
    // it by rewriting the buffer.
    let compiled = compiled(
        "mdl 1.4;\nimport ::df::*;\n\
         export material m(uniform bool mirror = true) = material(surface: material_surface(\n\
             scattering: mirror ? df::specular_bsdf() : df::diffuse_reflection_bsdf(tint: color(0.5))));\n",
        "m",
    );
    assert!(compiled.warnings.is_empty(), "{:?}", compiled.warnings);
    let Bsdf::NormalizedMix { components } = &compiled.material.surface.scattering else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    assert_eq!(components.len(), 2);
    assert!(matches!(components[0].component, Bsdf::Specular { .. }));
    assert!(matches!(
        components[1].component,
        Bsdf::DiffuseReflection { .. }
    ));
    expect!["return select(0.0, 1.0, (params[0].x != 0.0));"]
        .assert_eq(function_body(&compiled, &components[0].weight));
    expect!["return select(1.0, 0.0, (params[0].x != 0.0));"]
        .assert_eq(function_body(&compiled, &components[1].weight));

    // Between materials the selection goes field by field: the surfaces
    // mix, the numbers are selected.
    let switched = self::compiled(
        "mdl 1.4;\nimport ::df::*;\n\
         export material glass() = material(ior: color(1.5), surface: material_surface(scattering: df::specular_bsdf(mode: df::scatter_reflect_transmit)));\n\
         export material matte() = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf()));\n\
         export material switch_material(uniform bool condition = false, material m1 = glass(), material m2 = matte()) = condition ? m1 : m2;\n",
        "switch_material",
    );
    assert!(switched.warnings.is_empty(), "{:?}", switched.warnings);
    assert!(
        matches!(
            &switched.material.surface.scattering,
            Bsdf::NormalizedMix { components } if components.len() == 2
        ),
        "{:?}",
        switched.material.surface.scattering
    );
    expect![
        "return select(vec3<f32>(1.0, 1.0, 1.0), vec3<f32>(1.5, 1.5, 1.5), (params[0].x != 0.0));"
    ]
    .assert_eq(function_body(&switched, &switched.material.ior));

    // What the shader cannot select between is taken at the defaults.
    let modes = self::compiled(
        "mdl 1.4;\nimport ::df::*;\n\
         export material m(uniform bool power = false) = material(surface: material_surface(\n\
             emission: material_emission(emission: df::diffuse_edf(), intensity: color(1.0),\n\
                 mode: power ? intensity_power : intensity_radiant_exitance)));\n",
        "m",
    );
    assert_eq!(modes.warnings.len(), 1, "{:?}", modes.warnings);
    assert!(
        modes.warnings[0]
            .message
            .contains("a `?:` between enum values is compiled at its condition's value"),
        "{}",
        modes.warnings[0].message
    );
}

#[test]
fn mixes_take_component_arrays_of_literal_size() {
    // Section 21.5.1.
    let compiled = compiled(
        "mdl 1.4;\nimport ::df::*;\n\
         export material m(float w = 0.3) = material(surface: material_surface(scattering: df::normalized_mix(\n\
             df::bsdf_component[2](df::bsdf_component(w, df::diffuse_reflection_bsdf()), df::bsdf_component(weight: 1.0 - w, component: df::specular_bsdf(mode: df::scatter_reflect_transmit))))));\n",
        "m",
    );
    let Bsdf::NormalizedMix { components } = &compiled.material.surface.scattering else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    assert_eq!(components.len(), 2);
    assert_eq!(
        components[0].weight,
        Input::Parameter {
            parameter: "w".into()
        }
    );
    assert_eq!(
        components[1].component,
        Bsdf::Specular {
            tint: Input::Constant(Value::Color([1.0; 3])),
            mode: mdl_preview::material::ScatterMode::ScatterReflectTransmit
        }
    );
}

#[test]
fn enable_if_conditions_are_evaluated_again_as_values_change() {
    // Section 18: each parameter keeps its condition, lowered by the
    // analysis; the panel's values decide it again, a resource's validity
    // and the module's constants are bound in, not-a-value enables.
    let text = "mdl 1.4;\nimport ::df::*;\nimport ::anno::*;\nimport ::tex::*;\n\
        const float LIMIT = 0.5;\n\
        export material m(\n\
            bool use_coat = false,\n\
            float coat = 0.5 [[ anno::enable_if(\"use_coat && coat_ior > LIMIT\") ]],\n\
            float coat_ior = 1.5,\n\
            uniform texture_2d map = texture_2d(),\n\
            float map_scale = 1.0 [[ anno::enable_if(\"tex::texture_isvalid(map)\") ]],\n\
            float3 offset = float3(1.0),\n\
            float shift = 0.0 [[ anno::enable_if(\"offset.x > 0.0\") ]]\n\
        ) = material(surface: material_surface(scattering: df::weighted_layer(weight: coat * map_scale + shift,\n\
            layer: df::specular_bsdf(), base: df::diffuse_reflection_bsdf())));\n";
    let mut compiled = compiled(text, "m");
    let enabled = |compiled: &Compiled| -> Vec<(String, bool)> {
        compiled
            .material
            .parameters
            .iter()
            .map(|parameter| (parameter.name.clone(), parameter.enabled))
            .collect()
    };
    let state = |pairs: &[(&str, bool)]| -> Vec<(String, bool)> {
        pairs
            .iter()
            .map(|(name, on)| (name.to_string(), *on))
            .collect()
    };
    assert_eq!(
        enabled(&compiled),
        state(&[
            ("use_coat", true),
            ("coat", false),
            ("coat_ior", true),
            ("map_scale", false),
            ("shift", true),
        ])
    );
    let coat = &compiled.material.parameters[1];
    assert_eq!(
        coat.enable_if.as_ref().map(|e| e.condition.as_str()),
        Some("use_coat && coat_ior > LIMIT")
    );
    // The condition travels in the model's JSON.
    let json = serde_json::to_string(&compiled.material).unwrap();
    let mut material: mdl_preview::material::Material = serde_json::from_str(&json).unwrap();
    material.parameters[0].value = ParameterValue::Bool(true);
    material.refresh_enabled();
    assert!(material.parameters[1].enabled);
    material.parameters[2].value = ParameterValue::Float(0.25);
    material.refresh_enabled();
    assert!(!material.parameters[1].enabled);
    compiled.material.parameters[0].value = ParameterValue::Bool(true);
    compiled.material.refresh_enabled();
    assert!(compiled.material.parameters[1].enabled);
}

#[test]
fn blackbody_folds_or_follows_its_parameter() {
    // Section 20.2: `math::blackbody` of a known temperature is a
    // constant colour (Y = 1, so 6,500 K is near white); of a parameter,
    // a function that calls the shader's blackbody.
    let text = "mdl 1.4;\nimport ::df::*;\nimport ::math::*;\n\
        export material m(float kelvin = 2000.0) = material(surface: material_surface(\n\
            scattering: df::diffuse_reflection_bsdf(tint: math::blackbody(6500.0)),\n\
            emission: material_emission(emission: df::diffuse_edf(), intensity: math::blackbody(kelvin))));\n";
    let compiled = compiled(text, "m");
    assert!(compiled.warnings.is_empty(), "{:?}", compiled.warnings);
    let Bsdf::DiffuseReflection { tint, .. } = &compiled.material.surface.scattering else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    let Input::Constant(Value::Color(white)) = tint else {
        panic!("{tint:?}");
    };
    assert!(white.iter().all(|c| (c - 1.0).abs() < 0.05), "{white:?}");
    let emission = compiled
        .material
        .surface
        .emission
        .as_ref()
        .expect("an emission");
    expect!["return mdl_math_blackbody(params[0].x);"]
        .assert_eq(function_body(&compiled, &emission.intensity));
    assert_eq!(compiled.material.declarations.len(), 1);
}

#[test]
fn what_is_not_compiled_yet_is_one_located_warning_and_the_rest_renders() {
    let text = "mdl 1.4;\nimport ::df::*;\nimport ::state::*;\n\
        export material m() = material(surface: material_surface(\n\
            scattering: df::diffuse_reflection_bsdf(tint: color(state::motion()), roughness: 0.25)));\n";
    let compiled = compiled(text, "m");
    let Bsdf::DiffuseReflection { tint, roughness } = &compiled.material.surface.scattering else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    assert_eq!(tint, &Input::Constant(Value::Color([1.0; 3])));
    assert_eq!(roughness, &Input::Constant(Value::Float(0.25)));
    assert_eq!(compiled.warnings.len(), 1, "{:?}", compiled.warnings);
    let warning = &compiled.warnings[0];
    assert_eq!(warning.severity, Severity::Warning);
    assert_eq!(&text[warning.range.clone()], "state::motion()");
    assert!(
        warning.message.contains("is not compiled for the preview"),
        "{}",
        warning.message
    );
}

#[test]
fn a_module_with_mdl_errors_gives_the_analysis_diagnostics() {
    let text = "mdl 1.4;\nimport ::df::*;\nexport material m() = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: undefined_name)));\n";
    let (_, result) = compile_module(text, Some("m"));
    let errors = result.expect_err("an undefined name is an error");
    assert!(
        errors
            .iter()
            .any(|error| &text[error.range.clone()] == "undefined_name"),
        "{errors:?}"
    );
}

#[test]
fn the_material_is_named_where_the_module_exports_several() {
    let text = "mdl 1.4;\nimport ::df::*;\n\
        export material a() = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf()));\n\
        export material b() = material(surface: material_surface(scattering: df::specular_bsdf()));\n\
        material hidden() = material();\n";
    let (host, result) = compile_module(text, None);
    let errors = result.expect_err("two exported materials");
    assert!(errors[0].message.contains("a, b"), "{}", errors[0].message);
    let file = host.module_file("::m").expect("the fixture module");
    assert_eq!(
        exported_materials(&host, file),
        vec!["a".to_string(), "b".to_string()]
    );
    let (_, result) = compile_module(text, Some("missing"));
    assert!(
        result.expect_err("no such material")[0]
            .message
            .contains("no material `missing`")
    );
}

#[test]
fn a_value_used_many_times_is_written_once() {
    // Loops over the state unroll when their bounds are known (12.8); each
    // local is one `let`, so the WGSL grows with the loop, not with the
    // number of paths through it.
    let compiled = compiled(
        "mdl 1.4;\nimport ::df::*;\nimport ::state::*;\n\
         float iterate() { float x = state::position().x; for (int i = 0; i < 40; ++i) { x = x * x + 0.1; } return x; }\n\
         export material m() = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: color(iterate()))));\n",
        "m",
    );
    let Bsdf::DiffuseReflection { tint, .. } = &compiled.material.surface.scattering else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    let body = function_body(&compiled, tint);
    assert_eq!(body.matches("let v").count(), 41, "{body}");
    assert!(body.len() < 4000, "{} bytes: {body}", body.len());
}

#[test]
fn a_measured_distribution_of_an_invalid_resource_is_black_without_a_warning() {
    // `bsdf_measurement()` and `light_profile()` without a file are invalid
    // resources (6.13, 6.14), legal MDL: the measured BSDF is black and the
    // profile dark, as for a file that cannot be read.
    let compiled = compiled(
        "mdl 1.4;\nimport ::df::*;\n\
         export material m(uniform bsdf_measurement measurement = bsdf_measurement()) = material(\
             surface: material_surface(\
                 scattering: df::measured_bsdf(measurement: measurement),\
                 emission: material_emission(\
                     emission: df::measured_edf(profile: light_profile()),\
                     intensity: color(1.0))));\n",
        "m",
    );
    assert!(compiled.warnings.is_empty(), "{:#?}", compiled.warnings);
    let resources = compiled.material.resources();
    assert_eq!(resources.len(), 2, "{resources:?}");
    assert!(
        resources.iter().all(|resource| matches!(
            resource,
            mdl_preview::material::Resource::Measurement { path, .. }
            | mdl_preview::material::Resource::Profile { path }
                if path == mdl_preview::resources::INVALID
        )),
        "{resources:?}"
    );
}
