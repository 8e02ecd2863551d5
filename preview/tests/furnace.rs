//! The white furnace (on the GPU; lavapipe on machines without one, see
//! scripts/install-lavapipe.sh): lossless materials on the sphere under a
//! uniform white environment render 1.0 in every region, and every path
//! that starts ends escaped, absorbed or at the depth limit. The path
//! count is what catches a driver that silently loses samples (Debian's
//! lavapipe 22.3 does).

use mdl_preview::builtins::builtin;
use mdl_preview::material::{Bsdf, Input, Material, ParameterValue, ScatterMode, Value};
use mdl_preview::render::{Environment, Gpu, Ground, RenderSettings, Renderer, Shape, render};

const SIZE: u32 = 64;

fn furnace(name: &str, shape: Shape) {
    furnace_within(name, &builtin(name).unwrap(), shape, 0.99, 1.01);
}

/// A uniform white environment and no ground, at the default depth (what
/// a user's render gets).
fn furnace_settings(shape: Shape, size: u32, samples_per_pixel: u32) -> RenderSettings {
    RenderSettings {
        shape,
        camera: None,
        view: Default::default(),
        width: size,
        height: size,
        samples_per_pixel,
        max_depth: RenderSettings::default().max_depth,
        environment: Environment::Uniform([1.0; 3]),
        ground: Ground::None,
        firefly_clamp: None,
        next_event_estimation: true,
        seed: 7,
    }
}

/// The furnace with every region's mean in `[low, high]`.
fn furnace_within(name: &str, material: &Material, shape: Shape, low: f64, high: f64) {
    // The mesh costs lavapipe thirty times the sphere's time per ray.
    let spp = match &shape {
        Shape::Sphere => 256,
        Shape::ShaderBall | Shape::Mesh(_) => 128,
    };
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let settings = furnace_settings(shape, SIZE, spp);
    let rendered = render(&gpu, material, &settings, |_| {}).unwrap();
    let counts = rendered.counts;
    assert_eq!(
        counts.started,
        (SIZE * SIZE * spp) as u64,
        "{name}: {counts:?}"
    );
    assert_eq!(counts.accounted(), counts.started, "{name}: {counts:?}");
    // 4x4 regions of 16x16 pixels; the sphere covers the middle ones.
    for region_y in 0..4 {
        for region_x in 0..4 {
            let mut sum = [0.0f64; 3];
            for y in region_y * 16..(region_y + 1) * 16 {
                for x in region_x * 16..(region_x + 1) * 16 {
                    let pixel = rendered.pixels[(y * SIZE + x) as usize];
                    for channel in 0..3 {
                        sum[channel] += pixel[channel] as f64;
                    }
                }
            }
            for (channel, total) in sum.iter().enumerate() {
                let mean = total / 256.0;
                assert!(
                    (low..=high).contains(&mean),
                    "{name}: region ({region_x}, {region_y}) channel {channel} has mean {mean}"
                );
            }
        }
    }
}

#[test]
fn a_white_diffuse_sphere_vanishes_in_the_furnace() {
    furnace("furnace-diffuse", Shape::Sphere);
}

/// Any shape vanishes when its material is white and diffuse, the inset
/// band and the pedestal's corners included.
#[test]
fn a_white_diffuse_shader_ball_vanishes_in_the_furnace() {
    furnace("furnace-diffuse", Shape::ShaderBall);
}

#[test]
fn a_perfect_mirror_vanishes_in_the_furnace() {
    furnace("furnace-specular", Shape::Sphere);
}

#[test]
fn clear_glass_vanishes_in_the_furnace() {
    furnace("furnace-glass", Shape::Sphere);
}

/// On the triangles of the shader ball the interpolated normals differ
/// from the faces': a mirror's reflection and glass's refraction about
/// them must still lose nothing (no path may leave through a face it
/// should not cross, nor be dropped there).
#[test]
fn a_perfect_mirror_shader_ball_vanishes_in_the_furnace() {
    furnace("furnace-specular", Shape::ShaderBall);
}

#[test]
fn a_clear_glass_shader_ball_vanishes_in_the_furnace() {
    furnace("furnace-glass", Shape::ShaderBall);
}

/// Rough glass (`microfacet_ggx_smith_bsdf`, `scatter_reflect_transmit`,
/// 21.1.5) of low roughness nearly vanishes: single scattering loses only
/// what masking takes. The lobes' evaluation inside the sphere needs the
/// inverted index of refraction (tracked by the generated code); with the
/// outside one the refracted paths would be lost.
#[test]
fn rough_glass_nearly_vanishes_in_the_furnace() {
    let mut material = builtin("rough-glass").unwrap();
    material.surface.scattering = Bsdf::MicrofacetGgxSmith {
        tangent_u: None,
        tint: Input::Constant(Value::Float(1.0)),
        roughness_u: Input::Constant(Value::Float(0.05)),
        roughness_v: None,
        mode: ScatterMode::ScatterReflectTransmit,
    };
    furnace_within("rough glass 0.05", &material, Shape::Sphere, 0.97, 1.01);
}

/// A thin-walled Beckmann sheet (21.1.5): rough reflection, transmission
/// straight through; white, it loses only what masking takes.
#[test]
fn a_rough_thin_walled_sheet_nearly_vanishes_in_the_furnace() {
    let mut material = builtin("frosted-sheet").unwrap();
    material.surface.scattering = Bsdf::MicrofacetBeckmannSmith {
        tangent_u: None,
        tint: Input::Constant(Value::Float(1.0)),
        roughness_u: Input::Constant(Value::Float(0.1)),
        roughness_v: None,
        mode: ScatterMode::ScatterReflectTransmit,
    };
    furnace_within("thin Beckmann 0.1", &material, Shape::Sphere, 0.97, 1.01);
}

/// A material written in MDL and compiled (`compile`), with nothing left
/// out.
fn compile_mdl(name: &str, text: &str) -> Material {
    let mut host = mdl_analysis::AnalysisHost::new();
    let file = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/fixture".to_string(),
        std::collections::BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    let compiled = mdl_preview::compile::compile(&host, file, Some(name))
        .unwrap_or_else(|errors| panic!("{name} does not compile: {errors:?}"));
    assert!(compiled.warnings.is_empty(), "{:?}", compiled.warnings);
    compiled.material
}

/// A material written in MDL, in the furnace.
fn mdl_furnace(name: &str, text: &str) {
    furnace_within(name, &compile_mdl(name, text), Shape::Sphere, 0.99, 1.01);
}

#[test]
fn lossless_materials_written_in_mdl_vanish_in_the_furnace() {
    // Sections 13 (materials), 21.1 (diffuse, specular), 21.5 (mixes,
    // layers), a `?:` between BSDFs on a uniform parameter, and a
    // material that instantiates another.
    mdl_furnace(
        "white",
        "mdl 1.4;\nimport ::df::*;\n\
         export material white(color tint = color(1.0)) = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint)));\n",
    );
    let layered = "mdl 1.4;\nimport ::df::*;\n\
         export material base(color tint = color(1.0)) = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint)));\n\
         export material layered(uniform bool mirror = true, float w = 0.4) = let {\n\
             material inner = base(tint: color(1.0));\n\
             bsdf top = mirror ? df::specular_bsdf() : df::diffuse_reflection_bsdf();\n\
         } in material(surface: material_surface(scattering: df::normalized_mix(df::bsdf_component[2](\n\
             df::bsdf_component(w, df::fresnel_layer(ior: 1.5, layer: top, base: inner.surface.scattering)),\n\
             df::bsdf_component(1.0 - w, inner.surface.scattering)))));\n";
    mdl_furnace("layered", layered);
    // The `?:` selects in the shader: its other side is as lossless.
    let mut diffuse_top = compile_mdl("layered", layered);
    assert_eq!(diffuse_top.parameters[0].name, "mirror");
    diffuse_top.parameters[0].value = ParameterValue::Bool(false);
    furnace_within("layered", &diffuse_top, Shape::Sphere, 0.99, 1.01);
}

/// A `?:` of materials on a uniform parameter (13.9) switches when the
/// parameter's buffer entry changes, with the same shader: in the white
/// furnace a red diffuse sphere becomes a blue one.
#[test]
fn a_conditional_material_switches_with_its_parameter_in_the_same_shader() {
    let material = compile_mdl(
        "switched",
        "mdl 1.4;\nimport ::df::*;\n\
         export material tinted(color tint = color(1.0)) = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint)));\n\
         export material switched(uniform bool red = true) = red ? tinted(color(1.0, 0.0, 0.0)) : tinted(color(0.0, 0.0, 1.0));\n",
    );
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let settings = furnace_settings(Shape::Sphere, 16, 16);
    let mut renderer = Renderer::new(&gpu, &material, &settings).unwrap();
    // The centre pixel sees the sphere: one bounce off a convex diffuse
    // surface into a white sky is the tint.
    let centre = |renderer: &mut Renderer| {
        renderer.step(&gpu, settings.samples_per_pixel);
        let image = renderer.image(&gpu).unwrap();
        image.pixels[(8 * 16 + 8) as usize]
    };
    let red = centre(&mut renderer);
    let mut switched = material.clone();
    switched.parameters[0].value = ParameterValue::Bool(false);
    renderer.set_parameters(&gpu, &switched.parameter_buffer());
    let blue = centre(&mut renderer);
    for (pixel, expected) in [(red, [1.0, 0.0, 0.0]), (blue, [0.0, 0.0, 1.0])] {
        for channel in 0..3 {
            assert!(
                (pixel[channel] - expected[channel]).abs() < 0.02,
                "{pixel:?}, expected {expected:?}"
            );
        }
    }
}

/// Mixers wider than a driver takes in one `switch`, and layers nested
/// deep, conserve what they mix (21.5.1, 21.5.2): 128 white diffuse
/// components whose weights sum to one (clamped) or to two (normalized
/// back to one), and 24 `fresnel_layer`s of a mirror, each over the next,
/// over a white diffuse base.
#[test]
fn wide_mixes_and_deep_layers_vanish_in_the_furnace() {
    let white = r#"{"kind": "diffuse_reflection", "tint": 1.0}"#;
    let mix = |kind: &str, weight: f32| {
        let components = vec![format!(r#"{{"weight": {weight}, "component": {white}}}"#); 128];
        format!(
            r#"{{"kind": "{kind}", "components": [{}]}}"#,
            components.join(", ")
        )
    };
    let mut layers = white.to_string();
    for _ in 0..24 {
        layers = format!(
            r#"{{"kind": "fresnel_layer", "ior": 1.5,
                "layer": {{"kind": "specular", "tint": 1.0, "mode": "scatter_reflect"}},
                "base": {layers}}}"#
        );
    }
    for (name, bsdf) in [
        ("a clamped mix of 128", mix("clamped_mix", 1.0 / 128.0)),
        (
            "a normalized mix of 128",
            mix("normalized_mix", 2.0 / 128.0),
        ),
        ("24 nested fresnel_layers", layers),
    ] {
        let material =
            Material::from_json(&format!(r#"{{"surface": {{"scattering": {bsdf}}}}}"#)).unwrap();
        furnace_within(name, &material, Shape::Sphere, 0.99, 1.01);
    }
}
