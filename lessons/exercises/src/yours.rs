//! Your answers: the one file you edit. Replace each `todo!()` with the function its comment
//! describes, save, and run `cargo run --release -p exercises -- check` (or `watch`).
//!
//! Conventions, the workbook's (`common/src/optics.rs`, `common/src/ray.rs`): a direction
//! `incident` or `dir` points the way the ray *travels* (towards the surface for an incoming
//! ray); a `normal` is unit length and may face either side of the surface; directions that
//! leave a surface point away from it; `eta = n1 / n2`, the index the ray is in over the
//! index it crosses into.
#![allow(unused_variables)] // a stub does not use its inputs yet

use common::Vec3;
use common::medium::{Media, Medium};
use common::object::ObjectId;
use common::optics::Fresnel;

// Lesson 01: a perfect mirror.

/// The mirror direction `r = d − 2(d·n)n` of `incident` (`d`) off a surface with unit `normal`
/// (`n`, facing either way): same length as `d`, same angle with the surface, in their plane.
pub fn reflect(incident: Vec3, normal: Vec3) -> Vec3 {
    todo!()
}

/// What a mirror multiplies the light it reflects by: its colour `tint` scaled by `intensity`.
pub fn mirror_reflectance(tint: Vec3, intensity: f32) -> Vec3 {
    todo!()
}

// Lesson 02: starting a new ray off the surface.

/// `point` moved `epsilon` scene units along the normal's line, to the side `dir` (the new
/// ray's direction) travels into: the side of `normal` when `dir · normal > 0`, else the other.
pub fn offset_fixed(point: Vec3, normal: Vec3, dir: Vec3, epsilon: f32) -> Vec3 {
    todo!()
}

/// `point` moved to the side `dir` travels into (as [`offset_fixed`]) by a distance that grows
/// with the numbers the point was computed from (`point` and the incoming ray's `ray_origin`:
/// their largest coordinate, in size), so that it clears the rounding error at every scale.
/// The workbook moves `common::ray::SCALED_OFFSET` (2⁻¹⁵) times that magnitude.
pub fn offset_scaled(point: Vec3, normal: Vec3, dir: Vec3, ray_origin: Vec3) -> Vec3 {
    todo!()
}

// Lesson 03: refraction.

/// The direction a ray along unit `incident` goes on in after crossing a surface with unit
/// `normal` (facing either side: the result must not depend on it), with `eta = n1 / n2`:
/// Snell's law `sin θt = eta sin θi`, unit length, in the plane of `d` and `n`, on the far
/// side. `None` when there is no refracted ray: `eta² (1 − cos² θi) > 1`.
pub fn refract(incident: Vec3, normal: Vec3, eta: f32) -> Option<Vec3> {
    todo!()
}

/// The transparent objects a ray is in after crossing the surface of `object` (filled with
/// `medium`), given those it was in, `media`: it leaves the object when it was inside it, and
/// enters it otherwise. (`Media` has `is_inside`, `entering` and `leaving`.)
pub fn media_after_crossing(media: Media, object: ObjectId, medium: Medium) -> Media {
    todo!()
}

// Lesson 04: total internal reflection.

/// True when a ray meeting a surface at `cos_i` (the cosine of its angle of incidence, from 0
/// to 1) with `eta = n1 / n2` has no refracted ray: total internal reflection.
pub fn total_internal_reflection(cos_i: f32, eta: f32) -> bool {
    todo!()
}

/// The critical angle in radians from index `n1` into `n2`, beyond which every ray is totally
/// reflected; `None` when there is none (`n1 <= n2`).
pub fn critical_angle(n1: f32, n2: f32) -> Option<f32> {
    todo!()
}

// Lesson 05: Fresnel.

/// Fresnel's reflectances `rs` and `rp` of a smooth surface from index `n1` (the light's side)
/// into `n2`, at `cos_i`, the cosine of the angle of incidence (0 to 1); both 1 past the
/// critical angle. Build the answer as `Fresnel { rs, rp }`.
pub fn fresnel(cos_i: f32, n1: f32, n2: f32) -> Fresnel {
    todo!()
}

/// The reflectance `R` of unpolarised light, from the two polarisations' `f.rs` and `f.rp`.
pub fn unpolarised_reflectance(f: Fresnel) -> f32 {
    todo!()
}

/// Schlick's approximation `R0 + (1 − R0)(1 − cos θ)⁵`, `R0 = ((n1 − n2)/(n1 + n2))²`, from `n1`
/// into `n2` at `cos_i`; `θ` is the angle on the *less dense* side, and past the critical
/// angle the answer is 1.
pub fn schlick(cos_i: f32, n1: f32, n2: f32) -> f32 {
    todo!()
}

// Lesson 06: how deep to trace.

/// Whether a branch that has bounced `reflections` times off surfaces and gone through
/// `refractions` times may go on, under a limit for each kind (`--reflect-depth` and
/// `--refract-depth`): a limit of `n` allows `n` bounces of its kind.
pub fn within_depth(
    reflections: u32,
    refractions: u32,
    reflect_limit: u32,
    refract_limit: u32,
) -> bool {
    todo!()
}

/// Whether a branch of `weight` (the product of the factors along it so far) is still worth a
/// ray after a bounce that keeps `factor` of it, under `--min-weight min_weight`.
pub fn worth_tracing(weight: f32, factor: f32, min_weight: f32) -> bool {
    todo!()
}

/// A stretch: Russian roulette instead of a hard cut. A branch of `weight` at or above
/// `min_weight` goes on unchanged: `Some(1.0)`. One below it goes on only by chance, with
/// probability `p = weight / min_weight` (when `u`, a uniform random number in `[0, 1)`, is below
/// `p`), and then carries `1 / p` times its light, so that on average none is lost; `None` when
/// it is cut.
pub fn russian_roulette(weight: f32, min_weight: f32, u: f32) -> Option<f32> {
    todo!()
}
