//! The answers to the lessons' exercises. Each lesson's README ends with questions whose
//! answer is a number (with the unit and tolerance the question states) or one of a few named
//! choices; the student writes them into `lessons/answers/lessonNN.toml`, and [`check`] says
//! of each whether it is right, measuring the right answer from the lesson itself (a render, a
//! ray tree, a formula of `common::optics` applied to the scene), never from a typed number.
//! A right answer is shown its explanation; a wrong one is told by how much, or that this
//! choice is not it, and a hint.

mod file;
mod lesson01;
mod lesson02;
mod lesson03;
mod lesson04;
mod lesson05;
mod lesson06;
mod measure;
mod question;

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};

pub use question::{Expected, Kind, Measured, Question};

/// What the check says of one question.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// Lesson and question, as the README numbers them: `"04.3"`.
    pub id: String,
    /// The question, in one line.
    pub question: String,
    pub outcome: Outcome,
}

/// How one answer fares.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// Left empty (`q1 = ""`), or the key left out.
    NotAnswered,
    /// Right: why it is so.
    Right { explanation: String },
    /// Wrong: which way and whether near, or that this choice is not it, and a hint; never the
    /// answer.
    Wrong { why: String },
    /// The answer (or the whole file) cannot be read: the file, line and key, and what is wrong.
    Unreadable { error: String },
}

impl Verdict {
    /// What a person reads of it: "04.3 right: the question", then what the outcome says,
    /// indented.
    pub fn lines(&self) -> Vec<String> {
        let (word, text) = match &self.outcome {
            Outcome::NotAnswered => ("not answered", None),
            Outcome::Right { explanation } => ("right", Some(explanation)),
            Outcome::Wrong { why } => ("wrong", Some(why)),
            Outcome::Unreadable { error } => ("unreadable", Some(error)),
        };
        let mut lines = vec![format!("{} {word}: {}", self.id, self.question)];
        lines.extend(
            text.into_iter()
                .flat_map(|t| t.lines())
                .map(|l| format!("    {l}")),
        );
        lines
    }
}

/// The lessons that have exercises.
pub const LESSONS: std::ops::RangeInclusive<u32> = 1..=6;

/// Checks lesson `lesson`'s answers file, `lessons/answers/lessonNN.toml`; `Err` for a lesson
/// that does not exist.
pub fn check(lesson: u32) -> Result<Vec<Verdict>> {
    check_file(lesson, &answers_path(lesson)?)
}

/// Checks the answers to lesson `lesson`'s questions written in the file at `path`; `Err` for a
/// lesson that does not exist, or when a right answer cannot be measured.
pub fn check_file(lesson: u32, path: &Path) -> Result<Vec<Verdict>> {
    let questions = questions(lesson)?;
    let answers = file::read(path, &questions);
    questions
        .iter()
        .zip(answers)
        .enumerate()
        .map(|(i, (question, answer))| {
            Ok(Verdict {
                id: format!("{lesson:02}.{}", i + 1),
                question: question.text.to_string(),
                outcome: question.judge(answer)?,
            })
        })
        .collect()
}

/// Where lesson `lesson`'s answers are written: `lessons/answers/lessonNN.toml`.
pub fn answers_path(lesson: u32) -> Result<PathBuf> {
    questions(lesson)?;
    Ok(common::lesson::workspace_dir()
        .join("lessons/answers")
        .join(format!("lesson{lesson:02}.toml")))
}

/// Lesson `lesson`'s answers file as it is shipped, unanswered: each question a key, after a
/// comment that repeats the question and says what kind of answer it takes.
pub fn blank_file(lesson: u32) -> Result<String> {
    let questions = questions(lesson)?;
    let mut text = format!(
        "# Lesson {lesson:02}'s exercises (the \"Exercises\" of its README). Write each answer \
         after its `=`,\n# then check them all: cargo run --release -p answers -- {lesson:02}\n\
         # A number is written bare (q1 = 12.5), a choice in quotes (q1 = \"{}\"); \"\" is \
         unanswered.\n",
        first_option(&questions)
    );
    for (i, question) in questions.iter().enumerate() {
        text += "\n";
        text += &file::comment(&format!("{}. {}", i + 1, question.text), "# ");
        text += &file::comment(&question.kind.described(), "#    ");
        text += &format!("{} = \"\"\n", question.key);
    }
    Ok(text)
}

/// An option of the first choice question, for the file's example.
fn first_option(questions: &[Question]) -> &'static str {
    questions
        .iter()
        .find_map(|q| match q.kind {
            Kind::Choice { options } => options.first().copied(),
            Kind::Number { .. } => None,
        })
        .unwrap_or("a")
}

/// Lesson `lesson`'s questions, in the README's order; `Err` for a lesson that does not exist.
pub fn questions(lesson: u32) -> Result<Vec<Question>> {
    Ok(match lesson {
        1 => lesson01::questions(),
        2 => lesson02::questions(),
        3 => lesson03::questions(),
        4 => lesson04::questions(),
        5 => lesson05::questions(),
        6 => lesson06::questions(),
        _ => bail!(
            "there is no lesson {lesson}: the lessons with exercises are {} to {}",
            LESSONS.start(),
            LESSONS.end()
        ),
    })
}
