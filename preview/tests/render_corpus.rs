//! Every exported material of every MDL 1.4 (or older) module of NVIDIA's
//! corpora (`../shared/corpus`, when present) compiles, validates and
//! renders on the shader ball (lavapipe without a GPU): every pixel finite
//! and the ball not black. The 2019 `nvidia::core_definitions` are
//! rendered larger and written beside the SDK's own thumbnails
//! (`core_definitions.<name>.png` in the corpus) into one side-by-side
//! sheet, `target/tmp/thumbnails/core_definitions.png`, for a look.

mod common;

use std::path::{Path, PathBuf};

use mdl_preview::environment::EnvironmentMap;
use mdl_preview::mdl_source::compile_in;
use mdl_preview::output::ToneMap;
use mdl_preview::render::{Environment, Gpu, RenderSettings, Rendered, render};

/// The side of the sheet's thumbnails, and of every other render.
const SHEET_SIZE: u32 = 96;
const SIZE: u32 = 24;

/// The MDL version a module declares (`mdl 1.4;`), as (major, minor).
fn version(text: &str) -> Option<(u32, u32)> {
    let start = text.find("mdl ")?;
    let rest = &text[start + 4..];
    let end = rest.find(';')?;
    let (major, minor) = rest[..end].trim().split_once('.')?;
    Some((major.parse().ok()?, minor.parse().ok()?))
}

/// The mean luminance of the image's middle, where the ball is.
fn middle_luminance(rendered: &Rendered) -> f32 {
    let (w, h) = (rendered.width as usize, rendered.height as usize);
    let mut sum = 0.0;
    let mut count = 0;
    for y in h / 4..3 * h / 4 {
        for x in w / 4..3 * w / 4 {
            let [r, g, b] = rendered.pixels[y * w + x];
            sum += 0.2126 * r + 0.7152 * g + 0.0722 * b;
            count += 1;
        }
    }
    sum / count as f32
}

#[test]
fn every_exported_material_of_the_corpora_renders() {
    let Some(corpus) = common::corpus() else {
        return;
    };
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let sheet_folder = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("thumbnails");
    std::fs::create_dir_all(&sheet_folder).unwrap();
    let settings = |size: u32, spp: u32| RenderSettings {
        width: size,
        height: size,
        samples_per_pixel: spp,
        max_depth: 8,
        environment: Environment::Map {
            map: EnvironmentMap::studio(128, 64),
            intensity: 1.0,
            rotation: 0.0,
        },
        ..Default::default()
    };
    let mut failures = Vec::new();
    let mut sheet = Vec::new();
    let mut rendered_count = 0;
    for version_name in common::VERSIONS {
        let root = corpus.join(version_name);
        let workspace = common::load_root(&root);
        for (file, module, materials) in common::modules(&workspace) {
            if version(workspace.host.file_text(file)).is_none_or(|v| v > (1, 4)) {
                continue;
            }
            let for_sheet =
                version_name == "mdl-sdk-2019" && module == "::nvidia::core_definitions";
            for name in materials {
                let qualified = format!("{version_name} {module}::{name}");
                let started = std::time::Instant::now();
                let loaded = match compile_in(&workspace, file, Some(&name)) {
                    Ok(loaded) => loaded,
                    Err(_) => {
                        failures.push(format!("{qualified}: does not compile"));
                        continue;
                    }
                };
                let (size, spp) = if for_sheet {
                    (SHEET_SIZE, 8)
                } else {
                    (SIZE, 2)
                };
                let rendered = match render(
                    &gpu,
                    &loaded.compiled.material,
                    &settings(size, spp),
                    |_| {},
                ) {
                    Ok(rendered) => rendered,
                    Err(error) => {
                        failures.push(format!("{qualified}: does not render: {error}"));
                        continue;
                    }
                };
                rendered_count += 1;
                eprintln!("{qualified}: {:.1} s", started.elapsed().as_secs_f64());
                if rendered.pixels.iter().flatten().any(|v| !v.is_finite()) {
                    failures.push(format!("{qualified}: a pixel is not finite"));
                }
                let middle = middle_luminance(&rendered);
                if middle.is_nan() || middle < 1e-3 {
                    failures.push(format!("{qualified}: the ball is black ({middle})"));
                }
                if for_sheet {
                    let ours = sheet_folder.join(format!("core_definitions.{name}.png"));
                    mdl_preview::output::write(&rendered, &ours, 0.0, ToneMap::Filmic).unwrap();
                    let sdk = root.join(format!("nvidia/core_definitions.{name}.png"));
                    sheet.push((ours, sdk));
                }
            }
        }
    }
    write_sheet(&sheet, &sheet_folder.join("core_definitions.png"));
    eprintln!(
        "{rendered_count} materials rendered; sheet at {}",
        sheet_folder.display()
    );
    assert!(
        rendered_count > 0,
        "no material of the corpora was rendered"
    );
    assert!(
        failures.is_empty(),
        "{} materials fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// Ours on the left of each pair, the SDK's thumbnail (where it has one)
/// on the right, four pairs a row.
fn write_sheet(pairs: &[(PathBuf, PathBuf)], path: &Path) {
    if pairs.is_empty() {
        return;
    }
    let cell = SHEET_SIZE;
    let per_row = 4u32;
    let rows = (pairs.len() as u32).div_ceil(per_row);
    let mut sheet = image::RgbImage::new(per_row * 2 * cell, rows * cell);
    for (index, (ours, sdk)) in pairs.iter().enumerate() {
        let (column, row) = (index as u32 % per_row, index as u32 / per_row);
        for (side, file) in [ours, sdk].into_iter().enumerate() {
            let Ok(image) = image::open(file) else {
                continue;
            };
            let image = image
                .resize_exact(cell, cell, image::imageops::FilterType::Triangle)
                .into_rgb8();
            let x = (column * 2 + side as u32) * cell;
            image::imageops::replace(&mut sheet, &image, i64::from(x), i64::from(row * cell));
        }
    }
    sheet.save(path).unwrap();
}
