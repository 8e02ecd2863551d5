; MDL highlights for Helix (Helix scope names).
; Later patterns take precedence over earlier ones (Helix 24.03 and later):
; general patterns come first.

; Names in general
(identifier) @variable

(reserved_identifier) @keyword

(type_identifier) @type

(qualified_type
  name: (identifier) @type)

(qualified_name
  module: (identifier) @namespace)

(qualified_type
  module: (identifier) @namespace)

(qualified_import
  (identifier) @namespace)

(import_path
  (identifier) @namespace)

(unicode_identifier) @namespace

((qualified_name
  module: (identifier) @namespace.builtin)
  (#any-of? @namespace.builtin "std" "limits" "anno" "state" "math" "tex" "debug" "df" "scene"))

((qualified_type
  module: (identifier) @namespace.builtin)
  (#any-of? @namespace.builtin "std" "limits" "anno" "state" "math" "tex" "debug" "df" "scene"))

((qualified_import
  .
  (identifier) @namespace.builtin)
  (#any-of? @namespace.builtin "std" "limits" "anno" "state" "math" "tex" "debug" "df" "scene"))

((import_path
  .
  (identifier) @namespace.builtin)
  (#any-of? @namespace.builtin "std" "limits" "anno" "state" "math" "tex" "debug" "df" "scene"))

; Types
(builtin_type) @type.builtin

((builtin_type) @type.builtin.material
  (#any-of? @type.builtin.material
    "material" "material_surface" "material_emission" "material_volume" "material_geometry"))

((builtin_type) @type.builtin.df
  (#any-of? @type.builtin.df "bsdf" "edf" "vdf" "hair_bsdf"))

(auto_type) @type.builtin

(struct_declaration
  name: (identifier) @type)

(enum_declaration
  name: (identifier) @type)

(typedef_declaration
  name: (identifier) @type)

(struct_category_declaration
  name: (identifier) @type)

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
  function: (identifier) @function)

(call_expression
  function: (qualified_name
    name: (identifier) @function))

((call_expression
  function: (qualified_name
    module: (identifier) @namespace.builtin
    name: (identifier) @function.builtin))
  (#any-of? @namespace.builtin "std" "math" "state" "tex" "debug" "limits" "scene"))

((call_expression
  function: (qualified_name
    module: (identifier) @namespace.builtin
    name: (identifier) @function.builtin.df))
  (#eq? @namespace.builtin "df"))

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
  name: (identifier) @variable.other.member)

(member_expression
  member: (identifier) @variable.other.member)

(enumerator
  name: (identifier) @type.enum.variant)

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
    module: (identifier) @namespace.builtin
    name: (identifier) @attribute.builtin))
  (#eq? @namespace.builtin "anno"))

(annotation_declaration
  name: (identifier) @attribute)

(annotation_block
  [
    "[["
    "]]"
  ] @punctuation.special)

; Literals
(boolean_literal) @constant.builtin.boolean

(enum_literal) @constant.builtin

(integer_literal) @constant.numeric.integer

(float_literal) @constant.numeric.float

(string_literal) @string

(escape_sequence) @constant.character.escape

(version_declaration
  version: (float_literal) @constant.numeric.float)

(comment) @comment

((comment) @comment.block.documentation
  (#match? @comment.block.documentation "^/[*][*][^*/]"))

; Keywords
[
  "mdl"
  "module"
  "package"
  (export_keyword)
  "using"
] @keyword

"import" @keyword.control.import

[
  "struct"
  "enum"
  "typedef"
  "annotation"
  "struct_category"
] @keyword.storage.type

[
  "const"
  "uniform"
  "varying"
  (declarative_keyword)
] @keyword.storage.modifier

[
  "if"
  "else"
  "switch"
  "case"
  "default"
] @keyword.control.conditional

[
  "for"
  "while"
  "do"
  "break"
  "continue"
] @keyword.control.repeat

"return" @keyword.control.return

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
  ] @keyword.operator)

; The import wildcard shares its token with multiplication.
(wildcard
  "*" @special)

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
