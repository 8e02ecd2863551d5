//! The language server over real stdio on the 2019 corpus: the latency
//! from `didChange` to `publishDiagnostics` on `base.mdl` after a
//! one-character edit, completion and hover, the cold start to the first
//! diagnostics of a file that imports `::base`, and the resident memory
//! with every corpus file open. `cargo bench -p mdl-lsp`; the figures go to
//! `docs/benchmarks.md`.

#[path = "../tests/lsp_client/mod.rs"]
mod lsp_client;

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use lsp_client::{Client, uri};
use serde_json::json;

fn percentile(mut samples: Vec<Duration>, p: f64) -> f64 {
    samples.sort();
    let index = ((samples.len() as f64 - 1.0) * p).round() as usize;
    samples[index].as_secs_f64() * 1e3
}

fn main() {
    let root = std::env::var_os("MDL_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/corpus"))
        .join("mdl-sdk-2019");
    if !root.is_dir() {
        eprintln!("no corpus at {}: nothing to measure", root.display());
        return;
    }
    let root = std::fs::canonicalize(root).unwrap();

    // Cold start: a new server, a file of its own folder that imports
    // ::base from the corpus as a search path.
    let user = std::env::temp_dir().join(format!("mdl-lsp-bench-{}", std::process::id()));
    std::fs::create_dir_all(&user).unwrap();
    let importer = user.join("uses_base.mdl");
    let importer_text = "mdl 1.4;\nimport ::base::*;\nexport float f() { return base::perlin_noise_texture().mono; }\n";
    std::fs::write(&importer, importer_text).unwrap();
    let started = Instant::now();
    let mut client = Client::start();
    client.request(
        "initialize",
        json!({"processId": null, "rootUri": uri(&user),
               "initializationOptions": {"searchPaths": [root.display().to_string()]},
               "capabilities": {}}),
    );
    client.notify("initialized", json!({}));
    let published = client.open(&importer, importer_text);
    let cold = started.elapsed();
    // The import resolved: the search path was indexed before the answer.
    let errors: Vec<&serde_json::Value> = published["diagnostics"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|diagnostic| diagnostic["severity"] == 1)
        .collect();
    assert!(errors.is_empty(), "{errors:?}");
    client.stop();
    println!(
        "cold start to the first diagnostics of a file importing ::base: {:.1} ms",
        cold.as_secs_f64() * 1e3
    );

    // Edits, completion and hover on base.mdl.
    let mut client = Client::start();
    client.request(
        "initialize",
        json!({"processId": null, "rootUri": uri(&root), "capabilities": {}}),
    );
    client.notify("initialized", json!({}));
    let base = root.join("base.mdl");
    let text = std::fs::read_to_string(&base).unwrap();
    client.open(&base, &text);
    let body = text.len() / 2 + text[text.len() / 2..].find("return ").unwrap();
    let digit = body + text[body..].find(|c: char| c.is_ascii_digit()).unwrap();
    let line = text[..digit].matches('\n').count();
    let column = digit - text[..digit].rfind('\n').map_or(0, |i| i + 1);
    let mut edits = Vec::new();
    for run in 0..60 {
        let version = 2 + run;
        let started = Instant::now();
        client.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri(&base), "version": version},
                   "contentChanges": [{"range": {"start": {"line": line, "character": column},
                                                  "end": {"line": line, "character": column + 1}},
                                       "text": ((run % 10) as u8 + b'0').to_string()}]}),
        );
        client.diagnostics_for_version(&uri(&base), version as i64);
        edits.push(started.elapsed());
    }
    let position = json!({"line": line, "character": column});
    let mut completions = Vec::new();
    let mut hovers = Vec::new();
    for _ in 0..60 {
        let started = Instant::now();
        client.request(
            "textDocument/completion",
            json!({"textDocument": {"uri": uri(&base)}, "position": position}),
        );
        completions.push(started.elapsed());
        let started = Instant::now();
        client.request(
            "textDocument/hover",
            json!({"textDocument": {"uri": uri(&base)}, "position": position}),
        );
        hovers.push(started.elapsed());
    }
    println!(
        "didChange to publishDiagnostics on base.mdl: p50 {:.1} ms, p95 {:.1} ms (60 edits)",
        percentile(edits.clone(), 0.5),
        percentile(edits, 0.95)
    );
    println!(
        "completion: p50 {:.1} ms, p95 {:.1} ms; hover: p50 {:.1} ms, p95 {:.1} ms",
        percentile(completions.clone(), 0.5),
        percentile(completions, 0.95),
        percentile(hovers.clone(), 0.5),
        percentile(hovers, 0.95)
    );

    // Every corpus module open.
    let mut pending = vec![root.clone()];
    let mut opened = 1;
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).unwrap().flatten() {
            let path = entry.path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|ext| ext == "mdl") && path != base {
                let text = std::fs::read_to_string(&path).unwrap();
                client.open(&path, &text);
                opened += 1;
            }
        }
    }
    println!(
        "resident memory with all {opened} corpus modules open: {} MiB",
        client
            .resident_kib()
            .map_or("?".to_string(), |kib| format!("{:.1}", kib as f64 / 1024.0))
    );
    client.stop();
}
