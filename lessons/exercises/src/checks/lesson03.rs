//! Lesson 03: Snell's law in vector form, and which media a ray is in after a crossing.

use common::Vec3;
use common::medium::{Media, Medium};
use common::object::ObjectId;
use exercises_shim::swap::Swap;

use super::{Exercise, Outcome, Place, Seeded, at_angle, close, v};
use crate::functions::Functions;

pub const REFRACT: Exercise = Exercise {
    lesson: 3,
    function: "refract",
    title: "refract",
    check: refract,
    place: Place::Swapped(Swap::Refract),
};

pub const MEDIA: Exercise = Exercise {
    lesson: 3,
    function: "media_after_crossing",
    title: "media after a crossing",
    check: media_after_crossing,
    place: Place::TestsAlone(
        "the tracer calls it as `ray.media.crossing(..)`, a method of common's `Media`",
    ),
};

const GLASS: f32 = 1.52;

/// One refraction's input, and what is said of it: "for d = …, n = …, n1 = 1, n2 = 1.52".
struct Case {
    d: Vec3,
    n: Vec3,
    n1: f32,
    n2: f32,
    /// Why this case is here, when it tests one mistake.
    why: &'static str,
}

/// Checks one refraction against Snell's law and the geometry of the answer.
fn one(f: &Functions, case: &Case) -> Outcome {
    let Case { d, n, n1, n2, why } = *case;
    let eta = n1 / n2;
    let cos_i = d.dot(n).abs().min(1.0);
    let sin_i = (1.0 - cos_i * cos_i).sqrt();
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    let t = (f.refract)(d, n, eta);
    let said = match t {
        Some(t) => v(t),
        None => "None".to_string(),
    };
    let given = format!(
        "for d = {}, n = {}, n1 = {n1}, n2 = {n2} (eta = {eta:.4}){why} your refract gives \
         {said}",
        v(d),
        v(n)
    );
    let Some(t) = t else {
        if sin2_t > 1.0 - 1e-4 {
            return Ok(());
        }
        return Err(format!(
            "{given}; (n1/n2) sin θi = {:.4} ≤ 1, so a refracted ray exists",
            eta * sin_i
        ));
    };
    if sin2_t > 1.0 + 1e-4 {
        return Err(format!(
            "{given}; past the critical angle there is no refracted ray ((n1/n2) sin θi = \
             {:.4} > 1): total internal reflection, return None. Yours ignores TIR",
            eta * sin_i
        ));
    }
    let sin_t = t.cross(n).length() / t.length().max(1e-30);
    let want = eta * sin_i;
    if !close(sin_t, want, 2e-4) {
        let hint = if sin_i > 0.01 && close(sin_t, sin_i / eta, 2e-4) {
            ". That is sin θi / eta: eta inverted; eta = n1/n2, the index the ray is in over \
             the one it enters"
        } else if d.dot(n) > 0.0 {
            ". The normal faces the same way as the ray here (d·n > 0, as leaving a ball \
             whose normals point out): flip it to face the incoming ray first"
        } else {
            ""
        };
        return Err(format!(
            "{given}; Snell's law wants sin θt = {want:.4}, yours is {sin_t:.4}{hint}"
        ));
    }
    if t.dot(n).signum() != d.dot(n).signum() {
        return Err(format!(
            "{given}: it goes back to the side the ray came from. The normal was not flipped: \
             with d·n > 0 turn n to face the incoming ray (n = −n) before using it"
        ));
    }
    if !close(t.length(), 1.0, 1e-4) {
        return Err(format!(
            "{given}; t must be unit length, yours is {:.5}",
            t.length()
        ));
    }
    let off_plane = t.dot(d.cross(n).normalize_or_zero()).abs();
    if off_plane > 1e-4 {
        return Err(format!(
            "{given}; t must lie in the plane of d and n, yours leaves it by {off_plane:.5}"
        ));
    }
    Ok(())
}

/// Snell's law, `sin θt = (n1/n2) sin θi`; unit length; in the plane of `d` and `n`; on the far
/// side; the same whichever way `n` faces; `None` exactly past the critical angle.
fn refract(f: &Functions) -> Outcome {
    let case = |d, n, n1, n2, why| Case { d, n, n1, n2, why };
    let up = |degrees: f32| -at_angle(degrees) * Vec3::new(-1.0, 1.0, 1.0);
    let fixed = [
        case(at_angle(30.0), Vec3::Y, 1.0, GLASS, " (entering glass)"),
        case(
            at_angle(60.0),
            -Vec3::Y,
            1.0,
            GLASS,
            " (the normal facing away)",
        ),
        case(
            up(20.0),
            Vec3::Y,
            GLASS,
            1.0,
            " (leaving glass, the normal pointing out)",
        ),
        case(
            up(40.0),
            -Vec3::Y,
            GLASS,
            1.0,
            " (leaving glass, below its critical angle)",
        ),
        case(
            up(45.0),
            -Vec3::Y,
            GLASS,
            1.0,
            " (leaving glass, past its critical angle)",
        ),
        case(
            up(60.0),
            Vec3::Y,
            1.333,
            1.0,
            " (leaving water, past its critical angle)",
        ),
        case(at_angle(0.0), Vec3::Y, 1.0, GLASS, " (head-on)"),
        case(
            at_angle(50.0),
            Vec3::Y,
            1.0,
            1.0,
            " (the same index both sides)",
        ),
    ];
    for case in &fixed {
        one(f, case)?;
    }
    let mut random = Seeded::new(3);
    for _ in 0..300 {
        let (d, n) = (random.unit(), random.unit());
        let (n1, n2) = (random.uniform(1.0, 2.5), random.uniform(1.0, 2.5));
        let sin2_t = (n1 / n2).powi(2) * (1.0 - d.dot(n).powi(2));
        if (sin2_t - 1.0).abs() < 1e-3 || d.dot(n).abs() < 1e-2 {
            continue; // too near the critical angle or the surface to say either way
        }
        one(f, &case(d, n, n1, n2, ""))?;
    }
    Ok(())
}

/// Leaving the object when inside it, entering it otherwise; a ball in water comes back out
/// into the water.
fn media_after_crossing(f: &Functions) -> Outcome {
    let (ball, pool) = (ObjectId::Sphere(0), ObjectId::Plane(0));
    let (glass, water) = (Medium::of_index(GLASS), Medium::of_index(1.333));
    let in_ball = Media::VACUUM.entering(ball, glass);
    let in_water = Media::VACUUM.entering(pool, water);
    let in_ball_in_water = in_water.entering(ball, glass);
    let cases = [
        (
            Media::VACUUM,
            ball,
            glass,
            "in vacuum, crossing into the glass ball",
        ),
        (
            in_ball,
            ball,
            glass,
            "inside the glass ball, crossing its surface out",
        ),
        (
            in_water,
            ball,
            glass,
            "in water, crossing into a glass ball in it",
        ),
        (
            in_ball_in_water,
            ball,
            glass,
            "inside a glass ball in water, crossing out",
        ),
        (in_water, pool, water, "in water, crossing its surface up"),
    ];
    let names = |media: &Media| {
        let inside: Vec<String> = media
            .objects()
            .map(|(object, medium)| format!("{object:?} ({})", medium.ior))
            .collect();
        if inside.is_empty() {
            "nothing (vacuum)".to_string()
        } else {
            inside.join(" then ")
        }
    };
    for (media, object, medium, story) in cases {
        let got = (f.media_after_crossing)(media, object, medium);
        let want = media.crossing(object, medium);
        if got == want {
            continue;
        }
        let hint = if media.is_inside(object) && got.is_inside(object) {
            ": the ray was inside it, so crossing its surface leaves it"
        } else if !media.is_inside(object) && !got.is_inside(object) {
            ": the ray was outside it, so crossing its surface enters it"
        } else {
            ": the objects the ray was in around it stay"
        };
        return Err(format!(
            "{story}: your media hold {} (n = {}); after the crossing the ray is inside {} \
             (n = {}){hint}",
            names(&got),
            got.ior(),
            names(&want),
            want.ior()
        ));
    }
    Ok(())
}
