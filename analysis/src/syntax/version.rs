//! The `mdl X.Y;` version declaration of section 4.1.

use crate::syntax::{NodeExt, field, kind};
use tree_sitter::Tree;

/// An MDL language version such as 1.4.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct MdlVersion {
    pub major: u32,
    pub minor: u32,
}

impl MdlVersion {
    /// The version whose rules this project checks.
    pub const V1_4: MdlVersion = MdlVersion { major: 1, minor: 4 };

    /// The newest version that an MDL specification defines (1.10.2 is
    /// its latest revision).
    pub const NEWEST_DEFINED: MdlVersion = MdlVersion {
        major: 1,
        minor: 10,
    };

    /// Whether an MDL specification defines this version: 1.0 to 1.10.
    pub fn is_defined(self) -> bool {
        self.major == 1 && self <= Self::NEWEST_DEFINED
    }

    /// Reads `1.4` or `1.10` as written in a version declaration.
    pub fn parse(text: &str) -> Option<MdlVersion> {
        let (major, minor) = text.split_once('.')?;
        Some(MdlVersion {
            major: major.parse().ok()?,
            minor: minor.parse().ok()?,
        })
    }
}

impl std::fmt::Display for MdlVersion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}", self.major, self.minor)
    }
}

/// The version that the module's first version declaration names, if any.
pub fn declared_version(tree: &Tree, text: &str) -> Option<MdlVersion> {
    let root = tree.root_node();
    let mut cursor = root.walk();
    let declaration = root
        .named_children(&mut cursor)
        .find(|child| child.node_kind() == kind::VERSION_DECLARATION)?;
    let literal = declaration.field(field::VERSION)?;
    MdlVersion::parse(literal.utf8_text(text.as_bytes()).ok()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_one_and_two_digit_minor_versions() {
        assert_eq!(MdlVersion::parse("1.4"), Some(MdlVersion::V1_4));
        assert_eq!(
            MdlVersion::parse("1.10"),
            Some(MdlVersion {
                major: 1,
                minor: 10
            })
        );
        assert!(MdlVersion::parse("1.10.2").is_none());
        assert!(MdlVersion::parse("14").is_none());
    }

    #[test]
    fn finds_the_declared_version() {
        let text = "// header\nmdl 1.7;\nimport ::df::*;\n";
        let tree = crate::syntax::parse(text);
        assert_eq!(
            declared_version(&tree, text),
            Some(MdlVersion { major: 1, minor: 7 })
        );
        let text = "import ::df::*;\n";
        assert_eq!(declared_version(&crate::syntax::parse(text), text), None);
    }
}
