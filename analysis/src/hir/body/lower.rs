//! Syntax tree to body IR. Only this module (and the syntax-level checks)
//! reads the bodies' trees; it reads each node once.

use crate::syntax::{Field, NodeExt};
use crate::syntax::{field, kind};
use std::ops::Range;

use tree_sitter::{Node, Tree};

use super::{
    AnnotationUse, Argument, ArraySizeRef, Body, BodyRoot, Callee, Declarator, Expr, ExprId,
    Initializer, Literal, Parameter, Path, Stmt, StmtId, SwitchCase, TypeRef,
};
use crate::types::{BinaryOperator, UnaryOperator};

/// The deepest nesting of expressions and statements lowered; what lies
/// deeper is [`Expr::Missing`] (the syntax is then far beyond any real
/// module, and recursion must stay within the stack).
pub const MAX_DEPTH: usize = 500;

/// Lowers the one declaration of a unit's tree.
pub(super) fn lower_unit(tree: &Tree, text: &str) -> Body {
    let mut lowerer = Lowerer {
        text,
        body: Body::default(),
        by_range: Vec::new(),
    };
    let root = tree.root_node();
    let mut cursor = root.walk();
    let declaration = root
        .named_children(&mut cursor)
        .find(|node| node.node_kind() != kind::COMMENT && !node.is_error());
    if let Some(declaration) = declaration {
        lowerer.declaration(declaration);
    }
    let Lowerer {
        mut body,
        mut by_range,
        ..
    } = lowerer;
    // A stable sort: of the empty ranges of missing operands at one
    // offset, the first lowered stays first.
    by_range.sort_by_key(|(range, _)| (range.start, range.end));
    body.source_map.by_range = by_range;
    body
}

struct Lowerer<'a> {
    text: &'a str,
    body: Body,
    by_range: Vec<(Range<usize>, ExprId)>,
}

impl Lowerer<'_> {
    fn source(&self, node: Node) -> &str {
        &self.text[node.byte_range()]
    }

    fn alloc_expr(&mut self, expr: Expr, range: Range<usize>) -> ExprId {
        let id = self.body.exprs.alloc(expr);
        self.body.source_map.expr_ranges.push(range.clone());
        self.by_range.push((range, id));
        id
    }

    fn alloc_stmt(&mut self, stmt: Stmt, range: Range<usize>) -> StmtId {
        let id = self.body.stmts.alloc(stmt);
        self.body.source_map.stmt_ranges.push(range);
        id
    }

    fn missing_expr(&mut self, at: usize) -> ExprId {
        self.alloc_expr(Expr::Missing, at..at)
    }

    // Declarations.

    fn declaration(&mut self, node: Node) {
        match node.node_kind() {
            kind::FUNCTION_DECLARATION | kind::FUNCTION_VARIANT => {
                self.body.roots.return_type = node
                    .field(field::RETURN_TYPE)
                    .map(|ty| self.type_ref(ty, 0));
                for field in [field::RETURN_ANNOTATIONS, field::ANNOTATIONS] {
                    if let Some(block) = node.field(field) {
                        let annotations = self.annotation_block(block);
                        self.body.roots.annotations.extend(annotations);
                    }
                }
                if let Some(parameters) = node.field(field::PARAMETERS) {
                    self.body.roots.parameters = self.parameters(parameters);
                }
                self.body.roots.body = node.field(field::BODY).map(|body| {
                    if body.node_kind() == kind::COMPOUND_STATEMENT {
                        BodyRoot::Block(self.statement(body, 0))
                    } else {
                        BodyRoot::Expr(self.expression(body, 0))
                    }
                });
            }
            kind::STRUCT_DECLARATION => {
                self.declaration_annotations(node);
                if let Some(list) = node.field(field::BODY) {
                    let mut cursor = list.walk();
                    let fields: Vec<Node> = list
                        .named_children(&mut cursor)
                        .filter(|field| field.node_kind() == kind::FIELD_DECLARATION)
                        .collect();
                    self.body.roots.fields =
                        fields.into_iter().map(|field| self.field(field)).collect();
                }
            }
            kind::ENUM_DECLARATION => {
                self.declaration_annotations(node);
                if let Some(list) = node.field(field::BODY) {
                    let mut cursor = list.walk();
                    let enumerators: Vec<Node> = list
                        .named_children(&mut cursor)
                        .filter(|value| value.node_kind() == kind::ENUMERATOR)
                        .collect();
                    self.body.roots.enumerators = enumerators
                        .into_iter()
                        .map(|enumerator| self.declarator(enumerator, 0))
                        .collect();
                }
            }
            kind::CONSTANT_DECLARATION | kind::VARIABLE_DECLARATION => {
                self.body.roots.declaration = Some(self.variables(node, 0));
            }
            kind::TYPEDEF_DECLARATION => {
                self.body.roots.typedef = node.field(field::TYPE).map(|ty| self.type_ref(ty, 0));
            }
            kind::ANNOTATION_DECLARATION => {
                self.declaration_annotations(node);
                if let Some(parameters) = node.field(field::PARAMETERS) {
                    self.body.roots.parameters = self.parameters(parameters);
                }
            }
            kind::MODULE_ANNOTATION
            | kind::PACKAGE_ANNOTATION
            | kind::STRUCT_CATEGORY_DECLARATION => {
                self.declaration_annotations(node);
            }
            _ => {}
        }
    }

    fn declaration_annotations(&mut self, node: Node) {
        if let Some(block) = node.field(field::ANNOTATIONS) {
            let annotations = self.annotation_block(block);
            self.body.roots.annotations.extend(annotations);
        }
    }

    fn parameters(&mut self, list: Node) -> Vec<Parameter> {
        let mut cursor = list.walk();
        let parameters: Vec<Node> = list
            .named_children(&mut cursor)
            .filter(|parameter| parameter.node_kind() == kind::PARAMETER)
            .collect();
        parameters
            .into_iter()
            .map(|parameter| {
                let initializer = if let Some(default) = parameter.field(field::DEFAULT) {
                    Initializer::Value(self.expression(default, 0))
                } else if let Some(arguments) = parameter.field(field::ARGUMENTS) {
                    Initializer::Arguments(self.arguments(arguments, 0))
                } else {
                    Initializer::None
                };
                self.parameter_like(parameter, initializer)
            })
            .collect()
    }

    fn field(&mut self, field: Node) -> Parameter {
        let initializer = match field.field(field::VALUE) {
            Some(value) => Initializer::Value(self.expression(value, 0)),
            None => Initializer::None,
        };
        self.parameter_like(field, initializer)
    }

    fn parameter_like(&mut self, node: Node, default: Initializer) -> Parameter {
        let ty = node
            .field(field::TYPE)
            .map_or(TypeRef::Missing, |ty| self.type_ref(ty, 0));
        let name = node.field(field::NAME);
        let annotations = node
            .field(field::ANNOTATIONS)
            .map(|block| self.annotation_block(block))
            .unwrap_or_default();
        Parameter {
            ty,
            name: name.map_or(String::new(), |name| self.source(name).to_string()),
            name_range: name.map_or(node.start_byte()..node.start_byte(), |name| {
                name.byte_range()
            }),
            default,
            annotations,
        }
    }

    fn annotation_block(&mut self, block: Node) -> Vec<AnnotationUse> {
        let mut cursor = block.walk();
        let annotations: Vec<Node> = block
            .named_children(&mut cursor)
            .filter(|annotation| annotation.node_kind() == kind::ANNOTATION)
            .collect();
        annotations
            .into_iter()
            .filter_map(|annotation| {
                let name = annotation.field(field::NAME)?;
                let arguments = annotation
                    .field(field::ARGUMENTS)
                    .map(|arguments| self.arguments(arguments, 0))
                    .unwrap_or_default();
                Some(AnnotationUse {
                    name: self.path(name),
                    name_range: name.byte_range(),
                    arguments,
                })
            })
            .collect()
    }

    // Types.

    fn type_ref(&mut self, node: Node, depth: usize) -> TypeRef {
        if depth > MAX_DEPTH || node.is_error() || node.is_missing() {
            return TypeRef::Missing;
        }
        match node.node_kind() {
            kind::BUILTIN_TYPE => TypeRef::Builtin(self.source(node).to_string()),
            kind::AUTO_TYPE => TypeRef::Auto,
            kind::TYPE_IDENTIFIER
            | kind::IDENTIFIER
            | kind::QUALIFIED_TYPE
            | kind::QUALIFIED_NAME => TypeRef::Named(self.path(node)),
            kind::FREQUENCY_QUALIFIED_TYPE => {
                let uniform = node
                    .field(field::QUALIFIER)
                    .is_some_and(|qualifier| self.source(qualifier) == "uniform");
                let ty = node
                    .field(field::TYPE)
                    .map_or(TypeRef::Missing, |ty| self.type_ref(ty, depth + 1));
                TypeRef::Qualified {
                    uniform,
                    ty: Box::new(ty),
                }
            }
            kind::ARRAY_TYPE => {
                let element = node
                    .field(field::ELEMENT)
                    .map_or(TypeRef::Missing, |element| {
                        self.type_ref(element, depth + 1)
                    });
                let size = match node.field(field::SIZE) {
                    None => ArraySizeRef::Unsized,
                    Some(size) if size.node_kind() == kind::DEFERRED_SIZE => {
                        ArraySizeRef::Deferred(
                            size.field(field::NAME)
                                .map_or(String::new(), |name| self.source(name).to_string()),
                        )
                    }
                    Some(size) => ArraySizeRef::Expr(self.expression(size, depth + 1)),
                };
                TypeRef::Array {
                    element: Box::new(element),
                    size,
                }
            }
            _ => TypeRef::Missing,
        }
    }

    /// `x`, `a::b::x`, `::a::x` as written.
    fn path(&self, node: Node) -> Path {
        if matches!(
            node.node_kind(),
            kind::IDENTIFIER | kind::RESERVED_IDENTIFIER | kind::TYPE_IDENTIFIER
        ) {
            return Path {
                absolute: false,
                segments: vec![self.source(node).to_string()],
            };
        }
        let mut cursor = node.walk();
        let mut absolute = false;
        let mut segments = Vec::new();
        for (index, child) in node.children(&mut cursor).enumerate() {
            match child.node_kind() {
                "::" if index == 0 => absolute = true,
                "::" => {}
                _ if child.is_named() || matches!(child.node_kind(), "." | "..") => {
                    segments.push(self.source(child).to_string());
                }
                _ => {}
            }
        }
        Path { absolute, segments }
    }

    // Statements.

    fn statement(&mut self, node: Node, depth: usize) -> StmtId {
        let range = node.byte_range();
        if depth > MAX_DEPTH || node.is_error() || node.is_missing() {
            return self.alloc_stmt(Stmt::Missing, range);
        }
        let condition = |this: &mut Self, node: Node| match node.field(field::CONDITION) {
            Some(condition) => this.expression(condition, depth + 1),
            None => this.missing_expr(node.end_byte()),
        };
        let stmt = match node.node_kind() {
            kind::COMPOUND_STATEMENT => {
                let mut cursor = node.walk();
                let children: Vec<Node> = node
                    .named_children(&mut cursor)
                    .filter(|child| child.node_kind() != kind::COMMENT)
                    .collect();
                Stmt::Block(
                    children
                        .into_iter()
                        .map(|child| self.statement(child, depth + 1))
                        .collect(),
                )
            }
            kind::EXPRESSION_STATEMENT => {
                let mut cursor = node.walk();
                let expression = node
                    .named_children(&mut cursor)
                    .find(|child| child.node_kind() != kind::COMMENT);
                Stmt::Expr(expression.map(|expression| self.expression(expression, depth + 1)))
            }
            kind::VARIABLE_DECLARATION | kind::CONSTANT_DECLARATION => {
                return self.variables(node, depth + 1);
            }
            kind::STRUCT_DECLARATION | kind::ENUM_DECLARATION | kind::TYPEDEF_DECLARATION => {
                Stmt::LocalType
            }
            kind::IF_STATEMENT => {
                let condition = condition(self, node);
                let then = match node.field(field::CONSEQUENCE) {
                    Some(then) => self.statement(then, depth + 1),
                    None => self.alloc_stmt(Stmt::Missing, node.end_byte()..node.end_byte()),
                };
                let otherwise = node
                    .field(field::ALTERNATIVE)
                    .map(|otherwise| self.statement(otherwise, depth + 1));
                Stmt::If {
                    condition,
                    then,
                    otherwise,
                }
            }
            kind::SWITCH_STATEMENT => {
                let condition = condition(self, node);
                let mut cases = Vec::new();
                if let Some(body) = node.field(field::BODY) {
                    let mut cursor = body.walk();
                    let labels: Vec<Node> = body
                        .named_children(&mut cursor)
                        .filter(|label| {
                            matches!(label.node_kind(), kind::SWITCH_CASE | kind::DEFAULT_CASE)
                        })
                        .collect();
                    for label in labels {
                        let value = label
                            .field(field::VALUE)
                            .map(|value| self.expression(value, depth + 1));
                        let mut cursor = label.walk();
                        let statements: Vec<Node> = label
                            .named_children(&mut cursor)
                            .filter(|child| {
                                Some(child.id()) != label.field(field::VALUE).map(|v| v.id())
                                    && child.node_kind() != kind::COMMENT
                            })
                            .collect();
                        let body = statements
                            .into_iter()
                            .map(|statement| self.statement(statement, depth + 1))
                            .collect();
                        cases.push(SwitchCase { value, body });
                    }
                }
                Stmt::Switch { condition, cases }
            }
            kind::WHILE_STATEMENT => {
                let condition = condition(self, node);
                let body = self.child_statement(node, field::BODY, depth);
                Stmt::While { condition, body }
            }
            kind::DO_STATEMENT => {
                let body = self.child_statement(node, field::BODY, depth);
                let condition = condition(self, node);
                Stmt::DoWhile { body, condition }
            }
            kind::FOR_STATEMENT => {
                let initializer = node
                    .field(field::INITIALIZER)
                    .map(|initializer| self.statement(initializer, depth + 1));
                let condition = node
                    .field(field::CONDITION)
                    .map(|condition| self.expression(condition, depth + 1));
                let update = node
                    .field(field::UPDATE)
                    .map(|update| self.expression(update, depth + 1));
                let body = self.child_statement(node, field::BODY, depth);
                Stmt::For {
                    initializer,
                    condition,
                    update,
                    body,
                }
            }
            kind::BREAK_STATEMENT => Stmt::Break,
            kind::CONTINUE_STATEMENT => Stmt::Continue,
            kind::RETURN_STATEMENT => Stmt::Return(
                node.field(field::VALUE)
                    .map(|value| self.expression(value, depth + 1)),
            ),
            _ => Stmt::Missing,
        };
        self.alloc_stmt(stmt, range)
    }

    fn child_statement(&mut self, node: Node, field: Field, depth: usize) -> StmtId {
        match node.field(field) {
            Some(child) => self.statement(child, depth + 1),
            None => self.alloc_stmt(Stmt::Missing, node.end_byte()..node.end_byte()),
        }
    }

    /// A variable or constant declaration, as one statement.
    fn variables(&mut self, node: Node, depth: usize) -> StmtId {
        let constant = node.node_kind() == kind::CONSTANT_DECLARATION;
        let ty = node
            .field(field::TYPE)
            .map_or(TypeRef::Missing, |ty| self.type_ref(ty, depth + 1));
        let mut cursor = node.walk();
        let declarators: Vec<Node> = node.fields(field::DECLARATOR, &mut cursor).collect();
        let declarators = declarators
            .into_iter()
            .map(|declarator| self.declarator(declarator, depth + 1))
            .collect();
        self.alloc_stmt(
            Stmt::Variables {
                constant,
                ty,
                declarators,
            },
            node.byte_range(),
        )
    }

    /// A variable's, constant's or enum value's name and initializer.
    fn declarator(&mut self, node: Node, depth: usize) -> Declarator {
        let name = node.field(field::NAME);
        let initializer = if let Some(value) = node.field(field::VALUE) {
            Initializer::Value(self.expression(value, depth + 1))
        } else if let Some(arguments) = node.field(field::ARGUMENTS) {
            Initializer::Arguments(self.arguments(arguments, depth + 1))
        } else {
            Initializer::None
        };
        let annotations = node
            .field(field::ANNOTATIONS)
            .map(|block| self.annotation_block(block))
            .unwrap_or_default();
        Declarator {
            name: name.map_or(String::new(), |name| self.source(name).to_string()),
            name_range: name.map_or(node.start_byte()..node.start_byte(), |name| {
                name.byte_range()
            }),
            initializer,
            annotations,
        }
    }

    // Expressions.

    fn arguments(&mut self, list: Node, depth: usize) -> Vec<Argument> {
        let mut cursor = list.walk();
        let arguments: Vec<Node> = list
            .named_children(&mut cursor)
            .filter(|argument| argument.node_kind() != kind::COMMENT)
            .collect();
        arguments
            .into_iter()
            .map(|argument| {
                if argument.node_kind() == kind::NAMED_ARGUMENT {
                    let name = argument
                        .field(field::NAME)
                        .map(|name| self.source(name).to_string());
                    let value = match argument.field(field::VALUE) {
                        Some(value) => self.expression(value, depth + 1),
                        None => self.missing_expr(argument.end_byte()),
                    };
                    Argument { name, value }
                } else {
                    Argument {
                        name: None,
                        value: self.expression(argument, depth + 1),
                    }
                }
            })
            .collect()
    }

    fn operand(&mut self, node: Node, field: Field, depth: usize) -> ExprId {
        match node.field(field) {
            Some(child) => self.expression(child, depth + 1),
            None => self.missing_expr(node.end_byte()),
        }
    }

    fn operator(&self, node: Node) -> &str {
        node.field(field::OPERATOR)
            .map_or("", |operator| self.source(operator))
    }

    fn expression(&mut self, node: Node, depth: usize) -> ExprId {
        let range = node.byte_range();
        if depth > MAX_DEPTH || node.is_error() || node.is_missing() {
            return self.alloc_expr(Expr::Missing, range);
        }
        let expr = match node.node_kind() {
            kind::PARENTHESIZED_EXPRESSION => {
                let mut cursor = node.walk();
                let inner = node
                    .named_children(&mut cursor)
                    .find(|child| child.node_kind() != kind::COMMENT);
                let id = match inner {
                    Some(inner) => self.expression(inner, depth + 1),
                    None => self.missing_expr(node.end_byte()),
                };
                // The parentheses' range leads to the expression inside.
                self.by_range.push((range, id));
                return id;
            }
            kind::IDENTIFIER | kind::RESERVED_IDENTIFIER | kind::QUALIFIED_NAME => {
                Expr::Name(self.path(node))
            }
            kind::BUILTIN_TYPE => Expr::Name(Path {
                absolute: false,
                segments: vec![self.source(node).to_string()],
            }),
            kind::BOOLEAN_LITERAL => Expr::Literal(Literal::Bool(self.source(node) == "true")),
            kind::INTEGER_LITERAL => Expr::Literal(Literal::Int(self.source(node).to_string())),
            kind::FLOAT_LITERAL => Expr::Literal(Literal::Float(self.source(node).to_string())),
            kind::ENUM_LITERAL => {
                Expr::Literal(Literal::IntensityMode(self.source(node).to_string()))
            }
            kind::STRING_LITERAL | kind::CONCATENATED_STRING => Expr::Literal(Literal::String(
                crate::hir::const_eval::string_value(node, self.text),
            )),
            kind::CALL_EXPRESSION => {
                let callee = match node.field(field::FUNCTION) {
                    Some(function) => match function.node_kind() {
                        kind::IDENTIFIER | kind::RESERVED_IDENTIFIER | kind::QUALIFIED_NAME => {
                            Callee::Name(self.path(function))
                        }
                        kind::BUILTIN_TYPE | kind::ARRAY_TYPE => {
                            Callee::Type(self.type_ref(function, depth + 1))
                        }
                        _ => Callee::Expr(self.expression(function, depth + 1)),
                    },
                    None => Callee::Expr(self.missing_expr(node.start_byte())),
                };
                let arguments = node
                    .field(field::ARGUMENTS)
                    .map(|arguments| self.arguments(arguments, depth))
                    .unwrap_or_default();
                Expr::Call { callee, arguments }
            }
            kind::OPERATOR_CALL => {
                let arguments = node
                    .field(field::ARGUMENTS)
                    .map(|arguments| self.arguments(arguments, depth))
                    .unwrap_or_default();
                Expr::Call {
                    callee: Callee::Operator(self.operator(node).to_string()),
                    arguments,
                }
            }
            kind::MEMBER_EXPRESSION => Expr::Member {
                object: self.operand(node, field::OBJECT, depth),
                member: node
                    .field(field::MEMBER)
                    .map_or(String::new(), |member| self.source(member).to_string()),
            },
            kind::SUBSCRIPT_EXPRESSION => Expr::Index {
                object: self.operand(node, field::OBJECT, depth),
                index: self.operand(node, field::INDEX, depth),
            },
            kind::UPDATE_EXPRESSION => {
                let increment = self.operator(node) == "++";
                let prefix = node
                    .child(0)
                    .is_some_and(|first| matches!(first.node_kind(), "++" | "--"));
                Expr::Update {
                    increment,
                    prefix,
                    operand: self.operand(node, field::ARGUMENT, depth),
                }
            }
            kind::UNARY_EXPRESSION => match UnaryOperator::from_token(self.operator(node)) {
                Some(op) => Expr::Unary {
                    op,
                    operand: self.operand(node, field::ARGUMENT, depth),
                },
                None => Expr::Missing,
            },
            kind::BINARY_EXPRESSION => match BinaryOperator::from_token(self.operator(node)) {
                Some(op) => Expr::Binary {
                    op,
                    left: self.operand(node, field::LEFT, depth),
                    right: self.operand(node, field::RIGHT, depth),
                },
                None => Expr::Missing,
            },
            kind::ASSIGNMENT_EXPRESSION => {
                let token = self.operator(node);
                let op = if token == "=" {
                    None
                } else {
                    BinaryOperator::from_token(token)
                };
                Expr::Assign {
                    op,
                    target: self.operand(node, field::LEFT, depth),
                    value: self.operand(node, field::RIGHT, depth),
                }
            }
            kind::CONDITIONAL_EXPRESSION => Expr::Conditional {
                condition: self.operand(node, field::CONDITION, depth),
                then: self.operand(node, field::CONSEQUENCE, depth),
                otherwise: self.operand(node, field::ALTERNATIVE, depth),
            },
            kind::COMMA_EXPRESSION => Expr::Sequence {
                left: self.operand(node, field::LEFT, depth),
                right: self.operand(node, field::RIGHT, depth),
            },
            kind::LET_EXPRESSION => {
                let mut cursor = node.walk();
                let declarations: Vec<Node> =
                    node.fields(field::DECLARATION, &mut cursor).collect();
                let declarations = declarations
                    .into_iter()
                    .map(|declaration| self.variables(declaration, depth + 1))
                    .collect();
                Expr::Let {
                    declarations,
                    body: self.operand(node, field::BODY, depth),
                }
            }
            kind::CAST_EXPRESSION => Expr::Cast {
                to: node
                    .field(field::TYPE)
                    .map_or(TypeRef::Missing, |ty| self.type_ref(ty, depth + 1)),
                value: self.operand(node, field::VALUE, depth),
            },
            _ => Expr::Missing,
        };
        self.alloc_expr(expr, range)
    }
}
