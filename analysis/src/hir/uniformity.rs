//! Uniform and varying values (sections 6.3, 8, 12.2, 13.9): which values
//! may differ across the shaded points, and the places that need uniform
//! ones. A value is uniform, varying, or not known here ("auto": an
//! auto-typed parameter takes the property of each call's argument, and a
//! forward-declared function's body is elsewhere); only a value that is
//! certainly varying where a uniform one is needed is reported, so valid
//! code never gets an error.
//!
//! Like names and types this is computed per unit, in the unit's offsets.

use crate::syntax::{NodeExt, field, kind};
use std::collections::HashMap;
use std::ops::Range;

use tree_sitter::Node;

use super::context::item_syntax;
use super::infer::unit_types;
use super::resolve::{Definition, LocalKind};
use super::signatures::describe_type;
use super::{ItemKind, SyntaxContext, module_items};
use crate::db::Db;
use crate::diagnostic::Diagnostic;
use crate::input::{SourceFile, Workspace};
use crate::syntax::units::{Unit, file_units, unit_tree};
use crate::types::{ItemRef, Type};

/// A `uniform` or `varying` modifier as written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Frequency {
    Uniform,
    Varying,
}

impl Frequency {
    fn of(qualifier: &str) -> Option<Frequency> {
        match qualifier {
            "uniform" => Some(Frequency::Uniform),
            "varying" => Some(Frequency::Varying),
            _ => None,
        }
    }

    pub fn keyword(self) -> &'static str {
        match self {
            Frequency::Uniform => "uniform",
            Frequency::Varying => "varying",
        }
    }
}

/// What is known of a value. The order is the join: a value computed from
/// others is as varying as the most varying of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
enum Variance {
    Uniform,
    /// Uniform or varying, depending on what is not known here.
    Auto,
    Varying,
}

/// The modifiers of a function declaration (section 12.2).
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct FunctionFrequencies {
    /// After the parameter list: the function itself.
    pub function: Option<Frequency>,
    /// On the return type.
    pub result: Option<Frequency>,
    /// Each parameter's name and modifier, in order.
    pub parameters: Vec<(String, Option<Frequency>)>,
}

/// The modifier of type syntax, if it has one.
fn type_frequency(ty: Node, text: &str) -> Option<Frequency> {
    (ty.node_kind() == kind::FREQUENCY_QUALIFIED_TYPE)
        .then(|| ty.field(field::QUALIFIER))
        .flatten()
        .and_then(|qualifier| Frequency::of(&text[qualifier.byte_range()]))
}

#[salsa::tracked(returns(ref))]
pub fn function_frequencies(
    db: &dyn Db,
    workspace: Workspace,
    item: ItemRef,
) -> FunctionFrequencies {
    let Some((context, node)) = item_syntax(db, workspace, item, kind::FUNCTION_DECLARATION) else {
        return FunctionFrequencies::default();
    };
    function_node_frequencies(node, context.text)
}

fn function_node_frequencies(node: Node, text: &str) -> FunctionFrequencies {
    let mut parameters = Vec::new();
    if let Some(list) = node.field(field::PARAMETERS) {
        let mut cursor = list.walk();
        for parameter in list
            .named_children(&mut cursor)
            .filter(|n| n.node_kind() == kind::PARAMETER)
        {
            let name = parameter
                .field(field::NAME)
                .map_or(String::new(), |n| text[n.byte_range()].to_string());
            let frequency = parameter
                .field(field::TYPE)
                .and_then(|ty| type_frequency(ty, text));
            parameters.push((name, frequency));
        }
    }
    FunctionFrequencies {
        function: node
            .field(field::FREQUENCY)
            .and_then(|f| Frequency::of(&text[f.byte_range()])),
        result: node
            .field(field::RETURN_TYPE)
            .and_then(|ty| type_frequency(ty, text)),
        parameters,
    }
}

/// Whether a function is varying (section 12.2): declared so, or, with
/// neither modifier, calling something varying or something with a varying
/// return type in its body. `None` for a declaration whose body is not
/// seen here. Recursion is an error of its own; a cycle counts as uniform.
#[salsa::tracked(returns(copy), cycle_initial = |_, _, _, _, _| Some(false))]
pub fn function_is_varying(db: &dyn Db, workspace: Workspace, item: ItemRef) -> Option<bool> {
    let frequencies = function_frequencies(db, workspace, item);
    match frequencies.function {
        Some(frequency) => return Some(frequency == Frequency::Varying),
        None if crate::modules::standard_module(db, workspace, item.file).is_some() => {
            return Some(false);
        }
        None => {}
    }
    let (_, node) = item_syntax(db, workspace, item, kind::FUNCTION_DECLARATION)?;
    node.field(field::BODY)?;
    let declaration = module_items(db, item.file).items.get(item.index)?;
    let unit = *file_units(db, item.file).get(declaration.unit)?;
    let calls = &unit_types(db, workspace, unit).calls;
    Some(
        calls
            .iter()
            .filter(|call| call.caller == Some(item))
            .any(|call| calls_something_varying(db, workspace, call.callee)),
    )
}

fn calls_something_varying(db: &dyn Db, workspace: Workspace, callee: ItemRef) -> bool {
    function_is_varying(db, workspace, callee) == Some(true)
        || function_frequencies(db, workspace, callee).result == Some(Frequency::Varying)
}

/// The uniform/varying diagnostics of a whole file, in file offsets.
pub fn file_uniformity_diagnostics(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
) -> Vec<Diagnostic> {
    super::located_unit_diagnostics(db, file, |unit| {
        &unit_uniformity(db, workspace, unit).diagnostics
    })
}

/// What one unit's analysis finds, in the unit's offsets.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct UnitUniformity {
    pub diagnostics: Vec<Diagnostic>,
    /// The property of each parameter and local of the unit's functions
    /// whose property is known, by the range of its name: the declared
    /// modifier, else what section 6.3 infers from its values (uniform
    /// unless a varying value is assigned); not listed when it depends on
    /// what is not known here (an unmodified parameter takes the call's
    /// argument's property, 12.2).
    pub locals: Vec<(Range<usize>, Frequency)>,
}

/// The known uniform or varying property of the parameters and locals of
/// a file (see [`UnitUniformity::locals`]), in file offsets, sorted.
pub fn file_local_frequencies(
    db: &dyn Db,
    workspace: Workspace,
    file: SourceFile,
) -> Vec<(Range<usize>, Frequency)> {
    let mut locals: Vec<(Range<usize>, Frequency)> =
        crate::syntax::units::units_with_starts(db, file)
            .flat_map(|(unit, start)| {
                unit_uniformity(db, workspace, unit)
                    .locals
                    .iter()
                    .map(move |(range, frequency)| {
                        (range.start + start..range.end + start, *frequency)
                    })
            })
            .collect();
    locals.sort_by_key(|(range, _)| (range.start, range.end));
    locals
}

/// The uniform/varying diagnostics of one unit, in its own offsets, and
/// the properties of its locals.
#[salsa::tracked(returns(ref))]
pub fn unit_uniformity<'db>(
    db: &'db dyn Db,
    workspace: Workspace,
    unit: Unit<'db>,
) -> UnitUniformity {
    let context = SyntaxContext::of_unit(db, workspace, unit);
    let types = unit_types(db, workspace, unit);
    let mut checker = Checker {
        db,
        workspace,
        context,
        calls: types
            .calls
            .iter()
            .map(|call| ((call.range.start, call.range.end), call.callee))
            .collect(),
        expression_types: types
            .expression_types
            .iter()
            .map(|(range, ty)| ((range.start, range.end), ty))
            .collect(),
        locals: HashMap::new(),
        function: None,
        report: false,
        diagnostics: Vec::new(),
        known: Vec::new(),
    };
    let root = unit_tree(db, unit).tree.root_node();
    let mut cursor = root.walk();
    for node in root.named_children(&mut cursor) {
        checker.declaration(node);
    }
    checker
        .known
        .sort_by_key(|(range, _)| (range.start, range.end));
    UnitUniformity {
        diagnostics: checker.diagnostics,
        locals: checker.known,
    }
}

/// What is known of a local: its modifier, and for an auto-typed one
/// whether (and first where) it is set to a varying value.
struct Local {
    declared: Option<Frequency>,
    variance: Variance,
    became_varying: Option<Range<usize>>,
}

/// The function whose declaration is checked.
struct Function {
    frequencies: FunctionFrequencies,
    name: String,
}

struct Checker<'db> {
    db: &'db dyn Db,
    workspace: Workspace,
    context: SyntaxContext<'db>,
    /// The resolved callee of every call, by the range of its name.
    calls: HashMap<(usize, usize), ItemRef>,
    expression_types: HashMap<(usize, usize), &'db Type>,
    /// Parameters and locals by the range of their names.
    locals: HashMap<(usize, usize), Local>,
    function: Option<Function>,
    /// Off while the auto-typed locals' properties are being found, on for
    /// the pass that reports.
    report: bool,
    diagnostics: Vec<Diagnostic>,
    /// The known properties of the locals of the functions checked so far.
    known: Vec<(Range<usize>, Frequency)>,
}

const MAX_DEPTH: usize = 500;

impl Checker<'_> {
    fn text(&self, node: Node) -> &str {
        &self.context.text[node.byte_range()]
    }

    fn declaration(&mut self, node: Node) {
        match node.node_kind() {
            kind::FUNCTION_DECLARATION => self.function(node),
            kind::FUNCTION_VARIANT => {
                if let Some(body) = node.field(field::BODY) {
                    self.until_stable(|this| {
                        this.expression(body, 0);
                    });
                }
            }
            _ => {}
        }
        self.struct_modifiers_within(node);
    }

    fn function(&mut self, node: Node) {
        let frequencies = function_node_frequencies(node, self.context.text);
        self.locals.clear();
        if let Some(list) = node.field(field::PARAMETERS) {
            let mut cursor = list.walk();
            for (parameter, (_, frequency)) in list
                .named_children(&mut cursor)
                .filter(|n| n.node_kind() == kind::PARAMETER)
                .zip(&frequencies.parameters)
            {
                if let Some(name) = parameter.field(field::NAME) {
                    let variance = match frequency {
                        Some(Frequency::Uniform) => Variance::Uniform,
                        Some(Frequency::Varying) => Variance::Varying,
                        None => Variance::Auto,
                    };
                    self.locals.insert(
                        (name.start_byte(), name.end_byte()),
                        Local {
                            declared: *frequency,
                            variance,
                            became_varying: None,
                        },
                    );
                }
            }
        }
        self.function = Some(Function {
            frequencies,
            name: node
                .field(field::NAME)
                .map_or(String::new(), |name| self.text(name).to_string()),
        });
        let parameters = node.field(field::PARAMETERS);
        let body = node.field(field::BODY);
        self.until_stable(|this| {
            if let Some(parameters) = parameters {
                this.parameter_defaults(parameters);
            }
            match body {
                Some(body) if body.node_kind() == kind::COMPOUND_STATEMENT => {
                    this.statement(body, 0)
                }
                Some(body) => {
                    let variance = this.expression(body, 0);
                    this.returned(body, variance);
                }
                None => {}
            }
        });
        self.function = None;
        for ((start, end), local) in &self.locals {
            let known = local.declared.or(match local.variance {
                Variance::Uniform => Some(Frequency::Uniform),
                Variance::Varying => Some(Frequency::Varying),
                Variance::Auto => None,
            });
            if let Some(frequency) = known {
                self.known.push((*start..*end, frequency));
            }
        }
    }

    /// Runs `walk` until the auto-typed locals' properties stop changing
    /// (an assignment further down can make a local varying for its uses
    /// further up, section 6.3), then once more to report.
    fn until_stable(&mut self, mut walk: impl FnMut(&mut Self)) {
        self.report = false;
        for _ in 0..=self.locals.len().min(64) {
            let before: Vec<Variance> = self.locals.values().map(|l| l.variance).collect();
            walk(self);
            let after: Vec<Variance> = self.locals.values().map(|l| l.variance).collect();
            if before == after {
                break;
            }
        }
        self.report = true;
        walk(self);
        self.report = false;
    }

    /// A parameter's default is an argument like any other (12.2).
    fn parameter_defaults(&mut self, parameters: Node) {
        let mut cursor = parameters.walk();
        let list: Vec<Node> = parameters
            .named_children(&mut cursor)
            .filter(|n| n.node_kind() == kind::PARAMETER)
            .collect();
        for parameter in list {
            let declared = parameter
                .field(field::TYPE)
                .and_then(|ty| type_frequency(ty, self.context.text));
            if let Some(default) = parameter.field(field::DEFAULT) {
                let variance = self.expression(default, 0);
                if declared == Some(Frequency::Uniform) && variance == Variance::Varying {
                    let name = parameter
                        .field(field::NAME)
                        .map_or("", |name| self.text(name));
                    let message = format!(
                        "the default of uniform parameter `{name}` is varying (MDL 1.4 section 12.2)"
                    );
                    self.report_at(Diagnostic::error(
                        "varying-to-uniform",
                        default.byte_range(),
                        message,
                    ));
                }
            }
        }
    }

    fn report_at(&mut self, diagnostic: Diagnostic) {
        if self.report {
            self.diagnostics.push(diagnostic);
        }
    }

    fn statement(&mut self, node: Node, depth: usize) {
        if depth > MAX_DEPTH || node.is_error() {
            return;
        }
        match node.node_kind() {
            kind::VARIABLE_DECLARATION | kind::CONSTANT_DECLARATION => {
                self.variable_declaration(node)
            }
            kind::RETURN_STATEMENT => {
                if let Some(value) = node.named_child(0) {
                    let variance = self.expression(value, depth + 1);
                    self.returned(value, variance);
                }
            }
            kind::STRUCT_DECLARATION | kind::ENUM_DECLARATION | kind::TYPEDEF_DECLARATION => {}
            kind if is_expression(kind) => {
                self.expression(node, depth + 1);
            }
            _ => {
                let mut cursor = node.walk();
                let children: Vec<Node> = node.named_children(&mut cursor).collect();
                for child in children {
                    self.statement(child, depth + 1);
                }
            }
        }
    }

    fn variable_declaration(&mut self, node: Node) {
        let declared = node
            .field(field::TYPE)
            .and_then(|ty| type_frequency(ty, self.context.text));
        let mut cursor = node.walk();
        let declarators: Vec<Node> = node.fields(field::DECLARATOR, &mut cursor).collect();
        for declarator in declarators {
            let Some(name) = declarator.field(field::NAME) else {
                continue;
            };
            let key = (name.start_byte(), name.end_byte());
            self.locals.entry(key).or_insert(Local {
                declared,
                variance: match declared {
                    Some(Frequency::Varying) => Variance::Varying,
                    _ => Variance::Uniform,
                },
                became_varying: None,
            });
            let mut values = Vec::new();
            if let Some(value) = declarator.field(field::VALUE) {
                values.push(value);
            }
            if let Some(arguments) = declarator.field(field::ARGUMENTS) {
                let mut cursor = arguments.walk();
                values.extend(arguments.named_children(&mut cursor));
            }
            for value in values {
                let variance = self.expression(value, 0);
                self.set_local(key, self.text(name).to_string(), value, variance);
            }
        }
    }

    /// A local set to a value: a uniform one cannot take a varying value;
    /// an auto-typed one becomes varying (section 6.3).
    fn set_local(&mut self, key: (usize, usize), name: String, value: Node, variance: Variance) {
        let Some(local) = self.locals.get_mut(&key) else {
            return;
        };
        match local.declared {
            Some(Frequency::Uniform) if variance == Variance::Varying => {
                let diagnostic = Diagnostic::error(
                    "varying-to-uniform",
                    value.byte_range(),
                    format!("`{name}` is uniform, but this value is varying (MDL 1.4 section 6.3)"),
                );
                let diagnostic = self.explain_varying(diagnostic, value);
                self.report_at(diagnostic);
            }
            Some(_) => {}
            None => {
                if variance > local.variance {
                    local.variance = variance;
                }
                if variance == Variance::Varying && local.became_varying.is_none() {
                    local.became_varying = Some(value.byte_range());
                }
            }
        }
    }

    /// Where the varying value comes from, when it is a local that became
    /// varying elsewhere.
    fn explain_varying(&self, diagnostic: Diagnostic, value: Node) -> Diagnostic {
        if let Some(Ok(Definition::Local { name_range, .. })) = self
            .context
            .names
            .reference_at(&value.byte_range())
            .map(|reference| &reference.resolution)
            && let Some(local) = self.locals.get(&(name_range.start, name_range.end))
            && let Some(place) = &local.became_varying
        {
            let name = &self.context.text[value.byte_range()];
            return diagnostic.with_related(
                self.context.file,
                place.clone(),
                format!("`{name}` becomes varying here"),
            );
        }
        diagnostic
    }

    fn returned(&mut self, value: Node, variance: Variance) {
        let Some(function) = &self.function else {
            return;
        };
        // The value of a let-expression is its body's.
        let mut value = value;
        while value.node_kind() == kind::LET_EXPRESSION
            && let Some(body) = value.field(field::BODY)
        {
            value = body;
        }
        if function.frequencies.result == Some(Frequency::Uniform) && variance == Variance::Varying
        {
            let message = format!(
                "`{}` returns a uniform value, but this value is varying (MDL 1.4 section 12.2)",
                function.name
            );
            let diagnostic = Diagnostic::error("varying-return", value.byte_range(), message);
            let diagnostic = self.explain_varying(diagnostic, value);
            self.report_at(diagnostic);
        }
    }

    fn expression(&mut self, node: Node, depth: usize) -> Variance {
        if depth > MAX_DEPTH || node.is_error() {
            return Variance::Auto;
        }
        match node.node_kind() {
            kind::BOOLEAN_LITERAL
            | kind::INTEGER_LITERAL
            | kind::FLOAT_LITERAL
            | kind::STRING_LITERAL
            | kind::CONCATENATED_STRING
            | kind::ENUM_LITERAL => Variance::Uniform,
            kind::IDENTIFIER | kind::QUALIFIED_NAME => self.name(node),
            kind::CALL_EXPRESSION => self.call(node, depth),
            kind::ASSIGNMENT_EXPRESSION => {
                let (Some(left), Some(right)) = (node.field(field::LEFT), node.field(field::RIGHT))
                else {
                    return Variance::Auto;
                };
                let value = self.expression(right, depth + 1);
                let target = self.expression(left, depth + 1);
                let variance = value.max(target);
                if let Some(Ok(Definition::Local { name_range, .. })) = self
                    .context
                    .names
                    .reference_at(&left.byte_range())
                    .map(|reference| reference.resolution.clone())
                {
                    let name = self.text(left).to_string();
                    self.set_local((name_range.start, name_range.end), name, right, value);
                }
                variance
            }
            kind::CONDITIONAL_EXPRESSION => self.conditional(node, depth),
            kind::LET_EXPRESSION => {
                let mut cursor = node.walk();
                let children: Vec<Node> = node.named_children(&mut cursor).collect();
                let body = node.field(field::BODY);
                for child in children.iter().filter(|c| Some(**c) != body) {
                    self.statement(*child, depth + 1);
                }
                body.map_or(Variance::Auto, |body| self.expression(body, depth + 1))
            }
            kind::MEMBER_EXPRESSION => node
                .field(field::OBJECT)
                .map_or(Variance::Auto, |object| self.expression(object, depth + 1)),
            kind::NAMED_ARGUMENT => node
                .field(field::VALUE)
                .map_or(Variance::Auto, |value| self.expression(value, depth + 1)),
            _ => {
                let mut cursor = node.walk();
                let children: Vec<Node> = node.named_children(&mut cursor).collect();
                children
                    .into_iter()
                    .filter(|child| is_expression(child.node_kind()))
                    .map(|child| self.expression(child, depth + 1))
                    .max()
                    .unwrap_or(Variance::Uniform)
            }
        }
    }

    fn name(&mut self, node: Node) -> Variance {
        match self
            .context
            .names
            .reference_at(&node.byte_range())
            .map(|reference| &reference.resolution)
        {
            Some(Ok(Definition::Local { name_range, kind })) => match kind {
                LocalKind::Constant | LocalKind::SizeIdentifier | LocalKind::EnumValue => {
                    Variance::Uniform
                }
                _ => self
                    .locals
                    .get(&(name_range.start, name_range.end))
                    .map_or(Variance::Auto, |local| local.variance),
            },
            Some(Ok(Definition::Item { file, index })) => {
                match module_items(self.db, *file)
                    .items
                    .get(*index)
                    .map(|i| i.kind)
                {
                    Some(ItemKind::Constant | ItemKind::EnumValue) => Variance::Uniform,
                    _ => Variance::Auto,
                }
            }
            _ => Variance::Auto,
        }
    }

    /// Section 13.9: a conditional of materials or distribution functions
    /// needs a uniform condition.
    fn conditional(&mut self, node: Node, depth: usize) -> Variance {
        let (Some(condition), Some(consequence), Some(alternative)) = (
            node.field(field::CONDITION),
            node.field(field::CONSEQUENCE),
            node.field(field::ALTERNATIVE),
        ) else {
            return Variance::Auto;
        };
        let condition_variance = self.expression(condition, depth + 1);
        let variance = self
            .expression(consequence, depth + 1)
            .max(self.expression(alternative, depth + 1));
        let ty = self
            .expression_types
            .get(&(node.start_byte(), node.end_byte()))
            .copied();
        let material_like = matches!(
            ty,
            Some(Type::Material | Type::Bsdf | Type::Edf | Type::Vdf | Type::HairBsdf)
        );
        if material_like && condition_variance == Variance::Varying {
            let what = ty.map_or(String::new(), |ty| describe_type(self.db, ty));
            let diagnostic = Diagnostic::error(
                "varying-material-condition",
                condition.byte_range(),
                format!(
                    "the condition of a `{what}` conditional must be uniform, but this one is varying (MDL 1.4 section 13.9)"
                ),
            );
            let diagnostic = self.explain_varying(diagnostic, condition);
            self.report_at(diagnostic);
        }
        variance.max(condition_variance)
    }

    fn call(&mut self, node: Node, depth: usize) -> Variance {
        let function = node.field(field::FUNCTION);
        let arguments: Vec<Node> = node
            .field(field::ARGUMENTS)
            .map(|list| {
                let mut cursor = list.walk();
                list.named_children(&mut cursor).collect()
            })
            .unwrap_or_default();
        let variances: Vec<Variance> = arguments
            .iter()
            .map(|argument| self.expression(*argument, depth + 1))
            .collect();
        let callee =
            function.and_then(|f| self.calls.get(&(f.start_byte(), f.end_byte())).copied());
        let Some(callee) = callee else {
            // A constructor, or a call not resolved: as varying as its
            // arguments.
            return variances.into_iter().max().unwrap_or(Variance::Uniform);
        };
        let frequencies = function_frequencies(self.db, self.workspace, callee).clone();
        let callee_name = function.map_or(String::new(), |f| self.text(f).to_string());
        let mut from_arguments = Variance::Uniform;
        let mut positional = 0;
        for (argument, variance) in arguments.iter().zip(&variances) {
            let parameter = if argument.node_kind() == kind::NAMED_ARGUMENT {
                let name = argument
                    .field(field::NAME)
                    .map_or("", |name| &self.context.text[name.byte_range()]);
                frequencies.parameters.iter().position(|(p, _)| p == name)
            } else {
                positional += 1;
                Some(positional - 1).filter(|i| *i < frequencies.parameters.len())
            };
            let Some(parameter) = parameter else {
                from_arguments = from_arguments.max(*variance);
                continue;
            };
            let (parameter_name, frequency) = &frequencies.parameters[parameter];
            match frequency {
                Some(Frequency::Uniform) => {
                    if *variance == Variance::Varying {
                        let value = if argument.node_kind() == kind::NAMED_ARGUMENT {
                            argument.field(field::VALUE).unwrap_or(*argument)
                        } else {
                            *argument
                        };
                        let diagnostic = Diagnostic::error(
                            "varying-argument",
                            value.byte_range(),
                            format!(
                                "parameter `{parameter_name}` of `{callee_name}` is uniform, but this argument is varying (MDL 1.4 section 12.2)"
                            ),
                        )
                        .with_related_item(callee.file, callee.index, "declared here");
                        let diagnostic = self.explain_varying(diagnostic, value);
                        self.report_at(diagnostic);
                    }
                }
                Some(Frequency::Varying) => from_arguments = Variance::Varying,
                None => from_arguments = from_arguments.max(*variance),
            }
        }
        // A declared-varying parameter left to its default still makes
        // the result varying (12.2, condition 1).
        if frequencies
            .parameters
            .iter()
            .any(|(_, frequency)| *frequency == Some(Frequency::Varying))
        {
            from_arguments = Variance::Varying;
        }
        let callee_varying = function_is_varying(self.db, self.workspace, callee);
        self.check_call_in_uniform_function(
            node,
            &callee_name,
            callee,
            &frequencies,
            callee_varying,
        );
        match frequencies.result {
            Some(Frequency::Uniform) => Variance::Uniform,
            Some(Frequency::Varying) => Variance::Varying,
            None => match callee_varying {
                Some(true) => Variance::Varying,
                Some(false) => from_arguments,
                None => from_arguments.max(Variance::Auto),
            },
        }
    }

    /// Section 12.2: a function declared `uniform` calls nothing varying.
    fn check_call_in_uniform_function(
        &mut self,
        call: Node,
        callee_name: &str,
        callee: ItemRef,
        frequencies: &FunctionFrequencies,
        callee_varying: Option<bool>,
    ) {
        let Some(function) = &self.function else {
            return;
        };
        if function.frequencies.function != Some(Frequency::Uniform) {
            return;
        }
        let why = if callee_varying == Some(true) {
            "is varying"
        } else if frequencies.result == Some(Frequency::Varying) {
            "returns a varying value"
        } else {
            return;
        };
        let message = format!(
            "`{}` is declared uniform, but it calls `{callee_name}`, which {why} (MDL 1.4 section 12.2)",
            function.name
        );
        let diagnostic = Diagnostic::error(
            "varying-call-in-uniform-function",
            call.byte_range(),
            message,
        )
        .with_related_item(callee.file, callee.index, "declared here");
        self.report_at(diagnostic);
    }

    /// Section 8: `uniform S` where a field of `S` is declared `varying`, or
    /// the other way round.
    fn struct_modifiers_within(&mut self, node: Node) {
        let mut qualified = Vec::new();
        crate::syntax::preorder_from(node, |node| {
            if node.node_kind() == kind::FREQUENCY_QUALIFIED_TYPE {
                qualified.push(node);
            }
            !node.is_error()
        });
        for node in qualified {
            self.struct_modifier(node);
        }
    }

    fn struct_modifier(&mut self, node: Node) {
        let (Some(qualifier), Some(inner)) =
            (node.field(field::QUALIFIER), node.field(field::TYPE))
        else {
            return;
        };
        let Some(whole) = Frequency::of(self.text(qualifier)) else {
            return;
        };
        if !matches!(
            inner.node_kind(),
            kind::TYPE_IDENTIFIER | kind::QUALIFIED_TYPE
        ) {
            return;
        }
        let Some(Ok(Definition::Item { file, index })) = self
            .context
            .names
            .reference_at(&inner.byte_range())
            .map(|reference| reference.resolution.clone())
        else {
            return;
        };
        let item = ItemRef { file, index };
        if module_items(self.db, file).items.get(index).map(|i| i.kind) != Some(ItemKind::Struct) {
            return;
        }
        let Some((context, declaration)) =
            item_syntax(self.db, self.workspace, item, kind::STRUCT_DECLARATION)
        else {
            return;
        };
        let Some(body) = declaration.field(field::BODY) else {
            return;
        };
        let mut cursor = body.walk();
        let conflicting = body
            .named_children(&mut cursor)
            .filter(|field| field.node_kind() == kind::FIELD_DECLARATION)
            .find_map(|field| {
                let frequency = field
                    .field(field::TYPE)
                    .and_then(|ty| type_frequency(ty, context.text))?;
                (frequency != whole).then(|| {
                    let name = field
                        .field(field::NAME)
                        .map_or("", |name| &context.text[name.byte_range()]);
                    (name.to_string(), frequency)
                })
            });
        if let Some((field, frequency)) = conflicting {
            let message = format!(
                "`{}` applies to every field of `{}`, but its field `{field}` is declared {} (MDL 1.4 section 8)",
                whole.keyword(),
                self.text(inner),
                frequency.keyword()
            );
            self.diagnostics.push(
                Diagnostic::error("struct-frequency-conflict", qualifier.byte_range(), message)
                    .with_related_item(file, index, "declared here"),
            );
        }
    }
}

fn is_expression(kind: &str) -> bool {
    kind.ends_with("_expression")
        || matches!(
            kind,
            "identifier"
                | "qualified_name"
                | "boolean_literal"
                | "integer_literal"
                | "float_literal"
                | "string_literal"
                | "concatenated_string"
                | "enum_literal"
        )
}
