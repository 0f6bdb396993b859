//! Lesson 05: Fresnel, how much of the light a glass surface reflects and how much it lets
//! through.
//!
//! Lessons 03 and 04 sent every ray that met glass on through it (or, beyond the critical
//! angle, back). A real surface between two media does both: it reflects the fraction `R` and
//! transmits `T = 1 − R`, and `R` grows from `R0 = ((n1 − n2)/(n1 + n2))²` head-on (4 % for
//! glass) to 1 at grazing incidence: the Fresnel rim. Here both rays are traced and weighted by
//! `R` and `T`; under total internal reflection `R = 1` and only the reflected ray is traced.
//! Thin-walled objects reflect `R'` and let `T' = 1 − R'` through, from the bounces inside the
//! wall summed per polarisation (`common::optics::thin_wall_fresnel`).
//!
//! `--fresnel` picks the formula: `exact` (Rs and Rp, averaged), `schlick` (the usual
//! approximation, done right: the cosine on the less dense side), or `schlick-naive` (the
//! incident cosine always, which leaving glass reflects too little, and so lets too much
//! through, just inside the critical angle).
//! `--glass-shadows transmit` lets shadow rays through glass, weighted by `T` at each crossing.
//! `--table` and `--chart` (in `lab/`) print and draw the formulas instead of rendering.

pub mod lab;

use std::borrow::Cow;

use common::Vec3;
use common::geometry::{Hit, SphereIntersection};
use common::lab::{critical_angles_listed, scaled, with_dielectrics};
use common::lesson::{Lesson, not_taught_yet};
use common::material::{Dielectric, Diffuse, Material};
use common::optics::{
    fresnel, parse_ior, reflect, refract, schlick, schlick_naive, thin_wall_fresnel,
    thin_wall_reflectance,
};
use common::ray::{Ray, RayKind, offset_fixed, offset_scaled, offset_ulps};
use common::scene::Scene;
use common::stats::{NotCast, RayStats};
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

/// Which formula gives the reflectance `R` of a glass surface.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum FresnelModel {
    /// `R = (Rs + Rp)/2` from Fresnel's equations.
    Exact,
    /// Schlick's `R0 + (1 − R0)(1 − cos θ)⁵` with the cosine on the less dense side: within
    /// 0.035 of exact for glass, 0.059 for water, 0.076 for diamond, the same entering and
    /// leaving (at the angles that correspond by Snell's law).
    Schlick,
    /// Schlick's formula with the incident cosine always: leaving a dense medium it reflects
    /// too little, and lets too much through, near the critical angle, where the exact R
    /// climbs to 1 (leaving glass it stays near 0.04 and is off by up to 0.96).
    SchlickNaive,
}

/// What a shadow ray does when it meets glass.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GlassShadows {
    /// Glass blocks it, as lessons 03 and 04 do: glass casts a shadow as black as a stone's.
    Opaque,
    /// It goes on straight through, weighted by `T` at each crossing: the shadow of glass is
    /// only as dark as its reflections, but the light it would have bent and focused (the
    /// bright caustic under a glass ball) is missing, and the shadow falls where a straight
    /// line puts it.
    Transmit,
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
        /// Reflect a ray that cannot refract back into its medium; `off` ends it in black,
        /// as lesson 03 does
        #[arg(long, value_enum, default_value_t = Toggle::On)]
        pub tir: Toggle => key(I, Flip),
        /// How the reflectance of glass is computed
        #[arg(long, value_enum, default_value_t = FresnelModel::Exact)]
        pub fresnel: FresnelModel => key(F, Cycle),
        /// What a shadow ray does at glass: stop, or go on straight weighted by T
        #[arg(long, value_enum, default_value_t = GlassShadows::Opaque)]
        pub glass_shadows: GlassShadows => key(G, Cycle),
    }
}

impl Lesson for Switches {
    const NAME: &'static str = "lesson05_fresnel";
    const TITLE: &'static str =
        "Lesson 05: Fresnel, glass reflects R and transmits T = 1 - R, R growing to 1 at grazing";
    const CONCEPT: &'static [Field] = &[Field::fresnel, Field::glass_shadows];
    type Lab = lab::Lab;

    fn prepare_scene<'a>(&self, scene: &'a Scene) -> Cow<'a, Scene> {
        if self.scale == 1.0 && scene.sphere_intersection == self.intersection {
            return with_dielectrics(scene, self.ior, self.thin_walled);
        }
        let mut scene = scaled(scene, self.scale);
        scene.sphere_intersection = self.intersection;
        Cow::Owned(with_dielectrics(&scene, self.ior, self.thin_walled).into_owned())
    }

    /// Lists the critical angle of every pair of indices in the scene, denser first. (It only
    /// prints; what it prints, `lab::critical_angles`, is what `tests/lesson04.rs` tests.)
    fn introduce(&self, scene: &Scene) {
        for line in critical_angles_listed(scene) {
            common::note!("{}: {line}", Self::NAME);
        }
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

    /// The reflectance of a surface from index `n1` into `n2` at `cos_i`, by `--fresnel`.
    pub fn reflectance(&self, cos_i: f32, n1: f32, n2: f32) -> f32 {
        match self.fresnel {
            FresnelModel::Exact => fresnel(cos_i, n1, n2).reflectance(),
            FresnelModel::Schlick => schlick(cos_i, n1, n2),
            FresnelModel::SchlickNaive => schlick_naive(cos_i, n1, n2),
        }
    }

    /// The reflectance `R'` of a thin wall of index `n_wall` in a medium of index
    /// `n_outside`: exactly, per polarisation; the Schlick forms have no polarisations, so
    /// theirs is `2R/(1+R)` of their `R`.
    pub fn thin_wall_reflectance(&self, cos_i: f32, n_outside: f32, n_wall: f32) -> f32 {
        match self.fresnel {
            FresnelModel::Exact => thin_wall_fresnel(cos_i, n_outside, n_wall),
            _ => thin_wall_reflectance(self.reflectance(cos_i, n_outside, n_wall)),
        }
    }

    /// A transparent surface: it reflects the fraction `R` of the light and lets `T = 1 − R`
    /// through, bent by Snell's law (or straight, through a thin wall); both rays are traced.
    /// A thin wall tints the light it lets through; a solid's tint is its medium's, which
    /// `radiance` applies to the light that crosses it, reflected inside or not.
    fn shade_dielectric(
        &self,
        scene: &Scene,
        ray: &Ray,
        hit: &Hit,
        glass: &Dielectric,
        stats: &mut RayStats,
    ) -> Vec3 {
        // Positive: the incident direction points against the facing normal. (The formulas
        // take |cos θi| as well, so a sign lost here would change nothing.)
        let cos_i = -ray.dir.dot(hit.facing_normal(ray.dir));
        let n1 = ray.media.ior();
        if glass.thin_walled {
            // Two interfaces an infinitesimal distance apart bend the ray and bend it back:
            // it goes on in its own direction, in the medium it was in.
            let r = self.thin_wall_reflectance(cos_i, n1, glass.ior);
            let origin = self.refraction_origin(ray, hit, ray.dir);
            let through = ray.spawn(RayKind::Refraction, origin, ray.dir, hit.object);
            let transmitted = self.weighed(scene, &through, (1.0 - r) * glass.tint, stats);
            let reflected = self.reflected_ray(ray, hit);
            return transmitted + self.weighed(scene, &reflected, Vec3::splat(r), stats);
        }
        // n1 is the medium the ray is in; n2 the one it is in after crossing this surface.
        let media = ray.media.crossing(hit.object, glass.medium());
        let n2 = media.ior();
        let Some(direction) = refract(ray.dir, hit.normal, n1 / n2) else {
            // Beyond the critical angle no refracted ray exists: all the light is reflected
            // (R = 1), back into the medium the ray is in.
            stats.total_internal_reflections += 1;
            if !self.tir.is_on() {
                return Vec3::ZERO;
            }
            return self.radiance(scene, &self.reflected_ray(ray, hit), stats);
        };
        let r = self.reflectance(cos_i, n1, n2);
        let origin = self.refraction_origin(ray, hit, direction);
        let refracted = ray
            .spawn(RayKind::Refraction, origin, direction, hit.object)
            .into_media(media);
        let scale = self.radiance_scale(n1, n2);
        let transmitted = self.weighed(scene, &refracted, Vec3::splat((1.0 - r) * scale), stats);
        let reflected = self.reflected_ray(ray, hit);
        transmitted + self.weighed(scene, &reflected, Vec3::splat(r), stats)
    }

    /// The light along `next` times `factor` (R, or T and a thin wall's tint): a ray weighed
    /// by exactly 0 (R = 0 where both sides have the same index, T = 0, a black tint, its
    /// medium's included) could add nothing, so it is not cast, and counted as such.
    fn weighed(&self, scene: &Scene, next: &Ray, factor: Vec3, stats: &mut RayStats) -> Vec3 {
        let weight = factor * scene.medium_tint(&next.media);
        if weight == Vec3::ZERO {
            // Weighed as if traced, so that `--explain` measures its weight: 0.
            return weight * stats.not_cast(next, NotCast::ZeroWeight, Vec3::ZERO);
        }
        factor * self.radiance(scene, next, stats)
    }

    /// The mirror reflection of `ray` at `hit`, which stays in the medium the ray is in.
    fn reflected_ray(&self, ray: &Ray, hit: &Hit) -> Ray {
        let direction = reflect(ray.dir, hit.normal);
        let origin = self.offset_origin(ray, hit, direction);
        ray.spawn(RayKind::Reflection, origin, direction, hit.object)
    }

    /// What a shadow ray keeps of a light's radiance crossing a surface of `glass` at `cos`
    /// with the medium of index `outside` around it (`--glass-shadows transmit`): `T` of a
    /// solid dielectric, taken from outside into it at both its sides (the straight ray stands
    /// for the bent one, and meets both sides at the same angle), `T'` of a thin wall times
    /// its tint. (A solid's tint is its medium's: the scene tints each stretch in it.)
    fn shadow_weight(&self, glass: &Dielectric, cos: f32, outside: f32) -> Vec3 {
        if glass.thin_walled {
            return (1.0 - self.thin_wall_reflectance(cos, outside, glass.ior)) * glass.tint;
        }
        Vec3::splat(1.0 - self.reflectance(cos, outside, glass.ior))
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
            let visible = match self.glass_shadows {
                GlassShadows::Opaque => {
                    if scene.occluded(&shadow, distance, stats) {
                        Vec3::ZERO
                    } else {
                        Vec3::ONE
                    }
                }
                GlassShadows::Transmit => {
                    scene.transmittance(&shadow, distance, stats, |glass, cos, outside| {
                        self.shadow_weight(glass, cos, outside)
                    })
                }
            };
            radiance += albedo * light.intensity * cosine * visible;
        }
        radiance
    }
}
