// The elemental distribution functions of MDL 1.4 section 21.1 in WGSL.
// Directions are in the local shading frame: z is the normal on the side
// the path arrives from (wo.z > 0). `*_eval` returns the BSDF times
// |cos(theta_i)|; `*_pdf` is the solid-angle density of `*_sample`; a
// sample's weight is eval / pdf (for delta lobes, what the lobe scatters).

const PI: f32 = 3.14159265358979;

struct LobeSample {
    wi: vec3<f32>,
    weight: vec3<f32>,
    pdf: f32,
    delta: bool,
    valid: bool,
}

fn no_sample() -> LobeSample {
    return LobeSample(vec3<f32>(0.0, 0.0, 1.0), vec3<f32>(0.0), 0.0, false, false);
}

fn cosine_hemisphere(u: vec2<f32>) -> vec3<f32> {
    let r = sqrt(u.x);
    let phi = 2.0 * PI * u.y;
    return vec3<f32>(r * cos(phi), r * sin(phi), sqrt(max(0.0, 1.0 - u.x)));
}

// Unpolarized Fresnel reflectance of a dielectric interface for light
// arriving at cos_i, with eta = n_transmitted / n_incident; 1 under total
// internal reflection.
fn fresnel_dielectric(cos_i: f32, eta: f32) -> f32 {
    let c = clamp(cos_i, 0.0, 1.0);
    let sin2_t = (1.0 - c * c) / (eta * eta);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = sqrt(1.0 - sin2_t);
    let rs = (c - eta * cos_t) / (c + eta * cos_t);
    let rp = (eta * c - cos_t) / (eta * c + cos_t);
    return 0.5 * (rs * rs + rp * rp);
}

// 21.1.1 diffuse_reflection_bsdf: Lambert, and the qualitative Oren-Nayar
// model (Oren and Nayar 1994) with sigma = roughness for roughness > 0.
fn diffuse_reflection_eval(tint: vec3<f32>, roughness: f32, wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    if wo.z <= 0.0 || wi.z <= 0.0 {
        return vec3<f32>(0.0);
    }
    var factor = 1.0;
    if roughness > 0.0 {
        let s2 = roughness * roughness;
        let a = 1.0 - 0.5 * s2 / (s2 + 0.33);
        let b = 0.45 * s2 / (s2 + 0.09);
        let sin_o = sqrt(max(0.0, 1.0 - wo.z * wo.z));
        let sin_i = sqrt(max(0.0, 1.0 - wi.z * wi.z));
        var cos_phi = 0.0;
        if sin_o > 1e-4 && sin_i > 1e-4 {
            cos_phi = (wo.x * wi.x + wo.y * wi.y) / (sin_o * sin_i);
        }
        // sin(alpha) tan(beta) with alpha the larger polar angle.
        var sin_alpha = sin_i;
        var tan_beta = sin_o / max(wo.z, 1e-4);
        if wi.z > wo.z {
            sin_alpha = sin_o;
            tan_beta = sin_i / max(wi.z, 1e-4);
        }
        factor = a + b * max(0.0, cos_phi) * sin_alpha * tan_beta;
    }
    return tint * (factor * wi.z / PI);
}

fn diffuse_reflection_pdf(wo: vec3<f32>, wi: vec3<f32>) -> f32 {
    if wo.z <= 0.0 || wi.z <= 0.0 {
        return 0.0;
    }
    return wi.z / PI;
}

fn diffuse_reflection_sample(tint: vec3<f32>, roughness: f32, wo: vec3<f32>, u: vec3<f32>) -> LobeSample {
    let wi = cosine_hemisphere(u.xy);
    let pdf = diffuse_reflection_pdf(wo, wi);
    if pdf <= 0.0 {
        return no_sample();
    }
    return LobeSample(wi, diffuse_reflection_eval(tint, roughness, wo, wi) / pdf, pdf, false, true);
}

// 21.1.1 diffuse_transmission_bsdf: Lambert on the other side.
fn diffuse_transmission_eval(tint: vec3<f32>, wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    if wo.z <= 0.0 || wi.z >= 0.0 {
        return vec3<f32>(0.0);
    }
    return tint * (-wi.z / PI);
}

fn diffuse_transmission_pdf(wo: vec3<f32>, wi: vec3<f32>) -> f32 {
    if wo.z <= 0.0 || wi.z >= 0.0 {
        return 0.0;
    }
    return -wi.z / PI;
}

fn diffuse_transmission_sample(tint: vec3<f32>, wo: vec3<f32>, u: vec3<f32>) -> LobeSample {
    let up = cosine_hemisphere(u.xy);
    let wi = vec3<f32>(up.x, up.y, -up.z);
    if wo.z <= 0.0 || up.z <= 0.0 {
        return no_sample();
    }
    return LobeSample(wi, tint, up.z / PI, false, true);
}

// 21.1.2 specular_bsdf: mode 0 reflect, 1 transmit, 2 both (Fresnel of
// eta chooses). Total internal reflection reflects. `thin` passes
// transmitted light straight through (a thin-walled sheet, 13.1).
fn specular_sample(tint: vec3<f32>, mode: u32, eta: f32, thin: bool, wo: vec3<f32>, u: vec3<f32>) -> LobeSample {
    let reflected = vec3<f32>(-wo.x, -wo.y, wo.z);
    if mode == 0u {
        return LobeSample(reflected, tint, 1.0, true, true);
    }
    var transmitted = -wo;
    var reflectance = 0.0;
    if !thin {
        let sin2_t = (1.0 - wo.z * wo.z) / (eta * eta);
        if sin2_t >= 1.0 {
            return LobeSample(reflected, tint, 1.0, true, true);
        }
        let cos_t = sqrt(1.0 - sin2_t);
        transmitted = vec3<f32>(-wo.x / eta, -wo.y / eta, -cos_t);
        reflectance = fresnel_dielectric(wo.z, eta);
    } else {
        reflectance = fresnel_dielectric(wo.z, eta);
    }
    if mode == 1u {
        return LobeSample(transmitted, tint, 1.0, true, true);
    }
    if u.z < reflectance {
        return LobeSample(reflected, tint, 1.0, true, true);
    }
    return LobeSample(transmitted, tint, 1.0, true, true);
}

// 21.1.3 microfacet_ggx_smith_bsdf in reflection: the GGX distribution
// (Walter et al. 2007) with the separable Smith masking-shadowing term
// G1(wo) G1(wi) (as the CPU reference `reference::microfacet` and the MDL
// SDK), alpha = roughness along the tangent (u) and the bitangent (v),
// sampled by its visible normals (Heitz 2018).
fn ggx_d(h: vec3<f32>, ax: f32, ay: f32) -> f32 {
    let x = h.x / ax;
    let y = h.y / ay;
    let t = x * x + y * y + h.z * h.z;
    return 1.0 / (PI * ax * ay * t * t);
}

fn ggx_lambda(w: vec3<f32>, ax: f32, ay: f32) -> f32 {
    let z2 = w.z * w.z;
    if z2 <= 0.0 {
        return 1e10;
    }
    let t2 = (ax * ax * w.x * w.x + ay * ay * w.y * w.y) / z2;
    return 0.5 * (-1.0 + sqrt(1.0 + t2));
}

fn ggx_alphas(roughness_u: f32, roughness_v: f32) -> vec2<f32> {
    return vec2<f32>(max(roughness_u, 1e-3), max(roughness_v, 1e-3));
}

fn ggx_eval(tint: vec3<f32>, roughness_u: f32, roughness_v: f32, wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    if wo.z <= 0.0 || wi.z <= 0.0 {
        return vec3<f32>(0.0);
    }
    let a = ggx_alphas(roughness_u, roughness_v);
    let h = normalize(wo + wi);
    let g2 = 1.0 / ((1.0 + ggx_lambda(wo, a.x, a.y)) * (1.0 + ggx_lambda(wi, a.x, a.y)));
    return tint * (ggx_d(h, a.x, a.y) * g2 / (4.0 * wo.z));
}

fn ggx_pdf(roughness_u: f32, roughness_v: f32, wo: vec3<f32>, wi: vec3<f32>) -> f32 {
    if wo.z <= 0.0 || wi.z <= 0.0 {
        return 0.0;
    }
    let a = ggx_alphas(roughness_u, roughness_v);
    let h = normalize(wo + wi);
    let g1 = 1.0 / (1.0 + ggx_lambda(wo, a.x, a.y));
    return g1 * ggx_d(h, a.x, a.y) / (4.0 * wo.z);
}

fn ggx_sample(tint: vec3<f32>, roughness_u: f32, roughness_v: f32, wo: vec3<f32>, u: vec3<f32>) -> LobeSample {
    if wo.z <= 0.0 {
        return no_sample();
    }
    let a = ggx_alphas(roughness_u, roughness_v);
    // The visible normal: stretch, sample the projected hemisphere,
    // unstretch (Heitz 2018).
    let v = normalize(vec3<f32>(a.x * wo.x, a.y * wo.y, wo.z));
    let len2 = v.x * v.x + v.y * v.y;
    var t1 = vec3<f32>(1.0, 0.0, 0.0);
    if len2 > 0.0 {
        t1 = vec3<f32>(-v.y, v.x, 0.0) / sqrt(len2);
    }
    let t2 = cross(v, t1);
    let r = sqrt(u.x);
    let phi = 2.0 * PI * u.y;
    let p1 = r * cos(phi);
    var p2 = r * sin(phi);
    let s = 0.5 * (1.0 + v.z);
    p2 = (1.0 - s) * sqrt(max(0.0, 1.0 - p1 * p1)) + s * p2;
    let nh = p1 * t1 + p2 * t2 + sqrt(max(0.0, 1.0 - p1 * p1 - p2 * p2)) * v;
    let h = normalize(vec3<f32>(a.x * nh.x, a.y * nh.y, max(1e-6, nh.z)));
    let wi = 2.0 * dot(wo, h) * h - wo;
    if wi.z <= 0.0 {
        return no_sample();
    }
    let pdf = ggx_pdf(roughness_u, roughness_v, wo, wi);
    if pdf <= 0.0 {
        return no_sample();
    }
    // eval / pdf = G1(wi).
    return LobeSample(wi, tint / (1.0 + ggx_lambda(wi, a.x, a.y)), pdf, false, true);
}
