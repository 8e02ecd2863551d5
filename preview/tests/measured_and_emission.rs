//! Emission (13.1, 21.2) and measured scattering (21.1.4) through the whole
//! renderer: on the analytic sphere in a black environment each pixel
//! shows the radiance the EDF gives towards the camera, computed on the
//! CPU from the reference models; a measured BSDF tabulated from the
//! reference GGX renders as that GGX does; the corpus's car paint renders
//! with every path accounted for.

use std::f32::consts::PI;

use mdl_preview::builtins::builtin;
use mdl_preview::material::{
    Bsdf, Edf, EdfComponent, Emission, Input, IntensityMode, Material, ScatterMode, Value,
};
use mdl_preview::reference::Vec3;
use mdl_preview::reference::emission::spot_edf;
use mdl_preview::render::{Camera, Environment, Gpu, Ground, RenderSettings, Shape, View, render};
use mdl_preview::resources::load_profile;

const SIZE: u32 = 48;

fn gpu() -> Gpu {
    Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)")
}

fn settings(environment: Environment, samples: u32) -> RenderSettings {
    RenderSettings {
        shape: Shape::Sphere,
        camera: None,
        view: View::Beauty,
        width: SIZE,
        height: SIZE,
        samples_per_pixel: samples,
        max_depth: 8,
        environment,
        ground: Ground::None,
        firefly_clamp: None,
        next_event_estimation: true,
        seed: 3,
    }
}

fn emitter(edf: Edf, intensity: [f32; 3], mode: IntensityMode) -> Material {
    let mut material = builtin("furnace-diffuse").unwrap();
    material.surface.scattering = Bsdf::Black;
    material.surface.emission = Some(Emission {
        emission: edf,
        intensity: Input::Constant(Value::Color(intensity)),
        mode,
    });
    material
}

/// For each pixel, points spread over its area (8 × 8): the unit normal of
/// the sphere there and the direction to the camera; `None` where one of
/// them misses the sphere or sees it at a grazing angle.
fn visible_points() -> Vec<Option<Vec<(Vec3, Vec3)>>> {
    let camera = Camera::of(&Shape::Sphere);
    let v = |a: [f32; 3]| Vec3::new(a[0], a[1], a[2]);
    let (forward, right, up) = (v(camera.forward), v(camera.right), v(camera.up));
    let o = v(camera.position);
    let mut pixels = Vec::new();
    for y in 0..SIZE {
        for x in 0..SIZE {
            let mut points = Vec::new();
            for sy in 0..8 {
                for sx in 0..8 {
                    let nx = (x as f32 + (sx as f32 + 0.5) / 8.0) / SIZE as f32 * 2.0 - 1.0;
                    let ny = 1.0 - (y as f32 + (sy as f32 + 0.5) / 8.0) / SIZE as f32 * 2.0;
                    let d = (forward
                        + right * (nx * camera.tan_half_fov)
                        + up * (ny * camera.tan_half_fov))
                        .normalize();
                    let b = o.dot(d);
                    let disc = b * b - (o.dot(o) - 1.0);
                    if disc <= 0.0 {
                        break;
                    }
                    let n = (o + d * (-b - disc.sqrt())).normalize();
                    if n.dot(-d) < 0.25 {
                        break;
                    }
                    points.push((n, -d));
                }
            }
            pixels.push((points.len() == 64).then_some(points));
        }
    }
    pixels
}

/// The rendered radiance agrees with the pixel's mean of `expected(normal,
/// to_camera)` within 2.5 % wherever that is not small. (The render's
/// jittered samples of the pixel are its noise: 1,024 of them leave about
/// 1 % where the spot falls off steeply.)
fn shows(gpu: &Gpu, name: &str, material: &Material, expected: &dyn Fn(Vec3, Vec3) -> [f32; 3]) {
    let rendered = render(
        gpu,
        material,
        &settings(Environment::Uniform([0.0; 3]), 1024),
        |_| {},
    )
    .unwrap();
    assert_eq!(rendered.counts.accounted(), rendered.counts.started);
    let means: Vec<Option<[f32; 3]>> = visible_points()
        .iter()
        .map(|points| {
            points.as_ref().map(|points| {
                let mut sum = [0.0f32; 3];
                for (n, v) in points {
                    let e = expected(*n, *v);
                    for c in 0..3 {
                        sum[c] += e[c] / points.len() as f32;
                    }
                }
                sum
            })
        })
        .collect();
    let peak = means.iter().flatten().map(|m| m[1]).fold(0.0f32, f32::max);
    let mut checked = 0;
    for (index, mean) in means.iter().enumerate() {
        let Some(want) = mean else { continue };
        if want[1] < 0.1 * peak {
            continue;
        }
        let found = rendered.pixels[index];
        for channel in 0..3 {
            assert!(
                (found[channel] - want[channel]).abs() <= 0.025 * want[channel] + 1e-4,
                "{name}: pixel {index}: found {found:?}, expected {want:?}"
            );
        }
        checked += 1;
    }
    assert!(checked > 100, "{name}: {checked} pixels checked");
}

/// The local frame's z is the normal; the spot and the profile see the
/// direction to the camera by its angle to it.
fn local(n: Vec3, v: Vec3) -> Vec3 {
    let z = n.dot(v).clamp(-1.0, 1.0);
    Vec3::from_spherical(z, 0.0)
}

#[test]
fn edfs_give_the_radiance_their_distribution_says_section_21_2() {
    let gpu = gpu();
    let intensity = [2.0, 1.0, 0.5];
    let scaled = |e: f32| intensity.map(|i| i * e);
    // diffuse_edf: I/π in radiant-exitance mode, I/(π A) in power mode
    // (13.1), A = 4π for the unit sphere.
    shows(
        &gpu,
        "diffuse",
        &emitter(
            Edf::Diffuse,
            intensity,
            IntensityMode::IntensityRadiantExitance,
        ),
        &|_, _| scaled(1.0 / PI),
    );
    shows(
        &gpu,
        "diffuse power",
        &emitter(Edf::Diffuse, intensity, IntensityMode::IntensityPower),
        &|_, _| scaled(1.0 / (PI * 4.0 * PI)),
    );
    // spot_edf in the local frame: by the angle between the normal and the
    // direction to the camera.
    let spot = Edf::Spot {
        exponent: 4.0,
        spread: PI / 3.0,
        global_distribution: false,
        global_frame: None,
    };
    shows(
        &gpu,
        "local spot",
        &emitter(spot, intensity, IntensityMode::IntensityRadiantExitance),
        &|n, v| scaled(spot_edf(local(n, v), 4.0, PI / 3.0)),
    );
    // A global spot along +y: by the angle between +y and the direction.
    let spot = Edf::Spot {
        exponent: 2.0,
        spread: PI,
        global_distribution: true,
        global_frame: Some([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]),
    };
    shows(
        &gpu,
        "global spot",
        &emitter(spot, intensity, IntensityMode::IntensityRadiantExitance),
        &|_, v| scaled(spot_edf(Vec3::new(v.z, v.x, v.y), 2.0, PI)),
    );
    // measured_edf: the built-in downlight (1000 cos⁴ candela) times the
    // multiplier, in the local frame and turned to point down (+z → −y).
    let profile = load_profile("builtin:downlight").unwrap();
    let measured = |global: bool| Edf::Measured {
        profile: "builtin:downlight".to_string(),
        multiplier: 0.002,
        global_distribution: global,
        global_frame: global.then_some([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]]),
        tangent_u: None,
    };
    let profile_at = |dir: Vec3| 0.002 * profile.intensity(dir.z.clamp(-1.0, 1.0).acos(), 0.0);
    shows(
        &gpu,
        "local profile",
        &emitter(
            measured(false),
            intensity,
            IntensityMode::IntensityRadiantExitance,
        ),
        &|n, v| scaled(profile_at(local(n, v))),
    );
    shows(
        &gpu,
        "global profile",
        &emitter(
            measured(true),
            intensity,
            IntensityMode::IntensityRadiantExitance,
        ),
        &|_, v| scaled(profile_at(Vec3::new(v.x, v.z, -v.y))),
    );
    // tint (21.4) on an EDF.
    shows(
        &gpu,
        "tinted diffuse",
        &emitter(
            Edf::Tint {
                tint: Input::Constant(Value::Color([0.5, 1.0, 0.25])),
                base: Box::new(Edf::Diffuse),
            },
            intensity,
            IntensityMode::IntensityRadiantExitance,
        ),
        &|_, _| [1.0 / PI, 1.0 / PI, 0.125 / PI],
    );
    // The mixers over EDFs (21.5.1): a diffuse and a local spot.
    let component = |weight: Value, edf: Edf| EdfComponent {
        weight: Input::Constant(weight),
        component: edf,
    };
    let spot = || Edf::Spot {
        exponent: 4.0,
        spread: PI / 2.0,
        global_distribution: false,
        global_frame: None,
    };
    let spot_at = |n: Vec3, v: Vec3| spot_edf(local(n, v), 4.0, PI / 2.0);
    let mix = |components| {
        emitter(
            Edf::NormalizedMix { components },
            [1.0; 3],
            IntensityMode::IntensityRadiantExitance,
        )
    };
    shows(
        &gpu,
        "normalized_mix",
        &mix(vec![
            component(Value::Float(0.7), Edf::Diffuse),
            component(Value::Float(0.6), spot()),
        ]),
        &|n, v| [(0.7 / PI + 0.6 * spot_at(n, v)) / 1.3; 3],
    );
    let clamped = emitter(
        Edf::ClampedMix {
            components: vec![
                component(Value::Float(0.7), Edf::Diffuse),
                component(Value::Float(0.6), spot()),
            ],
        },
        [1.0; 3],
        IntensityMode::IntensityRadiantExitance,
    );
    shows(&gpu, "clamped_mix", &clamped, &|n, v| {
        [0.7 / PI + 0.3 * spot_at(n, v); 3]
    });
    let coloured = emitter(
        Edf::ColorNormalizedMix {
            components: vec![
                component(Value::Color([1.0, 0.5, 0.0]), Edf::Diffuse),
                component(Value::Color([0.5, 0.5, 1.0]), spot()),
            ],
        },
        [1.0; 3],
        IntensityMode::IntensityRadiantExitance,
    );
    shows(&gpu, "color_normalized_mix", &coloured, &|n, v| {
        let (d, s) = (1.0 / PI, spot_at(n, v));
        [(d + 0.5 * s) / 1.5, (0.5 * d + 0.5 * s) / 1.5, s / 1.5]
    });
}

/// The mean of each of 4 × 4 regions of an image.
fn region_means(pixels: &[[f32; 3]]) -> Vec<[f32; 3]> {
    let cell = SIZE / 4;
    let mut means = vec![[0.0f32; 3]; 16];
    for y in 0..SIZE {
        for x in 0..SIZE {
            let region = ((y / cell) * 4 + x / cell) as usize;
            for c in 0..3 {
                means[region][c] += pixels[(y * SIZE + x) as usize][c] / (cell * cell) as f32;
            }
        }
    }
    means
}

#[test]
fn a_measured_bsdf_renders_as_the_model_it_was_measured_from_section_21_1_4() {
    let gpu = gpu();
    let measured = builtin("measured").unwrap();
    let mut model = builtin("measured").unwrap();
    model.surface.scattering = Bsdf::MicrofacetGgxSmith {
        tint: Input::Constant(Value::Color([0.95, 0.64, 0.54])),
        roughness_u: Input::Constant(Value::Float(0.3)),
        roughness_v: None,
        tangent_u: None,
        mode: ScatterMode::ScatterReflect,
    };
    let environment = Environment::studio();
    let a = render(&gpu, &measured, &settings(environment.clone(), 96), |_| {}).unwrap();
    let b = render(&gpu, &model, &settings(environment, 96), |_| {}).unwrap();
    assert_eq!(a.counts.accounted(), a.counts.started);
    for (region, (x, y)) in region_means(&a.pixels)
        .iter()
        .zip(region_means(&b.pixels))
        .enumerate()
    {
        for c in 0..3 {
            assert!(
                (x[c] - y[c]).abs() <= 0.04 * y[c] + 2e-3,
                "region {region}: measured {x:?}, model {y:?}"
            );
        }
    }
}

#[test]
fn the_corpus_car_paint_renders_with_every_path_accounted_for() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/corpus/mdl-sdk-2019/nvidia/sdk_examples/resources/carpaint_blue.mbsdf");
    if !path.exists() {
        eprintln!("no ../shared/corpus: the car paint check did not run");
        return;
    }
    let gpu = gpu();
    let mut material = builtin("measured").unwrap();
    material.surface.scattering = Bsdf::MeasuredBsdf {
        measurement: path.to_string_lossy().into_owned(),
        multiplier: Input::Constant(Value::Float(1.0)),
        mode: ScatterMode::ScatterReflect,
    };
    let rendered = render(
        &gpu,
        &material,
        &settings(Environment::studio(), 16),
        |_| {},
    )
    .unwrap();
    assert_eq!(rendered.counts.accounted(), rendered.counts.started);
    assert!(
        rendered
            .pixels
            .iter()
            .flatten()
            .all(|v| v.is_finite() && *v >= 0.0)
    );
    let mean: f32 =
        rendered.pixels.iter().map(|p| p[2]).sum::<f32>() / rendered.pixels.len() as f32;
    assert!(mean > 0.01, "the paint is lit: {mean}");
    // Under the white furnace the paint reflects at most what arrives.
    let furnace = render(
        &gpu,
        &material,
        &settings(Environment::Uniform([1.0; 3]), 16),
        |_| {},
    )
    .unwrap();
    let brightest = furnace
        .pixels
        .iter()
        .flatten()
        .fold(0.0f32, |a, v| a.max(*v));
    assert!(brightest <= 1.05, "{brightest}");
}

#[test]
fn missing_measured_data_is_an_error_naming_the_file() {
    let gpu = gpu();
    let mut material = builtin("measured").unwrap();
    material.surface.scattering = Bsdf::MeasuredBsdf {
        measurement: "/no/such/paint.mbsdf".to_string(),
        multiplier: Input::Constant(Value::Float(1.0)),
        mode: ScatterMode::ScatterReflect,
    };
    let error = render(&gpu, &material, &settings(Environment::studio(), 1), |_| {})
        .err()
        .unwrap();
    assert!(error.contains("/no/such/paint.mbsdf"), "{error}");
    let mut material = emitter(
        Edf::Measured {
            profile: "builtin:nothing".to_string(),
            multiplier: 1.0,
            global_distribution: true,
            global_frame: None,
            tangent_u: None,
        },
        [1.0; 3],
        IntensityMode::IntensityRadiantExitance,
    );
    let error = render(&gpu, &material, &settings(Environment::studio(), 1), |_| {})
        .err()
        .unwrap();
    assert!(error.contains("downlight"), "{error}");
    material.surface.emission = None;
    assert!(render(&gpu, &material, &settings(Environment::studio(), 1), |_| {}).is_ok());
}

#[test]
fn an_unreadable_measurement_in_mdl_is_an_invalid_resource_with_a_warning() {
    // As an unreadable texture is an invalid texture (20.3), a measurement
    // or light profile whose file cannot be read is an invalid resource
    // (21.1.4, 21.2): the material compiles with a warning naming the
    // file, and renders, black where the measurement scatters.
    let folder = std::env::temp_dir().join(format!("mdl-invalid-measured-{}", std::process::id()));
    std::fs::create_dir_all(&folder).unwrap();
    std::fs::write(
        folder.join("cut.mbsdf"),
        b"NVIDIA ARC MBSDF V1\nMBSDF_DATA=\n",
    )
    .unwrap();
    std::fs::write(
        folder.join("m.mdl"),
        "mdl 1.4;\nimport ::df::*;\n\
         export material m() = material(surface: material_surface(\
             scattering: df::measured_bsdf(measurement: bsdf_measurement(\"./cut.mbsdf\")),\
             emission: material_emission(\
                 emission: df::measured_edf(profile: light_profile(\"./missing.ies\")),\
                 intensity: color(1.0))));\n",
    )
    .unwrap();
    let loaded = mdl_preview::mdl_source::load(&mdl_preview::mdl_source::MdlSource {
        include: Vec::new(),
        module: folder.join("m.mdl").display().to_string(),
        name: None,
    })
    .unwrap_or_else(|_| panic!("the module compiles"));
    let warnings = &loaded.warnings;
    assert!(warnings.contains("cut.mbsdf"), "{warnings}");
    assert!(warnings.contains("missing.ies"), "{warnings}");
    assert_eq!(
        warnings.matches("invalid resource").count(),
        2,
        "{warnings}"
    );
    let material = &loaded.compiled.material;
    assert!(
        material.resources().iter().all(|resource| match resource {
            mdl_preview::material::Resource::Measurement { path, .. }
            | mdl_preview::material::Resource::Profile { path } =>
                path == mdl_preview::resources::INVALID,
            _ => true,
        }),
        "{:?}",
        material.resources()
    );
    let rendered = render(
        &gpu(),
        material,
        &settings(Environment::studio(), 2),
        |_| {},
    )
    .unwrap();
    assert!(rendered.pixels.iter().flatten().all(|v| v.is_finite()));
    // The ball neither scatters nor emits: what the camera sees in front
    // of the studio is black.
    let middle = rendered.pixels[(SIZE / 2 * SIZE + SIZE / 2) as usize];
    assert_eq!(middle, [0.0; 3], "{middle:?}");
    std::fs::remove_dir_all(&folder).unwrap();
}
