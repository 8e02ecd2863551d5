//! The built-in operators and their result types. Operators are functions
//! with built-in overloads (12.4), so operands convert implicitly: `int3 *
//! 0.5` finds `float3 * float`, `bool + 1` finds `int + int`.

use super::{Scalar as S, Type};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinaryOperator {
    Multiply,
    Divide,
    Modulo,
    Add,
    Subtract,
    ShiftLeft,
    ShiftRight,
    ShiftRightUnsigned,
    Less,
    LessEqual,
    Greater,
    GreaterEqual,
    Equal,
    NotEqual,
    BitAnd,
    BitXor,
    BitOr,
    LogicalAnd,
    LogicalOr,
}

impl BinaryOperator {
    pub fn from_token(token: &str) -> Option<Self> {
        use BinaryOperator::*;
        Some(match token {
            "*" | "*=" => Multiply,
            "/" | "/=" => Divide,
            "%" | "%=" => Modulo,
            "+" | "+=" => Add,
            "-" | "-=" => Subtract,
            "<<" | "<<=" => ShiftLeft,
            ">>" | ">>=" => ShiftRight,
            ">>>" | ">>>=" => ShiftRightUnsigned,
            "<" => Less,
            "<=" => LessEqual,
            ">" => Greater,
            ">=" => GreaterEqual,
            "==" => Equal,
            "!=" => NotEqual,
            "&" | "&=" => BitAnd,
            "^" | "^=" => BitXor,
            "|" | "|=" => BitOr,
            "&&" => LogicalAnd,
            "||" => LogicalOr,
            _ => return None,
        })
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum UnaryOperator {
    Negate,
    Plus,
    Not,
    Complement,
    /// `++` and `--`, prefix or postfix.
    Step,
}

impl UnaryOperator {
    pub fn from_token(token: &str) -> Option<Self> {
        Some(match token {
            "-" => UnaryOperator::Negate,
            "+" => UnaryOperator::Plus,
            "!" => UnaryOperator::Not,
            "~" => UnaryOperator::Complement,
            "++" | "--" => UnaryOperator::Step,
            _ => return None,
        })
    }
}

/// The scalar an operand of an arithmetic operator is promoted to: enum
/// values become `int`, and so does `bool` (6.7.2), by implicit conversion.
fn arithmetic_scalar(ty: &Type) -> Option<S> {
    match ty {
        Type::Scalar(s) => Some((*s).max(S::Int)),
        Type::Enum(_) | Type::IntensityMode => Some(S::Int),
        _ => None,
    }
}

/// The result of `left op right`, or `None` when no built-in overload of
/// the operator takes such operands. Unknown operands give `Unknown`.
pub fn binary_result(op: BinaryOperator, left: &Type, right: &Type) -> Option<Type> {
    use BinaryOperator::*;
    use Type::*;
    if !left.is_known() || !right.is_known() {
        return Some(Unknown);
    }
    match op {
        Add | Subtract | Multiply | Divide => arithmetic(op, left, right),
        Modulo | BitAnd | BitXor | BitOr | ShiftLeft | ShiftRight | ShiftRightUnsigned => {
            integer(op, left, right)
        }
        Less | LessEqual | Greater | GreaterEqual => {
            let (Some(a), Some(b)) = (arithmetic_scalar(left), arithmetic_scalar(right)) else {
                return None;
            };
            let _ = (a, b);
            Some(Type::BOOL)
        }
        Equal | NotEqual => equality(left, right).then_some(Type::BOOL),
        LogicalAnd | LogicalOr => match (left, right) {
            (Scalar(S::Bool), Scalar(S::Bool)) => Some(Type::BOOL),
            (Vector(S::Bool, n), Vector(S::Bool, m)) if n == m => Some(left.clone()),
            _ => None,
        },
    }
}

fn arithmetic(op: BinaryOperator, left: &Type, right: &Type) -> Option<Type> {
    use BinaryOperator::*;
    use Type::*;
    let numeric = |s: S| s != S::Bool;
    match (left, right) {
        (Matrix(a, c, r), Matrix(b, c2, r2)) => {
            let element = (*a).max(*b);
            match op {
                Add | Subtract if c == c2 && r == r2 => Some(Matrix(element, *c, *r)),
                // T×N (T columns, N rows) times M×T is M×N (6.9.4).
                Multiply if c == r2 => Some(Matrix(element, *c2, *r)),
                _ => None,
            }
        }
        (Matrix(a, c, r), Vector(b, n)) if op == Multiply && n == c && numeric(*b) => {
            Some(Vector((*a).max(*b), *r))
        }
        (Vector(b, n), Matrix(a, c, r)) if op == Multiply && n == r && numeric(*b) => {
            Some(Vector((*a).max(*b), *c))
        }
        (Matrix(a, c, r), other) if matches!(op, Multiply | Divide) => {
            arithmetic_scalar(other).map(|s| Matrix((*a).max(s), *c, *r))
        }
        (other, Matrix(a, c, r)) if op == Multiply => {
            arithmetic_scalar(other).map(|s| Matrix((*a).max(s), *c, *r))
        }
        (Vector(a, n), Vector(b, m)) if n == m && numeric(*a) && numeric(*b) => {
            Some(Vector((*a).max(*b), *n))
        }
        (Vector(a, n), other) | (other, Vector(a, n)) if numeric(*a) => {
            arithmetic_scalar(other).map(|s| Vector((*a).max(s), *n))
        }
        (Color, Color) => Some(Color),
        // 6.11.3: color with float for + - *, and color / float.
        (Color, other) => float_operand(other).then_some(Color),
        (other, Color) if op != Divide => float_operand(other).then_some(Color),
        _ => {
            let (a, b) = (arithmetic_scalar(left)?, arithmetic_scalar(right)?);
            Some(Type::Scalar(a.max(b)))
        }
    }
}

/// Whether the operand converts implicitly to `float`.
fn float_operand(ty: &Type) -> bool {
    ty.converts_to(&Type::FLOAT)
}

fn integer(op: BinaryOperator, left: &Type, right: &Type) -> Option<Type> {
    use BinaryOperator::*;
    use Type::*;
    let int_like = |ty: &Type| arithmetic_scalar(ty) == Some(S::Int);
    let shift = matches!(op, ShiftLeft | ShiftRight | ShiftRightUnsigned);
    match (left, right) {
        (Vector(S::Int, n), Vector(S::Int, m)) if n == m && !shift => Some(left.clone()),
        (Vector(S::Int, _), other) if int_like(other) => Some(left.clone()),
        (other, Vector(S::Int, _)) if int_like(other) && !shift => Some(right.clone()),
        (a, b) if int_like(a) && int_like(b) => Some(Type::INT),
        _ => None,
    }
}

fn equality(left: &Type, right: &Type) -> bool {
    use Type::*;
    match (left, right) {
        (Scalar(_) | Enum(_) | IntensityMode, Scalar(_) | Enum(_) | IntensityMode) => {
            left == right
                || (arithmetic_scalar(left).is_some() && arithmetic_scalar(right).is_some())
        }
        (Vector(_, n), Vector(_, m)) => n == m,
        (Vector(..), Scalar(_)) | (Scalar(_), Vector(..)) => true,
        (Matrix(_, c, r), Matrix(_, c2, r2)) => c == c2 && r == r2,
        (Matrix(..), Scalar(_)) | (Scalar(_), Matrix(..)) => true,
        (Color, Color) | (String, String) => true,
        _ => false,
    }
}

/// The result of a unary operator, or `None` when it does not apply.
pub fn unary_result(op: UnaryOperator, operand: &Type) -> Option<Type> {
    use Type::*;
    if !operand.is_known() {
        return Some(Unknown);
    }
    match (op, operand) {
        (UnaryOperator::Not, Scalar(S::Bool) | Vector(S::Bool, _)) => Some(operand.clone()),
        (UnaryOperator::Complement, Scalar(S::Int) | Vector(S::Int, _)) => Some(operand.clone()),
        (UnaryOperator::Negate | UnaryOperator::Plus | UnaryOperator::Step, _) => match operand {
            Scalar(s) if *s != S::Bool => Some(operand.clone()),
            Vector(s, _) if *s != S::Bool => Some(operand.clone()),
            Matrix(..) | Color if op != UnaryOperator::Step => Some(operand.clone()),
            Enum(_) if op != UnaryOperator::Step => Some(Type::INT),
            _ => None,
        },
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::BinaryOperator::*;
    use super::*;

    fn v(s: S, n: u8) -> Type {
        Type::Vector(s, n)
    }

    #[test]
    fn mixed_scalar_vector_arithmetic_section_6_8_4() {
        // `float3 y = x - 1;`: the int converts to float.
        assert_eq!(
            binary_result(Subtract, &v(S::Float, 3), &Type::INT),
            Some(v(S::Float, 3))
        );
        assert_eq!(
            binary_result(Multiply, &Type::FLOAT, &v(S::Float, 2)),
            Some(v(S::Float, 2))
        );
        assert_eq!(binary_result(Add, &v(S::Float, 3), &v(S::Float, 4)), None);
        assert_eq!(
            binary_result(Add, &Type::INT, &Type::FLOAT),
            Some(Type::FLOAT)
        );
    }

    #[test]
    fn integer_only_operators_sections_6_7_3_and_6_8_4() {
        assert_eq!(
            binary_result(Modulo, &Type::INT, &Type::INT),
            Some(Type::INT)
        );
        assert_eq!(binary_result(Modulo, &Type::FLOAT, &Type::INT), None);
        assert_eq!(
            binary_result(BitAnd, &v(S::Int, 3), &v(S::Int, 3)),
            Some(v(S::Int, 3))
        );
        assert_eq!(
            binary_result(ShiftLeft, &v(S::Int, 2), &Type::INT),
            Some(v(S::Int, 2))
        );
        assert_eq!(
            binary_result(ShiftLeft, &v(S::Int, 2), &v(S::Int, 2)),
            None,
            "the shift count is an int"
        );
    }

    #[test]
    fn color_operators_section_6_11_3() {
        assert_eq!(
            binary_result(Multiply, &Type::Color, &Type::FLOAT),
            Some(Type::Color)
        );
        assert_eq!(
            binary_result(Multiply, &Type::FLOAT, &Type::Color),
            Some(Type::Color)
        );
        assert_eq!(
            binary_result(Divide, &Type::Color, &Type::FLOAT),
            Some(Type::Color)
        );
        assert_eq!(
            binary_result(Divide, &Type::FLOAT, &Type::Color),
            None,
            "no float / color"
        );
        assert_eq!(
            binary_result(Equal, &Type::Color, &Type::Color),
            Some(Type::BOOL)
        );
        assert_eq!(binary_result(Less, &Type::Color, &Type::Color), None);
    }

    #[test]
    fn matrix_products_section_6_9_4() {
        let m = |c, r| Type::Matrix(S::Float, c, r);
        // A float3x2 (3 columns, 2 rows) times a float4x3 is a float4x2.
        assert_eq!(binary_result(Multiply, &m(3, 2), &m(4, 3)), Some(m(4, 2)));
        assert_eq!(binary_result(Multiply, &m(3, 2), &m(3, 2)), None);
        assert_eq!(
            binary_result(Multiply, &m(3, 2), &v(S::Float, 3)),
            Some(v(S::Float, 2))
        );
        assert_eq!(
            binary_result(Multiply, &v(S::Float, 2), &m(3, 2)),
            Some(v(S::Float, 3))
        );
        assert_eq!(binary_result(Add, &m(3, 2), &m(2, 3)), None);
        assert_eq!(binary_result(Divide, &m(3, 3), &Type::FLOAT), Some(m(3, 3)));
    }

    #[test]
    fn logical_operators_need_bool_operands() {
        assert_eq!(
            binary_result(LogicalAnd, &Type::BOOL, &Type::BOOL),
            Some(Type::BOOL)
        );
        assert_eq!(binary_result(LogicalAnd, &Type::INT, &Type::BOOL), None);
        assert_eq!(unary_result(UnaryOperator::Not, &Type::INT), None);
        assert_eq!(
            unary_result(UnaryOperator::Negate, &Type::Color),
            Some(Type::Color)
        );
    }

    #[test]
    fn unknown_operands_never_report() {
        assert_eq!(
            binary_result(Modulo, &Type::Unknown, &Type::Color),
            Some(Type::Unknown)
        );
    }
}
