//! `shaders/measured.wgsl` parses and validates with naga (no GPU needed)
//! after df.wgsl and the storage buffer its including shader declares, and
//! every function the integrator calls has the signature it expects.

use mdl_preview::shader::validate;

const DF: &str = include_str!("../src/shaders/df.wgsl");
const MEASURED: &str = include_str!("../src/shaders/measured.wgsl");

/// The shader files after the prelude of shared constants, as every
/// shader of the preview has them.
fn source(extra: &str) -> String {
    format!(
        "{}\n{DF}\n@group(0) @binding(3) var<storage, read> measured_data: array<f32>;\n{MEASURED}\n{extra}",
        mdl_preview::wgsl_constants::prelude()
    )
}

#[test]
fn measured_wgsl_validates_with_its_callers_signatures() {
    // A caller of each entry point with the types the integrator passes.
    let caller = "
fn call_all(t: MeasuredTable, wo: vec3<f32>, wi: vec3<f32>, u: vec3<f32>) -> vec4<f32> {
    let f: vec3<f32> = measured_bsdf_eval(t, wo, wi);
    let p: f32 = measured_bsdf_pdf(t, wo, wi);
    let s: LobeSample = measured_bsdf_sample(t, wo, u);
    let l: f32 = light_profile_eval(7u, 19u, 36u, wi);
    return vec4<f32>(f + s.weight, p + l + s.pdf);
}
@compute @workgroup_size(1)
fn main() {
    let t = MeasuredTable(2u, 1.5, 0u, 45u, 90u, 100u, 3u, 4u);
    _ = call_all(t, vec3<f32>(0.0, 0.0, 1.0), vec3<f32>(0.0, 0.6, 0.8), vec3<f32>(0.5));
}";
    if let Err(e) = validate(&source(caller)) {
        panic!("{e}");
    }
}

#[test]
fn measured_wgsl_does_not_declare_its_buffer() {
    // The including shader chooses the binding: without the declaration
    // the file does not validate, and it declares no binding of its own.
    let alone = format!("{DF}\n{MEASURED}");
    assert!(validate(&alone).is_err());
    assert!(!MEASURED.contains("@binding"));
    // A wrong signature is caught: the test can fail.
    let wrong = "fn bad(t: MeasuredTable) -> f32 { return measured_bsdf_pdf(t, vec3<f32>(0.0)); }";
    assert!(validate(&source(wrong)).is_err());
}
