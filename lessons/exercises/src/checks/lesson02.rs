//! Lesson 02: moving a new ray's origin off the surface, by a fixed and by a scaled distance.

use common::Vec3;
use exercises_shim::swap::Swap;

use super::{Exercise, Outcome, Place, Seeded, close, v};
use crate::functions::Functions;

pub const FIXED: Exercise = Exercise {
    lesson: 2,
    function: "offset_fixed",
    title: "fixed offset",
    check: offset_fixed,
    place: Place::Swapped(Swap::OffsetFixed),
};

pub const SCALED: Exercise = Exercise {
    lesson: 2,
    function: "offset_scaled",
    title: "scaled offset",
    check: offset_scaled,
    place: Place::Swapped(Swap::OffsetScaled),
};

/// Checks that `moved` lies off `point` along the line of `n`, on the side `dir` travels into;
/// returns the distance moved.
fn to_the_side(given: &str, point: Vec3, moved: Vec3, n: Vec3, dir: Vec3) -> Result<f32, String> {
    if !moved.is_finite() {
        return Err(format!("{given}: not a finite point"));
    }
    let step = moved - point;
    let across = step.dot(n);
    if step.cross(n).length() > 1e-3 * step.length().max(1e-30) {
        return Err(format!(
            "{given}: it moves the point by {}, which is not along the normal",
            v(step)
        ));
    }
    if across == 0.0 {
        return Err(format!("{given}: the point did not move"));
    }
    if across.signum() != dir.dot(n).signum() {
        let which = if dir.dot(n) < 0.0 {
            "this new ray goes through the surface (dir·n < 0), as a refracted ray does: it \
             must start on the far side, along the normal inverted, not on the side the ray \
             came from"
        } else {
            "this new ray leaves on the normal's side (dir·n > 0): it must start on that side"
        };
        return Err(format!("{given}: the wrong side of the surface; {which}"));
    }
    Ok(step.length())
}

/// The fixed offset: `epsilon` along the normal's line, to the side the new ray travels into.
fn offset_fixed(f: &Functions) -> Outcome {
    let point = Vec3::new(1.0, 2.0, 3.0);
    let mut random = Seeded::new(2);
    let mut cases = vec![
        (Vec3::Y, Vec3::new(0.6, 0.8, 0.0)), // a reflected ray, the normal facing it
        (Vec3::Y, Vec3::new(0.6, -0.8, 0.0)), // a refracted ray, going down through
        (-Vec3::Y, Vec3::new(0.6, 0.8, 0.0)), // the normal given the other way round
    ];
    cases.extend((0..100).map(|_| (random.unit(), random.unit())));
    for (n, dir) in cases {
        if dir.dot(n).abs() < 1e-3 {
            continue; // along the surface: either side is right
        }
        for epsilon in [1e-3, 0.25] {
            let moved = (f.offset_fixed)(point, n, dir, epsilon);
            let given = format!(
                "for point = {}, n = {}, dir = {}, ε = {epsilon} your offset_fixed gives {}",
                v(point),
                v(n),
                v(dir),
                v(moved)
            );
            let distance = to_the_side(&given, point, moved, n, dir)?;
            if !close(distance, epsilon, 1e-3) {
                return Err(format!("{given}: it moves {distance}, not ε = {epsilon}"));
            }
        }
    }
    Ok(())
}

/// The scaled offset: to the right side, by enough to clear the rounding error of the numbers
/// the point was computed from (at least 64 units in the last place of the largest), and by
/// no more than a thousandth of them (`2⁻¹⁰`), at every scale.
fn offset_scaled(f: &Functions) -> Outcome {
    let dir = Vec3::new(0.6, 0.8, 0.0);
    let cases = [
        (Vec3::new(1.0, 0.0, 2.0), Vec3::new(0.0, 1.0, -3.0), dir),
        (Vec3::new(1.0, 0.0, 2.0), Vec3::new(0.0, 1.0, -3.0), -dir),
        (
            Vec3::new(1.0e4, 0.0, 2.0e4),
            Vec3::new(0.0, 1.0e4, -3.0e4),
            dir,
        ),
        // Near the origin, but seen from 10⁴ away: its error is that of numbers near 10⁴.
        (Vec3::new(0.01, 0.0, 0.02), Vec3::new(0.0, 0.0, -1.0e4), dir),
        (
            Vec3::new(1.0e-3, 0.0, 2.0e-3),
            Vec3::new(0.0, 1.0e-3, -3.0e-3),
            -dir,
        ),
    ];
    let mut moved_at_scale_1 = None;
    for (point, ray_origin, dir) in cases {
        let moved = (f.offset_scaled)(point, Vec3::Y, dir, ray_origin);
        let given = format!(
            "for point = {}, n = (0, 1, 0), dir = {}, ray_origin = {} your offset_scaled \
             gives {}",
            v(point),
            v(dir),
            v(ray_origin),
            v(moved)
        );
        let distance = to_the_side(&given, point, moved, Vec3::Y, dir)?;
        let magnitude = point
            .abs()
            .max_element()
            .max(ray_origin.abs().max_element());
        let ulp = f32::EPSILON * magnitude;
        moved_at_scale_1.get_or_insert(distance);
        if distance < 64.0 * ulp {
            let fixed = moved_at_scale_1.is_some_and(|first| close(first, distance, 1e-2));
            let hint = if fixed {
                "; it moves as far as at scale 1: a fixed ε does not grow with the scene"
            } else {
                ""
            };
            return Err(format!(
                "{given}: it moves {distance:.2e}, but the numbers the point was computed from \
                 reach {magnitude:.0e}, where one unit in the last place is {ulp:.2e}: move at \
                 least 64 of them ({:.2e}), in proportion to that magnitude{hint}",
                64.0 * ulp
            ));
        }
        if distance > magnitude / 1024.0 {
            return Err(format!(
                "{given}: it moves {distance:.2e}, more than a thousandth of the scene's numbers \
                 ({magnitude:.0e}): a new ray would jump over thin features"
            ));
        }
    }
    Ok(())
}
