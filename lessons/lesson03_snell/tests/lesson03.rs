//! Lesson 03, refraction by Snell's law: what the lesson teaches, measured on its renders, and
//! its snapshots.

use lesson03_snell::Switches as Snell;
use testkit::{SMALL, lesson_scene, snapshot};

/// A single glass ball in air never shows total internal reflection: the ray leaves it at the
/// angle it entered at, which is below the critical angle.
#[test]
fn a_glass_ball_in_air_has_no_total_internal_reflection() {
    let frame = render(&Snell::default(), &default_scene_loaded());
    assert!(frame.stats.refraction > 1000, "{:?}", frame.stats);
    assert_eq!(frame.stats.total_internal_reflections, 0);
    assert_eq!(frame.stats.self_hits, 0);
    assert_eq!(frame.nan_pixels(), 0);
}

use common::Vec3;
use common::camera::Camera;
use common::lesson::Lesson;
use common::material::Material;
use common::medium::Media;
use common::object::ObjectId;
use common::ray::Ray;
use common::render::Frame;
use common::scene::Scene;
use common::stats::RayStats;
use lesson03_snell::RefractionOffset;

fn default_scene_loaded() -> Scene {
    lesson_scene::<Snell>()
}

fn render(lesson: &Snell, scene: &Scene) -> Frame {
    testkit::render(lesson, scene, SMALL)
}

/// The default scene lit by ambient light alone, at full strength (so a matte point shows its
/// albedo), and without point lights, so that no sphere casts a shadow: removing a sphere then
/// changes only what is seen *through* it.
fn unshadowed_default_scene() -> Scene {
    let mut scene = default_scene_loaded();
    scene.lights.clear();
    scene.ambient = Vec3::ONE;
    scene
}

/// The pixels (row-major indices, at `SMALL`) whose camera ray hits `object` first.
fn pixels_of(scene: &Scene, object: ObjectId) -> Vec<usize> {
    let camera = Camera::new(&scene.camera, SMALL.width, SMALL.height);
    let mut pixels = Vec::new();
    for y in 0..SMALL.height {
        for x in 0..SMALL.width {
            let u = (x as f32 + 0.5) / SMALL.width as f32;
            let v = (y as f32 + 0.5) / SMALL.height as f32;
            if scene
                .hit(&camera.ray(u, v), f32::INFINITY)
                .is_some_and(|hit| hit.object == object)
            {
                pixels.push((y * SMALL.width + x) as usize);
            }
        }
    }
    pixels
}

/// `scene` without sphere `index` (the other objects keep their places in the picture).
fn without_sphere(scene: &Scene, index: usize) -> Scene {
    let mut scene = scene.clone();
    scene.spheres.remove(index);
    scene
}

const SOLID: usize = 0;
const THIN: usize = 1;

/// The largest channel difference between two colours.
fn difference(a: Vec3, b: Vec3) -> f32 {
    (a - b).abs().max_element()
}

/// How many of `pixels` differ between `a` and `b` by more than `threshold` in some channel.
fn differing(a: &Frame, b: &Frame, pixels: &[usize], threshold: f32) -> usize {
    pixels
        .iter()
        .filter(|&&i| difference(a.pixels[i], b.pixels[i]) > threshold)
        .count()
}

/// The solid ball bends the checks behind it: most of its pixels show something else than the
/// same scene without it. The thin-walled ball shows exactly what lies behind it, only tinted
/// (once entering, once leaving: tint²).
#[test]
fn the_solid_ball_displaces_the_checks_behind_it_and_the_thin_walled_one_does_not() {
    let scene = unshadowed_default_scene();
    let solid_pixels = pixels_of(&scene, ObjectId::Sphere(SOLID as u32));
    let thin_pixels = pixels_of(&scene, ObjectId::Sphere(THIN as u32));
    assert!(solid_pixels.len() > 1000 && thin_pixels.len() > 1000);
    let lesson = Snell::default();
    let with_both = render(&lesson, &scene);
    let no_solid = render(&lesson, &without_sphere(&scene, SOLID));
    let no_thin = render(&lesson, &without_sphere(&scene, THIN));

    let displaced = differing(&with_both, &no_solid, &solid_pixels, 0.1);
    assert!(
        displaced * 2 > solid_pixels.len(),
        "only {displaced} of {} solid-ball pixels changed",
        solid_pixels.len()
    );

    let Material::Dielectric(shell) = scene.material(scene.spheres[THIN].material) else {
        panic!("the right-hand ball is a dielectric");
    };
    let tint2 = shell.tint * shell.tint;
    assert!(tint2.min_element() < 0.9, "the shell's tint is visible");
    let unbent = thin_pixels
        .iter()
        .filter(|&&i| difference(with_both.pixels[i], tint2 * no_thin.pixels[i]) < 1e-4)
        .count();
    assert_eq!(
        unbent,
        thin_pixels.len(),
        "every thin-walled pixel is unbent"
    );
}

/// `--thin-walled` makes the solid ball hollow too: it stops bending, and its pixels are those
/// of the scene without it (its tint is white).
#[test]
fn thin_walled_makes_the_solid_ball_stop_bending() {
    let scene = unshadowed_default_scene();
    let solid_pixels = pixels_of(&scene, ObjectId::Sphere(SOLID as u32));
    let hollow = Snell {
        thin_walled: true,
        ..Snell::default()
    };
    let all_hollow = render(&hollow, &scene);
    let no_solid = render(&Snell::default(), &without_sphere(&scene, SOLID));
    assert_eq!(differing(&all_hollow, &no_solid, &solid_pixels, 1e-4), 0);
}

/// `--ior` replaces every dielectric's index: at 1 (vacuum) the solid ball vanishes, and at
/// diamond's 2.42 it shows another picture than at glass's 1.52.
#[test]
fn ior_overrides_every_dielectric() {
    let scene = unshadowed_default_scene();
    let diamond = Snell {
        ior: Some(2.42),
        ..Snell::default()
    };
    let prepared = diamond.prepare_scene(&scene);
    let dielectrics: Vec<f32> = prepared
        .materials
        .iter()
        .filter_map(|m| match m {
            Material::Dielectric(d) => Some(d.ior),
            _ => None,
        })
        .collect();
    assert_eq!(dielectrics, [2.42, 2.42]);

    let solid_pixels = pixels_of(&scene, ObjectId::Sphere(SOLID as u32));
    let vacuum = Snell {
        ior: Some(1.0),
        ..Snell::default()
    };
    let no_solid = render(&Snell::default(), &without_sphere(&scene, SOLID));
    assert_eq!(
        differing(&render(&vacuum, &scene), &no_solid, &solid_pixels, 1e-4),
        0
    );
    let glass = render(&Snell::default(), &scene);
    let changed = differing(&render(&diamond, &scene), &glass, &solid_pixels, 0.1);
    assert!(changed * 2 > solid_pixels.len(), "{changed}");
}

/// The refracted ray must start on the far side. Started on the incident side it finds the
/// surface it is crossing again; started on it, rounding puts it on either side. Both show
/// (changed pixels) and both are counted (self-hits); the right side has no self-hits.
#[test]
fn a_refracted_ray_offset_to_the_wrong_side_shows_and_counts_its_artifact() {
    let scene = default_scene_loaded();
    let right = render(&Snell::default(), &scene);
    assert_eq!(right.stats.self_hits, 0);
    assert_eq!(right.acne_pixels(), 0);
    let glass_pixels: Vec<usize> = [SOLID, THIN]
        .iter()
        .flat_map(|&i| pixels_of(&scene, ObjectId::Sphere(i as u32)))
        .collect();
    for (offset, least_changed) in [
        (RefractionOffset::Incident, 0.9),
        (RefractionOffset::None, 0.1),
    ] {
        let wrong = Snell {
            refraction_offset: offset,
            ..Snell::default()
        };
        let frame = render(&wrong, &scene);
        assert!(
            frame.stats.self_hits > 1000,
            "{offset:?}: {:?}",
            frame.stats
        );
        assert!(frame.acne_pixels() > 1000, "{offset:?}");
        let changed = differing(&frame, &right, &glass_pixels, 0.1);
        assert!(
            changed as f64 > least_changed * glass_pixels.len() as f64,
            "{offset:?}: {changed} of {} glass pixels changed",
            glass_pixels.len()
        );
    }
}

/// A scene of concentric spheres at the origin, `(radius, index)` each, under a black-to-white
/// gradient sky: a ray that escapes in direction `d` returns `0.5 (d.y + 1)` in every channel,
/// so the colour the tracer returns tells the direction it left in.
fn concentric(balls: &[(f64, f64)]) -> Scene {
    let mut source = String::from(
        "[camera]\nposition = [0, 0, 10]\nlook_at = [0, 0, 0]\nvfov = 40\n\
         [background]\nkind = \"gradient\"\nbottom = [0, 0, 0]\ntop = [1, 1, 1]\n",
    );
    for (i, (radius, _)) in balls.iter().enumerate() {
        source +=
            &format!("[[sphere]]\ncenter = [0, 0, 0]\nradius = {radius}\nmaterial = \"m{i}\"\n");
    }
    for (i, (_, ior)) in balls.iter().enumerate() {
        source += &format!("[materials.m{i}]\nkind = \"dielectric\"\nior = {ior}\n");
    }
    Scene::from_toml(&source, "concentric.toml").unwrap()
}

/// The direction a ray along −z at height `b` leaves concentric circles `(radius, index)` in,
/// by Snell's law as angles (θt = asin(n1/n2 · sin θi)), in f64 and 2-D (z, y): an independent
/// prediction. The medium at distance r from the centre is that of the smallest circle
/// containing r, vacuum (1) outside all.
fn predicted_exit(b: f64, balls: &[(f64, f64)]) -> (f64, f64) {
    let index_at = |r: f64| {
        balls
            .iter()
            .filter(|(radius, _)| r < *radius)
            .min_by(|x, y| x.0.total_cmp(&y.0))
            .map_or(1.0, |&(_, ior)| ior)
    };
    let (mut pz, mut py) = (10.0f64, b);
    let (mut dz, mut dy) = (-1.0f64, 0.0f64);
    loop {
        // The nearest circle ahead: |p + t d|² = R², t > 0.
        let pd = pz * dz + py * dy;
        let pp = pz * pz + py * py;
        let next = balls
            .iter()
            .filter_map(|&(radius, _)| {
                let disc = pd * pd - (pp - radius * radius);
                if disc < 0.0 {
                    return None;
                }
                [-pd - disc.sqrt(), -pd + disc.sqrt()]
                    .into_iter()
                    .find(|&t| t > 1e-9)
                    .map(|t| (t, radius))
            })
            .min_by(|x, y| x.0.total_cmp(&y.0));
        let Some((t, radius)) = next else {
            return (dz, dy);
        };
        pz += t * dz;
        py += t * dy;
        // Outward normal; entering when the ray goes against it.
        let (nz, ny) = (pz / radius, py / radius);
        let entering = dz * nz + dy * ny < 0.0;
        let (n1, n2) = if entering {
            (index_at(radius * 1.000001), index_at(radius * 0.999999))
        } else {
            (index_at(radius * 0.999999), index_at(radius * 1.000001))
        };
        // Angles from the normal on the far side, signed in the (z, y) plane.
        let (fz, fy) = if entering { (-nz, -ny) } else { (nz, ny) };
        let theta_i = (fz * dy - fy * dz).atan2(fz * dz + fy * dy);
        let theta_t = (n1 / n2 * theta_i.sin()).asin();
        let (s, c) = theta_t.sin_cos();
        dz = c * fz - s * fy;
        dy = s * fz + c * fy;
        pz += 1e-9 * dz;
        py += 1e-9 * dy;
    }
}

/// The direction's y component the tracer's colour reports for the ray along −z at height `b`.
fn traced_exit_y(scene: &Scene, b: f32) -> f32 {
    // Started near the balls, so that the scaled offset (2⁻¹⁵ of the coordinates' size) is
    // small against the tolerance: from z = 10 it moves each origin by 3·10⁻⁴, and the exit
    // direction by about as much.
    let ray = Ray::camera(Vec3::new(0.0, b, 1.5), -Vec3::Z);
    let mut stats = RayStats::default();
    let colour = Snell::default().trace(scene, &ray, &mut stats);
    assert_eq!(stats.self_hits + stats.total_internal_reflections, 0);
    2.0 * colour.x - 1.0
}

/// A glass ball (1.52) inside a water ball (1.333), and an air bubble (1.0) in water: a ray
/// through the centre goes straight, and off-centre rays leave in the direction Snell's law
/// predicts with n1 and n2 taken from the media the ray is in (water between the two
/// surfaces, not vacuum). Swapping in wrong indices changes the exit direction by far more
/// than the tolerance.
#[test]
fn nested_media_give_the_right_n1_and_n2_at_every_surface() {
    for balls in [[(1.0, 1.333), (0.5, 1.52)], [(1.0, 1.333), (0.5, 1.0)]] {
        let scene = concentric(&balls);
        assert_eq!(
            traced_exit_y(&scene, 0.0),
            0.0,
            "{balls:?}: straight through"
        );
        for b in [0.1, 0.25, 0.35] {
            let (_, expected_y) = predicted_exit(b, &balls);
            let traced = traced_exit_y(&scene, b as f32);
            assert!(
                (traced as f64 - expected_y).abs() < 1e-4,
                "{balls:?}, b = {b}: traced {traced}, Snell's law {expected_y}"
            );
        }
    }
    // The tolerance tells the right indices from wrong ones: a ray that forgot the water
    // when it entered the inner ball (glass met from vacuum, 1 → 1.52 and back) leaves
    // elsewhere.
    let (_, right) = predicted_exit(0.25, &[(1.0, 1.333), (0.5, 1.52)]);
    let (_, from_vacuum) = predicted_exit(0.25, &[(1.0, 1.333), (0.5, 1.52 / 1.333)]);
    assert!((right - from_vacuum).abs() > 1e-3, "{right} {from_vacuum}");
}

/// A camera inside a solid dielectric starts in it: `Scene::media_at`, and the render, where
/// rays leaving the denser medium beyond the critical angle end black (lesson 04 reflects
/// them), which a camera wrongly started in vacuum would never show.
#[test]
fn a_camera_inside_a_dielectric_starts_in_that_medium() {
    // Under a water surface at y = 1, looking up at 45°: the view spans 25° to 65° from the
    // vertical, across the critical angle of water (48.6°).
    let pool = Scene::from_toml(
        "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 1, -1]\nvfov = 40\n\
         [[plane]]\npoint = [0, 1, 0]\nnormal = [0, 1, 0]\nmaterial = \"water\"\n\
         [materials.water]\nkind = \"dielectric\"\nior = \"water\"\n",
        "pool.toml",
    )
    .unwrap();
    let media = pool.media_at(pool.camera.position);
    assert_eq!(media.ior(), 1.333);
    assert!(media.is_inside(ObjectId::Plane(0)));
    assert_eq!(pool.media_at(Vec3::new(0.0, 2.0, 0.0)), Media::VACUUM);

    // Inside a glass ball of radius 2, off its centre, looking along it.
    let ball = Scene::from_toml(
        "[camera]\nposition = [0, 0, 1.5]\nlook_at = [1, 0, 1.5]\nvfov = 60\n\
         [[sphere]]\ncenter = [0, 0, 0]\nradius = 2\nmaterial = \"glass\"\n\
         [materials.glass]\nkind = \"dielectric\"\nior = \"glass\"\n",
        "ball.toml",
    )
    .unwrap();
    let media = ball.media_at(ball.camera.position);
    assert_eq!(media.ior(), 1.52);
    assert!(media.is_inside(ObjectId::Sphere(0)));
    assert_eq!(ball.media_at(Vec3::new(0.0, 0.0, 2.5)), Media::VACUUM);

    for scene in [pool, ball] {
        let frame = render(&Snell::default(), &scene);
        let black = frame.pixels.iter().filter(|p| **p == Vec3::ZERO).count();
        assert!(
            frame.stats.total_internal_reflections > 1000,
            "{:?}",
            frame.stats
        );
        assert_eq!(black as u64, frame.stats.total_internal_reflections);
        assert!(black < frame.pixels.len() * 9 / 10, "the sky shows too");
    }
}

#[test]
fn snapshot_lesson03_snell() {
    snapshot("lesson03_snell", &Snell::default(), &default_scene_loaded());
}

#[test]
fn snapshot_lesson03_snell_thin_walled() {
    let lesson = Snell {
        thin_walled: true,
        ..Snell::default()
    };
    snapshot(
        "lesson03_snell_thin_walled",
        &lesson,
        &default_scene_loaded(),
    );
}

#[test]
fn snapshot_lesson03_snell_refraction_offset_incident() {
    let lesson = Snell {
        refraction_offset: RefractionOffset::Incident,
        ..Snell::default()
    };
    snapshot(
        "lesson03_snell_offset_incident",
        &lesson,
        &default_scene_loaded(),
    );
}

#[test]
fn snapshot_lesson03_indices() {
    let path = common::lesson::scenes_dir().join("lesson03_indices.toml");
    let scene = common::cli::load_scene(&path).unwrap();
    snapshot("lesson03_indices", &Snell::default(), &scene);
}

/// A bad `--ior` is a usage error (exit code 2) that says what is expected.
#[test]
fn a_bad_ior_flag_exits_2_and_lists_the_known_names() {
    for bad in ["glas", "0", "-1.5", "nan", "11", ""] {
        let flag = format!("--ior={bad}");
        let err = common::cli::parse::<Snell, _, _>(["lesson03_snell", &flag]).unwrap_err();
        assert_eq!(err.exit_code(), 2, "{bad:?}");
        let text = err.to_string();
        assert!(text.contains("--ior"), "{bad:?}: {text}");
        assert!(
            text.contains("vacuum, air, ice, water, ethanol, fused-silica, oil, glass, quartz, sapphire, diamond"),
            "{bad:?}: {text}"
        );
    }
    let good = common::cli::parse::<Snell, _, _>(["lesson03_snell", "--ior", "diamond"]).unwrap();
    assert_eq!(good.lesson.ior, Some(2.42));
}

#[test]
fn snapshot_lesson03_glass_of_water() {
    let scene = testkit::workbook_scene("glass_of_water.toml");
    snapshot("lesson03_glass_of_water", &Snell::default(), &scene);
}

/// A ball of the water's own index, floating in it with the higher priority, is invisible
/// under the surface: every pixel whose camera ray meets the water first (and so sees the
/// submerged half through it) is as without the ball. Above the surface it is a ball of
/// water in air, and shows.
#[test]
fn a_ball_of_the_waters_index_is_invisible_under_the_surface() {
    let without = testkit::ball_half_in_water(None);
    let settings = testkit::settings(160, 90);
    let lesson = Snell::default();
    let reference = testkit::render(&lesson, &without, settings);
    let camera = Camera::new(&without.camera, settings.width, settings.height);
    let mut under_water = 0;
    for priority in [1, 0, -1] {
        let with = testkit::ball_half_in_water(Some(("\"water\"", priority)));
        let frame = testkit::render(&lesson, &with, settings);
        let (mut compared, mut differing, mut above_differing) = (0, 0, 0);
        for y in 0..settings.height {
            for x in 0..settings.width {
                let (u, v) = (x as f32 + 0.5, y as f32 + 0.5);
                let ray = camera.ray(u / settings.width as f32, v / settings.height as f32);
                let first = with.hit(&ray, f32::INFINITY).map(|hit| hit.object);
                let i = (y * settings.width + x) as usize;
                let same = (frame.pixels[i] - reference.pixels[i]).abs().max_element() < 1e-3;
                match first {
                    Some(ObjectId::Plane(0)) => {
                        compared += 1;
                        differing += usize::from(!same);
                    }
                    Some(ObjectId::Sphere(0)) => above_differing += usize::from(!same),
                    _ => {}
                }
            }
        }
        under_water = under_water.max(compared);
        assert!(above_differing > 100, "the ball shows above the water");
        assert_eq!(
            differing, 0,
            "priority {priority}: {differing} of {compared} under-water pixels differ"
        );
    }
    assert!(
        under_water > 3000,
        "{under_water} pixels see into the water"
    );
}

/// Radiance over n² is what a ray carries unchanged: a camera under water (1.333) looking
/// straight up through the flat surface at a sky of radiance L sees 1.333² L (this lesson has
/// no Fresnel weight yet), and L with `--n-squared off`.
#[test]
fn radiance_from_above_the_water_is_brighter_by_n_squared() {
    let pool = testkit::scene_from(
        r#"
        [camera]
        position = [0.0, -1.0, 0.0]
        look_at  = [0.0, 0.0, 0.0]
        up       = [0.0, 0.0, -1.0]
        vfov     = 40.0
        [background]
        kind  = "constant"
        color = [0.25, 0.5, 0.125]
        [[plane]]
        point    = [0.0, 0.0, 0.0]
        normal   = [0.0, 1.0, 0.0]
        material = "water"
        [materials.water]
        kind = "dielectric"
        ior  = 1.333
        "#,
    );
    let sky = Vec3::new(0.25, 0.5, 0.125);
    let ray = Ray::camera(Vec3::NEG_Y, Vec3::Y).into_media(pool.media_at(Vec3::NEG_Y));
    let seen = |lesson: &Snell| lesson.trace(&pool, &ray, &mut RayStats::default());
    let on = seen(&Snell::default());
    assert!(
        (on - 1.333f32.powi(2) * sky).abs().max_element() < 1e-5,
        "{on}"
    );
    let off = Snell {
        n_squared: common::switch::Toggle::Off,
        ..Snell::default()
    };
    assert_eq!(seen(&off), sky);
}

/// `--scale` and `--intersection` reach the scene the tracer sees, alone and together.
#[test]
fn the_scene_is_prepared_at_the_scale_and_intersection_asked() {
    testkit::assert_prepares_scale_and_intersection::<Snell>();
}
