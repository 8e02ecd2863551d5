//! The integrator's WGSL for a material: the distribution functions, the
//! material's generated code and the path tracer, validated with naga (the
//! validator wgpu itself uses) before any pipeline is made from it.

use wgpu::naga;

use std::ops::Range;

use crate::codegen::{function_header, material_wgsl, return_type};
use crate::material::{Function, Material};

const DISTRIBUTION_FUNCTIONS: &str = include_str!("shaders/df.wgsl");
const MEASURED: &str = include_str!("shaders/measured.wgsl");
const INTEGRATOR: &str = include_str!("shaders/integrator.wgsl");

/// The whole compute shader for `material`.
pub fn integrator_source(material: &Material) -> Result<String, String> {
    Ok(format!(
        "{}\n{DISTRIBUTION_FUNCTIONS}\n{MEASURED}\n{}\n{INTEGRATOR}",
        crate::wgsl_constants::prelude(),
        material_wgsl(material)?
    ))
}

/// Parses and validates WGSL; an error names the line and column and
/// quotes the source, as naga reports it.
pub fn validate(source: &str) -> Result<naga::Module, String> {
    validate_for(source, &[])
}

/// As `validate`, for a source that holds the bodies of `functions` as
/// `codegen` writes them: an error inside one of them is reported in that
/// body's own lines, under the function's name, since the author of the
/// material wrote the body and not the module around it.
fn validate_for(source: &str, functions: &[Function]) -> Result<naga::Module, String> {
    let report = |kind: &str, error: Error, naga_text: String| match function_at(
        source,
        functions,
        &error.labels,
    ) {
        Some((function, body)) => error.in_body(kind, function, body, source),
        None => format!("WGSL {kind}: {naga_text}"),
    };
    let module = naga::front::wgsl::parse_str(source).map_err(|error| {
        let text = error.emit_to_string(source);
        report("does not parse", Error::parse(&error), text)
    })?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .map_err(|error| {
        let text = error.emit_to_string(source);
        report("does not validate", Error::validation(&error), text)
    })?;
    Ok(module)
}

/// A naga error as a message, its labelled byte ranges and its notes.
struct Error {
    message: String,
    labels: Vec<(Range<usize>, String)>,
    notes: Vec<String>,
}

impl Error {
    fn parse(error: &naga::front::wgsl::ParseError) -> Error {
        Error {
            message: error.message().to_string(),
            labels: error
                .labels()
                .filter_map(|(span, label)| Some((span.to_range()?, label.to_string())))
                .collect(),
            notes: error.notes().map(str::to_string).collect(),
        }
    }

    fn validation(error: &naga::WithSpan<naga::valid::ValidationError>) -> Error {
        let mut notes = Vec::new();
        let mut cause: &dyn std::error::Error = error.as_inner();
        while let Some(next) = cause.source() {
            notes.push(next.to_string());
            cause = next;
        }
        let labels = error
            .spans()
            .filter_map(|(span, label)| Some((span.to_range()?, label.clone())));
        // The commonest mistake in a material function, said in its terms
        // rather than in naga's handles.
        if let naga::valid::ValidationError::Function {
            source: naga::valid::FunctionError::InvalidReturnType { .. },
            ..
        } = error.as_inner()
        {
            return Error {
                message: "the value returned is not of the type the function returns".to_string(),
                labels: labels
                    .map(|(range, _)| (range, "this value".to_string()))
                    .collect(),
                notes: Vec::new(),
            };
        }
        Error {
            message: error.as_inner().to_string(),
            labels: labels.collect(),
            notes,
        }
    }

    /// The error quoted in `body` (the range of `function`'s body in
    /// `source`), its labels moved into the body; labels elsewhere (the
    /// function's header, say) are left out.
    fn in_body(&self, kind: &str, function: &Function, body: Range<usize>, source: &str) -> String {
        use codespan_reporting::diagnostic::{Diagnostic, Label};
        use codespan_reporting::files::SimpleFile;
        use codespan_reporting::term;

        let text = &source[body.clone()];
        // A parse error at the closing brace (a missing `;`) belongs to the
        // body's end.
        let reach = body.start..body.end + 2;
        let mut labels: Vec<Label<()>> = self
            .labels
            .iter()
            .filter(|(range, _)| reach.contains(&range.start))
            .map(|(range, label)| {
                let start = range.start.min(body.end);
                let end = range.end.min(body.end).max(start);
                Label::primary((), start - body.start..end - body.start).with_message(label)
            })
            .collect();
        if labels.is_empty() {
            labels.push(Label::primary((), 0..text.len()));
        }
        let message = self
            .message
            .replace(&format!("material_fn_{}", function.name), &function.name);
        let diagnostic = Diagnostic::error()
            .with_message(format!("function `{}` {kind}: {message}", function.name))
            .with_labels(labels)
            .with_notes(
                self.notes
                    .iter()
                    .cloned()
                    .chain([format!(
                        "the body is that of `fn {}(state: ShadingState) -> {}`",
                        function.name,
                        return_type(function)
                    )])
                    .collect(),
            );
        let file = SimpleFile::new(format!("function `{}`", function.name), text);
        let mut out = term::termcolor::NoColor::new(Vec::new());
        match term::emit_to_write_style(&mut out, &term::Config::default(), &file, &diagnostic) {
            // Whoever shows the error says that it is one.
            Ok(()) => String::from_utf8_lossy(&out.into_inner())
                .trim_start_matches("error: ")
                .trim_end()
                .to_string(),
            Err(_) => format!("function `{}` {kind}: {message}", function.name),
        }
    }
}

/// The function of `functions` that the error's primary label (naga's
/// first) points into, from its header to its closing brace, and one of
/// its labels into its body (or at the closing brace); with that body's
/// byte range. An error of the module around the functions is not theirs.
fn function_at<'f>(
    source: &str,
    functions: &'f [Function],
    labels: &[(Range<usize>, String)],
) -> Option<(&'f Function, Range<usize>)> {
    let (primary, _) = labels.first()?;
    functions.iter().find_map(|function| {
        let header = function_header(function);
        let header_start = source.find(&header)?;
        let start = header_start + header.len();
        let body = start..start + function.body.len();
        let reach = body.start..body.end + 2;
        let whole = header_start..body.end + 2;
        (whole.contains(&primary.start)
            && labels.iter().any(|(range, _)| reach.contains(&range.start)))
        .then_some((function, body))
    })
}

/// The validated integrator for `material`.
pub fn integrator(material: &Material) -> Result<String, String> {
    let source = integrator_source(material)?;
    validate_for(&source, &material.functions)?;
    Ok(source)
}

/// The validated integrator for `material` as naga IR, without the
/// distribution functions the material does not use: the driver compiles
/// only what the entry point reaches (on lavapipe most of a structural
/// change's time is that compile).
pub fn integrator_module(material: &Material) -> Result<naga::Module, String> {
    let source = integrator_source(material)?;
    let mut module = validate_for(&source, &material.functions)?;
    // Compaction keeps a valid module valid; wgpu validates it again when
    // it makes the shader module.
    naga::compact::compact(&mut module, naga::compact::KeepUnused::No);
    Ok(module)
}
