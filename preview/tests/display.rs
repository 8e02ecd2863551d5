//! The window's view made on the GPU (`display`): the same exposure, tone
//! mapping and sRGB encoding as `output::display` on the CPU, pixel by
//! pixel within one level, and it follows the renderer to a new size.

use mdl_preview::builtins::builtin;
use mdl_preview::display::Display;
use mdl_preview::output::{ToneMap, display};
use mdl_preview::render::{Gpu, Renderer, Shape, View};
use mdl_preview::window::default_settings;

fn agrees(gpu: &Gpu, renderer: &Renderer, shown: &Display, exposure: f32, tone_map: ToneMap) {
    shown.show(gpu, exposure, tone_map);
    let texture = shown.read(gpu).unwrap();
    let image = renderer.image(gpu).unwrap();
    assert_eq!(texture.len(), image.pixels.len());
    let mut lit = 0;
    for (index, (found, pixel)) in texture.iter().zip(&image.pixels).enumerate() {
        let want = display(*pixel, exposure, tone_map);
        assert!(
            (0..3).all(|k| (found[k] as i32 - want[k] as i32).abs() <= 1) && found[3] == 255,
            "pixel {index} ({pixel:?}) at exposure {exposure}, {tone_map:?}: GPU {found:?}, CPU {want:?}"
        );
        lit += (want[1] > 10) as usize;
    }
    assert!(lit > texture.len() / 4, "{lit} pixels lit");
}

#[test]
fn the_gpu_shows_what_the_cpu_would() {
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let mut settings = default_settings(
        Shape::Sphere,
        mdl_preview::render::Environment::Uniform([0.8, 1.6, 3.0]),
    );
    settings.width = 40;
    settings.height = 30;
    settings.view = View::Beauty;
    let mut renderer = Renderer::new(&gpu, &builtin("plastic").unwrap(), &settings).unwrap();
    renderer.step(&gpu, 4);
    let mut shown = Display::new(&gpu, &renderer).unwrap();
    for (exposure, tone_map) in [
        (0.0, ToneMap::Filmic),
        (0.5, ToneMap::None),
        (-1.0, ToneMap::Filmic),
    ] {
        agrees(&gpu, &renderer, &shown, exposure, tone_map);
    }
    // A new size: a new texture of it, black until samples come.
    renderer.resize(&gpu, 24, 52).unwrap();
    assert!(shown.fit(&gpu, &renderer).unwrap());
    shown.show(&gpu, 0.0, ToneMap::Filmic);
    let texture = shown.read(&gpu).unwrap();
    assert_eq!(texture.len(), 24 * 52);
    assert!(texture.iter().all(|p| p[..3] == [0, 0, 0]));
    renderer.step(&gpu, 2);
    agrees(&gpu, &renderer, &shown, 0.0, ToneMap::Filmic);
    // The same size again keeps the texture.
    renderer.resize(&gpu, 24, 52).unwrap();
    assert!(!shown.fit(&gpu, &renderer).unwrap());
}
