//! A mistake, or a line left half-typed, gives a small ERROR or MISSING node
//! at the mistake, and the rest of the module keeps its structure.

mod support;

use support::{all_nodes, parse, syntax_problems};
use tree_sitter::Tree;

const MODULE: &str = r#"mdl 1.4;
import ::df::*;
import ::anno::*;

export struct layer_info {
    color tint = color(1.0);
    float weight = 1.0;
};

float blend(float a, float b, float t) {
    float mixed = a * (1.0 - t) + b * t;
    if (mixed > 1.0) {
        mixed = 1.0;
    }
    return mixed;
}

export material coated(
    color base_color = color(0.8) [[ anno::display_name("Base") ]],
    uniform float roughness = 0.3
) = let {
    bsdf base = df::diffuse_reflection_bsdf(tint: base_color);
    bsdf coat = df::simple_glossy_bsdf(roughness_u: roughness, mode: df::scatter_reflect);
} in material(surface: material_surface(scattering: df::fresnel_layer(ior: 1.5, layer: coat, base: base)));

export float twice(float x) = blend(x, x, 0.5) * 2.0;
"#;

/// The module's top-level items as `kind name` strings.
fn outline(tree: &Tree, text: &str) -> Vec<String> {
    let root = tree.root_node();
    let mut cursor = root.walk();
    root.named_children(&mut cursor)
        .filter(|item| item.kind() != "comment")
        .map(|item| {
            let name = item
                .child_by_field_name("name")
                .map(|name| &text[name.byte_range()])
                .unwrap_or("");
            format!("{} {name}", item.kind())
        })
        .collect()
}

fn item_range_containing(tree: &Tree, offset: usize) -> Option<std::ops::Range<usize>> {
    let root = tree.root_node();
    let mut cursor = root.walk();
    root.named_children(&mut cursor)
        .find(|item| item.start_byte() <= offset && offset < item.end_byte())
        .map(|item| item.byte_range())
}

fn next_item_end(tree: &Tree, after: usize) -> Option<usize> {
    let root = tree.root_node();
    let mut cursor = root.walk();
    root.named_children(&mut cursor)
        .find(|item| item.start_byte() >= after)
        .map(|item| item.end_byte())
}

#[test]
fn the_sample_module_is_clean() {
    let tree = parse(MODULE);
    assert!(
        syntax_problems(&tree).is_empty(),
        "{:?}",
        syntax_problems(&tree)
    );
}

/// Types each line of every item character by character, with the rest of
/// the module in place, the way a user edits. Every error lies between the
/// edited item and the end of the one after it, and every other item keeps
/// its kind and name.
#[test]
fn half_typed_lines_leave_the_other_items_intact() {
    let clean = parse(MODULE);
    let clean_outline = outline(&clean, MODULE);
    let mut line_start = 0;
    let mut checked = 0;
    for line in MODULE.split_inclusive('\n') {
        let line_end = line_start + line.trim_end().len();
        let Some(edited_item) = item_range_containing(&clean, line_start) else {
            line_start += line.len();
            continue;
        };
        // A half-typed line whose braces no longer pair up (an opened block
        // not closed yet, or a closing brace not typed yet) may legitimately
        // reach as far as the next brace that pairs.
        let braces_unpaired = MODULE[line_start..line_end].contains(['{', '}']);
        for cut in (line_start + 1)..line_end {
            if !MODULE.is_char_boundary(cut) {
                continue;
            }
            let text = format!("{}{}", &MODULE[..cut], &MODULE[line_end..]);
            let tree = parse(&text);
            let removed = line_end - cut;
            // Recovery may take the token after the cut into the error,
            // never more than the item that follows.
            let limit =
                next_item_end(&clean, edited_item.end).map_or(text.len(), |end| end - removed);
            for node in all_nodes(&tree)
                .into_iter()
                .filter(|n| n.is_error() || n.is_missing())
            {
                let range = node.byte_range();
                assert!(
                    range.start >= edited_item.start && (braces_unpaired || range.end <= limit),
                    "typing {:?}: error at {range:?} outside the edited item {edited_item:?}",
                    &MODULE[line_start..cut]
                );
            }
            let items = outline(&tree, &text);
            let before: Vec<&String> = clean_outline
                .iter()
                .zip(clean.root_node().named_children(&mut clean.walk()))
                .filter(|(_, item)| item.end_byte() <= edited_item.start)
                .map(|(entry, _)| entry)
                .collect();
            assert_eq!(
                items.iter().take(before.len()).collect::<Vec<_>>(),
                before,
                "typing {:?}: the items before the edit changed",
                &MODULE[line_start..cut]
            );
            if !braces_unpaired {
                // The item right after may lose its first token to the
                // error when the cut removed the edited item's terminator.
                let after = clean_outline
                    .iter()
                    .zip(clean.root_node().named_children(&mut clean.walk()))
                    .filter(|(_, item)| item.start_byte() >= edited_item.end)
                    .count()
                    .saturating_sub(1);
                assert_eq!(
                    &items[items.len() - after..],
                    &clean_outline[clean_outline.len() - after..],
                    "typing {:?}: the items after the edit changed",
                    &MODULE[line_start..cut]
                );
            }
            checked += 1;
        }
        line_start += line.len();
    }
    assert!(checked > 500, "only {checked} edits were checked");
}

#[test]
fn a_missing_semicolon_is_one_missing_node_where_it_belongs() {
    let text = MODULE.replace("float weight = 1.0;", "float weight = 1.0");
    let tree = parse(&text);
    let problems = syntax_problems(&tree);
    assert_eq!(problems, vec!["MISSING ; at 7:23".to_string()]);
    assert_eq!(outline(&tree, &text), outline(&parse(MODULE), MODULE));
}

#[test]
fn an_unclosed_parenthesis_is_repaired_locally() {
    let text = MODULE.replace("blend(x, x, 0.5) * 2.0;", "blend(x, x, 0.5 * 2.0;");
    let tree = parse(&text);
    assert_eq!(
        syntax_problems(&tree),
        vec!["MISSING ) at 26:52".to_string()]
    );
    assert_eq!(outline(&tree, &text), outline(&parse(MODULE), MODULE));
}

#[test]
fn a_stray_token_becomes_a_small_error() {
    let text = MODULE.replace("return mixed;", "return mixed; )");
    let tree = parse(&text);
    let errors: Vec<_> = all_nodes(&tree)
        .into_iter()
        .filter(|n| n.is_error())
        .collect();
    assert_eq!(errors.len(), 1);
    assert_eq!(&text[errors[0].byte_range()], ")");
    assert_eq!(outline(&tree, &text), outline(&parse(MODULE), MODULE));
}

#[test]
fn garbage_input_never_panics() {
    let inputs = [
        "((((((((((((((((((((",
        "}}}}}}]]]]]]))))",
        "[[ [[ [[ ]] ]]",
        "\"unterminated",
        "/* unterminated comment",
        "mdl mdl mdl ;;;; import import",
        "\u{0}\u{1}\u{7f}\u{feff}",
        "float f() = let in let in let in;",
    ];
    for input in inputs {
        let tree = parse(input);
        assert_eq!(tree.root_node().end_byte(), input.len());
    }
    let deep = format!("float f() = {}1{};", "(".repeat(5000), ")".repeat(5000));
    assert!(!parse(&deep).root_node().has_error());
}
