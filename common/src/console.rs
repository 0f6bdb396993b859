//! What the workbook says on the terminal, and how: notes on stderr that can never stop a run,
//! lines on stdout whose failure is an error, and no control character from a scene file
//! reaching the terminal as it is.
//!
//! A scene, a file name or a material name is text from outside. Printed raw, an ESC or a CSI
//! in it is a command to the terminal (retitle it, clear it, set the clipboard with OSC 52), so
//! every control character but the newline is shown escaped, `\u{1b}`, as Rust writes it.

use std::borrow::Cow;
use std::io::Write;

use anyhow::{Context, Result};

/// `text` with every control character but `\n` escaped (`\t`, `\r`, `\u{1b}`, `\u{9b}`, ...):
/// borrowed as it is when it has none.
pub fn printable(text: &str) -> Cow<'_, str> {
    if !text.chars().any(needs_escape) {
        return Cow::Borrowed(text);
    }
    let mut escaped = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if needs_escape(c) {
            escaped.extend(c.escape_debug());
        } else {
            escaped.push(c);
        }
    }
    Cow::Owned(escaped)
}

/// True for the characters [`printable`] escapes: C0 and C1 controls and DEL, not `\n`.
fn needs_escape(c: char) -> bool {
    c.is_control() && c != '\n'
}

/// Writes one line on stderr, escaped by [`printable`]. A stderr that cannot be written (a full
/// disk, a closed pipe) loses the note and nothing else: a note never stops a run.
pub fn note(line: std::fmt::Arguments<'_>) {
    let text = line.to_string();
    // Above any progress bar on the terminal, not through it.
    crate::progress::suspend(|| {
        let _ = writeln!(std::io::stderr().lock(), "{}", printable(&text));
    });
}

/// [`note`] with `format!` arguments: the workbook's `eprintln!`.
#[macro_export]
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::console::note(format_args!($($arg)*))
    };
}

/// Writes `lines` on stdout and flushes them. Unlike a note, a result that cannot be written
/// (`| head -1` closes the pipe, `> /dev/full`) is an error, reported with exit code 1, never
/// a panic. The lines are data (CSV, JSON) and written as they are: what they hold of a
/// user's text is escaped where it is put in (a JSON escape of `\u{9b}` would not be JSON).
pub fn print_lines<I, S>(lines: I) -> Result<()>
where
    I: IntoIterator<Item = S>,
    S: AsRef<str>,
{
    let mut stdout = std::io::stdout().lock();
    write_lines(&mut stdout, lines).context("cannot write to standard output")
}

/// [`print_lines`] into any writer.
pub fn write_lines<W, I, S>(out: &mut W, lines: I) -> std::io::Result<()>
where
    W: Write,
    I: IntoIterator<Item = S>,
    S: AsRef<str>,
{
    for line in lines {
        writeln!(out, "{}", line.as_ref())?;
    }
    out.flush()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_escaped_and_newlines_kept() {
        assert_eq!(printable("plain ñ text\nnext"), "plain ñ text\nnext");
        assert!(matches!(printable("plain"), Cow::Borrowed(_)));
        assert_eq!(printable("a\u{1b}]0;x\u{7}b"), "a\\u{1b}]0;x\\u{7}b");
        assert_eq!(printable("\u{9b}2J\t\r\u{7f}"), "\\u{9b}2J\\t\\r\\u{7f}");
    }

    #[test]
    fn lines_are_written_and_a_failed_write_is_an_error() {
        let mut out = Vec::new();
        write_lines(&mut out, ["a,1", "b"]).unwrap();
        assert_eq!(out, b"a,1\nb\n");
        let mut full: &mut [u8] = &mut [0u8; 3];
        assert!(write_lines(&mut full, ["abcd"]).is_err());
    }
}
