//! Every question's right answer, measured by the workbook, is accepted; a wrong one (outside
//! the tolerance, or another choice) is refused without being told the answer; unanswered,
//! malformed and missing files and lessons are said so.

use std::path::{Path, PathBuf};
use std::process::Command;

use answers::{
    Expected, Kind, LESSONS, Outcome, Question, Verdict, answers_path, blank_file, check,
    check_file, questions,
};

/// A scratch folder for one test's files.
fn scratch(test: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("answers-{test}-"))
        .tempdir()
        .expect("a scratch folder")
}

/// `text` written to `name` in `dir`.
fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("an answers file");
    path
}

/// An answer as the file writes it.
fn toml_value(answer: &Expected) -> String {
    match answer {
        Expected::Number(x) => format!("{x:?}"),
        Expected::Choice(option) => format!("\"{option}\""),
    }
}

/// A wrong answer to `question`, whose right one is `right`: outside the tolerance, or another
/// option.
fn wrong(question: &Question, right: &Expected) -> Expected {
    match (question.kind, right) {
        (Kind::Number { tolerance, .. }, Expected::Number(x)) => {
            Expected::Number(x + 2.0 * tolerance + 1.0)
        }
        (Kind::Choice { options }, Expected::Choice(option)) => {
            Expected::Choice(options.iter().find(|o| *o != option).expect("two options"))
        }
        _ => panic!("{}: the answer is not of the question's kind", question.key),
    }
}

/// An answers file giving `answers[i]` to question `i`.
fn file_of(questions: &[Question], answers: &[Expected]) -> String {
    questions
        .iter()
        .zip(answers)
        .map(|(q, a)| format!("{} = {}\n", q.key, toml_value(a)))
        .collect()
}

fn outcomes(verdicts: &[Verdict]) -> Vec<&Outcome> {
    verdicts.iter().map(|v| &v.outcome).collect()
}

#[test]
fn every_right_answer_is_accepted_and_every_wrong_one_refused() {
    let dir = scratch("right-wrong");
    for lesson in LESSONS {
        let questions = questions(lesson).unwrap();
        let right: Vec<Expected> = questions
            .iter()
            .map(|q| q.measured().unwrap().answer)
            .collect();
        let path = write(dir.path(), "right.toml", &file_of(&questions, &right));
        for verdict in check_file(lesson, &path).unwrap() {
            assert!(
                matches!(&verdict.outcome, Outcome::Right { explanation } if explanation.len() > 80),
                "{}: {:?}",
                verdict.id,
                verdict.outcome
            );
        }
        let wrong: Vec<Expected> = questions
            .iter()
            .zip(&right)
            .map(|(q, r)| wrong(q, r))
            .collect();
        let path = write(dir.path(), "wrong.toml", &file_of(&questions, &wrong));
        for (verdict, right) in check_file(lesson, &path).unwrap().iter().zip(&right) {
            let Outcome::Wrong { why } = &verdict.outcome else {
                panic!("{}: {:?}", verdict.id, verdict.outcome);
            };
            if let Expected::Choice(option) = right {
                let named = format!("\"{option}\"");
                assert!(!why.contains(&named), "{}: {why}", verdict.id);
            }
        }
    }
}

/// A number just inside its tolerance is right, as the question promises; by as much again
/// outside, it is wrong, and says by how much in the question's unit.
#[test]
fn a_number_is_right_within_its_tolerance_and_no_further() {
    let dir = scratch("tolerance");
    let lesson = 4;
    let questions = questions(lesson).unwrap();
    let (i, question, tolerance) = questions
        .iter()
        .enumerate()
        .find_map(|(i, q)| match q.kind {
            Kind::Number { tolerance, .. } if tolerance > 0.0 => Some((i, q, tolerance)),
            _ => None,
        })
        .expect("a question with a tolerance");
    let Expected::Number(right) = question.measured().unwrap().answer else {
        panic!("a number question measures a number");
    };
    for (off, is_right) in [(0.9, true), (-0.9, true), (1.5, false), (-1.5, false)] {
        let answer = right + off * tolerance;
        let path = write(
            dir.path(),
            "near.toml",
            &format!("{} = {answer:?}\n", question.key),
        );
        let outcome = &check_file(lesson, &path).unwrap()[i].outcome;
        match outcome {
            Outcome::Right { .. } => assert!(is_right, "{answer}: {outcome:?}"),
            Outcome::Wrong { why } => {
                assert!(!is_right, "{answer}: {why}");
                let said = if off > 0.0 {
                    "Too high, but near"
                } else {
                    "Too low, but near"
                };
                assert!(why.starts_with(said), "{why}");
                assert!(!why.contains(&format!("{right}")), "gives it away: {why}");
            }
            other => panic!("{answer}: {other:?}"),
        }
    }
}

/// The shipped files are unanswered, and are what `--blank` writes: each question's text and
/// kind in its comment.
#[test]
fn the_shipped_files_are_unanswered_and_repeat_the_questions() {
    for lesson in LESSONS {
        let path = answers_path(lesson).unwrap();
        let shipped = std::fs::read_to_string(&path).unwrap();
        assert_eq!(shipped, blank_file(lesson).unwrap(), "{}", path.display());
        let verdicts = check(lesson).unwrap();
        assert_eq!(verdicts.len(), questions(lesson).unwrap().len());
        for verdict in &verdicts {
            assert_eq!(verdict.outcome, Outcome::NotAnswered, "{}", verdict.id);
            assert!(verdict.id.starts_with(&format!("{lesson:02}.")));
        }
        for question in questions(lesson).unwrap() {
            let first_words: String = question
                .text
                .split_whitespace()
                .take(4)
                .collect::<Vec<_>>()
                .join(" ");
            assert!(shipped.contains(&first_words), "{first_words}");
            assert!(shipped.contains(&format!("\n{} = \"\"\n", question.key)));
        }
    }
}

#[test]
fn a_malformed_file_is_unreadable_and_names_the_line() {
    let dir = scratch("malformed");
    let path = write(
        dir.path(),
        "broken.toml",
        "# answers\nq1 = 0.3\nq2 = \"both\n",
    );
    let verdicts = check_file(4, &path).unwrap();
    let name = path.display().to_string();
    for outcome in outcomes(&verdicts) {
        let Outcome::Unreadable { error } = outcome else {
            panic!("{outcome:?}");
        };
        assert!(error.starts_with(&format!("{name}:3:")), "{error}");
    }
}

#[test]
fn an_answer_of_the_wrong_kind_is_unreadable_and_names_its_line_and_key() {
    let dir = scratch("wrong-kind");
    let path = write(
        dir.path(),
        "kinds.toml",
        "q1 = \"0.3\"\n\nq2 = 3\nq3 = \"\"\n",
    );
    let verdicts = check_file(4, &path).unwrap();
    let name = path.display().to_string();
    let error = |i: usize| match &verdicts[i].outcome {
        Outcome::Unreadable { error } => error.clone(),
        other => panic!("{other:?}"),
    };
    assert!(
        error(0).starts_with(&format!("{name}:1:6: `q1`")),
        "{}",
        error(0)
    );
    assert!(error(0).contains("number"), "{}", error(0));
    assert!(
        error(1).starts_with(&format!("{name}:3:6: `q2`")),
        "{}",
        error(1)
    );
    assert!(error(1).contains("\"picture\""), "{}", error(1));
    assert_eq!(verdicts[2].outcome, Outcome::NotAnswered);
    assert_eq!(verdicts[3].outcome, Outcome::NotAnswered, "a key left out");
}

#[test]
fn a_key_that_is_no_question_and_a_missing_file_are_said() {
    let dir = scratch("unknown");
    let path = write(dir.path(), "extra.toml", "q1 = \"\"\nq9 = 1\n");
    for outcome in outcomes(&check_file(4, &path).unwrap()) {
        assert!(
            matches!(outcome, Outcome::Unreadable { error } if error.contains(":2:6: `q9`")),
            "{outcome:?}"
        );
    }
    let missing = dir.path().join("nowhere.toml");
    for outcome in outcomes(&check_file(4, &missing).unwrap()) {
        assert!(
            matches!(outcome, Outcome::Unreadable { error } if error.contains("nowhere.toml")),
            "{outcome:?}"
        );
    }
}

/// A named pipe, a device, a folder, a file over 1 MiB or not UTF-8 as the answers file is
/// refused at once, saying what it is, as a scene file would be: never a wait for a writer
/// that never comes, nor a read that never ends.
#[test]
fn an_answers_file_that_is_not_a_small_text_file_is_refused_at_once() {
    let dir = scratch("not-a-file");
    let fifo = dir.path().join("pipe.toml");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let large = write(dir.path(), "large.toml", &"# a comment\n".repeat(100_000));
    let binary = dir.path().join("binary.toml");
    std::fs::write(&binary, [0xff, 0xfe, b'q']).unwrap();
    let cases = [
        (fifo, "it is a named pipe (FIFO), not a regular file"),
        ("/dev/zero".into(), "it is a device, not a regular file"),
        (
            dir.path().to_path_buf(),
            "it is a folder, not a regular file",
        ),
        (large, "larger than 1048576 bytes (1 MiB)"),
        (binary, "it is not UTF-8 text"),
    ];
    for (path, says) in cases {
        for outcome in outcomes(&check_file(4, &path).unwrap()) {
            assert!(
                matches!(outcome, Outcome::Unreadable { error } if error.contains(says)),
                "{path:?}: {outcome:?}"
            );
        }
    }
}

/// What a wrong or unreadable answer is told, in its words: far is not "near", an exact
/// count "must be exact", an infinite number or a word where a number in degrees goes is no
/// number, and a choice not listed is told the choices.
#[test]
fn a_wrong_or_unreadable_answer_is_told_what_is_expected() {
    let dir = scratch("told");
    let told = |lesson: u32, text: &str, question: usize| {
        let path = write(dir.path(), "told.toml", text);
        match &check_file(lesson, &path).unwrap()[question].outcome {
            Outcome::Wrong { why } => why.clone(),
            Outcome::Unreadable { error } => error.clone(),
            other => panic!("{text}: {other:?}"),
        }
    };
    // 04.1 is a fraction to 0.01, and far below any right answer at 10.
    let far = told(4, "q1 = 10.0\n", 0);
    assert!(far.starts_with("Too high (right is within 0.01)"), "{far}");
    let exact = told(4, "q4 = 1000000000\n", 3);
    assert!(exact.starts_with("Too high (it must be exact)"), "{exact}");
    let infinite = told(4, "q1 = inf\n", 0);
    assert!(
        infinite.contains("the answer is a finite number"),
        "{infinite}"
    );
    let degrees = told(3, "q2 = \"forty\"\n", 1);
    assert!(
        degrees.contains("the answer is a number in degrees, written without quotes"),
        "{degrees}"
    );
    let choice = told(4, "q2 = \"maybe\"\n", 1);
    assert!(
        choice.contains(r#"the answer is one of "picture", "circle", "both" or "neither""#),
        "{choice}"
    );
}

#[test]
fn a_lesson_that_does_not_exist_is_an_error() {
    for lesson in [0, 7, 99] {
        let err = check(lesson).unwrap_err().to_string();
        assert!(err.contains(&format!("no lesson {lesson}")), "{err}");
        assert!(answers_path(lesson).is_err());
        assert!(blank_file(lesson).is_err());
    }
}

/// The command's exit code: 0 all right, 1 some unanswered or wrong, 2 bad input.
#[test]
fn the_command_exits_by_what_it_found() {
    let dir = scratch("command");
    let lesson = 5;
    let questions = questions(lesson).unwrap();
    let right: Vec<Expected> = questions
        .iter()
        .map(|q| q.measured().unwrap().answer)
        .collect();
    let all_right = write(dir.path(), "right.toml", &file_of(&questions, &right));
    let one_left = write(
        dir.path(),
        "one.toml",
        &file_of(&questions[..1], &right[..1]),
    );
    let unreadable = write(dir.path(), "bad.toml", "q1 = [\n");
    let run = |args: &[&str]| {
        let output = Command::new(env!("CARGO_BIN_EXE_answers"))
            .args(args)
            .output()
            .expect("the command runs");
        (
            output.status.code(),
            String::from_utf8_lossy(&output.stdout).into_owned(),
        )
    };
    let file = |path: &Path| path.display().to_string();
    let (code, out) = run(&["05", "--file", &file(&all_right)]);
    assert_eq!(code, Some(0), "{out}");
    assert!(out.contains("05.1 right"), "{out}");
    assert_eq!(run(&["5", "--file", &file(&one_left)]).0, Some(1));
    assert_eq!(run(&["5", "--file", &file(&unreadable)]).0, Some(2));
    assert_eq!(run(&["7"]).0, Some(2));
    assert_eq!(run(&["five"]).0, Some(2));
    assert_eq!(run(&[]).0, Some(2));
    let (code, blank) = run(&["5", "--blank"]);
    assert_eq!((code, blank), (Some(0), blank_file(5).unwrap()));
}

/// Each lesson's "Exercises" say where the answers go and how to check them, and ask each
/// question as the answers file takes it: every option named in backticks, every tolerance
/// stated ("to 0.5°", or "exactly").
#[test]
fn each_lesson_text_asks_the_questions_the_answers_file_takes() {
    let root = common::lesson::workspace_dir();
    let mut lessons = 0;
    for entry in std::fs::read_dir(root.join("lessons")).unwrap() {
        let dir = entry.unwrap().path();
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        let Some(lesson) = name
            .strip_prefix("lesson")
            .and_then(|rest| rest.get(..2))
            .and_then(|digits| digits.parse::<u32>().ok())
        else {
            continue;
        };
        lessons += 1;
        let text = std::fs::read_to_string(dir.join("README.md")).unwrap();
        let section = text
            .split("\n## Exercises\n")
            .nth(1)
            .unwrap_or_else(|| panic!("{name}: no Exercises"));
        let section = section.split("\n## ").next().unwrap();
        let pointer = format!(
            "`lessons/answers/lesson{lesson:02}.toml` and check them with\n`cargo run --release -p answers -- {lesson:02}`"
        );
        assert!(section.contains(&pointer), "{name}: {pointer}");
        let items = numbered_items(section);
        let questions = questions(lesson).unwrap();
        assert_eq!(items.len(), questions.len(), "{name}: {items:#?}");
        for (item, question) in items.iter().zip(&questions) {
            match question.kind {
                Kind::Choice { options } => {
                    for option in options {
                        let named = format!("`{option}`");
                        assert!(item.contains(&named), "{name} {}: {named}", question.key);
                    }
                }
                Kind::Number { tolerance: 0.0, .. } => {
                    assert!(item.contains("exactly"), "{name} {}", question.key);
                }
                Kind::Number { tolerance, .. } => {
                    let stated = format!("to {tolerance}");
                    assert!(item.contains(&stated), "{name} {}: {stated}", question.key);
                }
            }
        }
    }
    assert_eq!(lessons, LESSONS.count());
}

/// The items of a numbered list (`1. ...` and the lines indented under it), each on one line.
fn numbered_items(section: &str) -> Vec<String> {
    let mut items: Vec<String> = Vec::new();
    for line in section.lines() {
        let starts_item = line
            .split_once(". ")
            .is_some_and(|(n, _)| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()));
        if starts_item {
            items.push(line.to_string());
        } else if line.starts_with("   ")
            && let Some(item) = items.last_mut()
        {
            *item += " ";
            *item += line.trim();
        }
    }
    items
}

/// Two answers measured against the picture another way: lesson 04's window under diamond,
/// from the formula, is where a render with `--tir off` ends it on the centre row; and the
/// window's middle is brighter than the sky by the water's n², the lesson 03 factor.
#[test]
fn lesson_04_s_answers_are_true_of_its_picture() {
    use common::lesson::{default_scene, render_lesson};
    use common::render::{RenderSettings, Renderer};
    type Lesson = lesson04_tir::Switches;
    let answer = |key: &str| {
        let questions = questions(4).unwrap();
        let question = questions.iter().find(|q| q.key == key).unwrap();
        match question.measured().unwrap().answer {
            Expected::Number(x) => x,
            other => panic!("{other:?}"),
        }
    };
    let scene = common::cli::load_scene(&default_scene::<Lesson>()).unwrap();
    let argv = ["lesson04_tir", "--tir", "off", "--ior", "diamond"];
    let lesson = common::cli::parse::<Lesson, _, _>(argv).unwrap().lesson;
    let settings = RenderSettings {
        width: 320,
        height: 180,
        spp: 1,
    };
    let frame = render_lesson(&lesson, &scene, settings, &Renderer::new(None).unwrap());
    let row = &frame.pixels[(90 * 320)..][..320];
    let lit = row.iter().filter(|p| p.max_element() > 0.0).count() as f64;
    let radius = answer("q1") * 90.0;
    assert!(
        (lit / 2.0 - radius).abs() <= 1.5,
        "{lit} lit, radius {radius}"
    );
    let water = f64::from(common::optics::refractive_index("water").unwrap());
    assert!(
        (answer("q3") - water * water).abs() < 1e-3,
        "{}",
        answer("q3")
    );
}
