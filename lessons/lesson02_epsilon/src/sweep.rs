//! `--sweep`: how each way of offsetting fares as the whole scene is scaled.
//!
//! For every scale and offset method it measures the fraction of pixels with acne, the
//! fraction that look different from the reference (the scaled offset at scale 1: acne, but
//! also shadows that detach when epsilon is too large for the scene), and how far the origin
//! moved relative to the scene's size. It prints a table and draws a chart.

use std::path::Path;

use anyhow::Result;
use common::Vec3;
use common::chart::{Axis, Chart, Series, save_charts};
use common::cli::BadInput;
use common::image_io::{OutputFormat, to_rgb8};
use common::lesson::{Lesson, RunContext, display_path, render_lesson};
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
    save_charts(&charts(&rows), &chart_path)?;
    eprintln!("{}: wrote {}", Switches::NAME, display_path(&chart_path));
    Ok(())
}

/// Three panels, each against scene scale: acne, visible change, relative displacement.
fn charts(rows: &[SweepRow]) -> Vec<Chart> {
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
            Axis::Linear,
            series(|r| r.acne),
        ),
        chart(
            "Pixels that differ from the reference",
            "fraction of pixels",
            Axis::Linear,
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
