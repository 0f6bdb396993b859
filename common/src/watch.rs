//! What `--explain` ([`crate::explain`]) is told of each query a tracer makes of the scene,
//! while it watches one pixel: [`crate::scene::Scene`]'s nearest-hit and shadow queries, and
//! [`crate::stats::RayStats::not_cast`], call in here when
//! [`crate::stats::RayStats::observed`] is set (never in a render). Each thread has its own
//! watch: it either records every query, as asked and as answered (up to a bound, past which
//! every branch ends at once), or replays the pixel with one query's answer replaced and the
//! light through every other ray cut off. The scene asks the watch before it casts a query
//! ([`ask_cast`], [`ask_shadow`]), so that a query the watch answers itself is never
//! intersected, and tells it afterwards what the others found ([`tell_cast`],
//! [`tell_shadow`]). A ray not cast counts as a query here: its answer is the light the
//! lesson gives it instead.

use std::cell::RefCell;
use std::rc::Rc;

use glam::Vec3;

use crate::geometry::Hit;
use crate::material::MaterialId;
use crate::object::ObjectId;
use crate::ray::Ray;

/// Why a ray a bounce would spawn is not cast ([`crate::stats::RayStats::not_cast`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NotCast {
    /// It would pass a depth limit.
    OutOfDepth,
    /// Its branch would carry less than the minimum weight.
    BelowMinWeight,
    /// The bounce would weigh it by exactly 0 (R = 0 where both sides have the same index,
    /// T = 0, a black tint): whatever it found, it would add nothing.
    ZeroWeight,
}

/// What a query answers, when a replay replaces it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Answer {
    /// A nearest-hit query finds a black matte surface; a ray not cast brings back black.
    Black,
    /// A nearest-hit query finds nothing; the ray escapes. A ray not cast brings back 1.
    Escape,
    /// A shadow query finds its light blocked.
    Block,
    /// A shadow query finds its light clear.
    Unblock,
    /// The query answers as itself.
    Keep,
}

/// What this thread's queries are told to do.
pub(crate) enum Watch {
    /// Write down every query, as asked and as answered.
    Record(Record),
    /// Answer query number `query` with `answer` (nearest hits with material `black`), and
    /// every query that is neither in its subtree nor one of its ancestors with no light (a
    /// nearest-hit query finds the black surface, a shadow query finds its light blocked, a
    /// ray not cast brings back black), so
    /// that only the light that passes through `query` reaches the pixel. `ends[i]` is where
    /// the subtree of query `i` ends (depth first, the queries after `i` up to one no deeper).
    /// Queries from the black surface itself are not counted: they are not in the record.
    Replace {
        query: usize,
        answer: Answer,
        black: MaterialId,
        ends: Rc<[usize]>,
        seen: usize,
    },
}

pub(crate) struct Record {
    pub(crate) entries: Vec<Entry>,
    /// Total internal reflections counted so far, to tell which ray met one.
    tir_seen: u64,
    /// The most entries it holds. Past them it grows no more: every further query is only
    /// counted, in `cut`, and answered at once with no light (a miss, a blocked light), so
    /// that its branch ends there and the trace soon after. A tree whose rays grow as 2 to
    /// the power of the depth is thus refused in about the time of its first `most` rays.
    most: usize,
    /// The queries (and rays not cast) asked past `most`.
    pub(crate) cut: usize,
}

/// One query, or a ray a bounce spawned but did not cast.
#[derive(Clone, Debug)]
pub(crate) struct Entry {
    pub(crate) ray: Ray,
    pub(crate) found: Found,
    /// It met a surface beyond the critical angle.
    pub(crate) tir: bool,
}

/// What a query found.
#[derive(Clone, Debug)]
pub(crate) enum Found {
    Hit(Box<Hit>),
    Nothing,
    Light(Vec3),
    NotCast(NotCast),
}

thread_local! {
    static WATCH: RefCell<Option<Watch>> = const { RefCell::new(None) };
}

/// The object a replaced hit says it belongs to: none of the scene's, so that no query
/// mistakes a later ray for one leaving it.
pub(crate) const NO_OBJECT: ObjectId = ObjectId::Sphere(u32::MAX);

/// Asked by [`crate::scene::Scene::cast`] before it casts `ray`: `Some(answer)` when the
/// watch answers the query itself, so that nothing is intersected (a replay's replaced
/// query, a recording already full); `None` when the scene is to cast it and then tell
/// [`tell_cast`] what it found.
#[cold]
#[inline(never)]
pub(crate) fn ask_cast(ray: &Ray) -> Option<Option<Hit>> {
    WATCH.with_borrow_mut(|watch| match watch {
        // Past its bound a recording ends every branch at once: a miss, which asks nothing on.
        Some(Watch::Record(record)) => record.cut_off().then_some(None),
        Some(Watch::Replace {
            query,
            answer,
            black,
            ends,
            seen,
        }) => {
            // (Its normal faces the ray, as a hit's would; facing away it would change
            // nothing, since a black surface reflects no light and its shadow rays are never
            // counted (`NO_OBJECT`): an equivalent mutant.)
            let black_hit = || Hit {
                t: 1.0,
                point: ray.at(1.0),
                normal: -ray.dir,
                local: Vec3::ZERO,
                object: NO_OBJECT,
                material: *black,
                media_on_arrival: None,
            };
            if ray.from == Some(NO_OBJECT) {
                return Some(None);
            }
            let index = *seen;
            *seen += 1;
            if index == *query && *answer == Answer::Keep
                || index != *query && passes_light(index, *query, ends)
            {
                return None;
            }
            // Replaced: its subtree is never cast now, so count on after it. (A query past the
            // record cannot come, as replays cast no ray the record does not hold.)
            *seen = ends.get(index).copied().unwrap_or(*seen);
            match answer {
                Answer::Escape if index == *query => Some(None),
                _ => Some(Some(black_hit())),
            }
        }
        None => None,
    })
}

/// Told by [`crate::scene::Scene::cast`], with the total internal reflections counted so far,
/// what a query [`ask_cast`] let through found: a recording writes it down.
#[cold]
#[inline(never)]
pub(crate) fn tell_cast(ray: &Ray, hit: &Option<Hit>, tir_count: u64) {
    WATCH.with_borrow_mut(|watch| {
        if let Some(Watch::Record(record)) = watch {
            record.notice_tir(tir_count);
            let found = hit
                .clone()
                .map_or(Found::Nothing, |h| Found::Hit(Box::new(h)));
            record.push(ray, found);
        }
    });
}

/// Asked by [`crate::scene::Scene::occluded`] and [`crate::scene::Scene::transmittance`]
/// before they cast `ray`: `Some(through)`, the fraction of the light let through, when the
/// watch answers the query itself; `None` when the scene is to cast it and then tell
/// [`tell_shadow`] what it let through.
#[cold]
#[inline(never)]
pub(crate) fn ask_shadow(ray: &Ray) -> Option<Vec3> {
    WATCH.with_borrow_mut(|watch| match watch {
        Some(Watch::Record(record)) => record.cut_off().then_some(Vec3::ZERO),
        Some(Watch::Replace {
            query,
            answer,
            ends,
            seen,
            ..
        }) => {
            if ray.from == Some(NO_OBJECT) {
                return Some(Vec3::ZERO);
            }
            let index = *seen;
            *seen += 1;
            // Darkening the shadow rays off the way of the light through `query` (the first
            // arm) changes no difference that a weight or a contribution is, in exact
            // arithmetic: such a ray lights both traces of the difference alike. It keeps the
            // two traces small, so that their difference is exact to its own rounding; so
            // `false` for that guard is an equivalent mutant but for rounding, and so is `<=`
            // for either `<` of `passes_light`, which only moves the query next to a subtree
            // in or out of the way. The second guard is reached by no other shadow ray on the
            // way (shadow rays are leaves, never ancestors): `false` for it is equivalent.
            match answer {
                _ if index != *query && !passes_light(index, *query, ends) => Some(Vec3::ZERO),
                _ if index != *query => None,
                Answer::Keep => None,
                Answer::Block => Some(Vec3::ZERO),
                _ => Some(Vec3::ONE),
            }
        }
        None => None,
    })
}

/// Told by [`crate::scene::Scene::occluded`] and [`crate::scene::Scene::transmittance`] what
/// a query [`ask_shadow`] let through found, the fraction of the light let through: a
/// recording writes it down.
#[cold]
#[inline(never)]
pub(crate) fn tell_shadow(ray: &Ray, through: Vec3, tir_count: u64) {
    WATCH.with_borrow_mut(|watch| {
        if let Some(Watch::Record(record)) = watch {
            record.notice_tir(tir_count);
            record.push(ray, Found::Light(through));
        }
    });
}

/// Whether query `index` lies on the way of the light through `query`: it is `query`'s
/// ancestor, or in its subtree.
pub(crate) fn passes_light(index: usize, query: usize, ends: &[usize]) -> bool {
    let ancestor = index < query && query < ends.get(index).copied().unwrap_or(0);
    let descendant = query < index && index < ends[query];
    ancestor || descendant
}

/// Told by [`crate::stats::RayStats::not_cast`], with `light`, what the lesson has the ray
/// bring back instead: records it, or replaces it as a query's answer is replaced. (The
/// black surface is matte: no ray not cast leaves it, so none needs telling apart.)
#[cold]
#[inline(never)]
pub(crate) fn watch_not_cast(ray: &Ray, why: NotCast, light: Vec3, tir_count: u64) -> Vec3 {
    WATCH.with_borrow_mut(|watch| match watch {
        Some(Watch::Record(record)) => {
            // Past the bound, a ray not cast is only counted: it ends its branch anyway.
            if !record.cut_off() {
                record.notice_tir(tir_count);
                record.push(ray, Found::NotCast(why));
            }
            light
        }
        Some(Watch::Replace {
            query,
            answer,
            ends,
            seen,
            ..
        }) => {
            let index = *seen;
            *seen += 1;
            // A ray not cast is a leaf, never an ancestor: off the way of `query`'s light
            // unless it is `query`. As for shadow rays, darkening those off the way (the
            // first guard) changes no difference but for rounding, and the second guard is
            // reached by none on the way but `query`: `false` for either is equivalent.
            match answer {
                _ if index != *query && !passes_light(index, *query, ends) => Vec3::ZERO,
                _ if index != *query => light,
                Answer::Keep => light,
                Answer::Escape | Answer::Unblock => Vec3::ONE,
                Answer::Black | Answer::Block => Vec3::ZERO,
            }
        }
        None => light,
    })
}

impl Record {
    /// An empty record of at most `most` entries.
    pub(crate) fn within(most: usize) -> Record {
        Record {
            entries: Vec::new(),
            tir_seen: 0,
            most,
            cut: 0,
        }
    }

    /// True, counting the query as cut, once the record holds its `most` entries.
    fn cut_off(&mut self) -> bool {
        let full = self.entries.len() >= self.most;
        self.cut += usize::from(full);
        full
    }

    /// True when some query came past the bound: the tree has more than `most` entries.
    pub(crate) fn overflowed(&self) -> bool {
        self.cut > 0
    }

    fn push(&mut self, ray: &Ray, found: Found) {
        self.entries.push(Entry {
            ray: *ray,
            found,
            tir: false,
        });
    }

    /// A total internal reflection is counted by a lesson right after the query that found
    /// the surface, before any other (the refracted direction is its first question), so a
    /// new count belongs to the latest query.
    pub(crate) fn notice_tir(&mut self, tir_count: u64) {
        if tir_count > self.tir_seen {
            self.tir_seen = tir_count;
            if let Some(last) = self.entries.iter_mut().rev().find(|e| e.is_query()) {
                last.tir = true;
            }
        }
    }
}

impl Entry {
    /// False for a ray not cast.
    pub(crate) fn is_query(&self) -> bool {
        !matches!(self.found, Found::NotCast(_))
    }
}

/// Starts watching this thread's queries.
pub(crate) fn start(watch: Watch) {
    WATCH.set(Some(watch));
}

/// Stops watching, and hands the watch back.
pub(crate) fn stop() -> Option<Watch> {
    WATCH.take()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn light_passes_through_a_ray_from_its_ancestors_and_to_its_subtree() {
        // Query 0 holds 1..4 (1 holds 2, 3), then 4 on its own.
        let ends = [5, 4, 3, 4, 5];
        assert!(
            passes_light(0, 2, &ends) && passes_light(1, 2, &ends),
            "ancestors"
        );
        assert!(!passes_light(3, 2, &ends), "a sibling after");
        assert!(!passes_light(2, 3, &ends), "a sibling before");
        assert!(
            passes_light(2, 1, &ends) && passes_light(3, 1, &ends),
            "the subtree"
        );
        assert!(!passes_light(4, 1, &ends) && !passes_light(1, 4, &ends));
        assert!(!passes_light(5, 0, &ends), "past the end of the subtree");
    }

    #[test]
    fn a_full_record_grows_no_more_and_ends_every_branch_at_once() {
        let ray = Ray::camera(Vec3::ZERO, Vec3::Z);
        start(Watch::Record(Record::within(2)));
        assert!(ask_cast(&ray).is_none(), "cast it");
        tell_cast(&ray, &None, 0);
        assert_eq!(ask_shadow(&ray), None, "cast it");
        tell_shadow(&ray, Vec3::ONE, 0);
        assert!(matches!(ask_cast(&ray), Some(None)), "full: a miss");
        assert_eq!(
            ask_shadow(&ray),
            Some(Vec3::ZERO),
            "full: the light blocked"
        );
        let light = Vec3::splat(0.5);
        assert_eq!(watch_not_cast(&ray, NotCast::OutOfDepth, light, 0), light);
        let Some(Watch::Record(record)) = stop() else {
            panic!("a record");
        };
        assert_eq!((record.entries.len(), record.cut), (2, 3));
        assert!(record.overflowed());
        assert!(!Record::within(2).overflowed());
    }
}
