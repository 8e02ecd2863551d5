//! Emission distribution functions of section 21.2 that need no data:
//! `diffuse_edf` and `spot_edf`, as radiance per unit intensity in the
//! distribution's frame (+z its axis). `measured_edf` is
//! [`super::measured::MeasuredEdf`].

use std::f32::consts::PI;

use super::Vec3;

/// `diffuse_edf()`: `1/π`, so that the radiant exitance is the intensity.
pub fn diffuse_edf() -> f32 {
    1.0 / PI
}

/// `spot_edf(exponent, spread)`: `(n + 1) / (2π (1 − cos spread)) · s^n`
/// within the cone of half-angle `spread` about +z, `s` the cosine to the
/// axis rescaled from [cos spread, 1] to [0, 1] ("the hemispherical domain
/// for the distribution is rescaled to this cone"), zero outside. It
/// integrates to 1 over the cone: `∫ s^n dω = 2π (1 − cos spread)/(n + 1)`.
pub fn spot_edf(dir: Vec3, exponent: f32, spread: f32) -> f32 {
    let cos_spread = spread.clamp(1e-3, PI).cos();
    if dir.z <= cos_spread {
        return 0.0;
    }
    let s = (dir.z - cos_spread) / (1.0 - cos_spread);
    let n = exponent.max(0.0);
    (n + 1.0) / (2.0 * PI * (1.0 - cos_spread)) * s.powf(n)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `∫ f dω` over the sphere by the midpoint rule in (cos θ, φ).
    fn integral(f: impl Fn(Vec3) -> f32) -> f64 {
        let (nt, np) = (4000, 16);
        let mut sum = 0f64;
        for a in 0..nt {
            let z = -1.0 + 2.0 * (a as f64 + 0.5) / nt as f64;
            for b in 0..np {
                let phi = (b as f64 + 0.5) / np as f64 * std::f64::consts::TAU;
                sum += f64::from(f(Vec3::from_spherical(z as f32, phi as f32)));
            }
        }
        sum * 2.0 / nt as f64 * std::f64::consts::TAU / np as f64
    }

    // 21.2: the spot's distribution integrates to one over its cone, is
    // zero outside it and peaks on the axis.
    #[test]
    fn sec_21_2_spot_edf_is_a_distribution_over_its_cone() {
        for (exponent, spread) in [(0.0f32, PI), (1.0, PI / 2.0), (8.0, 0.6), (30.0, 1.2)] {
            let total = integral(|w| spot_edf(w, exponent, spread));
            assert!((total - 1.0).abs() < 2e-3, "{exponent} {spread}: {total}");
            let outside = Vec3::from_spherical((spread + 0.01).min(PI).cos(), 0.3);
            assert_eq!(spot_edf(outside, exponent, spread), 0.0);
            let axis = Vec3::new(0.0, 0.0, 1.0);
            assert!(
                spot_edf(axis, exponent, spread)
                    >= spot_edf(Vec3::from_spherical(0.9, 0.0), exponent, spread)
            );
        }
        // The diffuse EDF's exitance, ∫ e cos θ over the hemisphere, is 1.
        let exitance = integral(|w| if w.z > 0.0 { diffuse_edf() * w.z } else { 0.0 });
        assert!((exitance - 1.0).abs() < 1e-3);
    }
}
