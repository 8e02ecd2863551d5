//! Every exported material of NVIDIA's corpora (`../shared/corpus`, when
//! present) compiles to the material model and validates; what the
//! compiler cannot follow yet is a warning, not a failure. Control flow
//! that depends on the shading state or a parameter always compiles, as
//! generated WGSL functions: no warning says it falls back.

use std::path::Path;

use mdl_loader::LoadOptions;
use mdl_preview::compile::{compile, exported_materials};

#[test]
fn every_exported_material_of_the_corpora_compiles() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/corpus");
    if !corpus.is_dir() {
        assert!(
            std::env::var_os("MDL_REQUIRE_CORPUS").is_none(),
            "MDL_REQUIRE_CORPUS is set but {} is missing",
            corpus.display()
        );
        return;
    }
    let mut failures = Vec::new();
    let mut compiled = 0;
    for version in ["mdl-sdk-2019", "mdl-sdk-2025"] {
        let root = corpus.join(version);
        let workspace = mdl_loader::load(&LoadOptions {
            include: vec![root.clone()],
            paths: vec![root.clone()],
        })
        .expect("the corpus loads");
        for path in &workspace.reported {
            let file = workspace.files[path].id;
            let module = workspace
                .host
                .program()
                .module_name(file)
                .unwrap_or_default();
            for name in exported_materials(&workspace.host, file) {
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
