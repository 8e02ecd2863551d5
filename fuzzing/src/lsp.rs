//! The language server in one process: its framing on any bytes, and its
//! handlers on any sequence of messages.
//!
//! `lsp_messages` reads its input as one JSON message a line. Each line
//! that is a JSON object becomes a message: `"jsonrpc": "2.0"` is set, a
//! request gets the next id and a notification none, so mutations reach
//! the handlers instead of dying in the framing (which `lsp_framing`
//! covers). The session starts with `initialize` and `initialized` and
//! ends with `shutdown` and `exit`; the server's own requests to the
//! client are answered with `null`.
//!
//! Every string of the input that names a place (under a key that holds
//! `uri` or `path`: documents, workspace folders, search paths, the
//! preview's binary, a screenshot's file) is moved into this process'
//! scratch folder, keeping its last component, so that a fuzzed message
//! neither indexes the whole file system nor writes or runs anything
//! outside the scratch folder.

use std::path::Path;

use futures::{SinkExt, StreamExt};
use serde_json::{Map, Value, json};
use tower::{Service, ServiceExt};
use tower_lsp_server::jsonrpc::{Request, Response};

use crate::input::{scratch_folder, text};

/// The notifications of the protocol and of this server: these get no id.
const NOTIFICATIONS: &[&str] = &[
    "initialized",
    "exit",
    "textDocument/didOpen",
    "textDocument/didChange",
    "textDocument/didClose",
    "textDocument/didSave",
    "textDocument/willSave",
    "workspace/didChangeConfiguration",
    "workspace/didChangeWatchedFiles",
    "workspace/didChangeWorkspaceFolders",
    "$/cancelRequest",
    "$/setTrace",
    "$/progress",
    "window/workDoneProgress/cancel",
    mdl_lsp::lsp::CURSOR_MOVED_NOTIFICATION,
];

/// The target `lsp_framing`: the transport's reader on any bytes ends, and
/// every malformed message is answered with one of the specification's
/// error codes.
pub fn framing(data: &[u8]) {
    for message in mdl_lsp::lsp::read_messages(data) {
        if let Err((code, message)) = message {
            assert!(
                [-32700, -32600, -32601].contains(&code),
                "a malformed message is answered with the code {code}: {message}"
            );
        }
    }
}

/// The target `lsp_messages`.
pub fn message_sequence(data: &[u8]) {
    let folder = scratch_folder("lsp");
    let mut messages = vec![
        json!({"method": "initialize", "params": {
            "processId": null,
            "rootUri": file_uri(&folder.join("workspace")),
            "capabilities": {"general": {"positionEncodings": ["utf-16"]}},
            "initializationOptions": {"preview": {"path": folder.join("no-preview").to_string_lossy()}},
        }}),
        json!({"method": "initialized", "params": {}}),
    ];
    messages.extend(
        text(data)
            .lines()
            .filter_map(|line| serde_json::from_str::<Value>(line).ok())
            .filter(Value::is_object),
    );
    messages.push(json!({"method": "shutdown"}));
    messages.push(json!({"method": "exit"}));
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_all()
        // The server's waits (a burst's quiet time, a client's answer)
        // pass at once when nothing else can run.
        .start_paused(true)
        .build()
        .expect("a runtime starts");
    runtime.block_on(serve(messages, &folder));
    runtime.shutdown_background();
}

async fn serve(messages: Vec<Value>, folder: &Path) {
    let (mut service, socket) = mdl_lsp::lsp::service();
    let (mut requests, mut answers) = socket.split();
    let answering = tokio::spawn(async move {
        while let Some(request) = requests.next().await {
            if let Some(id) = request.id() {
                let answer = Response::from_ok(id.clone(), Value::Null);
                if answers.send(answer).await.is_err() {
                    return;
                }
            }
        }
    });
    for (id, mut message) in messages.into_iter().enumerate() {
        let Some(object) = message.as_object_mut() else {
            continue;
        };
        let method = object
            .get("method")
            .and_then(Value::as_str)
            .unwrap_or_default()
            .to_string();
        object.insert("jsonrpc".into(), json!("2.0"));
        if NOTIFICATIONS.contains(&method.as_str()) {
            object.remove("id");
        } else {
            object.insert("id".into(), json!(id));
        }
        keep_places_in(object, folder, false);
        let Ok(request) = serde_json::from_value::<Request>(message) else {
            continue;
        };
        mdl_lsp::lsp::message_read(&method);
        let Ok(ready) = service.ready().await else {
            break;
        };
        if ready.call(request).await.is_err() {
            break;
        }
    }
    answering.abort();
}

/// Moves every string under a key that names a place into `folder`.
fn keep_places_in(object: &mut Map<String, Value>, folder: &Path, inside_place: bool) {
    for (key, value) in object.iter_mut() {
        let key = key.to_ascii_lowercase();
        let place = inside_place || key.contains("uri") || key.contains("path");
        keep_place(value, folder, place);
    }
}

fn keep_place(value: &mut Value, folder: &Path, place: bool) {
    match value {
        Value::String(text) if place => {
            let last = text
                .rsplit(['/', '\\'])
                .next()
                .unwrap_or_default()
                .chars()
                .filter(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-'))
                .take(64)
                .collect::<String>();
            let last = match last.trim_matches('.') {
                "" => "document.mdl".to_string(),
                _ => last,
            };
            let path = folder.join("workspace").join(last);
            *text = if text.starts_with("file:") {
                file_uri(&path)
            } else {
                path.to_string_lossy().into_owned()
            };
        }
        Value::Array(items) => {
            for item in items {
                keep_place(item, folder, place);
            }
        }
        Value::Object(object) => keep_places_in(object, folder, place),
        _ => {}
    }
}

fn file_uri(path: &Path) -> String {
    format!("file://{}", path.to_string_lossy())
}
