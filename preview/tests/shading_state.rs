//! Inputs as WGSL functions of the shading state (section 19's `state::`
//! values) and the material's `geometry.normal` (13.1): on the analytic
//! sphere, whose position, normal, texture coordinates and tangents are
//! known in closed form, the albedo AOV of a white diffuse material tinted
//! by a function of the state shows that function of the CPU's hit point,
//! and the normal AOV shows the normal the material gives.

use mdl_preview::builtins::builtin;
use mdl_preview::material::{Bsdf, Function, FunctionType, Input, Material};
use mdl_preview::render::{Camera, Environment, Gpu, Ground, RenderSettings, Shape, View, render};

const SIZE: u32 = 48;

fn settings(view: View) -> RenderSettings {
    RenderSettings {
        shape: Shape::Sphere,
        camera: None,
        view,
        width: SIZE,
        height: SIZE,
        samples_per_pixel: 1,
        max_depth: 1,
        environment: Environment::Uniform([1.0; 3]),
        ground: Ground::None,
        firefly_clamp: None,
        next_event_estimation: true,
        seed: 0,
    }
}

/// A white diffuse material whose tint is the function `body`.
fn tinted_by(body: &str) -> Material {
    let mut material = builtin("furnace-diffuse").unwrap();
    material.functions.push(Function {
        name: "pattern".to_string(),
        returns: FunctionType::Color,
        body: body.to_string(),
    });
    material.surface.scattering = Bsdf::DiffuseReflection {
        tint: Input::Function {
            function: "pattern".to_string(),
        },
        roughness: Input::Constant(mdl_preview::material::Value::Float(0.0)),
    };
    material
}

/// The CPU's hit point on the unit sphere for each pixel centre.
fn sphere_hits() -> Vec<Option<[f32; 3]>> {
    let camera = Camera::of(&Shape::Sphere);
    let mut hits = Vec::new();
    for y in 0..SIZE {
        for x in 0..SIZE {
            let (o, d) = camera.pixel_ray(x, y, SIZE, SIZE);
            let b = o[0] * d[0] + o[1] * d[1] + o[2] * d[2];
            let c = o[0] * o[0] + o[1] * o[1] + o[2] * o[2] - 1.0;
            let disc = b * b - c;
            hits.push((disc > 0.0).then(|| {
                let t = -b - disc.sqrt();
                [0, 1, 2].map(|a| o[a] + t * d[a])
            }));
        }
    }
    hits
}

/// The AOV of `material` agrees with `expected` of the hit point wherever
/// the sphere is seen clearly (rays that graze its rim are left out).
fn shows(gpu: &Gpu, material: &Material, view: View, expected: &dyn Fn([f32; 3]) -> [f32; 3]) {
    let rendered = render(gpu, material, &settings(view), |_| {}).unwrap();
    let camera = Camera::of(&Shape::Sphere);
    let mut checked = 0;
    for (index, hit) in sphere_hits().into_iter().enumerate() {
        let Some(p) = hit else { continue };
        let to_camera = [0, 1, 2].map(|a| camera.position[a] - p[a]);
        let length = to_camera.iter().map(|v| v * v).sum::<f32>().sqrt();
        if (0..3).map(|a| p[a] * to_camera[a]).sum::<f32>() / length < 0.2 {
            continue;
        }
        let found = rendered.pixels[index];
        let want = expected(p);
        assert!(
            (0..3).all(|a| (found[a] - want[a]).abs() < 0.02),
            "pixel {index} at {p:?}: found {found:?}, expected {want:?}"
        );
        checked += 1;
    }
    assert!(checked > 600, "{checked} pixels checked");
}

#[test]
fn inputs_read_the_shading_state_section_19() {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    // state::position and state::normal: on the unit sphere both are the
    // point itself.
    shows(
        &gpu,
        &tinted_by("return state.position * 0.5 + vec3<f32>(0.5);"),
        View::Albedo,
        &|p| p.map(|v| v * 0.5 + 0.5),
    );
    shows(
        &gpu,
        &tinted_by("return state.normal * 0.5 + vec3<f32>(0.5);"),
        View::Albedo,
        &|p| p.map(|v| v * 0.5 + 0.5),
    );
    // Texture coordinates: u around the vertical from +x towards -z (to
    // the right, seen from outside: a texture is not mirrored), v up from
    // the bottom, as on the shader ball.
    shows(
        &gpu,
        &tinted_by("return vec3<f32>(state.texture_coordinate.xy, 0.0);"),
        View::Albedo,
        &|p| {
            let u = ((-p[2]).atan2(p[0]) / std::f32::consts::TAU + 1.0).fract();
            let v = (-p[1]).clamp(-1.0, 1.0).acos() / std::f32::consts::PI;
            [u, v, 0.0]
        },
    );
    // The tangent along u, and tangent_v = normal × tangent_u, which is
    // where v grows (up; the ball's mesh is checked for the same in
    // `scene`'s tests).
    shows(
        &gpu,
        &tinted_by("return state.texture_tangent_u * 0.5 + vec3<f32>(0.5);"),
        View::Albedo,
        &|p| {
            let r = (p[0] * p[0] + p[2] * p[2]).sqrt();
            [p[2] / r, 0.0, -p[0] / r].map(|v| v * 0.5 + 0.5)
        },
    );
    shows(
        &gpu,
        &tinted_by("return state.texture_tangent_v * 0.5 + vec3<f32>(0.5);"),
        View::Albedo,
        &|p| {
            let r = (p[0] * p[0] + p[2] * p[2]).sqrt();
            let t = [p[2] / r, 0.0, -p[0] / r];
            let b = [
                p[1] * t[2] - p[2] * t[1],
                p[2] * t[0] - p[0] * t[2],
                p[0] * t[1] - p[1] * t[0],
            ];
            b.map(|v| v * 0.5 + 0.5)
        },
    );
}

#[test]
fn the_shading_normal_is_the_materials_geometry_normal_section_13_1() {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    // A normal bent towards +y by a function of the state, normalised by
    // the renderer.
    let material = bent_normal(tinted_by("return vec3<f32>(1.0);"));
    let bent = |p: [f32; 3]| {
        let n = [p[0], p[1] + 0.8, p[2]];
        let l = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        n.map(|v| v / l)
    };
    // The AOV shows the material's normal as given (the renderer turns a
    // normal that faces away from the viewer back only for scattering).
    shows(&gpu, &material, View::Normal, &|p| {
        bent(p).map(|v| v * 0.5 + 0.5)
    });
    // The state's functions see the shading normal too.
    let material = bent_normal(tinted_by("return state.normal * 0.5 + vec3<f32>(0.5);"));
    shows(&gpu, &material, View::Albedo, &|p| {
        bent(p).map(|v| v * 0.5 + 0.5)
    });
    // A white diffuse sphere with any shading normal still vanishes in the
    // white furnace: the shading frame changes where light goes, not how
    // much of it.
    let rendered = render(
        &gpu,
        &material_with_white_tint(material),
        &RenderSettings {
            view: View::Beauty,
            samples_per_pixel: 64,
            max_depth: 32,
            ..settings(View::Beauty)
        },
        |_| {},
    )
    .unwrap();
    let mean: f32 =
        rendered.pixels.iter().map(|p| p[1]).sum::<f32>() / rendered.pixels.len() as f32;
    assert!((mean - 1.0).abs() < 0.01, "furnace mean {mean}");
    assert_eq!(rendered.counts.accounted(), rendered.counts.started);
}

/// `material` with its shading normal bent towards +y by a function of the
/// state.
fn bent_normal(mut material: Material) -> Material {
    material.functions.push(Function {
        name: "bent".to_string(),
        returns: FunctionType::Float3,
        body: "return state.normal + vec3<f32>(0.0, 0.8, 0.0);".to_string(),
    });
    material.geometry.normal = Some(Input::Function {
        function: "bent".to_string(),
    });
    material
}

fn material_with_white_tint(mut material: Material) -> Material {
    material.surface.scattering = Bsdf::DiffuseReflection {
        tint: Input::Constant(mdl_preview::material::Value::Float(1.0)),
        roughness: Input::Constant(mdl_preview::material::Value::Float(0.0)),
    };
    material
}

#[test]
fn a_broken_function_is_an_error_quoting_its_line() {
    let mut material = tinted_by("return state.no_such_field;");
    let error = mdl_preview::shader::integrator(&material).unwrap_err();
    assert!(error.contains("no_such_field"), "{error}");
    // Placed in the body as its author wrote it, not in the module
    // generated around it.
    let error = mdl_preview::shader::integrator(&tinted_by(
        "let s = state.position;\nreturn s.no_such_field;",
    ))
    .unwrap_err();
    assert!(
        error.starts_with("function `pattern` does not parse"),
        "{error}"
    );
    assert!(error.contains("function `pattern`:2:10"), "{error}");
    assert!(error.contains("2 │ return s.no_such_field;"), "{error}");
    let error = mdl_preview::shader::integrator(&tinted_by("return vec3<f32>(1.0)")).unwrap_err();
    assert!(error.contains("function `pattern`:1:22"), "{error}");
    assert!(error.contains("expected `;`"), "{error}");
    let error =
        mdl_preview::shader::integrator(&tinted_by("return state.position.x;")).unwrap_err();
    assert!(
        error.contains("not of the type the function returns"),
        "{error}"
    );
    assert!(
        error.contains("fn pattern(state: ShadingState) -> vec3<f32>"),
        "{error}"
    );
    assert!(error.contains("1 │ return state.position.x;"), "{error}");
    material.functions[0].name = "not an identifier".to_string();
    let error = mdl_preview::shader::integrator(&material).unwrap_err();
    assert!(error.contains("not an identifier"), "{error}");
    let mut material = tinted_by("return vec3<f32>(1.0);");
    material.surface.scattering = Bsdf::DiffuseReflection {
        tint: Input::Function {
            function: "missing".to_string(),
        },
        roughness: Input::Constant(mdl_preview::material::Value::Float(0.0)),
    };
    let error = mdl_preview::shader::integrator(&material).unwrap_err();
    assert!(error.contains("function `missing`"), "{error}");
}
