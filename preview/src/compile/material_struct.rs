//! The material structs of section 13.1 (`material`, `material_surface`,
//! `material_emission`, `material_volume`, `material_geometry`): their
//! constructors with the specification's field defaults.

use std::ops::Range;

use mdl_analysis::types::Type;
use serde_json::json;

use super::code::{Code, NumType, StateField};
use super::evaluate::{Evaluated, Evaluator, Frame};
use super::value::{Dynamic, Numbers, StructType, Value};

/// The fields of a material struct with their defaults (13.1), in order.
fn fields(ty: &Type) -> (&'static str, Vec<(String, Value)>) {
    let black = || Value::Distribution(json!({"kind": "black"}));
    let zero_color = || Value::Number(Numbers::color([0.0; 3]));
    let (name, fields): (&'static str, Vec<(&str, Value)>) = match ty {
        Type::MaterialEmission => (
            "material_emission",
            vec![
                ("emission", black()),
                ("intensity", zero_color()),
                ("mode", Value::Enum { ty: None, value: 0 }),
            ],
        ),
        Type::MaterialSurface => (
            "material_surface",
            vec![
                ("scattering", black()),
                ("emission", default_value(&Type::MaterialEmission)),
            ],
        ),
        Type::MaterialVolume => (
            "material_volume",
            vec![
                ("scattering", black()),
                ("absorption_coefficient", zero_color()),
                ("scattering_coefficient", zero_color()),
            ],
        ),
        Type::MaterialGeometry => (
            "material_geometry",
            vec![
                (
                    "displacement",
                    Value::Number(Numbers {
                        ty: NumType::FLOAT3,
                        values: vec![0.0; 3],
                    }),
                ),
                ("cutout_opacity", Value::Number(Numbers::float(1.0))),
                (
                    "normal",
                    Value::Dynamic(Box::new(Dynamic {
                        code: Code::State(StateField::Normal),
                        ty: NumType::FLOAT3,
                        at_defaults: None,
                    })),
                ),
            ],
        ),
        _ => (
            "material",
            vec![
                ("thin_walled", Value::Number(Numbers::bool(false))),
                ("surface", default_value(&Type::MaterialSurface)),
                ("backface", default_value(&Type::MaterialSurface)),
                ("ior", Value::Number(Numbers::color([1.0; 3]))),
                ("volume", default_value(&Type::MaterialVolume)),
                ("geometry", default_value(&Type::MaterialGeometry)),
                ("hair", black()),
            ],
        ),
    };
    let fields = fields
        .into_iter()
        .map(|(field, value)| (field.to_string(), value))
        .collect();
    (name, fields)
}

/// A material struct with every field at its default.
fn default_value(ty: &Type) -> Value {
    let (name, fields) = fields(ty);
    Value::Struct {
        ty: StructType::Builtin(name),
        fields,
    }
}

/// `material(...)` and the other material structs' constructors: named
/// or positional arguments over the defaults.
pub fn construct<'a>(
    evaluator: &mut Evaluator<'a>,
    frame: &mut Frame<'a>,
    range: Range<usize>,
    ty: &Type,
    arguments: super::evaluate::Arguments,
) -> Evaluated {
    let (name, mut values) = fields(ty);
    for (position, (field, value)) in arguments.into_iter().enumerate() {
        let index = match &field {
            Some(field) => values.iter().position(|(known, _)| known == field),
            None => (position < values.len()).then_some(position),
        };
        let Some(index) = index else {
            return Err(evaluator.fail(frame, range, format!("`{name}` has no such field")));
        };
        // A field left out because it could not be compiled keeps its
        // default.
        let Some(value) = value else {
            continue;
        };
        // Colours and floats convert to the field's colour (13.1).
        let value = match (&values[index].1, value) {
            (Value::Number(default), Value::Number(given)) if default.ty == NumType::COLOR => {
                Value::Number(given.convert(NumType::COLOR).unwrap_or(given))
            }
            (_, value) => value,
        };
        values[index].1 = value;
    }
    Ok(Value::Struct {
        ty: StructType::Builtin(name),
        fields: values,
    })
}
