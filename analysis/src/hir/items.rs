//! The module-level declarations of a file: what each one is, its name and
//! whether it is exported. Each is found in its unit (`syntax::units`), with
//! its ranges relative to the unit's start, so an edit anywhere but in a
//! declaration's name or kind leaves this result equal to the last one.
//! [`item_name_range`] and [`item_range`] give the ranges in the file.

use crate::syntax::{NodeExt, field, kind};
use std::collections::BTreeMap;
use std::ops::Range;

use tree_sitter::Node;

use crate::db::Db;
use crate::input::SourceFile;
use crate::syntax::MdlVersion;
use crate::syntax::units::{Unit, file_unit, file_units, unit_node, unit_starts};

pub use crate::symbol_kinds::ItemKind;

/// One module-level declaration (or enum value).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Item {
    pub kind: ItemKind,
    pub name: String,
    /// The ordinal of the unit (top-level declaration) that declares it.
    pub unit: usize,
    /// The name's range, relative to the unit's start.
    pub name_in_unit: Range<usize>,
    /// For an enum value, its enumerator's range relative to the unit's
    /// start; `None` where the declaration is the whole unit. (A unit's
    /// length is not kept here: it changes with every edit of a body.)
    pub enumerator_in_unit: Option<Range<usize>>,
    pub exported: bool,
    /// For an enum value, the index of its enum in the same module.
    pub parent: Option<usize>,
    /// The versions that see the declaration: from `since` on, before
    /// `until` (section 15.4). The standard modules say so with their
    /// `added_in` and `removed_in` annotations.
    pub since: Option<MdlVersion>,
    pub until: Option<MdlVersion>,
}

impl Item {
    /// Whether a use at offset `at` of unit `unit` comes after the item's
    /// name: module-level declarations are visible from there on.
    pub fn visible_at(&self, unit: usize, at: usize) -> bool {
        self.unit < unit || (self.unit == unit && self.name_in_unit.start <= at)
    }

    pub fn available_in(&self, version: MdlVersion) -> bool {
        self.since.is_none_or(|since| version >= since)
            && self.until.is_none_or(|until| version < until)
    }
}

#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct ModuleItems {
    /// In source order.
    pub items: Vec<Item>,
    /// Indices into `items` by name, in source order.
    by_name: BTreeMap<String, Vec<usize>>,
}

impl ModuleItems {
    fn new(items: Vec<Item>) -> Self {
        let mut by_name: BTreeMap<String, Vec<usize>> = BTreeMap::new();
        for (index, item) in items.iter().enumerate() {
            by_name.entry(item.name.clone()).or_default().push(index);
        }
        ModuleItems { items, by_name }
    }

    /// The items of that name with their indices, in source order.
    pub fn indexed_named<'a>(&'a self, name: &str) -> impl Iterator<Item = (usize, &'a Item)> + 'a {
        self.by_name
            .get(name)
            .into_iter()
            .flatten()
            .map(|&index| (index, &self.items[index]))
    }

    pub fn named<'a>(&'a self, name: &str) -> impl Iterator<Item = &'a Item> + 'a {
        self.indexed_named(name).map(|(_, item)| item)
    }

    /// The values of the enum `index` (the items whose parent it is), with
    /// their indices: they are declared in the enum's own unit.
    pub fn values_of(&self, index: usize) -> impl Iterator<Item = (usize, &Item)> {
        let unit = self.items.get(index).map_or(usize::MAX, |item| item.unit);
        self.of_unit(unit)
            .filter(move |(_, item)| item.parent == Some(index))
    }

    /// The items of unit `unit` with their indices, found by a binary
    /// search: the items are in unit order, and a module may have tens of
    /// thousands of units, each asking for its own.
    pub fn of_unit(&self, unit: usize) -> impl Iterator<Item = (usize, &Item)> {
        let first = self.items.partition_point(|item| item.unit < unit);
        self.items[first..]
            .iter()
            .take_while(move |item| item.unit == unit)
            .enumerate()
            .map(move |(offset, item)| (first + offset, item))
    }
}

#[salsa::tracked(returns(ref))]
pub fn module_items(db: &dyn Db, file: SourceFile) -> ModuleItems {
    let mut items = Vec::new();
    for &unit in file_units(db, file) {
        let first = items.len();
        items.extend(unit_items(db, unit).iter().cloned().map(|mut item| {
            item.unit = *unit.ordinal(db);
            item.parent = item.parent.map(|parent| parent + first);
            item
        }));
    }
    ModuleItems::new(items)
}

/// The declarations of one unit, with parents indexed within the unit.
#[salsa::tracked(returns(ref))]
fn unit_items<'db>(db: &'db dyn Db, unit: Unit<'db>) -> Vec<Item> {
    let mut items = Vec::new();
    if let Some(node) = unit_node(db, unit) {
        lower_item(node, unit.text(db), &mut items);
    }
    items
}

/// The range of an item's name in its file.
pub fn item_name_range(db: &dyn Db, file: SourceFile, index: usize) -> Range<usize> {
    let item = &module_items(db, file).items[index];
    shifted(&item.name_in_unit, unit_start(db, file, item.unit))
}

/// The range of an item's whole declaration in its file.
pub fn item_range(db: &dyn Db, file: SourceFile, index: usize) -> Range<usize> {
    let item = &module_items(db, file).items[index];
    let start = unit_start(db, file, item.unit);
    match &item.enumerator_in_unit {
        Some(range) => shifted(range, start),
        None => {
            let length = file_unit(db, file, item.unit).map_or(0, |unit| unit.text(db).len());
            start..start + length
        }
    }
}

fn unit_start(db: &dyn Db, file: SourceFile, ordinal: usize) -> usize {
    unit_starts(db, file).get(ordinal).copied().unwrap_or(0)
}

fn shifted(range: &Range<usize>, by: usize) -> Range<usize> {
    range.start + by..range.end + by
}

fn lower_item(node: Node, text: &str, items: &mut Vec<Item>) {
    let kind = match node.node_kind() {
        kind::FUNCTION_DECLARATION => ItemKind::Function,
        kind::FUNCTION_VARIANT => ItemKind::Variant,
        kind::STRUCT_DECLARATION => ItemKind::Struct,
        kind::ENUM_DECLARATION => ItemKind::Enum,
        kind::TYPEDEF_DECLARATION => ItemKind::Typedef,
        kind::ANNOTATION_DECLARATION => ItemKind::Annotation,
        kind::STRUCT_CATEGORY_DECLARATION => ItemKind::StructCategory,
        kind::CONSTANT_DECLARATION => {
            let exported = is_exported(node);
            let mut cursor = node.walk();
            for declarator in node.fields(field::DECLARATOR, &mut cursor) {
                push_named(
                    ItemKind::Constant,
                    declarator,
                    node.byte_range(),
                    exported,
                    text,
                    items,
                );
            }
            return;
        }
        _ => return,
    };
    let exported = is_exported(node);
    let index = items.len();
    push_named(kind, node, node.byte_range(), exported, text, items);
    let named = items.len() > index;
    if named && kind == ItemKind::Function {
        items[index].since = version_gate(node, text, "added_in");
        items[index].until = version_gate(node, text, "removed_in");
    }
    if kind == ItemKind::Enum
        && named
        && let Some(body) = node.field(field::BODY)
    {
        let mut cursor = body.walk();
        for value in body
            .named_children(&mut cursor)
            .filter(|n| n.node_kind() == kind::ENUMERATOR)
        {
            let before = items.len();
            push_named(
                ItemKind::EnumValue,
                value,
                value.byte_range(),
                exported,
                text,
                items,
            );
            if items.len() > before {
                items[before].parent = Some(index);
            }
        }
    }
}

fn push_named(
    kind: ItemKind,
    node: Node,
    range: Range<usize>,
    exported: bool,
    text: &str,
    items: &mut Vec<Item>,
) {
    let Some(name) = node.field(field::NAME) else {
        return;
    };
    if name.is_missing() || name.byte_range().is_empty() {
        return;
    }
    items.push(Item {
        kind,
        name: text[name.byte_range()].to_string(),
        unit: 0,
        name_in_unit: name.byte_range(),
        enumerator_in_unit: (kind == ItemKind::EnumValue).then_some(range),
        exported,
        parent: None,
        since: None,
        until: None,
    });
}

/// The version of an `added_in(major, minor)`-like annotation on a
/// function declaration.
fn version_gate(node: Node, text: &str, annotation: &str) -> Option<MdlVersion> {
    let block = node.field(field::ANNOTATIONS)?;
    let mut cursor = block.walk();
    let found = block.named_children(&mut cursor).find(|a| {
        a.field(field::NAME)
            .is_some_and(|name| &text[name.byte_range()] == annotation)
    })?;
    let arguments = found.field(field::ARGUMENTS)?;
    let mut cursor = arguments.walk();
    let numbers: Vec<u32> = arguments
        .named_children(&mut cursor)
        .filter_map(|argument| text[argument.byte_range()].parse().ok())
        .collect();
    match numbers[..] {
        [major, minor] => Some(MdlVersion { major, minor }),
        _ => None,
    }
}

fn is_exported(node: Node) -> bool {
    node.child(0)
        .is_some_and(|first| first.node_kind() == kind::EXPORT_KEYWORD)
}
