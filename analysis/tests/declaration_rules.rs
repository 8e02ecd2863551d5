//! Rules of MDL 1.4 on declarations and statements that the MDL SDK's
//! compiler also enforces: conditions (11.1, 11.2), type names (6, 10),
//! enum values (9), array types (7), struct fields (8), switch labels
//! (11.2), constants (6.6), repeated declarations (12), indices (7.4).

mod common;

use common::{check, check_files};

fn module(body: &str) -> String {
    format!("mdl 1.4;\n{body}\n")
}

fn one(code: &'static str, text: &str) -> Vec<(&'static str, String)> {
    vec![(code, text.to_string())]
}

#[test]
fn statement_conditions_are_bool_sections_11_1_and_11_2() {
    assert_eq!(
        check(&module("float f(int n) { if (n) return 1.0; return 0.0; }")),
        one("condition-not-bool", "(n)")
    );
    assert_eq!(
        check(&module(
            "float f(float x) { while (x) { x -= 1.0; } return x; }"
        )),
        one("condition-not-bool", "(x)")
    );
    assert_eq!(
        check(&module(
            "int f() { int i = 3; do { i--; } while (i); return i; }"
        )),
        one("condition-not-bool", "(i)")
    );
    assert_eq!(
        check(&module(
            "int f() { int s = 0; for (int i = 3; i; i--) s += i; return s; }"
        )),
        one("condition-not-bool", "i")
    );
    assert_eq!(
        check(&module(
            "int f(int n) { if (n != 0 && true) return 1; while (false) {} return 0; }"
        )),
        vec![]
    );
}

#[test]
fn only_types_name_types_sections_6_and_10() {
    assert_eq!(
        check(&module(
            "float g() { return 1.0; }\nfloat f() { g x; return 0.0; }"
        )),
        one("not-a-type", "g")
    );
    assert_eq!(
        check(&module("float f(float p) { p y = 1.0; return y; }")),
        one("not-a-type", "p")
    );
    assert_eq!(
        check(&module(
            "typedef float number;\nstruct pair { number a; };\nfloat f(pair p) { number n = p.a; return n; }"
        )),
        vec![]
    );
}

#[test]
fn enum_values_are_integers_section_9() {
    assert_eq!(
        check(&module("enum e { a = 1.5 };")),
        one("enum-value-not-int", "1.5")
    );
    assert_eq!(
        check(&module("enum e { a = 1, b = a + 2, c = true };")),
        vec![]
    );
}

#[test]
fn array_types_sections_7_and_12_5() {
    assert_eq!(
        check(&module("float f() { float[2.0] a; return a[0]; }")),
        one("array-size-not-int", "2.0")
    );
    assert_eq!(
        check(&module("float f(float[] p) { return p[0]; }")),
        one("unsized-array", "float[]")
    );
    assert_eq!(
        check(&module("typedef float[] list;")),
        one("unsized-array", "float[]")
    );
    assert_eq!(
        check(&module("struct s { float[] a; };")),
        one("unsized-array", "float[]")
    );
    assert_eq!(
        check(&module("float f() { float[] a; return 0.0; }")),
        one("unsized-array", "float[]")
    );
    assert_eq!(
        check(&module(
            "float f() { float[] a = float[](1.0, 2.0); return a[1]; }"
        )),
        vec![]
    );
    assert_eq!(
        check(&module("int[<n>] f() { int[1] a; return a; }")),
        one("deferred-size-in-return", "<n>")
    );
    assert_eq!(
        check(&module("float[n] f(float[<n>] a) { return a; }")),
        vec![]
    );
    assert_eq!(
        check(&module(
            "typedef float[3] v3;\nfloat f() { v3[2] m; return m[0][0]; }"
        )),
        one("nested-array", "v3[2]")
    );
}

#[test]
fn a_field_is_not_named_like_its_struct_section_8() {
    assert_eq!(
        check(&module("struct s { float s; };")),
        one("field-named-like-struct", "s")
    );
}

#[test]
fn a_switch_has_one_default_section_11_2() {
    assert_eq!(
        check(&module(
            "int f(int x) { switch (x) { default: return 1; case 1: return 2; default: return 3; } }"
        )),
        one("duplicate-default", "default")
    );
}

#[test]
fn a_switch_on_an_enum_without_default_covers_it() {
    assert_eq!(
        check(&module(
            "enum e { a, b, c };\nint f(e x) { switch (x) { case a: return 1; } return 0; }"
        )),
        one("unhandled-enum-value", "switch")
    );
    assert_eq!(
        check(&module(
            "enum e { a, b };\nint f(e x) { switch (x) { case a: return 1; case b: return 2; } }"
        )),
        vec![]
    );
    assert_eq!(
        check(&module(
            "enum e { a, b };\nint f(e x) { switch (x) { case a: return 1; default: return 2; } }"
        )),
        vec![]
    );
}

#[test]
fn a_constant_cannot_name_itself_section_6_6() {
    assert_eq!(
        check(&module("const float k = k;")),
        one("self-reference", "k")
    );
    assert_eq!(
        check(&module("const int j = 2;\nconst int k = j * 2;")),
        vec![]
    );
}

#[test]
fn a_repeated_declaration_keeps_the_parameter_names_section_12() {
    assert_eq!(
        check(&module("float f(float a);\nfloat f(float b) { return b; }")),
        one("parameter-name-mismatch", "b")
    );
}

#[test]
fn constant_indices_stay_inside_the_array_section_7_4() {
    assert_eq!(
        check(&module(
            "float f() { float[3] a; float3 v; return a[5] + v[3] + a[2] + v[-1]; }"
        )),
        vec![
            ("index-out-of-bounds", "5".to_string()),
            ("index-out-of-bounds", "3".to_string()),
            ("index-out-of-bounds", "-1".to_string()),
        ]
    );
}

#[test]
fn an_imported_module_with_syntax_errors_is_named_at_the_import() {
    let found = check_files(&[
        ("/m.mdl", "mdl 1.4;\nimport ::broken::*;\n"),
        ("/broken.mdl", "mdl 1.4;\nexport float f( { return 1.0; }\n"),
    ]);
    let at_import: Vec<_> = found.iter().filter(|(path, ..)| path == "/m.mdl").collect();
    assert_eq!(at_import.len(), 1, "{found:?}");
    assert_eq!(at_import[0].1, "imported-module-errors");
    assert_eq!(at_import[0].2, "::broken");
}

#[test]
fn relative_imports_need_mdl_1_3_section_2_2() {
    let found = check_files(&[
        ("/p/m.mdl", "mdl 1.2;\nimport .::n::*;\n"),
        ("/p/n.mdl", "mdl 1.2;\n"),
    ]);
    assert_eq!(
        found,
        vec![("/p/m.mdl".to_string(), "newer-syntax", ".::n".to_string())]
    );
    let found = check_files(&[
        ("/p/m.mdl", "mdl 1.3;\nimport .::n::*;\n"),
        ("/p/n.mdl", "mdl 1.3;\n"),
    ]);
    assert_eq!(found, vec![]);
}

#[test]
fn annotation_declarations_section_14() {
    assert_eq!(
        check(&module(
            "float g() { return 1.0; }\nannotation a(float x = g());"
        )),
        one("non-constant-initializer", "g")
    );
    assert_eq!(
        check(&module("annotation a(texture_2d t);")),
        one("annotation-parameter-type", "texture_2d")
    );
    assert_eq!(
        check(&module("annotation a(string[] words, float f = 1.0);")),
        vec![]
    );
    assert_eq!(
        check(&module(
            "import ::math::*;\nfloat f() [[ math::sin(1.0) ]] { return 1.0; }"
        )),
        one("not-an-annotation", "math::sin")
    );
}

#[test]
fn lints_on_statements_and_operands() {
    assert_eq!(
        check(&module("float f(bool c) { if (c); return 1.0; }")),
        one("empty-body", ";")
    );
    assert_eq!(
        check(&module(
            "float f(bool c) { bool b = false; if (b = c) return 1.0; if ((b = c)) return 2.0; return 0.0; }"
        )),
        one("assignment-as-condition", "b = c")
    );
    assert_eq!(
        check(&module("float f(float x) { return x - x; }")),
        one("identical-operands", "x - x")
    );
    assert_eq!(
        check(&module("float f(float x) { return x * x + x; }")),
        vec![]
    );
    assert_eq!(
        check(&module(
            "float f(float x) { if (x > 0.0) { float x = 2.0; return x; } return x; }"
        )),
        one("shadowed-parameter", "x")
    );
}
