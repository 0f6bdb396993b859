//! The lines GNU diff sets aside before its search, to be fast on large files: a line with no
//! twin in the other file is changed whatever the search finds, and a line with very many
//! twins (a blank line, a lone `}`) is set aside too when it sits among such lines. The search
//! then runs on the lines left, which can tip it to another of the equally small diffs.

use std::collections::HashMap;

/// How a line stands before the rules below decide.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// Searched for as usual.
    Kept,
    /// No twin in the other file: set aside.
    Alone,
    /// More twins in the other file than [`many`] allows: set aside if the rules agree.
    Frequent,
}

/// For each line of `old` and of `new`, whether it is set aside: changed, and left out of the
/// search.
pub(super) fn set_aside(old: &[&str], new: &[&str]) -> [Vec<bool>; 2] {
    let mut counts: HashMap<&str, [usize; 2]> = HashMap::new();
    for (file, lines) in [old, new].into_iter().enumerate() {
        for &line in lines {
            counts.entry(line).or_default()[file] += 1;
        }
    }
    [old, new]
        .into_iter()
        .enumerate()
        .map(|(file, lines)| {
            let limit = many(lines.len());
            let mut kinds: Vec<Kind> = lines
                .iter()
                .map(|line| match counts[line][1 - file] {
                    0 => Kind::Alone,
                    twins if twins > limit => Kind::Frequent,
                    _ => Kind::Kept,
                })
                .collect();
            settle(&mut kinds);
            kinds.into_iter().map(|kind| kind != Kind::Kept).collect()
        })
        .collect::<Vec<_>>()
        .try_into()
        .expect("two files")
}

/// How many twins make a line of a file of `lines` lines frequent: 5, doubled for each factor
/// of 4 in `lines / 64` (about the square root of the length).
fn many(lines: usize) -> usize {
    let (mut many, mut rest) = (5, lines / 64);
    loop {
        rest >>= 2;
        if rest == 0 {
            return many;
        }
        many *= 2;
    }
}

/// Decides each [`Kind::Frequent`] line: it stays set aside only inside a run of set-aside
/// lines that starts and ends with [`Kind::Alone`] ones, and only where such lines are few
/// around it.
fn settle(kinds: &mut [Kind]) {
    let end = kinds.len();
    let mut i = 0;
    while i < end {
        match kinds[i] {
            Kind::Kept => {}
            Kind::Frequent => kinds[i] = Kind::Kept,
            Kind::Alone => {
                let mut j = i;
                while j < end && kinds[j] != Kind::Kept {
                    j += 1;
                }
                // The run ends with its last lone line.
                while kinds[j - 1] == Kind::Frequent {
                    j -= 1;
                    kinds[j] = Kind::Kept;
                }
                let run = &mut kinds[i..j];
                let frequent = run.iter().filter(|&&kind| kind == Kind::Frequent).count();
                if frequent * 4 > run.len() {
                    // A quarter of the run or more: none of them is set aside.
                    keep_frequent(run);
                } else {
                    keep_long_stretches(run);
                    keep_before_lone_lines(run.iter_mut());
                    keep_before_lone_lines(run.iter_mut().rev());
                    // On past the run (the loop's step takes the last line).
                    i = j - 1;
                }
            }
        }
        i += 1;
    }
}

fn keep_frequent(run: &mut [Kind]) {
    for kind in run {
        if *kind == Kind::Frequent {
            *kind = Kind::Kept;
        }
    }
}

/// Keeps every stretch of frequent lines of a run that is long for the run: about the square
/// root of a quarter of its length, and one more.
fn keep_long_stretches(run: &mut [Kind]) {
    let (mut allowed, mut rest) = (1, run.len() >> 2);
    loop {
        rest >>= 2;
        if rest == 0 {
            break;
        }
        allowed <<= 1;
    }
    let mut at = 0;
    while at < run.len() {
        let stretch = run[at..]
            .iter()
            .take_while(|&&kind| kind == Kind::Frequent)
            .count();
        if stretch > allowed {
            keep_frequent(&mut run[at..at + stretch]);
        }
        at += stretch.max(1);
    }
}

/// From one end of a run, keeps the frequent lines met before three lone lines in a row, or
/// before a lone line at least 8 lines in.
fn keep_before_lone_lines<'k>(run: impl Iterator<Item = &'k mut Kind>) {
    let mut lone_in_a_row = 0;
    for (at, kind) in run.enumerate() {
        if at >= 8 && *kind == Kind::Alone {
            return;
        }
        match kind {
            Kind::Frequent => {
                *kind = Kind::Kept;
                lone_in_a_row = 0;
            }
            Kind::Kept => lone_in_a_row = 0,
            Kind::Alone => lone_in_a_row += 1,
        }
        if lone_in_a_row == 3 {
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_threshold_doubles_with_each_factor_of_four() {
        assert_eq!(many(0), 5);
        assert_eq!(many(255), 5);
        assert_eq!(many(256), 10);
        assert_eq!(many(1023), 10);
        assert_eq!(many(1024), 20);
    }

    #[test]
    fn lines_without_a_twin_are_set_aside() {
        let [old, new] = set_aside(&["a", "x", "b"], &["a", "b", "y"]);
        assert_eq!(old, [false, true, false]);
        assert_eq!(new, [false, false, true]);
    }

    #[test]
    fn a_frequent_line_stays_only_between_lone_ones_and_among_few() {
        // `_` has 6 twins in the other file, more than 5.
        let other = ["_"; 6];
        let run = |kinds: &[&str]| set_aside(kinds, &other)[0].clone();
        // Between two lone lines, one frequent line of three: a third, over a quarter.
        assert_eq!(run(&["x", "_", "y"]), [true, false, true]);
        // At the end of the run, it is never set aside.
        assert_eq!(run(&["x", "y", "_"]), [true, true, false]);
    }
}
