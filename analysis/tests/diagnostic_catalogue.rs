//! Every diagnostic code that the analysis emits is documented in
//! `docs/diagnostics.md`, and every documented code is emitted somewhere.

use std::collections::BTreeSet;
use std::path::Path;

fn emitted_codes() -> BTreeSet<String> {
    let mut codes = BTreeSet::new();
    let mut pending = vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("src")];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                pending.push(path);
                continue;
            }
            let source = std::fs::read_to_string(&path).unwrap();
            // Every constructor and helper names the code first:
            // `Diagnostic::error("code", ...)`, `self.error("code", ...)`,
            // `error("code", ...)`.
            for constructor in ["error(", "warning(", "hint("] {
                for (at, _) in source.match_indices(constructor) {
                    let rest = source[at + constructor.len()..].trim_start();
                    if let Some(quoted) = rest.strip_prefix('"') {
                        let code = &quoted[..quoted.find('"').unwrap()];
                        // Codes are kebab-case; other helpers take a message.
                        if code
                            .bytes()
                            .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-')
                        {
                            codes.insert(code.to_string());
                        }
                    }
                }
            }
        }
    }
    codes
}

fn documented_codes() -> BTreeSet<String> {
    let catalogue = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/diagnostics.md"),
    )
    .unwrap();
    catalogue
        .lines()
        .filter_map(|line| line.strip_prefix("### `"))
        .map(|rest| rest[..rest.find('`').unwrap()].to_string())
        .collect()
}

#[test]
fn every_emitted_code_is_documented_and_every_documented_code_is_emitted() {
    let emitted = emitted_codes();
    let documented = documented_codes();
    assert!(emitted.len() > 15, "found only {emitted:?}");
    let undocumented: Vec<_> = emitted.difference(&documented).collect();
    let unused: Vec<_> = documented.difference(&emitted).collect();
    assert!(
        undocumented.is_empty(),
        "codes missing from docs/diagnostics.md: {undocumented:?}"
    );
    assert!(
        unused.is_empty(),
        "documented codes that nothing emits: {unused:?}"
    );
}

/// The language server links each diagnostic to `diagnostics.md#code`, so
/// every entry needs that anchor right above its heading.
#[test]
fn every_documented_code_has_its_link_anchor() {
    let catalogue = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/diagnostics.md"),
    )
    .unwrap();
    let lines: Vec<&str> = catalogue.lines().collect();
    for (index, line) in lines.iter().enumerate() {
        let Some(rest) = line.strip_prefix("### `") else {
            continue;
        };
        let code = &rest[..rest.find('`').unwrap()];
        let anchor = format!("<a id=\"{code}\"></a>");
        assert!(
            index > 0 && lines[index - 1] == anchor,
            "`{code}` lacks the line {anchor} above its heading"
        );
    }
}
