//! From the compiler's values to the renderer's material model: inputs
//! become constants, parameters or WGSL functions of the shading state
//! (one per distinct expression), and the material struct's value the
//! model's `Material`.

use mdl_analysis::hir::body::ExprId;
use serde_json::{Value as Json, json};

use super::code::{Code, NumType};
use super::evaluate::{Evaluator, Failure, Frame};
use super::value::{Kind, Shape, Value};
use crate::material::{Function, FunctionType};

/// An input of the model (`docs/preview.md`) for a number.
pub fn input(
    evaluator: &mut Evaluator<'_>,
    frame: &Frame<'_>,
    id: ExprId,
    value: &Value,
) -> Result<Json, Failure> {
    match value {
        Value::Number(numbers) => match (numbers.ty.shape, numbers.values.as_slice()) {
            (Shape::Scalar, [v]) => Ok(json!(finite(*v))),
            (Shape::Color | Shape::Vector(3), [r, g, b]) => {
                Ok(json!([finite(*r), finite(*g), finite(*b)]))
            }
            _ => Err(evaluator.fail_at(frame, id, "an input is a float, a colour or a float3")),
        },
        Value::Dynamic(dynamic) => {
            if let Code::Parameter(index) = dynamic.code
                && let Some(name) = evaluator.parameter_names.get(index)
            {
                return Ok(json!({"parameter": name}));
            }
            let (returns, ty) = match dynamic.ty.shape {
                Shape::Scalar => (FunctionType::Float, NumType::FLOAT),
                Shape::Color => (FunctionType::Color, NumType::COLOR),
                Shape::Vector(3) => (FunctionType::Float3, NumType::FLOAT3),
                _ => {
                    return Err(evaluator.fail_at(
                        frame,
                        id,
                        "an input is a float, a colour or a float3",
                    ));
                }
            };
            let typed = super::code::Typed {
                code: dynamic.code.clone(),
                ty: dynamic.ty,
            }
            .converted(NumType {
                kind: Kind::Float,
                ..ty
            });
            let body = typed.function_body();
            let origin = evaluator.fail_at(frame, id, "");
            Ok(json!({"function": evaluator.function(returns, body, origin)}))
        }
        Value::Enum { value, .. } => Ok(json!(*value as f32)),
        other => Err(evaluator.fail_at(
            frame,
            id,
            format!("an input is {}, not a number", other.describe()),
        )),
    }
}

/// A number as the model holds it: an `f32`, NaN (a 0/0 at the defaults)
/// as 0 and infinities as the largest finite values, as WGSL writes them.
fn finite(v: f64) -> f32 {
    let v = v as f32;
    if v.is_nan() {
        0.0
    } else {
        v.clamp(f32::MIN, f32::MAX)
    }
}

impl Evaluator<'_> {
    /// The name of the function with this body, added when new.
    /// `origin` is where the MDL that the body computes is.
    pub fn function(&mut self, returns: FunctionType, body: String, origin: Failure) -> String {
        if let Some(known) = self
            .functions
            .iter()
            .find(|function| function.returns == returns && function.body == body)
        {
            return known.name.clone();
        }
        let name = format!("mdl_input_{}", self.functions.len());
        // The shader names it `material_fn_<name>` (codegen).
        self.declarations
            .origins
            .push((format!("material_fn_{name}"), origin));
        self.functions.push(Function {
            name: name.clone(),
            returns,
            body,
        });
        name
    }
}

/// The model's JSON of the material struct's value, `parameters` and
/// `functions` left for the caller.
pub fn material_json(
    evaluator: &mut Evaluator<'_>,
    frame: &Frame<'_>,
    id: ExprId,
    material: &Value,
) -> Result<Json, Failure> {
    let field = |name: &str| material.field(name).cloned();
    let missing = |evaluator: &Evaluator<'_>| {
        evaluator.fail_at(frame, id, "the material's value is not a material")
    };
    let thin_walled = match field("thin_walled") {
        Some(Value::Number(numbers)) => numbers.as_bool().unwrap_or(false),
        Some(Value::Dynamic(dynamic)) => {
            evaluator.warn(evaluator.fail_at(
                frame,
                id,
                "`thin_walled` is compiled at the parameters' defaults, so editing them does not change it",
            ));
            dynamic
                .at_defaults
                .and_then(|n| n.as_bool())
                .unwrap_or(false)
        }
        _ => return Err(missing(evaluator)),
    };
    let surface = surface(
        evaluator,
        frame,
        id,
        &field("surface").ok_or_else(|| missing(evaluator))?,
    )?;
    let backface_value = field("backface").ok_or_else(|| missing(evaluator))?;
    let backface = surface_if_set(evaluator, frame, id, &backface_value)?;
    let ior = input(
        evaluator,
        frame,
        id,
        &field("ior").ok_or_else(|| missing(evaluator))?,
    )?;
    let volume = volume(
        evaluator,
        frame,
        id,
        &field("volume").ok_or_else(|| missing(evaluator))?,
    )?;
    let geometry = geometry(
        evaluator,
        frame,
        id,
        &field("geometry").ok_or_else(|| missing(evaluator))?,
    )?;
    let mut json = json!({
        "thin_walled": thin_walled,
        "surface": surface,
        "ior": ior,
        "volume": volume,
        "geometry": geometry,
    });
    if let Some(backface) = backface {
        json["backface"] = backface;
    }
    Ok(json)
}

fn distribution(
    evaluator: &Evaluator<'_>,
    frame: &Frame<'_>,
    id: ExprId,
    value: Option<&Value>,
) -> Result<Json, Failure> {
    match value {
        Some(Value::Distribution(node)) => Ok(node.clone()),
        _ => Err(evaluator.fail_at(frame, id, "a distribution function was expected")),
    }
}

fn surface(
    evaluator: &mut Evaluator<'_>,
    frame: &Frame<'_>,
    id: ExprId,
    value: &Value,
) -> Result<Json, Failure> {
    let scattering = distribution(evaluator, frame, id, value.field("scattering"))?;
    let mut json = json!({"scattering": scattering});
    if let Some(emission) = value.field("emission") {
        let edf = distribution(evaluator, frame, id, emission.field("emission"))?;
        let intensity = emission
            .field("intensity")
            .cloned()
            .unwrap_or(Value::Number(super::value::Numbers::float(0.0)));
        let dark = edf["kind"] == "black"
            || matches!(&intensity, Value::Number(n) if n.values.iter().all(|v| *v == 0.0));
        if !dark {
            let mode = match emission.field("mode") {
                Some(Value::Enum { value: 1, .. }) => "intensity_power",
                _ => "intensity_radiant_exitance",
            };
            json["emission"] = json!({
                "emission": edf,
                "intensity": input(evaluator, frame, id, &intensity)?,
                "mode": mode,
            });
        }
    }
    Ok(json)
}

/// A backface: `None` when it is left at the defaults (13.1: the front's
/// scattering applies, and it emits nothing).
fn surface_if_set(
    evaluator: &mut Evaluator<'_>,
    frame: &Frame<'_>,
    id: ExprId,
    value: &Value,
) -> Result<Option<Json>, Failure> {
    let json = surface(evaluator, frame, id, value)?;
    let unset = json["scattering"]["kind"] == "black" && json.get("emission").is_none();
    Ok((!unset).then_some(json))
}

fn volume(
    evaluator: &mut Evaluator<'_>,
    frame: &Frame<'_>,
    id: ExprId,
    value: &Value,
) -> Result<Json, Failure> {
    let coefficient = |evaluator: &mut Evaluator<'_>, name: &str| -> Result<Json, Failure> {
        match value.field(name) {
            Some(value) => input(evaluator, frame, id, value),
            None => Ok(json!(0.0)),
        }
    };
    let absorption = coefficient(evaluator, "absorption_coefficient")?;
    let scattering_coefficient = coefficient(evaluator, "scattering_coefficient")?;
    let scattering = match value.field("scattering") {
        Some(Value::Distribution(node)) if node["kind"] == "anisotropic" => {
            json!({"directional_bias": node.get("directional_bias").cloned().unwrap_or(json!(0.0))})
        }
        _ => json!({}),
    };
    Ok(json!({
        "absorption_coefficient": absorption,
        "scattering_coefficient": scattering_coefficient,
        "scattering": scattering,
    }))
}

fn geometry(
    evaluator: &mut Evaluator<'_>,
    frame: &Frame<'_>,
    id: ExprId,
    value: &Value,
) -> Result<Json, Failure> {
    let cutout = match value.field("cutout_opacity") {
        Some(value) => input(evaluator, frame, id, value)?,
        None => json!(1.0),
    };
    let mut json = json!({"cutout_opacity": cutout});
    match value.field("displacement") {
        Some(Value::Number(numbers)) if numbers.values.iter().all(|v| *v == 0.0) => {}
        None => {}
        Some(_) => evaluator.warn(evaluator.fail_at(
            frame,
            id,
            "displacement is not rendered: the preview does not tessellate",
        )),
    }
    match value.field("normal") {
        Some(Value::Dynamic(dynamic))
            if dynamic.code == Code::State(super::code::StateField::Normal) => {}
        Some(normal) => json["normal"] = input(evaluator, frame, id, normal)?,
        None => {}
    }
    Ok(json)
}
