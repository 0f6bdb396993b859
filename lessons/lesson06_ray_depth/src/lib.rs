//! Lesson 06: ray depth, how many bounces a path may take, and what it costs.
//!
//! Since lesson 05 every glass surface splits a ray in two, and every mirror passes it on: the
//! rays of one pixel form a tree, and only a limit on its depth keeps two facing mirrors from
//! recursing forever. Lesson 05 hid that limit in a constant; here it is the concept.
//!
//! Depth is counted in bounces: a camera ray has depth 0, and a ray spawned at a surface one
//! more than the ray that met it ([`common::ray::Ray::depth`]). `--max-depth N` traces rays up
//! to depth N: at most N bounces between the camera and the light a path brings back. A ray
//! a bounce would spawn deeper than that is not cast, and brings back what
//! `--on-depth-exhausted` says: black (the energy is lost: glass goes dark), the background in
//! its direction (glass looks brighter than it is), or magenta (to show where the limit bites).
//!
//! `--reflect-depth` and `--refract-depth` bound the reflective and the refractive bounces of
//! a path separately. Total internal reflection counts as reflective: the ray turns back by
//! the law of reflection and stays in its medium; only a crossing is a refraction.
//! `--tir-counts-as refraction` makes the other choice, which lets a diamond's internal bounces
//! run on when reflections are cut short.
//!
//! `--min-weight W` ends a branch of the tree when the product of the factors along it (R, T,
//! a mirror's reflectance, a tint) falls below W: light that could only ever add less than W
//! of what the branch finds is not fetched. `--chart` measures error and time against depth.

pub mod lab;

use std::borrow::Cow;

use common::Vec3;
use common::geometry::{Hit, SphereIntersection};
use common::lab::{critical_angles_listed, scaled, with_dielectrics};
use common::lesson::{Lesson, not_taught_yet};
use common::material::{Dielectric, Diffuse, Material};
use common::medium::VACUUM_IOR;
use common::optics::{
    fresnel, parse_ior, reflect, refract, schlick, schlick_naive, thin_wall_fresnel,
    thin_wall_reflectance,
};
use common::ray::{Ray, RayKind, offset_fixed, offset_scaled, offset_ulps};
use common::scene::Scene;
use common::stats::{DEPTHS, NotCast, RayStats};
use common::switch::{Cycle, Decades, Depth, Flip, Indices, Steps, Toggle, number_in};

/// The deepest any depth switch goes: the deepest depth `--stats` tells apart.
pub const DEEPEST: u32 = DEPTHS as u32 - 1;

/// What a ray that runs out of depth brings back with `--on-depth-exhausted magenta`.
pub const EXHAUSTED_COLOR: Vec3 = Vec3::new(1.0, 0.0, 1.0);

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

/// What a ray that a bounce would spawn past a depth limit (or below `--min-weight`) brings
/// back, instead of being traced.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnDepthExhausted {
    /// Nothing: the light it would have found is lost, and deep glass goes dark.
    Black,
    /// The background in its direction, as if nothing more were in the way: deep glass looks
    /// brighter than it is, but a pale sky makes a small error.
    Background,
    /// Magenta, to show where the limit bites.
    Magenta,
}

/// Which depth a total internal reflection uses up.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TirCountsAs {
    /// Reflective: the ray turns back by the law of reflection and stays in its medium.
    Reflection,
    /// Refractive: it happens where a refraction was meant to, at a surface between media.
    Refraction,
}

/// A bounce, by the depth it uses up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bounce {
    /// Off a mirror, or the reflected part at glass.
    Reflection,
    /// Through a surface between two media, or through a thin wall.
    Refraction,
    /// Back off a surface between two media, beyond the critical angle.
    TotalInternalReflection,
}

/// What one branch of a pixel's ray tree has used up on its way from the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Branch {
    /// Bounces counted as reflective.
    pub reflections: u32,
    /// Bounces counted as refractive.
    pub refractions: u32,
    /// The product of the factors along the branch (R, T, a mirror's reflectance, a tint;
    /// each its largest channel): at most this much of what the branch finds reaches the
    /// pixel.
    pub weight: f32,
}

impl Branch {
    /// A camera ray: no bounces yet, all of the pixel's weight.
    pub const CAMERA: Branch = Branch {
        reflections: 0,
        refractions: 0,
        weight: 1.0,
    };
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
        /// Bounces a path may take from the camera: rays are traced up to this depth
        #[arg(long, value_name = "N", default_value_t = 8,
              value_parser = clap::value_parser!(u32).range(0..=DEEPEST as i64))]
        pub max_depth: u32 => key(D, Depth { max: DEEPEST }),
        /// Reflective bounces a path may take (mirrors, reflections off glass, and total
        /// internal reflection unless --tir-counts-as refraction) [default: no limit but
        /// --max-depth]
        #[arg(long, value_name = "N",
              value_parser = clap::value_parser!(u32).range(0..=DEEPEST as i64))]
        pub reflect_depth: Option<u32> => key(E, Steps { max: DEEPEST }),
        /// Refractive bounces a path may take (through glass or a thin wall) [default: no
        /// limit but --max-depth]
        #[arg(long, value_name = "N",
              value_parser = clap::value_parser!(u32).range(0..=DEEPEST as i64))]
        pub refract_depth: Option<u32> => key(B, Steps { max: DEEPEST }),
        /// Which depth a total internal reflection uses up
        #[arg(long, value_enum, default_value_t = TirCountsAs::Reflection)]
        pub tir_counts_as: TirCountsAs => key(C, Cycle),
        /// What a ray past a depth limit (or below --min-weight) brings back instead of being
        /// traced [default: black; the window starts in magenta]
        #[arg(long, value_enum, default_value_t = OnDepthExhausted::Black)]
        pub on_depth_exhausted: OnDepthExhausted => key(X, Cycle),
        /// End a branch whose weight (the product of R, T, reflectances and tints along it)
        /// falls below this; 0 ends none
        #[arg(long, value_name = "W", default_value_t = 0.0, value_parser = number_in(0.0f32, 1.0))]
        pub min_weight: f32 => key(W, Decades { min: 1.0e-4, max: 0.1, zero: true }),
    }
}

impl Lesson for Switches {
    const NAME: &'static str = "lesson06_ray_depth";
    const TITLE: &'static str =
        "Lesson 06: ray depth, a bounded number of bounces, reflective and refractive";
    const CONCEPT: &'static [Field] =
        &[Field::max_depth, Field::reflect_depth, Field::refract_depth];
    type Lab = lab::Lab;

    fn prepare_scene<'a>(&self, scene: &'a Scene) -> Cow<'a, Scene> {
        if self.scale == 1.0 && scene.sphere_intersection == self.intersection {
            return with_dielectrics(scene, self.ior, self.thin_walled);
        }
        let mut scene = scaled(scene, self.scale);
        scene.sphere_intersection = self.intersection;
        Cow::Owned(with_dielectrics(&scene, self.ior, self.thin_walled).into_owned())
    }

    /// Lists the critical angles of the scene's media, and how large the ray tree may grow.
    /// (It only prints; what it prints, [`Switches::introduction`], is what is tested.)
    fn introduce(&self, scene: &Scene) {
        for line in self.introduction(scene) {
            common::note!("{}: {line}", Self::NAME);
        }
    }

    /// The window starts by showing, in magenta, where the depth limit bites, unless
    /// `--on-depth-exhausted` says otherwise.
    fn for_window(&mut self, given: &dyn Fn(Field) -> bool) {
        if !given(Field::on_depth_exhausted) {
            self.on_depth_exhausted = OnDepthExhausted::Magenta;
        }
    }

    /// The deepest a path can go: `--max-depth`, or fewer when the reflective and refractive
    /// limits together allow fewer bounces.
    fn depth_limit(&self) -> Option<u32> {
        let split = self.reflect_depth.unwrap_or(DEEPEST) + self.refract_depth.unwrap_or(DEEPEST);
        Some(self.max_depth.min(split))
    }

    /// The same switches with every depth limit at most `depth` (so that a render too deep
    /// to estimate can be estimated shallower, and extrapolated).
    fn with_depth_limit(&self, depth: u32) -> Option<Self> {
        Some(Self {
            max_depth: self.max_depth.min(depth),
            reflect_depth: self.reflect_depth.map(|n| n.min(depth)),
            refract_depth: self.refract_depth.map(|n| n.min(depth)),
            ..self.clone()
        })
    }

    fn trace(&self, scene: &Scene, ray: &Ray, stats: &mut RayStats) -> Vec3 {
        self.radiance(scene, ray, Branch::CAMERA, stats)
    }
}

/// The rays in a full binary tree of depth `depth`: 2^(depth+1) − 1, saturating.
pub fn full_tree_rays(depth: u32) -> u64 {
    1u64.checked_shl(depth + 1).map_or(u64::MAX, |n| n - 1)
}

impl Switches {
    /// What the lesson says when it starts: the critical angles of the scene's indices, and how
    /// many rays the tree of one camera ray could hold at `--max-depth`.
    pub fn introduction(&self, scene: &Scene) -> Vec<String> {
        let mut lines = critical_angles_listed(scene);
        lines.push(format!(
            "max-depth {}: a tree that split in two at every surface would hold up to {} \
             ray(s) per camera ray",
            self.max_depth,
            full_tree_rays(self.max_depth)
        ));
        lines
    }

    /// The radiance arriving along `ray`, the tip of `branch`: what it finds, tinted by the
    /// medium it crossed to get there.
    fn radiance(&self, scene: &Scene, ray: &Ray, branch: Branch, stats: &mut RayStats) -> Vec3 {
        scene.medium_tint(&ray.media) * self.found(scene, ray, branch, stats)
    }

    /// What `ray` finds: the background, or the surface it meets, shaded.
    fn found(&self, scene: &Scene, ray: &Ray, branch: Branch, stats: &mut RayStats) -> Vec3 {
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
                let reflected = self.reflected_ray(ray, &hit);
                let factor = mirror.reflectance();
                let weight = factor.max_element();
                factor * self.follow(scene, &reflected, branch, Bounce::Reflection, weight, stats)
            }
            Material::Dielectric(glass) => {
                self.shade_dielectric(scene, ray, &hit, glass, branch, stats)
            }
            untaught => not_taught_yet::<Self>(untaught),
        }
    }

    /// The radiance along `next`, spawned by a bounce of kind `bounce` at the tip of
    /// `branch` and carrying `factor` of its weight: traced when the depth limits allow and the
    /// branch weighs at least `--min-weight`, otherwise what `--on-depth-exhausted` says,
    /// counted (and handed back by `stats`, so that `--explain` can weigh it). A ray whose
    /// factor is exactly 0 could add nothing: it is not cast either, and counted as such.
    fn follow(
        &self,
        scene: &Scene,
        next: &Ray,
        branch: Branch,
        bounce: Bounce,
        factor: f32,
        stats: &mut RayStats,
    ) -> Vec3 {
        // What it brings back crosses the medium it travels in: `radiance` tints it.
        let tint = scene.medium_tint(&next.media);
        let factor = factor * tint.max_element();
        let branch = self.extend(branch, bounce, factor);
        if !self.within_depth(next.depth, branch) {
            return tint * stats.not_cast(next, NotCast::OutOfDepth, self.exhausted(scene, next));
        }
        if branch.weight < self.min_weight {
            let exhausted = self.exhausted(scene, next);
            return tint * stats.not_cast(next, NotCast::BelowMinWeight, exhausted);
        }
        if factor == 0.0 {
            // R = 0 (the same index on both sides), T = 0 or a black tint: it adds nothing.
            return tint * stats.not_cast(next, NotCast::ZeroWeight, Vec3::ZERO);
        }
        self.radiance(scene, next, branch, stats)
    }

    /// `branch` one bounce longer: the bounce counted as reflective or refractive (total
    /// internal reflection as `--tir-counts-as` says), the weight times `factor`.
    pub fn extend(&self, branch: Branch, bounce: Bounce, factor: f32) -> Branch {
        let reflective = match bounce {
            Bounce::Reflection => true,
            Bounce::Refraction => false,
            Bounce::TotalInternalReflection => self.tir_counts_as == TirCountsAs::Reflection,
        };
        Branch {
            reflections: branch.reflections + u32::from(reflective),
            refractions: branch.refractions + u32::from(!reflective),
            weight: branch.weight * factor,
        }
    }

    /// Whether a ray at `depth`, the tip of `branch`, is within `--max-depth`,
    /// `--reflect-depth` and `--refract-depth`.
    pub fn within_depth(&self, depth: u32, branch: Branch) -> bool {
        depth <= self.max_depth
            && self.reflect_depth.is_none_or(|n| branch.reflections <= n)
            && self.refract_depth.is_none_or(|n| branch.refractions <= n)
    }

    /// What a ray that is not traced brings back, by `--on-depth-exhausted`: as seen from
    /// outside every object, so worth `(n/1)²` of it in the medium `n` the ray is in (it would
    /// have had to come out to find it).
    fn exhausted(&self, scene: &Scene, ray: &Ray) -> Vec3 {
        let outside = match self.on_depth_exhausted {
            OnDepthExhausted::Black => Vec3::ZERO,
            OnDepthExhausted::Background => scene.background.radiance(ray.dir),
            OnDepthExhausted::Magenta => EXHAUSTED_COLOR,
        };
        self.radiance_scale(ray.media.ior(), VACUUM_IOR) * outside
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
    /// through, bent by Snell's law (or straight, through a thin wall); both rays are
    /// followed, each as far as the depth limits allow.
    /// A thin wall tints the light it lets through; a solid's tint is its medium's, which
    /// `radiance` applies to the light that crosses it, reflected inside or not.
    fn shade_dielectric(
        &self,
        scene: &Scene,
        ray: &Ray,
        hit: &Hit,
        glass: &Dielectric,
        branch: Branch,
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
            let t = (1.0 - r) * glass.tint;
            let weight = t.max_element();
            let transmitted =
                t * self.follow(scene, &through, branch, Bounce::Refraction, weight, stats);
            let reflected = self.reflected_ray(ray, hit);
            return transmitted
                + r * self.follow(scene, &reflected, branch, Bounce::Reflection, r, stats);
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
            let reflected = self.reflected_ray(ray, hit);
            let tir = Bounce::TotalInternalReflection;
            return self.follow(scene, &reflected, branch, tir, 1.0, stats);
        };
        let r = self.reflectance(cos_i, n1, n2);
        let origin = self.refraction_origin(ray, hit, direction);
        let refracted = ray
            .spawn(RayKind::Refraction, origin, direction, hit.object)
            .into_media(media);
        let t = 1.0 - r;
        // The weight leaves out the n² scale, which a ray that comes back out undoes.
        let scale = self.radiance_scale(n1, n2);
        let transmitted =
            t * scale * self.follow(scene, &refracted, branch, Bounce::Refraction, t, stats);
        let reflected = self.reflected_ray(ray, hit);
        transmitted + r * self.follow(scene, &reflected, branch, Bounce::Reflection, r, stats)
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
    /// Shadow rays are not bounces: the depth limits do not apply to them.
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
