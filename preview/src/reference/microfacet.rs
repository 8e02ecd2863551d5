//! Microfacet models, MDL 1.4 sections 21.1.3 and 21.1.5:
//! `microfacet_ggx_smith_bsdf`, `microfacet_beckmann_smith_bsdf`,
//! `microfacet_ggx_vcavities_bsdf`, `microfacet_beckmann_vcavities_bsdf`,
//! and (through [`Distribution::Phong`]) `simple_glossy_bsdf`.
//!
//! # Model (Walter et al. 2007, "Microfacet models for refraction through
//! rough surfaces", the spec's reference \[6\])
//!
//! Reflection (`h = normalize(wo + wi)`):
//! `f_r = tint · F_r · D(h) · G(wo, wi, h) / (4 |cos θo| |cos θi|)`.
//!
//! Transmission (`h ∝ −(wo + η wi)`, `η` = index of refraction on the side
//! of `wi` relative to the side of `wo`), in the importance form (see the
//! module [`super`] documentation), Walter's BTDF times `η²`:
//! `f_t = tint · η² · |wi·h| |wo·h| F_t D(h) G / (|cos θi| |cos θo| (wo·h + η wi·h)²)`.
//!
//! `F_r`, `F_t` by mode: `Reflect` 1, 0; `Transmit` 0, 1 (black on total
//! internal reflection, as the spec says); `ReflectTransmit`: the dielectric
//! Fresnel `F(wo·h)` and `1 − F`.
//!
//! * GGX: `D = 1 / (π αu αv (hx²/αu² + hy²/αv² + hz²)²)` (Walter 2007,
//!   in the anisotropic form of Heitz 2014); Beckmann: Walter 2007,
//!   anisotropic (Heitz 2014); Phong: Ashikhmin & Shirley 2000 with
//!   exponents `2/roughness²` (21.1.3).
//! * Smith shadowing: the separable form `G = G1(wo) G1(wi)` (Walter
//!   2007) with the exact anisotropic `Λ` of each distribution (Heitz 2014,
//!   "Understanding the masking-shadowing function in microfacet-based
//!   BRDFs"). The MDL SDK's libbsdf uses the same product.
//!   At normal incidence it equals the height-correlated form.
//! * V-cavities (Torrance-Sparrow / Cook-Torrance, reference \[7\]):
//!   `G1(w, h) = min(1, 2 |hz wz| / |w·h|)`; reflection
//!   `G = min(G1(wo), G1(wi))`, transmission `G = max(0, G1(wo) + G1(wi) − 1)`
//!   (the v-cavity refraction form discussed by Heitz 2014; a brute-force
//!   simulation of the v-groove checks both in the tests).
//!
//! # Sampling
//!
//! * GGX: distribution of visible normals (Heitz 2018, "Sampling the GGX
//!   distribution of visible normals"), `pdf(h) = G1(wo) max(0, wo·h) D(h) / cos θo`.
//!   The Smith GGX VNDF is used for the v-cavity GGX variant too (it is only
//!   the importance function; `eval` uses the v-cavity `G`).
//! * Beckmann: `D(h) cos θh` (Walter 2007, anisotropic by slope
//!   scaling: Beckmann slopes are Gaussian).
//! * Phong: Ashikhmin & Shirley 2000, `pdf(h) = √((nu+1)(nv+1))/(2π) cos^e θh`.
//!
//! Then the mode (or, for `ReflectTransmit`, the Fresnel term as the
//! probability) chooses reflection or refraction about `h`; directions that
//! end on the wrong side are absorbed (`None`). The sample weight is
//! computed in closed form, `tint · D G F |wo·h| / (cos θo pdf(h) P)`, not by
//! calling `eval`, so the consistency test compares two derivations.

use super::fresnel::dielectric;
use super::{Bsdf, Rgb, Sample, ScatterMode, Vec3, reflect, refract};
use std::f32::consts::PI;

/// The microfacet normal distribution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Distribution {
    Ggx,
    Beckmann,
    /// Anisotropic Phong (Ashikhmin-Shirley) with exponent `2/roughness²`.
    Phong,
}

/// The masking-shadowing term.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shadowing {
    Smith,
    VCavities,
}

/// A microfacet BSDF (see the module documentation).
#[derive(Clone, Copy, Debug)]
pub struct Microfacet {
    pub distribution: Distribution,
    pub shadowing: Shadowing,
    /// Width along `tangent_u` (= `roughness_u`, clamped to ≥ 1e-3).
    pub alpha_u: f32,
    /// Width along `tangent_v` (= `roughness_v`, clamped to ≥ 1e-3).
    pub alpha_v: f32,
    pub tint: Rgb,
    pub mode: ScatterMode,
    /// Index of refraction below the surface relative to above.
    pub ior: f32,
}

/// Smallest roughness; below it a GPU implementation should switch to
/// `specular_bsdf` (the spec: "0 specifying pure specular reflection").
pub const MIN_ROUGHNESS: f32 = 1e-3;

/// `|ior − 1|` below which transmission is the straight-through delta
/// (the rough BTDF collapses onto `wi = −wo` as the indices match).
pub const INDEX_MATCHED: f32 = 1e-4;

impl Microfacet {
    pub fn new(
        distribution: Distribution,
        shadowing: Shadowing,
        roughness_u: f32,
        roughness_v: f32,
        tint: Rgb,
        mode: ScatterMode,
        ior: f32,
    ) -> Self {
        Microfacet {
            distribution,
            shadowing,
            alpha_u: roughness_u.max(MIN_ROUGHNESS),
            alpha_v: roughness_v.max(MIN_ROUGHNESS),
            tint: tint.clamp01(),
            mode,
            ior,
        }
    }
    /// `df::microfacet_ggx_smith_bsdf` (21.1.5).
    pub fn ggx_smith(ru: f32, rv: f32, tint: Rgb, mode: ScatterMode, ior: f32) -> Self {
        Self::new(Distribution::Ggx, Shadowing::Smith, ru, rv, tint, mode, ior)
    }
    /// `df::microfacet_beckmann_smith_bsdf` (21.1.5).
    pub fn beckmann_smith(ru: f32, rv: f32, tint: Rgb, mode: ScatterMode, ior: f32) -> Self {
        Self::new(
            Distribution::Beckmann,
            Shadowing::Smith,
            ru,
            rv,
            tint,
            mode,
            ior,
        )
    }
    /// `df::microfacet_ggx_vcavities_bsdf` (21.1.5).
    pub fn ggx_vcavities(ru: f32, rv: f32, tint: Rgb, mode: ScatterMode, ior: f32) -> Self {
        Self::new(
            Distribution::Ggx,
            Shadowing::VCavities,
            ru,
            rv,
            tint,
            mode,
            ior,
        )
    }
    /// `df::microfacet_beckmann_vcavities_bsdf` (21.1.5).
    pub fn beckmann_vcavities(ru: f32, rv: f32, tint: Rgb, mode: ScatterMode, ior: f32) -> Self {
        Self::new(
            Distribution::Beckmann,
            Shadowing::VCavities,
            ru,
            rv,
            tint,
            mode,
            ior,
        )
    }

    fn phong_exponents(&self) -> (f32, f32) {
        (
            2.0 / (self.alpha_u * self.alpha_u),
            2.0 / (self.alpha_v * self.alpha_v),
        )
    }

    fn phong_e(nu: f32, nv: f32, h: Vec3) -> f32 {
        let s = h.x * h.x + h.y * h.y;
        if s > 0.0 {
            (nu * h.x * h.x + nv * h.y * h.y) / s
        } else {
            nu
        }
    }

    /// Normal distribution `D(h)` (zero for `hz ≤ 0`).
    pub fn d(&self, h: Vec3) -> f32 {
        if h.z <= 0.0 {
            return 0.0;
        }
        let (ax, ay) = (self.alpha_u, self.alpha_v);
        match self.distribution {
            Distribution::Ggx => {
                let t = (h.x / ax).powi(2) + (h.y / ay).powi(2) + h.z * h.z;
                1.0 / (PI * ax * ay * t * t)
            }
            Distribution::Beckmann => {
                let z2 = h.z * h.z;
                let tan2 = ((h.x / ax).powi(2) + (h.y / ay).powi(2)) / z2;
                (-tan2).exp() / (PI * ax * ay * z2 * z2)
            }
            Distribution::Phong => {
                let (nu, nv) = self.phong_exponents();
                ((nu + 2.0) * (nv + 2.0)).sqrt() / (2.0 * PI) * h.z.powf(Self::phong_e(nu, nv, h))
            }
        }
    }

    /// Smith `Λ(w)`; Phong uses the Beckmann `Λ` with `α = roughness`
    /// (Walter 2007, section 5.2 correspondence).
    fn lambda(&self, w: Vec3) -> f32 {
        let r2 = (self.alpha_u * w.x).powi(2) + (self.alpha_v * w.y).powi(2);
        let z2 = w.z * w.z;
        if r2 <= 0.0 {
            return 0.0;
        }
        match self.distribution {
            Distribution::Ggx => 0.5 * ((1.0 + r2 / z2).sqrt() - 1.0),
            Distribution::Beckmann | Distribution::Phong => {
                let a = w.z.abs() / r2.sqrt();
                if a > 8.0 {
                    return 0.0;
                }
                0.5 * (erf(a) - 1.0) + (-a * a).exp() / (2.0 * a * PI.sqrt())
            }
        }
    }

    /// Masking `G1(w, h)`.
    pub fn g1(&self, w: Vec3, h: Vec3) -> f32 {
        let wh = w.dot(h);
        if wh * w.z <= 0.0 {
            return 0.0;
        }
        match self.shadowing {
            Shadowing::Smith => 1.0 / (1.0 + self.lambda(w)),
            Shadowing::VCavities => (2.0 * (h.z * w.z).abs() / wh.abs()).min(1.0),
        }
    }

    fn g2(&self, wo: Vec3, wi: Vec3, h: Vec3, transmit: bool) -> f32 {
        let (go, gi) = (self.g1(wo, h), self.g1(wi, h));
        match (self.shadowing, transmit) {
            (Shadowing::Smith, _) => go * gi,
            (Shadowing::VCavities, false) => go.min(gi),
            (Shadowing::VCavities, true) => (go + gi - 1.0).max(0.0),
        }
    }

    fn sample_h(&self, wo: Vec3, u0: f32, u1: f32) -> Vec3 {
        let (ax, ay) = (self.alpha_u, self.alpha_v);
        match self.distribution {
            Distribution::Ggx => sample_ggx_vndf(wo, ax, ay, u0, u1),
            Distribution::Beckmann => {
                let r = (-(1.0 - u0).ln()).sqrt();
                let phi = 2.0 * PI * u1;
                Vec3::new(-ax * r * phi.cos(), -ay * r * phi.sin(), 1.0).normalize()
            }
            Distribution::Phong => {
                let (nu, nv) = self.phong_exponents();
                let q = (u1 * 4.0).min(3.999_999);
                let quadrant = q.floor();
                let f = q - quadrant;
                let p = (((nu + 1.0) / (nv + 1.0)).sqrt() * (0.5 * PI * f).tan()).atan();
                let phi = match quadrant as u32 {
                    0 => p,
                    1 => PI - p,
                    2 => PI + p,
                    _ => 2.0 * PI - p,
                };
                let (s, c) = phi.sin_cos();
                let e = nu * c * c + nv * s * s;
                let cos_t = (1.0 - u0).powf(1.0 / (e + 1.0));
                Vec3::from_spherical(cos_t, phi)
            }
        }
    }

    /// Density of [`Self::sample_h`] with respect to the solid angle of `h`.
    fn pdf_h(&self, wo: Vec3, h: Vec3) -> f32 {
        if h.z <= 0.0 {
            return 0.0;
        }
        match self.distribution {
            Distribution::Ggx => {
                let woh = wo.dot(h);
                if woh <= 0.0 {
                    return 0.0;
                }
                let g1 = 1.0 / (1.0 + self.ggx_lambda(wo));
                g1 * woh * self.d(h) / wo.z
            }
            Distribution::Beckmann => self.d(h) * h.z,
            Distribution::Phong => {
                let (nu, nv) = self.phong_exponents();
                ((nu + 1.0) * (nv + 1.0)).sqrt() / (2.0 * PI) * h.z.powf(Self::phong_e(nu, nv, h))
            }
        }
    }

    fn ggx_lambda(&self, w: Vec3) -> f32 {
        let r2 = (self.alpha_u * w.x).powi(2) + (self.alpha_v * w.y).powi(2);
        0.5 * ((1.0 + r2 / (w.z * w.z)).sqrt() - 1.0)
    }

    /// Fresnel factor and selection probability of reflection at `wo·h`.
    fn reflect_terms(&self, cos_oh: f32, eta: f32) -> (f32, f32) {
        match self.mode {
            ScatterMode::ScatterReflect => (1.0, 1.0),
            ScatterMode::ScatterTransmit => (0.0, 0.0),
            ScatterMode::ScatterReflectTransmit => {
                let f = dielectric(cos_oh, eta);
                (f, f)
            }
        }
    }

    /// The Fresnel reflectance of a refraction pair (`co = wo·h > 0`,
    /// `ci = wi·h < 0`): as [`Self::reflect_terms`], but evaluated from the
    /// side of the lower index of refraction. Both sides give the same value
    /// in exact arithmetic; from the denser side it is ill-conditioned near
    /// the critical angle, which broke reciprocity in f32.
    fn transmit_fresnel(&self, co: f32, ci: f32, eta: f32) -> f32 {
        if self.mode != ScatterMode::ScatterReflectTransmit {
            return self.reflect_terms(co, eta).0;
        }
        if eta >= 1.0 {
            dielectric(co, eta)
        } else {
            dielectric(-ci, 1.0 / eta)
        }
    }

    /// Transmission half vector for canonical `wo` (`wo.z > 0`), `wi.z < 0`,
    /// with `wo·h > 0 > wi·h`; `None` if the pair is not a refraction.
    fn transmit_h(wo: Vec3, wi: Vec3, eta: f32) -> Option<Vec3> {
        let mut h = -(wo + wi * eta);
        let l = h.length();
        if l < 1e-6 {
            return None;
        }
        h = h / l;
        if h.z < 0.0 {
            h = -h;
        }
        (wo.dot(h) > 0.0 && wi.dot(h) < 0.0).then_some(h)
    }

    /// Canonical frame: `wo.z > 0`, relative `eta` of the side below.
    fn frame(&self, wo: Vec3, wi: Vec3) -> (Vec3, Vec3, f32, bool) {
        if wo.z < 0.0 {
            (wo.flip_z(), wi.flip_z(), 1.0 / self.ior, true)
        } else {
            (wo, wi, self.ior, false)
        }
    }
}

impl Bsdf for Microfacet {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let (wo, wi, eta, _) = self.frame(wo, wi);
        if wo.z <= 0.0 || wi.z == 0.0 {
            return Rgb::BLACK;
        }
        if wi.z > 0.0 {
            let h = (wo + wi).normalize();
            let (fr, _) = self.reflect_terms(wo.dot(h), eta);
            if fr == 0.0 {
                return Rgb::BLACK;
            }
            self.tint * (fr * self.d(h) * self.g2(wo, wi, h, false) / (4.0 * wo.z))
        } else {
            if self.mode == ScatterMode::ScatterReflect {
                return Rgb::BLACK;
            }
            let Some(h) = Self::transmit_h(wo, wi, eta) else {
                return Rgb::BLACK;
            };
            let (co, ci) = (wo.dot(h), wi.dot(h));
            let ft = 1.0 - self.transmit_fresnel(co, ci, eta);
            let denom = co + eta * ci;
            self.tint
                * (eta * eta * ci.abs() * co * ft * self.d(h) * self.g2(wo, wi, h, true)
                    / (wo.z * denom * denom))
        }
    }

    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (wo, wi, eta, _) = self.frame(wo, wi);
        if wo.z <= 0.0 || wi.z == 0.0 {
            return 0.0;
        }
        if wi.z > 0.0 {
            let h = (wo + wi).normalize();
            let co = wo.dot(h);
            let (_, pr) = self.reflect_terms(co, eta);
            if pr == 0.0 || co <= 0.0 {
                return 0.0;
            }
            self.pdf_h(wo, h) * pr / (4.0 * co)
        } else {
            if self.mode == ScatterMode::ScatterReflect {
                return 0.0;
            }
            let Some(h) = Self::transmit_h(wo, wi, eta) else {
                return 0.0;
            };
            let (co, ci) = (wo.dot(h), wi.dot(h));
            let pt = 1.0 - self.transmit_fresnel(co, ci, eta);
            let denom = co + eta * ci;
            self.pdf_h(wo, h) * pt * eta * eta * ci.abs() / (denom * denom)
        }
    }

    fn sample(&self, wo: Vec3, u: [f32; 3]) -> Option<Sample> {
        let (wo, _, eta, flipped) = self.frame(wo, wo);
        if wo.z <= 0.0 {
            return None;
        }
        let h = self.sample_h(wo, u[0], u[1]);
        let co = wo.dot(h);
        if co <= 0.0 || h.z <= 0.0 {
            return None;
        }
        let pdf_h = self.pdf_h(wo, h);
        if pdf_h <= 0.0 {
            return None;
        }
        let reflect_lobe = match self.mode {
            ScatterMode::ScatterReflect => true,
            ScatterMode::ScatterTransmit => false,
            ScatterMode::ScatterReflectTransmit => u[2] < dielectric(co, eta),
        };
        if !reflect_lobe && (eta - 1.0).abs() < INDEX_MATCHED {
            // Index-matched boundary: refraction through any microfacet is
            // the straight continuation, a delta (F = 0, so the
            // ReflectTransmit mode always gets here too).
            let wi = -wo;
            return Some(Sample {
                wi: if flipped { wi.flip_z() } else { wi },
                weight: self.tint,
                pdf: 1.0,
                is_delta: true,
            });
        }
        let (wi, g, pdf) = if reflect_lobe {
            let (_, pr) = self.reflect_terms(co, eta);
            let wi = reflect(wo, h);
            if wi.z <= 0.0 {
                return None;
            }
            (wi, self.g2(wo, wi, h, false), pdf_h * pr / (4.0 * co))
        } else {
            let wi = refract(wo, h, eta)?;
            if wi.z >= 0.0 {
                return None;
            }
            let ci = wi.dot(h);
            let pt = 1.0 - self.transmit_fresnel(co, ci, eta);
            let denom = co + eta * ci;
            (
                wi,
                self.g2(wo, wi, h, true),
                pdf_h * pt * eta * eta * ci.abs() / (denom * denom),
            )
        };
        // F / P = 1 in every mode (F is the selection probability in
        // ReflectTransmit, and 1 for the only lobe otherwise).
        let weight = self.tint * (self.d(h) * g * co / (wo.z * pdf_h));
        Some(Sample {
            wi: if flipped { wi.flip_z() } else { wi },
            weight,
            pdf,
            is_delta: false,
        })
    }
}

/// Visible-normal sampling of the anisotropic GGX distribution for
/// `wo.z > 0` (Heitz 2018, JCGT 7(4)).
pub fn sample_ggx_vndf(wo: Vec3, ax: f32, ay: f32, u0: f32, u1: f32) -> Vec3 {
    let vh = Vec3::new(ax * wo.x, ay * wo.y, wo.z).normalize();
    let lensq = vh.x * vh.x + vh.y * vh.y;
    let t1 = if lensq > 0.0 {
        Vec3::new(-vh.y, vh.x, 0.0) / lensq.sqrt()
    } else {
        Vec3::new(1.0, 0.0, 0.0)
    };
    let t2 = vh.cross(t1);
    let r = u0.sqrt();
    let phi = 2.0 * PI * u1;
    let p1 = r * phi.cos();
    let mut p2 = r * phi.sin();
    let s = 0.5 * (1.0 + vh.z);
    p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * p2;
    let nh = t1 * p1 + t2 * p2 + vh * (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt();
    Vec3::new(ax * nh.x, ay * nh.y, nh.z.max(0.0)).normalize()
}

/// Error function, Abramowitz & Stegun 7.1.26 (|error| ≤ 1.5e-7).
pub fn erf(x: f32) -> f32 {
    let s = x.signum();
    let x = x.abs();
    let t = 1.0 / (1.0 + 0.327_591_1 * x);
    let y = 1.0
        - (((((1.061_405_4 * t - 1.453_152_1) * t) + 1.421_413_7) * t - 0.284_496_72) * t
            + 0.254_829_6)
            * t
            * (-x * x).exp();
    s * y
}

#[cfg(test)]
mod tests {
    use super::super::check::{self, Reciprocity};
    use super::*;

    const MODES: [ScatterMode; 3] = [
        ScatterMode::ScatterReflect,
        ScatterMode::ScatterTransmit,
        ScatterMode::ScatterReflectTransmit,
    ];

    fn recip(mode: ScatterMode) -> Reciprocity {
        match mode {
            ScatterMode::ScatterReflect => Reciprocity::Symmetric,
            _ => Reciprocity::Refractive(1.5),
        }
    }

    fn battery(make: fn(f32, f32, Rgb, ScatterMode, f32) -> Microfacet, seed: u64) {
        for (k, mode) in MODES.into_iter().enumerate() {
            for (ru, rv) in [(0.3, 0.3), (0.15, 0.5)] {
                let b = make(ru, rv, Rgb::new(1.0, 0.8, 0.5), mode, 1.5);
                check::all(&b, recip(mode), seed + k as u64);
            }
        }
    }

    #[test]
    fn sec_21_1_5_ggx_smith_battery() {
        battery(Microfacet::ggx_smith, 100);
    }

    #[test]
    fn sec_21_1_5_beckmann_smith_battery() {
        battery(Microfacet::beckmann_smith, 200);
    }

    #[test]
    fn sec_21_1_5_ggx_vcavities_battery() {
        battery(Microfacet::ggx_vcavities, 300);
    }

    #[test]
    fn sec_21_1_5_beckmann_vcavities_battery() {
        battery(Microfacet::beckmann_vcavities, 400);
    }

    #[test]
    fn sec_21_1_5_smith_masking_is_normalized() {
        // ∫ G1(wo, h) max(0, wo·h) D(h) dh = cos θo (Heitz 2014), by
        // midpoint quadrature over the hemisphere of h.
        for dist in [Distribution::Ggx, Distribution::Beckmann] {
            let b = Microfacet::new(
                dist,
                Shadowing::Smith,
                0.4,
                0.25,
                Rgb::WHITE,
                ScatterMode::ScatterReflect,
                1.5,
            );
            for wo in [
                Vec3::from_spherical(0.9, 0.3),
                Vec3::from_spherical(0.3, 1.2),
            ] {
                let (nz, np) = (800, 400);
                let mut s = 0f64;
                for iz in 0..nz {
                    let z = (iz as f64 + 0.5) / nz as f64;
                    for ip in 0..np {
                        let phi = (ip as f64 + 0.5) / np as f64 * 2.0 * std::f64::consts::PI;
                        let h = Vec3::from_spherical(z as f32, phi as f32);
                        s += (b.g1(wo, h) * wo.dot(h).max(0.0) * b.d(h)) as f64;
                    }
                }
                s *= 2.0 * std::f64::consts::PI / (nz * np) as f64;
                assert!((s - wo.z as f64).abs() < 3e-3, "{dist:?}: {s} vs {}", wo.z);
            }
        }
    }

    /// Albedo of a GGX-Smith conductor with no Fresnel loss (`Reflect`
    /// mode, tint 1) at normal incidence.
    pub(crate) fn ggx_normal_albedo(r: f32) -> (f32, f32) {
        let b = Microfacet::ggx_smith(r, r, Rgb::WHITE, ScatterMode::ScatterReflect, 1.5);
        let (a, se) = check::albedo(&b, Vec3::new(0.0, 0.0, 1.0), 400_000, 77);
        (a.r, se)
    }

    #[test]
    fn sec_21_1_5_ggx_single_scattering_albedo_table() {
        // alpha = roughness (MDL's convention, see the module docs).
        let mut got = Vec::new();
        for r in [0.1f32, 0.3, 0.5, 0.8] {
            got.push((r, ggx_normal_albedo(r)));
        }
        eprintln!("GGX albedo at normal incidence (alpha = roughness): {got:?}");
        // Cross-check without the sampling code: quadrature of `eval` over
        // θi (at normal incidence the isotropic value does not depend on φi).
        for &(r, (a, se)) in &got {
            let b = Microfacet::ggx_smith(r, r, Rgb::WHITE, ScatterMode::ScatterReflect, 1.5);
            let wo = Vec3::new(0.0, 0.0, 1.0);
            let n = 20_000;
            let dt = std::f64::consts::FRAC_PI_2 / n as f64;
            let q: f64 = (0..n)
                .map(|i| {
                    let t = (i as f64 + 0.5) * dt;
                    let wi = Vec3::from_spherical(t.cos() as f32, 0.4);
                    b.eval(wo, wi).r as f64 * t.sin() * dt * 2.0 * std::f64::consts::PI
                })
                .sum();
            eprintln!("roughness {r}: quadrature {q:.4}, Monte Carlo {a:.4} ± {se:.4}");
            assert!(
                (q as f32 - a).abs() < 4.0 * se + 1e-3,
                "roughness {r}: quadrature {q} vs {a}"
            );
        }
        // The table: 0.99, 0.88, 0.69, 0.43.
        for ((r, (a, se)), want) in got.into_iter().zip([0.99, 0.88, 0.69, 0.43]) {
            assert!(
                (a - want).abs() < 0.006 + 4.0 * se,
                "roughness {r}: albedo {a} ± {se}, table {want}"
            );
        }
    }

    /// The v-cavity terms against a brute-force 2D simulation of the
    /// v-groove surface (period `2 cos a`, walls of length 1 at slope `a`):
    /// the fraction of the left wall of a groove (normal `h`) seen from
    /// `wo` through the air and, for reflection, from `wi` through the air,
    /// or, for transmission, from `wi` through the material.
    #[test]
    fn sec_21_1_5_vcavities_match_a_simulated_v_groove() {
        let b = Microfacet::ggx_vcavities(
            0.3,
            0.3,
            Rgb::WHITE,
            ScatterMode::ScatterReflectTransmit,
            1.5,
        );
        let zig = |a: f64, x: f64| {
            let p = 2.0 * a.cos();
            let xr = (x + a.cos()).rem_euclid(p) - a.cos();
            -a.sin() + xr.abs() * a.tan()
        };
        // March along the ray; `above`: must stay in the air.
        let clear = |a: f64, x0: f64, z0: f64, d: (f64, f64), above: bool| {
            let mut t = 1e-6;
            while t < 10.0 {
                let (x, z) = (x0 + t * d.0, z0 + t * d.1);
                if above && z > 1e-9 || !above && z < -a.sin() - 1e-9 {
                    return true;
                }
                let inside_air = z > zig(a, x);
                if inside_air != above {
                    return false;
                }
                t += 1e-3;
            }
            true
        };
        let dir = |t: f64| (t.sin(), t.cos());
        let mut checked = [0; 2];
        for a in [0.35f64, 0.7] {
            let h = Vec3::new(a.sin() as f32, 0.0, a.cos() as f32);
            // (θo, θi) signed angles in the x-z plane from +z (θi > π/2: below).
            for (to, ti) in [
                (0.9, -0.8),
                (1.2, 0.3),
                (1.3, 1.1),
                (-0.3, 1.3),
                (0.9, 2.6),
                (1.3, 3.0),
                (-0.2, 2.3),
                (1.1, 2.0),
                (1.3, -1.84),
                (1.0, -2.0),
                (1.25, -1.75),
            ] {
                let (o, i) = (dir(to), dir(ti));
                let wo = Vec3::new(o.0 as f32, 0.0, o.1 as f32);
                let wi = Vec3::new(i.0 as f32, 0.0, i.1 as f32);
                let transmit = wi.z < 0.0;
                if wo.dot(h) <= 0.0 || (wi.dot(h) > 0.0) == transmit {
                    continue;
                }
                checked[transmit as usize] += 1;
                let n = 1000;
                let mut seen = 0;
                for k in 0..n {
                    let s = (k as f64 + 0.5) / n as f64;
                    let (x, z) = (-a.cos() + s * a.cos(), -s * a.sin());
                    if clear(a, x, z, o, true) && clear(a, x, z, i, !transmit) {
                        seen += 1;
                    }
                }
                let sim = seen as f32 / n as f32;
                let g = b.g2(wo, wi, h, transmit);
                assert!(
                    (sim - g).abs() < 5e-3,
                    "a = {a}, θo = {to}, θi = {ti}: simulated {sim}, model {g}"
                );
            }
        }
        assert!(checked[0] >= 4 && checked[1] >= 4, "{checked:?}");
    }

    #[test]
    fn sec_21_1_5_index_matched_transmission_is_straight_through() {
        for mode in [
            ScatterMode::ScatterTransmit,
            ScatterMode::ScatterReflectTransmit,
        ] {
            let b = Microfacet::ggx_smith(0.5, 0.5, Rgb::new(0.5, 1.0, 0.2), mode, 1.0);
            for wo in check::wo_grid() {
                for wo in [wo, wo.flip_z()] {
                    let s = b.sample(wo, [0.3, 0.8, 0.6]).unwrap();
                    assert!(s.is_delta && (s.wi + wo).length() < 1e-6, "{s:?}");
                    assert_eq!(s.weight, Rgb::new(0.5, 1.0, 0.2));
                    assert_eq!(b.pdf(wo, -wo), 0.0);
                }
            }
        }
    }

    #[test]
    fn sec_21_1_5_erf() {
        for (x, e) in [
            (0.0f32, 0.0f32),
            (0.5, 0.520_499_9),
            (1.0, 0.842_700_8),
            (2.0, 0.995_322_3),
            (-1.0, -0.842_700_8),
        ] {
            assert!((erf(x) - e).abs() < 3e-7);
        }
    }
}
