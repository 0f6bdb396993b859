//! A line diff in unified form, as `diff -u` writes it: the longest common subsequence of the
//! two files' lines, changes grouped into hunks with [`CONTEXT`] unchanged lines around them.
//!
//! The lessons' tracers are 100 to 550 lines long, so the plain O(n·m) table of the longest
//! common subsequence is small (a few hundred kilobytes at most, once the common first and
//! last lines are set aside) and fast; a cleverer algorithm would buy nothing here.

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

/// The edits that turn `old` into `new`: as many lines kept as can be (a longest common
/// subsequence), and within each change (the lines between two kept ones) the removed lines
/// before the added ones, as `diff` shows them.
pub fn edits<'a>(old: &[&'a str], new: &[&'a str]) -> Vec<Edit<'a>> {
    // The lines both files start and end with are kept whatever the rest is: set aside, they
    // leave the table only the part that changed.
    let prefix = old.iter().zip(new).take_while(|(a, b)| a == b).count();
    let suffix = old[prefix..]
        .iter()
        .rev()
        .zip(new[prefix..].iter().rev())
        .take_while(|(a, b)| a == b)
        .count();
    let (a, b) = (
        &old[prefix..old.len() - suffix],
        &new[prefix..new.len() - suffix],
    );

    // kept[i * (m + 1) + j]: how many lines a[i..] and b[j..] can keep in common.
    let (n, m) = (a.len(), b.len());
    let mut kept = vec![0u32; (n + 1) * (m + 1)];
    let at = |i: usize, j: usize| i * (m + 1) + j;
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            kept[at(i, j)] = if a[i] == b[j] {
                kept[at(i + 1, j + 1)] + 1
            } else {
                kept[at(i + 1, j)].max(kept[at(i, j + 1)])
            };
        }
    }

    let mut out: Vec<Edit<'a>> = old[..prefix].iter().map(|&line| Edit::Same(line)).collect();
    // The lines of the change being walked through, written out at the next kept line.
    let (mut removed, mut added) = (Vec::new(), Vec::new());
    let (mut i, mut j) = (0, 0);
    while i < n || j < m {
        if i < n && j < m && a[i] == b[j] {
            // Keeping an equal pair never loses a longer common subsequence.
            flush_change(&mut out, &mut removed, &mut added);
            out.push(Edit::Same(a[i]));
            (i, j) = (i + 1, j + 1);
        } else if i < n && j < m && kept[at(i + 1, j + 1)] == kept[at(i, j)] {
            // Where replacing a line by a line loses nothing, the change pairs them: the
            // lines after them then stay side by side (a file's first line changed keeps its
            // second line, not some later one that reads the same).
            removed.push(a[i]);
            added.push(b[j]);
            (i, j) = (i + 1, j + 1);
        } else if j == m || (i < n && kept[at(i + 1, j)] == kept[at(i, j)]) {
            // Removing a[i] loses nothing; otherwise adding b[j] cannot.
            removed.push(a[i]);
            i += 1;
        } else {
            added.push(b[j]);
            j += 1;
        }
    }
    flush_change(&mut out, &mut removed, &mut added);
    out.extend(
        old[old.len() - suffix..]
            .iter()
            .map(|&line| Edit::Same(line)),
    );
    out
}

/// Writes out one change, as `diff` shows it: its old lines, then its new ones.
fn flush_change<'a>(out: &mut Vec<Edit<'a>>, removed: &mut Vec<&'a str>, added: &mut Vec<&'a str>) {
    out.extend(removed.drain(..).map(Edit::Removed));
    out.extend(added.drain(..).map(Edit::Added));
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
    /// `@@ -a,b +c,d @@`.
    pub fn header(&self) -> String {
        format!(
            "@@ -{},{} +{},{} @@",
            self.old_start, self.old_len, self.new_start, self.new_len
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

    /// A changed line is paired with its replacement when that loses nothing, so that the
    /// line after it is kept beside its twin, not matched with a later one that reads the
    /// same: a first line changed, then a `//!` both files have, in both.
    #[test]
    fn a_changed_line_is_paired_with_its_replacement() {
        // (Their last lines differ, so that no common end is set aside before the walk.)
        let old = lines("title 3\n//!\nmore\n//!\nend 3\n");
        let new = lines("title 4\n//!\nend 4\n");
        assert_eq!(
            edits(&old, &new),
            [
                Edit::Removed("title 3\n"),
                Edit::Added("title 4\n"),
                Edit::Same("//!\n"),
                Edit::Removed("more\n"),
                Edit::Removed("//!\n"),
                Edit::Removed("end 3\n"),
                Edit::Added("end 4\n"),
            ]
        );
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
        assert_eq!(unified("a", "b", "", "x\n", false)[2], "@@ -0,0 +1,1 @@");
        assert_eq!(unified("a", "b", "x\n", "", false)[2], "@@ -1,1 +0,0 @@");
        // Only added lines, in the middle: the hunk goes after old line 4 (with context 0).
        let (a, b) = (lines("1\n2\n3\n4\n5\n"), lines("1\n2\n3\n4\nnew\n5\n"));
        let hunk = &hunks(&edits(&a, &b), 0)[0];
        assert_eq!(hunk.header(), "@@ -4,0 +5,1 @@");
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
