//! The layout: the tree's tokens laid out again, with the author's line
//! breaks, the indentation of the nesting and the spacing rules of
//! `docs/formatting.md`. The input has `\n` line ends only.

use tree_sitter::{Node, Tree};

/// Spaces per indentation level.
const INDENT: usize = 4;

/// One leaf of the tree as the layout sees it: a token, a whole string
/// literal, or a comment.
struct Token<'t> {
    node: Node<'t>,
    text: &'t str,
    comment: Option<CommentKind>,
    /// Line breaks in the whitespace before the token.
    newlines_before: usize,
    /// Whether any whitespace separates the token from the previous one.
    spaced_before: bool,
    /// The output line the token is on.
    line: usize,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum CommentKind {
    Line,
    Block,
}

/// The tokens of `tree` in source order: leaves, with string literals and
/// comments whole.
fn tokens<'t>(tree: &'t Tree, text: &'t str) -> Vec<Token<'t>> {
    let mut leaves = Vec::new();
    crate::syntax::preorder(tree, |node| {
        let atomic = node.kind() == "string_literal" || node.kind() == "comment";
        if atomic || node.child_count() == 0 {
            if node.start_byte() < node.end_byte() {
                leaves.push(node);
            }
            return false;
        }
        true
    });
    let mut tokens = Vec::with_capacity(leaves.len());
    let mut previous_end = 0;
    let mut line = 0;
    for node in leaves {
        let gap = &text[previous_end..node.start_byte()];
        let newlines_before = gap.matches('\n').count();
        if newlines_before > 0 && !tokens.is_empty() {
            line += 1;
        }
        let mut token_text = &text[node.byte_range()];
        let comment = if node.kind() == "comment" {
            if token_text.starts_with("//") {
                token_text = token_text.trim_end();
                Some(CommentKind::Line)
            } else {
                Some(CommentKind::Block)
            }
        } else {
            None
        };
        tokens.push(Token {
            node,
            text: token_text,
            comment,
            newlines_before,
            spaced_before: !gap.is_empty(),
            line,
        });
        previous_end = node.end_byte();
    }
    tokens
}

fn is_opener(kind: &str) -> bool {
    matches!(kind, "(" | "[" | "[[" | "{")
}

fn is_closer(kind: &str) -> bool {
    matches!(kind, ")" | "]" | "]]" | "}")
}

/// Whether the token is an opening bracket (`(`, `[`, `[[`, `{`).
fn opens(token: &Token) -> bool {
    !token.node.is_named() && is_opener(kind(token))
}

/// Whether the token is a closing bracket.
fn closes(token: &Token) -> bool {
    !token.node.is_named() && is_closer(kind(token))
}

/// Whether a line-starting token continues the statement above it, so
/// that no blank line may separate them: a `{` (an Allman-style body),
/// `else`, the `while` of a do-loop.
fn continues_statement(token: &Token) -> bool {
    !token.node.is_named()
        && match kind(token) {
            "{" => true,
            "else" => true,
            "while" => parent_kind(token.node) == "do_statement",
            _ => false,
        }
}

/// The kind of a token's node, for anonymous tokens their text.
fn kind<'t>(token: &Token<'t>) -> &'t str {
    token.node.kind()
}

fn parent_kind<'t>(node: Node<'t>) -> &'t str {
    node.parent().map_or("", |parent| parent.kind())
}

/// Nodes whose lines after the first are continuation lines, one level
/// deeper than the node's first line: declarations, statements, list
/// elements and let-expressions.
fn is_continuation_context(node: Node) -> bool {
    if node.is_extra() {
        return false;
    }
    let kind = node.kind();
    let listed = matches!(
        kind,
        "version_declaration"
            | "import_declaration"
            | "using_declaration"
            | "module_annotation"
            | "package_annotation"
            | "constant_declaration"
            | "typedef_declaration"
            | "struct_declaration"
            | "enum_declaration"
            | "variable_declaration"
            | "function_declaration"
            | "function_variant"
            | "annotation_declaration"
            | "struct_category_declaration"
            | "compound_statement"
            | "expression_statement"
            | "if_statement"
            | "switch_statement"
            | "while_statement"
            | "do_statement"
            | "for_statement"
            | "break_statement"
            | "continue_statement"
            | "return_statement"
            | "field_declaration"
            | "parameter"
            | "enumerator"
            | "switch_case"
            | "default_case"
            | "annotation"
            | "let_expression"
    );
    listed
        || (node.is_named()
            && node
                .parent()
                .is_some_and(|parent| parent.kind() == "argument_list"))
}

/// Whether `child`, a child of the context `context` that holds the
/// line-starting token `token`, keeps the context's own indentation rather
/// than a continuation's: `else`, the `while` of a do-loop, the `=` of a
/// function's expression body, the `in` of a let, bodies that start a line
/// (`{` on its own line) and the annotation blocks of declarations and
/// parameters that start a line.
fn keeps_context_indent(context: Node, child: Node, token: Node) -> bool {
    let kind = token.kind();
    let own_token = token.parent() == Some(context) && !token.is_named();
    if own_token {
        match (context.kind(), kind) {
            ("if_statement", "else") | ("do_statement", "while") | ("let_expression", "in") => {
                return true;
            }
            ("function_declaration" | "function_variant", "=") => return true,
            _ => {}
        }
    }
    child.start_byte() == token.start_byte()
        && match child.kind() {
            "compound_statement" | "field_declaration_list" | "enumerator_list" | "switch_body" => {
                true
            }
            // An enumerator's or a field's annotations on a line of their
            // own are indented under it, as the corpus writes them.
            "annotation_block" => !matches!(context.kind(), "enumerator" | "field_declaration"),
            _ => false,
        }
}

/// How a line-starting token is indented: relative to which earlier token's
/// line, and one level deeper or not.
struct IndentRule {
    /// The token whose line sets the base (an opening bracket or the first
    /// token of a context); `None` for the top level.
    base: Option<usize>,
    deeper: bool,
    /// The token closes the bracket that sets the base.
    closes: bool,
}

struct Layout<'t> {
    tokens: Vec<Token<'t>>,
    /// The indentation (in levels) of each output line, filled in order.
    line_indent: Vec<usize>,
}

impl<'t> Layout<'t> {
    /// The index of the token that starts at `byte` (or the last one before).
    fn token_at(&self, byte: usize) -> usize {
        self.tokens
            .partition_point(|token| token.node.start_byte() <= byte)
            .saturating_sub(1)
    }

    fn rule(&self, index: usize) -> IndentRule {
        let token = self.tokens[index].node;
        let mut child = token;
        while let Some(ancestor) = child.parent() {
            if let Some(rule) = self.bracket_rule(ancestor, child, token) {
                return rule;
            }
            if ancestor.start_byte() < token.start_byte() && is_continuation_context(ancestor) {
                return IndentRule {
                    base: Some(self.token_at(ancestor.start_byte())),
                    deeper: !keeps_context_indent(ancestor, child, token),
                    closes: false,
                };
            }
            child = ancestor;
        }
        IndentRule {
            base: None,
            deeper: false,
            closes: false,
        }
    }

    /// The rule when `token` (inside `child`, a child of `node`) lies within
    /// or closes a bracket pair of `node`'s own children.
    fn bracket_rule(&self, node: Node, child: Node, token: Node) -> Option<IndentRule> {
        let mut open: Vec<Node> = Vec::new();
        let mut cursor = node.walk();
        for sibling in node.children(&mut cursor) {
            if sibling.start_byte() >= child.start_byte() {
                break;
            }
            if sibling.is_named() {
                continue;
            }
            if is_opener(sibling.kind()) {
                open.push(sibling);
            } else if is_closer(sibling.kind()) {
                open.pop();
            }
        }
        let opener = *open.last()?;
        let closes = child == token && !token.is_named() && is_closer(token.kind());
        Some(IndentRule {
            base: Some(self.token_at(opener.start_byte())),
            deeper: !closes,
            closes,
        })
    }

    fn indent_of(&self, rule: &IndentRule) -> usize {
        match rule.base {
            None => 0,
            // The base is on an earlier line, always recorded; the fallback
            // only guards against a tree shape never seen.
            Some(base) => {
                let line = self.tokens[base].line;
                self.line_indent.get(line).copied().unwrap_or(0) + usize::from(rule.deeper)
            }
        }
    }

    /// The indentation of a line that starts with token `index`. A comment
    /// takes that of the code after it, or of the inside of the bracket
    /// that code closes.
    fn line_start_indent(&self, index: usize) -> usize {
        if self.tokens[index].comment.is_some()
            && let Some(next) =
                (index + 1..self.tokens.len()).find(|&next| self.tokens[next].comment.is_none())
        {
            let rule = self.rule(next);
            return self.indent_of(&rule) + usize::from(rule.closes);
        }
        self.indent_of(&self.rule(index))
    }
}

/// Whether one space separates `previous` and `next` on one line.
fn spaced(previous: &Token, next: &Token) -> bool {
    if let Some(comment) = next.comment {
        return comment == CommentKind::Line || next.spaced_before;
    }
    if previous.comment.is_some() {
        return next.spaced_before;
    }
    let (p, n) = (kind(previous), kind(next));
    let (p_named, n_named) = (previous.node.is_named(), next.node.is_named());
    let p_op = |text: &str| !p_named && p == text;
    let n_op = |text: &str| !n_named && n == text;
    if n_op(",") || n_op(";") || n_op(")") || n_op("]") {
        return false;
    }
    if n_op("]]") {
        return !p_op("[[");
    }
    if p_op("(") || p_op("[") {
        return false;
    }
    if p_op("[[") {
        return true;
    }
    if p_op("{") && n_op("}") {
        return false;
    }
    if p_op("::") || p_op(".::") || p_op("..::") {
        return false;
    }
    if n_op("::") && next.node.prev_sibling().is_some() {
        return false;
    }
    if p_op(".") || n_op(".") {
        return false;
    }
    if is_prefix_operator(previous) {
        // `- -x`, not `--x`.
        let first = next.text.chars().next();
        return matches!((p, first), ("-", Some('-')) | ("+", Some('+')));
    }
    if is_postfix_operator(next) {
        return false;
    }
    let n_parent = parent_kind(next.node);
    let p_parent = parent_kind(previous.node);
    if n_op("(") {
        return !matches!(
            n_parent,
            "argument_list" | "parameter_list" | "function_variant" | "cast_expression"
        );
    }
    if n_op("[") {
        return !matches!(n_parent, "array_type" | "subscript_expression");
    }
    let angle = |parent: &str| matches!(parent, "cast_expression" | "deferred_size");
    if (n_op("<") || n_op(">")) && angle(n_parent) || (p_op("<") && angle(p_parent)) {
        return false;
    }
    if p_op(">") && p_parent == "cast_expression" {
        return false;
    }
    if p_op("operator") && p_parent == "operator_call" {
        return false;
    }
    if n_op(":") {
        return n_parent == "conditional_expression";
    }
    true
}

fn is_prefix_operator(token: &Token) -> bool {
    !token.node.is_named()
        && matches!(
            parent_kind(token.node),
            "unary_expression" | "update_expression"
        )
        && token.node.prev_sibling().is_none()
}

fn is_postfix_operator(token: &Token) -> bool {
    !token.node.is_named()
        && parent_kind(token.node) == "update_expression"
        && token.node.prev_sibling().is_some()
}

/// Lays out the tokens of `tree` (which has no syntax errors) again.
pub(super) fn layout(tree: &Tree, text: &str) -> String {
    let tokens = tokens(tree, text);
    let line_count = tokens.last().map_or(0, |token| token.line + 1);
    let mut layout = Layout {
        tokens,
        line_indent: Vec::with_capacity(line_count),
    };
    let mut out = String::with_capacity(text.len() + text.len() / 8);
    for index in 0..layout.tokens.len() {
        let token = &layout.tokens[index];
        let starts_line = index == 0 || token.newlines_before > 0;
        if starts_line {
            let indent = layout.line_start_indent(index);
            layout.line_indent.push(indent);
            if index > 0 {
                let previous = &layout.tokens[index - 1];
                let blank = token.newlines_before > 1
                    && !opens(previous)
                    && !closes(token)
                    && !continues_statement(token);
                out.push('\n');
                if blank {
                    out.push('\n');
                }
            }
            let token = &layout.tokens[index];
            out.extend(std::iter::repeat_n(' ', indent * INDENT));
            out.push_str(token.text);
        } else {
            if spaced(&layout.tokens[index - 1], token) {
                out.push(' ');
            }
            out.push_str(token.text);
        }
    }
    if !out.is_empty() {
        out.push('\n');
    }
    out
}
