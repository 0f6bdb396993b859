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
/// wrong twice over: under total internal reflection there is no θt, and read literally the
/// condition never holds, so it predicts total reflection *never*. Entering glass (1.52) from
/// vacuum, `sin θt = sin θi / 1.52 ≤ 1/1.52 = n1/n2` at every angle; leaving it, `n1/n2 = 1.52`
/// and no sine exceeds 1. The condition is on the incident side: `(n1/n2) sin θi > 1`.) Never
/// NaN for a finite `eta > 0`: a cosine that rounding pushed past ±1 is clamped first.
pub fn refract(incident: Vec3, normal: Vec3, eta: f32) -> Option<Vec3> {
    if eta == 1.0 {
        // The same index on both sides: no interface at all. The formula would give `d` back
        // only to within an ulp (cos θt is recomputed from sin² θt).
        return Some(incident);
    }
    // (`>=` would be as right: a ray exactly along the surface, d·n = 0, has no side to cross
    // to, and either choice of side is a limit of nearby rays.)
    let facing = if incident.dot(normal) > 0.0 {
        -normal
    } else {
        normal
    };
    let cos_i = (-incident.dot(facing)).clamp(0.0, 1.0);
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    // Exactly at the critical angle (sin² θt = 1) the refracted ray runs along the surface;
    // `>=` here would call that "none" instead, the other limit of the same boundary.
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
/// 589 nm; glass is a typical crown glass). `vacuum` is the course's 1.0, which the scenes use
/// for air too; `air` is dry air at 0 °C and one atmosphere, 1.000293. `quartz` is crystalline
/// quartz for its ordinary ray (the crystal is birefringent; its extraordinary ray sees 1.553);
/// `fused-silica` is quartz glass ("fused quartz"), 1.458.
///
/// In increasing index, so that every list of them (an error's, `--help`'s) and the key that
/// walks them ([`crate::switch::Indices`]) go from the thinnest medium to the densest.
pub const REFRACTIVE_INDICES: [(&str, f32); 11] = [
    ("vacuum", 1.0),
    ("air", 1.000293),
    ("ice", 1.309),
    ("water", 1.333),
    ("ethanol", 1.361),
    ("fused-silica", 1.458),
    ("oil", 1.47),
    ("glass", 1.52),
    ("quartz", 1.544),
    ("sapphire", 1.77),
    ("diamond", 2.42),
];

/// The largest refractive index accepted.
pub const MAX_IOR: f32 = 10.0;
/// The smallest refractive index accepted. No material has an index below 1 at visible
/// wavelengths; one below 1 stands for a ratio (a bubble of air in water, alone in a scene, is
/// a ball of 1/1.333 = 0.75). Below 0.1 the ratio against the densest medium would pass 100,
/// and an index that rounds to 0 in `f32` (1e-300) would divide by zero.
pub const MIN_IOR: f32 = 0.1;

/// The index of refraction called `name` in [`REFRACTIVE_INDICES`].
pub fn refractive_index(name: &str) -> Option<f32> {
    REFRACTIVE_INDICES
        .iter()
        .find(|(known, _)| *known == name)
        .map(|&(_, ior)| ior)
}

/// The known names, for error messages: "vacuum, air, water, ...".
pub fn refractive_index_names() -> String {
    let names: Vec<&str> = REFRACTIVE_INDICES.iter().map(|(name, _)| *name).collect();
    names.join(", ")
}

/// An index of refraction as a flag or a scene writes it: a number from [`MIN_IOR`] to
/// [`MAX_IOR`] or a name from [`REFRACTIVE_INDICES`].
pub fn parse_ior(text: &str) -> Result<f32, String> {
    if let Some(ior) = refractive_index(text) {
        return Ok(ior);
    }
    match text.trim().parse::<f64>() {
        Ok(value) => check_ior(value),
        Err(_) => Err(format!(
            "expected a number from {MIN_IOR} to {MAX_IOR} or one of {}, found {text:?}",
            refractive_index_names()
        )),
    }
}

/// An index of refraction given as a number: from [`MIN_IOR`] to [`MAX_IOR`], checked as the
/// `f32` the renderer will use (so that 1e-300, which is 0 in `f32`, is refused).
pub fn check_ior(value: f64) -> Result<f32, String> {
    let ior = value as f32;
    if (MIN_IOR..=MAX_IOR).contains(&ior) {
        Ok(ior)
    } else {
        Err(format!(
            "an index of refraction must be a number from {MIN_IOR} to {MAX_IOR} or one of {}, \
             found {}",
            refractive_index_names(),
            // 1e-300 as written, not as three hundred zeros.
            if value != 0.0 && !(1e-4..1e7).contains(&value.abs()) {
                format!("{value:e}")
            } else {
                format!("{value}")
            }
        ))
    }
}

/// The fraction of light a smooth surface between two dielectrics reflects, for each
/// polarisation: `rs` with the electric field perpendicular to the plane of incidence
/// (s, "senkrecht"), `rp` with it parallel (p). Transmitted: `1 − r` for each.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fresnel {
    pub rs: f32,
    pub rp: f32,
}

impl Fresnel {
    /// Unpolarised reflectance: `R = (Rs + Rp) / 2`.
    ///
    /// Using it at every surface of a path is the unpolarised approximation: light that one
    /// surface has reflected or let through is partly polarised, and the next surface weighs
    /// `Rs` and `Rp` equally all the same. Through a solid glass ball (1.52) at 80°, entering and
    /// leaving in one plane of incidence, `½ (Ts² + Tp²)` = 0.395 of the light gets through with
    /// each polarisation tracked, against `T²` = 0.371 averaged at each surface: the difference
    /// is `((Rs − Rp) / 2)²` = 0.024, as large as the averaged thin wall's error
    /// ([`thin_wall_fresnel`]).
    pub fn reflectance(&self) -> f32 {
        0.5 * (self.rs + self.rp)
    }

    /// Unpolarised transmittance: `T = 1 − R` (dielectrics absorb nothing at the surface).
    pub fn transmittance(&self) -> f32 {
        1.0 - self.reflectance()
    }

    /// Total internal reflection: everything is reflected.
    pub const TOTAL: Fresnel = Fresnel { rs: 1.0, rp: 1.0 };
}

/// Exact Fresnel reflectance of a smooth dielectric interface, from index `n1` (the side the
/// light comes from) into `n2`, for `cos_i`, the cosine of the angle of incidence (between the
/// ray and the normal on its own side; its sign is ignored, and a value that rounding pushed
/// past 1 is clamped):
///
/// ```text
/// Rs = ((n1 cos θi − n2 cos θt) / (n1 cos θi + n2 cos θt))²
/// Rp = ((n2 cos θi − n1 cos θt) / (n2 cos θi + n1 cos θt))²
/// ```
///
/// with `cos θt` from Snell's law. Beyond the critical angle there is no θt and both are 1.
/// `Rp` vanishes at Brewster's angle, `tan θB = n2 / n1`; `Rs ≥ Rp` everywhere.
pub fn fresnel(cos_i: f32, n1: f32, n2: f32) -> Fresnel {
    if n1 == n2 {
        // No interface: nothing is reflected, at any angle. (At grazing incidence the formulas
        // would divide 0 by 0.)
        return Fresnel { rs: 0.0, rp: 0.0 };
    }
    let cos_i = cos_i.abs().min(1.0);
    let sin2_t = (n1 / n2).powi(2) * (1.0 - cos_i * cos_i);
    if sin2_t >= 1.0 {
        return Fresnel::TOTAL;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (n1 * cos_i - n2 * cos_t) / (n1 * cos_i + n2 * cos_t);
    let rp = (n2 * cos_i - n1 * cos_t) / (n2 * cos_i + n1 * cos_t);
    Fresnel {
        rs: rs * rs,
        rp: rp * rp,
    }
}

/// Reflectance at normal incidence: `R0 = ((n1 − n2) / (n1 + n2))²`, the same both ways.
pub fn normal_reflectance(n1: f32, n2: f32) -> f32 {
    ((n1 - n2) / (n1 + n2)).powi(2)
}

/// Schlick's approximation of the unpolarised reflectance, `R0 + (1 − R0)(1 − cos θ)⁵`, done
/// right: going into a less dense medium (`n1 > n2`) it first checks for total internal
/// reflection (then 1) and uses the cosine on the *less dense* side, `cos θt`, which is what
/// the formula is fitted to. Within 0.04 of [`fresnel`] entering glass.
pub fn schlick(cos_i: f32, n1: f32, n2: f32) -> f32 {
    if n1 == n2 {
        return 0.0; // no interface (the formula, with R0 = 0, would still climb to 1 at grazing)
    }
    let cos_i = cos_i.abs().min(1.0);
    // `n1 >= n2` would do the same: equal indices returned above.
    let cos = if n1 > n2 {
        let sin2_t = (n1 / n2).powi(2) * (1.0 - cos_i * cos_i);
        if sin2_t >= 1.0 {
            return 1.0;
        }
        (1.0 - sin2_t).sqrt()
    } else {
        cos_i
    };
    let r0 = normal_reflectance(n1, n2);
    r0 + (1.0 - r0) * (1.0 - cos).powi(5)
}

/// Schlick's approximation as it is often written, always with the incident cosine: right
/// entering a denser medium, wrong leaving one, where it knows nothing of the critical angle
/// (it stays near `R0` where the exact `R` climbs to 1: just below the critical angle, leaving
/// glass of 1.52, it is off by up to 0.957; 0.959 at 1.5). Kept to be shown, not used.
pub fn schlick_naive(cos_i: f32, n1: f32, n2: f32) -> f32 {
    if n1 == n2 {
        return 0.0; // no interface
    }
    let cos_i = cos_i.abs().min(1.0);
    let r0 = normal_reflectance(n1, n2);
    r0 + (1.0 - r0) * (1.0 - cos_i).powi(5)
}

/// A thin wall (both faces a vanishing distance apart) reflects `r` at each face; light
/// bouncing between the faces adds up to `R' = r + t² r (1 + r² + r⁴ + ...) = 2r / (1 + r)`
/// (with `t = 1 − r`). Applied to one polarisation at a time, as it must be: each keeps its
/// own `r` through every bounce. The sum is of intensities, incoherent: the phases of the
/// bounces are dropped, which is right for a wall many wavelengths thick (a window pane) and
/// leaves out thin-film interference, the colours of a wall as thin as a wavelength (a soap
/// bubble).
pub fn thin_wall_reflectance(r: f32) -> f32 {
    2.0 * r / (1.0 + r)
}

/// Unpolarised reflectance of a thin wall of a dielectric, per polarisation:
/// `R' = ½ (2Rs/(1+Rs) + 2Rp/(1+Rp))`, `T' = 1 − R'`. (Applying `2R/(1+R)` to the averaged
/// `R` instead, as common renderers do, overstates it by up to 0.022 at n = 1.5, 0.024 for
/// glass of 1.52 and 0.078 for diamond, 2.42, each near 74°.)
pub fn thin_wall_fresnel(cos_i: f32, n_outside: f32, n_wall: f32) -> f32 {
    let f = fresnel(cos_i, n_outside, n_wall);
    0.5 * (thin_wall_reflectance(f.rs) + thin_wall_reflectance(f.rp))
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

    fn cos(degrees: f32) -> f32 {
        degrees.to_radians().cos()
    }

    #[test]
    fn fresnel_entering_glass_matches_known_values() {
        let table = [
            (30.0, 0.0415),
            (45.0, 0.0502),
            (60.0, 0.0892),
            (70.0, 0.1710),
            (80.0, 0.3877),
            (85.0, 0.6128),
            (89.0, 0.9042),
        ];
        for (angle, expected) in table {
            let r = fresnel(cos(angle), 1.0, 1.5).reflectance();
            assert!((r - expected).abs() < 5e-4, "{angle}°: {r} != {expected}");
        }
        let at_60 = fresnel(cos(60.0), 1.0, 1.5);
        assert!((at_60.rs - 0.1766).abs() < 5e-4, "{at_60:?}");
        assert!((at_60.rp - 0.0018).abs() < 5e-4, "{at_60:?}");
        assert!((fresnel(1.0, 1.0, 1.5).reflectance() - 0.04).abs() < 1e-6);
        assert!((normal_reflectance(1.0, 1.5) - 0.04).abs() < 1e-6);
    }

    #[test]
    fn rp_vanishes_at_brewsters_angle_from_either_side() {
        let outside = (1.5f32).atan().to_degrees();
        assert!((outside - 56.31).abs() < 0.01);
        assert!(fresnel(cos(outside), 1.0, 1.5).rp < 1e-7);
        let inside = (1.0f32 / 1.5).atan().to_degrees();
        assert!((inside - 33.69).abs() < 0.01);
        assert!(fresnel(cos(inside), 1.5, 1.0).rp < 1e-7);
    }

    #[test]
    fn total_internal_reflection_reflects_everything_and_joins_continuously() {
        // Leaving glass: critical angle 41.81°.
        assert_eq!(fresnel(cos(42.0), 1.5, 1.0), Fresnel::TOTAL);
        // Approaching the critical angle from below, R climbs to 1 (like 1 − c·√δ).
        let critical = critical_angle(1.5, 1.0).unwrap().to_degrees();
        let mut previous = 0.0;
        for delta in [1.0, 0.1, 0.01, 0.001] {
            let r = fresnel(cos(critical - delta), 1.5, 1.0).reflectance();
            assert!(r > previous, "{delta}: {r}");
            previous = r;
        }
        assert!(previous > 0.95, "{previous}");
        assert_eq!(fresnel(cos(42.0), 1.5, 1.0).transmittance(), 0.0);
        assert_eq!(schlick(cos(42.0), 1.5, 1.0), 1.0);
    }

    #[test]
    fn schlick_is_close_entering_and_the_naive_form_fails_leaving() {
        let mut worst: f32 = 0.0;
        let mut worst_naive: f32 = 0.0;
        let critical = critical_angle(1.5, 1.0).unwrap().to_degrees();
        let near_critical = (1..=100).map(|i| critical - 0.001 * i as f32);
        for angle in (0..=900)
            .map(|tenth| tenth as f32 / 10.0)
            .chain(near_critical)
        {
            let exact = fresnel(cos(angle), 1.0, 1.5).reflectance();
            worst = worst.max((schlick(cos(angle), 1.0, 1.5) - exact).abs());
            if angle < critical {
                let leaving = fresnel(cos(angle), 1.5, 1.0).reflectance();
                worst_naive =
                    worst_naive.max((schlick_naive(cos(angle), 1.5, 1.0) - leaving).abs());
                let right = (schlick(cos(angle), 1.5, 1.0) - leaving).abs();
                assert!(right < 0.04, "{angle}°: schlick leaving off by {right}");
            }
        }
        assert!(worst < 0.04 && worst > 0.03, "entering: {worst}");
        assert!(worst_naive > 0.9, "naive leaving: {worst_naive}");
        // Entering, the two forms are the same.
        assert_eq!(
            schlick(cos(50.0), 1.0, 1.5),
            schlick_naive(cos(50.0), 1.0, 1.5)
        );
    }

    /// The closed form of a thin wall against the explicit sum of its bounces.
    #[test]
    fn thin_wall_closed_form_is_the_sum_of_its_bounces() {
        for r in [0.0f32, 0.04, 0.2, 0.5, 0.9] {
            let t = 1.0 - r;
            let (mut sum, mut inside) = (r as f64, (t * t * r) as f64);
            for _ in 0..200 {
                sum += inside;
                inside *= (r * r) as f64;
            }
            assert!(
                (thin_wall_reflectance(r) as f64 - sum).abs() < 1e-6,
                "r = {r}"
            );
        }
        // Per polarisation differs from applying the formula to the average, most near 74°.
        let f = fresnel(cos(74.0), 1.0, 1.5);
        let averaged = thin_wall_reflectance(f.reflectance());
        let per_polarisation = thin_wall_fresnel(cos(74.0), 1.0, 1.5);
        assert!(
            (averaged - per_polarisation - 0.022).abs() < 0.002,
            "{averaged} {per_polarisation}"
        );
    }

    #[test]
    fn indices_by_name_and_number() {
        assert_eq!(parse_ior("water"), Ok(1.333));
        assert_eq!(parse_ior("diamond"), Ok(2.42));
        assert_eq!(parse_ior("1.5"), Ok(1.5));
        assert_eq!(parse_ior("10"), Ok(10.0));
        for bad in ["0", "-1", "nan", "inf", "10.5", "glas", ""] {
            let err = parse_ior(bad).unwrap_err();
            assert!(
                err.contains("vacuum, air, ice, water, ethanol"),
                "{bad}: {err}"
            );
        }
        assert_eq!(REFRACTIVE_INDICES.len(), 11);
        assert_eq!(refractive_index("ice"), Some(1.309));
        assert_eq!(refractive_index("air"), Some(1.000293));
        assert_eq!(parse_ior("air"), Ok(1.000293));
        assert_eq!(refractive_index("quartz"), Some(1.544));
        assert_eq!(refractive_index("fused-silica"), Some(1.458));
    }

    /// The table is listed (and walked) thinnest first: each index above the one before.
    #[test]
    fn the_indices_are_in_increasing_order() {
        for pair in REFRACTIVE_INDICES.windows(2) {
            assert!(pair[0].1 < pair[1].1, "{pair:?}");
        }
    }
}
