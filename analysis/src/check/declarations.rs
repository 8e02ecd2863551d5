//! Rules on declarations' types and defaults: no `uniform` or `varying`
//! on constants (6.6), no size-deferred arrays as struct fields and
//! initialized fields after the others (8), function variants that are
//! calls with a fixed-size result (12.6), and exported functions whose
//! signatures name only what importers can reach (15.2).

use crate::syntax::{Field, NodeExt};
use crate::syntax::{field, kind};
use tree_sitter::Node;

use crate::diagnostic::Diagnostic;
use crate::hir::constant::ConstantContext;
use crate::hir::module_items;
use crate::hir::resolve::Definition;

/// `ancestors`: the node's, root first.
pub fn check_node(
    context: &ConstantContext,
    node: Node,
    ancestors: &[Node],
    out: &mut Vec<Diagnostic>,
) {
    match node.node_kind() {
        kind::CONSTANT_DECLARATION => {
            if let Some(qualifier) = node
                .field(field::TYPE)
                .filter(|ty| ty.node_kind() == kind::FREQUENCY_QUALIFIED_TYPE)
                .and_then(|ty| ty.field(field::QUALIFIER))
            {
                out.push(Diagnostic::error(
                    "frequency-on-constant",
                    qualifier.byte_range(),
                    format!(
                        "a constant cannot be `{}`: the uniform and varying modifiers are not allowed on a constant's type (MDL 1.4 section 6.6)",
                        &context.text[qualifier.byte_range()]
                    ),
                ));
            }
        }
        kind::FIELD_DECLARATION => {
            if let Some(size) = deferred_size_of(node, field::TYPE) {
                out.push(Diagnostic::error(
                    "deferred-array-field",
                    size.byte_range(),
                    "a struct field cannot have a size-deferred array type; give the array a constant size (MDL 1.4 section 8)",
                ));
            }
        }
        kind::ARRAY_TYPE => {
            if node.field(field::SIZE).is_none() {
                check_unsized_array(node, ancestors, out);
            }
            check_nested_array(context, node, out);
        }
        kind::SWITCH_BODY => check_default_labels(context, node, out),
        kind::STRUCT_DECLARATION => {
            check_field_default_order(context, node, out);
            check_duplicate_fields(context, node, out);
            check_self_containment(context, node, out);
        }
        kind::FUNCTION_VARIANT => {
            check_variant(node, out);
            check_variant_default_order(context, node, out);
        }
        kind::FUNCTION_DECLARATION => {
            if let Some(size) = deferred_size_of(node, field::RETURN_TYPE) {
                out.push(Diagnostic::error(
                    "deferred-size-in-return",
                    size.byte_range(),
                    "a return type cannot declare a size identifier: `T[<n>]` belongs in the parameters, and the return type may then use `T[n]` (MDL 1.4 sections 7, 12.5)",
                ));
            }
            if node
                .child(0)
                .is_some_and(|c| c.node_kind() == kind::EXPORT_KEYWORD)
            {
                check_exported_signature(context, node, out);
            }
            check_material_frequency(context, node, out);
        }
        _ => {}
    }
}

/// Section 13: a material definition has no frequency qualifier (12.2
/// gives one to functions only); NVIDIA's compiler rejects
/// `material m() uniform = ...`.
fn check_material_frequency(context: &ConstantContext, node: Node, out: &mut Vec<Diagnostic>) {
    let Some(frequency) = node.field(field::FREQUENCY) else {
        return;
    };
    let is_material = node.field(field::RETURN_TYPE).is_some_and(|ty| {
        ty.node_kind() == kind::BUILTIN_TYPE && &context.text[ty.byte_range()] == "material"
    });
    if is_material {
        out.push(Diagnostic::error(
            "material-frequency",
            frequency.byte_range(),
            format!(
                "a material cannot be declared `{}`: only functions take a frequency qualifier after their parameters (MDL 1.4 sections 12.2 and 13)",
                &context.text[frequency.byte_range()]
            ),
        ));
    }
}

/// Section 15.2: "Parameter types and identifiers in default initializers
/// of parameters of exported functions must be exported as well", and so
/// must the return type; by this module or another one, so only this
/// module's own unexported declarations are errors.
fn check_exported_signature(context: &ConstantContext, function: Node, out: &mut Vec<Diagnostic>) {
    let mut parts = Vec::new();
    if let Some(return_type) = function.field(field::RETURN_TYPE) {
        parts.push((return_type, "its return type"));
    }
    if let Some(parameters) = function.field(field::PARAMETERS) {
        let mut cursor = parameters.walk();
        for parameter in parameters
            .named_children(&mut cursor)
            .filter(|p| p.node_kind() == kind::PARAMETER)
        {
            if let Some(ty) = parameter.field(field::TYPE) {
                parts.push((ty, "a parameter type"));
            }
            for field in [field::DEFAULT, field::ARGUMENTS] {
                if let Some(default) = parameter.field(field) {
                    parts.push((default, "a parameter default"));
                }
            }
        }
    }
    let items = &module_items(context.db, context.file).items;
    let function_name = function
        .field(field::NAME)
        .map_or("", |name| &context.text[name.byte_range()]);
    for (part, role) in parts {
        let mut stack = vec![part];
        while let Some(node) = stack.pop() {
            let Some(reference) = context.names.reference_at(&node.byte_range()) else {
                let mut cursor = node.walk();
                stack.extend(node.named_children(&mut cursor));
                continue;
            };
            if let Ok(Definition::Item { file, index }) = reference.resolution
                && file == context.file
                && let Some(item) = items.get(index)
                && !item.exported
            {
                out.push(Diagnostic::error(
                    "unexported-in-exported-signature",
                    node.byte_range(),
                    format!(
                        "`{function_name}` is exported, but `{}`, named in {role}, is not; modules importing `{function_name}` could not reach it (MDL 1.4 section 15.2)",
                        item.name
                    ),
                ).with_related_item(context.file, index, "declared here without `export`"));
            }
        }
    }
}

/// Section 8: "All uninitialized fields, if any, must precede the first
/// initialized field."
fn check_field_default_order(context: &ConstantContext, node: Node, out: &mut Vec<Diagnostic>) {
    let Some(body) = node.field(field::BODY) else {
        return;
    };
    let mut cursor = body.walk();
    let mut first_initialized: Option<Node> = None;
    for field in body
        .named_children(&mut cursor)
        .filter(|n| n.node_kind() == kind::FIELD_DECLARATION)
    {
        let name = field.field(field::NAME).unwrap_or(field);
        match (field.field(field::VALUE), first_initialized) {
            (Some(_), None) => first_initialized = Some(name),
            (None, Some(initialized)) => out.push(
                Diagnostic::error(
                    "field-default-order",
                    name.byte_range(),
                    format!(
                        "`{}` has no default but follows a field with one; fields without defaults come first (MDL 1.4 section 8)",
                        &context.text[name.byte_range()]
                    ),
                )
                .with_related(
                    context.file,
                    initialized.byte_range(),
                    "the first field with a default",
                ),
            ),
            _ => {}
        }
    }
}

/// Section 8: fields have built-in or other struct types; a struct that
/// contains itself would be infinitely large.
fn check_self_containment(context: &ConstantContext, node: Node, out: &mut Vec<Diagnostic>) {
    let (Some(name), Some(body)) = (node.field(field::NAME), node.field(field::BODY)) else {
        return;
    };
    let Some(own_index) = context.item_named_at(&name.byte_range()) else {
        return;
    };
    let mut cursor = body.walk();
    for field_type in body
        .named_children(&mut cursor)
        .filter(|n| n.node_kind() == kind::FIELD_DECLARATION)
        .filter_map(|field| field.field(field::TYPE))
    {
        let mut stack = vec![field_type];
        while let Some(part) = stack.pop() {
            let refers_to_self =
                context
                    .names
                    .reference_at(&part.byte_range())
                    .is_some_and(|reference| {
                        reference.resolution
                            == Ok(Definition::Item {
                                file: context.file,
                                index: own_index,
                            })
                    });
            if refers_to_self {
                out.push(Diagnostic::error(
                    "recursive-struct",
                    part.byte_range(),
                    format!(
                        "struct `{}` cannot have a field of its own type: it would be infinitely large (MDL 1.4 section 8)",
                        &context.text[name.byte_range()]
                    ),
                ));
                continue;
            }
            let mut inner = part.walk();
            stack.extend(part.named_children(&mut inner));
        }
    }
}

/// Section 8: a struct's fields have distinct names.
fn check_duplicate_fields(context: &ConstantContext, node: Node, out: &mut Vec<Diagnostic>) {
    let Some(body) = node.field(field::BODY) else {
        return;
    };
    let mut seen: std::collections::HashMap<&str, Node> = std::collections::HashMap::new();
    let struct_name = node.field(field::NAME);
    let mut cursor = body.walk();
    for name in body
        .named_children(&mut cursor)
        .filter(|n| n.node_kind() == kind::FIELD_DECLARATION)
        .filter_map(|field| field.field(field::NAME))
    {
        let text = &context.text[name.byte_range()];
        // Section 8: a field "cannot have the same name as the structure
        // type", whose constructor the name is.
        if let Some(struct_name) = struct_name
            && &context.text[struct_name.byte_range()] == text
        {
            out.push(
                Diagnostic::error(
                    "field-named-like-struct",
                    name.byte_range(),
                    format!("a field of `{text}` cannot be named `{text}` too (MDL 1.4 section 8)"),
                )
                .with_related(context.file, struct_name.byte_range(), "the struct"),
            );
        }
        match seen.get(text) {
            Some(first) => out.push(
                Diagnostic::error(
                    "duplicate-field",
                    name.byte_range(),
                    format!("the struct already has a field named `{text}` (MDL 1.4 section 8)"),
                )
                .with_related(
                    context.file,
                    first.byte_range(),
                    "first declared here",
                ),
            ),
            None => {
                seen.insert(text, name);
            }
        }
    }
}

/// Section 12.6: "The only eligible expressions for the right-hand side
/// are function calls or let-expressions" (whose result is such a call),
/// and "Function variants cannot have size-deferred array types as return
/// types."
fn check_variant(node: Node, out: &mut Vec<Diagnostic>) {
    if let Some(size) = deferred_size_of(node, field::RETURN_TYPE) {
        out.push(Diagnostic::error(
            "variant-deferred-return",
            size.byte_range(),
            "a function variant cannot return a size-deferred array (MDL 1.4 section 12.6)",
        ));
    }
    let Some(body) = node.field(field::BODY) else {
        return;
    };
    let result = if body.node_kind() == kind::LET_EXPRESSION {
        body.field(field::BODY)
    } else {
        Some(body)
    };
    if let Some(result) =
        result.filter(|r| r.node_kind() != kind::CALL_EXPRESSION && !r.has_error())
    {
        out.push(Diagnostic::error(
            "variant-not-call",
            result.byte_range(),
            "a function variant is defined by a call of the function it varies (or a let-expression ending in one), not by another expression (MDL 1.4 section 12.6)",
        ));
    }
}

/// Section 12.6: "parameters with default initializer must follow
/// parameters without initializer in the resulting signature of a function
/// variant": an argument of the variant's call gives its parameter a
/// default, so a later parameter left without one is an error.
fn check_variant_default_order(context: &ConstantContext, node: Node, out: &mut Vec<Diagnostic>) {
    let Some(name) = node.field(field::NAME) else {
        return;
    };
    let Some(index) = context.item_named_at(&name.byte_range()) else {
        return;
    };
    let variant = crate::types::ItemRef {
        file: context.file,
        index,
    };
    let Some(call) = crate::hir::signatures::variant_call(node) else {
        return;
    };
    let Some(underlying) =
        crate::hir::signatures::variant_callee(context.db, context.workspace, variant)
    else {
        return;
    };
    let Some(original) =
        crate::hir::signatures::function_signature(context.db, context.workspace, underlying)
    else {
        return;
    };
    let set = crate::hir::signatures::variant_set_parameters(call, context.text, &original);
    let has_default = |i: usize| original.parameters[i].has_default || set.contains(&i);
    let Some(required) = (0..original.parameters.len())
        .rev()
        .find(|&i| !has_default(i))
    else {
        return;
    };
    // The first parameter before `required` that only this call defaults.
    let Some(defaulted) =
        (0..required).find(|&i| set.contains(&i) && !original.parameters[i].has_default)
    else {
        return;
    };
    let mut cursor = call
        .field(field::ARGUMENTS)
        .map(|arguments| arguments.walk());
    let argument = call.field(field::ARGUMENTS).and_then(|arguments| {
        let cursor = cursor.as_mut()?;
        let mut positional = 0;
        arguments.named_children(cursor).find(|argument| {
            let index = if argument.node_kind() == kind::NAMED_ARGUMENT {
                let name = argument
                    .field(field::NAME)
                    .map_or("", |name| &context.text[name.byte_range()]);
                original.parameters.iter().position(|p| p.name == name)
            } else {
                positional += 1;
                Some(positional - 1)
            };
            index == Some(defaulted)
        })
    });
    let range = argument.map_or(call.byte_range(), |argument| argument.byte_range());
    out.push(Diagnostic::error(
        "variant-default-order",
        range,
        format!(
            "this argument gives `{}` a default, but `{}` after it has none: in a variant's signature the parameters with defaults must follow those without (MDL 1.4 section 12.6)",
            original.parameters[defaulted].name, original.parameters[required].name
        ),
    ));
}

/// Section 7: "Multi-dimensional arrays are not available in MDL", also
/// not through a typedef of an array type.
fn check_nested_array(context: &ConstantContext, array_type: Node, out: &mut Vec<Diagnostic>) {
    let Some(element) = array_type.field(field::ELEMENT) else {
        return;
    };
    if !matches!(
        element.node_kind(),
        kind::TYPE_IDENTIFIER | kind::QUALIFIED_TYPE
    ) {
        return;
    }
    let syntax = crate::hir::SyntaxContext {
        file: context.file,
        text: context.text,
        names: context.names,
    };
    let ty = crate::hir::signatures::lower_type(context.db, context.workspace, syntax, element);
    if let crate::types::Type::Array(..) = ty {
        out.push(Diagnostic::error(
            "nested-array",
            array_type.byte_range(),
            format!(
                "`{}` is an array type already, and arrays of arrays are not available in MDL (MDL 1.4 section 7)",
                &context.text[element.byte_range()]
            ),
        ));
    }
}

/// Section 11.2: "an optional default case", one per switch.
fn check_default_labels(context: &ConstantContext, body: Node, out: &mut Vec<Diagnostic>) {
    let mut cursor = body.walk();
    let defaults: Vec<Node> = body
        .named_children(&mut cursor)
        .filter(|n| n.node_kind() == kind::DEFAULT_CASE)
        .collect();
    if let [first, rest @ ..] = defaults.as_slice() {
        for later in rest {
            let keyword = later
                .child(0)
                .map_or(later.byte_range(), |k| k.byte_range());
            out.push(
                Diagnostic::error(
                    "duplicate-default",
                    keyword,
                    "a switch has at most one `default` case (MDL 1.4 section 11.2)",
                )
                .with_related(
                    context.file,
                    first
                        .child(0)
                        .map_or(first.byte_range(), |k| k.byte_range()),
                    "the first `default`",
                ),
            );
        }
    }
}

/// Section 7: an array type has a size, a constant or a size identifier
/// `<n>`; `T[]` takes its size from an initializer, so it stands only in
/// array constructors and in variables and constants that have one.
fn check_unsized_array(array_type: Node, ancestors: &[Node], out: &mut Vec<Diagnostic>) {
    let Some(at) = ancestors
        .iter()
        .rposition(|node| node.node_kind() != kind::FREQUENCY_QUALIFIED_TYPE)
    else {
        return;
    };
    let holder = ancestors[at];
    let grandparent = at.checked_sub(2).map(|index| ancestors[index]);
    let role = match holder.node_kind() {
        kind::CALL_EXPRESSION => return,
        kind::VARIABLE_DECLARATION | kind::CONSTANT_DECLARATION => {
            let mut cursor = holder.walk();
            let uninitialized = holder
                .fields(field::DECLARATOR, &mut cursor)
                .any(|declarator| {
                    declarator.field(field::VALUE).is_none()
                        && declarator.field(field::ARGUMENTS).is_none()
                });
            if !uninitialized {
                return;
            }
            "a variable without an initializer"
        }
        // Section 18 declares `anno::key_words(string[] words)` so.
        "parameter"
            if grandparent.is_some_and(|declaration| {
                declaration.node_kind() == kind::ANNOTATION_DECLARATION
            }) =>
        {
            return;
        }
        kind::PARAMETER => "a parameter (a size-deferred `T[<n>]` takes any size)",
        kind::FUNCTION_DECLARATION | kind::FUNCTION_VARIANT => "a return type",
        kind::TYPEDEF_DECLARATION => "a typedef",
        kind::FIELD_DECLARATION => "a struct field",
        _ => return,
    };
    out.push(Diagnostic::error(
        "unsized-array",
        array_type.byte_range(),
        format!(
            "an array type without a size is only for array constructors and initialized variables, not for {role} (MDL 1.4 section 7)"
        ),
    ));
}

/// The `<n>` of a declaration's `T[<n>]` type in `field`.
fn deferred_size_of<'t>(declaration: Node<'t>, field: Field) -> Option<Node<'t>> {
    declaration
        .field(field)
        .filter(|ty| ty.node_kind() == kind::ARRAY_TYPE)
        .and_then(|ty| ty.field(field::SIZE))
        .filter(|size| size.node_kind() == kind::DEFERRED_SIZE)
}
