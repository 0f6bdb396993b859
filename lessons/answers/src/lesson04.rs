//! Lesson 04's questions: Snell's window under diamond, from deeper, its brightness, a ball in
//! the water, and a camera inside a diamond.

use anyhow::{Result, anyhow, ensure};
use common::explain::{Explanation, Reached};
use common::image_io::srgb_encode;
use common::object::ObjectId;
use common::optics::{critical_angle, refractive_index};
use common::scene::Scene;
use lesson04_tir::{MAX_DEPTH, Switches};

use crate::measure::{
    lesson_scene, lesson_scene_with, pixels_of, render, size, sphere_of, switches, tree,
};
use crate::question::{Expected, Kind, Measured, Question};

/// The ball question 4 puts in the water, as the README gives it (its index is added).
const BALL: &str = "[[sphere]]\ncenter = [-0.4, -0.8, 0.3]\nradius = 0.3\nmaterial = \"ball\"\n\
                    [materials.ball]\nkind = \"dielectric\"\n";

/// The diamond ball question 5 puts around the camera, as the README gives it.
const DIAMOND: &str = "[[sphere]]\ncenter = [-0.6, -1.5, 0.0]\nradius = 1.0\n\
                       material = \"diamond\"\n[materials.diamond]\nkind = \"dielectric\"\n\
                       ior = \"diamond\"\n";

/// The depth of question 2.
const DEEPER: f32 = -2.5;

pub fn questions() -> Vec<Question> {
    vec![
        Question {
            key: "q1",
            text: "With --ior diamond, what is the window's radius on the picture, as a fraction \
                   of the half-height? (to 0.01)",
            kind: Kind::Number {
                unit: "",
                tolerance: 0.01,
            },
            hint: "tan θc / tan(vfov/2), with the critical angle of diamond into vacuum.",
            measure: diamond_window,
        },
        Question {
            key: "q2",
            text: "Move the camera deeper (y = -2.5): what grows, the window on the picture, the \
                   circle it cuts out of the water surface, both, or neither?",
            kind: Kind::Choice {
                options: &["picture", "circle", "both", "neither"],
            },
            hint: "The window is a cone of fixed half-angle θc around the vertical, whatever the \
                   depth.",
            measure: deeper_camera,
        },
        Question {
            key: "q3",
            text: "How many times as bright as the sky straight above the water is the middle of \
                   Snell's window? (to 0.02)",
            kind: Kind::Number {
                unit: "",
                tolerance: 0.02,
            },
            hint: "Lesson 03: what stays the same along a ray through an interface is L/n². \
                   Compare a pixel's value with and without --n-squared off.",
            measure: window_brightness,
        },
        Question {
            key: "q4",
            text: "Put the diamond ball of the README in the water: how many rays are totally \
                   reflected at its own surface? (exactly)",
            kind: Kind::Number {
                unit: "rays",
                tolerance: 0.0,
            },
            hint: "A ray enters a sphere bent to θt; at what angle does the chord meet the \
                   sphere again?",
            measure: ball_in_water,
        },
        Question {
            key: "q5",
            text: "Put the camera inside the README's diamond ball: how many times is a trapped \
                   camera ray totally reflected? (exactly)",
            kind: Kind::Number {
                unit: "reflections",
                tolerance: 0.0,
            },
            hint: "Every bounce inside a sphere meets it at the same angle: what ends the chain?",
            measure: trapped_in_diamond,
        },
    ]
}

/// An index by its name.
fn index(name: &str) -> Result<f32> {
    refractive_index(name).ok_or_else(|| anyhow!("no index called {name}"))
}

fn diamond_window() -> Result<Measured> {
    let scene = lesson_scene::<Switches>()?;
    let half = (scene.camera.vfov / 2.0).to_radians().tan();
    let radius = |name: &str| -> Result<(f32, f32)> {
        let angle = critical_angle(index(name)?, index("vacuum")?)
            .ok_or_else(|| anyhow!("{name} has no critical angle"))?;
        Ok((angle.to_degrees(), angle.tan() / half))
    };
    let ((diamond, answer), (water, of_water)) = (radius("diamond")?, radius("water")?);
    let edge = window_edge(&scene, &["--ior", "diamond"])?;
    let explanation = format!(
        "Diamond's critical angle into vacuum is {diamond:.1}°, so the window's radius is \
         tan {diamond:.1}° / tan {}° = {answer:.3} of the half-height (water's, {water:.1}°, gives \
         {of_water:.3}). Rendered with --tir off at 160x90, the window's edge on the centre row is \
         {edge} pixels from the middle, {:.3} of the 45-pixel half-height. The denser the \
         water, the smaller the cone the whole sky is squeezed into, and the more of the surface \
         is a mirror.",
        scene.camera.vfov / 2.0,
        f64::from(edge) / 45.0
    );
    Ok(Measured {
        answer: Expected::Number(f64::from(answer)),
        explanation,
    })
}

/// How far from the middle Snell's window reaches on the centre row of a 160x90 render with
/// `--tir off` (black outside the window) and `flags`, in pixels.
fn window_edge(scene: &Scene, flags: &[&str]) -> Result<u32> {
    let mut all = vec!["--tir", "off"];
    all.extend_from_slice(flags);
    let settings = size(160, 90);
    let frame = render(&switches::<Switches>(&all)?, scene, settings)?;
    let row = &frame.pixels[(45 * settings.width) as usize..][..settings.width as usize];
    let lit = row.iter().filter(|p| p.max_element() > 0.0).count() as u32;
    ensure!(lit > 0, "no window on the centre row");
    Ok(lit / 2)
}

fn deeper_camera() -> Result<Measured> {
    let scene = lesson_scene::<Switches>()?;
    let mut deeper = scene.clone();
    deeper.camera.position.y = DEEPER;
    let (near, far) = (window_edge(&scene, &[])?, window_edge(&deeper, &[])?);
    let half = (scene.camera.vfov / 2.0).to_radians().tan();
    // The surface is at y = 0: the edge's ray rises by the depth while it goes out by
    // depth × tan of its angle, which the pixel gives.
    let circle = |edge: u32, depth: f32| depth * edge as f32 / 45.0 * half;
    let (small, large) = (circle(near, -scene.camera.position.y), circle(far, -DEEPER));
    let picture = far > near + 1;
    let grows = large > 1.05 * small;
    let answer = match (picture, grows) {
        (true, true) => "both",
        (true, false) => "picture",
        (false, true) => "circle",
        (false, false) => "neither",
    };
    let explanation = format!(
        "At 160x90 the window's edge on the centre row is {near} pixels from the middle at y = \
         {}, and {far} at y = {DEEPER}: on the picture it stays the same, since it is the cone \
         of half-angle θc around the vertical, which the camera sees at the same angles from \
         any depth. The circle that cone cuts out of the surface grows with the depth, depth × \
         tan θc: {small:.2} units in radius from the default depth, {large:.2} from {}.",
        scene.camera.position.y, -DEEPER
    );
    Ok(Measured {
        answer: Expected::Choice(answer),
        explanation,
    })
}

fn window_brightness() -> Result<Measured> {
    let scene = lesson_scene::<Switches>()?;
    // An odd size, so that one pixel's ray goes straight up, clear of the bubble and buoys.
    let settings = size(33, 19);
    let middle = (9 * settings.width + 16) as usize;
    let value = |flags: &[&str]| -> Result<common::Vec3> {
        Ok(render(&switches::<Switches>(flags)?, &scene, settings)?.pixels[middle])
    };
    let (through, sky) = (value(&[])?, value(&["--n-squared", "off"])?);
    let ratio = through.element_sum() / sky.element_sum();
    let srgb = through.to_array().map(srgb_encode);
    let explanation = format!(
        "The middle pixel is {through:.3} with n² and {sky:.3} (the sky straight up) without: \
         {ratio:.3} times as bright, (1.333)². Light squeezed into the denser water is \
         concentrated into a narrower cone of directions, so its radiance grows by n². At \
         exposure 0 that clips: sRGB {srgb:?}, near white though the sky is blue. Press - in \
         the window to take a stop or two off, and the window's middle turns blue; near its \
         edge, the window shows the horizon, where the sky itself is pale."
    );
    Ok(Measured {
        answer: Expected::Number(f64::from(ratio)),
        explanation,
    })
}

/// Every node of a pixel's tree that met `material`: how many were totally reflected there,
/// and how many arrived from inside.
fn at_surface(explained: &Explanation, material: &str) -> (usize, usize) {
    let (mut total, mut inside) = (0, 0);
    for node in explained.tree.walk() {
        if let Reached::Surface(s) = &node.reached
            && s.material == material
        {
            total += usize::from(node.total_internal_reflection);
            inside += usize::from(!s.front_face);
        }
    }
    (total, inside)
}

/// Of the pixels that see `material`'s sphere first at 48x27, the rays totally reflected at
/// its surface and the rays that met it from inside.
fn tir_at(scene: &Scene, material: &str) -> Result<(usize, usize)> {
    let lesson: Switches = switches(&[])?;
    let settings = size(48, 27);
    let sphere = ObjectId::Sphere(sphere_of(scene, material)? as u32);
    let pixels = pixels_of(scene, settings, sphere);
    ensure!(!pixels.is_empty(), "the {material} ball is not in view");
    pixels.into_iter().try_fold((0, 0), |(t, i), pixel| {
        let (total, inside) = at_surface(&tree(&lesson, scene, settings, pixel)?, material);
        Ok((t + total, i + inside))
    })
}

fn ball_in_water() -> Result<Measured> {
    let glass = lesson_scene_with::<Switches>(&format!("{BALL}ior = \"glass\"\n"))?;
    let diamond = lesson_scene_with::<Switches>(&format!("{BALL}ior = \"diamond\"\n"))?;
    let (of_glass, _) = tir_at(&glass, "ball")?;
    let (answer, inside) = tir_at(&diamond, "ball")?;
    let events = |scene: &Scene| -> Result<u64> {
        let lesson: Switches = switches(&[])?;
        Ok(render(&lesson, scene, size(160, 90))?
            .stats
            .total_internal_reflections)
    };
    let without = events(&lesson_scene::<Switches>()?)?;
    let explanation = format!(
        "Of the rays through the ball's pixels at 48x27, {inside} meet its surface from inside \
         as a diamond, and {answer} of them are totally reflected ({of_glass} as glass). A ray \
         from the water enters bent to θt, below the critical angle of diamond into water, and \
         a chord of a sphere meets it at the same angle at both ends: the way out is always \
         open. tir_events at 160x90 moves from {without} without the ball to {} with the glass \
         one and {} with the diamond because the ball changes which rays meet the water surface, \
         and where. To see TIR the light must start in the denser medium, or meet surfaces that \
         are not one sphere.",
        events(&glass)?,
        events(&diamond)?
    );
    Ok(Measured {
        answer: Expected::Number(answer as f64),
        explanation,
    })
}

fn trapped_in_diamond() -> Result<Measured> {
    let scene = lesson_scene_with::<Switches>(DIAMOND)?;
    let ball = &scene.spheres[sphere_of(&scene, "diamond")?];
    ensure!(
        ball.center.distance(scene.camera.position) < ball.radius,
        "the camera is not inside the diamond"
    );
    let lesson: Switches = switches(&[])?;
    let settings = size(48, 27);
    let (mut trapped, mut black, mut most) = (0, 0, 0);
    for y in 0..settings.height {
        for x in 0..settings.width {
            let explained = tree(&lesson, &scene, settings, (x, y))?;
            if !explained.tree.total_internal_reflection {
                continue;
            }
            trapped += 1;
            black += usize::from(explained.value.max_element() == 0.0);
            most = most.max(at_surface(&explained, "diamond").0);
        }
    }
    ensure!(trapped > 0, "no camera ray is trapped");
    let explanation = format!(
        "A trapped ray meets the sphere beyond 24.4° at every bounce, since a chord makes the \
         same angle at both ends: nothing lets it out. What ends it is MAX_DEPTH = {MAX_DEPTH}: \
         the ray of depth {MAX_DEPTH} is not traced on, and the pixel gets black. At 48x27, \
         {trapped} camera rays are trapped, {black} of their pixels are black, and the longest \
         chain has {most} total reflections. Lesson 06 makes that limit a switch."
    );
    Ok(Measured {
        answer: Expected::Number(most as f64),
        explanation,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The balls measured are the ones the README tells the student to add.
    #[test]
    fn the_balls_are_the_readme_s() {
        let readme = include_str!("../../lesson04_tir/README.md");
        for scene in [BALL, DIAMOND] {
            for line in scene
                .lines()
                .filter(|l| l.starts_with("center") || l.starts_with("radius"))
            {
                assert!(readme.contains(&format!("`{line}`")), "{line}");
            }
        }
    }
}
