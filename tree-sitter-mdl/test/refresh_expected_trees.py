#!/usr/bin/env python3
"""Rewrites the expected trees of corpus files from the current parser.

`tree-sitter test --update` drops field names and refuses cases with ERROR
or MISSING nodes; this keeps both. Review every changed tree before
committing: the point of the corpus is that a person checked each one.

    python3 test/refresh_expected_trees.py test/corpus/errors.txt ...
"""

import re
import subprocess
import sys

RULE = "-" * 80
TOKEN = re.compile(r'\(|\)|"(?:[^"\\]|\\.)*"|[^\s()]+')


def pretty(sexp):
    result, depth, field = "", 0, None
    for token in TOKEN.findall(sexp):
        if token == "(":
            if result:
                result += "\n" + "  " * depth
            if field:
                result += field + " "
                field = None
            result += "("
            depth += 1
        elif token == ")":
            result += ")"
            depth -= 1
        elif token.endswith(":"):
            field = token
        else:
            result += token if result.endswith("(") else " " + token
    return result


def tree_of(source):
    completed = subprocess.run(
        ["cargo", "run", "-q", "--example", "sexp"],
        input=source + "\n",
        capture_output=True,
        text=True,
        check=True,
    )
    return pretty(completed.stdout.strip())


def main():
    for path in sys.argv[1:]:
        text = open(path).read()
        parts = re.split(r"^(={80}\n.*?\n={80}\n)", text, flags=re.M)
        out = parts[0]
        for header, body in zip(parts[1::2], parts[2::2]):
            source = body.split("\n" + RULE + "\n", 1)[0].strip("\n")
            out += f"{header}\n{source}\n\n{RULE}\n\n{tree_of(source)}\n\n"
        open(path, "w").write(out)


if __name__ == "__main__":
    main()
