//! E. W. Myers' O(ND) search for a smallest diff ("An O(ND) difference algorithm and its
//! variations", 1986): the middle snake found from both ends, each half solved again, the ties
//! broken as GNU diff breaks them.

/// For each line of `old` and of `new`, whether a smallest diff of the two changes it.
pub(super) fn smallest_diff(old: &[&str], new: &[&str]) -> [Vec<bool>; 2] {
    let mut marks = [vec![false; old.len()], vec![false; new.len()]];
    Search::new(old, new).compare(0, old.len(), 0, new.len(), &mut marks);
    marks
}

/// Myers' search: `forward[d]` and `backward[d]` hold how far (as a line of `old`) the
/// search from the start and the one from the end have come along diagonal `d` (a line of
/// `old` minus a line of `new`), stored at `d + offset`.
struct Search<'t, 'a> {
    old: &'t [&'a str],
    new: &'t [&'a str],
    forward: Vec<isize>,
    backward: Vec<isize>,
    offset: isize,
}

impl<'t, 'a> Search<'t, 'a> {
    fn new(old: &'t [&'a str], new: &'t [&'a str]) -> Self {
        // Diagonals run from -len(new) to len(old), and one more on each side is read.
        let size = old.len() + new.len() + 3;
        Search {
            old,
            new,
            forward: vec![0; size],
            backward: vec![0; size],
            offset: new.len() as isize + 1,
        }
    }

    fn same(&self, x: isize, y: isize) -> bool {
        self.old[x as usize] == self.new[y as usize]
    }

    /// Marks the changed lines of `old[x..x_end]` against `new[y..y_end]`.
    fn compare(
        &mut self,
        mut x: usize,
        mut x_end: usize,
        mut y: usize,
        mut y_end: usize,
        marks: &mut [Vec<bool>; 2],
    ) {
        // The lines both parts start and end with are kept.
        while x < x_end && y < y_end && self.old[x] == self.new[y] {
            (x, y) = (x + 1, y + 1);
        }
        while x < x_end && y < y_end && self.old[x_end - 1] == self.new[y_end - 1] {
            (x_end, y_end) = (x_end - 1, y_end - 1);
        }
        if x == x_end {
            marks[1][y..y_end].fill(true);
        } else if y == y_end {
            marks[0][x..x_end].fill(true);
        } else {
            let (x_mid, y_mid) = self.middle(x, x_end, y, y_end);
            self.compare(x, x_mid, y, y_mid, marks);
            self.compare(x_mid, x_end, y_mid, y_end, marks);
        }
    }

    /// A point on a smallest diff of the two parts, where the search from their start meets
    /// the one from their end (both parts hold a line, and their first and last lines
    /// differ).
    fn middle(&mut self, x: usize, x_end: usize, y: usize, y_end: usize) -> (usize, usize) {
        let (x, x_end, y, y_end) = (x as isize, x_end as isize, y as isize, y_end as isize);
        let o = self.offset;
        let at = |d: isize| (d + o) as usize;
        let (lowest, highest) = (x - y_end, x_end - y);
        let (forward_mid, backward_mid) = (x - y, x_end - y_end);
        let (mut f_low, mut f_high) = (forward_mid, forward_mid);
        let (mut b_low, mut b_high) = (backward_mid, backward_mid);
        // With an odd distance between the two middles, the searches meet on a forward step.
        let odd = (forward_mid - backward_mid) & 1 != 0;
        self.forward[at(forward_mid)] = x;
        self.backward[at(backward_mid)] = x_end;
        loop {
            // One more edit for the forward search, on every other diagonal it can reach.
            if f_low > lowest {
                f_low -= 1;
                self.forward[at(f_low - 1)] = -1;
            } else {
                f_low += 1;
            }
            if f_high < highest {
                f_high += 1;
                self.forward[at(f_high + 1)] = -1;
            } else {
                f_high -= 1;
            }
            for d in (f_low..=f_high).rev().step_by(2) {
                let (below, above) = (self.forward[at(d - 1)], self.forward[at(d + 1)]);
                let mut i = if below >= above { below + 1 } else { above };
                let mut j = i - d;
                while i < x_end && j < y_end && self.same(i, j) {
                    (i, j) = (i + 1, j + 1);
                }
                self.forward[at(d)] = i;
                if odd && (b_low..=b_high).contains(&d) && self.backward[at(d)] <= i {
                    return (i as usize, j as usize);
                }
            }
            // And one more for the backward search.
            if b_low > lowest {
                b_low -= 1;
                self.backward[at(b_low - 1)] = isize::MAX;
            } else {
                b_low += 1;
            }
            if b_high < highest {
                b_high += 1;
                self.backward[at(b_high + 1)] = isize::MAX;
            } else {
                b_high -= 1;
            }
            for d in (b_low..=b_high).rev().step_by(2) {
                let (below, above) = (self.backward[at(d - 1)], self.backward[at(d + 1)]);
                let mut i = if below < above { below } else { above - 1 };
                let mut j = i - d;
                while x < i && y < j && self.same(i - 1, j - 1) {
                    (i, j) = (i - 1, j - 1);
                }
                self.backward[at(d)] = i;
                if !odd && (f_low..=f_high).contains(&d) && i <= self.forward[at(d)] {
                    return (i as usize, j as usize);
                }
            }
        }
    }
}
