//! The cold check of the whole 2019 corpus and the re-check of `base.mdl`
//! after a one-character edit in a function body. Run with
//! `cargo bench -p mdl-analysis`; results go to `docs/benchmarks.md`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use mdl_analysis::input::{RESOURCE_HEAD_BYTES, ResourceFile};
use mdl_analysis::{AnalysisHost, FileId};

const COLD_RUNS: usize = 10;
const EDIT_RUNS: usize = 50;

fn main() {
    let root = std::env::var_os("MDL_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/corpus"))
        .join("mdl-sdk-2019");
    if !root.is_dir() {
        eprintln!("no corpus at {}: nothing to measure", root.display());
        return;
    }
    let files = mdl_files(&root);
    // The textures and measurements the corpus names: read before timing,
    // as a host reads them once.
    let resources = resource_files(&root);

    let mut cold = Vec::new();
    for _ in 0..COLD_RUNS {
        let start = Instant::now();
        let (host, ids) = load(&root, &files, &resources);
        // Hints (unused imports) are the only findings in the corpus.
        let findings = ids
            .values()
            .flat_map(|id| host.diagnostics(*id))
            .filter(|diagnostic| diagnostic.severity != mdl_analysis::Severity::Hint)
            .count();
        cold.push(start.elapsed());
        assert_eq!(findings, 0, "the corpus checks clean");
    }
    println!(
        "cold check of {} files ({} bytes), median of {COLD_RUNS}: {:.1} ms",
        files.len(),
        files.iter().map(|(_, text)| text.len()).sum::<usize>(),
        median(cold).as_secs_f64() * 1e3
    );

    let (mut host, ids) = load(&root, &files, &resources);
    for id in ids.values() {
        host.diagnostics(*id);
    }
    let base = ids["/base.mdl"];
    let original = host.file_text(base).to_string();
    let offset = digit_in_a_function_body(&original);
    let mut edits = Vec::new();
    for run in 0..EDIT_RUNS {
        let digit = ((b'0' + (run % 10) as u8) as char).to_string();
        let start = Instant::now();
        host.edit_file(base, offset..offset + 1, &digit);
        let count = host.diagnostics(base).len();
        edits.push(start.elapsed());
        assert_eq!(count, 0);
    }
    assert_eq!(host.file_text(base).len(), original.len());
    println!(
        "re-check of base.mdl after a one-character edit at byte {offset}, median of {EDIT_RUNS}: {:.1} ms",
        median(edits).as_secs_f64() * 1e3
    );
}

fn median(mut samples: Vec<Duration>) -> Duration {
    samples.sort();
    samples[samples.len() / 2]
}

fn load(
    root: &Path,
    files: &[(PathBuf, String)],
    resources: &BTreeMap<String, ResourceFile>,
) -> (AnalysisHost, BTreeMap<String, FileId>) {
    let mut host = AnalysisHost::new();
    let mut ids = BTreeMap::new();
    for (path, text) in files {
        let canonical = format!(
            "/{}",
            path.strip_prefix(root)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/")
        );
        ids.insert(canonical, host.add_file(text.clone()));
    }
    host.set_search_roots(vec![(root.display().to_string(), ids.clone())]);
    host.set_resource_files(vec![resources.clone()]);
    (host, ids)
}

/// Every file of the corpus that is not MDL, as a resource.
fn resource_files(root: &Path) -> BTreeMap<String, ResourceFile> {
    let mut found = BTreeMap::new();
    let mut pending = vec![root.to_path_buf()];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir)
            .expect("a readable corpus")
            .flatten()
        {
            let path = entry.path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|ext| ext != "mdl") {
                let bytes = std::fs::read(&path).expect("a readable resource");
                let canonical = format!(
                    "/{}",
                    path.strip_prefix(root)
                        .unwrap()
                        .to_string_lossy()
                        .replace('\\', "/")
                );
                let head = bytes[..bytes.len().min(RESOURCE_HEAD_BYTES)].to_vec();
                found.insert(
                    canonical,
                    ResourceFile {
                        size: bytes.len() as u64,
                        head,
                    },
                );
            }
        }
    }
    found
}

/// A digit of a numeric literal inside a function body, past the middle.
fn digit_in_a_function_body(text: &str) -> usize {
    let start = text.len() / 2;
    let body = start + text[start..].find("return ").expect("a return statement");
    body + text[body..]
        .find(|c: char| c.is_ascii_digit())
        .expect("a digit after it")
}

fn mdl_files(root: &Path) -> Vec<(PathBuf, String)> {
    let mut found = Vec::new();
    let mut pending = vec![root.to_path_buf()];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir)
            .expect("a readable corpus")
            .flatten()
        {
            let path = entry.path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|ext| ext == "mdl") {
                let text = std::fs::read_to_string(&path).expect("UTF-8 corpus files");
                found.push((path, text));
            }
        }
    }
    found.sort();
    found
}
