//! A JSON-RPC client of `mdl-lsp` over real stdio, shared by the language
//! server's tests and its stdio benchmark.

#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::time::Duration;

use serde_json::{Value, json};

pub fn uri(path: &Path) -> String {
    format!("file://{}", path.display())
}

pub struct Client {
    pub child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
    pub next_id: i64,
    /// Notifications read while waiting for responses.
    pub pending: Vec<Value>,
    /// The requests the server sent (configuration, registrations,
    /// progress tokens), in order.
    pub server_requests: Vec<Value>,
    /// The result to answer a server request of each method with (null
    /// for the others).
    pub replies: std::collections::HashMap<String, Value>,
}

impl Client {
    pub fn start() -> Client {
        Self::start_with_env(&[])
    }

    /// A server with these environment variables set.
    pub fn start_with_env(variables: &[(&str, &Path)]) -> Client {
        let mut command = Command::new(env!("CARGO_BIN_EXE_mdl-lsp"));
        command
            .env_remove("MDL_SYSTEM_PATH")
            .env_remove("MDL_USER_PATH");
        for (name, value) in variables {
            command.env(name, value);
        }
        let mut child = command
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("mdl-lsp starts");
        let stdin = child.stdin.take().unwrap();
        let stdout = BufReader::new(child.stdout.take().unwrap());
        // A server that stops answering must not hang the test run.
        let id = child.id();
        std::thread::spawn(move || {
            std::thread::sleep(Duration::from_secs(120));
            let _ = Command::new("kill").arg("-9").arg(id.to_string()).status();
        });
        Client {
            child,
            stdin,
            stdout,
            next_id: 1,
            pending: Vec::new(),
            server_requests: Vec::new(),
            replies: std::collections::HashMap::new(),
        }
    }

    /// Writes bytes as they are, framing or not.
    pub fn send_raw(&mut self, bytes: &[u8]) {
        self.stdin.write_all(bytes).unwrap();
        self.stdin.flush().unwrap();
    }

    /// Closes the server's input and waits for it to end; its status.
    pub fn close_and_wait(mut self) -> std::process::ExitStatus {
        drop(self.stdin);
        self.child.wait().unwrap()
    }

    /// Closes the server's input and waits at most `limit` for it to end;
    /// its status, or `None` (and the server killed) when it did not end.
    pub fn close_and_wait_at_most(
        mut self,
        limit: std::time::Duration,
    ) -> Option<std::process::ExitStatus> {
        drop(self.stdin);
        let started = std::time::Instant::now();
        while started.elapsed() < limit {
            if let Some(status) = self.child.try_wait().unwrap() {
                return Some(status);
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
        None
    }

    pub fn send(&mut self, message: &Value) {
        let body = message.to_string();
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).unwrap();
        self.stdin.flush().unwrap();
    }

    pub fn read(&mut self) -> Value {
        let mut length = None;
        loop {
            let mut line = String::new();
            assert!(
                self.stdout.read_line(&mut line).unwrap() > 0,
                "the server closed its output"
            );
            let line = line.trim_end();
            if line.is_empty() {
                break;
            }
            if let Some(value) = line.strip_prefix("Content-Length: ") {
                length = Some(value.parse::<usize>().unwrap());
            }
        }
        let mut body = vec![0; length.expect("a Content-Length header")];
        self.stdout.read_exact(&mut body).unwrap();
        serde_json::from_slice(&body).unwrap()
    }

    pub fn notify(&mut self, method: &str, params: Value) {
        self.send(&json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    pub fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.send_request(method, params);
        let message = self.response_to(id);
        assert!(message.get("error").is_none(), "{message}");
        message["result"].clone()
    }

    /// Sends a request and, in the same write, its `$/cancelRequest`, so
    /// that the server reads the cancellation before it can answer;
    /// returns the request's id.
    pub fn send_cancelled_request(&mut self, method: &str, params: Value) -> i64 {
        let id = self.next_id;
        self.next_id += 1;
        let mut bytes = String::new();
        for message in [
            json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}),
            json!({"jsonrpc": "2.0", "method": "$/cancelRequest", "params": {"id": id}}),
        ] {
            let body = message.to_string();
            bytes.push_str(&format!("Content-Length: {}\r\n\r\n{body}", body.len()));
        }
        self.stdin.write_all(bytes.as_bytes()).unwrap();
        self.stdin.flush().unwrap();
        id
    }

    /// Sends a request without waiting; returns its id.
    pub fn send_request(&mut self, method: &str, params: Value) -> i64 {
        let id = self.next_id;
        self.next_id += 1;
        self.send(&json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        id
    }

    /// The next response whose id is `id` (any JSON value, `null` for the
    /// answers to malformed messages), answering the server's own requests
    /// and keeping its notifications meanwhile.
    pub fn response_with_id(&mut self, id: &Value) -> Value {
        loop {
            let message = self.next_message();
            if message.get("id") == Some(id) && message.get("method").is_none() {
                return message;
            }
            self.pending.push(message);
        }
    }

    /// The whole response to request `id` (result or error), answering the
    /// server's own requests meanwhile.
    pub fn response_to(&mut self, id: i64) -> Value {
        loop {
            let message = self.next_message();
            if message.get("id") == Some(&json!(id)) && message.get("method").is_none() {
                return message;
            }
            self.pending.push(message);
        }
    }

    /// The next message that is not a request from the server; those are
    /// answered from `replies` and recorded.
    fn next_message(&mut self) -> Value {
        loop {
            let message = self.read();
            if message.get("id").is_some() && message.get("method").is_some() {
                let method = message["method"].as_str().unwrap_or_default().to_string();
                let result = self.replies.get(&method).cloned().unwrap_or(Value::Null);
                let reply = json!({"jsonrpc": "2.0", "id": message["id"], "result": result});
                self.send(&reply);
                self.server_requests.push(message);
                continue;
            }
            return message;
        }
    }

    /// The first notification of `method` read so far or next, removed.
    pub fn notification(&mut self, method: &str, accept: impl Fn(&Value) -> bool) -> Value {
        loop {
            if let Some(at) = self
                .pending
                .iter()
                .position(|m| m["method"] == method && accept(&m["params"]))
            {
                return self.pending.remove(at)["params"].clone();
            }
            let message = self.next_message();
            self.pending.push(message);
        }
    }

    /// The next diagnostics published for `uri`.
    pub fn diagnostics_for(&mut self, uri: &str) -> Value {
        self.notification("textDocument/publishDiagnostics", |params| {
            params["uri"] == uri
        })
    }

    pub fn stop(mut self) {
        self.request("shutdown", Value::Null);
        self.notify("exit", Value::Null);
        let status = self.child.wait().unwrap();
        assert!(status.success(), "{status}");
    }
}

impl Client {
    /// Opens a document (version 1) and returns the diagnostics published
    /// for it.
    pub fn open(&mut self, path: &Path, text: &str) -> Value {
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri(path), "languageId": "mdl", "version": 1, "text": text}}),
        );
        self.diagnostics_for(&uri(path))
    }

    /// The next diagnostics published for `uri` at `version`.
    pub fn diagnostics_for_version(&mut self, uri: &str, version: i64) -> Value {
        loop {
            let published = self.diagnostics_for(uri);
            if published["version"] == version {
                return published;
            }
        }
    }

    /// The server's resident memory, where `/proc` tells it.
    pub fn resident_kib(&self) -> Option<u64> {
        let status = std::fs::read_to_string(format!("/proc/{}/status", self.child.id())).ok()?;
        status
            .lines()
            .find_map(|line| line.strip_prefix("VmRSS:"))
            .and_then(|value| value.trim().trim_end_matches("kB").trim().parse().ok())
    }
}

/// The client capabilities VS Code (1.9x) sends, in the parts the server
/// reads: UTF-16 only, snippets, pulled configuration, watchers with
/// relative patterns, progress.
pub fn vscode_capabilities() -> Value {
    json!({
        "general": {"positionEncodings": ["utf-16"]},
        "workspace": {
            "configuration": true,
            "workspaceFolders": true,
            "didChangeConfiguration": {"dynamicRegistration": true},
            "didChangeWatchedFiles": {"dynamicRegistration": true, "relativePatternSupport": true},
            "semanticTokens": {"refreshSupport": true},
            "diagnostics": {"refreshSupport": true}
        },
        "textDocument": {
            "synchronization": {"dynamicRegistration": true, "didSave": true},
            "completion": {
                "completionItem": {"snippetSupport": true, "documentationFormat": ["markdown", "plaintext"],
                    "resolveSupport": {"properties": ["documentation", "detail"]}},
                "contextSupport": true
            },
            "hover": {"contentFormat": ["markdown", "plaintext"]},
            "publishDiagnostics": {"relatedInformation": true, "versionSupport": true,
                "codeDescriptionSupport": true, "tagSupport": {"valueSet": [1, 2]}},
            "semanticTokens": {"requests": {"range": true, "full": {"delta": true}},
                "tokenTypes": [], "tokenModifiers": [], "formats": ["relative"]},
            "diagnostic": {"dynamicRegistration": true, "relatedDocumentSupport": false}
        },
        "window": {"workDoneProgress": true, "showMessage": {}, "showDocument": {"support": true}}
    })
}

/// The client capabilities Neovim (0.11) sends, in the parts the server
/// reads: UTF-8 offered first, pulled configuration, watchers without
/// relative patterns, progress, no snippets by default, pulled diagnostics
/// without `workspace/diagnostic/refresh`.
pub fn neovim_capabilities() -> Value {
    json!({
        "general": {"positionEncodings": ["utf-8", "utf-16", "utf-32"]},
        "workspace": {
            "configuration": true,
            "workspaceFolders": true,
            "didChangeWatchedFiles": {"dynamicRegistration": true, "relativePatternSupport": false},
            "semanticTokens": {"refreshSupport": true}
        },
        "textDocument": {
            "synchronization": {"didSave": true, "willSave": true},
            "completion": {"completionItem": {"snippetSupport": false}},
            "hover": {"contentFormat": ["markdown", "plaintext"]},
            "publishDiagnostics": {"relatedInformation": true, "tagSupport": {"valueSet": [1, 2]}},
            "semanticTokens": {"requests": {"range": false, "full": {"delta": true}},
                "tokenTypes": [], "tokenModifiers": [], "formats": ["relative"]},
            "diagnostic": {"dynamicRegistration": false, "tagSupport": {"valueSet": [1, 2]}}
        },
        "window": {"workDoneProgress": true, "showMessage": {}}
    })
}
