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

/// Refraction by Snell's law, `n1 sin θ1 = n2 sin θ2`: the direction a ray travelling along
/// unit `incident` goes on in after crossing a surface with unit `normal`, from a medium of
/// index `n1` into one of index `n2`, with `eta = n1 / n2`.
///
/// `normal` may face either side; the result does not depend on it. With `cos θi` the cosine
/// between the ray and the normal on its own side, `sin² θt = eta² (1 − cos² θi)`, and
///
/// ```text
/// t = eta d + (eta cos θi − cos θt) n      (n turned to face the incoming ray)
/// ```
///
/// is unit length, in the plane of `d` and `n`, on the far side of the surface.
///
/// Returns `None`, "no refracted ray", exactly when `eta² (1 − cos² θi) > 1`: total internal
/// reflection, possible only when leaving a denser medium (`eta > 1`), beyond the critical
/// angle `sin θc = n2 / n1`. (A course slide writes this condition as `sin θt > n1/n2`; that is
/// wrong twice over: under total internal reflection there is no θt, and read literally it
/// predicts total reflection on *entering* glass.) Never NaN for a finite `eta > 0`: a cosine
/// that rounding pushed past ±1 is clamped first.
pub fn refract(incident: Vec3, normal: Vec3, eta: f32) -> Option<Vec3> {
    if eta == 1.0 {
        // The same index on both sides: no interface at all. The formula would give `d` back
        // only to within an ulp (cos θt is recomputed from sin² θt).
        return Some(incident);
    }
    let facing = if incident.dot(normal) > 0.0 {
        -normal
    } else {
        normal
    };
    let cos_i = (-incident.dot(facing)).clamp(0.0, 1.0);
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    if sin2_t > 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    Some(eta * incident + (eta * cos_i - cos_t) * facing)
}

/// The critical angle, in radians, for light going from index `n1` into index `n2`: beyond it
/// there is no refracted ray (`sin θc = n2 / n1`). `None` when `n1 <= n2`, where every angle
/// refracts.
pub fn critical_angle(n1: f32, n2: f32) -> Option<f32> {
    (n1 > n2).then(|| (n2 / n1).asin())
}

/// Refractive indices by name, for scene files and flags (at visible wavelengths, about
/// 589 nm; glass is a typical crown glass).
pub const REFRACTIVE_INDICES: [(&str, f32); 9] = [
    ("vacuum", 1.0),
    ("water", 1.333),
    ("ethanol", 1.361),
    ("oil", 1.47),
    ("ice", 1.309),
    ("glass", 1.52),
    ("quartz", 1.544),
    ("sapphire", 1.77),
    ("diamond", 2.42),
];

/// The smallest and largest refractive index accepted: greater than 0, at most 10.
pub const MAX_IOR: f64 = 10.0;

/// The index of refraction called `name` in [`REFRACTIVE_INDICES`].
pub fn refractive_index(name: &str) -> Option<f32> {
    REFRACTIVE_INDICES
        .iter()
        .find(|(known, _)| *known == name)
        .map(|&(_, ior)| ior)
}

/// The known names, for error messages: "vacuum, water, ...".
pub fn refractive_index_names() -> String {
    let names: Vec<&str> = REFRACTIVE_INDICES.iter().map(|(name, _)| *name).collect();
    names.join(", ")
}

/// An index of refraction as a flag or a scene writes it: a number in (0, 10] or a name from
/// [`REFRACTIVE_INDICES`].
pub fn parse_ior(text: &str) -> Result<f32, String> {
    if let Some(ior) = refractive_index(text) {
        return Ok(ior);
    }
    match text.parse::<f64>() {
        Ok(value) => check_ior(value),
        Err(_) => Err(format!(
            "expected a number in (0, 10] or one of {}, found {text:?}",
            refractive_index_names()
        )),
    }
}

/// An index of refraction given as a number: in (0, [`MAX_IOR`]].
pub fn check_ior(value: f64) -> Result<f32, String> {
    if value > 0.0 && value <= MAX_IOR {
        Ok(value as f32)
    } else {
        Err(format!(
            "an index of refraction must be a number in (0, 10] or one of {}, found {value}",
            refractive_index_names()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at_angle(degrees: f32) -> Vec3 {
        let theta = degrees.to_radians();
        Vec3::new(theta.sin(), -theta.cos(), 0.0)
    }

    #[test]
    fn glass_from_inside_refracts_below_its_critical_angle_only() {
        // Leaving glass (1.5) into air: critical angle asin(1/1.5) = 41.81°.
        let eta = 1.5;
        assert!(refract(at_angle(41.5), Vec3::Y, eta).is_some());
        assert!(refract(at_angle(42.2), Vec3::Y, eta).is_none());
        let critical = critical_angle(1.5, 1.0).unwrap().to_degrees();
        assert!((critical - 41.81).abs() < 0.01, "{critical}");
        assert_eq!(critical_angle(1.0, 1.5), None);
        assert_eq!(critical_angle(1.5, 1.5), None);
        let water = critical_angle(1.333, 1.0).unwrap().to_degrees();
        assert!((water - 48.6).abs() < 0.05, "{water}");
    }

    #[test]
    fn entering_glass_obeys_snell_and_bends_towards_the_normal() {
        let t = refract(at_angle(30.0), Vec3::Y, 1.0 / 1.5).unwrap();
        assert!((t.length() - 1.0).abs() < 1e-6);
        assert!(t.y < 0.0, "goes on through the surface");
        let sin_t = t.x;
        assert!((1.5 * sin_t - 30f32.to_radians().sin()).abs() < 1e-6);
        // Head-on goes straight through; eta 1 changes nothing.
        assert_eq!(refract(-Vec3::Y, Vec3::Y, 1.0 / 1.5), Some(-Vec3::Y));
        let d = at_angle(70.0);
        assert_eq!(refract(d, Vec3::Y, 1.0), Some(d));
        // Which way the normal faces does not matter.
        assert_eq!(refract(d, -Vec3::Y, 0.8), refract(d, Vec3::Y, 0.8));
    }

    #[test]
    fn indices_by_name_and_number() {
        assert_eq!(parse_ior("water"), Ok(1.333));
        assert_eq!(parse_ior("diamond"), Ok(2.42));
        assert_eq!(parse_ior("1.5"), Ok(1.5));
        assert_eq!(parse_ior("10"), Ok(10.0));
        for bad in ["0", "-1", "nan", "inf", "10.5", "glas", ""] {
            let err = parse_ior(bad).unwrap_err();
            assert!(err.contains("vacuum, water, ethanol"), "{bad}: {err}");
        }
        assert_eq!(REFRACTIVE_INDICES.len(), 9);
        assert_eq!(refractive_index("ice"), Some(1.309));
        assert_eq!(refractive_index("air"), None);
    }
}
