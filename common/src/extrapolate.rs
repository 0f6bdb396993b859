//! The cost of a render too deep for the estimate's ray budget, judged from the same render at
//! lower depth limits.
//!
//! Where a sample's tree outgrows [`Budget::rays`] the estimate can only say "at least", and
//! lesson 06's default scene at 32x18 and `--max-depth 63` casts 250 times what that says. A
//! lesson with a depth limit ([`crate::lesson::Lesson::with_depth_limit`]) is then estimated at
//! lower limits, each within a [`TRIAL_SHARE`]th of the budget and from the first pass alone
//! (the same pixels at every depth, so that two trials differ by the tree alone, not by where
//! a refinement happened to stop): the deepest whole one is found by halving, and with two
//! more, [`spacing`] bounces apart each, it gives how the tree grows. What a render casts past
//! a depth grows by about the same factor each bounce (a diamond's internal reflections
//! splitting again and again), until the rays stop branching and the tree saturates; so the
//! differences between the three are taken as a geometric series, summed out to the real
//! limit. A refined estimate at the deepest whole depth (which finds small costly objects a
//! first pass misses) sets the level, and the result is never below the "at least" the real
//! limit gave. Where refining finds more than [`FIRST_PASS_SEES`] times what the first pass
//! saw, the growth of what it found is not in the fit (a cluster of small glass balls at depth
//! 32 was extrapolated at a hundredth of its rays), and the estimate stays "at least".

use crate::estimate::{Budget, CostEstimate, Extrapolated};

/// Each trial at a lower depth may cast this share of the budget (one over it): the search
/// takes about eight of them, so that they cast about as much as the budget.
pub const TRIAL_SHARE: u64 = 8;

/// The estimate that sets the level of the extrapolation, refined as the real one is, may cast
/// this share of the budget (one over it).
pub const ANCHOR_SHARE: u64 = 4;

/// While the refined estimate is at most this many times the first pass's, the first pass saw
/// what costs, and its growth is the render's.
pub const FIRST_PASS_SEES: f64 = 2.0;

/// How many bounces apart the three depths of the fit are, below the deepest whole one,
/// `deepest`: an even number (a ray tree that alternates reflection and refraction grows
/// unevenly from one depth to the next), a tenth of `deepest` or so; `None` below 4.
pub fn spacing(deepest: u32) -> Option<u32> {
    (deepest >= 4).then(|| (2 * (deepest / 20)).clamp(2, deepest / 2 / 2 * 2))
}

/// The rays at depth `depth`, from three estimates `rays` at depths `step` apart ending at
/// `deepest`: the last plus the differences continued as a geometric series (or as flat, when
/// the tree stopped growing).
pub fn continue_series(rays: [f64; 3], deepest: u32, step: u32, depth: u32) -> f64 {
    let [r0, r1, r2] = rays;
    let (first, last) = (r1 - r0, r2 - r1);
    if last <= 0.0 || first <= 0.0 {
        return r2;
    }
    let ratio = last / first;
    let steps = (depth - deepest) as f64 / step as f64;
    if (ratio - 1.0).abs() < 1e-9 {
        r2 + last * steps
    } else {
        r2 + last * ratio * (ratio.powf(steps) - 1.0) / (ratio - 1.0)
    }
}

/// The estimate of a render at depth limit `depth`, whose own estimate `at_depth` ran out of
/// rays: extrapolated from `estimate_at(d, budget)` at lower limits `d` (`None` where the
/// lesson cannot go that low), each within a [`TRIAL_SHARE`]th of `budget` and unrefined, and
/// set to the level of a refined one within an [`ANCHOR_SHARE`]th. `at_depth` as it is when no
/// lower estimate is whole or there are too few to fit.
pub fn extrapolate(
    depth: u32,
    at_depth: CostEstimate,
    budget: Budget,
    mut estimate_at: impl FnMut(u32, Budget) -> Option<CostEstimate>,
) -> CostEstimate {
    let trial = Budget {
        rays: (budget.rays / TRIAL_SHARE).max(1),
        refinements: 0,
        ..budget
    };
    // The deepest whole estimate below `depth`, by halving: `cut` is always a depth whose
    // estimate ran out, `whole` one whose estimate did not.
    let (mut whole, mut cut) = (None, depth);
    let mut low = 0;
    while low < cut {
        let middle = low + (cut - low) / 2;
        let Some(estimate) = estimate_at(middle, trial) else {
            return at_depth;
        };
        if estimate.at_least {
            cut = middle;
        } else {
            whole = Some((middle, estimate));
            low = middle + 1;
        }
    }
    let Some((deepest, last)) = whole else {
        return at_depth;
    };
    let Some(step) = spacing(deepest) else {
        return at_depth;
    };
    let mut rays = [0.0, 0.0, last.rays];
    for (i, d) in [(0, deepest - 2 * step), (1, deepest - step)] {
        match estimate_at(d, trial) {
            Some(estimate) if !estimate.at_least => rays[i] = estimate.rays,
            _ => return at_depth,
        }
    }
    // The trials sample the same pixels at every depth, so that their differences are of the
    // tree alone; the refined sample (which finds small costly objects) at the deepest of
    // them sets the level.
    let anchor = Budget {
        rays: (budget.rays / ANCHOR_SHARE).max(1),
        ..budget
    };
    let level = match estimate_at(deepest, anchor) {
        Some(refined) if !refined.at_least && last.rays > 0.0 => refined.rays / last.rays,
        _ => 1.0,
    };
    // Refining found far more than the first pass saw (small costly objects between its
    // samples, as a cluster of small glass balls): how those trees grow is not in the first
    // pass's differences, and refined estimates differ by where refining stopped, not by the
    // tree alone. Only the "at least" is known.
    if level > FIRST_PASS_SEES {
        return at_depth;
    }
    let extrapolated = (level * continue_series(rays, deepest, step, depth)).max(at_depth.rays);
    // The rays past the deepest whole estimate grow in the few pixels that trap light the
    // longest, so they all fall to one thread: its time grows by all of them, at the rate
    // the deepest whole estimate ran at.
    let busiest_rays = last.busiest_rays + (extrapolated - last.rays).max(0.0);
    CostEstimate {
        rays: extrapolated,
        seconds: last.seconds / last.busiest_rays.max(1.0) * busiest_rays,
        busiest_rays,
        at_least: false,
        extrapolated: Some(Extrapolated {
            from: deepest - 2 * step,
            to: deepest,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::estimate::ESTIMATE_BUDGET;

    /// A render whose tree grows `growth` times a bounce from one ray, of `rays(d)` rays at
    /// depth limit `d`; its estimate is whole within the budget, else says at least the budget.
    fn estimate_of(rays: impl Fn(u32) -> f64) -> impl FnMut(u32, Budget) -> Option<CostEstimate> {
        move |d, budget| {
            let all = rays(d);
            let at_least = all > budget.rays as f64;
            Some(CostEstimate {
                rays: all.min(budget.rays as f64),
                seconds: all.min(budget.rays as f64) * 1e-6,
                busiest_rays: all.min(budget.rays as f64),
                at_least,
                extrapolated: None,
            })
        }
    }

    fn geometric(growth: f64) -> impl Fn(u32) -> f64 {
        move |d| (growth.powi(d as i32 + 1) - 1.0) / (growth - 1.0)
    }

    #[test]
    fn a_geometric_tree_is_extrapolated_to_its_depth() {
        for growth in [1.1, 1.3, 2.0] {
            let rays = geometric(growth);
            let depth = (ESTIMATE_BUDGET.rays as f64).ln() / growth.ln() + 10.0;
            let depth = depth as u32;
            let mut estimate = estimate_of(&rays);
            let at_depth = estimate(depth, ESTIMATE_BUDGET).unwrap();
            assert!(at_depth.at_least);
            let extrapolated = extrapolate(depth, at_depth, ESTIMATE_BUDGET, estimate);
            let ratio = extrapolated.rays / rays(depth);
            assert!((0.99..1.01).contains(&ratio), "{growth}: {extrapolated:?}");
            let used = extrapolated.extrapolated.expect("extrapolated");
            assert!(used.to < depth && rays(used.to) <= ESTIMATE_BUDGET.rays as f64 / 8.0);
            assert!(
                rays(used.to + 1) > ESTIMATE_BUDGET.rays as f64 / 8.0,
                "the deepest"
            );
            assert!(!extrapolated.at_least);
        }
    }

    /// The rays past the deepest whole estimate are taken to fall to one thread (they grow
    /// in the few pixels that trap light longest): where the whole estimates shared their rays
    /// between two threads, the extrapolated time is half the whole estimate's rays and all
    /// the rest, at the same rate.
    #[test]
    fn the_extrapolated_rays_fall_to_one_thread() {
        let rays = geometric(1.3);
        let mut two_threads = |d: u32, budget: Budget| {
            let all = rays(d).min(budget.rays as f64);
            Some(CostEstimate {
                rays: all,
                seconds: all / 2.0 * 1e-6,
                busiest_rays: all / 2.0,
                at_least: rays(d) > budget.rays as f64,
                extrapolated: None,
            })
        };
        let at_depth = two_threads(80, ESTIMATE_BUDGET).unwrap();
        let extrapolated = extrapolate(80, at_depth, ESTIMATE_BUDGET, &mut two_threads);
        let last = rays(extrapolated.extrapolated.unwrap().to);
        let busiest = last / 2.0 + (extrapolated.rays - last);
        assert!((extrapolated.busiest_rays / busiest - 1.0).abs() < 1e-9);
        assert!((extrapolated.seconds / (busiest * 1e-6) - 1.0).abs() < 1e-9);
        assert!(extrapolated.seconds > 0.99 * extrapolated.rays * 1e-6);
    }

    /// The refined estimate sets the level: where refining finds twice what the first pass
    /// sees (a small costly object between its samples), the extrapolation is twice as high.
    #[test]
    fn the_refined_estimate_sets_the_level() {
        let rays = geometric(1.3);
        let mut first_pass = estimate_of(&rays);
        let at_depth = first_pass(80, ESTIMATE_BUDGET).unwrap();
        let plain = extrapolate(80, at_depth, ESTIMATE_BUDGET, &mut first_pass);
        let mut unrefined = estimate_of(&rays);
        let doubled = extrapolate(80, at_depth, ESTIMATE_BUDGET, |d, budget| {
            let seen = unrefined(d, budget)?;
            let found = if budget.refinements > 0 { 2.0 } else { 1.0 };
            Some(CostEstimate {
                rays: seen.rays * found,
                ..seen
            })
        });
        let ratio = doubled.rays / plain.rays;
        assert!(
            (1.999..2.001).contains(&ratio),
            "{doubled:?} against {plain:?}"
        );
    }

    /// Where refining finds more than twice what the first pass sees, the first pass's growth
    /// is not the render's: the "at least" stays. Twice is still extrapolated.
    #[test]
    fn refining_that_finds_far_more_than_the_first_pass_leaves_the_at_least() {
        let rays = geometric(1.3);
        let found = |factor: f64| {
            let mut unrefined = estimate_of(&rays);
            move |d, budget: Budget| {
                let seen = unrefined(d, budget)?;
                let found = if budget.refinements > 0 { factor } else { 1.0 };
                Some(CostEstimate {
                    rays: seen.rays * found,
                    ..seen
                })
            }
        };
        let at_depth = estimate_of(&rays)(80, ESTIMATE_BUDGET).unwrap();
        let far_more = extrapolate(80, at_depth, ESTIMATE_BUDGET, found(2.01));
        assert_eq!(far_more, at_depth);
        let twice = extrapolate(80, at_depth, ESTIMATE_BUDGET, found(2.0));
        assert!(twice.extrapolated.is_some() && !twice.at_least, "{twice:?}");
    }

    /// A tree that stops growing past some depth (a thousand rays a pixel at most) is not
    /// extrapolated past what it saturates at, nor below what the real depth's estimate saw.
    #[test]
    fn a_saturated_tree_stays_flat_and_at_least_what_was_seen() {
        let rays = |d: u32| 1e6 * d.min(20) as f64;
        let budget = Budget {
            rays: 100_000_000,
            ..ESTIMATE_BUDGET
        };
        let at_depth = CostEstimate {
            rays: 1e8,
            seconds: 1.0,
            busiest_rays: 1e6,
            at_least: true,
            extrapolated: None,
        };
        let extrapolated = extrapolate(60, at_depth, budget, estimate_of(rays));
        assert_eq!(extrapolated.rays, 1e8);
        assert_eq!(continue_series([1.0, 2.0, 2.0], 10, 2, 40), 2.0);
        // Growing by a constant: linear.
        assert_eq!(continue_series([1.0, 2.0, 3.0], 10, 2, 20), 8.0);
    }

    /// Without a lower depth, or with none whole, the "at least" stays.
    #[test]
    fn without_lower_depths_the_at_least_stays() {
        let at_depth = estimate_of(geometric(2.0))(40, ESTIMATE_BUDGET).unwrap();
        let none = extrapolate(40, at_depth, ESTIMATE_BUDGET, |_, _| None);
        assert_eq!(none, at_depth);
        let never_whole = extrapolate(40, at_depth, ESTIMATE_BUDGET, estimate_of(|_| 1e12));
        assert_eq!(never_whole, at_depth);
        assert_eq!(spacing(3), None);
        assert_eq!(spacing(4), Some(2));
        assert_eq!(spacing(33), Some(2));
        assert_eq!(spacing(60), Some(6));
    }
}
