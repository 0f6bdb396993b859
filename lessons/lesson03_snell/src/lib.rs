//! Lesson 03: refraction by Snell's law, `n1 sin θ1 = n2 sin θ2`.
//!
//! A ray that meets a transparent (dielectric) surface goes on *through* it, bent towards the
//! normal when it enters a denser medium and away from it when it leaves: a solid glass ball
//! shows the world behind it upside down. The ray knows which media it is inside
//! (`Ray::media`), so `n1` and `n2` are right at every surface, nested objects included.
//!
//! A thin-walled object (`--thin-walled`) is a hollow shell whose walls have no thickness: the
//! ray passes straight through, transparency without bending.
//!
//! Radiance divided by n² is what a ray carries unchanged across an interface, so what a
//! refracted ray brings back is scaled by `(n1/n2)²` (`--n-squared`): under water the sky is
//! 1.78 times as bright. Where transparent objects overlap (a ball floating half in water), the
//! one of higher `priority` fills the overlap, and the scene takes the ray straight through a
//! boundary that is then no interface (`Hit::arriving`).
//!
//! The refracted ray leaves on the far side of the surface, so its origin is offset along the
//! *inverted* normal (`--refraction-offset inverted`). Lesson 02's switches stay, as flags
//! without keys, set to its fixes (the scaled offset, the stable intersection). No reflection
//! at glass yet (lesson 05), and a ray
//! that cannot refract (beyond the critical angle) ends in black: lesson 04 fixes that.
//! Shadow rays are stopped by glass, as by anything else (lesson 05 revisits it).

pub mod lab;

use std::borrow::Cow;

use common::Vec3;
use common::geometry::{Hit, SphereIntersection};
use common::lab::{scaled, with_dielectrics};
use common::lesson::{Lesson, not_taught_yet};
use common::material::{Dielectric, Diffuse, Material};
use common::optics::{parse_ior, reflect, refract};
use common::ray::{Ray, RayKind, offset_fixed, offset_scaled, offset_ulps};
use common::scene::Scene;
use common::stats::RayStats;
use common::switch::{Cycle, Flip, Indices, Toggle, number_in};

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

/// Where a refracted ray starts.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum RefractionOffset {
    /// Off the surface on the far side, along the inverted normal: right.
    Inverted,
    /// Off the surface on the side the ray came from, as for a reflected ray: the refracted
    /// ray starts outside and finds the surface it is crossing again.
    Incident,
    /// Exactly at the hit point, as in lesson 01: rounding puts it on either side.
    None,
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
        pub epsilon: f32,
        /// How to move a new ray's origin off the surface
        #[arg(long, value_enum, default_value_t = Offset::Scaled)]
        pub offset: Offset,
        /// Multiply the whole scene (camera and lights included) by this factor
        #[arg(long, default_value_t = 1.0, value_parser = number_in(1.0e-6f32, 1.0e6))]
        pub scale: f32,
        /// How rays meet spheres: `textbook` loses small spheres far from the ray's origin
        #[arg(long, value_enum, default_value_t = SphereIntersection::Stable)]
        pub intersection: SphereIntersection,
        /// Give every dielectric this index of refraction: a number from 0.1 to 10 or a medium's
        /// name (vacuum, air, ice, water, ethanol, fused-silica, oil, glass, quartz, sapphire,
        /// diamond)
        /// [default: each material's own]
        #[arg(long, value_name = "VALUE|NAME", value_parser = parse_ior)]
        pub ior: Option<f32> => key(N, Indices),
        /// Model every dielectric as thin-walled: a hollow shell that lets light through
        /// without bending it
        #[arg(long)]
        pub thin_walled: bool => key(T, Flip),
        /// Where a refracted ray starts
        #[arg(long, value_enum, default_value_t = RefractionOffset::Inverted)]
        pub refraction_offset: RefractionOffset => key(O, Cycle),
        /// Scale the light a refracted ray brings back by (n1/n2)^2: radiance over n^2 is what
        /// a ray carries unchanged, so light squeezed into a denser medium is brighter; `off`
        /// keeps radiance as it was on the far side
        #[arg(long, value_enum, default_value_t = Toggle::On)]
        pub n_squared: Toggle => key(L, Flip),
    }
}

impl Lesson for Switches {
    const NAME: &'static str = "lesson03_snell";
    const TITLE: &'static str = "Lesson 03: refraction by Snell's law, n1 sin t1 = n2 sin t2";
    const CONCEPT: &'static [Field] = &[
        Field::ior,
        Field::thin_walled,
        Field::refraction_offset,
        Field::n_squared,
    ];
    type Lab = lab::Lab;

    fn prepare_scene<'a>(&self, scene: &'a Scene) -> Cow<'a, Scene> {
        if self.scale == 1.0 && scene.sphere_intersection == self.intersection {
            return with_dielectrics(scene, self.ior, self.thin_walled);
        }
        let mut scene = scaled(scene, self.scale);
        scene.sphere_intersection = self.intersection;
        Cow::Owned(with_dielectrics(&scene, self.ior, self.thin_walled).into_owned())
    }

    fn trace(&self, scene: &Scene, ray: &Ray, stats: &mut RayStats) -> Vec3 {
        self.radiance(scene, ray, stats)
    }
}

impl Switches {
    /// The radiance arriving along `ray`: what the renderer asks `trace` for, and what every
    /// ray a surface spawns brings back: what it finds, tinted by the medium it crossed to get
    /// there.
    fn radiance(&self, scene: &Scene, ray: &Ray, stats: &mut RayStats) -> Vec3 {
        scene.medium_tint(&ray.media) * self.found(scene, ray, stats)
    }

    /// What `ray` finds: the background, or the surface it meets, shaded.
    fn found(&self, scene: &Scene, ray: &Ray, stats: &mut RayStats) -> Vec3 {
        let Some(hit) = scene.cast(ray, f32::INFINITY, stats) else {
            return scene.background.radiance(ray.dir);
        };
        // In the media it is in where it arrives: on the way it may have passed boundaries that
        // are no interface (media by priority).
        let ray = &hit.arriving(ray);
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
            Material::Dielectric(glass) => {
                if ray.depth >= MAX_DEPTH {
                    return Vec3::ZERO;
                }
                self.shade_dielectric(scene, ray, &hit, glass, stats)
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

    /// Where a refracted ray leaving `hit` in `direction` starts, by `--refraction-offset`.
    fn refraction_origin(&self, ray: &Ray, hit: &Hit, direction: Vec3) -> Vec3 {
        match self.refraction_offset {
            // The far side: the side `direction` travels into, against the facing normal.
            RefractionOffset::Inverted => self.offset_origin(ray, hit, direction),
            RefractionOffset::Incident => self.offset_origin(ray, hit, -ray.dir),
            RefractionOffset::None => hit.point,
        }
    }

    /// What radiance arriving from the `n2` side of an interface is worth on the `n1` side,
    /// where the ray is: `(n1/n2)²` with `--n-squared on` (pbrt-v4 §9.5), otherwise 1.
    fn radiance_scale(&self, n1: f32, n2: f32) -> f32 {
        if self.n_squared.is_on() {
            (n1 / n2).powi(2)
        } else {
            1.0
        }
    }

    /// A transparent surface: the ray goes on through it, bent by Snell's law (or straight,
    /// through a thin wall, which tints what it lets through). A solid's tint is its
    /// medium's: `radiance` tints the light that crosses it.
    fn shade_dielectric(
        &self,
        scene: &Scene,
        ray: &Ray,
        hit: &Hit,
        glass: &Dielectric,
        stats: &mut RayStats,
    ) -> Vec3 {
        if glass.thin_walled {
            // Two interfaces an infinitesimal distance apart bend the ray and bend it back:
            // it goes on in its own direction, in the medium it was in.
            let origin = self.refraction_origin(ray, hit, ray.dir);
            let through = ray.spawn(RayKind::Refraction, origin, ray.dir, hit.object);
            return glass.tint * self.radiance(scene, &through, stats);
        }
        // n1 is the medium the ray is in; n2 the one it is in after crossing this surface.
        let n1 = ray.media.ior();
        let media = ray.media.crossing(hit.object, glass.medium());
        let n2 = media.ior();
        let Some(direction) = refract(ray.dir, hit.normal, n1 / n2) else {
            // Beyond the critical angle no refracted ray exists. Lesson 04 reflects it.
            stats.total_internal_reflections += 1;
            return Vec3::ZERO;
        };
        let origin = self.refraction_origin(ray, hit, direction);
        let refracted = ray
            .spawn(RayKind::Refraction, origin, direction, hit.object)
            .into_media(media);
        self.radiance_scale(n1, n2) * self.radiance(scene, &refracted, stats)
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
