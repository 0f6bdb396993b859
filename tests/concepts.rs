//! Tests of what each lesson teaches, measured on its renders rather than compared as
//! pictures: lesson 01 shows acne and tinted reflections; lesson 02's offsets remove the acne
//! at the scales where they should, and fail where they should.

use common::Vec3;
use common::geometry::SphereIntersection;
use common::image_io::to_rgb8;
use common::lesson::{Lesson, default_scene, render_lesson};
use common::object::ObjectId;
use common::render::{Frame, RenderSettings, Renderer};
use common::scene::Scene;
use common::snapshot::compare;
use common::switch::Toggle;
use lesson01_mirror::Switches as Mirror;
use lesson02_epsilon::lab::sweep::{REFERENCE_RATIO, TELEPHOTO_SCENE, sweep, telephoto};
use lesson02_epsilon::{Offset, Switches as Epsilon};

const SMALL: RenderSettings = RenderSettings {
    width: 160,
    height: 90,
    spp: 1,
};

fn scene_of<L: Lesson>() -> Scene {
    common::cli::load_scene(&default_scene::<L>()).unwrap()
}

fn render<L: Lesson>(lesson: &L, scene: &Scene, settings: RenderSettings) -> Frame {
    render_lesson(lesson, scene, settings, &Renderer::new(None).unwrap())
}

/// Which pixels' camera rays first hit `object`.
fn pixels_showing(scene: &Scene, object: ObjectId, settings: RenderSettings) -> Vec<bool> {
    let camera = common::camera::Camera::new(&scene.camera, settings.width, settings.height);
    let mut mask = Vec::new();
    for y in 0..settings.height {
        for x in 0..settings.width {
            let u = (x as f32 + 0.5) / settings.width as f32;
            let v = (y as f32 + 0.5) / settings.height as f32;
            let hit = scene.hit(&camera.ray(u, v), f32::INFINITY);
            mask.push(hit.is_some_and(|h| h.object == object));
        }
    }
    mask
}

#[test]
fn lesson01_mirror_sphere_has_acne() {
    let scene = scene_of::<Mirror>();
    let frame = render(&Mirror::default(), &scene, SMALL);
    let mirror = scene.object_with_material("chrome").unwrap();
    let on_mirror = pixels_showing(&scene, mirror, SMALL);
    let mirror_pixels = on_mirror.iter().filter(|&&m| m).count();
    let acne_on_mirror = on_mirror
        .iter()
        .zip(&frame.acne)
        .filter(|(m, a)| **m && **a)
        .count();
    assert!(
        mirror_pixels > 1000,
        "the mirror fills {mirror_pixels} pixels"
    );
    let fraction = acne_on_mirror as f64 / mirror_pixels as f64;
    // Rounding puts some of the reflected rays' origins inside the sphere: about one in ten
    // (11 % of the mirror's pixels) with the hit point put back onto the surface.
    assert!(
        fraction > 0.05,
        "only {:.1}% of mirror pixels have acne",
        100.0 * fraction
    );
    assert!(frame.stats.self_hits > 0);
}

/// The mirror sphere alone under the sky: any acne on it is the mirror finding itself again,
/// not the floor's self-hits seen in the mirror.
#[test]
fn lesson01_mirror_sphere_finds_itself_again() {
    let mut scene = scene_of::<Mirror>();
    let mirror = scene.object_with_material("chrome").unwrap();
    let ObjectId::Sphere(index) = mirror else {
        panic!("the mirror is a sphere")
    };
    scene.spheres = vec![scene.spheres[index as usize]];
    scene.planes.clear();
    let frame = render(&Mirror::default(), &scene, SMALL);
    let on_mirror = pixels_showing(&scene, ObjectId::Sphere(0), SMALL);
    let mirror_pixels = on_mirror.iter().filter(|&&m| m).count();
    let acne = frame.acne_pixels();
    assert!(mirror_pixels > 1000, "{mirror_pixels}");
    assert!(
        acne as f64 > 0.05 * mirror_pixels as f64,
        "{acne} of {mirror_pixels} mirror pixels have acne"
    );
    // A reflected ray that starts inside the mirror finds it again from inside; the ray
    // reflected there goes inwards and either meets the far side legitimately or, when its
    // origin rounded outside, the near side again. About 2 self-hits per acne pixel (215 in
    // 108 here); never fewer than one, never near the depth limit of 8. (Which hits count is
    // tested case by case in `common::scene`'s unit tests: an inverted sphere rule gives 244
    // here, too close to tell apart at this level.)
    let self_hits = frame.stats.self_hits;
    assert!(
        (acne as u64..4 * acne as u64).contains(&self_hits),
        "{self_hits} self-hits in {acne} pixels"
    );
}

#[test]
fn lesson01_reflections_off_casts_no_reflected_rays() {
    let scene = scene_of::<Mirror>();
    let on = render(&Mirror::default(), &scene, SMALL);
    let off = render(
        &Mirror {
            reflections: Toggle::Off,
        },
        &scene,
        SMALL,
    );
    assert!(on.stats.reflection > 0);
    assert_eq!(off.stats.reflection, 0);
    assert_eq!(on.stats.camera, off.stats.camera);
}

/// The test scene's sky (bottom black, top white), written out from the gradient's
/// definition: grey `0.5 (1 + y)` for a ray travelling with unit-direction height `y`.
fn gradient_sky(y: f32) -> Vec3 {
    Vec3::splat(0.5 * (1.0 + y))
}

/// A tinted, dimmed mirror floor under a gradient sky: every pixel must be exactly the sky in
/// the mirror direction times tint times intensity, except where lesson 01's acne strikes.
#[test]
fn lesson01_reflection_is_tinted_and_scaled() {
    let source = r#"
        [camera]
        position = [0.0, 1.6, 0.0]
        look_at  = [0.0, 0.0, -3.0]
        vfov     = 60.0
        [background]
        kind   = "gradient"
        bottom = [0.0, 0.0, 0.0]
        top    = [1.0, 1.0, 1.0]
        [[plane]]
        point    = [0.0, 0.0, 0.0]
        normal   = [0.0, 1.0, 0.0]
        material = "mirror"
        [materials.mirror]
        kind      = "mirror"
        tint      = [1.0, 0.5, 0.25]
        intensity = 0.8
    "#;
    let scene = Scene::from_toml(source, "tinted.toml").unwrap();
    let settings = RenderSettings {
        width: 48,
        height: 24,
        spp: 1,
    };
    let frame = render(&Mirror::default(), &scene, settings);
    let camera = common::camera::Camera::new(&scene.camera, settings.width, settings.height);
    let mut mirrored = 0;
    for y in 0..settings.height {
        for x in 0..settings.width {
            let ray = camera.ray(
                (x as f32 + 0.5) / settings.width as f32,
                (y as f32 + 0.5) / settings.height as f32,
            );
            let index = (y * settings.width + x) as usize;
            if frame.acne[index] {
                continue; // the reflected ray found the mirror itself: lesson 02's subject
            }
            let pixel = frame.pixels[index];
            let d = ray.dir;
            let expected = if d.y < 0.0 {
                mirrored += 1;
                // Written out, not computed with `reflect`: the mirror at y = 0 sends d to
                // (d.x, −d.y, d.z), where the sky is 0.5 (1 + (−d.y)).
                Vec3::new(1.0, 0.5, 0.25) * 0.8 * gradient_sky(-d.y)
            } else {
                gradient_sky(d.y)
            };
            assert!(
                (pixel - expected).abs().max_element() < 1e-3,
                "pixel ({x}, {y}): {pixel} != {expected}"
            );
        }
    }
    assert!(
        mirrored > 200,
        "only {mirrored} of 288 mirror pixels were free of acne"
    );
}

#[test]
fn lesson02_with_zero_epsilon_is_exactly_lesson01() {
    let scene = scene_of::<Mirror>();
    let lesson01 = render(&Mirror::default(), &scene, SMALL);
    let zero = Epsilon {
        epsilon: 0.0,
        ..Default::default()
    };
    let lesson02 = render(&zero, &scene, SMALL);
    assert_eq!(lesson01.pixels, lesson02.pixels);
    assert_eq!(lesson01.acne, lesson02.acne);
}

#[test]
fn lesson02_default_has_no_acne() {
    let scene = scene_of::<Epsilon>();
    let frame = render(&Epsilon::default(), &scene, SMALL);
    assert_eq!(frame.acne_pixels(), 0);
    assert_eq!(frame.stats.self_hits, 0);
}

#[test]
fn lesson02_scaled_offset_has_no_acne_at_any_scale() {
    let scene = scene_of::<Epsilon>();
    for scale in [
        1.0e-4, 1.0e-2, 1.0e-1, 1.0, 1.0e1, 1.0e2, 1.0e3, 1.0e4, 1.0e5,
    ] {
        let lesson = Epsilon {
            offset: Offset::Scaled,
            scale,
            ..Default::default()
        };
        let frame = render(&lesson, &scene, SMALL);
        assert_eq!(frame.acne_pixels(), 0, "acne at scale {scale:e}");
    }
}

#[test]
fn lesson02_scaled_offset_renders_the_same_picture_at_every_scale() {
    let scene = scene_of::<Epsilon>();
    let picture = |scale: f32| {
        let lesson = Epsilon {
            offset: Offset::Scaled,
            scale,
            ..Default::default()
        };
        to_rgb8(&render(&lesson, &scene, SMALL), false)
    };
    let reference = picture(1.0);
    for scale in [1.0e-3, 1.0e3, 1.0e5] {
        let c = compare(&picture(scale), &reference, 8).unwrap();
        assert!(
            c.differing_fraction() < 0.002,
            "at scale {scale:e}, {} pixels differ",
            c.differing_pixels
        );
    }
}

/// The sweep behind lesson 02's chart, checked at the scales the lesson text discusses.
#[test]
fn lesson02_fixed_epsilon_fails_at_large_and_small_scales() {
    let scene = scene_of::<Epsilon>();
    let renderer = Renderer::new(None).unwrap();
    let rows = sweep(&scene, SMALL, &renderer, &[1.0e-2, 1.0, 1.0e4]);
    let row = |method: &str, scale: f32| {
        rows.iter()
            .find(|r| r.method == method && r.scale == scale)
            .unwrap_or_else(|| panic!("no row for {method} at {scale}"))
    };
    // The lecture's fix works at the scale it was tuned for ...
    assert_eq!(row("fixed 1e-3", 1.0).acne, 0.0);
    assert!(row("fixed 1e-3", 1.0).changed < 0.002);
    // ... acne comes back when the coordinates grow (ulp(16384) is about 0.002) ...
    assert!(
        row("fixed 1e-3", 1.0e4).acne > 0.003,
        "{:?}",
        row("fixed 1e-3", 1.0e4)
    );
    // ... and when the scene shrinks, the offset jumps over detail: shadows come loose.
    let small = row("fixed 1e-3", 1.0e-2);
    assert_eq!(small.acne, 0.0);
    assert!(small.changed > 0.01, "{small:?}");
    assert!((small.displacement - 0.1).abs() < 1e-3, "{small:?}");
    // Zero epsilon is lesson 01: acne everywhere.
    for scale in [1.0e-2, 1.0, 1.0e4] {
        assert!(row("fixed 0", scale).acne > 0.02);
    }
    // The scaled offset holds at every scale.
    for scale in [1.0e-2, 1.0, 1.0e4] {
        let scaled = row("scaled", scale);
        assert_eq!(scaled.acne, 0.0, "{scaled:?}");
        assert!(scaled.changed < 0.002, "{scaled:?}");
    }
    // Wächter and Binder's per-coordinate ulps fail on the floor (y near 0) seen from far.
    assert!(row("ulps", 1.0e4).acne > 0.01, "{:?}", row("ulps", 1.0e4));
    assert!(row("ulps", 1.0).acne <= 0.001);
}

#[test]
fn renders_are_the_same_whatever_the_thread_count() {
    let scene = scene_of::<Epsilon>();
    let lesson = Epsilon {
        scale: 1.0e4,
        ..Default::default()
    };
    let settings = RenderSettings { spp: 4, ..SMALL };
    let one = render_lesson(&lesson, &scene, settings, &Renderer::new(Some(1)).unwrap());
    let three = render_lesson(&lesson, &scene, settings, &Renderer::new(Some(3)).unwrap());
    assert_eq!(one.pixels, three.pixels);
    assert_eq!(one.acne, three.acne);
    assert_eq!(one.stats, three.stats);
}

#[test]
fn ray_counts_follow_the_picture() {
    let scene = scene_of::<Epsilon>();
    let settings = RenderSettings { spp: 2, ..SMALL };
    let frame = render(&Epsilon::default(), &scene, settings);
    let s = frame.stats;
    assert_eq!(s.camera, 2 * 160 * 90);
    assert_eq!(s.refraction, 0, "nothing refracts before lesson 03");
    // One convex mirror and no acne: one reflected ray per camera ray that meets the mirror.
    // With two jittered samples per pixel that is, to within the mirror's outline, twice the
    // number of pixels whose centre sees the mirror.
    let mirror = scene.object_with_material("chrome").unwrap();
    let centre_hits = pixels_showing(&scene, mirror, SMALL)
        .iter()
        .filter(|&&m| m)
        .count() as f64;
    let per_sample = s.reflection as f64 / 2.0;
    assert!(
        (per_sample - centre_hits).abs() < 0.02 * centre_hits,
        "{per_sample} reflections per sample, {centre_hits} mirror pixels"
    );
    assert_eq!(frame.nan_pixels(), 0);
}

fn telephoto_scene() -> Scene {
    let path = common::lesson::scenes_dir().join(TELEPHOTO_SCENE);
    common::cli::load_scene(&path).unwrap()
}

/// A small sphere far from the camera (radius 0.002 at distance 6): the textbook quadratic
/// buries its hit points deeper than the scaled offset, and the acne counter sees it; the
/// stable intersection has none, and draws the same picture as the sphere seen from 100 radii.
#[test]
fn lesson02_telephoto_needs_the_stable_intersection() {
    let scene = telephoto_scene();
    let sphere = scene.spheres[0];
    let ratio = (scene.camera.position - sphere.center).length() / sphere.radius;
    assert!((ratio - 3000.0).abs() < 1.0, "{ratio}");
    let lesson = |intersection| Epsilon {
        offset: Offset::Scaled,
        intersection,
        ..Default::default()
    };
    let pixels = (SMALL.width * SMALL.height) as f64;
    let textbook = render(&lesson(SphereIntersection::Textbook), &scene, SMALL);
    let stable = render(&lesson(SphereIntersection::Stable), &scene, SMALL);
    assert!(
        textbook.acne_pixels() as f64 > 0.01 * pixels,
        "textbook: {} acne pixels",
        textbook.acne_pixels()
    );
    assert_eq!(stable.acne_pixels(), 0);
    let reference = render(
        &lesson(SphereIntersection::Stable),
        &telephoto(&scene, REFERENCE_RATIO),
        SMALL,
    );
    let reference = to_rgb8(&reference, false);
    let stable_differs = compare(&to_rgb8(&stable, false), &reference, 8).unwrap();
    assert!(
        stable_differs.differing_fraction() < 0.01,
        "stable: {} pixels differ",
        stable_differs.differing_pixels
    );
    let textbook_differs = compare(&to_rgb8(&textbook, false), &reference, 8).unwrap();
    assert!(
        textbook_differs.differing_fraction() > 0.05,
        "textbook: only {} pixels differ",
        textbook_differs.differing_pixels
    );
}

/// The telephoto axis keeps the picture: the sphere's outline covers the same pixels at 100
/// and at 10⁴ radii.
#[test]
fn telephoto_changes_only_the_distance_in_radii() {
    let scene = telephoto_scene();
    for ratio in [100.0, 1.0e4] {
        let far = telephoto(&scene, ratio);
        let sphere = far.spheres[0];
        let distance = (far.camera.position - sphere.center).length();
        assert!(
            (distance / sphere.radius / ratio - 1.0).abs() < 1e-3,
            "{ratio}"
        );
        assert_eq!(far.camera.position, scene.camera.position);
        let near = pixels_showing(&telephoto(&scene, 100.0), ObjectId::Sphere(0), SMALL);
        let here = pixels_showing(&far, ObjectId::Sphere(0), SMALL);
        let differ = near.iter().zip(&here).filter(|(a, b)| a != b).count();
        let count = near.iter().filter(|&&m| m).count();
        assert!(count > 2000, "{count}");
        assert!(differ < 60, "{differ} pixels change at {ratio}");
    }
}
