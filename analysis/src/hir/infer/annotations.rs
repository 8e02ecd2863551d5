//! Annotations (section 14), resolved like calls among the
//! annotation's overloads.

use crate::diagnostic::Diagnostic;
use crate::hir::resolve::Definition;
use crate::hir::signatures::Signature;
use crate::hir::{ItemKind, module_items};
use crate::syntax::{NodeExt, field};
use std::collections::HashMap;

use super::Inferer;

impl<'db> Inferer<'db> {
    /// Section 14: annotations are resolved like function calls among the
    /// annotation's overloads; one that matches none is a warning and is
    /// ignored.
    pub(super) fn annotations(&mut self) {
        let mut annotations = Vec::new();
        crate::syntax::preorder(self.tree, |node| {
            let kind = node.node_kind();
            if kind == "annotation" {
                annotations.push(node);
            }
            // Annotation blocks stand on declarations; expressions hold
            // none but in the declarations of let-expressions.
            !node.is_error()
                && kind != "annotation"
                && (!kind.ends_with("_expression") || kind == "let_expression")
                && !matches!(
                    kind,
                    "argument_list" | "identifier" | "qualified_name" | "string_literal"
                )
        });
        // One module uses a few annotations many times: their imported
        // overloads are looked up once per name as written.
        let mut candidates_of: HashMap<String, Vec<Signature>> = HashMap::new();
        for annotation in annotations {
            let (Some(name), Some(list)) = (
                annotation.field(field::NAME),
                annotation.field(field::ARGUMENTS),
            ) else {
                continue;
            };
            let arguments = self.arguments(list, 0);
            let Some(Ok(Definition::Item { file, index })) = self
                .names
                .reference_at(&name.byte_range())
                .map(|r| r.resolution.clone())
            else {
                continue;
            };
            let Some(declaration) = module_items(self.db, file).items.get(index) else {
                continue;
            };
            if declaration.kind != ItemKind::Annotation {
                continue;
            }
            let simple = declaration.name.clone();
            let written = self.text[name.byte_range()].to_string();
            let candidates = match candidates_of.get(&written) {
                Some(known) => known.clone(),
                None => {
                    let found = self.overload_candidates(
                        name,
                        &simple,
                        annotation.start_byte(),
                        ItemKind::Annotation,
                    );
                    // Annotations of this module are visible after their
                    // declaration only, so only imported ones are cached.
                    if file != self.file {
                        candidates_of.insert(written, found.clone());
                    }
                    found
                }
            };
            let before = self.diagnostics.len();
            self.resolve_call(annotation, name, &simple, candidates, &arguments);
            let found: Vec<Diagnostic> = self.diagnostics.drain(before..).collect();
            for diagnostic in found {
                let mut warning = Diagnostic::warning(
                    "annotation-mismatch",
                    diagnostic.range,
                    format!(
                        "{}; the annotation is ignored (MDL 1.4 section 14)",
                        diagnostic.message
                    ),
                );
                warning.related = diagnostic.related;
                self.diagnostics.push(warning);
            }
        }
    }
}
