//! Package paths of import declarations and the file paths they stand for
//! (section 15.1: "changing the scope operator to the forward slash and
//! appending the .mdl file extension").

use crate::syntax::{NodeExt, kind};
use tree_sitter::Node;

/// How a package path starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PathPrefix {
    /// `a::b`: relative, found beside the module or else from the roots.
    Weak,
    /// `::a::b`.
    Absolute,
    /// `.::a::b`: the current package.
    Current,
    /// `..::a::b`, `..::..::a::b`: as many parent packages.
    Parent(usize),
}

/// A module's package path as written in an import, e.g. `..::P2::M`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ImportPath {
    pub prefix: PathPrefix,
    pub segments: Vec<String>,
}

impl ImportPath {
    /// The MDL file path of the module (section 15.1).
    pub fn file_path(&self) -> String {
        let relative = format!("{}.mdl", self.segments.join("/"));
        match self.prefix {
            PathPrefix::Weak => relative,
            PathPrefix::Absolute => format!("/{relative}"),
            PathPrefix::Current => format!("./{relative}"),
            PathPrefix::Parent(count) => format!("{}{relative}", "../".repeat(count)),
        }
    }

    /// The qualifier that names the module's declarations in code: the
    /// package and module names, without `::`, `.` or `..` (section 15.1).
    pub fn qualifier(&self) -> String {
        self.segments.join("::")
    }
}

impl std::fmt::Display for ImportPath {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.prefix {
            PathPrefix::Weak => {}
            PathPrefix::Absolute => f.write_str("::")?,
            PathPrefix::Current => f.write_str(".::")?,
            PathPrefix::Parent(count) => f.write_str(&"..::".repeat(count))?,
        }
        f.write_str(&self.segments.join("::"))
    }
}

/// A name of a package path with its range; `None` stands for `*`.
pub(crate) type PathName = (Option<String>, std::ops::Range<usize>);

/// The prefix and the names of a `qualified_import` or `import_path` node,
/// in order.
pub(crate) fn path_parts(node: Node, text: &str) -> (PathPrefix, Vec<PathName>) {
    let mut prefix = PathPrefix::Weak;
    let mut names = Vec::new();
    let mut cursor = node.walk();
    for child in node.children(&mut cursor) {
        match child.node_kind() {
            "::" if names.is_empty() => prefix = PathPrefix::Absolute,
            ".::" => prefix = PathPrefix::Current,
            "..::" => {
                prefix = match prefix {
                    PathPrefix::Parent(count) => PathPrefix::Parent(count + 1),
                    _ => PathPrefix::Parent(1),
                }
            }
            kind::IDENTIFIER => names.push((
                Some(text[child.byte_range()].to_string()),
                child.byte_range(),
            )),
            kind::UNICODE_IDENTIFIER => {
                names.push((Some(unquote(&text[child.byte_range()])), child.byte_range()))
            }
            kind::WILDCARD => names.push((None, child.byte_range())),
            _ => {}
        }
    }
    (prefix, names)
}

/// The name a quoted (unicode) identifier stands for.
fn unquote(quoted: &str) -> String {
    let inner = quoted
        .strip_prefix('\'')
        .and_then(|s| s.strip_suffix('\''))
        .unwrap_or(quoted);
    let mut name = String::new();
    let mut chars = inner.chars();
    while let Some(c) = chars.next() {
        if c == '\\' {
            if let Some(escaped) = chars.next() {
                name.push(escaped);
            }
        } else {
            name.push(c);
        }
    }
    name
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(prefix: PathPrefix, segments: &[&str]) -> ImportPath {
        ImportPath {
            prefix,
            segments: segments.iter().map(|s| s.to_string()).collect(),
        }
    }

    #[test]
    fn package_paths_become_file_paths() {
        assert_eq!(path(PathPrefix::Weak, &["a", "b"]).file_path(), "a/b.mdl");
        assert_eq!(path(PathPrefix::Absolute, &["df"]).file_path(), "/df.mdl");
        assert_eq!(path(PathPrefix::Current, &["m"]).file_path(), "./m.mdl");
        assert_eq!(
            path(PathPrefix::Parent(2), &["P2", "M"]).file_path(),
            "../../P2/M.mdl"
        );
    }

    #[test]
    fn parent_and_current_markers_drop_out_of_qualifiers() {
        // Section 15.1: `import ..::P2::M::example_material;` names it
        // `P2::M::example_material`.
        let p = path(PathPrefix::Parent(1), &["P2", "M"]);
        assert_eq!(p.qualifier(), "P2::M");
        assert_eq!(p.to_string(), "..::P2::M");
    }

    #[test]
    fn unicode_identifiers_are_unquoted() {
        assert_eq!(unquote("'Ölfarbe'"), "Ölfarbe");
        assert_eq!(unquote(r"'it\'s'"), "it's");
    }
}
