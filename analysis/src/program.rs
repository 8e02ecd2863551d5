//! The semantic model as a compiler reads it: the module-level
//! declarations of a module, each declaration's body IR with its meaning
//! (`hir::typed`), the values of constants and enum values, and which
//! standard module a declaration belongs to. A [`Program`] borrows the
//! host's database; it is a view, with no state of its own.

use crate::db::RootDatabase;
use crate::hir::body::Body;
use crate::hir::const_eval::ConstValue;
use crate::hir::typed::{TypedBody, typed_body};
use crate::hir::{Item, module_items};
use crate::input::{SourceFile, Workspace};
use crate::modules::{StdModule, file_location, standard_module};
use crate::syntax::units::file_unit;
use crate::types::{ItemRef, Type};

pub use crate::check::{ResolvedTile, ResolvedTileset};
pub use crate::modules::StdModule as StandardModule;

#[derive(Clone, Copy)]
pub struct Program<'a> {
    pub(crate) db: &'a RootDatabase,
    pub(crate) workspace: Workspace,
}

/// One module-level declaration with its body IR and the IR's meaning.
pub struct ItemBody<'a> {
    pub item: ItemRef,
    pub declaration: &'a Item,
    pub body: &'a Body,
    pub typed: &'a TypedBody,
}

impl<'a> Program<'a> {
    /// The module-level declarations of a file, by index (an
    /// [`ItemRef`]'s `index`).
    pub fn items(&self, file: SourceFile) -> &'a [Item] {
        &module_items(self.db, file).items
    }

    /// The declaration `item` with its unit's body IR. An enum value's
    /// body is its enum's.
    pub fn item_body(&self, item: ItemRef) -> Option<ItemBody<'a>> {
        let declaration = self.items(item.file).get(item.index)?;
        let unit = file_unit(self.db, item.file, declaration.unit)?;
        let (body, typed) = typed_body(self.db, self.workspace, unit);
        Some(ItemBody {
            item,
            declaration,
            body,
            typed,
        })
    }

    /// The `anno::enable_if` conditions of a declaration's parameters
    /// (18), lowered to plain data a host evaluates again as values change.
    pub fn enable_if_conditions(
        &self,
        item: ItemRef,
    ) -> Vec<crate::hir::enable_if::LoweredCondition> {
        crate::hir::enable_if::lowered_item_conditions(self.db, self.workspace, item)
    }

    /// The value of a module-level constant or enum value (6.5, 9).
    pub fn item_value(&self, item: ItemRef) -> Option<ConstValue> {
        crate::hir::const_eval::item_value(self.db, self.workspace, item.file, item.index)
    }

    /// What a function, material or variant returns (a material's is
    /// `Type::Material`).
    pub fn result_type(&self, item: ItemRef) -> Option<Type> {
        crate::hir::signatures::function_signature(self.db, self.workspace, item)
            .map(|signature| signature.result)
    }

    /// The type a struct, enum or typedef declaration denotes.
    pub fn item_type(&self, item: ItemRef) -> Type {
        crate::hir::signatures::item_type(self.db, self.workspace, item)
    }

    /// A struct's fields in order, with their types (section 8).
    pub fn struct_fields(&self, item: ItemRef) -> Vec<(String, Type)> {
        crate::hir::signatures::struct_fields(self.db, self.workspace, item)
            .iter()
            .map(|field| (field.name.clone(), field.ty.clone()))
            .collect()
    }

    /// The tiles of a uv-tileset path written in `file` (2.3): the search
    /// root and each tile's (u, v) index with its file's canonical path;
    /// `None` where no file matches or two map to one tile. With `frame`,
    /// a sequence marker (`<##>`, MDL 1.7) matches that frame.
    pub fn resolve_tileset(
        &self,
        file: SourceFile,
        path: &str,
        frame: Option<u32>,
    ) -> Option<ResolvedTileset> {
        crate::check::resolve_tileset(self.db, self.workspace, file, path, frame)
    }

    /// Where a resource path written in `file` resolves (section 2.2):
    /// the search root's index and the canonical path (`/a/b/t.png`).
    pub fn resolve_resource(&self, file: SourceFile, path: &str) -> Option<(usize, String)> {
        crate::check::resolve_resource(self.db, self.workspace, file, path)
    }

    /// The standard module a file is (section 16), if it is one.
    pub fn standard_module(&self, file: SourceFile) -> Option<StdModule> {
        standard_module(self.db, self.workspace, file)
    }

    /// `::a::b` for the module of a file on a search root.
    pub fn module_name(&self, file: SourceFile) -> Option<String> {
        Some(file_location(self.db, self.workspace, file)?.module_name())
    }

    /// A type as MDL writes it, for messages.
    pub fn describe_type(&self, ty: &Type) -> String {
        crate::hir::signatures::describe_type(self.db, ty)
    }

    /// The text of a file, for messages that quote it.
    pub fn file_text(&self, file: SourceFile) -> &'a str {
        file.text(self.db)
    }

    /// Where the unit of a declaration starts in its file: body offsets
    /// are relative to it.
    pub fn unit_start(&self, item: ItemRef) -> Option<usize> {
        let declaration = self.items(item.file).get(item.index)?;
        crate::syntax::units::unit_starts(self.db, item.file)
            .get(declaration.unit)
            .copied()
    }
}
