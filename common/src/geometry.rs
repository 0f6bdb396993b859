//! The two shapes the lessons need, spheres and infinite planes, and what a hit reports.
//!
//! Both intersect in plain `f32`, the way a first ray tracer does, so the rounding error that
//! lesson 02 is about is really there.

use glam::Vec3;

use crate::material::MaterialId;
pub use crate::ray::ObjectId;
use crate::ray::Ray;

/// A ray–surface intersection.
#[derive(Clone, Copy, Debug)]
pub struct Hit {
    /// Ray parameter of the hit: `point = ray.origin + t * ray.dir`.
    pub t: f32,
    pub point: Vec3,
    /// Unit geometric normal pointing *out* of the object (for a plane: its stated normal),
    /// whichever side the ray came from. Use [`Hit::front_face`] to tell the sides apart.
    pub normal: Vec3,
    /// The hit point relative to the object, for textures: from a sphere's centre, or within
    /// the plane from its anchor point.
    pub local: Vec3,
    pub object: ObjectId,
    pub material: MaterialId,
}

impl Hit {
    /// True when the ray that made this hit arrived from the outside (against the normal).
    pub fn front_face(&self, ray_dir: Vec3) -> bool {
        ray_dir.dot(self.normal) < 0.0
    }

    /// The normal turned to face the incoming ray (the side the ray is on).
    pub fn facing_normal(&self, ray_dir: Vec3) -> Vec3 {
        if self.front_face(ray_dir) {
            self.normal
        } else {
            -self.normal
        }
    }
}

/// A sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    pub center: Vec3,
    /// Always > 0 (the scene loader checks).
    pub radius: f32,
    pub material: MaterialId,
}

impl Sphere {
    /// The nearest intersection with `t_min < t < t_max`, if any.
    ///
    /// The textbook quadratic: `|o + t d - c|² = r²`. Its rounding error is what makes a ray
    /// that starts exactly on the surface find the surface again at a tiny `t` (acne).
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<f32> {
        let oc = ray.origin - self.center;
        let a = ray.dir.length_squared();
        let half_b = oc.dot(ray.dir);
        let c = oc.length_squared() - self.radius * self.radius;
        let discriminant = half_b * half_b - a * c;
        if discriminant < 0.0 {
            return None;
        }
        let root = discriminant.sqrt();
        let near = (-half_b - root) / a;
        if near > t_min && near < t_max {
            return Some(near);
        }
        let far = (-half_b + root) / a;
        (far > t_min && far < t_max).then_some(far)
    }

    /// The unit outward normal at a point on the surface.
    pub fn normal_at(&self, point: Vec3) -> Vec3 {
        (point - self.center) / self.radius
    }
}

/// An infinite plane through `point` with unit `normal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub point: Vec3,
    /// Unit length (the scene loader normalises it); its side is the plane's "outside".
    pub normal: Vec3,
    pub material: MaterialId,
}

impl Plane {
    /// The intersection with `t_min < t < t_max`, if any. A ray parallel to the plane misses.
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<f32> {
        let denominator = ray.dir.dot(self.normal);
        if denominator == 0.0 {
            return None;
        }
        let t = (self.point - ray.origin).dot(self.normal) / denominator;
        (t > t_min && t < t_max).then_some(t)
    }

    /// `point` relative to the anchor, with the component along the normal removed.
    pub fn local(&self, point: Vec3) -> Vec3 {
        let q = point - self.point;
        q - self.normal * q.dot(self.normal)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sphere() -> Sphere {
        Sphere {
            center: Vec3::new(0.0, 0.0, -5.0),
            radius: 1.0,
            material: MaterialId(0),
        }
    }

    #[test]
    fn sphere_nearest_hit_from_outside_and_far_hit_from_inside() {
        let s = sphere();
        let outside = Ray::camera(Vec3::ZERO, -Vec3::Z);
        assert_eq!(s.intersect(&outside, 0.0, f32::INFINITY), Some(4.0));
        let inside = Ray::camera(s.center, -Vec3::Z);
        assert_eq!(s.intersect(&inside, 0.0, f32::INFINITY), Some(1.0));
        assert_eq!(s.intersect(&outside, 0.0, 3.9), None);
        let miss = Ray::camera(Vec3::ZERO, Vec3::Y);
        assert_eq!(s.intersect(&miss, 0.0, f32::INFINITY), None);
    }

    #[test]
    fn sphere_normal_points_out() {
        let s = sphere();
        assert_eq!(s.normal_at(Vec3::new(0.0, 0.0, -4.0)), Vec3::Z);
    }

    #[test]
    fn plane_hits_from_both_sides_and_misses_when_parallel() {
        let p = Plane {
            point: Vec3::ZERO,
            normal: Vec3::Y,
            material: MaterialId(0),
        };
        let down = Ray::camera(Vec3::new(0.0, 2.0, 0.0), -Vec3::Y);
        assert_eq!(p.intersect(&down, 0.0, f32::INFINITY), Some(2.0));
        let up = Ray::camera(Vec3::new(0.0, -3.0, 0.0), Vec3::Y);
        assert_eq!(p.intersect(&up, 0.0, f32::INFINITY), Some(3.0));
        let parallel = Ray::camera(Vec3::new(0.0, 1.0, 0.0), Vec3::X);
        assert_eq!(p.intersect(&parallel, 0.0, f32::INFINITY), None);
        let away = Ray::camera(Vec3::new(0.0, 1.0, 0.0), Vec3::Y);
        assert_eq!(p.intersect(&away, 0.0, f32::INFINITY), None);
    }

    #[test]
    fn facing_normal_faces_the_ray() {
        let hit = Hit {
            t: 1.0,
            point: Vec3::ZERO,
            normal: Vec3::Y,
            local: Vec3::ZERO,
            object: ObjectId::Plane(0),
            material: MaterialId(0),
        };
        assert!(hit.front_face(-Vec3::Y));
        assert_eq!(hit.facing_normal(-Vec3::Y), Vec3::Y);
        assert!(!hit.front_face(Vec3::Y));
        assert_eq!(hit.facing_normal(Vec3::Y), -Vec3::Y);
    }
}
