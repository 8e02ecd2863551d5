//! The meaning of the standard annotations (section 18): ranges, dates,
//! versions and dependencies, and uses of deprecated declarations. Each
//! finding is a warning: an annotation is metadata, and section 14 treats a
//! wrong one as ignored, not as an error of the module.

use crate::syntax::{NodeExt, field, kind};
use std::cmp::Ordering;

use tree_sitter::Node;

use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::hir::SyntaxContext;
use crate::hir::annotations::{
    AnnotationUse, annotation_uses, int_argument, item_deprecation, string_argument,
};
use crate::hir::const_eval::{ConstValue, evaluate};
use crate::hir::resolve::Definition;
use crate::input::{SourceFile, Workspace};
use crate::modules::{ModuleRef, file_location, module_imports};
use crate::syntax::parse_file;
use crate::types::ItemRef;

/// The annotation checks of one unit (see `check::unit_diagnostics`).
pub fn check_unit(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    tree: &tree_sitter::Tree,
) -> Vec<Diagnostic> {
    let file = context.file;
    let mut blocks = Vec::new();
    crate::syntax::preorder(tree, |node| {
        if node.node_kind() == kind::ANNOTATION_BLOCK {
            blocks.push(node);
        }
        !node.is_error()
    });
    let mut out = Vec::new();
    for block in blocks {
        let uses = annotation_uses(db, workspace, context, block);
        check_placement(block, &uses, &mut out);
        check_ranges(db, workspace, context, block, &uses, &mut out);
        for annotation in &uses {
            if annotation.is_standard("created") || annotation.is_standard("modified") {
                check_date(annotation, &mut out);
            }
            if annotation.is_standard("version") {
                check_version(annotation, &mut out);
            }
            if annotation.is_standard("dependency") {
                check_dependency(db, workspace, file, annotation, &mut out);
            }
        }
    }
    check_deprecated_uses(db, workspace, context, &mut out);
    let root = tree.root_node();
    let mut cursor = root.walk();
    for declaration in root
        .named_children(&mut cursor)
        .filter(|node| node.node_kind() == kind::FUNCTION_DECLARATION)
    {
        out.extend(crate::hir::enable_if::check_declaration(
            db,
            workspace,
            context,
            declaration,
        ));
    }
    out
}

/// What an annotation block annotates (section 14.1).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Annotated {
    Module,
    Package,
    Function,
    ReturnValue,
    Parameter,
    Type,
    Field,
    Value,
    Variable,
}

fn annotated(block: Node) -> Option<Annotated> {
    let parent = block.parent()?;
    Some(match parent.node_kind() {
        kind::MODULE_ANNOTATION => Annotated::Module,
        kind::PACKAGE_ANNOTATION => Annotated::Package,
        "function_declaration" | "function_variant"
            if parent
                .field(field::RETURN_ANNOTATIONS)
                .is_some_and(|b| b.id() == block.id()) =>
        {
            Annotated::ReturnValue
        }
        kind::FUNCTION_DECLARATION | kind::FUNCTION_VARIANT => Annotated::Function,
        kind::PARAMETER => Annotated::Parameter,
        kind::STRUCT_DECLARATION | kind::ENUM_DECLARATION => Annotated::Type,
        kind::FIELD_DECLARATION => Annotated::Field,
        kind::ENUMERATOR => Annotated::Value,
        _ => Annotated::Variable,
    })
}

/// Where the standard annotations mean something (section 18): a range or
/// `enable_if` on a parameter (or field), a thumbnail on a material or
/// function, a version or dependency on the module. Elsewhere they are
/// ignored, which the author should know.
fn check_placement(block: Node, uses: &[AnnotationUse], out: &mut Vec<Diagnostic>) {
    let Some(place) = annotated(block) else {
        return;
    };
    for annotation in uses.iter().filter(|a| a.standard) {
        let (allowed, what): (&[Annotated], &str) = match annotation.name.as_str() {
            "soft_range" | "hard_range" => (
                &[Annotated::Parameter, Annotated::Field, Annotated::Variable],
                "a parameter, field or variable",
            ),
            "enable_if" => (&[Annotated::Parameter], "a parameter"),
            "thumbnail" => (&[Annotated::Function], "a material or function"),
            "version" | "dependency" => (&[Annotated::Module], "the module (`module [[ ... ]];`)"),
            _ => continue,
        };
        if !allowed.contains(&place) {
            out.push(Diagnostic::warning(
                "misplaced-annotation",
                annotation.range.clone(),
                format!(
                    "`{}` annotates {what} and is ignored here (MDL 1.4 sections 14.1, 18)",
                    annotation.written
                ),
            ));
        }
    }
}

/// The numbers of a scalar, vector or color value, component-wise.
fn components(value: &ConstValue) -> Option<Vec<f64>> {
    match value {
        ConstValue::Int(v) => Some(vec![f64::from(*v)]),
        ConstValue::Float(v) => Some(vec![f64::from(*v)]),
        ConstValue::Double(v) => Some(vec![*v]),
        ConstValue::Color(rgb) => Some(rgb.iter().map(|c| f64::from(*c)).collect()),
        ConstValue::Vector(elements) => elements
            .iter()
            .map(|e| components(e).and_then(|c| c.first().copied()))
            .collect(),
        _ => None,
    }
}

fn range_of(annotation: &AnnotationUse) -> Option<(Vec<f64>, Vec<f64>)> {
    let min = components(annotation.argument("min")?.value.as_ref()?)?;
    let max = components(annotation.argument("max")?.value.as_ref()?)?;
    (min.len() == max.len()).then_some((min, max))
}

/// `soft_range` and `hard_range`: min not above max, the soft range inside
/// the hard one, and a parameter's constant default inside the hard range.
fn check_ranges(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    block: Node,
    uses: &[AnnotationUse],
    out: &mut Vec<Diagnostic>,
) {
    let mut hard = None;
    let mut soft = None;
    for annotation in uses {
        let is_hard = annotation.is_standard("hard_range");
        if !is_hard && !annotation.is_standard("soft_range") {
            continue;
        }
        let Some((min, max)) = range_of(annotation) else {
            continue;
        };
        if min.iter().zip(&max).any(|(a, b)| a > b) {
            out.push(Diagnostic::warning(
                "invalid-range",
                annotation.range.clone(),
                format!(
                    "`{}`: the minimum is above the maximum (MDL 1.4 section 18)",
                    annotation.written
                ),
            ));
            continue;
        }
        if is_hard {
            hard = Some((annotation, min, max));
        } else {
            soft = Some((annotation, min, max));
        }
    }
    let Some((hard_annotation, hard_min, hard_max)) = hard else {
        return;
    };
    let inside = |values: &[f64]| {
        values.len() == hard_min.len()
            && values
                .iter()
                .zip(hard_min.iter().zip(&hard_max))
                .all(|(v, (low, high))| low <= v && v <= high)
    };
    if let Some((soft_annotation, soft_min, soft_max)) = &soft
        && (!inside(soft_min) || !inside(soft_max))
    {
        out.push(
            Diagnostic::warning(
                "soft-range-outside-hard-range",
                soft_annotation.range.clone(),
                "the soft range reaches outside the hard range, whose bounds cannot be exceeded (MDL 1.4 section 18)",
            )
            .with_related(context.file, hard_annotation.range.clone(), "the hard range"),
        );
    }
    let Some(default) = block
        .parent()
        .filter(|parent| parent.node_kind() == kind::PARAMETER)
        .and_then(|parameter| parameter.field(field::DEFAULT))
    else {
        return;
    };
    let Some(value) = evaluate(db, workspace, context, default)
        .ok()
        .flatten()
        .as_ref()
        .and_then(components)
    else {
        return;
    };
    // A scalar default against a vector range compares with each
    // component.
    let value = if value.len() == 1 && hard_min.len() > 1 {
        vec![value[0]; hard_min.len()]
    } else {
        value
    };
    // A range of another shape than the default is the annotation
    // resolution's business (`annotation-mismatch`), not a range problem.
    if value.len() == hard_min.len() && !inside(&value) {
        out.push(
            Diagnostic::warning(
                "default-outside-range",
                default.byte_range(),
                "the default is outside the parameter's hard range (MDL 1.4 section 18)",
            )
            .with_related(
                context.file,
                hard_annotation.range.clone(),
                "the hard range",
            ),
        );
    }
}

/// `created` and `modified` name a day of the calendar.
fn check_date(annotation: &AnnotationUse, out: &mut Vec<Diagnostic>) {
    let (Some(year), Some(month), Some(day)) = (
        int_argument(annotation, "year"),
        int_argument(annotation, "month"),
        int_argument(annotation, "day"),
    ) else {
        return;
    };
    let leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
    let days_in_month = match month {
        1 | 3 | 5 | 7 | 8 | 10 | 12 => 31,
        4 | 6 | 9 | 11 => 30,
        2 if leap => 29,
        2 => 28,
        _ => 0,
    };
    if year < 1 || !(1..=days_in_month).contains(&day) {
        out.push(Diagnostic::warning(
            "invalid-date",
            annotation.range.clone(),
            format!(
                "{year}-{month:02}-{day:02} is not a date of the calendar (MDL 1.4 section 18)"
            ),
        ));
    }
}

/// The version an annotation states, as Semantic Versioning 2.0.0 reads it.
fn stated_version(annotation: &AnnotationUse) -> Result<Option<semver::Version>, String> {
    let (Some(major), Some(minor), Some(patch)) = (
        int_argument(annotation, "major"),
        int_argument(annotation, "minor"),
        int_argument(annotation, "patch"),
    ) else {
        return Ok(None);
    };
    if major < 0 || minor < 0 || patch < 0 {
        return Err("version numbers cannot be negative".to_string());
    }
    let prerelease = string_argument(annotation, "prerelease").unwrap_or("");
    let text = if prerelease.is_empty() {
        format!("{major}.{minor}.{patch}")
    } else {
        format!("{major}.{minor}.{patch}-{prerelease}")
    };
    semver::Version::parse(&text)
        .map(Some)
        .map_err(|_| format!("`{prerelease}` is not a pre-release of Semantic Versioning 2.0.0"))
}

fn check_version(annotation: &AnnotationUse, out: &mut Vec<Diagnostic>) {
    if let Err(problem) = stated_version(annotation) {
        out.push(Diagnostic::warning(
            "invalid-version-annotation",
            annotation.range.clone(),
            format!("{problem} (MDL 1.4 section 18)"),
        ));
    }
}

/// `anno::dependency`: the module is imported, and its `anno::version`
/// satisfies the dependency: the same major number and an equal or higher
/// minor, patch and pre-release (section 18).
fn check_dependency(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    annotation: &AnnotationUse,
    out: &mut Vec<Diagnostic>,
) {
    let Some(module_name) = string_argument(annotation, "module_name") else {
        return;
    };
    let required = match stated_version(annotation) {
        Ok(Some(version)) => version,
        Ok(None) => return,
        Err(problem) => {
            out.push(Diagnostic::warning(
                "invalid-version-annotation",
                annotation.range.clone(),
                format!("{problem} (MDL 1.4 section 18)"),
            ));
            return;
        }
    };
    let wanted = module_name.trim_start_matches("::");
    let import = module_imports(db, workspace, file)
        .iter()
        .find(|import| import.path.qualifier().trim_start_matches("::") == wanted);
    let Some(import) = import else {
        out.push(Diagnostic::warning(
            "dependency-not-imported",
            annotation.range.clone(),
            format!(
                "`{module_name}` is not imported by this module; a dependency names a module of an import declaration (MDL 1.4 section 18)"
            ),
        ));
        return;
    };
    let target = match &import.target {
        Ok(ModuleRef::File(target)) => *target,
        Ok(ModuleRef::Standard(_)) => {
            out.push(Diagnostic::warning(
                "unsatisfied-dependency",
                annotation.range.clone(),
                "the standard modules are versioned by the MDL version and cannot be listed as dependencies (MDL 1.4 section 18)",
            ));
            return;
        }
        Err(_) => return,
    };
    let module = file_location(db, workspace, target).map_or_else(
        || module_name.to_string(),
        |location| location.module_name(),
    );
    match module_version(db, workspace, target) {
        None => out.push(
            Diagnostic::warning(
                "unsatisfied-dependency",
                annotation.range.clone(),
                format!(
                    "`{module}` declares no `anno::version`, so the dependency on {required} cannot be satisfied (MDL 1.4 section 18)"
                ),
            ),
        ),
        Some(actual) if !satisfies(&actual, &required) => out.push(
            Diagnostic::warning(
                "unsatisfied-dependency",
                annotation.range.clone(),
                format!(
                    "`{module}` is version {actual}, which does not satisfy the dependency on {required}: it needs major version {} and at least {required} (MDL 1.4 section 18)",
                    required.major
                ),
            ),
        ),
        Some(_) => {}
    }
}

fn satisfies(actual: &semver::Version, required: &semver::Version) -> bool {
    actual.major == required.major && actual.cmp_precedence(required) != Ordering::Less
}

/// The version in a module's `module [[ anno::version(...) ]]`.
fn module_version(db: &dyn Db, workspace: Workspace, file: SourceFile) -> Option<semver::Version> {
    let context = SyntaxContext::of_file(db, workspace, file);
    let root = parse_file(db, file).tree.root_node();
    let mut cursor = root.walk();
    let block = root
        .named_children(&mut cursor)
        .find(|node| node.node_kind() == kind::MODULE_ANNOTATION)?
        .field(field::ANNOTATIONS)?;
    annotation_uses(db, workspace, context, block)
        .iter()
        .find(|annotation| annotation.is_standard("version"))
        .and_then(|annotation| stated_version(annotation).ok().flatten())
}

/// Section 18: `deprecated` "can be used ... by the compiler to warn a
/// user about the use of deprecated elements".
fn check_deprecated_uses(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    out: &mut Vec<Diagnostic>,
) {
    for reference in &context.names.references {
        let Ok(Definition::Item {
            file: origin,
            index,
        }) = &reference.resolution
        else {
            continue;
        };
        let item = ItemRef {
            file: *origin,
            index: *index,
        };
        let Some(description) = item_deprecation(db, workspace, item) else {
            continue;
        };
        let why = if description.is_empty() {
            String::new()
        } else {
            format!(": {description}")
        };
        out.push(
            Diagnostic::warning(
                "deprecated",
                reference.range.clone(),
                format!("`{}` is deprecated{why}", reference.name),
            )
            .with_related_item(*origin, *index, "deprecated here"),
        );
    }
}
