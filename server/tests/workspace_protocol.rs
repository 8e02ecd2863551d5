//! The workspace side of the language server over real stdio: settings
//! pulled with `workspace/configuration`, file watchers and files that
//! change or vanish on disk, workspace folders, archives on the search
//! paths, the standard modules as read-only documents, declaration versus
//! definition, documentation links of diagnostic codes, progress, tracing,
//! cancellation and semantic token deltas, under the capabilities of VS
//! Code and of Neovim.

mod fixtures;
mod lsp_client;

use std::path::{Path, PathBuf};

use lsp_client::{Client, neovim_capabilities, uri, vscode_capabilities};
use serde_json::{Value, json};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mdl-lsp-protocol-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::canonicalize(dir).unwrap()
}

fn write(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

fn initialize(
    client: &mut Client,
    folders: &[&Path],
    capabilities: Value,
    options: Value,
) -> Value {
    let folders: Vec<Value> = folders
        .iter()
        .map(|folder| json!({"uri": uri(folder), "name": "folder"}))
        .collect();
    let result = client.request(
        "initialize",
        json!({
            "processId": null,
            "workspaceFolders": folders,
            "capabilities": capabilities,
            "initializationOptions": options,
        }),
    );
    client.notify("initialized", json!({}));
    result
}

fn codes(published: &Value) -> Vec<String> {
    published["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["code"].as_str().unwrap().to_string())
        .collect()
}

fn watched(client: &mut Client, path: &Path, kind: u8) {
    client.notify(
        "workspace/didChangeWatchedFiles",
        json!({"changes": [{"uri": uri(path), "type": kind}]}),
    );
}

const CREATED: u8 = 1;
const CHANGED: u8 = 2;
const DELETED: u8 = 3;

#[test]
fn pulled_settings_and_watched_files_keep_the_modules_current() {
    let dir = scratch("watch");
    let (workspace, library) = (dir.join("ws"), dir.join("lib"));
    write(
        &library.join("shapes.mdl"),
        "mdl 1.4;\nexport float scale(float x) { return x; }\n",
    );
    let main = workspace.join("main.mdl");
    let main_text =
        "mdl 1.4;\nimport ::shapes::*;\nexport float f() { return shapes::scale(1.0); }\n";
    write(&main, main_text);
    let mut client = Client::start();
    client.replies.insert(
        "workspace/configuration".to_string(),
        json!([{"searchPaths": [library.display().to_string()]}]),
    );
    initialize(
        &mut client,
        &[&workspace],
        vscode_capabilities(),
        Value::Null,
    );

    // The search path came from workspace/configuration alone.
    assert_eq!(codes(&client.open(&main, main_text)), Vec::<String>::new());
    let methods: Vec<&str> = client
        .server_requests
        .iter()
        .map(|request| request["method"].as_str().unwrap())
        .collect();
    assert_eq!(
        methods,
        [
            "workspace/configuration",
            "window/workDoneProgress/create",
            "client/registerCapability"
        ]
    );
    assert_eq!(
        client.server_requests[0]["params"]["items"][0]["section"],
        "mdl"
    );
    // Progress began and ended around the indexing.
    let begin = client.notification("$/progress", |p| p["value"]["kind"] == "begin");
    assert_eq!(begin["value"]["title"], "Indexing MDL search paths");
    let end = client.notification("$/progress", |p| p["value"]["kind"] == "end");
    assert_eq!(end["token"], begin["token"]);
    // One watcher per search root, relative to it, for modules, archives
    // and resources.
    let registration = &client.server_requests[2]["params"]["registrations"][0];
    assert_eq!(registration["method"], "workspace/didChangeWatchedFiles");
    let watchers = registration["registerOptions"]["watchers"]
        .as_array()
        .unwrap();
    let bases: Vec<&str> = watchers
        .iter()
        .map(|w| w["globPattern"]["baseUri"].as_str().unwrap())
        .collect();
    assert_eq!(bases, [uri(&library), uri(&workspace)]);
    let pattern = watchers[0]["globPattern"]["pattern"].as_str().unwrap();
    assert!(
        ["mdl", "mdr", "png", "mbsdf"]
            .iter()
            .all(|ext| pattern.contains(ext)),
        "{pattern}"
    );

    // A module created on disk is found once the watcher reports it.
    let other = workspace.join("other.mdl");
    let other_text = "mdl 1.4;\nimport ::extra::*;\nexport float h() { return extra::g(); }\n";
    write(&other, other_text);
    assert!(codes(&client.open(&other, other_text)).contains(&"module-not-found".to_string()));
    let extra = library.join("extra.mdl");
    write(&extra, "mdl 1.4;\nexport float g() { return 2.0; }\n");
    watched(&mut client, &extra, CREATED);
    assert_eq!(
        codes(&client.diagnostics_for(&uri(&other))),
        Vec::<String>::new()
    );

    // A change on disk of a module that is not open is read again.
    write(&extra, "mdl 1.4;\nexport float g2() { return 2.0; }\n");
    watched(&mut client, &extra, CHANGED);
    let published = client.diagnostics_for(&uri(&other));
    assert!(!codes(&published).is_empty(), "{published}");

    // A module that vanishes: its importers say so, and the server goes
    // on answering.
    std::fs::remove_file(&extra).unwrap();
    watched(&mut client, &extra, DELETED);
    assert!(codes(&client.diagnostics_for(&uri(&other))).contains(&"module-not-found".to_string()));
    // An open document whose file vanished keeps its text and answers.
    std::fs::remove_file(&other).unwrap();
    watched(&mut client, &other, DELETED);
    let hover = client.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri(&other)}, "position": {"line": 2, "character": 13}}),
    );
    assert!(hover.is_object(), "{hover}");
    let symbols = client.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": uri(&other)}}),
    );
    assert_eq!(symbols[0]["name"], "h");
    client.notify(
        "textDocument/didClose",
        json!({"textDocument": {"uri": uri(&other)}}),
    );
    let symbols = client.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": uri(&main)}}),
    );
    assert_eq!(symbols[0]["name"], "f");
    client.stop();
}

#[test]
fn a_new_workspace_folder_and_a_configuration_change_are_searched() {
    let dir = scratch("folders");
    let (first, second, third) = (dir.join("a"), dir.join("b"), dir.join("c"));
    write(
        &second.join("two.mdl"),
        "mdl 1.4;\nexport float two() { return 2.0; }\n",
    );
    write(
        &third.join("three.mdl"),
        "mdl 1.4;\nexport float three() { return 3.0; }\n",
    );
    let main = first.join("main.mdl");
    let text = "mdl 1.4;\nimport ::two::*;\nimport ::three::*;\nexport float f() { return two::two() + three::three(); }\n";
    write(&main, text);
    let mut client = Client::start();
    initialize(&mut client, &[&first], neovim_capabilities(), Value::Null);
    assert_eq!(
        codes(&client.open(&main, text)),
        ["module-not-found", "module-not-found"]
    );
    client.notify(
        "workspace/didChangeWorkspaceFolders",
        json!({"event": {"added": [{"uri": uri(&second), "name": "b"}], "removed": []}}),
    );
    assert_eq!(
        codes(&client.diagnostics_for(&uri(&main))),
        ["module-not-found"]
    );
    // Neovim sends `settings: null` on a change: the server asks.
    client.replies.insert(
        "workspace/configuration".to_string(),
        json!([{"searchPaths": [third.display().to_string()]}]),
    );
    client.notify(
        "workspace/didChangeConfiguration",
        json!({"settings": null}),
    );
    assert_eq!(
        codes(&client.diagnostics_for(&uri(&main))),
        Vec::<String>::new()
    );
    client.stop();
}

#[test]
fn standard_and_archive_modules_open_as_read_only_documents() {
    let dir = scratch("readonly");
    let cache = dir.join("cache");
    let root = dir.join("ws");
    std::fs::create_dir_all(&root).unwrap();
    fixtures::write_archive(
        &root.join("pkg.mdr"),
        &[
            (
                "MANIFEST",
                "mdl=\"1.4\"\nversion=\"1.0.0\"\nmodule=\"::pkg\"\nexports.function=\"::pkg::f\"\n",
            ),
            ("pkg.mdl", "mdl 1.4;\nexport float f() { return 1.0; }\n"),
        ],
    );
    let main = root.join("main.mdl");
    let text = "mdl 1.4;\nimport ::df::*;\nimport ::pkg::f;\nexport material m() = material(surface: material_surface(scattering: df::diffuse_reflection_bsdf(tint: color(pkg::f()))));\n";
    write(&main, text);
    let mut client = Client::start_with_env(&[("XDG_CACHE_HOME", &cache)]);
    initialize(&mut client, &[&root], vscode_capabilities(), Value::Null);
    assert_eq!(codes(&client.open(&main, text)), Vec::<String>::new());

    let definition_at = |client: &mut Client, character: usize| {
        client.request(
            "textDocument/definition",
            json!({"textDocument": {"uri": uri(&main)}, "position": {"line": 3, "character": character}}),
        )
    };
    let line = text.lines().nth(3).unwrap();
    let std_location = definition_at(&mut client, line.find("diffuse_reflection").unwrap() + 2);
    let std_uri = std_location["uri"].as_str().unwrap();
    let std_path = PathBuf::from(std_uri.strip_prefix("file://").unwrap());
    assert!(std_path.starts_with(&cache), "{std_uri}");
    assert!(std_path.ends_with("std/df.mdl"), "{std_uri}");
    assert!(
        std::fs::metadata(&std_path)
            .unwrap()
            .permissions()
            .readonly()
    );
    let std_text = std::fs::read_to_string(&std_path).unwrap();
    let declared_line = std_location["range"]["start"]["line"].as_u64().unwrap() as usize;
    assert!(
        std_text
            .lines()
            .nth(declared_line)
            .unwrap()
            .contains("diffuse_reflection_bsdf")
    );

    let archive_location = definition_at(&mut client, line.find("pkg::f").unwrap() + 5);
    let archive_uri = archive_location["uri"].as_str().unwrap();
    assert!(
        archive_uri.contains("/archives/pkg-") && archive_uri.ends_with("/pkg.mdl"),
        "{archive_uri}"
    );
    let archive_path = PathBuf::from(archive_uri.strip_prefix("file://").unwrap());
    assert_eq!(
        std::fs::read_to_string(&archive_path).unwrap(),
        "mdl 1.4;\nexport float f() { return 1.0; }\n"
    );

    // Opening and editing a read-only document changes nothing.
    client.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": std_uri, "languageId": "mdl", "version": 1, "text": std_text}}),
    );
    assert_eq!(
        codes(&client.diagnostics_for(std_uri)),
        Vec::<String>::new()
    );
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": std_uri, "version": 2}, "contentChanges": [{"text": "garbage"}]}),
    );
    assert_eq!(
        codes(&client.diagnostics_for_version(&uri(&main), 1)),
        Vec::<String>::new()
    );
    // Renaming a name of an archive's module is refused.
    let id = client.send_request(
        "textDocument/rename",
        json!({"textDocument": {"uri": uri(&main)}, "position": {"line": 3, "character": line.find("pkg::f").unwrap() + 5}, "newName": "g"}),
    );
    let refused = client.response_to(id);
    assert!(
        refused["error"]["message"]
            .as_str()
            .unwrap()
            .contains("cannot be edited"),
        "{refused}"
    );
    // The workspace's diagnostics leave the read-only documents out.
    let report = client.request("workspace/diagnostic", json!({"previousResultIds": []}));
    let uris: Vec<&str> = report["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["uri"].as_str().unwrap())
        .collect();
    assert_eq!(uris, [uri(&main)]);
    client.stop();
}

#[test]
fn declaration_finds_the_prototype_and_definition_the_body() {
    let dir = scratch("prototype");
    let main = dir.join("main.mdl");
    // Section 12: a function declared first, defined after its use.
    let text = "mdl 1.4;\nfloat twice(float x);\nexport float g() { return twice(1.0); }\nfloat twice(float x) { return 2.0 * x; }\n";
    write(&main, text);
    let mut client = Client::start();
    initialize(&mut client, &[&dir], vscode_capabilities(), Value::Null);
    assert_eq!(codes(&client.open(&main, text)), Vec::<String>::new());
    let at = json!({"textDocument": {"uri": uri(&main)}, "position": {"line": 2, "character": 28}});
    let declaration = client.request("textDocument/declaration", at.clone());
    assert_eq!(
        declaration["range"]["start"],
        json!({"line": 1, "character": 6})
    );
    let definition = client.request("textDocument/definition", at);
    assert_eq!(
        definition["range"]["start"],
        json!({"line": 3, "character": 6})
    );
    client.stop();
}

#[test]
fn diagnostic_codes_link_to_their_documentation() {
    let dir = scratch("links");
    let main = dir.join("main.mdl");
    let text = "mdl 1.4;\nexport float f() { return missing; }\n";
    write(&main, text);
    let mut client = Client::start();
    initialize(&mut client, &[&dir], vscode_capabilities(), Value::Null);
    let published = client.open(&main, text);
    let href = published["diagnostics"][0]["codeDescription"]["href"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(
        href.ends_with("/docs/diagnostics.md#unknown-name"),
        "{href}"
    );
    let documentation = PathBuf::from(
        href.strip_prefix("file://")
            .unwrap()
            .split('#')
            .next()
            .unwrap(),
    );
    let catalogue = std::fs::read_to_string(documentation).unwrap();
    assert!(catalogue.contains("<a id=\"unknown-name\"></a>"));
    client.stop();

    let mut client = Client::start();
    initialize(
        &mut client,
        &[&dir],
        vscode_capabilities(),
        json!({"diagnosticsDocumentation": "https://example.org/mdl/diagnostics.html"}),
    );
    let published = client.open(&main, text);
    assert_eq!(
        published["diagnostics"][0]["codeDescription"]["href"],
        "https://example.org/mdl/diagnostics.html#unknown-name"
    );
    client.stop();
}

#[test]
fn traces_follow_set_trace_and_a_cancelled_request_is_not_answered_with_a_result() {
    let dir = scratch("trace");
    for index in 0..300 {
        write(
            &dir.join(format!("m{index}.mdl")),
            &format!("mdl 1.4;\nexport float f{index}(float x) {{ return x * {index}.0; }}\n"),
        );
    }
    let main = dir.join("m0.mdl");
    let mut client = Client::start();
    initialize(&mut client, &[&dir], neovim_capabilities(), Value::Null);
    client.open(&main, &std::fs::read_to_string(&main).unwrap());
    client.notify("$/setTrace", json!({"value": "verbose"}));
    client.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": uri(&main)}, "position": {"line": 1, "character": 14}}),
    );
    let trace = client.notification("$/logTrace", |p| {
        p["message"]
            .as_str()
            .unwrap()
            .contains("textDocument/hover")
    });
    assert_eq!(trace["verbose"], "answered with a result");
    client.notify("$/setTrace", json!({"value": "off"}));

    let id =
        client.send_cancelled_request("workspace/diagnostic", json!({"previousResultIds": []}));
    let answer = client.response_to(id);
    assert_eq!(
        answer["error"]["code"],
        -32800,
        "{}",
        &answer.to_string()[..200.min(answer.to_string().len())]
    );
    // The server goes on serving.
    let report = client.request("workspace/diagnostic", json!({"previousResultIds": []}));
    assert_eq!(report["items"].as_array().unwrap().len(), 300);
    client.stop();
}

#[test]
fn semantic_token_deltas_turn_the_last_result_into_the_current_tokens() {
    let dir = scratch("delta");
    let main = dir.join("main.mdl");
    let text = "mdl 1.4;\nstruct s { float a; };\nexport float f(s v) { return v.a; }\n";
    write(&main, text);
    let mut client = Client::start();
    initialize(&mut client, &[&dir], vscode_capabilities(), Value::Null);
    client.open(&main, text);
    let document = json!({"uri": uri(&main)});
    let first = client.request(
        "textDocument/semanticTokens/full",
        json!({"textDocument": document}),
    );
    let first_id = first["resultId"].as_str().unwrap().to_string();
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri(&main), "version": 2}, "contentChanges": [{
            "range": {"start": {"line": 2, "character": 0}, "end": {"line": 2, "character": 0}},
            "text": "const float k = 1.0;\n"}]}),
    );
    client.diagnostics_for_version(&uri(&main), 2);
    let delta = client.request(
        "textDocument/semanticTokens/full/delta",
        json!({"textDocument": document, "previousResultId": first_id}),
    );
    let edits = delta["edits"].as_array().unwrap();
    assert_eq!(edits.len(), 1, "{delta}");
    let mut data: Vec<Value> = first["data"].as_array().unwrap().clone();
    let start = edits[0]["start"].as_u64().unwrap() as usize;
    let removed = edits[0]["deleteCount"].as_u64().unwrap() as usize;
    data.splice(
        start..start + removed,
        edits[0]["data"].as_array().unwrap().iter().cloned(),
    );
    let current = client.request(
        "textDocument/semanticTokens/full",
        json!({"textDocument": document}),
    );
    assert_eq!(Value::Array(data), current["data"]);
    // A result id the server no longer holds gets all the tokens.
    let full = client.request(
        "textDocument/semanticTokens/full/delta",
        json!({"textDocument": document, "previousResultId": "stale"}),
    );
    assert_eq!(full["data"], current["data"]);
    client.stop();
}

#[test]
fn both_client_profiles_get_their_position_encoding_and_answers() {
    for (profile, capabilities, encoding) in [
        ("vscode", vscode_capabilities(), "utf-16"),
        ("neovim", neovim_capabilities(), "utf-8"),
    ] {
        let dir = scratch(profile);
        let main = dir.join("main.mdl");
        // `é` is two UTF-8 bytes and one UTF-16 unit.
        let text = "mdl 1.4;\n// é\nexport float f(float x) { /* é */ return x; }\n";
        write(&main, text);
        let mut client = Client::start();
        let result = initialize(&mut client, &[&dir], capabilities, Value::Null);
        assert_eq!(
            result["capabilities"]["positionEncoding"], encoding,
            "{profile}"
        );
        // Both clients pull diagnostics from servers that offer it, and
        // keep them apart from the pushed ones: offered, each would show
        // twice.
        assert!(
            result["capabilities"].get("diagnosticProvider").is_none(),
            "{profile}: {result}"
        );
        assert_eq!(
            codes(&client.open(&main, text)),
            Vec::<String>::new(),
            "{profile}"
        );
        let x_at = if encoding == "utf-8" { 42 } else { 41 };
        let hover = client.request(
            "textDocument/hover",
            json!({"textDocument": {"uri": uri(&main)}, "position": {"line": 2, "character": x_at}}),
        );
        assert!(
            hover["contents"]["value"]
                .as_str()
                .unwrap()
                .contains("x: float"),
            "{profile}: {hover}"
        );
        let tokens = client.request(
            "textDocument/semanticTokens/full",
            json!({"textDocument": {"uri": uri(&main)}}),
        );
        assert!(!tokens["data"].as_array().unwrap().is_empty(), "{profile}");
        client.stop();
    }
}

#[test]
fn unused_imports_are_faded_and_removed_by_quick_fixes() {
    let dir = scratch("unused");
    let main = dir.join("main.mdl");
    // Section 15.1: nothing that these imports bring in is used.
    let text = "mdl 1.4;\nimport ::df::*;\nimport ::anno::*;\nexport float f() { return 1.0; }\n";
    write(&main, text);
    let mut client = Client::start();
    initialize(&mut client, &[&dir], vscode_capabilities(), Value::Null);
    let published = client.open(&main, text);
    let unused: Vec<&Value> = published["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["code"] == "unused-import")
        .collect();
    assert_eq!(unused.len(), 2, "{published}");
    assert_eq!(unused[0]["tags"], json!([1]));
    assert_eq!(unused[0]["severity"], 4);
    let actions = client.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": uri(&main)}, "range": unused[0]["range"],
               "context": {"diagnostics": [unused[0]]}}),
    );
    let titles: Vec<&str> = actions
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["title"].as_str().unwrap())
        .collect();
    assert_eq!(
        titles,
        [
            "Remove the unused import `import ::df::*;`",
            "Remove all 2 unused imports"
        ]
    );
    let edit = &actions[0]["edit"]["changes"][uri(&main)][0];
    assert_eq!(
        edit["range"],
        json!({"start": {"line": 1, "character": 0}, "end": {"line": 2, "character": 0}})
    );
    assert_eq!(edit["newText"], "");
    assert_eq!(
        actions[1]["edit"]["changes"][uri(&main)]
            .as_array()
            .unwrap()
            .len(),
        2
    );
    client.stop();
}

/// Applies LSP edits (ASCII text, so columns are bytes) from last to first.
fn apply_edits(text: &str, edits: &Value) -> String {
    let line_starts: Vec<usize> = std::iter::once(0)
        .chain(text.match_indices('\n').map(|(at, _)| at + 1))
        .collect();
    let offset = |position: &Value| {
        line_starts[position["line"].as_u64().unwrap() as usize]
            + position["character"].as_u64().unwrap() as usize
    };
    let mut edits: Vec<&Value> = edits.as_array().unwrap().iter().collect();
    edits.sort_by_key(|edit| std::cmp::Reverse(offset(&edit["range"]["start"])));
    let mut text = text.to_string();
    for edit in edits {
        let (start, end) = (
            offset(&edit["range"]["start"]),
            offset(&edit["range"]["end"]),
        );
        text.replace_range(start..end, edit["newText"].as_str().unwrap());
    }
    text
}

#[test]
fn formatting_the_document_and_a_range() {
    let dir = scratch("format");
    let main = dir.join("main.mdl");
    let text = "mdl 1.4;\nexport float f(float x){\nreturn x*2.0;   // twice\n}\nexport float g(float y)\n{\n  return y+1.0;\n}\n";
    write(&main, text);
    let mut client = Client::start();
    initialize(&mut client, &[&dir], vscode_capabilities(), Value::Null);
    client.open(&main, text);
    let options = json!({"tabSize": 4, "insertSpaces": true});
    let edits = client.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri(&main)}, "options": options}),
    );
    let formatted = apply_edits(text, &edits);
    assert_eq!(
        formatted,
        "mdl 1.4;\nexport float f(float x) {\n    return x * 2.0; // twice\n}\nexport float g(float y)\n{\n    return y + 1.0;\n}\n"
    );
    // Only the lines of the range change.
    let edits = client.request(
        "textDocument/rangeFormatting",
        json!({"textDocument": {"uri": uri(&main)}, "options": options,
               "range": {"start": {"line": 6, "character": 0}, "end": {"line": 6, "character": 5}}}),
    );
    assert_eq!(
        apply_edits(text, &edits),
        "mdl 1.4;\nexport float f(float x){\nreturn x*2.0;   // twice\n}\nexport float g(float y)\n{\n    return y + 1.0;\n}\n"
    );
    // Text with a syntax error is refused with the error's place.
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri(&main), "version": 2}, "contentChanges": [{"text": "mdl 1.4;\nfloat f( { }\n"}]}),
    );
    let id = client.send_request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": uri(&main)}, "options": options}),
    );
    let refused = client.response_to(id);
    let message = refused["error"]["message"].as_str().unwrap();
    assert!(
        message.starts_with("the document cannot be formatted: 2:"),
        "{message}"
    );
    client.stop();
}
