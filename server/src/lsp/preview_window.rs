//! The material preview: one `mdl-preview window` process per server,
//! opened by the `mdl.previewMaterial` command. It runs in a process of
//! its own, so that a GPU failure or a closed window never takes the
//! language server down, and a preview that crashed can be opened again;
//! the server learns when it exits and says so in the client's log.

use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::sync::{Arc, Mutex};

use tokio::io::{AsyncBufReadExt, BufReader};
use tokio::sync::oneshot;
use tower_lsp_server::Client;
use tower_lsp_server::ls_types::MessageType;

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
    /// That material's window was open already.
    AlreadyOpen { pid: u32 },
    /// The window of another material was closed for this one's.
    Replaced { pid: u32 },
}

impl Opened {
    pub fn pid(self) -> u32 {
        match self {
            Opened::Started { pid } | Opened::AlreadyOpen { pid } | Opened::Replaced { pid } => pid,
        }
    }
}

struct Running {
    request: PreviewRequest,
    pid: u32,
    /// Each window gets a number, so that the task of a replaced one does
    /// not forget its successor when it ends.
    number: u64,
    stop: Option<oneshot::Sender<()>>,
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

impl PreviewWindow {
    /// Opens the preview of `request`: keeps the window when it shows that
    /// material of that module already, and otherwise closes the open one
    /// and starts another.
    pub fn open(&self, request: PreviewRequest, client: Client) -> Result<Opened, String> {
        let mut windows = self.windows.lock().unwrap_or_else(|e| e.into_inner());
        let mut replaced = false;
        if let Some(running) = &mut windows.running {
            if running.request == request {
                return Ok(Opened::AlreadyOpen { pid: running.pid });
            }
            if let Some(stop) = running.stop.take() {
                let _ = stop.send(());
            }
            replaced = true;
        }
        let mut command = tokio::process::Command::new(&request.binary);
        command
            .arg("window")
            .arg("--mdl")
            .arg(&request.module)
            .arg("--name")
            .arg(&request.material);
        for path in &request.search_paths {
            command.arg("-I").arg(path);
        }
        command
            .stdin(Stdio::null())
            .stdout(Stdio::null())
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
        let (stop, stopped) = oneshot::channel();
        windows.running = Some(Running {
            request: request.clone(),
            pid,
            number,
            stop: Some(stop),
        });
        drop(windows);

        // The preview's own messages (compile errors, GPU failures) go to
        // the client's log.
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
        let material = request.material.clone();
        tokio::spawn(async move {
            let closed_by_server;
            let status = tokio::select! {
                status = child.wait() => { closed_by_server = false; status }
                _ = stopped => {
                    closed_by_server = true;
                    let _ = child.start_kill();
                    child.wait().await
                }
            };
            {
                let mut windows = shared.lock().unwrap_or_else(|e| e.into_inner());
                if windows.running.as_ref().is_some_and(|r| r.number == number) {
                    windows.running = None;
                }
            }
            let status = match status {
                Ok(status) => status.to_string(),
                Err(error) => error.to_string(),
            };
            let failed = !closed_by_server && !status.contains("exit status: 0");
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
        Ok(if replaced {
            Opened::Replaced { pid }
        } else {
            Opened::Started { pid }
        })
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
