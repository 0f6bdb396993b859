//! `--compare "SWITCHES"`: the artifact on and off, side by side, for a slide.
//!
//! A is the render the command line describes; B the same with SWITCHES applied on top (a
//! switch given again takes its new value). One PNG holds A, B and the heat-map of their
//! difference ([`crate::snapshot::diff_image`]: black where equal, blue for a level or two,
//! through red to yellow), each labelled; one line of JSON on stdout measures it:
//!
//! ```text
//! {"a":"fresnel exact","b":"fresnel schlick","mean_abs":0.0011,"max_abs":0.41,"frac_differ":0.031}
//! ```
//!
//! `mean_abs` and `max_abs` are over every channel of every pixel, in linear radiance;
//! `frac_differ` is the fraction of pixels more than [`DIFFER_LEVELS`] of 255 apart in the
//! sRGB PNG (the snapshot tests' measure).

use image::{Rgb, RgbImage};
use serde::Serialize;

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
    let differing =
        compare(a_image, b_image, DIFFER_LEVELS).map_or(a.pixels.len(), |c| c.differing_pixels);
    Difference {
        a: a_name.to_string(),
        b: b_name.to_string(),
        mean_abs: sum / channels,
        max_abs: max,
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

/// The gap between the three pictures, in pixels, white.
pub const GAP: u32 = 4;

/// A, B and their heat-map side by side, [`GAP`] pixels apart, each with its label in its
/// top left corner.
pub fn side_by_side(a: &Shown, b: &Shown, labels: [&str; 3]) -> RgbImage {
    let heat = heat_map(a, b);
    let (a, b) = (&a.srgb, &b.srgb);
    let (width, height) = (a.width(), a.height());
    let mut out = RgbImage::from_pixel(3 * width + 2 * GAP, height, Rgb([255, 255, 255]));
    for (i, picture) in [a, b, &heat].into_iter().enumerate() {
        let left = i as u32 * (width + GAP);
        for (x, y, pixel) in picture.enumerate_pixels() {
            out.put_pixel(left + x, y, *pixel);
        }
    }
    for (i, label) in labels.into_iter().enumerate() {
        crate::chart::label(&mut out, label, i as u32 * (width + GAP) + 6, 4);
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
        let same = difference(&Shown::new(&a), &Shown::new(&a), "a", "a");
        assert_eq!(
            (same.mean_abs, same.max_abs, same.frac_differ),
            (0.0, 0.0, 0.0)
        );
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
        let picture = side_by_side(&black, &black, ["A: on", "B: off", "|A - B|"]);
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
        let picture = side_by_side(&Shown::new(&a), &Shown::new(&b), ["", "", ""]);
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
