//! Lesson 06: a depth limit for each kind of bounce, and a minimum weight.

use super::{Exercise, Outcome, Place, count};
use crate::functions::Functions;

pub const DEPTH: Exercise = Exercise {
    lesson: 6,
    function: "within_depth",
    title: "split depth limit",
    check: within_depth,
    place: Place::TestsAlone("it is `Switches::within_depth` in lesson 06's own `lib.rs`"),
};

pub const ROULETTE: Exercise = Exercise {
    lesson: 6,
    function: "russian_roulette",
    title: "Russian roulette (a stretch)",
    check: russian_roulette,
    place: Place::TestsAlone("lesson 06 cuts a light branch; it plays no roulette"),
};

pub const WEIGHT: Exercise = Exercise {
    lesson: 6,
    function: "worth_tracing",
    title: "minimum weight",
    check: worth_tracing,
    place: Place::TestsAlone("it is a line of `follow` in lesson 06's own `lib.rs`"),
};

/// Each kind of bounce counts against its own limit, and a limit of `n` allows `n` of them:
/// every branch of up to 6 of each under limits of 0 to 5, against lesson 06's `within_depth`.
fn within_depth(f: &Functions) -> Outcome {
    let workbook = Functions::workbook().within_depth;
    for reflect_limit in 0..=5 {
        for refract_limit in 0..=5 {
            for reflections in 0..=6 {
                for refractions in 0..=6 {
                    let args = (reflections, refractions, reflect_limit, refract_limit);
                    let got = (f.within_depth)(args.0, args.1, args.2, args.3);
                    let want = workbook(args.0, args.1, args.2, args.3);
                    if got == want {
                        continue;
                    }
                    let said = if got { "goes on" } else { "stops" };
                    let one_counter = reflections + refractions;
                    let hint = if !got && one_counter > reflect_limit.min(refract_limit) {
                        format!(
                            ": one depth counter for both kinds counts {} against one limit; \
                             each kind has its own ({reflections} ≤ {reflect_limit} and \
                             {refractions} ≤ {refract_limit}), so it goes on",
                            count(one_counter, "bounce")
                        )
                    } else if got {
                        ": a limit of n allows n bounces of its kind, not one more".to_string()
                    } else if reflections == reflect_limit || refractions == refract_limit {
                        ": a limit of n allows n bounces of its kind; at the limit it goes on"
                            .to_string()
                    } else {
                        String::new()
                    };
                    return Err(format!(
                        "after {} and {}, under --reflect-depth {reflect_limit} and \
                         --refract-depth {refract_limit}, your branch {said}; it should {}{hint}",
                        count(reflections, "reflection"),
                        count(refractions, "refraction"),
                        if want { "go on" } else { "stop" }
                    ));
                }
            }
        }
    }
    Ok(())
}

/// A branch is traced while the product of its factors, this bounce's included, is at least
/// the minimum weight.
fn worth_tracing(f: &Functions) -> Outcome {
    let workbook = Functions::workbook().worth_tracing;
    let cases = [
        (1.0, 0.5, 0.1),
        (0.1, 0.5, 0.1),
        (1.0, 0.05, 0.1),
        (0.2, 0.5, 0.1),
        (0.5, 0.5, 0.0),
        (0.3, 0.0, 0.0),
        (0.02, 0.9, 0.01),
        (0.009, 1.0, 0.01),
    ];
    for (weight, factor, min_weight) in cases {
        let got = (f.worth_tracing)(weight, factor, min_weight);
        let want = workbook(weight, factor, min_weight);
        if got == want {
            continue;
        }
        let product = weight * factor;
        let hint = if got == (factor >= min_weight) && weight < 1.0 {
            ": you compare this bounce's factor alone; the branch's weight is the product of \
             every factor along it"
        } else if got == (weight >= min_weight) && factor < 1.0 {
            ": you compare the weight before this bounce; the new ray carries weight × factor"
        } else if product == min_weight {
            ": a branch at exactly the minimum weight is still traced; only below it is cut"
        } else {
            ""
        };
        return Err(format!(
            "a branch of weight {weight}, after a bounce that keeps {factor} of it (weight × \
             factor = {product}), under --min-weight {min_weight}: yours says {}; it should be \
             {}{hint}",
            if got { "trace it" } else { "cut it" },
            if want { "traced" } else { "cut" }
        ));
    }
    Ok(())
}

/// Above the minimum weight a branch always goes on, unscaled; below it, it survives with
/// probability `weight / min_weight` and then carries `1 / p`: on average, over `u`, nothing lost.
fn russian_roulette(f: &Functions) -> Outcome {
    let grid = 1000;
    let us = (0..grid).map(|i| (i as f32 + 0.5) / grid as f32);
    for (weight, min_weight) in [(0.5, 0.1), (0.1, 0.1), (0.3, 0.0)] {
        for u in [0.0, 0.5, 0.999] {
            let got = (f.russian_roulette)(weight, min_weight, u);
            if got != Some(1.0) {
                return Err(format!(
                    "a branch of weight {weight} under --min-weight {min_weight}, u = {u}: yours \
                     gives {got:?}; at or above the minimum a branch goes on unchanged, Some(1.0)"
                ));
            }
        }
    }
    for (weight, min_weight) in [(0.05, 0.1), (0.01, 0.1), (0.0, 0.1), (0.3, 0.4)] {
        let outcomes: Vec<Option<f32>> = us
            .clone()
            .map(|u| (f.russian_roulette)(weight, min_weight, u))
            .collect();
        let survived = outcomes.iter().flatten().count() as f32 / grid as f32;
        let p = weight / min_weight;
        let given = format!("a branch of weight {weight} under --min-weight {min_weight}");
        if (survived - p).abs() > 2.0 / grid as f32 {
            return Err(format!(
                "{given} survives {:.1} % of your draws of u; it should survive with probability \
                 weight / min_weight = {:.1} %",
                100.0 * survived,
                100.0 * p
            ));
        }
        let mean = outcomes.iter().flatten().sum::<f32>() / grid as f32;
        if p > 0.0 && (mean - 1.0).abs() > 1e-2 {
            let hint = if outcomes.iter().flatten().all(|&scale| scale == 1.0) {
                ": your survivors carry only their own light, and what the cut ones would have \
                 brought is lost (the picture darkens); a survivor carries 1/p"
            } else {
                ""
            };
            return Err(format!(
                "{given}: on average over u your roulette keeps {mean:.3} of the light; it must \
                 keep all of it (1){hint}"
            ));
        }
    }
    Ok(())
}
