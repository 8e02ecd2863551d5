//! Search roots that would hang a reader: FIFOs named like modules and
//! textures, and symbolic links that form loops. `check` and the language
//! server's indexing must end, listing only regular files and walking each
//! folder once.

mod lsp_client;

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use lsp_client::{Client, uri, vscode_capabilities};
use serde_json::json;

fn hostile_root(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mdl-lsp-fs-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let root = dir.join("root");
    std::fs::create_dir_all(root.join("sub/deeper")).unwrap();
    std::fs::write(
        root.join("m.mdl"),
        "mdl 1.4;\nimport ::lib::f;\nexport float g() { return lib::f(); }\n",
    )
    .unwrap();
    std::fs::write(
        root.join("lib.mdl"),
        "mdl 1.4;\nexport float f() { return 1.0; }\n",
    )
    .unwrap();
    for fifo in ["r.png", "f.mdl", "sub/l.ies", "broken.mdr"] {
        let status = Command::new("mkfifo")
            .arg(root.join(fifo))
            .status()
            .unwrap();
        assert!(status.success());
    }
    // Two loops: a link to the root's parent and one to its own folder.
    std::os::unix::fs::symlink("../..", root.join("sub/up")).unwrap();
    std::os::unix::fs::symlink("../deeper", root.join("sub/deeper/again")).unwrap();
    std::fs::canonicalize(root).unwrap()
}

/// Runs `mdl-lsp` with a deadline; its exit code and output.
fn run_with_deadline(args: &[&str]) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_mdl-lsp"))
        .args(args)
        .env_remove("MDL_SYSTEM_PATH")
        .env_remove("MDL_USER_PATH")
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let output = child.wait_with_output().unwrap();
            let text = String::from_utf8_lossy(&output.stdout).into_owned()
                + &String::from_utf8_lossy(&output.stderr);
            return (status.code(), text);
        }
        if started.elapsed() > Duration::from_secs(60) {
            child.kill().unwrap();
            panic!("mdl-lsp {args:?} did not finish in 60 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

fn arg(path: &Path) -> &str {
    path.to_str().unwrap()
}

#[test]
fn check_ends_on_fifos_and_link_loops() {
    let root = hostile_root("check");
    let (code, output) = run_with_deadline(&["check", arg(&root.join("m.mdl"))]);
    assert_eq!(code, Some(0), "{output}");
    let (code, output) = run_with_deadline(&["check", "--format", "json", arg(&root)]);
    assert_eq!(code, Some(0), "{output}");
    // A FIFO named on the command line is a clear error.
    let (code, output) = run_with_deadline(&["check", arg(&root.join("f.mdl"))]);
    assert_eq!(code, Some(2), "{output}");
    assert!(output.contains("not a regular file"), "{output}");
}

#[test]
fn the_server_indexes_fifos_and_link_loops_and_answers() {
    let root = hostile_root("server");
    let mut client = Client::start();
    client.request(
        "initialize",
        json!({
            "processId": null,
            "workspaceFolders": [{"uri": uri(&root), "name": "root"}],
            "capabilities": vscode_capabilities(),
        }),
    );
    client.notify("initialized", json!({}));
    let main = root.join("m.mdl");
    let text = std::fs::read_to_string(&main).unwrap();
    let published = client.open(&main, &text);
    assert_eq!(published["diagnostics"], json!([]), "{published}");
    client.stop();
}
