//! Two large files differing in many places: the diff takes memory linear in their lines (a
//! table of line pairs, for 25,000 lines each, would be 625 million cells), and is still the
//! one GNU `diff -u` prints.
//!
//! Its own test binary, so that the allocator counting the bytes counts this test's alone.

use std::alloc::{GlobalAlloc, Layout, System};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};

use stagediff::diff::unified;

/// The system allocator, counting the bytes held and the most held at once.
struct Counting;

static HELD: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let held = HELD.fetch_add(layout.size(), Ordering::Relaxed) + layout.size();
        PEAK.fetch_max(held, Ordering::Relaxed);
        // SAFETY: as the caller promised for `layout`.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        HELD.fetch_sub(layout.size(), Ordering::Relaxed);
        // SAFETY: `ptr` came from `alloc` with `layout`.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

/// Lines to each file.
const LINES: usize = 25_000;

/// A file of `LINES` lines like a program's (blank lines and braces recur as in code), from a
/// fixed seed: `file(0)` has them all; in `file(1)` about 3 lines in 11 are removed, followed
/// by an added line, or rewritten.
fn file(changed: u64) -> String {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut next = move || {
        // xorshift64: fixed, so the files are the same every run.
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let mut text = String::new();
    for i in 0..LINES {
        let roll = next() % 11;
        let line = match i % 7 {
            3 => "}".to_string(),
            5 => String::new(),
            _ => format!("    let value_{i} = compute({});", i % 13),
        };
        match (roll, changed) {
            (0, 1) => {} // removed from the second file
            (1, 1) => text += &format!("{line}\n    extra_{i}();\n"),
            (2, 1) => text += &format!("    rewritten_{i}();\n"),
            _ => {
                text += &line;
                text.push('\n');
            }
        }
    }
    text
}

fn gnu_diff(old: &str, new: &str) -> Option<Vec<String>> {
    let dir = tempfile::tempdir().ok()?;
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    std::fs::write(&a, old).ok()?;
    std::fs::write(&b, new).ok()?;
    let output = Command::new("diff")
        .arg("-u")
        .arg(&a)
        .arg(&b)
        .output()
        .ok()?;
    let text = String::from_utf8(output.stdout).ok()?;
    Some(text.lines().skip(2).map(String::from).collect())
}

#[test]
fn a_diff_of_two_large_files_takes_linear_memory_and_is_diff_u() {
    let (old, new) = (file(0), file(1));
    let before = HELD.load(Ordering::Relaxed);
    PEAK.store(before, Ordering::Relaxed);
    let diff = unified("a", "b", &old, &new, false);
    let peak = PEAK.load(Ordering::Relaxed) - before;
    let text_bytes = old.len() + new.len();
    let changes = diff.iter().filter(|l| l.starts_with(['+', '-'])).count();
    assert!(
        changes > 1000,
        "the files differ in many places: {changes} lines"
    );
    // Linear: a few dozen bytes a line for the lines' slices, their marks and the diff's own
    // strings; a table of pairs would need LINES * LINES cells, 625 million.
    let bound = 40 * text_bytes;
    assert!(
        peak < bound,
        "the diff of two {LINES}-line files held {peak} bytes at its peak, over {bound} \
         (40 times the {text_bytes} bytes of the two texts)"
    );
    assert!(peak < LINES * LINES / 4, "{peak} bytes");
    match gnu_diff(&old, &new) {
        Some(gnu) if !gnu.is_empty() => {
            let ours: Vec<&String> = diff.iter().skip(2).collect();
            assert_eq!(ours.len(), gnu.len(), "as many lines as diff -u prints");
            for (i, (ours, gnu)) in ours.iter().zip(&gnu).enumerate() {
                assert_eq!(*ours, gnu, "line {i} of the diff");
            }
        }
        _ => eprintln!("skipped the comparison: no GNU diff on this machine"),
    }
}
