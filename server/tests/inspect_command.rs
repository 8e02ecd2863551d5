//! `mdl-lsp inspect` run as a real process: the JSON of docs/inspect.md for
//! a fixture, a module found by its qualified name, and every material of
//! the 2019 corpus when `../shared` is present.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn mdl_lsp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mdl-lsp"))
        .args(args)
        .env_remove("MDL_SYSTEM_PATH")
        .env_remove("MDL_USER_PATH")
        .output()
        .expect("mdl-lsp runs")
}

fn tree(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mdl-lsp-inspect-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for (path, text) in files {
        let path = dir.join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    dir
}

const LIBRARY: &str = "mdl 1.4;\nimport ::anno::*;\nimport ::df::*;\nimport ::tex::*;\n\
    module [[ anno::version(1, 2, 0) ]];\n\
    export enum mode { opaque, mask = 4 };\n\
    export const float LIMIT = 0.5;\n\
    export struct pair { float a; int b = 2; };\n\
    export float helper(float x) uniform { return x; }\n\
    float hidden_helper() { return 1.0; }\n\
    export material plastic(\n\
      color tint = color(0.5) [[ anno::display_name(\"Tint\"), anno::hard_range(color(0.0), color(1.0)) ]],\n\
      uniform bool coated = false,\n\
      float coat_weight = 0.25 [[ anno::enable_if(\"coated\") ]],\n\
      uniform texture_2d map = texture_2d(),\n\
      float map_strength = 1.0 [[ anno::enable_if(\"tex::texture_isvalid(map) || coat_weight > 0.1\") ]]\n\
    ) [[ anno::description(\"A plastic\") ]]\n\
    = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: tint)));\n\
    export material red_plastic(*) = plastic(tint: color(1.0, 0.0, 0.0));\n";

fn inspect_json(args: &[&str]) -> serde_json::Value {
    let output = mdl_lsp(args);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    serde_json::from_slice(&output.stdout).expect("one JSON object")
}

#[test]
fn a_module_s_exports_with_parameters_defaults_annotations_and_enable_if() {
    let dir = tree("fixture", &[("lib/plastics.mdl", LIBRARY)]);
    let file = dir.join("lib/plastics.mdl");
    let summary = inspect_json(&[
        "inspect",
        "-I",
        dir.to_str().unwrap(),
        "--format",
        "json",
        file.to_str().unwrap(),
    ]);
    assert_eq!(summary["module"], "::lib::plastics");
    assert_eq!(summary["mdl_version"], "1.4");
    assert_eq!(summary["annotations"][0]["name"], "anno::version");
    let materials = summary["materials"].as_array().unwrap();
    assert_eq!(materials.len(), 2);
    let plastic = &materials[0];
    assert_eq!(plastic["qualified_name"], "::lib::plastics::plastic");
    assert_eq!(plastic["return_type"], "material");
    assert_eq!(
        plastic["annotations"][0]["arguments"][0]["value"],
        "\"A plastic\""
    );
    let parameters = plastic["parameters"].as_array().unwrap();
    assert_eq!(parameters[0]["name"], "tint");
    assert_eq!(parameters[0]["type"], "color");
    assert_eq!(parameters[0]["frequency"], "auto");
    assert_eq!(parameters[0]["default"]["source"], "color(0.5)");
    assert_eq!(parameters[0]["default"]["value"], "color(0.5, 0.5, 0.5)");
    assert_eq!(parameters[0]["annotations"][1]["name"], "anno::hard_range");
    assert_eq!(parameters[1]["frequency"], "uniform");
    assert_eq!(parameters[2]["enable_if"]["condition"], "coated");
    assert_eq!(parameters[2]["enable_if"]["value"], "false");
    // `texture_isvalid(map)` is false for `texture_2d()`, and
    // `coat_weight > 0.1` true: `false || true`.
    assert_eq!(parameters[4]["enable_if"]["value"], "true");
    assert_eq!(materials[1]["variant"], true);
    let functions = summary["functions"].as_array().unwrap();
    assert_eq!(functions.len(), 1, "the unexported helper is left out");
    assert_eq!(functions[0]["frequency"], "uniform");
    assert_eq!(summary["enums"][0]["values"][1]["value"], 4);
    assert_eq!(summary["constants"][0]["value"], "0.5");
    assert_eq!(summary["structs"][0]["fields"][1]["default"]["value"], "2");
}

#[test]
fn a_module_is_found_by_its_qualified_name() {
    let dir = tree("by-name", &[("lib/plastics.mdl", LIBRARY)]);
    let summary = inspect_json(&[
        "inspect",
        "-I",
        dir.to_str().unwrap(),
        "--format",
        "json",
        "::lib::plastics",
    ]);
    assert_eq!(summary["materials"].as_array().unwrap().len(), 2);
    let human = mdl_lsp(&["inspect", "-I", dir.to_str().unwrap(), "::lib::plastics"]);
    let text = String::from_utf8_lossy(&human.stdout);
    assert!(text.contains("material ::lib::plastics::plastic"), "{text}");
    assert!(text.contains("enable_if \"coated\" -> false"), "{text}");
    let missing = mdl_lsp(&["inspect", "-I", dir.to_str().unwrap(), "::lib::nothing"]);
    assert_eq!(missing.status.code(), Some(2));
}

fn corpus() -> Option<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/corpus/mdl-sdk-2019");
    root.is_dir().then_some(root)
}

/// `export material NAME(` in the source: what inspect must list.
fn exported_materials(text: &str) -> usize {
    text.lines()
        .filter(|line| {
            let line = line.trim_start();
            line.starts_with("export material ") && line.contains('(')
        })
        .count()
}

#[test]
fn every_material_of_the_2019_corpus_is_printed() {
    let Some(root) = corpus() else {
        eprintln!("../shared is absent: the corpus part of this test does not run");
        return;
    };
    let mut modules = Vec::new();
    let mut pending = vec![root.clone()];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|ext| ext == "mdl") {
                modules.push(path);
            }
        }
    }
    modules.sort();
    let mut total = 0;
    for module in modules {
        let text = std::fs::read_to_string(&module).unwrap();
        let summary = inspect_json(&[
            "inspect",
            "-I",
            root.to_str().unwrap(),
            "--format",
            "json",
            module.to_str().unwrap(),
        ]);
        let printed = summary["materials"].as_array().unwrap();
        assert_eq!(
            printed.len(),
            exported_materials(&text),
            "{}",
            module.display()
        );
        for material in printed {
            assert_eq!(material["return_type"], "material");
            assert!(
                material["qualified_name"]
                    .as_str()
                    .unwrap()
                    .starts_with("::")
            );
        }
        total += printed.len();
    }
    assert!(total > 50, "only {total} materials");
}
