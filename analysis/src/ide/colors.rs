//! Colour literals for the editor's swatches: `color(r, g, b)` and
//! `color(v)` whose arguments are number literals (section 6.11).

use crate::syntax::{NodeExt, field, kind};
use std::ops::Range;

use crate::db::Db;
use crate::hir::const_eval::{ConstValue, literal};
use crate::input::SourceFile;
use crate::syntax::parse_file;

/// Each colour literal's call range and its red, green and blue.
pub fn color_literals(db: &dyn Db, file: SourceFile) -> Vec<(Range<usize>, [f32; 3])> {
    let text = file.text(db);
    let mut found = Vec::new();
    crate::syntax::preorder(&parse_file(db, file).tree, |node| {
        if node.node_kind() == kind::CALL_EXPRESSION
            && let Some(function) = node.field(field::FUNCTION)
            && &text[function.byte_range()] == "color"
            && let Some(arguments) = node.field(field::ARGUMENTS)
        {
            let mut cursor = arguments.walk();
            let values: Option<Vec<f32>> = arguments
                .named_children(&mut cursor)
                .map(|argument| match literal(argument, text)? {
                    ConstValue::Int(v) => Some(v as f32),
                    ConstValue::Float(v) => Some(v),
                    ConstValue::Double(v) => Some(v as f32),
                    _ => None,
                })
                .collect();
            match values.as_deref() {
                Some([v]) => found.push((node.byte_range(), [*v; 3])),
                Some([r, g, b]) => found.push((node.byte_range(), [*r, *g, *b])),
                _ => {}
            }
        }
        true
    });
    found
}
