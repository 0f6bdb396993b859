//! The lesson window: shows the render, redraws when a switch's key is pressed.
//!
//! Beyond the lesson's own keys, every window has the [`COMMON_KEYS`]: the acne highlight,
//! saving, A/B comparison ([`compare`]), exposure, and help; a heads-up strip under the
//! picture and the title say what is shown ([`hud`]). A render that takes longer than a
//! frame is previewed coarse first and refined, and a key pressed meanwhile drops it for the
//! new one ([`progressive`]). A click on the picture tells the pixel's linear radiance
//! ([`pointer`]).

mod compare;
pub mod hud;
mod job;
mod keys;
mod mouse;
pub mod orbit;
mod pointer;
mod progressive;

use std::borrow::Cow;
use std::path::Path;
use std::sync::atomic::Ordering;
use std::time::Instant;

use anyhow::{Result, anyhow};
use image::RgbImage;
use minifb::{Window, WindowOptions};

use crate::camera::CameraSpec;
use crate::image_io::write_png;
use crate::lesson::{Lesson, display_path};
use crate::render::{Frame, RenderSettings, Renderer};
use crate::scene::Scene;
use crate::switch::Key;
use compare::Ab;
use hud::Hud;
use job::Job;
use keys::{CAMERA_KEYS, KeyPresses, TITLE_KEYS};
pub use keys::{COMMON_KEYS, MAX_STOPS, help_lines};
use orbit::{DRAG_DEGREES, Orbit, STEP_DEGREES};
use pointer::{Pointer, pixel_report};
use progressive::{Pass, Update};

/// Shows `lesson` in a window until it is closed, and returns the last frame and the switches
/// it was rendered with. Returns `Ok(None)` when there is no display to open a window on.
///
/// Frames render on a worker thread while the window keeps answering. A render longer than
/// a frame shows previews first ([`progressive`]); a switch's key pressed during a render
/// gives that render up and starts the new one. A render estimated past `max_rays` is not
/// started: the window keeps the frame it shows, and its title and stderr say why (a key
/// that steps back renders again). The frame returned is the last full render, or when the
/// window closed before one finished, the last preview shown.
pub fn run<L: Lesson>(
    lesson: L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    show_acne: bool,
    max_rays: f64,
    save_path: &Path,
) -> Result<Option<(Frame, L)>> {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|var| std::env::var_os(var).is_some_and(|v| !v.is_empty()));
    if !has_display {
        crate::note!("{}: no display, so no window; rendering to a file", L::NAME);
        return Ok(None);
    }
    let asked = Instant::now();
    std::thread::scope(|scope| {
        // The first render starts before the window opens, which can take tens of
        // milliseconds: its first pass is then ready about when the window is.
        let first = Setup {
            switches: lesson.clone(),
            orbit: Orbit::default(),
        };
        let job = Job::start(scope, first, scene, settings, renderer, max_rays);
        // The heads-up strip is under the picture, so the picture keeps every pixel of the
        // frame.
        let (width, height) = (settings.width as usize, settings.height as usize);
        let window_height = height + hud::strip_height(settings.width) as usize;
        let window = match Window::new(L::NAME, width, window_height, WindowOptions::default()) {
            Ok(window) => window,
            Err(err) => {
                crate::note!(
                    "{}: cannot open a window ({err}); rendering to a file",
                    L::NAME
                );
                // Without this the scope would wait for the whole render: the same result,
                // only later (so a mutant deleting it is caught by no test of results).
                job.give_up()?;
                return Ok(None);
            }
        };
        let mut class = Class {
            window,
            presses: KeyPresses::default(),
            lesson,
            settings,
            show_acne,
            exposure: 0,
            ab: Ab::new(settings.width),
            pointer: Pointer::default(),
            full: None,
            preview: None,
            orbit: Orbit::default(),
            scene_camera: scene.camera,
            last_drag: None,
            refused: None,
            a_setup: None,
            save_path,
            waiting_since: Some(asked),
        };
        class.window.set_target_fps(60);
        class
            .window
            .set_input_callback(Box::new(class.presses.clone()));
        class.run(scope, job, scene, renderer, max_rays)
    })
}

/// A window and everything it shows.
struct Class<'a, L> {
    window: Window,
    presses: KeyPresses,
    /// The switches as they are now (the next render's).
    lesson: L,
    settings: RenderSettings,
    show_acne: bool,
    /// Exposure in stops, within ±[`MAX_STOPS`].
    exposure: i32,
    ab: Ab,
    pointer: Pointer,
    /// The last full render and its switches.
    full: Option<(Frame, Setup<L>)>,
    /// A preview shown over it, of a render still running, and its switches.
    preview: Option<(Frame, Setup<L>, Pass)>,
    /// The camera as moved from the scene's (the next render's).
    orbit: Orbit,
    /// The scene's own camera, which the orbit is counted from.
    scene_camera: CameraSpec,
    /// Where the last frame of a mouse drag that orbits was.
    last_drag: Option<(f32, f32)>,
    /// Why the last render was not started, while its switches are still the latest.
    refused: Option<String>,
    /// What the frozen A was rendered with, for a click on A to explain.
    a_setup: Option<Setup<L>>,
    save_path: &'a Path,
    /// When the window was asked for, until its first picture is on screen.
    waiting_since: Option<Instant>,
}

impl<'a, L: Lesson> Class<'a, L> {
    fn run<'scope>(
        &mut self,
        scope: &'scope std::thread::Scope<'scope, '_>,
        first: Job<'scope, L>,
        scene: &'scope Scene,
        renderer: &'scope Renderer,
        max_rays: f64,
    ) -> Result<Option<(Frame, L)>> {
        let settings = self.settings;
        let start = |setup| Job::start(scope, setup, scene, settings, renderer, max_rays);
        let mut job = Some(first);
        // The switches changed since the running job started.
        let mut stale = false;
        let mut buffer = Vec::new();
        let mut redraw = true;
        loop {
            // Closed by the window manager; Esc arrives as a press, below.
            let mut quit = !self.window.is_open();
            for (key, shift) in self.presses.take() {
                match self.press(key, shift) {
                    Pressed::Quit => quit = true,
                    Pressed::Switch => stale = true,
                    Pressed::Redraw => redraw = true,
                    Pressed::Nothing => {}
                }
            }
            match self.mouse(scene) {
                Pressed::Switch => stale = true,
                Pressed::Redraw => redraw = true,
                Pressed::Quit | Pressed::Nothing => {}
            }
            if quit {
                break;
            }
            let mut full_arrived = false;
            if let Some(running) = &job {
                if stale {
                    // Pointless now: given up within a row, and the new render starts.
                    running.cancel.store(true, Ordering::Relaxed);
                }
                for update in running.updates.try_iter() {
                    // A given-up render's last pass may still come: it is for no one.
                    if !running.cancel.load(Ordering::Relaxed) {
                        full_arrived |= self.take(update, &running.setup);
                        redraw = true;
                    }
                }
            }
            if let Some(done) = job.take_if(|job| job.thread.is_finished()) {
                done.thread
                    .join()
                    .map_err(|_| anyhow!("the render thread failed"))?;
                redraw = true;
            }
            if job.is_none() && stale {
                job = Some(start(self.setup()));
                stale = false;
                redraw = true;
            }
            if redraw {
                buffer = self.draw(job.is_some());
                redraw = false;
            }
            let window_height = buffer.len() / self.settings.width as usize;
            self.window
                .update_with_buffer(&buffer, self.settings.width as usize, window_height)
                .map_err(|err| anyhow!("cannot draw in the window: {err}"))?;
            if self.full.is_some() || self.preview.is_some() {
                self.log_first_picture();
            }
            if full_arrived && let Some((frame, setup)) = &self.full {
                // Said once the frame is on screen, so a reader of the log can rely on it.
                log_frame::<L>(&setup.label(Pass::Full), frame);
            }
        }
        if let Some(job) = job {
            // Closed before anything was shown: the first pass is the frame (it is quick,
            // its pass within a frame or so); any render still running is given up.
            if self.full.is_none()
                && self.preview.is_none()
                && let Ok(update) = job.updates.recv()
            {
                self.take(update, &job.setup);
            }
            job.give_up()?;
        }
        let last = self
            .full
            .take()
            .or_else(|| self.preview.take().map(|(frame, setup, _)| (frame, setup)));
        Ok(last.map(|(frame, setup)| (frame, setup.switches)))
    }

    /// Says, once, how long the first picture (a preview or the frame) took to appear after
    /// the window was asked for: what a student waits for after the scene has loaded.
    fn log_first_picture(&mut self) {
        if let Some(asked) = self.waiting_since.take() {
            crate::note!(
                "{}: first picture on screen {:.0} ms after the window was asked for",
                L::NAME,
                asked.elapsed().as_secs_f64() * 1e3
            );
        }
    }

    /// The switches and camera as they are now: the next render's.
    fn setup(&self) -> Setup<L> {
        Setup {
            switches: self.lesson.clone(),
            orbit: self.orbit,
        }
    }

    /// Takes a pass of the render of `setup`; true when it is the full render.
    fn take(&mut self, update: Update, setup: &Setup<L>) -> bool {
        match update {
            Update::Frame {
                frame,
                pass: Pass::Full,
            } => {
                self.full = Some((*frame, setup.clone()));
                self.preview = None;
                self.refused = None;
                true
            }
            Update::Frame { frame, pass } => {
                self.preview = Some((*frame, setup.clone(), pass));
                self.refused = None;
                false
            }
            Update::Refused(too_costly) => {
                let why = format!("[{}] not rendered: {too_costly}", setup.label(Pass::Full));
                crate::note!("{}: {why}", L::NAME);
                self.refused = Some(why);
                false
            }
        }
    }

    /// Acts on a key press.
    fn press(&mut self, key: Key, shift: bool) -> Pressed {
        let step = (self.settings.width / 32).max(1) as i64;
        match key {
            Key::Escape => return Pressed::Quit,
            Key::A => self.show_acne = !self.show_acne,
            Key::P => self.save(),
            Key::Space => {
                let label = self.shown().map(|(_, setup, pass)| setup.label(pass));
                let frame = self.shown().map(|(frame, _, _)| frame.clone());
                let setup = self.shown().map(|(_, setup, _)| setup.clone());
                self.ab
                    .freeze_or_release(frame.as_ref(), label.as_deref().unwrap_or(""));
                self.a_setup = setup.filter(|_| self.ab.a.is_some());
            }
            Key::Tab => self.needs_a(|ab| ab.flip()),
            Key::V => self.needs_a(|ab| ab.toggle_split()),
            Key::M => self.needs_a(|ab| ab.toggle_heat()),
            Key::Comma => self.ab.move_divider(-step, self.settings.width),
            Key::Period => self.ab.move_divider(step, self.settings.width),
            Key::Minus => self.exposure = (self.exposure - 1).max(-MAX_STOPS),
            Key::Equal => self.exposure = (self.exposure + 1).min(MAX_STOPS),
            Key::Left => self.orbit.turn(-STEP_DEGREES, 0.0, &self.scene_camera),
            Key::Right => self.orbit.turn(STEP_DEGREES, 0.0, &self.scene_camera),
            Key::Up => self.orbit.turn(0.0, STEP_DEGREES, &self.scene_camera),
            Key::Down => self.orbit.turn(0.0, -STEP_DEGREES, &self.scene_camera),
            Key::PageUp => self.orbit.zoom_by(1),
            Key::PageDown => self.orbit.zoom_by(-1),
            Key::Home => self.orbit = Orbit::default(),
            Key::H => {
                for line in help_lines::<L>() {
                    crate::note!("{line}");
                }
                return Pressed::Nothing;
            }
            key => {
                return if self.lesson.press(key, shift) {
                    Pressed::Switch
                } else {
                    Pressed::Nothing
                };
            }
        }
        if CAMERA_KEYS.contains(&key) {
            return Pressed::Switch;
        }
        Pressed::Redraw
    }

    /// An A/B view key: says so when there is no A to compare with.
    fn needs_a(&mut self, change: impl FnOnce(&mut Ab) -> bool) {
        if !change(&mut self.ab) {
            crate::note!(
                "{}: no A to compare with yet: Space freezes the frame shown",
                L::NAME
            );
        }
    }

    /// The frame shown as B: the preview of a render running, else the last full render.
    fn shown(&self) -> Option<(&Frame, &Setup<L>, Pass)> {
        match (&self.preview, &self.full) {
            (Some((frame, setup, pass)), _) => Some((frame, setup, *pass)),
            (None, Some((frame, setup))) => Some((frame, setup, Pass::Full)),
            (None, None) => None,
        }
    }

    /// The picture as shown now, without the heads-up strip, and what the A/B view shows.
    fn picture(&self) -> Option<(RgbImage, String)> {
        let (frame, setup, pass) = self.shown()?;
        let composed = self
            .ab
            .compose(frame, &setup.label(pass), self.exposure, self.show_acne);
        Some((composed.image, composed.status))
    }

    /// The window's pixels (picture and heads-up strip, as minifb's 0RGB); sets the title.
    fn draw(&mut self, rendering: bool) -> Vec<u32> {
        let (width, height) = (self.settings.width, self.settings.height);
        let (picture, status) = self
            .picture()
            .unwrap_or_else(|| (RgbImage::new(width, height), "A/B: no frame yet".into()));
        let shown = self.shown();
        let hud = Hud {
            switches: self.lesson.describe(),
            show_acne: self.show_acne,
            rendering,
            cost: shown.map(|(frame, _, _)| (frame.seconds, frame.mrays_per_second())),
            preview: shown.and_then(|(_, _, pass)| pass.describe()),
            camera: self.orbit.describe(),
            exposure: self.exposure,
            ab: status,
        };
        let lines = hud.lines();
        let strip = hud::draw(width, &lines);
        let mut text = title::<L>(&lines);
        if let Some(why) = self.refused.as_ref().filter(|_| !rendering) {
            text = format!("{} | {why}", L::NAME);
        }
        self.window.set_title(&text);
        picture
            .pixels()
            .chain(strip.pixels())
            .map(|p| u32::from_be_bytes([0, p.0[0], p.0[1], p.0[2]]))
            .collect()
    }

    /// `P`: writes the picture as shown (exposure, acne and A/B view included) to a PNG, the
    /// `--out` default (a window opens only without `--out`). A failure is reported and the
    /// class goes on.
    fn save(&self) {
        let path = self.save_path;
        let Some((picture, _)) = self.picture() else {
            crate::note!(
                "{}: nothing to save yet, the first frame is still rendering",
                L::NAME
            );
            return;
        };
        match write_png(&picture, path) {
            Ok(()) => crate::note!("{}: wrote {}", L::NAME, display_path(path)),
            Err(err) => crate::note!("{}: error: {err:#}", L::NAME),
        }
    }
}

/// What a key press asks of the loop.
enum Pressed {
    Quit,
    /// A switch changed: render again.
    Switch,
    /// The picture or its words changed: draw again.
    Redraw,
    Nothing,
}

/// What a render is of: the switches and the camera.
#[derive(Clone)]
struct Setup<L> {
    switches: L,
    orbit: Orbit,
}

impl<L: Lesson> Setup<L> {
    /// `scene` as this setup renders it: a copy with the camera moved when the orbit has
    /// moved it (the environment map is shared), otherwise `scene` itself.
    fn scene<'s>(&self, scene: &'s Scene) -> Cow<'s, Scene> {
        match self.orbit.is_home() {
            true => Cow::Borrowed(scene),
            false => Cow::Owned(Scene {
                camera: self.orbit.apply(&scene.camera),
                ..scene.clone()
            }),
        }
    }

    /// The switches (and a moved camera) as a frame's A/B label, click reports and log line
    /// say them, a preview marked so.
    fn label(&self, pass: Pass) -> String {
        let mut label = self.switches.describe();
        if let Some(camera) = self.orbit.describe() {
            label = format!("{label}; {camera}");
        }
        match pass.describe() {
            Some(preview) => format!("{label} ({preview})"),
            None => label,
        }
    }
}

/// One line a full frame on stderr, once it is on screen (an instructor's log; tests read
/// it). Previews are not logged: each render is said once, when done.
fn log_frame<L: Lesson>(label: &str, frame: &Frame) {
    crate::note!(
        "{}: [{}] rendered {}x{} in {:.3} s ({:.1} Mrays/s), {} acne pixels",
        L::NAME,
        label,
        frame.width,
        frame.height,
        frame.seconds,
        frame.mrays_per_second(),
        frame.acne_pixels()
    );
}

/// The title: the lesson, the heads-up lines, and the keys.
fn title<L: Lesson>(lines: &[String; 2]) -> String {
    let keys: Vec<String> = L::keys()
        .iter()
        .map(|binding| format!("{} {}", binding.label, binding.action))
        .collect();
    format!(
        "{} {} | {} | keys: {} | {TITLE_KEYS}",
        L::NAME,
        lines[0],
        lines[1],
        keys.join(" | ")
    )
}
