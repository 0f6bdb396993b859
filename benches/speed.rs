//! `cargo bench`: what a frame costs, from its parts up (BENCHMARKS.md says what each number
//! means and how it was measured).
//!
//! - one sphere and one plane meet one ray, by each intersection method;
//! - a shadow query and a nearest-hit query on the benchmark scene (`scenes/bench_whitted.toml`);
//! - exact Fresnel and Schlick's approximation at one angle;
//! - one frame of each lesson's default scene at 640 × 360, on every core, and the benchmark
//!   scene at depth 4.
//!
//! Inputs go through [`divan::black_box`], so that nothing is computed once at compile time.

use std::path::Path;

use common::geometry::{Plane, Sphere, SphereIntersection};
use common::lesson::{Lesson, default_scene, render_lesson};
use common::material::MaterialId;
use common::object::ObjectId;
use common::ray::{Ray, RayKind};
use common::render::{RenderSettings, Renderer};
use common::scene::Scene;
use common::stats::RayStats;
use divan::black_box;
use glam::Vec3;

fn main() {
    divan::main();
}

/// A ray from the camera's side towards a unit sphere 5 units away, slightly off centre.
fn ray_at_sphere() -> (Ray, Sphere) {
    let ray = Ray::camera(
        Vec3::new(0.0, 0.0, 5.0),
        Vec3::new(0.1, 0.05, -1.0).normalize(),
    );
    let sphere = Sphere {
        center: Vec3::ZERO,
        radius: 1.0,
        material: MaterialId(0),
    };
    (ray, sphere)
}

#[divan::bench(args = [SphereIntersection::Textbook, SphereIntersection::Stable])]
fn sphere_intersection(bencher: divan::Bencher, method: SphereIntersection) {
    let (ray, sphere) = ray_at_sphere();
    bencher.bench(|| black_box(&sphere).intersect(black_box(&ray), 0.0, f32::INFINITY, method));
}

#[divan::bench]
fn plane_intersection(bencher: divan::Bencher) {
    let ray = Ray::camera(
        Vec3::new(0.0, 1.0, 5.0),
        Vec3::new(0.1, -0.3, -1.0).normalize(),
    );
    let plane = Plane {
        point: Vec3::ZERO,
        normal: Vec3::Y,
        material: MaterialId(0),
    };
    bencher.bench(|| black_box(&plane).intersect(black_box(&ray), 0.0, f32::INFINITY));
}

fn bench_scene() -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/bench_whitted.toml");
    common::cli::load_scene(&path).expect("the benchmark scene loads")
}

/// A point on the floor between the balls, and the direction to the scene's first light:
/// the shadow ray tests every object and finds none in the way.
#[divan::bench]
fn shadow_query(bencher: divan::Bencher) {
    let scene = bench_scene();
    let point = Vec3::new(0.0, -4.0, -14.0);
    let (dir, distance) = scene.lights[0].direction_from(point).expect("a light");
    let camera = Ray::camera(Vec3::ZERO, -Vec3::Z);
    let floor = ObjectId::Plane(0);
    let ray = camera.spawn(RayKind::Shadow, point, dir, floor);
    bencher
        .with_inputs(RayStats::default)
        .bench_local_refs(|stats| black_box(&scene).occluded(black_box(&ray), distance, stats));
}

/// A camera ray through the middle of the benchmark scene's picture: it hits the glass ball.
#[divan::bench]
fn nearest_hit_query(bencher: divan::Bencher) {
    let scene = bench_scene();
    let ray = Ray::camera(Vec3::ZERO, Vec3::new(-0.08, -0.12, -1.0).normalize());
    bencher
        .with_inputs(RayStats::default)
        .bench_local_refs(|stats| black_box(&scene).cast(black_box(&ray), f32::INFINITY, stats));
}

#[divan::bench]
fn fresnel_exact(bencher: divan::Bencher) {
    bencher.bench(|| common::optics::fresnel(black_box(0.6), black_box(1.0), black_box(1.52)));
}

#[divan::bench]
fn fresnel_schlick(bencher: divan::Bencher) {
    bencher.bench(|| common::optics::schlick(black_box(0.6), black_box(1.0), black_box(1.52)));
}

const FRAME: RenderSettings = RenderSettings {
    width: 640,
    height: 360,
    spp: 1,
};

/// One frame of `lesson`'s default scene.
fn frame<L: Lesson + Default>(bencher: divan::Bencher) {
    let scene = common::cli::load_scene(&default_scene::<L>()).expect("the scene loads");
    frame_of(bencher, L::default(), &scene);
}

/// One frame of `scene` as `lesson` renders it, at [`FRAME`], on every core.
fn frame_of<L: Lesson>(bencher: divan::Bencher, lesson: L, scene: &Scene) {
    let renderer = Renderer::new(None).expect("a thread pool");
    bencher.bench_local(|| render_lesson(&lesson, scene, FRAME, &renderer));
}

/// One frame of each lesson's default scene at 640 × 360, on every core: the render alone
/// (no loading, no PNG), as `--stats` times it.
#[divan::bench_group(sample_count = 20)]
mod frame_640x360 {
    #[divan::bench]
    fn lesson01_mirror(bencher: divan::Bencher) {
        super::frame::<lesson01_mirror::Switches>(bencher);
    }
    #[divan::bench]
    fn lesson02_epsilon(bencher: divan::Bencher) {
        super::frame::<lesson02_epsilon::Switches>(bencher);
    }
    #[divan::bench]
    fn lesson03_snell(bencher: divan::Bencher) {
        super::frame::<lesson03_snell::Switches>(bencher);
    }
    #[divan::bench]
    fn lesson04_tir(bencher: divan::Bencher) {
        super::frame::<lesson04_tir::Switches>(bencher);
    }
    #[divan::bench]
    fn lesson05_fresnel(bencher: divan::Bencher) {
        super::frame::<lesson05_fresnel::Switches>(bencher);
    }
    #[divan::bench]
    fn lesson06_ray_depth(bencher: divan::Bencher) {
        super::frame::<lesson06_ray_depth::Switches>(bencher);
    }

    /// The benchmark scene at depth 4, 640 × 360.
    #[divan::bench]
    fn bench_whitted_depth4(bencher: divan::Bencher) {
        let lesson = lesson06_ray_depth::Switches {
            max_depth: 4,
            ..Default::default()
        };
        super::frame_of(bencher, lesson, &super::bench_scene());
    }
}
