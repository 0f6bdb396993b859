//! What a render will cost, judged before it starts from a sample of its camera rays.
//!
//! The costs of pixels differ by a factor of a million (a pixel of sky casts one ray, one
//! through a diamond a tree of millions), and a sample must find the rare costly ones:
//! - the picture is cut into about [`Budget::cells`] cells, and each cell is sampled once at
//!   a place inside it chosen by a hash of the cell (so jittered, yet the same every run); a
//!   picture of no more pixels than that is sampled at every pixel;
//! - the centre of every sphere too small for a cell to be sure to see is traced as a probe:
//!   the probes are not part of the estimate, but tell where the cost changes;
//! - then the cells whose cost differs most from their neighbours' (or their probes'),
//!   weighed by their size, are cut in four and each quarter sampled, again and again, up to
//!   [`Budget::refinements`] samples more;
//! - all of it within [`Budget::rays`]: a first-pass sample whose tree the budget cuts short
//!   counts the rays it did cast, for its own cell only, so the estimate is then a lower
//!   bound ("at least"); a refining sample cut short leaves its cell as the first pass saw it.
//!
//! The estimate is the sum over the cells of their area times the cost of their sample;
//! cells the budget left unsampled take the mean of those sampled.

use std::collections::BinaryHeap;
use std::fmt;
use std::time::Instant;

use glam::Vec3;

use crate::camera::Camera;
use crate::medium::Media;
use crate::ray::Ray;
use crate::sampling::{RenderSettings, camera_ray, hash};
use crate::scene::Scene;
use crate::stats::RayStats;

/// How many cells [`crate::render::Renderer::estimate`] cuts the image into and samples once each; an image
/// of no more pixels is sampled at every pixel.
pub const ESTIMATE_SAMPLES: u64 = 1024;
/// How many samples more [`crate::render::Renderer::estimate`] may take where the cost changes.
pub const ESTIMATE_REFINEMENTS: u64 = 3 * ESTIMATE_SAMPLES;
/// The most rays [`crate::render::Renderer::estimate`] casts: a fraction of a second. A sample that needs
/// more only shows that the render costs at least what was seen.
pub const ESTIMATE_RAYS: u64 = 4_000_000;
/// All of [`crate::render::Renderer::estimate`]'s budget.
pub const ESTIMATE_BUDGET: Budget = Budget {
    cells: ESTIMATE_SAMPLES,
    refinements: ESTIMATE_REFINEMENTS,
    rays: ESTIMATE_RAYS,
};
/// The depths the extrapolation used, and how: part of what a [`CostEstimate`] says, when a tree was too deep
/// to sample whole ([`crate::extrapolate`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Extrapolated {
    /// The shallowest depth estimated for the fit.
    pub from: u32,
    /// The deepest depth whose estimate was whole.
    pub to: u32,
}

/// What a render will cost, judged from a sample of its pixels before it starts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostEstimate {
    /// Rays the whole render will cast (at least this many when `at_least`).
    pub rays: f64,
    /// Seconds at the rate the sample ran at, of the busiest of the renderer's threads.
    pub seconds: f64,
    /// Rays the busiest thread will cast ([`busiest_thread`]): what `seconds` is the time
    /// of.
    pub busiest_rays: f64,
    /// The sample ran out of [`ESTIMATE_RAYS`] before its last pixel: the render costs at
    /// least `rays`, and likely far more.
    pub at_least: bool,
    /// The render was too deep for the budget, and `rays` is extrapolated from estimates of
    /// it at lower depth limits ([`crate::extrapolate`]).
    pub extrapolated: Option<Extrapolated>,
}

impl fmt::Display for CostEstimate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let about = if self.at_least { "at least" } else { "about" };
        write!(f, "{about} {:.1e} rays", self.rays)?;
        if let Some(Extrapolated { from, to }) = self.extrapolated {
            write!(f, " (extrapolated from depths {from} to {to})")?;
        }
        write!(f, ", {about} {}", duration_words(self.seconds))
    }
}

/// A render refused before it started because its estimate is past `--max-rays`.
#[derive(Clone, Debug, PartialEq)]
pub struct TooCostly {
    pub estimate: CostEstimate,
    pub max_rays: f64,
    /// What was refused: "this render", "B (--max-depth 63): this render", "--sweep's 197
    /// renders".
    pub what: String,
    /// What the person can lower, in the words of the program that refused:
    /// [`LESSON_LEVERS`] unless [`TooCostly::lowering`] says otherwise.
    pub levers: &'static str,
}

/// What a lesson's command line can lower to make a render cheaper.
pub const LESSON_LEVERS: &str = "the depth, the size or --spp";

impl TooCostly {
    /// `estimate` of "this render", past `max_rays`.
    pub fn new(estimate: CostEstimate, max_rays: f64) -> TooCostly {
        TooCostly {
            estimate,
            max_rays,
            what: "this render".to_string(),
            levers: LESSON_LEVERS,
        }
    }

    /// The same refusal, saying that `levers` are what can be lowered (a program without
    /// `--spp`, say).
    pub fn lowering(self, levers: &'static str) -> TooCostly {
        TooCostly { levers, ..self }
    }

    /// The same refusal, of `what`.
    pub fn of(self, what: impl Into<String>) -> TooCostly {
        TooCostly {
            what: what.into(),
            ..self
        }
    }
}

impl fmt::Display for TooCostly {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} would cast {} on this machine, past --max-rays {:.0e}: lower {}, or raise \
             --max-rays to go ahead",
            self.what, self.estimate, self.max_rays, self.levers
        )
    }
}

impl std::error::Error for TooCostly {}

/// `seconds` in the unit a person would use: "12 s", "4.5 min", "3.1 h", "2.0 days".
pub fn duration_words(seconds: f64) -> String {
    match seconds {
        s if s < 60.0 => format!("{s:.1} s"),
        s if s < 3600.0 => format!("{:.1} min", s / 60.0),
        s if s < 86400.0 => format!("{:.1} h", s / 3600.0),
        s => format!("{:.1} days", s / 86400.0),
    }
}

/// The rays the busiest of `threads` threads casts, of a render of `rays` whose costliest row
/// (one thread's unit of work) casts `heaviest_row`: an even share of all of them, unless that
/// one row alone is more. (This is the least the busiest can have; rows taken in turn by
/// whichever thread is free leave it at most one row more.)
pub fn busiest_thread(rays: f64, heaviest_row: f64, threads: usize) -> f64 {
    (rays / threads.max(1) as f64).max(heaviest_row)
}

/// How much an estimate may trace.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// Cells of the first pass; a picture of no more pixels is sampled at every pixel.
    pub cells: u64,
    /// Samples the refining pass may add, in cells cut in four.
    pub refinements: u64,
    /// Rays the whole estimate may cast, probes included.
    pub rays: u64,
}

/// What the sample saw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sampled {
    /// Rays the whole render will cast, judged from the sample.
    pub rays: f64,
    /// The ray budget ran out inside a sampled tree: the render costs at least `rays`.
    pub at_least: bool,
    /// Rays the estimate cast (probes included).
    pub rays_cast: u64,
    /// Camera samples it traced (probes not included).
    pub samples: u64,
    /// Seconds it took.
    pub seconds: f64,
    /// Rays of the costliest row of pixels, judged from the sample. A row is the renderer's
    /// unit of work, done by one thread: however many threads there are, the render takes
    /// at least as long as this row takes one of them.
    pub heaviest_row: f64,
}

/// A rectangle of pixels, `x0..x1` by `y0..y1`, and the rays of its one sample.
#[derive(Clone, Copy, Debug)]
struct Cell {
    x0: u32,
    y0: u32,
    x1: u32,
    y1: u32,
    /// The pixel sampled.
    at: (u32, u32),
    /// Rays of the sample; `None` before it is traced.
    cost: Option<f64>,
    /// The budget cut the sample short: `cost` is a lower bound, for this cell alone.
    cut: bool,
    /// False once the cell is cut into smaller ones, which stand for it.
    live: bool,
}

impl Cell {
    fn new(x0: u32, y0: u32, x1: u32, y1: u32) -> Cell {
        // A place inside the cell from a hash of its corners: jittered, and the same each run.
        let seed = hash(hash(hash(x0) ^ y0.rotate_left(11)) ^ hash(x1 ^ y1.rotate_left(21)));
        let at = (
            x0 + seed % (x1 - x0),
            y0 + hash(seed ^ 0x9e37_79b9) % (y1 - y0),
        );
        Cell {
            x0,
            y0,
            x1,
            y1,
            at,
            cost: None,
            cut: false,
            live: true,
        }
    }

    fn area(&self) -> f64 {
        (self.x1 - self.x0) as f64 * (self.y1 - self.y0) as f64
    }

    fn contains(&self, (x, y): (u32, u32)) -> bool {
        (self.x0..self.x1).contains(&x) && (self.y0..self.y1).contains(&y)
    }

    /// The cell cut in two along each side longer than a pixel: two or four cells.
    fn quarters(&self) -> Vec<Cell> {
        let xs = split(self.x0, self.x1);
        let ys = split(self.y0, self.y1);
        let mut cells = Vec::with_capacity(4);
        for &(y0, y1) in &ys {
            for &(x0, x1) in &xs {
                cells.push(Cell::new(x0, y0, x1, y1));
            }
        }
        cells
    }
}

/// `a..b` in two halves, or whole when it is one wide.
fn split(a: u32, b: u32) -> Vec<(u32, u32)> {
    if b - a > 1 {
        let middle = a + (b - a) / 2;
        vec![(a, middle), (middle, b)]
    } else {
        vec![(a, b)]
    }
}

/// The tracing shared by the passes: one camera sample at a time, within the ray budget.
struct Tracer<'a, F> {
    scene: &'a Scene,
    settings: RenderSettings,
    camera: Camera,
    media: Media,
    trace: &'a F,
    cast: u64,
    budget: u64,
    /// The most rays a sample cut short cast (a probe's, a refinement's): its pixel costs at
    /// least that.
    most_cut_short: f64,
}

impl<F> Tracer<'_, F>
where
    F: Fn(&Scene, &Ray, &mut RayStats) -> Vec3,
{
    /// Traces one sample of pixel `(x, y)` (which of its `--spp` samples, from a hash of the
    /// pixel), casting at most `limit` rays and never past the budget: its rays, and whether
    /// the limit cut it short.
    fn sample(&mut self, (x, y): (u32, u32), limit: u64) -> (f64, bool) {
        let limit = limit.min(self.budget - self.cast);
        let mut stats = RayStats {
            ray_limit: limit,
            ..RayStats::default()
        };
        let sample = hash(hash(x ^ 0x5bd1_e995) ^ y) % self.settings.spp.max(1);
        let ray = camera_ray(&self.camera, &self.media, self.settings, x, y, sample);
        (self.trace)(self.scene, &ray, &mut stats);
        let rays = stats.total();
        self.cast += rays;
        let cut = rays >= limit;
        if cut {
            self.most_cut_short = self.most_cut_short.max(rays as f64);
        }
        (rays as f64, cut)
    }

    fn left(&self) -> u64 {
        self.budget - self.cast
    }
}

/// Samples what rendering `scene` at `settings` with `trace` costs, within `budget`
/// (the module's comment says how).
pub fn sample<F>(scene: &Scene, settings: RenderSettings, trace: &F, budget: Budget) -> Sampled
where
    F: Fn(&Scene, &Ray, &mut RayStats) -> Vec3,
{
    let start = Instant::now();
    let RenderSettings { width, height, spp } = settings;
    let mut tracer = Tracer {
        scene,
        settings,
        camera: Camera::new(&scene.camera, width, height),
        media: scene.media_at(scene.camera.position),
        trace,
        cast: 0,
        budget: budget.rays.max(1),
        most_cut_short: 0.0,
    };
    let (mut cells, columns) = first_cells(width, height, budget.cells);
    let mut at_least = false;
    let mut samples = 0;
    // In an order that jumps all over the picture, so that a pass the budget cuts short has
    // seen every part of it alike.
    let mut order: Vec<usize> = (0..cells.len()).collect();
    order.sort_by_key(|&i| hash(i as u32 ^ 0x2545_f491));
    for i in order {
        let (rays, cut) = tracer.sample(cells[i].at, u64::MAX);
        cells[i].cost = Some(rays);
        cells[i].cut = cut;
        samples += 1;
        if cut {
            at_least = true;
            break;
        }
    }
    if !at_least && let Some(columns) = columns {
        let cell_size = (width / columns).min(height / (cells.len() as u32 / columns));
        let small = small_spheres(scene, &tracer.camera, settings, cell_size);
        let probes = probe(&mut tracer, small);
        samples += refine(
            &mut tracer,
            &mut cells,
            columns,
            &probes,
            budget.refinements,
        );
    }
    let mut rays = total(&cells) * spp.max(1) as f64;
    // A probe or a refining sample the budget cut short is left out of the cells, but its
    // pixel costs at least what it cast: when that alone is a large part of the estimate (the
    // centre of a small glass ball whose tree outgrew the budget, in a picture the first pass
    // saw as sky), the estimate rests on what it could not see, and says "at least". (At
    // exactly a tenth either reading would do: `>=` is an equivalent mutant in effect, as no
    // sample can be placed to cast exactly that.)
    if tracer.most_cut_short > CUT_SHORT_SHARE * rays {
        at_least = true;
        rays = rays.max(tracer.most_cut_short);
    }
    Sampled {
        rays,
        at_least,
        rays_cast: tracer.cast,
        samples,
        seconds: start.elapsed().as_secs_f64(),
        heaviest_row: heaviest_row(&cells, height) * spp.max(1) as f64,
    }
}

/// A sample cut short whose rays are more than this share of the estimate makes it "at
/// least" ([`sample`]).
pub const CUT_SHORT_SHARE: f64 = 0.1;

/// The first pass's cells, and how many columns they make: every pixel when the picture has
/// no more than `cells` pixels (no columns then: such cells are not refined), else a grid of
/// about `cells` cells as near square as the picture allows.
fn first_cells(width: u32, height: u32, cells: u64) -> (Vec<Cell>, Option<u32>) {
    let pixels = width as u64 * height as u64;
    if pixels <= cells {
        let every = (0..height)
            .flat_map(|y| (0..width).map(move |x| Cell::new(x, y, x + 1, y + 1)))
            .collect();
        return (every, None);
    }
    let columns =
        ((cells as f64 * width as f64 / height as f64).sqrt().round() as u32).clamp(1, width);
    let rows = ((cells as f64 / columns as f64).round() as u32).clamp(1, height);
    let grid = (0..rows)
        .flat_map(|j| {
            (0..columns).map(move |i| {
                let x = |i: u32| (i as u64 * width as u64 / columns as u64) as u32;
                let y = |j: u32| (j as u64 * height as u64 / rows as u64) as u32;
                Cell::new(x(i), y(j), x(i + 1), y(j + 1))
            })
        })
        .collect();
    (grid, Some(columns))
}

/// The pixels at the centres of the spheres in view that are smaller than `cell_size` pixels
/// across (a cell's one sample could miss them), each once, at most [`MAX_PROBES`], in an
/// order that jumps over the picture.
fn small_spheres(
    scene: &Scene,
    camera: &Camera,
    settings: RenderSettings,
    cell_size: u32,
) -> Vec<(u32, u32)> {
    let (width, height) = (settings.width as f32, settings.height as f32);
    let mut pixels: Vec<(u32, u32)> = scene
        .spheres
        .iter()
        .filter_map(|sphere| {
            let (u, v, scale) = camera.project(sphere.center)?;
            let across = 2.0 * sphere.radius * scale * width;
            let seen = (0.0..1.0).contains(&u) && (0.0..1.0).contains(&v);
            (seen && across < cell_size as f32).then_some(((u * width) as u32, (v * height) as u32))
        })
        .collect();
    pixels.sort_by_key(|&(x, y)| (hash(x ^ y.rotate_left(16)), x, y));
    pixels.dedup();
    pixels.truncate(MAX_PROBES);
    pixels
}

/// The most probes an estimate traces.
const MAX_PROBES: usize = 4096;

/// Traces each probe, within a quarter of the ray budget: the rays of each traced.
fn probe<F>(tracer: &mut Tracer<'_, F>, pixels: Vec<(u32, u32)>) -> Vec<((u32, u32), f64)>
where
    F: Fn(&Scene, &Ray, &mut RayStats) -> Vec3,
{
    let mut allowance = tracer.left() / 4;
    let mut probes = Vec::with_capacity(pixels.len());
    for pixel in pixels {
        if allowance == 0 {
            break;
        }
        let (rays, _) = tracer.sample(pixel, allowance);
        allowance = allowance.saturating_sub(rays as u64);
        probes.push((pixel, rays));
    }
    probes
}

/// How much the cost changes over `costs`: the largest less the smallest.
fn spread(costs: impl Iterator<Item = f64>) -> f64 {
    let (low, high) = costs.fold((f64::INFINITY, 0.0f64), |(low, high), c| {
        (low.min(c), high.max(c))
    });
    if low.is_finite() { high - low } else { 0.0 }
}

/// A cell waiting to be refined, the most promising first: its area times how much the cost
/// changes about it (non-negative, so its bits order as the number does).
type Candidate = (u64, usize);

/// The refining pass: cuts the cells whose cost changes most about them (first against their
/// neighbours in the grid of `columns` and their probes, then against the other quarters of
/// the cell they were cut from and their probes), largest change times area first, and
/// samples the quarters, until `most` samples were added or the budget runs out (the cell
/// being cut then stays whole). The samples added.
fn refine<F>(
    tracer: &mut Tracer<'_, F>,
    cells: &mut Vec<Cell>,
    columns: u32,
    probes: &[((u32, u32), f64)],
    most: u64,
) -> u64
where
    F: Fn(&Scene, &Ray, &mut RayStats) -> Vec3,
{
    let cost = |cell: &Cell| cell.cost.unwrap_or(0.0);
    let probed = |cell: &Cell| {
        probes
            .iter()
            .filter(|(pixel, _)| cell.contains(*pixel))
            .map(|&(_, rays)| rays)
            .collect::<Vec<f64>>()
    };
    let rows = cells.len() as u32 / columns;
    let mut waiting: BinaryHeap<Candidate> = BinaryHeap::new();
    for (i, cell) in cells.iter().enumerate() {
        let (i_x, i_y) = (i as u32 % columns, i as u32 / columns);
        let neighbours = (i_y.saturating_sub(1)..(i_y + 2).min(rows)).flat_map(|y| {
            (i_x.saturating_sub(1)..(i_x + 2).min(columns)).map(move |x| (y * columns + x) as usize)
        });
        let change = spread(neighbours.map(|n| cost(&cells[n])).chain(probed(cell)));
        waiting.push(((change * cell.area()).to_bits(), i));
    }
    let mut added = 0;
    while added < most
        && let Some((priority, i)) = waiting.pop()
    {
        if f64::from_bits(priority) <= 0.0 || tracer.left() == 0 {
            break;
        }
        let parent = cells[i];
        if parent.area() <= 1.0 {
            continue;
        }
        let mut quarters = parent.quarters();
        for quarter in &mut quarters {
            if quarter.contains(parent.at) {
                // The parent's sample lies in this quarter, as evenly as its own would.
                quarter.at = parent.at;
                quarter.cost = parent.cost;
                continue;
            }
            let (rays, cut) = tracer.sample(quarter.at, u64::MAX);
            added += 1;
            if cut {
                // The budget is spent: the parent, sampled whole, stays as it was, and the
                // estimate as good as the first pass made it.
                return added;
            }
            quarter.cost = Some(rays);
        }
        cells[i].live = false;
        let change_among = spread(quarters.iter().map(cost));
        for quarter in quarters {
            let own = spread(std::iter::once(cost(&quarter)).chain(probed(&quarter)));
            let change = change_among.max(own);
            cells.push(quarter);
            waiting.push(((change * quarter.area()).to_bits(), cells.len() - 1));
        }
    }
    added
}

/// The rays of the whole picture (one sample a pixel): each live cell's area times its
/// sample's rays ([`rays_per_pixel`]).
fn total(cells: &[Cell]) -> f64 {
    let unsampled = unsampled_rays_per_pixel(cells);
    live(cells)
        .map(|cell| rays_per_pixel(cell, unsampled) * cell.area())
        .sum()
}

/// The rays of the costliest row of the picture, `height` rows high (one sample a pixel):
/// each live cell adds its width times its rays per pixel to each row it covers.
fn heaviest_row(cells: &[Cell], height: u32) -> f64 {
    let unsampled = unsampled_rays_per_pixel(cells);
    // What each row adds to the one before: a cell's share starts at its top row, ends below
    // its bottom one.
    let mut change = vec![0.0; height as usize + 1];
    for cell in live(cells) {
        let row = rays_per_pixel(cell, unsampled) * (cell.x1 - cell.x0) as f64;
        change[cell.y0 as usize] += row;
        change[cell.y1 as usize] -= row;
    }
    let mut row = 0.0;
    let mut heaviest = 0.0f64;
    for step in &change[..height as usize] {
        row += step;
        heaviest = heaviest.max(row);
    }
    heaviest
}

/// The cells that stand for the picture (not those cut into quarters).
fn live(cells: &[Cell]) -> impl Iterator<Item = &Cell> {
    cells.iter().filter(|cell| cell.live)
}

/// A cell's rays per pixel: its sample's, or `unsampled` when the budget left it unsampled.
fn rays_per_pixel(cell: &Cell, unsampled: f64) -> f64 {
    cell.cost.unwrap_or(unsampled)
}

/// What a cell left unsampled is taken to cost a pixel: the mean of the cells sampled whole
/// (a sample the budget cut short counts for its own cell only: what it cast is less than it
/// costs), or with none whole, what the cut samples did cast.
fn unsampled_rays_per_pixel(cells: &[Cell]) -> f64 {
    let mean = |cut: bool| {
        let sampled = || live(cells).filter(|c| c.cost.is_some() && c.cut == cut);
        let area: f64 = sampled().map(Cell::area).sum();
        let rays: f64 = sampled().map(|c| c.cost.unwrap_or(0.0) * c.area()).sum();
        (area > 0.0).then(|| rays / area)
    };
    mean(false).or_else(|| mean(true)).unwrap_or(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::Camera;

    const BUDGET: Budget = Budget {
        cells: 1024,
        refinements: 3072,
        rays: 4_000_000,
    };

    /// A camera at 0,0,5 looking at the origin, and a sphere of `radius` there (or none).
    fn scene(radius: Option<f32>) -> Scene {
        let mut source =
            "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nvfov = 40\n".to_string();
        if let Some(radius) = radius {
            source += &format!(
                "[[sphere]]\ncenter = [0.3, 0.2, 0]\nradius = {radius}\nmaterial = \"m\"\n\
                 [materials.m]\nkind = \"mirror\"\n"
            );
        }
        Scene::from_toml(&source, "test.toml").unwrap()
    }

    /// One ray a sample, and `extra` more when it meets an object: a cheap sky and a costly
    /// object.
    fn costly_objects(extra: u32) -> impl Fn(&Scene, &Ray, &mut RayStats) -> Vec3 {
        move |scene: &Scene, ray: &Ray, stats: &mut RayStats| {
            if scene.cast(ray, f32::INFINITY, stats).is_some() {
                for _ in 0..extra {
                    scene.cast(ray, f32::INFINITY, stats);
                }
            }
            Vec3::ZERO
        }
    }

    /// The rays each row of a render of every pixel's sample casts with `trace`.
    fn rows(
        scene: &Scene,
        settings: RenderSettings,
        trace: &impl Fn(&Scene, &Ray, &mut RayStats) -> Vec3,
    ) -> Vec<f64> {
        let camera = Camera::new(&scene.camera, settings.width, settings.height);
        let media = scene.media_at(scene.camera.position);
        (0..settings.height)
            .map(|y| {
                let mut stats = RayStats::default();
                for x in 0..settings.width {
                    trace(
                        scene,
                        &camera_ray(&camera, &media, settings, x, y, 0),
                        &mut stats,
                    );
                }
                stats.total() as f64
            })
            .collect()
    }

    /// The rays a render of every pixel's sample casts with `trace`.
    fn every_pixel(
        scene: &Scene,
        settings: RenderSettings,
        trace: &impl Fn(&Scene, &Ray, &mut RayStats) -> Vec3,
    ) -> f64 {
        rows(scene, settings, trace).iter().sum()
    }

    /// The rays of the costliest row of a render of every pixel's sample with `trace`.
    fn costliest_row(
        scene: &Scene,
        settings: RenderSettings,
        trace: &impl Fn(&Scene, &Ray, &mut RayStats) -> Vec3,
    ) -> f64 {
        rows(scene, settings, trace).into_iter().fold(0.0, f64::max)
    }

    fn settings(width: u32, height: u32) -> RenderSettings {
        RenderSettings {
            width,
            height,
            spp: 1,
        }
    }

    /// A picture of no more pixels than cells is sampled at every pixel: the estimate is the
    /// render's count, and no sample more is taken.
    #[test]
    fn a_small_picture_is_sampled_at_every_pixel() {
        let scene = scene(Some(1.0));
        let trace = costly_objects(40);
        for size in [settings(32, 18), settings(1, 1), settings(1024, 1)] {
            let sampled = sample(&scene, size, &trace, BUDGET);
            assert_eq!(sampled.rays, every_pixel(&scene, size, &trace), "{size:?}");
            assert_eq!(sampled.samples, (size.width * size.height) as u64);
            assert_eq!(sampled.rays_cast as f64, sampled.rays, "{size:?}");
            assert!(!sampled.at_least);
        }
    }

    /// A sphere a few pixels across costs twenty thousand times a pixel of sky, half the
    /// render's rays: the first pass's cells are larger than it and its one sample a cell
    /// misses it (it alone says half the cost), but the sphere is probed, its cells refined,
    /// and the estimate within a factor of 1.25 of the render's count, the same every time.
    #[test]
    fn a_small_costly_object_between_the_cells_is_found() {
        let scene = scene(Some(0.02));
        let trace = costly_objects(20_000);
        let size = settings(640, 360);
        let cast = every_pixel(&scene, size, &trace);
        let pixels = (640 * 360) as f64;
        assert!(cast > 1.8 * pixels, "the sphere is seen: {cast}");
        let sampled = sample(&scene, size, &trace, BUDGET);
        let ratio = sampled.rays / cast;
        assert!((0.8..1.25).contains(&ratio), "{sampled:?} against {cast}");
        assert!(sampled.samples > BUDGET.cells, "refined: {sampled:?}");
        assert!(!sampled.at_least);
        assert_eq!(sample(&scene, size, &trace, BUDGET).rays, sampled.rays);
        let first_pass_only = Budget {
            refinements: 0,
            ..BUDGET
        };
        let rough = sample(&scene, size, &trace, first_pass_only);
        assert!(rough.rays / cast < 0.6, "{rough:?} against {cast}");
    }

    /// The costliest row, one thread's work however many there are, is judged as the rays
    /// are: exactly where every pixel is sampled, and within a factor of 1.5 where a small
    /// costly sphere is found by refining (a row of it is a few pixels, each sampled or not,
    /// so its share is rougher than the whole's). A uniform sky's rows are its width each.
    #[test]
    fn the_costliest_row_is_judged_from_the_sample() {
        let trace = costly_objects(20_000);
        let whole = settings(32, 18);
        let ball = scene(Some(1.0));
        let sampled = sample(&ball, whole, &trace, BUDGET);
        assert_eq!(sampled.heaviest_row, costliest_row(&ball, whole, &trace));
        assert!(sampled.heaviest_row > 32.0 * 20_000.0 / 4.0, "{sampled:?}");
        let small = scene(Some(0.02));
        let size = settings(640, 360);
        let actual = costliest_row(&small, size, &trace);
        let judged = sample(&small, size, &trace, BUDGET).heaviest_row;
        assert!(
            (1.0 / 1.5..1.5).contains(&(judged / actual)),
            "{judged} against {actual}"
        );
        let sky = sample(&scene(None), size, &trace, BUDGET);
        assert_eq!(sky.heaviest_row, 640.0);
        let spp = RenderSettings { spp: 4, ..size };
        assert_eq!(
            sample(&scene(None), spp, &trace, BUDGET).heaviest_row,
            2560.0
        );
    }

    /// The busiest thread has an even share of the rays, or the costliest row when that alone
    /// is more (a row is one thread's work).
    #[test]
    fn the_busiest_thread_has_its_share_or_the_costliest_row() {
        assert_eq!(busiest_thread(1000.0, 10.0, 4), 250.0);
        assert_eq!(busiest_thread(1000.0, 900.0, 4), 900.0);
        assert_eq!(busiest_thread(1000.0, 10.0, 1), 1000.0);
        assert_eq!(busiest_thread(1000.0, 10.0, 0), 1000.0, "no threads: one");
    }

    /// A probe whose tree the budget cuts short, at a small sphere the first pass missed,
    /// costs more than a tenth of all the first pass saw: the estimate then says "at least",
    /// and at least what the probe cast, not "about" the sky's one ray a pixel. A probe cut
    /// short at a tenth or less leaves the estimate as it was.
    #[test]
    fn a_probe_cut_short_that_outweighs_the_estimate_makes_it_at_least() {
        let scene = scene(Some(0.02));
        let trace = costly_objects(100_000_000);
        let size = settings(640, 360);
        let sky = (640 * 360) as f64;
        let budget = Budget {
            rays: 1_000_000,
            ..BUDGET
        };
        let sampled = sample(&scene, size, &trace, budget);
        assert!(sampled.at_least, "{sampled:?}");
        assert!(sampled.rays > 0.2 * budget.rays as f64, "{sampled:?}");
        let tight = Budget {
            rays: 20_000 + BUDGET.cells,
            ..BUDGET
        };
        let sampled = sample(&scene, size, &trace, tight);
        assert!(!sampled.at_least && sampled.rays == sky, "{sampled:?}");
    }

    /// Where nothing changes, nothing is refined: the first pass is the estimate.
    #[test]
    fn a_uniform_picture_is_not_refined() {
        let scene = scene(None);
        let sampled = sample(&scene, settings(640, 360), &costly_objects(5), BUDGET);
        assert_eq!(sampled.rays, (640 * 360) as f64);
        assert_eq!(
            sampled.samples,
            first_cells(640, 360, BUDGET.cells).0.len() as u64
        );
    }

    /// A first pass cut short by the budget says "at least", and counts the sample it cut
    /// for its own cell only: every pixel of 8 x 8 costs 100 rays, the budget 350, so three
    /// are traced whole, the fourth cut at 50, and the 60 unsampled take the mean of the
    /// three: 3 x 100 + 50 + 60 x 100.
    #[test]
    fn a_budget_cut_short_gives_at_least_with_the_cut_sample_for_its_own_cell() {
        let scene = scene(None);
        let hundred = |scene: &Scene, ray: &Ray, stats: &mut RayStats| {
            for _ in 0..100 {
                scene.cast(ray, f32::INFINITY, stats);
            }
            Vec3::ZERO
        };
        let budget = Budget {
            rays: 350,
            ..BUDGET
        };
        let sampled = sample(&scene, settings(8, 8), &hundred, budget);
        assert!(sampled.at_least);
        assert_eq!((sampled.samples, sampled.rays_cast), (4, 350));
        assert_eq!(sampled.rays, 300.0 + 50.0 + 60.0 * 100.0);
        // A budget spent in the first sample: it stands for every cell.
        let tiny = Budget { rays: 30, ..BUDGET };
        let sampled = sample(&scene, settings(8, 8), &hundred, tiny);
        assert_eq!((sampled.rays, sampled.at_least), (64.0 * 30.0, true));
    }

    /// The grid covers the picture exactly, cell by cell, near square, about as many cells
    /// as asked; a cell's sample lies inside it; quarters cover their cell.
    #[test]
    fn cells_cover_the_picture_and_their_quarters_cover_them() {
        for (width, height) in [(960, 540), (1025, 1), (33, 32), (7, 3000)] {
            let (cells, columns) = first_cells(width, height, 1024);
            let columns = columns.expect("a grid");
            let area: f64 = cells.iter().map(Cell::area).sum();
            assert_eq!(area, (width * height) as f64, "{width}x{height}");
            assert!(
                (900..=1100).contains(&cells.len()) || width == 1 || height < 100 || width < 100,
                "{width}x{height}: {}",
                cells.len()
            );
            assert_eq!(cells.len() as u32 % columns, 0);
            for cell in &cells {
                assert!(cell.contains(cell.at), "{cell:?}");
                let quarters = cell.quarters();
                let covered: f64 = quarters.iter().map(Cell::area).sum();
                assert_eq!(covered, cell.area());
                assert!(
                    quarters
                        .iter()
                        .all(|q| q.contains(q.at) && cell.contains(q.at))
                );
            }
        }
        let (cells, _) = first_cells(960, 540, 1024);
        // 43 x 24 cells of about 22 pixels square.
        assert_eq!(cells.len(), 43 * 24);
        assert_eq!(spread([3.0, 1.0, 7.0].into_iter()), 6.0);
        assert_eq!(spread(std::iter::empty()), 0.0);
    }

    #[test]
    fn durations_are_said_in_the_unit_a_person_would_use() {
        assert_eq!(duration_words(59.9), "59.9 s");
        // Each unit from the first value it names.
        assert_eq!(duration_words(60.0), "1.0 min");
        assert_eq!(duration_words(3600.0), "1.0 h");
        assert_eq!(duration_words(86400.0), "1.0 days");
        assert_eq!(duration_words(90.0), "1.5 min");
        assert_eq!(duration_words(7200.0), "2.0 h");
        assert_eq!(duration_words(2.0 * 86400.0), "2.0 days");
    }

    #[test]
    fn a_refusal_names_what_it_refuses_and_what_it_would_cost() {
        let estimate = CostEstimate {
            rays: 2.5e9,
            seconds: 90.0,
            at_least: false,
            busiest_rays: 1.25e9,
            extrapolated: None,
        };
        let refused = TooCostly::new(estimate, 1e9);
        assert_eq!(
            refused.to_string(),
            "this render would cast about 2.5e9 rays, about 1.5 min on this machine, past \
             --max-rays 1e9: lower the depth, the size or --spp, or raise --max-rays to go ahead"
        );
        let of_b = refused.clone().of("B (--max-depth 63): this render");
        assert!(
            of_b.to_string()
                .starts_with("B (--max-depth 63): this render would cast about")
        );
        // A program without --spp says what it has.
        let lowered = refused.lowering("the size");
        assert!(
            lowered
                .to_string()
                .ends_with("past --max-rays 1e9: lower the size, or raise --max-rays to go ahead"),
            "{lowered}"
        );
    }

    /// The README's account of the sample quotes these constants: it must say what they are.
    #[test]
    fn the_readme_quotes_the_estimates_own_budget() {
        let readme = include_str!("../../README.md")
            .split_whitespace()
            .collect::<Vec<_>>();
        let readme = readme.join(" ");
        for said in [
            format!("cut into about {ESTIMATE_SAMPLES} cells"),
            format!("up to {ESTIMATE_REFINEMENTS} samples more"),
            format!("at most {} million rays", ESTIMATE_RAYS / 1_000_000),
        ] {
            assert!(readme.contains(&said), "README.md should say {said:?}");
        }
    }
}
