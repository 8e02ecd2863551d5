//! Answers that lead somewhere: hover, definitions and declarations,
//! references and highlights, renaming, type definitions, document
//! links and workspace symbols.

use std::collections::HashMap;

use mdl_analysis::FileId;
use tower_lsp_server::ls_types::*;

use super::State;
use super::editing::describe_kind;
use super::presentation::symbol_kind;
use crate::lsp::positions;

impl State {
    pub fn hover(&self, uri: &Uri, position: Position) -> Option<Hover> {
        let file = self.file_of(uri)?;
        let offset = self.offset_of(file, position);
        let text = self.lines(file);
        if let Some(symbol) = self.host.symbol_at(file, offset) {
            let shown = match (&symbol.declaration_text, &symbol.detail) {
                (Some(declaration), _) => declaration.clone(),
                (None, Some(detail)) => format!("{}: {detail}", symbol.name),
                (None, None) => symbol.name.clone(),
            };
            let mut lines = vec![format!("```mdl\n{shown}\n```")];
            if let Some(value) = &symbol.value {
                lines.push(format!("value: `{value}`"));
            }
            lines.extend(self.host.hover_notes(file, offset));
            let section = symbol
                .declaration
                .as_ref()
                .and_then(|(declared_in, range)| {
                    self.host.spec_section(*declared_in, range.clone())
                });
            lines.push(match section {
                Some(section) => format!(
                    "{} (MDL 1.4 section {section})",
                    describe_kind(&symbol.kind)
                ),
                None => describe_kind(&symbol.kind).to_string(),
            });
            return Some(Hover {
                contents: HoverContents::Markup(MarkupContent {
                    kind: MarkupKind::Markdown,
                    value: lines.join("\n\n"),
                }),
                range: Some(positions::range(text, &symbol.range, self.encoding())),
            });
        }
        if let Some(hover) = self.field_hover(file, offset) {
            return Some(hover);
        }
        if let Some((word, range)) = self.host.word_at(file, offset)
            && let Some(section) = mdl_analysis::ide::spec_sections::builtin_type_section(&word)
        {
            return Some(Hover {
                contents: HoverContents::Markup(MarkupContent {
                    kind: MarkupKind::Markdown,
                    value: format!(
                        "```mdl\n{word}\n```\n\nbuilt-in type (MDL 1.4 section {section})"
                    ),
                }),
                range: Some(positions::range(text, &range, self.encoding())),
            });
        }
        let ty = self.host.type_at(file, offset)?;
        Some(Hover {
            contents: HoverContents::Markup(MarkupContent {
                kind: MarkupKind::Markdown,
                value: format!("```mdl\n{ty}\n```"),
            }),
            range: None,
        })
    }

    /// A struct field where it is declared or selected (`value.field`),
    /// or a vector component.
    pub(super) fn field_hover(&self, file: FileId, offset: usize) -> Option<Hover> {
        let field = self.host.field_hover(file, offset)?;
        let text = self.lines(file);
        Some(Hover {
            contents: HoverContents::Markup(MarkupContent {
                kind: MarkupKind::Markdown,
                value: format!("```mdl\n{}\n```\n\n{}", field.shown, field.note),
            }),
            range: Some(positions::range(text, &field.range, self.encoding())),
        })
    }

    /// Where the name under the cursor is defined: for a function declared
    /// by a prototype first (section 12), the declaration with the body.
    pub fn definition(&self, uri: &Uri, position: Position) -> Option<Location> {
        let (declared_in, range) = self.declared_at(uri, position)?;
        let range = match self.host.function_declarations(declared_in, range.clone()) {
            Some((_, Some(with_body))) => with_body,
            _ => range,
        };
        self.location(declared_in, &range)
    }

    /// Where the name under the cursor is first declared: for a function,
    /// its first declaration (a prototype, if it has one).
    pub fn declaration(&self, uri: &Uri, position: Position) -> Option<Location> {
        let (declared_in, range) = self.declared_at(uri, position)?;
        let range = match self.host.function_declarations(declared_in, range.clone()) {
            Some((first, _)) => first,
            None => range,
        };
        self.location(declared_in, &range)
    }

    pub(super) fn declared_at(
        &self,
        uri: &Uri,
        position: Position,
    ) -> Option<(FileId, std::ops::Range<usize>)> {
        let file = self.file_of(uri)?;
        let offset = self.offset_of(file, position);
        self.host.symbol_at(file, offset)?.declaration
    }

    pub fn references(
        &self,
        uri: &Uri,
        position: Position,
        include_declaration: bool,
    ) -> Vec<Location> {
        let Some(file) = self.file_of(uri) else {
            return Vec::new();
        };
        let offset = self.offset_of(file, position);
        let declaration = self
            .host
            .symbol_at(file, offset)
            .and_then(|symbol| symbol.declaration);
        self.host
            .references(file, offset)
            .into_iter()
            .filter(|(in_file, range)| {
                include_declaration
                    || declaration
                        .as_ref()
                        .is_none_or(|(declared, at)| declared != in_file || at != range)
            })
            .filter_map(|(in_file, range)| self.location(in_file, &range))
            .collect()
    }

    pub fn highlights(&self, uri: &Uri, position: Position) -> Vec<DocumentHighlight> {
        let Some(file) = self.file_of(uri) else {
            return Vec::new();
        };
        let offset = self.offset_of(file, position);
        let text = self.lines(file);
        self.host
            .references(file, offset)
            .into_iter()
            .filter(|(in_file, _)| *in_file == file)
            .map(|(_, range)| DocumentHighlight {
                range: positions::range(text, &range, self.encoding()),
                kind: None,
            })
            .collect()
    }

    pub fn prepare_rename(&self, uri: &Uri, position: Position) -> Option<Range> {
        let file = self.file_of(uri)?;
        let offset = self.offset_of(file, position);
        let range = self.host.rename_range(file, offset)?;
        Some(positions::range(self.lines(file), &range, self.encoding()))
    }

    pub fn rename(
        &self,
        uri: &Uri,
        position: Position,
        new_name: &str,
    ) -> Result<WorkspaceEdit, String> {
        let file = self.file_of(uri).ok_or("the document is not known")?;
        let offset = self.offset_of(file, position);
        let edits = self.host.rename(file, offset, new_name)?;
        let mut changes: HashMap<Uri, Vec<TextEdit>> = HashMap::new();
        for (in_file, range) in edits {
            if let Some(what) = self.read_only.get(&in_file) {
                return Err(format!(
                    "the name is declared in {what}, which cannot be edited"
                ));
            }
            let location = self
                .location(in_file, &range)
                .ok_or("a declaration to rename lies in a file without a path")?;
            changes
                .entry(location.uri)
                .or_default()
                .push(TextEdit::new(location.range, new_name.to_string()));
        }
        Ok(WorkspaceEdit {
            changes: Some(changes),
            ..Default::default()
        })
    }

    pub fn type_definition(&self, uri: &Uri, position: Position) -> Option<Location> {
        let file = self.file_of(uri)?;
        let offset = self.offset_of(file, position);
        let (declared_in, range) = self.host.type_definition(file, offset)?;
        self.location(declared_in, &range)
    }

    #[allow(deprecated)]
    pub fn workspace_symbols(&self, query: &str) -> Vec<SymbolInformation> {
        self.host
            .workspace_symbols(query)
            .into_iter()
            .filter_map(|symbol| {
                Some(SymbolInformation {
                    kind: symbol_kind(symbol.kind),
                    tags: None,
                    deprecated: None,
                    location: self.location(symbol.file, &symbol.name_range)?,
                    name: symbol.name,
                    container_name: None,
                })
            })
            .collect()
    }

    /// Import paths open the imported module; resource paths (textures,
    /// light profiles, measurements) open the file.
    pub fn links(&self, uri: &Uri) -> Vec<DocumentLink> {
        let Some(file) = self.file_of(uri) else {
            return Vec::new();
        };
        let text = self.lines(file);
        let encoding = self.encoding();
        let mut links = Vec::new();
        for (range, target) in self.host.import_targets(file) {
            if let Some(path) = self.paths.get(&target)
                && let Some(target) = Uri::from_file_path(path)
            {
                links.push(DocumentLink {
                    range: positions::range(text, &range, encoding),
                    target: Some(target),
                    tooltip: self.link_tooltips.then(|| path.display().to_string()),
                    data: None,
                });
            }
        }
        for (range, root, canonical) in self.host.resource_targets(file) {
            let Some(root) = root.checked_sub(1).and_then(|index| self.roots.get(index)) else {
                continue;
            };
            let path = root.join(canonical.trim_start_matches('/'));
            if let Some(target) = Uri::from_file_path(&path) {
                links.push(DocumentLink {
                    range: positions::range(text, &range, encoding),
                    target: Some(target),
                    tooltip: self.link_tooltips.then(|| path.display().to_string()),
                    data: None,
                });
            }
        }
        links
    }
}
