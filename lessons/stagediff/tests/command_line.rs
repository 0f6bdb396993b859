//! `stagediff` as a person runs it: the line about the switches, colour only where asked for,
//! a lesson against itself, the scene both render, and bad input (a bad `--switches` too)
//! refused with exit code 2 before anything is done.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::lesson::Lesson;
use lesson03_snell::Switches as Snell;
use lesson04_tir::Switches as Tir;

/// `stagediff ARGS` in the folder `dir`, with tiny renders unless `args` sizes them, and
/// without `NO_COLOR` unless `no_color` gives it.
fn stagediff(dir: &Path, args: &[&str], no_color: Option<&str>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_stagediff"));
    command.current_dir(dir).args(args).env_remove("NO_COLOR");
    if !args.contains(&"--width") && !args.contains(&"--help") {
        command.args(["--width", "8", "--height", "8"]);
    }
    if let Some(value) = no_color {
        command.env("NO_COLOR", value);
    }
    command.output().expect("stagediff runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8(bytes.to_vec()).expect("UTF-8")
}

fn scratch() -> tempfile::TempDir {
    tempfile::tempdir().expect("a scratch folder")
}

/// The long flags of lesson `L`'s switches, from its own clap declaration.
fn flags<L: Lesson>() -> Vec<String> {
    L::augment_args(clap::Command::new("flags"))
        .get_arguments()
        .filter_map(|arg| arg.get_long().map(String::from))
        .collect()
}

/// The label of the key whose action lesson `L` says is `flag`'s ("tir on/off").
fn key_of<L: Lesson>(flag: &str) -> String {
    L::keys()
        .into_iter()
        .find(|binding| binding.action.starts_with(&format!("{flag} ")))
        .map(|binding| binding.label.to_string())
        .expect("a key")
}

#[test]
fn the_switches_lesson_04_adds_are_named_with_their_keys() {
    let dir = scratch();
    let (snell, tir) = (flags::<Snell>(), flags::<Tir>());
    let added: Vec<&String> = tir.iter().filter(|flag| !snell.contains(flag)).collect();
    assert_eq!(added, ["tir"], "what lesson 04 adds");
    assert!(snell.iter().all(|flag| tir.contains(flag)));
    let key = key_of::<Tir>("tir");
    assert_eq!(key, "I");

    let forward = stagediff(dir.path(), &["03", "04", "--out", "a.png"], None);
    assert!(forward.status.success(), "{forward:?}");
    let said = text(&forward.stderr);
    let expected = format!(
        "lesson04_tir adds --tir (key {key}); keeps all {} switches of lesson03_snell",
        snell.len()
    );
    assert_eq!(said.lines().next(), Some(expected.as_str()), "{said}");

    let backward = stagediff(dir.path(), &["04", "03", "--out", "b.png"], None);
    assert!(backward.status.success(), "{backward:?}");
    let said = text(&backward.stderr);
    let expected = format!(
        "lesson03_snell drops --tir (key {key}); keeps {} switches of lesson04_tir",
        snell.len()
    );
    assert_eq!(said.lines().next(), Some(expected.as_str()), "{said}");
    // Backwards, the diff runs from 04 to 03: lesson 04's lines are the removed ones.
    let diff = text(&backward.stdout);
    assert!(diff.starts_with(
        "--- lessons/lesson04_tir/src/lib.rs\n+++ lessons/lesson03_snell/src/lib.rs\n"
    ));
    assert!(
        diff.lines()
            .any(|line| line == "-        pub tir: Toggle => key(I, Flip),")
    );
}

#[test]
fn the_diff_is_coloured_only_when_asked_or_on_a_terminal() {
    let dir = scratch();
    let escape = '\x1b';
    // Into a pipe, `auto` is plain.
    let auto = stagediff(dir.path(), &["03", "04", "--out", "x.png"], None);
    assert!(auto.status.success());
    assert!(!text(&auto.stdout).contains(escape));
    assert!(text(&auto.stdout).contains("\n+        pub tir: Toggle"));
    let never = stagediff(
        dir.path(),
        &["03", "04", "--out", "x.png", "--color", "never"],
        None,
    );
    assert!(!text(&never.stdout).contains(escape));
    assert_eq!(never.stdout, auto.stdout);
    // `always` colours whatever NO_COLOR says: the flag is the person's latest word.
    for no_color in [None, Some("1")] {
        let always = stagediff(
            dir.path(),
            &["03", "04", "--out", "x.png", "--color", "always"],
            no_color,
        );
        let coloured = text(&always.stdout);
        assert!(coloured.contains("\x1b[32m+        pub tir: Toggle => key(I, Flip),\x1b[0m"));
        assert!(coloured.contains("\x1b[31m-"));
        assert!(coloured.contains("\x1b[36m@@ -"));
        // Without its escapes, the coloured diff is the plain one.
        let stripped = coloured
            .replace("\x1b[1m", "")
            .replace("\x1b[31m", "")
            .replace("\x1b[32m", "")
            .replace("\x1b[36m", "")
            .replace("\x1b[0m", "");
        assert_eq!(stripped, text(&auto.stdout));
        // The messages on stderr are never coloured.
        assert!(!text(&always.stderr).contains(escape));
    }
}

/// `auto` on a terminal: a pseudo-terminal made by `script`, where it is installed.
#[test]
fn a_terminal_gets_colour_unless_no_color_is_set() {
    let script = Path::new("/usr/bin/script");
    if !script.exists() {
        eprintln!("skipped: no /usr/bin/script to give stagediff a terminal");
        return;
    }
    let dir = scratch();
    let run = |no_color: Option<&str>| {
        let line = format!(
            "{} 03 04 --width 8 --height 8 --out x.png 2>/dev/null",
            env!("CARGO_BIN_EXE_stagediff")
        );
        let mut command = Command::new(script);
        command
            .current_dir(dir.path())
            .args(["-qec", &line, "/dev/null"])
            .env_remove("NO_COLOR");
        if let Some(value) = no_color {
            command.env("NO_COLOR", value);
        }
        let output = command.output().expect("script runs");
        assert!(output.status.success(), "{output:?}");
        text(&output.stdout)
    };
    assert!(run(None).contains("\x1b[32m+"));
    assert!(
        run(Some("")).contains("\x1b[32m+"),
        "an empty NO_COLOR is unset"
    );
    assert!(!run(Some("1")).contains('\x1b'));
}

#[test]
fn a_lesson_against_itself_has_an_empty_diff_and_says_so() {
    let dir = scratch();
    for (a, b) in [("03", "03"), ("3", "lesson03_snell"), ("lesson03", "03")] {
        let output = stagediff(dir.path(), &[a, b, "--out", "same.png"], None);
        assert!(output.status.success(), "{output:?}");
        assert!(output.stdout.is_empty(), "{a} {b}");
        let said = text(&output.stderr);
        assert!(
            said.contains("lesson03_snell and lesson03_snell: the same tracer, the diff is empty"),
            "{said}"
        );
        assert!(
            said.contains("keeps all 9 switches of lesson03_snell"),
            "{said}"
        );
        assert!(said.contains("stagediff: wrote same.png"), "{said}");
    }
}

/// Without `--out`, the picture goes to `out/stagediff_AA_BB.png` in the current folder.
#[test]
fn the_picture_goes_where_it_says() {
    let dir = scratch();
    let output = stagediff(dir.path(), &["4", "lesson01"], None);
    assert!(output.status.success(), "{output:?}");
    let said = text(&output.stderr);
    assert!(
        said.ends_with("stagediff: wrote out/stagediff_04_01.png\n"),
        "{said}"
    );
    assert!(dir.path().join("out/stagediff_04_01.png").is_file());
    assert_eq!(
        std::fs::read_dir(dir.path().join("out")).unwrap().count(),
        1,
        "no temporary file is left"
    );
}

/// Both lessons render the later one's scene, and stderr says which, as the picture does not.
#[test]
fn stderr_says_which_scene_both_rendered() {
    let dir = scratch();
    let tir_scene = common::lesson::default_scene::<Tir>();
    for (a, b) in [("03", "04"), ("04", "03"), ("4", "4")] {
        let output = stagediff(dir.path(), &[a, b, "--out", "x.png"], None);
        assert!(output.status.success(), "{output:?}");
        let said = text(&output.stderr);
        let line = format!("stagediff: both lessons on {}\n", tir_scene.display());
        assert!(said.contains(&line), "{a} {b}: {said}");
    }
    std::fs::copy(&tir_scene, dir.path().join("mine.toml")).unwrap();
    let output = stagediff(dir.path(), &["03", "04", "--scene", "mine.toml"], None);
    assert!(output.status.success(), "{output:?}");
    assert!(text(&output.stderr).contains("stagediff: both lessons on mine.toml\n"));
}

/// Lesson 06's defaults are lesson 05's: said, with the way to see what lesson 06 adds.
#[test]
fn the_same_picture_from_two_lessons_is_said_with_the_way_out() {
    let dir = scratch();
    let hint = "stagediff: the same picture with default switches; --switches \"...\" sets \
                lesson06_ray_depth's";
    for (a, b) in [("05", "06"), ("06", "05")] {
        let said = text(&stagediff(dir.path(), &[a, b, "--out", "x.png"], None).stderr);
        assert!(said.contains(hint), "{a} {b}: {said}");
    }
    let with_switches = stagediff(
        dir.path(),
        &["05", "06", "--switches", "--max-depth 2", "--out", "x.png"],
        None,
    );
    assert!(with_switches.status.success(), "{with_switches:?}");
    assert!(!text(&with_switches.stderr).contains(hint));
    // Lessons that differ on the scene need no hint.
    let said = text(&stagediff(dir.path(), &["03", "04", "--out", "x.png"], None).stderr);
    assert!(!said.contains("the same picture"), "{said}");
}

/// Exit code 2, one clear `error:` line, nothing on stdout, no file written, no panic.
fn assert_refused(args: &[&str], says: &str) {
    let dir = scratch();
    let output = stagediff(dir.path(), args, None);
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
    assert!(stderr.contains(says), "{args:?}: {stderr}");
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    assert!(output.stdout.is_empty(), "{args:?}");
    let left: Vec<PathBuf> = walk(dir.path());
    assert!(left.is_empty(), "{args:?} left {left:?}");
}

fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            found.extend(walk(&path));
        } else {
            found.push(path);
        }
    }
    found
}

#[test]
fn bad_input_is_exit_code_2_with_a_clear_message() {
    assert_refused(&["07", "04"], "no lesson \"07\": give a number from 1 to 6");
    assert_refused(&["03", "lesson04_snell"], "no lesson \"lesson04_snell\"");
    assert_refused(
        &["03"],
        "the following required arguments were not provided",
    );
    assert_refused(&[], "the following required arguments were not provided");
    assert_refused(
        &["03", "04", "--out", "x.txt"],
        "--out: stagediff draws a picture, so x.txt must end in .png",
    );
    assert_refused(
        &["03", "04", "--out", "x.exr"],
        "--out: stagediff draws a picture, so x.exr must end in .png",
    );
    assert_refused(
        &["03", "04", "--out", "folder.png/"],
        "--out: cannot write folder.png/",
    );
    assert_refused(
        &["03", "04", "--color", "sometimes"],
        "invalid value 'sometimes'",
    );
    assert_refused(
        &["03", "04", "--width", "0"],
        "invalid value '0' for '--width",
    );
    assert_refused(
        &["03", "04", "--width", "16384", "--height", "16384"],
        "--width x --height is 268435456 pixels; at most 67108864",
    );
    assert_refused(
        &["03", "04", "--scene", "missing.toml", "--out", "x.png"],
        "error: bad scene: ",
    );
}

/// `--switches` goes to the later lesson's own parser: a flag it lacks (lesson 05 has no
/// `--max-depth`, whichever side it is on), a bad value, a flag that is no switch, or nothing.
#[test]
fn a_bad_switch_is_refused_naming_the_flag() {
    assert_refused(
        &["05", "06", "--switches", "--bogus 2"],
        "error: --switches \"--bogus 2\": unexpected argument '--bogus' found",
    );
    for (a, b) in [("04", "05"), ("05", "04")] {
        assert_refused(
            &[a, b, "--switches", "--max-depth 2"],
            "unexpected argument '--max-depth' found",
        );
    }
    assert_refused(
        &["05", "06", "--switches", "--max-depth deep"],
        "invalid value 'deep' for '--max-depth <N>'",
    );
    assert_refused(
        &["05", "06", "--switches", "--width 9"],
        "--width is not a switch",
    );
    assert_refused(
        &["05", "06", "--switches", " "],
        "give the switches B changes",
    );
    assert_refused(
        &["06", "05", "--switches", ""],
        "give the switches A changes",
    );
}

#[test]
fn help_lists_the_flags_and_says_where_each_output_goes() {
    let dir = scratch();
    let output = stagediff(dir.path(), &["--help"], None);
    assert!(output.status.success());
    let help = text(&output.stdout);
    for flag in [
        "--out",
        "--scene",
        "--switches",
        "--width",
        "--height",
        "--color",
    ] {
        assert!(help.contains(flag), "{flag}");
    }
    assert!(help.contains("The diff goes to stdout"));
}

/// Both renders are estimated before either starts, and a refusal names the side, its
/// lesson and its switches: lesson 06 at `--max-depth 63` at a lesson's full size is past
/// the bound whichever side it is on.
#[test]
fn a_render_too_costly_is_refused_before_either_renders_naming_its_side() {
    let size = ["--width", "960", "--height", "540", "--out", "x.png"];
    let b_later = [&["05", "06", "--switches", "--max-depth 63"][..], &size].concat();
    assert_refused(
        &b_later,
        "error: B: lesson06_ray_depth --max-depth 63: this render would cast about",
    );
    let a_later = [&["06", "05", "--switches", "--max-depth 63"][..], &size].concat();
    assert_refused(
        &a_later,
        "error: A: lesson06_ray_depth --max-depth 63: this render would cast about",
    );
    // What it says to lower or raise is what stagediff has: no --spp, and its own
    // --max-rays, which holds for either side.
    assert_refused(
        &a_later,
        "past --max-rays 1e10: lower the depth (--switches \"--max-depth N\") or the size, or \
         raise --max-rays to go ahead",
    );
    let small = ["--width", "32", "--height", "18", "--out", "x.png"];
    let cheap = [&["04", "05", "--max-rays", "1e3"][..], &small].concat();
    assert_refused(
        &cheap,
        "error: A: lesson04_tir: this render would cast about",
    );
    assert_refused(
        &[&["04", "05", "--max-rays", "0"][..], &small].concat(),
        "expected a number from 1 to 1e30, found \"0\"",
    );
}
