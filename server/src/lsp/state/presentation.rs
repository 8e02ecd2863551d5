//! Answers that show the document: folding and selection ranges,
//! semantic tokens, code lenses, inlay hints, colours, document symbols
//! and the syntax tree, with the protocol's legends and kinds for them.

use std::collections::HashMap;

use mdl_analysis::FileId;
use tower_lsp_server::ls_types::*;

use super::State;
use crate::lsp::positions;

impl State {
    /// Blocks, lists and annotation blocks that span lines, and runs of
    /// comment lines.
    pub fn folding_ranges(&self, uri: &Uri) -> Option<Vec<FoldingRange>> {
        let file = self.file_of(uri)?;
        let text = self.lines(file);
        let encoding = self.encoding();
        let mut ranges = Vec::new();
        for fold in self.host.folds(file) {
            let start = positions::position(text, fold.range.start, encoding);
            let end = positions::position(text, fold.range.end, encoding);
            if end.line > start.line {
                ranges.push(FoldingRange {
                    start_line: start.line,
                    end_line: end.line,
                    kind: fold.comment.then_some(FoldingRangeKind::Comment),
                    ..Default::default()
                });
            }
        }
        Some(ranges)
    }

    /// The semantic tokens of the document (or of a range of it), encoded
    /// relative to each other as LSP wants them.
    pub fn semantic_tokens(&self, uri: &Uri, range: Option<Range>) -> Option<SemanticTokens> {
        let file = self.file_of(uri)?;
        let text = self.lines(file);
        let encoding = self.encoding();
        let (from, to) = match range {
            Some(range) => (
                positions::offset(text, range.start, encoding),
                positions::offset(text, range.end, encoding),
            ),
            None => (0, text.len()),
        };
        let mut data = Vec::new();
        let (mut previous_line, mut previous_start) = (0, 0);
        for token in self.host.semantic_tokens(file) {
            if token.range.start < from || token.range.end > to {
                continue;
            }
            let start = positions::position(text, token.range.start, encoding);
            let end = positions::position(text, token.range.end, encoding);
            if end.line != start.line {
                continue;
            }
            let delta_line = start.line - previous_line;
            let delta_start = if delta_line == 0 {
                start.character - previous_start
            } else {
                start.character
            };
            data.push(SemanticToken {
                delta_line,
                delta_start,
                length: end.character - start.character,
                token_type: mdl_analysis::ide::semantic::TokenKind::ALL
                    .iter()
                    .position(|kind| *kind == token.kind)
                    .unwrap_or(0) as u32,
                token_modifiers_bitset: token.modifiers,
            });
            previous_line = start.line;
            previous_start = start.character;
        }
        Some(SemanticTokens {
            result_id: None,
            data,
        })
    }

    /// For each position, the syntax nodes around it, innermost first.
    pub fn selection_ranges(
        &self,
        uri: &Uri,
        positions: &[Position],
    ) -> Option<Vec<SelectionRange>> {
        let file = self.file_of(uri)?;
        let text = self.lines(file);
        let encoding = self.encoding();
        Some(
            positions
                .iter()
                .map(|position| {
                    let offset = positions::offset(text, *position, encoding);
                    let ranges = self.host.selection_ranges(file, offset);
                    let mut selection: Option<SelectionRange> = None;
                    for range in ranges.into_iter().rev() {
                        selection = Some(SelectionRange {
                            range: positions::range(text, &range, encoding),
                            parent: selection.map(Box::new),
                        });
                    }
                    selection.unwrap_or(SelectionRange {
                        range: Range::new(*position, *position),
                        parent: None,
                    })
                })
                .collect(),
        )
    }

    /// A "Preview material" lens on every material definition.
    pub fn code_lenses(&self, uri: &Uri) -> Vec<CodeLens> {
        let Some(file) = self.file_of(uri) else {
            return Vec::new();
        };
        let text = self.lines(file);
        let encoding = self.encoding();
        self.host
            .outline(file)
            .into_iter()
            .filter(|entry| entry.material)
            .map(|entry| CodeLens {
                range: positions::range(text, &entry.name_range, encoding),
                command: Some(Command {
                    title: "Preview material".to_string(),
                    command: crate::lsp::PREVIEW_COMMAND.to_string(),
                    arguments: Some(vec![
                        serde_json::Value::String(uri.to_string()),
                        serde_json::Value::String(entry.name.clone()),
                    ]),
                }),
                data: None,
            })
            .collect()
    }

    /// The parameter names of positional arguments, the sizes calls bind
    /// to size-deferred arrays, and the types of `auto` variables.
    pub fn inlay_hints(&self, uri: &Uri, range: Range) -> Option<Vec<InlayHint>> {
        use mdl_analysis::ide::inlay_hints::InlayHintKind as Kind;
        let file = self.file_of(uri)?;
        let text = self.lines(file);
        let encoding = self.encoding();
        let bytes = positions::offset(text, range.start, encoding)
            ..positions::offset(text, range.end, encoding);
        Some(
            self.host
                .inlay_hints(file, bytes)
                .into_iter()
                .map(|hint| {
                    let before = hint.before;
                    InlayHint {
                        position: positions::position(text, hint.offset, encoding),
                        label: InlayHintLabel::String(hint.label),
                        kind: Some(match hint.kind {
                            Kind::Parameter => InlayHintKind::PARAMETER,
                            Kind::Type => InlayHintKind::TYPE,
                        }),
                        text_edits: None,
                        tooltip: None,
                        padding_left: (!before && hint.kind == Kind::Parameter).then_some(true),
                        padding_right: before.then_some(true),
                        data: None,
                    }
                })
                .collect(),
        )
    }

    /// `color(r, g, b)` and `color(v)` with number literals: a swatch and a
    /// picker in the editor.
    pub fn colors(&self, uri: &Uri) -> Vec<ColorInformation> {
        let Some(file) = self.file_of(uri) else {
            return Vec::new();
        };
        let text = self.lines(file);
        let encoding = self.encoding();
        self.host
            .color_literals(file)
            .into_iter()
            .map(|(range, [red, green, blue])| ColorInformation {
                range: positions::range(text, &range, encoding),
                color: Color {
                    red: red.clamp(0.0, 1.0),
                    green: green.clamp(0.0, 1.0),
                    blue: blue.clamp(0.0, 1.0),
                    alpha: 1.0,
                },
            })
            .collect()
    }

    #[allow(deprecated)]
    pub fn document_symbols(&self, uri: &Uri) -> Option<Vec<DocumentSymbol>> {
        let file = self.file_of(uri)?;
        let text = self.lines(file);
        let encoding = self.encoding();
        let outline = self.host.outline(file);
        let mut symbols: Vec<DocumentSymbol> = Vec::new();
        // Index of each item's symbol among the top-level ones.
        let mut top_level: HashMap<usize, usize> = HashMap::new();
        for (index, item) in outline.iter().enumerate() {
            let (range, name_range) = (&item.range, &item.name_range);
            let is_material = item.material;
            let fields = (item.kind == mdl_analysis::ide::ItemKind::Struct)
                .then(|| self.struct_fields(file, range))
                .filter(|fields| !fields.is_empty());
            let symbol = DocumentSymbol {
                name: item.name.clone(),
                detail: Some(if is_material {
                    "material".to_string()
                } else {
                    item.kind.describe().to_string()
                }),
                kind: if is_material {
                    SymbolKind::OBJECT
                } else {
                    symbol_kind(item.kind)
                },
                tags: None,
                deprecated: None,
                range: positions::range(text, range, encoding),
                selection_range: positions::range(text, name_range, encoding),
                children: fields,
            };
            match item.parent.and_then(|parent| top_level.get(&parent)) {
                Some(&parent) => symbols[parent]
                    .children
                    .get_or_insert_with(Vec::new)
                    .push(symbol),
                None => {
                    top_level.insert(index, symbols.len());
                    symbols.push(symbol);
                }
            }
        }
        Some(symbols)
    }
    /// The fields of the struct declared at `range`, as symbols with their
    /// types.
    #[allow(deprecated)]
    pub(super) fn struct_fields(
        &self,
        file: FileId,
        range: &std::ops::Range<usize>,
    ) -> Vec<DocumentSymbol> {
        let text = self.lines(file);
        let encoding = self.encoding();
        self.host
            .struct_fields(file, range.clone())
            .into_iter()
            .map(|field| DocumentSymbol {
                name: field.name,
                detail: Some(field.ty),
                kind: SymbolKind::FIELD,
                tags: None,
                deprecated: None,
                range: positions::range(text, &field.range, encoding),
                selection_range: positions::range(text, &field.name_range, encoding),
                children: None,
            })
            .collect()
    }
    /// `mdl/syntaxTree`: the document's syntax tree as text.
    pub fn syntax_tree_text(&self, uri: &Uri) -> Option<String> {
        self.file_of(uri)
            .map(|file| self.host.syntax_tree_text(file))
    }
}

/// The token types and modifiers the server's semantic tokens use.
pub fn semantic_legend() -> SemanticTokensLegend {
    use mdl_analysis::ide::semantic::{MODIFIER_NAMES, TokenKind};
    SemanticTokensLegend {
        token_types: TokenKind::ALL
            .iter()
            .map(|kind| SemanticTokenType::new(kind.name()))
            .collect(),
        token_modifiers: MODIFIER_NAMES
            .iter()
            .map(|name| SemanticTokenModifier::new(name))
            .collect(),
    }
}

/// A colour written back as `color(r, g, b)`.
pub fn color_presentations(color: Color, range: Range) -> Vec<ColorPresentation> {
    let number = |v: f32| {
        let text = format!("{:.3}", v);
        let text = text.trim_end_matches('0');
        if text.ends_with('.') {
            format!("{text}0")
        } else {
            text.to_string()
        }
    };
    let label = if color.red == color.green && color.green == color.blue {
        format!("color({})", number(color.red))
    } else {
        format!(
            "color({}, {}, {})",
            number(color.red),
            number(color.green),
            number(color.blue)
        )
    };
    vec![ColorPresentation {
        label: label.clone(),
        text_edit: Some(TextEdit::new(range, label)),
        additional_text_edits: None,
    }]
}

pub(super) fn symbol_kind(kind: mdl_analysis::ide::ItemKind) -> SymbolKind {
    use mdl_analysis::ide::ItemKind;
    match kind {
        ItemKind::Function | ItemKind::Variant => SymbolKind::FUNCTION,
        ItemKind::Struct => SymbolKind::STRUCT,
        ItemKind::Enum => SymbolKind::ENUM,
        ItemKind::EnumValue => SymbolKind::ENUM_MEMBER,
        ItemKind::Typedef => SymbolKind::TYPE_PARAMETER,
        ItemKind::Constant => SymbolKind::CONSTANT,
        ItemKind::Annotation => SymbolKind::INTERFACE,
        ItemKind::StructCategory => SymbolKind::CLASS,
    }
}
