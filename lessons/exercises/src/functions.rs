//! The functions the checks test, as one value: the student's (`yours.rs`) by default, the
//! workbook's as the reference, and any mix of them (a test hands a classic wrong answer in
//! for one of them).

use common::Vec3;
use common::material::Mirror;
use common::medium::{Media, Medium};
use common::object::ObjectId;
use common::optics::Fresnel;
use exercises_shim::swap::StandIns;
use lesson06_ray_depth::{Bounce, Branch, DEEPEST, Switches as Depth};

use crate::yours;

/// One implementation of every exercise, each with the signature of its stub in `yours.rs`.
#[derive(Clone, Copy)]
pub struct Functions {
    pub reflect: fn(Vec3, Vec3) -> Vec3,
    pub mirror_reflectance: fn(Vec3, f32) -> Vec3,
    pub offset_fixed: fn(Vec3, Vec3, Vec3, f32) -> Vec3,
    pub offset_scaled: fn(Vec3, Vec3, Vec3, Vec3) -> Vec3,
    pub refract: fn(Vec3, Vec3, f32) -> Option<Vec3>,
    pub media_after_crossing: fn(Media, ObjectId, Medium) -> Media,
    pub total_internal_reflection: fn(f32, f32) -> bool,
    pub critical_angle: fn(f32, f32) -> Option<f32>,
    pub fresnel: fn(f32, f32, f32) -> Fresnel,
    pub unpolarised_reflectance: fn(Fresnel) -> f32,
    pub schlick: fn(f32, f32, f32) -> f32,
    pub within_depth: fn(u32, u32, u32, u32) -> bool,
    pub worth_tracing: fn(f32, f32, f32) -> bool,
    pub russian_roulette: fn(f32, f32, f32) -> Option<f32>,
}

impl Functions {
    /// The student's, from `lessons/exercises/src/yours.rs`.
    pub fn yours() -> Functions {
        Functions {
            reflect: yours::reflect,
            mirror_reflectance: yours::mirror_reflectance,
            offset_fixed: yours::offset_fixed,
            offset_scaled: yours::offset_scaled,
            refract: yours::refract,
            media_after_crossing: yours::media_after_crossing,
            total_internal_reflection: yours::total_internal_reflection,
            critical_angle: yours::critical_angle,
            fresnel: yours::fresnel,
            unpolarised_reflectance: yours::unpolarised_reflectance,
            schlick: yours::schlick,
            within_depth: yours::within_depth,
            worth_tracing: yours::worth_tracing,
            russian_roulette: yours::russian_roulette,
        }
    }

    /// The workbook's own: what `common` and lesson 06 compute, the answers the checks hold
    /// a student's to.
    pub fn workbook() -> Functions {
        Functions {
            reflect: common::optics::reflect,
            mirror_reflectance: |tint, intensity| Mirror { tint, intensity }.reflectance(),
            offset_fixed: common::ray::offset_fixed,
            offset_scaled: common::ray::offset_scaled,
            refract: common::optics::refract,
            media_after_crossing: |media, object, medium| media.crossing(object, medium),
            total_internal_reflection: |cos_i, eta| {
                // The workbook has no separate test: it is refract's "no refracted ray".
                let sin_i = (1.0 - cos_i * cos_i).max(0.0).sqrt();
                common::optics::refract(Vec3::new(sin_i, -cos_i, 0.0), Vec3::Y, eta).is_none()
            },
            critical_angle: common::optics::critical_angle,
            fresnel: common::optics::fresnel,
            unpolarised_reflectance: |f| f.reflectance(),
            schlick: common::optics::schlick,
            within_depth: |reflections, refractions, reflect_limit, refract_limit| {
                let switches = Depth {
                    max_depth: DEEPEST,
                    reflect_depth: Some(reflect_limit),
                    refract_depth: Some(refract_limit),
                    ..Depth::default()
                };
                let branch = Branch {
                    reflections,
                    refractions,
                    weight: 1.0,
                };
                switches.within_depth(reflections + refractions, branch)
            },
            worth_tracing: |weight, factor, min_weight| {
                // Lesson 06's `follow`: the branch one bounce longer, cut when below the minimum.
                let branch = Branch {
                    weight,
                    ..Branch::CAMERA
                };
                let longer = Depth::default().extend(branch, Bounce::Reflection, factor);
                longer.weight >= min_weight
            },
            // Lesson 06 cuts, it plays no roulette: this is the stretch's answer.
            russian_roulette: |weight, min_weight, u| {
                if weight >= min_weight {
                    return Some(1.0);
                }
                let p = weight / min_weight;
                (u < p).then(|| 1.0 / p)
            },
        }
    }

    /// The ones a swapped tracer can call in the workbook's place.
    pub fn stand_ins(&self) -> StandIns {
        StandIns {
            reflect: self.reflect,
            offset_fixed: self.offset_fixed,
            offset_scaled: self.offset_scaled,
            refract: self.refract,
            total_internal_reflection: self.total_internal_reflection,
            fresnel: self.fresnel,
            schlick: self.schlick,
        }
    }
}
