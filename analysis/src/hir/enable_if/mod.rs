//! `anno::enable_if` (section 18): the condition string is a restricted MDL
//! expression over the other parameters of the same declaration. This
//! module parses it (with the MDL grammar), checks it against the
//! restrictions of section 18, and evaluates it with three values: true,
//! false and not-a-value (NaV), exactly as the section defines.
//!
//! Offsets of the problems found are those of the context the declaration
//! was read in, inside the string literal where the condition has no
//! escape sequences (else the literal as a whole).

use crate::syntax::{NodeExt, field, kind};
use std::collections::HashMap;
use std::ops::Range;

use tree_sitter::Node;

mod expression;

pub use expression::ConditionExpr;

use super::annotations::{AnnotationUse, annotation_uses};
use super::const_eval::{self, ConstValue};
use super::signatures::{describe_type, lower_type};
use super::{ItemKind, SyntaxContext, module_items};
use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::input::{SourceFile, Workspace};
use crate::modules::{ModuleRef, StdModule, module_exports, module_imports, standard_module};
use crate::types::{BinaryOperator, ItemRef, Type, UnaryOperator, binary_result, unary_result};

/// The value of a condition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Truth {
    True,
    False,
    /// Not-a-value: an integration "should not disable parameter editing".
    NotAValue,
}

impl Truth {
    pub fn as_str(self) -> &'static str {
        match self {
            Truth::True => "true",
            Truth::False => "false",
            Truth::NotAValue => "nav",
        }
    }
}

/// What a parameter currently has, for evaluating conditions.
#[derive(Clone, Debug, PartialEq)]
pub enum ArgumentValue {
    /// A literal (constant) value.
    Value(ConstValue),
    /// A resource, valid or not (`texture_2d()` and `texture_2d("")` are
    /// not).
    Resource { valid: bool },
    /// Connected to something that is not a constant: NaV.
    NotAValue,
}

/// One parameter of a declaration as the condition language sees it.
#[derive(Clone, Debug)]
struct ParameterInfo {
    name: String,
    ty: Type,
}

/// An `enable_if` condition of one parameter, parsed.
#[derive(Clone, Debug)]
pub struct Condition {
    /// The parameter the annotation stands on.
    pub parameter: String,
    /// The condition as the string says it.
    pub text: String,
    /// The string literal, in the context's offsets.
    pub literal: Range<usize>,
    /// Where in the context the condition's characters start, when they
    /// map one to one (no escapes).
    content_start: Option<usize>,
    /// The condition inside `PREFIX` and `SUFFIX`, which `tree` parses.
    wrapped: String,
    tree: tree_sitter::Tree,
}

/// The text put around a condition so that the MDL grammar parses it as
/// an expression.
const PREFIX: &str = "mdl 1.4;\nbool condition() { return ";
const SUFFIX: &str = "; }\n";

impl Condition {
    fn new(
        parameter: String,
        text: String,
        literal: Range<usize>,
        content_start: Option<usize>,
    ) -> Self {
        let wrapped = format!("{PREFIX}{text}{SUFFIX}");
        Condition {
            parameter,
            text,
            literal,
            content_start,
            tree: crate::syntax::parse(&wrapped),
            wrapped,
        }
    }

    /// The condition's expression node in the wrapped text.
    fn expression(&self) -> Option<Node<'_>> {
        let function = self.tree.root_node().named_child(1)?;
        let body = function.field(field::BODY)?;
        let statement = body.named_child(0)?;
        (statement.node_kind() == kind::RETURN_STATEMENT)
            .then(|| statement.field(field::VALUE))
            .flatten()
    }

    /// The range in the context of a part of the condition.
    fn place(&self, node: Node) -> Range<usize> {
        match self.content_start {
            Some(start) => {
                let from = node
                    .start_byte()
                    .saturating_sub(PREFIX.len())
                    .min(self.text.len());
                let to = node
                    .end_byte()
                    .saturating_sub(PREFIX.len())
                    .min(self.text.len());
                start + from..start + to
            }
            None => self.literal.clone(),
        }
    }

    fn source(&self, node: Node) -> &str {
        let wrapped_start = PREFIX.len();
        let from = node
            .start_byte()
            .saturating_sub(wrapped_start)
            .min(self.text.len());
        let to = node
            .end_byte()
            .saturating_sub(wrapped_start)
            .min(self.text.len());
        &self.text[from..to]
    }
}

/// The `enable_if` conditions of a declaration's parameters, read in
/// `context` (a unit's or the file's), with the parameters' types.
fn conditions_of(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    declaration: Node,
) -> (Vec<Condition>, Vec<ParameterInfo>) {
    let mut conditions = Vec::new();
    let mut parameters = Vec::new();
    let Some(list) = declaration.field(field::PARAMETERS) else {
        return (conditions, parameters);
    };
    let mut cursor = list.walk();
    for parameter in list
        .named_children(&mut cursor)
        .filter(|n| n.node_kind() == kind::PARAMETER)
    {
        let name = parameter
            .field(field::NAME)
            .map_or(String::new(), |n| context.text[n.byte_range()].to_string());
        let ty = parameter
            .field(field::TYPE)
            .map_or(Type::Unknown, |ty| lower_type(db, workspace, context, ty));
        parameters.push(ParameterInfo {
            name: name.clone(),
            ty,
        });
        let Some(block) = parameter.field(field::ANNOTATIONS) else {
            continue;
        };
        for annotation in annotation_uses(db, workspace, context, block) {
            if let Some(condition) = condition_of(context, &name, &annotation) {
                conditions.push(condition);
            }
        }
    }
    (conditions, parameters)
}

fn condition_of(
    context: SyntaxContext<'_>,
    parameter: &str,
    annotation: &AnnotationUse,
) -> Option<Condition> {
    if !annotation.is_standard("enable_if") {
        return None;
    }
    let argument = annotation.argument("condition")?;
    let Some(ConstValue::String(text)) = &argument.value else {
        return None;
    };
    let literal = argument.range.clone()?;
    let written = &context.text[literal.clone()];
    // A plain literal `"..."` whose characters are the condition's.
    let content_start =
        (written.len() == text.len() + 2 && written.starts_with('"')).then_some(literal.start + 1);
    Some(Condition::new(
        parameter.to_string(),
        text.clone(),
        literal,
        content_start,
    ))
}

/// The problems of the `enable_if` conditions of a function or material
/// declaration: a condition that does not parse, names what is not a
/// parameter or constant, has a type error, or uses what section 18 does
/// not permit. They are errors: NVIDIA's compiler rejects such a module.
pub fn check_declaration(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    declaration: Node,
) -> Vec<Diagnostic> {
    let (conditions, parameters) = conditions_of(db, workspace, context, declaration);
    let mut out = Vec::new();
    for condition in &conditions {
        let checker = ConditionChecker {
            db,
            workspace,
            file: context.file,
            condition,
            parameters: &parameters,
        };
        if let Err(diagnostic) = checker.check() {
            out.push(diagnostic);
        }
    }
    out
}

struct ConditionChecker<'a> {
    db: &'a dyn Db,
    workspace: Workspace,
    file: SourceFile,
    condition: &'a Condition,
    parameters: &'a [ParameterInfo],
}

type Checked = Result<Type, Diagnostic>;

const MAX_DEPTH: usize = 200;

impl ConditionChecker<'_> {
    fn error(&self, code: &'static str, node: Node, message: String) -> Diagnostic {
        Diagnostic::error(
            code,
            self.condition.place(node),
            format!("{message} (MDL 1.4 section 18)"),
        )
    }

    fn check(&self) -> Result<(), Diagnostic> {
        let root = self.condition.tree.root_node();
        let Some(expression) = self.condition.expression().filter(|_| !root.has_error()) else {
            let mut at = None;
            crate::syntax::preorder(&self.condition.tree, |node| {
                if at.is_none() && (node.is_error() || node.is_missing()) {
                    at = Some(node);
                }
                at.is_none()
            });
            let range = at.map_or(self.condition.literal.clone(), |node| {
                self.condition.place(node)
            });
            return Err(Diagnostic::error(
                "enable-if-syntax",
                range,
                format!(
                    "the enable_if condition `{}` is not an MDL expression (MDL 1.4 section 18)",
                    self.condition.text
                ),
            ));
        };
        let ty = self.expression(expression, 0)?;
        if ty.is_known() && ty != Type::BOOL {
            return Err(self.error(
                "enable-if-type",
                expression,
                format!(
                    "the enable_if condition is a `{}`, not a `bool`",
                    describe_type(self.db, &ty)
                ),
            ));
        }
        Ok(())
    }

    fn expression(&self, node: Node, depth: usize) -> Checked {
        if depth > MAX_DEPTH {
            return Ok(Type::Unknown);
        }
        match node.node_kind() {
            kind::BOOLEAN_LITERAL => Ok(Type::BOOL),
            kind::INTEGER_LITERAL => Ok(Type::INT),
            kind::FLOAT_LITERAL => Ok(if self.condition.source(node).ends_with(['d', 'D']) {
                Type::DOUBLE
            } else {
                Type::FLOAT
            }),
            kind::STRING_LITERAL | kind::CONCATENATED_STRING => Ok(Type::String),
            kind::ENUM_LITERAL => Ok(Type::Unknown),
            kind::PARENTHESIZED_EXPRESSION => match node.named_child(0) {
                Some(inner) => self.expression(inner, depth + 1),
                None => Ok(Type::Unknown),
            },
            kind::IDENTIFIER | kind::QUALIFIED_NAME => self.name(node),
            kind::UNARY_EXPRESSION => {
                let operator = self.operator(node);
                let Some(argument) = node.field(field::ARGUMENT) else {
                    return Ok(Type::Unknown);
                };
                if !matches!(operator, "!" | "~" | "-" | "+") {
                    return Err(self.forbidden(node, &format!("the operator `{operator}`")));
                }
                let ty = self.expression(argument, depth + 1)?;
                let op = UnaryOperator::from_token(operator).expect("listed operator");
                unary_result(op, &ty).ok_or_else(|| {
                    self.error(
                        "enable-if-type",
                        node,
                        format!(
                            "`{operator}` does not apply to a `{}`",
                            describe_type(self.db, &ty)
                        ),
                    )
                })
            }
            kind::BINARY_EXPRESSION => {
                let operator = self.operator(node);
                let (Some(left), Some(right)) = (node.field(field::LEFT), node.field(field::RIGHT))
                else {
                    return Ok(Type::Unknown);
                };
                const PERMITTED: [&str; 18] = [
                    "&&", "||", "<", "&", "|", "^", "<=", "==", "!=", ">=", ">", "<<", ">>", ">>>",
                    "+", "-", "*", "/",
                ];
                if !PERMITTED.contains(&operator) && operator != "%" {
                    return Err(self.forbidden(node, &format!("the operator `{operator}`")));
                }
                let a = self.expression(left, depth + 1)?;
                let b = self.expression(right, depth + 1)?;
                let Some(op) = BinaryOperator::from_token(operator) else {
                    return Ok(Type::Unknown);
                };
                binary_result(op, &a, &b).ok_or_else(|| {
                    self.error(
                        "enable-if-type",
                        node,
                        format!(
                            "`{operator}` does not apply to a `{}` and a `{}`",
                            describe_type(self.db, &a),
                            describe_type(self.db, &b)
                        ),
                    )
                })
            }
            kind::MEMBER_EXPRESSION => {
                let (Some(object), Some(member)) =
                    (node.field(field::OBJECT), node.field(field::MEMBER))
                else {
                    return Ok(Type::Unknown);
                };
                let ty = self.expression(object, depth + 1)?;
                let name = self.condition.source(member);
                super::infer::member_type(self.db, self.workspace, &ty, name).ok_or_else(|| {
                    self.error(
                        "enable-if-type",
                        member,
                        format!("a `{}` has no member `{name}`", describe_type(self.db, &ty)),
                    )
                })
            }
            kind::SUBSCRIPT_EXPRESSION => {
                let (Some(object), Some(index)) =
                    (node.field(field::OBJECT), node.field(field::INDEX))
                else {
                    return Ok(Type::Unknown);
                };
                let ty = self.expression(object, depth + 1)?;
                self.expression(index, depth + 1)?;
                Ok(match ty {
                    Type::Array(element, _) => *element,
                    Type::Vector(scalar, _) => Type::Scalar(scalar),
                    Type::Matrix(scalar, _, rows) => Type::Vector(scalar, rows),
                    _ => Type::Unknown,
                })
            }
            kind::CALL_EXPRESSION => self.call(node, depth),
            _ => Err(self.forbidden(node, "this kind of expression")),
        }
    }

    fn forbidden(&self, node: Node, what: &str) -> Diagnostic {
        self.error(
            "enable-if-forbidden",
            node,
            format!(
                "{what} is not permitted in an enable_if condition, which allows constants, the other parameters, standard math functions, the isvalid functions and the listed operators"
            ),
        )
    }

    fn operator<'n>(&'n self, node: Node) -> &'n str {
        node.field(field::OPERATOR)
            .map_or("", |operator| self.condition.source(operator))
    }

    /// A parameter of the declaration, or a constant or enum value.
    fn name(&self, node: Node) -> Checked {
        let text = self.condition.source(node);
        if node.node_kind() == kind::IDENTIFIER
            && let Some(parameter) = self.parameters.iter().find(|p| p.name == text)
        {
            if parameter.name == self.condition.parameter {
                return Err(self.error(
                    "enable-if-unknown-name",
                    node,
                    format!("the condition of `{text}` cannot depend on `{text}` itself"),
                ));
            }
            if is_resource(&parameter.ty) {
                return Err(self.forbidden(
                    node,
                    &format!("`{text}`, a resource, outside an isvalid function,"),
                ));
            }
            if !condition_type(&parameter.ty) {
                return Err(self.error(
                    "enable-if-forbidden",
                    node,
                    format!(
                        "`{text}` is a `{}`, a type that has no constant values",
                        describe_type(self.db, &parameter.ty)
                    ),
                ));
            }
            return Ok(parameter.ty.clone());
        }
        match resolve_constant(self.db, self.workspace, self.file, text) {
            Some(item) => {
                let kind = module_items(self.db, item.file)
                    .items
                    .get(item.index)
                    .map(|i| (i.kind, i.parent));
                Ok(match kind {
                    Some((ItemKind::Constant, _)) => {
                        super::signatures::constant_type(self.db, self.workspace, item)
                    }
                    Some((ItemKind::EnumValue, Some(parent))) => Type::Enum(ItemRef {
                        file: item.file,
                        index: parent,
                    }),
                    _ => Type::Unknown,
                })
            }
            None => Err(self.error(
                "enable-if-unknown-name",
                node,
                format!("`{text}` is not a parameter of this declaration, nor a constant"),
            )),
        }
    }

    fn call(&self, node: Node, depth: usize) -> Checked {
        let Some(function) = node.field(field::FUNCTION) else {
            return Ok(Type::Unknown);
        };
        let arguments: Vec<Node> = node
            .field(field::ARGUMENTS)
            .map(|list| {
                let mut cursor = list.walk();
                list.named_children(&mut cursor).collect()
            })
            .unwrap_or_default();
        let name = self.condition.source(function);
        let simple = name.rsplit("::").next().unwrap_or(name);
        // The isvalid functions take a resource parameter by name.
        if matches!(
            simple,
            "texture_isvalid" | "light_profile_isvalid" | "bsdf_measurement_isvalid"
        ) && self.standard_function(name, simple)
        {
            for argument in &arguments {
                let is_resource_parameter = argument.node_kind() == kind::IDENTIFIER
                    && self
                        .parameters
                        .iter()
                        .any(|p| p.name == self.condition.source(*argument) && is_resource(&p.ty));
                if !is_resource_parameter {
                    return Err(self.forbidden(
                        *argument,
                        "an isvalid function's argument other than a resource parameter",
                    ));
                }
            }
            return Ok(Type::BOOL);
        }
        for argument in &arguments {
            let value = if argument.node_kind() == kind::NAMED_ARGUMENT {
                argument.field(field::VALUE)
            } else {
                Some(*argument)
            };
            if let Some(value) = value {
                self.expression(value, depth + 1)?;
            }
        }
        match function.node_kind() {
            kind::BUILTIN_TYPE => Ok(Type::builtin(name).unwrap_or(Type::Unknown)),
            kind::IDENTIFIER | kind::QUALIFIED_NAME if self.is_math_function(name, simple) => {
                Ok(Type::Unknown)
            }
            _ => Err(self.forbidden(function, &format!("a call of `{name}`"))),
        }
    }

    /// `math::f`, or `f` where this module imports it from `math`
    /// unqualified.
    fn is_math_function(&self, name: &str, simple: &str) -> bool {
        self.imported_from(name, simple, StdModule::Math)
    }

    fn standard_function(&self, name: &str, simple: &str) -> bool {
        let module = if simple == "texture_isvalid" {
            StdModule::Tex
        } else {
            StdModule::Df
        };
        self.imported_from(name, simple, module)
    }

    fn imported_from(&self, name: &str, simple: &str, module: StdModule) -> bool {
        let qualifier = name
            .rsplit_once("::")
            .map(|(q, _)| q.trim_start_matches("::"));
        module_imports(self.db, self.workspace, self.file)
            .iter()
            .any(|import| {
                let is_module = match &import.target {
                    Ok(ModuleRef::File(target)) => {
                        standard_module(self.db, self.workspace, *target) == Some(module)
                    }
                    Ok(ModuleRef::Standard(standard)) => *standard == module,
                    Err(_) => false,
                };
                is_module
                    && match qualifier {
                        Some(qualifier) => {
                            import.path.qualifier().trim_start_matches("::") == qualifier
                        }
                        None => {
                            import.unqualified
                                && crate::modules::import_brings(
                                    self.db,
                                    self.workspace,
                                    import,
                                    simple,
                                )
                        }
                    }
            })
    }
}

/// The types "permitted for constant expressions" (section 6.5).
fn condition_type(ty: &Type) -> bool {
    match ty {
        Type::Scalar(_)
        | Type::Vector(..)
        | Type::Matrix(..)
        | Type::Color
        | Type::String
        | Type::Enum(_)
        | Type::Struct(_)
        | Type::Unknown => true,
        Type::Array(element, _) => condition_type(element),
        _ => false,
    }
}

fn is_resource(ty: &Type) -> bool {
    matches!(
        ty,
        Type::Texture(_) | Type::LightProfile | Type::BsdfMeasurement
    )
}

/// A constant or enum value named in a condition: of this module, or
/// imported (qualified `m::x`, or unqualified through `using`).
fn resolve_constant(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    name: &str,
) -> Option<ItemRef> {
    let is_constant = |file: SourceFile, index: usize| {
        module_items(db, file)
            .items
            .get(index)
            .is_some_and(|item| matches!(item.kind, ItemKind::Constant | ItemKind::EnumValue))
    };
    let (qualifier, simple) = match name.rsplit_once("::") {
        Some((qualifier, simple)) => (Some(qualifier.trim_start_matches("::")), simple),
        None => (None, name),
    };
    if qualifier.is_none() {
        for (index, _) in module_items(db, file).indexed_named(simple) {
            if is_constant(file, index) {
                return Some(ItemRef { file, index });
            }
        }
    }
    for import in module_imports(db, workspace, file) {
        let Ok(ModuleRef::File(target)) = import.target else {
            continue;
        };
        let matches = match qualifier {
            Some(qualifier) => import.path.qualifier().trim_start_matches("::") == qualifier,
            None => import.unqualified,
        };
        if !matches || !crate::modules::import_brings(db, workspace, import, simple) {
            continue;
        }
        if let Some(found) = module_exports(db, workspace, target)
            .names
            .get(simple)
            .and_then(|declarations| declarations.first())
            && is_constant(found.origin, found.item)
        {
            return Some(ItemRef {
                file: found.origin,
                index: found.item,
            });
        }
    }
    None
}

/// An `enable_if` condition of a declaration with its value for the
/// declaration's defaults, as `mdl-lsp inspect` and the language server
/// show it.
#[derive(Clone, Debug, PartialEq)]
pub struct EvaluatedCondition {
    pub parameter: String,
    pub condition: String,
    pub value: Truth,
}

/// An `enable_if` condition of a declaration's parameter, lowered to
/// plain data that a host evaluates for the values it holds.
#[derive(Clone, Debug, PartialEq)]
pub struct LoweredCondition {
    pub parameter: String,
    pub condition: String,
    pub expression: ConditionExpr,
}

/// The lowered conditions of an item's parameters, in order.
pub fn lowered_item_conditions(
    db: &dyn Db,
    workspace: Workspace,
    item: ItemRef,
) -> Vec<LoweredCondition> {
    let Some((context, node)) = super::item_syntax(db, workspace, item, kind::FUNCTION_DECLARATION)
    else {
        return Vec::new();
    };
    let (conditions, parameters) = conditions_of(db, workspace, context, node);
    conditions
        .iter()
        .map(|condition| LoweredCondition {
            parameter: condition.parameter.clone(),
            condition: condition.text.clone(),
            expression: lower_condition(db, workspace, item.file, condition, &parameters),
        })
        .collect()
}

/// The conditions of an item's parameters, each evaluated for the values
/// given (by parameter name); a parameter without a given value takes its
/// default, or NaV when it has none or the default is not constant.
pub fn evaluate_item_conditions(
    db: &dyn Db,
    workspace: Workspace,
    item: ItemRef,
    given: &HashMap<String, ArgumentValue>,
) -> Vec<EvaluatedCondition> {
    let conditions = lowered_item_conditions(db, workspace, item);
    if conditions.is_empty() {
        return Vec::new();
    }
    let mut values = super::item_syntax(db, workspace, item, kind::FUNCTION_DECLARATION)
        .map(|(context, node)| default_values(db, workspace, context, node))
        .unwrap_or_default();
    values.extend(
        given
            .iter()
            .map(|(name, value)| (name.clone(), value.clone())),
    );
    conditions
        .into_iter()
        .map(|condition| EvaluatedCondition {
            value: condition.expression.evaluate(&values),
            parameter: condition.parameter,
            condition: condition.condition,
        })
        .collect()
}

/// The parameters' defaults as condition values.
fn default_values(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    declaration: Node,
) -> HashMap<String, ArgumentValue> {
    let mut values = HashMap::new();
    let Some(list) = declaration.field(field::PARAMETERS) else {
        return values;
    };
    let mut cursor = list.walk();
    for parameter in list
        .named_children(&mut cursor)
        .filter(|n| n.node_kind() == kind::PARAMETER)
    {
        let (Some(name), Some(default)) = (
            parameter.field(field::NAME),
            parameter.field(field::DEFAULT),
        ) else {
            continue;
        };
        let ty = parameter
            .field(field::TYPE)
            .map_or(Type::Unknown, |ty| lower_type(db, workspace, context, ty));
        let value = if is_resource(&ty) {
            ArgumentValue::Resource {
                valid: resource_default_is_valid(context, default),
            }
        } else {
            match const_eval::evaluate(db, workspace, context, default) {
                Ok(Some(value)) => ArgumentValue::Value(value),
                _ => ArgumentValue::NotAValue,
            }
        };
        values.insert(context.text[name.byte_range()].to_string(), value);
    }
    values
}

/// `texture_2d()` and `texture_2d("")` are invalid references (section
/// 20.3); a constructor with a non-empty path is taken as valid.
fn resource_default_is_valid(context: SyntaxContext<'_>, default: Node) -> bool {
    let Some(arguments) = default.field(field::ARGUMENTS) else {
        return false;
    };
    let Some(first) = arguments.named_child(0) else {
        return false;
    };
    let text = &context.text[first.byte_range()];
    first.node_kind() == kind::STRING_LITERAL && text != "\"\""
}

/// The condition lowered to plain data: the declaration's `parameters`
/// by name, other names resolved to the constants they are; what does
/// not parse, or has no value in the condition language, is NaV.
fn lower_condition(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    condition: &Condition,
    parameters: &[ParameterInfo],
) -> ConditionExpr {
    if condition.tree.root_node().has_error() {
        return ConditionExpr::NotAValue;
    }
    let Some(expression) = condition.expression() else {
        return ConditionExpr::NotAValue;
    };
    let lowering = Lowering {
        db,
        workspace,
        file,
        condition,
        parameters,
    };
    lowering.lower(expression, 0)
}

struct Lowering<'a> {
    db: &'a dyn Db,
    workspace: Workspace,
    file: SourceFile,
    condition: &'a Condition,
    parameters: &'a [ParameterInfo],
}

impl Lowering<'_> {
    fn lower(&self, node: Node, depth: usize) -> ConditionExpr {
        if depth > MAX_DEPTH {
            return ConditionExpr::NotAValue;
        }
        let known = |value: Option<ConstValue>| {
            value.map_or(ConditionExpr::NotAValue, ConditionExpr::Constant)
        };
        let boxed = |node: Option<Node>| {
            Box::new(node.map_or(ConditionExpr::NotAValue, |node| self.lower(node, depth + 1)))
        };
        let operator = |node: Node| {
            node.field(field::OPERATOR)
                .map_or(String::new(), |o| self.condition.source(o).to_string())
        };
        match node.node_kind() {
            kind::PARENTHESIZED_EXPRESSION => node
                .named_child(0)
                .map_or(ConditionExpr::NotAValue, |inner| {
                    self.lower(inner, depth + 1)
                }),
            kind::IDENTIFIER | kind::QUALIFIED_NAME => {
                let text = self.condition.source(node);
                if self
                    .parameters
                    .iter()
                    .any(|parameter| parameter.name == text)
                {
                    return ConditionExpr::Parameter(text.to_string());
                }
                known(
                    resolve_constant(self.db, self.workspace, self.file, text).and_then(|item| {
                        const_eval::item_value(self.db, self.workspace, item.file, item.index)
                    }),
                )
            }
            kind::BINARY_EXPRESSION => ConditionExpr::Binary {
                operator: operator(node),
                left: boxed(node.field(field::LEFT)),
                right: boxed(node.field(field::RIGHT)),
            },
            kind::UNARY_EXPRESSION => ConditionExpr::Unary {
                operator: operator(node),
                operand: boxed(node.field(field::ARGUMENT)),
            },
            kind::CALL_EXPRESSION => self.call(node, depth),
            kind::MEMBER_EXPRESSION => match node.field(field::MEMBER) {
                Some(member) => ConditionExpr::Member {
                    object: boxed(node.field(field::OBJECT)),
                    member: self.condition.source(member).to_string(),
                },
                None => ConditionExpr::NotAValue,
            },
            kind::SUBSCRIPT_EXPRESSION => ConditionExpr::Subscript {
                object: boxed(node.field(field::OBJECT)),
                index: boxed(node.field(field::INDEX)),
            },
            // Literals and what else the constant evaluator reads.
            _ => known(const_eval::literal(node, &self.condition.wrapped)),
        }
    }

    fn call(&self, node: Node, depth: usize) -> ConditionExpr {
        let Some(function) = node.field(field::FUNCTION) else {
            return ConditionExpr::NotAValue;
        };
        let name = self.condition.source(function);
        let simple = name.rsplit("::").next().unwrap_or(name);
        let arguments: Vec<Node> = node
            .field(field::ARGUMENTS)
            .map(|list| {
                let mut cursor = list.walk();
                list.named_children(&mut cursor).collect()
            })
            .unwrap_or_default();
        if matches!(
            simple,
            "texture_isvalid" | "light_profile_isvalid" | "bsdf_measurement_isvalid"
        ) {
            return match arguments.first() {
                Some(argument) => {
                    ConditionExpr::IsValid(self.condition.source(*argument).to_string())
                }
                None => ConditionExpr::NotAValue,
            };
        }
        let arguments = arguments
            .into_iter()
            .map(|argument| self.lower(argument, depth + 1))
            .collect();
        if function.node_kind() == kind::BUILTIN_TYPE {
            ConditionExpr::Construct {
                ty: name.to_string(),
                arguments,
            }
        } else {
            ConditionExpr::Call {
                function: simple.to_string(),
                arguments,
            }
        }
    }
}
