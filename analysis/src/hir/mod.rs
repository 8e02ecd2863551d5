//! The semantic model's view of a module, lowered from the syntax tree.

pub mod const_eval;
pub mod constant;
pub mod infer;
mod items;
pub mod resolve;
pub mod signatures;

pub use items::{Item, ItemKind, ModuleItems, module_items};
