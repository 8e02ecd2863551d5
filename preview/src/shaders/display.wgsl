// The window's view of a progressive render, made on the GPU so that no
// frame reads the accumulation back: each pixel's mean radiance, exposed,
// tone mapped (the ACES fit of Narkowicz 2015, or clamped) and sRGB
// encoded into an 8-bit texture. `output::display` is the same on the CPU
// (for whole images, where every pixel has samples).

struct Settings {
    width: u32,
    height: u32,
    // 0: filmic, 1: none.
    tone_map: u32,
    // 2^exposure.
    scale: f32,
}

@group(0) @binding(0) var<uniform> settings: Settings;
@group(0) @binding(1) var<storage, read> accumulation: array<vec4<f32>>;
@group(0) @binding(2) var shown: texture_storage_2d<rgba8unorm, write>;

fn filmic(x: vec3<f32>) -> vec3<f32> {
    let v = max(x, vec3<f32>(0.0));
    return (v * (2.51 * v + 0.03)) / (v * (2.43 * v + 0.59) + 0.14);
}

// The sRGB transfer function (IEC 61966-2-1).
fn srgb(linear: vec3<f32>) -> vec3<f32> {
    let v = clamp(linear, vec3<f32>(0.0), vec3<f32>(1.0));
    return select(1.055 * pow(v, vec3<f32>(1.0 / 2.4)) - 0.055, 12.92 * v, v <= vec3<f32>(0.0031308));
}

@compute @workgroup_size(8, 8)
fn show(@builtin(global_invocation_id) id: vec3<u32>) {
    if id.x >= settings.width || id.y >= settings.height {
        return;
    }
    let sum = accumulation[id.y * settings.width + id.x];
    // A pixel the restarted render has not reached yet keeps what was shown
    // (the last image, until the new one's first sample covers it), so that
    // an edit sweeps over the old image instead of blacking it out.
    if sum.w <= 0.0 {
        return;
    }
    let exposed = sum.xyz / max(sum.w, 1.0) * settings.scale;
    var mapped = exposed;
    if settings.tone_map == 0u {
        mapped = filmic(exposed);
    }
    textureStore(shown, vec2<u32>(id.xy), vec4<f32>(srgb(mapped), 1.0));
}
