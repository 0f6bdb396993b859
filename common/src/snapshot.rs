//! Snapshot comparison: a render against a committed reference picture, with a stated
//! tolerance, leaving the actual image and a diff heat-map for a person to look at on failure.
//!
//! Set `UPDATE_SNAPSHOTS=1` to write the references anew instead of comparing.

use std::path::{Path, PathBuf};

use image::{Rgb, RgbImage};

use crate::image_io::write_png;
use crate::lesson::workspace_dir;

/// How different two images may be and still match.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// A pixel differs when any channel differs by more than this many 8-bit levels.
    pub max_channel_diff: u8,
    /// The images match when at most this fraction of pixels differ.
    pub max_differing_fraction: f64,
    /// ... and no pixel differs by more than this many levels in any channel, however few
    /// differ: the fraction alone would let a few pixels be arbitrarily wrong.
    pub max_pixel_diff: u8,
}

/// Renders are deterministic, so only rounding in the last bit of some library call should
/// ever differ: two levels, on at most one pixel in a thousand (14 of the 14,400 pixels of a
/// 160x90 snapshot).
///
/// Those few pixels may differ by more than two levels, but by at most 64 (a quarter of the
/// 8-bit range): enough for a rounding change to tip one sample of a 4-sample pixel at an
/// edge, not enough for a pixel to show something else altogether. A pixel that turns from
/// sky (about 230) to floor shadow (about 40), to acne magenta or to NaN green differs by 150
/// or more, and that is a change of the picture for a person to look at, not rounding.
pub const DEFAULT_TOLERANCE: Tolerance = Tolerance {
    max_channel_diff: 2,
    max_differing_fraction: 0.001,
    max_pixel_diff: 64,
};

/// How two same-sized images differ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Comparison {
    pub differing_pixels: usize,
    pub total_pixels: usize,
    /// The largest channel difference anywhere, in 8-bit levels.
    pub max_channel_diff: u8,
}

impl Comparison {
    pub fn differing_fraction(&self) -> f64 {
        self.differing_pixels as f64 / self.total_pixels.max(1) as f64
    }

    /// True when few enough pixels differ and none by more than the ceiling.
    pub fn within(&self, tolerance: Tolerance) -> bool {
        self.differing_fraction() <= tolerance.max_differing_fraction
            && self.max_channel_diff <= tolerance.max_pixel_diff
    }

    /// What is wrong, in words, when the comparison is not [`within`](Self::within) `tolerance`.
    pub fn describe(&self, tolerance: Tolerance) -> String {
        format!(
            "{} of {} pixels ({:.3}%) differ by more than {} levels (allowed: {:.3}%); \
             largest difference {} levels (allowed: {})",
            self.differing_pixels,
            self.total_pixels,
            100.0 * self.differing_fraction(),
            tolerance.max_channel_diff,
            100.0 * tolerance.max_differing_fraction,
            self.max_channel_diff,
            tolerance.max_pixel_diff
        )
    }
}

fn pixel_diff(a: &Rgb<u8>, b: &Rgb<u8>) -> u8 {
    (0..3).map(|c| a.0[c].abs_diff(b.0[c])).max().unwrap_or(0)
}

/// Compares `actual` with `expected`, counting pixels that differ by more than
/// `max_channel_diff`. Images of different sizes are an error.
pub fn compare(
    actual: &RgbImage,
    expected: &RgbImage,
    max_channel_diff: u8,
) -> Result<Comparison, String> {
    if actual.dimensions() != expected.dimensions() {
        return Err(format!(
            "image is {:?}, reference is {:?}",
            actual.dimensions(),
            expected.dimensions()
        ));
    }
    let mut comparison = Comparison {
        differing_pixels: 0,
        total_pixels: (actual.width() * actual.height()) as usize,
        max_channel_diff: 0,
    };
    for (a, e) in actual.pixels().zip(expected.pixels()) {
        let diff = pixel_diff(a, e);
        comparison.max_channel_diff = comparison.max_channel_diff.max(diff);
        if diff > max_channel_diff {
            comparison.differing_pixels += 1;
        }
    }
    Ok(comparison)
}

/// A heat-map of the difference: black where equal, dark blue for a level or two, through
/// red to yellow for the largest differences.
pub fn diff_image(actual: &RgbImage, expected: &RgbImage) -> RgbImage {
    RgbImage::from_fn(actual.width(), actual.height(), |x, y| {
        let diff = match expected.get_pixel_checked(x, y) {
            Some(e) => pixel_diff(actual.get_pixel(x, y), e),
            None => 255,
        };
        if diff == 0 {
            return Rgb([0, 0, 0]);
        }
        // Small differences are made visible: a square-root ramp.
        let t = (diff as f32 / 255.0).sqrt();
        let red = (t * 2.0).min(1.0);
        let green = (t * 2.0 - 1.0).clamp(0.0, 1.0);
        let blue = (1.0 - t * 2.0).clamp(0.0, 1.0) * 0.6 + 0.2;
        Rgb([
            (red * 255.0) as u8,
            (green * 255.0) as u8,
            (blue * 255.0) as u8,
        ])
    })
}

/// Where the references live: `tests/snapshots/` in the workbook.
pub fn reference_dir() -> PathBuf {
    workspace_dir().join("tests").join("snapshots")
}

/// Where a failed comparison leaves its pictures: `target/snapshots/<name>/`.
pub fn failure_dir(name: &str) -> PathBuf {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_dir().join("target"));
    target.join("snapshots").join(name)
}

/// Checks `actual` against the reference `tests/snapshots/<name>.png`.
///
/// With `UPDATE_SNAPSHOTS=1` in the environment, writes `actual` as the new reference instead.
/// On a mismatch, writes `actual.png`, `expected.png` and `diff.png` to [`failure_dir`] and
/// says where they are.
pub fn check(name: &str, actual: &RgbImage, tolerance: Tolerance) -> Result<(), String> {
    let reference = reference_dir().join(format!("{name}.png"));
    // Only "1" blesses: with the variable unset, `== "1"` and `!= "1"` agree, so a mutant
    // swapping them survives the tests unless they are run with UPDATE_SNAPSHOTS=0.
    let bless = std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1");
    check_files(
        name,
        actual,
        tolerance,
        &reference,
        &failure_dir(name),
        bless,
    )
}

/// [`check`] with the reference file and the failure folder named: `bless` writes `actual` as
/// the reference instead of comparing.
pub fn check_files(
    name: &str,
    actual: &RgbImage,
    tolerance: Tolerance,
    reference: &Path,
    failures: &Path,
    bless: bool,
) -> Result<(), String> {
    if bless {
        write_png(actual, reference).map_err(|err| format!("{err:#}"))?;
        crate::note!(
            "snapshot {name}: wrote a new reference {}",
            reference.display()
        );
        return Ok(());
    }
    let keep = |what: &str, image: &RgbImage| -> String {
        let path = failures.join(what);
        match write_png(image, &path) {
            Ok(()) => path.display().to_string(),
            Err(err) => format!("(could not write {}: {err:#})", path.display()),
        }
    };
    let expected = match image::open(reference) {
        Ok(image) => image.to_rgb8(),
        Err(err) => {
            let actual_path = keep("actual.png", actual);
            return Err(format!(
                "snapshot {name}: cannot read the reference {} ({err}); the render is at \
                 {actual_path}; run with UPDATE_SNAPSHOTS=1 to make it the reference",
                reference.display()
            ));
        }
    };
    let comparison = match compare(actual, &expected, tolerance.max_channel_diff) {
        Ok(comparison) if comparison.within(tolerance) => return Ok(()),
        Ok(comparison) => comparison.describe(tolerance),
        Err(size) => size,
    };
    let actual_path = keep("actual.png", actual);
    let expected_path = keep("expected.png", &expected);
    let diff_path = keep("diff.png", &diff_image(actual, &expected));
    Err(format!(
        "snapshot {name} does not match {}: {comparison}\n  actual:   {actual_path}\n  \
         expected: {expected_path}\n  diff:     {diff_path}\n  if the change is intended, \
         run with UPDATE_SNAPSHOTS=1",
        reference.display()
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_images_match_and_changed_ones_do_not() {
        let a = RgbImage::from_pixel(10, 10, Rgb([100, 100, 100]));
        let mut b = a.clone();
        assert_eq!(compare(&a, &b, 0).unwrap().differing_pixels, 0);
        b.put_pixel(3, 3, Rgb([102, 100, 100]));
        assert_eq!(compare(&a, &b, 2).unwrap().differing_pixels, 0);
        b.put_pixel(4, 4, Rgb([103, 100, 100]));
        let c = compare(&a, &b, 2).unwrap();
        assert_eq!((c.differing_pixels, c.max_channel_diff), (1, 3));
        assert!(!c.within(DEFAULT_TOLERANCE));
        assert!(compare(&a, &RgbImage::new(5, 5), 2).is_err());
    }

    #[test]
    fn one_wildly_wrong_pixel_fails_though_the_fraction_would_pass() {
        // 100x100: one pixel is 0.01 % of the image, well under the 0.1 % allowed.
        let a = RgbImage::from_pixel(100, 100, Rgb([100, 100, 100]));
        let with_pixel = |value: u8| {
            let mut b = a.clone();
            b.put_pixel(7, 9, Rgb([100, value, 100]));
            compare(&b, &a, DEFAULT_TOLERANCE.max_channel_diff).unwrap()
        };
        let at_ceiling = with_pixel(100 + DEFAULT_TOLERANCE.max_pixel_diff);
        assert_eq!(at_ceiling.differing_pixels, 1);
        assert!(at_ceiling.differing_fraction() <= DEFAULT_TOLERANCE.max_differing_fraction);
        assert!(at_ceiling.within(DEFAULT_TOLERANCE), "{at_ceiling:?}");
        let over = with_pixel(101 + DEFAULT_TOLERANCE.max_pixel_diff);
        assert_eq!(over.differing_pixels, 1);
        assert!(!over.within(DEFAULT_TOLERANCE), "{over:?}");
        let wild = with_pixel(0);
        assert_eq!(wild.max_channel_diff, 100);
        assert!(!wild.within(DEFAULT_TOLERANCE), "{wild:?}");
        let message = wild.describe(DEFAULT_TOLERANCE);
        assert!(
            message.contains("largest difference 100 levels (allowed: 64)"),
            "{message}"
        );
        assert!(message.contains("1 of 10000 pixels (0.010%)"), "{message}");
    }

    #[test]
    fn too_many_slightly_wrong_pixels_fail_though_none_is_far_off() {
        // 11 of 10,000 pixels (0.11 %) off by 3 levels: over the fraction, under the ceiling.
        let a = RgbImage::from_pixel(100, 100, Rgb([100, 100, 100]));
        let mut b = a.clone();
        for x in 0..10 {
            b.put_pixel(x, 0, Rgb([103, 100, 100]));
        }
        assert!(compare(&b, &a, 2).unwrap().within(DEFAULT_TOLERANCE));
        b.put_pixel(10, 0, Rgb([97, 100, 100]));
        let c = compare(&b, &a, 2).unwrap();
        assert_eq!((c.differing_pixels, c.max_channel_diff), (11, 3));
        assert!(!c.within(DEFAULT_TOLERANCE), "{c:?}");
    }

    #[test]
    fn diff_image_is_black_where_equal_and_bright_where_not() {
        let a = RgbImage::from_pixel(2, 1, Rgb([0, 0, 0]));
        let mut b = a.clone();
        b.put_pixel(1, 0, Rgb([255, 255, 255]));
        let d = diff_image(&a, &b);
        assert_eq!(d.get_pixel(0, 0), &Rgb([0, 0, 0]));
        assert_eq!(d.get_pixel(1, 0), &Rgb([255, 255, 51]));
    }

    #[test]
    fn diff_image_ramps_from_dark_blue_through_red_to_yellow() {
        // Differences of 1, 16, 64 and 144 levels in one channel: t = sqrt(d/255) is 0.063,
        // 0.2505, 0.501 and 0.7515. Worked out by hand: red = min(2t, 1), green = clamp(2t − 1),
        // blue = 0.2 + 0.6·clamp(1 − 2t), each times 255, truncated.
        let a = RgbImage::from_pixel(5, 1, Rgb([100, 100, 100]));
        let mut b = a.clone();
        for (x, d) in [(0, 1u8), (1, 16), (2, 64), (3, 144)] {
            b.put_pixel(x, 0, Rgb([100, 100 + d, 100]));
        }
        let d = diff_image(&a, &b);
        assert_eq!(d.get_pixel(0, 0), &Rgb([31, 0, 184]));
        assert_eq!(d.get_pixel(1, 0), &Rgb([127, 0, 127]));
        assert_eq!(d.get_pixel(2, 0), &Rgb([255, 0, 51]));
        assert_eq!(d.get_pixel(3, 0), &Rgb([255, 128, 51]));
        assert_eq!(d.get_pixel(4, 0), &Rgb([0, 0, 0]));
        // Where the reference is smaller than the actual picture, the difference is the
        // largest there is.
        let small = RgbImage::from_pixel(1, 1, Rgb([100, 100, 100]));
        let d = diff_image(&a, &small);
        assert_eq!(d.get_pixel(0, 0), &Rgb([0, 0, 0]));
        assert_eq!(d.get_pixel(1, 0), &Rgb([255, 255, 51]));
    }
}
