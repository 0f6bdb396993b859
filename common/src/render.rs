//! The parallel renderer: pixels spread over all cores, the same pixels whatever the number
//! of threads, and counts of every ray cast.

use std::borrow::Cow;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, mpsc};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use glam::Vec3;
use rayon::prelude::*;

use crate::camera::Camera;
pub use crate::estimate::{
    Budget, CostEstimate, ESTIMATE_BUDGET, ESTIMATE_RAYS, ESTIMATE_REFINEMENTS, ESTIMATE_SAMPLES,
    TooCostly, busiest_thread, duration_words,
};
use crate::meter::{Gauge, progress_line, to_go};
use crate::progress::{self, Progress};
use crate::ray::Ray;
pub use crate::sampling::{RenderSettings, camera_ray, sample_offset, strata};
use crate::scene::Scene;
use crate::stats::RayStats;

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
    /// A frame one pixel high holding `pixels`, with no acne and no ray counts: what code
    /// that measures frames (comparisons, charts) is tested on.
    pub fn row(pixels: Vec<Vec3>) -> Frame {
        Frame {
            width: pixels.len() as u32,
            height: 1,
            spp: 1,
            acne: vec![false; pixels.len()],
            pixels,
            stats: RayStats::default(),
            seconds: 0.0,
        }
    }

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

/// The default `--max-rays`: a render estimated to cast more is refused. At the 15 to 30 million
/// rays per second of two cores, ten minutes or so.
pub const MAX_RAYS: f64 = 1.0e10;
/// A render that runs longer than this reports its progress on stderr, and one estimated to
/// take longer says so before it starts.
pub const PROGRESS_AFTER: Duration = Duration::from_secs(3);
/// How often a long render reports its progress.
pub const PROGRESS_EVERY: Duration = Duration::from_secs(5);

/// Renders with a pool of worker threads, made once and reused for every frame.
pub struct Renderer {
    pool: rayon::ThreadPool,
    /// The name long renders report their progress under; none, no reports.
    progress: Option<&'static str>,
    /// A task of many renders (a sweep, a chart) that every render finished counts towards
    /// ([`Renderer::task`]): its bar stands for theirs.
    task: Mutex<Option<Task>>,
}

/// A task of many renders: how many are done and the rays they have cast (added to as they
/// go, by every render of the task), and the thread that shows its progress.
struct Task {
    renders: Arc<AtomicU64>,
    rays: Arc<AtomicU64>,
    /// Hung up, the reporter stops; then the thread is waited for.
    reporter: Option<(mpsc::Sender<()>, std::thread::JoinHandle<()>)>,
}

/// While alive, every render of its renderer counts towards its task; dropped, the task's
/// bar or progress lines stop.
pub struct TaskGuard<'a>(&'a Renderer);

impl Drop for TaskGuard<'_> {
    fn drop(&mut self) {
        let task = self.0.task.lock().ok().and_then(|mut task| task.take());
        if let Some((stop, thread)) = task.and_then(|task| task.reporter) {
            drop(stop);
            let _ = thread.join();
        }
    }
}

impl Renderer {
    /// A renderer with `threads` workers, or one per core.
    pub fn new(threads: Option<usize>) -> Result<Self> {
        let mut builder = rayon::ThreadPoolBuilder::new();
        if let Some(threads) = threads {
            builder = builder.num_threads(threads);
        }
        let pool = builder.build().context("cannot start the render threads")?;
        Ok(Renderer {
            pool,
            progress: None,
            task: Mutex::new(None),
        })
    }

    /// The same renderer, reporting on stderr, under `name`, the progress of every render that
    /// runs longer than [`PROGRESS_AFTER`].
    pub fn reporting_progress(mut self, name: &'static str) -> Self {
        self.progress = Some(name);
        self
    }

    /// Starts a task of about `renders` renders, called `what` ("lesson02_epsilon: --sweep"):
    /// until the guard is dropped, each render finished counts towards it, and on a terminal
    /// its bar (once it has run a second) shows how many are done, instead of a bar for each.
    pub fn task(&self, what: impl Into<Cow<'static, str>>, renders: u64) -> TaskGuard<'_> {
        self.start_task(what.into(), renders, None)
    }

    /// [`Renderer::task`] of renders estimated to cast `estimate` in all (the sum of theirs):
    /// its progress is then of rays, with one time to go for all of it, on a bar on a
    /// terminal, else (when reporting progress) in a line after [`PROGRESS_AFTER`] and every
    /// [`PROGRESS_EVERY`], instead of each render's.
    pub fn task_estimated(
        &self,
        what: impl Into<Cow<'static, str>>,
        renders: u64,
        estimate: CostEstimate,
    ) -> TaskGuard<'_> {
        self.start_task(what.into(), renders, Some(estimate))
    }

    fn start_task(
        &self,
        what: Cow<'static, str>,
        all: u64,
        estimate: Option<CostEstimate>,
    ) -> TaskGuard<'_> {
        let (renders, rays) = (Arc::new(AtomicU64::new(0)), Arc::new(AtomicU64::new(0)));
        let gauge = {
            let (renders, rays) = (renders.clone(), rays.clone());
            move || Gauge {
                rays: rays.load(Ordering::Relaxed),
                expected: estimate,
                done: renders.load(Ordering::Relaxed),
                all,
                parts: "renders",
            }
        };
        let (stop, stopped) = mpsc::channel::<()>();
        let reporter = if progress::enabled() {
            Some(std::thread::spawn(move || show_bar(what, gauge, stopped)))
        } else if self.progress.is_some() {
            Some(std::thread::spawn(move || {
                report_progress(
                    (PROGRESS_AFTER, PROGRESS_EVERY),
                    stopped,
                    |seconds| progress_line(&what, &gauge(), seconds),
                    |line| crate::note!("{line}"),
                )
            }))
        } else {
            None
        };
        if let Ok(mut task) = self.task.lock() {
            *task = Some(Task {
                renders,
                rays,
                reporter: reporter.map(|thread| (stop, thread)),
            });
        }
        TaskGuard(self)
    }

    /// Counts one render done towards the task, if there is one.
    fn count_towards_task(&self) {
        if let Ok(task) = self.task.lock()
            && let Some(task) = task.as_ref()
        {
            task.renders.fetch_add(1, Ordering::Relaxed);
        }
    }

    /// How many renders the running task has counted; `None` without a task.
    pub fn task_renders(&self) -> Option<u64> {
        let task = self.task.lock().ok()?;
        task.as_ref()
            .map(|task| task.renders.load(Ordering::Relaxed))
    }

    /// How many rays the running task's renders have counted so far; `None` without a task.
    pub fn task_rays(&self) -> Option<u64> {
        let task = self.task.lock().ok()?;
        task.as_ref().map(|task| task.rays.load(Ordering::Relaxed))
    }

    /// The running task's count of rays, which its renders add to.
    fn task_ray_counter(&self) -> Option<Arc<AtomicU64>> {
        let task = self.task.lock().ok()?;
        task.as_ref().map(|task| task.rays.clone())
    }

    /// Whether a task is running.
    #[cfg(test)]
    fn in_task(&self) -> bool {
        self.task.lock().is_ok_and(|task| task.is_some())
    }

    /// Estimates what `render` with these arguments will cost, on this thread, from a
    /// sample of about [`ESTIMATE_SAMPLES`] camera rays spread over the image (every pixel of
    /// a smaller one), refined where the cost changes, at most [`ESTIMATE_RAYS`] rays in all
    /// ([`crate::estimate`] says how). The sample's rays per pixel, times the samples of the
    /// whole image, is the estimate; at the rate the sample ran at, the time the busiest thread
    /// takes ([`busiest_thread`]) is its time.
    pub fn estimate<F>(&self, scene: &Scene, settings: RenderSettings, trace: F) -> CostEstimate
    where
        F: Fn(&Scene, &Ray, &mut RayStats) -> Vec3,
    {
        self.estimate_within_budget(scene, settings, trace, ESTIMATE_BUDGET)
    }

    /// [`Renderer::estimate`] within another `budget` (a test's smaller one, to see how it
    /// fares when its rays run out).
    pub fn estimate_within_budget<F>(
        &self,
        scene: &Scene,
        settings: RenderSettings,
        trace: F,
        budget: Budget,
    ) -> CostEstimate
    where
        F: Fn(&Scene, &Ray, &mut RayStats) -> Vec3,
    {
        let sampled = crate::estimate::sample(scene, settings, &trace, budget);
        let rate = sampled.seconds / sampled.rays_cast.max(1) as f64;
        let busiest = busiest_thread(sampled.rays, sampled.heaviest_row, self.threads());
        CostEstimate {
            rays: sampled.rays,
            // Said to the user only; no decision reads it (refusals go by rays).
            seconds: rate * busiest,
            busiest_rays: busiest,
            at_least: sampled.at_least,
            extrapolated: None,
        }
    }

    /// Runs `work` on the renderer's threads (rayon's parallel iterators inside it use them).
    pub fn in_pool<R: Send>(&self, work: impl FnOnce() -> R + Send) -> R {
        self.pool.install(work)
    }

    /// The number of render threads.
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
        self.render_rows(
            scene,
            settings,
            trace,
            &AtomicBool::new(false),
            (&AtomicU64::new(0), &AtomicU64::new(0)),
            None,
        )
    }

    /// [`Renderer::render`] of a render estimated to cast `estimate`: its progress is then of
    /// the rays cast against the estimate, and so is its time to go.
    pub fn render_estimated<F>(
        &self,
        scene: &Scene,
        settings: RenderSettings,
        trace: F,
        estimate: &CostEstimate,
    ) -> Frame
    where
        F: Fn(&Scene, &Ray, &mut RayStats) -> Vec3 + Sync,
    {
        self.render_rows(
            scene,
            settings,
            trace,
            &AtomicBool::new(false),
            (&AtomicU64::new(0), &AtomicU64::new(0)),
            Some(estimate),
        )
    }

    /// [`Renderer::render`], given up as soon as `cancel` is set: `None` then. The window sets
    /// it when a key makes the running render pointless. It is read once per row, before the
    /// row starts, so a cancelled render stops within a row's time and an uncancelled one
    /// costs one relaxed load a row more, and gives exactly the pixels of `render`.
    pub fn render_unless<F>(
        &self,
        scene: &Scene,
        settings: RenderSettings,
        trace: F,
        cancel: &AtomicBool,
    ) -> Option<Frame>
    where
        F: Fn(&Scene, &Ray, &mut RayStats) -> Vec3 + Sync,
    {
        let uncounted = (&AtomicU64::new(0), &AtomicU64::new(0));
        self.render_counting(scene, settings, trace, cancel, uncounted)
    }

    /// [`Renderer::render_unless`], adding to `(pixels_done, rays_done)` as pixels finish
    /// (in batches of a few dozen pixels, or sooner after a costly one), so that whoever
    /// shows the render can say how far it has come.
    pub fn render_counting<F>(
        &self,
        scene: &Scene,
        settings: RenderSettings,
        trace: F,
        cancel: &AtomicBool,
        counts: (&AtomicU64, &AtomicU64),
    ) -> Option<Frame>
    where
        F: Fn(&Scene, &Ray, &mut RayStats) -> Vec3 + Sync,
    {
        let frame = self.render_rows(scene, settings, trace, cancel, counts, None);
        // Rows skipped after the flag was set are black: such a frame is never handed out.
        (!cancel.load(Ordering::Relaxed)).then_some(frame)
    }

    /// The render itself; rows that start once `cancel` is set are skipped. The pixels done
    /// and the rays cast so far are added to `(pixels_done, rays_done)` as they come (in
    /// batches), and so are the rays to the task's count, in a task. Its progress is of the
    /// rays cast against `estimate`, or without one of the pixels done.
    fn render_rows<F>(
        &self,
        scene: &Scene,
        settings: RenderSettings,
        trace: F,
        cancel: &AtomicBool,
        (pixels_done, rays_done): (&AtomicU64, &AtomicU64),
        estimate: Option<&CostEstimate>,
    ) -> Frame
    where
        F: Fn(&Scene, &Ray, &mut RayStats) -> Vec3 + Sync,
    {
        let RenderSettings { width, height, spp } = settings;
        let camera = Camera::new(&scene.camera, width, height);
        // Camera rays start in whatever transparent objects surround the camera.
        let camera_media = scene.media_at(scene.camera.position);
        let start = Instant::now();
        let mut pixels = vec![Vec3::ZERO; (width * height) as usize];
        let mut acne = vec![false; pixels.len()];
        let (finished, reporter) = mpsc::channel::<()>();
        // A task's count of rays too, if in one.
        let task_rays = self.task_ray_counter();
        let stats = std::thread::scope(|scope| {
            // A task's progress stands for its renders'.
            if let Some(name) = self.progress
                && task_rays.is_none()
            {
                let all = width as u64 * height as u64;
                let expected = estimate.copied();
                let what = format!("{name}: rendering");
                let gauge = move || Gauge {
                    rays: rays_done.load(Ordering::Relaxed),
                    expected,
                    done: pixels_done.load(Ordering::Relaxed),
                    all,
                    parts: "pixels",
                };
                if progress::enabled() {
                    scope.spawn(move || show_bar(what.into(), gauge, reporter));
                } else {
                    scope.spawn(move || {
                        report_progress(
                            (PROGRESS_AFTER, PROGRESS_EVERY),
                            reporter,
                            |seconds| progress_line(&what, &gauge(), seconds),
                            |line| crate::note!("{line}"),
                        )
                    });
                }
            }
            let stats = self.pool.install(|| {
                pixels
                    .par_chunks_mut(width as usize)
                    .zip(acne.par_chunks_mut(width as usize))
                    .enumerate()
                    .map(|(y, (row, row_acne))| {
                        let mut stats = RayStats::default();
                        if cancel.load(Ordering::Relaxed) {
                            return stats;
                        }
                        let mut rays_told = 0;
                        for (x, (pixel, pixel_acne)) in row.iter_mut().zip(row_acne).enumerate() {
                            let self_hits_before = stats.self_hits;
                            let mut sum = Vec3::ZERO;
                            for sample in 0..spp {
                                let ray = camera_ray(
                                    &camera,
                                    &camera_media,
                                    settings,
                                    x as u32,
                                    y as u32,
                                    sample,
                                );
                                sum += trace(scene, &ray, &mut stats);
                            }
                            *pixel = sum / spp as f32;
                            *pixel_acne = stats.self_hits > self_hits_before;
                            // Told in batches: an atomic add per pixel would cost more
                            // than a cheap pixel.
                            // (Only the progress lines read the count: `tests/hostile.rs`
                            // checks that the first of them counts pixels done. `>=` for
                            // `>` would add nothing more: an equivalent mutant.)
                            let finished = pixels_to_report(x as u32, width);
                            if finished > 0 {
                                pixels_done.fetch_add(finished, Ordering::Relaxed);
                            }
                            // Rays as pixels are told, or sooner after a costly pixel: the
                            // costs of pixels differ a millionfold. (Telling more often, as
                            // `<` for `>=` or `+` for the first `-` below would, changes no
                            // count, only how many atomic adds it takes: equivalent mutants.)
                            let rays = stats.total();
                            if finished > 0 || rays - rays_told >= RAYS_BATCH {
                                rays_done.fetch_add(rays - rays_told, Ordering::Relaxed);
                                if let Some(task_rays) = &task_rays {
                                    task_rays.fetch_add(rays - rays_told, Ordering::Relaxed);
                                }
                                rays_told = rays;
                            }
                        }
                        stats
                    })
                    .reduce(RayStats::default, RayStats::merge)
            });
            drop(finished); // the reporter stops at once
            stats
        });
        let seconds = start.elapsed().as_secs_f64();
        self.count_towards_task();
        Frame {
            width,
            height,
            spp,
            pixels,
            acne,
            stats,
            seconds,
        }
    }
}

/// How many rays a render thread counts, at most, before it tells the progress reporter
/// (after the pixel in which they pass it).
const RAYS_BATCH: u64 = 1 << 16;

/// How many finished pixels a render thread counts before it tells the progress reporter.
const PROGRESS_BATCH: u32 = 64;

/// How many pixels to report finished once pixel `x` of a row `width` wide is: a batch at the
/// end of every [`PROGRESS_BATCH`], and what is left at the end of the row, else none. Over a
/// row they add up to `width`.
fn pixels_to_report(x: u32, width: u32) -> u64 {
    let batch_ends = x % PROGRESS_BATCH == PROGRESS_BATCH - 1;
    let row_ends = x + 1 == width;
    match (batch_ends, row_ends) {
        (true, _) => PROGRESS_BATCH as u64,
        (false, true) => ((x + 1) % PROGRESS_BATCH) as u64,
        (false, false) => 0,
    }
}

/// A bar on the terminal ([`Progress`]) called `what`, of what `gauge` says, until
/// `finished` hangs up.
fn show_bar(what: Cow<'static, str>, gauge: impl Fn() -> Gauge, finished: mpsc::Receiver<()>) {
    let (length, _) = gauge().bar();
    let mut progress = Progress::new(what, length);
    let start = Instant::now();
    while let Err(mpsc::RecvTimeoutError::Timeout) = finished.recv_timeout(BAR_EVERY) {
        let (gauge, seconds) = (gauge(), start.elapsed().as_secs_f64());
        progress.say(to_go(&gauge, seconds));
        progress.set(gauge.bar().1);
        if gauge.is_past(seconds) {
            progress.set_past();
        }
    }
}

/// How often a bar is brought up to date.
const BAR_EVERY: Duration = Duration::from_millis(100);

/// A long run's progress: nothing for `after`, then `line(seconds so far)` handed to `say`
/// every `every` until `finished` hangs up (a render calls it with [`PROGRESS_AFTER`],
/// [`PROGRESS_EVERY`] and stderr).
fn report_progress(
    (after, every): (Duration, Duration),
    finished: mpsc::Receiver<()>,
    line: impl Fn(f64) -> String,
    mut say: impl FnMut(String),
) {
    let start = Instant::now();
    let mut wait = after;
    while let Err(mpsc::RecvTimeoutError::Timeout) = finished.recv_timeout(wait) {
        say(line(start.elapsed().as_secs_f64()));
        wait = every;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn progress_is_said_after_a_while_and_then_regularly_until_the_render_ends() {
        let done = AtomicU64::new(0);
        let (finished, reporter) = mpsc::channel::<()>();
        let mut lines = Vec::new();
        std::thread::scope(|scope| {
            let reporting = scope.spawn(|| {
                let times = (Duration::from_millis(40), Duration::from_millis(20));
                let gauge = || Gauge {
                    rays: 0,
                    expected: None,
                    done: done.load(Ordering::Relaxed),
                    all: 200,
                    parts: "pixels",
                };
                let line = |seconds| progress_line("rendering", &gauge(), seconds);
                report_progress(times, reporter, line, |line| lines.push(line));
            });
            std::thread::sleep(Duration::from_millis(20));
            done.store(50, Ordering::Relaxed);
            std::thread::sleep(Duration::from_millis(90));
            drop(finished);
            reporting.join().unwrap();
        });
        // Silent for the first 40 ms, then one line every 20 ms, stopping when told.
        assert!((2..=5).contains(&lines.len()), "{lines:?}");
        assert!(
            lines[0].starts_with("rendering: 25 % of the pixels after 0.0"),
            "{lines:?}"
        );
        assert!(
            lines.iter().all(|line| line.ends_with("to go")),
            "{lines:?}"
        );
    }

    #[test]
    fn finished_pixels_are_reported_in_batches_that_add_up_to_the_row() {
        for width in [1, 5, 63, 64, 65, 128, 200, 960] {
            let reports: Vec<u64> = (0..width).map(|x| pixels_to_report(x, width)).collect();
            assert_eq!(reports.iter().sum::<u64>(), width as u64, "width {width}");
            // Never more than a batch apart, and never more than a batch at once.
            let told: Vec<usize> = (0..reports.len()).filter(|&x| reports[x] > 0).collect();
            assert_eq!(
                told.last(),
                Some(&(width as usize - 1)),
                "the row's end is told"
            );
            assert!(
                told.windows(2).all(|w| w[1] - w[0] <= 64),
                "width {width}: {told:?}"
            );
            assert!(reports.iter().all(|&n| n <= 64));
        }
        assert_eq!(pixels_to_report(63, 960), 64);
        assert_eq!(pixels_to_report(0, 960), 0);
        assert_eq!(pixels_to_report(199, 200), 8);
    }

    /// Rays that depend on where the pixel is: one, one more right of the middle, two more
    /// above it, 2.5 a sample over the image. Every pixel of 40 x 20 is sampled, so its
    /// estimate is exact; 320 x 180 is sampled in cells, refined along the quarters' edges,
    /// so its estimate is within a per mille. A sample taken at the wrong place, or counted
    /// wrong, moves them.
    #[test]
    fn an_estimate_samples_the_image_evenly() {
        let scene = Scene::from_toml(
            "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nvfov = 40\n",
            "empty.toml",
        )
        .unwrap();
        let renderer = Renderer::new(Some(1)).unwrap();
        let by_place = |scene: &Scene, ray: &Ray, stats: &mut RayStats| {
            let extra = u32::from(ray.dir.x > 0.0) + 2 * u32::from(ray.dir.y > 0.0);
            for _ in 0..1 + extra {
                scene.cast(ray, f32::INFINITY, stats);
            }
            Vec3::ZERO
        };
        for (width, height, spp) in [(320, 180, 1), (320, 180, 3), (40, 20, 2)] {
            let settings = RenderSettings { width, height, spp };
            let estimate = renderer.estimate(&scene, settings, by_place);
            let samples = (width * height * spp) as f64;
            if width * height <= ESTIMATE_SAMPLES as u32 {
                assert_eq!(estimate.rays, 2.5 * samples, "{width} x {height} x {spp}");
            }
            let off = (estimate.rays / (2.5 * samples) - 1.0).abs();
            assert!(off < 1e-3, "{width} x {height} x {spp}: {estimate:?}");
        }
    }

    #[test]
    fn an_estimate_counts_the_rays_of_its_sample_and_scales_them_to_the_image() {
        let scene = Scene::from_toml(
            "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nvfov = 40\n",
            "empty.toml",
        )
        .unwrap();
        let renderer = Renderer::new(Some(2)).unwrap();
        let settings = RenderSettings {
            width: 320,
            height: 180,
            spp: 4,
        };
        // Three rays a sample, whatever the pixel.
        let three = |scene: &Scene, ray: &Ray, stats: &mut RayStats| {
            for _ in 0..3 {
                scene.cast(ray, f32::INFINITY, stats);
            }
            Vec3::ZERO
        };
        let estimate = renderer.estimate(&scene, settings, three);
        assert_eq!(estimate.rays, 3.0 * 320.0 * 180.0 * 4.0);
        assert!(!estimate.at_least);
        assert!(
            estimate.seconds > 0.0 && estimate.seconds < 1.0,
            "{estimate:?}"
        );
        // A sample that needs more than its budget stops at it, and says "at least".
        let endless = |scene: &Scene, ray: &Ray, stats: &mut RayStats| {
            while stats.total() < stats.ray_limit {
                scene.cast(ray, f32::INFINITY, stats);
            }
            // Past the limit the scene answers nothing, and counts nothing.
            assert!(scene.cast(ray, f32::INFINITY, stats).is_none());
            assert_eq!(stats.total(), stats.ray_limit);
            Vec3::ZERO
        };
        let estimate = renderer.estimate(&scene, settings, endless);
        assert!(estimate.at_least);
        assert!(
            estimate.rays >= ESTIMATE_RAYS as f64 * 320.0 * 180.0 * 4.0,
            "{estimate:?}"
        );
        assert_eq!(
            estimate.to_string().split(", ").next(),
            Some(format!("at least {:.1e} rays", estimate.rays).as_str())
        );
    }

    /// A camera at the origin looking down −Z, 90° vertical field of view, and nothing else.
    fn empty_scene() -> Scene {
        let source = r#"
            [camera]
            position = [0.0, 0.0, 0.0]
            look_at  = [0.0, 0.0, -1.0]
            vfov     = 90.0
        "#;
        Scene::from_toml(source, "empty.toml").unwrap()
    }

    /// Every pixel and every ray a render casts is told to its counts as it goes (and to
    /// its task's, in one): cheap pixels in batches of a row's end, costly ones within a
    /// pixel of passing a batch of rays.
    #[test]
    fn a_render_tells_every_pixel_and_ray_it_finishes() {
        let scene = empty_scene();
        let renderer = Renderer::new(Some(2)).unwrap();
        // One ray a sample, and 100 000 more in the pixels of the right half.
        let trace = |scene: &Scene, ray: &Ray, stats: &mut RayStats| {
            let rays = if ray.dir.x > 0.0 { 100_001 } else { 1 };
            for _ in 0..rays {
                scene.cast(ray, f32::INFINITY, stats);
            }
            Vec3::ZERO
        };
        for (width, height, spp) in [(130, 3, 1), (6, 4, 3)] {
            let settings = RenderSettings { width, height, spp };
            let (pixels, rays) = (AtomicU64::new(0), AtomicU64::new(0));
            let cancel = AtomicBool::new(false);
            let _task = renderer.task("a sweep", 2);
            let frame =
                renderer.render_rows(&scene, settings, trace, &cancel, (&pixels, &rays), None);
            let total = frame.stats.total();
            assert!(total > 100_000, "{total}");
            assert_eq!(pixels.load(Ordering::Relaxed), (width * height) as u64);
            assert_eq!(rays.load(Ordering::Relaxed), total, "{width}x{height}");
            renderer.render(&scene, settings, trace);
            assert_eq!(
                renderer.task_rays(),
                Some(2 * total),
                "both renders, to the task"
            );
        }
        assert_eq!(renderer.task_rays(), None, "no task");
    }

    /// A render's time, estimated, is the sample's time per ray times the render's rays,
    /// shared among the threads: a sample of every pixel of 16 x 16, each one ray and at least
    /// a millisecond, says on two threads half of what the sample took: at least 0.128 s, and
    /// no more than half the estimate's own time.
    #[test]
    fn an_estimate_s_time_is_the_sample_s_rate_shared_among_the_threads() {
        let scene = empty_scene();
        let slow = |scene: &Scene, ray: &Ray, stats: &mut RayStats| {
            std::thread::sleep(Duration::from_millis(1));
            scene.cast(ray, f32::INFINITY, stats);
            Vec3::ZERO
        };
        let settings = RenderSettings {
            width: 16,
            height: 16,
            spp: 1,
        };
        let renderer = Renderer::new(Some(2)).unwrap();
        let start = Instant::now();
        let two = renderer.estimate(&scene, settings, slow);
        let took = start.elapsed().as_secs_f64();
        assert_eq!(two.rays, 256.0);
        assert!(
            (0.128..=took / 2.0).contains(&two.seconds),
            "{two:?} in {took} s"
        );
    }

    #[test]
    fn renders_count_towards_a_task_only_while_its_guard_lives() {
        let scene = empty_scene();
        let settings = RenderSettings {
            width: 2,
            height: 2,
            spp: 1,
        };
        let renderer = Renderer::new(Some(1)).unwrap();
        let trace = |_: &Scene, ray: &Ray, _: &mut RayStats| ray.dir;
        assert_eq!((renderer.task_renders(), renderer.in_task()), (None, false));
        renderer.render(&scene, settings, trace);
        {
            let _task = renderer.task("a sweep", 3);
            assert_eq!(
                (renderer.task_renders(), renderer.in_task()),
                (Some(0), true)
            );
            for done in 1..=3 {
                renderer.render(&scene, settings, trace);
                assert_eq!(renderer.task_renders(), Some(done));
            }
        }
        assert_eq!((renderer.task_renders(), renderer.in_task()), (None, false));
        renderer.render(&scene, settings, trace);
        assert_eq!(renderer.task_renders(), None, "no task, nothing counted");
    }

    #[test]
    fn each_pixel_traces_the_ray_through_its_centre() {
        let scene = empty_scene();
        let settings = RenderSettings {
            width: 4,
            height: 3,
            spp: 1,
        };
        let frame = Renderer::new(Some(2))
            .unwrap()
            .render(&scene, settings, |_, ray, _| ray.dir);
        assert_eq!((frame.width, frame.height, frame.spp), (4, 3, 1));
        assert_eq!(frame.pixels.len(), 12);
        // 90° vertical over 3 rows: tan(45°) = 1 at the top edge, so the image plane one unit
        // away spans y from 1 to −1 and, at 4:3, x from −4/3 to 4/3.
        for y in 0..3 {
            for x in 0..4 {
                let on_plane = Vec3::new(
                    -4.0 / 3.0 + (x as f32 + 0.5) * (8.0 / 3.0) / 4.0,
                    1.0 - (y as f32 + 0.5) * 2.0 / 3.0,
                    -1.0,
                );
                let pixel = frame.pixels[y * 4 + x];
                assert!(
                    (pixel - on_plane.normalize()).length() < 1e-6,
                    "({x}, {y}): {pixel}"
                );
            }
        }
    }

    #[test]
    fn a_pixel_is_the_mean_of_its_samples_and_every_ray_is_counted() {
        let scene = empty_scene();
        let settings = RenderSettings {
            width: 5,
            height: 3,
            spp: 4,
        };
        let frame = Renderer::new(Some(2)).unwrap().render(
            &scene,
            settings,
            |_, ray, stats: &mut RayStats| {
                stats.count(ray);
                Vec3::new(1.0, 2.0, 0.5)
            },
        );
        assert!(frame.pixels.iter().all(|&p| p == Vec3::new(1.0, 2.0, 0.5)));
        // 5 × 3 pixels × 4 samples, every one a camera ray at depth 0, from every row.
        assert_eq!(frame.stats.camera, 60);
        assert_eq!(frame.stats.depths(), [60]);
        assert_eq!(frame.nan_pixels(), 0);
        assert_eq!(frame.acne_pixels(), 0);
    }

    #[test]
    fn acne_marks_exactly_the_pixels_whose_rays_hit_themselves() {
        let scene = empty_scene();
        let settings = RenderSettings {
            width: 4,
            height: 2,
            spp: 1,
        };
        // Only rays into the right half of the picture report a self-hit.
        let frame = Renderer::new(Some(1)).unwrap().render(
            &scene,
            settings,
            |_, ray, stats: &mut RayStats| {
                if ray.dir.x > 0.0 {
                    stats.self_hits += 1;
                }
                Vec3::ZERO
            },
        );
        let right_half = [false, false, true, true];
        let expected: Vec<bool> = (0..2).flat_map(|_| right_half).collect();
        assert_eq!(frame.acne, expected);
        assert_eq!(frame.acne_pixels(), 4);
        assert_eq!(frame.stats.self_hits, 4);
    }

    #[test]
    fn frames_count_bad_pixels_and_rays_per_second() {
        let stats = RayStats {
            camera: 1_500_000,
            shadow: 500_000,
            ..RayStats::default()
        };
        let frame = Frame {
            width: 4,
            height: 1,
            spp: 1,
            pixels: vec![
                Vec3::ONE,
                Vec3::new(f32::NAN, 0.0, 0.0),
                Vec3::new(0.0, f32::INFINITY, 0.0),
                Vec3::ZERO,
            ],
            acne: vec![true, false, true, true],
            stats,
            seconds: 0.5,
        };
        assert_eq!(frame.nan_pixels(), 2);
        assert_eq!(frame.acne_pixels(), 3);
        // 2 million rays in half a second.
        assert_eq!(frame.mrays_per_second(), 4.0);
    }

    /// A render whose flag is never set gives exactly `render`'s pixels; one whose flag is set
    /// gives nothing, and stops: no row starts after the flag is seen.
    #[test]
    fn a_cancelled_render_stops_and_an_uncancelled_one_is_the_same_render() {
        let scene = empty_scene();
        let settings = RenderSettings {
            width: 6,
            height: 40,
            spp: 3,
        };
        let renderer = Renderer::new(Some(1)).unwrap();
        let trace = |_: &Scene, ray: &Ray, stats: &mut RayStats| {
            stats.count(ray);
            ray.dir
        };
        let whole = renderer.render(&scene, settings, trace);
        let kept = renderer
            .render_unless(&scene, settings, trace, &AtomicBool::new(false))
            .expect("not cancelled");
        assert_eq!(kept.pixels, whole.pixels);
        assert_eq!(kept.stats, whole.stats);
        // The first sample cancels: the row it is in finishes, no other row is traced.
        let cancel = AtomicBool::new(false);
        let traced = AtomicU64::new(0);
        let cancelling = |_: &Scene, ray: &Ray, _: &mut RayStats| {
            traced.fetch_add(1, Ordering::Relaxed);
            cancel.store(true, Ordering::Relaxed);
            ray.dir
        };
        assert!(
            renderer
                .render_unless(&scene, settings, cancelling, &cancel)
                .is_none()
        );
        assert_eq!(
            traced.load(Ordering::Relaxed),
            6 * 3,
            "one row of 6 pixels, 3 samples"
        );
    }

    #[test]
    fn the_renderer_has_the_threads_asked_for() {
        assert_eq!(Renderer::new(Some(3)).unwrap().threads(), 3);
    }
}
