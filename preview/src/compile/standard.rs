//! Calls of the standard modules (sections 19 to 21): `math::` folds or
//! maps to WGSL built-ins, `state::` reads the shading state (`transform_*`
//! are the identity, since the preview's objects are in world space;
//! `animation_time` is 0, `meters_per_scene_unit` 1), `tex::` looks up
//! textures (`texture.rs`), and `df::` builds the material model's
//! distribution functions.

use mdl_analysis::hir::body::ExprId;
use mdl_analysis::program::StandardModule;
use mdl_analysis::types::{ItemRef, Type};

use super::code::{Code, NumType, StateField, Typed};
use super::distribution;
use super::evaluate::{Arguments, Evaluated, Evaluator, Frame, num_type, strict};
use super::value::{Dynamic, Kind, Numbers, Shape, Value};

#[allow(clippy::too_many_arguments)]
pub fn call<'a>(
    evaluator: &mut Evaluator<'a>,
    frame: &mut Frame<'a>,
    id: ExprId,
    item: ItemRef,
    module: StandardModule,
    name: &str,
    arguments: Arguments,
    result: Option<Type>,
) -> Evaluated {
    if module == StandardModule::Df {
        return distribution::call(evaluator, frame, id, item, name, arguments, result);
    }
    let arguments = strict(arguments);
    match module {
        StandardModule::Math => math(
            evaluator,
            frame,
            id,
            name,
            arguments,
            result.as_ref().and_then(num_type),
        ),
        StandardModule::State => state(evaluator, frame, id, name, arguments),
        StandardModule::Tex => super::texture::call(
            evaluator,
            frame,
            id,
            item,
            name,
            arguments,
            result.as_ref().and_then(num_type),
        ),
        _ => Err(evaluator.fail_at(
            frame,
            id,
            format!("`{name}` of this standard module is not compiled for the preview"),
        )),
    }
}

fn state<'a>(
    evaluator: &mut Evaluator<'a>,
    frame: &mut Frame<'a>,
    id: ExprId,
    name: &str,
    arguments: Vec<(Option<String>, Value)>,
) -> Evaluated {
    let read = |field: StateField| {
        Ok(Value::Dynamic(Box::new(Dynamic {
            code: Code::State(field),
            ty: NumType::FLOAT3,
            at_defaults: None,
        })))
    };
    let constant = |value: f64| Ok(Value::Number(Numbers::float(value)));
    match name {
        "position" => read(StateField::Position),
        "normal" => read(StateField::Normal),
        "geometry_normal" => read(StateField::GeometryNormal),
        // The preview's objects have one texture space (19).
        "texture_coordinate" => read(StateField::TextureCoordinate),
        "texture_tangent_u" => read(StateField::TextureTangentU),
        "texture_tangent_v" => read(StateField::TextureTangentV),
        "texture_space_max" => Ok(Value::Number(Numbers::int(1))),
        "animation_time" => constant(0.0),
        "meters_per_scene_unit" | "scene_units_per_meter" => constant(1.0),
        "wavelength_min" => constant(380.0),
        "wavelength_max" => constant(780.0),
        "object_id" => Ok(Value::Number(Numbers::int(0))),
        // World space is every space of the preview.
        "transform_point" | "transform_vector" | "transform_normal" | "transform_scale" => {
            arguments
                .into_iter()
                .nth(2)
                .map(|(_, value)| value)
                .ok_or_else(|| evaluator.fail_at(frame, id, "the value to transform is missing"))
        }
        "rounded_corner_normal" => read(StateField::Normal),
        _ => Err(evaluator.fail_at(
            frame,
            id,
            format!("`state::{name}` is not compiled for the preview"),
        )),
    }
}

/// How a `math::` function folds and what WGSL computes it.
enum Math {
    /// Component by component, with the WGSL built-in of that name.
    Elementwise(&'static str, fn(&[f64]) -> f64),
    /// A reduction of one vector to a scalar.
    Reduce(fn(&[f64]) -> f64),
}

fn math<'a>(
    evaluator: &mut Evaluator<'a>,
    frame: &mut Frame<'a>,
    id: ExprId,
    name: &str,
    arguments: Vec<(Option<String>, Value)>,
    result: Option<NumType>,
) -> Evaluated {
    use Math::{Elementwise as E, Reduce as R};
    let values: Vec<Value> = arguments.into_iter().map(|(_, value)| value).collect();
    let range = frame.range(id);
    let unknown = || format!("`math::{name}` is not compiled for the preview");
    let operation = match name {
        "abs" => E("abs", |a| a[0].abs()),
        "acos" => E("acos", |a| a[0].acos()),
        "asin" => E("asin", |a| a[0].asin()),
        "atan" => E("atan", |a| a[0].atan()),
        "atan2" => E("atan2", |a| a[0].atan2(a[1])),
        "ceil" => E("ceil", |a| a[0].ceil()),
        "clamp" => E("clamp", |a| a[0].max(a[1]).min(a[2])),
        "cos" => E("cos", |a| a[0].cos()),
        "degrees" => E("degrees", |a| a[0].to_degrees()),
        "exp" => E("exp", |a| a[0].exp()),
        "exp2" => E("exp2", |a| a[0].exp2()),
        "floor" => E("floor", |a| a[0].floor()),
        "frac" => E("fract", |a| a[0] - a[0].floor()),
        "lerp" => E("mix", |a| a[0] * (1.0 - a[2]) + a[1] * a[2]),
        "log" => E("log", |a| a[0].ln()),
        "log2" => E("log2", |a| a[0].log2()),
        "max" => E("max", |a| a[0].max(a[1])),
        "min" => E("min", |a| a[0].min(a[1])),
        "pow" => E("pow", |a| a[0].powf(a[1])),
        "radians" => E("radians", |a| a[0].to_radians()),
        "round" => E("round", |a| a[0].round()),
        "rsqrt" => E("inverseSqrt", |a| 1.0 / a[0].sqrt()),
        "saturate" => E("saturate", |a| a[0].clamp(0.0, 1.0)),
        "sign" => E("sign", |a| {
            if a[0] > 0.0 {
                1.0
            } else if a[0] < 0.0 {
                -1.0
            } else {
                0.0
            }
        }),
        "sin" => E("sin", |a| a[0].sin()),
        "smoothstep" => E("smoothstep", |a| {
            let t = ((a[2] - a[0]) / (a[1] - a[0])).clamp(0.0, 1.0);
            t * t * (3.0 - 2.0 * t)
        }),
        "sqrt" => E("sqrt", |a| a[0].sqrt()),
        "step" => E("step", |a| if a[1] < a[0] { 0.0 } else { 1.0 }),
        "tan" => E("tan", |a| a[0].tan()),
        "average" => R(|v| v.iter().sum::<f64>() / v.len() as f64),
        "max_value" => R(|v| v.iter().copied().fold(f64::MIN, f64::max)),
        "min_value" => R(|v| v.iter().copied().fold(f64::MAX, f64::min)),
        "fmod" => return fmod(evaluator, frame, id, values, result),
        "blackbody" => return blackbody(evaluator, frame, id, values),
        // The sine and the cosine, as an array of two (20.2).
        "sincos" => {
            let argument = values
                .into_iter()
                .next()
                .ok_or_else(|| evaluator.fail_at(frame, id, "an argument is missing"))?;
            let ty = argument
                .num_type()
                .ok_or_else(|| evaluator.fail_at(frame, id, "`math::sincos` takes a number"))?
                .with_kind(super::value::Kind::Float);
            let argument = super::evaluate::share(argument);
            let mut parts = Vec::new();
            for part in ["sin", "cos"] {
                let arguments = vec![(None, argument.clone())];
                parts.push(math(evaluator, frame, id, part, arguments, Some(ty))?);
            }
            return Ok(Value::Array(parts));
        }
        "log10" => {
            let log = math(
                evaluator,
                frame,
                id,
                "log",
                vec![(None, values[0].clone())],
                result,
            )?;
            let factor = Value::Number(Numbers::float(std::f64::consts::LOG10_E));
            return evaluator.binary(
                frame,
                id,
                mdl_analysis::types::BinaryOperator::Multiply,
                log,
                factor,
                result,
            );
        }
        "dot" | "length" | "distance" | "luminance" | "normalize" | "cross" => {
            return geometric(evaluator, frame, id, name, values, result);
        }
        _ => return Err(evaluator.fail_at(frame, id, unknown())),
    };
    let ty = result.ok_or_else(|| evaluator.fail_at(frame, id, "the call's type is not known"))?;
    match operation {
        Math::Elementwise(wgsl, fold) => {
            // WGSL wants every operand of the result's type (a scalar
            // blend factor of `mix` aside).
            let operands: Vec<Value> = values
                .into_iter()
                .enumerate()
                .map(|(index, value)| {
                    let keep_scalar = wgsl == "mix" && index == 2;
                    if keep_scalar && is_scalar(&value) {
                        widen(value, NumType::scalar(ty.kind))
                    } else {
                        widen(value, ty)
                    }
                })
                .collect();
            evaluator.combine(
                frame,
                range,
                ty,
                operands,
                |arguments| Code::Call {
                    function: wgsl,
                    arguments,
                },
                move |numbers| {
                    let count = numbers.iter().map(|n| n.values.len()).max().unwrap_or(1);
                    Some(
                        (0..count)
                            .map(|i| {
                                let args: Vec<f64> = numbers
                                    .iter()
                                    .map(|n| {
                                        if n.values.len() == 1 {
                                            n.values[0]
                                        } else {
                                            n.values[i]
                                        }
                                    })
                                    .collect();
                                fold(&args)
                            })
                            .collect(),
                    )
                },
            )
        }
        Math::Reduce(fold) => {
            let operand = values
                .into_iter()
                .next()
                .ok_or_else(|| evaluator.fail_at(frame, id, "an argument is missing"))?;
            let count = operand.num_type().map_or(1, |ty| ty.shape.len());
            let reduce_name = name.to_string();
            evaluator.combine(
                frame,
                range,
                ty,
                vec![operand],
                move |mut arguments| {
                    let vector = arguments.remove(0).shared();
                    let parts: Vec<Typed> = (0..count as u8)
                        .map(|index| Typed {
                            code: Code::Component {
                                object: Box::new(vector.clone()),
                                index,
                            },
                            ty: NumType::FLOAT,
                        })
                        .collect();
                    reduction(&reduce_name, parts)
                },
                move |numbers| Some(vec![fold(&numbers[0].values)]),
            )
        }
    }
}

/// `average`, `max_value`, `min_value` over components in WGSL.
fn reduction(name: &str, parts: Vec<Typed>) -> Code {
    let mut parts = parts.into_iter();
    let first = parts.next().expect("a vector has components");
    let count = 1 + parts.len();
    let combined = parts.fold(first, |acc, part| Typed {
        code: match name {
            "average" => Code::Binary {
                op: "+",
                left: Box::new(acc),
                right: Box::new(part),
            },
            "max_value" => Code::Call {
                function: "max",
                arguments: vec![acc, part],
            },
            _ => Code::Call {
                function: "min",
                arguments: vec![acc, part],
            },
        },
        ty: NumType::FLOAT,
    });
    if name == "average" {
        Code::Binary {
            op: "/",
            left: Box::new(combined),
            right: Box::new(Typed::constant(Numbers::float(count as f64))),
        }
    } else {
        combined.code
    }
}

fn geometric<'a>(
    evaluator: &mut Evaluator<'a>,
    frame: &mut Frame<'a>,
    id: ExprId,
    name: &str,
    values: Vec<Value>,
    result: Option<NumType>,
) -> Evaluated {
    let range = frame.range(id);
    let ty = result.ok_or_else(|| evaluator.fail_at(frame, id, "the call's type is not known"))?;
    let Some(operand_type) = values.first().and_then(Value::num_type) else {
        return Err(evaluator.fail_at(frame, id, "a vector was expected"));
    };
    let vector = NumType {
        kind: Kind::Float,
        shape: match operand_type.shape {
            Shape::Color => Shape::Vector(3),
            shape => shape,
        },
    };
    let operands: Vec<Value> = values
        .into_iter()
        .map(|value| widen(value, vector))
        .collect();
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    const LUMINANCE: [f64; 3] = [0.212671, 0.715160, 0.072169];
    match name {
        "luminance" => {
            let weights = Typed::constant(Numbers {
                ty: vector,
                values: LUMINANCE.to_vec(),
            });
            evaluator.combine(
                frame,
                range,
                ty,
                operands,
                move |arguments| Code::Call {
                    function: "dot",
                    arguments: vec![arguments[0].clone(), weights],
                },
                move |numbers| Some(vec![dot(&numbers[0].values, &LUMINANCE)]),
            )
        }
        "dot" => evaluator.combine(
            frame,
            range,
            ty,
            operands,
            |arguments| Code::Call {
                function: "dot",
                arguments,
            },
            move |numbers| Some(vec![dot(&numbers[0].values, &numbers[1].values)]),
        ),
        "length" => evaluator.combine(
            frame,
            range,
            ty,
            operands,
            |arguments| Code::Call {
                function: "length",
                arguments,
            },
            move |numbers| Some(vec![dot(&numbers[0].values, &numbers[0].values).sqrt()]),
        ),
        "distance" => evaluator.combine(
            frame,
            range,
            ty,
            operands,
            |arguments| Code::Call {
                function: "distance",
                arguments,
            },
            move |numbers| {
                let d: Vec<f64> = numbers[0]
                    .values
                    .iter()
                    .zip(&numbers[1].values)
                    .map(|(a, b)| a - b)
                    .collect();
                Some(vec![dot(&d, &d).sqrt()])
            },
        ),
        "normalize" => evaluator.combine(
            frame,
            range,
            ty,
            operands,
            |arguments| Code::Call {
                function: "normalize",
                arguments,
            },
            move |numbers| {
                let v = &numbers[0].values;
                let length = dot(v, v).sqrt();
                Some(v.iter().map(|x| x / length).collect())
            },
        ),
        _ => evaluator.combine(
            frame,
            range,
            ty,
            operands,
            |arguments| Code::Call {
                function: "cross",
                arguments,
            },
            move |numbers| {
                let (a, b) = (&numbers[0].values, &numbers[1].values);
                Some(vec![
                    a[1] * b[2] - a[2] * b[1],
                    a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0],
                ])
            },
        ),
    }
}

/// `math::fmod(a, b)`: `a - b * trunc(a / b)`, the sign of `a` (20.2).
/// `math::blackbody` (20.2): folded where the temperature is known, else
/// a call of the WGSL function `blackbody.rs` declares.
fn blackbody<'a>(
    evaluator: &mut Evaluator<'a>,
    frame: &mut Frame<'a>,
    id: ExprId,
    values: Vec<Value>,
) -> Evaluated {
    let range = frame.range(id);
    let kelvin = values
        .into_iter()
        .next()
        .ok_or_else(|| evaluator.fail_at(frame, id, "an argument is missing"))?;
    let value = evaluator.combine(
        frame,
        range,
        NumType::COLOR,
        vec![widen(kelvin, NumType::FLOAT)],
        |arguments| Code::Call {
            function: super::blackbody::WGSL_NAME,
            arguments,
        },
        |numbers| Some(super::blackbody::blackbody(numbers[0].values[0]).to_vec()),
    )?;
    if matches!(value, Value::Dynamic(_)) {
        evaluator
            .declarations
            .declare_once(super::blackbody::WGSL_NAME, super::blackbody::wgsl);
    }
    Ok(value)
}

fn fmod<'a>(
    evaluator: &mut Evaluator<'a>,
    frame: &mut Frame<'a>,
    id: ExprId,
    values: Vec<Value>,
    result: Option<NumType>,
) -> Evaluated {
    let range = frame.range(id);
    let ty = result.ok_or_else(|| evaluator.fail_at(frame, id, "the call's type is not known"))?;
    let operands: Vec<Value> = values.into_iter().map(|value| widen(value, ty)).collect();
    evaluator.combine(
        frame,
        range,
        ty,
        operands,
        move |arguments| {
            let (a, b) = (arguments[0].clone().shared(), arguments[1].clone().shared());
            let quotient = Typed {
                code: Code::Binary {
                    op: "/",
                    left: Box::new(a.clone()),
                    right: Box::new(b.clone()),
                },
                ty,
            };
            let truncated = Typed {
                code: Code::Call {
                    function: "trunc",
                    arguments: vec![quotient],
                },
                ty,
            };
            Code::Binary {
                op: "-",
                left: Box::new(a),
                right: Box::new(Typed {
                    code: Code::Binary {
                        op: "*",
                        left: Box::new(b),
                        right: Box::new(truncated),
                    },
                    ty,
                }),
            }
        },
        |numbers| {
            let (a, b) = (&numbers[0].values, &numbers[1].values);
            Some(
                a.iter()
                    .zip(b)
                    .map(|(x, y)| x - y * (x / y).trunc())
                    .collect(),
            )
        },
    )
}

fn is_scalar(value: &Value) -> bool {
    value.num_type().is_some_and(|ty| ty.shape == Shape::Scalar)
}

/// A number as `ty`, a scalar filling a vector; as it is where it does
/// not convert.
fn widen(value: Value, ty: NumType) -> Value {
    value.converted(ty).unwrap_or_else(|value| value)
}
