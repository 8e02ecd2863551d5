/**
 * @file MDL (NVIDIA Material Definition Language) grammar for tree-sitter
 * @license BSD-3-Clause
 *
 * The conformance target is Appendix A and section 5 of the MDL 1.4
 * specification. Syntax that later versions add (up to 1.10) is accepted
 * where it costs 1.4 nothing; the analysis gates it by the module's version.
 *
 * The grammar is deliberately a little wider than the spec where that lets
 * the analysis give a precise message instead of a syntax error: imports
 * and the version line may appear anywhere at module level, variables may
 * be declared at module level, `export` may prefix any declaration,
 * `return;` may lack its value, and reserved words in declaration-name
 * positions become `reserved_identifier` nodes.
 */

/// <reference types="tree-sitter-cli/dsl" />
// @ts-check

// Section 5.4, from lowest to highest binding power.
const PREC = {
  COMMA: -1,
  LET: 0,
  // The conditional's alternative is an assignment expression (Appendix A),
  // so `a ? b : c = d` is `a ? b : (c = d)`: both share one right-assoc level.
  ASSIGN: 1,
  CONDITIONAL: 1,
  LOGICAL_OR: 3,
  LOGICAL_AND: 4,
  BIT_OR: 5,
  BIT_XOR: 6,
  BIT_AND: 7,
  EQUALITY: 8,
  RELATIONAL: 9,
  SHIFT: 10,
  ADDITIVE: 11,
  MULTIPLICATIVE: 12,
  UNARY: 13,
  POSTFIX: 14,
  CAST: 15,
};

const SCALAR_TYPES = ['bool', 'int', 'float', 'double'];

const VECTOR_TYPES = ['bool', 'int', 'float', 'double'].flatMap((base) =>
  ['2', '3', '4'].map((n) => base + n),
);

const MATRIX_TYPES = ['float', 'double'].flatMap((base) =>
  ['2', '3', '4'].flatMap((c) => ['2', '3', '4'].map((r) => `${base}${c}x${r}`)),
);

const OTHER_BUILTIN_TYPES = [
  'color',
  'string',
  'bsdf',
  'edf',
  'vdf',
  'light_profile',
  'bsdf_measurement',
  'material',
  'material_emission',
  'material_geometry',
  'material_surface',
  'material_volume',
  'intensity_mode',
  'texture_2d',
  'texture_3d',
  'texture_cube',
  'texture_ptex',
];

const BUILTIN_TYPES = [
  ...SCALAR_TYPES,
  ...VECTOR_TYPES,
  ...MATRIX_TYPES,
  ...OTHER_BUILTIN_TYPES,
];

// Section 5.6: the words that have a meaning in MDL 1.4.
const KEYWORDS_1_4 = [
  'annotation', 'break', 'case', 'const', 'continue', 'default', 'do', 'else',
  'enum', 'export', 'false', 'for', 'if', 'import', 'in', 'intensity_power',
  'intensity_radiant_exitance', 'let', 'mdl', 'module', 'package', 'return',
  'struct', 'switch', 'true', 'typedef', 'uniform', 'using', 'varying', 'while',
];

// Section 5.6: reserved for future use. `auto` and `operator` gained a
// meaning in later versions, which the grammar accepts.
const FUTURE_RESERVED = [
  'auto', 'catch', 'char', 'class', 'const_cast', 'delete', 'dynamic_cast',
  'explicit', 'extern', 'external', 'foreach', 'friend', 'goto', 'graph',
  'half', 'half2', 'half2x2', 'half2x3', 'half2x4', 'half3', 'half3x2',
  'half3x3', 'half3x4', 'half4', 'half4x2', 'half4x3', 'half4x4', 'inline',
  'inout', 'lambda', 'long', 'mutable', 'namespace', 'native', 'new',
  'operator', 'out', 'phenomenon', 'private', 'protected', 'public',
  'reinterpret_cast', 'sampler', 'shader', 'short', 'signed', 'sizeof',
  'static', 'static_cast', 'technique', 'template', 'this', 'throw', 'try',
  'typeid', 'typename', 'union', 'unsigned', 'virtual', 'void', 'volatile',
  'wchar_t',
];

// Reserved by NVIDIA's MDL compiler (its scanner's keyword table) though
// section 5.6 does not list them: matrices of bool and int, which MDL has
// no types for.
const SDK_RESERVED = ['bool', 'int'].flatMap((base) =>
  ['2', '3', '4'].flatMap((c) => ['2', '3', '4'].map((r) => `${base}${c}x${r}`)),
);

// Words that the grammar uses nowhere else. Where a name or an expression
// may stand they become `reserved_identifier`, never `identifier`, so the
// analysis can say "reserved word" at the token (the MDL SDK accepts some of
// them, `lambda` for one, in newer modules: the analysis decides by version).
const UNUSED_RESERVED = [
  ...FUTURE_RESERVED.filter((w) => w !== 'auto' && w !== 'operator'),
  ...SDK_RESERVED,
];

// Section 5.4 assignment operators.
const ASSIGNMENT_OPERATORS = ['=', '*=', '/=', '%=', '+=', '-=', '<<=', '>>=', '>>>=', '&=', '^=', '|='];

// MDL 1.10 `operator` function names (section 5.4 of 1.10).
const OPERATOR_FUNCTION_NAMES = [
  '[]', '!', '~', '+', '-', '*', '/', '%', '<<', '>>', '>>>', '<', '<=', '>', '>=',
  '==', '!=', '&', '^', '|', '&&', '||', '?',
];

export default grammar({
  name: 'mdl',

  word: ($) => $.identifier,

  extras: ($) => [/\s/, $.comment],

  // Scanned in `src/scanner.c`: comments, line and block alike (block
  // comments nest, as in NVIDIA's compiler, and an unterminated one runs
  // to the end), and the text and end of string literals, where `//` and
  // `/*` are no comments. The sentinel is valid only during error recovery.
  externals: ($) => [$.comment, $._string_content, $._string_end, $._error_sentinel],

  reserved: {
    global: (_) => [...BUILTIN_TYPES, ...KEYWORDS_1_4, ...FUTURE_RESERVED, ...SDK_RESERVED],
  },

  supertypes: ($) => [
    $._top_level_item,
    $._declaration,
    $._statement,
    $._expression,
    $._type,
  ],

  inline: ($) => [$._simple_type, $._declarator_name, $._type_specifier],

  conflicts: ($) => [
    // `T[n] x;` declares, `a[n] = v;` assigns: only the token after `]` tells.
    [$.qualified_type, $.qualified_name],
    [$.array_type, $._expression],
  ],

  rules: {
    source_file: ($) => repeat($._top_level_item),

    _top_level_item: ($) =>
      choice(
        $.version_declaration,
        $.import_declaration,
        $.using_declaration,
        $.module_annotation,
        $.package_annotation,
        $.constant_declaration,
        $.typedef_declaration,
        $.struct_declaration,
        $.enum_declaration,
        alias($._global_variable_declaration, $.variable_declaration),
        $.function_declaration,
        $.function_variant,
        $.annotation_declaration,
        $.struct_category_declaration,
      ),

    // Section 4.1.
    version_declaration: ($) => seq('mdl', field('version', $.float_literal), ';'),

    // Section 15.1.
    import_declaration: ($) =>
      seq(optional($.export_keyword), 'import', commaSep1($.qualified_import), ';'),

    qualified_import: ($) =>
      seq(optional($._path_prefix), $._path_component, optional($._qualified_import_tail)),

    _qualified_import_tail: ($) =>
      seq('::', choice($.wildcard, seq($._path_component, optional($._qualified_import_tail)))),

    using_declaration: ($) =>
      seq(
        optional($.export_keyword),
        'using',
        field('module', $.import_path),
        'import',
        choice($.wildcard, commaSep1(field('name', $._declarator_name))),
        ';',
      ),

    import_path: ($) =>
      seq(optional($._path_prefix), $._path_component, repeat(seq('::', $._path_component))),

    _path_prefix: ($) => field('prefix', choice('::', '.::', repeat1('..::'))),

    _path_component: ($) => choice($.identifier, $.unicode_identifier),

    wildcard: (_) => '*',

    // Sections 15.6 and 15.7.
    module_annotation: ($) => seq('module', field('annotations', $.annotation_block), ';'),

    package_annotation: ($) => seq('package', field('annotations', $.annotation_block), ';'),

    export_keyword: (_) => 'export',

    // Declarations that may also appear as statements (section 11).
    _declaration: ($) =>
      choice(
        $.constant_declaration,
        $.typedef_declaration,
        $.struct_declaration,
        $.enum_declaration,
        $.variable_declaration,
      ),

    // Section 14.
    annotation_declaration: ($) =>
      seq(
        optional($.export_keyword),
        'annotation',
        field('name', $._declarator_name),
        field('parameters', $.parameter_list),
        optional(field('annotations', $.annotation_block)),
        ';',
      ),

    // Section 6.6.
    constant_declaration: ($) =>
      seq(
        optional($.export_keyword),
        'const',
        field('type', $._type),
        commaSep1(field('declarator', $.constant_declarator)),
        ';',
      ),

    constant_declarator: ($) =>
      seq(
        field('name', $._declarator_name),
        choice(field('arguments', $.argument_list), seq('=', field('value', $._expression))),
        optional(field('annotations', $.annotation_block)),
      ),

    // Section 10.
    typedef_declaration: ($) =>
      seq(
        optional($.export_keyword),
        'typedef',
        field('type', $._type),
        field('name', $._declarator_name),
        ';',
      ),

    // Section 8 (and the struct categories of MDL 1.9).
    struct_declaration: ($) =>
      seq(
        optional($.export_keyword),
        optional($.declarative_keyword),
        'struct',
        field('name', $._declarator_name),
        optional(seq('in', field('category', $._name))),
        optional(field('annotations', $.annotation_block)),
        field('body', $.field_declaration_list),
        ';',
      ),

    declarative_keyword: (_) => 'declarative',

    field_declaration_list: ($) => seq('{', repeat($.field_declaration), '}'),

    field_declaration: ($) =>
      seq(
        field('type', $._type),
        field('name', $._declarator_name),
        optional(seq('=', field('value', $._full_expression))),
        optional(field('annotations', $.annotation_block)),
        ';',
      ),

    struct_category_declaration: ($) =>
      seq(
        optional($.export_keyword),
        'struct_category',
        field('name', $._declarator_name),
        optional(field('annotations', $.annotation_block)),
        ';',
      ),

    // Section 9.
    enum_declaration: ($) =>
      seq(
        optional($.export_keyword),
        'enum',
        field('name', $._declarator_name),
        optional(field('annotations', $.annotation_block)),
        field('body', $.enumerator_list),
        ';',
      ),

    enumerator_list: ($) => seq('{', commaSep($.enumerator), optional(','), '}'),

    enumerator: ($) =>
      seq(
        field('name', $._declarator_name),
        optional(seq('=', field('value', $._expression))),
        optional(field('annotations', $.annotation_block)),
      ),

    // Section 6.2.
    variable_declaration: ($) =>
      seq(
        optional($.export_keyword),
        field('type', $._type),
        commaSep1(field('declarator', $.variable_declarator)),
        ';',
      ),

    // Section 6.2 forbids variables at module level; they parse so that the
    // analysis can say so. Only the `= value` form is accepted there:
    // `float f();` must stay a function declaration.
    _global_variable_declaration: ($) =>
      seq(
        optional($.export_keyword),
        field('type', $._type),
        commaSep1(field('declarator', alias($._global_variable_declarator, $.variable_declarator))),
        ';',
      ),

    _global_variable_declarator: ($) =>
      seq(
        field('name', $._declarator_name),
        optional(seq('=', field('value', $._expression))),
        optional(field('annotations', $.annotation_block)),
      ),

    variable_declarator: ($) =>
      seq(
        field('name', $._declarator_name),
        optional(
          choice(field('arguments', $.argument_list), seq('=', field('value', $._expression))),
        ),
        optional(field('annotations', $.annotation_block)),
      ),

    // Sections 12 and 13.
    function_declaration: ($) =>
      seq(
        optional($.export_keyword),
        optional($.declarative_keyword),
        field('return_type', $._type),
        optional(field('return_annotations', $.annotation_block)),
        field('name', $._declarator_name),
        field('parameters', $.parameter_list),
        optional(field('frequency', $.frequency_qualifier)),
        optional(field('annotations', $.annotation_block)),
        choice(
          ';',
          field('body', $.compound_statement),
          seq('=', field('body', $._full_expression), ';'),
        ),
      ),

    // Sections 12.6 and 13.6.
    function_variant: ($) =>
      seq(
        optional($.export_keyword),
        optional($.declarative_keyword),
        field('return_type', $._type),
        optional(field('return_annotations', $.annotation_block)),
        field('name', $._declarator_name),
        '(',
        '*',
        ')',
        optional(field('annotations', $.annotation_block)),
        '=',
        field('body', $._full_expression),
        ';',
      ),

    parameter_list: ($) => seq('(', commaSep($.parameter), optional(','), ')'),

    // Section 14.1's example writes a parameter's default as `color p(0)`,
    // the constructor form of a variable declaration (6.2).
    parameter: ($) =>
      seq(
        field('type', $._type),
        field('name', $._declarator_name),
        optional(
          choice(seq('=', field('default', $._expression)), field('arguments', $.argument_list)),
        ),
        optional(field('annotations', $.annotation_block)),
      ),

    // Section 14.1.
    annotation_block: ($) => seq('[[', commaSep($.annotation), optional(','), ']]'),

    annotation: ($) => seq(field('name', $._name), field('arguments', $.argument_list)),

    // Types (sections 6 and 7).
    _type: ($) => choice($._type_specifier, $.frequency_qualified_type),

    frequency_qualified_type: ($) =>
      seq(field('qualifier', $.frequency_qualifier), field('type', $._type_specifier)),

    frequency_qualifier: (_) => choice('uniform', 'varying'),

    _type_specifier: ($) => choice($._simple_type, $.array_type),

    _simple_type: ($) => choice($.builtin_type, $.auto_type, alias($.identifier, $.type_identifier), $.qualified_type),

    builtin_type: (_) => choice(...BUILTIN_TYPES, 'hair_bsdf'),

    auto_type: (_) => 'auto',

    qualified_type: ($) => $._qualified,

    array_type: ($) =>
      seq(
        field('element', $._simple_type),
        '[',
        optional(field('size', choice($._expression, $.deferred_size))),
        ']',
      ),

    // `T[<n>]` (section 7): binds the size identifier `n`.
    deferred_size: ($) => seq('<', field('name', $.identifier), '>'),

    // Names.
    _name: ($) => choice($.identifier, $.qualified_name),

    qualified_name: ($) => $._qualified,

    _qualified: ($) =>
      choice(
        seq(field('absolute', '::'), field('name', $.identifier)),
        seq(
          optional(field('absolute', '::')),
          repeat1(seq(field('module', $._path_component), '::')),
          field('name', $.identifier),
        ),
      ),

    _declarator_name: ($) => choice($.identifier, $.reserved_identifier),

    reserved_identifier: (_) => choice(...UNUSED_RESERVED),

    // Statements (section 11).
    _statement: ($) =>
      choice(
        $.compound_statement,
        $._declaration,
        $.expression_statement,
        $.if_statement,
        $.switch_statement,
        $.while_statement,
        $.do_statement,
        $.for_statement,
        $.break_statement,
        $.continue_statement,
        $.return_statement,
      ),

    compound_statement: ($) => seq('{', repeat($._statement), '}'),

    expression_statement: ($) => seq(optional($._full_expression), ';'),

    if_statement: ($) =>
      prec.right(
        seq(
          'if',
          field('condition', $.parenthesized_expression),
          field('consequence', $._statement),
          optional(seq('else', field('alternative', $._statement))),
        ),
      ),

    switch_statement: ($) =>
      seq('switch', field('condition', $.parenthesized_expression), field('body', $.switch_body)),

    switch_body: ($) => seq('{', repeat(choice($.switch_case, $.default_case)), '}'),

    switch_case: ($) =>
      prec.right(seq('case', field('value', $._full_expression), ':', repeat($._statement))),

    default_case: ($) => prec.right(seq('default', ':', repeat($._statement))),

    while_statement: ($) =>
      seq('while', field('condition', $.parenthesized_expression), field('body', $._statement)),

    do_statement: ($) =>
      seq(
        'do',
        field('body', $._statement),
        'while',
        field('condition', $.parenthesized_expression),
        ';',
      ),

    for_statement: ($) =>
      seq(
        'for',
        '(',
        field('initializer', choice($.variable_declaration, $.expression_statement)),
        optional(field('condition', $._full_expression)),
        ';',
        optional(field('update', $._full_expression)),
        ')',
        field('body', $._statement),
      ),

    break_statement: (_) => seq('break', ';'),

    continue_statement: (_) => seq('continue', ';'),

    return_statement: ($) => seq('return', optional(field('value', $._full_expression)), ';'),

    // Expressions (section 5.4 and Appendix A).
    _full_expression: ($) => choice($._expression, $.comma_expression),

    comma_expression: ($) =>
      prec.left(
        PREC.COMMA,
        seq(field('left', $._full_expression), ',', field('right', $._expression)),
      ),

    _expression: ($) =>
      choice(
        $.identifier,
        $.reserved_identifier,
        $.qualified_name,
        $.builtin_type,
        $.boolean_literal,
        $.enum_literal,
        $.integer_literal,
        $.float_literal,
        $.string_literal,
        $.concatenated_string,
        $.parenthesized_expression,
        $.call_expression,
        $.member_expression,
        $.subscript_expression,
        $.update_expression,
        $.unary_expression,
        $.binary_expression,
        $.conditional_expression,
        $.assignment_expression,
        $.let_expression,
        $.cast_expression,
        $.operator_call,
      ),

    parenthesized_expression: ($) => seq('(', $._full_expression, ')'),

    // Function calls and value construction: the callee is a name, a
    // built-in type or an array type (`float[3](...)`, `T[](...)`).
    // `a[2](x)` can only be an array constructor: MDL has no function values.
    call_expression: ($) =>
      choice(
        prec(PREC.POSTFIX, seq(field('function', $._expression), field('arguments', $.argument_list))),
        prec.dynamic(
          1,
          prec(PREC.POSTFIX, seq(field('function', $.array_type), field('arguments', $.argument_list))),
        ),
      ),

    argument_list: ($) =>
      seq('(', commaSep(choice($.named_argument, $._expression)), optional(','), ')'),

    named_argument: ($) => seq(field('name', $.identifier), ':', field('value', $._expression)),

    member_expression: ($) =>
      prec(
        PREC.POSTFIX,
        seq(field('object', $._expression), '.', field('member', $.identifier)),
      ),

    subscript_expression: ($) =>
      prec(
        PREC.POSTFIX,
        seq(field('object', $._expression), '[', field('index', $._full_expression), ']'),
      ),

    update_expression: ($) =>
      choice(
        prec.right(
          PREC.UNARY,
          seq(field('operator', choice('++', '--')), field('argument', $._expression)),
        ),
        prec.left(
          PREC.POSTFIX,
          seq(field('argument', $._expression), field('operator', choice('++', '--'))),
        ),
      ),

    unary_expression: ($) =>
      prec.right(
        PREC.UNARY,
        seq(field('operator', choice('!', '~', '-', '+')), field('argument', $._expression)),
      ),

    binary_expression: ($) => {
      const table = [
        [PREC.LOGICAL_OR, '||'],
        [PREC.LOGICAL_AND, '&&'],
        [PREC.BIT_OR, '|'],
        [PREC.BIT_XOR, '^'],
        [PREC.BIT_AND, '&'],
        [PREC.EQUALITY, choice('==', '!=')],
        [PREC.RELATIONAL, choice('<', '<=', '>', '>=')],
        [PREC.SHIFT, choice('<<', '>>', '>>>')],
        [PREC.ADDITIVE, choice('+', '-')],
        [PREC.MULTIPLICATIVE, choice('*', '/', '%')],
      ];
      return choice(
        ...table.map(([precedence, operator]) =>
          prec.left(
            /** @type {number} */ (precedence),
            seq(
              field('left', $._expression),
              // @ts-ignore
              field('operator', operator),
              field('right', $._expression),
            ),
          ),
        ),
      );
    },

    conditional_expression: ($) =>
      prec.right(
        PREC.CONDITIONAL,
        seq(
          field('condition', $._expression),
          '?',
          field('consequence', $._full_expression),
          ':',
          field('alternative', $._expression),
        ),
      ),

    assignment_expression: ($) =>
      prec.right(
        PREC.ASSIGN,
        seq(
          field('left', $._expression),
          field('operator', choice(...ASSIGNMENT_OPERATORS)),
          field('right', $._expression),
        ),
      ),

    // Sections 12.7 and 13.8. MDL 1.4's grammar makes the body a unary
    // expression; 1.10 widened it to an assignment expression. The wider
    // form parses every 1.4 module that uses a let body as the spec means.
    let_expression: ($) =>
      prec.right(
        PREC.LET,
        seq(
          'let',
          choice(
            field('declaration', $.variable_declaration),
            seq('{', repeat(field('declaration', $.variable_declaration)), '}'),
          ),
          'in',
          field('body', $._expression),
        ),
      ),

    // MDL 1.6 and later: `cast<T>(e)`.
    cast_expression: ($) =>
      prec(
        PREC.CAST,
        seq(
          'cast',
          '<',
          field('type', $._type_specifier),
          '>',
          '(',
          field('value', $._expression),
          ')',
        ),
      ),

    // MDL 1.10: `operator+(a, b)` names an operator as a function.
    operator_call: ($) =>
      seq(
        'operator',
        field('operator', alias(choice(...OPERATOR_FUNCTION_NAMES), $.operator_name)),
        field('arguments', $.argument_list),
      ),

    // Literals (section 5.7).
    boolean_literal: (_) => choice('true', 'false'),

    enum_literal: (_) => choice('intensity_radiant_exitance', 'intensity_power'),

    integer_literal: (_) => token(choice(/0[xX][0-9a-fA-F]+/, /[0-9]+/)),

    float_literal: (_) => {
      const digits = /[0-9]+/;
      const exponent = seq(/[eE]/, optional(/[+-]/), digits);
      const suffix = /[fFdD]/;
      return token(
        seq(
          choice(
            seq(digits, '.', optional(digits), optional(exponent)),
            seq('.', digits, optional(exponent)),
            seq(digits, exponent),
          ),
          optional(suffix),
        ),
      );
    },

    string_literal: ($) =>
      seq(
        '"',
        repeat(choice(alias($._string_content, $.string_content), $.escape_sequence)),
        // The closing quote, or nothing at the end of the line: a string
        // never closed is one string to its line's end, which the
        // analysis reports at its opening quote.
        $._string_end,
      ),

    escape_sequence: (_) =>
      token.immediate(
        seq(
          '\\',
          choice(
            /[^xuU0-7\n]/,
            /[0-7]{1,3}/,
            /x[0-9a-fA-F]+/,
            /u[0-9a-fA-F]{4}/,
            /U[0-9a-fA-F]{8}/,
          ),
        ),
      ),

    concatenated_string: ($) => seq($.string_literal, repeat1($.string_literal)),

    identifier: (_) => /[a-zA-Z_][a-zA-Z0-9_]*/,

    // MDL 1.8 and later: quoted module and package names.
    unicode_identifier: (_) => token(seq("'", repeat1(choice(/[^'\\\n]/, /\\./)), "'")),

  },
});

/**
 * @param {RuleOrLiteral} rule
 * @returns {ChoiceRule}
 */
function commaSep(rule) {
  return optional(commaSep1(rule));
}

/**
 * @param {RuleOrLiteral} rule
 * @returns {SeqRule}
 */
function commaSep1(rule) {
  return seq(rule, repeat(seq(',', rule)));
}
