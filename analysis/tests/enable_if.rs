//! `anno::enable_if` (MDL 1.4 section 18): the condition language's
//! restrictions as errors at their place in the string, and the
//! three-valued evaluation with the section's full truth table.

use std::collections::{BTreeMap, HashMap};

use mdl_analysis::AnalysisHost;
use mdl_analysis::hir::const_eval::ConstValue;
use mdl_analysis::hir::enable_if::{ArgumentValue, ConditionExpr, Truth};

fn host_with(text: &str) -> (AnalysisHost, mdl_analysis::FileId) {
    let mut host = AnalysisHost::new();
    let file = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/root".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    (host, file)
}

fn errors(text: &str) -> Vec<(&'static str, String)> {
    let (host, file) = host_with(text);
    host.diagnostics(file)
        .iter()
        .filter(|d| d.code.starts_with("enable-if"))
        .map(|d| (d.code, text[d.range.clone()].to_string()))
        .collect()
}

/// A material whose parameter `p` has the condition, beside parameters of
/// several types.
fn material_with_condition(condition: &str) -> String {
    format!(
        "mdl 1.4;\nimport ::anno::*;\nimport ::tex::*;\nimport ::math::*;\n\
         export enum mode {{ opaque, mask }};\n\
         const float LIMIT = 0.5;\n\
         export material m(\n\
           uniform texture_2d tex = texture_2d(),\n\
           bool is_transparent = false,\n\
           float transparency = 0.0,\n\
           mode alpha_mode = opaque,\n\
           color tint = color(1.0),\n\
           float3 offset = float3(0.0),\n\
           float p = 0.0 [[ anno::enable_if(\"{condition}\") ]]\n\
         ) = material();\n"
    )
}

#[test]
fn the_examples_of_section_18_are_valid() {
    for condition in [
        "is_transparent",
        "is_transparent==true && transparency>0",
        "tex::texture_isvalid(tex)",
        "::tex::texture_isvalid(tex) && transparency>0.0",
        "math::average(tint)>0.0",
        "alpha_mode==mask",
        "transparency > LIMIT || offset.x != 0.0 || offset[1] < 1",
        "!(is_transparent) && ~1 < 0",
    ] {
        assert_eq!(
            errors(&material_with_condition(condition)),
            vec![],
            "{condition}"
        );
    }
}

#[test]
fn each_restriction_is_an_error_at_its_place_in_the_string() {
    let cases = [
        ("is_transparent &&", "enable-if-syntax", ""),
        ("missing > 1", "enable-if-unknown-name", "missing"),
        ("p > 0.0", "enable-if-unknown-name", "p"),
        ("tex == tex", "enable-if-forbidden", "tex"),
        (
            "tex::texture_isvalid(transparency)",
            "enable-if-forbidden",
            "transparency",
        ),
        (
            "transparency = 1.0",
            "enable-if-forbidden",
            "transparency = 1.0",
        ),
        (
            "is_transparent ? true : false",
            "enable-if-forbidden",
            "is_transparent ? true : false",
        ),
        (
            "state::normal().x > 0.0",
            "enable-if-forbidden",
            "state::normal",
        ),
        ("transparency", "enable-if-type", "transparency"),
        ("tint > 1.0 && true", "enable-if-type", "tint > 1.0"),
    ];
    for (condition, code, at) in cases {
        let text = material_with_condition(condition);
        let found = errors(&text);
        assert_eq!(found.len(), 1, "{condition}: {found:?}");
        assert_eq!(found[0].0, code, "{condition}");
        if !at.is_empty() {
            assert_eq!(found[0].1, at, "{condition}");
        }
    }
}

fn value_of(condition: &str, given: &[(&str, ArgumentValue)]) -> Truth {
    let text = format!(
        "mdl 1.4;\nimport ::anno::*;\n\
         export material m(bool a = false, bool b = false, float x = 1.0,\n\
           float p = 0.0 [[ anno::enable_if(\"{condition}\") ]]) = material();\n"
    );
    let (host, file) = host_with(&text);
    let given: HashMap<String, ArgumentValue> = given
        .iter()
        .map(|(name, value)| (name.to_string(), value.clone()))
        .collect();
    let conditions = host.enable_if_conditions(file, "m", &given);
    assert_eq!(conditions.len(), 1, "{condition}");
    conditions[0].value
}

fn truth(value: Option<bool>) -> ArgumentValue {
    match value {
        Some(b) => ArgumentValue::Value(ConstValue::Bool(b)),
        None => ArgumentValue::NotAValue,
    }
}

#[test]
fn the_full_truth_table_of_section_18() {
    // Every combination of true, false and NaV for `&&` and `||`: NaV
    // propagates, except `false && NaV`, `NaV && false` (false) and
    // `true || NaV`, `NaV || true` (true).
    let values = [Some(true), Some(false), None];
    for a in values {
        for b in values {
            let and = match (a, b) {
                (Some(false), _) | (_, Some(false)) => Truth::False,
                (Some(true), Some(true)) => Truth::True,
                _ => Truth::NotAValue,
            };
            let or = match (a, b) {
                (Some(true), _) | (_, Some(true)) => Truth::True,
                (Some(false), Some(false)) => Truth::False,
                _ => Truth::NotAValue,
            };
            let given = [("a", truth(a)), ("b", truth(b))];
            assert_eq!(value_of("a && b", &given), and, "{a:?} && {b:?}");
            assert_eq!(value_of("a || b", &given), or, "{a:?} || {b:?}");
        }
        let not = match a {
            Some(v) => {
                if v {
                    Truth::False
                } else {
                    Truth::True
                }
            }
            None => Truth::NotAValue,
        };
        assert_eq!(value_of("!a", &[("a", truth(a))]), not, "!{a:?}");
    }
}

#[test]
fn conditions_evaluate_for_defaults_and_given_values() {
    assert_eq!(value_of("x > 0.5", &[]), Truth::True);
    assert_eq!(
        value_of(
            "x > 0.5",
            &[("x", ArgumentValue::Value(ConstValue::Float(0.25)))]
        ),
        Truth::False
    );
    // A parameter connected to a non-constant expression is NaV, and so is
    // every operation on it.
    assert_eq!(
        value_of("x * 2.0 > 0.5", &[("x", ArgumentValue::NotAValue)]),
        Truth::NotAValue
    );
    assert_eq!(value_of("a == false", &[]), Truth::True);
    // A condition that does not parse evaluates to NaV.
    assert_eq!(value_of("a &&", &[]), Truth::NotAValue);
}

#[test]
fn isvalid_reads_the_resource_parameter() {
    let text = "mdl 1.4;\nimport ::anno::*;\nimport ::tex::*;\n\
        export material m(uniform texture_2d t = texture_2d(), uniform texture_2d u = texture_2d(\"u.png\"),\n\
          float p = 0.0 [[ anno::enable_if(\"tex::texture_isvalid(t)\") ]],\n\
          float q = 0.0 [[ anno::enable_if(\"tex::texture_isvalid(u)\") ]]) = material();\n";
    let (host, file) = host_with(text);
    let values: Vec<Truth> = host
        .enable_if_conditions(file, "m", &HashMap::new())
        .iter()
        .map(|c| c.value)
        .collect();
    assert_eq!(values, [Truth::False, Truth::True]);
    let given = HashMap::from([("t".to_string(), ArgumentValue::Resource { valid: true })]);
    assert_eq!(
        host.enable_if_conditions(file, "m", &given)[0].value,
        Truth::True
    );
}

#[test]
fn lowered_conditions_evaluate_again_without_the_analysis() {
    // Section 18's conditions as plain data: the constant `LIMIT` and the
    // enum value `mask` are resolved when the condition is lowered, the
    // parameters stay names, so a host that edits values evaluates the
    // condition again (after a trip through JSON, as the preview's
    // material model carries it).
    let text = material_with_condition(
        "(transparency > LIMIT || offset.x != 0.0) && alpha_mode == mask && tex::texture_isvalid(tex)",
    );
    let (host, file) = host_with(&text);
    let program = host.program();
    let items = program.items(file);
    let index = items.iter().position(|item| item.name == "m").unwrap();
    let conditions = program.enable_if_conditions(mdl_analysis::types::ItemRef { file, index });
    assert_eq!(conditions.len(), 1);
    assert_eq!(conditions[0].parameter, "p");
    let json = serde_json::to_string(&conditions[0].expression).unwrap();
    assert!(!json.contains("LIMIT") && !json.contains("mask"), "{json}");
    let mut expression: ConditionExpr = serde_json::from_str(&json).unwrap();
    assert_eq!(expression, conditions[0].expression);
    let values = |transparency: f32, mode: i32| {
        HashMap::from([
            (
                "transparency".to_string(),
                ArgumentValue::Value(ConstValue::Float(transparency)),
            ),
            (
                "offset".to_string(),
                ArgumentValue::Value(ConstValue::Vector(vec![ConstValue::Float(0.0); 3])),
            ),
            (
                "alpha_mode".to_string(),
                ArgumentValue::Value(ConstValue::Int(mode)),
            ),
        ])
    };
    // The texture is not given: NaV, which `&&` keeps unless a side is false.
    assert_eq!(expression.evaluate(&values(0.7, 1)), Truth::NotAValue);
    assert_eq!(expression.evaluate(&values(0.7, 0)), Truth::False);
    expression.bind("tex", &ArgumentValue::Resource { valid: true });
    assert_eq!(expression.evaluate(&values(0.7, 1)), Truth::True);
    assert_eq!(expression.evaluate(&values(0.2, 1)), Truth::False);
}
