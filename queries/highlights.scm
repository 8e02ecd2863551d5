; MDL highlights for Neovim (nvim-treesitter capture names).
; Later patterns take precedence over earlier ones, as in Neovim and
; tree-sitter-highlight 0.22+: general patterns come first.

; Names in general
(identifier) @variable

(reserved_identifier) @keyword

(type_identifier) @type

(qualified_type
  name: (identifier) @type)

(qualified_name
  module: (identifier) @module)

(qualified_type
  module: (identifier) @module)

(qualified_import
  (identifier) @module)

(import_path
  (identifier) @module)

(unicode_identifier) @module

((qualified_name
  module: (identifier) @module.builtin)
  (#any-of? @module.builtin "std" "limits" "anno" "state" "math" "tex" "debug" "df" "scene"))

((qualified_type
  module: (identifier) @module.builtin)
  (#any-of? @module.builtin "std" "limits" "anno" "state" "math" "tex" "debug" "df" "scene"))

((qualified_import
  .
  (identifier) @module.builtin)
  (#any-of? @module.builtin "std" "limits" "anno" "state" "math" "tex" "debug" "df" "scene"))

((import_path
  .
  (identifier) @module.builtin)
  (#any-of? @module.builtin "std" "limits" "anno" "state" "math" "tex" "debug" "df" "scene"))

; Types
(builtin_type) @type.builtin

((builtin_type) @type.builtin.material
  (#any-of? @type.builtin.material
    "material" "material_surface" "material_emission" "material_volume" "material_geometry"))

((builtin_type) @type.builtin.df
  (#any-of? @type.builtin.df "bsdf" "edf" "vdf" "hair_bsdf"))

(auto_type) @type.builtin

(struct_declaration
  name: (identifier) @type.definition)

(enum_declaration
  name: (identifier) @type.definition)

(typedef_declaration
  name: (identifier) @type.definition)

(struct_category_declaration
  name: (identifier) @type.definition)

(deferred_size
  name: (identifier) @variable.parameter)

; Functions and materials
(function_declaration
  name: (identifier) @function)

(function_variant
  name: (identifier) @function)

(function_declaration
  return_type: (builtin_type
    "material")
  name: (identifier) @function.material)

(function_variant
  return_type: (builtin_type
    "material")
  name: (identifier) @function.material)

(call_expression
  function: (identifier) @function.call)

(call_expression
  function: (qualified_name
    name: (identifier) @function.call))

((call_expression
  function: (qualified_name
    module: (identifier) @module.builtin
    name: (identifier) @function.builtin))
  (#any-of? @module.builtin "std" "math" "state" "tex" "debug" "limits" "scene"))

((call_expression
  function: (qualified_name
    module: (identifier) @module.builtin
    name: (identifier) @function.builtin.df))
  (#eq? @module.builtin "df"))

(call_expression
  function: (builtin_type) @constructor)

(call_expression
  function: (array_type) @constructor)

(operator_call
  "operator" @keyword.operator
  operator: (operator_name) @operator)

; Parameters, fields and arguments
(parameter
  name: (identifier) @variable.parameter)

(named_argument
  name: (identifier) @variable.parameter)

(field_declaration
  name: (identifier) @variable.member)

(member_expression
  member: (identifier) @variable.member)

(enumerator
  name: (identifier) @constant)

(constant_declarator
  name: (identifier) @constant)

; Annotations
(annotation
  name: (identifier) @attribute)

(annotation
  name: (qualified_name
    name: (identifier) @attribute))

((annotation
  name: (qualified_name
    module: (identifier) @module.builtin
    name: (identifier) @attribute.builtin))
  (#eq? @module.builtin "anno"))

(annotation_declaration
  name: (identifier) @attribute)

(annotation_block
  [
    "[["
    "]]"
  ] @punctuation.special)

; Literals
(boolean_literal) @boolean

(enum_literal) @constant.builtin

(integer_literal) @number

(float_literal) @number.float

(string_literal) @string

(escape_sequence) @string.escape

(version_declaration
  version: (float_literal) @number.float)

; Neovim spell-checks comments; @spell is no colour, so it comes first.
(comment) @spell

(comment) @comment

((comment) @comment.documentation
  (#match? @comment.documentation "^/[*][*][^*/]"))

; Keywords
[
  "mdl"
  "module"
  "package"
  (export_keyword)
  "using"
] @keyword

"import" @keyword.import

[
  "struct"
  "enum"
  "typedef"
  "annotation"
  "struct_category"
] @keyword.type

[
  "const"
  "uniform"
  "varying"
  (declarative_keyword)
] @keyword.modifier

[
  "if"
  "else"
  "switch"
  "case"
  "default"
] @keyword.conditional

[
  "for"
  "while"
  "do"
  "break"
  "continue"
] @keyword.repeat

"return" @keyword.return

[
  "let"
  "in"
  "cast"
] @keyword.operator

; Operators and punctuation
[
  "="
  "*="
  "/="
  "%="
  "+="
  "-="
  "<<="
  ">>="
  ">>>="
  "&="
  "^="
  "|="
  "||"
  "&&"
  "|"
  "^"
  "&"
  "=="
  "!="
  "<"
  "<="
  ">"
  ">="
  "<<"
  ">>"
  ">>>"
  "+"
  "-"
  "*"
  "/"
  "%"
  "!"
  "~"
  "++"
  "--"
] @operator

(conditional_expression
  [
    "?"
    ":"
  ] @keyword.conditional.ternary)

; The import wildcard shares its token with multiplication.
(wildcard
  "*" @character.special)

[
  "("
  ")"
  "["
  "]"
  "{"
  "}"
] @punctuation.bracket

[
  ";"
  ","
  "."
  "::"
  ".::"
  "..::"
] @punctuation.delimiter

(named_argument
  ":" @punctuation.delimiter)

(switch_case
  ":" @punctuation.delimiter)

(default_case
  ":" @punctuation.delimiter)
