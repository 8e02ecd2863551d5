//! Constant expressions (section 6.5): which expressions are constant, and
//! (through `const_eval`) their values.

use crate::syntax::{NodeExt, field, kind};
use std::ops::Range;

use tree_sitter::Node;

use super::const_eval::ConstValue;
use super::resolve::{Definition, FileNames, LocalKind};
use super::{ItemKind, module_items};
use crate::db::Db;
use crate::input::{SourceFile, Workspace};

const MAX_DEPTH: usize = 200;

/// What keeps an expression from being constant, and where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotConstant {
    pub range: Range<usize>,
    pub reason: &'static str,
}

/// One top-level declaration (unit) of a file, for the checks that read
/// its nodes: offsets are relative to the unit's start.
pub struct ConstantContext<'a> {
    pub db: &'a dyn Db,
    pub workspace: Workspace,
    pub file: SourceFile,
    /// The unit's text.
    pub text: &'a str,
    pub names: &'a FileNames,
    /// The unit's ordinal in its file.
    pub unit: usize,
    /// The unit's types.
    pub types: &'a super::infer::FileTypes,
}

impl ConstantContext<'_> {
    /// The index of the file's item whose name is at `range` of the unit.
    pub fn item_named_at(&self, range: &Range<usize>) -> Option<usize> {
        module_items(self.db, self.file)
            .of_unit(self.unit)
            .find(|(_, item)| item.name_in_unit == *range)
            .map(|(index, _)| index)
    }
}

impl ConstantContext<'_> {
    /// The first part of `node` that section 6.5 does not allow in a
    /// constant expression; `None` when it is constant (or when what it
    /// names is unknown, which is reported elsewhere).
    pub fn non_constant_part(&self, node: Node) -> Option<NotConstant> {
        self.non_constant_part_within(node, 0)
    }

    fn non_constant_part_within(&self, node: Node, depth: usize) -> Option<NotConstant> {
        // Deeper than any real expression: the rest is taken as constant
        // rather than risking the stack.
        if depth > MAX_DEPTH {
            return None;
        }
        let here = |reason| {
            Some(NotConstant {
                range: node.byte_range(),
                reason,
            })
        };
        match node.node_kind() {
            kind::BOOLEAN_LITERAL
            | kind::INTEGER_LITERAL
            | kind::FLOAT_LITERAL
            | kind::STRING_LITERAL
            | kind::CONCATENATED_STRING
            | kind::ENUM_LITERAL => None,
            kind::IDENTIFIER | kind::RESERVED_IDENTIFIER | kind::QUALIFIED_NAME => {
                match self
                    .names
                    .reference_at(&node.byte_range())
                    .map(|r| &r.resolution)
                {
                    Some(Ok(Definition::Local { kind, .. })) => match kind {
                        LocalKind::Constant | LocalKind::EnumValue => None,
                        LocalKind::SizeIdentifier => here("a size identifier is not a constant"),
                        _ => here("a variable or parameter is not a constant"),
                    },
                    Some(Ok(Definition::Item { file, index })) => {
                        match module_items(self.db, *file)
                            .items
                            .get(*index)
                            .map(|item| item.kind)
                        {
                            Some(ItemKind::Constant | ItemKind::EnumValue) | None => None,
                            Some(_) => here("only constants and enum values are constant names"),
                        }
                    }
                    _ => None,
                }
            }
            kind::PARENTHESIZED_EXPRESSION
            | kind::BINARY_EXPRESSION
            | kind::UNARY_EXPRESSION
            | kind::MEMBER_EXPRESSION
            | kind::SUBSCRIPT_EXPRESSION
            | kind::CONDITIONAL_EXPRESSION
            | kind::ARGUMENT_LIST
            | kind::NAMED_ARGUMENT => {
                let children = crate::syntax::children_with_fields(node);
                children
                    .into_iter()
                    .filter(|(field, child)| {
                        child.is_named() && !matches!(*field, Some("member" | "name"))
                    })
                    .find_map(|(_, child)| self.non_constant_part_within(child, depth + 1))
            }
            kind::CALL_EXPRESSION => {
                let function = node.field(field::FUNCTION)?;
                let constant_callee = match function.node_kind() {
                    kind::BUILTIN_TYPE | kind::ARRAY_TYPE => true,
                    kind::IDENTIFIER | kind::QUALIFIED_NAME => {
                        match self
                            .names
                            .reference_at(&function.byte_range())
                            .map(|r| &r.resolution)
                        {
                            Some(Ok(Definition::Item { file, index })) => {
                                match module_items(self.db, *file)
                                    .items
                                    .get(*index)
                                    .map(|item| item.kind)
                                {
                                    Some(ItemKind::Struct | ItemKind::Typedef | ItemKind::Enum) => {
                                        true
                                    }
                                    Some(ItemKind::Function) => self.is_standard_math(*file),
                                    _ => false,
                                }
                            }
                            Some(Ok(Definition::External)) | Some(Err(_)) | None => true,
                            Some(Ok(Definition::Local { .. })) => false,
                        }
                    }
                    _ => false,
                };
                if !constant_callee {
                    return Some(NotConstant {
                        range: function.byte_range(),
                        reason: "only constructors and standard math functions can be called in a constant expression",
                    });
                }
                node.field(field::ARGUMENTS)
                    .and_then(|arguments| self.non_constant_part_within(arguments, depth + 1))
            }
            kind::ASSIGNMENT_EXPRESSION | kind::UPDATE_EXPRESSION => {
                here("an assignment is not a constant expression")
            }
            kind::LET_EXPRESSION => here("a let-expression is not a constant expression"),
            kind::COMMA_EXPRESSION => here("the sequence operator is not a constant expression"),
            _ => None,
        }
    }

    fn is_standard_math(&self, file: SourceFile) -> bool {
        super::const_eval::is_standard_math(self.db, self.workspace, file)
    }

    /// The value of a constant integer (or bool or enum) expression, `Err`
    /// for a division by zero (at the divisor), `Ok(None)` where the value
    /// is not known here.
    pub fn int_value(&self, node: Node) -> Result<Option<i64>, Range<usize>> {
        self.value(node)
            .map(|value| value.as_ref().and_then(ConstValue::as_int))
    }

    /// The value of a constant expression, `Err` for a division by zero.
    pub fn value(&self, node: Node) -> Result<Option<ConstValue>, Range<usize>> {
        let context = super::SyntaxContext {
            file: self.file,
            text: self.text,
            names: self.names,
        };
        super::const_eval::evaluate(self.db, self.workspace, context, node)
    }
}
