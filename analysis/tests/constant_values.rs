//! The values of constant expressions (MDL 1.4 section 6.5), seen as the
//! language server sees them (the value of a constant under the cursor) and
//! where the checker needs them (array sizes, case labels, division by
//! zero).

use std::collections::BTreeMap;

use mdl_analysis::{AnalysisHost, FileId};

fn host_with(files: &[(&str, &str)]) -> (AnalysisHost, Vec<FileId>) {
    let mut host = AnalysisHost::new();
    let mut listing = BTreeMap::new();
    let mut ids = Vec::new();
    for (path, text) in files {
        let id = host.add_file(text.to_string());
        listing.insert(path.to_string(), id);
        ids.push(id);
    }
    host.set_search_roots(vec![("/root".to_string(), listing)]);
    (host, ids)
}

/// The value shown for the constant (or enum value) `name` declared last
/// in `declarations`.
fn value_of(declarations: &str, name: &str) -> Option<String> {
    let text = format!("mdl 1.4;\nimport ::math::*;\n{declarations}\n");
    let (host, ids) = host_with(&[("/m.mdl", &text)]);
    let at = [format!(" {name} ="), format!(" {name}(")]
        .iter()
        .filter_map(|declared| text.rfind(declared.as_str()))
        .max()
        .expect("the constant's declaration in the fixture")
        + 1;
    host.symbol_at(ids[0], at)
        .expect("a symbol at the constant's name")
        .value
}

/// The value of the one constant the fixture declares.
fn value_of_last(declaration: &str) -> Option<String> {
    let name = declaration
        .split_whitespace()
        .nth(2)
        .expect("const TYPE NAME ...")
        .trim_end_matches(|c: char| !c.is_alphanumeric() && c != '_')
        .split('(')
        .next()
        .unwrap()
        .to_string();
    value_of(declaration, &name)
}

/// Each declaration's constant has the value shown.
fn assert_values(cases: &[(&str, &str)]) {
    for (declaration, expected) in cases {
        assert_eq!(
            value_of_last(declaration).as_deref(),
            Some(*expected),
            "{declaration}"
        );
    }
}

fn check(text: &str) -> Vec<(&'static str, String)> {
    let (host, ids) = host_with(&[("/m.mdl", text)]);
    host.diagnostics(ids[0])
        .iter()
        .filter(|d| !d.code.starts_with("unused-"))
        .map(|d| (d.code, text[d.range.clone()].to_string()))
        .collect()
}

#[test]
fn literals_and_operators_section_6_5() {
    let cases = [
        ("const int k = 1 + 2 * 3;", "7"),
        ("const int k = -7 / 2;", "-3"),
        ("const int k = -7 % 3;", "-1"),
        ("const int k = 0x10 | 010;", "24"),
        ("const int k = (1 << 4) >> 2;", "4"),
        ("const int k = -8 >>> 28;", "15"),
        ("const int k = ~5 ^ 3;", "-7"),
        ("const int k = 2147483647 + 1;", "-2147483648"),
        ("const bool b = 1 < 2 && !(3 >= 4) || false;", "true"),
        ("const float f = 1.5 * 2;", "3.0"),
        ("const float f = 1 / 4.0f;", "0.25"),
        ("const double d = 0.5d + 1;", "1.5d"),
        ("const float f = 2 > 1 ? 0.5 : 1.5;", "0.5"),
        ("const string s = \"a\\tb\" \"c\";", "\"a\\tbc\""),
        ("const bool b = \"x\" == \"x\";", "true"),
    ];
    assert_values(&cases);
}

#[test]
fn constants_take_their_declared_type_section_6_6() {
    assert_eq!(value_of_last("const float f = 1;").as_deref(), Some("1.0"));
    assert_eq!(
        value_of_last("const double d = 0.25;").as_deref(),
        Some("0.25d")
    );
    assert_eq!(
        value_of_last("const float3 v = 2;").as_deref(),
        Some("float3(2.0, 2.0, 2.0)")
    );
    assert_eq!(
        value_of("const int3 v(1, 2, 3);", "v").as_deref(),
        Some("int3(1, 2, 3)")
    );
    assert_eq!(
        value_of("const color c(0.5);", "c").as_deref(),
        Some("color(0.5, 0.5, 0.5)")
    );
}

#[test]
fn constructors_components_and_vector_arithmetic_sections_6_7_to_6_10() {
    let cases = [
        ("const int k = int(3.9);", "3"),
        ("const bool b = bool(2);", "true"),
        (
            "const float3 v = float3(1, 2, 3) * 2.0;",
            "float3(2.0, 4.0, 6.0)",
        ),
        (
            "const float2 v = float2(float3(1, 2, 3).z, 1.0) - 1.0;",
            "float2(2.0, 0.0)",
        ),
        (
            "const float4 v = float4(float2(1.0), 2.0, 3.0);",
            "float4(1.0, 1.0, 2.0, 3.0)",
        ),
        ("const int3 v = int3(1, 2, 3) % 2;", "int3(1, 0, 1)"),
        (
            "const color c = color(0.5) * color(1.0, 0.5, 0.0);",
            "color(0.5, 0.25, 0.0)",
        ),
        (
            "const color c = color(float3(1.0, 2.0, 3.0)) / 2.0;",
            "color(0.5, 1.0, 1.5)",
        ),
        (
            "const bool b = float2(1.0, 2.0) == float2(1.0, 2.0);",
            "true",
        ),
        ("const bool b = int2(1, 2) != int2(1, 2);", "false"),
    ];
    assert_values(&cases);
}

#[test]
fn standard_math_functions_on_constants_section_20_2() {
    let cases = [
        ("const float f = math::sqrt(16.0);", "4.0"),
        ("const float f = math::pow(2.0, 10);", "1024.0"),
        (
            "const int k = math::max(3, -4) + math::abs(-2) + math::min(1, 0);",
            "5",
        ),
        ("const int k = math::clamp(12, 0, 10);", "10"),
        ("const float f = math::clamp(1.5, 0.0, 1.0);", "1.0"),
        ("const float f = math::lerp(2.0, 4.0, 0.25);", "2.5"),
        (
            "const float f = math::floor(-1.5) + math::ceil(1.25);",
            "0.0",
        ),
        ("const float f = math::degrees(math::PI);", "180.0"),
        (
            "const float f = math::length(float3(2.0, 3.0, 6.0));",
            "7.0",
        ),
        (
            "const float f = math::dot(float2(1.0, 2.0), float2(3.0, 4.0));",
            "11.0",
        ),
        (
            "const float3 v = math::cross(float3(1, 0, 0), float3(0, 1, 0));",
            "float3(0.0, 0.0, 1.0)",
        ),
        (
            "const float3 v = math::pow(float3(1.0, 2.0, 3.0), 2.0);",
            "float3(1.0, 4.0, 9.0)",
        ),
        (
            "const float2 v = math::max(float2(1.0, 5.0), 2.0);",
            "float2(2.0, 5.0)",
        ),
        ("const double d = math::sqrt(2.25d);", "1.5d"),
        (
            "const float f = math::average(color(0.0, 0.5, 1.0));",
            "0.5",
        ),
        ("const float f = math::step(0.5, 0.25);", "0.0"),
    ];
    assert_values(&cases);
}

#[test]
fn constants_and_enum_values_of_other_modules_have_values_section_9() {
    let (host, ids) = host_with(&[
        (
            "/a.mdl",
            "mdl 1.4;\nexport const int BASE = 10;\nexport enum mode { first = BASE, second, third = second * 2 };\n",
        ),
        (
            "/m.mdl",
            "mdl 1.4;\nimport a::*;\nexport const int K = a::third + a::BASE;\n",
        ),
    ]);
    let text = host.file_text(ids[1]).to_string();
    let at = text.find("K =").unwrap();
    assert_eq!(
        host.symbol_at(ids[1], at).unwrap().value.as_deref(),
        Some("32")
    );
    let at = text.find("third").unwrap();
    assert_eq!(
        host.symbol_at(ids[1], at).unwrap().value.as_deref(),
        Some("22")
    );
}

#[test]
fn sizes_computed_by_constant_expressions_make_array_types_section_7() {
    assert_eq!(
        check(
            "mdl 1.4;\nimport ::math::*;\nconst int N = math::max(2, 3);\nfloat f() {\n  float[N + 1] a = float[4](1.0, 2.0, 3.0, 4.0);\n  float[int(2.5)] b = float[](1.0, 2.0);\n  return a[0] + b[0];\n}\n"
        ),
        vec![]
    );
    assert_eq!(
        check(
            "mdl 1.4;\nconst int N = 3;\nfloat f() {\n  float[N + 1] a = float[3](1.0, 2.0, 3.0);\n  return a[0];\n}\n"
        ),
        vec![(
            "initializer-type-mismatch",
            "float[3](1.0, 2.0, 3.0)".to_string()
        )]
    );
    assert_eq!(
        check("mdl 1.4;\nimport ::math::*;\ntypedef float[math::min(1, -2)] bad;\n"),
        vec![("negative-array-size", "math::min(1, -2)".to_string())]
    );
}

#[test]
fn case_labels_with_computed_values_are_distinct_section_11_2() {
    assert_eq!(
        check(
            "mdl 1.4;\nconst int TWO = int(2.0);\nint f(int x) { switch (x) { case 1 + 1: return 1; case TWO: return 2; } return 0; }\n"
        ),
        vec![("duplicate-case-label", "TWO".to_string())]
    );
}

#[test]
fn a_division_by_zero_is_an_error_in_every_scalar_type_section_6_5() {
    assert_eq!(
        check("mdl 1.4;\nconst float f = 1.0 / (2.0 - 2.0);\n"),
        vec![("division-by-zero", "(2.0 - 2.0)".to_string())]
    );
    assert_eq!(
        check("mdl 1.4;\nconst float3 v = float3(1.0) / float3(1.0, 0.0, 1.0);\n"),
        vec![("division-by-zero", "float3(1.0, 0.0, 1.0)".to_string())]
    );
    assert_eq!(check("mdl 1.4;\nconst float f = 1.0 / 3.0;\n"), vec![]);
}

#[test]
fn a_constant_that_names_itself_has_no_value_and_no_hang() {
    // The name resolution reports the use before the declaration; the
    // evaluation just must not recurse forever.
    assert_eq!(value_of("const int k = k + 1;", "k"), None);
}

#[test]
fn implementation_defined_constants_have_no_value_sections_6_11_and_19_1() {
    assert_eq!(
        value_of(
            "import ::state::*;\nconst int n = state::WAVELENGTH_BASE_MAX;",
            "n"
        ),
        None
    );
    assert_eq!(
        value_of(
            "import ::limits::*;\nconst float low = limits::WAVELENGTH_MIN;",
            "low"
        ),
        None
    );
    // The other limits are fixed by section 17.
    assert_eq!(
        value_of(
            "import ::limits::*;\nconst int top = limits::INT_MAX;",
            "top"
        )
        .as_deref(),
        Some("2147483647")
    );
}

#[test]
fn matrices_arrays_and_structs_have_values_sections_6_9_1_7_and_8() {
    let cases = [
        // 6.9.1: zero, the diagonal, column-major scalars, columns.
        (
            "const float2x2 m = float2x2();",
            "float2x2(float2(0.0, 0.0), float2(0.0, 0.0))",
        ),
        (
            "const float3x2 m = float3x2(1.0);",
            "float3x2(float2(1.0, 0.0), float2(0.0, 1.0), float2(0.0, 0.0))",
        ),
        (
            "const float2x2 m = float2x2(1, 2, 3, 4);",
            "float2x2(float2(1.0, 2.0), float2(3.0, 4.0))",
        ),
        (
            "const float2x3 m = float2x3(float3(1.0), float3(2.0));",
            "float2x3(float3(1.0, 1.0, 1.0), float3(2.0, 2.0, 2.0))",
        ),
        (
            "const double2x2 m(float2x2(2.0));",
            "double2x2(double2(2.0d, 0.0d), double2(0.0d, 2.0d))",
        ),
        // 6.9.3: a matrix's elements are its columns.
        ("const float k = float2x2(1, 2, 3, 4)[1][0];", "3.0"),
        // 7.1, 7.2: array constructors, default-constructed elements.
        ("const int[3] a = int[](1, 2, 3);", "int[](1, 2, 3)"),
        ("const float[2] a = float[2]();", "float[](0.0, 0.0)"),
        ("const float[] a = float[](1, 2.5);", "float[](1.0, 2.5)"),
        ("const int k = int[](4, 5, 6)[2];", "6"),
    ];
    assert_values(&cases);
    // 8.1, 8.2: a struct from a value for each field; its fields.
    let pair = "struct pair { float a; int b; };";
    for (declaration, name, expected) in [
        ("const pair p = pair(1, 2);", "p", "pair(1.0, 2)"),
        ("const pair p(0.5, 1);", "p", "pair(0.5, 1)"),
        ("const int k = pair(1, 7).b;", "k", "7"),
        (
            "const pair[2] ps = pair[](pair(1, 2), pair(3, 4));",
            "ps",
            "pair[](pair(1.0, 2), pair(3.0, 4))",
        ),
    ] {
        assert_eq!(
            value_of(&format!("{pair}\n{declaration}"), name).as_deref(),
            Some(expected),
            "{declaration}"
        );
    }
    // Not known: a field left to its default, an index out of bounds.
    assert_eq!(
        value_of(
            "struct pair { float a; int b = 1; };\nconst pair p = pair(1.0);",
            "p"
        ),
        None
    );
    assert_eq!(value_of("const int k = int[](1, 2)[2];", "k"), None);
}

#[test]
fn an_array_constants_element_sizes_an_array_section_7() {
    assert_eq!(
        check(
            "mdl 1.4;\nconst int[2] sizes = int[](2, 3);\nfloat f() {\n  float[sizes[1]] a = float[3](1.0, 2.0, 3.0);\n  float[sizes[0]] b = float[3](1.0, 2.0, 3.0);\n  return a[0] + b[0];\n}\n"
        ),
        vec![(
            "initializer-type-mismatch",
            "float[3](1.0, 2.0, 3.0)".to_string()
        )]
    );
}

#[test]
fn constants_whose_types_name_themselves_neither_hang_nor_panic() {
    for text in [
        "mdl 1.4;\nconst float[a[0]] a = float[](1.0);\n",
        "mdl 1.4;\nstruct S { float[s.n] f; int n; };\nconst S s = S(float[](1.0), 1);\n",
        "mdl 1.4;\ntypedef float[x[0]] T;\nconst int[1] x = int[](1);\nconst T t = T();\n",
    ] {
        let _ = check(text);
        let _ = value_of_last(text.lines().last().unwrap());
    }
}
