//! A/B in the window: one frame frozen as A, the renders after it B, shown one or the other,
//! split at a divider, or as the heat-map of their difference.
//!
//! The heat-map and its measure are `--compare`'s own ([`crate::compare`]), and the labels
//! are its labels ([`crate::chart::label`]), so a slide and the class see the same picture.

use image::{Rgb, RgbImage, imageops};

use crate::compare::{Shown, difference, heat_map, heat_scale};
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

/// A frame frozen as A, with the switches it was rendered with.
pub struct Frozen {
    pub frame: Frame,
    /// The lesson's description of its switches ([`crate::switch::SwitchSet::describe`]).
    pub label: String,
}

/// The A/B state of a window: the frozen frame, what is shown, where the divider stands.
pub struct Ab {
    pub a: Option<Frozen>,
    pub view: View,
    /// The first column of the split view's right half (B).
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

/// The picture the window shows, and what the heads-up line says of it.
pub struct Composed {
    pub image: RgbImage,
    /// "A/B: showing B [..] | A frozen [..]", "split A|B", "|A-B| max 0.31".
    pub status: String,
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

    /// Space: freezes `frame` as A, or, when A is frozen already, lets it go.
    pub fn freeze_or_release(&mut self, frame: Option<&Frame>, label: &str) {
        if self.a.take().is_none()
            && let Some(frame) = frame
        {
            self.a = Some(Frozen {
                frame: frame.clone(),
                label: label.to_string(),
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
    fn effective_view(&self, b: &Frame) -> View {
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

    /// The picture to show with `b` the latest render (`b_label` its switches), at `stops` of
    /// exposure, acne in magenta or not. The heat-map compares the frames as their PNGs show
    /// them (no exposure, no acne), as `--compare` does, so its colours keep their meaning.
    pub fn compose(&self, b: &Frame, b_label: &str, stops: i32, show_acne: bool) -> Composed {
        let shown = |frame: &Frame| to_rgb8_exposed(frame, show_acne, stops);
        let Some(a) = &self.a else {
            return Composed {
                image: shown(b),
                status: "A/B: Space freezes this frame as A".to_string(),
            };
        };
        if self.effective_view(b) != self.view {
            return Composed {
                image: shown(b),
                status: format!(
                    "A/B: A is {}x{}, this frame {}x{}: showing B",
                    a.frame.width, a.frame.height, b.width, b.height
                ),
            };
        }
        match self.view {
            View::B => Composed {
                image: shown(b),
                status: format!("A/B: showing B [{b_label}] | A frozen [{}]", a.label),
            },
            View::A => Composed {
                image: shown(&a.frame),
                status: format!("A/B: showing A [{}] | B [{b_label}]", a.label),
            },
            View::Split => Composed {
                image: split(&shown(&a.frame), &shown(b), self.divider, &a.label, b_label),
                status: format!("A/B: split A|B at x {}", self.divider),
            },
            View::Heat => {
                let (a_shown, b_shown) = (Shown::new(&a.frame), Shown::new(b));
                let max = difference(&a_shown, &b_shown, &a.label, b_label).max_abs;
                let mut image = heat_map(&a_shown, &b_shown);
                draw_heat_legend(&mut image, max);
                Composed {
                    image,
                    status: format!("A/B: |A-B| max {max:.3}"),
                }
            }
        }
    }
}

/// A left of column `divider`, B from it on, each half labelled in its own top left corner
/// (a label never runs into the other half), and a white line either side of the divider.
pub fn split(a: &RgbImage, b: &RgbImage, divider: u32, a_label: &str, b_label: &str) -> RgbImage {
    let (width, height) = a.dimensions();
    let divider = divider.min(width);
    let mut out = b.clone();
    let mut left = imageops::crop_imm(a, 0, 0, divider, height).to_image();
    crate::chart::label(&mut left, &format!("A: {a_label}"), 6, 4);
    // (`crop_imm` clips to the image, so `width + divider` would crop the same: an
    // equivalent mutant.)
    let mut right = imageops::crop_imm(b, divider, 0, width - divider, height).to_image();
    crate::chart::label(&mut right, &format!("B: {b_label}"), 6, 4);
    imageops::replace(&mut out, &left, 0, 0);
    imageops::replace(&mut out, &right, divider as i64, 0);
    for x in [divider.wrapping_sub(1), divider] {
        if x < width {
            for y in 0..height {
                out.put_pixel(x, y, DIVIDER_COLOR);
            }
        }
    }
    out
}

/// The heat-map's label (its largest difference, in linear radiance; what its colours
/// measure) and, under it, its colour scale from 0 to 255 levels, in the top left corner.
fn draw_heat_legend(image: &mut RgbImage, max_abs: f64) {
    let words = format!("|A-B| max {max_abs:.3}; colours: 0 to 255 sRGB levels");
    crate::chart::label(image, &words, 6, 4);
    let width = image.width().saturating_sub(12).min(128);
    if width == 0 || image.height() < 40 {
        return;
    }
    let scale = heat_scale(width, 6);
    imageops::replace(image, &scale, 6, 30);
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

    #[test]
    fn without_a_only_b_is_shown_and_the_views_refuse() {
        let mut ab = Ab::new(200);
        assert!(!ab.flip() && !ab.toggle_split() && !ab.toggle_heat());
        let b = grey(200, 0.5);
        let composed = ab.compose(&b, "b", 0, false);
        assert_eq!(composed.image, to_rgb8_exposed(&b, false, 0));
        assert!(composed.status.contains("Space"), "{}", composed.status);
        assert_eq!(ab.source_at(&b, 0), Source::B);
    }

    #[test]
    fn flip_shows_a_then_b_again() {
        let (a, b) = (grey(200, 0.2), grey(200, 0.6));
        let mut ab = Ab::new(200);
        ab.freeze_or_release(Some(&a), "reflections on");
        let shows = |ab: &Ab| ab.compose(&b, "reflections off", 0, false);
        assert_eq!(shows(&ab).image, to_rgb8_exposed(&b, false, 0), "B first");
        assert_eq!(
            shows(&ab).status,
            "A/B: showing B [reflections off] | A frozen [reflections on]"
        );
        assert!(ab.flip());
        assert_eq!(shows(&ab).image, to_rgb8_exposed(&a, false, 0));
        assert!(
            shows(&ab)
                .status
                .starts_with("A/B: showing A [reflections on]")
        );
        assert_eq!(ab.source_at(&b, 10), Source::A);
        assert!(ab.flip());
        assert_eq!(shows(&ab).image, to_rgb8_exposed(&b, false, 0));
        // Space again lets A go: B alone.
        ab.freeze_or_release(None, "");
        assert!(ab.a.is_none() && ab.view == View::B);
    }

    #[test]
    fn exposure_applies_to_a_and_b_alike() {
        let (a, b) = (grey(200, 0.1), grey(200, 0.3));
        let mut ab = Ab::new(200);
        ab.freeze_or_release(Some(&a), "a");
        ab.flip();
        assert_eq!(
            ab.compose(&b, "b", 1, false).image,
            to_rgb8_exposed(&a, false, 1)
        );
        assert_eq!(
            ab.compose(&b, "b", 1, false).image.get_pixel(0, 0).0,
            crate::image_io::display_color(Vec3::splat(0.2))
        );
    }

    /// Left of the divider A's pixels, right of it B's, outside the line and the labels; each
    /// label stays in its half.
    #[test]
    fn a_divider_at_either_edge_shows_one_whole_picture_and_its_line() {
        let a = RgbImage::from_pixel(300, 50, Rgb([0; 3]));
        let b = RgbImage::from_pixel(300, 50, Rgb([255; 3]));
        let all_a = split(&a, &b, 300, "on", "off");
        let all_b = split(&a, &b, 0, "on", "off");
        for y in 32..50 {
            assert_eq!(
                all_a.get_pixel(299, y).0,
                DIVIDER_COLOR.0,
                "the line at the edge"
            );
            assert_eq!(all_a.get_pixel(200, y).0, [0; 3], "A to the right edge");
            assert_eq!(
                all_b.get_pixel(0, y).0,
                DIVIDER_COLOR.0,
                "the line at the edge"
            );
            assert_eq!(all_b.get_pixel(100, y).0, [255; 3], "B from the left edge");
        }
        assert_eq!(
            split(&a, &b, 1000, "on", "off"),
            all_a,
            "past the edge is the edge"
        );
    }

    #[test]
    fn the_heat_legend_has_its_scale_only_where_it_fits_under_the_words() {
        for (height, scaled) in [(39, false), (40, true), (60, true)] {
            let mut image = RgbImage::new(200, height);
            draw_heat_legend(&mut image, 0.5);
            let lit = (6..134).any(|x| image.get_pixel(x, 33).0 != [0; 3]);
            assert_eq!(lit, scaled, "{height} rows high");
        }
        let mut narrow = RgbImage::new(12, 60);
        draw_heat_legend(&mut narrow, 0.5);
        assert!(
            (0..12).all(|x| narrow.get_pixel(x, 33).0 == [0; 3]),
            "no room"
        );
    }

    #[test]
    fn the_split_shows_a_left_and_b_right_each_labelled() {
        let (a, b) = (grey(300, 0.0), grey(300, 1.0));
        let mut ab = Ab::new(300);
        ab.freeze_or_release(Some(&a), "on");
        assert!(ab.toggle_split());
        ab.move_divider(-50, 300);
        assert_eq!(ab.divider, 100);
        let image = ab.compose(&b, "off", 0, false).image;
        let (black, white) = ([0u8; 3], [255u8; 3]);
        for y in 32..50 {
            assert!((0..98).all(|x| image.get_pixel(x, y).0 == black), "row {y}");
            assert!(
                (102..300).all(|x| image.get_pixel(x, y).0 == white),
                "row {y}"
            );
        }
        for y in 0..50 {
            assert_eq!(image.get_pixel(99, y).0, white, "the line, row {y}");
            assert_eq!(image.get_pixel(100, y).0, white, "the line, row {y}");
        }
        // A's label (light on black) is in the left half; B's (dark box on white) in the right.
        let light = (6..98).any(|x| image.get_pixel(x, 12).0[0] > 128);
        let dark = (106..200).any(|x| image.get_pixel(x, 12).0[0] < 128);
        assert!(light && dark);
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

    /// The heat-map is `--compare`'s, below its legend; its status gives the largest
    /// difference in linear radiance.
    #[test]
    fn the_heat_map_is_the_compare_heat_map_with_its_scale() {
        let a = grey(200, 0.2);
        let mut b = grey(200, 0.2);
        b.pixels[45 * 200 + 150] = Vec3::new(0.2, 0.5, 0.2);
        let mut ab = Ab::new(200);
        ab.freeze_or_release(Some(&a), "a");
        assert!(ab.toggle_heat());
        let composed = ab.compose(&b, "b", 3, true);
        assert_eq!(composed.status, "A/B: |A-B| max 0.300");
        let expected = heat_map(&Shown::new(&a), &Shown::new(&b));
        for y in 40..50 {
            for x in 0..200 {
                assert_eq!(composed.image.get_pixel(x, y), expected.get_pixel(x, y));
            }
        }
        assert_ne!(composed.image.get_pixel(150, 45).0, [0, 0, 0], "hot");
        // The scale's hottest end is drawn.
        let hottest = heat_scale(128, 1);
        assert_eq!(
            composed.image.get_pixel(6 + 127, 32),
            hottest.get_pixel(127, 0)
        );
        assert_eq!(ab.source_at(&b, 3), Source::Both);
    }

    #[test]
    fn an_a_of_another_size_is_kept_but_not_compared() {
        let mut ab = Ab::new(200);
        ab.freeze_or_release(Some(&grey(100, 0.2)), "a");
        ab.toggle_heat();
        let b = grey(200, 0.5);
        let composed = ab.compose(&b, "b", 0, false);
        assert_eq!(composed.image, to_rgb8_exposed(&b, false, 0));
        assert!(composed.status.contains("100x50"), "{}", composed.status);
        assert_eq!(ab.source_at(&b, 3), Source::B);
    }
}
