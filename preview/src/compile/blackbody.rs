//! `math::blackbody` (20.2): "the color for a blackbody radiator at the
//! given temperature in Kelvin". As NVIDIA's compiler computes it, the
//! colour is the radiator's chromaticity at a luminance of 1: Planck's
//! spectrum weighed with the CIE 1931 2° colour-matching functions,
//! scaled to Y = 1, converted to linear sRGB and clamped at 0, with the
//! temperature raised to at least 500 K. The same table and steps run
//! when the material compiles (a known temperature) and in the shader (one
//! that follows a parameter or the state), from one definition here.

/// The lowest temperature: NVIDIA's compiler raises colder ones to it.
const MIN_KELVIN: f64 = 500.0;
/// Above this the colour no longer changes (the spectrum is Rayleigh-Jeans'
/// λ⁻⁴ over the visible range), and `f32` would lose `1 - e⁻ˣ`.
const MAX_KELVIN: f64 = 1.0e6;
/// Planck's second radiation constant, hc/k, in µm·K.
const SECOND_RADIATION_CONSTANT: f64 = 14387.77;
const FIRST_NM: f64 = 360.0;
const STEP_NM: f64 = 10.0;

/// CIE 1931 2° standard observer x̄, ȳ, z̄ (CIE 015), every 10 nm from
/// 360 nm to 830 nm.
const CIE_1931: [[f64; 3]; 48] = [
    [1.299000e-04, 3.917000e-06, 6.061000e-04], // 360 nm
    [4.149000e-04, 1.239000e-05, 1.946000e-03], // 370 nm
    [1.368000e-03, 3.900000e-05, 6.450001e-03], // 380 nm
    [4.243000e-03, 1.200000e-04, 2.005001e-02], // 390 nm
    [1.431000e-02, 3.960000e-04, 6.785001e-02], // 400 nm
    [4.351000e-02, 1.210000e-03, 2.074000e-01], // 410 nm
    [1.343800e-01, 4.000000e-03, 6.456000e-01], // 420 nm
    [2.839000e-01, 1.160000e-02, 1.385600e+00], // 430 nm
    [3.482800e-01, 2.300000e-02, 1.747060e+00], // 440 nm
    [3.362000e-01, 3.800000e-02, 1.772110e+00], // 450 nm
    [2.908000e-01, 6.000000e-02, 1.669200e+00], // 460 nm
    [1.953600e-01, 9.098000e-02, 1.287640e+00], // 470 nm
    [9.564000e-02, 1.390200e-01, 8.129501e-01], // 480 nm
    [3.201000e-02, 2.080200e-01, 4.651800e-01], // 490 nm
    [4.900000e-03, 3.230000e-01, 2.720000e-01], // 500 nm
    [9.300000e-03, 5.030000e-01, 1.582000e-01], // 510 nm
    [6.327000e-02, 7.100000e-01, 7.824999e-02], // 520 nm
    [1.655000e-01, 8.620000e-01, 4.216000e-02], // 530 nm
    [2.904000e-01, 9.540000e-01, 2.030000e-02], // 540 nm
    [4.334499e-01, 9.949501e-01, 8.749999e-03], // 550 nm
    [5.945000e-01, 9.950000e-01, 3.900000e-03], // 560 nm
    [7.621000e-01, 9.520000e-01, 2.100000e-03], // 570 nm
    [9.163000e-01, 8.700000e-01, 1.650001e-03], // 580 nm
    [1.026300e+00, 7.570000e-01, 1.100000e-03], // 590 nm
    [1.062200e+00, 6.310000e-01, 8.000000e-04], // 600 nm
    [1.002600e+00, 5.030000e-01, 3.400000e-04], // 610 nm
    [8.544499e-01, 3.810000e-01, 1.900000e-04], // 620 nm
    [6.424000e-01, 2.650000e-01, 4.999999e-05], // 630 nm
    [4.479000e-01, 1.750000e-01, 2.000000e-05], // 640 nm
    [2.835000e-01, 1.070000e-01, 0.000000e+00], // 650 nm
    [1.649000e-01, 6.100000e-02, 0.000000e+00], // 660 nm
    [8.740000e-02, 3.200000e-02, 0.000000e+00], // 670 nm
    [4.677000e-02, 1.700000e-02, 0.000000e+00], // 680 nm
    [2.270000e-02, 8.210000e-03, 0.000000e+00], // 690 nm
    [1.135916e-02, 4.102000e-03, 0.000000e+00], // 700 nm
    [5.790346e-03, 2.091000e-03, 0.000000e+00], // 710 nm
    [2.899327e-03, 1.047000e-03, 0.000000e+00], // 720 nm
    [1.439971e-03, 5.200000e-04, 0.000000e+00], // 730 nm
    [6.900786e-04, 2.492000e-04, 0.000000e+00], // 740 nm
    [3.323011e-04, 1.200000e-04, 0.000000e+00], // 750 nm
    [1.661505e-04, 6.000000e-05, 0.000000e+00], // 760 nm
    [8.307527e-05, 3.000000e-05, 0.000000e+00], // 770 nm
    [4.150994e-05, 1.499000e-05, 0.000000e+00], // 780 nm
    [2.067383e-05, 7.465700e-06, 0.000000e+00], // 790 nm
    [1.025398e-05, 3.702900e-06, 0.000000e+00], // 800 nm
    [5.085868e-06, 1.836600e-06, 0.000000e+00], // 810 nm
    [2.522525e-06, 9.109300e-07, 0.000000e+00], // 820 nm
    [1.251141e-06, 4.518100e-07, 0.000000e+00], // 830 nm
];

/// CIE XYZ to linear sRGB (IEC 61966-2-1), rows.
const XYZ_TO_SRGB: [[f64; 3]; 3] = [
    [3.2406, -1.5372, -0.4986],
    [-0.9689, 1.8758, 0.0415],
    [0.0557, -0.2040, 1.0570],
];

/// The name of the WGSL function [`wgsl`] declares.
pub const WGSL_NAME: &str = "mdl_math_blackbody";

/// `math::blackbody(kelvin)` when the material compiles.
pub fn blackbody(kelvin: f64) -> [f64; 3] {
    let kelvin = if kelvin.is_nan() {
        MIN_KELVIN
    } else {
        kelvin.clamp(MIN_KELVIN, MAX_KELVIN)
    };
    let mut xyz = [0.0f64; 3];
    for (index, matching) in CIE_1931.iter().enumerate() {
        let micrometres = (FIRST_NM + STEP_NM * index as f64) * 1e-3;
        let e = (-SECOND_RADIATION_CONSTANT / (micrometres * kelvin)).exp();
        let planck = e / (1.0 - e) / micrometres.powi(5);
        for (sum, weight) in xyz.iter_mut().zip(matching) {
            *sum += planck * weight;
        }
    }
    let xyz = xyz.map(|component| component / xyz[1]);
    XYZ_TO_SRGB.map(|row| (row[0] * xyz[0] + row[1] * xyz[1] + row[2] * xyz[2]).max(0.0))
}

/// The WGSL of `mdl_math_blackbody(kelvin: f32) -> vec3<f32>`, the same
/// computation in `f32`.
pub fn wgsl() -> String {
    let row = |values: &[f64; 3]| {
        format!(
            "vec3<f32>({:?}, {:?}, {:?})",
            values[0] as f32, values[1] as f32, values[2] as f32
        )
    };
    let table: Vec<String> = CIE_1931.iter().map(row).collect();
    // WGSL's matrix constructor takes columns.
    let column = |c: usize| row(&[XYZ_TO_SRGB[0][c], XYZ_TO_SRGB[1][c], XYZ_TO_SRGB[2][c]]);
    format!(
        "const MDL_CIE_1931: array<vec3<f32>, {count}> = array<vec3<f32>, {count}>(\n    {table}\n);
fn {WGSL_NAME}(kelvin: f32) -> vec3<f32> {{
    var t = clamp(kelvin, {min:?}, {max:?});
    if kelvin != kelvin {{
        t = {min:?};
    }}
    var xyz = vec3<f32>(0.0);
    for (var i = 0u; i < {count}u; i++) {{
        let micrometres = ({first:?} + {step:?} * f32(i)) * 0.001;
        let e = exp(-{c2:?} / (micrometres * t));
        let squared = micrometres * micrometres;
        let planck = e / (1.0 - e) / (squared * squared * micrometres);
        xyz += planck * MDL_CIE_1931[i];
    }}
    let to_srgb = mat3x3<f32>({c0}, {c1}, {c2m});
    return max(to_srgb * (xyz / xyz.y), vec3<f32>(0.0));
}}",
        count = CIE_1931.len(),
        table = table.join(",\n    "),
        min = MIN_KELVIN as f32,
        max = MAX_KELVIN as f32,
        first = FIRST_NM as f32,
        step = STEP_NM as f32,
        c2 = SECOND_RADIATION_CONSTANT as f32,
        c0 = column(0),
        c1 = column(1),
        c2m = column(2),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The colours of NVIDIA's `mdl_blackbody` (its rational fit of the
    /// Planckian locus, evaluated at these temperatures), within
    /// 1%: a warm glow at 1,600 K, near white at 6,500 K (D65 lies just
    /// off the Planckian locus), blue at 10,000 K.
    #[test]
    fn blackbody_colours_are_those_of_the_reference() {
        let cases = [
            (1600.0, [3.0793, 0.4879, 0.0]),
            (3000.0, [1.7656, 0.8461, 0.2706]),
            (6500.0, [1.0476, 0.9823, 1.0355]),
            (10000.0, [0.8697, 0.9953, 1.4303]),
        ];
        for (kelvin, expected) in cases {
            let colour = blackbody(kelvin);
            for (got, want) in colour.iter().zip(expected) {
                assert!(
                    (got - want).abs() <= 0.01 * want.max(0.1),
                    "{kelvin} K: {colour:?}, expected {expected:?}"
                );
            }
        }
        // Colder than 500 K is 500 K; not a number is too.
        assert_eq!(blackbody(100.0), blackbody(500.0));
        assert_eq!(blackbody(f64::NAN), blackbody(500.0));
        assert!(blackbody(f64::INFINITY).iter().all(|c| c.is_finite()));
    }
}
