//! Every exported material of NVIDIA's corpora (`../shared/corpus`, when
//! present) compiles to the material model and validates; what the
//! compiler cannot follow yet is a warning, not a failure. Control flow
//! that depends on the shading state or a parameter always compiles, as
//! generated WGSL functions: no warning says it falls back.

mod common;

use mdl_preview::compile::compile;

#[test]
fn every_exported_material_of_the_corpora_compiles() {
    let Some(corpus) = common::corpus() else {
        return;
    };
    let mut failures = Vec::new();
    let mut compiled = 0;
    for version in common::VERSIONS {
        let workspace = common::load_root(&corpus.join(version));
        for (file, module, materials) in common::modules(&workspace) {
            for name in materials {
                let qualified = format!("{module}::{name}");
                match compile(&workspace.host, file, Some(&name)) {
                    Ok(result) => {
                        compiled += 1;
                        for warning in &result.warnings {
                            if warning.message.contains("only inside a function") {
                                failures
                                    .push(format!("{version} {qualified}: {}", warning.message));
                            }
                        }
                    }
                    Err(errors) => {
                        failures.push(format!("{version} {qualified}: {:?}", errors[0].message))
                    }
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} materials do not compile:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(compiled > 100, "only {compiled} materials compiled");
}
