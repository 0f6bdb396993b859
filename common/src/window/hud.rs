//! The heads-up strip under the picture: two lines in letters sized for the back of a room
//! ([`super::text`]). The first says what the picture shows (with an A frozen, only what tells
//! A from B, the lesson's concept first); the second the pixel under the cursor, what the
//! frame cost, the camera, the exposure, and what is rendering next. The title says the same
//! in short.

use image::{Rgb, RgbImage};

use super::text::{cut, fit, line_height, strip_height, width_of};

/// Lines in the strip.
pub const LINES: u32 = 2;
/// The strip's background: dark grey, so that it reads as the window's and not the picture's.
pub const BACKGROUND: Rgb<u8> = Rgb([24, 24, 24]);

/// What the strip tells, each line as parts, the most important first: a part that does not
/// fit is left out whole, with the ones after it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Hud {
    /// What the picture shows: "showing B: tir off", "A: tir on", or every setting.
    pub shown: Vec<String>,
    /// How the first line's parts are joined: ", " for a list of settings, " | " for sides.
    pub separator: &'static str,
    /// The pixel under the cursor and its linear radiance, when it is on the picture.
    pub cursor: Option<String>,
    /// The rest: the frame's cost, the camera, the exposure, what renders next.
    pub details: Vec<String>,
}

impl Hud {
    /// The two lines as they fit a strip `width` pixels wide in letters of `px`.
    pub fn lines(&self, width: u32, px: u32) -> [String; 2] {
        let room = width.saturating_sub(px);
        let first = fit_with(&self.shown, self.separator, room, px);
        let second: Vec<String> = self.cursor.iter().chain(&self.details).cloned().collect();
        [first, fit(&second, room, px)]
    }
}

/// `parts` joined by `separator`, as many as fit in `width`, the first that does not cut with
/// "...".
fn fit_with(parts: &[String], separator: &str, width: u32, px: u32) -> String {
    let mut line = String::new();
    for part in parts {
        let longer = match line.is_empty() {
            true => part.clone(),
            false => format!("{line}{separator}{part}"),
        };
        if width_of(&longer, px) <= width {
            line = longer;
        } else if line.is_empty() {
            return cut(part, width, px);
        } else {
            // Cut, not left out: the start of what follows still tells, and "..." says that
            // it goes on.
            return cut(&longer, width, px);
        }
    }
    line
}

/// "exposure 0", "exposure +1 stop", "exposure -2 stops".
pub fn exposure_words(stops: i32) -> String {
    match stops {
        0 => "exposure 0".to_string(),
        1 | -1 => format!("exposure {stops:+} stop"),
        _ => format!("exposure {stops:+} stops"),
    }
}

/// The strip, `width` wide, holding `lines` in letters of `px`.
pub fn draw(width: u32, px: u32, lines: &[String]) -> RgbImage {
    let mut strip = RgbImage::from_pixel(width.max(1), strip_height(px), BACKGROUND);
    for (i, line) in lines.iter().take(LINES as usize).enumerate() {
        let top = i as u32 * line_height(px) + px / 6;
        super::text::draw_text(&mut strip, line, px / 2, top, px);
    }
    strip
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parts(words: &[&str]) -> Vec<String> {
        words.iter().map(|w| w.to_string()).collect()
    }

    #[test]
    fn the_lines_say_what_is_shown_then_the_cursor_and_the_rest() {
        let hud = Hud {
            shown: parts(&["showing B: tir off", "A: tir on"]),
            separator: " | ",
            cursor: Some("(40, 30) 0.25 0.5 1".into()),
            details: parts(&["12 ms, 31.5 Mrays/s", "exposure +1 stop"]),
        };
        assert_eq!(
            hud.lines(4000, 16),
            [
                "showing B: tir off | A: tir on".to_string(),
                "(40, 30) 0.25 0.5 1 | 12 ms, 31.5 Mrays/s | exposure +1 stop".to_string()
            ]
        );
    }

    /// In a narrow strip the first parts stay whole and the next is cut, saying so.
    #[test]
    fn a_line_too_long_keeps_its_first_parts_and_says_it_is_cut() {
        let hud = Hud {
            shown: parts(&["max-depth 8", "reflections on", "ior as in the scene"]),
            separator: ", ",
            cursor: None,
            details: parts(&["12 ms", "exposure 0"]),
        };
        let width = width_of("max-depth 8, reflections on, io...", 16) + 16;
        let [first, second] = hud.lines(width, 16);
        assert_eq!(first, "max-depth 8, reflections on, io...");
        assert_eq!(second, "12 ms | exposure 0");
    }

    #[test]
    fn exposure_is_said_in_stops() {
        assert_eq!(exposure_words(0), "exposure 0");
        assert_eq!(exposure_words(1), "exposure +1 stop");
        assert_eq!(exposure_words(-1), "exposure -1 stop");
        assert_eq!(exposure_words(-3), "exposure -3 stops");
        assert_eq!(exposure_words(2), "exposure +2 stops");
    }

    /// Each line is drawn half a letter in from the left and a sixth of one down from the top
    /// of its row (the font's capitals reach about that far above the point text is drawn
    /// from, so they start at the row's top): the margins that keep it off the edges.
    #[test]
    fn each_line_stands_in_its_margins() {
        let first_lit = |image: &RgbImage, from_row: u32| {
            let lit = |x: u32, y: u32| image.get_pixel(x, y).0[0] > 128;
            let (w, h) = image.dimensions();
            let row = (from_row..h).find(|&y| (0..w).any(|x| lit(x, y)));
            let column = (0..w).find(|&x| (from_row..h).any(|y| lit(x, y)));
            (column, row)
        };
        for px in [20, 30, 60] {
            // Where the font puts an H drawn from (px, px), well inside: glyphs may reach
            // above the point they are drawn from.
            let mut corner = RgbImage::from_pixel(400, 4 * px, BACKGROUND);
            super::super::text::draw_text(&mut corner, "H", px, px, px);
            let (Some(x), Some(y)) = first_lit(&corner, 0) else {
                panic!("no H drawn at {px}");
            };
            let (x0, y0) = (x - px, y - px);
            let strip = draw(400, px, &["H".to_string(), "H".to_string()]);
            let (x1, y1) = (x0 + px / 2, y0 + px / 6);
            assert_eq!(first_lit(&strip, 0), (Some(x1), Some(y1)), "{px}");
            let second = first_lit(&strip, line_height(px)).1;
            assert_eq!(second, Some(line_height(px) + y1), "{px}");
        }
    }

    /// Each line is written in its own row of the strip, light on the dark background.
    #[test]
    fn each_line_is_drawn_in_its_own_row() {
        let lines = ["first line".to_string(), "second line".to_string()];
        for px in [14, 25, 40] {
            let strip = draw(600, px, &lines);
            assert_eq!(strip.dimensions(), (600, strip_height(px)));
            let light_in = |rows: std::ops::Range<u32>| {
                rows.flat_map(|y| (0..strip.width()).map(move |x| (x, y)))
                    .filter(|&(x, y)| strip.get_pixel(x, y).0[0] > 128)
                    .count()
            };
            let row = line_height(px);
            assert!(light_in(0..row) > 20, "{px}");
            assert!(light_in(row..2 * row) > 20, "{px}");
        }
        let empty = draw(300, 14, &[String::new(), String::new()]);
        assert!(empty.pixels().all(|p| *p == BACKGROUND));
    }
}
