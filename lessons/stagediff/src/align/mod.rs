//! Which lines of two files a diff marks as removed or added, chosen as GNU `diff` chooses
//! them, so that `stagediff`'s hunks are the ones `diff -u` prints.
//!
//! Two files often have more than one smallest diff: a blank line and a `}` added after a
//! function may be shown as added before or after the function's own last two lines. The
//! hunks a reader sees depend on the choice, so this makes GNU diff's, in its steps:
//!
//! 1. Only the lines from [`HORIZON`] lines before the first change to as many after the
//!    last one are looked at ([`looked_at`]).
//! 2. [`aside`]: lines with no twin in the other file, and some with very many, are set
//!    aside as changed, to be fast on large files.
//! 3. [`myers`]: a smallest diff of the lines left, by Myers' search.
//! 4. [`slide`]: each run of changed lines slid down as far as lines that read the same
//!    allow, merging with the runs it meets, then back up to beside a change in the other
//!    file, if it can.
//!
//! `diff --minimal` skips step 2, and keeps as many lines as can be kept; step 2 may keep a
//! few fewer, the price of `diff -u`'s speed, paid here to print the diff it prints.

mod aside;
mod myers;
mod slide;

use crate::diff::CONTEXT;

/// How many unchanged lines before the first change and after the last are looked at: GNU
/// diff makes it the context, so that a run may slide into the lines a hunk shows.
pub const HORIZON: usize = CONTEXT;

/// For each line of `old` and each line of `new`, whether the diff removes it (from `old`) or
/// adds it (in `new`). The lines that are not marked are kept, in order.
pub fn changed_lines(old: &[&str], new: &[&str]) -> (Vec<bool>, Vec<bool>) {
    let (start, ends) = looked_at(old, new);
    let parts = [&old[start..ends[0]], &new[start..ends[1]]];
    let aside = aside::set_aside(parts[0], parts[1]);
    // The lines searched, and where each one stands in its part.
    let searched: [Vec<usize>; 2] = [0, 1].map(|file| {
        (0..parts[file].len())
            .filter(|&i| !aside[file][i])
            .collect()
    });
    let lines: [Vec<&str>; 2] =
        [0, 1].map(|file| searched[file].iter().map(|&i| parts[file][i]).collect());
    let found = myers::smallest_diff(&lines[0], &lines[1]);
    let mut marks = [0, 1].map(|file| {
        let mut marks = Marks::new(parts[file].len());
        for (i, &set_aside) in aside[file].iter().enumerate() {
            marks.set(i as isize, set_aside);
        }
        for (&i, &changed) in searched[file].iter().zip(&found[file]) {
            marks.set(i as isize, changed);
        }
        marks
    });
    let [old_marks, new_marks] = &mut marks;
    slide::slide(parts[0], old_marks, new_marks);
    slide::slide(parts[1], new_marks, old_marks);
    let [old_marks, new_marks] = marks;
    let whole = |marks: Marks, lines: usize, end: usize| {
        let mut changed = vec![false; lines];
        changed[start..end].copy_from_slice(&marks.into_lines());
        changed
    };
    (
        whole(old_marks, old.len(), ends[0]),
        whole(new_marks, new.len(), ends[1]),
    )
}

/// The part of each file that is looked at: from [`HORIZON`] lines before the first line the
/// files differ in (the same line in both), to [`HORIZON`] lines into the lines both end
/// with. The common end is found only among the lines after that start, in both files.
fn looked_at(old: &[&str], new: &[&str]) -> (usize, [usize; 2]) {
    let prefix = old.iter().zip(new).take_while(|(a, b)| a == b).count();
    let start = prefix.saturating_sub(HORIZON);
    let suffix = old[start..]
        .iter()
        .rev()
        .zip(new[start..].iter().rev())
        .take_while(|(a, b)| a == b)
        .count();
    let unseen = suffix.saturating_sub(HORIZON);
    (start, [old.len() - unseen, new.len() - unseen])
}

/// Which lines of one file are changed, readable one line before the first and one after the
/// last (never changed), so that a run's ends need no special case.
struct Marks(Vec<bool>);

impl Marks {
    fn new(lines: usize) -> Self {
        Marks(vec![false; lines + 2])
    }

    fn at(&self, line: isize) -> bool {
        self.0[(line + 1) as usize]
    }

    fn set(&mut self, line: isize, changed: bool) {
        self.0[(line + 1) as usize] = changed;
    }

    fn into_lines(mut self) -> Vec<bool> {
        self.0.pop();
        self.0.remove(0);
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn marked(old: &str, new: &str) -> (Vec<bool>, Vec<bool>) {
        let (old, new): (Vec<&str>, Vec<&str>) =
            (old.split(' ').collect(), new.split(' ').collect());
        changed_lines(&old, &new)
    }

    #[test]
    fn an_added_line_among_lines_like_it_goes_last() {
        // `a b b c` to `a b b b c`: any of the three b's could be the new one; diff says the
        // last.
        let (old, new) = marked("a b b c", "a b b b c");
        assert_eq!(old, [false; 4]);
        assert_eq!(new, [false, false, false, true, false]);
    }

    #[test]
    fn a_run_slides_down_until_a_different_line_stops_it() {
        // `}` and a blank line added after a function's `}` and blank line: shown after them.
        let (_, new) = marked("f } _ g", "f } _ } _ g");
        assert_eq!(new, [false, false, false, true, true, false]);
    }

    #[test]
    fn a_run_lines_up_with_a_change_in_the_other_file() {
        // `x` replaced by `y` and a `b` added beside it: the added `b` sits beside `y` rather
        // than further down, so that the change reads as one.
        let (old, new) = marked("a x b c", "a y b b c");
        assert_eq!(old, [false, true, false, false]);
        assert_eq!(new, [false, true, true, false, false]);
    }
}
