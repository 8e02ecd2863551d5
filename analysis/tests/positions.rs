//! Position queries for the language server, on fixtures where `$0` marks
//! the cursor.

use std::collections::BTreeMap;

use mdl_analysis::hir::ItemKind;
use mdl_analysis::hir::resolve::LocalKind;
use mdl_analysis::ide::SymbolKind;
use mdl_analysis::{AnalysisHost, FileId};

/// A host with the fixture as `/m.mdl`, the file and the cursor offset.
fn fixture(text_with_cursor: &str) -> (AnalysisHost, FileId, usize) {
    let offset = text_with_cursor
        .find("$0")
        .expect("the fixture marks the cursor with $0");
    let text = text_with_cursor.replace("$0", "");
    let mut host = AnalysisHost::new();
    let id = host.add_file(text);
    host.set_search_roots(vec![(
        "/r".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), id)]),
    )]);
    (host, id, offset)
}

#[test]
fn the_symbol_at_a_use_points_to_its_declaration() {
    let (host, file, offset) = fixture(
        "mdl 1.4;\nfloat f(float gain) {\n  float twice = 2.0 * gai$0n;\n  return twice;\n}\n",
    );
    let symbol = host.symbol_at(file, offset).expect("a symbol");
    assert_eq!(symbol.name, "gain");
    assert_eq!(symbol.kind, SymbolKind::Local(LocalKind::Parameter));
    assert_eq!(symbol.detail.as_deref(), Some("float"));
    let (declared_in, range) = symbol.declaration.unwrap();
    assert_eq!(declared_in, file);
    assert_eq!(&host.file_text(file)[range], "gain");
}

#[test]
fn the_symbol_of_a_standard_function_is_its_declaration_in_the_standard_module() {
    let (host, file, offset) =
        fixture("mdl 1.4;\nimport ::math::*;\nfloat f(float x) { return math::si$0n(x); }\n");
    let symbol = host.symbol_at(file, offset).expect("a symbol");
    assert_eq!(symbol.name, "math::sin");
    assert_eq!(symbol.kind, SymbolKind::Item(ItemKind::Function));
    let (declared_in, range) = symbol.declaration.unwrap();
    assert_ne!(declared_in, file);
    assert_eq!(&host.file_text(declared_in)[range], "sin");
    assert!(symbol.detail.unwrap().contains("sin(float a)"));
}

#[test]
fn the_symbol_at_a_declaration_is_itself() {
    let (host, file, offset) = fixture("mdl 1.4;\nexport struct pa$0ir { float a; };\n");
    let symbol = host.symbol_at(file, offset).expect("a symbol");
    assert_eq!(symbol.kind, SymbolKind::Item(ItemKind::Struct));
    assert_eq!(symbol.detail.as_deref(), Some("pair"));
}

#[test]
fn the_type_at_an_expression_is_the_innermost_one() {
    let (host, file, offset) =
        fixture("mdl 1.4;\nfloat f(float3 v) { return v.x + 2.0 * $0v.y; }\n");
    assert_eq!(host.type_at(file, offset).as_deref(), Some("float3"));
    let (host, file, offset) = fixture("mdl 1.4;\ncolor f(color c) { return c * 0.$05; }\n");
    assert_eq!(host.type_at(file, offset).as_deref(), Some("float"));
    let (host, file, offset) = fixture("mdl 1.4;\nfloat f() { int cou$0nt = 3; return count; }\n");
    assert_eq!(host.type_at(file, offset).as_deref(), Some("int"));
}

#[test]
fn the_scope_at_a_position_lists_what_is_visible_there() {
    let (host, file, offset) = fixture(
        "mdl 1.4;\nimport ::df::*;\nusing ::math import sin;\nconst float K = 1.0;\nfloat f(float a) {\n  float b = a;\n  { float c = b; }\n  $0\n  float later = 2.0;\n  return later;\n}\nfloat g() { return 1.0; }\n",
    );
    let names: Vec<String> = host
        .scope_at(file, offset)
        .into_iter()
        .map(|entry| entry.name)
        .collect();
    for visible in ["a", "b", "K", "f", "sin", "df"] {
        assert!(
            names.contains(&visible.to_string()),
            "{visible} should be visible: {names:?}"
        );
    }
    for hidden in ["c", "later", "g"] {
        assert!(
            !names.contains(&hidden.to_string()),
            "{hidden} should not be visible: {names:?}"
        );
    }
}

#[test]
fn hover_notes_come_from_the_standard_annotations_section_18() {
    let text = "mdl 1.4;\nimport ::anno::*;\n\
        export material m(\n  bool coated = false,\n  float weight = 0.5 [[ anno::display_name(\"Weight\"), anno::description(\"How much\"), anno::hard_range(0.0, 1.0), anno::enable_if(\"coated\") ]]\n) [[ anno::description(\"A material\") ]] = material();\n\
        export material n() = m(weight: 0.25);\n";
    let mut host = mdl_analysis::AnalysisHost::new();
    let file = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        std::collections::BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    let weight = text.find("weight =").unwrap() + 1;
    assert_eq!(
        host.hover_notes(file, weight),
        [
            "**Weight**",
            "How much",
            "range 0.0 to 1.0",
            "enabled if `coated`: false for the defaults"
        ]
    );
    let use_of_m = text.rfind("m(weight").unwrap();
    assert_eq!(host.hover_notes(file, use_of_m), ["A material"]);
}
