//! `mdl-lsp inspect`: what a module offers its importers (its exported
//! materials, functions, types, constants and annotations, see
//! `docs/inspect.md`), for people or, as JSON, for material library tools
//! and the preview's parameter panel.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use mdl_analysis::ide::inspect::{AnnotationSummary, FunctionSummary, ModuleSummary};

use crate::cli::{EXIT_FAILURE, OutputFormat};
use mdl_loader::LoadOptions;

pub struct InspectOptions {
    pub include: Vec<PathBuf>,
    pub format: OutputFormat,
    /// A file, or a module's qualified name (`::nvidia::core_definitions`).
    pub module: String,
}

pub fn run(options: InspectOptions) -> ExitCode {
    let paths = if mdl_loader::is_module_name(&options.module) {
        Vec::new()
    } else {
        vec![PathBuf::from(&options.module)]
    };
    let loaded = mdl_loader::load(&LoadOptions {
        include: options.include,
        paths,
    });
    let file = loaded.and_then(|mut workspace| {
        let file = workspace.module(&options.module)?;
        Ok((workspace, file))
    });
    let (workspace, file) = match file {
        Ok(found) => found,
        Err(message) => {
            eprintln!("error: {message}");
            return ExitCode::from(EXIT_FAILURE);
        }
    };
    let summary = workspace.host.module_summary(file);
    let printed = match options.format {
        OutputFormat::Json => print_json(&summary),
        OutputFormat::Human => print_human(&summary),
    };
    match printed {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: cannot write the summary: {error}");
            ExitCode::from(EXIT_FAILURE)
        }
    }
}

fn print_json(summary: &ModuleSummary) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut out, summary)?;
    writeln!(out)
}

fn print_human(summary: &ModuleSummary) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    let version = summary.mdl_version.as_deref().unwrap_or("?");
    writeln!(out, "module {} (MDL {version})", summary.module)?;
    write_annotations(&mut out, "  ", &summary.annotations)?;
    for (heading, functions) in [
        ("materials", &summary.materials),
        ("functions", &summary.functions),
        ("annotations", &summary.annotation_declarations),
    ] {
        if functions.is_empty() {
            continue;
        }
        writeln!(out, "\n{heading}:")?;
        for function in functions {
            write_function(&mut out, function)?;
        }
    }
    if !summary.structs.is_empty() {
        writeln!(out, "\nstructs:")?;
        for structure in &summary.structs {
            writeln!(out, "  struct {}", structure.qualified_name)?;
            for field in &structure.fields {
                let default = field
                    .default
                    .as_ref()
                    .map_or(String::new(), |d| format!(" = {}", d.source));
                writeln!(out, "    {} {}{default}", field.ty, field.name)?;
            }
        }
    }
    if !summary.enums.is_empty() {
        writeln!(out, "\nenums:")?;
        for enumeration in &summary.enums {
            let values: Vec<String> = enumeration
                .values
                .iter()
                .map(|v| match v.value {
                    Some(n) => format!("{} = {n}", v.name),
                    None => v.name.clone(),
                })
                .collect();
            writeln!(
                out,
                "  enum {} {{ {} }}",
                enumeration.qualified_name,
                values.join(", ")
            )?;
        }
    }
    if !summary.constants.is_empty() {
        writeln!(out, "\nconstants:")?;
        for constant in &summary.constants {
            let value = constant.value.as_deref().unwrap_or("?");
            writeln!(
                out,
                "  const {} {} = {value}",
                constant.ty, constant.qualified_name
            )?;
        }
    }
    Ok(())
}

fn write_function(out: &mut impl Write, function: &FunctionSummary) -> std::io::Result<()> {
    let frequency = if function.frequency == "auto" {
        String::new()
    } else {
        format!(" {}", function.frequency)
    };
    let variant = if function.variant { " (variant)" } else { "" };
    writeln!(
        out,
        "  {} {}{frequency}{variant}",
        function.return_type, function.qualified_name
    )?;
    write_annotations(out, "    ", &function.annotations)?;
    for parameter in &function.parameters {
        let frequency = if parameter.frequency == "auto" {
            String::new()
        } else {
            format!("{} ", parameter.frequency)
        };
        let default = match &parameter.default {
            Some(default) => match &default.value {
                Some(value) if *value != default.source => {
                    format!(" = {} (= {value})", default.source)
                }
                _ => format!(" = {}", default.source),
            },
            None => String::new(),
        };
        writeln!(
            out,
            "    {frequency}{} {}{default}",
            parameter.ty, parameter.name
        )?;
        if let Some(condition) = &parameter.enable_if {
            writeln!(
                out,
                "      enable_if \"{}\" -> {}",
                condition.condition, condition.value
            )?;
        }
        write_annotations(out, "      ", &parameter.annotations)?;
    }
    Ok(())
}

fn write_annotations(
    out: &mut impl Write,
    indent: &str,
    annotations: &[AnnotationSummary],
) -> std::io::Result<()> {
    for annotation in annotations {
        let arguments: Vec<String> = annotation
            .arguments
            .iter()
            .filter_map(|argument| {
                let shown = argument.value.as_ref().or(argument.source.as_ref())?;
                Some(shown.clone())
            })
            .collect();
        writeln!(
            out,
            "{indent}[[ {}({}) ]]",
            annotation.name,
            arguments.join(", ")
        )?;
    }
    Ok(())
}
