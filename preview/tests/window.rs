//! The preview window under a virtual X display (`xvfb-run`, which
//! scripts/test.sh installs): it opens on the wgpu device it shares with
//! the renderer, renders progressively for the asked frames and closes,
//! and what it showed is right: the white diffuse sphere in the furnace is
//! 1.0 in the linear screenshot (whatever rows the last, unfinished sample
//! reached).

use std::process::Command;

#[test]
fn the_window_renders_progressively_and_closes() {
    let dir = std::env::temp_dir().join(format!("mdl-preview-window-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let shot = dir.join("window.exr");
    let output = Command::new("xvfb-run")
        .args([
            "-a",
            env!("CARGO_BIN_EXE_mdl-preview"),
            "window",
            "--builtin",
            "furnace-diffuse",
        ])
        .args(["--sphere", "--furnace", "--frames", "16", "--screenshot"])
        .arg(&shot)
        .output()
        .expect("xvfb-run (Debian's xvfb) runs the window");
    let log = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{log}");
    assert!(log.contains("16 frames"), "{log}");
    let image = image::open(&shot).unwrap().into_rgb32f();
    assert_eq!((image.width(), image.height()), (640, 560));
    let mean = image.pixels().map(|p| p.0[1] as f64).sum::<f64>() / (640.0 * 560.0);
    assert!((mean - 1.0).abs() < 0.01, "{mean}");
}
