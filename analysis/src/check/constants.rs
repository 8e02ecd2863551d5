//! Where MDL needs constant expressions (sections 6.5, 6.6, 7, 9, 11.2,
//! 14): constant and enum value initializers, array sizes, case labels and
//! annotation arguments; and the integer values that must make sense there
//! (no division by zero, no negative size, no repeated case label).

use crate::syntax::{NodeExt, field, kind};
use std::collections::BTreeMap;

use tree_sitter::Node;

use crate::diagnostic::Diagnostic;
use crate::hir::constant::ConstantContext;
use crate::hir::resolve::{Definition, LocalKind};

pub fn check_node(context: &ConstantContext, node: Node, out: &mut Vec<Diagnostic>) {
    match node.node_kind() {
        kind::CONSTANT_DECLARATION => {
            let mut cursor = node.walk();
            let declarators: Vec<Node> = node.fields(field::DECLARATOR, &mut cursor).collect();
            for declarator in declarators {
                for field in [field::VALUE, field::ARGUMENTS] {
                    if let Some(value) = declarator.field(field) {
                        if check_self_reference(context, declarator, value, out) {
                            continue;
                        }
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
        kind::ENUMERATOR => {
            if let Some(value) = node.field(field::VALUE)
                && require_constant(
                    context,
                    value,
                    "non-constant-initializer",
                    "an enum value",
                    out,
                )
                && let Some(kind) = non_integral(context, value)
            {
                out.push(Diagnostic::error(
                    "enum-value-not-int",
                    value.byte_range(),
                    format!(
                        "enum values are integers, and this value is {kind} (MDL 1.4 section 9)"
                    ),
                ));
            }
        }
        kind::ARRAY_TYPE => {
            let Some(size) = node
                .field(field::SIZE)
                .filter(|size| size.node_kind() != kind::DEFERRED_SIZE)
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
            ) && let Some(kind) = non_integral(context, size)
            {
                out.push(Diagnostic::error(
                    "array-size-not-int",
                    size.byte_range(),
                    format!(
                        "an array size is an integer, and this size is {kind} (MDL 1.4 section 7)"
                    ),
                ));
            } else if let Ok(Some(value)) = context.int_value(size)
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
        kind::SWITCH_BODY => check_case_labels(context, node, out),
        kind::ANNOTATION_DECLARATION => check_annotation_parameters(context, node, out),
        kind::ANNOTATION => {
            if let Some(arguments) = node.field(field::ARGUMENTS)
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

/// Section 14: "Annotation parameters can have default initializers with
/// constant expressions as values"; and since annotation arguments are
/// constant expressions, parameters of types that have no constants
/// (resources, distribution functions, materials) could never be set.
fn check_annotation_parameters(context: &ConstantContext, node: Node, out: &mut Vec<Diagnostic>) {
    let Some(list) = node.field(field::PARAMETERS) else {
        return;
    };
    let syntax = crate::hir::SyntaxContext {
        file: context.file,
        text: context.text,
        names: context.names,
    };
    let mut cursor = list.walk();
    let parameters: Vec<Node> = list
        .named_children(&mut cursor)
        .filter(|n| n.node_kind() == kind::PARAMETER)
        .collect();
    for parameter in parameters {
        if let Some(default) = parameter.field(field::DEFAULT) {
            require_constant(
                context,
                default,
                "non-constant-initializer",
                "an annotation parameter's default",
                out,
            );
        }
        let Some(ty_node) = parameter.field(field::TYPE) else {
            continue;
        };
        use crate::types::Type;
        let ty = crate::hir::signatures::lower_type(context.db, context.workspace, syntax, ty_node);
        let element = match &ty {
            Type::Array(element, _) => element.as_ref(),
            other => other,
        };
        let forbidden = matches!(
            element,
            Type::Texture(_)
                | Type::LightProfile
                | Type::BsdfMeasurement
                | Type::Bsdf
                | Type::Edf
                | Type::Vdf
                | Type::HairBsdf
                | Type::Material
                | Type::MaterialSurface
                | Type::MaterialEmission
                | Type::MaterialVolume
                | Type::MaterialGeometry
        );
        if forbidden {
            out.push(Diagnostic::error(
                "annotation-parameter-type",
                ty_node.byte_range(),
                format!(
                    "an annotation parameter cannot be of type `{}`: annotation arguments are constant expressions, and this type has none (MDL 1.4 sections 6.5, 14)",
                    crate::hir::signatures::describe_type(context.db, &ty)
                ),
            ));
        }
    }
}

/// Section 6.6: a module-level constant's value is computed before the
/// constant exists, so it cannot name the constant itself. True when it
/// does (reported here).
fn check_self_reference(
    context: &ConstantContext,
    declarator: Node,
    value: Node,
    out: &mut Vec<Diagnostic>,
) -> bool {
    let Some(name) = declarator.field(field::NAME) else {
        return false;
    };
    let mut found = None;
    crate::syntax::preorder_from(value, |node| {
        if found.is_none()
            && matches!(node.node_kind(), kind::IDENTIFIER | kind::QUALIFIED_NAME)
            && let Some(Ok(crate::hir::resolve::Definition::Item { file, index })) = context
                .names
                .reference_at(&node.byte_range())
                .map(|reference| &reference.resolution)
            && *file == context.file
            && context.item_named_at(&name.byte_range()) == Some(*index)
        {
            found = Some(node);
        }
        found.is_none()
    });
    let Some(use_) = found else {
        return false;
    };
    out.push(
        Diagnostic::error(
            "self-reference",
            use_.byte_range(),
            format!(
                "the value of `{}` cannot use `{}` itself (MDL 1.4 section 6.6)",
                &context.text[name.byte_range()],
                &context.text[use_.byte_range()]
            ),
        )
        .with_related(context.file, name.byte_range(), "declared here"),
    );
    true
}

/// What kind of value a constant expression has when it is not an integer
/// (nor a bool or an enum value, which convert to `int`): "a `float`".
fn non_integral(context: &ConstantContext, node: Node) -> Option<&'static str> {
    use crate::hir::const_eval::ConstValue;
    match context.value(node).ok()?? {
        ConstValue::Int(_) | ConstValue::Bool(_) => None,
        ConstValue::Float(_) => Some("a `float`"),
        ConstValue::Double(_) => Some("a `double`"),
        ConstValue::String(_) => Some("a `string`"),
        ConstValue::Vector(_) => Some("a vector"),
        ConstValue::Matrix(_) => Some("a matrix"),
        ConstValue::Color(_) => Some("a `color`"),
        ConstValue::Array { .. } => Some("an array"),
        ConstValue::Struct { .. } => Some("a struct"),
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
    size.node_kind() == kind::IDENTIFIER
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
        .filter(|n| n.node_kind() == kind::SWITCH_CASE)
        .collect();
    let mut all_labels_known = true;
    let has_default = {
        let mut cursor = body.walk();
        body.named_children(&mut cursor)
            .any(|n| n.node_kind() == kind::DEFAULT_CASE)
    };
    for case in cases {
        let Some(value) = case.field(field::VALUE) else {
            all_labels_known = false;
            continue;
        };
        if !matches!(context.int_value(value), Ok(Some(_))) {
            all_labels_known = false;
        }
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
    if !has_default && all_labels_known {
        check_enum_coverage(context, body, &seen, out);
    }
}

/// A switch on an enum without `default` that leaves values out: legal,
/// but usually an oversight (the MDL SDK warns too).
fn check_enum_coverage(
    context: &ConstantContext,
    body: Node,
    labels: &BTreeMap<i64, std::ops::Range<usize>>,
    out: &mut Vec<Diagnostic>,
) {
    let Some(condition) = body
        .parent()
        .and_then(|switch| switch.field(field::CONDITION))
    else {
        return;
    };
    let types = context.types;
    let inner = |node: Node| -> std::ops::Range<usize> {
        if node.node_kind() == kind::PARENTHESIZED_EXPRESSION {
            node.named_child(0)
                .map_or(node.byte_range(), |n| n.byte_range())
        } else {
            node.byte_range()
        }
    };
    let Some(crate::types::Type::Enum(item)) = types
        .type_of(&condition.byte_range())
        .or_else(|| types.type_of(&inner(condition)))
    else {
        return;
    };
    let missing: Vec<String> = crate::hir::module_items(context.db, item.file)
        .values_of(item.index)
        .filter(|(index, _)| {
            crate::hir::const_eval::item_value(context.db, context.workspace, item.file, *index)
                .and_then(|value| value.as_int())
                .is_some_and(|value| !labels.contains_key(&value))
        })
        .map(|(_, value)| format!("`{}`", value.name))
        .collect();
    if missing.is_empty() {
        return;
    }
    let keyword = body
        .parent()
        .and_then(|switch| switch.child(0))
        .map_or(condition.byte_range(), |k| k.byte_range());
    out.push(Diagnostic::warning(
        "unhandled-enum-value",
        keyword,
        format!(
            "this switch has no case for {} and no `default` (MDL 1.4 section 11.2)",
            missing.join(", ")
        ),
    ));
}
