//! The diff is a true one: applied to A by a patch program of its own, each hunk checked
//! against A's lines as it goes, it makes B exactly, for every pair of lessons and for random
//! small texts; it keeps no more lines than can be kept; and it is, line for line, the diff
//! GNU `diff -u` prints, where that is installed.

use std::path::Path;
use std::process::Command;
use std::sync::OnceLock;

use proptest::prelude::*;
use stagediff::diff::{CONTEXT, Edit, NO_NEWLINE, edits, lines, unified};
use stagediff::stage::STAGES;

/// One hunk of a unified diff as written: its header's numbers and its lines, each with the
/// newline it stands for (`\ No newline at end of file` takes it off the line before).
struct ParsedHunk {
    old_start: usize,
    old_len: usize,
    new_start: usize,
    new_len: usize,
    lines: Vec<(char, String)>,
}

/// `-a,b +c,d` of `@@ -a,b +c,d @@` (a length of 1 may go unwritten: `-a`).
fn parse_header(header: &str) -> (usize, usize, usize, usize) {
    let inner = header
        .strip_prefix("@@ -")
        .and_then(|rest| rest.strip_suffix(" @@"))
        .unwrap_or_else(|| panic!("not a hunk header: {header:?}"));
    let (old, new) = inner.split_once(" +").expect("two ranges");
    let range = |text: &str| {
        let (start, len) = text.split_once(',').unwrap_or((text, "1"));
        (start.parse().unwrap(), len.parse().unwrap())
    };
    let ((a, b), (c, d)) = (range(old), range(new));
    (a, b, c, d)
}

fn parse(diff: &[String], old_path: &str, new_path: &str) -> Vec<ParsedHunk> {
    if diff.is_empty() {
        return Vec::new();
    }
    assert_eq!(diff[0], format!("--- {old_path}"));
    assert_eq!(diff[1], format!("+++ {new_path}"));
    let mut hunks: Vec<ParsedHunk> = Vec::new();
    for line in &diff[2..] {
        if line.starts_with("@@") {
            let (old_start, old_len, new_start, new_len) = parse_header(line);
            hunks.push(ParsedHunk {
                old_start,
                old_len,
                new_start,
                new_len,
                lines: Vec::new(),
            });
            continue;
        }
        let hunk = hunks.last_mut().expect("a line before any hunk header");
        if line == NO_NEWLINE {
            let (_, last) = hunk.lines.last_mut().expect("a line before the marker");
            assert_eq!(last.pop(), Some('\n'), "two markers on one line");
            continue;
        }
        let mut chars = line.chars();
        let sign = chars.next().expect("an empty diff line");
        assert!(matches!(sign, ' ' | '-' | '+'), "{line:?}");
        hunk.lines.push((sign, format!("{}\n", chars.as_str())));
    }
    hunks
}

/// `old` with the unified diff `diff` applied, every context and removed line checked against
/// `old`, every count against its header, and every hunk's context as `diff -u` gives it:
/// [`CONTEXT`] lines before and after each hunk unless a file's start or end is nearer, and
/// no run of more than `2 * CONTEXT` unchanged lines inside one.
fn apply(old: &str, diff: &[String], old_path: &str, new_path: &str) -> String {
    let old_lines = lines(old);
    let mut out = String::new();
    let mut at = 0; // the next line of `old` to use
    let mut grown: isize = 0; // new lines minus old lines so far
    for hunk in parse(diff, old_path, new_path) {
        let first = if hunk.old_len == 0 {
            hunk.old_start
        } else {
            hunk.old_start - 1
        };
        assert!(first >= at, "hunks overlap or go backwards");
        let expected_new_start = (first as isize + grown) as usize + usize::from(hunk.new_len > 0);
        assert_eq!(hunk.new_start, expected_new_start, "new start");
        out.extend(old_lines[at..first].iter().copied());
        at = first;
        let (mut old_count, mut new_count) = (0, 0);
        for (sign, line) in &hunk.lines {
            if *sign != '+' {
                assert_eq!(
                    old_lines.get(at),
                    Some(&line.as_str()),
                    "old line {}",
                    at + 1
                );
                at += 1;
                old_count += 1;
            }
            if *sign != '-' {
                out.push_str(line);
                new_count += 1;
            }
        }
        assert_eq!(
            (old_count, new_count),
            (hunk.old_len, hunk.new_len),
            "counts"
        );
        check_context(&hunk, first, at == old_lines.len());
        grown += new_count as isize - old_count as isize;
    }
    out.extend(old_lines[at..].iter().copied());
    out
}

fn check_context(hunk: &ParsedHunk, first: usize, at_end: bool) {
    let signs: Vec<char> = hunk.lines.iter().map(|(sign, _)| *sign).collect();
    let leading = signs.iter().take_while(|&&s| s == ' ').count();
    let trailing = signs.iter().rev().take_while(|&&s| s == ' ').count();
    assert!(leading < signs.len(), "a hunk without a change");
    // As many as there are before the first change, up to CONTEXT.
    assert_eq!(leading, CONTEXT.min(first + leading), "context before");
    if !at_end {
        assert_eq!(trailing, CONTEXT, "context after");
    }
    assert!(trailing <= CONTEXT);
    let mut run = 0;
    for sign in signs {
        run = if sign == ' ' { run + 1 } else { 0 };
        assert!(run <= 2 * CONTEXT, "a hunk that should be two");
    }
}

/// The length of a longest common subsequence, by plain recursion over the lines (small
/// inputs only): the number of lines a diff can keep.
fn common_length(a: &[&str], b: &[&str]) -> usize {
    fn go(
        a: &[&str],
        b: &[&str],
        memo: &mut std::collections::HashMap<(usize, usize), usize>,
    ) -> usize {
        if a.is_empty() || b.is_empty() {
            return 0;
        }
        if let Some(&known) = memo.get(&(a.len(), b.len())) {
            return known;
        }
        let best = if a[0] == b[0] {
            1 + go(&a[1..], &b[1..], memo)
        } else {
            go(&a[1..], b, memo).max(go(a, &b[1..], memo))
        };
        memo.insert((a.len(), b.len()), best);
        best
    }
    go(a, b, &mut Default::default())
}

fn diff_of(old: &str, new: &str) -> Vec<String> {
    unified("a", "b", old, new, false)
}

#[test]
fn every_pair_of_lessons_patches_into_the_second() {
    for a in &STAGES {
        for b in &STAGES {
            let diff = unified(a.path, b.path, a.source, b.source, false);
            assert_eq!(
                diff.is_empty(),
                a.number == b.number,
                "{} {}",
                a.name,
                b.name
            );
            let patched = apply(a.source, &diff, a.path, b.path);
            assert!(
                patched == b.source,
                "{} -> {}: patched text differs",
                a.name,
                b.name
            );
        }
    }
}

/// Whether GNU `diff` is installed: the tests that compare with it say so, and pass, when it
/// is not.
fn gnu_diff_installed() -> bool {
    static INSTALLED: OnceLock<bool> = OnceLock::new();
    *INSTALLED.get_or_init(|| {
        let found = Command::new("diff")
            .arg("--version")
            .output()
            .is_ok_and(|out| String::from_utf8_lossy(&out.stdout).contains("GNU diffutils"));
        if !found {
            eprintln!("skipped: no GNU diff on this machine to compare the hunks with");
        }
        found
    })
}

/// What GNU `diff -u` (with `extra` flags) prints for `old` and `new`, without its two file
/// headers (they carry dates).
fn gnu_diff(old: &str, new: &str, extra: &[&str]) -> Vec<String> {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    std::fs::write(&a, old).unwrap();
    std::fs::write(&b, new).unwrap();
    let output = Command::new("diff")
        .arg("-u")
        .args(extra)
        .arg(&a)
        .arg(&b)
        .output()
        .unwrap();
    assert!(matches!(output.status.code(), Some(0 | 1)), "{output:?}");
    let text = String::from_utf8(output.stdout).unwrap();
    text.lines().skip(2).map(String::from).collect()
}

/// The hunk headers of a diff's lines.
fn headers(diff: &[String]) -> Vec<&str> {
    diff.iter()
        .filter(|line| line.starts_with("@@"))
        .map(String::as_str)
        .collect()
}

/// Every pair of lessons (each step of the workbook among them) has the hunks `diff -u`
/// prints for the two files, and the same lines in them.
#[test]
fn every_pair_of_lessons_has_the_hunks_of_diff_u() {
    if !gnu_diff_installed() {
        return;
    }
    for a in &STAGES {
        for b in &STAGES {
            let ours = unified(a.path, b.path, a.source, b.source, false);
            let body = ours.get(2..).unwrap_or_default();
            let theirs = gnu_diff(a.source, b.source, &[]);
            assert_eq!(headers(body), headers(&theirs), "{} -> {}", a.name, b.name);
            assert!(body == theirs, "{} -> {}: the lines differ", a.name, b.name);
        }
    }
}

/// The tracers built in are the files on disk, which the diff names.
#[test]
fn the_built_in_tracers_are_the_lessons_files() {
    let workbook = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for stage in &STAGES {
        let on_disk = std::fs::read_to_string(workbook.join(stage.path)).unwrap();
        assert!(on_disk == stage.source, "{} is not as built", stage.path);
    }
}

/// Lesson 04's total internal reflection arrives as `+` lines: its switch and the reflected
/// ray, lines lesson 04 has and lesson 03 lacks; lesson 03's black goes as a `-` line.
#[test]
fn lesson_04_s_reflection_is_added_to_lesson_03() {
    let output = Command::new(env!("CARGO_BIN_EXE_stagediff"))
        .args([
            "03", "04", "--width", "8", "--height", "8", "--color", "never",
        ])
        .arg("--out")
        .arg(std::env::temp_dir().join(format!("stagediff-{}-tir.png", std::process::id())))
        .output()
        .unwrap();
    assert!(output.status.success(), "{output:?}");
    let stdout = String::from_utf8(output.stdout).unwrap();
    let (snell, tir) = (STAGES[2].source, STAGES[3].source);
    for added in [
        "        pub tir: Toggle => key(I, Flip),",
        "            return self.radiance(scene, &reflected, stats);",
        "            // back into the medium the ray is in.",
        "            if !self.tir.is_on() {",
    ] {
        assert!(tir.contains(added) && !snell.contains(added), "{added}");
        assert!(
            stdout.lines().any(|line| line == format!("+{added}")),
            "+{added}"
        );
    }
    let removed =
        "            // Beyond the critical angle no refracted ray exists. Lesson 04 reflects it.";
    assert!(stdout.lines().any(|line| line == format!("-{removed}")));
    assert!(stdout.starts_with(
        "--- lessons/lesson03_snell/src/lib.rs\n+++ lessons/lesson04_tir/src/lib.rs\n@@ -"
    ));
    let lines: Vec<String> = stdout.lines().map(String::from).collect();
    assert_eq!(
        apply(snell, &lines, STAGES[2].path, STAGES[3].path),
        tir,
        "the printed diff patches 03 into 04"
    );
}

/// The changed lines (`+` and `-`) of each step are as few as `diff -u` finds: the counts
/// the top README's table gives for each pair of neighbours, read from the README itself.
#[test]
fn each_step_changes_as_few_lines_as_the_readme_counts() {
    let readme = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../README.md");
    let readme = std::fs::read_to_string(readme).unwrap();
    for pair in STAGES.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let row = format!("| {} → {} | ", a.number_text(), b.number_text());
        let counted: usize = readme
            .lines()
            .find_map(|line| line.strip_prefix(&row))
            .and_then(|rest| rest.split(' ').next())
            .and_then(|count| count.parse().ok())
            .unwrap_or_else(|| panic!("the README has no row {row:?}"));
        let diff = unified(a.path, b.path, a.source, b.source, false);
        let changed = diff[2..]
            .iter()
            .filter(|line| line.starts_with('+') || line.starts_with('-'))
            .count();
        assert_eq!(changed, counted, "{} -> {}", a.name, b.name);
    }
}

#[test]
fn a_missing_newline_at_the_end_survives_the_round_trip() {
    for (old, new) in [
        ("a\nb", "a\nb\n"),
        ("a\nb\n", "a\nb"),
        ("a\nb", "a\nc"),
        ("", "x"),
        ("x", ""),
        ("1\n2\n3\n4\n5\n6\n7\n8\n9", "1\n2\n3\n4\n5\n6\n7\n8\n9\n10"),
    ] {
        assert_eq!(
            apply(old, &diff_of(old, new), "a", "b"),
            new,
            "{old:?} -> {new:?}"
        );
    }
}

/// A short text of lines drawn from a few, so that texts share many lines, some blank;
/// with or without a newline at its end.
fn text() -> impl Strategy<Value = String> {
    (
        prop::collection::vec(
            prop::sample::select(vec!["a", "b", "c", "", "  d", "a b"]),
            0..14,
        ),
        any::<bool>(),
    )
        .prop_map(|(lines, newline_at_end)| {
            let mut text = lines.join("\n");
            if newline_at_end && !lines.is_empty() {
                text.push('\n');
            }
            text
        })
}

/// Two long texts of the kind that make GNU diff set lines aside before it searches: lines
/// found in one file only, among lines found very often (`}`, blank) and a few shared ones.
fn long_texts() -> impl Strategy<Value = (String, String)> {
    let text = |file: &'static str| {
        prop::collection::vec(0u8..6, 0..300).prop_map(move |picks| {
            let line = |(at, pick): (usize, &u8)| match pick {
                0 | 1 => "}\n".to_string(),
                2 => "\n".to_string(),
                3 => "shared\n".to_string(),
                _ => format!("only in {file} {at}\n"),
            };
            picks.iter().enumerate().map(line).collect::<String>()
        })
    };
    (text("a"), text("b"))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn random_texts_patch_exactly_as_diff_u_does(old in text(), new in text()) {
        let diff = diff_of(&old, &new);
        prop_assert_eq!(apply(&old, &diff, "a", "b"), new.clone());
        prop_assert_eq!(diff.is_empty(), old == new);
        if gnu_diff_installed() {
            prop_assert_eq!(diff.get(2..).unwrap_or_default(), gnu_diff(&old, &new, &[]));
        }
        let (a, b) = (lines(&old), lines(&new));
        let edits = edits(&a, &b);
        let kept = edits.iter().filter(|e| matches!(e, Edit::Same(_))).count();
        // As many as can be, or (plain `diff` setting lines aside to be fast) fewer.
        prop_assert!(kept <= common_length(&a, &b));
        // Within each change, the removed lines come before the added ones.
        for pair in edits.windows(2) {
            prop_assert!(!matches!(pair, [Edit::Added(_), Edit::Removed(_)]), "{:?}", edits);
        }
    }

    /// A text made from another by a few changed lines: the texts are long, the changes few,
    /// so hunks come apart and merge.
    #[test]
    fn long_texts_with_a_few_changes_patch_exactly(
        count in 20usize..80,
        changes in prop::collection::vec((0usize..80, 0u8..3), 1..6),
    ) {
        let old: Vec<String> = (0..count).map(|i| format!("line {i}\n")).collect();
        let mut new = old.clone();
        for (at, kind) in changes {
            let at = at % (new.len() + 1);
            match kind {
                0 => new.insert(at, format!("added before {at}\n")),
                1 if at < new.len() => { new.remove(at); }
                _ if at < new.len() => new[at] = format!("changed {at}\n"),
                _ => new.push("added at the end\n".to_string()),
            }
        }
        let (old, new) = (old.concat(), new.concat());
        let diff = diff_of(&old, &new);
        prop_assert_eq!(apply(&old, &diff, "a", "b"), new.clone());
        if gnu_diff_installed() {
            prop_assert_eq!(diff.get(2..).unwrap_or_default(), gnu_diff(&old, &new, &[]));
        }
    }

    /// Where lines are set aside before the search, the diff is still `diff -u`'s.
    #[test]
    fn texts_with_lines_set_aside_have_the_hunks_of_diff_u((old, new) in long_texts()) {
        let diff = diff_of(&old, &new);
        prop_assert_eq!(apply(&old, &diff, "a", "b"), new.clone());
        if gnu_diff_installed() {
            let body = diff.get(2..).unwrap_or_default();
            let theirs = gnu_diff(&old, &new, &[]);
            prop_assert_eq!(headers(body), headers(&theirs));
            prop_assert_eq!(body, theirs);
        }
    }
}
