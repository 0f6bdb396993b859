//! `--sweep`: how each way of offsetting fares as the whole scene is scaled, and as one small
//! object moves far away in radii (the telephoto case).
//!
//! Axis 1, scene scale: for every scale and offset method it measures the fraction of pixels
//! with acne, the fraction that look different from the reference (the scaled offset at scale
//! 1: acne, but also shadows that detach when epsilon is too large for the scene), and how far
//! the origin moved relative to the scene's size. Scaling the whole scene keeps every ratio of
//! lengths, so it cannot see the second failure:
//!
//! Axis 2, distance/radius: `scenes/lesson02_telephoto.toml` rendered with its sphere's
//! distance from the camera from 10 to 10⁵ radii, at a fixed scene scale (everything but the
//! camera shrinks about the point looked at, and the field of view narrows to match, so the
//! picture stays the same), for every offset method and both sphere intersections.
//!
//! It prints both tables and draws the charts, on axes where zero and 10⁻⁵ both show.

use std::path::Path;

use anyhow::Result;
use common::Vec3;
use common::chart::{Axis, Chart, Series, save_chart_rows};
use common::cli::BadInput;
use common::geometry::SphereIntersection;
use common::image_io::{OutputFormat, to_rgb8};
use common::lesson::{Lesson, RunContext, display_path, render_lesson, scenes_dir};
use common::material::Material;
use common::ray::{offset_fixed, offset_scaled, offset_ulps};
use common::render::{RenderSettings, Renderer};
use common::scene::Scene;
use common::snapshot::compare;

use crate::{Offset, Switches};

/// The scene scales swept, a decade apart.
pub const SCALES: [f32; 10] = [
    1.0e-4, 1.0e-3, 1.0e-2, 1.0e-1, 1.0, 1.0e1, 1.0e2, 1.0e3, 1.0e4, 1.0e5,
];

/// The fixed epsilons swept, besides the scaled offset.
pub const EPSILONS: [f32; 5] = [0.0, 1.0e-5, 1.0e-4, 1.0e-3, 1.0e-2];

/// The distances swept on the telephoto axis, in radii of the sphere, half a decade apart.
pub const RATIOS: [f32; 9] = [
    10.0, 31.6, 100.0, 316.0, 1.0e3, 3.16e3, 1.0e4, 3.16e4, 1.0e5,
];

/// The telephoto axis's reference distance: where both intersections agree and the
/// perspective already looks the same as at 10⁵.
pub const REFERENCE_RATIO: f32 = 100.0;

/// The scene file of the telephoto axis, in `scenes/`.
pub const TELEPHOTO_SCENE: &str = "lesson02_telephoto.toml";

/// A pixel "looks different" when a channel differs by more than this many 8-bit levels.
pub const VISIBLE_DIFFERENCE: u8 = 8;

/// One measurement of the sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepRow {
    /// "fixed 1e-3", "scaled".
    pub method: String,
    pub offset: Offset,
    pub epsilon: f32,
    pub scale: f32,
    /// Fraction of pixels in which some ray hit its own surface.
    pub acne: f64,
    /// Fraction of pixels that differ visibly from the reference render.
    pub changed: f64,
    /// How far the origin moves at the top of the first sphere, divided by the scale.
    pub displacement: f64,
}

/// One measurement of the telephoto axis.
#[derive(Clone, Debug, PartialEq)]
pub struct TelephotoRow {
    /// "scaled, textbook".
    pub method: String,
    pub offset: Offset,
    pub epsilon: f32,
    pub intersection: SphereIntersection,
    /// Distance from the camera to the sphere's centre, in radii.
    pub ratio: f32,
    /// Fraction of pixels in which some ray hit its own surface.
    pub acne: f64,
    /// Fraction of pixels that differ visibly from the reference (stable and scaled, at
    /// [`REFERENCE_RATIO`]).
    pub changed: f64,
}

/// The methods swept, as lesson-02 switches.
pub fn methods() -> Vec<Switches> {
    let fixed = EPSILONS.iter().map(|&epsilon| Switches {
        epsilon,
        offset: Offset::Fixed,
        ..Switches::default()
    });
    let others = [Offset::Ulps, Offset::Scaled].map(|offset| Switches {
        offset,
        ..Switches::default()
    });
    fixed.chain(others).collect()
}

fn method_name(lesson: &Switches) -> String {
    match lesson.offset {
        Offset::Fixed if lesson.epsilon == 0.0 => "fixed 0".to_string(),
        Offset::Fixed => format!("fixed {:e}", lesson.epsilon),
        other => other.to_string(),
    }
}

/// Renders `scene` for every method at every scale in `scales` and measures each.
pub fn sweep(
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    scales: &[f32],
) -> Vec<SweepRow> {
    let reference_switches = Switches {
        offset: Offset::Scaled,
        ..Switches::default()
    };
    let reference = to_rgb8(
        &render_lesson(&reference_switches, scene, settings, renderer),
        false,
    );
    let pixels = (settings.width * settings.height) as f64;
    let mut rows = Vec::new();
    for method in methods() {
        for &scale in scales {
            let lesson = Switches {
                scale,
                ..method.clone()
            };
            let frame = render_lesson(&lesson, scene, settings, renderer);
            let changed = compare(&to_rgb8(&frame, false), &reference, VISIBLE_DIFFERENCE)
                .map(|c| c.differing_pixels as f64 / pixels)
                .unwrap_or(1.0);
            rows.push(SweepRow {
                method: method_name(&lesson),
                offset: lesson.offset,
                epsilon: lesson.epsilon,
                scale,
                acne: frame.acne_pixels() as f64 / pixels,
                changed,
                displacement: displacement(scene, &lesson),
            });
        }
    }
    rows
}

/// `scene` (camera, lights, objects, checker squares) with everything but the camera's
/// position shrunk about the point the camera looks at, so that the first sphere lies `ratio`
/// radii from the camera, and the field of view narrowed by the same factor (on its tangent):
/// the same picture, up to perspective, with only |oc|/r changed. Coordinates keep their size,
/// so scale-relative offsets do not change either.
pub fn telephoto(scene: &Scene, ratio: f32) -> Scene {
    let mut scene = scene.clone();
    let Some(sphere) = scene.spheres.first() else {
        return scene;
    };
    let pivot = scene.camera.look_at;
    let factor = (scene.camera.position - sphere.center).length() / (ratio * sphere.radius);
    let shrink = |p: Vec3| pivot + (p - pivot) * factor;
    let half_fov = (0.5 * scene.camera.vfov).to_radians();
    scene.camera.vfov = 2.0 * (factor * half_fov.tan()).atan().to_degrees();
    for light in &mut scene.lights {
        light.position = shrink(light.position);
    }
    for sphere in &mut scene.spheres {
        sphere.center = shrink(sphere.center);
        sphere.radius *= factor;
    }
    for plane in &mut scene.planes {
        plane.point = shrink(plane.point);
    }
    for material in &mut scene.materials {
        if let Material::Diffuse(diffuse) = material
            && let Some(checker) = &mut diffuse.checker
        {
            checker.size *= factor;
        }
    }
    scene
}

fn telephoto_name(lesson: &Switches) -> String {
    format!("{}, {}", method_name(lesson), lesson.intersection)
}

/// Renders `scene` made [`telephoto`] at every ratio in `ratios`, for every method and both
/// sphere intersections, and measures each.
pub fn telephoto_sweep(
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    ratios: &[f32],
) -> Vec<TelephotoRow> {
    let reference_switches = Switches {
        offset: Offset::Scaled,
        ..Switches::default()
    };
    let reference = to_rgb8(
        &render_lesson(
            &reference_switches,
            &telephoto(scene, REFERENCE_RATIO),
            settings,
            renderer,
        ),
        false,
    );
    let pixels = (settings.width * settings.height) as f64;
    let mut rows = Vec::new();
    for intersection in [SphereIntersection::Textbook, SphereIntersection::Stable] {
        for method in methods() {
            let lesson = Switches {
                intersection,
                ..method
            };
            for &ratio in ratios {
                let frame = render_lesson(&lesson, &telephoto(scene, ratio), settings, renderer);
                let changed = compare(&to_rgb8(&frame, false), &reference, VISIBLE_DIFFERENCE)
                    .map(|c| c.differing_pixels as f64 / pixels)
                    .unwrap_or(1.0);
                rows.push(TelephotoRow {
                    method: telephoto_name(&lesson),
                    offset: lesson.offset,
                    epsilon: lesson.epsilon,
                    intersection,
                    ratio,
                    acne: frame.acne_pixels() as f64 / pixels,
                    changed,
                });
            }
        }
    }
    rows
}

/// How far `lesson` moves a new ray's origin at the top of the scene's first sphere (or at
/// the camera's target, with no sphere), for a ray from the camera, relative to the scene
/// scale.
fn displacement(scene: &Scene, lesson: &Switches) -> f64 {
    let point = match scene.spheres.first() {
        Some(sphere) => sphere.center + sphere.radius * Vec3::Y,
        None => scene.camera.look_at,
    } * lesson.scale;
    let camera = scene.camera.position * lesson.scale;
    let moved = match lesson.offset {
        Offset::Fixed => offset_fixed(point, Vec3::Y, Vec3::Y, lesson.epsilon),
        Offset::Scaled => offset_scaled(point, Vec3::Y, Vec3::Y, camera),
        Offset::Ulps => offset_ulps(point, Vec3::Y, Vec3::Y),
    };
    ((moved - point).length() / lesson.scale) as f64
}

/// `--sweep`: runs the sweep on the lesson's scene, prints the table and writes the chart to
/// `--out` (a `.png`) or `out/lesson02_epsilon_sweep.png`.
pub fn run_sweep(context: &RunContext<'_>) -> Result<()> {
    let chart_path = match &context.common.out {
        Some(path) if OutputFormat::from_path(path)? == OutputFormat::Png => path.clone(),
        Some(path) => {
            return Err(BadInput(format!(
                "--out: the sweep draws a chart, so {} must end in .png",
                path.display()
            ))
            .into());
        }
        None => Path::new("out").join(format!("{}_sweep.png", Switches::NAME)),
    };
    if context.common.stats {
        return Err(BadInput(
            "--stats does not go with --sweep, which prints its own table".to_string(),
        )
        .into());
    }
    let telephoto_scene = common::cli::load_scene(&scenes_dir().join(TELEPHOTO_SCENE))?;
    let rows = sweep(context.scene, context.settings, context.renderer, &SCALES);
    println!(
        "{:<12} {:>8} {:>10} {:>10} {:>14}",
        "offset", "scale", "acne %", "changed %", "moved/scale"
    );
    for row in &rows {
        println!(
            "{:<12} {:>8.0e} {:>10.3} {:>10.3} {:>14.2e}",
            row.method,
            row.scale,
            100.0 * row.acne,
            100.0 * row.changed,
            row.displacement
        );
    }
    let telephoto_rows = telephoto_sweep(
        &telephoto_scene,
        context.settings,
        context.renderer,
        &RATIOS,
    );
    println!();
    println!(
        "{:<22} {:>10} {:>10} {:>10}",
        "offset, intersection", "dist/r", "acne %", "changed %"
    );
    for row in &telephoto_rows {
        println!(
            "{:<22} {:>10.0} {:>10.3} {:>10.3}",
            row.method,
            row.ratio,
            100.0 * row.acne,
            100.0 * row.changed,
        );
    }
    let zero_at = smallest_fraction(context.settings);
    save_chart_rows(
        &[
            charts(&rows, zero_at),
            telephoto_charts(&telephoto_rows, zero_at),
        ],
        &chart_path,
    )?;
    eprintln!("{}: wrote {}", Switches::NAME, display_path(&chart_path));
    Ok(())
}

/// Where a fraction-of-pixels axis puts zero: the decade below one pixel of the image, so
/// every non-zero fraction (one pixel or more) is drawn at its true height.
fn smallest_fraction(settings: RenderSettings) -> i32 {
    let pixels = (settings.width as f64 * settings.height as f64).max(1.0);
    (1.0 / pixels).log10().floor() as i32 - 1
}

/// Three panels, each against scene scale: acne, visible change, relative displacement.
fn charts(rows: &[SweepRow], zero_at: i32) -> Vec<Chart> {
    let mut names: Vec<String> = Vec::new();
    for row in rows {
        if !names.contains(&row.method) {
            names.push(row.method.clone());
        }
    }
    let series = |value: fn(&SweepRow) -> f64| -> Vec<Series> {
        names
            .iter()
            .map(|name| Series {
                name: name.clone(),
                points: rows
                    .iter()
                    .filter(|r| &r.method == name)
                    .map(|r| (r.scale as f64, value(r)))
                    .collect(),
            })
            .collect()
    };
    let chart = |title: &str, y_label: &str, y_axis: Axis, series: Vec<Series>| Chart {
        title: title.to_string(),
        x_label: "scene scale".to_string(),
        y_label: y_label.to_string(),
        x_axis: Axis::Log,
        y_axis,
        series,
    };
    vec![
        chart(
            "Acne: pixels with self-intersection",
            "fraction of pixels",
            Axis::LogOrZero { zero_at },
            series(|r| r.acne),
        ),
        chart(
            "Pixels that differ from the reference",
            "fraction of pixels",
            Axis::LogOrZero { zero_at },
            series(|r| r.changed),
        ),
        chart(
            "Origin moved, relative to scene scale",
            "distance / scale",
            Axis::Log,
            series(|r| r.displacement),
        ),
    ]
}

/// Four panels against distance/radius: acne and visible change, for each intersection. The
/// textbook panels show the failure; the stable ones, on the same axes, that it is gone.
fn telephoto_charts(rows: &[TelephotoRow], zero_at: i32) -> Vec<Chart> {
    let panel =
        |intersection: SphereIntersection, title: &str, value: fn(&TelephotoRow) -> f64| -> Chart {
            let mut series: Vec<Series> = Vec::new();
            for row in rows.iter().filter(|r| r.intersection == intersection) {
                let name = method_name(&Switches {
                    offset: row.offset,
                    epsilon: row.epsilon,
                    ..Switches::default()
                });
                match series.iter_mut().find(|s| s.name == name) {
                    Some(s) => s.points.push((row.ratio as f64, value(row))),
                    None => series.push(Series {
                        name,
                        points: vec![(row.ratio as f64, value(row))],
                    }),
                }
            }
            Chart {
                title: format!("{title}, {intersection} intersection"),
                x_label: "distance / radius (telephoto)".to_string(),
                y_label: "fraction of pixels".to_string(),
                x_axis: Axis::Log,
                y_axis: Axis::LogOrZero { zero_at },
                series,
            }
        };
    vec![
        panel(SphereIntersection::Textbook, "Acne", |r| r.acne),
        panel(SphereIntersection::Stable, "Acne", |r| r.acne),
        panel(SphereIntersection::Textbook, "Differ", |r| r.changed),
        panel(SphereIntersection::Stable, "Differ", |r| r.changed),
    ]
}
