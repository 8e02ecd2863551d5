//! Mutation testing on real MDL: single mistakes injected into the MDL 1.4
//! (and older) modules of the shared corpus. Each mistake must give an
//! error on the mutated line, and nothing else may change.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use mdl_analysis::input::{RESOURCE_HEAD_BYTES, ResourceFile};
use mdl_analysis::{AnalysisHost, FileId, Severity};
use tree_sitter::Node;

fn corpus_root() -> Option<PathBuf> {
    let root = std::env::var_os("MDL_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/corpus"))
        .join("mdl-sdk-2019");
    if root.is_dir() {
        Some(root)
    } else {
        assert!(
            std::env::var_os("MDL_REQUIRE_CORPUS").is_none(),
            "no corpus at {}",
            root.display()
        );
        None
    }
}

fn load(root: &Path) -> (AnalysisHost, BTreeMap<String, FileId>) {
    let mut host = AnalysisHost::new();
    let mut ids = BTreeMap::new();
    let mut resources = BTreeMap::new();
    let mut pending = vec![root.to_path_buf()];
    while let Some(dir) = pending.pop() {
        for entry in std::fs::read_dir(&dir).unwrap().flatten() {
            let path = entry.path();
            let canonical = format!("/{}", path.strip_prefix(root).unwrap().to_string_lossy());
            if path.is_dir() {
                pending.push(path);
            } else if path.extension().is_some_and(|ext| ext == "mdl") {
                ids.insert(
                    canonical,
                    host.add_file(std::fs::read_to_string(&path).unwrap()),
                );
            } else {
                // The textures, light profiles and measurements the
                // modules name; their first bytes are enough.
                let bytes = std::fs::read(&path).unwrap();
                let head = bytes[..bytes.len().min(RESOURCE_HEAD_BYTES)].to_vec();
                resources.insert(
                    canonical,
                    ResourceFile {
                        size: bytes.len() as u64,
                        head,
                    },
                );
            }
        }
    }
    host.set_search_roots(vec![(root.display().to_string(), ids.clone())]);
    host.set_resource_files(vec![resources]);
    (host, ids)
}

/// (line, code) of every diagnostic, 1-based lines.
fn findings(host: &AnalysisHost, file: FileId) -> BTreeSet<(usize, &'static str, Severity)> {
    let text = host.file_text(file);
    host.diagnostics(file)
        .iter()
        .map(|d| {
            (
                text[..d.range.start].matches('\n').count() + 1,
                d.code,
                d.severity,
            )
        })
        .collect()
}

#[derive(Debug)]
struct Mutation {
    kind: &'static str,
    range: std::ops::Range<usize>,
    replacement: String,
    /// The lines where errors may appear.
    lines: BTreeSet<usize>,
    /// What the mistake must give there: an error, or for an annotation
    /// (section 14) a warning.
    expected: Severity,
}

fn line_of(text: &str, offset: usize) -> usize {
    text[..offset].matches('\n').count() + 1
}

/// Every node of the tree in pre-order, anonymous ones included.
fn all_nodes(tree: &tree_sitter::Tree) -> Vec<Node<'_>> {
    let mut nodes = Vec::new();
    mdl_analysis::syntax::preorder(tree, |node| {
        nodes.push(node);
        true
    });
    nodes
}

/// Functions declared exactly once in the module, by name: (parameter
/// types as written, the declaration's start).
fn single_functions<'t>(root: Node<'t>, text: &str) -> BTreeMap<String, (Vec<String>, usize)> {
    let mut seen: BTreeMap<String, Vec<(Vec<String>, usize)>> = BTreeMap::new();
    let mut cursor = root.walk();
    for item in root.named_children(&mut cursor) {
        if item.kind() != "function_declaration" {
            continue;
        }
        let Some(name) = item.child_by_field_name("name") else {
            continue;
        };
        let mut parameters = Vec::new();
        if let Some(list) = item.child_by_field_name("parameters") {
            let mut list_cursor = list.walk();
            for parameter in list
                .named_children(&mut list_cursor)
                .filter(|n| n.kind() == "parameter")
            {
                let ty = parameter
                    .child_by_field_name("type")
                    .map_or("", |t| &text[t.byte_range()]);
                parameters.push(ty.to_string());
            }
        }
        seen.entry(text[name.byte_range()].to_string())
            .or_default()
            .push((parameters, item.start_byte()));
    }
    seen.into_iter()
        .filter(|(_, declarations)| declarations.len() == 1)
        .map(|(name, mut declarations)| (name, declarations.remove(0)))
        .collect()
}

fn mutations(text: &str) -> Vec<Mutation> {
    let tree = mdl_analysis::syntax::parse(text);
    let root = tree.root_node();
    let singles = single_functions(root, text);
    let mut found = Vec::new();
    let single_line = |range: &std::ops::Range<usize>| BTreeSet::from([line_of(text, range.start)]);
    for node in all_nodes(&tree) {
        let inside_body = std::iter::successors(node.parent(), |p| p.parent())
            .any(|p| p.kind() == "compound_statement");
        match node.kind() {
            // A misspelled name: a local or parameter used in a body.
            "identifier"
                if inside_body
                    && node.parent().is_some_and(|p| {
                        matches!(
                            p.kind(),
                            "binary_expression" | "return_statement" | "argument_list"
                        )
                    }) =>
            {
                found.push(Mutation {
                    kind: "misspelled name",
                    range: node.byte_range(),
                    replacement: format!("{}_misspelled", &text[node.byte_range()]),
                    lines: single_line(&node.byte_range()),
                    expected: Severity::Error,
                });
            }
            "call_expression" => {
                let Some(function) = node
                    .child_by_field_name("function")
                    .filter(|f| f.kind() == "identifier")
                else {
                    continue;
                };
                let Some((parameters, _)) = singles.get(&text[function.byte_range()]) else {
                    continue;
                };
                let Some(arguments) = node.child_by_field_name("arguments") else {
                    continue;
                };
                let mut cursor = arguments.walk();
                let given: Vec<Node> = arguments.named_children(&mut cursor).collect();
                let close = arguments.end_byte() - 1;
                // Wrong arity: one argument more than there are parameters.
                let extra = (given.len()..=parameters.len())
                    .map(|_| "1")
                    .collect::<Vec<_>>()
                    .join(", ");
                found.push(Mutation {
                    kind: "wrong arity",
                    range: close..close,
                    replacement: if given.is_empty() {
                        extra
                    } else {
                        format!(", {extra}")
                    },
                    lines: (line_of(text, node.start_byte())..=line_of(text, close)).collect(),
                    expected: Severity::Error,
                });
                // A wrong argument type: a string where no string is taken.
                if let Some(first) = given.first().filter(|a| a.kind() != "named_argument")
                    && parameters.first().is_some_and(|t| !t.contains("string"))
                {
                    found.push(Mutation {
                        kind: "wrong argument type",
                        range: first.byte_range(),
                        replacement: "\"mutation\"".into(),
                        lines: single_line(&first.byte_range()),
                        expected: Severity::Error,
                    });
                }
                // A double where a float is needed.
                for (index, argument) in given.iter().enumerate() {
                    if argument.kind() == "float_literal"
                        && parameters.get(index).is_some_and(|t| {
                            t.trim_start_matches("uniform ")
                                .trim_start_matches("varying ")
                                == "float"
                        })
                        && !text[argument.byte_range()].ends_with(['f', 'F', 'd', 'D'])
                    {
                        found.push(Mutation {
                            kind: "double where float is needed",
                            range: argument.end_byte()..argument.end_byte(),
                            replacement: "d".into(),
                            lines: single_line(&argument.byte_range()),
                            expected: Severity::Error,
                        });
                    }
                }
            }
            _ => {}
        }
    }
    // A call before the declaration: name a later function at the start of
    // an earlier function body.
    let mut cursor = root.walk();
    let bodies: Vec<Node> = root
        .named_children(&mut cursor)
        .filter(|item| item.kind() == "function_declaration")
        .filter_map(|item| {
            item.child_by_field_name("body")
                .filter(|b| b.kind() == "compound_statement")
        })
        .collect();
    for (name, (_, declared_at)) in &singles {
        if let Some(body) = bodies.iter().find(|body| body.end_byte() < *declared_at) {
            let at = body.start_byte() + 1;
            found.push(Mutation {
                kind: "call before the declaration",
                range: at..at,
                replacement: format!(" {name}();"),
                lines: single_line(&(at..at)),
                expected: Severity::Error,
            });
        }
    }
    // A missing import: drop an `import ::m::*;` the module uses.
    let mut cursor = root.walk();
    for import in root
        .named_children(&mut cursor)
        .filter(|n| n.kind() == "import_declaration")
    {
        let written = &text[import.byte_range()];
        let Some(module) = written
            .strip_prefix("import ")
            .map(|rest| rest.trim_start_matches("::"))
            .and_then(|rest| rest.strip_suffix("::*;"))
        else {
            continue;
        };
        // Unknown annotations are warnings (section 14), so dropping the
        // import of `anno` gives no error.
        if module.contains(['*', ',']) || module == "anno" {
            continue;
        }
        let qualifier = format!("{module}::");
        let is_name_char = |c: char| c.is_ascii_alphanumeric() || c == '_';
        let lines: BTreeSet<usize> = text
            .match_indices(&qualifier)
            .filter(|(at, _)| *at > import.end_byte())
            .filter(|(at, _)| {
                // `m::` itself or `::m::`, not the tail of `p::m::`.
                let before = &text[..*at];
                match before.strip_suffix("::") {
                    Some(outer) => !outer.ends_with(is_name_char),
                    None => !before.ends_with(is_name_char),
                }
            })
            .map(|(at, _)| line_of(text, at))
            .collect();
        if !lines.is_empty() {
            found.push(Mutation {
                kind: "missing import",
                range: import.byte_range(),
                replacement: String::new(),
                lines,
                expected: Severity::Error,
            });
        }
    }
    found.extend(material_mutations(text, &tree));
    found
}

/// The mistakes of the material rules (issue: uniform/varying, materials,
/// annotations, resources, exports), each where the corpus allows it.
fn material_mutations(text: &str, tree: &tree_sitter::Tree) -> Vec<Mutation> {
    let mut found = Vec::new();
    let root = tree.root_node();
    let imports_state = text.contains("import ::state::*;") || text.contains("import state::*;");
    let line_span = |node: Node| -> BTreeSet<usize> {
        (line_of(text, node.start_byte())..=line_of(text, node.end_byte())).collect()
    };
    for node in all_nodes(tree) {
        match node.kind() {
            // 12.2: a varying value into a uniform parameter, as its default.
            "parameter" if imports_state => {
                let (Some(ty), Some(default)) = (
                    node.child_by_field_name("type"),
                    node.child_by_field_name("default"),
                ) else {
                    continue;
                };
                if &text[ty.byte_range()] == "uniform float" {
                    found.push(Mutation {
                        kind: "varying value into a uniform parameter",
                        range: default.byte_range(),
                        replacement: "::state::normal().x".into(),
                        lines: line_span(default),
                        expected: Severity::Error,
                    });
                }
            }
            // 6.12.1: a texture file that does not exist, a warning as in
            // NVIDIA's compiler.
            "call_expression" => {
                let Some(function) = node.child_by_field_name("function") else {
                    continue;
                };
                if &text[function.byte_range()] != "texture_2d" {
                    continue;
                }
                let Some(path) = node
                    .child_by_field_name("arguments")
                    .and_then(|arguments| arguments.named_child(0))
                    .filter(|argument| {
                        argument.kind() == "string_literal"
                            && &text[argument.byte_range()] != "\"\""
                    })
                else {
                    continue;
                };
                found.push(Mutation {
                    kind: "missing texture file",
                    range: path.byte_range(),
                    replacement: "\"mutation_missing.png\"".into(),
                    lines: line_span(path),
                    // NVIDIA's compiler warns (`MISSING_RESOURCE`).
                    expected: Severity::Warning,
                });
            }
            // 14: a wrongly typed annotation argument is a warning.
            "annotation" => {
                let Some(name) = node.child_by_field_name("name") else {
                    continue;
                };
                if !matches!(
                    &text[name.byte_range()],
                    "anno::display_name" | "anno::description"
                ) {
                    continue;
                }
                let Some(argument) = node
                    .child_by_field_name("arguments")
                    .and_then(|arguments| arguments.named_child(0))
                    .filter(|argument| argument.kind() == "string_literal")
                else {
                    continue;
                };
                found.push(Mutation {
                    kind: "wrongly typed annotation argument",
                    range: argument.byte_range(),
                    replacement: "42".into(),
                    lines: line_span(argument),
                    expected: Severity::Warning,
                });
            }
            _ => {}
        }
    }
    let mut cursor = root.walk();
    for item in root
        .named_children(&mut cursor)
        .filter(|item| item.kind() == "function_declaration")
    {
        let (Some(return_type), Some(parameters), Some(body)) = (
            item.child_by_field_name("return_type"),
            item.child_by_field_name("parameters"),
            item.child_by_field_name("body"),
        ) else {
            continue;
        };
        let is_material = &text[return_type.byte_range()] == "material";
        let close = parameters.end_byte() - 1;
        let separator = if parameters.named_child_count() == 0 {
            ""
        } else {
            ", "
        };
        if !is_material {
            // 13: a function with a distribution function parameter; a
            // default keeps its calls valid.
            found.push(Mutation {
                kind: "bsdf parameter on a function",
                range: close..close,
                replacement: format!("{separator}bsdf mutation_b = bsdf()"),
                lines: BTreeSet::from([line_of(text, close)]),
                expected: Severity::Error,
            });
        }
        // 13.9: a material conditional whose condition is varying.
        if is_material && imports_state && body.kind() == "call_expression" {
            found.push(Mutation {
                kind: "varying condition on a material conditional",
                range: body.start_byte()..body.start_byte(),
                replacement: "::state::normal().x > 0.0 ? material() : ".into(),
                lines: BTreeSet::from([line_of(text, body.start_byte())]),
                expected: Severity::Error,
            });
        }
        // 15.2: an exported function with a parameter of a type this
        // module does not export: the struct goes on the declaration's
        // first line, the parameter at the end of the list.
        if item
            .child(0)
            .is_some_and(|first| first.kind() == "export_keyword")
        {
            let declaration = &text[item.start_byte()..close];
            found.push(Mutation {
                kind: "non-exported parameter type of an exported function",
                range: item.start_byte()..close,
                replacement: format!(
                    "struct mutation_hidden {{ float a = 0.0; }}; {declaration}{separator}mutation_hidden mutation_h = mutation_hidden()"
                ),
                lines: (line_of(text, item.start_byte())..=line_of(text, close)).collect(),
                expected: Severity::Error,
            });
        }
    }
    found
}

#[test]
fn every_injected_mistake_is_reported_on_its_line_and_nothing_else_changes() {
    let Some(root) = corpus_root() else { return };
    let (mut host, ids) = load(&root);
    let mut tried: BTreeMap<&'static str, usize> = BTreeMap::new();
    let mut failures = Vec::new();
    for (path, &file) in &ids {
        let original = host.file_text(file).to_string();
        let before = findings(&host, file);
        assert!(
            before
                .iter()
                .all(|(_, _, severity)| *severity != Severity::Error),
            "{path} is clean"
        );
        let all = mutations(&original);
        // Spread the mutations over the file, at most 12 of each kind.
        let mut by_kind: BTreeMap<&'static str, Vec<&Mutation>> = BTreeMap::new();
        for mutation in &all {
            by_kind.entry(mutation.kind).or_default().push(mutation);
        }
        for (kind, list) in by_kind {
            let step = (list.len() / 12).max(1);
            for mutation in list.into_iter().step_by(step).take(12) {
                host.edit_file(file, mutation.range.clone(), &mutation.replacement);
                let after = findings(&host, file);
                host.edit_file(
                    file,
                    mutation.range.start..mutation.range.start + mutation.replacement.len(),
                    &original[mutation.range.clone()],
                );
                *tried.entry(kind).or_default() += 1;
                let line = line_of(&original, mutation.range.start);
                // Lines after the edit move by the lines it removes less
                // those it inserts.
                let removed_lines = original[mutation.range.clone()].matches('\n').count();
                let inserted_lines = mutation.replacement.matches('\n').count();
                let shift = |l: usize| {
                    if l > line {
                        l + removed_lines - inserted_lines
                    } else {
                        l
                    }
                };
                let new: Vec<_> = after
                    .iter()
                    .map(|(l, code, severity)| (shift(*l), *code, *severity))
                    .filter(|finding| !before.contains(finding))
                    .collect();
                let reported = new.iter().any(|(l, _, severity)| {
                    *severity == mutation.expected && mutation.lines.contains(l)
                });
                let stray: Vec<_> = new
                    .iter()
                    .filter(|(l, _, severity)| {
                        *severity == Severity::Error && !mutation.lines.contains(l)
                    })
                    .collect();
                if !reported || !stray.is_empty() {
                    failures.push(format!(
                        "{path}:{line} {kind} ({:?} → {:?}): reported {reported}, stray {stray:?}, new {new:?}",
                        &original[mutation.range.clone()],
                        mutation.replacement
                    ));
                }
            }
        }
        assert_eq!(host.file_text(file), original, "{path} is restored");
    }
    eprintln!("mutations tried: {tried:?}");
    assert!(
        failures.is_empty(),
        "{} of the mutations went wrong:\n{}",
        failures.len(),
        failures.join("\n")
    );
    for kind in [
        "misspelled name",
        "wrong arity",
        "wrong argument type",
        "double where float is needed",
        "call before the declaration",
        "missing import",
        "varying value into a uniform parameter",
        "bsdf parameter on a function",
        "varying condition on a material conditional",
        "missing texture file",
        "wrongly typed annotation argument",
        "non-exported parameter type of an exported function",
    ] {
        assert!(
            tried.get(kind).copied().unwrap_or(0) >= 3,
            "too few `{kind}` mutations: {tried:?}"
        );
    }
}
