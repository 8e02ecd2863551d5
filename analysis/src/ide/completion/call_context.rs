//! The call around the cursor: its callee's overloads that still match
//! the arguments typed so far (12.4), and so the parameters left to name
//! and the one the cursor stands at.

use super::modules::module_members;
use super::scan::Scan;
use super::{Completion, CompletionKind, scope_items};
use crate::db::Db;
use crate::hir::infer::file_types;
use crate::hir::resolve::{Definition, file_names};
use crate::hir::signatures::{Signature, constructors, function_signature, item_type};
use crate::hir::{ItemKind, module_items};
use crate::input::{SourceFile, Workspace};
use crate::types::{ItemRef, Type};

/// The call whose argument list holds the cursor: the callee as written
/// and the arguments typed before the cursor's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) struct CallContext {
    pub(super) callee: std::ops::Range<usize>,
    /// The complete arguments before the cursor's: the name of a named
    /// argument, the range of a positional one.
    pub(super) arguments: Vec<Argument>,
    /// The argument at the cursor is a bare (partial) word, where `name:`
    /// may start.
    pub(super) current_is_bare: bool,
    /// `name:` of the argument at the cursor.
    pub(super) current_name: Option<String>,
    /// Filled by [`CallContext::resolve`]: the overloads that still match.
    pub(super) matching: Vec<Signature>,
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Argument {
    Named(String),
    Positional(std::ops::Range<usize>),
}

impl CallContext {
    pub(super) fn of(text: &str, scan: &Scan) -> Option<CallContext> {
        let (_, paren) = *scan.open.last()?;
        let name_end = text[..paren].trim_end().len();
        let name_start = text[..name_end]
            .trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_' || c == ':')
            .len();
        if name_start == name_end {
            return None;
        }
        // The arguments before the cursor's, split at top-level commas.
        let mut arguments = Vec::new();
        let mut depth = 0usize;
        let mut start = paren + 1;
        let bytes = text.as_bytes();
        let mut i = paren + 1;
        let mut segments = Vec::new();
        while i < bytes.len() {
            match bytes[i] {
                b'(' | b'[' | b'{' => depth += 1,
                b')' | b']' | b'}' => depth = depth.saturating_sub(1),
                b'"' => {
                    i += 1;
                    while i < bytes.len() && bytes[i] != b'"' {
                        i += if bytes[i] == b'\\' { 2 } else { 1 };
                    }
                }
                b',' if depth == 0 => {
                    segments.push(start..i);
                    start = i + 1;
                }
                _ => {}
            }
            i += 1;
        }
        let named = |range: &std::ops::Range<usize>| -> Option<String> {
            let argument = text[range.clone()].trim_start();
            let name_length = argument
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .unwrap_or(argument.len());
            let rest = argument[name_length..].trim_start();
            (name_length > 0 && rest.starts_with(':') && !rest.starts_with("::"))
                .then(|| argument[..name_length].to_string())
        };
        for range in segments {
            arguments.push(match named(&range) {
                Some(name) => Argument::Named(name),
                None => {
                    let argument = &text[range.clone()];
                    let lead = argument.len() - argument.trim_start().len();
                    let trail = argument.len() - argument.trim_end().len();
                    Argument::Positional(range.start + lead..range.end - trail)
                }
            });
        }
        let current = text[start..].trim();
        Some(CallContext {
            callee: name_start..name_end,
            arguments,
            current_is_bare: current.is_empty(),
            current_name: named(&(start..text.len())),
            matching: Vec::new(),
        })
    }

    /// Keeps the overloads of the callee that accept the arguments typed so
    /// far (section 12.4): no more positional arguments than parameters,
    /// each converting to its parameter's type, and named arguments that
    /// the overload has.
    pub(super) fn resolve(&mut self, db: &dyn Db, workspace: Workspace, file: SourceFile) {
        let overloads = callee_overloads(db, workspace, file, &self.callee);
        let types = file_types(db, workspace, file);
        let text = file.text(db);
        let argument_types: Vec<Option<Type>> = self
            .arguments
            .iter()
            .map(|argument| match argument {
                Argument::Named(_) => None,
                Argument::Positional(range) => Some(
                    types
                        .type_of(range)
                        .cloned()
                        .or_else(|| literal_type(&text[range.clone()]))
                        .unwrap_or(Type::Unknown),
                ),
            })
            .collect();
        self.matching = overloads
            .into_iter()
            .filter(|signature| {
                let mut position = 0;
                for (argument, ty) in self.arguments.iter().zip(&argument_types) {
                    match (argument, ty) {
                        (Argument::Named(name), _) => {
                            if !signature.parameters.iter().any(|p| p.name == *name) {
                                return false;
                            }
                        }
                        (Argument::Positional(_), Some(ty)) => {
                            let Some(parameter) = signature.parameters.get(position) else {
                                return false;
                            };
                            if !ty.converts_to(&parameter.ty) {
                                return false;
                            }
                            position += 1;
                        }
                        (Argument::Positional(_), None) => {}
                    }
                }
                self.current_name.is_none()
                    || signature
                        .parameters
                        .iter()
                        .any(|p| Some(&p.name) == self.current_name.as_ref())
            })
            .collect();
    }

    pub(super) fn positional_count(&self) -> usize {
        self.arguments
            .iter()
            .filter(|argument| matches!(argument, Argument::Positional(_)))
            .count()
    }

    /// `name:` for each parameter of the matching overloads that no
    /// argument sets yet, in the overloads' order.
    pub(super) fn named_arguments(&self) -> Vec<Completion> {
        let positional = self.positional_count();
        let mut found: Vec<Completion> = Vec::new();
        for signature in &self.matching {
            for parameter in signature.parameters.iter().skip(positional) {
                let label = format!("{}:", parameter.name);
                if self.arguments.iter().any(
                    |argument| matches!(argument, Argument::Named(name) if *name == parameter.name),
                ) || found.iter().any(|c| c.label == label)
                {
                    continue;
                }
                found.push(Completion::new(label, CompletionKind::NamedArgument));
            }
        }
        found
    }

    /// The type of the parameter the argument at the cursor binds, where
    /// the matching overloads agree on it.
    pub(super) fn expected(&self) -> Option<Type> {
        // A positional argument after a named one binds nothing (12.4).
        if self.current_name.is_none()
            && self
                .arguments
                .iter()
                .any(|argument| matches!(argument, Argument::Named(_)))
        {
            return None;
        }
        let mut types = self.matching.iter().filter_map(|signature| {
            match &self.current_name {
                Some(name) => signature.parameters.iter().find(|p| p.name == *name),
                None => signature.parameters.get(self.positional_count()),
            }
            .map(|parameter| parameter.ty.clone())
        });
        let first = types.next()?;
        types.all(|ty| ty == first).then_some(first)
    }
}

/// The type of a literal argument, where the tree of the half-typed call
/// has none.
pub(super) fn literal_type(text: &str) -> Option<Type> {
    let text = text.trim();
    match text {
        "true" | "false" => return Some(Type::BOOL),
        _ => {}
    }
    if text.starts_with('"') {
        return Some(Type::String);
    }
    let number = text.trim_end_matches(['f', 'F', 'd', 'D']);
    if !number.is_empty()
        && number.bytes().all(|b| b.is_ascii_digit())
        && number.len() == text.len()
    {
        return Some(Type::INT);
    }
    if number.parse::<f64>().is_ok()
        && number
            .bytes()
            .next()
            .is_some_and(|b| b.is_ascii_digit() || b == b'.')
    {
        return Some(if text.ends_with(['d', 'D']) {
            Type::DOUBLE
        } else {
            Type::FLOAT
        });
    }
    None
}

/// The signatures a call of the name at `range` may resolve to: the
/// overloads of a function or annotation, a variant, or the constructors
/// of a type.
pub(super) fn callee_overloads(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    range: &std::ops::Range<usize>,
) -> Vec<Signature> {
    let text = file.text(db);
    if let Some(ty) = Type::builtin(&text[range.clone()]) {
        return constructors(db, workspace, &ty).unwrap_or_default();
    }
    let name = &text[range.clone()];
    let simple = name.rsplit("::").next().unwrap_or(name);
    let resolved = file_names(db, workspace, file)
        .references
        .iter()
        .find(|reference| reference.range.end == range.end && reference.range.start >= range.start)
        .and_then(|reference| reference.resolution.as_ref().ok())
        .and_then(|definition| match definition {
            Definition::Item { file, index } => Some(ItemRef {
                file: *file,
                index: *index,
            }),
            _ => None,
        })
        .or_else(|| {
            // The half-typed call may not have parsed: the name among the
            // module's declarations and the unqualified imports, or what
            // the module of its qualifier exports.
            match name.trim_start_matches("::").rsplit_once("::") {
                Some((qualifier, _)) => module_members(db, workspace, file, qualifier)
                    .into_iter()
                    .find(|candidate| candidate.label == simple)
                    .and_then(|candidate| candidate.item),
                None => scope_items(db, workspace, file, range.start)
                    .into_iter()
                    .find(|(entry, _)| entry == simple)
                    .map(|(_, item)| item),
            }
        });
    let Some(item) = resolved else {
        return Vec::new();
    };
    let items = module_items(db, item.file);
    let Some(declaration) = items.items.get(item.index) else {
        return Vec::new();
    };
    match declaration.kind {
        ItemKind::Function | ItemKind::Annotation => items
            .indexed_named(&declaration.name)
            .filter(|(_, other)| other.kind == declaration.kind)
            .filter_map(|(index, _)| {
                function_signature(
                    db,
                    workspace,
                    ItemRef {
                        file: item.file,
                        index,
                    },
                )
            })
            .collect(),
        ItemKind::Variant => function_signature(db, workspace, item)
            .into_iter()
            .collect(),
        ItemKind::Struct | ItemKind::Typedef => {
            constructors(db, workspace, &item_type(db, workspace, item)).unwrap_or_default()
        }
        _ => Vec::new(),
    }
}
