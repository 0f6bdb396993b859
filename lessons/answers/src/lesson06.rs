//! Lesson 06's questions: the bubble that makes a tree, the depth at which a background stops
//! changing, lossless mirrors, and Russian roulette's odds.

use anyhow::{Result, anyhow, ensure};
use common::material::Material;
use common::optics::normal_reflectance;
use common::render::Frame;
use common::scene::Scene;
use lesson06_ray_depth::Switches;

use crate::measure::{differing_pixels, ior, lesson_scene, material, render, size, switches};
use crate::question::{Expected, Kind, Measured, Question};

/// The depth question 2 renders at, and the one it compares with, deep enough to have settled.
const SHALLOW: u32 = 2;
const SETTLED: u32 = 16;

/// The limits of question 3: at intensity 0.9, two bounces weigh 0.81, under the weight.
const MIRROR_DEPTH: u32 = 2;
const MIRROR_WEIGHT: f32 = 0.85;

/// The roulette threshold of question 4.
const THRESHOLD: f32 = 0.1;

pub fn questions() -> Vec<Question> {
    vec![
        Question {
            key: "q1",
            text: "The diamond alone (with its bubble, and without), at --max-depth 12 \
                   --min-weight 0 (64x36): in which does rays_by_depth grow from depth 9 to 11?",
            kind: Kind::Choice {
                options: &["with-bubble", "without-bubble", "both", "neither"],
            },
            hint: "In a ball, one ray inside leaves and one goes on at each surface. What does a \
                   ray that meets the bubble split into, and where do both go?",
            measure: bubble_tree,
        },
        Question {
            key: "q2",
            text: "At --max-depth 2 (160x90), which of --on-depth-exhausted black and \
                   background leaves fewer pixels visibly off depth 16?",
            kind: Kind::Choice {
                options: &["black", "background"],
            },
            hint: "What does each put in place of a ray not cast, and what would that ray have \
                   found, mostly?",
            measure: closer_when_shallow,
        },
        Question {
            key: "q3",
            text: "The two mirrors alone on the floor, intensity 1.0, --max-depth 2 --min-weight \
                   0.85: which ends the rays between them, max-depth, min-weight or both?",
            kind: Kind::Choice {
                options: &["max-depth", "min-weight", "both"],
            },
            hint: "A branch's weight is the product of the factors along it: what is a mirror's \
                   factor now?",
            measure: lossless_mirrors,
        },
        Question {
            key: "q4",
            text: "Russian roulette with W = 0.1: what fraction of the glass ball's head-on \
                   reflections (weight R0) survive? (to 0.02)",
            kind: Kind::Number {
                unit: "",
                tolerance: 0.02,
            },
            hint: "A branch of weight w < W goes on with probability w/W.",
            measure: roulette,
        },
    ]
}

/// How many times as many rays as at depth 9 the render casts at depth 11.
fn growth(scene: &Scene) -> Result<f64> {
    let lesson: Switches = switches(&["--max-depth", "12", "--min-weight", "0"])?;
    let depths = render(&lesson, scene, size(64, 36))?.stats.by_depth;
    ensure!(depths[9] > 0, "no ray at depth 9");
    Ok(depths[11] as f64 / depths[9] as f64)
}

fn bubble_tree() -> Result<Measured> {
    let mut scene = lesson_scene::<Switches>()?;
    let (diamond, bubble) = (material(&scene, "diamond")?, material(&scene, "air")?);
    scene
        .spheres
        .retain(|s| s.material == diamond || s.material == bubble);
    let mut without = scene.clone();
    without.spheres.retain(|s| s.material != bubble);
    let (with, none) = (growth(&scene)?, growth(&without)?);
    let answer = match (with > 1.1, none > 1.1) {
        (true, true) => "both",
        (true, false) => "with-bubble",
        (false, true) => "without-bubble",
        (false, false) => "neither",
    };
    let explanation = format!(
        "From depth 9 to 11 the rays grow {with:.2} times with the bubble and {none:.2} times \
         without, on the floor with the diamond alone. In a plain ball every split sends one ray out of it and one on inside: a \
         chain, as many rays at each depth as at the last. A ray that meets the bubble splits \
         into two that both stay in the diamond, one reflected off the bubble and one refracted \
         into it: inside the diamond the tree branches, and it grows by a factor at every \
         bounce."
    );
    Ok(Measured {
        answer: Expected::Choice(answer),
        explanation,
    })
}

/// How many pixels of the render at `--max-depth` [`SHALLOW`] with `exhausted` for the rays
/// out of depth are more than 2 levels from depth [`SETTLED`], at 160x90, as `--compare`
/// counts them.
fn off_at_shallow(scene: &Scene, exhausted: &str) -> Result<usize> {
    let at = |depth: u32| -> Result<Frame> {
        let depth = depth.to_string();
        let flags = ["--max-depth", &depth, "--on-depth-exhausted", exhausted];
        render(&switches::<Switches>(&flags)?, scene, size(160, 90))
    };
    Ok(differing_pixels(&at(SHALLOW)?, &at(SETTLED)?))
}

fn closer_when_shallow() -> Result<Measured> {
    let scene = lesson_scene::<Switches>()?;
    let (background, black) = (
        off_at_shallow(&scene, "background")?,
        off_at_shallow(&scene, "black")?,
    );
    let answer = if background < black {
        "background"
    } else {
        "black"
    };
    let explanation = format!(
        "At 160x90, depth {SHALLOW} leaves {black} pixels more than 2 levels from depth \
         {SETTLED} with black, and {background} with background. A ray out of depth stands for \
         the light it would have found: black puts none, wrong by all of it; background puts \
         what the sky in its direction gives, which is what most deeper rays end up seeing once \
         they leave the glass. Deeper, the rays left are mostly those trapped in the diamond and \
         its bubble, where the sky is no better a guess, and black can come out ahead; in a \
         white furnace background is exact at any depth."
    );
    Ok(Measured {
        answer: Expected::Choice(answer),
        explanation,
    })
}

/// The rays that `--max-depth` [`MIRROR_DEPTH`] and `--min-weight` [`MIRROR_WEIGHT`] keep
/// from being cast between the two mirrors of `intensity`, alone on the floor, at 160x90.
fn stopped_between_mirrors(intensity: f32) -> Result<(u64, u64)> {
    let mut scene = lesson_scene::<Switches>()?;
    let mirror = material(&scene, "mirror")?;
    match &mut scene.materials[mirror.0 as usize] {
        Material::Mirror(m) => m.intensity = intensity,
        _ => return Err(anyhow!("`mirror` is not a mirror")),
    }
    scene.spheres.retain(|s| s.material == mirror);
    let (depth, weight) = (MIRROR_DEPTH.to_string(), MIRROR_WEIGHT.to_string());
    let lesson: Switches = switches(&["--max-depth", &depth, "--min-weight", &weight])?;
    let stats = render(&lesson, &scene, size(160, 90))?.stats;
    Ok((stats.out_of_depth, stats.below_min_weight))
}

fn lossless_mirrors() -> Result<Measured> {
    let (depth, weight) = stopped_between_mirrors(1.0)?;
    let (lossy_depth, lossy_weight) = stopped_between_mirrors(0.9)?;
    ensure!(depth + weight > 0, "no ray between the mirrors was stopped");
    let answer = match (depth > 0, weight > 0) {
        (true, false) => "max-depth",
        (false, true) => "min-weight",
        _ => "both",
    };
    let explanation = format!(
        "At 160x90, intensity 1.0 leaves {depth} rays out of depth and {weight} below the \
         minimum weight; 0.9 left {lossy_depth} and {lossy_weight}. A branch's weight is the \
         product of its factors: at 0.9 it falls to 0.81 after two bounces, under \
         {MIRROR_WEIGHT}, but a mirror of intensity 1.0 passes its whole weight on, so \
         --min-weight never ends its rays, and only the depth limit does. Between lossless \
         mirrors the minimum weight saves nothing: the cost is set by the depth alone."
    );
    Ok(Measured {
        answer: Expected::Choice(answer),
        explanation,
    })
}

fn roulette() -> Result<Measured> {
    let scene = lesson_scene::<Switches>()?;
    let r0 = normal_reflectance(1.0, ior(&scene, "glass")?);
    let survive = r0 / THRESHOLD;
    let explanation = format!(
        "The head-on reflection off glass weighs R0 = {r0:.4}, under W = {THRESHOLD}: it survives \
         with probability w/W = {survive:.3}, and a survivor is multiplied by W/w = {:.2}. On \
         average it brings back (w/W)(W/w) = 1 times its light, so the image is right on \
         average, though most such branches are never traced. The price is noise, which many samples \
         per pixel average away; --min-weight W instead drops those branches and is wrong by \
         what they carry, without noise.",
        1.0 / survive
    );
    Ok(Measured {
        answer: Expected::Number(f64::from(survive)),
        explanation,
    })
}
