//! Types of expressions (sections 6 to 13) and the checks that need them:
//! calls resolved by the overload rules of section 12.4, operators, member
//! selection, subscripts, assignments and `return` values. A type that
//! cannot be determined is `Unknown`, which satisfies every rule, so one
//! mistake gives one diagnostic and unmodeled constructs give none.

use crate::syntax::{field, kind};
use std::collections::HashMap;
use std::ops::Range;

use tree_sitter::Node;

use super::resolve::{Definition, FileNames, LocalKind};
use super::signatures::{
    Signature, constant_type, constructors, describe_type, function_signature, item_type,
    lower_type, struct_fields,
};
use super::{ItemKind, SyntaxContext, module_items};
use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::input::{SourceFile, Workspace};
use crate::modules::{ModuleRef, import_brings, module_exports, module_imports};
use crate::syntax::units::{Unit, unit_tree, units_with_starts};
use crate::types::{
    ArraySize, BinaryOperator, ItemRef, Scalar, Type, UnaryOperator, binary_result, unary_result,
};

/// A call of a function, resolved to one declaration.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ResolvedCall {
    /// The function whose body (or default) makes the call.
    pub caller: Option<ItemRef>,
    pub callee: ItemRef,
    /// The callee's name as written in the call.
    pub range: Range<usize>,
}

#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct FileTypes {
    pub diagnostics: Vec<Diagnostic>,
    pub calls: Vec<ResolvedCall>,
    /// The type of every typed expression, by its range.
    pub expression_types: Vec<(Range<usize>, Type)>,
    /// The declared type of every parameter and local, by its name's range.
    pub declared_types: Vec<(Range<usize>, Type)>,
}

impl FileTypes {
    /// The type of the expression that spans exactly `range`
    /// (`expression_types` is sorted by range).
    pub fn type_of(&self, range: &Range<usize>) -> Option<&Type> {
        let key = (range.start, range.end);
        self.expression_types
            .binary_search_by_key(&key, |(r, _)| (r.start, r.end))
            .ok()
            .map(|index| &self.expression_types[index].1)
    }

    /// The type of the innermost expression that contains `offset`.
    pub fn type_at(&self, offset: usize) -> Option<&Type> {
        self.expression_types
            .iter()
            .filter(|(range, _)| range.start <= offset && offset < range.end.max(range.start + 1))
            .min_by_key(|(range, _)| range.len())
            .map(|(_, ty)| ty)
    }
}

/// The types of a whole file, with offsets in the file.
#[salsa::tracked(returns(ref))]
pub fn file_types(db: &dyn Db, workspace: Workspace, file: SourceFile) -> FileTypes {
    let mut types = FileTypes {
        diagnostics: super::located_unit_diagnostics(db, file, |unit| {
            &unit_types(db, workspace, unit).diagnostics
        }),
        ..FileTypes::default()
    };
    for (unit, start) in units_with_starts(db, file) {
        let unit = unit_types(db, workspace, unit);
        let shift = |range: &Range<usize>| range.start + start..range.end + start;
        types
            .calls
            .extend(unit.calls.iter().map(|call| ResolvedCall {
                range: shift(&call.range),
                ..call.clone()
            }));
        types.expression_types.extend(
            unit.expression_types
                .iter()
                .map(|(range, ty)| (shift(range), ty.clone())),
        );
        types.declared_types.extend(
            unit.declared_types
                .iter()
                .map(|(range, ty)| (shift(range), ty.clone())),
        );
    }
    types
}

/// The types of one unit, with offsets relative to the unit's start; its
/// diagnostics name other items by index (see [`Diagnostic::locate`]).
#[salsa::tracked(returns(ref), cycle_initial = |_, _, _, _, _| FileTypes::default())]
pub fn unit_types<'db>(db: &'db dyn Db, workspace: Workspace, unit: Unit<'db>) -> FileTypes {
    let context = SyntaxContext::of_unit(db, workspace, unit);
    let mut inferer = Inferer {
        db,
        workspace,
        file: context.file,
        unit: *unit.ordinal(db),
        tree: &unit_tree(db, unit).tree,
        text: context.text,
        names: context.names,
        locals: HashMap::new(),
        return_type: None,
        current_function: None,
        enclosing: Vec::new(),
        switch_conditions: Vec::new(),
        variant_call: None,
        in_expression_body: false,
        diagnostics: Vec::new(),
        calls: Vec::new(),
        expression_types: Vec::new(),
        declared_types: Vec::new(),
    };
    let root = inferer.tree.root_node();
    let mut cursor = root.walk();
    for item in root.named_children(&mut cursor) {
        inferer.item(item);
    }
    inferer.current_function = None;
    inferer.locals.clear();
    inferer.annotations();
    let mut expression_types = inferer.expression_types;
    expression_types.sort_by_key(|(range, _)| (range.start, range.end));
    FileTypes {
        diagnostics: inferer.diagnostics,
        calls: inferer.calls,
        expression_types,
        declared_types: inferer.declared_types,
    }
}

/// Deeper expressions are not typed (only generated input nests so deep).
const MAX_DEPTH: usize = 500;

struct Argument {
    name: Option<(String, Range<usize>)>,
    ty: Type,
    range: Range<usize>,
}

/// Why a candidate does not match a call (section 12.4).
enum Mismatch {
    TooManyArguments,
    UnknownParameter(usize),
    SetTwice(usize),
    ArgumentType {
        argument: usize,
        parameter: usize,
    },
    Missing(usize),
    /// Section 12.5: two arrays of one size identifier with different sizes.
    ArraySizes {
        argument: usize,
        size: String,
    },
}

struct Inferer<'db> {
    db: &'db dyn Db,
    workspace: Workspace,
    file: SourceFile,
    /// The ordinal of the unit typed; `tree`, `text` and `names` are its
    /// own, and so are the offsets of the results.
    unit: usize,
    tree: &'db tree_sitter::Tree,
    text: &'db str,
    names: &'db FileNames,
    /// The declared types of locals, by the range of their names.
    locals: HashMap<(usize, usize), Type>,
    /// The result type of the function whose body is being typed.
    return_type: Option<Type>,
    /// The function whose declaration is being typed.
    current_function: Option<ItemRef>,
    /// The loops (`true`) and switches (`false`) around the statement.
    enclosing: Vec<bool>,
    /// The condition types of the switches around the statement typed.
    switch_conditions: Vec<Type>,
    /// The call on the right of a function variant, which may leave
    /// parameters without defaults unset (section 12.6).
    variant_call: Option<Range<usize>>,
    /// Whether the expression typed is a body that is an expression (a
    /// material's, a variant's) or inside a let-expression, where
    /// parameters are read-only (12.7, 13.8).
    in_expression_body: bool,
    diagnostics: Vec<Diagnostic>,
    calls: Vec<ResolvedCall>,
    expression_types: Vec<(Range<usize>, Type)>,
    declared_types: Vec<(Range<usize>, Type)>,
}

impl<'db> Inferer<'db> {
    fn context(&self) -> SyntaxContext<'db> {
        SyntaxContext {
            file: self.file,
            text: self.text,
            names: self.names,
        }
    }

    fn describe(&self, ty: &Type) -> String {
        describe_type(self.db, ty)
    }

    fn lower(&self, node: Option<Node>) -> Type {
        node.map_or(Type::Unknown, |node| {
            lower_type(self.db, self.workspace, self.context(), node)
        })
    }

    fn item(&mut self, node: Node) {
        self.current_function = None;
        match node.kind() {
            kind::FUNCTION_DECLARATION => {
                let result = self.lower(node.child_by_field_name(field::RETURN_TYPE));
                self.locals.clear();
                self.current_function = module_items(self.db, self.file)
                    .items
                    .iter()
                    .position(|item| item.unit == self.unit && item.kind == ItemKind::Function)
                    .map(|index| ItemRef {
                        file: self.file,
                        index,
                    });
                if let Some(parameters) = node.child_by_field_name(field::PARAMETERS) {
                    self.parameters(parameters);
                }
                self.return_type = Some(result.clone());
                if let Some(body) = node.child_by_field_name(field::BODY) {
                    if body.kind() == kind::COMPOUND_STATEMENT {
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
                if let Some(body) = node.child_by_field_name(field::BODY) {
                    let call = if body.kind() == kind::LET_EXPRESSION {
                        body.child_by_field_name(field::BODY)
                    } else {
                        Some(body)
                    };
                    self.variant_call = call
                        .filter(|call| call.kind() == kind::CALL_EXPRESSION)
                        .map(|call| call.byte_range());
                    self.in_expression_body = true;
                    let ty = self.expression(body, 0);
                    self.in_expression_body = false;
                    self.variant_call = None;
                    let declared = self.lower(node.child_by_field_name(field::RETURN_TYPE));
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
                if let Some(body) = node.child_by_field_name(field::BODY) {
                    let mut cursor = body.walk();
                    let fields: Vec<Node> = body.named_children(&mut cursor).collect();
                    for field in fields {
                        if let Some(value) = field.child_by_field_name(field::VALUE) {
                            self.expression(value, 0);
                        }
                    }
                }
            }
            _ => {}
        }
    }

    fn parameters(&mut self, list: Node) {
        let mut cursor = list.walk();
        let parameters: Vec<Node> = list
            .named_children(&mut cursor)
            .filter(|n| n.kind() == kind::PARAMETER)
            .collect();
        for parameter in parameters {
            let ty = self.lower(parameter.child_by_field_name(field::TYPE));
            if let Some(default) = parameter.child_by_field_name(field::DEFAULT) {
                let default_type = self.expression(default, 0);
                self.check_initializer(default, &default_type, &ty);
            }
            if let Some(arguments) = parameter.child_by_field_name(field::ARGUMENTS) {
                self.arguments(arguments, 0);
            }
            if let Some(name) = parameter.child_by_field_name(field::NAME) {
                self.declared_types.push((name.byte_range(), ty.clone()));
                self.locals.insert((name.start_byte(), name.end_byte()), ty);
            }
        }
    }

    fn declaration(&mut self, node: Node, depth: usize) {
        let ty = self.lower(node.child_by_field_name(field::TYPE));
        let mut cursor = node.walk();
        let declarators: Vec<Node> = node
            .children_by_field_name("declarator", &mut cursor)
            .collect();
        let type_node = node.child_by_field_name(field::TYPE);
        for declarator in declarators {
            if let Some(value) = declarator.child_by_field_name(field::VALUE) {
                let value_type = self.expression(value, depth + 1);
                self.check_initializer(value, &value_type, &ty);
            }
            if let Some(list) = declarator.child_by_field_name(field::ARGUMENTS) {
                let arguments = self.arguments(list, depth + 1);
                if let Some(type_node) = type_node {
                    self.construct(declarator, type_node, &ty, &arguments);
                }
            }
            if let Some(name) = declarator.child_by_field_name(field::NAME) {
                self.declared_types.push((name.byte_range(), ty.clone()));
                self.locals
                    .insert((name.start_byte(), name.end_byte()), ty.clone());
            }
        }
    }

    /// Section 6.2: `T x = value;` constructs `T` from the value, so any
    /// constructor of `T` that takes it will do, not only an implicit
    /// conversion (`float x = 1.0d;` is legal).
    fn check_initializer(&mut self, value: Node, ty: &Type, declared: &Type) {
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

    fn check_return(&mut self, value: Node, ty: &Type, expected: &Type) {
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

    fn statement(&mut self, node: Node, depth: usize) {
        if depth > MAX_DEPTH || node.is_error() {
            return;
        }
        match node.kind() {
            kind::VARIABLE_DECLARATION | kind::CONSTANT_DECLARATION => {
                self.declaration(node, depth)
            }
            kind::RETURN_STATEMENT => {
                if let Some(value) = node.child_by_field_name(field::VALUE) {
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
                self.enclosing.push(node.kind() != kind::SWITCH_STATEMENT);
                if node.kind() == kind::SWITCH_STATEMENT
                    && let Some(condition) = node.child_by_field_name(field::CONDITION)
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
                if node.kind() == kind::SWITCH_STATEMENT {
                    self.switch_conditions.pop();
                }
                self.enclosing.pop();
            }
            kind::SWITCH_CASE => {
                if let Some(value) = node.child_by_field_name(field::VALUE) {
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
    fn check_statement_condition(&mut self, statement: Node, condition: Node, ty: &Type) {
        if !ty.is_known() || *ty == Type::BOOL {
            return;
        }
        let keyword = match statement.kind() {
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

    fn statement_children(&mut self, node: Node, depth: usize) {
        let children = crate::syntax::children_with_fields(node);
        for (field, child) in children {
            if !child.is_named() {
                continue;
            }
            match field {
                Some("condition") if node.kind() == kind::SWITCH_STATEMENT => {}
                Some("value") if node.kind() == kind::SWITCH_CASE => {}
                Some("condition") => {
                    let ty = self.expression(child, depth + 1);
                    self.check_statement_condition(node, child, &ty);
                }
                Some("value" | "update") => {
                    self.expression(child, depth + 1);
                }
                _ if child.kind().ends_with("_statement")
                    || matches!(
                        child.kind(),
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

    fn expression(&mut self, node: Node, depth: usize) -> Type {
        let ty = self.expression_type(node, depth);
        if ty.is_known() {
            self.expression_types.push((node.byte_range(), ty.clone()));
        }
        ty
    }

    fn expression_type(&mut self, node: Node, depth: usize) -> Type {
        if depth > MAX_DEPTH || node.is_error() || node.is_missing() {
            return Type::Unknown;
        }
        let text = &self.text[node.byte_range()];
        match node.kind() {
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
                if let Some(left) = node.child_by_field_name(field::LEFT) {
                    self.expression(left, depth + 1);
                }
                node.child_by_field_name(field::RIGHT)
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
                let declarations: Vec<Node> = node
                    .children_by_field_name("declaration", &mut cursor)
                    .collect();
                for declaration in declarations {
                    self.declaration(declaration, depth + 1);
                }
                let ty = node
                    .child_by_field_name(field::BODY)
                    .map_or(Type::Unknown, |body| self.expression(body, depth + 1));
                self.in_expression_body = outer;
                ty
            }
            kind::CAST_EXPRESSION => {
                if let Some(value) = node.child_by_field_name(field::VALUE) {
                    self.expression(value, depth + 1);
                }
                self.lower(node.child_by_field_name(field::TYPE))
            }
            kind::OPERATOR_CALL => {
                if let Some(arguments) = node.child_by_field_name(field::ARGUMENTS) {
                    self.arguments(arguments, depth);
                }
                Type::Unknown
            }
            _ => Type::Unknown,
        }
    }

    fn name_type(&mut self, node: Node) -> Type {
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

    fn arguments(&mut self, list: Node, depth: usize) -> Vec<Argument> {
        let mut cursor = list.walk();
        let nodes: Vec<Node> = list
            .named_children(&mut cursor)
            .filter(|n| !n.is_extra())
            .collect();
        nodes
            .into_iter()
            .map(|argument| {
                if argument.kind() == kind::NAMED_ARGUMENT {
                    let name = argument
                        .child_by_field_name(field::NAME)
                        .map(|name| (self.text[name.byte_range()].to_string(), name.byte_range()));
                    let ty = argument
                        .child_by_field_name(field::VALUE)
                        .map_or(Type::Unknown, |value| self.expression(value, depth + 1));
                    let range = argument
                        .child_by_field_name(field::VALUE)
                        .map_or(argument.byte_range(), |v| v.byte_range());
                    Argument { name, ty, range }
                } else {
                    let ty = self.expression(argument, depth + 1);
                    Argument {
                        name: None,
                        ty,
                        range: argument.byte_range(),
                    }
                }
            })
            .collect()
    }

    fn call(&mut self, node: Node, depth: usize) -> Type {
        let arguments = node
            .child_by_field_name(field::ARGUMENTS)
            .map(|list| self.arguments(list, depth))
            .unwrap_or_default();
        // Appendix A: positional arguments come first, named ones after.
        if let Some(first_named) = arguments
            .iter()
            .position(|argument| argument.name.is_some())
            && let Some(late) = arguments[first_named..]
                .iter()
                .find(|argument| argument.name.is_none())
        {
            self.diagnostics.push(Diagnostic::error(
                "positional-after-named",
                late.range.clone(),
                "a positional argument cannot follow a named one (MDL 1.4 section 12)",
            ));
            return Type::Unknown;
        }
        let Some(function) = node.child_by_field_name(field::FUNCTION) else {
            return Type::Unknown;
        };
        match function.kind() {
            kind::BUILTIN_TYPE => {
                let ty = Type::builtin(&self.text[function.byte_range()]).unwrap_or(Type::Unknown);
                self.construct(node, function, &ty, &arguments);
                ty
            }
            kind::ARRAY_TYPE => {
                let ty = self.lower(Some(function));
                self.construct(node, function, &ty, &arguments);
                match ty {
                    Type::Array(element, ArraySize::Deferred(name)) if name.is_empty() => {
                        Type::Array(element, ArraySize::Immediate(arguments.len() as u32))
                    }
                    other => other,
                }
            }
            kind::IDENTIFIER | kind::QUALIFIED_NAME => {
                let Some(reference) = self.names.reference_at(&function.byte_range()) else {
                    return Type::Unknown;
                };
                let resolution = reference.resolution.clone();
                if let Ok(Definition::Local { kind, name_range }) = &resolution
                    && *kind != LocalKind::Type
                {
                    let diagnostic = self.not_callable(function, describe_local(*kind));
                    self.diagnostics.push(diagnostic.with_related(
                        self.file,
                        name_range.clone(),
                        "declared here",
                    ));
                    return Type::Unknown;
                }
                let Ok(Definition::Item { file, index }) = resolution else {
                    return Type::Unknown;
                };
                let item = ItemRef { file, index };
                let Some(declaration) = module_items(self.db, file).items.get(index) else {
                    return Type::Unknown;
                };
                match declaration.kind {
                    ItemKind::Function | ItemKind::Variant => {
                        let name = declaration.name.clone();
                        // A variant is not overloaded (12.6): it is the one
                        // candidate.
                        let candidates = if declaration.kind == ItemKind::Variant {
                            function_signature(self.db, self.workspace, item)
                                .into_iter()
                                .collect()
                        } else {
                            self.overload_candidates(
                                function,
                                &name,
                                node.start_byte(),
                                ItemKind::Function,
                            )
                        };
                        let (result, chosen) =
                            self.resolve_call(node, function, &name, candidates, &arguments);
                        if let Some(callee) = chosen {
                            self.calls.push(ResolvedCall {
                                caller: self.current_function,
                                callee,
                                range: function.byte_range(),
                            });
                        }
                        result
                    }
                    ItemKind::Struct | ItemKind::Enum | ItemKind::Typedef => {
                        let ty = item_type(self.db, self.workspace, item);
                        self.construct(node, function, &ty, &arguments);
                        ty
                    }
                    ItemKind::Constant | ItemKind::EnumValue => {
                        let what = declaration.kind.describe_with_article();
                        let diagnostic = self.not_callable(function, &what);
                        self.diagnostics.push(diagnostic.with_related_item(
                            file,
                            index,
                            "declared here",
                        ));
                        Type::Unknown
                    }
                    _ => Type::Unknown,
                }
            }
            _ => {
                self.expression(function, depth + 1);
                Type::Unknown
            }
        }
    }

    /// Section 14: annotations are resolved like function calls among the
    /// annotation's overloads; one that matches none is a warning and is
    /// ignored.
    fn annotations(&mut self) {
        let mut annotations = Vec::new();
        crate::syntax::preorder(self.tree, |node| {
            let kind = node.kind();
            if kind == "annotation" {
                annotations.push(node);
            }
            // Annotation blocks stand on declarations; expressions hold
            // none but in the declarations of let-expressions.
            !node.is_error()
                && kind != "annotation"
                && (!kind.ends_with("_expression") || kind == "let_expression")
                && !matches!(
                    kind,
                    "argument_list" | "identifier" | "qualified_name" | "string_literal"
                )
        });
        // One module uses a few annotations many times: their imported
        // overloads are looked up once per name as written.
        let mut candidates_of: HashMap<String, Vec<Signature>> = HashMap::new();
        for annotation in annotations {
            let (Some(name), Some(list)) = (
                annotation.child_by_field_name(field::NAME),
                annotation.child_by_field_name(field::ARGUMENTS),
            ) else {
                continue;
            };
            let arguments = self.arguments(list, 0);
            let Some(Ok(Definition::Item { file, index })) = self
                .names
                .reference_at(&name.byte_range())
                .map(|r| r.resolution.clone())
            else {
                continue;
            };
            let Some(declaration) = module_items(self.db, file).items.get(index) else {
                continue;
            };
            if declaration.kind != ItemKind::Annotation {
                continue;
            }
            let simple = declaration.name.clone();
            let written = self.text[name.byte_range()].to_string();
            let candidates = match candidates_of.get(&written) {
                Some(known) => known.clone(),
                None => {
                    let found = self.overload_candidates(
                        name,
                        &simple,
                        annotation.start_byte(),
                        ItemKind::Annotation,
                    );
                    // Annotations of this module are visible after their
                    // declaration only, so only imported ones are cached.
                    if file != self.file {
                        candidates_of.insert(written, found.clone());
                    }
                    found
                }
            };
            let before = self.diagnostics.len();
            self.resolve_call(annotation, name, &simple, candidates, &arguments);
            let found: Vec<Diagnostic> = self.diagnostics.drain(before..).collect();
            for diagnostic in found {
                let mut warning = Diagnostic::warning(
                    "annotation-mismatch",
                    diagnostic.range,
                    format!(
                        "{}; the annotation is ignored (MDL 1.4 section 14)",
                        diagnostic.message
                    ),
                );
                warning.related = diagnostic.related;
                self.diagnostics.push(warning);
            }
        }
    }

    /// A constructor call: resolved among the type's constructors like an
    /// overloaded function. Its type is the constructed type either way.
    fn construct(&mut self, call: Node, function: Node, ty: &Type, arguments: &[Argument]) {
        if let Type::Array(element, size) = ty {
            self.array_constructor(function, element, size, arguments);
        } else if let Some(candidates) = constructors(self.db, self.workspace, ty) {
            let name = self.text[function.byte_range()].to_string();
            self.resolve_call(call, function, &name, candidates, arguments);
        }
    }

    /// Section 12: only functions and types can be called.
    fn not_callable(&self, function: Node, what: &str) -> Diagnostic {
        Diagnostic::error(
            "not-callable",
            function.byte_range(),
            format!(
                "`{}` is {what}, not a function, and cannot be called (MDL 1.4 section 12)",
                &self.text[function.byte_range()]
            ),
        )
    }

    /// Sections 7.1 and 7.2: an array is constructed by default, copied
    /// from an array of its type, or (size-immediate only) from one value
    /// per element, all positional.
    fn array_constructor(
        &mut self,
        function: Node,
        element: &Type,
        size: &ArraySize,
        arguments: &[Argument],
    ) {
        if let Some(named) = arguments.iter().find(|argument| argument.name.is_some()) {
            let range = named
                .name
                .as_ref()
                .map_or(named.range.clone(), |(_, r)| r.clone());
            self.diagnostics.push(Diagnostic::error(
                "named-array-constructor-argument",
                range,
                "array constructors take positional arguments only (MDL 1.4 sections 7.1, 7.2)",
            ));
            return;
        }
        let array = Type::Array(Box::new(element.clone()), size.clone());
        if let [single] = arguments
            && single.ty.converts_to(&array)
            && matches!(single.ty, Type::Array(..) | Type::Unknown)
        {
            return;
        }
        let expected = match size {
            ArraySize::Immediate(n) => Some(*n as usize),
            // `T[](...)` takes its size from its arguments.
            ArraySize::Deferred(name) if name.is_empty() => None,
            ArraySize::Deferred(_) => Some(0),
            ArraySize::Unknown => None,
        };
        if let Some(expected) = expected
            && !arguments.is_empty()
            && arguments.len() != expected
        {
            let message = if matches!(size, ArraySize::Deferred(_)) {
                format!(
                    "a size-deferred array is constructed by default or copied from one array of its type, not from {} values (MDL 1.4 section 7.2)",
                    arguments.len()
                )
            } else {
                format!(
                    "`{}` has {expected} elements, so it is constructed from {expected} values or one array of its type, not from {} (MDL 1.4 section 7.1)",
                    self.text[function.byte_range()].trim(),
                    arguments.len()
                )
            };
            self.diagnostics.push(Diagnostic::error(
                "array-constructor-arity",
                function.byte_range(),
                message,
            ));
            return;
        }
        for argument in arguments {
            if !argument.ty.converts_to(element) {
                self.diagnostics.push(Diagnostic::error(
                    "array-element-type-mismatch",
                    argument.range.clone(),
                    format!(
                        "an element of a `{}` array must be a `{}`, and a `{}` does not convert to it implicitly (MDL 1.4 section 7.1)",
                        self.describe(element),
                        self.describe(element),
                        self.describe(&argument.ty)
                    ),
                ));
            }
        }
    }

    /// The version that added a standard declaration, where it is not the
    /// first.
    fn added_in(&self, item: ItemRef) -> Option<crate::syntax::MdlVersion> {
        let declaration = module_items(self.db, item.file).items.get(item.index)?;
        declaration.since.or_else(|| {
            if declaration.kind != ItemKind::Annotation {
                return None;
            }
            crate::modules::standard_module(self.db, self.workspace, item.file)?
                .annotation_added_in(&declaration.name)
        })
    }

    /// The function declarations a call considers (section 12.4): those of
    /// the scope the name is found in. Unqualified, that is this module's
    /// overloads declared so far together with the overloads imported
    /// unqualified (15.3); qualified, the overloads the named module
    /// exports. Repeated declarations of one signature count once.
    fn overload_candidates(
        &mut self,
        function: Node,
        name: &str,
        at: usize,
        kind: ItemKind,
    ) -> Vec<Signature> {
        let mut items: Vec<ItemRef> = Vec::new();
        let imports = module_imports(self.db, self.workspace, self.file);
        let add_exported = |target: SourceFile, items: &mut Vec<ItemRef>| {
            if let Some(declarations) = module_exports(self.db, self.workspace, target)
                .names
                .get(name)
            {
                for declaration in declarations.iter().filter(|d| d.kind == kind) {
                    items.push(ItemRef {
                        file: declaration.origin,
                        index: declaration.item,
                    });
                }
            }
        };
        if function.kind() == kind::QUALIFIED_NAME {
            let mut cursor = function.walk();
            let qualifier: Vec<&str> = function
                .children_by_field_name("module", &mut cursor)
                .map(|module| self.text[module.byte_range()].trim_matches('\''))
                .collect();
            let qualifier = qualifier.join("::");
            for import in imports
                .iter()
                .filter(|import| import.path.qualifier() == qualifier)
            {
                if let Ok(ModuleRef::File(target)) = import.target
                    && import_brings(self.db, self.workspace, import, name)
                {
                    add_exported(target, &mut items);
                }
            }
            if items.is_empty() {
                // `::f` or the module's own qualified name.
                self.own_overloads(name, at, kind, &mut items);
            }
        } else {
            self.own_overloads(name, at, kind, &mut items);
            for import in imports.iter().filter(|import| import.unqualified) {
                if let Ok(ModuleRef::File(target)) = import.target
                    && import_brings(self.db, self.workspace, import, name)
                {
                    add_exported(target, &mut items);
                }
            }
        }
        // Section 15.4: a module sees the declarations of its own version.
        let version = crate::syntax::file_version(self.db, self.file)
            .unwrap_or(crate::syntax::MdlVersion::V1_4);
        let newer_only = items.iter().find_map(|item| self.added_in(*item));
        let before = items.len();
        items.retain(|item| {
            module_items(self.db, item.file)
                .items
                .get(item.index)
                .is_some_and(|declaration| declaration.available_in(version))
                && self.added_in(*item).is_none_or(|since| version >= since)
        });
        if before > 0
            && items.is_empty()
            && let Some(since) = newer_only.filter(|since| version < *since)
        {
            let message = format!(
                "`{}` was added in MDL {since}, and this module declares MDL {version} (MDL 1.4 sections 15.4, 26)",
                &self.text[function.byte_range()]
            );
            self.diagnostics.push(if kind == ItemKind::Annotation {
                Diagnostic::warning("annotation-not-in-version", function.byte_range(), message)
            } else {
                Diagnostic::error("not-in-version", function.byte_range(), message)
            });
        }
        let mut signatures: Vec<Signature> = Vec::new();
        for item in items {
            let Some(signature) = function_signature(self.db, self.workspace, item) else {
                continue;
            };
            let duplicate = signatures.iter().any(|known| {
                known.item == signature.item
                    || (known.parameters.len() == signature.parameters.len()
                        && known
                            .parameters
                            .iter()
                            .zip(&signature.parameters)
                            .all(|(a, b)| a.ty == b.ty))
            });
            if !duplicate {
                signatures.push(signature);
            }
        }
        signatures
    }

    fn own_overloads(&self, name: &str, at: usize, kind: ItemKind, items: &mut Vec<ItemRef>) {
        for (index, item) in module_items(self.db, self.file).indexed_named(name) {
            if item.kind == kind && item.visible_at(self.unit, at) {
                items.push(ItemRef {
                    file: self.file,
                    index,
                });
            }
        }
    }

    /// Section 12.4: eliminate the candidates that do not match, then the
    /// less specific ones, pairwise, until no more can go.
    fn resolve_call(
        &mut self,
        call: Node,
        function: Node,
        name: &str,
        candidates: Vec<Signature>,
        arguments: &[Argument],
    ) -> (Type, Option<ItemRef>) {
        if candidates.is_empty() {
            return (Type::Unknown, None);
        }
        let mut matching: Vec<(&Signature, Vec<Option<usize>>)> = Vec::new();
        let mut rejected: Vec<(&Signature, Mismatch)> = Vec::new();
        let unset_allowed = self.variant_call.as_ref() == Some(&call.byte_range());
        for candidate in &candidates {
            match match_call(candidate, arguments, unset_allowed) {
                Ok(binding) => matching.push((candidate, binding)),
                Err(mismatch) => rejected.push((candidate, mismatch)),
            }
        }
        if matching.is_empty() {
            self.report_no_match(call, function, name, &rejected, arguments);
            return (Type::Unknown, None);
        }
        loop {
            let count = matching.len();
            let mut eliminated = None;
            'pairs: for t in 0..count {
                for u in 0..count {
                    if t != u
                        && less_specific(&matching[t], &matching[u], arguments)
                        && !less_specific(&matching[u], &matching[t], arguments)
                    {
                        eliminated = Some(t);
                        break 'pairs;
                    }
                }
            }
            match eliminated {
                Some(t) => {
                    matching.remove(t);
                }
                None => break,
            }
        }
        if matching.len() == 1 {
            let (signature, binding) = &matching[0];
            let result = bound_result(signature, binding, arguments);
            return (result, signature.item);
        }
        let all_known = arguments.iter().all(|argument| argument.ty.is_known())
            && matching
                .iter()
                .all(|(signature, _)| signature.parameters.iter().all(|p| p.ty.is_known()));
        if all_known {
            let mut diagnostic = Diagnostic::error(
                "ambiguous-call",
                function.byte_range(),
                format!(
                    "the call of `{name}` is ambiguous: {} overloads match equally well (MDL 1.4 section 12.4)",
                    matching.len()
                ),
            );
            for (signature, _) in &matching {
                diagnostic =
                    self.with_candidate(diagnostic, signature, name, "matches".to_string());
            }
            self.diagnostics.push(diagnostic);
        }
        // Undecided: the result type is unknown, whichever it would be.
        (Type::Unknown, None)
    }

    fn with_candidate(
        &self,
        mut diagnostic: Diagnostic,
        signature: &Signature,
        name: &str,
        why: String,
    ) -> Diagnostic {
        let description = format!("`{}` {why}", signature.describe(self.db, name));
        match signature.item {
            Some(item) => diagnostic.with_related_item(item.file, item.index, description),
            // Built-in constructors have no declaration to point at.
            None => {
                diagnostic.message.push_str(&format!("\n  {description}"));
                diagnostic
            }
        }
    }

    fn report_no_match(
        &mut self,
        call: Node,
        function: Node,
        name: &str,
        rejected: &[(&Signature, Mismatch)],
        arguments: &[Argument],
    ) {
        let reason = |signature: &Signature, mismatch: &Mismatch| -> (Range<usize>, String) {
            match mismatch {
                Mismatch::TooManyArguments => (
                    call.byte_range(),
                    format!(
                        "takes {} arguments, but {} are given",
                        signature.parameters.len(),
                        arguments.len()
                    ),
                ),
                Mismatch::UnknownParameter(argument) => {
                    let (argument_name, range) =
                        arguments[*argument].name.clone().unwrap_or_default();
                    let names = signature.parameters.iter().map(|p| p.name.as_str());
                    let hint = crate::diagnostic_hint::closest(&argument_name, names)
                        .map(|near| format!(" (did you mean `{near}`?)"))
                        .unwrap_or_default();
                    (
                        range,
                        format!("has no parameter named `{argument_name}`{hint}"),
                    )
                }
                Mismatch::SetTwice(parameter) => (
                    call.byte_range(),
                    format!(
                        "would get its parameter `{}` twice",
                        signature.parameters[*parameter].name
                    ),
                ),
                Mismatch::ArgumentType {
                    argument,
                    parameter,
                } => {
                    let parameter = &signature.parameters[*parameter];
                    (
                        arguments[*argument].range.clone(),
                        format!(
                            "expects `{}` for `{}`, and `{}` does not convert to it implicitly",
                            describe_type(self.db, &parameter.ty),
                            parameter.name,
                            describe_type(self.db, &arguments[*argument].ty)
                        ),
                    )
                }
                Mismatch::ArraySizes { argument, size } => (
                    arguments[*argument].range.clone(),
                    format!(
                        "needs all its arrays of size `{size}` to have one size, and this one differs"
                    ),
                ),
                Mismatch::Missing(parameter) => (
                    call.byte_range(),
                    format!(
                        "needs an argument for its parameter `{}`, which has no default",
                        signature.parameters[*parameter].name
                    ),
                ),
            }
        };
        if let [(signature, mismatch)] = rejected {
            let (range, why) = reason(signature, mismatch);
            let message = format!("`{name}` {why} (MDL 1.4 section 12.4)");
            let diagnostic = match mismatch {
                Mismatch::ArgumentType { .. } => {
                    Diagnostic::error("argument-type-mismatch", range, message)
                }
                Mismatch::UnknownParameter(_) => {
                    Diagnostic::error("unknown-parameter", range, message)
                }
                Mismatch::Missing(_) => Diagnostic::error("missing-argument", range, message),
                Mismatch::TooManyArguments => {
                    Diagnostic::error("too-many-arguments", range, message)
                }
                Mismatch::SetTwice(_) => Diagnostic::error("parameter-set-twice", range, message),
                Mismatch::ArraySizes { .. } => {
                    Diagnostic::error("array-size-mismatch", range, message)
                }
            };
            let diagnostic =
                self.with_candidate(diagnostic, signature, name, "is declared here".to_string());
            self.diagnostics.push(diagnostic);
            return;
        }
        let types: Vec<String> = arguments
            .iter()
            .map(|argument| match &argument.name {
                Some((argument_name, _)) => {
                    format!("{argument_name}: {}", describe_type(self.db, &argument.ty))
                }
                None => describe_type(self.db, &argument.ty),
            })
            .collect();
        let mut diagnostic = Diagnostic::error(
            "no-matching-overload",
            function.byte_range(),
            format!(
                "no overload of `{name}` takes ({}); {} candidates were considered (MDL 1.4 section 12.4)",
                types.join(", "),
                rejected.len()
            ),
        );
        for (signature, mismatch) in rejected {
            let (_, why) = reason(signature, mismatch);
            diagnostic = self.with_candidate(diagnostic, signature, name, why);
        }
        self.diagnostics.push(diagnostic);
    }

    fn member(&mut self, node: Node, depth: usize) -> Type {
        let object = node
            .child_by_field_name(field::OBJECT)
            .map_or(Type::Unknown, |object| self.expression(object, depth + 1));
        let Some(member) = node.child_by_field_name(field::MEMBER) else {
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

    fn subscript(&mut self, node: Node, depth: usize) -> Type {
        let object = node
            .child_by_field_name(field::OBJECT)
            .map_or(Type::Unknown, |object| self.expression(object, depth + 1));
        if let Some(index) = node.child_by_field_name(field::INDEX) {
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
    fn check_bounds(&mut self, object: &Type, index: Node) {
        let length = match object {
            Type::Array(_, ArraySize::Immediate(n)) => i64::from(*n),
            Type::Vector(_, n) => i64::from(*n),
            Type::Matrix(_, columns, _) => i64::from(*columns),
            _ => return,
        };
        let Ok(Some(value)) =
            super::const_eval::evaluate(self.db, self.workspace, self.context(), index)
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

    fn operator_text(&self, node: Node) -> &'db str {
        node.child_by_field_name(field::OPERATOR)
            .map_or("", |op| &self.text[op.byte_range()])
    }

    fn binary(&mut self, node: Node, depth: usize) -> Type {
        let left = node
            .child_by_field_name(field::LEFT)
            .map_or(Type::Unknown, |l| self.expression(l, depth + 1));
        let right = node
            .child_by_field_name(field::RIGHT)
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
    fn enum_comparison(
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
            .child_by_field_name(field::OPERATOR)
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
    fn no_matching_operator(&mut self, node: Node, token: &str, operands: &str) {
        let range = node
            .child_by_field_name(field::OPERATOR)
            .map_or(node.byte_range(), |op| op.byte_range());
        self.diagnostics.push(Diagnostic::error(
            "no-matching-operator",
            range,
            format!("`{token}` cannot be applied to {operands} (MDL 1.4 section 6)"),
        ));
    }

    fn unary(&mut self, node: Node, depth: usize) -> Type {
        let argument = node.child_by_field_name(field::ARGUMENT);
        let operand = argument.map_or(Type::Unknown, |argument| {
            self.expression(argument, depth + 1)
        });
        let token = self.operator_text(node);
        if node.kind() == kind::UPDATE_EXPRESSION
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

    fn assignment(&mut self, node: Node, depth: usize) -> Type {
        let left_node = node.child_by_field_name(field::LEFT);
        let left = left_node.map_or(Type::Unknown, |l| self.expression(l, depth + 1));
        let right_node = node.child_by_field_name(field::RIGHT);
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
    fn not_an_lvalue(&self, target: Node, operator: &str) -> Option<Diagnostic> {
        let mut base = target;
        loop {
            base = match base.kind() {
                kind::PARENTHESIZED_EXPRESSION => base.named_child(0)?,
                kind::MEMBER_EXPRESSION | kind::SUBSCRIPT_EXPRESSION => {
                    base.child_by_field_name(field::OBJECT)?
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
            base.kind(),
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
    fn conditional(&mut self, node: Node, depth: usize) -> Type {
        if let Some(condition) = node.child_by_field_name(field::CONDITION) {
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
            .child_by_field_name(field::CONSEQUENCE)
            .map_or(Type::Unknown, |c| self.expression(c, depth + 1));
        let alternative = node
            .child_by_field_name(field::ALTERNATIVE)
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

/// Positional arguments bind to parameters in order, named ones by name;
/// every parameter without a default needs an argument. The binding gives
/// each argument's parameter.
/// Matches a call's arguments to a candidate's parameters (section 12.4);
/// `unset_allowed` lets parameters without defaults go unset, as in the
/// call of a function variant (12.6).
fn match_call(
    signature: &Signature,
    arguments: &[Argument],
    unset_allowed: bool,
) -> Result<Vec<Option<usize>>, Mismatch> {
    let mut set = vec![false; signature.parameters.len()];
    let mut binding = Vec::with_capacity(arguments.len());
    let mut position = 0;
    for (index, argument) in arguments.iter().enumerate() {
        let parameter = match &argument.name {
            None => {
                if position >= signature.parameters.len() {
                    return Err(Mismatch::TooManyArguments);
                }
                position += 1;
                position - 1
            }
            Some((name, _)) => signature
                .parameters
                .iter()
                .position(|parameter| parameter.name == *name)
                .ok_or(Mismatch::UnknownParameter(index))?,
        };
        if set[parameter] {
            return Err(Mismatch::SetTwice(parameter));
        }
        set[parameter] = true;
        if !argument.ty.converts_to(&signature.parameters[parameter].ty) {
            return Err(Mismatch::ArgumentType {
                argument: index,
                parameter,
            });
        }
        binding.push(Some(parameter));
    }
    if let Some(missing) =
        (0..set.len()).find(|&p| !unset_allowed && !set[p] && !signature.parameters[p].has_default)
    {
        return Err(Mismatch::Missing(missing));
    }
    // Section 12.5: a size identifier binds to one size for the whole call.
    let mut sizes: HashMap<&str, u32> = HashMap::new();
    for (index, parameter) in binding.iter().enumerate() {
        let Some(parameter) = parameter else { continue };
        if let (
            Type::Array(_, ArraySize::Deferred(name)),
            Type::Array(_, ArraySize::Immediate(size)),
        ) = (&signature.parameters[*parameter].ty, &arguments[index].ty)
            && !name.is_empty()
            && *sizes.entry(name.as_str()).or_insert(*size) != *size
        {
            return Err(Mismatch::ArraySizes {
                argument: index,
                size: name.clone(),
            });
        }
    }
    Ok(binding)
}

/// Section 12.5: a result `T[n]` whose size identifier a size-deferred
/// parameter `T[<n>]` binds has the size of that parameter's argument, so
/// `float[4] v = scale_all(w, 2.0)` takes `float[4]` from `w`.
fn bound_result(signature: &Signature, binding: &[Option<usize>], arguments: &[Argument]) -> Type {
    let Type::Array(element, ArraySize::Deferred(name)) = &signature.result else {
        return signature.result.clone();
    };
    let bound = binding.iter().enumerate().find_map(|(index, parameter)| {
        let parameter = &signature.parameters[(*parameter)?];
        match (&parameter.ty, &arguments[index].ty) {
            (Type::Array(_, ArraySize::Deferred(size)), Type::Array(_, argument_size))
                if size == name && !name.is_empty() =>
            {
                Some(argument_size.clone())
            }
            _ => None,
        }
    });
    match bound {
        Some(size) => Type::Array(element.clone(), size),
        None => signature.result.clone(),
    }
}

/// Section 12.4: T is less specific than U if, for every argument of the
/// call, T's parameter type is U's or U's converts to it.
fn less_specific(
    t: &(&Signature, Vec<Option<usize>>),
    u: &(&Signature, Vec<Option<usize>>),
    arguments: &[Argument],
) -> bool {
    (0..arguments.len()).all(|index| match (t.1[index], u.1[index]) {
        (Some(pt), Some(pu)) => {
            let (tt, tu) = (&t.0.parameters[pt].ty, &u.0.parameters[pu].ty);
            // Section 7.3: a dependent size-deferred array (`T[n]` after a
            // `T[<n>]`) converts to a defining one (`T[<m>]`), not the
            // other way round.
            let defining_to_dependent = defines_size(u.0, pu) && depends_on_size(t.0, pt);
            tt == tu || (tu.converts_to(tt) && !defining_to_dependent)
        }
        _ => true,
    })
}

/// Whether parameter `index` declares its array size identifier (`T[<n>]`):
/// no earlier parameter has an array of that size.
fn defines_size(signature: &Signature, index: usize) -> bool {
    deferred_size(&signature.parameters[index].ty).is_some_and(|name| {
        signature.parameters[..index]
            .iter()
            .all(|earlier| deferred_size(&earlier.ty) != Some(name))
    })
}

/// Whether parameter `index` uses the size identifier of an earlier one.
fn depends_on_size(signature: &Signature, index: usize) -> bool {
    deferred_size(&signature.parameters[index].ty).is_some() && !defines_size(signature, index)
}

fn deferred_size(ty: &Type) -> Option<&str> {
    match ty {
        Type::Array(_, ArraySize::Deferred(name)) if !name.is_empty() => Some(name),
        _ => None,
    }
}

/// The type of `object.name`, or `None` when the object has no such
/// member. Unknown objects have every member.
pub fn member_type(db: &dyn Db, workspace: Workspace, object: &Type, name: &str) -> Option<Type> {
    let float3 = Type::Vector(Scalar::Float, 3);
    match object {
        Type::Unknown => Some(Type::Unknown),
        Type::Vector(s, n) => {
            let index = ["x", "y", "z", "w"].iter().position(|c| *c == name)?;
            (index < *n as usize).then_some(Type::Scalar(*s))
        }
        Type::Struct(item) => {
            let fields = struct_fields(db, workspace, *item);
            fields
                .iter()
                .find(|field| field.name == name)
                .map(|field| field.ty.clone())
        }
        // Section 13.1 and 13.3: the fields of the material structs.
        Type::Material => Some(match name {
            "thin_walled" => Type::BOOL,
            "surface" | "backface" => Type::MaterialSurface,
            "ior" => Type::Color,
            "volume" => Type::MaterialVolume,
            "geometry" => Type::MaterialGeometry,
            _ => return None,
        }),
        Type::MaterialSurface => Some(match name {
            "scattering" => Type::Bsdf,
            "emission" => Type::MaterialEmission,
            _ => return None,
        }),
        Type::MaterialEmission => Some(match name {
            "emission" => Type::Edf,
            "intensity" => Type::Color,
            "mode" => Type::IntensityMode,
            _ => return None,
        }),
        Type::MaterialVolume => Some(match name {
            "scattering" => Type::Vdf,
            "absorption_coefficient" | "scattering_coefficient" => Type::Color,
            _ => return None,
        }),
        Type::MaterialGeometry => Some(match name {
            "displacement" | "normal" => float3,
            "cutout_opacity" => Type::FLOAT,
            _ => return None,
        }),
        Type::Color
        | Type::Scalar(_)
        | Type::Matrix(..)
        | Type::String
        | Type::Array(..)
        | Type::Enum(_)
        | Type::Bsdf
        | Type::Edf
        | Type::Vdf => None,
        _ => Some(Type::Unknown),
    }
}

fn describe_local(kind: LocalKind) -> &'static str {
    match kind {
        LocalKind::Variable => "a variable",
        LocalKind::Constant => "a constant",
        LocalKind::Parameter => "a parameter",
        LocalKind::SizeIdentifier => "an array size identifier",
        LocalKind::Type => "a type",
        LocalKind::EnumValue => "an enum value",
    }
}
