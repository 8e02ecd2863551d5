//! Name resolution (sections 4, 10, 11, 12, 15): every name used in a file,
//! bound to the declaration it refers to, by the scoping rules of MDL:
//! module scope, the function body scope that parameters belong to, nested
//! blocks, for-initializers, switch cases (each its own scope), let
//! expressions, and the size identifiers of size-deferred array parameters.
//! Locals and module-level declarations are visible after their
//! declaration only.
//!
//! Names are resolved per unit (`syntax::units`), in the unit's own tree:
//! [`unit_names`] reads no other unit's text, so an edit elsewhere in the
//! file leaves it valid. [`file_names`] joins the units' results with
//! offsets in the file.

use crate::syntax::{NodeExt, field, kind};
use std::ops::Range;

use tree_sitter::Node;

use super::{ItemKind, module_items};
use crate::db::Db;
use crate::input::{SourceFile, Workspace};
use crate::modules::{Import, ModuleRef, import_brings, module_exports, module_imports};
use crate::syntax::units::{Unit, unit_tree, units_with_starts};

pub use crate::symbol_kinds::LocalKind;

/// A name looked up through one import.
enum Imported {
    Found(Definition),
    /// The import's module is missing (reported at the import) or not all
    /// of its declarations are known: the name may be there.
    MaybeUnseen,
    Absent,
}

/// The declaration a name refers to.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Definition {
    /// A local of this file, by the range of its name.
    Local {
        name_range: Range<usize>,
        kind: LocalKind,
    },
    /// A module-level declaration, of this file or an imported one.
    Item { file: SourceFile, index: usize },
    /// Imported from a module whose declarations are not known here (a
    /// standard module); resolution trusts the import.
    External,
}

/// Why a name did not resolve.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Unresolved {
    /// No declaration of that name is visible.
    Unknown,
    /// The module declares it, but further down: its item index.
    DeclaredLater { index: usize },
    /// `m::x` where no import has the qualifier `m`.
    ModuleNotImported { qualifier: String },
    /// `m::x` where `m` exports `x` but no import of `m` brings it in.
    NotImportedFrom { qualifier: String },
    /// `m::x` where `m` exports nothing of that name.
    NotInModule { qualifier: String },
}

/// Where a name is used and what it is: a value, a type, an annotation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum UseKind {
    Value,
    Type,
    Annotation,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Reference {
    /// The whole name as written, `df::x` included.
    pub range: Range<usize>,
    pub name: String,
    pub use_kind: UseKind,
    pub resolution: Result<Definition, Unresolved>,
}

/// A local declared in the file and whether anything refers to it.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct LocalDeclaration {
    pub name: String,
    pub name_range: Range<usize>,
    pub kind: LocalKind,
    pub used: bool,
    /// Carries `anno::unused()`, or is a parameter of a declaration without
    /// a body: no unused warning.
    pub exempt_from_unused: bool,
    /// For a size identifier, the parameter whose type binds it: using the
    /// size uses the parameter.
    pub owner: Option<usize>,
    /// The range of the scope the local belongs to: it is visible there,
    /// after its declaration.
    pub scope: Range<usize>,
}

#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct FileNames {
    /// Sorted by range.
    pub references: Vec<Reference>,
    pub locals: Vec<LocalDeclaration>,
    /// Locals declared twice in one scope: (the second, the first) by
    /// index into `locals`. Parameters and the top of the function body
    /// share a scope (section 12).
    pub redeclared_locals: Vec<(usize, usize)>,
}

/// The names of a whole file, with offsets in the file.
#[salsa::tracked(returns(ref))]
pub fn file_names(db: &dyn Db, workspace: Workspace, file: SourceFile) -> FileNames {
    let mut names = FileNames::default();
    for (unit, start) in units_with_starts(db, file) {
        names.append_shifted(unit_names(db, workspace, unit), start);
    }
    names
}

/// The names of one unit, with offsets relative to the unit's start.
#[salsa::tracked(returns(ref))]
pub fn unit_names<'db>(db: &'db dyn Db, workspace: Workspace, unit: Unit<'db>) -> FileNames {
    let file = *unit.file(db);
    let mut resolver = Resolver {
        db,
        workspace,
        file,
        unit: *unit.ordinal(db),
        text: unit.text(db),
        imports: module_imports(db, workspace, file),
        scopes: Vec::new(),
        names: FileNames::default(),
    };
    resolver.walk(unit_tree(db, unit).tree.root_node(), 0);
    let mut names = resolver.names;
    names
        .references
        .sort_by_key(|reference| (reference.range.start, reference.range.end));
    names
}

impl FileNames {
    /// Adds the names of a unit that starts at `start`.
    fn append_shifted(&mut self, unit: &FileNames, start: usize) {
        let shift = |range: &Range<usize>| range.start + start..range.end + start;
        let first_local = self.locals.len();
        self.references
            .extend(unit.references.iter().map(|reference| Reference {
                range: shift(&reference.range),
                resolution: match &reference.resolution {
                    Ok(Definition::Local { name_range, kind }) => Ok(Definition::Local {
                        name_range: shift(name_range),
                        kind: *kind,
                    }),
                    other => other.clone(),
                },
                ..reference.clone()
            }));
        self.locals
            .extend(unit.locals.iter().map(|local| LocalDeclaration {
                name_range: shift(&local.name_range),
                scope: shift(&local.scope),
                owner: local.owner.map(|owner| owner + first_local),
                ..local.clone()
            }));
        self.redeclared_locals.extend(
            unit.redeclared_locals
                .iter()
                .map(|(second, first)| (second + first_local, first + first_local)),
        );
    }

    /// The reference whose name covers exactly `range`.
    pub fn reference_at(&self, range: &Range<usize>) -> Option<&Reference> {
        let key = (range.start, range.end);
        self.references
            .binary_search_by_key(&key, |reference| {
                (reference.range.start, reference.range.end)
            })
            .ok()
            .map(|index| &self.references[index])
    }
}

/// Deeper nesting than this is not resolved (it would only come from
/// generated or hostile input, and recursion must not overflow the stack).
const MAX_DEPTH: usize = 1000;

struct Scope {
    /// The range of the syntax that owns the scope.
    range: Range<usize>,
    /// Indices into `FileNames::locals`.
    locals: Vec<usize>,
}

struct Resolver<'db> {
    db: &'db dyn Db,
    workspace: Workspace,
    file: SourceFile,
    /// The ordinal of the unit resolved; `text` and offsets are its own.
    unit: usize,
    text: &'db str,
    imports: &'db [Import],
    scopes: Vec<Scope>,
    names: FileNames,
}

impl Resolver<'_> {
    fn walk(&mut self, node: Node, depth: usize) {
        if depth > MAX_DEPTH {
            return;
        }
        match node.node_kind() {
            kind::FUNCTION_DECLARATION | kind::FUNCTION_VARIANT => self.function(node, depth),
            kind::COMPOUND_STATEMENT | kind::SWITCH_CASE | kind::DEFAULT_CASE => {
                self.scoped(node, depth, |this, node, depth| this.children(node, depth))
            }
            kind::FOR_STATEMENT => {
                self.scoped(node, depth, |this, node, depth| this.children(node, depth))
            }
            kind::LET_EXPRESSION => {
                self.scoped(node, depth, |this, node, depth| this.children(node, depth))
            }
            kind::VARIABLE_DECLARATION | kind::CONSTANT_DECLARATION => {
                self.declaration(node, depth)
            }
            kind::STRUCT_DECLARATION | kind::ENUM_DECLARATION | kind::TYPEDEF_DECLARATION
                if !self.scopes.is_empty() =>
            {
                self.local_type(node, depth)
            }
            kind::STRUCT_DECLARATION | kind::ENUM_DECLARATION | kind::TYPEDEF_DECLARATION => {
                self.children_except_names(node, depth)
            }
            kind::DEFERRED_SIZE => {}
            kind::IDENTIFIER | kind::RESERVED_IDENTIFIER => self.reference(node, UseKind::Value),
            kind::QUALIFIED_NAME => self.reference(node, UseKind::Value),
            kind::TYPE_IDENTIFIER | kind::QUALIFIED_TYPE => self.reference(node, UseKind::Type),
            kind::ANNOTATION => {
                if let Some(name) = node.field(field::NAME) {
                    self.reference(name, UseKind::Annotation);
                }
                if let Some(arguments) = node.field(field::ARGUMENTS) {
                    self.walk(arguments, depth + 1);
                }
            }
            kind::MEMBER_EXPRESSION => {
                if let Some(object) = node.field(field::OBJECT) {
                    self.walk(object, depth + 1);
                }
            }
            kind::NAMED_ARGUMENT => {
                if let Some(value) = node.field(field::VALUE) {
                    self.walk(value, depth + 1);
                }
            }
            // Names in these are declarations or module paths, not uses.
            kind::IMPORT_DECLARATION
            | kind::USING_DECLARATION
            | kind::VERSION_DECLARATION
            | kind::ENUMERATOR
            | kind::ANNOTATION_DECLARATION
            | kind::STRUCT_CATEGORY_DECLARATION => {
                if node.node_kind() == kind::ENUMERATOR {
                    for field in [field::VALUE, field::ANNOTATIONS] {
                        if let Some(child) = node.field(field) {
                            self.walk(child, depth + 1);
                        }
                    }
                }
                if node.node_kind() == kind::ANNOTATION_DECLARATION
                    && let Some(parameters) = node.field(field::PARAMETERS)
                {
                    self.scoped(parameters, depth, |this, parameters, depth| {
                        this.parameters(parameters, depth, true)
                    });
                }
            }
            _ if node.is_error() => {}
            _ => self.children(node, depth),
        }
    }

    fn children(&mut self, node: Node, depth: usize) {
        let mut cursor = node.walk();
        let children: Vec<Node> = node.named_children(&mut cursor).collect();
        for child in children {
            self.walk(child, depth + 1);
        }
    }

    fn scoped(&mut self, node: Node, depth: usize, inside: impl FnOnce(&mut Self, Node, usize)) {
        self.scopes.push(Scope {
            range: node.byte_range(),
            locals: Vec::new(),
        });
        inside(self, node, depth);
        self.scopes.pop();
    }

    /// Section 12: parameters belong to the body's scope; size identifiers
    /// are visible in the return type, the parameters and the body.
    fn function(&mut self, node: Node, depth: usize) {
        self.scopes.push(Scope {
            range: node.byte_range(),
            locals: Vec::new(),
        });
        if let Some(parameters) = node.field(field::PARAMETERS) {
            let mut cursor = parameters.walk();
            let deferred: Vec<Node> = parameters
                .named_children(&mut cursor)
                .filter_map(|parameter| parameter.field(field::TYPE))
                .filter_map(|ty| find_deferred_size(ty))
                .collect();
            for size in deferred {
                if let Some(name) = size.field(field::NAME) {
                    self.declare(name, LocalKind::SizeIdentifier, true);
                }
            }
        }
        let children = crate::syntax::children_with_fields(node);
        for (field, child) in children {
            match field {
                Some("name") => {}
                Some("parameters") => {
                    let has_body = node.field(field::BODY).is_some();
                    self.parameters(child, depth + 1, !has_body)
                }
                Some("body") if child.node_kind() == kind::COMPOUND_STATEMENT => {
                    // The body's own braces do not open a second scope.
                    self.children(child, depth + 1);
                }
                _ if child.is_named() => self.walk(child, depth + 1),
                _ => {}
            }
        }
        self.scopes.pop();
    }

    fn parameters(&mut self, parameters: Node, depth: usize, without_body: bool) {
        let mut cursor = parameters.walk();
        let list: Vec<Node> = parameters
            .named_children(&mut cursor)
            .filter(|n| n.node_kind() == kind::PARAMETER)
            .collect();
        for parameter in list {
            for field in [
                field::TYPE,
                field::DEFAULT,
                field::ARGUMENTS,
                field::ANNOTATIONS,
            ] {
                if let Some(child) = parameter.field(field) {
                    self.walk(child, depth + 1);
                }
            }
            if let Some(name) = parameter.field(field::NAME) {
                let exempt = without_body || has_unused_annotation(parameter, self.text);
                let Some(parameter_index) = self.declare(name, LocalKind::Parameter, exempt) else {
                    continue;
                };
                let size_name = parameter
                    .field(field::TYPE)
                    .and_then(find_deferred_size)
                    .and_then(|size| size.field(field::NAME));
                if let Some(size_name) = size_name
                    && let Some(size) = self
                        .names
                        .locals
                        .iter_mut()
                        .rev()
                        .find(|local| local.name_range == size_name.byte_range())
                {
                    size.owner = Some(parameter_index);
                }
            }
        }
    }

    /// `T a = 1, b = a;`: each declarator is visible after itself.
    fn declaration(&mut self, node: Node, depth: usize) {
        if self.scopes.is_empty() {
            // Module-level constants and (forbidden) variables are items.
            self.children_except_names(node, depth);
            return;
        }
        let kind = if node.node_kind() == kind::CONSTANT_DECLARATION {
            LocalKind::Constant
        } else {
            LocalKind::Variable
        };
        if let Some(ty) = node.field(field::TYPE) {
            self.walk(ty, depth + 1);
        }
        let mut cursor = node.walk();
        let declarators: Vec<Node> = node.fields(field::DECLARATOR, &mut cursor).collect();
        for declarator in declarators {
            for field in [field::VALUE, field::ARGUMENTS, field::ANNOTATIONS] {
                if let Some(child) = declarator.field(field) {
                    self.walk(child, depth + 1);
                }
            }
            if let Some(name) = declarator.field(field::NAME) {
                let marked = has_unused_annotation(declarator, self.text);
                self.declare(name, kind, marked);
            }
        }
    }

    fn local_type(&mut self, node: Node, depth: usize) {
        self.children_except_names(node, depth);
        if let Some(name) = node.field(field::NAME) {
            self.declare(name, LocalKind::Type, true);
        }
        if node.node_kind() == kind::ENUM_DECLARATION
            && let Some(body) = node.field(field::BODY)
        {
            let mut cursor = body.walk();
            let values: Vec<Node> = body
                .named_children(&mut cursor)
                .filter(|n| n.node_kind() == kind::ENUMERATOR)
                .collect();
            for value in values {
                if let Some(name) = value.field(field::NAME) {
                    self.declare(name, LocalKind::EnumValue, true);
                }
            }
        }
    }

    /// Walks the named children of a declaration, skipping its `name`.
    fn children_except_names(&mut self, node: Node, depth: usize) {
        let children = crate::syntax::children_with_fields(node);
        for (field, child) in children {
            match (field, child.node_kind()) {
                (Some("name"), _) => {}
                (_, "field_declaration_list") => {
                    let mut fields_cursor = child.walk();
                    let fields: Vec<Node> = child.named_children(&mut fields_cursor).collect();
                    for field in fields {
                        self.children_except_names(field, depth + 1);
                    }
                }
                (_, "enumerator_list") => self.walk_enumerators(child, depth + 1),
                (_, "variable_declarator" | "constant_declarator") => {
                    self.children_except_names(child, depth + 1)
                }
                _ if child.is_named() => self.walk(child, depth + 1),
                _ => {}
            }
        }
    }

    fn walk_enumerators(&mut self, list: Node, depth: usize) {
        let mut cursor = list.walk();
        let values: Vec<Node> = list.named_children(&mut cursor).collect();
        for value in values {
            self.walk(value, depth + 1);
        }
    }

    /// Declares a local in the innermost scope; `None` for a missing name.
    fn declare(&mut self, name: Node, kind: LocalKind, exempt_from_unused: bool) -> Option<usize> {
        if name.is_missing() || name.byte_range().is_empty() {
            return None;
        }
        let index = self.names.locals.len();
        self.names.locals.push(LocalDeclaration {
            name: self.text[name.byte_range()].to_string(),
            name_range: name.byte_range(),
            kind,
            used: false,
            exempt_from_unused,
            owner: None,
            scope: self.scopes.last().map_or(0..0, |scope| scope.range.clone()),
        });
        if let Some(scope) = self.scopes.last_mut() {
            let name = &self.names.locals[index].name;
            if let Some(&first) = scope
                .locals
                .iter()
                .find(|&&other| self.names.locals[other].name == *name)
            {
                self.names.redeclared_locals.push((index, first));
            }
            scope.locals.push(index);
        }
        Some(index)
    }

    fn reference(&mut self, node: Node, use_kind: UseKind) {
        if node.has_error() || node.byte_range().is_empty() {
            return;
        }
        let range = node.byte_range();
        let name = self.text[range.clone()].to_string();
        let resolution = match node.node_kind() {
            kind::QUALIFIED_NAME | kind::QUALIFIED_TYPE => self.resolve_qualified(node),
            _ => self.resolve_unqualified(&name, range.start),
        };
        self.names.references.push(Reference {
            range,
            name,
            use_kind,
            resolution,
        });
    }

    fn resolve_unqualified(&mut self, name: &str, at: usize) -> Result<Definition, Unresolved> {
        for scope in self.scopes.iter().rev() {
            if let Some(&index) = scope
                .locals
                .iter()
                .rev()
                .find(|&&index| self.names.locals[index].name == name)
            {
                let local = &mut self.names.locals[index];
                local.used = true;
                let definition = Definition::Local {
                    name_range: local.name_range.clone(),
                    kind: local.kind,
                };
                if let Some(owner) = local.owner {
                    self.names.locals[owner].used = true;
                }
                return Ok(definition);
            }
        }
        let items = module_items(self.db, self.file);
        let mut declared_later = None;
        for (index, item) in items.indexed_named(name) {
            if item.visible_at(self.unit, at) {
                return Ok(Definition::Item {
                    file: self.file,
                    index,
                });
            }
            declared_later.get_or_insert(index);
        }
        let mut trusted = false;
        for import in self.imports.iter().filter(|import| import.unqualified) {
            if !import_brings(self.db, self.workspace, import, name) {
                continue;
            }
            match self.imported_declaration(import, name) {
                Imported::Found(definition) => return Ok(definition),
                Imported::MaybeUnseen => trusted = true,
                Imported::Absent => {}
            }
        }
        if trusted {
            return Ok(Definition::External);
        }
        Err(match declared_later {
            Some(index) => Unresolved::DeclaredLater { index },
            None => Unresolved::Unknown,
        })
    }

    /// What an import that brings `name` gives for it.
    fn imported_declaration(&self, import: &Import, name: &str) -> Imported {
        let Ok(ModuleRef::File(target)) = import.target else {
            return Imported::MaybeUnseen;
        };
        let exports = module_exports(self.db, self.workspace, target);
        match exports
            .names
            .get(name)
            .and_then(|declarations| declarations.first())
        {
            Some(first) => Imported::Found(Definition::Item {
                file: first.origin,
                index: first.item,
            }),
            None if !exports.complete => Imported::MaybeUnseen,
            None => Imported::Absent,
        }
    }

    /// `m::x`, `::m::x`, `p::m::x`: `x` imported through an import whose
    /// package path (without `::`, `.` or `..`) is `m` (section 15.1).
    fn resolve_qualified(&mut self, node: Node) -> Result<Definition, Unresolved> {
        let Some(name_node) = node.field(field::NAME) else {
            return Err(Unresolved::Unknown);
        };
        let name = &self.text[name_node.byte_range()];
        let mut cursor = node.walk();
        let qualifier: Vec<&str> = node
            .fields(field::MODULE, &mut cursor)
            .map(|module| self.text[module.byte_range()].trim_matches('\''))
            .collect();
        let qualifier = qualifier.join("::");
        if qualifier.is_empty() {
            // `::x`: a declaration of the global scope of this module.
            return self.resolve_unqualified(name, node.start_byte());
        }
        let mut module_imported = false;
        let mut exported = false;
        let mut trusted = false;
        for import in self
            .imports
            .iter()
            .filter(|import| import.path.qualifier() == qualifier)
        {
            module_imported = true;
            if let Ok(ModuleRef::File(target)) = import.target {
                let exports = module_exports(self.db, self.workspace, target);
                exported |= !exports.complete || exports.names.contains_key(name);
            }
            if !import_brings(self.db, self.workspace, import, name) {
                continue;
            }
            match self.imported_declaration(import, name) {
                Imported::Found(definition) => return Ok(definition),
                Imported::MaybeUnseen => trusted = true,
                Imported::Absent => {}
            }
        }
        if trusted {
            return Ok(Definition::External);
        }
        let own_name = crate::modules::file_location(self.db, self.workspace, self.file)
            .map(|location| location.module_name().trim_start_matches("::").to_string());
        if own_name.as_deref() == Some(qualifier.as_str()) {
            return self.resolve_unqualified(name, node.start_byte());
        }
        Err(if module_imported && exported {
            Unresolved::NotImportedFrom { qualifier }
        } else if module_imported {
            Unresolved::NotInModule { qualifier }
        } else {
            Unresolved::ModuleNotImported { qualifier }
        })
    }
}

/// The `<n>` of a size-deferred array type, if the type is one.
fn find_deferred_size(ty: Node) -> Option<Node> {
    match ty.node_kind() {
        kind::ARRAY_TYPE => ty
            .field(field::SIZE)
            .filter(|size| size.node_kind() == kind::DEFERRED_SIZE),
        kind::FREQUENCY_QUALIFIED_TYPE => ty.field(field::TYPE).and_then(find_deferred_size),
        _ => None,
    }
}

/// Whether a declarator or parameter carries `anno::unused(...)`.
fn has_unused_annotation(node: Node, text: &str) -> bool {
    let Some(block) = node.field(field::ANNOTATIONS) else {
        return false;
    };
    let mut cursor = block.walk();
    block.named_children(&mut cursor).any(|annotation| {
        annotation
            .field(field::NAME)
            .is_some_and(|name| text[name.byte_range()].ends_with("unused"))
    })
}

/// Whether the kind of module item is a type.
pub fn is_type_item(kind: ItemKind) -> bool {
    matches!(kind, ItemKind::Struct | ItemKind::Enum | ItemKind::Typedef)
}
