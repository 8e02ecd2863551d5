//! What an edit recomputes (issue 3, points 1 and 12): names and types are
//! computed per top-level declaration, from that declaration's own text, so
//! an edit inside one function body re-resolves and re-types that function
//! alone, and the other declarations' results are reused as they were.

use std::collections::BTreeMap;

use mdl_analysis::{AnalysisHost, ExecutionLog, FileId};

const MODULE: &str = "mdl 1.4;
import ::df::*;

export struct pair { float a; float b = 1.0; };

export float first(float x) {
    float y = x * 2.0;
    return y;
}

export float second(pair p) {
    return p.a + first(p.b);
}

export const int count = 3;
";

fn host_with(text: &str) -> (AnalysisHost, ExecutionLog, FileId) {
    let (mut host, log) = AnalysisHost::logging_executions();
    let file = host.add_file(text.to_string());
    host.set_search_roots(vec![(
        "/project".to_string(),
        BTreeMap::from([("/m.mdl".to_string(), file)]),
    )]);
    (host, log, file)
}

/// The diagnostics, the `unused-import` hint of the unused `::df::*` aside.
fn problems(host: &AnalysisHost, file: FileId) -> Vec<mdl_analysis::Diagnostic> {
    host.diagnostics(file)
        .iter()
        .filter(|d| d.severity != mdl_analysis::Severity::Hint)
        .cloned()
        .collect()
}

fn executions(log: &ExecutionLog) -> Vec<String> {
    log.take()
}

fn count(entries: &[String], query: &str) -> usize {
    let prefix = format!("{query}(");
    entries
        .iter()
        .filter(|entry| entry.starts_with(&prefix))
        .count()
}

#[test]
fn a_first_check_types_every_declaration_once() {
    let (host, log, file) = host_with(MODULE);
    assert!(
        problems(&host, file).is_empty(),
        "{:?}",
        problems(&host, file)
    );
    let entries = executions(&log);
    // Six units: the version line, the import, the struct, two functions
    // and the constant (the standard modules' units are typed only where
    // a check of them is asked for).
    assert_eq!(count(&entries, "unit_types"), 6, "{entries:#?}");
    assert!(count(&entries, "unit_names") >= 6, "{entries:#?}");
}

#[test]
fn an_edit_inside_a_function_body_recomputes_that_function_alone() {
    let (mut host, log, file) = host_with(MODULE);
    assert!(problems(&host, file).is_empty());
    log.take();

    // Inside `first`'s body: `x * 2.0` becomes `x * 20.0`, which moves
    // every declaration after it by one byte.
    let at = MODULE.find("2.0;").unwrap();
    host.edit_file(file, at..at, "2");
    assert!(
        problems(&host, file).is_empty(),
        "{:?}",
        problems(&host, file)
    );
    let entries = executions(&log);
    assert_eq!(count(&entries, "unit_names"), 1, "{entries:#?}");
    assert_eq!(count(&entries, "unit_types"), 1, "{entries:#?}");
    // The uniform/varying analysis and the material, annotation and
    // resource rules are per declaration too.
    assert_eq!(count(&entries, "unit_uniformity"), 1, "{entries:#?}");
    assert_eq!(count(&entries, "unit_diagnostics"), 1, "{entries:#?}");
    // Only the edited function's own signature is read again, and found
    // unchanged, which is why `second`, its caller, is not retyped.
    assert_eq!(count(&entries, "function_signature"), 1, "{entries:#?}");
    assert_eq!(count(&entries, "struct_fields"), 0, "{entries:#?}");
    assert_eq!(count(&entries, "unit_items"), 1, "{entries:#?}");
    // The names a declaration uses are gathered for that declaration
    // alone; the unused imports are found from them again.
    assert_eq!(count(&entries, "unit_name_uses"), 1, "{entries:#?}");
    // So are the checks that read single nodes.
    assert_eq!(count(&entries, "unit_node_checks"), 1, "{entries:#?}");
}

#[test]
fn results_after_an_edit_are_those_of_a_fresh_analysis() {
    let (mut host, _log, file) = host_with(MODULE);
    assert!(problems(&host, file).is_empty());
    // A mistake in `second`, after the edited `first`: its offsets must
    // come out in the edited text's terms.
    let at = MODULE.find("2.0;").unwrap();
    host.edit_file(file, at..at, "  2");
    let mistake = host.file_text(file).find("p.a +").unwrap();
    host.edit_file(file, mistake..mistake + 3, "p.c");
    let edited = host.file_text(file).to_string();

    let (fresh, _, fresh_file) = host_with(&edited);
    let describe = |host: &AnalysisHost, file| {
        problems(host, file)
            .iter()
            .map(|d| (d.code, d.range.clone(), d.message.clone()))
            .collect::<Vec<_>>()
    };
    let after_edits = describe(&host, file);
    assert_eq!(after_edits, describe(&fresh, fresh_file));
    assert_eq!(after_edits.len(), 1, "{after_edits:?}");
    let (code, range, _) = &after_edits[0];
    assert_eq!(*code, "unknown-member");
    assert_eq!(&edited[range.clone()], "c");
    // Positions answered after the edits are in the edited text too.
    let use_of_first = edited.rfind("first(p.b)").unwrap();
    let symbol = host.symbol_at(file, use_of_first + 1).unwrap();
    let (_, declaration) = symbol.declaration.unwrap();
    assert_eq!(&edited[declaration], "first");
}

#[test]
fn an_edit_to_a_signature_retypes_its_callers() {
    let (mut host, log, file) = host_with(MODULE);
    assert!(problems(&host, file).is_empty());
    log.take();
    // `first` now takes an int: `second`'s call `first(p.b)` passes a
    // float, which has no implicit conversion to int (6.5).
    let at = MODULE.find("first(float x)").unwrap() + "first(".len();
    host.edit_file(file, at..at + "float".len(), "int");
    let codes: Vec<&str> = problems(&host, file).iter().map(|d| d.code).collect();
    assert!(
        !codes.is_empty(),
        "the call in `second` must no longer match"
    );
    let entries = executions(&log);
    assert!(count(&entries, "unit_types") >= 2, "{entries:#?}");
}

#[test]
fn a_broken_statement_leaves_the_other_declarations_alone() {
    let (mut host, log, file) = host_with(MODULE);
    assert!(problems(&host, file).is_empty());
    log.take();
    // Half-typed: `float y = x * ;` is a syntax error inside `first`.
    let at = MODULE.find("2.0;").unwrap();
    host.edit_file(file, at..at + "2.0".len(), "");
    let codes: Vec<&str> = problems(&host, file).iter().map(|d| d.code).collect();
    assert_eq!(codes, ["syntax-error"], "{:?}", problems(&host, file));
    let entries = executions(&log);
    assert_eq!(count(&entries, "unit_types"), 1, "{entries:#?}");
    // `second` still knows `first` and `pair`.
    let text = host.file_text(file).to_string();
    let call = text.rfind("first(p.b)").unwrap();
    assert_eq!(host.type_at(file, call).as_deref(), Some("float"));
}
