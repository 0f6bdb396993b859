//! The measurements the texts quote, each by name (`lessons/numbers.toml` says which text
//! quotes which). Each renders a lesson or asks the workbook's own functions, as a student
//! running the command the text gives would see it.

use std::collections::BTreeMap;
use std::sync::Mutex;

use common::compare::{Shown, difference};
use common::lesson::{Lesson, default_scene};
use common::render::{Frame, RenderSettings};
use common::scene::Scene;

fn settings(width: u32, height: u32) -> RenderSettings {
    RenderSettings {
        width,
        height,
        spp: 1,
    }
}

/// A lesson's default size, as `cargo run -p lessonNN_*` renders it.
const DEFAULT: RenderSettings = RenderSettings {
    width: 960,
    height: 540,
    spp: 1,
};

/// `L` with the switches `args`, rendered on its default scene at `size`.
fn render<L: Lesson>(args: &[&str], size: RenderSettings) -> Frame {
    let lesson = testkit::cli::<L>(args).lesson;
    testkit::render(&lesson, &scene::<L>(), size)
}

fn scene<L: Lesson>() -> Scene {
    testkit::load(&default_scene::<L>())
}

/// The share of the pixels showing the material `name` whose rays hit their own surface, in
/// `L` at `size`.
fn acne_share_on<L: Lesson + Default>(name: &str, size: RenderSettings) -> f64 {
    let scene = scene::<L>();
    let frame = testkit::render(&L::default(), &scene, size);
    let object = testkit::object_with_material(&scene, name).expect("the material is shown");
    let on = testkit::pixels_showing(&scene, object, size);
    let shown = on.iter().filter(|&&o| o).count();
    let acne = on
        .iter()
        .zip(&frame.acne)
        .filter(|(o, a)| **o && **a)
        .count();
    acne as f64 / shown as f64
}

/// `L` with the switches `args`, rendered on `scene` at `size`.
fn render_on<L: Lesson>(args: &[&str], scene: &Scene, size: RenderSettings) -> Frame {
    let lesson = testkit::cli::<L>(args).lesson;
    testkit::render(&lesson, scene, size)
}

/// Lesson 02's telephoto scene at `ratio` radii (as `--sweep` moves it there; `None`: as its
/// file gives it, 3000 radii) with `--offset scaled` and `--intersection intersection` at
/// 960x540: the share of pixels with acne, and the share more than the sweep's 8 levels from
/// its reference (`scaled`, `stable`, 100 radii).
fn telephoto_shares(intersection: &str, ratio: Option<f32>) -> (f64, f64) {
    use lesson02_epsilon::Switches as L02;
    use lesson02_epsilon::lab::sweep::{
        REFERENCE_RATIO, TELEPHOTO_SCENE, VISIBLE_DIFFERENCE, telephoto,
    };
    let source = testkit::workbook_scene(TELEPHOTO_SCENE);
    let shown = |intersection: &str, ratio: Option<f32>| {
        let args = ["--offset", "scaled", "--intersection", intersection];
        let scene = ratio.map_or_else(|| source.clone(), |ratio| telephoto(&source, ratio));
        render_on::<L02>(&args, &scene, DEFAULT)
    };
    static REFERENCE: std::sync::OnceLock<image::RgbImage> = std::sync::OnceLock::new();
    let reference = REFERENCE
        .get_or_init(|| common::image_io::to_rgb8(&shown("stable", Some(REFERENCE_RATIO)), false));
    let frame = shown(intersection, ratio);
    let image = common::image_io::to_rgb8(&frame, false);
    let differing = common::snapshot::compare(&image, reference, VISIBLE_DIFFERENCE)
        .expect("the same size")
        .differing_pixels;
    let pixels = frame.pixels.len() as f64;
    (acne_share(&frame), differing as f64 / pixels)
}

/// Tree rays per camera ray of lesson 06's diamond rendered on its own (the scene without the
/// other spheres) at `--max-depth 20`, 960x540, with its bubble or without.
fn diamond_alone(bubble: bool) -> f64 {
    use lesson06_ray_depth::Switches as L06;
    let mut scene = scene::<L06>();
    let kept: Vec<&str> = if bubble {
        vec!["diamond", "air"]
    } else {
        vec!["diamond"]
    };
    let names = scene.material_names.clone();
    scene
        .spheres
        .retain(|s| kept.contains(&names[s.material.0 as usize].as_str()));
    tree_rays_per_camera_ray(&render_on::<L06>(&["--max-depth", "20"], &scene, DEFAULT))
}

/// The mean grey level (of the three sRGB channels) of the last 10 pixels inside Snell's window
/// on the centre row's right, in lesson 05's window scene at 540x540 with `--fresnel model`,
/// as lessons/pictures.sh renders it. The window's edge is where the view ray is the critical
/// angle of water into vacuum from straight up.
fn window_edge_grey(model: &str) -> f64 {
    use lesson05_fresnel::Switches as L05;
    let scene = testkit::workbook_scene("lesson05_window.toml");
    let size = settings(540, 540);
    let frame = render_on::<L05>(&["--fresnel", model], &scene, size);
    let image = common::image_io::to_rgb8(&frame, false);
    let water = common::optics::refractive_index("water").expect("water");
    let critical = common::optics::critical_angle(water, 1.0).expect("water is denser") as f64;
    let half = 0.5 * size.width as f64;
    let radius = critical.tan() / (0.5 * scene.camera.vfov as f64).to_radians().tan() * half;
    // Pixel x's centre is x + 0.5 - half from the middle.
    let last_inside = (half + radius - 0.5).floor() as u32;
    let row = size.height / 2;
    let levels: Vec<f64> = (last_inside - 9..=last_inside)
        .map(|x| {
            image
                .get_pixel(x, row)
                .0
                .iter()
                .map(|&c| c as f64)
                .sum::<f64>()
                / 3.0
        })
        .collect();
    levels.iter().sum::<f64>() / levels.len() as f64
}

/// One step of an `f32` at `x`: the distance to the next larger one.
fn ulp(x: f32) -> f64 {
    (f32::from_bits(x.to_bits() + 1) - x) as f64
}

/// The share of the pixels of lesson 02's default frame with the switches `args` at 960x540
/// that differ from `--offset scaled`'s at scale 1 by more than 8 levels, as `--sweep`
/// measures it.
fn lesson02_differ(args: &[&str]) -> f64 {
    use lesson02_epsilon::Switches as L02;
    use lesson02_epsilon::lab::sweep::VISIBLE_DIFFERENCE;
    let shown = |args: &[&str]| common::image_io::to_rgb8(&render::<L02>(args, DEFAULT), false);
    static REFERENCE: std::sync::OnceLock<image::RgbImage> = std::sync::OnceLock::new();
    let reference = REFERENCE.get_or_init(|| shown(&["--offset", "scaled"]));
    let differing = common::snapshot::compare(&shown(args), reference, VISIBLE_DIFFERENCE)
        .expect("the same size")
        .differing_pixels;
    differing as f64 / (DEFAULT.width * DEFAULT.height) as f64
}

/// The share of a frame's pixels with acne.
fn acne_share(frame: &Frame) -> f64 {
    frame.acne_pixels() as f64 / frame.pixels.len() as f64
}

/// Rays of the tree (camera, reflected and refracted rays, not shadow rays) a camera ray, as
/// lesson 06's `--chart` counts them.
fn tree_rays_per_camera_ray(frame: &Frame) -> f64 {
    let stats = &frame.stats;
    (stats.camera + stats.reflection + stats.refraction) as f64 / stats.camera as f64
}

/// Rays cast a camera ray.
fn rays_per_camera_ray(frame: &Frame) -> f64 {
    frame.stats.total() as f64 / frame.stats.camera as f64
}

/// Lesson 05's mean absolute difference from exact Fresnel, in linear radiance, with
/// `--fresnel model` at 480x270.
fn fresnel_error(model: &str) -> f64 {
    use lesson05_fresnel::Switches as L05;
    let size = settings(480, 270);
    let exact = render::<L05>(&[], size);
    let approximate = render::<L05>(&["--fresnel", model], size);
    difference(
        &Shown::new(&exact),
        &Shown::new(&approximate),
        "exact",
        model,
    )
    .mean_abs
}

/// Total internal reflections in lesson 04 at 960x540, of a glass ball floating half in
/// water, of priority `priority` over the water's 0.
fn tir_half_in_water(priority: i16) -> f64 {
    let scene = testkit::ball_half_in_water(Some(("\"glass\"", priority)));
    let frame = testkit::render(&lesson04_tir::Switches::default(), &scene, DEFAULT);
    frame.stats.total_internal_reflections as f64
}

/// Snell's window's radius over the picture's half-height in lesson 04's default scene:
/// `tan θc / tan(vfov / 2)`, θc of water into vacuum.
fn snells_window_share() -> f64 {
    let scene = scene::<lesson04_tir::Switches>();
    let water = common::optics::refractive_index("water").expect("water");
    let critical = common::optics::critical_angle(water, 1.0).expect("water is denser") as f64;
    critical.tan() / (0.5 * scene.camera.vfov as f64).to_radians().tan()
}

/// Angles from 0 to 90 degrees in thousandths, as cosines.
fn angles() -> impl Iterator<Item = (f64, f32)> {
    (0..=90_000).map(|i| {
        let degrees = i as f64 / 1000.0;
        (degrees, degrees.to_radians().cos() as f32)
    })
}

/// The largest of `error` over [`angles`], and the angle in degrees where it is.
fn largest(error: impl Fn(f32) -> f32) -> (f64, f64) {
    angles()
        .map(|(degrees, cos)| (error(cos) as f64, degrees))
        .filter(|(e, _)| e.is_finite())
        .fold((f64::MIN, 0.0), |a, b| if b.0 > a.0 { b } else { a })
}

/// A number lesson 05's text gives of the formulas in `common::optics`.
fn optics_number(name: &str) -> f64 {
    use common::optics::{
        fresnel, normal_reflectance, refractive_index, schlick, schlick_naive, thin_wall_fresnel,
        thin_wall_reflectance,
    };
    let ior = |name| refractive_index(name).expect("in the table");
    let (glass, water, diamond) = (ior("glass"), ior("water"), ior("diamond"));
    let cos = |degrees: f32| degrees.to_radians().cos();
    let exact = |c, n1, n2| fresnel(c, n1, n2).reflectance();
    let schlick_error = |n: f32| largest(|c| (schlick(c, 1.0, n) - exact(c, 1.0, n)).abs()).0;
    let thin_wall_error = || {
        largest(|c| thin_wall_reflectance(exact(c, 1.0, glass)) - thin_wall_fresnel(c, 1.0, glass))
    };
    // Through a ball in one plane of incidence at 80 degrees, in and out.
    let at_80 = fresnel(cos(80.0), 1.0, glass);
    let through_each =
        |f: common::optics::Fresnel| 0.5 * ((1.0 - f.rs).powi(2) + (1.0 - f.rp).powi(2)) as f64;
    let through_averaged = |f: common::optics::Fresnel| (f.transmittance() as f64).powi(2);
    let polarisation_error = || {
        largest(|c| {
            let f = fresnel(c, 1.0, glass);
            (through_each(f) - through_averaged(f)) as f32
        })
    };
    let head_on_shadow = |n: f32| 1.0 - (1.0 - normal_reflectance(1.0, n) as f64).powi(2);
    match name {
        "r0_water" => normal_reflectance(1.0, water) as f64,
        "r0_glass" => normal_reflectance(1.0, glass) as f64,
        "r0_diamond" => normal_reflectance(1.0, diamond) as f64,
        "brewster_glass" => (glass as f64).atan().to_degrees(),
        "schlick_error_glass" => schlick_error(glass),
        "schlick_error_water" => schlick_error(water),
        "schlick_error_diamond" => schlick_error(diamond),
        "exact_leaving_glass_at_41" => exact(cos(41.0), glass, 1.0) as f64,
        "naive_leaving_glass_at_41" => schlick_naive(cos(41.0), glass, 1.0) as f64,
        "naive_error_leaving_glass" => {
            largest(|c| exact(c, glass, 1.0) - schlick_naive(c, glass, 1.0)).0
        }
        "thin_wall_error_glass" => thin_wall_error().0,
        "thin_wall_error_glass_angle" => thin_wall_error().1,
        "rs_glass_80" => at_80.rs as f64,
        "rp_glass_80" => at_80.rp as f64,
        "through_each_polarisation_80" => through_each(at_80),
        "through_averaged_80" => through_averaged(at_80),
        "polarisation_error_80" => through_each(at_80) - through_averaged(at_80),
        "polarisation_error_largest" => polarisation_error().0,
        "polarisation_error_angle" => polarisation_error().1,
        "head_on_shadow_glass" => head_on_shadow(glass),
        "head_on_shadow_diamond" => head_on_shadow(diamond),
        other => panic!("no optics number {other:?}"),
    }
}

/// How lesson 05's default frame with `--fresnel model` differs from exact Fresnel's, as
/// its PNGs show them: the share of pixels more than 2 levels apart, and of those the shares
/// brighter and darker.
fn differ_from_exact(model: &str) -> (f64, f64, f64) {
    use lesson05_fresnel::Switches as L05;
    let exact = common::image_io::to_rgb8(&render::<L05>(&[], DEFAULT), false);
    let other = common::image_io::to_rgb8(&render::<L05>(&["--fresnel", model], DEFAULT), false);
    let (mut differ, mut brighter, mut darker) = (0u64, 0u64, 0u64);
    for (a, b) in exact.pixels().zip(other.pixels()) {
        let apart = (0..3).map(|i| a[i].abs_diff(b[i])).max().unwrap_or(0);
        if apart > common::compare::DIFFER_LEVELS {
            differ += 1;
            let sum = |p: &image::Rgb<u8>| p.0.iter().map(|&c| c as i32).sum::<i32>();
            match sum(b).cmp(&sum(a)) {
                std::cmp::Ordering::Greater => brighter += 1,
                std::cmp::Ordering::Less => darker += 1,
                std::cmp::Ordering::Equal => {}
            }
        }
    }
    let pixels = (exact.width() * exact.height()) as f64;
    (
        differ as f64 / pixels,
        brighter as f64 / differ.max(1) as f64,
        darker as f64 / differ.max(1) as f64,
    )
}

/// A number of lesson 06's `--chart`, measured as the chart measures it (once): `error_at_D`
/// and `rays_at_D` at depth D, `weight_error_W` and `weight_rays_W` at minimum weight W.
fn chart_number(name: &str) -> f64 {
    use lesson06_ray_depth::lab::charts::{
        DEPTHS_CHARTED, DepthChart, MIN_WEIGHTS, RENDER_SIZE, measure_depths,
    };
    static CHART: std::sync::OnceLock<DepthChart> = std::sync::OnceLock::new();
    let chart = CHART.get_or_init(|| {
        let scene = scene::<lesson06_ray_depth::Switches>();
        let renderer = common::render::Renderer::new(None).unwrap();
        let lesson = lesson06_ray_depth::Switches::default();
        measure_depths(
            &lesson,
            &scene,
            RENDER_SIZE,
            &renderer,
            DEPTHS_CHARTED,
            &MIN_WEIGHTS,
        )
    });
    let (what, at) = name.rsplit_once('_').expect("a quantity and where");
    let at: f64 = at.parse().expect("a depth or a weight");
    let point = match what {
        "error_at" | "rays_at" => &chart.depths[at as usize],
        _ => chart
            .weighted
            .iter()
            .find(|p| (p.min_weight as f64 - at).abs() < 1e-9)
            .expect("a weight the chart measures"),
    };
    match what {
        "error_at" | "weight_error" => point.error,
        "rays_at" | "weight_rays" => point.tree_rays,
        other => panic!("no chart quantity {other:?}"),
    }
}

/// The measurement called `name`, measured once however many quotes give it.
///
/// # Panics
/// For a name that measures nothing: a quote must name one of these.
pub fn measured(name: &str) -> f64 {
    static DONE: Mutex<BTreeMap<String, f64>> = Mutex::new(BTreeMap::new());
    if let Some(&value) = DONE.lock().unwrap().get(name) {
        return value;
    }
    let value = measure(name);
    DONE.lock().unwrap().insert(name.to_string(), value);
    value
}

fn measure(name: &str) -> f64 {
    use lesson01_mirror::Switches as L01;
    use lesson02_epsilon::Switches as L02;
    use lesson04_tir::Switches as L04;
    use lesson05_fresnel::Switches as L05;
    use lesson06_ray_depth::Switches as L06;
    let small = settings(160, 90);
    match name {
        "lesson01.self_hits_160x90" => render::<L01>(&[], small).stats.self_hits as f64,
        "lesson01.acne_pixels_160x90" => render::<L01>(&[], small).acne_pixels() as f64,
        "lesson01.reflections_160x90" => render::<L01>(&[], small).stats.reflection as f64,
        "lesson02.reflections_160x90" => render::<L02>(&[], small).stats.reflection as f64,
        "lesson01.reflections_over_lesson02_160x90" => {
            measured("lesson01.reflections_160x90") / measured("lesson02.reflections_160x90")
        }
        "lesson01.mirror_acne_160x90" => acne_share_on::<L01>("chrome", small),
        "lesson01.mirror_acne" => acne_share_on::<L01>("chrome", DEFAULT),
        "lesson02.acne_fixed_1e-5_at_1e3" => acne_share(&render::<L02>(
            &["--scale", "1e3", "--offset", "fixed", "--epsilon", "1e-5"],
            DEFAULT,
        )),
        "lesson02.acne_fixed_0_at_1e3" => acne_share(&render::<L02>(
            &["--scale", "1e3", "--offset", "fixed", "--epsilon", "0"],
            DEFAULT,
        )),
        "lesson02.mirror_srgb" => {
            // The mirror's 0.9 of the sky's lower half at its darkest, 0.7.
            common::image_io::srgb_encode(0.9 * 0.7) as f64
        }
        "lesson02.sweep_renders" => lesson02_epsilon::lab::sweep::run_sweep_renders() as f64,
        "lesson02.telephoto_radius_in_ulps_at_1e5" => {
            let source = testkit::workbook_scene(lesson02_epsilon::lab::sweep::TELEPHOTO_SCENE);
            let scene = lesson02_epsilon::lab::sweep::telephoto(&source, 1e5);
            // The rays start at the camera, which stays where it was: their hit points are
            // only as fine as the camera's coordinates.
            let largest = scene.camera.position.abs().max_element();
            let ulp = f32::from_bits(largest.to_bits() + 1) - largest;
            (scene.spheres[0].radius / ulp) as f64
        }
        // Lesson 05's text compares the two on its own scene.
        "lesson04.rays_on_lesson05_scene" => {
            let lesson = testkit::cli::<L04>(&[]).lesson;
            testkit::render(&lesson, &scene::<L05>(), DEFAULT)
                .stats
                .total() as f64
        }
        "lesson05.rays" => render::<L05>(&[], DEFAULT).stats.total() as f64,
        "lesson05.rays_at_depth_8" => render::<L05>(&[], DEFAULT).stats.by_depth[8] as f64,
        "lesson05.rays_per_pixel_480x270" => {
            let frame = render::<L05>(&[], settings(480, 270));
            frame.stats.total() as f64 / frame.pixels.len() as f64
        }
        "lesson05.schlick_mean_abs_480x270" => fresnel_error("schlick"),
        "lesson05.schlick_naive_mean_abs_480x270" => fresnel_error("schlick-naive"),
        "water.n_squared" => {
            let water = common::optics::refractive_index("water").expect("water");
            (water * water) as f64
        }
        "lesson06.rays_per_camera_ray_depth_48_32x18" => {
            rays_per_camera_ray(&render::<L06>(&["--max-depth", "48"], settings(32, 18)))
        }
        "lesson04.tir_half_in_water_equal_priority" => tir_half_in_water(0),
        "lesson04.tir_half_in_water_ball_first" => tir_half_in_water(1),
        "lesson04.tir_160x90" => render::<L04>(&[], small).stats.total_internal_reflections as f64,
        "lesson04.tir_160x90_tir_off" => {
            let frame = render::<L04>(&["--tir", "off"], small);
            frame.stats.total_internal_reflections as f64
        }
        "lesson04.tir_160x90_more_with_tir_on" => {
            measured("lesson04.tir_160x90") - measured("lesson04.tir_160x90_tir_off")
        }
        "lesson04.shadow_160x90" => render::<L04>(&[], small).stats.shadow as f64,
        "lesson04.shadow_160x90_tir_off" => {
            render::<L04>(&["--tir", "off"], small).stats.shadow as f64
        }
        offset if offset.starts_with("lesson03.refraction_offset.") => {
            // lesson03.refraction_offset.<offset>.<count>
            let mut parts = offset.split('.').skip(2);
            let (offset, count) = (parts.next().unwrap(), parts.next().unwrap());
            let frame =
                render::<lesson03_snell::Switches>(&["--refraction-offset", offset], DEFAULT);
            match count {
                "self_hits" => frame.stats.self_hits as f64,
                "acne_pixels" => frame.acne_pixels() as f64,
                "refraction" => frame.stats.refraction as f64,
                "tir_events" => frame.stats.total_internal_reflections as f64,
                other => panic!("no count {other:?}"),
            }
        }
        "lesson04.window_radius_share" => snells_window_share(),
        "lesson04.window_radius_pixels_160x90" => snells_window_share() * 45.0,
        ior if ior.starts_with("ior.") => {
            common::optics::refractive_index(&ior["ior.".len()..]).expect("in the table") as f64
        }
        critical if critical.starts_with("critical.") => {
            // critical.<medium>.<medium beyond>, in degrees
            let mut media = critical["critical.".len()..].split('.');
            let mut ior = || common::optics::refractive_index(media.next().unwrap()).unwrap();
            let (n1, n2) = (ior(), ior());
            common::optics::critical_angle(n1, n2)
                .expect("denser")
                .to_degrees() as f64
        }
        "lesson04.air_for_vacuum_largest_change" => {
            // How much each critical angle of the table grows when the far side is air.
            let air = common::optics::refractive_index("air").unwrap();
            common::optics::REFRACTIVE_INDICES
                .iter()
                .filter_map(|&(_, n)| {
                    let into_air = common::optics::critical_angle(n, air)?;
                    let into_vacuum = common::optics::critical_angle(n, 1.0)?;
                    Some((into_air - into_vacuum).to_degrees() as f64)
                })
                .fold(0.0, f64::max)
        }
        "lesson04.entering_glass_sine_ratio" => {
            1.0 / common::optics::refractive_index("glass").unwrap() as f64
        }
        "lesson04.bubble_mirror_radius" => {
            let water = common::optics::refractive_index("water").unwrap();
            common::optics::critical_angle(water, 1.0).unwrap().sin() as f64
        }
        "lesson04.bubble_mirror_area" => {
            let sine = measured("lesson04.bubble_mirror_radius");
            1.0 - sine * sine
        }
        "lesson04.camera_depth" => {
            let scene = scene::<L04>();
            (scene.planes[0].point - scene.camera.position).y as f64
        }
        optics if optics.starts_with("optics.") => optics_number(&optics["optics.".len()..]),
        "lesson05.table_rows" => lesson05_fresnel::lab::table::MAX_TABLE_ROWS as f64,
        "lesson05.naive_differ" => differ_from_exact("schlick-naive").0,
        "lesson05.naive_brighter" => differ_from_exact("schlick-naive").1,
        "lesson05.naive_darker" => differ_from_exact("schlick-naive").2,
        "lesson05.schlick_differ" => differ_from_exact("schlick").0,
        "lesson01.reflections_1920x1080" => {
            render::<L01>(&[], settings(1920, 1080)).stats.reflection as f64
        }
        "lesson02.reflections_1920x1080" => {
            render::<L02>(&[], settings(1920, 1080)).stats.reflection as f64
        }
        "lesson01.reflections_over_lesson02_1920x1080" => {
            measured("lesson01.reflections_1920x1080") / measured("lesson02.reflections_1920x1080")
        }
        depth if depth.starts_with("lesson06.rays_per_camera_ray_480x270_depth_") => {
            let depth = &depth["lesson06.rays_per_camera_ray_480x270_depth_".len()..];
            tree_rays_per_camera_ray(&render::<L06>(&["--max-depth", depth], settings(480, 270)))
        }
        chart if chart.starts_with("lesson06.chart.") => {
            chart_number(&chart["lesson06.chart.".len()..])
        }
        "lesson06.full_tree_depth_16" => lesson06_ray_depth::full_tree_rays(16) as f64,
        "lesson06.growth_at_depth_16" => {
            let frame = render::<L06>(&["--max-depth", "16"], settings(480, 270));
            frame.stats.by_depth[16] as f64 / frame.stats.by_depth[15] as f64
        }
        at_960 if at_960.starts_with("lesson06.960x540_depth_") => {
            // lesson06.960x540_depth_<depth>.<count>
            let (depth, count) = at_960["lesson06.960x540_depth_".len()..]
                .split_once('.')
                .unwrap();
            let frame = render::<L06>(&["--max-depth", depth], DEFAULT);
            match count {
                "rays" => frame.stats.total() as f64,
                "out_of_depth" => frame.stats.out_of_depth as f64,
                other => panic!("no count {other:?}"),
            }
        }
        sized if sized.starts_with("rays.") => {
            // rays.<lesson01|lesson02>.<width>x<height>
            let mut parts = sized["rays.".len()..].split('.');
            let lesson = parts.next().unwrap();
            let (width, height) = parts.next().unwrap().split_once('x').unwrap();
            let size = settings(width.parse().unwrap(), height.parse().unwrap());
            let frame = match lesson {
                "lesson01" => render::<L01>(&[], size),
                "lesson02" => render::<L02>(&[], size),
                other => panic!("no lesson {other:?} here"),
            };
            frame.stats.total() as f64
        }
        "lesson06.rays_480x270" => render::<L06>(&[], settings(480, 270)).stats.total() as f64,
        tele if tele.starts_with("lesson02.telephoto_") => {
            // lesson02.telephoto_<intersection>_<ratio|as-file>.<acne|differ>
            let (which, share) = tele["lesson02.telephoto_".len()..].split_once('.').unwrap();
            let (intersection, ratio) = which.split_once('_').unwrap();
            let ratio = (ratio != "as-file").then(|| ratio.parse().unwrap());
            let (acne, differ) = telephoto_shares(intersection, ratio);
            match share {
                "acne" => acne,
                "differ" => differ,
                other => panic!("no share {other:?}"),
            }
        }
        "lesson06.diamond_alone_with_bubble" => diamond_alone(true),
        "lesson06.diamond_alone_without_bubble" => diamond_alone(false),
        "lesson05.window_edge_grey_naive" => window_edge_grey("schlick-naive"),
        "lesson05.window_edge_grey_exact" => window_edge_grey("exact"),
        "lesson01.mirror_pixels_per_acne_pixel" => 1.0 / measured("lesson01.mirror_acne"),
        "lesson06.furnace_head_on_r" => common::optics::normal_reflectance(1.0, 1.5) as f64,
        loss if loss.starts_with("lesson06.furnace_head_on_loss_depth_") => {
            // What a glass ball (1.5) in lesson 06's furnace loses head-on, traced to depth D
            // with black beyond: T·R^(D−1).
            let depth: i32 = loss["lesson06.furnace_head_on_loss_depth_".len()..]
                .parse()
                .unwrap();
            let r = measured("lesson06.furnace_head_on_r");
            (1.0 - r) * r.powi(depth - 1)
        }
        // Constants the texts quote, read where the code defines them.
        "common.differ_levels" => common::compare::DIFFER_LEVELS as f64,
        "lesson02.visible_difference" => lesson02_epsilon::lab::sweep::VISIBLE_DIFFERENCE as f64,
        "lesson05.max_depth" => lesson05_fresnel::MAX_DEPTH as f64,
        "lesson01.pixels_160x90" => render::<L01>(&[], small).pixels.len() as f64,
        // The largest f32 whose square does not overflow.
        "f32.largest_square_root" => (f32::MAX as f64).sqrt(),
        "f32.ulp_10000" => ulp(10_000.0),
        "f32.ulp_16384" => ulp(16_384.0),
        "lesson02.ulps_step_near_zero_at_1e-4" => {
            // `--offset ulps` near zero steps by a fixed amount; at scale 1e-4, in units of
            // the original scene.
            let point = common::Vec3::ZERO;
            let moved = common::ray::offset_ulps(point, common::Vec3::Y, common::Vec3::Y);
            (moved - point).length() as f64 / 1e-4
        }
        "lesson02.ulps_differ_at_1e-4" => lesson02_differ(&["--offset", "ulps", "--scale", "1e-4"]),
        "lesson02.fixed_1e-3_largest_differ_1_to_1e3" => ["1", "1e1", "1e2", "1e3"]
            .iter()
            .map(|scale| {
                lesson02_differ(&["--offset", "fixed", "--epsilon", "1e-3", "--scale", scale])
            })
            .fold(0.0, f64::max),
        "sky.half_texel_degrees" => {
            // Half a texel of the workbook's sky map, in degrees of azimuth.
            let path = common::lesson::scenes_dir().join("envmaps/sky.hdr");
            let (width, _) = image::image_dimensions(&path).expect("the sky map");
            0.5 * 360.0 / width as f64
        }
        "sky.width" => {
            let path = common::lesson::scenes_dir().join("envmaps/sky.hdr");
            image::image_dimensions(&path).expect("the sky map").0 as f64
        }
        "window.cap_share" => common::window::text::CAP_SHARE as f64,
        unknown => panic!("no measurement called {unknown:?}"),
    }
}
