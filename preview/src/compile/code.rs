//! The intermediate form between the analysis' typed IR and WGSL: typed
//! expressions over the shading state and the parameter buffer, built by
//! the evaluator for the inputs that vary, and written out as the WGSL
//! body of a function of the shading state (`docs/preview.md`).

use std::collections::HashMap;
use std::rc::Rc;

use super::value::{Kind, Numbers, Shape};

/// The type of a number: element kind and shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NumType {
    pub kind: Kind,
    pub shape: Shape,
}

impl NumType {
    pub const BOOL: NumType = NumType::scalar(Kind::Bool);
    pub const INT: NumType = NumType::scalar(Kind::Int);
    pub const FLOAT: NumType = NumType::scalar(Kind::Float);
    pub const FLOAT3: NumType = NumType {
        kind: Kind::Float,
        shape: Shape::Vector(3),
    };
    pub const COLOR: NumType = NumType {
        kind: Kind::Float,
        shape: Shape::Color,
    };

    pub const fn scalar(kind: Kind) -> NumType {
        NumType {
            kind,
            shape: Shape::Scalar,
        }
    }

    /// The same shape with another element kind.
    pub fn with_kind(self, kind: Kind) -> NumType {
        NumType {
            kind,
            shape: self.shape,
        }
    }

    pub fn wgsl(self) -> String {
        let element = match self.kind {
            Kind::Bool => "bool",
            Kind::Int => "i32",
            Kind::Float => "f32",
        };
        match self.shape {
            Shape::Scalar => element.to_string(),
            Shape::Vector(n) => format!("vec{n}<{element}>"),
            Shape::Color => format!("vec3<{element}>"),
            Shape::Matrix(columns, rows) => format!("mat{columns}x{rows}<f32>"),
        }
    }
}

/// What the shading state offers (section 19), as the preview's
/// `ShadingState` holds it, in world space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StateField {
    Position,
    Normal,
    GeometryNormal,
    TextureCoordinate,
    TextureTangentU,
    TextureTangentV,
}

impl StateField {
    fn wgsl(self) -> &'static str {
        match self {
            StateField::Position => "state.position",
            StateField::Normal => "state.normal",
            StateField::GeometryNormal => "state.geometry_normal",
            StateField::TextureCoordinate => "state.texture_coordinate",
            StateField::TextureTangentU => "state.texture_tangent_u",
            StateField::TextureTangentV => "state.texture_tangent_v",
        }
    }
}

/// A typed expression of the intermediate form.
#[derive(Clone, Debug, PartialEq)]
pub enum Code {
    Constant(Numbers),
    /// The parameter of that index in the buffer, read as the
    /// expression's type.
    Parameter(usize),
    State(StateField),
    Unary {
        op: &'static str,
        operand: Box<Typed>,
    },
    Binary {
        op: &'static str,
        left: Box<Typed>,
        right: Box<Typed>,
    },
    /// A WGSL built-in or a function of the prelude.
    Call {
        function: &'static str,
        arguments: Vec<Typed>,
    },
    /// The expression's type built from components, or converted from
    /// one value.
    Construct(Vec<Typed>),
    Select {
        condition: Box<Typed>,
        then: Box<Typed>,
        otherwise: Box<Typed>,
    },
    Component {
        object: Box<Typed>,
        index: u8,
    },
    /// A value that several expressions use (a local's): written once, as
    /// a `let` of the function.
    Shared(Rc<Typed>),
}

#[derive(Clone, Debug, PartialEq)]
pub struct Typed {
    pub code: Code,
    pub ty: NumType,
}

impl Typed {
    pub fn constant(numbers: Numbers) -> Typed {
        Typed {
            ty: numbers.ty,
            code: Code::Constant(numbers),
        }
    }

    /// This expression converted to `ty`, where the types differ.
    pub fn converted(self, ty: NumType) -> Typed {
        if self.ty == ty
            || (self.ty.kind == ty.kind
                && matches!(
                    (self.ty.shape, ty.shape),
                    (Shape::Color, Shape::Vector(3)) | (Shape::Vector(3), Shape::Color)
                ))
        {
            return Typed { ty, ..self };
        }
        if let Code::Constant(numbers) = &self.code
            && let Some(converted) = numbers.convert(ty)
        {
            return Typed::constant(converted);
        }
        // WGSL fills a vector only from a scalar of its element type.
        if self.ty.shape == Shape::Scalar && ty.shape != Shape::Scalar && self.ty.kind != ty.kind {
            return self.converted(NumType::scalar(ty.kind)).converted(ty);
        }
        Typed {
            code: Code::Construct(vec![self]),
            ty,
        }
    }

    /// The WGSL body of a function returning this expression: its shared
    /// values as `let`s, then the `return`.
    pub fn function_body(&self) -> String {
        let mut lets = Lets::default();
        // A shared value at the top is used once, here.
        let root = match &self.code {
            Code::Shared(shared) => shared.as_ref(),
            _ => self,
        };
        let value = root.wgsl(&mut lets);
        let mut body = String::new();
        for line in lets.lines {
            body.push_str(&line);
            body.push('\n');
        }
        body.push_str(&format!("return {value};"));
        body
    }

    /// The WGSL expression, its shared values named in `lets`.
    fn wgsl(&self, lets: &mut Lets) -> String {
        match &self.code {
            Code::Constant(numbers) => constant_wgsl(numbers, self.ty),
            Code::Parameter(index) => {
                let number = format!("params[{index}].x");
                match (self.ty.kind, self.ty.shape) {
                    (Kind::Float, Shape::Scalar) => number,
                    (Kind::Float, Shape::Color | Shape::Vector(3)) => {
                        format!("params[{index}].xyz")
                    }
                    (Kind::Int, Shape::Scalar) => format!("i32({number})"),
                    (Kind::Bool, Shape::Scalar) => format!("({number} != 0.0)"),
                    _ => format!("{}({number})", self.ty.wgsl()),
                }
            }
            Code::State(field) => {
                let read = field.wgsl();
                match self.ty.shape {
                    Shape::Vector(2) => format!("{read}.xy"),
                    _ => read.to_string(),
                }
            }
            Code::Unary { op, operand } => format!("({op}{})", operand.wgsl(lets)),
            Code::Binary { op, left, right } => {
                let (l, r) = (left.wgsl(lets), right.wgsl(lets));
                let vector = left.ty.shape != Shape::Scalar;
                match *op {
                    "==" if vector => format!("all({l} == {r})"),
                    "!=" if vector => format!("any({l} != {r})"),
                    _ => format!("({l} {op} {r})"),
                }
            }
            Code::Call {
                function,
                arguments,
            } => {
                let arguments: Vec<String> = arguments.iter().map(|a| a.wgsl(lets)).collect();
                format!("{function}({})", arguments.join(", "))
            }
            Code::Construct(arguments) => {
                let arguments: Vec<String> = arguments.iter().map(|a| a.wgsl(lets)).collect();
                format!("{}({})", self.ty.wgsl(), arguments.join(", "))
            }
            Code::Select {
                condition,
                then,
                otherwise,
            } => {
                let otherwise = otherwise.wgsl(lets);
                let then = then.wgsl(lets);
                let condition = condition.wgsl(lets);
                format!("select({otherwise}, {then}, {condition})")
            }
            Code::Component { object, index } => {
                let name = ["x", "y", "z", "w"][*index as usize];
                format!("{}.{name}", object.wgsl(lets))
            }
            Code::Shared(shared) => {
                let key = Rc::as_ptr(shared);
                if let Some(name) = lets.names.get(&key) {
                    return name.clone();
                }
                // Trivial values are cheaper written again than named.
                if matches!(
                    shared.code,
                    Code::Constant(_) | Code::Parameter(_) | Code::State(_)
                ) {
                    return shared.wgsl(lets);
                }
                let value = shared.wgsl(lets);
                let name = format!("v{}", lets.names.len());
                lets.lines.push(format!("let {name} = {value};"));
                lets.names.insert(key, name.clone());
                name
            }
        }
    }
}

/// The `let`s of a function body, by the shared value they name.
#[derive(Default)]
struct Lets {
    names: HashMap<*const Typed, String>,
    lines: Vec<String>,
}

fn constant_wgsl(numbers: &Numbers, ty: NumType) -> String {
    let element = |v: f64| match ty.kind {
        Kind::Bool => (v != 0.0).to_string(),
        Kind::Int => format!("{}i", v as i64),
        Kind::Float => float_literal(v as f32),
    };
    if ty.shape == Shape::Scalar {
        return element(numbers.values.first().copied().unwrap_or(0.0));
    }
    let components: Vec<String> = numbers.values.iter().map(|v| element(*v)).collect();
    format!("{}({})", ty.wgsl(), components.join(", "))
}

/// An `f32` as a WGSL literal; non-finite values (which WGSL cannot
/// write) are the largest finite ones, and NaN zero.
pub fn float_literal(v: f32) -> String {
    let v = if v.is_nan() {
        0.0
    } else {
        v.clamp(f32::MIN, f32::MAX)
    };
    let text = format!("{v:?}");
    if text.contains(['.', 'e', 'E']) {
        text
    } else {
        format!("{text}.0")
    }
}
