//! Lesson 04, total internal reflection: what the lesson teaches, measured on its renders, and
//! its snapshots.

use std::path::Path;

use common::Vec3;
use common::cli::StatsReport;
use common::image_io::to_rgb8;
use common::lab::critical_angles;
use common::lesson::{Lesson, default_scene, render_lesson};
use common::object::ObjectId;
use common::ray::Ray;
use common::render::{RenderSettings, Renderer};
use common::scene::Scene;
use common::stats::RayStats;
use common::switch::Toggle;
use lesson04_tir::Switches as Tir;

use testkit::{SMALL, load, render, scene_from};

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

fn tir_off() -> Tir {
    Tir {
        tir: Toggle::Off,
        ..Tir::default()
    }
}

/// The critical angle from water (1.333) into vacuum, computed here: asin(1/1.333) = 48.61°.
fn water_critical_angle() -> f64 {
    (1.0f64 / 1.333).asin()
}

/// The angle from straight up of the ray through the centre of pixel `(x, y)`, for the default
/// scene's camera (looking straight up, vertical field of view `vfov`), from the pinhole model
/// written out here: the image plane one unit away spans `2 tan(vfov/2)` vertically and
/// `aspect` times that across.
fn angle_from_vertical(x: u32, y: u32, settings: RenderSettings, vfov_degrees: f64) -> f64 {
    let half_height = (vfov_degrees.to_radians() / 2.0).tan();
    let half_width = half_height * settings.width as f64 / settings.height as f64;
    let across = (2.0 * (x as f64 + 0.5) / settings.width as f64 - 1.0) * half_width;
    let down = (2.0 * (y as f64 + 0.5) / settings.height as f64 - 1.0) * half_height;
    across.hypot(down).atan()
}

/// Whether the straight line from `origin` along `dir` passes within `radius` of `center`,
/// ahead of `origin`.
fn passes_near(origin: Vec3, dir: Vec3, center: Vec3, radius: f32) -> bool {
    let to_center = center - origin;
    let along = to_center.dot(dir.normalize());
    along > 0.0 && (to_center - along * dir.normalize()).length() < radius
}

/// The camera ray through the centre of pixel `(x, y)`, from the same pinhole model.
fn camera_direction(scene: &Scene, x: u32, y: u32, settings: RenderSettings) -> Vec3 {
    let spec = scene.camera;
    let forward = (spec.look_at - spec.position).normalize();
    let right = forward.cross(spec.up).normalize();
    let up = right.cross(forward);
    let half_height = (spec.vfov.to_radians() / 2.0).tan();
    let half_width = half_height * settings.width as f32 / settings.height as f32;
    let across = (2.0 * (x as f32 + 0.5) / settings.width as f32 - 1.0) * half_width;
    let down = (2.0 * (y as f32 + 0.5) / settings.height as f32 - 1.0) * half_height;
    (forward + across * right - down * up).normalize()
}

/// With `--tir off`, every camera ray that meets the water surface more than θc from its
/// normal ends black (lesson 03), and every one within θc shows the sky; with TIR on, none is
/// black. The pixels whose ray passes near the bubble, and those within 0.5° of θc, are left
/// out.
#[test]
fn with_tir_off_every_ray_beyond_the_critical_angle_is_black() {
    let scene = load(&default_scene::<Tir>());
    let on = render(&Tir::default(), &scene, SMALL);
    let off = render(&tir_off(), &scene, SMALL);
    let critical = water_critical_angle();
    let margin = 0.5f64.to_radians();
    let bubble = scene.spheres[match testkit::object_with_material(&scene, "air") {
        Some(ObjectId::Sphere(i)) => i as usize,
        other => panic!("the default scene's bubble is a sphere of air, found {other:?}"),
    }];
    let (mut beyond, mut within) = (0, 0);
    for y in 0..SMALL.height {
        for x in 0..SMALL.width {
            let dir = camera_direction(&scene, x, y, SMALL);
            if passes_near(
                scene.camera.position,
                dir,
                bubble.center,
                bubble.radius + 0.05,
            ) {
                continue;
            }
            let angle = angle_from_vertical(x, y, SMALL, scene.camera.vfov as f64);
            let i = (y * SMALL.width + x) as usize;
            if angle > critical + margin {
                beyond += 1;
                assert_eq!(off.pixels[i], Vec3::ZERO, "pixel ({x}, {y}) with --tir off");
                assert_ne!(on.pixels[i], Vec3::ZERO, "pixel ({x}, {y}) with TIR");
            } else if angle < critical - margin {
                within += 1;
                assert_ne!(off.pixels[i], Vec3::ZERO, "pixel ({x}, {y}) with --tir off");
                assert_eq!(on.pixels[i], off.pixels[i], "pixel ({x}, {y})");
            }
        }
    }
    assert!(
        beyond > 7000 && within > 3000,
        "{beyond} beyond, {within} within"
    );
}

/// The default scene with its water tinted: the tint is the water's, so all light that
/// travels in it is tinted, whether it came through the surface or was totally reflected.
fn tinted_pool() -> String {
    let source = std::fs::read_to_string(default_scene::<Tir>()).unwrap();
    let water = "ior  = \"water\"\n";
    assert_eq!(source.matches(water).count(), 1);
    source.replace(water, &format!("{water}tint = [0.5, 0.75, 1.0]\n"))
}

/// `source` with its water surface replaced by a perfect mirror (tint 1, intensity 1.0) at the
/// same place, and the water kept below it (its surface 0.01 higher, out of reach of any ray
/// from below the mirror): every ray is in the same medium as before.
fn pool_under_a_mirror(source: &str) -> Scene {
    assert_eq!(source.matches("material = \"water\"").count(), 1);
    let source = source.replace("material = \"water\"", "material = \"still_mirror\"")
        + r#"
[[plane]]
point    = [0.0, 0.01, 0.0]
normal   = [0.0, 1.0, 0.0]
material = "water"

[materials.still_mirror]
kind      = "mirror"
tint      = [1.0, 1.0, 1.0]
intensity = 1.0
"#;
    scene_from(&source)
}

/// Wherever `--tir off` turns the picture black, total internal reflection must show exactly
/// what a perfect, untinted mirror in the water surface's place shows: the pool floor (and the
/// ball on it, and the bubble) reflected by r = d − 2(d·n)n, from a ray that stays in the
/// water. The water is tinted, and tints the reflected light as it tints the mirror's (both
/// travel in it); the reflection itself adds no tint.
#[test]
fn total_internal_reflection_shows_what_an_untinted_mirror_in_the_surface_shows() {
    let source = tinted_pool();
    let scene = scene_from(&source);
    let off = render(&tir_off(), &scene, SMALL);
    let on = to_rgb8(&render(&Tir::default(), &scene, SMALL), false);
    let mirror_scene = pool_under_a_mirror(&source);
    let mirrored = render(&Tir::default(), &mirror_scene, SMALL);
    assert!(mirrored.stats.reflection > 7000, "{:?}", mirrored.stats);
    let mirrored = to_rgb8(&mirrored, false);
    let (mut compared, mut differing) = (0, 0);
    for (i, (a, b)) in on.pixels().zip(mirrored.pixels()).enumerate() {
        if off.pixels[i] != Vec3::ZERO {
            continue;
        }
        compared += 1;
        let far = a.0.iter().zip(b.0).any(|(p, q)| p.abs_diff(q) > 2);
        differing += far as usize;
    }
    assert!(compared > 7000, "{compared} pixels black with --tir off");
    assert!(
        differing <= compared / 200,
        "{differing} of {compared} differ"
    );
}

/// Snell's window's edge on the centre row of the default picture lies where the camera ray
/// meets the surface at θc = asin(1/1.333) from the vertical: predicted from the field of
/// view, found as the change from sky (blue channel 255: the sky gradient's blue is 1 at both
/// ends, and no tile of the floor reaches it) to floor, within two pixels on both sides.
#[test]
fn snells_window_ends_at_the_critical_angle() {
    let settings = testkit::settings(320, 180);
    let scene = load(&default_scene::<Tir>());
    let image = to_rgb8(&render(&Tir::default(), &scene, settings), false);
    let row = settings.height / 2;
    // The centre of pixel x is at x + 0.5; the edge at `across` from the middle, in pixels.
    let vfov = (scene.camera.vfov as f64).to_radians();
    let half_height = (vfov / 2.0).tan();
    let half_width = half_height * settings.width as f64 / settings.height as f64;
    let down = (2.0 * (row as f64 + 0.5) / settings.height as f64 - 1.0) * half_height;
    let radius = (water_critical_angle().tan().powi(2) - down * down).sqrt();
    let across = radius / half_width * settings.width as f64 / 2.0;
    let middle = settings.width as f64 / 2.0;
    let is_sky = |x: u32| image.get_pixel(x, row).0[2] == 255;
    let centre = settings.width / 2;
    assert!(is_sky(centre), "the middle of the picture shows the sky");
    let last_sky_right = (centre..settings.width)
        .take_while(|&x| is_sky(x))
        .last()
        .unwrap();
    let first_sky_left = (0..=centre)
        .rev()
        .take_while(|&x| is_sky(x))
        .last()
        .unwrap();
    // Beyond the edge: floor for several pixels, not a stray pixel of it.
    for step in 1..=4 {
        assert!(!is_sky(last_sky_right + step) && !is_sky(first_sky_left - step));
    }
    let right_edge = (last_sky_right + 1) as f64;
    let left_edge = first_sky_left as f64;
    let (expected_right, expected_left) = (middle + across, middle - across);
    assert!(
        (right_edge - expected_right).abs() <= 2.0 && (left_edge - expected_left).abs() <= 2.0,
        "window from {left_edge} to {right_edge}, expected {expected_left:.1} to \
         {expected_right:.1}"
    );
}

/// A water ball (radius 3) around a smaller ball (radius 1) of `inner`, both centred on the
/// origin: a ray that leaves the inner ball meets the water's surface at most asin(1/3) =
/// 19.5° from its normal, where it always refracts, so every total internal reflection counted
/// happens at the inner ball.
fn ball_in_water(inner_ior: &str) -> Scene {
    scene_from(&format!(
        r#"
[camera]
position = [0.0, 0.0, 10.0]
look_at  = [0.0, 0.0, 0.0]
vfov     = 30.0

[[sphere]]
center   = [0.0, 0.0, 0.0]
radius   = 3.0
material = "water"

[[sphere]]
center   = [0.0, 0.0, 0.0]
radius   = 1.0
material = "inner"

[materials.water]
kind = "dielectric"
ior  = "water"

[materials.inner]
kind = "dielectric"
ior  = {inner_ior}
"#
    ))
}

/// How many total internal reflections a ray from `origin` along +z makes, with `--tir off`
/// (so a ray that cannot refract ends there). It starts in the media that contain `origin`,
/// as a camera ray does.
fn tir_events_along_z(scene: &Scene, origin: Vec3) -> u64 {
    let ray = Ray::camera(origin, Vec3::Z).into_media(scene.media_at(origin));
    let mut stats = RayStats::default();
    let radiance = tir_off().trace(scene, &ray, &mut stats);
    assert!(radiance.is_finite());
    stats.total_internal_reflections
}

/// The point a ray along +z starts from to meet the unit sphere at the origin `degrees` from
/// its normal: its distance from the z axis is sin θ (inside the sphere, at z = 0; outside, at
/// z = −2.5, in the water).
fn offset_by(degrees: f64, z: f32) -> Vec3 {
    Vec3::new(degrees.to_radians().sin() as f32, 0.0, z)
}

/// An air bubble in water: from the water (1.333) into air (1) the critical angle is
/// asin(1/1.333) = 48.6°, so a ray meeting it at 45° enters and one at 52° is reflected.
/// With n1 and n2 the other way round, or both 1, neither would be.
#[test]
fn an_air_bubble_in_water_reflects_beyond_48_6_degrees() {
    let scene = ball_in_water("\"vacuum\"");
    assert_eq!(tir_events_along_z(&scene, offset_by(45.0, -2.5)), 0);
    assert_eq!(tir_events_along_z(&scene, offset_by(52.0, -2.5)), 1);
    // The close-up scene's bubble shows it too.
    let bubble = load(&common::lesson::scenes_dir().join("lesson04_bubble.toml"));
    let frame = render(&tir_off(), &bubble, SMALL);
    assert!(
        frame.stats.total_internal_reflections > 500,
        "{:?}",
        frame.stats
    );
}

/// A glass ball (1.52) in water (1.333): no ray from the water, even a grazing one, is ever
/// totally reflected (entering, n1 < n2; leaving, the inside angle is the refraction angle,
/// below the critical angle). From inside the glass the critical angle into the water is
/// asin(1.333/1.52) = 61.3°, not the 41.1° of glass into vacuum: a ray at 50° leaves, one at
/// 65° is reflected.
#[test]
fn a_glass_ball_in_water_has_the_critical_angle_of_glass_into_water() {
    let scene = ball_in_water("\"glass\"");
    for degrees in [0.0, 30.0, 60.0, 80.0, 89.0, 89.9] {
        assert_eq!(
            tir_events_along_z(&scene, offset_by(degrees, -2.5)),
            0,
            "{degrees}°"
        );
    }
    assert_eq!(tir_events_along_z(&scene, offset_by(50.0, 0.0)), 0);
    assert!(tir_events_along_z(&scene, offset_by(65.0, 0.0)) >= 1);
    let glass_into_water = (1.333f64 / 1.52).asin().to_degrees();
    assert!((glass_into_water - 61.3).abs() < 0.05, "{glass_into_water}");
}

/// "n1-name (n1) -> n2-name (n2): critical angle X degrees" taken apart.
fn parse_critical_angle(line: &str) -> (String, f64, String, f64, f64) {
    let (pair, angle) = line.split_once(": critical angle ").unwrap();
    let angle: f64 = angle.strip_suffix(" degrees").unwrap().parse().unwrap();
    let (dense, thin) = pair.split_once(" -> ").unwrap();
    let medium = |text: &str| {
        let (name, ior) = text.split_once(" (").unwrap();
        (name.to_string(), ior.trim_end_matches(')').parse().unwrap())
    };
    let ((dense, n1), (thin, n2)) = (medium(dense), medium(thin));
    (dense, n1, thin, n2, angle)
}

#[test]
fn the_default_scene_lists_water_into_vacuum_only() {
    let scene = load(&default_scene::<Tir>());
    let lines = critical_angles(&scene);
    assert_eq!(lines.len(), 1, "{lines:?}");
    let (dense, n1, thin, n2, angle) = parse_critical_angle(&lines[0]);
    assert_eq!(
        (dense.as_str(), n1, thin.as_str(), n2),
        ("water", 1.333, "vacuum", 1.0)
    );
    assert!(
        (angle - water_critical_angle().to_degrees()).abs() < 0.05,
        "{angle}"
    );
    assert_eq!(angle, 48.6);
}

/// Glass, water and diamond (and vacuum around them) make six pairs, each listed once, denser
/// first, with asin(n2/n1); the thin-walled soap film bends nothing and is left out.
#[test]
fn every_pair_of_media_gets_its_critical_angle() {
    let scene = scene_from(
        r#"
[camera]
position = [0.0, 0.0, 10.0]
look_at  = [0.0, 0.0, 0.0]
vfov     = 30.0

[[sphere]]
center   = [-3.0, 0.0, 0.0]
radius   = 1.0
material = "glass"

[[sphere]]
center   = [0.0, 0.0, 0.0]
radius   = 1.0
material = "water"

[[sphere]]
center   = [3.0, 0.0, 0.0]
radius   = 1.0
material = "diamond"

[[sphere]]
center   = [0.0, 3.0, 0.0]
radius   = 1.0
material = "soap"

[materials.glass]
kind = "dielectric"
ior  = "glass"

[materials.water]
kind = "dielectric"
ior  = 1.333

[materials.diamond]
kind = "dielectric"
ior  = "diamond"

[materials.soap]
kind        = "dielectric"
ior         = 1.4
thin_walled = true
"#,
    );
    let lines = critical_angles(&scene);
    let indices = [
        ("diamond", 2.42),
        ("glass", 1.52),
        ("water", 1.333),
        ("vacuum", 1.0),
    ];
    let mut expected = Vec::new();
    for (i, &(dense, n1)) in indices.iter().enumerate() {
        for &(thin, n2) in &indices[i + 1..] {
            expected.push((dense, n1, thin, n2));
        }
    }
    assert_eq!(lines.len(), expected.len(), "{lines:?}");
    for (line, (dense, n1, thin, n2)) in lines.iter().zip(expected) {
        let parsed = parse_critical_angle(line);
        assert_eq!(
            (parsed.0.as_str(), parsed.1, parsed.2.as_str(), parsed.3),
            (dense, n1, thin, n2),
            "{line}"
        );
        let asin = (n2 / n1).asin().to_degrees();
        assert!(
            (parsed.4 - asin).abs() <= 0.05,
            "{line}: asin gives {asin:.2}"
        );
    }
}

/// Looking up at the water surface from below, 70° from its normal, through a 4° field of
/// view: every camera ray is beyond the critical angle and reflected once, down into empty
/// water, so `--stats` must report one TIR event per pixel.
#[test]
fn stats_report_one_tir_event_per_pixel_beyond_the_critical_angle() {
    let scene = scene_from(
        r#"
[camera]
position = [0.0, -1.0, 0.0]
look_at  = [2.747477, 0.0, 0.0]
vfov     = 4.0

[[plane]]
point    = [0.0, 0.0, 0.0]
normal   = [0.0, 1.0, 0.0]
material = "water"

[materials.water]
kind = "dielectric"
ior  = "water"
"#,
    );
    let settings = testkit::settings(16, 9);
    let renderer = Renderer::new(None).unwrap();
    for lesson in [Tir::default(), tir_off()] {
        let frame = render_lesson(&lesson, &scene, settings, &renderer);
        let report = StatsReport::new(
            &lesson,
            &frame,
            Path::new("under_the_surface.toml"),
            &renderer,
        );
        let json: serde_json::Value = serde_json::to_value(&report).unwrap();
        assert_eq!(json["tir_events"], 16 * 9, "{json}");
    }
}

fn snapshot(name: &str, lesson: &Tir, scene: &Path) {
    testkit::snapshot(name, lesson, &load(scene));
}

#[test]
fn snapshot_lesson04_tir() {
    snapshot("lesson04_tir", &Tir::default(), &default_scene::<Tir>());
}

#[test]
fn snapshot_lesson04_tir_off() {
    snapshot("lesson04_tir_off", &tir_off(), &default_scene::<Tir>());
}

#[test]
fn snapshot_lesson04_bubble() {
    let scene = common::lesson::scenes_dir().join("lesson04_bubble.toml");
    snapshot("lesson04_bubble", &Tir::default(), &scene);
}

/// Lesson 04 with `--tir off` ends a totally reflected ray in black, as lesson 03 does: with
/// every switch it carries over from lesson 03 set otherwise too, on scenes with tinted glass
/// and mirrors, thin walls and a bubble, the two render the same pixels.
#[test]
fn with_tir_off_every_switch_renders_as_in_lesson_03() {
    use common::cli::parse;
    use common::lesson::scenes_dir;
    use lesson03_snell::Switches as Snell;
    let settings = testkit::settings(80, 45);
    let renderer = Renderer::new(None).unwrap();
    let switches: [&[&str]; 6] = [
        &[],
        &["--refraction-offset", "incident"],
        &["--refraction-offset", "none"],
        &["--thin-walled"],
        &["--reflections", "off"],
        &["--ior", "water"],
    ];
    for scene_file in [
        "lesson03_snell.toml",
        "lesson04_bubble.toml",
        "lesson04_tir.toml",
        "tinted.toml",
    ] {
        let scene = common::cli::load_scene(&scenes_dir().join(scene_file)).unwrap();
        for args in switches {
            let three = parse::<Snell, _, _>(["lesson03_snell"].iter().chain(args)).unwrap();
            let four = ["lesson04_tir", "--tir", "off"];
            let four = parse::<Tir, _, _>(four.iter().chain(args)).unwrap();
            let before = render_lesson(&three.lesson, &scene, settings, &renderer);
            let after = render_lesson(&four.lesson, &scene, settings, &renderer);
            assert!(before.pixels == after.pixels, "{scene_file} with {args:?}");
        }
    }
}

/// A scene of 6,000 dielectric materials, each its own index, of which the first `used` make
/// spheres: only the media objects are made of are listed, and at most 28 pairs of them.
#[test]
fn only_the_media_objects_use_are_listed_and_never_more_than_28_pairs() {
    let scene_of = |used: usize| {
        let mut source =
            String::from("[camera]\nposition = [0, 0, 10]\nlook_at = [0, 0, 0]\nvfov = 30\n");
        for i in 0..used {
            source +=
                &format!("[[sphere]]\ncenter = [{i}, 0, 0]\nradius = 0.1\nmaterial = \"m{i}\"\n");
        }
        // A matte floor, and a plane that is the one object made of the last medium.
        source += "[[plane]]\npoint = [0, -1, 0]\nnormal = [0, 1, 0]\nmaterial = \"floor\"\n\
                   [[plane]]\npoint = [0, -9, 0]\nnormal = [0, 1, 0]\nmaterial = \"m5999\"\n\
                   [materials.floor]\nkind = \"diffuse\"\ncolor = [0.5, 0.5, 0.5]\n";
        for i in 0..6000 {
            source += &format!(
                "[materials.m{i}]\nkind = \"dielectric\"\nior = {}\n",
                1.1 + i as f64 * 1e-4
            );
        }
        scene_from(&source)
    };
    let start = std::time::Instant::now();
    // m0 (a sphere) and m5999 (a plane, 1.6999), and vacuum: three pairs.
    let one = critical_angles(&scene_of(1));
    assert_eq!(one.len(), 3, "{one:?}");
    assert!(one[0].starts_with("m5999 (1.6999) -> m0 (1.1)"), "{one:?}");
    assert!(
        one[2].starts_with("m0 (1.1) -> vacuum (1): critical angle 65.4"),
        "{one:?}"
    );
    // Seven spheres' media, the plane's and vacuum: 36 pairs, 28 listed and the rest counted.
    let seven = critical_angles(&scene_of(7));
    assert_eq!(seven.len(), 29, "{seven:?}");
    assert_eq!(
        seven[28],
        "... and 8 more pairs of media (the list stops at 28)"
    );
    assert!(
        seven[0].starts_with("m5999 (1.6999) -> m6 (1.1006)"),
        "{seven:?}"
    );
    // 3,001 dielectrics (3,000 spheres and the plane) and vacuum.
    let many = critical_angles(&scene_of(3000));
    assert_eq!(many.len(), 29);
    assert!(
        many[28].starts_with("... and 4504473 more pairs"),
        "{}",
        many[28]
    );
    assert!(
        start.elapsed() < std::time::Duration::from_secs(20),
        "took {:?}",
        start.elapsed()
    );
}

/// Of equal priorities a ray in the ball enters the water at its surface, inside the ball,
/// and meets glass against water there: a surface that is not there, which reflects totally
/// beyond 61.3° (a bright band across the ball). With the ball's priority higher the surface
/// inside it is no interface: total reflections fall a hundredfold (the few left are at real
/// interfaces).
#[test]
fn a_ball_floating_half_in_water_has_no_phantom_surface_inside() {
    let settings = testkit::settings(480, 270);
    let tir = |priority| {
        let scene = testkit::ball_half_in_water(Some(("\"glass\"", priority)));
        let frame = render(&Tir::default(), &scene, settings);
        frame.stats.total_internal_reflections
    };
    let (phantom, by_priority) = (tir(0), tir(1));
    assert!(phantom > 5000, "{phantom}");
    assert!(
        by_priority * 100 < phantom,
        "{by_priority} against {phantom}"
    );
}

/// `--scale` and `--intersection` reach the scene the tracer sees, alone and together.
#[test]
fn the_scene_is_prepared_at_the_scale_and_intersection_asked() {
    testkit::assert_prepares_scale_and_intersection::<Tir>();
}
