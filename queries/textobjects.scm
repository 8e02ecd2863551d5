; MDL text objects (nvim-treesitter-textobjects names).

(function_declaration) @function.outer

(function_variant) @function.outer

(function_declaration
  body: (compound_statement
    .
    "{"
    .
    (_) @_start @_end
    (_)? @_end
    .
    "}"
    (#make-range! "function.inner" @_start @_end)))

(function_declaration
  "="
  body: (_) @function.inner)

(function_variant
  body: (_) @function.inner)

(struct_declaration) @class.outer

(enum_declaration) @class.outer

(struct_declaration
  body: (field_declaration_list
    .
    "{"
    .
    (_) @_start @_end
    (_)? @_end
    .
    "}"
    (#make-range! "class.inner" @_start @_end)))

(enum_declaration
  body: (enumerator_list
    .
    "{"
    .
    (_) @_start @_end
    (_)? @_end
    .
    "}"
    (#make-range! "class.inner" @_start @_end)))

(parameter) @parameter.inner

(parameter_list
  "," @_start
  .
  (parameter) @_end
  (#make-range! "parameter.outer" @_start @_end))

(parameter_list
  .
  (parameter) @_start
  .
  ","? @_end
  (#make-range! "parameter.outer" @_start @_end))

(argument_list
  [
    (named_argument)
    (_expression)
  ] @parameter.inner)

(call_expression) @call.outer

(call_expression
  arguments: (argument_list
    .
    "("
    .
    (_) @_start
    (_)? @_end
    .
    ")"
    (#make-range! "call.inner" @_start @_end)))

[
  (if_statement)
  (switch_statement)
  (conditional_expression)
] @conditional.outer

(if_statement
  consequence: (_) @conditional.inner)

(if_statement
  alternative: (_) @conditional.inner)

(switch_statement
  body: (_) @conditional.inner)

[
  (for_statement)
  (while_statement)
  (do_statement)
] @loop.outer

(for_statement
  body: (_) @loop.inner)

(while_statement
  body: (_) @loop.inner)

(do_statement
  body: (_) @loop.inner)

[
  (compound_statement)
  (let_expression)
] @block.outer

(compound_statement
  .
  "{"
  .
  (_) @_start @_end
  (_)? @_end
  .
  "}"
  (#make-range! "block.inner" @_start @_end))

(return_statement) @return.outer

(return_statement
  value: (_) @return.inner)

(comment) @comment.outer

(annotation_block) @attribute.outer

(annotation) @attribute.inner

(_statement) @statement.outer

[
  (integer_literal)
  (float_literal)
] @number.inner

(assignment_expression
  left: (_) @assignment.lhs
  right: (_) @assignment.rhs @assignment.inner) @assignment.outer

(variable_declarator
  name: (_) @assignment.lhs
  value: (_) @assignment.rhs @assignment.inner) @assignment.outer
