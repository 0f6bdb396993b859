//! Words in the window, sized for the back of a room, and where the picture goes.
//!
//! The rule: a capital letter is at least [`CAP_SHARE`] (2.5 %) of the window's height tall,
//! times `--ui-scale`, and never under [`MIN_PX`]. Every text the window draws (the heads-up
//! strip, the split's labels, the heat-map's legend, the help and a click's tree) takes its
//! size from [`text_px`], so it grows with the window when it is resized or zoomed.

use image::{Rgb, RgbImage, imageops};

/// The least share of the window's height a capital letter takes.
pub const CAP_SHARE: f32 = 0.025;

/// A capital letter's height in pixels per pixel of font size, as plotters draws DejaVu Sans
/// (measured by the tests: "H" at 40 is 20 pixels high; "Hgjy" 26 from top to bottom).
pub const CAP_PER_PX: f32 = 0.5;

/// The smallest font size drawn (capitals 10 pixels high): below it no one reads a letter,
/// whatever the window's size.
pub const MIN_PX: u32 = 20;

/// How many times its font size a line of the strip is high: the letters take two thirds of
/// it, descenders included.
const LINE_PER_PX: f32 = 1.0;

/// The font size for a window `window_height` pixels high: a capital letter at least
/// [`CAP_SHARE`] of the height, times `ui_scale`, and at least [`MIN_PX`].
pub fn text_px(window_height: u32, ui_scale: f32) -> u32 {
    let px = (CAP_SHARE * window_height as f32 / CAP_PER_PX).ceil() * ui_scale;
    (px.ceil() as u32).max(MIN_PX)
}

/// The height of one line of the strip in letters of `px`. (While [`LINE_PER_PX`] is 1,
/// dividing by it is multiplying: that mutant is equivalent.)
pub fn line_height(px: u32) -> u32 {
    (px as f32 * LINE_PER_PX).ceil() as u32
}

/// Where things go in a window of `window` pixels showing a picture of `picture` pixels: the
/// strip of [`super::hud::LINES`] lines along the bottom, the picture above it, scaled to fit
/// and centred (nearest neighbour, so a pixel stays a pixel).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    pub window: (u32, u32),
    /// The font size everything is written in.
    pub px: u32,
    /// The picture's place in the window: left, top, width, height.
    pub picture: (u32, u32, u32, u32),
    /// The picture's own size (the render's).
    pub source: (u32, u32),
}

impl Layout {
    /// The layout of a window `window` (width, height) big.
    pub fn new(window: (u32, u32), source: (u32, u32), ui_scale: f32) -> Layout {
        let (width, height) = (window.0.max(1), window.1.max(1));
        let px = text_px(height, ui_scale);
        let strip = strip_height(px).min(height.saturating_sub(1));
        let room = (width, height - strip);
        let (sw, sh) = (source.0.max(1), source.1.max(1));
        // The largest size of the picture's shape within the room.
        let scale = (room.0 as f64 / sw as f64).min(room.1 as f64 / sh as f64);
        let (pw, ph) = (
            ((sw as f64 * scale).round() as u32).clamp(1, room.0.max(1)),
            ((sh as f64 * scale).round() as u32).clamp(1, room.1.max(1)),
        );
        Layout {
            window: (width, height),
            px,
            picture: ((room.0 - pw) / 2, (room.1 - ph) / 2, pw, ph),
            source: (sw, sh),
        }
    }

    /// The layout a window opens with: the picture at its own size, the strip under it.
    pub fn opening(source: (u32, u32), ui_scale: f32) -> Layout {
        // The strip's size depends on the window's height, which includes the strip: a few
        // rounds settle it (each round can only grow it, and by less each time).
        let mut height = source.1;
        for _ in 0..8 {
            let next = source.1 + strip_height(text_px(height, ui_scale));
            if next == height {
                break;
            }
            height = next;
        }
        Layout::new((source.0, height), source, ui_scale)
    }

    /// The strip's top row.
    pub fn strip_top(&self) -> u32 {
        self.window.1 - strip_height(self.px).min(self.window.1.saturating_sub(1))
    }

    /// The picture's pixel under window point `(x, y)`, or `None` off the picture.
    pub fn to_picture(&self, (x, y): (f32, f32)) -> Option<(f32, f32)> {
        let (left, top, w, h) = self.picture;
        let (u, v) = (x - left as f32, y - top as f32);
        if u < 0.0 || v < 0.0 || u >= w as f32 || v >= h as f32 {
            return None;
        }
        Some((
            u * self.source.0 as f32 / w as f32,
            v * self.source.1 as f32 / h as f32,
        ))
    }

    /// `picture` (at the source's size) scaled into its place: nearest neighbour.
    pub fn scale(&self, picture: &RgbImage) -> RgbImage {
        let (_, _, w, h) = self.picture;
        if picture.dimensions() == (w, h) {
            return picture.clone();
        }
        imageops::resize(picture, w, h, imageops::FilterType::Nearest)
    }
}

/// The strip's height in letters of `px`.
pub fn strip_height(px: u32) -> u32 {
    super::hud::LINES * line_height(px)
}

/// The width `text` takes in letters of `px`.
pub fn width_of(text: &str, px: u32) -> u32 {
    crate::chart::text_box(text, px).0
}

/// `parts` joined by " | ", as many from the first as fit in `width` pixels in letters of
/// `px`; a first part too long alone is cut and ends in "...". Nothing is cut mid-part after
/// the first: a part that does not fit is left out whole, with the ones after it.
pub fn fit(parts: &[String], width: u32, px: u32) -> String {
    let mut line = String::new();
    for part in parts.iter().filter(|p| !p.is_empty()) {
        let longer = if line.is_empty() {
            part.clone()
        } else {
            format!("{line} | {part}")
        };
        if width_of(&longer, px) <= width {
            line = longer;
        } else if line.is_empty() {
            return cut(part, width, px);
        } else {
            break;
        }
    }
    line
}

/// `text` cut to fit `width` with "..." at its end (whole when it fits).
pub fn cut(text: &str, width: u32, px: u32) -> String {
    if width_of(text, px) <= width {
        return text.to_string();
    }
    let chars: Vec<char> = text.chars().collect();
    let (mut low, mut high) = (0, chars.len());
    // The longest start that fits with its "...": by halving, as widths grow with length.
    while low < high {
        let mid = (low + high).div_ceil(2);
        let candidate: String = chars[..mid].iter().collect::<String>() + "...";
        if width_of(&candidate, px) <= width {
            low = mid;
        } else {
            high = mid - 1;
        }
    }
    chars[..low].iter().collect::<String>() + "..."
}

/// Draws `lines` in a dark panel with its top left corner at `(x, y)` of `image`, one a line
/// in letters of `px` (the help, a click's tree).
pub fn panel(image: &mut RgbImage, lines: &[String], x: u32, y: u32, px: u32) {
    let line = line_height(px);
    let width = lines.iter().map(|l| width_of(l, px)).max().unwrap_or(0) + px;
    let height = lines.len() as u32 * line + px / 2;
    let (iw, ih) = image.dimensions();
    for py in y..(y + height).min(ih) {
        for px_ in x..(x + width).min(iw) {
            let p = image.get_pixel_mut(px_, py);
            // Darkened to a fifth: the picture shows through, the words read over it.
            *p = Rgb(p.0.map(|c| c / 5));
        }
    }
    for (i, text) in lines.iter().enumerate() {
        let top = y + i as u32 * line;
        if top + line > ih {
            break;
        }
        draw_text(image, text, x + px / 2, top + px / 4, px);
    }
}

/// `text` in white letters of `px` with its top left at `(x, y)`, no box.
pub fn draw_text(image: &mut RgbImage, text: &str, x: u32, y: u32, px: u32) {
    crate::chart::plain_text(image, text, x, y, px);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rows holding a light pixel: the height of what was drawn.
    fn lit_rows(image: &RgbImage) -> u32 {
        let rows: Vec<u32> = (0..image.height())
            .filter(|&y| (0..image.width()).any(|x| image.get_pixel(x, y).0[0] > 128))
            .collect();
        match (rows.first(), rows.last()) {
            (Some(first), Some(last)) => last - first + 1,
            _ => 0,
        }
    }

    /// A capital letter drawn at the size for a window is at least 2.5 % of its height, at
    /// every height from a laptop's to a projector's, and `--ui-scale` scales it.
    #[test]
    fn a_capital_is_at_least_its_share_of_the_window() {
        for height in [90, 360, 540, 720, 1000, 1080, 2160] {
            let px = text_px(height, 1.0);
            let mut image = RgbImage::new(4 * px, 2 * px);
            draw_text(&mut image, "H", 0, 0, px);
            let cap = lit_rows(&image);
            assert!(
                cap as f32 >= CAP_SHARE * height as f32,
                "{height} high: cap {cap} at {px} px"
            );
            // Not needlessly larger: within a pixel or two of the rule, or the floor.
            assert!(
                px == MIN_PX || (cap as f32) <= CAP_SHARE * height as f32 + 2.0,
                "{height} high: cap {cap} at {px} px"
            );
        }
        assert_eq!(text_px(1080, 2.0), 2 * text_px(1080, 1.0));
        assert_eq!(text_px(10, 1.0), MIN_PX);
    }

    #[test]
    fn the_opening_window_holds_the_picture_at_its_size_and_the_strip_under_it() {
        for (w, h) in [(160, 90), (960, 540), (1920, 1080)] {
            let layout = Layout::opening((w, h), 1.0);
            assert_eq!(layout.picture, (0, 0, w, h));
            assert_eq!(layout.window, (w, h + strip_height(layout.px)));
            assert_eq!(layout.px, text_px(layout.window.1, 1.0), "sized for itself");
            assert_eq!(layout.strip_top(), h);
        }
    }

    /// A window resized larger scales the picture to fit, centred, in its own shape; points
    /// on it map back to the picture's pixels.
    #[test]
    fn a_resized_window_scales_the_picture_and_maps_the_mouse_back() {
        let layout = Layout::new((1920, 1200), (960, 540), 1.0);
        let (left, top, w, h) = layout.picture;
        assert_eq!(w, 1920);
        assert_eq!(h, 1080);
        assert_eq!(left, 0);
        assert_eq!(top, (1200 - strip_height(layout.px) - 1080) / 2);
        assert_eq!(
            layout.to_picture((101.0, top as f32 + 51.0)),
            Some((50.5, 25.5))
        );
        assert_eq!(layout.to_picture((10.0, top as f32 - 1.0)), None);
        assert_eq!(layout.to_picture((10.0, (top + h) as f32)), None);
        // Offset both ways: a wider window centres the picture sideways, a taller one down.
        let wide = Layout::new((2000, 1200), (960, 540), 1.0);
        assert_eq!(wide.picture, (40, 0, 1920, 1080));
        assert_eq!(
            wide.to_picture((40.0, 0.0)),
            Some((0.0, 0.0)),
            "its first pixel"
        );
        assert_eq!(wide.to_picture((39.9, 10.0)), None, "left of it");
        assert_eq!(wide.to_picture((1960.0, 10.0)), None, "right of it");
        assert_eq!(wide.to_picture((1959.0, 1079.0)), Some((959.5, 539.5)));
        let low = Layout::new((1920, 1400), (960, 540), 1.0);
        let (_, top, _, h) = low.picture;
        assert!(top > 0);
        assert_eq!(low.to_picture((0.0, top as f32)), Some((0.0, 0.0)));
        assert_eq!(low.to_picture((0.0, top as f32 - 0.5)), None);
        assert_eq!(low.to_picture((0.0, (top + h) as f32)), None);
        let tall = Layout::new((400, 1000), (960, 540), 1.0);
        assert_eq!(tall.picture.2, 400, "as wide as the window");
        assert_eq!(tall.picture.0, 0);
        let picture = RgbImage::from_pixel(960, 540, Rgb([9, 8, 7]));
        assert_eq!(layout.scale(&picture).dimensions(), (1920, 1080));
    }

    #[test]
    fn parts_fit_whole_or_not_at_all_and_a_long_first_part_is_cut() {
        let px = 16;
        let parts: Vec<String> = ["max-depth 2", "12 ms", "exposure 0"]
            .map(String::from)
            .to_vec();
        let all = "max-depth 2 | 12 ms | exposure 0";
        assert_eq!(fit(&parts, width_of(all, px), px), all);
        assert_eq!(
            fit(&parts, width_of(all, px) - 1, px),
            "max-depth 2 | 12 ms"
        );
        let cut_first = fit(&parts, width_of("max-depth", px), px);
        assert!(
            cut_first.ends_with("...") && cut_first.len() < 12,
            "{cut_first}"
        );
        assert!(width_of(&cut_first, px) <= width_of("max-depth", px));
        assert_eq!(cut("short", 1000, px), "short");
        assert_eq!(cut("short", 0, px), "...");
    }

    /// The panel's box: as wide as its widest line and a letter, as high as its lines and
    /// half a letter; each line half a letter in and a quarter down; clipped at the picture's
    /// edge, and a line that would cross the bottom left out.
    #[test]
    fn a_panel_is_its_lines_with_a_margin_round_them() {
        let grey = Rgb([200, 200, 200]);
        let lines = ["ab".to_string(), "abcd".to_string()];
        let mut image = RgbImage::from_pixel(300, 120, grey);
        panel(&mut image, &lines, 10, 20, 16);
        let mut expected = RgbImage::from_pixel(300, 120, grey);
        let (w, h) = (width_of("abcd", 16) + 16, 2 * 16 + 8);
        for y in 20..20 + h {
            for x in 10..10 + w {
                expected.put_pixel(x, y, Rgb([40, 40, 40]));
            }
        }
        draw_text(&mut expected, "ab", 18, 24, 16);
        draw_text(&mut expected, "abcd", 18, 40, 16);
        assert!(image == expected, "the panel's box and lines");
        // At the bottom: the box is clipped, and the line that would cross it is left out.
        let mut low = RgbImage::from_pixel(300, 50, grey);
        panel(&mut low, &lines, 10, 20, 16);
        let mut expected = RgbImage::from_pixel(300, 50, grey);
        for y in 20..50 {
            for x in 10..10 + w {
                expected.put_pixel(x, y, Rgb([40, 40, 40]));
            }
        }
        draw_text(&mut expected, "ab", 18, 24, 16);
        assert!(low == expected, "clipped at the bottom");
        let mut exact = RgbImage::from_pixel(300, 52, grey);
        panel(&mut exact, &lines, 10, 20, 16);
        assert_ne!(
            exact.get_pixel(18 + 2, 40 + 8).0,
            [40; 3],
            "the second line just fits"
        );
    }

    #[test]
    fn a_panel_darkens_what_is_under_it_and_writes_each_line() {
        let mut image = RgbImage::from_pixel(300, 120, Rgb([200, 200, 200]));
        let lines = ["first".to_string(), "second".to_string()];
        panel(&mut image, &lines, 10, 10, 16);
        assert_eq!(image.get_pixel(12, 12).0, [40, 40, 40], "darkened");
        assert_eq!(image.get_pixel(250, 100).0, [200; 3], "outside");
        let row_lit = |y0: u32| {
            (y0..y0 + line_height(16)).any(|y| (10..200).any(|x| image.get_pixel(x, y).0[0] > 128))
        };
        assert!(row_lit(10) && row_lit(10 + line_height(16)));
    }
}
