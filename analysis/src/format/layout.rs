//! The layout: the tree's tokens laid out again, with the author's line
//! breaks, the indentation of the nesting and the spacing rules of
//! `docs/formatting.md`. The input has `\n` line ends only.

use crate::syntax::{NodeExt, kind};
use tree_sitter::{Node, Tree};

/// Spaces per indentation level.
const INDENT: usize = 4;

/// One leaf of the tree as the layout sees it: a token, a whole string
/// literal, or a comment, with what the layout needs of its place in the
/// tree (gathered in one walk: tree-sitter finds a node's parent and
/// siblings by searching from the root).
struct Token<'t> {
    /// The node's kind; an anonymous token's kind is its text.
    kind: &'t str,
    named: bool,
    parent_kind: &'t str,
    /// Whether the token is its parent's first child.
    first_child: bool,
    text: &'t str,
    comment: Option<CommentKind>,
    /// Line breaks in the whitespace before the token.
    newlines_before: usize,
    /// Whether any whitespace separates the token from the previous one.
    spaced_before: bool,
    /// The output line the token is on.
    line: usize,
    /// How the token is indented if it starts a line.
    rule: IndentRule,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum CommentKind {
    Line,
    Block,
}

/// A node on the path from the root to the token being collected.
struct Frame<'t> {
    node: Node<'t>,
    /// Whether the node is a continuation context.
    context: bool,
    /// The first token inside the node, once collected.
    first_token: Option<usize>,
    /// The opening brackets among the node's children so far that are not
    /// closed yet (token indices).
    open: Vec<usize>,
    /// The children of the node visited so far.
    children_seen: usize,
    /// The innermost frame below this one that can decide an indentation
    /// (a continuation context, or one with a bracket open), fixed when
    /// this one is pushed: a frame's brackets change only between its
    /// children. [`indent_rule`] skips the others, which keeps a deep tree
    /// (a chain of 100,000 `+`) linear.
    decider_below: Option<usize>,
}

/// The tokens of `tree` in source order: leaves, with string literals and
/// comments whole.
fn tokens<'t>(tree: &'t Tree, text: &'t str) -> Vec<Token<'t>> {
    let mut tokens: Vec<Token<'t>> = Vec::new();
    let mut frames: Vec<Frame<'t>> = Vec::new();
    let mut previous_end = 0;
    let mut line = 0;
    let mut cursor = tree.walk();
    'nodes: loop {
        let node = cursor.node();
        let atomic = matches!(node.node_kind(), kind::STRING_LITERAL | kind::COMMENT);
        let parent_kind = frames.last().map_or("", |frame| frame.node.node_kind());
        let first_child = frames.last().is_none_or(|frame| frame.children_seen == 0);
        if let Some(frame) = frames.last_mut() {
            frame.children_seen += 1;
        }
        let leaf = atomic || node.child_count() == 0;
        if leaf && node.start_byte() < node.end_byte() {
            let index = tokens.len();
            for frame in frames.iter_mut().rev() {
                if frame.first_token.is_some() {
                    break;
                }
                frame.first_token = Some(index);
            }
            // Leaves never overlap in a tree; were one to, the formatter's
            // own check would find the text changed.
            let gap = text.get(previous_end..node.start_byte()).unwrap_or("");
            let newlines_before = gap.matches('\n').count();
            if newlines_before > 0 && index > 0 {
                line += 1;
            }
            let mut token_text = &text[node.byte_range()];
            let comment = if node.node_kind() != kind::COMMENT {
                None
            } else if token_text.starts_with("//") {
                token_text = token_text.trim_end();
                Some(CommentKind::Line)
            } else {
                Some(CommentKind::Block)
            };
            let rule = indent_rule(&frames, node);
            if !node.is_named()
                && let Some(frame) = frames.last_mut()
            {
                if is_opener(node.node_kind()) {
                    frame.open.push(index);
                } else if is_closer(node.node_kind()) {
                    frame.open.pop();
                }
            }
            tokens.push(Token {
                kind: node.node_kind(),
                named: node.is_named(),
                parent_kind,
                first_child,
                text: token_text,
                comment,
                newlines_before,
                spaced_before: !gap.is_empty(),
                line,
                rule,
            });
            previous_end = node.end_byte();
        }
        if !leaf && cursor.goto_first_child() {
            let decider_below = frames.len().checked_sub(1).and_then(|parent| {
                let frame = &frames[parent];
                if frame.context || !frame.open.is_empty() {
                    Some(parent)
                } else {
                    frame.decider_below
                }
            });
            frames.push(Frame {
                node,
                context: is_continuation_context(node, parent_kind),
                first_token: None,
                open: Vec::new(),
                children_seen: 0,
                decider_below,
            });
            continue;
        }
        loop {
            if cursor.goto_next_sibling() {
                continue 'nodes;
            }
            if !cursor.goto_parent() {
                break 'nodes;
            }
            frames.pop();
        }
    }
    tokens
}

/// How `token` is indented if it starts a line, from the innermost of its
/// ancestors (`frames`, root first) that decides: a bracket of that
/// ancestor's children that is open, or a continuation context that began
/// before the token.
fn indent_rule(frames: &[Frame], token: Node) -> IndentRule {
    let mut next = frames.len().checked_sub(1);
    while let Some(depth) = next {
        let frame = &frames[depth];
        next = frame.decider_below;
        let child = frames.get(depth + 1).map_or(token, |inner| inner.node);
        if let Some(&opener) = frame.open.last() {
            let closes = child == token && !token.is_named() && is_closer(token.node_kind());
            return IndentRule {
                base: Some(opener),
                deeper: !closes,
                closes,
            };
        }
        if frame.context && frame.node.start_byte() < token.start_byte() {
            let own_token = depth + 1 == frames.len();
            return IndentRule {
                base: frame.first_token,
                deeper: !keeps_context_indent(frame.node, child, token, own_token),
                closes: false,
            };
        }
    }
    IndentRule {
        base: None,
        deeper: false,
        closes: false,
    }
}

fn is_opener(kind: &str) -> bool {
    matches!(kind, "(" | "[" | "[[" | "{")
}

fn is_closer(kind: &str) -> bool {
    matches!(kind, ")" | "]" | "]]" | "}")
}

/// Whether the token is an opening bracket (`(`, `[`, `[[`, `{`).
fn opens(token: &Token) -> bool {
    !token.named && is_opener(token.kind)
}

/// Whether the token is a closing bracket.
fn closes(token: &Token) -> bool {
    !token.named && is_closer(token.kind)
}

/// Whether a line-starting token continues the construct above it at that
/// construct's own level (see [`keeps_context_indent`]: a body's `{`,
/// `else`, the `while` of a do-loop, a material's `=`, a let's `in`, an
/// annotation block), so that no blank line may separate them.
fn continues_construct(token: &Token) -> bool {
    token.rule.base.is_some() && !token.rule.deeper && !token.rule.closes
}

/// Nodes whose lines after the first are continuation lines, one level
/// deeper than the node's first line: declarations, statements, list
/// elements and let-expressions.
fn is_continuation_context(node: Node, parent_kind: &str) -> bool {
    if node.is_extra() {
        return false;
    }
    let kind = node.node_kind();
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
    listed || (node.is_named() && parent_kind == "argument_list")
}

/// Whether `child`, a child of the context `context` that holds the
/// line-starting token `token`, keeps the context's own indentation rather
/// than a continuation's: `else`, the `while` of a do-loop, the `=` of a
/// function's expression body, the `in` of a let, bodies that start a line
/// (`{` on its own line) and the annotation blocks of declarations and
/// parameters that start a line. `own_token`: the token is a child of the
/// context itself.
fn keeps_context_indent(context: Node, child: Node, token: Node, own_token: bool) -> bool {
    let kind = token.node_kind();
    if own_token && !token.is_named() {
        match (context.node_kind(), kind) {
            ("if_statement", "else") | ("do_statement", "while") | ("let_expression", "in") => {
                return true;
            }
            ("function_declaration" | "function_variant", "=") => return true,
            _ => {}
        }
    }
    child.start_byte() == token.start_byte()
        && match child.node_kind() {
            kind::COMPOUND_STATEMENT
            | kind::FIELD_DECLARATION_LIST
            | kind::ENUMERATOR_LIST
            | kind::SWITCH_BODY => true,
            // An enumerator's or a field's annotations on a line of their
            // own are indented under it, as the corpus writes them.
            kind::ANNOTATION_BLOCK => !matches!(
                context.node_kind(),
                kind::ENUMERATOR | kind::FIELD_DECLARATION
            ),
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
    /// For each token, the first token from it on that is not a comment.
    next_code: Vec<Option<usize>>,
    /// The indentation (in levels) of each output line, filled in order.
    line_indent: Vec<usize>,
}

impl Layout<'_> {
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
            && let Some(next) = self.next_code[index]
        {
            let rule = &self.tokens[next].rule;
            return self.indent_of(rule) + usize::from(rule.closes);
        }
        self.indent_of(&self.tokens[index].rule)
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
    let (p, n) = (previous.kind, next.kind);
    let (p_named, n_named) = (previous.named, next.named);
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
    if n_op("::") && !next.first_child {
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
    let (n_parent, p_parent) = (next.parent_kind, previous.parent_kind);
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
    !token.named
        && matches!(token.parent_kind, "unary_expression" | "update_expression")
        && token.first_child
}

fn is_postfix_operator(token: &Token) -> bool {
    !token.named && token.parent_kind == "update_expression" && !token.first_child
}

/// Lays out the tokens of `tree` (which has no syntax errors) again.
pub(super) fn layout(tree: &Tree, text: &str) -> String {
    let tokens = tokens(tree, text);
    let line_count = tokens.last().map_or(0, |token| token.line + 1);
    let mut next_code = vec![None; tokens.len()];
    let mut next = None;
    for (index, token) in tokens.iter().enumerate().rev() {
        if token.comment.is_none() {
            next = Some(index);
        }
        next_code[index] = next;
    }
    let mut layout = Layout {
        tokens,
        next_code,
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
                    && !continues_construct(token);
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
