//! Ask a pixel why: the tree of rays behind one pixel's colour, and what each ray adds to it
//! (`--explain X,Y`, and a click in the window).
//!
//! The pixel is traced as a render traces it (one sample, at the pixel's centre), with every
//! query the lesson's tracer makes of the scene watched: [`Scene::cast`],
//! [`Scene::occluded`] and [`Scene::transmittance`] tell this module what they were asked and
//! what they answered, and [`RayStats::not_cast`] what ray a bounce did not cast and the light
//! the lesson gives it instead (which counts as that ray's answer below). The queries make
//! the tree: a ray at depth `d + 1` leaves the hit of the
//! latest ray at depth `d` that hit something, as the depth-first recursion of every lesson's
//! tracer casts them.
//!
//! The tracer is not changed, and not read: what each ray is worth is *measured*, by tracing
//! the pixel again with that one ray's answer replaced, and every query that is neither in its
//! subtree nor one of its ancestors answered with no light (a nearest-hit query finds a black
//! matte surface, a shadow query finds its light blocked), so that only light through that ray
//! reaches the pixel. A tracer is linear in light, and what it casts depends on geometry and
//! weights, never on radiance. So, for every ray:
//! - its **contribution** (what it adds to the pixel) is the difference between such a trace
//!   and one in which the ray itself finds the black surface (a shadow ray: its light
//!   blocked);
//! - its **weight** (what its radiance is multiplied by on the way to the pixel: the product of
//!   the reflectances, R, T, tints and `(n1/n2)²` along its branch) is the same difference in
//!   a world whose sky and lights have radiance 1 and whose ambient light is 0, with the ray
//!   escaping to the sky (a shadow ray: its light clear) in the first trace;
//! - what it **brought back** is its contribution over its weight, per channel.
//!
//! Each is a difference of two traces in `f32` in which little else is lit, so it is exact to
//! about the rounding of itself. The light a lesson adds without a query (a flat tint) shows in
//! its ray's own light, [`Node::own`].
//!
//! Fresnel's R at a transparent surface is what the tracer multiplied the reflected ray's light
//! by: that ray's weight over the surface's, measured so whether the ray was cast or not.

use std::fmt;
use std::rc::Rc;
use std::time::Instant;

use glam::Vec3;

use crate::camera::Camera;
use crate::geometry::Hit;
use crate::lesson::Lesson;
use crate::material::{Diffuse, Material, MaterialId};
use crate::object::ObjectId;
use crate::optics::{fresnel, schlick, schlick_naive, thin_wall_fresnel, thin_wall_reflectance};
use crate::ray::{Ray, RayKind};
use crate::render::{MAX_RAYS, RenderSettings, camera_ray};
use crate::scene::{Background, Scene};
use crate::stats::RayStats;
use crate::watch::{self, Answer, Entry, Found, NotCast, Record, Watch};

mod cost;
mod print;

pub use cost::Measuring;

/// The most queries a pixel's tree may make for `--explain` (rays cast or not): each is
/// measured by tracing the pixel again four times. The recording stops as it reaches them,
/// so a larger tree is refused in about the time its first `MAX_QUERIES` rays take.
pub const MAX_QUERIES: usize = 20_000;

/// One pixel's ray tree, measured.
#[derive(Clone, Debug)]
pub struct Explanation {
    /// Column and row of the pixel.
    pub pixel: (u32, u32),
    /// The pixel's linear radiance, exactly as a render at one sample per pixel computes it.
    pub value: Vec3,
    /// The camera ray and everything it spawned.
    pub tree: Node,
    /// What measuring it cost.
    pub measuring: Measuring,
}

/// One ray of the tree.
#[derive(Clone, Debug)]
pub struct Node {
    pub kind: RayKind,
    pub depth: u32,
    pub origin: Vec3,
    pub direction: Vec3,
    /// What it met.
    pub reached: Reached,
    /// What its radiance is multiplied by on the way to the pixel, per channel.
    pub weight: Vec3,
    /// What it adds to the pixel: weight × what it brought back (for a ray not cast, what the
    /// lesson gives it instead: `--on-depth-exhausted`).
    pub contribution: Vec3,
    /// Its contribution less its children's: the light it adds itself (a matte surface's
    /// ambient light, the sky an escaping ray sees, a flat tint, all of a ray not cast's).
    /// Over the whole tree these add up to the pixel's value.
    pub own: Vec3,
    /// Fresnel at a transparent surface, when the weights of the ray's children say what it
    /// was (not where the surface's own weight is 0).
    pub fresnel: Option<FresnelAt>,
    /// The ray met a transparent surface beyond the critical angle: no refracted ray exists.
    pub total_internal_reflection: bool,
    pub children: Vec<Node>,
}

/// What a ray met.
#[derive(Clone, Debug)]
pub enum Reached {
    /// A surface.
    Surface(Surface),
    /// Nothing: it escaped to the background.
    Background,
    /// A shadow ray's light (`light` indexes the scene's lights), with the fraction of its
    /// radiance let through (0 blocked, 1 clear, between through glass).
    Light { light: Option<usize>, through: Vec3 },
    /// Not cast, and why.
    NotCast(NotCast),
}

/// A surface a ray hit.
#[derive(Clone, Debug)]
pub struct Surface {
    pub object: ObjectId,
    /// The material, its name in the scene file, and its kind.
    pub material_id: MaterialId,
    pub material: String,
    pub material_kind: &'static str,
    pub distance: f32,
    pub point: Vec3,
    /// The point relative to the object, as textures take it ([`Hit::local`]).
    pub local: Vec3,
    /// True when the ray arrived from outside, against the normal.
    pub front_face: bool,
    /// The angle between the ray and the surface's normal, in degrees.
    pub angle_degrees: f32,
    /// The index of refraction the ray arrives in, and (at an interface) the one beyond.
    pub ior_before: f32,
    pub ior_after: f32,
    /// The tint of the medium the ray arrives in ([`Scene::medium_tint`]), which a ray
    /// reflected here travels in too and is tinted by.
    pub tint_before: Vec3,
}

/// The reflectance a transparent surface reflected with, as the weights of the rays it
/// spawned measure it, and the models it agrees with.
#[derive(Clone, Debug, PartialEq)]
pub struct FresnelAt {
    /// Reflected; the rest, `t = 1 − r`, crosses (then times the tint and `(n1/n2)²`).
    pub r: f32,
    pub t: f32,
    /// Which formula gives that `r` here: `exact`, `schlick`, `schlick-naive`, `none` (no
    /// reflected ray: everything crosses, lessons 03 and 04) or `total internal reflection`;
    /// `unknown` if none does.
    pub model: &'static str,
}

/// Traces `ray` with `lesson` under `watch`, and hands the watch back.
fn traced<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    ray: &Ray,
    watch: Watch,
) -> (Vec3, Watch, RayStats) {
    watch::start(watch);
    let mut stats = RayStats::watched();
    let value = lesson.trace(scene, ray, &mut stats);
    let watch = watch::stop().expect("the watch is set until the trace ends");
    (value, watch, stats)
}

/// Why `--explain` cannot explain a pixel.
#[derive(Debug, PartialEq)]
pub enum CannotExplain {
    /// The pixel is not in the image.
    OutsideImage { pixel: (u32, u32), size: (u32, u32) },
    /// Its tree has more than `most` rays (cast or not): the recording stopped there, so how
    /// many more is not known. `asked` is every query the trace made, the `most` recorded and
    /// those past them, each answered at once with no light so that its branch ended there.
    TooManyRays { most: usize, asked: usize },
    /// Measuring its tree of `queries` rays would cast `rays` rays, past `max_rays`
    /// (`--max-rays`).
    TooCostly {
        queries: usize,
        rays: u64,
        max_rays: f64,
    },
}

impl fmt::Display for CannotExplain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CannotExplain::OutsideImage { pixel, size } => write!(
                f,
                "pixel {},{} is outside the {}x{} image: X from 0 to {}, Y from 0 to {}",
                pixel.0,
                pixel.1,
                size.0,
                size.1,
                size.0 - 1,
                size.1 - 1
            ),
            CannotExplain::TooManyRays { most, .. } => write!(
                f,
                "the pixel's tree is too large to explain: more than {most} rays (each is \
                 measured by tracing the pixel again; the trace stopped at {most}, so how many \
                 more is not known); lower the depth"
            ),
            CannotExplain::TooCostly {
                queries,
                rays,
                max_rays,
            } => write!(
                f,
                "measuring the pixel's tree of {queries} rays would cast {:.1e} rays (each ray is \
                 traced again four times, with the rays before it), past --max-rays {max_rays:.0e}: \
                 lower the depth, or raise --max-rays to go ahead",
                *rays as f64
            ),
        }
    }
}

impl std::error::Error for CannotExplain {}

/// Traces pixel `pixel` of the image `settings` describe (one sample, at its centre) with
/// `lesson` on `scene` (as the lesson prepares it), and measures every ray of its tree: of at
/// most [`MAX_QUERIES`] rays, whose measuring casts at most [`MAX_RAYS`] rays.
pub fn explain<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    pixel: (u32, u32),
) -> Result<Explanation, CannotExplain> {
    explain_within(lesson, scene, settings, pixel, (MAX_QUERIES, MAX_RAYS))
}

/// [`explain`], refusing a tree of more than `max_queries` queries, or one whose measuring
/// would cast more than `max_rays` (a window's click, under the window's `--max-rays`).
pub fn explain_within<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    pixel: (u32, u32),
    (max_queries, max_rays): (usize, f64),
) -> Result<Explanation, CannotExplain> {
    let bounds = Bounds {
        queries: max_queries,
        rays: max_rays,
        report: None,
    };
    explain_bounded(lesson, scene, settings, pixel, bounds)
}

/// [`explain`] as `--explain` runs it: refusing a measuring estimated to cast more than
/// `max_rays` rays (`--max-rays`), and saying on stderr, under the lesson's `name`, one
/// estimated to take more than a second before it starts; with `progress` (no `--quiet`), how
/// far it has got while it runs.
pub fn explain_reporting<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    pixel: (u32, u32),
    max_rays: f64,
    name: &'static str,
    progress: bool,
) -> Result<Explanation, CannotExplain> {
    let bounds = Bounds {
        queries: MAX_QUERIES,
        rays: max_rays,
        report: Some((name, progress)),
    };
    explain_bounded(lesson, scene, settings, pixel, bounds)
}

/// How far one explanation may go.
struct Bounds {
    /// The most rays of the tree (cast or not).
    queries: usize,
    /// The most rays its measuring may cast.
    rays: f64,
    /// The lesson's name to say a long measuring under, and whether to show its progress;
    /// `None`: silent.
    report: Option<(&'static str, bool)>,
}

fn explain_bounded<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    pixel: (u32, u32),
    bounds: Bounds,
) -> Result<Explanation, CannotExplain> {
    let (x, y) = pixel;
    if x >= settings.width || y >= settings.height {
        return Err(CannotExplain::OutsideImage {
            pixel,
            size: (settings.width, settings.height),
        });
    }
    let scene = lesson.prepare_scene(scene);
    let one = RenderSettings { spp: 1, ..settings };
    let camera = Camera::new(&scene.camera, one.width, one.height);
    let ray = camera_ray(
        &camera,
        &scene.media_at(scene.camera.position),
        one,
        x,
        y,
        0,
    );

    let recording = Instant::now();
    let (value, watch, stats) = traced(
        lesson,
        &scene,
        &ray,
        Watch::Record(Record::within(bounds.queries)),
    );
    let record_seconds = recording.elapsed().as_secs_f64();
    let Watch::Record(mut record) = watch else {
        unreachable!("a recording stays one");
    };
    if record.overflowed() {
        return Err(CannotExplain::TooManyRays {
            most: bounds.queries,
            asked: record.entries.len() + record.cut,
        });
    }
    record.notice_tir(stats.total_internal_reflections);
    let entries = record.entries;

    // Depth first, a ray's subtree is the queries after it until one no deeper than itself.
    let ends: Rc<[usize]> = cost::subtree_ends(&entries).into();
    let rays = cost::replay_rays(&entries, &ends);
    let estimated_rays: u64 = rays.iter().sum();
    if estimated_rays as f64 > bounds.rays {
        return Err(CannotExplain::TooCostly {
            queries: entries.len(),
            rays: estimated_rays,
            max_rays: bounds.rays,
        });
    }
    // The record's own time per ray it cast, for the replays' rays. (Only said on stderr,
    // past a second: no test measures time, so a mutant of this arithmetic is seen by none.)
    let seconds = record_seconds * estimated_rays as f64 / stats.total().max(1) as f64;
    let mut reporter = cost::Reporter::new(bounds.report, pixel, estimated_rays, seconds);

    // The scene with a black matte material to replace hits with, and the same with the sky
    // and every light of radiance 1 and no ambient light: there the light through one ray,
    // escaping or finding its light clear, is its weight.
    let (real, black) = with_black(&scene);
    let mut dark = real.clone();
    dark.background = Background::Constant(Vec3::ONE);
    dark.ambient = Vec3::ZERO;
    for light in &mut dark.lights {
        light.intensity = Vec3::ONE;
    }
    let mut rays_cast = 0;
    let mut replay = |scene: &Scene, query: usize, answer: Answer| {
        let watch = Watch::Replace {
            query,
            answer,
            black,
            ends: ends.clone(),
            seen: 0,
        };
        let (value, _, stats) = traced(lesson, scene, &ray, watch);
        rays_cast += stats.total();
        value
    };
    let mut measured = Vec::with_capacity(entries.len());
    let mut done = 0;
    for (query, entry) in entries.iter().enumerate() {
        let (gone, clear, blocked) = match entry.found {
            Found::Light(_) => (Answer::Block, Answer::Unblock, Answer::Block),
            _ => (Answer::Black, Answer::Escape, Answer::Black),
        };
        // Each a difference of two traces in which only light through this ray reaches the
        // pixel: of two small numbers, not of two pixel values.
        let contribution = replay(&real, query, Answer::Keep) - replay(&real, query, gone);
        // (In the dark world the trace with the ray blocked is black wherever the lesson adds
        // no light of its own on the ray's way, as on every lesson's default scene: there `+`
        // for this `-` changes nothing a test sees.)
        let weight = replay(&dark, query, clear) - replay(&dark, query, blocked);
        measured.push((weight, contribution));
        // (Progress, seen only on a terminal or stderr in time.)
        done += rays[query];
        reporter.set(done);
    }
    let tree = build_tree(&scene, &entries, &measured);
    let measuring = Measuring {
        queries: entries.len(),
        estimated_rays,
        rays_cast,
    };
    Ok(Explanation {
        pixel,
        value,
        tree,
        measuring,
    })
}

/// `scene` with one more material, black and matte, and its id.
fn with_black(scene: &Scene) -> (Scene, MaterialId) {
    let mut scene = scene.clone();
    let id = MaterialId(scene.materials.len() as u32);
    scene.materials.push(Material::Diffuse(Diffuse {
        color: Vec3::ZERO,
        checker: None,
    }));
    scene
        .material_names
        .push("(black, for --explain)".to_string());
    (scene, id)
}

/// The tree of `entries`, in the order they were made: each ray's parent is the latest ray
/// before it, one level shallower, that hit a surface. (Depth first, the latest ray one level
/// shallower always hit one: a ray's children come straight after it, before its siblings.
/// So the test of the hit changes nothing, and is there to say what a parent is.)
fn build_tree(scene: &Scene, entries: &[Entry], measured: &[(Vec3, Vec3)]) -> Node {
    let mut nodes: Vec<Node> = entries
        .iter()
        .zip(measured)
        .map(|(entry, measured)| node(scene, entry, *measured))
        .collect();
    let parents = cost::parents(entries);
    // Children are attached deepest first, so that each node is complete when it moves; each
    // node's come last first, and are put in order as it moves.
    for i in (1..nodes.len()).rev() {
        let mut child = std::mem::replace(&mut nodes[i], placeholder());
        child.children.reverse();
        match parents[i] {
            Some(parent) => nodes[parent].children.push(child),
            None => nodes[0].children.push(child), // cannot happen: every ray has a parent
        }
    }
    nodes[0].children.reverse();
    let mut root = nodes.swap_remove(0);
    finish(scene, &mut root);
    root
}

fn placeholder() -> Node {
    Node {
        kind: RayKind::Camera,
        depth: 0,
        origin: Vec3::ZERO,
        direction: Vec3::ZERO,
        reached: Reached::Background,
        weight: Vec3::ZERO,
        contribution: Vec3::ZERO,
        own: Vec3::ZERO,
        fresnel: None,
        total_internal_reflection: false,
        children: Vec::new(),
    }
}

fn node(scene: &Scene, entry: &Entry, (weight, contribution): (Vec3, Vec3)) -> Node {
    let ray = &entry.ray;
    let reached = match &entry.found {
        Found::Hit(hit) => Reached::Surface(surface(scene, ray, hit)),
        Found::Nothing => Reached::Background,
        Found::Light(through) => Reached::Light {
            light: light_of(scene, ray),
            through: *through,
        },
        Found::NotCast(why) => Reached::NotCast(*why),
    };
    Node {
        kind: ray.kind,
        depth: ray.depth,
        origin: ray.origin,
        direction: ray.dir,
        reached,
        weight,
        contribution,
        own: Vec3::ZERO,
        fresnel: None,
        total_internal_reflection: entry.tir,
        children: Vec::new(),
    }
}

fn surface(scene: &Scene, ray: &Ray, hit: &Hit) -> Surface {
    let arriving = hit.arriving(ray);
    let material = scene.material(hit.material);
    let before = arriving.media.ior();
    // A hit that `Scene::cast` returns is always an interface (it passes through the rest),
    // so the guard holds for every hit seen here: `true` for it is an equivalent mutant. It
    // stays, so that the function says what it means for any hit.
    let after = match material.solid_medium() {
        Some(medium) if arriving.media.is_interface(hit.object, medium) => {
            arriving.media.crossing(hit.object, medium).ior()
        }
        _ => before,
    };
    Surface {
        object: hit.object,
        material_id: hit.material,
        material: scene.material_names[hit.material.0 as usize].clone(),
        material_kind: material.kind(),
        distance: hit.t,
        point: hit.point,
        local: hit.local,
        front_face: hit.front_face(ray.dir),
        angle_degrees: ray.dir.dot(hit.normal).abs().min(1.0).acos().to_degrees(),
        ior_before: before,
        ior_after: after,
        tint_before: scene.medium_tint(&arriving.media),
    }
}

/// The light a shadow ray is cast towards: the one whose direction from the ray's origin is
/// nearest the ray's.
fn light_of(scene: &Scene, ray: &Ray) -> Option<usize> {
    scene
        .lights
        .iter()
        .enumerate()
        .filter_map(|(i, light)| {
            light
                .direction_from(ray.origin)
                .map(|(d, _)| (i, d.dot(ray.dir)))
        })
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// Fills in what needs the children: each node's own light and Fresnel's R at glass.
fn finish(scene: &Scene, node: &mut Node) {
    for child in &mut node.children {
        finish(scene, child);
    }
    let children: Vec3 = node.children.iter().map(|c| c.contribution).sum();
    node.own = node.contribution - children;
    node.fresnel = fresnel_at(scene, node);
}

/// What a transparent surface reflected with, from the weights of the rays it spawned (cast
/// or not: what the tracer multiplied their light by).
fn fresnel_at(scene: &Scene, node: &Node) -> Option<FresnelAt> {
    let Reached::Surface(surface) = &node.reached else {
        return None;
    };
    let Material::Dielectric(glass) = scene.material(surface.material_id) else {
        return None;
    };
    if node.total_internal_reflection {
        return Some(FresnelAt {
            r: 1.0,
            t: 0.0,
            model: "total internal reflection",
        });
    }
    // What a reflected ray's weight is beside this ray's, but for R: the tint of the medium
    // both travel in, which tints the reflected ray's light again.
    let weight = node.weight * surface.tint_before;
    let of_kind = |kind| node.children.iter().find(|c| c.kind == kind);
    let reflected = of_kind(RayKind::Reflection).map(|c| c.weight);
    let refracted = of_kind(RayKind::Refraction);
    // The channel carrying most weight: R is the same in every channel.
    let channel = weight.max_position();
    let r = match (reflected, refracted) {
        (Some(reflected), _) if weight[channel] > 0.0 => reflected[channel] / weight[channel],
        (None, Some(_)) => {
            return Some(FresnelAt {
                r: 0.0,
                t: 1.0,
                model: "none",
            });
        }
        _ => return None,
    };
    let cos = surface.angle_degrees.to_radians().cos();
    let (n1, n2) = (surface.ior_before, surface.ior_after);
    let candidates: [(&'static str, f32); 3] = if glass.thin_walled {
        [
            ("exact", thin_wall_fresnel(cos, n1, glass.ior)),
            (
                "schlick",
                thin_wall_reflectance(schlick(cos, n1, glass.ior)),
            ),
            (
                "schlick-naive",
                thin_wall_reflectance(schlick_naive(cos, n1, glass.ior)),
            ),
        ]
    } else {
        [
            ("exact", fresnel(cos, n1, n2).reflectance()),
            ("schlick", schlick(cos, n1, n2)),
            ("schlick-naive", schlick_naive(cos, n1, n2)),
        ]
    };
    let model = candidates
        .iter()
        .find(|(_, candidate)| (candidate - r).abs() <= 1e-4 * r.max(1e-3))
        .map_or("unknown", |(name, _)| name);
    Some(FresnelAt {
        r,
        t: 1.0 - r,
        model,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lesson::NoLab;
    use crate::ray::RayKind;
    use serde_json::json;

    crate::switches! {
        /// A made-up lesson: mirrors reflect up to a depth, matte surfaces see one light,
        /// glass is always totally reflecting and brings back nothing.
        #[derive(clap::Args, Clone, Debug)]
        struct Toy {
            /// Deepest ray cast
            #[arg(long, default_value_t = 4)]
            depth: u32,
        }
    }

    /// What a ray the toy does not cast brings back.
    const UNCAST: Vec3 = Vec3::new(0.25, 0.5, 1.0);

    impl Lesson for Toy {
        const NAME: &'static str = "toy";
        const TITLE: &'static str = "a toy";
        type Lab = NoLab;

        fn trace(&self, scene: &Scene, ray: &Ray, stats: &mut RayStats) -> Vec3 {
            let Some(hit) = scene.cast(ray, f32::INFINITY, stats) else {
                return scene.background.radiance(ray.dir);
            };
            match scene.material(hit.material) {
                Material::Mirror(mirror) => {
                    let dir = crate::optics::reflect(ray.dir, hit.normal);
                    let next = ray.spawn(RayKind::Reflection, hit.point, dir, hit.object);
                    if next.depth > self.depth {
                        let uncast = stats.not_cast(&next, NotCast::OutOfDepth, UNCAST);
                        return mirror.reflectance() * uncast;
                    }
                    mirror.reflectance() * self.trace(scene, &next, stats)
                }
                Material::Diffuse(diffuse) => {
                    let albedo = diffuse.albedo(hit.local);
                    let mut radiance = albedo * scene.ambient;
                    for light in &scene.lights {
                        let (to_light, distance) = light.direction_from(hit.point).unwrap();
                        let cos = hit.normal.dot(to_light).max(0.0);
                        let origin = hit.point + 1e-3 * hit.normal;
                        let shadow = ray.spawn(RayKind::Shadow, origin, to_light, hit.object);
                        if !scene.occluded(&shadow, distance, stats) {
                            radiance += albedo * light.intensity * cos;
                        }
                    }
                    radiance
                }
                Material::Dielectric(_) => {
                    stats.total_internal_reflections += 1;
                    Vec3::ZERO
                }
            }
        }
    }

    /// A half-silvered ball in front of the camera, a glass ball beside it, a matte floor, one
    /// light above.
    fn scene() -> Scene {
        let source = r#"
            ambient = [0.1, 0.1, 0.1]
            [camera]
            position = [0.0, 0.0, 0.0]
            look_at  = [0.0, 0.0, -1.0]
            vfov     = 90.0
            [background]
            kind  = "constant"
            color = [0.2, 0.3, 0.4]
            [[light]]
            position  = [0.0, 10.0, -5.0]
            intensity = [1.0, 0.5, 0.25]
            [[sphere]]
            center   = [0.0, 0.0, -5.0]
            radius   = 1.0
            material = "silver"
            [[sphere]]
            center   = [3.0, 0.0, -5.0]
            radius   = 1.0
            material = "glass"
            [[plane]]
            point    = [0.0, -2.0, 0.0]
            normal   = [0.0, 1.0, 0.0]
            material = "floor"
            [materials.silver]
            kind      = "mirror"
            tint      = [0.5, 0.5, 0.5]
            [materials.glass]
            kind = "dielectric"
            ior  = 1.5
            [materials.floor]
            kind  = "diffuse"
            color = [0.8, 0.8, 0.8]
        "#;
        Scene::from_toml(source, "toy.toml").unwrap()
    }

    const SETTINGS: RenderSettings = RenderSettings {
        width: 21,
        height: 21,
        spp: 1,
    };

    fn centre() -> Explanation {
        explain(&Toy::default(), &scene(), SETTINGS, (10, 10)).unwrap()
    }

    #[test]
    fn a_mirror_passes_on_its_tint_as_weight() {
        let why = centre();
        let root = &why.tree;
        assert!(matches!(&root.reached, Reached::Surface(s) if s.material == "silver"));
        assert_eq!(root.weight, Vec3::ONE);
        assert_eq!(root.contribution, why.value);
        let [reflected] = &root.children[..] else {
            panic!("one reflected ray: {root:?}");
        };
        // Head-on, back past the camera into the sky.
        assert_eq!(reflected.kind, RayKind::Reflection);
        assert_eq!(reflected.depth, 1);
        assert!(matches!(reflected.reached, Reached::Background));
        assert_eq!(reflected.weight, Vec3::splat(0.5));
        let sky = Vec3::new(0.2, 0.3, 0.4);
        assert_eq!(reflected.contribution, 0.5 * sky);
        assert_eq!(reflected.radiance(), sky.to_array().map(Some));
        assert_eq!(why.value, 0.5 * sky);
        assert_eq!(root.own, Vec3::ZERO, "the mirror adds nothing itself");
        assert_eq!(reflected.own, 0.5 * sky);
        assert_eq!(reflected.ended(), Some("escaped: sees the background"));
        assert_eq!(root.ended(), None);
    }

    #[test]
    fn a_matte_surface_is_lit_through_its_shadow_ray() {
        // The bottom row looks at the floor, in front of the balls.
        let why = explain(&Toy::default(), &scene(), SETTINGS, (10, 20)).unwrap();
        let root = &why.tree;
        let [shadow] = &root.children[..] else {
            panic!("one shadow ray: {root:?}");
        };
        assert_eq!(shadow.kind, RayKind::Shadow);
        let Reached::Light { light, through } = shadow.reached else {
            panic!("{shadow:?}");
        };
        assert_eq!((light, through), (Some(0), Vec3::ONE));
        let intensity = Vec3::new(1.0, 0.5, 0.25);
        let brought = shadow.radiance().map(Option::unwrap);
        assert!((Vec3::from(brought) - intensity).abs().max_element() < 1e-6);
        let weight = shadow.weight;
        // Albedo 0.8 times the cosine at the light, the same in every channel.
        assert!(
            weight.x > 0.0 && weight.x < 0.8 && weight.x == weight.z,
            "{weight}"
        );
        assert!(
            (root.own - Vec3::splat(0.08)).abs().max_element() < 1e-6,
            "ambient"
        );
        assert_eq!(
            shadow.ended(),
            Some("a shadow ray: it asks whether the light is in view")
        );
        let ended = root.ended().unwrap();
        assert!(ended.starts_with("a matte surface"), "{ended}");
    }

    #[test]
    fn total_internal_reflection_is_told_at_its_surface() {
        // Right of centre: the glass ball.
        let why = explain(&Toy::default(), &scene(), SETTINGS, (16, 10)).unwrap();
        let root = &why.tree;
        assert!(matches!(&root.reached, Reached::Surface(s) if s.material == "glass"));
        assert!(root.total_internal_reflection);
        let fresnel = root.fresnel.as_ref().unwrap();
        assert_eq!(
            (fresnel.r, fresnel.model),
            (1.0, "total internal reflection")
        );
        let plain = centre();
        assert!(!plain.tree.total_internal_reflection);
        assert!(
            plain
                .tree
                .walk()
                .iter()
                .all(|n| !n.total_internal_reflection)
        );
    }

    #[test]
    fn a_ray_not_cast_is_shown_with_its_light_as_its_own() {
        let toy = Toy { depth: 0 };
        let why = explain(&toy, &scene(), SETTINGS, (10, 10)).unwrap();
        let [uncast] = &why.tree.children[..] else {
            panic!("{:?}", why.tree);
        };
        assert!(matches!(
            uncast.reached,
            Reached::NotCast(NotCast::OutOfDepth)
        ));
        assert_eq!((uncast.kind, uncast.depth), (RayKind::Reflection, 1));
        // The mirror's tint is the weight of the ray it did not cast, and the light the toy
        // gives that ray is what it brought back: all of it its own, none of it the mirror's.
        assert_eq!(uncast.weight, Vec3::splat(0.5));
        assert_eq!(uncast.radiance(), UNCAST.to_array().map(Some));
        assert_eq!(uncast.contribution, 0.5 * UNCAST);
        assert_eq!(uncast.own, 0.5 * UNCAST);
        assert_eq!(why.tree.own, Vec3::ZERO);
        assert_eq!(uncast.ended(), Some("not cast: past the depth limit"));
        assert_eq!(why.value, 0.5 * UNCAST);
        let text = why.to_string();
        let line = text.lines().nth(3).unwrap();
        assert_eq!(
            line,
            "  reflection d1: not cast (depth); w 0.5; brought [0.25 0.5 1]; \
             adds [0.12 0.25 0.5]"
        );
        let json = why.to_json();
        assert_eq!(
            json["tree"]["children"][0]["weight"],
            json!([0.5, 0.5, 0.5])
        );
        assert_eq!(
            json["tree"]["children"][0]["ended"],
            "not cast: past the depth limit"
        );
    }

    #[test]
    fn the_json_holds_every_ray_with_what_it_met() {
        let json = centre().to_json();
        assert_eq!(json["pixel"], json!([10, 10]));
        let value = centre().value;
        assert_eq!(json["value"], json!([value.x, value.y, value.z]));
        let tree = &json["tree"];
        assert_eq!(tree["kind"], "camera");
        assert_eq!(tree["depth"], 0);
        assert_eq!(tree["weight"], json!([1.0, 1.0, 1.0]));
        assert_eq!(tree["hit"]["object"], "sphere 0");
        assert_eq!(tree["hit"]["material"], "silver");
        assert_eq!(tree["hit"]["material_kind"], "mirror");
        assert_eq!(tree["hit"]["face"], "front");
        assert!(tree["hit"]["angle_degrees"].as_f64().unwrap() < 1e-3);
        assert_eq!(tree["hit"]["ior_before"], 1.0);
        let child = &tree["children"][0];
        assert_eq!(child["kind"], "reflection");
        assert_eq!(child["weight"], json!([0.5, 0.5, 0.5]));
        assert_eq!(child["radiance"].as_array().unwrap().len(), 3);
        assert_eq!(child["children"], json!([]));
        assert_eq!(child.get("hit"), None);
    }

    #[test]
    fn the_text_is_one_ray_a_line_indented_by_depth() {
        let text = centre().to_string();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines.len(), 4, "{text}");
        assert!(lines[0].starts_with("pixel 10,10: linear radiance [0.1000, 0.1500, 0.2000]"));
        assert_eq!(lines[2], "camera d0: \"silver\" front 0.0°; w 1");
        assert_eq!(
            lines[3],
            "  reflection d1: the background; w 0.5; adds [0.1 0.15 0.2]"
        );
    }

    #[test]
    fn a_tree_too_big_to_measure_is_refused_as_its_record_reaches_the_bound() {
        let toy = Toy::default();
        // The centre: the camera ray and the one it reflects.
        let refused =
            explain_within(&toy, &scene(), SETTINGS, (10, 10), (1, MAX_RAYS)).unwrap_err();
        assert_eq!(refused, CannotExplain::TooManyRays { most: 1, asked: 2 });
        assert!(
            refused
                .to_string()
                .starts_with("the pixel's tree is too large to explain: more than 1 rays")
        );
        assert!(explain_within(&toy, &scene(), SETTINGS, (10, 10), (2, MAX_RAYS)).is_ok());
        // The measuring's bound is the one given (a window's --max-rays): 7 rays here.
        let within = |rays| explain_within(&toy, &scene(), SETTINGS, (10, 10), (2, rays));
        assert!(within(7.0).is_ok());
        assert!(matches!(
            within(6.0),
            Err(CannotExplain::TooCostly { rays: 7, .. })
        ));
    }

    #[test]
    fn a_measuring_past_max_rays_is_refused_before_it_starts() {
        let toy = Toy::default();
        let why = centre();
        // The camera ray: cast by the one replay that keeps it, with the ray it reflects;
        // the reflected ray: its ancestor by all four, itself by one.
        assert_eq!(why.measuring.estimated_rays, 2 + 4 + 1);
        assert_eq!(why.measuring.rays_cast, why.measuring.estimated_rays);
        let most = why.measuring.estimated_rays as f64;
        let bounds = |rays| Bounds {
            queries: MAX_QUERIES,
            rays,
            report: None,
        };
        let at_most = explain_bounded(&toy, &scene(), SETTINGS, (10, 10), bounds(most));
        assert!(at_most.is_ok());
        let refused =
            explain_bounded(&toy, &scene(), SETTINGS, (10, 10), bounds(most - 1.0)).unwrap_err();
        assert_eq!(
            refused,
            CannotExplain::TooCostly {
                queries: 2,
                rays: 7,
                max_rays: most - 1.0
            }
        );
        let message = refused.to_string();
        assert!(message.contains("would cast 7.0e0 rays"), "{message}");
        assert!(message.contains("past --max-rays 6e0"), "{message}");
    }
}
