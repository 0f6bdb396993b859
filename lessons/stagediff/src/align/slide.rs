//! The runs of changed lines slid as GNU diff slides them, once the search has found them.

use super::Marks;

/// Slides each run of changed lines of one file (`lines`, `changed`) as GNU diff does, the
/// other file's changes (`other`) fixed. A run moves by one line when the line it would take
/// in reads as the one it would give up, so the diff stays as small.
///
/// `j` follows, in the other file, the line that matches line `i` of this one.
pub(super) fn slide(lines: &[&str], changed: &mut Marks, other: &Marks) {
    let end = lines.len() as isize;
    let same = |a: isize, b: isize| lines[a as usize] == lines[b as usize];
    let (mut i, mut j) = (0isize, 0isize);
    loop {
        // To the next run of changes.
        while i < end && !changed.at(i) {
            while other.at(j) {
                j += 1;
            }
            (i, j) = (i + 1, j + 1);
        }
        if i == end {
            return;
        }
        let mut start = i;
        while changed.at(i) {
            i += 1;
        }
        while other.at(j) {
            j += 1;
        }
        // Where the run, slid, last ended beside a change of the other file (`end`: nowhere).
        let mut beside_other;
        loop {
            let length = i - start;
            // Up, as far as it goes, taking in the runs it meets.
            while start > 0 && same(start - 1, i - 1) {
                start -= 1;
                changed.set(start, true);
                i -= 1;
                changed.set(i, false);
                while changed.at(start - 1) {
                    start -= 1;
                }
                j -= 1;
                while other.at(j) {
                    j -= 1;
                }
            }
            beside_other = if other.at(j - 1) { i } else { end };
            // Then down, as far as it goes, taking in the runs it meets.
            while i < end && same(start, i) {
                changed.set(start, false);
                start += 1;
                changed.set(i, true);
                i += 1;
                while changed.at(i) {
                    i += 1;
                }
                j += 1;
                while other.at(j) {
                    beside_other = i;
                    j += 1;
                }
            }
            // A run that took another in may slide further: again, until it grows no more.
            if i - start == length {
                break;
            }
        }
        // Back up to beside the other file's change, so that the two show as one.
        while beside_other < i {
            start -= 1;
            changed.set(start, true);
            i -= 1;
            changed.set(i, false);
            j -= 1;
            while other.at(j) {
                j -= 1;
            }
        }
    }
}
