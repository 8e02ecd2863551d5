//! `mdl-preview render` as a process: a PNG and a linear EXR of the asked
//! size, and clear errors.

use std::process::Command;

fn preview(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_mdl-preview"))
        .args(args)
        .output()
        .expect("mdl-preview runs")
}

#[test]
fn renders_png_and_exr_of_the_asked_size() {
    let dir = std::env::temp_dir().join(format!("mdl-preview-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("ball.png");
    let output = preview(&[
        "render",
        "--builtin",
        "plastic",
        "--spp",
        "4",
        "--size",
        "40x24",
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let image = image::open(&png).unwrap();
    assert_eq!((image.width(), image.height()), (40, 24));

    // In the furnace, a linear EXR holds 1.0 for the white diffuse sphere.
    let exr = dir.join("furnace.exr");
    let output = preview(&[
        "render",
        "--builtin",
        "furnace-diffuse",
        "--furnace",
        "--spp",
        "64",
        "--size",
        "16x16",
        "--tonemap",
        "none",
        "-o",
        exr.to_str().unwrap(),
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let linear = image::open(&exr).unwrap().into_rgb32f();
    let mean: f32 = linear.pixels().map(|p| p.0[1]).sum::<f32>() / 256.0;
    assert!((mean - 1.0).abs() < 0.02, "{mean}");
}

/// Runs `mdl-preview ARGS`, which must refuse with status 2 and say each
/// of `expected`.
fn refused(args: &[&str], expected: &[&str]) {
    let output = preview(args);
    assert_eq!(output.status.code(), Some(2), "{args:?}");
    let message = String::from_utf8_lossy(&output.stderr);
    for text in expected {
        assert!(message.contains(text), "{message}");
    }
}

#[test]
fn unknown_materials_and_bad_sizes_are_errors() {
    refused(
        &["render", "--builtin", "unobtainium", "-o", "/tmp/x.png"],
        &["no built-in material `unobtainium`", "furnace-glass"],
    );
    refused(
        &[
            "render",
            "--builtin",
            "plastic",
            "--size",
            "0x10",
            "-o",
            "/tmp/x.png",
        ],
        &[],
    );
    refused(
        &[
            "render",
            "--builtin",
            "plastic",
            "--spp",
            "1",
            "--size",
            "4x4",
            "-o",
            "/tmp/x.bmp",
        ],
        &["write .png or .exr"],
    );
    // Checked before rendering: a million samples per pixel would take
    // hours before the error.
    refused(
        &[
            "render",
            "--builtin",
            "plastic",
            "--spp",
            "1000000",
            "-o",
            "/no/such/directory/x.png",
        ],
        &["no directory /no/such/directory"],
    );
    // An image larger than any GPU binds (4 GiB of accumulation, one byte
    // over what Vulkan's 32-bit binding range can say) is an error before any
    // memory is asked for.
    refused(
        &[
            "render",
            "--builtin",
            "plastic",
            "--spp",
            "1",
            "--size",
            "16384x16384",
            "-o",
            "/tmp/x.png",
        ],
        &["an image of 16384x16384 pixels needs 4096.0 MiB"],
    );
    // The furnace's uniform white neither turns nor brightens.
    refused(
        &[
            "render",
            "--builtin",
            "plastic",
            "--furnace",
            "--env-intensity",
            "2",
            "-o",
            "/tmp/x.png",
        ],
        &["cannot be used with"],
    );
}

#[test]
fn thumbnails_renders_every_exported_material_under_the_sdks_names() {
    let dir = std::env::temp_dir().join(format!("mdl-preview-thumbnails-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("swatches.mdl"),
        "mdl 1.4;\nimport ::df::*;\n\
         export material red() = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: color(0.8, 0.05, 0.05))));\n\
         export material blue() = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: color(0.05, 0.05, 0.8))));\n",
    )
    .unwrap();
    let out = dir.join("thumbnails");
    let output = preview(&[
        "thumbnails",
        "-I",
        dir.to_str().unwrap(),
        "--mdl",
        "::swatches",
        "-o",
        out.to_str().unwrap(),
        "--size",
        "32",
        "--spp",
        "4",
    ]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    // The middle of the image is the ball: red in one, blue in the other.
    let middle = |name: &str| {
        let image = image::open(out.join(name)).unwrap().into_rgb8();
        assert_eq!(image.dimensions(), (32, 32));
        let mut sum = [0u32; 3];
        for y in 12..20 {
            for x in 12..20 {
                for (c, v) in image.get_pixel(x, y).0.iter().enumerate() {
                    sum[c] += u32::from(*v);
                }
            }
        }
        sum
    };
    let red = middle("swatches.red.png");
    let blue = middle("swatches.blue.png");
    assert!(red[0] > red[2] && blue[2] > blue[0], "{red:?} {blue:?}");
}

#[test]
fn the_ground_is_a_checker_by_default_and_plain_on_request() {
    let dir = std::env::temp_dir().join(format!("mdl-preview-ground-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // The bottom rows of the image are ground: a checker has light and
    // dark tiles there, the plain ground one grey.
    let spread = |ground: &str| {
        let png = dir.join(format!("{ground}.png"));
        let output = preview(&[
            "render",
            "--builtin",
            "diffuse",
            "--spp",
            "16",
            "--size",
            "48x48",
            "--ground",
            ground,
            "-o",
            png.to_str().unwrap(),
        ]);
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        let image = image::open(&png).unwrap().into_luma8();
        let row: Vec<u8> = (0..48).map(|x| image.get_pixel(x, 46).0[0]).collect();
        let (low, high) = (row.iter().min().unwrap(), row.iter().max().unwrap());
        high - low
    };
    let checker = spread("checker");
    let plain = spread("plain");
    assert!(
        checker > 2 * plain.max(10),
        "checker {checker}, plain {plain}"
    );
}

/// Issue: hardening, point 6: a write that fails (a full disk) is an
/// error, not a success.
#[test]
fn a_failed_write_of_the_image_is_an_error() {
    let dir = std::env::temp_dir().join(format!("mdl-preview-full-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let full = dir.join("full.png");
    let _ = std::fs::remove_file(&full);
    std::os::unix::fs::symlink("/dev/full", &full).unwrap();
    let output = preview(&[
        "render",
        "--builtin",
        "diffuse",
        "--spp",
        "1",
        "--size",
        "8x8",
        "-o",
        full.to_str().unwrap(),
    ]);
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("cannot write") && stderr.contains("full.png"),
        "{stderr}"
    );
}
