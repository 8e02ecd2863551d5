//! Specular interaction, MDL 1.4 section 21.1.2.

use super::fresnel::dielectric;
use super::{Bsdf, Rgb, Sample, ScatterMode, Vec3, refract};

/// `df::specular_bsdf(tint, mode)`: ideal mirror reflection and/or
/// Snell refraction; a delta distribution (`eval` and `pdf` are zero).
///
/// * `Reflect`: mirror direction, weight `tint`.
/// * `Transmit`: refracted direction, weight `tint`; on total internal
///   reflection the reflection is used instead ("Uses the reflection
///   color in transmission mode if the ior values indicate total interior
///   reflection").
/// * `ReflectTransmit`: reflection with the dielectric Fresnel probability
///   `F`, refraction with `1 − F`; weight `tint` either way, so the total
///   `R + T = tint` (energy-conserving for `tint = 1`).
///
/// `ior`: index of refraction below the surface relative to above.
#[derive(Clone, Copy, Debug)]
pub struct Specular {
    pub tint: Rgb,
    pub mode: ScatterMode,
    pub ior: f32,
}

impl Specular {
    pub fn new(tint: Rgb, mode: ScatterMode, ior: f32) -> Self {
        Specular {
            tint: tint.clamp01(),
            mode,
            ior,
        }
    }
}

impl Bsdf for Specular {
    fn eval(&self, _: Vec3, _: Vec3) -> Rgb {
        Rgb::BLACK
    }
    fn pdf(&self, _: Vec3, _: Vec3) -> f32 {
        0.0
    }
    fn sample(&self, wo: Vec3, u: [f32; 3]) -> Option<Sample> {
        if wo.z == 0.0 {
            return None;
        }
        let n = Vec3::new(0.0, 0.0, wo.z.signum());
        let eta = if wo.z > 0.0 { self.ior } else { 1.0 / self.ior };
        let mirror = Vec3::new(-wo.x, -wo.y, wo.z);
        let refl = Sample {
            wi: mirror,
            weight: self.tint,
            pdf: 1.0,
            is_delta: true,
        };
        let refracted = refract(wo, n, eta);
        match (self.mode, refracted) {
            (ScatterMode::ScatterReflect, _) | (_, None) => Some(refl),
            (ScatterMode::ScatterTransmit, Some(wt)) => Some(Sample { wi: wt, ..refl }),
            (ScatterMode::ScatterReflectTransmit, Some(wt)) => {
                let f = dielectric(wo.z.abs(), eta);
                if u[0] < f {
                    Some(Sample { pdf: f, ..refl })
                } else {
                    Some(Sample {
                        wi: wt,
                        pdf: 1.0 - f,
                        ..refl
                    })
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::check;
    use super::super::{Pcg32, reflect};
    use super::*;

    #[test]
    fn sec_21_1_2_specular_reflect_is_a_mirror_with_albedo_tint() {
        let b = Specular::new(Rgb::WHITE, ScatterMode::ScatterReflect, 1.5);
        for wo in check::wo_grid() {
            for wo in [wo, wo.flip_z()] {
                let s = b.sample(wo, [0.3, 0.3, 0.3]).unwrap();
                assert!(s.is_delta);
                let n = Vec3::new(0.0, 0.0, wo.z.signum());
                assert!((s.wi - reflect(wo, n)).length() < 1e-5);
                let (a, _) = check::albedo(&b, wo, 100, 1);
                assert_eq!(a, Rgb::WHITE);
            }
        }
        let t = Specular::new(Rgb::new(0.5, 0.25, 1.0), ScatterMode::ScatterReflect, 1.5);
        assert_eq!(
            check::albedo(&t, Vec3::new(0.0, 0.0, 1.0), 10, 1).0,
            Rgb::new(0.5, 0.25, 1.0)
        );
    }

    #[test]
    fn sec_21_1_2_specular_transmit_refracts_and_falls_back_to_reflection_on_tir() {
        let b = Specular::new(Rgb::WHITE, ScatterMode::ScatterTransmit, 1.5);
        for wo in check::wo_grid() {
            for wo in [wo, wo.flip_z()] {
                let s = b.sample(wo, [0.5; 3]).unwrap();
                let (eta_o, eta_i) = if wo.z > 0.0 { (1.0, 1.5) } else { (1.5, 1.0) };
                let sin_o = (1.0 - wo.z * wo.z).sqrt();
                if sin_o * eta_o / eta_i > 1.0 {
                    // Total internal reflection: mirror.
                    assert!(s.wi.z * wo.z > 0.0);
                } else {
                    assert!(s.wi.z * wo.z < 0.0);
                    let sin_i = (1.0 - s.wi.z * s.wi.z).sqrt();
                    assert!((eta_o * sin_o - eta_i * sin_i).abs() < 1e-4);
                    // Refracted direction lies in the plane of incidence.
                    assert!((wo.x * s.wi.y - wo.y * s.wi.x).abs() < 1e-5);
                }
                assert_eq!(s.weight, Rgb::WHITE);
            }
        }
    }

    #[test]
    fn sec_21_1_2_specular_both_conserves_energy_and_splits_by_fresnel() {
        let b = Specular::new(Rgb::WHITE, ScatterMode::ScatterReflectTransmit, 1.5);
        let mut rng = Pcg32::new(5, 5);
        for wo in check::wo_grid() {
            for wo in [wo, wo.flip_z()] {
                let eta = if wo.z > 0.0 { 1.5 } else { 1.0 / 1.5 };
                let f = dielectric(wo.z.abs(), eta) as f64;
                let n = 20_000;
                let (mut r, mut t) = (0f64, 0f64);
                for _ in 0..n {
                    let s = b.sample(wo, rng.next3()).unwrap();
                    if s.wi.z * wo.z > 0.0 {
                        r += s.weight.r as f64;
                    } else {
                        t += s.weight.r as f64;
                    }
                }
                let (r, t) = (r / n as f64, t / n as f64);
                assert!((r + t - 1.0).abs() < 1e-6, "R + T = {}", r + t);
                let se = (f * (1.0 - f) / n as f64).sqrt();
                assert!((r - f).abs() < 4.0 * se + 1e-6, "R = {r}, Fresnel {f}");
            }
        }
    }
}
