//! The keys every window has beside the lesson's, how they are listed, and key presses as
//! the window system reports them.

use std::borrow::Cow;
use std::collections::HashSet;
use std::sync::{Arc, Mutex};

use minifb::InputCallback;

use crate::lesson::Lesson;
use crate::switch::{Key, KeyBinding};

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
        "save the picture as shown to out/, named after the lesson and the A/B view",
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
        "split view: A left of the divider, B right, each labelled with what differs",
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
    common(
        Key::Left,
        "Left",
        "orbit the camera left round the point it looks at (or drag the mouse)",
    ),
    common(Key::Right, "Right", "orbit the camera right"),
    common(Key::Up, "Up", "orbit the camera up over its target"),
    common(Key::Down, "Down", "orbit the camera down"),
    common(
        Key::PageUp,
        "PgUp",
        "move the camera toward its target (or scroll up)",
    ),
    common(
        Key::PageDown,
        "PgDn",
        "move the camera away from its target",
    ),
    common(Key::Home, "Home", "the scene's own camera again"),
    common(
        Key::Z,
        "Z",
        "magnifier: the pixels round the cursor, blown up, with the pixel's linear value",
    ),
    common(
        Key::H,
        "H",
        "the keys over the picture (and on stderr); again: hide them",
    ),
    common(Key::Escape, "Esc", "close the window"),
];

/// The common keys in short, as the help over the picture lists them after the lesson's.
const SHORT_KEYS: &[&str] = &[
    "A  acne",
    "P  save",
    "Space  freeze A / let go",
    "Tab  flip A and B",
    "V  split",
    ", .  divider",
    "M  heat-map |A-B|",
    "- =  exposure",
    "arrows  orbit",
    "PgUp PgDn  zoom",
    "Home  scene camera",
    "Z  magnifier",
    "H  hide this",
    "Esc  quit",
    "click  value and tree",
];

/// The most stops the exposure keys go either way: 2^16, past any radiance worth seeing.
pub const MAX_STOPS: i32 = 16;

/// What the mouse does, for [`help_lines`]: it has no key of its own.
const MOUSE_HELP: &str = "left click: the pixel's linear radiance and its ray tree, on \
                          screen and on stderr; drag: move the split view's divider, else \
                          orbit the camera; scroll: zoom";

/// The keys of lesson `L`'s window and what each does, one a line: what H prints.
pub fn help_lines<L: Lesson>() -> Vec<String> {
    let mut lines = vec![format!("{}: keys", L::NAME)];
    for binding in L::keys().iter().chain(COMMON_KEYS) {
        lines.push(format!("  {:<6} {}", binding.label, binding.action));
    }
    lines.push(format!("  mouse  {MOUSE_HELP}"));
    lines
}

/// The keys of lesson `L`'s window in short, one a line: the help drawn over the picture.
/// A lesson's key is its label and what it does, without the Shift part (`--help` and H's
/// lines on stderr have it whole).
pub fn help_panel_lines<L: Lesson>() -> Vec<String> {
    let mut lines: Vec<String> = L::keys()
        .iter()
        .map(|binding| {
            let action = binding.action.split(" (").next().unwrap_or_default();
            format!("{}  {action}", binding.label)
        })
        .collect();
    lines.extend(SHORT_KEYS.iter().map(|s| s.to_string()));
    lines
}

/// The keys that move the camera: each renders again.
pub(super) const CAMERA_KEYS: [Key; 7] = [
    Key::Left,
    Key::Right,
    Key::Up,
    Key::Down,
    Key::PageUp,
    Key::PageDown,
    Key::Home,
];

/// Key presses as the window system reports them, with the state of Shift at the time.
///
/// Polling the window once a frame misses a tap shorter than a frame (minifb only reports a
/// key that is still down); the callback sees every press.
#[derive(Clone, Default)]
pub(super) struct KeyPresses(Arc<Mutex<KeyState>>);

#[derive(Default)]
struct KeyState {
    presses: Vec<(Key, bool)>,
    down: HashSet<Key>,
}

impl KeyPresses {
    /// The presses since the last call, oldest first.
    pub(super) fn take(&self) -> Vec<(Key, bool)> {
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

    crate::switches! {
        /// A lesson with one switch and no key.
        #[derive(clap::Args, Clone, Debug)]
        struct Plain {
            /// Deepest ray cast
            #[arg(long, default_value_t = 1)]
            depth: u32,
        }
    }

    crate::lesson::dark_lesson!(Plain, "plain");

    #[test]
    fn h_lists_every_key_with_what_it_does_and_the_mouse() {
        let lines = help_lines::<Plain>();
        assert_eq!(lines[0], "plain: keys");
        for binding in COMMON_KEYS {
            let line = format!("  {:<6} {}", binding.label, binding.action);
            assert!(lines.contains(&line), "{line:?} missing: {lines:?}");
        }
        assert_eq!(lines.last(), Some(&format!("  mouse  {MOUSE_HELP}")));
        assert_eq!(
            lines.len(),
            COMMON_KEYS.len() + 2,
            "the lesson's keys: none"
        );
    }

    /// The help over the picture lists every common key by its label, and `--help` (from
    /// [`COMMON_KEYS`]) says what each does; no two common keys are one key.
    #[test]
    fn every_common_key_is_in_the_help_panel_and_distinct() {
        let panel = help_panel_lines::<Plain>();
        for (i, binding) in COMMON_KEYS.iter().enumerate() {
            let named = |line: &String| {
                line.split("  ")
                    .next()
                    .is_some_and(|keys| keys.split(' ').any(|k| k == binding.label))
                    || (binding.label.starts_with(['L', 'R', 'U', 'D'])
                        && line.starts_with("arrows"))
            };
            assert!(
                panel.iter().any(named),
                "{} missing from the help panel",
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

    #[test]
    fn the_help_panel_gives_a_lessons_keys_without_their_shift_part() {
        let lines = help_panel_lines::<Plain>();
        assert_eq!(lines.len(), SHORT_KEYS.len(), "Plain has no key");
        assert_eq!(
            help_panel_lines::<keyed::Keyed>()[0],
            "D  depth +1, up to 3"
        );
    }
}

#[cfg(test)]
mod keyed {

    crate::switches! {
        /// A lesson with one keyed switch.
        #[derive(clap::Args, Clone, Debug)]
        pub(super) struct Keyed {
            /// Deepest ray cast
            #[arg(long, default_value_t = 1)]
            depth: u32 => key(D, crate::switch::Steps { max: 3 }),
        }
    }

    crate::lesson::dark_lesson!(Keyed, "keyed");
}
