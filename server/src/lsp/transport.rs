//! The base protocol's framing in front of tower-lsp-server. Its codec
//! ends the whole input at the first malformed message; a language
//! server must not stop because one message is bad. This layer reads
//! stdin itself, answers what is malformed with the JSON-RPC error the
//! specification names, finds the next message wherever the stream can
//! be read again, and hands tower-lsp-server only well-formed messages.
//!
//! - a header line longer than [`MAX_HEADER_LINE`] is skipped as it
//!   streams by (never held whole); header fields other than
//!   `Content-Length` and `Content-Type` are ignored;
//! - a missing, malformed or oversized `Content-Length` is answered as a
//!   parse error (id `null`), and reading goes on at the next
//!   `Content-Length` in the stream;
//! - a body that is not JSON is a parse error (-32700); a batch, a
//!   `jsonrpc` other than `"2.0"`, an id that is no number or string, or
//!   a message that is neither a request, a notification nor a response
//!   is an invalid request (-32600);
//! - a request to a `$/` method is answered method-not-found (-32601),
//!   as the specification requires of methods a server does not know;
//! - `exit` ends the server with status 0 after `shutdown`, else 1.
//!
//! Answers of this layer and of tower-lsp-server go to stdout whole
//! messages at a time, under one lock.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use serde_json::{Value, json};
use tokio::io::{AsyncBufReadExt, AsyncRead, AsyncReadExt, AsyncWrite, AsyncWriteExt, BufReader};
use tokio::sync::Mutex;

/// The longest header line kept; longer ones are skipped.
pub const MAX_HEADER_LINE: usize = 8 << 10;

/// The largest message body read (a document of this size is far beyond
/// any MDL module).
pub const MAX_BODY: usize = 256 << 20;

/// What reading the input gave next.
enum Incoming {
    /// A well-formed message: its method, if any, and its body as read.
    Message {
        method: Option<String>,
        body: Vec<u8>,
    },
    /// A malformed one, to be answered with this error.
    Malformed {
        id: Value,
        code: i64,
        message: String,
    },
}

/// How long the server may take to finish after `exit`.
const EXIT_GRACE: std::time::Duration = std::time::Duration::from_secs(1);

/// The JSON-RPC error codes of the specification.
const PARSE_ERROR: i64 = -32700;
const INVALID_REQUEST: i64 = -32600;
const METHOD_NOT_FOUND: i64 = -32601;

/// The input side: framing, then the message's shape.
struct Reader<R> {
    input: BufReader<R>,
    /// The last resynchronization consumed a `Content-Length:` that the
    /// next header line continues.
    pending_marker: bool,
}

/// A header line as read.
enum Line {
    Text(String),
    TooLong,
    End,
}

impl<R: AsyncRead + Unpin> Reader<R> {
    /// The next message or malformed message; `None` at the end of input.
    async fn next(&mut self) -> Option<Incoming> {
        let mut length: Option<usize> = None;
        let mut problem: Option<String> = None;
        let mut fields = 0;
        loop {
            let line = self.line().await;
            if matches!(&line, Line::Text(text) if !text.is_empty())
                || matches!(line, Line::TooLong)
            {
                fields += 1;
            }
            match line {
                Line::End => return None,
                Line::TooLong => {
                    problem.get_or_insert(format!(
                        "a header line is longer than {} KiB",
                        MAX_HEADER_LINE >> 10
                    ));
                }
                Line::Text(line) if line.is_empty() => {
                    // A blank line before any header field is no message.
                    if fields == 0 {
                        continue;
                    }
                    break;
                }
                // A body longer than its Content-Length leaves its rest in
                // front of the next header: the field starts where it is.
                Line::Text(line) => match content_length_field(&line).split_once(':') {
                    Some((name, value)) if name.trim().eq_ignore_ascii_case("content-length") => {
                        match value.trim().parse::<usize>() {
                            Ok(size) if size <= MAX_BODY => length = Some(size),
                            Ok(size) => {
                                problem.get_or_insert(format!(
                                    "a Content-Length of {size} bytes is more than the {} MiB a message may have",
                                    MAX_BODY >> 20
                                ));
                            }
                            Err(_) => {
                                problem.get_or_insert(format!(
                                    "the Content-Length `{}` is no number of bytes",
                                    value.trim()
                                ));
                            }
                        }
                    }
                    // Content-Type and fields of later versions.
                    Some(_) => {}
                    None => {
                        problem.get_or_insert(format!(
                            "`{}` is no header field",
                            line.chars().take(40).collect::<String>()
                        ));
                    }
                },
            }
        }
        match (length, problem) {
            // With its length known, a message is read whatever else its
            // header holds.
            (Some(length), problem) => {
                if let Some(problem) = problem {
                    eprintln!("mdl-lsp: {problem}; the header line is ignored");
                }
                let mut body = vec![0; length];
                self.input.read_exact(&mut body).await.ok()?;
                Some(classify(body))
            }
            (None, problem) => {
                let why = problem.unwrap_or_else(|| "a message has no Content-Length".to_string());
                self.resynchronize().await;
                Some(Incoming::Malformed {
                    id: Value::Null,
                    code: PARSE_ERROR,
                    message: format!("{why}; the input is read again from the next Content-Length"),
                })
            }
        }
    }

    /// One header line without its line end; a line longer than the bound
    /// is consumed without being kept.
    async fn line(&mut self) -> Line {
        let mut line = Vec::new();
        let mut too_long = false;
        loop {
            let buffer = match self.input.fill_buf().await {
                Ok(buffer) if !buffer.is_empty() => buffer,
                _ => return Line::End,
            };
            let (taken, done) = match buffer.iter().position(|b| *b == b'\n') {
                Some(at) => (at + 1, true),
                None => (buffer.len(), false),
            };
            if !too_long {
                line.extend_from_slice(&buffer[..taken]);
                if line.len() > MAX_HEADER_LINE {
                    too_long = true;
                    line = Vec::new();
                }
            }
            self.input.consume(taken);
            if done {
                break;
            }
        }
        if too_long {
            return Line::TooLong;
        }
        while line.last().is_some_and(|b| *b == b'\n' || *b == b'\r') {
            line.pop();
        }
        let text = String::from_utf8_lossy(&line).into_owned();
        if std::mem::take(&mut self.pending_marker) {
            return Line::Text(format!("Content-Length:{text}"));
        }
        Line::Text(text)
    }

    /// Skips to the next `Content-Length`, which is where a message can
    /// start again (a body's end need not be a line's end).
    async fn resynchronize(&mut self) {
        const MARKER: &[u8] = b"Content-Length:";
        let mut matched = 0;
        loop {
            let buffer = match self.input.fill_buf().await {
                Ok(buffer) if !buffer.is_empty() => buffer,
                _ => return,
            };
            let mut consumed = 0;
            let mut found = false;
            for byte in buffer {
                consumed += 1;
                if byte.eq_ignore_ascii_case(&MARKER[matched]) {
                    matched += 1;
                    if matched == MARKER.len() {
                        found = true;
                        break;
                    }
                } else {
                    matched = usize::from(byte.eq_ignore_ascii_case(&MARKER[0]));
                }
            }
            // The marker itself is consumed with what came before it, so
            // the field is read back from what follows: put it in front.
            self.input.consume(consumed);
            if found {
                self.pending_marker = true;
                return;
            }
        }
    }
}

/// The line from its `Content-Length` field on, where one follows other
/// bytes; the line itself otherwise.
fn content_length_field(line: &str) -> &str {
    line.to_ascii_lowercase()
        .find("content-length:")
        .filter(|at| *at > 0 && line.is_char_boundary(*at))
        .map_or(line, |at| &line[at..])
}

/// The shape of a body: JSON, one object, JSON-RPC 2.0, a request, a
/// notification or a response.
fn classify(body: Vec<u8>) -> Incoming {
    let malformed = |id: Value, code, message: &str| Incoming::Malformed {
        id,
        code,
        message: message.to_string(),
    };
    let value: Value = match serde_json::from_slice(&body) {
        Ok(value) => value,
        Err(error) => {
            return malformed(
                Value::Null,
                PARSE_ERROR,
                &format!("the message is not JSON: {error}"),
            );
        }
    };
    let Value::Object(object) = &value else {
        let message = if value.is_array() {
            "batches of messages are not part of the Language Server Protocol"
        } else {
            "a message is a JSON object"
        };
        return malformed(Value::Null, INVALID_REQUEST, message);
    };
    let id = object.get("id").cloned();
    let id_ok = id
        .as_ref()
        .is_none_or(|id| id.is_number() || id.is_string() || id.is_null());
    if !id_ok {
        return malformed(
            Value::Null,
            INVALID_REQUEST,
            "an id is a number or a string",
        );
    }
    let reply_id = id.clone().unwrap_or(Value::Null);
    if object.get("jsonrpc") != Some(&json!("2.0")) {
        return malformed(reply_id, INVALID_REQUEST, "`jsonrpc` must be \"2.0\"");
    }
    match object.get("method") {
        Some(Value::String(method)) => {
            if method.starts_with("$/") && id.is_some() {
                return malformed(
                    reply_id,
                    METHOD_NOT_FOUND,
                    &format!("the server has no method `{method}`"),
                );
            }
            Incoming::Message {
                method: Some(method.clone()),
                body,
            }
        }
        Some(_) => malformed(reply_id, INVALID_REQUEST, "`method` is a string"),
        // A response to a request of the server's.
        None if id.is_some() && (object.contains_key("result") || object.contains_key("error")) => {
            Incoming::Message { method: None, body }
        }
        None => malformed(
            reply_id,
            INVALID_REQUEST,
            "a message is a request, a notification or a response",
        ),
    }
}

/// Serves `service` on stdin and stdout through this layer. Returns the
/// exit status: 1 when `exit` came without a `shutdown` before it.
pub async fn serve<S>(service: S, socket: tower_lsp_server::ClientSocket) -> std::process::ExitCode
where
    S: tower::Service<
            tower_lsp_server::jsonrpc::Request,
            Response = Option<tower_lsp_server::jsonrpc::Response>,
        > + Send
        + 'static,
    S::Error: Into<Box<dyn std::error::Error + Send + Sync>>,
    S::Future: Send,
{
    let stdout = Arc::new(Mutex::new(tokio::io::stdout()));
    let (to_server, server_input) = tokio::io::duplex(64 << 10);
    let (server_output, from_server) = tokio::io::duplex(64 << 10);
    let shutdown = Arc::new(AtomicBool::new(false));
    let exited = Arc::new(AtomicBool::new(false));
    let (sender, receiver) = tokio::sync::mpsc::unbounded_channel();
    let input_ended = Arc::new(tokio::sync::Notify::new());
    read_input_on_a_thread(
        sender,
        shutdown.clone(),
        exited.clone(),
        input_ended.clone(),
    );
    let forwarder = tokio::spawn(forward(receiver, to_server, stdout.clone()));
    let writer = tokio::spawn(copy_output(from_server, stdout.clone()));
    let serving = tower_lsp_server::Server::new(server_input, server_output, socket)
        .concurrency_level(1)
        .serve(service);
    // tower-lsp-server waits for its running handlers before it returns,
    // and one may wait on the client for ever (a configuration request it
    // will not answer after `exit`, or once it is gone): the process ends
    // a moment after `exit` or the end of input, whatever runs.
    tokio::select! {
        () = serving => {}
        () = async {
            input_ended.notified().await;
            tokio::time::sleep(EXIT_GRACE).await;
        } => {}
    }
    // The server's output ends with it: everything it wrote is out.
    let _ = tokio::time::timeout(EXIT_GRACE, writer).await;
    forwarder.abort();
    if exited.load(Ordering::SeqCst) && !shutdown.load(Ordering::SeqCst) {
        std::process::ExitCode::from(1)
    } else {
        std::process::ExitCode::SUCCESS
    }
}

/// Every message of `input` as the transport reads it: its method, or the
/// error a malformed one is answered with.
pub fn read_all(input: &[u8]) -> Vec<Result<Option<String>, (i64, String)>> {
    let Ok(runtime) = tokio::runtime::Builder::new_current_thread().build() else {
        return Vec::new();
    };
    runtime.block_on(async {
        let mut reader = Reader {
            input: BufReader::new(input),
            pending_marker: false,
        };
        let mut read = Vec::new();
        while let Some(incoming) = reader.next().await {
            read.push(match incoming {
                Incoming::Message { method, .. } => Ok(method),
                Incoming::Malformed { code, message, .. } => Err((code, message)),
            });
        }
        read
    })
}

fn frame(body: &[u8]) -> Vec<u8> {
    let mut framed = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    framed.extend_from_slice(body);
    framed
}

async fn write_message(stdout: &Mutex<impl AsyncWrite + Unpin>, framed: &[u8]) -> bool {
    let mut stdout = stdout.lock().await;
    stdout.write_all(framed).await.is_ok() && stdout.flush().await.is_ok()
}

/// What the input thread hands on: a message for the server, or an
/// answer of this layer for the client.
enum Forward {
    ToServer(Vec<u8>),
    ToClient(Vec<u8>),
}

/// Reads the client's messages on a thread of its own, so that reading
/// (and counting document changes, `pending_changes`) goes on while the
/// server's one thread analyses: a burst of edits is read, and
/// coalesced, while the first of them is handled. Ends at the end of
/// input or after `exit`, which closes the server's input, and then
/// notifies `input_ended`.
fn read_input_on_a_thread(
    sender: tokio::sync::mpsc::UnboundedSender<Forward>,
    shutdown: Arc<AtomicBool>,
    exited: Arc<AtomicBool>,
    input_ended: Arc<tokio::sync::Notify>,
) {
    std::thread::spawn(move || {
        let Ok(runtime) = tokio::runtime::Builder::new_current_thread()
            .enable_all()
            .build()
        else {
            return;
        };
        runtime.block_on(read_input(tokio::io::stdin(), sender, shutdown, exited));
        // After `exit`, or at the end of input (the client is gone and will
        // answer nothing a handler waits for), the server ends shortly.
        input_ended.notify_one();
        // A read of stdin still waiting must not hold the thread.
        runtime.shutdown_background();
    });
}

async fn read_input(
    input: impl AsyncRead + Unpin,
    sender: tokio::sync::mpsc::UnboundedSender<Forward>,
    shutdown: Arc<AtomicBool>,
    exited: Arc<AtomicBool>,
) {
    // Each read of tokio's stdin is a trip to a blocking thread: reads of a
    // megabyte, not of 8 KiB, keep a large document's changes from
    // waiting on those trips.
    let mut reader = Reader {
        input: BufReader::with_capacity(1 << 20, input),
        pending_marker: false,
    };
    while let Some(incoming) = reader.next().await {
        match incoming {
            Incoming::Message { method, body } => {
                let exit = method.as_deref() == Some("exit");
                match method.as_deref() {
                    Some("shutdown") => shutdown.store(true, Ordering::SeqCst),
                    Some(method) => super::message_read(method),
                    None => {}
                }
                if exit {
                    exited.store(true, Ordering::SeqCst);
                }
                if sender.send(Forward::ToServer(frame(&body))).is_err() {
                    return;
                }
                // Nothing is read after `exit`.
                if exit {
                    return;
                }
            }
            Incoming::Malformed { id, code, message } => {
                eprintln!("mdl-lsp: a malformed message ({code}): {message}");
                let answer = json!({
                    "jsonrpc": "2.0",
                    "id": id,
                    "error": {"code": code, "message": message},
                });
                if sender
                    .send(Forward::ToClient(frame(answer.to_string().as_bytes())))
                    .is_err()
                {
                    return;
                }
            }
        }
    }
}

/// Hands the input thread's messages to the server and its answers to
/// the client, in the order read.
async fn forward(
    mut receiver: tokio::sync::mpsc::UnboundedReceiver<Forward>,
    mut to_server: impl AsyncWrite + Unpin,
    stdout: Arc<Mutex<impl AsyncWrite + Unpin>>,
) {
    while let Some(item) = receiver.recv().await {
        let delivered = match item {
            Forward::ToServer(framed) => to_server.write_all(&framed).await.is_ok(),
            Forward::ToClient(framed) => write_message(&stdout, &framed).await,
        };
        if !delivered {
            return;
        }
    }
}

/// Copies the server's messages to stdout, a whole message at a time.
async fn copy_output(
    from_server: impl AsyncRead + Unpin,
    stdout: Arc<Mutex<impl AsyncWrite + Unpin>>,
) {
    let mut reader = BufReader::new(from_server);
    loop {
        let mut length = None;
        loop {
            let mut line = String::new();
            match reader.read_line(&mut line).await {
                Ok(0) | Err(_) => return,
                Ok(_) => {}
            }
            let line = line.trim_end();
            if line.is_empty() {
                break;
            }
            if let Some((name, value)) = line.split_once(':')
                && name.eq_ignore_ascii_case("content-length")
            {
                length = value.trim().parse::<usize>().ok();
            }
        }
        let Some(length) = length else { continue };
        let mut body = vec![0; length];
        if reader.read_exact(&mut body).await.is_err() {
            return;
        }
        if !write_message(&stdout, &frame(&body)).await {
            return;
        }
    }
}
