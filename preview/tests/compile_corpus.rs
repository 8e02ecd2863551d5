//! Every exported material of NVIDIA's corpora (`../shared/corpus`, when
//! present) compiles to the material model and validates; what the
//! compiler cannot follow yet is a warning, not a failure. The materials
//! that do not compile yet are listed by name with why, so the list stays
//! current: one that starts to compile fails the test until it is taken
//! off.

use std::path::Path;

use mdl_loader::LoadOptions;
use mdl_preview::compile::{compile, exported_materials};

/// Materials whose uses the compiler does not follow yet (issue 14):
/// a value computed in a loop whose condition depends on the shading
/// state, outside any input that can fall back to its default.
const NOT_YET: [&str; 2] = [
    "::nvidia::sdk_examples::procedural_noise::noise_worley_glossy",
    "::nvidia::sdk_examples::procedural_noise::noise_perlin_glossy",
];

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
                    Ok(_) => {
                        compiled += 1;
                        assert!(
                            !NOT_YET.contains(&qualified.as_str()),
                            "{qualified} compiles now: take it off NOT_YET"
                        );
                    }
                    Err(errors) if NOT_YET.contains(&qualified.as_str()) => drop(errors),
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
