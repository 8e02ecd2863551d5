//! Expressions other than calls: names, members (6.9), subscripts
//! (6.10), the operators of section 6.15 with enum comparisons,
//! assignments to lvalues and the conditional operator.

use crate::diagnostic::Diagnostic;
use crate::hir::resolve::{Definition, LocalKind};
use crate::hir::signatures::constant_type;
use crate::hir::{ItemKind, module_items};
use crate::syntax::{NodeExt, field, kind};
use crate::types::{
    ArraySize, BinaryOperator, ItemRef, Type, UnaryOperator, binary_result, unary_result,
};
use tree_sitter::Node;

use super::{Inferer, MAX_DEPTH, member_type};

impl<'db> Inferer<'db> {
    pub(super) fn expression(&mut self, node: Node, depth: usize) -> Type {
        let ty = self.expression_type(node, depth);
        if ty.is_known() {
            self.expression_types.push((node.byte_range(), ty.clone()));
        }
        ty
    }

    pub(super) fn expression_type(&mut self, node: Node, depth: usize) -> Type {
        if depth > MAX_DEPTH || node.is_error() || node.is_missing() {
            return Type::Unknown;
        }
        let text = &self.text[node.byte_range()];
        match node.node_kind() {
            kind::BOOLEAN_LITERAL => Type::BOOL,
            kind::INTEGER_LITERAL => Type::INT,
            kind::FLOAT_LITERAL => {
                if text.ends_with(['d', 'D']) {
                    Type::DOUBLE
                } else {
                    Type::FLOAT
                }
            }
            kind::STRING_LITERAL | kind::CONCATENATED_STRING => Type::String,
            kind::ENUM_LITERAL => Type::IntensityMode,
            kind::IDENTIFIER | kind::RESERVED_IDENTIFIER | kind::QUALIFIED_NAME => {
                self.name_type(node)
            }
            kind::PARENTHESIZED_EXPRESSION => node
                .named_child(0)
                .map_or(Type::Unknown, |inner| self.expression(inner, depth + 1)),
            kind::COMMA_EXPRESSION => {
                if let Some(left) = node.field(field::LEFT) {
                    self.expression(left, depth + 1);
                }
                node.field(field::RIGHT)
                    .map_or(Type::Unknown, |right| self.expression(right, depth + 1))
            }
            kind::CALL_EXPRESSION => self.call(node, depth),
            kind::MEMBER_EXPRESSION => self.member(node, depth),
            kind::SUBSCRIPT_EXPRESSION => self.subscript(node, depth),
            kind::BINARY_EXPRESSION => self.binary(node, depth),
            kind::UNARY_EXPRESSION | kind::UPDATE_EXPRESSION => self.unary(node, depth),
            kind::ASSIGNMENT_EXPRESSION => self.assignment(node, depth),
            kind::CONDITIONAL_EXPRESSION => self.conditional(node, depth),
            kind::LET_EXPRESSION => {
                let outer = std::mem::replace(&mut self.in_expression_body, true);
                let mut cursor = node.walk();
                let declarations: Vec<Node> =
                    node.fields(field::DECLARATION, &mut cursor).collect();
                for declaration in declarations {
                    self.declaration(declaration, depth + 1);
                }
                let ty = node
                    .field(field::BODY)
                    .map_or(Type::Unknown, |body| self.expression(body, depth + 1));
                self.in_expression_body = outer;
                ty
            }
            kind::CAST_EXPRESSION => {
                if let Some(value) = node.field(field::VALUE) {
                    self.expression(value, depth + 1);
                }
                self.lower(node.field(field::TYPE))
            }
            kind::OPERATOR_CALL => {
                if let Some(arguments) = node.field(field::ARGUMENTS) {
                    self.arguments(arguments, depth);
                }
                Type::Unknown
            }
            _ => Type::Unknown,
        }
    }

    pub(super) fn name_type(&mut self, node: Node) -> Type {
        let Some(reference) = self.names.reference_at(&node.byte_range()) else {
            return Type::Unknown;
        };
        match &reference.resolution {
            Ok(Definition::Local { name_range, .. }) => self
                .locals
                .get(&(name_range.start, name_range.end))
                .cloned()
                .unwrap_or(Type::Unknown),
            Ok(Definition::Item { file, index }) => {
                let item = ItemRef {
                    file: *file,
                    index: *index,
                };
                let Some(declaration) = module_items(self.db, *file).items.get(*index) else {
                    return Type::Unknown;
                };
                match declaration.kind {
                    ItemKind::Constant => constant_type(self.db, self.workspace, item),
                    ItemKind::EnumValue => declaration.parent.map_or(Type::Unknown, |parent| {
                        Type::Enum(ItemRef {
                            file: *file,
                            index: parent,
                        })
                    }),
                    kind => {
                        let what = match kind {
                            ItemKind::Function | ItemKind::Variant => {
                                "a function: MDL has no function values, so call it"
                            }
                            ItemKind::Annotation => "an annotation, which only annotates",
                            _ => "a type: construct a value of it with a call",
                        };
                        self.diagnostics.push(
                            Diagnostic::error(
                                "not-a-value",
                                node.byte_range(),
                                format!(
                                    "`{}` is {what} (MDL 1.4 sections 6, 12)",
                                    &self.text[node.byte_range()]
                                ),
                            )
                            .with_related_item(
                                *file,
                                *index,
                                "declared here",
                            ),
                        );
                        Type::Unknown
                    }
                }
            }
            _ => Type::Unknown,
        }
    }

    pub(super) fn member(&mut self, node: Node, depth: usize) -> Type {
        let object = node
            .field(field::OBJECT)
            .map_or(Type::Unknown, |object| self.expression(object, depth + 1));
        let Some(member) = node.field(field::MEMBER) else {
            return Type::Unknown;
        };
        let name = &self.text[member.byte_range()];
        let found = member_type(self.db, self.workspace, &object, name);
        match found {
            Some(ty) => ty,
            None => {
                let what = match &object {
                    Type::Color => format!(
                        "`color` has no members (MDL 1.4 section 6.11); `{name}` is not one"
                    ),
                    Type::Vector(_, n) => format!(
                        "`{}` has the members {} only (MDL 1.4 section 6.8.3)",
                        self.describe(&object),
                        ["x", "y", "z", "w"][..*n as usize].join(", ")
                    ),
                    _ => format!("`{}` has no member `{name}`", self.describe(&object)),
                };
                self.diagnostics.push(Diagnostic::error(
                    "unknown-member",
                    member.byte_range(),
                    what,
                ));
                Type::Unknown
            }
        }
    }

    pub(super) fn subscript(&mut self, node: Node, depth: usize) -> Type {
        let object = node
            .field(field::OBJECT)
            .map_or(Type::Unknown, |object| self.expression(object, depth + 1));
        if let Some(index) = node.field(field::INDEX) {
            let index_type = self.expression(index, depth + 1);
            if !index_type.converts_to(&Type::INT) {
                self.diagnostics.push(Diagnostic::error(
                    "index-not-int",
                    index.byte_range(),
                    format!(
                        "an index is an `int`, not `{}` (MDL 1.4 section 7.4)",
                        self.describe(&index_type)
                    ),
                ));
            } else {
                self.check_bounds(&object, index);
            }
        }
        match &object {
            Type::Array(element, _) => (**element).clone(),
            Type::Vector(s, _) => Type::Scalar(*s),
            Type::Matrix(s, _, rows) => Type::Vector(*s, *rows),
            Type::Unknown => Type::Unknown,
            other => {
                self.diagnostics.push(Diagnostic::error(
                    "not-indexable",
                    node.byte_range(),
                    format!(
                        "`{}` cannot be indexed: only arrays, vectors and matrices can (MDL 1.4 sections 6.8.3, 6.9.3, 7.4)",
                        self.describe(other)
                    ),
                ));
                Type::Unknown
            }
        }
    }

    /// Section 7.4: an index outside the array "may not be checked" at run
    /// time and is undefined behavior; where the index is a constant and
    /// the size known, it is certainly a mistake.
    pub(super) fn check_bounds(&mut self, object: &Type, index: Node) {
        let length = match object {
            Type::Array(_, ArraySize::Immediate(n)) => i64::from(*n),
            Type::Vector(_, n) => i64::from(*n),
            Type::Matrix(_, columns, _) => i64::from(*columns),
            _ => return,
        };
        let Ok(Some(value)) =
            crate::hir::const_eval::evaluate(self.db, self.workspace, self.context(), index)
        else {
            return;
        };
        let Some(value) = value.as_int() else {
            return;
        };
        if !(0..length).contains(&value) {
            self.diagnostics.push(Diagnostic::warning(
                "index-out-of-bounds",
                index.byte_range(),
                format!(
                    "index {value} is outside `{}`, whose indices are 0 to {} (MDL 1.4 section 7.4)",
                    self.describe(object),
                    length - 1
                ),
            ));
        }
    }

    pub(super) fn operator_text(&self, node: Node) -> &'db str {
        node.field(field::OPERATOR)
            .map_or("", |op| &self.text[op.byte_range()])
    }

    pub(super) fn binary(&mut self, node: Node, depth: usize) -> Type {
        let left = node
            .field(field::LEFT)
            .map_or(Type::Unknown, |l| self.expression(l, depth + 1));
        let right = node
            .field(field::RIGHT)
            .map_or(Type::Unknown, |r| self.expression(r, depth + 1));
        let token = self.operator_text(node);
        let Some(op) = BinaryOperator::from_token(token) else {
            return Type::Unknown;
        };
        if let Some(diagnostic) = self.enum_comparison(node, op, &left, &right) {
            self.diagnostics.push(diagnostic);
            return Type::BOOL;
        }
        match binary_result(op, &left, &right) {
            Some(ty) => ty,
            None => {
                let operands =
                    format!("`{}` and `{}`", self.describe(&left), self.describe(&right));
                self.no_matching_operator(node, token, &operands);
                Type::Unknown
            }
        }
    }

    /// A comparison of values of two different enum types. Section 9
    /// lets both convert to `int`, which would compare them; NVIDIA's
    /// compiler rejects it, since two enums' values mean unrelated things.
    pub(super) fn enum_comparison(
        &self,
        node: Node,
        op: BinaryOperator,
        left: &Type,
        right: &Type,
    ) -> Option<Diagnostic> {
        use BinaryOperator::*;
        if !matches!(
            op,
            Less | LessEqual | Greater | GreaterEqual | Equal | NotEqual
        ) {
            return None;
        }
        let is_enum = |ty: &Type| matches!(ty, Type::Enum(_) | Type::IntensityMode);
        if !is_enum(left) || !is_enum(right) || left == right {
            return None;
        }
        let range = node
            .field(field::OPERATOR)
            .map_or(node.byte_range(), |op| op.byte_range());
        Some(Diagnostic::error(
            "enum-comparison",
            range,
            format!(
                "`{}` compares values of two enum types, `{}` and `{}`: compare values of one enum type, or convert both to `int` explicitly (MDL 1.4 section 9)",
                self.operator_text(node),
                self.describe(left),
                self.describe(right)
            ),
        ))
    }

    /// Section 6: no built-in overload of the operator takes the operands
    /// (described as MDL writes their types); reported at the operator.
    pub(super) fn no_matching_operator(&mut self, node: Node, token: &str, operands: &str) {
        let range = node
            .field(field::OPERATOR)
            .map_or(node.byte_range(), |op| op.byte_range());
        self.diagnostics.push(Diagnostic::error(
            "no-matching-operator",
            range,
            format!("`{token}` cannot be applied to {operands} (MDL 1.4 section 6)"),
        ));
    }

    pub(super) fn unary(&mut self, node: Node, depth: usize) -> Type {
        let argument = node.field(field::ARGUMENT);
        let operand = argument.map_or(Type::Unknown, |argument| {
            self.expression(argument, depth + 1)
        });
        let token = self.operator_text(node);
        if node.node_kind() == kind::UPDATE_EXPRESSION
            && let Some(argument) = argument
            && let Some(diagnostic) = self.not_an_lvalue(argument, token)
        {
            self.diagnostics.push(diagnostic);
            return operand;
        }
        let Some(op) = UnaryOperator::from_token(token) else {
            return Type::Unknown;
        };
        match unary_result(op, &operand) {
            Some(ty) => ty,
            None => {
                let operand = format!("`{}`", self.describe(&operand));
                self.no_matching_operator(node, token, &operand);
                Type::Unknown
            }
        }
    }

    pub(super) fn assignment(&mut self, node: Node, depth: usize) -> Type {
        let left_node = node.field(field::LEFT);
        let left = left_node.map_or(Type::Unknown, |l| self.expression(l, depth + 1));
        let right_node = node.field(field::RIGHT);
        let right = right_node.map_or(Type::Unknown, |r| self.expression(r, depth + 1));
        let token = self.operator_text(node);
        if let Some(left_node) = left_node
            && let Some(diagnostic) = self.not_an_lvalue(left_node, token)
        {
            self.diagnostics.push(diagnostic);
            return left;
        }
        let value = if token == "=" {
            right.clone()
        } else {
            match BinaryOperator::from_token(token).and_then(|op| binary_result(op, &left, &right))
            {
                Some(ty) => ty,
                None => {
                    let operands =
                        format!("`{}` and `{}`", self.describe(&left), self.describe(&right));
                    self.no_matching_operator(node, token, &operands);
                    return left;
                }
            }
        };
        if !value.converts_to(&left)
            && let Some(right_node) = right_node
        {
            self.diagnostics.push(Diagnostic::error(
                "assignment-type-mismatch",
                right_node.byte_range(),
                format!(
                    "`{}` does not convert implicitly to `{}`, the type assigned to (MDL 1.4 section 6.2)",
                    self.describe(&value),
                    self.describe(&left)
                ),
            ));
        }
        left
    }

    /// Why `target` cannot be assigned to or incremented by `operator`
    /// (sections 6.4 and 6.6, 7, 12.7, 13.8), or `None` when it is an
    /// lvalue: a variable or parameter, or a field or element of one.
    pub(super) fn not_an_lvalue(&self, target: Node, operator: &str) -> Option<Diagnostic> {
        let mut base = target;
        loop {
            base = match base.node_kind() {
                kind::PARENTHESIZED_EXPRESSION => base.named_child(0)?,
                kind::MEMBER_EXPRESSION | kind::SUBSCRIPT_EXPRESSION => {
                    base.field(field::OBJECT)?
                }
                _ => break,
            };
        }
        let error = |message: String| {
            Some(Diagnostic::error(
                "not-an-lvalue",
                target.byte_range(),
                format!("`{operator}` needs a variable: {message}"),
            ))
        };
        if !matches!(
            base.node_kind(),
            kind::IDENTIFIER | kind::RESERVED_IDENTIFIER | kind::QUALIFIED_NAME
        ) {
            return error(
                "only variables, their fields and their elements can be assigned to (MDL 1.4 section 6.4)"
                    .to_string(),
            );
        }
        let reference = self.names.reference_at(&base.byte_range())?;
        let name = &self.text[base.byte_range()];
        match &reference.resolution {
            Ok(Definition::Local { kind, .. }) => match kind {
                LocalKind::SizeIdentifier | LocalKind::Constant => error(
                    "size identifiers and constants are read-only (MDL 1.4 sections 6.6 and 7)"
                        .to_string(),
                ),
                LocalKind::EnumValue => error(format!(
                    "`{name}` is an enum value, which is read-only (MDL 1.4 section 9)"
                )),
                // A let variable has its own diagnostic
                // (`let-variable-assignment`).
                LocalKind::Parameter if self.in_expression_body => error(format!(
                    "`{name}` is a parameter of a material, a variant or a let-expression, which are read-only (MDL 1.4 sections 12.7 and 13.8)"
                )),
                _ => None,
            },
            Ok(Definition::Item { file, index }) => {
                let kind = module_items(self.db, *file).items.get(*index)?.kind;
                error(format!(
                    "`{name}` is {}, not a variable (MDL 1.4 section 6.4)",
                    kind.describe_with_article()
                ))
            }
            _ => None,
        }
    }

    /// Section 6.4: the first operand "must be of type bool", and the
    /// other two "must have the same type", which is the type of the
    /// expression. Operands that differ only by an implicit conversion
    /// (`b ? 1 : 0.5`) take the wider type, as the MDL SDK does.
    pub(super) fn conditional(&mut self, node: Node, depth: usize) -> Type {
        if let Some(condition) = node.field(field::CONDITION) {
            let ty = self.expression(condition, depth + 1);
            if ty.is_known() && ty != Type::BOOL {
                self.diagnostics.push(Diagnostic::error(
                    "condition-not-bool",
                    condition.byte_range(),
                    format!(
                        "the condition of `?:` is a `bool`, not `{}` (MDL 1.4 section 6.4)",
                        self.describe(&ty)
                    ),
                ));
            }
        }
        let consequence = node
            .field(field::CONSEQUENCE)
            .map_or(Type::Unknown, |c| self.expression(c, depth + 1));
        let alternative = node
            .field(field::ALTERNATIVE)
            .map_or(Type::Unknown, |a| self.expression(a, depth + 1));
        if alternative.converts_to(&consequence) && consequence.is_known() {
            consequence
        } else if consequence.converts_to(&alternative) {
            alternative
        } else {
            self.diagnostics.push(Diagnostic::error(
                "conditional-type-mismatch",
                node.byte_range(),
                format!(
                    "the two results of `?:` have the types `{}` and `{}`; they must have the same type (MDL 1.4 section 6.4)",
                    self.describe(&consequence),
                    self.describe(&alternative)
                ),
            ));
            Type::Unknown
        }
    }
}
