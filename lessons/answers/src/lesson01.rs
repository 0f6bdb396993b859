//! Lesson 01's questions: a gold mirror, a mirror floor's horizon, two facing mirrors.

use anyhow::{Result, anyhow, ensure};
use common::Vec3;
use common::camera::Camera;
use common::material::Material;
use common::object::ObjectId;
use common::scene::Scene;
use lesson01_mirror::{MAX_DEPTH, Switches};

use crate::measure::{
    first_hits, lesson_scene, material, pixel_stats, render, size, switches, workbook_scene,
};
use crate::question::{Expected, Kind, Measured, Question};

/// The tint the README gives for gold.
const GOLD: Vec3 = Vec3::new(1.0, 0.78, 0.34);

pub fn questions() -> Vec<Question> {
    vec![
        Question {
            key: "q1",
            text: "Make the chrome sphere gold: whose pixels change colour, the mirror's only, \
                   the mirror's and the floor's, or every object's?",
            kind: Kind::Choice {
                options: &["mirror", "mirror-and-floor", "every-object"],
            },
            hint: "Which rays ever look at the mirror: the camera's, the shadow rays, both?",
            measure: gold_mirror,
        },
        Question {
            key: "q2",
            text: "Make the floor a mirror: at which row of the 960x540 picture (0 at the top) \
                   is the horizon? (to 2 rows)",
            kind: Kind::Number {
                unit: "rows",
                tolerance: 2.0,
            },
            hint: "The horizon is where the camera's rays are level; the camera looks down from \
                   y = 1.6 at a point 6 units away at y = 0.8, with vfov 40°.",
            measure: mirror_floor_horizon,
        },
        Question {
            key: "q3",
            text: "Give lesson 06's two facing mirror balls intensity 1.0 and render them with \
                   lesson 01: how many reflected rays, at most, does one camera ray lead to? \
                   (exactly)",
            kind: Kind::Number {
                unit: "rays",
                tolerance: 0.0,
            },
            hint: "Nothing fades between two mirrors of intensity 1.0: what else ends a path in \
                   this lesson?",
            measure: facing_mirrors,
        },
    ]
}

fn gold_mirror() -> Result<Measured> {
    let lesson: Switches = switches(&[])?;
    let scene = lesson_scene::<Switches>()?;
    let chrome = material(&scene, "chrome")?;
    let mut gold = scene.clone();
    match &mut gold.materials[chrome.0 as usize] {
        Material::Mirror(mirror) => mirror.tint = GOLD,
        _ => return Err(anyhow!("`chrome` is not a mirror")),
    }
    let settings = size(160, 90);
    let (before, after) = (
        render(&lesson, &scene, settings)?,
        render(&lesson, &gold, settings)?,
    );
    let floor = material(&scene, "floor")?;
    let hits = first_hits(&scene, settings);
    let (mut mirror, mut on_floor, mut others) = (0, 0, 0);
    for (i, (a, b)) in before.pixels.iter().zip(&after.pixels).enumerate() {
        if (*a - *b).abs().max_element() == 0.0 {
            continue;
        }
        let made_of = hits[i].map(|object| scene_material(&scene, object));
        match made_of {
            Some(m) if m == chrome.0 => mirror += 1,
            Some(m) if m == floor.0 => on_floor += 1,
            _ => others += 1,
        }
    }
    ensure!(
        mirror > 0,
        "the gold tint changed none of the mirror's pixels"
    );
    let answer = match (on_floor, others) {
        (0, 0) => "mirror",
        (_, 0) => "mirror-and-floor",
        _ => "every-object",
    };
    let explanation = format!(
        "{mirror} pixels change, {on_floor} of the floor's and {others} of the other objects'. \
         A matte surface is lit by shadow rays aimed at the lights, and a shadow ray only asks \
         whether something is in the way, never what colour it is: the mirror's tint cannot \
         reach the floor or the balls. Only a ray that bounces off the mirror carries the \
         tint, so gold appears where the camera sees the mirror, and the other objects look \
         gold only inside it."
    );
    Ok(Measured {
        answer: Expected::Choice(answer),
        explanation,
    })
}

/// The material index of `object`'s material.
fn scene_material(scene: &Scene, object: ObjectId) -> u32 {
    match object {
        ObjectId::Sphere(i) => scene.spheres[i as usize].material.0,
        ObjectId::Plane(i) => scene.planes[i as usize].material.0,
    }
}

fn mirror_floor_horizon() -> Result<Measured> {
    let scene = lesson_scene::<Switches>()?;
    let (width, height) = (960, 540);
    let camera = Camera::new(&scene.camera, width, height);
    // The first row whose rays (down the left edge, clear of every object) point downwards:
    // the first that an infinite floor, mirror or not, fills.
    let row = (0..height)
        .find(|&y| {
            let v = (y as f32 + 0.5) / height as f32;
            camera.ray(0.5 / width as f32, v).dir.y < 0.0
        })
        .ok_or_else(|| anyhow!("no ray of the picture points down"))?;
    let forward = (scene.camera.look_at - scene.camera.position).normalize();
    let pitch = (-forward.y).asin().to_degrees();
    let half = (scene.camera.vfov / 2.0).to_radians().tan();
    let above = height as f32 / 2.0 * pitch.to_radians().tan() / half;
    let explanation = format!(
        "The camera looks down by {pitch:.2}°, so level rays leave {above:.1} rows above the \
         middle of the picture ({} × tan {pitch:.2}° / tan {}°): the horizon is row {row}. A \
         mirror floor flips every ray's y: the pixel k rows below the horizon shows the sky k \
         rows above it, mirrored. Both meet at the sky's pale bottom, without a seam, and the \
         picture below the horizon is the sky upside down (with the balls, and the mirror \
         sphere showing the floor showing the sky).",
        height / 2,
        scene.camera.vfov / 2.0
    );
    Ok(Measured {
        answer: Expected::Number(f64::from(row)),
        explanation,
    })
}

fn facing_mirrors() -> Result<Measured> {
    let lesson: Switches = switches(&[])?;
    let mut scene = workbook_scene("lesson06_ray_depth.toml")?;
    let mirror = material(&scene, "mirror")?;
    match &mut scene.materials[mirror.0 as usize] {
        Material::Mirror(m) => m.intensity = 1.0,
        _ => return Err(anyhow!("`mirror` is not a mirror")),
    }
    let settings = size(64, 36);
    let counts: Vec<u64> = (0..settings.height)
        .flat_map(|y| (0..settings.width).map(move |x| (x, y)))
        .map(|pixel| pixel_stats(&lesson, &scene, settings, pixel).1.reflection)
        .collect();
    let most = counts.iter().copied().max().unwrap_or(0);
    let reaching = counts.iter().filter(|&&n| n == most).count();
    let explanation = format!(
        "A path stops after MAX_DEPTH = {MAX_DEPTH} bounces and returns black: a ray of depth \
         {MAX_DEPTH} that meets a mirror spawns nothing. With intensity 1.0 nothing fades on the \
         way, so the depth limit is all that ends a ray caught between the mirrors, and {reaching} \
         of the {} pixels (at 64x36) reach it, with {most} reflected rays each (lesson 01's acne \
         adds no bounce: a ray caught inside its own mirror spends the same depth). Lesson 06 \
         is about choosing that number.",
        counts.len()
    );
    Ok(Measured {
        answer: Expected::Number(most as f64),
        explanation,
    })
}
