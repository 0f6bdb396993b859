//! Never frozen: a render that will take longer than a frame is shown first as a coarse
//! preview, then refined, and each pass can be given up between rows when a key makes it
//! pointless.
//!
//! The passes ([`schedule`]): blocks (one sample per block of pixels, drawn as blocks) when
//! even one sample per pixel takes longer than a frame; every pixel at one sample when the
//! render asks for more; then the render asked for, which is exactly the headless render of
//! the same switches ([`crate::lesson::render_lesson`]). Only that last one is logged.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

use crate::lesson::{Lesson, estimate_within, render_lesson_unless};
use crate::render::{Frame, RenderSettings, Renderer, TooCostly};
use crate::scene::Scene;

/// A frame's time at the window's pace: a pass expected to take longer is worth a preview.
pub const FRAME_SECONDS: f64 = 1.0 / 30.0;

/// The block sizes a blocks pass may use, finest first: the finest whose pass fits in a
/// frame is taken, and the coarsest when none does.
pub const BLOCK_SIZES: [u32; 3] = [8, 16, 32];

/// One pass of a progressive render.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pass {
    /// One sample at the centre of each `n` × `n` block of pixels, each block one colour.
    Blocks(u32),
    /// Every pixel, one sample at its centre.
    OneSample,
    /// The render asked for: every pixel at its `--spp`.
    Full,
}

impl Pass {
    /// The size and samples this pass renders at.
    pub fn settings(self, full: RenderSettings) -> RenderSettings {
        match self {
            Pass::Blocks(n) => RenderSettings {
                width: full.width.div_ceil(n),
                height: full.height.div_ceil(n),
                spp: 1,
            },
            Pass::OneSample => RenderSettings { spp: 1, ..full },
            Pass::Full => full,
        }
    }

    /// What the heads-up line says of a frame of this pass: nothing for the full render.
    pub fn describe(self) -> Option<String> {
        match self {
            Pass::Blocks(n) => Some(format!("preview {n}x{n} blocks")),
            Pass::OneSample => Some("preview 1 spp".to_string()),
            Pass::Full => None,
        }
    }
}

/// The passes of a render of `settings` estimated to take `seconds`: the full render alone
/// when it fits in a frame; else one sample per pixel first (when the render asks for more),
/// and blocks before that when one sample per pixel does not fit in a frame either.
pub fn schedule(settings: RenderSettings, seconds: f64) -> Vec<Pass> {
    if seconds <= FRAME_SECONDS {
        return vec![Pass::Full];
    }
    let spp = settings.spp.max(1) as f64;
    let one_sample = seconds / spp;
    let mut passes = Vec::new();
    if one_sample > FRAME_SECONDS {
        let fits = |n: u32| one_sample / (n * n) as f64 <= FRAME_SECONDS;
        let coarsest = BLOCK_SIZES[BLOCK_SIZES.len() - 1];
        let n = BLOCK_SIZES
            .into_iter()
            .find(|&n| fits(n))
            .unwrap_or(coarsest);
        // An image no wider or higher than a block would be one colour: no preview at all.
        if settings.width > n && settings.height > n {
            passes.push(Pass::Blocks(n));
        }
    }
    if settings.spp > 1 {
        passes.push(Pass::OneSample);
    }
    passes.push(Pass::Full);
    passes
}

/// `frame`, rendered one pixel per `n` × `n` block, blown up to `width` × `height`: each pixel
/// takes its block's colour and acne (nearest neighbour). Its ray counts and time stay the
/// small render's.
///
/// Row by row: a row of blocks is spread out once, then copied for each further row of the
/// same blocks. (Pixel by pixel, through a list of indices, this took 16 ms at 960 × 540:
/// half the time to the window's first picture.)
pub fn upscale(frame: &Frame, n: u32, width: u32, height: u32) -> Frame {
    let n = n.max(1);
    let columns: Vec<usize> = (0..width)
        .map(|x| (x / n).min(frame.width - 1) as usize)
        .collect();
    // `size` is only the vectors' capacity: a wrong one would cost a reallocation, not a
    // pixel (so its mutants are equivalent).
    let (row, size) = (width as usize, width as usize * height as usize);
    let (mut pixels, mut acne) = (Vec::with_capacity(size), Vec::with_capacity(size));
    let mut last_source_row = None;
    for y in 0..height {
        let source_row = (y / n).min(frame.height - 1) as usize;
        if last_source_row == Some(source_row) {
            let previous = pixels.len() - row..pixels.len();
            pixels.extend_from_within(previous.clone());
            acne.extend_from_within(previous);
            continue;
        }
        let first = source_row * frame.width as usize;
        pixels.extend(columns.iter().map(|&x| frame.pixels[first + x]));
        acne.extend(columns.iter().map(|&x| frame.acne[first + x]));
        last_source_row = Some(source_row);
    }
    Frame {
        width,
        height,
        spp: frame.spp,
        pixels,
        acne,
        stats: frame.stats,
        seconds: frame.seconds,
    }
}

/// What the window and a render job share: the flag that gives the render up, and how far
/// its full pass has come: pixels done, rays cast, and the rays its estimate expects.
#[derive(Debug, Default)]
pub struct Watch {
    pub cancel: AtomicBool,
    pub full_pixels_done: AtomicU64,
    pub full_rays_done: AtomicU64,
    /// The full pass's estimated rays; 0 before the estimate (or with none).
    pub full_rays_expected: AtomicU64,
}

impl Watch {
    /// The share of the full frame of `settings` done so far, in percent (whole, below 100
    /// until every pixel is done): of the rays its estimate expects, as the terminal's
    /// progress counts (a pixel of sky costs one ray, one through a diamond millions), or of
    /// the pixels before there is an estimate.
    pub fn percent_done(&self, settings: RenderSettings) -> u32 {
        let all = (settings.width as u64 * settings.height as u64).max(1);
        let done = self.full_pixels_done.load(Ordering::Relaxed).min(all);
        let expected = self.full_rays_expected.load(Ordering::Relaxed);
        if done == all {
            100
        } else if expected > 0 {
            let rays = self.full_rays_done.load(Ordering::Relaxed);
            ((rays.min(expected) as u128 * 100 / expected as u128) as u32).min(99)
        } else {
            ((done * 100) / all) as u32
        }
    }
}

/// What a render job hands the window, pass by pass.
pub enum Update {
    /// A pass is done: its frame, at the window's size.
    Frame { frame: Box<Frame>, pass: Pass },
    /// The render was not started: its estimate is past `--max-rays`.
    Refused(TooCostly),
}

/// Renders `lesson` pass by pass ([`schedule`]), handing each finished pass to `show`, until
/// the full render is done or `watch.cancel` is set. A render estimated past `max_rays` is refused
/// before any pass, as [`crate::lesson::render_lesson_within`] refuses it.
pub fn render<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    max_rays: f64,
    watch: &Watch,
    mut show: impl FnMut(Update),
) {
    let cancel = &watch.cancel;
    let estimate = match estimate_within(lesson, scene, settings, renderer, max_rays) {
        Ok(estimate) => estimate,
        Err(too_costly) => return show(Update::Refused(too_costly)),
    };
    let expected = estimate.rays.clamp(1.0, u64::MAX as f64) as u64;
    watch.full_rays_expected.store(expected, Ordering::Relaxed);
    for pass in schedule(settings, estimate.seconds) {
        // Only the full render is counted: a preview is quick, the full frame is what the
        // strip says the progress of.
        let uncounted = (AtomicU64::new(0), AtomicU64::new(0));
        let counts = match pass {
            Pass::Full => (&watch.full_pixels_done, &watch.full_rays_done),
            _ => (&uncounted.0, &uncounted.1),
        };
        let Some(frame) = render_lesson_unless(
            lesson,
            scene,
            pass.settings(settings),
            renderer,
            cancel,
            counts,
        ) else {
            return;
        };
        let frame = match pass {
            Pass::Blocks(n) => upscale(&frame, n, settings.width, settings.height),
            Pass::OneSample | Pass::Full => frame,
        };
        show(Update::Frame {
            frame: Box::new(frame),
            pass,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    fn settings(width: u32, height: u32, spp: u32) -> RenderSettings {
        RenderSettings { width, height, spp }
    }

    /// The share of the full frame done, in whole percent, never past 100 (the count comes in
    /// batches and may overrun a little).
    #[test]
    fn the_percent_done_is_of_the_full_frames_pixels() {
        let watch = Watch::default();
        let frame = settings(20, 10, 64);
        assert_eq!(watch.percent_done(frame), 0);
        watch.full_pixels_done.store(74, Ordering::Relaxed);
        assert_eq!(watch.percent_done(frame), 37);
        watch.full_pixels_done.store(199, Ordering::Relaxed);
        assert_eq!(watch.percent_done(frame), 99, "rounded down: not done");
        watch.full_pixels_done.store(5000, Ordering::Relaxed);
        assert_eq!(watch.percent_done(frame), 100);
        watch.full_pixels_done.store(3, Ordering::Relaxed);
        assert_eq!(watch.percent_done(settings(3, 1, 1)), 100);
        assert_eq!(watch.percent_done(settings(7, 3, 1)), 14, "3 of 21");
    }

    use crate::lesson::one_ray::{ONE_RAY, empty_scene};

    /// A render in the window counts its full pass's pixels and rays into the watch, against
    /// its estimate, and hands over every pass; one past `--max-rays` is refused before any.
    #[test]
    fn the_full_pass_is_counted_against_its_estimate() {
        let scene = empty_scene();
        let renderer = Renderer::new(Some(2)).unwrap();
        let frame = settings(40, 20, 4);
        let watch = Watch::default();
        let mut passes = Vec::new();
        render(
            &ONE_RAY,
            &scene,
            frame,
            &renderer,
            f64::INFINITY,
            &watch,
            |update| {
                if let Update::Frame { pass, frame } = update {
                    passes.push((pass, frame.width));
                }
            },
        );
        assert_eq!(passes.last().map(|p| p.0), Some(Pass::Full), "{passes:?}");
        assert!(passes.iter().all(|&(_, width)| width == 40), "{passes:?}");
        assert_eq!(watch.full_pixels_done.load(Ordering::Relaxed), 800);
        assert_eq!(
            watch.full_rays_done.load(Ordering::Relaxed),
            3200,
            "4 rays a pixel"
        );
        assert_eq!(watch.full_rays_expected.load(Ordering::Relaxed), 3200);
        assert_eq!(watch.percent_done(frame), 100);
        let refused = Watch::default();
        let mut updates = Vec::new();
        render(
            &ONE_RAY,
            &scene,
            frame,
            &renderer,
            100.0,
            &refused,
            |update| {
                updates.push(matches!(update, Update::Refused(_)));
            },
        );
        assert_eq!(updates, [true]);
        assert_eq!(refused.full_pixels_done.load(Ordering::Relaxed), 0);
    }

    /// With an estimate the share is of its rays, as the terminal's: 78 % of the pixels done
    /// but a tenth of the rays is 10 %; all the rays but not all the pixels is 99 %, and every
    /// pixel 100 % however few rays were counted.
    #[test]
    fn the_percent_done_is_of_the_estimates_rays_when_there_is_one() {
        let watch = Watch::default();
        let frame = settings(10, 10, 1);
        watch.full_rays_expected.store(1_000_000, Ordering::Relaxed);
        watch.full_pixels_done.store(78, Ordering::Relaxed);
        watch.full_rays_done.store(100_000, Ordering::Relaxed);
        assert_eq!(watch.percent_done(frame), 10);
        watch.full_rays_done.store(999_999, Ordering::Relaxed);
        assert_eq!(watch.percent_done(frame), 99);
        watch.full_rays_done.store(5_000_000, Ordering::Relaxed);
        assert_eq!(watch.percent_done(frame), 99, "past the estimate, not done");
        watch.full_pixels_done.store(100, Ordering::Relaxed);
        watch.full_rays_done.store(10, Ordering::Relaxed);
        assert_eq!(watch.percent_done(frame), 100);
        watch.full_rays_expected.store(u64::MAX, Ordering::Relaxed);
        watch.full_pixels_done.store(0, Ordering::Relaxed);
        watch.full_rays_done.store(u64::MAX / 2, Ordering::Relaxed);
        assert_eq!(watch.percent_done(frame), 49, "no overflow");
    }

    #[test]
    fn an_image_one_block_across_has_no_block_preview() {
        let slow = 1e9;
        let at = |width: u32, height: u32| {
            let settings = RenderSettings {
                width,
                height,
                spp: 1,
            };
            schedule(settings, slow)
        };
        assert_eq!(
            at(32, 32),
            vec![Pass::Full],
            "one block would be one colour"
        );
        assert_eq!(at(33, 32), vec![Pass::Full], "one block high: stripes");
        assert_eq!(at(32, 33), vec![Pass::Full], "one block wide: stripes");
        assert_eq!(at(33, 33), vec![Pass::Blocks(32), Pass::Full]);
    }

    #[test]
    fn a_one_sample_pass_that_just_fits_a_frame_needs_no_blocks() {
        let settings = RenderSettings {
            width: 640,
            height: 360,
            spp: 2,
        };
        let passes = schedule(settings, 2.0 * FRAME_SECONDS);
        assert_eq!(passes, vec![Pass::OneSample, Pass::Full]);
    }

    #[test]
    fn past_the_last_block_its_colour_goes_on() {
        let mut small = Frame::row(vec![Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE]);
        small.width = 2;
        small.height = 2;
        let big = upscale(&small, 3, 8, 7);
        let at = |x: usize, y: usize| big.pixels[y * 8 + x];
        assert_eq!(
            [at(7, 0), at(7, 6), at(0, 6)],
            [Vec3::Y, Vec3::ONE, Vec3::Z]
        );
    }

    #[test]
    fn a_render_within_a_frame_has_no_preview() {
        assert_eq!(schedule(settings(160, 90, 1), 0.01), [Pass::Full]);
        assert_eq!(
            schedule(settings(1920, 1080, 16), FRAME_SECONDS),
            [Pass::Full]
        );
    }

    #[test]
    fn more_samples_than_one_are_previewed_at_one_first() {
        // 0.2 s at 16 spp: one sample a pixel is 12.5 ms, within a frame, so no blocks.
        assert_eq!(
            schedule(settings(160, 90, 16), 0.2),
            [Pass::OneSample, Pass::Full]
        );
        // At one sample already, a render just past a frame needs blocks of 8 only.
        assert_eq!(
            schedule(settings(960, 540, 1), 0.1),
            [Pass::Blocks(8), Pass::Full]
        );
    }

    /// Lesson 06 at depth 16, 16 spp, 1920 x 1080 on two cores: about a minute. One sample per
    /// pixel is near 4 s, blocks of 8 near 60 ms, of 16 near 15 ms: blocks of 16 come first.
    #[test]
    fn the_finest_blocks_that_fit_in_a_frame_are_taken() {
        assert_eq!(
            schedule(settings(1920, 1080, 16), 60.0),
            [Pass::Blocks(16), Pass::OneSample, Pass::Full]
        );
        // Slower than any block fits: the coarsest.
        assert_eq!(
            schedule(settings(1920, 1080, 1), 1.0e4),
            [Pass::Blocks(32), Pass::Full]
        );
        // An image smaller than a block gets no blocks.
        assert_eq!(
            schedule(settings(20, 20, 4), 1.0e4),
            [Pass::OneSample, Pass::Full]
        );
    }

    #[test]
    fn each_pass_renders_at_its_own_size_and_samples() {
        let full = settings(161, 90, 16);
        assert_eq!(Pass::Blocks(8).settings(full), settings(21, 12, 1));
        assert_eq!(Pass::OneSample.settings(full), settings(161, 90, 1));
        assert_eq!(Pass::Full.settings(full), full);
        assert_eq!(Pass::Full.describe(), None);
        assert_eq!(
            Pass::Blocks(16).describe().as_deref(),
            Some("preview 16x16 blocks")
        );
    }

    /// Every pixel of the blown-up frame is its block's, at block sizes 1 to 4 and window
    /// sizes that cut the last blocks off, or run past them.
    #[test]
    fn every_pixel_takes_its_blocks_colour_and_acne() {
        for (n, small_w, small_h, width, height) in [
            (1, 3, 2, 3, 2),
            (2, 3, 2, 6, 4),
            (3, 4, 3, 10, 8),
            (4, 2, 3, 9, 13),
        ] {
            let count = (small_w * small_h) as usize;
            let mut small = Frame::row((0..count).map(|i| Vec3::splat(i as f32)).collect());
            small.width = small_w;
            small.height = small_h;
            small.acne = (0..count).map(|i| i % 3 == 1).collect();
            let big = upscale(&small, n, width, height);
            assert_eq!(
                (big.pixels.len(), big.acne.len()),
                ((width * height) as usize, (width * height) as usize)
            );
            for y in 0..height {
                for x in 0..width {
                    let source =
                        ((y / n).min(small_h - 1) * small_w + (x / n).min(small_w - 1)) as usize;
                    let i = (y * width + x) as usize;
                    assert_eq!(big.pixels[i], small.pixels[source], "{n}: ({x}, {y})");
                    assert_eq!(big.acne[i], small.acne[source], "{n}: ({x}, {y})");
                }
            }
        }
    }

    #[test]
    fn blocks_are_blown_up_to_the_window_by_nearest_neighbour() {
        // 2 x 2 blocks of 3 x 3 pixels, shown 5 x 4: the last block is cut off.
        let mut small = Frame::row(vec![Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE]);
        small.width = 2;
        small.height = 2;
        small.acne[3] = true;
        let big = upscale(&small, 3, 5, 4);
        assert_eq!((big.width, big.height), (5, 4));
        let at = |x: usize, y: usize| big.pixels[y * 5 + x];
        assert_eq!(
            [at(0, 0), at(2, 2), at(3, 0), at(4, 2)],
            [Vec3::X, Vec3::X, Vec3::Y, Vec3::Y]
        );
        assert_eq!([at(0, 3), at(4, 3)], [Vec3::Z, Vec3::ONE]);
        assert_eq!(big.acne.iter().filter(|&&a| a).count(), 2, "only (3..5, 3)");
        assert!(big.acne[3 * 5 + 3] && big.acne[3 * 5 + 4]);
    }
}
