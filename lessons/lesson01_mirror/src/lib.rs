//! Lesson 01: a perfect mirror.
//!
//! A ray that hits a mirror goes on in the mirror direction `r = d − 2(d·n)n`, and whatever it
//! finds is what the mirror shows, multiplied by the mirror's tint and intensity.
//!
//! This lesson starts every new ray (reflected and shadow rays) *exactly* at the hit point.
//! That looks right on paper and is wrong in floating point: the hit point is rounded, often
//! lands just inside the surface (on the mirror sphere, for many of its pixels), and the
//! new ray hits the surface it starts on. The speckles this makes ("acne") are the subject of
//! lesson 02.

pub mod lab;

use common::Vec3;
use common::geometry::Hit;
use common::lesson::{Lesson, not_taught_yet};
use common::material::{Diffuse, Material};
use common::optics::reflect;
use common::ray::{Ray, RayKind};
use common::scene::Scene;
use common::stats::RayStats;
use common::switch::{Flip, Toggle};

/// How many surfaces a path may bounce off before it gives up and returns black. Lesson 06 is
/// about choosing this; here it only keeps two facing mirrors from recursing forever.
pub const MAX_DEPTH: u32 = 8;

common::switches! {
    /// This lesson's switches: each a flag, and a key in the window where it has one.
    #[derive(clap::Args, Clone, Debug)]
    pub struct Switches {
        /// Trace reflected rays; `off` shows each mirror as flat tint x intensity, as if nothing
        /// were reflected in it
        #[arg(long, value_enum, default_value_t = Toggle::On)]
        pub reflections: Toggle => key(R, Flip),
    }
}

impl Lesson for Switches {
    const NAME: &'static str = "lesson01_mirror";
    const TITLE: &'static str = "Lesson 01: perfect specular reflection, r = d - 2(d.n)n";
    const CONCEPT: &'static [Field] = &[Field::reflections];
    type Lab = lab::Lab;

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

    /// Where a new ray leaving `hit` (found by `ray`) in `direction` starts: exactly at the
    /// hit point. This is the mistake lesson 02 fixes: the rounded hit point often lies just
    /// inside the surface, and then the new ray finds the surface it leaves.
    fn offset_origin(&self, _ray: &Ray, hit: &Hit, _direction: Vec3) -> Vec3 {
        hit.point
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
