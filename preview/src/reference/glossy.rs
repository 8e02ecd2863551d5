//! Glossy interaction, MDL 1.4 section 21.1.3: `simple_glossy_bsdf`.
//!
//! `simple_glossy_bsdf` is "a microfacet model [6] using a Phong
//! distribution [5] and a v-cavities shadowing term [7]" with
//! "exponent = 2/roughness²": the [`Microfacet`] model with the anisotropic
//! Phong (Ashikhmin-Shirley 2000) distribution, exponents
//! `nu = 2/roughness_u²`, `nv = 2/roughness_v²`, v-cavity shadowing and
//! Ashikhmin-Shirley half-vector sampling. Transmission as for the other
//! microfacet models ("becomes black in transmission mode if the ior values
//! indicate total interior reflection").
//!
//! Not yet modelled: `backscattering_glossy_reflection_bsdf` (the
//! halfway-vector disk model of Edwards et al. 2006 with the spec's
//! symmetrization).

use super::microfacet::{Distribution, Microfacet, Shadowing};
use super::{Rgb, ScatterMode};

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

#[cfg(test)]
mod tests {
    use super::super::check::{self, Reciprocity};
    use super::super::{Bsdf, Vec3};
    use super::*;

    #[test]
    fn sec_21_1_3_simple_glossy_battery() {
        for (k, mode) in [
            ScatterMode::Reflect,
            ScatterMode::Transmit,
            ScatterMode::ReflectTransmit,
        ]
        .into_iter()
        .enumerate()
        {
            let recip = if mode == ScatterMode::Reflect {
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
            let b = simple_glossy(r, r, Rgb::WHITE, ScatterMode::Reflect, 1.5);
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
