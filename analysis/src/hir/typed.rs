//! The meaning of the body IR: for each expression of a unit's [`Body`],
//! its type, what a name refers to and which declaration a call chose,
//! in side tables indexed by `ExprId`; and the declared type of each
//! parameter and local by the range of its name. This is what a compiler
//! reads: it never looks at syntax or at byte ranges to find out what an
//! expression means.
//!
//! The tables are joined from name resolution (`resolve::unit_names`) and
//! type inference (`infer::unit_types`) of the same unit through the
//! body's source map, so they hold exactly what the checks concluded.

use std::collections::{BTreeMap, HashMap};
use std::ops::Range;

use super::body::{Body, Callee, Expr, ExprId, unit_body};
use super::resolve::{Definition, LocalKind, unit_names};
use crate::db::Db;
use crate::input::Workspace;
use crate::syntax::units::Unit;
use crate::types::{ItemRef, Type};

/// What a name used as a value refers to.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum NameMeaning {
    /// A parameter, local, size identifier or let-bound value of the same
    /// unit, by the range of its declared name (the `name_range` of a
    /// body parameter or declarator).
    Local {
        declaration: Range<usize>,
        kind: LocalKind,
    },
    /// A module-level declaration: a constant, an enum value, a function.
    Item(ItemRef),
    /// A name that did not resolve (reported by the checks).
    Unresolved,
}

/// The meaning of one unit's body IR.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct TypedBody {
    types: Vec<Option<Type>>,
    names: Vec<Option<NameMeaning>>,
    callees: Vec<Option<ItemRef>>,
    declared: BTreeMap<(usize, usize), Type>,
}

impl TypedBody {
    /// The type of an expression; `None` where inference did not reach it
    /// (an error was reported, or it nests too deep).
    pub fn type_of(&self, id: ExprId) -> Option<&Type> {
        self.types.get(index(id))?.as_ref()
    }

    /// What an [`Expr::Name`] refers to.
    pub fn name(&self, id: ExprId) -> Option<&NameMeaning> {
        self.names.get(index(id))?.as_ref()
    }

    /// The function, material or variant an [`Expr::Call`] by name chose
    /// among its overloads (12.4); `None` for constructors of types.
    pub fn callee(&self, id: ExprId) -> Option<ItemRef> {
        *self.callees.get(index(id))?
    }

    /// The declared type of the parameter or local whose name spans
    /// `name_range`.
    pub fn declared_type(&self, name_range: &Range<usize>) -> Option<&Type> {
        self.declared.get(&(name_range.start, name_range.end))
    }
}

fn index(id: ExprId) -> usize {
    id.into_raw().into_u32() as usize
}

/// The meaning of a unit's body IR, offsets the unit's own.
#[salsa::tracked(returns(ref))]
pub fn unit_typed_body<'db>(db: &'db dyn Db, workspace: Workspace, unit: Unit<'db>) -> TypedBody {
    let body = unit_body(db, unit);
    let names = unit_names(db, workspace, unit);
    let types = super::infer::unit_types(db, workspace, unit);
    let count = body.exprs.len();
    let mut typed = TypedBody {
        types: vec![None; count],
        names: vec![None; count],
        callees: vec![None; count],
        declared: types
            .declared_types
            .iter()
            .map(|(range, ty)| ((range.start, range.end), ty.clone()))
            .collect(),
    };
    let callees: HashMap<usize, ItemRef> = types
        .calls
        .iter()
        .map(|call| (call.range.start, call.callee))
        .collect();
    for (id, expr) in body.exprs.iter() {
        let range = body.source_map.expr_range(id);
        typed.types[index(id)] = types.type_of(&range).cloned();
        match expr {
            Expr::Name(_) => {
                let meaning = match names.reference_at(&range).map(|r| &r.resolution) {
                    Some(Ok(Definition::Local { name_range, kind })) => NameMeaning::Local {
                        declaration: name_range.clone(),
                        kind: *kind,
                    },
                    Some(Ok(Definition::Item { file, index })) => NameMeaning::Item(ItemRef {
                        file: *file,
                        index: *index,
                    }),
                    _ => NameMeaning::Unresolved,
                };
                typed.names[index(id)] = Some(meaning);
            }
            // The callee's name starts the call: no other call starts
            // there.
            Expr::Call {
                callee: Callee::Name(_),
                ..
            } => typed.callees[index(id)] = callees.get(&range.start).copied(),
            _ => {}
        }
    }
    typed
}

/// A unit's body IR with its meaning.
pub fn typed_body<'db>(
    db: &'db dyn Db,
    workspace: Workspace,
    unit: Unit<'db>,
) -> (&'db Body, &'db TypedBody) {
    (unit_body(db, unit), unit_typed_body(db, workspace, unit))
}
