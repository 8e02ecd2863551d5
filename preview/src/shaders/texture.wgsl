// Texture lookups of MDL 1.4 section 20.3 over the textures packed in
// `measured_data` (resources.rs): texture `t` has the header of resource
// `TEXTURE_BASE + t`. A single image's is its texels' offset, width,
// height and 1 (0 for an invalid texture); a uv-tileset's is its tile
// table's offset, the count of tiles along u and v, 2, and the (u, v)
// index of its first tile, the table holding for each tile, row by row
// from that one, its texels' offset, width, height and validity. Texels
// are RGBA floats row by row from the image's top; MDL's texture space
// has its origin at the image's lower left. An invalid texture or a tile
// that does not exist reads 0.
// The generated code defines `TEXTURE_BASE` and includes `measured_word`;
// the header kinds `TEXTURE_SINGLE` and `TEXTURE_TILESET` are the
// prelude's (wgsl_constants.rs).

struct TextureImage {
    offset: u32,
    width: i32,
    height: i32,
    valid: bool,
}

fn texture_word(t: i32, slot: u32) -> u32 {
    return measured_word(TEXTURE_BASE + u32(t), slot);
}

fn texture_is_tileset(t: i32) -> bool {
    return texture_word(t, 3u) == TEXTURE_TILESET;
}

fn texture_valid(t: i32) -> bool {
    return texture_word(t, 3u) != 0u;
}

// The image of uv-tile `tile`: a single image is the tile (0, 0) (20.3).
fn texture_image(t: i32, tile: vec2<i32>) -> TextureImage {
    let kind = texture_word(t, 3u);
    let none = TextureImage(0u, 0, 0, false);
    if kind == TEXTURE_TILESET {
        let first = vec2<i32>(bitcast<i32>(texture_word(t, 4u)), bitcast<i32>(texture_word(t, 5u)));
        let count = vec2<i32>(i32(texture_word(t, 1u)), i32(texture_word(t, 2u)));
        let index = tile - first;
        if any(index < vec2<i32>(0)) || any(index >= count) {
            return none;
        }
        let entry = texture_word(t, 0u) + 4u * u32(index.y * count.x + index.x);
        return TextureImage(
            bitcast<u32>(measured_data[entry]),
            bitcast<i32>(measured_data[entry + 1u]),
            bitcast<i32>(measured_data[entry + 2u]),
            bitcast<u32>(measured_data[entry + 3u]) != 0u,
        );
    }
    if kind != TEXTURE_SINGLE || any(tile != vec2<i32>(0)) {
        return none;
    }
    return TextureImage(texture_word(t, 0u), i32(texture_word(t, 1u)), i32(texture_word(t, 2u)), true);
}

fn texture_width(t: i32, tile: vec2<i32>) -> i32 {
    return texture_image(t, tile).width;
}

fn texture_height(t: i32, tile: vec2<i32>) -> i32 {
    return texture_image(t, tile).height;
}

// The texel at column x, row y from the bottom; 0 outside the image.
fn texture_image_texel(image: TextureImage, coord: vec2<i32>) -> vec4<f32> {
    let w = image.width;
    let h = image.height;
    if !image.valid || coord.x < 0 || coord.y < 0 || coord.x >= w || coord.y >= h {
        return vec4<f32>(0.0);
    }
    let k = image.offset + 4u * u32((h - 1 - coord.y) * w + coord.x);
    return vec4<f32>(measured_data[k], measured_data[k + 1u], measured_data[k + 2u], measured_data[k + 3u]);
}

fn texture_texel(t: i32, coord: vec2<i32>, tile: vec2<i32>) -> vec4<f32> {
    return texture_image_texel(texture_image(t, tile), coord);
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

// A bilinear lookup of one image at `coord` in the unit square that the
// crop region (fractions of the image, `crop_u` and `crop_v`) spans.
fn texture_image_lookup(image: TextureImage, coord: vec2<f32>, wrap_u: i32, wrap_v: i32, crop_u: vec2<f32>, crop_v: vec2<f32>) -> vec4<f32> {
    if !image.valid {
        return vec4<f32>(0.0);
    }
    let outside = (coord < vec2<f32>(0.0)) | (coord > vec2<f32>(1.0));
    if (wrap_u == 3 && outside.x) || (wrap_v == 3 && outside.y) {
        return vec4<f32>(0.0);
    }
    let size = vec2<f32>(f32(image.width), f32(image.height));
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
        corners[k] = texture_image_texel(image, low + vec2<i32>(x, y));
    }
    return mix(mix(corners[0], corners[1], f.x), mix(corners[2], corners[3], f.x), f.y);
}

// A lookup of texture `t`. In a uv-tileset `floor(coord)` selects the
// tile and the fraction is the coordinate in it; the wrap modes and
// crops are ignored there (20.3), and a tile's edge is clamped, not
// blended with its neighbour.
fn texture_lookup(t: i32, coord: vec2<f32>, wrap_u: i32, wrap_v: i32, crop_u: vec2<f32>, crop_v: vec2<f32>) -> vec4<f32> {
    if texture_is_tileset(t) {
        let tile = floor(coord);
        let whole = vec2<f32>(0.0, 1.0);
        return texture_image_lookup(texture_image(t, vec2<i32>(tile)), coord - tile, 0, 0, whole, whole);
    }
    return texture_image_lookup(texture_image(t, vec2<i32>(0)), coord, wrap_u, wrap_v, crop_u, crop_v);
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

fn texture_texel_float(t: i32, coord: vec2<i32>, tile: vec2<i32>) -> f32 {
    return texture_texel(t, coord, tile).x;
}

fn texture_texel_float2(t: i32, coord: vec2<i32>, tile: vec2<i32>) -> vec2<f32> {
    return texture_texel(t, coord, tile).xy;
}

fn texture_texel_float3(t: i32, coord: vec2<i32>, tile: vec2<i32>) -> vec3<f32> {
    return texture_texel(t, coord, tile).xyz;
}

fn texture_texel_float4(t: i32, coord: vec2<i32>, tile: vec2<i32>) -> vec4<f32> {
    return texture_texel(t, coord, tile);
}
