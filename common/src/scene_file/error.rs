//! What a bad scene file is told: the file, line and column, the message, and the line
//! itself with a caret under the offending value.

use std::fmt;
use std::ops::Range;

use crate::console::printable;

/// A scene file that could not be read or is not a valid scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The file, as the user named it.
    pub path: String,
    /// 1-based line and column of the offending text, when there is one.
    pub location: Option<(usize, usize)>,
    pub message: String,
    /// The offending line with a caret under the value, when there is one.
    pub excerpt: Option<String>,
}

impl SceneError {
    /// An error about the whole file (it cannot be read, say).
    pub fn whole_file(path: &str, message: String) -> Self {
        SceneError {
            path: path.to_string(),
            location: None,
            message,
            excerpt: None,
        }
    }

    /// An error about the text at `span` (byte offsets) of `source`.
    pub fn at(path: &str, source: &str, span: Range<usize>, message: String) -> Self {
        let (line, column) = line_and_column(source, span.start);
        SceneError {
            path: path.to_string(),
            location: Some((line, column)),
            message,
            excerpt: Some(excerpt(source, &span)),
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.location {
            Some((line, column)) => write!(f, "{}:{line}:{column}: {}", self.path, self.message)?,
            None => write!(f, "{}: {}", self.path, self.message)?,
        }
        if let Some(excerpt) = &self.excerpt {
            write!(f, "\n{excerpt}")?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

/// 1-based line and column (in characters) of byte `offset`.
fn line_and_column(source: &str, offset: usize) -> (usize, usize) {
    let before = &source[..floor_char_boundary(source, offset)];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

/// The line holding `span`, numbered, with carets under the span.
fn excerpt(source: &str, span: &Range<usize>) -> String {
    let start = floor_char_boundary(source, span.start);
    let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = source[start..]
        .find('\n')
        .map_or(source.len(), |i| start + i);
    let (line, _) = line_and_column(source, start);
    let end = floor_char_boundary(source, span.end.clamp(start, line_end));
    // Shown with its control characters escaped (a tab, an ESC in a comment), and the carets
    // counted on the line as shown, so that they stay under the value.
    let before = printable(&source[line_start..start]);
    let under = printable(&source[start..end]);
    let after = printable(&source[end..line_end]);
    let width = under.chars().count().max(1);
    let gutter = " ".repeat(line.to_string().len());
    format!(
        "{gutter} |\n{line} | {before}{under}{after}\n{gutter} | {}{}",
        " ".repeat(before.chars().count()),
        "^".repeat(width)
    )
}

/// The largest char boundary at or before `offset` (an error's span may point mid-character).
fn floor_char_boundary(source: &str, offset: usize) -> usize {
    let mut offset = offset.min(source.len());
    while !source.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locates_and_underlines_the_span() {
        let source = "a = 1\nradius = -2.5\n";
        let err = SceneError::at("x.toml", source, 15..19, "bad".to_string());
        assert_eq!(err.location, Some((2, 10)));
        assert_eq!(
            err.to_string(),
            "x.toml:2:10: bad\n  |\n2 | radius = -2.5\n  |          ^^^^"
        );
    }

    #[test]
    fn columns_count_characters_not_bytes() {
        let source = "name = \"ñandú\" x";
        let err = SceneError::at("x.toml", source, 17..18, "bad".to_string());
        assert_eq!(err.location, Some((1, 16)));
    }

    #[test]
    fn control_characters_in_the_line_are_escaped_and_the_carets_stay_under_the_value() {
        let source = "# \u{1b}]0;pwned\u{7}\nior = \"\u{9b}x\" # \tend";
        let quote = source.find('"').unwrap();
        let err = SceneError::at("x.toml", source, quote..quote + 5, "bad".to_string());
        let shown = err.to_string();
        assert!(
            !shown.chars().any(|c| c.is_control() && c != '\n'),
            "{shown}"
        );
        assert_eq!(
            shown,
            "x.toml:2:7: bad\n  |\n2 | ior = \"\\u{9b}x\" # \\tend\n  |       ^^^^^^^^^"
        );
    }
}
