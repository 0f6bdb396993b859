//! Lesson 02's questions: ε = 0, the largest scale ε = 10⁻² holds, and why `scaled` looks at
//! the ray's origin.

use anyhow::{Result, anyhow};
use common::render::Renderer;
use lesson02_epsilon::Offset;
use lesson02_epsilon::lab::sweep::{SCALES, sweep};

use crate::measure::{lesson_scene, render, size, switches};
use crate::question::{Expected, Kind, Measured, Question};

type Lesson01 = lesson01_mirror::Switches;
type Lesson02 = lesson02_epsilon::Switches;

/// The fixed ε whose largest scale question 2 asks for.
const EPSILON: f32 = 1.0e-2;

/// The scale of question 3.
const LARGE: &str = "1e4";

pub fn questions() -> Vec<Question> {
    vec![
        Question {
            key: "q1",
            text: "With --offset fixed --epsilon 0, is lesson 02's picture the same as lesson \
                   01's on the same scene, with less acne, or with more acne?",
            kind: Kind::Choice {
                options: &["same", "less-acne", "more-acne"],
            },
            hint: "Work out where offset_fixed puts the origin when ε is 0.",
            measure: epsilon_zero,
        },
        Question {
            key: "q2",
            text: "With --sweep at 160x90, what is the largest scale (as a power of ten: 3 for \
                   10^3) at which fixed ε = 10^-2 still has no acne? (exactly)",
            kind: Kind::Number {
                unit: "",
                tolerance: 0.0,
            },
            hint: "A hit point's rounding error is about ulp of its coordinates, x × 2^-23, and \
                   the scene's coordinates are a few units times the scale.",
            measure: largest_clean_scale,
        },
        Question {
            key: "q3",
            text: "At --scale 1e4, which offset leaves acne: ulps, scaled, both or neither?",
            kind: Kind::Choice {
                options: &["ulps", "scaled", "both", "neither"],
            },
            hint: "A point of the floor near the world origin has a tiny y, but it was computed \
                   from the camera's coordinates, 10^4 away: whose ulp is its error?",
            measure: origin_matters,
        },
    ]
}

fn epsilon_zero() -> Result<Measured> {
    let scene = lesson_scene::<Lesson02>()?;
    let settings = size(160, 90);
    let first = render(&switches::<Lesson01>(&[])?, &scene, settings)?;
    let fixed: Lesson02 = switches(&["--offset", "fixed", "--epsilon", "0"])?;
    let second = render(&fixed, &scene, settings)?;
    let (acne01, acne02) = (first.acne_pixels(), second.acne_pixels());
    let answer = if first.pixels == second.pixels && first.acne == second.acne {
        "same"
    } else if acne02 < acne01 {
        "less-acne"
    } else {
        "more-acne"
    };
    let explanation = format!(
        "offset_fixed moves the origin by ε along the normal, and p + 0·n is p, bit for bit: \
         every new ray starts exactly at the rounded hit point, as in lesson 01, so every ray \
         is the same ray and every pixel the same pixel ({acne01} pixels with acne in lesson 01 \
         at 160x90, {acne02} here). The fix is not the formula but a distance that clears the \
         rounding error."
    );
    Ok(Measured {
        answer: Expected::Choice(answer),
        explanation,
    })
}

fn largest_clean_scale() -> Result<Measured> {
    let scene = lesson_scene::<Lesson02>()?;
    let renderer = Renderer::new(None)?;
    let rows = sweep(&scene, size(160, 90), &renderer, &SCALES);
    let mut acne: Vec<(f32, f64)> = rows
        .iter()
        .filter(|row| row.offset == Offset::Fixed && row.epsilon == EPSILON)
        .map(|row| (row.scale, row.acne))
        .collect();
    acne.sort_by(|a, b| a.0.total_cmp(&b.0));
    let largest = acne
        .iter()
        .skip_while(|(scale, _)| *scale < 1.0)
        .take_while(|(_, acne)| *acne == 0.0)
        .last()
        .map(|(scale, _)| *scale)
        .ok_or_else(|| anyhow!("ε = {EPSILON} has acne at scale 1"))?;
    let exponent = largest.log10().round();
    let next = acne.iter().find(|(scale, _)| *scale > largest);
    let after = next.map_or(String::new(), |(scale, fraction)| {
        format!(
            ", and at 10^{} {:.2} % of the pixels have acne",
            scale.log10().round(),
            100.0 * fraction
        )
    });
    let step = |x: f32| x * 2f32.powi(-23);
    let explanation = format!(
        "The scene spans about 6 units (the camera's distance), times the scale. At 10^{exponent} \
         its coordinates are about {:.0e}, whose ulp, x × 2^-23, is {:.1e}: still under ε = \
         10^-2, which clears the rounding error. Ten times larger, the ulp is {:.1e}, and ε no \
         longer covers it{after}. A fixed ε is right only for a range of scene sizes.",
        6.0 * largest,
        step(6.0 * largest),
        step(60.0 * largest)
    );
    Ok(Measured {
        answer: Expected::Number(f64::from(exponent)),
        explanation,
    })
}

fn origin_matters() -> Result<Measured> {
    let scene = lesson_scene::<Lesson02>()?;
    let settings = size(160, 90);
    let acne = |offset: &str| -> Result<usize> {
        let lesson: Lesson02 = switches(&["--scale", LARGE, "--offset", offset])?;
        Ok(render(&lesson, &scene, settings)?.acne_pixels())
    };
    let (ulps, scaled) = (acne("ulps")?, acne("scaled")?);
    let answer = match (ulps > 0, scaled > 0) {
        (true, true) => "both",
        (true, false) => "ulps",
        (false, true) => "scaled",
        (false, false) => "neither",
    };
    let explanation = format!(
        "At 160x90 and scale 10^4, ulps leaves {ulps} pixels with acne and scaled {scaled}. A \
         point of the floor near the world origin has y near 0, so ulps steps it by 256 ulps of \
         a tiny number (or 1/65536). But the point was computed as origin + t·dir from the \
         camera's coordinates, about 10^4: its error is a few ulps of 10^4, far more. scaled \
         sizes its step from the largest coordinate of the hit point and of the ray's origin, \
         so it clears that error wherever the ray came from."
    );
    Ok(Measured {
        answer: Expected::Choice(answer),
        explanation,
    })
}
