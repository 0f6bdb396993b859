//! Lesson 04, total internal reflection: what the lesson teaches, measured on its renders, and
//! its snapshots.

use common::lesson::{default_scene, render_lesson};
use common::render::{RenderSettings, Renderer};
use common::switch::Toggle;
use lesson04_tir::Switches as Tir;

const SMALL: RenderSettings = RenderSettings {
    width: 160,
    height: 90,
    spp: 1,
};

/// Under the water surface, every ray beyond the critical angle is reflected back into the
/// water (one reflected ray per event: the scene has no mirror), or, with `--tir off`, ends.
#[test]
fn each_ray_beyond_the_critical_angle_reflects_or_with_tir_off_ends() {
    let scene = common::cli::load_scene(&default_scene::<Tir>()).unwrap();
    let renderer = Renderer::new(None).unwrap();
    let on = render_lesson(&Tir::default(), &scene, SMALL, &renderer);
    let off_switches = Tir {
        tir: Toggle::Off,
        ..Tir::default()
    };
    let off = render_lesson(&off_switches, &scene, SMALL, &renderer);
    assert!(on.stats.total_internal_reflections > 1000, "{:?}", on.stats);
    assert_eq!(on.stats.reflection, on.stats.total_internal_reflections);
    assert_eq!(off.stats.reflection, 0);
    assert!(off.stats.total_internal_reflections > 1000);
    assert_eq!(on.nan_pixels() + off.nan_pixels(), 0);
}
