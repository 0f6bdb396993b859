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

use std::borrow::Cow;
use std::path::Path;

use anyhow::Result;
use common::Vec3;
use common::camera::Camera;
use common::chart::{Axis, Chart, Series, save_chart_rows};
use common::cli::BadInput;
use common::console::print_lines;
use common::geometry::SphereIntersection;
use common::image_io::{OutputFormat, check_output_path, to_rgb8};
use common::lesson::{
    Lesson, Planned, RunContext, display_path, estimate_plan, render_lesson, scenes_dir,
};
use common::material::Material;
use common::object::ObjectId;
use common::ray::{offset_fixed, offset_scaled, offset_ulps};
use common::render::{RenderSettings, Renderer};
use common::scene::Scene;
use common::snapshot::compare;
use common::stats::RayStats;
use common::switch::value_name;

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
        // The lesson's default offset is already `Fixed` (so deleting this line changes
        // nothing); named so that the sweep does not depend on which default the lesson picks.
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
        other => value_name(&other),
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
    format!(
        "{}, {}",
        method_name(lesson),
        value_name(&lesson.intersection)
    )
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

/// How far off the surface they hit the hit points of `scene`'s camera rays lie (through the
/// pixel centres of a `settings` image), at `scale`, with `intersection`: the largest distance,
/// in `f64` from the `f32` objects, divided by the scale. This is what an offset has to clear:
/// a new ray's origin moved by less can still lie on the wrong side.
pub fn hit_error(
    scene: &Scene,
    settings: RenderSettings,
    scale: f32,
    intersection: SphereIntersection,
) -> f64 {
    let mut scene = common::lab::scaled(scene, scale);
    scene.sphere_intersection = intersection;
    let camera = Camera::new(&scene.camera, settings.width, settings.height);
    let media = scene.media_at(scene.camera.position);
    let (width, height) = (settings.width as f32, settings.height as f32);
    let (mut worst, mut stats) = (0.0f64, RayStats::default());
    for y in 0..settings.height {
        for x in 0..settings.width {
            // (Which points of the picture are sampled does not matter to the largest error,
            // so long as many fall on every object: a grid shifted or squeezed by a slip in
            // this line measures the same, and no test tells it apart.)
            let (u, v) = ((x as f32 + 0.5) / width, (y as f32 + 0.5) / height);
            let ray = camera.ray(u, v).into_media(media);
            let Some(hit) = scene.cast(&ray, f32::INFINITY, &mut stats) else {
                continue;
            };
            let off = off_surface(&scene, &hit);
            worst = worst.max(off);
        }
    }
    worst / scale as f64
}

/// How far `hit.point` lies from the surface of the object it hit, in `f64` from the `f32`
/// object.
fn off_surface(scene: &Scene, hit: &common::geometry::Hit) -> f64 {
    let point = hit.point.as_dvec3();
    match hit.object {
        ObjectId::Sphere(i) => {
            let sphere = &scene.spheres[i as usize];
            ((point - sphere.center.as_dvec3()).length() - sphere.radius as f64).abs()
        }
        ObjectId::Plane(i) => {
            let plane = &scene.planes[i as usize];
            (point - plane.point.as_dvec3())
                .dot(plane.normal.as_dvec3())
                .abs()
        }
    }
}

/// How many renders [`sweep`] at `scales` makes: a reference, then one per method and scale.
pub fn sweep_renders(scales: &[f32]) -> u64 {
    (1 + methods().len() * scales.len()) as u64
}

/// How many renders [`telephoto_sweep`] at `ratios` makes: a reference, then one per method,
/// sphere intersection and ratio.
pub fn telephoto_renders(ratios: &[f32]) -> u64 {
    (1 + methods().len() * 2 * ratios.len()) as u64
}

/// How many renders `--sweep` makes: the sweep over [`SCALES`], then the telephoto sweep over
/// [`RATIOS`]. The progress bar's length.
pub fn run_sweep_renders() -> u64 {
    sweep_renders(&SCALES) + telephoto_renders(&RATIOS)
}

/// Every render `--sweep` makes, in order: [`sweep`] of `scene` at `scales`, then
/// [`telephoto_sweep`] of `telephoto_scene` at `ratios` (as [`sweep_renders`] and
/// [`telephoto_renders`] count them), to be estimated before any starts.
pub fn planned_renders<'a>(
    scene: &'a Scene,
    telephoto_scene: &Scene,
    settings: RenderSettings,
    (scales, ratios): (&[f32], &[f32]),
) -> Vec<Planned<'a, Switches>> {
    let once = |lesson: Switches, scene: Cow<'a, Scene>| Planned {
        lesson,
        scene,
        settings,
        times: 1,
    };
    let reference = Switches {
        offset: Offset::Scaled,
        ..Switches::default()
    };
    let mut plan = vec![once(reference.clone(), Cow::Borrowed(scene))];
    for method in methods() {
        for &scale in scales {
            let lesson = Switches {
                scale,
                ..method.clone()
            };
            plan.push(once(lesson, Cow::Borrowed(scene)));
        }
    }
    let reference_scene = telephoto(telephoto_scene, REFERENCE_RATIO);
    plan.push(once(reference, Cow::Owned(reference_scene)));
    for intersection in [SphereIntersection::Textbook, SphereIntersection::Stable] {
        for method in methods() {
            for &ratio in ratios {
                let lesson = Switches {
                    intersection,
                    ..method.clone()
                };
                plan.push(once(lesson, Cow::Owned(telephoto(telephoto_scene, ratio))));
            }
        }
    }
    plan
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
    check_output_path(&chart_path).map_err(|err| BadInput(format!("--out: {err:#}")))?;
    if context.common.stats {
        return Err(BadInput(
            "--stats does not go with --sweep, which prints its own table".to_string(),
        )
        .into());
    }
    let telephoto_scene = common::cli::load_scene(&scenes_dir().join(TELEPHOTO_SCENE))?;
    let task = format!("{}: --sweep", Switches::NAME);
    let plan = planned_renders(
        context.scene()?,
        &telephoto_scene,
        context.settings,
        (&SCALES, &RATIOS),
    );
    let estimate = estimate_plan(&task, &plan, context.renderer, context.common.max_rays)?;
    let _progress = context
        .renderer
        .task_estimated(task, run_sweep_renders(), estimate);
    let rows = sweep(
        context.scene()?,
        context.settings,
        context.renderer,
        &SCALES,
    );
    let telephoto_rows = telephoto_sweep(
        &telephoto_scene,
        context.settings,
        context.renderer,
        &RATIOS,
    );
    let hit_errors: Vec<(SphereIntersection, Vec<(f32, f64)>)> =
        [SphereIntersection::Textbook, SphereIntersection::Stable]
            .into_iter()
            .map(|intersection| {
                let by_scale = SCALES
                    .iter()
                    .map(|&scale| {
                        let error =
                            hit_error(context.scene()?, context.settings, scale, intersection);
                        Ok((scale, error))
                    })
                    .collect::<Result<Vec<_>>>()?;
                Ok((intersection, by_scale))
            })
            .collect::<Result<Vec<_>>>()?;
    let zero_at = smallest_fraction(context.settings);
    let mut scale_charts = charts(&rows, zero_at);
    scale_charts.push(hit_error_chart(&hit_errors));
    save_chart_rows(
        &[scale_charts, telephoto_charts(&telephoto_rows, zero_at)],
        &chart_path,
    )?;
    common::note!("{}: wrote {}", Switches::NAME, display_path(&chart_path));
    // Printed once the chart is written: a stdout that cannot take the table loses no chart.
    let mut lines = vec![format!(
        "{:<12} {:>8} {:>10} {:>10} {:>14}",
        "offset", "scale", "acne %", "changed %", "moved/scale"
    )];
    lines.extend(rows.iter().map(|row| {
        format!(
            "{:<12} {:>8.0e} {:>10.3} {:>10.3} {:>14.2e}",
            row.method,
            row.scale,
            100.0 * row.acne,
            100.0 * row.changed,
            row.displacement
        )
    }));
    lines.push(String::new());
    lines.push(format!(
        "{:<22} {:>10} {:>10} {:>10}",
        "offset, intersection", "dist/r", "acne %", "changed %"
    ));
    lines.extend(telephoto_rows.iter().map(|row| {
        format!(
            "{:<22} {:>10.0} {:>10.3} {:>10.3}",
            row.method,
            row.ratio,
            100.0 * row.acne,
            100.0 * row.changed,
        )
    }));
    print_lines(lines)
}

/// Where a fraction-of-pixels axis puts zero: the decade below one pixel of the image, so
/// every non-zero fraction (one pixel or more) is drawn at its true height.
fn smallest_fraction(settings: RenderSettings) -> i32 {
    let pixels = (settings.width as f64 * settings.height as f64).max(1.0);
    (1.0 / pixels).log10().floor() as i32 - 1
}

/// Three panels, each against scene scale: acne, visible change, relative displacement (the
/// fourth, [`hit_error_chart`], is measured apart).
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

/// The fourth panel against scene scale: how far the hit points lie off their surfaces, in
/// the units of the panel before it, so that an offset can be read against what it must clear.
fn hit_error_chart(errors: &[(SphereIntersection, Vec<(f32, f64)>)]) -> Chart {
    Chart {
        title: "Hit point off the surface, relative to scale".to_string(),
        x_label: "scene scale".to_string(),
        y_label: "distance / scale (0 at the floor)".to_string(),
        x_axis: Axis::Log,
        y_axis: Axis::LogOrZero { zero_at: -9 },
        series: errors
            .iter()
            .map(|(intersection, by_scale)| Series {
                name: value_name(intersection),
                points: by_scale.iter().map(|&(s, e)| (s as f64, e)).collect(),
            })
            .collect(),
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use common::lab::scaled;
    use common::lesson::default_scene;

    /// 48 × 27 = 1296 pixels, one sample: enough for every method's acne to show.
    const TINY: RenderSettings = RenderSettings {
        width: 48,
        height: 27,
        spp: 1,
    };
    const TINY_PIXELS: f64 = 1296.0;

    /// A fraction of `TINY`'s pixels: between 0 and 1, and a whole number of pixels.
    fn assert_pixel_fraction(fraction: f64, what: &str) {
        assert!((0.0..=1.0).contains(&fraction), "{what}: {fraction}");
        let pixels = fraction * TINY_PIXELS;
        assert!(
            (pixels - pixels.round()).abs() < 1e-6,
            "{what}: {pixels} pixels"
        );
    }

    #[test]
    fn the_methods_are_five_fixed_epsilons_then_ulps_then_scaled() {
        let methods = methods();
        let names: Vec<String> = methods.iter().map(method_name).collect();
        assert_eq!(
            names,
            [
                "fixed 0",
                "fixed 1e-5",
                "fixed 1e-4",
                "fixed 1e-3",
                "fixed 1e-2",
                "ulps",
                "scaled"
            ]
        );
        let epsilons: Vec<f32> = methods.iter().map(|m| m.epsilon).collect();
        assert_eq!(
            epsilons,
            [0.0, 1.0e-5, 1.0e-4, 1.0e-3, 1.0e-2, 1.0e-3, 1.0e-3]
        );
        let offsets: Vec<Offset> = methods.iter().map(|m| m.offset).collect();
        assert_eq!(offsets[..5], [Offset::Fixed; 5]);
        assert_eq!(offsets[5..], [Offset::Ulps, Offset::Scaled]);
        let lesson = Switches {
            intersection: SphereIntersection::Textbook,
            ..methods[6].clone()
        };
        assert_eq!(telephoto_name(&lesson), "scaled, textbook");
    }

    /// Camera 2 in front of the origin, a sphere of radius 1.5 whose top is at (0, 2.5, −1.5).
    fn displacement_scene() -> Scene {
        let source = r#"
            [camera]
            position = [0.0, 0.0, 2.0]
            look_at  = [0.0, 1.0, -1.5]
            vfov     = 40.0
            [[sphere]]
            center   = [0.0, 1.0, -1.5]
            radius   = 1.5
            material = "m"
            [materials.m]
            kind  = "diffuse"
            color = [0.5, 0.5, 0.5]
        "#;
        Scene::from_toml(source, "displacement.toml").unwrap()
    }

    fn moved(offset: Offset, epsilon: f32, scale: f32) -> f64 {
        let lesson = Switches {
            offset,
            epsilon,
            scale,
            ..Switches::default()
        };
        displacement(&displacement_scene(), &lesson)
    }

    fn assert_close(value: f64, expected: f64) {
        assert!(
            (value - expected).abs() <= 1e-3 * expected,
            "{value:e}, expected {expected:e}"
        );
    }

    /// Measured at the sphere's top, relative to the scale: a fixed epsilon is epsilon / scale;
    /// the scaled offset 2⁻¹⁵ × the largest coordinate of the top or of the camera, so the
    /// same at every scale (2.5 at scale 1; at 1/4, 0.625 against the camera's 0.5); the
    /// ulps offset 256 ulps of y = 2.5, 2⁻¹⁴.
    #[test]
    fn displacement_is_measured_at_the_top_of_the_first_sphere() {
        assert_close(moved(Offset::Fixed, 1.0e-3, 1.0), 1.0e-3);
        assert_close(moved(Offset::Fixed, 1.0e-3, 1.0e-2), 0.1);
        let scaled = 2.5 / 32768.0;
        assert_close(moved(Offset::Scaled, 0.0, 1.0), scaled);
        assert_close(moved(Offset::Scaled, 0.0, 0.25), scaled);
        assert_close(moved(Offset::Scaled, 0.0, 4.0), scaled);
        assert_close(moved(Offset::Ulps, 0.0, 1.0), 1.0 / 16384.0);
    }

    #[test]
    fn zero_sits_a_decade_below_one_pixel() {
        // 1 / 1296 = 7.7e-4: one pixel is above 10⁻⁴, zero goes at 10⁻⁵.
        assert_eq!(smallest_fraction(TINY), -5);
        // 1 / 14400 = 6.9e-5.
        let small = RenderSettings {
            width: 160,
            height: 90,
            spp: 1,
        };
        assert_eq!(smallest_fraction(small), -6);
    }

    /// A scene of two spheres, a light, a checkered floor: what telephoto does to each.
    fn telephoto_source() -> Scene {
        let source = r#"
            [camera]
            position = [1.0, 2.0, 10.0]
            look_at  = [1.0, 2.0, 0.0]
            vfov     = 90.0
            [[light]]
            position  = [3.0, 4.0, 0.0]
            intensity = [1.0, 1.0, 1.0]
            [[sphere]]
            center   = [1.0, 2.0, -10.0]
            radius   = 2.0
            material = "m"
            [[sphere]]
            center   = [11.0, 2.0, 0.0]
            radius   = 1.0
            material = "m"
            [[plane]]
            point    = [0.0, -1.0, 0.0]
            normal   = [0.0, 1.0, 0.0]
            material = "m"
            [materials.m]
            kind    = "diffuse"
            color   = [1.0, 1.0, 1.0]
            checker = { color = [0.0, 0.0, 0.0], size = 0.5 }
        "#;
        Scene::from_toml(source, "telephoto.toml").unwrap()
    }

    /// The first sphere is 20 = 10 radii from the camera; at 100 radii everything but the
    /// camera shrinks by 20 / (100 × 2) = 0.1 about the point looked at, (1, 2, 0), and the
    /// half field of view of 45° (tangent 1) becomes atan 0.1.
    #[test]
    fn telephoto_shrinks_all_but_the_camera_about_the_point_looked_at() {
        let scene = telephoto_source();
        let far = telephoto(&scene, 100.0);
        let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-5;
        assert_eq!(far.camera.position, scene.camera.position);
        assert_eq!(far.camera.look_at, scene.camera.look_at);
        let vfov = 2.0 * 0.1_f32.atan().to_degrees();
        assert!((far.camera.vfov - vfov).abs() < 1e-4, "{}", far.camera.vfov);
        assert!(close(far.spheres[0].center, Vec3::new(1.0, 2.0, -1.0)));
        assert!((far.spheres[0].radius - 0.2).abs() < 1e-6);
        assert!(close(far.spheres[1].center, Vec3::new(2.0, 2.0, 0.0)));
        assert!((far.spheres[1].radius - 0.1).abs() < 1e-6);
        assert!(close(far.lights[0].position, Vec3::new(1.2, 2.2, 0.0)));
        assert!(close(far.planes[0].point, Vec3::new(0.9, 1.7, 0.0)));
        assert_eq!(far.planes[0].normal, Vec3::Y);
        let Material::Diffuse(floor) = &far.materials[0] else {
            panic!("{:?}", far.materials[0]);
        };
        let size = floor.checker.map(|c| c.size).unwrap();
        assert!((size - 0.05).abs() < 1e-7, "{size}");
    }

    fn scene_of_lesson() -> Scene {
        common::cli::load_scene(&default_scene::<Switches>()).unwrap()
    }

    /// On the lesson's scene shrunk to 1/100 (where a fixed 10⁻³ moves shadows): the reference
    /// is the scaled offset at scale 1, so that row differs nowhere; fixed 10⁻³ differs, fixed 0
    /// has acne; every fraction counts whole pixels out of 1296; scale reaches each render.
    #[test]
    fn sweep_measures_each_method_at_each_scale_against_the_scaled_offset() {
        let scene = scaled(&scene_of_lesson(), 1.0e-2);
        let renderer = Renderer::new(Some(1)).unwrap();
        let _task = renderer.task("sweep", 0);
        let rows = sweep(&scene, TINY, &renderer, &[1.0, 1.0e2]);
        assert_eq!(rows.len(), 14);
        assert_eq!(renderer.task_renders(), Some(sweep_renders(&[1.0, 1.0e2])));
        let row = |method: &str, scale: f32| {
            rows.iter()
                .find(|r| r.method == method && r.scale == scale)
                .unwrap_or_else(|| panic!("no row for {method} at {scale}"))
        };
        for r in &rows {
            assert_pixel_fraction(r.acne, &r.method);
            assert_pixel_fraction(r.changed, &r.method);
        }
        let reference = row("scaled", 1.0);
        assert_eq!((reference.acne, reference.changed), (0.0, 0.0));
        assert!(row("fixed 1e-3", 1.0).changed > 0.0, "{:?}", rows);
        assert!(row("fixed 0", 1.0).acne > 0.02, "{:?}", row("fixed 0", 1.0));
        // At scale 100 the shrunk scene is back to its size: fixed 10⁻³ is right again.
        let restored = row("fixed 1e-3", 1.0e2);
        assert_eq!(restored.acne, 0.0);
        assert!(
            restored.changed < row("fixed 1e-3", 1.0).changed,
            "{restored:?}"
        );
        assert_close(restored.displacement, 1.0e-5);
        assert_eq!(row("fixed 1e-3", 1.0).offset, Offset::Fixed);
        assert_eq!(row("fixed 1e-3", 1.0).epsilon, 1.0e-3);
    }

    /// `--sweep`'s bar is as long as the two sweeps it runs, at the scales and ratios it
    /// runs them at, are many renders, and its plan is those renders: at 16×9 every pixel is
    /// in the estimate's sample, so the plan's estimate is exactly the rays the sweep casts.
    #[test]
    fn the_sweeps_plan_and_bar_count_every_render_the_sweep_makes() {
        let tiny = RenderSettings {
            width: 16,
            height: 9,
            ..TINY
        };
        let telephoto =
            common::cli::load_scene(&common::lesson::scenes_dir().join(TELEPHOTO_SCENE)).unwrap();
        let renderer = Renderer::new(Some(1)).unwrap();
        let scene = scene_of_lesson();
        let plan = planned_renders(&scene, &telephoto, tiny, (&SCALES, &RATIOS));
        assert_eq!(plan.len() as u64, run_sweep_renders());
        let estimate = estimate_plan("--sweep", &plan, &renderer, f64::INFINITY).unwrap();
        assert!(!estimate.at_least);
        let _task = renderer.task_estimated("--sweep", run_sweep_renders(), estimate);
        sweep(&scene, tiny, &renderer, &SCALES);
        telephoto_sweep(&telephoto, tiny, &renderer, &RATIOS);
        assert_eq!(renderer.task_renders(), Some(run_sweep_renders()));
        assert_eq!(renderer.task_rays(), Some(estimate.rays as u64));
        // Past --max-rays for the whole, the sweep is refused, naming its renders.
        let refused = estimate_plan("--sweep", &plan, &renderer, estimate.rays - 1.0);
        let why = refused.unwrap_err().to_string();
        let renders = run_sweep_renders();
        assert!(
            why.starts_with(&format!("--sweep ({renders} renders) would cast about")),
            "{why}"
        );
    }

    /// On the telephoto scene at 100 radii (the reference) and at its own 3000: the scaled
    /// offset has acne with the textbook intersection and none with the stable one, which
    /// draws the reference's picture; the reference row differs nowhere.
    #[test]
    fn telephoto_sweep_measures_both_intersections_against_stable_scaled() {
        let scene =
            common::cli::load_scene(&common::lesson::scenes_dir().join(TELEPHOTO_SCENE)).unwrap();
        let renderer = Renderer::new(Some(1)).unwrap();
        let _task = renderer.task("telephoto", 0);
        let rows = telephoto_sweep(&scene, TINY, &renderer, &[REFERENCE_RATIO, 3000.0]);
        assert_eq!(
            renderer.task_renders(),
            Some(telephoto_renders(&[1.0, 2.0]))
        );
        assert_eq!(rows.len(), 28);
        let row = |intersection: SphereIntersection, method: &str, ratio: f32| {
            rows.iter()
                .find(|r| {
                    r.intersection == intersection
                        && r.method == format!("{method}, {intersection}")
                        && r.ratio == ratio
                })
                .unwrap_or_else(|| panic!("no row for {method}, {intersection} at {ratio}"))
        };
        for r in &rows {
            assert_pixel_fraction(r.acne, &r.method);
            assert_pixel_fraction(r.changed, &r.method);
        }
        let reference = row(SphereIntersection::Stable, "scaled", REFERENCE_RATIO);
        assert_eq!((reference.acne, reference.changed), (0.0, 0.0));
        let textbook = row(SphereIntersection::Textbook, "scaled", 3000.0);
        assert!(textbook.acne > 0.01, "{textbook:?}");
        assert!(textbook.changed > 0.05, "{textbook:?}");
        let stable = row(SphereIntersection::Stable, "scaled", 3000.0);
        assert_eq!(stable.acne, 0.0, "{stable:?}");
        assert!(stable.changed < 0.01, "{stable:?}");
        assert_eq!(stable.offset, Offset::Scaled);
    }

    /// The telephoto axis's reference is the scaled offset (with the stable intersection), not
    /// the lesson's default fixed 10⁻³: on the telephoto scene shrunk to 1/100, where 10⁻³ is
    /// larger than the sphere's radius (2·10⁻⁵ × 30 = 6·10⁻⁴ at 100 radii), fixed 10⁻³ differs
    /// from the reference and the scaled offset does not.
    #[test]
    fn telephoto_sweep_reference_is_the_scaled_offset() {
        let scene =
            common::cli::load_scene(&common::lesson::scenes_dir().join(TELEPHOTO_SCENE)).unwrap();
        let renderer = Renderer::new(Some(1)).unwrap();
        let rows = telephoto_sweep(&scaled(&scene, 1.0e-2), TINY, &renderer, &[REFERENCE_RATIO]);
        let changed = |method: &str| {
            let name = format!("{method}, stable");
            rows.iter().find(|r| r.method == name).unwrap().changed
        };
        assert_eq!(changed("scaled"), 0.0);
        assert!(changed("fixed 1e-3") > 0.0, "{rows:?}");
    }

    /// Runs `--sweep` at 8 × 4 pixels with `out` and `stats`, in a fresh folder; returns the
    /// result and the files it left there.
    fn run_sweep_into(out: &str, stats: bool) -> (Result<()>, Vec<String>) {
        let dir = std::env::temp_dir().join(format!(
            "lesson02-sweep-{}-{out}-{stats}",
            std::process::id()
        ));
        std::fs::create_dir_all(&dir).unwrap();
        let common = common::args::CommonArgs {
            out: Some(dir.join(out)),
            stats,
            ..common::switch::defaults()
        };
        let settings = RenderSettings {
            width: 8,
            height: 4,
            spp: 1,
        };
        let scene = scene_of_lesson();
        let renderer = Renderer::new(Some(1)).unwrap();
        let context = RunContext::with_scene(scene, settings, &renderer, &common);
        let result = run_sweep(&context);
        let mut files: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        files.sort();
        std::fs::remove_dir_all(&dir).unwrap();
        (result, files)
    }

    /// Hit points lie off their surfaces by rounding error that grows with the coordinates: the
    /// same fraction of the scene's size at every scale (within a factor of 10 from 10⁻³ to
    /// 10³), and more with the textbook intersection than with the stable one.
    #[test]
    fn hit_points_lie_off_their_surface_by_a_fraction_of_the_scale() {
        let scene = common::cli::load_scene(&default_scene::<Switches>()).unwrap();
        for intersection in [SphereIntersection::Textbook, SphereIntersection::Stable] {
            let at = |scale: f32| hit_error(&scene, TINY, scale, intersection);
            let errors = [1.0e-3, 1.0, 1.0e3].map(at);
            let (least, most) = (
                errors.iter().copied().fold(f64::INFINITY, f64::min),
                errors.iter().copied().fold(0.0, f64::max),
            );
            assert!(
                least > 0.0 && most < 10.0 * least,
                "{intersection}: {errors:?}"
            );
            assert!(most < 1e-4, "{intersection}: {errors:?}");
        }
        let textbook = hit_error(&scene, TINY, 1.0, SphereIntersection::Textbook);
        let stable = hit_error(&scene, TINY, 1.0, SphereIntersection::Stable);
        assert!(textbook > 5.0 * stable, "{textbook} against {stable}");
        // The chart keeps every one of them at its height, the smallest included.
        let chart = hit_error_chart(&[(SphereIntersection::Stable, vec![(1.0, stable)])]);
        let height = common::chart::axis_position(chart.y_axis, stable);
        assert_eq!(height, Some(stable.log10()), "{stable}");
    }

    /// The distance off the surface, for a sphere and for a plane that passes through no
    /// axis's origin, from points put there by hand.
    #[test]
    fn off_surface_measures_from_each_kind_of_surface() {
        let scene = Scene::from_toml(
            r#"
            [camera]
            position = [0.0, 1.0, 10.0]
            look_at  = [0.0, 1.0, 0.0]
            vfov     = 40.0
            [[sphere]]
            center = [1.0, 2.0, 3.0]
            radius = 2.0
            material = "m"
            [[plane]]
            point  = [4.0, 5.0, 6.0]
            normal = [0.0, 1.0, 0.0]
            material = "m"
            [materials.m]
            kind = "diffuse"
            color = [0.5, 0.5, 0.5]
            "#,
            "a sphere and a plane",
        )
        .unwrap();
        let hit = |object, point| common::geometry::Hit {
            t: 1.0,
            point,
            normal: Vec3::Y,
            local: Vec3::ZERO,
            object,
            material: common::material::MaterialId(0),
            media_on_arrival: None,
        };
        let on_sphere = hit(ObjectId::Sphere(0), Vec3::new(1.0, 4.25, 3.0));
        assert_eq!(off_surface(&scene, &on_sphere), 0.25);
        let on_plane = hit(ObjectId::Plane(0), Vec3::new(-7.0, 4.5, 2.0));
        assert_eq!(off_surface(&scene, &on_plane), 0.5);
    }

    /// The chart is a PNG: `--out` of another kind, and `--stats` (the sweep prints its own
    /// table), are bad input, refused before any work; a `.png` gets the chart.
    #[test]
    fn run_sweep_draws_a_png_chart_and_refuses_what_it_cannot_honour() {
        for (out, stats) in [("chart.exr", false), ("chart.png", true)] {
            let (result, files) = run_sweep_into(out, stats);
            let error = result.unwrap_err();
            assert!(error.downcast_ref::<BadInput>().is_some(), "{error:#}");
            assert!(files.is_empty(), "{files:?}");
        }
        let (result, files) = run_sweep_into("chart.png", false);
        result.unwrap();
        assert_eq!(files, ["chart.png"]);
    }

    fn sweep_row(method: &str, scale: f32, acne: f64) -> SweepRow {
        SweepRow {
            method: method.to_string(),
            offset: Offset::Fixed,
            epsilon: 0.0,
            scale,
            acne,
            changed: acne / 2.0,
            displacement: acne * 10.0,
        }
    }

    #[test]
    fn charts_draw_one_series_per_method_in_order_of_appearance() {
        let rows = [
            sweep_row("fixed 0", 1.0, 0.5),
            sweep_row("scaled", 1.0, 0.0),
            sweep_row("fixed 0", 10.0, 0.25),
            sweep_row("scaled", 10.0, 0.125),
        ];
        let charts = charts(&rows, -5);
        assert_eq!(charts.len(), 3);
        for chart in &charts {
            let names: Vec<&str> = chart.series.iter().map(|s| s.name.as_str()).collect();
            assert_eq!(names, ["fixed 0", "scaled"], "{}", chart.title);
            assert_eq!(chart.x_axis, Axis::Log);
        }
        assert_eq!(charts[0].series[0].points, [(1.0, 0.5), (10.0, 0.25)]);
        assert_eq!(charts[0].series[1].points, [(1.0, 0.0), (10.0, 0.125)]);
        assert_eq!(charts[1].series[0].points, [(1.0, 0.25), (10.0, 0.125)]);
        assert_eq!(charts[2].series[1].points, [(1.0, 0.0), (10.0, 1.25)]);
        assert_eq!(charts[0].y_axis, Axis::LogOrZero { zero_at: -5 });
        assert_eq!(charts[2].y_axis, Axis::Log);
    }

    #[test]
    fn telephoto_charts_split_the_intersections_into_panels() {
        let row = |intersection, offset, epsilon, ratio: f32, acne: f64| TelephotoRow {
            method: String::new(),
            offset,
            epsilon,
            intersection,
            ratio,
            acne,
            changed: 2.0 * acne,
        };
        use SphereIntersection::{Stable, Textbook};
        let rows = [
            row(Textbook, Offset::Fixed, 1.0e-2, 10.0, 0.5),
            row(Textbook, Offset::Scaled, 0.0, 10.0, 0.25),
            row(Textbook, Offset::Fixed, 1.0e-2, 100.0, 0.125),
            row(Stable, Offset::Scaled, 0.0, 10.0, 0.0625),
        ];
        let charts = telephoto_charts(&rows, -4);
        let titles: Vec<&str> = charts.iter().map(|c| c.title.as_str()).collect();
        assert_eq!(
            titles,
            [
                "Acne, textbook intersection",
                "Acne, stable intersection",
                "Differ, textbook intersection",
                "Differ, stable intersection"
            ]
        );
        let textbook = &charts[0].series;
        assert_eq!(textbook.len(), 2);
        assert_eq!(textbook[0].name, "fixed 1e-2");
        assert_eq!(textbook[0].points, [(10.0, 0.5), (100.0, 0.125)]);
        assert_eq!(textbook[1].name, "scaled");
        assert_eq!(textbook[1].points, [(10.0, 0.25)]);
        assert_eq!(charts[1].series.len(), 1);
        assert_eq!(charts[1].series[0].points, [(10.0, 0.0625)]);
        assert_eq!(charts[3].series[0].points, [(10.0, 0.125)]);
        assert_eq!(charts[2].y_axis, Axis::LogOrZero { zero_at: -4 });
    }
}
