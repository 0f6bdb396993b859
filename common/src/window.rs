//! The lesson window: shows the render, redraws when a switch's key is pressed.

use std::path::Path;

use anyhow::{Result, anyhow};
use minifb::{KeyRepeat, Window, WindowOptions};

use crate::cli::CommonArgs;
use crate::image_io::{to_rgb8, write_frame};
use crate::lesson::{Key, KeyBinding, Lesson, display_path, render_lesson};
use crate::render::{Frame, RenderSettings, Renderer};
use crate::scene::Scene;

/// Keys every lesson's window has, after the lesson's own.
pub const COMMON_KEYS: &[KeyBinding] = &[
    KeyBinding {
        key: Key::A,
        label: "A",
        action: "highlight acne (self-intersection) in magenta, on/off",
    },
    KeyBinding {
        key: Key::P,
        label: "P",
        action: "save the image shown to out/<lesson>.png",
    },
    KeyBinding {
        key: Key::Escape,
        label: "Esc",
        action: "close the window",
    },
];

/// Shows `lesson` in a window until it is closed, and returns the last frame and switches.
/// Returns `Ok(None)` when there is no display to open a window on.
pub fn run<L: Lesson>(
    mut lesson: L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    common: &CommonArgs,
    save_path: &Path,
) -> Result<Option<(Frame, L)>> {
    let has_display = ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|var| std::env::var_os(var).is_some_and(|v| !v.is_empty()));
    if !has_display {
        eprintln!("{}: no display, so no window; rendering to a file", L::NAME);
        return Ok(None);
    }
    let (width, height) = (settings.width as usize, settings.height as usize);
    let mut window = match Window::new(L::NAME, width, height, WindowOptions::default()) {
        Ok(window) => window,
        Err(err) => {
            eprintln!(
                "{}: cannot open a window ({err}); rendering to a file",
                L::NAME
            );
            return Ok(None);
        }
    };
    window.set_target_fps(60);

    let mut show_acne = common.show_acne;
    let mut frame = render_and_log(&lesson, scene, settings, renderer);
    let mut buffer = to_buffer(&frame, show_acne);
    window.set_title(&title(&lesson, show_acne));
    while window.is_open() && !window.is_key_down(Key::Escape) {
        let shift = window.is_key_down(Key::LeftShift) || window.is_key_down(Key::RightShift);
        let (mut rerender, mut redraw) = (false, false);
        for key in window.get_keys_pressed(KeyRepeat::No) {
            match key {
                Key::A => {
                    show_acne = !show_acne;
                    redraw = true;
                }
                // A failed save is reported and the class goes on.
                Key::P => match write_frame(&frame, save_path, show_acne) {
                    Ok(()) => eprintln!("{}: wrote {}", L::NAME, display_path(save_path)),
                    Err(err) => eprintln!("{}: error: {err:#}", L::NAME),
                },
                key => rerender |= lesson.press(key, shift),
            }
        }
        if rerender {
            frame = render_and_log(&lesson, scene, settings, renderer);
        }
        if rerender || redraw {
            buffer = to_buffer(&frame, show_acne);
            window.set_title(&title(&lesson, show_acne));
        }
        window
            .update_with_buffer(&buffer, width, height)
            .map_err(|err| anyhow!("cannot draw in the window: {err}"))?;
    }
    Ok(Some((frame, lesson)))
}

/// Renders and says so on stderr, one line a frame (an instructor's log; tests read it).
fn render_and_log<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
) -> Frame {
    let frame = render_lesson(lesson, scene, settings, renderer);
    eprintln!(
        "{}: [{}] rendered {}x{} in {:.3} s ({:.1} Mrays/s), {} acne pixels",
        L::NAME,
        lesson.describe(),
        frame.width,
        frame.height,
        frame.seconds,
        frame.mrays_per_second(),
        frame.acne_pixels()
    );
    frame
}

/// The title: the lesson, its switches now, and the keys.
fn title<L: Lesson>(lesson: &L, show_acne: bool) -> String {
    let keys: Vec<String> = L::KEYS
        .iter()
        .map(|binding| format!("{} {}", binding.label, binding.action))
        .collect();
    format!(
        "{} [{}{}] keys: {} | A acne | P save | Esc quit",
        L::NAME,
        lesson.describe(),
        if show_acne { ", acne shown" } else { "" },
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
