//! The standard modules (sections 16-21), as this project writes them in
//! MDL, are themselves clean MDL 1.4 and declare what the spec lists.

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;
use mdl_analysis::hir::{ItemKind, module_items};
use mdl_analysis::modules::StdModule;

#[test]
fn every_standard_module_checks_without_diagnostics() {
    let mut host = AnalysisHost::new();
    let mut listing = BTreeMap::new();
    let mut files = Vec::new();
    for module in StdModule::ALL {
        let Some(source) = module.source() else {
            continue;
        };
        let id = host.add_file(source.to_string());
        listing.insert(format!("/copy{}", module.canonical_path()), id);
        files.push((module, id));
    }
    host.set_search_roots(vec![("/root".to_string(), listing)]);
    for (module, id) in files {
        // Copied out of the standard root, their functions (built in, so
        // declared without bodies) would count as never defined.
        let diagnostics: Vec<_> = host
            .diagnostics(id)
            .iter()
            // Copied out of the standard root, the modules' built-in
            // functions read as user functions that are never defined, and
            // df's as functions returning distribution functions.
            .filter(|d| d.code != "missing-definition" && d.code != "material-type-in-function")
            .collect();
        assert!(
            diagnostics.is_empty(),
            "{}: {diagnostics:#?}",
            module.name()
        );
    }
}

fn count(module: StdModule, name: &str, kind: ItemKind) -> usize {
    let db = mdl_analysis::db::RootDatabase::default();
    let source = module.source().unwrap();
    let file = mdl_analysis::input::SourceFile::new(
        &db,
        source.to_string(),
        mdl_analysis::syntax::ParsedFile::of(source),
    );
    module_items(&db, file)
        .items
        .iter()
        .filter(|item| item.name == name && item.kind == kind)
        .count()
}

#[test]
fn overload_families_are_expanded_over_their_types_section_20_2() {
    // sin: float, float2-4, double, double2-4.
    assert_eq!(count(StdModule::Math, "sin", ItemKind::Function), 8);
    // abs also has int, int2-4 and color.
    assert_eq!(count(StdModule::Math, "abs", ItemKind::Function), 13);
    assert_eq!(count(StdModule::Math, "cross", ItemKind::Function), 1);
    assert_eq!(count(StdModule::Math, "PI", ItemKind::Constant), 1);
}

#[test]
fn the_distribution_functions_and_their_types_are_declared_section_21() {
    for name in [
        "diffuse_reflection_bsdf",
        "specular_bsdf",
        "simple_glossy_bsdf",
        "measured_bsdf",
        "fresnel_layer",
        "weighted_layer",
        "tint",
        "directional_factor",
        "measured_curve_factor",
    ] {
        assert!(
            count(StdModule::Df, name, ItemKind::Function) >= 1,
            "df::{name}"
        );
    }
    assert_eq!(
        count(StdModule::Df, "normalized_mix", ItemKind::Function),
        3,
        "bsdf, edf and vdf"
    );
    assert_eq!(count(StdModule::Df, "bsdf_component", ItemKind::Struct), 1);
    assert_eq!(
        count(StdModule::Df, "scatter_reflect", ItemKind::EnumValue),
        1
    );
}

#[test]
fn standard_annotations_are_declared_section_18() {
    for name in [
        "soft_range",
        "hard_range",
        "display_name",
        "description",
        "in_group",
        "hidden",
        "unused",
        "enable_if",
        "thumbnail",
        "version",
        "dependency",
    ] {
        assert!(
            count(StdModule::Anno, name, ItemKind::Annotation) >= 1,
            "anno::{name}"
        );
    }
}
