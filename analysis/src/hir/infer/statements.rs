//! Items, parameters and statements: declarations with their
//! initializers (6.11), `return` values, conditions, and the statements
//! around the expressions typed.

use crate::diagnostic::Diagnostic;
use crate::hir::signatures::constructors;
use crate::hir::{ItemKind, module_items};
use crate::syntax::{NodeExt, field, kind};
use crate::types::{ArraySize, ItemRef, Type};
use tree_sitter::Node;

use super::calls::match_call;
use super::{Argument, Inferer, MAX_DEPTH};

impl<'db> Inferer<'db> {
    pub(super) fn item(&mut self, node: Node) {
        self.current_function = None;
        match node.node_kind() {
            kind::FUNCTION_DECLARATION => {
                let result = self.lower(node.field(field::RETURN_TYPE));
                self.locals.clear();
                self.current_function = module_items(self.db, self.file)
                    .of_unit(self.unit)
                    .find(|(_, item)| item.kind == ItemKind::Function)
                    .map(|(index, _)| ItemRef {
                        file: self.file,
                        index,
                    });
                if let Some(parameters) = node.field(field::PARAMETERS) {
                    self.parameters(parameters);
                }
                self.return_type = Some(result.clone());
                if let Some(body) = node.field(field::BODY) {
                    if body.node_kind() == kind::COMPOUND_STATEMENT {
                        self.statement(body, 0);
                    } else {
                        self.in_expression_body = true;
                        let ty = self.expression(body, 0);
                        self.in_expression_body = false;
                        self.check_return(body, &ty, &result);
                    }
                }
                self.return_type = None;
            }
            kind::FUNCTION_VARIANT => {
                self.locals.clear();
                if let Some(body) = node.field(field::BODY) {
                    let call = if body.node_kind() == kind::LET_EXPRESSION {
                        body.field(field::BODY)
                    } else {
                        Some(body)
                    };
                    self.variant_call = call
                        .filter(|call| call.node_kind() == kind::CALL_EXPRESSION)
                        .map(|call| call.byte_range());
                    self.in_expression_body = true;
                    let ty = self.expression(body, 0);
                    self.in_expression_body = false;
                    self.variant_call = None;
                    let declared = self.lower(node.field(field::RETURN_TYPE));
                    // A size-deferred return type is an error of its own.
                    let deferred = matches!(declared, Type::Array(_, ArraySize::Deferred(_)));
                    if ty.is_known() && declared.is_known() && !deferred && ty != declared {
                        self.diagnostics.push(Diagnostic::error(
                            "variant-return-type",
                            body.byte_range(),
                            format!(
                                "a function variant has the return type of the function it calls: this call gives `{}`, not `{}` (MDL 1.4 section 12.6)",
                                self.describe(&ty),
                                self.describe(&declared)
                            ),
                        ));
                    }
                }
            }
            kind::CONSTANT_DECLARATION | kind::VARIABLE_DECLARATION => self.declaration(node, 0),
            kind::STRUCT_DECLARATION => {
                if let Some(body) = node.field(field::BODY) {
                    let mut cursor = body.walk();
                    let fields: Vec<Node> = body.named_children(&mut cursor).collect();
                    for field in fields {
                        if let Some(value) = field.field(field::VALUE) {
                            self.expression(value, 0);
                        }
                    }
                }
            }
            _ => {}
        }
    }

    pub(super) fn parameters(&mut self, list: Node) {
        let mut cursor = list.walk();
        let parameters: Vec<Node> = list
            .named_children(&mut cursor)
            .filter(|n| n.node_kind() == kind::PARAMETER)
            .collect();
        for parameter in parameters {
            let ty = self.lower(parameter.field(field::TYPE));
            if let Some(default) = parameter.field(field::DEFAULT) {
                let default_type = self.expression(default, 0);
                self.check_initializer(default, &default_type, &ty);
            }
            if let Some(arguments) = parameter.field(field::ARGUMENTS) {
                self.arguments(arguments, 0);
            }
            if let Some(name) = parameter.field(field::NAME) {
                self.declared_types.push((name.byte_range(), ty.clone()));
                self.locals.insert((name.start_byte(), name.end_byte()), ty);
            }
        }
    }

    pub(super) fn declaration(&mut self, node: Node, depth: usize) {
        let ty = self.lower(node.field(field::TYPE));
        let mut cursor = node.walk();
        let declarators: Vec<Node> = node.fields(field::DECLARATOR, &mut cursor).collect();
        let type_node = node.field(field::TYPE);
        for declarator in declarators {
            if let Some(value) = declarator.field(field::VALUE) {
                let value_type = self.expression(value, depth + 1);
                self.check_initializer(value, &value_type, &ty);
            }
            if let Some(list) = declarator.field(field::ARGUMENTS) {
                let arguments = self.arguments(list, depth + 1);
                if let Some(type_node) = type_node {
                    self.construct(declarator, type_node, &ty, &arguments);
                }
            }
            if let Some(name) = declarator.field(field::NAME) {
                self.declared_types.push((name.byte_range(), ty.clone()));
                self.locals
                    .insert((name.start_byte(), name.end_byte()), ty.clone());
            }
        }
    }

    /// Section 6.2: `T x = value;` constructs `T` from the value, so any
    /// constructor of `T` that takes it will do, not only an implicit
    /// conversion (`float x = 1.0d;` is legal).
    pub(super) fn check_initializer(&mut self, value: Node, ty: &Type, declared: &Type) {
        if ty.converts_to(declared) {
            return;
        }
        // Section 7: arrays have no constructors that take another array,
        // so an array initializer must have the declared type (up to the
        // conversion to a size-deferred array, 7.3).
        let arrays = matches!((ty, declared), (Type::Array(..), Type::Array(..)));
        let argument = Argument {
            name: None,
            ty: ty.clone(),
            range: value.byte_range(),
        };
        let no_constructor_takes_it = match constructors(self.db, self.workspace, declared) {
            Some(candidates) => candidates.iter().all(|candidate| {
                match_call(candidate, std::slice::from_ref(&argument), false).is_err()
            }),
            None => arrays,
        };
        if no_constructor_takes_it {
            self.diagnostics.push(Diagnostic::error(
                "initializer-type-mismatch",
                value.byte_range(),
                format!(
                    "a `{}` cannot be initialized from `{}`: no implicit conversion and no constructor takes it (MDL 1.4 section 6.2)",
                    self.describe(declared),
                    self.describe(ty)
                ),
            ));
        }
    }

    pub(super) fn check_return(&mut self, value: Node, ty: &Type, expected: &Type) {
        if !ty.converts_to(expected) {
            self.diagnostics.push(Diagnostic::error(
                "return-type-mismatch",
                value.byte_range(),
                format!(
                    "the function returns `{}`, and `{}` does not convert to it implicitly (MDL 1.4 section 11.3); write a constructor call such as `{}(...)` to convert explicitly",
                    self.describe(expected),
                    self.describe(ty),
                    self.describe(expected)
                ),
            ));
        }
    }

    pub(super) fn statement(&mut self, node: Node, depth: usize) {
        if depth > MAX_DEPTH || node.is_error() {
            return;
        }
        match node.node_kind() {
            kind::VARIABLE_DECLARATION | kind::CONSTANT_DECLARATION => {
                self.declaration(node, depth)
            }
            kind::RETURN_STATEMENT => {
                if let Some(value) = node.field(field::VALUE) {
                    let ty = self.expression(value, depth + 1);
                    if let Some(expected) = self.return_type.clone() {
                        self.check_return(value, &ty, &expected);
                    }
                }
            }
            kind::EXPRESSION_STATEMENT => {
                if let Some(expression) = node.named_child(0) {
                    self.expression(expression, depth + 1);
                }
            }
            kind::STRUCT_DECLARATION | kind::ENUM_DECLARATION | kind::TYPEDEF_DECLARATION => {}
            // Section 11.3: `break` ends a loop or a switch, `continue` a loop.
            kind::BREAK_STATEMENT if self.enclosing.is_empty() => {
                self.diagnostics.push(Diagnostic::error(
                    "break-outside-loop",
                    node.byte_range(),
                    "`break` can only stand in a loop or a switch (MDL 1.4 section 11.3)",
                ))
            }
            kind::CONTINUE_STATEMENT if !self.enclosing.contains(&true) => {
                self.diagnostics.push(Diagnostic::error(
                    "continue-outside-loop",
                    node.byte_range(),
                    "`continue` can only stand in a loop (MDL 1.4 section 11.3)",
                ))
            }
            kind::FOR_STATEMENT
            | kind::WHILE_STATEMENT
            | kind::DO_STATEMENT
            | kind::SWITCH_STATEMENT => {
                self.enclosing
                    .push(node.node_kind() != kind::SWITCH_STATEMENT);
                if node.node_kind() == kind::SWITCH_STATEMENT
                    && let Some(condition) = node.field(field::CONDITION)
                {
                    let ty = self.expression(condition, depth + 1);
                    if !ty.converts_to(&Type::INT) {
                        self.diagnostics.push(Diagnostic::error(
                            "switch-not-int",
                            condition.byte_range(),
                            format!("a switch selects on an `int` value, not on `{}` (MDL 1.4 section 11.2)", self.describe(&ty)),
                        ));
                    }
                    self.switch_conditions.push(ty);
                }
                self.statement_children(node, depth);
                if node.node_kind() == kind::SWITCH_STATEMENT {
                    self.switch_conditions.pop();
                }
                self.enclosing.pop();
            }
            kind::SWITCH_CASE => {
                if let Some(value) = node.field(field::VALUE) {
                    let label = self.expression(value, depth + 1);
                    // The switch compares int values (an enum condition
                    // converts to int), so a label is any constant that
                    // converts to int.
                    let condition = self
                        .switch_conditions
                        .last()
                        .cloned()
                        .unwrap_or(Type::Unknown);
                    if condition.is_known()
                        && condition.converts_to(&Type::INT)
                        && !label.converts_to(&Type::INT)
                    {
                        self.diagnostics.push(Diagnostic::error(
                            "case-label-type",
                            value.byte_range(),
                            format!(
                                "a case label is a constant integral value, not a `{}` (MDL 1.4 section 11.2)",
                                self.describe(&label)
                            ),
                        ));
                    }
                }
                self.statement_children(node, depth);
            }
            _ => self.statement_children(node, depth),
        }
    }

    /// Sections 11.1 and 11.2: `if` and the loops test a `bool`; nothing
    /// converts to `bool` implicitly (6.7.2), so `if (n)` with an `int` is
    /// an error, not C's "not zero".
    pub(super) fn check_statement_condition(
        &mut self,
        statement: Node,
        condition: Node,
        ty: &Type,
    ) {
        if !ty.is_known() || *ty == Type::BOOL {
            return;
        }
        let keyword = match statement.node_kind() {
            kind::IF_STATEMENT => "if",
            kind::WHILE_STATEMENT => "while",
            kind::DO_STATEMENT => "do ... while",
            kind::FOR_STATEMENT => "for",
            _ => return,
        };
        let section = if keyword == "if" { "11.1" } else { "11.2" };
        self.diagnostics.push(Diagnostic::error(
            "condition-not-bool",
            condition.byte_range(),
            format!(
                "the condition of `{keyword}` is a `bool`, not `{}`; compare it explicitly, for example `!= 0` (MDL 1.4 section {section})",
                self.describe(ty)
            ),
        ));
    }

    pub(super) fn statement_children(&mut self, node: Node, depth: usize) {
        let children = crate::syntax::children_with_fields(node);
        for (field, child) in children {
            if !child.is_named() {
                continue;
            }
            match field {
                Some("condition") if node.node_kind() == kind::SWITCH_STATEMENT => {}
                Some("value") if node.node_kind() == kind::SWITCH_CASE => {}
                Some("condition") => {
                    let ty = self.expression(child, depth + 1);
                    self.check_statement_condition(node, child, &ty);
                }
                Some("value" | "update") => {
                    self.expression(child, depth + 1);
                }
                _ if child.node_kind().ends_with("_statement")
                    || matches!(
                        child.node_kind(),
                        kind::VARIABLE_DECLARATION
                            | kind::CONSTANT_DECLARATION
                            | kind::SWITCH_BODY
                            | kind::SWITCH_CASE
                            | kind::DEFAULT_CASE
                    ) =>
                {
                    self.statement(child, depth + 1)
                }
                _ => {}
            }
        }
    }
}
