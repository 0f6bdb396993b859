//! Lesson 03's questions: a ball of index 1, glass in water, the incident offset, and a floor
//! made of water.

use anyhow::{Result, anyhow, ensure};
use common::Vec3;
use common::camera::Camera;
use common::explain::Reached;
use common::material::{Dielectric, Material};
use common::object::ObjectId;
use common::optics::{refract, refractive_index};
use common::render::camera_ray;
use common::scene::Scene;
use lesson03_snell::{MAX_DEPTH, Switches};

use crate::measure::{
    ior, lesson_scene, material, middle, pixel_stats, pixels_of, plane_of, render, size, sphere_of,
    switches, tree, visibly_different,
};
use crate::question::{Expected, Kind, Measured, Question};

/// The angle of incidence of question 2, in degrees.
const INCIDENCE: f32 = 45.0;

pub fn questions() -> Vec<Question> {
    vec![
        Question {
            key: "q1",
            text: "With --ior vacuum, what is left of the solid ball, shadow aside: nothing, its \
                   outline, or a dim disc?",
            kind: Kind::Choice {
                options: &["nothing", "outline", "dim-disc"],
            },
            hint: "What does refract return for eta = 1, and what does (n1/n2)² scale the light by?",
            measure: index_one,
        },
        Question {
            key: "q2",
            text: "A glass ball inside a water ball: by how many degrees does a ray meeting the \
                   glass at 45° from its normal turn there? (to 0.5°)",
            kind: Kind::Number {
                unit: "°",
                tolerance: 0.5,
            },
            hint: "Snell's law with n1 the water's index, n2 the glass's: compare eta with \
                   1/1.52.",
            measure: glass_in_water,
        },
        Question {
            key: "q3",
            text: "With --refraction-offset incident, how many refracted rays does the camera ray \
                   through the middle of the solid ball cast? (exactly)",
            kind: Kind::Number {
                unit: "rays",
                tolerance: 0.0,
            },
            hint: "Follow one ray with --explain: where does each refracted ray start, and what \
                   does it meet first?",
            measure: incident_offset,
        },
        Question {
            key: "q4",
            text: "Make the floor water (a dielectric, ior = \"water\"): what does the camera, \
                   above it, see where the floor was: the wall, the sky, or black?",
            kind: Kind::Choice {
                options: &["wall", "sky", "black"],
            },
            hint: "The floor is now a half-space: water below y = 0. Where do the rays that enter \
                   it go on to?",
            measure: water_floor,
        },
    ]
}

fn index_one() -> Result<Measured> {
    let scene = lesson_scene::<Switches>()?;
    let ball = sphere_of(&scene, "glass")?;
    let mut without = scene.clone();
    without.spheres.remove(ball);
    let lesson: Switches = switches(&["--ior", "vacuum"])?;
    let settings = size(160, 90);
    let differ = visibly_different(
        &render(&lesson, &scene, settings)?,
        &render(&lesson, &without, settings)?,
    );
    let pixels = pixels_of(&scene, settings, ObjectId::Sphere(ball as u32));
    let camera = Camera::new(&scene.camera, settings.width, settings.height);
    let media = scene.media_at(scene.camera.position);
    let (mut shadow, mut other) = (0, 0);
    for &(x, y) in &pixels {
        if !differ[(y * settings.width + x) as usize] {
            continue;
        }
        // Seen straight through the ball: a point of its own shadow, or something else?
        let ray = camera_ray(&camera, &media, settings, x, y, 0);
        let behind = without.hit(&ray, f32::INFINITY);
        let shaded = behind.is_some_and(|hit| in_shadow_of(&scene, ball, hit.point));
        if shaded { shadow += 1 } else { other += 1 }
    }
    let answer = match other {
        0 => "nothing",
        n if n * 5 < pixels.len() => "outline",
        _ => "dim-disc",
    };
    let explanation = format!(
        "Of the ball's {} pixels at 160x90, {other} differ visibly from the scene without it, \
         besides {shadow} that show its own shadow through it. With n1 = n2, eta = 1 and refract \
         returns d unchanged, bit for bit; (n1/n2)² is 1; and this lesson reflects nothing off \
         glass yet. The ray goes on as if the ball were not there. Its shadow stays: shadow \
         rays stop at glass here, whatever its index (lesson 05 revisits it).",
        pixels.len()
    );
    Ok(Measured {
        answer: Expected::Choice(answer),
        explanation,
    })
}

/// True when the straight line from `point` to one of the scene's lights passes through
/// sphere `ball`.
fn in_shadow_of(scene: &Scene, ball: usize, point: Vec3) -> bool {
    let sphere = &scene.spheres[ball];
    scene.lights.iter().any(|light| {
        let to_light = light.position - point;
        let t = (sphere.center - point).dot(to_light) / to_light.length_squared();
        let closest = point + t.clamp(0.0, 1.0) * to_light;
        closest.distance(sphere.center) < sphere.radius
    })
}

fn glass_in_water() -> Result<Measured> {
    let scene = lesson_scene::<Switches>()?;
    let glass = ior(&scene, "glass")?;
    let water = refractive_index("water").ok_or_else(|| anyhow!("no index called water"))?;
    let turn = |n1: f32| -> Result<f32> {
        let angle = INCIDENCE.to_radians();
        let incident = Vec3::new(angle.sin(), -angle.cos(), 0.0);
        let refracted = refract(incident, Vec3::Y, n1 / glass)
            .ok_or_else(|| anyhow!("no refracted ray entering glass"))?;
        Ok(incident.angle_between(refracted).to_degrees())
    };
    let (in_water, in_air) = (turn(water)?, turn(1.0)?);
    let explanation = format!(
        "From water, eta = {water}/{glass} = {:.3}, much closer to 1 than {:.3} from air: at \
         {INCIDENCE}° the ray turns by {in_water:.1}° instead of {in_air:.1}°. The glass bends \
         less in water, but the water ball is a lens itself and bends the ray on the way in: \
         what counts at each surface is the ratio of the indices on its two sides.",
        water / glass,
        1.0 / glass
    );
    Ok(Measured {
        answer: Expected::Number(f64::from(in_water)),
        explanation,
    })
}

fn incident_offset() -> Result<Measured> {
    let scene = lesson_scene::<Switches>()?;
    let ball = ObjectId::Sphere(sphere_of(&scene, "glass")? as u32);
    let settings = size(160, 90);
    let pixels = pixels_of(&scene, settings, ball);
    let centre = middle(&pixels).ok_or_else(|| anyhow!("the solid ball is not in view"))?;
    let lesson: Switches = switches(&["--refraction-offset", "incident"])?;
    let (value, stats) = pixel_stats(&lesson, &scene, settings, centre);
    let frame = render(&lesson, &scene, settings)?;
    let black = pixels
        .iter()
        .filter(|&&(x, y)| frame.pixels[(y * settings.width + x) as usize] == Vec3::ZERO)
        .count();
    let explanation = format!(
        "Placed on the incident side, each refracted ray starts just outside the surface it \
         crosses, meets that surface again at once, and each such crossing flips its medium \
         back: it never gets inside. The chain goes on, one ray deeper each time, until \
         MAX_DEPTH = {MAX_DEPTH} ends it in black (pixel {centre:?} of 160x90 comes back \
         {:.3}). Rounding plays no part: every ray of the ball does the same, so {black} of \
         its {} pixels are black, not speckled.",
        value.max_element(),
        pixels.len()
    );
    Ok(Measured {
        answer: Expected::Number(stats.refraction as f64),
        explanation,
    })
}

fn water_floor() -> Result<Measured> {
    let mut scene = lesson_scene::<Switches>()?;
    let floor = plane_of(&scene, "floor")?;
    let id = material(&scene, "floor")?;
    let water = refractive_index("water").ok_or_else(|| anyhow!("no index called water"))?;
    scene.materials[id.0 as usize] = Material::Dielectric(Dielectric {
        ior: water,
        thin_walled: false,
        priority: 0,
        tint: Vec3::ONE,
    });
    let camera_in = scene.media_at(scene.camera.position).objects().count();
    ensure!(camera_in == 0, "the camera is inside {camera_in} media");
    let lesson: Switches = switches(&[])?;
    let settings = size(80, 45);
    let (mut wall, mut sky, mut black) = (0, 0, 0);
    for pixel in pixels_of(&scene, settings, ObjectId::Plane(floor as u32)) {
        let explained = tree(&lesson, &scene, settings, pixel)?;
        let beyond = explained.tree.children.first().map(|child| &child.reached);
        match beyond {
            Some(Reached::Surface(s)) if s.material == "wall" => wall += 1,
            Some(Reached::Background) => sky += 1,
            _ => black += 1,
        }
    }
    let answer = if wall >= sky && wall >= black {
        "wall"
    } else if sky >= black {
        "sky"
    } else {
        "black"
    };
    let explanation = format!(
        "A plane is a half-space: the side its normal points away from is inside, so the water \
         fills everything below y = 0 and the camera, above it, is in vacuum. Of the floor's \
         pixels at 80x45, the refracted rays of {wall} meet the wall, which goes on under the \
         water, {sky} escape to the sky and {black} end otherwise. The wall under water is bent \
         up towards the surface, and dim: shadow rays stop at the water, so only the ambient \
         light shades it (and the balls now sit in the water)."
    );
    Ok(Measured {
        answer: Expected::Choice(answer),
        explanation,
    })
}
