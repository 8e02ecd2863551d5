//! An `enable_if` condition as plain data (section 18): its names
//! resolved when it is lowered (a parameter by name, a constant or enum
//! value to its value), so that a host can evaluate it again for new
//! parameter values without the analysis, as a material editor does when
//! a value changes. The evaluation is three-valued, as section 18 defines
//! it: true, false and not-a-value (NaV).

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use super::{ArgumentValue, Truth};
use crate::hir::const_eval::{self, ConstValue};
use crate::types::Type;

/// A lowered condition expression.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConditionExpr {
    Constant(ConstValue),
    /// A parameter of the declaration, by name.
    Parameter(String),
    /// `tex::texture_isvalid`, `df::light_profile_isvalid` or
    /// `df::bsdf_measurement_isvalid` of a resource parameter, by name.
    IsValid(String),
    Unary {
        operator: String,
        operand: Box<ConditionExpr>,
    },
    Binary {
        operator: String,
        left: Box<ConditionExpr>,
        right: Box<ConditionExpr>,
    },
    /// A constructor of a built-in type, by its keyword.
    Construct {
        ty: String,
        arguments: Vec<ConditionExpr>,
    },
    /// A function of `math::` (or a standard one the constant evaluator
    /// knows), by its simple name.
    Call {
        function: String,
        arguments: Vec<ConditionExpr>,
    },
    Member {
        object: Box<ConditionExpr>,
        member: String,
    },
    Subscript {
        object: Box<ConditionExpr>,
        index: Box<ConditionExpr>,
    },
    /// What has no value in the condition language.
    NotAValue,
}

/// A value while evaluating: known, or NaV.
type Evaluated = Option<ConstValue>;

impl ConditionExpr {
    /// The condition's value for the parameters' `values` by name; a
    /// parameter without one is NaV.
    pub fn evaluate(&self, values: &HashMap<String, ArgumentValue>) -> Truth {
        match self.value(values) {
            Some(ConstValue::Bool(true)) => Truth::True,
            Some(ConstValue::Bool(false)) => Truth::False,
            _ => Truth::NotAValue,
        }
    }

    /// The condition with the parameter `name` replaced by `value`: a
    /// host fixes what it does not edit (a resource's validity) once.
    pub fn bind(&mut self, name: &str, value: &ArgumentValue) {
        let replacement = match self {
            ConditionExpr::Parameter(parameter) if parameter == name => match value {
                ArgumentValue::Value(value) => Some(ConditionExpr::Constant(value.clone())),
                _ => Some(ConditionExpr::NotAValue),
            },
            ConditionExpr::IsValid(parameter) if parameter == name => match value {
                ArgumentValue::Resource { valid } => {
                    Some(ConditionExpr::Constant(ConstValue::Bool(*valid)))
                }
                _ => Some(ConditionExpr::NotAValue),
            },
            _ => None,
        };
        if let Some(replacement) = replacement {
            *self = replacement;
            return;
        }
        match self {
            ConditionExpr::Unary { operand, .. } => operand.bind(name, value),
            ConditionExpr::Binary { left, right, .. } => {
                left.bind(name, value);
                right.bind(name, value);
            }
            ConditionExpr::Construct { arguments, .. } | ConditionExpr::Call { arguments, .. } => {
                for argument in arguments {
                    argument.bind(name, value);
                }
            }
            ConditionExpr::Member { object, .. } => object.bind(name, value),
            ConditionExpr::Subscript { object, index } => {
                object.bind(name, value);
                index.bind(name, value);
            }
            _ => {}
        }
    }

    fn value(&self, values: &HashMap<String, ArgumentValue>) -> Evaluated {
        match self {
            ConditionExpr::Constant(value) => Some(value.clone()),
            ConditionExpr::Parameter(name) => match values.get(name) {
                Some(ArgumentValue::Value(value)) => Some(value.clone()),
                _ => None,
            },
            ConditionExpr::IsValid(name) => match values.get(name) {
                Some(ArgumentValue::Resource { valid }) => Some(ConstValue::Bool(*valid)),
                _ => None,
            },
            ConditionExpr::Unary { operator, operand } => {
                const_eval::unary(operator, operand.value(values)?)
            }
            ConditionExpr::Binary {
                operator,
                left,
                right,
            } => {
                let a = left.value(values);
                let b = right.value(values);
                let is = |v: &Evaluated, truth: bool| *v == Some(ConstValue::Bool(truth));
                // The four exceptions of section 18: a known operand
                // decides `&&` and `||` whatever the other one is.
                match operator.as_str() {
                    "&&" if is(&a, false) || is(&b, false) => return Some(ConstValue::Bool(false)),
                    "||" if is(&a, true) || is(&b, true) => return Some(ConstValue::Bool(true)),
                    _ => {}
                }
                const_eval::binary(operator, a?, b?)
            }
            ConditionExpr::Construct { ty, arguments } => {
                const_eval::construct(&Type::builtin(ty)?, all_values(arguments, values)?)
            }
            ConditionExpr::Call {
                function,
                arguments,
            } => const_eval::math_function(function, all_values(arguments, values)?),
            ConditionExpr::Member { object, member } => {
                const_eval::component(object.value(values)?, member)
            }
            ConditionExpr::Subscript { object, index } => {
                let index = index.value(values)?.as_int()?;
                const_eval::subscript(object.value(values)?, index)
            }
            ConditionExpr::NotAValue => None,
        }
    }
}

/// The values of all `arguments`, or NaV when one is.
fn all_values(
    arguments: &[ConditionExpr],
    values: &HashMap<String, ArgumentValue>,
) -> Option<Vec<ConstValue>> {
    arguments
        .iter()
        .map(|argument| argument.value(values))
        .collect()
}
