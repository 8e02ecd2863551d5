//! Distribution function modifiers (MDL 1.4 section 21.4) and combiners
//! (section 21.5): `tint`, `fresnel_factor`, `directional_factor`,
//! `measured_curve_factor`,
//! `normalized_mix`, `clamped_mix`, `weighted_layer`, `fresnel_layer`,
//! `custom_curve_layer` (scalar weights).
//!
//! # Modifier angle
//!
//! The directional modifiers (`fresnel_factor`, `directional_factor`)
//! evaluate their curve at `cos θ = |wo·h|` with `h = normalize(wo + wi)` for
//! reflection (the microfacet half vector; the normal for a mirror
//! reflection, so a delta base gets the factor of its own angle) and at
//! `|cos θo|` for transmission. Reciprocal for reflection.
//!
//! # Mixing and sampling
//!
//! A mix `Σ w_k f_k` samples component `k` with probability `w_k / W`
//! (`W = Σ w_k`, the rest `1 − W` is absorption folded into the weight).
//! A non-delta sample gets the weight `Σ w_k eval_k / Σ (w_k/W) pdf_k` of the
//! whole mixture (one-sample MIS over the components, as in pbrt's
//! `BSDF::Sample_f`), so `weight = eval / pdf` holds for the combined BSDF;
//! a delta sample gets `W · weight_k`.
//!
//! # Layering: the energy-conserving choice
//!
//! The layerers are modelled as *directional mixes*: `f = t(wo) f_layer +
//! (1 − t(wo)) f_base` with `t = weight` (`weighted_layer`),
//! `t = weight · F_dielectric(|cos θo|, ior)` (`fresnel_layer`), or
//! `t = weight · curve(|cos θo|)` (`custom_curve_layer`), which is the
//! spec's literal "the base is weighted with 1 − (weight·fresnel(ior))".
//! The albedo is a convex combination of the two albedos, so it is ≤ 1
//! whenever both are (a white layer over a white base is a white furnace).
//! `t` depends on `wo` only, so `fresnel_layer` and `custom_curve_layer` are
//! **not reciprocal**; a reciprocal layering (Weidlich & Wilkie 2007: base
//! times `(1 − F(θo))(1 − F(θi))`, which loses energy, or albedo-scaled
//! forms after Kelemen & Szirmay-Kalos 2001 / d'Eon) is left open. The
//! `normal` parameter of the layerers (a separate normal for the top layer)
//! is not modelled: all components share the local frame.

use super::fresnel::{conductor, dielectric, schlick_curve, thin_film_rgb};
use super::{Bsdf, Rgb, Sample, Vec3};

/// Cosine used by the directional modifiers (see the module docs).
fn modifier_cos(wo: Vec3, wi: Vec3) -> f32 {
    if wo.z * wi.z > 0.0 {
        let h = wo + wi;
        let l = h.length();
        if l > 0.0 {
            return (wo.dot(h) / l).abs();
        }
    }
    wo.z.abs()
}

/// A modifier: the base times a color factor of `(wo, wi)`.
struct Scaled<B, F> {
    base: B,
    factor: F,
}

impl<B: Bsdf, F: Fn(Vec3, Vec3) -> Rgb> Bsdf for Scaled<B, F> {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        self.base.eval(wo, wi) * (self.factor)(wo, wi)
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        self.base.pdf(wo, wi)
    }
    fn sample(&self, wo: Vec3, u: [f32; 3]) -> Option<Sample> {
        let mut s = self.base.sample(wo, u)?;
        s.weight = s.weight * (self.factor)(wo, s.wi);
        Some(s)
    }
}

/// `df::tint(tint, base)` (21.4): the base times `tint` (clamped to [0, 1]).
pub fn tint<B: Bsdf + 'static>(tint: Rgb, base: B) -> Box<dyn Bsdf> {
    let t = tint.clamp01();
    Box::new(Scaled {
        base,
        factor: move |_: Vec3, _: Vec3| t,
    })
}

/// `df::fresnel_factor(ior, extinction_coefficient, base)` (21.4): the base
/// times the conductor Fresnel reflectance for `ior + i·extinction`.
pub fn fresnel_factor<B: Bsdf + 'static>(ior: Rgb, extinction: Rgb, base: B) -> Box<dyn Bsdf> {
    Box::new(Scaled {
        base,
        factor: move |wo: Vec3, wi: Vec3| conductor(modifier_cos(wo, wi), ior, extinction),
    })
}

/// `df::directional_factor(normal_tint, grazing_tint, exponent, base)`
/// (21.4): the base times `normal + (grazing − normal)(1 − cos θ)^exponent`
/// (Schlick's curve for the default exponent 5).
pub fn directional_factor<B: Bsdf + 'static>(
    normal_tint: Rgb,
    grazing_tint: Rgb,
    exponent: f32,
    base: B,
) -> Box<dyn Bsdf> {
    let (n, g) = (normal_tint.clamp01(), grazing_tint.clamp01());
    Box::new(Scaled {
        base,
        factor: move |wo: Vec3, wi: Vec3| schlick_curve(modifier_cos(wo, wi), n, g, exponent),
    })
}

/// `df::measured_curve_factor(curve_values, base)` (21.4): the base times a
/// reflectance curve measured at equally spaced angles from 0 to π/2,
/// interpolated linearly in the angle (values clamped to [0, 1]). An empty
/// curve is black.
pub fn measured_curve_factor<B: Bsdf + 'static>(curve_values: Vec<Rgb>, base: B) -> Box<dyn Bsdf> {
    let curve: Vec<Rgb> = curve_values.into_iter().map(Rgb::clamp01).collect();
    Box::new(Scaled {
        base,
        factor: move |wo: Vec3, wi: Vec3| measured_curve(&curve, modifier_cos(wo, wi)),
    })
}

/// A curve measured at equally spaced angles from 0 to π/2 at the angle of
/// cosine `cos`, interpolated linearly in the angle; an empty curve is
/// black.
pub fn measured_curve(curve: &[Rgb], cos: f32) -> Rgb {
    let n = curve.len();
    if n == 0 {
        return Rgb::BLACK;
    }
    if n == 1 {
        return curve[0];
    }
    let theta = cos.clamp(0.0, 1.0).acos();
    let x = theta / std::f32::consts::FRAC_PI_2 * (n - 1) as f32;
    let i = (x.floor() as usize).min(n - 2);
    let t = x - i as f32;
    curve[i] * (1.0 - t) + curve[i + 1] * t
}

/// `df::thin_film(thickness, film_ior, df::fresnel_factor(ior,
/// extinction_coefficient, base))` (21.4): the conductor's reflectance
/// through a film of `thickness` nm.
pub fn thin_film_fresnel_factor<B: Bsdf + 'static>(
    thickness: f32,
    film_ior: Rgb,
    ior: Rgb,
    extinction: Rgb,
    base: B,
) -> Box<dyn Bsdf> {
    Box::new(Scaled {
        base,
        factor: move |wo: Vec3, wi: Vec3| {
            thin_film_rgb(modifier_cos(wo, wi), thickness, film_ior, ior, extinction)
        },
    })
}

fn mix_eval(weights: &[Rgb], comps: &[Box<dyn Bsdf>], wo: Vec3, wi: Vec3) -> Rgb {
    let mut f = Rgb::BLACK;
    for (w, c) in weights.iter().zip(comps) {
        if w.max_component() > 0.0 {
            f += c.eval(wo, wi) * *w;
        }
    }
    f
}

/// Selection probabilities: proportional to the mean of each weight's
/// channels; returns them and their sum `W`.
fn selection(weights: &[Rgb]) -> (Vec<f32>, f32) {
    let m: Vec<f32> = weights.iter().map(|w| (w.r + w.g + w.b) / 3.0).collect();
    let total: f32 = m.iter().sum();
    (
        m.into_iter()
            .map(|x| if total > 0.0 { x / total } else { 0.0 })
            .collect(),
        total,
    )
}

fn mix_pdf(weights: &[Rgb], comps: &[Box<dyn Bsdf>], wo: Vec3, wi: Vec3) -> f32 {
    let (p, _) = selection(weights);
    let mut pdf = 0.0;
    for (p, c) in p.iter().zip(comps) {
        if *p > 0.0 {
            pdf += c.pdf(wo, wi) * *p;
        }
    }
    pdf
}

fn mix_sample(weights: &[Rgb], comps: &[Box<dyn Bsdf>], wo: Vec3, u: [f32; 3]) -> Option<Sample> {
    let (probs, total) = selection(weights);
    if total <= 0.0 {
        return None;
    }
    // Pick a component with u[2] and rescale u[2] for reuse.
    let mut acc = 0.0;
    let mut chosen = None;
    let last = probs.iter().rposition(|p| *p > 0.0)?;
    for (k, p) in probs.iter().enumerate() {
        if *p > 0.0 && (u[2] < acc + p || k == last) {
            chosen = Some((k, *p, ((u[2] - acc) / p).clamp(0.0, 0.999_999)));
            break;
        }
        acc += p;
    }
    let (k, p, u2) = chosen?;
    let s = comps[k].sample(wo, [u[0], u[1], u2])?;
    if s.is_delta {
        return Some(Sample {
            weight: s.weight * weights[k] / p,
            pdf: s.pdf * p,
            ..s
        });
    }
    let pdf = mix_pdf(weights, comps, wo, s.wi);
    if pdf <= 0.0 {
        return None;
    }
    Some(Sample {
        weight: mix_eval(weights, comps, wo, s.wi) / pdf,
        pdf,
        ..s
    })
}

/// A weighted sum of BSDFs (21.5.1) with weights already made valid (each
/// channel in [0, 1], sum ≤ 1 per channel). Scalar mixers store grey
/// weights.
pub struct Mix {
    pub weights: Vec<Rgb>,
    pub components: Vec<Box<dyn Bsdf>>,
}

impl Mix {
    /// `df::normalized_mix`: weights clamped to [0, 1]; if their sum exceeds
    /// 1 they are divided by it.
    pub fn normalized(components: Vec<(f32, Box<dyn Bsdf>)>) -> Mix {
        Self::color_normalized(
            components
                .into_iter()
                .map(|(w, c)| (Rgb::splat(w), c))
                .collect(),
        )
    }

    /// `df::color_normalized_mix`: "if the sum of the weights exceeds
    /// `color(1)` anywhere, the weights are normalized by dividing them
    /// equally by the maximum of this sum" (no color shift).
    pub fn color_normalized(components: Vec<(Rgb, Box<dyn Bsdf>)>) -> Mix {
        let (mut weights, components): (Vec<Rgb>, Vec<_>) = components
            .into_iter()
            .map(|(w, c)| (w.clamp01(), c))
            .unzip();
        let sum = weights
            .iter()
            .fold(Rgb::BLACK, |a, w| a + *w)
            .max_component();
        if sum > 1.0 {
            weights.iter_mut().for_each(|w| *w = *w / sum);
        }
        Mix {
            weights,
            components,
        }
    }

    /// `df::clamped_mix`: weights summed in order; the one that would make
    /// the sum exceed 1 is replaced by `1 − sum`, later ones by 0.
    pub fn clamped(components: Vec<(f32, Box<dyn Bsdf>)>) -> Mix {
        Self::color_clamped(
            components
                .into_iter()
                .map(|(w, c)| (Rgb::splat(w), c))
                .collect(),
        )
    }

    /// `df::color_clamped_mix`: as [`Mix::clamped`] per channel.
    pub fn color_clamped(components: Vec<(Rgb, Box<dyn Bsdf>)>) -> Mix {
        let mut sum = Rgb::BLACK;
        let (weights, components) = components
            .into_iter()
            .map(|(w, c)| {
                let w = w.clamp01().zip(sum, |w, s| w.min(1.0 - s).max(0.0));
                sum += w;
                (w, c)
            })
            .unzip();
        Mix {
            weights,
            components,
        }
    }
}

impl Bsdf for Mix {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        mix_eval(&self.weights, &self.components, wo, wi)
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        mix_pdf(&self.weights, &self.components, wo, wi)
    }
    fn sample(&self, wo: Vec3, u: [f32; 3]) -> Option<Sample> {
        mix_sample(&self.weights, &self.components, wo, u)
    }
}

/// How a layerer weights its top layer (21.5.2); scalar layerers store grey
/// colors.
#[derive(Clone, Debug)]
pub enum LayerWeight {
    /// `weighted_layer(weight, ..)`, `color_weighted_layer`.
    Constant(Rgb),
    /// `fresnel_layer(ior, weight, ..)`, `color_fresnel_layer`:
    /// `weight · F_dielectric(cos θo, ior)` per channel.
    Fresnel { ior: Rgb, weight: Rgb },
    /// `thin_film(thickness, film_ior, fresnel_layer(ior, weight, ..))`
    /// and the colour form: the film's reflectance instead of `F`.
    FilmFresnel {
        thickness: f32,
        film_ior: Rgb,
        ior: Rgb,
        weight: Rgb,
    },
    /// `measured_curve_layer(curve_values, weight, ..)` and
    /// `color_measured_curve_layer`: colour curves in both forms.
    MeasuredCurve { values: Vec<Rgb>, weight: Rgb },
    /// `custom_curve_layer(normal_reflectivity, grazing_reflectivity,
    /// exponent, weight, ..)`, `color_custom_curve_layer`.
    Curve {
        normal: Rgb,
        grazing: Rgb,
        exponent: f32,
        weight: Rgb,
    },
}

/// A layerer as a directional mix (see the module docs).
pub struct Layer {
    pub weight: LayerWeight,
    /// `[layer, base]`.
    pub components: [Box<dyn Bsdf>; 2],
}

impl Layer {
    /// `df::weighted_layer(weight, layer, base)`.
    pub fn weighted(weight: f32, layer: Box<dyn Bsdf>, base: Box<dyn Bsdf>) -> Layer {
        Self::color_weighted(Rgb::splat(weight), layer, base)
    }
    /// `df::color_weighted_layer(weight, layer, base)`.
    pub fn color_weighted(weight: Rgb, layer: Box<dyn Bsdf>, base: Box<dyn Bsdf>) -> Layer {
        Layer {
            weight: LayerWeight::Constant(weight),
            components: [layer, base],
        }
    }
    /// `df::fresnel_layer(ior, weight, layer, base)`.
    pub fn fresnel(ior: f32, weight: f32, layer: Box<dyn Bsdf>, base: Box<dyn Bsdf>) -> Layer {
        Self::color_fresnel(Rgb::splat(ior), Rgb::splat(weight), layer, base)
    }
    /// `df::color_fresnel_layer(ior, weight, layer, base)`.
    pub fn color_fresnel(
        ior: Rgb,
        weight: Rgb,
        layer: Box<dyn Bsdf>,
        base: Box<dyn Bsdf>,
    ) -> Layer {
        Layer {
            weight: LayerWeight::Fresnel { ior, weight },
            components: [layer, base],
        }
    }
    /// `df::custom_curve_layer(normal_reflectivity, grazing_reflectivity,
    /// exponent, weight, layer, base)`.
    pub fn custom_curve(
        normal_reflectivity: f32,
        grazing_reflectivity: f32,
        exponent: f32,
        weight: f32,
        layer: Box<dyn Bsdf>,
        base: Box<dyn Bsdf>,
    ) -> Layer {
        Self::color_custom_curve(
            Rgb::splat(normal_reflectivity),
            Rgb::splat(grazing_reflectivity),
            exponent,
            Rgb::splat(weight),
            layer,
            base,
        )
    }
    /// `df::color_custom_curve_layer(..)`.
    pub fn color_custom_curve(
        normal_reflectivity: Rgb,
        grazing_reflectivity: Rgb,
        exponent: f32,
        weight: Rgb,
        layer: Box<dyn Bsdf>,
        base: Box<dyn Bsdf>,
    ) -> Layer {
        Layer {
            weight: LayerWeight::Curve {
                normal: normal_reflectivity,
                grazing: grazing_reflectivity,
                exponent,
                weight,
            },
            components: [layer, base],
        }
    }

    /// `df::thin_film(thickness, film_ior, df::color_fresnel_layer(ior,
    /// weight, layer, base))` (21.4 over 21.5.2).
    pub fn film_fresnel(
        thickness: f32,
        film_ior: Rgb,
        ior: Rgb,
        weight: Rgb,
        layer: Box<dyn Bsdf>,
        base: Box<dyn Bsdf>,
    ) -> Layer {
        Layer {
            weight: LayerWeight::FilmFresnel {
                thickness,
                film_ior,
                ior,
                weight,
            },
            components: [layer, base],
        }
    }

    /// `df::color_measured_curve_layer(curve_values, weight, layer, base)`.
    pub fn color_measured_curve(
        curve_values: Vec<Rgb>,
        weight: Rgb,
        layer: Box<dyn Bsdf>,
        base: Box<dyn Bsdf>,
    ) -> Layer {
        Layer {
            weight: LayerWeight::MeasuredCurve {
                values: curve_values.into_iter().map(Rgb::clamp01).collect(),
                weight,
            },
            components: [layer, base],
        }
    }

    /// The top layer's weight `t(wo)`, each channel in [0, 1].
    pub fn top(&self, wo: Vec3) -> Rgb {
        let c = wo.z.abs();
        match &self.weight {
            LayerWeight::Constant(w) => w.clamp01(),
            LayerWeight::Fresnel { ior, weight } => {
                weight.clamp01() * ior.map(|i| dielectric(c, i))
            }
            LayerWeight::FilmFresnel {
                thickness,
                film_ior,
                ior,
                weight,
            } => weight.clamp01() * thin_film_rgb(c, *thickness, *film_ior, *ior, Rgb::BLACK),
            LayerWeight::MeasuredCurve { values, weight } => {
                weight.clamp01() * measured_curve(values, c)
            }
            LayerWeight::Curve {
                normal,
                grazing,
                exponent,
                weight,
            } => weight.clamp01() * schlick_curve(c, *normal, *grazing, *exponent).clamp01(),
        }
    }

    fn weights(&self, wo: Vec3) -> [Rgb; 2] {
        let t = self.top(wo);
        [t, Rgb::WHITE - t]
    }
}

impl Bsdf for Layer {
    fn eval(&self, wo: Vec3, wi: Vec3) -> Rgb {
        mix_eval(&self.weights(wo), &self.components, wo, wi)
    }
    fn pdf(&self, wo: Vec3, wi: Vec3) -> f32 {
        mix_pdf(&self.weights(wo), &self.components, wo, wi)
    }
    fn sample(&self, wo: Vec3, u: [f32; 3]) -> Option<Sample> {
        mix_sample(&self.weights(wo), &self.components, wo, u)
    }
}

#[cfg(test)]
mod tests {
    use super::super::ScatterMode;
    use super::super::check::{self, Reciprocity};
    use super::super::diffuse::{DiffuseReflection, DiffuseTransmission};
    use super::super::microfacet::Microfacet;
    use super::super::specular::Specular;
    use super::*;

    fn ggx(r: f32) -> Microfacet {
        Microfacet::ggx_smith(r, r, Rgb::WHITE, ScatterMode::ScatterReflect, 1.5)
    }
    fn lambert(c: Rgb) -> Box<dyn Bsdf> {
        Box::new(DiffuseReflection::new(c, 0.0))
    }

    #[test]
    fn sec_21_4_tint_battery_and_scaling() {
        let t = Rgb::new(0.8, 0.4, 0.1);
        check::all(&*tint(t, ggx(0.4)), Reciprocity::Symmetric, 700);
        let (a, _) = check::albedo(
            &*tint(t, DiffuseReflection::new(Rgb::WHITE, 0.0)),
            Vec3::new(0.3, 0.0, 0.95).normalize(),
            1000,
            1,
        );
        assert!((a.r - 0.8).abs() < 1e-5 && (a.g - 0.4).abs() < 1e-5 && (a.b - 0.1).abs() < 1e-5);
    }

    #[test]
    fn sec_21_4_fresnel_factor_battery_and_conductor_reflectance() {
        let (n, k) = (Rgb::new(0.18, 0.42, 1.37), Rgb::new(3.42, 2.35, 1.77)); // gold-ish
        check::all(
            &*fresnel_factor(n, k, ggx(0.35)),
            Reciprocity::Symmetric,
            710,
        );
        // On a mirror the albedo is the conductor reflectance of wo.
        let b = fresnel_factor(
            n,
            k,
            Specular::new(Rgb::WHITE, ScatterMode::ScatterReflect, 1.5),
        );
        for c in [1.0f32, 0.5, 0.1] {
            let wo = Vec3::from_spherical(c, 0.7);
            let s = b.sample(wo, [0.5; 3]).unwrap();
            let want = conductor(c, n, k);
            assert!(
                (s.weight - want).max_component().abs() < 1e-5,
                "{:?} vs {want:?}",
                s.weight
            );
        }
    }

    #[test]
    fn sec_21_4_directional_factor_battery_and_curve_ends() {
        let (nt, gt) = (Rgb::new(0.2, 0.5, 0.9), Rgb::new(1.0, 0.9, 0.3));
        check::all(
            &*directional_factor(nt, gt, 5.0, ggx(0.3)),
            Reciprocity::Symmetric,
            720,
        );
        let b = directional_factor(
            nt,
            gt,
            5.0,
            Specular::new(Rgb::WHITE, ScatterMode::ScatterReflect, 1.5),
        );
        let s = b.sample(Vec3::new(0.0, 0.0, 1.0), [0.5; 3]).unwrap();
        assert!((s.weight - nt).max_component().abs() < 1e-6);
        let s = b.sample(Vec3::from_spherical(1e-6, 0.0), [0.5; 3]).unwrap();
        assert!((s.weight - gt).max_component().abs() < 1e-4);
    }

    #[test]
    fn sec_21_4_measured_curve_factor_battery_and_interpolation() {
        let curve = vec![
            Rgb::new(0.9, 0.5, 0.1),
            Rgb::new(0.5, 0.5, 0.5),
            Rgb::new(0.1, 1.0, 0.9),
        ];
        check::all(
            &*measured_curve_factor(curve.clone(), ggx(0.3)),
            Reciprocity::Symmetric,
            725,
        );
        let b = measured_curve_factor(
            curve.clone(),
            Specular::new(Rgb::WHITE, ScatterMode::ScatterReflect, 1.5),
        );
        let at = |theta: f32| {
            b.sample(Vec3::from_spherical(theta.cos(), 0.3), [0.5; 3])
                .unwrap()
                .weight
        };
        assert!((at(0.0) - curve[0]).max_component().abs() < 1e-5);
        assert!(
            (at(std::f32::consts::FRAC_PI_4) - curve[1])
                .max_component()
                .abs()
                < 1e-4
        );
        assert!(
            (at(std::f32::consts::FRAC_PI_2 - 1e-4) - curve[2])
                .max_component()
                .abs()
                < 1e-3
        );
        let mid = at(std::f32::consts::FRAC_PI_8);
        assert!(
            (mid - (curve[0] + curve[1]) * 0.5).max_component().abs() < 1e-4,
            "{mid:?}"
        );
    }

    #[test]
    fn sec_21_5_1_normalized_mix_battery_and_furnace() {
        let m = Mix::normalized(vec![
            (0.5, Box::new(ggx(0.3)) as Box<dyn Bsdf>),
            (0.3, lambert(Rgb::new(0.9, 0.6, 0.2))),
            (
                0.2,
                Box::new(Specular::new(Rgb::WHITE, ScatterMode::ScatterReflect, 1.5)),
            ),
        ]);
        check::all(&m, Reciprocity::Symmetric, 730);
        // Weights 0.8 + 0.8 are normalized: two white diffuse lobes → 1.
        let m = Mix::normalized(vec![
            (0.8, lambert(Rgb::WHITE)),
            (0.8, Box::new(DiffuseTransmission::new(Rgb::WHITE))),
        ]);
        assert!((m.weights[0].r - 0.5).abs() < 1e-6);
        let (a, se) = check::albedo(&m, Vec3::from_spherical(0.7, 0.0), 20_000, 3);
        assert!((a.r - 1.0).abs() < 1e-4 + 4.0 * se, "{a:?}");
    }

    #[test]
    fn sec_21_5_1_clamped_mix_clamps_in_order() {
        let m = Mix::clamped(vec![
            (0.7, lambert(Rgb::new(1.0, 0.0, 0.0))),
            (0.7, lambert(Rgb::new(0.0, 1.0, 0.0))),
            (0.5, lambert(Rgb::new(0.0, 0.0, 1.0))),
        ]);
        assert_eq!(m.weights.len(), 3);
        assert!(
            (m.weights[0].r - 0.7).abs() < 1e-6
                && (m.weights[1].r - 0.3).abs() < 1e-6
                && m.weights[2].r == 0.0
        );
        let (a, _) = check::albedo(&m, Vec3::from_spherical(0.6, 0.0), 20_000, 4);
        assert!(
            (a.r - 0.7).abs() < 1e-4 && (a.g - 0.3).abs() < 1e-4 && a.b == 0.0,
            "{a:?}"
        );
        check::all(&m, Reciprocity::Symmetric, 740);
    }

    #[test]
    fn sec_21_5_2_weighted_layer_battery_and_furnace() {
        let l = Layer::weighted(0.4, Box::new(ggx(0.2)), lambert(Rgb::new(0.5, 0.7, 0.9)));
        check::all(&l, Reciprocity::Symmetric, 750);
        let l = Layer::weighted(0.3, lambert(Rgb::WHITE), lambert(Rgb::WHITE));
        let (a, _) = check::albedo(&l, Vec3::from_spherical(0.4, 0.0), 5_000, 5);
        assert!((a.r - 1.0).abs() < 1e-5);
    }

    #[test]
    fn sec_21_5_2_custom_curve_layer_battery_and_curve() {
        let l = Layer::custom_curve(
            0.1,
            0.9,
            5.0,
            0.8,
            Box::new(ggx(0.3)),
            lambert(Rgb::new(0.3, 0.6, 0.9)),
        );
        check::all(&l, Reciprocity::None, 770);
        // Top weight = weight · curve(cos θo): 0.08 at the normal, → 0.72 at grazing.
        assert!((l.top(Vec3::new(0.0, 0.0, 1.0)).r - 0.08).abs() < 1e-6);
        assert!((l.top(Vec3::from_spherical(1e-6, 0.0)).r - 0.72).abs() < 1e-4);
    }

    #[test]
    fn sec_21_4_thin_film_over_a_fresnel_layer_battery_and_colour() {
        let l = Layer::film_fresnel(
            400.0,
            Rgb::splat(1.33),
            Rgb::splat(1.5),
            Rgb::WHITE,
            Box::new(ggx(0.25)),
            lambert(Rgb::splat(0.5)),
        );
        check::all(&l, Reciprocity::None, 780);
        // Interference colours the coat: its weight differs per channel,
        // where the bare Fresnel layer's is grey.
        let t = l.top(Vec3::new(0.0, 0.0, 1.0));
        assert!(t.max_component() - t.min_component() > 0.01, "{t:?}");
        // With no thickness it is the bare layer.
        let bare = Layer::film_fresnel(
            0.0,
            Rgb::splat(1.33),
            Rgb::splat(1.5),
            Rgb::WHITE,
            Box::new(ggx(0.25)),
            lambert(Rgb::splat(0.5)),
        );
        let plain = Layer::fresnel(1.5, 1.0, Box::new(ggx(0.25)), lambert(Rgb::splat(0.5)));
        for c in [0.1f32, 0.5, 1.0] {
            let w = Vec3::from_spherical(c, 0.3);
            assert!((bare.top(w).g - plain.top(w).g).abs() < 1e-5);
        }
        check::all(
            &*thin_film_fresnel_factor(
                300.0,
                Rgb::splat(1.8),
                Rgb::new(0.2, 0.9, 1.1),
                Rgb::new(3.9, 2.4, 1.9),
                ggx(0.3),
            ),
            Reciprocity::Symmetric,
            785,
        );
    }

    #[test]
    fn sec_21_5_2_measured_curve_layer_battery_and_curve() {
        let curve = vec![Rgb::new(0.05, 0.1, 0.2), Rgb::splat(0.3), Rgb::WHITE];
        let l = Layer::color_measured_curve(
            curve,
            Rgb::splat(0.9),
            Box::new(ggx(0.3)),
            lambert(Rgb::new(0.3, 0.6, 0.9)),
        );
        check::all(&l, Reciprocity::None, 790);
        assert!((l.top(Vec3::new(0.0, 0.0, 1.0)).b - 0.18).abs() < 1e-6);
        // Half way to grazing: the middle value.
        let w = Vec3::from_spherical(std::f32::consts::FRAC_PI_4.cos(), 0.0);
        assert!((l.top(w).r - 0.27).abs() < 1e-4);
    }

    #[test]
    fn sec_21_5_2_fresnel_layer_battery_and_furnace() {
        // Glossy coat over diffuse (a plastic).
        let l = Layer::fresnel(
            1.5,
            1.0,
            Box::new(ggx(0.25)),
            lambert(Rgb::new(0.8, 0.2, 0.1)),
        );
        check::all(&l, Reciprocity::None, 760);
        // White furnace: white mirror over white diffuse reflects everything,
        // the mirror with probability F(θo).
        let l = Layer::fresnel(
            1.5,
            1.0,
            Box::new(Specular::new(Rgb::WHITE, ScatterMode::ScatterReflect, 1.5)),
            lambert(Rgb::WHITE),
        );
        for c in [1.0f32, 0.5, 0.05] {
            let wo = Vec3::from_spherical(c, 0.0);
            let (a, _) = check::albedo(&l, wo, 20_000, 6);
            assert!((a.r - 1.0).abs() < 1e-4, "{a:?}");
            let mut rng = super::super::Pcg32::new(1, 1);
            let n = 20_000;
            let delta = (0..n)
                .filter(|_| l.sample(wo, rng.next3()).unwrap().is_delta)
                .count();
            let f = dielectric(c, 1.5);
            let se = (f * (1.0 - f) / n as f32).sqrt();
            assert!((delta as f32 / n as f32 - f).abs() < 4.0 * se + 1e-3);
        }
    }

    #[test]
    fn sec_21_5_1_color_normalized_mix_divides_by_the_maximum_sum() {
        let m = Mix::color_normalized(vec![
            (Rgb::new(1.0, 0.2, 0.5), lambert(Rgb::WHITE)),
            (
                Rgb::new(0.6, 0.2, 0.9),
                Box::new(DiffuseTransmission::new(Rgb::WHITE)),
            ),
        ]);
        // Reflection and transmission do not overlap, so the per-channel
        // weights are noisy (probabilities follow the channel means).
        let (a, _) = check::albedo(&m, Vec3::from_spherical(0.5, 1.0), 20_000, 7);
        let want = Rgb::new(1.0, 0.25, 0.875);
        assert!(
            (a - want).max_component().abs() < 0.01 && (a - want).min_component().abs() < 0.01,
            "{a:?}"
        );
        let m = Mix::color_normalized(vec![
            (Rgb::new(1.0, 0.2, 0.5), lambert(Rgb::WHITE)),
            (Rgb::new(0.6, 0.2, 0.9), lambert(Rgb::WHITE)),
        ]);
        let (a, _) = check::albedo(&m, Vec3::from_spherical(0.5, 1.0), 2_000, 7);
        assert!(
            (a - want).max_component().abs() < 1e-4 && (a - want).min_component().abs() < 1e-4,
            "{a:?}"
        );
        let m = Mix::color_normalized(vec![
            (Rgb::new(0.9, 0.1, 0.4), Box::new(ggx(0.3)) as Box<dyn Bsdf>),
            (Rgb::new(0.1, 0.8, 0.3), lambert(Rgb::WHITE)),
            (
                Rgb::new(0.0, 0.1, 0.3),
                Box::new(Specular::new(
                    Rgb::WHITE,
                    ScatterMode::ScatterReflectTransmit,
                    1.5,
                )),
            ),
        ]);
        check::all(&m, Reciprocity::Symmetric, 780);
    }

    #[test]
    fn sec_21_5_1_color_clamped_mix_clamps_per_channel() {
        let m = Mix::color_clamped(vec![
            (Rgb::new(0.7, 0.2, 1.0), lambert(Rgb::WHITE)),
            (Rgb::new(0.7, 0.5, 0.5), lambert(Rgb::WHITE)),
        ]);
        let w = m.weights[1];
        assert!(
            (w.r - 0.3).abs() < 1e-6 && (w.g - 0.5).abs() < 1e-6 && w.b == 0.0,
            "{w:?}"
        );
        let (a, _) = check::albedo(&m, Vec3::from_spherical(0.5, 1.0), 20_000, 8);
        let want = Rgb::new(1.0, 0.7, 1.0);
        assert!(
            (a - want).max_component().abs() < 1e-4 && (a - want).min_component().abs() < 1e-4,
            "{a:?}"
        );
    }

    #[test]
    fn sec_21_5_2_color_layers_battery_and_furnace() {
        let ior = Rgb::new(1.3, 1.5, 2.0);
        let l = Layer::color_fresnel(
            ior,
            Rgb::new(1.0, 0.8, 0.5),
            Box::new(ggx(0.3)),
            lambert(Rgb::new(0.8, 0.5, 0.2)),
        );
        check::all(&l, Reciprocity::None, 790);
        let l = Layer::color_weighted(
            Rgb::new(0.2, 0.5, 0.9),
            Box::new(ggx(0.2)),
            lambert(Rgb::WHITE),
        );
        check::all(&l, Reciprocity::Symmetric, 791);
        // White furnace per channel: the mirror takes F(θo, ior) per channel.
        let l = Layer::color_fresnel(
            ior,
            Rgb::WHITE,
            Box::new(Specular::new(Rgb::WHITE, ScatterMode::ScatterReflect, 1.5)),
            lambert(Rgb::WHITE),
        );
        let wo = Vec3::from_spherical(0.3, 0.0);
        let (a, _) = check::albedo(&l, wo, 20_000, 9);
        assert!(
            (a - Rgb::WHITE).max_component().abs() < 1e-4
                && (a - Rgb::WHITE).min_component().abs() < 1e-4,
            "{a:?}"
        );
        let t = l.top(wo);
        assert!((t.b - dielectric(0.3, 2.0)).abs() < 1e-6 && t.b > t.g && t.g > t.r);
    }
}
