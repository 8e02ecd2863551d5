//! Where the MDL 1.4 specification defines a built-in: the standard
//! modules' sources name the section above each group of declarations
//! (`// 21.1.1 Diffuse interaction`), and the built-in types have theirs.

use std::ops::Range;

use crate::db::Db;
use crate::input::{SourceFile, Workspace};
use crate::modules::standard_module;

/// The section that specifies the standard module declaration at
/// `declaration` (a byte range in `file`), if `file` is a standard module.
pub fn declaration_section(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
    declaration: Range<usize>,
) -> Option<String> {
    standard_module(db, workspace, file)?;
    let text = file.text(db);
    let before = text.get(..declaration.start)?;
    before.lines().rev().find_map(section_of_comment)
}

/// `21.1.1` of a line `// 21.1.1 Diffuse interaction`.
fn section_of_comment(line: &str) -> Option<String> {
    let rest = line.trim().strip_prefix("//")?.trim_start();
    let number = rest.split_whitespace().next()?;
    let is_section = number.starts_with(|c: char| c.is_ascii_digit())
        && number.chars().all(|c| c.is_ascii_digit() || c == '.');
    is_section.then(|| number.trim_end_matches('.').to_string())
}

/// The section that specifies a built-in type by its keyword.
pub fn builtin_type_section(name: &str) -> Option<&'static str> {
    let vector_or_matrix = |prefixes: &[&str]| {
        prefixes.iter().any(|prefix| {
            name.strip_prefix(prefix).is_some_and(|rest| {
                !rest.is_empty() && rest.chars().all(|c| c.is_ascii_digit() || c == 'x')
            })
        })
    };
    Some(match name {
        "bool" | "int" | "float" | "double" => "6.7",
        "string" => "6.10",
        "color" => "6.11",
        "texture_2d" | "texture_3d" | "texture_cube" | "texture_ptex" => "6.12",
        "light_profile" => "6.13",
        "bsdf_measurement" => "6.14",
        "material" => "13.1",
        "bsdf" | "edf" | "vdf" => "13.2",
        "material_surface" | "material_emission" | "material_volume" | "material_geometry" => {
            "13.3"
        }
        "intensity_mode" => "13.3",
        _ if name.contains('x') && vector_or_matrix(&["float", "double"]) => "6.9",
        _ if vector_or_matrix(&["bool", "int", "float", "double"]) => "6.8",
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn section_comments_and_type_keywords() {
        assert_eq!(
            section_of_comment("// 21.1.1 Diffuse interaction").as_deref(),
            Some("21.1.1")
        );
        assert_eq!(
            section_of_comment("// 18 soft_range").as_deref(),
            Some("18")
        );
        assert_eq!(section_of_comment("// the wavelength range"), None);
        assert_eq!(builtin_type_section("float3"), Some("6.8"));
        assert_eq!(builtin_type_section("float3x4"), Some("6.9"));
        assert_eq!(builtin_type_section("int2"), Some("6.8"));
        assert_eq!(builtin_type_section("color"), Some("6.11"));
        assert_eq!(builtin_type_section("colour"), None);
        assert_eq!(builtin_type_section("float"), Some("6.7"));
    }
}
