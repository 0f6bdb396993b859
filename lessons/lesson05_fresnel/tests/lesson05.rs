//! Lesson 05, Fresnel: what the lesson teaches, measured on its renders and its tracer, its
//! `--table`, and its snapshots.
//!
//! The concept tests use a trick: a dielectric with a black tint lets nothing through (and
//! under water, a black ceiling above the surface), so in front of a constant white background
//! a pixel's radiance *is* the reflectance `R` the tracer applied at that angle.

use common::Vec3;
use common::cli::parse;
use common::lesson::{Lesson, render_lesson};
use common::ray::Ray;
use common::render::Renderer;
use common::scene::Scene;
use common::stats::RayStats;
use lesson04_tir::Switches as Tir;
use lesson05_fresnel::lab::table::{table, write_table};
use lesson05_fresnel::{FresnelModel, GlassShadows, Switches as Fresnel};

use testkit::{SMALL, lesson_scene, scene_from as scene};

/// A glass ball (1.5) of radius 1 at the origin that transmits nothing, seen from 10 away in
/// front of a constant white background.
const BLACK_GLASS_BALL: &str = r#"
    [camera]
    position = [0.0, 0.0, 10.0]
    look_at  = [0.0, 0.0, 0.0]
    vfov     = 14.0
    [background]
    kind  = "constant"
    color = [1.0, 1.0, 1.0]
    [[sphere]]
    center   = [0.0, 0.0, 0.0]
    radius   = 1.0
    material = "glass"
    [materials.glass]
    kind = "dielectric"
    ior  = 1.5
    tint = [0.0, 0.0, 0.0]
"#;

/// Under a water surface (1.333, a half-space below y = 0), in an endless pool in front of a
/// constant white background.
const WATER_SURFACE: &str = r#"
    [camera]
    position = [0.0, -1.0, 0.0]
    look_at  = [0.0, 0.0, 0.0]
    up       = [0.0, 0.0, -1.0]
    vfov     = 120.0
    [background]
    kind  = "constant"
    color = [1.0, 1.0, 1.0]
    [[plane]]
    point    = [0.0, 0.0, 0.0]
    normal   = [0.0, 1.0, 0.0]
    material = "water"
    [materials.water]
    kind = "dielectric"
    ior  = 1.333
"#;

/// [`WATER_SURFACE`] under a black ceiling: nothing comes in through the surface, so from
/// under water a pixel's radiance is the reflectance `R` (a black tint would not do: the tint
/// is the water's, and the camera is in it).
fn black_water_surface() -> String {
    WATER_SURFACE.to_string()
        + r#"
    [[plane]]
    point    = [0.0, 1.0, 0.0]
    normal   = [0.0, -1.0, 0.0]
    material = "ceiling"
    [materials.ceiling]
    kind  = "diffuse"
    color = [0.0, 0.0, 0.0]
"#
}

fn default_lesson_scene() -> Scene {
    lesson_scene::<Fresnel>()
}

fn with_model(fresnel: FresnelModel) -> Fresnel {
    Fresnel {
        fresnel,
        ..Fresnel::default()
    }
}

/// The radiance the lesson traces along `dir` from `origin` (a camera ray, in the media there).
fn trace(lesson: &Fresnel, scene: &Scene, origin: Vec3, dir: Vec3) -> Vec3 {
    let ray = Ray::camera(origin, dir.normalize()).into_media(scene.media_at(origin));
    lesson.trace(scene, &ray, &mut RayStats::default())
}

/// Along the middle row of the black glass ball, from its centre to its edge, the pixels (the
/// reflectance) climb from R0 = 4 % head-on to well over half at the rim, never falling.
#[test]
fn the_rim_brightens_towards_grazing_angles() {
    let settings = testkit::settings(201, 201);
    let frame = render_lesson(
        &Fresnel::default(),
        &scene(BLACK_GLASS_BALL),
        settings,
        &Renderer::new(None).unwrap(),
    );
    let row = 100 * 201;
    let along: Vec<f32> = (100..201)
        .map(|x| frame.pixels[row + x].x)
        .take_while(|&r| r < 1.0)
        .collect();
    // The ball spans 1/(10 tan 7°) of the half-height: about 81 of the 100 pixels.
    assert!((75..=85).contains(&along.len()), "{}", along.len());
    assert!((along[0] - 0.04).abs() < 1e-3, "head-on: {}", along[0]);
    for pair in along.windows(2) {
        assert!(pair[1] >= pair[0] - 1e-6, "the rim darkens: {along:?}");
    }
    let half_way = along[along.len() / 2];
    assert!(half_way < 0.06, "half way out (30°): {half_way}");
    let rim = *along.last().unwrap();
    assert!(rim > 0.5, "at the rim: {rim}");
}

/// From under water, looking up at angle θ from the vertical: exact Fresnel climbs to 1 at the
/// critical angle (48.6°); the naive Schlick form, using the incident cosine, stays near
/// R0 = 2 % right up to it, so just inside Snell's window it reflects far too little.
#[test]
fn naive_schlick_is_wrong_just_below_the_critical_angle() {
    let scene = scene(&black_water_surface());
    let origin = Vec3::new(0.0, -1.0, 0.0);
    let at = |lesson: &Fresnel, degrees: f32| {
        let theta = degrees.to_radians();
        trace(
            lesson,
            &scene,
            origin,
            Vec3::new(theta.sin(), theta.cos(), 0.0),
        )
        .x
    };
    let exact = with_model(FresnelModel::Exact);
    let naive = with_model(FresnelModel::SchlickNaive);
    let right = with_model(FresnelModel::Schlick);
    // By hand, at 48.5°: cos θi = 0.6626, sin θt = 1.333 sin θi = 0.9984, cos θt = 0.0571;
    // Rs = 0.772, Rp = 0.630, R = 0.70. Naive: 0.0204 + 0.9796 (1 − 0.6626)⁵ = 0.025.
    assert!(
        (at(&exact, 48.5) - 0.70).abs() < 0.02,
        "{}",
        at(&exact, 48.5)
    );
    assert!(
        (at(&naive, 48.5) - 0.025).abs() < 0.002,
        "{}",
        at(&naive, 48.5)
    );
    let (mut worst, mut worst_at) = (0.0f32, 0.0f32);
    for tenth in 0..=485 {
        let degrees = tenth as f32 / 10.0;
        let gap = at(&exact, degrees) - at(&naive, degrees);
        if gap > worst {
            (worst, worst_at) = (gap, degrees);
        }
        if degrees < 30.0 {
            assert!(gap.abs() < 0.01, "{degrees}°: off by {gap}");
        }
        // Leaving water Schlick done right is off by up to 0.059, at 48.2° (`--table`).
        let off = (at(&right, degrees) - at(&exact, degrees)).abs();
        assert!(off < 0.06, "{degrees}°: Schlick done right off by {off}");
    }
    assert!(worst > 0.65, "worst gap {worst} at {worst_at}°");
    assert!(
        worst_at >= 48.0,
        "worst gap {worst} at {worst_at}°, not just inside 48.6°"
    );
    // Beyond the critical angle there is no refracted ray: every model reflects all.
    for lesson in [&exact, &naive, &right] {
        assert_eq!(at(lesson, 50.0), 1.0);
    }
}

/// The floor point where the shadow of a sphere's centre falls, from the scene's one light.
fn shadow_of(scene: &Scene, center: Vec3) -> Vec3 {
    let light = scene.lights[0].position;
    let t = light.y / (light.y - center.y);
    light + t * (center - light)
}

/// `--glass-shadows transmit` lights the floor in the shadows of the glass, water and diamond
/// balls, and changes nothing in the matte ball's shadow, the mirror's, or in the open.
#[test]
fn glass_shadows_change_the_shadows_of_glass_only() {
    let scene = default_lesson_scene();
    let opaque = Fresnel::default();
    let transmit = Fresnel {
        glass_shadows: GlassShadows::Transmit,
        ..Fresnel::default()
    };
    // Straight down onto the floor, from just above it.
    let floor_at = |lesson: &Fresnel, scene: &Scene, point: Vec3| {
        trace(lesson, scene, point + Vec3::new(0.0, 0.01, 0.0), -Vec3::Y)
    };
    // The same floor by ambient light only: what a point in full shadow looks like.
    let mut unlit = scene.clone();
    unlit.lights.clear();
    let [glass, water, diamond, mirror, clay] = [0, 1, 2, 3, 4].map(|i| scene.spheres[i].center);
    for ball in [glass, water, diamond] {
        let point = shadow_of(&scene, ball);
        let dark = floor_at(&opaque, &scene, point);
        let lit = floor_at(&transmit, &scene, point);
        assert_eq!(dark, floor_at(&opaque, &unlit, point), "opaque: in shadow");
        assert!(
            lit.x > 2.0 * dark.x,
            "shadow of the ball at {ball}: {dark} opaque, {lit} transmit"
        );
    }
    for ball in [clay, mirror] {
        let point = shadow_of(&scene, ball);
        let dark = floor_at(&opaque, &scene, point);
        assert_eq!(
            dark,
            floor_at(&opaque, &unlit, point),
            "in shadow of {ball}"
        );
        assert_eq!(dark, floor_at(&transmit, &scene, point), "shadow of {ball}");
    }
    let open = Vec3::new(0.0, 0.0, 3.0);
    let lit = floor_at(&opaque, &scene, open);
    assert!(
        lit.x > 2.0 * floor_at(&opaque, &unlit, open).x,
        "open floor is lit"
    );
    assert_eq!(lit, floor_at(&transmit, &scene, open), "open floor");
}

/// Every ray that meets the glass ball (no total internal reflection can happen in a ball)
/// spawns one reflected and one refracted ray; lesson 04 spawned the refracted one only. This
/// ball lets nothing through, so each refracted ray would weigh 0: it is counted, not cast.
#[test]
fn glass_spawns_both_a_reflected_and_a_refracted_ray() {
    let scene = scene(BLACK_GLASS_BALL);
    let renderer = Renderer::new(None).unwrap();
    for thin_walled in [false, true] {
        let lesson = Fresnel {
            thin_walled,
            ..Fresnel::default()
        };
        let fresnel = render_lesson(&lesson, &scene, SMALL, &renderer);
        let stats = fresnel.stats;
        assert!(stats.reflection > 1000, "{stats:?}");
        assert_eq!(stats.refraction, 0, "thin walled {thin_walled}");
        assert_eq!(
            stats.zero_weight, stats.reflection,
            "thin walled {thin_walled}"
        );
        assert_eq!(stats.total_internal_reflections, 0);
        let tir = Tir {
            thin_walled,
            ..Tir::default()
        };
        let snell = render_lesson(&tir, &scene, SMALL, &renderer).stats;
        assert_eq!(snell.reflection, 0, "lesson 04 reflects nothing off a ball");
        assert_eq!(snell.by_depth[1], stats.by_depth[1], "one ray cast per hit");
        assert_eq!(snell.by_depth[1], stats.zero_weight, "and one not cast");
    }
}

/// Rs and Rp, written out here in f64 from the textbook (Hecht, Optics, 4.42 and 4.43, with
/// the s/p labels of the electric field perpendicular/parallel to the plane of incidence).
/// The same index on both sides is no interface: nothing is reflected.
fn by_hand(degrees: f64, n1: f64, n2: f64) -> (f64, f64) {
    if n1 == n2 {
        return (0.0, 0.0);
    }
    let (sin_i, cos_i) = degrees.to_radians().sin_cos();
    let sin_t = n1 / n2 * sin_i;
    if sin_t >= 1.0 {
        return (1.0, 1.0);
    }
    let cos_t = (1.0 - sin_t * sin_t).sqrt();
    let rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
    let rp = (n1 * cos_t - n2 * cos_i) / (n1 * cos_t + n2 * cos_i);
    (rs * rs, rp * rp)
}

fn csv(ior: f32, from_inside: bool, step: f64) -> String {
    let mut out = Vec::new();
    write_table(table(ior, from_inside, step), &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

#[test]
fn the_table_matches_the_formulas_at_several_indices() {
    for ior in [1.333f32, 1.52, 2.42, 1.0] {
        for from_inside in [false, true] {
            let text = csv(ior, from_inside, 1.0);
            let mut lines = text.lines();
            assert_eq!(lines.next(), Some("angle_deg,rs,rp,r_exact,r_schlick"));
            let rows: Vec<Vec<f64>> = lines
                .map(|line| line.split(',').map(|v| v.parse().unwrap()).collect())
                .collect();
            assert_eq!(rows.len(), 91, "0 to 90 degrees");
            let (n1, n2) = if from_inside {
                (ior as f64, 1.0)
            } else {
                (1.0, ior as f64)
            };
            let r0 = ((n1 - n2) / (n1 + n2)).powi(2);
            for (i, row) in rows.iter().enumerate() {
                let angle = row[0];
                assert_eq!(angle, i as f64);
                let (rs, rp) = by_hand(angle, n1, n2);
                let what = format!("n {ior}, inside {from_inside}, {angle}°: {row:?}");
                // Six decimals printed, f32 computed: within 2e-6 but for the last degree
                // before the critical angle or grazing, where R is steepest.
                let tolerance = if angle >= 89.0 { 1e-4 } else { 2e-5 };
                assert!((row[1] - rs).abs() < tolerance, "rs {rs}: {what}");
                assert!((row[2] - rp).abs() < tolerance, "rp {rp}: {what}");
                assert!((row[3] - 0.5 * (rs + rp)).abs() < tolerance, "R: {what}");
                if !from_inside && ior != 1.0 {
                    let schlick = r0 + (1.0 - r0) * (1.0 - angle.to_radians().cos()).powi(5);
                    assert!((row[4] - schlick).abs() < tolerance, "Schlick: {what}");
                }
            }
        }
    }
}

#[test]
fn the_table_steps_as_asked_and_refuses_bad_values_with_exit_code_2() {
    assert_eq!(csv(1.5, false, 0.5).lines().count(), 1 + 181);
    assert_eq!(
        csv(1.5, false, 7.0).lines().count(),
        1 + 13,
        "0, 7, ..., 84"
    );
    let tenths = csv(1.5, false, 0.1);
    assert_eq!(tenths.lines().count(), 1 + 901);
    assert!(tenths.lines().any(|l| l.starts_with("0.3,")), "no drift");
    assert!(tenths.ends_with("\n90,1.000000,1.000000,1.000000,1.000000\n"));
    let parsed = parse::<Fresnel, _, _>(["lesson05_fresnel", "--table", "--ior", "water"]);
    assert_eq!(parsed.unwrap().lesson.ior, Some(1.333));
    // The finest step prints 90 001 rows; a finer one is refused before any row, however
    // fine (1e-300 degrees was a panic, 1e-9 an abort allocating 2 TB).
    assert_eq!(
        table(1.5, false, 0.001).count(),
        lesson05_fresnel::lab::table::MAX_TABLE_ROWS
    );
    // Called with a finer step than the flag allows, the table still stops at its cap.
    assert_eq!(
        table(1.5, false, 1.0e-6).count(),
        lesson05_fresnel::lab::table::MAX_TABLE_ROWS
    );
    for bad in [
        &["--table", "--step", "0"][..],
        &["--table", "--step", "1e-300"],
        &["--table", "--step", "1e-9"],
        &["--table", "--step", "0.000999"],
        &["--table", "--step", "-1"],
        &["--table", "--ior", "1e-30"],
        &["--table", "--ior", "-1"],
        &["--table", "--chart"],
        &["--table", "--step", "91"],
        &["--table", "--step", "x"],
        &["--table", "--ior", "0"],
        &["--table", "--ior", "11"],
        &["--table", "--ior", "unobtainium"],
        &["--from-inside"],
        &["--step", "5"],
        &["--fresnel", "fast"],
        &["--glass-shadows", "half"],
    ] {
        let argv = std::iter::once("lesson05_fresnel").chain(bad.iter().copied());
        let err = parse::<Fresnel, _, _>(argv).expect_err(&format!("{bad:?}"));
        assert_eq!(err.exit_code(), 2, "{bad:?}: {err}");
        // A negative value is out of range, not an unknown flag.
        assert!(
            !err.to_string().contains("unexpected argument"),
            "{bad:?}: {err}"
        );
    }
}

/// `--table` needs no scene: it reads neither the scene file nor its map (a missing one is
/// no error), so it prints at once.
#[test]
fn the_table_reads_no_scene() {
    let argv = [
        "lesson05_fresnel",
        "--table",
        "--step",
        "90",
        "--scene",
        "/nonexistent/scene.toml",
    ];
    common::cli::run(parse::<Fresnel, _, _>(argv).unwrap()).unwrap();
}

/// `--chart` checks its three paths before measuring anything: a third one that cannot be
/// written is bad input (exit code 2) found at once, and no chart is written; a name too long
/// for the file system is bad input too. A run that fails writing writes no chart: all or none.
#[test]
fn chart_paths_are_checked_first_and_written_all_or_none() {
    let dir = std::env::temp_dir().join(format!("workbook-l05-paths-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("f_speed.png")).unwrap();
    let out = dir.join("f.png");
    let run = |out: &std::path::Path| {
        let argv = [
            "lesson05_fresnel",
            "--chart",
            "--out",
            out.to_str().unwrap(),
        ];
        let start = std::time::Instant::now();
        let err = common::cli::run(parse::<Fresnel, _, _>(argv).unwrap()).unwrap_err();
        (err, start.elapsed())
    };
    let (err, took) = run(&out);
    assert_eq!(common::cli::exit_code(&err), 2, "{err:#}");
    assert!(
        format!("{err:#}").contains("f_speed.png: it is a folder"),
        "{err:#}"
    );
    assert!(
        took < std::time::Duration::from_millis(500),
        "measured first: {took:?}"
    );
    let mut left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    left.sort();
    assert_eq!(left, ["f_speed.png"], "no chart written");
    let long = dir.join(format!("{}.png", "x".repeat(246)));
    let (err, _) = run(&long);
    assert_eq!(common::cli::exit_code(&err), 2, "{err:#}");
    assert!(format!("{err:#}").contains("bytes long"), "{err:#}");
    let _ = std::fs::remove_dir_all(&dir);
}

fn snapshot(name: &str, lesson: &Fresnel) {
    testkit::snapshot(name, lesson, &default_lesson_scene());
}

#[test]
fn snapshot_default() {
    snapshot("lesson05_fresnel", &Fresnel::default());
}

#[test]
fn snapshot_schlick_naive() {
    snapshot(
        "lesson05_fresnel_schlick_naive",
        &with_model(FresnelModel::SchlickNaive),
    );
}

#[test]
fn snapshot_glass_shadows_transmit() {
    let lesson = Fresnel {
        glass_shadows: GlassShadows::Transmit,
        ..Fresnel::default()
    };
    snapshot("lesson05_fresnel_glass_shadows_transmit", &lesson);
}

#[test]
fn snapshot_thin_walled() {
    let lesson = Fresnel {
        thin_walled: true,
        ..Fresnel::default()
    };
    snapshot("lesson05_fresnel_thin_walled", &lesson);
}

/// The speed chart's accuracy axis, against the numbers the formulas are known for: Schlick
/// within 0.035 through glass, the naive form off by over 0.9 leaving it, and the averaged thin
/// wall overstating R' by about 0.02.
#[test]
fn the_measured_formulas_have_their_known_largest_errors() {
    let costs = lesson05_fresnel::lab::charts::measure_costs();
    let error = |method: &str| {
        let cost = costs.iter().find(|c| c.method == method).unwrap();
        // A few nanoseconds: more than a tenth of one, less than a microsecond.
        assert!(
            cost.nanoseconds > 0.1 && cost.nanoseconds < 1000.0,
            "{cost:?}"
        );
        cost.max_error
    };
    assert_eq!(error("exact"), 0.0);
    assert_eq!(error("thin, per pol."), 0.0);
    assert!((0.03..0.035).contains(&error("schlick")), "{costs:?}");
    assert!(error("schlick-naive") > 0.9, "{costs:?}");
    assert!(
        (0.02..0.025).contains(&error("thin, averaged")),
        "{costs:?}"
    );
}

/// F and G are lesson 05's own keys: no other key of the lesson or the window uses them, and a
/// press steps through the values in the order `--help` lists them.
#[test]
fn the_fresnel_and_shadow_keys_are_distinct_and_cycle() {
    use common::switch::{Key, SwitchSet};
    let keys: Vec<Key> = Fresnel::keys()
        .iter()
        .chain(common::window::COMMON_KEYS.iter())
        .map(|binding| binding.key)
        .collect();
    for (i, key) in keys.iter().enumerate() {
        assert!(!keys[i + 1..].contains(key), "{key:?} twice in {keys:?}");
    }
    let mut lesson = Fresnel::default();
    let mut seen = Vec::new();
    for _ in 0..3 {
        seen.push(lesson.fresnel);
        assert!(lesson.press(Key::F, false));
    }
    use FresnelModel::*;
    assert_eq!(seen, [Exact, Schlick, SchlickNaive]);
    assert_eq!(lesson.fresnel, Exact, "wraps around");
    assert!(lesson.press(Key::G, false));
    assert_eq!(lesson.glass_shadows, GlassShadows::Transmit);
    assert!(
        lesson
            .describe()
            .contains("fresnel exact, glass-shadows transmit")
    );
}

/// The sky generator samples each texel at its centre, in the environment map's own mapping:
/// the direction it uses for texel (i, j) maps back to ((i + ½)/W, (j + ½)/H).
#[test]
fn the_sky_is_sampled_at_texel_centres_of_the_map_s_mapping() {
    use common::environment::EnvironmentMap;
    let (w, h) = (skygen::SKY_WIDTH, skygen::SKY_HEIGHT);
    for (i, j) in [
        (0, 0),
        (w - 1, 0),
        (w / 4, h / 2),
        (w / 2, h - 1),
        (123, 45),
    ] {
        let dir = skygen::texel_direction(i, j, w, h);
        assert!((dir.length() - 1.0).abs() < 1e-6);
        let (u, v) = EnvironmentMap::uv(dir);
        let (du, dv) = (
            u - (i as f32 + 0.5) / w as f32,
            v - (j as f32 + 0.5) / h as f32,
        );
        assert!(
            du.abs() < 1e-5 && dv.abs() < 1e-5,
            "texel ({i}, {j}): {u}, {v}"
        );
    }
    // A quarter across the image looks along +X, the middle along +Z.
    let quarter = skygen::texel_direction(w / 4, h / 2, w, h);
    assert!(quarter.x > 0.99, "{quarter}");
    let middle = skygen::texel_direction(w / 2, h / 2, w, h);
    assert!(middle.z > 0.99, "{middle}");
}

/// The committed `scenes/envmaps/sky.hdr` is what the documented command makes, to within the
/// 8-bit mantissas of the Radiance format (1 part in 128), and the sun is in it at full power.
#[test]
fn the_committed_sky_is_what_make_envmap_writes() {
    use common::environment::EnvironmentMap;
    let path = common::lesson::scenes_dir().join("envmaps/sky.hdr");
    let map = EnvironmentMap::load(&path).unwrap();
    let (w, h) = (skygen::SKY_WIDTH, skygen::SKY_HEIGHT);
    let mut brightest = 0.0f32;
    for j in (0..h).step_by(7) {
        for i in (0..w).step_by(5) {
            let dir = skygen::texel_direction(i, j, w, h);
            let (stored, made) = (map.radiance(dir), skygen::sky_radiance(dir));
            let off = (stored - made).abs().max_element();
            assert!(
                off <= made.max_element() / 64.0 + 1e-6,
                "({i}, {j}): {stored} vs {made}"
            );
            brightest = brightest.max(stored.max_element());
        }
    }
    let sun = skygen::sun_direction();
    assert!(map.radiance(sun).x > 30.0, "{}", map.radiance(sun));
    assert!(brightest > 1.0, "a linear image, not clipped: {brightest}");
}

/// One sun: the map's sun stands where the point light of the scenes in the open air stands.
/// The light is 1,245 units away and the sun infinitely far: from every ball of both scenes
/// they line up within 0.25°, a tenth of the sun's half-angle, and from the origin exactly.
/// (Snell's window scene is lit by a pool light under water, no sun.)
#[test]
fn the_sun_in_the_sky_is_where_the_light_is() {
    let sun = skygen::sun_direction();
    for name in ["lesson05_fresnel.toml", "lesson06_ray_depth.toml"] {
        let scene = testkit::workbook_scene(name);
        for light in &scene.lights {
            let apart = |from: Vec3| {
                let towards = (light.position - from).normalize();
                towards.angle_between(sun).to_degrees()
            };
            assert!(apart(Vec3::ZERO) < 0.01, "{name}: {}°", apart(Vec3::ZERO));
            for ball in &scene.spheres {
                let from = ball.center;
                assert!(apart(from) < 0.25, "{name}: {}° from {from}", apart(from));
            }
            // The sky about the sun is below 3; the disc is 40, times the map's intensity.
            let seen = scene.background.radiance(light.position.normalize());
            assert!(seen.x > 10.0, "{name}: {seen} towards the light");
        }
    }
}

/// `--chart` draws its three files beside `--out` and renders no image of its own.
#[test]
fn chart_writes_three_pngs_beside_out_instead_of_rendering() {
    let dir = std::env::temp_dir().join(format!("workbook-l05-chart-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("fresnel.png");
    let argv = [
        "lesson05_fresnel",
        "--chart",
        "--out",
        out.to_str().unwrap(),
    ];
    common::cli::run(parse::<Fresnel, _, _>(argv).unwrap()).unwrap();
    for part in ["curves", "errors", "speed"] {
        let chart = image::open(dir.join(format!("fresnel_{part}.png"))).unwrap();
        assert!(chart.width() >= 760, "{part}");
    }
    assert!(!out.exists(), "--chart renders no image of its own");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Under a glass surface, looking up beyond the critical angle: one total internal
/// reflection, counted, and the reflected ray sent on down.
#[test]
fn total_internal_reflection_is_counted() {
    let scene = scene(
        r#"
    [camera]
    position = [0.0, -1.0, 0.0]
    look_at  = [1.7320508, 0.0, 0.0]
    vfov     = 10.0
    [background]
    kind  = "constant"
    color = [1.0, 1.0, 1.0]
    [[plane]]
    point    = [0.0, 0.0, 0.0]
    normal   = [0.0, 1.0, 0.0]
    material = "glass"
    [materials.glass]
    kind = "dielectric"
    ior  = 1.5
"#,
    );
    let settings = testkit::settings(1, 1);
    let frame = render_lesson(
        &Fresnel::default(),
        &scene,
        settings,
        &Renderer::new(Some(1)).unwrap(),
    );
    assert_eq!(frame.stats.total_internal_reflections, 1);
    assert_eq!((frame.stats.reflection, frame.stats.refraction), (1, 0));
    assert_eq!(
        frame.pixels[0],
        Vec3::ONE,
        "all of it reflected, into the white"
    );
}

/// The curve and error charts hold the formulas, sampled where they matter: every degree, more
/// densely just below the critical angle, and markers at Brewster's angle (atan(n2/n1): 56.7°
/// entering glass of 1.52, 33.3° leaving it) and at the critical angle (41.1°).
#[test]
fn the_curve_charts_hold_the_formulas_and_their_angles() {
    use common::optics::fresnel;
    let (curves, errors) = lesson05_fresnel::lab::charts::charts();
    assert_eq!(curves.len(), 1);
    let (entering, leaving) = (&curves[0][0], &curves[0][1]);
    let line = |chart: &common::chart::Chart, name: &str| {
        let found = chart.series.iter().find(|s| s.name.starts_with(name));
        found
            .unwrap_or_else(|| panic!("{name} in {}", chart.title))
            .points
            .clone()
    };
    let rs = line(entering, "Rs");
    assert_eq!(rs.len(), 91, "every degree from 0 to 90");
    assert_eq!((rs[0].0, rs[90].0), (0.0, 90.0));
    let at = |degrees: f64| degrees.to_radians().cos() as f32;
    assert_eq!(rs[30].1, fresnel(at(30.0), 1.0, 1.52).rs as f64);
    assert_eq!(
        line(entering, "Rp")[60].1,
        fresnel(at(60.0), 1.0, 1.52).rp as f64
    );
    let brewster = |chart| line(chart, "Brewster")[0].0;
    assert!(
        (brewster(entering) - 56.66).abs() < 0.01,
        "{}",
        brewster(entering)
    );
    assert!(
        (brewster(leaving) - 33.34).abs() < 0.01,
        "{}",
        brewster(leaving)
    );
    let critical = line(leaving, "critical")[0].0;
    assert!((critical - 41.14).abs() < 0.01, "{critical}");
    assert!(
        entering
            .series
            .iter()
            .all(|s| !s.name.starts_with("critical"))
    );
    // Leaving glass: extra points just below the critical angle, in order.
    let exact = line(leaving, "R exact");
    assert!(
        exact
            .iter()
            .any(|&(a, _)| (critical - 0.001 - a).abs() < 1e-9)
    );
    assert!(exact.windows(2).all(|w| w[0].0 <= w[1].0));
    assert!(exact.iter().all(|&(a, _)| a <= 90.0));
    // Entering, the two Schlick forms are one line; leaving, both stop at the critical angle,
    // past which the tracer asks no model. No line hides under another.
    assert!(line(entering, "Schlick = naive").len() == 91);
    assert!(entering.series.iter().all(|s| s.name != "naive Schlick"));
    for name in ["Schlick", "naive Schlick"] {
        let points = line(leaving, name);
        let stops = points.last().unwrap().0;
        assert!((stops - critical).abs() < 1e-9, "{name} stops at {stops}");
        // Every degree from 0 to 41, then the 7 just below the critical angle and itself.
        assert_eq!(points.len(), 42 + 8, "{name}");
    }
    // The errors: Schlick's against exact, 0 at normal incidence, and the thin walls.
    assert_eq!(
        errors.iter().map(Vec::len).collect::<Vec<_>>(),
        [2, 2],
        "errors entering and leaving; thin walls and their difference"
    );
    let schlick = line(&errors[0][0], "Schlick = naive");
    assert_eq!(schlick.len(), 361, "every quarter degree");
    assert!(schlick[0].1 < 1e-6 && schlick.iter().all(|&(_, e)| e < 0.035));
    let naive = line(&errors[0][1], "naive Schlick");
    assert!(
        naive.iter().any(|&(_, e)| e > 0.95),
        "its gap at the critical angle"
    );
    assert!(naive.iter().all(|&(a, _)| a <= critical + 1e-9));
    for chart in curves.iter().chain(&errors).flatten() {
        assert_eq!(common::chart::hidden_series(chart), None, "{}", chart.title);
    }
    // Errors down to a millionth keep their height above the floor that reads 0.
    assert_eq!(
        errors[0][0].y_axis,
        common::chart::Axis::LogOrZero { zero_at: -6 }
    );
    let difference = line(&errors[1][1], "difference");
    assert!(difference.iter().all(|&(_, d)| (-1e-6..0.025).contains(&d)));
}

/// The renders of the speed chart: exact against itself is exact; Schlick done right is
/// closer to it than the naive form; each model's name is its `--fresnel` value.
#[test]
fn the_render_costs_compare_each_model_with_exact() {
    let scene = default_lesson_scene();
    let settings = testkit::settings(96, 54);
    let renderer = Renderer::new(None).unwrap();
    let _task = renderer.task("chart", 0);
    let costs = lesson05_fresnel::lab::charts::render_costs(
        &Fresnel::default(),
        &scene,
        settings,
        &renderer,
    );
    // The chart's progress bar counts its renders right.
    let renders = lesson05_fresnel::lab::charts::chart_renders();
    assert_eq!(renderer.task_renders(), Some(renders));
    let models: Vec<FresnelModel> = costs.iter().map(|c| c.model).collect();
    use FresnelModel::{Exact, Schlick, SchlickNaive};
    assert_eq!(models, [Exact, Schlick, SchlickNaive]);
    assert_eq!((costs[0].mean_error, costs[0].visible), (0.0, 0.0));
    assert!(costs[1].mean_error > 0.0 && costs[1].mean_error < costs[2].mean_error);
    assert!(
        costs[1].visible > 0.0 && costs[1].visible < costs[2].visible,
        "{costs:?}"
    );
    assert!(
        costs[2].visible < 0.2,
        "a fraction of the pixels: {costs:?}"
    );
    assert!(costs.iter().all(|c| c.seconds > 0.0));
    // The mean error is the mean over pixels and channels of |schlick - exact|.
    let render = |fresnel| render_lesson(&with_model(fresnel), &scene, settings, &renderer);
    let (exact, schlick) = (render(Exact), render(Schlick));
    let channels = exact.pixels.len() as f64 * 3.0;
    let mean: f64 = exact
        .pixels
        .iter()
        .zip(&schlick.pixels)
        .map(|(a, b)| (*a - *b).abs().element_sum() as f64)
        .sum::<f64>()
        / channels;
    // (The chart divides each pixel's sum by 3 in f32: equal to a millionth.)
    assert!(
        (costs[1].mean_error - mean).abs() < 1e-6 * mean,
        "{costs:?} vs {mean}"
    );
    let speed = lesson05_fresnel::lab::charts::speed_charts(&[], &costs);
    use common::chart::Axis::LogOrZero;
    assert_eq!(speed[0][0].y_axis, LogOrZero { zero_at: -7 });
    assert_eq!(speed[0][1].y_axis, LogOrZero { zero_at: -6 });
    let names: Vec<&str> = speed[0][1].series.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["exact", "schlick", "schlick-naive"]);
    let points = &speed[0][1].series[2].points;
    assert_eq!(points, &[(costs[2].seconds, costs[2].mean_error)]);
    // Beside the times, the rays: every model traces the same tree, and the chart says so.
    let rays = exact.stats.total() as f64 / exact.pixels.len() as f64;
    assert!(rays > 2.0, "{rays}");
    assert!(costs.iter().all(|c| c.rays_per_pixel == rays), "{costs:?}");
    let title = &speed[0][1].title;
    assert!(
        title.contains(&format!("{rays:.3} rays per pixel each")),
        "{title}"
    );
}

/// The formulas are timed on cosines spread evenly over [0, 1], entering and leaving glass in
/// turn, the same every run.
#[test]
fn the_timing_inputs_cover_every_angle_both_ways() {
    let inputs = lesson05_fresnel::lab::charts::timing_inputs();
    assert_eq!(inputs.len(), 1 << 16);
    assert_eq!(
        inputs,
        lesson05_fresnel::lab::charts::timing_inputs(),
        "fixed"
    );
    let glass = common::optics::refractive_index("glass").unwrap();
    for (i, &(c, n1, n2)) in inputs.iter().enumerate() {
        assert!((0.0..=1.0).contains(&c), "{c}");
        let expected = if i % 2 == 0 {
            (1.0, glass)
        } else {
            (glass, 1.0)
        };
        assert_eq!((n1, n2), expected, "input {i}");
    }
    // Evenly spread: each tenth of [0, 1] holds about a tenth of them.
    for tenth in 0..10 {
        let low = tenth as f32 / 10.0;
        let count = inputs
            .iter()
            .filter(|&&(c, _, _)| c >= low && c < low + 0.1)
            .count();
        let share = count as f64 / inputs.len() as f64;
        assert!((0.09..0.11).contains(&share), "tenth {tenth}: {share}");
    }
    let distinct: std::collections::BTreeSet<u32> = inputs.iter().map(|i| i.0.to_bits()).collect();
    assert!(distinct.len() > inputs.len() * 9 / 10, "{}", distinct.len());
}

/// `make_envmap` writes the sky in the format its extension names, linear in EXR and HDR,
/// sRGB in PNG, and refuses any other with exit code 2.
#[test]
fn make_envmap_writes_each_format_and_refuses_others() {
    use common::environment::EnvironmentMap;
    let dir = std::env::temp_dir().join(format!("workbook-l05-sky-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let sun = skygen::sun_direction();
    let zenith = skygen::sky_radiance(Vec3::Y);
    for (name, format) in [
        ("sky.exr", image::ImageFormat::OpenExr),
        ("sky.HDR", image::ImageFormat::Hdr),
        ("sky.png", image::ImageFormat::Png),
    ] {
        let path = dir.join(name);
        skygen::make_envmap(&path).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(image::guess_format(&bytes).unwrap(), format, "{name}");
        let map = EnvironmentMap::load(&path).unwrap();
        let up = map.radiance(Vec3::Y);
        assert!(
            (up - zenith).abs().max_element() < 0.02,
            "{name}: {up} vs {zenith}"
        );
        let sun_x = map.radiance(sun).x;
        if format == image::ImageFormat::Png {
            assert!(sun_x <= 1.0, "{name}: clipped");
        } else {
            assert!(sun_x > 30.0, "{name}: linear, {sun_x}");
        }
    }
    let err = skygen::make_envmap(&dir.join("sky.jpg")).unwrap_err();
    assert_eq!(common::cli::exit_code(&err), 2, "{err:#}");
    assert!(!dir.join("sky.jpg").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// Radiance over n² is what a ray carries unchanged: a camera under water looking straight
/// up through the flat surface at a sky of radiance L sees `T · (1.333/1)² · L` through it,
/// 1.78 times what the Fresnel weight alone gives (`--n-squared off`: `T · L`), beside the
/// `R · L` the surface reflects. And a ray that goes
/// in and comes out again (a glass ball in air) gets both factors, which cancel.
#[test]
fn radiance_through_a_surface_scales_by_the_square_of_the_indices() {
    let sky = Vec3::new(0.25, 0.5, 0.125);
    let source = WATER_SURFACE.replace("color = [1.0, 1.0, 1.0]", "color = [0.25, 0.5, 0.125]");
    let pool = scene(&source);
    let t = 1.0 - ((1.333f32 - 1.0) / 2.333).powi(2);
    let up = |lesson: &Fresnel| trace(lesson, &pool, Vec3::new(0.0, -1.0, 0.0), Vec3::Y);
    let near = |a: Vec3, b: Vec3| (a - b).abs().max_element() < 1e-5;
    // The surface reflects R = 1 − T of the same sky, below, with no factor.
    let seen = up(&Fresnel::default());
    let expected = (t * 1.333f32.powi(2) + (1.0 - t)) * sky;
    assert!(near(seen, expected), "{seen} against {expected}");
    let off = Fresnel {
        n_squared: common::switch::Toggle::Off,
        ..Fresnel::default()
    };
    assert!(near(up(&off), sky), "{}", up(&off));
    // Lesson 04 weighs nothing by T: the n² factor alone.
    let ray = Ray::camera(Vec3::NEG_Y, Vec3::Y).into_media(pool.media_at(Vec3::NEG_Y));
    let seen = Tir::default().trace(&pool, &ray, &mut RayStats::default());
    assert!(near(seen, 1.333f32.powi(2) * sky), "lesson 04: {seen}");
    // Straight through the middle of a glass ball in air, in front of the same sky: in at
    // (1/1.52)², out at 1.52², so T² L, whatever the switch.
    let ball = scene(&BLACK_GLASS_BALL.replace("tint = [0.0, 0.0, 0.0]", "tint = [1.0, 1.0, 1.0]"));
    let through = |lesson: &Fresnel| trace(lesson, &ball, Vec3::new(0.0, 0.0, 5.0), -Vec3::Z);
    assert!(near(through(&Fresnel::default()), through(&off)));
}

/// The tint is the medium's: it colours the light that crosses the glass, once for each
/// crossing, and not the light reflected off the outside. Straight through the middle of a
/// ball in front of a white sky, a path in a solid ball crosses it once and once more for each
/// bounce inside: tinted (0.5, 1, 1), red brings back what the black ball reflects plus
/// `T² Σ R^k 0.5^(k+1)` over the k bounces inside (up to the depth limit), where the clear
/// ball gives `T² Σ R^k`. A thin wall tints at each wall: a quarter of what the clear ball lets
/// through. And the floor in the glass ball's shadow (`--glass-shadows transmit`) gets half
/// the red light it gets through clear glass: the straight shadow ray crosses the glass once.
#[test]
fn the_tint_weighs_each_crossing_of_the_light_through_glass() {
    let half_red = Vec3::new(0.5, 1.0, 1.0);
    let tinted = |tint: Vec3| {
        let mut scene = scene(BLACK_GLASS_BALL);
        for material in &mut scene.materials {
            if let common::material::Material::Dielectric(glass) = material {
                glass.tint = tint;
            }
        }
        scene
    };
    // Head-on at 1.5, the same R in and out; the ray inside at depth d meets a surface at
    // depth d < MAX_DEPTH only, so it bounces inside at most MAX_DEPTH − 2 times.
    let r = common::optics::fresnel(1.0, 1.0, 1.5).reflectance();
    let bounces = 0..=lesson05_fresnel::MAX_DEPTH as i32 - 2;
    let series = |t: f32| -> f32 { bounces.clone().map(|k| r.powi(k) * t.powi(k + 1)).sum() };
    for thin_walled in [false, true] {
        let lesson = Fresnel {
            thin_walled,
            ..Fresnel::default()
        };
        let centre = |tint: Vec3| {
            let ball = lesson.prepare_scene(&tinted(tint)).into_owned();
            trace(&lesson, &ball, Vec3::new(0.0, 0.0, 5.0), -Vec3::Z)
        };
        let reflected = centre(Vec3::ZERO);
        let clear = centre(Vec3::ONE);
        let red = centre(half_red);
        assert!(
            clear.x - reflected.x > 0.8,
            "thin walled {thin_walled}: {clear}"
        );
        assert_eq!(red.y, clear.y, "thin walled {thin_walled}");
        let kept = if thin_walled {
            0.25
        } else {
            series(0.5) / series(1.0)
        };
        let expected = reflected.x + kept * (clear.x - reflected.x);
        assert!(
            (red.x - expected).abs() < 1e-5,
            "thin walled {thin_walled}: {red} against {expected}"
        );
    }

    let transmit = Fresnel {
        glass_shadows: GlassShadows::Transmit,
        ..Fresnel::default()
    };
    let clear = default_lesson_scene();
    let mut unlit = clear.clone();
    unlit.lights.clear();
    let glass = clear.spheres[0];
    let mut red_glass = clear.clone();
    match &mut red_glass.materials[glass.material.0 as usize] {
        common::material::Material::Dielectric(glass) => glass.tint = half_red,
        other => panic!("sphere 0 is glass, not {other:?}"),
    }
    let point = shadow_of(&clear, glass.center) + Vec3::new(0.0, 0.01, 0.0);
    let lit_red = |scene: &Scene| trace(&transmit, scene, point, -Vec3::Y).x;
    let ambient = lit_red(&unlit);
    let (through_clear, through_red) = (lit_red(&clear) - ambient, lit_red(&red_glass) - ambient);
    assert!(through_clear > 0.02, "{through_clear}");
    assert!(
        (through_red - 0.5 * through_clear).abs() < 1e-4 * through_clear.max(1.0),
        "{through_red} against half of {through_clear}"
    );
}

/// `--scale` and `--intersection` reach the scene the tracer sees, alone and together.
#[test]
fn the_scene_is_prepared_at_the_scale_and_intersection_asked() {
    testkit::assert_prepares_scale_and_intersection::<Fresnel>();
}

/// A ball of the index around it reflects nothing (R = 0 at every angle): the reflected ray it
/// would spawn at each crossing could add nothing, so it is not cast but counted in
/// `zero_weight`, one per refracted ray; and the ball does not show: the picture is the one
/// without it, to rounding (its refracted rays go on in their own directions).
#[test]
fn rays_of_weight_zero_are_counted_not_cast_and_change_nothing() {
    let lesson = Fresnel::default();
    let with = testkit::render(&lesson, &testkit::invisible_ball(true), SMALL);
    let without = testkit::render(&lesson, &testkit::invisible_ball(false), SMALL);
    assert!(with.stats.refraction > 0, "the ball is in view");
    assert_eq!(with.stats.reflection, 0);
    assert_eq!(with.stats.zero_weight, with.stats.refraction);
    assert_eq!(without.stats.zero_weight, 0);
    let off = testkit::largest_difference(&with, &without);
    assert!(off < 1e-5, "the ball shows: {off}");
    // In the glass of water the air above the water is of vacuum's index: a ray crossing its
    // surface from the room reflects nothing there.
    let water = testkit::workbook_scene("glass_of_water.toml");
    let frame = testkit::render(&lesson, &water, SMALL);
    assert!(frame.stats.zero_weight > 0, "{:?}", frame.stats);
}
