//! The lesson window: shows the render, redraws when a switch's key is pressed.
//!
//! Beyond the lesson's own keys, every window has the [`COMMON_KEYS`]: the acne highlight,
//! saving, A/B comparison ([`compare`]), exposure, the magnifier, and help; a heads-up strip
//! under the picture and the title say what the picture shows ([`hud`]), with an A frozen
//! only what tells A from B ([`labels`]). Every word is sized for the back of a room and
//! grows with the window, which can be resized: the picture scales to fit ([`text`]). A render
//! that takes longer than a frame is previewed coarse first and refined, and a key pressed
//! meanwhile drops it for the new one ([`progressive`]). A click on the picture tells the
//! pixel's linear radiance and its ray tree, on screen and on stderr ([`pointer`]).

mod compare;
pub mod hud;
mod job;
mod keys;
pub mod labels;
pub mod magnifier;
mod mouse;
pub mod orbit;
mod pointer;
mod progressive;
mod screen;
pub mod text;

use std::borrow::Cow;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use anyhow::{Result, anyhow};
use minifb::{ScaleMode, Window, WindowOptions};

use crate::camera::CameraSpec;
use crate::image_io::write_png;
use crate::lesson::{Lesson, display_path};
use crate::render::{Frame, RenderSettings, Renderer};
use crate::scene::Scene;
use crate::switch::Key;
use compare::{Ab, View};
use job::Job;
use keys::{CAMERA_KEYS, KeyPresses};
pub use keys::{COMMON_KEYS, MAX_STOPS, help_lines};
use orbit::{DRAG_DEGREES, Orbit, STEP_DEGREES};
use pointer::{Pointer, pixel_report};
use progressive::{Pass, Update};
use text::Layout;

/// How the window is to be run, beside the lesson and its scene.
#[derive(Clone, Copy, Debug)]
pub struct Options<'a> {
    /// Acne in magenta from the start (`--show-acne`).
    pub show_acne: bool,
    /// A render estimated past this many rays is not started (`--max-rays`).
    pub max_rays: f64,
    /// Where P saves the picture shown with no A frozen (the `--out` default); with an A,
    /// beside it, named after the view ([`save_path_for`]).
    pub save_path: &'a Path,
    /// Every word's size as a multiple of the rule's ([`text::text_px`], `--ui-scale`).
    pub ui_scale: f32,
}

/// Shows `lesson` in a window until it is closed, and returns the last frame and the switches
/// it was rendered with. Returns `Ok(None)` when there is no display to open a window on.
///
/// Frames render on a worker thread while the window keeps answering. A render longer than
/// a frame shows previews first ([`progressive`]); a switch's key pressed during a render
/// gives that render up and starts the new one. A render estimated past `max_rays` is not
/// started: the window keeps the frame it shows, and its strip and stderr say why (a key
/// that steps back renders again). The frame returned is the last full render, or when the
/// window closed before one finished, the last preview shown.
pub fn run<L: Lesson>(
    lesson: L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    options: Options<'_>,
) -> Result<Option<(Frame, L)>> {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|var| std::env::var_os(var).is_some_and(|v| !v.is_empty()));
    if !has_display {
        crate::note!("{}: no display, so no window; rendering to a file", L::NAME);
        return Ok(None);
    }
    let asked = Instant::now();
    let max_rays = options.max_rays;
    std::thread::scope(|scope| {
        // The first render starts before the window opens, which can take tens of
        // milliseconds: its first pass is then ready about when the window is.
        let first = Setup {
            switches: lesson.clone(),
            orbit: Orbit::default(),
        };
        let job = Job::start(scope, first, scene, settings, renderer, max_rays);
        // The heads-up strip is under the picture, so the picture keeps every pixel of the
        // frame; the window can be resized, and the picture then scales to fit.
        let layout = Layout::opening((settings.width, settings.height), options.ui_scale);
        let window_options = WindowOptions {
            resize: true,
            scale_mode: ScaleMode::UpperLeft,
            ..WindowOptions::default()
        };
        let (width, height) = (layout.window.0 as usize, layout.window.1 as usize);
        let window = match Window::new(L::NAME, width, height, window_options) {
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
            opened_with: lesson.clone(),
            lesson,
            settings,
            show_acne: options.show_acne,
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
            a_moved: false,
            save_path: options.save_path,
            max_rays,
            waiting_since: Some(asked),
            ui_scale: options.ui_scale,
            layout,
            screen: screen::Screen::default(),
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
    /// The switches the window opened with: what the title says has changed is against these.
    opened_with: L,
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
    /// What the frozen A was rendered with, for its label and a click on A to explain.
    a_setup: Option<Setup<L>>,
    /// The camera moved since A was last rendered: A is to be rendered again from there.
    a_moved: bool,
    save_path: &'a Path,
    /// `--max-rays`: renders and a click's measuring estimated past it are refused.
    max_rays: f64,
    /// When the window was asked for, until its first picture is on screen.
    waiting_since: Option<Instant>,
    ui_scale: f32,
    /// Where the picture and the strip are in the window as it is now.
    layout: Layout,
    /// What is drawn over the picture, and the picture as last drawn.
    screen: screen::Screen,
}

/// How often the strip is redrawn while a render runs, to say how far it has come.
const PROGRESS_REDRAW: Duration = Duration::from_millis(250);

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
        // A's render from a moved camera, while it runs.
        let mut a_job: Option<Job<'scope, L>> = None;
        // The switches changed since the running job started.
        let mut stale = false;
        let mut buffer = Vec::new();
        let mut redraw = true;
        let mut last_drawn = Instant::now();
        loop {
            // Closed by the window manager; Esc arrives as a press, below.
            let mut quit = !self.window.is_open();
            for (key, shift) in self.presses.take() {
                match self.press(key, shift) {
                    Pressed::Quit => quit = true,
                    Pressed::Switch => stale = true,
                    Pressed::Redraw | Pressed::Nothing => {}
                }
                // Whatever a key does, the words a click put on screen may no longer hold:
                // they go, and everything is drawn again.
                self.screen.inspected = None;
                self.screen.picture = None;
                redraw = true;
            }
            match self.mouse(scene) {
                Pressed::Switch => stale = true,
                Pressed::Redraw => redraw = true,
                Pressed::Quit | Pressed::Nothing => {}
            }
            if quit {
                break;
            }
            let size = self.window.get_size();
            let size = (size.0 as u32, size.1 as u32);
            if size != self.layout.window && size.0 > 0 && size.1 > 0 {
                self.layout = Layout::new(size, (settings.width, settings.height), self.ui_scale);
                self.screen.picture = None;
                redraw = true;
            }
            let mut full_arrived = false;
            if let Some(running) = &job {
                if stale {
                    // Pointless now: given up within a row, and the new render starts.
                    running.watch.cancel.store(true, Ordering::Relaxed);
                }
                for update in running.updates.try_iter() {
                    // A given-up render's last pass may still come: it is for no one.
                    if !running.watch.cancel.load(Ordering::Relaxed) {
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
            if self.a_moved
                && let Some(a) = &self.a_setup
            {
                // The old one is for no one now; each renders in its own thread.
                if let Some(old) = a_job.take() {
                    old.watch.cancel.store(true, Ordering::Relaxed);
                }
                let setup = Setup {
                    orbit: self.orbit,
                    ..a.clone()
                };
                a_job = Some(start(setup));
                self.a_moved = false;
            }
            if let Some(running) = &a_job {
                for update in running.updates.try_iter() {
                    if !running.watch.cancel.load(Ordering::Relaxed) {
                        self.take_a(update, &running.setup);
                        redraw = true;
                    }
                }
            }
            if a_job.take_if(|job| job.thread.is_finished()).is_some() {
                redraw = true;
            }
            if job.is_some() && last_drawn.elapsed() >= PROGRESS_REDRAW {
                redraw = true;
            }
            if redraw {
                buffer = self.draw(job.as_ref());
                redraw = false;
                last_drawn = Instant::now();
            }
            let (width, height) = self.layout.window;
            self.window
                .update_with_buffer(&buffer, width as usize, height as usize)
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
        if let Some(a_job) = a_job {
            a_job.give_up()?;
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

    /// Takes a pass of the render of `setup`; true when it is the full render. A preview
    /// frozen as A is replaced by its own render's full frame when that arrives.
    fn take(&mut self, update: Update, setup: &Setup<L>) -> bool {
        self.screen.picture = None;
        self.screen.inspected = None;
        match update {
            Update::Frame {
                frame,
                pass: Pass::Full,
            } => {
                let same_as_a = self
                    .a_setup
                    .as_ref()
                    .is_some_and(|a| a.label(Pass::Full) == setup.label(Pass::Full));
                if let Some(a) = self.ab.a.as_mut().filter(|a| a.pass != Pass::Full)
                    && same_as_a
                {
                    a.frame = (*frame).clone();
                    a.pass = Pass::Full;
                }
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

    /// Takes a pass of A's render from a moved camera: it becomes A, with that setup.
    fn take_a(&mut self, update: Update, setup: &Setup<L>) {
        self.screen.picture = None;
        self.screen.inspected = None;
        // A frozen again since this render started, with other switches, is not its A.
        let same_a = self
            .a_setup
            .as_ref()
            .is_some_and(|a| a.switches.describe() == setup.switches.describe());
        if let (Update::Frame { frame, pass }, Some(a), true) = (update, self.ab.a.as_mut(), same_a)
        {
            if pass == Pass::Full {
                crate::note!(
                    "{}: A re-rendered from the moved camera [{}], in {:.3} s",
                    L::NAME,
                    setup.label(Pass::Full),
                    frame.seconds
                );
            }
            a.frame = *frame;
            a.pass = pass;
            self.a_setup = Some(setup.clone());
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
                let shown = self
                    .shown()
                    .map(|(frame, setup, pass)| (frame.clone(), setup.clone(), pass));
                self.ab
                    .freeze_or_release(shown.as_ref().map(|(frame, _, pass)| (frame, *pass)));
                self.a_setup = shown
                    .map(|(_, setup, _)| setup)
                    .filter(|_| self.ab.a.is_some());
                self.a_moved = false;
                self.screen.note = None;
            }
            Key::Tab => self.needs_a(|ab| ab.flip()),
            Key::V => self.needs_a(|ab| ab.toggle_split()),
            Key::M => self.needs_a(|ab| ab.toggle_heat()),
            Key::Comma => self.ab.move_divider(-step, self.settings.width),
            Key::Period => self.ab.move_divider(step, self.settings.width),
            Key::Minus => self.exposure = (self.exposure - 1).max(-MAX_STOPS),
            Key::Equal => self.exposure = (self.exposure + 1).min(MAX_STOPS),
            Key::Left => self.held(|o, c| o.turn(-STEP_DEGREES, 0.0, c)),
            Key::Right => self.held(|o, c| o.turn(STEP_DEGREES, 0.0, c)),
            Key::Up => self.held(|o, c| o.turn(0.0, STEP_DEGREES, c)),
            Key::Down => self.held(|o, c| o.turn(0.0, -STEP_DEGREES, c)),
            Key::PageUp => self.held(|o, c| o.zoom_by(1, c)),
            Key::PageDown => self.held(|o, c| o.zoom_by(-1, c)),
            Key::Home => self.orbit = Orbit::default(),
            Key::Z => self.screen.magnifier = !self.screen.magnifier,
            Key::H => {
                self.screen.help = !self.screen.help;
                if self.screen.help {
                    for line in help_lines::<L>() {
                        crate::note!("{line}");
                    }
                }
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
            self.camera_moved();
            return Pressed::Switch;
        }
        Pressed::Redraw
    }

    /// The camera moved: a frozen A is rendered again from the new view, as B is, so that
    /// A and B stay one viewpoint with different switches. Until its frame arrives, its label
    /// says the camera it was rendered from.
    fn camera_moved(&mut self) {
        if self.ab.a.is_some() {
            self.a_moved = true;
        }
    }

    /// Moves the camera by `step`; says so, on stderr and over the picture, when the move is
    /// not made because it would leave what a scene file may hold ([`orbit::HELD`]).
    fn held(&mut self, step: impl FnOnce(&mut Orbit, &CameraSpec) -> bool) {
        // Once while it is shown: a drag against the limit would say it every frame.
        if !step(&mut self.orbit, &self.scene_camera)
            && self.screen.note.as_deref() != Some(orbit::HELD)
        {
            crate::note!("{}: {}", L::NAME, orbit::HELD);
            self.screen.note = Some(orbit::HELD.to_string());
        }
    }

    /// An A/B view key: says so when there is no A to compare with.
    fn needs_a(&mut self, change: impl FnOnce(&mut Ab) -> bool) {
        if !change(&mut self.ab) {
            let why = "no A to compare with yet: Space freezes the frame shown";
            crate::note!("{}: {why}", L::NAME);
            self.screen.note = Some(why.to_string());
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

    /// `P`: writes the picture as shown (exposure, acne, the A/B view and its words) to a
    /// PNG at the frames' own size: the `--out` default with no A, else beside it named after
    /// the view ([`save_path_for`]). A failure is reported and the class goes on.
    fn save(&mut self) {
        let view = self
            .shown()
            .map(|(frame, _, _)| self.ab.effective_view(frame));
        let path = save_path_for(self.save_path, self.ab.a.is_some(), view.unwrap_or(View::B));
        let Some(picture) = self.picture_at_own_size() else {
            crate::note!(
                "{}: nothing to save yet, the first frame is still rendering",
                L::NAME
            );
            return;
        };
        let said = match write_png(&picture, &path) {
            Ok(()) => format!("wrote {}", display_path(&path)),
            Err(err) => format!("error: {err:#}"),
        };
        crate::note!("{}: {said}", L::NAME);
        self.screen.note = Some(said);
    }
}

/// Where P saves: `base` (the `--out` default, `out/<lesson>.png`) while there is no A, and
/// beside it with the view's name once there is: `<lesson>-A.png`, `-B`, `-split`,
/// `-heat-map`, so that one press does not overwrite another view's picture.
pub fn save_path_for(base: &Path, has_a: bool, view: View) -> PathBuf {
    if !has_a {
        return base.to_path_buf();
    }
    let name = match view {
        View::A => "A",
        View::B => "B",
        View::Split => "split",
        View::Heat => "heat-map",
    };
    let stem = base
        .file_stem()
        .map(|s| s.to_string_lossy())
        .unwrap_or_default();
    base.with_file_name(format!("{stem}-{name}.png"))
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

    /// The switches (and a moved camera) as the log and a click's report say them, a preview
    /// marked so.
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

    /// What tells this setup from `other`, concept first ([`labels::differing`]), with the
    /// camera when it differs: "max-depth 2", or "same switches".
    fn words_against(&self, other: &Setup<L>) -> String {
        let mut words = labels::differing(&self.switches, &other.switches);
        if self.orbit != other.orbit {
            words.push(
                self.orbit
                    .describe()
                    .unwrap_or_else(|| "the scene's camera".to_string()),
            );
        }
        labels::side_words(&words)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn p_saves_each_view_under_its_own_name_once_there_is_an_a() {
        let base = Path::new("out/lesson04_tir.png");
        assert_eq!(save_path_for(base, false, View::Heat), base);
        let named = |view| save_path_for(base, true, view);
        assert_eq!(named(View::A), Path::new("out/lesson04_tir-A.png"));
        assert_eq!(named(View::B), Path::new("out/lesson04_tir-B.png"));
        assert_eq!(named(View::Split), Path::new("out/lesson04_tir-split.png"));
        assert_eq!(
            named(View::Heat),
            Path::new("out/lesson04_tir-heat-map.png")
        );
    }
}
