//! The semantic model's view of a module, lowered from the syntax tree.

mod items;
pub mod resolve;

pub use items::{Item, ItemKind, ModuleItems, module_items};
