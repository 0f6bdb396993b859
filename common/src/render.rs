//! The parallel renderer: pixels spread over all cores, the same pixels whatever the number
//! of threads, and counts of every ray cast.

use std::time::Instant;

use anyhow::{Context, Result};
use glam::Vec3;
use rayon::prelude::*;
use serde::Serialize;

use crate::camera::Camera;
use crate::ray::{Ray, RayKind};
use crate::scene::Scene;

/// Counts of rays cast, by kind, and of self-intersections found.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct RayStats {
    pub camera: u64,
    pub reflection: u64,
    pub refraction: u64,
    pub shadow: u64,
    /// Rays that found, at a tiny distance, the surface they were leaving
    /// ([`Scene::is_self_hit`]).
    pub self_hits: u64,
}

impl RayStats {
    pub fn count(&mut self, kind: RayKind) {
        match kind {
            RayKind::Camera => self.camera += 1,
            RayKind::Reflection => self.reflection += 1,
            RayKind::Refraction => self.refraction += 1,
            RayKind::Shadow => self.shadow += 1,
        }
    }

    /// Every ray cast, of any kind.
    pub fn total(&self) -> u64 {
        self.camera + self.reflection + self.refraction + self.shadow
    }

    fn add(mut self, other: RayStats) -> RayStats {
        self.camera += other.camera;
        self.reflection += other.reflection;
        self.refraction += other.refraction;
        self.shadow += other.shadow;
        self.self_hits += other.self_hits;
        self
    }
}

/// Image size and samples per pixel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RenderSettings {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel: 1 samples the pixel centre; N > 1 takes N stratified, jittered
    /// samples with a fixed seed per pixel, so renders stay deterministic.
    pub spp: u32,
}

/// A rendered image: linear radiance per pixel, which pixels suffered self-intersection, and
/// what it cost.
#[derive(Clone, Debug)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Row-major, top row first; the mean of the pixel's samples, not clamped.
    pub pixels: Vec<Vec3>,
    /// `acne[i]` is true when some ray traced for pixel `i` hit its own surface.
    pub acne: Vec<bool>,
    pub stats: RayStats,
    /// Wall-clock time of the render.
    pub seconds: f64,
}

impl Frame {
    /// Pixels whose radiance is NaN or infinite.
    pub fn nan_pixels(&self) -> usize {
        self.pixels.iter().filter(|p| !p.is_finite()).count()
    }

    /// Pixels in which some ray hit its own surface.
    pub fn acne_pixels(&self) -> usize {
        self.acne.iter().filter(|&&a| a).count()
    }

    /// Millions of rays (of every kind) per second of wall-clock time.
    pub fn mrays_per_second(&self) -> f64 {
        self.stats.total() as f64 / self.seconds.max(1e-9) / 1e6
    }
}

/// Renders with a pool of worker threads, made once and reused for every frame.
pub struct Renderer {
    pool: rayon::ThreadPool,
}

impl Renderer {
    /// A renderer with `threads` workers, or one per core.
    pub fn new(threads: Option<usize>) -> Result<Self> {
        let mut builder = rayon::ThreadPoolBuilder::new();
        if let Some(threads) = threads {
            builder = builder.num_threads(threads);
        }
        let pool = builder.build().context("cannot start the render threads")?;
        Ok(Renderer { pool })
    }

    pub fn threads(&self) -> usize {
        self.pool.current_num_threads()
    }

    /// Renders `scene`, asking `trace` for the radiance along each camera ray.
    ///
    /// Each pixel depends only on its own coordinates (its sample positions come from a hash
    /// of them), so the image is the same whatever the thread count or scheduling.
    pub fn render<F>(&self, scene: &Scene, settings: RenderSettings, trace: F) -> Frame
    where
        F: Fn(&Scene, &Ray, &mut RayStats) -> Vec3 + Sync,
    {
        let RenderSettings { width, height, spp } = settings;
        let camera = Camera::new(&scene.camera, width, height);
        let start = Instant::now();
        let mut pixels = vec![Vec3::ZERO; (width * height) as usize];
        let mut acne = vec![false; pixels.len()];
        let stats = self.pool.install(|| {
            pixels
                .par_chunks_mut(width as usize)
                .zip(acne.par_chunks_mut(width as usize))
                .enumerate()
                .map(|(y, (row, row_acne))| {
                    let mut stats = RayStats::default();
                    for (x, (pixel, pixel_acne)) in row.iter_mut().zip(row_acne).enumerate() {
                        let self_hits_before = stats.self_hits;
                        let mut sum = Vec3::ZERO;
                        for sample in 0..spp {
                            let (dx, dy) = sample_offset(x as u32, y as u32, sample, spp);
                            let u = (x as f32 + dx) / width as f32;
                            let v = (y as f32 + dy) / height as f32;
                            sum += trace(scene, &camera.ray(u, v), &mut stats);
                        }
                        *pixel = sum / spp as f32;
                        *pixel_acne = stats.self_hits > self_hits_before;
                    }
                    stats
                })
                .reduce(RayStats::default, RayStats::add)
        });
        Frame {
            width,
            height,
            spp,
            pixels,
            acne,
            stats,
            seconds: start.elapsed().as_secs_f64(),
        }
    }
}

/// Where, inside pixel `(x, y)`, sample `sample` of `spp` lies, each coordinate in [0, 1).
///
/// One sample sits at the centre. Several are stratified: the pixel is cut into a grid of
/// `ceil(sqrt(spp))` columns, filled row by row, and each sample is jittered within its cell
/// by a hash of `(x, y, sample)`.
pub fn sample_offset(x: u32, y: u32, sample: u32, spp: u32) -> (f32, f32) {
    if spp <= 1 {
        return (0.5, 0.5);
    }
    let columns = (spp as f32).sqrt().ceil() as u32;
    let rows = spp.div_ceil(columns);
    let (cell_x, cell_y) = (sample % columns, sample / columns);
    let seed = hash(hash(hash(x) ^ y) ^ sample);
    let jitter_x = unit_float(seed);
    let jitter_y = unit_float(hash(seed));
    (
        (cell_x as f32 + jitter_x) / columns as f32,
        (cell_y as f32 + jitter_y) / rows as f32,
    )
}

/// A 32-bit integer hash (the "lowbias32" mixer): deterministic, well spread.
fn hash(mut v: u32) -> u32 {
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
    fn samples_are_stratified_inside_the_pixel() {
        for spp in [2_u32, 4, 5, 9, 16] {
            let columns = (spp as f32).sqrt().ceil() as u32;
            let rows = spp.div_ceil(columns);
            for sample in 0..spp {
                let (dx, dy) = sample_offset(7, 11, sample, spp);
                assert!((0.0..1.0).contains(&dx) && (0.0..1.0).contains(&dy));
                let cell = ((dx * columns as f32) as u32, (dy * rows as f32) as u32);
                assert_eq!(cell, (sample % columns, sample / columns), "spp {spp}");
            }
        }
    }

    #[test]
    fn samples_differ_between_pixels_but_not_between_calls() {
        assert_eq!(sample_offset(1, 2, 3, 4), sample_offset(1, 2, 3, 4));
        assert_ne!(sample_offset(1, 2, 3, 4), sample_offset(2, 1, 3, 4));
    }
}
