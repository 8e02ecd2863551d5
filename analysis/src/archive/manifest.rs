//! The archive manifest (section 24.2): key/value lines, the mandatory
//! fields, and the module and export lists, which must be correct and
//! complete for what the archive holds.

use crate::syntax::field;
use std::collections::{BTreeMap, BTreeSet};
use std::ops::Range;

use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::hir::signatures::function_signature;
use crate::hir::{ItemKind, module_items};
use crate::input::{SourceFile, Workspace};
use crate::modules::file_location;
use crate::syntax::{MdlVersion, NodeExt, file_version, parse_file};
use crate::types::{ItemRef, Type};

/// One `key="value"` of a manifest; a value may continue on indented,
/// quoted lines.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ManifestField {
    pub key: String,
    pub value: String,
    pub key_range: Range<usize>,
    pub value_range: Range<usize>,
}

fn is_key(key: &str) -> bool {
    key.split('.').all(|part| {
        let mut chars = part.chars();
        chars
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
            && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
    })
}

/// Reads one quoted value at `start` of `line`: its text with `\"` and
/// `\\` unescaped (other escapes kept, 24.2.1) and where it ends.
fn quoted(line: &str) -> Option<(String, usize)> {
    let rest = line.strip_prefix('"')?;
    let mut value = String::new();
    let mut chars = rest.char_indices();
    while let Some((at, c)) = chars.next() {
        match c {
            '"' => return Some((value, at + 2)),
            '\\' => match chars.next() {
                Some((_, '"')) => value.push('"'),
                Some((_, '\\')) => value.push('\\'),
                Some((_, other)) => {
                    value.push('\\');
                    value.push(other);
                }
                None => return None,
            },
            _ => value.push(c),
        }
    }
    None
}

pub fn parse_manifest(text: &str) -> (Vec<ManifestField>, Vec<Diagnostic>) {
    let mut fields: Vec<ManifestField> = Vec::new();
    let mut diagnostics = Vec::new();
    let mut offset = 0;
    for line in text.split_inclusive('\n') {
        let start = offset;
        offset += line.len();
        let content = line.trim_end_matches(['\n', '\r']);
        if content.trim().is_empty() || content.starts_with('#') {
            continue;
        }
        let syntax_error = |message: &str| {
            Diagnostic::error(
                "manifest-syntax",
                start..start + content.len(),
                format!("{message} (MDL 1.4 section 24.2.1)"),
            )
        };
        if content.starts_with([' ', '\t']) {
            // A continuation of the previous value.
            let indent = content.len() - content.trim_start().len();
            match (quoted(content.trim_start()), fields.last_mut()) {
                (Some((more, end)), Some(field)) if content[indent + end..].trim().is_empty() => {
                    field.value.push_str(&more);
                    field.value_range.end = start + indent + end;
                }
                (_, None) => diagnostics.push(syntax_error(
                    "a continuation line needs a key line before it",
                )),
                _ => diagnostics.push(syntax_error("a continuation line holds one quoted string")),
            }
            continue;
        }
        let Some((key, rest)) = content.split_once('=') else {
            diagnostics.push(syntax_error(
                "a manifest line is `key = \"value\"`, a comment starting with `#`, or empty",
            ));
            continue;
        };
        let key_trimmed = key.trim_end();
        if !is_key(key_trimmed) {
            diagnostics.push(syntax_error(&format!(
                "`{key_trimmed}` is no manifest key: identifiers separated by dots"
            )));
            continue;
        }
        let value_start = key.len() + 1 + (rest.len() - rest.trim_start().len());
        match quoted(rest.trim_start()) {
            Some((value, end)) if content[value_start + end..].trim().is_empty() => {
                fields.push(ManifestField {
                    key: key_trimmed.to_string(),
                    value,
                    key_range: start..start + key_trimmed.len(),
                    value_range: start + value_start..start + value_start + end,
                })
            }
            _ => diagnostics.push(syntax_error("the value is a string in double quotes")),
        }
    }
    (fields, diagnostics)
}

fn semantic_version(text: &str) -> Option<semver::Version> {
    semver::Version::parse(text)
        .ok()
        .filter(|version| version.build.is_empty())
}

fn valid_date(text: &str) -> bool {
    let date = text.split(',').next().unwrap_or("").trim();
    let parts: Vec<&str> = date.split('-').collect();
    matches!(parts.as_slice(), [y, m, d] if y.len() == 4 && m.len() == 2 && d.len() == 2
        && y.parse::<u32>().is_ok()
        && m.parse::<u32>().is_ok_and(|m| (1..=12).contains(&m))
        && d.parse::<u32>().is_ok_and(|d| (1..=31).contains(&d)))
}

/// The export keys of 24.2.2 and which declarations they list.
fn export_key(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    index: usize,
    kind: ItemKind,
) -> Option<&'static str> {
    Some(match kind {
        ItemKind::Function => {
            let signature = function_signature(db, workspace, ItemRef { file, index });
            if signature.is_some_and(|s| s.result == Type::Material) {
                "exports.material"
            } else {
                "exports.function"
            }
        }
        ItemKind::Variant => {
            let range = crate::hir::item_range(db, file, index);
            let root = parse_file(db, file).tree.root_node();
            let node = root.descendant_for_byte_range(range.start, range.end)?;
            let text = file.text(db);
            let is_material = node
                .field(field::RETURN_TYPE)
                .is_some_and(|ty| &text[ty.byte_range()] == "material");
            if is_material {
                "exports.material"
            } else {
                "exports.function"
            }
        }
        ItemKind::Struct => "exports.struct",
        ItemKind::Enum => "exports.enum",
        ItemKind::Constant => "exports.const",
        ItemKind::Annotation => "exports.annotation",
        _ => return None,
    })
}

/// The diagnostics of an archive's manifest against the modules it holds.
#[salsa::tracked(returns(ref))]
pub fn manifest_diagnostics(
    db: &dyn Db,
    workspace: Workspace,
    manifest: SourceFile,
    modules: Vec<SourceFile>,
) -> Vec<Diagnostic> {
    let text = manifest.text(db);
    let (fields, mut diagnostics) = parse_manifest(text);
    let mut by_key: BTreeMap<&str, Vec<&ManifestField>> = BTreeMap::new();
    for field in &fields {
        by_key.entry(field.key.as_str()).or_default().push(field);
    }
    let start = 0..0;
    let once = |key: &str,
                mandatory: bool,
                diagnostics: &mut Vec<Diagnostic>|
     -> Option<&ManifestField> {
        let found = by_key.get(key).map(Vec::as_slice).unwrap_or(&[]);
        match found {
            [] if mandatory => diagnostics.push(Diagnostic::error(
                "manifest-missing-field",
                start.clone(),
                format!("the manifest lacks its mandatory `{key}` field (MDL 1.4 section 24.2.2)"),
            )),
            [] => {}
            [_, extra, ..] => diagnostics.push(
                Diagnostic::error(
                    "manifest-duplicate-field",
                    extra.key_range.clone(),
                    format!("the manifest has one `{key}` field at most (MDL 1.4 section 24.2)"),
                )
                .with_related(
                    manifest,
                    found[0].key_range.clone(),
                    "the first one",
                ),
            ),
            [_] => {}
        }
        found.first().copied()
    };

    let archive_version = once("mdl", true, &mut diagnostics).and_then(|field| {
        let version = MdlVersion::parse(&field.value);
        if version.is_none() {
            diagnostics.push(Diagnostic::error(
                "manifest-invalid-value",
                field.value_range.clone(),
                "`mdl` is an MDL version such as \"1.4\" (MDL 1.4 sections 4.1 and 24.2.2)",
            ));
        }
        version.map(|version| (version, field.value_range.clone()))
    });
    if let Some(field) = once("version", true, &mut diagnostics)
        && semantic_version(&field.value).is_none()
    {
        diagnostics.push(Diagnostic::error(
            "manifest-invalid-value",
            field.value_range.clone(),
            "`version` follows Semantic Versioning 2.0.0, pre-release labels allowed and build metadata not, such as \"1.0.0-alpha.1\" (MDL 1.4 section 24.2.2)",
        ));
    }
    for field in by_key.get("dependency").into_iter().flatten() {
        let valid = field.value.split_once(' ').is_some_and(|(name, version)| {
            name.split('.').all(|part| {
                !part.is_empty() && part.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            }) && semantic_version(version).is_some()
        });
        if !valid {
            diagnostics.push(Diagnostic::error(
                "manifest-invalid-value",
                field.value_range.clone(),
                "a dependency is an archive name without `.mdr`, a space and a semantic version, such as \"other_package.example_archive 1.2.3\" (MDL 1.4 section 24.2.2)",
            ));
        }
    }
    for key in ["copyright_notice", "description", "created", "modified"] {
        if let Some(field) = once(key, false, &mut diagnostics)
            && matches!(key, "created" | "modified")
            && !valid_date(&field.value)
        {
            diagnostics.push(Diagnostic::error(
                "manifest-invalid-value",
                field.value_range.clone(),
                format!("`{key}` is a date `YYYY-MM-DD`, optionally followed by `, ` and a note (MDL 1.4 section 24.2.3)"),
            ));
        }
    }

    // The module and export lists, correct and complete (24.2.2).
    let mut actual: BTreeMap<&'static str, BTreeSet<String>> = BTreeMap::new();
    for module in &modules {
        let Some(location) = file_location(db, workspace, *module) else {
            continue;
        };
        let name = location.module_name();
        actual.entry("module").or_default().insert(name.clone());
        if let (Some((archive, range)), Some(version)) =
            (&archive_version, *file_version(db, *module))
            && version > *archive
        {
            diagnostics.push(Diagnostic::error(
                "archive-version",
                range.clone(),
                format!("the archive declares MDL {archive}, but its module `{name}` is MDL {version}; an archive may not hold modules of a higher version (MDL 1.4 section 24.2.2)"),
            ));
        }
        for (index, item) in module_items(db, *module).items.iter().enumerate() {
            if item.exported
                && let Some(key) = export_key(db, workspace, *module, index, item.kind)
            {
                actual
                    .entry(key)
                    .or_default()
                    .insert(format!("{name}::{}", item.name));
            }
        }
    }
    for key in [
        "module",
        "exports.function",
        "exports.material",
        "exports.struct",
        "exports.enum",
        "exports.const",
        "exports.annotation",
    ] {
        let listed: BTreeMap<&str, &ManifestField> = by_key
            .get(key)
            .into_iter()
            .flatten()
            .map(|field| (field.value.as_str(), *field))
            .collect();
        let present = actual.get(key).cloned().unwrap_or_default();
        let code = if key == "module" {
            "manifest-module-list"
        } else {
            "manifest-export-list"
        };
        for (value, field) in &listed {
            if !present.contains(*value) {
                let message = format!(
                    "the archive has no {} `{value}`; the list must be correct (MDL 1.4 section 24.2.2)",
                    key.trim_start_matches("exports.")
                );
                diagnostics.push(if code == "manifest-module-list" {
                    Diagnostic::error("manifest-module-list", field.value_range.clone(), message)
                } else {
                    Diagnostic::error("manifest-export-list", field.value_range.clone(), message)
                });
            }
        }
        for missing in present
            .iter()
            .filter(|value| !listed.contains_key(value.as_str()))
        {
            let message = format!(
                "the manifest lacks `{key}=\"{missing}\"`; the list must be complete (MDL 1.4 section 24.2.2)"
            );
            diagnostics.push(if code == "manifest-module-list" {
                Diagnostic::error("manifest-module-list", start.clone(), message)
            } else {
                Diagnostic::error("manifest-export-list", start.clone(), message)
            });
        }
    }
    diagnostics
}
