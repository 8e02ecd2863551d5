//! Meshes from glTF files: a tetrahedron written as a `.gltf` with its
//! buffer embedded, without normals, texture coordinates or tangents,
//! is read with its node transform, gets normals and tangents generated,
//! stands where the shader ball stands, and vanishes in the furnace with
//! a white diffuse material.

use std::sync::Arc;

use mdl_preview::builtins::builtin;
use mdl_preview::gltf_mesh::load;
use mdl_preview::render::{Environment, Gpu, RenderSettings, Shape, View, render};

/// Base64 of bytes, for the embedded buffer.
fn base64(bytes: &[u8]) -> String {
    const TABLE: &[u8] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (b[0] as u32) << 16 | (b[1] as u32) << 8 | b[2] as u32;
        for i in 0..4 {
            if i <= chunk.len() {
                out.push(TABLE[(n >> (18 - 6 * i) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

fn tetrahedron(dir: &std::path::Path) -> std::path::PathBuf {
    let positions: [[f32; 3]; 4] = [
        [1.0, 1.0, 1.0],
        [-1.0, -1.0, 1.0],
        [-1.0, 1.0, -1.0],
        [1.0, -1.0, -1.0],
    ];
    // Outward winding.
    let indices: [u16; 12] = [0, 1, 3, 0, 2, 1, 0, 3, 2, 1, 2, 3];
    let mut bytes: Vec<u8> = positions
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    bytes.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    let gltf = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0, "translation": [5.0, 0.0, 0.0], "scale": [10.0, 10.0, 10.0]}}],
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}, "indices": 1}}]}}],
  "buffers": [{{"byteLength": {len}, "uri": "data:application/octet-stream;base64,{data}"}}],
  "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 48}}, {{"buffer": 0, "byteOffset": 48, "byteLength": 24}}],
  "accessors": [
    {{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, -1], "max": [1, 1, 1]}},
    {{"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}}]}}"#,
        len = bytes.len(),
        data = base64(&bytes)
    );
    let path = dir.join("tetrahedron.gltf");
    std::fs::write(&path, gltf).unwrap();
    path
}

#[test]
fn a_gltf_mesh_is_read_completed_and_placed() {
    let dir = std::env::temp_dir().join(format!("mdl-preview-gltf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mesh = load(&tetrahedron(&dir)).unwrap();
    assert_eq!(mesh.triangles.len(), 4);
    assert_eq!(mesh.vertices.len(), 4);
    let (mut min, mut max) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
    for vertex in &mesh.vertices {
        for k in 0..3 {
            min[k] = min[k].min(vertex.position[k]);
            max[k] = max[k].max(vertex.position[k]);
        }
        let n = &vertex.normal[..3];
        let t = &vertex.tangent[..3];
        let length = |v: &[f32]| v.iter().map(|x| x * x).sum::<f32>().sqrt();
        assert!((length(n) - 1.0).abs() < 1e-4 && (length(t) - 1.0).abs() < 1e-4);
        let along: f32 = n.iter().zip(t).map(|(a, b)| a * b).sum();
        assert!(along.abs() < 1e-4, "tangent not perpendicular: {along}");
        // A vertex normal of a tetrahedron points away from its centre.
        let p = &vertex.position[..3];
        let centre = [0.0, -1.35 + 1.175, 0.0];
        let outward: f32 = (0..3).map(|k| (p[k] - centre[k]) * n[k]).sum();
        assert!(outward > 0.0);
    }
    // The translation and scale are undone by the fit: 2.35 high, on the
    // ground, centred.
    assert!((max[1] - min[1] - 2.35).abs() < 1e-4 && (min[1] + 1.35).abs() < 1e-4);
    assert!((min[0] + max[0]).abs() < 1e-4 && (min[2] + max[2]).abs() < 1e-4);

    let broken = dir.join("broken.gltf");
    std::fs::write(&broken, "{\"asset\": ").unwrap();
    assert!(load(&broken).unwrap_err().contains("broken.gltf"));

    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let settings = RenderSettings {
        shape: Shape::Mesh(Arc::new(mesh)),
        camera: None,
        view: View::Beauty,
        width: 32,
        height: 32,
        samples_per_pixel: 256,
        max_depth: 32,
        environment: Environment::Uniform([1.0; 3]),
        ground: false,
        firefly_clamp: None,
        next_event_estimation: true,
        seed: 5,
    };
    let rendered = render(
        &gpu,
        &builtin("furnace-diffuse").unwrap(),
        &settings,
        |_| {},
    )
    .unwrap();
    assert_eq!(rendered.counts.accounted(), rendered.counts.started);
    let mean: f64 = rendered.pixels.iter().map(|p| p[1] as f64).sum::<f64>() / 1024.0;
    assert!((mean - 1.0).abs() < 0.01, "{mean}");
    // The tetrahedron is in view: its albedo AOV is white somewhere.
    let albedo = render(
        &gpu,
        &builtin("diffuse").unwrap(),
        &RenderSettings {
            view: View::Albedo,
            samples_per_pixel: 1,
            ..settings
        },
        |_| {},
    )
    .unwrap();
    assert!(albedo.pixels.iter().filter(|p| p[0] > 0.5).count() > 50);
}
