//! The MBSDF file format, version 1 (MDL 1.4 Appendix B, section 23): a
//! text header (magic line, `key=value` meta-data lines) followed by one or
//! two binary blocks, reflection before transmission.
//!
//! A block is `IDENT=\n`, then three little-endian `u32`s — the measurement
//! type `T` (0 scalar, 1 RGB), `n_θ`, `n_φ` — then `n_θ · n_θ · n_φ`
//! measurements (1 or 3 `f32` each) in the order
//! `offset(i_θi, i_θo, i_φ) = i_θi · n_φ · n_θ + i_θo · n_φ + i_φ`.
//! `θi` and `θo` are sampled equi-spaced over `[0, π/2]` and `φ` over
//! `[0, π]`, both end points included (sample `k` of `n` at
//! `k / (n − 1)` of the range; the MDL SDK's lookup maps the range onto
//! the texel centres the same way). A resolution of one is a constant
//! along that axis.

use super::MeasuredError;
use std::f32::consts::{FRAC_PI_2, PI};

const MAGIC: &[u8] = b"NVIDIA ARC MBSDF V1\n";

/// Largest `n_θ` and `n_φ` accepted. Measurements have tens to a few
/// hundred steps; the cap keeps a corrupted header from announcing an
/// absurd table even before the file's length is checked against it.
pub const MAX_STEPS: u32 = 4096;

/// Largest number of measurements in one block (2²⁸, 3 GiB of RGB).
pub const MAX_MEASUREMENTS: u64 = 1 << 28;

/// Negative values are measurement noise around zero in real files (every
/// MBSDF of the MDL SDK examples has some, the largest −0.3 % of the
/// block's maximum), and are clamped to zero. A negative value beyond this
/// fraction of the block's largest value is not noise but a broken file.
pub const NEGATIVE_NOISE: f32 = 0.01;

/// One measurement's channels (`T` of the block header).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channels {
    /// `T = 0`: one scalar intensity, the same for every colour channel.
    Scalar,
    /// `T = 1`: an sRGB (linear) triple.
    Rgb,
}

impl Channels {
    pub fn count(self) -> usize {
        match self {
            Channels::Scalar => 1,
            Channels::Rgb => 3,
        }
    }
}

/// One block: a BRDF or a BTDF over `(θi, θo, φ)`.
#[derive(Clone, Debug, PartialEq)]
pub struct MbsdfPart {
    pub channels: Channels,
    pub n_theta: usize,
    pub n_phi: usize,
    /// `channels.count()` floats per measurement, in the file's order.
    /// Never negative: noise below zero is clamped (see [`NEGATIVE_NOISE`]).
    pub values: Vec<f32>,
    /// How many values were slightly negative and clamped to zero.
    pub clamped_negative: usize,
}

/// A parsed MBSDF file.
#[derive(Clone, Debug, PartialEq)]
pub struct Mbsdf {
    /// `key=value` meta-data, values unescaped.
    pub meta: Vec<(String, String)>,
    pub reflection: Option<MbsdfPart>,
    pub transmission: Option<MbsdfPart>,
}

/// A cursor over the file that names the offset of what it fails to read.
struct Reader<'a> {
    bytes: &'a [u8],
    pos: usize,
}

impl Reader<'_> {
    /// The next line without its `\n`; an error when there is none.
    fn line(&mut self) -> Result<(usize, &[u8]), MeasuredError> {
        let start = self.pos;
        let rest = &self.bytes[start..];
        let Some(end) = rest.iter().position(|&b| b == b'\n') else {
            return Err(MeasuredError::at_byte(
                start,
                "header line is not terminated by a newline (truncated file?)",
            ));
        };
        self.pos = start + end + 1;
        Ok((start, &rest[..end]))
    }
    fn u32(&mut self, what: &str) -> Result<u32, MeasuredError> {
        let at = self.pos;
        let b = self.bytes.get(at..at + 4).ok_or_else(|| {
            MeasuredError::at_byte(at, format!("file ends inside the block header ({what})"))
        })?;
        self.pos += 4;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }
}

/// Unescape a meta-data value: `\n`, `\"` and `\\` (Appendix B: "other
/// escape sequences are not allowed and ignored", so they are kept as
/// written).
fn unescape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut chars = s.chars();
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        match chars.next() {
            Some('n') => out.push('\n'),
            Some('"') => out.push('"'),
            Some('\\') => out.push('\\'),
            Some(other) => {
                out.push('\\');
                out.push(other);
            }
            None => out.push('\\'),
        }
    }
    out
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Kind {
    Reflection,
    Transmission,
}

/// The block a header line starts, if it is a block identifier.
fn block_kind(line: &[u8]) -> Option<Kind> {
    match line {
        b"MBSDF_DATA=" | b"MBSDF_DATA_REFLECTION=" => Some(Kind::Reflection),
        b"MBSDF_DATA_TRANSMISSION=" => Some(Kind::Transmission),
        _ => None,
    }
}

impl Mbsdf {
    /// Parse a whole MBSDF file.
    pub fn parse(bytes: &[u8]) -> Result<Mbsdf, MeasuredError> {
        if !bytes.starts_with(MAGIC) {
            return Err(MeasuredError::at_byte(
                0,
                "not an MBSDF file: it does not start with \"NVIDIA ARC MBSDF V1\\n\"",
            ));
        }
        let mut r = Reader {
            bytes,
            pos: MAGIC.len(),
        };
        let mut meta = Vec::new();
        // Header: meta-data lines until the first block identifier.
        let first = loop {
            if r.pos >= bytes.len() {
                return Err(MeasuredError::at_byte(
                    r.pos,
                    "no data block: the file has a header but neither MBSDF_DATA_REFLECTION= \
                     nor MBSDF_DATA_TRANSMISSION=",
                ));
            }
            let (at, line) = r.line()?;
            if let Some(kind) = block_kind(line) {
                break kind;
            }
            if let Some(i) = line.iter().position(|&b| !(0x20..0x7f).contains(&b)) {
                return Err(MeasuredError::at_byte(
                    at + i,
                    format!(
                        "byte 0x{:02x} in the header; header lines are printable ASCII",
                        line[i]
                    ),
                ));
            }
            // Printable ASCII, hence valid UTF-8.
            let text = String::from_utf8_lossy(line);
            if text.ends_with('=') && !text.contains('"') {
                return Err(MeasuredError::at_byte(
                    at,
                    format!(
                        "unknown data block {text:?}: MBSDF V1 has MBSDF_DATA=, \
                         MBSDF_DATA_REFLECTION= and MBSDF_DATA_TRANSMISSION="
                    ),
                ));
            }
            let Some((key, value)) = text.split_once('=') else {
                return Err(MeasuredError::at_byte(
                    at,
                    format!("meta-data line {text:?} is not key=value"),
                ));
            };
            meta.push((key.to_string(), unescape(value)));
        };
        let mut out = Mbsdf {
            meta,
            reflection: None,
            transmission: None,
        };
        let mut kind = first;
        let mut block_at = r.pos;
        loop {
            let part = read_block(&mut r)?;
            match kind {
                Kind::Reflection if out.reflection.is_none() && out.transmission.is_none() => {
                    out.reflection = Some(part)
                }
                Kind::Transmission if out.transmission.is_none() => out.transmission = Some(part),
                _ => {
                    return Err(MeasuredError::at_byte(
                        block_at,
                        "a second reflection block, a second transmission block, or reflection \
                         after transmission (Appendix B: the BRDF block comes first)",
                    ));
                }
            }
            if r.pos == bytes.len() {
                return Ok(out);
            }
            let at = r.pos;
            let (_, line) = r
                .line()
                .map_err(|_| MeasuredError::at_byte(at, "unexpected bytes after the data block"))?;
            kind = block_kind(line).ok_or_else(|| {
                MeasuredError::at_byte(
                    at,
                    "unexpected bytes after the data block (the block is longer than its header \
                     says, or a second block has no MBSDF_DATA_TRANSMISSION= line)",
                )
            })?;
            block_at = r.pos;
        }
    }
}

/// A block after its identifier line.
fn read_block(r: &mut Reader) -> Result<MbsdfPart, MeasuredError> {
    let type_at = r.pos;
    let channels = match r.u32("measurement type")? {
        0 => Channels::Scalar,
        1 => Channels::Rgb,
        t => {
            return Err(MeasuredError::at_byte(
                type_at,
                format!("measurement type {t}: Appendix B has 0 (scalar) and 1 (RGB)"),
            ));
        }
    };
    let mut steps = [0u32; 2];
    for (k, what) in ["n_theta", "n_phi"].into_iter().enumerate() {
        let at = r.pos;
        let n = r.u32(what)?;
        if n == 0 || n > MAX_STEPS {
            return Err(MeasuredError::at_byte(
                at,
                format!("{what} = {n}: it must be between 1 and {MAX_STEPS}"),
            ));
        }
        steps[k] = n;
    }
    let (n_theta, n_phi) = (steps[0] as u64, steps[1] as u64);
    let count = n_theta * n_theta * n_phi;
    if count > MAX_MEASUREMENTS {
        return Err(MeasuredError::at_byte(
            type_at + 4,
            format!(
                "{n_theta}² × {n_phi} measurements is more than the {MAX_MEASUREMENTS} accepted"
            ),
        ));
    }
    let floats = count as usize * channels.count();
    let start = r.pos;
    let need = floats * 4;
    let have = r.bytes.len() - start;
    if have < need {
        return Err(MeasuredError::at_byte(
            r.bytes.len(),
            format!(
                "truncated: the block at byte {start} announces {need} bytes of data \
                 ({n_theta} × {n_theta} × {n_phi} × {} floats) but the file has {have}",
                channels.count()
            ),
        ));
    }
    let data = &r.bytes[start..start + need];
    let mut values = Vec::with_capacity(floats);
    let mut max = 0f32;
    for (k, b) in data.chunks_exact(4).enumerate() {
        let v = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
        if !v.is_finite() {
            return Err(MeasuredError::at_byte(
                start + 4 * k,
                format!("measurement {v} is not a finite number"),
            ));
        }
        max = max.max(v);
        values.push(v);
    }
    let mut clamped_negative = 0;
    for (k, v) in values.iter_mut().enumerate() {
        if *v < 0.0 {
            if *v < -NEGATIVE_NOISE * max || max == 0.0 {
                return Err(MeasuredError::at_byte(
                    start + 4 * k,
                    format!(
                        "negative measurement {v} (the block's largest is {max}; only noise \
                         within {} % of it is accepted and clamped to zero)",
                        NEGATIVE_NOISE * 100.0
                    ),
                ));
            }
            *v = 0.0;
            clamped_negative += 1;
        }
    }
    r.pos = start + need;
    Ok(MbsdfPart {
        channels,
        n_theta: n_theta as usize,
        n_phi: n_phi as usize,
        values,
        clamped_negative,
    })
}

/// Grid coordinate of `x` on `n` samples spanning `[0, range]` end points
/// included: the lower sample and the weight of the upper one.
pub(crate) fn grid(x: f32, range: f32, n: usize) -> (usize, usize, f32) {
    if n <= 1 {
        return (0, 0, 0.0);
    }
    let c = (x / range).clamp(0.0, 1.0) * (n - 1) as f32;
    let i = (c as usize).min(n - 2);
    (i, i + 1, c - i as f32)
}

/// Fold an azimuth difference into `[0, π]` (isotropy: `φ` and `−φ`, and
/// `φ` and `2π − φ`, are the same configuration).
pub fn fold_phi(phi: f32) -> f32 {
    let p = phi.abs() % (2.0 * PI);
    if p > PI { 2.0 * PI - p } else { p }
}

impl MbsdfPart {
    /// The measurement at grid indices, as RGB (a scalar in all three).
    pub fn at(&self, i_in: usize, i_out: usize, i_phi: usize) -> [f32; 3] {
        let k = (i_in * self.n_theta + i_out) * self.n_phi + i_phi;
        match self.channels {
            Channels::Scalar => [self.values[k]; 3],
            Channels::Rgb => [
                self.values[3 * k],
                self.values[3 * k + 1],
                self.values[3 * k + 2],
            ],
        }
    }

    /// The BSDF value (without any cosine) for polar angles `theta_in`,
    /// `theta_out` in `[0, π/2]` (each from the normal on its own side of
    /// the surface) and the difference of azimuths `phi`, any real number:
    /// it is folded into `[0, π]` (isotropy), so `φ = 0` is `in` and `out`
    /// on the same side of the normal (back-scattering) and `φ = π` the
    /// plane of mirror reflection. Trilinear interpolation between the
    /// samples; angles outside the range are clamped to it.
    pub fn value(&self, theta_in: f32, theta_out: f32, phi: f32) -> [f32; 3] {
        let (i0, i1, ti) = grid(theta_in, FRAC_PI_2, self.n_theta);
        let (o0, o1, to) = grid(theta_out, FRAC_PI_2, self.n_theta);
        let (p0, p1, tp) = grid(fold_phi(phi), PI, self.n_phi);
        let mut out = [0f32; 3];
        for (i, wi) in [(i0, 1.0 - ti), (i1, ti)] {
            for (o, wo) in [(o0, 1.0 - to), (o1, to)] {
                for (p, wp) in [(p0, 1.0 - tp), (p1, tp)] {
                    let w = wi * wo * wp;
                    if w == 0.0 {
                        continue;
                    }
                    let v = self.at(i, o, p);
                    for c in 0..3 {
                        out[c] += w * v[c];
                    }
                }
            }
        }
        out
    }

    /// The measurements as a flat RGB table for a GPU storage buffer:
    /// `3 · n_θ · n_θ · n_φ` floats, entry `(i_θi, i_θo, i_φ)` at
    /// `3 · ((i_θi · n_θ + i_θo) · n_φ + i_φ)` (the file's order), scalar
    /// data repeated in the three channels.
    pub fn gpu_table(&self) -> Vec<f32> {
        match self.channels {
            Channels::Rgb => self.values.clone(),
            Channels::Scalar => self.values.iter().flat_map(|&v| [v, v, v]).collect(),
        }
    }

    /// The directional albedo `∫ f(θi, θo_k, φ) cos θi dωi` over the
    /// hemisphere of `in`, for the outgoing grid angle `θo_k = k/(n_θ − 1) ·
    /// π/2`, per channel; exact for the trilinear interpolant (closed-form
    /// integrals of its linear pieces against `cos θ sin θ`, in f64).
    /// Because the interpolant is linear in `θo` between grid angles, the
    /// albedo at any `θo` is the linear interpolation of these.
    pub fn albedo_at(&self, k: usize) -> [f64; 3] {
        let n = self.n_theta;
        let m = self.n_phi;
        let dt = if n > 1 {
            std::f64::consts::FRAC_PI_2 / (n - 1) as f64
        } else {
            0.0
        };
        // Weight of each θi sample: ∫ of its hat function times cos θ sin θ.
        let mut wt = vec![0f64; n];
        if n == 1 {
            wt[0] = 0.5;
        } else {
            let g = |t: f64| t.sin().powi(2) / 2.0;
            let g1 = |t: f64| -t * (2.0 * t).cos() / 4.0 + (2.0 * t).sin() / 8.0;
            for i in 0..n - 1 {
                let (a, b) = (i as f64 * dt, (i + 1) as f64 * dt);
                let i0 = g(b) - g(a);
                let i1 = g1(b) - g1(a);
                wt[i] += (b * i0 - i1) / dt;
                wt[i + 1] += (i1 - a * i0) / dt;
            }
        }
        // Weight of each φ sample over [0, 2π] (the fold doubles [0, π]).
        let mut wp = vec![0f64; m];
        if m == 1 {
            wp[0] = 2.0 * std::f64::consts::PI;
        } else {
            let dp = std::f64::consts::PI / (m - 1) as f64;
            for j in 0..m - 1 {
                wp[j] += dp;
                wp[j + 1] += dp;
            }
        }
        let mut a = [0f64; 3];
        for (i, &wi) in wt.iter().enumerate() {
            for (j, &wj) in wp.iter().enumerate() {
                let v = self.at(i, k, j);
                for c in 0..3 {
                    a[c] += wi * wj * v[c] as f64;
                }
            }
        }
        a
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::measured::{Location, corpus_file};

    /// An MBSDF file from blocks `(ident, type, n_θ, n_φ, values)`.
    pub fn write(meta: &[&str], blocks: &[(&str, u32, u32, u32, &[f32])]) -> Vec<u8> {
        let mut b = MAGIC.to_vec();
        for m in meta {
            b.extend_from_slice(m.as_bytes());
            b.push(b'\n');
        }
        for (ident, t, nt, np, vals) in blocks {
            b.extend_from_slice(ident.as_bytes());
            b.extend_from_slice(b"=\n");
            for u in [t, nt, np] {
                b.extend_from_slice(&u.to_le_bytes());
            }
            for v in *vals {
                b.extend_from_slice(&v.to_le_bytes());
            }
        }
        b
    }

    /// A smooth synthetic BRDF on a grid: a constant plus a lobe around
    /// the mirror configuration (`θi = θo`, `φ = π`), symmetric in `θi ↔
    /// θo`; `f(i, o, p)` from grid angles.
    pub fn synthetic_values(n_theta: u32, n_phi: u32, rgb: bool) -> Vec<f32> {
        let mut v = Vec::new();
        let nt = n_theta as usize;
        let np = n_phi as usize;
        let ang = |k: usize, n: usize, r: f32| {
            if n > 1 {
                k as f32 / (n - 1) as f32 * r
            } else {
                0.0
            }
        };
        for i in 0..nt {
            for o in 0..nt {
                for p in 0..np {
                    let ti = ang(i, nt, FRAC_PI_2);
                    let to = ang(o, nt, FRAC_PI_2);
                    let ph = ang(p, np, PI);
                    // Mirror direction of `out` against `in`: cos of the angle.
                    let c = ti.cos() * to.cos() - ti.sin() * to.sin() * ph.cos();
                    let lobe = 0.5 * ((c - 1.0) * 6.0).exp();
                    let base = 0.1;
                    if rgb {
                        v.extend([base + lobe, 0.5 * base + lobe, 0.25 * base + 0.5 * lobe]);
                    } else {
                        v.push(base + lobe);
                    }
                }
            }
        }
        v
    }

    fn err(bytes: &[u8]) -> MeasuredError {
        match Mbsdf::parse(bytes) {
            Ok(_) => panic!("parsed what should be an error"),
            Err(e) => e,
        }
    }

    #[test]
    fn sec_23_parses_both_blocks_and_meta_data() {
        let r = synthetic_values(3, 4, true);
        let t: Vec<f32> = (0..2 * 2 * 5).map(|k| k as f32 * 0.01).collect();
        let bytes = write(
            &["name=paint \\\"blue\\\"\\nsecond line", "author=a\\\\b"],
            &[
                ("MBSDF_DATA_REFLECTION", 1, 3, 4, &r),
                ("MBSDF_DATA_TRANSMISSION", 0, 2, 5, &t),
            ],
        );
        let m = Mbsdf::parse(&bytes).unwrap();
        assert_eq!(
            m.meta[0],
            ("name".into(), "paint \"blue\"\nsecond line".into())
        );
        assert_eq!(m.meta[1], ("author".into(), "a\\b".into()));
        let refl = m.reflection.as_ref().unwrap();
        assert_eq!(
            (refl.channels, refl.n_theta, refl.n_phi),
            (Channels::Rgb, 3, 4)
        );
        assert_eq!(refl.values, r);
        let tr = m.transmission.as_ref().unwrap();
        assert_eq!(
            (tr.channels, tr.n_theta, tr.n_phi),
            (Channels::Scalar, 2, 5)
        );
        // The appendix's offset function: i_θi · n_φ · n_θ + i_θo · n_φ + i_φ.
        assert_eq!(tr.at(1, 0, 3), [t[10 + 3]; 3]);
        assert_eq!(tr.at(0, 1, 2), [t[5 + 2]; 3]);
        assert_eq!(refl.at(2, 1, 3)[1], r[3 * (2 * 12 + 4 + 3) + 1]);
        assert_eq!(tr.gpu_table().len(), 3 * 20);
        assert_eq!(tr.gpu_table()[3 * 13..3 * 14], [t[13]; 3]);
        // MBSDF_DATA is the reflection block too; a transmission-only file.
        let only_t = write(&[], &[("MBSDF_DATA_TRANSMISSION", 0, 2, 5, &t)]);
        let m = Mbsdf::parse(&only_t).unwrap();
        assert!(m.reflection.is_none() && m.transmission.is_some());
        let plain = write(&[], &[("MBSDF_DATA", 0, 2, 5, &t)]);
        assert!(Mbsdf::parse(&plain).unwrap().reflection.is_some());
    }

    #[test]
    fn sec_23_interpolation_and_isotropy() {
        // f = θi-index + 10 θo-index + 100 φ-index: linear, so trilinear
        // interpolation reproduces it exactly between samples.
        let (nt, np) = (4usize, 5usize);
        let mut v = Vec::new();
        for i in 0..nt {
            for o in 0..nt {
                for p in 0..np {
                    v.push(i as f32 + 10.0 * o as f32 + 100.0 * p as f32);
                }
            }
        }
        let part = Mbsdf::parse(&write(&[], &[("MBSDF_DATA", 0, 4, 5, &v)]))
            .unwrap()
            .reflection
            .unwrap();
        let dt = FRAC_PI_2 / 3.0;
        let dp = PI / 4.0;
        let f = |ti: f32, to: f32, p: f32| part.value(ti * dt, to * dt, p * dp)[0];
        assert!((f(0.0, 0.0, 0.0) - 0.0).abs() < 1e-4);
        assert!((f(3.0, 3.0, 4.0) - 433.0).abs() < 1e-3);
        assert!((f(1.25, 2.5, 3.5) - (1.25 + 25.0 + 350.0)).abs() < 1e-3);
        // Isotropy: −φ, 2π − φ and φ + 2π are φ.
        let a = part.value(0.3, 0.9, 1.1)[0];
        for p in [-1.1, 2.0 * PI - 1.1, 1.1 + 2.0 * PI, -1.1 - 4.0 * PI] {
            assert!((part.value(0.3, 0.9, p)[0] - a).abs() < 1e-3, "{p}");
        }
        // Outside [0, π/2]: clamped to the last sample.
        assert!((part.value(2.0, 0.0, 0.0)[0] - 3.0).abs() < 1e-4);
        // A resolution of one is constant along the axis.
        let c = Mbsdf::parse(&write(&[], &[("MBSDF_DATA", 0, 1, 1, &[0.25])]))
            .unwrap()
            .reflection
            .unwrap();
        assert_eq!(c.value(1.0, 0.2, 2.0), [0.25; 3]);
        // Its albedo is that of a Lambertian of 0.25 π.
        assert!((c.albedo_at(0)[0] - 0.25 * std::f64::consts::PI).abs() < 1e-9);
    }

    #[test]
    fn sec_23_albedo_is_exact_for_the_interpolant() {
        let v = synthetic_values(7, 9, true);
        let part = Mbsdf::parse(&write(&[], &[("MBSDF_DATA", 1, 7, 9, &v)]))
            .unwrap()
            .reflection
            .unwrap();
        for k in [0usize, 3, 6] {
            let to = k as f32 / 6.0 * FRAC_PI_2;
            // Brute force midpoint rule on a fine grid over the hemisphere.
            let (nt, np) = (600, 400);
            let mut sum = [0f64; 3];
            for a in 0..nt {
                let t = (a as f64 + 0.5) / nt as f64 * std::f64::consts::FRAC_PI_2;
                for b in 0..np {
                    let p = (b as f64 + 0.5) / np as f64 * 2.0 * std::f64::consts::PI;
                    let f = part.value(t as f32, to, p as f32);
                    let w = t.cos()
                        * t.sin()
                        * (std::f64::consts::FRAC_PI_2 / nt as f64)
                        * (2.0 * std::f64::consts::PI / np as f64);
                    for c in 0..3 {
                        sum[c] += f[c] as f64 * w;
                    }
                }
            }
            let exact = part.albedo_at(k);
            for c in 0..3 {
                assert!(
                    (exact[c] - sum[c]).abs() < 2e-4 * sum[c] + 1e-6,
                    "{k} {c}: {exact:?} {sum:?}"
                );
            }
        }
    }

    #[test]
    fn sec_23_every_error_names_its_offset() {
        let v = synthetic_values(2, 3, false);
        let good = write(&["a=b"], &[("MBSDF_DATA_REFLECTION", 0, 2, 3, &v)]);
        assert!(Mbsdf::parse(&good).is_ok());
        let data_at = good.len() - 4 * v.len();
        // Wrong magic.
        let e = err(b"NVIDIA ARC MBSDF V2\nMBSDF_DATA=\n");
        assert_eq!(e.at, Location::Byte(0));
        assert!(e.to_string().contains("not an MBSDF"), "{e}");
        // Empty input.
        assert_eq!(err(b"").at, Location::Byte(0));
        // Header without any block.
        let e = err(b"NVIDIA ARC MBSDF V1\nkey=value\n");
        assert!(e.message.contains("no data block"), "{e}");
        assert_eq!(e.at, Location::Byte(30));
        // Header line without newline (truncated header).
        let e = err(b"NVIDIA ARC MBSDF V1\nkey=val");
        assert_eq!(e.at, Location::Byte(20));
        // Meta-data that is not key=value; non-printable bytes.
        assert!(
            err(b"NVIDIA ARC MBSDF V1\njust words\n")
                .message
                .contains("key=value")
        );
        let e = err(b"NVIDIA ARC MBSDF V1\nk=\x01\n");
        assert_eq!(e.at, Location::Byte(22));
        // Unknown block identifier.
        let e = err(&write(&[], &[("MBSDF_DATA_EMISSION", 0, 2, 3, &v)]));
        assert!(e.message.contains("unknown data block"), "{e}");
        // Truncated data: named at the end of the file.
        let e = err(&good[..good.len() - 3]);
        assert_eq!(e.at, Location::Byte(good.len() - 3));
        assert!(e.message.contains("truncated"), "{e}");
        // Truncated block header.
        let e = err(&good[..data_at - 6]);
        assert_eq!(e.at, Location::Byte(data_at - 8));
        // Bad type, zero and absurd sizes: named at the field, nothing allocated.
        let mut b = good.clone();
        b[data_at - 12..data_at - 8].copy_from_slice(&7u32.to_le_bytes());
        assert_eq!(err(&b).at, Location::Byte(data_at - 12));
        let mut b = good.clone();
        b[data_at - 8..data_at - 4].copy_from_slice(&0u32.to_le_bytes());
        assert_eq!(err(&b).at, Location::Byte(data_at - 8));
        let mut b = good.clone();
        b[data_at - 4..data_at].copy_from_slice(&u32::MAX.to_le_bytes());
        assert_eq!(err(&b).at, Location::Byte(data_at - 4));
        // Within the caps but far more than the file holds: truncated, not
        // a 3 GiB allocation.
        let mut b = good.clone();
        b[data_at - 8..data_at - 4].copy_from_slice(&4000u32.to_le_bytes());
        b[data_at - 4..data_at].copy_from_slice(&16u32.to_le_bytes());
        assert!(err(&b).message.contains("truncated"));
        let mut b = good.clone();
        b[data_at - 8..data_at - 4].copy_from_slice(&4096u32.to_le_bytes());
        b[data_at - 4..data_at].copy_from_slice(&4096u32.to_le_bytes());
        assert!(err(&b).message.contains("more than"));
        // NaN, infinity and a large negative value: named at the value.
        for bad in [f32::NAN, f32::INFINITY, -0.5] {
            let mut b = good.clone();
            b[data_at + 8..data_at + 12].copy_from_slice(&bad.to_le_bytes());
            let e = err(&b);
            assert_eq!(e.at, Location::Byte(data_at + 8), "{bad}: {e}");
        }
        // Noise just below zero is clamped and counted.
        let mut b = good.clone();
        b[data_at + 8..data_at + 12].copy_from_slice(&(-1e-4f32).to_le_bytes());
        let p = Mbsdf::parse(&b).unwrap().reflection.unwrap();
        assert_eq!((p.values[2], p.clamped_negative), (0.0, 1));
        // Trailing bytes after a block; a block repeated; reflection after
        // transmission.
        let mut b = good.clone();
        b.extend_from_slice(b"xyz");
        assert_eq!(err(&b).at, Location::Byte(good.len()));
        let twice = write(
            &[],
            &[
                ("MBSDF_DATA", 0, 2, 3, &v),
                ("MBSDF_DATA_REFLECTION", 0, 2, 3, &v),
            ],
        );
        assert!(err(&twice).message.contains("second"));
        let order = write(
            &[],
            &[
                ("MBSDF_DATA_TRANSMISSION", 0, 2, 3, &v),
                ("MBSDF_DATA", 0, 2, 3, &v),
            ],
        );
        assert!(err(&order).message.contains("comes first"));
        // Every prefix of a good file is an error or the file, never a panic.
        for n in 0..good.len() {
            assert!(Mbsdf::parse(&good[..n]).is_err(), "prefix {n}");
        }
    }

    #[test]
    fn sec_23_sdk_example_files() {
        for name in [
            "example_modules.mbsdf",
            "carpaint_blue.mbsdf",
            "carpaint_green.mbsdf",
        ] {
            let Some(path) = corpus_file(name) else {
                return;
            };
            let m = Mbsdf::parse(&std::fs::read(&path).unwrap()).unwrap();
            let r = m.reflection.as_ref().unwrap();
            assert!(m.transmission.is_none());
            assert_eq!(
                (r.channels, r.n_theta, r.n_phi),
                (Channels::Rgb, 45, 90),
                "{name}"
            );
            // The data peaks in the mirror configuration (θi = θo, φ = π):
            // so φ is the difference of the azimuths of the two directions
            // pointing away from the surface, as this crate uses it.
            let t = 0.5;
            let mirror = r.value(t, t, PI)[0];
            let back = r.value(t, t, 0.0)[0];
            assert!(mirror > 5.0 * back, "{name}: mirror {mirror} back {back}");
            // Albedo of a car paint at normal incidence: below one.
            let a = r.albedo_at(0);
            assert!(a.iter().all(|&c| c > 0.001 && c < 1.0), "{name}: {a:?}");
        }
        // The corpus copy of carpaint_red.mbsdf is 815 bytes short of
        // what its header announces: an error at the end of the file.
        let Some(path) = corpus_file("carpaint_red.mbsdf") else {
            return;
        };
        let bytes = std::fs::read(&path).unwrap();
        let e = Mbsdf::parse(&bytes).unwrap_err();
        assert_eq!(e.at, Location::Byte(bytes.len()));
        assert!(e.message.contains("truncated"), "{e}");
    }
}
