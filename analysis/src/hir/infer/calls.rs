//! Calls (section 12.4): arguments, the candidate overloads of a name
//! across modules and versions, constructors and array constructors
//! (6.6, 6.10), the choice of the most specific match, and the
//! diagnostic that explains why no candidate matches.

use crate::diagnostic::Diagnostic;
use crate::hir::resolve::{Definition, LocalKind};
use crate::hir::signatures::{
    Signature, constructors, describe_type, function_signature, item_type,
};
use crate::hir::{ItemKind, module_items};
use crate::input::SourceFile;
use crate::modules::{ModuleRef, import_brings, module_exports, module_imports};
use crate::syntax::{NodeExt, field, kind};
use crate::types::{ArraySize, ItemRef, Type};
use std::collections::HashMap;
use std::ops::Range;
use tree_sitter::Node;

use super::{Argument, Inferer, Mismatch, ResolvedCall, describe_local};

impl<'db> Inferer<'db> {
    pub(super) fn arguments(&mut self, list: Node, depth: usize) -> Vec<Argument> {
        let mut cursor = list.walk();
        let nodes: Vec<Node> = list
            .named_children(&mut cursor)
            .filter(|n| !n.is_extra())
            .collect();
        nodes
            .into_iter()
            .map(|argument| {
                if argument.node_kind() == kind::NAMED_ARGUMENT {
                    let name = argument
                        .field(field::NAME)
                        .map(|name| (self.text[name.byte_range()].to_string(), name.byte_range()));
                    let ty = argument
                        .field(field::VALUE)
                        .map_or(Type::Unknown, |value| self.expression(value, depth + 1));
                    let range = argument
                        .field(field::VALUE)
                        .map_or(argument.byte_range(), |v| v.byte_range());
                    Argument { name, ty, range }
                } else {
                    let ty = self.expression(argument, depth + 1);
                    Argument {
                        name: None,
                        ty,
                        range: argument.byte_range(),
                    }
                }
            })
            .collect()
    }

    pub(super) fn call(&mut self, node: Node, depth: usize) -> Type {
        let arguments = node
            .field(field::ARGUMENTS)
            .map(|list| self.arguments(list, depth))
            .unwrap_or_default();
        // Appendix A: positional arguments come first, named ones after.
        if let Some(first_named) = arguments
            .iter()
            .position(|argument| argument.name.is_some())
            && let Some(late) = arguments[first_named..]
                .iter()
                .find(|argument| argument.name.is_none())
        {
            self.diagnostics.push(Diagnostic::error(
                "positional-after-named",
                late.range.clone(),
                "a positional argument cannot follow a named one (MDL 1.4 section 12)",
            ));
            return Type::Unknown;
        }
        let Some(function) = node.field(field::FUNCTION) else {
            return Type::Unknown;
        };
        match function.node_kind() {
            kind::BUILTIN_TYPE => {
                let ty = Type::builtin(&self.text[function.byte_range()]).unwrap_or(Type::Unknown);
                self.construct(node, function, &ty, &arguments);
                ty
            }
            kind::ARRAY_TYPE => {
                let ty = self.lower(Some(function));
                self.construct(node, function, &ty, &arguments);
                match ty {
                    Type::Array(element, ArraySize::Deferred(name)) if name.is_empty() => {
                        Type::Array(element, ArraySize::Immediate(arguments.len() as u32))
                    }
                    other => other,
                }
            }
            kind::IDENTIFIER | kind::QUALIFIED_NAME => {
                let Some(reference) = self.names.reference_at(&function.byte_range()) else {
                    return Type::Unknown;
                };
                let resolution = reference.resolution.clone();
                if let Ok(Definition::Local { kind, name_range }) = &resolution
                    && *kind != LocalKind::Type
                {
                    let diagnostic = self.not_callable(function, describe_local(*kind));
                    self.diagnostics.push(diagnostic.with_related(
                        self.file,
                        name_range.clone(),
                        "declared here",
                    ));
                    return Type::Unknown;
                }
                let Ok(Definition::Item { file, index }) = resolution else {
                    return Type::Unknown;
                };
                let item = ItemRef { file, index };
                let Some(declaration) = module_items(self.db, file).items.get(index) else {
                    return Type::Unknown;
                };
                match declaration.kind {
                    ItemKind::Function | ItemKind::Variant => {
                        let name = declaration.name.clone();
                        // A variant is not overloaded (12.6): it is the one
                        // candidate.
                        let candidates = if declaration.kind == ItemKind::Variant {
                            function_signature(self.db, self.workspace, item)
                                .into_iter()
                                .collect()
                        } else {
                            self.overload_candidates(
                                function,
                                &name,
                                node.start_byte(),
                                ItemKind::Function,
                            )
                        };
                        let (result, chosen) =
                            self.resolve_call(node, function, &name, candidates, &arguments);
                        if let Some(callee) = chosen {
                            self.calls.push(ResolvedCall {
                                caller: self.current_function,
                                callee,
                                range: function.byte_range(),
                            });
                        }
                        result
                    }
                    ItemKind::Struct | ItemKind::Enum | ItemKind::Typedef => {
                        let ty = item_type(self.db, self.workspace, item);
                        self.construct(node, function, &ty, &arguments);
                        ty
                    }
                    ItemKind::Constant | ItemKind::EnumValue => {
                        let what = declaration.kind.describe_with_article();
                        let diagnostic = self.not_callable(function, &what);
                        self.diagnostics.push(diagnostic.with_related_item(
                            file,
                            index,
                            "declared here",
                        ));
                        Type::Unknown
                    }
                    _ => Type::Unknown,
                }
            }
            _ => {
                self.expression(function, depth + 1);
                Type::Unknown
            }
        }
    }

    /// A constructor call: resolved among the type's constructors like an
    /// overloaded function. Its type is the constructed type either way.
    pub(super) fn construct(
        &mut self,
        call: Node,
        function: Node,
        ty: &Type,
        arguments: &[Argument],
    ) {
        if let Type::Array(element, size) = ty {
            self.array_constructor(function, element, size, arguments);
        } else if let Some(candidates) = constructors(self.db, self.workspace, ty) {
            let name = self.text[function.byte_range()].to_string();
            self.resolve_call(call, function, &name, candidates, arguments);
        }
    }

    /// Section 12: only functions and types can be called.
    pub(super) fn not_callable(&self, function: Node, what: &str) -> Diagnostic {
        Diagnostic::error(
            "not-callable",
            function.byte_range(),
            format!(
                "`{}` is {what}, not a function, and cannot be called (MDL 1.4 section 12)",
                &self.text[function.byte_range()]
            ),
        )
    }

    /// Sections 7.1 and 7.2: an array is constructed by default, copied
    /// from an array of its type, or (size-immediate only) from one value
    /// per element, all positional.
    pub(super) fn array_constructor(
        &mut self,
        function: Node,
        element: &Type,
        size: &ArraySize,
        arguments: &[Argument],
    ) {
        if let Some(named) = arguments.iter().find(|argument| argument.name.is_some()) {
            let range = named
                .name
                .as_ref()
                .map_or(named.range.clone(), |(_, r)| r.clone());
            self.diagnostics.push(Diagnostic::error(
                "named-array-constructor-argument",
                range,
                "array constructors take positional arguments only (MDL 1.4 sections 7.1, 7.2)",
            ));
            return;
        }
        let array = Type::Array(Box::new(element.clone()), size.clone());
        if let [single] = arguments
            && single.ty.converts_to(&array)
            && matches!(single.ty, Type::Array(..) | Type::Unknown)
        {
            return;
        }
        let expected = match size {
            ArraySize::Immediate(n) => Some(*n as usize),
            // `T[](...)` takes its size from its arguments.
            ArraySize::Deferred(name) if name.is_empty() => None,
            ArraySize::Deferred(_) => Some(0),
            ArraySize::Unknown => None,
        };
        if let Some(expected) = expected
            && !arguments.is_empty()
            && arguments.len() != expected
        {
            let message = if matches!(size, ArraySize::Deferred(_)) {
                format!(
                    "a size-deferred array is constructed by default or copied from one array of its type, not from {} values (MDL 1.4 section 7.2)",
                    arguments.len()
                )
            } else {
                format!(
                    "`{}` has {expected} elements, so it is constructed from {expected} values or one array of its type, not from {} (MDL 1.4 section 7.1)",
                    self.text[function.byte_range()].trim(),
                    arguments.len()
                )
            };
            self.diagnostics.push(Diagnostic::error(
                "array-constructor-arity",
                function.byte_range(),
                message,
            ));
            return;
        }
        for argument in arguments {
            if !argument.ty.converts_to(element) {
                self.diagnostics.push(Diagnostic::error(
                    "array-element-type-mismatch",
                    argument.range.clone(),
                    format!(
                        "an element of a `{}` array must be a `{}`, and a `{}` does not convert to it implicitly (MDL 1.4 section 7.1)",
                        self.describe(element),
                        self.describe(element),
                        self.describe(&argument.ty)
                    ),
                ));
            }
        }
    }

    /// The version that added a standard declaration, where it is not the
    /// first.
    pub(super) fn added_in(&self, item: ItemRef) -> Option<crate::syntax::MdlVersion> {
        let declaration = module_items(self.db, item.file).items.get(item.index)?;
        declaration.since.or_else(|| {
            if declaration.kind != ItemKind::Annotation {
                return None;
            }
            crate::modules::standard_module(self.db, self.workspace, item.file)?
                .annotation_added_in(&declaration.name)
        })
    }

    /// The function declarations a call considers (section 12.4): those of
    /// the scope the name is found in. Unqualified, that is this module's
    /// overloads declared so far together with the overloads imported
    /// unqualified (15.3); qualified, the overloads the named module
    /// exports. Repeated declarations of one signature count once.
    pub(super) fn overload_candidates(
        &mut self,
        function: Node,
        name: &str,
        at: usize,
        kind: ItemKind,
    ) -> Vec<Signature> {
        let mut items: Vec<ItemRef> = Vec::new();
        let imports = module_imports(self.db, self.workspace, self.file);
        let add_exported = |target: SourceFile, items: &mut Vec<ItemRef>| {
            if let Some(declarations) = module_exports(self.db, self.workspace, target)
                .names
                .get(name)
            {
                for declaration in declarations.iter().filter(|d| d.kind == kind) {
                    items.push(ItemRef {
                        file: declaration.origin,
                        index: declaration.item,
                    });
                }
            }
        };
        if function.node_kind() == kind::QUALIFIED_NAME {
            let mut cursor = function.walk();
            let qualifier: Vec<&str> = function
                .fields(field::MODULE, &mut cursor)
                .map(|module| self.text[module.byte_range()].trim_matches('\''))
                .collect();
            let qualifier = qualifier.join("::");
            for import in imports
                .iter()
                .filter(|import| import.path.qualifier() == qualifier)
            {
                if let Ok(ModuleRef::File(target)) = import.target
                    && import_brings(self.db, self.workspace, import, name)
                {
                    add_exported(target, &mut items);
                }
            }
            if items.is_empty() {
                // `::f` or the module's own qualified name.
                self.own_overloads(name, at, kind, &mut items);
            }
        } else {
            self.own_overloads(name, at, kind, &mut items);
            for import in imports.iter().filter(|import| import.unqualified) {
                if let Ok(ModuleRef::File(target)) = import.target
                    && import_brings(self.db, self.workspace, import, name)
                {
                    add_exported(target, &mut items);
                }
            }
        }
        // Section 15.4: a module sees the declarations of its own version.
        let version = crate::syntax::file_version(self.db, self.file)
            .unwrap_or(crate::syntax::MdlVersion::V1_4);
        let newer_only = items.iter().find_map(|item| self.added_in(*item));
        let before = items.len();
        items.retain(|item| {
            module_items(self.db, item.file)
                .items
                .get(item.index)
                .is_some_and(|declaration| declaration.available_in(version))
                && self.added_in(*item).is_none_or(|since| version >= since)
        });
        if before > 0
            && items.is_empty()
            && let Some(since) = newer_only.filter(|since| version < *since)
        {
            let message = format!(
                "`{}` was added in MDL {since}, and this module declares MDL {version} (MDL 1.4 sections 15.4, 26)",
                &self.text[function.byte_range()]
            );
            self.diagnostics.push(if kind == ItemKind::Annotation {
                Diagnostic::warning("annotation-not-in-version", function.byte_range(), message)
            } else {
                Diagnostic::error("not-in-version", function.byte_range(), message)
            });
        }
        let mut signatures: Vec<Signature> = Vec::new();
        for item in items {
            let Some(signature) = function_signature(self.db, self.workspace, item) else {
                continue;
            };
            let duplicate = signatures.iter().any(|known| {
                known.item == signature.item
                    || (known.parameters.len() == signature.parameters.len()
                        && known
                            .parameters
                            .iter()
                            .zip(&signature.parameters)
                            .all(|(a, b)| a.ty == b.ty))
            });
            if !duplicate {
                signatures.push(signature);
            }
        }
        signatures
    }

    pub(super) fn own_overloads(
        &self,
        name: &str,
        at: usize,
        kind: ItemKind,
        items: &mut Vec<ItemRef>,
    ) {
        for (index, item) in module_items(self.db, self.file).indexed_named(name) {
            if item.kind == kind && item.visible_at(self.unit, at) {
                items.push(ItemRef {
                    file: self.file,
                    index,
                });
            }
        }
    }

    /// Section 12.4: eliminate the candidates that do not match, then the
    /// less specific ones, pairwise, until no more can go.
    pub(super) fn resolve_call(
        &mut self,
        call: Node,
        function: Node,
        name: &str,
        candidates: Vec<Signature>,
        arguments: &[Argument],
    ) -> (Type, Option<ItemRef>) {
        if candidates.is_empty() {
            return (Type::Unknown, None);
        }
        let mut matching: Vec<(&Signature, Vec<Option<usize>>)> = Vec::new();
        let mut rejected: Vec<(&Signature, Mismatch)> = Vec::new();
        let unset_allowed = self.variant_call.as_ref() == Some(&call.byte_range());
        for candidate in &candidates {
            match match_call(candidate, arguments, unset_allowed) {
                Ok(binding) => matching.push((candidate, binding)),
                Err(mismatch) => rejected.push((candidate, mismatch)),
            }
        }
        if matching.is_empty() {
            self.report_no_match(call, function, name, &rejected, arguments);
            return (Type::Unknown, None);
        }
        loop {
            let count = matching.len();
            let mut eliminated = None;
            'pairs: for t in 0..count {
                for u in 0..count {
                    if t != u
                        && less_specific(&matching[t], &matching[u], arguments)
                        && !less_specific(&matching[u], &matching[t], arguments)
                    {
                        eliminated = Some(t);
                        break 'pairs;
                    }
                }
            }
            match eliminated {
                Some(t) => {
                    matching.remove(t);
                }
                None => break,
            }
        }
        if matching.len() == 1 {
            let (signature, binding) = &matching[0];
            let result = bound_result(signature, binding, arguments);
            return (result, signature.item);
        }
        let all_known = arguments.iter().all(|argument| argument.ty.is_known())
            && matching
                .iter()
                .all(|(signature, _)| signature.parameters.iter().all(|p| p.ty.is_known()));
        if all_known {
            let mut diagnostic = Diagnostic::error(
                "ambiguous-call",
                function.byte_range(),
                format!(
                    "the call of `{name}` is ambiguous: {} overloads match equally well (MDL 1.4 section 12.4)",
                    matching.len()
                ),
            );
            for (signature, _) in &matching {
                diagnostic =
                    self.with_candidate(diagnostic, signature, name, "matches".to_string());
            }
            self.diagnostics.push(diagnostic);
        }
        // Undecided: the result type is unknown, whichever it would be.
        (Type::Unknown, None)
    }

    pub(super) fn with_candidate(
        &self,
        mut diagnostic: Diagnostic,
        signature: &Signature,
        name: &str,
        why: String,
    ) -> Diagnostic {
        let description = format!("`{}` {why}", signature.describe(self.db, name));
        match signature.item {
            Some(item) => diagnostic.with_related_item(item.file, item.index, description),
            // Built-in constructors have no declaration to point at.
            None => {
                diagnostic.message.push_str(&format!("\n  {description}"));
                diagnostic
            }
        }
    }

    pub(super) fn report_no_match(
        &mut self,
        call: Node,
        function: Node,
        name: &str,
        rejected: &[(&Signature, Mismatch)],
        arguments: &[Argument],
    ) {
        let reason = |signature: &Signature, mismatch: &Mismatch| -> (Range<usize>, String) {
            match mismatch {
                Mismatch::TooManyArguments => (
                    call.byte_range(),
                    format!(
                        "takes {} arguments, but {} are given",
                        signature.parameters.len(),
                        arguments.len()
                    ),
                ),
                Mismatch::UnknownParameter(argument) => {
                    let (argument_name, range) =
                        arguments[*argument].name.clone().unwrap_or_default();
                    let names = signature.parameters.iter().map(|p| p.name.as_str());
                    let hint = crate::diagnostic_hint::closest(&argument_name, names)
                        .map(|near| format!(" (did you mean `{near}`?)"))
                        .unwrap_or_default();
                    (
                        range,
                        format!("has no parameter named `{argument_name}`{hint}"),
                    )
                }
                Mismatch::SetTwice(parameter) => (
                    call.byte_range(),
                    format!(
                        "would get its parameter `{}` twice",
                        signature.parameters[*parameter].name
                    ),
                ),
                Mismatch::ArgumentType {
                    argument,
                    parameter,
                } => {
                    let parameter = &signature.parameters[*parameter];
                    (
                        arguments[*argument].range.clone(),
                        format!(
                            "expects `{}` for `{}`, and `{}` does not convert to it implicitly",
                            describe_type(self.db, &parameter.ty),
                            parameter.name,
                            describe_type(self.db, &arguments[*argument].ty)
                        ),
                    )
                }
                Mismatch::ArraySizes { argument, size } => (
                    arguments[*argument].range.clone(),
                    format!(
                        "needs all its arrays of size `{size}` to have one size, and this one differs"
                    ),
                ),
                Mismatch::Missing(parameter) => (
                    call.byte_range(),
                    format!(
                        "needs an argument for its parameter `{}`, which has no default",
                        signature.parameters[*parameter].name
                    ),
                ),
            }
        };
        if let [(signature, mismatch)] = rejected {
            let (range, why) = reason(signature, mismatch);
            let message = format!("`{name}` {why} (MDL 1.4 section 12.4)");
            let diagnostic = match mismatch {
                Mismatch::ArgumentType { .. } => {
                    Diagnostic::error("argument-type-mismatch", range, message)
                }
                Mismatch::UnknownParameter(_) => {
                    Diagnostic::error("unknown-parameter", range, message)
                }
                Mismatch::Missing(_) => Diagnostic::error("missing-argument", range, message),
                Mismatch::TooManyArguments => {
                    Diagnostic::error("too-many-arguments", range, message)
                }
                Mismatch::SetTwice(_) => Diagnostic::error("parameter-set-twice", range, message),
                Mismatch::ArraySizes { .. } => {
                    Diagnostic::error("array-size-mismatch", range, message)
                }
            };
            let diagnostic =
                self.with_candidate(diagnostic, signature, name, "is declared here".to_string());
            self.diagnostics.push(diagnostic);
            return;
        }
        let types: Vec<String> = arguments
            .iter()
            .map(|argument| match &argument.name {
                Some((argument_name, _)) => {
                    format!("{argument_name}: {}", describe_type(self.db, &argument.ty))
                }
                None => describe_type(self.db, &argument.ty),
            })
            .collect();
        let mut diagnostic = Diagnostic::error(
            "no-matching-overload",
            function.byte_range(),
            format!(
                "no overload of `{name}` takes ({}); {} candidates were considered (MDL 1.4 section 12.4)",
                types.join(", "),
                rejected.len()
            ),
        );
        for (signature, mismatch) in rejected {
            let (_, why) = reason(signature, mismatch);
            diagnostic = self.with_candidate(diagnostic, signature, name, why);
        }
        self.diagnostics.push(diagnostic);
    }
}

/// Positional arguments bind to parameters in order, named ones by name;
/// every parameter without a default needs an argument. The binding gives
/// each argument's parameter.
/// Matches a call's arguments to a candidate's parameters (section 12.4);
/// `unset_allowed` lets parameters without defaults go unset, as in the
/// call of a function variant (12.6).
pub(super) fn match_call(
    signature: &Signature,
    arguments: &[Argument],
    unset_allowed: bool,
) -> Result<Vec<Option<usize>>, Mismatch> {
    let mut set = vec![false; signature.parameters.len()];
    let mut binding = Vec::with_capacity(arguments.len());
    let mut position = 0;
    for (index, argument) in arguments.iter().enumerate() {
        let parameter = match &argument.name {
            None => {
                if position >= signature.parameters.len() {
                    return Err(Mismatch::TooManyArguments);
                }
                position += 1;
                position - 1
            }
            Some((name, _)) => signature
                .parameters
                .iter()
                .position(|parameter| parameter.name == *name)
                .ok_or(Mismatch::UnknownParameter(index))?,
        };
        if set[parameter] {
            return Err(Mismatch::SetTwice(parameter));
        }
        set[parameter] = true;
        if !argument.ty.converts_to(&signature.parameters[parameter].ty) {
            return Err(Mismatch::ArgumentType {
                argument: index,
                parameter,
            });
        }
        binding.push(Some(parameter));
    }
    if let Some(missing) =
        (0..set.len()).find(|&p| !unset_allowed && !set[p] && !signature.parameters[p].has_default)
    {
        return Err(Mismatch::Missing(missing));
    }
    // Section 12.5: a size identifier binds to one size for the whole call.
    let mut sizes: HashMap<&str, u32> = HashMap::new();
    for (index, parameter) in binding.iter().enumerate() {
        let Some(parameter) = parameter else { continue };
        if let (
            Type::Array(_, ArraySize::Deferred(name)),
            Type::Array(_, ArraySize::Immediate(size)),
        ) = (&signature.parameters[*parameter].ty, &arguments[index].ty)
            && !name.is_empty()
            && *sizes.entry(name.as_str()).or_insert(*size) != *size
        {
            return Err(Mismatch::ArraySizes {
                argument: index,
                size: name.clone(),
            });
        }
    }
    Ok(binding)
}

/// Section 12.5: a result `T[n]` whose size identifier a size-deferred
/// parameter `T[<n>]` binds has the size of that parameter's argument, so
/// `float[4] v = scale_all(w, 2.0)` takes `float[4]` from `w`.
pub(super) fn bound_result(
    signature: &Signature,
    binding: &[Option<usize>],
    arguments: &[Argument],
) -> Type {
    let Type::Array(element, ArraySize::Deferred(name)) = &signature.result else {
        return signature.result.clone();
    };
    let bound = binding.iter().enumerate().find_map(|(index, parameter)| {
        let parameter = &signature.parameters[(*parameter)?];
        match (&parameter.ty, &arguments[index].ty) {
            (Type::Array(_, ArraySize::Deferred(size)), Type::Array(_, argument_size))
                if size == name && !name.is_empty() =>
            {
                Some(argument_size.clone())
            }
            _ => None,
        }
    });
    match bound {
        Some(size) => Type::Array(element.clone(), size),
        None => signature.result.clone(),
    }
}

/// Section 12.4: T is less specific than U if, for every argument of the
/// call, T's parameter type is U's or U's converts to it.
pub(super) fn less_specific(
    t: &(&Signature, Vec<Option<usize>>),
    u: &(&Signature, Vec<Option<usize>>),
    arguments: &[Argument],
) -> bool {
    (0..arguments.len()).all(|index| match (t.1[index], u.1[index]) {
        (Some(pt), Some(pu)) => {
            let (tt, tu) = (&t.0.parameters[pt].ty, &u.0.parameters[pu].ty);
            // Section 7.3: a dependent size-deferred array (`T[n]` after a
            // `T[<n>]`) converts to a defining one (`T[<m>]`), not the
            // other way round.
            let defining_to_dependent = defines_size(u.0, pu) && depends_on_size(t.0, pt);
            tt == tu || (tu.converts_to(tt) && !defining_to_dependent)
        }
        _ => true,
    })
}

/// Whether parameter `index` declares its array size identifier (`T[<n>]`):
/// no earlier parameter has an array of that size.
pub(super) fn defines_size(signature: &Signature, index: usize) -> bool {
    deferred_size(&signature.parameters[index].ty).is_some_and(|name| {
        signature.parameters[..index]
            .iter()
            .all(|earlier| deferred_size(&earlier.ty) != Some(name))
    })
}

/// Whether parameter `index` uses the size identifier of an earlier one.
pub(super) fn depends_on_size(signature: &Signature, index: usize) -> bool {
    deferred_size(&signature.parameters[index].ty).is_some() && !defines_size(signature, index)
}

pub(super) fn deferred_size(ty: &Type) -> Option<&str> {
    match ty {
        Type::Array(_, ArraySize::Deferred(name)) if !name.is_empty() => Some(name),
        _ => None,
    }
}
