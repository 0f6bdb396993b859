//! The cost estimate ([`Renderer::estimate`]) against the rays the render then casts, on
//! scenes where nearly every pixel is cheap and a few cost thousands of times more: a cluster
//! of small glass balls that a regular grid of samples falls between, and lesson 06's default
//! scene small and deep, where a handful of pixels through the diamond cast nearly every ray.
//!
//! An estimate that saw its whole sample ("about") is within [`ABOUT`] of the rays cast, either
//! way. One whose ray budget ran out ("at least") is a lower bound, up to the error of its
//! sample: never more than [`AT_LEAST_OVER`] times the rays cast. (Lesson 06 at 32x18 and 64x36
//! and `--max-depth 63` casts 10^9 rays and more, minutes of rendering: there the estimate is
//! held to being "at least", and the bound is checked where the render is affordable with a
//! budget small enough to run out the same way.)

use common::lesson::{Lesson, default_scene, render_lesson};
use common::render::{Budget, CostEstimate, ESTIMATE_BUDGET, RenderSettings, Renderer};
use common::scene::Scene;
use lesson06_ray_depth::Switches as Depth;

/// How far an "about" estimate may be from the rays cast, as a factor either way.
const ABOUT: f64 = 2.0;
/// How far above the rays cast an "at least" estimate may be.
const AT_LEAST_OVER: f64 = 1.25;

fn depth(max_depth: u32) -> Depth {
    testkit::cli::<Depth>(&["--max-depth", &max_depth.to_string()]).lesson
}

fn settings(width: u32, height: u32) -> RenderSettings {
    RenderSettings {
        width,
        height,
        spp: 1,
    }
}

fn estimate(
    lesson: &Depth,
    scene: &Scene,
    settings: RenderSettings,
    budget: Budget,
) -> CostEstimate {
    let renderer = Renderer::new(Some(1)).unwrap();
    renderer.estimate_within_budget(scene, settings, |s, r, st| lesson.trace(s, r, st), budget)
}

/// The estimate of `lesson` over the rays its render casts, checked against the factor its
/// kind allows; printed, so that the run shows every factor measured.
fn holds(what: &str, lesson: &Depth, scene: &Scene, settings: RenderSettings, budget: Budget) {
    let estimate = estimate(lesson, scene, settings, budget);
    let renderer = Renderer::new(None).unwrap();
    let cast = render_lesson(lesson, scene, settings, &renderer)
        .stats
        .total() as f64;
    let factor = estimate.rays / cast;
    println!("{what}: estimated {estimate}, cast {cast:.3e}: factor {factor:.3}");
    if estimate.at_least {
        assert!(
            factor <= AT_LEAST_OVER,
            "{what}: {estimate:?} against {cast}"
        );
    } else {
        assert!(
            (1.0 / ABOUT..=ABOUT).contains(&factor),
            "{what}: {estimate:?} against {cast}"
        );
    }
}

fn cluster() -> Scene {
    let path = common::lesson::workspace_dir().join("tests/scenes/glass_cluster.toml");
    common::cli::load_scene(&path).unwrap()
}

/// The cluster of 27 small glass balls, at `--max-depth 24`: a few dozen pixels through it
/// cast nearly every ray. The regular grid of the old estimate fell between them and said a
/// hundredth of the cost.
#[test]
fn the_estimate_finds_a_cluster_of_small_glass_balls() {
    let scene = cluster();
    holds(
        "cluster 320x180 depth 24",
        &depth(24),
        &scene,
        settings(320, 180),
        ESTIMATE_BUDGET,
    );
    holds(
        "cluster 480x270 depth 24",
        &depth(24),
        &scene,
        settings(480, 270),
        ESTIMATE_BUDGET,
    );
}

/// Lesson 06's default scene at 32x18 and 64x36 (lesson 06's exercise 1): every pixel of the
/// smaller is sampled, so the estimate is what the render casts while its budget lasts; at
/// `--max-depth 63` it runs out, says "at least", and is announced as such before the render.
#[test]
fn the_estimate_of_a_small_deep_render_is_exact_or_at_least() {
    let scene = testkit::load(&default_scene::<Depth>());
    for max_depth in [24, 32, 40, 44] {
        let what = format!("lesson 06 32x18 depth {max_depth}");
        holds(
            &what,
            &depth(max_depth),
            &scene,
            settings(32, 18),
            ESTIMATE_BUDGET,
        );
    }
    for max_depth in [32, 40] {
        let what = format!("lesson 06 64x36 depth {max_depth}");
        holds(
            &what,
            &depth(max_depth),
            &scene,
            settings(64, 36),
            ESTIMATE_BUDGET,
        );
    }
    for size in [settings(32, 18), settings(64, 36)] {
        let deepest = estimate(&depth(63), &scene, size, ESTIMATE_BUDGET);
        assert!(deepest.at_least, "{size:?}: {deepest:?}");
    }
    // Where the render is affordable, a budget a tenth of the real one runs out as the real
    // one does at depth 63: the "at least" it then gives is no more than the render casts.
    let small = Budget {
        rays: ESTIMATE_BUDGET.rays / 10,
        ..ESTIMATE_BUDGET
    };
    for (size, max_depth) in [(settings(32, 18), 44), (settings(64, 36), 40)] {
        let what = format!(
            "lesson 06 {}x{} depth {max_depth}, budget {:.0e}",
            size.width, size.height, small.rays as f64
        );
        assert!(
            estimate(&depth(max_depth), &scene, size, small).at_least,
            "{what}"
        );
        holds(&what, &depth(max_depth), &scene, size, small);
    }
}
