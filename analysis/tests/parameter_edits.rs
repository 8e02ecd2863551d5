//! The preview's write-back (`AnalysisHost::parameter_default_edit`): the
//! text that gives a material's parameter (section 13.1) a new default,
//! in the style of the old one (float suffixes as in section 5.7.4).

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;
use mdl_analysis::ide::parameter_edit::EditedValue;

/// The module `/m.mdl` after the edit, or why there is none.
fn edited(
    text: &str,
    material: &str,
    parameter: &str,
    value: EditedValue,
) -> Result<String, String> {
    let mut host = AnalysisHost::new();
    let file = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    let edit = host.parameter_default_edit(file, material, parameter, &value)?;
    let mut result = text.to_string();
    result.replace_range(edit.range, &edit.text);
    Ok(result)
}

const HEADER: &str = "mdl 1.4;\nimport ::df::*;\n";

fn material(parameters: &str) -> String {
    format!(
        "{HEADER}export material plain({parameters}) = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf()));\n"
    )
}

#[test]
fn a_colour_default_is_replaced_with_the_panel_colour() {
    let text = material("color tint = color(0.8, 0.2, 0.1), float roughness = 0.5");
    let result = edited(&text, "plain", "tint", EditedValue::Color([0.1, 0.25, 0.9])).unwrap();
    assert_eq!(
        result,
        material("color tint = color(0.1, 0.25, 0.9), float roughness = 0.5")
    );
}

#[test]
fn a_grey_is_written_with_one_channel_and_a_float_keeps_its_suffix() {
    let text = material("color tint = color(0.5f), float roughness = 0.5f");
    let grey = edited(&text, "plain", "tint", EditedValue::Color([0.25; 3])).unwrap();
    assert_eq!(
        grey,
        material("color tint = color(0.25f), float roughness = 0.5f")
    );
    let rough = edited(&text, "plain", "roughness", EditedValue::Float(0.123_456)).unwrap();
    assert_eq!(
        rough,
        material("color tint = color(0.5f), float roughness = 0.1235f")
    );
    let whole = edited(&text, "plain", "roughness", EditedValue::Float(1.0)).unwrap();
    assert_eq!(
        whole,
        material("color tint = color(0.5f), float roughness = 1.0f")
    );
}

#[test]
fn an_expression_default_becomes_the_value_and_ints_and_bools_are_plain() {
    let text = material("float roughness = 0.25 * 2.0, int count = 3, bool on = false");
    let result = edited(&text, "plain", "roughness", EditedValue::Float(0.75)).unwrap();
    assert_eq!(
        result,
        material("float roughness = 0.75, int count = 3, bool on = false")
    );
    let result = edited(&text, "plain", "count", EditedValue::Int(-7)).unwrap();
    assert_eq!(
        result,
        material("float roughness = 0.25 * 2.0, int count = -7, bool on = false")
    );
    let result = edited(&text, "plain", "on", EditedValue::Bool(true)).unwrap();
    assert_eq!(
        result,
        material("float roughness = 0.25 * 2.0, int count = 3, bool on = true")
    );
}

#[test]
fn an_enum_value_keeps_the_qualification_of_the_old_one() {
    let text = format!(
        "{HEADER}export enum mode {{ first, second }};\nexport material plain(mode a = mode::first, mode b = first) = material();\n"
    );
    let result = edited(&text, "plain", "a", EditedValue::Enum("second".into())).unwrap();
    assert!(
        result.contains("mode a = mode::second, mode b = first)"),
        "{result}"
    );
    let result = edited(&text, "plain", "b", EditedValue::Enum("second".into())).unwrap();
    assert!(
        result.contains("mode a = mode::first, mode b = second)"),
        "{result}"
    );
}

#[test]
fn a_constructor_default_gets_new_arguments_and_a_missing_default_is_added() {
    let text = material("color tint(0.5), float roughness");
    let result = edited(&text, "plain", "tint", EditedValue::Color([0.1, 0.2, 0.3])).unwrap();
    assert_eq!(
        result,
        material("color tint(0.1, 0.2, 0.3), float roughness")
    );
    let result = edited(&text, "plain", "roughness", EditedValue::Float(0.5)).unwrap();
    assert_eq!(result, material("color tint(0.5), float roughness = 0.5"));
}

#[test]
fn the_material_of_a_later_unit_is_edited_where_it_stands() {
    let text = format!(
        "{HEADER}export float helper(float x = 1.0) {{ return x; }}\n{}",
        material("float roughness = 0.5").trim_start_matches(HEADER)
    );
    let result = edited(&text, "plain", "roughness", EditedValue::Float(0.25)).unwrap();
    assert!(result.ends_with("export material plain(float roughness = 0.25) = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf()));\n"), "{result}");
    assert!(result.contains("helper(float x = 1.0)"), "{result}");
}

#[test]
fn what_cannot_be_edited_is_said() {
    let text = material("float roughness = 0.5");
    let unknown = edited(&text, "plain", "weight", EditedValue::Float(0.5)).unwrap_err();
    assert!(unknown.contains("no parameter `weight`"), "{unknown}");
    let absent = edited(&text, "other", "roughness", EditedValue::Float(0.5)).unwrap_err();
    assert!(absent.contains("no material `other`"), "{absent}");
    let nan = edited(&text, "plain", "roughness", EditedValue::Float(f64::NAN)).unwrap_err();
    assert!(nan.contains("not a number"), "{nan}");
}
