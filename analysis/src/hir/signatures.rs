//! The types that declarations give: of type syntax, of a typedef, of a
//! function's parameters and result, of a struct's fields, of a constant.

use crate::syntax::{NodeExt, field, kind};
use tree_sitter::Node;

use super::resolve::Definition;
use super::{ItemKind, SyntaxContext, item_syntax, module_items};
use crate::db::Db;
use crate::input::Workspace;
use crate::types::{ArraySize, ItemRef, Type};

/// One parameter of a function (or a field of a struct, for constructors).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Parameter {
    pub name: String,
    pub ty: Type,
    pub has_default: bool,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Signature {
    /// The declaration; `None` for the constructors of built-in types.
    pub item: Option<ItemRef>,
    pub result: Type,
    pub parameters: Vec<Parameter>,
}

impl Signature {
    /// `f(int a, float b = ...)`, for messages.
    pub fn describe(&self, db: &dyn Db, name: &str) -> String {
        let parameters: Vec<String> = self
            .parameters
            .iter()
            .map(|p| {
                let default = if p.has_default { " = ..." } else { "" };
                format!("{} {}{default}", describe_type(db, &p.ty), p.name)
            })
            .collect();
        format!("{name}({})", parameters.join(", "))
    }
}

/// A type as MDL writes it, for messages.
pub fn describe_type(db: &dyn Db, ty: &Type) -> String {
    use crate::types::TextureShape;
    let keyword = match ty {
        Type::Scalar(s) => return s.name().to_string(),
        Type::Vector(s, n) => return format!("{}{n}", s.name()),
        Type::Matrix(s, c, r) => return format!("{}{c}x{r}", s.name()),
        Type::Struct(item) | Type::Enum(item) => {
            return module_items(db, item.file)
                .items
                .get(item.index)
                .map_or_else(|| "?".to_string(), |declaration| declaration.name.clone());
        }
        Type::Array(element, size) => {
            let element = describe_type(db, element);
            return match size {
                ArraySize::Immediate(n) => format!("{element}[{n}]"),
                ArraySize::Deferred(name) if !name.is_empty() => format!("{element}[{name}]"),
                _ => format!("{element}[]"),
            };
        }
        Type::Color => "color",
        Type::String => "string",
        Type::Bsdf => "bsdf",
        Type::Edf => "edf",
        Type::Vdf => "vdf",
        Type::HairBsdf => "hair_bsdf",
        Type::LightProfile => "light_profile",
        Type::BsdfMeasurement => "bsdf_measurement",
        Type::Texture(TextureShape::TwoD) => "texture_2d",
        Type::Texture(TextureShape::ThreeD) => "texture_3d",
        Type::Texture(TextureShape::Cube) => "texture_cube",
        Type::Texture(TextureShape::Ptex) => "texture_ptex",
        Type::Material => "material",
        Type::MaterialSurface => "material_surface",
        Type::MaterialEmission => "material_emission",
        Type::MaterialVolume => "material_volume",
        Type::MaterialGeometry => "material_geometry",
        Type::IntensityMode => "intensity_mode",
        Type::Unknown => "?",
    };
    keyword.to_string()
}

/// The type that type syntax denotes, read in its context.
pub fn lower_type(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    node: Node,
) -> Type {
    let text = context.text;
    match node.node_kind() {
        kind::BUILTIN_TYPE => Type::builtin(&text[node.byte_range()]).unwrap_or(Type::Unknown),
        kind::FREQUENCY_QUALIFIED_TYPE => node.field(field::TYPE).map_or(Type::Unknown, |inner| {
            lower_type(db, workspace, context, inner)
        }),
        kind::TYPE_IDENTIFIER | kind::QUALIFIED_TYPE => match context
            .names
            .reference_at(&node.byte_range())
            .map(|r| &r.resolution)
        {
            Some(Ok(Definition::Item { file, index })) => item_type(
                db,
                workspace,
                ItemRef {
                    file: *file,
                    index: *index,
                },
            ),
            _ => Type::Unknown,
        },
        kind::ARRAY_TYPE => {
            let element = node.field(field::ELEMENT).map_or(Type::Unknown, |element| {
                lower_type(db, workspace, context, element)
            });
            let size = match node.field(field::SIZE) {
                None => ArraySize::Deferred(String::new()),
                Some(size) if size.node_kind() == kind::DEFERRED_SIZE => {
                    size.field(field::NAME).map_or(ArraySize::Unknown, |name| {
                        ArraySize::Deferred(text[name.byte_range()].to_string())
                    })
                }
                Some(size) if size.node_kind() == kind::INTEGER_LITERAL => text[size.byte_range()]
                    .parse()
                    .map_or(ArraySize::Unknown, ArraySize::Immediate),
                Some(size) if size.node_kind() == kind::IDENTIFIER => match context
                    .names
                    .reference_at(&size.byte_range())
                    .map(|r| &r.resolution)
                {
                    Some(Ok(Definition::Local {
                        kind: super::resolve::LocalKind::SizeIdentifier,
                        ..
                    })) => ArraySize::Deferred(text[size.byte_range()].to_string()),
                    _ => constant_size(db, workspace, context, size),
                },
                Some(size) => constant_size(db, workspace, context, size),
            };
            Type::Array(Box::new(element), size)
        }
        _ => Type::Unknown,
    }
}

/// A size-immediate array's size (section 7): a constant non-negative int.
fn constant_size(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    size: Node,
) -> ArraySize {
    match super::const_eval::evaluate(db, workspace, context, size) {
        Ok(Some(super::const_eval::ConstValue::Int(n))) => {
            u32::try_from(n).map_or(ArraySize::Unknown, ArraySize::Immediate)
        }
        _ => ArraySize::Unknown,
    }
}

/// The type a type-declaring item stands for.
#[salsa::tracked(returns(clone))]
pub fn item_type(db: &dyn Db, workspace: Workspace, item: ItemRef) -> Type {
    let items = module_items(db, item.file);
    let Some(declaration) = items.items.get(item.index) else {
        return Type::Unknown;
    };
    match declaration.kind {
        ItemKind::Struct => Type::Struct(item),
        ItemKind::Enum => Type::Enum(item),
        ItemKind::Typedef => item_syntax(db, workspace, item, kind::TYPEDEF_DECLARATION)
            .and_then(|(context, node)| Some((context, node.field(field::TYPE)?)))
            .map_or(Type::Unknown, |(context, ty)| {
                lower_type(db, workspace, context, ty)
            }),
        _ => Type::Unknown,
    }
}

/// The signature of a function (or annotation) declaration. A variant's
/// signature reads the types of its unit, which (through a variant that
/// calls itself, or modules that import each other) may ask for this
/// signature again: the cycle starts from "not known".
#[salsa::tracked(returns(clone), cycle_initial = |_, _, _, _, _| None)]
pub fn function_signature(db: &dyn Db, workspace: Workspace, item: ItemRef) -> Option<Signature> {
    let declaration = module_items(db, item.file).items.get(item.index)?;
    if declaration.kind == ItemKind::Variant {
        return variant_signature(db, workspace, item);
    }
    let declared_as = if declaration.kind == ItemKind::Annotation {
        kind::ANNOTATION_DECLARATION
    } else {
        kind::FUNCTION_DECLARATION
    };
    let (context, node) = item_syntax(db, workspace, item, declared_as)?;
    let result = node
        .field(field::RETURN_TYPE)
        .map_or(Type::Unknown, |ty| lower_type(db, workspace, context, ty));
    let text = context.text;
    let mut parameters = Vec::new();
    if let Some(list) = node.field(field::PARAMETERS) {
        let mut cursor = list.walk();
        for parameter in list
            .named_children(&mut cursor)
            .filter(|n| n.node_kind() == kind::PARAMETER)
        {
            let ty = parameter
                .field(field::TYPE)
                .map_or(Type::Unknown, |ty| lower_type(db, workspace, context, ty));
            let name = parameter
                .field(field::NAME)
                .map_or(String::new(), |n| text[n.byte_range()].to_string());
            let has_default = parameter.field(field::DEFAULT).is_some()
                || parameter.field(field::ARGUMENTS).is_some();
            parameters.push(Parameter {
                name,
                ty,
                has_default,
            });
        }
    }
    Some(Signature {
        item: Some(item),
        result,
        parameters,
    })
}

/// A variant has the parameters of the function it calls, those that the
/// call sets now with defaults (sections 12.6, 13.6), and its own return
/// type.
fn variant_signature(db: &dyn Db, workspace: Workspace, item: ItemRef) -> Option<Signature> {
    let (context, node) = item_syntax(db, workspace, item, kind::FUNCTION_VARIANT)?;
    let call = variant_call(node)?;
    let underlying = variant_callee(db, workspace, item)?;
    let mut signature = function_signature(db, workspace, underlying)?;
    for parameter in variant_set_parameters(call, context.text, &signature) {
        signature.parameters[parameter].has_default = true;
    }
    signature.item = Some(item);
    signature.result = node
        .field(field::RETURN_TYPE)
        .map_or(Type::Unknown, |ty| lower_type(db, workspace, context, ty));
    Some(signature)
}

/// The call on the right of a variant, inside a let-expression or not.
pub fn variant_call(variant: Node) -> Option<Node> {
    let mut body = variant.field(field::BODY)?;
    while body.node_kind() == kind::LET_EXPRESSION {
        body = body.field(field::BODY)?;
    }
    (body.node_kind() == kind::CALL_EXPRESSION).then_some(body)
}

/// The function or variant that a variant's call resolves to.
pub fn variant_callee(db: &dyn Db, workspace: Workspace, variant: ItemRef) -> Option<ItemRef> {
    let (_, node) = item_syntax(db, workspace, variant, kind::FUNCTION_VARIANT)?;
    let function = variant_call(node)?.field(field::FUNCTION)?;
    let declaration = module_items(db, variant.file).items.get(variant.index)?;
    let unit = *crate::syntax::units::file_units(db, variant.file).get(declaration.unit)?;
    super::infer::unit_types(db, workspace, unit)
        .calls
        .iter()
        .find(|call| call.range == function.byte_range())
        .map(|call| call.callee)
}

/// The parameters of `signature` that a variant's call gives arguments.
pub fn variant_set_parameters(call: Node, text: &str, signature: &Signature) -> Vec<usize> {
    let Some(arguments) = call.field(field::ARGUMENTS) else {
        return Vec::new();
    };
    let mut cursor = arguments.walk();
    let mut positional = 0;
    let mut set = Vec::new();
    for argument in arguments.named_children(&mut cursor) {
        let index = if argument.node_kind() == kind::NAMED_ARGUMENT {
            let name = argument
                .field(field::NAME)
                .map_or("", |name| &text[name.byte_range()]);
            signature.parameters.iter().position(|p| p.name == name)
        } else {
            positional += 1;
            Some(positional - 1).filter(|i| *i < signature.parameters.len())
        };
        set.extend(index);
    }
    set
}

/// The fields of a struct, in order, as the parameters of its constructor.
#[salsa::tracked(returns(ref))]
pub fn struct_fields(db: &dyn Db, workspace: Workspace, item: ItemRef) -> Vec<Parameter> {
    let Some((context, node)) = item_syntax(db, workspace, item, kind::STRUCT_DECLARATION) else {
        return Vec::new();
    };
    let Some(body) = node.field(field::BODY) else {
        return Vec::new();
    };
    let mut cursor = body.walk();
    body.named_children(&mut cursor)
        .filter(|n| n.node_kind() == kind::FIELD_DECLARATION)
        .map(|field| Parameter {
            name: field
                .field(field::NAME)
                .map_or(String::new(), |n| context.text[n.byte_range()].to_string()),
            ty: field
                .field(field::TYPE)
                .map_or(Type::Unknown, |ty| lower_type(db, workspace, context, ty)),
            has_default: field.field(field::VALUE).is_some(),
        })
        .collect()
}

/// The declared type of a module-level constant.
#[salsa::tracked(returns(clone))]
pub fn constant_type(db: &dyn Db, workspace: Workspace, item: ItemRef) -> Type {
    item_syntax(db, workspace, item, kind::CONSTANT_DECLARATION)
        .and_then(|(context, node)| Some((context, node.field(field::TYPE)?)))
        .map_or(Type::Unknown, |(context, ty)| {
            lower_type(db, workspace, context, ty)
        })
}

fn parameter(name: &str, ty: Type, has_default: bool) -> Parameter {
    Parameter {
        name: name.to_string(),
        ty,
        has_default,
    }
}

fn constructor(result: &Type, item: Option<ItemRef>, parameters: Vec<Parameter>) -> Signature {
    Signature {
        item,
        result: result.clone(),
        parameters,
    }
}

/// The constructors of a type (sections 6.7.1, 6.8.1, 6.10.1, 6.11.1, 8.1,
/// 13): `None` where they are not modeled (matrices, textures, resources),
/// so calls of those are not checked.
pub fn constructors(db: &dyn Db, workspace: Workspace, ty: &Type) -> Option<Vec<Signature>> {
    use crate::types::Scalar;
    const SCALARS: [Scalar; 4] = [Scalar::Bool, Scalar::Int, Scalar::Float, Scalar::Double];
    let default = |ty: &Type| constructor(ty, None, Vec::new());
    let copy = |ty: &Type| constructor(ty, None, vec![parameter("value", ty.clone(), false)]);
    let fields = |ty: &Type, item: Option<ItemRef>, fields: &[(&str, Type)]| {
        constructor(
            ty,
            item,
            fields
                .iter()
                .map(|(name, field)| parameter(name, field.clone(), true))
                .collect(),
        )
    };
    let float3 = Type::Vector(Scalar::Float, 3);
    Some(match ty {
        Type::Scalar(_) => {
            std::iter::once(default(ty))
                .chain(SCALARS.iter().map(|s| {
                    constructor(ty, None, vec![parameter("value", Type::Scalar(*s), false)])
                }))
                .collect()
        }
        Type::Vector(element, n) => {
            let components: Vec<Parameter> = ["x", "y", "z", "w"][..*n as usize]
                .iter()
                .map(|name| parameter(name, Type::Scalar(*element), false))
                .collect();
            let mut list = vec![
                default(ty),
                constructor(
                    ty,
                    None,
                    vec![parameter("value", Type::Scalar(*element), false)],
                ),
                constructor(ty, None, components),
            ];
            list.extend(SCALARS.iter().map(|s| {
                constructor(
                    ty,
                    None,
                    vec![parameter("value", Type::Vector(*s, *n), false)],
                )
            }));
            if *ty == float3 {
                list.push(constructor(
                    ty,
                    None,
                    vec![parameter("value", Type::Color, false)],
                ));
            }
            list
        }
        Type::Color => vec![
            default(ty),
            constructor(ty, None, vec![parameter("value", Type::FLOAT, false)]),
            copy(ty),
            constructor(
                ty,
                None,
                vec![
                    parameter("r", Type::FLOAT, false),
                    parameter("g", Type::FLOAT, false),
                    parameter("b", Type::FLOAT, false),
                ],
            ),
            constructor(ty, None, vec![parameter("rgb", float3.clone(), false)]),
            constructor(
                ty,
                None,
                vec![
                    parameter(
                        "wavelengths",
                        Type::Array(Box::new(Type::FLOAT), ArraySize::Deferred("N".into())),
                        false,
                    ),
                    parameter(
                        "amplitudes",
                        Type::Array(Box::new(Type::FLOAT), ArraySize::Deferred("N".into())),
                        false,
                    ),
                ],
            ),
        ],
        Type::String | Type::Bsdf | Type::Edf | Type::Vdf | Type::HairBsdf => {
            vec![default(ty), copy(ty)]
        }
        // Section 6.9.1, for floatCxR: C columns of R rows.
        Type::Matrix(element, columns, rows) => {
            let scalar = Type::Scalar(*element);
            let elements: Vec<Parameter> = (0..*columns)
                .flat_map(|c| (0..*rows).map(move |r| (c, r)))
                .map(|(c, r)| parameter(&format!("m{c}{r}"), scalar.clone(), false))
                .collect();
            let vectors: Vec<Parameter> = (0..*columns)
                .map(|c| parameter(&format!("col{c}"), Type::Vector(*element, *rows), false))
                .collect();
            let mut list = vec![
                default(ty),
                constructor(ty, None, vec![parameter("value", scalar, false)]),
                constructor(ty, None, elements),
                constructor(ty, None, vectors),
            ];
            for other in [Scalar::Float, Scalar::Double] {
                list.push(constructor(
                    ty,
                    None,
                    vec![parameter(
                        "value",
                        Type::Matrix(other, *columns, *rows),
                        false,
                    )],
                ));
            }
            list
        }
        // Sections 6.12.1, 6.13.1 and 6.14.1: resources from a file path.
        Type::Texture(_) => {
            let gamma = standard_item_type(db, workspace, "tex", "gamma_mode");
            vec![
                default(ty),
                copy(ty),
                constructor(
                    ty,
                    None,
                    vec![
                        parameter("name", Type::String, false),
                        parameter("gamma", gamma, true),
                    ],
                ),
            ]
        }
        Type::LightProfile | Type::BsdfMeasurement => vec![
            default(ty),
            copy(ty),
            constructor(ty, None, vec![parameter("name", Type::String, false)]),
        ],
        // Section 13.1 and 13.3: the material structs' fields all have
        // defaults, so their field-wise constructors are the default ones.
        Type::Material => vec![
            copy(ty),
            fields(
                ty,
                None,
                &[
                    ("thin_walled", Type::BOOL),
                    ("surface", Type::MaterialSurface),
                    ("backface", Type::MaterialSurface),
                    ("ior", Type::Color),
                    ("volume", Type::MaterialVolume),
                    ("geometry", Type::MaterialGeometry),
                ],
            ),
        ],
        Type::MaterialSurface => vec![
            copy(ty),
            fields(
                ty,
                None,
                &[
                    ("scattering", Type::Bsdf),
                    ("emission", Type::MaterialEmission),
                ],
            ),
        ],
        Type::MaterialEmission => vec![
            copy(ty),
            fields(
                ty,
                None,
                &[
                    ("emission", Type::Edf),
                    ("intensity", Type::Color),
                    ("mode", Type::IntensityMode),
                ],
            ),
        ],
        Type::MaterialVolume => vec![
            copy(ty),
            fields(
                ty,
                None,
                &[
                    ("scattering", Type::Vdf),
                    ("absorption_coefficient", Type::Color),
                    ("scattering_coefficient", Type::Color),
                ],
            ),
        ],
        Type::MaterialGeometry => vec![
            copy(ty),
            fields(
                ty,
                None,
                &[
                    ("displacement", float3.clone()),
                    ("cutout_opacity", Type::FLOAT),
                    ("normal", float3),
                ],
            ),
        ],
        // Section 8.1: the default, copy and field-wise constructors. When
        // every field has an initializer, the field-wise constructor called
        // without arguments is the default constructor.
        Type::Struct(item) => {
            let fields = struct_fields(db, workspace, *item);
            let mut list = vec![copy(ty), constructor(ty, Some(*item), fields.clone())];
            if fields.iter().any(|field| !field.has_default) {
                list.push(default(ty));
            }
            list
        }
        _ => return None,
    })
}

/// The type of a declaration of a standard module, by name (`Unknown` if
/// the workspace has no standard modules).
fn standard_item_type(db: &dyn Db, workspace: Workspace, module: &str, name: &str) -> Type {
    let Some(root) = workspace.roots(db).first() else {
        return Type::Unknown;
    };
    let Some(file) = root.files.get(&format!("/{module}.mdl")) else {
        return Type::Unknown;
    };
    module_items(db, *file)
        .indexed_named(name)
        .next()
        .map_or(Type::Unknown, |(index, _)| {
            item_type(db, workspace, ItemRef { file: *file, index })
        })
}

/// Whether two signatures take the same parameter types: overloads differ
/// in them (section 10).
pub(crate) fn same_parameters(a: &Signature, b: &Signature) -> bool {
    a.parameters.len() == b.parameters.len()
        && a.parameters
            .iter()
            .zip(&b.parameters)
            .all(|(x, y)| x.ty == y.ty)
}
