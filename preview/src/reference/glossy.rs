//! Glossy interaction, MDL 1.4 section 21.1.3: `simple_glossy_bsdf`.
//!
//! `simple_glossy_bsdf` is "a microfacet model \[6\] using a Phong
//! distribution \[5\] and a v-cavities shadowing term \[7\]" with
//! "exponent = 2/roughness²": the [`Microfacet`] model with the anisotropic
//! Phong (Ashikhmin-Shirley 2000) distribution, exponents
//! `nu = 2/roughness_u²`, `nv = 2/roughness_v²`, v-cavity shadowing and
//! Ashikhmin-Shirley half-vector sampling. Transmission as for the other
//! microfacet models ("becomes black in transmission mode if the ior values
//! indicate total interior reflection").
//!
//! `backscattering_glossy_reflection_bsdf`: see [`BackscatteringGlossy`].

use super::microfacet::{Distribution, MIN_ROUGHNESS, Microfacet, Shadowing};
use super::{Bsdf, Rgb, Sample, ScatterMode, Vec3, reflect};
use std::f32::consts::PI;

/// `df::simple_glossy_bsdf(roughness_u, roughness_v, tint, tangent_u, mode)`
/// in the local frame (`tangent_u` is the frame's `x`).
pub fn simple_glossy(
    roughness_u: f32,
    roughness_v: f32,
    tint: Rgb,
    mode: ScatterMode,
    ior: f32,
) -> Microfacet {
    Microfacet::new(
        Distribution::Phong,
        Shadowing::VCavities,
        roughness_u,
        roughness_v,
        tint,
        mode,
        ior,
    )
}

/// `df::backscattering_glossy_reflection_bsdf(roughness_u, roughness_v,
/// tint, tangent_u)` (21.1.3): the retro-reflective part of the
/// halfway-vector disk model (Edwards et al. 2006, "The halfway vector disk
/// for BRDF modeling", the spec's reference \[8\]) with the scaling
/// projection, made symmetric as the spec prescribes.
///
/// * Disk distribution: an anisotropic "Phong disk" on the unit disk,
///   `p(u) = √((nu+1)(nv+1))/π · (1 − |u|²)^e(φ)`,
///   `e(φ) = nu cos²φ + nv sin²φ`, exponents `2/roughness²` (spec), sampled
///   like Ashikhmin-Shirley (the radial law of `1 − |u|²` is that of
///   A-S's `cos θh`). The exact disk distribution of Edwards et al. is not
///   specified by MDL; this one is normalized, anisotropic and has the
///   spec's exponent.
/// * Scaling projection centred on `w` (retro-reflection): the half vector
///   is `h = normalize(w + (ux, uy, 0))`, i.e. `u` is the point where the
///   ray along `h` meets the plane `z = cos θw`, minus `w`'s projection. The
///   central projection gives `p(h | w) = p(u) · (cos θw / cos θh)² / cos θh`.
/// * `f = tint · min(p(h|wo), p(h|wi)) / (4 (wo·h) max(cos θo, cos θi))`
///   (the spec's two modifications of `p(h|wo) / (4 (wo·h) cos θi)`).
///   Reciprocal; the sample weight `min(p1, p2) cos θi / (p1 max(cos θo,
///   cos θi))` is ≤ 1, so the albedo is bounded.
/// * Sampling: `u` from the disk distribution around `wo`, `wi` the
///   reflection of `wo` about `h`; `pdf = p(h|wo) / (4 wo·h)`.
#[derive(Clone, Copy, Debug)]
pub struct BackscatteringGlossy {
    /// Exponent along `tangent_u`, `2/roughness_u²`.
    pub nu: f32,
    /// Exponent along `tangent_v`, `2/roughness_v²`.
    pub nv: f32,
    pub tint: Rgb,
}

impl BackscatteringGlossy {
    pub fn new(roughness_u: f32, roughness_v: f32, tint: Rgb) -> Self {
        let e = |r: f32| 2.0 / r.max(MIN_ROUGHNESS).powi(2);
        BackscatteringGlossy {
            nu: e(roughness_u),
            nv: e(roughness_v),
            tint: tint.clamp01(),
        }
    }

    fn exponent(&self, x: f32, y: f32) -> f32 {
        let s = x * x + y * y;
        if s > 0.0 {
            (self.nu * x * x + self.nv * y * y) / s
        } else {
            self.nu
        }
    }

    /// Disk density at `(x, y)`.
    fn disk(&self, x: f32, y: f32) -> f32 {
        let t = 1.0 - x * x - y * y;
        if t <= 0.0 {
            return 0.0;
        }
        ((self.nu + 1.0) * (self.nv + 1.0)).sqrt() / PI * t.powf(self.exponent(x, y))
    }

    fn sample_disk(&self, u0: f32, u1: f32) -> (f32, f32) {
        let q = (u1 * 4.0).min(3.999_999);
        let quadrant = q.floor();
        let f = q - quadrant;
        let p = (((self.nu + 1.0) / (self.nv + 1.0)).sqrt() * (0.5 * PI * f).tan()).atan();
        let phi = match quadrant as u32 {
            0 => p,
            1 => PI - p,
            2 => PI + p,
            _ => 2.0 * PI - p,
        };
        let (s, c) = phi.sin_cos();
        let e = self.nu * c * c + self.nv * s * s;
        let t = (1.0 - u0).powf(1.0 / (e + 1.0));
        let r = (1.0 - t).max(0.0).sqrt();
        (r * c, r * s)
    }

    /// `p(h | w)`: the density of `h` under the scaling projection around `w`.
    fn p_h(&self, w: Vec3, h: Vec3) -> f32 {
        let s = w.z / h.z;
        let d = self.disk(s * h.x - w.x, s * h.y - w.y);
        d * s * s / h.z
    }
}

impl Bsdf for BackscatteringGlossy {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let (wo, wi, _) = super::canonical(wo, wi);
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        let h = (wo + wi).normalize();
        let p = self.p_h(wo, h).min(self.p_h(wi, h));
        self.tint * (p * wi.z / (4.0 * wo.dot(h) * wo.z.max(wi.z)))
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (wo, wi, _) = super::canonical(wo, wi);
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        let h = (wo + wi).normalize();
        self.p_h(wo, h) / (4.0 * wo.dot(h))
    }
    fn sample(&self, wo: Vec3, u: [f32; 3]) -> Option<Sample> {
        let flip = wo.z < 0.0;
        let wo = if flip { wo.flip_z() } else { wo };
        if wo.z <= 0.0 {
            return None;
        }
        let (ux, uy) = self.sample_disk(u[0], u[1]);
        let q = Vec3::new(wo.x + ux, wo.y + uy, wo.z);
        let h = q.normalize();
        let wi = reflect(wo, h);
        if wi.z <= 0.0 {
            return None;
        }
        let s = wo.z / h.z;
        let p1 = self.disk(ux, uy) * s * s / h.z;
        if p1 <= 0.0 {
            return None;
        }
        let p2 = self.p_h(wi, h);
        let co = wo.dot(h);
        Some(Sample {
            wi: if flip { wi.flip_z() } else { wi },
            weight: self.tint * (p1.min(p2) * wi.z / (p1 * wo.z.max(wi.z))),
            pdf: p1 / (4.0 * co),
            is_delta: false,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::check::{self, Reciprocity};
    use super::*;

    #[test]
    fn sec_21_1_3_backscattering_glossy_battery() {
        for (ru, rv) in [(0.3, 0.3), (0.2, 0.6), (0.8, 0.8)] {
            check::all(
                &BackscatteringGlossy::new(ru, rv, Rgb::new(1.0, 0.7, 0.5)),
                Reciprocity::Symmetric,
                800,
            );
        }
    }

    #[test]
    fn sec_21_1_3_backscattering_glossy_peaks_towards_the_viewer() {
        let b = BackscatteringGlossy::new(0.3, 0.3, Rgb::WHITE);
        let wo = Vec3::from_spherical(0.6, 0.5);
        let mirror = Vec3::new(-wo.x, -wo.y, wo.z);
        assert!(b.eval(wo, wo).r > 10.0 * b.eval(wo, mirror).r);
        // The disk distribution is normalized: ∫ p(u) dA = 1.
        let n = 1000;
        let mut s = 0f64;
        for i in 0..n {
            for j in 0..n {
                let x = -1.0 + 2.0 * (i as f32 + 0.5) / n as f32;
                let y = -1.0 + 2.0 * (j as f32 + 0.5) / n as f32;
                s += b.disk(x, y) as f64;
            }
        }
        s *= 4.0 / (n * n) as f64;
        assert!((s - 1.0).abs() < 5e-3, "{s}");
    }

    #[test]
    fn sec_21_1_3_simple_glossy_battery() {
        for (k, mode) in [
            ScatterMode::ScatterReflect,
            ScatterMode::ScatterTransmit,
            ScatterMode::ScatterReflectTransmit,
        ]
        .into_iter()
        .enumerate()
        {
            let recip = if mode == ScatterMode::ScatterReflect {
                Reciprocity::Symmetric
            } else {
                Reciprocity::Refractive(1.5)
            };
            for (ru, rv) in [(0.3, 0.3), (0.15, 0.5)] {
                check::all(
                    &simple_glossy(ru, rv, Rgb::new(0.9, 1.0, 0.4), mode, 1.5),
                    recip,
                    500 + k as u64,
                );
            }
        }
    }

    #[test]
    fn sec_21_1_3_simple_glossy_phong_distribution_is_normalized() {
        // ∫ D(h) cos θh dω = 1 for the isotropic Phong distribution with
        // exponent 2/roughness² (the model's projected-area normalization).
        for r in [0.2f32, 0.5] {
            let b = simple_glossy(r, r, Rgb::WHITE, ScatterMode::ScatterReflect, 1.5);
            let n = 2000;
            let mut s = 0f64;
            for i in 0..n {
                let z = (i as f64 + 0.5) / n as f64;
                s += (b.d(Vec3::new((1.0 - z * z).sqrt() as f32, 0.0, z as f32)) as f64) * z;
            }
            s *= 2.0 * std::f64::consts::PI / n as f64;
            assert!((s - 1.0).abs() < 2e-3, "roughness {r}: {s}");
            // Narrower lobe at lower roughness.
            let wo = Vec3::from_spherical(0.8, 0.0);
            let mirror = Vec3::new(-wo.x, -wo.y, wo.z);
            assert!(b.eval(wo, mirror).r > b.eval(wo, Vec3::from_spherical(0.8, 1.0)).r);
        }
    }
}
