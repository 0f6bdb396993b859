//! `--chart`: image error, render time and rays per pixel against the depth limit, and what
//! `--min-weight` buys instead.
//!
//! The scene (the default one, or `--scene`) is rendered at [`RENDER_SIZE`] with every
//! `--max-depth` from 0 to [`DEPTHS_CHARTED`], the other switches as given, and compared with
//! a reference. Then with `--max-depth` at the reference's depth and each of [`MIN_WEIGHTS`]
//! as `--min-weight`: the weight alone ends the branches.
//!
//! The reference is rendered at [`REFERENCE_DEPTH`], the deepest the switches go, with the
//! tiny minimum weight [`REFERENCE_MIN_WEIGHT`]: without one, the default scene's tree grows
//! about 1.3 times with every bounce (25 800 rays per camera ray at depth 48, a hundred
//! seconds), nearly all of them carrying nothing visible. How much that weight changes the
//! reference is measured, by rendering it again with a tenth of it, and printed; and so is how
//! much the rays it cuts off change it (light that total internal reflection traps, which is
//! still inside after [`REFERENCE_DEPTH`] bounces), by rendering it again with those rays
//! bringing back the background instead of black. The larger is the reference's error bar.
//!
//! One PNG, beside `--out` and named after it with `_depth` added, or
//! `out/lesson06_ray_depth_depth.png`:
//! 1. error against depth, as a fraction of the reference's mean radiance, beside the
//!    reference's own error bar: error falls, and past the knee more depth buys no picture;
//! 2. the rays each camera ray spawns against depth, beside 2^(depth+1) − 1, the full binary
//!    tree that a surface splitting every ray in two would grow;
//! 3. error against those rays, for the fixed depths and for the minimum weights: the cost as
//!    nothing but the switches changes it;
//! 4. error against time, the same points as a clock measures them.
//!
//! Times are the median of [`RENDER_REPEATS`] renders on the renderer's threads: the machine
//! and its load change them, their order is what matters.

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use anyhow::Result;
use common::chart::{Axis, Chart, Series, save_chart_rows};
use common::cli::BadInput;
use common::console::print_lines;
use common::image_io::check_output_path;
use common::lesson::{
    Lesson, Planned, RunContext, display_path, estimate_plan, render_lesson, render_median,
};
use common::render::{Frame, RenderSettings, Renderer};
use common::scene::Scene;

use crate::{OnDepthExhausted, Switches, full_tree_rays};

/// The depths charted: 0 to this.
pub const DEPTHS_CHARTED: u32 = 16;
/// The depth of the reference image every other is compared with.
pub const REFERENCE_DEPTH: u32 = crate::DEEPEST;
/// The minimum weight of the reference's branches.
pub const REFERENCE_MIN_WEIGHT: f32 = 1.0e-6;
/// The `--min-weight` values charted, with `--max-depth` at [`REFERENCE_DEPTH`].
pub const MIN_WEIGHTS: [f32; 5] = [0.1, 0.03, 0.01, 0.003, 0.001];
/// How many renders each time is the median of.
pub const RENDER_REPEATS: usize = 5;
/// The size the chart renders at.
pub const RENDER_SIZE: RenderSettings = RenderSettings {
    width: 480,
    height: 270,
    spp: 1,
};

/// One render's cost and accuracy against the reference.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthPoint {
    /// The `--max-depth` it was rendered with.
    pub max_depth: u32,
    /// The `--min-weight` it was rendered with.
    pub min_weight: f32,
    /// Median seconds per render.
    pub seconds: f64,
    /// Mean absolute difference from the reference, per channel, in linear radiance, as a
    /// fraction of the reference's mean radiance.
    pub error: f64,
    /// Rays of the tree (camera, reflected, refracted: not shadow rays) per camera ray.
    pub tree_rays: f64,
    /// Rays that were not cast because they were deeper than the limits allow.
    pub out_of_depth: u64,
    /// Rays that were not cast because their branch weighed less than `--min-weight`.
    pub below_min_weight: u64,
}

/// The mean absolute difference of `frame` from `reference`, per channel, as a fraction of
/// the reference's mean (or the plain mean difference when the reference is black).
pub fn relative_error(frame: &Frame, reference: &Frame) -> f64 {
    let (mut difference, mut total) = (0.0f64, 0.0f64);
    for (a, b) in frame.pixels.iter().zip(&reference.pixels) {
        difference += (*a - *b).abs().element_sum() as f64;
        total += b.element_sum() as f64;
    }
    if total > 0.0 {
        difference / total
    } else {
        difference / (3 * reference.pixels.len().max(1)) as f64
    }
}

/// Renders `lesson` [`RENDER_REPEATS`] times: the median time and the last frame.
fn timed(
    lesson: &Switches,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
) -> (f64, Frame) {
    render_median(lesson, scene, settings, renderer, RENDER_REPEATS)
}

/// Renders `lesson` and measures it against `reference`.
fn measure(
    lesson: &Switches,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    reference: &Frame,
) -> DepthPoint {
    let (seconds, frame) = timed(lesson, scene, settings, renderer);
    point(lesson, seconds, &frame, reference)
}

/// What a render of `lesson` that took `seconds` and made `frame` cost, and its error.
fn point(lesson: &Switches, seconds: f64, frame: &Frame, reference: &Frame) -> DepthPoint {
    let stats = frame.stats;
    let tree = stats.camera + stats.reflection + stats.refraction;
    DepthPoint {
        max_depth: lesson.max_depth,
        min_weight: lesson.min_weight,
        seconds,
        error: relative_error(frame, reference),
        tree_rays: tree as f64 / stats.camera.max(1) as f64,
        out_of_depth: stats.out_of_depth,
        below_min_weight: stats.below_min_weight,
    }
}

/// What `--chart` measures.
#[derive(Clone, Debug, PartialEq)]
pub struct DepthChart {
    /// The reference, measured against itself (its time and rays).
    pub reference: DepthPoint,
    /// How far the reference moves when its minimum weight is divided by ten.
    pub reference_weight_change: f64,
    /// How far the reference moves when the rays it cuts off (past its depth, or below its
    /// minimum weight) bring back something else ([`cut_off_switched`]): above all light that
    /// total internal reflection traps, still inside after [`REFERENCE_DEPTH`] bounces.
    pub reference_cut_off: f64,
    /// The same, at the pixel it moves most: the largest difference of one channel, in
    /// linear radiance.
    pub reference_cut_off_largest: f32,
    /// The larger of the two: the reference's error bar, below which the other points cannot
    /// be told apart from it.
    pub reference_uncertainty: f64,
    /// `--max-depth` 0, 1, ...
    pub depths: Vec<DepthPoint>,
    /// Each minimum weight, at the reference's depth.
    pub weighted: Vec<DepthPoint>,
}

/// The reference's switches with what a ray cut off brings back switched: the background
/// where it brought black, black otherwise.
pub fn cut_off_switched(reference: &Switches) -> Switches {
    let on_depth_exhausted = match reference.on_depth_exhausted {
        OnDepthExhausted::Black => OnDepthExhausted::Background,
        _ => OnDepthExhausted::Black,
    };
    Switches {
        on_depth_exhausted,
        ..reference.clone()
    }
}

/// Measures `switches` on `scene` at every depth from 0 to `deepest` and at every minimum
/// weight of `weights`, each against the reference.
pub fn measure_depths(
    switches: &Switches,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    deepest: u32,
    weights: &[f32],
) -> DepthChart {
    let scene = switches.prepare_scene(scene);
    let with = |max_depth: u32, min_weight: f32| Switches {
        max_depth,
        min_weight,
        ..switches.clone()
    };
    let reference_lesson = with(REFERENCE_DEPTH, REFERENCE_MIN_WEIGHT);
    let (seconds, reference) = timed(&reference_lesson, &scene, settings, renderer);
    let finer = with(REFERENCE_DEPTH, REFERENCE_MIN_WEIGHT / 10.0);
    let finer = render_lesson(&finer, &scene, settings, renderer);
    let cut_off = render_lesson(
        &cut_off_switched(&reference_lesson),
        &scene,
        settings,
        renderer,
    );
    let reference_weight_change = relative_error(&finer, &reference);
    let reference_cut_off = relative_error(&cut_off, &reference);
    let pairs = cut_off.pixels.iter().zip(&reference.pixels);
    let largest = pairs.map(|(a, b)| (*a - *b).abs().max_element());
    DepthChart {
        reference: point(&reference_lesson, seconds, &reference, &reference),
        reference_weight_change,
        reference_cut_off,
        reference_cut_off_largest: largest.fold(0.0, f32::max),
        reference_uncertainty: reference_weight_change.max(reference_cut_off),
        depths: (0..=deepest)
            .map(|d| measure(&with(d, 0.0), &scene, settings, renderer, &reference))
            .collect(),
        weighted: weights
            .iter()
            .map(|&w| {
                measure(
                    &with(REFERENCE_DEPTH, w),
                    &scene,
                    settings,
                    renderer,
                    &reference,
                )
            })
            .collect(),
    }
}

fn series(name: impl Into<String>, points: Vec<(f64, f64)>) -> Series {
    Series {
        name: name.into(),
        points,
    }
}

/// The four charts, from the measurements: one quantity on each axis, and beside the times
/// (which the machine's load moves) the rays cast (which nothing but the switches moves).
pub fn chart_rows(measured: &DepthChart) -> Vec<Vec<Chart>> {
    let DepthChart {
        reference,
        reference_uncertainty,
        depths,
        weighted,
        ..
    } = measured;
    let depth_axis = "--max-depth";
    let error_axis = "error, fraction of the mean (0 at the floor)";
    let against_depth = |f: &dyn Fn(&DepthPoint) -> f64| -> Vec<(f64, f64)> {
        depths.iter().map(|p| (p.max_depth as f64, f(p))).collect()
    };
    let knee = Chart {
        title: format!("error against depth (the reference's own: {reference_uncertainty:.0e})"),
        x_label: depth_axis.to_string(),
        y_label: error_axis.to_string(),
        x_axis: Axis::Linear,
        y_axis: Axis::LogOrZero { zero_at: -6 },
        series: vec![
            series("error", against_depth(&|p| p.error)),
            series(
                "reference's own",
                against_depth(&|_| *reference_uncertainty),
            ),
        ],
    };
    let tree = Chart {
        title: "rays per camera ray against depth".to_string(),
        x_label: depth_axis.to_string(),
        y_label: "camera, reflected and refracted rays".to_string(),
        x_axis: Axis::Linear,
        y_axis: Axis::Log,
        series: vec![
            series("this scene", against_depth(&|p| p.tree_rays)),
            series(
                "2^(d+1) - 1",
                against_depth(&|p| full_tree_rays(p.max_depth) as f64),
            ),
        ],
    };
    // Error against a cost, for the fixed depths and for each minimum weight.
    let against = |cost: &dyn Fn(&DepthPoint) -> f64| -> Vec<Series> {
        let mut lines = vec![series(
            format!("depth 0..{}", depths.last().map_or(0, |p| p.max_depth)),
            depths.iter().map(|p| (cost(p), p.error)).collect(),
        )];
        lines.extend(weighted.iter().map(|p| {
            series(
                format!("min-weight {}", p.min_weight),
                vec![(cost(p), p.error)],
            )
        }));
        lines
    };
    let by_rays = Chart {
        title: format!("error against rays; min-weight at depth {REFERENCE_DEPTH}"),
        x_label: "rays per camera ray (camera, reflected, refracted)".to_string(),
        y_label: error_axis.to_string(),
        x_axis: Axis::Log,
        y_axis: Axis::LogOrZero { zero_at: -6 },
        series: against(&|p| p.tree_rays),
    };
    let by_time = Chart {
        title: format!(
            "error against time (the reference: {:.3} s)",
            reference.seconds
        ),
        x_label: format!("seconds per render (median of {RENDER_REPEATS})"),
        y_label: error_axis.to_string(),
        x_axis: Axis::Log,
        y_axis: Axis::LogOrZero { zero_at: -6 },
        series: against(&|p| p.seconds),
    };
    vec![vec![knee, tree], vec![by_rays, by_time]]
}

/// The chart's path: beside `--out`, or in `out/`.
fn chart_path(out: Option<&Path>) -> PathBuf {
    let name = Switches::NAME;
    match out {
        Some(path) => {
            let stem = path
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| name.to_string());
            common::image_io::parent_dir(path).join(format!("{stem}_depth.png"))
        }
        None => Path::new("out").join(format!("{name}_depth.png")),
    }
}

/// The CSV header `--chart` prints, for the rows of [`csv_row`].
pub const CSV_HEADER: &str = "run,max_depth,min_weight,seconds,relative_error,\
                              tree_rays_per_camera_ray,out_of_depth,below_min_weight";

/// One CSV row: `kind` (reference, depth or min-weight) and the point's numbers.
pub fn csv_row(kind: &str, point: &DepthPoint) -> String {
    format!(
        "{kind},{},{},{:.5},{:.6e},{:.3},{},{}",
        point.max_depth,
        point.min_weight,
        point.seconds,
        point.error,
        point.tree_rays,
        point.out_of_depth,
        point.below_min_weight
    )
}

/// How many renders [`measure_depths`] makes up to `deepest` and at `weights` minimum
/// weights: the reference, timed, one with a tenth of its minimum weight and one with its cut
/// off rays switched, then each depth and each minimum weight, timed.
pub fn chart_renders(deepest: u32, weights: usize) -> u64 {
    let timed = 1 + (deepest as usize + 1) + weights;
    (timed * RENDER_REPEATS + 2) as u64
}

/// Every render [`measure_depths`] makes up to `deepest` and at `weights`, with how many
/// times (as [`chart_renders`] counts them), to be estimated before any starts.
pub fn planned_renders<'a>(
    switches: &Switches,
    scene: &'a Scene,
    settings: RenderSettings,
    deepest: u32,
    weights: &[f32],
) -> Vec<Planned<'a, Switches>> {
    let planned = |max_depth: u32, min_weight: f32, times: usize| Planned {
        lesson: Switches {
            max_depth,
            min_weight,
            ..switches.clone()
        },
        scene: Cow::Borrowed(scene),
        settings,
        times: times as u64,
    };
    let reference = planned(REFERENCE_DEPTH, REFERENCE_MIN_WEIGHT, RENDER_REPEATS);
    let cut_off = Planned {
        lesson: cut_off_switched(&reference.lesson),
        times: 1,
        ..planned(REFERENCE_DEPTH, REFERENCE_MIN_WEIGHT, 1)
    };
    let mut plan = vec![
        reference,
        planned(REFERENCE_DEPTH, REFERENCE_MIN_WEIGHT / 10.0, 1),
        cut_off,
    ];
    plan.extend((0..=deepest).map(|depth| planned(depth, 0.0, RENDER_REPEATS)));
    plan.extend(
        weights
            .iter()
            .map(|&weight| planned(REFERENCE_DEPTH, weight, RENDER_REPEATS)),
    );
    plan
}

/// `--chart`: checks the chart's path, measures, draws the chart, and then prints the
/// measurements as CSV: a stdout that cannot take them loses no chart.
pub fn run_charts(switches: &Switches, context: &RunContext<'_>) -> Result<()> {
    let path = chart_path(context.common.out.as_deref());
    check_output_path(&path).map_err(|err| BadInput(format!("--chart: {err:#}")))?;
    let task = format!("{}: --chart", Switches::NAME);
    let plan = planned_renders(
        switches,
        context.scene()?,
        RENDER_SIZE,
        DEPTHS_CHARTED,
        &MIN_WEIGHTS,
    );
    let estimate = estimate_plan(&task, &plan, context.renderer, context.common.max_rays)?;
    let renders = chart_renders(DEPTHS_CHARTED, MIN_WEIGHTS.len());
    let _progress = context.renderer.task_estimated(task, renders, estimate);
    let measured = measure_depths(
        switches,
        context.scene()?,
        RENDER_SIZE,
        context.renderer,
        DEPTHS_CHARTED,
        &MIN_WEIGHTS,
    );
    save_chart_rows(&chart_rows(&measured), &path)?;
    common::note!("{}: wrote {}", Switches::NAME, display_path(&path));
    common::note!(
        "{}: the reference moves by {:.1e} of its mean with a tenth of its minimum weight, \
         and by {:.1e} ({:.2} at the pixel where most) with the rays it cuts off bringing back \
         {}: errors below {:.1e} are its own",
        Switches::NAME,
        measured.reference_weight_change,
        measured.reference_cut_off,
        measured.reference_cut_off_largest,
        match cut_off_switched(switches).on_depth_exhausted {
            OnDepthExhausted::Background => "the background instead of black",
            _ => "black instead",
        },
        measured.reference_uncertainty
    );
    let mut lines = vec![
        CSV_HEADER.to_string(),
        csv_row("reference", &measured.reference),
    ];
    lines.extend(measured.depths.iter().map(|point| csv_row("depth", point)));
    lines.extend(
        measured
            .weighted
            .iter()
            .map(|point| csv_row("min-weight", point)),
    );
    print_lines(lines)
}

#[cfg(test)]
mod tests {
    use super::*;
    use common::Vec3;

    /// `--chart`'s plan is the renders it makes, as many times: at 16×9 every pixel is in the
    /// estimate's sample, so the plan's estimate is exactly the rays the chart casts; past
    /// `--max-rays` for the whole it is refused, naming its renders.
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
        let weights = [0.1, 0.01];
        let plan = planned_renders(&switches, &scene, settings, 2, &weights);
        let renders = chart_renders(2, weights.len());
        assert_eq!(plan.iter().map(|p| p.times).sum::<u64>(), renders);
        let estimate = estimate_plan("--chart", &plan, &renderer, f64::INFINITY).unwrap();
        assert!(!estimate.at_least);
        let _task = renderer.task_estimated("--chart", renders, estimate);
        measure_depths(&switches, &scene, settings, &renderer, 2, &weights);
        assert_eq!(renderer.task_renders(), Some(renders));
        assert_eq!(renderer.task_rays(), Some(estimate.rays as u64));
        let refused = estimate_plan("--chart", &plan, &renderer, estimate.rays - 1.0);
        let why = refused.unwrap_err().to_string();
        assert!(
            why.starts_with(&format!("--chart ({renders} renders) would cast")),
            "{why}"
        );
    }

    fn frame(pixels: Vec<Vec3>) -> Frame {
        Frame::row(pixels)
    }

    #[test]
    fn relative_error_is_the_mean_difference_over_the_reference_s_mean() {
        let reference = frame(vec![Vec3::splat(2.0), Vec3::ZERO]);
        let image = frame(vec![Vec3::new(1.0, 2.0, 2.0), Vec3::new(0.0, 0.0, 3.0)]);
        // |differences| 1 + 3 over a reference summing to 6.
        assert_eq!(relative_error(&image, &reference), 4.0 / 6.0);
        assert_eq!(relative_error(&reference, &reference), 0.0);
        // Against black, the plain mean difference per channel: 3 over 2 pixels x 3.
        let black = frame(vec![Vec3::ZERO, Vec3::ZERO]);
        let grey = frame(vec![Vec3::ONE, Vec3::ZERO]);
        assert_eq!(relative_error(&grey, &black), 0.5);
        assert_eq!(relative_error(&black, &black), 0.0);
    }

    fn point(max_depth: u32, min_weight: f32, seconds: f64, error: f64) -> DepthPoint {
        DepthPoint {
            max_depth,
            min_weight,
            seconds,
            error,
            tree_rays: 1.0 + max_depth as f64,
            out_of_depth: 7,
            below_min_weight: 0,
        }
    }

    #[test]
    fn the_csv_rows_hold_every_number() {
        let row = csv_row("depth", &point(3, 0.0, 0.01, 1.2345e-3));
        assert_eq!(row, "depth,3,0,0.01000,1.234500e-3,4.000,7,0");
        assert_eq!(CSV_HEADER.split(',').count(), row.split(',').count());
        assert!(CSV_HEADER.starts_with("run,max_depth,min_weight,seconds,relative_error,tree"));
    }

    #[test]
    fn the_charts_plot_what_was_measured() {
        let measured = DepthChart {
            reference: point(63, 1e-6, 2.0, 0.0),
            reference_weight_change: 1e-7,
            reference_cut_off: 1e-6,
            reference_cut_off_largest: 1e-3,
            reference_uncertainty: 1e-6,
            depths: vec![point(0, 0.0, 0.5, 0.1), point(1, 0.0, 1.0, 0.01)],
            weighted: vec![point(63, 0.01, 0.7, 0.001)],
        };
        let rows = chart_rows(&measured);
        assert_eq!(rows.iter().map(Vec::len).collect::<Vec<_>>(), [2, 2]);
        let (knee, tree) = (&rows[0][0], &rows[0][1]);
        let (by_rays, by_time) = (&rows[1][0], &rows[1][1]);
        let points = |chart: &Chart, name: &str| {
            let line = chart.series.iter().find(|s| s.name == name);
            line.unwrap_or_else(|| panic!("{name} in {}", chart.title))
                .points
                .clone()
        };
        assert_eq!(points(knee, "error"), [(0.0, 0.1), (1.0, 0.01)]);
        assert_eq!(points(knee, "reference's own"), [(0.0, 1e-6), (1.0, 1e-6)]);
        assert_eq!(knee.series.len(), 2, "error alone on its axis: no time");
        assert_eq!(points(tree, "this scene"), [(0.0, 1.0), (1.0, 2.0)]);
        assert_eq!(points(tree, "2^(d+1) - 1"), [(0.0, 1.0), (1.0, 3.0)]);
        assert_eq!(points(by_time, "depth 0..1"), [(0.5, 0.1), (1.0, 0.01)]);
        assert_eq!(points(by_time, "min-weight 0.01"), [(0.7, 0.001)]);
        assert_eq!(points(by_rays, "depth 0..1"), [(1.0, 0.1), (2.0, 0.01)]);
        assert_eq!(points(by_rays, "min-weight 0.01"), [(64.0, 0.001)]);
        // Errors down to a millionth keep their height; zero sits on the floor below.
        for chart in [knee, by_rays, by_time] {
            assert_eq!(
                chart.y_axis,
                Axis::LogOrZero { zero_at: -6 },
                "{}",
                chart.title
            );
        }
        assert_eq!(
            (tree.y_axis, by_rays.x_axis, by_time.x_axis),
            (Axis::Log, Axis::Log, Axis::Log)
        );
        assert!(by_time.title.contains("2.000 s") && knee.title.contains("1e-6"));
        for chart in rows.iter().flatten() {
            assert_eq!(common::chart::hidden_series(chart), None, "{}", chart.title);
        }
    }
}
