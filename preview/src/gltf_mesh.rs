//! Meshes from glTF files (`.glb` or `.gltf`, through the gltf crate): the
//! triangles of every mesh of the default scene with their node
//! transforms applied, normals (computed from the faces where the file has
//! none), texture coordinates and tangents (generated from the texture
//! coordinates where the file has none), scaled and moved to stand where
//! the shader ball stands.

use std::path::Path;

use crate::scene::{Mesh, Vertex};

use crate::vector::{V3, cross, dot, sub};

/// `a` at unit length; the zero vector (a degenerate face's normal) as up.
fn normalize(a: V3) -> V3 {
    let unit = crate::vector::normalize(a);
    if dot(unit, unit) > 0.0 {
        unit
    } else {
        [0.0, 1.0, 0.0]
    }
}

type Matrix = [[f32; 4]; 4];

fn multiply(a: &Matrix, b: &Matrix) -> Matrix {
    let mut out = [[0.0; 4]; 4];
    for (column, out_column) in out.iter_mut().enumerate() {
        for (row, value) in out_column.iter_mut().enumerate() {
            *value = (0..4).map(|k| a[k][row] * b[column][k]).sum();
        }
    }
    out
}

fn transform_point(m: &Matrix, p: V3) -> V3 {
    [0, 1, 2].map(|row| m[0][row] * p[0] + m[1][row] * p[1] + m[2][row] * p[2] + m[3][row])
}

fn transform_direction(m: &Matrix, d: V3) -> V3 {
    [0, 1, 2].map(|row| m[0][row] * d[0] + m[1][row] * d[1] + m[2][row] * d[2])
}

fn determinant(m: &Matrix) -> f32 {
    let column = |k: usize| [m[k][0], m[k][1], m[k][2]];
    dot(column(0), cross(column(1), column(2)))
}

/// A normal through `m`: by the cofactor matrix of its upper 3x3 (the
/// inverse transpose up to scale), so that it stays perpendicular to the
/// surface under non-uniform scale, and turned round where `m` mirrors.
fn transform_normal(m: &Matrix, n: V3) -> V3 {
    let column = |k: usize| [m[k][0], m[k][1], m[k][2]];
    let [c0, c1, c2] = [column(0), column(1), column(2)];
    let cofactors = [cross(c1, c2), cross(c2, c0), cross(c0, c1)];
    let sign = if determinant(m) < 0.0 { -1.0 } else { 1.0 };
    [0, 1, 2].map(|row| sign * (0..3).map(|k| cofactors[k][row] * n[k]).sum::<f32>())
}

/// The mesh of a glTF file, fitted to the shader ball's place: its largest
/// extent 2.35 units, centred over the origin, its lowest point on the
/// ground at y = -1.35.
pub fn load(path: &Path) -> Result<Mesh, String> {
    regular_file(path)?;
    let gltf::Gltf { document, blob } = read_document(path)?;
    // Images are not read: the preview shades with the MDL material.
    let base = path.parent().unwrap_or(Path::new("."));
    for buffer in document.buffers() {
        if let gltf::buffer::Source::Uri(uri) = buffer.source() {
            buffer_file(base, uri).map_err(|error| format!("{}: {error}", path.display()))?;
        }
    }
    let buffers = gltf::import_buffers(&document, Some(base), blob)
        .map_err(|error| format!("cannot read the buffers of {}: {error}", path.display()))?;
    let mut mesh = Mesh::default();
    let scene = document
        .default_scene()
        .or_else(|| document.scenes().next())
        .ok_or_else(|| format!("{}: the file has no scene", path.display()))?;
    let identity = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let mut pending: Vec<(gltf::Node, Matrix)> =
        scene.nodes().map(|node| (node, identity)).collect();
    let mut visited = std::collections::HashSet::new();
    while let Some((node, parent)) = pending.pop() {
        if !visited.insert(node.index()) {
            return Err(format!(
                "{}: node {} is reached twice; the nodes of a scene form disjoint trees (glTF 2.0, 3.5.3)",
                path.display(),
                node.index()
            ));
        }
        let world = multiply(&parent, &node.transform().matrix());
        if let Some(node_mesh) = node.mesh() {
            for primitive in node_mesh.primitives() {
                if primitive.mode() != gltf::mesh::Mode::Triangles {
                    continue;
                }
                add_primitive(&mut mesh, &primitive, &buffers, &world).map_err(|error| {
                    format!(
                        "{}: mesh {} primitive {}: {error}",
                        path.display(),
                        node_mesh
                            .name()
                            .map_or(node_mesh.index().to_string(), str::to_string),
                        primitive.index()
                    )
                })?;
            }
        }
        pending.extend(node.children().map(|child| (child, world)));
    }
    if mesh.triangles.is_empty() {
        return Err(format!("{}: the scene has no triangles", path.display()));
    }
    fit(&mut mesh);
    Ok(mesh)
}

/// The most bytes a glTF file or one of its buffer files may hold: more
/// than the GPU's storage bindings take.
const MAX_FILE_BYTES: u64 = 1 << 30;

/// A file to read whole: a regular file (not a FIFO or a device such as
/// `/dev/zero`), of at most [`MAX_FILE_BYTES`].
fn regular_file(path: &Path) -> Result<(), String> {
    let metadata = std::fs::metadata(path)
        .map_err(|error| format!("cannot read {}: {error}", path.display()))?;
    if !metadata.is_file() {
        return Err(format!("{} is not a regular file", path.display()));
    }
    if metadata.len() > MAX_FILE_BYTES {
        return Err(format!(
            "{} holds {} bytes, more than the {MAX_FILE_BYTES} a mesh may",
            path.display(),
            metadata.len()
        ));
    }
    Ok(())
}

/// The file's document, validated. What the gltf crate reads unchecked
/// (and panics on) is checked first: the length a GLB header declares,
/// and the accessor that each primitive's attributes name, which
/// gltf-json's own validation reads before it checks the index.
fn read_document(path: &Path) -> Result<gltf::Gltf, String> {
    let cannot_read =
        |error: &dyn std::fmt::Display| format!("cannot read {}: {error}", path.display());
    let bytes = std::fs::read(path).map_err(|error| cannot_read(&error))?;
    // The gltf crate subtracts the header's size from the length a GLB
    // header declares before it compares them.
    if let Some(header) = bytes.strip_prefix(b"glTF") {
        let declared = header
            .get(4..8)
            .map(|length| u32::from_le_bytes(length.try_into().expect("four bytes")));
        if !declared.is_some_and(|length| (12..=bytes.len() as u64).contains(&u64::from(length))) {
            return Err(format!(
                "{}: the GLB header declares a length of {declared:?} bytes, but the file has {} (glTF 2.0, 4.4.3.1)",
                path.display(),
                bytes.len()
            ));
        }
    }
    let gltf::Gltf { document, blob } =
        gltf::Gltf::from_slice_without_validation(&bytes).map_err(|error| cannot_read(&error))?;
    let json = document.into_json();
    for (m, mesh) in json.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            for index in primitive.attributes.values() {
                if index.value() >= json.accessors.len() {
                    return Err(format!(
                        "{}: mesh {m} primitive {p} names accessor {}, but the file has {} (glTF 2.0, 5.1)",
                        path.display(),
                        index.value(),
                        json.accessors.len()
                    ));
                }
            }
        }
    }
    let document = gltf::Document::from_json(json).map_err(|error| cannot_read(&error))?;
    Ok(gltf::Gltf { document, blob })
}

/// A buffer's file is kept beside the glTF file: a relative path below
/// its folder (or a `data:` URI), to a regular file.
fn buffer_file(base: &Path, uri: &str) -> Result<(), String> {
    if uri.starts_with("data:") {
        return Ok(());
    }
    let escapes = uri.starts_with('/')
        || uri.contains('\\')
        || uri.contains(':')
        || uri
            .split('/')
            .any(|part| part == ".." || part.eq_ignore_ascii_case("%2e%2e"));
    if escapes {
        return Err(format!(
            "the buffer `{uri}` is not a path below the file's folder"
        ));
    }
    regular_file(&base.join(uri))
}

/// Every accessor a primitive reads has a component type and shape the
/// attribute allows (glTF 2.0, 3.7.2.1) and lies within its buffer view
/// and buffer: the gltf crate panics on those it does not expect.
fn check_accessors(
    primitive: &gltf::Primitive,
    buffers: &[gltf::buffer::Data],
) -> Result<(), String> {
    use gltf::Semantic;
    use gltf::accessor::{DataType as D, Dimensions};
    let mut checks: Vec<(String, gltf::Accessor, &[D], Dimensions)> = Vec::new();
    if let Some(indices) = primitive.indices() {
        checks.push((
            "indices".into(),
            indices,
            &[D::U8, D::U16, D::U32],
            Dimensions::Scalar,
        ));
    }
    for (semantic, accessor) in primitive.attributes() {
        let (types, dimensions): (&[D], Dimensions) = match semantic {
            Semantic::Positions | Semantic::Normals => (&[D::F32], Dimensions::Vec3),
            Semantic::Tangents => (&[D::F32], Dimensions::Vec4),
            Semantic::TexCoords(0) => (&[D::F32, D::U8, D::U16], Dimensions::Vec2),
            _ => continue,
        };
        checks.push((format!("{semantic:?}"), accessor, types, dimensions));
    }
    for (what, accessor, types, dimensions) in checks {
        let index = accessor.index();
        if !types.contains(&accessor.data_type()) || accessor.dimensions() != dimensions {
            return Err(format!(
                "accessor {index} ({what}) is {:?} {:?}, where glTF allows {dimensions:?} of {types:?}",
                accessor.dimensions(),
                accessor.data_type()
            ));
        }
        let Some(view) = accessor.view() else {
            return Err(format!("accessor {index} ({what}) has no buffer view"));
        };
        let buffer_length = buffers
            .get(view.buffer().index())
            .map_or(0, |data| data.len());
        let element = accessor.size();
        let stride = view.stride().unwrap_or(element);
        let end = accessor.count().checked_sub(1).map_or(Some(0), |last| {
            stride
                .checked_mul(last)
                .and_then(|bytes| bytes.checked_add(accessor.offset() + element))
        });
        let fits_view = end.is_some_and(|end| end <= view.length());
        let fits_buffer = view
            .offset()
            .checked_add(view.length())
            .is_some_and(|end| end <= buffer_length);
        if !fits_view || !fits_buffer {
            return Err(format!(
                "accessor {index} ({what}) reaches past its buffer view or buffer"
            ));
        }
    }
    Ok(())
}

fn add_primitive(
    mesh: &mut Mesh,
    primitive: &gltf::Primitive,
    buffers: &[gltf::buffer::Data],
    world: &Matrix,
) -> Result<(), String> {
    check_accessors(primitive, buffers)?;
    let reader = primitive.reader(|buffer| Some(&buffers[buffer.index()]));
    let positions: Vec<V3> = reader
        .read_positions()
        .ok_or("a primitive has no positions")?
        .map(|p| transform_point(world, p))
        .collect();
    let count = positions.len() as u32;
    let mut indices: Vec<u32> = match reader.read_indices() {
        Some(indices) => indices.into_u32().collect(),
        None => (0..count).collect(),
    };
    if indices.iter().any(|&i| i >= count) {
        return Err("a primitive's indices point past its vertices".to_string());
    }
    // A mirroring transform turns the winding round (glTF 2.0, 3.7.4):
    // turned back, faces wind counter-clockwise seen from outside, which
    // the generated normals rely on.
    if determinant(world) < 0.0 {
        for triangle in indices.chunks_exact_mut(3) {
            triangle.swap(1, 2);
        }
    }
    // Every attribute has one value per position (glTF 2.0, 3.7.2.1); the
    // gltf crate does not check it.
    let per_vertex = |name: &str, length: usize| {
        if length == positions.len() {
            Ok(())
        } else {
            Err(format!(
                "a primitive has {length} {name} for {} positions",
                positions.len()
            ))
        }
    };
    // glTF's texture coordinates start at the image's top left, MDL's
    // texture space at its bottom left (as OpenGL's): v turns over.
    let uvs: Option<Vec<[f32; 2]>> = reader
        .read_tex_coords(0)
        .map(|t| t.into_f32().map(|[u, v]| [u, 1.0 - v]).collect());
    if let Some(uvs) = &uvs {
        per_vertex("texture coordinates", uvs.len())?;
    }
    let file_normals: Option<Vec<V3>> = reader.read_normals().map(Iterator::collect);
    let normals: Vec<V3> = match &file_normals {
        Some(normals) => {
            per_vertex("normals", normals.len())?;
            normals
                .iter()
                .map(|&n| normalize(transform_normal(world, n)))
                .collect()
        }
        None => face_normals(&positions, &indices),
    };
    // Tangents without normals are to be ignored (glTF 2.0, 3.7.2.1).
    let tangents: Vec<[f32; 4]> = match (reader.read_tangents(), &file_normals) {
        (Some(tangents), Some(object_normals)) => {
            let tangents: Vec<[f32; 4]> = tangents.collect();
            per_vertex("tangents", tangents.len())?;
            tangents
                .iter()
                .zip(object_normals)
                .zip(&normals)
                .map(|((t, object_normal), normal)| {
                    let along = [t[0], t[1], t[2]];
                    let tangent = normalize(transform_direction(world, along));
                    // The bitangent goes through the transform as a
                    // direction; the handedness is its side of the
                    // transformed normal and tangent.
                    // The file's bitangent points where glTF's v grows,
                    // where MDL's v shrinks.
                    let handedness = if t[3] < 0.0 { 1.0 } else { -1.0 };
                    let bitangent = cross(*object_normal, along).map(|v| v * handedness);
                    let moved = transform_direction(world, bitangent);
                    let sign = if dot(moved, cross(*normal, tangent)) < 0.0 {
                        -1.0
                    } else {
                        1.0
                    };
                    [tangent[0], tangent[1], tangent[2], sign]
                })
                .collect()
        }
        _ => generated_tangents(&positions, &normals, uvs.as_deref(), &indices),
    };
    let first = mesh.vertices.len() as u32;
    for (index, position) in positions.iter().enumerate() {
        let uv = uvs.as_ref().map_or([0.0, 0.0], |uvs| uvs[index]);
        let n = normals[index];
        mesh.vertices.push(Vertex {
            position: [position[0], position[1], position[2], uv[0]],
            normal: [n[0], n[1], n[2], uv[1]],
            tangent: tangents[index],
        });
    }
    for triangle in indices.chunks_exact(3) {
        mesh.triangles.push([
            first + triangle[0],
            first + triangle[1],
            first + triangle[2],
        ]);
    }
    Ok(())
}

/// Vertex normals as the area-weighted sum of the faces around them.
fn face_normals(positions: &[V3], indices: &[u32]) -> Vec<V3> {
    let mut normals = vec![[0.0; 3]; positions.len()];
    for triangle in indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| triangle[k] as usize);
        let face = cross(
            sub(positions[b], positions[a]),
            sub(positions[c], positions[a]),
        );
        for vertex in [a, b, c] {
            normals[vertex] = [0, 1, 2].map(|k| normals[vertex][k] + face[k]);
        }
    }
    normals.into_iter().map(normalize).collect()
}

/// Tangents along the direction in which u grows (from each face's
/// texture-coordinate derivatives, summed per vertex and made
/// perpendicular to the normal), with the handedness that makes `w ·
/// (normal × tangent)` the direction v grows in; without texture
/// coordinates, any direction perpendicular to the normal.
fn generated_tangents(
    positions: &[V3],
    normals: &[V3],
    uvs: Option<&[[f32; 2]]>,
    indices: &[u32],
) -> Vec<[f32; 4]> {
    let mut sums = vec![[0.0f32; 3]; positions.len()];
    let mut bitangent_sums = vec![[0.0f32; 3]; positions.len()];
    if let Some(uvs) = uvs {
        for triangle in indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| triangle[k] as usize);
            let e1 = sub(positions[b], positions[a]);
            let e2 = sub(positions[c], positions[a]);
            let (du1, dv1) = (uvs[b][0] - uvs[a][0], uvs[b][1] - uvs[a][1]);
            let (du2, dv2) = (uvs[c][0] - uvs[a][0], uvs[c][1] - uvs[a][1]);
            let det = du1 * dv2 - du2 * dv1;
            if det.abs() < 1e-12 {
                continue;
            }
            let tangent = [0, 1, 2].map(|k| (e1[k] * dv2 - e2[k] * dv1) / det);
            let bitangent = [0, 1, 2].map(|k| (e2[k] * du1 - e1[k] * du2) / det);
            for vertex in [a, b, c] {
                sums[vertex] = [0, 1, 2].map(|k| sums[vertex][k] + tangent[k]);
                bitangent_sums[vertex] =
                    [0, 1, 2].map(|k| bitangent_sums[vertex][k] + bitangent[k]);
            }
        }
    }
    sums.iter()
        .zip(&bitangent_sums)
        .zip(normals)
        .map(|((sum, bitangent), n)| {
            // Gram-Schmidt against the normal; a fallback where the sum
            // vanishes.
            let along = dot(*sum, *n);
            let t = [0, 1, 2].map(|k| sum[k] - along * n[k]);
            let t = if dot(t, t) > 1e-12 {
                normalize(t)
            } else {
                let axis = if n[0].abs() < 0.9 {
                    [1.0, 0.0, 0.0]
                } else {
                    [0.0, 1.0, 0.0]
                };
                normalize(cross(*n, axis))
            };
            let handedness = if dot(cross(*n, t), *bitangent) < 0.0 {
                -1.0
            } else {
                1.0
            };
            [t[0], t[1], t[2], handedness]
        })
        .collect()
}

/// Scales and moves the mesh to the shader ball's place.
fn fit(mesh: &mut Mesh) {
    let mut min = [f32::INFINITY; 3];
    let mut max = [f32::NEG_INFINITY; 3];
    for vertex in &mesh.vertices {
        for k in 0..3 {
            min[k] = min[k].min(vertex.position[k]);
            max[k] = max[k].max(vertex.position[k]);
        }
    }
    let extent = (0..3)
        .map(|k| max[k] - min[k])
        .fold(0.0f32, f32::max)
        .max(1e-12);
    let scale = 2.35 / extent;
    let offset = [
        -(min[0] + max[0]) * 0.5 * scale,
        -1.35 - min[1] * scale,
        -(min[2] + max[2]) * 0.5 * scale,
    ];
    for vertex in &mut mesh.vertices {
        for (coordinate, shift) in vertex.position.iter_mut().zip(offset) {
            *coordinate = *coordinate * scale + shift;
        }
    }
}
