//! A question, what kind of answer it takes, and how a given answer is judged against the one
//! measured from the lesson.

use anyhow::{Context, Result};

use crate::Outcome;

/// One exercise: its key in the answers file, its text, the kind of answer, and how the right
/// answer is measured.
pub struct Question {
    /// The key in the answers file: `q1`, `q2`, ...
    pub key: &'static str,
    /// The question in one line, as the README asks it.
    pub text: &'static str,
    pub kind: Kind,
    /// Said with a wrong answer: where to look, without the answer.
    pub hint: &'static str,
    /// Measures the right answer from the lesson, with its explanation.
    pub measure: fn() -> Result<Measured>,
}

/// The kind of answer a question takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// A number in `unit`, right within `tolerance` of the measured one.
    Number { unit: &'static str, tolerance: f64 },
    /// One of `options`, written as the README names it.
    Choice { options: &'static [&'static str] },
}

impl Kind {
    /// What kind of answer it is, in words: "A number in degrees, right within 0.5°."
    pub fn described(&self) -> String {
        match *self {
            Kind::Number { unit, tolerance } => {
                let what = match unit {
                    "" => "A number".to_string(),
                    "°" => "A number in degrees".to_string(),
                    unit => format!("A number of {unit}"),
                };
                if tolerance == 0.0 {
                    format!("{what}, exactly.")
                } else {
                    format!("{what}, right within {tolerance}{}.", spaced(unit))
                }
            }
            Kind::Choice { options } => {
                let quoted: Vec<String> = options.iter().map(|o| format!("\"{o}\"")).collect();
                let (last, rest) = quoted.split_last().expect("a choice has options");
                format!("One of {} or {last}.", rest.join(", "))
            }
        }
    }
}

/// A right answer.
#[derive(Clone, Debug, PartialEq)]
pub enum Expected {
    Number(f64),
    Choice(&'static str),
}

/// A right answer measured from the lesson, and why it is right.
#[derive(Clone, Debug, PartialEq)]
pub struct Measured {
    pub answer: Expected,
    /// A few sentences: the why, with the measurements that show it.
    pub explanation: String,
}

/// What the answers file holds for one question.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Given {
    /// Empty, or not there.
    Nothing,
    Number(f64),
    Choice(String),
    /// Not an answer of the question's kind, or the file is unreadable: the message.
    Unreadable(String),
}

impl Question {
    /// The right answer, measured, with its explanation.
    pub fn measured(&self) -> Result<Measured> {
        (self.measure)().with_context(|| format!("measuring the answer to {}", self.key))
    }

    /// How the answer `given` fares. Measures the right answer only when there is one to judge.
    pub(crate) fn judge(&self, given: Given) -> Result<Outcome> {
        let outcome = match given {
            Given::Nothing => Outcome::NotAnswered,
            Given::Unreadable(error) => Outcome::Unreadable { error },
            Given::Number(value) => {
                let measured = self.measured()?;
                match (self.kind, &measured.answer) {
                    (Kind::Number { unit, tolerance }, Expected::Number(right)) => {
                        self.judge_number(value, *right, unit, tolerance, measured.explanation)
                    }
                    _ => unreachable!("{}: a number question measures a number", self.key),
                }
            }
            Given::Choice(choice) => {
                let measured = self.measured()?;
                match &measured.answer {
                    Expected::Choice(right) if choice == *right => Outcome::Right {
                        explanation: measured.explanation,
                    },
                    Expected::Choice(_) => Outcome::Wrong {
                        why: format!("\"{choice}\" is not it. {}", self.hint),
                    },
                    Expected::Number(_) => {
                        unreachable!("{}: a choice question measures a choice", self.key)
                    }
                }
            }
        };
        Ok(outcome)
    }

    fn judge_number(
        &self,
        value: f64,
        right: f64,
        unit: &str,
        tolerance: f64,
        explanation: String,
    ) -> Outcome {
        // The answer is compared with the measurement as written, so a tolerance of 0.5 lets
        // through 0.5 off (plus the rounding of the measurement's own f32 arithmetic; how much
        // slack that is, a millionth or a nanounit more or less, no answer a person writes
        // can tell, so those mutants are equivalent in effect).
        let off = value - right;
        if off.abs() <= tolerance * (1.0 + 1e-6) + 1e-9 {
            return Outcome::Right { explanation };
        }
        // Which way, and whether it is near: never by how much, which would give it away.
        // (`off` is never 0 here, so `>=` would read the same: an equivalent mutant.)
        let direction = if off > 0.0 { "Too high" } else { "Too low" };
        let near = if off.abs() <= NEAR * tolerance {
            ", but near"
        } else {
            ""
        };
        let within = if tolerance == 0.0 {
            "it must be exact".to_string()
        } else {
            format!("right is within {tolerance}{}", spaced(unit))
        };
        Outcome::Wrong {
            why: format!("{direction}{near} ({within}). {}", self.hint),
        }
    }
}

/// A wrong number off by at most this many tolerances is told it is near (by how much is never
/// said: that would be the answer).
const NEAR: f64 = 5.0;

/// A unit as it follows a number: `°` close up, a word after a space.
fn spaced(unit: &str) -> String {
    match unit {
        "" => String::new(),
        "°" => "°".to_string(),
        word => format!(" {word}"),
    }
}
