// The path tracer: one sample per pixel per dispatch, accumulated. Next-
// event estimation of the environment (cosine-weighted about the normal)
// combined with BSDF sampling by multiple importance sampling (power
// heuristic), Russian roulette after three bounces. Every path ends in one
// of three counters (escaped, absorbed, depth limit) beside the count of
// paths started, so that a test can tell that none was lost.
//
// The scene: the material on the unit sphere at the origin or on a mesh
// (the shader ball) through its hierarchy, optionally above a grey
// diffuse ground plane (plain or checkered).

struct Frame {
    width: u32,
    height: u32,
    sample_index: u32,
    max_depth: u32,
    env_mode: u32,
    ground: u32,
    seed: u32,
    // 0: the analytic unit sphere; 1: the mesh in the buffers below.
    scene: u32,
    env_color: vec4<f32>,
    // x: the ground plane's height.
    scene_params: vec4<f32>,
    // x: 0 the rendered image, 1 the albedo, 2 the shading normal (AOVs,
    // taken at the pixel centre); y: 1 to leave out next-event estimation.
    view: vec4<u32>,
    // The environment map: width, height, and the offsets of its marginal
    // and conditional distributions in `environment_data`.
    environment_map: vec4<u32>,
    // x: the environment's rotation about +y, in radians; y: the object's
    // area; z: the firefly clamp (0: none).
    environment_params: vec4<f32>,
    // The rows this dispatch traces: the first and how many (a sample may
    // be split into bands so that no submission stalls a window).
    band: vec4<u32>,
    camera_position: vec4<f32>,
    // xyz: forward; w: tan(vertical fov / 2).
    camera_forward: vec4<f32>,
    camera_right: vec4<f32>,
    camera_up: vec4<f32>,
}

@group(0) @binding(0) var<uniform> frame: Frame;
@group(0) @binding(1) var<storage, read> params: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read_write> accumulation: array<vec4<f32>>;
// started, escaped, absorbed, depth limit; the rays traced; the samples
// dropped as not finite. Each counter is 64 bits, as a (low, high) pair of words: a long render
// traces more than 2^32 rays.
@group(0) @binding(3) var<storage, read_write> counters: array<atomic<u32>, 12>;

struct Vertex {
    // xyz: position; w: u.
    position: vec4<f32>,
    // xyz: normal; w: v.
    normal: vec4<f32>,
    tangent: vec4<f32>,
}

// An inner node's left child follows it, `first` is its right child; a
// leaf holds `count` triangles from `first`.
struct Node {
    min: vec3<f32>,
    first: u32,
    max: vec3<f32>,
    count: u32,
}

@group(0) @binding(4) var<storage, read> vertices: array<Vertex>;
@group(0) @binding(5) var<storage, read> triangles: array<vec4<u32>>;
@group(0) @binding(6) var<storage, read> nodes: array<Node>;
// The texels (three floats each), then the marginal and the conditional
// distributions (environment.rs).
@group(0) @binding(7) var<storage, read> environment_data: array<f32>;
// The material's measured data (MBSDF tables and light profiles,
// resources.rs), or one unused float.
@group(0) @binding(8) var<storage, read> measured_data: array<f32>;

const COUNT_STARTED: u32 = 0u;
const COUNT_ESCAPED: u32 = 1u;
const COUNT_ABSORBED: u32 = 2u;
const COUNT_DEPTH_LIMIT: u32 = 3u;
const COUNT_RAYS: u32 = 4u;
// Samples whose radiance was not finite (a NaN or an infinity from a
// material function, say), dropped: left in, one would keep its pixel
// NaN until the render restarts.
const COUNT_NON_FINITE: u32 = 5u;

var<private> rays_traced: u32;

const HIT_NONE: u32 = 0u;
const HIT_SPHERE: u32 = 1u;
const HIT_GROUND: u32 = 2u;

// The ground's albedo at `uv` (world x and -z): a plain grey (`ground` 1)
// or the SDK thumbnails' checker of light and dark tiles half a unit wide
// (`ground` 2).
fn ground_albedo(uv: vec2<f32>) -> vec3<f32> {
    if frame.ground == GROUND_CHECKER {
        let tile = vec2<i32>(floor(uv * 2.0));
        if ((tile.x + tile.y) & 1) == 0 {
            return vec3<f32>(0.8);
        }
        return vec3<f32>(0.2);
    }
    return vec3<f32>(0.5);
}

var<private> rng_state: u32;

fn pcg(v: u32) -> u32 {
    let state = v * 747796405u + 2891336453u;
    let word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

fn random() -> f32 {
    rng_state = pcg(rng_state);
    return f32(rng_state >> 8u) * (1.0 / 16777216.0);
}

fn random3() -> vec3<f32> {
    return vec3<f32>(random(), random(), random());
}

fn luminance(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
}

// The map's texture coordinates of a direction (environment.rs's
// `direction` inverted), after the rotation.
fn environment_uv(dir: vec3<f32>) -> vec2<f32> {
    let angle = frame.environment_params.x;
    let c = cos(angle);
    let s = sin(angle);
    let d = vec3<f32>(c * dir.x + s * dir.z, dir.y, -s * dir.x + c * dir.z);
    var phi = atan2(d.x, -d.z);
    if phi < 0.0 {
        phi += 2.0 * PI;
    }
    return vec2<f32>(phi / (2.0 * PI), acos(clamp(d.y, -1.0, 1.0)) / PI);
}

fn environment_direction(uv: vec2<f32>) -> vec3<f32> {
    let theta = uv.y * PI;
    let phi = uv.x * 2.0 * PI;
    let d = vec3<f32>(sin(theta) * sin(phi), cos(theta), -sin(theta) * cos(phi));
    let angle = frame.environment_params.x;
    let c = cos(angle);
    let s = sin(angle);
    return vec3<f32>(c * d.x - s * d.z, d.y, s * d.x + c * d.z);
}

fn texel_of(uv: vec2<f32>) -> vec2<u32> {
    let size = frame.environment_map.xy;
    return vec2<u32>(
        min(u32(uv.x * f32(size.x)), size.x - 1u),
        min(u32(uv.y * f32(size.y)), size.y - 1u),
    );
}

fn environment(dir: vec3<f32>) -> vec3<f32> {
    if frame.env_mode == ENVIRONMENT_UNIFORM {
        return frame.env_color.xyz;
    }
    let texel = texel_of(environment_uv(dir));
    let i = 3u * (texel.y * frame.environment_map.x + texel.x);
    return vec3<f32>(environment_data[i], environment_data[i + 1u], environment_data[i + 2u])
        * frame.env_color.xyz;
}

// The last index i in [0, count) with cdf[start + i] <= value.
fn find_interval(start: u32, count: u32, value: f32) -> u32 {
    var low = 0u;
    var high = count;
    while high - low > 1u {
        let middle = (low + high) / 2u;
        if environment_data[start + middle] <= value {
            low = middle;
        } else {
            high = middle;
        }
    }
    return low;
}

// The density, per solid angle, with which `sample_environment` picks a
// direction.
fn environment_pdf(dir: vec3<f32>) -> f32 {
    let uv = environment_uv(dir);
    let texel = texel_of(uv);
    let size = frame.environment_map.xy;
    let marginal = frame.environment_map.z;
    let row = frame.environment_map.w + texel.y * (size.x + 1u);
    let p_row = (environment_data[marginal + texel.y + 1u] - environment_data[marginal + texel.y]) * f32(size.y);
    let p_column = (environment_data[row + texel.x + 1u] - environment_data[row + texel.x]) * f32(size.x);
    let sin_theta = sin(uv.y * PI);
    if sin_theta <= 0.0 {
        return 0.0;
    }
    return p_row * p_column / (2.0 * PI * PI * sin_theta);
}

struct LightSample {
    dir: vec3<f32>,
    pdf: f32,
}

// A direction towards the environment: by the map's distributions, or
// cosine-weighted about `n` for a uniform environment.
fn sample_environment(basis: mat3x3<f32>) -> LightSample {
    if frame.env_mode == ENVIRONMENT_UNIFORM {
        let local = cosine_hemisphere(vec2<f32>(random(), random()));
        return LightSample(basis * local, local.z / PI);
    }
    let size = frame.environment_map.xy;
    let marginal = frame.environment_map.z;
    let u = random();
    let y = find_interval(marginal, size.y + 1u, u);
    let row = frame.environment_map.w + y * (size.x + 1u);
    let v = random();
    let x = find_interval(row, size.x + 1u, v);
    let r0 = environment_data[marginal + y];
    let r1 = environment_data[marginal + y + 1u];
    let c0 = environment_data[row + x];
    let c1 = environment_data[row + x + 1u];
    let fy = select(0.5, (u - r0) / (r1 - r0), r1 > r0);
    let fx = select(0.5, (v - c0) / (c1 - c0), c1 > c0);
    let uv = vec2<f32>((f32(x) + clamp(fx, 0.0, 1.0)) / f32(size.x), (f32(y) + clamp(fy, 0.0, 1.0)) / f32(size.y));
    let dir = environment_direction(uv);
    return LightSample(dir, environment_pdf(dir));
}

// The density with which `sample_environment` would have found `dir`
// from a surface with normal `n`.
fn light_pdf_of(dir: vec3<f32>, n: vec3<f32>) -> f32 {
    if frame.view.y != 0u {
        return 0.0;
    }
    if frame.env_mode == ENVIRONMENT_UNIFORM {
        return max(dot(dir, n), 0.0) / PI;
    }
    return environment_pdf(dir);
}

// `normal` is the interpolated normal, pointing out of the object; `uv`
// and `tangent` the texture coordinates and the tangent along u there,
// `handedness` the sign that makes `handedness · (normal × tangent)` the
// direction v grows in.
struct Hit {
    kind: u32,
    t: f32,
    position: vec3<f32>,
    normal: vec3<f32>,
    uv: vec2<f32>,
    tangent: vec3<f32>,
    handedness: f32,
}

fn no_hit(limit: f32) -> Hit {
    return Hit(HIT_NONE, limit, vec3<f32>(0.0), vec3<f32>(0.0, 1.0, 0.0), vec2<f32>(0.0), vec3<f32>(1.0, 0.0, 0.0), 1.0);
}

// Where the ray enters the node's box, or 1e30 when it misses it before
// `limit`.
fn slab(node: Node, origin: vec3<f32>, inv_dir: vec3<f32>, limit: f32) -> f32 {
    let t0 = (node.min - origin) * inv_dir;
    let t1 = (node.max - origin) * inv_dir;
    let near = max(max(min(t0.x, t1.x), min(t0.y, t1.y)), max(min(t0.z, t1.z), 0.0));
    let far = min(min(max(t0.x, t1.x), max(t0.y, t1.y)), min(max(t0.z, t1.z), limit));
    if near <= far {
        return near;
    }
    return 1e30;
}

// The nearest triangle of the mesh (or, with `any`, the first found), by
// the hierarchy, nearer child first (Moller-Trumbore per triangle), with
// the shading normal interpolated.
fn intersect_mesh(origin: vec3<f32>, dir: vec3<f32>, limit: f32, any: bool) -> Hit {
    var hit = no_hit(limit);
    var best_triangle = 0u;
    var best_uv = vec2<f32>(0.0);
    let inv_dir = 1.0 / dir;
    var stack: array<u32, 64>;
    var top = 1u;
    stack[0] = 0u;
    while top > 0u {
        top -= 1u;
        let index = stack[top];
        let node = nodes[index];
        if slab(node, origin, inv_dir, hit.t) >= 1e30 {
            continue;
        }
        if node.count > 0u {
            for (var i = node.first; i < node.first + node.count; i++) {
                let tri = triangles[i];
                let p0 = vertices[tri.x].position.xyz;
                let e1 = vertices[tri.y].position.xyz - p0;
                let e2 = vertices[tri.z].position.xyz - p0;
                let q = cross(dir, e2);
                let det = dot(e1, q);
                if abs(det) < 1e-12 {
                    continue;
                }
                let inv = 1.0 / det;
                let s = origin - p0;
                let u = dot(s, q) * inv;
                let r = cross(s, e1);
                let v = dot(dir, r) * inv;
                let t = dot(e2, r) * inv;
                if u >= 0.0 && v >= 0.0 && u + v <= 1.0 && t > 1e-4 && t < hit.t {
                    hit.kind = HIT_SPHERE;
                    hit.t = t;
                    best_triangle = i;
                    best_uv = vec2<f32>(u, v);
                }
            }
            if any && hit.kind != HIT_NONE {
                break;
            }
        } else if top + 2u <= 64u {
            // The farther child goes on the stack first.
            let left = index + 1u;
            let right = node.first;
            let near_left = slab(nodes[left], origin, inv_dir, hit.t);
            let near_right = slab(nodes[right], origin, inv_dir, hit.t);
            if near_left <= near_right {
                if near_right < 1e30 {
                    stack[top] = right;
                    top += 1u;
                }
                if near_left < 1e30 {
                    stack[top] = left;
                    top += 1u;
                }
            } else {
                if near_left < 1e30 {
                    stack[top] = left;
                    top += 1u;
                }
                stack[top] = right;
                top += 1u;
            }
        }
    }
    if hit.kind != HIT_NONE {
        let tri = triangles[best_triangle];
        let w = 1.0 - best_uv.x - best_uv.y;
        let a = vertices[tri.x];
        let b = vertices[tri.y];
        let c = vertices[tri.z];
        let n = w * a.normal.xyz + best_uv.x * b.normal.xyz + best_uv.y * c.normal.xyz;
        hit.position = origin + hit.t * dir;
        hit.normal = normalize(n);
        hit.uv = w * vec2<f32>(a.position.w, a.normal.w) + best_uv.x * vec2<f32>(b.position.w, b.normal.w)
            + best_uv.y * vec2<f32>(c.position.w, c.normal.w);
        hit.tangent = w * a.tangent.xyz + best_uv.x * b.tangent.xyz + best_uv.y * c.tangent.xyz;
        hit.handedness = select(1.0, -1.0, a.tangent.w < 0.0);
    }
    return hit;
}

fn intersect(origin: vec3<f32>, dir: vec3<f32>) -> Hit {
    return trace_ray(origin, dir, false);
}

// Whether anything blocks the ray (a shadow ray: any hit will do).
fn occluded(origin: vec3<f32>, dir: vec3<f32>) -> bool {
    return trace_ray(origin, dir, true).kind != HIT_NONE;
}

fn trace_ray(origin: vec3<f32>, dir: vec3<f32>, any: bool) -> Hit {
    rays_traced += 1u;
    var hit = no_hit(1e30);
    if frame.scene == 1u {
        hit = intersect_mesh(origin, dir, 1e30, any);
    }
    // The unit sphere.
    let b = dot(origin, dir);
    let c = dot(origin, origin) - 1.0;
    let disc = b * b - c;
    if frame.scene == 0u && disc > 0.0 {
        let root = sqrt(disc);
        var t = -b - root;
        if t <= 1e-4 {
            t = -b + root;
        }
        if t > 1e-4 && t < hit.t {
            let p = origin + t * dir;
            // u around the vertical axis from +x towards -z, v from the
            // bottom to the top, the tangent along u: as the shader ball.
            let n = normalize(p);
            let phi = atan2(-n.z, n.x);
            let uv = vec2<f32>(fract(phi / (2.0 * PI) + 1.0), acos(clamp(-n.y, -1.0, 1.0)) / PI);
            var tangent = vec3<f32>(1.0, 0.0, 0.0);
            if n.x * n.x + n.z * n.z > 1e-12 {
                tangent = normalize(vec3<f32>(n.z, 0.0, -n.x));
            }
            hit = Hit(HIT_SPHERE, t, p, n, uv, tangent, 1.0);
        }
    }
    if frame.ground != GROUND_NONE && dir.y < 0.0 {
        let t = (frame.scene_params.x - origin.y) / dir.y;
        if t > 1e-4 && t < hit.t {
            let p = origin + t * dir;
            // u along +x and v along -z: unmirrored seen from above.
            hit = Hit(HIT_GROUND, t, p, vec3<f32>(0.0, 1.0, 0.0), vec2<f32>(p.x, -p.z), vec3<f32>(1.0, 0.0, 0.0), 1.0);
        }
    }
    return hit;
}

// The shading state of the material at a hit (section 19): the shading
// normal is `geometry.normal`'s value, or the interpolated normal. The
// material's other inputs are then evaluated once, for every lobe and
// every direction of this hit.
fn enter_shading_state(hit: Hit) {
    let tangent_v = hit.handedness * cross(hit.normal, hit.tangent);
    shading_state = ShadingState(hit.position, hit.normal, hit.normal, vec3<f32>(hit.uv, 0.0), hit.tangent, tangent_v);
    var normal = material_normal();
    if !(dot(normal, normal) > 1e-12) {
        normal = hit.normal;
    }
    shading_state.normal = normalize(normal);
    material_evaluate();
}

// The shading frame about `n` with its x axis along the tangent projected
// into the tangent plane, where that is defined.
fn shading_frame(n: vec3<f32>, tangent: vec3<f32>) -> mat3x3<f32> {
    let t = tangent - n * dot(n, tangent);
    if dot(t, t) < 1e-8 {
        return frame_of(n);
    }
    let x = normalize(t);
    return mat3x3<f32>(x, cross(n, x), n);
}

// A shading normal that faces away from the viewer makes the lobes
// scatter from the wrong side: it is bent towards the viewer until the
// viewer is just above its horizon.
fn facing_normal(n: vec3<f32>, to_viewer: vec3<f32>) -> vec3<f32> {
    let c = dot(n, to_viewer);
    if c >= 0.01 {
        return n;
    }
    return normalize(n + (0.01 - c) * to_viewer);
}

fn frame_of(n: vec3<f32>) -> mat3x3<f32> {
    var a = vec3<f32>(1.0, 0.0, 0.0);
    if abs(n.x) > 0.9 {
        a = vec3<f32>(0.0, 1.0, 0.0);
    }
    let t = normalize(cross(a, n));
    let b = cross(n, t);
    return mat3x3<f32>(t, b, n);
}

fn to_local(m: mat3x3<f32>, v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(dot(v, m[0]), dot(v, m[1]), dot(v, m[2]));
}

fn power_heuristic(a: f32, b: f32) -> f32 {
    let a2 = a * a;
    let b2 = b * b;
    if a2 + b2 <= 0.0 {
        return 0.0;
    }
    return a2 / (a2 + b2);
}

// What the material scatters from wo to wi over its non-delta lobes, and
// the density with which the lobe choice and lobe sampling produce wi.
struct Scattering {
    value: vec3<f32>,
    pdf: f32,
}

// `eta`: n_transmitted / n_incident for the side the path arrives from.
fn scattering(wo: vec3<f32>, wi: vec3<f32>, selection_total: f32, first: u32, end: u32, eta: f32) -> Scattering {
    var value = vec3<f32>(0.0);
    var pdf = 0.0;
    var weights = lobe_weights(wo);
    for (var lobe = first; lobe < end; lobe++) {
        if lobe_is_delta(lobe) {
            continue;
        }
        let weight = weights[lobe];
        value += weight * lobe_eval_eta(lobe, wo, wi, eta);
        pdf += luminance(weight) / selection_total * lobe_pdf_eta(lobe, wo, wi, eta);
    }
    return Scattering(value, pdf);
}

fn mean3(v: vec3<f32>) -> f32 {
    return (v.x + v.y + v.z) / 3.0;
}

// Whether a path goes on after `depth` bounces: not without throughput,
// and after three by Russian roulette on what it carries (`throughput /
// spectral_mean`), the survivors reweighted.
fn survives(depth: u32, throughput: ptr<function, vec3<f32>>, spectral_mean: f32) -> bool {
    let value = *throughput;
    if luminance(value) <= 0.0 {
        return false;
    }
    if depth >= 3u {
        let carried = value / spectral_mean;
        let q = min(max(carried.x, max(carried.y, carried.z)), 0.95);
        if random() >= q {
            return false;
        }
        *throughput = value / q;
    }
    return true;
}

fn end_path(counter: u32) {
    count(counter, 1u);
}

fn count(counter: u32, amount: u32) {
    let before = atomicAdd(&counters[2u * counter], amount);
    if before > 0xffffffffu - amount {
        atomicAdd(&counters[2u * counter + 1u], 1u);
    }
}

// Neither NaN nor infinite: the exponent bits are not all set.
fn finite3(v: vec3<f32>) -> bool {
    let exponent = vec3<u32>(0x7f800000u);
    return all((bitcast<vec3<u32>>(v) & exponent) != exponent);
}

@compute @workgroup_size(8, 8)
fn trace(@builtin(global_invocation_id) invocation: vec3<u32>) {
    let id = vec3<u32>(invocation.x, invocation.y + frame.band.x, 0u);
    if id.x >= frame.width || id.y >= frame.height || invocation.y >= frame.band.y {
        return;
    }
    let pixel = id.y * frame.width + id.x;
    rng_state = pcg(pixel ^ pcg(frame.sample_index * 9781u + frame.seed));
    rays_traced = 0u;
    count(COUNT_STARTED, 1u);

    let aspect = f32(frame.width) / f32(frame.height);
    var jitter = vec2<f32>(random(), random());
    if frame.view.x != VIEW_BEAUTY {
        jitter = vec2<f32>(0.5);
    }
    let ndc = vec2<f32>(
        (f32(id.x) + jitter.x) / f32(frame.width) * 2.0 - 1.0,
        1.0 - (f32(id.y) + jitter.y) / f32(frame.height) * 2.0,
    );
    let tan_half = frame.camera_forward.w;
    var dir = normalize(
        frame.camera_forward.xyz
            + ndc.x * tan_half * aspect * frame.camera_right.xyz
            + ndc.y * tan_half * frame.camera_up.xyz,
    );
    var origin = frame.camera_position.xyz;
    var throughput = vec3<f32>(1.0);
    // Spectral MIS in coloured media (pbrt-v4's `r_u`): one hero channel
    // per path samples the free-flight distances, `spectral` holds each
    // channel's path density relative to the hero's, and a contribution is
    // `throughput / mean(spectral)`: the balance heuristic over the three
    // channels' strategies for the whole path.
    let hero = min(u32(random() * 3.0), 2u);
    var spectral = vec3<f32>(1.0);
    var radiance = vec3<f32>(0.0);
    // The density with which NEE would have found the direction of the
    // last bounce; 0 after the camera and after delta lobes.
    var light_pdf = 0.0;
    var bsdf_pdf = 0.0;
    var ended = false;

    for (var depth = 0u; depth < frame.max_depth; depth++) {
        let hit = intersect(origin, dir);
        if frame.view.x != VIEW_BEAUTY {
            // An AOV: what the camera ray meets, without transport (the
            // loop's ray, so that the traversal is compiled once less).
            var value = vec3<f32>(0.0);
            if hit.kind == HIT_SPHERE {
                enter_shading_state(hit);
                var n = shading_state.normal;
                let back = dot(dir, hit.normal) > 0.0;
                if back {
                    n = -n;
                }
                shading_basis = shading_frame(facing_normal(n, -dir), hit.tangent);
                if frame.view.x == VIEW_NORMAL {
                    value = shading_state.normal * 0.5 + vec3<f32>(0.5);
                } else {
                    // The lobes of the side seen: a thin-walled backface's
                    // own (13.1).
                    var first = 0u;
                    var end = FRONT_COUNT;
                    if back && THIN_WALLED {
                        first = BACK_FIRST;
                        end = BACK_FIRST + BACK_COUNT;
                    }
                    let wo = to_local(shading_basis, -dir);
                    var weights = lobe_weights(wo);
                    for (var lobe = first; lobe < end; lobe++) {
                        value += weights[lobe] * lobe_tint(lobe);
                    }
                }
            } else if hit.kind == HIT_GROUND {
                if frame.view.x == VIEW_NORMAL {
                    value = hit.normal * 0.5 + vec3<f32>(0.5);
                } else {
                    value = ground_albedo(hit.uv);
                }
            }
            end_path(COUNT_ESCAPED);
            accumulate(pixel, value);
            return;
        }
        if hit.kind == HIT_NONE {
            var weight = 1.0;
            if light_pdf > 0.0 {
                weight = power_heuristic(bsdf_pdf, light_pdf);
            }
            radiance += throughput / mean3(spectral) * environment(dir) * weight;
            end_path(COUNT_ESCAPED);
            ended = true;
            break;
        }
        let outside = dot(dir, hit.normal) < 0.0;
        if hit.kind == HIT_SPHERE {
            enter_shading_state(hit);
        }
        // The segment just travelled lay inside the object: Beer-Lambert
        // absorption, or a scattering medium (13.1 `material_volume`).
        if hit.kind == HIT_SPHERE && !outside && !THIN_WALLED {
            if MEDIUM_SCATTERS {
                // Free flight by the hero channel's extinction.
                let sigma_s = material_scattering();
                let sigma_t = material_absorption() + sigma_s;
                var t = 1e30;
                if sigma_t[hero] > 0.0 {
                    t = -log(max(1.0 - random(), 1e-30)) / sigma_t[hero];
                }
                if t < hit.t {
                    let transmittance = exp(-sigma_t * t);
                    let density = sigma_t * transmittance;
                    throughput *= sigma_s * transmittance / density[hero];
                    spectral *= density / density[hero];
                    origin = origin + t * dir;
                    dir = hg_sample(dir, material_directional_bias(), vec2<f32>(random(), random()));
                    // The environment is behind the object's surface: no
                    // next-event estimation from inside, and the surface
                    // is reached by this sampled direction.
                    light_pdf = 0.0;
                    if !survives(depth, &throughput, mean3(spectral)) {
                        end_path(COUNT_ABSORBED);
                        ended = true;
                        break;
                    }
                    continue;
                }
                let transmittance = exp(-sigma_t * hit.t);
                throughput *= transmittance / transmittance[hero];
                spectral *= transmittance / transmittance[hero];
            } else {
                throughput *= exp(-material_absorption() * hit.t);
            }
        }
        // `side`: the interpolated normal on the viewer's side, which
        // says where a ray leaves; `n`: the shading normal there.
        var side = hit.normal;
        var n = hit.normal;
        if hit.kind == HIT_SPHERE {
            n = shading_state.normal;
        }
        if !outside {
            side = -side;
            n = -n;
        }
        n = facing_normal(n, -dir);
        let basis = shading_frame(n, hit.tangent);
        shading_basis = basis;
        let wo = to_local(basis, -dir);
        let position = hit.position + side * 1e-4;

        // The next-event estimate of this bounce, added once its shadow ray
        // (traced at one place for both branches) finds the way clear; and
        // whether the path ends here.
        var shadow_value = vec3<f32>(0.0);
        var shadow_origin = position;
        var shadow_dir = n;
        var absorbed = false;
        if hit.kind == HIT_GROUND {
            // The ground: a grey or checkered Lambertian, with the same
            // estimators.
            let albedo = ground_albedo(hit.uv);
            if frame.view.y == 0u {
                let light = sample_environment(basis);
                let cos_l = dot(light.dir, n);
                if light.pdf > 0.0 && cos_l > 0.0 {
                    let value = albedo * (cos_l / PI);
                    shadow_dir = light.dir;
                    shadow_value = throughput / mean3(spectral) * value * environment(light.dir)
                        * (power_heuristic(light.pdf, cos_l / PI) / light.pdf);
                }
            }
            let wi = cosine_hemisphere(vec2<f32>(random(), random()));
            throughput *= albedo;
            dir = basis * wi;
            light_pdf = light_pdf_of(dir, n);
            bsdf_pdf = wi.z / PI;
            origin = position;
        } else {
            // Cut-out opacity: the path passes through the rest.
            if random() >= material_cutout() {
                origin = hit.position + dir * 1e-4;
                light_pdf = 0.0;
                continue;
            }
            // The back of a thin-walled surface scatters and emits by its
            // backface (13.1); inside a closed object the same surface
            // scatters, and nothing emits into the volume.
            let back = !outside;
            var first = 0u;
            var end = FRONT_COUNT;
            if back && THIN_WALLED {
                first = BACK_FIRST;
                end = BACK_FIRST + BACK_COUNT;
            }
            if outside || THIN_WALLED {
                let back_side = back && THIN_WALLED;
                var scale = 1.0;
                if select(FRONT_EMISSION_POWER, BACK_EMISSION_POWER, back_side) {
                    scale = 1.0 / frame.environment_params.y;
                }
                radiance += throughput / mean3(spectral) * material_emission(back_side, -dir) * scale;
            }
            var eta = material_ior();
            if !outside {
                eta = 1.0 / eta;
            }
            if THIN_WALLED {
                eta = material_ior();
            }
            // Choose a lobe by its weight's luminance in one pass (weighted
            // reservoir sampling: lobe k takes the choice with probability
            // w_k / (w_0 + ... + w_k)), noting whether any lobe is smooth.
            // Each function of the lobes is called from as few places as
            // possible: the driver inlines every call, and a structural
            // change compiles each copy.
            var selection_total = 0.0;
            var has_smooth = false;
            var chosen = LOBE_COUNT;
            var chosen_weight = vec3<f32>(0.0);
            var weights = lobe_weights(wo);
            for (var lobe = first; lobe < end; lobe++) {
                let weight = weights[lobe];
                let w = luminance(weight);
                if w > 0.0 {
                    selection_total += w;
                    if random() * selection_total < w {
                        chosen = lobe;
                        chosen_weight = weight;
                    }
                }
                if !lobe_is_delta(lobe) {
                    has_smooth = true;
                }
            }
            if selection_total <= 0.0 || chosen == LOBE_COUNT {
                end_path(COUNT_ABSORBED);
                ended = true;
                break;
            }
            // Next-event estimation of the environment, and the lobe's
            // sample; one evaluation of the material serves both
            // directions (j = 0 the light's, j = 1 the sample's).
            let nee = has_smooth && frame.view.y == 0u;
            var light = LightSample(n, 0.0);
            if nee {
                light = sample_environment(basis);
            }
            let sample = lobe_sample(chosen, wo, random3(), eta);
            var sampled = Scattering(vec3<f32>(0.0), 0.0);
            for (var j = 0u; j < 2u; j++) {
                if j == 0u && !(nee && light.pdf > 0.0) {
                    continue;
                }
                if j == 1u && (!sample.valid || sample.delta) {
                    continue;
                }
                var w = sample.wi;
                if j == 0u {
                    w = to_local(basis, light.dir);
                }
                let s = scattering(wo, w, selection_total, first, end, eta);
                if j == 1u {
                    sampled = s;
                } else if luminance(s.value) > 0.0 {
                    if dot(light.dir, side) < 0.0 {
                        shadow_origin = hit.position - side * 1e-4;
                    }
                    shadow_dir = light.dir;
                    shadow_value = throughput / mean3(spectral) * s.value * environment(light.dir)
                        * (power_heuristic(light.pdf, s.pdf) / light.pdf);
                }
            }
            if !sample.valid {
                absorbed = true;
            } else if sample.delta {
                throughput *= chosen_weight * sample.weight * (selection_total / luminance(chosen_weight));
                light_pdf = 0.0;
            } else if sampled.pdf <= 0.0 {
                absorbed = true;
            } else {
                throughput *= sampled.value / sampled.pdf;
                bsdf_pdf = sampled.pdf;
            }
            if !absorbed {
                dir = basis * sample.wi;
                if !sample.delta {
                    light_pdf = light_pdf_of(dir, n);
                }
                if dot(dir, side) < 0.0 {
                    origin = hit.position - side * 1e-4;
                } else {
                    origin = position;
                }
            }
        }
        if max_channel(shadow_value) > 0.0 && !occluded(shadow_origin, shadow_dir) {
            radiance += shadow_value;
        }
        if absorbed {
            end_path(COUNT_ABSORBED);
            ended = true;
            break;
        }
        if !survives(depth, &throughput, mean3(spectral)) {
            end_path(COUNT_ABSORBED);
            ended = true;
            break;
        }
    }
    if !ended {
        end_path(COUNT_DEPTH_LIMIT);
    }
    // The firefly clamp: a sample brighter than the limit is scaled down
    // to it (biased, so off unless asked for).
    let limit = frame.environment_params.z;
    let brightness = luminance(radiance);
    if limit > 0.0 && brightness > limit {
        radiance *= limit / brightness;
    }
    accumulate(pixel, radiance);
}

// Adds a finished sample to its pixel (the radiance sum and the count of
// samples). One that is not finite is left out, and counted.
fn accumulate(pixel: u32, value: vec3<f32>) {
    count(COUNT_RAYS, rays_traced);
    if !finite3(value) {
        count(COUNT_NON_FINITE, 1u);
        return;
    }
    accumulation[pixel] += vec4<f32>(value, 1.0);
}
