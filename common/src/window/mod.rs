//! The lesson window: shows the render, redraws when a switch's key is pressed.

use std::borrow::Cow;
use std::collections::HashSet;
use std::path::Path;
use std::sync::{Arc, Mutex};
use std::thread::ScopedJoinHandle;

use anyhow::{Result, anyhow};
use minifb::{InputCallback, Window, WindowOptions};

use crate::image_io::{to_rgb8, write_frame};
use crate::lesson::{Lesson, display_path, render_lesson_within};
use crate::render::{Frame, RenderSettings, Renderer, TooCostly};
use crate::scene::Scene;
use crate::switch::{Key, KeyBinding};

/// Keys every lesson's window has, after the lesson's own.
pub const COMMON_KEYS: &[KeyBinding] = &[
    KeyBinding {
        key: Key::A,
        label: Cow::Borrowed("A"),
        action: Cow::Borrowed("highlight acne (self-intersection) in magenta, on/off"),
    },
    KeyBinding {
        key: Key::P,
        label: Cow::Borrowed("P"),
        action: Cow::Borrowed("save the image shown (to out/, named after the lesson)"),
    },
    KeyBinding {
        key: Key::Escape,
        label: Cow::Borrowed("Esc"),
        action: Cow::Borrowed("close the window"),
    },
];

/// Shows `lesson` in a window until it is closed, and returns the last frame and the switches
/// it was rendered with. Returns `Ok(None)` when there is no display to open a window on.
///
/// Frames render on a worker thread while the window keeps answering: a key pressed during a
/// long render (high `--spp`) is not lost, and when the render ends the latest switches are
/// rendered next. A render estimated past `max_rays` is not started: the window keeps the
/// frame it shows, and its title and stderr say why (a key that steps back renders again).
pub fn run<L: Lesson>(
    mut lesson: L,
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
    let (width, height) = (settings.width as usize, settings.height as usize);
    let mut window = match Window::new(L::NAME, width, height, WindowOptions::default()) {
        Ok(window) => window,
        Err(err) => {
            crate::note!(
                "{}: cannot open a window ({err}); rendering to a file",
                L::NAME
            );
            return Ok(None);
        }
    };
    window.set_target_fps(60);
    let presses = KeyPresses::default();
    window.set_input_callback(Box::new(presses.clone()));

    let mut show_acne = show_acne;
    std::thread::scope(|scope| {
        let start = |switches: L| {
            scope.spawn(move || {
                (
                    render_lesson_within(&switches, scene, settings, renderer, max_rays),
                    switches,
                )
            })
        };
        let mut job = Some(start(lesson.clone()));
        // The frame on screen, and the switches it was rendered with.
        let mut shown: Option<(Frame, L)> = None;
        // The switches changed since the running job started.
        let mut stale = false;
        // Why the last render was not started, while its switches are still the latest.
        let mut refused: Option<String> = None;
        let mut buffer = vec![0u32; width * height];
        let mut just_shown = false;
        window.set_title(&title(&lesson, show_acne, true));
        loop {
            // Closed by the window manager; Esc arrives as a press, below.
            let mut quit = !window.is_open();
            let mut redraw = false;
            for (key, shift) in presses.take() {
                match key {
                    Key::Escape => quit = true,
                    Key::A => {
                        show_acne = !show_acne;
                        redraw = true;
                    }
                    Key::P => save(
                        shown.as_ref().map(|(f, _)| f),
                        save_path,
                        show_acne,
                        L::NAME,
                    ),
                    key => {
                        if lesson.press(key, shift) {
                            stale = true;
                            redraw = true;
                        }
                    }
                }
            }
            if quit {
                break;
            }
            if let Some(done) = job.take_if(|job| job.is_finished()) {
                match finish(done)? {
                    (Ok(frame), switches) => {
                        shown = Some((frame, switches));
                        refused = None;
                        just_shown = true;
                    }
                    (Err(too_costly), switches) => {
                        let why = format!("[{}] not rendered: {too_costly}", switches.describe());
                        crate::note!("{}: {why}", L::NAME);
                        refused = Some(why);
                    }
                }
                redraw = true;
            }
            if job.is_none() && stale {
                job = Some(start(lesson.clone()));
                stale = false;
                redraw = true;
            }
            if redraw {
                if let Some((frame, _)) = &shown {
                    buffer = to_buffer(frame, show_acne);
                }
                let mut text = title(&lesson, show_acne, job.is_some());
                if let Some(why) = refused.as_ref().filter(|_| job.is_none()) {
                    text = format!("{} | {why}", L::NAME);
                }
                window.set_title(&text);
            }
            window
                .update_with_buffer(&buffer, width, height)
                .map_err(|err| anyhow!("cannot draw in the window: {err}"))?;
            if just_shown && let Some((frame, switches)) = &shown {
                // Said once the frame is on screen, so a reader of the log can rely on it.
                log_frame(switches, frame);
                just_shown = false;
            }
        }
        // Closed during a render: that render is the last frame if nothing was shown yet.
        if let Some(job) = job
            && let (Ok(frame), switches) = finish(job)?
        {
            shown.get_or_insert((frame, switches));
        }
        Ok(shown)
    })
}

/// What a render job hands back: its frame, or why it was not rendered, and its switches.
type Rendered<L> = (Result<Frame, TooCostly>, L);

/// Waits for a render job and hands back its frame.
fn finish<L>(job: ScopedJoinHandle<'_, Rendered<L>>) -> Result<Rendered<L>> {
    job.join().map_err(|_| anyhow!("the render thread failed"))
}

/// `P`: writes the frame on screen; a failure is reported and the class goes on.
fn save(frame: Option<&Frame>, path: &Path, show_acne: bool, lesson: &str) {
    let Some(frame) = frame else {
        crate::note!("{lesson}: nothing to save yet, the first frame is still rendering");
        return;
    };
    match write_frame(frame, path, show_acne) {
        Ok(()) => crate::note!("{lesson}: wrote {}", display_path(path)),
        Err(err) => crate::note!("{lesson}: error: {err:#}"),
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

/// One line a frame on stderr, once it is on screen (an instructor's log; tests read it).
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

/// The title: the lesson, its switches now, whether a render is running, and the keys.
fn title<L: Lesson>(lesson: &L, show_acne: bool, rendering: bool) -> String {
    let keys: Vec<String> = L::keys()
        .iter()
        .map(|binding| format!("{} {}", binding.label, binding.action))
        .collect();
    format!(
        "{} [{}{}]{} keys: {} | A acne | P save | Esc quit",
        L::NAME,
        lesson.describe(),
        if show_acne { ", acne shown" } else { "" },
        if rendering { " rendering..." } else { "" },
        keys.join(" | ")
    )
}

/// The frame as minifb's 0RGB pixels.
fn to_buffer(frame: &Frame, show_acne: bool) -> Vec<u32> {
    to_rgb8(frame, show_acne)
        .pixels()
        .map(|p| u32::from_be_bytes([0, p.0[0], p.0[1], p.0[2]]))
        .collect()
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
}
