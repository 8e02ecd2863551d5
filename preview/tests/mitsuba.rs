//! Against Mitsuba 3 (PyPI's `mitsuba==3.9.1`, variant `scalar_rgb`, in the
//! virtual environment that scripts/test.sh makes; `MDL_MITSUBA_PYTHON`
//! names its python): the sphere on the grey ground under a uniform
//! environment of radiance 1, rendered by the preview (on the GPU;
//! lavapipe without one) and by scripts/mitsuba_reference.py, agree on
//! the means of 4x4 image regions and on the image's RMSE. The materials
//! are the ones that map exactly (docs/preview.md): Lambert, a GGX
//! conductor with no Fresnel loss, and a smooth dielectric. Without the
//! ground the lossless ones would vanish (the furnace); with it the sphere
//! shows the plane's reflection and refraction, and the plane the
//! sphere's shadow.

use mdl_preview::material::Material;
use mdl_preview::render::{Gpu, render};

#[path = "common/mitsuba_scenes.rs"]
mod mitsuba_scenes;
use mitsuba_scenes::{
    DIFFUSE, GGX, GLASS, MEDIUM, ROUGH_GLASS, SIZE, mitsuba_command, read_mitsuba_image,
    sphere_settings,
};

/// The preview's samples per pixel (lavapipe's time bounds it).
const OURS_SPP: u32 = 512;
/// Mitsuba's (scalar_rgb renders 64x64 at 1,024 in about 1 s).
const MITSUBA_SPP: u32 = 2048;
/// The largest relative difference of a region's mean, per channel
/// (measured: 0.35 % at most, see docs/preview.md).
const REGION_TOLERANCE: f64 = 0.01;
/// The largest RMSE over pixels and channels (measured: 0.0093 at most,
/// which is the noise of 512 samples per pixel: Mitsuba against itself at
/// 512 and 2,048 gives the same figures).
const RMSE_BOUND: f64 = 0.015;

/// What a comparison measured.
#[derive(Debug)]
struct Figures {
    /// The largest relative difference of a region's channel mean.
    worst_region: f64,
    /// The root mean square of the per-pixel, per-channel differences.
    rmse: f64,
}

fn python() -> String {
    std::env::var("MDL_MITSUBA_PYTHON").unwrap_or_else(|_| {
        panic!(
            "MDL_MITSUBA_PYTHON is not set: it names the python of a virtual environment with \
             mitsuba==3.9.1 installed (scripts/test.sh makes one in \
             $HOME/.cache/mdl-lsp-tools/mitsuba-venv and sets it)"
        )
    })
}

/// Mitsuba's render of the scene with `material` (a name that
/// scripts/mitsuba_reference.py knows).
fn mitsuba(material: &str, ground: bool) -> Vec<[f32; 3]> {
    let out = std::env::temp_dir().join(format!(
        "mdl-preview-mitsuba-{}-{material}-{ground}-{:?}.bin",
        std::process::id(),
        std::thread::current().id()
    ));
    let python = python();
    let status = mitsuba_command(&python, material, &out, MITSUBA_SPP, ground)
        .status()
        .unwrap_or_else(|error| panic!("cannot run {python}: {error}"));
    assert!(
        status.success(),
        "mitsuba_reference.py {material} failed: {status}"
    );
    let bytes = std::fs::read(&out).unwrap();
    let _ = std::fs::remove_file(&out);
    read_mitsuba_image(&bytes)
}

/// The preview's render of the same scene.
fn ours(material: &str, ground: bool) -> Vec<[f32; 3]> {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let material = Material::from_json(material).unwrap();
    let settings = sphere_settings(OURS_SPP, ground, 11);
    let rendered = render(&gpu, &material, &settings, |_| {}).unwrap();
    assert_eq!(rendered.counts.accounted(), rendered.counts.started);
    rendered.pixels
}

fn compare(ours: &[[f32; 3]], reference: &[[f32; 3]]) -> Figures {
    let mut worst_region = 0.0f64;
    for region_y in 0..4 {
        for region_x in 0..4 {
            let mut ours_sum = [0.0f64; 3];
            let mut reference_sum = [0.0f64; 3];
            for y in region_y * 16..(region_y + 1) * 16 {
                for x in region_x * 16..(region_x + 1) * 16 {
                    let i = (y * SIZE + x) as usize;
                    for channel in 0..3 {
                        ours_sum[channel] += ours[i][channel] as f64;
                        reference_sum[channel] += reference[i][channel] as f64;
                    }
                }
            }
            for (a, b) in ours_sum.iter().zip(&reference_sum) {
                worst_region = worst_region.max((a - b).abs() / b);
            }
        }
    }
    let squares: f64 = ours
        .iter()
        .zip(reference)
        .flat_map(|(a, b)| (0..3).map(move |c| (a[c] as f64 - b[c] as f64).powi(2)))
        .sum();
    let rmse = (squares / (ours.len() * 3) as f64).sqrt();
    Figures { worst_region, rmse }
}

/// Renders both, prints the figures and checks them against the
/// tolerances: the region means within `REGION_TOLERANCE` and the RMSE
/// under `RMSE_BOUND`.
fn agrees(name: &str, ours_json: &str, mitsuba_name: &str, ground: bool) -> Result<(), String> {
    agrees_within(
        name,
        ours_json,
        mitsuba_name,
        ground,
        REGION_TOLERANCE,
        RMSE_BOUND,
    )
}

fn agrees_within(
    name: &str,
    ours_json: &str,
    mitsuba_name: &str,
    ground: bool,
    region_tolerance: f64,
    rmse_bound: f64,
) -> Result<(), String> {
    let figures = compare(&ours(ours_json, ground), &mitsuba(mitsuba_name, ground));
    let scene = if ground { "on the ground" } else { "alone" };
    eprintln!("{name} against Mitsuba's {mitsuba_name}, {scene}: {figures:?}");
    if figures.worst_region > region_tolerance || figures.rmse > rmse_bound {
        return Err(format!(
            "{name} against Mitsuba's {mitsuba_name}, {scene}: {figures:?}, tolerances: \
             regions {region_tolerance}, RMSE {rmse_bound}"
        ));
    }
    Ok(())
}

#[test]
fn a_diffuse_sphere_matches_mitsuba() {
    agrees("diffuse", DIFFUSE, "diffuse", true).unwrap();
}

#[test]
fn a_rough_ggx_conductor_matches_mitsuba() {
    agrees("ggx", GGX, "ggx", true).unwrap();
}

/// Alone in the uniform environment the conductor shows its directional
/// albedo (the energy single scattering loses grows towards the rim).
#[test]
fn a_rough_ggx_conductor_alone_matches_mitsuba() {
    agrees("ggx", GGX, "ggx", false).unwrap();
}

#[test]
fn a_smooth_dielectric_matches_mitsuba() {
    agrees("glass", GLASS, "glass", true).unwrap();
}

/// Microfacet transmission (21.1.3, `scatter_reflect_transmit`): the
/// radiance factor (eta_o/eta_i)^2 that Mitsuba applies at each
/// refraction cancels between entering and leaving the closed sphere.
#[test]
fn a_rough_dielectric_matches_mitsuba() {
    agrees("rough glass", ROUGH_GLASS, "rough-glass", true).unwrap();
}

/// Alone in the uniform environment: the medium's absorption shows, and
/// its scattering (light leaving the glass in other directions than it
/// entered) shapes it. Paths through a scattering medium inside glass are
/// the noisiest of all (no next-event estimation through the refracting
/// surface), hence wider bounds: see docs/preview.md.
#[test]
fn a_scattering_medium_matches_mitsuba() {
    agrees_within("medium", MEDIUM, "medium", false, 0.03, 0.1).unwrap();
    // Without its scattering (the same absorption alone) it is not
    // Mitsuba's medium.
    let absorbing = MEDIUM.replace("[0.4, 0.8, 1.6]", "[0.0, 0.0, 0.0]");
    assert!(agrees_within("absorbing only", &absorbing, "medium", false, 0.03, 0.1).is_err());
}

/// The comparison can fail: glass that lets 80 % through is not Mitsuba's
/// clear glass, a conductor of roughness 0.2 is not one of 0.3, and a
/// diffuse red of 0.78 is not one of 0.8.
#[test]
fn wrong_materials_fail_the_comparison() {
    let tinted = GLASS.replace(r#""tint": 1.0"#, r#""tint": 0.8"#);
    assert!(agrees("glass tinted 0.8", &tinted, "glass", true).is_err());
    let smoother = GGX.replace(r#""roughness_u": 0.3"#, r#""roughness_u": 0.2"#);
    assert!(agrees("ggx of roughness 0.2", &smoother, "ggx", true).is_err());
    let darker = DIFFUSE.replace("[0.8, 0.4, 0.2]", "[0.78, 0.4, 0.2]");
    assert!(agrees("diffuse of red 0.78", &darker, "diffuse", true).is_err());
}
