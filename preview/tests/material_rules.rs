//! The rules of the material struct (MDL 1.4 section 13.1) as the
//! renderer applies them, each measured at the centre of the image: Beer-
//! Lambert absorption inside a closed object, the backface of a
//! thin-walled surface, and emission in both intensity modes.

use mdl_preview::material::Material;
use mdl_preview::render::{Environment, Gpu, RenderSettings, Shape, View, render};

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
        ground: false,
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
            "backface": {{"scattering": {{"kind": "black"}}}}}}"#
    );
    let blocked = centre(&with_black_back, [1.0; 3], 8);
    assert!(blocked[1] < 0.005, "{blocked:?}");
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
