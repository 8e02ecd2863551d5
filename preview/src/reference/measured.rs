//! Measured interaction, MDL 1.4 section 21.1.4 (`df::measured_bsdf`), and
//! the measured light emission of section 21.2 (`df::measured_edf`).
//!
//! # `measured_bsdf`
//!
//! The value is the MBSDF data ([`crate::measured::mbsdf`]) interpolated
//! trilinearly in `(θi, θo, φ)`: `θo` the polar angle of `wo`, `θi` that of
//! `wi` from the normal on its own side, `φ` the difference of their
//! azimuths folded into `[0, π]` (`φ = π` is the mirror configuration), as
//! `atan2(|o × i|, o · i)` of their projections onto the tangent plane
//! (zero when either is on the normal). Reflection data for `wi` on the
//! side of `wo`, transmission data on the other; two-sided (mirrored for
//! `wo.z < 0`) like every model of this crate.
//!
//! **Multiplier.** "Scaling is limited to the maximum scale where an albedo
//! of one is reached for a particular direction": the scale at `θo` is
//! `min(multiplier, 1/A(θo))`, `A(θo)` the largest channel of the
//! directional albedo `∫ f cos θi dωi` of the parts the mode selects. The
//! albedo of each part is computed exactly for the interpolant at the grid
//! angles ([`MbsdfPart::albedo_at`]); the interpolant is linear in `θo`
//! between them, so interpolating those is exact at every `θo`, and the
//! scaled albedo never exceeds one. Where the scale is limited the model
//! is not reciprocal (the scale depends on `wo`), and measured data are
//! not exactly reciprocal anyway.
//!
//! **Sampling.** A mixture, with the same density in [`Bsdf::pdf`]:
//! with probability [`UNIFORM_SHARE`] cosine-weighted on the part's
//! hemisphere, otherwise from tabulated distributions. For every grid
//! angle `θo_k` a 2D distribution over the `(θi, φ)` grid whose density
//! per projected solid angle is the bilinear interpolation, in `(sin²θi,
//! φ)` within each cell, of the grid values `v` (the mean of the three
//! channels): `pdf = cos θi · bilinear(v) / W_k`. It is continuous (shared
//! corners), close to `f cos θi`, and sampled exactly: a cell from a
//! marginal and a conditional CDF of the cell masses (mean of the corners
//! times the projected solid angle), then `sin²θi` and `φ` in the cell by
//! inverting the linear marginal and conditional densities of the
//! bilinear patch, the sign of `φ` by a coin. Between grid angles the two neighbouring slices are mixed by the
//! interpolation weight of `θo`, which is how the value itself mixes them.
//! The cosine share keeps the density positive wherever the value is,
//! even where a cell's corners are all zero but the slice next to it is
//! not. With both parts, the part is chosen by the ratio of their
//! albedos at `θo`.
//!
//! The tables live in one flat `f32` block per part ([`PartTable`]),
//! which the GPU gets as it is (`shaders/measured.wgsl`); the CPU model
//! reads the same block with the same index arithmetic.

use super::{Bsdf, Rgb, Sample, ScatterMode, Vec3, canonical};
use crate::material::IntensityMode;
use crate::measured::ies::{LightProfile, light_profile_table_eval};
use crate::measured::mbsdf::{Mbsdf, MbsdfPart};
use std::f32::consts::{FRAC_PI_2, PI};
use std::sync::Arc;

/// Share of the cosine-weighted component in the sampling mixture.
pub const UNIFORM_SHARE: f32 = 0.1;

/// One part's data in the layout of the GPU buffer: offsets in floats
/// from the start of `data`, with `n = n_θ`, `m = n_φ`, `ci = max(n − 1,
/// 1)` θ cells and `cp = max(m − 1, 1)` φ cells:
///
/// | offset | floats | contents |
/// |---|---|---|
/// | 0 | `3 n² m` | values, RGB, entry `(i_θi, i_θo, i_φ)` at `3((i_θi n + i_θo) m + i_φ)` |
/// | `3 n² m` | `3 n` | albedo per `θo` grid angle, RGB (unscaled) |
/// | `+ 3 n` | `n` | per `θo` slice `k`: the total weight `W_k` of its sampling distribution (0: a black slice) |
/// | `+ n` | `n · ci` | per slice `k`: CDF over the θi cells (1 from the last cell of positive weight on; all 0 for a black slice) |
/// | `+ n ci` | `n · ci · cp` | per slice `k`, θi cell `c`: CDF over the φ cells, at `(k ci + c) cp` |
#[derive(Clone, Debug, PartialEq)]
pub struct PartTable {
    pub n_theta: usize,
    pub n_phi: usize,
    pub data: Vec<f32>,
}

/// Grid coordinate as the WGSL computes it: lower index, upper index and
/// the weight of the upper one, for `x` over `[0, range]` on `n` samples.
fn grid(x: f32, range: f32, n: usize) -> (usize, usize, f32) {
    if n <= 1 {
        return (0, 0, 0.0);
    }
    let c = (x / range).clamp(0.0, 1.0) * (n - 1) as f32;
    let i = (c.floor() as usize).min(n - 2);
    (i, i + 1, c - i as f32)
}

/// The cell of `x` over `[0, range]` cut into `cells`.
fn cell(x: f32, range: f32, cells: usize) -> usize {
    (((x / range).clamp(0.0, 1.0) * cells as f32).floor() as usize).min(cells - 1)
}

/// The first index `i` of the increasing `cdf` with `u < cdf[i]` (the
/// last when there is none), by bisection as the WGSL does it.
fn search(cdf: &[f32], u: f32) -> usize {
    let (mut lo, mut hi) = (0usize, cdf.len() - 1);
    while lo < hi {
        let mid = (lo + hi) / 2;
        if u < cdf[mid] {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    lo
}

/// Polar angles and folded azimuth difference of a canonical pair
/// (`wo.z > 0`), `wi` on either side.
fn angles(wo: Vec3, wi: Vec3) -> (f32, f32, f32) {
    let theta_o = wo.z.clamp(0.0, 1.0).acos();
    let theta_i = wi.z.abs().min(1.0).acos();
    let lo = wo.x * wo.x + wo.y * wo.y;
    let li = wi.x * wi.x + wi.y * wi.y;
    let phi = if lo * li > 1e-14 {
        (wo.x * wi.y - wo.y * wi.x)
            .abs()
            .atan2(wo.x * wi.x + wo.y * wi.y)
    } else {
        0.0
    };
    (theta_i, theta_o, phi)
}

/// Cosine-weighted direction (`df.wgsl`'s `cosine_hemisphere`).
fn cosine_dir(u0: f32, u1: f32) -> Vec3 {
    let r = u0.sqrt();
    let phi = 2.0 * PI * u1;
    Vec3::new(r * phi.cos(), r * phi.sin(), (1.0 - u0).max(0.0).sqrt())
}

impl PartTable {
    pub fn new(part: &MbsdfPart) -> PartTable {
        let (n, m) = (part.n_theta, part.n_phi);
        let (ci, cp) = ((n - 1).max(1), (m - 1).max(1));
        let mut data = part.gpu_table();
        for k in 0..n {
            let a = part.albedo_at(k);
            data.extend(a.iter().map(|&v| v as f32));
        }
        let mut totals = Vec::with_capacity(n);
        let mut marginal = Vec::with_capacity(n * ci);
        let mut conditional = Vec::with_capacity(n * ci * cp);
        let mean = |v: [f32; 3]| (v[0] as f64 + v[1] as f64 + v[2] as f64) / 3.0;
        for k in 0..n {
            let mut rows = vec![0f64; ci];
            let mut row_cdfs = Vec::with_capacity(ci * cp);
            for (c, row) in rows.iter_mut().enumerate() {
                let (i0, i1) = if n > 1 { (c, c + 1) } else { (0, 0) };
                let ta = c as f64 / ci as f64 * std::f64::consts::FRAC_PI_2;
                let tb = (c + 1) as f64 / ci as f64 * std::f64::consts::FRAC_PI_2;
                let proj = (tb.sin().powi(2) - ta.sin().powi(2)) * std::f64::consts::PI / cp as f64;
                let mut w = Vec::with_capacity(cp);
                for j in 0..cp {
                    let (j0, j1) = if m > 1 { (j, j + 1) } else { (0, 0) };
                    let corners = mean(part.at(i0, k, j0))
                        + mean(part.at(i0, k, j1))
                        + mean(part.at(i1, k, j0))
                        + mean(part.at(i1, k, j1));
                    w.push(corners / 4.0 * proj);
                }
                *row = w.iter().sum();
                row_cdfs.extend(cdf(&w));
            }
            // The density per projected solid angle is bilinear(v) / W_k;
            // the cells' masses sum to W_k.
            totals.push(rows.iter().sum::<f64>() as f32);
            marginal.extend(cdf(&rows));
            conditional.extend(row_cdfs);
        }
        data.extend(totals);
        data.extend(marginal);
        data.extend(conditional);
        PartTable {
            n_theta: n,
            n_phi: m,
            data,
        }
    }

    fn cells(&self) -> (usize, usize) {
        ((self.n_theta - 1).max(1), (self.n_phi - 1).max(1))
    }
    fn albedo_offset(&self) -> usize {
        3 * self.n_theta * self.n_theta * self.n_phi
    }
    fn total_offset(&self) -> usize {
        self.albedo_offset() + 3 * self.n_theta
    }
    fn marginal_offset(&self) -> usize {
        self.total_offset() + self.n_theta
    }
    fn conditional_offset(&self) -> usize {
        self.marginal_offset() + self.n_theta * self.cells().0
    }
    fn rgb(&self, k: usize) -> Rgb {
        Rgb::new(self.data[k], self.data[k + 1], self.data[k + 2])
    }

    /// The interpolated value (no cosine, no multiplier).
    pub fn value(&self, theta_i: f32, theta_o: f32, phi: f32) -> Rgb {
        let (n, m) = (self.n_theta, self.n_phi);
        let (i0, i1, ti) = grid(theta_i, FRAC_PI_2, n);
        let (o0, o1, to) = grid(theta_o, FRAC_PI_2, n);
        let (p0, p1, tp) = grid(phi, PI, m);
        let at = |i: usize, o: usize, p: usize| self.rgb(3 * ((i * n + o) * m + p));
        let lerp = |a: Rgb, b: Rgb, t: f32| a * (1.0 - t) + b * t;
        let v0 = lerp(
            lerp(at(i0, o0, p0), at(i0, o0, p1), tp),
            lerp(at(i0, o1, p0), at(i0, o1, p1), tp),
            to,
        );
        let v1 = lerp(
            lerp(at(i1, o0, p0), at(i1, o0, p1), tp),
            lerp(at(i1, o1, p0), at(i1, o1, p1), tp),
            to,
        );
        lerp(v0, v1, ti)
    }

    /// The directional albedo at `θo` (unscaled), interpolated.
    pub fn albedo(&self, theta_o: f32) -> Rgb {
        let (o0, o1, t) = grid(theta_o, FRAC_PI_2, self.n_theta);
        let a = self.albedo_offset();
        self.rgb(a + 3 * o0) * (1.0 - t) + self.rgb(a + 3 * o1) * t
    }

    fn marginal(&self, k: usize) -> &[f32] {
        let ci = self.cells().0;
        let o = self.marginal_offset() + k * ci;
        &self.data[o..o + ci]
    }
    fn conditional(&self, k: usize, c: usize) -> &[f32] {
        let (ci, cp) = self.cells();
        let o = self.conditional_offset() + (k * ci + c) * cp;
        &self.data[o..o + cp]
    }

    /// The grid value `v` of the sampling density: the mean of the
    /// channels at `(i_θi, k, i_φ)`.
    fn vertex(&self, i: usize, k: usize, j: usize) -> f32 {
        let v = self.rgb(3 * ((i * self.n_theta + k) * self.n_phi + j));
        (v.r + v.g + v.b) / 3.0
    }

    /// The corner values of cell `(c, j)` of slice `k`: `[v00, v10, v01,
    /// v11]`, first index along θ, second along φ.
    fn corners(&self, k: usize, c: usize, j: usize) -> [f32; 4] {
        let (i0, i1) = if self.n_theta > 1 { (c, c + 1) } else { (0, 0) };
        let (j0, j1) = if self.n_phi > 1 { (j, j + 1) } else { (0, 0) };
        [
            self.vertex(i0, k, j0),
            self.vertex(i1, k, j0),
            self.vertex(i0, k, j1),
            self.vertex(i1, k, j1),
        ]
    }

    /// `sin²` of the θ cell bounds.
    fn cell_sin2(&self, c: usize) -> (f32, f32) {
        let ci = self.cells().0 as f32;
        let sa = (c as f32 / ci * FRAC_PI_2).sin();
        let sb = ((c + 1) as f32 / ci * FRAC_PI_2).sin();
        (sa * sa, sb * sb)
    }

    /// Density of slice `k`'s tabulated distribution at `(θi, φ)`, solid
    /// angle measure on the part's hemisphere; a black slice is cosine.
    fn slice_pdf(&self, k: usize, theta_i: f32, cos_i: f32, phi: f32) -> f32 {
        let (ci, cp) = self.cells();
        let total = self.data[self.total_offset() + k];
        if total <= 0.0 {
            return cos_i / PI;
        }
        let c = cell(theta_i, FRAC_PI_2, ci);
        let j = cell(phi, PI, cp);
        let (s2a, s2b) = self.cell_sin2(c);
        let s2 = 1.0 - cos_i * cos_i;
        let x = if s2b > s2a {
            ((s2 - s2a) / (s2b - s2a)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let y = ((phi / PI * cp as f32) - j as f32).clamp(0.0, 1.0);
        let v = self.corners(k, c, j);
        let bilinear =
            (v[0] * (1.0 - x) + v[1] * x) * (1.0 - y) + (v[2] * (1.0 - x) + v[3] * x) * y;
        cos_i * bilinear / total
    }

    /// Density of the part's sampling mixture, given the angles.
    fn pdf(&self, theta_i: f32, cos_i: f32, theta_o: f32, phi: f32) -> f32 {
        let (o0, o1, t) = grid(theta_o, FRAC_PI_2, self.n_theta);
        let tab = self.slice_pdf(o0, theta_i, cos_i, phi) * (1.0 - t)
            + self.slice_pdf(o1, theta_i, cos_i, phi) * t;
        UNIFORM_SHARE * cos_i / PI + (1.0 - UNIFORM_SHARE) * tab
    }

    /// A direction on the part's hemisphere as `(cos θi, signed azimuth
    /// offset from wo)`, or a cosine-distributed one as a vector when the
    /// mixture picks that.
    fn sample(&self, theta_o: f32, u0: f32, u1: f32, u2: f32) -> Drawn {
        if u2 < UNIFORM_SHARE {
            return Drawn::Cosine(cosine_dir(u0, u1));
        }
        let v = (u2 - UNIFORM_SHARE) / (1.0 - UNIFORM_SHARE);
        let (o0, o1, t) = grid(theta_o, FRAC_PI_2, self.n_theta);
        let (k, r) = if v < 1.0 - t {
            (o0, v / (1.0 - t))
        } else {
            (o1, (v - (1.0 - t)) / t)
        };
        let cp = self.cells().1;
        if self.data[self.total_offset() + k] <= 0.0 {
            return Drawn::Cosine(cosine_dir(u0, u1));
        }
        let marg = self.marginal(k);
        let c = search(marg, u0);
        let m0 = if c > 0 { marg[c - 1] } else { 0.0 };
        let rem0 = ((u0 - m0) / (marg[c] - m0)).clamp(0.0, 1.0);
        let cond = self.conditional(k, c);
        let j = search(cond, u1);
        let c0 = if j > 0 { cond[j - 1] } else { 0.0 };
        let rem1 = ((u1 - c0) / (cond[j] - c0)).clamp(0.0, 1.0);
        // Within the cell: x (along sin²θ) from the marginal of the
        // bilinear patch, linear from a to b; then y (along φ) from the
        // conditional, linear from a' to b'.
        let v = self.corners(k, c, j);
        let x = invert_linear(v[0] + v[2], v[1] + v[3], rem0);
        let y = invert_linear(
            v[0] * (1.0 - x) + v[1] * x,
            v[2] * (1.0 - x) + v[3] * x,
            rem1,
        );
        let (s2a, s2b) = self.cell_sin2(c);
        let s2 = s2a + x * (s2b - s2a);
        let phi = (j as f32 + y) * (PI / cp as f32);
        Drawn::Table {
            cos_i: (1.0 - s2).max(0.0).sqrt(),
            phi: if r < 0.5 { phi } else { -phi },
        }
    }
}

enum Drawn {
    Cosine(Vec3),
    Table { cos_i: f32, phi: f32 },
}

/// The `x` in `[0, 1]` where the CDF of the density `∝ a (1 − x) + b x`
/// reaches `r`: the root of `(b − a) x²/2 + a x = r (a + b)/2` in the form
/// without cancellation, which is also right for `a = b` (`x = r`).
fn invert_linear(a: f32, b: f32, r: f32) -> f32 {
    let d = a + (a * a + (b - a) * r * (a + b)).max(0.0).sqrt();
    if d > 0.0 {
        (r * (a + b) / d).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// A CDF over `w` in f32: 1 exactly from the last positive weight on, so
/// that the zero-weight cells after it can never be chosen; all zeros when
/// every weight is zero.
fn cdf(w: &[f64]) -> Vec<f32> {
    let total: f64 = w.iter().sum();
    let mut out = vec![0f32; w.len()];
    if total <= 0.0 {
        return out;
    }
    let last = w.iter().rposition(|&x| x > 0.0).unwrap_or(0);
    let mut acc = 0f64;
    for (k, &x) in w.iter().enumerate() {
        acc += x;
        out[k] = if k >= last { 1.0 } else { (acc / total) as f32 };
    }
    out
}

/// `df::measured_bsdf(measurement, multiplier, mode)`; see the module
/// documentation.
#[derive(Clone, Debug)]
pub struct MeasuredBsdf {
    pub reflection: Option<Arc<PartTable>>,
    pub transmission: Option<Arc<PartTable>>,
    pub multiplier: f32,
    pub mode: ScatterMode,
}

/// The measured BSDF's part of a GPU storage buffer, as `struct
/// MeasuredTable` of `shaders/measured.wgsl` takes it: offsets (in floats,
/// into `measured_data`) and resolutions of the two parts, `n_theta = 0`
/// for a part the mode does not use.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct MeasuredTable {
    /// 0 reflect, 1 transmit, 2 reflect and transmit.
    pub mode: u32,
    pub multiplier: f32,
    pub reflection: u32,
    pub reflection_n_theta: u32,
    pub reflection_n_phi: u32,
    pub transmission: u32,
    pub transmission_n_theta: u32,
    pub transmission_n_phi: u32,
}

impl MeasuredBsdf {
    /// The model for `mode`. An error when the mode selects no data
    /// (section 21.1.4: "It is an error if the mode parameter selects a mode
    /// for which no data is provided"); `ReflectTransmit` needs one of the
    /// two parts (the MDL SDK's own example uses it with a reflection-only
    /// file).
    pub fn new(data: &Mbsdf, multiplier: f32, mode: ScatterMode) -> Result<MeasuredBsdf, String> {
        let refl = data
            .reflection
            .as_ref()
            .map(|p| Arc::new(PartTable::new(p)));
        let trans = data
            .transmission
            .as_ref()
            .map(|p| Arc::new(PartTable::new(p)));
        Self::from_tables(refl, trans, multiplier, mode)
    }

    /// From prepared tables (shared between models that differ only in
    /// multiplier or mode).
    pub fn from_tables(
        reflection: Option<Arc<PartTable>>,
        transmission: Option<Arc<PartTable>>,
        multiplier: f32,
        mode: ScatterMode,
    ) -> Result<MeasuredBsdf, String> {
        let (r, t) = match mode {
            ScatterMode::ScatterReflect => (reflection, None),
            ScatterMode::ScatterTransmit => (None, transmission),
            ScatterMode::ScatterReflectTransmit => (reflection, transmission),
        };
        if r.is_none() && t.is_none() {
            return Err(format!(
                "measured_bsdf: mode {mode:?} selects no data in this measurement"
            ));
        }
        Ok(MeasuredBsdf {
            reflection: r,
            transmission: t,
            multiplier: if multiplier.is_finite() {
                multiplier.max(0.0)
            } else {
                0.0
            },
            mode,
        })
    }

    /// The albedo of the selected parts at `θo` (unscaled).
    fn total_albedo(&self, theta_o: f32) -> Rgb {
        let mut a = Rgb::BLACK;
        if let Some(p) = &self.reflection {
            a += p.albedo(theta_o);
        }
        if let Some(p) = &self.transmission {
            a += p.albedo(theta_o);
        }
        a
    }

    /// `min(multiplier, 1/A(θo))`: the scale at `θo`.
    pub fn scale(&self, theta_o: f32) -> f32 {
        let a = self.total_albedo(theta_o).max_component();
        if a * self.multiplier > 1.0 {
            1.0 / a
        } else {
            self.multiplier
        }
    }

    /// Probability of sampling the reflection part at `θo`.
    fn reflect_probability(&self, theta_o: f32) -> f32 {
        let mean = |c: Rgb| (c.r + c.g + c.b) / 3.0;
        match (&self.reflection, &self.transmission) {
            (Some(r), Some(t)) => {
                let (ar, at) = (mean(r.albedo(theta_o)), mean(t.albedo(theta_o)));
                if ar + at > 0.0 { ar / (ar + at) } else { 0.5 }
            }
            (Some(_), None) => 1.0,
            _ => 0.0,
        }
    }

    /// The tables for the GPU: the descriptor (offsets from `base`, the
    /// index in `measured_data` where the returned floats will be put) and
    /// the floats, the reflection block before the transmission block.
    pub fn gpu_table(&self, base: u32) -> (MeasuredTable, Vec<f32>) {
        let mut data = Vec::new();
        let mut desc = MeasuredTable {
            mode: crate::wgsl_constants::scatter_code(self.mode),
            multiplier: self.multiplier,
            reflection: 0,
            reflection_n_theta: 0,
            reflection_n_phi: 0,
            transmission: 0,
            transmission_n_theta: 0,
            transmission_n_phi: 0,
        };
        if let Some(p) = &self.reflection {
            desc.reflection = base + data.len() as u32;
            desc.reflection_n_theta = p.n_theta as u32;
            desc.reflection_n_phi = p.n_phi as u32;
            data.extend_from_slice(&p.data);
        }
        if let Some(p) = &self.transmission {
            desc.transmission = base + data.len() as u32;
            desc.transmission_n_theta = p.n_theta as u32;
            desc.transmission_n_phi = p.n_phi as u32;
            data.extend_from_slice(&p.data);
        }
        (desc, data)
    }
}

impl Bsdf for MeasuredBsdf {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let (wo, wi, _) = canonical(wo, wi);
        if wo.z <= 0.0 || wi.z == 0.0 {
            return Rgb::BLACK;
        }
        let part = if wi.z > 0.0 {
            &self.reflection
        } else {
            &self.transmission
        };
        let Some(part) = part else {
            return Rgb::BLACK;
        };
        let (theta_i, theta_o, phi) = angles(wo, wi);
        part.value(theta_i, theta_o, phi) * (self.scale(theta_o) * wi.z.abs())
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (wo, wi, _) = canonical(wo, wi);
        if wo.z <= 0.0 || wi.z == 0.0 {
            return 0.0;
        }
        let (theta_i, theta_o, phi) = angles(wo, wi);
        let pr = self.reflect_probability(theta_o);
        let (part, p) = if wi.z > 0.0 {
            (&self.reflection, pr)
        } else {
            (&self.transmission, 1.0 - pr)
        };
        match part {
            Some(part) if p > 0.0 => p * part.pdf(theta_i, wi.z.abs(), theta_o, phi),
            _ => 0.0,
        }
    }

    fn sample(&self, wo: Vec3, u: [f32; 3]) -> Option<Sample> {
        let flip = wo.z < 0.0;
        let wo_c = if flip { wo.flip_z() } else { wo };
        if wo_c.z <= 0.0 {
            return None;
        }
        let theta_o = wo_c.z.min(1.0).acos();
        let pr = self.reflect_probability(theta_o);
        let (part, below, u2) = if u[2] < pr {
            (self.reflection.as_ref()?, false, u[2] / pr)
        } else {
            (self.transmission.as_ref()?, true, (u[2] - pr) / (1.0 - pr))
        };
        let mut wi = match part.sample(theta_o, u[0], u[1], u2) {
            Drawn::Cosine(w) => w,
            Drawn::Table { cos_i, phi } => {
                let phi_o = if wo_c.x * wo_c.x + wo_c.y * wo_c.y > 0.0 {
                    wo_c.y.atan2(wo_c.x)
                } else {
                    0.0
                };
                Vec3::from_spherical(cos_i, phi_o + phi)
            }
        };
        if below {
            wi = wi.flip_z();
        }
        let pdf = self.pdf(wo_c, wi);
        if wi.z == 0.0 || pdf <= 0.0 {
            return None;
        }
        let weight = self.eval(wo_c, wi) / pdf;
        Some(Sample {
            wi: if flip { wi.flip_z() } else { wi },
            weight,
            pdf,
            is_delta: false,
        })
    }
}

/// `df::measured_edf(profile, multiplier)` in its light distribution frame
/// (`+z` the profile's axis; for `global_distribution = false` that is the
/// shading frame, `x` along `tangent_u`).
///
/// **Normalisation.** The EDF's value in direction `ω` is the profile's
/// intensity times the multiplier, `e(ω) = multiplier · I(θ, φ)`, unscaled
/// — as the MDL SDK uses it: its `example_measured_edf` (tutorials.mdl)
/// passes `multiplier: m / df::light_profile_power(profile)` to normalise
/// the profile itself. Like `diffuse_edf`'s `1/π`, `e` is what the material's
/// `intensity` multiplies: a local EDF on a surface emits the radiance
/// `L(ω) = intensity · e(ω)` in `intensity_radiant_exitance` mode and
/// `intensity · e(ω) / A` in `intensity_power` mode (`A` the emitting
/// object's area), on the front side (`ω.z > 0` in the shading frame)
/// only. With `multiplier = 1/light_profile_power`, `∫ e dω = 1` over the
/// sphere: an isotropic profile then gives `e = 1/(4π)`, a quarter of the
/// exitance of `diffuse_edf` at the same intensity, because half of its
/// directions point into the surface and the others are weighted by `cos θ`.
#[derive(Clone, Debug)]
pub struct MeasuredEdf {
    pub profile: Arc<LightProfile>,
    pub multiplier: f32,
}

impl MeasuredEdf {
    /// `e(ω)` for a unit direction in the light distribution frame.
    pub fn eval(&self, dir: Vec3) -> f32 {
        let theta = dir.z.clamp(-1.0, 1.0).acos();
        let phi = if dir.x * dir.x + dir.y * dir.y > 1e-12 {
            dir.y.atan2(dir.x)
        } else {
            0.0
        };
        self.multiplier * self.profile.intensity(theta, phi)
    }

    /// The radiance a surface with this EDF (in its shading frame) emits
    /// towards `dir` for `intensity` in `mode` (13.1); in power mode the
    /// intensity is the whole object's, of surface area `area`.
    pub fn radiance(&self, dir: Vec3, intensity: f32, mode: IntensityMode, area: f32) -> f32 {
        if dir.z <= 0.0 {
            return 0.0;
        }
        let l = intensity * self.eval(dir);
        match mode {
            IntensityMode::IntensityRadiantExitance => l,
            IntensityMode::IntensityPower if area > 0.0 => l / area,
            IntensityMode::IntensityPower => 0.0,
        }
    }

    /// `∫ e(ω) cos θ dω` over the front hemisphere: the exitance per unit
    /// intensity (midpoint rule on a fine grid).
    pub fn exitance(&self) -> f32 {
        let (nt, np) = (360, 360);
        let mut sum = 0f64;
        for a in 0..nt {
            let t = (a as f64 + 0.5) / nt as f64 * std::f64::consts::FRAC_PI_2;
            for b in 0..np {
                let p = (b as f64 + 0.5) / np as f64 * 2.0 * std::f64::consts::PI;
                let d = Vec3::from_spherical(t.cos() as f32, p as f32);
                sum += self.eval(d) as f64 * t.cos() * t.sin();
            }
        }
        (sum * std::f64::consts::FRAC_PI_2 / nt as f64 * 2.0 * std::f64::consts::PI / np as f64)
            as f32
    }

    /// The GPU lookup of the resampled profile ([`LightProfile::gpu_table`]),
    /// times the multiplier: what `light_profile_eval` of
    /// `shaders/measured.wgsl` returns, times the multiplier.
    pub fn eval_table(&self, table: &[f32], n_theta: usize, n_phi: usize, dir: Vec3) -> f32 {
        self.multiplier * light_profile_table_eval(table, n_theta, n_phi, [dir.x, dir.y, dir.z])
    }
}

#[cfg(test)]
mod tests {
    use super::super::check::{self, Reciprocity};
    use super::super::{Pcg32, sample_uniform_sphere};
    use super::*;
    use crate::measured::corpus_file;
    use crate::measured::mbsdf::tests::{synthetic_values, write};

    fn synthetic(rgb: bool, transmission: bool) -> Mbsdf {
        let v = synthetic_values(10, 13, rgb);
        let t: Vec<f32> = synthetic_values(7, 9, rgb)
            .iter()
            .map(|x| 0.2 * x)
            .collect();
        let ty = rgb as u32;
        let mut blocks: Vec<(&str, u32, u32, u32, &[f32])> =
            vec![("MBSDF_DATA_REFLECTION", ty, 10, 13, &v)];
        if transmission {
            blocks.push(("MBSDF_DATA_TRANSMISSION", ty, 7, 9, &t));
        }
        Mbsdf::parse(&write(&[], &blocks)).unwrap()
    }

    fn carpaint() -> Option<Mbsdf> {
        let path = corpus_file("carpaint_blue.mbsdf")?;
        Some(Mbsdf::parse(&std::fs::read(path).unwrap()).unwrap())
    }

    /// Directional albedo by uniform sphere sampling of `eval`
    /// (independent of the model's own sampling).
    fn uniform_albedo(b: &dyn Bsdf, wo: Vec3, n: usize) -> f32 {
        let mut rng = Pcg32::new(3, 9);
        let mut s = 0f64;
        for _ in 0..n {
            let wi = sample_uniform_sphere(rng.next_f32(), rng.next_f32());
            s += b.eval(wo, wi).max_component() as f64 * 4.0 * std::f64::consts::PI;
        }
        (s / n as f64) as f32
    }

    #[test]
    fn sec_21_1_4_measured_synthetic_reflection_battery() {
        // Symmetric in θi ↔ θo and the albedo below one at multiplier 1:
        // reciprocal.
        let b =
            MeasuredBsdf::new(&synthetic(true, false), 1.0, ScatterMode::ScatterReflect).unwrap();
        assert!(b.scale(0.0) == 1.0 && b.scale(1.5) == 1.0);
        check::all(&b, Reciprocity::Symmetric, 70);
        let s =
            MeasuredBsdf::new(&synthetic(false, false), 1.0, ScatterMode::ScatterReflect).unwrap();
        check::all(&s, Reciprocity::Symmetric, 71);
    }

    #[test]
    fn sec_21_1_4_measured_synthetic_reflect_transmit_battery() {
        let m = synthetic(true, true);
        let b = MeasuredBsdf::new(&m, 1.0, ScatterMode::ScatterReflectTransmit).unwrap();
        check::all(&b, Reciprocity::None, 72);
        let t = MeasuredBsdf::new(&m, 1.0, ScatterMode::ScatterTransmit).unwrap();
        check::all(&t, Reciprocity::Symmetric, 73);
        // A multiplier far beyond one: limited where the albedo reaches one.
        let big = MeasuredBsdf::new(&m, 50.0, ScatterMode::ScatterReflectTransmit).unwrap();
        check::all(&big, Reciprocity::None, 74);
    }

    #[test]
    fn sec_21_1_4_measured_carpaint_battery() {
        let Some(m) = carpaint() else {
            return;
        };
        let b = MeasuredBsdf::new(&m, 1.0, ScatterMode::ScatterReflect).unwrap();
        // Measured data are not exactly reciprocal.
        check::all(&b, Reciprocity::None, 75);
        let big = MeasuredBsdf::new(&m, 40.0, ScatterMode::ScatterReflectTransmit).unwrap();
        check::all(&big, Reciprocity::None, 76);
    }

    #[test]
    fn sec_21_1_4_multiplier_is_limited_at_an_albedo_of_one() {
        let m = synthetic(true, true);
        let one = MeasuredBsdf::new(&m, 1.0, ScatterMode::ScatterReflectTransmit).unwrap();
        let big = MeasuredBsdf::new(&m, 1000.0, ScatterMode::ScatterReflectTransmit).unwrap();
        let half = MeasuredBsdf::new(&m, 0.5, ScatterMode::ScatterReflectTransmit).unwrap();
        for c in [1.0f32, 0.7, 0.3, 0.05] {
            let wo = Vec3::from_spherical(c, 0.4);
            let a1 = uniform_albedo(&one, wo, 400_000);
            let ab = uniform_albedo(&big, wo, 400_000);
            let ah = uniform_albedo(&half, wo, 400_000);
            // Uniform sampling of a peaked lobe: a few percent of noise.
            assert!(
                (ab - 1.0).abs() < 0.04,
                "cos θo {c}: albedo {ab} at multiplier 1000"
            );
            assert!((ah - 0.5 * a1).abs() < 0.02 * a1, "{ah} vs {a1}");
            assert!(a1 < 1.0);
        }
        // Transmit and reflect alone have their own, smaller albedos.
        let r = MeasuredBsdf::new(&m, 1.0, ScatterMode::ScatterReflect).unwrap();
        let t = MeasuredBsdf::new(&m, 1.0, ScatterMode::ScatterTransmit).unwrap();
        let wo = Vec3::from_spherical(0.8, 0.0);
        let sum = uniform_albedo(&r, wo, 200_000) + uniform_albedo(&t, wo, 200_000);
        assert!((sum - uniform_albedo(&one, wo, 200_000)).abs() < 0.03);
        // No data for the mode: an error.
        let only_r = synthetic(true, false);
        assert!(MeasuredBsdf::new(&only_r, 1.0, ScatterMode::ScatterTransmit).is_err());
        assert!(MeasuredBsdf::new(&only_r, 1.0, ScatterMode::ScatterReflectTransmit).is_ok());
    }

    #[test]
    fn sec_21_1_4_value_follows_the_data_and_its_frame() {
        let m = synthetic(true, true);
        let b = MeasuredBsdf::new(&m, 1.0, ScatterMode::ScatterReflectTransmit).unwrap();
        for t in [0.0, 0.5, 1.0, 1.5] {
            assert_eq!(b.scale(t), 1.0);
        }
        let r = m.reflection.as_ref().unwrap();
        let t = m.transmission.as_ref().unwrap();
        let mut rng = Pcg32::new(9, 9);
        for _ in 0..2000 {
            let wo = sample_uniform_sphere(rng.next_f32(), rng.next_f32());
            let wi = sample_uniform_sphere(rng.next_f32(), rng.next_f32());
            if wo.z.abs() < 1e-3 || wi.z.abs() < 1e-3 {
                continue;
            }
            let (wc, ic, _) = canonical(wo, wi);
            let theta_o = wc.z.acos();
            let theta_i = ic.z.abs().acos();
            let dphi = wc.y.atan2(wc.x) - ic.y.atan2(ic.x);
            let part = if ic.z > 0.0 { r } else { t };
            let want = part.value(theta_i, theta_o, dphi);
            let got = b.eval(wo, wi) / ic.z.abs();
            for (g, w) in [(got.r, want[0]), (got.g, want[1]), (got.b, want[2])] {
                assert!(
                    (g - w).abs() < 1e-4 + 1e-4 * w,
                    "{g} vs {w} at {wo:?} {wi:?}"
                );
            }
        }
        // Rotating both directions about the normal changes nothing
        // (isotropy), nor does mirroring the pair through a plane with the
        // normal.
        let wo = Vec3::from_spherical(0.6, 0.3);
        let wi = Vec3::from_spherical(0.5, 2.5);
        let a = b.eval(wo, wi).r;
        let rot = |v: Vec3, s: f32| {
            Vec3::new(
                v.x * s.cos() - v.y * s.sin(),
                v.x * s.sin() + v.y * s.cos(),
                v.z,
            )
        };
        assert!((b.eval(rot(wo, 1.3), rot(wi, 1.3)).r - a).abs() < 1e-4);
        let mirror = |v: Vec3| Vec3::new(v.x, -v.y, v.z);
        assert!((b.eval(mirror(wo), mirror(wi)).r - a).abs() < 1e-4);
    }

    #[test]
    fn sec_21_1_4_gpu_table_layout() {
        let m = synthetic(false, true);
        let b = MeasuredBsdf::new(&m, 2.0, ScatterMode::ScatterReflectTransmit).unwrap();
        let (desc, data) = b.gpu_table(100);
        let r = b.reflection.as_ref().unwrap();
        let t = b.transmission.as_ref().unwrap();
        assert_eq!((desc.mode, desc.multiplier), (2, 2.0));
        assert_eq!(
            (
                desc.reflection,
                desc.reflection_n_theta,
                desc.reflection_n_phi
            ),
            (100, 10, 13)
        );
        assert_eq!(desc.transmission as usize, 100 + r.data.len());
        assert_eq!(data.len(), r.data.len() + t.data.len());
        // n = 10, m = 13: 3·100·13 values, 30 albedos, 10 totals, 10·9
        // marginal, 10·9·12 conditional floats.
        assert_eq!(r.data.len(), 3900 + 30 + 10 + 90 + 1080);
        let part = m.reflection.as_ref().unwrap();
        assert_eq!(&r.data[..3900], &part.gpu_table()[..]);
        // Every CDF ends at one and never decreases.
        for k in 0..10 {
            let marg = r.marginal(k);
            assert_eq!(marg[8], 1.0);
            assert!(marg.windows(2).all(|w| w[0] <= w[1]));
            for c in 0..9 {
                assert_eq!(r.conditional(k, c)[11], 1.0);
            }
        }
        let only = MeasuredBsdf::new(&m, 1.0, ScatterMode::ScatterTransmit).unwrap();
        let (d, data) = only.gpu_table(0);
        assert_eq!(
            (d.reflection_n_theta, d.transmission, d.transmission_n_theta),
            (0, 0, 7)
        );
        assert_eq!(data.len(), t.data.len());
    }

    #[test]
    fn sec_21_1_4_black_slices_fall_back_to_cosine() {
        // Zero everywhere but at the last θo slice: a slice without any
        // weight samples cosine-weighted, and the battery still holds.
        let (nt, np) = (4usize, 3usize);
        let mut v = vec![0f32; nt * nt * np];
        for i in 0..nt {
            for p in 0..np {
                v[(i * nt + (nt - 1)) * np + p] = 0.2;
            }
        }
        let m = Mbsdf::parse(&write(&[], &[("MBSDF_DATA", 0, 4, 3, &v)])).unwrap();
        let b = MeasuredBsdf::new(&m, 1.0, ScatterMode::ScatterReflect).unwrap();
        assert_eq!(
            b.eval(Vec3::new(0.0, 0.0, 1.0), Vec3::from_spherical(0.5, 1.0)),
            Rgb::BLACK
        );
        check::sample_consistency(&b, 2_000, 5);
        check::chi2_all(&b, 60_000, 5);
        check::albedo_at_most_one(&b, 10_000, 5);
    }

    #[test]
    fn sec_21_2_measured_edf_normalisation() {
        let text =
            "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 3 1 1 2 0 0 0\n1 1 10\n0 90 180\n0\n2 2 2\n";
        let p = Arc::new(LightProfile::parse(text).unwrap());
        // Isotropic 2 cd: power 8π; with multiplier 1/power, e = 1/(4π).
        let power = p.power();
        let e = MeasuredEdf {
            profile: p,
            multiplier: 1.0 / power,
        };
        let up = Vec3::new(0.0, 0.0, 1.0);
        assert!((e.eval(up) - 1.0 / (4.0 * PI)).abs() < 1e-6);
        // Its exitance per unit intensity is a quarter.
        assert!((e.exitance() - 0.25).abs() < 1e-3, "{}", e.exitance());
        let d = Vec3::from_spherical(0.5, 1.0);
        let l = e.radiance(d, 3.0, IntensityMode::IntensityRadiantExitance, 2.0);
        assert!((l - 3.0 / (4.0 * PI)).abs() < 1e-5);
        let lp = e.radiance(d, 3.0, IntensityMode::IntensityPower, 2.0);
        assert!((lp - l / 2.0).abs() < 1e-6);
        assert_eq!(
            e.radiance(
                d.flip_z(),
                3.0,
                IntensityMode::IntensityRadiantExitance,
                2.0
            ),
            0.0
        );
        // The SDK's rim light: brightest at the horizon of its frame.
        if let Some(path) = corpus_file("example_modules.ies") {
            let p = Arc::new(LightProfile::parse(&std::fs::read_to_string(path).unwrap()).unwrap());
            let e = MeasuredEdf {
                profile: p.clone(),
                multiplier: 1.0,
            };
            assert!((e.eval(Vec3::new(1.0, 0.0, 0.0)) - 10.0).abs() < 1e-4);
            assert_eq!(e.eval(up), 0.0);
            let table = p.gpu_table(91, 4);
            let d = Vec3::from_spherical(0.1, 2.0);
            assert!((e.eval_table(&table, 91, 4, d) - e.eval(d)).abs() < 0.05);
        }
    }
}
