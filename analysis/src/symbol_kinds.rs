//! What kind of declaration or local a name is: plain data, without the
//! ids and types of the semantic model. The semantic model (`hir`) computes
//! them and the IDE answers (`ide`) hand them out, so that a host reads the
//! answers without naming the semantic model.

/// What a module-level declaration declares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ItemKind {
    Function,
    /// `T f(*) = g(...)`: a function or material variant (12.6, 13.6).
    Variant,
    Struct,
    Enum,
    /// A value of an enum; enum values live in the enum's enclosing scope (9).
    EnumValue,
    Typedef,
    Constant,
    Annotation,
    StructCategory,
}

impl ItemKind {
    pub fn describe(self) -> &'static str {
        match self {
            ItemKind::Function => "function",
            ItemKind::Variant => "variant",
            ItemKind::Struct => "struct type",
            ItemKind::Enum => "enum type",
            ItemKind::EnumValue => "enum value",
            ItemKind::Typedef => "typedef",
            ItemKind::Constant => "constant",
            ItemKind::Annotation => "annotation",
            ItemKind::StructCategory => "struct category",
        }
    }

    /// "an enum type", "a function", for messages.
    pub fn describe_with_article(self) -> String {
        let noun = self.describe();
        let article = if noun.starts_with(['a', 'e', 'i', 'o', 'u']) {
            "an"
        } else {
            "a"
        };
        format!("{article} {noun}")
    }

    /// Functions and annotations may be overloaded (12.3, 14).
    pub fn is_overloadable(self) -> bool {
        matches!(self, ItemKind::Function | ItemKind::Annotation)
    }
}

/// What a local name is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LocalKind {
    Variable,
    Constant,
    Parameter,
    /// `n` of a `T[<n>]` parameter (section 7).
    SizeIdentifier,
    Type,
    EnumValue,
}

/// What a name stands for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SymbolKind {
    Local(LocalKind),
    Item(ItemKind),
    /// Declared in a module whose declarations are not known.
    External,
}
