//! The body IR (issue 13, point 1): every expression and statement of a
//! declaration lowered once into arenas, with a source map both ways, and
//! lowered again only for the declaration an edit touches.

use std::collections::BTreeMap;
use std::path::Path;

use expect_test::{Expect, expect};
use mdl_analysis::AnalysisHost;

fn host_with(text: &str) -> (AnalysisHost, mdl_analysis::FileId) {
    let mut host = AnalysisHost::new();
    let file = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/project".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    (host, file)
}

/// Every declaration's body, written out, after a line naming its start.
fn lowered(text: &str) -> String {
    let (host, file) = host_with(text);
    host.bodies(file)
        .into_iter()
        .map(|(start, body)| format!("@{start}\n{}", body.pretty()))
        .collect()
}

fn check(text: &str, expected: Expect) {
    expected.assert_eq(&lowered(text));
}

// Section 12: functions, their parameters and statements (section 11).

#[test]
fn a_function_with_every_statement_section_11() {
    check(
        "float f(float x, int n = 2) {
    float y = x * 2.0, z(1.0);
    const int k = 3;
    if (x > 0.0) y += 1.0; else { y--; }
    while (n > 0) { --n; continue; }
    do { y = -y; } while (false);
    for (int i = 0; i < k; ++i) { if (i == 1) break; }
    switch (n) { case 0: case 1: y = 0.0; break; default: ; }
    return x > 0.0 ? y : (z, y);
}
",
        expect![[r#"
            @0
            returns float
            parameter float x
            parameter int n = 2
            body
                {
                    var float y = (Multiply x 2.0), z(1.0)
                    const int k = 3
                    if (Greater x 0.0)
                        (Add= y 1.0)
                    else
                        {
                            (x-- y)
                        }
                    while (Greater n 0)
                        {
                            (--x n)
                            continue
                        }
                    do
                        {
                            (= y (Negate y))
                        }
                    while false
                    for
                        var int i = 0
                      condition (Less i k)
                      update (++x i)
                        {
                            if (Equal i 1)
                                break
                        }
                    switch n
                    case 0
                    case 1
                        (= y 0.0)
                        break
                    default
                        ;
                    return (? (Greater x 0.0) y (, z y))
                }
        "#]],
    );
}

// Section 13: materials, let-expressions, calls with named arguments.

#[test]
fn a_material_with_a_let_expression_and_annotations_section_13_8() {
    check(
        "export material m(
    color tint = color(0.5) [[ anno::display_name(\"Tint\") ]],
    uniform texture_2d t = texture_2d(\"a\" \".png\", tex::gamma_srgb)
) [[ anno::author(\"me\") ]]
= let {
    bsdf b = df::diffuse_reflection_bsdf(tint: tint);
    float[3] w = float[](1.0, 2.0, 3.0);
} in material(surface: material_surface(scattering: b), ior: color(w[1]));
",
        expect![[r#"
            @0
            returns material
            annotation anno::author("me")
            parameter color tint = (call color 0.5) [[anno::display_name("Tint")]]
            parameter uniform texture_2d t = (call texture_2d "a.png", tex::gamma_srgb)
            body (let [bsdf b = (call df::diffuse_reflection_bsdf tint: tint)] [float[3] w = (call float[] 1.0, 2.0, 3.0)] (call material surface: (call material_surface scattering: b), ior: (call color ([] w 1))))
        "#]],
    );
}

#[test]
fn structs_enums_constants_typedefs_and_variants() {
    check(
        "mdl 1.4;
struct s { float a = 1.0 [[ anno::hidden() ]]; int[<n>] bad; };
enum e { A, B = A + 2 };
export const float K = 2.0 * 3.0;
typedef float[4] four;
export material v(*) = m(tint: color(1.0));
float g(float[<n>] a) [[ anno::unused() ]] { return a[n - 1]; }
",
        expect![[r#"
            @0
            @9
            field float a = 1.0 [[anno::hidden()]]
            field int[<n>] bad
            @73
            value A
            value B = (Add A 2)
            @98
            const float K = (Multiply 2.0 3.0)
            @132
            typedef float[4]
            @155
            returns material
            body (call m tint: (call color 1.0))
            @199
            returns float
            annotation anno::unused()
            parameter float[<n>] a
            body
                {
                    return ([] a (Subtract n 1))
                }
        "#]],
    );
}

// The source map.

/// The named expression nodes of a tree, which every one lowers to an
/// expression of the same range (parentheses to the expression inside).
const EXPRESSION_KINDS: &[&str] = &[
    "identifier",
    "reserved_identifier",
    "qualified_name",
    "boolean_literal",
    "enum_literal",
    "integer_literal",
    "float_literal",
    "string_literal",
    "concatenated_string",
    "parenthesized_expression",
    "call_expression",
    "member_expression",
    "subscript_expression",
    "update_expression",
    "unary_expression",
    "binary_expression",
    "conditional_expression",
    "assignment_expression",
    "let_expression",
    "cast_expression",
    "comma_expression",
];

/// Whether a node of `kind` under `parent`, in the parent's field
/// `field`, stands where an expression does, not as a name that declares,
/// a callee, a member or a qualifier.
fn is_expression(kind: &str, parent: &str, field: Option<&str>) -> bool {
    // Names and numbers outside expressions: a concatenation's pieces, the
    // version, import paths.
    if !EXPRESSION_KINDS.contains(&kind)
        || matches!(
            parent,
            "concatenated_string"
                | "version_declaration"
                | "qualified_import"
                | "using_declaration"
                | "import_path"
        )
    {
        return false;
    }
    let naming = matches!(
        (parent, field),
        (
            _,
            Some("name" | "member" | "module" | "function" | "type" | "element" | "category")
        ) | ("deferred_size" | "qualified_name" | "qualified_type", _)
    );
    // The callee of a call is an expression only when it is no name.
    let callee_expression = parent == "call_expression"
        && field == Some("function")
        && !matches!(
            kind,
            "identifier" | "reserved_identifier" | "qualified_name"
        );
    !naming || callee_expression
}

/// Checks one file; returns how many expression nodes it checked.
fn check_source_map(text: &str, label: &str) -> usize {
    let (host, file) = host_with(text);
    let tree = mdl_analysis::syntax::parse(text);
    let root = tree.root_node();
    let mut checked = 0;
    for (start, body) in host.bodies(file) {
        // Both ways: each expression's range leads back to an expression
        // of that range.
        for (id, _) in body.exprs.iter() {
            let range = body.source_map.expr_range(id);
            let back = body
                .source_map
                .expr_at(&range)
                .unwrap_or_else(|| panic!("{label}: no expression at {range:?}"));
            assert_eq!(body.source_map.expr_range(back), range, "{label}");
        }
        // Each expression node of the declaration leads to its expression.
        let mut top = root.walk();
        let Some(declaration) = root
            .named_children(&mut top)
            .find(|node| node.start_byte() == start && node.kind() != "comment")
        else {
            continue;
        };
        if declaration.has_error() {
            continue;
        }
        let mut cursor = declaration.walk();
        let mut parents = vec![String::new()];
        'walk: loop {
            let node = cursor.node();
            let parent = parents.last().cloned().unwrap_or_default();
            if is_expression(node.kind(), &parent, cursor.field_name()) {
                let range = node.start_byte() - start..node.end_byte() - start;
                assert!(
                    body.source_map.expr_at(&range).is_some(),
                    "{label}: the {} `{}` at {} was not lowered",
                    node.kind(),
                    &text[node.byte_range()],
                    node.start_byte()
                );
                checked += 1;
            }
            if cursor.goto_first_child() {
                parents.push(node.kind().to_string());
                continue;
            }
            while !cursor.goto_next_sibling() {
                if !cursor.goto_parent() {
                    break 'walk;
                }
                parents.pop();
            }
        }
    }
    checked
}

#[test]
fn the_source_map_leads_both_ways_for_every_expression_of_the_examples() {
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let mut checked = 0;
    for entry in std::fs::read_dir(&examples).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|ext| ext == "mdl") {
            let text = std::fs::read_to_string(&path).unwrap();
            checked += check_source_map(&text, &path.display().to_string());
        }
    }
    assert!(checked > 20, "only {checked} expressions");
}

#[test]
fn the_source_map_leads_both_ways_for_every_expression_of_the_corpus() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/corpus");
    if !corpus.is_dir() {
        assert!(
            std::env::var_os("MDL_REQUIRE_CORPUS").is_none(),
            "MDL_REQUIRE_CORPUS is set but {} is missing",
            corpus.display()
        );
        return;
    }
    let mut pending = vec![corpus];
    let mut checked = 0;
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|ext| ext == "mdl") {
                let text = String::from_utf8_lossy(&std::fs::read(&path).unwrap()).into_owned();
                checked += check_source_map(&text, &path.display().to_string());
            }
        }
    }
    assert!(checked > 10_000, "only {checked} expressions");
}

#[test]
fn an_offset_finds_the_innermost_expression_around_it() {
    let text = "float f(float x) = (x + 1.0) * 2.0;\n";
    let (host, file) = host_with(text);
    let (start, body) = host.bodies(file)[0];
    let at = text.find("1.0").unwrap() - start;
    let id = body.source_map.expr_around(at).unwrap();
    assert_eq!(body.expr_text(id), "1.0");
    // The parentheses lead to the sum inside them.
    let parenthesized = text.find("(x").unwrap()..text.find(") *").unwrap() + 1;
    let sum = body.source_map.expr_at(&parenthesized).unwrap();
    assert_eq!(body.expr_text(sum), "(Add x 1.0)");
}

// Salsa: lowering is per declaration.

#[test]
fn an_edit_inside_one_body_lowers_that_declaration_alone() {
    let text = "mdl 1.4;\nfloat f(float x) { return x * 2.0; }\nfloat g(float y) { return y + 1.0; }\nexport const int K = 3;\n";
    let (mut host, log) = AnalysisHost::logging_executions();
    let file = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/project".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    assert_eq!(host.bodies(file).len(), 4);
    let first = log.take();
    let lowered = |entries: &[String]| {
        entries
            .iter()
            .filter(|entry| entry.starts_with("unit_body("))
            .count()
    };
    assert_eq!(lowered(&first), 4, "{first:#?}");
    host.set_file_text(file, text.replace("x * 2.0", "x * 20.0"));
    let bodies = host.bodies(file);
    assert!(bodies[1].1.pretty().contains("(Multiply x 20.0)"));
    assert!(bodies[2].1.pretty().contains("(Add y 1.0)"));
    let second = log.take();
    assert_eq!(lowered(&second), 1, "{second:#?}");
}

#[test]
fn nesting_beyond_the_bound_lowers_to_missing_without_exhausting_the_stack() {
    let depth = mdl_analysis::hir::body::MAX_DEPTH * 4;
    let text = format!(
        "float f(float x) = {}x{};\n",
        "-(".repeat(depth),
        ")".repeat(depth)
    );
    let result = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            let (host, file) = host_with(&text);
            let bodies = host.bodies(file);
            bodies[0].1.pretty()
        })
        .unwrap()
        .join()
        .unwrap();
    assert!(result.contains("<missing>"));
    assert!(result.starts_with("returns float\nparameter float x\nbody (Negate (Negate"));
}
