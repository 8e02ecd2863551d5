; MDL indentation (nvim-treesitter).
[
  (compound_statement)
  (field_declaration_list)
  (enumerator_list)
  (switch_body)
  (parameter_list)
  (argument_list)
  (annotation_block)
  (parenthesized_expression)
  (let_expression)
] @indent.begin

(switch_case) @indent.begin

(default_case) @indent.begin

[
  "}"
  ")"
  "]]"
] @indent.branch @indent.end

(comment) @indent.auto

(ERROR) @indent.auto
