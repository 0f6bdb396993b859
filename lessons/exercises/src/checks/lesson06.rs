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
