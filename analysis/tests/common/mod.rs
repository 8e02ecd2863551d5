//! What the rule tests share: a host with the fixtures as the files of one
//! search root, and their findings as (code, the text of the range), the
//! unused-name warnings aside.

#![allow(dead_code)]

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;

pub mod fixture;

/// The Rust sources under `dir` of the analysis crate (`src`, `src/check`),
/// each with its text.
pub fn crate_sources(dir: &str) -> Vec<(std::path::PathBuf, String)> {
    let mut found = Vec::new();
    let mut pending = vec![std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(dir)];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|ext| ext == "rs") {
                let text = std::fs::read_to_string(&path).unwrap();
                found.push((path, text));
            }
        }
    }
    assert!(!found.is_empty(), "no sources under {dir}");
    found
}

/// The findings of every fixture (path, text), with its path.
pub fn check_files(files: &[(&str, &str)]) -> Vec<(String, &'static str, String)> {
    let mut host = AnalysisHost::new();
    let mut listing = BTreeMap::new();
    let mut ids = Vec::new();
    for (path, text) in files {
        let id = host.add_file(text.to_string());
        listing.insert(path.to_string(), id);
        ids.push((path.to_string(), id, text.to_string()));
    }
    host.set_search_roots(vec![("/root".to_string(), listing)]);
    let mut found = Vec::new();
    for (path, id, text) in ids {
        for d in host.diagnostics(id) {
            if !d.code.starts_with("unused-") {
                found.push((path.clone(), d.code, text[d.range.clone()].to_string()));
            }
        }
    }
    found
}

/// The findings of one module, `/m.mdl`.
pub fn check(text: &str) -> Vec<(&'static str, String)> {
    check_files(&[("/m.mdl", text)])
        .into_iter()
        .map(|(_, code, text)| (code, text))
        .collect()
}

/// A host with the fixtures (path, text) as the files of one search root,
/// and their ids in the same order.
pub fn host_with(files: &[(&str, &str)]) -> (AnalysisHost, Vec<mdl_analysis::FileId>) {
    let mut host = AnalysisHost::new();
    let mut listing = BTreeMap::new();
    let mut ids = Vec::new();
    for (path, text) in files {
        let id = host.add_file(text.to_string());
        listing.insert(path.to_string(), id);
        ids.push(id);
    }
    host.set_search_roots(vec![("/root".to_string(), listing)]);
    (host, ids)
}
