//! Convergence against Mitsuba 3 on this machine's CPU (docs/benchmarks.md,
//! "Converging"): for each comparison scene of preview/tests/mitsuba.rs
//! (the sphere at 64x64 in the uniform white environment, depth 64), the
//! noise Mitsuba (`scalar_rgb`, scripts/mitsuba_reference.py) has left after
//! 10 s of rendering, and the time the preview (on the GPU adapter it finds:
//! lavapipe on a machine without a GPU) takes to reach as little.
//!
//! The noise of an image is measured without a reference: two renders of
//! the same renderer with other seeds differ by the noise of both, so the
//! RMSE of their difference over sqrt(2) is the RMSE of one against the
//! converged image. (That the two renderers converge to the same image is
//! what preview/tests/mitsuba.rs checks.)
//!
//! `MDL_MITSUBA_PYTHON=... cargo run --release -p mdl-preview --example
//! convergence` (scripts/test.sh makes the Mitsuba environment).

use std::time::Instant;

use mdl_preview::material::Material;
use mdl_preview::render::{Gpu, render};

#[path = "../tests/common/mitsuba_scenes.rs"]
mod mitsuba_scenes;
use mitsuba_scenes::{MAX_DEPTH, SIZE};

/// Mitsuba's rendering time whose noise the preview is to reach.
const MITSUBA_SECONDS: f64 = 10.0;
/// The preview's first, short render, from which the samples it needs
/// are predicted (noise falls as one over the square root of samples).
const PILOT_SPP: u32 = 64;

type Image = Vec<[f32; 3]>;

fn noise(a: &Image, b: &Image) -> f64 {
    let squares: f64 = a
        .iter()
        .zip(b)
        .flat_map(|(a, b)| (0..3).map(move |c| (f64::from(a[c]) - f64::from(b[c])).powi(2)))
        .sum();
    (squares / (a.len() * 3) as f64).sqrt() / std::f64::consts::SQRT_2
}

/// Mitsuba's render and its seconds (the scene loaded, Python started).
fn mitsuba(material: &str, ground: bool, spp: u32, seed: u32) -> (Image, f64) {
    let python = std::env::var("MDL_MITSUBA_PYTHON")
        .expect("MDL_MITSUBA_PYTHON names the python of the Mitsuba environment");
    let out = std::env::temp_dir().join(format!(
        "mdl-convergence-{}-{material}-{seed}.bin",
        std::process::id()
    ));
    let output = mitsuba_scenes::mitsuba_command(&python, material, &out, spp, ground)
        .args(["--seed", &seed.to_string()])
        .arg("--time")
        .output()
        .unwrap_or_else(|error| panic!("cannot run {python}: {error}"));
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let seconds: f64 = String::from_utf8_lossy(&output.stdout)
        .trim()
        .parse()
        .expect("the script prints the render's seconds");
    let bytes = std::fs::read(&out).unwrap();
    let _ = std::fs::remove_file(&out);
    (mitsuba_scenes::read_mitsuba_image(&bytes), seconds)
}

/// The preview's render and its seconds (the integrator's compile included).
fn preview(gpu: &Gpu, material: &Material, ground: bool, spp: u32, seed: u32) -> (Image, f64) {
    let settings = mitsuba_scenes::sphere_settings(spp, ground, seed);
    let started = Instant::now();
    let rendered = render(gpu, material, &settings, |_| {}).expect("the scene renders");
    (rendered.pixels, started.elapsed().as_secs_f64())
}

fn main() {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    println!(
        "{SIZE}x{SIZE}, depth {MAX_DEPTH}; Mitsuba 3 scalar_rgb against the preview on {}",
        gpu.adapter.name
    );
    println!(
        "| scene | Mitsuba spp in {MITSUBA_SECONDS} s | Mitsuba noise | preview spp | preview seconds | preview noise | preview / Mitsuba time |"
    );
    println!("|---|---|---|---|---|---|---|");
    for (name, json, mitsuba_name, ground) in mitsuba_scenes::SCENES {
        let material = Material::from_json(json).expect("the scene's material");
        // Mitsuba's samples in 10 s, from a short render's rate.
        let (_, calibration) = mitsuba(mitsuba_name, ground, 256, 7);
        let mitsuba_spp = ((256.0 * MITSUBA_SECONDS / calibration).round() as u32).max(256);
        let (m1, m1_seconds) = mitsuba(mitsuba_name, ground, mitsuba_spp, 1);
        let (m2, m2_seconds) = mitsuba(mitsuba_name, ground, mitsuba_spp, 2);
        let mitsuba_noise = noise(&m1, &m2);
        let mitsuba_seconds = (m1_seconds + m2_seconds) / 2.0;

        let (p1, _) = preview(&gpu, &material, ground, PILOT_SPP, 1);
        let (p2, _) = preview(&gpu, &material, ground, PILOT_SPP, 2);
        let pilot_noise = noise(&p1, &p2);
        let mut spp = (f64::from(PILOT_SPP) * (pilot_noise / mitsuba_noise).powi(2)).ceil() as u32;
        // Up a quarter until the noise is reached, three times at most.
        let (mut preview_noise, mut preview_seconds) = (f64::INFINITY, 0.0);
        for _ in 0..3 {
            let (a, a_seconds) = preview(&gpu, &material, ground, spp, 3);
            let (b, b_seconds) = preview(&gpu, &material, ground, spp, 4);
            preview_noise = noise(&a, &b);
            preview_seconds = (a_seconds + b_seconds) / 2.0;
            if preview_noise <= mitsuba_noise {
                break;
            }
            spp = spp + spp / 4 + 1;
        }
        println!(
            "| {name} | {mitsuba_spp} ({mitsuba_seconds:.1} s) | {mitsuba_noise:.5} | {spp} | {preview_seconds:.1} | {preview_noise:.5} | {:.2} |",
            preview_seconds / mitsuba_seconds
        );
    }
}
