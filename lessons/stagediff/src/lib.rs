//! `stagediff A B`: what lesson B teaches that lesson A does not, three ways.
//!
//! - **The tracer's diff**, on stdout: the unified diff of the two lessons' `src/lib.rs`
//!   (the file a student reads), coloured when stdout is a terminal. Nothing else goes to
//!   stdout, so it can be piped to a pager or to `patch`.
//! - **The switches**, one line on stderr: the flags B adds and those it drops, with their
//!   keys, and how many of A's it keeps ([`summary`]).
//! - **The pictures**: both lessons rendered on one scene, the later lesson's own (or
//!   `--scene`), so that the heat-map shows only what the later one's idea changes; with their
//!   default switches, or the later one with `--switches` on top. Side by side with their
//!   |A − B| heat-map, labelled, written to `--out` as one PNG (`common::compare`, the
//!   picture of `--compare`); the scene and where the picture went are said on stderr.
//!
//! The diff is GNU `diff -u`'s, line for line ([`align`] makes its choices).
//!
//! Any two lessons compare, in either order, and a lesson with itself (an empty diff, said
//! so). Errors are those of every lesson: `error: ...` on stderr, exit code 2 for bad input
//! (an unknown lesson, a bad `--out`, a switch the later lesson does not have), 1 for a
//! failure (a disk that fills up, a stdout that cannot be written: the picture is written
//! first).

pub mod align;
pub mod diff;
pub mod stage;
pub mod summary;

use std::ffi::OsStr;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use common::cli::{BadInput, MAX_PIXELS, exit_code, load_scene};
use common::compare::{Shown, difference, side_by_side};
use common::console::print_lines;
use common::image_io::{
    OutputFormat, check_output_path, remove_temporary_files_on_signals, write_png,
};
use common::lesson::{announce, display_path};
use common::render::{MAX_RAYS, RenderSettings, Renderer, TooCostly};
use common::switch::number_in;

use crate::stage::{Setup, Stage, parse_stage};
use crate::summary::{summary, switch_changes};

/// The program's name, as its messages start.
pub const NAME: &str = "stagediff";

/// What stagediff's command line can lower to make a render cheaper.
pub const LEVERS: &str = "the depth (--switches \"--max-depth N\") or the size";

/// When the diff is coloured.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ColorWhen {
    /// When stdout is a terminal and `NO_COLOR` is unset or empty
    Auto,
    /// Always, into a file or a pipe too (`| less -R`)
    Always,
    /// Never
    Never,
}

/// The command line.
#[derive(clap::Parser, Debug)]
#[command(
    name = NAME,
    about = "Diff two lessons' tracers, name the switches the second adds, and render both \
             side by side with their difference",
    after_help = "The diff goes to stdout; the line about the switches and where the picture \
                  went, to stderr.\n\nExamples:\n  stagediff 03 04\n  \
                  stagediff 05 06 --switches \"--max-depth 2\"\n  \
                  stagediff 03 04 --scene scenes/lesson03_snell.toml\n  \
                  stagediff lesson01 lesson06 --out out/all.png --color never"
)]
pub struct Args {
    /// The first lesson (A): its number (3, 03) or its name (lesson03, lesson03_snell)
    #[arg(value_parser = parse_stage)]
    pub a: &'static Stage,
    /// The second lesson (B), the same way; it may come before A, or be A
    #[arg(value_parser = parse_stage)]
    pub b: &'static Stage,
    /// Write the two renders and their heat-map here, as one PNG [default:
    /// out/stagediff_AA_BB.png]
    #[arg(long, value_name = "FILE.png")]
    pub out: Option<PathBuf>,
    /// Render both lessons on this scene file [default: the later lesson's own,
    /// scenes/<later lesson>.toml]
    #[arg(long, value_name = "PATH")]
    pub scene: Option<PathBuf>,
    /// Render the later lesson (the higher number; B for a lesson against itself) with these
    /// of its switches on top of its defaults, e.g. --switches "--max-depth 2"
    #[arg(long, value_name = "SWITCHES", allow_hyphen_values = true)]
    pub switches: Option<String>,
    /// Width of each render in pixels
    #[arg(long, default_value_t = 480, allow_negative_numbers = true,
          value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub width: u32,
    /// Height of each render in pixels
    #[arg(long, default_value_t = 270, allow_negative_numbers = true,
          value_parser = clap::value_parser!(u32).range(1..=16384))]
    pub height: u32,
    /// Colour the diff: `auto` when stdout is a terminal and NO_COLOR is unset or empty
    #[arg(long, value_enum, default_value_t = ColorWhen::Auto)]
    pub color: ColorWhen,
    /// Refuse to start when either render is estimated (from a sample of its pixels) to cast
    /// more rays than this
    #[arg(long, value_name = "RAYS", default_value_t = MAX_RAYS,
          value_parser = number_in(1.0f64, 1.0e30))]
    pub max_rays: f64,
}

/// Whether the diff is coloured: `always` and `never` say so; `auto` colours a terminal,
/// unless `NO_COLOR` holds something (<https://no-color.org>: set and not empty).
pub fn use_colour(when: ColorWhen, stdout_is_terminal: bool, no_color: Option<&OsStr>) -> bool {
    match when {
        ColorWhen::Always => true,
        ColorWhen::Never => false,
        ColorWhen::Auto => stdout_is_terminal && no_color.is_none_or(OsStr::is_empty),
    }
}

/// Where the picture goes without `--out`: `out/stagediff_03_04.png`.
pub fn default_out(a: &Stage, b: &Stage) -> PathBuf {
    Path::new("out").join(format!(
        "{NAME}_{}_{}.png",
        a.number_text(),
        b.number_text()
    ))
}

/// What is said when the two tracers are the same.
pub fn same_tracer_line(a: &Stage, b: &Stage) -> String {
    format!(
        "{} and {}: the same tracer, the diff is empty",
        a.name, b.name
    )
}

/// Refuses renders larger than a lesson would make: more than [`MAX_PIXELS`] pixels.
pub fn check_size(width: u32, height: u32) -> Result<(), BadInput> {
    let pixels = u64::from(width) * u64::from(height);
    if pixels > MAX_PIXELS {
        return Err(BadInput(format!(
            "--width x --height is {pixels} pixels; at most {MAX_PIXELS} (8192 x 8192)"
        )));
    }
    Ok(())
}

/// Runs `stagediff` with `args`: everything it can refuse is refused before it renders.
pub fn run(args: Args) -> Result<()> {
    let Args {
        a,
        b,
        out,
        scene,
        switches,
        width,
        height,
        color,
        max_rays,
    } = args;
    check_size(width, height)?;
    let out = out.unwrap_or_else(|| default_out(a, b));
    // The extension first: the shared check would offer `.exr`, which a picture cannot be.
    if !matches!(OutputFormat::from_path(&out), Ok(OutputFormat::Png)) {
        return Err(BadInput(format!(
            "--out: {NAME} draws a picture, so {} must end in .png",
            display_path(&out)
        ))
        .into());
    }
    check_output_path(&out).map_err(|err| BadInput(format!("--out: {err}")))?;

    let coloured = use_colour(
        color,
        std::io::stdout().is_terminal(),
        std::env::var_os("NO_COLOR").as_deref(),
    );
    let diff = diff::unified(a.path, b.path, a.source, b.source, coloured);
    let switch_line = summary(
        a.name,
        b.name,
        &switch_changes(&a.switches(), &b.switches()),
    );

    // The later lesson takes the switches, and gives the scene: its idea is the one shown.
    let b_is_later = b.number >= a.number;
    let (a_setup, b_setup) = if b_is_later {
        (a.setup(None, "A")?, b.setup(switches.as_deref(), "B")?)
    } else {
        (a.setup(switches.as_deref(), "A")?, b.setup(None, "B")?)
    };
    let scene = scene.unwrap_or_else(|| if b_is_later { b } else { a }.default_scene());
    let loaded = load_scene(&scene)?;

    let renderer = Renderer::new(None)?.reporting_progress(NAME);
    let settings = RenderSettings {
        width,
        height,
        spp: 1,
    };
    // Both estimated, and either refused, before either renders.
    let sides = [("A", a, &a_setup), ("B", b, &b_setup)];
    let mut estimates = Vec::with_capacity(2);
    for (letter, stage, setup) in sides {
        let estimate = setup.estimate(&loaded, settings, &renderer);
        let name = label(letter, stage, setup);
        // As the lessons refuse (`>=` would refuse an estimate of exactly --max-rays, which no
        // sample of a render lands on: an equivalent mutant in effect).
        if estimate.rays > max_rays {
            let refused = TooCostly::new(estimate, max_rays)
                .of(format!("{name}: this render"))
                .lowering(LEVERS);
            return Err(refused.into());
        }
        estimates.push((name, estimate));
    }
    for (name, estimate) in &estimates {
        announce(&format!("{NAME}: {name}"), estimate);
    }
    let (a_frame, b_frame) = (
        a_setup.render(&loaded, settings, &renderer, &estimates[0].1),
        b_setup.render(&loaded, settings, &renderer, &estimates[1].1),
    );
    let (a_shown, b_shown) = (Shown::new(&a_frame), Shown::new(&b_frame));
    let measured = difference(&a_shown, &b_shown, a.name, b.name);
    let heat = format!(
        "|A - B|: {:.2} % of pixels differ",
        100.0 * measured.frac_differ
    );
    let picture = side_by_side(
        &a_shown,
        &b_shown,
        &measured,
        [&label("A", a, &a_setup), &label("B", b, &b_setup), &heat],
    );
    // The picture first: a stdout that cannot take the diff loses the diff only.
    write_png(&picture, &out)?;

    let printed = print_lines(&diff);
    common::note!("{switch_line}");
    if diff.is_empty() {
        common::note!("{}", same_tracer_line(a, b));
    }
    common::note!("{NAME}: both lessons on {}", display_path(&scene));
    if measured.frac_differ == 0.0 && switches.is_none() && a.number != b.number {
        common::note!("{}", same_picture_line(if b_is_later { b } else { a }));
    }
    common::note!("{NAME}: wrote {}", display_path(&out));
    printed
}

/// A picture's label: its letter, its lesson, and the switches it was given on top of the
/// lesson's defaults, if any: `B: lesson06_ray_depth --max-depth 2`.
pub fn label(letter: &str, stage: &Stage, setup: &Setup) -> String {
    match &setup.switches {
        Some(switches) => format!("{letter}: {} {switches}", stage.name),
        None => format!("{letter}: {}", stage.name),
    }
}

/// What is said when two lessons render the same picture (lesson 06's defaults are lesson
/// 05's): the later one's switches show what it adds.
pub fn same_picture_line(later: &Stage) -> String {
    format!(
        "{NAME}: the same picture with default switches; --switches \"...\" sets {}'s",
        later.name
    )
}

/// The program: parse, run, and report an error as `error: ...` with the exit code of every
/// lesson (2 for bad input, which clap's own errors are too; 1 for anything else).
pub fn main() -> ExitCode {
    common::console::hold_standard_streams();
    let args = match <Args as clap::Parser>::try_parse() {
        Ok(args) => args,
        Err(err) => common::console::exit_on_flag_error(err),
    };
    // Interrupted, a run leaves no `.partial` file behind.
    if let Err(err) = remove_temporary_files_on_signals() {
        common::note!("warning: {err:#}; an interrupted run may leave a .partial file");
    }
    match run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            common::note!("error: {err:#}");
            ExitCode::from(exit_code(&err))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::OsString;

    #[test]
    fn colour_is_for_terminals_unless_no_color_says_otherwise() {
        let set = OsString::from("1");
        let empty = OsString::new();
        assert!(use_colour(ColorWhen::Auto, true, None));
        assert!(use_colour(ColorWhen::Auto, true, Some(&empty)));
        assert!(!use_colour(ColorWhen::Auto, true, Some(&set)));
        assert!(!use_colour(ColorWhen::Auto, false, None));
        assert!(use_colour(ColorWhen::Always, false, Some(&set)));
        assert!(!use_colour(ColorWhen::Never, true, None));
    }

    #[test]
    fn a_render_may_be_as_large_as_a_lesson_s_and_no_larger() {
        assert!(check_size(8192, 8192).is_ok());
        assert!(check_size(16384, 4096).is_ok());
        assert!(check_size(1, 1).is_ok());
        let refused = check_size(8192, 8193).unwrap_err();
        assert_eq!(
            refused.to_string(),
            "--width x --height is 67117056 pixels; at most 67108864 (8192 x 8192)"
        );
    }

    #[test]
    fn the_picture_is_named_after_both_lessons_in_their_order() {
        let (three, four) = (&stage::STAGES[2], &stage::STAGES[3]);
        assert_eq!(
            default_out(three, four),
            Path::new("out/stagediff_03_04.png")
        );
        assert_eq!(
            default_out(four, three),
            Path::new("out/stagediff_04_03.png")
        );
    }
}
