//! The materials of the comparison scenes with Mitsuba 3, each the preview's
//! JSON form of the material that scripts/mitsuba_reference.py names: used
//! by preview/tests/mitsuba.rs and preview/examples/convergence.rs.

// Each includer uses a part.
#![allow(dead_code)]

use std::path::Path;
use std::process::Command;

use mdl_preview::render::{Environment, Ground, RenderSettings, Shape};

/// The comparison images' width and height.
pub const SIZE: u32 = 64;
/// The preview's depth (scattering events) in the comparisons.
pub const MAX_DEPTH: u32 = 64;

/// The preview's settings of a comparison scene: the sphere in the uniform
/// white environment, on the plain ground or alone.
pub fn sphere_settings(spp: u32, ground: bool, seed: u32) -> RenderSettings {
    RenderSettings {
        shape: Shape::Sphere,
        camera: None,
        view: Default::default(),
        width: SIZE,
        height: SIZE,
        samples_per_pixel: spp,
        max_depth: MAX_DEPTH,
        environment: Environment::Uniform([1.0; 3]),
        ground: if ground { Ground::Plain } else { Ground::None },
        firefly_clamp: None,
        next_event_estimation: true,
        seed,
    }
}

/// scripts/mitsuba_reference.py run by `python` on a comparison scene,
/// writing to `out`; the caller adds what else it needs.
pub fn mitsuba_command(
    python: &str,
    material: &str,
    out: &Path,
    spp: u32,
    ground: bool,
) -> Command {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scripts/mitsuba_reference.py");
    let mut command = Command::new(python);
    command
        .arg(script)
        .arg(material)
        .arg(out)
        .args(["--size", &SIZE.to_string()])
        .args(["--spp", &spp.to_string()])
        .args(["--max-depth", &MAX_DEPTH.to_string()])
        .arg(if ground { "--ground" } else { "--no-ground" });
    command
}

/// The image the script wrote: width, height, then linear RGB floats.
pub fn read_mitsuba_image(bytes: &[u8]) -> Vec<[f32; 3]> {
    let word = |i: usize| u32::from_le_bytes(bytes[4 * i..4 * i + 4].try_into().unwrap());
    assert_eq!((word(0), word(1)), (SIZE, SIZE), "Mitsuba's image size");
    let floats: Vec<f32> = bytes[8..]
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect();
    assert_eq!(floats.len(), (SIZE * SIZE * 3) as usize);
    floats.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

pub const DIFFUSE: &str = r#"{"surface": {"scattering":
    {"kind": "diffuse_reflection", "tint": [0.8, 0.4, 0.2]}}}"#;
pub const GGX: &str = r#"{"surface": {"scattering":
    {"kind": "microfacet_ggx_smith", "tint": [0.95, 0.64, 0.54], "roughness_u": 0.3}}}"#;
pub const GLASS: &str = r#"{"ior": 1.5, "surface": {"scattering":
    {"kind": "specular", "tint": 1.0, "mode": "scatter_reflect_transmit"}}}"#;
pub const ROUGH_GLASS: &str = r#"{"ior": 1.5, "surface": {"scattering":
    {"kind": "microfacet_ggx_smith", "tint": 1.0, "roughness_u": 0.2,
     "mode": "scatter_reflect_transmit"}}}"#;

/// A scattering medium inside the glass (13.1 `material_volume`, 21.3
/// `anisotropic_vdf`): coloured coefficients, forward scattering.
pub const MEDIUM: &str = r#"{"ior": 1.5, "surface": {"scattering":
    {"kind": "specular", "tint": 1.0, "mode": "scatter_reflect_transmit"}},
    "volume": {"absorption_coefficient": [0.05, 0.1, 0.2],
               "scattering_coefficient": [0.4, 0.8, 1.6],
               "scattering": {"directional_bias": 0.4}}}"#;

/// Each scene: its name, the preview's material, Mitsuba's material and
/// whether the ground is in it (as the tests compare them).
pub const SCENES: [(&str, &str, &str, bool); 5] = [
    ("diffuse", DIFFUSE, "diffuse", true),
    ("ggx", GGX, "ggx", true),
    ("glass", GLASS, "glass", true),
    ("rough glass", ROUGH_GLASS, "rough-glass", true),
    ("medium", MEDIUM, "medium", false),
];
