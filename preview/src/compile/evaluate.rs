//! The evaluator: runs MDL expressions and function bodies of the typed
//! IR over [`Value`]s. What is known when the material compiles is folded
//! (calls with constant arguments run their bodies here, statements and
//! all); what depends on the shading state or on a material parameter
//! becomes code of the intermediate form. Standard module functions are
//! in `standard.rs`.

use std::collections::HashMap;
use std::ops::Range;

use mdl_analysis::FileId;
use mdl_analysis::hir::ItemKind;
use mdl_analysis::hir::body::{
    Argument, ArraySizeRef, BodyRoot, Callee, Expr, ExprId, Initializer, Literal, Stmt, StmtId,
    TypeRef,
};
use mdl_analysis::hir::const_eval::ConstValue;
use mdl_analysis::hir::resolve::LocalKind;
use mdl_analysis::hir::typed::NameMeaning;
use mdl_analysis::program::{ItemBody, Program};
use mdl_analysis::types::{ArraySize, BinaryOperator, ItemRef, Scalar, Type, UnaryOperator};

use super::code::{Code, NumType, Typed};
use super::generate::{Declarations, Emitter};
use super::value::{Dynamic, Kind, Numbers, Shape, StructType, Value};
use super::{CompileMessage, standard};

/// Why an expression could not be evaluated: at an MDL location.
#[derive(Clone, Debug)]
pub struct Failure {
    pub file: FileId,
    pub range: Range<usize>,
    pub message: String,
    /// Set where control flow or an index depends on a value known only
    /// when the shader runs: the enclosing call can still compile, as a
    /// generated function (`generate.rs`).
    pub needs_code: bool,
}

pub type Evaluated = Result<Value, Failure>;

/// A call's arguments with their names; `None` for one left out because
/// it could not be compiled (its parameter's default applies, or the
/// zero value of its type where it has none).
pub type Arguments = Vec<(Option<String>, Option<Value>)>;

/// The arguments of a call that leaves none out.
pub fn strict(arguments: Arguments) -> Vec<(Option<String>, Value)> {
    arguments
        .into_iter()
        .filter_map(|(name, value)| Some((name, value?)))
        .collect()
}

/// Calls deeper than this are a recursion the compiler refuses (MDL
/// forbids recursion, 12.3; this bounds what slips through).
const MAX_CALL_DEPTH: usize = 64;
/// Loop iterations and statements one compile may run.
const MAX_STEPS: usize = 2_000_000;

/// One body being evaluated: the declaration and its locals by the range
/// of their declared names.
pub struct Frame<'a> {
    pub item: ItemBody<'a>,
    pub start: usize,
    pub locals: HashMap<(usize, usize), Value>,
    /// The declarations of `let` blocks not evaluated yet: a `let`'s
    /// values are pure, so each is evaluated where it is first used, and
    /// one that fails fails only the inputs that use it.
    pub pending: HashMap<(usize, usize), StmtId>,
    /// Set while the body is emitted as a generated WGSL function.
    pub emit: Option<Emitter>,
    /// The size identifiers of size-deferred array parameters (`T[<n>]`,
    /// section 7), by name: the lengths of the arrays bound to them.
    pub sizes: HashMap<String, usize>,
}

impl Frame<'_> {
    /// The range of one of the body's expressions, in the unit.
    pub fn range(&self, id: ExprId) -> Range<usize> {
        self.item.body.source_map.expr_range(id)
    }
}

/// How a statement ended.
enum Flow {
    Normal,
    Break,
    Continue,
    Return(Value),
}

pub struct Evaluator<'a> {
    pub program: Program<'a>,
    pub warnings: Vec<CompileMessage>,
    /// While set, a value of the parameters reads as its default: the
    /// fallback for what cannot follow a parameter in the shader yet.
    pub fold_parameters: bool,
    /// The names of the buffer's parameters, by index.
    pub parameter_names: Vec<String>,
    /// The WGSL functions of the shading state made for inputs.
    pub functions: Vec<crate::material::Function>,
    /// The structs, constants and functions generated code declares.
    pub declarations: Declarations,
    /// The module constants evaluated so far.
    constants: HashMap<ItemRef, Value>,
    /// The textures the generated code looks up, by index.
    pub textures: Vec<crate::material::TextureFile>,
    depth: usize,
    steps: usize,
}

impl<'a> Evaluator<'a> {
    pub fn new(program: Program<'a>) -> Self {
        Evaluator {
            program,
            warnings: Vec::new(),
            fold_parameters: false,
            parameter_names: Vec::new(),
            functions: Vec::new(),
            declarations: Declarations::default(),
            constants: HashMap::new(),
            textures: Vec::new(),
            depth: 0,
            steps: 0,
        }
    }

    /// Runs `evaluate` with every value of the parameters read as its
    /// default (`fold_parameters`).
    pub fn at_parameter_defaults<T>(&mut self, evaluate: impl FnOnce(&mut Self) -> T) -> T {
        self.fold_parameters = true;
        let result = evaluate(self);
        self.fold_parameters = false;
        result
    }

    pub fn frame(&self, item: ItemRef) -> Option<Frame<'a>> {
        Some(Frame {
            item: self.program.item_body(item)?,
            start: self.program.unit_start(item)?,
            locals: HashMap::new(),
            pending: HashMap::new(),
            emit: None,
            sizes: HashMap::new(),
        })
    }

    pub fn fail(
        &self,
        frame: &Frame<'_>,
        range: Range<usize>,
        message: impl Into<String>,
    ) -> Failure {
        Failure {
            file: frame.item.item.file,
            range: frame.start + range.start..frame.start + range.end,
            message: message.into(),
            needs_code: false,
        }
    }

    /// A failure that a generated function avoids (`Failure::needs_code`).
    pub fn fail_needs_code(
        &self,
        frame: &Frame<'_>,
        id: ExprId,
        message: impl Into<String>,
    ) -> Failure {
        Failure {
            needs_code: true,
            ..self.fail_at(frame, id, message)
        }
    }

    pub fn fail_at(&self, frame: &Frame<'_>, id: ExprId, message: impl Into<String>) -> Failure {
        self.fail(frame, frame.range(id), message)
    }

    pub fn warn(&mut self, failure: Failure) {
        let message = CompileMessage::warning(failure);
        if !self.warnings.contains(&message) {
            self.warnings.push(message);
        }
    }

    fn step(&mut self, frame: &Frame<'_>, id: ExprId) -> Result<(), Failure> {
        self.steps += 1;
        if self.steps > MAX_STEPS {
            return Err(self.fail_at(
                frame,
                id,
                format!("the material runs more than {MAX_STEPS} steps while it compiles"),
            ));
        }
        Ok(())
    }

    // ---- expressions -------------------------------------------------

    pub fn expression(&mut self, frame: &mut Frame<'a>, id: ExprId) -> Evaluated {
        self.step(frame, id)?;
        let body = frame.item.body;
        match &body[id] {
            Expr::Missing => Err(self.fail_at(frame, id, "the expression is missing")),
            Expr::Literal(literal) => self.literal(frame, id, literal),
            Expr::Name(_) => self.name(frame, id),
            Expr::Call { callee, arguments } => self.call(frame, id, callee, arguments),
            Expr::Member { object, member } => {
                let object = self.expression(frame, *object)?;
                self.member(frame, id, object, member)
            }
            Expr::Index { object, index } => {
                let object = self.expression(frame, *object)?;
                let index = self.expression(frame, *index)?;
                self.index(frame, id, object, index)
            }
            Expr::Unary { op, operand } => {
                let operand = self.expression(frame, *operand)?;
                self.unary(frame, id, *op, operand)
            }
            Expr::Update {
                increment,
                prefix,
                operand,
            } => {
                let (increment, prefix, operand) = (*increment, *prefix, *operand);
                self.update(frame, id, increment, prefix, operand)
            }
            Expr::Binary { op, left, right } => {
                let (op, left, right) = (*op, *left, *right);
                let left_value = self.expression(frame, left)?;
                // `&&` and `||` do not evaluate their right operand when the
                // left one decides (6.6).
                if let (BinaryOperator::LogicalAnd | BinaryOperator::LogicalOr, Some(known)) =
                    (op, left_value.number().and_then(Numbers::as_bool))
                    && known == (op == BinaryOperator::LogicalOr)
                {
                    return Ok(Value::Number(Numbers::bool(known)));
                }
                let right_value = self.expression(frame, right)?;
                let ty = self.num_type_of(frame, id);
                self.binary(frame, id, op, left_value, right_value, ty)
            }
            Expr::Assign { op, target, value } => {
                let (op, target, value) = (*op, *target, *value);
                let mut new = self.expression(frame, value)?;
                if let Some(op) = op {
                    let old = self.expression(frame, target)?;
                    let ty = self.num_type_of(frame, target);
                    new = self.binary(frame, id, op, old, new, ty)?;
                }
                let new =
                    self.convert(frame, id, new, frame.item.typed.type_of(target).cloned())?;
                self.assign(frame, target, new.clone())?;
                Ok(new)
            }
            Expr::Conditional {
                condition,
                then,
                otherwise,
            } => {
                let (condition, then, otherwise) = (*condition, *then, *otherwise);
                let decided = self.expression(frame, condition)?;
                match decided {
                    Value::Number(numbers) => {
                        let chosen = if numbers.as_bool().unwrap_or(false) {
                            then
                        } else {
                            otherwise
                        };
                        let value = self.expression(frame, chosen)?;
                        let ty = frame.item.typed.type_of(id).cloned();
                        self.convert(frame, id, value, ty)
                    }
                    Value::Dynamic(dynamic) => {
                        let then_value = self.expression(frame, then)?;
                        let otherwise_value = self.expression(frame, otherwise)?;
                        let ty = self.num_type_of(frame, id);
                        super::select::select(
                            self,
                            frame,
                            id,
                            *dynamic,
                            then_value,
                            otherwise_value,
                            ty,
                        )
                    }
                    other => Err(self.fail_at(
                        frame,
                        condition,
                        format!("a condition is {}, not a bool", other.describe()),
                    )),
                }
            }
            Expr::Sequence { left, right } => {
                let right = *right;
                self.expression(frame, *left)?;
                self.expression(frame, right)
            }
            Expr::Let { declarations, body } => {
                let body_expr = *body;
                if frame.emit.is_some() {
                    for declaration in declarations.clone() {
                        self.emit_statement(frame, declaration)?;
                    }
                    return self.expression(frame, body_expr);
                }
                for declaration in declarations.clone() {
                    if let Stmt::Variables { declarators, .. } = &frame.item.body[declaration] {
                        for declarator in declarators {
                            let key = (declarator.name_range.start, declarator.name_range.end);
                            frame.pending.insert(key, declaration);
                        }
                    }
                }
                self.expression(frame, body_expr)
            }
            Expr::Cast { .. } => Err(self.fail_at(
                frame,
                id,
                "`cast` (MDL 1.6) is not compiled for the preview",
            )),
        }
    }

    /// `++` or `--` of `operand`: the new value where `prefix`, else the
    /// old one.
    pub fn update(
        &mut self,
        frame: &mut Frame<'a>,
        id: ExprId,
        increment: bool,
        prefix: bool,
        operand: ExprId,
    ) -> Evaluated {
        let old = self.expression(frame, operand)?;
        let one = Value::Number(Numbers::int(1));
        let op = if increment {
            BinaryOperator::Add
        } else {
            BinaryOperator::Subtract
        };
        let ty = self.num_type_of(frame, operand);
        let new = self.binary(frame, id, op, old.clone(), one, ty)?;
        // Generated code reads the variable again: keep the old value
        // where it is the result.
        let old = if frame.emit.is_some() && !prefix {
            let ty = frame
                .item
                .typed
                .type_of(operand)
                .cloned()
                .unwrap_or(Type::Unknown);
            self.emit_snapshot(frame, &ty, old)
                .map_err(|message| self.fail_at(frame, id, message))?
        } else {
            old
        };
        self.assign(frame, operand, new.clone())?;
        Ok(if prefix { new } else { old })
    }

    fn literal(&mut self, frame: &Frame<'_>, id: ExprId, literal: &Literal) -> Evaluated {
        Ok(match literal {
            Literal::Bool(value) => Value::Number(Numbers::bool(*value)),
            Literal::Int(text) => {
                let value = parse_int(text)
                    .ok_or_else(|| self.fail_at(frame, id, format!("`{text}` is no int")))?;
                Value::Number(Numbers::int(value))
            }
            Literal::Float(text) => {
                let digits = text.trim_end_matches(['f', 'F', 'd', 'D']);
                let value: f64 = digits
                    .parse()
                    .map_err(|_| self.fail_at(frame, id, format!("`{text}` is no float")))?;
                Value::Number(Numbers::float(value as f32 as f64))
            }
            Literal::String(text) => Value::String(text.clone()),
            Literal::IntensityMode(name) => Value::Enum {
                ty: None,
                value: i32::from(name == "intensity_power"),
            },
        })
    }

    fn name(&mut self, frame: &mut Frame<'a>, id: ExprId) -> Evaluated {
        match frame.item.typed.name(id) {
            Some(NameMeaning::Local {
                kind: LocalKind::SizeIdentifier,
                ..
            }) => {
                let size = match &frame.item.body[id] {
                    Expr::Name(path) => path.segments.last().and_then(|name| frame.sizes.get(name)),
                    _ => None,
                };
                size.map(|size| Value::Number(Numbers::int(*size as i64)))
                    .ok_or_else(|| self.fail_at(frame, id, "the array's size is not known"))
            }
            Some(NameMeaning::Local { declaration, .. }) => {
                let key = (declaration.start, declaration.end);
                if let Some(statement) = frame.pending.get(&key).copied() {
                    // A failure leaves the declaration pending, for the
                    // next use to fail the same way (or to fall back).
                    self.declare(frame, statement, Some(key))?;
                    // A value taken at the parameters' defaults serves only
                    // the input that fell back.
                    if self.fold_parameters {
                        return frame.locals.remove(&key).ok_or_else(|| {
                            self.fail_at(frame, id, "the value is used before it is set")
                        });
                    }
                    frame.pending.remove(&key);
                }
                let value =
                    frame.locals.get(&key).cloned().ok_or_else(|| {
                        self.fail_at(frame, id, "the value is used before it is set")
                    })?;
                match value {
                    Value::Dynamic(dynamic) if self.fold_parameters => match dynamic.at_defaults {
                        Some(numbers) => Ok(Value::Number(numbers)),
                        None => Ok(Value::Dynamic(dynamic)),
                    },
                    value => Ok(value),
                }
            }
            Some(NameMeaning::Item(item)) => {
                let item = *item;
                let kind = self
                    .program
                    .items(item.file)
                    .get(item.index)
                    .map(|d| d.kind);
                let ty = frame.item.typed.type_of(id).cloned();
                match kind {
                    Some(ItemKind::Constant) => self.module_constant(frame, id, item),
                    Some(ItemKind::EnumValue) => {
                        let value = self.program.item_value(item).ok_or_else(|| {
                            self.fail_at(frame, id, "the constant's value is not known")
                        })?;
                        self.constant(frame, id, &value, ty.as_ref())
                    }
                    _ => Err(self.fail_at(frame, id, "only values are compiled here")),
                }
            }
            _ => Err(self.fail_at(frame, id, "the name does not resolve")),
        }
    }

    /// The value of a module-level constant (6.5), evaluated from its
    /// declaration once per compile.
    fn module_constant(&mut self, frame: &Frame<'_>, id: ExprId, item: ItemRef) -> Evaluated {
        if let Some(value) = self.constants.get(&item) {
            return Ok(value.clone());
        }
        let mut declaration = self
            .frame(item)
            .ok_or_else(|| self.fail_at(frame, id, "the constant's declaration is not known"))?;
        let name = declaration.item.declaration.name.clone();
        let statement = declaration.item.body.roots.declaration;
        let declarator = statement.and_then(|statement| match &declaration.item.body[statement] {
            Stmt::Variables { declarators, .. } => {
                declarators.iter().find(|d| d.name == name).cloned()
            }
            _ => None,
        });
        let Some(declarator) = declarator else {
            return Err(self.fail_at(frame, id, "the constant's value is not known"));
        };
        let ty = declaration
            .item
            .typed
            .declared_type(&declarator.name_range)
            .cloned();
        let value = self.initial_value(
            &mut declaration,
            &declarator.initializer,
            declarator.name_range.clone(),
            ty.as_ref(),
        )?;
        let value = match &ty {
            Some(ty) => self.convert_value(ty, value).map_err(|message| {
                self.fail(&declaration, declarator.name_range.clone(), message)
            })?,
            None => value,
        };
        self.constants.insert(item, value.clone());
        Ok(value)
    }

    /// A value of the constant evaluator, as the compiler's.
    fn constant(
        &self,
        frame: &Frame<'_>,
        id: ExprId,
        value: &ConstValue,
        ty: Option<&Type>,
    ) -> Evaluated {
        let scalar = |value: &ConstValue| -> Option<(Kind, f64)> {
            Some(match value {
                ConstValue::Bool(b) => (Kind::Bool, f64::from(u8::from(*b))),
                ConstValue::Int(i) => (Kind::Int, f64::from(*i)),
                ConstValue::Float(f) => (Kind::Float, f64::from(*f)),
                ConstValue::Double(d) => (Kind::Float, *d as f32 as f64),
                _ => return None,
            })
        };
        if let Some(Type::Enum(item)) = ty
            && let ConstValue::Int(value) = value
        {
            return Ok(Value::Enum {
                ty: Some(*item),
                value: *value,
            });
        }
        Ok(match value {
            ConstValue::String(text) => Value::String(text.clone()),
            ConstValue::Color(rgb) => Value::Number(Numbers::color(rgb.map(f64::from))),
            ConstValue::Vector(elements) => {
                let parts: Option<Vec<(Kind, f64)>> = elements.iter().map(scalar).collect();
                let parts =
                    parts.ok_or_else(|| self.fail_at(frame, id, "a vector of non-numbers"))?;
                Value::Number(Numbers {
                    ty: NumType {
                        kind: parts.first().map_or(Kind::Float, |(kind, _)| *kind),
                        shape: Shape::Vector(parts.len() as u8),
                    },
                    values: parts.into_iter().map(|(_, v)| v).collect(),
                })
            }
            ConstValue::Array { values, .. } => {
                let element = match ty {
                    Some(Type::Array(element, _)) => Some(element.as_ref()),
                    _ => None,
                };
                Value::Array(
                    values
                        .iter()
                        .map(|value| self.constant(frame, id, value, element))
                        .collect::<Result<_, _>>()?,
                )
            }
            ConstValue::Struct { fields, .. } => {
                let struct_type = match ty {
                    Some(Type::Struct(item)) => StructType::User(*item),
                    _ => return Err(self.fail_at(frame, id, "a struct constant of unknown type")),
                };
                Value::Struct {
                    ty: struct_type,
                    fields: fields
                        .iter()
                        .map(|(name, value)| {
                            Ok((name.clone(), self.constant(frame, id, value, None)?))
                        })
                        .collect::<Result<_, Failure>>()?,
                }
            }
            ConstValue::Matrix(_) => {
                return Err(self.fail_at(frame, id, "matrix constants are not compiled yet"));
            }
            other => {
                let (kind, v) = scalar(other).unwrap_or((Kind::Float, 0.0));
                Value::Number(Numbers {
                    ty: NumType::scalar(kind),
                    values: vec![v],
                })
            }
        })
    }

    // ---- calls -------------------------------------------------------

    fn call(
        &mut self,
        frame: &mut Frame<'a>,
        id: ExprId,
        callee: &Callee,
        arguments: &[Argument],
    ) -> Evaluated {
        let result_type = frame.item.typed.type_of(id).cloned();
        if let Some(item) = frame.item.typed.callee(id) {
            let file = item.file;
            if let Some(module) = self.program.standard_module(file) {
                let name = self
                    .program
                    .items(file)
                    .get(item.index)
                    .map(|d| d.name.clone())
                    .unwrap_or_default();
                let values = self.arguments(
                    frame,
                    arguments,
                    module == mdl_analysis::program::StandardModule::Df,
                )?;
                return standard::call(self, frame, id, item, module, &name, values, result_type);
            }
            let values = self.arguments(frame, arguments, false)?;
            let warnings = self.warnings.len();
            let value = match self.call_item(frame, id, item, values.clone()) {
                Err(failure) if failure.needs_code => {
                    self.warnings.truncate(warnings);
                    self.depth += 1;
                    let value = self.generated_call(frame, id, item, values);
                    self.depth -= 1;
                    value?
                }
                other => other?,
            };
            return self.convert(frame, id, value, result_type);
        }
        if let Callee::Expr(_) | Callee::Operator(_) = callee {
            return Err(self.fail_at(frame, id, "only calls by name are compiled"));
        }
        let material_struct = matches!(
            result_type,
            Some(
                Type::Material
                    | Type::MaterialSurface
                    | Type::MaterialEmission
                    | Type::MaterialVolume
                    | Type::MaterialGeometry
            )
        );
        let values = self.arguments(frame, arguments, material_struct)?;
        let Some(ty) = result_type else {
            return Err(self.fail_at(frame, id, "the call's type is not known"));
        };
        let range = frame.range(id);
        self.construct_at(frame, range, &ty, values)
    }

    /// The arguments' values with their names. For the distribution
    /// functions an argument that cannot follow the parameters in the
    /// shader yet is taken at the parameters' defaults, and one that
    /// cannot be compiled at all is left out (its parameter's default
    /// applies), each with a warning: the rest of the material renders.
    pub fn arguments(
        &mut self,
        frame: &mut Frame<'a>,
        arguments: &[Argument],
        fall_back: bool,
    ) -> Result<Arguments, Failure> {
        let mut values = Vec::new();
        for argument in arguments {
            let value = match self.expression(frame, argument.value) {
                Ok(value) => value,
                Err(failure) if fall_back && !self.fold_parameters => {
                    let folded = self.at_parameter_defaults(|evaluator| {
                        evaluator.expression(frame, argument.value)
                    });
                    match folded {
                        Ok(value) if !matches!(value, Value::Dynamic(_)) => {
                            self.warn(Failure {
                                message: format!(
                                    "{}; the input is compiled at the parameters' defaults, so editing them does not change it",
                                    failure.message
                                ),
                                ..failure
                            });
                            value
                        }
                        _ => {
                            self.warn(Failure {
                                message: format!(
                                    "{}; the input is left at its default",
                                    failure.message
                                ),
                                ..failure
                            });
                            values.push((argument.name.clone(), None));
                            continue;
                        }
                    }
                }
                Err(failure) => return Err(failure),
            };
            values.push((argument.name.clone(), Some(value)));
        }
        Ok(values)
    }

    /// Binds arguments to a declaration's parameters (positional, then
    /// named; defaults for the rest, evaluated in the callee, 12.5).
    pub fn bind(
        &mut self,
        frame: &mut Frame<'a>,
        id: ExprId,
        callee: &mut Frame<'a>,
        arguments: Arguments,
    ) -> Result<(), Failure> {
        let parameters = &callee.item.body.roots.parameters;
        let names: Vec<&str> = parameters.iter().map(|p| p.name.as_str()).collect();
        let mut given = match_arguments(&names, arguments)
            .ok_or_else(|| self.fail_at(frame, id, "an argument matches no parameter"))?;
        for (index, parameter) in parameters.iter().enumerate() {
            let key = (parameter.name_range.start, parameter.name_range.end);
            let ty = callee
                .item
                .typed
                .declared_type(&parameter.name_range)
                .cloned();
            let given = given[index].take();
            let value = match (given, &parameter.default) {
                (Some(Some(value)), _) => value,
                (None, Initializer::None) => {
                    return Err(self.fail_at(
                        frame,
                        id,
                        format!("no argument for the parameter `{}`", parameter.name),
                    ));
                }
                // The default, or the zero value of the type for an
                // argument left out where the parameter has no default.
                (_, initializer) => self.initial_value(
                    callee,
                    initializer,
                    parameter.name_range.clone(),
                    ty.as_ref(),
                )?,
            };
            if let (Some(size), Value::Array(elements)) = (deferred_size(&parameter.ty), &value) {
                callee.sizes.insert(size.to_string(), elements.len());
            }
            let value = self.convert(frame, id, value, ty)?;
            callee.locals.insert(key, share(value));
        }
        Ok(())
    }

    /// Calls a function or material of a module (not a standard one).
    pub fn call_item(
        &mut self,
        frame: &mut Frame<'a>,
        id: ExprId,
        item: ItemRef,
        arguments: Arguments,
    ) -> Evaluated {
        if self.depth >= MAX_CALL_DEPTH {
            return Err(self.fail_at(frame, id, "calls nest deeper than the compiler follows"));
        }
        let mut callee = self
            .frame(item)
            .ok_or_else(|| self.fail_at(frame, id, "the called declaration is not known"))?;
        if callee.item.declaration.kind == ItemKind::Variant && !arguments.is_empty() {
            return Err(self.fail_at(
                frame,
                id,
                "calls of variants with arguments are not compiled yet",
            ));
        }
        self.bind(frame, id, &mut callee, arguments)?;
        self.depth += 1;
        let result = self.run_body(&mut callee);
        self.depth -= 1;
        result
    }

    /// Runs a bound frame's body to its value.
    pub fn run_body(&mut self, frame: &mut Frame<'a>) -> Evaluated {
        match frame.item.body.roots.body.clone() {
            Some(BodyRoot::Expr(expr)) => self.expression(frame, expr),
            Some(BodyRoot::Block(block)) => match self.statement(frame, block)? {
                Flow::Return(value) => Ok(value),
                _ => Err(self.fail(
                    frame,
                    frame.item.body.source_map.stmt_range(block),
                    "the function ends without returning a value",
                )),
            },
            None => Err(self.fail(
                frame,
                frame.item.declaration.name_in_unit.clone(),
                format!("`{}` has no body to compile", frame.item.declaration.name),
            )),
        }
    }

    // ---- statements --------------------------------------------------

    fn statement(&mut self, frame: &mut Frame<'a>, id: StmtId) -> Result<Flow, Failure> {
        let body = frame.item.body;
        match &body[id] {
            Stmt::Missing => Err(self.fail(
                frame,
                body.source_map.stmt_range(id),
                "the statement is missing",
            )),
            Stmt::Expr(expr) => {
                if let Some(expr) = expr {
                    self.expression(frame, *expr)?;
                }
                Ok(Flow::Normal)
            }
            Stmt::Variables { .. } => {
                self.declare(frame, id, None)?;
                Ok(Flow::Normal)
            }
            Stmt::LocalType => Ok(Flow::Normal),
            Stmt::Block(statements) => {
                for statement in statements.clone() {
                    match self.statement(frame, statement)? {
                        Flow::Normal => {}
                        other => return Ok(other),
                    }
                }
                Ok(Flow::Normal)
            }
            Stmt::If {
                condition,
                then,
                otherwise,
            } => {
                let (then, otherwise) = (*then, *otherwise);
                if self.condition(frame, *condition)? {
                    self.statement(frame, then)
                } else if let Some(otherwise) = otherwise {
                    self.statement(frame, otherwise)
                } else {
                    Ok(Flow::Normal)
                }
            }
            Stmt::Switch { condition, cases } => {
                let cases = cases.clone();
                let value = self.expression(frame, *condition)?;
                let value = self.known_int(frame, *condition, &value)?;
                let mut matched = None;
                for (index, case) in cases.iter().enumerate() {
                    if let Some(label) = case.value {
                        let label_value = self.expression(frame, label)?;
                        if self.known_int(frame, label, &label_value)? == value {
                            matched = Some(index);
                            break;
                        }
                    }
                }
                let matched =
                    matched.or_else(|| cases.iter().position(|case| case.value.is_none()));
                let Some(first) = matched else {
                    return Ok(Flow::Normal);
                };
                // Control falls through to the next case (12.9).
                for case in &cases[first..] {
                    for statement in case.body.clone() {
                        match self.statement(frame, statement)? {
                            Flow::Normal => {}
                            Flow::Break => return Ok(Flow::Normal),
                            other => return Ok(other),
                        }
                    }
                }
                Ok(Flow::Normal)
            }
            Stmt::While { condition, body } => {
                let (condition, body) = (*condition, *body);
                while self.condition(frame, condition)? {
                    match self.statement(frame, body)? {
                        Flow::Break => break,
                        Flow::Return(value) => return Ok(Flow::Return(value)),
                        Flow::Normal | Flow::Continue => {}
                    }
                }
                Ok(Flow::Normal)
            }
            Stmt::DoWhile { body, condition } => {
                let (condition, body) = (*condition, *body);
                loop {
                    match self.statement(frame, body)? {
                        Flow::Break => break,
                        Flow::Return(value) => return Ok(Flow::Return(value)),
                        Flow::Normal | Flow::Continue => {}
                    }
                    if !self.condition(frame, condition)? {
                        break;
                    }
                }
                Ok(Flow::Normal)
            }
            Stmt::For {
                initializer,
                condition,
                update,
                body,
            } => {
                let (condition, update, body) = (*condition, *update, *body);
                if let Some(initializer) = initializer {
                    self.statement(frame, *initializer)?;
                }
                loop {
                    if let Some(condition) = condition
                        && !self.condition(frame, condition)?
                    {
                        break;
                    }
                    match self.statement(frame, body)? {
                        Flow::Break => break,
                        Flow::Return(value) => return Ok(Flow::Return(value)),
                        Flow::Normal | Flow::Continue => {}
                    }
                    if let Some(update) = update {
                        self.expression(frame, update)?;
                    }
                }
                Ok(Flow::Normal)
            }
            Stmt::Break => Ok(Flow::Break),
            Stmt::Continue => Ok(Flow::Continue),
            Stmt::Return(value) => {
                let value = match value {
                    Some(value) => self.expression(frame, *value)?,
                    None => Value::Number(Numbers::bool(false)),
                };
                Ok(Flow::Return(value))
            }
        }
    }

    /// Evaluates the declarators of a declaration into locals: all of
    /// them, or the one whose name spans `only`.
    fn declare(
        &mut self,
        frame: &mut Frame<'a>,
        id: StmtId,
        only: Option<(usize, usize)>,
    ) -> Result<(), Failure> {
        let Stmt::Variables { declarators, .. } = &frame.item.body[id] else {
            return Ok(());
        };
        for declarator in declarators {
            let key = (declarator.name_range.start, declarator.name_range.end);
            if only.is_some_and(|only| only != key) {
                continue;
            }
            let ty = frame
                .item
                .typed
                .declared_type(&declarator.name_range)
                .cloned();
            let value = self.initial_value(
                frame,
                &declarator.initializer,
                declarator.name_range.clone(),
                ty.as_ref(),
            )?;
            let value = match ty {
                Some(ty) => self
                    .convert_value(&ty, value)
                    .map_err(|message| self.fail(frame, declarator.name_range.clone(), message))?,
                None => value,
            };
            frame.locals.insert(key, share(value));
        }
        Ok(())
    }

    /// The value an initializer gives the local or parameter of type `ty`
    /// whose name spans `name_range`: its expression's, its constructor's
    /// (`T x(a, b)`), or without one the zero value of the type.
    pub fn initial_value(
        &mut self,
        frame: &mut Frame<'a>,
        initializer: &Initializer,
        name_range: Range<usize>,
        ty: Option<&Type>,
    ) -> Evaluated {
        let arguments = match initializer {
            Initializer::Value(value) => return self.expression(frame, *value),
            Initializer::Arguments(arguments) => self.arguments(frame, arguments, false)?,
            Initializer::None => Vec::new(),
        };
        let ty = ty
            .cloned()
            .ok_or_else(|| self.fail(frame, name_range.clone(), "the type is not known"))?;
        self.construct_at(frame, name_range, &ty, arguments)
    }

    /// A condition of a statement: known when the material compiles.
    fn condition(&mut self, frame: &mut Frame<'a>, id: ExprId) -> Result<bool, Failure> {
        let value = self.expression(frame, id)?;
        match value {
            Value::Number(numbers) => numbers
                .as_bool()
                .ok_or_else(|| self.fail_at(frame, id, "a condition is not a scalar")),
            Value::Dynamic(_) => Err(self.fail_needs_code(
                frame,
                id,
                "a statement whose condition depends on the shading state or a parameter is compiled only inside a function",
            )),
            other => Err(self.fail_at(frame, id, format!("a condition is {}", other.describe()))),
        }
    }

    fn known_int(&self, frame: &Frame<'_>, id: ExprId, value: &Value) -> Result<i64, Failure> {
        match value {
            Value::Number(numbers) if numbers.values.len() == 1 => Ok(numbers.values[0] as i64),
            Value::Enum { value, .. } => Ok(i64::from(*value)),
            Value::Dynamic(_) => Err(self.fail_needs_code(
                frame,
                id,
                "a case or an element selected by a value known only when the shader runs is compiled only inside a function",
            )),
            _ => Err(self.fail_at(frame, id, "a `switch` selects by an int or an enum")),
        }
    }

    /// Stores into a local, a field of one or an element of one.
    fn assign(
        &mut self,
        frame: &mut Frame<'a>,
        target: ExprId,
        value: Value,
    ) -> Result<(), Failure> {
        if frame.emit.is_some() {
            return self.emit_assignment(frame, target, value);
        }
        let body = frame.item.body;
        match &body[target] {
            Expr::Name(_) => match frame.item.typed.name(target) {
                Some(NameMeaning::Local { declaration, .. }) => {
                    frame
                        .locals
                        .insert((declaration.start, declaration.end), share(value));
                    Ok(())
                }
                _ => Err(self.fail_at(frame, target, "only locals can be assigned")),
            },
            Expr::Member { object, member } => {
                let (object, member) = (*object, member.clone());
                let mut whole = self.expression(frame, object)?;
                match &mut whole {
                    Value::Struct { fields, .. } => {
                        let Some(slot) = fields.iter_mut().find(|(name, _)| *name == member) else {
                            return Err(self.fail_at(frame, target, "no such field"));
                        };
                        slot.1 = value;
                    }
                    Value::Number(_) | Value::Dynamic(_) => {
                        let index = component_index(&member)
                            .ok_or_else(|| self.fail_at(frame, target, "no such component"))?;
                        whole = self.with_component(frame, target, whole, index, value)?;
                    }
                    _ => return Err(self.fail_at(frame, target, "the value has no members")),
                }
                self.assign(frame, object, whole)
            }
            Expr::Index { object, index } => {
                let (object, index) = (*object, *index);
                let mut whole = self.expression(frame, object)?;
                let position = self.expression(frame, index)?;
                let position = self.known_int(frame, index, &position)?;
                match &mut whole {
                    Value::Array(values) => {
                        let slot = usize::try_from(position)
                            .ok()
                            .and_then(|i| values.get_mut(i))
                            .ok_or_else(|| {
                                self.fail_at(frame, index, "the index is out of bounds")
                            })?;
                        *slot = value;
                    }
                    Value::Number(_) | Value::Dynamic(_) => {
                        whole =
                            self.with_component(frame, target, whole, position as usize, value)?;
                    }
                    _ => return Err(self.fail_at(frame, target, "the value cannot be indexed")),
                }
                self.assign(frame, object, whole)
            }
            _ => Err(self.fail_at(frame, target, "the target cannot be assigned")),
        }
    }

    // ---- members, indexing, operators --------------------------------

    fn member(&mut self, frame: &Frame<'_>, id: ExprId, object: Value, member: &str) -> Evaluated {
        match &object {
            Value::Struct { .. } => object
                .field(member)
                .cloned()
                .ok_or_else(|| self.fail_at(frame, id, format!("no field `{member}`"))),
            Value::Number(_) | Value::Dynamic(_) => {
                let index = component_index(member)
                    .ok_or_else(|| self.fail_at(frame, id, format!("no component `{member}`")))?;
                self.component(frame, id, object, index)
            }
            _ => Err(self.fail_at(frame, id, format!("{} has no members", object.describe()))),
        }
    }

    fn index(
        &mut self,
        frame: &mut Frame<'a>,
        id: ExprId,
        object: Value,
        index: Value,
    ) -> Evaluated {
        let position = match &index {
            Value::Number(numbers) if numbers.values.len() == 1 => numbers.values[0] as i64,
            Value::Dynamic(_) => return self.dynamic_element(frame, id, object, index),
            _ => return Err(self.fail_at(frame, id, "an index is an int")),
        };
        match object {
            Value::Array(values) => usize::try_from(position)
                .ok()
                .and_then(|i| values.get(i).cloned())
                .ok_or_else(|| {
                    self.fail_at(frame, id, format!("the index {position} is out of bounds"))
                }),
            Value::Number(numbers) if matches!(numbers.ty.shape, Shape::Matrix(..)) => {
                let Shape::Matrix(columns, rows) = numbers.ty.shape else {
                    unreachable!("matched a matrix");
                };
                let column = usize::try_from(position)
                    .ok()
                    .filter(|column| *column < columns as usize)
                    .ok_or_else(|| {
                        self.fail_at(frame, id, format!("the index {position} is out of bounds"))
                    })?;
                let rows = rows as usize;
                Ok(Value::Number(Numbers {
                    ty: NumType {
                        kind: numbers.ty.kind,
                        shape: Shape::Vector(rows as u8),
                    },
                    values: numbers.values[column * rows..(column + 1) * rows].to_vec(),
                }))
            }
            // A matrix's column (6.9), known only when the shader runs.
            Value::Dynamic(dynamic) if matches!(dynamic.ty.shape, Shape::Matrix(..)) => {
                let Shape::Matrix(columns, rows) = dynamic.ty.shape else {
                    unreachable!("matched a matrix");
                };
                if !(0..i64::from(columns)).contains(&position) {
                    return Err(self.fail_at(
                        frame,
                        id,
                        format!("the index {position} is out of bounds"),
                    ));
                }
                let column = NumType {
                    kind: dynamic.ty.kind,
                    shape: Shape::Vector(rows),
                };
                Ok(Value::Dynamic(Box::new(Dynamic {
                    at_defaults: dynamic.at_defaults.as_ref().map(|numbers| Numbers {
                        ty: column,
                        values: numbers.values[position as usize * rows as usize
                            ..(position as usize + 1) * rows as usize]
                            .to_vec(),
                    }),
                    code: Code::Element {
                        object: Box::new(Typed {
                            code: dynamic.code,
                            ty: dynamic.ty,
                        }),
                        index: Box::new(Typed::constant(Numbers::int(position))),
                    },
                    ty: column,
                })))
            }
            object @ (Value::Number(_) | Value::Dynamic(_)) => {
                self.component(frame, id, object, position.max(0) as usize)
            }
            other => {
                Err(self.fail_at(frame, id, format!("{} cannot be indexed", other.describe())))
            }
        }
    }

    fn component(&self, frame: &Frame<'_>, id: ExprId, object: Value, index: usize) -> Evaluated {
        match object {
            Value::Number(numbers) => {
                let value = *numbers
                    .values
                    .get(index)
                    .ok_or_else(|| self.fail_at(frame, id, "no such component"))?;
                Ok(Value::Number(Numbers {
                    ty: NumType::scalar(numbers.ty.kind),
                    values: vec![value],
                }))
            }
            Value::Dynamic(dynamic) => {
                if index >= dynamic.ty.shape.len() {
                    return Err(self.fail_at(frame, id, "no such component"));
                }
                let ty = NumType::scalar(dynamic.ty.kind);
                Ok(Value::Dynamic(Box::new(Dynamic {
                    at_defaults: dynamic.at_defaults.as_ref().map(|numbers| Numbers {
                        ty,
                        values: vec![numbers.values[index]],
                    }),
                    code: Code::Component {
                        object: Box::new(Typed {
                            code: dynamic.code,
                            ty: dynamic.ty,
                        }),
                        index: index as u8,
                    },
                    ty,
                })))
            }
            _ => Err(self.fail_at(frame, id, "no components")),
        }
    }

    fn with_component(
        &mut self,
        frame: &Frame<'_>,
        id: ExprId,
        whole: Value,
        index: usize,
        value: Value,
    ) -> Evaluated {
        let Some(ty) = whole.num_type() else {
            return Err(self.fail_at(frame, id, "no components"));
        };
        let count = ty.shape.len();
        if index >= count {
            return Err(self.fail_at(frame, id, "no such component"));
        }
        let parts: Vec<Value> = (0..count)
            .map(|i| {
                if i == index {
                    Ok(value.clone())
                } else {
                    self.component(frame, id, whole.clone(), i)
                }
            })
            .collect::<Result<_, _>>()?;
        self.combine(
            frame,
            frame.range(id),
            ty,
            parts,
            Code::Construct,
            |values| Some(values.iter().map(|n| n.values[0]).collect()),
        )
    }

    fn unary(
        &mut self,
        frame: &Frame<'_>,
        id: ExprId,
        op: UnaryOperator,
        operand: Value,
    ) -> Evaluated {
        let Some(ty) = operand.num_type() else {
            return Err(self.fail_at(frame, id, format!("an operator on {}", operand.describe())));
        };
        let (symbol, fold): (&'static str, fn(f64) -> f64) = match op {
            UnaryOperator::Negate => ("-", |v| -v),
            UnaryOperator::Plus => ("", |v| v),
            UnaryOperator::Not => ("!", |v| f64::from(u8::from(v == 0.0))),
            UnaryOperator::Complement => ("~", |v| !(v as i64 as i32) as f64),
            UnaryOperator::Step => {
                return Err(self.fail_at(frame, id, "`++` and `--` apply to names"));
            }
        };
        self.combine(
            frame,
            frame.range(id),
            ty,
            vec![operand],
            |mut arguments| Code::Unary {
                op: symbol,
                operand: Box::new(arguments.remove(0)),
            },
            |values| Some(values[0].values.iter().map(|v| fold(*v)).collect()),
        )
    }

    pub fn binary(
        &mut self,
        frame: &Frame<'_>,
        id: ExprId,
        op: BinaryOperator,
        left: Value,
        right: Value,
        result: Option<NumType>,
    ) -> Evaluated {
        if let (Value::String(a), Value::String(b)) = (&left, &right) {
            let value = match op {
                BinaryOperator::Equal => a == b,
                BinaryOperator::NotEqual => a != b,
                _ => return Err(self.fail_at(frame, id, "strings only compare")),
            };
            return Ok(Value::Number(Numbers::bool(value)));
        }
        if let (Value::Enum { value: a, .. }, Value::Enum { value: b, .. }) = (&left, &right) {
            let value = match op {
                BinaryOperator::Equal => a == b,
                BinaryOperator::NotEqual => a != b,
                _ => return Err(self.fail_at(frame, id, "enums only compare")),
            };
            return Ok(Value::Number(Numbers::bool(value)));
        }
        let left = enum_as_int(left);
        let right = enum_as_int(right);
        let (Some(left_type), Some(right_type)) = (left.num_type(), right.num_type()) else {
            return Err(self.fail_at(
                frame,
                id,
                format!(
                    "an operator on {} and {}",
                    left.describe(),
                    right.describe()
                ),
            ));
        };
        use BinaryOperator as B;
        let comparison = matches!(
            op,
            B::Equal | B::NotEqual | B::Less | B::LessEqual | B::Greater | B::GreaterEqual
        );
        let logical = matches!(op, B::LogicalAnd | B::LogicalOr);
        if matches!(left_type.shape, Shape::Matrix(..))
            || matches!(right_type.shape, Shape::Matrix(..))
        {
            return self.matrix_binary(frame, id, op, left, right, left_type, right_type);
        }
        let bitwise = matches!(op, B::BitAnd | B::BitOr | B::BitXor);
        // Operands meet in one element kind: int and bool widen to float;
        // a bitwise operation typed `int` computes on ints.
        let kind = if logical {
            Kind::Bool
        } else if bitwise && result.is_some_and(|ty| ty.kind == Kind::Int) {
            Kind::Int
        } else if left_type.kind == Kind::Float || right_type.kind == Kind::Float {
            Kind::Float
        } else if left_type.kind == Kind::Int || right_type.kind == Kind::Int {
            Kind::Int
        } else {
            Kind::Bool
        };
        let shape_of = |ty: NumType| ty.shape;
        let wide = if left_type.shape != Shape::Scalar {
            shape_of(left_type)
        } else {
            shape_of(right_type)
        };
        let result = if comparison || logical {
            NumType::BOOL
        } else if bitwise && kind == Kind::Bool {
            NumType { kind, shape: wide }
        } else {
            result.unwrap_or(NumType { kind, shape: wide })
        };
        let left = self.coerce(frame, id, left, left_type.with_kind(kind))?;
        let right = self.coerce(frame, id, right, right_type.with_kind(kind))?;
        let (symbol, fold): (&'static str, fn(f64, f64) -> f64) = match op {
            B::Add => ("+", |a, b| a + b),
            B::Subtract => ("-", |a, b| a - b),
            B::Multiply => ("*", |a, b| a * b),
            B::Divide if kind == Kind::Int => {
                ("/", |a, b| if b == 0.0 { 0.0 } else { (a / b).trunc() })
            }
            B::Divide => ("/", |a, b| a / b),
            B::Modulo if kind == Kind::Int => ("%", |a, b| if b == 0.0 { 0.0 } else { a % b }),
            B::Modulo => ("%", |a, b| a % b),
            B::Equal => ("==", |a, b| f64::from(u8::from(a == b))),
            B::NotEqual => ("!=", |a, b| f64::from(u8::from(a != b))),
            B::Less => ("<", |a, b| f64::from(u8::from(a < b))),
            B::LessEqual => ("<=", |a, b| f64::from(u8::from(a <= b))),
            B::Greater => (">", |a, b| f64::from(u8::from(a > b))),
            B::GreaterEqual => (">=", |a, b| f64::from(u8::from(a >= b))),
            B::LogicalAnd => ("&&", |a, b| f64::from(u8::from(a != 0.0 && b != 0.0))),
            B::LogicalOr => ("||", |a, b| f64::from(u8::from(a != 0.0 || b != 0.0))),
            B::BitAnd => ("&", |a, b| ((a as i64 as i32) & (b as i64 as i32)) as f64),
            B::BitOr => ("|", |a, b| ((a as i64 as i32) | (b as i64 as i32)) as f64),
            // WGSL has no `^` of bools; for them it is `!=`.
            B::BitXor if kind == Kind::Bool => {
                ("!=", |a, b| f64::from(u8::from((a != 0.0) != (b != 0.0))))
            }
            B::BitXor => ("^", |a, b| ((a as i64 as i32) ^ (b as i64 as i32)) as f64),
            B::ShiftLeft => ("<<", |a, b| {
                ((a as i64 as i32).wrapping_shl(b as u32)) as f64
            }),
            B::ShiftRight => (">>", |a, b| {
                ((a as i64 as i32).wrapping_shr(b as u32)) as f64
            }),
            B::ShiftRightUnsigned => (">>", |a, b| {
                ((a as i64 as u32).wrapping_shr(b as u32)) as f64
            }),
        };
        let int_result = result.kind == Kind::Int;
        let vector_compare = comparison && wide != Shape::Scalar;
        self.combine(
            frame,
            frame.range(id),
            result,
            vec![left, right],
            |mut arguments| {
                let right = arguments.pop().expect("two operands");
                let left = arguments.pop().expect("two operands");
                // WGSL shifts by a `u32`.
                let right = if matches!(symbol, "<<" | ">>") {
                    Typed {
                        code: Code::Call {
                            function: "u32",
                            arguments: vec![right],
                        },
                        ty: NumType::INT,
                    }
                } else {
                    right
                };
                Code::Binary {
                    op: symbol,
                    left: Box::new(left),
                    right: Box::new(right),
                }
            },
            move |values| {
                let (a, b) = (&values[0].values, &values[1].values);
                let count = a.len().max(b.len());
                let at = |v: &Vec<f64>, i: usize| if v.len() == 1 { v[0] } else { v[i] };
                let mut out: Vec<f64> = (0..count)
                    .map(|i| {
                        let v = fold(at(a, i), at(b, i));
                        if int_result {
                            (v as i64 as i32) as f64
                        } else {
                            v
                        }
                    })
                    .collect();
                if vector_compare {
                    let all = out.iter().all(|v| *v != 0.0);
                    let any = out.iter().any(|v| *v != 0.0);
                    out = vec![f64::from(u8::from(if symbol == "!=" { any } else { all }))];
                }
                Some(out)
            },
        )
    }

    /// Matrix arithmetic (6.9): products of matrices and vectors as
    /// linear algebra has them, sums component by component, scaling.
    /// WGSL's operators mean the same, so only the fold differs by case.
    #[allow(clippy::too_many_arguments)]
    fn matrix_binary(
        &mut self,
        frame: &Frame<'_>,
        id: ExprId,
        op: BinaryOperator,
        left: Value,
        right: Value,
        left_type: NumType,
        right_type: NumType,
    ) -> Evaluated {
        type Fold = Box<dyn Fn(&[f64], &[f64]) -> Vec<f64>>;
        let at = |v: &[f64], i: usize| if v.len() == 1 { v[0] } else { v[i] };
        let (shape, symbol, fold): (Shape, &'static str, Fold) =
            match (op, left_type.shape, right_type.shape) {
                (BinaryOperator::Multiply, Shape::Matrix(columns, rows), Shape::Vector(n))
                    if n == columns =>
                {
                    let (columns, rows) = (columns as usize, rows as usize);
                    let fold = move |m: &[f64], v: &[f64]| {
                        (0..rows)
                            .map(|r| (0..columns).map(|c| m[c * rows + r] * v[c]).sum())
                            .collect()
                    };
                    (Shape::Vector(rows as u8), "*", Box::new(fold))
                }
                (BinaryOperator::Multiply, Shape::Vector(n), Shape::Matrix(columns, rows))
                    if n == rows =>
                {
                    let (columns, rows) = (columns as usize, rows as usize);
                    let fold = move |v: &[f64], m: &[f64]| {
                        (0..columns)
                            .map(|c| (0..rows).map(|r| v[r] * m[c * rows + r]).sum())
                            .collect()
                    };
                    (Shape::Vector(columns as u8), "*", Box::new(fold))
                }
                (BinaryOperator::Multiply, Shape::Matrix(k1, rows), Shape::Matrix(columns, k2))
                    if k1 == k2 =>
                {
                    let (k, rows_n, columns_n) = (k1 as usize, rows as usize, columns as usize);
                    let fold = move |a: &[f64], b: &[f64]| {
                        (0..columns_n)
                            .flat_map(|c| {
                                (0..rows_n).map(move |r| {
                                    (0..k).map(|i| a[i * rows_n + r] * b[c * k + i]).sum()
                                })
                            })
                            .collect()
                    };
                    (Shape::Matrix(columns, rows), "*", Box::new(fold))
                }
                (BinaryOperator::Add | BinaryOperator::Subtract, a, b) if a == b => {
                    let subtract = op == BinaryOperator::Subtract;
                    let fold = move |x: &[f64], y: &[f64]| {
                        x.iter()
                            .zip(y)
                            .map(|(x, y)| if subtract { x - y } else { x + y })
                            .collect()
                    };
                    (a, if subtract { "-" } else { "+" }, Box::new(fold))
                }
                (
                    BinaryOperator::Multiply | BinaryOperator::Divide,
                    shape @ Shape::Matrix(..),
                    Shape::Scalar,
                )
                | (BinaryOperator::Multiply, Shape::Scalar, shape @ Shape::Matrix(..)) => {
                    let divide = op == BinaryOperator::Divide;
                    let fold = move |x: &[f64], y: &[f64]| {
                        (0..x.len().max(y.len()))
                            .map(|i| {
                                if divide {
                                    at(x, i) / at(y, i)
                                } else {
                                    at(x, i) * at(y, i)
                                }
                            })
                            .collect()
                    };
                    (shape, if divide { "/" } else { "*" }, Box::new(fold))
                }
                _ => return Err(self.fail_at(frame, id, "this matrix operation is not compiled")),
            };
        let left = self.coerce(frame, id, left, left_type.with_kind(Kind::Float))?;
        let right = self.coerce(frame, id, right, right_type.with_kind(Kind::Float))?;
        let ty = NumType {
            kind: Kind::Float,
            shape,
        };
        self.combine(
            frame,
            frame.range(id),
            ty,
            vec![left, right],
            |arguments| {
                let mut arguments = arguments.into_iter();
                Code::Binary {
                    op: symbol,
                    left: Box::new(arguments.next().expect("two operands")),
                    right: Box::new(arguments.next().expect("two operands")),
                }
            },
            move |numbers| Some(fold(&numbers[0].values, &numbers[1].values)),
        )
    }

    /// Applies an operation to numbers: folded when every operand is
    /// known, code of the intermediate form otherwise (with its value at
    /// the parameters' defaults where every operand has one).
    pub fn combine(
        &mut self,
        frame: &Frame<'_>,
        at: Range<usize>,
        ty: NumType,
        operands: Vec<Value>,
        code: impl FnOnce(Vec<Typed>) -> Code,
        fold: impl Fn(&[Numbers]) -> Option<Vec<f64>>,
    ) -> Evaluated {
        let mut known = Vec::new();
        let mut defaults = Vec::new();
        let mut typed = Vec::new();
        for operand in &operands {
            match operand {
                Value::Number(numbers) => {
                    known.push(numbers.clone());
                    defaults.push(numbers.clone());
                    typed.push(Typed::constant(numbers.clone()));
                }
                Value::Dynamic(dynamic) => {
                    if let Some(at) = &dynamic.at_defaults {
                        defaults.push(at.clone());
                    }
                    typed.push(Typed {
                        code: dynamic.code.clone(),
                        ty: dynamic.ty,
                    });
                }
                other => {
                    return Err(self.fail(
                        frame,
                        at.clone(),
                        format!("a number was expected, not {}", other.describe()),
                    ));
                }
            }
        }
        let folded = |numbers: &[Numbers]| -> Option<Numbers> {
            let values = fold(numbers)?;
            Numbers { ty, values }.convert(ty)
        };
        if known.len() == operands.len() {
            return folded(&known)
                .map(Value::Number)
                .ok_or_else(|| self.fail(frame, at.clone(), "the operation does not fold"));
        }
        let at_defaults = if defaults.len() == operands.len() {
            folded(&defaults)
        } else {
            None
        };
        Ok(Value::Dynamic(Box::new(Dynamic {
            code: code(typed),
            ty,
            at_defaults,
        })))
    }

    /// A number converted to `ty` (implicit conversions, 6.2).
    fn coerce(&mut self, frame: &Frame<'_>, id: ExprId, value: Value, ty: NumType) -> Evaluated {
        value
            .converted(ty)
            .map_err(|_| self.fail_at(frame, id, "the value does not convert"))
    }

    /// A value converted to the analysis' type, where it is a number.
    pub fn convert(
        &mut self,
        frame: &Frame<'_>,
        id: ExprId,
        value: Value,
        ty: Option<Type>,
    ) -> Evaluated {
        let Some(ty) = ty else {
            return Ok(value);
        };
        self.convert_value(&ty, value)
            .map_err(|message| self.fail_at(frame, id, message))
    }

    pub fn convert_value(&mut self, ty: &Type, value: Value) -> Result<Value, String> {
        match num_type(ty) {
            Some(target) => value
                .converted(target)
                .map_err(|_| "the value does not convert to its type".to_string()),
            None => Ok(value),
        }
    }

    pub fn num_type_of(&self, frame: &Frame<'_>, id: ExprId) -> Option<NumType> {
        frame.item.typed.type_of(id).and_then(num_type)
    }

    // ---- constructors ------------------------------------------------

    pub fn construct_at(
        &mut self,
        frame: &mut Frame<'a>,
        range: Range<usize>,
        ty: &Type,
        arguments: Arguments,
    ) -> Evaluated {
        if let Type::Material
        | Type::MaterialSurface
        | Type::MaterialEmission
        | Type::MaterialVolume
        | Type::MaterialGeometry = ty
        {
            return super::material_struct::construct(self, frame, range, ty, arguments);
        }
        let arguments = strict(arguments);
        if let Some(target) = num_type(ty) {
            return self.numeric_constructor(frame, range, target, arguments);
        }
        match ty {
            Type::Struct(item) => self.struct_constructor(frame, range, *item, arguments),
            Type::Bsdf | Type::Edf | Type::Vdf | Type::HairBsdf if arguments.is_empty() => {
                Ok(Value::Distribution(serde_json::json!({"kind": "black"})))
            }
            // Without elements an array of known size holds default
            // values (6.11).
            Type::Array(element, ArraySize::Immediate(size)) if arguments.is_empty() => {
                let element = self.construct_at(frame, range, element, Vec::new())?;
                Ok(Value::Array(vec![element; *size as usize]))
            }
            Type::Array(_, _) => Ok(Value::Array(
                arguments.into_iter().map(|(_, v)| v).collect(),
            )),
            Type::Texture(shape) => self.texture_constructor(frame, range, shape, arguments),
            Type::LightProfile | Type::BsdfMeasurement => {
                let path = match arguments.first() {
                    Some((_, Value::String(path))) => Some(path.clone()),
                    _ => None,
                };
                Ok(Value::Resource(path))
            }
            Type::Enum(item) => match arguments.into_iter().next() {
                Some((_, Value::Number(numbers))) => Ok(Value::Enum {
                    ty: Some(*item),
                    value: numbers.as_f64().unwrap_or(0.0) as i32,
                }),
                Some((_, value @ Value::Enum { .. })) => Ok(value),
                None => {
                    let first = self.program.items(item.file).iter().position(|d| {
                        d.kind == ItemKind::EnumValue && d.parent == Some(item.index)
                    });
                    let value = first
                        .and_then(|index| {
                            self.program.item_value(ItemRef {
                                file: item.file,
                                index,
                            })
                        })
                        .and_then(|value| match value {
                            ConstValue::Int(v) => Some(v),
                            _ => None,
                        })
                        .unwrap_or(0);
                    Ok(Value::Enum {
                        ty: Some(*item),
                        value,
                    })
                }
                Some(_) => Err(self.fail(frame, range, "the enum conversion is not compiled")),
            },
            Type::String if arguments.is_empty() => Ok(Value::String(String::new())),
            other => Err(self.fail(
                frame,
                range,
                format!(
                    "values of type `{}` are not compiled yet",
                    self.program.describe_type(other)
                ),
            )),
        }
    }

    /// `texture_2d(name, gamma)` (20.3): the file resolved as section 2.2
    /// says from the module that writes it. A texture that is not found,
    /// or of a shape the renderer does not have, is invalid, with a
    /// warning.
    fn texture_constructor(
        &mut self,
        frame: &Frame<'_>,
        range: Range<usize>,
        shape: &mdl_analysis::types::TextureShape,
        arguments: Vec<(Option<String>, Value)>,
    ) -> Evaluated {
        use crate::material::{Gamma, TextureFile, TextureTile};
        // `texture_2d(string name, gamma_mode gamma)` (20.3).
        let [name, gamma] = match_arguments(&["name", "gamma"], arguments)
            .and_then(|given| <[Option<Value>; 2]>::try_from(given).ok())
            .ok_or_else(|| self.fail(frame, range.clone(), "an argument matches no parameter"))?;
        let path = match name {
            Some(Value::String(path)) if !path.is_empty() => path,
            _ => return Ok(Value::Texture(None)),
        };
        if !matches!(shape, mdl_analysis::types::TextureShape::TwoD) {
            self.warn(self.fail(
                frame,
                range,
                "only `texture_2d` is rendered by the preview: this texture is invalid (lookups return 0)",
            ));
            return Ok(Value::Texture(None));
        }
        let gamma = match gamma {
            Some(Value::Enum { value: 1, .. }) => Gamma::Linear,
            Some(Value::Enum { value: 2, .. }) => Gamma::Srgb,
            _ => Gamma::Default,
        };
        // A uv-tileset (2.3); a frame sequence marker (MDL 1.7) in its
        // name is the first frame, which lookups without a frame read.
        let file = frame.item.item.file;
        if let Some(tileset) = self.program.resolve_tileset(file, &path, Some(0)) {
            let tiles = tileset
                .tiles
                .into_iter()
                .filter_map(|tile| {
                    Some(TextureTile {
                        u: i32::try_from(tile.u).ok()?,
                        v: i32::try_from(tile.v).ok()?,
                        path: tile.canonical,
                    })
                })
                .collect();
            return Ok(Value::Texture(Some(TextureFile { path, gamma, tiles })));
        }
        match self.program.resolve_resource(file, &path) {
            Some((_, canonical)) => Ok(Value::Texture(Some(TextureFile::image(canonical, gamma)))),
            None => {
                self.warn(self.fail(
                    frame,
                    range,
                    format!("the texture `{path}` is not found: it is invalid (lookups return 0)"),
                ));
                Ok(Value::Texture(None))
            }
        }
    }

    /// The index of a texture in the material's `textures`, added when
    /// new.
    pub fn texture_index(&mut self, texture: &crate::material::TextureFile) -> usize {
        match self.textures.iter().position(|known| known == texture) {
            Some(index) => index,
            None => {
                self.textures.push(texture.clone());
                self.textures.len() - 1
            }
        }
    }

    fn numeric_constructor(
        &mut self,
        frame: &Frame<'_>,
        range: Range<usize>,
        target: NumType,
        arguments: Vec<(Option<String>, Value)>,
    ) -> Evaluated {
        let values: Vec<Value> = arguments.into_iter().map(|(_, v)| enum_as_int(v)).collect();
        let fail = |this: &Self, message: &str| this.fail(frame, range.clone(), message);
        if values.is_empty() {
            return Ok(Value::Number(Numbers {
                ty: target,
                values: vec![0.0; target.shape.len()],
            }));
        }
        // One scalar sets a matrix's diagonal (6.9).
        if let (Shape::Matrix(columns, rows), [Value::Number(scalar)]) =
            (target.shape, values.as_slice())
            && scalar.values.len() == 1
        {
            let values = (0..columns as usize)
                .flat_map(|column| {
                    (0..rows as usize)
                        .map(move |row| if row == column { scalar.values[0] } else { 0.0 })
                })
                .collect();
            return Ok(Value::Number(Numbers { ty: target, values }));
        }
        // One value: a conversion, or a scalar filling every component.
        if let [value] = values.as_slice() {
            if value.num_type().is_none() {
                return Err(fail(self, "a number was expected"));
            }
            let value = values.into_iter().next().expect("one value");
            return value
                .converted(target)
                .map_err(|_| fail(self, "the value does not convert"));
        }
        let component_count: usize = values
            .iter()
            .map(|value| value.num_type().map_or(0, |ty| ty.shape.len()))
            .sum();
        if component_count != target.shape.len() {
            return Err(fail(self, "the components do not fill the type"));
        }
        let parts: Vec<Value> = values
            .into_iter()
            .map(|value| match value.num_type() {
                Some(ty) => value
                    .converted(ty.with_kind(target.kind))
                    .unwrap_or_else(|value| value),
                None => value,
            })
            .collect();
        self.combine(frame, range, target, parts, Code::Construct, |numbers| {
            Some(numbers.iter().flat_map(|n| n.values.clone()).collect())
        })
    }

    fn struct_constructor(
        &mut self,
        frame: &mut Frame<'a>,
        range: Range<usize>,
        item: ItemRef,
        arguments: Vec<(Option<String>, Value)>,
    ) -> Evaluated {
        let mut declaration = self
            .frame(item)
            .ok_or_else(|| self.fail(frame, range.clone(), "the struct is not known"))?;
        let fields = declaration.item.body.roots.fields.clone();
        let field_types = self.program.struct_fields(item);
        let names: Vec<&str> = fields.iter().map(|f| f.name.as_str()).collect();
        let Some(mut given) = match_arguments(&names, arguments) else {
            return Err(self.fail(frame, range, "an argument matches no field"));
        };
        let mut values = Vec::new();
        for (index, field) in fields.iter().enumerate() {
            let ty = field_types
                .iter()
                .find(|(name, _)| *name == field.name)
                .map(|(_, ty)| ty.clone());
            let value = match given[index].take() {
                Some(value) => value,
                None => match &field.default {
                    Initializer::Value(default) => self.expression(&mut declaration, *default)?,
                    _ => match &ty {
                        Some(ty) => self.construct_at(
                            &mut declaration,
                            field.name_range.clone(),
                            ty,
                            Vec::new(),
                        )?,
                        None => return Err(self.fail(frame, range, "a field's type is not known")),
                    },
                },
            };
            let value = match &ty {
                Some(ty) => self
                    .convert_value(ty, value)
                    .map_err(|message| self.fail(frame, range.clone(), message))?,
                None => value,
            };
            values.push((field.name.clone(), value));
        }
        Ok(Value::Struct {
            ty: StructType::User(item),
            fields: values,
        })
    }
}

/// The compiler's number type of an analysis type, for numbers.
pub fn num_type(ty: &Type) -> Option<NumType> {
    let kind = |scalar: &Scalar| match scalar {
        Scalar::Bool => Kind::Bool,
        Scalar::Int => Kind::Int,
        Scalar::Float | Scalar::Double => Kind::Float,
    };
    Some(match ty {
        Type::Scalar(scalar) => NumType::scalar(kind(scalar)),
        Type::Vector(scalar, n) => NumType {
            kind: kind(scalar),
            shape: Shape::Vector(*n),
        },
        Type::Matrix(scalar, columns, rows) => NumType {
            kind: kind(scalar),
            shape: Shape::Matrix(*columns, *rows),
        },
        Type::Color => NumType::COLOR,
        _ => return None,
    })
}

/// A value as a local holds it: its code shared by every use, so that
/// code that uses a local many times (a loop) grows linearly.
pub(super) fn share(value: Value) -> Value {
    match value {
        Value::Dynamic(mut dynamic) => {
            let code = std::mem::replace(&mut dynamic.code, Code::Parameter(0));
            dynamic.code = Typed {
                code,
                ty: dynamic.ty,
            }
            .shared()
            .code;
            Value::Dynamic(dynamic)
        }
        Value::Struct { ty, fields } => Value::Struct {
            ty,
            fields: fields
                .into_iter()
                .map(|(name, value)| (name, share(value)))
                .collect(),
        },
        Value::Array(values) => Value::Array(values.into_iter().map(share).collect()),
        other => other,
    }
}

/// Arguments in the order of `names` (a declaration's parameters or a
/// struct's fields), matched by position, then by name (12.5); `None`
/// where one matches no name.
fn match_arguments<T>(
    names: &[&str],
    arguments: impl IntoIterator<Item = (Option<String>, T)>,
) -> Option<Vec<Option<T>>> {
    let mut given: Vec<Option<T>> = names.iter().map(|_| None).collect();
    for (position, (name, value)) in arguments.into_iter().enumerate() {
        let index = match name {
            Some(name) => names.iter().position(|known| *known == name),
            None => (position < names.len()).then_some(position),
        }?;
        given[index] = Some(value);
    }
    Some(given)
}

/// The size identifier of a size-deferred array type (`T[<n>]`).
fn deferred_size(ty: &TypeRef) -> Option<&str> {
    match ty {
        TypeRef::Qualified { ty, .. } => deferred_size(ty),
        TypeRef::Array {
            size: ArraySizeRef::Deferred(name),
            ..
        } => Some(name),
        _ => None,
    }
}

fn enum_as_int(value: Value) -> Value {
    match value {
        Value::Enum { value, .. } => Value::Number(Numbers::int(i64::from(value))),
        other => other,
    }
}

fn component_index(name: &str) -> Option<usize> {
    ["x", "y", "z", "w"].iter().position(|c| *c == name)
}

fn parse_int(text: &str) -> Option<i64> {
    let text = text.trim_end_matches(['u', 'U']);
    if let Some(hex) = text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        return i64::from_str_radix(hex, 16).ok();
    }
    if text.len() > 1 && text.starts_with('0') {
        return i64::from_str_radix(&text[1..], 8).ok();
    }
    text.parse().ok()
}
