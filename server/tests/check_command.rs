//! `mdl-lsp check` run as a real process on files written to disk.

mod fixtures;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn mdl_lsp(args: &[&str], env: &[(&str, &str)]) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_mdl-lsp"));
    command
        .args(args)
        .env_remove("MDL_SYSTEM_PATH")
        .env_remove("MDL_USER_PATH");
    for (key, value) in env {
        command.env(key, value);
    }
    command.output().expect("mdl-lsp runs")
}

/// A fresh directory with the given files.
fn tree(name: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mdl-lsp-check-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for (path, text) in files {
        let path = dir.join(path);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    dir
}

fn json(output: &Output) -> serde_json::Value {
    serde_json::from_slice(&output.stdout).unwrap_or_else(|error| {
        panic!(
            "not JSON ({error}): {}",
            String::from_utf8_lossy(&output.stdout)
        )
    })
}

fn arg(path: &Path) -> &str {
    path.to_str().unwrap()
}

#[test]
fn a_clean_module_exits_zero() {
    let dir = tree(
        "clean",
        &[(
            "m.mdl",
            "mdl 1.4;\nimport ::df::*;\nexport float f() { return 1.0; }\n",
        )],
    );
    let output = mdl_lsp(&["check", arg(&dir.join("m.mdl"))], &[]);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert!(
        String::from_utf8_lossy(&output.stderr).contains("checked 1 file: 0 errors, 0 warnings")
    );
}

#[test]
fn hints_are_printed_only_with_the_hints_flag() {
    // `::df::*` is unused: an `unused-import` hint (section 15.1).
    let dir = tree(
        "hints",
        &[(
            "m.mdl",
            "mdl 1.4;\nimport ::df::*;\nexport float f() { return 1.0; }\n",
        )],
    );
    let quiet = mdl_lsp(&["check", "--format", "json", arg(&dir.join("m.mdl"))], &[]);
    assert_eq!(json(&quiet), serde_json::json!([]));
    let human = mdl_lsp(&["check", arg(&dir.join("m.mdl"))], &[]);
    assert!(!String::from_utf8_lossy(&human.stderr).contains("unused-import"));
    let hinted = mdl_lsp(
        &[
            "check",
            "--hints",
            "--format",
            "json",
            arg(&dir.join("m.mdl")),
        ],
        &[],
    );
    assert_eq!(hinted.status.code(), Some(0));
    let report = json(&hinted);
    assert_eq!(report[0]["code"], "unused-import", "{report:#}");
    assert_eq!(report[0]["severity"], "hint");
    let human = mdl_lsp(&["check", "--hints", arg(&dir.join("m.mdl"))], &[]);
    let stderr = String::from_utf8_lossy(&human.stderr);
    assert!(stderr.contains("unused-import"), "{stderr}");
    assert!(
        stderr.contains("checked 1 file: 0 errors, 0 warnings"),
        "{stderr}"
    );
}

#[test]
fn json_output_has_the_documented_shape() {
    let dir = tree(
        "json",
        &[(
            "pkg/m.mdl",
            "mdl 1.4;\nimport ::missing::*;\nstring g = \"Öl\";\n",
        )],
    );
    let output = mdl_lsp(&["check", "--format", "json", arg(&dir)], &[]);
    assert_eq!(output.status.code(), Some(1));
    let report = json(&output);
    let diagnostics = report.as_array().unwrap();
    assert_eq!(diagnostics.len(), 2, "{report:#}");
    let missing = &diagnostics[0];
    assert_eq!(missing["file"], format!("{}/pkg/m.mdl", dir.display()));
    assert_eq!(missing["severity"], "error");
    assert_eq!(missing["code"], "module-not-found");
    assert_eq!(
        missing["range"]["start"],
        serde_json::json!({"line": 2, "column": 8})
    );
    assert_eq!(
        missing["range"]["end"],
        serde_json::json!({"line": 2, "column": 17})
    );
    assert_eq!(missing["related"], serde_json::json!([]));
    let global = &diagnostics[1];
    assert_eq!(global["code"], "global-variable");
    // `string g = "Öl";` is 16 characters but 17 bytes: columns count characters.
    assert_eq!(
        global["range"]["end"],
        serde_json::json!({"line": 3, "column": 17})
    );
}

#[test]
fn search_paths_come_from_the_command_line_and_the_environment() {
    let lib = tree(
        "lib",
        &[(
            "lib/util.mdl",
            "mdl 1.4;\nexport float one() { return 1.0; }\n",
        )],
    );
    let app = tree(
        "app",
        &[("main.mdl", "mdl 1.4;\nimport ::lib::util::one;\n")],
    );
    let main = app.join("main.mdl");
    assert_eq!(mdl_lsp(&["check", arg(&main)], &[]).status.code(), Some(1));
    assert_eq!(
        mdl_lsp(&["check", "-I", arg(&lib), arg(&main)], &[])
            .status
            .code(),
        Some(0)
    );
    for variable in ["MDL_SYSTEM_PATH", "MDL_USER_PATH"] {
        let value = format!("/nonexistent-dir-is-skipped:{}", lib.display());
        let output = mdl_lsp(&["check", arg(&main)], &[(variable, value.as_str())]);
        assert_eq!(
            output.status.code(),
            Some(0),
            "{variable}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
}

#[test]
fn only_the_named_files_are_reported() {
    let dir = tree(
        "named",
        &[
            ("main.mdl", "mdl 1.4;\nimport ::broken::*;\n"),
            ("broken.mdl", "mdl 1.4;\nimport ::nowhere::*;\n"),
        ],
    );
    let output = mdl_lsp(
        &["check", "--format", "json", arg(&dir.join("main.mdl"))],
        &[],
    );
    assert_eq!(output.status.code(), Some(0));
    assert_eq!(json(&output), serde_json::json!([]));
}

#[test]
fn related_locations_point_into_other_files() {
    let dir = tree(
        "cycle",
        &[
            ("a.mdl", "mdl 1.4;\nimport ::b::*;\n"),
            ("b.mdl", "mdl 1.4;\nimport ::a::*;\n"),
        ],
    );
    let output = mdl_lsp(&["check", "--format", "json", arg(&dir.join("a.mdl"))], &[]);
    let report = json(&output);
    assert_eq!(report[0]["code"], "import-cycle");
    assert!(
        report[0]["related"][0]["file"]
            .as_str()
            .unwrap()
            .ends_with("b.mdl")
    );
    let human = mdl_lsp(&["check", arg(&dir.join("a.mdl"))], &[]);
    let stderr = String::from_utf8_lossy(&human.stderr);
    assert!(stderr.contains("error[import-cycle]"), "{stderr}");
    assert!(stderr.contains("b.mdl:2:8"), "{stderr}");
}

#[test]
fn usage_and_io_failures_exit_two() {
    assert_eq!(mdl_lsp(&["check"], &[]).status.code(), Some(2));
    assert_eq!(
        mdl_lsp(&["check", "--format", "xml", "x.mdl"], &[])
            .status
            .code(),
        Some(2)
    );
    assert_eq!(
        mdl_lsp(&["check", "/nonexistent/m.mdl"], &[]).status.code(),
        Some(2)
    );
    assert_eq!(
        mdl_lsp(&["check", "-I", "/nonexistent", "/tmp"], &[])
            .status
            .code(),
        Some(2)
    );
    let dir = tree("binary", &[]);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("bad.mdl"), [0x6d, 0x64, 0xff, 0xfe]).unwrap();
    let output = mdl_lsp(&["check", arg(&dir.join("bad.mdl"))], &[]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("not UTF-8"));
}

#[test]
fn the_shared_corpus_checks_without_errors() {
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
        let root = corpus.join(sdk);
        let output = mdl_lsp(
            &["check", "--format", "json", "-I", arg(&root), arg(&root)],
            &[],
        );
        assert_eq!(output.status.code(), Some(0), "{sdk}");
        for diagnostic in json(&output).as_array().unwrap() {
            assert_eq!(
                diagnostic["code"], "unsupported-version",
                "{sdk}: {diagnostic:#}"
            );
        }
    }
}

#[test]
fn archives_at_the_top_of_a_search_root_provide_modules_and_are_checked() {
    let dir = tree(
        "archive",
        &[(
            "user.mdl",
            "mdl 1.4;\nimport ::pkg::f;\nexport float g() { return pkg::f(); }\n",
        )],
    );
    let manifest =
        "mdl=\"1.4\"\nversion=\"1.0.0\"\nmodule=\"::pkg\"\nexports.function=\"::pkg::f\"\n";
    fixtures::write_archive(
        &dir.join("pkg.mdr"),
        &[
            ("MANIFEST", manifest),
            ("pkg.mdl", "mdl 1.4;\nexport float f() { return 1.0; }\n"),
        ],
    );
    let output = mdl_lsp(&["check", "--format", "json", arg(&dir)], &[]);
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stdout)
    );
    assert_eq!(json(&output), serde_json::json!([]));

    // A manifest that forgets an export is reported in the MANIFEST.
    let incomplete = "mdl=\"1.4\"\nversion=\"1.0.0\"\nmodule=\"::pkg\"\n";
    fixtures::write_archive(
        &dir.join("pkg.mdr"),
        &[
            ("MANIFEST", incomplete),
            ("pkg.mdl", "mdl 1.4;\nexport float f() { return 1.0; }\n"),
        ],
    );
    let output = mdl_lsp(&["check", "--format", "json", arg(&dir)], &[]);
    assert_eq!(output.status.code(), Some(1));
    let report = json(&output);
    assert_eq!(report[0]["code"], "manifest-export-list");
    assert_eq!(
        report[0]["file"],
        format!("{}/pkg.mdr/MANIFEST", dir.display())
    );

    // A file that is no archive at all.
    std::fs::write(dir.join("broken.mdr"), b"not an archive").unwrap();
    let output = mdl_lsp(
        &["check", "--format", "json", arg(&dir.join("broken.mdr"))],
        &[],
    );
    assert_eq!(output.status.code(), Some(1));
    assert_eq!(json(&output)[0]["code"], "archive-invalid");
}

#[test]
fn base_is_found_in_the_install_places_when_no_search_path_holds_it() {
    if std::path::Path::new("/opt/nvidia/mdl/base.mdl").exists() {
        // The MDL SDK's system path of this machine comes first.
        return;
    }
    let home = tree(
        "base-home",
        &[
            // A stub that forwards to a compiler's built-in is skipped.
            ("Documents/mdl/base.mdl", "mdl 1.4;\n"),
            (
                ".local/share/ov/pkg/create-2023.1/kit/mdl/core/mdl/base.mdl",
                "mdl 1.4;\nexport float perlin_noise_texture() { return 0.5; }\n",
            ),
        ],
    );
    let dir = tree(
        "base-user",
        &[(
            "m.mdl",
            "mdl 1.4;\nimport ::base::*;\nexport float f() { return base::perlin_noise_texture(); }\n",
        )],
    );
    let home_env = [("HOME", arg(&home))];
    let output = mdl_lsp(
        &["check", "--format", "json", arg(&dir.join("m.mdl"))],
        &home_env,
    );
    assert_eq!(
        json(&output),
        serde_json::json!([]),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(output.status.code(), Some(0));

    // Without an installed copy: one error that says what to do.
    std::fs::remove_dir_all(home.join(".local")).unwrap();
    let output = mdl_lsp(
        &["check", "--format", "json", arg(&dir.join("m.mdl"))],
        &home_env,
    );
    assert_eq!(output.status.code(), Some(1));
    let reported = json(&output);
    let reported = reported.as_array().unwrap();
    assert_eq!(reported.len(), 1, "{reported:?}");
    assert_eq!(reported[0]["code"], "module-not-found");
    assert!(
        reported[0]["message"]
            .as_str()
            .unwrap()
            .contains("MDL_SYSTEM_PATH")
    );
}

#[test]
fn only_the_named_files_and_what_they_import_are_read() {
    let dir = tree(
        "lazy",
        &[
            (
                "m.mdl",
                "mdl 1.4;\nimport ::lib::f;\nexport material m(uniform texture_2d t = texture_2d(\"fake.png\")) = material(ior: color(lib::f(1.0)));\n",
            ),
            ("lib.mdl", "mdl 1.4;\nexport float f() { return 1.0; }\n"),
            ("fake.png", "GIF89a, no PNG"),
        ],
    );
    // A module nothing imports that could not be read: a file over the
    // size a module may have (sparse, so it costs no disk).
    std::fs::File::create(dir.join("huge.mdl"))
        .unwrap()
        .set_len(80 << 20)
        .unwrap();
    let output = mdl_lsp(&["check", "--format", "json", arg(&dir.join("m.mdl"))], &[]);
    assert_eq!(
        output.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let codes: Vec<String> = json(&output)
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["code"].as_str().unwrap().to_string())
        .collect();
    // The import was read (its signature makes the call wrong), and so was
    // the referenced texture's head.
    assert_eq!(
        codes,
        ["unused-parameter", "resource-format", "too-many-arguments"],
        "{codes:?}"
    );
    // Named, the huge module is refused with a clear error.
    let output = mdl_lsp(&["check", arg(&dir.join("huge.mdl"))], &[]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("larger than 64 MiB"));
}

#[test]
fn repeated_diagnostics_are_capped_in_the_human_output() {
    let calls: String = (0..100)
        .map(|i| format!("    float v{i} = missing_{i}();\n"))
        .collect();
    let text = format!("mdl 1.4;\nexport float f() {{\n{calls}    return 1.0;\n}}\n");
    let dir = tree("capped", &[("m.mdl", &text)]);
    let human = mdl_lsp(&["check", arg(&dir.join("m.mdl"))], &[]);
    let stderr = String::from_utf8_lossy(&human.stderr);
    assert_eq!(
        stderr.matches("error[unknown-name]").count(),
        20,
        "{stderr}"
    );
    assert!(
        stderr.contains("note: 80 more `unknown-name` diagnostics in"),
        "{stderr}"
    );
    assert!(stderr.contains("checked 1 file: 100 errors"), "{stderr}");
    // JSON lists every one.
    let output = mdl_lsp(&["check", "--format", "json", arg(&dir.join("m.mdl"))], &[]);
    let unknown = json(&output)
        .as_array()
        .unwrap()
        .iter()
        .filter(|d| d["code"] == "unknown-name")
        .count();
    assert_eq!(unknown, 100);
}
