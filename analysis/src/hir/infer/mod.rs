//! Types of expressions (sections 6 to 13) and the checks that need them:
//! calls resolved by the overload rules of section 12.4, operators, member
//! selection, subscripts, assignments and `return` values. A type that
//! cannot be determined is `Unknown`, which satisfies every rule, so one
//! mistake gives one diagnostic and unmodeled constructs give none.

mod annotations;
mod calls;
mod expressions;
mod statements;

use std::collections::HashMap;
use std::ops::Range;

use tree_sitter::Node;

use super::SyntaxContext;
use super::resolve::{FileNames, LocalKind};
use super::signatures::{describe_type, lower_type, struct_fields};
use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::input::{SourceFile, Workspace};
use crate::syntax::units::{Unit, unit_tree, units_with_starts};
use crate::types::{ItemRef, Scalar, Type};

/// A call of a function, resolved to one declaration.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ResolvedCall {
    /// The function whose body (or default) makes the call.
    pub caller: Option<ItemRef>,
    pub callee: ItemRef,
    /// The callee's name as written in the call.
    pub range: Range<usize>,
}

#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct FileTypes {
    pub diagnostics: Vec<Diagnostic>,
    pub calls: Vec<ResolvedCall>,
    /// The type of every typed expression, by its range.
    pub expression_types: Vec<(Range<usize>, Type)>,
    /// The declared type of every parameter and local, by its name's range.
    pub declared_types: Vec<(Range<usize>, Type)>,
}

impl FileTypes {
    /// The type of the expression that spans exactly `range`
    /// (`expression_types` is sorted by range).
    pub fn type_of(&self, range: &Range<usize>) -> Option<&Type> {
        let key = (range.start, range.end);
        self.expression_types
            .binary_search_by_key(&key, |(r, _)| (r.start, r.end))
            .ok()
            .map(|index| &self.expression_types[index].1)
    }

    /// The type of the innermost expression that contains `offset`.
    pub fn type_at(&self, offset: usize) -> Option<&Type> {
        self.expression_types
            .iter()
            .filter(|(range, _)| range.start <= offset && offset < range.end.max(range.start + 1))
            .min_by_key(|(range, _)| range.len())
            .map(|(_, ty)| ty)
    }
}

/// The types of a whole file, with offsets in the file.
#[salsa::tracked(returns(ref))]
pub fn file_types(db: &dyn Db, workspace: Workspace, file: SourceFile) -> FileTypes {
    let mut types = FileTypes {
        diagnostics: super::located_unit_diagnostics(db, file, |unit| {
            &unit_types(db, workspace, unit).diagnostics
        }),
        ..FileTypes::default()
    };
    for (unit, start) in units_with_starts(db, file) {
        let unit = unit_types(db, workspace, unit);
        let shift = |range: &Range<usize>| range.start + start..range.end + start;
        types
            .calls
            .extend(unit.calls.iter().map(|call| ResolvedCall {
                range: shift(&call.range),
                ..call.clone()
            }));
        types.expression_types.extend(
            unit.expression_types
                .iter()
                .map(|(range, ty)| (shift(range), ty.clone())),
        );
        types.declared_types.extend(
            unit.declared_types
                .iter()
                .map(|(range, ty)| (shift(range), ty.clone())),
        );
    }
    types
}

/// The types of one unit, with offsets relative to the unit's start; its
/// diagnostics name other items by index (see [`Diagnostic::locate`]).
#[salsa::tracked(returns(ref), cycle_initial = |_, _, _, _, _| FileTypes::default())]
pub fn unit_types<'db>(db: &'db dyn Db, workspace: Workspace, unit: Unit<'db>) -> FileTypes {
    let context = SyntaxContext::of_unit(db, workspace, unit);
    let mut inferer = Inferer {
        db,
        workspace,
        file: context.file,
        unit: *unit.ordinal(db),
        tree: &unit_tree(db, unit).tree,
        text: context.text,
        names: context.names,
        locals: HashMap::new(),
        return_type: None,
        current_function: None,
        enclosing: Vec::new(),
        switch_conditions: Vec::new(),
        variant_call: None,
        in_expression_body: false,
        diagnostics: Vec::new(),
        calls: Vec::new(),
        expression_types: Vec::new(),
        declared_types: Vec::new(),
    };
    let root = inferer.tree.root_node();
    let mut cursor = root.walk();
    for item in root.named_children(&mut cursor) {
        inferer.item(item);
    }
    inferer.current_function = None;
    inferer.locals.clear();
    inferer.annotations();
    let mut expression_types = inferer.expression_types;
    expression_types.sort_by_key(|(range, _)| (range.start, range.end));
    FileTypes {
        diagnostics: inferer.diagnostics,
        calls: inferer.calls,
        expression_types,
        declared_types: inferer.declared_types,
    }
}

/// Deeper expressions are not typed (only generated input nests so deep).
const MAX_DEPTH: usize = 500;

struct Argument {
    name: Option<(String, Range<usize>)>,
    ty: Type,
    range: Range<usize>,
}

/// Why a candidate does not match a call (section 12.4).
enum Mismatch {
    TooManyArguments,
    UnknownParameter(usize),
    SetTwice(usize),
    ArgumentType {
        argument: usize,
        parameter: usize,
    },
    Missing(usize),
    /// Section 12.5: two arrays of one size identifier with different sizes.
    ArraySizes {
        argument: usize,
        size: String,
    },
}

struct Inferer<'db> {
    db: &'db dyn Db,
    workspace: Workspace,
    file: SourceFile,
    /// The ordinal of the unit typed; `tree`, `text` and `names` are its
    /// own, and so are the offsets of the results.
    unit: usize,
    tree: &'db tree_sitter::Tree,
    text: &'db str,
    names: &'db FileNames,
    /// The declared types of locals, by the range of their names.
    locals: HashMap<(usize, usize), Type>,
    /// The result type of the function whose body is being typed.
    return_type: Option<Type>,
    /// The function whose declaration is being typed.
    current_function: Option<ItemRef>,
    /// The loops (`true`) and switches (`false`) around the statement.
    enclosing: Vec<bool>,
    /// The condition types of the switches around the statement typed.
    switch_conditions: Vec<Type>,
    /// The call on the right of a function variant, which may leave
    /// parameters without defaults unset (section 12.6).
    variant_call: Option<Range<usize>>,
    /// Whether the expression typed is a body that is an expression (a
    /// material's, a variant's) or inside a let-expression, where
    /// parameters are read-only (12.7, 13.8).
    in_expression_body: bool,
    diagnostics: Vec<Diagnostic>,
    calls: Vec<ResolvedCall>,
    expression_types: Vec<(Range<usize>, Type)>,
    declared_types: Vec<(Range<usize>, Type)>,
}

impl<'db> Inferer<'db> {
    fn context(&self) -> SyntaxContext<'db> {
        SyntaxContext {
            file: self.file,
            text: self.text,
            names: self.names,
        }
    }

    fn describe(&self, ty: &Type) -> String {
        describe_type(self.db, ty)
    }

    fn lower(&self, node: Option<Node>) -> Type {
        node.map_or(Type::Unknown, |node| {
            lower_type(self.db, self.workspace, self.context(), node)
        })
    }
}

/// The type of `object.name`, or `None` when the object has no such
/// member. Unknown objects have every member.
pub fn member_type(db: &dyn Db, workspace: Workspace, object: &Type, name: &str) -> Option<Type> {
    let float3 = Type::Vector(Scalar::Float, 3);
    match object {
        Type::Unknown => Some(Type::Unknown),
        Type::Vector(s, n) => {
            let index = ["x", "y", "z", "w"].iter().position(|c| *c == name)?;
            (index < *n as usize).then_some(Type::Scalar(*s))
        }
        Type::Struct(item) => {
            let fields = struct_fields(db, workspace, *item);
            fields
                .iter()
                .find(|field| field.name == name)
                .map(|field| field.ty.clone())
        }
        // Section 13.1 and 13.3: the fields of the material structs.
        Type::Material => Some(match name {
            "thin_walled" => Type::BOOL,
            "surface" | "backface" => Type::MaterialSurface,
            "ior" => Type::Color,
            "volume" => Type::MaterialVolume,
            "geometry" => Type::MaterialGeometry,
            _ => return None,
        }),
        Type::MaterialSurface => Some(match name {
            "scattering" => Type::Bsdf,
            "emission" => Type::MaterialEmission,
            _ => return None,
        }),
        Type::MaterialEmission => Some(match name {
            "emission" => Type::Edf,
            "intensity" => Type::Color,
            "mode" => Type::IntensityMode,
            _ => return None,
        }),
        Type::MaterialVolume => Some(match name {
            "scattering" => Type::Vdf,
            "absorption_coefficient" | "scattering_coefficient" => Type::Color,
            _ => return None,
        }),
        Type::MaterialGeometry => Some(match name {
            "displacement" | "normal" => float3,
            "cutout_opacity" => Type::FLOAT,
            _ => return None,
        }),
        Type::Color
        | Type::Scalar(_)
        | Type::Matrix(..)
        | Type::String
        | Type::Array(..)
        | Type::Enum(_)
        | Type::Bsdf
        | Type::Edf
        | Type::Vdf => None,
        _ => Some(Type::Unknown),
    }
}

fn describe_local(kind: LocalKind) -> &'static str {
    match kind {
        LocalKind::Variable => "a variable",
        LocalKind::Constant => "a constant",
        LocalKind::Parameter => "a parameter",
        LocalKind::SizeIdentifier => "an array size identifier",
        LocalKind::Type => "a type",
        LocalKind::EnumValue => "an enum value",
    }
}
