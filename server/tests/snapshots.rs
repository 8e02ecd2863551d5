//! Snapshot tests over stdio: the hovers at the `$0` markers of a fixture
//! and its semantic tokens, decoded with the server's legend. Run with
//! `UPDATE_EXPECT=1` to rewrite the snapshots after a deliberate change.

mod lsp_client;

use std::path::PathBuf;

use expect_test::{Expect, expect};
use lsp_client::{Client, uri, vscode_capabilities};
use serde_json::{Value, json};

const FIXTURE: &str = r#"mdl 1.4;
import ::df::*;
import ::anno::*;

// A struct, an enum and a constant.
export struct $0layer { float weight; color ti$0nt; };
export enum finish { matte, glossy = 3 };
const float3 UP = float3(0.0, 1.0, 0.0);

export float3 scaled(float3 v, uniform float $0factor = 2.0)
[[ anno::description("Scales a vector") ]]
{
    return v * factor + U$0P;
}

export material plastic(
    color tint = color(0.8)
        [[ anno::display_name("Tint"), anno::hard_range(color(0.0), color(1.0)) ]],
    finish f = glo$0ssy
) = material(
    surface: material_surface(
        scattering: df::diffuse_ref$0lection_bsdf(tint: tint, roughness: f == matte ? 1.0 : 0.0)
    )
);

export col$0or shade(layer l) { return l.t$0int * l.weight; }

// Section 12.4: the hover names the overload the call resolved to.
float pick(float a) { return a; }
float pick(int a) { return float(a); }
export float picked() { return pi$0ck(2); }
"#;

/// The fixture without its markers, and the markers' (line, UTF-16 column)
/// positions.
fn markers(fixture: &str) -> (String, Vec<(u32, u32)>) {
    let mut text = String::new();
    let mut positions = Vec::new();
    for (line_number, line) in fixture.split_inclusive('\n').enumerate() {
        let mut rest = line;
        let mut column = 0;
        while let Some(at) = rest.find("$0") {
            text.push_str(&rest[..at]);
            column += rest[..at].encode_utf16().count() as u32;
            positions.push((line_number as u32, column));
            rest = &rest[at + 2..];
        }
        text.push_str(rest);
    }
    (text, positions)
}

/// A server with the fixture open: the client, the file, its text, the
/// markers and the `initialize` result.
fn session(name: &str) -> (Client, PathBuf, String, Vec<(u32, u32)>, Value) {
    let dir = std::env::temp_dir().join(format!("mdl-lsp-snapshots-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let dir = std::fs::canonicalize(dir).unwrap();
    let (text, positions) = markers(FIXTURE);
    let main = dir.join("main.mdl");
    std::fs::write(&main, &text).unwrap();
    let mut client = Client::start();
    let initialized = client.request(
        "initialize",
        json!({"processId": null, "workspaceFolders": [{"uri": uri(&dir), "name": "snapshots"}],
               "capabilities": vscode_capabilities()}),
    );
    client.notify("initialized", json!({}));
    let published = client.open(&main, &text);
    assert_eq!(
        published["diagnostics"],
        json!([]),
        "the fixture is valid MDL"
    );
    (client, main, text, positions, initialized)
}

fn check(actual: String, expected: Expect) {
    expected.assert_eq(&actual);
}

#[test]
fn hovers() {
    let (mut client, main, text, positions, _) = session("hover");
    let lines: Vec<&str> = text.lines().collect();
    let mut rendered = String::new();
    for (line, character) in positions {
        let hover = client.request(
            "textDocument/hover",
            json!({"textDocument": {"uri": uri(&main)}, "position": {"line": line, "character": character}}),
        );
        let word_end = lines[line as usize][character as usize..]
            .find(|c: char| !c.is_alphanumeric() && c != '_')
            .map_or(lines[line as usize].len(), |end| character as usize + end);
        let word_start = lines[line as usize][..character as usize]
            .rfind(|c: char| !c.is_alphanumeric() && c != '_')
            .map_or(0, |start| start + 1);
        rendered.push_str(&format!(
            "## {}:{} `{}`\n{}\n\n",
            line + 1,
            character,
            &lines[line as usize][word_start..word_end],
            hover["contents"]["value"].as_str().unwrap_or("(nothing)")
        ));
    }
    client.stop();
    check(
        rendered,
        expect![[r###"
            ## 6:14 `layer`
            ```mdl
            struct layer { float weight; color tint; };
            ```

            struct type

            ## 6:44 `tint`
            ```mdl
            color tint
            ```

            field of struct `layer`

            ## 10:45 `factor`
            ```mdl
            factor: float
            ```

            parameter

            ## 13:25 `UP`
            ```mdl
            UP: float3
            ```

            value: `float3(0.0, 1.0, 0.0)`

            constant

            ## 19:18 `glossy`
            ```mdl
            glossy: finish
            ```

            value: `3`

            enum value

            ## 22:35 `diffuse_reflection_bsdf`
            ```mdl
            bsdf diffuse_reflection_bsdf(
                color          tint      = color(1.0),
                float          roughness = 0.0,
                uniform string handle    = ""
            )
            ```

            function (MDL 1.4 section 21.1.1)

            ## 26:10 `color`
            ```mdl
            color
            ```

            built-in type (MDL 1.4 section 6.11)

            ## 26:40 `tint`
            ```mdl
            color tint
            ```

            field of `layer`

            ## 31:33 `pick`
            ```mdl
            float pick(int a)
            ```

            function

        "###]],
    );
}

#[test]
fn semantic_tokens() {
    let (mut client, main, text, _, initialized) = session("tokens");
    let tokens = client.request(
        "textDocument/semanticTokens/full",
        json!({"textDocument": {"uri": uri(&main)}}),
    );
    let legend = &initialized["capabilities"]["semanticTokensProvider"]["legend"];
    let types: Vec<&str> = legend["tokenTypes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap())
        .collect();
    let modifiers: Vec<&str> = legend["tokenModifiers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_str().unwrap())
        .collect();
    let lines: Vec<Vec<u16>> = text
        .lines()
        .map(|line| line.encode_utf16().collect())
        .collect();
    let data: Vec<u64> = tokens["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    let (mut line, mut start) = (0u64, 0u64);
    let mut rendered = String::new();
    for token in data.chunks(5) {
        if token[0] > 0 {
            line += token[0];
            start = token[1];
        } else {
            start += token[1];
        }
        let units = &lines[line as usize][start as usize..(start + token[2]) as usize];
        let names: Vec<&str> = modifiers
            .iter()
            .enumerate()
            .filter(|(bit, _)| token[4] & (1 << bit) != 0)
            .map(|(_, name)| *name)
            .collect();
        rendered.push_str(&format!(
            "{}:{} {} {}{}\n",
            line + 1,
            start,
            String::from_utf16_lossy(units),
            types[token[3] as usize],
            if names.is_empty() {
                String::new()
            } else {
                format!(" [{}]", names.join(", "))
            }
        ));
    }
    client.stop();
    check(
        rendered,
        expect![[r#"
            6:14 layer struct [declaration]
            6:28 weight property [declaration]
            6:42 tint property [declaration]
            7:12 finish enum [declaration]
            7:21 matte enumMember [declaration, readonly]
            7:28 glossy enumMember [declaration, readonly]
            8:13 UP variable [declaration, readonly]
            10:14 scaled function [declaration]
            10:28 v parameter [declaration]
            10:45 factor parameter [declaration, uniform]
            11:3 anno namespace
            11:9 description decorator [defaultLibrary]
            13:11 v parameter
            13:15 factor parameter [uniform]
            13:24 UP variable [readonly]
            16:16 plastic material [declaration]
            17:10 tint parameter [declaration]
            18:11 anno namespace
            18:17 display_name decorator [defaultLibrary]
            18:39 anno namespace
            18:45 hard_range decorator [defaultLibrary]
            19:4 finish enum
            19:11 f parameter [declaration]
            19:15 glossy enumMember [readonly]
            22:20 df namespace
            22:24 diffuse_reflection_bsdf function [defaultLibrary]
            22:54 tint parameter
            22:71 f parameter
            22:76 matte enumMember [readonly]
            26:13 shade function [declaration]
            26:19 layer struct
            26:25 l parameter [declaration]
            26:37 l parameter
            26:39 tint property
            26:46 l parameter
            26:48 weight property
            29:6 pick function [declaration]
            29:17 a parameter [declaration]
            29:29 a parameter
            30:6 pick function [declaration]
            30:15 a parameter [declaration]
            30:33 a parameter
            31:13 picked function [declaration]
            31:31 pick function
        "#]],
    );
}

#[test]
fn document_symbols() {
    let (mut client, main, _, _, _) = session("symbols");
    let symbols = client.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": uri(&main)}}),
    );
    fn render(symbols: &Value, depth: usize, out: &mut String) {
        for symbol in symbols.as_array().into_iter().flatten() {
            out.push_str(&format!(
                "{}{} ({}, kind {}) line {}\n",
                "  ".repeat(depth),
                symbol["name"].as_str().unwrap(),
                symbol["detail"].as_str().unwrap_or(""),
                symbol["kind"],
                symbol["selectionRange"]["start"]["line"].as_u64().unwrap() + 1
            ));
            render(&symbol["children"], depth + 1, out);
        }
    }
    let mut rendered = String::new();
    render(&symbols, 0, &mut rendered);
    client.stop();
    check(
        rendered,
        expect![[r#"
        layer (struct type, kind 23) line 6
          weight (float, kind 8) line 6
          tint (color, kind 8) line 6
        finish (enum type, kind 10) line 7
          matte (enum value, kind 22) line 7
          glossy (enum value, kind 22) line 7
        UP (constant, kind 14) line 8
        scaled (function, kind 12) line 10
        plastic (material, kind 19) line 16
        shade (function, kind 12) line 26
        pick (function, kind 12) line 29
        pick (function, kind 12) line 30
        picked (function, kind 12) line 31
    "#]],
    );
}
