//! Progress bars (indicatif) on a terminal, for a render, a sweep or a chart that takes more
//! than a second.
//!
//! Drawn only when stderr is a terminal and `--quiet` was not given; elsewhere (a pipe, a log,
//! CI) a long render says how far it has got in a line every few seconds instead
//! ([`crate::render`]). Every bar of the process is drawn by one [`MultiProgress`], so that a
//! note printed meanwhile goes above the bars ([`suspend`], which [`crate::console::note`]
//! uses) instead of through them.

use std::borrow::Cow;
use std::io::IsTerminal;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar appears once its task has run this long: a quicker task shows none.
pub const SHOW_AFTER: Duration = Duration::from_secs(1);

/// `--quiet`: no bar at all.
static QUIET: AtomicBool = AtomicBool::new(false);

/// Every bar of the process.
static BARS: OnceLock<MultiProgress> = OnceLock::new();

/// `--quiet` (true): from now on no bar is drawn.
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// Whether bars are drawn: stderr is a terminal, and no `--quiet`.
pub fn enabled() -> bool {
    !QUIET.load(Ordering::Relaxed) && std::io::stderr().is_terminal()
}

fn bars() -> &'static MultiProgress {
    BARS.get_or_init(|| MultiProgress::with_draw_target(ProgressDrawTarget::stderr()))
}

/// Runs `write` with the bars out of its way: what it writes on stderr stands above them.
pub fn suspend<R>(write: impl FnOnce() -> R) -> R {
    match BARS.get() {
        Some(bars) => bars.suspend(write),
        None => write(),
    }
}

/// How far a task of `total` steps has got: a bar on stderr once it has run [`SHOW_AFTER`],
/// gone when dropped.
pub struct Progress {
    task: Cow<'static, str>,
    total: u64,
    start: Instant,
    show_after: Duration,
    drawn: bool,
    bar: Option<ProgressBar>,
    /// The count went past the total.
    past: bool,
    /// What the bar says in brackets ([`Progress::say`]).
    words: String,
}

impl Progress {
    /// A task called `task`, of `total` steps (pixels, renders), with a bar where
    /// [`enabled`].
    pub fn new(task: impl Into<Cow<'static, str>>, total: u64) -> Progress {
        Progress::showing_after(task, total, SHOW_AFTER, enabled())
    }

    /// [`Progress::new`] with a bar after `show_after`, if `drawn`.
    fn showing_after(
        task: impl Into<Cow<'static, str>>,
        total: u64,
        show_after: Duration,
        drawn: bool,
    ) -> Progress {
        Progress {
            task: task.into(),
            total,
            start: Instant::now(),
            show_after,
            drawn,
            bar: None,
            past: false,
            words: String::new(),
        }
    }

    /// `done` of the steps are done. The bar appears at the first call after
    /// [`SHOW_AFTER`]; a count past the total stretches it.
    pub fn set(&mut self, done: u64) {
        if self.bar.is_none() && self.drawn && self.start.elapsed() >= self.show_after {
            let bar = ProgressBar::hidden().with_style(style());
            bar.set_length(self.total.max(1));
            bar.set_prefix(self.task.clone());
            bar.set_message(self.words.clone());
            self.bar = Some(bars().add(bar));
        }
        if let Some(bar) = &self.bar {
            // (`>=` would set the length it already has: an equivalent mutant.)
            if done > self.total {
                // Past its estimate, a bar cannot say how long is left.
                if !self.past {
                    self.past = true;
                    bar.set_style(past_style());
                }
                self.total = done;
                bar.set_length(done);
            }
            bar.set_position(done);
        }
    }

    /// The run went past its estimate ([`Gauge::is_past`]): from now on the bar shows no time
    /// to go, only the time so far.
    pub fn set_past(&mut self) {
        if let Some(bar) = &self.bar
            && !self.past
        {
            self.past = true;
            bar.set_style(past_style());
        }
    }

    /// The bar's words in brackets from now on (from its first drawing, if not yet drawn):
    /// the time to go.
    pub fn say(&mut self, words: String) {
        if let Some(bar) = &self.bar {
            bar.set_message(words.clone());
        }
        self.words = words;
    }

    /// Whether the bar is on the terminal now.
    pub fn is_shown(&self) -> bool {
        self.bar.is_some()
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
            bars().remove(&bar);
        }
    }
}

/// "lesson06_ray_depth: --chart [=========>          ] 35 % (about 6.0 s to go)": the time
/// to go is the run's own ([`Progress::say`]), from its rays, not the bar's guess from its
/// rate so far.
fn style() -> ProgressStyle {
    ProgressStyle::with_template("{prefix} [{bar:30}] {percent} % ({msg})")
        .expect("the template is valid")
        .progress_chars("=> ")
}

/// A bar whose count went past its estimate: no time to go, only the time so far.
fn past_style() -> ProgressStyle {
    ProgressStyle::with_template("{prefix} [{bar:30}] past the estimate ({elapsed} so far)")
        .expect("the template is valid")
        .progress_chars("=> ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bar_appears_only_after_its_delay_and_only_where_drawn() {
        let mut quick = Progress::showing_after("quick", 10, Duration::from_secs(3600), true);
        quick.set(5);
        assert!(
            !quick.is_shown(),
            "a task shorter than the delay shows none"
        );
        let mut slow = Progress::showing_after("slow", 10, Duration::ZERO, true);
        assert!(!slow.is_shown(), "nothing before the first step");
        slow.set(5);
        assert!(slow.is_shown());
        let mut hidden = Progress::showing_after("hidden", 10, Duration::ZERO, false);
        hidden.set(5);
        assert!(!hidden.is_shown(), "not on a terminal, or --quiet");
    }

    /// The bar says the run's own time to go, from its first drawing on.
    #[test]
    fn a_bar_says_the_words_it_is_given() {
        let mut slow = Progress::showing_after("slow", 10, Duration::ZERO, true);
        slow.say("about 3.0 s to go".to_string());
        slow.set(4);
        let bar = slow.bar.clone().unwrap();
        assert_eq!(bar.message(), "about 3.0 s to go");
        slow.say("about 1.0 s to go".to_string());
        assert_eq!(bar.message(), "about 1.0 s to go");
    }

    #[test]
    fn a_count_past_the_total_stretches_the_bar() {
        let mut slow = Progress::showing_after("slow", 10, Duration::ZERO, true);
        slow.set(12);
        let bar = slow.bar.clone().unwrap();
        assert_eq!((bar.position(), bar.length()), (12, Some(12)));
        slow.set(3);
        assert_eq!((bar.position(), bar.length()), (3, Some(12)));
    }

    #[test]
    fn a_bar_is_finished_and_cleared_when_its_progress_is_dropped() {
        let mut slow = Progress::showing_after("slow", 10, Duration::ZERO, true);
        slow.set(4);
        let bar = slow.bar.clone().unwrap();
        assert!(!bar.is_finished());
        drop(slow);
        assert!(
            bar.is_finished(),
            "no bar stays on the terminal after its task"
        );
    }

    #[test]
    fn quiet_turns_every_bar_off() {
        set_quiet(true);
        assert!(!enabled());
        set_quiet(false);
        // Under the test harness stderr is no terminal either.
        assert_eq!(enabled(), std::io::stderr().is_terminal());
    }
}
