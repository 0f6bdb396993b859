//! The cost estimate ([`Renderer::estimate`]) against the rays the render then casts, on
//! scenes where nearly every pixel is cheap and a few cost thousands of times more: a cluster
//! of small glass balls that a regular grid of samples falls between, and lesson 06's default
//! scene small and deep, where a handful of pixels through the diamond cast nearly every ray.
//!
//! An estimate that saw its whole sample ("about") is within [`ABOUT`] of the rays cast, either
//! way. One whose ray budget ran out ("at least") is a lower bound, up to the error of its
//! sample: never more than [`AT_LEAST_OVER`] times the rays cast. A lesson with a depth limit
//! (lesson 06) is then estimated at lower limits and extrapolated ("about ... (extrapolated
//! from depths 31 to 35)"): within [`EXTRAPOLATED`] of the rays cast, either way. (Lesson 06
//! at 32x18 and `--max-depth 63` casts 10^9 rays, minutes of rendering: there the estimate is
//! held to being extrapolated past 10^8, and the factor is checked where the render is
//! affordable, with a budget small enough that the estimate must extrapolate the same way.)

use common::camera::Camera;
use common::cli::{exit_code, run};
use common::lesson::{Lesson, default_scene, estimate_lesson_within_budget, render_lesson};
use common::render::{Budget, CostEstimate, ESTIMATE_BUDGET, RenderSettings, Renderer};
use common::sampling::camera_ray;
use common::scene::Scene;
use common::stats::RayStats;
use lesson06_ray_depth::Switches as Depth;

/// How far an "about" estimate may be from the rays cast, as a factor either way.
const ABOUT: f64 = 2.0;
/// How far above the rays cast an "at least" estimate may be.
const AT_LEAST_OVER: f64 = 1.25;
/// How far an extrapolated estimate may be from the rays cast, as a factor either way.
const EXTRAPOLATED: f64 = 3.0;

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

/// The estimate a run makes (extrapolated where it must be), within `budget`.
fn estimate(
    lesson: &Depth,
    scene: &Scene,
    settings: RenderSettings,
    budget: Budget,
) -> CostEstimate {
    let renderer = Renderer::new(Some(1)).unwrap();
    estimate_lesson_within_budget(lesson, scene, settings, &renderer, budget)
}

/// The sample's estimate alone, never extrapolated: "at least" where the budget runs out.
fn sampled(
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
    holds_for(what, estimate, cast(lesson, scene, settings));
}

/// The rays `lesson`'s render casts.
fn cast(lesson: &Depth, scene: &Scene, settings: RenderSettings) -> f64 {
    let renderer = Renderer::new(None).unwrap();
    render_lesson(lesson, scene, settings, &renderer)
        .stats
        .total() as f64
}

/// `estimate` over `cast`, the rays its render casts, against the factor its kind allows;
/// printed, so that the run shows every factor measured.
fn holds_for(what: &str, estimate: CostEstimate, cast: f64) {
    let factor = estimate.rays / cast;
    println!("{what}: estimated {estimate}, cast {cast:.3e}: factor {factor:.3}");
    if estimate.extrapolated.is_some() {
        assert!(
            (1.0 / EXTRAPOLATED..=EXTRAPOLATED).contains(&factor),
            "{what}: {estimate:?} against {cast}"
        );
    } else if estimate.at_least {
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
/// smaller is sampled, so the estimate is what the render casts while its budget lasts.
#[test]
fn the_estimate_of_a_small_render_is_exact_while_its_budget_lasts() {
    let scene = testkit::load(&default_scene::<Depth>());
    for max_depth in [24, 32] {
        let what = format!("lesson 06 32x18 depth {max_depth}");
        let estimate = estimate(&depth(max_depth), &scene, settings(32, 18), ESTIMATE_BUDGET);
        assert_eq!(estimate.extrapolated, None, "{what}");
        let cast = cast(&depth(max_depth), &scene, settings(32, 18));
        holds_for(&what, estimate, cast);
    }
    holds(
        "lesson 06 64x36 depth 32",
        &depth(32),
        &scene,
        settings(64, 36),
        ESTIMATE_BUDGET,
    );
}

/// A budget a tenth of the real one runs out, at depths the render can afford, as the real one
/// does at depth 63: the sample alone says "at least", no more than the render casts, and the
/// estimate extrapolated from lower depths is within [`EXTRAPOLATED`] of it.
#[test]
fn the_estimate_of_a_deep_render_is_extrapolated_within_its_factor() {
    let scene = testkit::load(&default_scene::<Depth>());
    let small = Budget {
        rays: ESTIMATE_BUDGET.rays / 10,
        ..ESTIMATE_BUDGET
    };
    let cases = [
        (settings(32, 18), 40),
        (settings(32, 18), 44),
        (settings(32, 18), 48),
        (settings(64, 36), 40),
    ];
    for (size, max_depth) in cases {
        let what = format!(
            "lesson 06 {}x{} depth {max_depth}, budget {:.0e}",
            size.width, size.height, small.rays as f64
        );
        let lesson = depth(max_depth);
        let cast = cast(&lesson, &scene, size);
        let alone = sampled(&lesson, &scene, size, small);
        assert!(alone.at_least, "{what}: {alone:?}");
        holds_for(&format!("{what}, sample alone"), alone, cast);
        let extrapolated = estimate(&lesson, &scene, size, small);
        let used = extrapolated.extrapolated.expect("extrapolated");
        assert!(
            used.from < used.to && used.to < max_depth,
            "{what}: {used:?}"
        );
        assert!(!extrapolated.at_least);
        holds_for(&what, extrapolated, cast);
    }
}

/// The rays of the busiest of `threads` threads in `lesson`'s render, from the rays of each
/// row (a row is one thread's work): an even share, or the costliest row if that is more.
fn busiest_thread(lesson: &Depth, scene: &Scene, settings: RenderSettings, threads: usize) -> f64 {
    let scene = lesson.prepare_scene(scene);
    let camera = Camera::new(&scene.camera, settings.width, settings.height);
    let media = scene.media_at(scene.camera.position);
    let rows: Vec<f64> = (0..settings.height)
        .map(|y| {
            let mut stats = RayStats::default();
            for x in 0..settings.width {
                let ray = camera_ray(&camera, &media, settings, x, y, 0);
                lesson.trace(&scene, &ray, &mut stats);
            }
            stats.total() as f64
        })
        .collect();
    let all: f64 = rows.iter().sum();
    (all / threads as f64).max(rows.iter().copied().fold(0.0, f64::max))
}

/// The time an estimate says is that of its busiest thread, whose rays are judged as the
/// render's are, within the same factors: where a few rows through the diamond cast nearly
/// every ray, one thread casts them, and two threads take as long as one. (Its seconds are
/// these rays at the rate the sample ran at, which the machine decides: not tested here.)
#[test]
fn the_busiest_thread_s_rays_are_judged_within_the_factors() {
    let scene = testkit::load(&default_scene::<Depth>());
    let small = Budget {
        rays: ESTIMATE_BUDGET.rays / 10,
        ..ESTIMATE_BUDGET
    };
    let two = Renderer::new(Some(2)).unwrap();
    let cases = [
        ("lesson 06 32x18 depth 32", &scene, 32, ESTIMATE_BUDGET),
        ("lesson 06 32x18 depth 44, extrapolated", &scene, 44, small),
        ("cluster 320x180 depth 24", &cluster(), 24, ESTIMATE_BUDGET),
    ];
    for (what, scene, max_depth, budget) in cases {
        let size = if max_depth == 24 {
            settings(320, 180)
        } else {
            settings(32, 18)
        };
        let lesson = depth(max_depth);
        let estimate = estimate_lesson_within_budget(&lesson, scene, size, &two, budget);
        let busiest = busiest_thread(&lesson, scene, size, 2);
        let as_rays = CostEstimate {
            rays: estimate.busiest_rays,
            ..estimate
        };
        holds_for(&format!("{what}, busiest of two threads"), as_rays, busiest);
    }
    // The deep one: nearly all its rays in a row or two, so its busiest thread has more than
    // an even share, and the estimate says so.
    let deep = estimate_lesson_within_budget(&depth(44), &scene, settings(32, 18), &two, small);
    assert!(deep.busiest_rays > 0.6 * deep.rays, "{deep:?}");
}

/// The cluster of small glass balls, deep, with a budget small enough that the sample runs
/// out inside their trees: refining at the lower depths finds far more than the first pass
/// saw, so the growth of those trees is not known, and the estimate stays "at least", within
/// its factor (extrapolated from the first pass alone, it said "about" a hundredth of the
/// rays). The real budget at depth 32 (3.4e8 rays, not rendered here) says so too.
#[test]
fn small_costly_objects_past_the_budget_leave_the_estimate_at_least() {
    let scene = cluster();
    let small = Budget {
        rays: ESTIMATE_BUDGET.rays / 10,
        ..ESTIMATE_BUDGET
    };
    let size = settings(320, 180);
    let lesson = depth(26);
    let judged = estimate(&lesson, &scene, size, small);
    assert!(
        judged.at_least && judged.extrapolated.is_none(),
        "{judged:?}"
    );
    holds_for(
        "cluster 320x180 depth 26, budget 4e5",
        judged,
        cast(&lesson, &scene, size),
    );
    let deep = estimate(&depth(32), &scene, size, ESTIMATE_BUDGET);
    assert!(deep.at_least, "{deep:?}");
}

/// The case: lesson 06 at 32x18 and `--max-depth 63` casts about 10^9 rays, where the
/// sample alone saw 4 million ("at least"). Its estimate is extrapolated past 10^8 (not
/// rendered: minutes), as the README quotes it, and `--max-rays 1e8` refuses it with exit
/// code 2 before it starts.
#[test]
fn the_deepest_small_render_is_extrapolated_and_refused_past_max_rays() {
    let scene = testkit::load(&default_scene::<Depth>());
    let alone = sampled(&depth(63), &scene, settings(32, 18), ESTIMATE_BUDGET);
    assert!(alone.at_least && alone.rays < 1e8, "{alone:?}");
    let deepest = estimate(&depth(63), &scene, settings(32, 18), ESTIMATE_BUDGET);
    println!("lesson 06 32x18 depth 63: estimated {deepest}");
    assert!(
        deepest.extrapolated.is_some() && !deepest.at_least,
        "{deepest:?}"
    );
    assert!(deepest.rays > 1e8, "{deepest:?}");
    let words = deepest.to_string();
    assert!(words.starts_with("about ") && words.contains("(extrapolated from depths "));
    // The README's "Long renders" quotes it, up to its time (which the machine decides).
    let quoted = &words[..words.find(')').expect("the depths said") + 1];
    let readme = std::fs::read_to_string(common::lesson::workspace_dir().join("README.md"))
        .unwrap()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    assert!(
        readme.contains(&format!("\"{quoted}\"")),
        "README: {quoted}"
    );
    let dir = testkit::scratch("extrapolated-max-rays");
    let out = dir.join("deep.png");
    let args = [
        "--width",
        "32",
        "--height",
        "18",
        "--max-depth",
        "63",
        "--max-rays",
        "1e8",
        "--out",
        out.to_str().unwrap(),
    ];
    let err = run(testkit::cli::<Depth>(&args)).unwrap_err();
    assert_eq!(exit_code(&err), 2, "{err:#}");
    let said = format!("{err:#}");
    assert!(said.contains("past --max-rays 1e8"), "{said}");
    assert!(said.contains("(extrapolated from depths "), "{said}");
    assert!(!out.exists());
}
