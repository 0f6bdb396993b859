//! What measuring a pixel's tree costs: the shape of the record (each ray's subtree and
//! parent, found in one pass), the rays the replays will cast, known before they start, and
//! the progress of a measuring long enough to be reported.

use std::time::{Duration, Instant};

use crate::progress::{Progress, SHOW_AFTER};
use crate::render::{PROGRESS_AFTER, PROGRESS_EVERY, duration_words};
use crate::watch::{Entry, Found};

/// What measuring a tree cost, and what it was estimated to cost before it started.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Measuring {
    /// The rays of the tree (cast or not): each is measured by four replays of the pixel.
    pub queries: usize,
    /// The rays the replays were to cast, estimated from the record before they started
    /// ([`replay_rays`]).
    pub estimated_rays: u64,
    /// The rays they cast: each looked at the whole scene. (A query a replay answers itself
    /// looks at nothing, and is not counted.)
    pub rays_cast: u64,
}

/// Where the subtree of each entry ends, depth first: `ends[k]` is the first entry after `k`
/// no deeper than it (or the number of entries). One pass, with a stack of the entries whose
/// subtree is still open.
pub(crate) fn subtree_ends(entries: &[Entry]) -> Vec<usize> {
    let mut ends = vec![entries.len(); entries.len()];
    let mut open: Vec<usize> = Vec::new();
    for (j, entry) in entries.iter().enumerate() {
        while let Some(&k) = open.last() {
            if entries[k].ray.depth < entry.ray.depth {
                break;
            }
            ends[k] = j;
            open.pop();
        }
        open.push(j);
    }
    ends
}

/// The parent of each entry: the latest entry before it, one level shallower, that hit a
/// surface (`None` for the camera ray). One pass, with the latest hit at each depth.
pub(crate) fn parents(entries: &[Entry]) -> Vec<Option<usize>> {
    let mut latest_hit: Vec<Option<usize>> = Vec::new();
    let mut parents = Vec::with_capacity(entries.len());
    for (i, entry) in entries.iter().enumerate() {
        let depth = entry.ray.depth as usize;
        let parent = depth
            .checked_sub(1)
            .and_then(|d| latest_hit.get(d).copied().flatten());
        parents.push(if i == 0 { None } else { parent });
        if matches!(entry.found, Found::Hit(_)) {
            if latest_hit.len() <= depth {
                latest_hit.resize(depth + 1, None);
            }
            latest_hit[depth] = Some(i);
        }
    }
    parents
}

/// The rays the four replays of every entry will cast, from the record's shape alone. A
/// replay casts only the queries on the way of the light through its entry, and answers every
/// other itself: each of the four casts the entry's ancestors, and the one that keeps the
/// entry's answer casts the entry and its subtree too. (Rays not cast are never cast.)
pub(crate) fn replay_rays(entries: &[Entry], ends: &[usize]) -> Vec<u64> {
    // Queries up to each entry, so that a subtree's are one subtraction.
    let mut before = Vec::with_capacity(entries.len() + 1);
    before.push(0u64);
    for entry in entries {
        before.push(before.last().copied().unwrap_or(0) + u64::from(entry.is_query()));
    }
    // The ancestors of `j` are the entries whose subtree is still open at `j`, as
    // `subtree_ends` finds them; those that are queries are cast.
    let mut open: Vec<usize> = Vec::new();
    let mut open_queries = 0u64;
    let mut rays = Vec::with_capacity(entries.len());
    for (j, entry) in entries.iter().enumerate() {
        while let Some(&k) = open.last() {
            if entries[k].ray.depth < entry.ray.depth {
                break;
            }
            open_queries -= u64::from(entries[k].is_query());
            open.pop();
        }
        rays.push(4 * open_queries + before[ends[j]] - before[j]);
        open.push(j);
        open_queries += u64::from(entry.is_query());
    }
    rays
}

/// Says how far a long measuring has got: a bar on a terminal, else a line every
/// [`PROGRESS_EVERY`] once it has run [`PROGRESS_AFTER`], as a render does; nothing for one
/// not reported (a click, a test) or without progress (`--quiet`).
pub(crate) struct Reporter {
    name: Option<&'static str>,
    total: u64,
    start: Instant,
    next_line: Duration,
    bar: Option<Progress>,
}

impl Reporter {
    /// For a measuring of `total` rays estimated at `seconds`, reported under a lesson's name
    /// (`None`: silent), with its progress or not. One estimated past [`SHOW_AFTER`] is said
    /// on stderr before it starts.
    pub(crate) fn new(
        report: Option<(&'static str, bool)>,
        pixel: (u32, u32),
        total: u64,
        seconds: f64,
    ) -> Reporter {
        let report = report.filter(|_| seconds > SHOW_AFTER.as_secs_f64());
        if let Some((name, _)) = report {
            crate::note!(
                "{name}: --explain {},{}: measuring the pixel's tree will cast about {:.1e} \
                 rays, about {}",
                pixel.0,
                pixel.1,
                total as f64,
                duration_words(seconds)
            );
        }
        let name = report.and_then(|(name, progress)| progress.then_some(name));
        let bar = name
            .filter(|_| crate::progress::enabled())
            .map(|_| Progress::new("measuring", total));
        Reporter {
            name,
            total,
            start: Instant::now(),
            next_line: PROGRESS_AFTER,
            bar,
        }
    }

    /// `done` of the rays are cast. (What it says is seen only on stderr, and when, only in
    /// time: [`Reporter::line_at`] is the part a test can see.)
    pub(crate) fn set(&mut self, done: u64) {
        if let Some(bar) = &mut self.bar {
            bar.set(done);
            return;
        }
        if let Some(line) = self.line_at(done, self.start.elapsed()) {
            crate::note!("{line}");
        }
    }

    /// The progress line due `elapsed` after the start with `done` of the rays cast, if one
    /// is: the first after [`PROGRESS_AFTER`], then one every [`PROGRESS_EVERY`].
    fn line_at(&mut self, done: u64, elapsed: Duration) -> Option<String> {
        let name = self.name?;
        if elapsed < self.next_line {
            return None;
        }
        self.next_line = elapsed + PROGRESS_EVERY;
        let line = progress_line(done, self.total, elapsed.as_secs_f64());
        Some(format!("{name}: {line}"))
    }
}

/// "measuring: 40 % of the rays after 12.0 s, about 18.0 s to go".
pub(crate) fn progress_line(done: u64, total: u64, seconds: f64) -> String {
    let fraction = done as f64 / total.max(1) as f64;
    let to_go = if done == 0 {
        "no ray measured yet".to_string()
    } else {
        format!(
            "about {} to go",
            duration_words((seconds / fraction - seconds).max(0.0))
        )
    };
    format!(
        "measuring: {:.0} % of the rays after {}, {to_go}",
        100.0 * fraction,
        duration_words(seconds)
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Hit;
    use crate::material::MaterialId;
    use crate::object::ObjectId;
    use crate::ray::{Ray, RayKind};
    use crate::watch::NotCast;
    use glam::Vec3;

    /// An entry at `depth` that found `found`: `h` a hit, `m` nothing, `s` a light, `n` not
    /// cast.
    fn entry(depth: u32, found: char) -> Entry {
        let mut ray = Ray::camera(Vec3::ZERO, Vec3::Z);
        ray.depth = depth;
        ray.kind = if depth == 0 {
            RayKind::Camera
        } else {
            RayKind::Reflection
        };
        let hit = Hit {
            t: 1.0,
            point: Vec3::Z,
            normal: -Vec3::Z,
            local: Vec3::ZERO,
            object: ObjectId::Sphere(0),
            material: MaterialId(0),
            media_on_arrival: None,
        };
        let found = match found {
            'h' => Found::Hit(Box::new(hit)),
            'm' => Found::Nothing,
            's' => Found::Light(Vec3::ONE),
            _ => Found::NotCast(NotCast::OutOfDepth),
        };
        Entry {
            ray,
            found,
            tir: false,
        }
    }

    /// The camera ray hits (0); a shadow ray (1); a reflection hits (2), with a shadow ray (3)
    /// and a ray not cast (4); a refraction hits (5), with a ray that escapes (6).
    fn tree() -> Vec<Entry> {
        [
            (0, 'h'),
            (1, 's'),
            (1, 'h'),
            (2, 's'),
            (2, 'n'),
            (1, 'h'),
            (2, 'm'),
        ]
        .map(|(depth, found)| entry(depth, found))
        .into()
    }

    #[test]
    fn each_subtree_ends_at_the_next_entry_no_deeper() {
        assert_eq!(subtree_ends(&tree()), [7, 2, 5, 4, 5, 7, 7]);
        assert_eq!(subtree_ends(&[]), Vec::<usize>::new());
    }

    #[test]
    fn a_parent_is_the_latest_hit_one_level_up() {
        let parents = parents(&tree());
        assert_eq!(
            parents,
            [None, Some(0), Some(0), Some(2), Some(2), Some(0), Some(5)]
        );
    }

    #[test]
    fn replays_cast_each_entry_s_ancestors_four_times_and_its_subtree_once() {
        let entries = tree();
        let rays = replay_rays(&entries, &subtree_ends(&entries));
        // 0: no ancestor, a subtree of 6 queries (the ray not cast is none); 1: the camera
        // ray four times, itself; 2: the same, with its shadow ray; 3: 0 and 2 four times,
        // itself; 4: the same, not itself; 5: 0 four times, itself and 6; 6: 0 and 5 four
        // times, itself.
        assert_eq!(rays, [6, 5, 6, 9, 8, 6, 9]);
    }

    #[test]
    fn a_progress_line_says_the_share_of_rays_and_the_time_to_go() {
        assert_eq!(
            progress_line(40, 100, 12.0),
            "measuring: 40 % of the rays after 12.0 s, about 18.0 s to go"
        );
        assert_eq!(
            progress_line(0, 100, 3.0),
            "measuring: 0 % of the rays after 3.0 s, no ray measured yet"
        );
        assert_eq!(
            progress_line(120, 100, 3.0),
            "measuring: 120 % of the rays after 3.0 s, about 0.0 s to go"
        );
    }

    #[test]
    fn a_long_measuring_says_how_far_it_has_got_after_a_while_then_every_few_seconds() {
        let mut reporter = Reporter {
            name: Some("lesson"),
            total: 100,
            start: Instant::now(),
            next_line: PROGRESS_AFTER,
            bar: None,
        };
        let at = |seconds: f32| PROGRESS_AFTER.mul_f32(seconds / 3.0);
        assert_eq!(reporter.line_at(10, at(2.9)), None, "not yet");
        let first = reporter.line_at(40, PROGRESS_AFTER).unwrap();
        assert!(
            first.starts_with("lesson: measuring: 40 % of the rays"),
            "{first}"
        );
        let every = PROGRESS_AFTER + PROGRESS_EVERY;
        assert_eq!(reporter.line_at(50, every - Duration::from_millis(1)), None);
        assert!(reporter.line_at(60, every).unwrap().contains("60 %"));
        let mut silent = Reporter {
            name: None,
            ..reporter
        };
        assert_eq!(
            silent.line_at(90, every + PROGRESS_EVERY),
            None,
            "a click's"
        );
    }
}
