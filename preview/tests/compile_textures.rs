//! Textures of MDL materials (section 20.3): a generated image with known
//! halves, loaded from a module's folder as `--mdl` loads it, looked up by
//! the compiled material on the GPU (lavapipe without one) at texture
//! coordinates of each half, for each gamma mode, wrap mode and crop; and
//! a texture that is not found is invalid, with a warning. The halves
//! also show on their sides of the rendered sphere.

use std::path::{Path, PathBuf};

use mdl_preview::compile::Compiled;
use mdl_preview::material::{Bsdf, Input};
use mdl_preview::mdl_source::{LoadError, MdlSource, load};
use mdl_preview::render::Gpu;

/// The left half of the image (u < 0.5) is 8-bit (200, 40, 10), the right
/// half (10, 90, 220); the top row of the right half is white, so that
/// rows are told apart: MDL's v runs up from the image's bottom.
const LEFT: [u8; 3] = [200, 40, 10];
const RIGHT: [u8; 3] = [10, 90, 220];

fn folder(test: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("mdl-preview-texture-{test}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let image = image::RgbImage::from_fn(8, 4, |x, y| {
        if x < 4 {
            image::Rgb(LEFT)
        } else if y == 0 {
            image::Rgb([255; 3])
        } else {
            image::Rgb(RIGHT)
        }
    });
    image.save(dir.join("halves.png")).unwrap();
    dir
}

/// Compiles the material `m` of a module in `dir` whose tint is `tint`.
fn compile_in(dir: &Path, tint: &str) -> (Compiled, String) {
    let module = dir.join("m.mdl");
    std::fs::write(
        &module,
        format!(
            "mdl 1.4;\nimport ::df::*;\nimport ::tex::*;\nimport ::state::*;\n\
             export material m() = material(surface: material_surface(\
                 scattering: df::diffuse_reflection_bsdf(tint: {tint})));\n"
        ),
    )
    .unwrap();
    let source = MdlSource {
        include: Vec::new(),
        module: module.display().to_string(),
        name: Some("m".to_string()),
    };
    match load(&source) {
        Ok(loaded) => (loaded.compiled, loaded.warnings),
        Err(LoadError::Compile(errors) | LoadError::Workspace(errors)) => {
            panic!("{tint} does not compile:\n{errors}")
        }
    }
}

fn tint_function(compiled: &Compiled) -> String {
    let Bsdf::DiffuseReflection { tint, .. } = &compiled.material.surface.scattering else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    match tint {
        Input::Function { function } => function.clone(),
        other => panic!("the tint is not a function: {other:?}"),
    }
}

/// The tint at texture coordinates `(u, v)`.
fn tint_at(gpu: &Gpu, compiled: &Compiled, points: &[[f32; 2]]) -> Vec<[f32; 3]> {
    let points: Vec<[f32; 3]> = points.iter().map(|[u, v]| [*u, *v, 0.0]).collect();
    mdl_preview::probe::evaluate_function(
        gpu,
        &compiled.material,
        &tint_function(compiled),
        &points,
    )
    .unwrap()
}

fn srgb(value: u8) -> f32 {
    mdl_preview::texture::srgb_to_linear(f32::from(value) / 255.0)
}

fn close(actual: [f32; 3], expected: [f32; 3]) -> bool {
    actual
        .iter()
        .zip(expected)
        .all(|(a, e)| (a - e).abs() < 1e-4)
}

const LOOKUP: &str = "tex::lookup_color(texture_2d(\"halves.png\"GAMMA), float2(state::texture_coordinate(0).x, state::texture_coordinate(0).y)WRAP)";

#[test]
fn the_halves_show_on_their_sides_in_each_gamma_mode() {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let dir = folder("gamma");
    // Texel centres: the left half's and the right half's, below the top row.
    let points = [[0.25, 0.5], [0.75, 0.5], [0.8125, 0.875]];
    for (gamma, decode) in [
        ("", srgb as fn(u8) -> f32),
        (", tex::gamma_srgb", srgb),
        (", tex::gamma_linear", |v| f32::from(v) / 255.0),
    ] {
        let tint = LOOKUP.replace("GAMMA", gamma).replace("WRAP", "");
        let (compiled, warnings) = compile_in(&dir, &tint);
        assert!(warnings.is_empty(), "{warnings}");
        assert_eq!(compiled.material.textures.len(), 1);
        let values = tint_at(&gpu, &compiled, &points);
        let left = LEFT.map(decode);
        let right = RIGHT.map(decode);
        assert!(
            close(values[0], left),
            "{gamma}: left {:?}, expected {left:?}",
            values[0]
        );
        assert!(
            close(values[1], right),
            "{gamma}: right {:?}, expected {right:?}",
            values[1]
        );
        // The image's top row is at v = 1.
        assert!(close(values[2], [1.0; 3]), "{gamma}: top {:?}", values[2]);
    }
}

/// The halves on the rendered sphere: in the white furnace a diffuse
/// sphere shows its tint, and the tint looks the image up at
/// `(2u - 1, v)`, so that the front of the sphere (u from 0.5 at its left
/// edge to 1 at its right, seen from the camera) spans the whole image:
/// its left part shows the left half, its right part the right half, in
/// each gamma mode.
#[test]
fn the_halves_show_on_their_sides_of_the_rendered_sphere() {
    use mdl_preview::render::{Environment, Ground, RenderSettings, Shape, render};
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let dir = folder("sphere");
    const SIZE: u32 = 48;
    let settings = RenderSettings {
        shape: Shape::Sphere,
        camera: None,
        view: Default::default(),
        width: SIZE,
        height: SIZE,
        samples_per_pixel: 4,
        max_depth: RenderSettings::default().max_depth,
        environment: Environment::Uniform([1.0; 3]),
        ground: Ground::None,
        firefly_clamp: None,
        next_event_estimation: true,
        seed: 3,
    };
    for (gamma, decode) in [
        ("", srgb as fn(u8) -> f32),
        (", tex::gamma_srgb", srgb),
        (", tex::gamma_linear", |v| f32::from(v) / 255.0),
    ] {
        let tint = format!(
            "tex::lookup_color(texture_2d(\"halves.png\"{gamma}), \
             float2(2.0 * state::texture_coordinate(0).x - 1.0, 0.5))"
        );
        let (compiled, warnings) = compile_in(&dir, &tint);
        assert!(warnings.is_empty(), "{warnings}");
        let image = render(&gpu, &compiled.material, &settings, |_| {}).unwrap();
        let pixel = |x: u32| image.pixels[((SIZE / 2) * SIZE + x) as usize];
        let (left, right) = (pixel(SIZE * 3 / 10), pixel(SIZE * 7 / 10));
        let near = |actual: [f32; 3], expected: [f32; 3]| {
            actual
                .iter()
                .zip(expected)
                .all(|(a, e)| (a - e).abs() < 0.02)
        };
        let (want_left, want_right) = (LEFT.map(decode), RIGHT.map(decode));
        assert!(
            near(left, want_left),
            "{gamma}: the sphere's left shows {left:?}, not {want_left:?}"
        );
        assert!(
            near(right, want_right),
            "{gamma}: the sphere's right shows {right:?}, not {want_right:?}"
        );
    }
}

#[test]
fn wrap_modes_and_crops_follow_section_20_3() {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let dir = folder("wrap");
    let left = LEFT.map(srgb);
    let right = RIGHT.map(srgb);
    let lookup = |wrap: &str| LOOKUP.replace("GAMMA", "").replace("WRAP", wrap);
    // Repeat: u = 1.25 is u = 0.25; clamp: the edge texel; clip: 0
    // outside the unit square; mirrored repeat: u = 1.25 is u = 0.75.
    for (wrap, expected) in [
        (", tex::wrap_repeat, tex::wrap_repeat", left),
        (", tex::wrap_clamp, tex::wrap_clamp", right),
        (", tex::wrap_clip, tex::wrap_clip", [0.0; 3]),
        (", tex::wrap_mirrored_repeat, tex::wrap_repeat", right),
    ] {
        let (compiled, _) = compile_in(&dir, &lookup(wrap));
        let value = tint_at(&gpu, &compiled, &[[1.25, 0.5]])[0];
        assert!(
            close(value, expected),
            "{wrap}: {value:?}, expected {expected:?}"
        );
    }
    // A crop to the right half maps all of u to it.
    let (compiled, _) = compile_in(&dir, &lookup(", crop_u: float2(0.5, 1.0)"));
    let value = tint_at(&gpu, &compiled, &[[0.25, 0.5]])[0];
    assert!(close(value, right), "crop: {value:?}");
}

#[test]
fn a_texture_that_is_not_found_is_invalid_with_a_warning() {
    let dir = folder("missing");
    let tint = "tex::texture_isvalid(texture_2d(\"gone.png\")) ? color(1.0) : \
                tex::lookup_color(texture_2d(\"gone.png\"), float2(state::texture_coordinate(0).x, 0.5)) + color(0.25)";
    let (compiled, warnings) = compile_in(&dir, tint);
    assert!(warnings.contains("gone.png"), "{warnings}");
    assert!(compiled.material.textures.is_empty());
    // Invalid: the lookup is 0, so the tint is the constant 0.25.
    let Bsdf::DiffuseReflection { tint, .. } = &compiled.material.surface.scattering else {
        panic!("{:?}", compiled.material.surface.scattering);
    };
    assert_eq!(
        tint,
        &Input::Constant(mdl_preview::material::Value::Color([0.25; 3]))
    );
}

/// Solid 8-bit images: each tile of the tilesets below its own colour.
const TILE_COLOURS: [[u8; 3]; 3] = [[250, 20, 20], [20, 250, 20], [20, 20, 250]];

fn solid(dir: &Path, name: &str, colour: [u8; 3], width: u32) {
    image::RgbImage::from_pixel(width, 4, image::Rgb(colour))
        .save(dir.join(name))
        .unwrap();
}

#[test]
fn uv_tilesets_select_the_tile_of_each_coordinate() {
    // Sections 2.3 and 20.3: `floor(coord)` selects the tile, the
    // fraction is looked up in it, the wrap modes are ignored, a tile that
    // does not exist reads 0; `width` and `texel` take the tile. A frame
    // sequence marker (MDL 1.7) stands for the first frame.
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let dir = folder("tiles");
    let [a, b, c] = TILE_COLOURS;
    for (name, colour, width) in [
        ("udim1001.png", a, 4),
        ("udim1002.png", b, 8),
        ("udim1011.png", c, 4),
        ("zero_u0_v0.png", a, 4),
        ("zero_u01_v00.png", b, 4),
        ("one_u1_v1.png", a, 4),
        ("one_u2_v1.png", b, 4),
        ("seq.00.1001.png", a, 4),
        ("seq.01.1001.png", c, 4),
    ] {
        solid(&dir, name, colour, width);
    }
    let [a, b, c] = TILE_COLOURS.map(|colour| colour.map(srgb));
    let coordinate = "float2(state::texture_coordinate(0).x, state::texture_coordinate(0).y)";
    let lookup = |path: &str, wrap: &str| {
        format!("tex::lookup_color(texture_2d(\"{path}\"), {coordinate}{wrap})")
    };
    let (compiled, warnings) = compile_in(
        &dir,
        &lookup("udim<UDIM>.png", ", tex::wrap_clip, tex::wrap_clip"),
    );
    assert!(warnings.is_empty(), "{warnings}");
    assert_eq!(compiled.material.textures[0].tiles.len(), 3);
    let values = tint_at(
        &gpu,
        &compiled,
        &[[0.5, 0.5], [1.5, 0.25], [0.5, 1.5], [1.5, 1.5], [-0.5, 0.5]],
    );
    for (value, expected) in values.iter().zip([a, b, c, [0.0; 3], [0.0; 3]]) {
        assert!(close(*value, expected), "{values:?}");
    }
    for (path, expected) in [
        ("zero<UVTILE0>.png", [a, b]),
        ("one<UVTILE1>.png", [a, b]),
        ("seq.<##>.<UDIM>.png", [a, [0.0; 3]]),
    ] {
        let (compiled, warnings) = compile_in(&dir, &lookup(path, ""));
        assert!(warnings.is_empty(), "{path}: {warnings}");
        let values = tint_at(&gpu, &compiled, &[[0.5, 0.5], [1.5, 0.5]]);
        for (value, expected) in values.iter().zip(expected) {
            assert!(close(*value, expected), "{path}: {values:?}");
        }
    }
    // The second tile is 8 texels wide; a tile that does not exist, 0.
    let sizes = "color(float(tex::width(texture_2d(\"udim<UDIM>.png\"), int2(1, 0))), \
                 float(tex::width(texture_2d(\"udim<UDIM>.png\"), int2(5, 5))), \
                 float(tex::height(texture_2d(\"udim<UDIM>.png\"), int2(0, 1)))) \
                 + tex::texel_color(texture_2d(\"udim<UDIM>.png\"), int2(1, 1), int2(1, 0))";
    let (compiled, _) = compile_in(&dir, sizes);
    let value = tint_at(&gpu, &compiled, &[[0.5, 0.5]])[0];
    let expected = [8.0 + b[0], b[1], 4.0 + b[2]];
    assert!(close(value, expected), "{value:?}, expected {expected:?}");
}
