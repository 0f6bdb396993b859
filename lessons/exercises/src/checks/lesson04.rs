//! Lesson 04: when there is no refracted ray, and the angle where that begins.

use exercises_shim::swap::Swap;

use super::{Exercise, Outcome, Place, Seeded, close};
use crate::functions::Functions;

pub const TIR: Exercise = Exercise {
    lesson: 4,
    function: "total_internal_reflection",
    title: "TIR test",
    check: total_internal_reflection,
    place: Place::Swapped(Swap::TotalInternalReflection),
};

pub const CRITICAL: Exercise = Exercise {
    lesson: 4,
    function: "critical_angle",
    title: "critical angle",
    check: critical_angle,
    place: Place::TestsAlone(
        "lesson 04's tracer never calls it: `common::lab` lists the critical angles with the workbook's",
    ),
};

/// Total internal reflection exactly when `(n1/n2) sin θi > 1`: leaving glass and water past
/// their critical angles, never entering a denser medium.
fn total_internal_reflection(f: &Functions) -> Outcome {
    let mut cases = vec![
        (40.0, 1.52, 1.0),
        (42.0, 1.52, 1.0),
        (85.0, 1.52, 1.0),
        (48.0, 1.333, 1.0),
        (49.0, 1.333, 1.0),
        (89.0, 1.0, 1.52),
        (60.0, 1.0, 1.333),
        (0.0, 2.42, 1.0),
    ];
    let mut random = Seeded::new(4);
    cases.extend((0..300).map(|_| {
        let angle = random.uniform(0.0, 90.0);
        (angle, random.uniform(1.0, 2.5), random.uniform(1.0, 2.5))
    }));
    for (degrees, n1, n2) in cases {
        let sin_i = degrees.to_radians().sin();
        let eta = n1 / n2;
        if (eta * sin_i - 1.0).abs() < 1e-3 {
            continue; // at the critical angle itself either answer is a limit
        }
        let got = (f.total_internal_reflection)(degrees.to_radians().cos(), eta);
        let want = eta * sin_i > 1.0;
        if got == want {
            continue;
        }
        let situation = format!(
            "at {degrees:.2}° from index {n1} into {n2} (cos θi = {:.4}, eta = {eta:.4}), \
             (n1/n2) sin θi = {:.4}",
            degrees.to_radians().cos(),
            eta * sin_i
        );
        let hint = if want {
            " > 1: no refracted ray exists, so this is total internal reflection; yours says \
             it is not"
        } else if n1 < n2 {
            " ≤ 1: entering a denser medium there is never total internal reflection; yours \
             says there is (is eta inverted?)"
        } else {
            " ≤ 1: a refracted ray exists; yours says total internal reflection"
        };
        return Err(format!("{situation}{hint}"));
    }
    Ok(())
}

/// `sin θc = n2 / n1`, in radians, only from a denser medium into a less dense one.
fn critical_angle(f: &Functions) -> Outcome {
    let cases = [
        (1.52, 1.0),
        (1.333, 1.0),
        (2.42, 1.0),
        (2.42, 1.52),
        (1.0, 1.52),
        (1.5, 1.5),
    ];
    for (n1, n2) in cases {
        let got = (f.critical_angle)(n1, n2);
        let want = (n1 > n2).then(|| (n2 / n1).asin());
        let given = format!("from index {n1} into {n2} your critical_angle gives {got:?}");
        match (got, want) {
            (None, None) => {}
            (Some(_), None) if n1 == n2 => {
                return Err(format!(
                    "{given}; with the same index on both sides there is no interface, and no \
                     critical angle: None"
                ));
            }
            (Some(_), None) => {
                return Err(format!(
                    "{given}; into a denser medium every angle refracts: None (is n2/n1 \
                     inverted?)"
                ));
            }
            (None, Some(want)) => {
                return Err(format!(
                    "{given}; leaving the denser medium there is one: asin(n2/n1) = {want:.4} \
                     rad ({:.2}°)",
                    want.to_degrees()
                ));
            }
            (Some(got), Some(want)) if !close(got, want, 1e-4) => {
                let hint = if close(got, want.to_degrees(), 1e-3) {
                    ": that is in degrees; the answer is in radians"
                } else if got.is_nan() {
                    ": NaN, the arcsine of a number above 1 (n1/n2 instead of n2/n1?)"
                } else {
                    ""
                };
                return Err(format!(
                    "{given}; sin θc = n2/n1 wants θc = {want:.4} rad ({:.2}°){hint}",
                    want.to_degrees()
                ));
            }
            (Some(_), Some(_)) => {}
        }
    }
    Ok(())
}
