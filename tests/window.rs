//! Drives a real lesson window on its own virtual X display (Xvfb): the window must show
//! exactly the headless render, react to the lesson's keys and the common ones (A shows acne
//! in magenta and hides it again, P saves the image shown), and close on Esc.
//!
//! The test binary is also the lesson: with `WORKBOOK_WINDOW_CHILD` set it runs that lesson's
//! `main`, so the window under test is the real lesson code without building its binary.

use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitCode, ExitStatus, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::thread::sleep;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, anyhow, bail, ensure};
use common::compare::Shown;
use common::lesson::{Lesson, default_scene, render_lesson};
use common::render::{Frame, RenderSettings, Renderer};
use common::snapshot::DEFAULT_TOLERANCE;
use common::switch::Key;
use common::window::text::{Layout, line_height, strip_height};
use image::RgbImage;
use lesson01_mirror::Switches as Mirror;
use lesson02_epsilon::{Offset, Switches as Epsilon};
use lesson03_snell::Switches as Snell;
use lesson04_tir::Switches as Tir;
use lesson05_fresnel::Switches as Fresnel;
use lesson06_ray_depth::Switches as Depth;

const CHILD_VAR: &str = "WORKBOOK_WINDOW_CHILD";
const SIZE_ARGS: [&str; 4] = ["--width", "160", "--height", "90"];
const SETTINGS: RenderSettings = testkit::settings(160, 90);
/// The rows a side's label covers at the top of a 160 x 90 picture: its box in letters of
/// the smallest size ([`common::window::text::MIN_PX`]) and its margin.
const LABEL_ROWS: u32 = 36;
/// Where P saves, relative to the lesson's working folder (the `--out` default).
const SAVED_PATH: &str = "out/lesson01_mirror.png";

fn main() -> ExitCode {
    match std::env::var(CHILD_VAR).as_deref() {
        Ok("lesson01_mirror") => return common::cli::main::<Mirror>(),
        Ok("lesson02_epsilon") => return common::cli::main::<Epsilon>(),
        Ok("lesson03_snell") => return common::cli::main::<Snell>(),
        Ok("lesson04_tir") => return common::cli::main::<Tir>(),
        Ok("lesson05_fresnel") => return common::cli::main::<Fresnel>(),
        Ok("lesson06_ray_depth") => return common::cli::main::<Depth>(),
        Ok(other) => {
            eprintln!("window test: unknown {CHILD_VAR}={other:?}");
            return ExitCode::from(2);
        }
        Err(_) => {}
    }
    let missing: Vec<&str> = ["Xvfb", "xdotool", "import"]
        .into_iter()
        .filter(|tool| !on_path(tool))
        .collect();
    if !missing.is_empty() {
        let missing = missing.join(", ");
        if std::env::var_os("CI").is_some() {
            eprintln!(
                "window test: {missing} not found: .ci/run must install xvfb xdotool imagemagick"
            );
            return ExitCode::FAILURE;
        }
        println!("window test SKIPPED: install xvfb xdotool imagemagick (missing: {missing})");
        return ExitCode::SUCCESS;
    }

    let mut report = Report::default();
    match prepare_out_dir().and_then(|dir| Ok((Xvfb::start(&dir)?, dir))) {
        Ok((xvfb, dir)) => {
            lesson02_scenario(&mut report, &xvfb.display, &dir);
            lesson01_scenario(&mut report, &xvfb.display, &dir);
            lesson03_scenario(&mut report, &xvfb.display, &dir);
            lesson04_scenario(&mut report, &xvfb.display, &dir);
            lesson05_scenario(&mut report, &xvfb.display, &dir);
            lesson06_scenario(&mut report, &xvfb.display, &dir);
            lesson06_too_deep_scenario(&mut report, &xvfb.display, &dir);
            lesson06_click_too_large_scenario(&mut report, &xvfb.display, &dir);
            classroom_scenario(&mut report, &xvfb.display, &dir);
            cancel_scenario(&mut report, &xvfb.display, &dir);
            orbit_scenario(&mut report, &xvfb.display, &dir);
            orbit_after_freeze_scenario(&mut report, &xvfb.display, &dir);
            preview_heat_map_scenario(&mut report, &xvfb.display, &dir);
            zoom_and_overlay_scenario(&mut report, &xvfb.display, &dir);
            far_camera_scenario(&mut report, &xvfb.display, &dir);
            labels_scenario::<Mirror>(&mut report, &xvfb.display, &dir, "r", Key::R);
            labels_scenario::<Epsilon>(&mut report, &xvfb.display, &dir, "o", Key::O);
            labels_scenario::<Snell>(&mut report, &xvfb.display, &dir, "t", Key::T);
            labels_scenario::<Tir>(&mut report, &xvfb.display, &dir, "i", Key::I);
            labels_scenario::<Fresnel>(&mut report, &xvfb.display, &dir, "f", Key::F);
            labels_scenario::<Depth>(&mut report, &xvfb.display, &dir, "2", Key::Key2);
            let check = "window: lesson01_mirror --out opens no window, even with a display";
            report.record(check, out_opens_no_window(&xvfb.display, &dir));
            let check = "window: lesson06_ray_depth with a display that cannot be opened \
                         says so and writes its file (its first render, already started, is \
                         given up)";
            report.record(check, unopenable_display_renders_to_a_file(&dir));
        }
        Err(err) => report.record("window: Xvfb starts", Err(format!("{err:#}"))),
    }
    println!("{} passed, {} failed", report.passed, report.failed);
    if report.failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}

fn lesson02_scenario(report: &mut Report, display: &str, dir: &Path) {
    let fixed = Epsilon {
        scale: 1e4,
        ..Default::default()
    };
    let scaled = Epsilon {
        offset: Offset::Scaled,
        ..fixed.clone()
    };
    let args = [&SIZE_ARGS[..], &["--scale", "1e4"]].concat();
    let opens = |w: &mut LessonWindow| {
        let line = w.first_render()?;
        // Said once, before the frame's own line (its number is for BENCHMARKS.md).
        let first: Vec<&String> = w
            .log
            .iter()
            .filter(|l| l.contains("first picture"))
            .collect();
        ensure!(
            first.len() == 1
                && first[0].starts_with("lesson02_epsilon: first picture on screen ")
                && first[0].ends_with(" ms after the window was asked for"),
            "expected one first-picture line before the frame's, got {:?}",
            w.log
        );
        // The O step below relies on acne being visible at this scale with epsilon 1e-3.
        ensure!(
            !line.ends_with(", 0 acne pixels"),
            "expected acne, got: {line}"
        );
        w.find_window()?;
        w.first_shot = Some(w.shoot_matching("1-fixed", &headless(&fixed)?)?);
        Ok(())
    };
    let offset_key = |w: &mut LessonWindow| {
        let first = w.first_shot.clone().context("no first screenshot")?;
        let line = w.press_for_render("o")?;
        ensure!(
            line.contains("offset scaled,"),
            "expected offset scaled, got: {line}"
        );
        ensure!(
            line.ends_with(", 0 acne pixels"),
            "expected no acne, got: {line}"
        );
        let second = w.shoot_matching("2-scaled", &headless(&scaled)?)?;
        let change = common::snapshot::compare(&first, &second, 0).map_err(|e| anyhow!(e))?;
        ensure!(
            change.differing_pixels > 0,
            "the window looks the same after O"
        );
        Ok(())
    };
    let steps: [Step; 3] = [
        (
            "opens, says when its first picture appeared, and matches the headless render",
            &opens,
        ),
        (
            "O switches to the scaled offset: no acne, matches the headless render",
            &offset_key,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(report, display, dir, "lesson02_epsilon", &args, &steps);
}

fn lesson01_scenario(report: &mut Report, display: &str, dir: &Path) {
    let reflections_off = Mirror {
        reflections: common::switch::Toggle::Off,
    };
    let opens = |w: &mut LessonWindow| {
        let line = w.first_render()?;
        ensure!(
            line.contains("[reflections on]"),
            "unexpected first render: {line}"
        );
        w.find_window()?;
        let shot = w.shoot_matching("1-opens", &headless(&Mirror::default())?)?;
        ensure!(
            magenta_pixels(&shot) == 0,
            "acne is shown before A is pressed"
        );
        Ok(())
    };
    let acne_on = |w: &mut LessonWindow| {
        let frame = headless_frame(&Mirror::default())?;
        // Lesson 01's mirror has acne on many of its pixels: A must paint them magenta.
        ensure!(
            frame.acne_pixels() > 1000,
            "the headless render has only {} acne pixels",
            frame.acne_pixels()
        );
        let title = w.press_until_title("a", |t| t.ends_with(" | acne shown"))?;
        ensure!(
            title.starts_with("lesson01_mirror | reflections on | "),
            "{title}"
        );
        let shot = w.shoot_matching("2-acne-shown", &common::image_io::to_rgb8(&frame, true))?;
        let magenta = magenta_pixels(&shot);
        ensure!(
            magenta == frame.acne_pixels(),
            "{magenta} magenta pixels on screen, {} acne pixels in the render",
            frame.acne_pixels()
        );
        w.first_shot = Some(shot);
        Ok(())
    };
    let save_key = |w: &mut LessonWindow| {
        let shown = w.first_shot.clone().context("no screenshot of the acne")?;
        let line = w.press_for_line("p", ": wrote ")?;
        let logged = line
            .split_once(": wrote ")
            .map(|(_, path)| path)
            .context("no path in the line")?;
        ensure!(
            logged == SAVED_PATH,
            "P wrote {logged:?}, expected {SAVED_PATH:?}"
        );
        let saved = w.cwd.join(logged);
        let bytes = std::fs::read(&saved).with_context(|| {
            format!(
                "the log says {logged}, but {} cannot be read",
                saved.display()
            )
        })?;
        ensure!(
            bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
            "{} is not a PNG file",
            saved.display()
        );
        let image = image::load_from_memory_with_format(&bytes, image::ImageFormat::Png)
            .with_context(|| format!("{} does not decode as PNG", saved.display()))?
            .to_rgb8();
        ensure!(
            image.dimensions() == (SETTINGS.width, SETTINGS.height),
            "{} is {:?}, the window {}x{}",
            saved.display(),
            image.dimensions(),
            SETTINGS.width,
            SETTINGS.height
        );
        let cmp = common::snapshot::compare(&image, &shown, 0).map_err(|e| anyhow!(e))?;
        ensure!(
            cmp.differing_pixels == 0,
            "{} is not the frame shown (acne in magenta): {}",
            saved.display(),
            cmp.describe(DEFAULT_TOLERANCE)
        );
        let out_dir = w.cwd.join("out");
        let files: Vec<_> = std::fs::read_dir(&out_dir)?
            .map(|e| e.map(|e| e.file_name()))
            .collect::<Result<_, _>>()?;
        ensure!(
            files == ["lesson01_mirror.png"],
            "{} holds {files:?}",
            out_dir.display()
        );
        Ok(())
    };
    let acne_off = |w: &mut LessonWindow| {
        let title = w.press_until_title("a", |t| !t.contains("acne shown"))?;
        ensure!(
            title.starts_with("lesson01_mirror | reflections on | "),
            "{title}"
        );
        let shot = w.shoot_matching("3-acne-hidden", &headless(&Mirror::default())?)?;
        ensure!(
            magenta_pixels(&shot) == 0,
            "magenta left after the second A"
        );
        Ok(())
    };
    let r_key = |w: &mut LessonWindow| {
        let line = w.press_for_render("r")?;
        ensure!(
            line.contains("[reflections off]"),
            "expected reflections off, got: {line}"
        );
        w.shoot_matching("4-reflections-off", &headless(&reflections_off)?)?;
        Ok(())
    };
    let steps: [Step; 6] = [
        ("opens and matches the headless render", &opens),
        (
            "A shows acne in magenta on the mirror, as the headless render does",
            &acne_on,
        ),
        (
            "P saves the frame shown as a PNG where its log line says",
            &save_key,
        ),
        ("A again hides the acne", &acne_off),
        (
            "R turns reflections off: matches the headless render",
            &r_key,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(report, display, dir, "lesson01_mirror", &SIZE_ARGS, &steps);
}

fn lesson03_scenario(report: &mut Report, display: &str, dir: &Path) {
    let thin = Snell {
        thin_walled: true,
        ..Snell::default()
    };
    let opens = |w: &mut LessonWindow| {
        w.first_render()?;
        w.find_window()?;
        w.shoot_matching("1-opens", &headless(&Snell::default())?)?;
        Ok(())
    };
    let thin_key = |w: &mut LessonWindow| {
        let line = w.press_for_render("t")?;
        ensure!(
            line.contains("thin-walled on"),
            "expected thin-walled on, got: {line}"
        );
        w.shoot_matching("2-thin-walled", &headless(&thin)?)?;
        Ok(())
    };
    let steps: [Step; 3] = [
        ("opens and matches the headless render", &opens),
        (
            "T makes every dielectric thin-walled: matches the headless render",
            &thin_key,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(report, display, dir, "lesson03_snell", &SIZE_ARGS, &steps);
}

fn lesson04_scenario(report: &mut Report, display: &str, dir: &Path) {
    let tir_off = Tir {
        tir: common::switch::Toggle::Off,
        ..Tir::default()
    };
    let opens = |w: &mut LessonWindow| {
        w.first_render()?;
        w.find_window()?;
        w.shoot_matching("1-opens", &headless(&Tir::default())?)?;
        Ok(())
    };
    let tir_key = |w: &mut LessonWindow| {
        let line = w.press_for_render("i")?;
        ensure!(line.contains("tir off"), "expected tir off, got: {line}");
        w.shoot_matching("2-tir-off", &headless(&tir_off)?)?;
        Ok(())
    };
    let n_squared_key = |w: &mut LessonWindow| {
        let line = w.press_for_render("l")?;
        ensure!(
            line.contains("n-squared off"),
            "expected n-squared off, got: {line}"
        );
        let dimmed = Tir {
            n_squared: common::switch::Toggle::Off,
            ..tir_off.clone()
        };
        w.shoot_matching("3-n-squared-off", &headless(&dimmed)?)?;
        Ok(())
    };
    let steps: [Step; 4] = [
        ("opens and matches the headless render", &opens),
        (
            "I turns total internal reflection off: matches the headless render",
            &tir_key,
        ),
        (
            "L turns the n-squared scale off (Snell's window dims): matches the headless render",
            &n_squared_key,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(report, display, dir, "lesson04_tir", &SIZE_ARGS, &steps);
}

fn lesson05_scenario(report: &mut Report, display: &str, dir: &Path) {
    let transmit = Fresnel {
        glass_shadows: lesson05_fresnel::GlassShadows::Transmit,
        ..Fresnel::default()
    };
    let schlick = Fresnel {
        fresnel: lesson05_fresnel::FresnelModel::Schlick,
        ..transmit.clone()
    };
    let opens = |w: &mut LessonWindow| {
        w.first_render()?;
        w.find_window()?;
        w.shoot_matching("1-opens", &headless(&Fresnel::default())?)?;
        Ok(())
    };
    let shadows_key = |w: &mut LessonWindow| {
        let line = w.press_for_render("g")?;
        ensure!(
            line.contains("glass-shadows transmit"),
            "expected glass-shadows transmit, got: {line}"
        );
        w.shoot_matching("2-transmit", &headless(&transmit)?)?;
        Ok(())
    };
    let fresnel_key = |w: &mut LessonWindow| {
        let line = w.press_for_render("f")?;
        ensure!(
            line.contains("fresnel schlick,"),
            "expected fresnel schlick, got: {line}"
        );
        w.shoot_matching("3-schlick", &headless(&schlick)?)?;
        Ok(())
    };
    let steps: [Step; 4] = [
        ("opens and matches the headless render", &opens),
        (
            "G lets shadow rays through glass: matches the headless render",
            &shadows_key,
        ),
        (
            "F switches to Schlick's approximation: matches the headless render",
            &fresnel_key,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(report, display, dir, "lesson05_fresnel", &SIZE_ARGS, &steps);
}

fn lesson06_scenario(report: &mut Report, display: &str, dir: &Path) {
    // The window starts in magenta where the command line would start in black.
    let magenta = Depth {
        on_depth_exhausted: lesson06_ray_depth::OnDepthExhausted::Magenta,
        ..Depth::default()
    };
    let shallower = Depth {
        max_depth: magenta.max_depth - 1,
        ..magenta.clone()
    };
    let black = Depth {
        on_depth_exhausted: lesson06_ray_depth::OnDepthExhausted::Black,
        ..shallower.clone()
    };
    let opens = |w: &mut LessonWindow| {
        w.first_render()?;
        w.find_window()?;
        w.shoot_matching("1-opens-magenta", &headless(&magenta)?)?;
        Ok(())
    };
    let depth_key = |w: &mut LessonWindow| {
        let line = w.press_for_render("shift+d")?;
        ensure!(
            line.contains(&format!("max-depth {},", shallower.max_depth)),
            "expected max-depth {}, got: {line}",
            shallower.max_depth
        );
        w.shoot_matching("2-shallower", &headless(&shallower)?)?;
        Ok(())
    };
    let exhausted_key = |w: &mut LessonWindow| {
        // Magenta is the last choice: the next one round is black.
        let line = w.press_for_render("x")?;
        ensure!(
            line.contains("on-depth-exhausted black"),
            "expected on-depth-exhausted black, got: {line}"
        );
        w.shoot_matching("3-black", &headless(&black)?)?;
        Ok(())
    };
    let digits = |w: &mut LessonWindow| {
        for (key, depth) in [("2", 2), ("0", 0), ("9", 9)] {
            let line = w.press_for_render(key)?;
            ensure!(
                line.contains(&format!("max-depth {depth},")),
                "{key} should set max-depth {depth}: {line}"
            );
            let set = Depth {
                max_depth: depth,
                ..black.clone()
            };
            w.shoot_matching(&format!("4-depth-{depth}"), &headless(&set)?)?;
        }
        Ok(())
    };
    let steps: [Step; 5] = [
        ("opens in magenta and matches the headless render", &opens),
        (
            "Shift+D takes one bounce off: matches the headless render",
            &depth_key,
        ),
        (
            "X goes round to black: matches the headless render",
            &exhausted_key,
        ),
        (
            "depth keys: 2, 0 and 9 set max-depth in one press each: each matches the headless render",
            &digits,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(
        report,
        display,
        dir,
        "lesson06_ray_depth",
        &SIZE_ARGS,
        &steps,
    );
}

/// The window is never stuck behind a render of days: with a bound of 3e5 rays, D deepens the
/// tree until a render is estimated past it; that one is not started, the title says why, and
/// the window answers the next key at once (Shift+D renders again).
fn lesson06_too_deep_scenario(report: &mut Report, display: &str, dir: &Path) {
    let deepen_until_refused = |w: &mut LessonWindow| {
        w.first_render()?;
        w.find_window()?;
        for _ in 0..40 {
            w.press("d")?;
            let Some(line) = w.next_line_containing("rendered", Duration::from_secs(10))? else {
                continue; // a press missed under Xvfb: press again
            };
            if line.contains("not rendered") {
                ensure!(line.contains("past --max-rays 3e5"), "{line}");
                let title = w.title()?;
                ensure!(
                    title.contains("not rendered") && title.contains("past --max-rays"),
                    "the title does not say why: {title}"
                );
                return Ok(());
            }
        }
        bail!("no render was refused after 40 presses of D")
    };
    let answers_at_once = |w: &mut LessonWindow| {
        let started = Instant::now();
        let line = w.press_for_render("shift+d")?;
        ensure!(!line.contains("not rendered"), "{line}");
        ensure!(
            started.elapsed() < Duration::from_secs(10),
            "took {:?}",
            started.elapsed()
        );
        Ok(())
    };
    let steps: [Step; 3] = [
        (
            "a render past --max-rays is not started, and the title says why",
            &deepen_until_refused,
        ),
        ("Shift+D renders again at once", &answers_at_once),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    let args = [&SIZE_ARGS[..], &["--max-rays", "3e5"]].concat();
    run_scenario(report, display, dir, "lesson06_ray_depth", &args, &steps);
}

/// Lesson 06 deep enough that a pixel on the diamond has a tree of more rays than a click
/// explains, fewer than `--explain` does: the click says so at once, and the window goes on.
fn lesson06_click_too_large_scenario(report: &mut Report, display: &str, dir: &Path) {
    let args = [&SIZE_ARGS[..], &["--max-depth", "24"]].concat();
    let click = |w: &mut LessonWindow| {
        w.first_render()?;
        w.find_window()?;
        let mut line = None;
        for _ in 0..3 {
            w.click(70, 55)?;
            line = w.next_line_containing("too large to explain", Duration::from_secs(5))?;
            if line.is_some() {
                break;
            }
        }
        let line = line.context("no line saying the tree is too large, in three clicks")?;
        ensure!(
            line.contains("more than 2000 rays") && line.contains("--explain 70,55 up to 20000"),
            "{line}"
        );
        // And --explain itself explains that pixel.
        let scene = common::cli::load_scene(&default_scene::<Depth>())?;
        let lesson = Depth {
            max_depth: 24,
            ..Depth::default()
        };
        let why = common::explain::explain(&lesson, &scene, SETTINGS, (70, 55))
            .map_err(|err| anyhow!("{err}"))?;
        ensure!(
            why.measuring.queries > 2000,
            "{} rays",
            why.measuring.queries
        );
        Ok(())
    };
    let steps: [Step; 2] = [
        (
            "a click on a tree too large for a click says so at once",
            &click,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(report, display, dir, "lesson06_ray_depth", &args, &steps);
}

/// The classroom on lesson 01, reflections on as A and off as B: flip, split, heat-map,
/// exposure, the heads-up line and a click, each against what the headless renders give.
fn classroom_scenario(report: &mut Report, display: &str, dir: &Path) {
    let on = Mirror::default();
    let off = Mirror {
        reflections: common::switch::Toggle::Off,
    };
    let freeze = |w: &mut LessonWindow| {
        w.first_render()?;
        w.find_window()?;
        w.shoot_matching("1-opens", &headless(&on)?)?;
        // Before anything is frozen, an A/B key says what it needs.
        w.press_for_line(
            "Tab",
            "no A to compare with yet: Space freezes the frame shown",
        )?;
        // Frozen from the frame shown, A and B have the same switches, and say so.
        let title = w.press_until_title("space", |t| t.contains("showing B: "))?;
        ensure!(
            title.contains("| showing B: same switches | A: same switches |"),
            "{title}"
        );
        let line = w.press_for_render("r")?;
        ensure!(line.contains("[reflections off]"), "{line}");
        let title = w.title()?;
        ensure!(
            title.contains("| showing B: reflections off | A: reflections on |"),
            "{title}"
        );
        // With an A frozen the picture is labelled with the side it shows.
        w.shoot_below_label("2-b", &headless(&off)?)?;
        Ok(())
    };
    let flip = |w: &mut LessonWindow| {
        let title = w.press_until_title("Tab", |t| {
            t.contains("| showing A: reflections on | B: reflections off |")
        })?;
        w.shoot_below_label("3-flip-a", &headless(&on)?)?;
        // shown frame: with A shown, the time is A's (its render's, as logged), not B's.
        let a_seconds: f64 = w
            .log
            .iter()
            .find_map(|l| l.split_once("[reflections on] rendered 160x90 in "))
            .and_then(|(_, rest)| rest.split(' ').next())
            .and_then(|s| s.parse().ok())
            .context("no log line of A's render")?;
        let a_ms: f64 = title
            .split_once(" | A ")
            .and_then(|(_, rest)| rest.split(" ms").next())
            .and_then(|ms| ms.parse().ok())
            .with_context(|| format!("no time of A in the title {title:?}"))?;
        ensure!(
            (a_ms - a_seconds * 1e3).abs() <= 1.0,
            "the title gives {a_ms} ms with A shown; A took {a_seconds} s: {title}"
        );
        w.press_until_title("Tab", |t| {
            t.contains("| showing B: reflections off | A: reflections on |")
        })?;
        w.shoot_below_label("4-flip-b", &headless(&off)?)?;
        Ok(())
    };
    let split = |w: &mut LessonWindow| {
        let (a, b) = (headless(&on)?, headless(&off)?);
        let title = w.press_until_title("v", |t| t.contains("divider at x 80"))?;
        ensure!(
            title.contains("| left A: reflections on | right B: reflections off |"),
            "{title}"
        );
        w.shoot_split("5-split", &a, &b, 80)?;
        // One step of the keys is a 32nd of the width.
        w.press_until_title("period", |t| t.contains("divider at x 85"))?;
        w.shoot_split("6-split-key", &a, &b, 85)?;
        w.drag(85, 60, 40, 60)?;
        let title = w.title()?;
        ensure!(title.contains("divider at x 40"), "after the drag: {title}");
        w.shoot_split("7-split-dragged", &a, &b, 40)?;
        // And the other key back a step: left, as the drag went.
        w.press_until_title("comma", |t| t.contains("divider at x 35"))?;
        Ok(())
    };
    let heat_map = |w: &mut LessonWindow| {
        let (a, b) = (headless_frame(&on)?, headless_frame(&off)?);
        let (a, b) = (Shown::new(&a), Shown::new(&b));
        let max = common::compare::difference(&a, &b, "on", "off").max_abs;
        let levels = a
            .srgb
            .as_raw()
            .iter()
            .zip(b.srgb.as_raw())
            .map(|(p, q)| p.abs_diff(*q))
            .max()
            .unwrap_or(0);
        let wanted = format!("|A-B| in sRGB levels, max {levels} ({max:.3} in linear radiance)");
        let title = w.press_until_title("m", |t| t.contains("|A-B| in sRGB levels"))?;
        ensure!(title.contains(&wanted), "expected {wanted:?} in {title}");
        ensure!(
            title.contains("| |A-B| of A: reflections on | B: reflections off |"),
            "{title}"
        );
        // Below the legend (one line and its colour scale), the heat-map is --compare's,
        // pixel for pixel.
        let expected = common::compare::heat_map(&a, &b);
        let top = 50;
        // (The screenshot holds the heads-up strip too: only the picture is compared.)
        let below = |image: &RgbImage| crop(image, 0, top, SETTINGS.width, SETTINGS.height - top);
        w.shoot_until("8-heat-map", &expected, |shot| {
            compare_within(&below(shot), &below(&expected))
        })?;
        w.press_until_title("m", |t| t.contains("| showing B: "))?;
        Ok(())
    };
    let exposure = |w: &mut LessonWindow| {
        let frame = headless_frame(&off)?;
        w.press_until_title("equal", |t| t.contains("exposure +1 stop"))?;
        let brighter = common::image_io::to_rgb8_exposed(&frame, false, 1);
        let shot = w.shoot_below_label("9-exposure-plus-1", &brighter)?;
        // A few pixels by hand: twice the linear radiance, through the sRGB curve.
        // (Below the label of the side shown.)
        for (x, y) in [(20, 70), (80, 45), (140, 60)] {
            let doubled = frame.pixels[y * 160 + x] * 2.0;
            let want = common::image_io::display_color(doubled);
            let got = shot.get_pixel(x as u32, y as u32).0;
            ensure!(
                got.iter().zip(want).all(|(&g, w)| g.abs_diff(w) <= 1),
                "pixel ({x}, {y}) is {got:?}, twice its radiance is {want:?}"
            );
        }
        w.press_until_title("minus", |t| t.contains("| exposure 0"))?;
        w.press_until_title("minus", |t| t.contains("exposure -1 stop"))?;
        let darker = common::image_io::to_rgb8_exposed(&frame, false, -1);
        w.shoot_below_label("10-exposure-minus-1", &darker)?;
        w.press_until_title("equal", |t| t.contains("| exposure 0"))?;
        Ok(())
    };
    let heads_up = |w: &mut LessonWindow| {
        let title = w.title()?;
        for part in [
            "lesson01_mirror | showing B: reflections off | A: reflections on | B ",
            " ms, ",
            " Mrays/s | exposure 0",
        ] {
            ensure!(
                title.contains(part),
                "{part:?} missing from the title {title:?}"
            );
        }
        // Off the picture, the strip says no pixel: it holds the title's words, fitted to
        // the window, the help key last.
        w.move_mouse(80, SETTINGS.height + 20)?;
        let parts: Vec<String> = title.split(" | ").skip(1).map(String::from).collect();
        let (shown, details) = parts.split_at(2);
        let hud = common::window::hud::Hud {
            shown: shown.to_vec(),
            separator: " | ",
            cursor: None,
            details: [details, &["H: keys".to_string()]].concat(),
        };
        let layout = common::window::text::Layout::opening((160, 90), 1.0);
        let lines = hud.lines(160, layout.px);
        let strip = common::window::hud::draw(160, layout.px, &lines);
        let height = SETTINGS.height;
        w.shoot_until("11-heads-up", &strip, |shot| {
            ensure!(
                shot.height() >= height + strip.height(),
                "the screenshot is {} high: no strip under the picture",
                shot.height()
            );
            compare_within(&crop(shot, 0, height, 160, strip.height()), &strip)
        })?;
        Ok(())
    };
    let click = |w: &mut LessonWindow| {
        let frame = headless_frame(&off)?;
        // As with keys, minifb can miss a press and release that falls between two polls of
        // the mouse: a click that says nothing is tried again, twice.
        let mut line = None;
        for _ in 0..3 {
            w.click(40, 30)?;
            line = w.next_line_containing("pixel (40, 30)", Duration::from_secs(3))?;
            if line.is_some() {
                break;
            }
        }
        let line = line.context("no line about the pixel clicked, in three clicks")?;
        let values: Vec<f32> = line
            .rsplit_once("linear radiance ")
            .context("no radiance in the line")?
            .1
            .split(' ')
            .map(str::parse)
            .collect::<Result<_, _>>()
            .with_context(|| format!("in {line:?}"))?;
        let want = frame.pixels[30 * 160 + 40].to_array();
        ensure!(
            values == want,
            "the click says {values:?}, the render has {want:?}: {line}"
        );
        ensure!(line.contains("of B [reflections off]"), "{line}");
        // Then why: the pixel's ray tree, as --explain prints it for B's switches.
        let scene = common::cli::load_scene(&default_scene::<Mirror>())?;
        let why = common::explain::explain(&off, &scene, SETTINGS, (40, 30))
            .map_err(|err| anyhow!("{err}"))?
            .to_string();
        let said = w
            .next_line_containing("why B [reflections off] has it:", Duration::from_secs(5))?
            .context("no ray tree after the click")?;
        for want in why.lines() {
            let got = w
                .next_line_containing("", Duration::from_secs(5))?
                .with_context(|| format!("the tree stops after {said:?}"))?;
            ensure!(got == format!("  {want}"), "expected {want:?}, got {got:?}");
        }
        // The tree is of the frame clicked: on the heat-map A's and then B's, with A shown A's.
        let click_for_why = |w: &mut LessonWindow| -> Result<String> {
            for _ in 0..3 {
                w.click(40, 30)?;
                if let Some(line) = w.next_line_containing("why ", Duration::from_secs(3))? {
                    return Ok(line);
                }
            }
            bail!("no ray tree in three clicks")
        };
        w.press_until_title("m", |t| t.contains("|A-B| in sRGB levels"))?;
        let first = click_for_why(w)?;
        ensure!(first.contains("why A [reflections on] has it:"), "{first}");
        w.next_line_containing("why B [reflections off] has it:", Duration::from_secs(5))?
            .context("on the heat-map, no tree of B after A's")?;
        w.press_until_title("m", |t| t.contains("| showing B: "))?;
        w.press_until_title("Tab", |t| t.contains("| showing A: "))?;
        let first = click_for_why(w)?;
        ensure!(first.contains("why A [reflections on] has it:"), "{first}");
        // And on screen: the value and the tree over the picture, until the next key.
        let plain = headless(&on)?;
        w.shoot_until("12-click-on-screen", &plain, |shot| {
            let under = crop(shot, 0, 50, SETTINGS.width, 40);
            ensure!(
                compare_within(&under, &crop(&plain, 0, 50, SETTINGS.width, 40)).is_err(),
                "nothing drawn over the picture after the click"
            );
            Ok(())
        })?;
        w.press_until_title("Tab", |t| t.contains("| showing B: "))?;
        w.shoot_below_label("13-click-words-gone", &headless(&off)?)?;
        Ok(())
    };
    let steps: [Step; 8] = [
        (
            "flip: Tab before Space says there is no A; Space freezes A (reflections on), R renders B (off)",
            &freeze,
        ),
        (
            "flip, shown frame: Tab shows A (the title and strip say A and A's time), Tab again B, each as rendered",
            &flip,
        ),
        (
            "split: V shows A left of the divider and B right of it; the keys and a drag move it",
            &split,
        ),
        (
            "heat-map: M shows |A - B| as --compare draws it, with its largest difference",
            &heat_map,
        ),
        (
            "exposure: = shows twice the linear radiance, - half",
            &exposure,
        ),
        (
            "heads-up: the title and the strip say the frame shown (only what tells A from B), its cost and the exposure",
            &heads_up,
        ),
        (
            "click: a click says the pixel's exact linear radiance, and its ray tree (explain): on the heat-map A's and B's, with A shown A's; on screen until the next key",
            &click,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(report, display, dir, "lesson01_mirror", &SIZE_ARGS, &steps);
}

/// A slow render (4096 samples a pixel) shows its one-sample preview at once; a key pressed
/// meanwhile gives it up and the new setting's preview follows; the window closes at once,
/// and the render given up never logs a frame.
fn cancel_scenario(report: &mut Report, display: &str, dir: &Path) {
    let magenta = Depth {
        on_depth_exhausted: lesson06_ray_depth::OnDepthExhausted::Magenta,
        ..Depth::default()
    };
    let black = Depth {
        on_depth_exhausted: lesson06_ray_depth::OnDepthExhausted::Black,
        ..magenta.clone()
    };
    let one_sample = testkit::settings(160, 90);
    let preview = |w: &mut LessonWindow| {
        w.find_window()?;
        w.shoot_matching("1-preview", &headless_at(&magenta, one_sample)?)?;
        let title = w.title()?;
        ensure!(
            title.contains(" (preview, ")
                && title.contains(" %)")
                && title.contains("| preview 1 spp, full frame "),
            "{title}"
        );
        Ok(())
    };
    let key = |w: &mut LessonWindow| {
        w.press_until_title("x", |t| {
            t.contains(", on-depth-exhausted black |") && t.contains("(preview, ")
        })?;
        // Only a render given up lets the new one start: otherwise this waits for 4096 spp.
        w.shoot_matching("2-new-preview", &headless_at(&black, one_sample)?)?;
        let title = w.title()?;
        ensure!(title.contains("preview 1 spp"), "{title}");
        ensure!(
            !title.contains("rendering "),
            "the preview shown is the render's: {title}"
        );
        Ok(())
    };
    let closes = |w: &mut LessonWindow| {
        w.close_with_escape()?;
        w.log.extend(w.stderr.try_iter());
        let logged: Vec<&String> = w.log.iter().filter(|l| l.contains("] rendered ")).collect();
        ensure!(logged.is_empty(), "a render given up logged: {logged:?}");
        Ok(())
    };
    let steps: [Step; 3] = [
        (
            "cancel: a render of 4096 spp shows its 1 spp preview first",
            &preview,
        ),
        (
            "cancel: X mid-render gives it up, and the new setting's preview follows at once",
            &key,
        ),
        (
            "cancel: Esc closes it at once, and no render given up logged a frame",
            &closes,
        ),
    ];
    let args = [&SIZE_ARGS[..], &["--spp", "4096"]].concat();
    run_scenario(report, display, dir, "lesson06_ray_depth", &args, &steps);
}

/// labels: with A and B differing in the lesson's own concept (one press of `key`), the
/// strip's first line names each side's differing setting whole, concept first, at 960, 1280
/// and 1920 wide, and so does the split view's; the title says the same.
fn labels_scenario<L: Lesson + Default>(
    report: &mut Report,
    display: &str,
    dir: &Path,
    key_name: &'static str,
    key: Key,
) {
    let mut a = L::default();
    a.for_window(&|_| false);
    let mut b = a.clone();
    let changed = b.press(key, false);
    let a_words = common::window::labels::differing(&a, &b).join(", ");
    let b_words = common::window::labels::differing(&b, &a).join(", ");
    let freeze_and_press = |w: &mut LessonWindow| {
        ensure!(changed, "{key_name} changes no switch");
        let mut concept = L::CONCEPT.iter().map(|&f| L::field_id(f).replace('_', "-"));
        ensure!(
            concept.any(|c| b_words.starts_with(&format!("{c} "))),
            "B's words {b_words:?} do not start with a switch of the concept"
        );
        w.first_render()?;
        w.find_window()?;
        w.press_until_title("space", |t| t.contains("| showing B: "))?;
        w.press_for_render(key_name)?;
        let wanted = format!("| showing B: {b_words} | A: {a_words} |");
        let title = w.title()?;
        ensure!(title.contains(&wanted), "expected {wanted:?} in {title:?}");
        Ok(())
    };
    let whole_at_each_width = |w: &mut LessonWindow| {
        for (view, first_line) in [
            ("b", format!("showing B: {b_words} | A: {a_words}")),
            ("split", format!("left A: {a_words} | right B: {b_words}")),
        ] {
            if view == "split" {
                w.press_until_title("v", |t| t.contains("divider at x"))?;
            }
            for width in [960, 1280, 1920] {
                let layout = Layout::opening((width, width * 9 / 16), 1.0);
                let (width, height) = layout.window;
                w.resize(width, height)?;
                let px = layout.px;
                let parts: Vec<String> = first_line.split(" | ").map(String::from).collect();
                let hud = common::window::hud::Hud {
                    shown: parts,
                    separator: " | ",
                    ..Default::default()
                };
                let fitted = hud.lines(width, px)[0].clone();
                ensure!(
                    fitted == first_line,
                    "at {width} wide the strip cannot hold {first_line:?}: {fitted:?}"
                );
                let strip = common::window::hud::draw(width, px, &[fitted, String::new()]);
                let row = line_height(px);
                let expected = crop(&strip, 0, 0, width, row);
                let top = height - strip_height(px);
                let step = format!("{view}-{width}");
                w.shoot_until(&step, &expected, |shot| {
                    ensure!(
                        shot.dimensions() == (width, height),
                        "the window is {:?}, not {width}x{height}",
                        shot.dimensions()
                    );
                    compare_within(&crop(shot, 0, top, width, row), &expected)
                })?;
            }
        }
        Ok(())
    };
    let steps: [Step; 3] = [
        (
            "labels: Space, then the concept's key: the title names what differs, concept first",
            &freeze_and_press,
        ),
        (
            "labels: at 960, 1280 and 1920 wide each side's differing setting is drawn whole, in the strip and for the split",
            &whole_at_each_width,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(report, display, dir, L::NAME, &SIZE_ARGS, &steps);
}

/// orbit after freeze: a camera move with A frozen renders A again from the new view, so
/// that the heat-map compares one viewpoint with two settings.
fn orbit_after_freeze_scenario(report: &mut Report, display: &str, dir: &Path) {
    use common::window::orbit::{Orbit, STEP_DEGREES};
    let on = Mirror::default();
    let off = Mirror {
        reflections: common::switch::Toggle::Off,
    };
    let both_turned = |w: &mut LessonWindow| {
        let scene = common::cli::load_scene(&default_scene::<Mirror>())?;
        let mut orbit = Orbit::default();
        ensure!(orbit.turn(-STEP_DEGREES, 0.0, &scene.camera), "held");
        let mut turned = scene.clone();
        turned.camera = orbit.apply(&scene.camera);
        let renderer = Renderer::new(None)?;
        let a = render_lesson(&on, &turned, SETTINGS, &renderer);
        let b = render_lesson(&off, &turned, SETTINGS, &renderer);
        w.first_render()?;
        w.find_window()?;
        w.press_until_title("space", |t| t.contains("| showing B: "))?;
        w.press_for_render("r")?;
        let line = w.press_for_render("Left")?;
        ensure!(
            line.contains("[reflections off; camera turned -10 deg"),
            "{line}"
        );
        let rerendered = "A re-rendered from the moved camera [reflections on; camera turned -10";
        if !w.log.iter().any(|l| l.contains(rerendered)) {
            w.next_line_containing(rerendered, Duration::from_secs(10))?
                .context("A was not rendered again from the moved camera")?;
        }
        let title = w.press_until_title("m", |t| t.contains("|A-B| in sRGB levels"))?;
        ensure!(
            title.contains("| |A-B| of A: reflections on | B: reflections off |"),
            "A and B differ only in their switches: {title}"
        );
        let (a, b) = (Shown::new(&a), Shown::new(&b));
        let expected = common::compare::heat_map(&a, &b);
        let below = |image: &RgbImage| crop(image, 0, 50, SETTINGS.width, SETTINGS.height - 50);
        w.shoot_until("1-heat-map-turned", &expected, |shot| {
            compare_within(&below(shot), &below(&expected))
        })?;
        Ok(())
    };
    let steps: [Step; 2] = [
        (
            "orbit after freeze: Left with A frozen turns A too, and the heat-map compares one view",
            &both_turned,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(report, display, dir, "lesson01_mirror", &SIZE_ARGS, &steps);
}

/// preview heat-map: with A final and B a preview of a slow render, the heat-map and the
/// strip say B is a preview and how far its full frame has come, and give no largest
/// difference until B is final.
fn preview_heat_map_scenario(report: &mut Report, display: &str, dir: &Path) {
    let steps_taken = |w: &mut LessonWindow| {
        w.first_render()?;
        w.find_window()?;
        w.press_until_title("space", |t| t.contains("| showing B: "))?;
        w.press_until_title("2", |t| t.contains("showing B: max-depth 2 (preview, "))?;
        let title = w.press_until_title("m", |t| t.contains("|A-B| of A: "))?;
        ensure!(
            title.contains("B: max-depth 2 (preview, ")
                && title.contains("| B preview 1 spp, full frame "),
            "B is a preview, and says so: {title}"
        );
        ensure!(
            title.contains("|A-B| max: once both frames are final"),
            "no largest difference of a preview: {title}"
        );
        w.next_render(Duration::from_secs(60))?
            .context("B's full frame never came")?;
        let title = w.press_until_title("minus", |t| t.contains("exposure -1 stop"))?;
        ensure!(
            title.contains("|A-B| in sRGB levels, max ") && title.contains(" in linear radiance)"),
            "B final: its largest difference is given: {title}"
        );
        ensure!(!title.contains("preview"), "{title}");
        Ok(())
    };
    let steps: [Step; 2] = [
        (
            "preview heat-map: a preview is said to be one, with its progress, and has no largest difference",
            &steps_taken,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    let args = [&SIZE_ARGS[..], &["--spp", "1024"]].concat();
    run_scenario(report, display, dir, "lesson06_ray_depth", &args, &steps);
}

/// zoom and overlay: Z shows the pixels round the cursor blown up, in the top corner away
/// from it; H draws the keys over the picture; each again takes it away.
fn zoom_and_overlay_scenario(report: &mut Report, display: &str, dir: &Path) {
    use common::window::magnifier::{REACH, magnified};
    let plain = headless(&Tir::default());
    let zoom = |w: &mut LessonWindow| {
        let plain = plain.as_ref().map_err(|e| anyhow!("{e:#}"))?;
        w.first_render()?;
        w.find_window()?;
        w.press_until_title("z", |t| t.contains("| magnifier on"))?;
        w.move_mouse(40, 30)?;
        let layout = Layout::opening((SETTINGS.width, SETTINGS.height), 1.0);
        let cell = (SETTINGS.height / 3 / (2 * REACH + 1)).max(2);
        let big = magnified(plain, (40, 30), cell);
        let (left, top) = (SETTINGS.width - big.width() - layout.px / 2, 2 * layout.px);
        w.shoot_until("1-magnifier", &big, |shot| {
            compare_within(&crop(shot, left, top, big.width(), big.height()), &big)
        })?;
        w.press_until_title("z", |t| !t.contains("magnifier on"))?;
        w.shoot_matching("2-magnifier-gone", plain)?;
        Ok(())
    };
    let overlay = |w: &mut LessonWindow| {
        let plain = plain.as_ref().map_err(|e| anyhow!("{e:#}"))?;
        w.press_until_title("h", |t| t.contains("| H: hide the keys"))?;
        ensure!(
            w.log.iter().any(|l| l == "lesson04_tir: keys")
                || w.next_line_containing("lesson04_tir: keys", Duration::from_secs(5))?
                    .is_some(),
            "H lists no keys on stderr"
        );
        // The picture under the keys is darkened to a fifth: most pixels are dark now.
        let brightness = |image: &RgbImage| {
            image
                .pixels()
                .map(|p| p.0.iter().map(|&c| c as u64).sum::<u64>())
                .sum::<u64>()
        };
        w.shoot_until("3-help", plain, |shot| {
            let picture = crop(shot, 0, 0, SETTINGS.width, SETTINGS.height);
            ensure!(
                brightness(&picture) < brightness(plain) / 2,
                "the keys are not over the picture"
            );
            Ok(())
        })?;
        w.press_until_title("h", |t| !t.contains("H: hide the keys"))?;
        w.shoot_matching("4-help-gone", plain)?;
        Ok(())
    };
    let steps: [Step; 3] = [
        (
            "zoom: Z blows up the pixels round the cursor, nearest neighbour, away from it; Z again hides it",
            &zoom,
        ),
        (
            "overlay: H draws the keys over the picture (and lists them on stderr); H again hides them",
            &overlay,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(report, display, dir, "lesson04_tir", &SIZE_ARGS, &steps);
}

/// A camera a scene file may hold, at 1e18 and looking at -1e18: ten steps of Page Down would
/// take it to 1.8e19 (where the distances squared overflow `f32` and every pixel is NaN), the
/// first one already past ±1e18, where no scene file could put it. It stops there, and says so
/// on stderr and over the picture; the picture P saves then has no NaN pixel.
fn far_camera_scenario(report: &mut Report, display: &str, dir: &Path) {
    let scene = dir.join("far-camera.toml");
    let written = std::fs::read_to_string(default_scene::<Mirror>()).map(|text| {
        text.replacen(
            "position = [0.0, 1.6, 6.0]",
            "position = [0.0, 0.0, 1.0e18]",
            1,
        )
        .replacen(
            "look_at  = [0.0, 0.8, 0.0]",
            "look_at  = [0.0, 0.0, -1.0e18]",
            1,
        )
    });
    let written = written.and_then(|text| std::fs::write(&scene, text));
    // Ten steps out unchecked, as the window went before: NaN, which the window must not show.
    let unchecked_nan = || -> Result<usize> {
        let mut far = common::cli::load_scene(&scene)?;
        let orbit = common::window::orbit::Orbit {
            zoom: -10,
            ..Default::default()
        };
        far.camera = orbit.apply(&far.camera);
        let frame = render_lesson(&Mirror::default(), &far, SETTINGS, &Renderer::new(None)?);
        Ok(frame.nan_pixels())
    };
    let away = |w: &mut LessonWindow| {
        written.as_ref().map_err(|err| anyhow!("{err}"))?;
        let nan = unchecked_nan()?;
        ensure!(
            nan > 0,
            "ten steps out unchecked would show no NaN: the test tests nothing"
        );
        w.first_render()?;
        w.find_window()?;
        // Every step out is held: 1e18 - (-1e18) x 1.25 is 1.5e18.
        let mut held = None;
        for _ in 0..12 {
            w.press("Next")?;
            held = held
                .or(w.next_line_containing("the camera stops here", Duration::from_millis(400))?);
        }
        let held = match held {
            Some(line) => line,
            None => w
                .next_line_containing("the camera stops here", Duration::from_secs(10))?
                .context("twelve steps out and the camera never stopped")?,
        };
        ensure!(held.contains("within +-1e18"), "{held}");
        // Let the renders the presses started finish, then save what is shown.
        while w.next_render(Duration::from_secs(3))?.is_some() {}
        let line = w.press_for_line("p", ": wrote ")?;
        let logged = line
            .split_once(": wrote ")
            .map(|(_, path)| path)
            .context("no path in the line")?;
        let saved = image::open(w.cwd.join(logged))?.to_rgb8();
        let nan = saved
            .pixels()
            .filter(|p| p.0 == common::image_io::NAN_COLOR)
            .count();
        ensure!(
            nan == 0,
            "{nan} NaN pixels in the picture saved at the limit"
        );
        let zoomed = w
            .log
            .iter()
            .rev()
            .find(|l| l.contains("] rendered "))
            .context("no render logged")?;
        ensure!(
            zoomed.contains("[reflections on] rendered"),
            "the camera has not moved: {zoomed}"
        );
        Ok(())
    };
    let steps: [Step; 2] = [
        (
            "far camera: PgDn stops the camera inside the coordinates a scene file may hold, says so, and no pixel is NaN",
            &away,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    let scene_arg = scene.to_string_lossy().into_owned();
    let mut args = SIZE_ARGS.to_vec();
    args.extend(["--scene", &scene_arg]);
    run_scenario(report, display, dir, "lesson01_mirror", &args, &steps);
}

/// The camera keys: Left orbits the camera, rendering what the headless renderer renders from
/// there; Page Up moves it closer; Home brings back the scene's own camera; Down and Page Down
/// go the other way.
fn orbit_scenario(report: &mut Report, display: &str, dir: &Path) {
    use common::window::orbit::{DRAG_DEGREES, Orbit, STEP_DEGREES};
    let moved = |orbit: Orbit| -> Result<RgbImage> {
        let mut scene = common::cli::load_scene(&default_scene::<Mirror>())?;
        scene.camera = orbit.apply(&scene.camera);
        let frame = render_lesson(&Mirror::default(), &scene, SETTINGS, &Renderer::new(None)?);
        Ok(common::image_io::to_rgb8(&frame, false))
    };
    let scene_camera = common::cli::load_scene(&default_scene::<Mirror>())
        .map(|scene| scene.camera)
        .ok();
    let keys = |w: &mut LessonWindow| {
        let camera = scene_camera.context("no scene")?;
        w.first_render()?;
        w.find_window()?;
        let mut orbit = Orbit::default();
        ensure!(orbit.turn(-STEP_DEGREES, 0.0, &camera), "held");
        let line = w.press_for_render("Left")?;
        ensure!(line.contains("camera turned -10 deg"), "{line}");
        let turned = moved(orbit)?;
        ensure!(
            turned != headless(&Mirror::default())?,
            "the turn changes nothing"
        );
        w.shoot_matching("1-left", &turned)?;
        // A click explains the pixel as the turned camera sees it.
        let mut turned_scene = common::cli::load_scene(&default_scene::<Mirror>())?;
        turned_scene.camera = orbit.apply(&turned_scene.camera);
        let why = common::explain::explain(&Mirror::default(), &turned_scene, SETTINGS, (40, 30))
            .map_err(|err| anyhow!("{err}"))?
            .to_string();
        let mut said = None;
        for _ in 0..3 {
            w.click(40, 30)?;
            said = w.next_line_containing(
                "why B [reflections on; camera turned -10 deg",
                Duration::from_secs(3),
            )?;
            if said.is_some() {
                break;
            }
        }
        said.context("no ray tree after a click on the turned view")?;
        for want in why.lines() {
            let got = w
                .next_line_containing("", Duration::from_secs(5))?
                .context("the tree stops")?;
            ensure!(got == format!("  {want}"), "expected {want:?}, got {got:?}");
        }
        ensure!(orbit.zoom_by(1, &camera), "held");
        let line = w.press_for_render("Prior")?;
        ensure!(line.contains("zoom +1"), "{line}");
        w.shoot_matching("2-closer", &moved(orbit)?)?;
        let line = w.press_for_render("Home")?;
        ensure!(line.contains("[reflections on] rendered"), "{line}");
        w.shoot_matching("3-home", &headless(&Mirror::default())?)?;
        // The other way of each: Down lowers the camera, Page Down moves it away.
        let line = w.press_for_render("Down")?;
        ensure!(
            line.contains("turned 0 deg, raised -10 deg, zoom +0]"),
            "{line}"
        );
        let line = w.press_for_render("Next")?;
        ensure!(line.contains("raised -10 deg, zoom -1]"), "{line}");
        let line = w.press_for_render("Home")?;
        ensure!(line.contains("[reflections on] rendered"), "{line}");
        // Outside the split view a drag orbits, a quarter of a degree a pixel: 40 pixels left
        // and 20 down, less the first step (10 and 5), before which the drag is not yet told
        // from a click, turn the camera 7.5 degrees and raise it 3.75 (the log rounds them).
        w.drag(120, 40, 80, 60)?;
        let mut line = w
            .next_line_containing("camera turned ", Duration::from_secs(20))?
            .context("no render with the camera turned after a drag")?;
        // Each step of the drag may log its own render: the last one says where it ended.
        while let Some(later) = w.next_line_containing("camera turned ", Duration::from_secs(1))? {
            line = later;
        }
        let angle = |after: &str| -> Result<f32> {
            line.split(after)
                .nth(1)
                .and_then(|rest| rest.split(" deg").next())
                .and_then(|n| n.parse().ok())
                .with_context(|| format!("no angle after {after:?} in {line}"))
        };
        let (turned, raised) = (angle("camera turned ")?, angle("raised ")?);
        ensure!(
            line.contains("] rendered")
                && (20.0 * DRAG_DEGREES..=40.0 * DRAG_DEGREES).contains(&turned)
                && (10.0 * DRAG_DEGREES..=20.0 * DRAG_DEGREES).contains(&raised),
            "a drag of 40 pixels left and 20 down turns the camera by 5 to 10 degrees and \
             raises it by 2.5 to 5: {line}"
        );
        let line = w.press_for_render("Home")?;
        ensure!(line.contains("[reflections on] rendered"), "{line}");
        // The wheel zooms: up closer, down away (X's buttons 4 and 5). Under Xvfb one notch
        // is sometimes seen in two frames, and zooms two steps, so only the way is checked.
        for (button, way) in [(4, "zoom +"), (5, "zoom -")] {
            let line = w.wheel_for_render(button)?;
            ensure!(
                line.contains(way) && line.contains("] rendered"),
                "wheel {button}: {line}"
            );
            let line = w.press_for_render("Home")?;
            ensure!(line.contains("[reflections on] rendered"), "{line}");
        }
        Ok(())
    };
    let steps: [Step; 2] = [
        (
            "orbit: Left turns the camera (a click explains the turned view), PgUp moves it closer, Home brings it back, Down and PgDn the other way, a drag turns it too, the wheel zooms",
            &keys,
        ),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(report, display, dir, "lesson01_mirror", &SIZE_ARGS, &steps);
}

fn crop(image: &RgbImage, x: u32, y: u32, width: u32, height: u32) -> RgbImage {
    image::imageops::crop_imm(image, x, y, width, height).to_image()
}

/// `shot` equals `expected` within the snapshot tests' rounding.
fn compare_within(shot: &RgbImage, expected: &RgbImage) -> Result<()> {
    let cmp = common::snapshot::compare(shot, expected, DEFAULT_TOLERANCE.max_channel_diff)
        .map_err(|e| anyhow!(e))?;
    ensure!(
        cmp.within(DEFAULT_TOLERANCE),
        "{}",
        cmp.describe(DEFAULT_TOLERANCE)
    );
    Ok(())
}

/// Pixels of exactly the acne highlight's colour.
fn magenta_pixels(image: &RgbImage) -> usize {
    image
        .pixels()
        .filter(|p| p.0 == common::image_io::ACNE_COLOR)
        .count()
}

fn headless<L: Lesson>(lesson: &L) -> Result<RgbImage> {
    Ok(common::image_io::to_rgb8(&headless_frame(lesson)?, false))
}

fn headless_frame<L: Lesson>(lesson: &L) -> Result<Frame> {
    headless_frame_at(lesson, SETTINGS)
}

fn headless_at<L: Lesson>(lesson: &L, settings: RenderSettings) -> Result<RgbImage> {
    Ok(common::image_io::to_rgb8(
        &headless_frame_at(lesson, settings)?,
        false,
    ))
}

fn headless_frame_at<L: Lesson>(lesson: &L, settings: RenderSettings) -> Result<Frame> {
    let scene = common::cli::load_scene(&default_scene::<L>())?;
    Ok(render_lesson(
        lesson,
        &scene,
        settings,
        &Renderer::new(None)?,
    ))
}

type Step<'a> = (&'a str, &'a dyn Fn(&mut LessonWindow) -> Result<()>);

#[derive(Default)]
struct Report {
    passed: usize,
    failed: usize,
}

impl Report {
    fn record(&mut self, check: &str, result: Result<(), String>) {
        match result {
            Ok(()) => {
                self.passed += 1;
                println!("{check} ... ok");
            }
            Err(message) => {
                self.failed += 1;
                println!("{check} ... FAILED\n{}", indent(&message));
            }
        }
    }
}

/// With `--out`, a lesson renders to the file and ends, display or not.
fn out_opens_no_window(display: &str, dir: &Path) -> Result<(), String> {
    let out = dir.join("out_given.png");
    let mut child = Command::new(std::env::current_exe().map_err(|e| e.to_string())?)
        .args(SIZE_ARGS)
        .arg("--out")
        .arg(&out)
        .env(CHILD_VAR, "lesson01_mirror")
        .env("DISPLAY", display)
        .env_remove("WAYLAND_DISPLAY")
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .map_err(|e| e.to_string())?;
    let deadline = Instant::now() + Duration::from_secs(20);
    loop {
        if let Some(status) = child.try_wait().map_err(|e| e.to_string())? {
            if !status.success() {
                return Err(format!("ended with {status}"));
            }
            return match image::open(&out) {
                Ok(image) if image.width() == 160 => Ok(()),
                Ok(image) => Err(format!("wrote {}x{}", image.width(), image.height())),
                Err(err) => Err(format!("no image at {}: {err}", out.display())),
            };
        }
        if Instant::now() > deadline {
            let _ = child.kill();
            let _ = child.wait();
            return Err("still running after 20 s: a window opened".into());
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// `DISPLAY` names a display no server answers: the lesson says it cannot open a window,
/// renders to `out/lesson06_ray_depth.png` in its working folder, and exits 0. The window's
/// first render starts before the window is asked for, so this is also the path where that
/// render is given up.
fn unopenable_display_renders_to_a_file(dir: &Path) -> Result<(), String> {
    let cwd = dir.join("unopenable");
    std::fs::create_dir_all(&cwd).map_err(|e| e.to_string())?;
    let output = Command::new(std::env::current_exe().map_err(|e| e.to_string())?)
        .args(SIZE_ARGS)
        .args(["--spp", "64"])
        .current_dir(&cwd)
        .env(CHILD_VAR, "lesson06_ray_depth")
        .env("DISPLAY", ":4095")
        .env_remove("WAYLAND_DISPLAY")
        .stdin(Stdio::null())
        .output()
        .map_err(|e| e.to_string())?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    if !output.status.success() {
        return Err(format!("ended with {}: {stderr}", output.status));
    }
    if !stderr.contains("lesson06_ray_depth: cannot open a window (") {
        return Err(format!("did not say it cannot open a window: {stderr}"));
    }
    let out = cwd.join("out/lesson06_ray_depth.png");
    match image::open(&out) {
        Ok(image) if image.width() == 160 => Ok(()),
        Ok(image) => Err(format!("wrote {}x{}", image.width(), image.height())),
        Err(err) => Err(format!("no image at {}: {err}", out.display())),
    }
}

/// Runs `steps` in order on one window of `lesson`. A step needs the state the ones before
/// left, so after a failure the rest are reported as not run, and count as failed.
fn run_scenario(
    report: &mut Report,
    display: &str,
    dir: &Path,
    lesson: &'static str,
    args: &[&str],
    steps: &[Step],
) {
    let mut window = LessonWindow::spawn(lesson, display, args, dir);
    for (i, (check, step)) in steps.iter().enumerate() {
        let check = format!("window: {lesson} {check}");
        let result = match &mut window {
            Ok(w) => step(w).map_err(|err| format!("{err:#}\n{}", w.stderr_report())),
            Err(err) => Err(format!("{err:#}")),
        };
        let failed = result.is_err();
        report.record(&check, result);
        if failed {
            for (rest, _) in &steps[i + 1..] {
                report.record(
                    &format!("window: {lesson} {rest}"),
                    Err("not run: an earlier step failed".into()),
                );
            }
            return;
        }
    }
}

/// A lesson running as a child process, with its window on the test's display.
struct LessonWindow {
    name: &'static str,
    child: Child,
    display: String,
    dir: PathBuf,
    /// The lesson's working folder, where P saves (`out/` in it).
    cwd: PathBuf,
    stderr: Receiver<String>,
    log: Vec<String>,
    window: Option<String>,
    /// A screenshot a step keeps for a later step to compare with.
    first_shot: Option<RgbImage>,
}

impl LessonWindow {
    fn spawn(name: &'static str, display: &str, args: &[&str], dir: &Path) -> Result<Self> {
        // Its own empty folder, so that P saves there and not in the workbook.
        let cwd = dir.join(format!("{name}-cwd"));
        std::fs::create_dir_all(&cwd)?;
        let mut child = Command::new(std::env::current_exe()?)
            .args(args)
            .current_dir(&cwd)
            .env(CHILD_VAR, name)
            .env("DISPLAY", display)
            // minifb tries Wayland before X11: keep the child off a desktop's compositor.
            .env_remove("WAYLAND_DISPLAY")
            .env_remove("WAYLAND_SOCKET")
            .env_remove("XDG_RUNTIME_DIR")
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .context("cannot start the lesson process")?;
        let pipe = child.stderr.take().context("no stderr pipe")?;
        let (send, stderr) = mpsc::channel();
        // A thread, because reading the pipe blocks and every wait here needs a timeout.
        std::thread::spawn(move || {
            for line in BufReader::new(pipe).lines().map_while(Result::ok) {
                if send.send(line).is_err() {
                    break;
                }
            }
        });
        let (display, dir) = (display.to_string(), dir.to_path_buf());
        Ok(LessonWindow {
            name,
            child,
            display,
            dir,
            cwd,
            stderr,
            log: Vec::new(),
            window: None,
            first_shot: None,
        })
    }

    /// The next "rendered" line on stderr (the window logs one per render), or `None` if
    /// none comes within `timeout`.
    fn next_render(&mut self, timeout: Duration) -> Result<Option<String>> {
        self.next_line_containing("] rendered ", timeout)
    }

    /// The next line on stderr that contains `needle`, or `None` if none comes within
    /// `timeout`.
    fn next_line_containing(&mut self, needle: &str, timeout: Duration) -> Result<Option<String>> {
        let deadline = Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.stderr.recv_timeout(left) {
                Ok(line) => {
                    self.log.push(line.clone());
                    if line.contains(needle) {
                        return Ok(Some(line));
                    }
                }
                Err(RecvTimeoutError::Timeout) => return Ok(None),
                Err(RecvTimeoutError::Disconnected) => bail!("the lesson exited"),
            }
        }
    }

    fn first_render(&mut self) -> Result<String> {
        let line = self.next_render(Duration::from_secs(60))?;
        line.context("no \"rendered\" line within 60 s")
    }

    fn find_window(&mut self) -> Result<()> {
        let deadline = Instant::now() + Duration::from_secs(10);
        loop {
            let found = tool(
                &self.display,
                "xdotool",
                &["search", "--onlyvisible", "--name", self.name],
            );
            if let Some(id) = found
                .ok()
                .and_then(|out| out.lines().next().map(str::to_string))
            {
                self.window = Some(id);
                return Ok(());
            }
            ensure!(
                Instant::now() < deadline,
                "no visible window named {} within 10 s",
                self.name
            );
            sleep(Duration::from_millis(100));
        }
    }

    /// Presses `key` and returns the render it causes. A press can still be missed under
    /// Xvfb, so it is retried when no render follows; a render shows it was not missed, so a
    /// retry cannot press a switch twice.
    fn press_for_render(&mut self, key: &str) -> Result<String> {
        for _ in 0..3 {
            self.press(key)?;
            if let Some(line) = self.next_render(Duration::from_secs(5))? {
                return Ok(line);
            }
            eprintln!(
                "window: {}: {key} seems missed, pressing it again",
                self.name
            );
        }
        bail!("no render after pressing {key} 3 times")
    }

    /// Presses `key` and returns the stderr line containing `needle` that it causes, pressing
    /// again when none follows (for keys whose effect does not depend on how often they are
    /// pressed, such as P).
    fn press_for_line(&mut self, key: &str, needle: &str) -> Result<String> {
        for _ in 0..3 {
            self.press(key)?;
            if let Some(line) = self.next_line_containing(needle, Duration::from_secs(5))? {
                return Ok(line);
            }
            eprintln!(
                "window: {}: {key} seems missed, pressing it again",
                self.name
            );
        }
        bail!("no line with {needle:?} after pressing {key} 3 times")
    }

    /// Presses `key` until the window's title satisfies `wanted`, and returns the title. The
    /// title shows the state (A logs nothing), so a retry only follows a press that was missed.
    fn press_until_title(&mut self, key: &str, wanted: impl Fn(&str) -> bool) -> Result<String> {
        let mut title = self.title()?;
        for _ in 0..3 {
            self.press(key)?;
            let deadline = Instant::now() + Duration::from_secs(5);
            while Instant::now() < deadline {
                title = self.title()?;
                if wanted(&title) {
                    return Ok(title);
                }
                sleep(Duration::from_millis(50));
            }
            eprintln!(
                "window: {}: {key} seems missed, pressing it again",
                self.name
            );
        }
        bail!("after pressing {key} 3 times the title is still {title:?}")
    }

    fn title(&self) -> Result<String> {
        let id = self.window.as_deref().context("window not found yet")?;
        let name = tool(&self.display, "xdotool", &["getwindowname", id])?;
        Ok(name.trim_end().to_string())
    }

    fn press(&self, key: &str) -> Result<()> {
        let id = self.window.as_deref().context("window not found yet")?;
        // There is no window manager: the pointer on the window (80, 45 is the middle of
        // 160x90) and an explicit focus send the keys there. The key is held for 150 ms
        // because minifb's X11 backend reports a press one frame after it arrives and drops
        // it if the release has arrived by then, which a bare `xdotool key` often does.
        let args = ["mousemove", "--window", id, "80", "45", "windowfocus", id];
        let args = [&args[..], &["keydown", key, "sleep", "0.15", "keyup", key]].concat();
        tool(&self.display, "xdotool", &args).map(drop)
    }

    fn close_with_escape(&mut self) -> Result<()> {
        for _ in 0..3 {
            self.press("Escape")?;
            if let Some(status) = wait_exit(&mut self.child, Duration::from_secs(5))? {
                ensure!(status.success(), "the lesson exited with {status}");
                return Ok(());
            }
            eprintln!(
                "window: {}: Escape seems missed, pressing it again",
                self.name
            );
        }
        bail!("the lesson still runs after pressing Escape 3 times")
    }

    /// Screenshots the window until `check` passes on it (within 5 s, as [`Self::shoot_matching`]
    /// waits); `expected` is saved beside it for a person to look at.
    fn shoot_until(
        &self,
        step: &str,
        expected: &RgbImage,
        check: impl Fn(&RgbImage) -> Result<()>,
    ) -> Result<RgbImage> {
        let id = self.window.clone().context("window not found yet")?;
        let path = |what: &str| self.dir.join(format!("{}-{step}-{what}.png", self.name));
        let (shot_path, expected_path) = (path("window"), path("expected"));
        common::image_io::write_png(expected, &expected_path)?;
        let deadline = Instant::now() + Duration::from_secs(5);
        loop {
            let target = format!("png:{}", shot_path.display());
            tool(&self.display, "import", &["-window", &id, &target])?;
            let shot = image::open(&shot_path)?.to_rgb8();
            match check(&shot) {
                Ok(()) => return Ok(shot),
                Err(why) if Instant::now() > deadline => {
                    bail!("window {}: {why:#}", shot_path.display())
                }
                Err(_) => sleep(Duration::from_millis(200)),
            }
        }
    }

    /// Screenshots the window until its picture, below the label of the side shown (the top
    /// [`LABEL_ROWS`] rows), is `expected`.
    fn shoot_below_label(&self, step: &str, expected: &RgbImage) -> Result<RgbImage> {
        let (width, height) = expected.dimensions();
        let below = |image: &RgbImage| crop(image, 0, LABEL_ROWS, width, height - LABEL_ROWS);
        self.shoot_until(step, expected, |shot| {
            ensure!(
                shot.width() >= width && shot.height() >= height,
                "screenshot too small"
            );
            compare_within(&below(shot), &below(expected))
        })
    }

    /// Resizes the window to `width` x `height`, and waits a few frames.
    fn resize(&self, width: u32, height: u32) -> Result<()> {
        let id = self.window.as_deref().context("window not found yet")?;
        let (w, h) = (width.to_string(), height.to_string());
        tool(
            &self.display,
            "xdotool",
            &["windowmove", id, "0", "0", "windowsize", id, &w, &h],
        )?;
        sleep(Duration::from_millis(300));
        Ok(())
    }

    /// Moves the pointer to `(x, y)` of the window, and waits a few frames.
    fn move_mouse(&self, x: u32, y: u32) -> Result<()> {
        let id = self.window.as_deref().context("window not found yet")?;
        let (x, y) = (x.to_string(), y.to_string());
        tool(
            &self.display,
            "xdotool",
            &["mousemove", "--window", id, &x, &y],
        )?;
        sleep(Duration::from_millis(200));
        Ok(())
    }

    /// Screenshots the split view until its left of `divider` is `a` and its right `b`, but
    /// for the line (two pixels either side) and the labels (the top [`LABEL_ROWS`] rows).
    fn shoot_split(&self, step: &str, a: &RgbImage, b: &RgbImage, divider: u32) -> Result<()> {
        let (width, height) = a.dimensions();
        let (top, left, right) = (LABEL_ROWS, divider - 2, divider + 2);
        let halves = |shot: &RgbImage| {
            ensure!(
                shot.width() >= width && shot.height() >= height,
                "screenshot too small"
            );
            let part =
                |image: &RgbImage, x0: u32, x1: u32| crop(image, x0, top, x1 - x0, height - top);
            compare_within(&part(shot, 0, left), &part(a, 0, left)).context("left half: A")?;
            compare_within(&part(shot, right, width), &part(b, right, width))
                .context("right half: B")
        };
        self.shoot_until(step, b, halves).map(drop)
    }

    /// Drags the mouse with the left button from `(x0, y0)` to `(x1, y1)` in small steps, each
    /// held longer than a frame (the window polls the mouse once a frame).
    fn drag(&self, x0: u32, y0: u32, x1: u32, y1: u32) -> Result<()> {
        let id = self.window.as_deref().context("window not found yet")?;
        let mut args: Vec<String> = [
            "mousemove",
            "--window",
            id,
            &x0.to_string(),
            &y0.to_string(),
        ]
        .map(String::from)
        .to_vec();
        args.extend(["windowfocus", id, "mousedown", "1", "sleep", "0.1"].map(String::from));
        for i in 1..=4 {
            let x = x0 as i64 + (x1 as i64 - x0 as i64) * i / 4;
            let y = y0 as i64 + (y1 as i64 - y0 as i64) * i / 4;
            args.extend(["mousemove", "--window", id].map(String::from));
            args.extend([x.to_string(), y.to_string(), "sleep".into(), "0.1".into()]);
        }
        args.extend(["mouseup", "1", "sleep", "0.2"].map(String::from));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        tool(&self.display, "xdotool", &args).map(drop)
    }

    /// Turns the mouse wheel a notch over the picture (`button` 4 up, 5 down) and returns the
    /// render it causes; one retry, as a notch can fall between the window's polls. A second
    /// notch would zoom twice, so a retry only follows when no render came at all.
    fn wheel_for_render(&mut self, button: u32) -> Result<String> {
        let id = self.window.clone().context("window not found yet")?;
        for _ in 0..2 {
            let button = button.to_string();
            let args = ["mousemove", "--window", &id, "80", "45", "click", &button];
            tool(&self.display, "xdotool", &args)?;
            if let Some(line) = self.next_render(Duration::from_secs(5))? {
                return Ok(line);
            }
            eprintln!("window: {}: wheel {button} seems missed, again", self.name);
        }
        bail!("no render after turning the wheel twice")
    }

    /// Clicks the left button on pixel `(x, y)` of the window, held longer than a frame.
    fn click(&self, x: u32, y: u32) -> Result<()> {
        let id = self.window.as_deref().context("window not found yet")?;
        let (x, y) = (x.to_string(), y.to_string());
        let args = ["mousemove", "--window", id, &x, &y, "windowfocus", id];
        let args = [
            &args[..],
            &["mousedown", "1", "sleep", "0.15", "mouseup", "1"],
        ]
        .concat();
        tool(&self.display, "xdotool", &args).map(drop)
    }

    /// Screenshots the window until it shows `expected`: the "rendered" line is logged just
    /// before the frame is drawn, so the first screenshot may still show the previous one.
    fn shoot_matching(&self, step: &str, expected: &RgbImage) -> Result<RgbImage> {
        let id = self.window.clone().context("window not found yet")?;
        let path = |what: &str| self.dir.join(format!("{}-{step}-{what}.png", self.name));
        let (shot_path, expected_path) = (path("window"), path("expected"));
        common::image_io::write_png(expected, &expected_path)?;
        let deadline = Instant::now() + Duration::from_secs(5);
        loop {
            let target = format!("png:{}", shot_path.display());
            tool(&self.display, "import", &["-window", &id, &target])?;
            let shot = image::open(&shot_path)?.to_rgb8();
            let (w, h) = expected.dimensions();
            let why = if shot.width() < w || shot.height() < h {
                format!(
                    "screenshot is {}x{}, smaller than the {w}x{h} render",
                    shot.width(),
                    shot.height()
                )
            } else {
                // Anything beyond the top-left render size would be a border, not the buffer.
                let shot = image::imageops::crop_imm(&shot, 0, 0, w, h).to_image();
                let cmp =
                    common::snapshot::compare(&shot, expected, DEFAULT_TOLERANCE.max_channel_diff)
                        .map_err(|e| anyhow!(e))?;
                // The window's buffer is the render, so only rounding may differ, as for
                // snapshots.
                if cmp.within(DEFAULT_TOLERANCE) {
                    return Ok(shot);
                }
                let diff_path = path("diff");
                common::image_io::write_png(
                    &common::snapshot::diff_image(&shot, expected),
                    &diff_path,
                )?;
                format!(
                    "{}; diff: {}",
                    cmp.describe(DEFAULT_TOLERANCE),
                    diff_path.display()
                )
            };
            if Instant::now() > deadline {
                bail!(
                    "window {} does not show {}: {why}",
                    shot_path.display(),
                    expected_path.display()
                );
            }
            sleep(Duration::from_millis(200));
        }
    }

    /// Everything the lesson wrote on stderr, for a failure message.
    fn stderr_report(&mut self) -> String {
        let _ = wait_exit(&mut self.child, Duration::from_millis(300));
        self.log.extend(self.stderr.try_iter());
        format!("lesson stderr:\n{}", indent(&self.log.join("\n")))
    }
}

impl Drop for LessonWindow {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A private X server, stopped when dropped.
struct Xvfb {
    child: Child,
    display: String,
    files: [PathBuf; 2],
}

impl Xvfb {
    fn start(dir: &Path) -> Result<Xvfb> {
        for n in 90..190 {
            let socket = PathBuf::from(format!("/tmp/.X11-unix/X{n}"));
            let lock = PathBuf::from(format!("/tmp/.X{n}-lock"));
            if socket.exists() || lock.exists() {
                continue;
            }
            let log = File::create(dir.join("xvfb.log"))?;
            let child = Command::new("Xvfb")
                // -noreset: by default the server resets when its last client leaves, and a
                // window opened during the reset fails (XOpenDisplay), between scenarios.
                .args([&format!(":{n}"), "-noreset", "-screen", "0", "2048x1280x24"])
                .stdin(Stdio::null())
                .stdout(log.try_clone()?)
                .stderr(log)
                .spawn()
                .context("cannot start Xvfb")?;
            let mut xvfb = Xvfb {
                child,
                display: format!(":{n}"),
                files: [socket, lock],
            };
            let deadline = Instant::now() + Duration::from_secs(10);
            while !xvfb.files[0].exists() {
                // Another server may have taken the number since the check: try the next.
                if xvfb.child.try_wait()?.is_some() {
                    break;
                }
                ensure!(
                    Instant::now() < deadline,
                    "Xvfb {} made no socket within 10 s",
                    xvfb.display
                );
                sleep(Duration::from_millis(50));
            }
            if xvfb.files[0].exists() {
                return Ok(xvfb);
            }
        }
        bail!("no free X display number in :90 to :189")
    }
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        // SIGTERM lets Xvfb remove its socket and lock; SIGKILL only if it will not go.
        let _ = Command::new("kill")
            .arg(self.child.id().to_string())
            .status();
        if !matches!(
            wait_exit(&mut self.child, Duration::from_secs(3)),
            Ok(Some(_))
        ) {
            let _ = self.child.kill();
            let _ = self.child.wait();
            for file in &self.files {
                let _ = std::fs::remove_file(file);
            }
        }
    }
}

/// Runs an X tool on `display` (never on the test's own), with a timeout; returns stdout.
fn tool(display: &str, program: &str, args: &[&str]) -> Result<String> {
    let mut child = Command::new(program)
        .args(args)
        .env("DISPLAY", display)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("cannot run {program}"))?;
    let command = format!("{program} {}", args.join(" "));
    if wait_exit(&mut child, Duration::from_secs(10))?.is_none() {
        let _ = child.kill();
        let _ = child.wait();
        bail!("`{command}` did not finish within 10 s");
    }
    let output = child.wait_with_output()?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    ensure!(
        output.status.success(),
        "`{command}` failed ({}): {}",
        output.status,
        stderr.trim()
    );
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

fn wait_exit(child: &mut Child, timeout: Duration) -> Result<Option<ExitStatus>> {
    let deadline = Instant::now() + timeout;
    loop {
        if let Some(status) = child.try_wait()? {
            return Ok(Some(status));
        }
        if Instant::now() >= deadline {
            return Ok(None);
        }
        sleep(Duration::from_millis(20));
    }
}

/// `target/window-test/`, emptied, for screenshots left for a person to look at.
fn prepare_out_dir() -> Result<PathBuf> {
    let target = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .parent()
        .context("no target dir")?;
    let dir = target.join("window-test");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    Ok(dir)
}

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|path| std::env::split_paths(&path).any(|dir| dir.join(program).is_file()))
}

fn indent(text: &str) -> String {
    text.lines()
        .map(|line| format!("    {line}"))
        .collect::<Vec<_>>()
        .join("\n")
}
