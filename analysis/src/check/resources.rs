//! Resources (sections 2.2-2.5, 6.12-6.14, 18, Appendix B): the files that
//! texture, light profile and BSDF measurement constructors and
//! `anno::thumbnail` name, resolved like module files (2.2) relative to the
//! module, with their extensions, uv-tileset markers and file formats; and
//! where resource types may be used at all.

use crate::syntax::{NodeExt, field, kind};
use std::collections::BTreeMap;
use std::ops::Range;

use tree_sitter::Node;

use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::hir::SyntaxContext;
use crate::hir::annotations::annotation_uses;
use crate::hir::const_eval::{ConstValue, evaluate};
use crate::hir::signatures::lower_type;
use crate::input::{ResourceFile, Workspace};
use crate::modules::file_location;
use crate::modules::file_resolution::{
    CurrentModule, FileListing, FileResolutionError, resolve_file_path,
};
use crate::types::{TextureShape, Type};

use super::tileset::{self, ResolvedTile, ResolvedTileset, TilesetPathError};

/// What a file path names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum ResourceKind {
    Texture(TextureShape),
    LightProfile,
    BsdfMeasurement,
    Thumbnail,
}

impl ResourceKind {
    fn of(ty: &Type) -> Option<ResourceKind> {
        match ty {
            Type::Texture(shape) => Some(ResourceKind::Texture(*shape)),
            Type::LightProfile => Some(ResourceKind::LightProfile),
            Type::BsdfMeasurement => Some(ResourceKind::BsdfMeasurement),
            _ => None,
        }
    }

    fn describe(self) -> &'static str {
        match self {
            ResourceKind::Texture(_) => "texture",
            ResourceKind::LightProfile => "light profile",
            ResourceKind::BsdfMeasurement => "BSDF measurement",
            ResourceKind::Thumbnail => "thumbnail",
        }
    }

    /// The extensions of sections 2.3-2.5 (and 18 for thumbnails).
    fn extensions(self) -> &'static [&'static str] {
        match self {
            ResourceKind::Texture(TextureShape::Ptex) => &["ptx"],
            ResourceKind::Texture(_) => &["png", "exr", "jpg", "jpeg", "ptx"],
            ResourceKind::LightProfile => &["ies"],
            ResourceKind::BsdfMeasurement => &["mbsdf"],
            ResourceKind::Thumbnail => &["png", "jpg", "jpeg"],
        }
    }

    fn section(self) -> &'static str {
        match self {
            ResourceKind::Texture(_) => "2.3, 6.12.1",
            ResourceKind::LightProfile => "2.4, 6.13.1",
            ResourceKind::BsdfMeasurement => "2.5, 6.14.1",
            ResourceKind::Thumbnail => "18",
        }
    }
}

/// A file path written in the module.
struct Reference {
    kind: ResourceKind,
    path: String,
    /// The string literal.
    range: Range<usize>,
}

/// The resource checks of one unit (see `check::unit_diagnostics`).
pub fn check_unit(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    tree: &tree_sitter::Tree,
    types: &crate::hir::infer::FileTypes,
) -> Vec<Diagnostic> {
    let file = context.file;
    let mut out = Vec::new();
    let mut references = Vec::new();
    let mut nodes = Vec::new();
    // A let-expression's variables may have resource types (6.12-6.14);
    // its parent is known here, where `Node::parent` would search the tree.
    let mut let_variables = std::collections::HashSet::new();
    crate::syntax::preorder_with_ancestors(tree, |node, ancestors| {
        if matches!(
            node.node_kind(),
            kind::CALL_EXPRESSION
                | kind::PARAMETER
                | kind::ANNOTATION_BLOCK
                | kind::VARIABLE_DECLARATION
                | kind::CONSTANT_DECLARATION
                | kind::FIELD_DECLARATION
                | kind::FUNCTION_DECLARATION
                | kind::ARRAY_TYPE
        ) {
            nodes.push(node);
            if node.node_kind() == kind::VARIABLE_DECLARATION
                && ancestors
                    .last()
                    .is_some_and(|parent| parent.node_kind() == kind::LET_EXPRESSION)
            {
                let_variables.insert(node.id());
            }
        }
        !node.is_error()
    });
    for node in nodes {
        match node.node_kind() {
            kind::CALL_EXPRESSION => {
                references.extend(constructor_path(db, workspace, context, node));
                check_name_is_literal(context, types, node, &mut out);
            }
            kind::PARAMETER => {
                references.extend(parameter_default_path(db, workspace, context, node));
                check_parameter_use(db, workspace, context, node, &mut out);
            }
            kind::ANNOTATION_BLOCK => {
                references.extend(thumbnail_references(db, workspace, context, node));
            }
            kind::VARIABLE_DECLARATION if let_variables.contains(&node.id()) => {}
            _ => check_type_use(db, workspace, context, node, &mut out),
        }
    }
    let listing = ResourceListing {
        roots: workspace.resources(db),
        count: workspace.roots(db).len(),
    };
    let current = file_location(db, workspace, file)
        .map(|location| (location.root, location.directory().to_string()));
    for reference in references {
        check_reference(&listing, current.as_ref(), &reference, &mut out);
    }
    out
}

/// `anno::thumbnail("m.png")` in an annotation block.
fn thumbnail_references(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    block: Node,
) -> Vec<Reference> {
    annotation_uses(db, workspace, context, block)
        .into_iter()
        .filter(|annotation| annotation.is_standard("thumbnail"))
        .filter_map(|annotation| {
            let argument = annotation.argument("name")?;
            let (Some(ConstValue::String(path)), Some(range)) = (&argument.value, &argument.range)
            else {
                return None;
            };
            Some(Reference {
                kind: ResourceKind::Thumbnail,
                path: path.clone(),
                range: range.clone(),
            })
        })
        .collect()
}

/// The resource paths of a file that resolve to a file (not tilesets):
/// the literal's range, the search root and the canonical path. These are
/// every file whose contents the resource checks read, so a host that
/// lists resources by name hands over the heads of these alone.
pub fn resolved_paths(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    tree: &tree_sitter::Tree,
) -> Vec<(Range<usize>, usize, String)> {
    let mut nodes = Vec::new();
    crate::syntax::preorder(tree, |node| {
        if matches!(
            node.node_kind(),
            kind::CALL_EXPRESSION | kind::PARAMETER | kind::ANNOTATION_BLOCK
        ) {
            nodes.push(node);
        }
        !node.is_error()
    });
    let references: Vec<Reference> = nodes
        .into_iter()
        .flat_map(|node| match node.node_kind() {
            kind::CALL_EXPRESSION => constructor_path(db, workspace, context, node)
                .into_iter()
                .collect(),
            kind::PARAMETER => parameter_default_path(db, workspace, context, node)
                .into_iter()
                .collect(),
            _ => thumbnail_references(db, workspace, context, node),
        })
        .collect();
    references
        .into_iter()
        .filter(|reference| !reference.path.is_empty())
        .filter_map(|reference| {
            let (root, canonical) = resolve_path(db, workspace, context.file, &reference.path)?;
            Some((reference.range, root, canonical))
        })
        .collect()
}

/// Where a resource path written in `file` resolves (section 2.2): the
/// search root's index and the canonical path.
pub fn resolve_path(
    db: &dyn Db,
    workspace: Workspace,
    file: crate::input::SourceFile,
    path: &str,
) -> Option<(usize, String)> {
    let listing = ResourceListing {
        roots: workspace.resources(db),
        count: workspace.roots(db).len(),
    };
    let current = file_location(db, workspace, file);
    let current = current.map(|location| CurrentModule {
        root: location.root,
        directory: location.directory(),
    });
    let found = resolve_file_path(&listing, current, path).ok()?;
    Some((found.root, found.canonical))
}

/// The tiles of the uv-tileset `path` written in `file` (2.3): each
/// tile's (u, v) index and the canonical path of its file, in the search
/// root that holds them; `None` where no file matches or two files map to
/// one tile. With `frame`, a sequence marker in the name matches that
/// frame.
pub fn resolve_tileset(
    db: &dyn Db,
    workspace: Workspace,
    file: crate::input::SourceFile,
    path: &str,
    frame: Option<u32>,
) -> Option<ResolvedTileset> {
    let current = file_location(db, workspace, file);
    let current = current.map(|location| CurrentModule {
        root: location.root,
        directory: location.directory(),
    });
    let found = tileset::find_tiles(workspace.resources(db), current, path, frame).ok()??;
    let mut tiles = Vec::with_capacity(found.tiles.len());
    for ((u, v), mut files) in found.tiles {
        if files.len() != 1 {
            return None;
        }
        let canonical = files.pop()?;
        tiles.push(ResolvedTile { u, v, canonical });
    }
    Some(ResolvedTileset {
        root: found.root,
        tiles,
    })
}

/// The name argument of a resource constructor, positional or named.
fn name_argument<'tree>(call: Node<'tree>, text: &str) -> Option<Node<'tree>> {
    let arguments = call.field(field::ARGUMENTS)?;
    let mut cursor = arguments.walk();
    let first = arguments.named_children(&mut cursor).find(|argument| {
        argument.node_kind() != kind::NAMED_ARGUMENT
            || argument
                .field(field::NAME)
                .is_some_and(|name| &text[name.byte_range()] == "name")
    })?;
    if first.node_kind() == kind::NAMED_ARGUMENT {
        first.field(field::VALUE)
    } else {
        Some(first)
    }
}

/// Section 6.12.1: a resource constructor's file name is a string literal,
/// so that every resource a module uses is known without running it.
/// NVIDIA's compiler rejects any other expression
/// (`RESOURCE_NAME_NOT_LITERAL`).
fn check_name_is_literal(
    context: SyntaxContext<'_>,
    types: &crate::hir::infer::FileTypes,
    call: Node,
    out: &mut Vec<Diagnostic>,
) {
    let Some(function) = call.field(field::FUNCTION) else {
        return;
    };
    let is_resource = function.node_kind() == kind::BUILTIN_TYPE
        && Type::builtin(&context.text[function.byte_range()])
            .is_some_and(|ty| ResourceKind::of(&ty).is_some());
    if !is_resource {
        return;
    }
    // A name that is no string at all is the type check's to report.
    if let Some(name) = name_argument(call, context.text)
        && !matches!(
            name.node_kind(),
            kind::STRING_LITERAL | kind::CONCATENATED_STRING
        )
        && types
            .type_of(&name.byte_range())
            .is_none_or(|ty| *ty == Type::String)
    {
        out.push(Diagnostic::error(
            "resource-path-not-literal",
            name.byte_range(),
            format!(
                "the file name of `{}` must be a string literal: resources are found when the module is loaded, not computed (MDL 1.4 section 6.12.1)",
                &context.text[function.byte_range()]
            ),
        ));
    }
}

/// `texture_2d("a.png", ...)`: the name argument, where it is a literal.
fn constructor_path(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    call: Node,
) -> Option<Reference> {
    let function = call.field(field::FUNCTION)?;
    if function.node_kind() != kind::BUILTIN_TYPE {
        return None;
    }
    let kind = ResourceKind::of(&Type::builtin(&context.text[function.byte_range()])?)?;
    let value = name_argument(call, context.text)?;
    literal_path(db, workspace, context, value).map(|path| Reference {
        kind,
        path,
        range: value.byte_range(),
    })
}

/// Section 6.12.1 with 12: a string literal as the default of a resource
/// parameter constructs the resource.
fn parameter_default_path(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    parameter: Node,
) -> Option<Reference> {
    let ty = lower_type(db, workspace, context, parameter.field(field::TYPE)?);
    let kind = ResourceKind::of(&ty)?;
    let default = parameter.field(field::DEFAULT)?;
    if !matches!(
        default.node_kind(),
        kind::STRING_LITERAL | kind::CONCATENATED_STRING
    ) {
        return None;
    }
    literal_path(db, workspace, context, default).map(|path| Reference {
        kind,
        path,
        range: default.byte_range(),
    })
}

/// The path of a string literal argument; a path computed otherwise is
/// not a literal, which 6.12.1 requires (the type check reports the
/// parameter type), and is not followed here.
fn literal_path(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    node: Node,
) -> Option<String> {
    if !matches!(
        node.node_kind(),
        kind::STRING_LITERAL | kind::CONCATENATED_STRING
    ) {
        return None;
    }
    match evaluate(db, workspace, context, node).ok()?? {
        ConstValue::String(path) => Some(path),
        _ => None,
    }
}

/// The resource files below the search roots.
struct ResourceListing<'a> {
    roots: &'a [BTreeMap<String, ResourceFile>],
    count: usize,
}

impl FileListing for ResourceListing<'_> {
    fn root_count(&self) -> usize {
        self.count
    }

    fn contains(&self, root: usize, canonical: &str) -> bool {
        self.roots
            .get(root)
            .is_some_and(|files| files.contains_key(canonical))
    }
}

impl ResourceListing<'_> {
    fn file(&self, root: usize, canonical: &str) -> Option<&ResourceFile> {
        self.roots.get(root)?.get(canonical)
    }
}

fn check_reference(
    listing: &ResourceListing,
    current: Option<&(usize, String)>,
    reference: &Reference,
    out: &mut Vec<Diagnostic>,
) {
    let path = &reference.path;
    if path.is_empty() {
        // `texture_2d("")`: an invalid reference, a common idiom.
        return;
    }
    let kind = reference.kind;
    let error = |code: &'static str, message: String| {
        if kind == ResourceKind::Thumbnail {
            Diagnostic::warning("invalid-thumbnail", reference.range.clone(), message)
        } else {
            Diagnostic::error(code, reference.range.clone(), message)
        }
    };
    if let Some(bad) = path
        .chars()
        .find(|c| (*c as u32) < 32 || *c as u32 == 127 || *c == ':' || *c == '\\')
    {
        out.push(error(
            "invalid-resource-path",
            format!(
                "a file path cannot contain {:?}: control codes, `:` and `\\` are not allowed (MDL 1.4 section 2.2)",
                bad
            ),
        ));
        return;
    }
    let extension = path
        .rsplit('/')
        .next()
        .and_then(|name| name.rsplit_once('.'))
        .map(|(_, extension)| extension.to_ascii_lowercase());
    let allowed = kind.extensions();
    if !extension.as_deref().is_some_and(|e| allowed.contains(&e)) {
        out.push(error(
            "resource-extension",
            format!(
                "a {} file ends in {} (MDL 1.4 section {})",
                kind.describe(),
                allowed
                    .iter()
                    .map(|e| format!("`.{e}`"))
                    .collect::<Vec<_>>()
                    .join(", "),
                kind.section()
            ),
        ));
        return;
    }
    let current_module = current.map(|(root, directory)| CurrentModule {
        root: *root,
        directory,
    });
    if tileset::marker_of(path).is_some()
        && matches!(kind, ResourceKind::Texture(TextureShape::TwoD))
    {
        check_tileset(listing, current_module, path, &error, out);
        return;
    }
    match resolve_file_path(listing, current_module, path) {
        Ok(found) => {
            if let Some(file) = listing.file(found.root, &found.canonical)
                && let Some(problem) =
                    format_problem(kind, extension.as_deref().unwrap_or(""), file)
            {
                out.push(error(
                    "resource-format",
                    format!("`{path}`: {problem} (MDL 1.4 section {})", kind.section()),
                ));
            }
        }
        Err(problem) => out.push(resolution_error(kind, path, &problem, &error)),
    }
}

fn resolution_error(
    kind: ResourceKind,
    path: &str,
    problem: &FileResolutionError,
    error: &dyn Fn(&'static str, String) -> Diagnostic,
) -> Diagnostic {
    use FileResolutionError::*;
    match problem {
        NotFound { canonical } => missing_resource(error(
            "resource-not-found",
            format!(
                "cannot find the {} file `{path}`: no search path holds `{canonical}` (MDL 1.4 sections 2.2, {})",
                kind.describe(),
                kind.section()
            ),
        )),
        ShadowedStrictRelative { canonical, .. } | ShadowedInCurrentDirectory { canonical, .. } => {
            error(
                "resource-shadowed",
                format!(
                    "`{path}` resolves to `{canonical}` of another search path than the module's, which hides the file beside it (MDL 1.4 section 2.2, checks 1 and 2)"
                ),
            )
        }
        MalformedPath => error(
            "invalid-resource-path",
            format!(
                "`{path}` is not a valid file path: `.` only first and once, `..` only at the start, no empty names (MDL 1.4 section 2.2)"
            ),
        ),
        AboveSearchRoot => error(
            "invalid-resource-path",
            format!("`{path}` leads above the search path (MDL 1.4 section 2.2)"),
        ),
        RelativeWithoutModule => error(
            "invalid-resource-path",
            format!(
                "`{path}` is relative, but the module lies under no search path (MDL 1.4 section 2.2)"
            ),
        ),
    }
}

/// Section 2.3: a uv-tileset names the files whose names match the
/// marker's pattern, in the directory the path resolves to; two files for
/// one tile are an error.
fn check_tileset(
    listing: &ResourceListing,
    current: Option<CurrentModule>,
    path: &str,
    error: &dyn Fn(&'static str, String) -> Diagnostic,
    out: &mut Vec<Diagnostic>,
) {
    let found = match tileset::find_tiles(listing.roots, current, path, None) {
        Ok(found) => found,
        Err(TilesetPathError::RelativeWithoutModule) => {
            out.push(error("invalid-resource-path", format!("`{path}` is relative, but the module lies under no search path (MDL 1.4 section 2.2)")));
            return;
        }
        Err(TilesetPathError::AboveSearchRoot) => {
            out.push(error(
                "invalid-resource-path",
                format!("`{path}` leads above the search path (MDL 1.4 section 2.2)"),
            ));
            return;
        }
    };
    let Some(found) = found else {
        out.push(missing_resource(error(
            "resource-not-found",
            format!("no file matches the uv-tileset `{path}` on the search paths (MDL 1.4 sections 2.2, 2.3)"),
        )));
        return;
    };
    for ((u, v), files) in &found.tiles {
        if files.len() > 1 {
            out.push(error(
                "duplicate-tile",
                format!(
                    "the files {} all map to tile ({u}, {v}) of `{path}` (MDL 1.4 section 2.3)",
                    files
                        .iter()
                        .map(|f| format!("`{f}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
    }
}

/// A resource that no search path holds is a warning, as in NVIDIA's
/// compiler (its `MISSING_RESOURCE`): materials are checked out and
/// shipped without their textures, and the renderer then sees an invalid
/// resource. Section 6.12.1 calls it an error (`docs/diagnostics.md`).
fn missing_resource(mut diagnostic: Diagnostic) -> Diagnostic {
    diagnostic.severity = crate::diagnostic::Severity::Warning;
    diagnostic
}

/// Whether the file's contents are in the format its extension names.
fn format_problem(kind: ResourceKind, extension: &str, file: &ResourceFile) -> Option<String> {
    let head = &file.head;
    let magic_ok = |magic: &[u8]| head.starts_with(magic);
    match extension {
        "png" if !magic_ok(b"\x89PNG\r\n\x1a\n") => Some("the file is not a PNG image".to_string()),
        "jpg" | "jpeg" if !magic_ok(b"\xff\xd8\xff") => {
            Some("the file is not a JPEG image".to_string())
        }
        "exr" if !magic_ok(b"\x76\x2f\x31\x01") => {
            Some("the file is not an OpenEXR image".to_string())
        }
        "ptx" if !magic_ok(b"Ptex") => Some("the file is not a PTEX texture".to_string()),
        "mbsdf" if kind == ResourceKind::BsdfMeasurement => mbsdf_problem(file),
        "ies" if kind == ResourceKind::LightProfile => ies_problem(file),
        _ => None,
    }
}

/// Appendix B: the magic line, printable meta-data lines, then a data
/// block `MBSDF_DATA=`, `MBSDF_DATA_REFLECTION=` or
/// `MBSDF_DATA_TRANSMISSION=` with its type, resolution and the data
/// that fills the file.
fn mbsdf_problem(file: &ResourceFile) -> Option<String> {
    let head = &file.head;
    const MAGIC: &[u8] = b"NVIDIA ARC MBSDF V1\n";
    if !head.starts_with(MAGIC) {
        return Some(
            "an MBSDF file starts with `NVIDIA ARC MBSDF V1` (Appendix B, 23.1)".to_string(),
        );
    }
    let mut at = MAGIC.len();
    let mut blocks = 0;
    loop {
        let Some(line_end) = head[at..].iter().position(|b| *b == b'\n') else {
            // The header reaches past the bytes at hand: nothing more to say.
            return None;
        };
        let line = &head[at..at + line_end];
        at += line_end + 1;
        if line.iter().any(|b| !(32..127).contains(b)) {
            return Some(
                "the MBSDF header has a line that is not printable ASCII (Appendix B, 23.1)"
                    .to_string(),
            );
        }
        match line {
            b"MBSDF_DATA=" | b"MBSDF_DATA_REFLECTION=" | b"MBSDF_DATA_TRANSMISSION=" => {}
            _ if line.ends_with(b"=") && !line.contains(&b'"') => {
                return Some(format!(
                    "`{}` is not a data block identifier of Appendix B, 23.2",
                    String::from_utf8_lossy(line)
                ));
            }
            _ if blocks == 0 => continue,
            _ => {
                return Some(
                    "the data after the first block is not a second block (Appendix B, 23.2)"
                        .to_string(),
                );
            }
        };
        let numbers: Vec<u32> = (0..3)
            .filter_map(|i| {
                let start = at + 4 * i;
                head.get(start..start + 4)
                    .map(|bytes| u32::from_le_bytes(bytes.try_into().expect("four bytes")))
            })
            .collect();
        let [kind, theta, phi] = numbers[..] else {
            return None;
        };
        if kind > 1 {
            return Some(format!(
                "the measurement type is {kind}, but only 0 (scalar) and 1 (RGB) exist (Appendix B, 23.2)"
            ));
        }
        if theta == 0 || phi == 0 {
            return Some(
                "the angular resolutions must be greater than zero (Appendix B, 23.2)".to_string(),
            );
        }
        // The measurement data is not checked against the file's size:
        // the MDL SDK's own example measurements are shorter than
        // n_phi * n_theta^2 samples by a few hundred bytes and load.
        let sample = if kind == 0 { 4u64 } else { 12 };
        let data = u64::from(phi) * u64::from(theta) * u64::from(theta) * sample;
        let block_end = at as u64 + 12 + data;
        blocks += 1;
        if blocks == 2 || block_end >= file.size {
            break;
        }
        // A second block follows directly; read on if it is at hand.
        let Ok(next) = usize::try_from(block_end) else {
            break;
        };
        if next >= head.len() {
            break;
        }
        at = next;
    }
    None
}

/// IES LM-63: the format line, keyword lines, `TILT=`, then the numbers
/// (lamps, lumens, multiplier, vertical and horizontal angle counts,
/// photometric type 1-3, units 1-2, width, length, height; ballast, future
/// use, watts; the angles and the candela values).
fn ies_problem(file: &ResourceFile) -> Option<String> {
    let text = String::from_utf8_lossy(&file.head);
    let mut lines = text.lines();
    let first = lines.next().unwrap_or("").trim();
    if !(first.starts_with("IESNA") || first.starts_with("[")) {
        return Some(
            "an IES file starts with its format line, `IESNA:LM-63-2002` or the like".to_string(),
        );
    }
    let mut tilt = None;
    for line in lines.by_ref() {
        let line = line.trim();
        if let Some(value) = line.strip_prefix("TILT=") {
            tilt = Some(value.to_string());
            break;
        }
    }
    let Some(tilt) = tilt else {
        return Some("an IES file has a `TILT=` line before its photometric data".to_string());
    };
    let rest: String = lines.collect::<Vec<_>>().join(" ");
    let mut numbers = rest.split_whitespace().map(|n| n.parse::<f64>());
    if tilt.trim() == "INCLUDE" {
        // Lamp-to-luminaire geometry, angle count, angles and factors.
        let _geometry = numbers.next();
        let count = numbers.next().and_then(|n| n.ok()).unwrap_or(0.0);
        if !(count >= 0.0 && count.fract() == 0.0 && count.is_finite()) {
            return Some(format!(
                "the IES tilt angle count is {count}, but it must be a whole number of angles"
            ));
        }
        // The count is the file's to claim: the loop ends with the numbers
        // at hand, however large it is.
        let skipped = (count as usize).saturating_mul(2);
        for _ in numbers.by_ref().take(skipped) {}
    }
    let values: Vec<f64> = numbers.by_ref().take(13).filter_map(Result::ok).collect();
    if values.len() < 13 {
        return (file.size as usize <= file.head.len())
            .then(|| "the IES photometric data is incomplete".to_string());
    }
    let (vertical, horizontal) = (values[3], values[4]);
    if vertical < 1.0 || horizontal < 1.0 || vertical.fract() != 0.0 || horizontal.fract() != 0.0 {
        return Some("the IES angle counts must be positive integers".to_string());
    }
    if !(1.0..=3.0).contains(&values[5]) || values[5].fract() != 0.0 {
        return Some(format!(
            "the IES photometric type is {}, but only 1 (C), 2 (B) and 3 (A) exist",
            values[5]
        ));
    }
    if values[6] != 1.0 && values[6] != 2.0 {
        return Some(format!(
            "the IES units type is {}, but only 1 (feet) and 2 (meters) exist",
            values[6]
        ));
    }
    if file.size as usize <= file.head.len() {
        let expected = (vertical + horizontal + vertical * horizontal) as usize;
        let found = numbers.filter(Result::is_ok).count();
        if found < expected {
            return Some(format!(
                "the IES file has {found} angle and candela values, but its counts call for {expected}"
            ));
        }
    }
    None
}

/// Sections 6.12-6.14: resource types only for uniform parameters.
fn check_parameter_use(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    parameter: Node,
    out: &mut Vec<Diagnostic>,
) {
    let Some(ty_node) = parameter.field(field::TYPE) else {
        return;
    };
    // Annotation parameters of these types are reported on their own.
    let in_annotation = parameter
        .parent()
        .and_then(|list| list.parent())
        .is_some_and(|declaration| declaration.node_kind() == kind::ANNOTATION_DECLARATION);
    if in_annotation {
        return;
    }
    let ty = lower_type(db, workspace, context, ty_node);
    if ResourceKind::of(&ty).is_none() {
        return;
    }
    let uniform = ty_node.node_kind() == kind::FREQUENCY_QUALIFIED_TYPE
        && ty_node
            .field(field::QUALIFIER)
            .is_some_and(|q| &context.text[q.byte_range()] == "uniform");
    if !uniform {
        out.push(Diagnostic::error(
            "resource-not-uniform",
            ty_node.byte_range(),
            format!(
                "a `{}` parameter must be declared `uniform` (MDL 1.4 sections 6.12-6.14)",
                &context.text[ty_node.byte_range()]
            ),
        ));
    }
}

/// Sections 6.12-6.14: no variables (but in let-expressions), struct
/// fields, array elements or return values of resource types.
fn check_type_use(
    db: &dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'_>,
    node: Node,
    out: &mut Vec<Diagnostic>,
) {
    let (ty_node, role) = match node.node_kind() {
        // A let-expression's are left out by the caller.
        kind::VARIABLE_DECLARATION => (node.field(field::TYPE), "a variable"),
        kind::CONSTANT_DECLARATION => (node.field(field::TYPE), "a constant"),
        kind::FIELD_DECLARATION => (node.field(field::TYPE), "a struct field"),
        kind::FUNCTION_DECLARATION => (node.field(field::RETURN_TYPE), "a return type"),
        kind::ARRAY_TYPE => (node.field(field::ELEMENT), "an array element"),
        _ => return,
    };
    let Some(ty_node) = ty_node else {
        return;
    };
    let ty = lower_type(db, workspace, context, ty_node);
    if ResourceKind::of(&ty).is_some() {
        out.push(Diagnostic::error(
            "resource-type-use",
            ty_node.byte_range(),
            format!(
                "`{}` cannot be {role}: resources are only uniform parameters and let-expression variables (MDL 1.4 sections 6.12-6.14)",
                &context.text[ty_node.byte_range()]
            ),
        ));
    }
}
