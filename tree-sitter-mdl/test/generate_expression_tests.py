#!/usr/bin/env python3
"""Writes test/corpus/expressions_precedence.txt.

The expected trees are computed here from the operator table of section 5.4
of the MDL 1.4 specification, independently of grammar.js, so that the
tests check the grammar against the spec rather than against itself.
Run it from tree-sitter-mdl/ after changing the table below.
"""

from itertools import combinations

# Section 5.4, binary operators from highest to lowest precedence.
BINARY_LEVELS = [
    ["*", "/", "%"],
    ["+", "-"],
    ["<<", ">>", ">>>"],
    ["<", "<=", ">", ">="],
    ["==", "!="],
    ["&"],
    ["^"],
    ["|"],
    ["&&"],
    ["||"],
]
ASSIGNMENT_OPERATORS = ["=", "*=", "/=", "%=", "+=", "-=", "<<=", ">>=", ">>>=", "&=", "^=", "|="]
PREFIX_OPERATORS = ["!", "~", "-", "+"]
UPDATE_OPERATORS = ["++", "--"]

ID = "(identifier)"


def binary(left, right):
    return f"(binary_expression left: {left} right: {right})"


def assignment(left, right):
    return f"(assignment_expression left: {left} right: {right})"


def unary(argument):
    return f"(unary_expression argument: {argument})"


def update(argument):
    return f"(update_expression argument: {argument})"


def conditional(condition, consequence, alternative):
    return (
        f"(conditional_expression condition: {condition} "
        f"consequence: {consequence} alternative: {alternative})"
    )


def case(name, expression, tree):
    return name, f"float f() = {expression};", (
        "(source_file (function_declaration return_type: (builtin_type) "
        f"name: (identifier) parameters: (parameter_list) body: {tree}))"
    )


def cases():
    level_of = {op: i for i, ops in enumerate(BINARY_LEVELS) for op in ops}
    # Every operator is left-associative (section 5.4).
    for op in level_of:
        yield case(f"{op} is left-associative", f"a {op} b {op} c", binary(binary(ID, ID), ID))
    # Every pair of operators of different levels, both orders.
    for high_ops, low_ops in combinations(BINARY_LEVELS, 2):
        for high in high_ops:
            for low in low_ops:
                yield case(
                    f"{high} binds tighter than {low} on the right",
                    f"a {low} b {high} c",
                    binary(ID, binary(ID, ID)),
                )
                yield case(
                    f"{high} binds tighter than {low} on the left",
                    f"a {high} b {low} c",
                    binary(binary(ID, ID), ID),
                )
    # Operators of one level associate left to right among themselves.
    for ops in BINARY_LEVELS:
        for first, second in combinations(ops, 2):
            yield case(
                f"{first} and {second} share a level",
                f"a {first} b {second} c",
                binary(binary(ID, ID), ID),
            )
            yield case(
                f"{second} and {first} share a level",
                f"a {second} b {first} c",
                binary(binary(ID, ID), ID),
            )
    # Assignment operators are right-associative and bind loosest.
    for op in ASSIGNMENT_OPERATORS:
        yield case(f"{op} is right-associative", f"a {op} b {op} c", assignment(ID, assignment(ID, ID)))
        yield case(f"{op} binds looser than ||", f"a {op} b || c", assignment(ID, binary(ID, ID)))
        yield case(
            f"{op} in a conditional's alternative",
            f"a ? b : c {op} d",
            conditional(ID, ID, assignment(ID, ID)),
        )
    # Prefix operators bind tighter than every binary operator.
    for prefix in PREFIX_OPERATORS:
        for ops in (BINARY_LEVELS[0], BINARY_LEVELS[-1]):
            op = ops[0]
            yield case(f"prefix {prefix} before {op}", f"{prefix}a {op} b", binary(unary(ID), ID))
        yield case(f"prefix {prefix} is right-associative", f"{prefix} {prefix}a", unary(unary(ID)))
    for op in UPDATE_OPERATORS:
        yield case(f"prefix {op} before *", f"{op}a * b", binary(update(ID), ID))
        yield case(f"postfix {op} before *", f"a{op} * b", binary(update(ID), ID))
        yield case(f"postfix {op} binds tighter than prefix -", f"-a{op}", unary(update(ID)))
        yield case(f"prefix {op} of a member", f"{op}a.b", update(f"(member_expression object: {ID} member: {ID})"))
    # The conditional operator.
    yield case("conditional is right-associative", "a ? b : c ? d : e", conditional(ID, ID, conditional(ID, ID, ID)))
    yield case("conditional below ||", "a || b ? c : d", conditional(binary(ID, ID), ID, ID))
    yield case("conditional in an assignment", "a = b ? c : d", assignment(ID, conditional(ID, ID, ID)))
    yield case(
        "conditional with a comma in the middle",
        "a ? b, c : d",
        conditional(ID, f"(comma_expression left: {ID} right: {ID})", ID),
    )
    yield case(
        "nested conditional in the middle",
        "a ? b ? c : d : e",
        conditional(ID, conditional(ID, ID, ID), ID),
    )


def main():
    with open("test/corpus/expressions_precedence.txt", "w") as out:
        out.write("")
        for name, source, tree in cases():
            out.write("=" * 80 + "\n" + name + "\n" + "=" * 80 + "\n\n")
            out.write(source + "\n\n" + "-" * 80 + "\n\n" + tree + "\n\n")


if __name__ == "__main__":
    main()
