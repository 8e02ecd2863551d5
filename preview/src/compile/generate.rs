//! Generated WGSL functions. A call whose callee's control flow depends on
//! the shading state or on a material parameter (an `if`, a loop, a
//! `switch` or an index that is known only when the shader runs) cannot
//! be folded into an expression: the callee becomes a WGSL function of
//! the shader, and the call a call of it. The evaluator runs the callee's
//! body in emitting mode: its locals are WGSL variables (places), its
//! expressions fold and build code as everywhere, and its statements are
//! written as statements of the intermediate form (`statement.rs`).
//!
//! One function is generated per callee and signature: an argument known
//! when the material compiles is baked into the function (one copy per
//! value, which also gives a size-deferred array one copy per size), the
//! others are passed. Structs become WGSL structs, enums `i32`, arrays
//! WGSL arrays; constant arrays indexed at run time become constants of
//! the module.

use std::collections::{HashMap, HashSet};

use mdl_analysis::hir::body::{BodyRoot, Expr, ExprId, Stmt, StmtId};
use mdl_analysis::hir::typed::NameMeaning;
use mdl_analysis::types::{ArraySize, ItemRef, Type};

use super::code::{Code, Invocation, NumType, Operand, Place, Step, Typed, field_name};
use super::evaluate::{Arguments, Evaluated, Evaluator, Failure, Frame, num_type};
use super::statement::{Case, FunctionDefinition, Statement};
use super::value::{Dynamic, Numbers, Value};

/// The state of a body being emitted: the statement lists being filled,
/// innermost last, and the count of names given.
pub struct Emitter {
    blocks: Vec<Vec<Statement>>,
    next_name: usize,
    result: Type,
}

/// What generated code declares at the module's scope (structs,
/// constants, functions), each once.
#[derive(Default)]
pub struct Declarations {
    pub wgsl: Vec<String>,
    /// The MDL each generated WGSL function comes from, by its name in the
    /// shader: where a validation failure is reported.
    pub origins: Vec<(String, Failure)>,
    functions: HashMap<String, String>,
    structs: HashMap<ItemRef, String>,
    constants: HashMap<String, String>,
    helpers: std::collections::HashSet<&'static str>,
}

impl Declarations {
    /// Declares the WGSL that `wgsl` makes, the first time `name` is
    /// asked for: the helpers of standard functions.
    pub fn declare_once(&mut self, name: &'static str, wgsl: impl FnOnce() -> String) {
        if self.helpers.insert(name) {
            self.wgsl.push(wgsl());
        }
    }
}

impl<'a> Evaluator<'a> {
    /// A call of `item` as a call of the WGSL function generated from it.
    pub fn generated_call(
        &mut self,
        frame: &mut Frame<'a>,
        id: ExprId,
        item: ItemRef,
        arguments: Arguments,
    ) -> Evaluated {
        let mut callee = self
            .frame(item)
            .ok_or_else(|| self.fail_at(frame, id, "the called declaration is not known"))?;
        self.bind(frame, id, &mut callee, arguments)?;
        let result = self
            .program
            .result_type(item)
            .ok_or_else(|| self.fail_at(frame, id, "the call's type is not known"))?;
        let assigned = assigned_locals(&callee);
        let parameters = callee.item.body.roots.parameters.clone();
        let mut key = format!("{item:?}");
        let mut passed = Vec::new();
        let mut bound = Vec::new();
        for (index, parameter) in parameters.iter().enumerate() {
            let local = (parameter.name_range.start, parameter.name_range.end);
            let value = callee.locals.remove(&local).ok_or_else(|| {
                self.fail_at(frame, id, format!("`{}` has no value", parameter.name))
            })?;
            let ty = callee
                .item
                .typed
                .declared_type(&parameter.name_range)
                .cloned()
                .unwrap_or(Type::Unknown);
            if is_dynamic(&value) {
                let wgsl = self
                    .wgsl_type(&ty, Some(&value))
                    .map_err(|message| self.fail_at(frame, id, message))?;
                let operand = self
                    .operand(&value, &ty)
                    .map_err(|message| self.fail_at(frame, id, message))?;
                key.push_str(&format!("|{wgsl}"));
                let name = format!("p{index}_{}", parameter.name);
                passed.push(((name.clone(), wgsl), operand));
                bound.push((local, ty, value, Some(name)));
            } else {
                key.push_str(&format!("|{value:?}"));
                bound.push((local, ty, value, None));
            }
        }
        let name = match self.declarations.functions.get(&key) {
            Some(name) => name.clone(),
            None => {
                let name = self.function_name(item);
                callee.emit = Some(Emitter {
                    blocks: vec![Vec::new()],
                    next_name: 0,
                    result: result.clone(),
                });
                for (local, ty, value, parameter) in bound {
                    let place_value = match parameter {
                        Some(parameter) if !assigned.contains(&local) => {
                            read_place(self, Place::named(parameter), &ty, Some(&value))
                        }
                        Some(parameter) => {
                            let copy = read_place(self, Place::named(parameter), &ty, Some(&value))
                                .map_err(|message| self.fail_at(frame, id, message))?;
                            self.emit_variable(&mut callee, &ty, copy)
                        }
                        None if assigned.contains(&local) => {
                            self.emit_variable(&mut callee, &ty, value)
                        }
                        None => Ok(value),
                    };
                    let place_value =
                        place_value.map_err(|message| self.fail_at(frame, id, message))?;
                    callee.locals.insert(local, place_value);
                }
                let result_wgsl = self
                    .wgsl_type(&result, None)
                    .map_err(|message| self.fail_at(frame, id, message))?;
                self.emit_body(&mut callee)?;
                let mut body = callee.emit.take().map(|e| e.blocks).unwrap_or_default();
                let mut body = body.pop().unwrap_or_default();
                if !body.last().is_some_and(Statement::ends_flow) {
                    // WGSL wants a return at the end of every path.
                    body.push(Statement::Return(Operand::Construct {
                        ty: result_wgsl.clone(),
                        parts: Vec::new(),
                    }));
                }
                let definition = FunctionDefinition {
                    name: name.clone(),
                    parameters: passed
                        .iter()
                        .map(|(parameter, _)| parameter.clone())
                        .collect(),
                    result: result_wgsl,
                    body,
                };
                self.declarations.wgsl.push(definition.wgsl());
                self.declarations.functions.insert(key, name.clone());
                let declared = callee.item.declaration.name_in_unit.clone();
                let origin = self.fail(&callee, declared, "");
                self.declarations.origins.push((name.clone(), origin));
                name
            }
        };
        let invocation = Invocation {
            function: name,
            arguments: passed.into_iter().map(|(_, operand)| operand).collect(),
        };
        read_place(self, Place::invocation(invocation), &result, None)
            .map_err(|message| self.fail_at(frame, id, message))
    }

    /// A WGSL name for a function generated from `item`, new in the module.
    fn function_name(&self, item: ItemRef) -> String {
        let declaration = self.program.items(item.file).get(item.index);
        let module = self
            .program
            .module_name(item.file)
            .unwrap_or_default()
            .trim_start_matches("::")
            .replace("::", "_");
        let name = declaration.map_or("function", |d| d.name.as_str());
        format!(
            "mdl_{}_{}_{}",
            identifier(&module),
            identifier(name),
            self.declarations.functions.len()
        )
    }

    fn emit_body(&mut self, frame: &mut Frame<'a>) -> Result<(), Failure> {
        match frame.item.body.roots.body.clone() {
            Some(BodyRoot::Block(block)) => self.emit_statement(frame, block),
            Some(BodyRoot::Expr(expr)) => {
                let value = self.expression(frame, expr)?;
                self.emit_return(frame, expr, value)
            }
            None => Err(self.fail(
                frame,
                frame.item.declaration.name_in_unit.clone(),
                format!("`{}` has no body to compile", frame.item.declaration.name),
            )),
        }
    }

    fn emit_return(
        &mut self,
        frame: &mut Frame<'a>,
        at: ExprId,
        value: Value,
    ) -> Result<(), Failure> {
        let result = frame
            .emit
            .as_ref()
            .map(|emitter| emitter.result.clone())
            .unwrap_or(Type::Unknown);
        let operand = self.operand_at(frame, at, value, &result)?;
        push(frame, Statement::Return(operand));
        Ok(())
    }

    /// A statement of a body being emitted.
    pub fn emit_statement(&mut self, frame: &mut Frame<'a>, id: StmtId) -> Result<(), Failure> {
        let body = frame.item.body;
        let range = || body.source_map.stmt_range(id);
        match &body[id] {
            Stmt::Missing => Err(self.fail(frame, range(), "the statement is missing")),
            Stmt::Expr(expr) => {
                if let Some(expr) = expr {
                    self.emit_effect(frame, *expr)?;
                }
                Ok(())
            }
            Stmt::Variables { declarators, .. } => {
                for declarator in declarators {
                    let ty = frame
                        .item
                        .typed
                        .declared_type(&declarator.name_range)
                        .cloned()
                        .unwrap_or(Type::Unknown);
                    let value = self.initial_value(
                        frame,
                        &declarator.initializer,
                        declarator.name_range.clone(),
                        Some(&ty),
                    )?;
                    let value = self.convert_value(&ty, value).map_err(|message| {
                        self.fail(frame, declarator.name_range.clone(), message)
                    })?;
                    let local = if self.wgsl_type(&ty, Some(&value)).is_ok() {
                        self.emit_variable(frame, &ty, value).map_err(|message| {
                            self.fail(frame, declarator.name_range.clone(), message)
                        })?
                    } else {
                        // Strings and resources stay values of the compiler.
                        value
                    };
                    let key = (declarator.name_range.start, declarator.name_range.end);
                    frame.locals.insert(key, local);
                }
                Ok(())
            }
            Stmt::LocalType => Ok(()),
            // Every variable has a name of its own, so an MDL block needs
            // no WGSL block.
            Stmt::Block(statements) => {
                let statements = statements.clone();
                self.emit_statements(frame, &statements)
            }
            Stmt::If {
                condition,
                then,
                otherwise,
            } => {
                let (condition, then, otherwise) = (*condition, *then, *otherwise);
                let decided = self.expression(frame, condition)?;
                match decided {
                    Value::Number(numbers) => {
                        let taken = if numbers.as_bool().unwrap_or(false) {
                            Some(then)
                        } else {
                            otherwise
                        };
                        match taken {
                            Some(taken) => self.emit_statement(frame, taken),
                            None => Ok(()),
                        }
                    }
                    value => {
                        let condition = self.bool_code(frame, condition, value)?;
                        let then =
                            self.emit_block(frame, |this, frame| this.emit_statement(frame, then))?;
                        let otherwise = match otherwise {
                            Some(otherwise) => self.emit_block(frame, |this, frame| {
                                this.emit_statement(frame, otherwise)
                            })?,
                            None => Vec::new(),
                        };
                        push(
                            frame,
                            Statement::If {
                                condition,
                                then,
                                otherwise,
                            },
                        );
                        Ok(())
                    }
                }
            }
            Stmt::While { condition, body } => {
                let (condition, body) = (*condition, *body);
                let body = self.emit_block(frame, |this, frame| {
                    this.emit_loop_test(frame, condition)?;
                    this.emit_statement(frame, body)
                })?;
                push(
                    frame,
                    Statement::Loop {
                        body,
                        continuing: Vec::new(),
                        break_if: None,
                    },
                );
                Ok(())
            }
            Stmt::DoWhile { body, condition } => {
                let (condition, body) = (*condition, *body);
                let body =
                    self.emit_block(frame, |this, frame| this.emit_statement(frame, body))?;
                let mut break_if = None;
                let continuing = self.emit_block(frame, |this, frame| {
                    let value = this.expression(frame, condition)?;
                    let test = this.bool_code(frame, condition, value)?;
                    break_if = Some(not(test));
                    Ok(())
                })?;
                push(
                    frame,
                    Statement::Loop {
                        body,
                        continuing,
                        break_if,
                    },
                );
                Ok(())
            }
            Stmt::For {
                initializer,
                condition,
                update,
                body,
            } => {
                let (initializer, condition, update, body) =
                    (*initializer, *condition, *update, *body);
                if let Some(initializer) = initializer {
                    self.emit_statement(frame, initializer)?;
                }
                let body = self.emit_block(frame, |this, frame| {
                    if let Some(condition) = condition {
                        this.emit_loop_test(frame, condition)?;
                    }
                    this.emit_statement(frame, body)
                })?;
                let continuing = self.emit_block(frame, |this, frame| {
                    if let Some(update) = update {
                        this.emit_effect(frame, update)?;
                    }
                    Ok(())
                })?;
                push(
                    frame,
                    Statement::Loop {
                        body,
                        continuing,
                        break_if: None,
                    },
                );
                Ok(())
            }
            Stmt::Switch { condition, cases } => {
                let (condition, cases) = (*condition, cases.clone());
                let value = self.expression(frame, condition)?;
                let selector = match value {
                    Value::Enum { value, .. } => Typed::constant(Numbers::int(i64::from(value))),
                    value => self.int_code(frame, condition, value)?,
                };
                let mut labels = Vec::new();
                let mut bodies = Vec::new();
                for case in &cases {
                    let label = match case.value {
                        Some(label) => {
                            let value = self.expression(frame, label)?;
                            Some(self.case_label(frame, label, value)?)
                        }
                        None => None,
                    };
                    labels.push(label);
                    let statements = case.body.clone();
                    bodies.push(self.emit_block(frame, |this, frame| {
                        this.emit_statements(frame, &statements)
                    })?);
                }
                push(
                    frame,
                    Statement::Switch {
                        selector,
                        cases: switch_cases(&labels, &bodies),
                    },
                );
                Ok(())
            }
            Stmt::Break => {
                push(frame, Statement::Break);
                Ok(())
            }
            Stmt::Continue => {
                push(frame, Statement::Continue);
                Ok(())
            }
            Stmt::Return(value) => {
                let Some(value_id) = *value else {
                    return Err(self.fail(frame, range(), "a function returns a value"));
                };
                let value = self.expression(frame, value_id)?;
                self.emit_return(frame, value_id, value)
            }
        }
    }

    /// Statements in order, up to the first after which control does not
    /// go on (what follows a `return` never runs).
    fn emit_statements(
        &mut self,
        frame: &mut Frame<'a>,
        statements: &[StmtId],
    ) -> Result<(), Failure> {
        for statement in statements {
            self.emit_statement(frame, *statement)?;
            let ended = frame
                .emit
                .as_ref()
                .and_then(|emitter| emitter.blocks.last())
                .and_then(|block| block.last())
                .is_some_and(Statement::ends_flow);
            if ended {
                break;
            }
        }
        Ok(())
    }

    /// An expression evaluated for its assignments only: a postfix `++`
    /// or `--` there needs no copy of the old value.
    fn emit_effect(&mut self, frame: &mut Frame<'a>, id: ExprId) -> Result<(), Failure> {
        if let Expr::Update {
            increment, operand, ..
        } = &frame.item.body[id]
        {
            let (increment, operand) = (*increment, *operand);
            self.update(frame, id, increment, true, operand)?;
        } else {
            self.expression(frame, id)?;
        }
        Ok(())
    }

    /// The statements `emit` writes, as a block of their own.
    fn emit_block(
        &mut self,
        frame: &mut Frame<'a>,
        emit: impl FnOnce(&mut Self, &mut Frame<'a>) -> Result<(), Failure>,
    ) -> Result<Vec<Statement>, Failure> {
        if let Some(emitter) = frame.emit.as_mut() {
            emitter.blocks.push(Vec::new());
        }
        let result = emit(self, frame);
        let block = frame
            .emit
            .as_mut()
            .and_then(|emitter| emitter.blocks.pop())
            .unwrap_or_default();
        result.map(|()| block)
    }

    /// `if !(condition) { break; }`, a loop's test.
    fn emit_loop_test(&mut self, frame: &mut Frame<'a>, condition: ExprId) -> Result<(), Failure> {
        let value = self.expression(frame, condition)?;
        let test = self.bool_code(frame, condition, value)?;
        push(
            frame,
            Statement::If {
                condition: not(test),
                then: vec![Statement::Break],
                otherwise: Vec::new(),
            },
        );
        Ok(())
    }

    /// A new variable of the body being emitted, holding `value`: what
    /// its readers see.
    pub fn emit_variable(
        &mut self,
        frame: &mut Frame<'a>,
        ty: &Type,
        value: Value,
    ) -> Result<Value, String> {
        let wgsl = self.wgsl_type(ty, Some(&value))?;
        let operand = self.operand(&value, ty)?;
        let name = new_name(frame).ok_or("a variable outside generated code")?;
        push(
            frame,
            Statement::Var {
                name: name.clone(),
                ty: wgsl,
                value: operand,
            },
        );
        read_place(self, Place::named(name), ty, Some(&value))
    }

    /// A named copy of a value, so that later assignments do not change
    /// it (a postfix `++`'s result).
    pub fn emit_snapshot(
        &mut self,
        frame: &mut Frame<'a>,
        ty: &Type,
        value: Value,
    ) -> Result<Value, String> {
        let operand = self.operand(&value, ty)?;
        let Some(name) = new_name(frame) else {
            return Ok(value);
        };
        push(
            frame,
            Statement::Let {
                name: name.clone(),
                value: operand,
            },
        );
        read_place(self, Place::named(name), ty, Some(&value))
    }

    /// Stores `value` at the place `target` names, in a body being
    /// emitted.
    pub fn emit_assignment(
        &mut self,
        frame: &mut Frame<'a>,
        target: ExprId,
        value: Value,
    ) -> Result<(), Failure> {
        let place = self.target_place(frame, target)?;
        let ty = frame
            .item
            .typed
            .type_of(target)
            .cloned()
            .unwrap_or(Type::Unknown);
        let operand = self.operand_at(frame, target, value, &ty)?;
        push(
            frame,
            Statement::Assign {
                place,
                value: operand,
            },
        );
        Ok(())
    }

    /// `value` converted to `ty` (6.2) as generated code, a failure
    /// placed at `at`.
    fn operand_at(
        &mut self,
        frame: &Frame<'_>,
        at: ExprId,
        value: Value,
        ty: &Type,
    ) -> Result<Operand, Failure> {
        let value = self
            .convert_value(ty, value)
            .map_err(|message| self.fail_at(frame, at, message))?;
        self.operand(&value, ty)
            .map_err(|message| self.fail_at(frame, at, message))
    }

    /// The variable, field or element an assignment's target names.
    fn target_place(&mut self, frame: &mut Frame<'a>, target: ExprId) -> Result<Place, Failure> {
        let body = frame.item.body;
        match &body[target] {
            Expr::Name(_) => match frame.item.typed.name(target) {
                Some(NameMeaning::Local { declaration, .. }) => frame
                    .locals
                    .get(&(declaration.start, declaration.end))
                    .and_then(place_of)
                    .ok_or_else(|| {
                        self.fail_at(
                            frame,
                            target,
                            "this value cannot be assigned in code that runs in the shader",
                        )
                    }),
                _ => Err(self.fail_at(frame, target, "only locals can be assigned")),
            },
            Expr::Member { object, member } => {
                let (object, member) = (*object, member.clone());
                let place = self.target_place(frame, object)?;
                let step = match frame.item.typed.type_of(object) {
                    Some(Type::Struct(_)) => Step::Field(member),
                    _ => Step::Component(
                        ["x", "y", "z", "w"]
                            .iter()
                            .position(|c| *c == member)
                            .ok_or_else(|| self.fail_at(frame, target, "no such component"))?
                            as u8,
                    ),
                };
                Ok(place.then(step))
            }
            Expr::Index { object, index } => {
                let (object, index) = (*object, *index);
                let place = self.target_place(frame, object)?;
                let value = self.expression(frame, index)?;
                let index = self.int_code(frame, index, value)?;
                Ok(place.then(Step::Index(Box::new(index))))
            }
            _ => Err(self.fail_at(frame, target, "the target cannot be assigned")),
        }
    }

    /// An element of an array, vector or matrix at an index known only
    /// when the shader runs.
    pub fn dynamic_element(
        &mut self,
        frame: &mut Frame<'a>,
        id: ExprId,
        object: Value,
        index: Value,
    ) -> Evaluated {
        let index = self.int_code(frame, id, index)?;
        let ty = frame
            .item
            .typed
            .type_of(id)
            .cloned()
            .unwrap_or(Type::Unknown);
        match object {
            Value::Array(elements) => {
                let place = match place_of(&Value::Array(elements.clone())) {
                    Some(place) => place,
                    None => self
                        .array_place(frame, &elements)
                        .map_err(|message| self.fail_at(frame, id, message))?
                        .ok_or_else(|| {
                            self.fail_needs_code(
                                frame,
                                id,
                                "an index that depends on the shading state or a parameter is compiled only inside a function",
                            )
                        })?,
                };
                let element = place.then(Step::Index(Box::new(index)));
                read_place(self, element, &ty, elements.first())
                    .map_err(|message| self.fail_at(frame, id, message))
            }
            Value::Number(_) | Value::Dynamic(_) => {
                let element_type = num_type(&ty)
                    .ok_or_else(|| self.fail_at(frame, id, "the element's type is not known"))?;
                let object = object.code().expect("a number");
                Ok(Value::Dynamic(Box::new(Dynamic {
                    code: Code::Element {
                        object: Box::new(object),
                        index: Box::new(index),
                    },
                    ty: element_type,
                    at_defaults: None,
                })))
            }
            other => {
                Err(self.fail_at(frame, id, format!("{} cannot be indexed", other.describe())))
            }
        }
    }

    /// Where an array that is not stored anywhere can be indexed: a
    /// constant of the module when every element is known, else a new
    /// variable of the body being emitted; `None` outside one.
    fn array_place(
        &mut self,
        frame: &mut Frame<'a>,
        elements: &[Value],
    ) -> Result<Option<Place>, String> {
        let Some(first) = elements.first() else {
            return Err("an empty array cannot be indexed".to_string());
        };
        let element_type = type_of_value(first).ok_or("the array's element type is not known")?;
        let ty = Type::Array(
            Box::new(element_type),
            ArraySize::Immediate(elements.len() as u32),
        );
        let array = Value::Array(elements.to_vec());
        if !is_dynamic(&array) {
            let wgsl_type = self.wgsl_type(&ty, Some(&array))?;
            let operand = self.operand(&array, &ty)?;
            let mut next_name = 0;
            let mut lets = super::code::Lets::new(&mut next_name);
            let value = operand.wgsl(&mut lets);
            let text = format!("{wgsl_type} = {value}");
            if let Some(name) = self.declarations.constants.get(&text) {
                return Ok(Some(Place::named(name.clone())));
            }
            // A private variable, not a `const`: SPIR-V cannot index a
            // constant at run time, so each index of a `const` array
            // copies the whole array into a local first, which drivers
            // compile as a store of every element, on the stack of every
            // invocation (a noise's tables, read in an unrolled loop,
            // overflowed lavapipe's stack). The compiler never writes it.
            let name = format!("mdl_constant_{}", self.declarations.constants.len());
            self.declarations
                .wgsl
                .push(format!("var<private> {name}: {text};"));
            self.declarations.constants.insert(text, name.clone());
            return Ok(Some(Place::named(name)));
        }
        if frame.emit.is_none() {
            return Ok(None);
        }
        let stored = self.emit_variable(frame, &ty, array)?;
        Ok(place_of(&stored))
    }

    /// The WGSL type of values of `ty` (`like` gives a size-deferred
    /// array's size).
    pub fn wgsl_type(&mut self, ty: &Type, like: Option<&Value>) -> Result<String, String> {
        if let Some(number) = num_type(ty) {
            return Ok(number.wgsl());
        }
        match ty {
            Type::Enum(_) => Ok("i32".to_string()),
            Type::Struct(item) => self.struct_declaration(*item),
            Type::Array(element, size) => {
                let length = match (like, size) {
                    (Some(Value::Array(values)), _) => values.len(),
                    (_, ArraySize::Immediate(n)) => *n as usize,
                    _ => return Err("the array's size is not known".to_string()),
                };
                let first = match like {
                    Some(Value::Array(values)) => values.first(),
                    _ => None,
                };
                Ok(format!(
                    "array<{}, {length}>",
                    self.wgsl_type(element, first)?
                ))
            }
            other => Err(format!(
                "a value of type `{}` in code that runs in the shader is not compiled",
                self.program.describe_type(other)
            )),
        }
    }

    /// The WGSL struct for an MDL struct, declared when first used.
    fn struct_declaration(&mut self, item: ItemRef) -> Result<String, String> {
        if let Some(name) = self.declarations.structs.get(&item) {
            return Ok(name.clone());
        }
        let module = self
            .program
            .module_name(item.file)
            .unwrap_or_default()
            .trim_start_matches("::")
            .replace("::", "_");
        let declared = self
            .program
            .items(item.file)
            .get(item.index)
            .map_or("struct", |d| d.name.as_str());
        let name = format!(
            "mdl_{}_{}_{}",
            identifier(&module),
            identifier(declared),
            self.declarations.structs.len()
        );
        let mut members = Vec::new();
        for (field, ty) in self.program.struct_fields(item) {
            members.push(format!(
                "    {}: {},",
                field_name(&field),
                self.wgsl_type(&ty, None)?
            ));
        }
        self.declarations.structs.insert(item, name.clone());
        self.declarations
            .wgsl
            .push(format!("struct {name} {{\n{}\n}}", members.join("\n")));
        Ok(name)
    }

    /// A value of type `ty` as generated code.
    pub fn operand(&mut self, value: &Value, ty: &Type) -> Result<Operand, String> {
        if let Some(place) = place_of(value)
            && !matches!(value, Value::Number(_) | Value::Dynamic(_))
        {
            return Ok(Operand::Place(place));
        }
        match value {
            Value::Number(_) | Value::Dynamic(_) | Value::Enum { .. } => {
                let target = match ty {
                    Type::Enum(_) => NumType::INT,
                    ty => num_type(ty)
                        .or_else(|| value.num_type())
                        .ok_or("a number where another value is expected")?,
                };
                let typed = value.code().expect("a number");
                Ok(Operand::Number(typed.converted(target)))
            }
            Value::Struct { fields, .. } => {
                let Type::Struct(item) = ty else {
                    return Err("a struct where another value is expected".to_string());
                };
                let struct_name = self.struct_declaration(*item)?;
                let declared = self.program.struct_fields(*item);
                let mut parts = Vec::new();
                for (name, field_type) in declared {
                    let field = fields
                        .iter()
                        .find(|(field, _)| *field == name)
                        .map(|(_, value)| value)
                        .ok_or("a struct value misses a field")?;
                    parts.push(self.operand(field, &field_type)?);
                }
                Ok(Operand::Construct {
                    ty: struct_name,
                    parts,
                })
            }
            Value::Array(elements) => {
                let Type::Array(element, _) = ty else {
                    return Err("an array where another value is expected".to_string());
                };
                let array_type = self.wgsl_type(ty, Some(value))?;
                let parts = elements
                    .iter()
                    .map(|e| self.operand(e, element))
                    .collect::<Result<_, _>>()?;
                Ok(Operand::Construct {
                    ty: array_type,
                    parts,
                })
            }
            other => Err(format!(
                "{} in code that runs in the shader is not compiled",
                other.describe()
            )),
        }
    }

    fn bool_code(&self, frame: &Frame<'_>, id: ExprId, value: Value) -> Result<Typed, Failure> {
        match value {
            Value::Number(_) | Value::Dynamic(_) => {
                Ok(value.code().expect("a number").converted(NumType::BOOL))
            }
            other => Err(self.fail_at(frame, id, format!("a condition is {}", other.describe()))),
        }
    }

    fn int_code(&self, frame: &Frame<'_>, id: ExprId, value: Value) -> Result<Typed, Failure> {
        value
            .code()
            .map(|typed| typed.converted(NumType::INT))
            .ok_or_else(|| self.fail_at(frame, id, format!("an index is {}", value.describe())))
    }

    fn case_label(&self, frame: &Frame<'_>, id: ExprId, value: Value) -> Result<i32, Failure> {
        match value {
            Value::Number(numbers) if numbers.values.len() == 1 => Ok(numbers.values[0] as i32),
            Value::Enum { value, .. } => Ok(value),
            _ => Err(self.fail_at(frame, id, "a case label must be a constant (12.9)")),
        }
    }
}

/// A name for a new variable of the body being emitted; `None` outside
/// one.
fn new_name(frame: &mut Frame<'_>) -> Option<String> {
    let emitter = frame.emit.as_mut()?;
    let name = format!("l{}", emitter.next_name);
    emitter.next_name += 1;
    Some(name)
}

fn push(frame: &mut Frame<'_>, statement: Statement) {
    if let Some(block) = frame.emit.as_mut().and_then(|e| e.blocks.last_mut()) {
        block.push(statement);
    }
}

fn not(test: Typed) -> Typed {
    Typed {
        code: Code::Unary {
            op: "!",
            operand: Box::new(test),
        },
        ty: NumType::BOOL,
    }
}

/// MDL's cases fall through (12.9), WGSL's do not: each clause gets the
/// bodies from its own on to the first that ends the flow, and labels of
/// empty cases join the next clause. A `switch` without `default` gets an
/// empty one, as WGSL requires.
fn switch_cases(labels: &[Option<i32>], bodies: &[Vec<Statement>]) -> Vec<Case> {
    let mut cases = Vec::new();
    let mut pending = Case {
        labels: Vec::new(),
        default: false,
        body: Vec::new(),
    };
    for (index, label) in labels.iter().enumerate() {
        match label {
            Some(label) => pending.labels.push(*label),
            None => pending.default = true,
        }
        let last = index + 1 == labels.len();
        if bodies[index].is_empty() && !last {
            continue;
        }
        for body in &bodies[index..] {
            pending.body.extend(body.iter().cloned());
            if body.last().is_some_and(Statement::ends_flow) {
                break;
            }
        }
        cases.push(std::mem::replace(
            &mut pending,
            Case {
                labels: Vec::new(),
                default: false,
                body: Vec::new(),
            },
        ));
    }
    if !cases.iter().any(|case| case.default) {
        cases.push(Case {
            labels: Vec::new(),
            default: true,
            body: Vec::new(),
        });
    }
    cases
}

/// The value stored at `place`, of type `ty`: numbers read it, structs
/// and arrays are their fields and elements at places below it.
pub fn read_place(
    evaluator: &Evaluator<'_>,
    place: Place,
    ty: &Type,
    like: Option<&Value>,
) -> Result<Value, String> {
    let number = match ty {
        Type::Enum(_) => Some(NumType::INT),
        ty => num_type(ty),
    };
    if let Some(number) = number {
        return Ok(Value::Dynamic(Box::new(Dynamic {
            code: Code::Place(place),
            ty: number,
            at_defaults: None,
        })));
    }
    match ty {
        Type::Struct(item) => {
            let mut fields = Vec::new();
            for (name, field_type) in evaluator.program.struct_fields(*item) {
                let like = like.and_then(|value| value.field(&name));
                let value = read_place(
                    evaluator,
                    place.then(Step::Field(name.clone())),
                    &field_type,
                    like,
                )?;
                fields.push((name, value));
            }
            Ok(Value::Struct {
                ty: super::value::StructType::User(*item),
                fields,
            })
        }
        Type::Array(element, size) => {
            let elements = match like {
                Some(Value::Array(values)) => Some(values.as_slice()),
                _ => None,
            };
            let length = match (elements, size) {
                (Some(values), _) => values.len(),
                (None, ArraySize::Immediate(n)) => *n as usize,
                _ => return Err("the array's size is not known".to_string()),
            };
            (0..length)
                .map(|index| {
                    let step = Step::Index(Box::new(Typed::constant(Numbers::int(index as i64))));
                    read_place(
                        evaluator,
                        place.then(step),
                        element,
                        elements.and_then(|values| values.get(index)),
                    )
                })
                .collect::<Result<_, _>>()
                .map(Value::Array)
        }
        other => Err(format!(
            "a value of type `{}` in code that runs in the shader is not compiled",
            evaluator.program.describe_type(other)
        )),
    }
}

/// The place a whole value is stored at, if it is one: a number read from
/// it, or a struct or array whose every part is read from below it.
pub fn place_of(value: &Value) -> Option<Place> {
    match value {
        Value::Dynamic(dynamic) => match &dynamic.code {
            Code::Place(place) => Some(place.clone()),
            _ => None,
        },
        Value::Struct { fields, .. } => {
            let mut parent = None;
            for (name, field) in fields {
                let place = place_of(field)?;
                let (above, step) = place.split_last()?;
                if *step != Step::Field(name.clone())
                    || parent.as_ref().is_some_and(|p| *p != above)
                {
                    return None;
                }
                parent = Some(above);
            }
            parent
        }
        Value::Array(elements) => {
            let mut parent = None;
            for (index, element) in elements.iter().enumerate() {
                let place = place_of(element)?;
                let (above, step) = place.split_last()?;
                let at_index = matches!(step, Step::Index(typed) if matches!(&typed.code, Code::Constant(n) if n.values == [index as f64]));
                if !at_index || parent.as_ref().is_some_and(|p| *p != above) {
                    return None;
                }
                parent = Some(above);
            }
            parent
        }
        _ => None,
    }
}

/// Whether a value holds anything known only when the shader runs.
pub fn is_dynamic(value: &Value) -> bool {
    match value {
        Value::Dynamic(_) => true,
        Value::Struct { fields, .. } => fields.iter().any(|(_, value)| is_dynamic(value)),
        Value::Array(values) => values.iter().any(is_dynamic),
        _ => false,
    }
}

/// The analysis type of a compiler value, where it names one.
fn type_of_value(value: &Value) -> Option<Type> {
    use super::value::{Kind, Shape};
    use mdl_analysis::types::Scalar;
    match value {
        Value::Number(_) | Value::Dynamic(_) => {
            let ty = value.num_type()?;
            let scalar = match ty.kind {
                Kind::Bool => Scalar::Bool,
                Kind::Int => Scalar::Int,
                Kind::Float => Scalar::Float,
            };
            Some(match ty.shape {
                Shape::Scalar => Type::Scalar(scalar),
                Shape::Vector(n) => Type::Vector(scalar, n),
                Shape::Color => Type::Color,
                Shape::Matrix(columns, rows) => Type::Matrix(scalar, columns, rows),
            })
        }
        Value::Enum { ty: Some(item), .. } => Some(Type::Enum(*item)),
        Value::Struct {
            ty: super::value::StructType::User(item),
            ..
        } => Some(Type::Struct(*item)),
        Value::Array(values) => Some(Type::Array(
            Box::new(type_of_value(values.first()?)?),
            ArraySize::Immediate(values.len() as u32),
        )),
        _ => None,
    }
}

/// The locals and parameters a body assigns to (`=`, `op=`, `++`, `--`),
/// by the range of their declared names.
fn assigned_locals(frame: &Frame<'_>) -> HashSet<(usize, usize)> {
    let body = frame.item.body;
    let mut assigned = HashSet::new();
    for (_, expr) in body.exprs.iter() {
        let target = match expr {
            Expr::Assign { target, .. } => *target,
            Expr::Update { operand, .. } => *operand,
            _ => continue,
        };
        let mut root = target;
        while let Expr::Member { object, .. } | Expr::Index { object, .. } = &body[root] {
            root = *object;
        }
        if let Some(NameMeaning::Local { declaration, .. }) = frame.item.typed.name(root) {
            assigned.insert((declaration.start, declaration.end));
        }
    }
    assigned
}

/// An MDL name as part of a WGSL identifier.
fn identifier(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect()
}
