//! The checks pass the workbook's own functions, and reject each classic wrong answer with a
//! message that names the mistake. A check that let a wrong answer through fails here.

use common::Vec3;
use exercises::checks::{EXERCISES, Verdict};
use exercises::functions::Functions;

#[test]
fn every_check_passes_the_workbook_s_own_functions() {
    let workbook = Functions::workbook();
    for exercise in EXERCISES {
        assert_eq!(
            exercise.run(&workbook),
            Verdict::Passed,
            "{}",
            exercise.function
        );
    }
    assert!(EXERCISES.len() >= 12);
    for lesson in 1..=6 {
        let count = EXERCISES.iter().filter(|e| e.lesson == lesson).count();
        assert!(count >= 2, "lesson {lesson} has {count} exercises");
    }
}

/// Runs exercise `function`'s checks with `functions` and returns its failure, which must
/// contain every one of `words`.
fn rejected(function: &str, functions: Functions, words: &[&str]) -> String {
    let exercise = EXERCISES.iter().find(|e| e.function == function).unwrap();
    let Verdict::Wrong(failure) = exercise.run(&functions) else {
        panic!("{function}: a wrong answer passed (or was called not started)");
    };
    for word in words {
        assert!(
            failure.contains(word),
            "{function}: {word:?} not in {failure:?}"
        );
    }
    failure
}

fn with(change: impl FnOnce(&mut Functions)) -> Functions {
    let mut functions = Functions::workbook();
    change(&mut functions);
    functions
}

/// Refraction by the textbook formula with `n` used as given, and two switches for the
/// other classic mistakes.
fn textbook_refract(d: Vec3, n: Vec3, eta: f32, flip: bool, tir: bool) -> Option<Vec3> {
    let n = if flip && d.dot(n) > 0.0 { -n } else { n };
    let cos_i = -d.dot(n);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    if tir && k < 0.0 {
        return None;
    }
    Some(eta * d + (eta * cos_i - k.sqrt()) * n)
}

#[test]
fn refract_without_flipping_the_normal_on_the_way_out_is_named() {
    let f = with(|f| f.refract = |d, n, eta| textbook_refract(d, n, eta, false, true));
    rejected("refract", f, &["normal", "flip"]);
}

#[test]
fn refract_with_eta_inverted_is_named() {
    let f = with(|f| f.refract = |d, n, eta| textbook_refract(d, n, 1.0 / eta, true, true));
    rejected("refract", f, &["eta inverted", "Snell's law wants sin θt"]);
}

#[test]
fn refract_ignoring_total_internal_reflection_is_named() {
    let f = with(|f| f.refract = |d, n, eta| textbook_refract(d, n, eta, true, false));
    rejected("refract", f, &["ignores TIR", "critical angle"]);
}

#[test]
fn schlick_with_the_incident_cosine_leaving_glass_is_named() {
    let f = with(|f| f.schlick = common::optics::schlick_naive);
    rejected("schlick", f, &["from index 1.52 into 1", "less dense side"]);
}

#[test]
fn one_polarisation_only_is_named_in_fresnel_and_in_r() {
    let f = with(|f| {
        f.fresnel = |cos_i, n1, n2| {
            let rs = common::optics::fresnel(cos_i, n1, n2).rs;
            common::optics::Fresnel { rs, rp: rs }
        }
    });
    rejected("fresnel", f, &["one polarisation only", "Brewster"]);
    let f = with(|f| f.unpolarised_reflectance = |f| f.rs);
    rejected(
        "unpolarised_reflectance",
        f,
        &["one polarisation only", "(Rs + Rp) / 2"],
    );
}

#[test]
fn a_refraction_offset_on_the_wrong_side_of_the_normal_is_named() {
    // Always along the normal as given, the side the incoming ray came from.
    let f = with(|f| f.offset_fixed = |p, n, _dir, epsilon| p + epsilon * n);
    rejected(
        "offset_fixed",
        f,
        &["wrong side", "refracted ray", "far side"],
    );
    let f = with(|f| f.offset_scaled = |p, n, _dir, o| common::ray::offset_scaled(p, n, n, o));
    rejected("offset_scaled", f, &["wrong side", "far side"]);
}

#[test]
fn a_fixed_epsilon_at_scale_ten_thousand_is_named() {
    let f =
        with(|f| f.offset_scaled = |p, n, dir, _origin| common::ray::offset_fixed(p, n, dir, 1e-3));
    rejected(
        "offset_scaled",
        f,
        &["fixed ε does not grow with the scene", "3e4"],
    );
}

#[test]
fn one_depth_counter_for_both_kinds_is_named() {
    let f = with(|f| {
        f.within_depth = |reflections, refractions, limit, _| reflections + refractions <= limit
    });
    rejected("within_depth", f, &["one depth counter for both kinds"]);
    let f = with(|f| f.within_depth = |r, t, rl, tl| r < rl && t < tl);
    rejected("within_depth", f, &["a limit of n allows n bounces"]);
}

#[test]
fn the_other_classic_slips_are_named() {
    let f = with(|f| f.reflect = |d, n| 2.0 * d.dot(n) * n - d);
    rejected("reflect", f, &["into the surface"]);
    let f = with(|f| f.mirror_reflectance = |tint, _| tint);
    rejected("mirror_reflectance", f, &["tint alone"]);
    let f =
        with(|f| f.media_after_crossing = |media, object, medium| media.entering(object, medium));
    rejected("media_after_crossing", f, &["leaves it"]);
    let f = with(|f| f.critical_angle = |n1, n2| (n1 > n2).then(|| (n2 / n1).asin().to_degrees()));
    rejected("critical_angle", f, &["in degrees"]);
    let f = with(|f| {
        f.total_internal_reflection = |cos_i, eta| eta * (1.0 - cos_i * cos_i).sqrt() >= eta
    });
    rejected("total_internal_reflection", f, &["no refracted ray exists"]);
    let f = with(|f| {
        f.russian_roulette = |weight, min, u| (weight >= min || u < weight / min).then_some(1.0)
    });
    rejected("russian_roulette", f, &["a survivor carries 1/p"]);
    let f = with(|f| f.worth_tracing = |_, factor, min_weight| factor >= min_weight);
    rejected("worth_tracing", f, &["factor alone"]);
}

#[test]
fn a_panic_other_than_todo_is_wrong_and_says_what_panicked() {
    let f = with(|f| f.reflect = |_, _| panic!("index out of bounds"));
    let failure = rejected(
        "reflect",
        f,
        &["your reflect panicked", "index out of bounds"],
    );
    assert!(!failure.contains("not started"));
    let f = with(|f| f.reflect = |_, _| todo!());
    let exercise = EXERCISES.iter().find(|e| e.function == "reflect").unwrap();
    assert_eq!(exercise.run(&f), Verdict::NotStarted);
}
