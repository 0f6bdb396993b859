//! Hostile input that only a real process can be given: a standard output that is full or
//! closed, control characters on the way to a terminal, a render that would run for days, and
//! the largest environment map the workbook documents, with what it costs in memory; and what
//! `--explain` prints, against the EXR the same command line writes.
//!
//! The test binary is also every lesson: with `WORKBOOK_HOSTILE_LESSON` set to a lesson's
//! name it runs that lesson's `main`, so each process under test is the real lesson code.
//! With `WORKBOOK_HOSTILE_MAP` set it loads that environment map and prints its peak memory.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

/// One check: `Err` says what went wrong.
type Check = fn() -> Result<(), String>;

const LESSON_VAR: &str = "WORKBOOK_HOSTILE_LESSON";
const MAP_VAR: &str = "WORKBOOK_HOSTILE_MAP";

fn main() -> ExitCode {
    if let Some(lesson) = std::env::var_os(LESSON_VAR) {
        return match lesson.to_str() {
            Some("lesson01_mirror") => common::cli::main::<lesson01_mirror::Switches>(),
            Some("lesson02_epsilon") => common::cli::main::<lesson02_epsilon::Switches>(),
            Some("lesson03_snell") => common::cli::main::<lesson03_snell::Switches>(),
            Some("lesson04_tir") => common::cli::main::<lesson04_tir::Switches>(),
            Some("lesson05_fresnel") => common::cli::main::<lesson05_fresnel::Switches>(),
            Some("lesson06_ray_depth") => common::cli::main::<lesson06_ray_depth::Switches>(),
            _ => ExitCode::from(3),
        };
    }
    if let Some(map) = std::env::var_os(MAP_VAR) {
        return load_map_and_report_peak(Path::new(&map));
    }
    let checks: [(&str, Check); 17] = [
        (
            "every lesson's --stats into a full disk or a closed pipe",
            stats_into_a_full_or_closed_stdout,
        ),
        ("--table into a closed pipe", table_into_a_closed_pipe),
        (
            "--chart and --sweep into a full disk keep their charts",
            charts_survive_a_full_stdout,
        ),
        (
            "a render of days is refused before it starts",
            a_render_of_days_is_refused_at_once,
        ),
        (
            "a long render says how far it has got",
            a_long_render_reports_its_progress,
        ),
        (
            "a glass cluster and two deep renders are announced before they start",
            long_renders_are_announced,
        ),
        (
            "an instrument's progress line speaks for all its renders",
            an_instruments_progress_speaks_for_the_whole,
        ),
        (
            "on a terminal a long render draws a bar, and --quiet none",
            a_long_render_on_a_terminal_draws_a_bar,
        ),
        (
            "no control character reaches the terminal, and lessons 04-06 list critical angles",
            control_characters_are_escaped_on_stderr,
        ),
        ("a full stderr stops nothing", a_full_stderr_stops_nothing),
        (
            "a 16384 x 8192 map loads, at about its own size in memory",
            the_largest_map_loads_at_its_own_size,
        ),
        (
            "a NaN texel is refused with exit code 2",
            a_nan_texel_is_refused,
        ),
        (
            "a folder without write permission is refused, to root as well",
            a_folder_without_write_permission_is_refused,
        ),
        (
            "every lesson's --explain: one ray a line, its JSON the EXR's own value",
            explain_prints_the_tree_the_exr_agrees_with,
        ),
        (
            "a flag error quotes the value it refused escaped",
            a_flag_error_escapes_the_value_it_quotes,
        ),
        (
            "--stats with no standard output at all (>&-) is an error",
            stats_with_stdout_shut_is_an_error,
        ),
        (
            "--json without --explain is refused",
            json_without_explain_is_refused,
        ),
    ];
    let (mut passed, mut failed) = (0, 0);
    for (name, check) in checks {
        let start = Instant::now();
        match check() {
            Ok(()) => {
                println!(
                    "hostile: {name} ... ok ({:.1} s)",
                    start.elapsed().as_secs_f64()
                );
                passed += 1;
            }
            Err(why) => {
                println!("hostile: {name} ... FAILED: {why}");
                failed += 1;
            }
        }
    }
    println!("{passed} passed, {failed} failed");
    if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

const LESSONS: [&str; 6] = [
    "lesson01_mirror",
    "lesson02_epsilon",
    "lesson03_snell",
    "lesson04_tir",
    "lesson05_fresnel",
    "lesson06_ray_depth",
];

/// A fresh, empty folder for one check's files.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("workbook-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a scratch folder");
    dir
}

/// What a lesson process did.
struct Outcome {
    code: Option<i32>,
    stdout: Vec<u8>,
    stderr: String,
    took: Duration,
}

/// How a lesson process's standard output is connected.
#[derive(Clone, Copy)]
enum Stdout {
    /// Read whole by the test.
    Captured,
    /// `/dev/full`: every write fails with ENOSPC.
    Full,
    /// A pipe whose reading end is closed before the lesson writes: EPIPE.
    Closed,
    /// No standard output at all: descriptor 1 closed before the lesson starts (`>&-`).
    Shut,
}

/// Runs `lesson` with `args`, stdout as `stdout` and stderr `/dev/full` when `stderr_full`.
fn run_lesson(lesson: &str, args: &[&str], stdout: Stdout, stderr_full: bool) -> Outcome {
    let mut command = Command::new(std::env::current_exe().expect("the test binary"));
    command
        .args(args)
        .env(LESSON_VAR, lesson)
        .env("DISPLAY", "")
        .env("WAYLAND_DISPLAY", "")
        .stdin(Stdio::null());
    command.stdout(match stdout {
        Stdout::Captured => Stdio::piped(),
        // Its reading end closed before the process starts: a process quick enough to write
        // before this side could close it must still find it closed.
        Stdout::Closed => {
            let (reader, writer) = std::io::pipe().expect("a pipe");
            drop(reader);
            Stdio::from(writer)
        }
        Stdout::Full => Stdio::from(std::fs::File::create("/dev/full").expect("/dev/full")),
        Stdout::Shut => Stdio::inherit(),
    });
    if let Stdout::Shut = stdout {
        // SAFETY: between fork and exec, `close` is async-signal-safe.
        unsafe {
            std::os::unix::process::CommandExt::pre_exec(&mut command, || {
                libc::close(1);
                Ok(())
            });
        }
    }
    command.stderr(if stderr_full {
        Stdio::from(std::fs::File::create("/dev/full").expect("/dev/full"))
    } else {
        Stdio::piped()
    });
    let start = Instant::now();
    let mut child = command.spawn().expect("the lesson starts");
    let mut out = Vec::new();
    match stdout {
        Stdout::Captured => {
            let _ = child.stdout.take().expect("piped").read_to_end(&mut out);
        }
        Stdout::Closed | Stdout::Full | Stdout::Shut => {}
    }
    let mut stderr = String::new();
    if let Some(mut pipe) = child.stderr.take() {
        let _ = pipe.read_to_string(&mut stderr);
    }
    let status = child.wait().expect("the lesson ends");
    Outcome {
        code: status.code(),
        stdout: out,
        stderr,
        took: start.elapsed(),
    }
}

/// The exit code and the one-line `error:` a failed write to stdout must give, and no panic.
fn refused_write(what: &str, outcome: &Outcome) -> Result<(), String> {
    let said = format!(
        "{what}: exit {:?}, stderr:\n{}",
        outcome.code, outcome.stderr
    );
    if outcome.code != Some(1) {
        return Err(format!("expected exit 1. {said}"));
    }
    if !outcome
        .stderr
        .contains("error: cannot write to standard output")
    {
        return Err(format!("no `error:` line about stdout. {said}"));
    }
    if outcome.stderr.contains("panicked") {
        return Err(format!("a panic. {said}"));
    }
    Ok(())
}

/// `--explain X,Y` prints the tree one ray a line, indented two spaces a level; with `--json`
/// one object whose `value` is, to the bit, what the EXR of the same command line holds at
/// that pixel, with as many rays as the text has lines. A pixel outside the image is exit 2;
/// a closed pipe, exit 1.
/// What `--explain` notes when `--spp` asks for more than the one sample it traces.
const ONE_SAMPLE: &str = "--explain traces one sample, at the pixel's centre (not the 4 of --spp)";

fn explain_prints_the_tree_the_exr_agrees_with() -> Result<(), String> {
    let dir = scratch("explain");
    let size = ["--width", "64", "--height", "36"];
    for lesson in LESSONS {
        let exr = dir.join(format!("{lesson}.exr"));
        let mut args = size.to_vec();
        args.extend(["--out", exr.to_str().expect("a UTF-8 path")]);
        let outcome = run_lesson(lesson, &args, Stdout::Captured, false);
        let image = image::open(&exr)
            .map_err(|err| format!("{lesson}: no EXR ({err}): {}", outcome.stderr))?
            .to_rgb32f();
        for (x, y) in [(32, 18), (10, 30), (50, 5)] {
            let pixel = format!("{x},{y}");
            let at = format!("{lesson} --explain {pixel}");
            let mut args = size.to_vec();
            args.extend(["--explain", &pixel]);
            let text = run_lesson(lesson, &args, Stdout::Captured, false);
            let text_out = String::from_utf8_lossy(&text.stdout).into_owned();
            if text.code != Some(0) || !text_out.starts_with(&format!("pixel {pixel}: ")) {
                return Err(format!(
                    "{at}: exit {:?}\n{text_out}{}",
                    text.code, text.stderr
                ));
            }
            if text.stderr.contains("--explain traces one sample") {
                return Err(format!(
                    "{at}: a note about --spp at 1 sample: {}",
                    text.stderr
                ));
            }
            let rays: Vec<&str> = text_out.lines().skip(2).collect();
            for line in &rays {
                let indent = line.len() - line.trim_start().len();
                let depth = line.trim_start().split([' ', ':']).nth(1).unwrap_or("");
                if depth != format!("d{}", indent / 2) || indent % 2 != 0 {
                    return Err(format!("{at}: not indented by depth: {line:?}"));
                }
            }
            args.push("--json");
            let json = run_lesson(lesson, &args, Stdout::Captured, false);
            let tree: serde_json::Value = serde_json::from_slice(&json.stdout)
                .map_err(|err| format!("{at} --json: {err}: {}", json.stderr))?;
            let value: Vec<f32> = (0..3)
                .map(|i| tree["value"][i].as_f64().unwrap_or(f64::NAN) as f32)
                .collect();
            let stored = image.get_pixel(x, y).0;
            if value
                .iter()
                .zip(stored)
                .any(|(a, b)| a.to_bits() != b.to_bits())
            {
                return Err(format!("{at}: value {value:?}, the EXR {stored:?}"));
            }
            if tree["pixel"] != serde_json::json!([x, y]) {
                return Err(format!("{at}: pixel {}", tree["pixel"]));
            }
            fn count(node: &serde_json::Value) -> usize {
                let children = node["children"]
                    .as_array()
                    .map_or(&[][..], |c| c.as_slice());
                1 + children.iter().map(count).sum::<usize>()
            }
            if count(&tree["tree"]) != rays.len() || tree["tree"]["kind"] != "camera" {
                return Err(format!(
                    "{at}: {} rays in JSON, {} lines",
                    count(&tree["tree"]),
                    rays.len()
                ));
            }
        }
        let mut args = size.to_vec();
        args.extend(["--explain", "64,0"]);
        let outside = run_lesson(lesson, &args, Stdout::Captured, false);
        if outside.code != Some(2) || !outside.stderr.contains("outside the 64x36 image") {
            return Err(format!(
                "{lesson} --explain 64,0: exit {:?}, {}",
                outside.code, outside.stderr
            ));
        }
        args.pop();
        args.push("1,1");
        let mut sampled = args.clone();
        sampled.extend(["--spp", "4"]);
        let note = run_lesson(lesson, &sampled, Stdout::Captured, false);
        if note.code != Some(0) || !note.stderr.contains(ONE_SAMPLE) {
            return Err(format!(
                "{lesson} --explain --spp 4 says nothing of it: {}",
                note.stderr
            ));
        }
        refused_write(
            &format!("{lesson} --explain, stdout closed"),
            &run_lesson(lesson, &args, Stdout::Closed, false),
        )?;
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

/// clap quotes a refused value as given: a title-setting OSC, a carriage return and a CSI
/// (U+009B) reach stderr escaped, with stderr a pipe and not a terminal, and the exit code is
/// clap's 2.
fn a_flag_error_escapes_the_value_it_quotes() -> Result<(), String> {
    for value in ["\u{1b}]0;X\u{7}1", "1\r2", "\u{9b}2J3"] {
        let outcome = run_lesson(
            "lesson01_mirror",
            &["--width", value],
            Stdout::Captured,
            false,
        );
        let said = format!(
            "--width {value:?}: exit {:?}, stderr {:?}",
            outcome.code, outcome.stderr
        );
        if outcome.code != Some(2) || !outcome.stderr.contains("--width") {
            return Err(said);
        }
        if has_control(&outcome.stderr)
            || !outcome.stderr.contains("\\u{") && !outcome.stderr.contains("\\r")
        {
            return Err(format!("not escaped: {said}"));
        }
    }
    Ok(())
}

/// `--json` beside `--out`, `--stats` or `--compare` and no `--explain`: exit 2, one line
/// saying it goes with `--explain`, nothing written.
fn json_without_explain_is_refused() -> Result<(), String> {
    let dir = scratch("json");
    let out = dir.join("x.png");
    let out = out.to_str().expect("a UTF-8 path");
    for with in [
        vec!["--out", out],
        vec!["--stats", "--out", out],
        vec!["--compare", "--reflections off", "--out", out],
    ] {
        let mut args = vec!["--json", "--width", "16", "--height", "9"];
        args.extend(&with);
        let outcome = run_lesson("lesson01_mirror", &args, Stdout::Captured, false);
        if outcome.code != Some(2)
            || !outcome.stderr.contains("--json goes with --explain")
            || !outcome.stdout.is_empty()
            || Path::new(out).exists()
        {
            return Err(format!(
                "{args:?}: exit {:?}, stdout {:?}, stderr {}",
                outcome.code,
                String::from_utf8_lossy(&outcome.stdout),
                outcome.stderr
            ));
        }
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

/// Started with descriptor 1 closed (`lesson01_mirror --stats >&-`), a lesson writes its image
/// and exits 1 saying the statistics could not be written, as into a full disk; a note on a
/// closed stderr is lost and nothing else.
fn stats_with_stdout_shut_is_an_error() -> Result<(), String> {
    let dir = scratch("shut");
    let out = dir.join("shut.png");
    let args = ["--width", "16", "--height", "9", "--stats", "--out"];
    let mut args = args.to_vec();
    args.push(out.to_str().expect("a UTF-8 path"));
    let outcome = run_lesson("lesson01_mirror", &args, Stdout::Shut, false);
    refused_write("--stats >&-", &outcome)?;
    if !outcome.stderr.contains("started with it closed") {
        return Err(format!(
            "does not say stdout was closed: {}",
            outcome.stderr
        ));
    }
    image::open(&out).map_err(|err| format!(">&-: no image: {err}"))?;
    // Lesson 05's table has a writer of its own, and says the same.
    let outcome = run_lesson("lesson05_fresnel", &["--table"], Stdout::Shut, false);
    refused_write("--table >&-", &outcome)?;
    if !outcome.stderr.contains("started with it closed") {
        return Err(format!(
            "--table does not say stdout was closed: {}",
            outcome.stderr
        ));
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

fn stats_into_a_full_or_closed_stdout() -> Result<(), String> {
    let dir = scratch("stats");
    for lesson in LESSONS {
        for (stdout, how) in [(Stdout::Full, "full"), (Stdout::Closed, "closed")] {
            let out = dir.join(format!("{lesson}-{how}.png"));
            let args = ["--width", "16", "--height", "9", "--stats", "--out"];
            let mut args = args.to_vec();
            args.push(out.to_str().expect("a UTF-8 path"));
            let outcome = run_lesson(lesson, &args, stdout, false);
            refused_write(&format!("{lesson} --stats, stdout {how}"), &outcome)?;
            // The image was written before the line that could not be.
            image::open(&out).map_err(|err| format!("{lesson}, stdout {how}: no image: {err}"))?;
        }
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

fn table_into_a_closed_pipe() -> Result<(), String> {
    let outcome = run_lesson(
        "lesson05_fresnel",
        &["--table", "--step", "0.001"],
        Stdout::Closed,
        false,
    );
    refused_write("--table, stdout closed", &outcome)?;
    let outcome = run_lesson("lesson05_fresnel", &["--table"], Stdout::Full, false);
    refused_write("--table, stdout full", &outcome)
}

/// A scene that renders in no time, for the instruments that render many times.
const TINY_SCENE: &str = r#"
[camera]
position = [0.0, 1.0, 4.0]
look_at  = [0.0, 1.0, 0.0]
vfov     = 40.0

[[light]]
position  = [0.0, 5.0, 5.0]
intensity = [1.0, 1.0, 1.0]

[[sphere]]
center   = [0.0, 1.0, 0.0]
radius   = 1.0
material = "glass"

[materials.glass]
kind = "dielectric"
ior  = 1.5
"#;

fn charts_survive_a_full_stdout() -> Result<(), String> {
    let dir = scratch("charts");
    // Nothing but a sky: every ray escapes, so the instruments' many renders take no time.
    let scene = dir.join("sky.toml");
    std::fs::write(
        &scene,
        "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nvfov = 40\n\
         [background]\nkind = \"constant\"\ncolor = [1, 1, 1]\n",
    )
    .map_err(|err| err.to_string())?;
    let scene = scene.to_str().expect("a UTF-8 path");
    let out = |name: &str| dir.join(name).to_str().expect("a UTF-8 path").to_string();
    let (fresnel, depth, sweep) = (out("f.png"), out("d.png"), out("s.png"));
    let runs = [
        (
            "lesson05_fresnel",
            vec!["--chart", "--scene", scene, "--out", &fresnel],
            vec!["f_curves.png", "f_errors.png", "f_speed.png"],
        ),
        (
            "lesson06_ray_depth",
            vec!["--chart", "--scene", scene, "--out", &depth],
            vec!["d_depth.png"],
        ),
        (
            "lesson02_epsilon",
            vec![
                "--sweep", "--width", "32", "--height", "18", "--out", &sweep,
            ],
            vec!["s.png"],
        ),
    ];
    for (lesson, args, charts) in runs {
        let outcome = run_lesson(lesson, &args, Stdout::Full, false);
        refused_write(&format!("{lesson} {}", args[0]), &outcome)?;
        for chart in charts {
            let path = dir.join(chart);
            let picture = image::open(&path)
                .map_err(|err| format!("{lesson}: {chart} is not written: {err}"))?;
            if picture.width() < 100 {
                return Err(format!("{lesson}: {chart} is {} wide", picture.width()));
            }
        }
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

fn a_render_of_days_is_refused_at_once() -> Result<(), String> {
    let dir = scratch("days");
    let out = dir.join("deep.png");
    let out = out.to_str().expect("a UTF-8 path");
    // 8.5e11 rays at the default size: days on two cores.
    let outcome = run_lesson(
        "lesson06_ray_depth",
        &["--max-depth", "63", "--out", out],
        Stdout::Captured,
        false,
    );
    let said = format!(
        "exit {:?} after {:?}:\n{}",
        outcome.code, outcome.took, outcome.stderr
    );
    if outcome.code != Some(2) || !outcome.stderr.contains("past --max-rays") {
        return Err(format!("not refused: {said}"));
    }
    if outcome.took > Duration::from_secs(10) {
        return Err(format!("refused, but only after {said}"));
    }
    if dir.join("deep.png").exists() {
        return Err("a refused render wrote its image".to_string());
    }
    // The same flag lets a cheap render through, and refuses it below its cost.
    let cheap = [
        "--max-depth",
        "2",
        "--width",
        "32",
        "--height",
        "18",
        "--out",
        out,
    ];
    let outcome = run_lesson("lesson06_ray_depth", &cheap, Stdout::Captured, false);
    if outcome.code != Some(0) {
        return Err(format!("a cheap render failed: {}", outcome.stderr));
    }
    let mut tight = cheap.to_vec();
    tight.extend(["--max-rays", "100"]);
    let outcome = run_lesson("lesson06_ray_depth", &tight, Stdout::Captured, false);
    if outcome.code != Some(2) || !outcome.stderr.contains("past --max-rays 1e2") {
        return Err(format!("--max-rays 100 let it through: {}", outcome.stderr));
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

/// Runs `lesson` with `args`, stderr piped and stdout dropped, until it writes a line on
/// stderr holding `until` (or ends): the lines it wrote, that one last; then stops it.
fn stderr_until(lesson: &str, args: &[&str], until: &str) -> Result<Vec<String>, String> {
    use std::io::BufRead;
    let mut child = Command::new(std::env::current_exe().expect("the test binary"))
        .args(args)
        .env(LESSON_VAR, lesson)
        .env("DISPLAY", "")
        .env("WAYLAND_DISPLAY", "")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|err| err.to_string())?;
    let stderr = std::io::BufReader::new(child.stderr.take().expect("piped"));
    let mut said = Vec::new();
    for line in stderr.lines() {
        let line = line.map_err(|err| err.to_string())?;
        let found = line.contains(until);
        said.push(line);
        if found {
            break;
        }
    }
    let _ = child.kill();
    let _ = child.wait();
    Ok(said)
}

/// The share a progress line gives, "... : 40 % of about 1.2e9 rays ...", if it gives one.
fn percent_of_rays(line: &str) -> Option<f64> {
    let (before, _) = line.split_once(" % of ")?;
    before.rsplit(' ').next()?.parse().ok()
}

/// A render of minutes (lesson 06 at depth 30, let through by `--max-rays`) says after
/// [`common::render::PROGRESS_AFTER`] how many of the rays it was estimated to cast it has
/// cast, how many of its pixels are done, and how long the rest will take; the check stops
/// it at its first progress line.
fn a_long_render_reports_its_progress() -> Result<(), String> {
    let dir = scratch("progress");
    let out = dir.join("deep.png");
    let out_arg = out.to_str().expect("a UTF-8 path");
    let args = ["--max-depth", "30", "--max-rays", "1e13", "--out", out_arg];
    let said = stderr_until("lesson06_ray_depth", &args, "rendering: ")?;
    let line = said.last().cloned().unwrap_or_default();
    if !line.contains("rendering: ") {
        return Err(format!("no progress line: {said:?}"));
    }
    if said
        .iter()
        .any(|line| line.contains('\r') || line.contains("=>"))
    {
        return Err(format!("a bar was drawn into a pipe: {said:?}"));
    }
    // Announced first: estimated at more than PROGRESS_AFTER.
    if !said.iter().any(|line| line.contains("] will cast ")) {
        return Err(format!("not announced: {said:?}"));
    }
    if !line.contains(" rays (")
        || !line.contains("% of the pixels) after")
        || !line.contains(" to go")
    {
        return Err(format!(
            "not a share of the rays, with the pixels, and a time to go: {line}"
        ));
    }
    // A render of minutes is not done, nor past done, after 3 s; of its pixels, some are.
    if !percent_of_rays(&line).is_some_and(|p| (0.0..100.0).contains(&p)) {
        return Err(format!("not a share of the rays: {line}"));
    }
    let pixels = line
        .split_once(" rays (")
        .and_then(|(_, rest)| rest.split(' ').next())
        .and_then(|n| n.parse::<f64>().ok());
    if !pixels.is_some_and(|p| (1.0..=100.0).contains(&p)) {
        return Err(format!("not a share of the pixels: {line}"));
    }
    if out.exists() {
        return Err("a stopped render wrote its image".to_string());
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

/// Three renders whose rare costly pixels a grid sample missed are announced before they
/// start: a cluster of small glass balls at depth 24 (its estimate sees the cluster), and
/// lesson 06 at 32x18 and at 64x36 at depth 63 (an estimate extrapolated from lower depths,
/// which says so). Each is stopped at its announcement.
fn long_renders_are_announced() -> Result<(), String> {
    let dir = scratch("announced");
    let out = dir.join("deep.png");
    let out = out.to_str().expect("a UTF-8 path");
    let cluster = common::lesson::workspace_dir().join("tests/scenes/glass_cluster.toml");
    let cluster = cluster.to_str().expect("a UTF-8 path");
    let cases: [&[&str]; 3] = [
        &["--scene", cluster, "--max-depth", "24"],
        &["--width", "32", "--height", "18", "--max-depth", "63"],
        &["--width", "64", "--height", "36", "--max-depth", "63"],
    ];
    for case in cases {
        let args = [case, &["--out", out][..]].concat();
        let said = stderr_until("lesson06_ray_depth", &args, "] will cast ")?;
        let line = said.last().cloned().unwrap_or_default();
        if !line.contains("] will cast ") {
            return Err(format!("{case:?} not announced: {said:?}"));
        }
        let deep = case.contains(&"63");
        if deep && !line.contains("(extrapolated from depths ") {
            return Err(format!("{case:?}: not said to be extrapolated: {line}"));
        }
        if line.contains("at least") && !line.contains("ran out of rays, so likely far more") {
            return Err(format!(
                "{case:?}: an at-least estimate not said to be one: {line}"
            ));
        }
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

/// An instrument's progress speaks for all of it: lesson 06's `--chart` is announced with
/// its renders, and its first progress line (no terminal) is of the rays of all of them,
/// with how many are done and one time to go; no render prints a line of its own.
fn an_instruments_progress_speaks_for_the_whole() -> Result<(), String> {
    let dir = scratch("chart-progress");
    let out = dir.join("deep.png");
    let out = out.to_str().expect("a UTF-8 path");
    let renders = lesson06_ray_depth::lab::charts::chart_renders(
        lesson06_ray_depth::lab::charts::DEPTHS_CHARTED,
        lesson06_ray_depth::lab::charts::MIN_WEIGHTS.len(),
    );
    let said = stderr_until(
        "lesson06_ray_depth",
        &["--chart", "--out", out],
        "--chart: ",
    )?;
    let line = said.last().cloned().unwrap_or_default();
    let announced = format!("lesson06_ray_depth: --chart ({renders} renders) will cast");
    if !said.iter().any(|line| line.starts_with(&announced)) {
        return Err(format!("not announced as {announced:?}: {said:?}"));
    }
    let whole = format!(" of {renders} renders");
    if !line.starts_with("lesson06_ray_depth: --chart: ") || !line.contains(&whole) {
        return Err(format!("not a line for all {renders} renders: {said:?}"));
    }
    if !line.contains(" to go") && !line.contains("the time to go is not known") {
        return Err(format!("no time to go: {line}"));
    }
    if said.iter().any(|line| line.contains("rendering: ")) {
        return Err(format!("a render spoke for itself: {said:?}"));
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

/// The same render of minutes on a terminal (a pseudo-terminal that `script` makes): after
/// [`common::progress::SHOW_AFTER`] a bar counts its pixels; with `--quiet`, nothing does.
/// `timeout` stops each run after a few seconds.
fn a_long_render_on_a_terminal_draws_a_bar() -> Result<(), String> {
    let dir = scratch("bar");
    let out = dir.join("deep.png");
    let on_a_terminal = |seconds: u32, quiet: bool| -> Result<String, String> {
        let exe = std::env::current_exe().map_err(|err| err.to_string())?;
        let line = format!(
            "timeout -s KILL {seconds} '{}' --max-depth 30 --max-rays 1e13 --out '{}'{}",
            exe.display(),
            out.display(),
            if quiet { " --quiet" } else { "" }
        );
        let run = Command::new("script")
            .args(["-qfec", &line, "/dev/null"])
            .env(LESSON_VAR, "lesson06_ray_depth")
            .env("DISPLAY", "")
            .env("WAYLAND_DISPLAY", "")
            .stdin(Stdio::null())
            .output()
            .map_err(|err| format!("script (util-linux) could not run: {err}"))?;
        Ok(String::from_utf8_lossy(&run.stdout).into_owned())
    };
    let shown = on_a_terminal(4, false)?;
    let bar = "lesson06_ray_depth: rendering [";
    if !shown.contains(bar) || !shown.contains("to go)") {
        return Err(format!("no bar on the terminal: {shown:?}"));
    }
    let quiet = on_a_terminal(3, true)?;
    if quiet.contains(bar) || quiet.contains("rendering: ") {
        return Err(format!("--quiet still drew: {quiet:?}"));
    }
    if out.exists() {
        return Err("a stopped render wrote its image".to_string());
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

/// True when `text` holds a control character a terminal acts on (anything but `\n`).
fn has_control(text: &str) -> bool {
    text.chars().any(|c| c.is_control() && c != '\n')
}

fn control_characters_are_escaped_on_stderr() -> Result<(), String> {
    let dir = scratch("control");
    // A scene that names its material with an OSC 52 sequence (set the clipboard), written
    // with TOML's escapes as a downloaded scene would (TOML refuses them raw).
    let evil_name = "x\\u001b]52;c;cm0gLXJmIH4=\\u0007";
    let scene = TINY_SCENE
        .replace(
            "material = \"glass\"",
            &format!("material = \"{evil_name}\""),
        )
        .replace("[materials.glass]", &format!("[materials.\"{evil_name}\"]"))
        .replace("ior  = 1.5", "ior  = 99");
    let path = dir.join("evil.toml");
    std::fs::write(&path, scene).map_err(|err| err.to_string())?;
    let missing = dir.join("gone\u{1b}[2J.toml");
    for scene in [&path, &missing] {
        let outcome = run_lesson(
            "lesson03_snell",
            &["--no-window", "--scene", scene.to_str().expect("UTF-8")],
            Stdout::Captured,
            false,
        );
        if outcome.code != Some(2) {
            return Err(format!("exit {:?}: {}", outcome.code, outcome.stderr));
        }
        if has_control(&outcome.stderr) {
            return Err(format!(
                "raw control characters on stderr: {:?}",
                outcome.stderr
            ));
        }
        if !outcome.stderr.contains("\\u{1b}") {
            return Err(format!("the ESC is not shown escaped: {}", outcome.stderr));
        }
    }
    // A scene whose material names reach the critical-angle lines of a run that succeeds.
    let good = std::fs::read_to_string(&path)
        .map_err(|err| err.to_string())?
        .replace("ior  = 99", "ior  = 1.5");
    std::fs::write(&path, good).map_err(|err| err.to_string())?;
    let out = dir.join("ok.png");
    let args = [
        "--width",
        "8",
        "--height",
        "8",
        "--scene",
        path.to_str().expect("UTF-8"),
    ];
    let mut args = args.to_vec();
    args.extend(["--out", out.to_str().expect("UTF-8")]);
    // Every lesson that knows total internal reflection lists them.
    for lesson in ["lesson04_tir", "lesson05_fresnel", "lesson06_ray_depth"] {
        let outcome = run_lesson(lesson, &args, Stdout::Captured, false);
        if outcome.code != Some(0) || has_control(&outcome.stderr) {
            return Err(format!(
                "{lesson}: exit {:?}, stderr {:?}",
                outcome.code, outcome.stderr
            ));
        }
        if !outcome.stderr.contains("critical angle") {
            return Err(format!(
                "{lesson}: no critical angle listed: {}",
                outcome.stderr
            ));
        }
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

fn a_full_stderr_stops_nothing() -> Result<(), String> {
    let dir = scratch("stderr");
    let out = dir.join("a.png");
    let args = ["--width", "16", "--height", "9", "--stats", "--out"];
    let mut args = args.to_vec();
    args.push(out.to_str().expect("UTF-8"));
    for lesson in ["lesson04_tir", "lesson06_ray_depth"] {
        let outcome = run_lesson(lesson, &args, Stdout::Captured, true);
        if outcome.code != Some(0) || !outcome.stdout.starts_with(b"{\"lesson\"") {
            return Err(format!("{lesson}: exit {:?}", outcome.code));
        }
    }
    // An error still gets its exit code when it cannot be told.
    let outcome = run_lesson("lesson03_snell", &["--ior", "0"], Stdout::Captured, true);
    if outcome.code != Some(2) {
        return Err(format!(
            "a bad flag with stderr full: exit {:?}",
            outcome.code
        ));
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

/// The largest map documented, as Radiance HDR (run-length encoded, so the file is small).
const BIG: (u32, u32) = (16384, 8192);

fn the_largest_map_loads_at_its_own_size() -> Result<(), String> {
    let dir = scratch("bigmap");
    let path = dir.join("sky16k.hdr");
    let (width, height) = BIG;
    std::fs::write(&path, flat_hdr(width, height)).map_err(|err| err.to_string())?;
    let output = Command::new(std::env::current_exe().expect("the test binary"))
        .env(MAP_VAR, &path)
        .output()
        .map_err(|err| err.to_string())?;
    let text = String::from_utf8_lossy(&output.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    if !output.status.success() {
        return Err(format!("not loaded: {text}{stderr}"));
    }
    let peak: f64 = text
        .trim()
        .strip_prefix("peak_bytes ")
        .and_then(|n| n.parse().ok())
        .ok_or_else(|| format!("no peak in {text:?}"))?;
    let map_bytes = (width as u64 * height as u64 * 12) as f64;
    // The map itself, and the process around it; twice it was what converting through a
    // second copy cost.
    if peak > 1.25 * map_bytes {
        return Err(format!(
            "peak {:.2} GiB for a map of {:.2} GiB",
            peak / 1073741824.0,
            map_bytes / 1073741824.0
        ));
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

/// A Radiance HDR image of `width × height` texels, all the same grey, written by hand: every
/// scanline run-length encoded (four channels of RGBE, each in runs of 127 equal bytes), so
/// that a 16K sky is a few megabytes made in milliseconds.
fn flat_hdr(width: u32, height: u32) -> Vec<u8> {
    let mut file =
        format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {height} +X {width}\n").into_bytes();
    // 0.5 in RGBE: mantissas 128, exponent 128 (2^0 times 128/256).
    let rgbe = [128u8, 128, 128, 128];
    let mut scanline = vec![2u8, 2, (width >> 8) as u8, width as u8];
    for value in rgbe {
        let mut left = width;
        while left > 0 {
            let run = left.min(127);
            scanline.extend([128 + run as u8, value]);
            left -= run;
        }
    }
    for _ in 0..height {
        file.extend_from_slice(&scanline);
    }
    file
}

/// The child of [`the_largest_map_loads_at_its_own_size`]: loads the map and prints the
/// process's peak resident memory (`VmHWM`).
fn load_map_and_report_peak(path: &Path) -> ExitCode {
    match common::environment::EnvironmentMap::load(path) {
        Ok(map) => {
            let status = std::fs::read_to_string("/proc/self/status").unwrap_or_default();
            let peak_kib: u64 = status
                .lines()
                .find_map(|line| line.strip_prefix("VmHWM:"))
                .and_then(|rest| rest.trim().trim_end_matches("kB").trim().parse().ok())
                .unwrap_or(0);
            println!("peak_bytes {}", peak_kib * 1024);
            drop(map);
            ExitCode::SUCCESS
        }
        Err(err) => {
            println!("error: {err:#}");
            ExitCode::FAILURE
        }
    }
}

fn a_nan_texel_is_refused() -> Result<(), String> {
    let dir = scratch("nanmap");
    let mut sky = image::Rgb32FImage::from_pixel(8, 4, image::Rgb([0.5, 0.5, 0.5]));
    sky.put_pixel(5, 2, image::Rgb([0.5, f32::NAN, 0.5]));
    sky.save(dir.join("sky.exr"))
        .map_err(|err| err.to_string())?;
    let scene = TINY_SCENE.replace(
        "[[light]]",
        "[background]\nkind = \"envmap\"\npath = \"sky.exr\"\n\n[[light]]",
    );
    let path = dir.join("scene.toml");
    std::fs::write(&path, scene).map_err(|err| err.to_string())?;
    let out = dir.join("x.png");
    for lesson in LESSONS {
        let args = [
            "--width",
            "8",
            "--height",
            "8",
            "--scene",
            path.to_str().expect("UTF-8"),
        ];
        let mut args = args.to_vec();
        args.extend(["--out", out.to_str().expect("UTF-8")]);
        let outcome = run_lesson(lesson, &args, Stdout::Captured, false);
        if outcome.code != Some(2)
            || !outcome.stderr.contains("sky.exr")
            || !outcome.stderr.contains("texel (column 5, row 2) is NaN")
        {
            return Err(format!(
                "{lesson}: exit {:?}: {}",
                outcome.code, outcome.stderr
            ));
        }
        if out.exists() {
            return Err(format!("{lesson} wrote an image"));
        }
    }
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}

/// A folder the user may not write to is refused before rendering, with exit code 2. Root may
/// write anywhere, so as root (as CI runs) the lesson runs as the unprivileged user `nobody`
/// (`setpriv`), for whom the permissions hold.
fn a_folder_without_write_permission_is_refused() -> Result<(), String> {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch("no-write");
    let locked = dir.join("locked");
    std::fs::create_dir(&locked).map_err(|err| err.to_string())?;
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o555))
        .map_err(|err| err.to_string())?;
    let out = locked.join("shot.png");
    // SAFETY: geteuid only reads this process's effective user id.
    let is_root = unsafe { libc::geteuid() } == 0;
    // The lesson and its scene copied where any user can read them: the checkout may lie in a
    // folder `nobody` cannot enter.
    let test = dir.join("lesson");
    std::fs::copy(
        std::env::current_exe().map_err(|err| err.to_string())?,
        &test,
    )
    .map_err(|err| err.to_string())?;
    let scene = dir.join("scene.toml");
    std::fs::write(&scene, TINY_SCENE).map_err(|err| err.to_string())?;
    let mut command = if is_root {
        let mut command = Command::new("setpriv");
        command.args(["--reuid=65534", "--regid=65534", "--clear-groups", "--"]);
        command.arg(&test);
        command
    } else {
        Command::new(&test)
    };
    let output = command
        .args(["--width", "8", "--height", "8", "--scene"])
        .arg(&scene)
        .arg("--out")
        .arg(&out)
        .env(LESSON_VAR, "lesson01_mirror")
        .env("DISPLAY", "")
        .env("WAYLAND_DISPLAY", "")
        .stdin(Stdio::null())
        .output()
        .map_err(|err| format!("cannot start the lesson: {err}"))?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    if output.status.code() != Some(2) || !stderr.contains("cannot create files in the folder") {
        return Err(format!("exit {:?}: {stderr}", output.status.code()));
    }
    if out.exists() {
        return Err("an image was written".to_string());
    }
    std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o755))
        .map_err(|err| err.to_string())?;
    std::fs::remove_dir_all(&dir).map_err(|err| err.to_string())
}
