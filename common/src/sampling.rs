//! Where a render samples: the image's size and samples per pixel, each sample's place in
//! its pixel (stratified, jittered by a hash, the same every run), and its camera ray.

use crate::camera::Camera;
use crate::medium::Media;
use crate::ray::Ray;

/// Image size and samples per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel: 1 samples the pixel centre; N > 1 takes N stratified, jittered
    /// samples with a fixed seed per pixel, so renders stay deterministic.
    pub spp: u32,
}

/// The camera ray of sample `sample` of pixel `(x, y)`, as every render casts it: through the
/// sample's place in the pixel ([`sample_offset`]), starting in `camera_media` (the media
/// around the camera, [`crate::scene::Scene::media_at`]).
#[inline(always)]
pub fn camera_ray(
    camera: &Camera,
    camera_media: &Media,
    settings: RenderSettings,
    x: u32,
    y: u32,
    sample: u32,
) -> Ray {
    let (dx, dy) = sample_offset(x, y, sample, settings.spp);
    let u = (x as f32 + dx) / settings.width as f32;
    let v = (y as f32 + dy) / settings.height as f32;
    camera.ray(u, v).into_media(*camera_media)
}

/// Where, inside pixel `(x, y)`, sample `sample` of `spp` lies, each coordinate in [0, 1).
///
/// One sample sits at the centre. Several are stratified: the pixel is cut into exactly `spp`
/// equal cells, [`strata`] columns by rows, filled row by row, and each sample is jittered within
/// its cell by a hash of `(x, y, sample)`. Every part of the pixel is equally likely to be
/// sampled, for any `spp`, so the pixel's mean is unbiased.
pub fn sample_offset(x: u32, y: u32, sample: u32, spp: u32) -> (f32, f32) {
    if spp <= 1 {
        return (0.5, 0.5);
    }
    let (columns, rows) = strata(spp);
    let (cell_x, cell_y) = (sample % columns, sample / columns);
    let seed = hash(hash(hash(x) ^ y) ^ sample);
    let jitter_x = unit_float(seed);
    let jitter_y = unit_float(hash(seed));
    (
        (cell_x as f32 + jitter_x) / columns as f32,
        (cell_y as f32 + jitter_y) / rows as f32,
    )
}

/// The grid of `spp` cells a pixel is cut into, `(columns, rows)` with `columns × rows = spp`
/// exactly and the cells as near square as `spp` allows: 4 is 2 × 2, 6 is 3 × 2, and a prime
/// such as 7 is 7 strips of 1. A grid with more cells than samples (3 samples on 2 × 2) would
/// leave a cell, a part of the pixel, never sampled.
pub fn strata(spp: u32) -> (u32, u32) {
    let spp = spp.max(1);
    let rows = (1..=spp.isqrt())
        .rev()
        .find(|&rows| spp.is_multiple_of(rows))
        .unwrap_or(1);
    (spp / rows, rows)
}

/// A 32-bit integer hash (the "lowbias32" mixer): deterministic, well spread.
pub(crate) fn hash(mut v: u32) -> u32 {
    v ^= v >> 16;
    v = v.wrapping_mul(0x7feb_352d);
    v ^= v >> 15;
    v = v.wrapping_mul(0x846c_a68b);
    v ^= v >> 16;
    v
}

/// A float in [0, 1) from the top 24 bits of `v`.
fn unit_float(v: u32) -> f32 {
    (v >> 8) as f32 / (1u32 << 24) as f32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_sample_is_the_pixel_centre() {
        assert_eq!(sample_offset(3, 4, 0, 1), (0.5, 0.5));
    }

    #[test]
    fn strata_multiply_to_the_sample_count_and_are_near_square() {
        assert_eq!(strata(1), (1, 1));
        assert_eq!(strata(2), (2, 1));
        assert_eq!(strata(3), (3, 1));
        assert_eq!(strata(4), (2, 2));
        assert_eq!(strata(6), (3, 2));
        assert_eq!(strata(7), (7, 1));
        assert_eq!(strata(12), (4, 3));
        assert_eq!(strata(16), (4, 4));
        for spp in 1..=300 {
            let (columns, rows) = strata(spp);
            assert_eq!(columns * rows, spp);
            assert!(columns >= rows, "spp {spp}");
        }
    }

    /// Every cell of the pixel holds exactly one sample, for any number of samples: no part
    /// of the pixel is left unsampled.
    #[test]
    fn samples_cover_the_pixel_evenly_for_any_count() {
        for spp in 2..=64_u32 {
            let (columns, rows) = strata(spp);
            let mut cells = vec![0; spp as usize];
            for sample in 0..spp {
                let (dx, dy) = sample_offset(7, 11, sample, spp);
                assert!((0.0..1.0).contains(&dx) && (0.0..1.0).contains(&dy));
                let cell = (dx * columns as f32) as u32 + columns * (dy * rows as f32) as u32;
                cells[cell as usize] += 1;
            }
            assert!(cells.iter().all(|&n| n == 1), "spp {spp}: {cells:?}");
        }
    }

    /// Over many pixels, the samples' mean position is the pixel centre and they spread
    /// evenly in each quarter of the pixel (the old grid left a quarter empty at 3 spp).
    #[test]
    fn samples_are_unbiased_over_many_pixels() {
        for spp in [2_u32, 3, 5, 7] {
            let mut quarters = [0u32; 4];
            let (mut sum_x, mut sum_y, mut n) = (0.0f64, 0.0f64, 0.0f64);
            for (x, y) in (0..100).flat_map(|x| (0..40).map(move |y| (x, y))) {
                for sample in 0..spp {
                    let (dx, dy) = sample_offset(x, y, sample, spp);
                    sum_x += dx as f64;
                    sum_y += dy as f64;
                    n += 1.0;
                    quarters[(dx >= 0.5) as usize + 2 * (dy >= 0.5) as usize] += 1;
                }
            }
            assert!((sum_x / n - 0.5).abs() < 0.02, "spp {spp}: x {}", sum_x / n);
            assert!((sum_y / n - 0.5).abs() < 0.02, "spp {spp}: y {}", sum_y / n);
            let expected = n / 4.0;
            for q in quarters {
                assert!(
                    (q as f64 - expected).abs() < 0.1 * expected,
                    "spp {spp}: {quarters:?}"
                );
            }
        }
    }

    /// Reference values of lowbias32, computed independently of this code (in Python).
    #[test]
    fn hash_is_lowbias32() {
        assert_eq!(hash(0), 0);
        assert_eq!(hash(1), 0x6889_90c0);
        assert_eq!(hash(2), 0xd113_2181);
        assert_eq!(hash(0xdead_beef), 0xe628_c683);
        assert_eq!(hash(u32::MAX), 0x6768_824a);
    }

    #[test]
    fn unit_floats_come_from_the_top_24_bits() {
        assert_eq!(unit_float(0), 0.0);
        assert_eq!(unit_float(0xff), 0.0, "the low 8 bits are dropped");
        assert_eq!(unit_float(0x100), 1.0 / 16_777_216.0);
        assert_eq!(unit_float(u32::MAX), 1.0 - 1.0 / 16_777_216.0);
    }

    /// Sample 2 of 4 lies in the bottom-left cell of the 2 × 2 grid, jittered by the hash of
    /// its pixel and index (values computed independently, in Python).
    #[test]
    fn a_sample_lies_in_its_cell_jittered_by_the_hash() {
        let (dx, dy) = sample_offset(7, 11, 2, 4);
        assert!((dx - 0.325_188_93).abs() < 1e-6, "{dx}");
        assert!((dy - 0.595_622_8).abs() < 1e-6, "{dy}");
        let (dx, dy) = sample_offset(5, 3, 3, 4);
        assert!((dx - 0.508_634_6).abs() < 1e-6, "{dx}");
        assert!((dy - 0.683_356_2).abs() < 1e-6, "{dy}");
    }

    #[test]
    fn samples_differ_between_pixels_but_not_between_calls() {
        assert_eq!(sample_offset(1, 2, 3, 4), sample_offset(1, 2, 3, 4));
        assert_ne!(sample_offset(1, 2, 3, 4), sample_offset(2, 1, 3, 4));
    }
}
