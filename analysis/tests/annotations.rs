//! The standard annotations' meaning (MDL 1.4 section 18): ranges, dates,
//! versions and dependencies (with the section's own example), and
//! deprecation.

mod common;

use common::{check, check_files};

fn module(body: &str) -> String {
    format!("mdl 1.4;\nimport ::anno::*;\n{body}\n")
}

#[test]
fn ranges_are_ordered_and_hold_the_default_section_18() {
    assert_eq!(
        check(&module(
            "float f(float x = 0.5 [[ anno::hard_range(0.0, 1.0), anno::soft_range(0.2, 0.8) ]]) { return x; }"
        )),
        vec![]
    );
    assert_eq!(
        check(&module(
            "float f(float x = 0.5 [[ anno::soft_range(1.0, 0.0) ]]) { return x; }"
        )),
        vec![("invalid-range", "anno::soft_range(1.0, 0.0)".to_string())]
    );
    assert_eq!(
        check(&module(
            "float f(float x = 2.0 [[ anno::hard_range(0.0, 1.0) ]]) { return x; }"
        )),
        vec![("default-outside-range", "2.0".to_string())]
    );
    assert_eq!(
        check(&module(
            "color f(color c = color(0.5) [[ anno::hard_range(color(0.0), color(1.0)), anno::soft_range(min: color(0.0), max: color(2.0)) ]]) { return c; }"
        )),
        vec![(
            "soft-range-outside-hard-range",
            "anno::soft_range(min: color(0.0), max: color(2.0))".to_string()
        )]
    );
    assert_eq!(
        check(&module(
            "float3 f(float3 v = float3(0.5, 2.0, 0.5) [[ anno::hard_range(float3(0.0), float3(1.0)) ]]) { return v; }"
        )),
        vec![("default-outside-range", "float3(0.5, 2.0, 0.5)".to_string())]
    );
}

#[test]
fn created_and_modified_name_real_dates_section_18() {
    assert_eq!(
        check(&module(
            "float f() [[ anno::created(2024, 2, 29, \"\"), anno::modified(2023, 2, 29, \"\"), anno::created(2020, 13, 1, \"\") ]] { return 1.0; }"
        )),
        vec![
            (
                "invalid-date",
                "anno::modified(2023, 2, 29, \"\")".to_string()
            ),
            (
                "invalid-date",
                "anno::created(2020, 13, 1, \"\")".to_string()
            ),
        ]
    );
}

#[test]
fn versions_follow_semantic_versioning_section_18() {
    assert_eq!(
        check("mdl 1.4;\nimport ::anno::*;\nmodule [[ anno::version(1, 0, 0, \"beta.1\") ]];\n"),
        vec![]
    );
    assert_eq!(
        check("mdl 1.4;\nimport ::anno::*;\nmodule [[ anno::version(1, -1, 0) ]];\n"),
        vec![(
            "invalid-version-annotation",
            "anno::version(1, -1, 0)".to_string()
        )]
    );
    assert_eq!(
        check("mdl 1.4;\nimport ::anno::*;\nmodule [[ anno::version(1, 0, 0, \"beta..1\") ]];\n"),
        vec![(
            "invalid-version-annotation",
            "anno::version(1, 0, 0, \"beta..1\")".to_string()
        )]
    );
}

#[test]
fn the_dependency_example_of_section_18() {
    let example = "mdl 1.4;\nimport ::anno::*;\nmodule [[ anno::version( 2, 1, 3) ]];\nexport float g() { return 1.0; }\n";
    let user = "mdl 1.4;\nimport ::anno::*;\nimport ::pkg::example::*;\n\
        module [[\n\
          anno::dependency( \"pkg::example\", 2, 0, 1),\n\
          anno::dependency( \"::pkg::example\", 2, 1, 3),\n\
          anno::dependency( \"pkg::example\", 2, 1, 4),\n\
          anno::dependency( \"::pkg::example\", 1, 1, 3),\n\
          anno::dependency( \"::pkg::other\", 1, 0, 0)\n\
        ]];\n";
    let found = check_files(&[("/pkg/example.mdl", example), ("/user.mdl", user)]);
    assert_eq!(
        found,
        vec![
            (
                "/user.mdl".to_string(),
                "unsatisfied-dependency",
                "anno::dependency( \"pkg::example\", 2, 1, 4)".to_string()
            ),
            (
                "/user.mdl".to_string(),
                "unsatisfied-dependency",
                "anno::dependency( \"::pkg::example\", 1, 1, 3)".to_string()
            ),
            (
                "/user.mdl".to_string(),
                "dependency-not-imported",
                "anno::dependency( \"::pkg::other\", 1, 0, 0)".to_string()
            ),
        ]
    );
}

#[test]
fn uses_of_deprecated_declarations_are_warned_about_section_18() {
    let library = "mdl 1.4;\nimport ::anno::*;\n\
        export float old() [[ anno::deprecated(\"use new_one\") ]] { return 1.0; }\n\
        export float quiet() [[ anno::deprecated() ]] { return 1.0; }\n\
        export float new_one() { return 2.0; }\n";
    let user = "mdl 1.4;\nimport ::lib::*;\nfloat f() { return lib::old() + lib::quiet() + lib::new_one(); }\n";
    let found = check_files(&[("/lib.mdl", library), ("/user.mdl", user)]);
    assert_eq!(
        found,
        vec![
            (
                "/user.mdl".to_string(),
                "deprecated",
                "lib::old".to_string()
            ),
            (
                "/user.mdl".to_string(),
                "deprecated",
                "lib::quiet".to_string()
            ),
        ]
    );
}

#[test]
fn standard_annotations_stand_where_they_mean_something_sections_14_1_and_18() {
    assert_eq!(
        check(&module(
            "export material m(float x = 0.5 [[ anno::hard_range(0.0, 1.0) ]], float y = 0.0 [[ anno::enable_if(\"x > 0.1\") ]])\n\
             [[ anno::thumbnail(\"\"), anno::display_name(\"M\") ]] = material();"
        )),
        vec![]
    );
    assert_eq!(
        check(&module(
            "export material m() [[ anno::enable_if(\"true\"), anno::version(1, 0, 0) ]] = material();"
        )),
        vec![
            (
                "misplaced-annotation",
                "anno::enable_if(\"true\")".to_string()
            ),
            ("misplaced-annotation", "anno::version(1, 0, 0)".to_string()),
        ]
    );
}

#[test]
fn the_examples_of_section_14() {
    // 14 and 14.1: a declared annotation applied to a material parameter
    // initialized in constructor form; one used before its declaration is
    // unknown there, a warning.
    let text = "mdl 1.4;\n\
        annotation annotation_example( float f, string s = \"\" );\n\
        material material_example(\n  color p(0) [[ annotation_example( 1.5, s : \"a string\") ]]\n)\n= material();\n\
        float f() [[ later_one() ]] { return 1.0; }\n\
        annotation later_one();\n";
    assert_eq!(
        check(text),
        vec![("unknown-annotation", "later_one".to_string())]
    );
}
