//! Where the preview window opens: beside the editor, at the right or the
//! left edge of the screen (or in its centre), so that the text being
//! edited stays in view.

use std::str::FromStr;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Placement {
    Right,
    Left,
    Centre,
}

impl FromStr for Placement {
    type Err = String;

    fn from_str(text: &str) -> Result<Placement, String> {
        match text {
            "right" => Ok(Placement::Right),
            "left" => Ok(Placement::Left),
            "centre" | "center" => Ok(Placement::Centre),
            other => Err(format!("`{other}` is no placement: right, left or centre")),
        }
    }
}

/// How far the window stays from the screen's edges, in points: clear of
/// a desktop's panels and of the editor's own window border.
const MARGIN: f32 = 24.0;

/// The outer position of a window of `size` on a screen of `screen`
/// points: at the chosen edge, a margin from the top, and never off the
/// screen's top-left corner when the window is larger than the screen.
pub fn position(placement: Placement, screen: [f32; 2], size: [f32; 2]) -> [f32; 2] {
    let x = match placement {
        Placement::Right => screen[0] - size[0] - MARGIN,
        Placement::Left => MARGIN,
        Placement::Centre => (screen[0] - size[0]) / 2.0,
    };
    let y = match placement {
        Placement::Centre => (screen[1] - size[1]) / 2.0,
        _ => MARGIN * 2.0,
    };
    [x.max(0.0), y.max(0.0)]
}

/// The window's size on a screen: at most the screen less its margins.
pub fn fitted_size(screen: [f32; 2], size: [f32; 2]) -> [f32; 2] {
    [
        size[0].min(screen[0] - 2.0 * MARGIN).max(200.0),
        size[1].min(screen[1] - 3.0 * MARGIN).max(200.0),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_window_stands_at_the_chosen_edge_clear_of_it() {
        let screen = [1920.0, 1080.0];
        let size = [760.0, 560.0];
        assert_eq!(position(Placement::Right, screen, size), [1136.0, 48.0]);
        assert_eq!(position(Placement::Left, screen, size), [24.0, 48.0]);
        assert_eq!(position(Placement::Centre, screen, size), [580.0, 260.0]);
    }

    #[test]
    fn a_window_larger_than_the_screen_is_cut_to_it_and_stays_on_it() {
        let screen = [800.0, 600.0];
        let size = fitted_size(screen, [1200.0, 900.0]);
        assert_eq!(size, [752.0, 528.0]);
        assert_eq!(
            position(Placement::Right, screen, [1200.0, 900.0]),
            [0.0, 48.0]
        );
        assert_eq!(
            position(Placement::Centre, screen, [1200.0, 900.0]),
            [0.0, 0.0]
        );
    }

    #[test]
    fn placements_are_named_as_the_setting_names_them() {
        assert_eq!("right".parse::<Placement>(), Ok(Placement::Right));
        assert_eq!("center".parse::<Placement>(), Ok(Placement::Centre));
        let error = "top".parse::<Placement>().unwrap_err();
        assert!(error.contains("right, left or centre"), "{error}");
    }
}
