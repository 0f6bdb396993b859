//! Lesson 01's concept, measured on its renders rather than compared as pictures: the mirror
//! sphere shows acne (its rays find it again), and a mirror shows exactly tint x intensity x
//! what it reflects.

use common::Vec3;
use common::object::ObjectId;
use common::scene::Scene;
use common::switch::Toggle;
use lesson01_mirror::Switches as Mirror;
use testkit::{SMALL, lesson_scene as scene_of, pixels_showing, render};

#[test]
fn lesson01_mirror_sphere_has_acne() {
    let scene = scene_of::<Mirror>();
    let frame = render(&Mirror::default(), &scene, SMALL);
    let mirror = testkit::object_with_material(&scene, "chrome").unwrap();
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
    let mirror = testkit::object_with_material(&scene, "chrome").unwrap();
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
    let settings = testkit::settings(48, 24);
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
