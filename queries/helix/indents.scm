; MDL indentation for Helix.
[
  (compound_statement)
  (field_declaration_list)
  (enumerator_list)
  (switch_body)
  (parameter_list)
  (argument_list)
  (annotation_block)
  (let_expression)
  (switch_case)
  (default_case)
] @indent

[
  "}"
  ")"
  "]]"
] @outdent

(if_statement
  consequence: (_) @indent
  (#not-kind-eq? @indent "compound_statement")
  (#set! "scope" "all"))

(while_statement
  body: (_) @indent
  (#not-kind-eq? @indent "compound_statement")
  (#set! "scope" "all"))

(for_statement
  body: (_) @indent
  (#not-kind-eq? @indent "compound_statement")
  (#set! "scope" "all"))
