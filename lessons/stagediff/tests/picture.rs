//! The picture: three panels as `common::compare` lays them out, A and B the lessons'
//! headless renders on one scene (each under its label), and a heat-map black exactly where
//! they agree.

use std::process::Command;

use common::chart::label;
use common::compare::GAP;
use common::image_io::to_rgb8;
use common::lesson::Lesson;
use common::scene::Scene;
use common::snapshot::{DEFAULT_TOLERANCE, compare};
use image::{Rgb, RgbImage};
use lesson03_snell::Switches as Snell;
use lesson04_tir::Switches as Tir;
use lesson05_fresnel::Switches as Fresnel;
use lesson06_ray_depth::Switches as Depth;

/// Each render's size: wide enough for a label with switches (`common::chart::label` does
/// not clip a label to its panel).
const WIDTH: u32 = 320;
const HEIGHT: u32 = 180;

/// Runs `stagediff A B` at the snapshot size, with `extra` flags, into a scratch folder, and
/// reads its picture.
fn picture(a: &str, b: &str, extra: &[&str]) -> RgbImage {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("slide.png");
    let output = Command::new(env!("CARGO_BIN_EXE_stagediff"))
        .args([
            a,
            b,
            "--width",
            &WIDTH.to_string(),
            "--height",
            &HEIGHT.to_string(),
        ])
        .args(extra)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let picture = image::open(&out).unwrap().to_rgb8();
    assert_eq!(
        (picture.width(), picture.height()),
        (3 * WIDTH + 2 * GAP, HEIGHT),
        "three panels, two gaps"
    );
    picture
}

/// The panel `index` (0, 1, 2) of `picture`.
fn panel(picture: &RgbImage, index: u32) -> RgbImage {
    let left = index * (WIDTH + GAP);
    RgbImage::from_fn(WIDTH, HEIGHT, |x, y| *picture.get_pixel(left + x, y))
}

/// Where a label `text` covers its panel: the pixels it changes on a white panel (its box,
/// which darkens) or on a black one (its letters, which are white).
fn label_mask(text: &str) -> Vec<bool> {
    let changed = |shade: u8| -> Vec<bool> {
        let plain = RgbImage::from_pixel(WIDTH, HEIGHT, Rgb([shade; 3]));
        let mut labelled = plain.clone();
        label(&mut labelled, text, 6, 4);
        labelled
            .pixels()
            .zip(plain.pixels())
            .map(|(a, b)| a != b)
            .collect()
    };
    changed(255)
        .into_iter()
        .zip(changed(0))
        .map(|(in_box, on_letter)| in_box || on_letter)
        .collect()
}

/// The heat-map panel's words: its label, and under it the legend (`--compare`'s colour bar
/// and its largest difference), wherever the legend with the widest number would stand.
fn heat_mask(text: &str) -> Vec<bool> {
    let mut mask = label_mask(text);
    let below_label = 4 + common::chart::label_size(text).1 + 4;
    let mut scratch = RgbImage::new(WIDTH, HEIGHT);
    let legend = common::compare::draw_heat_legend(
        &mut scratch,
        255,
        common::compare::LEGEND_TEXT_PX,
        6,
        below_label,
    );
    if let Some(legend) = legend {
        let area = legend.area;
        for y in area.y..(area.y + area.height).min(HEIGHT) {
            for x in area.x..(area.x + area.width).min(WIDTH) {
                mask[(y * WIDTH + x) as usize] = true;
            }
        }
    }
    mask
}

/// `image` with the pixels under `mask` taken from `under`, so that a comparison sees only
/// the rest.
fn unmasked(image: &RgbImage, under: &RgbImage, mask: &[bool]) -> RgbImage {
    RgbImage::from_fn(WIDTH, HEIGHT, |x, y| {
        if mask[(y * WIDTH + x) as usize] {
            *under.get_pixel(x, y)
        } else {
            *image.get_pixel(x, y)
        }
    })
}

/// `lesson` on `scene`, as the lessons' own tests render it.
fn headless<L: Lesson>(lesson: &L, scene: &Scene) -> RgbImage {
    let frame = testkit::render(lesson, scene, testkit::settings(WIDTH, HEIGHT));
    to_rgb8(&frame, false)
}

/// Checks the panels of `picture` against the two renders and the heat-map against their
/// agreement; returns how many pixels agree and how many differ, outside the labels.
fn check_panels(
    picture: &RgbImage,
    a: &RgbImage,
    b: &RgbImage,
    labels: [&str; 3],
) -> (usize, usize) {
    for (index, (render, text)) in [(a, labels[0]), (b, labels[1])].into_iter().enumerate() {
        let shown = panel(picture, index as u32);
        let mask = label_mask(text);
        assert!(
            mask.iter().filter(|&&m| m).count() > 100,
            "{text}: a label is drawn"
        );
        let comparison = compare(
            &unmasked(&shown, render, &mask),
            render,
            DEFAULT_TOLERANCE.max_channel_diff,
        )
        .unwrap();
        assert!(
            comparison.within(DEFAULT_TOLERANCE),
            "panel {index} is not the headless render: {}",
            comparison.describe(DEFAULT_TOLERANCE)
        );
        // The label is there: under it, the panel is not the render.
        let under_label = shown
            .pixels()
            .zip(render.pixels())
            .zip(&mask)
            .filter(|((p, q), m)| **m && p != q)
            .count();
        assert!(under_label > 100, "{text}: {under_label} pixels of a label");
    }
    let heat = panel(picture, 2);
    let mask = heat_mask(labels[2]);
    let (mut agree, mut differ) = (0, 0);
    for (i, ((p, q), h)) in a.pixels().zip(b.pixels()).zip(heat.pixels()).enumerate() {
        if mask[i] {
            continue;
        }
        let black = h.0 == [0, 0, 0];
        assert_eq!(
            black,
            p == q,
            "heat-map pixel {i}: A {p:?}, B {q:?}, heat {h:?}"
        );
        if black {
            agree += 1;
        } else {
            differ += 1;
        }
    }
    // The gaps are white, top to bottom.
    for x in [WIDTH, 2 * WIDTH + GAP] {
        for gap in 0..GAP {
            for y in 0..HEIGHT {
                assert_eq!(
                    picture.get_pixel(x + gap, y).0,
                    [255, 255, 255],
                    "gap at {x}, {y}"
                );
            }
        }
    }
    (agree, differ)
}

/// The share of pixels that differ between `a` and `b`, as the heat-map's label writes it.
fn heat_label(a: &RgbImage, b: &RgbImage) -> String {
    let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    let percent = 100.0 * differing as f64 / f64::from(WIDTH * HEIGHT);
    format!("|A - B|: {percent:.2} % of pixels differ")
}

/// By default both lessons render the later one's scene, lesson 04's: lesson 03's black
/// beyond the critical angle is the only difference, so the heat-map is black inside Snell's
/// window and lit outside it (each on its own scene, every pixel differed).
#[test]
fn both_lessons_render_the_later_lesson_s_scene() {
    let scene = testkit::lesson_scene::<Tir>();
    let (a, b) = (
        headless(&Snell::default(), &scene),
        headless(&Tir::default(), &scene),
    );
    let heat = heat_label(&a, &b);
    let (agree, differ) = check_panels(
        &picture("03", "04", &[]),
        &a,
        &b,
        ["A: lesson03_snell", "B: lesson04_tir", &heat],
    );
    assert!(
        agree > 2000 && differ > 2000,
        "{agree} agree, {differ} differ"
    );
    // In the other order the later lesson is A, and its scene is still the one.
    check_panels(
        &picture("04", "lesson03", &[]),
        &b,
        &a,
        ["A: lesson04_tir", "B: lesson03_snell", &heat],
    );
}

/// `--scene` puts both on another scene: lesson 03's own.
#[test]
fn the_scene_flag_puts_both_on_the_scene_it_names() {
    let path = common::lesson::default_scene::<Snell>();
    let scene = testkit::load(&path);
    let (a, b) = (
        headless(&Snell::default(), &scene),
        headless(&Tir::default(), &scene),
    );
    let own = testkit::lesson_scene::<Tir>();
    assert!(
        b != headless(&Tir::default(), &own),
        "the two scenes look different"
    );
    check_panels(
        &picture("lesson03_snell", "4", &["--scene", path.to_str().unwrap()]),
        &a,
        &b,
        ["A: lesson03_snell", "B: lesson04_tir", &heat_label(&a, &b)],
    );
}

/// Lesson 06's defaults are lesson 05's, so the two agree everywhere; with `--switches` the
/// later lesson changes, whichever side it is on, and its label says how.
#[test]
fn the_later_lesson_takes_the_switches() {
    let scene = testkit::lesson_scene::<Depth>();
    let fresnel = headless(&Fresnel::default(), &scene);
    let (_, differ) = check_panels(
        &picture("05", "06", &[]),
        &fresnel,
        &headless(&Depth::default(), &scene),
        [
            "A: lesson05_fresnel",
            "B: lesson06_ray_depth",
            "|A - B|: 0.00 % of pixels differ",
        ],
    );
    assert_eq!(differ, 0, "lesson 06 with its defaults is lesson 05");

    let shallow = headless(
        &Depth {
            max_depth: 2,
            ..Depth::default()
        },
        &scene,
    );
    let heat = heat_label(&fresnel, &shallow);
    let (_, differ) = check_panels(
        &picture("05", "06", &["--switches", "--max-depth 2"]),
        &fresnel,
        &shallow,
        [
            "A: lesson05_fresnel",
            "B: lesson06_ray_depth --max-depth 2",
            &heat,
        ],
    );
    assert!(differ > 100, "a depth of 2 changes {differ} pixels");
    check_panels(
        &picture("06", "05", &["--switches", " --max-depth  2 "]),
        &shallow,
        &fresnel,
        [
            "A: lesson06_ray_depth --max-depth 2",
            "B: lesson05_fresnel",
            &heat,
        ],
    );
}

/// A lesson against itself: the heat-map is black all over but for its label.
#[test]
fn a_lesson_against_itself_has_a_black_heat_map() {
    let picture = picture("05", "05", &[]);
    let heat = panel(&picture, 2);
    let mask = heat_mask("|A - B|: 0.00 % of pixels differ");
    for (i, pixel) in heat.pixels().enumerate() {
        assert!(mask[i] || pixel.0 == [0, 0, 0], "pixel {i}: {pixel:?}");
    }
    // Outside both labels, A and B are one picture.
    let (a_mask, b_mask) = (
        label_mask("A: lesson05_fresnel"),
        label_mask("B: lesson05_fresnel"),
    );
    let (a, b) = (panel(&picture, 0), panel(&picture, 1));
    for (i, (p, q)) in a.pixels().zip(b.pixels()).enumerate() {
        assert!(
            a_mask[i] || b_mask[i] || p == q,
            "pixel {i}: {p:?} and {q:?}"
        );
    }
}
