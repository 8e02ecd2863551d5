//! Constant expressions (section 6.5): which expressions are constant, and
//! the values of the integer ones, as array sizes, case labels and enum
//! values need them.

use std::collections::HashSet;
use std::ops::Range;

use tree_sitter::Node;

use super::resolve::{Definition, FileNames, LocalKind};
use super::{ItemKind, module_items};
use crate::db::Db;
use crate::input::{SourceFile, Workspace};
use crate::modules::{STANDARD_ROOT_NAME, file_location};
use crate::syntax::parse_file;

/// What keeps an expression from being constant, and where.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NotConstant {
    pub range: Range<usize>,
    pub reason: &'static str,
}

pub struct ConstantContext<'a> {
    pub db: &'a dyn Db,
    pub workspace: Workspace,
    pub file: SourceFile,
    pub text: &'a str,
    pub names: &'a FileNames,
}

impl ConstantContext<'_> {
    /// The first part of `node` that section 6.5 does not allow in a
    /// constant expression; `None` when it is constant (or when what it
    /// names is unknown, which is reported elsewhere).
    pub fn non_constant_part(&self, node: Node) -> Option<NotConstant> {
        let here = |reason| {
            Some(NotConstant {
                range: node.byte_range(),
                reason,
            })
        };
        match node.kind() {
            "boolean_literal"
            | "integer_literal"
            | "float_literal"
            | "string_literal"
            | "concatenated_string"
            | "enum_literal" => None,
            "identifier" | "reserved_identifier" | "qualified_name" => {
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
            "parenthesized_expression"
            | "binary_expression"
            | "unary_expression"
            | "member_expression"
            | "subscript_expression"
            | "conditional_expression"
            | "argument_list"
            | "named_argument" => {
                let children = crate::syntax::children_with_fields(node);
                children
                    .into_iter()
                    .filter(|(field, child)| {
                        child.is_named() && !matches!(*field, Some("member" | "name"))
                    })
                    .find_map(|(_, child)| self.non_constant_part(child))
            }
            "call_expression" => {
                let function = node.child_by_field_name("function")?;
                let constant_callee = match function.kind() {
                    "builtin_type" | "array_type" => true,
                    "identifier" | "qualified_name" => {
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
                node.child_by_field_name("arguments")
                    .and_then(|arguments| self.non_constant_part(arguments))
            }
            "assignment_expression" | "update_expression" => {
                here("an assignment is not a constant expression")
            }
            "let_expression" => here("a let-expression is not a constant expression"),
            "comma_expression" => here("the sequence operator is not a constant expression"),
            _ => None,
        }
    }

    fn is_standard_math(&self, file: SourceFile) -> bool {
        file_location(self.db, self.workspace, file).is_some_and(|location| {
            self.workspace.roots(self.db)[location.root].name == STANDARD_ROOT_NAME
                && location.canonical == "/math.mdl"
        })
    }

    /// The value of a constant integer expression, `Err` for a division by
    /// zero (at the divisor), `Ok(None)` where the value is not known here.
    pub fn int_value(&self, node: Node) -> Result<Option<i64>, Range<usize>> {
        self.int_value_guarded(node, &mut HashSet::new())
    }

    fn int_value_guarded(
        &self,
        node: Node,
        visiting: &mut HashSet<(SourceFile, usize)>,
    ) -> Result<Option<i64>, Range<usize>> {
        let text = &self.text[node.byte_range()];
        Ok(match node.kind() {
            "integer_literal" => parse_integer(text),
            "boolean_literal" => Some(i64::from(text == "true")),
            "parenthesized_expression" => {
                return node
                    .named_child(0)
                    .map_or(Ok(None), |n| self.int_value_guarded(n, visiting));
            }
            "unary_expression" => {
                let Some(argument) = node.child_by_field_name("argument") else {
                    return Ok(None);
                };
                let operator = node
                    .child_by_field_name("operator")
                    .map_or("", |o| &self.text[o.byte_range()]);
                self.int_value_guarded(argument, visiting)?
                    .and_then(|value| match operator {
                        "-" => Some(value.wrapping_neg()),
                        "+" => Some(value),
                        "~" => Some(!value),
                        _ => None,
                    })
            }
            "binary_expression" => {
                let (Some(left), Some(right)) = (
                    node.child_by_field_name("left"),
                    node.child_by_field_name("right"),
                ) else {
                    return Ok(None);
                };
                let operator = node
                    .child_by_field_name("operator")
                    .map_or("", |o| &self.text[o.byte_range()]);
                let (a, b) = (
                    self.int_value_guarded(left, visiting)?,
                    self.int_value_guarded(right, visiting)?,
                );
                if matches!(operator, "/" | "%") && b == Some(0) {
                    return Err(right.byte_range());
                }
                let (Some(a), Some(b)) = (a, b) else {
                    return Ok(None);
                };
                let wrap = |value: i64| value as i32 as i64;
                match operator {
                    "+" => Some(wrap(a.wrapping_add(b))),
                    "-" => Some(wrap(a.wrapping_sub(b))),
                    "*" => Some(wrap(a.wrapping_mul(b))),
                    "/" => Some(wrap(a.wrapping_div(b))),
                    "%" => Some(wrap(a.wrapping_rem(b))),
                    "<<" => Some(wrap(a.wrapping_shl(b as u32 & 31))),
                    ">>" => Some(wrap(a >> (b as u32 & 31))),
                    ">>>" => Some(wrap(((a as u32) >> (b as u32 & 31)) as i64)),
                    "&" => Some(a & b),
                    "|" => Some(a | b),
                    "^" => Some(a ^ b),
                    _ => None,
                }
            }
            "identifier" | "qualified_name" => match self
                .names
                .reference_at(&node.byte_range())
                .map(|r| &r.resolution)
            {
                Some(Ok(Definition::Item { file, index })) => {
                    return self.item_value(*file, *index, visiting);
                }
                _ => None,
            },
            _ => None,
        })
    }

    /// The integer value of a module-level constant or enum value.
    fn item_value(
        &self,
        file: SourceFile,
        index: usize,
        visiting: &mut HashSet<(SourceFile, usize)>,
    ) -> Result<Option<i64>, Range<usize>> {
        if file != self.file || !visiting.insert((file, index)) {
            return Ok(None);
        }
        let items = &module_items(self.db, file).items;
        let item = &items[index];
        let root = parse_file(self.db, file).tree.root_node();
        let Some(name) = root.descendant_for_byte_range(item.name_range.start, item.name_range.end)
        else {
            return Ok(None);
        };
        let declarator = name.parent();
        let value = declarator.and_then(|d| d.child_by_field_name("value"));
        let result = match (item.kind, value) {
            (ItemKind::Constant | ItemKind::EnumValue, Some(value)) => {
                self.int_value_guarded(value, visiting).unwrap_or(None)
            }
            // Section 9: the first value is zero, the others one more than
            // their predecessor.
            (ItemKind::EnumValue, None) => match (index > 0).then(|| &items[index - 1]) {
                Some(previous)
                    if previous.kind == ItemKind::EnumValue && previous.parent == item.parent =>
                {
                    self.item_value(file, index - 1, visiting)?.map(|v| v + 1)
                }
                _ => Some(0),
            },
            _ => None,
        };
        visiting.remove(&(file, index));
        Ok(result)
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
