; MDL scopes, definitions and references (nvim-treesitter names).

; Scopes
[
  (source_file)
  (function_declaration)
  (function_variant)
  (compound_statement)
  (for_statement)
  (switch_case)
  (default_case)
  (let_expression)
] @local.scope

; Definitions
(function_declaration
  name: (identifier) @local.definition.function)

(function_variant
  name: (identifier) @local.definition.function)

(parameter
  name: (identifier) @local.definition.parameter)

(deferred_size
  name: (identifier) @local.definition.parameter)

(variable_declarator
  name: (identifier) @local.definition.var)

(constant_declarator
  name: (identifier) @local.definition.constant)

(struct_declaration
  name: (identifier) @local.definition.type)

(enum_declaration
  name: (identifier) @local.definition.type)

(typedef_declaration
  name: (identifier) @local.definition.type)

(field_declaration
  name: (identifier) @local.definition.field)

(enumerator
  name: (identifier) @local.definition.constant)

(annotation_declaration
  name: (identifier) @local.definition.macro)

(using_declaration
  name: (identifier) @local.definition.import)

; References
(identifier) @local.reference

(type_identifier) @local.reference
