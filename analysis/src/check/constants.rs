//! Where MDL needs constant expressions (sections 6.5, 6.6, 7, 9, 11.2,
//! 14): constant and enum value initializers, array sizes, case labels and
//! annotation arguments; and the integer values that must make sense there
//! (no division by zero, no negative size, no repeated case label).

use std::collections::BTreeMap;

use tree_sitter::Node;

use crate::diagnostic::Diagnostic;
use crate::hir::constant::ConstantContext;
use crate::hir::resolve::{Definition, LocalKind};

pub fn check_node(context: &ConstantContext, node: Node, out: &mut Vec<Diagnostic>) {
    match node.kind() {
        "constant_declaration" => {
            let mut cursor = node.walk();
            let declarators: Vec<Node> = node
                .children_by_field_name("declarator", &mut cursor)
                .collect();
            for declarator in declarators {
                for field in ["value", "arguments"] {
                    if let Some(value) = declarator.child_by_field_name(field) {
                        require_constant(
                            context,
                            value,
                            "non-constant-initializer",
                            "a constant's value",
                            out,
                        );
                    }
                }
            }
        }
        "enumerator" => {
            if let Some(value) = node.child_by_field_name("value") {
                require_constant(
                    context,
                    value,
                    "non-constant-initializer",
                    "an enum value",
                    out,
                );
            }
        }
        "array_type" => {
            let Some(size) = node
                .child_by_field_name("size")
                .filter(|size| size.kind() != "deferred_size")
            else {
                return;
            };
            if is_size_identifier(context, size) {
                return;
            }
            if require_constant(
                context,
                size,
                "non-constant-array-size",
                "an array size",
                out,
            ) && let Ok(Some(value)) = context.int_value(size)
                && value < 0
            {
                out.push(Diagnostic::error(
                    "negative-array-size",
                    size.byte_range(),
                    format!(
                        "an array size cannot be negative; this one is {value} (MDL 1.4 section 7)"
                    ),
                ));
            }
        }
        "switch_body" => check_case_labels(context, node, out),
        "annotation" => {
            if let Some(arguments) = node.child_by_field_name("arguments")
                && let Some(problem) = context.non_constant_part(arguments)
            {
                out.push(Diagnostic::warning(
                    "non-constant-annotation-argument",
                    problem.range,
                    format!(
                        "annotation arguments are constant expressions, and {}; the annotation is ignored (MDL 1.4 section 14.1)",
                        problem.reason
                    ),
                ));
            }
        }
        _ => {}
    }
}

/// Reports what keeps `node` from being constant, or a division by zero in
/// it; true when it is a valid constant expression.
fn require_constant(
    context: &ConstantContext,
    node: Node,
    code: &'static str,
    what: &str,
    out: &mut Vec<Diagnostic>,
) -> bool {
    if let Some(problem) = context.non_constant_part(node) {
        let message = format!(
            "{what} must be a constant expression, and {} (MDL 1.4 section 6.5)",
            problem.reason
        );
        out.push(match code {
            "non-constant-array-size" => {
                Diagnostic::error("non-constant-array-size", problem.range, message)
            }
            "non-constant-case-label" => {
                Diagnostic::error("non-constant-case-label", problem.range, message)
            }
            _ => Diagnostic::error("non-constant-initializer", problem.range, message),
        });
        return false;
    }
    if let Err(divisor) = context.int_value(node) {
        out.push(Diagnostic::error(
            "division-by-zero",
            divisor,
            "this constant expression divides by zero (MDL 1.4 section 6.5)",
        ));
        return false;
    }
    true
}

fn is_size_identifier(context: &ConstantContext, size: Node) -> bool {
    size.kind() == "identifier"
        && matches!(
            context
                .names
                .reference_at(&size.byte_range())
                .map(|r| &r.resolution),
            Some(Ok(Definition::Local {
                kind: LocalKind::SizeIdentifier,
                ..
            }))
        )
}

/// Section 11.2: case labels are constant, and one value labels one case.
fn check_case_labels(context: &ConstantContext, body: Node, out: &mut Vec<Diagnostic>) {
    let mut seen: BTreeMap<i64, std::ops::Range<usize>> = BTreeMap::new();
    let mut cursor = body.walk();
    let cases: Vec<Node> = body
        .named_children(&mut cursor)
        .filter(|n| n.kind() == "switch_case")
        .collect();
    for case in cases {
        let Some(value) = case.child_by_field_name("value") else {
            continue;
        };
        if !require_constant(
            context,
            value,
            "non-constant-case-label",
            "a case label",
            out,
        ) {
            continue;
        }
        if let Ok(Some(label)) = context.int_value(value) {
            if let Some(first) = seen.get(&label) {
                out.push(
                    Diagnostic::error(
                        "duplicate-case-label",
                        value.byte_range(),
                        format!("the value {label} labels an earlier case already (MDL 1.4 section 11.2)"),
                    )
                    .with_related(context.file, first.clone(), "first labelled here"),
                );
            } else {
                seen.insert(label, value.byte_range());
            }
        }
    }
}
