//! `mdl-lsp` as a language server, driven over real stdio by a small
//! JSON-RPC client: text synchronization in order (incremental edits,
//! UTF-16 positions past non-ASCII text), pushed diagnostics with versions
//! and related locations, hover, go to definition across modules,
//! completion and document symbols.

mod lsp_client;

use std::path::{Path, PathBuf};

use lsp_client::{Client, uri};
use serde_json::{Value, json};

fn workspace(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mdl-lsp-server-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("lib")).unwrap();
    std::fs::write(
        dir.join("lib/shapes.mdl"),
        "mdl 1.4;\nexport float scale(float x, float factor = 2.0) { return x * factor; }\nexport const int COUNT = 3;\n",
    )
    .unwrap();
    std::fs::canonicalize(dir).unwrap()
}

const MAIN: &str = "mdl 1.4;\nimport ::lib::shapes::*;\n// a comment\nexport float f(float v) { /* Ö😀 */ return lib::shapes::scale(v) + undefined_name; }\nenum mode { a, b };\n";

fn initialize(client: &mut Client, root: &Path) -> Value {
    let result = client.request(
        "initialize",
        json!({
            "processId": null,
            "rootUri": uri(root),
            "workspaceFolders": [{"uri": uri(root), "name": "test"}],
            "capabilities": {"general": {"positionEncodings": ["utf-16"]}}
        }),
    );
    client.notify("initialized", json!({}));
    result
}

#[test]
fn a_session_over_stdio() {
    let root = workspace("session");
    let main = root.join("main.mdl");
    std::fs::write(&main, MAIN).unwrap();
    let main_uri = uri(&main);
    let mut client = Client::start();
    let capabilities = initialize(&mut client, &root);
    assert_eq!(capabilities["capabilities"]["positionEncoding"], "utf-16");
    assert_eq!(
        capabilities["capabilities"]["textDocumentSync"]["change"],
        2
    );

    let published = client.open(&main, MAIN);
    assert_eq!(published["version"], 1);
    let diagnostics = published["diagnostics"].as_array().unwrap();
    let unknown = diagnostics
        .iter()
        .find(|d| d["code"] == "unknown-name")
        .expect("the undefined name is reported");
    // Line 3 (0-based), the name's UTF-16 column.
    let line = MAIN.lines().nth(3).unwrap();
    let column = line[..line.find("undefined_name").unwrap()]
        .encode_utf16()
        .count();
    assert_eq!(
        unknown["range"]["start"],
        json!({"line": 3, "character": column})
    );

    // An incremental edit fixes it: `undefined_name` becomes `v`.
    let end = column + "undefined_name".len();
    client.notify(
        "textDocument/didChange",
        json!({
            "textDocument": {"uri": main_uri, "version": 2},
            "contentChanges": [{
                "range": {"start": {"line": 3, "character": column}, "end": {"line": 3, "character": end}},
                "text": "v"
            }]
        }),
    );
    let published = client.diagnostics_for(&main_uri);
    assert_eq!(published["version"], 2);
    let errors: Vec<&Value> = published["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["severity"] == 1)
        .collect();
    assert!(errors.is_empty(), "{errors:?}");

    // Hover on the call names the resolved function with its signature.
    let call = line.find("scale").unwrap();
    let call_column = line[..call].encode_utf16().count() + 1;
    let hover = client.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": main_uri}, "position": {"line": 3, "character": call_column}}),
    );
    let shown = hover["contents"]["value"].as_str().unwrap();
    assert!(
        shown.contains("float scale(float x, float factor = 2.0)"),
        "{shown}"
    );

    // Go to definition lands in the library module.
    let definition = client.request(
        "textDocument/definition",
        json!({"textDocument": {"uri": main_uri}, "position": {"line": 3, "character": call_column}}),
    );
    assert_eq!(definition["uri"], uri(&root.join("lib/shapes.mdl")));
    assert_eq!(definition["range"]["start"]["line"], 1);

    // Completion inside the body offers the parameter and the import
    // qualifiers, but not the function itself: calls must not be
    // recursive (section 12).
    let body = line.find("return").unwrap();
    let completion = client.request(
        "textDocument/completion",
        json!({"textDocument": {"uri": main_uri}, "position": {"line": 3, "character": line[..body].encode_utf16().count()}}),
    );
    let labels: Vec<&str> = completion
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|item| item["label"].as_str())
        .collect();
    assert!(labels.contains(&"v"), "{labels:?}");
    assert!(labels.contains(&"lib::shapes"), "{labels:?}");
    assert!(!labels.contains(&"f"), "{labels:?}");

    // The outline: the function, the enum with its values as children.
    let symbols = client.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": main_uri}}),
    );
    let names: Vec<&str> = symbols
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|s| s["name"].as_str())
        .collect();
    assert_eq!(names, ["f", "mode"]);
    assert_eq!(symbols[1]["children"].as_array().unwrap().len(), 2);

    // Requests about unknown documents or positions past the end are
    // answered, not fatal.
    let nothing = client.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": "file:///nowhere.mdl"}, "position": {"line": 999, "character": 999}}),
    );
    assert!(nothing.is_null());
    let past_end = client.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": main_uri}, "position": {"line": 999, "character": 999}}),
    );
    let _ = past_end;

    client.notify(
        "textDocument/didClose",
        json!({"textDocument": {"uri": main_uri}}),
    );
    let cleared = client.diagnostics_for(&main_uri);
    assert!(cleared["diagnostics"].as_array().unwrap().is_empty());
    client.stop();
}

#[test]
fn utf8_positions_when_the_client_offers_them() {
    let root = workspace("utf8");
    let main = root.join("utf8.mdl");
    std::fs::write(&main, MAIN).unwrap();
    let mut client = Client::start();
    let result = client.request(
        "initialize",
        json!({
            "processId": null,
            "rootUri": uri(&root),
            "capabilities": {"general": {"positionEncodings": ["utf-8", "utf-16"]}}
        }),
    );
    client.notify("initialized", json!({}));
    assert_eq!(result["capabilities"]["positionEncoding"], "utf-8");
    let published = client.open(&main, MAIN);
    let unknown = published["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|d| d["code"] == "unknown-name")
        .cloned()
        .unwrap();
    let line = MAIN.lines().nth(3).unwrap();
    assert_eq!(
        unknown["range"]["start"]["character"],
        line.find("undefined_name").unwrap()
    );
    client.stop();
}

#[test]
fn references_rename_folding_and_pulled_diagnostics() {
    let root = workspace("references");
    let main = root.join("refs.mdl");
    let text = "mdl 1.4;\nimport ::lib::shapes::*;\nexport float f(float v) {\n  float w = lib::shapes::scale(v);\n  return w + lib::shapes::scale(w, 3.0);\n}\n";
    std::fs::write(&main, text).unwrap();
    let main_uri = uri(&main);
    let library_uri = uri(&root.join("lib/shapes.mdl"));
    let mut client = Client::start();
    initialize(&mut client, &root);
    client.open(&main, text);
    let at = |needle: &str, nth: usize| -> Value {
        let offset = text.match_indices(needle).nth(nth).unwrap().0 + 1;
        let line = text[..offset].matches('\n').count();
        let column = offset - text[..offset].rfind('\n').map_or(0, |i| i + 1);
        json!({"line": line, "character": column})
    };

    // `scale`: its declaration in the library and both calls here.
    let references = client.request(
        "textDocument/references",
        json!({"textDocument": {"uri": main_uri}, "position": at("scale", 0), "context": {"includeDeclaration": true}}),
    );
    let references = references.as_array().unwrap();
    assert_eq!(references.len(), 3, "{references:?}");
    assert!(references.iter().any(|r| r["uri"] == library_uri));
    let without = client.request(
        "textDocument/references",
        json!({"textDocument": {"uri": main_uri}, "position": at("scale", 0), "context": {"includeDeclaration": false}}),
    );
    assert_eq!(without.as_array().unwrap().len(), 2);

    // The local `w`: its declaration and two uses, highlighted.
    let highlights = client.request(
        "textDocument/documentHighlight",
        json!({"textDocument": {"uri": main_uri}, "position": at("w =", 0)}),
    );
    assert_eq!(highlights.as_array().unwrap().len(), 3);

    // Renaming `w` edits the three places; a keyword or a clash is refused.
    let prepared = client.request(
        "textDocument/prepareRename",
        json!({"textDocument": {"uri": main_uri}, "position": at("w =", 0)}),
    );
    assert_eq!(prepared["start"]["line"], 3);
    let edit = client.request(
        "textDocument/rename",
        json!({"textDocument": {"uri": main_uri}, "position": at("w =", 0), "newName": "width"}),
    );
    assert_eq!(edit["changes"][&main_uri].as_array().unwrap().len(), 3);
    let id = client.next_id;
    client.next_id += 1;
    client.send(&json!({"jsonrpc": "2.0", "id": id, "method": "textDocument/rename",
        "params": {"textDocument": {"uri": main_uri}, "position": at("w =", 0), "newName": "float"}}));
    let refused = loop {
        let message = client.read();
        if message.get("id") == Some(&json!(id)) {
            break message;
        }
        client.pending.push(message);
    };
    assert!(refused.get("error").is_some(), "{refused}");
    // Renaming the library's function reaches into the library.
    let edit = client.request(
        "textDocument/rename",
        json!({"textDocument": {"uri": main_uri}, "position": at("scale", 1), "newName": "enlarge"}),
    );
    assert_eq!(edit["changes"][&main_uri].as_array().unwrap().len(), 2);
    assert_eq!(edit["changes"][&library_uri].as_array().unwrap().len(), 1);

    // The function body folds.
    let folds = client.request(
        "textDocument/foldingRange",
        json!({"textDocument": {"uri": main_uri}}),
    );
    assert!(
        folds
            .as_array()
            .unwrap()
            .iter()
            .any(|f| f["startLine"] == 2 && f["endLine"] == 5),
        "{folds}"
    );

    // Pulled diagnostics are those pushed.
    let pulled = client.request(
        "textDocument/diagnostic",
        json!({"textDocument": {"uri": main_uri}}),
    );
    assert_eq!(pulled["kind"], "full");
    assert!(pulled["items"].as_array().unwrap().is_empty(), "{pulled}");
    client.stop();
}

#[test]
fn colour_swatches_and_document_links() {
    let root = workspace("colours");
    std::fs::create_dir_all(root.join("lib/textures")).unwrap();
    std::fs::write(root.join("lib/textures/wood.png"), b"\x89PNG\r\n\x1a\n").unwrap();
    let main = root.join("lib/paint.mdl");
    let text = "mdl 1.4;\nimport ::lib::shapes::*;\nexport material m(color tint = color(0.25, 0.5, 1.0), uniform texture_2d t = texture_2d(\"textures/wood.png\")) = material();\nexport color grey() { return color(0.5); }\n";
    std::fs::write(&main, text).unwrap();
    let main_uri = uri(&main);
    let mut client = Client::start();
    initialize(&mut client, &root);
    // The texture resolves: no error, only the unused-parameter warnings
    // and the hint for the unused import (kept for its document link).
    let published = client.open(&main, text);
    assert!(
        published["diagnostics"]
            .as_array()
            .unwrap()
            .iter()
            .all(|d| d["severity"] == 2 || d["code"] == "unused-import"),
        "{published}"
    );
    let colours = client.request(
        "textDocument/documentColor",
        json!({"textDocument": {"uri": main_uri}}),
    );
    let colours = colours.as_array().unwrap();
    assert_eq!(colours.len(), 2, "{colours:?}");
    assert_eq!(
        colours[0]["color"],
        json!({"red": 0.25, "green": 0.5, "blue": 1.0, "alpha": 1.0})
    );
    let presentation = client.request(
        "textDocument/colorPresentation",
        json!({"textDocument": {"uri": main_uri},
               "color": {"red": 0.1, "green": 0.2, "blue": 0.3, "alpha": 1.0},
               "range": colours[0]["range"]}),
    );
    assert_eq!(presentation[0]["label"], "color(0.1, 0.2, 0.3)");
    let links = client.request(
        "textDocument/documentLink",
        json!({"textDocument": {"uri": main_uri}}),
    );
    let targets: Vec<&str> = links
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|link| link["target"].as_str())
        .collect();
    assert!(
        targets.contains(&uri(&root.join("lib/shapes.mdl")).as_str()),
        "{targets:?}"
    );
    assert!(
        targets.contains(&uri(&root.join("lib/textures/wood.png")).as_str()),
        "{targets:?}"
    );
    client.stop();
}

#[test]
fn signature_help_names_the_overloads_and_the_active_parameter() {
    let root = workspace("signatures");
    let main = root.join("sig.mdl");
    let text = "mdl 1.4;\nfloat mix(float a, float b, float t = 0.5) { return a + (b - a) * t; }\nfloat mix(color a, color b) { return 1.0; }\nfloat f() { return mix(1.0, 2.0, t: 0.25); }\n";
    std::fs::write(&main, text).unwrap();
    let main_uri = uri(&main);
    let mut client = Client::start();
    initialize(&mut client, &root);
    client.open(&main, text);
    let line = text.lines().nth(3).unwrap();
    let at = |needle: &str| json!({"line": 3, "character": line.find(needle).unwrap()});
    let help = client.request(
        "textDocument/signatureHelp",
        json!({"textDocument": {"uri": main_uri}, "position": at("2.0")}),
    );
    let signatures = help["signatures"].as_array().unwrap();
    assert_eq!(signatures.len(), 2, "{help}");
    assert_eq!(
        signatures[0]["label"],
        "float mix(float a, float b, float t = ...)"
    );
    assert_eq!(help["activeSignature"], 0);
    assert_eq!(help["activeParameter"], 1);
    // Inside the named argument `t:` the active parameter is `t`.
    let help = client.request(
        "textDocument/signatureHelp",
        json!({"textDocument": {"uri": main_uri}, "position": at("0.25")}),
    );
    assert_eq!(help["activeParameter"], 2);
    client.stop();
}

#[test]
fn semantic_tokens_are_encoded_with_the_legend() {
    let root = workspace("tokens");
    let main = root.join("tok.mdl");
    let text = "mdl 1.4;\nstruct pair { float a; };\nfloat f(pair p) { return p.a; }\n";
    std::fs::write(&main, text).unwrap();
    let main_uri = uri(&main);
    let mut client = Client::start();
    let capabilities = initialize(&mut client, &root);
    let legend = &capabilities["capabilities"]["semanticTokensProvider"]["legend"];
    let types: Vec<&str> = legend["tokenTypes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|t| t.as_str())
        .collect();
    client.open(&main, text);
    let tokens = client.request(
        "textDocument/semanticTokens/full",
        json!({"textDocument": {"uri": main_uri}}),
    );
    let data: Vec<u64> = tokens["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(data.len() % 5, 0);
    // Decode: the first token is `pair` at line 1, column 7, a struct.
    assert_eq!(&data[..3], &[1, 7, 4]);
    assert_eq!(types[data[3] as usize], "struct");
    let lines: Vec<(u64, u64, &str)> = {
        let (mut line, mut start) = (0, 0);
        data.chunks(5)
            .map(|chunk| {
                if chunk[0] > 0 {
                    start = 0;
                }
                line += chunk[0];
                start += chunk[1];
                (line, start, types[chunk[3] as usize])
            })
            .collect()
    };
    assert!(lines.contains(&(2, 8, "struct")), "{lines:?}");
    assert!(lines.contains(&(2, 13, "parameter")), "{lines:?}");
    client.stop();
}

#[test]
fn quick_fixes_add_imports_and_the_version_line() {
    let root = workspace("fixes");
    let main = root.join("fix.mdl");
    let text = "mdl 1.4;\nfloat f() { return lib::shapes::scale(1.0) + scale(2.0); }\n";
    std::fs::write(&main, text).unwrap();
    let main_uri = uri(&main);
    let mut client = Client::start();
    initialize(&mut client, &root);
    let published = client.open(&main, text);
    let diagnostics = published["diagnostics"].clone();
    let actions = client.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": main_uri},
               "range": {"start": {"line": 1, "character": 0}, "end": {"line": 1, "character": 60}},
               "context": {"diagnostics": diagnostics}}),
    );
    let titles: Vec<&str> = actions
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|action| action["title"].as_str())
        .collect();
    assert!(
        titles.contains(&"Add `import ::lib::shapes::*;`"),
        "{titles:?}"
    );
    assert!(
        titles.contains(&"Add `using ::lib::shapes import scale;`"),
        "{titles:?}"
    );
    // The edit goes after the version line.
    let import = actions
        .as_array()
        .unwrap()
        .iter()
        .find(|action| action["title"] == "Add `import ::lib::shapes::*;`")
        .unwrap();
    let edit = &import["edit"]["changes"][&main_uri][0];
    assert_eq!(edit["range"]["start"], json!({"line": 0, "character": 8}));
    assert_eq!(edit["newText"], "\nimport ::lib::shapes::*;");
    client.stop();
}

#[test]
fn inlay_hints_and_workspace_symbols() {
    let root = workspace("hints");
    let main = root.join("hints.mdl");
    let text = "mdl 1.4;\nimport ::lib::shapes::*;\nfloat f(float x) { return lib::shapes::scale(1.0, factor: 3.0) + lib::shapes::scale(x); }\n";
    std::fs::write(&main, text).unwrap();
    let main_uri = uri(&main);
    let mut client = Client::start();
    initialize(&mut client, &root);
    client.open(&main, text);
    let hints = client.request(
        "textDocument/inlayHint",
        json!({"textDocument": {"uri": main_uri},
               "range": {"start": {"line": 0, "character": 0}, "end": {"line": 3, "character": 0}}}),
    );
    let labels: Vec<&str> = hints
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|hint| hint["label"].as_str())
        .collect();
    // `1.0` gets `x:`; the named `factor:` needs none; `scale(x)` says it.
    assert_eq!(labels, ["x:"]);
    let symbols = client.request("workspace/symbol", json!({"query": "scl"}));
    let names: Vec<&str> = symbols
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|s| s["name"].as_str())
        .collect();
    assert_eq!(names, ["scale"]);
    client.stop();
}

#[test]
fn inlay_hints_for_deferred_sizes_and_auto_types() {
    let root = workspace("size-hints");
    let main = root.join("sizes.mdl");
    // Section 12.5: the call binds `count` to 3; section 6.3: `n` is varying.
    let text = "mdl 1.9;\nimport ::state::*;\nfloat sum(float[<count>] values) { return count; }\nfloat3 f() {\n  auto n = state::normal();\n  return n * sum(float[](1.0, 2.0, 3.0));\n}\n";
    std::fs::write(&main, text).unwrap();
    let main_uri = uri(&main);
    let mut client = Client::start();
    initialize(&mut client, &root);
    client.open(&main, text);
    let hints = client.request(
        "textDocument/inlayHint",
        json!({"textDocument": {"uri": main_uri},
               "range": {"start": {"line": 0, "character": 0}, "end": {"line": 7, "character": 0}}}),
    );
    let found: Vec<(Value, &str, u64)> = hints
        .as_array()
        .unwrap()
        .iter()
        .map(|hint| {
            (
                hint["position"].clone(),
                hint["label"].as_str().unwrap(),
                hint["kind"].as_u64().unwrap(),
            )
        })
        .collect();
    let line = text.lines().nth(5).unwrap();
    let argument = line.find("float[]").unwrap();
    // The argument ends where the call's `)` begins.
    let argument_end = line.rfind(");").unwrap();
    assert_eq!(
        found,
        [
            // LSP kinds: 1 is a type, 2 a parameter.
            (json!({"line": 4, "character": 8}), ": varying float3", 1),
            (json!({"line": 5, "character": argument}), "values:", 2),
            (
                json!({"line": 5, "character": argument_end}),
                "count = 3",
                2
            ),
        ],
        "{hints}"
    );
    client.stop();
}

#[test]
fn type_definition_and_selection_ranges() {
    let root = workspace("typedef");
    let main = root.join("types.mdl");
    let text = "mdl 1.4;\nstruct pair { float a; };\nfloat f(pair p) { return p.a; }\n";
    std::fs::write(&main, text).unwrap();
    let main_uri = uri(&main);
    let mut client = Client::start();
    initialize(&mut client, &root);
    client.open(&main, text);
    let line = text.lines().nth(2).unwrap();
    let use_of_p = line.rfind("p.a").unwrap();
    let target = client.request(
        "textDocument/typeDefinition",
        json!({"textDocument": {"uri": main_uri}, "position": {"line": 2, "character": use_of_p}}),
    );
    assert_eq!(target["range"]["start"], json!({"line": 1, "character": 7}));
    let selections = client.request(
        "textDocument/selectionRange",
        json!({"textDocument": {"uri": main_uri}, "positions": [{"line": 2, "character": use_of_p + 2}]}),
    );
    // Innermost first: `a`, then `p.a`, ..., up to the whole file.
    let mut depth = 0;
    let mut selection = &selections[0];
    while !selection["parent"].is_null() {
        depth += 1;
        selection = &selection["parent"];
    }
    assert!(depth >= 4, "{selections}");
    assert_eq!(
        selection["range"]["start"],
        json!({"line": 0, "character": 0})
    );
    // Keywords complete too.
    let completion = client.request(
        "textDocument/completion",
        json!({"textDocument": {"uri": main_uri}, "position": {"line": 2, "character": use_of_p}}),
    );
    assert!(
        completion
            .as_array()
            .unwrap()
            .iter()
            .any(|item| item["label"] == "float3")
    );
    client.stop();
}

#[test]
fn large_and_pathological_documents_are_answered() {
    let root = workspace("robust");
    let mut client = Client::start();
    initialize(&mut client, &root);
    // 10 MB: a long comment, many small functions, then a mistake.
    let mut big = String::from("mdl 1.4;\n");
    let comment = format!("// {}\n", "x".repeat(1000));
    while big.len() < 9 * 1024 * 1024 {
        big.push_str(&comment);
    }
    for i in 0..2000 {
        big.push_str(&format!("float f{i}(float x) {{ return x * {i}.0; }}\n"));
    }
    big.push_str("float last() { return nothing; }\n");
    let big_path = root.join("big.mdl");
    let big_uri = uri(&big_path);
    let published = client.open(&big_path, &big);
    assert!(
        published["diagnostics"]
            .as_array()
            .unwrap()
            .iter()
            .any(|d| d["code"] == "unknown-name")
    );
    let lines = big.matches('\n').count();
    let hover = client.request(
        "textDocument/hover",
        // `x` of `float f1999(float x)`.
        json!({"textDocument": {"uri": big_uri}, "position": {"line": lines - 2, "character": 18}}),
    );
    assert!(!hover.is_null());
    // Deep nesting and half-typed text.
    for (name, text) in [
        (
            "deep.mdl",
            format!(
                "mdl 1.4;\nfloat f() {{ return {}1{}; }}\n",
                "(".repeat(3000),
                ")".repeat(3000)
            ),
        ),
        (
            "half.mdl",
            "mdl 1.4;\nexport material m(color c = color(0.5\n".to_string(),
        ),
        ("binary.mdl", "\u{0}\u{1}mdl\u{ffff} 1.4;;;{{{{".to_string()),
    ] {
        let path = root.join(name);
        client.open(&path, &text);
        for request in [
            "textDocument/hover",
            "textDocument/completion",
            "textDocument/signatureHelp",
        ] {
            client.request(
                request,
                json!({"textDocument": {"uri": uri(&path)}, "position": {"line": 1, "character": 30}}),
            );
        }
        client.request(
            "textDocument/semanticTokens/full",
            json!({"textDocument": {"uri": uri(&path)}}),
        );
    }
    client.stop();
}

#[test]
fn a_configuration_change_sets_the_search_paths() {
    let root = workspace("configured");
    let extra = root.join("extra_root");
    std::fs::create_dir_all(extra.join("vendor")).unwrap();
    std::fs::write(
        extra.join("vendor/paints.mdl"),
        "mdl 1.4;\nexport float gloss() { return 0.5; }\n",
    )
    .unwrap();
    let project = root.join("project");
    std::fs::create_dir_all(&project).unwrap();
    let main = project.join("uses.mdl");
    let text =
        "mdl 1.4;\nimport ::vendor::paints::*;\nfloat f() { return vendor::paints::gloss(); }\n";
    std::fs::write(&main, text).unwrap();
    let main_uri = uri(&main);
    let mut client = Client::start();
    initialize(&mut client, &project);
    let before = client.open(&main, text);
    assert!(
        before["diagnostics"]
            .as_array()
            .unwrap()
            .iter()
            .any(|d| d["code"] == "module-not-found"),
        "{before}"
    );
    client.notify(
        "workspace/didChangeConfiguration",
        json!({"settings": {"mdl": {"searchPaths": [extra.display().to_string()]}}}),
    );
    let after = client.diagnostics_for(&main_uri);
    assert!(
        after["diagnostics"].as_array().unwrap().is_empty(),
        "{after}"
    );
    client.stop();
}

#[test]
fn a_preview_lens_on_each_material_runs_the_preview_command() {
    let root = workspace("lens");
    let main = root.join("lens.mdl");
    let text = "mdl 1.4;\nexport material plain() = material();\nfloat f() { return 1.0; }\nexport material variant(*) = plain();\n";
    std::fs::write(&main, text).unwrap();
    let main_uri = uri(&main);
    let mut client = Client::start();
    let capabilities = initialize(&mut client, &root);
    assert_eq!(
        capabilities["capabilities"]["executeCommandProvider"]["commands"],
        json!([
            "mdl.previewMaterial",
            "mdl.previewScreenshot",
            "mdl.previewSetParameter"
        ])
    );
    client.open(&main, text);
    let lenses = client.request(
        "textDocument/codeLens",
        json!({"textDocument": {"uri": main_uri}}),
    );
    let lenses = lenses.as_array().unwrap();
    assert_eq!(lenses.len(), 2, "{lenses:?}");
    assert_eq!(lenses[0]["command"]["title"], "Preview material");
    // The window itself is opened in tests/editors (a real mdl-preview
    // under Xvfb); here, a preview binary that is not there is a clear
    // answer and message, never a hang or a crash.
    assert_eq!(
        lenses[0]["command"]["arguments"],
        json!([main_uri, "plain"])
    );
    client.notify(
        "workspace/didChangeConfiguration",
        json!({"settings": {"mdl": {"preview": {"path": "/nowhere/mdl-preview"}}}}),
    );
    let answer = client.request(
        "workspace/executeCommand",
        json!({"command": "mdl.previewMaterial", "arguments": lenses[0]["command"]["arguments"]}),
    );
    assert_eq!(answer["shown"], false, "{answer}");
    let message = answer["message"].as_str().unwrap();
    assert!(
        message.contains("mdl.preview.path") && message.contains("/nowhere/mdl-preview"),
        "{message}"
    );
    let elsewhere = client.request(
        "workspace/executeCommand",
        json!({"command": "mdl.previewMaterial", "arguments": ["file:///nowhere/absent.mdl", "plain"]}),
    );
    assert_eq!(elsewhere["shown"], false, "{elsewhere}");
    // No window is open to take a screenshot.
    let screenshot = client.request(
        "workspace/executeCommand",
        json!({"command": "mdl.previewScreenshot", "arguments": [root.join("shot.png"), 1]}),
    );
    assert_eq!(screenshot["requested"], false, "{screenshot}");
    let moved = client.request(
        "workspace/executeCommand",
        json!({"command": "mdl.previewSetParameter", "arguments": ["tint", [0.5, 0.5, 0.5]]}),
    );
    assert_eq!(moved["requested"], false, "{moved}");
    // The cursor's moves are taken quietly while no window follows them.
    client.notify(
        "mdl/cursorMoved",
        json!({"textDocument": {"uri": main_uri}, "position": {"line": 1, "character": 20}}),
    );
    let pinned = client.request(
        "workspace/executeCommand",
        json!({"command": "mdl.previewMaterial", "arguments": [main_uri, "plain", {"pin": true}]}),
    );
    assert_eq!(pinned["shown"], false, "{pinned}");
    client.stop();
}

#[test]
fn workspace_diagnostics_cover_every_module_on_the_search_paths() {
    let root = workspace("everything");
    std::fs::write(
        root.join("broken.mdl"),
        "mdl 1.4;\nfloat f() { return missing; }\n",
    )
    .unwrap();
    let mut client = Client::start();
    initialize(&mut client, &root);
    let report = client.request("workspace/diagnostic", json!({"previousResultIds": []}));
    let items = report["items"].as_array().unwrap();
    let broken = items
        .iter()
        .find(|item| item["uri"] == uri(&root.join("broken.mdl")))
        .expect("the module that is not open is reported too");
    assert_eq!(broken["kind"], "full");
    assert!(
        broken["items"]
            .as_array()
            .unwrap()
            .iter()
            .any(|d| d["code"] == "unknown-name")
    );
    let library = items
        .iter()
        .find(|item| item["uri"] == uri(&root.join("lib/shapes.mdl")))
        .unwrap();
    assert!(library["items"].as_array().unwrap().is_empty());
    client.stop();
}

#[test]
fn positional_arguments_can_become_named() {
    let root = workspace("named");
    let main = root.join("named.mdl");
    let text =
        "mdl 1.4;\nimport ::lib::shapes::*;\nfloat f() { return lib::shapes::scale(1.0, 3.0); }\n";
    std::fs::write(&main, text).unwrap();
    let main_uri = uri(&main);
    let mut client = Client::start();
    initialize(&mut client, &root);
    client.open(&main, text);
    let line = text.lines().nth(2).unwrap();
    let inside = line.find("1.0").unwrap();
    let actions = client.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": main_uri},
               "range": {"start": {"line": 2, "character": inside}, "end": {"line": 2, "character": inside}},
               "context": {"diagnostics": []}}),
    );
    let action = actions
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["title"] == "Name the positional arguments")
        .expect("the refactoring is offered");
    let edits = action["edit"]["changes"][&main_uri].as_array().unwrap();
    let inserted: Vec<&str> = edits.iter().filter_map(|e| e["newText"].as_str()).collect();
    assert_eq!(inserted, ["x: ", "factor: "]);
    client.stop();
}

/// Starts a server on a workspace whose library documents its function
/// with annotations, declaring `snippetSupport` or not.
fn completion_client(name: &str, snippets: bool) -> (Client, PathBuf) {
    let root = workspace(name);
    std::fs::write(
        root.join("lib/docs.mdl"),
        "mdl 1.4;\nimport ::anno::*;\nexport float gain(float x) [[ anno::display_name(\"Gain\"), anno::description(\"Scales by two.\") ]] { return 2.0 * x; }\n",
    )
    .unwrap();
    let mut client = Client::start();
    client.request(
        "initialize",
        json!({
            "processId": null,
            "rootUri": uri(&root),
            "workspaceFolders": [{"uri": uri(&root), "name": "test"}],
            "capabilities": {
                "general": {"positionEncodings": ["utf-16"]},
                "textDocument": {"completion": {"completionItem": {"snippetSupport": snippets}}}
            }
        }),
    );
    client.notify("initialized", json!({}));
    (client, root)
}

fn completion_at(client: &mut Client, path: &Path, line: u32, character: u32) -> Vec<Value> {
    client
        .request(
            "textDocument/completion",
            json!({"textDocument": {"uri": uri(path)}, "position": {"line": line, "character": character}}),
        )
        .as_array()
        .expect("a list of items")
        .clone()
}

#[test]
fn completion_resolve_fills_the_signature_and_the_documentation() {
    let (mut client, root) = completion_client("completion-resolve", true);
    let path = root.join("main.mdl");
    let text = "mdl 1.4;\nimport ::lib::docs::*;\nfloat f() { return lib::docs::; }\n";
    client.open(&path, text);
    let character = "float f() { return lib::docs::".len() as u32;
    let items = completion_at(&mut client, &path, 2, character);
    let gain = items
        .iter()
        .find(|item| item["label"] == "gain")
        .expect("gain is offered")
        .clone();
    assert_eq!(
        gain["data"],
        json!({"module": "::lib::docs", "name": "gain", "overload": 0})
    );
    let resolved = client.request("completionItem/resolve", gain);
    assert_eq!(resolved["detail"], "float gain(float x)", "{resolved}");
    assert_eq!(resolved["documentation"]["kind"], "markdown");
    assert_eq!(
        resolved["documentation"]["value"],
        "**Gain**\n\nScales by two."
    );
    client.stop();
}

#[test]
fn completion_capabilities_advertise_resolve() {
    let root = workspace("completion-capabilities");
    let mut client = Client::start();
    let result = initialize(&mut client, &root);
    assert_eq!(
        result["capabilities"]["completionProvider"]["resolveProvider"],
        true
    );
    client.stop();
}

#[test]
fn completion_snippets_only_for_clients_that_take_them() {
    let text = "mdl 1.4;\nimport ::df::*;\n\n";
    for snippets in [true, false] {
        let (mut client, root) =
            completion_client(&format!("completion-snippets-{snippets}"), snippets);
        let path = root.join("main.mdl");
        client.open(&path, text);
        let items = completion_at(&mut client, &path, 2, 0);
        let material = items
            .iter()
            .find(|item| item["label"] == "export material")
            .expect("a material snippet");
        assert_eq!(material["kind"], 15, "a snippet item: {material}");
        let insert = material["insertText"].as_str().unwrap();
        if snippets {
            assert_eq!(material["insertTextFormat"], 2);
            assert!(insert.contains("${1:name}"), "{insert}");
        } else {
            assert_eq!(material["insertTextFormat"], 1);
            assert!(!insert.contains('$'), "{insert}");
            assert!(
                insert.starts_with("export material name() = material("),
                "{insert}"
            );
        }
        client.stop();
    }
}

#[test]
fn completion_sorts_the_expected_type_first() {
    let (mut client, root) = completion_client("completion-sort", true);
    let path = root.join("main.mdl");
    let text = "mdl 1.4;\nstring f(int n, string s) {\n    return ;\n}\n";
    client.open(&path, text);
    let mut items = completion_at(&mut client, &path, 2, "    return ".len() as u32);
    // As the client orders them: by sortText.
    items.sort_by(|a, b| a["sortText"].as_str().cmp(&b["sortText"].as_str()));
    let labels: Vec<&str> = items
        .iter()
        .filter_map(|item| item["label"].as_str())
        .collect();
    // The string parameter, the constructor `string`, then the rest.
    assert_eq!(labels[..2], ["s", "string"], "{items:?}");
    assert!(labels.iter().position(|l| *l == "n").unwrap() > 1);
    client.stop();
}

#[test]
fn the_syntax_tree_request_answers_the_open_text() {
    let root = workspace("syntax-tree");
    let main = root.join("tree.mdl");
    let text = "mdl 1.4;\nexport float f() { return 1.0; }\n";
    std::fs::write(&main, "mdl 1.4;\n").unwrap();
    let mut client = Client::start();
    initialize(&mut client, &root);
    // The unsaved text is the one answered, not the file on disk.
    client.open(&main, text);
    let answer = client.request(
        "mdl/syntaxTree",
        json!({"textDocument": {"uri": uri(&main)}}),
    );
    let tree = answer["tree"].as_str().unwrap();
    assert!(tree.starts_with("(source_file 1:1-3:1)"), "{tree}");
    assert!(tree.contains("(function_declaration 2:1-2:33)"), "{tree}");
    assert!(tree.contains("(float_literal 2:27-2:30 \"1.0\")"), "{tree}");
    let unknown = client.request(
        "mdl/syntaxTree",
        json!({"textDocument": {"uri": uri(&root.join("absent.mdl"))}}),
    );
    assert!(unknown.is_null(), "{unknown}");
    client.stop();
}
