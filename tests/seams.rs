//! The seams every lesson stands on, tested through the lessons: exact ray counts by kind and
//! by depth on a scene small enough to count by hand, shadow rays that stop at their light,
//! keys that do not collide, and materials a lesson does not teach yet.

use common::Vec3;
use common::cli::StatsReport;
use common::lesson::{Lesson, render_lesson};
use common::render::{RenderSettings, Renderer};
use common::scene::Scene;
use common::switch::{KeyBinding, SwitchSet};
use common::window::COMMON_KEYS;
use lesson01_mirror::Switches as Mirror;
use lesson02_epsilon::Switches as Epsilon;
use lesson03_snell::Switches as Snell;
use lesson04_tir::Switches as Tir;
use lesson05_fresnel::Switches as Fresnel;
use lesson06_ray_depth::Switches as Depth;

/// A camera between two facing planes: a mirror in front of it (z = -5) and a white diffuse
/// wall behind it (z = +5), one light between them and one behind the mirror.
///
/// Every camera ray (depth 0) meets the mirror; its reflection (depth 1) meets the wall; there
/// two shadow rays leave (depth 2): one reaches the light at z = 2, the other is stopped by the
/// mirror on its way to the light at z = -10. Nothing else is cast, so a `W × H` image casts
/// exactly `W·H` camera, `W·H` reflected and `2·W·H` shadow rays.
const COUNTABLE: &str = r#"
    ambient = [0.0, 0.0, 0.0]
    [camera]
    position = [0.0, 0.0, 0.0]
    look_at  = [0.0, 0.0, -1.0]
    vfov     = 20.0
    [[light]]
    position  = [0.0, 0.0, 2.0]
    intensity = [0.5, 0.5, 0.5]
    [[light]]
    position  = [0.0, 0.0, -10.0]
    intensity = [1.0, 1.0, 1.0]
    [[plane]]
    point    = [0.0, 0.0, -5.0]
    normal   = [0.0, 0.0, 1.0]
    material = "mirror"
    [[plane]]
    point    = [0.0, 0.0, 5.0]
    normal   = [0.0, 0.0, -1.0]
    material = "wall"
    [materials.mirror]
    kind      = "mirror"
    intensity = 0.5
    [materials.wall]
    kind  = "diffuse"
    color = [0.8, 0.8, 0.8]
"#;

#[test]
fn ray_counts_by_kind_and_depth_are_exact_on_a_scene_counted_by_hand() {
    let scene = Scene::from_toml(COUNTABLE, "countable.toml").unwrap();
    for (width, height, spp, threads) in [(1, 1, 1, 1), (4, 3, 1, 2), (5, 7, 3, 3)] {
        let settings = RenderSettings { width, height, spp };
        let renderer = Renderer::new(Some(threads)).unwrap();
        let frame = render_lesson(&Epsilon::default(), &scene, settings, &renderer);
        let n = (width * height * spp) as u64;
        let s = frame.stats;
        assert_eq!(
            (s.camera, s.reflection, s.refraction, s.shadow),
            (n, n, 0, 2 * n),
            "{width}x{height}, {spp} spp, {threads} threads"
        );
        assert_eq!(s.total(), 4 * n);
        // A shadow ray counts one deeper than the ray whose hit it leaves.
        assert_eq!(s.depths(), [n, n, 2 * n]);
        assert_eq!(s.self_hits, 0);
        assert_eq!(frame.acne_pixels(), 0);

        let report = StatsReport::new(
            &Epsilon::default(),
            &frame,
            std::path::Path::new("countable.toml"),
            &renderer,
        );
        let json = serde_json::to_value(&report).unwrap();
        assert_eq!(json["rays"]["camera"], n);
        assert_eq!(json["rays"]["reflection"], n);
        assert_eq!(json["rays"]["refraction"], 0);
        assert_eq!(json["rays"]["shadow"], 2 * n);
        assert_eq!(json["rays"]["total"], 4 * n);
        assert_eq!(json["rays_by_depth"], serde_json::json!([n, n, 2 * n]));
    }
}

/// The same scene, by value: only the light in front of the wall lights it, the one behind the
/// mirror is blocked. Lambert: albedo × intensity × cos, seen through the mirror's 0.5.
#[test]
fn a_blocked_light_adds_nothing_and_an_open_one_adds_lambert() {
    let scene = Scene::from_toml(COUNTABLE, "countable.toml").unwrap();
    let settings = testkit::settings(1, 1);
    let frame = render_lesson(
        &Epsilon::default(),
        &scene,
        settings,
        &Renderer::new(Some(1)).unwrap(),
    );
    // The centre ray meets the wall head-on at (0, 0, 5): the open light is straight ahead.
    let expected = 0.5 * 0.8 * 0.5;
    let pixel = frame.pixels[0];
    assert!(
        (pixel - Vec3::splat(expected)).abs().max_element() < 1e-6,
        "{pixel}"
    );
}

/// An object beyond the light, on the line from the surface through the light, casts no
/// shadow: a shadow ray asks about the segment up to the light only.
#[test]
fn an_occluder_beyond_the_light_casts_no_shadow() {
    let scene_with = |sphere_z: f32| {
        let source = format!(
            r#"
            ambient = [0.0, 0.0, 0.0]
            [camera]
            position = [0.0, 1.0, 0.0]
            look_at  = [0.0, 0.0, 0.0]
            up       = [0.0, 0.0, -1.0]
            vfov     = 10.0
            [[light]]
            position  = [0.0, 2.0, 0.0]
            intensity = [1.0, 1.0, 1.0]
            [[sphere]]
            center   = [0.0, {sphere_z}, 0.0]
            radius   = 0.3
            material = "white"
            [[plane]]
            point    = [0.0, 0.0, 0.0]
            normal   = [0.0, 1.0, 0.0]
            material = "white"
            [materials.white]
            kind  = "diffuse"
            color = [1.0, 1.0, 1.0]
        "#
        );
        Scene::from_toml(&source, "beyond.toml").unwrap()
    };
    let settings = testkit::settings(1, 1);
    let renderer = Renderer::new(Some(1)).unwrap();
    // The camera at y = 1 looks down at the floor; the light is above it at y = 2.
    // A sphere at y = 4 is beyond the light: the floor under the camera is lit.
    let beyond = render_lesson(&Epsilon::default(), &scene_with(4.0), settings, &renderer);
    assert_eq!(beyond.stats.shadow, 1);
    assert!(
        (beyond.pixels[0] - Vec3::ONE).abs().max_element() < 1e-6,
        "{}",
        beyond.pixels[0]
    );
    // Between the camera and the light (y = 1.5), it shadows the floor.
    let between = render_lesson(&Epsilon::default(), &scene_with(1.5), settings, &renderer);
    assert_eq!(between.pixels[0], Vec3::ZERO);
}

fn assert_keys_are_distinct(lesson: &str, keys: &[KeyBinding]) {
    for (i, binding) in keys.iter().enumerate() {
        for other in &keys[i + 1..] {
            assert_ne!(
                binding.key, other.key,
                "{lesson}: {} and {} share a key",
                binding.action, other.action
            );
        }
        for common in COMMON_KEYS {
            assert_ne!(
                binding.key, common.key,
                "{lesson}: key {} ({}) is also the window's {}",
                binding.label, binding.action, common.action
            );
        }
    }
}

/// Every lesson's keys are distinct from each other and from the keys every window has.
#[test]
fn no_lesson_key_collides_with_another_key() {
    assert_keys_are_distinct(Mirror::NAME, &Mirror::keys());
    assert_keys_are_distinct(Epsilon::NAME, &Epsilon::keys());
    assert_keys_are_distinct(Snell::NAME, &Snell::keys());
    assert_keys_are_distinct(Tir::NAME, &Tir::keys());
    assert_keys_are_distinct(Fresnel::NAME, &Fresnel::keys());
    assert_keys_are_distinct(Depth::NAME, &Depth::keys());
    assert!(Epsilon::keys().len() >= 4);
}

#[test]
fn collisions_are_caught() {
    let taken = vec![COMMON_KEYS[0].clone()];
    let result = std::panic::catch_unwind(|| assert_keys_are_distinct("test", &taken));
    assert!(
        result.is_err(),
        "a lesson key equal to a common key must fail"
    );
    let twice = vec![Mirror::keys()[0].clone(), Mirror::keys()[0].clone()];
    let result = std::panic::catch_unwind(|| assert_keys_are_distinct("test", &twice));
    assert!(result.is_err(), "two switches on one key must fail");
}

/// A lesson's switches as the window shows them, derived from their one declaration.
#[test]
fn lessons_describe_their_switches_from_the_declaration() {
    assert_eq!(Mirror::default().describe(), "reflections on");
    assert_eq!(
        Epsilon::default().describe(),
        "reflections on, epsilon 0.001, offset fixed, scale 1, intersection stable"
    );
    let mut lesson = Epsilon::default();
    assert!(lesson.press(common::switch::Key::S, false));
    assert!(lesson.press(common::switch::Key::O, false));
    assert!(lesson.press(common::switch::Key::E, true));
    assert!(lesson.press(common::switch::Key::I, false));
    assert!(lesson.press(common::switch::Key::R, false));
    assert_eq!(
        lesson.describe(),
        "reflections off, epsilon 1e-4, offset scaled, scale 10, intersection textbook"
    );
    assert!(!lesson.press(common::switch::Key::Q, false));
}

/// A fresh, empty folder for one test's files.
fn scratch(test: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("workbook-seams-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const ENVMAP_SCENE: &str = r#"
[camera]
position = [0.0, 0.0, 0.0]
look_at  = [0.0, 0.0, -1.0]
vfov     = 40.0
[background]
kind      = "envmap"
path      = "maps/sky.png"
intensity = 2.0
"#;

/// An environment map's path is relative to the scene file, its PNG texels are decoded from
/// sRGB, and a scaled copy of the scene shares the image instead of copying it.
#[test]
fn an_environment_map_loads_relative_to_its_scene_and_is_shared() {
    let dir = scratch("envmap");
    std::fs::create_dir_all(dir.join("maps")).unwrap();
    // 2 x 1 texels: the left one (around +X) black, the right one (around -X) white.
    let image = image::RgbImage::from_fn(2, 1, |x, _| image::Rgb([255 * x as u8; 3]));
    image.save(dir.join("maps/sky.png")).unwrap();
    let scene_path = dir.join("scene.toml");
    std::fs::write(&scene_path, ENVMAP_SCENE).unwrap();

    // Loaded from another working folder: the path must still resolve next to the scene.
    let scene = Scene::load(&scene_path).unwrap();
    let towards_x = scene.background.radiance(Vec3::X);
    let towards_minus_x = scene.background.radiance(-Vec3::X);
    assert!(towards_x.abs().max_element() < 1e-6, "{towards_x}");
    assert!(
        (towards_minus_x - Vec3::splat(2.0)).abs().max_element() < 1e-6,
        "{towards_minus_x}"
    );

    let scaled = common::lab::scaled(&scene, 1.0e3);
    match (&scene.background, &scaled.background) {
        (
            common::scene::Background::Environment { map: a, .. },
            common::scene::Background::Environment { map: b, .. },
        ) => assert!(std::sync::Arc::ptr_eq(a, b), "the image was copied"),
        other => panic!("not an environment map: {other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A missing, unreadable or malformed image is a scene error at the `path` field, exit 2.
#[test]
fn a_bad_environment_map_is_a_scene_error_at_its_path() {
    let dir = scratch("envmap-bad");
    std::fs::create_dir_all(dir.join("maps")).unwrap();
    std::fs::write(dir.join("maps/sky.png"), b"not a png at all").unwrap();
    let scene_path = dir.join("scene.toml");
    for (case, setup) in [
        ("missing", None),
        ("malformed", Some("maps/sky.png")),
        ("folder", Some("maps")),
    ] {
        let source = match setup {
            None => ENVMAP_SCENE.replace("maps/sky.png", "maps/none.png"),
            Some(path) => ENVMAP_SCENE.replace("maps/sky.png", path),
        };
        std::fs::write(&scene_path, source).unwrap();
        let err = common::cli::load_scene(&scene_path).unwrap_err();
        let message = format!("{err:#}");
        assert_eq!(common::cli::exit_code(&err), 2, "{case}: {message}");
        assert!(message.contains("scene.toml:8:13"), "{case}: {message}");
        assert!(message.contains("background: path"), "{case}: {message}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A material kind a lesson does not teach yet renders flat magenta instead of failing.
#[test]
fn a_material_a_lesson_does_not_teach_is_flat_magenta() {
    let material = common::material::Material::Mirror(common::material::Mirror {
        tint: Vec3::ONE,
        intensity: 1.0,
    });
    let drawn = common::lesson::not_taught_yet::<Mirror>(&material);
    assert_eq!(drawn, Vec3::new(1.0, 0.0, 1.0));
}

/// Any scene renders in any lesson: lesson 01 draws lesson 03's glass flat magenta.
#[test]
fn an_earlier_lesson_draws_a_later_lessons_glass_magenta() {
    let path = common::lesson::scenes_dir().join("lesson03_snell.toml");
    let scene = common::cli::load_scene(&path).unwrap();
    let settings = testkit::settings(64, 36);
    let frame = render_lesson(
        &Mirror::default(),
        &scene,
        settings,
        &Renderer::new(None).unwrap(),
    );
    let magenta = frame
        .pixels
        .iter()
        .filter(|&&p| p == common::lesson::UNTAUGHT_COLOR)
        .count();
    // The two glass balls cover a good part of the picture, and nothing else is magenta.
    assert!(magenta > 150, "{magenta} magenta pixels");
    assert!(magenta < 64 * 36 / 2, "{magenta} magenta pixels");
    assert_eq!(
        frame.stats.refraction, 0,
        "lesson 01 casts no refracted ray"
    );
}

/// `common`'s files use only the files above them in the README's bottom-up list, so that no
/// circle of dependencies comes back: each file's `crate::...` paths (its tests' included)
/// name modules listed before it.
#[test]
fn common_uses_its_modules_bottom_up_as_the_readme_lists_them() {
    let root = common::lesson::workspace_dir();
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let order: Vec<String> = readme
        .lines()
        .skip_while(|line| !line.starts_with("common/ "))
        .take_while(|line| !line.starts_with("lessons/"))
        .filter_map(|line| line.trim_start().strip_prefix("src/"))
        .filter_map(|rest| rest.split_whitespace().next())
        .map(|name| {
            name.trim_end_matches(".rs")
                .trim_end_matches('/')
                .to_string()
        })
        .collect();
    let mut files: Vec<(String, std::path::PathBuf)> = Vec::new();
    for entry in std::fs::read_dir(root.join("common/src")).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            for inner in std::fs::read_dir(&path).unwrap() {
                files.push((name.clone(), inner.unwrap().path()));
            }
        } else if name != "lib" {
            files.push((name, path));
        }
    }
    let listed: std::collections::HashSet<&str> = order.iter().map(String::as_str).collect();
    for (module, _) in &files {
        assert!(
            listed.contains(module.as_str()),
            "{module} is not in the README's list"
        );
    }
    let rank = |module: &str| order.iter().position(|m| m == module);
    for (module, path) in &files {
        let source = std::fs::read_to_string(path).unwrap();
        for line in source.lines() {
            let code = line.split("//").next().unwrap_or_default();
            for (at, _) in code.match_indices("crate::") {
                if code[..at].ends_with('$') {
                    continue; // `$crate::` in a macro: the caller's crate
                }
                let used: String = code[at + 7..]
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                    .collect();
                // The macros live at the crate's root; their modules are these.
                let used = match used.as_str() {
                    "note" => "console".to_string(),
                    "switches" => "switch".to_string(),
                    _ => used,
                };
                let (mine, theirs) = (rank(module), rank(&used));
                assert!(
                    theirs.is_some() && theirs <= mine,
                    "{}: `{}` uses {used}, listed after {module} (or not at all)",
                    path.display(),
                    line.trim()
                );
            }
        }
    }
}

/// Each lesson text says how long its `src/lib.rs` is; the number is kept true.
#[test]
fn each_lesson_text_gives_its_tracer_s_length() {
    let mut lessons = 0;
    for dir in lesson_dirs() {
        let lines = std::fs::read_to_string(dir.join("src/lib.rs"))
            .unwrap()
            .lines()
            .count();
        let text = std::fs::read_to_string(dir.join("README.md")).unwrap();
        let said = format!("The lesson is `src/lib.rs` ({lines} lines)");
        assert!(text.contains(&said), "{}: expected {said:?}", dir.display());
        lessons += 1;
    }
    assert_eq!(lessons, 6);
}

/// The lessons' folders, `lessons/lessonNN_*`, in order (the tools beside them, such as
/// `lessons/stagediff/`, are no lessons).
fn lesson_dirs() -> Vec<std::path::PathBuf> {
    let root = common::lesson::workspace_dir();
    let mut dirs: Vec<_> = std::fs::read_dir(root.join("lessons"))
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.is_dir())
        .filter(|path| {
            path.file_name()
                .and_then(|name| name.to_str())
                .is_some_and(is_lesson_name)
        })
        .collect();
    dirs.sort();
    assert_eq!(dirs.len(), 6, "{dirs:?}");
    dirs
}

/// True for a lesson's package name: `lesson`, two digits, `_` and a word (`lesson03_snell`).
fn is_lesson_name(name: &str) -> bool {
    name.strip_prefix("lesson").is_some_and(|rest| {
        let bytes = rest.as_bytes();
        bytes.len() > 3 && bytes[..2].iter().all(u8::is_ascii_digit) && bytes[2] == b'_'
    })
}

#[test]
fn only_lesson_folders_count_as_lessons() {
    for lesson in ["lesson01_mirror", "lesson06_ray_depth", "lesson10_x"] {
        assert!(is_lesson_name(lesson), "{lesson}");
    }
    for other in [
        "stagediff",
        "lesson",
        "lesson03",
        "lesson03_",
        "lesson3_snell",
        "lessonab_x",
        "pictures.sh",
    ] {
        assert!(!is_lesson_name(other), "{other}");
    }
    let names: Vec<String> = lesson_dirs()
        .iter()
        .map(|dir| dir.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names[0], "lesson01_mirror");
    assert_eq!(names[5], "lesson06_ray_depth");
}

/// Every picture in a lesson's `images/` is shown by its text (or the top README), every
/// picture a text shows is there, and `lessons/pictures.sh` makes each one, so that none is
/// left over from an earlier version of the lesson and all can be remade when it changes.
#[test]
fn every_picture_is_shown_and_can_be_remade() {
    let root = common::lesson::workspace_dir();
    let script = std::fs::read_to_string(root.join("lessons/pictures.sh")).unwrap();
    let top = std::fs::read_to_string(root.join("README.md")).unwrap();
    for dir in lesson_dirs() {
        let lesson = dir.file_name().unwrap().to_str().unwrap().to_string();
        let text = std::fs::read_to_string(dir.join("README.md")).unwrap();
        let mut pictures: Vec<String> = std::fs::read_dir(dir.join("images"))
            .unwrap()
            .map(|entry| entry.unwrap().file_name().into_string().unwrap())
            .collect();
        pictures.sort();
        for picture in &pictures {
            let shown = format!("(images/{picture})");
            let shown_on_top = format!("(lessons/{lesson}/images/{picture})");
            assert!(
                text.contains(&shown) || top.contains(&shown_on_top),
                "{lesson}/images/{picture} is shown by no text"
            );
            let name = picture.trim_end_matches(".png");
            let made = script.contains(&format!("render {name} {lesson}"))
                || script.lines().any(|line| {
                    line.contains(&format!("tiles {lesson} "))
                        && line.ends_with(&format!(" {name} \\"))
                })
                || script.contains(&format!("lessons/{lesson}/images/{picture}"))
                || name.rsplit_once('_').is_some_and(|(stem, _)| {
                    script.contains(&format!("--chart --out lessons/{lesson}/images/{stem}.png"))
                });
            assert!(
                made,
                "lessons/pictures.sh does not make {lesson}/images/{picture}"
            );
        }
        for (at, _) in text.match_indices("](images/") {
            let rest = &text[at + "](images/".len()..];
            let picture = &rest[..rest.find(')').unwrap()];
            assert!(
                pictures.iter().any(|p| p == picture),
                "{lesson}/README.md shows images/{picture}, which is not there"
            );
        }
    }
}
