//! Lesson 01: the mirror direction, and what a mirror multiplies its light by.

use common::Vec3;
use exercises_shim::swap::Swap;

use super::{Exercise, Outcome, Place, Seeded, at_angle, close, v};
use crate::functions::Functions;

pub const REFLECT: Exercise = Exercise {
    lesson: 1,
    function: "reflect",
    title: "reflect",
    check: reflect,
    place: Place::Swapped(Swap::Reflect),
};

pub const TINT: Exercise = Exercise {
    lesson: 1,
    function: "mirror_reflectance",
    title: "tint x intensity",
    check: mirror_reflectance,
    place: Place::TestsAlone(
        "the tracer calls it as `mirror.reflectance()`, a method of common's `Mirror`",
    ),
};

/// `r = d − 2(d·n)n`: the same length, the same angle with the surface on the other side of
/// it (`r·n = −d·n`), in the plane of `d` and `n`, whichever way `n` faces.
fn reflect(f: &Functions) -> Outcome {
    let mut random = Seeded::new(1);
    let fixed = [(at_angle(30.0), Vec3::Y), (at_angle(0.0), Vec3::Y)];
    let mut cases: Vec<(Vec3, Vec3)> = fixed.to_vec();
    cases.extend((0..200).map(|_| (random.unit(), random.unit())));
    for (d, n) in cases {
        let r = (f.reflect)(d, n);
        let given = format!("for d = {}, n = {} your reflect gives {}", v(d), v(n), v(r));
        let (want, got) = (-d.dot(n), r.dot(n));
        if close(got, d.dot(n), 1e-4) && !close(got, want, 1e-4) {
            return Err(format!(
                "{given}: it goes on into the surface (r·n = d·n = {got:.4}). d points the way \
                 the ray travels, towards the surface: r = d − 2(d·n)n turns it back"
            ));
        }
        if !close(got, want, 1e-4) {
            return Err(format!(
                "{given}; the mirror keeps the angle with the surface: r·n must be −d·n = \
                 {want:.4}, yours is {got:.4}"
            ));
        }
        if !close(r.length(), d.length(), 1e-4) {
            return Err(format!(
                "{given}; a reflection keeps the length: |r| must be {:.4}, yours is {:.4}",
                d.length(),
                r.length()
            ));
        }
        let off_plane = (r - d).cross(n).length();
        if off_plane > 1e-4 {
            return Err(format!(
                "{given}; r must lie in the plane of d and n (r − d along n), yours leaves \
                 it by {off_plane:.4}"
            ));
        }
        let flipped = (f.reflect)(d, -n);
        if (flipped - r).length() > 1e-4 {
            return Err(format!(
                "{given}, and {} with the normal turned round; which way n faces must not \
                 matter",
                v(flipped)
            ));
        }
    }
    Ok(())
}

/// What a mirror multiplies reflected light by: its tint, scaled by its intensity.
fn mirror_reflectance(f: &Functions) -> Outcome {
    let cases = [
        (Vec3::new(0.9, 0.6, 0.3), 0.5),
        (Vec3::new(1.0, 1.0, 1.0), 0.8),
        (Vec3::new(0.2, 0.7, 0.4), 1.0),
        (Vec3::new(0.5, 0.5, 1.0), 0.0),
    ];
    for (tint, intensity) in cases {
        let got = (f.mirror_reflectance)(tint, intensity);
        let want = tint * intensity;
        if (got - want).abs().max_element() <= 1e-6 {
            continue;
        }
        let hint = if (got - tint).abs().max_element() <= 1e-6 {
            ": that is the tint alone; the intensity scales it"
        } else if (got - (tint + Vec3::splat(intensity))).abs().max_element() <= 1e-6 {
            ": that is tint + intensity; the intensity multiplies the tint"
        } else {
            ""
        };
        return Err(format!(
            "for tint = {}, intensity = {intensity} your mirror_reflectance gives {}; tint × \
             intensity is {}{hint}",
            v(tint),
            v(got),
            v(want)
        ));
    }
    Ok(())
}
