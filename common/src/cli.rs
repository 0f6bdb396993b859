//! The command line every lesson shares, and what a run does with it.

use std::ffi::OsString;
use std::fmt;
use std::path::Path;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::parser::ValueSource;
use clap::{CommandFactory, FromArgMatches};
use serde::Serialize;

use crate::args::CommonArgs;
use crate::compare::Shown;
use crate::console::{print_lines, printable};
use crate::image_io::{
    OutputFormat, check_output_path, remove_temporary_files_on_signals, write_frame, write_png,
};
use crate::lesson::{
    Lab, Lesson, RunContext, announce, default_scene, display_path, estimate_lesson,
    render_lesson_estimated, render_lesson_within,
};
use crate::render::{Frame, RenderSettings, Renderer, TooCostly};
use crate::scene::Scene;
use crate::scene_file::SceneError;
use crate::stats::RayStats;
use crate::window;

/// The largest image a run may ask for: 8192 × 8192 pixels (about 900 MB of frame).
pub const MAX_PIXELS: u64 = 8192 * 8192;

/// A lesson's whole command line: the shared flags plus the lesson's switches.
#[derive(clap::Parser, Clone, Debug)]
pub struct Cli<L: Lesson> {
    #[command(flatten)]
    pub common: CommonArgs,
    #[command(flatten)]
    pub lesson: L,
    /// The flags of the lesson's instruments (`lab/`).
    #[command(flatten)]
    pub lab: L::Lab,
    /// The flags set on the command line, by id (a switch's field name): the window keeps
    /// these as set where a lesson would start it otherwise ([`Lesson::for_window`]).
    #[arg(skip)]
    pub given: Vec<String>,
    /// The arguments this was parsed from, program name first: `--compare` parses them again
    /// with its switches on top. (Empty for a `Cli` made otherwise: B then starts from the
    /// defaults.)
    #[arg(skip)]
    pub argv: Vec<OsString>,
}

/// An error in what the user asked for (exit code 2), as opposed to a failure of the program
/// (exit code 1).
#[derive(Debug)]
pub struct BadInput(pub String);

impl fmt::Display for BadInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for BadInput {}

/// 2 when the error is bad input (a scene file, a flag's value, a render refused for its cost
/// before it started), 1 otherwise.
pub fn exit_code(err: &anyhow::Error) -> u8 {
    let bad_input = err
        .chain()
        .any(|cause| cause.is::<BadInput>() || cause.is::<SceneError>() || cause.is::<TooCostly>());
    if bad_input { 2 } else { 1 }
}

/// The `clap` command for lesson `L`, with its name, title and keys.
pub fn command<L: Lesson>() -> clap::Command {
    let mut keys = String::from("Keys in the window:\n");
    for binding in L::keys() {
        keys += &format!("  {:<9} {}\n", binding.label, binding.action);
    }
    for binding in window::COMMON_KEYS {
        keys += &format!("  {:<9} {}\n", binding.label, binding.action);
    }
    Cli::<L>::command()
        .name(L::NAME)
        .bin_name(L::NAME)
        .about(L::TITLE)
        .after_help(keys)
        // `--ior -1` is a value out of range, to be told so by the flag's own check, not an
        // unknown flag `-1`.
        .mut_args(|arg| {
            if arg.get_action().takes_values() {
                arg.allow_negative_numbers(true)
            } else {
                arg
            }
        })
}

/// Parses a lesson's command line (the first item is the program name).
pub fn parse<L: Lesson, I, T>(args: I) -> Result<Cli<L>, clap::Error>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    parse_with(command::<L>(), args)
}

/// [`parse`] by `command` (lesson `L`'s, restyled).
fn parse_with<L: Lesson, I, T>(command: clap::Command, args: I) -> Result<Cli<L>, clap::Error>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let argv: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let matches = command.try_get_matches_from(&argv)?;
    let mut cli = Cli::<L>::from_arg_matches(&matches)?;
    // clap's `requires` lets `--json` pass beside a flag that `--explain` conflicts with
    // (`--out`, `--stats`, `--compare`), where it would be ignored.
    if cli.common.json && cli.common.explain.is_none() {
        return Err(self::command::<L>().error(
            clap::error::ErrorKind::MissingRequiredArgument,
            "--json goes with --explain X,Y (it prints the ray tree as JSON); \
             it changes nothing else",
        ));
    }
    cli.given = matches
        .ids()
        .filter(|id| matches.value_source(id.as_str()) == Some(ValueSource::CommandLine))
        .map(|id| id.to_string())
        .collect();
    cli.argv = argv;
    Ok(cli)
}

/// The lesson B of `--compare SWITCHES`: the command line `argv` again, with `switches` (split
/// at white space) on top, a switch given twice taking its later value. Only the lesson's own
/// switches may be given: a shared flag (`--width`) or an instrument's (`--chart`) would make
/// B another kind of run, and is bad input.
pub fn compare_switches<L: Lesson>(argv: &[OsString], switches: &str) -> Result<L> {
    switches_given::<L>("--compare", "B", argv, switches)
}

/// The lesson `argv` gives (nothing: its defaults) with `switches` on top, as
/// [`compare_switches`] makes it, for the flag `flag` that gives them to the picture `whose`
/// (`"B"`): its messages name both.
pub fn switches_given<L: Lesson>(
    flag: &str,
    whose: &str,
    argv: &[OsString],
    switches: &str,
) -> Result<L> {
    let extra: Vec<&str> = switches.split_whitespace().collect();
    // Escaped once, here, and quoted as given (a quote inside stays a quote): the message is
    // one line, whatever the switches hold.
    let echo = printable(switches).replace('\n', "\\n");
    let bad = |why: String| BadInput(format!("{flag} \"{echo}\": {why}"));
    if extra.is_empty() {
        return Err(bad(format!(
            "give the switches {whose} changes, e.g. {flag} \"--tir off\""
        ))
        .into());
    }
    let alone = parse_with::<L, _, _>(
        plain(command::<L>()),
        std::iter::once(L::NAME).chain(extra.iter().copied()),
    )
    .map_err(|err| bad(clap_message(&err)))?;
    let shared = flag_ids(<CommonArgs as clap::Args>::augment_args(
        clap::Command::new("shared"),
    ));
    let lab = flag_ids(<L::Lab as clap::Args>::augment_args(clap::Command::new(
        "lab",
    )));
    if let Some(given) = alone
        .given
        .iter()
        .find(|id| shared.contains(id) || lab.contains(id))
    {
        let given = given.replace('_', "-");
        return Err(bad(format!(
            "--{given} is not a switch: {whose} may change the switches only"
        ))
        .into());
    }
    let mut args = if argv.is_empty() {
        vec![OsString::from(L::NAME)]
    } else {
        argv.to_vec()
    };
    args.extend(extra.iter().map(OsString::from));
    let matches = plain(command::<L>())
        .args_override_self(true)
        .try_get_matches_from(args)
        .map_err(|err| bad(clap_message(&err)))?;
    let cli = Cli::<L>::from_arg_matches(&matches).map_err(|err| bad(clap_message(&err)))?;
    Ok(cli.lesson)
}

/// `command` with no colours or bold in its messages: what [`clap_message`] reads is then
/// clap's words and the user's text only.
fn plain(command: clap::Command) -> clap::Command {
    command.styles(clap::builder::Styles::plain())
}

/// A `clap` message as one line, without its "error: ", its usage and its pointer to
/// `--help`, but with the rest (the possible values, a tip): "invalid value 'nope' for
/// '--fresnel <FRESNEL>'; [possible values: exact, schlick, schlick-naive]". Read with the
/// user's text as given (clap's plain text would drop an escape sequence in it, with what
/// follows), for the caller to escape once.
fn clap_message(err: &clap::Error) -> String {
    let rendered = err.render().ansi().to_string();
    let lines: Vec<&str> = rendered
        .lines()
        .map(str::trim)
        .filter(|line| !line.is_empty())
        .filter(|line| !line.starts_with("Usage:") && !line.starts_with("For more information"))
        .map(|line| line.strip_prefix("error: ").unwrap_or(line))
        .collect();
    printable(&lines.join("; ")).into_owned()
}

/// The ids of the flags of `command`.
fn flag_ids(command: clap::Command) -> Vec<String> {
    command
        .get_arguments()
        .map(|arg| arg.get_id().to_string())
        .collect()
}

/// What `b`'s description says that `a`'s does not, and what `a`'s says in those places
/// ("fresnel exact", "fresnel schlick"): the labels of a comparison.
pub fn changed_switches(a: &str, b: &str) -> (String, String) {
    let (a_items, b_items): (Vec<&str>, Vec<&str>) =
        (a.split(", ").collect(), b.split(", ").collect());
    let (mut was, mut now) = (Vec::new(), Vec::new());
    for (x, y) in a_items.iter().zip(&b_items) {
        if x != y {
            was.push(*x);
            now.push(*y);
        }
    }
    if now.is_empty() {
        return (
            "the same switches".to_string(),
            "the same switches".to_string(),
        );
    }
    (was.join(", "), now.join(", "))
}

/// `--compare`: estimates A and B, refusing either past `--max-rays` (naming it) before
/// anything is rendered, renders them, writes them side by side with their heat-map and
/// prints how they differ. `switches` are B's, as given.
fn run_compare<L: Lesson>(
    (lesson, b, switches): (&L, &L, &str),
    scene: &Scene,
    context: &RunContext<'_>,
    out: &Path,
) -> Result<()> {
    let (settings, renderer) = (context.settings, context.renderer);
    let b_switches = switches.split_whitespace().collect::<Vec<_>>().join(" ");
    let sides = [
        (lesson, "A".to_string()),
        (b, format!("B ({})", printable(&b_switches))),
    ];
    let mut estimates = Vec::with_capacity(2);
    for (side, name) in &sides {
        let estimate = estimate_lesson(*side, scene, settings, renderer);
        if estimate.rays > context.common.max_rays {
            let refused = TooCostly::new(estimate, context.common.max_rays);
            return Err(refused.of(format!("{name}: this render")).into());
        }
        estimates.push(estimate);
    }
    for ((side, name), estimate) in sides.iter().zip(&estimates) {
        announce(
            &format!("{}: {name} [{}]", L::NAME, side.describe()),
            estimate,
        );
    }
    let a_frame = render_lesson_estimated(lesson, scene, settings, renderer, &estimates[0]);
    let b_frame = render_lesson_estimated(b, scene, settings, renderer, &estimates[1]);
    let (a_label, b_label) = changed_switches(&lesson.describe(), &b.describe());
    let (a_shown, b_shown) = (Shown::new(&a_frame), Shown::new(&b_frame));
    let difference = crate::compare::difference(&a_shown, &b_shown, &a_label, &b_label);
    let heat = format!(
        "|A - B|: {:.2} % of pixels differ",
        100.0 * difference.frac_differ
    );
    let picture = crate::compare::side_by_side(
        &a_shown,
        &b_shown,
        &difference,
        [&format!("A: {a_label}"), &format!("B: {b_label}"), &heat],
    );
    write_png(&picture, out)?;
    crate::note!("{}: wrote {}", L::NAME, display_path(out));
    let line = serde_json::to_string(&difference).context("cannot write the comparison")?;
    print_lines([crate::console::json_text(&line)])
}

/// A lesson's `main`: parse, run, and report an error as `error: ...` with the right exit
/// code (no backtrace, whatever `RUST_BACKTRACE` says).
pub fn main<L: Lesson>() -> ExitCode {
    crate::console::hold_standard_streams();
    let cli = match parse::<L, _, _>(std::env::args_os()) {
        Ok(cli) => cli,
        Err(err) => crate::console::exit_on_flag_error(err),
    };
    // Interrupted (Ctrl-C, `kill`), a run leaves no `.partial` file behind.
    if let Err(err) = remove_temporary_files_on_signals() {
        crate::note!("warning: {err:#}; an interrupted run may leave a .partial file");
    }
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            crate::note!("error: {err:#}");
            ExitCode::from(exit_code(&err))
        }
    }
}

/// Runs a lesson: in a window when there is a display and no `--out` or `--no-window`,
/// otherwise once to a file.
pub fn run<L: Lesson>(cli: Cli<L>) -> Result<()> {
    let Cli {
        common,
        lesson,
        lab,
        given,
        argv,
    } = cli;
    let scene_path = common.scene.clone().unwrap_or_else(default_scene::<L>);
    let pixels = common.width as u64 * common.height as u64;
    if pixels > MAX_PIXELS {
        return Err(BadInput(format!(
            "--width x --height is {pixels} pixels; at most {MAX_PIXELS} (8192 x 8192)"
        ))
        .into());
    }
    crate::progress::set_quiet(common.quiet);
    let mut renderer = Renderer::new(common.threads.map(|t| t as usize))?;
    if !common.quiet {
        renderer = renderer.reporting_progress(L::NAME);
    }
    let settings = RenderSettings {
        width: common.width,
        height: common.height,
        spp: common.spp,
    };
    let context = RunContext::new(scene_path.clone(), settings, &renderer, &common);
    if let Some(switches) = &common.compare {
        // Checked before the scene is read or anything rendered.
        let b = compare_switches::<L>(&argv, switches)?;
        refuse_lab_flags::<L>(&given, "--compare")?;
        if common.stats {
            return Err(BadInput(
                "--stats does not go with --compare, which prints its own line".to_string(),
            )
            .into());
        }
        let out = common
            .out
            .clone()
            .unwrap_or_else(|| Path::new("out").join(format!("{}_compare.png", L::NAME)));
        if check_output_path(&out).map_err(|err| BadInput(format!("--out: {err}")))?
            != OutputFormat::Png
        {
            return Err(BadInput(format!(
                "--out: --compare draws a picture, so {} must end in .png",
                display_path(&out)
            ))
            .into());
        }
        let scene = context.scene()?;
        lesson.introduce(&lesson.prepare_scene(scene));
        return run_compare((&lesson, &b, switches), scene, &context, &out);
    }
    if let Some(pixel) = common.explain {
        refuse_lab_flags::<L>(&given, "--explain")?;
        let scene = context.scene()?;
        lesson.introduce(&lesson.prepare_scene(scene));
        if settings.spp > 1 {
            crate::note!(
                "{}: --explain traces one sample, at the pixel's centre (not the {} of --spp)",
                L::NAME,
                settings.spp
            );
        }
        let explanation = crate::explain::explain_reporting(
            &lesson,
            scene,
            settings,
            pixel,
            common.max_rays,
            L::NAME,
            !common.quiet,
        )
        .map_err(|err| BadInput(format!("--explain: {err}")))?;
        if common.json {
            return print_lines([explanation.to_json_line()]);
        }
        return print_lines([explanation.to_string().trim_end()]);
    }
    if let Some(result) = lab.run(&lesson, &context) {
        return result;
    }
    let scene = context.scene()?;
    let out = common
        .out
        .clone()
        .unwrap_or_else(|| Path::new("out").join(format!("{}.png", L::NAME)));
    check_output_path(&out).map_err(|err| BadInput(format!("--out: {err}")))?;
    lesson.introduce(&lesson.prepare_scene(scene));

    if common.out.is_none() && !common.no_window {
        let shown = window::run(
            window_switches(&lesson, &given),
            scene,
            settings,
            &renderer,
            window::Options {
                show_acne: common.show_acne,
                max_rays: common.max_rays,
                save_path: &out,
                ui_scale: common.ui_scale,
            },
        )?;
        if let Some((frame, lesson)) = shown {
            if common.stats {
                print_stats(&lesson, &frame, &scene_path, &renderer)?;
            }
            return Ok(());
        }
        // No display: render to a file instead.
    }
    let frame = render_lesson_within(&lesson, scene, settings, &renderer, common.max_rays)?;
    write_frame(&frame, &out, common.show_acne)?;
    crate::note!("{}: wrote {}", L::NAME, display_path(&out));
    if common.stats {
        print_stats(&lesson, &frame, &scene_path, &renderer)?;
    }
    Ok(())
}

/// Refuses an instrument's flag among `given` (the ids of the flags set) beside `mode`, which
/// runs instead of any instrument.
fn refuse_lab_flags<L: Lesson>(given: &[String], mode: &str) -> Result<()> {
    let lab_flags = flag_ids(<L::Lab as clap::Args>::augment_args(clap::Command::new(
        "lab",
    )));
    match given.iter().find(|id| lab_flags.contains(id)) {
        Some(flag) => {
            let flag = flag.replace('_', "-");
            Err(BadInput(format!("--{flag} does not go with {mode}")).into())
        }
        None => Ok(()),
    }
}

/// The switches a window starts with: `lesson` as [`Lesson::for_window`] changes it, where
/// `given` (the ids of the flags set on the command line, [`Cli::given`]) keeps a switch as set.
pub fn window_switches<L: Lesson>(lesson: &L, given: &[String]) -> L {
    let mut windowed = lesson.clone();
    windowed.for_window(&|field| given.iter().any(|flag| flag == L::field_id(field)));
    windowed
}

/// Loads a scene, marking a failure as bad input.
pub fn load_scene(path: &Path) -> Result<Scene> {
    Scene::load(path)
        .map_err(anyhow::Error::new)
        .context("bad scene")
}

/// The `--stats` line.
#[derive(Serialize, Debug)]
pub struct StatsReport {
    pub lesson: String,
    pub switches: String,
    pub scene: String,
    pub width: u32,
    pub height: u32,
    pub spp: u32,
    pub threads: usize,
    pub seconds: f64,
    /// Rays cast, by kind, and `total`.
    pub rays: RayStats,
    /// Rays cast at each depth (index = depth: 0 for camera rays; a shadow ray counts one
    /// deeper than the ray whose hit it leaves), up to the deepest one cast.
    pub rays_by_depth: Vec<u64>,
    pub self_hits: u64,
    /// Rays that met a surface beyond the critical angle (lessons 03 and 04).
    pub tir_events: u64,
    /// Rays a bounce would have spawned past a depth limit, never cast (lesson 06).
    pub out_of_depth: u64,
    /// Rays a bounce would have spawned below `--min-weight`, never cast (lesson 06).
    pub below_min_weight: u64,
    /// Rays a bounce would have spawned with a factor of exactly 0, which could add nothing,
    /// never cast (lessons 05 and 06).
    pub zero_weight: u64,
    /// Rays cast inside more than 8 media at once, the outermost forgotten (a nesting the
    /// scene loader could not see).
    pub forgotten_media: u64,
    pub acne_pixels: usize,
    pub nan_pixels: usize,
    pub mrays_per_s: f64,
}

impl StatsReport {
    pub fn new<L: Lesson>(lesson: &L, frame: &Frame, scene: &Path, renderer: &Renderer) -> Self {
        StatsReport {
            lesson: L::NAME.to_string(),
            switches: lesson.describe(),
            // The one text from outside in the line (JSON leaves C1 controls as they are).
            scene: printable(&display_path(scene)).into_owned(),
            width: frame.width,
            height: frame.height,
            spp: frame.spp,
            threads: renderer.threads(),
            seconds: frame.seconds,
            rays: frame.stats,
            rays_by_depth: frame.stats.depths().to_vec(),
            self_hits: frame.stats.self_hits,
            tir_events: frame.stats.total_internal_reflections,
            out_of_depth: frame.stats.out_of_depth,
            below_min_weight: frame.stats.below_min_weight,
            zero_weight: frame.stats.zero_weight,
            forgotten_media: frame.stats.forgotten_media,
            acne_pixels: frame.acne_pixels(),
            nan_pixels: frame.nan_pixels(),
            mrays_per_s: frame.mrays_per_second(),
        }
    }
}

/// Prints the `--stats` line; a stdout that cannot take it is an error (the image is written
/// already).
fn print_stats<L: Lesson>(
    lesson: &L,
    frame: &Frame,
    scene: &Path,
    renderer: &Renderer,
) -> Result<()> {
    let report = StatsReport::new(lesson, frame, scene, renderer);
    let line = serde_json::to_string(&report).context("cannot write the statistics")?;
    print_lines([crate::console::json_text(&line)])
}
