//! The materials of the comparison scenes with Mitsuba 3, each the preview's
//! JSON form of the material that scripts/mitsuba_reference.py names: used
//! by preview/tests/mitsuba.rs and preview/examples/convergence.rs.

// Each includer uses a part.
#![allow(dead_code)]

pub const DIFFUSE: &str = r#"{"surface": {"scattering":
    {"kind": "diffuse_reflection", "tint": [0.8, 0.4, 0.2]}}}"#;
pub const GGX: &str = r#"{"surface": {"scattering":
    {"kind": "microfacet_ggx_smith", "tint": [0.95, 0.64, 0.54], "roughness_u": 0.3}}}"#;
pub const GLASS: &str = r#"{"ior": 1.5, "surface": {"scattering":
    {"kind": "specular", "tint": 1.0, "mode": "scatter_reflect_transmit"}}}"#;
pub const ROUGH_GLASS: &str = r#"{"ior": 1.5, "surface": {"scattering":
    {"kind": "microfacet_ggx_smith", "tint": 1.0, "roughness_u": 0.2,
     "mode": "scatter_reflect_transmit"}}}"#;

/// A scattering medium inside the glass (13.1 `material_volume`, 21.3
/// `anisotropic_vdf`): coloured coefficients, forward scattering.
pub const MEDIUM: &str = r#"{"ior": 1.5, "surface": {"scattering":
    {"kind": "specular", "tint": 1.0, "mode": "scatter_reflect_transmit"}},
    "volume": {"absorption_coefficient": [0.05, 0.1, 0.2],
               "scattering_coefficient": [0.4, 0.8, 1.6],
               "scattering": {"directional_bias": 0.4}}}"#;

/// Each scene: its name, the preview's material, Mitsuba's material and
/// whether the ground is in it (as the tests compare them).
pub const SCENES: [(&str, &str, &str, bool); 5] = [
    ("diffuse", DIFFUSE, "diffuse", true),
    ("ggx", GGX, "ggx", true),
    ("glass", GLASS, "glass", true),
    ("rough glass", ROUGH_GLASS, "rough-glass", true),
    ("medium", MEDIUM, "medium", false),
];
