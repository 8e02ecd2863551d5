// Texture lookups of MDL 1.4 section 20.3 over the textures packed in
// `measured_data` (resources.rs): texture `t` has the header of resource
// `TEXTURE_BASE + t` (texels' offset, width, height, valid), its texels
// RGBA floats row by row from the image's top. MDL's texture space has its
// origin at the image's lower left. An invalid texture reads 0.
// The generated code defines `TEXTURE_BASE` and includes `measured_word`.

fn texture_word(t: i32, slot: u32) -> u32 {
    return measured_word(TEXTURE_BASE + u32(t), slot);
}

fn texture_valid(t: i32) -> bool {
    return texture_word(t, 3u) != 0u;
}

fn texture_width(t: i32) -> i32 {
    return i32(texture_word(t, 1u));
}

fn texture_height(t: i32) -> i32 {
    return i32(texture_word(t, 2u));
}

// The texel at column x, row y from the bottom; 0 outside the image.
fn texture_texel(t: i32, coord: vec2<i32>) -> vec4<f32> {
    let w = texture_width(t);
    let h = texture_height(t);
    if !texture_valid(t) || coord.x < 0 || coord.y < 0 || coord.x >= w || coord.y >= h {
        return vec4<f32>(0.0);
    }
    let k = texture_word(t, 0u) + 4u * u32((h - 1 - coord.y) * w + coord.x);
    return vec4<f32>(measured_data[k], measured_data[k + 1u], measured_data[k + 2u], measured_data[k + 3u]);
}

// One integer coordinate of `n` texels wrapped by a `tex::wrap_mode`
// (0 clamp, 1 repeat, 2 mirrored repeat, 3 clip: clamped here, the
// lookup returns 0 outside).
fn texture_wrap(i: i32, n: i32, mode: i32) -> i32 {
    switch mode {
        case 1: {
            return ((i % n) + n) % n;
        }
        case 2: {
            let p = ((i % (2 * n)) + 2 * n) % (2 * n);
            return select(p, 2 * n - 1 - p, p >= n);
        }
        default: {
            return clamp(i, 0, n - 1);
        }
    }
}

// A bilinear lookup at `coord` in the unit square that the crop region
// (fractions of the image, `crop_u` and `crop_v`) spans.
fn texture_lookup(t: i32, coord: vec2<f32>, wrap_u: i32, wrap_v: i32, crop_u: vec2<f32>, crop_v: vec2<f32>) -> vec4<f32> {
    if !texture_valid(t) {
        return vec4<f32>(0.0);
    }
    let outside = (coord < vec2<f32>(0.0)) | (coord > vec2<f32>(1.0));
    if (wrap_u == 3 && outside.x) || (wrap_v == 3 && outside.y) {
        return vec4<f32>(0.0);
    }
    let size = vec2<f32>(f32(texture_width(t)), f32(texture_height(t)));
    let low = vec2<i32>(floor(vec2<f32>(crop_u.x, crop_v.x) * size));
    let high = vec2<i32>(ceil(vec2<f32>(crop_u.y, crop_v.y) * size));
    let extent = max(high - low, vec2<i32>(1));
    let p = coord * vec2<f32>(extent) - 0.5;
    let base = vec2<i32>(floor(p));
    let f = p - floor(p);
    var corners: array<vec4<f32>, 4>;
    for (var k = 0; k < 4; k++) {
        let offset = vec2<i32>(k & 1, k >> 1u);
        let x = texture_wrap(base.x + offset.x, extent.x, wrap_u);
        let y = texture_wrap(base.y + offset.y, extent.y, wrap_v);
        corners[k] = texture_texel(t, low + vec2<i32>(x, y));
    }
    return mix(mix(corners[0], corners[1], f.x), mix(corners[2], corners[3], f.x), f.y);
}

fn texture_lookup_float(t: i32, coord: vec2<f32>, wrap_u: i32, wrap_v: i32, crop_u: vec2<f32>, crop_v: vec2<f32>) -> f32 {
    return texture_lookup(t, coord, wrap_u, wrap_v, crop_u, crop_v).x;
}

fn texture_lookup_float2(t: i32, coord: vec2<f32>, wrap_u: i32, wrap_v: i32, crop_u: vec2<f32>, crop_v: vec2<f32>) -> vec2<f32> {
    return texture_lookup(t, coord, wrap_u, wrap_v, crop_u, crop_v).xy;
}

fn texture_lookup_float3(t: i32, coord: vec2<f32>, wrap_u: i32, wrap_v: i32, crop_u: vec2<f32>, crop_v: vec2<f32>) -> vec3<f32> {
    return texture_lookup(t, coord, wrap_u, wrap_v, crop_u, crop_v).xyz;
}

fn texture_lookup_float4(t: i32, coord: vec2<f32>, wrap_u: i32, wrap_v: i32, crop_u: vec2<f32>, crop_v: vec2<f32>) -> vec4<f32> {
    return texture_lookup(t, coord, wrap_u, wrap_v, crop_u, crop_v);
}

fn texture_texel_float(t: i32, coord: vec2<i32>) -> f32 {
    return texture_texel(t, coord).x;
}

fn texture_texel_float2(t: i32, coord: vec2<i32>) -> vec2<f32> {
    return texture_texel(t, coord).xy;
}

fn texture_texel_float3(t: i32, coord: vec2<i32>) -> vec3<f32> {
    return texture_texel(t, coord).xyz;
}

fn texture_texel_float4(t: i32, coord: vec2<i32>) -> vec4<f32> {
    return texture_texel(t, coord);
}
