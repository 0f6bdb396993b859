//! Reading an answers file: TOML, one key per question. A file that cannot be read or parsed,
//! or holds a key that is no question, makes every answer unreadable; an answer of the wrong
//! kind makes its own. Each message names the file, the line and column, and the key, with
//! the line itself and a caret under the value, as the scene loader's errors do.

use std::collections::BTreeMap;
use std::path::Path;

use common::lesson::display_path;
use common::scene_file::SceneError;
use toml::{Spanned, Value};

use crate::question::{Given, Kind, Question};

/// What the file at `path` answers to each of `questions`, in their order.
pub fn read(path: &Path, questions: &[Question]) -> Vec<Given> {
    let name = display_path(path);
    let everywhere = |message: String| vec![Given::Unreadable(message); questions.len()];
    // As a scene file is read: a regular file of at most 1 MiB (a named pipe or /dev/zero
    // would wait or read forever), in UTF-8.
    let bytes = match common::scene_file::read_small_file(path, "answers file") {
        Ok(bytes) => bytes,
        Err(message) => return everywhere(format!("{name}: {message}")),
    };
    let Ok(source) = String::from_utf8(bytes) else {
        return everywhere(format!(
            "{name}: cannot read the answers file: it is not UTF-8 text"
        ));
    };
    let table: BTreeMap<String, Spanned<Value>> = match toml::from_str(&source) {
        Ok(table) => table,
        Err(err) => {
            let message = err.message().trim_end().to_string();
            return everywhere(match err.span() {
                Some(span) => SceneError::at(&name, &source, span, message).to_string(),
                None => format!("{name}: {message}"),
            });
        }
    };
    let keys: Vec<&str> = questions.iter().map(|q| q.key).collect();
    if let Some((key, value)) = table.iter().find(|(key, _)| !keys.contains(&key.as_str())) {
        let message = format!(
            "`{key}` is no question of this lesson (its questions are {})",
            keys.join(", ")
        );
        return everywhere(SceneError::at(&name, &source, value.span(), message).to_string());
    }
    questions
        .iter()
        .map(|question| match table.get(question.key) {
            None => Given::Nothing,
            Some(value) => given(question, value).unwrap_or_else(|message| {
                let message = format!("`{}`: {message}", question.key);
                Given::Unreadable(SceneError::at(&name, &source, value.span(), message).to_string())
            }),
        })
        .collect()
}

/// What `value` answers to `question`, or why it is no answer of its kind.
fn given(question: &Question, value: &Spanned<Value>) -> Result<Given, String> {
    if let Value::String(text) = value.get_ref()
        && text.trim().is_empty()
    {
        return Ok(Given::Nothing);
    }
    match (question.kind, value.get_ref()) {
        (Kind::Number { .. }, Value::Integer(n)) => Ok(Given::Number(*n as f64)),
        (Kind::Number { .. }, Value::Float(x)) if x.is_finite() => Ok(Given::Number(*x)),
        (Kind::Number { unit, .. }, Value::String(_)) => Err(format!(
            "the answer is a number{}, written without quotes (`{} = 12.5`)",
            unit_words(unit),
            question.key
        )),
        (Kind::Number { unit, .. }, _) => Err(format!(
            "the answer is a finite number{} (`{} = 12.5`)",
            unit_words(unit),
            question.key
        )),
        (Kind::Choice { options }, Value::String(text)) => {
            let choice = text.trim().to_lowercase();
            if options.contains(&choice.as_str()) {
                Ok(Given::Choice(choice))
            } else {
                Err(format!("the answer is one of {}", listed(options)))
            }
        }
        (Kind::Choice { options }, _) => Err(format!(
            "the answer is one of {}, in quotes (`{} = \"{}\"`)",
            listed(options),
            question.key,
            options[0]
        )),
    }
}

/// ` in degrees`, or nothing for a bare count.
fn unit_words(unit: &str) -> String {
    match unit {
        "" => String::new(),
        "°" => " in degrees".to_string(),
        unit => format!(" in {unit}"),
    }
}

/// `"a", "b" or "c"`. (Every question has two choices or more, so the guard against a list of
/// one made always true reads the same: an equivalent mutant.)
fn listed(options: &[&str]) -> String {
    let quoted: Vec<String> = options.iter().map(|o| format!("\"{o}\"")).collect();
    match quoted.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => quoted.join(""),
    }
}

/// `text` as comment lines of at most 96 characters: the first starting with `first`, the
/// others with `#` and as many spaces as a question's number takes.
pub fn comment(text: &str, first: &str) -> String {
    const REST: &str = "#    ";
    let mut lines = vec![first.to_string()];
    for word in text.split_whitespace() {
        let line = lines.last_mut().expect("one line at least");
        let empty = line.trim_end() == "#";
        if !empty && line.chars().count() + 1 + word.chars().count() > 96 {
            lines.push(format!("{REST}{word}"));
        } else {
            if !empty {
                line.push(' ');
            }
            line.push_str(word);
        }
    }
    lines
        .iter()
        .map(|line| format!("{}\n", line.trim_end()))
        .collect()
}
