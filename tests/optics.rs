//! The reflection formula, tested by its properties over the whole domain, not only examples.

use common::Vec3;
use common::optics::reflect;
use proptest::prelude::*;

fn unit_vector() -> impl Strategy<Value = Vec3> {
    // Uniform on the sphere: z uniform in [-1, 1], angle uniform.
    (-1.0f32..=1.0, 0.0f32..std::f32::consts::TAU).prop_map(|(z, phi)| {
        let r = (1.0 - z * z).max(0.0).sqrt();
        Vec3::new(r * phi.cos(), r * phi.sin(), z)
    })
}

const TOLERANCE: f32 = 1.0e-5;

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
