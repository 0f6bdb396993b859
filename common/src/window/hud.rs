//! The heads-up line: a strip under the picture, in large enough letters for a projector, and
//! the same words in the title bar. It says every switch as it is, what the last frame cost,
//! the exposure, and what the A/B view shows.

use image::{Rgb, RgbImage, imageops};

/// Pixels from one line of the strip to the next, at scale 1 (a label is about 26 high).
pub const LINE_HEIGHT: u32 = 28;
/// Lines in the strip.
pub const LINES: u32 = 2;
/// The strip's background: dark grey, so that it reads as the window's and not the picture's.
const BACKGROUND: Rgb<u8> = Rgb([24, 24, 24]);

/// What the heads-up line tells.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Hud {
    /// The switches as they are now ([`crate::switch::SwitchSet::describe`]).
    pub switches: String,
    pub show_acne: bool,
    /// A render for the switches as they are is running.
    pub rendering: bool,
    /// The frame shown: its time in seconds and millions of rays per second.
    pub cost: Option<(f64, f64)>,
    /// The frame shown is a preview: which ([`super::progressive::Pass::describe`]).
    pub preview: Option<String>,
    /// The camera as moved from the scene's, if it is ([`super::orbit::Orbit::describe`]).
    pub camera: Option<String>,
    /// Exposure in stops.
    pub exposure: i32,
    /// What the A/B view shows ([`super::compare::Composed::status`]).
    pub ab: String,
}

/// "exposure 0", "exposure +1 stop", "exposure -2 stops".
pub fn exposure_words(stops: i32) -> String {
    match stops {
        0 => "exposure 0".to_string(),
        1 | -1 => format!("exposure {stops:+} stop"),
        _ => format!("exposure {stops:+} stops"),
    }
}

impl Hud {
    /// The two lines: the switches, then the frame, the exposure and the A/B view.
    ///
    /// ```text
    /// [reflections on, acne shown] rendering...
    /// 12 ms, 31.5 Mrays/s | preview 1 spp | exposure +1 stop | A/B: split A|B at x 80
    /// ```
    pub fn lines(&self) -> [String; 2] {
        let first = format!(
            "[{}{}]{}",
            self.switches,
            if self.show_acne { ", acne shown" } else { "" },
            if self.rendering { " rendering..." } else { "" }
        );
        let mut parts = Vec::new();
        match self.cost {
            Some((seconds, mrays)) => {
                parts.push(format!("{:.0} ms, {mrays:.1} Mrays/s", seconds * 1e3))
            }
            None => parts.push("no frame yet".to_string()),
        }
        parts.extend(self.preview.clone());
        parts.extend(self.camera.clone());
        parts.push(exposure_words(self.exposure));
        parts.push(self.ab.clone());
        [first, parts.join(" | ")]
    }
}

/// How many times larger than the labels' own 16 pixels the strip is drawn: twice in a window
/// 1280 pixels wide or more, where a projector would make one pixel small.
pub fn scale(width: u32) -> u32 {
    if width >= 1280 { 2 } else { 1 }
}

/// The strip's height under a picture `width` wide.
pub fn strip_height(width: u32) -> u32 {
    LINES * LINE_HEIGHT * scale(width)
}

/// The strip under a picture `width` wide, holding `lines` (cut off where the window ends).
pub fn draw(width: u32, lines: &[String]) -> RgbImage {
    let scale = scale(width);
    let small_width = width.div_ceil(scale).max(1);
    let mut small = RgbImage::from_pixel(small_width, LINES * LINE_HEIGHT, BACKGROUND);
    for (i, line) in lines.iter().take(LINES as usize).enumerate() {
        crate::chart::label(&mut small, line, 0, i as u32 * LINE_HEIGHT + 1);
    }
    if scale == 1 {
        return small;
    }
    let big = imageops::resize(
        &small,
        small_width * scale,
        LINES * LINE_HEIGHT * scale,
        imageops::FilterType::Nearest,
    );
    imageops::crop_imm(&big, 0, 0, width, strip_height(width)).to_image()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lines_say_switches_cost_exposure_and_the_a_b_view() {
        let hud = Hud {
            switches: "reflections on".into(),
            show_acne: true,
            rendering: true,
            cost: Some((0.0123, 31.54)),
            preview: Some("preview 1 spp".into()),
            camera: Some("camera turned 10 deg, raised 0 deg, zoom +0".into()),
            exposure: 1,
            ab: "A/B: split A|B at x 80".into(),
        };
        assert_eq!(
            hud.lines(),
            [
                "[reflections on, acne shown] rendering...".to_string(),
                "12 ms, 31.5 Mrays/s | preview 1 spp | camera turned 10 deg, raised 0 deg, \
                 zoom +0 | exposure +1 stop | A/B: split A|B at x 80"
                    .to_string()
            ]
        );
        let quiet = Hud {
            switches: "tir off".into(),
            ab: "A/B: Space freezes this frame as A".into(),
            ..Hud::default()
        };
        assert_eq!(
            quiet.lines(),
            [
                "[tir off]".to_string(),
                "no frame yet | exposure 0 | A/B: Space freezes this frame as A".to_string()
            ]
        );
    }

    #[test]
    fn exposure_is_said_in_stops() {
        assert_eq!(exposure_words(0), "exposure 0");
        assert_eq!(exposure_words(1), "exposure +1 stop");
        assert_eq!(exposure_words(-1), "exposure -1 stop");
        assert_eq!(exposure_words(-3), "exposure -3 stops");
        assert_eq!(exposure_words(2), "exposure +2 stops");
    }

    /// Each line is written in its own row of the strip, light on the dark background; the
    /// strip is twice as large in a wide window.
    #[test]
    fn each_line_is_drawn_a_pixel_below_the_top_of_its_row() {
        let lines = ["Hq".to_string(), "Tg".to_string()];
        let mut expected = RgbImage::from_pixel(300, LINES * LINE_HEIGHT, BACKGROUND);
        crate::chart::label(&mut expected, &lines[0], 0, 1);
        crate::chart::label(&mut expected, &lines[1], 0, LINE_HEIGHT + 1);
        assert!(draw(300, &lines) == expected);
    }

    #[test]
    fn the_strip_holds_its_lines_at_a_size_for_the_window() {
        let lines = ["first line".to_string(), "second line".to_string()];
        let strip = draw(300, &lines);
        assert_eq!(strip.dimensions(), (300, strip_height(300)));
        assert_eq!(strip_height(300), 2 * LINE_HEIGHT);
        let light_in = |image: &RgbImage, rows: std::ops::Range<u32>| {
            rows.flat_map(|y| (0..image.width()).map(move |x| (x, y)))
                .filter(|&(x, y)| image.get_pixel(x, y).0[0] > 128)
                .count()
        };
        assert!(light_in(&strip, 0..LINE_HEIGHT) > 20);
        assert!(light_in(&strip, LINE_HEIGHT..2 * LINE_HEIGHT) > 20);
        let empty = draw(300, &[String::new(), String::new()]);
        assert_eq!(light_in(&empty, 0..2 * LINE_HEIGHT), 0);
        let wide = draw(1920, &lines);
        assert_eq!(wide.dimensions(), (1920, 4 * LINE_HEIGHT));
        assert!(light_in(&wide, 0..2 * LINE_HEIGHT) > 4 * light_in(&strip, 0..LINE_HEIGHT) - 40);
    }
}
