//! Lesson 06, ray depth: the white furnace against its closed form, pixel by pixel; the ray
//! counts of hand-counted scenes at depths 0 to 3; each `--on-depth-exhausted`; the split
//! depths; `--min-weight`; the chart's numbers; and the snapshots.
//!
//! # The white furnace
//! A sphere of a clear dielectric in a constant background of radiance 1, with nothing else in
//! the scene, must vanish: every split sends the fractions R and T = 1 − R on, and every ray
//! that leaves ends in the background. What a depth limit takes away has a closed form per
//! pixel. The camera ray meets the sphere at angle θ (from the pixel, `sin θ` is the ray's
//! distance from the centre in radii). The reflected ray (depth 1) brings back R. The refracted
//! ray (depth 1, weight T) meets the far side at the refracted angle, which is the same at
//! every later bounce inside (a chord of a sphere meets it at equal angles at both ends), so
//! there is never total internal reflection and every inside bounce reflects the same R (by
//! reciprocity the inside R at the refracted angle equals the outside R at θ). Inside ray k
//! (depth k, weight T·R^(k−1)) sends T·T·R^(k−1) out (depth k + 1) and T·R^k on (depth
//! k + 1).
//! With rays traced up to depth D (this lesson's convention: `--max-depth D` casts rays of
//! depth ≤ D; a camera ray has depth 0), the pixel is
//!
//!   1 − T·R^(D−1)    for D ≥ 1 (inside ray D is cast; its two children are not),
//!   0                for D = 0 (neither child of the camera ray is cast),
//!
//! with `--on-depth-exhausted black`. A thin wall works the same with R′ and T′ = 1 − R′ (its
//! back wall is met from inside at the same angle). The test computes this in f64 from the
//! pixel alone, and the lesson's f32 render, read back from an EXR written through the command
//! line, must match it at every pixel.

use std::path::Path;

use common::Vec3;
use common::cli::{Cli, parse, run};
use common::lesson::Lesson;
use lesson06_ray_depth::Switches as Depth;

use testkit::scratch;

fn cli(args: &[&str]) -> Cli<Depth> {
    testkit::cli::<Depth>(args)
}

/// The furnace image size: every pixel is tested.
const WIDTH: u32 = 120;
const HEIGHT: u32 = 90;
/// The camera: 4 radii from the centre of a unit sphere, looking at it.
const CAMERA_DISTANCE: f64 = 4.0;
const VFOV_DEGREES: f64 = 36.0;

/// A unit sphere of `material` (a TOML table body) in a constant background of 1.
fn furnace_scene(material: &str) -> String {
    format!(
        r#"
[camera]
position = [0.0, 0.0, {CAMERA_DISTANCE}]
look_at  = [0.0, 0.0, 0.0]
vfov     = {VFOV_DEGREES}

[background]
kind  = "constant"
color = [1.0, 1.0, 1.0]

[[sphere]]
center   = [0.0, 0.0, 0.0]
radius   = 1.0
material = "ball"

[materials.ball]
kind = "dielectric"
{material}
"#
    )
}

/// Renders `scene_toml` through the command line with `args` to an EXR, and reads its linear
/// radiance back, row by row.
fn render_exr(dir: &Path, name: &str, scene_toml: &str, args: &[&str]) -> Vec<Vec3> {
    let scene = dir.join(format!("{name}.toml"));
    std::fs::write(&scene, scene_toml).unwrap();
    let out = dir.join(format!("{name}.exr"));
    let (width, height) = (WIDTH.to_string(), HEIGHT.to_string());
    let mut argv = vec![
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--width",
        &width,
        "--height",
        &height,
        "--spp",
        "1",
    ];
    argv.extend_from_slice(args);
    run(cli(&argv)).unwrap();
    let image = image::open(&out).unwrap().to_rgb32f();
    assert_eq!(image.dimensions(), (WIDTH, HEIGHT));
    image
        .pixels()
        .map(|p| Vec3::new(p.0[0], p.0[1], p.0[2]))
        .collect()
}

/// The distance, in radii, from the centre of the unit sphere of the camera ray through the
/// centre of pixel `(x, y)`: below 1 it meets the sphere at the angle whose sine this is. The
/// pinhole camera, worked out here in f64: the image plane one unit in front of the eye,
/// `tan(vfov/2)` high, square pixels.
fn impact(x: u32, y: u32) -> f64 {
    let half_height = (VFOV_DEGREES.to_radians() / 2.0).tan();
    let half_width = half_height * WIDTH as f64 / HEIGHT as f64;
    let u = (x as f64 + 0.5) / WIDTH as f64;
    let v = (y as f64 + 0.5) / HEIGHT as f64;
    // Looking down −z from +z: right is +x, up is +y.
    let (dx, dy, dz) = (
        (2.0 * u - 1.0) * half_width,
        (1.0 - 2.0 * v) * half_height,
        -1.0,
    );
    let length = (dx * dx + dy * dy + dz * dz).sqrt();
    // Distance of the line from the origin: |eye × dir| with the eye at (0, 0, d).
    let (cx, cy) = (
        -CAMERA_DISTANCE * dy / length,
        CAMERA_DISTANCE * dx / length,
    );
    (cx * cx + cy * cy).sqrt()
}

/// Fresnel's unpolarised reflectances (Rs, Rp) from vacuum into index `n` at `sin θ`, in f64.
fn fresnel_sp(sin_i: f64, n: f64) -> (f64, f64) {
    let cos_i = (1.0 - sin_i * sin_i).sqrt();
    let sin_t = sin_i / n;
    let cos_t = (1.0 - sin_t * sin_t).sqrt();
    let rs = ((cos_i - n * cos_t) / (cos_i + n * cos_t)).powi(2);
    let rp = ((n * cos_i - cos_t) / (n * cos_i + cos_t)).powi(2);
    (rs, rp)
}

/// How a furnace sphere reflects at each surface.
#[derive(Clone, Copy, Debug)]
enum Ball {
    Solid(f64),
    ThinWalled(f64),
}

impl Ball {
    fn toml(self) -> String {
        match self {
            Ball::Solid(n) => format!("ior = {n}"),
            Ball::ThinWalled(n) => format!("ior = {n}\nthin_walled = true"),
        }
    }

    /// R at the surfaces a camera ray meeting the sphere at `sin θ` meets: R = (Rs + Rp)/2,
    /// or a thin wall's R′ = (2Rs/(1+Rs) + 2Rp/(1+Rp))/2.
    fn reflectance(self, sin_i: f64) -> f64 {
        match self {
            Ball::Solid(n) => {
                let (rs, rp) = fresnel_sp(sin_i, n);
                (rs + rp) / 2.0
            }
            Ball::ThinWalled(n) => {
                let (rs, rp) = fresnel_sp(sin_i, n);
                (2.0 * rs / (1.0 + rs) + 2.0 * rp / (1.0 + rp)) / 2.0
            }
        }
    }
}

/// The closed form of the module documentation, for [`walk`] to be checked against.
fn closed_form_loss(r: f64, max_depth: u32) -> f64 {
    if max_depth == 0 {
        1.0
    } else {
        (1.0 - r) * r.powi(max_depth as i32 - 1)
    }
}

#[test]
fn the_furnace_walk_is_the_closed_form() {
    for r in [0.0, 0.04, 0.17, 0.5, 0.93, 1.0] {
        for depth in 0..20 {
            let walked = walk(r, r, depth, 0.0, 0.0);
            let closed = 1.0 - closed_form_loss(r, depth);
            assert!((walked - closed).abs() < 1e-12, "R {r} depth {depth}");
            // With the background for a ray out of depth, nothing is lost.
            assert!((walk(r, r, depth, 0.0, 1.0) - 1.0).abs() < 1e-12);
        }
    }
}

/// What the lesson may differ from the closed form by at any pixel: it works in f32, about
/// 1e-7 relative per operation over a few dozen operations per bounce. Measured: below 1e-5.
const TOLERANCE: f64 = 2e-5;

/// How far, in radii, f32 rounding may move a camera ray 4 radii from the sphere.
const ROUNDING: f64 = 5e-7;

/// How far, in radii, the lesson's ray offsets may move a path's chords through the sphere
/// towards its centre, after `depth` bounces: each new ray starts off the surface, on the side
/// it goes into (inside, for every ray that enters or stays inside), by 2^-15 of the largest
/// coordinate involved (`common::ray::SCALED_OFFSET`): 1.2e-4 radii for the first crossing,
/// with the camera 4 radii away, and 3e-5 for each one after; doubled for margin. Near grazing,
/// where R climbs steeply to 1, that small a shift changes the angle inside, and the pixel, by
/// far more than rounding does: up to 3e-3 at depth 2, measured. So each pixel is also allowed
/// what the closed form changes by when the chords inside are that much nearer the centre.
fn drift(depth: u32) -> f64 {
    2.0 * (1.2e-4 + 3e-5 * depth as f64)
}

/// Checks every pixel of `image` against `expected(p, q)`, where `p` is the camera ray's
/// distance from the centre (in radii; 1 or more misses) and `q` that of the chords inside:
/// `p` itself in exact arithmetic, anything down to `p − drift` in the lesson's. Allows each
/// pixel [`TOLERANCE`] beyond the range of `expected` over those `q`; a camera ray that grazes
/// the rim (within 1e-6 radii, f32 rounding of its direction) may also miss. Returns the mean
/// difference from `expected(p, p)`.
fn check_furnace(
    image: &[Vec3],
    what: &str,
    drift: f64,
    expected: &dyn Fn(f64, f64) -> Vec3,
) -> f64 {
    let mut failures = Vec::new();
    let (mut total, mut widened) = (0.0f64, 0usize);
    for y in 0..HEIGHT {
        for x in 0..WIDTH {
            let got = image[(y * WIDTH + x) as usize];
            let p = impact(x, y);
            let want = expected(p, p);
            // The camera ray itself may be off by f32 rounding at 4 radii (2.4e-7 radii;
            // doubled), which matters within a degree of grazing, where R is steepest.
            // A grid of (front, inside) distances, and its rows and columns as runs.
            let steps = 8;
            let grid: Vec<Vec<Vec3>> = (0..=steps)
                .map(|i| {
                    let front = p + ROUNDING * (2.0 * i as f64 / steps as f64 - 1.0);
                    (0..=steps)
                        .map(|k| expected(front, front - drift * k as f64 / steps as f64))
                        .collect()
                })
                .collect();
            let mut runs = grid.clone();
            runs.extend((0..=steps).map(|k| grid.iter().map(|row| row[k]).collect()));
            if (p - 1.0).abs() < ROUNDING {
                runs.push(vec![Vec3::ONE]);
            }
            let error = |of: Vec3| (got - of).abs().max_element() as f64;
            total += error(want);
            if error(want) > TOLERANCE {
                widened += 1;
            }
            let nearest = runs
                .iter()
                .flatten()
                .map(|&c| error(c))
                .fold(f64::MAX, f64::min);
            // Between two neighbours of a run the closed form is monotonic in q, so a value
            // between them is within reach if its errors to both ends add up to their gap.
            let span = runs
                .iter()
                .flat_map(|run| run.windows(2))
                .map(|w| error(w[0]) + error(w[1]) - (w[0] - w[1]).abs().max_element() as f64)
                .fold(f64::MAX, f64::min);
            // Written so that a NaN pixel fails.
            let within_reach = nearest.min(span.max(0.0)) <= TOLERANCE;
            if !within_reach {
                failures.push(format!(
                    "({x}, {y}), {p:.5} radii: {got} instead of {want} (nearest reach {nearest:.1e})"
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{what}: {} pixels off the closed form, e.g. {:?}",
        failures.len(),
        &failures[..failures.len().min(5)]
    );
    let mean = total / (WIDTH * HEIGHT) as f64;
    eprintln!(
        "{what}: {widened} pixels beyond {TOLERANCE:e}, within their offsets' reach; mean \
         difference {mean:.1e}"
    );
    mean
}

/// The furnace pixel with rays traced to `depth`, black beyond, for a camera ray `p` radii
/// from the centre and chords inside `q` radii from it: 1 for a ray that misses; else
/// 1 − T(p)·R(q)^(depth−1) (by reciprocity the inside R of a chord at `q` is the outside R
/// at the angle whose sine is `q`).
fn furnace_value(ball: Ball, depth: u32) -> impl Fn(f64, f64) -> Vec3 {
    move |p, q| {
        if p >= 1.0 {
            return Vec3::ONE;
        }
        let t = 1.0 - ball.reflectance(p);
        let loss = match depth {
            0 => 1.0,
            _ => t * ball.reflectance(q.clamp(0.0, 1.0)).powi(depth as i32 - 1),
        };
        Vec3::splat((1.0 - loss) as f32)
    }
}

/// The furnace at `ball`, at depths 1, 2, 3, 6 and 16, black for rays out of depth: every
/// pixel against the closed form. Returns the image's mean and largest loss at each depth.
fn furnace_at_depths(ball: Ball, name: &str) -> Vec<(u32, f64, f64)> {
    let dir = scratch(name);
    let scene = furnace_scene(&ball.toml());
    let mut losses = Vec::new();
    for depth in [1u32, 2, 3, 6, 16] {
        let depth_arg = depth.to_string();
        let image = render_exr(
            &dir,
            &format!("d{depth}"),
            &scene,
            &["--max-depth", &depth_arg],
        );
        let what = format!("{name} at depth {depth}");
        let mean = check_furnace(&image, &what, drift(depth), &furnace_value(ball, depth));
        // What the offsets cost the whole image on average: a fortieth of an 8-bit level.
        assert!(mean < 1e-4, "{what}: mean difference {mean:e}");
        let loss = image.iter().map(|p| 1.0 - p.x as f64);
        let largest = loss.clone().fold(0.0, f64::max);
        losses.push((depth, loss.sum::<f64>() / image.len() as f64, largest));
    }
    eprintln!("{name}: (depth, mean loss, largest loss) {losses:.3?}");
    losses
}

#[test]
fn a_glass_furnace_loses_exactly_what_the_depth_limit_allows() {
    let losses = furnace_at_depths(Ball::Solid(1.5), "glass");
    // At depth 16 the loss is tiny on average, but by the closed form a few percent at the
    // rim, where R is nearly 1 and the light goes round inside. (The render loses less there:
    // its offsets move the chords inside a little towards the centre, where R is smaller.)
    let (_, mean, largest) = losses[losses.len() - 1];
    assert!(mean < 1e-4, "mean loss at depth 16: {mean:e}");
    let closed_form_largest = (0..WIDTH * HEIGHT)
        .map(|i| impact(i % WIDTH, i / WIDTH))
        .filter(|&p| p < 1.0)
        .map(|p| closed_form_loss(Ball::Solid(1.5).reflectance(p), 16))
        .fold(0.0, f64::max);
    assert!(
        (0.01..0.05).contains(&closed_form_largest),
        "{closed_form_largest}"
    );
    assert!(
        largest > 1e-3 && largest <= closed_form_largest,
        "{largest}"
    );
    // Each step deeper loses less.
    assert!(losses.windows(2).all(|w| w[1].1 < w[0].1), "{losses:?}");
}

#[test]
fn a_diamond_furnace_loses_exactly_what_the_depth_limit_allows() {
    furnace_at_depths(Ball::Solid(2.42), "diamond");
}

#[test]
fn a_thin_walled_furnace_loses_exactly_what_the_depth_limit_allows() {
    furnace_at_depths(Ball::ThinWalled(1.5), "thin-walled glass");
}

/// The furnace pixel for a camera ray `p` radii from the centre and chords inside `q` radii
/// from it: [`walk`] with R at the front surface from `p` and inside from `q`.
fn walked_value(
    ball: Ball,
    max_depth: u32,
    min_weight: f64,
    exhausted: f64,
) -> impl Fn(f64, f64) -> Vec3 {
    move |p, q| {
        if p >= 1.0 {
            return Vec3::ONE;
        }
        let (front, inside) = (ball.reflectance(p), ball.reflectance(q.clamp(0.0, 1.0)));
        Vec3::splat(walk(front, inside, max_depth, min_weight, exhausted) as f32)
    }
}

/// What the furnace pixel brings back when rays are cast up to depth `max_depth` and only if
/// their branch weighs at least `min_weight`, a ray not cast bringing back `exhausted` times
/// its weight: the ray tree of the module documentation walked in f64, with R `front` at the
/// surface the camera ray meets and `inside` at every surface inside.
fn walk(front: f64, inside: f64, max_depth: u32, min_weight: f64, exhausted: f64) -> f64 {
    let cast = |weight: f64, depth: u32| depth <= max_depth && weight >= min_weight;
    let leaf = |weight: f64, depth: u32| {
        if cast(weight, depth) {
            weight
        } else {
            weight * exhausted
        }
    };
    let mut value = leaf(front, 1);
    let (mut weight, mut depth) = (1.0 - front, 1);
    // Inside ray `depth`, of `weight`: it leaves with T and goes on with R.
    while cast(weight, depth) {
        value += leaf(weight * (1.0 - inside), depth + 1);
        weight *= inside;
        depth += 1;
    }
    value + weight * exhausted
}

#[test]
fn out_of_depth_rays_bring_back_black_the_background_or_magenta() {
    let dir = scratch("exhausted");
    let scene = furnace_scene(&Ball::Solid(1.5).toml());
    let args = |choice| ["--max-depth", "2", "--on-depth-exhausted", choice];
    let black = render_exr(&dir, "black", &scene, &args("black"));
    let background = render_exr(&dir, "background", &scene, &args("background"));
    let magenta = render_exr(&dir, "magenta", &scene, &args("magenta"));
    let value = furnace_value(Ball::Solid(1.5), 2);
    check_furnace(&black, "black", drift(2), &value);
    // With the background (1) for every ray not cast, every split passes on R + T = 1: the
    // sphere vanishes whatever the depth, to rounding.
    check_furnace(&background, "background", 0.0, &|_, _| Vec3::ONE);
    for depth in ["0", "1", "16"] {
        let args = ["--max-depth", depth, "--on-depth-exhausted", "background"];
        let image = render_exr(&dir, &format!("background{depth}"), &scene, &args);
        check_furnace(
            &image,
            &format!("background, depth {depth}"),
            0.0,
            &|_, _| Vec3::ONE,
        );
    }
    for ((k, m), b) in black.iter().zip(&magenta).zip(&background) {
        // Magenta is (1, 0, 1): green is what black leaves, red and blue what the
        // background gives, bit for bit.
        assert_eq!(m.y, k.y);
        assert_eq!((m.x, m.z), (b.x, b.z));
    }
    assert!(
        black
            .iter()
            .zip(&background)
            .any(|(k, b)| (b.x - k.x) > 0.1)
    );
}

#[test]
fn a_minimum_weight_ends_exactly_the_branches_below_it() {
    let dir = scratch("min-weight");
    let ball = Ball::Solid(1.5);
    let scene = furnace_scene(&ball.toml());
    for (weight, exhausted) in [(0.05, "black"), (0.3, "black"), (0.05, "background")] {
        let w = weight.to_string();
        let image = render_exr(
            &dir,
            &format!("w{w}-{exhausted}"),
            &scene,
            &[
                "--max-depth",
                "16",
                "--min-weight",
                &w,
                "--on-depth-exhausted",
                exhausted,
            ],
        );
        let value = f64::from(exhausted == "background");
        let what = format!("min-weight {w}, {exhausted}");
        check_furnace(
            &image,
            &what,
            drift(16),
            &walked_value(ball, 16, weight, value),
        );
    }
}

use common::lesson::render_lesson;
use common::render::{RenderSettings, Renderer};
use common::scene::Scene;
use common::stats::RayStats;
use lesson06_ray_depth::{OnDepthExhausted, TirCountsAs};

const ONE_PIXEL: RenderSettings = testkit::settings(1, 1);

/// The ray counts of a one-pixel render of `scene` with `lesson`, and the pixel.
fn one_pixel(lesson: &Depth, scene: &Scene) -> (RayStats, Vec3) {
    let frame = render_lesson(lesson, scene, ONE_PIXEL, &Renderer::new(Some(1)).unwrap());
    (frame.stats, frame.pixels[0])
}

fn depth(max_depth: u32) -> Depth {
    Depth {
        max_depth,
        ..Depth::default()
    }
}

/// (camera, reflection, refraction, rays by depth, out of depth).
type Counts = (u64, u64, u64, Vec<u64>, u64);

fn counts(stats: &RayStats) -> Counts {
    (
        stats.camera,
        stats.reflection,
        stats.refraction,
        stats.depths().to_vec(),
        stats.out_of_depth,
    )
}

/// The camera ray meets the furnace's glass ball head-on. Counted by hand: at depth 1 the
/// reflection (which leaves) and the refraction (in); every later depth one ray out through
/// the far side and one reflected inside, back across; and the two children of the deepest
/// ray inside are not cast.
#[test]
fn a_head_on_glass_ball_casts_two_rays_per_depth() {
    let scene = Scene::from_toml(&furnace_scene("ior = 1.5"), "head-on").unwrap();
    let expected: [Counts; 4] = [
        (1, 0, 0, vec![1], 2),
        (1, 1, 1, vec![1, 2], 2),
        (1, 2, 2, vec![1, 2, 2], 2),
        (1, 3, 3, vec![1, 2, 2, 2], 2),
    ];
    for (d, want) in expected.into_iter().enumerate() {
        let (stats, _) = one_pixel(&depth(d as u32), &scene);
        assert_eq!(counts(&stats), want, "max-depth {d}");
        assert_eq!(stats.below_min_weight, 0);
    }
}

/// The same ball at `--max-depth 3`, with the reflective or refractive depth cut short: each
/// limit stops rays of its own kind only (and what they would have spawned). Counted by hand,
/// as (reflections, refractions) used up by each ray: d1 reflection (1, 0) and refraction
/// (0, 1); d2 out (0, 2) and inside (1, 1); d3 out (1, 2) and inside (2, 1); d4 (3, 1), (2, 2).
#[test]
fn the_split_depths_stop_only_their_own_kind() {
    let scene = Scene::from_toml(&furnace_scene("ior = 1.5"), "split").unwrap();
    let split = |reflect_depth, refract_depth| Depth {
        reflect_depth,
        refract_depth,
        ..depth(3)
    };
    let cases: [(Option<u32>, Option<u32>, Counts); 5] = [
        (None, None, (1, 3, 3, vec![1, 2, 2, 2], 2)),
        // No reflection at all: in, and out through the far side.
        (Some(0), None, (1, 0, 2, vec![1, 1, 1], 2)),
        // One: the first reflection inside is the last.
        (Some(1), None, (1, 2, 3, vec![1, 2, 2, 1], 1)),
        // No refraction: only the reflection off the front.
        (None, Some(0), (1, 1, 0, vec![1, 1], 1)),
        // One: in, but never out again.
        (None, Some(1), (1, 3, 1, vec![1, 2, 1, 1], 4)),
    ];
    for (reflect, refract, want) in cases {
        let (stats, _) = one_pixel(&split(reflect, refract), &scene);
        assert_eq!(
            counts(&stats),
            want,
            "reflect {reflect:?}, refract {refract:?}"
        );
    }
}

/// Under a glass surface (a half-space, y < 0), looking up at 60 degrees from its normal, past
/// glass's critical angle of 41.8: the ray is totally reflected, down into the glass and away.
const UNDER_GLASS: &str = r#"
[camera]
position = [0.0, -1.0, 0.0]
look_at  = [1.7320508, 0.0, 0.0]
vfov     = 10.0

[background]
kind  = "constant"
color = [1.0, 1.0, 1.0]

[[plane]]
point    = [0.0, 0.0, 0.0]
normal   = [0.0, 1.0, 0.0]
material = "glass"

[materials.glass]
kind = "dielectric"
ior  = 1.5
"#;

#[test]
fn total_internal_reflection_uses_up_the_depth_it_is_said_to() {
    let scene = Scene::from_toml(UNDER_GLASS, "under glass").unwrap();
    let case = |tir_counts_as, reflect_depth, refract_depth| Depth {
        tir_counts_as,
        reflect_depth,
        refract_depth,
        ..Depth::default()
    };
    use TirCountsAs::{Reflection, Refraction};
    // (counted as, --reflect-depth, --refract-depth, traced)
    for (counted, reflect, refract, traced) in [
        (Reflection, None, None, true),
        (Reflection, Some(0), None, false),
        (Reflection, None, Some(0), true),
        (Refraction, Some(0), None, true),
        (Refraction, None, Some(0), false),
    ] {
        let (stats, pixel) = one_pixel(&case(counted, reflect, refract), &scene);
        let what = format!("{counted:?}, reflect {reflect:?}, refract {refract:?}");
        assert_eq!(stats.total_internal_reflections, 1, "{what}");
        assert_eq!(stats.reflection, u64::from(traced), "{what}");
        assert_eq!(stats.out_of_depth, u64::from(!traced), "{what}");
        // Traced, the reflected ray leaves into the white background; not, it is black.
        assert_eq!(pixel, Vec3::splat(f32::from(u8::from(traced))), "{what}");
    }
}

/// Two parallel mirrors facing each other, and a camera ray between them along their normal:
/// it bounces for ever, one ray per depth, until the limit.
const FACING_MIRRORS: &str = r#"
[camera]
position = [0.0, 0.0, 0.0]
look_at  = [1.0, 0.0, 0.0]
vfov     = 1.0

[background]
kind  = "constant"
color = [1.0, 1.0, 1.0]

[[plane]]
point    = [2.0, 0.0, 0.0]
normal   = [-1.0, 0.0, 0.0]
material = "mirror"

[[plane]]
point    = [-2.0, 0.0, 0.0]
normal   = [1.0, 0.0, 0.0]
material = "mirror"

[materials.mirror]
kind      = "mirror"
intensity = 0.5
"#;

#[test]
fn facing_mirrors_cast_one_ray_per_depth_and_a_minimum_weight_ends_them() {
    let scene = Scene::from_toml(FACING_MIRRORS, "facing mirrors").unwrap();
    for d in 0..=3u32 {
        let (stats, pixel) = one_pixel(&depth(d), &scene);
        let by_depth = vec![1; d as usize + 1];
        assert_eq!(
            counts(&stats),
            (1, d as u64, 0, by_depth, 1),
            "max-depth {d}"
        );
        assert_eq!(pixel, Vec3::ZERO, "nothing but the mirrors, then black");
        // Magenta at the end, weighed by 0.5 per bounce.
        let magenta = Depth {
            on_depth_exhausted: OnDepthExhausted::Magenta,
            ..depth(d)
        };
        let (_, pixel) = one_pixel(&magenta, &scene);
        let weight = 0.5f32.powi(d as i32 + 1);
        assert_eq!(pixel, Vec3::new(weight, 0.0, weight), "max-depth {d}");
        // Refraction limits change nothing where nothing refracts.
        let no_refraction = Depth {
            refract_depth: Some(0),
            ..depth(d)
        };
        assert_eq!(one_pixel(&no_refraction, &scene).0, stats);
        // A reflective depth of d is a total depth of d here.
        let reflective = Depth {
            reflect_depth: Some(d),
            ..depth(40)
        };
        assert_eq!(one_pixel(&reflective, &scene).0, stats);
    }
    // The weight halves at each bounce: a minimum of 0.1 casts the rays of weight 0.5, 0.25
    // and 0.125, and not the fourth (0.0625).
    let weighed = Depth {
        min_weight: 0.1,
        ..depth(40)
    };
    let (stats, _) = one_pixel(&weighed, &scene);
    assert_eq!(
        (stats.reflection, stats.below_min_weight, stats.out_of_depth),
        (3, 1, 0)
    );
    // A branch of exactly the minimum weight is still traced.
    let exactly = Depth {
        min_weight: 0.125,
        ..weighed
    };
    let (stats, _) = one_pixel(&exactly, &scene);
    assert_eq!((stats.reflection, stats.below_min_weight), (3, 1));
}

#[test]
fn the_lesson_says_how_large_the_tree_could_grow() {
    use lesson06_ray_depth::full_tree_rays;
    assert_eq!(
        [0, 1, 2, 8, 16].map(full_tree_rays),
        [1, 3, 7, 511, 131_071]
    );
    assert_eq!(full_tree_rays(62), u64::MAX / 2);
    assert_eq!(full_tree_rays(63), u64::MAX, "2^64 - 1");
    assert_eq!(full_tree_rays(64), u64::MAX, "saturates");
    let scene = Scene::from_toml(&furnace_scene("ior = 1.5"), "introduction").unwrap();
    let lines = depth(8).introduction(&scene);
    assert_eq!(
        lines,
        [
            common::lab::CRITICAL_ANGLES_HEADING,
            "ball (1.5) -> vacuum (1): critical angle 41.8 degrees",
            "max-depth 8: a tree that split in two at every surface would hold up to 511 ray(s) \
             per camera ray",
        ]
    );
}

/// Lesson 05 stopped every path at depth 8 with black; lesson 06's defaults are that limit,
/// made a switch: on lesson 05's own scene the two render the same pixels.
#[test]
fn the_defaults_render_lesson_05_s_scene_as_lesson_05_does() {
    use common::lesson::default_scene;
    use lesson05_fresnel::Switches as Fresnel;
    let scene = common::cli::load_scene(&default_scene::<Fresnel>()).unwrap();
    let settings = testkit::settings(160, 90);
    let renderer = Renderer::new(None).unwrap();
    assert_eq!(Depth::default().max_depth, lesson05_fresnel::MAX_DEPTH);
    let before = render_lesson(&Fresnel::default(), &scene, settings, &renderer);
    let after = render_lesson(&Depth::default(), &scene, settings, &renderer);
    assert!(
        before.pixels == after.pixels,
        "lesson 06 differs from lesson 05"
    );
    let rays = |s: &RayStats| (s.camera, s.reflection, s.refraction, s.shadow);
    assert_eq!(rays(&before.stats), rays(&after.stats));
    assert!(
        after.stats.out_of_depth > 0,
        "the limit is reached on this scene"
    );
}

/// The chart's numbers on the furnace, where they are known: the error at depth d is the mean
/// loss of the closed form (the reference has none to speak of), and every ball pixel casts
/// 1 + 2d rays of the tree.
/// And with every switch it carries over from lessons 03 to 05 set otherwise, on scenes with
/// tinted thin walls (lesson 03's), a bubble (lesson 04's), the Fresnel balls (lesson 05's)
/// and tinted glass and mirrors: the same pixels.
#[test]
fn every_switch_carried_over_renders_as_in_lesson_05() {
    use common::lesson::scenes_dir;
    use lesson05_fresnel::Switches as Fresnel;
    let settings = testkit::settings(80, 45);
    let renderer = Renderer::new(None).unwrap();
    let switches: [&[&str]; 10] = [
        &[],
        &["--refraction-offset", "incident"],
        &["--refraction-offset", "none"],
        &["--fresnel", "schlick"],
        &["--fresnel", "schlick-naive"],
        &["--glass-shadows", "transmit"],
        &["--thin-walled"],
        &["--tir", "off"],
        &["--reflections", "off"],
        &["--ior", "water", "--fresnel", "schlick"],
    ];
    let files = [
        "lesson03_snell.toml",
        "lesson04_bubble.toml",
        "lesson05_fresnel.toml",
        "tinted.toml",
    ];
    for scene_file in files {
        let scene = &common::cli::load_scene(&scenes_dir().join(scene_file)).unwrap();
        for args in switches {
            let five = parse::<Fresnel, _, _>(["lesson05_fresnel"].iter().chain(args)).unwrap();
            let six = cli(args).lesson;
            let before = render_lesson(&five.lesson, scene, settings, &renderer);
            let after = render_lesson(&six, scene, settings, &renderer);
            assert!(before.pixels == after.pixels, "{scene_file} with {args:?}");
        }
    }
}

#[test]
fn the_chart_measures_the_furnace_as_the_closed_form_says() {
    use lesson06_ray_depth::lab::charts::measure_depths;
    let ball = Ball::Solid(1.5);
    let scene = Scene::from_toml(&furnace_scene(&ball.toml()), "furnace chart").unwrap();
    let settings = testkit::settings(WIDTH, HEIGHT);
    let renderer = Renderer::new(None).unwrap();
    let measured = measure_depths(&Depth::default(), &scene, settings, &renderer, 4, &[0.1]);
    assert!(measured.reference_uncertainty < 1e-6, "{measured:?}");
    let impacts: Vec<f64> = (0..WIDTH * HEIGHT)
        .map(|i| impact(i % WIDTH, i / WIDTH))
        .collect();
    let hits = impacts.iter().filter(|&&p| p < 1.0).count() as f64;
    let pixels = impacts.len() as f64;
    assert_eq!(measured.depths.len(), 5);
    for (d, point) in measured.depths.iter().enumerate() {
        assert_eq!(point.max_depth, d as u32);
        let loss: f64 = impacts
            .iter()
            .filter(|&&p| p < 1.0)
            .map(|&p| closed_form_loss(ball.reflectance(p), d as u32))
            .sum();
        // The reference is all but 1 everywhere, so the error is the mean loss; the offsets
        // move it by the mean difference the furnace tests allow.
        let expected = loss / pixels;
        assert!(
            (point.error - expected).abs() < 1e-4,
            "depth {d}: error {} against {expected}",
            point.error
        );
        assert_eq!(
            point.tree_rays,
            (pixels + 2.0 * d as f64 * hits) / pixels,
            "depth {d}"
        );
        assert!(point.seconds > 0.0);
    }
    let weighted = &measured.weighted[0];
    assert_eq!(
        (weighted.min_weight, weighted.max_depth),
        (0.1, lesson06_ray_depth::DEEPEST)
    );
    assert!(weighted.below_min_weight > 0 && weighted.out_of_depth == 0);
}

/// `--chart` draws its PNG beside `--out`, and renders no image of its own. On a scene of
/// nothing but a constant sky (every ray escapes: error 0, one ray per camera ray, so the whole
/// chart takes a fraction of a second), each of its three panels holds axes, labels and lines,
/// not a blank panel; what the lines are is tested on numbers made by hand in `charts.rs`.
#[test]
fn chart_writes_its_png_beside_out_and_renders_no_image() {
    let dir = scratch("chart");
    let scene = dir.join("sky.toml");
    std::fs::write(
        &scene,
        "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nvfov = 40\n\
         [background]\nkind = \"constant\"\ncolor = [1, 1, 1]\n",
    )
    .unwrap();
    let out = dir.join("depth.png");
    let start = std::time::Instant::now();
    run(cli(&[
        "--chart",
        "--scene",
        scene.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]))
    .unwrap();
    assert!(
        start.elapsed() < std::time::Duration::from_secs(3),
        "{:?}",
        start.elapsed()
    );
    let chart = image::open(dir.join("depth_depth.png")).unwrap().to_rgb8();
    let (width, height) = (chart.width() / 2, chart.height() / 2);
    for (column, row) in [(0, 0), (1, 0), (0, 1)] {
        let drawn = (0..width)
            .flat_map(|x| (0..height).map(move |y| (x, y)))
            .filter(|&(x, y)| chart.get_pixel(column * width + x, row * height + y).0 != [255; 3])
            .count();
        let share = drawn as f64 / (width * height) as f64;
        assert!(share > 0.01, "panel ({column}, {row}) is blank: {share}");
    }
    assert!(!out.exists(), "--chart renders no image of its own");
}

#[test]
fn bad_depth_flags_are_refused_with_exit_code_2() {
    for bad in [
        &["--max-depth", "64"][..],
        &["--max-depth", "-1"],
        &["--max-depth", "lots"],
        &["--reflect-depth", "64"],
        &["--refract-depth", "-2"],
        &["--min-weight", "1.5"],
        &["--min-weight", "-0.1"],
        &["--min-weight", "NaN"],
        &["--min-weight", "inf"],
        &["--on-depth-exhausted", "grey"],
        &["--tir-counts-as", "neither"],
    ] {
        let argv = std::iter::once(Depth::NAME).chain(bad.iter().copied());
        let err = parse::<Depth, _, _>(argv).expect_err(&format!("{bad:?}"));
        assert_eq!(err.exit_code(), 2, "{bad:?}: {err}");
    }
    let edge = cli(&[
        "--max-depth",
        "63",
        "--min-weight",
        "1",
        "--reflect-depth",
        "0",
    ]);
    assert_eq!(
        (
            edge.lesson.max_depth,
            edge.lesson.min_weight,
            edge.lesson.reflect_depth
        ),
        (63, 1.0, Some(0))
    );
}

#[test]
fn the_window_starts_in_magenta_unless_told_otherwise() {
    let windowed = |args: &[&str]| {
        let parsed = cli(args);
        let lesson = common::cli::window_switches(&parsed.lesson, &parsed.given);
        (parsed.lesson.on_depth_exhausted, lesson.on_depth_exhausted)
    };
    use OnDepthExhausted::{Background, Black, Magenta};
    assert_eq!(windowed(&[]), (Black, Magenta));
    assert_eq!(windowed(&["--max-depth", "3"]), (Black, Magenta));
    for (flag, value) in [
        ("black", Black),
        ("background", Background),
        ("magenta", Magenta),
    ] {
        assert_eq!(windowed(&["--on-depth-exhausted", flag]), (value, value));
    }
}

#[test]
fn the_depth_keys_count_up_and_down() {
    use common::switch::{Key, SwitchSet};
    let mut lesson = Depth::default();
    // No minimum weight is 0, as the flag writes it (not "0e0").
    assert_eq!(lesson.min_weight, 0.0);
    let described = lesson.describe();
    assert!(described.ends_with("min-weight 0"), "{described}");
    assert!(lesson.press(Key::D, false));
    assert_eq!(lesson.max_depth, 9);
    lesson.press(Key::D, true);
    lesson.press(Key::D, true);
    assert_eq!(lesson.max_depth, 7);
    lesson.press(Key::E, false);
    assert_eq!(lesson.reflect_depth, Some(0));
    lesson.press(Key::B, true);
    assert_eq!(lesson.refract_depth, Some(lesson06_ray_depth::DEEPEST));
    lesson.press(Key::X, false);
    assert_eq!(lesson.on_depth_exhausted, OnDepthExhausted::Background);
    lesson.press(Key::C, false);
    assert_eq!(lesson.tir_counts_as, TirCountsAs::Refraction);
    lesson.press(Key::W, false);
    assert_eq!(lesson.min_weight, 1e-4);
    let described = lesson.describe();
    for part in [
        "max-depth 7",
        "reflect-depth 0",
        "refract-depth 63",
        "tir-counts-as refraction",
        "on-depth-exhausted background",
        "min-weight 1e-4",
    ] {
        assert!(described.contains(part), "{described}");
    }
}

fn snapshot(name: &str, lesson: &Depth) {
    testkit::snapshot(name, lesson, &testkit::lesson_scene::<Depth>());
}

#[test]
fn snapshot_default() {
    snapshot("lesson06_ray_depth", &Depth::default());
}

#[test]
fn snapshot_depth_2_in_magenta() {
    let lesson = Depth {
        on_depth_exhausted: OnDepthExhausted::Magenta,
        ..depth(2)
    };
    snapshot("lesson06_ray_depth_depth2_magenta", &lesson);
}

#[test]
fn snapshot_one_reflection() {
    let lesson = Depth {
        reflect_depth: Some(1),
        on_depth_exhausted: OnDepthExhausted::Magenta,
        ..depth(16)
    };
    snapshot("lesson06_ray_depth_reflect_depth1", &lesson);
}

#[test]
fn stats_report_the_rays_that_ran_out_of_depth_or_weight() {
    use common::cli::StatsReport;
    let scene_path = scratch("stats").join("mirrors.toml");
    std::fs::write(&scene_path, FACING_MIRRORS).unwrap();
    let scene = common::cli::load_scene(&scene_path).unwrap();
    let renderer = Renderer::new(Some(1)).unwrap();
    for (lesson, out_of_depth, below_min_weight) in [
        (depth(2), 1, 0),
        (
            Depth {
                min_weight: 0.3,
                ..depth(9)
            },
            0,
            1,
        ),
    ] {
        let frame = render_lesson(&lesson, &scene, ONE_PIXEL, &renderer);
        let report = StatsReport::new(&lesson, &frame, &scene_path, &renderer);
        let json: serde_json::Value = serde_json::to_value(&report).unwrap();
        assert_eq!(json["out_of_depth"], out_of_depth, "{json}");
        assert_eq!(json["below_min_weight"], below_min_weight, "{json}");
        assert_eq!(
            json["rays_by_depth"].as_array().unwrap().len(),
            1 + frame.stats.reflection as usize
        );
    }
}

/// On the default scene the reference's own minimum weight changes it, a little: the chart
/// measures by how much, with a tenth of that weight.
#[test]
fn the_reference_s_own_error_is_measured_and_small() {
    use common::lesson::default_scene;
    use lesson06_ray_depth::lab::charts::measure_depths;
    let scene = common::cli::load_scene(&default_scene::<Depth>()).unwrap();
    let settings = testkit::settings(96, 54);
    let renderer = Renderer::new(None).unwrap();
    let _task = renderer.task("chart", 0);
    let measured = measure_depths(&Depth::default(), &scene, settings, &renderer, 0, &[]);
    // The chart's progress bar counts its renders right.
    let renders = lesson06_ray_depth::lab::charts::chart_renders(0, 0);
    assert_eq!(renderer.task_renders(), Some(renders));
    drop(_task);
    // And each minimum weight adds its own renders.
    let _task = renderer.task("chart", 0);
    measure_depths(&Depth::default(), &scene, settings, &renderer, 0, &[1e-2]);
    let renders = lesson06_ray_depth::lab::charts::chart_renders(0, 1);
    assert_eq!(renderer.task_renders(), Some(renders));
    let weight_change = measured.reference_weight_change;
    assert!(
        weight_change > 0.0 && weight_change < 1e-4,
        "{weight_change}"
    );
    // What the rays it cuts off bring back changes it too (light trapped round the diamond's
    // bubble); the error bar is the larger of the two.
    assert!(measured.reference_cut_off > 0.0, "{measured:?}");
    let bar = weight_change.max(measured.reference_cut_off);
    assert_eq!(measured.reference_uncertainty, bar);
    // Depth 0 sees no mirror and no glass: a large error.
    assert!(measured.depths[0].error > 0.1, "{:?}", measured.depths[0]);
    assert!(measured.reference.below_min_weight > 0);
}

/// Before a render starts, a sample of its pixels says what it will cost: on the default
/// scene, from depth 4 to 20 (where the tree grows 1.3 times a bounce), the estimate is within
/// a factor of 1.5 of the rays the render then casts.
#[test]
fn the_cost_estimate_is_close_to_what_the_render_casts() {
    use common::render::Renderer;
    let scene = common::cli::load_scene(&common::lesson::default_scene::<Depth>()).unwrap();
    let renderer = Renderer::new(None).unwrap();
    let settings = testkit::settings(320, 180);
    for depth in [4, 12, 20] {
        let lesson = cli(&["--max-depth", &depth.to_string()]).lesson;
        let estimate = renderer.estimate(&scene, settings, |scene, ray, stats| {
            lesson.trace(scene, ray, stats)
        });
        let frame = common::lesson::render_lesson(&lesson, &scene, settings, &renderer);
        let ratio = estimate.rays / frame.stats.total() as f64;
        assert!(
            (1.0 / 1.5..1.5).contains(&ratio),
            "depth {depth}: {estimate:?} vs {}",
            frame.stats.total()
        );
        assert!(!estimate.at_least, "depth {depth}");
    }
}

/// `--chart` checks its path first: a name too long for the file system is bad input.
#[test]
fn a_chart_path_too_long_is_bad_input() {
    let dir = scratch("long-chart");
    let out = dir.join(format!("{}.png", "d".repeat(250)));
    let err = run(cli(&["--chart", "--out", out.to_str().unwrap()])).unwrap_err();
    assert_eq!(common::cli::exit_code(&err), 2, "{err:#}");
    assert!(format!("{err:#}").contains("bytes long"), "{err:#}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The deepest depth the D key reaches, on the default scene, would cast more than
/// `--max-rays`' default of 10^10 rays: its sample runs out of rays, so it is estimated at
/// lower depths and extrapolated, and refused within seconds, as bad input, naming what it
/// would cost and how that was judged.
#[test]
fn a_render_of_days_is_refused_before_it_starts() {
    let dir = scratch("days");
    let out = dir.join("deep.png");
    let start = std::time::Instant::now();
    let err = run(cli(&["--max-depth", "63", "--out", out.to_str().unwrap()])).unwrap_err();
    assert_eq!(common::cli::exit_code(&err), 2, "{err:#}");
    let text = format!("{err:#}");
    assert!(
        text.contains("would cast about ")
            && text.contains("(extrapolated from depths ")
            && text.contains("past --max-rays 1e10"),
        "{text}"
    );
    assert!(
        start.elapsed() < std::time::Duration::from_secs(5),
        "{:?}",
        start.elapsed()
    );
    assert!(!out.exists());
    // Raising the bound lets it through the check (a tiny image, so that it is quick).
    let small = [
        "--max-depth",
        "63",
        "--width",
        "4",
        "--height",
        "2",
        "--min-weight",
        "0.001",
    ];
    let mut args = small.to_vec();
    args.extend(["--max-rays", "1e6", "--out", out.to_str().unwrap()]);
    run(cli(&args)).unwrap();
    assert!(out.exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--scale` and `--intersection` reach the scene the tracer sees, alone and together.
#[test]
fn the_scene_is_prepared_at_the_scale_and_intersection_asked() {
    testkit::assert_prepares_scale_and_intersection::<Depth>();
}

/// A ball of the index around it reflects nothing: `follow` casts no ray of factor 0, counts
/// each in `zero_weight` (one per refracted ray), and the ball does not show. A ray of weight
/// 0 past the depth limit is counted there, as before: at depth 1 the reflected rays the ball
/// would spawn inside it are out of depth, not of weight 0.
#[test]
fn rays_of_weight_zero_are_counted_not_cast_and_change_nothing() {
    use testkit::{SMALL, invisible_ball, largest_difference, render};
    let lesson = Depth::default();
    let with = render(&lesson, &invisible_ball(true), SMALL);
    let without = render(&lesson, &invisible_ball(false), SMALL);
    assert!(with.stats.refraction > 0, "the ball is in view");
    assert_eq!(with.stats.reflection, 0);
    assert_eq!(with.stats.zero_weight, with.stats.refraction);
    let off = largest_difference(&with, &without);
    assert!(off < 1e-5, "the ball shows: {off}");
    let shallow = Depth {
        max_depth: 1,
        ..Depth::default()
    };
    let frame = render(&shallow, &invisible_ball(true), SMALL);
    assert_eq!(frame.stats.zero_weight, frame.stats.refraction);
    assert_eq!(frame.stats.out_of_depth, 2 * frame.stats.refraction);
}

/// The reference's error bar as the text gives it, at the chart's size: the rays the reference
/// cuts off (light trapped by total internal reflection round the diamond's bubble) bringing
/// back the background instead of black move it by more than a tenth of its minimum weight
/// does; `--min-weight 0.001` comes within that bar, and depth 16 stays far outside it.
#[test]
fn the_reference_s_error_bar_is_what_the_text_says() {
    use lesson06_ray_depth::lab::charts::{
        REFERENCE_DEPTH, REFERENCE_MIN_WEIGHT, RENDER_SIZE, cut_off_switched, relative_error,
    };
    let scene = common::cli::load_scene(&common::lesson::default_scene::<Depth>()).unwrap();
    let with = |max_depth: u32, min_weight: f32| Depth {
        max_depth,
        min_weight,
        ..Depth::default()
    };
    let render = |lesson: &Depth| testkit::render(lesson, &scene, RENDER_SIZE);
    let reference = with(REFERENCE_DEPTH, REFERENCE_MIN_WEIGHT);
    let black = render(&reference);
    let background = render(&cut_off_switched(&reference));
    let finer = render(&with(REFERENCE_DEPTH, REFERENCE_MIN_WEIGHT / 10.0));
    let cut_off = relative_error(&background, &black);
    let largest = testkit::largest_difference(&background, &black);
    assert!(
        relative_error(&finer, &black) < cut_off,
        "the larger of the two"
    );
    let weighted = relative_error(&render(&with(REFERENCE_DEPTH, 0.001)), &black);
    let deep = relative_error(&render(&with(16, 0.0)), &black);
    assert!(weighted < cut_off, "{weighted} within {cut_off}");
    assert!(deep > 4.0 * (weighted + cut_off), "depth 16: {deep}");
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"));
    let text = text
        .unwrap()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    for said in [
        format!("the reference moves by {cut_off:.1e} of its mean ({largest:.2} at the pixel"),
        format!("within the reference's own error bar ({cut_off:.1e})"),
    ] {
        assert!(text.contains(&said), "README: {said:?}");
    }
}
