//! The shared command line: flags, output files, `--stats`, exit codes.

use std::path::{Path, PathBuf};

use common::cli::{StatsReport, command, exit_code, parse, run};
use common::lesson::{default_scene, render_lesson};
use common::render::{RenderSettings, Renderer};
use common::switch::SwitchSet;
use lesson01_mirror::Switches as Mirror;
use lesson02_epsilon::{Offset, Switches as Epsilon};

use testkit::{cli, files_in, scratch};

#[test]
fn out_writes_a_png_of_the_requested_size_and_nothing_else() {
    let dir = scratch("png");
    let out = dir.join("shot.png");
    let out_arg = out.to_str().unwrap();
    run(cli::<Mirror>(&[
        "--width", "64", "--height", "36", "--out", out_arg,
    ]))
    .unwrap();
    let image = image::open(&out).unwrap();
    assert_eq!((image.width(), image.height()), (64, 36));
    assert_eq!(files_in(&dir), ["shot.png"], "no temporary file is left");
}

#[test]
fn exr_output_holds_the_linear_unclamped_radiance() {
    let dir = scratch("exr");
    let out = dir.join("shot.exr");
    let args = [
        "--width",
        "40",
        "--height",
        "20",
        "--out",
        out.to_str().unwrap(),
    ];
    run(cli::<Mirror>(&args)).unwrap();
    let exr = image::open(&out).unwrap().to_rgb32f();

    let scene = common::cli::load_scene(&default_scene::<Mirror>()).unwrap();
    let settings = testkit::settings(40, 20);
    let frame = render_lesson(
        &Mirror::default(),
        &scene,
        settings,
        &Renderer::new(None).unwrap(),
    );
    for (pixel, expected) in exr.pixels().zip(&frame.pixels) {
        assert_eq!(pixel.0, expected.to_array());
    }
}

#[test]
fn a_bad_scene_is_exit_code_2_and_leaves_no_file() {
    let dir = scratch("bad-scene");
    let scene = dir.join("broken.toml");
    std::fs::write(
        &scene,
        "[camera]\nposition = [0, 1, 5]\nlook_at = [0, 1, 0]\nvfov = 0\n",
    )
    .unwrap();
    let out = dir.join("never.png");
    let err = run(cli::<Mirror>(&[
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]))
    .unwrap_err();
    assert_eq!(exit_code(&err), 2);
    let message = format!("{err:#}");
    assert!(message.contains("broken.toml:4:8"), "{message}");
    assert!(message.contains("vfov must be in (0, 180)"), "{message}");
    assert_eq!(files_in(&dir), ["broken.toml"]);
}

#[test]
fn a_missing_scene_file_is_exit_code_2() {
    let err = run(cli::<Mirror>(&["--scene", "no/such.toml", "--no-window"])).unwrap_err();
    assert_eq!(exit_code(&err), 2);
    assert!(format!("{err:#}").contains("no/such.toml: cannot read the scene file"));
}

#[test]
fn an_unsupported_output_type_is_exit_code_2_and_writes_nothing() {
    let dir = scratch("jpg");
    let out = dir.join("shot.jpg");
    let err = run(cli::<Mirror>(&["--out", out.to_str().unwrap()])).unwrap_err();
    assert_eq!(exit_code(&err), 2);
    assert!(format!("{err:#}").contains(".png or .exr"));
    assert!(files_in(&dir).is_empty());
}

#[test]
fn an_output_path_that_can_never_be_written_is_exit_code_2() {
    let dir = scratch("unwritable");
    let blocker = dir.join("file");
    std::fs::write(&blocker, "not a folder").unwrap();
    let folder = dir.join("folder.png");
    std::fs::create_dir(&folder).unwrap();
    for (out, words) in [
        (blocker.join("shot.png"), "is a file, not a folder"),
        (folder.clone(), "it is a folder"),
        (dir.join("no-extension"), ".png or .exr"),
    ] {
        let args = [
            "--width",
            "8",
            "--height",
            "8",
            "--out",
            out.to_str().unwrap(),
        ];
        let err = run(cli::<Mirror>(&args)).unwrap_err();
        assert_eq!(exit_code(&err), 2, "{}", out.display());
        assert!(format!("{err:#}").contains(words), "{err:#}");
    }
    assert_eq!(files_in(&dir), ["file", "folder.png"]);
}

#[test]
fn failures_that_are_not_the_users_input_are_exit_code_1() {
    assert_eq!(exit_code(&anyhow::anyhow!("disk full")), 1);
    let wrapped = anyhow::Error::new(common::cli::BadInput("bad".into())).context("while X");
    assert_eq!(exit_code(&wrapped), 2, "bad input is found through context");
}

#[test]
fn every_kind_of_bad_scene_is_exit_code_2_with_no_output() {
    let dir = scratch("bad-scenes");
    let good = std::fs::read_to_string(default_scene::<Mirror>()).unwrap();
    let breakages = [
        ("radius   = 1.0", "radius   = -1.0", "radius"),
        (
            "material = \"chrome\"",
            "material = \"chrom\"",
            "unknown material",
        ),
        (
            "normal   = [0.0, 1.0, 0.0]",
            "normal   = [0.0, 0.0, 0.0]",
            "normal",
        ),
        ("vfov     = 40.0", "vfov     = 180.0", "vfov"),
        (
            "center   = [0.0, 1.0, 0.0]",
            "center   = [0.0, nan, 0.0]",
            "center",
        ),
        ("size = 1.0", "size = -1.0", "checker.size"),
        ("[camera]", "[camera", ":4:"),
        (
            "kind      = \"mirror\"",
            "kind      = \"glass\"",
            "unknown kind",
        ),
        (
            "center   = [0.0, 1.0, 0.0]",
            "centre   = [0.0, 1.0, 0.0]",
            "unknown field `centre`",
        ),
    ];
    for (i, (from, to, words)) in breakages.iter().enumerate() {
        assert!(good.contains(from), "{from}");
        let scene = dir.join(format!("bad{i}.toml"));
        std::fs::write(&scene, good.replacen(from, to, 1)).unwrap();
        let out = dir.join("never.png");
        let args = [
            "--scene",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ];
        let err = run(cli::<Mirror>(&args)).unwrap_err();
        let message = format!("{err:#}");
        assert_eq!(exit_code(&err), 2, "{message}");
        assert!(message.contains(&format!("bad{i}.toml:")), "{message}");
        assert!(message.contains(words), "{words:?} missing from {message}");
        assert!(!out.exists(), "{message}");
    }
}

#[test]
fn an_image_too_large_to_hold_is_exit_code_2() {
    let args = ["--width", "16384", "--height", "16384", "--no-window"];
    let err = run(cli::<Mirror>(&args)).unwrap_err();
    assert_eq!(exit_code(&err), 2);
    assert!(format!("{err:#}").contains("at most 67108864"), "{err:#}");
}

#[test]
fn flag_values_out_of_range_are_usage_errors_with_exit_code_2() {
    for args in [
        vec!["--width", "0"],
        vec!["--spp", "0"],
        vec!["--threads", "0"],
        vec!["--height", "tall"],
        vec!["--reflections", "maybe"],
        vec!["--no-such-flag"],
    ] {
        let mut argv = vec!["lesson01_mirror"];
        argv.extend(&args);
        let err = parse::<Mirror, _, _>(argv).unwrap_err();
        assert_eq!(err.exit_code(), 2, "{args:?}");
    }
    // Negative numbers reach the range check, which says what is expected.
    for (args, expected) in [
        (
            vec!["--epsilon", "-1"],
            "expected a number from 0 to 1e18, found \"-1\"",
        ),
        (vec!["--epsilon", "inf"], "expected a number from 0 to 1e18"),
        (vec!["--scale", "-1"], "expected a number from 1e-6 to 1e6"),
        (vec!["--scale", "0"], "expected a number from 1e-6 to 1e6"),
        (vec!["--offset", "big"], "fixed, scaled, ulps"),
    ] {
        let mut argv = vec!["lesson02_epsilon"];
        argv.extend(&args);
        let err = parse::<Epsilon, _, _>(argv).unwrap_err();
        assert_eq!(err.exit_code(), 2, "{args:?}");
        assert!(err.to_string().contains(expected), "{args:?}: {err}");
    }
}

/// `--json` shapes `--explain`'s output and nothing else: beside `--out`, `--stats` or
/// `--compare` without `--explain` it would be ignored, so it is refused.
#[test]
fn json_without_explain_is_refused() {
    for args in [
        vec!["--json", "--out", "x.png"],
        vec!["--json", "--stats"],
        vec!["--json", "--compare", "--reflections off"],
        vec!["--json"],
    ] {
        let mut argv = vec!["lesson01_mirror"];
        argv.extend(&args);
        let err = parse::<Mirror, _, _>(argv).unwrap_err();
        assert_eq!(err.exit_code(), 2, "{args:?}");
        assert!(err.to_string().contains("--explain"), "{args:?}: {err}");
    }
    let explained = parse::<Mirror, _, _>(["lesson01_mirror", "--json", "--explain", "1,2"]);
    assert!(explained.unwrap().common.json);
}

/// Nine balls of glass of radii 1.1 to 1.18 centred round the unit circle all hold the origin, but
/// none holds another's centre, the middle of two's overlap, or the camera: the loader's check
/// of how deeply media nest does not see it, and a ray through the middle forgets the
/// outermost of nine media. (Of radii all equal, a ray would meet the nine at one point and
/// enter only one.) That is counted, never silent: `--stats`' `forgotten_media`.
#[test]
fn a_nesting_the_loader_cannot_see_is_counted() {
    let mut text = String::from(
        "[camera]\nposition = [0, 0, 10]\nlook_at = [0, 0, 0]\nvfov = 30\n\n\
         [materials.glass]\nkind = \"dielectric\"\nior = 1.001\n",
    );
    for i in 0..9 {
        let angle = (i as f64 * 40.0).to_radians();
        text += &format!(
            "\n[[sphere]]\ncenter = [{}, {}, 0]\nradius = {}\nmaterial = \"glass\"\n",
            angle.cos(),
            angle.sin(),
            1.1 + 0.01 * i as f64
        );
    }
    let scene = common::scene::Scene::from_toml(&text, "ring.toml").expect("loads");
    // Deep enough to refract into all nine; glass of index 1.001 barely bends the rays that
    // go down through the middle.
    let lesson = lesson06_ray_depth::Switches {
        max_depth: 16,
        ..Default::default()
    };
    let renderer = Renderer::new(Some(2)).unwrap();
    let frame = render_lesson(&lesson, &scene, testkit::settings(32, 18), &renderer);
    assert!(
        frame.stats.forgotten_media > 0,
        "rays through the middle are inside nine balls"
    );
    let report = StatsReport::new(&lesson, &frame, Path::new("ring.toml"), &renderer);
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(json["forgotten_media"], frame.stats.forgotten_media);
    // One ball fewer: eight at most hold any point, and nothing is forgotten.
    let eight = text.rsplit_once("\n[[sphere]]").unwrap().0;
    let scene = common::scene::Scene::from_toml(eight, "ring.toml").expect("loads");
    let frame = render_lesson(&lesson, &scene, testkit::settings(32, 18), &renderer);
    assert_eq!(frame.stats.forgotten_media, 0);
}

#[test]
fn lesson_switches_parse() {
    let c = cli::<Epsilon>(&["--epsilon", "0", "--offset", "scaled", "--scale", "1e4"]);
    assert_eq!(c.lesson.epsilon, 0.0);
    assert_eq!(c.lesson.offset, Offset::Scaled);
    assert_eq!(c.lesson.scale, 1.0e4);
    let c = cli::<Mirror>(&["--reflections", "off", "--spp", "4", "--threads", "1"]);
    assert!(!c.lesson.reflections.is_on());
    assert_eq!((c.common.spp, c.common.threads), (4, Some(1)));
}

#[test]
fn help_lists_the_flags_and_the_keys() {
    let help = command::<Epsilon>().render_long_help().to_string();
    for flag in [
        "--scene",
        "--width",
        "--height",
        "--spp",
        "--threads",
        "--out",
        "--no-window",
        "--stats",
        "--epsilon",
        "--offset",
        "--scale",
        "--sweep",
    ] {
        assert!(help.contains(flag), "{flag} missing from --help");
    }
    for key in Epsilon::keys().iter().chain(common::window::COMMON_KEYS) {
        assert!(
            help.contains(key.action.as_ref()),
            "key {} missing from --help",
            key.label
        );
    }
}

#[test]
fn stats_report_has_the_documented_fields() {
    let scene_path = default_scene::<Epsilon>();
    let scene = common::cli::load_scene(&scene_path).unwrap();
    let lesson = Epsilon {
        scale: 1.0e4,
        ..Default::default()
    };
    let settings = RenderSettings {
        width: 48,
        height: 27,
        spp: 2,
    };
    let renderer = Renderer::new(Some(2)).unwrap();
    let frame = render_lesson(&lesson, &scene, settings, &renderer);
    let report = StatsReport::new(&lesson, &frame, &scene_path, &renderer);
    let json: serde_json::Value = serde_json::to_value(&report).unwrap();
    assert_eq!(json["lesson"], "lesson02_epsilon");
    assert_eq!(json["width"], 48);
    assert_eq!(json["height"], 27);
    assert_eq!(json["spp"], 2);
    assert_eq!(json["threads"], 2);
    assert_eq!(json["rays"]["camera"], 48 * 27 * 2);
    assert_eq!(json["forgotten_media"], 0, "nothing nests here");
    // The exact counts are checked on a scene counted by hand (tests/seams.rs); here, that the
    // two tallies the report carries agree: rays by kind and rays by depth are counted apart,
    // so a ray counted in one and not the other shows.
    let rays = &json["rays"];
    let count = |kind: &str| rays[kind].as_u64().unwrap();
    assert!(count("reflection") > 0, "the mirror reflects: {rays}");
    assert!(count("shadow") > count("reflection"), "two lights: {rays}");
    let by_depth: u64 = json["rays_by_depth"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_u64().unwrap())
        .sum();
    assert_eq!(count("total"), by_depth, "{json}");
    assert_eq!(count("total"), frame.stats.total());
    assert!(json["seconds"].as_f64().unwrap() > 0.0);
    assert_eq!(json["nan_pixels"], 0);
    assert!(
        json["acne_pixels"].as_u64().unwrap() > 0,
        "fixed epsilon at 1e4 has acne"
    );
    assert!(json["switches"].as_str().unwrap().contains("scale 1e4"));
}

#[test]
fn sweep_writes_its_chart_to_out() {
    let dir = scratch("sweep");
    let out = dir.join("chart.png");
    let args = [
        "--sweep",
        "--width",
        "32",
        "--height",
        "18",
        "--out",
        out.to_str().unwrap(),
    ];
    run(cli::<Epsilon>(&args)).unwrap();
    let chart = image::open(&out).unwrap();
    assert!(chart.width() > chart.height());
    assert_eq!(files_in(&dir), ["chart.png"]);
}

#[test]
fn sweep_refuses_flags_it_cannot_honour() {
    let dir = scratch("sweep-refuses");
    let exr = dir.join("chart.exr");
    let png = dir.join("chart.png");
    for args in [
        vec!["--sweep", "--out", exr.to_str().unwrap()],
        vec!["--sweep", "--stats", "--out", png.to_str().unwrap()],
    ] {
        let err = run(cli::<Epsilon>(&args)).unwrap_err();
        assert_eq!(exit_code(&err), 2, "{args:?}: {err:#}");
    }
    assert!(files_in(&dir).is_empty());
}

/// A room counted by hand: the camera looks straight down at a mirror floor (y = 0) under a
/// diffuse ceiling (y = 2), with two lights between them (y = 1.5). Every camera ray hits the
/// floor, every reflection goes up and hits the ceiling, and every ceiling point sees both
/// lights (they are below it, and nothing lies between): per sample 1 camera ray, 1 reflected
/// ray and 2 shadow rays, whatever the thread count.
const COUNTED_ROOM: &str = r#"
[camera]
position = [0.0, 1.0, 0.0]
look_at  = [0.0, 0.0, 0.0]
up       = [0.0, 0.0, -1.0]
vfov     = 60.0

[background]
kind  = "constant"
color = [0.2, 0.3, 0.4]

[[light]]
position  = [-0.5, 1.5, 0.0]
intensity = [0.5, 0.5, 0.5]

[[light]]
position  = [0.5, 1.5, 0.0]
intensity = [0.5, 0.5, 0.5]

[[plane]]
point    = [0.0, 0.0, 0.0]
normal   = [0.0, 1.0, 0.0]
material = "mirror"

[[plane]]
point    = [0.0, 2.0, 0.0]
normal   = [0.0, -1.0, 0.0]
material = "ceiling"

[materials.mirror]
kind      = "mirror"
tint      = [1.0, 1.0, 1.0]
intensity = 0.9

[materials.ceiling]
kind  = "diffuse"
color = [0.8, 0.8, 0.8]
"#;

#[test]
fn stats_count_every_ray_of_a_scene_counted_by_hand() {
    let dir = scratch("counted");
    let scene_path = dir.join("room.toml");
    std::fs::write(&scene_path, COUNTED_ROOM).unwrap();
    let scene = common::cli::load_scene(&scene_path).unwrap();
    let settings = RenderSettings {
        width: 8,
        height: 6,
        spp: 3,
    };
    let samples = 8 * 6 * 3;
    for threads in [1, 2] {
        let renderer = Renderer::new(Some(threads)).unwrap();
        // Lesson 02's offset keeps every new ray off the surface it leaves; lesson 01's rays
        // may find the floor again (its acne), which adds reflections.
        let lesson = Epsilon::default();
        let frame = render_lesson(&lesson, &scene, settings, &renderer);
        assert_eq!(frame.acne_pixels(), 0);
        let report = StatsReport::new(&lesson, &frame, &scene_path, &renderer);
        let json = serde_json::to_value(&report).unwrap();
        let rays = &json["rays"];
        let context = format!("{threads} threads: {json}");
        assert_eq!(rays["camera"], samples, "{context}");
        assert_eq!(rays["reflection"], samples, "{context}");
        assert_eq!(rays["refraction"], 0, "{context}");
        assert_eq!(rays["shadow"], 2 * samples, "{context}");
        assert_eq!(rays["total"], 4 * samples, "{context}");
        assert_eq!(json["threads"], threads, "{context}");
    }
}

#[test]
fn stats_report_counts_the_pixels_and_the_rate_of_a_known_frame() {
    let scene = common::cli::load_scene(&default_scene::<Mirror>()).unwrap();
    let settings = testkit::settings(4, 2);
    let renderer = Renderer::new(Some(1)).unwrap();
    let mut frame = render_lesson(&Mirror::default(), &scene, settings, &renderer);
    // Made known: two pixels that are not finite, three with acne, 12 rays in 3 s.
    frame.pixels.fill(common::Vec3::splat(0.5));
    frame.pixels[1] = common::Vec3::new(0.5, f32::NAN, 0.5);
    frame.pixels[6] = common::Vec3::new(f32::INFINITY, 0.5, 0.5);
    frame.acne.fill(false);
    for i in [0, 3, 7] {
        frame.acne[i] = true;
    }
    frame.stats = common::stats::RayStats {
        camera: 8,
        reflection: 1,
        shadow: 3,
        self_hits: 5,
        ..Default::default()
    };
    frame.seconds = 3.0;
    let report = StatsReport::new(&Mirror::default(), &frame, Path::new("x.toml"), &renderer);
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(json["nan_pixels"], 2, "{json}");
    assert_eq!(json["acne_pixels"], 3, "{json}");
    assert_eq!(json["self_hits"], 5, "{json}");
    assert_eq!(json["rays"]["total"], 12, "{json}");
    assert_eq!(json["seconds"], 3.0, "{json}");
    // 12 rays in 3 s: 4 rays/s, 4e-6 Mrays/s.
    let rate = json["mrays_per_s"].as_f64().unwrap();
    assert!((rate - 4.0e-6).abs() < 1e-18, "{json}");
}

/// Runs lesson 01 at 8×8 pixels writing to `out`.
fn run_small(out: &Path) -> anyhow::Result<()> {
    let args = ["--width", "8", "--height", "8", "--out"];
    let mut argv: Vec<std::ffi::OsString> = vec!["lesson01_mirror".into()];
    argv.extend(args.iter().map(Into::into));
    argv.push(out.as_os_str().to_owned());
    run(parse::<Mirror, _, _>(argv).unwrap())
}

#[test]
fn any_legal_output_name_works_up_to_255_bytes() {
    let dir = scratch("long-name");
    let name = format!("{}.png", "n".repeat(246));
    assert_eq!(name.len(), 250);
    run_small(&dir.join(&name)).unwrap();
    let longest = format!("{}.exr", "l".repeat(251));
    run_small(&dir.join(&longest)).unwrap();
    assert_eq!(files_in(&dir), [longest, name]);
}

#[test]
fn output_paths_that_cannot_be_files_are_exit_code_2_before_rendering() {
    let dir = scratch("not-files");
    let too_long = "t".repeat(252) + ".png";
    assert_eq!(too_long.len(), 256);
    let long_folder = "f".repeat(256);
    let with_slash = format!("{}/x.png/", dir.display());
    for (out, words) in [
        (PathBuf::from(&with_slash), "names a folder, not a file"),
        (dir.join("x.png/."), "names a folder, not a file"),
        (dir.join(&too_long), "is 256 bytes long"),
        (
            dir.join(&long_folder).join("x.png"),
            "at most 255 bytes per name",
        ),
        (dir.join("x.png").join(".."), "names a folder, not a file"),
    ] {
        // Bad input (exit 2) comes only from the checks before the render; a failed write
        // after it would be exit code 1.
        let err = run_small(&out).unwrap_err();
        assert_eq!(exit_code(&err), 2, "{}: {err:#}", out.display());
        let message = format!("{err:#}");
        assert!(message.contains("--out: cannot write"), "{message}");
        assert!(message.contains(words), "{words:?} missing from {message}");
    }
    assert!(files_in(&dir).is_empty(), "{:?}", files_in(&dir));
}

#[cfg(unix)]
#[test]
fn symbolic_links_at_the_old_temporary_names_redirect_nothing() {
    let dir = scratch("planted");
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "keep me").unwrap();
    // Where the temporary file used to go: `.NAME.PID.partial`, and a few guesses more.
    let pid = std::process::id();
    for name in [
        format!(".shot.png.{pid}.partial"),
        ".shot.png.partial".to_string(),
        "shot.png.partial".to_string(),
        ".shot.png.tmp".to_string(),
    ] {
        std::os::unix::fs::symlink(&victim, dir.join(name)).unwrap();
    }
    let out = dir.join("shot.png");
    run_small(&out).unwrap();
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
    assert_eq!(image::open(&out).unwrap().width(), 8);
    assert_eq!(files_in(&dir).len(), 6, "{:?}", files_in(&dir));
}

#[cfg(unix)]
#[test]
fn an_output_that_is_a_symbolic_link_is_replaced_and_its_target_kept() {
    let dir = scratch("link-out");
    let target = dir.join("target.png");
    std::fs::write(&target, "keep me").unwrap();
    let out = dir.join("shot.png");
    std::os::unix::fs::symlink(&target, &out).unwrap();
    run_small(&out).unwrap();
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "keep me");
    assert!(
        std::fs::symlink_metadata(&out).unwrap().is_file(),
        "the link is replaced"
    );
    assert_eq!(image::open(&out).unwrap().width(), 8);
}

#[test]
fn a_read_only_output_is_kept_and_exit_code_2() {
    let dir = scratch("read-only");
    let out = dir.join("keep.png");
    std::fs::write(&out, "old").unwrap();
    let mut permissions = std::fs::metadata(&out).unwrap().permissions();
    permissions.set_readonly(true);
    std::fs::set_permissions(&out, permissions).unwrap();
    let err = run_small(&out).unwrap_err();
    assert_eq!(exit_code(&err), 2, "{err:#}");
    assert!(
        format!("{err:#}").contains("exists and is read-only"),
        "{err:#}"
    );
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
    assert_eq!(files_in(&dir), ["keep.png"]);
}

#[cfg(target_os = "linux")]
#[test]
fn a_folder_where_no_file_can_be_made_is_exit_code_2_before_rendering() {
    // Not even root can make a file in /proc.
    let err = run_small(Path::new("/proc/workbook-shot.png")).unwrap_err();
    assert_eq!(exit_code(&err), 2, "{err:#}");
    assert!(
        format!("{err:#}").contains("cannot create files in the folder /proc"),
        "{err:#}"
    );
    // A folder without write permission: refused the same way, unless this user may write
    // there anyway (root may), and then the image is written.
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch("no-write");
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o555)).unwrap();
    let may_write_anyway = std::fs::File::create(dir.join("probe")).is_ok();
    let _ = std::fs::remove_file(dir.join("probe"));
    let out = dir.join("shot.png");
    match run_small(&out) {
        Ok(()) => assert!(may_write_anyway && image::open(&out).is_ok()),
        Err(err) => {
            assert!(!may_write_anyway, "{err:#}");
            assert_eq!(exit_code(&err), 2, "{err:#}");
            assert!(
                format!("{err:#}").contains("cannot create files"),
                "{err:#}"
            );
        }
    }
    std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o755)).unwrap();
}

#[cfg(unix)]
#[test]
fn output_paths_that_are_not_utf8_work() {
    use std::os::unix::ffi::OsStrExt;
    let dir = scratch("non-utf8-out");
    let out = dir.join(std::ffi::OsStr::from_bytes(b"sh\xffot.png"));
    run_small(&out).unwrap();
    assert_eq!(image::open(&out).unwrap().width(), 8);
    assert_eq!(files_in(&dir).len(), 1);
}

#[test]
fn scenes_that_are_not_regular_files_are_exit_code_2() {
    let dir = scratch("scene-kinds");
    let mut scenes = vec![(dir.clone(), "it is a folder".to_string())];
    #[cfg(target_os = "linux")]
    scenes.push((PathBuf::from("/dev/zero"), "it is a device".to_string()));
    #[cfg(unix)]
    {
        let fifo = dir.join("pipe.toml");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo failed");
        scenes.push((fifo, "it is a named pipe (FIFO)".to_string()));
    }
    let big = dir.join("big.toml");
    std::fs::write(&big, vec![b'#'; 2 << 20]).unwrap();
    scenes.push((big, "larger than 1048576 bytes (1 MiB)".to_string()));
    let out = dir.join("never.png");
    for (scene, words) in scenes {
        let argv = [
            "lesson01_mirror".into(),
            "--scene".into(),
            scene.clone().into_os_string(),
            "--out".into(),
            out.clone().into_os_string(),
        ];
        let err = run(parse::<Mirror, _, _>(argv).unwrap()).unwrap_err();
        assert_eq!(exit_code(&err), 2, "{err:#}");
        let message = format!("{err:#}");
        assert!(
            message.contains(&format!("{}: ", scene.display())),
            "{message}"
        );
        assert!(message.contains(&words), "{words:?} missing from {message}");
    }
    assert!(!out.exists());
}

/// `--max-rays` is a bound the estimate may reach: on a sky with nothing in it every sample
/// casts one ray, so an 8 x 8 image is estimated at exactly 64 rays, and goes ahead with
/// `--max-rays 64`, but not with 63.
#[test]
fn a_render_estimated_at_exactly_max_rays_goes_ahead() {
    let dir = scratch("max-rays-edge");
    let scene = dir.join("sky.toml");
    std::fs::write(
        &scene,
        "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nvfov = 40\n",
    )
    .unwrap();
    let out = dir.join("sky.png");
    let args = |max: &'static str| {
        cli::<Mirror>(&[
            "--width",
            "8",
            "--height",
            "8",
            "--max-rays",
            max,
            "--scene",
            scene.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
    };
    run(args("64")).unwrap();
    assert!(out.exists());
    std::fs::remove_file(&out).unwrap();
    let err = run(args("63")).unwrap_err();
    assert_eq!(exit_code(&err), 2, "{err:#}");
    assert!(format!("{err:#}").contains("about 6.4e1 rays"), "{err:#}");
    assert!(!out.exists());
}

/// `--compare`: B is the command line with the switches on top, a switch given again taking
/// its new value and every other kept as A has it.
#[test]
fn compare_applies_its_switches_on_top_of_the_command_line() {
    use lesson05_fresnel::{FresnelModel, GlassShadows, Switches as Fresnel};
    let a = cli::<Fresnel>(&["--glass-shadows", "transmit", "--fresnel", "exact"]);
    let b: Fresnel = common::cli::compare_switches(&a.argv, "--fresnel  schlick").unwrap();
    assert_eq!(
        (b.fresnel, b.glass_shadows),
        (FresnelModel::Schlick, GlassShadows::Transmit)
    );
    let (was, now) = common::cli::changed_switches(&a.lesson.describe(), &b.describe());
    assert_eq!(
        (was.as_str(), now.as_str()),
        ("fresnel exact", "fresnel schlick")
    );
    let same: Fresnel = common::cli::compare_switches(&a.argv, "--fresnel exact").unwrap();
    assert_eq!(same.describe(), a.lesson.describe());
}

/// `--compare` writes A, B and the heat-map side by side, as one PNG of three times the width
/// (and two gaps), and nothing else.
#[test]
fn compare_writes_the_two_renders_and_their_heat_map() {
    let dir = scratch("compare");
    let out = dir.join("slide.png");
    let args = [
        "--width",
        "64",
        "--height",
        "36",
        "--compare",
        "--reflections off",
        "--out",
    ];
    let mut args = args.to_vec();
    args.push(out.to_str().unwrap());
    run(cli::<Mirror>(&args)).unwrap();
    let image = image::open(&out).unwrap().to_rgb8();
    let gap = common::compare::GAP;
    assert_eq!((image.width(), image.height()), (3 * 64 + 2 * gap, 36));
    // The heat-map is not black everywhere: the mirror changed.
    let heat_lit = (0..64)
        .flat_map(|x| (20..36).map(move |y| (x, y)))
        .filter(|&(x, y)| image.get_pixel(2 * (64 + gap) + x, y).0 != [0, 0, 0])
        .count();
    assert!(heat_lit > 20, "{heat_lit}");
    assert_eq!(files_in(&dir), ["slide.png"]);
}

/// At a size with room for it, `--compare`'s heat-map carries its legend: the colour bar and
/// the largest difference in sRGB levels, the one `difference` measures on the two renders.
#[test]
fn compare_draws_the_heat_maps_colour_bar_and_its_largest_difference() {
    use common::compare::{LEGEND_TEXT_PX, Shown, difference, draw_heat_legend, heat_map};
    let dir = scratch("compare-legend");
    let out = dir.join("slide.png");
    let (width, height) = (320, 180);
    let mut args = vec!["--width", "320", "--height", "180"];
    args.extend(["--compare", "--reflections off", "--out"]);
    args.push(out.to_str().unwrap());
    run(cli::<Mirror>(&args)).unwrap();
    let image = image::open(&out).unwrap().to_rgb8();
    let gap = common::compare::GAP;
    let heat = image::imageops::crop_imm(&image, 2 * (width + gap), 0, width, height).to_image();

    let scene = common::cli::load_scene(&default_scene::<Mirror>()).unwrap();
    let renderer = Renderer::new(None).unwrap();
    let settings = testkit::settings(width, height);
    let on = render_lesson(&Mirror::default(), &scene, settings, &renderer);
    let off_switches = cli::<Mirror>(&["--reflections", "off"]).lesson;
    let off = render_lesson(&off_switches, &scene, settings, &renderer);
    let (a, b) = (Shown::new(&on), Shown::new(&off));
    let measured = difference(&a, &b, "on", "off");
    assert!(measured.max_levels > 0, "{measured:?}");
    let heat_label = format!(
        "|A - B|: {:.2} % of pixels differ",
        100.0 * measured.frac_differ
    );
    let label_height = common::chart::label_size(&heat_label).1;
    let mut expected = heat_map(&a, &b);
    let legend = draw_heat_legend(
        &mut expected,
        measured.max_levels,
        LEGEND_TEXT_PX,
        6,
        4 + label_height + 4,
    )
    .expect("room for the legend at 320x180");
    common::chart::label(&mut expected, &heat_label, 6, 4);
    assert_eq!(heat, expected, "the heat-map, its label and its legend");
    // Not the heat-map alone: the bar is there, from black (no difference) to hot.
    let bar = legend.bar;
    assert_eq!(heat.get_pixel(bar.x, bar.y).0, [0, 0, 0]);
    let white = image::RgbImage::from_pixel(1, 1, image::Rgb([255; 3]));
    let hottest = common::snapshot::diff_image(&white, &image::RgbImage::new(1, 1));
    let right_end = heat.get_pixel(bar.x + bar.width - 1, bar.y + bar.height - 1);
    assert_eq!(right_end, hottest.get_pixel(0, 0));
    assert_ne!(
        heat_map(&a, &b).get_pixel(bar.x + bar.width - 1, bar.y),
        right_end
    );
    assert_eq!(files_in(&dir), ["slide.png"]);
}

/// What `--compare` cannot honour is bad input (exit code 2), refused before anything is
/// rendered or written: no switches, a flag that is not a switch, one that does not exist, a
/// picture that is not a PNG, `--stats`, an instrument.
#[test]
fn compare_refuses_what_it_cannot_honour() {
    use lesson05_fresnel::Switches as Fresnel;
    let dir = scratch("compare-bad");
    let out = dir.join("slide.png");
    let out_arg = out.to_str().unwrap();
    let exr = dir.join("slide.exr");
    let cases: [(Vec<&str>, &str); 7] = [
        (vec!["--compare", "  "], "give the switches B changes"),
        (vec!["--compare", "--width 10"], "--width is not a switch"),
        (
            vec!["--compare", "--compare x"],
            "--compare is not a switch",
        ),
        (vec!["--compare", "--chart"], "--chart is not a switch"),
        (
            vec!["--compare", "--no-such-flag"],
            "unexpected argument '--no-such-flag' found",
        ),
        (
            vec!["--compare", "--fresnel exact", "--stats"],
            "--stats does not go",
        ),
        (
            vec!["--compare", "--fresnel exact", "--chart"],
            "--chart does not go",
        ),
    ];
    for (flags, expected) in cases {
        let mut args = flags.clone();
        args.extend(["--width", "16", "--height", "9", "--out", out_arg]);
        let err = run(cli::<Fresnel>(&args)).expect_err(&format!("{flags:?}"));
        assert_eq!(exit_code(&err), 2, "{flags:?}: {err:#}");
        assert!(format!("{err:#}").contains(expected), "{flags:?}: {err:#}");
    }
    let args = ["--compare", "--tir off", "--out", exr.to_str().unwrap()];
    let err = run(cli::<Fresnel>(&args)).unwrap_err();
    assert_eq!(exit_code(&err), 2, "{err:#}");
    assert!(format!("{err:#}").contains("must end in .png"), "{err:#}");
    assert!(files_in(&dir).is_empty(), "{:?}", files_in(&dir));
}

/// `--explain` takes a pixel as `X,Y`, and what it cannot honour is exit code 2 with the
/// reason: another form, `--json` without it, another mode beside it, an instrument, a pixel
/// outside the image.
#[test]
fn explain_refuses_what_it_cannot_honour() {
    let parsed = |args: &[&str]| {
        let mut argv = vec!["lesson02_epsilon"];
        argv.extend_from_slice(args);
        parse::<Epsilon, _, _>(argv)
    };
    let explain = parsed(&["--explain", " 3, 4"]).unwrap().common.explain;
    assert_eq!(explain, Some((3, 4)));
    for (args, expected) in [
        (&["--explain", "3"][..], "expected X,Y"),
        (&["--explain", "3,-4"], "expected X,Y"),
        (&["--explain", "3,4,5"], "expected X,Y"),
        (&["--json"], "--explain"),
        (
            &["--explain", "1,1", "--compare", "--offset fixed"],
            "cannot be used with",
        ),
        (&["--explain", "1,1", "--stats"], "cannot be used with"),
        (
            &["--explain", "1,1", "--out", "x.png"],
            "cannot be used with",
        ),
    ] {
        let err = parsed(args).expect_err(&format!("{args:?}"));
        assert_eq!(err.exit_code(), 2, "{args:?}");
        assert!(err.to_string().contains(expected), "{args:?}: {err}");
    }
    let err = run(cli::<Epsilon>(&["--explain", "1,1", "--sweep"])).unwrap_err();
    assert_eq!(exit_code(&err), 2);
    assert!(
        format!("{err:#}").contains("--sweep does not go with --explain"),
        "{err:#}"
    );
    let args = ["--width", "16", "--height", "9", "--explain", "3,9"];
    let err = run(cli::<Epsilon>(&args)).unwrap_err();
    assert_eq!(exit_code(&err), 2);
    assert!(
        format!("{err:#}")
            .contains("pixel 3,9 is outside the 16x9 image: X from 0 to 15, Y from 0 to 8"),
        "{err:#}"
    );
}

/// `--max-rays` holds for an instrument as a whole: `--max-rays 1` refuses lesson 02's
/// `--sweep` and the `--chart` of lessons 05 and 06 with exit code 2 before they render or
/// write anything, naming how many renders they would have made.
#[test]
fn max_rays_refuses_each_instrument_as_a_whole_before_it_renders() {
    use lesson05_fresnel::Switches as Fresnel;
    use lesson06_ray_depth::Switches as Depth;
    let dir = scratch("instrument-max-rays");
    let out = dir.join("chart.png");
    let out = out.to_str().unwrap();
    let args = [
        "--max-rays",
        "1",
        "--width",
        "16",
        "--height",
        "9",
        "--out",
        out,
    ];
    let sweep = lesson02_epsilon::lab::sweep::run_sweep_renders();
    let depth_chart = lesson06_ray_depth::lab::charts::chart_renders(
        lesson06_ray_depth::lab::charts::DEPTHS_CHARTED,
        lesson06_ray_depth::lab::charts::MIN_WEIGHTS.len(),
    );
    let fresnel_chart = lesson05_fresnel::lab::charts::chart_renders();
    let refusals = [
        (
            run(cli::<Epsilon>(&[&["--sweep"][..], &args].concat())),
            format!("lesson02_epsilon: --sweep ({sweep} renders) would cast about"),
        ),
        (
            run(cli::<Depth>(&[&["--chart"][..], &args].concat())),
            format!("lesson06_ray_depth: --chart ({depth_chart} renders) would cast"),
        ),
        (
            run(cli::<Fresnel>(&[&["--chart"][..], &args].concat())),
            format!("lesson05_fresnel: --chart ({fresnel_chart} renders) would cast"),
        ),
    ];
    for (result, expected) in refusals {
        let err = result.expect_err(&expected);
        assert_eq!(exit_code(&err), 2, "{err:#}");
        let said = format!("{err:#}");
        assert!(said.starts_with(&expected), "{said}");
        assert!(said.contains("past --max-rays 1e0"), "{said}");
    }
    assert!(files_in(&dir).is_empty(), "{:?}", files_in(&dir));
}

/// `--compare` estimates A and B before either renders and names the one refused: lesson
/// 06 at depth 36 (A, let through, minutes of rendering) against depth 63 (B, past
/// `--max-rays`) is refused within seconds, naming B and its switches; with the two swapped,
/// naming A.
#[test]
fn compare_refuses_either_side_before_rendering_and_names_it() {
    use lesson06_ray_depth::Switches as Depth;
    let dir = scratch("compare-max-rays");
    let out = dir.join("slide.png");
    let out = out.to_str().unwrap();
    let start = std::time::Instant::now();
    let b_refused = run(cli::<Depth>(&[
        "--max-depth",
        "36",
        "--max-rays",
        "3e9",
        "--compare",
        " --max-depth  63",
        "--out",
        out,
    ]))
    .unwrap_err();
    let took = start.elapsed();
    assert_eq!(exit_code(&b_refused), 2, "{b_refused:#}");
    let said = format!("{b_refused:#}");
    assert!(
        said.starts_with("B (--max-depth 63): this render would cast about ")
            && said.contains("(extrapolated from depths "),
        "{said}"
    );
    assert!(
        took.as_secs_f64() < 20.0,
        "refused only after {took:?}: A was rendered"
    );
    let a_refused = run(cli::<Depth>(&[
        "--max-depth",
        "63",
        "--compare",
        "--max-depth 2",
        "--out",
        out,
    ]))
    .unwrap_err();
    let said = format!("{a_refused:#}");
    assert!(said.starts_with("A: this render would cast"), "{said}");
    assert!(files_in(&dir).is_empty(), "{:?}", files_in(&dir));
}

/// What `--compare`'s switches hold is echoed in its error escaped once, quoted as given,
/// on one line and whole, with clap's reason whole too (the possible values): a control
/// code is `\u{1b}`, never `\\u{1b}` nor dropped with what follows it.
#[test]
fn compare_errors_are_escaped_once_and_whole() {
    use lesson05_fresnel::Switches as Fresnel;
    let long = "y".repeat(300);
    let cases = [
        (
            "--fresnel \u{1b}]0;X\u{7}".to_string(),
            "--compare \"--fresnel \\u{1b}]0;X\\u{7}\": invalid value '\\u{1b}]0;X\\u{7}' for \
             '--fresnel <FRESNEL>'; [possible values: exact, schlick, schlick-naive]"
                .to_string(),
        ),
        (
            "--fresnel \"x\"".to_string(),
            "--compare \"--fresnel \"x\"\": invalid value '\"x\"' for '--fresnel <FRESNEL>'"
                .to_string(),
        ),
        (
            format!("--fresnel {long}"),
            format!("--compare \"--fresnel {long}\": invalid value '{long}' for"),
        ),
        (
            "--tir\noff x".to_string(),
            "--compare \"--tir\\noff x\": unexpected argument 'x' found".to_string(),
        ),
        (
            "--fresnel \u{9b}31m".to_string(),
            "--compare \"--fresnel \\u{9b}31m\": invalid value '\\u{9b}31m'".to_string(),
        ),
    ];
    for (switches, expected) in cases {
        let args = ["--width", "8", "--height", "8", "--compare", &switches];
        let err = run(cli::<Fresnel>(&args)).expect_err(&switches);
        assert_eq!(exit_code(&err), 2, "{err:#}");
        let said = format!("{err:#}");
        assert!(said.starts_with(&expected), "{switches:?}: {said}");
        assert!(!said.contains("\\\\"), "escaped twice: {said}");
        assert!(
            !said.chars().any(char::is_control),
            "a raw control character: {said:?}"
        );
    }
}
