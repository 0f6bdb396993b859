//! `common::ray`, with the fixed and the scaled offset switchable to the student's.

pub use common::ray::*;

use common::Vec3;

use crate::swap::{Swap, stand_in};

/// [`common::ray::offset_fixed`], or the student's.
pub fn offset_fixed(point: Vec3, normal: Vec3, dir: Vec3, epsilon: f32) -> Vec3 {
    if let Some(yours) = stand_in(Swap::OffsetFixed) {
        return (yours.offset_fixed)(point, normal, dir, epsilon);
    }
    common::ray::offset_fixed(point, normal, dir, epsilon)
}

/// [`common::ray::offset_scaled`], or the student's.
pub fn offset_scaled(point: Vec3, normal: Vec3, dir: Vec3, ray_origin: Vec3) -> Vec3 {
    if let Some(yours) = stand_in(Swap::OffsetScaled) {
        return (yours.offset_scaled)(point, normal, dir, ray_origin);
    }
    common::ray::offset_scaled(point, normal, dir, ray_origin)
}
