//! Archives crafted to write outside the server's cache: entry names with
//! `..` or absolute paths, and a symbolic link planted in the cache. The
//! real binary runs on them, and the tests look at the file system.

mod fixtures;
mod lsp_client;

use std::path::{Path, PathBuf};

use lsp_client::{Client, uri, vscode_capabilities};
use serde_json::{Value, json};

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mdl-lsp-hostile-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::canonicalize(dir).unwrap()
}

/// Every file below `dir`, recursively, without following links.
fn files_below(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let entry = entry.unwrap();
            if entry.file_type().unwrap().is_dir() {
                pending.push(entry.path());
            } else {
                found.push(entry.path());
            }
        }
    }
    found.sort();
    found
}

/// An entry name that climbs from the cache's archive folder to the file
/// system's root and down to `target`.
fn climbing_to(target: &Path) -> String {
    format!(
        "{}{}",
        "../".repeat(32),
        target.to_str().unwrap().trim_start_matches('/')
    )
}

/// A server with its cache in `cache` and `root` as its workspace folder.
fn started(cache: &Path, root: &Path) -> Client {
    let mut client = Client::start_with_env(&[("XDG_CACHE_HOME", cache)]);
    client.request(
        "initialize",
        json!({
            "processId": null,
            "workspaceFolders": [{"uri": uri(root), "name": "ws"}],
            "capabilities": vscode_capabilities(),
        }),
    );
    client.notify("initialized", json!({}));
    client
}

const MANIFEST: &str =
    "mdl=\"1.4\"\nversion=\"1.0.0\"\nmodule=\"::pkg\"\nexports.function=\"::pkg::f\"\n";
const LEAD: &str = "mdl 1.4;\nexport float f() { return 1.0; }\n";

#[test]
fn the_server_writes_nothing_outside_its_cache_from_a_crafted_archive() {
    let dir = scratch("server");
    let cache = dir.join("cache");
    let root = dir.join("ws");
    std::fs::create_dir_all(&root).unwrap();
    let victim = dir.join("victim.mdl");
    std::fs::write(&victim, "precious").unwrap();
    let escaped = dir.join("escaped.mdl");
    let absolute = dir.join("absolute.mdl");
    // A link planted where the standard modules go leads outside.
    let outside = dir.join("outside");
    std::fs::create_dir_all(&outside).unwrap();
    let versioned = cache.join("mdl-lsp").join(env!("CARGO_PKG_VERSION"));
    std::fs::create_dir_all(&versioned).unwrap();
    std::os::unix::fs::symlink(&outside, versioned.join("std")).unwrap();

    let climbing_to_victim = climbing_to(&victim);
    let climbing_to_escaped = climbing_to(&escaped);
    let absolute_name = absolute.to_str().unwrap().to_string();
    fixtures::write_archive(
        &root.join("pkg.mdr"),
        &[
            ("MANIFEST", MANIFEST),
            ("pkg.mdl", LEAD),
            (&climbing_to_victim, "mdl 1.4; // replaced\n"),
            (&climbing_to_escaped, "mdl 1.4;\n"),
            (&absolute_name, "mdl 1.4;\n"),
            ("pkg/../../../../x.mdl", "mdl 1.4;\n"),
        ],
    );
    let main = root.join("main.mdl");
    let text = "mdl 1.4;\nimport ::pkg::f;\nexport float g() { return pkg::f(); }\n";
    std::fs::write(&main, text).unwrap();
    let before = files_below(&dir);

    let mut client = started(&cache, &root);
    // The archive's sound module is still imported.
    let published = client.open(&main, text);
    assert_eq!(published["diagnostics"], json!([]), "{published}");
    let logged = |client: &mut Client, needle: &str| -> String {
        client.notification("window/logMessage", |params: &Value| {
            params["message"]
                .as_str()
                .is_some_and(|m| m.contains(needle))
        })["message"]
            .as_str()
            .unwrap()
            .to_string()
    };
    let refused = logged(&mut client, &climbing_to_victim);
    assert!(refused.contains("it is left out"), "{refused}");
    logged(&mut client, &climbing_to_escaped);
    logged(
        &mut client,
        &format!("`{absolute_name}` is an absolute path"),
    );
    let linked = logged(&mut client, "std/df.mdl cannot be written");
    assert!(
        linked.contains("is not a directory of the cache"),
        "{linked}"
    );
    client.stop();

    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert!(!escaped.exists() && !absolute.exists());
    assert!(!dir.join("x.mdl").exists() && !Path::new("/x.mdl").exists());
    assert_eq!(files_below(&outside), Vec::<PathBuf>::new());
    // Everything the server wrote lies below its cache: the archive's
    // module in its folder, nothing else from the archive.
    let written: Vec<PathBuf> = files_below(&dir)
        .into_iter()
        .filter(|path| !before.contains(path))
        .collect();
    assert!(!written.is_empty());
    for path in &written {
        assert!(
            path.starts_with(&versioned),
            "{} was written",
            path.display()
        );
    }
    let from_archive: Vec<&PathBuf> = written
        .iter()
        .filter(|path| path.starts_with(versioned.join("archives")))
        .collect();
    assert_eq!(from_archive.len(), 1, "{from_archive:?}");
    assert!(from_archive[0].ends_with("pkg.mdl"));
    assert_eq!(std::fs::read_to_string(from_archive[0]).unwrap(), LEAD);
}

#[test]
fn a_file_planted_in_the_cache_as_a_link_is_not_written_through() {
    let dir = scratch("planted-file");
    let cache = dir.join("cache");
    let root = dir.join("ws");
    std::fs::create_dir_all(&root).unwrap();
    let victim = dir.join("victim.mdl");
    std::fs::write(&victim, "precious").unwrap();
    let std_folder = cache
        .join("mdl-lsp")
        .join(env!("CARGO_PKG_VERSION"))
        .join("std");
    std::fs::create_dir_all(&std_folder).unwrap();
    std::os::unix::fs::symlink(&victim, std_folder.join("df.mdl")).unwrap();
    let main = root.join("main.mdl");
    let text = "mdl 1.4;\nimport ::df::*;\n";
    std::fs::write(&main, text).unwrap();

    let mut client = started(&cache, &root);
    client.open(&main, text);
    let logged = client.notification("window/logMessage", |params: &Value| {
        params["message"]
            .as_str()
            .is_some_and(|m| m.contains("std/df.mdl cannot be written"))
    });
    assert!(
        logged["message"]
            .as_str()
            .unwrap()
            .contains("is not a file of the cache"),
        "{logged}"
    );
    client.stop();
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
    assert!(
        std::fs::symlink_metadata(std_folder.join("df.mdl"))
            .unwrap()
            .file_type()
            .is_symlink()
    );
    // The other standard modules are written as usual.
    assert!(std_folder.join("math.mdl").is_file());
}

#[test]
fn check_reports_the_crafted_entries_and_writes_nothing() {
    let dir = scratch("check");
    let victim = dir.join("victim.mdl");
    std::fs::write(&victim, "precious").unwrap();
    let root = dir.join("ws");
    std::fs::create_dir_all(&root).unwrap();
    let climbing = climbing_to(&victim);
    fixtures::write_archive(
        &root.join("pkg.mdr"),
        &[
            ("MANIFEST", MANIFEST),
            ("pkg.mdl", LEAD),
            (&climbing, "mdl 1.4;\n"),
        ],
    );
    let before = files_below(&dir);
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_mdl-lsp"))
        .args(["check", "--format", "json"])
        .arg(root.join("pkg.mdr"))
        .env_remove("MDL_SYSTEM_PATH")
        .env_remove("MDL_USER_PATH")
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1));
    let reported: Value = serde_json::from_slice(&output.stdout).unwrap();
    let codes: Vec<&str> = reported
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["code"].as_str().unwrap())
        .collect();
    assert_eq!(codes, ["archive-entry-name"], "{reported}");
    assert_eq!(files_below(&dir), before);
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious");
}
