//! What the window does with the mouse: a click says the pixel's value and why it has it (its
//! ray tree), a drag moves the split view's divider or orbits the camera, the wheel zooms.
//! [`super::pointer`] tells a click from a drag.

use minifb::{MouseButton, MouseMode};

use super::compare::{Source, View};
use super::pointer::Gesture;
use super::pointer::cursor_words;
use super::{Class, DRAG_DEGREES, Pass, Pressed, Setup, pixel_report};
use crate::explain::CannotExplain;
use crate::lesson::Lesson;
use crate::scene::Scene;

/// The most rays of a tree a click explains: a tenth of what `--explain` takes, so that a click
/// answers at once. The recording stops there, so a larger tree is refused as quickly.
const CLICK_RAYS: usize = 2_000;

impl<L: Lesson> Class<'_, L> {
    /// Polls the mouse: a click tells its pixel, a drag moves the split view's divider or
    /// else orbits the camera, the wheel zooms.
    pub(super) fn mouse(&mut self, scene: &Scene) -> Pressed {
        // The window's point, as the picture's pixel: the picture may be scaled and moved
        // in a resized window.
        let position = self
            .window
            .get_mouse_pos(MouseMode::Discard)
            .and_then(|point| self.layout.to_picture(point));
        let cursor = position.map(|(x, y)| (x as u32, y as u32));
        let moved = cursor != self.screen.cursor;
        self.screen.cursor = cursor;
        let down = self.window.get_mouse_down(MouseButton::Left);
        let gesture = self.pointer.update(position, down);
        let last_drag = self.last_drag.take();
        let mut pressed = match gesture {
            Gesture::Click(x, y) => {
                self.on_click(x, y, scene);
                Pressed::Redraw
            }
            Gesture::Drag(x, _) if self.ab.view == View::Split => {
                self.ab.set_divider(x, self.settings.width);
                self.screen.picture = None;
                Pressed::Redraw
            }
            Gesture::Drag(x, y) => {
                self.last_drag = Some((x, y));
                // Only a move turns the camera. (With the guard always true, a drag held still
                // would start the same view's render again every frame: wasted work, the same
                // pictures, which no test of results can see.)
                match last_drag {
                    Some((x0, y0)) if (x, y) != (x0, y0) => {
                        let (yaw, pitch) = ((x0 - x) * DRAG_DEGREES, (y - y0) * DRAG_DEGREES);
                        self.held(|o, c| o.turn(yaw, pitch, c));
                        self.camera_moved();
                        Pressed::Switch
                    }
                    _ => Pressed::Nothing,
                }
            }
            // The strip tells the pixel under the cursor, and the magnifier follows it.
            Gesture::None if moved => Pressed::Redraw,
            Gesture::None => Pressed::Nothing,
        };
        if let Some((_, wheel)) = self.window.get_scroll_wheel()
            && wheel != 0.0
        {
            // (`>=` for `>` would be the same: the wheel is not 0 here.)
            self.held(|o, c| o.zoom_by(if wheel > 0.0 { 1 } else { -1 }, c));
            self.camera_moved();
            pressed = Pressed::Switch;
        }
        pressed
    }

    /// A left click on pixel `(x, y)` that was not a drag: says the pixel's exact linear
    /// radiance in the frame shown there (what an HDR viewer shows under the cursor), then
    /// why it has it: its ray tree, as `--explain X,Y` prints it (A's and B's on the
    /// heat-map), on stderr and, its first lines, over the picture. The one place a click on
    /// the picture is handled.
    fn on_click(&mut self, x: u32, y: u32, scene: &Scene) {
        let Some((frame, setup, pass)) = self.shown() else {
            return;
        };
        let a_label = self.a_setup.as_ref().map(|a| a.label(Pass::Full));
        let b_label = setup.label(pass);
        let Some(report) = pixel_report(
            &self.ab,
            a_label.as_deref().unwrap_or(""),
            frame,
            &b_label,
            x,
            y,
        ) else {
            return;
        };
        crate::note!("{}: {report}", L::NAME);
        let mut on_screen = vec![cursor_words(&self.ab, frame, x, y).unwrap_or_default()];
        let explained = match (self.ab.source_at(frame, x), &self.a_setup) {
            (Source::A, Some(a)) => vec![("A", a)],
            (Source::Both, Some(a)) => vec![("A", a), ("B", setup)],
            _ => vec![("B", setup)],
        };
        for (name, setup) in explained {
            on_screen.extend(self.explain(name, setup, scene, x, y));
        }
        self.screen.inspected = Some(on_screen);
    }

    /// The ray tree of pixel `(x, y)` as `setup` renders it, on stderr; returns the lines to
    /// show on screen. A tree too large to measure within a frame or so is left to
    /// `--explain`, so that a click never freezes the window.
    fn explain(&self, name: &str, setup: &Setup<L>, scene: &Scene, x: u32, y: u32) -> Vec<String> {
        let scene = setup.scene(scene);
        let label = setup.label(Pass::Full);
        let pixel = (x, y);
        match crate::explain::explain_within(
            &setup.switches,
            &scene,
            self.settings,
            pixel,
            (CLICK_RAYS, self.max_rays),
        ) {
            Ok(why) => {
                crate::note!("{}: why {name} [{label}] has it:", L::NAME);
                let tree = why.to_string();
                let mut shown = vec![format!("why {name} has it:")];
                for line in tree.lines() {
                    crate::note!("  {line}");
                    shown.push(format!("  {line}"));
                }
                shown
            }
            Err(err) => {
                let why = format!(
                    "{name} [{label}]: {err} (a click measures up to {CLICK_RAYS}; \
                     --explain {x},{y} up to {})",
                    crate::explain::MAX_QUERIES
                );
                crate::note!("{}: {why}", L::NAME);
                let shown = match err {
                    CannotExplain::TooManyRays { most, .. } => format!(
                        "{name}: the pixel's tree is too large to explain here \
                         (more than {most} rays)"
                    ),
                    err => format!("{name}: {err}"),
                };
                vec![shown]
            }
        }
    }
}
