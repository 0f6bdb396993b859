//! A pinhole camera.

use glam::Vec3;

use crate::ray::Ray;

/// Where the camera is and what it sees, as written in a scene file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraSpec {
    pub position: Vec3,
    pub look_at: Vec3,
    /// Roughly "up" in the picture; need not be perpendicular to the view direction.
    pub up: Vec3,
    /// Vertical field of view in degrees, in (0, 180).
    pub vfov: f32,
}

/// A pinhole camera set up for one image size.
#[derive(Clone, Copy, Debug)]
pub struct Camera {
    origin: Vec3,
    /// The image plane's top-left corner, one unit in front of the pinhole.
    top_left: Vec3,
    /// Spans of the whole image plane, left to right and top to bottom.
    across: Vec3,
    down: Vec3,
}

impl Camera {
    /// Sets `spec` up for a `width × height` image (square pixels).
    pub fn new(spec: &CameraSpec, width: u32, height: u32) -> Self {
        let aspect = width as f32 / height as f32;
        let half_height = (spec.vfov.to_radians() * 0.5).tan();
        let half_width = aspect * half_height;
        let forward = (spec.look_at - spec.position).normalize();
        let right = forward.cross(spec.up).normalize();
        let true_up = right.cross(forward);
        Camera {
            origin: spec.position,
            top_left: forward - half_width * right + half_height * true_up,
            across: 2.0 * half_width * right,
            down: -2.0 * half_height * true_up,
        }
    }

    /// The ray through image position `(u, v)`: `u` from 0 (left edge) to 1 (right edge),
    /// `v` from 0 (top) to 1 (bottom). The direction is unit length.
    pub fn ray(&self, u: f32, v: f32) -> Ray {
        let dir = (self.top_left + u * self.across + v * self.down).normalize();
        Ray::camera(self.origin, dir)
    }

    /// Where `point` lies in the picture: `(u, v)` as [`Camera::ray`] takes them (outside 0 to
    /// 1 when out of the frame), and how much of the picture's width one unit of length at
    /// `point`'s distance spans. `None` for a point not in front of the camera.
    pub fn project(&self, point: Vec3) -> Option<(f32, f32, f32)> {
        let forward = self.top_left + 0.5 * (self.across + self.down);
        let to = point - self.origin;
        let depth = to.dot(forward);
        // (NaN too: a point at no distance is nowhere in the picture.)
        if depth.is_nan() || depth <= 0.0 {
            return None;
        }
        let on_plane = to / depth - forward;
        let u = 0.5 + on_plane.dot(self.across) / self.across.length_squared();
        let v = 0.5 + on_plane.dot(self.down) / self.down.length_squared();
        Some((u, v, 1.0 / (depth * self.across.length())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A point on the ray through `(u, v)` projects back to `(u, v)`; a point behind the
    /// camera to nothing; and a length across the view spans its share of the picture.
    #[test]
    fn a_point_projects_to_where_its_ray_passes() {
        let spec = CameraSpec {
            position: Vec3::new(1.0, 2.0, 3.0),
            look_at: Vec3::new(0.0, 1.0, -2.0),
            up: Vec3::Y,
            vfov: 50.0,
        };
        let camera = Camera::new(&spec, 320, 180);
        for (u, v) in [(0.5, 0.5), (0.1, 0.9), (0.75, 0.2)] {
            let ray = camera.ray(u, v);
            let (pu, pv, _) = camera.project(ray.origin + 7.0 * ray.dir).unwrap();
            assert!(
                (pu - u).abs() < 1e-5 && (pv - v).abs() < 1e-5,
                "{u},{v}: {pu},{pv}"
            );
        }
        let behind = spec.position - (spec.look_at - spec.position);
        assert_eq!(camera.project(behind), None);
        // 90° across at 2:1 on a 2-wide plane: at distance 1, one unit is half the width.
        let wide = CameraSpec {
            position: Vec3::ZERO,
            look_at: -Vec3::Z,
            up: Vec3::Y,
            vfov: 2.0 * 0.5f32.atan().to_degrees(),
        };
        let (_, _, scale) = Camera::new(&wide, 200, 100).project(-Vec3::Z).unwrap();
        assert!((scale - 0.5).abs() < 1e-6, "{scale}");
    }

    #[test]
    fn centre_ray_looks_at_the_target_and_corners_span_the_fov() {
        let spec = CameraSpec {
            position: Vec3::new(0.0, 1.0, 5.0),
            look_at: Vec3::new(0.0, 1.0, 0.0),
            up: Vec3::Y,
            vfov: 90.0,
        };
        let camera = Camera::new(&spec, 200, 100);
        let centre = camera.ray(0.5, 0.5);
        assert!((centre.dir - -Vec3::Z).length() < 1e-6);
        // 90° vertical: the top-centre ray is 45° up.
        let top = camera.ray(0.5, 0.0).dir;
        assert!((top.y - top.z.abs()).abs() < 1e-6 && top.y > 0.0);
        // 2:1 aspect: the right edge is at tan = 2.
        let right = camera.ray(1.0, 0.5).dir;
        assert!((right.x / right.z.abs() - 2.0).abs() < 1e-5);
    }
}
