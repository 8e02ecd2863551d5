//! IES LM-63 photometric files (LM-63-1986, -1991, -1995, -2002), the
//! light profiles of `df::measured_edf` (MDL 1.4 section 21.2).
//!
//! Layout: an optional first line `IESNA:LM-63-1995` / `IESNA:LM-63-2002` /
//! `IESNA91` (none in LM-63-1986), keyword lines `[KEY] value` (free text
//! lines in 1986), the line `TILT=NONE|INCLUDE|<file>`, the tilt data when
//! `INCLUDE`, and then numbers separated by blanks, commas or line breaks:
//! number of lamps, lumens per lamp, candela multiplier, number of vertical
//! and horizontal angles, photometric type, units, width, length, height,
//! ballast factor, ballast-lamp photometric factor (future use in 2002),
//! input watts, the vertical angles, the horizontal angles and the candela
//! values, the vertical ones of each horizontal angle in turn.
//!
//! Only photometric type C (1), the type of building and road luminaires,
//! is read: its vertical angle `γ` is measured from the nadir (0°, straight
//! down from the luminaire) to the zenith (180°), its horizontal angle `C`
//! around that axis, counter-clockwise seen from above.
//!
//! # The frame
//!
//! A profile is looked up in the light distribution frame of MDL, which
//! emits along its `+z` axis (the frame of `spot_edf`): **`θ = γ`**, the
//! angle from `+z`, so the nadir — the direction a downlight shines — is
//! `+z`; and **`φ = C`**, the azimuth from `+x` towards `+y`. The MDL SDK's
//! own `core_definitions.mdl` lights a scene with `global_frame` mapping
//! `+z` to `−z` of the scene for exactly this reason (`float3x3(1,0,0,
//! 0,1,0, 0,0,-1)`): a downlight hangs from the ceiling.

use super::MeasuredError;
use std::f64::consts::PI as PI64;

/// Largest number of vertical or horizontal angles accepted (files have
/// up to a few hundred).
pub const MAX_ANGLES: usize = 4096;
/// Largest number of candela values accepted.
pub const MAX_VALUES: usize = 1 << 22;

/// The symmetry of the horizontal angles (LM-63, type C).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HorizontalSymmetry {
    /// One horizontal angle (0): the same in every vertical plane.
    Rotational,
    /// 0°..90°: the same in each quadrant (mirrored about 0–180 and 90–270).
    Quadrant,
    /// 0°..180°: mirrored about the 0–180 plane.
    Bilateral,
    /// 90°..270°: mirrored about the 90–270 plane.
    BilateralAbout90,
    /// 0°..360°: no symmetry.
    None,
}

/// A parsed type C light profile, candela multiplier applied.
#[derive(Clone, Debug, PartialEq)]
pub struct LightProfile {
    /// The first line when it names an LM-63 version (`IESNA…`), else empty
    /// (LM-63-1986).
    pub version: String,
    /// `[KEY] value` lines (a label line without a key, as in LM-63-1986,
    /// has the key `""`).
    pub keywords: Vec<(String, String)>,
    pub lamps: u32,
    /// Lumens per lamp; −1 for absolute photometry.
    pub lumens_per_lamp: f64,
    pub candela_multiplier: f64,
    /// Recorded, not applied: the candela values describe the luminaire
    /// under test, and the preview renders that.
    pub ballast_factor: f64,
    pub input_watts: f64,
    /// Vertical angles `γ` in degrees, increasing: 0..90, 0..180 or 90..180.
    pub vertical: Vec<f64>,
    /// Horizontal angles `C` in degrees, increasing, per [`symmetry`].
    ///
    /// [`symmetry`]: LightProfile::symmetry
    pub horizontal: Vec<f64>,
    pub symmetry: HorizontalSymmetry,
    /// Candela, times the multiplier: `candela[h * vertical.len() + v]`.
    pub candela: Vec<f64>,
}

/// The numbers after the TILT line, each with its line.
struct Numbers<'a> {
    tokens: Vec<(usize, &'a str)>,
    next: usize,
    last_line: usize,
}

impl Numbers<'_> {
    fn number(&mut self, what: &str) -> Result<(usize, f64), MeasuredError> {
        let Some(&(line, tok)) = self.tokens.get(self.next) else {
            return Err(MeasuredError::at_line(
                self.last_line,
                format!("the file ends where {what} should follow"),
            ));
        };
        self.next += 1;
        let v: f64 = tok.parse().map_err(|_| {
            MeasuredError::at_line(line, format!("{tok:?} is not a number ({what})"))
        })?;
        if !v.is_finite() {
            return Err(MeasuredError::at_line(line, format!("{what} is {tok}")));
        }
        Ok((line, v))
    }
    fn count(&mut self, what: &str, max: usize) -> Result<(usize, usize), MeasuredError> {
        let (line, v) = self.number(what)?;
        if v.fract() != 0.0 || v < 1.0 || v > max as f64 {
            return Err(MeasuredError::at_line(
                line,
                format!("{what} is {v}; it must be a whole number from 1 to {max}"),
            ));
        }
        Ok((line, v as usize))
    }
    fn angles(&mut self, what: &str, n: usize) -> Result<Vec<f64>, MeasuredError> {
        let mut out: Vec<f64> = Vec::with_capacity(n);
        for _ in 0..n {
            let (line, a) = self.number(what)?;
            if let Some(&prev) = out.last()
                && a <= prev
            {
                return Err(MeasuredError::at_line(
                    line,
                    format!("{what} {a} after {prev}: the angles must increase"),
                ));
            }
            out.push(a);
        }
        Ok(out)
    }
}

impl LightProfile {
    /// Parse an IES LM-63 file.
    pub fn parse(text: &str) -> Result<LightProfile, MeasuredError> {
        let lines: Vec<&str> = text.lines().collect();
        let mut version = String::new();
        let mut keywords: Vec<(String, String)> = Vec::new();
        let mut tilt_line = None;
        for (k, raw) in lines.iter().enumerate() {
            let line = raw.trim();
            if k == 0 && line.starts_with("IESNA") {
                version = line.to_string();
                continue;
            }
            if let Some(tilt) = line
                .strip_prefix("TILT=")
                .or_else(|| line.strip_prefix("TILT ="))
            {
                tilt_line = Some((k, tilt.trim().to_string()));
                break;
            }
            if let Some(rest) = line.strip_prefix('[') {
                let Some((key, value)) = rest.split_once(']') else {
                    return Err(MeasuredError::at_line(
                        k + 1,
                        format!("keyword line {line:?} has no closing ']'"),
                    ));
                };
                let value = value.trim().to_string();
                if key == "MORE"
                    && let Some(last) = keywords.last_mut()
                {
                    last.1.push('\n');
                    last.1.push_str(&value);
                } else {
                    keywords.push((key.to_string(), value));
                }
            } else if !line.is_empty() {
                // LM-63-1986 has free label lines here; later versions
                // should not, but files in the wild do, and they carry no
                // photometry, so they are kept as labels.
                keywords.push((String::new(), line.to_string()));
            }
        }
        let Some((tilt_k, tilt)) = tilt_line else {
            return Err(MeasuredError::at_line(
                lines.len().max(1),
                "no TILT= line: not an IES LM-63 file",
            ));
        };
        let mut tokens = Vec::new();
        for (k, line) in lines.iter().enumerate().skip(tilt_k + 1) {
            for tok in line.split(|c: char| c.is_whitespace() || c == ',') {
                if !tok.is_empty() {
                    tokens.push((k + 1, tok));
                }
            }
        }
        let mut nums = Numbers {
            tokens,
            next: 0,
            last_line: lines.len(),
        };
        match tilt.as_str() {
            "NONE" => {}
            "INCLUDE" => {
                // Lamp tilt factors: they describe how the output changes
                // when the luminaire is tilted, which a preview does not.
                nums.number("the lamp-to-luminaire geometry")?;
                let (_, n) = nums.count("the number of tilt angles", MAX_ANGLES)?;
                for _ in 0..2 * n {
                    nums.number("a tilt angle or factor")?;
                }
            }
            file => {
                return Err(MeasuredError::at_line(
                    tilt_k + 1,
                    format!(
                        "TILT={file}: tilt data in a separate file is not supported \
                         (use TILT=NONE or TILT=INCLUDE)"
                    ),
                ));
            }
        }
        let (_, lamps) = nums.count("the number of lamps", u32::MAX as usize)?;
        let (_, lumens_per_lamp) = nums.number("the lumens per lamp")?;
        let (mul_line, candela_multiplier) = nums.number("the candela multiplier")?;
        if candela_multiplier < 0.0 {
            return Err(MeasuredError::at_line(
                mul_line,
                format!("candela multiplier {candela_multiplier} is negative"),
            ));
        }
        let (nv_line, n_vert) = nums.count("the number of vertical angles", MAX_ANGLES)?;
        let (_, n_horiz) = nums.count("the number of horizontal angles", MAX_ANGLES)?;
        if n_vert * n_horiz > MAX_VALUES {
            return Err(MeasuredError::at_line(
                nv_line,
                format!("{n_vert} × {n_horiz} candela values is more than {MAX_VALUES}"),
            ));
        }
        let (type_line, ptype) = nums.number("the photometric type")?;
        if ptype != 1.0 {
            let name = match ptype as i64 {
                2 => " (type B, floodlights)",
                3 => " (type A, automotive)",
                _ => "",
            };
            return Err(MeasuredError::at_line(
                type_line,
                format!(
                    "photometric type {ptype}{name} is not supported: only type C (1), \
                     whose vertical angles start at the nadir"
                ),
            ));
        }
        nums.number("the units type")?;
        for what in ["the width", "the length", "the height"] {
            nums.number(what)?;
        }
        let (_, ballast_factor) = nums.number("the ballast factor")?;
        nums.number("the ballast-lamp photometric factor")?;
        let (_, input_watts) = nums.number("the input watts")?;
        let first_v_line = nums.tokens.get(nums.next).map_or(nums.last_line, |t| t.0);
        let vertical = nums.angles("vertical angle", n_vert)?;
        let (v0, v1) = (vertical[0], vertical[n_vert - 1]);
        let ok = n_vert >= 2 && matches!((v0, v1), (0.0, 90.0) | (0.0, 180.0) | (90.0, 180.0));
        if !ok {
            return Err(MeasuredError::at_line(
                first_v_line,
                format!(
                    "vertical angles {v0}..{v1}: type C needs 0..90, 0..180 or 90..180 \
                     (at least two angles)"
                ),
            ));
        }
        let first_h_line = nums.tokens.get(nums.next).map_or(nums.last_line, |t| t.0);
        let horizontal = nums.angles("horizontal angle", n_horiz)?;
        let (h0, h1) = (horizontal[0], horizontal[n_horiz - 1]);
        let symmetry = match (n_horiz, h0, h1) {
            (1, 0.0, _) => HorizontalSymmetry::Rotational,
            (_, 0.0, 90.0) => HorizontalSymmetry::Quadrant,
            (_, 0.0, 180.0) => HorizontalSymmetry::Bilateral,
            (_, 90.0, 270.0) => HorizontalSymmetry::BilateralAbout90,
            (_, 0.0, 360.0) => HorizontalSymmetry::None,
            _ => {
                return Err(MeasuredError::at_line(
                    first_h_line,
                    format!(
                        "horizontal angles {h0}..{h1}: type C needs 0, 0..90, 0..180, 90..270 \
                         or 0..360"
                    ),
                ));
            }
        };
        let mut candela = Vec::with_capacity(n_vert * n_horiz);
        for _ in 0..n_vert * n_horiz {
            let (line, c) = nums.number("a candela value")?;
            if c < 0.0 {
                return Err(MeasuredError::at_line(
                    line,
                    format!("candela value {c} is negative"),
                ));
            }
            candela.push(c * candela_multiplier);
        }
        if let Some(&(line, tok)) = nums.tokens.get(nums.next) {
            return Err(MeasuredError::at_line(
                line,
                format!(
                    "{tok:?} after the last of the {n_vert} × {n_horiz} candela values \
                     (wrong counts?)"
                ),
            ));
        }
        Ok(LightProfile {
            version,
            keywords,
            lamps: lamps as u32,
            lumens_per_lamp,
            candela_multiplier,
            ballast_factor,
            input_watts,
            vertical,
            horizontal,
            symmetry,
            candela,
        })
    }

    /// The stored horizontal angle (degrees) that stands for `c` in
    /// `[0, 360)` by the symmetry.
    fn fold_horizontal(&self, c: f64) -> f64 {
        let c = c.rem_euclid(360.0);
        match self.symmetry {
            HorizontalSymmetry::Rotational => 0.0,
            HorizontalSymmetry::Quadrant => {
                let c = if c > 180.0 { 360.0 - c } else { c };
                if c > 90.0 { 180.0 - c } else { c }
            }
            HorizontalSymmetry::Bilateral => {
                if c > 180.0 {
                    360.0 - c
                } else {
                    c
                }
            }
            HorizontalSymmetry::BilateralAbout90 => {
                if c < 90.0 {
                    180.0 - c
                } else if c > 270.0 {
                    540.0 - c
                } else {
                    c
                }
            }
            HorizontalSymmetry::None => c,
        }
    }

    /// Intensity (candela, times the multiplier) in the direction of polar
    /// angle `theta` from the profile's axis (`θ = γ`, 0 the nadir: `+z` of
    /// MDL's light distribution frame) and azimuth `phi` (`= C`), radians.
    /// Bilinear in `(γ, C)` between the file's angles; zero outside the
    /// vertical range (a 0..90 file emits nothing upwards).
    pub fn intensity(&self, theta: f32, phi: f32) -> f32 {
        self.intensity_deg((theta as f64).to_degrees(), (phi as f64).to_degrees()) as f32
    }

    fn intensity_deg(&self, gamma: f64, c: f64) -> f64 {
        let v = &self.vertical;
        let gamma = gamma.clamp(0.0, 180.0);
        if gamma < v[0] || gamma > v[v.len() - 1] {
            return 0.0;
        }
        let (v0, tv) = bracket(v, gamma);
        let nv = v.len();
        let (h0, th) = bracket(&self.horizontal, self.fold_horizontal(c));
        let h1 = (h0 + 1).min(self.horizontal.len() - 1);
        let at = |h: usize, k: usize| self.candela[h * nv + k];
        let v1 = (v0 + 1).min(nv - 1);
        let lo = at(h0, v0) * (1.0 - tv) + at(h0, v1) * tv;
        let hi = at(h1, v0) * (1.0 - tv) + at(h1, v1) * tv;
        lo * (1.0 - th) + hi * th
    }

    /// The largest intensity (`df::light_profile_maximum`).
    pub fn maximum(&self) -> f32 {
        self.candela.iter().fold(0.0f64, |a, &b| a.max(b)) as f32
    }

    /// `∫ I dω` over the sphere (`df::light_profile_power`; lumens when the
    /// values are candela): exact for the bilinear interpolant, from
    /// closed-form integrals of its linear pieces in `γ` against `sin γ`
    /// and the trapezoid rule in `C`, over the stored horizontal range
    /// times the number of copies the symmetry makes of it.
    pub fn power(&self) -> f32 {
        let v: Vec<f64> = self.vertical.iter().map(|a| a.to_radians()).collect();
        let nv = v.len();
        // Weight of each vertical sample: ∫ hat(γ) sin γ dγ.
        let mut wv = vec![0f64; nv];
        for k in 0..nv - 1 {
            let (a, b) = (v[k], v[k + 1]);
            let h = b - a;
            // ∫ sin = cos a − cos b; ∫ γ sin γ = sin γ − γ cos γ.
            let i0 = a.cos() - b.cos();
            let g1 = |t: f64| t.sin() - t * t.cos();
            let i1 = g1(b) - g1(a);
            wv[k] += (b * i0 - i1) / h;
            wv[k + 1] += (i1 - a * i0) / h;
        }
        let h: Vec<f64> = self.horizontal.iter().map(|a| a.to_radians()).collect();
        let nh = h.len();
        let (mut wh, copies) = (
            vec![0f64; nh],
            match self.symmetry {
                HorizontalSymmetry::Rotational => 1.0,
                HorizontalSymmetry::Quadrant => 4.0,
                HorizontalSymmetry::Bilateral | HorizontalSymmetry::BilateralAbout90 => 2.0,
                HorizontalSymmetry::None => 1.0,
            },
        );
        if nh == 1 {
            wh[0] = 2.0 * PI64;
        } else {
            for k in 0..nh - 1 {
                let d = h[k + 1] - h[k];
                wh[k] += d / 2.0;
                wh[k + 1] += d / 2.0;
            }
        }
        let mut sum = 0.0;
        for (hk, &whk) in wh.iter().enumerate() {
            for (vk, &wvk) in wv.iter().enumerate() {
                sum += whk * wvk * self.candela[hk * nv + vk];
            }
        }
        (sum * copies) as f32
    }

    /// The profile resampled for a GPU storage buffer: `n_theta · n_phi`
    /// floats, entry `j · n_phi + k` the intensity at `θ_j = j/(n_theta −
    /// 1) · π` (both poles included) and `φ_k = k/n_phi · 2π` (periodic).
    /// `n_theta` is raised to 2 and `n_phi` to 1 at least.
    /// [`light_profile_table_eval`] (and `light_profile_eval` in
    /// `shaders/measured.wgsl`) interpolate it bilinearly.
    pub fn gpu_table(&self, n_theta: usize, n_phi: usize) -> Vec<f32> {
        let (nt, np) = (n_theta.max(2), n_phi.max(1));
        let mut out = Vec::with_capacity(nt * np);
        for j in 0..nt {
            let gamma = 180.0 * j as f64 / (nt - 1) as f64;
            for k in 0..np {
                out.push(self.intensity_deg(gamma, 360.0 * k as f64 / np as f64) as f32);
            }
        }
        out
    }
}

/// Index of the interval of the increasing `xs` holding `x` (clamped) and
/// the position in it.
fn bracket(xs: &[f64], x: f64) -> (usize, f64) {
    let n = xs.len();
    if n == 1 || x <= xs[0] {
        return (0, 0.0);
    }
    if x >= xs[n - 1] {
        return (n - 2, 1.0);
    }
    let i = xs.partition_point(|&a| a <= x) - 1;
    let i = i.min(n - 2);
    (i, (x - xs[i]) / (xs[i + 1] - xs[i]))
}

/// Bilinear lookup of a [`LightProfile::gpu_table`] for a unit direction in
/// the light distribution frame, formula for formula `light_profile_eval`
/// of `shaders/measured.wgsl`: `θ = acos(z)`, `φ = atan2(y, x)` in `[0,
/// 2π)` (0 on the axis), wrapping in `φ`.
pub fn light_profile_table_eval(table: &[f32], n_theta: usize, n_phi: usize, dir: [f32; 3]) -> f32 {
    use std::f32::consts::PI;
    let nt = n_theta.max(2);
    let np = n_phi.max(1);
    if table.len() < nt * np {
        return 0.0;
    }
    let theta = dir[2].clamp(-1.0, 1.0).acos();
    let mut phi = 0.0;
    if dir[0] * dir[0] + dir[1] * dir[1] > 1e-12 {
        phi = dir[1].atan2(dir[0]);
        if phi < 0.0 {
            phi += 2.0 * PI;
        }
    }
    let x = (theta / PI * (nt - 1) as f32).clamp(0.0, (nt - 1) as f32);
    let j0 = (x.floor() as usize).min(nt - 2);
    let tj = x - j0 as f32;
    let y = phi / (2.0 * PI) * np as f32;
    let k0f = y.floor();
    let tk = y - k0f;
    let k0 = (k0f as usize) % np;
    let k1 = (k0 + 1) % np;
    let at = |j: usize, k: usize| table[j * np + k];
    let lo = at(j0, k0) * (1.0 - tk) + at(j0, k1) * tk;
    let hi = at(j0 + 1, k0) * (1.0 - tk) + at(j0 + 1, k1) * tk;
    lo * (1.0 - tj) + hi * tj
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::measured::{Location, corpus_file};
    use std::f32::consts::PI;

    /// A file around `body` (the numbers after TILT=NONE).
    fn ies(header: &str, body: &str) -> String {
        format!("{header}\n[TEST] synthetic\n[MORE] second line\nTILT=NONE\n{body}")
    }

    fn profile(vert: &str, horiz: &str, nv: usize, nh: usize, candela: &str) -> LightProfile {
        let text = ies(
            "IESNA:LM-63-2002",
            &format!("1 -1 2.0 {nv} {nh} 1 2 0 0 0\n1.0 1.0 100\n{vert}\n{horiz}\n{candela}\n"),
        );
        LightProfile::parse(&text).unwrap()
    }

    fn err(text: &str) -> MeasuredError {
        LightProfile::parse(text).unwrap_err()
    }

    #[test]
    fn sec_21_2_reads_every_header_version() {
        for header in [
            "IESNA:LM-63-1995",
            "IESNA:LM-63-2002",
            "IESNA91",
            "IESNA:LM-63-1991",
        ] {
            let p = LightProfile::parse(&ies(
                header,
                "1 1000 1 2 1 1 1 0 0 0 1 1 50\n0 90\n0\n10 20\n",
            ))
            .unwrap();
            assert_eq!(p.version, header);
            assert_eq!(
                p.keywords[0],
                ("TEST".into(), "synthetic\nsecond line".into())
            );
            assert_eq!(p.candela, vec![10.0, 20.0]);
        }
        // LM-63-1986: no version line, free text before TILT.
        let p = LightProfile::parse(
            "some label\nanother\nTILT=NONE\n1 1000 1 2 1 1 1 0 0 0 1 1 50\n0 90\n0\n10 20\n",
        )
        .unwrap();
        assert!(p.version.is_empty());
        assert_eq!(p.keywords.len(), 2);
        // TILT=INCLUDE: read and ignored; commas separate numbers too.
        let p = LightProfile::parse(
            "IESNA:LM-63-1995\nTILT=INCLUDE\n1\n3\n0 45 90\n1.0 0.9 0.8\n1,1000,1,2,1,1,1,0,0,0\n1 1 50\n0 90\n0\n10 20\n",
        )
        .unwrap();
        assert_eq!(p.candela, vec![10.0, 20.0]);
    }

    #[test]
    fn sec_21_2_multiplier_interpolation_and_vertical_ranges() {
        // Candela multiplier 2 applied.
        let p = profile("0 45 90", "0", 3, 1, "100 50 0");
        assert_eq!(p.maximum(), 200.0);
        assert!((p.intensity(0.0, 1.0) - 200.0).abs() < 1e-3);
        // Bilinear in γ: 22.5° is halfway between 200 and 100.
        assert!((p.intensity(PI / 8.0, 0.0) - 150.0).abs() < 1e-3);
        // 0..90: nothing above the horizon.
        assert_eq!(p.intensity(2.0, 0.0), 0.0);
        // 90..180: nothing below.
        let up = profile("90 180", "0", 2, 1, "10 30");
        assert_eq!(up.intensity(0.5, 0.0), 0.0);
        assert!((up.intensity(PI * 0.75, 0.0) - 40.0).abs() < 1e-3);
    }

    #[test]
    fn sec_21_2_horizontal_symmetries() {
        // Values 1 + C/10 + 1000·(γ index) so that folding is visible.
        let q = profile("0 180", "0 45 90", 2, 3, "1 1001 5.5 1005.5 10 1010");
        let d = |deg: f32| deg.to_radians();
        let i = |p: &LightProfile, c: f32| p.intensity(0.0, d(c)) / 2.0;
        // Quadrant: C and 180 − C, 180 + C, 360 − C are the same.
        for c in [30.0f32, 150.0, 210.0, 330.0, -30.0] {
            assert!((i(&q, c) - 4.0).abs() < 1e-3, "C = {c}: {}", i(&q, c));
        }
        let b = profile("0 180", "0 90 180", 2, 3, "1 1001 10 1010 19 1019");
        // Bilateral about 0–180: C and 360 − C.
        assert!((i(&b, 45.0) - 5.5).abs() < 1e-3);
        assert!((i(&b, 315.0) - 5.5).abs() < 1e-3);
        assert!((i(&b, 135.0) - 14.5).abs() < 1e-3);
        let b90 = profile("0 180", "90 180 270", 2, 3, "1 1001 10 1010 19 1019");
        // About 90–270: C and 180 − C.
        assert!((i(&b90, 45.0) - 5.5).abs() < 1e-3, "{}", i(&b90, 45.0));
        assert!((i(&b90, 315.0) - 14.5).abs() < 1e-3);
        let full = profile("0 180", "0 120 240 360", 2, 4, "1 1 4 4 7 7 1 1");
        // No symmetry; 360 wraps to 0.
        assert!((i(&full, 60.0) - 2.5).abs() < 1e-3);
        assert!((i(&full, 300.0) - 4.0).abs() < 1e-3);
        assert!((i(&full, 359.999) - 1.0).abs() < 1e-2);
        // γ interpolation at the zenith of the quadrant file.
        assert!((q.intensity(PI, d(90.0)) / 2.0 - 1010.0).abs() < 1e-2);
    }

    #[test]
    fn sec_21_2_power_is_the_integral_over_the_sphere() {
        // Isotropic 1 cd: 4π.
        let iso = profile("0 90 180", "0", 3, 1, "0.5 0.5 0.5");
        assert!((iso.power() - 4.0 * PI).abs() < 1e-4, "{}", iso.power());
        // Downward hemisphere only, every symmetry: 2π.
        for (h, nh, c) in [
            ("0 90", 2, "0.5 0.5 0.5 0.5"),
            ("0 60 180", 3, "0.5 0.5 0.5 0.5 0.5 0.5"),
            ("90 270", 2, "0.5 0.5 0.5 0.5"),
            ("0 90 360", 3, "0.5 0.5 0.5 0.5 0.5 0.5"),
        ] {
            let p = profile("0 90", h, 2, nh, c);
            assert!((p.power() - 2.0 * PI).abs() < 1e-4, "{h}: {}", p.power());
        }
        // An uneven profile against brute force quadrature of intensity().
        let p = profile("0 30 90 180", "0 45 90", 4, 3, "9 5 1 0 4 4 2 1 0 3 6 2");
        let (nt, np) = (900, 720);
        let mut sum = 0f64;
        for a in 0..nt {
            let t = (a as f64 + 0.5) / nt as f64 * PI64;
            for b in 0..np {
                let f = (b as f64 + 0.5) / np as f64 * 2.0 * PI64;
                sum += p.intensity(t as f32, f as f32) as f64
                    * t.sin()
                    * (PI64 / nt as f64)
                    * (2.0 * PI64 / np as f64);
            }
        }
        assert!(
            (p.power() as f64 - sum).abs() < 1e-3 * sum,
            "{} vs {sum}",
            p.power()
        );
    }

    #[test]
    fn sec_21_2_gpu_table_and_its_lookup() {
        let p = profile("0 30 90 180", "0 45 90", 4, 3, "9 5 1 0 4 4 2 1 0 3 6 2");
        let (nt, np) = (181, 360);
        let t = p.gpu_table(nt, np);
        assert_eq!(t.len(), nt * np);
        // Grid points: the exact intensity.
        assert_eq!(t[0], p.intensity(0.0, 0.0));
        assert!((t[60 * np + 45] - p.intensity(PI / 3.0, PI / 4.0)).abs() < 1e-4);
        // In between, the lookup stays within the resampling error.
        let mut rng = crate::reference::Pcg32::new(5, 1);
        for _ in 0..2000 {
            let d = crate::reference::sample_uniform_sphere(rng.next_f32(), rng.next_f32());
            let theta = d.z.acos();
            let phi = d.y.atan2(d.x);
            let a = light_profile_table_eval(&t, nt, np, [d.x, d.y, d.z]);
            let b = p.intensity(theta, phi);
            assert!((a - b).abs() < 0.05 * p.maximum(), "{d:?}: {a} vs {b}");
        }
        // The axis and a short table do not panic.
        assert_eq!(light_profile_table_eval(&t, nt, np, [0.0, 0.0, 1.0]), t[0]);
        assert_eq!(
            light_profile_table_eval(&t[..5], nt, np, [0.0, 0.0, 1.0]),
            0.0
        );
    }

    #[test]
    fn sec_21_2_every_error_names_its_line() {
        let ok =
            "IESNA:LM-63-2002\n[TEST] x\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0\n1 1 10\n0 90\n0\n5 6\n";
        assert!(LightProfile::parse(ok).is_ok());
        let cases: [(&str, usize, &str); 13] = [
            ("IESNA:LM-63-2002\n[TEST] x\n1 2 3\n", 3, "no TILT"),
            ("label\nTILT = NONE\n", 2, "ends"),
            ("IESNA:LM-63-2002\n[TEST x\nTILT=NONE\n", 2, "closing"),
            ("IESNA:LM-63-2002\nTILT=lamp.tlt\n", 2, "separate file"),
            (
                "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 2 2 0 0 0\n1 1 10\n0 90\n0\n5 6\n",
                3,
                "type B",
            ),
            (
                "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0\n1 1 10\n0 x\n0\n5 6\n",
                5,
                "not a number",
            ),
            (
                "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0\n1 1 10\n0 90\n0\n5\n",
                7,
                "ends",
            ),
            (
                "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0\n1 1 10\n90 0\n0\n5 6\n",
                5,
                "increase",
            ),
            (
                "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0\n1 1 10\n0 60\n0\n5 6\n",
                5,
                "vertical angles",
            ),
            (
                "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 2 1 2 0 0 0\n1 1 10\n0 90\n0 270\n5 6 7 8\n",
                6,
                "horizontal angles",
            ),
            (
                "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0\n1 1 10\n0 90\n0\n5 -6\n",
                7,
                "negative",
            ),
            (
                "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 99999 1 1 2 0 0 0\n",
                3,
                "whole number",
            ),
            (
                "IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0\n1 1 10\n0 90\n0\n5 6\n7\n",
                8,
                "after the last",
            ),
        ];
        for (text, line, needle) in cases {
            let e = err(text);
            assert_eq!(e.at, Location::Line(line), "{needle}: {e}");
            assert!(e.message.contains(needle), "{needle}: {e}");
        }
        assert!(err("").message.contains("TILT"));
        let e = err("IESNA:LM-63-2002\nTILT=NONE\n1 -1 -3 2 1 1 2 0 0 0\n");
        assert!(e.message.contains("negative"), "{e}");
        let e = err("IESNA:LM-63-2002\nTILT=NONE\n1 -1 1 2 1 1 2 0 0 0\n1 1 inf\n");
        assert_eq!(e.at, Location::Line(4), "{e}");
        // Every prefix of a good file is an error or the profile, never a panic.
        for n in 0..ok.len() {
            let _ = LightProfile::parse(&ok[..n]);
        }
    }

    #[test]
    fn sec_21_2_sdk_example_profile() {
        let Some(path) = corpus_file("example_modules.ies") else {
            return;
        };
        let p = LightProfile::parse(&std::fs::read_to_string(path).unwrap()).unwrap();
        assert_eq!(p.version, "IESNA91");
        assert_eq!(p.symmetry, HorizontalSymmetry::Rotational);
        assert_eq!((p.vertical.len(), p.horizontal.len()), (16, 1));
        // "a rimlight": the peak, 10 cd, at γ = 90°, the horizon.
        assert_eq!(p.maximum(), 10.0);
        assert!((p.intensity(PI / 2.0, 1.0) - 10.0).abs() < 1e-4);
        assert_eq!(p.intensity(0.0, 0.0), 0.0);
        let power = p.power();
        assert!(power > 10.0 && power < 10.0 * 4.0 * PI, "{power}");
    }
}
