//! The material rules of section 13: which declarations may use the
//! material and distribution function types, the form of a material
//! definition, and let-expression variables (13.8).

use crate::syntax::{NodeExt, field, kind};
use std::collections::HashSet;

use tree_sitter::Node;

use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::hir::SyntaxContext;
use crate::hir::infer::FileTypes;
use crate::hir::resolve::Definition;
use crate::hir::signatures::{describe_type, lower_type, struct_fields};
use crate::input::Workspace;
use crate::types::Type;

/// The material rules of one unit (see `check::unit_diagnostics`).
pub fn check_unit(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    tree: &tree_sitter::Tree,
    types: &FileTypes,
) -> Vec<Diagnostic> {
    let mut checker = Checker {
        db,
        workspace,
        context,
        restricted_values: Vec::new(),
        diagnostics: Vec::new(),
    };
    // The values of restricted types in the file, once: few, and each
    // function body looks up its own among them.
    checker.restricted_values = types
        .expression_types
        .iter()
        .filter(|(_, ty)| is_restricted_candidate(ty))
        .filter_map(|(range, ty)| Some((range.clone(), checker.restricted_part(ty, 0)?)))
        .collect();
    let root = tree.root_node();
    let mut cursor = root.walk();
    for node in root.named_children(&mut cursor) {
        if node.node_kind() == kind::FUNCTION_DECLARATION {
            checker.declaration(node);
        }
        if node.node_kind() == kind::FUNCTION_VARIANT {
            checker.function_variant_lets(node);
        }
    }
    checker.let_assignments(tree);
    checker.diagnostics
}

struct Checker<'db> {
    db: &'db dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'db>,
    /// The expressions of the file whose type is restricted, sorted by
    /// range, with the restricted type's name.
    restricted_values: Vec<(std::ops::Range<usize>, String)>,
    diagnostics: Vec<Diagnostic>,
}

/// Types that may hold a restricted part: the material and df types,
/// structs and arrays (the others never do).
fn is_restricted_candidate(ty: &Type) -> bool {
    !matches!(
        ty,
        Type::Scalar(_)
            | Type::Vector(..)
            | Type::Matrix(..)
            | Type::Color
            | Type::String
            | Type::Enum(_)
            | Type::Texture(_)
            | Type::LightProfile
            | Type::BsdfMeasurement
            | Type::IntensityMode
            | Type::Unknown
    )
}

/// How deep struct fields are followed (recursive structs are an error of
/// their own).
const MAX_NESTING: usize = 16;

impl Checker<'_> {
    fn lower(&self, node: Node) -> Type {
        lower_type(self.db, self.workspace, self.context, node)
    }

    /// The type of section 13's list that `ty` is or holds (13.1: structs,
    /// arrays and typedefs of them are restricted alike), by name.
    fn restricted_part(&self, ty: &Type, depth: usize) -> Option<String> {
        match ty {
            Type::Material
            | Type::MaterialSurface
            | Type::MaterialEmission
            | Type::MaterialVolume
            | Type::MaterialGeometry
            | Type::Bsdf
            | Type::Edf
            | Type::Vdf
            | Type::HairBsdf => Some(describe_type(self.db, ty)),
            Type::Array(element, _) => self.restricted_part(element, depth),
            Type::Struct(item) if depth < MAX_NESTING => {
                struct_fields(self.db, self.workspace, *item)
                    .iter()
                    .find_map(|field| self.restricted_part(&field.ty, depth + 1))
            }
            _ => None,
        }
    }

    fn declaration(&mut self, node: Node) {
        let Some(return_type) = node.field(field::RETURN_TYPE) else {
            return;
        };
        let result = self.lower(return_type);
        if result == Type::Material {
            self.material_definition(node);
        } else {
            self.function(node, return_type, &result);
        }
    }

    /// Section 13.5: parameters of any function parameter type or
    /// `material`, and a body that is an expression.
    fn material_definition(&mut self, node: Node) {
        for (ty_node, ty) in self.parameter_types(node) {
            let allowed = matches!(&ty, Type::Material)
                || matches!(&ty, Type::Array(element, _) if **element == Type::Material);
            if allowed {
                continue;
            }
            if let Some(part) = self.restricted_part(&ty, 0) {
                self.diagnostics.push(Diagnostic::error(
                    "material-parameter-type",
                    ty_node.byte_range(),
                    format!(
                        "a material's parameters cannot be of type `{part}`; of the material types only `material` is allowed (MDL 1.4 sections 13.5, 13.7)"
                    ),
                ));
            }
        }
        if let Some(body) = node.field(field::BODY)
            && body.node_kind() == kind::COMPOUND_STATEMENT
        {
            let name = node
                .field(field::NAME)
                .map_or("", |name| &self.context.text[name.byte_range()]);
            self.diagnostics.push(Diagnostic::error(
                "material-body",
                body.byte_range(),
                format!(
                    "material `{name}` needs `= expression;` instead of a function body: a material definition is an expression of type `material` (MDL 1.4 section 13.5)"
                ),
            ));
        }
    }

    /// Section 13: "user-defined functions shall not have parameters,
    /// return types, or local variables using these types".
    fn function(&mut self, node: Node, return_type: Node, result: &Type) {
        let mut signature_ok = true;
        if let Some(part) = self.restricted_part(result, 0) {
            signature_ok = false;
            self.restricted_in_function(return_type, &part, "return type");
        }
        for (ty_node, ty) in self.parameter_types(node) {
            if let Some(part) = self.restricted_part(&ty, 0) {
                signature_ok = false;
                self.restricted_in_function(ty_node, &part, "parameter");
            }
        }
        let Some(body) = node.field(field::BODY) else {
            return;
        };
        if body.node_kind() != kind::COMPOUND_STATEMENT {
            // Section 12's grammar: a function body is a compound
            // statement; `= expression;` defines materials (13.5) and, in
            // later versions, functions too.
            self.diagnostics.push(Diagnostic::error(
                "newer-syntax",
                body.byte_range(),
                "functions defined by an expression are not part of MDL 1.4, only of later versions: in MDL 1.4 only materials have `= expression;`, so write `{ return ...; }` (MDL 1.4 sections 12, 13.5)",
            ));
        } else {
            self.lets_in_function(body);
        }
        let mut reported = Vec::new();
        let mut declarations = Vec::new();
        crate::syntax::preorder_from(body, |node| {
            if node.node_kind() == kind::VARIABLE_DECLARATION
                || node.node_kind() == kind::CONSTANT_DECLARATION
            {
                declarations.push(node);
            }
            !node.is_error()
        });
        for declaration in declarations {
            let Some(ty_node) = declaration.field(field::TYPE) else {
                continue;
            };
            if let Some(part) = self.restricted_part(&self.lower(ty_node), 0) {
                self.restricted_in_function(ty_node, &part, "variable");
                reported.push(declaration.byte_range());
            }
        }
        if signature_ok {
            self.restricted_values(body, &reported);
        }
    }

    /// Section 12.7: the variables of a function variant's let-expression
    /// "can be of any MDL type permitted for function parameters", which
    /// excludes the material and distribution function types; a material
    /// variant's may be of any type (13.8).
    fn function_variant_lets(&mut self, variant: Node) {
        let is_material = variant
            .field(field::RETURN_TYPE)
            .is_some_and(|ty| self.lower(ty) == Type::Material);
        let Some(body) = variant.field(field::BODY) else {
            return;
        };
        if is_material || body.node_kind() != kind::LET_EXPRESSION {
            return;
        }
        let mut cursor = body.walk();
        let declarations: Vec<Node> = body
            .named_children(&mut cursor)
            .filter(|child| child.node_kind() == kind::VARIABLE_DECLARATION)
            .collect();
        for declaration in declarations {
            let Some(ty_node) = declaration.field(field::TYPE) else {
                continue;
            };
            if let Some(part) = self.restricted_part(&self.lower(ty_node), 0) {
                self.restricted_in_function(ty_node, &part, "let variable of a function variant");
            }
        }
    }

    /// Sections 12.7 and 13.8: let-expressions belong to function variants
    /// and materials.
    fn lets_in_function(&mut self, body: Node) {
        let mut lets = Vec::new();
        crate::syntax::preorder_from(body, |node| {
            if node.node_kind() == kind::LET_EXPRESSION {
                lets.push(node);
                return false;
            }
            !node.is_error()
        });
        for node in lets {
            let keyword = node.child(0).map_or(node.byte_range(), |k| k.byte_range());
            self.diagnostics.push(Diagnostic::error(
                "let-outside-material",
                keyword,
                "a let-expression can only define a material or a function variant, not appear in a function body: declare the variables as locals (MDL 1.4 sections 12.7, 13.8)",
            ));
        }
    }

    fn restricted_in_function(&mut self, at: Node, part: &str, role: &str) {
        self.diagnostics.push(Diagnostic::error(
            "material-type-in-function",
            at.byte_range(),
            format!(
                "a function cannot have a {role} of type `{part}`: only materials and their let-expressions use it (MDL 1.4 section 13)"
            ),
        ));
    }

    /// Values of material or distribution function types computed in a
    /// function body: there is nothing a function may do with them. The
    /// outermost one is reported.
    fn restricted_values(&mut self, body: Node, reported: &[std::ops::Range<usize>]) {
        let first = self
            .restricted_values
            .partition_point(|(range, _)| range.start < body.start_byte());
        let mut found: Vec<(std::ops::Range<usize>, String)> = self.restricted_values[first..]
            .iter()
            .take_while(|(range, _)| range.start < body.end_byte())
            .filter(|(range, _)| range.end <= body.end_byte())
            .filter(|(range, _)| {
                !reported
                    .iter()
                    .any(|r| r.start <= range.start && range.end <= r.end)
            })
            .cloned()
            .collect();
        found.sort_by_key(|(range, _)| (range.start, std::cmp::Reverse(range.end)));
        let mut covered_until = 0;
        for (range, part) in found {
            if range.start < covered_until {
                continue;
            }
            covered_until = range.end;
            self.diagnostics.push(Diagnostic::error(
                "material-type-in-function",
                range,
                format!(
                    "this value is of type `{part}`, which a function cannot use: only materials and their let-expressions do (MDL 1.4 section 13)"
                ),
            ));
        }
    }

    fn parameter_types<'t>(&self, node: Node<'t>) -> Vec<(Node<'t>, Type)> {
        let Some(list) = node.field(field::PARAMETERS) else {
            return Vec::new();
        };
        let mut cursor = list.walk();
        list.named_children(&mut cursor)
            .filter(|n| n.node_kind() == kind::PARAMETER)
            .filter_map(|parameter| parameter.field(field::TYPE))
            .map(|ty| (ty, self.lower(ty)))
            .collect()
    }

    /// Section 13.8: "Variables are read-only".
    fn let_assignments(&mut self, tree: &tree_sitter::Tree) {
        let mut let_variables = HashSet::new();
        let mut assignments = Vec::new();
        crate::syntax::preorder(tree, |node| {
            match node.node_kind() {
                kind::LET_EXPRESSION => {
                    let body = node.field(field::BODY);
                    let mut cursor = node.walk();
                    for declaration in node
                        .named_children(&mut cursor)
                        .filter(|child| Some(*child) != body)
                    {
                        let mut declarators = declaration.walk();
                        for declarator in declaration.fields(field::DECLARATOR, &mut declarators) {
                            if let Some(name) = declarator.field(field::NAME) {
                                let_variables.insert((name.start_byte(), name.end_byte()));
                            }
                        }
                    }
                }
                kind::ASSIGNMENT_EXPRESSION => {
                    if let Some(left) = node.field(field::LEFT) {
                        assignments.push(left);
                    }
                }
                kind::UPDATE_EXPRESSION => {
                    if let Some(argument) = node.field(field::ARGUMENT) {
                        assignments.push(argument);
                    }
                }
                _ => {}
            }
            !node.is_error()
        });
        for target in assignments {
            if let Some(Ok(Definition::Local { name_range, .. })) = self
                .context
                .names
                .reference_at(&target.byte_range())
                .map(|reference| &reference.resolution)
                && let_variables.contains(&(name_range.start, name_range.end))
            {
                let name = &self.context.text[target.byte_range()];
                self.diagnostics.push(
                    Diagnostic::error(
                        "let-variable-assignment",
                        target.byte_range(),
                        format!(
                            "`{name}` is a variable of a let-expression, which is read-only (MDL 1.4 section 13.8)"
                        ),
                    )
                    .with_related(self.context.file, name_range.clone(), "declared here"),
                );
            }
        }
    }
}
