//! The body IR: every expression and statement of one unit (a top-level
//! declaration), lowered once from its syntax tree into arenas, with a
//! source map both ways. What the unit holds besides its body (parameter
//! defaults, annotation arguments, array sizes, field defaults, enum
//! values, constant initializers) is lowered into the same arenas, so a
//! unit has one `Body`.
//!
//! The IR is syntax with its shape made explicit and nothing else: names
//! are paths as written, types are written types. Meaning (what a name
//! resolves to, types, uniformity, constant values) is computed over the
//! IR by later queries and kept in side tables indexed by `ExprId`.
//!
//! Lowering is the salsa query [`unit_body`]: an edit inside one function
//! body lowers that unit again and no other. Offsets are the unit's own,
//! like every per-unit result (`syntax::units`).

mod lower;
mod pretty;

use std::ops::Range;

use la_arena::{Arena, Idx};

use crate::db::Db;
use crate::syntax::units::{Unit, unit_tree};
use crate::types::{BinaryOperator, UnaryOperator};

pub use lower::MAX_DEPTH;

pub type ExprId = Idx<Expr>;
pub type StmtId = Idx<Stmt>;

/// A name as written: `x`, `df::diffuse_reflection_bsdf`, `::base::f`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Path {
    /// Written with a leading `::`.
    pub absolute: bool,
    /// The qualifiers and the name, in order; `.` and `..` qualifiers of
    /// newer versions are kept as written.
    pub segments: Vec<String>,
}

impl Path {
    pub fn name(&self) -> &str {
        self.segments.last().map_or("", String::as_str)
    }
}

impl std::fmt::Display for Path {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.absolute {
            f.write_str("::")?;
        }
        f.write_str(&self.segments.join("::"))
    }
}

/// A type as written (sections 6 and 7).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum TypeRef {
    /// `float3`, `material`, `texture_2d`, ...
    Builtin(String),
    /// `auto` (MDL 1.6 and later).
    Auto,
    /// A struct, enum or typedef name.
    Named(Path),
    Array {
        element: Box<TypeRef>,
        size: ArraySizeRef,
    },
    /// `uniform T` or `varying T`.
    Qualified { uniform: bool, ty: Box<TypeRef> },
    /// A type the parser could not read.
    Missing,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum ArraySizeRef {
    /// `T[3]`, `T[N]`: a constant expression.
    Expr(ExprId),
    /// `T[<n>]`: binds the size identifier `n`.
    Deferred(String),
    /// `T[]` (array constructors) or `T[n]` after a `T[<n>]`: `n` is an
    /// expression then, so this is `T[]` alone.
    Unsized,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Literal {
    Bool(bool),
    /// As written: decimal or hexadecimal.
    Int(String),
    /// As written, suffix included.
    Float(String),
    /// The value, escapes resolved and concatenated pieces joined.
    String(String),
    /// `intensity_radiant_exitance` or `intensity_power`.
    IntensityMode(String),
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Argument {
    /// For `name: value`.
    pub name: Option<String>,
    pub value: ExprId,
}

/// What a call calls.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Callee {
    /// A function, material, struct, enum or typedef by name.
    Name(Path),
    /// A built-in or array type: `float3(...)`, `color[](...)`.
    Type(TypeRef),
    /// `operator+(a, b)` (MDL 1.10).
    Operator(String),
    /// Anything else (`(f)(x)`): an error for the type check.
    Expr(ExprId),
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Expr {
    /// An operand that is absent or unreadable; its error is reported.
    Missing,
    Literal(Literal),
    Name(Path),
    Call {
        callee: Callee,
        arguments: Vec<Argument>,
    },
    Member {
        object: ExprId,
        member: String,
    },
    Index {
        object: ExprId,
        index: ExprId,
    },
    Unary {
        op: UnaryOperator,
        operand: ExprId,
    },
    /// `++x`, `x--`.
    Update {
        increment: bool,
        prefix: bool,
        operand: ExprId,
    },
    Binary {
        op: BinaryOperator,
        left: ExprId,
        right: ExprId,
    },
    /// `target = value`, or `target op= value` with `op`.
    Assign {
        op: Option<BinaryOperator>,
        target: ExprId,
        value: ExprId,
    },
    Conditional {
        condition: ExprId,
        then: ExprId,
        otherwise: ExprId,
    },
    /// `left, right`.
    Sequence {
        left: ExprId,
        right: ExprId,
    },
    /// `let { declarations } in body`: each declaration is a
    /// [`Stmt::Variables`].
    Let {
        declarations: Vec<StmtId>,
        body: ExprId,
    },
    /// `cast<T>(value)` (MDL 1.6 and later).
    Cast {
        to: TypeRef,
        value: ExprId,
    },
}

/// How a declared variable or constant gets its value.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Initializer {
    None,
    /// `T x = value`.
    Value(ExprId),
    /// `T x(arguments)`, the constructor form (6.2).
    Arguments(Vec<Argument>),
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Declarator {
    pub name: String,
    pub name_range: Range<usize>,
    pub initializer: Initializer,
    pub annotations: Vec<AnnotationUse>,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct SwitchCase {
    /// `None` for `default:`.
    pub value: Option<ExprId>,
    pub body: Vec<StmtId>,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Stmt {
    /// A statement the parser could not read.
    Missing,
    /// `e;`, or `;` alone.
    Expr(Option<ExprId>),
    /// Variables or (with `constant`) constants of one type.
    Variables {
        constant: bool,
        ty: TypeRef,
        declarators: Vec<Declarator>,
    },
    /// A struct, enum or typedef declared inside a body (section 11).
    LocalType,
    Block(Vec<StmtId>),
    If {
        condition: ExprId,
        then: StmtId,
        otherwise: Option<StmtId>,
    },
    Switch {
        condition: ExprId,
        cases: Vec<SwitchCase>,
    },
    While {
        condition: ExprId,
        body: StmtId,
    },
    DoWhile {
        body: StmtId,
        condition: ExprId,
    },
    For {
        initializer: Option<StmtId>,
        condition: Option<ExprId>,
        update: Option<ExprId>,
        body: StmtId,
    },
    Break,
    Continue,
    Return(Option<ExprId>),
}

/// `[[ name(arguments) ]]`: one annotation of a block.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct AnnotationUse {
    pub name: Path,
    pub name_range: Range<usize>,
    pub arguments: Vec<Argument>,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Parameter {
    pub ty: TypeRef,
    pub name: String,
    pub name_range: Range<usize>,
    pub default: Initializer,
    pub annotations: Vec<AnnotationUse>,
}

/// A function's or material's body: statements, or an expression (a
/// material body, a function variant's call, a let-expression).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum BodyRoot {
    Block(StmtId),
    Expr(ExprId),
}

/// Where each of the unit's expressions belongs: the roots of its trees.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct BodyRoots {
    /// The declaration's annotations (after the parameters, on the return
    /// type, on a struct or an enum, on the module).
    pub annotations: Vec<AnnotationUse>,
    pub return_type: Option<TypeRef>,
    pub parameters: Vec<Parameter>,
    pub body: Option<BodyRoot>,
    /// A struct's fields: name, type, default and annotations.
    pub fields: Vec<Parameter>,
    /// An enum's values and what each is set to.
    pub enumerators: Vec<Declarator>,
    /// A module-level constant (or variable) declaration, as a statement.
    pub declaration: Option<StmtId>,
    /// The written type of a typedef.
    pub typedef: Option<TypeRef>,
}

/// Ranges in the unit's text, both ways. A parenthesized expression maps
/// to the expression inside; its range maps to that expression too.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct BodySourceMap {
    expr_ranges: Vec<Range<usize>>,
    stmt_ranges: Vec<Range<usize>>,
    /// Sorted by (start, end); the outermost expression of a range first.
    by_range: Vec<(Range<usize>, ExprId)>,
}

impl BodySourceMap {
    /// The range of the syntax an expression was lowered from.
    pub fn expr_range(&self, id: ExprId) -> Range<usize> {
        self.expr_ranges[id.into_raw().into_u32() as usize].clone()
    }

    pub fn stmt_range(&self, id: StmtId) -> Range<usize> {
        self.stmt_ranges[id.into_raw().into_u32() as usize].clone()
    }

    /// The expression lowered from exactly this range, if any.
    pub fn expr_at(&self, range: &Range<usize>) -> Option<ExprId> {
        let key = (range.start, range.end);
        let at = self
            .by_range
            .partition_point(|(known, _)| (known.start, known.end) < key);
        self.by_range
            .get(at)
            .filter(|(known, _)| known == range)
            .map(|(_, id)| *id)
    }

    /// The innermost expression whose range holds `offset`.
    pub fn expr_around(&self, offset: usize) -> Option<ExprId> {
        self.by_range
            .iter()
            .filter(|(range, _)| range.start <= offset && offset < range.end)
            .min_by_key(|(range, _)| range.end - range.start)
            .map(|(_, id)| *id)
    }
}

/// The IR of one unit.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Body {
    pub exprs: Arena<Expr>,
    pub stmts: Arena<Stmt>,
    pub roots: BodyRoots,
    pub source_map: BodySourceMap,
}

impl std::ops::Index<ExprId> for Body {
    type Output = Expr;
    fn index(&self, id: ExprId) -> &Expr {
        &self.exprs[id]
    }
}

impl std::ops::Index<StmtId> for Body {
    type Output = Stmt;
    fn index(&self, id: StmtId) -> &Stmt {
        &self.stmts[id]
    }
}

impl Body {
    /// The expressions directly inside `id`, in source order.
    pub fn children(&self, id: ExprId) -> Vec<ExprId> {
        match &self.exprs[id] {
            Expr::Missing | Expr::Literal(_) | Expr::Name(_) => Vec::new(),
            Expr::Call { callee, arguments } => {
                let mut children: Vec<ExprId> = match callee {
                    Callee::Expr(callee) => vec![*callee],
                    _ => Vec::new(),
                };
                children.extend(arguments.iter().map(|argument| argument.value));
                children
            }
            Expr::Member { object, .. } => vec![*object],
            Expr::Index { object, index } => vec![*object, *index],
            Expr::Unary { operand, .. } | Expr::Update { operand, .. } => vec![*operand],
            Expr::Binary { left, right, .. } | Expr::Sequence { left, right } => {
                vec![*left, *right]
            }
            Expr::Assign { target, value, .. } => vec![*target, *value],
            Expr::Conditional {
                condition,
                then,
                otherwise,
            } => vec![*condition, *then, *otherwise],
            Expr::Let { body, .. } => vec![*body],
            Expr::Cast { value, .. } => vec![*value],
        }
    }
}

/// The IR of a unit, lowered from its own tree.
#[salsa::tracked(returns(ref))]
pub fn unit_body<'db>(db: &'db dyn Db, unit: Unit<'db>) -> Body {
    let parsed = unit_tree(db, unit);
    lower::lower_unit(&parsed.tree, unit.text(db))
}
