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
}

#[cfg(test)]
mod tests {
    use super::*;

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
