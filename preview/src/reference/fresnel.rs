//! Fresnel equations used by the section-21 models.
//!
//! * [`dielectric`]: unpolarized reflectance of a smooth dielectric
//!   boundary, used by the `scatter_reflect_transmit` modes (21.1.2,
//!   21.1.5) and `fresnel_layer` (21.5.2).
//! * [`conductor`]: reflectance for a complex index of refraction
//!   `η + iκ`, used by the `fresnel_factor` modifier (21.4).
//! * [`schlick_curve`]: the Schlick-style curve of `directional_factor`
//!   (21.4) and `custom_curve_layer` (21.5.2).
//! * [`thin_film`]: the interference reflectance of a film on a
//!   dielectric or a conductor, for the `thin_film` modifier (21.4).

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

/// A complex number, for the amplitudes of [`thin_film`] (in `f64`, so
/// that the reference is exact to well below the GPU's `f32`).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Complex {
    re: f64,
    im: f64,
}

impl Complex {
    fn new(re: f64, im: f64) -> Complex {
        Complex { re, im }
    }
    fn real(re: f64) -> Complex {
        Complex { re, im: 0.0 }
    }
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: Complex) -> Complex {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn div(self, o: Complex) -> Complex {
        let d = o.re * o.re + o.im * o.im;
        Complex::new(
            (self.re * o.re + self.im * o.im) / d,
            (self.im * o.re - self.re * o.im) / d,
        )
    }
    fn norm2(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    /// The principal root: a negative real number has a positive
    /// imaginary root, so an evanescent wave decays.
    fn sqrt(self) -> Complex {
        let r = self.norm2().sqrt();
        let re = (0.5 * (r + self.re)).max(0.0).sqrt();
        let im = (0.5 * (r - self.re)).max(0.0).sqrt();
        Complex::new(re, if self.im < 0.0 { -im } else { im })
    }
    /// exp(i·self).
    fn exp_i(self) -> Complex {
        let m = (-self.im).exp();
        Complex::new(m * self.re.cos(), m * self.re.sin())
    }
}

/// The wavelengths (nm) that stand for the red, green and blue channels in
/// [`thin_film_rgb`]: the dominant wavelengths of the sRGB primaries.
pub const FILM_WAVELENGTHS: [f32; 3] = [612.0, 549.0, 465.0];

/// The reflectance, unpolarised, of a film of index `film_ior` and
/// `thickness` nanometres between the outside (index 1) and a base of
/// complex index `base_eta + i·base_k`, for light of `wavelength` nm
/// arriving at `cos_i`: the Airy sum of the two interfaces' Fresnel
/// amplitudes with the phase of one round trip through the film, `2β =
/// 4π n₁ d cos θ₁ / λ` (Born & Wolf 1.6.4), for s and p. Time convention
/// exp(−iωt): absorption is a positive imaginary index. A thickness of
/// zero gives the base's own Fresnel reflectance.
pub fn thin_film(
    cos_i: f32,
    thickness: f32,
    film_ior: f32,
    base_eta: f32,
    base_k: f32,
    wavelength: f32,
) -> f32 {
    let c0 = f64::from(cos_i.clamp(0.0, 1.0));
    let sin2 = 1.0 - c0 * c0;
    let n1 = f64::from(film_ior.max(1e-3));
    let n2 = Complex::new(f64::from(base_eta), f64::from(base_k));
    let one = Complex::real(1.0);
    let cos1 = Complex::real(1.0 - sin2 / (n1 * n1)).sqrt();
    let cos2 = one.sub(Complex::real(sin2).div(n2.mul(n2))).sqrt();
    let n1c = Complex::real(n1);
    let a0 = Complex::real(c0);
    let n1_cos1 = n1c.mul(cos1);
    let n2_cos2 = n2.mul(cos2);
    let r01_s = a0.sub(n1_cos1).div(a0.add(n1_cos1));
    let r12_s = n1_cos1.sub(n2_cos2).div(n1_cos1.add(n2_cos2));
    let n1_cos0 = Complex::real(n1 * c0);
    let r01_p = n1_cos0.sub(cos1).div(n1_cos0.add(cos1));
    let n2_cos1 = n2.mul(cos1);
    let n1_cos2 = n1c.mul(cos2);
    let r12_p = n2_cos1.sub(n1_cos2).div(n2_cos1.add(n1_cos2));
    let two_beta = n1_cos1.mul(Complex::real(
        4.0 * std::f64::consts::PI * f64::from(thickness) / f64::from(wavelength),
    ));
    let phase = two_beta.exp_i();
    let airy = |r01: Complex, r12: Complex| {
        r01.add(r12.mul(phase))
            .div(one.add(r01.mul(r12).mul(phase)))
            .norm2()
    };
    (0.5 * (airy(r01_s, r12_s) + airy(r01_p, r12_p))).clamp(0.0, 1.0) as f32
}

/// [`thin_film`] per colour channel at [`FILM_WAVELENGTHS`].
pub fn thin_film_rgb(cos_i: f32, thickness: f32, film_ior: Rgb, base_eta: Rgb, base_k: Rgb) -> Rgb {
    let [r, g, b] = FILM_WAVELENGTHS;
    Rgb::new(
        thin_film(cos_i, thickness, film_ior.r, base_eta.r, base_k.r, r),
        thin_film(cos_i, thickness, film_ior.g, base_eta.g, base_k.g, g),
        thin_film(cos_i, thickness, film_ior.b, base_eta.b, base_k.b, b),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    // 21.4 `thin_film`: without a film the base's Fresnel reflectance.
    #[test]
    fn a_film_of_no_thickness_is_the_bare_interface() {
        for c in [0.05f32, 0.3, 0.6, 0.9, 1.0] {
            for film in [1.2f32, 1.5, 2.4] {
                let bare = thin_film(c, 0.0, film, 1.5, 0.0, 550.0);
                assert!((bare - dielectric(c, 1.5)).abs() < 1e-5, "{c} {film}");
                let metal = thin_film(c, 0.0, film, 0.43, 2.455, 550.0);
                assert!((metal - conductor_scalar(c, 0.43, 2.455)).abs() < 1e-4);
            }
        }
    }

    // A quarter-wave film of index √1.5 on glass cancels the reflection of
    // its wavelength at normal incidence (the anti-reflection coating),
    // and a half-wave film is absent; a film matched to the outside or to
    // the base changes nothing.
    #[test]
    fn interference_follows_the_optical_path() {
        let n1 = 1.5f32.sqrt();
        let quarter = 550.0 / (4.0 * n1);
        assert!(thin_film(1.0, quarter, n1, 1.5, 0.0, 550.0) < 1e-6);
        assert!((thin_film(1.0, 2.0 * quarter, n1, 1.5, 0.0, 550.0) - 0.04).abs() < 1e-5);
        // Away from its wavelength the coating reflects again.
        assert!(thin_film(1.0, quarter, n1, 1.5, 0.0, 450.0) > 1e-3);
        // A high-index quarter-wave film raises the reflectance:
        // ((n0 n2 − n1²)/(n0 n2 + n1²))² for n1 = 2.4 on 1.5.
        let q = 550.0 / (4.0 * 2.4);
        let expected = ((1.5f32 - 2.4 * 2.4) / (1.5 + 2.4 * 2.4)).powi(2);
        assert!((thin_film(1.0, q, 2.4, 1.5, 0.0, 550.0) - expected).abs() < 1e-4);
        for c in [0.2f32, 0.7] {
            assert!((thin_film(c, 300.0, 1.5, 1.5, 0.0, 550.0) - dielectric(c, 1.5)).abs() < 1e-5);
            assert!((thin_film(c, 300.0, 1.0, 1.5, 0.0, 550.0) - dielectric(c, 1.5)).abs() < 1e-5);
        }
    }

    #[test]
    fn film_reflectance_lies_in_the_unit_interval() {
        let mut rng = super::super::Pcg32::new(5, 1);
        for _ in 0..5000 {
            let r = thin_film(
                rng.next_f32(),
                rng.next_f32() * 2000.0,
                0.5 + 2.5 * rng.next_f32(),
                0.2 + 3.0 * rng.next_f32(),
                if rng.next_f32() < 0.5 {
                    0.0
                } else {
                    4.0 * rng.next_f32()
                },
                400.0 + 300.0 * rng.next_f32(),
            );
            assert!((0.0..=1.0).contains(&r) && r.is_finite(), "{r}");
        }
    }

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
