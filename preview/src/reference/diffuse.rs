//! Diffuse interaction, MDL 1.4 section 21.1.1.

use super::{Bsdf, Rgb, Sample, Vec3, canonical, sample_cosine_hemisphere};
use std::f32::consts::FRAC_1_PI;

/// `df::diffuse_reflection_bsdf(tint, roughness)`: Lambertian reflection,
/// extended for `roughness > 0` by the *qualitative* Oren-Nayar model
/// (Oren & Nayar 1994, "Generalization of Lambert's reflectance model",
/// the spec's reference \[4\]) with the
/// roughness as the slope deviation σ (radians):
///
/// `f = tint/π · (A + B · max(0, cos(φi − φo)) · sin α · tan β)`,
/// `A = 1 − 0.5 σ²/(σ² + 0.33)`, `B = 0.45 σ²/(σ² + 0.09)`,
/// `α = max(θi, θo)`, `β = min(θi, θo)`.
///
/// Written as `max(0, cos Δφ) sin α tan β = max(0, wi·wo − cos θi cos θo) /
/// max(cos θi, cos θo)`. Reciprocal. Two-sided: reflection on the side of
/// `wo`. Sampling: cosine-weighted hemisphere.
#[derive(Clone, Copy, Debug)]
pub struct DiffuseReflection {
    pub tint: Rgb,
    pub roughness: f32,
}

impl DiffuseReflection {
    pub fn new(tint: Rgb, roughness: f32) -> Self {
        DiffuseReflection {
            tint: tint.clamp01(),
            roughness: roughness.clamp(0.0, 1.0),
        }
    }

    /// `f · π / tint` for `wo.z, wi.z > 0`.
    fn shape(&self, wo: Vec3, wi: Vec3) -> f32 {
        if self.roughness <= 0.0 {
            return 1.0;
        }
        let s2 = self.roughness * self.roughness;
        let a = 1.0 - 0.5 * s2 / (s2 + 0.33);
        let b = 0.45 * s2 / (s2 + 0.09);
        let s = (wi.dot(wo) - wi.z * wo.z).max(0.0);
        let t = wi.z.max(wo.z);
        a + b * if t > 0.0 { s / t } else { 0.0 }
    }
}

impl Bsdf for DiffuseReflection {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let (wo, wi, _) = canonical(wo, wi);
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return Rgb::BLACK;
        }
        self.tint * (FRAC_1_PI * self.shape(wo, wi) * wi.z)
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (wo, wi, _) = canonical(wo, wi);
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        wi.z * FRAC_1_PI
    }
    fn sample(&self, wo: Vec3, u: [f32; 3]) -> Option<Sample> {
        let flip = wo.z < 0.0;
        let wo_c = if flip { wo.flip_z() } else { wo };
        let wi = sample_cosine_hemisphere(u[0], u[1]);
        if wi.z <= 0.0 || wo_c.z == 0.0 {
            return None;
        }
        Some(Sample {
            weight: self.tint * self.shape(wo_c, wi),
            pdf: wi.z * FRAC_1_PI,
            wi: if flip { wi.flip_z() } else { wi },
            is_delta: false,
        })
    }
}

/// `df::diffuse_transmission_bsdf(tint)`: Lambertian transmission,
/// `f = tint/π` on the side opposite `wo`. Reciprocal. Sampling:
/// cosine-weighted on the far hemisphere.
#[derive(Clone, Copy, Debug)]
pub struct DiffuseTransmission {
    pub tint: Rgb,
}

impl DiffuseTransmission {
    pub fn new(tint: Rgb) -> Self {
        DiffuseTransmission {
            tint: tint.clamp01(),
        }
    }
}

impl Bsdf for DiffuseTransmission {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        let (wo, wi, _) = canonical(wo, wi);
        if wo.z <= 0.0 || wi.z >= 0.0 {
            return Rgb::BLACK;
        }
        self.tint * (FRAC_1_PI * -wi.z)
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        let (wo, wi, _) = canonical(wo, wi);
        if wo.z <= 0.0 || wi.z >= 0.0 {
            return 0.0;
        }
        -wi.z * FRAC_1_PI
    }
    fn sample(&self, wo: Vec3, u: [f32; 3]) -> Option<Sample> {
        let wi = sample_cosine_hemisphere(u[0], u[1]);
        if wi.z <= 0.0 || wo.z == 0.0 {
            return None;
        }
        Some(Sample {
            weight: self.tint,
            pdf: wi.z * FRAC_1_PI,
            wi: if wo.z > 0.0 { wi.flip_z() } else { wi },
            is_delta: false,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::check::{self, Reciprocity};
    use super::super::{Pcg32, sample_uniform_sphere};
    use super::*;

    /// White furnace by uniform sphere sampling of `eval` (independent of
    /// the model's own sampling): mean and standard error.
    fn uniform_albedo(b: &dyn Bsdf, wo: Vec3) -> (f32, f32) {
        let mut rng = Pcg32::new(7, 9);
        let n = 200_000;
        let (mut s, mut s2) = (0f64, 0f64);
        for _ in 0..n {
            let wi = sample_uniform_sphere(rng.next_f32(), rng.next_f32());
            let v = b.eval(wo, wi).max_component() as f64 * 4.0 * std::f64::consts::PI;
            s += v;
            s2 += v * v;
        }
        let m = s / n as f64;
        (
            m as f32,
            (((s2 / n as f64 - m * m) / n as f64).sqrt()) as f32,
        )
    }

    #[test]
    fn sec_21_1_1_diffuse_reflection_lambert_battery() {
        check::all(
            &DiffuseReflection::new(Rgb::new(0.9, 0.5, 0.1), 0.0),
            Reciprocity::Symmetric,
            11,
        );
    }

    #[test]
    fn sec_21_1_1_diffuse_reflection_oren_nayar_battery() {
        for r in [0.3, 1.0] {
            check::all(
                &DiffuseReflection::new(Rgb::WHITE, r),
                Reciprocity::Symmetric,
                12,
            );
        }
    }

    #[test]
    fn sec_21_1_1_diffuse_transmission_battery() {
        check::all(
            &DiffuseTransmission::new(Rgb::new(0.2, 0.7, 1.0)),
            Reciprocity::Symmetric,
            13,
        );
    }

    #[test]
    fn sec_21_1_1_white_furnace_diffuse() {
        let wo = Vec3::from_spherical(0.6, 0.2);
        for b in [
            &DiffuseReflection::new(Rgb::WHITE, 0.0) as &dyn Bsdf,
            &DiffuseTransmission::new(Rgb::WHITE),
        ] {
            let (a, se) = uniform_albedo(b, wo);
            assert!((a - 1.0).abs() < 4.0 * se + 1e-3, "albedo {a} ± {se}");
            let (a, _) = check::albedo(b, wo, 10_000, 3);
            assert!(
                (a.min_component() - 1.0).abs() < 1e-5 && (a.max_component() - 1.0).abs() < 1e-5
            );
        }
    }

    #[test]
    fn sec_21_1_1_oren_nayar_loses_energy_and_brightens_backscatter() {
        // The qualitative model: albedo < 1 for σ > 0; retro-reflection
        // brighter than forward scattering at grazing view.
        let b = DiffuseReflection::new(Rgb::WHITE, 0.8);
        let wo = Vec3::from_spherical(0.3, 0.0);
        let (a, _) = uniform_albedo(&b, wo);
        assert!(a < 0.99 && a > 0.6, "albedo {a}");
        let back = b.eval(wo, Vec3::from_spherical(0.5, 0.0)).r;
        let fwd = b
            .eval(wo, Vec3::from_spherical(0.5, std::f32::consts::PI))
            .r;
        assert!(back > fwd * 1.2);
    }
}
