//! Calls of `tex::` (section 20.3) on `texture_2d` values: lookups and
//! texel reads become calls of the texture functions of the shader
//! (`shaders/texture.wgsl`) with the texture's index in the material's
//! `textures`; `width` and `height` read the texture's header there.
//! `texture_isvalid` is known when the material compiles; an invalid
//! texture's lookups are 0.

use mdl_analysis::hir::body::ExprId;
use mdl_analysis::types::ItemRef;

use super::code::{Code, NumType, Typed};
use super::evaluate::{Evaluated, Evaluator, Frame};
use super::value::{Dynamic, Kind, Numbers, Shape, Value};

pub fn call<'a>(
    evaluator: &mut Evaluator<'a>,
    frame: &mut Frame<'a>,
    id: ExprId,
    item: ItemRef,
    name: &str,
    arguments: Vec<(Option<String>, Value)>,
    result: Option<NumType>,
) -> Evaluated {
    let texture = match arguments.first() {
        Some((_, Value::Texture(texture))) => texture.clone(),
        _ => {
            return Err(evaluator.fail_at(
                frame,
                id,
                format!("`tex::{name}` of this kind of texture is not compiled for the preview"),
            ));
        }
    };
    if name == "texture_isvalid" {
        return Ok(Value::Number(Numbers::bool(texture.is_some())));
    }
    let ty = result.ok_or_else(|| evaluator.fail_at(frame, id, "the call's type is not known"))?;
    let Some(texture) = texture else {
        return Ok(Value::Number(Numbers {
            ty,
            values: vec![0.0; ty.shape.len()],
        }));
    };
    // The declaration of `tex.mdl` gives the defaults (wrap_repeat, the
    // whole image as the crop).
    let mut callee = evaluator
        .frame(item)
        .ok_or_else(|| evaluator.fail_at(frame, id, "the declaration is not known"))?;
    let arguments = arguments
        .into_iter()
        .map(|(name, value)| (name, Some(value)))
        .collect();
    evaluator.bind(frame, id, &mut callee, arguments)?;
    let parameter = |name: &str| -> Option<Value> {
        let declared = callee
            .item
            .body
            .roots
            .parameters
            .iter()
            .find(|parameter| parameter.name == name)?;
        callee
            .locals
            .get(&(declared.name_range.start, declared.name_range.end))
            .cloned()
    };
    let index = Value::Number(Numbers::int(evaluator.texture_index(&texture) as i64));
    let float2 = NumType {
        kind: Kind::Float,
        shape: Shape::Vector(2),
    };
    let int2 = float2.with_kind(Kind::Int);
    // MDL before 1.4 has no `uv_tile`: the tile (0, 0), a single image.
    let uv_tile = parameter("uv_tile").or(Some(Value::Number(Numbers {
        ty: int2,
        values: vec![0.0, 0.0],
    })));
    let (function, operands): (&'static str, Vec<(Option<Value>, NumType)>) = match name {
        "lookup_float" | "lookup_float2" | "lookup_float3" | "lookup_float4" | "lookup_color" => {
            let function = match name {
                "lookup_float" => "texture_lookup_float",
                "lookup_float2" => "texture_lookup_float2",
                "lookup_float4" => "texture_lookup_float4",
                _ => "texture_lookup_float3",
            };
            let operands = vec![
                (Some(index), NumType::INT),
                (parameter("coord"), float2),
                (parameter("wrap_u"), NumType::INT),
                (parameter("wrap_v"), NumType::INT),
                (parameter("crop_u"), float2),
                (parameter("crop_v"), float2),
            ];
            (function, operands)
        }
        "texel_float" | "texel_float2" | "texel_float3" | "texel_float4" | "texel_color" => {
            let function = match name {
                "texel_float" => "texture_texel_float",
                "texel_float2" => "texture_texel_float2",
                "texel_float4" => "texture_texel_float4",
                _ => "texture_texel_float3",
            };
            (
                function,
                vec![
                    (Some(index), NumType::INT),
                    (parameter("coord"), int2),
                    (uv_tile, int2),
                ],
            )
        }
        "width" => (
            "texture_width",
            vec![(Some(index), NumType::INT), (uv_tile, int2)],
        ),
        "height" => (
            "texture_height",
            vec![(Some(index), NumType::INT), (uv_tile, int2)],
        ),
        _ => {
            return Err(evaluator.fail_at(
                frame,
                id,
                format!("`tex::{name}` is not compiled for the preview"),
            ));
        }
    };
    let mut typed = Vec::new();
    for (value, operand_type) in operands {
        let value = value.ok_or_else(|| evaluator.fail_at(frame, id, "an argument is missing"))?;
        let code = value.code().ok_or_else(|| {
            evaluator.fail_at(frame, id, "an argument of a texture lookup is not a number")
        })?;
        typed.push(code.converted(operand_type));
    }
    // The value is the shader's to compute, from the texture's texels.
    let returns = match ty.shape {
        Shape::Color => NumType::FLOAT3,
        _ => ty,
    };
    Ok(Value::Dynamic(Box::new(Dynamic {
        code: Typed {
            code: Code::Call {
                function,
                arguments: typed,
            },
            ty: returns,
        }
        .converted(ty)
        .code,
        ty,
        at_defaults: None,
    })))
}
