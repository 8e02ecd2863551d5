//! The MDL compiler: a material of a module, read from the analysis'
//! typed body IR (`mdl_analysis::program`), compiled to the renderer's
//! material model (`docs/preview.md`, "Compiling MDL").
//!
//! As in the MDL SDK's class compilation, the material's parameters of
//! the kinds the panel edits (float, color, bool, int, enum) stay
//! parameters in the buffer, so editing one never rewrites the shader;
//! everything else is folded: calls of the module's functions, of
//! `base.mdl` and of any other module run in the evaluator when their
//! arguments are known, materials that instantiate other materials are
//! inlined, `let` blocks are bound. What depends on the shading state or
//! on a parameter becomes code of the intermediate form (`code.rs`) and a
//! WGSL function of the shading state. What the compiler cannot follow
//! yet is compiled at the parameters' defaults or left at its default,
//! with one located warning per cause; the rest renders.

mod blackbody;
mod code;
mod distribution;
mod evaluate;
mod generate;
mod material_struct;
mod model;
mod select;
mod standard;
mod statement;
mod texture;
mod value;

use std::ops::Range;

use mdl_analysis::hir::ItemKind;
use mdl_analysis::hir::body::{BodyRoot, Initializer};
use mdl_analysis::hir::const_eval::ConstValue;
use mdl_analysis::hir::enable_if::ArgumentValue;
use mdl_analysis::program::Program;
use mdl_analysis::types::{ItemRef, Type};
use mdl_analysis::{AnalysisHost, FileId, Severity};

use crate::material::{EnableIf, EnumChoice, Material, Parameter, ParameterValue};
use code::{Code, NumType};
use evaluate::{Evaluator, Failure, Frame};
use value::{Dynamic, Kind, Value};

/// A located message of the compiler, in the file's byte offsets.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CompileMessage {
    pub severity: Severity,
    pub file: FileId,
    pub range: Range<usize>,
    pub message: String,
}

impl CompileMessage {
    fn warning(failure: Failure) -> Self {
        CompileMessage {
            severity: Severity::Warning,
            file: failure.file,
            range: failure.range,
            message: failure.message,
        }
    }

    fn error(failure: Failure) -> Self {
        CompileMessage {
            severity: Severity::Error,
            ..CompileMessage::warning(failure)
        }
    }
}

/// A compiled material with what the compiler warns of.
#[derive(Debug)]
pub struct Compiled {
    pub name: String,
    pub material: Material,
    pub warnings: Vec<CompileMessage>,
}

/// The names of the materials a module exports, in order.
pub fn exported_materials(host: &AnalysisHost, file: FileId) -> Vec<String> {
    let program = host.program();
    let items = program.items(file);
    materials(program, file)
        .into_iter()
        .filter(|item| items[item.index].exported)
        .map(|item| items[item.index].name.clone())
        .collect()
}

/// The materials a module declares, exported or not (13).
fn materials(program: Program<'_>, file: FileId) -> Vec<ItemRef> {
    let items = program.items(file);
    (0..items.len())
        .map(|index| ItemRef { file, index })
        .filter(|item| {
            matches!(
                items[item.index].kind,
                ItemKind::Function | ItemKind::Variant
            ) && program.result_type(*item) == Some(Type::Material)
        })
        .collect()
}

/// Compiles the material `name` of the module `file` (the module's only
/// exported material when `name` is `None`). Errors are the analysis'
/// own where the module has MDL errors, else the compiler's.
pub fn compile(
    host: &AnalysisHost,
    file: FileId,
    name: Option<&str>,
) -> Result<Compiled, Vec<CompileMessage>> {
    let errors: Vec<CompileMessage> = host
        .diagnostics(file)
        .iter()
        .filter(|diagnostic| diagnostic.severity == Severity::Error)
        .map(|diagnostic| CompileMessage {
            severity: Severity::Error,
            file,
            range: diagnostic.range.clone(),
            message: format!("{} [{}]", diagnostic.message, diagnostic.code),
        })
        .collect();
    if !errors.is_empty() {
        return Err(errors);
    }
    let item = find_material(host, file, name)?;
    let program = host.program();
    let mut evaluator = Evaluator::new(program);
    let mut frame = evaluator.frame(item).ok_or_else(|| {
        vec![whole_file_error(
            file,
            "the material's declaration is not known",
        )]
    })?;
    let mut parameters = bind_parameters(&mut evaluator, &mut frame)
        .map_err(|failure| vec![CompileMessage::error(failure)])?;
    attach_conditions(&evaluator, &frame, &mut parameters);
    evaluator.parameter_names = parameters
        .iter()
        .map(|parameter| parameter.name.clone())
        .collect();
    let name_range = frame.item.declaration.name_in_unit.clone();
    let value = match evaluator.run_body(&mut frame) {
        Ok(value) => value,
        Err(failure) => {
            // What cannot follow the parameters yet is compiled at their
            // defaults.
            match evaluator.at_parameter_defaults(|evaluator| evaluator.run_body(&mut frame)) {
                Ok(value) => {
                    evaluator.warn(Failure {
                        message: format!(
                            "{}; the material is compiled at its parameters' defaults, so editing them does not change it",
                            failure.message
                        ),
                        ..failure
                    });
                    value
                }
                Err(_) => return Err(vec![CompileMessage::error(failure)]),
            }
        }
    };
    // A material's body is an expression (13).
    let Some(BodyRoot::Expr(root)) = frame.item.body.roots.body else {
        return Err(vec![CompileMessage::error(evaluator.fail(
            &frame,
            name_range,
            "the material has no body",
        ))]);
    };
    let json = model::material_json(&mut evaluator, &frame, root, &value)
        .map_err(|failure| vec![CompileMessage::error(failure)])?;
    let at_name = Failure {
        file: frame.item.item.file,
        range: frame.start + name_range.start..frame.start + name_range.end,
        message: String::new(),
        needs_code: false,
    };
    let bug = |message: String| {
        vec![CompileMessage::error(Failure {
            message: format!("compiler bug: {message}"),
            ..at_name.clone()
        })]
    };
    let mut material: Material =
        serde_json::from_value(json).map_err(|error| bug(error.to_string()))?;
    material.parameters = parameters;
    material.refresh_enabled();
    material.functions = std::mem::take(&mut evaluator.functions);
    material.declarations = std::mem::take(&mut evaluator.declarations.wgsl);
    material.textures = std::mem::take(&mut evaluator.textures);
    if let Err(error) = crate::shader::integrator_module(&material) {
        let message = format!("compiler bug: the generated WGSL does not validate: {error}");
        let at = origin_of(&evaluator.declarations.origins, &error).unwrap_or(&at_name);
        return Err(vec![CompileMessage::error(Failure {
            message,
            ..at.clone()
        })]);
    }
    Ok(Compiled {
        name: frame.item.declaration.name.clone(),
        material,
        warnings: evaluator.warnings,
    })
}

fn whole_file_error(file: FileId, message: &str) -> CompileMessage {
    CompileMessage {
        severity: Severity::Error,
        file,
        range: 0..0,
        message: message.to_string(),
    }
}

fn find_material(
    host: &AnalysisHost,
    file: FileId,
    name: Option<&str>,
) -> Result<ItemRef, Vec<CompileMessage>> {
    let program = host.program();
    let materials = materials(program, file);
    let declaration = |item: &ItemRef| &program.items(file)[item.index];
    let exported: Vec<&ItemRef> = materials
        .iter()
        .filter(|item| declaration(item).exported)
        .collect();
    match name {
        Some(name) => materials
            .iter()
            .find(|item| declaration(item).name == name)
            .copied()
            .ok_or_else(|| {
                let names: Vec<&str> = exported
                    .iter()
                    .map(|item| declaration(item).name.as_str())
                    .collect();
                vec![whole_file_error(
                    file,
                    &format!(
                        "the module has no material `{name}`; it exports {}",
                        list(&names)
                    ),
                )]
            }),
        None => match exported.as_slice() {
            [only] => Ok(**only),
            [] => Err(vec![whole_file_error(
                file,
                "the module exports no material",
            )]),
            several => {
                let names: Vec<&str> = several
                    .iter()
                    .map(|item| declaration(item).name.as_str())
                    .collect();
                Err(vec![whole_file_error(
                    file,
                    &format!(
                        "the module exports {} materials; name one with --name: {}",
                        several.len(),
                        list(&names)
                    ),
                )])
            }
        },
    }
}

fn list(names: &[&str]) -> String {
    if names.is_empty() {
        "none".to_string()
    } else {
        names.join(", ")
    }
}

/// The material's parameters bound in its frame: those the panel edits as
/// buffer entries read by the shader, the others at their defaults.
fn bind_parameters<'a>(
    evaluator: &mut Evaluator<'a>,
    frame: &mut Frame<'a>,
) -> Result<Vec<Parameter>, Failure> {
    let mut parameters = Vec::new();
    for parameter in frame.item.body.roots.parameters.clone() {
        let key = (parameter.name_range.start, parameter.name_range.end);
        let ty = frame
            .item
            .typed
            .declared_type(&parameter.name_range)
            .cloned();
        // A parameter without a default is previewed with the zero value
        // of its type (an invalid resource for a resource).
        if let Initializer::None = parameter.default {
            evaluator.warn(evaluator.fail(
                frame,
                parameter.name_range.clone(),
                format!(
                    "the parameter `{}` has no default; the preview gives it the zero value of its type",
                    parameter.name
                ),
            ));
        }
        let default = evaluator.initial_value(
            frame,
            &parameter.default,
            parameter.name_range.clone(),
            ty.as_ref(),
        )?;
        let default = match &ty {
            Some(ty) => evaluator
                .convert_value(ty, default)
                .map_err(|message| evaluator.fail(frame, parameter.name_range.clone(), message))?,
            None => default,
        };
        let Some((value, at_defaults)) = ty
            .as_ref()
            .and_then(|ty| panel_value(evaluator, ty, &default))
        else {
            frame.locals.insert(key, default);
            continue;
        };
        let index = parameters.len();
        let mut model = Parameter::new(&parameter.name, value);
        annotate(evaluator, frame, &parameter.annotations, &mut model);
        parameters.push(model);
        frame.locals.insert(
            key,
            Value::Dynamic(Box::new(Dynamic {
                code: Code::Parameter(index),
                ty: at_defaults.ty,
                at_defaults: Some(at_defaults),
            })),
        );
    }
    Ok(parameters)
}

/// Gives each of the panel's parameters its `anno::enable_if` condition
/// (18) as the analysis lowers it, with the values of the parameters the
/// panel does not hold bound in: a resource's validity, a constant of a
/// type the panel does not edit; what has no constant value stays NaV.
fn attach_conditions(evaluator: &Evaluator<'_>, frame: &Frame<'_>, parameters: &mut [Parameter]) {
    let conditions = evaluator.program.enable_if_conditions(frame.item.item);
    if conditions.is_empty() {
        return;
    }
    let fixed: Vec<(String, ArgumentValue)> = frame
        .item
        .body
        .roots
        .parameters
        .iter()
        .filter(|parameter| !parameters.iter().any(|shown| shown.name == parameter.name))
        .map(|parameter| {
            let key = (parameter.name_range.start, parameter.name_range.end);
            let value = frame
                .locals
                .get(&key)
                .map_or(ArgumentValue::NotAValue, condition_value);
            (parameter.name.clone(), value)
        })
        .collect();
    for condition in conditions {
        let Some(parameter) = parameters
            .iter_mut()
            .find(|parameter| parameter.name == condition.parameter)
        else {
            continue;
        };
        let mut expression = condition.expression;
        for (name, value) in &fixed {
            expression.bind(name, value);
        }
        parameter.enable_if = Some(EnableIf {
            condition: condition.condition,
            expression,
        });
    }
}

/// A compiled value as the condition language sees it (18).
fn condition_value(value: &Value) -> ArgumentValue {
    match value {
        Value::Texture(file) => ArgumentValue::Resource {
            valid: file.is_some(),
        },
        Value::Resource(path) => ArgumentValue::Resource {
            valid: path.is_some(),
        },
        Value::Enum { value, .. } => ArgumentValue::Value(ConstValue::Int(*value)),
        Value::String(text) => ArgumentValue::Value(ConstValue::String(text.clone())),
        Value::Number(numbers) => {
            numbers_value(numbers).map_or(ArgumentValue::NotAValue, ArgumentValue::Value)
        }
        _ => ArgumentValue::NotAValue,
    }
}

fn numbers_value(numbers: &value::Numbers) -> Option<ConstValue> {
    let scalar = |v: f64| match numbers.ty.kind {
        Kind::Bool => ConstValue::Bool(v != 0.0),
        Kind::Int => ConstValue::Int(v as i32),
        Kind::Float => ConstValue::Float(v as f32),
    };
    let values = &numbers.values;
    Some(match numbers.ty.shape {
        value::Shape::Scalar => scalar(*values.first()?),
        value::Shape::Color => ConstValue::Color(numbers.rgb()?.map(|v| v as f32)),
        value::Shape::Vector(_) => ConstValue::Vector(values.iter().map(|v| scalar(*v)).collect()),
        value::Shape::Matrix(_, rows) => ConstValue::Matrix(
            values
                .chunks(rows as usize)
                .map(|column| ConstValue::Vector(column.iter().map(|v| scalar(*v)).collect()))
                .collect(),
        ),
    })
}

/// The panel's value of a parameter of a kind it edits, from its default,
/// with the number the shader reads for it at the default.
fn panel_value(
    evaluator: &Evaluator<'_>,
    ty: &Type,
    default: &Value,
) -> Option<(ParameterValue, value::Numbers)> {
    if let (
        Type::Enum(_),
        Value::Enum {
            ty: Some(item),
            value,
        },
    ) = (ty, default)
    {
        let choices = enum_choices(evaluator, *item);
        let selected = choices
            .iter()
            .find(|choice| choice.value == *value)?
            .name
            .clone();
        let read = value::Numbers::int(i64::from(*value));
        return Some((ParameterValue::Enum { selected, choices }, read));
    }
    let Value::Number(numbers) = default else {
        return None;
    };
    let value = match (ty, numbers.ty) {
        (Type::Color, _) => ParameterValue::Color(numbers.rgb()?.map(|v| v as f32)),
        (
            Type::Scalar(_),
            NumType {
                kind: Kind::Float, ..
            },
        ) => ParameterValue::Float(numbers.values[0] as f32),
        (
            Type::Scalar(_),
            NumType {
                kind: Kind::Bool, ..
            },
        ) => ParameterValue::Bool(numbers.as_bool()?),
        (
            Type::Scalar(_),
            NumType {
                kind: Kind::Int, ..
            },
        ) => ParameterValue::Int {
            int: numbers.values[0] as i32,
        },
        _ => return None,
    };
    Some((value, numbers.clone()))
}

/// The values of an enum type, in order (section 9).
fn enum_choices(evaluator: &Evaluator<'_>, enum_item: ItemRef) -> Vec<EnumChoice> {
    let program = evaluator.program;
    program
        .items(enum_item.file)
        .iter()
        .enumerate()
        .filter(|(_, item)| {
            item.kind == ItemKind::EnumValue && item.parent == Some(enum_item.index)
        })
        .filter_map(|(index, item)| {
            let ConstValue::Int(value) = program.item_value(ItemRef {
                file: enum_item.file,
                index,
            })?
            else {
                return None;
            };
            Some(EnumChoice {
                name: item.name.clone(),
                value,
                display_name: None,
            })
        })
        .collect()
}

/// The panel's metadata from the standard annotations (section 18).
fn annotate<'a>(
    evaluator: &mut Evaluator<'a>,
    frame: &mut Frame<'a>,
    annotations: &[mdl_analysis::hir::body::AnnotationUse],
    parameter: &mut Parameter,
) {
    for annotation in annotations {
        let standard = annotation.name.segments.len() == 1
            || annotation
                .name
                .segments
                .first()
                .is_some_and(|first| first == "anno");
        if !standard {
            continue;
        }
        let mut values = Vec::new();
        for argument in &annotation.arguments {
            match evaluator.expression(frame, argument.value) {
                Ok(value) => values.push(value),
                Err(_) => break,
            }
        }
        let string = |index: usize| match values.get(index) {
            Some(Value::String(text)) => Some(text.clone()),
            _ => None,
        };
        let number = |index: usize| {
            values
                .get(index)
                .and_then(|v| v.number())
                .and_then(|n| n.values.first().copied())
        };
        match annotation.name.name() {
            "display_name" => parameter.display_name = string(0),
            "description" => parameter.description = string(0),
            "in_group" => {
                parameter.group = (0..values.len())
                    .filter_map(string)
                    .filter(|g| !g.is_empty())
                    .collect()
            }
            "ui_order" => parameter.order = number(0).map(|v| v as i32),
            "hidden" => parameter.hidden = true,
            "hard_range" => {
                if let (Some(min), Some(max)) = (
                    range_bound(values.first(), false),
                    range_bound(values.get(1), true),
                ) {
                    parameter.range = Some([min, max]);
                }
            }
            "soft_range" => {
                if let (Some(min), Some(max)) = (
                    range_bound(values.first(), false),
                    range_bound(values.get(1), true),
                ) {
                    parameter.soft_range = Some([min, max]);
                }
            }
            _ => {}
        }
    }
}

/// A range bound of a number or colour: a colour's lowest channel for the
/// minimum, its highest for the maximum.
fn range_bound(value: Option<&Value>, maximum: bool) -> Option<f32> {
    let numbers = value?.number()?;
    let fold = if maximum { f64::max } else { f64::min };
    numbers
        .values
        .iter()
        .copied()
        .reduce(fold)
        .map(|v| v as f32)
}

/// The MDL that a validation failure's function was generated from: the
/// first origin whose WGSL function naga names (`'NAME'`) in `error`.
fn origin_of<'o>(origins: &'o [(String, Failure)], error: &str) -> Option<&'o Failure> {
    origins
        .iter()
        .find(|(name, _)| error.contains(&format!("'{name}'")))
        .map(|(_, origin)| origin)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_validation_failure_is_placed_at_the_mdl_its_function_came_from() {
        let mut host = AnalysisHost::new();
        let file = host.add_file(String::new());
        let place = |start: usize| Failure {
            file,
            range: start..start + 3,
            message: String::new(),
            needs_code: false,
        };
        let origins = vec![
            ("mdl_base_noise_0".to_string(), place(10)),
            ("material_fn_mdl_input_0".to_string(), place(40)),
        ];
        let error = "error: Function [92] 'material_fn_mdl_input_0' is invalid";
        assert_eq!(
            origin_of(&origins, error).map(|f| f.range.clone()),
            Some(40..43)
        );
        let error = "Function [3] 'mdl_base_noise_0' is invalid";
        assert_eq!(
            origin_of(&origins, error).map(|f| f.range.clone()),
            Some(10..13)
        );
        assert!(origin_of(&origins, "Function [1] 'lobe_eval' is invalid").is_none());
    }
}
