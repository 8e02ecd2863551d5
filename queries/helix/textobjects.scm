; MDL text objects for Helix.
(function_declaration
  body: (_) @function.inside) @function.around

(function_variant
  body: (_) @function.inside) @function.around

(struct_declaration
  body: (_) @class.inside) @class.around

(enum_declaration
  body: (_) @class.inside) @class.around

(parameter_list
  ((parameter) @parameter.inside . ","? @parameter.around) @parameter.around)

(argument_list
  ((_) @parameter.inside . ","? @parameter.around) @parameter.around)

(annotation_block
  ((annotation) @entry.inside . ","? @entry.around) @entry.around)

(enumerator_list
  ((enumerator) @entry.inside . ","? @entry.around) @entry.around)

(field_declaration) @entry.around

(comment) @comment.inside

(comment)+ @comment.around
