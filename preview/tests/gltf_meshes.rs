//! Meshes from glTF files: a tetrahedron written as a `.gltf` with its
//! buffer embedded, without normals, texture coordinates or tangents,
//! is read with its node transform, gets normals and tangents generated,
//! stands where the shader ball stands, and vanishes in the furnace with
//! a white diffuse material.

use std::sync::Arc;

use mdl_preview::builtins::builtin;
use mdl_preview::gltf_mesh::load;
use mdl_preview::render::{Environment, Gpu, Ground, RenderSettings, Shape, View, render};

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
        ground: Ground::None,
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

/// A `.gltf` of one triangle with the attributes `(name, type, values)`
/// (floats, `VEC2`/`VEC3`/`VEC4`) and the node's `extra` JSON members.
fn triangle(
    dir: &std::path::Path,
    name: &str,
    attributes: &[(&str, &str, Vec<f32>)],
    node: &str,
) -> std::path::PathBuf {
    let mut bytes = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut members = Vec::new();
    for (index, (attribute, kind, values)) in attributes.iter().enumerate() {
        let width = match *kind {
            "VEC2" => 2,
            "VEC3" => 3,
            _ => 4,
        };
        let offset = bytes.len();
        bytes.extend(values.iter().flat_map(|v| v.to_le_bytes()));
        views.push(format!(
            r#"{{"buffer": 0, "byteOffset": {offset}, "byteLength": {}}}"#,
            values.len() * 4
        ));
        let bounds = if *attribute == "POSITION" {
            let (mut min, mut max) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
            for p in values.chunks(3) {
                for k in 0..3 {
                    min[k] = min[k].min(p[k]);
                    max[k] = max[k].max(p[k]);
                }
            }
            format!(r#", "min": {min:?}, "max": {max:?}"#)
        } else {
            String::new()
        };
        accessors.push(format!(
            r#"{{"bufferView": {index}, "componentType": 5126, "count": {}, "type": "{kind}"{bounds}}}"#,
            values.len() / width
        ));
        members.push(format!(r#""{attribute}": {index}"#));
    }
    let gltf = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0{node}}}],
  "meshes": [{{"primitives": [{{"attributes": {{{}}}}}]}}],
  "buffers": [{{"byteLength": {}, "uri": "data:application/octet-stream;base64,{}"}}],
  "bufferViews": [{}], "accessors": [{}]}}"#,
        members.join(", "),
        bytes.len(),
        base64(&bytes),
        views.join(", "),
        accessors.join(", ")
    );
    let path = dir.join(name);
    std::fs::write(&path, gltf).unwrap();
    path
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("mdl-preview-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn unit(v: [f32; 3]) -> [f32; 3] {
    let length = v.iter().map(|x| x * x).sum::<f32>().sqrt();
    v.map(|x| x / length)
}

fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    (0..3).map(|k| a[k] * b[k]).sum()
}

/// Normals go through a node's transform by its inverse transpose: under
/// a non-uniform scale they stay perpendicular to the surface.
#[test]
fn normals_stay_perpendicular_under_a_non_uniform_scale() {
    let dir = scratch("normals");
    let slanted = vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    let normal = unit([1.0, 1.0, 1.0]);
    let normals: Vec<f32> = (0..3).flat_map(|_| normal).collect();
    let path = triangle(
        &dir,
        "scaled.gltf",
        &[("POSITION", "VEC3", slanted), ("NORMAL", "VEC3", normals)],
        r#", "scale": [2.0, 1.0, 1.0]"#,
    );
    let mesh = load(&path).unwrap();
    // The scaled triangle (2,0,0), (0,1,0), (0,0,1) faces (1, 2, 2) / 3.
    let expected = [1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0];
    for vertex in &mesh.vertices {
        let n = [vertex.normal[0], vertex.normal[1], vertex.normal[2]];
        assert!(dot(n, expected) > 0.9999, "{n:?}");
    }
    // Mirrored, the normal still points out of the same side.
    let normals: Vec<f32> = (0..3).flat_map(|_| normal).collect();
    let path = triangle(
        &dir,
        "mirrored.gltf",
        &[
            (
                "POSITION",
                "VEC3",
                vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            ),
            ("NORMAL", "VEC3", normals),
        ],
        r#", "scale": [-1.0, 1.0, 1.0]"#,
    );
    let mesh = load(&path).unwrap();
    for vertex in &mesh.vertices {
        let n = [vertex.normal[0], vertex.normal[1], vertex.normal[2]];
        assert!(dot(n, unit([-1.0, 1.0, 1.0])) > 0.9999, "{n:?}");
    }
    // Without normals in the file, the faces' own: the mirror turns the
    // winding round, and the loader turns it back.
    let path = triangle(
        &dir,
        "mirrored-faces.gltf",
        &[(
            "POSITION",
            "VEC3",
            vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        )],
        r#", "scale": [-1.0, 1.0, 1.0]"#,
    );
    let mesh = load(&path).unwrap();
    for vertex in &mesh.vertices {
        let n = [vertex.normal[0], vertex.normal[1], vertex.normal[2]];
        assert!(dot(n, unit([-1.0, 1.0, 1.0])) > 0.9999, "{n:?}");
    }
}

/// The triangle (0,0,0), (1,0,0), (0,1,0) facing +z, with the file's `v`
/// growing along +y, or along -y when `mirrored`: glTF's v runs down the
/// image, so MDL's grows the other way.
fn flat_triangle(mirrored: bool) -> Vec<(&'static str, &'static str, Vec<f32>)> {
    let v = if mirrored { -1.0 } else { 1.0 };
    vec![
        (
            "POSITION",
            "VEC3",
            vec![0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        ),
        (
            "NORMAL",
            "VEC3",
            vec![0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0],
        ),
        ("TEXCOORD_0", "VEC2", vec![0.0, 0.0, 1.0, 0.0, 0.0, v]),
    ]
}

/// `w · (normal × tangent)` of every vertex is the direction in which
/// MDL's `v` grows: from the file's tangents (their `w`, and flipped by a
/// mirroring node) and from generated ones. Tangents without normals are
/// ignored, as glTF says.
#[test]
fn the_tangent_handedness_points_tangent_v_where_v_grows() {
    let dir = scratch("handedness");
    let tangent_v = |vertex: &mdl_preview::scene::Vertex| {
        let n = [vertex.normal[0], vertex.normal[1], vertex.normal[2]];
        let t = [vertex.tangent[0], vertex.tangent[1], vertex.tangent[2]];
        cross(n, t).map(|x| x * vertex.tangent[3])
    };
    for mirrored in [false, true] {
        let grows = [0.0, if mirrored { 1.0 } else { -1.0 }, 0.0];
        let path = triangle(&dir, "generated.gltf", &flat_triangle(mirrored), "");
        for vertex in &load(&path).unwrap().vertices {
            assert!(dot(tangent_v(vertex), grows) > 0.999, "{vertex:?}");
        }
        let mut attributes = flat_triangle(mirrored);
        let w = if mirrored { -1.0 } else { 1.0 };
        attributes.push(("TANGENT", "VEC4", [1.0, 0.0, 0.0, w].repeat(3)));
        let path = triangle(&dir, "tangents.gltf", &attributes, "");
        for vertex in &load(&path).unwrap().vertices {
            assert!(dot(tangent_v(vertex), grows) > 0.999, "{vertex:?}");
        }
        // Mirrored in x by the node: u now grows along -x, v as before.
        let path = triangle(
            &dir,
            "flipped.gltf",
            &attributes,
            r#", "scale": [-1.0, 1.0, 1.0]"#,
        );
        for vertex in &load(&path).unwrap().vertices {
            assert!(vertex.tangent[0] < -0.999, "{vertex:?}");
            assert!(dot(tangent_v(vertex), grows) > 0.999, "{vertex:?}");
        }
        // A tangent along -x without normals is not the file's to give.
        let attributes = vec![
            flat_triangle(mirrored).remove(0),
            flat_triangle(mirrored).remove(2),
            ("TANGENT", "VEC4", [-1.0, 0.0, 0.0, w].repeat(3)),
        ];
        let path = triangle(&dir, "no-normals.gltf", &attributes, "");
        for vertex in &load(&path).unwrap().vertices {
            assert!(vertex.tangent[0] > 0.999, "{vertex:?}");
            assert!(dot(tangent_v(vertex), grows) > 0.999, "{vertex:?}");
        }
    }
}

/// The GPU's `state.texture_tangent_v` on a mesh follows the handedness.
#[test]
fn the_shading_state_of_a_mesh_has_its_tangent_v_where_v_grows_section_19() {
    let dir = scratch("tangent-v");
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    for mirrored in [false, true] {
        let path = triangle(&dir, "flat.gltf", &flat_triangle(mirrored), "");
        let material = mdl_preview::material::Material::from_json(
            r#"{"surface": {"scattering": {"kind": "diffuse_reflection",
                  "tint": {"function": "tangent_v"}, "roughness": 0.0}},
                "functions": [{"name": "tangent_v", "returns": "color",
                  "body": "return state.texture_tangent_v * 0.5 + vec3<f32>(0.5);"}]}"#,
        )
        .unwrap();
        let pixels = albedo(&gpu, &path, &material);
        // MDL's v grows along -y, or +y for the mirrored coordinates.
        let want = [0.5, if mirrored { 1.0 } else { 0.0 }, 0.5];
        let matching = pixels
            .iter()
            .filter(|p| (0..3).all(|k| (p[k] - want[k]).abs() < 0.01))
            .count();
        assert!(
            matching > 50,
            "mirrored {mirrored}: {matching} pixels show {want:?}"
        );
    }
}

/// An attribute with fewer values than there are positions is an error,
/// not an index out of bounds.
#[test]
fn attributes_of_the_wrong_length_are_an_error() {
    let dir = scratch("lengths");
    let mut attributes = flat_triangle(false);
    attributes[2].2.truncate(4);
    let path = triangle(&dir, "short.gltf", &attributes, "");
    let error = load(&path).unwrap_err();
    assert!(
        error.contains("2 texture coordinates for 3 positions"),
        "{error}"
    );
    let mut attributes = flat_triangle(false);
    attributes[1].2.truncate(3);
    let path = triangle(&dir, "short-normals.gltf", &attributes, "");
    assert!(load(&path).unwrap_err().contains("1 normals"));
}

/// The albedo AOV of a thin-walled surface seen from behind shows its
/// backface's lobes (13.1): a triangle whose normal faces away from the
/// camera, red in front and green behind.
#[test]
fn the_albedo_of_a_surface_seen_from_behind_is_its_backface_section_13_1() {
    let dir = scratch("backface");
    let mut attributes = flat_triangle(false);
    attributes[1].2 = [0.0, 0.0, -1.0].repeat(3);
    let path = triangle(&dir, "away.gltf", &attributes, "");
    let gpu = Gpu::new().expect("a GPU adapter (lavapipe through VK_ICD_FILENAMES)");
    let material = mdl_preview::material::Material::from_json(
        r#"{"thin_walled": true,
            "surface": {"scattering": {"kind": "diffuse_reflection", "tint": [1.0, 0.0, 0.0]}},
            "backface": {"scattering": {"kind": "diffuse_reflection", "tint": [0.0, 1.0, 0.0]}}}"#,
    )
    .unwrap();
    let pixels = albedo(&gpu, &path, &material);
    let green = pixels.iter().filter(|p| p[1] > 0.99 && p[0] < 0.01).count();
    let red = pixels.iter().filter(|p| p[0] > 0.5).count();
    assert!(green > 50 && red == 0, "{green} green, {red} red pixels");
}

/// The albedo AOV of `material` on the mesh of the file at `path`, one
/// sample per pixel at 32x32.
fn albedo(
    gpu: &Gpu,
    path: &std::path::Path,
    material: &mdl_preview::material::Material,
) -> Vec<[f32; 3]> {
    let settings = RenderSettings {
        shape: Shape::Mesh(Arc::new(load(path).unwrap())),
        camera: None,
        view: View::Albedo,
        width: 32,
        height: 32,
        samples_per_pixel: 1,
        max_depth: 1,
        environment: Environment::Uniform([1.0; 3]),
        ground: Ground::None,
        firefly_clamp: None,
        next_event_estimation: true,
        seed: 0,
    };
    render(gpu, material, &settings, |_| {}).unwrap().pixels
}

/// A glTF file of one triangle whose buffer is `buffer` (a URI), with
/// positions at byte 0 and, where given, indices of `index_type` (a glTF
/// component type) at byte 36; `nodes` is the JSON of the nodes.
fn hostile(
    dir: &std::path::Path,
    name: &str,
    buffer: &str,
    index_type: Option<u32>,
    nodes: &str,
) -> std::path::PathBuf {
    let indices = match index_type {
        Some(component) => format!(
            r#", {{"bufferView": 1, "componentType": {component}, "count": 3, "type": "SCALAR"}}"#
        ),
        None => String::new(),
    };
    let primitive_indices = if index_type.is_some() {
        r#", "indices": 1"#
    } else {
        ""
    };
    let gltf = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
  "nodes": {nodes},
  "meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0}}{primitive_indices}}}]}}],
  "buffers": [{{"byteLength": 48, "uri": "{buffer}"}}],
  "bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 12}}],
  "accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]}}{indices}]}}"#
    );
    let path = dir.join(name);
    std::fs::write(&path, gltf).unwrap();
    path
}

/// The triangle's 48 bytes: positions, then three float "indices".
fn triangle_bytes() -> Vec<u8> {
    let floats = [
        0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 2.0,
    ];
    floats.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// Issue: hardening, point 6. Bad glTF files are errors with their
/// place, never a panic, a hang, runaway memory or a read outside the
/// file's folder.
#[test]
fn hostile_gltf_files_are_errors() {
    let dir = scratch("hostile");
    let data = format!(
        "data:application/octet-stream;base64,{}",
        base64(&triangle_bytes())
    );
    let one_node = r#"[{"mesh": 0}]"#;
    // The valid file loads, so that each error below is the one named.
    let good = hostile(&dir, "good.gltf", &data, None, one_node);
    assert!(load(&good).is_ok());
    let cases: Vec<(std::path::PathBuf, &str)> = vec![
        // Float indices made the gltf crate panic (`unreachable!`).
        (
            hostile(&dir, "float-indices.gltf", &data, Some(5126), one_node),
            "accessor 1",
        ),
        // A node that is its own child, and a two-node cycle.
        (
            hostile(
                &dir,
                "self.gltf",
                &data,
                None,
                r#"[{"mesh": 0, "children": [0]}]"#,
            ),
            "reached twice",
        ),
        (
            hostile(
                &dir,
                "cycle.gltf",
                &data,
                None,
                r#"[{"mesh": 0, "children": [1]}, {"children": [0]}]"#,
            ),
            "reached twice",
        ),
        // A buffer outside the file's folder, or a device.
        (
            hostile(
                &dir,
                "escape.gltf",
                "../../../../etc/passwd",
                None,
                one_node,
            ),
            "not a path below",
        ),
        (
            hostile(&dir, "absolute.gltf", "/etc/passwd", None, one_node),
            "not a path below",
        ),
    ];
    let zero = dir.join("zero.bin");
    let _ = std::fs::remove_file(&zero);
    std::os::unix::fs::symlink("/dev/zero", &zero).unwrap();
    let mut cases = cases;
    cases.push((
        hostile(&dir, "zero.gltf", "zero.bin", None, one_node),
        "not a regular file",
    ));
    let glb_zero = dir.join("zero.glb");
    let _ = std::fs::remove_file(&glb_zero);
    std::os::unix::fs::symlink("/dev/zero", &glb_zero).unwrap();
    cases.push((glb_zero, "not a regular file"));
    // A view that reaches past its buffer.
    let short = format!(
        "data:application/octet-stream;base64,{}",
        base64(&triangle_bytes()[..24])
    );
    cases.push((
        hostile(&dir, "short.gltf", &short, None, one_node),
        "buffer",
    ));
    for (path, expected) in cases {
        match load(&path) {
            Ok(_) => panic!("{} loads", path.display()),
            Err(error) => assert!(error.contains(expected), "{}: {error}", path.display()),
        }
    }
}
