//! Lesson 05's questions: Schlick without its special case, where the critical angle is met
//! inside a ball, and how much light a diamond's shadow lets through.

use anyhow::{Result, anyhow};
use common::optics::{critical_angle, fresnel, normal_reflectance, refractive_index, schlick};
use lesson05_fresnel::Switches;

use crate::measure::{ior, lesson_scene, render, size, switches};
use crate::question::{Expected, Kind, Measured, Question};

/// The angle from the normal of question 1, in degrees.
const RIM: f32 = 80.0;

pub fn questions() -> Vec<Question> {
    vec![
        Question {
            key: "q1",
            text: "With --ior vacuum (R0 = 0), what R would Schlick's formula give at 80° from \
                   the normal without its special case for n1 = n2? (to 0.01)",
            kind: Kind::Number {
                unit: "",
                tolerance: 0.01,
            },
            hint: "R0 + (1 - R0)(1 - cos θ)^5, with R0 = ((n1 - n2)/(n1 + n2))².",
            measure: schlick_unguarded,
        },
        Question {
            key: "q2",
            text: "Seen from far away, at what distance from a glass ball's middle, as a fraction \
                   of its radius, does the light inside meet the surface at the critical angle? \
                   (to 0.01)",
            kind: Kind::Number {
                unit: "",
                tolerance: 0.01,
            },
            hint: "A ray aimed at b radii from the middle meets the ball at sin θi = b; inside, \
                   sin θt = sin θi / n, and every internal angle equals θt.",
            measure: critical_inside,
        },
        Question {
            key: "q3",
            text: "With --glass-shadows transmit, what fraction of the light does the middle of \
                   the diamond ball's shadow get? (to 0.03)",
            kind: Kind::Number {
                unit: "",
                tolerance: 0.03,
            },
            hint: "The shadow ray crosses two surfaces, nearly head on, each letting T = 1 - R0 \
                   through.",
            measure: diamond_shadow,
        },
    ]
}

fn schlick_unguarded() -> Result<Measured> {
    let n = refractive_index("vacuum").ok_or_else(|| anyhow!("no index called vacuum"))?;
    let r0 = f64::from(normal_reflectance(n, n));
    let cos = f64::from(RIM.to_radians().cos());
    let unguarded = r0 + (1.0 - r0) * (1.0 - cos).powi(5);
    let (exact, guarded) = (
        fresnel(cos as f32, n, n).reflectance(),
        schlick(cos as f32, n, n),
    );
    let explanation = format!(
        "With R0 = {r0}, the formula is (1 - cos θ)^5: {unguarded:.3} at {RIM}°, climbing to 1 at \
         grazing. Each invisible ball would get a bright rim, reflecting the sky where there is \
         no surface at all. Where n1 = n2 there is no interface and nothing is reflected: \
         exact Fresnel gives {exact} there, and common::optics::schlick returns {guarded} \
         before asking the formula. Schlick's polynomial is a fit, not physics: it only knows \
         R0 and the angle."
    );
    Ok(Measured {
        answer: Expected::Number(unguarded),
        explanation,
    })
}

fn critical_inside() -> Result<Measured> {
    let scene = lesson_scene::<Switches>()?;
    let n = ior(&scene, "glass")?;
    let critical = critical_angle(n, 1.0).ok_or_else(|| anyhow!("glass has no critical angle"))?;
    // sin θi = n sin θt: the impact parameter whose inside angle is the critical one.
    let fraction = (n * critical.sin()).min(1.0);
    let lesson: Switches = switches(&[])?;
    let events = render(&lesson, &scene, size(64, 36))?
        .stats
        .total_internal_reflections;
    let explanation = format!(
        "Inside the glass ({n}) the critical angle is {:.1}°, and sin θt = sin θi / {n} reaches \
         sin {:.1}° only when sin θi = {fraction:.3}: at the very rim, at grazing incidence. \
         Every other ray inside meets the surface below the critical angle (a chord's two ends \
         make equal angles), so the default scene's tir_events is {events} at 64x36. Near the \
         rim R climbs towards 1, which is the Fresnel rim, not total internal reflection.",
        critical.to_degrees(),
        critical.to_degrees()
    );
    Ok(Measured {
        answer: Expected::Number(f64::from(fraction)),
        explanation,
    })
}

fn diamond_shadow() -> Result<Measured> {
    let scene = lesson_scene::<Switches>()?;
    let through = |name: &str| -> Result<f32> {
        let n = ior(&scene, name)?;
        Ok(fresnel(1.0, 1.0, n).transmittance().powi(2))
    };
    let (diamond, glass) = (through("diamond")?, through("glass")?);
    let explanation = format!(
        "Head on, diamond reflects R0 = {:.3} at each surface, so two crossings let {diamond:.3} \
         through: its shadow keeps {:.0} % of the light, against {:.0} % ({glass:.3}) behind \
         glass, {:.2} times as much light in the glass's shadow. --explain on a pixel in the \
         middle of the shadow shows the shadow ray's `through`. A flat grey disc where a \
         straight line puts it: the real ball would focus the light into a caustic.",
        1.0 - fresnel(1.0, 1.0, ior(&scene, "diamond")?).transmittance(),
        100.0 * diamond,
        100.0 * glass,
        glass / diamond
    );
    Ok(Measured {
        answer: Expected::Number(f64::from(diamond)),
        explanation,
    })
}
