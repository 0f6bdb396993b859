//! What a lesson is to the rest of the workbook: a set of switches (parsed from the command
//! line, toggled by keys in the window) and a tracer.

use std::borrow::Cow;
use std::path::{Path, PathBuf};

use anyhow::Result;
use glam::Vec3;

pub use minifb::Key;

use crate::cli::CommonArgs;
use crate::ray::Ray;
use crate::render::{Frame, RayStats, RenderSettings, Renderer};
use crate::scene::Scene;

/// A key the window reacts to, as shown in its title and in `--help`.
#[derive(Clone, Copy, Debug)]
pub struct KeyBinding {
    pub key: Key,
    /// How the key is written for people: "E", "Shift+S".
    pub label: &'static str,
    /// What it does: "epsilon ×10".
    pub action: &'static str,
}

/// One lesson: its switches are the struct itself (parsed by clap), its concept is `trace`.
pub trait Lesson: clap::Args + clap::FromArgMatches + Clone + Send + Sync + 'static {
    /// The package name, e.g. `lesson01_mirror`; also names the default output file.
    const NAME: &'static str;
    /// One line saying what the lesson shows.
    const TITLE: &'static str;
    /// The lesson's default scene, a file in `scenes/`.
    const SCENE_FILE: &'static str;
    /// The lesson's own keys (the window adds A, P and Esc for every lesson).
    const KEYS: &'static [KeyBinding];

    /// Reacts to a key press; returns true when a switch changed and the image must be redrawn.
    fn press(&mut self, key: Key, shift: bool) -> bool;

    /// The switches' current values, for the window title and the log: "epsilon 0.001".
    fn describe(&self) -> String;

    /// The scene as this lesson renders it (lesson 02 scales it); by default, unchanged.
    fn prepare_scene<'a>(&self, scene: &'a Scene) -> Cow<'a, Scene> {
        Cow::Borrowed(scene)
    }

    /// The radiance arriving along `ray`: the lesson's whole concept.
    fn trace(&self, scene: &Scene, ray: &Ray, stats: &mut RayStats) -> Vec3;

    /// A lesson may do something other than render once (lesson 02's `--sweep`); returning
    /// `Some` replaces the usual render.
    fn run_instead(&self, _context: &RunContext<'_>) -> Option<Result<()>> {
        None
    }
}

/// A switch that is on or off, written `on` / `off` on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Toggle {
    On,
    Off,
}

impl Toggle {
    pub fn is_on(self) -> bool {
        self == Toggle::On
    }

    pub fn flipped(self) -> Toggle {
        match self {
            Toggle::On => Toggle::Off,
            Toggle::Off => Toggle::On,
        }
    }
}

impl std::fmt::Display for Toggle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.is_on() { "on" } else { "off" })
    }
}

/// What a lesson's [`Lesson::run_instead`] gets to work with.
pub struct RunContext<'a> {
    pub scene: &'a Scene,
    pub settings: RenderSettings,
    pub renderer: &'a Renderer,
    /// The shared flags as given (`--out`, `--stats`, ...).
    pub common: &'a CommonArgs,
}

/// Renders `lesson` on `scene` as the lesson prepares it.
pub fn render_lesson<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
) -> Frame {
    let scene = lesson.prepare_scene(scene);
    renderer.render(&scene, settings, |scene, ray, stats| {
        lesson.trace(scene, ray, stats)
    })
}

/// The workbook's `scenes/` folder, wherever the command is run from.
pub fn scenes_dir() -> PathBuf {
    workspace_dir().join("scenes")
}

/// The workbook's top folder (the one with the workspace `Cargo.toml`).
pub fn workspace_dir() -> PathBuf {
    let common = Path::new(env!("CARGO_MANIFEST_DIR"));
    common.parent().unwrap_or(common).to_path_buf()
}

/// The default scene of lesson `L`.
pub fn default_scene<L: Lesson>() -> PathBuf {
    scenes_dir().join(L::SCENE_FILE)
}

/// `path` relative to the current folder when it lies inside it (for messages).
pub fn display_path(path: &Path) -> String {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    match std::env::current_dir() {
        Ok(cwd) => match absolute.strip_prefix(&cwd) {
            Ok(relative) => relative.display().to_string(),
            Err(_) => absolute.display().to_string(),
        },
        Err(_) => path.display().to_string(),
    }
}
