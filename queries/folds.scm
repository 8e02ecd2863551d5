; MDL folds (nvim-treesitter).
[
  (function_declaration)
  (function_variant)
  (struct_declaration)
  (enum_declaration)
  (compound_statement)
  (switch_body)
  (parameter_list)
  (argument_list)
  (annotation_block)
  (let_expression)
  (comment)
] @fold
