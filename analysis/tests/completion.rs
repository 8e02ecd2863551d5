//! Completion by context, on fixtures with a `$0` cursor marker: each test
//! is a snapshot of the ordered candidates (label and kind; a trailing `!`
//! marks a candidate of the expected type, `~` one whose type converts to
//! it).
//! `UPDATE_EXPECT=1 cargo test -p mdl-analysis --test completion` updates
//! the snapshots.

mod common;

use expect_test::{Expect, expect};
use mdl_analysis::ide::SymbolKind;
use mdl_analysis::ide::completion::{Completion, CompletionKind, plain_text};

/// The library beside the fixture, `/lib.mdl`.
const LIBRARY: &str = "mdl 1.4;
import ::anno::*;
export struct pair { float a; int b = 2; };
export enum mode { fast, exact = 3 };
export float helper() [[ anno::display_name(\"Helper\"), anno::description(\"Gives one.\") ]] { return 1.0; }
export int helper(int x) { return x; }
export const float SCALE = 2.0;
export annotation note(string text);
float hidden() { return 0.0; }
";

/// The candidates at `$0` in `/m.mdl`, beside `/lib.mdl` and a package
/// `pkg` (`/pkg/tool.mdl`, `/pkg/sub/deep.mdl`).
fn completions(fixture: &str) -> Vec<Completion> {
    let at = fixture.find("$0").expect("a $0 marker");
    let text = fixture.replace("$0", "");
    let (host, files) = common::host_with(&[
        ("/m.mdl", &text),
        ("/lib.mdl", LIBRARY),
        (
            "/pkg/tool.mdl",
            "mdl 1.4;\nexport float tool() { return 0.0; }\n",
        ),
        ("/pkg/sub/deep.mdl", "mdl 1.4;\nexport int deep = 1;\n"),
    ]);
    host.completions(files[0], at)
}

fn describe(completion: &Completion) -> String {
    let kind = match &completion.kind {
        CompletionKind::Symbol(SymbolKind::Item(kind)) => kind.describe(),
        CompletionKind::Symbol(SymbolKind::Local(_)) => "local",
        CompletionKind::Symbol(SymbolKind::External) => "qualifier",
        CompletionKind::Member => "member",
        CompletionKind::Keyword => "keyword",
        CompletionKind::NamedArgument => "named argument",
        CompletionKind::Package => "package",
        CompletionKind::Module => "module",
        CompletionKind::Snippet => "snippet",
    };
    let mark = match completion.relevance {
        0 => "",
        1 => " ~",
        _ => " !",
    };
    format!("{} ({kind}){mark}", completion.label)
}

/// The candidates one a line; a run of more than three built-in type
/// names of no particular relevance is one line.
fn render(found: &[Completion]) -> String {
    let mut lines: Vec<String> = Vec::new();
    let mut run: Vec<String> = Vec::new();
    let flush = |run: &mut Vec<String>, lines: &mut Vec<String>| {
        if run.len() > 3 {
            lines.push(format!("<{} built-in types>", run.len()));
        } else {
            lines.append(run);
        }
        run.clear();
    };
    for completion in found {
        let is_type = completion.kind == CompletionKind::Keyword
            && completion.relevance == 0
            && is_type_name(&completion.label);
        if is_type {
            run.push(describe(completion));
            continue;
        }
        flush(&mut run, &mut lines);
        lines.push(describe(completion));
    }
    flush(&mut run, &mut lines);
    lines.join("\n") + "\n"
}

fn is_type_name(word: &str) -> bool {
    [
        "bool",
        "int",
        "float",
        "double",
        "color",
        "string",
        "texture_",
        "light_profile",
        "bsdf",
        "edf",
        "vdf",
        "material",
    ]
    .iter()
    .any(|prefix| word.starts_with(prefix))
}

fn check(fixture: &str, expected: Expect) {
    expected.assert_eq(&render(&completions(fixture)));
}

fn labels(fixture: &str) -> Vec<String> {
    completions(fixture).into_iter().map(|c| c.label).collect()
}

// Section 15.1: import paths.

#[test]
fn import_at_the_root_packages_and_modules_standard_included() {
    check(
        "mdl 1.4;\nimport ::$0\n",
        expect![[r#"
             nvidia (package)
             pkg (package)
             anno (module)
             debug (module)
             df (module)
             lib (module)
             limits (module)
             math (module)
             state (module)
             std (module)
             tex (module)
        "#]],
    );
}

#[test]
fn import_in_a_package() {
    check(
        "mdl 1.4;\nimport ::pkg::$0\n",
        expect![[r#"
             sub (package)
             tool (module)
        "#]],
    );
    // A weak relative path and a partly typed name.
    check(
        "mdl 1.4;\nimport pkg::su$0\n",
        expect![[r#"
             sub (package)
             tool (module)
        "#]],
    );
}

#[test]
fn import_relative_to_the_current_package_section_15_1() {
    let text = "mdl 1.4;\nimport .::\nimport ..::\n";
    let (host, files) = common::host_with(&[
        ("/a/b/m.mdl", text),
        ("/a/b/near.mdl", "mdl 1.4;\n"),
        ("/a/b/c/far.mdl", "mdl 1.4;\n"),
        ("/a/up.mdl", "mdl 1.4;\n"),
    ]);
    let current = text.find(".::\n").unwrap() + 3;
    expect![[r#"
        c (package)
        near (module)
    "#]]
    .assert_eq(&render(&host.completions(files[0], current)));
    let parent = text.find("..::\n").unwrap() + 4;
    expect![[r#"
        b (package)
        up (module)
    "#]]
    .assert_eq(&render(&host.completions(files[0], parent)));
}

#[test]
fn import_after_a_module_its_exports_and_the_wildcard() {
    check(
        "mdl 1.4;\nimport ::lib::$0\n",
        expect![[r#"
             SCALE (constant)
             exact (enum value)
             fast (enum value)
             helper (function)
             mode (enum type)
             note (annotation)
             pair (struct type)
             * (keyword)
        "#]],
    );
    // The second of several imports, of a standard module.
    let found = labels("mdl 1.4;\nimport ::lib::*, ::df::$0\n");
    assert!(
        found.contains(&"diffuse_reflection_bsdf".to_string()),
        "{found:?}"
    );
    assert!(found.contains(&"*".to_string()), "{found:?}");
}

#[test]
fn using_paths_then_import_then_names() {
    check(
        "mdl 1.4;\nusing ::pkg::$0\n",
        expect![[r#"
             sub (package)
             tool (module)
        "#]],
    );
    check(
        "mdl 1.4;\nusing ::lib $0\n",
        expect![[r#"
             import (keyword)
        "#]],
    );
    check(
        "mdl 1.4;\nusing ::lib import $0\n",
        expect![[r#"
             SCALE (constant)
             exact (enum value)
             fast (enum value)
             helper (function)
             mode (enum type)
             note (annotation)
             pair (struct type)
             * (keyword)
        "#]],
    );
}

// Members and module members.

#[test]
fn after_a_module_qualifier_its_exports() {
    check(
        "mdl 1.4;\nimport ::lib::*;\nfloat f() { return lib::$0; }\n",
        expect![[r#"
            SCALE (constant) !
            helper (function) !
            exact (enum value) ~
            fast (enum value) ~
            mode (enum type)
            pair (struct type)
        "#]],
    );
    // The standard modules too, and a partly typed name.
    let found = labels(
        "mdl 1.4;\nimport ::df::*;\nexport material m() = material(surface: material_surface(scattering: df::diff$0));\n",
    );
    assert!(
        found.contains(&"diffuse_reflection_bsdf".to_string()),
        "{found:?}"
    );
}

#[test]
fn after_a_dot_the_members_of_the_type() {
    check(
        "mdl 1.4;\nimport ::lib::*;\nfloat f(lib::pair p) { return p.$0a; }\n",
        expect![[r#"
            a (member) !
            b (member) ~
        "#]],
    );
    check(
        "mdl 1.4;\nfloat f(float3 v) { return v.$0x; }\n",
        expect![[r#"
            x (member) !
            y (member) !
            z (member) !
        "#]],
    );
    let found =
        labels("mdl 1.4;\nexport material m(material base) = material(surface: base.$0surface);\n");
    assert!(
        found.contains(&"thin_walled".to_string()) && found.contains(&"geometry".to_string()),
        "{found:?}"
    );
}

#[test]
fn members_of_a_name_ending_in_a_digit_but_not_of_a_number() {
    let found = labels("mdl 1.4;\nfloat f(float2 v2) { return v2.$0x; }\n");
    assert_eq!(found, ["x", "y"]);
    let found = labels("mdl 1.4;\nfloat f(float2 v2) { return 1.$0; }\n");
    assert!(!found.contains(&"x".to_string()), "{found:?}");
}

#[test]
fn a_function_is_not_offered_in_its_own_body_section_12() {
    let found = labels("mdl 1.4;\nfloat f(float x) { return $0; }\n");
    assert!(!found.contains(&"f".to_string()), "{found:?}");
    // Another overload of the name may be called.
    let found =
        labels("mdl 1.4;\nfloat f(int n) { return 1.0; }\nfloat f(float x) { return $0; }\n");
    assert!(found.contains(&"f".to_string()), "{found:?}");
}

#[test]
fn enum_values_qualified_and_unqualified_section_9() {
    let found = labels("mdl 1.4;\nimport ::lib::*;\nint f() { return lib::$0; }\n");
    assert!(
        found.contains(&"fast".to_string()) && found.contains(&"exact".to_string()),
        "{found:?}"
    );
    let found = labels("mdl 1.4;\nusing ::lib import *;\nint f() { return $0; }\n");
    assert!(
        found.contains(&"fast".to_string()) && found.contains(&"exact".to_string()),
        "{found:?}"
    );
    let found = labels("mdl 1.4;\nenum e { one, two };\nint f() { return $0; }\n");
    assert!(
        found.contains(&"one".to_string()) && found.contains(&"two".to_string()),
        "{found:?}"
    );
}

// Section 14: annotations.

#[test]
fn inside_an_annotation_block_the_annotations_in_scope() {
    check(
        "mdl 1.4;\nimport ::anno::*;\nannotation mine();\nexport float f() [[ $0 ]] { return 1.0; }\n",
        expect![[r#"
             mine (annotation)
             anno::author (annotation)
             anno::contributor (annotation)
             anno::copyright_notice (annotation)
             anno::created (annotation)
             anno::dependency (annotation)
             anno::deprecated (annotation)
             anno::description (annotation)
             anno::display_name (annotation)
             anno::enable_if (annotation)
             anno::hard_range (annotation)
             anno::hidden (annotation)
             anno::in_group (annotation)
             anno::key_words (annotation)
             anno::modified (annotation)
             anno::noinline (annotation)
             anno::soft_range (annotation)
             anno::thumbnail (annotation)
             anno::ui_order (annotation)
             anno::unused (annotation)
             anno::usage (annotation)
             anno::version (annotation)
             anno::version_number (annotation)
        "#]],
    );
    let found =
        labels("mdl 1.4;\nimport ::anno::*;\nexport float f() [[ anno::$0 ]] { return 1.0; }\n");
    assert!(found.contains(&"display_name".to_string()), "{found:?}");
    assert!(!found.contains(&"soft_range_helper".to_string()));
    // Only annotations: no functions of the module.
    let found =
        labels("mdl 1.4;\nimport ::lib::*;\nexport float f() [[ lib::$0 ]] { return 1.0; }\n");
    assert_eq!(found, ["note"]);
    // The arguments of a half-typed annotation: its parameters' names.
    let found = labels(
        "mdl 1.4;\nimport ::anno::*;\nexport float f() [[ anno::display_name($0 ]] { return 1.0; }\n",
    );
    assert_eq!(found[..2], ["name:", "string"], "{found:?}");
    // Inside an annotation's arguments: an expression.
    let found = labels(
        "mdl 1.4;\nimport ::anno::*;\nexport float f(float x [[ anno::hard_range($0) ]]) { return x; }\n",
    );
    assert!(
        found.contains(&"min:".to_string()) && found.contains(&"true".to_string()),
        "{found:?}"
    );
}

// Section 12.4: named arguments of the overloads that still match.

#[test]
fn inside_a_call_the_parameters_not_set_yet_as_named_arguments() {
    let found = labels(
        "mdl 1.4;\nfloat mix(float a, float b, float t = 0.5) { return a + b * t; }\nfloat f() { return mix(a: 1.0, $0); }\n",
    );
    assert_eq!(&found[..2], ["b:", "t:"], "{found:?}");
    assert!(!found.contains(&"a:".to_string()));
}

#[test]
fn named_arguments_of_the_overloads_that_still_match_section_12_4() {
    let overloads = "mdl 1.4;\nfloat g(float x, float scale = 1.0) { return x * scale; }\nfloat g(string s, int count = 1) { return 0.0; }\n";
    check(
        &format!("{overloads}float f() {{ return g(1.0, $0); }}\n"),
        expect![[r#"
            scale: (named argument)
            g (function) !
            float (keyword) !
            true (keyword) ~
            false (keyword) ~
            bool (keyword) ~
            int (keyword) ~
            <31 built-in types>
        "#]],
    );
    check(
        &format!("{overloads}float f() {{ return g(\"a\", $0); }}\n"),
        expect![[r#"
            count: (named argument)
            int (keyword) !
            true (keyword) ~
            false (keyword) ~
            bool (keyword) ~
            g (function)
            <32 built-in types>
        "#]],
    );
    // A named argument narrows the overloads too.
    let found = labels(&format!(
        "{overloads}float f() {{ return g(count: 2, $0); }}\n"
    ));
    assert_eq!(found[0], "s:", "{found:?}");
    assert!(!found.contains(&"scale:".to_string()) && !found.contains(&"count:".to_string()));
}

// Section 5.6 and 11: keywords by context.

#[test]
fn keywords_at_module_level_with_the_snippets() {
    check(
        "mdl 1.4;\nimport ::lib::*;\n$0\n",
        expect![[r#"
             export material (snippet)
             export function (snippet)
             export (keyword)
             import (keyword)
             using (keyword)
             material (keyword)
             struct (keyword)
             enum (keyword)
             typedef (keyword)
             annotation (keyword)
             const (keyword)
             lib (qualifier)
             <34 built-in types>
        "#]],
    );
    check(
        "mdl 1.4;\nexport $0\n",
        expect![[r#"
             import (keyword)
             using (keyword)
             material (keyword)
             struct (keyword)
             enum (keyword)
             typedef (keyword)
             annotation (keyword)
             const (keyword)
             <34 built-in types>
        "#]],
    );
}

#[test]
fn comments_before_the_cursor_leave_the_context() {
    let found = labels("mdl 1.4;\n// a comment\n/* another */ $0\n");
    assert!(found.contains(&"export".to_string()), "{found:?}");
    let found = labels("mdl 1.4;\nfloat f() {\n    // why\n    $0\n}\n");
    assert!(found.contains(&"return".to_string()), "{found:?}");
}

#[test]
fn keywords_of_statements_in_a_body() {
    check(
        "mdl 1.4;\nfloat f(float width) {\n    float y = 1.0;\n    $0\n}\n",
        expect![[r#"
            if (keyword)
            for (keyword)
            while (keyword)
            do (keyword)
            switch (keyword)
            return (keyword)
            break (keyword)
            continue (keyword)
            y (local)
            width (local)
            <34 built-in types>
        "#]],
    );
}

#[test]
fn else_after_an_if_without_one_section_11_3() {
    let found =
        labels("mdl 1.4;\nint f(bool b) {\n    if (b) { return 1; }\n    $0\n    return 0;\n}\n");
    assert_eq!(found[..2], ["else", "if"], "{found:?}");
    let found =
        labels("mdl 1.4;\nint f(bool b) {\n    if (b) return 1;\n    $0\n    return 0;\n}\n");
    assert_eq!(found[0], "else", "{found:?}");
    // Not after an if that has its else, nor after another statement.
    let found = labels(
        "mdl 1.4;\nint f(bool b) {\n    if (b) { return 1; } else { return 2; }\n    $0\n}\n",
    );
    assert!(!found.contains(&"else".to_string()), "{found:?}");
    let found = labels("mdl 1.4;\nint f(bool b) {\n    int n = 1;\n    $0\n    return n;\n}\n");
    assert!(!found.contains(&"else".to_string()), "{found:?}");
}

#[test]
fn members_of_the_expected_type_first() {
    check(
        "mdl 1.4;\nimport ::lib::*;\nint f(lib::pair p) {\n    int n = p.$0;\n    return n;\n}\n",
        expect![[r#"
            b (member) !
            a (member)
        "#]],
    );
}

#[test]
fn in_a_switch_body_case_and_default_section_11_6() {
    let switch =
        "mdl 1.4;\nint f(int n) {\n    switch (n) {\n        $0\n    }\n    return n;\n}\n";
    let found = labels(switch);
    assert_eq!(found[..3], ["case", "default", "if"], "{found:?}");
    // After a label, a statement; after `case`, an expression.
    let found = labels(&switch.replace("$0", "case 1: $0"));
    assert_eq!(found[..3], ["case", "default", "if"], "{found:?}");
    let found = labels(&switch.replace("$0", "case $0"));
    assert!(
        !found.contains(&"if".to_string()) && found.contains(&"n".to_string()),
        "{found:?}"
    );
    // Not in a block inside a case.
    let found = labels(&switch.replace("$0", "case 1: { $0 }"));
    assert_eq!(found[0], "if", "{found:?}");
}

#[test]
fn in_an_expression_no_statement_keywords() {
    check(
        "mdl 1.4;\nfloat f(float width) {\n    int n = 2;\n    return $0;\n}\n",
        expect![[r#"
            width (local) !
            float (keyword) !
            n (local) ~
            true (keyword) ~
            false (keyword) ~
            bool (keyword) ~
            int (keyword) ~
            <31 built-in types>
        "#]],
    );
    // `let` in a material's body.
    let found = labels("mdl 1.4;\nexport material m() = $0;\n");
    assert!(found.contains(&"let".to_string()), "{found:?}");
    assert!(!found.contains(&"return".to_string()), "{found:?}");
    let found = labels("mdl 1.4;\nfloat f() { return $0; }\n");
    assert!(!found.contains(&"let".to_string()), "{found:?}");
}

#[test]
fn in_a_parameter_list_the_qualifiers_and_types() {
    check(
        "mdl 1.4;\nstruct s { int i; };\nexport material m($0) = material();\n",
        expect![[r#"
             uniform (keyword)
             varying (keyword)
             s (struct type)
             <34 built-in types>
        "#]],
    );
    // A qualified type.
    let found = labels("mdl 1.4;\nimport ::lib::*;\nexport material m(lib::$0) = material();\n");
    assert_eq!(found, ["mode", "pair"]);
    // A parameter's default is an expression.
    let found = labels("mdl 1.4;\nexport material m(float a = $0) = material();\n");
    assert!(
        found.contains(&"true".to_string()) && !found.contains(&"uniform".to_string()),
        "{found:?}"
    );
}

// Expected types first (6.7.2, 12.4).

#[test]
fn candidates_of_the_expected_type_first() {
    // A typed variable's initializer.
    check(
        "mdl 1.4;\nimport ::lib::*;\nfloat f(int count, string s, float w) {\n    float y = $0;\n    return y;\n}\n",
        expect![[r#"
            y (local) !
            w (local) !
            float (keyword) !
            count (local) ~
            true (keyword) ~
            false (keyword) ~
            bool (keyword) ~
            int (keyword) ~
            s (local)
            lib (qualifier)
            <31 built-in types>
        "#]],
    );
}

#[test]
fn enum_values_of_the_expected_enum_first_section_9() {
    check(
        "mdl 1.4;\nimport ::lib::*;\nint f() {\n    lib::mode m = lib::$0;\n    return 0;\n}\n",
        expect![[r#"
            exact (enum value) !
            fast (enum value) !
            SCALE (constant)
            helper (function)
            mode (enum type)
            pair (struct type)
        "#]],
    );
}

#[test]
fn expected_type_of_a_return_an_assignment_and_an_argument() {
    // The first values (named arguments come before them).
    let first = |fixture: &str| {
        labels(fixture)
            .into_iter()
            .filter(|label| !label.ends_with(':'))
            .take(3)
            .collect::<Vec<_>>()
    };
    // `return` in a function returning string.
    assert_eq!(
        first("mdl 1.4;\nstring f(int n, string s) {\n    return $0;\n}\n")[0],
        "s"
    );
    // The right side of an assignment to a bool.
    assert_eq!(
        first(
            "mdl 1.4;\nint f(int n, bool b) {\n    bool c = false;\n    c = $0;\n    return n;\n}\n"
        )[..2],
        ["c", "b"]
    );
    // A named argument of a constructor: `scattering:` is a bsdf.
    let found = completions(
        "mdl 1.4;\nimport ::df::*;\nexport material m() = material(surface: material_surface(scattering: df::$0));\n",
    );
    assert!(found[0].relevance == 2, "{:?}", &found[..3]);
    assert!(
        found
            .iter()
            .take_while(|c| c.relevance == 2)
            .any(|c| c.label == "diffuse_reflection_bsdf")
    );
    // A positional argument of a unique callee.
    assert_eq!(
        first(
            "mdl 1.4;\nfloat g(int k) { return 1.0; }\nfloat f(float x, int n) { return g($0); }\n"
        )[0],
        "n"
    );
}

// Snippets (LSP syntax) and their plain text.

#[test]
fn snippets_and_their_plain_text() {
    let found = completions("mdl 1.4;\n$0\n");
    let material = found
        .iter()
        .find(|c| c.kind == CompletionKind::Snippet && c.label == "export material")
        .expect("a material snippet");
    let body = material.insert_text.as_deref().expect("a snippet body");
    expect![[r#"
        export material name() = material(
            surface: material_surface(
                scattering: df::diffuse_reflection_bsdf()
            )
        );"#]]
    .assert_eq(&plain_text(body));
    let function = found
        .iter()
        .find(|c| c.kind == CompletionKind::Snippet && c.label == "export function")
        .expect("a function snippet");
    expect![[r#"
        export float name() {
            return 0.0;
        }"#]]
    .assert_eq(&plain_text(function.insert_text.as_deref().unwrap()));
}

#[test]
fn the_snippets_plain_text_is_valid_mdl() {
    for snippet in mdl_analysis::ide::completion::SNIPPETS {
        let module = format!("mdl 1.4;\nimport ::df::*;\n{}\n", plain_text(snippet.2));
        let found = common::check(&module);
        assert!(found.is_empty(), "{module}\n{found:?}");
    }
}

// completionItem/resolve.

#[test]
fn resolve_gives_the_signature_and_the_annotations() {
    let (host, files) = common::host_with(&[
        (
            "/m.mdl",
            "mdl 1.4;\nimport ::lib::*;\nfloat f() { return lib::; }\n",
        ),
        ("/lib.mdl", LIBRARY),
    ]);
    let at = host.file_text(files[0]).find("lib::;").unwrap() + 5;
    let helper = host
        .completions(files[0], at)
        .into_iter()
        .find(|c| c.label == "helper")
        .expect("helper");
    let declaration = helper.declaration.expect("helper carries its declaration");
    assert_eq!(
        (
            declaration.module.as_str(),
            declaration.name.as_str(),
            declaration.overload
        ),
        ("::lib", "helper", 0)
    );
    let details = host.resolve_completion(&declaration).expect("details");
    expect![[r#"
        float helper() (+1 overloads)
        ---
        **Helper**

        Gives one.
    "#]]
    .assert_eq(&format!(
        "{}\n---\n{}\n",
        details.detail.unwrap_or_default(),
        details.documentation.unwrap_or_default()
    ));
}

// Robustness: any offset of any module is answered, without a panic.

const EVERY_CONTEXT: &str = "mdl 1.4;
import ::anno::*, ::df::*;
using ::lib import pair, helper;
import .::pkg::tool::*;
/* a comment with \"quotes\" and ( [[ { */
export annotation marker(string why = \"a ]] b\");
export struct s { float a = 1.0; int b; } [[ anno::description(\"s\") ]];
export enum e { one = 1, two };
export typedef float[3] triple;
export const float K = 2.0 * 3.0;
export float f(uniform float x = 1.0, s v = s(), float[<n>] list = float[](1.0)) [[ anno::hidden() ]] {
    float y = x + v.a;
    for (int i = 0; i < 3; ++i) { y += list[i]; }
    switch (v.b) { case 1: y = -y; break; default: break; }
    do { y *= 0.5; } while (y > 1.0);
    return y > 0.0 ? y : helper(); // done
}
export material m(color tint = color(0.5)) = let {
    bsdf b = df::diffuse_reflection_bsdf(tint: tint);
} in material(surface: material_surface(scattering: b), geometry: material_geometry());
";

#[test]
fn every_offset_of_every_context_is_answered() {
    let (host, files) = common::host_with(&[
        ("/m.mdl", EVERY_CONTEXT),
        ("/lib.mdl", LIBRARY),
        (
            "/pkg/tool.mdl",
            "mdl 1.4;\nexport float tool() { return 0.0; }\n",
        ),
    ]);
    for offset in 0..=EVERY_CONTEXT.len() {
        if EVERY_CONTEXT.is_char_boundary(offset) {
            host.completions(files[0], offset);
        }
    }
    // A half-typed text, cut at every offset.
    for end in (0..=EVERY_CONTEXT.len()).step_by(7) {
        let (host, files) = common::host_with(&[("/m.mdl", &EVERY_CONTEXT[..end])]);
        host.completions(files[0], end);
    }
}

#[test]
fn every_offset_of_the_corpus_examples_is_answered() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared/corpus/mdl-sdk-2019/nvidia/sdk_examples");
    let Ok(entries) = std::fs::read_dir(&root) else {
        return;
    };
    for entry in entries.flatten() {
        let Ok(text) = std::fs::read_to_string(entry.path()) else {
            continue;
        };
        let (host, files) = common::host_with(&[("/nvidia/sdk_examples/m.mdl", &text)]);
        for offset in (0..=text.len()).step_by(5) {
            if text.is_char_boundary(offset) {
                host.completions(files[0], offset);
            }
        }
    }
}

/// An archive (Appendix C) of those entries, built in memory.
fn archive(entries: &[(&str, &str)]) -> Vec<u8> {
    use std::io::Write;
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    for (name, contents) in entries {
        zip.start_file(*name, zip::write::SimpleFileOptions::default())
            .unwrap();
        zip.write_all(contents.as_bytes()).unwrap();
    }
    let mut bytes = mdl_analysis::archive::MARKER.to_vec();
    bytes.extend(zip.finish().unwrap().into_inner());
    bytes
}

#[test]
fn import_paths_into_an_archive_on_the_search_paths_appendix_c() {
    let bytes = archive(&[
        (
            "MANIFEST",
            "mdl=\"1.4\"\nversion=\"1.0.0\"\nmodule=\"::arch\"\nmodule=\"::arch::inner\"\n",
        ),
        (
            "arch.mdl",
            "mdl 1.4;\nexport float lead() { return 1.0; }\n",
        ),
        (
            "arch/inner.mdl",
            "mdl 1.4;\nexport float deep() { return 2.0; }\n",
        ),
    ]);
    let mut host = mdl_analysis::AnalysisHost::new();
    let listing = host
        .open_archive(0, "arch.mdr", &bytes)
        .expect("the archive opens");
    let mut files: std::collections::BTreeMap<String, mdl_analysis::FileId> =
        listing.modules.iter().cloned().collect();
    let text = "mdl 1.4;\nimport ::arch::\n";
    let user = host.add_file(text.to_string());
    files.insert("/user.mdl".to_string(), user);
    host.set_search_roots(vec![("/root".to_string(), files)]);
    expect![[r#"
        lead (function)
        * (keyword)
        inner (module)
    "#]]
    .assert_eq(&render(&host.completions(user, text.len() - 1)));
    let at_root = host.completions(user, text.len() - 2);
    assert!(at_root.is_empty(), "`::arch:` is no path yet: {at_root:?}");
    let text = "mdl 1.4;\nimport ::\n";
    host.set_file_text(user, text.to_string());
    let found: Vec<String> = host
        .completions(user, text.len() - 1)
        .into_iter()
        .filter(|c| matches!(c.kind, CompletionKind::Package | CompletionKind::Module))
        .map(|c| format!("{} {:?}", c.label, c.kind))
        .collect();
    assert!(
        found.contains(&"arch Package".to_string()) && found.contains(&"arch Module".to_string()),
        "{found:?}"
    );
}
