//! `--compare "SWITCHES"`: the artifact on and off, side by side, for a slide.
//!
//! A is the render the command line describes; B the same with SWITCHES applied on top (a
//! switch given again takes its new value). One PNG holds A, B and the heat-map of their
//! difference ([`crate::snapshot::diff_image`]: black where equal, blue for a level or two,
//! through red to yellow), each labelled; one line of JSON on stdout measures it:
//!
//! ```text
//! {"a":"fresnel exact","b":"fresnel schlick","mean_abs":0.0011,"max_abs":0.41,"max_levels":97,"frac_differ":0.031}
//! ```
//!
//! `mean_abs` and `max_abs` are over every channel of every pixel, in linear radiance;
//! `max_levels` is the largest difference of any channel in the sRGB PNGs, in levels of 255,
//! which is what the heat-map's colours measure; `frac_differ` is the fraction of pixels more
//! than [`DIFFER_LEVELS`] of 255 apart in the sRGB PNG (the snapshot tests' measure).
//!
//! Under its label, the heat-map carries its legend ([`draw_heat_legend`]): a colour bar from
//! 0 to 255 levels, with a tick at `max_levels` and the number written above it, all in
//! levels, so that what a colour means and how far the pictures differ read on one scale.

use image::{Rgb, RgbImage, imageops};
use serde::Serialize;

use crate::chart::{label, label_size, text_size, write_text};
use crate::image_io::to_rgb8;
use crate::render::Frame;
use crate::snapshot::{compare, diff_image};

/// Pixels further apart than this many 8-bit levels, in some channel, count in `frac_differ`.
pub const DIFFER_LEVELS: u8 = 2;

/// How two renders of the same size differ.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Difference {
    /// The switches of A and of B, as the lesson describes them.
    pub a: String,
    pub b: String,
    /// Mean |A − B| over every channel of every pixel, in linear radiance.
    pub mean_abs: f64,
    /// Largest |A − B| of any channel, in linear radiance.
    pub max_abs: f64,
    /// Largest |A − B| of any channel in the sRGB PNGs, in 8-bit levels (0 to 255): the
    /// unit of the heat-map's colours, and the number its legend states.
    pub max_levels: u8,
    /// Fraction of pixels more than [`DIFFER_LEVELS`] apart in the sRGB PNG.
    pub frac_differ: f64,
}

/// A frame as its PNG shows it, once for both the measure and the picture.
pub struct Shown<'a> {
    pub frame: &'a Frame,
    pub srgb: RgbImage,
}

impl<'a> Shown<'a> {
    pub fn new(frame: &'a Frame) -> Self {
        Shown {
            frame,
            srgb: to_rgb8(frame, false),
        }
    }
}

/// Measures how `b` differs from `a`, two frames of the same size.
pub fn difference(a: &Shown, b: &Shown, a_name: &str, b_name: &str) -> Difference {
    let (a_image, b_image) = (&a.srgb, &b.srgb);
    let (a, b) = (a.frame, b.frame);
    let (mut sum, mut max) = (0.0f64, 0.0f64);
    for (p, q) in a.pixels.iter().zip(&b.pixels) {
        let d = (*p - *q).abs();
        sum += d.element_sum() as f64;
        max = max.max(d.max_element() as f64);
    }
    let channels = (3 * a.pixels.len()).max(1) as f64;
    let pixels = a.pixels.len().max(1) as f64;
    // Frames of two sizes differ everywhere, by as much as can be said.
    let (differing, max_levels) = compare(a_image, b_image, DIFFER_LEVELS)
        .map_or((a.pixels.len(), u8::MAX), |c| {
            (c.differing_pixels, c.max_channel_diff)
        });
    Difference {
        a: a_name.to_string(),
        b: b_name.to_string(),
        mean_abs: sum / channels,
        max_abs: max,
        max_levels,
        frac_differ: differing as f64 / pixels,
    }
}

/// The heat-map of how `b` differs from `a` as their PNGs show them: black where equal, blue
/// for a level or two, through red to yellow ([`diff_image`]). `--compare` and the window's
/// |A − B| view both draw this one.
pub fn heat_map(a: &Shown, b: &Shown) -> RgbImage {
    diff_image(&b.srgb, &a.srgb)
}

/// The heat-map's colour scale, `width` pixels wide and `height` high: from a difference of 0
/// levels on the left to 255 on the right, in [`heat_map`]'s own colours.
pub fn heat_scale(width: u32, height: u32) -> RgbImage {
    let width = width.max(1);
    let black = RgbImage::new(width, height);
    let ramp = RgbImage::from_fn(width, height, |x, _| {
        let level = (x * 255 / (width - 1).max(1)) as u8;
        Rgb([level, level, level])
    });
    diff_image(&ramp, &black)
}

/// A rectangle of an image, in pixels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Area {
    pub x: u32,
    pub y: u32,
    pub width: u32,
    pub height: u32,
}

/// Where [`draw_heat_legend`] drew its parts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HeatLegend {
    /// The whole legend: its half-transparent box.
    pub area: Area,
    /// The colour bar: 0 levels in its left column, 255 in its right one.
    pub bar: Area,
    /// The column of the white tick under the bar that marks the largest difference.
    pub tick: u32,
}

/// The words over the heat-map's colour bar: what its colours measure, and the largest
/// difference, in that one unit.
pub fn heat_legend_words(max_levels: u8) -> String {
    format!("|A-B| in sRGB levels, max {max_levels}")
}

/// The widest colour bar, in pixels: one column for each level from 0 to 255.
pub const BAR_WIDTH: u32 = 256;
/// The narrowest colour bar drawn: below it the legend is left out.
pub const MIN_BAR_WIDTH: u32 = 64;

/// Draws the heat-map's legend on `image` with its top left corner at `(x, y)`, its text
/// `text_px` pixels high: [`heat_legend_words`] for `max_levels`; under them the colour bar,
/// [`heat_map`]'s colour for every difference from 0 levels at its left end to 255 at its
/// right ([`heat_scale`]); under the bar a white tick at `max_levels`, and the ends' values, 0
/// and 255. All of it in sRGB levels, on a half-transparent black box as the labels are.
/// Returns where it drew; draws nothing and returns `None` where the legend does not fit.
pub fn draw_heat_legend(
    image: &mut RgbImage,
    max_levels: u8,
    text_px: f32,
    x: u32,
    y: u32,
) -> Option<HeatLegend> {
    const PAD: u32 = 4;
    let words = heat_legend_words(max_levels);
    let (words_width, words_height) = text_size(&words, text_px);
    let (top_width, top_height) = text_size("255", text_px);
    let (_, bottom_height) = text_size("0", text_px);
    if y >= image.height() {
        return None;
    }
    let room = image.width().checked_sub(x)?.checked_sub(2 * PAD)?;
    let bar_width = BAR_WIDTH.min(room);
    if words_width > room || bar_width < MIN_BAR_WIDTH.max(3 * top_width) {
        return None;
    }
    let bar_height = ((text_px / 2.0).round() as u32).max(4);
    let tick_height = (bar_height / 2).max(3);
    let bar = Area {
        x: x + PAD,
        y: y + PAD + words_height + PAD,
        width: bar_width,
        height: bar_height,
    };
    let ends_y = bar.y + bar_height + tick_height + 2;
    let area = Area {
        x,
        y,
        width: words_width.max(bar_width) + 2 * PAD,
        height: ends_y + top_height.max(bottom_height) + PAD - y,
    };
    if area.y + area.height > image.height() {
        return None;
    }
    darken(image, area);
    write_text(image, &words, bar.x as i32, (y + PAD) as i32, text_px);
    let scale = heat_scale(bar.width, bar.height);
    imageops::replace(image, &scale, i64::from(bar.x), i64::from(bar.y));
    // The column heat_scale gives this many levels, rounded to the nearest.
    let tick = bar.x + (u32::from(max_levels) * (bar.width - 1) + 127) / 255;
    for row in bar.y + bar.height..bar.y + bar.height + tick_height {
        image.put_pixel(tick, row, Rgb([255, 255, 255]));
    }
    write_text(image, "0", bar.x as i32, ends_y as i32, text_px);
    let top_x = bar.x + bar.width - top_width;
    write_text(image, "255", top_x as i32, ends_y as i32, text_px);
    Some(HeatLegend { area, bar, tick })
}

/// Darkens `area` of `image` as a label's box does: 55 % black over it.
fn darken(image: &mut RgbImage, area: Area) {
    for row in area.y..area.y + area.height {
        for column in area.x..area.x + area.width {
            let pixel = image.get_pixel_mut(column, row);
            for channel in &mut pixel.0 {
                *channel = (f32::from(*channel) * 0.45).round() as u8;
            }
        }
    }
}

/// The gap between the three pictures, in pixels, white.
pub const GAP: u32 = 4;

/// How high [`side_by_side`] writes its legend's text: as high as the labels'.
pub const LEGEND_TEXT_PX: f32 = 16.0;

/// A, B and their heat-map side by side, [`GAP`] pixels apart, each with its label in its
/// top left corner, and under the heat-map's label its legend ([`draw_heat_legend`]) for the
/// largest difference `difference` measured, where the heat-map has room for it.
pub fn side_by_side(a: &Shown, b: &Shown, difference: &Difference, labels: [&str; 3]) -> RgbImage {
    let mut heat = heat_map(a, b);
    let below_label = 4 + label_size(labels[2]).1 + 4;
    draw_heat_legend(
        &mut heat,
        difference.max_levels,
        LEGEND_TEXT_PX,
        6,
        below_label,
    );
    let (a, b) = (&a.srgb, &b.srgb);
    let (width, height) = (a.width(), a.height());
    let mut out = RgbImage::from_pixel(3 * width + 2 * GAP, height, Rgb([255, 255, 255]));
    for (i, picture) in [a, b, &heat].into_iter().enumerate() {
        let left = i as u32 * (width + GAP);
        for (x, y, pixel) in picture.enumerate_pixels() {
            out.put_pixel(left + x, y, *pixel);
        }
    }
    for (i, text) in labels.into_iter().enumerate() {
        label(&mut out, text, i as u32 * (width + GAP) + 6, 4);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn frame(pixels: Vec<Vec3>) -> Frame {
        Frame::row(pixels)
    }

    #[test]
    fn the_difference_is_measured_in_radiance_and_in_levels() {
        let a = frame(vec![Vec3::splat(0.5), Vec3::ZERO, Vec3::ONE, Vec3::ZERO]);
        let b = frame(vec![
            Vec3::new(0.5, 0.5, 0.8),
            Vec3::ZERO,
            Vec3::ONE,
            Vec3::new(0.0, 0.0, 0.001),
        ]);
        let d = difference(&Shown::new(&a), &Shown::new(&b), "a", "b");
        assert!((d.mean_abs - 0.301 / 12.0).abs() < 1e-7, "{d:?}");
        assert!((d.max_abs - 0.3).abs() < 1e-6, "{d:?}");
        // 0.3 apart is many levels; 0.001 of radiance, near black, is 3 levels in sRGB.
        assert_eq!(d.frac_differ, 0.5, "{d:?}");
        assert_eq!(d.max_levels, largest_level_difference(&a, &b), "{d:?}");
        assert!(d.max_levels > 3, "{d:?}");
        let same = difference(&Shown::new(&a), &Shown::new(&a), "a", "a");
        assert_eq!(
            (
                same.mean_abs,
                same.max_abs,
                same.max_levels,
                same.frac_differ
            ),
            (0.0, 0.0, 0, 0.0)
        );
    }

    /// The largest difference of any channel of the two frames' 8-bit sRGB pictures, counted
    /// here channel by channel.
    fn largest_level_difference(a: &Frame, b: &Frame) -> u8 {
        let (a, b) = (to_rgb8(a, false), to_rgb8(b, false));
        a.as_raw()
            .iter()
            .zip(b.as_raw())
            .map(|(p, q)| p.abs_diff(*q))
            .max()
            .unwrap_or(0)
    }

    /// The heat-map's colour for a difference of `levels`: what `diff_image` (and so
    /// `heat_map`) paints a pixel that many levels from its counterpart.
    fn heat_colour(levels: u8) -> [u8; 3] {
        let moved = RgbImage::from_pixel(1, 1, Rgb([levels, 0, 0]));
        diff_image(&moved, &RgbImage::new(1, 1)).get_pixel(0, 0).0
    }

    /// The colour bar runs through the heat-map's own colours, 0 levels at its left end and
    /// 255 at its right, with a white tick under it at the largest difference, all inside the
    /// legend's box, under its words.
    #[test]
    fn the_legend_bar_is_the_heat_maps_colours_with_a_tick_at_the_max() {
        let mut image = RgbImage::from_pixel(420, 200, Rgb([90, 90, 90]));
        let legend = draw_heat_legend(&mut image, 37, 16.0, 10, 30).expect("it fits");
        let (area, bar) = (legend.area, legend.bar);
        assert_eq!((area.x, area.y), (10, 30));
        assert_eq!(bar.width, BAR_WIDTH, "one column a level");
        let row = bar.y + bar.height / 2;
        for column in 0..bar.width {
            let levels = (column * 255 / (bar.width - 1)) as u8;
            assert_eq!(
                image.get_pixel(bar.x + column, row).0,
                heat_colour(levels),
                "column {column}"
            );
        }
        assert_eq!(legend.tick, bar.x + 37, "the tick at 37 levels");
        let under_bar = |column: u32| image.get_pixel(column, bar.y + bar.height + 1).0;
        assert_eq!(under_bar(legend.tick), [255, 255, 255]);
        assert_ne!(under_bar(legend.tick + 2), [255, 255, 255], "one tick only");
        // The words sit above the bar, and the ends' values under its ends, inside the box.
        let white_in = |xs: std::ops::Range<u32>, ys: std::ops::Range<u32>| {
            xs.flat_map(|x| ys.clone().map(move |y| (x, y)))
                .filter(|&(x, y)| image.get_pixel(x, y).0.iter().all(|&c| c > 200))
                .count()
        };
        assert!(
            white_in(bar.x..bar.x + 200, area.y..bar.y) > 50,
            "the words"
        );
        let ends = bar.y + bar.height + 4..area.y + area.height;
        assert!(
            white_in(bar.x..bar.x + 12, ends.clone()) > 5,
            "0 at the left"
        );
        let right = bar.x + bar.width;
        assert!(white_in(right - 30..right, ends) > 10, "255 at the right");
        assert_eq!(
            white_in(0..420, 0..200),
            white_in(area.x..area.x + area.width, area.y..area.y + area.height),
            "nothing outside the box"
        );
        assert_eq!(image.get_pixel(area.x - 1, area.y).0, [90, 90, 90]);
        assert_eq!(
            image.get_pixel(area.x, area.y).0,
            [41, 41, 41],
            "the box darkens"
        );
        // A smaller text makes a smaller legend; the bar keeps the heat-map's colours.
        let mut small = RgbImage::new(420, 200);
        let smaller = draw_heat_legend(&mut small, 255, 10.0, 0, 0).unwrap();
        assert!(smaller.area.height < area.height, "{smaller:?}");
        assert_eq!(smaller.tick, smaller.bar.x + smaller.bar.width - 1);
        let end = small.get_pixel(smaller.tick, smaller.bar.y).0;
        assert_eq!(end, heat_colour(255), "the hottest end");
    }

    /// Where the legend has no room it is left out, and the picture left as it was.
    #[test]
    fn a_legend_that_does_not_fit_is_left_out() {
        for (width, height, x, y) in [(160, 90, 6, 30), (420, 40, 6, 4), (420, 200, 400, 4)] {
            let mut image = RgbImage::from_pixel(width, height, Rgb([7, 8, 9]));
            assert_eq!(draw_heat_legend(&mut image, 10, 16.0, x, y), None);
            assert!(image.pixels().all(|p| p.0 == [7, 8, 9]), "{width}x{height}");
        }
        let mut image = RgbImage::new(420, 200);
        for (x, y) in [(500, 0), (6, 300), (u32::MAX, 0), (6, u32::MAX)] {
            assert_eq!(
                draw_heat_legend(&mut image, 10, 16.0, x, y),
                None,
                "{x}, {y}"
            );
        }
    }

    /// The `--compare` picture's heat-map carries the legend of the largest difference that
    /// `difference` measured, under its label: the picture is the heat-map with that legend
    /// drawn on it, and another number would show.
    #[test]
    fn the_heat_map_states_the_largest_difference_on_its_colour_bar() {
        let (width, height) = (400, 200);
        let grey = |value: f32| Frame {
            width,
            height,
            ..Frame::row(vec![Vec3::splat(value); (width * height) as usize])
        };
        let a = grey(0.5);
        let mut b = grey(0.5);
        b.pixels[(150 * width + 300) as usize] = Vec3::new(0.5, 0.8, 0.5);
        let (a_shown, b_shown) = (Shown::new(&a), Shown::new(&b));
        let measured = difference(&a_shown, &b_shown, "a", "b");
        assert_eq!(measured.max_levels, largest_level_difference(&a, &b));
        let heat_label = "|A - B|: 0.00 % of pixels differ";
        let picture = side_by_side(&a_shown, &b_shown, &measured, ["A", "B", heat_label]);
        let left = 2 * (width + GAP);
        let panel = imageops::crop_imm(&picture, left, 0, width, height).to_image();
        let with_legend = |max_levels: u8| {
            let mut expected = heat_map(&a_shown, &b_shown);
            let y = 4 + label_size(heat_label).1 + 4;
            let legend = draw_heat_legend(&mut expected, max_levels, LEGEND_TEXT_PX, 6, y);
            label(&mut expected, heat_label, 6, 4);
            (expected, legend)
        };
        let (expected, legend) = with_legend(measured.max_levels);
        let legend = legend.expect("room for the legend");
        assert_eq!(panel, expected);
        assert_ne!(
            panel,
            with_legend(measured.max_levels + 1).0,
            "its number shows"
        );
        // The bar, under the label, is the heat-map's colours.
        let bar = legend.bar;
        assert!(bar.y > label_size(heat_label).1, "{legend:?}");
        let hottest = panel.get_pixel(bar.x + bar.width - 1, bar.y).0;
        assert_eq!(hottest, heat_colour(255));
        // The pixel that differs, away from the legend, is painted as the legend says.
        let spot = panel.get_pixel(300, 150).0;
        assert_eq!(spot, heat_colour(measured.max_levels));
    }

    /// Each label is written in its own picture's top left corner, and nowhere else (the
    /// pictures and their heat-map black, the gaps white).
    #[test]
    fn each_picture_carries_its_own_label() {
        let (width, height) = (160, 40);
        let black = Frame {
            width,
            height,
            ..Frame::row(vec![Vec3::ZERO; (width * height) as usize])
        };
        let black = Shown::new(&black);
        let same = difference(&black, &black, "on", "off");
        let picture = side_by_side(&black, &black, &same, ["A: on", "B: off", "|A - B|"]);
        let white = |x: u32, y: u32| picture.get_pixel(x, y).0.iter().all(|&c| c > 200);
        for i in 0..3 {
            let left = i * (width + GAP);
            let count = |xs: std::ops::Range<u32>, ys: std::ops::Range<u32>| {
                xs.flat_map(|x| ys.clone().map(move |y| (x, y)))
                    .filter(|&(x, y)| white(x, y))
                    .count()
            };
            assert!(
                count(left + 6..left + 70, 4..30) > 10,
                "picture {i}: no label"
            );
            assert_eq!(
                count(left..left + 6, 0..height),
                0,
                "picture {i}: left of its label"
            );
            assert_eq!(
                count(left..left + width, 0..4),
                0,
                "picture {i}: above its label"
            );
            assert_eq!(
                count(left + 80..left + width, 0..height),
                0,
                "picture {i}: past it"
            );
        }
    }

    #[test]
    fn the_scale_runs_from_black_to_the_hottest_colour() {
        let scale = heat_scale(256, 2);
        assert_eq!(scale.dimensions(), (256, 2));
        assert_eq!(scale.get_pixel(0, 1).0, [0, 0, 0], "no difference: black");
        let white = RgbImage::from_pixel(1, 1, Rgb([255, 255, 255]));
        let hottest = diff_image(&white, &RgbImage::new(1, 1));
        assert_eq!(scale.get_pixel(255, 0), hottest.get_pixel(0, 0));
        // In between, in proportion: a quarter of the way is a difference of 64 levels.
        let quarter = RgbImage::from_pixel(1, 1, Rgb([64, 64, 64]));
        let at_64 = diff_image(&quarter, &RgbImage::new(1, 1));
        assert_eq!(scale.get_pixel(64, 0), at_64.get_pixel(0, 0));
        let narrow = heat_scale(52, 1);
        assert_eq!(
            narrow.get_pixel(51, 0),
            hottest.get_pixel(0, 0),
            "any width ends hot"
        );
        assert_eq!(heat_scale(0, 1).width(), 1, "never empty");
    }

    #[test]
    fn the_pictures_stand_side_by_side_with_the_heat_map_last() {
        let a = frame(vec![Vec3::ZERO; 64]);
        let mut b = a.clone();
        b.pixels[63] = Vec3::ONE;
        let (a, b) = (Shown::new(&a), Shown::new(&b));
        let picture = side_by_side(&a, &b, &difference(&a, &b, "a", "b"), ["", "", ""]);
        assert_eq!((picture.width(), picture.height()), (3 * 64 + 2 * GAP, 1));
        assert_eq!(picture.get_pixel(64, 0).0, [255, 255, 255], "the gap");
        assert_eq!(
            picture.get_pixel(64 + GAP + 63, 0).0,
            [255, 255, 255],
            "B's white pixel"
        );
        let heat = 2 * (64 + GAP);
        assert_eq!(picture.get_pixel(heat, 0).0, [0, 0, 0], "equal: black");
        assert_ne!(
            picture.get_pixel(heat + 63, 0).0,
            [0, 0, 0],
            "different: hot"
        );
    }
}
