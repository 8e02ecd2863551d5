//! The GPU's traversal of the shader ball's hierarchy against the CPU's:
//! the shading-normal AOV at every pixel centre equals what the CPU's ray
//! cast through the same camera finds (the mesh, the ground or nothing),
//! so hits the GPU would miss, which the furnace cannot see, show here.

use mdl_preview::builtins::builtin;
use mdl_preview::render::{
    Camera, Environment, Gpu, Ground, RenderSettings, Shape, View, ground_height, render,
};
use mdl_preview::scene::{Bvh, Mesh};

#[test]
fn the_gpu_sees_the_shader_ball_where_the_cpu_does() {
    let (width, height) = (64, 48);
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let settings = RenderSettings {
        shape: Shape::ShaderBall,
        camera: None,
        view: View::Normal,
        width,
        height,
        samples_per_pixel: 1,
        max_depth: 1,
        environment: Environment::Uniform([1.0; 3]),
        ground: Ground::Plain,
        firefly_clamp: None,
        next_event_estimation: true,
        seed: 0,
    };
    let rendered = render(&gpu, &builtin("plastic").unwrap(), &settings, |_| {}).unwrap();
    let bvh = Bvh::build(&Mesh::shader_ball());
    let camera = Camera::of(&Shape::ShaderBall);
    let ground = ground_height(&Shape::ShaderBall);
    let (mut mesh_pixels, mut ground_pixels, mut disagreements) = (0, 0, Vec::new());
    for y in 0..height {
        for x in 0..width {
            let (origin, direction) = camera.pixel_ray(x, y, width, height);
            let mesh = bvh.intersect(origin, direction);
            let ground_t = (direction[1] < 0.0).then(|| (ground - origin[1]) / direction[1]);
            let expected = match (mesh, ground_t) {
                (Some((t, triangle)), g) if g.is_none_or(|g| t < g) => {
                    mesh_pixels += 1;
                    let point = [0, 1, 2].map(|a| origin[a] + t * direction[a]);
                    let n = bvh.shading_normal(triangle, point);
                    Some(n)
                }
                (_, Some(_)) => {
                    ground_pixels += 1;
                    Some([0.0, 1.0, 0.0])
                }
                _ => None,
            };
            let value = rendered.pixels[(y * width + x) as usize];
            let found = (value != [0.0; 3]).then(|| value.map(|v| v * 2.0 - 1.0));
            let agrees = match (expected, found) {
                (None, None) => true,
                (Some(e), Some(f)) => (0..3).all(|a| (e[a] - f[a]).abs() < 0.02),
                _ => false,
            };
            if !agrees {
                disagreements.push((x, y, expected, found));
            }
        }
    }
    assert!(
        mesh_pixels > 800 && ground_pixels > 300,
        "{mesh_pixels} {ground_pixels}"
    );
    // Rays that graze an edge may land on either side of it.
    assert!(
        disagreements.len() <= 8,
        "{} pixels differ: {:?}",
        disagreements.len(),
        &disagreements[..disagreements.len().min(10)]
    );
}
