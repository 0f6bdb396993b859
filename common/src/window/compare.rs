//! A/B in the window: one frame frozen as A, the renders after it B, shown one or the other,
//! split at a divider, or as the heat-map of their difference.
//!
//! The heat-map and its measure are `--compare`'s own ([`crate::compare`]), so a slide and the
//! class see the same picture. Each side is labelled with what differs between A and B
//! ([`super::labels`]), in letters sized for the window ([`super::text`]).

use image::{Rgb, RgbImage, imageops};

use super::progressive::Pass;
use crate::chart::label_sized;
use crate::compare::{Shown, difference, heat_legend_words, heat_map, heat_scale};
use crate::image_io::to_rgb8_exposed;
use crate::render::Frame;

/// What the picture area shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// The latest render (also all there is before A is frozen).
    B,
    /// The frozen frame.
    A,
    /// A left of the divider, B right of it.
    Split,
    /// |A − B| as a heat-map.
    Heat,
}

/// A frame frozen as A, and which pass of its render it is.
pub struct Frozen {
    pub frame: Frame,
    /// A preview until its render's full frame arrives and takes its place.
    pub pass: Pass,
}

/// The A/B state of a window: the frozen frame, what is shown, where the divider stands.
pub struct Ab {
    pub a: Option<Frozen>,
    pub view: View,
    /// The first column of the split view's right half (B), in the picture's pixels.
    pub divider: u32,
}

/// Which frame a pixel of the picture comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    A,
    B,
    /// The heat-map: both.
    Both,
}

/// The picture the window shows, at the frames' size and without words ([`draw_words`] adds
/// them once the picture is scaled to the window), and what it is.
pub struct Composed {
    pub image: RgbImage,
    /// The view actually shown: B when there is no A, or an A of another size.
    pub view: View,
    /// Why the view asked for is not shown, when it is not.
    pub note: Option<String>,
    /// On the heat-map: the largest difference, when both frames are final (a preview's
    /// difference is the preview's, not the settings').
    pub heat_max: Option<HeatMax>,
}

/// The heat-map's largest difference, in the unit its colours show and in linear radiance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeatMax {
    /// Largest difference of any channel between the two PNGs, in 8-bit sRGB levels.
    pub levels: u8,
    /// Largest |A - B| of any channel, in linear radiance (`--compare`'s `max_abs`).
    pub linear: f64,
}

/// The divider's line, drawn over the two columns either side of it.
const DIVIDER_COLOR: Rgb<u8> = Rgb([255, 255, 255]);

impl Ab {
    /// No A yet, B shown, the divider in the middle of a picture `width` wide.
    pub fn new(width: u32) -> Self {
        Ab {
            a: None,
            view: View::B,
            divider: width / 2,
        }
    }

    /// Space: freezes `frame` (of pass `pass`) as A, or, when A is frozen already, lets it go.
    pub fn freeze_or_release(&mut self, frame: Option<(&Frame, Pass)>) {
        if self.a.take().is_none()
            && let Some((frame, pass)) = frame
        {
            self.a = Some(Frozen {
                frame: frame.clone(),
                pass,
            });
        }
        self.view = View::B;
    }

    /// Tab: A shown for B and back; from the split or the heat-map, A. False without an A.
    pub fn flip(&mut self) -> bool {
        self.set_view(if self.view == View::A {
            View::B
        } else {
            View::A
        })
    }

    /// V: the split view on, or off back to B. False without an A.
    pub fn toggle_split(&mut self) -> bool {
        self.set_view(if self.view == View::Split {
            View::B
        } else {
            View::Split
        })
    }

    /// M: the heat-map on, or off back to B. False without an A.
    pub fn toggle_heat(&mut self) -> bool {
        self.set_view(if self.view == View::Heat {
            View::B
        } else {
            View::Heat
        })
    }

    fn set_view(&mut self, view: View) -> bool {
        if self.a.is_none() {
            return false;
        }
        self.view = view;
        true
    }

    /// Moves the divider `by` pixels, kept within a picture `width` wide.
    pub fn move_divider(&mut self, by: i64, width: u32) {
        self.divider = (self.divider as i64 + by).clamp(0, width as i64) as u32;
    }

    /// Puts the divider at column `x` (a mouse drag), kept within a picture `width` wide.
    pub fn set_divider(&mut self, x: f32, width: u32) {
        self.divider = (x.max(0.0).round() as u32).min(width);
    }

    /// The view actually shown with `b`: B alone while there is no A, or an A of another size.
    pub fn effective_view(&self, b: &Frame) -> View {
        match &self.a {
            Some(a) if (a.frame.width, a.frame.height) == (b.width, b.height) => self.view,
            _ => View::B,
        }
    }

    /// Which frame column `x` of the picture shows, with `b` the latest render.
    pub fn source_at(&self, b: &Frame, x: u32) -> Source {
        match self.effective_view(b) {
            View::B => Source::B,
            View::A => Source::A,
            View::Split if x < self.divider => Source::A,
            View::Split => Source::B,
            View::Heat => Source::Both,
        }
    }

    /// The picture to show with `b` the latest render (`b_final`: its full frame, not a
    /// preview), at `stops` of exposure, acne in magenta or not. The heat-map compares the
    /// frames as their PNGs show them (no exposure, no acne), as `--compare` does, so its
    /// colours keep their meaning.
    pub fn compose(&self, b: &Frame, b_final: bool, stops: i32, show_acne: bool) -> Composed {
        let shown = |frame: &Frame| to_rgb8_exposed(frame, show_acne, stops);
        let plain = |image, note| Composed {
            image,
            view: View::B,
            note,
            heat_max: None,
        };
        let Some(a) = &self.a else {
            return plain(shown(b), None);
        };
        let view = self.effective_view(b);
        if view != self.view {
            let note = format!(
                "A is {}x{}, this frame {}x{}: showing B",
                a.frame.width, a.frame.height, b.width, b.height
            );
            return plain(shown(b), Some(note));
        }
        let (image, heat_max) = match view {
            View::B => (shown(b), None),
            View::A => (shown(&a.frame), None),
            View::Split => (split(&shown(&a.frame), &shown(b), self.divider), None),
            View::Heat => {
                let (a_shown, b_shown) = (Shown::new(&a.frame), Shown::new(b));
                let both_final = b_final && a.pass == Pass::Full;
                let max = both_final.then(|| {
                    let measured = difference(&a_shown, &b_shown, "", "");
                    HeatMax {
                        levels: measured.max_levels,
                        linear: measured.max_abs,
                    }
                });
                (heat_map(&a_shown, &b_shown), max)
            }
        };
        Composed {
            image,
            view,
            note: None,
            heat_max,
        }
    }
}

/// A left of column `divider`, B from it on, and a white line either side of the divider.
pub fn split(a: &RgbImage, b: &RgbImage, divider: u32) -> RgbImage {
    let (width, height) = a.dimensions();
    let divider = divider.min(width);
    let mut out = b.clone();
    let left = imageops::crop_imm(a, 0, 0, divider, height).to_image();
    imageops::replace(&mut out, &left, 0, 0);
    for x in [divider.wrapping_sub(1), divider] {
        if x < width {
            for y in 0..height {
                out.put_pixel(x, y, DIVIDER_COLOR);
            }
        }
    }
    out
}

/// What the words on the picture say: each side's label ("A: tir on"), and on the heat-map
/// its largest difference.
pub struct Words<'a> {
    pub a: &'a str,
    pub b: &'a str,
    pub heat_max: Option<HeatMax>,
}

/// The margin of the words from the picture's edges, in letters of `px`.
fn margin(px: u32) -> u32 {
    (px / 3).max(4)
}

/// Writes on `image` (the picture as scaled to the window, `divider` its column) the words
/// of `view` in letters of `px`: each side's label in its own top left corner (the split's
/// never runs into the other half), or the heat-map's legend.
pub fn draw_words(image: &mut RgbImage, view: View, divider: u32, words: &Words, px: u32) {
    let m = margin(px);
    match view {
        View::B | View::A => {
            let label = if view == View::A { words.a } else { words.b };
            label_sized(image, label, m, m, px);
        }
        View::Split => {
            let (width, height) = image.dimensions();
            let divider = divider.min(width);
            let mut left = imageops::crop_imm(image, 0, 0, divider, height).to_image();
            label_sized(&mut left, words.a, m, m, px);
            // (`crop_imm` clips to the image, so `width + divider` would crop the same: an
            // equivalent mutant.)
            let right = imageops::crop_imm(image, divider, 0, width - divider, height);
            let mut right = right.to_image();
            label_sized(&mut right, words.b, m, m, px);
            imageops::replace(image, &left, 0, 0);
            imageops::replace(image, &right, divider as i64, 0);
        }
        View::Heat => draw_heat_legend(image, words, px),
    }
}

/// The words of the heat-map: its largest difference in the unit its colours show (8-bit
/// sRGB levels apart), or, while a side is a preview, that side's label (how far its full
/// frame has come) and no maximum; under them its colour scale from 0 to 255 levels, in the
/// top left corner. (What it compares, and the difference in linear radiance, are in the
/// strip.)
fn draw_heat_legend(image: &mut RgbImage, words: &Words, px: u32) {
    let m = margin(px);
    let mut y = m;
    match words.heat_max {
        // `--compare`'s own words.
        Some(max) => y += label_sized(image, &heat_legend_words(max.levels), m, y, px).1,
        None => {
            // Which side is not final yet, and how far it has come.
            y += label_sized(image, "|A-B|: no max until both are final", m, y, px).1;
            for side in [words.a, words.b]
                .into_iter()
                .filter(|w| w.contains("preview"))
            {
                y += label_sized(image, side, m, y, px).1;
            }
        }
    }
    let width = image.width().saturating_sub(2 * m).min(8 * px);
    let bar = (px / 2).max(6);
    if width == 0 || image.height() < y + m + bar {
        return;
    }
    let scale = heat_scale(width, bar);
    imageops::replace(image, &scale, m as i64, (y + m / 2) as i64);
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// A frame `width` x 50 of one grey.
    fn grey(width: u32, value: f32) -> Frame {
        Frame {
            width,
            height: 50,
            ..Frame::row(vec![Vec3::splat(value); width as usize * 50])
        }
    }

    fn frozen(ab: &mut Ab, frame: &Frame) {
        ab.freeze_or_release(Some((frame, Pass::Full)));
    }

    #[test]
    fn without_a_only_b_is_shown_and_the_views_refuse() {
        let mut ab = Ab::new(200);
        assert!(!ab.flip() && !ab.toggle_split() && !ab.toggle_heat());
        let b = grey(200, 0.5);
        let composed = ab.compose(&b, true, 0, false);
        assert_eq!(composed.image, to_rgb8_exposed(&b, false, 0));
        assert_eq!((composed.view, composed.note), (View::B, None));
        assert_eq!(ab.source_at(&b, 0), Source::B);
    }

    #[test]
    fn flip_shows_a_then_b_again() {
        let (a, b) = (grey(200, 0.2), grey(200, 0.6));
        let mut ab = Ab::new(200);
        frozen(&mut ab, &a);
        let shows = |ab: &Ab| ab.compose(&b, true, 0, false);
        assert_eq!(shows(&ab).image, to_rgb8_exposed(&b, false, 0), "B first");
        assert_eq!(shows(&ab).view, View::B);
        assert!(ab.flip());
        assert_eq!(shows(&ab).image, to_rgb8_exposed(&a, false, 0));
        assert_eq!(shows(&ab).view, View::A);
        assert_eq!(ab.source_at(&b, 10), Source::A);
        assert!(ab.flip());
        assert_eq!(shows(&ab).image, to_rgb8_exposed(&b, false, 0));
        // Space again lets A go: B alone.
        ab.freeze_or_release(None);
        assert!(ab.a.is_none() && ab.view == View::B);
    }

    #[test]
    fn exposure_applies_to_a_and_b_alike() {
        let (a, b) = (grey(200, 0.1), grey(200, 0.3));
        let mut ab = Ab::new(200);
        frozen(&mut ab, &a);
        ab.flip();
        assert_eq!(
            ab.compose(&b, true, 1, false).image,
            to_rgb8_exposed(&a, false, 1)
        );
        assert_eq!(
            ab.compose(&b, true, 1, false).image.get_pixel(0, 0).0,
            crate::image_io::display_color(Vec3::splat(0.2))
        );
    }

    /// Left of the divider A's pixels, right of it B's, outside the line.
    #[test]
    fn a_divider_at_either_edge_shows_one_whole_picture_and_its_line() {
        let a = RgbImage::from_pixel(300, 50, Rgb([0; 3]));
        let b = RgbImage::from_pixel(300, 50, Rgb([255; 3]));
        let all_a = split(&a, &b, 300);
        let all_b = split(&a, &b, 0);
        for y in 0..50 {
            assert_eq!(all_a.get_pixel(299, y).0, DIVIDER_COLOR.0, "the line");
            assert_eq!(all_a.get_pixel(200, y).0, [0; 3], "A to the right edge");
            assert_eq!(all_b.get_pixel(0, y).0, DIVIDER_COLOR.0, "the line");
            assert_eq!(all_b.get_pixel(100, y).0, [255; 3], "B from the left edge");
        }
        assert_eq!(split(&a, &b, 1000), all_a, "past the edge is the edge");
    }

    #[test]
    fn the_heat_legend_has_its_scale_only_where_it_fits_under_the_words() {
        let words = Words {
            a: "A: on",
            b: "B: off",
            heat_max: None,
        };
        let (px, m) = (16, margin(16));
        let width = 8 * px;
        let scale = heat_scale(width, 1);
        // The rows that hold the colour scale, pixel for pixel.
        let scale_rows = |image: &RgbImage| {
            (0..image.height())
                .filter(|&y| (0..width).all(|x| image.get_pixel(m + x, y) == scale.get_pixel(x, 0)))
                .count() as u32
        };
        let mut tall = RgbImage::new(300, 200);
        draw_words(&mut tall, View::Heat, 0, &words, px);
        assert_eq!(scale_rows(&tall), (px / 2).max(6));
        let mut short = RgbImage::new(300, 35);
        draw_words(&mut short, View::Heat, 0, &words, px);
        assert_eq!(
            scale_rows(&short),
            0,
            "no room for the scale under the words"
        );
        // Too narrow for any scale: the words alone, and nothing drawn past the picture.
        let mut narrow = RgbImage::new(2 * m, 200);
        draw_words(&mut narrow, View::Heat, 0, &words, px);
        assert!((100..200).all(|y| narrow.get_pixel(m, y).0 == [0; 3]));
    }

    /// With a maximum, the legend is its line, then the scale: 8 letters wide, half a letter
    /// high, half a margin under the words; drawn only where the picture holds it whole, to
    /// the row.
    #[test]
    fn the_heat_legend_puts_its_scale_just_under_its_words() {
        let px = 20;
        let m = margin(px);
        let words = Words {
            a: "A: on",
            b: "B: off",
            heat_max: Some(HeatMax {
                levels: 87,
                linear: 0.3,
            }),
        };
        let line = heat_legend_words(87);
        let (_, h) = label_sized(&mut RgbImage::new(400, 100), &line, 0, 0, px);
        let (top, bar) = (m + h + m / 2, (px / 2).max(6));
        let needed = m + h + m + bar;
        let mut image = RgbImage::new(400, needed);
        draw_words(&mut image, View::Heat, 0, &words, px);
        let scale = heat_scale(8 * px, bar);
        let mut expected = RgbImage::new(400, needed);
        label_sized(&mut expected, &line, m, m, px);
        imageops::replace(&mut expected, &scale, m as i64, top as i64);
        assert!(image == expected, "the words, then the scale at row {top}");
        let mut short = RgbImage::new(400, needed - 1);
        draw_words(&mut short, View::Heat, 0, &words, px);
        let mut words_only = RgbImage::new(400, needed - 1);
        label_sized(&mut words_only, &line, m, m, px);
        assert!(short == words_only, "a row short: no scale");
    }

    /// While a side is a preview, the legend names it (with how far it has come) under its
    /// first line, and the scale comes after: no maximum is drawn.
    #[test]
    fn the_heat_legend_names_a_side_still_a_preview() {
        let (px, m) = (16, margin(16));
        let scale = heat_scale(8 * px, 1);
        let first_scale_row = |words: &Words| {
            let mut image = RgbImage::new(400, 200);
            draw_words(&mut image, View::Heat, 0, words, px);
            (0..200)
                .find(|&y| (0..8 * px).all(|x| image.get_pixel(m + x, y) == scale.get_pixel(x, 0)))
        };
        let final_words = Words {
            a: "A: on",
            b: "B: off",
            heat_max: None,
        };
        let preview = Words {
            b: "B: off (preview 1 spp, full frame 37 %)",
            ..final_words
        };
        let (one, two) = (first_scale_row(&final_words), first_scale_row(&preview));
        let line = label_sized(&mut RgbImage::new(400, 100), "B: off (preview", 0, 0, px).1;
        assert_eq!(one, Some(m + line + m / 2), "under the one line");
        assert_eq!(two, one.map(|y| y + line), "one line more: {one:?} {two:?}");
    }

    #[test]
    fn the_split_shows_a_left_and_b_right_each_labelled() {
        let (a, b) = (grey(300, 0.0), grey(300, 1.0));
        let mut ab = Ab::new(300);
        frozen(&mut ab, &a);
        assert!(ab.toggle_split());
        ab.move_divider(-50, 300);
        assert_eq!(ab.divider, 100);
        let composed = ab.compose(&b, true, 0, false);
        assert_eq!(composed.view, View::Split);
        let mut image = composed.image;
        let (black, white) = ([0u8; 3], [255u8; 3]);
        for y in 0..50 {
            assert!((0..98).all(|x| image.get_pixel(x, y).0 == black), "row {y}");
            assert!(
                (102..300).all(|x| image.get_pixel(x, y).0 == white),
                "row {y}"
            );
            assert_eq!(image.get_pixel(99, y).0, white, "the line, row {y}");
            assert_eq!(image.get_pixel(100, y).0, white, "the line, row {y}");
        }
        let words = Words {
            a: "A: on",
            b: "B: off",
            heat_max: None,
        };
        draw_words(&mut image, View::Split, 100, &words, 16);
        // A's label (light on black) is in the left half; B's (dark box on white) in the right.
        let light = (6..98).any(|x| image.get_pixel(x, 12).0[0] > 128);
        let dark = (106..200).any(|x| image.get_pixel(x, 12).0[0] < 128);
        assert!(light && dark);
        assert!(
            (0..98).all(|x| image.get_pixel(x, 45).0 == black),
            "under the label"
        );
        assert_eq!(ab.source_at(&b, 99), Source::A);
        assert_eq!(ab.source_at(&b, 100), Source::B);
        ab.move_divider(1000, 300);
        assert_eq!(ab.divider, 300);
        ab.set_divider(-4.0, 300);
        assert_eq!(ab.divider, 0);
        ab.set_divider(40.4, 300);
        assert_eq!(ab.divider, 40);
        assert!(ab.toggle_split());
        assert_eq!(ab.view, View::B);
    }

    /// The heat-map is `--compare`'s; its largest difference is given only when both frames
    /// are final, in levels and in linear radiance.
    #[test]
    fn the_heat_map_is_the_compare_heat_map_with_its_maximum_only_for_final_frames() {
        let a = grey(200, 0.2);
        let mut b = grey(200, 0.2);
        b.pixels[45 * 200 + 150] = Vec3::new(0.2, 0.5, 0.2);
        let mut ab = Ab::new(200);
        frozen(&mut ab, &a);
        assert!(ab.toggle_heat());
        let composed = ab.compose(&b, true, 3, true);
        let expected = heat_map(&Shown::new(&a), &Shown::new(&b));
        assert_eq!(composed.image, expected);
        let max = composed.heat_max.expect("both final");
        assert!((max.linear - 0.3).abs() < 1e-6, "{max:?}");
        let levels = crate::image_io::display_color(Vec3::splat(0.5))[0]
            - crate::image_io::display_color(Vec3::splat(0.2))[0];
        assert_eq!(max.levels, levels);
        assert_ne!(composed.image.get_pixel(150, 45).0, [0, 0, 0], "hot");
        assert_eq!(ab.source_at(&b, 3), Source::Both);
        assert_eq!(
            ab.compose(&b, false, 0, false).heat_max,
            None,
            "B a preview"
        );
        ab.a.as_mut().unwrap().pass = Pass::OneSample;
        assert_eq!(ab.compose(&b, true, 0, false).heat_max, None, "A a preview");
    }

    #[test]
    fn an_a_of_another_size_is_kept_but_not_compared() {
        let mut ab = Ab::new(200);
        frozen(&mut ab, &grey(100, 0.2));
        ab.toggle_heat();
        let b = grey(200, 0.5);
        let composed = ab.compose(&b, true, 0, false);
        assert_eq!(composed.image, to_rgb8_exposed(&b, false, 0));
        let note = composed.note.unwrap_or_default();
        assert!(note.contains("100x50"), "{note}");
        assert_eq!(ab.source_at(&b, 3), Source::B);
    }

    /// A flip labels the picture with the side shown, in its top left corner.
    #[test]
    fn a_flip_labels_the_side_shown() {
        let words = Words {
            a: "A: tir on",
            b: "B: tir off",
            heat_max: None,
        };
        for (view, label) in [(View::A, words.a), (View::B, words.b)] {
            let mut image = RgbImage::from_pixel(300, 60, Rgb([255; 3]));
            draw_words(&mut image, view, 0, &words, 16);
            let mut expected = RgbImage::from_pixel(300, 60, Rgb([255; 3]));
            label_sized(&mut expected, label, margin(16), margin(16), 16);
            assert!(image == expected, "{view:?} is labelled {label:?}");
        }
    }
}
