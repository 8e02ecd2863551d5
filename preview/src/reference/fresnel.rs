//! Fresnel equations used by the section-21 models.
//!
//! * [`dielectric`]: unpolarized reflectance of a smooth dielectric
//!   boundary, used by the `scatter_reflect_transmit` modes (21.1.2,
//!   21.1.5) and `fresnel_layer` (21.5.2).
//! * [`conductor`]: reflectance for a complex index of refraction
//!   `η + iκ`, used by the `fresnel_factor` modifier (21.4).
//! * [`schlick_curve`]: the Schlick-style curve of `directional_factor`
//!   (21.4) and `custom_curve_layer` (21.5.2).

use super::Rgb;

/// Fresnel reflectance of a dielectric boundary for a direction with
/// `cos_i = cos θ` (> 0) on the near side, where `eta` is the index of
/// refraction of the far side relative to the near side. 1 on total
/// internal reflection.
pub fn dielectric(cos_i: f32, eta: f32) -> f32 {
    let c = cos_i.clamp(0.0, 1.0);
    let sin2_t = (1.0 - c * c) / (eta * eta);
    if sin2_t >= 1.0 {
        return 1.0;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (c - eta * cos_t) / (c + eta * cos_t);
    let rp = (eta * c - cos_t) / (eta * c + cos_t);
    0.5 * (rs * rs + rp * rp)
}

/// Fresnel reflectance of a conductor with complex index of refraction
/// `eta + i·k` (relative to the outside medium), unpolarized, exact
/// formulation (e.g. pbrt-v3 `FrConductor`, after Born & Wolf).
pub fn conductor_scalar(cos_i: f32, eta: f32, k: f32) -> f32 {
    let c = cos_i.clamp(0.0, 1.0);
    let cos2 = c * c;
    let sin2 = 1.0 - cos2;
    let eta2 = eta * eta;
    let k2 = k * k;
    let t0 = eta2 - k2 - sin2;
    let a2plusb2 = (t0 * t0 + 4.0 * eta2 * k2).max(0.0).sqrt();
    let t1 = a2plusb2 + cos2;
    let a = (0.5 * (a2plusb2 + t0)).max(0.0).sqrt();
    let t2 = 2.0 * c * a;
    let rs = (t1 - t2) / (t1 + t2);
    let t3 = cos2 * a2plusb2 + sin2 * sin2;
    let t4 = t2 * sin2;
    let rp = rs * (t3 - t4) / (t3 + t4);
    (0.5 * (rp + rs)).clamp(0.0, 1.0)
}

/// [`conductor_scalar`] per color channel.
pub fn conductor(cos_i: f32, eta: Rgb, k: Rgb) -> Rgb {
    Rgb::new(
        conductor_scalar(cos_i, eta.r, k.r),
        conductor_scalar(cos_i, eta.g, k.g),
        conductor_scalar(cos_i, eta.b, k.b),
    )
}

/// `normal + (grazing − normal) · (1 − cos θ)^exponent`.
pub fn schlick_curve(cos_i: f32, normal: Rgb, grazing: Rgb, exponent: f32) -> Rgb {
    let t = (1.0 - cos_i.clamp(0.0, 1.0)).powf(exponent);
    normal + (grazing - normal) * t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dielectric_known_values() {
        // Normal incidence: ((η−1)/(η+1))² = 0.04 for η = 1.5.
        assert!((dielectric(1.0, 1.5) - 0.04).abs() < 1e-6);
        // Brewster angle: p-polarized reflectance vanishes, R = Rs/2.
        let tb = 1.5f32.atan();
        let r = dielectric(tb.cos(), 1.5);
        let ct = (1.0 - tb.sin().powi(2) / 2.25).sqrt();
        let rs = ((tb.cos() - 1.5 * ct) / (tb.cos() + 1.5 * ct)).powi(2);
        assert!((r - 0.5 * rs).abs() < 1e-6);
        // Grazing → 1; total internal reflection from inside.
        assert!(dielectric(1e-4, 1.5) > 0.99);
        assert_eq!(dielectric(0.5, 1.0 / 1.5), 1.0);
        // Same reflectance for both sides of a refraction pair.
        let ci = 0.7f32;
        let ct = (1.0 - (1.0 - ci * ci) / 2.25).sqrt();
        assert!((dielectric(ci, 1.5) - dielectric(ct, 1.0 / 1.5)).abs() < 1e-5);
    }

    #[test]
    fn conductor_matches_dielectric_without_extinction_and_known_metal() {
        for c in [0.1f32, 0.5, 0.9, 1.0] {
            assert!((conductor_scalar(c, 1.5, 0.0) - dielectric(c, 1.5)).abs() < 1e-5);
        }
        // Normal incidence: ((η−1)² + κ²)/((η+1)² + κ²); gold-ish at 550 nm.
        let (n, k) = (0.43f32, 2.455f32);
        let r0 = ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
        assert!((conductor_scalar(1.0, n, k) - r0).abs() < 1e-5);
        assert!(conductor_scalar(0.0, n, k) > 0.999);
    }
}
