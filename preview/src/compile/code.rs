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
    /// A number stored in a variable of a generated function, or in a
    /// struct or array there.
    Place(Place),
    /// A component or column of a vector or matrix at an index known only
    /// when the shader runs.
    Element {
        object: Box<Typed>,
        index: Box<Typed>,
    },
}

/// Where a value lives in generated code: a variable, a constant of the
/// module or a call's result, and the fields and elements below it.
#[derive(Clone, Debug, PartialEq)]
pub struct Place {
    pub root: Root,
    pub steps: Vec<Step>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Root {
    /// A variable, parameter or module constant, by its WGSL name.
    Named(String),
    /// The result of a call, written once as a `let`.
    Invocation(Rc<Invocation>),
}

#[derive(Clone, Debug, PartialEq)]
pub enum Step {
    /// A struct's field, by its MDL name.
    Field(String),
    /// A vector's component.
    Component(u8),
    Index(Box<Typed>),
}

impl Place {
    pub fn named(name: impl Into<String>) -> Place {
        Place {
            root: Root::Named(name.into()),
            steps: Vec::new(),
        }
    }

    pub fn invocation(invocation: Invocation) -> Place {
        Place {
            root: Root::Invocation(Rc::new(invocation)),
            steps: Vec::new(),
        }
    }

    pub fn then(&self, step: Step) -> Place {
        let mut place = self.clone();
        place.steps.push(step);
        place
    }

    /// The place this one is a field or element of, and the step to it.
    pub fn split_last(&self) -> Option<(Place, &Step)> {
        let (last, parent) = self.steps.split_last()?;
        Some((
            Place {
                root: self.root.clone(),
                steps: parent.to_vec(),
            },
            last,
        ))
    }

    pub fn wgsl(&self, lets: &mut Lets) -> String {
        let mut text = match &self.root {
            Root::Named(name) => name.clone(),
            Root::Invocation(invocation) => lets.invocation(invocation),
        };
        for step in &self.steps {
            match step {
                Step::Field(name) => text.push_str(&format!(".{}", field_name(name))),
                Step::Component(index) => {
                    text.push('.');
                    text.push_str(["x", "y", "z", "w"][*index as usize]);
                }
                Step::Index(index) => text.push_str(&format!("[{}]", index.wgsl(lets))),
            }
        }
        text
    }
}

/// The WGSL name of an MDL struct field: prefixed, so that no field name
/// is a WGSL keyword.
pub fn field_name(name: &str) -> String {
    format!("f_{name}")
}

/// A call of a generated function: the shading state is passed first.
#[derive(Clone, Debug, PartialEq)]
pub struct Invocation {
    pub function: String,
    pub arguments: Vec<Operand>,
}

impl Invocation {
    fn wgsl(&self, lets: &mut Lets) -> String {
        let mut arguments = vec!["state".to_string()];
        arguments.extend(self.arguments.iter().map(|a| a.wgsl(lets)));
        format!("{}({})", self.function, arguments.join(", "))
    }
}

/// A value of generated code of any WGSL type: a number, or a struct or
/// array stored somewhere or built from its parts.
#[derive(Clone, Debug, PartialEq)]
pub enum Operand {
    Number(Typed),
    Place(Place),
    Construct { ty: String, parts: Vec<Operand> },
}

impl Operand {
    pub fn wgsl(&self, lets: &mut Lets) -> String {
        match self {
            Operand::Number(typed) => typed.wgsl(lets),
            Operand::Place(place) => place.wgsl(lets),
            Operand::Construct { ty, parts } => {
                let parts: Vec<String> = parts.iter().map(|p| p.wgsl(lets)).collect();
                format!("{ty}({})", parts.join(", "))
            }
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Typed {
    pub code: Code,
    pub ty: NumType,
}

impl Typed {
    /// The expression shared by every use of the result: written once, as
    /// a `let`, where it is more than a constant, a parameter, a state
    /// field or a place. Code that reads an operand twice (a component
    /// after another, `x - y * trunc(x / y)`) takes it so, and does not
    /// compute it twice.
    pub fn shared(self) -> Typed {
        match self.code {
            Code::Shared(_)
            | Code::Constant(_)
            | Code::Parameter(_)
            | Code::State(_)
            | Code::Place(_) => self,
            _ => Typed {
                ty: self.ty,
                code: Code::Shared(Rc::new(self)),
            },
        }
    }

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
        let mut next_name = 0;
        let mut lets = Lets::new(&mut next_name);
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
    pub fn wgsl(&self, lets: &mut Lets) -> String {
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
                if let Some(name) = lets.names.get(&key.cast()) {
                    return name.clone();
                }
                // Trivial values are cheaper written again than named.
                if matches!(
                    shared.code,
                    Code::Constant(_) | Code::Parameter(_) | Code::State(_) | Code::Place(_)
                ) {
                    return shared.wgsl(lets);
                }
                let value = shared.wgsl(lets);
                let name = lets.name(value);
                lets.names.insert(key.cast(), name.clone());
                name
            }
            Code::Place(place) => place.wgsl(lets),
            Code::Element { object, index } => {
                format!("{}[{}]", object.wgsl(lets), index.wgsl(lets))
            }
        }
    }
}

/// The `let`s written before one statement (or a function's `return`),
/// by the shared value or call they name; names are numbered through the
/// whole function.
pub struct Lets<'n> {
    names: HashMap<*const (), String>,
    pub lines: Vec<String>,
    next_name: &'n mut usize,
}

impl<'n> Lets<'n> {
    pub fn new(next_name: &'n mut usize) -> Self {
        Lets {
            names: HashMap::new(),
            lines: Vec::new(),
            next_name,
        }
    }

    /// A new `let` of this value; its name.
    fn name(&mut self, value: String) -> String {
        let name = format!("v{}", *self.next_name);
        *self.next_name += 1;
        self.lines.push(format!("let {name} = {value};"));
        name
    }

    /// The name of a call's result, the call written once.
    fn invocation(&mut self, invocation: &Rc<Invocation>) -> String {
        let key = Rc::as_ptr(invocation).cast::<()>();
        if let Some(name) = self.names.get(&key) {
            return name.clone();
        }
        let value = invocation.wgsl(self);
        let name = self.name(value);
        self.names.insert(key, name.clone());
        name
    }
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
