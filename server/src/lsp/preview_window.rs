//! The material preview: one `mdl-preview window --live` process per
//! server, opened by the `mdl.previewMaterial` command. It runs in a
//! process of its own, so that a GPU failure or a closed window never
//! takes the language server down, and a preview that crashed can be
//! opened again; the server learns when it exits and says so in the
//! client's log. Through the live link (`docs/preview.md`, "The live
//! link": JSON lines on the window's standard input and output) the
//! window gets the text of every open document as the editor has it, and
//! switches material without a new process.

use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::sync::{Arc, Mutex};

use serde_json::json;
use tokio::io::{AsyncBufReadExt, AsyncWriteExt, BufReader};
use tokio::sync::mpsc;
use tower_lsp_server::Client;
use tower_lsp_server::ls_types::MessageType;

/// The version of the live link's messages this server writes.
const PROTOCOL: u32 = 1;

/// The binary's file name on this platform.
const BINARY: &str = if cfg!(windows) {
    "mdl-preview.exe"
} else {
    "mdl-preview"
};

/// What to show: a material of a module file, with the server's search roots.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PreviewRequest {
    pub binary: PathBuf,
    pub module: PathBuf,
    pub material: String,
    pub search_paths: Vec<PathBuf>,
}

/// What opening did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Opened {
    /// A new window, none was open.
    Started { pid: u32 },
    /// That material's window was open already, and is raised.
    AlreadyOpen { pid: u32 },
    /// The open window shows this material now.
    Switched { pid: u32 },
}

impl Opened {
    pub fn pid(self) -> u32 {
        match self {
            Opened::Started { pid } | Opened::AlreadyOpen { pid } | Opened::Switched { pid } => pid,
        }
    }
}

struct Running {
    request: PreviewRequest,
    pid: u32,
    /// Each window gets a number, so that the task of an old one does not
    /// forget its successor when it ends.
    number: u64,
    /// Lines for the window's standard input.
    input: mpsc::UnboundedSender<String>,
}

#[derive(Default)]
struct Windows {
    running: Option<Running>,
    opened: u64,
}

/// The server's preview window, if one is open.
#[derive(Clone, Default)]
pub struct PreviewWindow {
    windows: Arc<Mutex<Windows>>,
}

fn message(kind: &str, fields: serde_json::Value) -> String {
    let mut message = json!({ "protocol": PROTOCOL, "kind": kind });
    if let (Some(message), serde_json::Value::Object(fields)) = (message.as_object_mut(), fields) {
        message.extend(fields);
    }
    message.to_string()
}

impl PreviewWindow {
    /// Opens the preview of `request`: raises the window when it shows
    /// that material already, switches the open one to it otherwise, and
    /// starts one, handing it `documents` (the open documents' texts),
    /// when none is open.
    pub fn open(
        &self,
        request: PreviewRequest,
        documents: Vec<(PathBuf, String)>,
        client: Client,
    ) -> Result<Opened, String> {
        let mut windows = self.windows.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(running) = &mut windows.running {
            let show = message(
                "show",
                json!({ "module": request.module, "material": request.material }),
            );
            if running.input.send(show).is_ok() {
                let pid = running.pid;
                let same = running.request == request;
                running.request = request;
                return Ok(if same {
                    Opened::AlreadyOpen { pid }
                } else {
                    Opened::Switched { pid }
                });
            }
            // The window is going; a new one replaces it.
        }
        let mut command = tokio::process::Command::new(&request.binary);
        command
            .arg("window")
            .arg("--live")
            .arg("--mdl")
            .arg(&request.module)
            .arg("--name")
            .arg(&request.material);
        for path in &request.search_paths {
            command.arg("-I").arg(path);
        }
        command
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            // A server that exits takes its window with it.
            .kill_on_drop(true);
        let mut child = command.spawn().map_err(|error| {
            format!(
                "cannot start the preview `{}`: {error}",
                request.binary.display()
            )
        })?;
        let pid = child.id().unwrap_or(0);
        windows.opened += 1;
        let number = windows.opened;
        let (input, lines) = mpsc::unbounded_channel::<String>();
        for (path, text) in documents {
            let _ = input.send(message("document", json!({ "path": path, "text": text })));
        }
        let _ = input.send(message("start", json!({})));
        windows.running = Some(Running {
            request: request.clone(),
            pid,
            number,
            input,
        });
        drop(windows);

        if let Some(stdin) = child.stdin.take() {
            tokio::spawn(write_lines(stdin, lines));
        }
        if let Some(stdout) = child.stdout.take() {
            tokio::spawn(log_reports(stdout, client.clone()));
        }
        // The preview's own messages (GPU failures, notes) go to the log.
        if let Some(stderr) = child.stderr.take() {
            let client = client.clone();
            tokio::spawn(async move {
                let mut lines = BufReader::new(stderr).lines();
                while let Ok(Some(line)) = lines.next_line().await {
                    client
                        .log_message(MessageType::INFO, format!("mdl-preview: {line}"))
                        .await;
                }
            });
        }
        let shared = self.windows.clone();
        tokio::spawn(async move {
            let status = child.wait().await;
            let material = {
                let mut windows = shared.lock().unwrap_or_else(|e| e.into_inner());
                let material = windows
                    .running
                    .as_ref()
                    .filter(|running| running.number == number)
                    .map(|running| running.request.material.clone());
                if material.is_some() {
                    windows.running = None;
                }
                material.unwrap_or_default()
            };
            let status = match status {
                Ok(status) => status.to_string(),
                Err(error) => error.to_string(),
            };
            let failed = !status.contains("exit status: 0");
            let message = format!("the preview of `{material}` (pid {pid}) closed: {status}");
            client
                .log_message(
                    if failed {
                        MessageType::WARNING
                    } else {
                        MessageType::INFO
                    },
                    message,
                )
                .await;
            if failed {
                client
                    .show_message(
                        MessageType::WARNING,
                        format!(
                            "The preview of `{material}` stopped ({status}); its messages are in the language server's log."
                        ),
                    )
                    .await;
            }
        });
        Ok(Opened::Started { pid })
    }

    /// Hands the window a document's text as the editor has it.
    pub fn document_changed(&self, path: &Path, text: &str) {
        self.send(message("document", json!({ "path": path, "text": text })));
    }

    /// Asks the window to save its render to `path` once it has `samples`
    /// samples per pixel; whether a window is open to ask.
    pub fn screenshot(&self, path: &Path, samples: u32) -> bool {
        let open = self.is_open();
        self.send(message(
            "screenshot",
            json!({ "path": path, "samples": samples }),
        ));
        open
    }

    /// Tells the window the editor closed a document: the file counts again.
    pub fn document_closed(&self, path: &Path) {
        self.send(message("document_closed", json!({ "path": path })));
    }

    /// Whether a window is open.
    pub fn is_open(&self) -> bool {
        let windows = self.windows.lock().unwrap_or_else(|e| e.into_inner());
        windows.running.is_some()
    }

    fn send(&self, line: String) {
        let windows = self.windows.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(running) = &windows.running {
            let _ = running.input.send(line);
        }
    }
}

/// Writes the live link's lines to the window until it or the server goes.
async fn write_lines(
    mut stdin: tokio::process::ChildStdin,
    mut lines: mpsc::UnboundedReceiver<String>,
) {
    while let Some(mut line) = lines.recv().await {
        line.push('\n');
        if stdin.write_all(line.as_bytes()).await.is_err() || stdin.flush().await.is_err() {
            break;
        }
    }
}

/// The window's reports, in the client's log: what it shows now, or why
/// the editor's text does not compile.
async fn log_reports(stdout: tokio::process::ChildStdout, client: Client) {
    let mut lines = BufReader::new(stdout).lines();
    while let Ok(Some(line)) = lines.next_line().await {
        let report: serde_json::Value = serde_json::from_str(&line).unwrap_or_default();
        let material = report["material"].as_str().unwrap_or("?");
        let text = match report["kind"].as_str() {
            Some("compiled") => format!(
                "the preview shows `{material}` ({})",
                match report["shader"].as_str() {
                    Some("rebuilt") => "a new shader",
                    Some("parameters") => "new parameter values, the same shader",
                    _ => "unchanged",
                }
            ),
            Some("screenshot") => match report["error"].as_str() {
                None => format!(
                    "the preview saved a screenshot to {} after {} samples per pixel; its centre averages {}",
                    report["path"].as_str().unwrap_or("?"),
                    report["samples"],
                    report["centre"]
                ),
                Some(error) => format!("the preview could not save a screenshot: {error}"),
            },
            Some("error") => format!(
                "the preview keeps its last image: `{material}` does not compile:\n{}",
                report["message"].as_str().unwrap_or_default()
            ),
            _ => format!("mdl-preview: {line}"),
        };
        client.log_message(MessageType::INFO, text).await;
    }
}

/// The `mdl-preview` binary: the `mdl.preview.path` setting, else the one
/// beside the server's own binary, else the first on `PATH`.
pub fn find_binary(configured: Option<&Path>) -> Result<PathBuf, String> {
    if let Some(configured) = configured {
        return if configured.is_file() {
            Ok(configured.to_path_buf())
        } else {
            Err(format!(
                "the setting mdl.preview.path is `{}`, which is no file",
                configured.display()
            ))
        };
    }
    let beside = std::env::current_exe()
        .ok()
        .and_then(|exe| Some(exe.parent()?.join(BINARY)));
    let on_path = std::env::var_os("PATH")
        .map(|path| {
            std::env::split_paths(&path)
                .map(|dir| dir.join(BINARY))
                .collect::<Vec<_>>()
        })
        .unwrap_or_default();
    beside
        .into_iter()
        .chain(on_path)
        .find(|candidate| candidate.is_file())
        .ok_or_else(|| {
            format!(
                "no `{BINARY}` beside the server or on PATH: install it (`cargo install --path preview`) or set mdl.preview.path"
            )
        })
}
