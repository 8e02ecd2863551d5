//! The values of constant expressions (section 6.5): literals, the
//! built-in operators, constructors of scalars, vectors and colors, vector
//! components, the conditional operator, global constants and enum values
//! (of any module), and calls of the standard math functions (section
//! 20.2). Array sizes, case labels and enum values need the integer ones;
//! the IDE shows the others.
//!
//! Matrices (6.9.1), arrays (7.1, 7.2) and structs (8.1) are values too:
//! their constructors with positional arguments, array and matrix
//! subscripts (7.4, 6.9.3) and struct fields (8.2). Calls that leave struct
//! fields to their defaults, and named arguments, are "not known".

use crate::syntax::{NodeExt, field, kind};
use std::collections::HashSet;
use std::fmt;
use std::ops::Range;

use tree_sitter::Node;

use super::resolve::Definition;
use super::signatures::describe_type;
use super::{ItemKind, SyntaxContext, item_name_syntax, item_syntax, module_items};
use crate::db::Db;
use crate::input::{SourceFile, Workspace};
use crate::modules::{StdModule, standard_module};
use crate::types::{ArraySize, ItemRef, Scalar, Type};

/// A constant's value. Vectors hold scalars of one kind.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstValue {
    Bool(bool),
    Int(i32),
    Float(f32),
    Double(f64),
    String(String),
    Vector(Vec<ConstValue>),
    /// Columns, each a `Vector` of the rows' elements.
    Matrix(Vec<ConstValue>),
    Color([f32; 3]),
    /// The element type as MDL writes it, and the elements.
    Array {
        element: String,
        values: Vec<ConstValue>,
    },
    /// The struct type's name and its fields in order.
    Struct {
        name: String,
        fields: Vec<(String, ConstValue)>,
    },
}

/// Where a constant expression in the evaluated file divides by zero.
pub type DivisionByZero = Range<usize>;

/// The value of the constant expression `node`, read in its context;
/// `Ok(None)` where it is not constant or its value is not modelled, `Err`
/// at the divisor of a division by zero in that syntax.
pub fn evaluate(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    node: Node,
) -> Result<Option<ConstValue>, DivisionByZero> {
    Evaluator::new(db, workspace).expression(context, node)
}

/// The value of a global constant or enum value, converted to its declared
/// type.
pub fn item_value(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    index: usize,
) -> Option<ConstValue> {
    Evaluator::new(db, workspace).item(file, index)
}

/// Whether `file` is the standard module `math`, whose functions are
/// allowed in constant expressions.
pub fn is_standard_math(db: &dyn Db, workspace: Workspace, file: SourceFile) -> bool {
    standard_module(db, workspace, file) == Some(StdModule::Math)
}

struct Evaluator<'a> {
    db: &'a dyn Db,
    workspace: Workspace,
    /// The items being evaluated, so that a constant that (wrongly) names
    /// itself does not recurse forever.
    visiting: HashSet<(SourceFile, usize)>,
    /// How deeply the expressions being evaluated nest; past `MAX_DEPTH`
    /// the value is "not known" instead of a stack overflow.
    depth: usize,
}

const MAX_DEPTH: usize = 200;

impl<'a> Evaluator<'a> {
    fn new(db: &'a dyn Db, workspace: Workspace) -> Self {
        Evaluator {
            db,
            workspace,
            visiting: HashSet::new(),
            depth: 0,
        }
    }

    fn expression(
        &mut self,
        context: SyntaxContext<'_>,
        node: Node,
    ) -> Result<Option<ConstValue>, DivisionByZero> {
        if self.depth > MAX_DEPTH {
            return Ok(None);
        }
        self.depth += 1;
        let value = self.expression_value(context, node);
        self.depth -= 1;
        value
    }

    fn expression_value(
        &mut self,
        context: SyntaxContext<'_>,
        node: Node,
    ) -> Result<Option<ConstValue>, DivisionByZero> {
        Ok(match node.node_kind() {
            kind::INTEGER_LITERAL
            | kind::FLOAT_LITERAL
            | kind::BOOLEAN_LITERAL
            | kind::STRING_LITERAL
            | kind::CONCATENATED_STRING => literal(node, context.text),
            kind::PARENTHESIZED_EXPRESSION => match node.named_child(0) {
                Some(inner) => return self.expression(context, inner),
                None => None,
            },
            kind::UNARY_EXPRESSION => {
                let Some(argument) = node.field(field::ARGUMENT) else {
                    return Ok(None);
                };
                let operator = operator_text(node, context.text);
                self.expression(context, argument)?
                    .and_then(|value| unary(operator, value))
            }
            kind::BINARY_EXPRESSION => {
                let (Some(left), Some(right)) = (node.field(field::LEFT), node.field(field::RIGHT))
                else {
                    return Ok(None);
                };
                let operator = operator_text(node, context.text);
                let (a, b) = (
                    self.expression(context, left)?,
                    self.expression(context, right)?,
                );
                if matches!(operator, "/" | "%") && b.as_ref().is_some_and(has_zero) {
                    return Err(right.byte_range());
                }
                match (a, b) {
                    (Some(a), Some(b)) => binary(operator, a, b),
                    _ => None,
                }
            }
            kind::CONDITIONAL_EXPRESSION => {
                let (Some(condition), Some(consequence), Some(alternative)) = (
                    node.field(field::CONDITION),
                    node.field(field::CONSEQUENCE),
                    node.field(field::ALTERNATIVE),
                ) else {
                    return Ok(None);
                };
                let condition = self.expression(context, condition)?;
                let consequence = self.expression(context, consequence)?;
                let alternative = self.expression(context, alternative)?;
                match condition {
                    Some(ConstValue::Bool(true)) => consequence,
                    Some(ConstValue::Bool(false)) => alternative,
                    _ => None,
                }
            }
            kind::MEMBER_EXPRESSION => {
                let (Some(object), Some(member)) =
                    (node.field(field::OBJECT), node.field(field::MEMBER))
                else {
                    return Ok(None);
                };
                let member = &context.text[member.byte_range()];
                self.expression(context, object)?
                    .and_then(|value| component(value, member))
            }
            kind::IDENTIFIER | kind::QUALIFIED_NAME => {
                match context
                    .names
                    .reference_at(&node.byte_range())
                    .map(|r| &r.resolution)
                {
                    Some(Ok(Definition::Item { file, index })) => self.item(*file, *index),
                    _ => None,
                }
            }
            kind::SUBSCRIPT_EXPRESSION => {
                let (Some(object), Some(index)) =
                    (node.field(field::OBJECT), node.field(field::INDEX))
                else {
                    return Ok(None);
                };
                let object = self.expression(context, object)?;
                let index = self.expression(context, index)?;
                match (object, index.as_ref().and_then(ConstValue::as_int)) {
                    (Some(object), Some(index)) => subscript(object, index),
                    _ => None,
                }
            }
            kind::CALL_EXPRESSION => return self.call(context, node),
            _ => None,
        })
    }

    fn call(
        &mut self,
        context: SyntaxContext<'_>,
        node: Node,
    ) -> Result<Option<ConstValue>, DivisionByZero> {
        let (Some(function), Some(arguments)) =
            (node.field(field::FUNCTION), node.field(field::ARGUMENTS))
        else {
            return Ok(None);
        };
        let mut cursor = arguments.walk();
        let argument_nodes: Vec<Node> = arguments.named_children(&mut cursor).collect();
        let mut values = Vec::with_capacity(argument_nodes.len());
        let mut all_known = true;
        for argument in argument_nodes {
            // Named arguments are not evaluated: which parameter each one
            // sets is the overload resolution's business.
            if argument.node_kind() == kind::NAMED_ARGUMENT {
                all_known = false;
                continue;
            }
            match self.expression(context, argument)? {
                Some(value) => values.push(value),
                None => all_known = false,
            }
        }
        if !all_known {
            return Ok(None);
        }
        let text = context.text;
        Ok(match function.node_kind() {
            kind::BUILTIN_TYPE => {
                Type::builtin(&text[function.byte_range()]).and_then(|ty| construct(&ty, values))
            }
            kind::ARRAY_TYPE => self.array(context, function, values),
            kind::IDENTIFIER | kind::QUALIFIED_NAME => {
                match context
                    .names
                    .reference_at(&function.byte_range())
                    .map(|r| &r.resolution)
                {
                    Some(Ok(Definition::Item { file, index }))
                        if is_standard_math(self.db, self.workspace, *file) =>
                    {
                        let items = &module_items(self.db, *file).items;
                        items
                            .get(*index)
                            .filter(|item| item.kind == ItemKind::Function)
                            .and_then(|item| math_function(&item.name, values))
                    }
                    Some(Ok(Definition::Item { file, index })) => self.struct_value(
                        ItemRef {
                            file: *file,
                            index: *index,
                        },
                        values,
                    ),
                    _ => None,
                }
            }
            _ => None,
        })
    }

    /// `T[](...)` or `T[n](...)` (sections 7.1, 7.2); `T[n]()` default
    /// constructs its elements.
    fn array(
        &mut self,
        context: SyntaxContext<'_>,
        array_type: Node,
        values: Vec<ConstValue>,
    ) -> Option<ConstValue> {
        let element = array_type.field(field::ELEMENT)?;
        let element_type = self.declared_type(context, element);
        if element_type == Type::Unknown {
            return None;
        }
        let size = match array_type.field(field::SIZE) {
            None => None,
            Some(size) => match self.expression(context, size).ok().flatten()?.as_int()? {
                n if n < 0 => return None,
                n => Some(usize::try_from(n).ok()?),
            },
        };
        let values = match (size, values.len()) {
            (Some(n), 0) => vec![construct(&element_type, Vec::new())?; n],
            (Some(n), given) if n != given => return None,
            _ => values
                .into_iter()
                .map(|value| match &element_type {
                    Type::Struct(_) | Type::Enum(_) | Type::Array(..) => Some(value),
                    ty => convert(ty, value),
                })
                .collect::<Option<Vec<_>>>()?,
        };
        Some(ConstValue::Array {
            element: describe_type(self.db, &element_type),
            values,
        })
    }

    /// What a constant's type syntax says about its value, without
    /// evaluating array sizes or typedefs: those may name the constant
    /// being evaluated, and a plain lowering would then recurse unguarded.
    fn declared_type(&self, context: SyntaxContext<'_>, ty: Node) -> Type {
        match ty.node_kind() {
            kind::BUILTIN_TYPE => {
                Type::builtin(&context.text[ty.byte_range()]).unwrap_or(Type::Unknown)
            }
            kind::ARRAY_TYPE => Type::Array(Box::new(Type::Unknown), ArraySize::Unknown),
            kind::TYPE_IDENTIFIER | kind::QUALIFIED_TYPE => match context
                .names
                .reference_at(&ty.byte_range())
                .map(|r| &r.resolution)
            {
                Some(Ok(Definition::Item { file, index })) => {
                    let item = ItemRef {
                        file: *file,
                        index: *index,
                    };
                    match module_items(self.db, *file)
                        .items
                        .get(*index)
                        .map(|i| i.kind)
                    {
                        Some(ItemKind::Struct) => Type::Struct(item),
                        Some(ItemKind::Enum) => Type::Enum(item),
                        _ => Type::Unknown,
                    }
                }
                _ => Type::Unknown,
            },
            _ => Type::Unknown,
        }
    }

    /// A struct constructed from a value for each field, in order (8.1).
    fn struct_value(&mut self, item: ItemRef, values: Vec<ConstValue>) -> Option<ConstValue> {
        let declaration = module_items(self.db, item.file).items.get(item.index)?;
        if declaration.kind != ItemKind::Struct {
            return None;
        }
        // The fields are read here rather than through `struct_fields`, whose
        // array sizes may name the constant being evaluated.
        let (struct_context, node) =
            item_syntax(self.db, self.workspace, item, kind::STRUCT_DECLARATION)?;
        let body = node.field(field::BODY)?;
        let mut cursor = body.walk();
        let fields: Vec<(String, Type)> = body
            .named_children(&mut cursor)
            .filter(|n| n.node_kind() == kind::FIELD_DECLARATION)
            .map(|field| {
                let name = field.field(field::NAME).map_or(String::new(), |n| {
                    struct_context.text[n.byte_range()].to_string()
                });
                let ty = field
                    .field(field::TYPE)
                    .map_or(Type::Unknown, |ty| self.declared_type(struct_context, ty));
                (name, ty)
            })
            .collect();
        if fields.len() != values.len() {
            return None;
        }
        let fields = fields
            .into_iter()
            .zip(values)
            .map(|((name, ty), value)| {
                let value = match ty {
                    Type::Scalar(_) | Type::Vector(..) | Type::Matrix(..) | Type::Color => {
                        convert(&ty, value)?
                    }
                    _ => value,
                };
                Some((name, value))
            })
            .collect::<Option<Vec<_>>>()?;
        Some(ConstValue::Struct {
            name: declaration.name.clone(),
            fields,
        })
    }

    fn item(&mut self, file: SourceFile, index: usize) -> Option<ConstValue> {
        if !self.visiting.insert((file, index)) {
            return None;
        }
        let value = self.item_uncached(file, index);
        self.visiting.remove(&(file, index));
        value
    }

    fn item_uncached(&mut self, file: SourceFile, index: usize) -> Option<ConstValue> {
        let items = &module_items(self.db, file).items;
        let item = items.get(index)?;
        if standard_module(self.db, self.workspace, file)
            .is_some_and(|module| module.constant_is_implementation_defined(&item.name))
        {
            return None;
        }
        let (context, name) = item_name_syntax(self.db, self.workspace, ItemRef { file, index })?;
        let declarator = name.parent()?;
        match item.kind {
            ItemKind::Constant => {
                let declared = declarator
                    .parent()
                    .and_then(|declaration| declaration.field(field::TYPE))
                    .map_or(Type::Unknown, |ty| self.declared_type(context, ty));
                if let Some(value) = declarator.field(field::VALUE) {
                    let value = self.expression(context, value).ok().flatten()?;
                    match declared {
                        Type::Struct(_) | Type::Enum(_) | Type::Array(..) | Type::Unknown => {
                            Some(value)
                        }
                        ty => convert(&ty, value),
                    }
                } else {
                    let arguments = declarator.field(field::ARGUMENTS)?;
                    let mut cursor = arguments.walk();
                    let mut values = Vec::new();
                    for argument in arguments.named_children(&mut cursor) {
                        values.push(self.expression(context, argument).ok().flatten()?);
                    }
                    match declared {
                        Type::Struct(item) => self.struct_value(item, values),
                        ty => construct(&ty, values),
                    }
                }
            }
            ItemKind::EnumValue => match declarator.field(field::VALUE) {
                Some(value) => match self.expression(context, value).ok().flatten()? {
                    ConstValue::Int(v) => Some(ConstValue::Int(v)),
                    other => convert(&Type::Scalar(Scalar::Int), other),
                },
                // Section 9: the first value is zero, each other one more
                // than its predecessor.
                None => match index.checked_sub(1).map(|previous| &items[previous]) {
                    Some(previous)
                        if previous.kind == ItemKind::EnumValue
                            && previous.parent == item.parent =>
                    {
                        match self.item(file, index - 1)? {
                            ConstValue::Int(v) => Some(ConstValue::Int(v.wrapping_add(1))),
                            _ => None,
                        }
                    }
                    _ => Some(ConstValue::Int(0)),
                },
            },
            _ => None,
        }
    }
}

impl ConstValue {
    /// The value as an integer, where it is an int or bool (or an enum
    /// value, which evaluates to its int).
    pub fn as_int(&self) -> Option<i64> {
        match self {
            ConstValue::Int(v) => Some(i64::from(*v)),
            ConstValue::Bool(b) => Some(i64::from(*b)),
            _ => None,
        }
    }
}

/// MDL syntax for the value, as hover shows it.
impl fmt::Display for ConstValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConstValue::Bool(b) => write!(f, "{b}"),
            ConstValue::Int(v) => write!(f, "{v}"),
            ConstValue::Float(v) => write!(f, "{}", single_text(*v)),
            ConstValue::Double(v) => write!(f, "{}", float_text(*v, "d")),
            ConstValue::String(s) => write!(f, "{s:?}"),
            ConstValue::Vector(elements) => {
                let kind = match elements.first() {
                    Some(ConstValue::Bool(_)) => "bool",
                    Some(ConstValue::Int(_)) => "int",
                    Some(ConstValue::Double(_)) => "double",
                    _ => "float",
                };
                write!(f, "{kind}{}(", elements.len())?;
                write_list(f, elements.iter().map(ToString::to_string))?;
                write!(f, ")")
            }
            ConstValue::Color(rgb) => {
                write!(f, "color(")?;
                write_list(f, rgb.iter().map(|c| single_text(*c)))?;
                write!(f, ")")
            }
            ConstValue::Matrix(columns) => {
                let rows = columns.first().map_or(0, |column| elements(column).len());
                let kind = match columns
                    .first()
                    .map(elements)
                    .and_then(|e| e.first().cloned())
                {
                    Some(ConstValue::Double(_)) => "double",
                    _ => "float",
                };
                write!(f, "{kind}{}x{rows}(", columns.len())?;
                write_list(f, columns.iter().map(ToString::to_string))?;
                write!(f, ")")
            }
            ConstValue::Array { element, values } => {
                write!(f, "{element}[](")?;
                write_list(f, values.iter().map(ToString::to_string))?;
                write!(f, ")")
            }
            ConstValue::Struct { name, fields } => {
                write!(f, "{name}(")?;
                write_list(f, fields.iter().map(|(_, value)| value.to_string()))?;
                write!(f, ")")
            }
        }
    }
}

fn write_list(f: &mut fmt::Formatter<'_>, items: impl Iterator<Item = String>) -> fmt::Result {
    for (i, item) in items.enumerate() {
        if i > 0 {
            write!(f, ", ")?;
        }
        write!(f, "{item}")?;
    }
    Ok(())
}

/// A `float` in the fewest digits that read back as the same `float`
/// (`0.3`, not the `0.30000001192092896` of its double).
fn single_text(value: f32) -> String {
    if value.is_finite() && value.fract() == 0.0 && value.abs() < 1e15 {
        format!("{value:.1}")
    } else {
        format!("{value}")
    }
}

fn float_text(value: f64, suffix: &str) -> String {
    if value.is_finite() && value.fract() == 0.0 && value.abs() < 1e15 {
        format!("{value:.1}{suffix}")
    } else {
        format!("{value}{suffix}")
    }
}

fn operator_text<'t>(node: Node, text: &'t str) -> &'t str {
    node.field(field::OPERATOR)
        .map_or("", |o| &text[o.byte_range()])
}

/// The value of a literal node of `text` (section 5.7): hex and octal
/// integers, `f` and `d` floats, strings with their escapes.
pub(crate) fn literal(node: Node, text: &str) -> Option<ConstValue> {
    let source = &text[node.byte_range()];
    match node.node_kind() {
        kind::INTEGER_LITERAL => parse_integer(source).map(|v| ConstValue::Int(v as i32)),
        kind::FLOAT_LITERAL => parse_float(source),
        kind::BOOLEAN_LITERAL => Some(ConstValue::Bool(source == "true")),
        kind::STRING_LITERAL | kind::CONCATENATED_STRING => {
            Some(ConstValue::String(string_value(node, text)))
        }
        _ => None,
    }
}

fn parse_integer(text: &str) -> Option<i64> {
    if let Some(hex) = text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        i64::from_str_radix(hex, 16).ok()
    } else if text.len() > 1 && text.starts_with('0') {
        i64::from_str_radix(&text[1..], 8).ok()
    } else {
        text.parse().ok()
    }
}

/// Section 5.7.5: a float literal is a float unless it has a `d` suffix.
fn parse_float(text: &str) -> Option<ConstValue> {
    match text.strip_suffix(['d', 'D']) {
        Some(digits) => digits.parse().ok().map(ConstValue::Double),
        None => text
            .trim_end_matches(['f', 'F'])
            .parse()
            .ok()
            .map(ConstValue::Float),
    }
}

/// The text of a string literal, or of adjacent literals joined, with
/// their escapes (section 5.7.6) applied.
pub(crate) fn string_value(node: Node, text: &str) -> String {
    let mut value = String::new();
    let mut cursor = node.walk();
    for part in node.named_children(&mut cursor) {
        match part.node_kind() {
            kind::STRING_CONTENT => value.push_str(&text[part.byte_range()]),
            kind::ESCAPE_SEQUENCE => value.push_str(&unescape(&text[part.byte_range()])),
            _ => value.push_str(&string_value(part, text)),
        }
    }
    value
}

fn unescape(escape: &str) -> String {
    let body = &escape[1..];
    let simple = match body {
        "a" => Some('\x07'),
        "b" => Some('\x08'),
        "f" => Some('\x0c'),
        "n" => Some('\n'),
        "r" => Some('\r'),
        "t" => Some('\t'),
        "v" => Some('\x0b'),
        "\\" => Some('\\'),
        "'" => Some('\''),
        "\"" => Some('"'),
        _ => None,
    };
    if let Some(c) = simple {
        return c.to_string();
    }
    let code = if let Some(hex) = body.strip_prefix(['x', 'u', 'U']) {
        u32::from_str_radix(hex, 16).ok()
    } else {
        u32::from_str_radix(body, 8).ok()
    };
    code.and_then(char::from_u32)
        .map_or_else(|| escape.to_string(), |c| c.to_string())
}

/// The element values of a vector or color, or the value itself as one
/// element.
fn elements(value: &ConstValue) -> Vec<ConstValue> {
    match value {
        ConstValue::Vector(elements) => elements.clone(),
        ConstValue::Color(rgb) => rgb.iter().map(|c| ConstValue::Float(*c)).collect(),
        scalar => vec![scalar.clone()],
    }
}

fn is_color(value: &ConstValue) -> bool {
    matches!(value, ConstValue::Color(_))
}

fn has_zero(value: &ConstValue) -> bool {
    elements(value).iter().any(|element| match element {
        ConstValue::Int(v) => *v == 0,
        ConstValue::Float(v) => *v == 0.0,
        ConstValue::Double(v) => *v == 0.0,
        _ => false,
    })
}

/// Applies `f` to each element of a scalar, vector or color, keeping the
/// shape.
fn map(value: ConstValue, f: impl Fn(ConstValue) -> Option<ConstValue>) -> Option<ConstValue> {
    match value {
        ConstValue::Vector(elements) => elements
            .into_iter()
            .map(f)
            .collect::<Option<Vec<_>>>()
            .map(ConstValue::Vector),
        ConstValue::Color(rgb) => {
            let mapped = rgb
                .iter()
                .map(|c| f(ConstValue::Float(*c)))
                .collect::<Option<Vec<_>>>()?;
            to_color(mapped)
        }
        scalar => f(scalar),
    }
}

/// Combines two values element by element; a scalar combines with each
/// element of a vector or color (sections 6.8.4, 6.10).
fn zip(
    a: ConstValue,
    b: ConstValue,
    f: impl Fn(ConstValue, ConstValue) -> Option<ConstValue>,
) -> Option<ConstValue> {
    let color = is_color(&a) || is_color(&b);
    let vector = matches!(a, ConstValue::Vector(_)) || matches!(b, ConstValue::Vector(_));
    let (left, right) = (elements(&a), elements(&b));
    let n = left.len().max(right.len());
    if (left.len() != n && left.len() != 1) || (right.len() != n && right.len() != 1) {
        return None;
    }
    let pick = |list: &[ConstValue], i: usize| list[if list.len() == 1 { 0 } else { i }].clone();
    let combined = (0..n)
        .map(|i| f(pick(&left, i), pick(&right, i)))
        .collect::<Option<Vec<_>>>()?;
    if color {
        to_color(combined)
    } else if vector {
        Some(ConstValue::Vector(combined))
    } else {
        combined.into_iter().next()
    }
}

fn to_color(elements: Vec<ConstValue>) -> Option<ConstValue> {
    let rgb: Vec<f32> = elements
        .into_iter()
        .map(|e| match e {
            ConstValue::Float(v) => Some(v),
            ConstValue::Int(v) => Some(v as f32),
            ConstValue::Double(v) => Some(v as f32),
            _ => None,
        })
        .collect::<Option<_>>()?;
    Some(ConstValue::Color(rgb.try_into().ok()?))
}

/// The rank of a scalar kind in the implicit conversions int → float →
/// double (sections 6.7.2, 6.8.2); bool converts to int.
fn rank(value: &ConstValue) -> Option<u8> {
    match value {
        ConstValue::Bool(_) => Some(0),
        ConstValue::Int(_) => Some(1),
        ConstValue::Float(_) => Some(2),
        ConstValue::Double(_) => Some(3),
        _ => None,
    }
}

fn to_rank(value: ConstValue, rank: u8) -> Option<ConstValue> {
    let scalar = match rank {
        0 => Scalar::Bool,
        1 => Scalar::Int,
        2 => Scalar::Float,
        _ => Scalar::Double,
    };
    convert_scalar(scalar, value)
}

/// Explicit conversion of a scalar (section 6.2's construction).
fn convert_scalar(to: Scalar, value: ConstValue) -> Option<ConstValue> {
    let as_f64 = match value {
        ConstValue::Bool(b) => f64::from(u8::from(b)),
        ConstValue::Int(v) => f64::from(v),
        ConstValue::Float(v) => f64::from(v),
        ConstValue::Double(v) => v,
        _ => return None,
    };
    Some(match to {
        Scalar::Bool => ConstValue::Bool(as_f64 != 0.0),
        Scalar::Int => match value {
            ConstValue::Int(v) => ConstValue::Int(v),
            _ => ConstValue::Int(as_f64.trunc() as i32),
        },
        Scalar::Float => ConstValue::Float(as_f64 as f32),
        Scalar::Double => ConstValue::Double(as_f64),
    })
}

/// A value converted to `ty` as a constant of that type is initialized
/// with it.
fn convert(ty: &Type, value: ConstValue) -> Option<ConstValue> {
    construct(ty, vec![value])
}

/// The constructors of the scalar, vector and color types (sections 6.1,
/// 6.7, 6.8.2, 6.10), positional arguments only.
pub(crate) fn construct(ty: &Type, values: Vec<ConstValue>) -> Option<ConstValue> {
    match ty {
        Type::Scalar(scalar) => match values.as_slice() {
            [] => convert_scalar(*scalar, ConstValue::Int(0)),
            [value] => convert_scalar(*scalar, value.clone()),
            _ => None,
        },
        Type::Vector(scalar, n) => {
            let n = usize::from(*n);
            let flat: Vec<ConstValue> = match values.as_slice() {
                [] => vec![ConstValue::Int(0); n],
                [ConstValue::Vector(elements)] => elements.clone(),
                [single] if rank(single).is_some() => vec![single.clone(); n],
                _ => values.iter().flat_map(elements).collect(),
            };
            if flat.len() != n {
                return None;
            }
            flat.into_iter()
                .map(|e| convert_scalar(*scalar, e))
                .collect::<Option<Vec<_>>>()
                .map(ConstValue::Vector)
        }
        Type::Color => match values.as_slice() {
            [] => Some(ConstValue::Color([0.0; 3])),
            [ConstValue::Color(rgb)] => Some(ConstValue::Color(*rgb)),
            [single] if rank(single).is_some() => to_color(vec![single.clone(); 3]),
            [ConstValue::Vector(elements)] if elements.len() == 3 => to_color(elements.clone()),
            [_, _, _] => to_color(values),
            _ => None,
        },
        Type::Matrix(scalar, columns, rows) => {
            construct_matrix(*scalar, usize::from(*columns), usize::from(*rows), values)
        }
        Type::String => match values.as_slice() {
            [] => Some(ConstValue::String(String::new())),
            [ConstValue::String(s)] => Some(ConstValue::String(s.clone())),
            _ => None,
        },
        _ => None,
    }
}

/// The matrix constructors of section 6.9.1: zero, a scalar on the
/// diagonal, every element in column-major order, one vector a column, or
/// a matrix of the same dimensions.
fn construct_matrix(
    scalar: Scalar,
    columns: usize,
    rows: usize,
    values: Vec<ConstValue>,
) -> Option<ConstValue> {
    let zero = || convert_scalar(scalar, ConstValue::Int(0));
    let flat: Vec<ConstValue> = match values.as_slice() {
        [] => vec![zero()?; columns * rows],
        [ConstValue::Matrix(other)] => {
            if other.len() != columns {
                return None;
            }
            other.iter().flat_map(elements).collect()
        }
        [single] if rank(single).is_some() => {
            let diagonal = convert_scalar(scalar, single.clone())?;
            (0..columns * rows)
                .map(|i| {
                    if i / rows == i % rows {
                        Some(diagonal.clone())
                    } else {
                        zero()
                    }
                })
                .collect::<Option<Vec<_>>>()?
        }
        _ if values
            .iter()
            .all(|v| matches!(v, ConstValue::Vector(e) if e.len() == rows)) =>
        {
            if values.len() != columns {
                return None;
            }
            values.iter().flat_map(elements).collect()
        }
        _ if values.iter().all(|v| rank(v).is_some()) => values,
        _ => return None,
    };
    if flat.len() != columns * rows {
        return None;
    }
    let converted = flat
        .into_iter()
        .map(|element| convert_scalar(scalar, element))
        .collect::<Option<Vec<_>>>()?;
    Some(ConstValue::Matrix(
        converted
            .chunks(rows)
            .map(|column| ConstValue::Vector(column.to_vec()))
            .collect(),
    ))
}

/// The vector components of section 6.8.3 (`x`, `y`, `z`, `w`) and the
/// fields of a struct (8.2).
pub(crate) fn component(value: ConstValue, member: &str) -> Option<ConstValue> {
    match value {
        ConstValue::Vector(elements) => {
            let index = ["x", "y", "z", "w"].iter().position(|c| *c == member)?;
            elements.get(index).cloned()
        }
        ConstValue::Struct { fields, .. } => fields
            .into_iter()
            .find(|(name, _)| name == member)
            .map(|(_, value)| value),
        _ => None,
    }
}

/// `a[i]` of an array (7.4), a vector (6.8.3) or a matrix, whose elements
/// are its columns (6.9.3); out of bounds is "not known".
pub(crate) fn subscript(value: ConstValue, index: i64) -> Option<ConstValue> {
    let index = usize::try_from(index).ok()?;
    match value {
        ConstValue::Array { values, .. } => values.into_iter().nth(index),
        ConstValue::Vector(elements) | ConstValue::Matrix(elements) => {
            elements.into_iter().nth(index)
        }
        _ => None,
    }
}

pub(crate) fn unary(operator: &str, value: ConstValue) -> Option<ConstValue> {
    map(value, |element| match (operator, element) {
        ("+", scalar) => rank(&scalar).map(|_| scalar),
        ("-", ConstValue::Int(v)) => Some(ConstValue::Int(v.wrapping_neg())),
        ("-", ConstValue::Float(v)) => Some(ConstValue::Float(-v)),
        ("-", ConstValue::Double(v)) => Some(ConstValue::Double(-v)),
        ("~", ConstValue::Int(v)) => Some(ConstValue::Int(!v)),
        ("!", ConstValue::Bool(b)) => Some(ConstValue::Bool(!b)),
        _ => None,
    })
}

pub(crate) fn binary(operator: &str, a: ConstValue, b: ConstValue) -> Option<ConstValue> {
    if let (ConstValue::String(x), ConstValue::String(y)) = (&a, &b) {
        return match operator {
            "==" => Some(ConstValue::Bool(x == y)),
            "!=" => Some(ConstValue::Bool(x != y)),
            _ => None,
        };
    }
    if matches!(operator, "==" | "!=") {
        // Vectors and colors compare as a whole (sections 6.8.4, 6.10).
        let equal = zip(a, b, |x, y| {
            let r = rank(&x)?.max(rank(&y)?);
            Some(ConstValue::Bool(to_rank(x, r)? == to_rank(y, r)?))
        })?;
        let all = elements(&equal)
            .iter()
            .all(|e| *e == ConstValue::Bool(true));
        return Some(ConstValue::Bool(if operator == "==" { all } else { !all }));
    }
    zip(a, b, |x, y| scalar_binary(operator, x, y))
}

fn scalar_binary(operator: &str, a: ConstValue, b: ConstValue) -> Option<ConstValue> {
    use ConstValue::{Bool, Double, Float, Int};
    let logical = matches!(operator, "&&" | "||");
    let r = if logical {
        0
    } else {
        rank(&a)?.max(rank(&b)?).max(1)
    };
    let (a, b) = (to_rank(a, r)?, to_rank(b, r)?);
    let compare = |ordering: Option<std::cmp::Ordering>| {
        use std::cmp::Ordering::{Equal, Greater, Less};
        let ordering = ordering?;
        Some(Bool(match operator {
            "<" => ordering == Less,
            "<=" => ordering != Greater,
            ">" => ordering == Greater,
            ">=" => ordering != Less,
            _ => ordering == Equal,
        }))
    };
    match (a, b) {
        (Bool(x), Bool(y)) => match operator {
            "&&" => Some(Bool(x && y)),
            "||" => Some(Bool(x || y)),
            _ => None,
        },
        (Int(x), Int(y)) => match operator {
            "+" => Some(Int(x.wrapping_add(y))),
            "-" => Some(Int(x.wrapping_sub(y))),
            "*" => Some(Int(x.wrapping_mul(y))),
            "/" => x.checked_div(y).map(Int),
            "%" => x.checked_rem(y).map(Int),
            "<<" => Some(Int(x.wrapping_shl(y as u32))),
            ">>" => Some(Int(x.wrapping_shr(y as u32))),
            ">>>" => Some(Int((x as u32).wrapping_shr(y as u32) as i32)),
            "&" => Some(Int(x & y)),
            "|" => Some(Int(x | y)),
            "^" => Some(Int(x ^ y)),
            "<" | "<=" | ">" | ">=" => compare(Some(x.cmp(&y))),
            _ => None,
        },
        (Float(x), Float(y)) => match operator {
            "+" => Some(Float(x + y)),
            "-" => Some(Float(x - y)),
            "*" => Some(Float(x * y)),
            "/" => Some(Float(x / y)),
            "<" | "<=" | ">" | ">=" => compare(x.partial_cmp(&y)),
            _ => None,
        },
        (Double(x), Double(y)) => match operator {
            "+" => Some(Double(x + y)),
            "-" => Some(Double(x - y)),
            "*" => Some(Double(x * y)),
            "/" => Some(Double(x / y)),
            "<" | "<=" | ">" | ">=" => compare(x.partial_cmp(&y)),
            _ => None,
        },
        _ => None,
    }
}

/// The standard math functions of section 20.2 that have constant
/// arguments. Floating-point ones are computed in the precision of their
/// (promoted) arguments.
pub(crate) fn math_function(name: &str, arguments: Vec<ConstValue>) -> Option<ConstValue> {
    let unary_float = |f: fn(f64) -> f64| match arguments.as_slice() {
        [_] => elementwise(&arguments, |x| f(x[0])),
        _ => None,
    };
    match name {
        "abs" => {
            let [value] = arguments.as_slice() else {
                return None;
            };
            map(value.clone(), |e| match e {
                ConstValue::Int(v) => Some(ConstValue::Int(v.wrapping_abs())),
                ConstValue::Float(v) => Some(ConstValue::Float(v.abs())),
                ConstValue::Double(v) => Some(ConstValue::Double(v.abs())),
                _ => None,
            })
        }
        "min" | "max" if integer_arguments(&arguments) => {
            let [a, b] = arguments.as_slice() else {
                return None;
            };
            zip(a.clone(), b.clone(), |x, y| match (x, y) {
                (ConstValue::Int(x), ConstValue::Int(y)) => {
                    Some(ConstValue::Int(if name == "min" {
                        x.min(y)
                    } else {
                        x.max(y)
                    }))
                }
                _ => None,
            })
        }
        "clamp" if integer_arguments(&arguments) => {
            let [a, low, high] = arguments.as_slice() else {
                return None;
            };
            let lowered = zip(a.clone(), low.clone(), |x, l| int_pair(x, l, i32::max))?;
            zip(lowered, high.clone(), |x, h| int_pair(x, h, i32::min))
        }
        "acos" => unary_float(f64::acos),
        "asin" => unary_float(f64::asin),
        "atan" => unary_float(f64::atan),
        "ceil" => unary_float(f64::ceil),
        "cos" => unary_float(f64::cos),
        "degrees" => unary_float(f64::to_degrees),
        "exp" => unary_float(f64::exp),
        "exp2" => unary_float(f64::exp2),
        "floor" => unary_float(f64::floor),
        "frac" => unary_float(|x| x - x.floor()),
        "log" => unary_float(f64::ln),
        "log2" => unary_float(f64::log2),
        "log10" => unary_float(f64::log10),
        "radians" => unary_float(f64::to_radians),
        "round" => unary_float(|x| (x + 0.5).floor()),
        "rsqrt" => unary_float(|x| 1.0 / x.sqrt()),
        "saturate" => unary_float(|x| x.clamp(0.0, 1.0)),
        "sign" => unary_float(|x| if x == 0.0 { 0.0 } else { x.signum() }),
        "sin" => unary_float(f64::sin),
        "sqrt" => unary_float(f64::sqrt),
        "tan" => unary_float(f64::tan),
        "atan2" if arguments.len() == 2 => elementwise(&arguments, |v| v[0].atan2(v[1])),
        "fmod" if arguments.len() == 2 => elementwise(&arguments, |v| v[0] % v[1]),
        "pow" if arguments.len() == 2 => elementwise(&arguments, |v| v[0].powf(v[1])),
        "min" if arguments.len() == 2 => elementwise(&arguments, |v| v[0].min(v[1])),
        "max" if arguments.len() == 2 => elementwise(&arguments, |v| v[0].max(v[1])),
        "step" if arguments.len() == 2 => {
            elementwise(&arguments, |v| if v[1] < v[0] { 0.0 } else { 1.0 })
        }
        "clamp" if arguments.len() == 3 => elementwise(&arguments, |v| v[0].max(v[1]).min(v[2])),
        "lerp" if arguments.len() == 3 => {
            elementwise(&arguments, |v| v[0] * (1.0 - v[2]) + v[1] * v[2])
        }
        "smoothstep" if arguments.len() == 3 => elementwise(&arguments, |v| {
            let t = ((v[2] - v[0]) / (v[1] - v[0])).clamp(0.0, 1.0);
            t * t * (3.0 - 2.0 * t)
        }),
        "dot" | "length" | "distance" | "average" | "luminance" | "normalize" | "cross" => {
            vector_function(name, arguments)
        }
        _ => None,
    }
}

fn integer_arguments(arguments: &[ConstValue]) -> bool {
    arguments
        .iter()
        .flat_map(elements)
        .all(|e| matches!(e, ConstValue::Int(_)))
}

fn int_pair(x: ConstValue, y: ConstValue, f: fn(i32, i32) -> i32) -> Option<ConstValue> {
    match (x, y) {
        (ConstValue::Int(x), ConstValue::Int(y)) => Some(ConstValue::Int(f(x, y))),
        _ => None,
    }
}

/// Applies `f` element by element to arguments of one shape (a scalar
/// argument combines with each element of the others), in the precision of
/// the promoted arguments (float at least).
fn elementwise(arguments: &[ConstValue], f: impl Fn(&[f64]) -> f64) -> Option<ConstValue> {
    let lists: Vec<Vec<ConstValue>> = arguments.iter().map(elements).collect();
    let n = lists.iter().map(Vec::len).max()?;
    if lists.iter().any(|list| list.len() != n && list.len() != 1) {
        return None;
    }
    let precision = lists
        .iter()
        .flatten()
        .try_fold(2u8, |r, e| Some(r.max(rank(e)?)))?;
    let results = (0..n)
        .map(|i| {
            let values: Vec<ConstValue> = lists
                .iter()
                .map(|list| list[if list.len() == 1 { 0 } else { i }].clone())
                .collect();
            apply_float(precision, &values, &f)
        })
        .collect::<Option<Vec<_>>>()?;
    if arguments.iter().any(is_color) {
        to_color(results)
    } else if arguments.iter().any(|a| matches!(a, ConstValue::Vector(_))) {
        Some(ConstValue::Vector(results))
    } else {
        results.into_iter().next()
    }
}

/// Applies `f` to the arguments as doubles, and gives the result in the
/// precision `rank` (float for 2, double for 3).
fn apply_float(rank: u8, values: &[ConstValue], f: impl Fn(&[f64]) -> f64) -> Option<ConstValue> {
    let numbers: Vec<f64> = values
        .iter()
        .map(|v| match convert_scalar(Scalar::Double, v.clone())? {
            ConstValue::Double(x) => Some(x),
            _ => None,
        })
        .collect::<Option<_>>()?;
    let result = f(&numbers);
    Some(if rank >= 3 {
        ConstValue::Double(result)
    } else {
        ConstValue::Float(result as f32)
    })
}

/// The geometric functions of section 20.2 on vectors and colors.
fn vector_function(name: &str, arguments: Vec<ConstValue>) -> Option<ConstValue> {
    let as_numbers = |value: &ConstValue| -> Option<(Vec<f64>, bool)> {
        let mut double = false;
        let numbers = elements(value)
            .into_iter()
            .map(|e| {
                double |= matches!(e, ConstValue::Double(_));
                match convert_scalar(Scalar::Double, e)? {
                    ConstValue::Double(x) => Some(x),
                    _ => None,
                }
            })
            .collect::<Option<Vec<_>>>()?;
        Some((numbers, double))
    };
    let scalar = |value: f64, double: bool| {
        if double {
            ConstValue::Double(value)
        } else {
            ConstValue::Float(value as f32)
        }
    };
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    match (name, arguments.as_slice()) {
        ("length", [v]) => {
            let (a, double) = as_numbers(v)?;
            Some(scalar(dot(&a, &a).sqrt(), double))
        }
        ("average", [v]) => {
            let (a, double) = as_numbers(v)?;
            Some(scalar(a.iter().sum::<f64>() / a.len() as f64, double))
        }
        ("luminance", [v]) => {
            let (a, _) = as_numbers(v)?;
            let weights: &[f64] = if is_color(v) {
                &[0.212671, 0.715160, 0.072169]
            } else {
                &[0.2126, 0.7152, 0.0722]
            };
            (a.len() == 3).then(|| scalar(dot(&a, weights), false))
        }
        ("normalize", [v]) => {
            let length = {
                let (a, _) = as_numbers(v)?;
                dot(&a, &a).sqrt()
            };
            map(v.clone(), |e| {
                apply_float(rank(&e)?.max(2), &[e], |x| x[0] / length)
            })
        }
        ("dot" | "distance" | "cross", [x, y]) => {
            let ((a, da), (b, db)) = (as_numbers(x)?, as_numbers(y)?);
            if a.len() != b.len() {
                return None;
            }
            let double = da || db;
            match name {
                "dot" => Some(scalar(dot(&a, &b), double)),
                "distance" => {
                    let d: Vec<f64> = a.iter().zip(&b).map(|(p, q)| p - q).collect();
                    Some(scalar(dot(&d, &d).sqrt(), double))
                }
                _ if a.len() == 3 => Some(ConstValue::Vector(
                    [
                        a[1] * b[2] - a[2] * b[1],
                        a[2] * b[0] - a[0] * b[2],
                        a[0] * b[1] - a[1] * b[0],
                    ]
                    .into_iter()
                    .map(|c| scalar(c, double))
                    .collect(),
                )),
                _ => None,
            }
        }
        _ => None,
    }
}
