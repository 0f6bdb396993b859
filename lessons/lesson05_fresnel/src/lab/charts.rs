//! `--chart`: the Fresnel curves, the error of each approximation, and speed against accuracy.
//!
//! Three PNG files, beside `--out` (its name with `_curves`, `_errors`, `_speed` added) or in
//! `out/`:
//! 1. Rs, Rp, R, Schlick and naive Schlick against the angle, entering and leaving glass, with
//!    Brewster's angle and the critical angle drawn as vertical lines (the approximations up
//!    to the critical angle only: past it the tracer asks none of them);
//! 2. the error of each approximation against the angle, entering and leaving; a thin wall's
//!    R' per polarisation against 2R/(1+R) of the averaged R, and their difference;
//! 3. the cost of one evaluation of each formula against its largest error, and the render
//!    time of the default scene with each `--fresnel` against its image error, with the rays
//!    each render casts, a cost that no load on the machine changes.
//!
//! Costs are measured, not estimated: [`measure_costs`] evaluates each formula over
//! [`INPUTS`] inputs read from an array the optimiser cannot see into (`black_box`), sums the
//! results (also black-boxed, so no evaluation can be dropped), and takes the median time of
//! [`REPEATS`] runs. The renders take the median of [`RENDER_REPEATS`] runs on the renderer's
//! threads. The machine and its load change the numbers; their order is what matters.

use std::borrow::Cow;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::Result;
use common::chart::{Axis, Chart, Series, draw_chart_rows};
use common::cli::BadInput;
use common::console::print_lines;
use common::image_io::{check_output_path, png_bytes, to_rgb8, write_all_atomically};
use common::lesson::{Lesson, Planned, RunContext, display_path, estimate_plan, render_median};
use common::optics::{
    critical_angle, fresnel, refractive_index, schlick, schlick_naive, thin_wall_fresnel,
    thin_wall_reflectance,
};
use common::render::{RenderSettings, Renderer};
use common::scene::Scene;
use common::snapshot::compare;

use crate::{FresnelModel, Switches};

/// How many inputs each timing run evaluates.
pub const INPUTS: usize = 1 << 16;
/// How many timing runs the median is taken of.
pub const REPEATS: usize = 15;
/// How many renders the median render time is taken of.
pub const RENDER_REPEATS: usize = 5;
/// The size the speed chart renders the default scene at.
pub const RENDER_SIZE: RenderSettings = RenderSettings {
    width: 480,
    height: 270,
    spp: 1,
};

/// The glass the curves are drawn for.
fn glass() -> f32 {
    refractive_index("glass").unwrap_or(1.52)
}

/// One formula's measured cost and accuracy.
#[derive(Clone, Debug, PartialEq)]
pub struct Cost {
    pub method: &'static str,
    /// Median time of one evaluation, in nanoseconds.
    pub nanoseconds: f64,
    /// Largest error against exact Fresnel, over every angle both ways through glass.
    pub max_error: f64,
}

/// A reflectance formula of `(cos θi, n1, n2)`.
type Formula = fn(f32, f32, f32) -> f32;

/// The formulas timed.
fn formulas() -> [(&'static str, Formula); 5] {
    [
        ("exact", |c, a, b| fresnel(c, a, b).reflectance()),
        ("schlick", schlick),
        ("schlick-naive", schlick_naive),
        ("thin, per pol.", thin_wall_fresnel),
        ("thin, averaged", |c, a, b| {
            thin_wall_reflectance(fresnel(c, a, b).reflectance())
        }),
    ]
}

/// What each formula approximates: exact Fresnel for the single surfaces, the per-polarisation
/// thin wall for the thin walls.
fn reference(method: &str, cos: f32, n1: f32, n2: f32) -> f32 {
    if method.starts_with("thin") {
        thin_wall_fresnel(cos, n1, n2)
    } else {
        fresnel(cos, n1, n2).reflectance()
    }
}

/// Angles from 0 to 90 degrees in steps of `step`.
fn angles(step: f64) -> impl Iterator<Item = f64> {
    let count = (90.0 / step).round() as usize;
    (0..=count).map(move |i| i as f64 * step)
}

fn cos(degrees: f64) -> f32 {
    degrees.to_radians().cos() as f32
}

/// The largest error of `formula` against its reference over every 0.01° entering and leaving
/// glass (a thin wall only has an outside: entering), up to the critical angle where there is
/// one: past it the tracer asks no formula.
fn max_error(method: &str, formula: Formula) -> f64 {
    let n = glass();
    let directions: &[(f32, f32)] = if method.starts_with("thin") {
        &[(1.0, n)]
    } else {
        &[(1.0, n), (n, 1.0)]
    };
    let mut worst = 0.0f64;
    for &(n1, n2) in directions {
        let last = critical_angle(n1, n2).map_or(90.0, |c| c.to_degrees() as f64);
        // The critical angle itself too: there the gap of the naive form is widest. (`<=`
        // would take it twice, the same largest error.)
        for angle in angles(0.01).filter(|&a| a < last).chain([last]) {
            let c = cos(angle);
            let error = (formula(c, n1, n2) - reference(method, c, n1, n2)).abs() as f64;
            worst = worst.max(error);
        }
    }
    worst
}

/// The inputs each formula is timed on: [`INPUTS`] of `(cos θi, n1, n2)`, the cosines spread
/// over [0, 1] by a xorshift generator (fixed, so that every run times the same work), entering
/// and leaving glass in turn.
pub fn timing_inputs() -> Vec<(f32, f32, f32)> {
    let n = glass();
    let mut state = 0x9e37_79b9u32;
    (0..INPUTS)
        .map(|i| {
            state ^= state << 13;
            state ^= state >> 17;
            state ^= state << 5;
            let c = state as f32 / u32::MAX as f32;
            if i % 2 == 0 { (c, 1.0, n) } else { (c, n, 1.0) }
        })
        .collect()
}

/// Measures every formula: the median time of one evaluation and its largest error.
pub fn measure_costs() -> Vec<Cost> {
    let inputs = timing_inputs();
    formulas()
        .into_iter()
        .map(|(method, formula)| {
            let mut times: Vec<f64> = (0..REPEATS)
                .map(|_| {
                    let inputs = black_box(&inputs);
                    let start = Instant::now();
                    // Summed only so that no evaluation can be optimised away: its value is
                    // never read.
                    let mut sum = 0.0f32;
                    for &(c, n1, n2) in inputs.iter() {
                        sum += formula(black_box(c), n1, n2);
                    }
                    black_box(sum);
                    start.elapsed().as_secs_f64() * 1e9 / INPUTS as f64
                })
                .collect();
            // The middle run (any run near the middle would summarise as well).
            times.sort_by(f64::total_cmp);
            Cost {
                method,
                nanoseconds: times[REPEATS / 2],
                max_error: max_error(method, formula),
            }
        })
        .collect()
}

/// One `--fresnel` model's render of the default scene: median seconds, and how far its image
/// is from exact Fresnel's.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderCost {
    pub model: FresnelModel,
    pub seconds: f64,
    /// Mean absolute difference from the exact render, per channel, in linear radiance.
    pub mean_error: f64,
    /// Fraction of pixels that differ from the exact render by more than 2 of 255 levels.
    pub visible: f64,
    /// Rays cast per pixel, of every kind: the render's cost as no clock measures it.
    pub rays_per_pixel: f64,
}

/// The models the speed chart renders with, exact first.
const MODELS: [FresnelModel; 3] = [
    FresnelModel::Exact,
    FresnelModel::Schlick,
    FresnelModel::SchlickNaive,
];

/// How many renders [`render_costs`] makes: each model, timed.
pub fn chart_renders() -> u64 {
    (MODELS.len() * RENDER_REPEATS) as u64
}

/// Every render [`render_costs`] makes, with how many times (as [`chart_renders`] counts
/// them), to be estimated before any starts.
pub fn planned_renders<'a>(
    switches: &Switches,
    scene: &'a Scene,
    settings: RenderSettings,
) -> Vec<Planned<'a, Switches>> {
    MODELS
        .iter()
        .map(|&fresnel| Planned {
            lesson: Switches {
                fresnel,
                ..switches.clone()
            },
            scene: Cow::Borrowed(scene),
            settings,
            times: RENDER_REPEATS as u64,
        })
        .collect()
}

/// Renders `scene` with each `--fresnel` model (the other switches as given), times it and
/// compares it with the exact render.
pub fn render_costs(
    switches: &Switches,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
) -> Vec<RenderCost> {
    let frames: Vec<_> = MODELS
        .iter()
        .map(|&model| {
            let lesson = Switches {
                fresnel: model,
                ..switches.clone()
            };
            let (seconds, frame) =
                render_median(&lesson, scene, settings, renderer, RENDER_REPEATS);
            (model, seconds, frame)
        })
        .collect();
    let exact = &frames[0].2;
    let exact_image = to_rgb8(exact, false);
    frames
        .iter()
        .map(|(model, seconds, frame)| {
            let total: f64 = frame
                .pixels
                .iter()
                .zip(&exact.pixels)
                .map(|(a, b)| ((*a - *b).abs().element_sum() / 3.0) as f64)
                .sum();
            let pixels = frame.pixels.len() as f64;
            let visible = compare(&to_rgb8(frame, false), &exact_image, 2)
                .map(|c| c.differing_pixels as f64 / pixels)
                .unwrap_or(1.0);
            RenderCost {
                model: *model,
                seconds: *seconds,
                mean_error: total / pixels,
                visible,
                rays_per_pixel: frame.stats.total() as f64 / pixels,
            }
        })
        .collect()
}

/// A model as `--fresnel` writes it.
fn model_name(model: FresnelModel) -> String {
    clap::ValueEnum::to_possible_value(&model)
        .map(|v| v.get_name().to_string())
        .unwrap_or_default()
}

fn series(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
    Series {
        name: name.into(),
        points,
    }
}

/// A vertical line from 0 to 1 at `x`, to mark an angle.
fn marker(name: String, x: f64) -> Series {
    series(name, vec![(x, 0.0), (x, 1.0)])
}

/// Angles from 0 to 90 degrees every `step`, with more just below the critical angle from `n1`
/// into `n2`, where R climbs to 1 steeply, and the critical angle itself; with `up_to_critical`,
/// none past it.
fn angles_near_critical(step: f64, n1: f32, n2: f32, up_to_critical: bool) -> Vec<f64> {
    let mut at: Vec<f64> = angles(step).collect();
    if let Some(critical) = critical_angle(n1, n2) {
        let critical = critical.to_degrees() as f64;
        let below = [0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.001, 0.0];
        if up_to_critical {
            // (`<=` keeps the same here: no step of glass's charts lands on its 41.1°.)
            at.retain(|&a| a < critical);
        }
        at.extend(below.iter().map(|d| critical - d));
        at.sort_by(f64::total_cmp);
    }
    at
}

/// The curves against the angle, from `n1` into `n2`, every degree and densely just below the
/// critical angle. Entering the denser medium the two Schlick forms are one formula and one
/// line. Past the critical angle no model is asked (the tracer finds no refracted ray and
/// reflects all, `R = 1`), so the Schlick lines stop there; Rs, Rp and R go on at 1, which is
/// total internal reflection.
fn curves(n1: f32, n2: f32) -> Vec<Series> {
    let critical = critical_angle(n1, n2).map(|c| c.to_degrees() as f64);
    let at = angles_near_critical(1.0, n1, n2, false);
    let below_critical = angles_near_critical(1.0, n1, n2, true);
    let by = |at: &[f64], f: &dyn Fn(f32) -> f32| -> Vec<(f64, f64)> {
        at.iter().map(|&a| (a, f(cos(a)) as f64)).collect()
    };
    let mut lines = vec![
        series("Rs", by(&at, &|c| fresnel(c, n1, n2).rs)),
        series("Rp", by(&at, &|c| fresnel(c, n1, n2).rp)),
        series("R exact", by(&at, &|c| fresnel(c, n1, n2).reflectance())),
    ];
    if critical.is_some() {
        lines.push(series(
            "Schlick",
            by(&below_critical, &|c| schlick(c, n1, n2)),
        ));
        lines.push(series(
            "naive Schlick",
            by(&below_critical, &|c| schlick_naive(c, n1, n2)),
        ));
    } else {
        lines.push(series("Schlick = naive", by(&at, &|c| schlick(c, n1, n2))));
    }
    let brewster = (n2 / n1).atan().to_degrees() as f64;
    lines.push(marker(format!("Brewster {brewster:.1}°"), brewster));
    if let Some(critical) = critical {
        lines.push(marker(format!("critical {critical:.1}°"), critical));
    }
    lines
}

fn chart(title: String, x_label: &str, y_label: &str, y_axis: Axis, lines: Vec<Series>) -> Chart {
    Chart {
        title,
        x_label: x_label.to_string(),
        y_label: y_label.to_string(),
        x_axis: Axis::Linear,
        y_axis,
        series: lines,
    }
}

/// The curve and error charts (files 1 and 2), from the formulas alone.
pub fn charts() -> (Vec<Vec<Chart>>, Vec<Vec<Chart>>) {
    let n = glass();
    let angle = "angle of incidence (degrees)";
    let entering = chart(
        format!("entering glass (n = {n}) from vacuum"),
        angle,
        "reflectance",
        Axis::Linear,
        curves(1.0, n),
    );
    let leaving = chart(
        format!("leaving glass (n = {n}) into vacuum"),
        angle,
        "reflectance",
        Axis::Linear,
        curves(n, 1.0),
    );
    // Up to the critical angle, where there is one: past it no model is asked.
    let error = |f: Formula, n1: f32, n2: f32| -> Vec<(f64, f64)> {
        angles_near_critical(0.25, n1, n2, true)
            .into_iter()
            .map(|a| {
                let exact = fresnel(cos(a), n1, n2).reflectance();
                (a, (f(cos(a), n1, n2) - exact).abs() as f64)
            })
            .collect()
    };
    let error_axis = "error in R (0 at the floor)";
    let errors_entering = chart(
        format!("|approximation - exact|, entering glass (n = {n})"),
        angle,
        error_axis,
        Axis::LogOrZero { zero_at: -6 },
        vec![series("Schlick = naive", error(schlick, 1.0, n))],
    );
    let critical = critical_angle(n, 1.0).map_or(90.0, |c| c.to_degrees() as f64);
    let errors_leaving = chart(
        format!("|approximation - exact|, leaving glass, up to {critical:.1}°"),
        angle,
        error_axis,
        Axis::LogOrZero { zero_at: -6 },
        vec![
            series("Schlick", error(schlick, n, 1.0)),
            series("naive Schlick", error(schlick_naive, n, 1.0)),
        ],
    );
    let thin = |f: &dyn Fn(f32) -> f32| -> Vec<(f64, f64)> {
        angles(1.0).map(|a| (a, f(cos(a)) as f64)).collect()
    };
    let thin_walls = chart(
        format!("thin wall of glass (n = {n})"),
        angle,
        "reflectance",
        Axis::Linear,
        vec![
            series("R' per pol.", thin(&|c| thin_wall_fresnel(c, 1.0, n))),
            series(
                "2R/(1+R)",
                thin(&|c| thin_wall_reflectance(fresnel(c, 1.0, n).reflectance())),
            ),
            series("one surface", thin(&|c| fresnel(c, 1.0, n).reflectance())),
        ],
    );
    let difference = chart(
        "thin wall: 2R/(1+R) of averaged R, minus R'".to_string(),
        angle,
        "overstatement of R'",
        Axis::Linear,
        vec![series(
            "difference",
            thin(&|c| {
                thin_wall_reflectance(fresnel(c, 1.0, n).reflectance())
                    - thin_wall_fresnel(c, 1.0, n)
            }),
        )],
    );
    (
        vec![vec![entering, leaving]],
        vec![
            vec![errors_entering, errors_leaving],
            vec![thin_walls, difference],
        ],
    )
}

/// The speed chart (file 3) from measured costs.
pub fn speed_charts(costs: &[Cost], renders: &[RenderCost]) -> Vec<Vec<Chart>> {
    let formula = chart(
        "one evaluation: cost against largest error".to_string(),
        &format!("ns per call (median of {REPEATS} runs of {INPUTS}, inputs black-boxed)"),
        "largest error in R (0 at the floor)",
        Axis::LogOrZero { zero_at: -7 },
        costs
            .iter()
            .map(|c| series(c.method, vec![(c.nanoseconds, c.max_error)]))
            .collect(),
    );
    let (w, h) = (RENDER_SIZE.width, RENDER_SIZE.height);
    // Beside the times, which the machine's load moves, what does not move: the rays cast.
    let rays: Vec<String> = renders
        .iter()
        .map(|r| format!("{:.3}", r.rays_per_pixel))
        .collect();
    let rays = if rays.iter().all(|r| *r == rays[0]) {
        format!("{} rays per pixel each", rays[0])
    } else {
        format!("{} rays per pixel", rays.join(" / "))
    };
    let render = chart(
        format!("default scene {w}x{h}, {rays}: time against error"),
        &format!("seconds per render (median of {RENDER_REPEATS})"),
        "mean |difference| from exact (0 at the floor)",
        Axis::LogOrZero { zero_at: -6 },
        renders
            .iter()
            .map(|r| {
                let name = model_name(r.model);
                series(name, vec![(r.seconds, r.mean_error)])
            })
            .collect(),
    );
    vec![vec![formula, render]]
}

/// The three files' paths: beside `--out`, or in `out/`.
fn chart_paths(out: Option<&Path>) -> [PathBuf; 3] {
    let (folder, stem) = match out {
        Some(path) => (
            common::image_io::parent_dir(path),
            path.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "lesson05_fresnel".to_string()),
        ),
        None => (PathBuf::from("out"), "lesson05_fresnel".to_string()),
    };
    ["curves", "errors", "speed"].map(|part| folder.join(format!("{stem}_{part}.png")))
}

/// `--chart`: checks the three paths, measures, draws the three files (all or none), and
/// then prints the measurements: a stdout that cannot take them loses no chart.
pub fn run_charts(switches: &Switches, context: &RunContext<'_>) -> Result<()> {
    let paths = chart_paths(context.common.out.as_deref());
    for path in &paths {
        check_output_path(path).map_err(|err| BadInput(format!("--chart: {err:#}")))?;
    }
    let scene = switches.prepare_scene(context.scene()?).into_owned();
    let task = format!("{}: --chart", Switches::NAME);
    let plan = planned_renders(switches, &scene, RENDER_SIZE);
    let estimate = estimate_plan(&task, &plan, context.renderer, context.common.max_rays)?;
    let (curves, errors) = charts();
    let costs = measure_costs();
    let _progress = context
        .renderer
        .task_estimated(task, chart_renders(), estimate);
    let renders = render_costs(switches, &scene, RENDER_SIZE, context.renderer);
    let pictures = [curves, errors, speed_charts(&costs, &renders)];
    let mut files = Vec::with_capacity(pictures.len());
    for (path, rows) in paths.iter().zip(&pictures) {
        files.push((path.clone(), png_bytes(&draw_chart_rows(rows)?)?));
    }
    write_all_atomically(&files)?;
    for path in &paths {
        common::note!("lesson05_fresnel: wrote {}", display_path(path));
    }
    let mut lines = vec!["method,ns_per_evaluation,max_error".to_string()];
    lines.extend(costs.iter().map(|cost| {
        format!(
            "{},{:.2},{:.6}",
            cost.method, cost.nanoseconds, cost.max_error
        )
    }));
    lines.push("fresnel,render_seconds,mean_abs_error,visible_pixels,rays_per_pixel".to_string());
    lines.extend(renders.iter().map(|render| {
        format!(
            "{},{:.4},{:.6},{:.4},{:.3}",
            model_name(render.model),
            render.seconds,
            render.mean_error,
            render.visible,
            render.rays_per_pixel
        )
    }));
    print_lines(lines)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--chart`'s plan is the renders it makes, as many times: at 16×9 every pixel is in the
    /// estimate's sample, so the plan's estimate is exactly the rays its renders cast.
    #[test]
    fn the_charts_plan_is_every_render_it_makes() {
        let scene = common::cli::load_scene(&common::lesson::default_scene::<Switches>()).unwrap();
        let settings = RenderSettings {
            width: 16,
            height: 9,
            spp: 1,
        };
        let switches = Switches::default();
        let renderer = Renderer::new(Some(1)).unwrap();
        let plan = planned_renders(&switches, &scene, settings);
        assert_eq!(plan.iter().map(|p| p.times).sum::<u64>(), chart_renders());
        let estimate = estimate_plan("--chart", &plan, &renderer, f64::INFINITY).unwrap();
        let _task = renderer.task_estimated("--chart", chart_renders(), estimate);
        render_costs(&switches, &scene, settings, &renderer);
        assert_eq!(renderer.task_renders(), Some(chart_renders()));
        assert_eq!(renderer.task_rays(), Some(estimate.rays as u64));
    }
}
