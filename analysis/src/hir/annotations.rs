//! Annotations as facts (sections 14 and 18): which annotation an
//! annotation block applies, resolved to its declaration, with each
//! parameter's argument as written and as a constant value. The checks of
//! the standard annotations' meaning, `enable_if` and `mdl-lsp inspect`
//! read them.

use crate::syntax::{NodeExt, field, kind};
use std::ops::Range;

use tree_sitter::Node;

use super::const_eval::{ConstValue, evaluate};
use super::resolve::Definition;
use super::signatures::function_signature;
use super::{ItemKind, SyntaxContext, module_items};
use crate::db::Db;
use crate::input::Workspace;
use crate::modules::{StdModule, standard_module};
use crate::types::ItemRef;

/// One annotation of a block.
#[derive(Clone, Debug, PartialEq)]
pub struct AnnotationUse {
    /// The name as written, `anno::hard_range`.
    pub written: String,
    /// The declaration's simple name, `hard_range`.
    pub name: String,
    /// The declaration, where the name resolves to an annotation.
    pub declaration: Option<ItemRef>,
    /// Whether it is one of the standard annotations of section 18.
    pub standard: bool,
    /// The whole annotation, in the context's offsets.
    pub range: Range<usize>,
    /// The parameters in order, with what the annotation gives them.
    pub arguments: Vec<AnnotationArgument>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct AnnotationArgument {
    pub parameter: String,
    /// The argument's text as written, or `None` where the parameter keeps
    /// its default.
    pub source: Option<String>,
    pub range: Option<Range<usize>>,
    /// The argument's constant value (or the default's, for a standard
    /// annotation's string default).
    pub value: Option<ConstValue>,
}

impl AnnotationUse {
    /// The argument of the parameter of that name.
    pub fn argument(&self, parameter: &str) -> Option<&AnnotationArgument> {
        self.arguments.iter().find(|a| a.parameter == parameter)
    }

    /// A standard annotation of that name (`hard_range`, `enable_if`).
    pub fn is_standard(&self, name: &str) -> bool {
        self.standard && self.name == name
    }
}

/// The annotations of an annotation block, in order.
pub fn annotation_uses(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    block: Node,
) -> Vec<AnnotationUse> {
    let mut cursor = block.walk();
    block
        .named_children(&mut cursor)
        .filter(|node| node.node_kind() == kind::ANNOTATION)
        .filter_map(|annotation| annotation_use(db, workspace, context, annotation))
        .collect()
}

fn annotation_use(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    annotation: Node,
) -> Option<AnnotationUse> {
    let name = annotation.field(field::NAME)?;
    let written = context.text[name.byte_range()].to_string();
    let declaration = match context
        .names
        .reference_at(&name.byte_range())
        .map(|reference| &reference.resolution)
    {
        Some(Ok(Definition::Item { file, index })) => module_items(db, *file)
            .items
            .get(*index)
            .filter(|item| item.kind == ItemKind::Annotation)
            .map(|_| ItemRef {
                file: *file,
                index: *index,
            }),
        _ => None,
    };
    let simple = written.rsplit("::").next().unwrap_or(&written).to_string();
    let standard = declaration
        .is_some_and(|item| standard_module(db, workspace, item.file) == Some(StdModule::Anno));
    let arguments: Vec<Node> = annotation
        .field(field::ARGUMENTS)
        .map(|list| {
            let mut cursor = list.walk();
            list.named_children(&mut cursor).collect()
        })
        .unwrap_or_default();
    // The overload with as many parameters as there are arguments: the
    // standard annotations' overloads differ by count or by types that the
    // values carry, which is all that matters for their meaning.
    let declaration = declaration.map(|item| overload_for(db, workspace, item, arguments.len()));
    let parameters: Vec<String> = declaration
        .and_then(|item| function_signature(db, workspace, item))
        .map(|signature| signature.parameters.into_iter().map(|p| p.name).collect())
        .unwrap_or_default();
    let mut given: Vec<AnnotationArgument> = parameters
        .iter()
        .map(|parameter| AnnotationArgument {
            parameter: parameter.clone(),
            source: None,
            range: None,
            value: None,
        })
        .collect();
    let mut positional = 0;
    for argument in arguments {
        let (slot, value_node) = if argument.node_kind() == kind::NAMED_ARGUMENT {
            let parameter = argument
                .field(field::NAME)
                .map_or("", |n| &context.text[n.byte_range()]);
            let Some(value) = argument.field(field::VALUE) else {
                continue;
            };
            (parameters.iter().position(|p| p == parameter), value)
        } else {
            positional += 1;
            (Some(positional - 1), argument)
        };
        let value = evaluate(db, workspace, context, value_node).ok().flatten();
        let entry = AnnotationArgument {
            parameter: slot
                .and_then(|i| parameters.get(i).cloned())
                .unwrap_or_default(),
            source: Some(context.text[value_node.byte_range()].to_string()),
            range: Some(value_node.byte_range()),
            value,
        };
        match slot.filter(|i| *i < given.len()) {
            Some(i) => given[i] = entry,
            None => given.push(entry),
        }
    }
    Some(AnnotationUse {
        written,
        name: simple,
        declaration,
        standard,
        range: annotation.byte_range(),
        arguments: given,
    })
}

/// Among the overloads of an annotation in its module, the one that takes
/// `count` arguments (exactly, else with defaults for the rest).
fn overload_for(db: &dyn Db, workspace: Workspace, item: ItemRef, count: usize) -> ItemRef {
    let items = module_items(db, item.file);
    let Some(name) = items.items.get(item.index).map(|i| i.name.clone()) else {
        return item;
    };
    let overloads: Vec<(ItemRef, usize, usize)> = items
        .indexed_named(&name)
        .filter(|(_, i)| i.kind == ItemKind::Annotation)
        .filter_map(|(index, _)| {
            let overload = ItemRef {
                file: item.file,
                index,
            };
            let signature = function_signature(db, workspace, overload)?;
            let required = signature
                .parameters
                .iter()
                .filter(|p| !p.has_default)
                .count();
            Some((overload, required, signature.parameters.len()))
        })
        .collect();
    overloads
        .iter()
        .find(|(_, _, total)| *total == count)
        .or_else(|| {
            overloads
                .iter()
                .find(|(_, required, total)| *required <= count && count <= *total)
        })
        .map_or(item, |(overload, _, _)| *overload)
}

/// The string value of an argument, where it is a constant string.
pub fn string_argument<'a>(annotation: &'a AnnotationUse, parameter: &str) -> Option<&'a str> {
    match annotation.argument(parameter)?.value.as_ref()? {
        ConstValue::String(s) => Some(s),
        _ => None,
    }
}

/// The integer value of an argument, where it is a constant int.
pub fn int_argument(annotation: &AnnotationUse, parameter: &str) -> Option<i64> {
    annotation.argument(parameter)?.value.as_ref()?.as_int()
}

/// The description that `anno::deprecated` gives an item, if it carries
/// one (`Some("")` for `deprecated()`).
#[salsa::tracked(returns(clone))]
pub fn item_deprecation(db: &dyn Db, workspace: Workspace, item: ItemRef) -> Option<String> {
    let declaration = module_items(db, item.file).items.get(item.index)?;
    if standard_module(db, workspace, item.file).is_some() {
        return None;
    }
    let kind = match declaration.kind {
        ItemKind::Function => kind::FUNCTION_DECLARATION,
        ItemKind::Variant => kind::FUNCTION_VARIANT,
        ItemKind::Struct => kind::STRUCT_DECLARATION,
        ItemKind::Enum => kind::ENUM_DECLARATION,
        ItemKind::Typedef => kind::TYPEDEF_DECLARATION,
        ItemKind::Annotation => kind::ANNOTATION_DECLARATION,
        ItemKind::Constant => kind::CONSTANT_DECLARATION,
        _ => return None,
    };
    let (context, node) = super::item_syntax(db, workspace, item, kind)?;
    let block = if declaration.kind == ItemKind::Constant {
        // The annotations of a constant stand on its declarator.
        let mut cursor = node.walk();
        node.fields(field::DECLARATOR, &mut cursor)
            .find(|declarator| {
                declarator
                    .field(field::NAME)
                    .is_some_and(|name| name.byte_range() == declaration.name_in_unit)
            })?
            .field(field::ANNOTATIONS)?
    } else {
        node.field(field::ANNOTATIONS)?
    };
    annotation_uses(db, workspace, context, block)
        .iter()
        .find(|annotation| annotation.is_standard("deprecated"))
        .map(|annotation| {
            string_argument(annotation, "description")
                .unwrap_or_default()
                .to_string()
        })
}
