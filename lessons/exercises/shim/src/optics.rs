//! `common::optics`, with reflection, refraction, the TIR test, Fresnel and Schlick
//! switchable to the student's.

pub use common::optics::*;

use common::Vec3;

use crate::swap::{Swap, stand_in};

/// [`common::optics::reflect`], or the student's.
pub fn reflect(incident: Vec3, normal: Vec3) -> Vec3 {
    if let Some(yours) = stand_in(Swap::Reflect) {
        return (yours.reflect)(incident, normal);
    }
    common::optics::reflect(incident, normal)
}

/// [`common::optics::refract`], or the student's. The student's TIR test, when switched on,
/// decides first when there is no refracted ray (so that lesson 04's render uses it even once
/// the student's `refract` is in too); the direction is the student's `refract`'s, or the
/// workbook's.
pub fn refract(incident: Vec3, normal: Vec3, eta: f32) -> Option<Vec3> {
    if let Some(yours) = stand_in(Swap::TotalInternalReflection) {
        let cos_i = incident.dot(normal).abs().min(1.0);
        if (yours.total_internal_reflection)(cos_i, eta) {
            return None;
        }
    }
    if let Some(yours) = stand_in(Swap::Refract) {
        return (yours.refract)(incident, normal, eta);
    }
    common::optics::refract(incident, normal, eta)
}

/// [`common::optics::fresnel`], or the student's.
pub fn fresnel(cos_i: f32, n1: f32, n2: f32) -> Fresnel {
    if let Some(yours) = stand_in(Swap::Fresnel) {
        return (yours.fresnel)(cos_i, n1, n2);
    }
    common::optics::fresnel(cos_i, n1, n2)
}

/// [`common::optics::schlick`], or the student's.
pub fn schlick(cos_i: f32, n1: f32, n2: f32) -> f32 {
    if let Some(yours) = stand_in(Swap::Schlick) {
        return (yours.schlick)(cos_i, n1, n2);
    }
    common::optics::schlick(cos_i, n1, n2)
}
