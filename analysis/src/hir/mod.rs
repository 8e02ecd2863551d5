//! The semantic model's view of a module, lowered from the syntax tree.

pub mod annotations;
pub mod body;
pub mod const_eval;
pub mod constant;
mod context;
pub mod enable_if;
pub mod infer;
mod items;
pub mod resolve;
pub mod scope;
pub mod signatures;
pub mod typed;
pub mod uniformity;

pub use context::{SyntaxContext, item_name_syntax, item_syntax, located_unit_diagnostics};
pub use items::{Item, ItemKind, ModuleItems, item_name_range, item_range, module_items};
