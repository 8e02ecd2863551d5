//! The integrator's WGSL for a material: the distribution functions, the
//! material's generated code and the path tracer, validated with naga (the
//! validator wgpu itself uses) before any pipeline is made from it.

use wgpu::naga;

use crate::codegen::material_wgsl;
use crate::material::Material;

const DISTRIBUTION_FUNCTIONS: &str = include_str!("shaders/df.wgsl");
const MEASURED: &str = include_str!("shaders/measured.wgsl");
const INTEGRATOR: &str = include_str!("shaders/integrator.wgsl");

/// The whole compute shader for `material`.
pub fn integrator_source(material: &Material) -> Result<String, String> {
    Ok(format!(
        "{DISTRIBUTION_FUNCTIONS}\n{MEASURED}\n{}\n{INTEGRATOR}",
        material_wgsl(material)?
    ))
}

/// Parses and validates WGSL; an error names the line and column and
/// quotes the source, as naga reports it.
pub fn validate(source: &str) -> Result<naga::Module, String> {
    let module = naga::front::wgsl::parse_str(source)
        .map_err(|error| format!("WGSL does not parse: {}", error.emit_to_string(source)))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .map_err(|error| format!("WGSL does not validate: {}", error.emit_to_string(source)))?;
    Ok(module)
}

/// The validated integrator for `material`.
pub fn integrator(material: &Material) -> Result<String, String> {
    let source = integrator_source(material)?;
    validate(&source)?;
    Ok(source)
}

/// The validated integrator for `material` as naga IR, without the
/// distribution functions the material does not use: the driver compiles
/// only what the entry point reaches (on lavapipe most of a structural
/// change's time is that compile).
pub fn integrator_module(material: &Material) -> Result<naga::Module, String> {
    let source = integrator_source(material)?;
    let mut module = validate(&source)?;
    // Compaction keeps a valid module valid; wgpu validates it again when
    // it makes the shader module.
    naga::compact::compact(&mut module, naga::compact::KeepUnused::No);
    Ok(module)
}
