//! Lesson 03, refraction by Snell's law: what the lesson teaches, measured on its renders, and
//! its snapshots.

use common::lesson::{default_scene, render_lesson};
use common::render::{RenderSettings, Renderer};
use lesson03_snell::Switches as Snell;

const SMALL: RenderSettings = RenderSettings {
    width: 160,
    height: 90,
    spp: 1,
};

/// A single glass ball in air never shows total internal reflection: the ray leaves it at the
/// angle it entered at, which is below the critical angle.
#[test]
fn a_glass_ball_in_air_has_no_total_internal_reflection() {
    let scene = common::cli::load_scene(&default_scene::<Snell>()).unwrap();
    let frame = render_lesson(
        &Snell::default(),
        &scene,
        SMALL,
        &Renderer::new(None).unwrap(),
    );
    assert!(frame.stats.refraction > 1000, "{:?}", frame.stats);
    assert_eq!(frame.stats.total_internal_reflections, 0);
    assert_eq!(frame.stats.self_hits, 0);
    assert_eq!(frame.nan_pixels(), 0);
}
