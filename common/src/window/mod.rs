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
mod pointer;
mod progressive;

use std::borrow::Cow;
use std::collections::HashSet;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver};
use std::sync::{Arc, Mutex};
use std::thread::ScopedJoinHandle;

use anyhow::{Result, anyhow};
use image::RgbImage;
use minifb::{InputCallback, MouseButton, MouseMode, Window, WindowOptions};

use crate::image_io::{OutputFormat, write_frame, write_png};
use crate::lesson::{Lesson, display_path};
use crate::render::{Frame, RenderSettings, Renderer};
use crate::scene::Scene;
use crate::switch::{Key, KeyBinding};
use compare::{Ab, View};
use hud::Hud;
use pointer::{Gesture, Pointer, pixel_report};
use progressive::{Pass, Update};

/// A key every window has: its binding, for `--help` and [`help_lines`].
const fn common(key: Key, label: &'static str, action: &'static str) -> KeyBinding {
    KeyBinding {
        key,
        label: Cow::Borrowed(label),
        action: Cow::Borrowed(action),
    }
}

/// Keys every lesson's window has, after the lesson's own.
pub const COMMON_KEYS: &[KeyBinding] = &[
    common(
        Key::A,
        "A",
        "highlight acne (self-intersection) in magenta, on/off",
    ),
    common(
        Key::P,
        "P",
        "save the image shown, as shown (to out/, named after the lesson)",
    ),
    common(
        Key::Space,
        "Space",
        "freeze the image shown as A (the renders after it are B); again: let A go",
    ),
    common(Key::Tab, "Tab", "flip between A and B in place"),
    common(
        Key::V,
        "V",
        "split view: A left of the divider, B right, each labelled with its switches",
    ),
    common(
        Key::M,
        "M",
        "heat-map of |A - B| (as --compare draws it), with its largest difference",
    ),
    common(
        Key::Comma,
        ",",
        "move the split view's divider left (or drag it with the mouse)",
    ),
    common(Key::Period, ".", "move the split view's divider right"),
    common(
        Key::Minus,
        "-",
        "exposure -1 stop (halves the linear radiance shown)",
    ),
    common(
        Key::Equal,
        "=",
        "exposure +1 stop (doubles the linear radiance shown)",
    ),
    common(Key::H, "H", "list the keys on stderr"),
    common(Key::Escape, "Esc", "close the window"),
];

/// The common keys as the title lists them, after the lesson's.
const TITLE_KEYS: &str = "A acne | P save | Space freeze A | Tab flip A/B | V split | \
                          , . divider | M |A-B| | - = exposure | H help | Esc quit";

/// The most stops the exposure keys go either way: 2^16, past any radiance worth seeing.
pub const MAX_STOPS: i32 = 16;

/// What the mouse does, for [`help_lines`]: it has no key of its own.
const MOUSE_HELP: &str = "left click: the pixel's linear radiance on stderr; \
                          drag in the split view: move the divider";

/// The keys of lesson `L`'s window and what each does, one a line: what H prints.
pub fn help_lines<L: Lesson>() -> Vec<String> {
    let mut lines = vec![format!("{}: keys", L::NAME)];
    for binding in L::keys().iter().chain(COMMON_KEYS) {
        lines.push(format!("  {:<6} {}", binding.label, binding.action));
    }
    lines.push(format!("  mouse  {MOUSE_HELP}"));
    lines
}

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
    // The heads-up strip is under the picture, so the picture keeps every pixel of the frame.
    let (width, height) = (settings.width as usize, settings.height as usize);
    let window_height = height + hud::strip_height(settings.width) as usize;
    let window = match Window::new(L::NAME, width, window_height, WindowOptions::default()) {
        Ok(window) => window,
        Err(err) => {
            crate::note!(
                "{}: cannot open a window ({err}); rendering to a file",
                L::NAME
            );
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
        refused: None,
        save_path,
    };
    class.window.set_target_fps(60);
    class
        .window
        .set_input_callback(Box::new(class.presses.clone()));
    std::thread::scope(|scope| class.run(scope, scene, renderer, max_rays))
}

/// A render running on its worker thread.
struct Job<'scope, L> {
    switches: L,
    cancel: Arc<AtomicBool>,
    updates: Receiver<Update>,
    thread: ScopedJoinHandle<'scope, ()>,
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
    full: Option<(Frame, L)>,
    /// A preview shown over it, of a render still running, and its switches.
    preview: Option<(Frame, L, Pass)>,
    /// Why the last render was not started, while its switches are still the latest.
    refused: Option<String>,
    save_path: &'a Path,
}

impl<'a, L: Lesson> Class<'a, L> {
    fn run<'scope>(
        &mut self,
        scope: &'scope std::thread::Scope<'scope, '_>,
        scene: &'scope Scene,
        renderer: &'scope Renderer,
        max_rays: f64,
    ) -> Result<Option<(Frame, L)>> {
        let settings = self.settings;
        let start = |switches: L| {
            let cancel = Arc::new(AtomicBool::new(false));
            let (send, updates) = mpsc::channel();
            let (flag, worker_switches) = (cancel.clone(), switches.clone());
            let thread = scope.spawn(move || {
                progressive::render(
                    &worker_switches,
                    scene,
                    settings,
                    renderer,
                    max_rays,
                    &flag,
                    // The window may have closed: the frame is then for no one.
                    |update| drop(send.send(update)),
                );
            });
            Job {
                switches,
                cancel,
                updates,
                thread,
            }
        };
        let mut job = Some(start(self.lesson.clone()));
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
            redraw |= self.mouse();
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
                        full_arrived |= self.take(update, &running.switches);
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
                job = Some(start(self.lesson.clone()));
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
            if full_arrived && let Some((frame, switches)) = &self.full {
                // Said once the frame is on screen, so a reader of the log can rely on it.
                log_frame(switches, frame);
            }
        }
        if let Some(job) = job {
            // Closed before anything was shown: the first pass is the frame (it is quick,
            // its pass within a frame or so); any render still running is given up.
            if self.full.is_none()
                && self.preview.is_none()
                && let Ok(update) = job.updates.recv()
            {
                self.take(update, &job.switches);
            }
            job.cancel.store(true, Ordering::Relaxed);
            job.thread
                .join()
                .map_err(|_| anyhow!("the render thread failed"))?;
        }
        Ok(self.full.take().or_else(|| {
            self.preview
                .take()
                .map(|(frame, switches, _)| (frame, switches))
        }))
    }

    /// Takes a pass of the render of `switches`; true when it is the full render.
    fn take(&mut self, update: Update, switches: &L) -> bool {
        match update {
            Update::Frame {
                frame,
                pass: Pass::Full,
            } => {
                self.full = Some((*frame, switches.clone()));
                self.preview = None;
                self.refused = None;
                true
            }
            Update::Frame { frame, pass } => {
                self.preview = Some((*frame, switches.clone(), pass));
                self.refused = None;
                false
            }
            Update::Refused(too_costly) => {
                let why = format!("[{}] not rendered: {too_costly}", switches.describe());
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
                let label = self
                    .shown()
                    .map(|(_, switches, pass)| label(switches, pass));
                let frame = self.shown().map(|(frame, _, _)| frame.clone());
                self.ab
                    .freeze_or_release(frame.as_ref(), label.as_deref().unwrap_or(""));
            }
            Key::Tab => self.needs_a(|ab| ab.flip()),
            Key::V => self.needs_a(|ab| ab.toggle_split()),
            Key::M => self.needs_a(|ab| ab.toggle_heat()),
            Key::Comma => self.ab.move_divider(-step, self.settings.width),
            Key::Period => self.ab.move_divider(step, self.settings.width),
            Key::Minus => self.exposure = (self.exposure - 1).max(-MAX_STOPS),
            Key::Equal => self.exposure = (self.exposure + 1).min(MAX_STOPS),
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

    /// Polls the mouse: a click tells its pixel, a drag in the split view moves the divider.
    /// True when the picture changed.
    fn mouse(&mut self) -> bool {
        let position = self.window.get_mouse_pos(MouseMode::Discard);
        let down = self.window.get_mouse_down(MouseButton::Left);
        match self.pointer.update(position, down) {
            Gesture::Click(x, y) => {
                self.on_click(x, y);
                false
            }
            Gesture::Drag(x, _) if self.ab.view == View::Split => {
                self.ab.set_divider(x, self.settings.width);
                true
            }
            Gesture::Drag(..) | Gesture::None => false,
        }
    }

    /// A left click on pixel `(x, y)` that was not a drag: says the pixel's exact linear
    /// radiance in the frame shown there, on stderr (what an HDR viewer shows under the
    /// cursor). The one place a click on the picture is handled.
    fn on_click(&self, x: u32, y: u32) {
        let Some((frame, switches, pass)) = self.shown() else {
            return;
        };
        if let Some(report) = pixel_report(&self.ab, frame, &label(switches, pass), x, y) {
            crate::note!("{}: {report}", L::NAME);
        }
    }

    /// The frame shown as B: the preview of a render running, else the last full render.
    fn shown(&self) -> Option<(&Frame, &L, Pass)> {
        match (&self.preview, &self.full) {
            (Some((frame, switches, pass)), _) => Some((frame, switches, *pass)),
            (None, Some((frame, switches))) => Some((frame, switches, Pass::Full)),
            (None, None) => None,
        }
    }

    /// The picture as shown now, without the heads-up strip, and what the A/B view shows.
    fn picture(&self) -> Option<(RgbImage, String)> {
        let (frame, switches, pass) = self.shown()?;
        let composed =
            self.ab
                .compose(frame, &label(switches, pass), self.exposure, self.show_acne);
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

    /// `P`: writes the picture as shown (exposure, acne and A/B view included) to a PNG; an
    /// EXR keeps the linear frame itself. A failure is reported and the class goes on.
    fn save(&self) {
        let path = self.save_path;
        let (Some(picture), Some((frame, _, _))) = (self.picture(), self.shown()) else {
            crate::note!(
                "{}: nothing to save yet, the first frame is still rendering",
                L::NAME
            );
            return;
        };
        let written = match OutputFormat::from_path(path) {
            Ok(OutputFormat::Exr) => write_frame(frame, path, self.show_acne),
            _ => write_png(&picture.0, path),
        };
        match written {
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

/// A frame's switches as its A/B label and click reports say them, a preview marked so.
fn label<L: Lesson>(switches: &L, pass: Pass) -> String {
    match pass.describe() {
        Some(preview) => format!("{} ({preview})", switches.describe()),
        None => switches.describe(),
    }
}

/// Key presses as the window system reports them, with the state of Shift at the time.
///
/// Polling the window once a frame misses a tap shorter than a frame (minifb only reports a
/// key that is still down); the callback sees every press.
#[derive(Clone, Default)]
struct KeyPresses(Arc<Mutex<KeyState>>);

#[derive(Default)]
struct KeyState {
    presses: Vec<(Key, bool)>,
    down: HashSet<Key>,
}

impl KeyPresses {
    /// The presses since the last call, oldest first.
    fn take(&self) -> Vec<(Key, bool)> {
        match self.0.lock() {
            Ok(mut state) => std::mem::take(&mut state.presses),
            Err(_) => Vec::new(),
        }
    }
}

impl InputCallback for KeyPresses {
    fn add_char(&mut self, _uni_char: u32) {}

    fn set_key_state(&mut self, key: Key, down: bool) {
        let Ok(mut state) = self.0.lock() else {
            return;
        };
        if !down {
            state.down.remove(&key);
            return;
        }
        // A key held down repeats; only its first press counts.
        if state.down.insert(key) && !matches!(key, Key::LeftShift | Key::RightShift) {
            let shift =
                state.down.contains(&Key::LeftShift) || state.down.contains(&Key::RightShift);
            state.presses.push((key, shift));
        }
    }
}

/// One line a full frame on stderr, once it is on screen (an instructor's log; tests read
/// it). Previews are not logged: each render is said once, when done.
fn log_frame<L: Lesson>(switches: &L, frame: &Frame) {
    crate::note!(
        "{}: [{}] rendered {}x{} in {:.3} s ({:.1} Mrays/s), {} acne pixels",
        L::NAME,
        switches.describe(),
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_press_is_kept_with_its_shift_state_and_repeats_are_not() {
        let presses = KeyPresses::default();
        let mut callback = presses.clone();
        callback.set_key_state(Key::E, true);
        callback.set_key_state(Key::E, false);
        callback.set_key_state(Key::LeftShift, true);
        callback.set_key_state(Key::S, true);
        callback.set_key_state(Key::S, true); // held: the system repeats it
        callback.set_key_state(Key::S, false);
        callback.set_key_state(Key::LeftShift, false);
        callback.set_key_state(Key::S, true);
        assert_eq!(
            presses.take(),
            [(Key::E, false), (Key::S, true), (Key::S, false)]
        );
        assert!(presses.take().is_empty(), "taken presses are gone");
    }

    /// The title lists every common key by its label, and `--help` (from [`COMMON_KEYS`])
    /// says what each does; no two common keys are one key.
    #[test]
    fn every_common_key_is_in_the_title_and_distinct() {
        for (i, binding) in COMMON_KEYS.iter().enumerate() {
            assert!(
                TITLE_KEYS.contains(&format!("{} ", binding.label)),
                "{} missing from the title",
                binding.label
            );
            assert!(
                COMMON_KEYS[i + 1..]
                    .iter()
                    .all(|other| other.key != binding.key),
                "{} twice",
                binding.label
            );
        }
    }
}
