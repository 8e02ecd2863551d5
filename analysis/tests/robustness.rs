//! No input makes the analysis panic or hang: truncated and byte-mutated
//! versions of real modules (the shared corpus when present, the standard
//! modules always) are checked like any other file.

use std::collections::BTreeMap;
use std::path::Path;

use mdl_analysis::AnalysisHost;
use mdl_analysis::modules::StdModule;

/// A small deterministic generator (64-bit LCG): the same mutations on
/// every run.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self, bound: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 33) as usize) % bound.max(1)
    }
}

fn sources() -> Vec<(String, String)> {
    let mut sources: Vec<(String, String)> = StdModule::ALL
        .iter()
        .filter_map(|module| {
            module
                .source()
                .map(|text| (format!("/{}.mdl", module.name()), text.to_string()))
        })
        .collect();
    let corpus = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/corpus/mdl-sdk-2019");
    let mut pending = vec![corpus.clone()];
    while let Some(dir) = pending.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for path in entries.flatten().map(|entry| entry.path()) {
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|ext| ext == "mdl")
                && let Ok(text) = std::fs::read_to_string(&path)
            {
                sources.push((
                    format!("/corpus/{}", path.strip_prefix(&corpus).unwrap().display()),
                    text,
                ));
            }
        }
    }
    sources
}

/// Bytes that make interesting damage: delimiters, operators, quotes,
/// digits, letters, a newline, a non-ASCII character.
const REPLACEMENTS: &[&str] = &[
    "(", ")", "{", "}", "[[", "]]", ";", ",", "\"", "'", "/*", "*/", "::", ".", "=", "<", ">", "0",
    "9.9d", "x", "\n", "é", "", "let", "import",
];

#[test]
fn truncated_and_mutated_modules_never_panic() {
    let sources = sources();
    let mut host = AnalysisHost::new();
    let mut listing = BTreeMap::new();
    let files: Vec<_> = sources
        .iter()
        .map(|(path, text)| {
            let id = host.add_file(text.clone());
            listing.insert(path.clone(), id);
            (id, text.clone())
        })
        .collect();
    host.set_search_roots(vec![("/root".to_string(), listing)]);
    let mut random = Lcg(0x6d646c);
    let mut checked = 0;
    for (file, original) in &files {
        // Keep the big modules to fewer rounds so the test stays quick.
        let rounds = if original.len() > 50_000 { 12 } else { 40 };
        for _ in 0..rounds {
            let mut cut = random.next(original.len());
            while !original.is_char_boundary(cut) {
                cut -= 1;
            }
            host.edit_file(*file, cut..original.len(), "");
            host.diagnostics(*file);
            host.edit_file(*file, cut..cut, &original[cut..]);
            let mut at = random.next(original.len());
            while !original.is_char_boundary(at) {
                at -= 1;
            }
            let mut end = (at + 1 + random.next(3)).min(original.len());
            while !original.is_char_boundary(end) {
                end += 1;
            }
            let replacement = REPLACEMENTS[random.next(REPLACEMENTS.len())];
            host.edit_file(*file, at..end, replacement);
            host.diagnostics(*file);
            host.edit_file(*file, at..at + replacement.len(), &original[at..end]);
            checked += 2;
        }
        assert_eq!(host.file_text(*file), original, "the edits were undone");
    }
    assert!(checked >= 100, "only {checked} variants were checked");
}

#[test]
fn pathological_inputs_never_panic() {
    let inputs = [
        String::new(),
        "\u{feff}".to_string(),
        "mdl 1.4;".repeat(1000),
        format!(
            "mdl 1.4;\nfloat f() {{ return {}1{}; }}\n",
            "(".repeat(400),
            ")".repeat(400)
        ),
        format!("mdl 1.4;\nfloat f() {{ {} }}\n", "{".repeat(300)),
        // Constant expressions are evaluated recursively (section 6.5).
        format!(
            "mdl 1.4;\nconst int k = {}1{};\nfloat[{}2{}] a;\n",
            "(".repeat(5000),
            ")".repeat(5000),
            "-".repeat(3001),
            "+1".repeat(3000)
        ),
        format!("mdl 1.4;\nconst float f = {}0.0;\n", "1.0 / ".repeat(2000)),
        format!(
            "mdl 1.4;\nfloat f() {{ return {}; }}\n",
            vec!["1"; 2000].join(" + ")
        ),
        "mdl 1.4;\nimport ::a::*;\nimport ::a::*;\nusing a import *;\n".to_string(),
        "mdl 1.4;\nstruct s { s next; };\ntypedef t t;\nenum e { a = a };\n".to_string(),
        "mdl 1.4;\nfloat f(float[<n>] a, float[<n>] b, int n) { return a[n]; }\n".to_string(),
        "\0\0\0mdl\0".to_string(),
    ];
    for input in inputs {
        let mut host = AnalysisHost::new();
        let id = host.add_file(input.clone());
        host.set_search_roots(vec![(
            "/r".to_string(),
            BTreeMap::from([("/m.mdl".to_string(), id)]),
        )]);
        host.diagnostics(id);
    }
}

/// Selection ranges around a literal deep in a generated chain of 1,000
/// additions: each range inside the next, from the literal out to the
/// whole file, at most `MAX_SELECTION_RANGES` of them (the protocol nests
/// each range in the next one, which clients follow by recursion).
#[test]
fn selection_ranges_of_a_deep_chain_are_bounded_and_nested() {
    let terms: Vec<String> = (0..1000).map(|i| format!("{i}.0")).collect();
    let text = format!(
        "mdl 1.4;\nexport float f() {{\n    return {};\n}}\n",
        terms.join(" + ")
    );
    let mut host = AnalysisHost::new();
    let file = host.add_file(text.clone());
    host.set_search_roots(vec![(
        "root".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    let offset = text.find("500.0").unwrap();
    let ranges = host.selection_ranges(file, offset);
    assert_eq!(
        ranges.len(),
        mdl_analysis::ide::structure::MAX_SELECTION_RANGES
    );
    assert_eq!(&text[ranges[0].clone()], "500.0");
    assert_eq!(ranges.last().unwrap().clone(), 0..text.len());
    for pair in ranges.windows(2) {
        assert!(
            pair[1].start <= pair[0].start && pair[0].end <= pair[1].end && pair[0] != pair[1],
            "{:?} is not inside {:?}",
            pair[0],
            pair[1]
        );
    }
}
