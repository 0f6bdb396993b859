//! The optics formulas, once, for every lesson.
//!
//! Conventions (the same as pbrt's `Reflect` only in what they compute, not in their signs):
//! - `incident` is the direction the ray *travels*, towards the surface (not the usual
//!   "towards the viewer" of shading texts).
//! - `normal` is a unit surface normal; it may face either side.
//! - Results point away from the surface.

use glam::Vec3;

/// Perfect specular reflection: `r = d − 2 (d·n) n`.
///
/// `incident` (`d`) travels towards the surface and `normal` (`n`) is unit length, facing
/// either way: flipping `n` does not change `r`. The result has the same length as `d` and
/// makes the same angle with the surface (`r·n = −d·n`), in the plane of `d` and `n`.
pub fn reflect(incident: Vec3, normal: Vec3) -> Vec3 {
    incident - 2.0 * incident.dot(normal) * normal
}
