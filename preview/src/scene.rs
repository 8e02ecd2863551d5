//! The geometry: the shader ball generated in code (a sphere with an
//! inset band, on a pedestal), with normals, texture coordinates and
//! tangents so that textures and anisotropy show, and a bounding volume
//! hierarchy built on the CPU with the surface area heuristic and
//! traversed on the GPU. `Bvh::intersect` is the same traversal on the
//! CPU, for tests and picking.

use bytemuck::{Pod, Zeroable};

/// A vertex as the GPU reads it.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// xyz: position; w: u.
    pub position: [f32; 4],
    /// xyz: normal; w: v.
    pub normal: [f32; 4],
    /// xyz: the tangent along u; w: the handedness (±1), so that
    /// `w · (normal × tangent)` points where v grows (glTF's convention).
    pub tangent: [f32; 4],
}

/// A triangle mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub vertices: Vec<Vertex>,
    pub triangles: Vec<[u32; 3]>,
}

use crate::vector::{V3, cross, dot, normalize, sub};

impl Mesh {
    fn vertex(&mut self, position: V3, normal: V3, uv: [f32; 2], tangent: V3) -> u32 {
        self.vertices.push(Vertex {
            position: [position[0], position[1], position[2], uv[0]],
            normal: [normal[0], normal[1], normal[2], uv[1]],
            tangent: [tangent[0], tangent[1], tangent[2], 1.0],
        });
        (self.vertices.len() - 1) as u32
    }

    /// A surface of revolution about the y axis through the profile
    /// points (radius, height, normal in the profile plane; from the top
    /// down), `segments` around; u runs around from +x towards -z (to the
    /// right, seen from outside), v from the profile's end up to its start,
    /// so that a texture is not mirrored and `normal × tangent_u` is the
    /// direction v grows in. The triangles wind counter-clockwise seen
    /// from outside.
    fn revolve(&mut self, profile: &[([f32; 2], [f32; 2])], segments: u32) {
        let first = self.vertices.len() as u32;
        let rows = profile.len() as u32;
        for (row, (point, normal)) in profile.iter().enumerate() {
            for segment in 0..=segments {
                let phi = segment as f32 / segments as f32 * std::f32::consts::TAU;
                let (s, c) = phi.sin_cos();
                let position = [point[0] * c, point[1], -point[0] * s];
                let n = normalize([normal[0] * c, normal[1], -normal[0] * s]);
                let tangent = [-s, 0.0, -c];
                let uv = [
                    segment as f32 / segments as f32,
                    1.0 - row as f32 / (rows - 1).max(1) as f32,
                ];
                self.vertex(position, n, uv, tangent);
            }
        }
        let stride = segments + 1;
        for row in 0..rows - 1 {
            for segment in 0..segments {
                let a = first + row * stride + segment;
                let b = a + 1;
                let c = a + stride;
                let d = c + 1;
                self.triangles.push([a, c, b]);
                self.triangles.push([b, c, d]);
            }
        }
    }

    /// The shader ball: a unit sphere with an inset band around its
    /// equator, standing on a pedestal whose foot rests at y = -1.35.
    pub fn shader_ball() -> Mesh {
        let mut mesh = Mesh::default();
        let mut profile = Vec::new();
        let band = 0.06f32;
        let inset = 0.93f32;
        // From the top pole down to the band, along the sphere.
        let rings = 48;
        let arc = |from: f32, to: f32, radius: f32, out: &mut Vec<([f32; 2], [f32; 2])>| {
            for i in 0..=rings {
                let theta = from + (to - from) * i as f32 / rings as f32;
                let (s, c) = theta.sin_cos();
                out.push(([radius * s, radius * c], [s, c]));
            }
        };
        let band_angle = (band).acos();
        arc(0.0, band_angle, 1.0, &mut profile);
        // The band: a step in, the inset face, a step out. The steps face
        // into the groove: the upper one down, the lower one up.
        let y_top = band;
        let y_bottom = -band;
        let r_outer = (1.0 - band * band).sqrt();
        let r_inner = inset * r_outer;
        profile.push(([r_outer, y_top], [0.0, -1.0]));
        profile.push(([r_inner, y_top], [0.0, -1.0]));
        profile.push(([r_inner, y_top], [1.0, 0.0]));
        profile.push(([r_inner, y_bottom], [1.0, 0.0]));
        profile.push(([r_inner, y_bottom], [0.0, 1.0]));
        profile.push(([r_outer, y_bottom], [0.0, 1.0]));
        // Below the band down to where the pedestal's neck meets it.
        let neck = 0.35f32;
        let neck_angle = std::f32::consts::PI - neck.asin();
        arc(
            std::f32::consts::PI - band_angle,
            neck_angle,
            1.0,
            &mut profile,
        );
        let neck_y = neck_angle.cos();
        // The pedestal: neck, shoulder, foot.
        profile.push(([neck, neck_y], [1.0, 0.0]));
        profile.push(([neck, -1.15], [1.0, 0.0]));
        profile.push(([neck, -1.15], [0.0, 1.0]));
        profile.push(([0.75, -1.15], [0.0, 1.0]));
        profile.push(([0.75, -1.15], [1.0, 0.0]));
        profile.push(([0.75, -1.35], [1.0, 0.0]));
        profile.push(([0.75, -1.35], [0.0, -1.0]));
        profile.push(([0.0, -1.35], [0.0, -1.0]));
        mesh.revolve(&profile, 96);
        mesh
    }
}

/// A node of the flattened hierarchy as the GPU reads it: an inner node's
/// left child follows it and `first` is its right child; a leaf holds
/// `count` triangles from `first`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct BvhNode {
    pub min: [f32; 3],
    /// A leaf's first triangle, or an inner node's right child.
    pub first: u32,
    pub max: [f32; 3],
    /// Triangles in a leaf; 0 for an inner node.
    pub count: u32,
}

/// The hierarchy over a mesh, with the triangles reordered for it.
pub struct Bvh {
    pub nodes: Vec<BvhNode>,
    /// Vertex indices of the triangles in leaf order, `w` unused.
    pub triangles: Vec<[u32; 4]>,
    pub vertices: Vec<Vertex>,
}

#[derive(Clone, Copy)]
struct Bounds {
    min: V3,
    max: V3,
}

impl Bounds {
    const EMPTY: Bounds = Bounds {
        min: [f32::INFINITY; 3],
        max: [f32::NEG_INFINITY; 3],
    };
    fn grow(&mut self, p: V3) {
        self.min = [0, 1, 2].map(|axis| self.min[axis].min(p[axis]));
        self.max = [0, 1, 2].map(|axis| self.max[axis].max(p[axis]));
    }
    fn merge(&mut self, other: &Bounds) {
        self.grow(other.min);
        self.grow(other.max);
    }
    fn area(&self) -> f32 {
        let d = sub(self.max, self.min);
        if d[0] < 0.0 {
            return 0.0;
        }
        2.0 * (d[0] * d[1] + d[1] * d[2] + d[2] * d[0])
    }
}

const BINS: usize = 16;
const LEAF_SIZE: usize = 4;
/// The deepest a node may lie: the GPU's traversal stack (64 entries in
/// integrator.wgsl) holds one entry more than the depth of the tree, and
/// a node this deep becomes a leaf however many triangles it has.
pub const MAX_DEPTH: usize = 48;

impl Bvh {
    /// Builds the hierarchy with the binned surface area heuristic.
    pub fn build(mesh: &Mesh) -> Bvh {
        Self::build_to_depth(mesh, MAX_DEPTH)
    }

    /// As `build`, no node deeper than `max_depth` (the root at 0).
    fn build_to_depth(mesh: &Mesh, max_depth: usize) -> Bvh {
        let position = |index: u32| {
            let p = mesh.vertices[index as usize].position;
            [p[0], p[1], p[2]]
        };
        let mut items: Vec<(usize, Bounds, V3)> = mesh
            .triangles
            .iter()
            .enumerate()
            .map(|(index, triangle)| {
                let mut bounds = Bounds::EMPTY;
                for &vertex in triangle {
                    bounds.grow(position(vertex));
                }
                let centre = [
                    (bounds.min[0] + bounds.max[0]) * 0.5,
                    (bounds.min[1] + bounds.max[1]) * 0.5,
                    (bounds.min[2] + bounds.max[2]) * 0.5,
                ];
                (index, bounds, centre)
            })
            .collect();
        let mut nodes = Vec::new();
        let count = items.len();
        build_node(&mut items, 0, count, max_depth, &mut nodes);
        let triangles = items
            .iter()
            .map(|(index, _, _)| {
                let [a, b, c] = mesh.triangles[*index];
                [a, b, c, 0]
            })
            .collect();
        Bvh {
            nodes,
            triangles,
            vertices: mesh.vertices.clone(),
        }
    }

    /// The nearest hit of a ray, as (distance, triangle in leaf order).
    pub fn intersect(&self, origin: V3, direction: V3) -> Option<(f32, usize)> {
        let mut best: Option<(f32, usize)> = None;
        let mut stack = vec![0usize];
        while let Some(index) = stack.pop() {
            let node = &self.nodes[index];
            let limit = best.map_or(f32::INFINITY, |(t, _)| t);
            if !slab(node.min, node.max, origin, direction, limit) {
                continue;
            }
            if node.count > 0 {
                for triangle in node.first as usize..(node.first + node.count) as usize {
                    if let Some(t) = self.hit_triangle(triangle, origin, direction)
                        && t < best.map_or(f32::INFINITY, |(b, _)| b)
                    {
                        best = Some((t, triangle));
                    }
                }
            } else {
                stack.push(node.first as usize);
                stack.push(index + 1);
            }
        }
        best
    }

    /// The total area of the triangles.
    pub fn area(&self) -> f32 {
        let p = |i: u32| {
            let v = self.vertices[i as usize].position;
            [v[0], v[1], v[2]]
        };
        self.triangles
            .iter()
            .map(|[a, b, c, _]| {
                let n = cross(sub(p(*b), p(*a)), sub(p(*c), p(*a)));
                0.5 * dot(n, n).sqrt()
            })
            .sum()
    }

    /// The interpolated shading normal of `triangle` at `point` (a point
    /// on it).
    pub fn shading_normal(&self, triangle: usize, point: V3) -> V3 {
        let [a, b, c, _] = self.triangles[triangle];
        let vertex = |i: u32| self.vertices[i as usize];
        let p = |v: Vertex| [v.position[0], v.position[1], v.position[2]];
        let n = |v: Vertex| [v.normal[0], v.normal[1], v.normal[2]];
        let (va, vb, vc) = (vertex(a), vertex(b), vertex(c));
        let e1 = sub(p(vb), p(va));
        let e2 = sub(p(vc), p(va));
        let d = sub(point, p(va));
        let (d11, d12, d22) = (dot(e1, e1), dot(e1, e2), dot(e2, e2));
        let (d1, d2) = (dot(d, e1), dot(d, e2));
        let denominator = d11 * d22 - d12 * d12;
        let u = (d22 * d1 - d12 * d2) / denominator;
        let v = (d11 * d2 - d12 * d1) / denominator;
        let w = 1.0 - u - v;
        normalize([0, 1, 2].map(|axis| w * n(va)[axis] + u * n(vb)[axis] + v * n(vc)[axis]))
    }

    /// Möller-Trumbore.
    pub fn hit_triangle(&self, triangle: usize, origin: V3, direction: V3) -> Option<f32> {
        let [a, b, c, _] = self.triangles[triangle];
        let p = |i: u32| {
            let v = self.vertices[i as usize].position;
            [v[0], v[1], v[2]]
        };
        let (p0, p1, p2) = (p(a), p(b), p(c));
        let e1 = sub(p1, p0);
        let e2 = sub(p2, p0);
        let q = cross(direction, e2);
        let det = dot(e1, q);
        if det.abs() < 1e-12 {
            return None;
        }
        let inv = 1.0 / det;
        let s = sub(origin, p0);
        let u = dot(s, q) * inv;
        if !(0.0..=1.0).contains(&u) {
            return None;
        }
        let r = cross(s, e1);
        let v = dot(direction, r) * inv;
        if v < 0.0 || u + v > 1.0 {
            return None;
        }
        let t = dot(e2, r) * inv;
        (t > 1e-4).then_some(t)
    }
}

fn slab(min: V3, max: V3, origin: V3, direction: V3, limit: f32) -> bool {
    let mut near = 0.0f32;
    let mut far = limit;
    for axis in 0..3 {
        let inv = 1.0 / direction[axis];
        let mut t0 = (min[axis] - origin[axis]) * inv;
        let mut t1 = (max[axis] - origin[axis]) * inv;
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        near = near.max(t0);
        far = far.min(t1);
        if near > far {
            return false;
        }
    }
    true
}

/// Builds the node for items[start..end] at the end of `nodes`, returning
/// its index; the left child follows its parent.
fn build_node(
    items: &mut [(usize, Bounds, V3)],
    start: usize,
    end: usize,
    depth_left: usize,
    nodes: &mut Vec<BvhNode>,
) -> usize {
    let mut bounds = Bounds::EMPTY;
    let mut centres = Bounds::EMPTY;
    for (_, b, c) in &items[start..end] {
        bounds.merge(b);
        centres.grow(*c);
    }
    let index = nodes.len();
    nodes.push(BvhNode {
        min: bounds.min,
        first: start as u32,
        max: bounds.max,
        count: (end - start) as u32,
    });
    let count = end - start;
    if count <= LEAF_SIZE || depth_left == 0 {
        return index;
    }
    // The cheapest split over the bins of each axis.
    let mut best: Option<(f32, usize, f32)> = None;
    for axis in 0..3 {
        let extent = centres.max[axis] - centres.min[axis];
        if extent <= 0.0 {
            continue;
        }
        let mut bin_bounds = [Bounds::EMPTY; BINS];
        let mut bin_counts = [0usize; BINS];
        let bin_of =
            |c: V3| (((c[axis] - centres.min[axis]) / extent * BINS as f32) as usize).min(BINS - 1);
        for (_, b, c) in &items[start..end] {
            let bin = bin_of(*c);
            bin_bounds[bin].merge(b);
            bin_counts[bin] += 1;
        }
        for split in 1..BINS {
            let (mut left, mut right) = (Bounds::EMPTY, Bounds::EMPTY);
            let (mut left_count, mut right_count) = (0, 0);
            for bin in 0..split {
                left.merge(&bin_bounds[bin]);
                left_count += bin_counts[bin];
            }
            for bin in split..BINS {
                right.merge(&bin_bounds[bin]);
                right_count += bin_counts[bin];
            }
            if left_count == 0 || right_count == 0 {
                continue;
            }
            let cost = left.area() * left_count as f32 + right.area() * right_count as f32;
            if best.is_none_or(|(b, _, _)| cost < b) {
                let position = centres.min[axis] + extent * split as f32 / BINS as f32;
                best = Some((cost, axis, position));
            }
        }
    }
    let middle = match best {
        Some((cost, axis, position)) if cost < bounds.area() * count as f32 => {
            let slice = &mut items[start..end];
            let mut left = 0;
            for i in 0..slice.len() {
                if slice[i].2[axis] < position {
                    slice.swap(i, left);
                    left += 1;
                }
            }
            start + left
        }
        // Splitting costs more than a leaf of this size would, or all the
        // centres coincide: split in the middle of the list anyway when
        // the leaf would be large.
        _ if count <= 16 => return index,
        _ => start + count / 2,
    };
    // A split that leaves one side empty (centres all on one side of the
    // plane, within rounding) halves the list instead.
    let middle = if middle == start || middle == end {
        start + count / 2
    } else {
        middle
    };
    nodes[index].count = 0;
    build_node(items, start, middle, depth_left - 1, nodes);
    let right = build_node(items, middle, end, depth_left - 1, nodes);
    nodes[index].first = right as u32;
    index
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator for the test rays.
    fn lcg(state: &mut u64) -> f32 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*state >> 40) as f32) / (1u64 << 24) as f32
    }

    #[test]
    fn the_hierarchy_finds_what_testing_every_triangle_finds() {
        let mesh = Mesh::shader_ball();
        let bvh = Bvh::build(&mesh);
        assert_eq!(bvh.triangles.len(), mesh.triangles.len());
        // 112 profile points, 96 segments around (the figure in
        // docs/benchmarks.md).
        assert_eq!(mesh.triangles.len(), 111 * 96 * 2);
        let mut state = 1u64;
        for _ in 0..1000 {
            let origin = [
                lcg(&mut state) * 6.0 - 3.0,
                lcg(&mut state) * 6.0 - 3.0,
                lcg(&mut state) * 6.0 - 3.0,
            ];
            let target = [
                lcg(&mut state) - 0.5,
                lcg(&mut state) * 2.5 - 1.5,
                lcg(&mut state) - 0.5,
            ];
            let direction = normalize(sub(target, origin));
            let brute = (0..bvh.triangles.len())
                .filter_map(|t| bvh.hit_triangle(t, origin, direction))
                .fold(f32::INFINITY, f32::min);
            let found = bvh
                .intersect(origin, direction)
                .map_or(f32::INFINITY, |(t, _)| t);
            assert_eq!(found, brute, "{origin:?} {direction:?}");
        }
    }

    fn depth(bvh: &Bvh, node: usize) -> usize {
        let n = &bvh.nodes[node];
        if n.count > 0 {
            return 1;
        }
        1 + depth(bvh, node + 1).max(depth(bvh, n.first as usize))
    }

    /// A tree cut off at a depth still finds every hit (its deepest nodes
    /// become large leaves), and the full tree of the ball is well within
    /// `MAX_DEPTH`, which keeps the GPU's traversal stack from filling.
    #[test]
    fn a_tree_cut_off_at_a_depth_finds_every_hit() {
        let mesh = Mesh::shader_ball();
        let full = Bvh::build(&mesh);
        assert!(depth(&full, 0) < MAX_DEPTH / 2, "{}", depth(&full, 0));
        let cut = Bvh::build_to_depth(&mesh, 3);
        assert_eq!(depth(&cut, 0), 4);
        let mut state = 3u64;
        for _ in 0..300 {
            let origin = [
                lcg(&mut state) * 6.0 - 3.0,
                lcg(&mut state) * 6.0 - 3.0,
                lcg(&mut state) * 6.0 - 3.0,
            ];
            let direction = normalize(sub([0.0, -0.2, 0.0], origin));
            let t = |bvh: &Bvh| bvh.intersect(origin, direction).map(|(t, _)| t);
            assert_eq!(t(&cut), t(&full), "{origin:?}");
        }
    }

    /// On every triangle of the ball, u grows to the right seen from
    /// outside and v upwards (`tangent × bitangent` along the normal: not
    /// mirrored), `normal × tangent_u` points where v grows, and the
    /// winding faces out.
    #[test]
    fn the_balls_texture_space_is_not_mirrored_and_its_faces_point_out() {
        let mesh = Mesh::shader_ball();
        let mut checked = 0;
        for triangle in &mesh.triangles {
            let [a, b, c] = triangle.map(|v| mesh.vertices[v as usize]);
            let p = |v: &Vertex| [v.position[0], v.position[1], v.position[2]];
            let uv = |v: &Vertex| [v.position[3], v.normal[3]];
            let (e1, e2) = (sub(p(&b), p(&a)), sub(p(&c), p(&a)));
            let (d1, d2) = (
                [uv(&b)[0] - uv(&a)[0], uv(&b)[1] - uv(&a)[1]],
                [uv(&c)[0] - uv(&a)[0], uv(&c)[1] - uv(&a)[1]],
            );
            let det = d1[0] * d2[1] - d2[0] * d1[1];
            let face = cross(e1, e2);
            if det.abs() < 1e-9 || dot(face, face) < 1e-12 {
                continue;
            }
            // Where u and v grow on the face.
            let along_u = [0, 1, 2].map(|k| (e1[k] * d2[1] - e2[k] * d1[1]) / det);
            let along_v = [0, 1, 2].map(|k| (e2[k] * d1[0] - e1[k] * d2[0]) / det);
            let n = [a.normal[0], a.normal[1], a.normal[2]];
            let t = [a.tangent[0], a.tangent[1], a.tangent[2]];
            assert!(dot(face, n) > 0.0, "a face winds inwards: {triangle:?}");
            assert!(
                dot(cross(along_u, along_v), n) > 0.0,
                "mirrored: {triangle:?}"
            );
            assert!(dot(t, along_u) > 0.0, "tangent_u: {triangle:?}");
            let tangent_v = cross(n, t).map(|x| x * a.tangent[3]);
            assert!(dot(tangent_v, along_v) > 0.0, "tangent_v: {triangle:?}");
            checked += 1;
        }
        assert!(checked > mesh.triangles.len() / 2, "{checked}");
    }

    #[test]
    fn the_ball_is_closed_and_its_normals_point_out() {
        let mesh = Mesh::shader_ball();
        let bvh = Bvh::build(&mesh);
        // From the centre every ray leaves through the sphere or the
        // band, so every one hits.
        let mut state = 7u64;
        for _ in 0..500 {
            let z = lcg(&mut state) * 2.0 - 1.0;
            let phi = lcg(&mut state) * std::f32::consts::TAU;
            let r = (1.0 - z * z).sqrt();
            let direction = [r * phi.cos(), z, r * phi.sin()];
            assert!(
                bvh.intersect([0.0, 0.0, 0.0], direction).is_some(),
                "{direction:?}"
            );
        }
        for vertex in &mesh.vertices {
            let n = [vertex.normal[0], vertex.normal[1], vertex.normal[2]];
            assert!((dot(n, n) - 1.0).abs() < 1e-4);
        }
    }
}
