//! Completion by context: after `m::` the declarations a module exports,
//! after `value.` the members of its type (struct fields, vector
//! components, the fields of the material types), and elsewhere the names
//! in scope (`scope_at`).

use crate::db::Db;
use crate::hir::ItemKind;
use crate::hir::infer::member_type;
use crate::hir::signatures::{describe_type, struct_fields};
use crate::input::{SourceFile, Workspace};
use crate::modules::{ModuleRef, module_exports, module_imports};
use crate::types::Type;

use super::{SymbolKind, scope_at, type_at};

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Completion {
    pub label: String,
    pub kind: CompletionKind,
    /// A type or what the name is.
    pub detail: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CompletionKind {
    Symbol(SymbolKind),
    Member,
    Keyword,
    /// `name:` inside a call.
    NamedArgument,
}

pub fn completions(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Vec<Completion> {
    let text = file.text(db);
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let partial = before
        .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_')
        .len();
    let head = &before[..partial];
    if let Some(qualifier) = head.strip_suffix("::") {
        let start = qualifier
            .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_' || c == ':')
            .len();
        let qualifier = qualifier[start..].trim_start_matches("::");
        return module_members(db, workspace, file, qualifier);
    }
    if let Some(object_end) = head.strip_suffix('.').map(str::len)
        && object_end > 0
        && let Some(ty) = type_at(db, workspace, file, object_end - 1)
    {
        return members(db, workspace, &ty);
    }
    // Inside a call's parentheses: `name:` for the parameters of its
    // overloads that no argument sets yet, first.
    let mut found = named_arguments(db, workspace, file, offset);
    found.extend(
        scope_at(db, workspace, file, offset)
            .into_iter()
            .map(|entry| Completion {
                label: entry.name,
                kind: CompletionKind::Symbol(entry.kind),
                detail: None,
            }),
    );
    // The built-in types and the keywords (5.5, 5.6), after the names.
    found.extend(KEYWORDS.iter().map(|keyword| Completion {
        label: keyword.to_string(),
        kind: CompletionKind::Keyword,
        detail: None,
    }));
    found
}

fn named_arguments(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    offset: usize,
) -> Vec<Completion> {
    let Some(help) = super::signature_help::signature_help(db, workspace, file, offset) else {
        return Vec::new();
    };
    let text = file.text(db);
    // The names set already by `name:` arguments of this call.
    let root = crate::syntax::parse_file(db, file).tree.root_node();
    let call = root
        .descendant_for_byte_range(offset, offset)
        .and_then(|node| {
            std::iter::successors(Some(node), |n| n.parent()).find(|n| n.kind() == "argument_list")
        });
    let set: Vec<String> = call
        .map(|list| {
            let mut cursor = list.walk();
            list.named_children(&mut cursor)
                .filter(|argument| argument.kind() == "named_argument")
                .filter_map(|argument| argument.child_by_field_name("name"))
                .map(|name| text[name.byte_range()].to_string())
                .collect()
        })
        .unwrap_or_default();
    let mut found: Vec<Completion> = Vec::new();
    for (label, parameters) in &help.signatures {
        for range in parameters {
            let parameter = &label[range.clone()];
            let name = parameter
                .split_whitespace()
                .nth(1)
                .unwrap_or("")
                .to_string();
            if name.is_empty()
                || set.contains(&name)
                || found.iter().any(|c| c.label == format!("{name}:"))
            {
                continue;
            }
            found.push(Completion {
                label: format!("{name}:"),
                kind: CompletionKind::NamedArgument,
                detail: Some(parameter.to_string()),
            });
        }
    }
    found
}

/// The keywords and built-in type names of MDL 1.4 an author types.
const KEYWORDS: [&str; 48] = [
    "bool",
    "bool2",
    "bool3",
    "bool4",
    "int",
    "int2",
    "int3",
    "int4",
    "float",
    "float2",
    "float3",
    "float4",
    "double",
    "double2",
    "double3",
    "double4",
    "float2x2",
    "float3x3",
    "float4x4",
    "color",
    "string",
    "texture_2d",
    "texture_3d",
    "texture_cube",
    "texture_ptex",
    "light_profile",
    "bsdf_measurement",
    "bsdf",
    "edf",
    "vdf",
    "material",
    "uniform",
    "varying",
    "const",
    "export",
    "import",
    "using",
    "struct",
    "enum",
    "typedef",
    "annotation",
    "if",
    "else",
    "for",
    "while",
    "return",
    "switch",
    "let",
];

/// What the module imported with that qualifier exports.
fn module_members(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    qualifier: &str,
) -> Vec<Completion> {
    let mut found = Vec::new();
    for import in module_imports(db, workspace, file)
        .iter()
        .filter(|import| import.path.qualifier().trim_start_matches("::") == qualifier)
    {
        let Ok(ModuleRef::File(target)) = import.target else {
            continue;
        };
        for (name, declarations) in &module_exports(db, workspace, target).names {
            if !crate::modules::import_brings(db, workspace, import, name) {
                continue;
            }
            let Some(first) = declarations.first() else {
                continue;
            };
            let kind = first.kind;
            if found.iter().any(|c: &Completion| c.label == *name) {
                continue;
            }
            found.push(Completion {
                label: name.clone(),
                kind: CompletionKind::Symbol(SymbolKind::Item(kind)),
                detail: Some(if declarations.len() > 1 && kind == ItemKind::Function {
                    format!("{} ({} overloads)", kind.describe(), declarations.len())
                } else {
                    kind.describe().to_string()
                }),
            });
        }
    }
    found
}

/// The members of a value of type `ty`.
fn members(db: &dyn Db, workspace: Workspace, ty: &Type) -> Vec<Completion> {
    let names: Vec<String> = match ty {
        Type::Struct(item) => struct_fields(db, workspace, *item)
            .iter()
            .map(|field| field.name.clone())
            .collect(),
        Type::Vector(_, n) => ["x", "y", "z", "w"][..usize::from(*n)]
            .iter()
            .map(|s| s.to_string())
            .collect(),
        Type::Material => [
            "thin_walled",
            "surface",
            "backface",
            "ior",
            "volume",
            "geometry",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect(),
        Type::MaterialSurface => vec!["scattering".into(), "emission".into()],
        Type::MaterialEmission => vec!["emission".into(), "intensity".into(), "mode".into()],
        Type::MaterialVolume => vec![
            "scattering".into(),
            "absorption_coefficient".into(),
            "scattering_coefficient".into(),
        ],
        Type::MaterialGeometry => vec![
            "displacement".into(),
            "cutout_opacity".into(),
            "normal".into(),
        ],
        _ => Vec::new(),
    };
    names
        .into_iter()
        .map(|name| Completion {
            detail: member_type(db, workspace, ty, &name).map(|t| describe_type(db, &t)),
            label: name,
            kind: CompletionKind::Member,
        })
        .collect()
}
