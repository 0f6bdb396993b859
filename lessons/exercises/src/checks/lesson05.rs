//! Lesson 05: Fresnel's two polarisations, unpolarised light, and Schlick done right.

use common::optics::{Fresnel, critical_angle};
use exercises_shim::swap::Swap;

use super::{Exercise, Outcome, Place, Seeded};
use crate::functions::Functions;

pub const FRESNEL: Exercise = Exercise {
    lesson: 5,
    function: "fresnel",
    title: "Rs and Rp",
    check: fresnel,
    place: Place::Swapped(Swap::Fresnel),
};

pub const UNPOLARISED: Exercise = Exercise {
    lesson: 5,
    function: "unpolarised_reflectance",
    title: "R = (Rs + Rp) / 2",
    check: unpolarised,
    place: Place::TestsAlone(
        "the tracer calls it as `fresnel(..).reflectance()`, a method of common's `Fresnel`",
    ),
};

pub const SCHLICK: Exercise = Exercise {
    lesson: 5,
    function: "schlick",
    title: "Schlick",
    check: schlick,
    place: Place::Swapped(Swap::Schlick),
};

const GLASS: f32 = 1.52;

fn cos(degrees: f32) -> f32 {
    degrees.to_radians().cos()
}

/// Rs and Rp as Fresnel's equations give them (the workbook's `fresnel`), entering and leaving;
/// Rp vanishing at Brewster's angle; both 1 past the critical angle.
fn fresnel(f: &Functions) -> Outcome {
    let brewster = GLASS.atan().to_degrees();
    let mut cases = vec![
        (60.0, 1.0, GLASS),
        (brewster, 1.0, GLASS),
        (0.0, 1.0, GLASS),
    ];
    cases.extend([(30.0, GLASS, 1.0), (45.0, GLASS, 1.0), (80.0, 1.0, 1.333)]);
    let mut random = Seeded::new(5);
    cases.extend((0..300).map(|_| {
        let angle = random.uniform(0.0, 89.0);
        (angle, random.uniform(1.0, 2.5), random.uniform(1.0, 2.5))
    }));
    for (degrees, n1, n2) in cases {
        if critical_angle(n1, n2).is_some_and(|c| (c.to_degrees() - degrees).abs() < 0.05) {
            continue; // R climbs steeply to 1 at the critical angle
        }
        let got = (f.fresnel)(cos(degrees), n1, n2);
        let want = common::optics::fresnel(cos(degrees), n1, n2);
        let (rs_ok, rp_ok) = (
            (got.rs - want.rs).abs() < 1e-3,
            (got.rp - want.rp).abs() < 1e-3,
        );
        if rs_ok && rp_ok {
            continue;
        }
        let given = format!(
            "at {degrees:.2}° from index {n1} into {n2} your fresnel gives rs = {:.4}, rp = \
             {:.4}; Fresnel's equations give rs = {:.4}, rp = {:.4}",
            got.rs, got.rp, want.rs, want.rp
        );
        let hint = if (got.rs - want.rp).abs() < 1e-3 && (got.rp - want.rs).abs() < 1e-3 {
            ": rs and rp swapped"
        } else if rs_ok && (got.rp - got.rs).abs() < 1e-6 {
            ": your rp is rs again, one polarisation only. Rp = ((n2 cos θi − n1 cos θt) / \
             (n2 cos θi + n1 cos θt))², which vanishes at Brewster's angle"
        } else if want.rs == 1.0 {
            ": past the critical angle everything is reflected, rs = rp = 1"
        } else {
            ""
        };
        return Err(format!("{given}{hint}"));
    }
    Ok(())
}

/// Unpolarised light is half s and half p: `R = (Rs + Rp) / 2`.
fn unpolarised(f: &Functions) -> Outcome {
    let cases = [
        (0.1766, 0.0018),
        (1.0, 1.0),
        (0.04, 0.04),
        (0.5, 0.1),
        (0.0, 0.3),
    ];
    for (rs, rp) in cases {
        let got = (f.unpolarised_reflectance)(Fresnel { rs, rp });
        let want = (rs + rp) / 2.0;
        if (got - want).abs() < 1e-6 {
            continue;
        }
        let hint = if got == rs || got == rp {
            ": one polarisation only. Unpolarised light is half s and half p: the average"
        } else if (got - (rs + rp)).abs() < 1e-6 {
            ": the sum, twice too much: the average of the two"
        } else {
            ""
        };
        return Err(format!(
            "for rs = {rs}, rp = {rp} your unpolarised_reflectance gives {got:.4}; R = (Rs + \
             Rp) / 2 = {want:.4}{hint}"
        ));
    }
    Ok(())
}

/// Close to Fresnel both ways (the cosine on the less dense side), 1 past the critical angle,
/// and the formula itself (the workbook's `schlick`).
fn schlick(f: &Functions) -> Outcome {
    let critical = critical_angle(GLASS, 1.0).unwrap_or_default().to_degrees();
    let mut cases = Vec::new();
    for (n1, n2) in [(1.0, GLASS), (GLASS, 1.0)] {
        let angles = (0..=89).map(|step| step as f32);
        cases.extend(
            angles
                .filter(|a| (a - critical).abs() > 0.2)
                .map(|a| (a, n1, n2)),
        );
    }
    // First what the approximation must do, then the formula itself.
    for (degrees, n1, n2) in cases.iter().copied() {
        let got = (f.schlick)(cos(degrees), n1, n2);
        let exact = common::optics::fresnel(cos(degrees), n1, n2).reflectance();
        let situation = format!(
            "at {degrees}° from index {n1} into {n2} your Schlick gives {got:.4}, Fresnel's R \
             is {exact:.4}"
        );
        if n1 > n2 && degrees > critical && got != 1.0 {
            return Err(format!(
                "{situation}: past the critical angle ({critical:.2}°) everything is \
                 reflected; Schlick must say 1"
            ));
        }
        if (got - exact).abs() > 0.04 {
            let hint = if n1 > n2 {
                ". Leaving glass, the incident cosine knows nothing of the critical angle: use \
                 the cosine on the less dense side, cos θt from Snell's law"
            } else {
                ""
            };
            return Err(format!("{situation}, more than 0.04 apart{hint}"));
        }
    }
    for (degrees, n1, n2) in cases {
        let got = (f.schlick)(cos(degrees), n1, n2);
        let want = common::optics::schlick(cos(degrees), n1, n2);
        if (got - want).abs() > 1e-4 {
            return Err(format!(
                "at {degrees}° from index {n1} into {n2} your Schlick gives {got:.4}; R0 + (1 − \
                 R0)(1 − cos θ)⁵ with R0 = ((n1 − n2)/(n1 + n2))² = {:.4} and θ on the less \
                 dense side gives {want:.4}",
                common::optics::normal_reflectance(n1, n2)
            ));
        }
    }
    Ok(())
}
