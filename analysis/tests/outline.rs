//! The outline (`AnalysisHost::outline`): a file's declarations as plain
//! data, each material (a declaration whose result is `material`,
//! section 13) and variant of one (12.3) marked as such.

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;
use mdl_analysis::hir::ItemKind;

#[test]
fn materials_and_their_variants_are_marked_and_functions_are_not() {
    let text = "mdl 1.4;\n\
        export material plain(color tint = color(0.5)) = material();\n\
        export float materialness() { return 1.0; }\n\
        export material variant(*) = plain(tint: color(1.0));\n\
        export float half(*) = materialness();\n\
        export enum mode { first, second };\n";
    let mut host = AnalysisHost::new();
    let file = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    let outline = host.outline(file);
    let summary: Vec<(&str, ItemKind, bool)> = outline
        .iter()
        .map(|entry| (entry.name.as_str(), entry.kind, entry.material))
        .collect();
    assert_eq!(
        summary,
        [
            ("plain", ItemKind::Function, true),
            ("materialness", ItemKind::Function, false),
            ("variant", ItemKind::Variant, true),
            ("half", ItemKind::Variant, false),
            ("mode", ItemKind::Enum, false),
            ("first", ItemKind::EnumValue, false),
            ("second", ItemKind::EnumValue, false),
        ]
    );
    // Enum values name their enum; ranges cover the declaration and the name.
    assert_eq!(outline[5].parent, Some(4));
    let plain = &outline[0];
    assert_eq!(&text[plain.name_range.clone()], "plain");
    assert!(text[plain.range.clone()].starts_with("export material plain("));
}
