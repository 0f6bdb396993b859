//! Lesson 02: self-intersection "acne", and its fix.
//!
//! Lesson 01 started every new ray exactly at the hit point; rounding often put that point just
//! inside the surface, and the new ray hit the surface it was leaving. The fix:
//! move the new ray's origin a little along the normal, to the side the new ray leaves
//! towards.
//!
//! How far? A fixed `epsilon` works at one scene scale only: the rounding error of a hit
//! point grows with its coordinates, so `--scale 1e4` brings the acne back, while at small
//! scales the same epsilon is larger than the scene's details and shadows detach from what
//! casts them (the floor is shaded as if it were epsilon higher). `--offset scaled` moves the
//! origin by an amount that grows with the hit point's coordinates, and holds at every scale
//! of the whole scene.
//!
//! Precision fails a second way: a small object far from the ray origin (a telephoto view of
//! a sphere thousands of radii away). The textbook quadratic's hit point error grows like
//! `ulp · |oc|² / r`, and from a few hundred radii on it outgrows any offset; scaling the
//! scene keeps `|oc|/r`, so only a telephoto view shows it. `--intersection stable` (the
//! default) is the numerically stable form (see `common::geometry::SphereIntersection`).
//! `--sweep` measures both failures.

pub mod lab;

use std::borrow::Cow;

use common::Vec3;
use common::geometry::{Hit, SphereIntersection};
use common::lab::scaled;
use common::lesson::{Lesson, not_taught_yet};
use common::material::{Diffuse, Material};
use common::optics::reflect;
use common::ray::{Ray, RayKind, offset_fixed, offset_scaled, offset_ulps};
use common::scene::Scene;
use common::stats::RayStats;
use common::switch::{Cycle, Decades, Flip, Toggle, number_in};

/// How many surfaces a path may bounce off before it gives up and returns black. Lesson 06 is
/// about choosing this; here it only keeps two facing mirrors from recursing forever.
pub const MAX_DEPTH: u32 = 8;

/// How a new ray's origin is moved off the surface.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Offset {
    /// By `--epsilon` scene units along the normal.
    Fixed,
    /// By a distance proportional to the size of the numbers the hit point was computed
    /// from: holds at every scale.
    Scaled,
    /// Wächter and Binder's published offset, a number of units in the last place per
    /// coordinate: fails where a coordinate is near zero but was computed from large numbers.
    Ulps,
}

common::switches! {
    /// This lesson's switches: each a flag, and a key in the window where it has one.
    #[derive(clap::Args, Clone, Debug)]
    pub struct Switches {
        /// Trace reflected rays; `off` shows each mirror as flat tint x intensity, as if nothing
        /// were reflected in it
        #[arg(long, value_enum, default_value_t = Toggle::On)]
        pub reflections: Toggle => key(R, Flip),
        /// How far a new ray's origin moves off the surface with `--offset fixed`, in scene
        /// units; 0 brings the acne back
        #[arg(long, default_value_t = 1.0e-3, value_parser = number_in(0.0f32, 1.0e18))]
        pub epsilon: f32 => key(E, Decades { min: 1.0e-6, max: 0.1, zero: true }),
        /// How to move a new ray's origin off the surface
        #[arg(long, value_enum, default_value_t = Offset::Fixed)]
        pub offset: Offset => key(O, Cycle),
        /// Multiply the whole scene (camera and lights included) by this factor
        #[arg(long, default_value_t = 1.0, value_parser = number_in(1.0e-6f32, 1.0e6))]
        pub scale: f32 => key(S, Decades { min: 1.0e-6, max: 1.0e6, zero: false }),
        /// How rays meet spheres: `textbook` loses small spheres far from the ray's origin
        #[arg(long, value_enum, default_value_t = SphereIntersection::Stable)]
        pub intersection: SphereIntersection => key(I, Cycle),
    }
}

impl Lesson for Switches {
    const NAME: &'static str = "lesson02_epsilon";
    const TITLE: &'static str =
        "Lesson 02: self-intersection acne, and moving the new ray's origin off the surface";
    const CONCEPT: &'static [Field] = &[
        Field::offset,
        Field::epsilon,
        Field::scale,
        Field::intersection,
    ];
    type Lab = lab::Lab;

    fn prepare_scene<'a>(&self, scene: &'a Scene) -> Cow<'a, Scene> {
        if self.scale == 1.0 && scene.sphere_intersection == self.intersection {
            return Cow::Borrowed(scene);
        }
        let mut scene = scaled(scene, self.scale);
        scene.sphere_intersection = self.intersection;
        Cow::Owned(scene)
    }

    fn trace(&self, scene: &Scene, ray: &Ray, stats: &mut RayStats) -> Vec3 {
        self.radiance(scene, ray, stats)
    }
}

impl Switches {
    /// The radiance arriving along `ray`: what the renderer asks `trace` for, and what every
    /// ray a surface spawns brings back.
    fn radiance(&self, scene: &Scene, ray: &Ray, stats: &mut RayStats) -> Vec3 {
        let Some(hit) = scene.cast(ray, f32::INFINITY, stats) else {
            return scene.background.radiance(ray.dir);
        };
        match scene.material(hit.material) {
            Material::Diffuse(diffuse) => self.shade_diffuse(scene, ray, &hit, diffuse, stats),
            Material::Mirror(mirror) => {
                if !self.reflections.is_on() {
                    return mirror.reflectance();
                }
                if ray.depth >= MAX_DEPTH {
                    return Vec3::ZERO;
                }
                let direction = reflect(ray.dir, hit.normal);
                let origin = self.offset_origin(ray, &hit, direction);
                let reflected = ray.spawn(RayKind::Reflection, origin, direction, hit.object);
                mirror.reflectance() * self.radiance(scene, &reflected, stats)
            }
            untaught => not_taught_yet::<Self>(untaught),
        }
    }

    /// Where a new ray leaving `hit` (found by `ray`) in `direction` starts: off the surface,
    /// on the side it travels into.
    fn offset_origin(&self, ray: &Ray, hit: &Hit, direction: Vec3) -> Vec3 {
        match self.offset {
            Offset::Fixed => offset_fixed(hit.point, hit.normal, direction, self.epsilon),
            Offset::Scaled => offset_scaled(hit.point, hit.normal, direction, ray.origin),
            Offset::Ulps => offset_ulps(hit.point, hit.normal, direction),
        }
    }

    /// A matte surface: ambient light, plus each point light that a shadow ray finds unblocked.
    fn shade_diffuse(
        &self,
        scene: &Scene,
        ray: &Ray,
        hit: &Hit,
        diffuse: &Diffuse,
        stats: &mut RayStats,
    ) -> Vec3 {
        let albedo = diffuse.albedo(hit.local);
        let normal = hit.facing_normal(ray.dir);
        let mut radiance = albedo * scene.ambient;
        for light in &scene.lights {
            let Some((to_light, distance)) = light.direction_from(hit.point) else {
                continue; // the point is at the light: no direction to it
            };
            let cosine = normal.dot(to_light);
            if cosine <= 0.0 {
                continue;
            }
            let origin = self.offset_origin(ray, hit, to_light);
            let shadow = ray.spawn(RayKind::Shadow, origin, to_light, hit.object);
            if !scene.occluded(&shadow, distance, stats) {
                radiance += albedo * light.intensity * cosine;
            }
        }
        radiance
    }
}
