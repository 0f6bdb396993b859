//! The reflection and refraction formulas, tested by its properties over the whole domain, not only examples.

use common::Vec3;
use common::optics::{reflect, refract};
use proptest::prelude::*;

fn unit_vector() -> impl Strategy<Value = Vec3> {
    // Uniform on the sphere: z uniform in [-1, 1], angle uniform.
    (-1.0f32..=1.0, 0.0f32..std::f32::consts::TAU).prop_map(|(z, phi)| {
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

const TOLERANCE: f32 = 1.0e-5;

/// How far a ray refracted into a slab and out again may end from where it started: the
/// usual tolerance, plus 8 ε of rounding amplified by the round trip's conditioning,
/// 1/(eta |cos θi|) (see `refraction_through_a_parallel_slab_gives_the_direction_back`).
fn round_trip_tolerance(d: Vec3, n: Vec3, eta: f32) -> f32 {
    let conditioning = (1.0 / eta).max(1.0) / d.dot(n).abs().max(1.0e-6);
    2.0 * TOLERANCE + 8.0 * f32::EPSILON * conditioning
}

proptest! {
    #[test]
    fn keeps_the_length_of_the_incident_direction(d in unit_vector(), n in unit_vector()) {
        prop_assert!((reflect(d, n).length() - d.length()).abs() < TOLERANCE);
    }

    #[test]
    fn angle_of_reflection_equals_angle_of_incidence(d in unit_vector(), n in unit_vector()) {
        prop_assert!((reflect(d, n).dot(n) + d.dot(n)).abs() < TOLERANCE);
    }

    #[test]
    fn stays_in_the_plane_of_incidence(d in unit_vector(), n in unit_vector()) {
        prop_assert!(d.cross(n).dot(reflect(d, n)).abs() < TOLERANCE);
    }

    #[test]
    fn reflecting_twice_gives_the_ray_back(d in unit_vector(), n in unit_vector()) {
        prop_assert!((reflect(reflect(d, n), n) - d).length() < 2.0 * TOLERANCE);
    }

    #[test]
    fn does_not_care_which_way_the_normal_faces(d in unit_vector(), n in unit_vector()) {
        prop_assert!((reflect(d, n) - reflect(d, -n)).length() < TOLERANCE);
    }

    #[test]
    fn leaves_towards_the_side_it_came_from(d in unit_vector(), n in unit_vector()) {
        // The incident ray travels into the surface (d·n < 0 for the facing normal); the
        // reflection travels out of it.
        let facing = if d.dot(n) < 0.0 { n } else { -n };
        prop_assert!(reflect(d, facing).dot(facing) >= -TOLERANCE);
    }

    #[test]
    fn is_finite_for_any_finite_input(
        d in prop::array::uniform3(-1.0e18f32..1.0e18),
        n in unit_vector(),
    ) {
        prop_assert!(reflect(Vec3::from(d), n).is_finite());
    }
}

#[test]
fn head_on_comes_straight_back_and_grazing_goes_on_unchanged() {
    let n = Vec3::Y;
    assert_eq!(reflect(-Vec3::Y, n), Vec3::Y);
    assert_eq!(reflect(Vec3::X, n), Vec3::X);
}

#[test]
fn forty_five_degrees_onto_a_floor() {
    let d = Vec3::new(1.0, -1.0, 0.0).normalize();
    let r = reflect(d, Vec3::Y);
    assert!((r - Vec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-6);
}

/// Ratios of indices n1 / n2 from 1/3 to 3: every pair of the named media (1 to 2.42) and more.
fn eta() -> impl Strategy<Value = f32> {
    1.0f32 / 3.0..=3.0
}

/// The normal turned to face the incoming ray (d·n ≤ 0).
fn facing(d: Vec3, n: Vec3) -> Vec3 {
    if d.dot(n) > 0.0 { -n } else { n }
}

/// The part of `v` along the surface with normal `n`.
fn tangential(v: Vec3, n: Vec3) -> Vec3 {
    v - v.dot(n) * n
}

/// An incident direction at angle `theta` (radians) from the normal +Y, travelling down.
fn at_angle(theta: f32) -> Vec3 {
    Vec3::new(theta.sin(), -theta.cos(), 0.0)
}

proptest! {
    /// n1 sin θ1 = n2 sin θ2, as vectors: the part along the surface is scaled by eta = n1/n2
    /// (|tangential| is sin θ for a unit direction), and keeps its direction.
    #[test]
    fn refraction_obeys_snells_law(d in unit_vector(), n in unit_vector(), eta in eta()) {
        if let Some(t) = refract(d, n, eta) {
            let expected = eta * tangential(d, n);
            prop_assert!((tangential(t, n) - expected).length() < TOLERANCE,
                "{t} against {expected}");
            prop_assert!((tangential(t, n).length() - eta * tangential(d, n).length()).abs()
                < TOLERANCE);
        }
    }

    #[test]
    fn refraction_is_unit_length(d in unit_vector(), n in unit_vector(), eta in eta()) {
        if let Some(t) = refract(d, n, eta) {
            prop_assert!((t.length() - 1.0).abs() < TOLERANCE, "{}", t.length());
        }
    }

    #[test]
    fn refraction_stays_in_the_plane_of_incidence(d in unit_vector(), n in unit_vector(), eta in eta()) {
        if let Some(t) = refract(d, n, eta) {
            prop_assert!(d.cross(n).dot(t).abs() < TOLERANCE);
        }
    }

    /// It goes on through the surface, to the side the facing normal points away from.
    #[test]
    fn refraction_crosses_the_surface(d in unit_vector(), n in unit_vector(), eta in eta()) {
        if let Some(t) = refract(d, n, eta) {
            prop_assert!(t.dot(facing(d, n)) <= TOLERANCE);
        }
    }

    /// No jump anywhere below the critical angle (or up to grazing, entering a denser medium):
    /// with cos² θt = 1 − eta² sin² θ, neighbours θa < θb give |t(θa) − t(θb)| at most
    /// eta (θb − θa) along the surface plus eta √(θb − θa) along the normal; and just below the
    /// critical angle the ray leaves grazing (|cos θt| ≤ eta √δ at δ below it).
    #[test]
    fn refraction_is_continuous_up_to_the_critical_angle(
        eta in eta(),
        fraction in 0.0f64..1.0,
        step in 1.0e-6f64..1.0e-2,
    ) {
        let limit = if eta > 1.0 {
            (1.0 / eta as f64).asin()
        } else {
            std::f64::consts::FRAC_PI_2
        };
        let a = fraction * (limit - 1.0e-4);
        let b = (a + step).min(limit - 1.0e-4);
        let ta = refract(at_angle(a as f32), Vec3::Y, eta);
        let tb = refract(at_angle(b as f32), Vec3::Y, eta);
        prop_assert!(ta.is_some() && tb.is_some(), "{a} {b} below {limit}");
        let gap = (ta.unwrap() - tb.unwrap()).length() as f64;
        let bound = eta as f64 * ((b - a) + (b - a).sqrt());
        prop_assert!(gap <= bound + 1.0e-5, "{gap} > {bound}");
        if eta > 1.0 {
            let delta = 1.0e-4;
            let near = refract(at_angle((limit - delta) as f32), Vec3::Y, eta).unwrap();
            prop_assert!((near.y.abs() as f64) <= eta as f64 * (2.0 * delta).sqrt() + 1.0e-3,
                "{near}");
        }
    }

    /// Into a slab with parallel faces and out of it again (eta, then 1/eta, at the same
    /// normal): the ray goes on in the direction it came in.
    ///
    /// Near grazing the round trip is ill-conditioned, whatever the implementation: leaving,
    /// the ray's tangential part is the inside one's times 1/eta, and its normal part is
    /// sqrt(1 − |t|²), whose slope is |t|/cos θ. So the f32 rounding of the inside ray (a few
    /// ε) comes out multiplied by up to 1/(eta |cos θi|): at 89° from the normal, entering a
    /// medium three times as dense, 2e-5 (found by this test: `a_grazing_round_trip_...`).
    #[test]
    fn refraction_through_a_parallel_slab_gives_the_direction_back(
        d in unit_vector(), n in unit_vector(), eta in eta()
    ) {
        if let Some(inside) = refract(d, n, eta) {
            // A ray that came in grazing is inside at the critical angle itself, and rounding
            // may put it just beyond. sin² θ on the way out is off by some 16 ε (the inputs'
            // own lengths are off by a few ε; measured up to 14 ε), so within sqrt(32 ε), 2e-3,
            // of grazing it may be totally reflected on the way out.
            let Some(out) = refract(inside, n, 1.0 / eta) else {
                prop_assert!(d.dot(n).abs() < 2.0e-3, "{inside} cannot leave: cos {}", d.dot(n));
                return Ok(());
            };
            let allowed = round_trip_tolerance(d, n, eta);
            prop_assert!((out - d).length() < allowed, "{out} against {d}");
        }
    }

    /// Never NaN, whatever the cosine: ±1 (head-on), 0 (grazing), anything between, and a
    /// direction whose length rounding put just above 1, so that |cos θi| is just above 1.
    #[test]
    fn refraction_is_never_nan(
        cosine in prop_oneof![
            -1.0f32..=1.0,
            Just(-1.0f32),
            Just(1.0f32),
            Just(0.0f32),
        ],
        too_long in prop_oneof![Just(1.0f32), Just(1.0 + f32::EPSILON), Just(1.0 + 4.0 * f32::EPSILON)],
        eta in prop_oneof![eta(), Just(1.0f32 / 3.0), Just(3.0f32)],
        n in unit_vector(),
    ) {
        let sine = (1.0 - cosine * cosine).max(0.0).sqrt();
        let across = n.any_orthonormal_vector();
        let d = (-cosine * n + sine * across) * too_long;
        if let Some(t) = refract(d, n, eta) {
            prop_assert!(t.is_finite(), "{d} {n} {eta}: {t}");
        }
    }

    /// Where both indices are equal there is no interface: the direction comes back as it
    /// went in, bit for bit.
    #[test]
    fn refraction_at_eta_one_changes_nothing(d in unit_vector(), n in unit_vector()) {
        prop_assert_eq!(refract(d, n, 1.0), Some(d));
    }

    /// No refracted ray exactly when eta² (1 − cos² θi) > 1, checked in f64 away from the
    /// boundary (within 10⁻⁴ of it, f32 rounding may decide either way).
    #[test]
    fn no_refraction_exactly_beyond_the_critical_angle(
        d in unit_vector(), n in unit_vector(), eta in eta()
    ) {
        let cosine = d.dot(n) as f64;
        let eta64 = eta as f64;
        let sin2_t = eta64 * eta64 * (1.0 - cosine * cosine);
        prop_assume!((sin2_t - 1.0).abs() > 1.0e-4);
        prop_assert_eq!(refract(d, n, eta).is_none(), sin2_t > 1.0, "sin² θt = {}", sin2_t);
    }
}

/// From inside glass (n = 1.5) into air the critical angle is asin(1/1.5) = 41.81°.
#[test]
fn from_inside_glass_41_5_degrees_refracts_and_42_2_does_not() {
    let eta = 1.5;
    assert!(refract(at_angle(41.5f32.to_radians()), Vec3::Y, eta).is_some());
    assert!(refract(at_angle(42.2f32.to_radians()), Vec3::Y, eta).is_none());
    assert!(refract(at_angle(42.2f32.to_radians()), -Vec3::Y, eta).is_none());
}

/// The case that showed the round trip's conditioning: 89° from the normal into a medium three
/// times as dense and out again, off by 2.4e-5, more than twice the plain tolerance.
#[test]
fn a_grazing_round_trip_is_within_its_conditioning() {
    let d = Vec3::new(0.75030684, 0.65508324, 0.08891395);
    let n = Vec3::new(0.5828146, -0.62168235, -0.52329546);
    let eta = 1.0 / 3.0;
    let out = refract(refract(d, n, eta).unwrap(), n, 1.0 / eta).unwrap();
    let error = (out - d).length();
    assert!(
        error > 2.0 * TOLERANCE,
        "{error}: the case no longer needs the conditioning"
    );
    assert!(error < round_trip_tolerance(d, n, eta), "{error}");
}
