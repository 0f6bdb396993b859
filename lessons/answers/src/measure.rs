//! What the questions measure with: a lesson's switches from flags, its scenes (as shipped,
//! or with a few lines added), small renders, first hits, ray trees and pixel differences.

use anyhow::{Context, Result, anyhow};
use common::Vec3;
use common::camera::Camera;
use common::compare::{DIFFER_LEVELS, Shown, difference};
use common::explain::{Explanation, explain};
use common::image_io::to_rgb8;
use common::lesson::{Lesson, default_scene, render_lesson, scenes_dir};
use common::material::{Material, MaterialId};
use common::object::ObjectId;
use common::render::{Frame, RenderSettings, Renderer, camera_ray};
use common::scene::Scene;
use common::stats::RayStats;

/// `width × height`, one sample per pixel at its centre.
pub const fn size(width: u32, height: u32) -> RenderSettings {
    RenderSettings {
        width,
        height,
        spp: 1,
    }
}

/// Lesson `L`'s switches as the command line `flags` sets them.
pub fn switches<L: Lesson>(flags: &[&str]) -> Result<L> {
    let argv = std::iter::once(L::NAME).chain(flags.iter().copied());
    common::cli::parse::<L, _, _>(argv)
        .map(|cli| cli.lesson)
        .map_err(|err| anyhow!("{} {}: {err}", L::NAME, flags.join(" ")))
}

/// Lesson `L`'s default scene, as the lesson loads it.
pub fn lesson_scene<L: Lesson>() -> Result<Scene> {
    common::cli::load_scene(&default_scene::<L>())
}

/// The scene file `name` of `scenes/`.
pub fn workbook_scene(name: &str) -> Result<Scene> {
    common::cli::load_scene(&scenes_dir().join(name))
}

/// Lesson `L`'s default scene with the TOML text `more` added at its end (a ball, say), as
/// a student adds it to a copy of the file.
pub fn lesson_scene_with<L: Lesson>(more: &str) -> Result<Scene> {
    let path = default_scene::<L>();
    let source =
        std::fs::read_to_string(&path).with_context(|| format!("reading {}", path.display()))?;
    let name = format!("{} with {more:?}", path.display());
    Ok(Scene::from_toml_in(
        &format!("{source}\n{more}"),
        &name,
        &scenes_dir(),
    )?)
}

/// `lesson` rendered on `scene` at `settings`, on every core.
pub fn render<L: Lesson>(lesson: &L, scene: &Scene, settings: RenderSettings) -> Result<Frame> {
    let renderer = Renderer::new(None)?;
    Ok(render_lesson(lesson, scene, settings, &renderer))
}

/// The index of the material called `name` in `scene`.
pub fn material(scene: &Scene, name: &str) -> Result<MaterialId> {
    let index = scene
        .material_names
        .iter()
        .position(|n| n == name)
        .ok_or_else(|| anyhow!("the scene has no material `{name}`"))?;
    Ok(MaterialId(index as u32))
}

/// The index of the first sphere made of the material called `name`.
pub fn sphere_of(scene: &Scene, name: &str) -> Result<usize> {
    let id = material(scene, name)?;
    scene
        .spheres
        .iter()
        .position(|s| s.material == id)
        .ok_or_else(|| anyhow!("no sphere of the scene is made of `{name}`"))
}

/// The index of the first plane made of the material called `name`.
pub fn plane_of(scene: &Scene, name: &str) -> Result<usize> {
    let id = material(scene, name)?;
    scene
        .planes
        .iter()
        .position(|p| p.material == id)
        .ok_or_else(|| anyhow!("no plane of the scene is made of `{name}`"))
}

/// The index of refraction of the dielectric material called `name`.
pub fn ior(scene: &Scene, name: &str) -> Result<f32> {
    match scene.material(material(scene, name)?) {
        Material::Dielectric(glass) => Ok(glass.ior),
        other => Err(anyhow!("`{name}` is {}, not a dielectric", other.kind())),
    }
}

/// What each pixel's camera ray (through the pixel's centre) meets first, row by row.
pub fn first_hits(scene: &Scene, settings: RenderSettings) -> Vec<Option<ObjectId>> {
    let camera = Camera::new(&scene.camera, settings.width, settings.height);
    let media = scene.media_at(scene.camera.position);
    let mut hits = Vec::new();
    for y in 0..settings.height {
        for x in 0..settings.width {
            let ray = camera_ray(&camera, &media, settings, x, y, 0);
            hits.push(scene.hit(&ray, f32::INFINITY).map(|hit| hit.object));
        }
    }
    hits
}

/// The pixels, `(x, y)`, whose camera rays meet `object` first.
pub fn pixels_of(scene: &Scene, settings: RenderSettings, object: ObjectId) -> Vec<(u32, u32)> {
    let hits = first_hits(scene, settings);
    (0..settings.height)
        .flat_map(|y| (0..settings.width).map(move |x| (x, y)))
        .filter(|&(x, y)| hits[(y * settings.width + x) as usize] == Some(object))
        .collect()
}

/// The ray counts of one pixel's camera ray and everything it spawns, traced as a render at
/// one sample per pixel traces it.
pub fn pixel_stats<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    (x, y): (u32, u32),
) -> (Vec3, RayStats) {
    let scene = lesson.prepare_scene(scene);
    let camera = Camera::new(&scene.camera, settings.width, settings.height);
    let media = scene.media_at(scene.camera.position);
    let ray = camera_ray(&camera, &media, settings, x, y, 0);
    let mut stats = RayStats::default();
    let value = lesson.trace(&scene, &ray, &mut stats);
    (value, stats)
}

/// The ray tree of pixel `(x, y)`, as `--explain X,Y` prints it.
pub fn tree<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    pixel: (u32, u32),
) -> Result<Explanation> {
    explain(lesson, scene, settings, pixel).map_err(|err| anyhow!("{pixel:?}: {err}"))
}

/// How many pixels of `a` and `b` (frames of one size) are more than 2 of 255 levels apart
/// in some channel of their PNGs, as `--compare` counts them in `frac_differ`.
pub fn differing_pixels(a: &Frame, b: &Frame) -> usize {
    let fraction = difference(&Shown::new(a), &Shown::new(b), "a", "b").frac_differ;
    (fraction * a.pixels.len() as f64).round() as usize
}

/// Which pixels of `a` and `b` (frames of one size) are more than [`DIFFER_LEVELS`] apart in
/// some channel of their PNGs, row by row.
pub fn visibly_different(a: &Frame, b: &Frame) -> Vec<bool> {
    let (a, b) = (to_rgb8(a, false), to_rgb8(b, false));
    a.pixels()
        .zip(b.pixels())
        .map(|(p, q)| (0..3).any(|c| p[c].abs_diff(q[c]) > DIFFER_LEVELS))
        .collect()
}

/// The mean of `pixels`' positions: where on the picture they are, on average.
pub fn middle(pixels: &[(u32, u32)]) -> Option<(u32, u32)> {
    let n = pixels.len() as f64;
    let (sx, sy) = pixels.iter().fold((0.0, 0.0), |(sx, sy), &(x, y)| {
        (sx + f64::from(x), sy + f64::from(y))
    });
    let (cx, cy) = (sx / n, sy / n);
    pixels.iter().copied().min_by(|a, b| {
        let d = |p: &(u32, u32)| (f64::from(p.0) - cx).powi(2) + (f64::from(p.1) - cy).powi(2);
        d(a).total_cmp(&d(b))
    })
}
