//! What the workbook says on the terminal, and how: notes on stderr that can never stop a run,
//! lines on stdout whose failure is an error, and no control character from a scene file
//! reaching the terminal as it is.
//!
//! A scene, a file name or a material name is text from outside. Printed raw, an ESC or a CSI
//! in it is a command to the terminal (retitle it, clear it, set the clipboard with OSC 52), so
//! every control character but the newline is shown escaped, `\u{1b}`, as Rust writes it.

use std::borrow::Cow;
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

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

/// Ends the program on an error in its flags, as `clap` would (its message on stderr, exit
/// code 2), but with the message escaped by [`printable`]: clap quotes the value it refused as
/// it was given, so `--width $'\e]0;X\a1'` would otherwise retitle the terminal, and a carriage
/// return or a U+009B would pass to a log. Help and `--version` (the program's own text, on
/// stdout, exit code 0) are printed as clap prints them.
pub fn exit_on_flag_error(err: clap::Error) -> ! {
    if !err.use_stderr() {
        err.exit()
    }
    let _ = write!(
        std::io::stderr().lock(),
        "{}",
        printable(&flag_error_text(&err))
    );
    std::process::exit(err.exit_code())
}

/// A flag error's message with the value it quotes as given, escape codes and all, but without
/// clap's own colours (which would be escaped too, and shown as text). clap's plain text is no
/// use: it drops whatever looks like an escape sequence, so the message would quote a value
/// that was not given.
fn flag_error_text(err: &clap::Error) -> String {
    let styles = clap::builder::Styles::styled();
    let mut text = err.render().ansi().to_string();
    for style in [
        styles.get_header(),
        styles.get_error(),
        styles.get_usage(),
        styles.get_literal(),
        styles.get_placeholder(),
        styles.get_valid(),
        styles.get_invalid(),
        styles.get_context(),
    ] {
        for code in [style.render().to_string(), style.render_reset().to_string()] {
            if !code.is_empty() {
                text = text.replace(&code, "");
            }
        }
    }
    text
}

/// [`note`] with `format!` arguments: the workbook's `eprintln!`.
#[macro_export]
macro_rules! note {
    ($($arg:tt)*) => {
        $crate::console::note(format_args!($($arg)*))
    };
}

/// Set when the program started with no standard output at all (`>&-`).
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Rust's runtime, before `main`, opens `/dev/null` on a standard descriptor the program was
/// started without, so that `--stats >&-` would write its line into nothing and exit 0. This
/// runs earlier, among the program's constructors (`.init_array`), and only looks.
#[cfg(target_os = "linux")]
#[used]
#[unsafe(link_section = ".init_array")]
static LOOK_AT_STDOUT_BEFORE_MAIN: extern "C" fn() = look_at_stdout;

#[cfg(target_os = "linux")]
extern "C" fn look_at_stdout() {
    if !is_open(libc::STDOUT_FILENO) {
        STDOUT_CLOSED.store(true, Ordering::Relaxed);
    }
}

fn is_open(fd: libc::c_int) -> bool {
    // SAFETY: `fcntl(F_GETFD)` only asks whether `fd` is open.
    unsafe { libc::fcntl(fd, libc::F_GETFD) != -1 }
}

/// Called first thing in `main`: a standard output the program was started without (`>&-`)
/// is held open on `/dev/full`, so that every write to it fails as a full disk's would, and
/// [`print_lines`] says what happened; a missing stdin or stderr on `/dev/null` (a note on it
/// is lost, and nothing else). The first file the program opens would otherwise be given the
/// free descriptor, so that a note meant for stderr could land in an image.
pub fn hold_standard_streams() {
    if !is_open(libc::STDOUT_FILENO) {
        STDOUT_CLOSED.store(true, Ordering::Relaxed);
    }
    for fd in 0..=2 {
        let stdout_lost = fd == libc::STDOUT_FILENO && STDOUT_CLOSED.load(Ordering::Relaxed);
        if is_open(fd) && !stdout_lost {
            continue;
        }
        let path = if stdout_lost {
            c"/dev/full"
        } else {
            c"/dev/null"
        };
        // SAFETY: NUL-terminated paths, and a descriptor this function opens and closes;
        // `dup2` puts it on `fd`, replacing the `/dev/null` Rust's runtime may have put there.
        unsafe {
            let mut held = libc::open(path.as_ptr(), libc::O_RDWR);
            if held < 0 {
                held = libc::open(c"/dev/null".as_ptr(), libc::O_RDWR);
            }
            if held >= 0 && held != fd {
                libc::dup2(held, fd);
                libc::close(held);
            }
        }
    }
}

/// `json`, JSON text for a terminal, with DEL and the C1 controls written as `\uXXXX` escapes: serde_json
/// escapes the C0 controls only. They are not ASCII punctuation, so they stand only inside
/// strings, where the escape means the same character. Every JSON line the workbook prints
/// goes through it.
pub fn json_text(json: &str) -> String {
    let mut escaped = String::with_capacity(json.len());
    for c in json.chars() {
        if c.is_control() {
            escaped.push_str(&format!("\\u{:04x}", u32::from(c)));
        } else {
            escaped.push(c);
        }
    }
    escaped
}

/// An error when the program was started with no standard output at all (`>&-`), where a
/// result would be lost: [`print_lines`] asks it first, and so must any other writer of stdout.
pub fn stdout_kept() -> Result<()> {
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return Err(std::io::Error::other(
            "the program was started with it closed",
        ))
        .context("cannot write to standard output");
    }
    Ok(())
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
    stdout_kept()?;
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

    /// JSON for a terminal: DEL and the C1 controls as `\uXXXX`, everything else as it was.
    #[test]
    fn json_text_escapes_del_and_c1_controls_only() {
        assert_eq!(
            json_text("{\"name\":\"a\u{7f}b\u{9b}c é\"}"),
            "{\"name\":\"a\\u007fb\\u009bc é\"}"
        );
        assert_eq!(json_text("[1, 2]"), "[1, 2]");
        assert_eq!(json_text(""), "");
    }

    #[test]
    fn control_characters_are_escaped_and_newlines_kept() {
        assert_eq!(printable("plain ñ text\nnext"), "plain ñ text\nnext");
        assert!(matches!(printable("plain"), Cow::Borrowed(_)));
        assert_eq!(printable("a\u{1b}]0;x\u{7}b"), "a\\u{1b}]0;x\\u{7}b");
        assert_eq!(printable("\u{9b}2J\t\r\u{7f}"), "\\u{9b}2J\\t\\r\\u{7f}");
    }

    #[test]
    fn a_flag_error_is_plain_text_and_escapes_the_value_it_quotes() {
        let command = clap::Command::new("lesson").arg(
            clap::Arg::new("width")
                .long("width")
                .value_parser(clap::value_parser!(u32)),
        );
        let err = command
            .try_get_matches_from(["lesson", "--width", "\u{1b}]0;X\u{7}1\r\u{9b}2J"])
            .unwrap_err();
        let text = flag_error_text(&err);
        assert!(
            text.starts_with("error: invalid value '\u{1b}]0;X\u{7}1\r\u{9b}2J' for '--width"),
            "{text:?}"
        );
        let shown = printable(&text);
        assert!(
            !shown.chars().any(|c| c.is_control() && c != '\n'),
            "{shown:?}"
        );
        assert!(shown.contains("\\u{1b}]0;X\\u{7}1\\r\\u{9b}2J"), "{shown}");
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
