//! What `--explain` ([`crate::explain`]) is told of each query a tracer makes of the scene,
//! while it watches one pixel: [`crate::scene::Scene`]'s nearest-hit and shadow queries, and
//! [`crate::stats::RayStats::not_cast`], call in here when
//! [`crate::stats::RayStats::observed`] is set (never in a render). Each thread has its own
//! watch: it either records every query, as asked and as answered, or replays the pixel with
//! one query's answer replaced and the light through every other ray cut off. A ray not cast
//! counts as a query here: its answer is the light the lesson gives it instead.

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

#[derive(Default)]
pub(crate) struct Record {
    pub(crate) entries: Vec<Entry>,
    /// Total internal reflections counted so far, to tell which ray met one.
    tir_seen: u64,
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

/// Told by [`crate::scene::Scene::cast`], with the total internal reflections counted so far:
/// records or replaces its answer, `hit`.
#[cold]
#[inline(never)]
pub(crate) fn watch_cast(ray: &Ray, hit: &mut Option<Hit>, tir_count: u64) {
    let answer = WATCH.with_borrow_mut(|watch| match watch {
        Some(Watch::Record(record)) => {
            record.notice_tir(tir_count);
            let found = hit
                .clone()
                .map_or(Found::Nothing, |h| Found::Hit(Box::new(h)));
            record.push(ray, found);
            None
        }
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
    });
    // `Some(answer)` replaces the hit; `None` keeps it.
    if let Some(answer) = answer {
        *hit = answer;
    }
}

/// Told by [`crate::scene::Scene::occluded`] and [`crate::scene::Scene::transmittance`]:
/// records or replaces the fraction of the light let through.
#[cold]
#[inline(never)]
pub(crate) fn watch_shadow(ray: &Ray, through: Vec3, tir_count: u64) -> Vec3 {
    WATCH.with_borrow_mut(|watch| match watch {
        Some(Watch::Record(record)) => {
            record.notice_tir(tir_count);
            record.push(ray, Found::Light(through));
            through
        }
        Some(Watch::Replace {
            query,
            answer,
            ends,
            seen,
            ..
        }) => {
            if ray.from == Some(NO_OBJECT) {
                return Vec3::ZERO;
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
                _ if index != *query && !passes_light(index, *query, ends) => Vec3::ZERO,
                _ if index != *query => through,
                Answer::Keep => through,
                Answer::Block => Vec3::ZERO,
                _ => Vec3::ONE,
            }
        }
        None => through,
    })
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
            record.notice_tir(tir_count);
            record.push(ray, Found::NotCast(why));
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
            // unless it is `query`.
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
}
