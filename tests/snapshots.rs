//! Each lesson's default scene, rendered small, against a committed reference picture.
//!
//! Tolerance: [`common::snapshot::DEFAULT_TOLERANCE`] (a pixel differs when a channel is off by
//! more than 2 levels; at most 0.1 % of pixels may differ, and none by more than 64 levels in
//! any channel). On failure the actual image, the
//! reference and a diff heat-map are written to `target/snapshots/<name>/`. Regenerate the
//! references with `UPDATE_SNAPSHOTS=1 cargo test --release --test snapshots`.

use common::image_io::to_rgb8;
use common::lesson::{Lesson, default_scene, render_lesson};
use common::render::{RenderSettings, Renderer};
use common::snapshot::{DEFAULT_TOLERANCE, check, check_files, compare, failure_dir};
use lesson01_mirror::Switches as Mirror;
use lesson02_epsilon::Switches as Epsilon;

const SMALL: RenderSettings = testkit::settings(160, 90);

fn snapshot<L: Lesson>(name: &str, lesson: &L, settings: RenderSettings) {
    let scene = common::cli::load_scene(&default_scene::<L>()).unwrap();
    let frame = render_lesson(lesson, &scene, settings, &Renderer::new(None).unwrap());
    if let Err(message) = check(name, &to_rgb8(&frame, false), DEFAULT_TOLERANCE) {
        panic!("{message}");
    }
}

#[test]
fn lesson01_mirror() {
    snapshot("lesson01_mirror", &Mirror::default(), SMALL);
}

#[test]
fn lesson01_mirror_reflections_off() {
    let lesson = Mirror {
        reflections: common::switch::Toggle::Off,
    };
    snapshot("lesson01_mirror_reflections_off", &lesson, SMALL);
}

#[test]
fn lesson01_mirror_antialiased() {
    let settings = RenderSettings { spp: 4, ..SMALL };
    snapshot("lesson01_mirror_spp4", &Mirror::default(), settings);
}

#[test]
fn lesson02_epsilon() {
    snapshot("lesson02_epsilon", &Epsilon::default(), SMALL);
}

#[test]
fn lesson02_epsilon_fixed_at_scale_1e4() {
    let lesson = Epsilon {
        scale: 1.0e4,
        ..Default::default()
    };
    snapshot("lesson02_epsilon_scale1e4", &lesson, SMALL);
}

#[test]
fn a_changed_picture_fails_and_leaves_actual_and_diff_images() {
    let scene = common::cli::load_scene(&default_scene::<Mirror>()).unwrap();
    let lesson = Mirror::default();
    let frame = render_lesson(&lesson, &scene, SMALL, &Renderer::new(None).unwrap());
    let original = to_rgb8(&frame, false);
    // A reference of this test's own, so that it neither reads nor disturbs the committed ones.
    let failures = failure_dir("self_test_changed_picture");
    let reference = failures.join("reference.png");
    common::image_io::write_png(&original, &reference).unwrap();

    // Changing a pixel by 2 levels is within tolerance ...
    let mut image = original.clone();
    let p = image.get_pixel(50, 50).0;
    image.put_pixel(50, 50, image::Rgb([p[0].saturating_add(2), p[1], p[2]]));
    check_files(
        "self-test",
        &image,
        DEFAULT_TOLERANCE,
        &reference,
        &failures,
        false,
    )
    .unwrap();

    // ... changing a block of 8x8 pixels (0.4 % of the image, over the 0.1 % allowed) is not.
    for y in 0..8 {
        for x in 0..8 {
            image.put_pixel(x, y, image::Rgb([255, 0, 0]));
        }
    }
    let comparison = compare(&image, &original, DEFAULT_TOLERANCE.max_channel_diff).unwrap();
    assert!(comparison.differing_pixels >= 60, "{comparison:?}");
    assert!(!comparison.within(DEFAULT_TOLERANCE));
    let result = check_files(
        "self-test",
        &image,
        DEFAULT_TOLERANCE,
        &reference,
        &failures,
        false,
    );
    let message = result.expect_err("a changed picture must fail");
    for file in ["actual.png", "expected.png", "diff.png"] {
        let path = failures.join(file);
        assert!(path.exists(), "{} was not written", path.display());
        assert!(message.contains(&path.display().to_string()), "{message}");
    }
    assert!(message.contains("of 14400 pixels"), "{message}");
    let diff = image::open(failures.join("diff.png")).unwrap().to_rgb8();
    assert_ne!(
        diff.get_pixel(0, 0),
        &image::Rgb([0, 0, 0]),
        "changed pixels are lit"
    );
    assert_eq!(
        diff.get_pixel(100, 60),
        &image::Rgb([0, 0, 0]),
        "others are black"
    );
}

#[test]
fn one_pixel_far_off_fails_and_leaves_actual_and_diff_images() {
    let scene = common::cli::load_scene(&default_scene::<Mirror>()).unwrap();
    let frame = render_lesson(
        &Mirror::default(),
        &scene,
        SMALL,
        &Renderer::new(None).unwrap(),
    );
    let original = to_rgb8(&frame, false);
    let failures = failure_dir("self_test_one_pixel_far_off");
    let reference = failures.join("reference.png");
    common::image_io::write_png(&original, &reference).unwrap();
    // One pixel of 14,400 (0.007 %, under the 0.1 % allowed) turned to its opposite colour:
    // every channel at least 100 levels from where it was.
    let mut image = original.clone();
    let p = image.get_pixel(80, 45).0;
    let opposite = p.map(|c| if c < 128 { 255 } else { 0 });
    image.put_pixel(80, 45, image::Rgb(opposite));
    let comparison = compare(&image, &original, DEFAULT_TOLERANCE.max_channel_diff).unwrap();
    assert_eq!(comparison.differing_pixels, 1);
    assert!(comparison.differing_fraction() <= DEFAULT_TOLERANCE.max_differing_fraction);
    let message = check_files(
        "self-test",
        &image,
        DEFAULT_TOLERANCE,
        &reference,
        &failures,
        false,
    )
    .expect_err("one pixel far off must fail");
    assert!(message.contains("1 of 14400 pixels"), "{message}");
    assert!(message.contains("(allowed: 64)"), "{message}");
    for file in ["actual.png", "expected.png", "diff.png"] {
        let path = failures.join(file);
        assert!(message.contains(&path.display().to_string()), "{message}");
    }
    let actual = image::open(failures.join("actual.png")).unwrap().to_rgb8();
    assert_eq!(actual, image, "actual.png is the picture that failed");
    let diff = image::open(failures.join("diff.png")).unwrap().to_rgb8();
    assert_ne!(diff.get_pixel(80, 45), &image::Rgb([0, 0, 0]));
    assert_eq!(diff.get_pixel(79, 45), &image::Rgb([0, 0, 0]));
}

#[test]
fn a_missing_reference_fails_and_leaves_the_render_under_target_snapshots() {
    let name = "self_test_no_such_reference";
    let image = image::RgbImage::from_pixel(4, 2, image::Rgb([10, 20, 30]));
    let message = check(name, &image, DEFAULT_TOLERANCE).expect_err("no reference, no pass");
    assert!(message.contains("cannot read the reference"), "{message}");
    let actual = failure_dir(name).join("actual.png");
    assert!(
        actual.ends_with("snapshots/self_test_no_such_reference/actual.png"),
        "{}",
        actual.display()
    );
    assert!(message.contains(&actual.display().to_string()), "{message}");
    assert_eq!(image::open(&actual).unwrap().to_rgb8(), image);
}

/// The shared snapshot check fails on a picture that is not the reference (lesson 01 with its
/// reflections off, against the reference with them on), and says where to look. (Not run
/// while references are being remade: it would make the wrong picture the reference.)
#[test]
fn the_snapshot_check_fails_on_another_picture() {
    if std::env::var_os("UPDATE_SNAPSHOTS").is_some_and(|v| v == "1") {
        return;
    }
    let scene = common::cli::load_scene(&default_scene::<Mirror>()).unwrap();
    let off = Mirror {
        reflections: common::switch::Toggle::Off,
    };
    let failed = std::panic::catch_unwind(|| testkit::snapshot("lesson01_mirror", &off, &scene));
    let message = failed.expect_err("a different picture passed");
    let message = message
        .downcast_ref::<String>()
        .cloned()
        .unwrap_or_default();
    assert!(message.contains("does not match"), "{message}");
    let _ = std::fs::remove_dir_all(failure_dir("lesson01_mirror"));
}

/// The benchmark scene (`scenes/bench_whitted.toml`, BENCHMARKS.md) at depth 4, as the
/// benchmark renders it: its picture against the reference committed with the straightforward
/// renderer, so that no speed-up of the scene's queries or of the renderer changes it beyond
/// the tolerance; and its rays per pixel, which BENCHMARKS.md's per-ray figures divide by.
#[test]
fn bench_whitted_is_the_picture_and_the_rays_the_benchmark_reports() {
    let scene = common::cli::load_scene(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/bench_whitted.toml"
    )))
    .unwrap();
    let lesson = lesson06_ray_depth::Switches {
        max_depth: 4,
        ..Default::default()
    };
    let settings = testkit::settings(256, 192);
    let frame = render_lesson(&lesson, &scene, settings, &Renderer::new(None).unwrap());
    if let Err(message) = check("bench_whitted", &to_rgb8(&frame, false), DEFAULT_TOLERANCE) {
        panic!("{message}");
    }
    // Per pixel, as BENCHMARKS.md gives them at 1024 x 768: 1 camera ray, 0.31 reflection,
    // 0.21 refraction, 1.90 shadow, 3.42 in all (at this size within a percent of those).
    let pixels = (256 * 192) as f64;
    let per_pixel = |rays: u64| rays as f64 / pixels;
    let rays = &frame.stats;
    assert_eq!(per_pixel(rays.camera), 1.0);
    for (kind, got, want) in [
        ("reflection", per_pixel(rays.reflection), 0.311),
        ("refraction", per_pixel(rays.refraction), 0.208),
        ("shadow", per_pixel(rays.shadow), 1.897),
        ("all", per_pixel(rays.total()), 3.416),
    ] {
        assert!(
            (got / want - 1.0).abs() < 0.01,
            "{kind} rays per pixel {got:.4}, the benchmark's {want}"
        );
    }
    assert_eq!((rays.self_hits, frame.nan_pixels()), (0, 0));
}
