//! A `?:` whose condition is known only when the shader runs (6.4, 13.9).
//! Between numbers it is a WGSL `select`. Between distribution functions
//! it selects at run time, as the SDK's `ternary_bsdf` does: both
//! subtrees are compiled, under a `normalized_mix` whose two weights are
//! 1 and 0 as the condition holds or not, so switching a `uniform bool`
//! parameter in the window rewrites the buffer, never the shader. Between
//! structs (materials among them) and arrays it selects field by field
//! and element by element. What cannot select at run time (enum values,
//! strings, resources, textures and volume scattering that differ) is
//! compiled at the condition's value at the parameters' defaults, with a
//! warning.

use mdl_analysis::hir::body::ExprId;
use serde_json::json;

use super::code::{Code, NumType, Typed};
use super::evaluate::{Evaluated, Evaluator, Frame};
use super::model::input;
use super::value::{Dynamic, Numbers, Value};

/// `condition ? then : otherwise` for a condition known only when the
/// shader runs; `ty` is the expression's type where it is a number.
pub fn select(
    evaluator: &mut Evaluator<'_>,
    frame: &Frame<'_>,
    id: ExprId,
    condition: Dynamic,
    then: Value,
    otherwise: Value,
    ty: Option<NumType>,
) -> Evaluated {
    let condition = condition.converted(NumType::BOOL);
    select_value(evaluator, frame, id, &condition, then, otherwise, ty)
}

fn select_value(
    evaluator: &mut Evaluator<'_>,
    frame: &Frame<'_>,
    id: ExprId,
    condition: &Dynamic,
    then: Value,
    otherwise: Value,
    ty: Option<NumType>,
) -> Evaluated {
    if then == otherwise {
        return Ok(then);
    }
    let numeric = |value: &Value| matches!(value, Value::Number(_) | Value::Dynamic(_));
    if numeric(&then) && numeric(&otherwise) {
        let ty = ty
            .or_else(|| then.num_type())
            .ok_or_else(|| evaluator.fail_at(frame, id, "the selection's type is not known"))?;
        return select_numbers(evaluator, frame, id, condition, then, otherwise, ty);
    }
    match (then, otherwise) {
        (Value::Distribution(then), Value::Distribution(otherwise))
            if mixable(&then) && mixable(&otherwise) =>
        {
            let weight = |evaluator: &mut Evaluator<'_>, holds: bool| {
                input(evaluator, frame, id, &indicator(condition, holds))
            };
            let then_weight = weight(evaluator, true)?;
            let otherwise_weight = weight(evaluator, false)?;
            Ok(Value::Distribution(json!({
                "kind": "normalized_mix",
                "components": [
                    {"weight": then_weight, "component": then},
                    {"weight": otherwise_weight, "component": otherwise},
                ],
            })))
        }
        (
            Value::Struct {
                ty,
                fields: then_fields,
            },
            Value::Struct {
                ty: otherwise_ty,
                fields: otherwise_fields,
            },
        ) if ty == otherwise_ty
            && then_fields.len() == otherwise_fields.len()
            && then_fields
                .iter()
                .zip(&otherwise_fields)
                .all(|((a, _), (b, _))| a == b) =>
        {
            let mut fields = Vec::with_capacity(then_fields.len());
            for ((name, then), (_, otherwise)) in then_fields.into_iter().zip(otherwise_fields) {
                let value = select_value(evaluator, frame, id, condition, then, otherwise, None)?;
                fields.push((name, value));
            }
            Ok(Value::Struct { ty, fields })
        }
        (Value::Array(then), Value::Array(otherwise)) if then.len() == otherwise.len() => {
            let mut elements = Vec::with_capacity(then.len());
            for (then, otherwise) in then.into_iter().zip(otherwise) {
                elements.push(select_value(
                    evaluator, frame, id, condition, then, otherwise, None,
                )?);
            }
            Ok(Value::Array(elements))
        }
        (then, otherwise) => at_defaults(evaluator, frame, id, condition, then, otherwise),
    }
}

fn select_numbers(
    evaluator: &mut Evaluator<'_>,
    frame: &Frame<'_>,
    id: ExprId,
    condition: &Dynamic,
    then: Value,
    otherwise: Value,
    ty: NumType,
) -> Evaluated {
    let condition = Value::Dynamic(Box::new(condition.clone()));
    evaluator.combine(
        frame,
        frame.range(id),
        ty,
        vec![condition, then, otherwise],
        |mut arguments| {
            let otherwise = arguments.pop().expect("three operands");
            let then = arguments.pop().expect("three operands");
            let condition = arguments.pop().expect("three operands");
            Code::Select {
                condition: Box::new(condition),
                then: Box::new(then.converted(ty)),
                otherwise: Box::new(otherwise.converted(ty)),
            }
        },
        |values| {
            let chosen = if values[0].values[0] != 0.0 {
                &values[1]
            } else {
                &values[2]
            };
            Some(chosen.convert(ty)?.values)
        },
    )
}

/// Whether the model's mixers take the node: BSDFs and EDFs do; the
/// volume's scattering (`anisotropic`) is read as its fields alone.
fn mixable(node: &serde_json::Value) -> bool {
    node["kind"] != "anisotropic"
}

/// 1.0 where the condition is `holds`, 0.0 elsewhere.
fn indicator(condition: &Dynamic, holds: bool) -> Value {
    let (when_true, when_false) = if holds { (1.0, 0.0) } else { (0.0, 1.0) };
    Value::Dynamic(Box::new(Dynamic {
        code: Code::Select {
            condition: Box::new(Typed {
                code: condition.code.clone(),
                ty: condition.ty,
            }),
            then: Box::new(Typed::constant(Numbers::float(when_true))),
            otherwise: Box::new(Typed::constant(Numbers::float(when_false))),
        },
        ty: NumType::FLOAT,
        at_defaults: condition
            .at_defaults
            .as_ref()
            .and_then(Numbers::as_bool)
            .map(|decided| Numbers::float(if decided { when_true } else { when_false })),
    }))
}

/// The operand the condition selects at the parameters' defaults, with a
/// warning: for values the shader cannot select between.
fn at_defaults(
    evaluator: &mut Evaluator<'_>,
    frame: &Frame<'_>,
    id: ExprId,
    condition: &Dynamic,
    then: Value,
    otherwise: Value,
) -> Evaluated {
    let what = if then.describe() == otherwise.describe() {
        format!("between {}", plural(then.describe()))
    } else {
        format!("between {} and {}", then.describe(), otherwise.describe())
    };
    match condition.at_defaults.as_ref().and_then(Numbers::as_bool) {
        Some(decided) => {
            evaluator.warn(evaluator.fail_at(
                frame,
                id,
                format!(
                    "a `?:` {what} is compiled at its condition's value at the parameters' defaults, so editing them does not switch it"
                ),
            ));
            Ok(if decided { then } else { otherwise })
        }
        None => Err(evaluator.fail_at(
            frame,
            id,
            format!("a `?:` {what} whose condition varies over the surface is not compiled"),
        )),
    }
}

/// "an enum value" as "enum values", for messages.
fn plural(description: &str) -> String {
    let noun = description
        .strip_prefix("an ")
        .or_else(|| description.strip_prefix("a "))
        .unwrap_or(description);
    format!("{noun}s")
}
