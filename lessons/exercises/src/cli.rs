//! The checker's command line: `check [NN]`, `watch [NN]`.

use std::path::PathBuf;
use std::process::ExitCode;

use common::compare::DIFFER_LEVELS;
use exercises_shim::swap::Swap;

use crate::checks::{EXERCISES, Exercise, LESSONS, Place, Verdict};
use crate::functions::Functions;
use crate::render::{self, Comparison};

const USAGE: &str = "usage: cargo run --release -p exercises -- check [NN] | watch [NN]
  check      run every exercise's checks (NN: only lesson NN's, 01 to 06), render each lesson
             whose exercises all pass with your functions beside the workbook's
  watch      the same, again each time lessons/exercises/src/yours.rs is saved";

/// The student's file, as the checker watches it.
pub fn yours_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("src/yours.rs")
}

/// Runs the command line `args` (without the program's name).
pub fn main(args: &[String]) -> ExitCode {
    let words: Vec<&str> = args.iter().map(String::as_str).collect();
    let (command, lesson) = match words.as_slice() {
        [command] => (*command, None),
        [command, lesson] => match parse_lesson(lesson) {
            Ok(lesson) => (*command, Some(lesson)),
            Err(message) => return bad_input(&message),
        },
        _ => ("", None),
    };
    match command {
        "check" => check(lesson),
        "watch" => crate::watch::watch(lesson),
        "-h" | "--help" | "help" => {
            let printed = common::console::print_lines([USAGE]);
            ExitCode::from(u8::from(printed.is_err()))
        }
        _ => bad_input("expected check or watch, and at most a lesson number"),
    }
}

fn bad_input(message: &str) -> ExitCode {
    eprintln!("error: {message}\n{USAGE}");
    ExitCode::from(2)
}

/// A lesson number as a student types it: `3` or `03`, from 1 to [`LESSONS`].
pub fn parse_lesson(text: &str) -> Result<u32, String> {
    match text.parse::<u32>() {
        Ok(lesson) if (1..=LESSONS).contains(&lesson) => Ok(lesson),
        Ok(_) => Err(format!(
            "there is no lesson {text}: the lessons are 01 to {LESSONS:02}"
        )),
        Err(_) => Err(format!(
            "expected a lesson number from 01 to {LESSONS:02}, found {text:?}"
        )),
    }
}

/// Checks lesson `only` (or every lesson), prints what each check found, renders each
/// checked lesson whose exercises all pass, and ends with the progress over every lesson.
pub fn check(only: Option<u32>) -> ExitCode {
    let (lines, all_pass) = report(only);
    if let Err(err) = common::console::print_lines(&lines) {
        eprintln!("error: {err:#}");
        return ExitCode::from(1);
    }
    if all_pass {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

/// What [`check`] prints, line by line, and whether every exercise checked passed (and its
/// lesson rendered).
pub fn report(only: Option<u32>) -> (Vec<String>, bool) {
    let mut out = Vec::new();
    let yours = Functions::yours();
    let verdicts: Vec<Verdict> = EXERCISES.iter().map(|e| e.run(&yours)).collect();
    let passed_swaps: Vec<Swap> = EXERCISES
        .iter()
        .zip(&verdicts)
        .filter_map(|(exercise, verdict)| match (&exercise.place, verdict) {
            (Place::Swapped(swap), Verdict::Passed) => Some(*swap),
            _ => None,
        })
        .collect();
    let mut all_pass = true;
    let (mut questions_right, mut questions) = (0, 0);
    for lesson in (1..=LESSONS).filter(|l| only.is_none_or(|only| only == *l)) {
        out.push(format!("Lesson {lesson:02}"));
        let mine: Vec<(&Exercise, &Verdict)> = EXERCISES
            .iter()
            .zip(&verdicts)
            .filter(|(e, _)| e.lesson == lesson)
            .collect();
        for (exercise, verdict) in &mine {
            print_verdict(&mut out, exercise, verdict);
        }
        if mine.iter().all(|(_, verdict)| **verdict == Verdict::Passed) {
            all_pass &= print_render(&mut out, lesson, &yours, &mine, &passed_swaps);
        } else {
            all_pass = false;
            out.push(format!(
                "  render: once every exercise of lesson {lesson:02} passes"
            ));
        }
        let (lines, right, asked) = answers_of(lesson);
        out.push(format!(
            "  README questions ({right} of {asked} right; answers in \
             lessons/answers/lesson{lesson:02}.toml):"
        ));
        out.extend(lines.into_iter().map(|line| format!("    {line}")));
        questions_right += right;
        questions += asked;
        all_pass &= right == asked;
    }
    out.push(format!(
        "{}; README questions: {questions_right} of {questions} right",
        progress(&verdicts)
    ));
    (out, all_pass)
}

fn print_verdict(out: &mut Vec<String>, exercise: &Exercise, verdict: &Verdict) {
    let name = exercise.function;
    match verdict {
        Verdict::Passed => match exercise.place {
            Place::Swapped(_) => out.push(format!("  {name}: passes")),
            Place::TestsAlone(why) => out.push(format!(
                "  {name}: passes (checked by its tests alone: {why})"
            )),
        },
        Verdict::NotStarted => out.push(format!("  {name}: not started (still todo!())")),
        Verdict::Wrong(failure) => out.push(format!("  {name}: wrong: {failure}")),
    }
}

/// The render of `lesson` with `swaps` in place, and what it says; false when it failed.
fn print_render(
    out: &mut Vec<String>,
    lesson: u32,
    yours: &Functions,
    mine: &[(&Exercise, &Verdict)],
    swaps: &[Swap],
) -> bool {
    let picture = render::picture_path(lesson);
    match render::compare_lesson(lesson, yours, swaps, render::SIZE, &picture) {
        Ok(comparison) => {
            print_comparison(out, &comparison, mine, &picture);
            true
        }
        Err(err) => {
            out.push(format!("  render: failed: {err:#}"));
            false
        }
    }
}

fn print_comparison(
    out: &mut Vec<String>,
    comparison: &Comparison,
    mine: &[(&Exercise, &Verdict)],
    picture: &std::path::Path,
) {
    let own: Vec<Swap> = mine
        .iter()
        .filter_map(|(exercise, _)| match exercise.place {
            Place::Swapped(swap) => Some(swap),
            Place::TestsAlone(_) => None,
        })
        .collect();
    let used: Vec<String> = comparison
        .calls
        .iter()
        .filter(|(swap, calls)| *calls > 0 || own.contains(swap))
        .map(|(swap, calls)| match calls {
            0 => format!(
                "{} (not called: the default switches do not use it)",
                name_of(*swap)
            ),
            _ => format!("{} ({calls} calls)", name_of(*swap)),
        })
        .collect();
    let (width, height) = render::SIZE;
    out.push(format!(
        "  render: {} at {width}x{height}, the workbook's beside yours with the heat-map: {}",
        comparison.package,
        picture.display()
    ));
    out.push(format!(
        "    your functions in the render: {}",
        if used.is_empty() {
            "none".to_string()
        } else {
            used.join(", ")
        }
    ));
    let d = &comparison.difference;
    out.push(format!(
        "    mean_abs {:.6}, max_abs {:.6}, max_levels {}, frac_differ {:.6}",
        d.mean_abs, d.max_abs, d.max_levels, d.frac_differ
    ));
    match comparison.worst {
        None if d.max_levels == 0 => out.push("    the same picture as the workbook's".to_string()),
        None => out.push(format!(
            "    no pixel more than {DIFFER_LEVELS} levels from the workbook's (rounding)"
        )),
        Some((x, y, levels)) => out.push(format!(
            "    most different at pixel {x},{y} ({levels} levels); how the workbook traces it: \
             cargo run --release -p {} -- --width {width} --height {height} --explain {x},{y}",
            comparison.package
        )),
    }
}

fn name_of(swap: Swap) -> &'static str {
    EXERCISES
        .iter()
        .find(|e| matches!(e.place, Place::Swapped(s) if s == swap))
        .map_or("?", |e| e.function)
}

/// "7 of 13 done; next: 04 critical angle".
pub fn progress(verdicts: &[Verdict]) -> String {
    let done = verdicts.iter().filter(|v| **v == Verdict::Passed).count();
    let next = EXERCISES
        .iter()
        .zip(verdicts)
        .find(|(_, v)| **v != Verdict::Passed);
    match next {
        Some((exercise, _)) => format!(
            "{done} of {} done; next: {:02} {}",
            EXERCISES.len(),
            exercise.lesson,
            exercise.title
        ),
        None => format!("{done} of {} done: every exercise passes", EXERCISES.len()),
    }
}

/// What `lessons/answers` says of lesson `lesson`'s README questions (its answers file,
/// `lessons/answers/lessonNN.toml`), line by line, and how many are right of how many.
pub fn answers_of(lesson: u32) -> (Vec<String>, usize, usize) {
    match answers::check(lesson) {
        Ok(verdicts) => {
            let right = verdicts
                .iter()
                .filter(|v| matches!(v.outcome, answers::Outcome::Right { .. }))
                .count();
            let lines = verdicts.iter().flat_map(answers::Verdict::lines).collect();
            (lines, right, verdicts.len())
        }
        Err(err) => (
            vec![format!("the answers cannot be checked: {err:#}")],
            0,
            0,
        ),
    }
}
