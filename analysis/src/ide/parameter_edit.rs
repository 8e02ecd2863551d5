//! The edit that gives a material's parameter a new default: what the
//! preview writes back into the source when a value is moved in its panel
//! (the panel's parameters are the material's own, so the text to change
//! is always a parameter's default, section 13.1).
//!
//! The new text keeps the style of the old where it can: a float keeps
//! the suffix its literals had (`0.5f` stays suffixed, section 5.7.4), a
//! colour is written `color(v)` when its channels are equal, and an enum
//! value keeps the qualification the old one had (`base::mono_average`
//! becomes `base::mono_maximum`).

use std::ops::Range;

use crate::hir::ItemKind;
use crate::hir::body::{Body, Expr, ExprId, Initializer, Literal};
use crate::input::SourceFile;
use crate::program::Program;
use crate::types::{ItemRef, Type};

/// A value the panel edits.
#[derive(Clone, Debug, PartialEq)]
pub enum EditedValue {
    Float(f64),
    Int(i64),
    Bool(bool),
    Color([f64; 3]),
    /// An enum value, by its name.
    Enum(String),
}

/// Replace `range` (bytes of the file) by `text`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SourceEdit {
    pub range: Range<usize>,
    pub text: String,
}

/// The edit that makes `value` the default of `parameter` of the material
/// `material` declared in `file`, or why there is none.
pub fn parameter_default_edit(
    program: &Program<'_>,
    file: SourceFile,
    material: &str,
    parameter: &str,
    value: &EditedValue,
) -> Result<SourceEdit, String> {
    let index = program
        .items(file)
        .iter()
        .enumerate()
        .position(|(index, item)| {
            item.name == material
                && matches!(item.kind, ItemKind::Function | ItemKind::Variant)
                && program.result_type(ItemRef { file, index }) == Some(Type::Material)
        })
        .ok_or_else(|| format!("the module declares no material `{material}`"))?;
    let item = ItemRef { file, index };
    let declared = program
        .item_body(item)
        .ok_or_else(|| format!("the declaration of `{material}` cannot be read"))?;
    let unit_start = program.unit_start(item).unwrap_or(0);
    let body = declared.body;
    let declaration = body
        .roots
        .parameters
        .iter()
        .find(|declared| declared.name == parameter)
        .ok_or_else(|| format!("`{material}` has no parameter `{parameter}`"))?;
    let in_file = |range: Range<usize>| range.start + unit_start..range.end + unit_start;
    match &declaration.default {
        Initializer::Value(default) => {
            let old = Old::of(
                body,
                *default,
                program.file_text(file),
                in_file(body.source_map.expr_range(*default)),
            );
            Ok(SourceEdit {
                range: old.range.clone(),
                text: value_text(value, &old)?,
            })
        }
        // `color tint(0.5)`: the constructor's arguments change.
        Initializer::Arguments(arguments) => {
            let (Some(first), Some(last)) = (arguments.first(), arguments.last()) else {
                return Err(format!(
                    "the default of `{parameter}` is an empty constructor call; write `= value` instead"
                ));
            };
            let range = in_file(
                body.source_map.expr_range(first.value).start
                    ..body.source_map.expr_range(last.value).end,
            );
            let old = Old {
                suffix: arguments
                    .iter()
                    .find_map(|argument| float_suffix(body, argument.value)),
                qualifier: None,
                range,
            };
            let text = value_text(value, &old)?;
            // The constructor takes the colour's channels, not a colour.
            let text = text
                .strip_prefix("color(")
                .and_then(|inside| inside.strip_suffix(')'))
                .map(str::to_string)
                .unwrap_or(text);
            Ok(SourceEdit {
                range: old.range,
                text,
            })
        }
        Initializer::None => {
            let end = in_file(declaration.name_range.clone()).end;
            let old = Old {
                suffix: None,
                qualifier: None,
                range: end..end,
            };
            Ok(SourceEdit {
                range: end..end,
                text: format!(" = {}", value_text(value, &old)?),
            })
        }
    }
}

/// What the text to replace looks like.
struct Old {
    /// The suffix of its float literals, if they have one.
    suffix: Option<char>,
    /// An enum value's qualification, `base::` of `base::mono_average`.
    qualifier: Option<String>,
    range: Range<usize>,
}

impl Old {
    fn of(body: &Body, default: ExprId, text: &str, range: Range<usize>) -> Old {
        let written = text.get(range.clone()).unwrap_or_default();
        let qualifier = match &body[default] {
            Expr::Name(_) => written.rfind("::").map(|at| written[..at + 2].to_string()),
            _ => None,
        };
        Old {
            suffix: float_suffix(body, default),
            qualifier,
            range,
        }
    }
}

/// The suffix (`f`, `F`, `d`, `D`) of the first suffixed float literal in
/// an expression, if there is one.
fn float_suffix(body: &Body, expression: ExprId) -> Option<char> {
    if let Expr::Literal(Literal::Float(written)) = &body[expression] {
        return written
            .chars()
            .last()
            .filter(|last| matches!(last, 'f' | 'F' | 'd' | 'D'));
    }
    body.children(expression)
        .into_iter()
        .find_map(|child| float_suffix(body, child))
}

fn value_text(value: &EditedValue, old: &Old) -> Result<String, String> {
    let float = |v: f64| -> Result<String, String> {
        if !v.is_finite() {
            return Err(format!("{v} is not a number MDL can write"));
        }
        let mut text = format!("{v:.4}");
        while text.ends_with('0') && !text.ends_with(".0") {
            text.pop();
        }
        if text == "-0.0" {
            text = "0.0".to_string();
        }
        if let Some(suffix) = old.suffix {
            text.push(suffix);
        }
        Ok(text)
    };
    Ok(match value {
        EditedValue::Float(v) => float(*v)?,
        EditedValue::Int(v) => v.to_string(),
        EditedValue::Bool(v) => v.to_string(),
        EditedValue::Color([r, g, b]) if r == g && g == b => format!("color({})", float(*r)?),
        EditedValue::Color([r, g, b]) => {
            format!("color({}, {}, {})", float(*r)?, float(*g)?, float(*b)?)
        }
        EditedValue::Enum(name) => format!("{}{name}", old.qualifier.as_deref().unwrap_or("")),
    })
}
