//! `cargo run --release -p answers -- 04`: checks lesson 04's answers file and prints what it
//! says of each question. Exit 0 when every answer is right, 1 when some are not answered or
//! wrong, 2 for bad input (no such lesson, an unreadable file or answer).

use std::path::PathBuf;
use std::process::ExitCode;

use answers::{Outcome, Verdict, answers_path, check_file};

const USAGE: &str =
    "usage: answers LESSON [--file ANSWERS.toml]   check the answers (LESSON: 1 to 6)
       answers LESSON --blank                   print the file unanswered, to start again";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(code) => code,
        Err(err) => {
            eprintln!("answers: {err:#}");
            ExitCode::from(2)
        }
    }
}

fn run(args: &[String]) -> anyhow::Result<ExitCode> {
    let (lesson, file) = match args {
        [help] if help == "--help" || help == "-h" => {
            println!("{USAGE}");
            return Ok(ExitCode::SUCCESS);
        }
        [lesson, blank] if blank == "--blank" => {
            print!("{}", answers::blank_file(parse_lesson(lesson)?)?);
            return Ok(ExitCode::SUCCESS);
        }
        [lesson] => (lesson, None),
        [lesson, flag, path] if flag == "--file" => (lesson, Some(PathBuf::from(path))),
        _ => anyhow::bail!("{USAGE}"),
    };
    let lesson = parse_lesson(lesson)?;
    let path = match file {
        Some(path) => path,
        None => answers_path(lesson)?,
    };
    let verdicts = check_file(lesson, &path)?;
    println!("{}", common::lesson::display_path(&path));
    let mut before = None;
    for verdict in &verdicts {
        print_verdict(verdict, before);
        before = Some(&verdict.outcome);
    }
    let count = |f: fn(&Outcome) -> bool| verdicts.iter().filter(|v| f(&v.outcome)).count();
    let right = count(|o| matches!(o, Outcome::Right { .. }));
    let unreadable = count(|o| matches!(o, Outcome::Unreadable { .. }));
    println!("{right} of {} right", verdicts.len());
    Ok(if unreadable > 0 {
        ExitCode::from(2)
    } else if right == verdicts.len() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// A lesson's number, `4` or `04`.
fn parse_lesson(text: &str) -> anyhow::Result<u32> {
    text.parse()
        .map_err(|_| anyhow::anyhow!("`{text}` is no lesson number\n{USAGE}"))
}

/// Prints one verdict; an unreadable file's message, the same for every question, once.
fn print_verdict(verdict: &Verdict, before: Option<&Outcome>) {
    let lines = verdict.lines();
    println!("\n{}", lines[0]);
    if before == Some(&verdict.outcome) && matches!(verdict.outcome, Outcome::Unreadable { .. }) {
        println!("    (as above)");
    } else {
        for line in &lines[1..] {
            println!("{line}");
        }
    }
}
