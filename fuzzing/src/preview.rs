//! The preview's two ways in: a material written in JSON (the material
//! model) and a module written in MDL (the compiler). A material that
//! compiles gives WGSL that naga validates: a compiled material the
//! renderer cannot build is the compiler's bug, however odd its input.

use mdl_preview::compile::{compile, exported_materials};
use mdl_preview::material::Material;

use crate::input::text;
use crate::workspace::with_module;

/// The target `material_json`: the material reader, then what the
/// renderer asks of a material it read.
pub fn material_json(data: &[u8]) {
    let Ok(material) = Material::from_json(&text(data)) else {
        return;
    };
    if material.check_parameters().is_err() {
        return;
    }
    let _ = material.parameter_buffer();
    let _ = material.resources();
    let _ = material.back_surface();
    let _ = mdl_preview::shader::integrator_module(&material);
}

/// The target `compiler`: every exported material of the module compiled;
/// each that compiles validates as WGSL.
pub fn compiler(data: &[u8]) {
    with_module("compiler", text(data), |module| {
        let host = &module.workspace.host;
        for name in exported_materials(host, module.file) {
            let Ok(compiled) = compile(host, module.file, Some(&name)) else {
                continue;
            };
            if let Err(error) = mdl_preview::shader::integrator_module(&compiled.material) {
                panic!("the material `{name}` compiled to WGSL that does not validate:\n{error}");
            }
        }
    });
}
