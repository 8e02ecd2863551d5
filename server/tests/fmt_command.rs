//! `mdl-lsp fmt` run as a real process on files written to disk.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

const UNFORMATTED: &str = "float f() {\nreturn  1;\n}\n";
const FORMATTED: &str = "float f() {\n    return 1;\n}\n";

fn mdl_lsp(args: &[&str], stdin: Option<&str>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_mdl-lsp"));
    command
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = command.spawn().expect("mdl-lsp runs");
    let mut input = child.stdin.take().unwrap();
    if let Some(text) = stdin {
        input.write_all(text.as_bytes()).unwrap();
    }
    drop(input);
    child.wait_with_output().unwrap()
}

/// A fresh directory with the given files.
fn tree(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mdl-lsp-fmt-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (path, text) in files {
        let path = dir.join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    dir
}

fn arg(path: &Path) -> &str {
    path.to_str().unwrap()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

fn stdout(output: &Output) -> String {
    String::from_utf8(output.stdout.clone()).unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8(output.stderr.clone()).unwrap()
}

/// The names of the files in `dir` (no temporary files may be left).
fn names(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn formats_files_and_directories_in_place() {
    let dir = tree(
        "in-place",
        &[
            ("a.mdl", UNFORMATTED),
            ("sub/b.mdl", UNFORMATTED),
            ("sub/c.mdl", FORMATTED),
            ("sub/notes.txt", UNFORMATTED),
        ],
    );
    let output = mdl_lsp(
        &["fmt", arg(&dir.join("a.mdl")), arg(&dir.join("sub"))],
        None,
    );
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(stdout(&output), "");
    assert_eq!(read(&dir.join("a.mdl")), FORMATTED);
    assert_eq!(read(&dir.join("sub/b.mdl")), FORMATTED);
    assert_eq!(read(&dir.join("sub/c.mdl")), FORMATTED);
    // Only `.mdl` files of a directory are formatted.
    assert_eq!(read(&dir.join("sub/notes.txt")), UNFORMATTED);
    assert_eq!(names(&dir.join("sub")), ["b.mdl", "c.mdl", "notes.txt"]);
    // Formatting again changes nothing.
    let output = mdl_lsp(&["fmt", arg(&dir)], None);
    assert_eq!(output.status.code(), Some(0));
    assert_eq!(read(&dir.join("a.mdl")), FORMATTED);
}

#[cfg(unix)]
#[test]
fn in_place_formatting_keeps_permissions_and_leaves_unchanged_files_alone() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tree(
        "permissions",
        &[("a.mdl", UNFORMATTED), ("b.mdl", FORMATTED)],
    );
    let (a, b) = (dir.join("a.mdl"), dir.join("b.mdl"));
    std::fs::set_permissions(&a, std::fs::Permissions::from_mode(0o640)).unwrap();
    let modified = std::fs::metadata(&b).unwrap().modified().unwrap();
    std::thread::sleep(std::time::Duration::from_millis(20));
    let output = mdl_lsp(&["fmt", arg(&dir)], None);
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(read(&a), FORMATTED);
    let mode = std::fs::metadata(&a).unwrap().permissions().mode();
    assert_eq!(mode & 0o777, 0o640);
    assert_eq!(std::fs::metadata(&b).unwrap().modified().unwrap(), modified);
    assert_eq!(names(&dir), ["a.mdl", "b.mdl"]);
}

#[test]
fn check_prints_a_diff_and_writes_nothing() {
    let dir = tree("check", &[("a.mdl", UNFORMATTED), ("b.mdl", FORMATTED)]);
    let output = mdl_lsp(&["fmt", "--check", arg(&dir)], None);
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    let a = dir.join("a.mdl");
    assert_eq!(
        stdout(&output),
        format!(
            "--- {0}\n+++ {0}\n@@ -1,3 +1,3 @@\n float f() {{\n-return  1;\n+    return 1;\n }}\n",
            a.display()
        )
    );
    assert_eq!(read(&a), UNFORMATTED);
    assert_eq!(names(&dir), ["a.mdl", "b.mdl"]);
    // Formatted files pass.
    let output = mdl_lsp(&["fmt", "--check", arg(&dir.join("b.mdl"))], None);
    assert_eq!(output.status.code(), Some(0));
    assert_eq!(stdout(&output), "");
}

#[test]
fn standard_input_is_formatted_to_standard_output() {
    let output = mdl_lsp(&["fmt", "-"], Some("float  x=1 ;"));
    assert_eq!(output.status.code(), Some(0), "{}", stderr(&output));
    assert_eq!(stdout(&output), "float x = 1;\n");
    let output = mdl_lsp(&["fmt", "--check", "-"], Some("float  x=1 ;"));
    assert_eq!(output.status.code(), Some(1));
    assert!(stdout(&output).starts_with("--- <stdin>\n+++ <stdin>\n"));
    assert!(stdout(&output).contains("+float x = 1;\n"));
    let output = mdl_lsp(&["fmt", "--check", "-"], Some("float x = 1;\n"));
    assert_eq!(output.status.code(), Some(0));
    assert_eq!(stdout(&output), "");
}

#[test]
fn a_syntax_error_is_reported_and_the_other_files_still_formatted() {
    let bad = "mdl 1.4;\nfloat f() {\n  return 1 +;\n}\n";
    let dir = tree(
        "syntax-error",
        &[("a_bad.mdl", bad), ("b.mdl", UNFORMATTED)],
    );
    let output = mdl_lsp(&["fmt", arg(&dir)], None);
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(
        stderr(&output),
        format!(
            "{}:3:12: syntax error: unexpected `+`\n",
            dir.join("a_bad.mdl").display()
        )
    );
    assert_eq!(read(&dir.join("a_bad.mdl")), bad);
    assert_eq!(read(&dir.join("b.mdl")), FORMATTED);
    // With --check too: 2 wins over 1, and the diff of the other file is
    // printed.
    std::fs::write(dir.join("b.mdl"), UNFORMATTED).unwrap();
    let output = mdl_lsp(&["fmt", "--check", arg(&dir)], None);
    assert_eq!(output.status.code(), Some(2));
    assert!(stdout(&output).contains("+    return 1;"));
    let output = mdl_lsp(&["fmt", "-"], Some(bad));
    assert_eq!(output.status.code(), Some(2));
    assert_eq!(stdout(&output), "");
    assert_eq!(
        stderr(&output),
        "<stdin>:3:12: syntax error: unexpected `+`\n"
    );
}

#[test]
fn missing_files_and_usage_errors_exit_2() {
    let output = mdl_lsp(&["fmt", "/no/such/file.mdl"], None);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("/no/such/file.mdl"));
    let output = mdl_lsp(&["fmt"], None);
    assert_eq!(output.status.code(), Some(2));
}

/// Copies a directory tree.
fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let path = entry.unwrap().path();
        let target = to.join(path.file_name().unwrap());
        if path.is_dir() {
            copy_tree(&path, &target);
        } else {
            std::fs::copy(&path, &target).unwrap();
        }
    }
}

/// What `mdl-lsp check` says of the modules under `root`: code, message
/// and file of each diagnostic (positions move when formatting).
fn findings(root: &Path) -> Vec<(String, String, String)> {
    let output = mdl_lsp(
        &["check", "--format", "json", "-I", arg(root), arg(root)],
        None,
    );
    assert_ne!(output.status.code(), Some(2), "{}", stderr(&output));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let mut found: Vec<(String, String, String)> = json
        .as_array()
        .unwrap()
        .iter()
        .map(|d| {
            let file = d["file"].as_str().unwrap();
            let file = Path::new(file)
                .strip_prefix(root)
                .map_or(file.to_string(), |p| p.display().to_string());
            (
                file,
                d["code"].as_str().unwrap().to_string(),
                d["message"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    found.sort();
    found
}

#[test]
fn the_formatted_corpus_checks_as_before() {
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/corpus");
    if !corpus.is_dir() {
        assert!(
            std::env::var_os("MDL_REQUIRE_CORPUS").is_none(),
            "no corpus at {}",
            corpus.display()
        );
        return;
    }
    for sdk in ["mdl-sdk-2019", "mdl-sdk-2025"] {
        let copy = tree(&format!("corpus-{sdk}"), &[]);
        copy_tree(&corpus.join(sdk), &copy);
        let before = findings(&copy);
        let output = mdl_lsp(&["fmt", arg(&copy)], None);
        assert_eq!(output.status.code(), Some(0), "{sdk}: {}", stderr(&output));
        let output = mdl_lsp(&["fmt", "--check", arg(&copy)], None);
        assert_eq!(output.status.code(), Some(0), "{sdk}: not idempotent");
        assert_eq!(findings(&copy), before, "{sdk}");
        let _ = std::fs::remove_dir_all(&copy);
    }
}
