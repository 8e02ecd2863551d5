// Comments of MDL, scanned outside the generated lexer because block
// comments nest as in NVIDIA's MDL compiler (its parser declares
// `COMMENTS FROM "/*" TO "*/" NESTED`), which no regular expression can
// match. Section 5.2 of the 1.4 specification ends a block comment at the
// first `*/`; the analysis warns where the two readings differ.
//
// A block comment that is never closed runs to the end of the file and is
// still one `comment` token, so that the parser sees one located mistake
// instead of hundreds; the analysis reports it at its `/*`.
//
// The text of a string literal is scanned here too: comments are extras,
// valid between any two tokens, and only the scanner's own string tokens
// tell it that a `/*` after a `"` is text. So is its end: the closing
// quote, or nothing where the line ends first, so that a string never
// closed is one located mistake and not a line of errors.

#include "tree_sitter/parser.h"

#include <stdbool.h>
#include <wctype.h>

enum TokenType {
  COMMENT,
  STRING_CONTENT,
  STRING_END,
  ERROR_SENTINEL,
};

void *tree_sitter_mdl_external_scanner_create(void) { return NULL; }

void tree_sitter_mdl_external_scanner_destroy(void *payload) { (void)payload; }

unsigned tree_sitter_mdl_external_scanner_serialize(void *payload, char *buffer) {
  (void)payload;
  (void)buffer;
  return 0;
}

void tree_sitter_mdl_external_scanner_deserialize(void *payload, const char *buffer,
                                                  unsigned length) {
  (void)payload;
  (void)buffer;
  (void)length;
}

static void advance(TSLexer *lexer) { lexer->advance(lexer, false); }

// After `//`: up to the end of the line.
static bool scan_line_comment(TSLexer *lexer) {
  while (!lexer->eof(lexer) && lexer->lookahead != '\n') {
    advance(lexer);
  }
  lexer->mark_end(lexer);
  lexer->result_symbol = COMMENT;
  return true;
}

// After `/*`: up to the `*/` that closes it, counting the `/*` inside.
// The depth is unbounded in principle; a counter of 64 bits cannot
// overflow within any file tree-sitter can hold.
static bool scan_block_comment(TSLexer *lexer) {
  unsigned long long depth = 1;
  while (!lexer->eof(lexer)) {
    if (lexer->lookahead == '*') {
      advance(lexer);
      if (lexer->lookahead == '/') {
        advance(lexer);
        if (--depth == 0) {
          break;
        }
      }
    } else if (lexer->lookahead == '/') {
      advance(lexer);
      if (lexer->lookahead == '*') {
        advance(lexer);
        depth++;
      }
    } else {
      advance(lexer);
    }
  }
  lexer->mark_end(lexer);
  lexer->result_symbol = COMMENT;
  return true;
}

// Inside a string literal: the characters up to a quote, a backslash or
// the end of the line.
static bool scan_string_content(TSLexer *lexer) {
  bool any = false;
  while (!lexer->eof(lexer) && lexer->lookahead != '"' && lexer->lookahead != '\\' &&
         lexer->lookahead != '\n') {
    advance(lexer);
    any = true;
  }
  lexer->mark_end(lexer);
  lexer->result_symbol = STRING_CONTENT;
  return any;
}

bool tree_sitter_mdl_external_scanner_scan(void *payload, TSLexer *lexer,
                                           const bool *valid_symbols) {
  (void)payload;
  // During error recovery every symbol is valid: read comments only.
  if (valid_symbols[STRING_END] && !valid_symbols[ERROR_SENTINEL]) {
    if (lexer->lookahead == '"') {
      advance(lexer);
      lexer->mark_end(lexer);
      lexer->result_symbol = STRING_END;
      return true;
    }
    // A string literal ends on its line (5.7.5): one that reaches the end
    // of its line or of the file ends there, with no quote.
    if (lexer->eof(lexer) || lexer->lookahead == '\n' || lexer->lookahead == '\r') {
      lexer->mark_end(lexer);
      lexer->result_symbol = STRING_END;
      return true;
    }
    if (lexer->lookahead == '\\') {
      // An escape sequence: the generated lexer reads it.
      return false;
    }
    return valid_symbols[STRING_CONTENT] && scan_string_content(lexer);
  }
  if (!valid_symbols[COMMENT]) {
    return false;
  }
  while (iswspace(lexer->lookahead)) {
    lexer->advance(lexer, true);
  }
  if (lexer->lookahead != '/') {
    return false;
  }
  advance(lexer);
  if (lexer->lookahead == '/') {
    advance(lexer);
    return scan_line_comment(lexer);
  }
  if (lexer->lookahead == '*') {
    advance(lexer);
    return scan_block_comment(lexer);
  }
  // A `/` of division: the generated lexer reads it again from its start.
  return false;
}
