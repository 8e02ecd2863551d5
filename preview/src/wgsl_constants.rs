//! The numbers both sides of the Rust/WGSL border read, defined once: the
//! codes of scatter modes (21.1), of microfacet distributions and their
//! shadowing, the words of a resource header in `measured_data`, the
//! kinds of a texture header, and the integrator's environment, ground
//! and view codes. [`prelude`] declares them as WGSL
//! constants, and every shader the preview builds starts with it, so the
//! shaders name them (`SCATTER_TRANSMIT`) where they would otherwise
//! repeat a bare number.

use std::fmt::Write;

use crate::material::ScatterMode;
use crate::reference::microfacet::{Distribution, Shadowing};

/// Words per resource header in `measured_data` (`resources.rs`).
pub const RESOURCE_HEADER_WORDS: u32 = 8;

/// A texture header's kind word: a single image or a uv-tileset; 0 is an
/// invalid texture.
pub const TEXTURE_SINGLE: u32 = 1;
pub const TEXTURE_TILESET: u32 = 2;

/// The integrator's frame uniforms (`render.rs`, `integrator.wgsl`): the
/// environment, the ground and the view shown.
pub const ENVIRONMENT_UNIFORM: u32 = 0;
pub const ENVIRONMENT_MAP: u32 = 1;
pub const GROUND_NONE: u32 = 0;
pub const GROUND_PLAIN: u32 = 1;
pub const GROUND_CHECKER: u32 = 2;
pub const VIEW_BEAUTY: u32 = 0;
pub const VIEW_ALBEDO: u32 = 1;
pub const VIEW_NORMAL: u32 = 2;

/// A scatter mode's code in the shaders.
pub fn scatter_code(mode: ScatterMode) -> u32 {
    match mode {
        ScatterMode::ScatterReflect => 0,
        ScatterMode::ScatterTransmit => 1,
        ScatterMode::ScatterReflectTransmit => 2,
    }
}

/// A scatter mode's constant's name in the shaders.
pub fn scatter_name(mode: ScatterMode) -> &'static str {
    match mode {
        ScatterMode::ScatterReflect => "SCATTER_REFLECT",
        ScatterMode::ScatterTransmit => "SCATTER_TRANSMIT",
        ScatterMode::ScatterReflectTransmit => "SCATTER_REFLECT_TRANSMIT",
    }
}

/// The codes of the CPU reference's microfacet distributions in
/// `df.wgsl`'s `Facets`.
impl Distribution {
    pub fn code(self) -> u32 {
        match self {
            Distribution::Ggx => 0,
            Distribution::Beckmann => 1,
            Distribution::Phong => 2,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Distribution::Ggx => "DISTRIBUTION_GGX",
            Distribution::Beckmann => "DISTRIBUTION_BECKMANN",
            Distribution::Phong => "DISTRIBUTION_PHONG",
        }
    }
}

/// The codes of the CPU reference's masking-shadowing terms in
/// `df.wgsl`'s `Facets`.
impl Shadowing {
    pub fn code(self) -> u32 {
        match self {
            Shadowing::Smith => 0,
            Shadowing::VCavities => 1,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Shadowing::Smith => "SHADOWING_SMITH",
            Shadowing::VCavities => "SHADOWING_VCAVITIES",
        }
    }
}

/// The WGSL declarations of every constant above.
pub fn prelude() -> String {
    let mut out = String::from("// The preview's shared constants (wgsl_constants.rs).\n");
    let mut constant = |name: &str, value: u32| {
        writeln!(out, "const {name}: u32 = {value}u;").expect("a String takes writes");
    };
    for mode in [
        ScatterMode::ScatterReflect,
        ScatterMode::ScatterTransmit,
        ScatterMode::ScatterReflectTransmit,
    ] {
        constant(scatter_name(mode), scatter_code(mode));
    }
    for distribution in [
        Distribution::Ggx,
        Distribution::Beckmann,
        Distribution::Phong,
    ] {
        constant(distribution.name(), distribution.code());
    }
    for shadowing in [Shadowing::Smith, Shadowing::VCavities] {
        constant(shadowing.name(), shadowing.code());
    }
    constant("RESOURCE_HEADER_WORDS", RESOURCE_HEADER_WORDS);
    constant("ENVIRONMENT_UNIFORM", ENVIRONMENT_UNIFORM);
    constant("ENVIRONMENT_MAP", ENVIRONMENT_MAP);
    constant("GROUND_NONE", GROUND_NONE);
    constant("GROUND_PLAIN", GROUND_PLAIN);
    constant("GROUND_CHECKER", GROUND_CHECKER);
    constant("VIEW_BEAUTY", VIEW_BEAUTY);
    constant("VIEW_ALBEDO", VIEW_ALBEDO);
    constant("VIEW_NORMAL", VIEW_NORMAL);
    constant("TEXTURE_SINGLE", TEXTURE_SINGLE);
    constant("TEXTURE_TILESET", TEXTURE_TILESET);
    out
}
