//! Drives a real lesson window on its own virtual X display (Xvfb): the window must show
//! exactly the headless render, react to the lesson's keys, and close on Esc.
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
use common::lesson::{Lesson, default_scene, render_lesson};
use common::render::{RenderSettings, Renderer};
use image::RgbImage;
use lesson01_mirror::Switches as Mirror;
use lesson02_epsilon::{Offset, Switches as Epsilon};

const CHILD_VAR: &str = "WORKBOOK_WINDOW_CHILD";
const SIZE_ARGS: [&str; 4] = ["--width", "160", "--height", "90"];
const SETTINGS: RenderSettings = RenderSettings {
    width: 160,
    height: 90,
    spp: 1,
};
/// The window's buffer is the render, so only rounding should differ (as for snapshots).
const MAX_CHANNEL_DIFF: u8 = 2;
const MAX_DIFFERING_FRACTION: f64 = 0.001;

fn main() -> ExitCode {
    match std::env::var(CHILD_VAR).as_deref() {
        Ok("lesson01_mirror") => return common::cli::main::<Mirror>(),
        Ok("lesson02_epsilon") => return common::cli::main::<Epsilon>(),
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
        ("opens and matches the headless render", &opens),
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
    let opens = |w: &mut LessonWindow| {
        let line = w.first_render()?;
        ensure!(
            line.contains("[reflections on]"),
            "unexpected first render: {line}"
        );
        w.find_window()
    };
    let r_key = |w: &mut LessonWindow| {
        let line = w.press_for_render("r")?;
        ensure!(
            line.contains("[reflections off]"),
            "expected reflections off, got: {line}"
        );
        Ok(())
    };
    let steps: [Step; 3] = [
        ("opens and renders", &opens),
        ("R turns reflections off", &r_key),
        ("Esc closes it with exit status 0", &|w| {
            w.close_with_escape()
        }),
    ];
    run_scenario(report, display, dir, "lesson01_mirror", &SIZE_ARGS, &steps);
}

fn headless<L: Lesson>(lesson: &L) -> Result<RgbImage> {
    let scene = common::cli::load_scene(&default_scene::<L>())?;
    let frame = render_lesson(lesson, &scene, SETTINGS, &Renderer::new(None)?);
    Ok(common::image_io::to_rgb8(&frame, false))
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
    stderr: Receiver<String>,
    log: Vec<String>,
    window: Option<String>,
    /// The first screenshot, for a later step to compare with.
    first_shot: Option<RgbImage>,
}

impl LessonWindow {
    fn spawn(name: &'static str, display: &str, args: &[&str], dir: &Path) -> Result<Self> {
        let mut child = Command::new(std::env::current_exe()?)
            .args(args)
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
            stderr,
            log: Vec::new(),
            window: None,
            first_shot: None,
        })
    }

    /// The next "rendered" line on stderr (the window logs one per render), or `None` if
    /// none comes within `timeout`.
    fn next_render(&mut self, timeout: Duration) -> Result<Option<String>> {
        let deadline = Instant::now() + timeout;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.stderr.recv_timeout(left) {
                Ok(line) => {
                    self.log.push(line.clone());
                    if line.contains("] rendered ") {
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
                let cmp = common::snapshot::compare(&shot, expected, MAX_CHANNEL_DIFF)
                    .map_err(|e| anyhow!(e))?;
                if cmp.differing_fraction() <= MAX_DIFFERING_FRACTION {
                    return Ok(shot);
                }
                let diff_path = path("diff");
                common::image_io::write_png(
                    &common::snapshot::diff_image(&shot, expected),
                    &diff_path,
                )?;
                format!(
                    "{} of {} pixels differ by more than {MAX_CHANNEL_DIFF} levels (largest {}); diff: {}",
                    cmp.differing_pixels,
                    cmp.total_pixels,
                    cmp.max_channel_diff,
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
                .args([&format!(":{n}"), "-screen", "0", "1280x800x24"])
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
