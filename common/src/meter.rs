//! How far a long run (a render, a task of many renders) has come against its estimate:
//! rays cast against the rays expected, the parts done, and the time to go, in the words of
//! a progress line.

use crate::estimate::{CostEstimate, duration_words};

/// What a long run's progress is measured in: rays cast so far against the rays its
/// estimate expects (the costs of pixels, and of renders, differ by a millionfold, so their
/// count says little of the time to go), and the parts of it done, for the reader.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gauge {
    /// Rays cast so far (told in batches: a costly pixel's only once it is done).
    pub rays: u64,
    /// What the run was estimated to cost, if it was.
    pub expected: Option<CostEstimate>,
    /// Parts done, of all: pixels of a render, renders of a task.
    pub done: u64,
    pub all: u64,
    /// What a part is: "pixels", "renders".
    pub parts: &'static str,
}

/// A run past this many times its estimated time, with its share of the rays counted
/// [`COUNT_LAG`] times smaller than its share of the time, is past its estimate.
pub const PAST_ESTIMATED_TIME: f64 = 2.0;
/// How far the share of rays counted may lag the share of time before the count is not
/// believed: a costly pixel's rays are told only once it is done, and a few pixels of
/// millions of rays each leave the count far behind the clock (the machine being slower than
/// the estimate measured it moves both alike).
pub const COUNT_LAG: f64 = 20.0;

impl Gauge {
    /// The bar's length and position: rays, when an estimate says how many; else parts.
    pub fn bar(&self) -> (u64, u64) {
        match self.expected {
            Some(expected) => (expected.rays.max(1.0) as u64, self.rays),
            None => (self.all, self.done),
        }
    }

    /// Whether, `seconds` in, the run has gone past its estimate: more rays counted than
    /// expected, or past [`PAST_ESTIMATED_TIME`] times its time with the count far behind
    /// the clock ([`COUNT_LAG`]). Its time to go is then not known.
    pub fn is_past(&self, seconds: f64) -> bool {
        self.expected.is_some_and(|expected| {
            let ray_share = self.rays as f64 / expected.rays.max(1.0);
            let time_share = seconds / expected.seconds.max(1e-9);
            ray_share > 1.0
                || (time_share > PAST_ESTIMATED_TIME && ray_share * COUNT_LAG < time_share)
        })
    }
}

/// A progress line, `seconds` into the run called `what` ("rendering", "lesson02_epsilon:
/// --sweep"): "rendering: 40 % of about 1.2e9 rays (78 % of the pixels) after 12.0 s, about
/// 18.0 s to go". The time to go is [`rest`]'s: the rate so far's, never less than the
/// estimated time leaves; past its estimate ([`Gauge::is_past`]), a run says so, and that its time to go is
/// not known. Without an estimate, the share of the parts done is the progress.
pub fn progress_line(what: &str, gauge: &Gauge, seconds: f64) -> String {
    let share = |done: f64, all: f64| 100.0 * done / all.max(1.0);
    let parts = match gauge.parts {
        "pixels" => format!(
            "{:.0} % of the pixels",
            share(gauge.done as f64, gauge.all as f64)
        ),
        parts => format!("{} of {} {parts}", gauge.done, gauge.all),
    };
    let after = duration_words(seconds);
    let Some(expected) = gauge.expected else {
        return format!("{what}: {parts} after {after}, {}", to_go(gauge, seconds));
    };
    let rays = gauge.rays as f64;
    if gauge.is_past(seconds) {
        return format!(
            "{what}: {rays:.1e} rays counted after {after}, past the estimate ({expected}), \
             {parts} done: the time to go is not known"
        );
    }
    let about = if expected.at_least {
        "at least"
    } else {
        "about"
    };
    format!(
        "{what}: {:.0} % of {about} {:.1e} rays ({parts}) after {after}, {}",
        share(rays, expected.rays),
        expected.rays,
        to_go(gauge, seconds)
    )
}

/// The time to go of a run `seconds` in, as [`progress_line`] says it (and a bar shows it):
/// "about 18.0 s to go", "at least 10.0 s to go", "no ray counted yet", and past its
/// estimate "the time to go is not known".
pub fn to_go(gauge: &Gauge, seconds: f64) -> String {
    let Some(expected) = gauge.expected else {
        let fraction = gauge.done as f64 / gauge.all.max(1) as f64;
        return if gauge.done == 0 {
            format!("no {} finished yet", gauge.parts.trim_end_matches('s'))
        } else {
            format!(
                "about {} to go",
                duration_words(seconds / fraction - seconds)
            )
        };
    };
    let rays = gauge.rays as f64;
    if gauge.is_past(seconds) {
        return "the time to go is not known".to_string();
    }
    if gauge.rays == 0 {
        return "no ray counted yet".to_string();
    }
    let about = if expected.at_least {
        "at least"
    } else {
        "about"
    };
    format!(
        "{about} {} to go",
        duration_words(rest(&expected, rays, seconds))
    )
}

/// The seconds still to go of a run `seconds` in, with `rays` of its `expected` rays counted:
/// the time so far times the rays to go over the rays counted, but never less than what the
/// estimate's own time leaves. The rays come fastest at first, while every thread has rows
/// to take; the costliest rows, one thread each, are often the last ones going (and a
/// costly pixel's rays are counted only once it is done), so the rate so far promises too
/// much. The estimate's time has those rows in it ([`crate::estimate::busiest_thread`]).
pub fn rest(expected: &CostEstimate, rays: f64, seconds: f64) -> f64 {
    let at_rate_so_far = seconds * (expected.rays - rays) / rays;
    at_rate_so_far.max(expected.seconds - seconds)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gauge(rays: u64, expected: Option<(f64, f64, bool)>, done: u64, all: u64) -> Gauge {
        Gauge {
            rays,
            expected: expected.map(|(rays, seconds, at_least)| CostEstimate {
                rays,
                seconds,
                busiest_rays: rays,
                at_least,
                extrapolated: None,
            }),
            done,
            all,
            parts: if all == 200 { "renders" } else { "pixels" },
        }
    }

    /// With an estimate the progress is of rays, and so is the time to go: 40 % of the rays
    /// after 12 s leaves 18 s, whatever share of the pixels is done.
    #[test]
    fn progress_lines_say_how_far_in_rays_and_how_long_to_go() {
        let about = Some((1.0e9, 30.0, false));
        assert_eq!(
            progress_line("rendering", &gauge(400_000_000, about, 78, 100), 12.0),
            "rendering: 40 % of about 1.0e9 rays (78 % of the pixels) after 12.0 s, about \
             18.0 s to go"
        );
        let at_least = Some((1.0e9, 30.0, true));
        assert_eq!(
            progress_line("x: --sweep", &gauge(750_000_000, at_least, 150, 200), 30.0),
            "x: --sweep: 75 % of at least 1.0e9 rays (150 of 200 renders) after 30.0 s, at \
             least 10.0 s to go"
        );
        assert_eq!(
            progress_line("rendering", &gauge(0, about, 0, 100), 5.0),
            "rendering: 0 % of about 1.0e9 rays (0 % of the pixels) after 5.0 s, no ray \
             counted yet"
        );
        // Without an estimate, the share of the parts.
        assert_eq!(
            progress_line("rendering", &gauge(7, None, 40, 100), 12.0),
            "rendering: 40 % of the pixels after 12.0 s, about 18.0 s to go"
        );
        assert_eq!(
            progress_line("rendering", &gauge(0, None, 0, 100), 5.0),
            "rendering: 0 % of the pixels after 5.0 s, no pixel finished yet"
        );
    }

    /// The time to go is the rate so far's, but never less than the estimate's time leaves:
    /// 78 % of the rays after 3 s of a render estimated at 7 minutes (its costliest rows,
    /// one thread each, still going) has about 6.9 minutes to go, not 0.8 s; a run slower
    /// than its estimate goes by its own rate.
    #[test]
    fn the_time_to_go_is_never_less_than_the_estimate_leaves() {
        let estimate = CostEstimate {
            rays: 1.0e9,
            seconds: 420.0,
            busiest_rays: 1.0e9,
            at_least: false,
            extrapolated: None,
        };
        assert!((rest(&estimate, 7.8e8, 3.0) - 417.0).abs() < 1e-9);
        let slow = rest(&estimate, 1.0e8, 100.0);
        assert!((slow - 900.0).abs() < 1e-6, "{slow}");
        let early = gauge(780_000_000, Some((1.0e9, 420.0, false)), 20, 100);
        assert_eq!(to_go(&early, 3.0), "about 7.0 min to go");
        assert_eq!(to_go(&early, 12.0), "about 6.8 min to go");
    }

    /// Past its estimate a run says so and gives no time to go: with more rays counted than
    /// expected, or at over twice its time with the count twenty times further behind.
    #[test]
    fn a_run_past_its_estimate_says_so_and_gives_no_time_to_go() {
        let past = gauge(1_500_000_000, Some((1.0e9, 30.0, false)), 99, 100);
        assert!(past.is_past(40.0));
        assert_eq!(
            progress_line("rendering", &past, 40.0),
            "rendering: 1.5e9 rays counted after 40.0 s, past the estimate (about 1.0e9 rays, \
             about 30.0 s), 99 % of the pixels done: the time to go is not known"
        );
        // 10 s estimated: at 21 s (over twice) a count of under a twentieth of 2.1 is past...
        let lagging = |rays| gauge(rays, Some((1.0e6, 10.0, true)), 78, 100);
        assert!(lagging(100_000).is_past(21.0));
        assert!(!lagging(100_000).is_past(19.0), "not twice the time yet");
        // ... but not one of a fifth, which only says the machine is slower than measured.
        assert!(!lagging(200_000).is_past(21.0));
        assert!(!lagging(1_000_000).is_past(21.0), "all the rays, not more");
        assert!(lagging(1_000_001).is_past(1.0));
        // At the bounds, not yet: exactly twice the time, or a count exactly twenty times
        // behind (an eighth of the rays at two and a half times the time).
        assert!(!lagging(0).is_past(20.0));
        assert!(lagging(0).is_past(20.001));
        let eighth = gauge(1 << 17, Some(((1 << 20) as f64, 10.0, false)), 1, 100);
        assert!(!eighth.is_past(25.0));
        assert!(eighth.is_past(25.001));
        assert!(
            !gauge(10, None, 1, 100).is_past(1e9),
            "no estimate, nothing to be past"
        );
        assert_eq!(gauge(5, Some((1e3, 1.0, false)), 1, 9).bar(), (1000, 5));
        assert_eq!(gauge(5, None, 1, 9).bar(), (9, 1));
    }
}
