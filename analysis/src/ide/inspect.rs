//! What a module offers to its importers, as `mdl-lsp inspect` prints it
//! and material libraries and the preview's parameter panel read it: every
//! exported material, function, struct, enum, constant and annotation
//! declaration, with signatures, uniform/varying properties, defaults as
//! source and as constant values, annotations with evaluated arguments and
//! `enable_if` conditions with their values for the defaults.

use crate::syntax::{Field, NodeExt};
use crate::syntax::{field, kind};
use std::collections::HashMap;

use serde::Serialize;
use tree_sitter::Node;

use crate::db::Db;
use crate::hir::annotations::{AnnotationUse, annotation_uses};
use crate::hir::const_eval::{self, ConstValue};
use crate::hir::enable_if::evaluate_item_conditions;
use crate::hir::signatures::{constant_type, describe_type, function_signature, lower_type};
use crate::hir::uniformity::{Frequency, function_frequencies};
use crate::hir::{ItemKind, SyntaxContext, item_syntax, module_items};
use crate::input::{SourceFile, Workspace};
use crate::modules::file_location;
use crate::types::{ItemRef, Type};

#[derive(Clone, Debug, Serialize)]
pub struct ModuleSummary {
    /// `::nvidia::core_definitions`.
    pub module: String,
    /// The declared MDL version, `1.4`.
    pub mdl_version: Option<String>,
    pub annotations: Vec<AnnotationSummary>,
    pub materials: Vec<FunctionSummary>,
    pub functions: Vec<FunctionSummary>,
    pub structs: Vec<StructSummary>,
    pub enums: Vec<EnumSummary>,
    pub constants: Vec<ConstantSummary>,
    pub annotation_declarations: Vec<FunctionSummary>,
}

#[derive(Clone, Debug, Serialize)]
pub struct AnnotationSummary {
    /// As written, `anno::hard_range`.
    pub name: String,
    /// Whether it is a standard annotation of section 18.
    pub standard: bool,
    pub arguments: Vec<ArgumentSummary>,
}

#[derive(Clone, Debug, Serialize)]
pub struct ArgumentSummary {
    pub parameter: String,
    /// The argument as written; `None` where the default applies.
    pub source: Option<String>,
    /// Its constant value in MDL syntax, where it is constant.
    pub value: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct FunctionSummary {
    pub name: String,
    /// `::m::f`.
    pub qualified_name: String,
    /// `f(float a, color b = ...)`.
    pub signature: String,
    pub return_type: String,
    /// `uniform`, `varying` or `auto` (section 12.2): the function's own.
    pub frequency: &'static str,
    /// The return type's modifier.
    pub return_frequency: &'static str,
    /// A variant (12.6, 13.6).
    pub variant: bool,
    pub annotations: Vec<AnnotationSummary>,
    pub parameters: Vec<ParameterSummary>,
}

#[derive(Clone, Debug, Serialize)]
pub struct ParameterSummary {
    pub name: String,
    #[serde(rename = "type")]
    pub ty: String,
    pub frequency: &'static str,
    pub default: Option<DefaultSummary>,
    pub annotations: Vec<AnnotationSummary>,
    pub enable_if: Option<EnableIfSummary>,
}

#[derive(Clone, Debug, Serialize)]
pub struct DefaultSummary {
    pub source: String,
    /// The constant value in MDL syntax; `None` where it is not constant.
    pub value: Option<String>,
}

#[derive(Clone, Debug, Serialize)]
pub struct EnableIfSummary {
    pub condition: String,
    /// `true`, `false` or `nav` for the defaults.
    pub value: &'static str,
}

#[derive(Clone, Debug, Serialize)]
pub struct StructSummary {
    pub name: String,
    pub qualified_name: String,
    pub annotations: Vec<AnnotationSummary>,
    pub fields: Vec<ParameterSummary>,
}

#[derive(Clone, Debug, Serialize)]
pub struct EnumSummary {
    pub name: String,
    pub qualified_name: String,
    pub annotations: Vec<AnnotationSummary>,
    pub values: Vec<EnumValueSummary>,
}

#[derive(Clone, Debug, Serialize)]
pub struct EnumValueSummary {
    pub name: String,
    pub value: Option<i64>,
}

#[derive(Clone, Debug, Serialize)]
pub struct ConstantSummary {
    pub name: String,
    pub qualified_name: String,
    #[serde(rename = "type")]
    pub ty: String,
    pub value: Option<String>,
}

fn frequency_name(frequency: Option<Frequency>) -> &'static str {
    match frequency {
        Some(Frequency::Uniform) => "uniform",
        Some(Frequency::Varying) => "varying",
        None => "auto",
    }
}

pub fn module_summary(db: &dyn Db, workspace: Workspace, file: SourceFile) -> ModuleSummary {
    let module = file_location(db, workspace, file)
        .map_or_else(String::new, |location| location.module_name());
    let context = SyntaxContext::of_file(db, workspace, file);
    let root = crate::syntax::parse_file(db, file).tree.root_node();
    let mut annotations = Vec::new();
    let mut cursor = root.walk();
    for node in root.named_children(&mut cursor) {
        if node.node_kind() == kind::MODULE_ANNOTATION
            && let Some(block) = node.field(field::ANNOTATIONS)
        {
            annotations = summarize_annotations(db, workspace, context, Some(block));
        }
    }
    let mut summary = ModuleSummary {
        module: module.clone(),
        mdl_version: crate::syntax::file_version(db, file).map(|v| v.to_string()),
        annotations,
        materials: Vec::new(),
        functions: Vec::new(),
        structs: Vec::new(),
        enums: Vec::new(),
        constants: Vec::new(),
        annotation_declarations: Vec::new(),
    };
    let items = module_items(db, file);
    for (index, item) in items.items.iter().enumerate() {
        if !item.exported {
            continue;
        }
        let reference = ItemRef { file, index };
        let qualified_name = format!("{module}::{}", item.name);
        match item.kind {
            ItemKind::Function | ItemKind::Variant | ItemKind::Annotation => {
                let Some(function) =
                    function_summary(db, workspace, reference, &item.name, qualified_name)
                else {
                    continue;
                };
                if item.kind == ItemKind::Annotation {
                    summary.annotation_declarations.push(function);
                } else if function.return_type == "material" {
                    summary.materials.push(function);
                } else {
                    summary.functions.push(function);
                }
            }
            ItemKind::Struct => {
                if let Some((context, node)) =
                    item_syntax(db, workspace, reference, kind::STRUCT_DECLARATION)
                {
                    let fields = node
                        .field(field::BODY)
                        .map(|body| {
                            let mut cursor = body.walk();
                            body.named_children(&mut cursor)
                                .filter(|n| n.node_kind() == kind::FIELD_DECLARATION)
                                .map(|field| {
                                    parameter_summary(
                                        db,
                                        workspace,
                                        context,
                                        field,
                                        field::VALUE,
                                        None,
                                    )
                                })
                                .collect()
                        })
                        .unwrap_or_default();
                    summary.structs.push(StructSummary {
                        name: item.name.clone(),
                        qualified_name,
                        annotations: summarize_annotations(
                            db,
                            workspace,
                            context,
                            node.field(field::ANNOTATIONS),
                        ),
                        fields,
                    });
                }
            }
            ItemKind::Enum => {
                let values = items
                    .values_of(index)
                    .map(|(value_index, value)| EnumValueSummary {
                        name: value.name.clone(),
                        value: const_eval::item_value(db, workspace, file, value_index)
                            .and_then(|v| v.as_int()),
                    })
                    .collect();
                let annotations = item_syntax(db, workspace, reference, kind::ENUM_DECLARATION)
                    .map(|(context, node)| {
                        summarize_annotations(
                            db,
                            workspace,
                            context,
                            node.field(field::ANNOTATIONS),
                        )
                    })
                    .unwrap_or_default();
                summary.enums.push(EnumSummary {
                    name: item.name.clone(),
                    qualified_name,
                    annotations,
                    values,
                });
            }
            ItemKind::Constant => summary.constants.push(ConstantSummary {
                name: item.name.clone(),
                qualified_name,
                ty: describe_type(db, &constant_type(db, workspace, reference)),
                value: const_eval::item_value(db, workspace, file, index).map(|v| v.to_string()),
            }),
            _ => {}
        }
    }
    summary
}

fn function_summary(
    db: &dyn Db,
    workspace: Workspace,
    item: ItemRef,
    name: &str,
    qualified_name: String,
) -> Option<FunctionSummary> {
    let signature = function_signature(db, workspace, item)?;
    let kind = module_items(db, item.file).items.get(item.index)?.kind;
    let node_kind = match kind {
        ItemKind::Variant => kind::FUNCTION_VARIANT,
        ItemKind::Annotation => kind::ANNOTATION_DECLARATION,
        _ => "function_declaration",
    };
    let (context, node) = item_syntax(db, workspace, item, node_kind)?;
    let frequencies =
        (kind == ItemKind::Function).then(|| function_frequencies(db, workspace, item));
    let conditions: HashMap<String, EnableIfSummary> = if kind == ItemKind::Function {
        evaluate_item_conditions(db, workspace, item, &HashMap::new())
            .into_iter()
            .map(|condition| {
                (
                    condition.parameter,
                    EnableIfSummary {
                        condition: condition.condition,
                        value: condition.value.as_str(),
                    },
                )
            })
            .collect()
    } else {
        HashMap::new()
    };
    let parameters = match kind {
        // A variant's parameters are those of what it calls, with the
        // call's arguments as defaults (12.6).
        ItemKind::Variant => signature
            .parameters
            .iter()
            .map(|parameter| ParameterSummary {
                name: parameter.name.clone(),
                ty: describe_type(db, &parameter.ty),
                frequency: "auto",
                default: None,
                annotations: Vec::new(),
                enable_if: None,
            })
            .collect(),
        _ => node
            .field(field::PARAMETERS)
            .map(|list| {
                let mut cursor = list.walk();
                list.named_children(&mut cursor)
                    .filter(|n| n.node_kind() == kind::PARAMETER)
                    .map(|parameter| {
                        let mut summary = parameter_summary(
                            db,
                            workspace,
                            context,
                            parameter,
                            field::DEFAULT,
                            None,
                        );
                        summary.enable_if = conditions.get(&summary.name).cloned();
                        summary
                    })
                    .collect()
            })
            .unwrap_or_default(),
    };
    Some(FunctionSummary {
        name: name.to_string(),
        qualified_name,
        signature: signature.describe(db, name),
        return_type: describe_type(db, &signature.result),
        frequency: frequency_name(frequencies.as_ref().and_then(|f| f.function)),
        return_frequency: frequency_name(frequencies.as_ref().and_then(|f| f.result)),
        variant: kind == ItemKind::Variant,
        annotations: summarize_annotations(db, workspace, context, node.field(field::ANNOTATIONS)),
        parameters,
    })
}

/// A parameter or a struct field: its type, modifier, default and
/// annotations.
fn parameter_summary(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    node: Node,
    default_field: Field,
    enable_if: Option<EnableIfSummary>,
) -> ParameterSummary {
    let ty_node = node.field(field::TYPE);
    let ty = ty_node.map_or(Type::Unknown, |ty| lower_type(db, workspace, context, ty));
    let frequency = ty_node
        .filter(|ty| ty.node_kind() == kind::FREQUENCY_QUALIFIED_TYPE)
        .and_then(|ty| ty.field(field::QUALIFIER))
        .map_or("auto", |qualifier| {
            match &context.text[qualifier.byte_range()] {
                "uniform" => "uniform",
                _ => "varying",
            }
        });
    let default = node.field(default_field).map(|default| DefaultSummary {
        source: context.text[default.byte_range()].to_string(),
        value: const_eval::evaluate(db, workspace, context, default)
            .ok()
            .flatten()
            // As the parameter's type holds it: `float x = 0` is `0.0`.
            .map(|value| match &ty {
                Type::Scalar(_) | Type::Vector(..) | Type::Matrix(..) | Type::Color => {
                    const_eval::construct(&ty, vec![value.clone()]).unwrap_or(value)
                }
                _ => value,
            })
            .map(|value| value.to_string()),
    });
    ParameterSummary {
        name: node.field(field::NAME).map_or(String::new(), |name| {
            context.text[name.byte_range()].to_string()
        }),
        ty: describe_type(db, &ty),
        frequency,
        default,
        annotations: summarize_annotations(db, workspace, context, node.field(field::ANNOTATIONS)),
        enable_if,
    }
}

fn summarize_annotations(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    block: Option<Node>,
) -> Vec<AnnotationSummary> {
    let Some(block) = block else {
        return Vec::new();
    };
    annotation_uses(db, workspace, context, block)
        .iter()
        .map(annotation_summary)
        .collect()
}

fn annotation_summary(annotation: &AnnotationUse) -> AnnotationSummary {
    AnnotationSummary {
        name: annotation.written.clone(),
        standard: annotation.standard,
        arguments: annotation
            .arguments
            .iter()
            .map(|argument| ArgumentSummary {
                parameter: argument.parameter.clone(),
                source: argument.source.clone(),
                value: argument.value.as_ref().map(ConstValue::to_string),
            })
            .collect(),
    }
}
