// Measured data, MDL 1.4 sections 21.1.4 (measured_bsdf) and 21.2
// (measured_edf): ports of reference::measured and of
// measured::ies::light_profile_table_eval, formula for formula, reading the
// tables that MeasuredBsdf::gpu_table and LightProfile::gpu_table write.
//
// Needs df.wgsl (PI, LobeSample, no_sample) before it and a storage buffer
// declared by the including shader:
//     var<storage, read> measured_data: array<f32>;
// (binding chosen there). Offsets below count floats into measured_data.
//
// One part's block (n = n_theta, m = n_phi, ci = max(n - 1, 1),
// cp = max(m - 1, 1)):
//   values       3 n n m    RGB at 3 ((i_theta_in n + i_theta_out) m + i_phi)
//   albedo       3 n        per theta_out grid angle, RGB, unscaled
//   total        n          per theta_out slice: weight W_k of its sampler
//   marginal     n ci       per slice: CDF over the theta_in cells
//   conditional  n ci cp    per slice and theta_in cell: CDF over phi cells

struct MeasuredTable {
    mode: u32, // SCATTER_REFLECT, SCATTER_TRANSMIT or SCATTER_REFLECT_TRANSMIT
    multiplier: f32,
    reflection: u32,
    reflection_n_theta: u32, // 0: no reflection part
    reflection_n_phi: u32,
    transmission: u32,
    transmission_n_theta: u32, // 0: no transmission part
    transmission_n_phi: u32,
}

// Share of the cosine-weighted component of the sampling mixture
// (reference::measured::UNIFORM_SHARE).
const MEASURED_UNIFORM_SHARE: f32 = 0.1;
const MEASURED_HALF_PI: f32 = 1.57079632679490;

// One part: where its block starts and its resolution.
struct MeasuredPart {
    base: u32,
    n: u32,
    m: u32,
}

// Lower index, and the weight of the upper one, of x over [0, range] on
// n samples (end points included); index + 1 is the upper one.
struct GridPos {
    i0: u32,
    i1: u32,
    t: f32,
}

fn measured_grid(x: f32, range: f32, n: u32) -> GridPos {
    if n <= 1u {
        return GridPos(0u, 0u, 0.0);
    }
    let c = clamp(x / range, 0.0, 1.0) * f32(n - 1u);
    let i = min(u32(floor(c)), n - 2u);
    return GridPos(i, i + 1u, c - f32(i));
}

fn measured_cell(x: f32, range: f32, cells: u32) -> u32 {
    return min(u32(floor(clamp(x / range, 0.0, 1.0) * f32(cells))), cells - 1u);
}

fn measured_rgb(k: u32) -> vec3<f32> {
    return vec3<f32>(measured_data[k], measured_data[k + 1u], measured_data[k + 2u]);
}

fn measured_cells(p: MeasuredPart) -> vec2<u32> {
    return vec2<u32>(max(p.n, 2u) - 1u, max(p.m, 2u) - 1u);
}

fn measured_albedo_offset(p: MeasuredPart) -> u32 {
    return p.base + 3u * p.n * p.n * p.m;
}

fn measured_total_offset(p: MeasuredPart) -> u32 {
    return measured_albedo_offset(p) + 3u * p.n;
}

fn measured_marginal_offset(p: MeasuredPart) -> u32 {
    return measured_total_offset(p) + p.n;
}

fn measured_conditional_offset(p: MeasuredPart) -> u32 {
    return measured_marginal_offset(p) + p.n * measured_cells(p).x;
}

// Trilinear value (no cosine, no multiplier).
fn measured_part_value(p: MeasuredPart, theta_i: f32, theta_o: f32, phi: f32) -> vec3<f32> {
    let gi = measured_grid(theta_i, MEASURED_HALF_PI, p.n);
    let go = measured_grid(theta_o, MEASURED_HALF_PI, p.n);
    let gp = measured_grid(phi, PI, p.m);
    let n = p.n;
    let m = p.m;
    let a000 = measured_rgb(p.base + 3u * ((gi.i0 * n + go.i0) * m + gp.i0));
    let a001 = measured_rgb(p.base + 3u * ((gi.i0 * n + go.i0) * m + gp.i1));
    let a010 = measured_rgb(p.base + 3u * ((gi.i0 * n + go.i1) * m + gp.i0));
    let a011 = measured_rgb(p.base + 3u * ((gi.i0 * n + go.i1) * m + gp.i1));
    let a100 = measured_rgb(p.base + 3u * ((gi.i1 * n + go.i0) * m + gp.i0));
    let a101 = measured_rgb(p.base + 3u * ((gi.i1 * n + go.i0) * m + gp.i1));
    let a110 = measured_rgb(p.base + 3u * ((gi.i1 * n + go.i1) * m + gp.i0));
    let a111 = measured_rgb(p.base + 3u * ((gi.i1 * n + go.i1) * m + gp.i1));
    let v0 = mix(mix(a000, a001, gp.t), mix(a010, a011, gp.t), go.t);
    let v1 = mix(mix(a100, a101, gp.t), mix(a110, a111, gp.t), go.t);
    return mix(v0, v1, gi.t);
}

fn measured_part_albedo(p: MeasuredPart, theta_o: f32) -> vec3<f32> {
    let g = measured_grid(theta_o, MEASURED_HALF_PI, p.n);
    let a = measured_albedo_offset(p);
    return measured_rgb(a + 3u * g.i0) * (1.0 - g.t) + measured_rgb(a + 3u * g.i1) * g.t;
}

fn measured_reflection(table: MeasuredTable) -> MeasuredPart {
    return MeasuredPart(table.reflection, table.reflection_n_theta, table.reflection_n_phi);
}

fn measured_transmission(table: MeasuredTable) -> MeasuredPart {
    return MeasuredPart(table.transmission, table.transmission_n_theta, table.transmission_n_phi);
}

// min(multiplier, 1 / A(theta_o)), A the largest channel of the selected
// parts' albedo (a part with n_theta = 0 is not selected).
fn measured_scale(table: MeasuredTable, theta_o: f32) -> f32 {
    var a = vec3<f32>(0.0);
    if table.reflection_n_theta > 0u {
        a += measured_part_albedo(measured_reflection(table), theta_o);
    }
    if table.transmission_n_theta > 0u {
        a += measured_part_albedo(measured_transmission(table), theta_o);
    }
    let amax = max(a.x, max(a.y, a.z));
    if amax * table.multiplier > 1.0 {
        return 1.0 / amax;
    }
    return table.multiplier;
}

fn measured_reflect_probability(table: MeasuredTable, theta_o: f32) -> f32 {
    let has_r = table.reflection_n_theta > 0u;
    let has_t = table.transmission_n_theta > 0u;
    if has_r && has_t {
        let r = measured_part_albedo(measured_reflection(table), theta_o);
        let t = measured_part_albedo(measured_transmission(table), theta_o);
        let ar = (r.x + r.y + r.z) / 3.0;
        let at = (t.x + t.y + t.z) / 3.0;
        if ar + at > 0.0 {
            return ar / (ar + at);
        }
        return 0.5;
    }
    if has_r {
        return 1.0;
    }
    return 0.0;
}

// (theta_i, theta_o, folded azimuth difference) of a pair with wo.z > 0.
fn measured_angles(wo: vec3<f32>, wi: vec3<f32>) -> vec3<f32> {
    let theta_o = acos(clamp(wo.z, 0.0, 1.0));
    let theta_i = acos(min(abs(wi.z), 1.0));
    let lo = wo.x * wo.x + wo.y * wo.y;
    let li = wi.x * wi.x + wi.y * wi.y;
    var phi = 0.0;
    if lo * li > 1e-14 {
        phi = atan2(abs(wo.x * wi.y - wo.y * wi.x), wo.x * wi.x + wo.y * wi.y);
    }
    return vec3<f32>(theta_i, theta_o, phi);
}

fn measured_vertex(p: MeasuredPart, i: u32, k: u32, j: u32) -> f32 {
    let v = measured_rgb(p.base + 3u * ((i * p.n + k) * p.m + j));
    return (v.x + v.y + v.z) / 3.0;
}

// Corner values [v00, v10, v01, v11] of cell (c, j) of slice k (first index
// along theta, second along phi).
fn measured_corners(p: MeasuredPart, k: u32, c: u32, j: u32) -> vec4<f32> {
    var i0 = 0u;
    var i1 = 0u;
    if p.n > 1u {
        i0 = c;
        i1 = c + 1u;
    }
    var j0 = 0u;
    var j1 = 0u;
    if p.m > 1u {
        j0 = j;
        j1 = j + 1u;
    }
    return vec4<f32>(
        measured_vertex(p, i0, k, j0),
        measured_vertex(p, i1, k, j0),
        measured_vertex(p, i0, k, j1),
        measured_vertex(p, i1, k, j1),
    );
}

fn measured_cell_sin2(p: MeasuredPart, c: u32) -> vec2<f32> {
    let ci = f32(measured_cells(p).x);
    let sa = sin(f32(c) / ci * MEASURED_HALF_PI);
    let sb = sin(f32(c + 1u) / ci * MEASURED_HALF_PI);
    return vec2<f32>(sa * sa, sb * sb);
}

fn measured_slice_pdf(p: MeasuredPart, k: u32, theta_i: f32, cos_i: f32, phi: f32) -> f32 {
    let cells = measured_cells(p);
    let total = measured_data[measured_total_offset(p) + k];
    if total <= 0.0 {
        return cos_i / PI;
    }
    let c = measured_cell(theta_i, MEASURED_HALF_PI, cells.x);
    let j = measured_cell(phi, PI, cells.y);
    let s = measured_cell_sin2(p, c);
    let s2 = 1.0 - cos_i * cos_i;
    var x = 0.0;
    if s.y > s.x {
        x = clamp((s2 - s.x) / (s.y - s.x), 0.0, 1.0);
    }
    let y = clamp(phi / PI * f32(cells.y) - f32(j), 0.0, 1.0);
    let v = measured_corners(p, k, c, j);
    let bilinear = (v.x * (1.0 - x) + v.y * x) * (1.0 - y) + (v.z * (1.0 - x) + v.w * x) * y;
    return cos_i * bilinear / total;
}

fn measured_part_pdf(p: MeasuredPart, theta_i: f32, cos_i: f32, theta_o: f32, phi: f32) -> f32 {
    let g = measured_grid(theta_o, MEASURED_HALF_PI, p.n);
    let tab = measured_slice_pdf(p, g.i0, theta_i, cos_i, phi) * (1.0 - g.t)
        + measured_slice_pdf(p, g.i1, theta_i, cos_i, phi) * g.t;
    return MEASURED_UNIFORM_SHARE * cos_i / PI + (1.0 - MEASURED_UNIFORM_SHARE) * tab;
}

// The first index i of the CDF of `count` floats at `offset` with u < cdf[i]
// (the last when none), by bisection.
fn measured_search(offset: u32, count: u32, u: f32) -> u32 {
    var lo = 0u;
    var hi = count - 1u;
    while lo < hi {
        let mid = (lo + hi) / 2u;
        if u < measured_data[offset + mid] {
            hi = mid;
        } else {
            lo = mid + 1u;
        }
    }
    return lo;
}

// x in [0, 1] where the CDF of the density a (1 - x) + b x reaches r.
fn measured_invert_linear(a: f32, b: f32, r: f32) -> f32 {
    let d = a + sqrt(max(a * a + (b - a) * r * (a + b), 0.0));
    if d > 0.0 {
        return clamp(r * (a + b) / d, 0.0, 1.0);
    }
    return 0.0;
}

fn measured_cosine_dir(u0: f32, u1: f32) -> vec3<f32> {
    let r = sqrt(u0);
    let phi = 2.0 * PI * u1;
    return vec3<f32>(r * cos(phi), r * sin(phi), sqrt(max(1.0 - u0, 0.0)));
}

// A direction on the part's upper hemisphere for wo (wo.z > 0).
fn measured_part_sample(p: MeasuredPart, wo: vec3<f32>, theta_o: f32, u0: f32, u1: f32, u2: f32) -> vec3<f32> {
    if u2 < MEASURED_UNIFORM_SHARE {
        return measured_cosine_dir(u0, u1);
    }
    let v = (u2 - MEASURED_UNIFORM_SHARE) / (1.0 - MEASURED_UNIFORM_SHARE);
    let g = measured_grid(theta_o, MEASURED_HALF_PI, p.n);
    var k = g.i1;
    var r = 0.0;
    if v < 1.0 - g.t {
        k = g.i0;
        r = v / (1.0 - g.t);
    } else {
        r = (v - (1.0 - g.t)) / g.t;
    }
    let cells = measured_cells(p);
    if measured_data[measured_total_offset(p) + k] <= 0.0 {
        return measured_cosine_dir(u0, u1);
    }
    let marg = measured_marginal_offset(p) + k * cells.x;
    let c = measured_search(marg, cells.x, u0);
    var m0 = 0.0;
    if c > 0u {
        m0 = measured_data[marg + c - 1u];
    }
    let rem0 = clamp((u0 - m0) / (measured_data[marg + c] - m0), 0.0, 1.0);
    let cond = measured_conditional_offset(p) + (k * cells.x + c) * cells.y;
    let j = measured_search(cond, cells.y, u1);
    var c0 = 0.0;
    if j > 0u {
        c0 = measured_data[cond + j - 1u];
    }
    let rem1 = clamp((u1 - c0) / (measured_data[cond + j] - c0), 0.0, 1.0);
    let vc = measured_corners(p, k, c, j);
    let x = measured_invert_linear(vc.x + vc.z, vc.y + vc.w, rem0);
    let y = measured_invert_linear(vc.x * (1.0 - x) + vc.y * x, vc.z * (1.0 - x) + vc.w * x, rem1);
    let s = measured_cell_sin2(p, c);
    let s2 = s.x + x * (s.y - s.x);
    var phi = (f32(j) + y) * (PI / f32(cells.y));
    if r >= 0.5 {
        phi = -phi;
    }
    var phi_o = 0.0;
    if wo.x * wo.x + wo.y * wo.y > 0.0 {
        phi_o = atan2(wo.y, wo.x);
    }
    let cos_i = sqrt(max(1.0 - s2, 0.0));
    let sin_i = sqrt(max(1.0 - cos_i * cos_i, 0.0));
    return vec3<f32>(sin_i * cos(phi_o + phi), sin_i * sin(phi_o + phi), cos_i);
}

// The value times |cos theta_i|, local frame (z the normal); two-sided.
fn measured_bsdf_eval(table: MeasuredTable, wo_in: vec3<f32>, wi_in: vec3<f32>) -> vec3<f32> {
    var wo = wo_in;
    var wi = wi_in;
    if wo.z < 0.0 {
        wo.z = -wo.z;
        wi.z = -wi.z;
    }
    if wo.z <= 0.0 || wi.z == 0.0 {
        return vec3<f32>(0.0);
    }
    var p = measured_transmission(table);
    if wi.z > 0.0 {
        p = measured_reflection(table);
    }
    if p.n == 0u {
        return vec3<f32>(0.0);
    }
    let a = measured_angles(wo, wi);
    return measured_part_value(p, a.x, a.y, a.z) * (measured_scale(table, a.y) * abs(wi.z));
}

fn measured_bsdf_pdf(table: MeasuredTable, wo_in: vec3<f32>, wi_in: vec3<f32>) -> f32 {
    var wo = wo_in;
    var wi = wi_in;
    if wo.z < 0.0 {
        wo.z = -wo.z;
        wi.z = -wi.z;
    }
    if wo.z <= 0.0 || wi.z == 0.0 {
        return 0.0;
    }
    let a = measured_angles(wo, wi);
    let pr = measured_reflect_probability(table, a.y);
    var p = measured_transmission(table);
    var prob = 1.0 - pr;
    if wi.z > 0.0 {
        p = measured_reflection(table);
        prob = pr;
    }
    if p.n == 0u || prob <= 0.0 {
        return 0.0;
    }
    return prob * measured_part_pdf(p, a.x, abs(wi.z), a.y, a.z);
}

fn measured_bsdf_sample(table: MeasuredTable, wo_in: vec3<f32>, u: vec3<f32>) -> LobeSample {
    let flip = wo_in.z < 0.0;
    var wo = wo_in;
    if flip {
        wo.z = -wo.z;
    }
    if wo.z <= 0.0 {
        return no_sample();
    }
    let theta_o = acos(min(wo.z, 1.0));
    let pr = measured_reflect_probability(table, theta_o);
    var below = false;
    var p = measured_reflection(table);
    var u2 = 0.0;
    if u.z < pr {
        u2 = u.z / pr;
    } else {
        below = true;
        p = measured_transmission(table);
        u2 = (u.z - pr) / (1.0 - pr);
    }
    if p.n == 0u {
        return no_sample();
    }
    var wi = measured_part_sample(p, wo, theta_o, u.x, u.y, u2);
    if below {
        wi.z = -wi.z;
    }
    let pdf = measured_bsdf_pdf(table, wo, wi);
    if wi.z == 0.0 || pdf <= 0.0 {
        return no_sample();
    }
    let weight = measured_bsdf_eval(table, wo, wi) / pdf;
    if flip {
        wi.z = -wi.z;
    }
    return LobeSample(wi, weight, pdf, false, true);
}

// Bilinear lookup of a light profile resampled by LightProfile::gpu_table
// (n_theta * n_phi floats at offset: theta_j = j / (n_theta - 1) * pi from
// the profile's axis +z, phi_k = k / n_phi * 2 pi from +x towards +y,
// periodic) for a unit direction in the light distribution frame.
fn light_profile_eval(offset: u32, n_theta: u32, n_phi: u32, dir_local: vec3<f32>) -> f32 {
    let nt = max(n_theta, 2u);
    let np = max(n_phi, 1u);
    let theta = acos(clamp(dir_local.z, -1.0, 1.0));
    var phi = 0.0;
    if dir_local.x * dir_local.x + dir_local.y * dir_local.y > 1e-12 {
        phi = atan2(dir_local.y, dir_local.x);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
    }
    let x = clamp(theta / PI * f32(nt - 1u), 0.0, f32(nt - 1u));
    let j0 = min(u32(floor(x)), nt - 2u);
    let tj = x - f32(j0);
    let y = phi / (2.0 * PI) * f32(np);
    let k0f = floor(y);
    let tk = y - k0f;
    let k0 = u32(k0f) % np;
    let k1 = (k0 + 1u) % np;
    let lo = measured_data[offset + j0 * np + k0] * (1.0 - tk) + measured_data[offset + j0 * np + k1] * tk;
    let hi = measured_data[offset + (j0 + 1u) * np + k0] * (1.0 - tk) + measured_data[offset + (j0 + 1u) * np + k1] * tk;
    return lo * (1.0 - tj) + hi * tj;
}
