//! Control flow in function bodies (section 12): a function's value comes
//! from a return statement ("A function return value must be initialized
//! with a return statement"), so the end of a body must not be reachable;
//! and statements after a return, break or continue never run.
//!
//! A loop whose condition is the constant `true` (or a `for` without one)
//! only ends through a break; everything else is taken to end.

use crate::syntax::{NodeExt, field, kind};
use std::collections::HashSet;

use tree_sitter::Node;

use crate::diagnostic::Diagnostic;
use crate::hir::const_eval::{ConstValue, item_value};
use crate::hir::constant::ConstantContext;
use crate::hir::{ItemKind, module_items};
use crate::types::Type;

/// Deeper statement nesting than this is taken to complete, unexamined,
/// rather than risking the stack.
const MAX_DEPTH: usize = 200;

pub fn check_node(context: &ConstantContext, node: Node, out: &mut Vec<Diagnostic>) {
    if node.node_kind() != kind::FUNCTION_DECLARATION || node.has_error() {
        return;
    }
    // A material's body is an expression; only compound bodies can end
    // without a return.
    let Some(body) = node
        .field(field::BODY)
        .filter(|body| body.node_kind() == kind::COMPOUND_STATEMENT)
    else {
        return;
    };
    let mut flow = Flow {
        context,
        out,
        depth: 0,
        loops: 0,
        switches: 0,
    };
    if flow.completes(body) == End::Reached {
        let name = node
            .field(field::NAME)
            .map_or("", |name| &context.text[name.byte_range()]);
        let end = body.end_byte().saturating_sub(1)..body.end_byte();
        flow.out.push(Diagnostic::error(
            "missing-return",
            end,
            format!(
                "the end of `{name}` can be reached without a return statement, which a function's value needs (MDL 1.4 section 12)"
            ),
        ));
    }
}

struct Flow<'a, 'c> {
    context: &'a ConstantContext<'c>,
    out: &'a mut Vec<Diagnostic>,
    depth: usize,
    /// The loops and switches around the statement looked at: a `break`
    /// or `continue` outside them is an error of its own, not a jump.
    loops: usize,
    switches: usize,
}

/// Whether what follows a statement can be reached.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum End {
    Reached,
    /// Only if a switch on an enum sees a value that the enum does not
    /// declare: the end counts as not reached for a missing return, but a
    /// statement after it is not called unreachable.
    ReachedOnlyOutsideEnum,
    Unreached,
}

impl Flow<'_, '_> {
    /// Whether running `statement` can go on to what follows it; reports
    /// unreachable statements inside it on the way.
    fn completes(&mut self, statement: Node) -> End {
        if self.depth > MAX_DEPTH {
            return End::Reached;
        }
        self.depth += 1;
        let end = self.completes_within(statement);
        self.depth -= 1;
        end
    }

    fn completes_within(&mut self, statement: Node) -> End {
        let child = |name| statement.field(name);
        match statement.node_kind() {
            kind::RETURN_STATEMENT => End::Unreached,
            kind::BREAK_STATEMENT if self.loops + self.switches > 0 => End::Unreached,
            kind::CONTINUE_STATEMENT if self.loops > 0 => End::Unreached,
            kind::COMPOUND_STATEMENT => self.sequence(statements(statement)),
            kind::IF_STATEMENT => {
                let consequence =
                    child(field::CONSEQUENCE).map_or(End::Reached, |s| self.completes(s));
                match child(field::ALTERNATIVE) {
                    Some(alternative) => self.completes(alternative).min(consequence),
                    None => End::Reached,
                }
            }
            kind::WHILE_STATEMENT | kind::FOR_STATEMENT => {
                // The body is looked at for its unreachable statements.
                if let Some(body) = child(field::BODY) {
                    self.loop_body(body);
                }
                let endless = match child(field::CONDITION) {
                    Some(condition) => self.is_constant_true(condition),
                    None => statement.node_kind() == kind::FOR_STATEMENT,
                };
                if !endless || child(field::BODY).is_some_and(breaks_out) {
                    End::Reached
                } else {
                    End::Unreached
                }
            }
            kind::DO_STATEMENT => {
                let body = child(field::BODY);
                let body_end = body.map_or(End::Reached, |body| self.loop_body(body));
                let endless = child(field::CONDITION).is_some_and(|c| self.is_constant_true(c));
                let breaks = body.is_some_and(breaks_out);
                let continues = body.is_some_and(continues_loop);
                if breaks || (!endless && (body_end == End::Reached || continues)) {
                    End::Reached
                } else if endless {
                    End::Unreached
                } else {
                    body_end
                }
            }
            kind::SWITCH_STATEMENT => child(field::BODY).map_or(End::Reached, |body| {
                self.switches += 1;
                let end = self.switch_completes(statement, body);
                self.switches -= 1;
                end
            }),
            _ => End::Reached,
        }
    }

    fn loop_body(&mut self, body: Node) -> End {
        self.loops += 1;
        let end = self.completes(body);
        self.loops -= 1;
        end
    }

    /// A list of statements: reports the first one that cannot be reached
    /// and tells whether its end can be.
    fn sequence<'t>(&mut self, statements: impl Iterator<Item = Node<'t>>) -> End {
        let mut end = End::Reached;
        let mut reported = false;
        for statement in statements {
            if end == End::Unreached && !reported {
                self.out.push(Diagnostic::warning(
                    "unreachable-code",
                    statement.byte_range(),
                    "this statement is never run: the one before it always returns, breaks or continues",
                ));
                reported = true;
            }
            end = end.max(self.completes(statement));
        }
        end
    }

    /// Section 11.2: a switch ends without a default case, through a break,
    /// or by falling off the end of its last case. A switch on an enum
    /// whose cases name every value of the enum needs no default (the
    /// standard modules' own style, as in `base.mdl`).
    fn switch_completes(&mut self, switch: Node, body: Node) -> End {
        let mut cursor = body.walk();
        let cases: Vec<Node> = body
            .named_children(&mut cursor)
            .filter(|n| matches!(n.node_kind(), kind::SWITCH_CASE | kind::DEFAULT_CASE))
            .collect();
        let mut last = End::Reached;
        for case in &cases {
            last = self.sequence(statements(*case));
        }
        if last == End::Reached || cases.iter().copied().any(breaks_out) {
            return End::Reached;
        }
        if cases
            .iter()
            .any(|case| case.node_kind() == kind::DEFAULT_CASE)
        {
            last
        } else if self.names_every_enum_value(switch, &cases) {
            End::ReachedOnlyOutsideEnum
        } else {
            End::Reached
        }
    }

    fn names_every_enum_value(&self, switch: Node, cases: &[Node]) -> bool {
        let context = self.context;
        let Some(condition) = switch.field(field::CONDITION) else {
            return false;
        };
        let types = context.types;
        let inner = condition.named_child(0).unwrap_or(condition);
        let Some(Type::Enum(enumeration)) = types
            .expression_types
            .iter()
            .find(|(range, _)| *range == inner.byte_range() || *range == condition.byte_range())
            .map(|(_, ty)| ty)
        else {
            return false;
        };
        let labels: HashSet<i64> = cases
            .iter()
            .filter_map(|case| case.field(field::VALUE))
            .filter_map(|value| context.int_value(value).ok().flatten())
            .collect();
        module_items(context.db, enumeration.file)
            .values_of(enumeration.index)
            .filter(|(_, item)| item.kind == ItemKind::EnumValue)
            .all(|(index, _)| {
                item_value(context.db, context.workspace, enumeration.file, index)
                    .and_then(|value| value.as_int())
                    .is_some_and(|value| labels.contains(&value))
            })
    }

    fn is_constant_true(&self, condition: Node) -> bool {
        matches!(
            self.context.value(condition),
            Ok(Some(ConstValue::Bool(true)))
        )
    }
}

/// The statements directly in a block or case, without comments and the
/// case label.
fn statements<'t>(node: Node<'t>) -> impl Iterator<Item = Node<'t>> {
    let value = node.field(field::VALUE).map(|v| v.id());
    let mut cursor = node.walk();
    let children: Vec<Node<'t>> = node
        .named_children(&mut cursor)
        .filter(|child| child.node_kind() != kind::COMMENT && Some(child.id()) != value)
        .collect();
    children.into_iter()
}

/// Whether a break inside `node` leaves the loop or switch that `node` is
/// the body of (breaks in nested loops and switches leave those).
fn breaks_out(node: Node) -> bool {
    finds_jump(node, "break_statement", &["switch_statement"])
}

/// Whether a continue inside `node` continues the loop `node` is the body
/// of; a switch does not catch a continue.
fn continues_loop(node: Node) -> bool {
    finds_jump(node, "continue_statement", &[])
}

fn finds_jump(node: Node, jump: &str, also_nested: &[&str]) -> bool {
    let mut stack = vec![node];
    while let Some(current) = stack.pop() {
        if current.node_kind() == jump {
            return true;
        }
        let mut cursor = current.walk();
        for child in current.named_children(&mut cursor) {
            let nested_target = matches!(
                child.node_kind(),
                kind::WHILE_STATEMENT | kind::DO_STATEMENT | kind::FOR_STATEMENT
            ) || also_nested.contains(&child.node_kind());
            if !nested_target {
                stack.push(child);
            }
        }
    }
    false
}
