//! A line diff in unified form, as `diff -u` writes it: the lines GNU diff keeps of the two
//! files ([`align`]), changes grouped into hunks with [`CONTEXT`] unchanged lines around them,
//! and hunk headers written as `diff` writes them.

use crate::align;

/// Unchanged lines shown before and after each change, as `diff -u` does.
pub const CONTEXT: usize = 3;

/// What `diff` writes after a line that has no newline at its end.
pub const NO_NEWLINE: &str = "\\ No newline at end of file";

/// One line of the diff: in both files, only in the first, or only in the second. Each line
/// keeps its `\n` (the last line of a file may have none), so that the diff is exact.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Edit<'a> {
    Same(&'a str),
    Removed(&'a str),
    Added(&'a str),
}

impl<'a> Edit<'a> {
    /// The line, with its newline if it has one.
    pub fn line(self) -> &'a str {
        match self {
            Edit::Same(line) | Edit::Removed(line) | Edit::Added(line) => line,
        }
    }

    /// The first character of the line in a unified diff: ' ', '-' or '+'.
    pub fn sign(self) -> char {
        match self {
            Edit::Same(_) => ' ',
            Edit::Removed(_) => '-',
            Edit::Added(_) => '+',
        }
    }

    fn in_old(self) -> bool {
        !matches!(self, Edit::Added(_))
    }

    fn in_new(self) -> bool {
        !matches!(self, Edit::Removed(_))
    }
}

/// `text` cut into lines, each with its `\n`; the last one without, when the text does not
/// end in a newline.
pub fn lines(text: &str) -> Vec<&str> {
    text.split_inclusive('\n').collect()
}

/// The edits that turn `old` into `new`, the lines kept and changed as GNU `diff` chooses
/// them ([`align`]), at each place the removed lines before the added ones, as it shows them.
pub fn edits<'a>(old: &[&'a str], new: &[&'a str]) -> Vec<Edit<'a>> {
    let (removed, added) = align::changed_lines(old, new);
    let mut out = Vec::with_capacity(old.len().max(new.len()));
    let (mut i, mut j) = (0, 0);
    while i < old.len() || j < new.len() {
        if i < old.len() && removed[i] {
            out.push(Edit::Removed(old[i]));
            i += 1;
        } else if j < new.len() && added[j] {
            out.push(Edit::Added(new[j]));
            j += 1;
        } else {
            // Neither is changed, so both are the same kept line.
            out.push(Edit::Same(old[i]));
            (i, j) = (i + 1, j + 1);
        }
    }
    out
}

/// A run of changes with their context, and where it stands in each file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Hunk<'a> {
    /// The first line of the hunk in the old file, counted from 1; for a hunk with no old
    /// line, the line after which it goes (0 at the start), as `diff -u` writes it.
    pub old_start: usize,
    /// How many lines of the old file the hunk holds.
    pub old_len: usize,
    /// As `old_start`, in the new file.
    pub new_start: usize,
    /// How many lines of the new file the hunk holds.
    pub new_len: usize,
    pub edits: Vec<Edit<'a>>,
}

impl Hunk<'_> {
    /// `@@ -a,b +c,d @@`, a range of one line written `a` alone, as `diff -u` writes it.
    pub fn header(&self) -> String {
        let range = |start: usize, len: usize| match len {
            1 => start.to_string(),
            _ => format!("{start},{len}"),
        };
        format!(
            "@@ -{} +{} @@",
            range(self.old_start, self.old_len),
            range(self.new_start, self.new_len)
        )
    }
}

/// The changes of `edits` grouped into hunks, each with up to `context` unchanged lines
/// before and after; two changes that fewer than `2 * context + 1` unchanged lines part share
/// one hunk (their contexts would touch or overlap). No change, no hunk.
pub fn hunks<'a>(edits: &[Edit<'a>], context: usize) -> Vec<Hunk<'a>> {
    let changes: Vec<usize> = (0..edits.len())
        .filter(|&i| !matches!(edits[i], Edit::Same(_)))
        .collect();
    let mut groups: Vec<(usize, usize)> = Vec::new();
    for &i in &changes {
        match groups.last_mut() {
            // `i - last - 1` unchanged lines lie between the two changes.
            Some((_, last)) if i - *last - 1 <= 2 * context => *last = i,
            _ => groups.push((i, i)),
        }
    }
    groups
        .into_iter()
        .map(|(first, last)| {
            let start = first.saturating_sub(context);
            let end = (last + 1 + context).min(edits.len());
            let before = &edits[..start];
            let old_before = before.iter().filter(|e| e.in_old()).count();
            let new_before = before.iter().filter(|e| e.in_new()).count();
            let inside = &edits[start..end];
            let old_len = inside.iter().filter(|e| e.in_old()).count();
            let new_len = inside.iter().filter(|e| e.in_new()).count();
            Hunk {
                old_start: old_before + usize::from(old_len > 0),
                old_len,
                new_start: new_before + usize::from(new_len > 0),
                new_len,
                edits: inside.to_vec(),
            }
        })
        .collect()
}

/// The escape codes of a coloured diff, as `git diff` colours one.
mod colour {
    pub const BOLD: &str = "\x1b[1m";
    pub const RED: &str = "\x1b[31m";
    pub const GREEN: &str = "\x1b[32m";
    pub const CYAN: &str = "\x1b[36m";
    pub const RESET: &str = "\x1b[0m";
}

/// The unified diff that turns `old` (at `old_path`) into `new` (at `new_path`), one string a
/// line, without newlines: the two file headers, then each hunk's header and lines. Nothing at
/// all when the texts are the same. With `coloured`, file headers are bold, hunk headers
/// cyan, removed lines red and added lines green (ANSI escapes, each line reset at its end).
pub fn unified(
    old_path: &str,
    new_path: &str,
    old: &str,
    new: &str,
    coloured: bool,
) -> Vec<String> {
    let (old_lines, new_lines) = (lines(old), lines(new));
    let hunks = hunks(&edits(&old_lines, &new_lines), CONTEXT);
    if hunks.is_empty() {
        return Vec::new();
    }
    let paint = |code: &str, text: String| {
        if coloured {
            format!("{code}{text}{}", colour::RESET)
        } else {
            text
        }
    };
    let mut out = vec![
        paint(colour::BOLD, format!("--- {old_path}")),
        paint(colour::BOLD, format!("+++ {new_path}")),
    ];
    for hunk in &hunks {
        out.push(paint(colour::CYAN, hunk.header()));
        for &edit in &hunk.edits {
            let line = edit.line();
            let text = format!("{}{}", edit.sign(), line.strip_suffix('\n').unwrap_or(line));
            out.push(match edit {
                Edit::Same(_) => text,
                Edit::Removed(_) => paint(colour::RED, text),
                Edit::Added(_) => paint(colour::GREEN, text),
            });
            if !line.ends_with('\n') {
                out.push(NO_NEWLINE.to_string());
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numbered(count: usize) -> String {
        (1..=count).map(|i| format!("{i}\n")).collect()
    }

    /// The lines 1 to `count`, numbered, with the lines `changed` (counted from 1) written
    /// as words.
    fn numbered_but(count: usize, changed: &[usize]) -> String {
        (1..=count)
            .map(|i| {
                if changed.contains(&i) {
                    format!("line {i}\n")
                } else {
                    format!("{i}\n")
                }
            })
            .collect()
    }

    #[test]
    fn a_change_keeps_what_both_have_and_removes_before_it_adds() {
        let (old, new) = (lines("a\nb\nc\n"), lines("a\nx\nc\n"));
        assert_eq!(
            edits(&old, &new),
            [
                Edit::Same("a\n"),
                Edit::Removed("b\n"),
                Edit::Added("x\n"),
                Edit::Same("c\n")
            ]
        );
        // The longest common part is kept, not the first match found.
        let (old, new) = (lines("x\na\nb\nc\n"), lines("a\nb\nc\nx\n"));
        let kept = edits(&old, &new)
            .iter()
            .filter(|e| matches!(e, Edit::Same(_)))
            .count();
        assert_eq!(kept, 3);
    }

    #[test]
    fn hunk_headers_count_lines_as_diff_does() {
        // One line changed in the middle of 20: 3 lines of context each side.
        let old = numbered(20);
        let new = numbered_but(20, &[10]);
        let diff = unified("a", "b", &old, &new, false);
        assert_eq!(
            diff,
            [
                "--- a",
                "+++ b",
                "@@ -7,7 +7,7 @@",
                " 7",
                " 8",
                " 9",
                "-10",
                "+line 10",
                " 11",
                " 12",
                " 13"
            ]
        );
        // A line added at the very start, and one removed at the very end.
        let new = format!("0\n{}", numbered(19));
        let diff = unified("a", "b", &old, &new, false);
        assert_eq!(diff[2], "@@ -1,3 +1,4 @@");
        assert_eq!(diff[7], "@@ -17,4 +18,3 @@");
        // Into and out of an empty file: the empty side starts at line 0.
        // A range of one line is written without its length.
        assert_eq!(unified("a", "b", "", "x\n", false)[2], "@@ -0,0 +1 @@");
        assert_eq!(unified("a", "b", "x\n", "", false)[2], "@@ -1 +0,0 @@");
        // Only added lines, in the middle: the hunk goes after old line 4 (with context 0).
        let (a, b) = (lines("1\n2\n3\n4\n5\n"), lines("1\n2\n3\n4\nnew\n5\n"));
        let hunk = &hunks(&edits(&a, &b), 0)[0];
        assert_eq!(hunk.header(), "@@ -4,0 +5 @@");
    }

    #[test]
    fn changes_whose_contexts_touch_share_a_hunk() {
        let old = numbered(30);
        // Six unchanged lines (2 × CONTEXT) between two changes: one hunk.
        let new = numbered_but(30, &[5, 12]);
        assert_eq!(hunks(&edits(&lines(&old), &lines(&new)), CONTEXT).len(), 1);
        // Seven: two hunks.
        let new = numbered_but(30, &[5, 13]);
        let apart = hunks(&edits(&lines(&old), &lines(&new)), CONTEXT);
        assert_eq!(apart.len(), 2);
        assert_eq!(
            (apart[0].header(), apart[1].header()),
            (
                "@@ -2,7 +2,7 @@".to_string(),
                "@@ -10,7 +10,7 @@".to_string()
            )
        );
    }

    #[test]
    fn the_same_text_has_no_diff_at_all() {
        assert!(unified("a", "b", "x\ny\n", "x\ny\n", true).is_empty());
        assert!(unified("a", "b", "", "", false).is_empty());
    }

    #[test]
    fn a_last_line_without_newline_is_marked() {
        let diff = unified("a", "b", "x\ny", "x\nz\n", false);
        assert_eq!(diff[3..], [" x", "-y", NO_NEWLINE, "+z"]);
    }

    #[test]
    fn colours_mark_headers_hunks_and_changed_lines_only() {
        let diff = unified("a", "b", "1\n2\n", "1\n3\n", true);
        assert_eq!(
            diff,
            [
                "\x1b[1m--- a\x1b[0m",
                "\x1b[1m+++ b\x1b[0m",
                "\x1b[36m@@ -1,2 +1,2 @@\x1b[0m",
                " 1",
                "\x1b[31m-2\x1b[0m",
                "\x1b[32m+3\x1b[0m"
            ]
        );
    }
}
