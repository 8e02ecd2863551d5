//! The volume distribution function of section 21.3: `anisotropic_vdf`
//! as the Henyey-Greenstein phase function (Henyey & Greenstein 1941),
//! `directional_bias` its asymmetry `g`, with its exact inverse-CDF
//! sampling (e.g. pbrt-v3 `HenyeyGreenstein`, in the convention of the
//! direction of travel: `g > 0` scatters forward).

use std::f32::consts::PI;

use super::{Frame, Vec3};

/// The phase function at the cosine between the direction of travel
/// before and after scattering; it integrates to 1 over the sphere.
pub fn hg_phase(cos_theta: f32, g: f32) -> f32 {
    let d = 1.0 + g * g - 2.0 * g * cos_theta;
    (1.0 - g * g) / (4.0 * PI * d * d.max(1e-12).sqrt())
}

/// A direction of travel after scattering, distributed as [`hg_phase`]
/// about `travel`.
pub fn hg_sample(travel: Vec3, g: f32, u: [f32; 2]) -> Vec3 {
    let cos_theta = if g.abs() < 1e-3 {
        1.0 - 2.0 * u[0]
    } else {
        let s = (1.0 - g * g) / (1.0 - g + 2.0 * g * u[0]);
        (1.0 + g * g - s * s) / (2.0 * g)
    }
    .clamp(-1.0, 1.0);
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let phi = 2.0 * PI * u[1];
    let frame = Frame::new(travel, Vec3::new(1.0, 0.0, 0.0));
    frame.to_world(Vec3::new(
        sin_theta * phi.cos(),
        sin_theta * phi.sin(),
        cos_theta,
    ))
}

#[cfg(test)]
mod tests {
    use super::super::Pcg32;
    use super::super::stats::chi2_directions;
    use super::*;

    // 21.3: the phase function is a distribution, its mean cosine is the
    // directional bias, and the sampler follows it.
    #[test]
    fn sec_21_3_henyey_greenstein_is_normalised_and_sampled_exactly() {
        for g in [-0.7f32, 0.0, 0.3, 0.9] {
            let n = 200_000;
            let (mut total, mut mean) = (0f64, 0f64);
            for i in 0..n {
                let c = -1.0 + 2.0 * (i as f64 + 0.5) / n as f64;
                let p =
                    f64::from(hg_phase(c as f32, g)) * 2.0 * std::f64::consts::PI * 2.0 / n as f64;
                total += p;
                mean += p * c;
            }
            assert!((total - 1.0).abs() < 1e-3, "{g}: {total}");
            assert!((mean - f64::from(g)).abs() < 2e-3, "{g}: {mean}");
            let travel = Vec3::new(0.3, -0.4, 0.866).normalize();
            let mut rng = Pcg32::new(9, g.to_bits() as u64);
            let samples: Vec<Vec3> = (0..100_000)
                .map(|_| hg_sample(travel, g, [rng.next_f32(), rng.next_f32()]))
                .collect();
            let test = chi2_directions(&|w| hg_phase(travel.dot(w), g), &samples, samples.len());
            assert!(test.p_value >= 1e-4, "{g}: {test:?}");
        }
    }
}
