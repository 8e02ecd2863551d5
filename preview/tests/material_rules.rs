//! The rules of the material struct (MDL 1.4 section 13.1) as the
//! renderer applies them, each measured at the centre of the image: Beer-
//! Lambert absorption inside a closed object, the backface of a
//! thin-walled surface, and emission in both intensity modes.

use mdl_preview::material::Material;
use mdl_preview::render::{Environment, Gpu, Ground, RenderSettings, Shape, View, render};

/// The mean of the centre 4x4 pixels of a 32x32 render of the sphere.
fn centre(material: &str, environment: [f32; 3], spp: u32) -> [f64; 3] {
    centre_clamped(material, environment, spp, None)
}

fn centre_clamped(material: &str, environment: [f32; 3], spp: u32, clamp: Option<f32>) -> [f64; 3] {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let material = Material::from_json(material).unwrap();
    let settings = RenderSettings {
        shape: Shape::Sphere,
        camera: None,
        view: View::Beauty,
        width: 32,
        height: 32,
        samples_per_pixel: spp,
        max_depth: 16,
        environment: Environment::Uniform(environment),
        ground: Ground::None,
        firefly_clamp: clamp,
        next_event_estimation: true,
        seed: 11,
    };
    let rendered = render(&gpu, &material, &settings, |_| {}).unwrap();
    assert_eq!(rendered.counts.accounted(), rendered.counts.started);
    let mut sum = [0.0f64; 3];
    for y in 14..18 {
        for x in 14..18 {
            let pixel = rendered.pixels[y * 32 + x];
            for (total, value) in sum.iter_mut().zip(pixel) {
                *total += value as f64 / 16.0;
            }
        }
    }
    sum
}

#[test]
fn light_through_a_closed_object_is_absorbed_by_beer_lambert() {
    // ior 1: the surface neither bends nor reflects, so a ray near the
    // centre travels about 2 units inside and keeps exp(-0.5 * 2).
    let glass = |absorption: f32| {
        format!(
            r#"{{"surface": {{"scattering": {{"kind": "specular", "tint": 1.0, "mode": "scatter_transmit"}}}},
                "ior": 1.0, "volume": {{"absorption_coefficient": {absorption}}}}}"#
        )
    };
    let clear = centre(&glass(0.0), [1.0; 3], 16);
    assert!((clear[1] - 1.0).abs() < 0.005, "{clear:?}");
    let absorbing = centre(&glass(0.5), [1.0; 3], 16);
    // The centre pixels' chords are a little shorter than the diameter.
    let expected = (-0.5f64 * 2.0).exp();
    assert!(
        absorbing[1] > expected && absorbing[1] < expected * 1.03,
        "{absorbing:?}, exp(-1) = {expected}"
    );
    // Colour by channel: absorbing only red leaves green and blue.
    let red = centre(
        &glass(0.0).replace(
            r#""absorption_coefficient": 0"#,
            r#""absorption_coefficient": [2.0, 0.0, 0.0]"#,
        ),
        [1.0; 3],
        16,
    );
    assert!(red[0] < 0.05 && (red[1] - 1.0).abs() < 0.005, "{red:?}");
}

#[test]
fn the_back_of_a_thin_walled_surface_scatters_by_its_backface() {
    // The front passes light straight through (thin-walled transmission);
    // behind it the ray meets the sphere's far side from inside.
    let front = r#"{"kind": "specular", "tint": 1.0, "mode": "scatter_transmit"}"#;
    let without = format!(r#"{{"thin_walled": true, "surface": {{"scattering": {front}}}}}"#);
    let through = centre(&without, [1.0; 3], 8);
    assert!((through[1] - 1.0).abs() < 0.005, "{through:?}");
    let with_black_back = format!(
        r#"{{"thin_walled": true, "surface": {{"scattering": {front}}},
            "backface": {{"scattering": {{"kind": "diffuse_reflection", "tint": 0.0}}}}}}"#
    );
    let blocked = centre(&with_black_back, [1.0; 3], 8);
    assert!(blocked[1] < 0.005, "{blocked:?}");
    // A backface left at its defaults (`bsdf()`, `edf()`) is ignored.
    let with_default_back = format!(
        r#"{{"thin_walled": true, "surface": {{"scattering": {front}}},
            "backface": {{"scattering": {{"kind": "black"}}}}}}"#
    );
    let through = centre(&with_default_back, [1.0; 3], 8);
    assert!((through[1] - 1.0).abs() < 0.005, "{through:?}");
}

/// 13.1's note: the surface's EDF is for the front side only; the back of
/// a thin-walled surface emits only by an EDF of its `backface`.
#[test]
fn only_the_front_emits_unless_the_backface_does_section_13_1() {
    // A clear emitting sheet: the camera's ray passes the front, then the
    // far side's back, into a black environment.
    let pi = std::f64::consts::PI;
    let clear = r#"{"kind": "specular", "tint": 1.0, "mode": "scatter_transmit"}"#;
    let emitting = format!(r#"{{"intensity": {pi}}}"#);
    let front_only = format!(
        r#"{{"thin_walled": true, "surface": {{"scattering": {clear}, "emission": {emitting}}}}}"#
    );
    let lit = centre(&front_only, [0.0; 3], 4);
    assert!((lit[1] - 1.0).abs() < 1e-3, "{lit:?}");
    let both = format!(
        r#"{{"thin_walled": true, "surface": {{"scattering": {clear}, "emission": {emitting}}},
            "backface": {{"scattering": {clear}, "emission": {emitting}}}}}"#
    );
    let lit = centre(&both, [0.0; 3], 4);
    assert!((lit[1] - 2.0).abs() < 2e-3, "{lit:?}");
    // In power mode each side divides by the area: the back's own mode.
    let power_back = format!(
        r#"{{"thin_walled": true, "surface": {{"scattering": {clear}, "emission": {emitting}}},
            "backface": {{"scattering": {clear},
                "emission": {{"intensity": {}, "mode": "intensity_power"}}}}}}"#,
        4.0 * pi * pi
    );
    let lit = centre(&power_back, [0.0; 3], 4);
    assert!((lit[1] - 2.0).abs() < 2e-3, "{lit:?}");
    // Not thin-walled: nothing emits into the volume.
    let closed =
        format!(r#"{{"surface": {{"scattering": {clear}, "emission": {emitting}}}, "ior": 1.0}}"#);
    let lit = centre(&closed, [0.0; 3], 4);
    assert!((lit[1] - 1.0).abs() < 1e-3, "{lit:?}");
}

#[test]
fn emission_in_both_intensity_modes() {
    // A black sphere that emits: radiant exitance pi gives radiance 1;
    // power 4 pi * pi over the sphere's area 4 pi gives the same.
    let pi = std::f64::consts::PI;
    let exitance = format!(
        r#"{{"surface": {{"scattering": {{"kind": "black"}}, "emission": {{"intensity": {pi}}}}}}}"#
    );
    let lit = centre(&exitance, [0.0; 3], 4);
    assert!((lit[1] - 1.0).abs() < 1e-3, "{lit:?}");
    let power = format!(
        r#"{{"surface": {{"scattering": {{"kind": "black"}},
            "emission": {{"intensity": {}, "mode": "intensity_power"}}}}}}"#,
        4.0 * pi * pi
    );
    let lit = centre(&power, [0.0; 3], 4);
    assert!((lit[1] - 1.0).abs() < 1e-3, "{lit:?}");
}

/// A sample whose radiance is NaN (here a material function's square
/// root of a negative number) is left out of its pixel and counted, not
/// accumulated into a pixel that would stay NaN until the render restarts,
/// nor counted in as black: the sphere emits radiance 1 on one side of
/// x = 0.1 and NaN on the other, in a white environment, so every pixel
/// is 1 where any of its samples is finite and 0 where none is.
#[test]
fn samples_that_are_not_finite_are_left_out_and_counted() {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let material = Material::from_json(
        r#"{"surface": {"scattering": {"kind": "black"},
              "emission": {"intensity": {"function": "half_broken"}}},
            "functions": [{"name": "half_broken", "returns": "float",
              "body": "if state.position.x < 0.1 { return 3.14159265; }\nreturn sqrt(state.position.x - 10.0);"}]}"#,
    )
    .unwrap();
    let settings = RenderSettings {
        shape: Shape::Sphere,
        camera: None,
        view: View::Beauty,
        width: 32,
        height: 32,
        samples_per_pixel: 32,
        max_depth: 4,
        environment: Environment::Uniform([1.0; 3]),
        ground: Ground::None,
        firefly_clamp: None,
        next_event_estimation: true,
        seed: 3,
    };
    let rendered = render(&gpu, &material, &settings, |_| {}).unwrap();
    let counts = rendered.counts;
    assert_eq!(counts.accounted(), counts.started);
    assert!(
        counts.non_finite > 0 && counts.non_finite < counts.started / 2,
        "{counts:?}"
    );
    let (mut lit, mut empty) = (0, 0);
    for (index, pixel) in rendered.pixels.iter().enumerate() {
        if (pixel[1] - 1.0).abs() < 1e-3 {
            lit += 1;
        } else if pixel[1] == 0.0 {
            empty += 1;
        } else {
            panic!("pixel {index} is {pixel:?}: a sample that was not finite was counted");
        }
    }
    assert!(lit > 512 && empty > 20, "{lit} lit, {empty} empty");
}

#[test]
fn the_firefly_clamp_limits_each_sample() {
    let pi = std::f64::consts::PI;
    let bright = format!(
        r#"{{"surface": {{"scattering": {{"kind": "black"}}, "emission": {{"intensity": {}}}}}}}"#,
        4.0 * pi
    );
    assert!((centre(&bright, [0.0; 3], 4)[1] - 4.0).abs() < 4e-3);
    let clamped = centre_clamped(&bright, [0.0; 3], 4, Some(0.5));
    assert!((clamped[1] - 0.5).abs() < 1e-3, "{clamped:?}");
}

/// The white furnace with a scattering medium (13.1 `material_volume`,
/// 21.3 `anisotropic_vdf`): clear glass filled with a medium that scatters
/// and does not absorb loses nothing, whatever the colour of its
/// coefficients and the bias of its phase function; every path is
/// accounted for. With absorption it darkens, more where the coefficient
/// is larger.
#[test]
fn a_scattering_medium_conserves_what_it_does_not_absorb_section_13_1() {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let medium = |absorption: [f32; 3], bias: f32, ior: f32| {
        Material::from_json(&format!(
            r#"{{"surface": {{"scattering": {{"kind": "specular", "tint": 1.0, "mode": "scatter_reflect_transmit"}}}},
                "ior": {ior}, "volume": {{"absorption_coefficient": {absorption:?},
                "scattering_coefficient": [1.0, 2.0, 4.0],
                "scattering": {{"directional_bias": {bias}}}}}}}"#
        ))
        .unwrap()
    };
    let settings = RenderSettings {
        shape: Shape::Sphere,
        camera: None,
        view: View::Beauty,
        width: 32,
        height: 32,
        // Coloured media are noisy (spectral MIS over the three channels):
        // 1,024 samples leave about 0.5 % over the centre and 1.5 % over
        // a quarter of it.
        samples_per_pixel: 1024,
        // Paths in an optically thick medium scatter many times before they
        // leave; a low depth limit would end them dark.
        max_depth: 1024,
        environment: Environment::Uniform([1.0; 3]),
        ground: Ground::None,
        firefly_clamp: None,
        next_event_estimation: true,
        seed: 5,
    };
    for (bias, ior) in [(0.0, 1.5), (0.7, 1.5), (-0.5, 1.0)] {
        let rendered = render(&gpu, &medium([0.0; 3], bias, ior), &settings, |_| {}).unwrap();
        assert_eq!(rendered.counts.accounted(), rendered.counts.started);
        assert_eq!(rendered.counts.depth_limit, 0);
        let quarters = quarter_means(&rendered.pixels);
        for (region, mean) in quarters.iter().enumerate() {
            for channel in mean {
                assert!(
                    (channel - 1.0).abs() < 0.025,
                    "bias {bias}, ior {ior}: quarter {region} {mean:?}"
                );
            }
        }
        for c in 0..3 {
            let centre = quarters.iter().map(|q| q[c]).sum::<f64>() / 4.0;
            assert!(
                (centre - 1.0).abs() < 0.01,
                "bias {bias}, ior {ior}: channel {c} {centre}"
            );
        }
    }
    let rendered = render(&gpu, &medium([0.1, 0.2, 0.4], 0.3, 1.5), &settings, |_| {}).unwrap();
    assert_eq!(rendered.counts.accounted(), rendered.counts.started);
    let centre = rendered.pixels[16 * 32 + 16];
    assert!(
        centre[0] < 0.99 && centre[2] < centre[1] && centre[1] < centre[0],
        "{centre:?}"
    );
}

/// The means of the four quarters of a 32 × 32 image's central 16 × 16
/// pixels (all of them on the sphere).
fn quarter_means(pixels: &[[f32; 3]]) -> [[f64; 3]; 4] {
    let mut means = [[0.0f64; 3]; 4];
    for y in 8..24 {
        for x in 8..24 {
            let quarter = (y / 16) * 2 + x / 16;
            for c in 0..3 {
                means[quarter][c] += f64::from(pixels[y * 32 + x][c]) / 64.0;
            }
        }
    }
    means
}
