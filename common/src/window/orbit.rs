//! The camera moved from the window: orbited around the point it looks at, and moved toward
//! or away from it, always counted from the scene's own camera so that Home goes back exactly.

use glam::{Quat, Vec3};

use crate::camera::CameraSpec;
use crate::scene_file::MAX_LENGTH;

/// Degrees an arrow key turns the camera.
pub const STEP_DEGREES: f32 = 10.0;
/// Degrees a pixel of mouse drag turns the camera.
pub const DRAG_DEGREES: f32 = 0.25;
/// The distance to the target is multiplied by this for each step in (PageUp, scroll up).
pub const ZOOM_STEP: f32 = 0.8;
/// Steps in and out allowed: in to about 1 % of the scene's distance, out to about 9 times it.
pub const ZOOM_STEPS: (i32, i32) = (-10, 20);
/// Closest the camera comes to straight above or below its target, in degrees: at the pole
/// "up" would be along the view and the picture would spin.
const POLE_MARGIN: f32 = 5.0;

/// What the window says when a turn or a zoom would take the camera where no scene file could
/// put it (and the picture would be NaN).
pub const HELD: &str = "the camera stops here: further would take it past the coordinates a \
                        scene file may hold (within +-1e18)";

/// True when a scene file could hold `camera`: its position three finite numbers within
/// ±[`MAX_LENGTH`], apart from the point it looks at and not looking along `up` once in `f32`
/// (what the scene loader checks, so that the renderer never meets a camera it would not).
pub fn fits_a_scene_file(camera: &CameraSpec) -> bool {
    let within = camera
        .position
        .to_array()
        .iter()
        .all(|c| f64::from(c.abs()) <= MAX_LENGTH);
    let forward = (camera.look_at - camera.position).normalize_or_zero();
    within && forward != Vec3::ZERO && forward.cross(camera.up).length() >= 1.0e-4
}

/// How far the camera has been moved from the scene's.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Orbit {
    /// Degrees around the scene's up axis (positive: the camera moves right).
    pub yaw: f32,
    /// Degrees up over the target (positive: the camera rises).
    pub pitch: f32,
    /// Zoom steps of [`ZOOM_STEP`] (positive: closer).
    pub zoom: i32,
}

impl Orbit {
    /// True when the camera is the scene's own.
    pub fn is_home(&self) -> bool {
        *self == Orbit::default()
    }

    /// Turns by `yaw` and `pitch` degrees; the pitch stops short of either pole of `scene`'s
    /// camera. A turn that would take the camera where no scene file could put it
    /// ([`fits_a_scene_file`]) is not made, and `false` says so.
    #[must_use]
    pub fn turn(&mut self, yaw: f32, pitch: f32, scene: &CameraSpec) -> bool {
        let before = *self;
        self.turn_freely(yaw, pitch, scene);
        self.kept_within(before, scene)
    }

    /// Zooms `steps` in (negative: out), within [`ZOOM_STEPS`]; a step that would take the
    /// camera where no scene file could put it is not made, and `false` says so.
    #[must_use]
    pub fn zoom_by(&mut self, steps: i32, scene: &CameraSpec) -> bool {
        let before = *self;
        self.zoom = (self.zoom + steps).clamp(ZOOM_STEPS.0, ZOOM_STEPS.1);
        self.kept_within(before, scene)
    }

    /// Goes back to `before` if the camera has left what a scene file may hold: `false` then.
    fn kept_within(&mut self, before: Orbit, scene: &CameraSpec) -> bool {
        let fits = fits_a_scene_file(&self.apply(scene));
        if !fits {
            *self = before;
        }
        fits
    }

    fn turn_freely(&mut self, yaw: f32, pitch: f32, scene: &CameraSpec) {
        self.yaw = (self.yaw + yaw) % 360.0;
        let offset = scene.position - scene.look_at;
        let polar = offset.angle_between(scene.up).to_degrees();
        // Rising by `pitch` brings the polar angle down by as much.
        let lowest = polar - (180.0 - POLE_MARGIN);
        let highest = polar - POLE_MARGIN;
        self.pitch = (self.pitch + pitch).clamp(lowest.min(0.0), highest.max(0.0));
    }

    /// `scene`'s camera moved by this orbit: the same target, up and field of view.
    pub fn apply(&self, scene: &CameraSpec) -> CameraSpec {
        if self.is_home() {
            return *scene;
        }
        let up = scene.up.normalize_or(Vec3::Y);
        let offset = scene.position - scene.look_at;
        let around = Quat::from_axis_angle(up, self.yaw.to_radians());
        let turned = around * offset;
        let right = turned.cross(up).normalize_or(Vec3::X);
        // Rising: the offset turns toward `up`, about the axis to the camera's right.
        let rise = Quat::from_axis_angle(right, self.pitch.to_radians());
        let moved = rise * turned * ZOOM_STEP.powi(self.zoom);
        CameraSpec {
            position: scene.look_at + moved,
            ..*scene
        }
    }

    /// "camera turned 10 deg, raised -5 deg, 2 steps closer", for the heads-up line.
    pub fn describe(&self) -> Option<String> {
        (!self.is_home()).then(|| {
            format!(
                "camera turned {:.0} deg, raised {:.0} deg, zoom {:+}",
                self.yaw, self.pitch, self.zoom
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene_camera() -> CameraSpec {
        CameraSpec {
            position: Vec3::new(0.0, 0.0, 10.0),
            look_at: Vec3::ZERO,
            up: Vec3::Y,
            vfov: 40.0,
        }
    }

    fn near(a: Vec3, b: Vec3) -> bool {
        (a - b).length() < 1e-4
    }

    #[test]
    fn home_is_the_scene_camera_exactly() {
        let scene = scene_camera();
        assert_eq!(Orbit::default().apply(&scene), scene);
        assert_eq!(Orbit::default().describe(), None);
    }

    #[test]
    fn turning_goes_round_the_target_at_the_same_distance() {
        let scene = scene_camera();
        let mut orbit = Orbit::default();
        assert!(orbit.turn(90.0, 0.0, &scene));
        let moved = orbit.apply(&scene);
        assert!(near(moved.position, Vec3::new(10.0, 0.0, 0.0)), "{moved:?}");
        assert_eq!(
            (moved.look_at, moved.up, moved.vfov),
            (scene.look_at, scene.up, scene.vfov)
        );
        let mut orbit = Orbit::default();
        assert!(orbit.turn(0.0, 30.0, &scene));
        let risen = orbit.apply(&scene).position;
        assert!((risen.length() - 10.0).abs() < 1e-4);
        assert!(
            near(risen, Vec3::new(0.0, 5.0, 10.0 * 0.866_025_4)),
            "{risen}"
        );
    }

    #[test]
    fn rising_stops_short_of_the_poles() {
        let scene = scene_camera();
        let mut orbit = Orbit::default();
        assert!(orbit.turn(0.0, 200.0, &scene));
        assert_eq!(orbit.pitch, 85.0);
        assert!(orbit.turn(0.0, -400.0, &scene));
        assert_eq!(orbit.pitch, -85.0);
    }

    #[test]
    fn the_poles_are_those_of_the_target_and_a_full_turn_comes_home() {
        // Looking down at 45 degrees onto a target off the origin: 40 degrees more rise
        // reaches the margin above the pole.
        let above = CameraSpec {
            position: Vec3::new(0.0, 0.0, 10.0),
            look_at: Vec3::new(0.0, -10.0, 0.0),
            up: Vec3::Y,
            vfov: 40.0,
        };
        let mut orbit = Orbit::default();
        assert!(orbit.turn(0.0, 200.0, &above));
        assert!((orbit.pitch - 40.0).abs() < 1e-3, "{}", orbit.pitch);
        let mut round = Orbit::default();
        assert!(round.turn(-STEP_DEGREES, 0.0, &above));
        assert_eq!(round.yaw, -STEP_DEGREES, "a left turn is negative");
        // Back by one step, then once right round: home, not 360 degrees away.
        for _ in 0..37 {
            assert!(round.turn(STEP_DEGREES, 0.0, &above));
        }
        assert_eq!(round.yaw, 0.0, "turns are kept within one");
        assert!(round.is_home());
        // Half way round, the camera is on the far side of the target, as far from it.
        let mut half = Orbit::default();
        assert!(half.turn(180.0, 0.0, &above));
        let moved = half.apply(&above);
        assert!(
            near(moved.position, Vec3::new(0.0, 0.0, -10.0)),
            "{}",
            moved.position
        );
        assert_eq!(moved.look_at, above.look_at);
    }

    #[test]
    fn zooming_moves_along_the_view_within_bounds() {
        let scene = scene_camera();
        let mut orbit = Orbit::default();
        assert!(orbit.zoom_by(2, &scene));
        assert!(near(orbit.apply(&scene).position, Vec3::new(0.0, 0.0, 6.4)));
        assert!(orbit.zoom_by(100, &scene));
        assert_eq!(orbit.zoom, ZOOM_STEPS.1);
        assert!(orbit.zoom_by(-200, &scene));
        assert_eq!(orbit.zoom, ZOOM_STEPS.0);
        assert_eq!(
            orbit.describe().as_deref(),
            Some("camera turned 0 deg, raised 0 deg, zoom -10")
        );
    }

    /// A camera a scene file may hold, 1e17 beyond a target at 4e17: ten steps out would put
    /// it at 1.3e18. The step that would cross ±1e18 is not made and says so; the camera stays
    /// where it was, a camera a scene file may hold, and steps back in still work.
    #[test]
    fn zooming_and_turning_stop_inside_what_a_scene_file_may_hold() {
        let far = CameraSpec {
            position: Vec3::new(0.0, 0.0, 5.0e17),
            look_at: Vec3::new(0.0, 0.0, 4.0e17),
            up: Vec3::Y,
            vfov: 40.0,
        };
        assert!(fits_a_scene_file(&far));
        let mut orbit = Orbit::default();
        let mut held = 0;
        for _ in 0..ZOOM_STEPS.0.abs() {
            if !orbit.zoom_by(-1, &far) {
                held += 1;
            }
            let camera = orbit.apply(&far);
            assert!(fits_a_scene_file(&camera), "{camera:?}");
        }
        // 1e17 * 1.25^k + 4e17 <= 1e18 up to k = 8 (5.96e17); the 9th and 10th are held.
        assert_eq!((orbit.zoom, held), (-8, 2));
        assert!(orbit.zoom_by(1, &far), "back in");
        assert_eq!(orbit.zoom, -7);
        // Half way round from a target at 9.5e17, the camera would be at 1.05e18.
        let edge = CameraSpec {
            look_at: Vec3::new(0.0, 0.0, 9.5e17),
            position: Vec3::new(0.0, 0.0, 8.5e17),
            ..far
        };
        let mut orbit = Orbit::default();
        assert!(!orbit.turn(180.0, 0.0, &edge));
        assert!(orbit.is_home(), "not turned");
        assert!(orbit.turn(10.0, 0.0, &edge), "a small turn stays inside");
        // What the scene loader refuses, this refuses too.
        let outside = CameraSpec {
            position: Vec3::new(0.0, 0.0, 1.1e18),
            ..far
        };
        assert!(!fits_a_scene_file(&outside));
        let along_up = CameraSpec {
            look_at: Vec3::new(0.0, 1.0, 0.0),
            position: Vec3::ZERO,
            ..far
        };
        assert!(!fits_a_scene_file(&along_up));
        let same = CameraSpec {
            look_at: Vec3::ZERO,
            position: Vec3::ZERO,
            ..far
        };
        assert!(!fits_a_scene_file(&same));
        // Away from the origin too: what counts is the view, look_at less position.
        let same_away = CameraSpec {
            look_at: Vec3::splat(3.0),
            position: Vec3::splat(3.0),
            ..far
        };
        assert!(!fits_a_scene_file(&same_away));
        let along_up_away = CameraSpec {
            look_at: Vec3::new(1.0, 5.0, 0.0),
            position: Vec3::new(1.0, 0.0, 0.0),
            ..far
        };
        assert!(!fits_a_scene_file(&along_up_away));
    }
}
