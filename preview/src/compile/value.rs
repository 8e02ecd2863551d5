//! What the compiler computes for an MDL expression: a value known when
//! the material is compiled (numbers, strings, enum values, structs,
//! arrays, distribution functions), or a value of the shading state or of
//! the material's parameters, known only when the shader runs: code of the
//! intermediate form (`code.rs`), with its value at the parameters'
//! defaults where that is known (it is where no state is read).

use mdl_analysis::types::ItemRef;

use super::code::{Code, NumType};

/// The element kind of a number: `double` computes as `float` (the
/// renderer is `f32`), `color` is a float vector of 3.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Bool,
    Int,
    Float,
}

/// The shape of a number: a scalar, a vector, a colour or a matrix of
/// columns by rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    Scalar,
    Vector(u8),
    Color,
    Matrix(u8, u8),
}

impl Shape {
    pub fn len(self) -> usize {
        match self {
            Shape::Scalar => 1,
            Shape::Vector(n) => n as usize,
            Shape::Color => 3,
            Shape::Matrix(columns, rows) => columns as usize * rows as usize,
        }
    }
}

/// A known number of any numeric type: its components in order (a
/// matrix's column by column), each as `f64`, which holds every `int` and
/// `float` exactly.
#[derive(Clone, Debug, PartialEq)]
pub struct Numbers {
    pub ty: NumType,
    pub values: Vec<f64>,
}

impl Numbers {
    pub fn float(value: f64) -> Numbers {
        Numbers {
            ty: NumType::FLOAT,
            values: vec![value],
        }
    }

    pub fn int(value: i64) -> Numbers {
        Numbers {
            ty: NumType::INT,
            values: vec![value as f64],
        }
    }

    pub fn bool(value: bool) -> Numbers {
        Numbers {
            ty: NumType::BOOL,
            values: vec![f64::from(u8::from(value))],
        }
    }

    pub fn color(rgb: [f64; 3]) -> Numbers {
        Numbers {
            ty: NumType::COLOR,
            values: rgb.to_vec(),
        }
    }

    /// The value converted to `ty` (6.2): a scalar fills every component;
    /// an `int` conversion truncates and a `bool` one tests for non-zero.
    pub fn convert(&self, ty: NumType) -> Option<Numbers> {
        let values: Vec<f64> = if self.values.len() == ty.shape.len() {
            self.values.clone()
        } else if self.values.len() == 1 {
            vec![self.values[0]; ty.shape.len()]
        } else {
            return None;
        };
        let values = values
            .into_iter()
            .map(|v| match ty.kind {
                Kind::Bool => f64::from(u8::from(v != 0.0)),
                Kind::Int => (v.trunc() as i64 as i32) as f64,
                Kind::Float => v as f32 as f64,
            })
            .collect();
        Some(Numbers { ty, values })
    }

    pub fn as_bool(&self) -> Option<bool> {
        (self.values.len() == 1).then(|| self.values[0] != 0.0)
    }

    pub fn as_f64(&self) -> Option<f64> {
        (self.values.len() == 1).then(|| self.values[0])
    }

    /// As a colour: a scalar is a grey.
    pub fn rgb(&self) -> Option<[f64; 3]> {
        match self.values.as_slice() {
            [v] => Some([*v; 3]),
            [r, g, b] => Some([*r, *g, *b]),
            _ => None,
        }
    }
}

/// A number known only when the shader runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Dynamic {
    pub code: Code,
    pub ty: NumType,
    /// The value with every parameter at its default, where no state is
    /// read: what a place that needs a constant (a scatter mode, an array
    /// size, a condition between distribution functions) takes.
    pub at_defaults: Option<Numbers>,
}

impl Dynamic {
    /// The value converted to `ty` (6.2), in the code and at the
    /// defaults.
    pub fn converted(self, ty: NumType) -> Dynamic {
        if self.ty == ty {
            return self;
        }
        Dynamic {
            at_defaults: self.at_defaults.as_ref().and_then(|n| n.convert(ty)),
            code: super::code::Typed {
                code: self.code,
                ty: self.ty,
            }
            .converted(ty)
            .code,
            ty,
        }
    }
}

/// A value of the compiler.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Number(Numbers),
    Dynamic(Box<Dynamic>),
    String(String),
    /// A value of a user-defined enum type (section 9); an enum parameter
    /// is an `int` dynamic.
    Enum {
        ty: Option<ItemRef>,
        value: i32,
    },
    /// A struct: user-defined (`ty` its declaration), or one of the
    /// material's (`material`, `material_surface`, ... by name).
    Struct {
        ty: StructType,
        fields: Vec<(String, Value)>,
    },
    Array(Vec<Value>),
    /// A BSDF, EDF or VDF as the material model's JSON form (`kind` and
    /// its inputs).
    Distribution(serde_json::Value),
    /// A light profile or BSDF measurement: the resource's path as
    /// written, or `None` for an invalid one.
    Resource(Option<String>),
    /// A `texture_2d`: its file (the canonical path of a search root) and
    /// gamma mode, or `None` for an invalid texture (20.3).
    Texture(Option<crate::material::TextureFile>),
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum StructType {
    User(ItemRef),
    Builtin(&'static str),
}

impl Value {
    /// A number, known or dynamic, or an enum value (as `int`), as code
    /// of the intermediate form of its own type; `None` for other values.
    pub fn code(&self) -> Option<super::code::Typed> {
        use super::code::Typed;
        match self {
            Value::Number(numbers) => Some(Typed::constant(numbers.clone())),
            Value::Dynamic(dynamic) => Some(Typed {
                code: dynamic.code.clone(),
                ty: dynamic.ty,
            }),
            Value::Enum { value, .. } => Some(Typed::constant(Numbers::int(i64::from(*value)))),
            _ => None,
        }
    }

    pub fn number(&self) -> Option<&Numbers> {
        match self {
            Value::Number(numbers) => Some(numbers),
            _ => None,
        }
    }

    /// The type of a number, known or dynamic.
    pub fn num_type(&self) -> Option<NumType> {
        match self {
            Value::Number(numbers) => Some(numbers.ty),
            Value::Dynamic(dynamic) => Some(dynamic.ty),
            _ => None,
        }
    }

    /// A number converted to `ty` (6.2), an enum value to `int`; other
    /// values as they are. The value itself where it does not convert.
    pub fn converted(self, ty: NumType) -> Result<Value, Value> {
        match self {
            Value::Number(numbers) => match numbers.convert(ty) {
                Some(converted) => Ok(Value::Number(converted)),
                None => Err(Value::Number(numbers)),
            },
            Value::Dynamic(dynamic) => Ok(Value::Dynamic(Box::new(dynamic.converted(ty)))),
            Value::Enum { value, .. } if ty.kind == Kind::Int => {
                Ok(Value::Number(Numbers::int(i64::from(value))))
            }
            other => Ok(other),
        }
    }

    pub fn field(&self, name: &str) -> Option<&Value> {
        match self {
            Value::Struct { fields, .. } => fields
                .iter()
                .find(|(field, _)| field == name)
                .map(|(_, value)| value),
            _ => None,
        }
    }

    /// A short description for messages.
    pub fn describe(&self) -> &'static str {
        match self {
            Value::Number(_) => "a number",
            Value::Dynamic(_) => "a value of the shading state or the parameters",
            Value::String(_) => "a string",
            Value::Enum { .. } => "an enum value",
            Value::Struct { .. } => "a struct",
            Value::Array(_) => "an array",
            Value::Distribution(_) => "a distribution function",
            Value::Resource(_) => "a resource",
            Value::Texture(_) => "a texture",
        }
    }
}
