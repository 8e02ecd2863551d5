; MDL scopes, definitions and references for Helix.
[
  (function_declaration)
  (function_variant)
  (compound_statement)
  (for_statement)
  (switch_case)
  (default_case)
  (let_expression)
] @local.scope

(parameter
  name: (identifier) @local.definition.variable.parameter)

(deferred_size
  name: (identifier) @local.definition.variable.parameter)

(variable_declarator
  name: (identifier) @local.definition.variable)

(identifier) @local.reference
