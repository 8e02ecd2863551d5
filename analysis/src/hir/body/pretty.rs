//! A body written out as text, one statement a line and expressions as
//! s-expressions: what tests compare and what a developer reads when
//! lowering goes wrong.

use std::fmt::Write;

use super::{
    AnnotationUse, Argument, ArraySizeRef, Body, BodyRoot, Callee, Declarator, Expr, ExprId,
    Initializer, Literal, Parameter, Stmt, StmtId, TypeRef,
};

impl Body {
    /// The whole unit: its annotations, parameters, fields, values and
    /// body.
    pub fn pretty(&self) -> String {
        let mut out = String::new();
        let roots = &self.roots;
        if let Some(ty) = &roots.return_type {
            let _ = writeln!(out, "returns {}", self.type_text(ty));
        }
        if let Some(ty) = &roots.typedef {
            let _ = writeln!(out, "typedef {}", self.type_text(ty));
        }
        for annotation in &roots.annotations {
            let _ = writeln!(out, "annotation {}", self.annotation_text(annotation));
        }
        for parameter in &roots.parameters {
            let _ = writeln!(out, "parameter {}", self.parameter_text(parameter));
        }
        for field in &roots.fields {
            let _ = writeln!(out, "field {}", self.parameter_text(field));
        }
        for enumerator in &roots.enumerators {
            let _ = writeln!(out, "value {}", self.declarator_text(enumerator));
        }
        if let Some(declaration) = roots.declaration {
            self.write_stmt(&mut out, declaration, 0);
        }
        match &roots.body {
            Some(BodyRoot::Block(block)) => {
                out.push_str("body\n");
                self.write_stmt(&mut out, *block, 1);
            }
            Some(BodyRoot::Expr(expr)) => {
                let _ = writeln!(out, "body {}", self.expr_text(*expr));
            }
            None => {}
        }
        out
    }

    fn write_stmt(&self, out: &mut String, id: StmtId, depth: usize) {
        let indent = "    ".repeat(depth);
        let line = match &self.stmts[id] {
            Stmt::Missing => "<missing>".to_string(),
            Stmt::Expr(None) => ";".to_string(),
            Stmt::Expr(Some(expr)) => self.expr_text(*expr),
            Stmt::Variables {
                constant,
                ty,
                declarators,
            } => {
                let declarators: Vec<String> = declarators
                    .iter()
                    .map(|declarator| self.declarator_text(declarator))
                    .collect();
                format!(
                    "{}{} {}",
                    if *constant { "const " } else { "var " },
                    self.type_text(ty),
                    declarators.join(", ")
                )
            }
            Stmt::LocalType => "<local type>".to_string(),
            Stmt::Block(statements) => {
                let _ = writeln!(out, "{indent}{{");
                for statement in statements {
                    self.write_stmt(out, *statement, depth + 1);
                }
                let _ = writeln!(out, "{indent}}}");
                return;
            }
            Stmt::If {
                condition,
                then,
                otherwise,
            } => {
                let _ = writeln!(out, "{indent}if {}", self.expr_text(*condition));
                self.write_stmt(out, *then, depth + 1);
                if let Some(otherwise) = otherwise {
                    let _ = writeln!(out, "{indent}else");
                    self.write_stmt(out, *otherwise, depth + 1);
                }
                return;
            }
            Stmt::Switch { condition, cases } => {
                let _ = writeln!(out, "{indent}switch {}", self.expr_text(*condition));
                for case in cases {
                    match case.value {
                        Some(value) => {
                            let _ = writeln!(out, "{indent}case {}", self.expr_text(value));
                        }
                        None => {
                            let _ = writeln!(out, "{indent}default");
                        }
                    }
                    for statement in &case.body {
                        self.write_stmt(out, *statement, depth + 1);
                    }
                }
                return;
            }
            Stmt::While { condition, body } => {
                let _ = writeln!(out, "{indent}while {}", self.expr_text(*condition));
                self.write_stmt(out, *body, depth + 1);
                return;
            }
            Stmt::DoWhile { body, condition } => {
                let _ = writeln!(out, "{indent}do");
                self.write_stmt(out, *body, depth + 1);
                let _ = writeln!(out, "{indent}while {}", self.expr_text(*condition));
                return;
            }
            Stmt::For {
                initializer,
                condition,
                update,
                body,
            } => {
                let _ = writeln!(out, "{indent}for");
                if let Some(initializer) = initializer {
                    self.write_stmt(out, *initializer, depth + 1);
                }
                let optional = |expr: &Option<ExprId>| {
                    expr.map_or_else(|| "-".to_string(), |expr| self.expr_text(expr))
                };
                let _ = writeln!(out, "{indent}  condition {}", optional(condition));
                let _ = writeln!(out, "{indent}  update {}", optional(update));
                self.write_stmt(out, *body, depth + 1);
                return;
            }
            Stmt::Break => "break".to_string(),
            Stmt::Continue => "continue".to_string(),
            Stmt::Return(None) => "return".to_string(),
            Stmt::Return(Some(value)) => format!("return {}", self.expr_text(*value)),
        };
        let _ = writeln!(out, "{indent}{line}");
    }

    fn parameter_text(&self, parameter: &Parameter) -> String {
        let mut text = format!("{} {}", self.type_text(&parameter.ty), parameter.name);
        text.push_str(&self.initializer_text(&parameter.default));
        for annotation in &parameter.annotations {
            let _ = write!(text, " [[{}]]", self.annotation_text(annotation));
        }
        text
    }

    fn declarator_text(&self, declarator: &Declarator) -> String {
        let mut text = declarator.name.clone();
        text.push_str(&self.initializer_text(&declarator.initializer));
        for annotation in &declarator.annotations {
            let _ = write!(text, " [[{}]]", self.annotation_text(annotation));
        }
        text
    }

    fn initializer_text(&self, initializer: &Initializer) -> String {
        match initializer {
            Initializer::None => String::new(),
            Initializer::Value(value) => format!(" = {}", self.expr_text(*value)),
            Initializer::Arguments(arguments) => format!("({})", self.arguments_text(arguments)),
        }
    }

    fn annotation_text(&self, annotation: &AnnotationUse) -> String {
        format!(
            "{}({})",
            annotation.name,
            self.arguments_text(&annotation.arguments)
        )
    }

    fn arguments_text(&self, arguments: &[Argument]) -> String {
        let texts: Vec<String> = arguments
            .iter()
            .map(|argument| match &argument.name {
                Some(name) => format!("{name}: {}", self.expr_text(argument.value)),
                None => self.expr_text(argument.value),
            })
            .collect();
        texts.join(", ")
    }

    pub fn type_text(&self, ty: &TypeRef) -> String {
        match ty {
            TypeRef::Builtin(name) => name.clone(),
            TypeRef::Auto => "auto".to_string(),
            TypeRef::Named(path) => path.to_string(),
            TypeRef::Array { element, size } => {
                let size = match size {
                    ArraySizeRef::Expr(size) => self.expr_text(*size),
                    ArraySizeRef::Deferred(name) => format!("<{name}>"),
                    ArraySizeRef::Unsized => String::new(),
                };
                format!("{}[{size}]", self.type_text(element))
            }
            TypeRef::Qualified { uniform, ty } => format!(
                "{} {}",
                if *uniform { "uniform" } else { "varying" },
                self.type_text(ty)
            ),
            TypeRef::Missing => "<missing type>".to_string(),
        }
    }

    /// An expression as an s-expression: `(* x 2.0)`, `(call f x)`.
    pub fn expr_text(&self, id: ExprId) -> String {
        match &self.exprs[id] {
            Expr::Missing => "<missing>".to_string(),
            Expr::Literal(literal) => match literal {
                Literal::Bool(value) => value.to_string(),
                Literal::Int(text) | Literal::Float(text) | Literal::IntensityMode(text) => {
                    text.clone()
                }
                Literal::String(value) => format!("{value:?}"),
            },
            Expr::Name(path) => path.to_string(),
            Expr::Call { callee, arguments } => {
                let callee = match callee {
                    Callee::Name(path) => path.to_string(),
                    Callee::Type(ty) => self.type_text(ty),
                    Callee::Operator(op) => format!("operator{op}"),
                    Callee::Expr(expr) => self.expr_text(*expr),
                };
                if arguments.is_empty() {
                    format!("(call {callee})")
                } else {
                    format!("(call {callee} {})", self.arguments_text(arguments))
                }
            }
            Expr::Member { object, member } => format!("(. {} {member})", self.expr_text(*object)),
            Expr::Index { object, index } => format!(
                "([] {} {})",
                self.expr_text(*object),
                self.expr_text(*index)
            ),
            Expr::Unary { op, operand } => format!("({op:?} {})", self.expr_text(*operand)),
            Expr::Update {
                increment,
                prefix,
                operand,
            } => {
                let op = if *increment { "++" } else { "--" };
                if *prefix {
                    format!("({op}x {})", self.expr_text(*operand))
                } else {
                    format!("(x{op} {})", self.expr_text(*operand))
                }
            }
            Expr::Binary { op, left, right } => format!(
                "({op:?} {} {})",
                self.expr_text(*left),
                self.expr_text(*right)
            ),
            Expr::Assign { op, target, value } => {
                let op = op.map_or_else(|| "=".to_string(), |op| format!("{op:?}="));
                format!(
                    "({op} {} {})",
                    self.expr_text(*target),
                    self.expr_text(*value)
                )
            }
            Expr::Conditional {
                condition,
                then,
                otherwise,
            } => format!(
                "(? {} {} {})",
                self.expr_text(*condition),
                self.expr_text(*then),
                self.expr_text(*otherwise)
            ),
            Expr::Sequence { left, right } => {
                format!("(, {} {})", self.expr_text(*left), self.expr_text(*right))
            }
            Expr::Let { declarations, body } => {
                let mut text = String::from("(let");
                for declaration in declarations {
                    if let Stmt::Variables {
                        ty, declarators, ..
                    } = &self.stmts[*declaration]
                    {
                        for declarator in declarators {
                            let _ = write!(
                                text,
                                " [{} {}]",
                                self.type_text(ty),
                                self.declarator_text(declarator)
                            );
                        }
                    }
                }
                let _ = write!(text, " {})", self.expr_text(*body));
                text
            }
            Expr::Cast { to, value } => {
                format!("(cast {} {})", self.type_text(to), self.expr_text(*value))
            }
        }
    }
}
