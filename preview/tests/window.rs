//! The preview window under a virtual X display (`xvfb-run`, which
//! scripts/test.sh installs): it opens on the wgpu device it shares with
//! the renderer, renders progressively for the asked frames and closes,
//! and what it showed is right: the white diffuse sphere in the furnace is
//! 1.0 in the linear screenshot (whatever rows the last, unfinished sample
//! reached).

use std::process::Command;

fn window(extra: &[&str], shot: &std::path::Path) -> String {
    let output = Command::new("xvfb-run")
        .args([
            "-a",
            env!("CARGO_BIN_EXE_mdl-preview"),
            "window",
            "--builtin",
            "furnace-diffuse",
        ])
        .args(["--sphere", "--furnace", "--frames", "16", "--screenshot"])
        .arg(shot)
        .args(extra)
        .output()
        .expect("xvfb-run (Debian's xvfb) runs the window");
    let log = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(output.status.success(), "{log}");
    assert!(log.contains("16 frames"), "{log}");
    log
}

fn furnace_mean(shot: &std::path::Path) -> (u32, u32, f64) {
    let image = image::open(shot).unwrap().into_rgb32f();
    let (width, height) = (image.width(), image.height());
    let mean = image.pixels().map(|p| p.0[1] as f64).sum::<f64>() / (width * height) as f64;
    (width, height, mean)
}

#[test]
fn the_window_renders_progressively_and_closes() {
    let dir = std::env::temp_dir().join(format!("mdl-preview-window-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // By default the render follows the viewport: the window is 980x640
    // with the panel on the right, so the viewport is most of it.
    let shot = dir.join("window.exr");
    let log = window(&[], &shot);
    let (width, height, mean) = furnace_mean(&shot);
    assert!(
        (500..980).contains(&width) && (500..640).contains(&height),
        "{width}x{height}"
    );
    assert!(log.contains(&format!("at {width}x{height}")), "{log}");
    assert!((mean - 1.0).abs() < 0.01, "{mean}");
    // A fixed size, scaled to the viewport.
    let shot = dir.join("fixed.exr");
    window(&["--size", "96x64"], &shot);
    let (width, height, mean) = furnace_mean(&shot);
    assert_eq!((width, height), (96, 64));
    assert!((mean - 1.0).abs() < 0.01, "{mean}");
}
