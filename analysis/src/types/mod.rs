//! The types of MDL (sections 6 to 10 and 13) and the rules that relate
//! them: implicit conversions (6.7.2, 6.8.2, 6.9.2, 6.11.2, 7.3, 9) and the
//! built-in operators (6.7.3, 6.8.4, 6.9.4, 6.10.2, 6.11.3, 7.4, 8.2).

mod operators;

pub use operators::{BinaryOperator, UnaryOperator, binary_result, unary_result};

use crate::input::SourceFile;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Scalar {
    Bool,
    Int,
    Float,
    Double,
}

impl Scalar {
    pub fn name(self) -> &'static str {
        match self {
            Scalar::Bool => "bool",
            Scalar::Int => "int",
            Scalar::Float => "float",
            Scalar::Double => "double",
        }
    }

    /// Section 6.7.2: bool → int → float → double, without loss.
    pub fn converts_to(self, to: Scalar) -> bool {
        self <= to
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TextureShape {
    TwoD,
    ThreeD,
    Cube,
    Ptex,
}

/// A module-level declaration that a type names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ItemRef {
    pub file: SourceFile,
    pub index: usize,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum ArraySize {
    Immediate(u32),
    /// `T[<n>]` or `T[n]` with a size identifier.
    Deferred(String),
    /// A size expression whose value is not known here.
    Unknown,
}

/// The type of a value. `Unknown` stands for anything that could not be
/// determined (an unresolved name, an unmodeled construct): it converts to
/// and from every type, so that one mistake is reported once.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Type {
    Scalar(Scalar),
    Vector(Scalar, u8),
    /// Element type, columns, rows: `float3x2` has 3 columns of 2 rows.
    Matrix(Scalar, u8, u8),
    Color,
    String,
    Bsdf,
    Edf,
    Vdf,
    HairBsdf,
    LightProfile,
    BsdfMeasurement,
    Texture(TextureShape),
    Material,
    MaterialSurface,
    MaterialEmission,
    MaterialVolume,
    MaterialGeometry,
    IntensityMode,
    Struct(ItemRef),
    Enum(ItemRef),
    Array(Box<Type>, ArraySize),
    Unknown,
}

impl Type {
    pub const BOOL: Type = Type::Scalar(Scalar::Bool);
    pub const INT: Type = Type::Scalar(Scalar::Int);
    pub const FLOAT: Type = Type::Scalar(Scalar::Float);
    pub const DOUBLE: Type = Type::Scalar(Scalar::Double);

    /// The type a built-in type keyword names.
    pub fn builtin(keyword: &str) -> Option<Type> {
        let scalar = |name: &str| match name {
            "bool" => Some(Scalar::Bool),
            "int" => Some(Scalar::Int),
            "float" => Some(Scalar::Float),
            "double" => Some(Scalar::Double),
            _ => None,
        };
        if let Some(s) = scalar(keyword) {
            return Some(Type::Scalar(s));
        }
        let digit = |c: u8| (b'2'..=b'4').contains(&c).then(|| c - b'0');
        let bytes = keyword.as_bytes();
        if let Some(n) = bytes.last().copied().and_then(digit) {
            let head = &keyword[..keyword.len() - 1];
            if let Some(s) = scalar(head) {
                return Some(Type::Vector(s, n));
            }
            if let Some(rest) = head.strip_suffix('x')
                && let Some(columns) = rest.as_bytes().last().copied().and_then(digit)
                && let Some(s @ (Scalar::Float | Scalar::Double)) = scalar(&rest[..rest.len() - 1])
            {
                return Some(Type::Matrix(s, columns, n));
            }
        }
        Some(match keyword {
            "color" => Type::Color,
            "string" => Type::String,
            "bsdf" => Type::Bsdf,
            "edf" => Type::Edf,
            "vdf" => Type::Vdf,
            "hair_bsdf" => Type::HairBsdf,
            "light_profile" => Type::LightProfile,
            "bsdf_measurement" => Type::BsdfMeasurement,
            "texture_2d" => Type::Texture(TextureShape::TwoD),
            "texture_3d" => Type::Texture(TextureShape::ThreeD),
            "texture_cube" => Type::Texture(TextureShape::Cube),
            "texture_ptex" => Type::Texture(TextureShape::Ptex),
            "material" => Type::Material,
            "material_surface" => Type::MaterialSurface,
            "material_emission" => Type::MaterialEmission,
            "material_volume" => Type::MaterialVolume,
            "material_geometry" => Type::MaterialGeometry,
            "intensity_mode" => Type::IntensityMode,
            _ => return None,
        })
    }

    pub fn is_known(&self) -> bool {
        match self {
            Type::Unknown => false,
            Type::Array(element, size) => element.is_known() && *size != ArraySize::Unknown,
            _ => true,
        }
    }

    /// Whether a value of this type converts implicitly to `to` (argument
    /// passing, assignment, `return`).
    pub fn converts_to(&self, to: &Type) -> bool {
        use Type::*;
        match (self, to) {
            (Unknown, _) | (_, Unknown) => true,
            (a, b) if a == b => true,
            (Scalar(a), Scalar(b)) => a.converts_to(*b),
            (Vector(a, n), Vector(b, m)) => n == m && a.converts_to(*b),
            (Matrix(a, c1, r1), Matrix(b, c2, r2)) => c1 == c2 && r1 == r2 && a.converts_to(*b),
            // Section 9: enum values convert to int (and so to float and double).
            (Enum(_), Scalar(to)) => self::Scalar::Int.converts_to(*to),
            (IntensityMode, Scalar(to)) => self::Scalar::Int.converts_to(*to),
            // Section 7.3: a size-immediate array to a size-deferred one.
            (Array(a, _), Array(b, ArraySize::Deferred(_) | ArraySize::Unknown)) => {
                a == b || !a.is_known() || !b.is_known()
            }
            // An array whose size is not known here is given the benefit
            // of the doubt; a size-deferred one never converts to a
            // size-immediate one (12.5).
            (Array(a, ArraySize::Unknown), Array(b, _)) => a == b || !a.is_known() || !b.is_known(),
            _ => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_type_names() {
        assert_eq!(
            Type::builtin("float3"),
            Some(Type::Vector(Scalar::Float, 3))
        );
        assert_eq!(
            Type::builtin("double4x2"),
            Some(Type::Matrix(Scalar::Double, 4, 2))
        );
        assert_eq!(Type::builtin("bool2"), Some(Type::Vector(Scalar::Bool, 2)));
        assert_eq!(
            Type::builtin("int3x3"),
            None,
            "there are no int matrices (6.9)"
        );
        // A word ending in a character below `0` is no type (and no
        // overflow).
        assert_eq!(Type::builtin("f("), None);
        assert_eq!(Type::builtin("float3)"), None);
        assert_eq!(
            Type::builtin("texture_cube"),
            Some(Type::Texture(TextureShape::Cube))
        );
        assert_eq!(Type::builtin("foo"), None);
    }

    #[test]
    fn scalar_conversions_of_section_6_7_2() {
        assert!(Type::BOOL.converts_to(&Type::INT));
        assert!(Type::BOOL.converts_to(&Type::DOUBLE));
        assert!(Type::INT.converts_to(&Type::FLOAT));
        assert!(Type::FLOAT.converts_to(&Type::DOUBLE));
        assert!(
            !Type::DOUBLE.converts_to(&Type::FLOAT),
            "double to float needs a constructor"
        );
        assert!(!Type::FLOAT.converts_to(&Type::INT));
        assert!(!Type::INT.converts_to(&Type::BOOL));
    }

    #[test]
    fn vector_and_matrix_conversions_of_sections_6_8_2_and_6_9_2() {
        assert!(Type::Vector(Scalar::Int, 3).converts_to(&Type::Vector(Scalar::Float, 3)));
        assert!(!Type::Vector(Scalar::Float, 3).converts_to(&Type::Vector(Scalar::Float, 4)));
        assert!(!Type::Vector(Scalar::Double, 2).converts_to(&Type::Vector(Scalar::Float, 2)));
        assert!(Type::Matrix(Scalar::Float, 3, 2).converts_to(&Type::Matrix(Scalar::Double, 3, 2)));
        assert!(!Type::Matrix(Scalar::Float, 3, 2).converts_to(&Type::Matrix(Scalar::Float, 2, 3)));
        assert!(
            !Type::FLOAT.converts_to(&Type::Vector(Scalar::Float, 3)),
            "no implicit broadcast"
        );
    }

    #[test]
    fn color_has_no_implicit_conversions_section_6_11_2() {
        assert!(!Type::FLOAT.converts_to(&Type::Color));
        assert!(!Type::Color.converts_to(&Type::Vector(Scalar::Float, 3)));
        assert!(!Type::Vector(Scalar::Float, 3).converts_to(&Type::Color));
    }

    #[test]
    fn unknown_types_convert_either_way() {
        assert!(Type::Unknown.converts_to(&Type::Color));
        assert!(Type::Bsdf.converts_to(&Type::Unknown));
    }
}
