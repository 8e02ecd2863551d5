//! `mdl-lsp parse` run as a real process.

use std::path::PathBuf;
use std::process::{Command, Output};

fn mdl_lsp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_mdl-lsp"))
        .args(args)
        .output()
        .expect("mdl-lsp runs")
}

fn write_temp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mdl-lsp-parse-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let path = dir.join(name);
    std::fs::write(&path, text).expect("a temporary file");
    path
}

#[test]
fn a_clean_file_exits_zero_and_prints_nothing() {
    let path = write_temp(
        "clean.mdl",
        "mdl 1.4;\nexport float f(float x) { return x * 2.0; }\n",
    );
    let output = mdl_lsp(&["parse", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0));
    assert!(output.stdout.is_empty());
    assert!(
        output.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
}

#[test]
fn syntax_errors_are_reported_with_file_line_and_column_and_exit_one() {
    let path = write_temp(
        "broken.mdl",
        "mdl 1.4;\nfloat f() {\n  float x = 1.0\n  return x;\n}\n",
    );
    let output = mdl_lsp(&["parse", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("error[missing-token]: expected `;`"),
        "{stderr}"
    );
    assert!(
        stderr.contains(&format!("{}:3:16", path.display())),
        "{stderr}"
    );
    assert!(stderr.contains("1 syntax error in 1 file"), "{stderr}");
    assert!(
        !stderr.contains('\u{1b}'),
        "no colour codes when not on a terminal"
    );
}

#[test]
fn the_tree_is_printed_with_fields_and_positions() {
    let path = write_temp("tree.mdl", "mdl 1.4;\n");
    let output = mdl_lsp(&["parse", "--tree", path.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(0));
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert_eq!(
        stdout.trim_end(),
        "(source_file 1:1-2:1)\n  (version_declaration 1:1-1:9)\n    version: (float_literal 1:5-1:8 \"1.4\")"
    );
}

#[test]
fn an_unreadable_file_exits_two() {
    let output = mdl_lsp(&["parse", "/nonexistent/file.mdl"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("cannot read /nonexistent/file.mdl"));
}

#[test]
fn a_usage_error_exits_two() {
    assert_eq!(mdl_lsp(&["parse"]).status.code(), Some(2));
    assert_eq!(mdl_lsp(&["frobnicate"]).status.code(), Some(2));
    assert_eq!(mdl_lsp(&["--help"]).status.code(), Some(0));
}

#[test]
fn a_directory_stands_for_its_mdl_files() {
    let root = std::env::temp_dir().join(format!("mdl-lsp-parse-dir-{}", std::process::id()));
    std::fs::create_dir_all(root.join("pkg")).unwrap();
    std::fs::write(root.join("a.mdl"), "mdl 1.4;\n").unwrap();
    std::fs::write(root.join("pkg/b.mdl"), "float f() = ;\n").unwrap();
    std::fs::write(root.join("notes.txt"), "not mdl (((").unwrap();
    let output = mdl_lsp(&["parse", root.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("b.mdl:1:11"), "{stderr}");
    assert!(stderr.contains("in 2 files"), "{stderr}");
}
