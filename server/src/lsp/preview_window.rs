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

/// The `mdl.preview` settings (`docs/server.md`).
#[derive(Clone, Debug, PartialEq)]
pub struct PreviewSettings {
    /// `path`: the `mdl-preview` binary.
    pub path: Option<PathBuf>,
    /// `followCursor`: an unpinned window shows the material under the
    /// editor's cursor.
    pub follow_cursor: bool,
    /// `writeBack`: the panel's write-back starts on.
    pub write_back: bool,
    /// `placement`: `right`, `left` or `centre` of the screen.
    pub placement: String,
    /// `size`: the window's width and height, in points.
    pub size: [u32; 2],
    /// `alwaysOnTop`: the window stays above the editor.
    pub always_on_top: bool,
}

impl Default for PreviewSettings {
    fn default() -> PreviewSettings {
        PreviewSettings {
            path: None,
            follow_cursor: true,
            write_back: false,
            placement: "right".to_string(),
            size: [760, 560],
            always_on_top: false,
        }
    }
}

impl PreviewSettings {
    /// The settings of the `preview` object of the `mdl` section; what it
    /// leaves out, or gives of the wrong kind, keeps its default.
    pub fn from_settings(preview: &serde_json::Value) -> PreviewSettings {
        let defaults = PreviewSettings::default();
        let flag = |name: &str, default: bool| {
            preview
                .get(name)
                .and_then(|value| value.as_bool())
                .unwrap_or(default)
        };
        let size = preview
            .get("size")
            .and_then(|size| {
                let [width, height] = [size.get("width")?, size.get("height")?]
                    .map(|side| side.as_u64().map(|v| v.clamp(200, 8192) as u32));
                Some([width?, height?])
            })
            .unwrap_or(defaults.size);
        PreviewSettings {
            path: preview
                .get("path")
                .and_then(|path| path.as_str())
                .filter(|path| !path.trim().is_empty())
                .map(PathBuf::from),
            follow_cursor: flag("followCursor", defaults.follow_cursor),
            write_back: flag("writeBack", defaults.write_back),
            placement: preview
                .get("placement")
                .and_then(|placement| placement.as_str())
                .filter(|placement| matches!(*placement, "right" | "left" | "centre" | "center"))
                .map_or(defaults.placement, str::to_string),
            size,
            always_on_top: flag("alwaysOnTop", defaults.always_on_top),
        }
    }
}

/// Makes the edit that writes a panel value back into the source: the
/// module, the material, the parameter and the value (`docs/preview.md`).
pub type WriteBackEdit = Arc<
    dyn Fn(
            &Path,
            &str,
            &str,
            &serde_json::Value,
        ) -> Result<tower_lsp_server::ls_types::WorkspaceEdit, String>
        + Send
        + Sync,
>;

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
    /// Whether the command pinned the material: the window does not
    /// follow the cursor.
    pinned: bool,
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
        pinned: bool,
        settings: &PreviewSettings,
        documents: Vec<(PathBuf, String)>,
        client: Client,
        write_back: WriteBackEdit,
    ) -> Result<Opened, String> {
        let mut windows = self.windows.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(running) = &mut windows.running {
            running.pinned = pinned;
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
        let [width, height] = settings.size;
        command
            .arg("--window-size")
            .arg(format!("{width}x{height}"))
            .arg("--placement")
            .arg(&settings.placement);
        if settings.write_back {
            command.arg("--write-back");
        }
        if settings.always_on_top {
            command.arg("--always-on-top");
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
            pinned,
            pid,
            number,
            input,
        });
        drop(windows);

        if let Some(stdin) = child.stdin.take() {
            tokio::spawn(write_lines(stdin, lines));
        }
        if let Some(stdout) = child.stdout.take() {
            tokio::spawn(follow_reports(
                stdout,
                client.clone(),
                self.windows.clone(),
                number,
                write_back,
            ));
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

    /// Sets a parameter of the shown material as the panel would (written
    /// back when write-back is on); whether a window is open to take it.
    pub fn set_parameter(&self, parameter: &str, value: serde_json::Value) -> bool {
        let open = self.is_open();
        self.send(message(
            "set_parameter",
            json!({ "parameter": parameter, "value": value }),
        ));
        open
    }

    /// Turns the panel's write-back on or off.
    pub fn set_write_back(&self, enabled: bool) {
        self.send(message("write_back", json!({ "enabled": enabled })));
    }

    /// Shows `material` of `module` without raising the window, unless the
    /// window is pinned or shows it already: the window follows the
    /// editor's cursor. Whether it switched.
    pub fn follow(&self, module: &Path, material: &str) -> bool {
        let mut windows = self.windows.lock().unwrap_or_else(|e| e.into_inner());
        let Some(running) = &mut windows.running else {
            return false;
        };
        if running.pinned
            || (running.request.module == module && running.request.material == material)
        {
            return false;
        }
        let show = message(
            "show",
            json!({ "module": module, "material": material, "raise": false }),
        );
        if running.input.send(show).is_err() {
            return false;
        }
        running.request.module = module.to_path_buf();
        running.request.material = material.to_string();
        true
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

/// The window's reports: what it shows now, or why the editor's text
/// does not compile, go to the client's log; a value written back from the
/// panel becomes a `workspace/applyEdit`.
async fn follow_reports(
    stdout: tokio::process::ChildStdout,
    client: Client,
    windows: Arc<Mutex<Windows>>,
    number: u64,
    write_back: WriteBackEdit,
) {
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
            Some("frame") => {
                let milliseconds = report["milliseconds"].as_f64().unwrap_or(f64::NAN);
                let whole = report["whole"].as_bool().unwrap_or(false);
                let text = match (report["cause"].as_str(), whole) {
                    (Some("parameter"), _) => format!(
                        "the preview showed the new parameter value of `{material}` {milliseconds:.0} ms after it arrived"
                    ),
                    (_, false) => format!(
                        "the preview showed the edit of `{material}` in its first frame {milliseconds:.0} ms after the compiled material arrived"
                    ),
                    (_, true) => format!(
                        "the preview showed the edit of `{material}` in a whole sample {milliseconds:.0} ms after the compiled material arrived"
                    ),
                };
                // Timings are for the log's finest level: one an edit.
                client.log_message(MessageType::LOG, text).await;
                continue;
            }
            Some("write_back") => {
                let module = {
                    let windows = windows.lock().unwrap_or_else(|e| e.into_inner());
                    windows
                        .running
                        .as_ref()
                        .filter(|running| {
                            running.number == number && running.request.material == material
                        })
                        .map(|running| running.request.module.clone())
                };
                let parameter = report["parameter"].as_str().unwrap_or("?");
                write_back_to_source(
                    &client,
                    module.as_deref(),
                    material,
                    parameter,
                    &report["value"],
                    &write_back,
                )
                .await
            }
            _ => format!("mdl-preview: {line}"),
        };
        client.log_message(MessageType::INFO, text).await;
    }
}

/// Writes a value moved in the panel into the source through the client,
/// and says what happened.
async fn write_back_to_source(
    client: &Client,
    module: Option<&Path>,
    material: &str,
    parameter: &str,
    value: &serde_json::Value,
    write_back: &WriteBackEdit,
) -> String {
    let Some(module) = module else {
        return format!(
            "the preview wrote back `{parameter}` of `{material}`, which it no longer shows: nothing changed"
        );
    };
    let edit = match write_back(module, material, parameter, value) {
        Ok(edit) => edit,
        Err(error) => {
            return format!("the preview's value of `{parameter}` cannot be written back: {error}");
        }
    };
    let written: Vec<String> = edit
        .changes
        .iter()
        .flat_map(|changes| changes.values().flatten())
        .map(|edit| edit.new_text.clone())
        .collect();
    match client.apply_edit(edit).await {
        Ok(answer) if answer.applied => format!(
            "the preview wrote `{parameter} = {}` of `{material}` into {}",
            written.join(" ").trim_start_matches(" = "),
            module.display()
        ),
        Ok(answer) => format!(
            "the editor did not apply the preview's value of `{parameter}`: {}",
            answer
                .failure_reason
                .unwrap_or_else(|| "it gave no reason".to_string())
        ),
        Err(error) => format!(
            "the editor did not apply the preview's value of `{parameter}`: {}",
            error.message
        ),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preview_settings_keep_their_defaults_where_the_client_gives_none_or_nonsense() {
        let defaults = PreviewSettings::default();
        assert!(defaults.follow_cursor && !defaults.write_back && !defaults.always_on_top);
        assert_eq!(PreviewSettings::from_settings(&json!({})), defaults);
        let given = PreviewSettings::from_settings(&json!({
            "path": "/opt/mdl-preview",
            "followCursor": false,
            "writeBack": true,
            "placement": "left",
            "size": {"width": 640, "height": 100000},
            "alwaysOnTop": true,
        }));
        assert_eq!(
            given,
            PreviewSettings {
                path: Some(PathBuf::from("/opt/mdl-preview")),
                follow_cursor: false,
                write_back: true,
                placement: "left".to_string(),
                size: [640, 8192],
                always_on_top: true,
            }
        );
        let nonsense = PreviewSettings::from_settings(&json!({
            "path": "  ",
            "writeBack": "yes",
            "placement": "top",
            "size": {"width": "wide"},
        }));
        assert_eq!(nonsense, defaults);
    }
}
