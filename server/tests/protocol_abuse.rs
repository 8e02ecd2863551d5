//! The language server under abuse, over real stdio: malformed framing and
//! messages are answered with the JSON-RPC error the specification names
//! and the server reads on; `$/` requests get method-not-found; `exit`
//! without `shutdown` ends with status 1; a burst of edits is analysed
//! once.

mod lsp_client;

use lsp_client::{Client, uri, vscode_capabilities};
use serde_json::{Value, json};

fn started() -> Client {
    let mut client = Client::start();
    client.request(
        "initialize",
        json!({"processId": null, "rootUri": null, "capabilities": vscode_capabilities()}),
    );
    client.notify("initialized", json!({}));
    client
}

/// The next message that is a response to `id` (errors included).
fn answer_to(client: &mut Client, id: Value) -> Value {
    client.response_with_id(&id)
}

/// The server still answers a request correctly.
fn still_serves(client: &mut Client) {
    let result = client.request("shutdown", Value::Null);
    assert_eq!(result, Value::Null);
    // `shutdown` can be asked once; the server ends with the next `exit`.
}

fn framed(body: &str) -> Vec<u8> {
    format!("Content-Length: {}\r\n\r\n{body}", body.len()).into_bytes()
}

#[test]
fn malformed_messages_are_answered_and_the_server_reads_on() {
    let mut client = started();
    // Not JSON: a parse error with id null.
    client.send_raw(&framed("{not json"));
    let answer = answer_to(&mut client, Value::Null);
    assert_eq!(answer["error"]["code"], -32700, "{answer}");
    // A batch.
    client.send_raw(&framed(r#"[{"jsonrpc":"2.0","id":1,"method":"shutdown"}]"#));
    let answer = answer_to(&mut client, Value::Null);
    assert_eq!(answer["error"]["code"], -32600, "{answer}");
    assert!(
        answer["error"]["message"]
            .as_str()
            .unwrap()
            .contains("batch")
    );
    // A wrong `jsonrpc`: answered with the request's id.
    client.send_raw(&framed(r#"{"jsonrpc":"1.0","id":71,"method":"shutdown"}"#));
    let answer = answer_to(&mut client, json!(71));
    assert_eq!(answer["error"]["code"], -32600, "{answer}");
    // An object as the id.
    client.send_raw(&framed(
        r#"{"jsonrpc":"2.0","id":{"a":1},"method":"shutdown"}"#,
    ));
    let answer = answer_to(&mut client, Value::Null);
    assert_eq!(answer["error"]["code"], -32600, "{answer}");
    // A request to an unknown `$/` method.
    client.send_raw(&framed(r#"{"jsonrpc":"2.0","id":72,"method":"$/unknown"}"#));
    let answer = answer_to(&mut client, json!(72));
    assert_eq!(answer["error"]["code"], -32601, "{answer}");
    // A Content-Length that is no number, then a good message glued on.
    let mut bytes = b"Content-Length: twelve\r\n\r\n{\"x\":1}".to_vec();
    bytes.extend(framed(r#"{"jsonrpc":"2.0","id":73,"method":"$/again"}"#));
    client.send_raw(&bytes);
    let answer = answer_to(&mut client, Value::Null);
    assert_eq!(answer["error"]["code"], -32700, "{answer}");
    let answer = answer_to(&mut client, json!(73));
    assert_eq!(answer["error"]["code"], -32601, "{answer}");
    // No Content-Length at all.
    let mut bytes = b"Content-Type: application/vscode-jsonrpc; charset=utf-8\r\n\r\n{}".to_vec();
    bytes.extend(framed(r#"{"jsonrpc":"2.0","id":74,"method":"$/again"}"#));
    client.send_raw(&bytes);
    let answer = answer_to(&mut client, Value::Null);
    assert_eq!(answer["error"]["code"], -32700, "{answer}");
    assert_eq!(answer_to(&mut client, json!(74))["error"]["code"], -32601);
    // An unknown header field and a header line of a megabyte are skipped.
    let body = r#"{"jsonrpc":"2.0","id":75,"method":"$/again"}"#;
    let mut bytes = format!("X-Unknown: 1\r\nContent-Length: {}\r\n", body.len()).into_bytes();
    bytes.extend(b"X-Huge: ");
    bytes.extend(std::iter::repeat_n(b'a', 1 << 20));
    bytes.extend(b"\r\n\r\n");
    bytes.extend(body.as_bytes());
    client.send_raw(&bytes);
    assert_eq!(answer_to(&mut client, json!(75))["error"]["code"], -32601);
    // An oversized Content-Length.
    let mut bytes = b"Content-Length: 99999999999\r\n\r\n".to_vec();
    bytes.extend(framed(r#"{"jsonrpc":"2.0","id":76,"method":"$/again"}"#));
    client.send_raw(&bytes);
    assert_eq!(answer_to(&mut client, Value::Null)["error"]["code"], -32700);
    assert_eq!(answer_to(&mut client, json!(76))["error"]["code"], -32601);

    // A Content-Length shorter than its body: the rest of the body runs
    // into the next header, whose message is still read.
    let mut bytes = b"Content-Length: 5\r\n\r\n{\"jsonrpc\":\"2.0\"}".to_vec();
    bytes.extend(framed(r#"{"jsonrpc":"2.0","id":77,"method":"$/again"}"#));
    client.send_raw(&bytes);
    assert_eq!(answer_to(&mut client, Value::Null)["error"]["code"], -32700);
    assert_eq!(answer_to(&mut client, json!(77))["error"]["code"], -32601);

    still_serves(&mut client);
    client.notify("exit", Value::Null);
    let status = client.close_and_wait();
    assert_eq!(status.code(), Some(0), "exit after shutdown");
}

/// A client that goes away (its editor killed, or quit before `exit`)
/// ends the server, even while a handler waits on that client: here the
/// `workspace/configuration` request sent after `initialized`.
#[test]
fn the_end_of_input_ends_the_server_while_it_waits_on_the_client() {
    let client = started();
    let status = client.close_and_wait_at_most(std::time::Duration::from_secs(20));
    assert!(
        status.is_some(),
        "the server did not end after its input did"
    );
}

#[test]
fn exit_without_shutdown_ends_with_status_1() {
    let mut client = started();
    client.notify("exit", Value::Null);
    let status = client.close_and_wait();
    assert_eq!(status.code(), Some(1));
}

#[test]
fn a_burst_of_edits_is_analysed_once_and_then_a_hover_is_answered() {
    let dir = std::env::temp_dir().join(format!("mdl-lsp-burst-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("m.mdl");
    let text = "mdl 1.4;\nexport float f(float x) { return x; }\n";
    std::fs::write(&path, text).unwrap();
    let mut client = started();
    let opened = client.open(&path, text);
    assert_eq!(opened["diagnostics"], json!([]));
    // 500 edits in one write, each appending a space to the line: the
    // server reads them while it handles the first.
    let mut bytes = Vec::new();
    for version in 2..=501 {
        let change = json!({
            "jsonrpc": "2.0",
            "method": "textDocument/didChange",
            "params": {
                "textDocument": {"uri": uri(&path), "version": version},
                "contentChanges": [{
                    "range": {"start": {"line": 1, "character": 0}, "end": {"line": 1, "character": 0}},
                    "text": " "
                }]
            }
        });
        bytes.extend(framed(&change.to_string()));
    }
    let hover = json!({
        "jsonrpc": "2.0", "id": 900, "method": "textDocument/hover",
        "params": {"textDocument": {"uri": uri(&path)}, "position": {"line": 1, "character": 521}}
    });
    bytes.extend(framed(&hover.to_string()));
    client.send_raw(&bytes);
    let answer = answer_to(&mut client, json!(900));
    assert!(answer.get("error").is_none(), "{answer}");
    // Every edit was applied: the hover found the parameter 500 columns on.
    assert!(
        answer["result"]["contents"].to_string().contains("float"),
        "{answer}"
    );
    // The diagnostics of the last version come, after as few analyses as
    // the pipe allows (publications of one burst, not one per edit).
    let mut publications = 0;
    loop {
        let published = client.diagnostics_for(&uri(&path));
        publications += 1;
        if published["version"] == 501 {
            break;
        }
    }
    assert!(
        publications < 10,
        "{publications} publications for one burst of 500 edits"
    );
    client.stop();
}
