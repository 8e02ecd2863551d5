//! The statements of the functions the compiler generates from MDL
//! (`generate.rs`), and their WGSL: the intermediate form's counterpart
//! of MDL's statements (section 12), with MDL's loops as WGSL `loop`s.

use std::fmt::Write;

use super::code::{Lets, Operand, Place, Typed};

#[derive(Clone, Debug, PartialEq)]
pub enum Statement {
    /// An immutable value, named (what a postfix `++` returns).
    Let {
        name: String,
        value: Operand,
    },
    Var {
        name: String,
        ty: String,
        value: Operand,
    },
    Assign {
        place: Place,
        value: Operand,
    },
    If {
        condition: Typed,
        then: Vec<Statement>,
        otherwise: Vec<Statement>,
    },
    /// `loop { body continuing { continuing break if break_if; } }`: the
    /// `for` update is `continuing`, the `do` condition `break_if`
    /// (negated), so that `continue` runs them as MDL does (12.6-12.8).
    Loop {
        body: Vec<Statement>,
        continuing: Vec<Statement>,
        break_if: Option<Typed>,
    },
    Switch {
        selector: Typed,
        cases: Vec<Case>,
    },
    Break,
    Continue,
    Return(Operand),
}

/// A clause of a WGSL `switch`: its labels (`default` among them when
/// `default` is set) and its body.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    pub labels: Vec<i32>,
    pub default: bool,
    pub body: Vec<Statement>,
}

impl Statement {
    /// Whether control never goes on past this statement.
    pub fn ends_flow(&self) -> bool {
        matches!(
            self,
            Statement::Break | Statement::Continue | Statement::Return(_)
        )
    }
}

/// A WGSL function generated from an MDL function: the shading state
/// first, then the parameters whose values are known only when the
/// shader runs.
#[derive(Clone, Debug, PartialEq)]
pub struct FunctionDefinition {
    pub name: String,
    pub parameters: Vec<(String, String)>,
    pub result: String,
    pub body: Vec<Statement>,
}

impl FunctionDefinition {
    pub fn wgsl(&self) -> String {
        let mut parameters = vec!["state: ShadingState".to_string()];
        parameters.extend(
            self.parameters
                .iter()
                .map(|(name, ty)| format!("{name}: {ty}")),
        );
        let mut out = format!(
            "fn {}({}) -> {} {{\n",
            self.name,
            parameters.join(", "),
            self.result
        );
        let mut next_name = 0;
        write_block(&self.body, 1, &mut next_name, &mut out);
        out.push('}');
        out
    }
}

fn write_block(statements: &[Statement], depth: usize, next_name: &mut usize, out: &mut String) {
    for statement in statements {
        write_statement(statement, depth, next_name, out);
    }
}

/// One statement, after the `let`s its expressions share.
fn write_statement(statement: &Statement, depth: usize, next_name: &mut usize, out: &mut String) {
    let indent = "    ".repeat(depth);
    let mut lets = Lets::new(next_name);
    let head = match statement {
        Statement::Let { name, value } => format!("let {name} = {};", value.wgsl(&mut lets)),
        Statement::Var { name, ty, value } => {
            format!("var {name}: {ty} = {};", value.wgsl(&mut lets))
        }
        Statement::Assign { place, value } => {
            let value = value.wgsl(&mut lets);
            format!("{} = {value};", place.wgsl(&mut lets))
        }
        Statement::If { condition, .. } => format!("if {} {{", condition.wgsl(&mut lets)),
        Statement::Loop { .. } => "loop {".to_string(),
        Statement::Switch { selector, .. } => format!("switch {} {{", selector.wgsl(&mut lets)),
        Statement::Break => "break;".to_string(),
        Statement::Continue => "continue;".to_string(),
        Statement::Return(value) => format!("return {};", value.wgsl(&mut lets)),
    };
    for line in std::mem::take(&mut lets.lines) {
        writeln!(out, "{indent}{line}").unwrap();
    }
    drop(lets);
    writeln!(out, "{indent}{head}").unwrap();
    match statement {
        Statement::If {
            then, otherwise, ..
        } => {
            write_block(then, depth + 1, next_name, out);
            if otherwise.is_empty() {
                writeln!(out, "{indent}}}").unwrap();
            } else {
                writeln!(out, "{indent}}} else {{").unwrap();
                write_block(otherwise, depth + 1, next_name, out);
                writeln!(out, "{indent}}}").unwrap();
            }
        }
        Statement::Loop {
            body,
            continuing,
            break_if,
        } => {
            write_block(body, depth + 1, next_name, out);
            if !continuing.is_empty() || break_if.is_some() {
                let inner = "    ".repeat(depth + 1);
                writeln!(out, "{inner}continuing {{").unwrap();
                write_block(continuing, depth + 2, next_name, out);
                if let Some(condition) = break_if {
                    let mut lets = Lets::new(next_name);
                    let condition = condition.wgsl(&mut lets);
                    let innermost = "    ".repeat(depth + 2);
                    for line in std::mem::take(&mut lets.lines) {
                        writeln!(out, "{innermost}{line}").unwrap();
                    }
                    writeln!(out, "{innermost}break if {condition};").unwrap();
                }
                writeln!(out, "{inner}}}").unwrap();
            }
            writeln!(out, "{indent}}}").unwrap();
        }
        Statement::Switch { cases, .. } => {
            let inner = "    ".repeat(depth + 1);
            for case in cases {
                let mut labels: Vec<String> = case.labels.iter().map(|l| format!("{l}i")).collect();
                if case.default {
                    labels.push("default".to_string());
                }
                writeln!(out, "{inner}case {}: {{", labels.join(", ")).unwrap();
                write_block(&case.body, depth + 2, next_name, out);
                writeln!(out, "{inner}}}").unwrap();
            }
            writeln!(out, "{indent}}}").unwrap();
        }
        _ => {}
    }
}
