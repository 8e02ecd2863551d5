//! Parse, analyse and ask every IDE query at places the input picks, then
//! edit the text incrementally and ask again: no query panics, and every
//! range an answer gives for the module lies inside its text.

use mdl_analysis::{AnalysisHost, FileId};

use crate::input::{assert_range, fnv1a, offsets, text};
use crate::workspace::with_module;

/// The target `analysis`.
pub fn parse_analyse_and_query(data: &[u8]) {
    let source = text(data);
    with_module("analysis", source.clone(), |module| {
        let file = module.file;
        ask_everything(&module.workspace.host, file, data);
        // An edit the input picks: a stretch replaced by another piece
        // of the text, reparsed from the old tree as the server does.
        let places = offsets(data, &source, 3);
        let start = places[places.len() / 2];
        let end = places[places.len() - 1].max(start);
        let cut = fnv1a(data, 99) as usize % 16;
        let piece_end = source.floor_char_boundary((start + cut).min(source.len()));
        let replacement = source[start..piece_end].to_string();
        let end = source.floor_char_boundary(end.min(start + 64).max(start));
        module
            .workspace
            .host
            .edit_file(file, start..end, &replacement);
        ask_everything(&module.workspace.host, file, data);
    });
}

fn ask_everything(host: &AnalysisHost, file: FileId, data: &[u8]) {
    let text = host.file_text(file).to_string();
    let whole = 0..text.len();
    for diagnostic in host.diagnostics(file) {
        assert_range(&text, &diagnostic.range, diagnostic.code);
        for related in &diagnostic.related {
            if related.file == file {
                assert_range(&text, &related.range, "a related place");
            }
        }
        for fix in host.fixes(file, diagnostic.code, diagnostic.range.clone()) {
            for (range, _) in &fix.edits {
                assert_range(&text, range, &fix.title);
            }
        }
        if let Some(fix) = host.fix_all(file, diagnostic.code) {
            for (range, _) in &fix.edits {
                assert_range(&text, range, &fix.title);
            }
        }
    }
    let outline = host.outline(file);
    for entry in &outline {
        assert_range(&text, &entry.range, "an outline entry");
        assert_range(&text, &entry.name_range, "an outline entry's name");
        if entry.material {
            let _ = host.enable_if_conditions(file, &entry.name, &Default::default());
        }
        let _ = host.function_declarations(file, entry.name_range.clone());
    }
    for token in host.semantic_tokens(file) {
        assert_range(&text, &token.range, "a semantic token");
    }
    for fold in host.folds(file) {
        assert_range(&text, &fold.range, "a fold");
    }
    if let Ok(edits) = host.format_edits(file, None) {
        for (range, _) in &edits {
            assert_range(&text, range, "a formatting edit");
        }
    }
    for (range, _) in host.color_literals(file) {
        assert_range(&text, &range, "a colour literal");
    }
    for hint in host.inlay_hints(file, whole.clone()) {
        assert!(hint.offset <= text.len(), "an inlay hint past the text");
    }
    for (offset, _) in host.parameter_hints(file, whole.clone()) {
        assert!(offset <= text.len(), "a parameter hint past the text");
    }
    for (range, _) in host.import_targets(file) {
        assert_range(&text, &range, "an import target");
    }
    for (range, line) in host.unused_import_removals(file) {
        assert_range(&text, &range, "an unused import");
        assert_range(&text, &line, "an unused import's line");
    }
    for (range, _, _) in host.resource_targets(file) {
        assert_range(&text, &range, "a resource target");
    }
    let _ = host.module_summary(file);
    let _ = host.syntax_tree_text(file);
    let _ = host.bodies(file);
    let places = offsets(data, &text, 6);
    for pair in places.windows(2) {
        let range = pair[0]..pair[1];
        let _ = host.spec_section(file, range.clone());
        let _ = host.struct_fields(file, range.clone());
        if let Ok(edits) = host.format_edits(file, Some(range)) {
            for (range, _) in &edits {
                assert_range(&text, range, "a range formatting edit");
            }
        }
    }
    for offset in places {
        ask_at(host, file, &text, offset);
    }
}

fn ask_at(host: &AnalysisHost, file: FileId, text: &str, offset: usize) {
    let _ = host.symbol_at(file, offset);
    let _ = host.type_at(file, offset);
    let _ = host.hover_notes(file, offset);
    let _ = host.field_hover(file, offset);
    let _ = host.scope_at(file, offset);
    let _ = host.signature_help(file, offset);
    for (found, range) in host.references(file, offset) {
        if found == file {
            assert_range(text, &range, "a reference");
        }
    }
    if let Ok(edits) = host.rename(file, offset, "renamed") {
        for (found, range) in edits {
            if found == file {
                assert_range(text, &range, "a rename edit");
            }
        }
    }
    if let Some(range) = host.rename_range(file, offset) {
        assert_range(text, &range, "the renamed name");
    }
    for range in host.selection_ranges(file, offset) {
        assert_range(text, &range, "a selection range");
    }
    if let Some((word, range)) = host.word_at(file, offset) {
        assert_range(text, &range, "the word at the cursor");
        for entry in host.outline(file).iter().filter(|entry| entry.material) {
            let value = mdl_analysis::ide::parameter_edit::EditedValue::Float(0.5);
            if let Ok(edit) = host.parameter_default_edit(file, &entry.name, &word, &value) {
                assert_range(text, &edit.range, "a parameter edit");
            }
        }
        let _ = host.workspace_symbols(&word);
    }
    if let Some((found, range)) = host.type_definition(file, offset)
        && found == file
    {
        assert_range(text, &range, "a type definition");
    }
    for (range, _) in host.positional_arguments(file, offset) {
        assert_range(text, &range, "a positional argument");
    }
    for completion in host.completions(file, offset).iter().take(3) {
        if let Some(declaration) = &completion.declaration {
            let _ = host.resolve_completion(declaration);
        }
    }
}
