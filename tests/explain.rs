//! `--explain`'s ray trees, checked against what they explain on every lesson's default scene:
//! the value is the render's own pixel, the tree is shaped as the lessons cast it, and the
//! light that enters it (the sky each escaping ray sees, each light a shadow ray finds, each
//! matte surface's ambient light, the light a ray not cast stands for), each times the weight
//! `--explain` measured for its ray, adds up to the pixel; and every line of the printed tree
//! fits a terminal of [`COLUMNS`].

use common::Vec3;
use common::cli::{exit_code, run};
use common::explain::{CannotExplain, Explanation, MAX_QUERIES, Node, Reached, Surface, explain};
use common::lesson::{Lesson, default_scene, render_lesson};
use common::material::Material;
use common::ray::RayKind;
use common::render::{RenderSettings, Renderer};
use common::scene::Scene;
use lesson01_mirror::Switches as Mirror;
use lesson02_epsilon::Switches as Epsilon;
use lesson03_snell::Switches as Snell;
use lesson04_tir::Switches as Tir;
use lesson05_fresnel::Switches as Fresnel;
use lesson06_ray_depth::Switches as Depth;

const SETTINGS: RenderSettings = testkit::settings(64, 36);

/// The widest line of a printed tree: a terminal's width, with room to spare.
const COLUMNS: usize = 100;

/// The lines of `why` as printed, each checked to fit [`COLUMNS`].
fn printed_lines_fit(why: &Explanation, at: &str) -> String {
    let text = why.to_string();
    for line in text.lines() {
        let columns = line.chars().count();
        assert!(columns <= COLUMNS, "{at}: {columns} columns: {line}");
    }
    text
}

/// The light that enters `node`'s subtree from the scene, each source times the weight of the
/// ray that meets it.
fn entering(scene: &Scene, node: &Node) -> Vec3 {
    let weight = node.weight;
    let own = match &node.reached {
        Reached::Background => weight * scene.background.radiance(node.direction),
        Reached::Light { light, through } => {
            let light = scene.lights[light.expect("a shadow ray goes to a light")];
            weight * light.intensity * *through
        }
        Reached::Surface(surface) => match scene.material(surface.material_id) {
            Material::Diffuse(diffuse) => weight * diffuse.albedo(surface.local) * scene.ambient,
            _ => Vec3::ZERO,
        },
        // What the lesson gives a ray it does not cast (`--on-depth-exhausted`) is taken as
        // measured here; `rays_not_cast_bring_back_what_on_depth_exhausted_says` checks it.
        Reached::NotCast(_) => node.contribution,
    };
    own + node
        .children
        .iter()
        .map(|c| entering(scene, c))
        .sum::<Vec3>()
}

/// Checks the shape of a tree: depths, kinds, leaves.
fn check_shape(node: &Node, path: &str) {
    for child in &node.children {
        assert_eq!(child.depth, node.depth + 1, "{path}: a child is one deeper");
        assert!(
            matches!(node.reached, Reached::Surface(_)),
            "{path}: only a ray that hit a surface has children"
        );
        assert_ne!(
            child.kind,
            RayKind::Camera,
            "{path}: one camera ray, the root"
        );
        check_shape(child, &format!("{path}/{}", child.kind.name()));
    }
    if node.kind == RayKind::Shadow {
        assert!(node.children.is_empty(), "{path}: a shadow ray ends");
        assert!(matches!(node.reached, Reached::Light { .. }), "{path}");
    }
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() <= 1e-5 + 1e-5 * a.abs().max_element().max(b.abs().max_element())
}

/// Explains every pixel of `lesson`'s default scene at [`SETTINGS`].
fn every_pixel_adds_up<L: Lesson + Default>() -> Vec<Explanation> {
    every_pixel_adds_up_with(L::default())
}

/// [`every_pixel_adds_up`] with the lesson's switches set as `lesson` says.
fn every_pixel_adds_up_with<L: Lesson>(lesson: L) -> Vec<Explanation> {
    let scene = common::cli::load_scene(&default_scene::<L>()).unwrap();
    let frame = render_lesson(&lesson, &scene, SETTINGS, &Renderer::new(Some(1)).unwrap());
    let prepared = lesson.prepare_scene(&scene);
    let mut explanations = Vec::new();
    for y in 0..SETTINGS.height {
        for x in 0..SETTINGS.width {
            let why = explain(&lesson, &scene, SETTINGS, (x, y)).unwrap();
            let at = format!("{} pixel {x},{y}", L::NAME);
            let pixel = frame.pixels[(y * SETTINGS.width + x) as usize];
            assert_eq!(
                why.value.to_array(),
                pixel.to_array(),
                "{at}: the render's value"
            );
            check_shape(&why.tree, &at);
            let root = &why.tree;
            assert_eq!(root.kind, RayKind::Camera, "{at}");
            assert_eq!(
                root.weight,
                Vec3::ONE,
                "{at}: the camera ray carries it all"
            );
            let entering = entering(&prepared, root);
            assert!(
                close(entering, why.value),
                "{at}: {entering} enters, {} shown",
                why.value
            );
            let own: Vec3 = root.walk().iter().map(|n| n.own).sum();
            assert!(close(own, why.value), "{at}: each ray's own light adds up");
            // And each leaf adds what enters it, times its weight: a blocked shadow ray
            // nothing, one through glass the light its glass lets through.
            for leaf in root.walk() {
                if leaf.children.is_empty() && !matches!(leaf.reached, Reached::NotCast(_)) {
                    let adds = leaf.contribution;
                    let enters = self::entering(&prepared, leaf);
                    assert!(
                        close(adds, enters),
                        "{at}: a leaf adds {adds}, {enters} enters"
                    );
                }
            }
            printed_lines_fit(&why, &at);
            let measuring = why.measuring;
            assert_eq!(
                measuring.queries,
                root.walk().len(),
                "{at}: one query a ray"
            );
            assert_eq!(
                measuring.rays_cast, measuring.estimated_rays,
                "{at}: the replays cast exactly the rays estimated before they started"
            );
            explanations.push(why);
        }
    }
    explanations
}

fn nodes(explanations: &[Explanation]) -> Vec<&Node> {
    explanations.iter().flat_map(|e| e.tree.walk()).collect()
}

#[test]
fn lesson01_mirror_trees_add_up() {
    let all = every_pixel_adds_up::<Mirror>();
    let reflections = nodes(&all)
        .into_iter()
        .filter(|n| n.kind == RayKind::Reflection);
    assert!(
        reflections.count() > 100,
        "the mirror's reflections are explained"
    );
}

#[test]
fn lesson02_epsilon_trees_add_up() {
    every_pixel_adds_up::<Epsilon>();
}

#[test]
fn lesson03_snell_trees_add_up() {
    let all = every_pixel_adds_up::<Snell>();
    let refracted = nodes(&all);
    let fresnel: Vec<_> = refracted
        .iter()
        .filter_map(|n| n.fresnel.as_ref())
        .collect();
    assert!(!fresnel.is_empty());
    // Lesson 03 has no Fresnel yet: everything crosses, or is totally reflected.
    assert!(
        fresnel
            .iter()
            .all(|f| f.model == "none" || f.model == "total internal reflection")
    );
}

#[test]
fn lesson04_tir_trees_add_up() {
    let all = every_pixel_adds_up::<Tir>();
    let tir: Vec<&Node> = nodes(&all)
        .into_iter()
        .filter(|n| n.total_internal_reflection)
        .collect();
    assert!(!tir.is_empty(), "Snell's window's mirror is explained");
    for node in tir {
        let Reached::Surface(surface) = &node.reached else {
            panic!("TIR at a surface");
        };
        let critical = (surface.ior_after / surface.ior_before).asin().to_degrees();
        assert!(
            surface.angle_degrees >= critical - 1e-3,
            "beyond the critical angle"
        );
        assert!(node.children.iter().all(|c| c.kind != RayKind::Refraction));
    }
}

#[test]
fn lesson05_fresnel_trees_add_up_and_name_the_model() {
    let all = every_pixel_adds_up::<Fresnel>();
    let models: Vec<&str> = nodes(&all)
        .iter()
        .filter_map(|n| n.fresnel.as_ref().map(|f| f.model))
        .collect();
    assert!(models.len() > 50);
    assert!(
        models
            .iter()
            .all(|m| *m == "exact" || *m == "total internal reflection"),
        "lesson 05 reflects by the exact formula: {models:?}"
    );
    for node in nodes(&all) {
        if let Some(f) = &node.fresnel {
            assert!((f.r + f.t - 1.0).abs() < 1e-6, "R + T = 1: {f:?}");
        }
    }
}

#[test]
fn lesson05_shadows_through_glass_add_up_and_say_what_passed() {
    let lesson = Fresnel {
        glass_shadows: lesson05_fresnel::GlassShadows::Transmit,
        ..Fresnel::default()
    };
    let all = every_pixel_adds_up_with(lesson);
    let through: Vec<Vec3> = nodes(&all)
        .iter()
        .filter_map(|n| match n.reached {
            common::explain::Reached::Light { through, .. } => Some(through),
            _ => None,
        })
        .collect();
    assert!(through.contains(&Vec3::ONE), "lights seen in the clear");
    assert!(
        through
            .iter()
            .any(|t| t.max_element() < 1.0 && t.min_element() > 0.0),
        "and lights seen through glass, dimmed by its T at both faces"
    );
}

#[test]
fn lesson05_fresnel_schlick_is_named_schlick() {
    let lesson = Fresnel {
        fresnel: lesson05_fresnel::FresnelModel::Schlick,
        ..Fresnel::default()
    };
    let scene = common::cli::load_scene(&default_scene::<Fresnel>()).unwrap();
    let mut named = 0;
    for x in (0..SETTINGS.width).step_by(3) {
        let why = explain(&lesson, &scene, SETTINGS, (x, SETTINGS.height / 2)).unwrap();
        for node in why.tree.walk() {
            if let Some(fresnel) = &node.fresnel
                && fresnel.model != "total internal reflection"
            {
                // Where the two agree (head-on), either name is right; where they differ by
                // more than a thousandth of R, only Schlick's is.
                assert!(fresnel.model.starts_with("schlick") || fresnel.model == "exact");
                if let Reached::Surface(s) = &node.reached {
                    let cos = s.angle_degrees.to_radians().cos();
                    let exact = common::optics::fresnel(cos, s.ior_before, s.ior_after);
                    let approx = common::optics::schlick(cos, s.ior_before, s.ior_after);
                    if (exact.reflectance() - approx).abs() > 1e-3 * fresnel.r {
                        assert_eq!(fresnel.model, "schlick", "{fresnel:?} at {cos}");
                    }
                }
                named += usize::from(fresnel.model == "schlick");
            }
        }
    }
    assert!(
        named > 5,
        "Schlick's reflections are told apart from exact ones"
    );
}

#[test]
fn lesson06_ray_depth_trees_add_up() {
    let all = every_pixel_adds_up::<Depth>();
    assert!(
        nodes(&all).iter().any(|n| n.depth >= 4),
        "deep trees are explained"
    );
}

#[test]
fn a_depth_limit_shows_as_rays_not_cast() {
    let lesson = Depth {
        max_depth: 2,
        ..Depth::default()
    };
    let scene = common::cli::load_scene(&default_scene::<Depth>()).unwrap();
    let mut not_cast = 0;
    for y in (0..SETTINGS.height).step_by(2) {
        for x in (0..SETTINGS.width).step_by(2) {
            let why = explain(&lesson, &scene, SETTINGS, (x, y)).unwrap();
            for node in why.tree.walk() {
                if let Reached::NotCast(_) = node.reached {
                    assert_eq!(node.depth, 3, "the ray the limit keeps from being cast");
                    assert_eq!(node.own, node.contribution, "its light is its own");
                    not_cast += 1;
                }
            }
            let prepared = lesson.prepare_scene(&scene);
            assert!(close(entering(&prepared, &why.tree), why.value), "{x},{y}");
            let text = printed_lines_fit(&why, &format!("{x},{y}"));
            let lines = text.matches(": not cast (depth); w ").count();
            let nodes = why.tree.walk();
            let uncast = nodes
                .iter()
                .filter(|n| matches!(n.reached, Reached::NotCast(_)));
            assert_eq!(lines, uncast.count(), "a line of its own each: {text}");
        }
    }
    assert!(not_cast > 10, "{not_cast}");
}

/// A tree twenty bounces deep (a diamond's, in magenta where the limit bites) still fits the
/// terminal: past six levels the rays line up and their `dN` says how deep they are.
#[test]
fn a_deep_tree_fits_100_columns() {
    let scene = common::cli::load_scene(&default_scene::<Depth>()).unwrap();
    let lesson = Depth {
        max_depth: 20,
        on_depth_exhausted: lesson06_ray_depth::OnDepthExhausted::Magenta,
        ..Depth::default()
    };
    let settings = RenderSettings {
        width: 960,
        height: 540,
        spp: 1,
    };
    let why = explain(&lesson, &scene, settings, (420, 330)).unwrap();
    let deepest = why.tree.walk().iter().map(|n| n.depth).max().unwrap_or(0);
    assert!(deepest > 15, "the tree is {deepest} deep");
    printed_lines_fit(&why, "420,330 at max-depth 20");
}

#[test]
fn a_pixel_outside_the_image_is_refused() {
    let scene = common::cli::load_scene(&default_scene::<Mirror>()).unwrap();
    let refused = explain(&Mirror::default(), &scene, SETTINGS, (64, 0)).unwrap_err();
    assert_eq!(
        refused,
        CannotExplain::OutsideImage {
            pixel: (64, 0),
            size: (64, 36)
        }
    );
    assert!(explain(&Mirror::default(), &scene, SETTINGS, (63, 36)).is_err());
    assert!(explain(&Mirror::default(), &scene, SETTINGS, (63, 35)).is_ok());
}

#[test]
fn rays_not_cast_that_bring_back_magenta_leave_every_weight_measured() {
    // What a ray past the limit brings back is light no query answers: in the world where
    // only one ray's light counts, it is still there, and each weight is what is left when
    // the ray is blocked taken away.
    // With no reflective depth, a glass surface's reflection is not cast while its
    // refraction goes on: the magenta stands beside the refracted ray, at every depth.
    let lesson = Depth {
        max_depth: 3,
        reflect_depth: Some(0),
        on_depth_exhausted: lesson06_ray_depth::OnDepthExhausted::Magenta,
        ..Depth::default()
    };
    let all = every_pixel_adds_up_with(lesson);
    assert!(
        nodes(&all)
            .iter()
            .any(|n| matches!(n.reached, Reached::NotCast(_))),
        "the limit is reached"
    );
    // The reflections not cast still say what R the glass reflected with.
    let models: Vec<&str> = nodes(&all)
        .iter()
        .filter_map(|n| n.fresnel.as_ref().map(|f| f.model))
        .collect();
    assert!(models.contains(&"exact"), "{models:?}");
    assert!(
        models
            .iter()
            .all(|m| *m == "exact" || *m == "total internal reflection"),
        "{models:?}"
    );
}

/// The glass surfaces camera rays meet in lesson 06's default scene at `--max-depth 0`, where
/// neither the reflected nor the refracted ray is cast, with the R the lesson's `--fresnel`
/// gives there by `common::optics`, from the scene's own sphere and index.
fn glass_at_depth_zero(lesson: &Depth, formula: fn(f32, f32, f32) -> f32) -> usize {
    let scene = common::cli::load_scene(&default_scene::<Depth>()).unwrap();
    let prepared = lesson.prepare_scene(&scene);
    let mut checked = 0;
    for y in (0..SETTINGS.height).step_by(2) {
        for x in (0..SETTINGS.width).step_by(2) {
            let why = explain(lesson, &scene, SETTINGS, (x, y)).unwrap();
            let root = &why.tree;
            let Reached::Surface(surface) = &root.reached else {
                continue;
            };
            let (Material::Dielectric(glass), common::object::ObjectId::Sphere(i)) =
                (prepared.material(surface.material_id), surface.object)
            else {
                continue;
            };
            let sphere = &prepared.spheres[i as usize];
            let normal = (surface.point - sphere.center).normalize();
            let cos = root.direction.normalize().dot(normal).abs();
            let r = formula(cos, 1.0, glass.ior);
            let fresnel = root.fresnel.as_ref().expect("R and T at glass");
            let at = format!("{x},{y}: {fresnel:?}, {r} by the formula");
            assert!(
                root.children
                    .iter()
                    .all(|c| matches!(c.reached, Reached::NotCast(_))),
                "{at}"
            );
            assert!((fresnel.r - r).abs() <= 1e-4 * r, "{at}");
            assert!((fresnel.t - (1.0 - r)).abs() <= 1e-4, "{at}");
            let text = why.to_string();
            let line = text.lines().nth(2).unwrap();
            // The line says R and T to three digits, and the formula.
            let said: Vec<&str> = line.split("; R ").nth(1).unwrap().split(' ').collect();
            let printed = |i: usize| said[i].parse::<f32>().unwrap();
            assert!((printed(0) - r).abs() <= 5e-3 * r, "{line}");
            assert!((printed(2) - (1.0 - r)).abs() <= 5e-3, "{line}");
            assert_eq!(said[3], format!("{};", fresnel.model), "{line}");
            checked += 1;
        }
    }
    checked
}

#[test]
fn glass_at_the_depth_limit_has_the_r_and_t_the_tracer_used() {
    let exact = |cos, n1, n2| common::optics::fresnel(cos, n1, n2).reflectance();
    let lesson = Depth {
        max_depth: 0,
        ..Depth::default()
    };
    assert!(glass_at_depth_zero(&lesson, exact) > 10, "glass is met");
    let schlick = Depth {
        fresnel: lesson06_ray_depth::FresnelModel::Schlick,
        ..lesson
    };
    assert!(glass_at_depth_zero(&schlick, common::optics::schlick) > 10);
}

/// How much a ray not cast in medium `n` brings back of what it sees outside: `(n/1)²` with
/// `--n-squared on`, as lesson 06 weighs it.
fn inside(lesson: &Depth, n: f32) -> f32 {
    if lesson.n_squared.is_on() { n * n } else { 1.0 }
}

#[test]
fn rays_not_cast_bring_back_what_on_depth_exhausted_says() {
    use lesson06_ray_depth::{EXHAUSTED_COLOR, OnDepthExhausted};
    let scene = common::cli::load_scene(&default_scene::<Depth>()).unwrap();
    for exhausted in [
        OnDepthExhausted::Black,
        OnDepthExhausted::Background,
        OnDepthExhausted::Magenta,
    ] {
        let lesson = Depth {
            max_depth: 1,
            on_depth_exhausted: exhausted,
            ..Depth::default()
        };
        let prepared = lesson.prepare_scene(&scene);
        let mut not_cast = 0;
        for y in (1..SETTINGS.height).step_by(3) {
            for x in (1..SETTINGS.width).step_by(3) {
                let why = explain(&lesson, &scene, SETTINGS, (x, y)).unwrap();
                for parent in why.tree.walk() {
                    let Reached::Surface(surface) = &parent.reached else {
                        continue;
                    };
                    let mut uncast = 0;
                    for child in &parent.children {
                        if !matches!(child.reached, Reached::NotCast(_)) {
                            continue;
                        }
                        // Reflected, it stays in the medium its parent arrived in.
                        let n = match child.kind {
                            RayKind::Refraction => surface.ior_after,
                            _ => surface.ior_before,
                        };
                        let outside = match exhausted {
                            OnDepthExhausted::Black => Vec3::ZERO,
                            OnDepthExhausted::Background => {
                                prepared.background.radiance(child.direction)
                            }
                            OnDepthExhausted::Magenta => EXHAUSTED_COLOR,
                        };
                        let want = inside(&lesson, n) * outside;
                        let brought = child.radiance().map(|c| c.unwrap_or(f32::NAN));
                        let at = format!("{exhausted:?} {x},{y}: {child:?}");
                        assert!(
                            close(Vec3::from(brought), want),
                            "{at}: brought {brought:?}"
                        );
                        assert!(close(child.contribution, child.weight * want), "{at}");
                        assert_eq!(child.own, child.contribution, "{at}: its own light");
                        uncast += 1;
                    }
                    if uncast == parent.children.len() && uncast > 0 {
                        // Glass or a mirror adds nothing itself: its light is its children's.
                        let own = parent.own.abs().max_element();
                        assert!(own < 1e-6, "{exhausted:?} {x},{y}: {parent:?}");
                    }
                    not_cast += uncast;
                }
            }
        }
        assert!(not_cast > 20, "{exhausted:?}: {not_cast}");
    }
}

#[test]
fn a_pixel_is_explained_at_its_centre_whatever_spp_says() {
    let scene = common::cli::load_scene(&default_scene::<Fresnel>()).unwrap();
    let many = RenderSettings { spp: 4, ..SETTINGS };
    for pixel in [(20, 18), (40, 10)] {
        let one = explain(&Fresnel::default(), &scene, SETTINGS, pixel).unwrap();
        let four = explain(&Fresnel::default(), &scene, many, pixel).unwrap();
        assert_eq!(one.value.to_array(), four.value.to_array(), "{pixel:?}");
    }
}

#[test]
fn glass_that_no_light_reaches_the_pixel_through_names_no_reflectance() {
    // A black mirror fills the view (intensity 0) and reflects a glass ball behind the
    // camera: the ray at the glass carries no weight, so R cannot be measured there.
    let source = r#"
        [camera]
        position = [0.0, 0.0, 5.0]
        look_at  = [0.0, 0.0, 0.0]
        vfov     = 20.0
        [[light]]
        position  = [0.0, 10.0, 5.0]
        intensity = [1.0, 1.0, 1.0]
        [[plane]]
        point    = [0.0, 0.0, -5.0]
        normal   = [0.0, 0.0, 1.0]
        material = "black_mirror"
        [[sphere]]
        center   = [0.0, 0.0, 10.0]
        radius   = 3.0
        material = "glass"
        [materials.black_mirror]
        kind      = "mirror"
        intensity = 0.0
        [materials.glass]
        kind = "dielectric"
        ior  = 1.5
    "#;
    let scene = Scene::from_toml(source, "black_mirror.toml").unwrap();
    let why = explain(&Fresnel::default(), &scene, SETTINGS, (32, 18)).unwrap();
    let at_glass: Vec<&Node> = why
        .tree
        .walk()
        .into_iter()
        .filter(|n| match &n.reached {
            Reached::Surface(s) => s.material == "glass",
            _ => false,
        })
        .collect();
    assert!(!at_glass.is_empty(), "the mirror shows the glass: {why}");
    for node in at_glass {
        assert_eq!(node.weight, Vec3::ZERO);
        assert!(node.fresnel.is_none(), "{:?}", node.fresnel);
    }
}

/// Lesson 06 at its deepest on a small image: the diamond's tree at pixel 12,12 would double
/// with nearly every bounce.
const DEEPEST: [&str; 8] = [
    "--width",
    "32",
    "--height",
    "18",
    "--max-depth",
    "63",
    "--explain",
    "12,12",
];

#[test]
fn a_tree_past_the_bound_is_refused_as_soon_as_its_record_reaches_it() {
    let scene = common::cli::load_scene(&default_scene::<Depth>()).unwrap();
    let lesson = Depth {
        max_depth: 63,
        ..Depth::default()
    };
    let settings = RenderSettings {
        width: 32,
        height: 18,
        spp: 1,
    };
    let refused = explain(&lesson, &scene, settings, (12, 12)).unwrap_err();
    let CannotExplain::TooManyRays { most, asked } = refused else {
        panic!("{refused:?}");
    };
    assert_eq!(most, MAX_QUERIES);
    // What the record held and all the trace asked past it: the branches open when it filled
    // (at most 64 deep, each asking a few more queries), each ended at once.
    assert!(
        (MAX_QUERIES + 1..MAX_QUERIES + 64 * 8).contains(&asked),
        "{asked} queries asked"
    );
    let err = run(testkit::cli::<Depth>(&DEEPEST)).unwrap_err();
    assert_eq!(exit_code(&err), 2);
    let message = format!("{err:#}");
    assert!(
        message.starts_with(&format!(
            "--explain: the pixel's tree is too large to explain: more than {MAX_QUERIES} rays"
        )),
        "{message}"
    );
    assert!(message.contains("lower the depth"), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
    // The README says the bound, with a space between thousands.
    let readme = common::lesson::workspace_dir().join("README.md");
    let readme = std::fs::read_to_string(readme).unwrap();
    let bound = format!("{} {:03}", MAX_QUERIES / 1000, MAX_QUERIES % 1000);
    assert!(
        readme.contains(&format!("more than {bound} rays (cast or not")),
        "the README's bound is {MAX_QUERIES}"
    );
}

#[test]
fn a_measuring_past_max_rays_is_refused_saying_what_to_lower() {
    let scene = common::cli::load_scene(&default_scene::<Depth>()).unwrap();
    let settings = RenderSettings {
        width: 32,
        height: 18,
        spp: 1,
    };
    let lesson = Depth {
        max_depth: 12,
        ..Depth::default()
    };
    let why = explain(&lesson, &scene, settings, (12, 12)).unwrap();
    let rays = why.measuring.estimated_rays;
    assert!(rays > 1_000, "{rays} rays: a tree worth refusing");
    let explain_within = |max_rays: u64| {
        let max_rays = max_rays.to_string();
        let mut args = DEEPEST.to_vec();
        args[5] = "12";
        args.extend(["--max-rays", &max_rays]);
        run(testkit::cli::<Depth>(&args))
    };
    let err = explain_within(rays - 1).unwrap_err();
    assert_eq!(exit_code(&err), 2);
    let message = format!("{err:#}");
    assert!(
        message.starts_with(&format!(
            "--explain: measuring the pixel's tree of {} rays would cast {:.1e} rays",
            why.measuring.queries, rays as f64
        )),
        "{message}"
    );
    assert!(
        message.contains("lower the depth, or raise --max-rays"),
        "{message}"
    );
    assert!(
        explain_within(rays).is_ok(),
        "at --max-rays {rays} it goes ahead"
    );
}

/// Replays answer every query off the way of the light they measure without looking at the
/// scene: they cast, for each ray, its ancestors four times and its subtree once (which
/// `every_pixel_adds_up` checks pixel by pixel); so far fewer rays than four replays of the
/// whole tree would, on a tree of many branches.
#[test]
fn replays_cast_only_the_rays_on_the_way_of_the_light_they_measure() {
    let scene = common::cli::load_scene(&default_scene::<Depth>()).unwrap();
    let lesson = Depth {
        max_depth: 12,
        ..Depth::default()
    };
    let settings = RenderSettings {
        width: 32,
        height: 18,
        spp: 1,
    };
    let why = explain(&lesson, &scene, settings, (12, 12)).unwrap();
    let measuring = why.measuring;
    let depths: u64 = why.tree.walk().iter().map(|n| u64::from(n.depth)).sum();
    let queries = measuring.queries as u64;
    assert_eq!(measuring.rays_cast, measuring.estimated_rays);
    // Each ray's ancestors are its depth; its subtree holds at most every ray, and on this
    // tree of many branches much less: a tenth of four replays of every ray.
    assert!(measuring.rays_cast <= 4 * depths + queries * queries);
    assert!(
        measuring.rays_cast * 10 < 4 * queries * queries,
        "{} rays cast for {queries} rays",
        measuring.rays_cast
    );
}

/// A scene whose one material's name holds a terminal's commands: retitle (OSC 0), clear the
/// screen (CSI 2J, as ESC [ and as the one character U+009B), a carriage return, DEL.
const HOSTILE: &str = r"evil\u001b]0;PWNED\u0007\u001b[2J\r\u009b2J\u007f";

fn hostile_scene() -> Scene {
    let source = format!(
        r#"
        [camera]
        position = [0.0, 0.0, 0.0]
        look_at  = [0.0, 0.0, -1.0]
        vfov     = 60.0
        [background]
        kind  = "constant"
        color = [0.2, 0.3, 0.4]
        [[light]]
        position  = [0.0, 10.0, 0.0]
        intensity = [1.0, 1.0, 1.0]
        [[sphere]]
        center   = [0.0, 0.0, -5.0]
        radius   = 3.0
        material = "{HOSTILE}"
        [materials."{HOSTILE}"]
        kind  = "diffuse"
        color = [0.8, 0.8, 0.8]
        "#
    );
    testkit::scene_from(&source)
}

#[test]
fn a_material_name_reaches_the_terminal_escaped_in_text_and_json() {
    let scene = hostile_scene();
    let name = &scene.material_names[0];
    assert!(
        name.contains('\u{9b}') && name.contains('\u{1b}'),
        "{name:?}"
    );
    let settings = RenderSettings {
        width: 16,
        height: 9,
        spp: 1,
    };
    let why = explain(&Mirror::default(), &scene, settings, (8, 4)).unwrap();
    let text = why.to_string();
    assert!(
        !text.chars().any(|c| c.is_control() && c != '\n'),
        "{text:?}"
    );
    assert!(
        text.contains(r#""evil\u{1b}]0;PWNED\u{7}\u{1b}[2J\r\u{9b}2J\u{7f}" (matte)"#),
        "{text}"
    );
    let line = why.to_json_line();
    assert!(!line.chars().any(char::is_control), "{line:?}");
    assert!(line.contains(r#""evil\u001b]0;PWNED\u0007\u001b[2J\r\u009b2J\u007f""#));
    let parsed: serde_json::Value = serde_json::from_str(&line).unwrap();
    assert_eq!(parsed["pixel"], serde_json::json!([8, 4]));
    assert_eq!(parsed["tree"]["hit"]["material"], name.as_str());
}

/// What a lesson multiplies a ray's light by for the bounce at `parent` that spawned `child`,
/// by the formulas, leaving out the tint: with `fresnel_weighs` (lessons 05 and 06) R for the
/// reflected ray (1 past the critical angle) and `T = 1 − R` for the refracted one; without
/// (lessons 03 and 04) all the light goes on. A refracted ray's light also scales by
/// `(n1/n2)²`.
fn bounce_factor(fresnel_weighs: bool, at: &Node, parent: &Surface, child: &Node) -> f32 {
    let cos = parent.angle_degrees.to_radians().cos();
    let (n1, n2) = (parent.ior_before, parent.ior_after);
    let r = match (at.total_internal_reflection, fresnel_weighs) {
        (true, _) => 1.0,
        (false, true) => common::optics::fresnel(cos, n1, n2).reflectance(),
        (false, false) => 0.0,
    };
    match child.kind {
        RayKind::Reflection => r,
        _ => (1.0 - r) * (n1 / n2).powi(2),
    }
}

/// Checks, below `node`, that each reflected or refracted ray carries its parent's weight
/// times the bounce's factor times the tint of the medium it travels in, once; and notes, of
/// each ray that travels in `water`, the material of the surface it got in by.
fn tinted_once_by_its_medium(
    node: &Node,
    fresnel_weighs: bool,
    water: Vec3,
    ways_in: &mut std::collections::BTreeSet<String>,
    at: &str,
) {
    let Reached::Surface(surface) = &node.reached else {
        return;
    };
    for child in &node.children {
        if !matches!(child.kind, RayKind::Reflection | RayKind::Refraction) {
            continue;
        }
        let tint = match &child.reached {
            Reached::Surface(next) => next.tint_before,
            Reached::Background => Vec3::ONE, // out in the room
            _ => continue,
        };
        if child.weight.max_element() > 1e-3 {
            let factor = bounce_factor(fresnel_weighs, node, surface, child);
            let expected = node.weight * factor * tint;
            let off = (child.weight - expected).abs().max_element();
            assert!(
                off <= 1e-6 + 1e-3 * expected.max_element(),
                "{at}: a {:?} ray off {} weighs {}, expected {expected}",
                child.kind,
                surface.material,
                child.weight
            );
            if tint == water && child.kind == RayKind::Refraction {
                ways_in.insert(surface.material.clone());
            }
        }
        tinted_once_by_its_medium(child, fresnel_weighs, water, ways_in, at);
    }
}

/// A tint is the medium's (`scenes/README.md`): each ray that travels in a medium brings its
/// light back times the medium's tint, once, however it got in. In the glass of water, light
/// gets into the water by the water line (the surface of the air above it, `--explain 400,330`
/// at 960 × 540) and by the water's sphere inside the bowl's glass (`480,230`): each ray in
/// the water carries the water's tint once whichever way it came in, and each ray in the
/// bowl's glass the bowl's.
fn each_ray_is_tinted_once_by_the_medium_it_travels_in<L: Lesson>(lesson: L, fresnel: bool) {
    let scene = testkit::workbook_scene("glass_of_water.toml");
    let named = scene.material_names.iter().position(|name| name == "water");
    let Material::Dielectric(water) = &scene.materials[named.expect("the water")] else {
        unreachable!("the water is a dielectric");
    };
    let water = water.tint;
    let settings = testkit::settings(48, 27);
    let mut ways_in = std::collections::BTreeSet::new();
    for (x, y) in [
        (20, 11),
        (24, 11),
        (24, 13),
        (20, 15),
        (24, 17),
        (28, 19),
        (24, 20),
    ] {
        let why = explain(&lesson, &scene, settings, (x, y)).unwrap();
        let at = format!("{} pixel {x},{y}", L::NAME);
        tinted_once_by_its_medium(&why.tree, fresnel, water, &mut ways_in, &at);
    }
    for way in ["air", "water"] {
        assert!(ways_in.contains(way), "{}: {ways_in:?}", L::NAME);
    }
}

#[test]
fn lesson03_tints_each_ray_once_by_its_medium() {
    each_ray_is_tinted_once_by_the_medium_it_travels_in(Snell::default(), false);
}

#[test]
fn lesson04_tints_each_ray_once_by_its_medium() {
    each_ray_is_tinted_once_by_the_medium_it_travels_in(Tir::default(), false);
}

#[test]
fn lesson05_tints_each_ray_once_by_its_medium() {
    each_ray_is_tinted_once_by_the_medium_it_travels_in(Fresnel::default(), true);
}

#[test]
fn lesson06_tints_each_ray_once_by_its_medium() {
    each_ray_is_tinted_once_by_the_medium_it_travels_in(Depth::default(), true);
}

/// A ray a bounce would weigh by exactly 0 is not cast, and the tree says so: the camera ray
/// of pixel 400,330 of the glass of water (at 960 × 540) crosses the water line from the air
/// above, where both sides have vacuum's index and nothing is reflected.
#[test]
fn a_ray_of_weight_zero_shows_as_not_cast() {
    use common::stats::NotCast;
    let scene = testkit::workbook_scene("glass_of_water.toml");
    let settings = testkit::settings(960, 540);
    for (name, why) in [
        (
            "lesson05",
            explain(&Fresnel::default(), &scene, settings, (400, 330)),
        ),
        (
            "lesson06",
            explain(&Depth::default(), &scene, settings, (400, 330)),
        ),
    ] {
        let why = why.unwrap();
        let root = &why.tree;
        let zero = root
            .children
            .iter()
            .find(|c| matches!(c.reached, Reached::NotCast(NotCast::ZeroWeight)));
        let zero =
            zero.unwrap_or_else(|| panic!("{name}: no ray of weight 0 under the camera ray"));
        assert_eq!(zero.kind, RayKind::Reflection, "{name}");
        assert_eq!((zero.weight, zero.contribution), (Vec3::ZERO, Vec3::ZERO));
        let text = why.to_string();
        assert!(
            text.contains("reflection d1: not cast (weight 0); w 0; adds 0"),
            "{name}: {text}"
        );
    }
}
