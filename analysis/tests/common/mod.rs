//! What the rule tests share: a host with the fixtures as the files of one
//! search root, and their findings as (code, the text of the range), the
//! unused-name warnings aside.

#![allow(dead_code)]

use std::collections::BTreeMap;

use mdl_analysis::AnalysisHost;

pub mod fixture;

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
