//! Semantic tokens: what every name of a file is, for highlighting beyond
//! the grammar: types, materials versus functions, parameters, fields,
//! enum values, annotations, module qualifiers; with modifiers for
//! declarations, constants, deprecated and standard-module symbols, and
//! `uniform` and `varying` (sections 6.3 and 12.2) where the property is
//! known: parameters and locals declared so, or whose values make them so
//! (an unmodified local is uniform until a varying value is assigned; an
//! unmodified parameter takes the call's property, so it is marked only
//! when the body assigns it a varying value), and functions whose return
//! type is declared so, or that are varying (declared `varying` or calling
//! something varying, 12.2).

use crate::syntax::{NodeExt, field, kind};
use std::collections::HashMap;
use std::ops::Range;

use crate::db::Db;
use crate::hir::annotations::item_deprecation;
use crate::hir::resolve::{Definition, LocalKind, file_names};
use crate::hir::signatures::function_signature;
use crate::hir::uniformity::{
    Frequency, file_local_frequencies, function_frequencies, function_is_varying,
};
use crate::hir::{ItemKind, item_name_range, module_items};
use crate::input::{SourceFile, Workspace};
use crate::modules::standard_module;
use crate::syntax::parse_file;
use crate::types::{ItemRef, Type};

/// The kinds of token, in the order of the server's legend.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum TokenKind {
    Namespace,
    Type,
    Struct,
    Enum,
    EnumMember,
    Parameter,
    Variable,
    Property,
    Function,
    Material,
    Annotation,
}

impl TokenKind {
    pub const ALL: [TokenKind; 11] = [
        TokenKind::Namespace,
        TokenKind::Type,
        TokenKind::Struct,
        TokenKind::Enum,
        TokenKind::EnumMember,
        TokenKind::Parameter,
        TokenKind::Variable,
        TokenKind::Property,
        TokenKind::Function,
        TokenKind::Material,
        TokenKind::Annotation,
    ];

    /// The LSP name (`material` and `annotation` are this server's own;
    /// clients that do not know them fall back on the grammar's colours).
    pub fn name(self) -> &'static str {
        match self {
            TokenKind::Namespace => "namespace",
            TokenKind::Type => "type",
            TokenKind::Struct => "struct",
            TokenKind::Enum => "enum",
            TokenKind::EnumMember => "enumMember",
            TokenKind::Parameter => "parameter",
            TokenKind::Variable => "variable",
            TokenKind::Property => "property",
            TokenKind::Function => "function",
            TokenKind::Material => "material",
            TokenKind::Annotation => "decorator",
        }
    }
}

/// Modifier bits, in the order of the server's legend.
pub const DECLARATION: u32 = 1;
pub const READONLY: u32 = 1 << 1;
pub const DEPRECATED: u32 = 1 << 2;
pub const DEFAULT_LIBRARY: u32 = 1 << 3;
/// A uniform value (6.3), or a function returning one (12.2).
pub const UNIFORM: u32 = 1 << 4;
/// A varying value (6.3), or a function returning one (12.2).
pub const VARYING: u32 = 1 << 5;
pub const MODIFIER_NAMES: [&str; 6] = [
    "declaration",
    "readonly",
    "deprecated",
    "defaultLibrary",
    "uniform",
    "varying",
];

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Token {
    pub range: Range<usize>,
    pub kind: TokenKind,
    pub modifiers: u32,
}

pub fn semantic_tokens(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Vec<Token> {
    let names = file_names(db, workspace, file);
    let frequencies: HashMap<(usize, usize), Frequency> =
        file_local_frequencies(db, workspace, file)
            .into_iter()
            .map(|(range, frequency)| ((range.start, range.end), frequency))
            .collect();
    let local_frequency = |name_range: &Range<usize>| {
        frequencies
            .get(&(name_range.start, name_range.end))
            .map_or(0, |frequency| frequency_bit(*frequency))
    };
    let mut tokens = Vec::new();
    for reference in &names.references {
        let Ok(resolution) = &reference.resolution else {
            continue;
        };
        // `a::b::name`: the qualifiers are namespaces.
        let simple = reference
            .name
            .rsplit("::")
            .next()
            .unwrap_or(&reference.name);
        let name_start = reference.range.end - simple.len();
        if name_start > reference.range.start {
            let mut at = reference.range.start;
            for segment in reference.name[..reference.name.len() - simple.len()].split("::") {
                let trimmed = segment.trim();
                if !trimmed.is_empty() {
                    let start = at + segment.find(trimmed).unwrap_or(0);
                    tokens.push(Token {
                        range: start..start + trimmed.len(),
                        kind: TokenKind::Namespace,
                        modifiers: 0,
                    });
                }
                at += segment.len() + 2;
            }
        }
        let range = name_start..reference.range.end;
        let token = match resolution {
            Definition::Local { kind, name_range } => {
                local_token(*kind, range, local_frequency(name_range))
            }
            Definition::Item {
                file: origin,
                index,
            } => item_token(db, workspace, *origin, *index, range, 0),
            Definition::External => None,
        };
        tokens.extend(token);
    }
    for local in &names.locals {
        tokens.extend(local_token(
            local.kind,
            local.name_range.clone(),
            DECLARATION | local_frequency(&local.name_range),
        ));
    }
    for index in 0..module_items(db, file).items.len() {
        tokens.extend(item_token(
            db,
            workspace,
            file,
            index,
            item_name_range(db, file, index),
            DECLARATION,
        ));
    }
    // Fields: the member names of member expressions and of struct
    // declarations.
    crate::syntax::preorder(&parse_file(db, file).tree, |node| {
        let member = match node.node_kind() {
            kind::MEMBER_EXPRESSION => node.field(field::MEMBER),
            kind::FIELD_DECLARATION => node.field(field::NAME),
            _ => None,
        };
        if let Some(member) = member {
            tokens.push(Token {
                range: member.byte_range(),
                kind: TokenKind::Property,
                modifiers: if node.node_kind() == kind::FIELD_DECLARATION {
                    DECLARATION
                } else {
                    0
                },
            });
        }
        !node.is_error()
    });
    tokens.sort_by_key(|token| (token.range.start, token.range.end));
    tokens.dedup_by(|later, earlier| later.range.start < earlier.range.end);
    tokens
}

fn frequency_bit(frequency: Frequency) -> u32 {
    match frequency {
        Frequency::Uniform => UNIFORM,
        Frequency::Varying => VARYING,
    }
}

/// The property of what the function returns, where it is known: the
/// return type's modifier, else varying for a varying function (12.2: its
/// auto-typed return type is varying). A uniform function's auto-typed
/// result depends on the arguments.
fn function_frequency(db: &dyn Db, workspace: Workspace, function: ItemRef) -> u32 {
    if let Some(result) = function_frequencies(db, workspace, function).result {
        return frequency_bit(result);
    }
    if function_is_varying(db, workspace, function) == Some(true) {
        return VARYING;
    }
    0
}

fn local_token(kind: LocalKind, range: Range<usize>, modifiers: u32) -> Option<Token> {
    let (kind, extra) = match kind {
        LocalKind::Parameter | LocalKind::SizeIdentifier => (TokenKind::Parameter, 0),
        LocalKind::Variable => (TokenKind::Variable, 0),
        LocalKind::Constant => (TokenKind::Variable, READONLY),
        LocalKind::Type => (TokenKind::Type, 0),
        LocalKind::EnumValue => (TokenKind::EnumMember, READONLY),
    };
    Some(Token {
        range,
        kind,
        modifiers: modifiers | extra,
    })
}

fn item_token(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    index: usize,
    range: Range<usize>,
    modifiers: u32,
) -> Option<Token> {
    let item = module_items(db, file).items.get(index)?;
    let reference = ItemRef { file, index };
    let (kind, mut extra) = match item.kind {
        ItemKind::Function | ItemKind::Variant => {
            let is_material = function_signature(db, workspace, reference)
                .is_some_and(|signature| signature.result == Type::Material);
            (
                if is_material {
                    TokenKind::Material
                } else {
                    TokenKind::Function
                },
                0,
            )
        }
        ItemKind::Struct => (TokenKind::Struct, 0),
        ItemKind::Enum => (TokenKind::Enum, 0),
        ItemKind::EnumValue => (TokenKind::EnumMember, READONLY),
        ItemKind::Typedef => (TokenKind::Type, 0),
        ItemKind::Constant => (TokenKind::Variable, READONLY),
        ItemKind::Annotation => (TokenKind::Annotation, 0),
        ItemKind::StructCategory => (TokenKind::Type, 0),
    };
    // Materials are not values with the property (section 13).
    if item.kind == ItemKind::Function && kind == TokenKind::Function {
        extra |= function_frequency(db, workspace, reference);
    }
    if standard_module(db, workspace, file).is_some() {
        extra |= DEFAULT_LIBRARY;
    }
    if item_deprecation(db, workspace, reference).is_some() {
        extra |= DEPRECATED;
    }
    Some(Token {
        range,
        kind,
        modifiers: modifiers | extra,
    })
}
