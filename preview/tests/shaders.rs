//! Every built-in material's integrator parses and validates with naga
//! (no GPU needed); materials from JSON; errors are errors, not panics.

use mdl_preview::builtins::{NAMES, builtin};
use mdl_preview::material::Material;
use mdl_preview::shader::{integrator, validate};

#[test]
fn every_builtin_material_gives_a_valid_integrator() {
    for name in NAMES {
        let material = builtin(name).unwrap();
        if let Err(error) = integrator(&material) {
            panic!("{name}: {error}");
        }
    }
}

#[test]
fn materials_read_from_json_as_they_are_written() {
    for name in NAMES {
        let material = builtin(name).unwrap();
        let json = serde_json::to_string_pretty(&material).unwrap();
        assert_eq!(Material::from_json(&json).unwrap(), material, "{name}");
    }
    // The JSON form a user writes by hand: section 21.1.1's diffuse BSDF
    // with a parameter for its tint.
    let material = Material::from_json(
        r#"{"surface": {"scattering": {"kind": "diffuse_reflection", "tint": {"parameter": "base"}}},
            "parameters": [{"name": "base", "value": [0.5, 0.4, 0.3]}]}"#,
    )
    .unwrap();
    assert!(integrator(&material).is_ok());
    assert_eq!(material.parameter_buffer(), vec![[0.5, 0.4, 0.3, 0.0]]);
}

#[test]
fn mistakes_are_reported_with_their_place() {
    let unknown = Material::from_json(
        r#"{"surface": {"scattering": {"kind": "diffuse_reflection", "tint": {"parameter": "missing"}}}}"#,
    );
    assert!(unknown.unwrap_err().contains("missing"));
    let not_json = Material::from_json("{\"surface\": ").unwrap_err();
    assert!(not_json.contains("line 1"), "{not_json}");
    let broken = validate("fn f() -> f32 {\n    return vec2<f32>(1.0);\n}\n").unwrap_err();
    assert!(
        broken.contains("does not validate") || broken.contains("does not parse"),
        "{broken}"
    );
    assert!(broken.contains("wgsl:"), "{broken}");
    let unparsable = validate("fn f( {").unwrap_err();
    assert!(unparsable.contains("does not parse"), "{unparsable}");
}
