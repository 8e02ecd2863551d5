//! Importance sampling of the environment map is unbiased: with next-event
//! estimation (the map's distributions, combined with BSDF sampling by
//! MIS) the image converges to what BSDF sampling alone gives, region by
//! region, for the studio sky, turned or not.

use mdl_preview::builtins::builtin;
use mdl_preview::environment::EnvironmentMap;
use mdl_preview::render::{Environment, Gpu, Ground, RenderSettings, Shape, View, render};

fn region_means(name: &str, next_event_estimation: bool, rotation: f32, spp: u32) -> Vec<[f64; 3]> {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let settings = RenderSettings {
        shape: Shape::Sphere,
        camera: None,
        view: View::Beauty,
        width: 32,
        height: 32,
        samples_per_pixel: spp,
        max_depth: 16,
        environment: Environment::Map {
            map: EnvironmentMap::studio(128, 64),
            intensity: 1.0,
            rotation,
        },
        ground: Ground::None,
        firefly_clamp: None,
        next_event_estimation,
        seed: 3,
    };
    let rendered = render(&gpu, &builtin(name).unwrap(), &settings, |_| {}).unwrap();
    assert_eq!(rendered.counts.accounted(), rendered.counts.started);
    let mut means = vec![[0.0f64; 3]; 4];
    for y in 0..32usize {
        for x in 0..32usize {
            let region = (y / 16) * 2 + x / 16;
            let pixel = rendered.pixels[y * 32 + x];
            for (mean, value) in means[region].iter_mut().zip(pixel) {
                *mean += value as f64 / 256.0;
            }
        }
    }
    means
}

fn agree(name: &str, rotation: f32) {
    let with = region_means(name, true, rotation, 256);
    let without = region_means(name, false, rotation, 2048);
    for (region, (a, b)) in with.iter().zip(&without).enumerate() {
        for c in 0..3 {
            let tolerance = 0.03 * b[c].max(0.05);
            assert!(
                (a[c] - b[c]).abs() < tolerance,
                "{name}, rotation {rotation}: region {region} channel {c}: {} with NEE, {} without",
                a[c],
                b[c]
            );
        }
    }
}

#[test]
fn a_diffuse_sphere_under_the_studio_sky_converges_with_and_without_light_sampling() {
    agree("diffuse", 0.0);
    agree("diffuse", 2.0);
}

#[test]
fn a_glossy_sphere_converges_with_and_without_light_sampling() {
    agree("ggx", 0.0);
}

/// A map larger than the GPU binds (4096x2048 is 128 MiB packed, over
/// lavapipe's limit) is used at a lower resolution, with a note, and
/// lights the sphere as a map of that resolution does; where the GPU binds
/// it, it is used as it is.
#[test]
fn a_map_larger_than_the_gpu_binds_is_used_at_a_lower_resolution() {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let large = EnvironmentMap::studio(4096, 2048);
    let limits = gpu.device.limits();
    let largest = limits
        .max_storage_buffer_binding_size
        .min(limits.max_buffer_size);
    let settings = |map: EnvironmentMap| RenderSettings {
        shape: Shape::Sphere,
        camera: None,
        view: View::Beauty,
        width: 16,
        height: 16,
        samples_per_pixel: 64,
        max_depth: 8,
        environment: Environment::Map {
            map,
            intensity: 1.0,
            rotation: 0.0,
        },
        ground: Ground::None,
        firefly_clamp: None,
        next_event_estimation: true,
        seed: 9,
    };
    let material = builtin("diffuse").unwrap();
    let rendered = render(&gpu, &material, &settings(large.clone()), |_| {}).unwrap();
    if large.packed_bytes() <= largest {
        assert!(rendered.notes.is_empty(), "{:?}", rendered.notes);
        return;
    }
    let smaller = large.fitted(largest).unwrap();
    assert_eq!(rendered.notes.len(), 1);
    assert!(
        rendered.notes[0].contains(&format!(
            "4096x2048 is more than this GPU ({}) binds: it is used at {}x{}",
            gpu.adapter.name, smaller.width, smaller.height
        )),
        "{:?}",
        rendered.notes
    );
    let direct = render(&gpu, &material, &settings(smaller), |_| {}).unwrap();
    assert_eq!(rendered.pixels, direct.pixels);
}
