//! What the window's parameter panel shows and in which order, without
//! egui, so that it can be tested: the parameters grouped by their
//! `anno::in_group` path and sorted by `anno::ui_order` as section 18 of
//! MDL 1.4 asks, hidden ones left out, and the span and bounds of a
//! number's slider from its hard and soft ranges.

use crate::material::Parameter;

/// One row of the panel, or of a group.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PanelItem {
    /// The parameter at this index of the material's parameters (the
    /// index of its entry in the parameter buffer).
    Parameter(usize),
    Group(PanelGroup),
}

/// A collapsible group (`anno::in_group`) and what it contains.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PanelGroup {
    pub name: String,
    pub items: Vec<PanelItem>,
}

/// The panel's rows, in the order the spec gives (section 18,
/// `ui_order`): "parameters with lower order values should be displayed
/// first. The default order value is zero and a group has the smallest
/// order of its contained parameters or subgroups. Parameters of equal
/// order number remain in their order of definition."
///
/// So a parameter without `order` counts as 0, among the ordered ones; a
/// group stands where its first member does when all visible parameters
/// are sorted by (order, declaration), which is its smallest order with
/// ties broken by declaration, at every level of nesting. Empty group
/// names (the defaults of `in_group`'s subgroup arguments) are no level.
/// Hidden parameters are left out, and a group with only hidden members
/// with them.
pub fn panel_layout(parameters: &[Parameter]) -> Vec<PanelItem> {
    let mut visible: Vec<usize> = (0..parameters.len())
        .filter(|&index| !parameters[index].hidden)
        .collect();
    // A stable sort: equal orders keep their declaration order.
    visible.sort_by_key(|&index| parameters[index].order.unwrap_or(0));
    let entries: Vec<(usize, Vec<&str>)> = visible
        .into_iter()
        .map(|index| {
            let path = parameters[index]
                .group
                .iter()
                .map(String::as_str)
                .filter(|name| !name.is_empty())
                .collect();
            (index, path)
        })
        .collect();
    let entries: Vec<(usize, &[&str])> = entries
        .iter()
        .map(|(index, path)| (*index, path.as_slice()))
        .collect();
    level(&entries)
}

/// The rows of one level from its entries in panel order, each with the
/// rest of its group path: a parameter where the path ends, otherwise the
/// group of the path's first name, made where its first member comes
/// and holding every entry of that name.
fn level(entries: &[(usize, &[&str])]) -> Vec<PanelItem> {
    let mut items = Vec::new();
    let mut placed: Vec<&str> = Vec::new();
    for (index, path) in entries {
        match path.split_first() {
            None => items.push(PanelItem::Parameter(*index)),
            Some((name, _)) if placed.contains(name) => {}
            Some((name, _)) => {
                placed.push(name);
                let members: Vec<(usize, &[&str])> = entries
                    .iter()
                    .filter_map(|(index, path)| match path.split_first() {
                        Some((first, rest)) if first == name => Some((*index, rest)),
                        _ => None,
                    })
                    .collect();
                items.push(PanelItem::Group(PanelGroup {
                    name: name.to_string(),
                    items: level(&members),
                }));
            }
        }
    }
    items
}

/// The parameters of a new compile of the shown material, with the values
/// moved in the panel kept: a parameter whose default is the one it had
/// (`old_defaults`) keeps its panel value (`panel`), one whose default
/// changed in the source, or that is new, takes the source's.
pub fn keep_panel_edits(
    old_defaults: &[Parameter],
    panel: &[Parameter],
    new: &[Parameter],
) -> Vec<Parameter> {
    let find = |list: &[Parameter], name: &str| -> Option<usize> {
        list.iter().position(|parameter| parameter.name == name)
    };
    new.iter()
        .map(|parameter| {
            let mut kept = parameter.clone();
            if let (Some(old), Some(shown)) = (
                find(old_defaults, &parameter.name),
                find(panel, &parameter.name),
            ) && old_defaults[old].value == parameter.value
                && panel[shown].value.kind_name() == parameter.value.kind_name()
            {
                kept.value = panel[shown].value.clone();
            }
            kept
        })
        .collect()
}

/// What a number's slider spans and what bounds its value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NumberRange {
    /// The slider's span: the soft range within the hard range, else the
    /// hard range, else 0 to 1.
    pub slider: [f32; 2],
    /// The hard range, which a typed or dragged value is clamped to; none
    /// leaves the value free (the slider's span only suggests).
    pub clamp: Option<[f32; 2]>,
}

impl NumberRange {
    /// The ranges of a parameter (`anno::hard_range`, `anno::soft_range`).
    /// A range with a bound that is not finite is ignored and one given
    /// high to low is turned round, so that a bad file gives a usable
    /// slider; a soft range reaching outside the hard range is cut to it
    /// (the spec's soft range is the useful part of what is allowed), and
    /// one wholly outside it gives way to the hard range.
    pub fn of(parameter: &Parameter) -> NumberRange {
        let hard = parameter.range.and_then(usable);
        let soft = parameter.soft_range.and_then(usable);
        let soft = match (soft, hard) {
            (Some([s0, s1]), Some([h0, h1])) => {
                let cut = [s0.max(h0), s1.min(h1)];
                (cut[0] <= cut[1]).then_some(cut)
            }
            (soft, None) => soft,
            (None, Some(_)) => None,
        };
        NumberRange {
            slider: soft.or(hard).unwrap_or([0.0, 1.0]),
            clamp: hard,
        }
    }

    /// `value` within the hard range, if there is one.
    pub fn clamp(&self, value: f32) -> f32 {
        match self.clamp {
            Some([low, high]) => value.max(low).min(high),
            None => value,
        }
    }

    /// The slider's span and the hard range for an integer: the integers
    /// inside them (saturating at the ends of `i32`).
    pub fn integer(&self) -> IntegerRange {
        let inside = |[low, high]: [f32; 2]| {
            let (low, high) = (low.ceil() as i32, high.floor() as i32);
            // A range with no integer inside keeps its lower bound.
            [low, high.max(low)]
        };
        IntegerRange {
            slider: inside(self.slider),
            clamp: self.clamp.map(inside),
        }
    }
}

/// `NumberRange` for an integer parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IntegerRange {
    pub slider: [i32; 2],
    pub clamp: Option<[i32; 2]>,
}

impl IntegerRange {
    /// `value` within the hard range, if there is one.
    pub fn clamp(&self, value: i32) -> i32 {
        match self.clamp {
            Some([low, high]) => value.max(low).min(high),
            None => value,
        }
    }
}

fn usable([low, high]: [f32; 2]) -> Option<[f32; 2]> {
    (low.is_finite() && high.is_finite()).then(|| [low.min(high), low.max(high)])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{ParameterValue, Value};

    fn parameter(name: &str, group: &[&str], order: Option<i32>) -> Parameter {
        let mut parameter = Parameter::new(name, Value::Float(0.5));
        parameter.group = group.iter().map(|name| name.to_string()).collect();
        parameter.order = order;
        parameter
    }

    /// The layout written with names: `name` for a parameter, `[group:
    /// ...]` for a group.
    fn names(parameters: &[Parameter], items: &[PanelItem]) -> String {
        items
            .iter()
            .map(|item| match item {
                PanelItem::Parameter(index) => parameters[*index].name.clone(),
                PanelItem::Group(group) => {
                    format!("[{}: {}]", group.name, names(parameters, &group.items))
                }
            })
            .collect::<Vec<_>>()
            .join(" ")
    }

    fn layout(parameters: &[Parameter]) -> String {
        names(parameters, &panel_layout(parameters))
    }

    #[test]
    fn without_annotations_the_panel_is_the_declaration_order() {
        let parameters = [
            parameter("c", &[], None),
            parameter("a", &[], None),
            parameter("b", &[], None),
        ];
        assert_eq!(layout(&parameters), "c a b");
        assert_eq!(layout(&[]), "");
    }

    #[test]
    fn ui_order_sorts_and_an_absent_order_is_zero() {
        let parameters = [
            parameter("late", &[], Some(2)),
            parameter("unordered", &[], None),
            parameter("early", &[], Some(-1)),
            parameter("zero", &[], Some(0)),
            parameter("also_late", &[], Some(2)),
        ];
        // Equal orders (0 and absent; the two 2s) keep their declaration
        // order.
        assert_eq!(layout(&parameters), "early unordered zero late also_late");
    }

    #[test]
    fn groups_nest_and_stand_where_their_first_member_does() {
        let parameters = [
            parameter("base_color", &["Base"], None),
            parameter("top", &[], None),
            parameter("coat_weight", &["Coat"], None),
            parameter("flake_size", &["Base", "Flakes"], None),
            parameter("base_roughness", &["Base"], None),
            parameter("flake_density", &["Base", "Flakes"], None),
            parameter("coat_ior", &["Coat", "", ""], None),
            parameter("deep", &["Base", "Flakes", "Shape"], None),
        ];
        assert_eq!(
            layout(&parameters),
            "[Base: base_color [Flakes: flake_size flake_density [Shape: deep]] base_roughness] \
             top [Coat: coat_weight coat_ior]"
        );
    }

    #[test]
    fn a_group_has_the_smallest_order_of_its_members() {
        let parameters = [
            parameter("a", &["First declared"], Some(5)),
            parameter("b", &[], Some(1)),
            parameter("c", &["Second declared"], Some(0)),
            parameter("d", &["First declared"], Some(-3)),
            parameter("e", &["Second declared", "Inner"], Some(-5)),
        ];
        // "Second declared" has order -5 (from its subgroup), "First
        // declared" -3; inside each, members by their own order.
        assert_eq!(
            layout(&parameters),
            "[Second declared: [Inner: e] c] [First declared: d a] b"
        );
    }

    #[test]
    fn the_same_name_at_different_levels_is_different_groups() {
        let parameters = [
            parameter("outer", &["Coat"], None),
            parameter("inner", &["Base", "Coat"], None),
        ];
        assert_eq!(layout(&parameters), "[Coat: outer] [Base: [Coat: inner]]");
    }

    #[test]
    fn hidden_parameters_and_their_empty_groups_are_left_out() {
        let mut parameters = [
            parameter("shown", &["Group"], None),
            parameter("secret", &["Group"], None),
            parameter("alone", &["Hidden group"], None),
            parameter("plain", &[], None),
        ];
        parameters[1].hidden = true;
        parameters[2].hidden = true;
        assert_eq!(layout(&parameters), "[Group: shown] plain");
        // The indices are the buffer's, hidden parameters counted.
        assert_eq!(
            panel_layout(&parameters)[1],
            PanelItem::Parameter(3),
            "{:?}",
            panel_layout(&parameters)
        );
    }

    #[test]
    fn the_coated_builtin_shows_base_first_and_the_coat_nested() {
        let material = crate::builtins::builtin("coated").unwrap();
        assert_eq!(
            layout(&material.parameters),
            "[Base: finish base_color base_roughness] [Coat: coat coat_roughness [Advanced: coat_ior]]"
        );
    }

    fn ranged(hard: Option<[f32; 2]>, soft: Option<[f32; 2]>) -> NumberRange {
        let mut parameter = Parameter::new("x", ParameterValue::Float(0.0));
        parameter.range = hard;
        parameter.soft_range = soft;
        NumberRange::of(&parameter)
    }

    #[test]
    fn the_slider_spans_the_soft_range_and_the_hard_range_clamps() {
        let none = ranged(None, None);
        assert_eq!(none.slider, [0.0, 1.0]);
        assert_eq!(none.clamp(7.5), 7.5, "no hard range: typed values stay");

        let hard = ranged(Some([1.0, 3.0]), None);
        assert_eq!(hard.slider, [1.0, 3.0]);
        assert_eq!((hard.clamp(0.0), hard.clamp(4.0)), (1.0, 3.0));

        let both = ranged(Some([1.0, 3.0]), Some([1.2, 2.0]));
        assert_eq!(both.slider, [1.2, 2.0]);
        assert_eq!(
            both.clamp(2.5),
            2.5,
            "beyond the soft range, within the hard"
        );
        assert_eq!(both.clamp(9.0), 3.0);

        let soft = ranged(None, Some([0.0, 10.0]));
        assert_eq!((soft.slider, soft.clamp), ([0.0, 10.0], None));
    }

    #[test]
    fn bad_ranges_give_a_usable_slider() {
        assert_eq!(ranged(Some([3.0, 1.0]), None).slider, [1.0, 3.0]);
        let infinite = ranged(Some([0.0, f32::INFINITY]), Some([f32::NAN, 1.0]));
        assert_eq!((infinite.slider, infinite.clamp), ([0.0, 1.0], None));
        // A soft range reaching out of the hard range is cut to it; one
        // wholly outside gives way to the hard range.
        assert_eq!(
            ranged(Some([0.0, 1.0]), Some([-1.0, 0.5])).slider,
            [0.0, 0.5]
        );
        assert_eq!(
            ranged(Some([0.0, 1.0]), Some([2.0, 3.0])).slider,
            [0.0, 1.0]
        );
    }

    #[test]
    fn integer_ranges_hold_the_integers_inside() {
        let range = ranged(Some([-0.5, 10.0]), Some([0.5, 4.5])).integer();
        assert_eq!(range.slider, [1, 4]);
        assert_eq!(range.clamp, Some([0, 10]));
        assert_eq!(
            (range.clamp(-3), range.clamp(12), range.clamp(7)),
            (0, 10, 7)
        );
        let narrow = ranged(Some([0.2, 0.8]), None).integer();
        assert_eq!(narrow.slider, [1, 1]);
        let huge = ranged(Some([-1e12, 1e12]), None).integer();
        assert_eq!(huge.clamp, Some([i32::MIN, i32::MAX]));
        assert_eq!(ranged(None, None).integer().clamp(-7), -7);
    }
}
