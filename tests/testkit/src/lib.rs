//! What the workbook's tests share, once: a scratch folder per test, a lesson's command line
//! from a list of flags, scenes from the workbook or from text, small renders, and the
//! snapshot check. Every lesson's tests (`lessons/lessonNN_*/tests/`) and the cross-lesson
//! tests at the top (`tests/`) use these instead of writing their own.

use std::path::{Path, PathBuf};

use common::cli::{Cli, parse};
use common::geometry::SphereIntersection;
use common::image_io::to_rgb8;
use common::lesson::{Lesson, default_scene, render_lesson, scenes_dir};
use common::material::MaterialId;
use common::object::ObjectId;
use common::render::{Frame, RenderSettings, Renderer};
use common::scene::Scene;
use common::snapshot::{DEFAULT_TOLERANCE, check};

/// The size most tests render at, and the snapshots: 160 × 90, one sample per pixel.
pub const SMALL: RenderSettings = settings(160, 90);

/// `width × height`, one sample per pixel.
pub const fn settings(width: u32, height: u32) -> RenderSettings {
    RenderSettings {
        width,
        height,
        spp: 1,
    }
}

/// A fresh, empty folder for one test's files, named after the test and this process, so that
/// tests running at once never share one.
pub fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("workbook-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// Lesson `L`'s command line with `args` after its name.
///
/// # Panics
/// When the flags do not parse: the test's own mistake.
pub fn cli<L: Lesson>(args: &[&str]) -> Cli<L> {
    let mut argv = vec![L::NAME];
    argv.extend_from_slice(args);
    parse::<L, _, _>(argv).unwrap_or_else(|err| panic!("{args:?}: {err}"))
}

/// The scene at `path`, loaded as a lesson loads it.
///
/// # Panics
/// When it does not load.
pub fn load(path: &Path) -> Scene {
    common::cli::load_scene(path).unwrap_or_else(|err| panic!("{}: {err:#}", path.display()))
}

/// The scene file `name` of `scenes/`.
pub fn workbook_scene(name: &str) -> Scene {
    load(&scenes_dir().join(name))
}

/// Lesson `L`'s default scene.
pub fn lesson_scene<L: Lesson>() -> Scene {
    load(&default_scene::<L>())
}

/// A scene from TOML text.
///
/// # Panics
/// When the text is not a valid scene.
pub fn scene_from(source: &str) -> Scene {
    Scene::from_toml(source, "test scene").unwrap_or_else(|err| panic!("{err}\n{source}"))
}

/// A ball of radius 1 at the origin floating half in water (the half-space y < 0, priority
/// 0) over a checkered floor, seen from the side, in front of a sky gradient: `ball` gives the
/// ball's index (as a scene writes it) and priority; `None` leaves the ball out.
pub fn ball_half_in_water(ball: Option<(&str, i16)>) -> Scene {
    let mut source = String::from(
        r#"
        [camera]
        position = [0.0, 0.6, 5.0]
        look_at  = [0.0, 0.0, 0.0]
        vfov     = 30.0
        [background]
        kind   = "gradient"
        bottom = [1.0, 1.0, 1.0]
        top    = [0.45, 0.65, 1.0]
        [[light]]
        position  = [-4.0, 7.0, 5.0]
        intensity = [0.9, 0.9, 0.85]
        [[plane]]
        point    = [0.0, 0.0, 0.0]
        normal   = [0.0, 1.0, 0.0]
        material = "water"
        [[plane]]
        point    = [0.0, -3.0, 0.0]
        normal   = [0.0, 1.0, 0.0]
        material = "floor"
        [materials.water]
        kind = "dielectric"
        ior  = "water"
        [materials.floor]
        kind    = "diffuse"
        color   = [0.8, 0.8, 0.8]
        checker = { color = [0.2, 0.2, 0.2], size = 0.5 }
        "#,
    );
    if let Some((ior, priority)) = ball {
        source += &format!(
            r#"
            [[sphere]]
            center   = [0.0, 0.0, 0.0]
            radius   = 1.0
            material = "ball"
            [materials.ball]
            kind     = "dielectric"
            ior      = {ior}
            priority = {priority}
            "#
        );
    }
    scene_from(&source)
}

/// A ball of vacuum's index, untinted, in vacuum, over a matte floor lit by ambient light
/// alone, in front of a sky gradient: it reflects nothing at any angle (R = 0 where both
/// sides have the same index) and bends nothing, so it must not show. `ball: false` leaves it
/// out.
pub fn invisible_ball(ball: bool) -> Scene {
    let mut source = String::from(
        r#"
        ambient = [0.5, 0.5, 0.5]
        [camera]
        position = [0.0, 1.0, 5.0]
        look_at  = [0.0, 0.5, 0.0]
        vfov     = 40.0
        [background]
        kind   = "gradient"
        bottom = [1.0, 1.0, 1.0]
        top    = [0.45, 0.65, 1.0]
        [[plane]]
        point    = [0.0, 0.0, 0.0]
        normal   = [0.0, 1.0, 0.0]
        material = "floor"
        [materials.floor]
        kind  = "diffuse"
        color = [0.8, 0.7, 0.6]
        "#,
    );
    if ball {
        source += r#"
            [[sphere]]
            center   = [0.0, 1.0, 0.0]
            radius   = 1.0
            material = "nothing"
            [materials.nothing]
            kind = "dielectric"
            ior  = "vacuum"
            "#;
    }
    scene_from(&source)
}

/// The largest difference of any channel of any pixel between two frames of one size.
pub fn largest_difference(a: &Frame, b: &Frame) -> f32 {
    assert_eq!(
        (a.width, a.height),
        (b.width, b.height),
        "frames of one size"
    );
    let pairs = a.pixels.iter().zip(&b.pixels);
    pairs
        .map(|(p, q)| (*p - *q).abs().max_element())
        .fold(0.0, f32::max)
}

/// `lesson` rendered on `scene` at `settings`, on every core.
pub fn render<L: Lesson>(lesson: &L, scene: &Scene, settings: RenderSettings) -> Frame {
    let renderer = Renderer::new(None).expect("render threads");
    render_lesson(lesson, scene, settings, &renderer)
}

/// `lesson` rendered on `scene` at [`SMALL`] and compared with the committed snapshot `name`
/// (`tests/snapshots/NAME.png`) within [`DEFAULT_TOLERANCE`]. A frame with NaN pixels fails
/// first.
///
/// # Panics
/// When the picture differs: the message names the actual, expected and difference images
/// written for a person to look at.
pub fn snapshot<L: Lesson>(name: &str, lesson: &L, scene: &Scene) {
    let frame = render(lesson, scene, SMALL);
    assert_eq!(frame.nan_pixels(), 0, "{name}: NaN pixels");
    if let Err(message) = check(name, &to_rgb8(&frame, false), DEFAULT_TOLERANCE) {
        panic!("{message}");
    }
}

/// Checks that `L` prepares the scene its `--scale` and `--intersection` flags describe, each
/// alone and both together: the lessons keep the scene as loaded when neither changes it, and
/// that shortcut must not swallow either flag.
///
/// # Panics
/// When the prepared scene is not scaled as asked or intersects spheres another way. (Like any
/// helper that only asserts, replaced by nothing it would pass its callers vacuously, which no
/// test can see: each caller was seen failing against a `prepare_scene` that drops a flag.)
pub fn assert_prepares_scale_and_intersection<L: Lesson>() {
    use SphereIntersection::{Stable, Textbook};
    let scene = lesson_scene::<L>();
    assert_eq!(scene.sphere_intersection, Stable);
    let cases: [(&[&str], f32, SphereIntersection); 4] = [
        (&[], 1.0, Stable),
        (&["--scale", "4"], 4.0, Stable),
        (&["--intersection", "textbook"], 1.0, Textbook),
        (
            &["--scale", "4", "--intersection", "textbook"],
            4.0,
            Textbook,
        ),
    ];
    for (args, factor, method) in cases {
        let prepared = cli::<L>(args).lesson.prepare_scene(&scene);
        assert_eq!(prepared.sphere_intersection, method, "{args:?}");
        let position = factor * scene.camera.position;
        assert_eq!(prepared.camera.position, position, "{args:?}");
        let radius = factor * scene.spheres[0].radius;
        assert_eq!(prepared.spheres[0].radius, radius, "{args:?}");
    }
}

/// The first object of `scene` made of the material called `name`, if any: spheres first, in
/// the order the scene lists them, then planes.
pub fn object_with_material(scene: &Scene, name: &str) -> Option<ObjectId> {
    let index = scene.material_names.iter().position(|n| n == name)? as u32;
    let id = MaterialId(index);
    if let Some(i) = scene.spheres.iter().position(|s| s.material == id) {
        return Some(ObjectId::Sphere(i as u32));
    }
    let i = scene.planes.iter().position(|p| p.material == id)?;
    Some(ObjectId::Plane(i as u32))
}

/// Which pixels' camera rays (through the pixel centres) first hit `object`, row by row.
pub fn pixels_showing(scene: &Scene, object: ObjectId, settings: RenderSettings) -> Vec<bool> {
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

/// The names of the files in `dir`, sorted.
pub fn files_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("a folder")
        .map(|entry| {
            entry
                .expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn objects_are_found_by_their_material_spheres_first() {
        let scene = scene_from(
            "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nvfov = 40\n\
             [[sphere]]\ncenter = [0, 0, 0]\nradius = 1\nmaterial = \"a\"\n\
             [[sphere]]\ncenter = [2, 0, 0]\nradius = 1\nmaterial = \"b\"\n\
             [[plane]]\npoint = [0, -1, 0]\nnormal = [0, 1, 0]\nmaterial = \"b\"\n\
             [[plane]]\npoint = [0, -2, 0]\nnormal = [0, 1, 0]\nmaterial = \"c\"\n\
             [materials.a]\nkind = \"mirror\"\n[materials.b]\nkind = \"mirror\"\n\
             [materials.c]\nkind = \"mirror\"\n[materials.d]\nkind = \"mirror\"\n",
        );
        assert_eq!(object_with_material(&scene, "a"), Some(ObjectId::Sphere(0)));
        assert_eq!(object_with_material(&scene, "b"), Some(ObjectId::Sphere(1)));
        assert_eq!(object_with_material(&scene, "c"), Some(ObjectId::Plane(1)));
        assert_eq!(
            object_with_material(&scene, "d"),
            None,
            "no object is made of it"
        );
        assert_eq!(object_with_material(&scene, "e"), None, "no such material");
    }

    /// A ball in the middle of the picture covers pixels symmetric about both centre lines,
    /// sampled at the pixel centres: a mask shifted or squeezed would not be.
    #[test]
    fn pixels_showing_samples_each_pixel_at_its_centre() {
        let scene = scene_from(
            r#"
            [camera]
            position = [0.0, 0.0, 10.0]
            look_at  = [0.0, 0.0, 0.0]
            vfov     = 20.0
            [[sphere]]
            center   = [0.0, 0.0, 0.0]
            radius   = 1.0
            material = "m"
            [materials.m]
            kind  = "diffuse"
            color = [0.5, 0.5, 0.5]
            "#,
        );
        let (width, height) = (31, 17);
        let mask = pixels_showing(&scene, ObjectId::Sphere(0), settings(width, height));
        let at = |x: u32, y: u32| mask[(y * width + x) as usize];
        let shown = mask.iter().filter(|&&m| m).count();
        assert!(
            shown > 20 && shown < mask.len() / 2,
            "{shown} of {}",
            mask.len()
        );
        for y in 0..height {
            for x in 0..width {
                assert_eq!(at(x, y), at(width - 1 - x, y), "({x}, {y})");
                assert_eq!(at(x, y), at(x, height - 1 - y), "({x}, {y})");
            }
        }
    }
}
