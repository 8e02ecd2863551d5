//! The formatter (`docs/formatting.md`): each style rule as input and exact
//! output; and over every module of the repository and of the shared
//! corpus, idempotence, the comments kept and the code unchanged.

use std::ops::Range;
use std::path::{Path, PathBuf};

use mdl_analysis::format::{format, format_edits};

fn fmt(text: &str) -> String {
    format(text).unwrap_or_else(|error| panic!("{error}\n{text}"))
}

/// `input` formats to `expected`, which is its own format.
#[track_caller]
fn formats(input: &str, expected: &str) {
    assert_eq!(fmt(input), expected, "input:\n{input}");
    assert_eq!(fmt(expected), expected, "not idempotent");
}

// Indentation.

#[test]
fn bodies_are_indented_four_spaces_per_level() {
    formats(
        "float f(float x) {\nif (x > 0) {\nreturn x;\n}\nreturn 0;\n}\n",
        "float f(float x) {\n    if (x > 0) {\n        return x;\n    }\n    return 0;\n}\n",
    );
    formats(
        "struct s {\n  float a;\n\tint b;\n};\nenum e {\n  one,\n        two\n};\n",
        "struct s {\n    float a;\n    int b;\n};\nenum e {\n    one,\n    two\n};\n",
    );
}

#[test]
fn a_brace_on_its_own_line_stays_at_its_statement() {
    formats(
        "float f()\n    {\n  if (true)\n      {\n  return 1;\n   }\n  return 0;\n}\n",
        "float f()\n{\n    if (true)\n    {\n        return 1;\n    }\n    return 0;\n}\n",
    );
}

#[test]
fn switch_cases_are_indented_in_the_switch_and_their_statements_under_them() {
    formats(
        "int f(int x) {\nswitch (x) {\ncase 0:\nreturn 1;\ncase 1: {\nreturn 2;\n}\ndefault:\nbreak;\n}\nreturn 0;\n}\n",
        "int f(int x) {\n    switch (x) {\n        case 0:\n            return 1;\n        case 1: {\n            return 2;\n        }\n        default:\n            break;\n    }\n    return 0;\n}\n",
    );
}

#[test]
fn continuation_lines_inside_brackets_are_one_level_deeper() {
    formats(
        "float f() {\nreturn g(1,\n2,\n3);\n}\n",
        "float f() {\n    return g(1,\n        2,\n        3);\n}\n",
    );
    // Several brackets opened on one line indent once; a line that starts
    // with a closing bracket dedents to the opener's line.
    formats(
        "float f() {\nreturn g(h(\n1\n),\n2\n    );\n}\n",
        "float f() {\n    return g(h(\n        1\n    ),\n        2\n    );\n}\n",
    );
    formats("float x = a[\n1];\n", "float x = a[\n    1];\n");
}

#[test]
fn statements_broken_without_brackets_continue_one_level_deeper() {
    formats(
        "float f() {\nfloat x = 1 +\n2;\nreturn x\n? 1\n: 2;\n}\n",
        "float f() {\n    float x = 1 +\n        2;\n    return x\n        ? 1\n        : 2;\n}\n",
    );
    formats(
        "float f(bool b) {\nif (b)\nreturn 1;\nelse\nreturn 2;\n}\n",
        "float f(bool b) {\n    if (b)\n        return 1;\n    else\n        return 2;\n}\n",
    );
}

#[test]
fn material_bodies_and_let_blocks() {
    formats(
        "export material m(color c = color(1))\n  = let {\n  bsdf b = df::diffuse_reflection_bsdf(tint: c);\n  }\n  in material(\nsurface: material_surface(\nscattering: b\n)\n);\n",
        "export material m(color c = color(1))\n= let {\n    bsdf b = df::diffuse_reflection_bsdf(tint: c);\n}\nin material(\n    surface: material_surface(\n        scattering: b\n    )\n);\n",
    );
    formats(
        "export material m() =\nmaterial(\nsurface: material_surface()\n);\n",
        "export material m() =\n    material(\n        surface: material_surface()\n    );\n",
    );
}

#[test]
fn annotation_blocks_on_their_own_line() {
    formats(
        "export float f(\nfloat a = 1.0\n[[\nanno::description(\"a\"),\nanno::hard_range(0.0, 1.0)\n]]\n)\n[[\nanno::author(\"x\")\n]]\n{\nreturn a;\n}\n",
        "export float f(\n    float a = 1.0\n    [[\n        anno::description(\"a\"),\n        anno::hard_range(0.0, 1.0)\n    ]]\n)\n[[\n    anno::author(\"x\")\n]]\n{\n    return a;\n}\n",
    );
    formats(
        "enum e {\none\n[[ anno::description(\"1\") ]],\ntwo\n};\n",
        "enum e {\n    one\n        [[ anno::description(\"1\") ]],\n    two\n};\n",
    );
}

// Line breaks and blank lines.

#[test]
fn blank_lines_collapse_and_never_follow_an_opening_brace() {
    formats(
        "\n\nmdl 1.4;\n\n\n\nimport ::df::*;\nfloat f() {\n\n  return 1;\n\n}\n\n\n",
        "mdl 1.4;\n\nimport ::df::*;\nfloat f() {\n    return 1;\n}\n",
    );
}

#[test]
fn no_blank_line_separates_a_statement_from_its_brace_or_else() {
    formats(
        "float f(bool b) {\nif (b)\n\n{\nreturn 1;\n}\n\nelse\n\n{\nreturn 2;\n}\ndo {\n}\n\nwhile (b);\n}\n",
        "float f(bool b) {\n    if (b)\n    {\n        return 1;\n    }\n    else\n    {\n        return 2;\n    }\n    do {\n    }\n    while (b);\n}\n",
    );
}

#[test]
fn no_blank_line_separates_a_material_from_its_body_or_a_parameter_from_its_annotations() {
    formats(
        "export material m(\nfloat a\n\n[[ anno::unused() ]]\n)\n\n= let {\nfloat b = a;\n}\n\nin material();\n",
        "export material m(\n    float a\n    [[ anno::unused() ]]\n)\n= let {\n    float b = a;\n}\nin material();\n",
    );
}

#[test]
fn a_block_statement_keeps_the_blank_line_before_it() {
    formats(
        "float f() {\nfloat a = 1;\n\n{\nfloat b = a;\n}\nreturn a;\n}\n",
        "float f() {\n    float a = 1;\n\n    {\n        float b = a;\n    }\n    return a;\n}\n",
    );
}

#[test]
fn trailing_whitespace_goes_and_one_newline_ends_the_file() {
    formats(
        "mdl 1.4;   \t\nimport ::df::*;  ",
        "mdl 1.4;\nimport ::df::*;\n",
    );
    formats("", "");
    formats("\n\n  \n", "");
}

#[test]
fn the_authors_line_breaks_are_kept() {
    formats(
        "float f() { return 1; }\nfloat g(float a,\nfloat b) { float x = a; return x; }\n",
        "float f() { return 1; }\nfloat g(float a,\n    float b) { float x = a; return x; }\n",
    );
}

#[test]
fn crlf_files_stay_crlf() {
    let input = "mdl 1.4;\r\n\r\n\r\nfloat f() {\r\nreturn 1;  \r\n}\r\n// note \r\n";
    formats(
        input,
        "mdl 1.4;\r\n\r\nfloat f() {\r\n    return 1;\r\n}\r\n// note\r\n",
    );
    assert!(!fmt("mdl 1.4;\nfloat x = 1;\n").contains('\r'));
}

// Spacing within a line.

#[test]
fn operators_get_one_space_around_them() {
    formats(
        "float f(float a,float b) {\nfloat x=a*b+-a;\nx+=a<<2;\nbool c=a>b&&!(b<=a)||a!=b;\nreturn c?x:a%b;\n}\n",
        "float f(float a, float b) {\n    float x = a * b + -a;\n    x += a << 2;\n    bool c = a > b && !(b <= a) || a != b;\n    return c ? x : a % b;\n}\n",
    );
}

#[test]
fn no_space_inside_brackets_or_before_separators() {
    formats(
        "float f( float a , float b ) {\nfloat[ 3 ] v = float[ 3 ]( a , b , 0 ) ;\nreturn v [ 0 ] ;\n}\n",
        "float f(float a, float b) {\n    float[3] v = float[3](a, b, 0);\n    return v[0];\n}\n",
    );
}

#[test]
fn names_members_calls_and_unary_operators_are_tight() {
    formats(
        "import :: df :: * ;\nusing .:: m import x;\nfloat f(float3 p) {\nint i = 0;\ni ++;\n-- i;\nreturn - p . x + math :: sin (p . y) + - -i;\n}\n",
        "import ::df::*;\nusing .::m import x;\nfloat f(float3 p) {\n    int i = 0;\n    i++;\n    --i;\n    return -p.x + math::sin(p.y) + - -i;\n}\n",
    );
}

#[test]
fn keywords_are_followed_by_one_space() {
    formats(
        "int f(int n) {\nint s = 0;\nfor(int i=0;i<n;++i){s+=i;}\nwhile(s>10)  s-=1;\ndo{s++;}while(s<3);\nswitch(s){default:break;}\nif(s==1){return(s);}else{return s;}\n}\n",
        "int f(int n) {\n    int s = 0;\n    for (int i = 0; i < n; ++i) { s += i; }\n    while (s > 10) s -= 1;\n    do { s++; } while (s < 3);\n    switch (s) { default: break; }\n    if (s == 1) { return (s); } else { return s; }\n}\n",
    );
    formats(
        "int f() {\nfor ( ; ; ) {}\nreturn ;\n}\n",
        "int f() {\n    for (;;) {}\n    return;\n}\n",
    );
}

#[test]
fn annotation_blocks_have_one_space_inside_their_brackets() {
    formats(
        "module [[anno::author( \"a\" ),anno::version(1,0,0)]];\nfloat x = 1.0[[anno::unused()]];\n",
        "module [[ anno::author(\"a\"), anno::version(1, 0, 0) ]];\nfloat x = 1.0 [[ anno::unused() ]];\n",
    );
}

#[test]
fn named_arguments_casts_and_deferred_sizes() {
    formats(
        "float f(int[ < n > ] a) { return g(x : 1, y :2) + cast < float > (a[0]); }\n",
        "float f(int[<n>] a) { return g(x: 1, y: 2) + cast<float>(a[0]); }\n",
    );
}

#[test]
fn newer_syntax_and_nested_statements() {
    formats(
        r#"mdl 1.8;
import ::df::*, ..::..::up::x , .::here::* ;
using ::'uni mod' import  a,b;
export annotation my_anno( int a , string b = "x" )[[anno::unused()]];
export struct s in ::cat [[ anno::unused() ]] { int a = 1; float b [[anno::unused()]]; };
declarative struct d { int x; };
export material mv(*) [[anno::unused()]] = m ( a : 1 );
int f(int x, int[<n>] arr) {
    int y = x++ + ++x - -x + - -x - (-x) + !-x;
    y = cast<int>(1.0) + int[2](1,2)[0] + arr[ n-1 ];
    auto z = x>0 ? 1 : y=2;
    if (x) // trailing
    {
        y = 1;
    }
    else // c
        if (y) y = 2;
    else
    {
    }
    switch (x)
    {
    // comment before case
    case 1: y = 1; break;
    case 2:
    {
        y = 2;
    }
    // before default
    default:
    }
    while (true) { break; }
    do y--; while (y > 0);
    for (int i=0,j=1; i<j; i++, j--) continue;
    return let float q = 1.0; in int(q);
}
float g() = let { float a = 1; float b = 2; } in a + b;
string s2 = "a" "b"
    "c";
float h(
    // leading comment
    float a,  /* inline */  float b
    // last comment
) { return a /* mid */ + b; }
"#,
        r#"mdl 1.8;
import ::df::*, ..::..::up::x, .::here::*;
using ::'uni mod' import a, b;
export annotation my_anno(int a, string b = "x") [[ anno::unused() ]];
export struct s in ::cat [[ anno::unused() ]] { int a = 1; float b [[ anno::unused() ]]; };
declarative struct d { int x; };
export material mv(*) [[ anno::unused() ]] = m(a: 1);
int f(int x, int[<n>] arr) {
    int y = x++ + ++x - -x + - -x - (-x) + !-x;
    y = cast<int>(1.0) + int[2](1, 2)[0] + arr[n - 1];
    auto z = x > 0 ? 1 : y = 2;
    if (x) // trailing
    {
        y = 1;
    }
    else // c
        if (y) y = 2;
        else
        {
        }
    switch (x)
    {
        // comment before case
        case 1: y = 1; break;
        case 2:
        {
            y = 2;
        }
        // before default
        default:
    }
    while (true) { break; }
    do y--; while (y > 0);
    for (int i = 0, j = 1; i < j; i++, j--) continue;
    return let float q = 1.0; in int(q);
}
float g() = let { float a = 1; float b = 2; } in a + b;
string s2 = "a" "b"
    "c";
float h(
    // leading comment
    float a, /* inline */ float b
    // last comment
) { return a /* mid */ + b; }
"#,
    );
}

// Comments, strings and numbers.

#[test]
fn comments_stay_where_they_were() {
    formats(
        "float f() {   // trailing   \n// own line\n    /* block\n        inner   \n   */\nreturn 1;   /* after */  // end\n  // before the brace\n}\n",
        "float f() { // trailing\n    // own line\n    /* block\n        inner   \n   */\n    return 1; /* after */ // end\n    // before the brace\n}\n",
    );
    formats(
        "float g(float a /* first */, float b/*tight*/) { return a; }\n",
        "float g(float a /* first */, float b/*tight*/) { return a; }\n",
    );
}

#[test]
fn strings_and_numbers_are_verbatim() {
    formats(
        "string s = \"a  b\\t\\\"c\"   \"d\";\nfloat x = .5F+1.e3+0x1F;\n",
        "string s = \"a  b\\t\\\"c\" \"d\";\nfloat x = .5F + 1.e3 + 0x1F;\n",
    );
}

// Refusals.

#[test]
fn a_syntax_error_is_refused_with_its_line_and_column() {
    let error = format("mdl 1.4;\nfloat f() {\n  return 1 +;\n}\n").unwrap_err();
    assert_eq!((error.line, error.column), (3, 12), "{error}");
    assert_eq!(error.offset, 32);
    assert!(
        error
            .to_string()
            .starts_with("3:12: syntax error: unexpected `+`"),
        "{error}"
    );
    // In a CRLF file the offset counts the `\r`s.
    let error = format("mdl 1.4;\r\nfloat x = ;\r\n").unwrap_err();
    assert_eq!((error.line, error.column, error.offset), (2, 9, 18));
    assert!(format_edits("float x = ;", None).is_err());
}

// Edits.

fn apply(text: &str, edits: &[(Range<usize>, String)]) -> String {
    let mut result = text.to_string();
    for (range, replacement) in edits.iter().rev() {
        result.replace_range(range.clone(), replacement);
    }
    result
}

#[track_caller]
fn assert_sorted_and_disjoint(edits: &[(Range<usize>, String)]) {
    for pair in edits.windows(2) {
        // Edits may meet, but an insertion never sits at another edit's
        // end (their order would be ambiguous).
        assert!(pair[0].0.end <= pair[1].0.start, "{pair:?}");
        assert!(
            pair[0].0.end < pair[1].0.start || !pair[0].0.is_empty() && !pair[1].0.is_empty(),
            "{pair:?}"
        );
    }
}

#[test]
fn document_formatting_returns_minimal_line_edits() {
    let text = "mdl 1.4;\nfloat f() {\nreturn 1;\n}\nfloat g() {\n    return 2;\n}\nfloat h() {\nreturn 3;\n}\n";
    let edits = format_edits(text, None).unwrap();
    assert_eq!(
        edits,
        vec![
            (21..31, "    return 1;\n".to_string()),
            (73..83, "    return 3;\n".to_string()),
        ]
    );
    assert_eq!(apply(text, &edits), fmt(text));
    assert!(format_edits(&fmt(text), None).unwrap().is_empty());
}

#[test]
fn range_formatting_only_touches_the_range() {
    let text = "float f() {\nreturn 1;\n}\nfloat g() {\nreturn  2;\n}\nfloat h() {\nreturn 3;\n}\n";
    let g = text.find("float g").unwrap();
    let range = g..text.find("float h").unwrap();
    let edits = format_edits(text, Some(range.clone())).unwrap();
    assert_eq!(edits.len(), 1, "{edits:?}");
    assert!(
        edits
            .iter()
            .all(|(edit, _)| edit.start >= range.start && edit.end <= range.end)
    );
    assert_eq!(
        apply(text, &edits),
        "float f() {\nreturn 1;\n}\nfloat g() {\n    return 2;\n}\nfloat h() {\nreturn 3;\n}\n"
    );
    // A range inside one line reaches that line's edit; an empty range
    // (a cursor) too.
    let inside = text.find("return 3").unwrap() + 2;
    assert_eq!(
        format_edits(text, Some(inside..inside + 1)).unwrap().len(),
        1
    );
    assert_eq!(format_edits(text, Some(inside..inside)).unwrap().len(), 1);
    // Lines already formatted give nothing.
    assert!(format_edits(text, Some(0..2)).unwrap().is_empty());
}

#[test]
fn the_host_formats_its_files() {
    let mut host = mdl_analysis::AnalysisHost::new();
    let file = host.add_file("float f() {\nreturn 1;\n}\n".to_string());
    let edits = host.format_edits(file, None).unwrap();
    assert_eq!(edits, vec![(12..22, "    return 1;\n".to_string())]);
    assert!(host.format_edits(file, Some(0..5)).unwrap().is_empty());
    host.set_file_text(file, "float f( {".to_string());
    assert!(host.format_edits(file, None).is_err());
}

#[test]
fn range_formatting_takes_exactly_the_lines_of_the_range() {
    let text = "float f() {\nfloat a=1;\n\n\nfloat b=2;\nfloat c=3;\nreturn a+b+c;\n}\n";
    let b = text.find("float b").unwrap();
    let c = text.find("float c").unwrap();
    // A selection of the line of `b` (up to the next line's start).
    let edits = format_edits(text, Some(b..c)).unwrap();
    assert_eq!(edits, vec![(b..c, "    float b = 2;\n".to_string())]);
    // The selection of `b` and `c` from the middle of one to the middle of
    // the other.
    let edits = format_edits(text, Some(b + 3..c + 3)).unwrap();
    assert_eq!(
        apply(text, &edits),
        "float f() {\nfloat a=1;\n\n\n    float b = 2;\n    float c = 3;\nreturn a+b+c;\n}\n"
    );
    // The blank lines between `a` and `b` are edits of their own.
    let a_end = text.find("\n\n").unwrap() + 1;
    let edits = format_edits(text, Some(a_end..a_end + 2)).unwrap();
    assert_eq!(
        apply(text, &edits),
        "float f() {\nfloat a=1;\n\nfloat b=2;\nfloat c=3;\nreturn a+b+c;\n}\n"
    );
}

#[test]
fn edits_of_a_text_of_repeated_lines_are_right() {
    // Few unique lines: the diff's worst case, bounded by its timeout.
    let text = "float f() {\nreturn  1;\n}\n\n\n".repeat(4000);
    let started = std::time::Instant::now();
    let edits = format_edits(&text, None).unwrap();
    assert_sorted_and_disjoint(&edits);
    assert_eq!(apply(&text, &edits), fmt(&text));
    assert!(started.elapsed() < std::time::Duration::from_secs(30));
}

#[test]
fn edits_keep_crlf() {
    let text = "float f() {\r\nreturn 1;\r\n}\r\n";
    let edits = format_edits(text, None).unwrap();
    assert_eq!(edits, vec![(13..24, "    return 1;\r\n".to_string())]);
}

// Whole files: the repository's modules and the shared corpus.

/// The `.mdl` files of the repository (examples, standard modules, test
/// fixtures) and of both corpora when present.
fn module_files() -> Vec<PathBuf> {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut files = Vec::new();
    for dir in ["examples", "analysis", "server", "tree-sitter-mdl"] {
        collect(&repo.join(dir), &mut files);
    }
    assert!(
        files.len() >= 10,
        "the repository's modules are missing: {files:?}"
    );
    for sdk in corpus_roots() {
        let before = files.len();
        collect(&sdk, &mut files);
        assert!(files.len() > before, "no modules in {}", sdk.display());
    }
    files
}

/// Both SDKs of the shared corpus, or none (a failure when
/// `MDL_REQUIRE_CORPUS` is set).
fn corpus_roots() -> Vec<PathBuf> {
    let corpus = std::env::var_os("MDL_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/corpus"));
    let roots: Vec<PathBuf> = ["mdl-sdk-2019", "mdl-sdk-2025"]
        .iter()
        .map(|sdk| corpus.join(sdk))
        .filter(|root| root.is_dir())
        .collect();
    if roots.len() < 2 {
        assert!(
            std::env::var_os("MDL_REQUIRE_CORPUS").is_none(),
            "no corpus at {}",
            corpus.display()
        );
    }
    roots
}

fn collect(dir: &Path, files: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.flatten().map(|entry| entry.path()).collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            if path
                .file_name()
                .is_some_and(|name| name != "target" && name != "node_modules")
            {
                collect(&path, files);
            }
        } else if path.extension().is_some_and(|ext| ext == "mdl") {
            files.push(path);
        }
    }
}

/// The texts of the leaves of `text`'s tree, comments (trimmed at the end)
/// apart from code; and whether the tree has errors.
fn leaves(text: &str) -> (Vec<String>, Vec<String>, bool) {
    let tree = mdl_analysis::syntax::parse(text);
    let (mut code, mut comments) = (Vec::new(), Vec::new());
    mdl_analysis::syntax::preorder(&tree, |node| {
        if node.kind() == "comment" {
            comments.push(text[node.byte_range()].trim_end().replace("\r\n", "\n"));
            return false;
        }
        if node.child_count() == 0 {
            code.push(text[node.byte_range()].to_string());
        }
        true
    });
    (code, comments, tree.root_node().has_error())
}

/// Each module that parses, with its formatted text; modules with syntax
/// errors must be refused.
fn formatted_modules() -> Vec<(PathBuf, String, String)> {
    let mut modules = Vec::new();
    for path in module_files() {
        let text = std::fs::read_to_string(&path).unwrap();
        let has_errors = mdl_analysis::syntax::parse(&text).root_node().has_error();
        match format(&text) {
            Ok(formatted) => {
                assert!(!has_errors, "{} has syntax errors", path.display());
                modules.push((path, text, formatted));
            }
            Err(error) => assert!(has_errors, "{}: {error}", path.display()),
        }
    }
    assert!(modules.len() >= 10);
    modules
}

#[test]
fn formatting_is_idempotent() {
    for (path, _, formatted) in formatted_modules() {
        let again = fmt(&formatted);
        if again != formatted {
            let first = formatted
                .lines()
                .zip(again.lines())
                .position(|(a, b)| a != b)
                .unwrap_or(0);
            panic!("{} is not idempotent at line {}", path.display(), first + 1);
        }
    }
}

#[test]
fn formatting_keeps_every_comment_and_token() {
    for (path, text, formatted) in formatted_modules() {
        let (code, comments, _) = leaves(&text);
        let (new_code, new_comments, errors) = leaves(&formatted);
        assert!(!errors, "{}: the result has syntax errors", path.display());
        assert_eq!(comments, new_comments, "{}: comments", path.display());
        assert_eq!(code, new_code, "{}: tokens", path.display());
    }
}

#[test]
fn formatted_lines_have_no_trailing_whitespace_or_tabs_in_indentation() {
    for (path, _, formatted) in formatted_modules() {
        assert!(formatted.ends_with('\n') && !formatted.ends_with("\n\n"));
        let mut in_block_comment = false;
        for (number, line) in formatted.lines().enumerate() {
            let starts_in_comment = in_block_comment;
            // Rough comment tracking: enough for the corpus.
            let code = line.split("//").next().unwrap();
            if code.contains("/*") && !code.contains("*/") {
                in_block_comment = true;
            } else if in_block_comment && line.contains("*/") {
                in_block_comment = false;
            }
            if starts_in_comment {
                continue;
            }
            let place = format!("{}:{}", path.display(), number + 1);
            assert_eq!(line.trim_end(), line, "{place}: trailing whitespace");
            assert!(!line.starts_with('\t'), "{place}: tab");
            let indent = line.len() - line.trim_start().len();
            assert_eq!(indent % 4, 0, "{place}: indentation of {indent}");
        }
    }
}

#[test]
fn document_edits_give_the_formatted_text() {
    for (path, text, formatted) in formatted_modules() {
        let edits = format_edits(&text, None).unwrap();
        assert_sorted_and_disjoint(&edits);
        assert_eq!(apply(&text, &edits), formatted, "{}", path.display());
    }
}

#[test]
fn cut_modules_are_formatted_or_refused_never_mangled() {
    // Every prefix of a module at a line end either has syntax errors
    // (refused) or formats idempotently with its tokens kept.
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(repo.join("examples/coated_plastic.mdl")).unwrap();
    let mut formatted_prefixes = 0;
    for (cut, _) in text.match_indices('\n') {
        let prefix = &text[..cut];
        match format(prefix) {
            Ok(formatted) => {
                formatted_prefixes += 1;
                assert_eq!(fmt(&formatted), formatted, "cut at {cut}");
                assert_eq!(leaves(prefix).0, leaves(&formatted).0, "cut at {cut}");
            }
            Err(error) => {
                assert!(leaves(prefix).2, "cut at {cut}: {error}");
                assert!(error.offset <= prefix.len());
                assert!(error.message.starts_with("syntax error"), "{error}");
            }
        }
    }
    assert!(formatted_prefixes > 3);
}

#[test]
fn mutated_modules_are_formatted_or_refused_never_mangled() {
    // Characters inserted at pseudo-random places (a fixed seed): the
    // formatter must refuse the result or format it idempotently with its
    // tokens kept, and never panic.
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let text = std::fs::read_to_string(repo.join("examples/coated_plastic.mdl")).unwrap();
    let pieces = [
        "(", ")", "{", "}", "[", "]", "[[", "]]", ";", ",", "=", "-", "+", "*", "/", " ", "\n",
        "\t", "\"", "'", "x", "1", ".", ":", "::", "<", ">", "//", "/*", "*/", "\r\n", "é",
    ];
    let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = |bound: usize| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed % bound as u64) as usize
    };
    let (mut formatted_count, mut refused) = (0, 0);
    for _ in 0..1500 {
        let mut mutated = text.clone();
        for _ in 0..1 + next(3) {
            let mut at = next(mutated.len() + 1);
            while !mutated.is_char_boundary(at) {
                at -= 1;
            }
            mutated.insert_str(at, pieces[next(pieces.len())]);
        }
        match format(&mutated) {
            Ok(formatted) => {
                formatted_count += 1;
                assert_eq!(fmt(&formatted), formatted, "{mutated}");
                let (code, comments, _) = leaves(&mutated);
                let (new_code, new_comments, errors) = leaves(&formatted);
                assert!(!errors);
                assert_eq!(code, new_code, "{mutated}");
                assert_eq!(comments, new_comments, "{mutated}");
            }
            Err(error) => {
                refused += 1;
                assert!(error.offset <= mutated.len());
                assert!(error.line >= 1 && error.column >= 1);
            }
        }
    }
    assert!(
        formatted_count > 20 && refused > 20,
        "{formatted_count} {refused}"
    );
}

#[test]
fn a_nested_comment_is_kept_whole_section_5_2() {
    // NVIDIA's compiler reads block comments nested: what the inner `*/`
    // closes is not code, and the formatter leaves it alone.
    let text = "mdl 1.4;\n/* old:\nfloat   f() { /* note */ return 1.0 ; }\n*/\nfloat  g();\n";
    formats(
        text,
        "mdl 1.4;\n/* old:\nfloat   f() { /* note */ return 1.0 ; }\n*/\nfloat g();\n",
    );
}

#[test]
fn a_file_with_an_unterminated_comment_is_not_formatted_section_5_2() {
    let text = "mdl 1.4;\nfloat  g();\n/* not closed\nfloat  h();\n";
    let error = format(text).unwrap_err();
    assert_eq!((error.line, error.column), (3, 1));
    assert!(error.message.contains("never closed"), "{}", error.message);
}

#[test]
fn a_chain_of_a_hundred_thousand_terms_formats_in_one_pass() {
    // The indentation of each token once walked every enclosing node: a
    // left-deep chain made that quadratic (28 s). The result is checked;
    // the time is the benchmarks' to measure.
    let terms: Vec<String> = (0..100_000).map(|i| format!("{i}.0")).collect();
    let text = format!(
        "mdl 1.4;\nexport float f() {{\n    return {};\n}}\n",
        terms.join(" +\n        ")
    );
    let formatted = fmt(&text);
    assert_eq!(formatted, text);
}
