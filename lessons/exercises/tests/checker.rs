//! The checker as a student meets it: the real binary on the file as it stands, bad input, and
//! the swapped tracers it renders with.

use std::process::Command;

use exercises::checks::{EXERCISES, Verdict};
use exercises::cli::{parse_lesson, progress};
use exercises::functions::Functions;
use exercises::render::compare_lesson;
use exercises_shim::swap::Swap;

/// The swaps are one set for the process: a render test holds this while it renders.
static RENDERING: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn checker(args: &[&str]) -> std::process::Output {
    let folder = tempfile::tempdir().unwrap();
    Command::new(env!("CARGO_BIN_EXE_exercises"))
        .args(args)
        .current_dir(folder.path())
        .output()
        .unwrap()
}

/// Each exercise's line says what its checks find in-process, and a stub still `todo!()`
/// says "not started" with no panic message on stderr (as shipped, every exercise is one).
#[test]
fn the_checker_says_not_started_for_a_stub_and_never_prints_a_panic() {
    let output = checker(&["check"]);
    let stdout = String::from_utf8(output.stdout).unwrap();
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!stdout.contains("panicked at"), "{stdout}");
    let yours = Functions::yours();
    let verdicts: Vec<Verdict> = EXERCISES.iter().map(|e| e.run(&yours)).collect();
    for (exercise, verdict) in EXERCISES.iter().zip(&verdicts) {
        let line = stdout
            .lines()
            .find(|line| {
                line.trim_start()
                    .starts_with(&format!("{}:", exercise.function))
            })
            .unwrap_or_else(|| panic!("no line for {}: {stdout}", exercise.function));
        let said = match verdict {
            Verdict::Passed => "passes",
            Verdict::NotStarted => "not started",
            Verdict::Wrong(_) => "wrong:",
        };
        assert!(line.contains(said), "{line}");
    }
    // The last line: the exercises' progress, then the README questions' (each lesson's
    // answers file, as shipped unanswered).
    let last = stdout.lines().last().unwrap_or_default();
    assert!(last.starts_with(&progress(&verdicts)), "{stdout}");
    let asked: usize = (1..=6).map(|l| answers::check(l).unwrap().len()).sum();
    let right: usize = (1..=6)
        .flat_map(|l| answers::check(l).unwrap())
        .filter(|v| matches!(v.outcome, answers::Outcome::Right { .. }))
        .count();
    assert!(
        last.ends_with(&format!("; README questions: {right} of {asked} right")),
        "{last}"
    );
    let fourth = answers::check(4).unwrap();
    let fourth_right = fourth
        .iter()
        .filter(|v| matches!(v.outcome, answers::Outcome::Right { .. }))
        .count();
    let heading = format!(
        "  README questions ({fourth_right} of {} right; answers in lessons/answers/lesson04.toml):",
        fourth.len()
    );
    assert!(stdout.contains(&heading), "{stdout}");
    let all = verdicts.iter().all(|v| *v == Verdict::Passed) && right == asked;
    assert_eq!(
        output.status.code(),
        Some(if all { 0 } else { 1 }),
        "{stdout}"
    );
}

#[test]
fn a_lesson_that_does_not_exist_is_bad_input() {
    for args in [
        &["check", "07"][..],
        &["check", "0"],
        &["watch", "x"],
        &["grade"],
        &[],
    ] {
        let output = checker(args);
        assert_eq!(output.status.code(), Some(2), "{args:?}");
        let stderr = String::from_utf8(output.stderr).unwrap();
        assert!(stderr.starts_with("error: "), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    let stderr = String::from_utf8(checker(&["check", "07"]).stderr).unwrap();
    assert!(stderr.contains("there is no lesson 07"), "{stderr}");
}

#[test]
fn lessons_are_numbered_as_a_student_types_them() {
    assert_eq!(parse_lesson("03"), Ok(3));
    assert_eq!(parse_lesson("6"), Ok(6));
    for bad in ["0", "07", "-1", "three", ""] {
        assert!(parse_lesson(bad).is_err(), "{bad}");
    }
}

#[test]
fn progress_names_the_first_exercise_not_done() {
    let mut verdicts = vec![Verdict::Passed; EXERCISES.len()];
    verdicts[3] = Verdict::NotStarted;
    verdicts[7] = Verdict::Wrong(String::new());
    let said = progress(&verdicts);
    let next = &EXERCISES[3];
    let (done, all) = (EXERCISES.len() - 2, EXERCISES.len());
    assert_eq!(
        said,
        format!(
            "{done} of {all} done; next: {:02} {}",
            next.lesson, next.title
        )
    );
    let done = progress(&vec![Verdict::Passed; all]);
    assert!(done.starts_with(&format!("{all} of {all} done")), "{done}");
}

/// With nothing swapped in, each swapped tracer (the lesson's `lib.rs` built against the
/// shim) renders exactly the lesson's pixels, and the picture holds the three side by side.
/// With the workbook's own functions swapped in, it still does, and each was called.
#[test]
fn the_swapped_tracers_are_the_lessons_with_the_workbook_s_functions() {
    let _rendering = RENDERING
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let folder = tempfile::tempdir().unwrap();
    let (width, height) = (48, 27);
    let workbook = Functions::workbook();
    let mut called = Vec::new();
    for lesson in 1..=6 {
        let out = folder.path().join(format!("exercises_{lesson:02}.png"));
        for swaps in [&[][..], &Swap::ALL] {
            let comparison = compare_lesson(lesson, &workbook, swaps, (width, height), &out);
            let comparison = comparison.unwrap();
            assert_eq!(
                comparison.difference.max_abs, 0.0,
                "lesson {lesson}, {swaps:?}"
            );
            assert_eq!(comparison.worst, None, "lesson {lesson}");
            let picture = image::open(&out).unwrap();
            let gap = common::compare::GAP;
            assert_eq!(
                (picture.width(), picture.height()),
                (3 * width + 2 * gap, height)
            );
            called.extend(
                comparison
                    .calls
                    .iter()
                    .filter(|(_, n)| *n > 0)
                    .map(|(s, _)| *s),
            );
        }
    }
    // Schlick is only called with `--fresnel schlick`, which no default sets.
    for swap in Swap::ALL.into_iter().filter(|s| *s != Swap::Schlick) {
        assert!(called.contains(&swap), "{swap:?} never called");
    }
    let out = folder.path().join("x.png");
    assert!(compare_lesson(7, &workbook, &[], (width, height), &out).is_err());
}

/// A function swapped in is what the render calls: one polarisation only changes lesson 05's
/// picture, and a stub's panic in a render thread comes back as words.
#[test]
fn a_swapped_in_function_is_what_the_render_calls() {
    let _rendering = RENDERING
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    let folder = tempfile::tempdir().unwrap();
    let out = folder.path().join("exercises_05.png");
    let mut wrong = Functions::workbook();
    wrong.fresnel = |cos_i, n1, n2| {
        let rs = common::optics::fresnel(cos_i, n1, n2).rs;
        common::optics::Fresnel { rs, rp: rs }
    };
    let comparison = compare_lesson(5, &wrong, &[Swap::Fresnel], (64, 36), &out).unwrap();
    assert!(comparison.difference.frac_differ > 0.0);
    let (x, y, levels) = comparison.worst.expect("a pixel that differs");
    assert!(x < 64 && y < 36 && levels > common::compare::DIFFER_LEVELS);
    let mut stub = Functions::workbook();
    stub.reflect = |_, _| todo!();
    let err = compare_lesson(1, &stub, &[Swap::Reflect], (32, 18), &out).err();
    let err = format!("{:#}", err.expect("a todo!() reflect rendered"));
    assert!(
        err.contains("panicked") && err.contains("not yet implemented"),
        "{err}"
    );
}

/// A report that cannot be written (`> /dev/full`) is an error with exit code 1, not a panic.
#[test]
fn a_full_stdout_is_an_error_not_a_panic() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_exercises"))
        .args(["check", "01"])
        .current_dir(tempfile::tempdir().unwrap().path())
        .stdout(full)
        .output()
        .unwrap();
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot write to standard output"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
}
