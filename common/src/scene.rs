//! A scene in memory: camera, lights, background, objects and their materials, and the
//! brute-force ray cast over all objects (a handful of spheres and planes needs no BVH).

use std::sync::Arc;

use glam::Vec3;

use crate::camera::CameraSpec;
use crate::environment::EnvironmentMap;
use crate::geometry::{Hit, Plane, Shape, Sphere, SphereIntersection};
use crate::material::{Dielectric, Material, MaterialId};
use crate::medium::{Media, Medium};
use crate::object::ObjectId;
use crate::ray::Ray;
use crate::stats::RayStats;

/// A point light. Its light does not fall off with distance: `intensity` is the radiance a
/// white diffuse surface facing the light head-on reflects. This keeps images the same when a
/// whole scene is scaled (lesson 02).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointLight {
    pub position: Vec3,
    pub intensity: Vec3,
}

impl PointLight {
    /// Unit direction from `point` to the light, and the distance to it; `None` when the point
    /// is at the light (or so far away that the distance overflows), where no direction exists.
    pub fn direction_from(&self, point: Vec3) -> Option<(Vec3, f32)> {
        let to_light = self.position - point;
        let distance = to_light.length();
        (distance > 0.0 && distance.is_finite()).then(|| (to_light / distance, distance))
    }
}

/// What a ray that escapes the scene sees.
///
/// Not `Copy`, and matched by reference: a kind that holds an image (an environment map)
/// keeps it behind an `Arc`, so that copies of a scene (lesson 02 scales one) share it.
#[derive(Clone, Debug, PartialEq)]
pub enum Background {
    Constant(Vec3),
    /// Blends from `bottom` (looking straight down) to `top` (straight up) by the height of
    /// the ray direction.
    Gradient {
        bottom: Vec3,
        top: Vec3,
    },
    /// An image of the radiance from every direction, times `intensity`; shared, not copied,
    /// between copies of a scene.
    Environment {
        map: Arc<EnvironmentMap>,
        intensity: f32,
    },
}

impl Background {
    /// Radiance arriving along a ray travelling in unit direction `dir`.
    pub fn radiance(&self, dir: Vec3) -> Vec3 {
        match self {
            Background::Constant(color) => *color,
            Background::Gradient { bottom, top } => bottom.lerp(*top, 0.5 * (dir.y + 1.0)),
            Background::Environment { map, intensity } => *intensity * map.radiance(dir),
        }
    }
}

/// Everything a lesson renders.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    pub camera: CameraSpec,
    pub background: Background,
    /// Radiance a white diffuse surface reflects with no light on it (a crude stand-in for
    /// indirect light).
    pub ambient: Vec3,
    pub lights: Vec<PointLight>,
    pub spheres: Vec<Sphere>,
    pub planes: Vec<Plane>,
    pub materials: Vec<Material>,
    /// `materials[i]` was called `material_names[i]` in the scene file.
    pub material_names: Vec<String>,
    /// How rays meet spheres; the scene loader sets [`SphereIntersection::Stable`], lesson 02
    /// switches it.
    pub sphere_intersection: SphereIntersection,
}

impl Scene {
    /// Calls `visit` with every object and its id, spheres first, then planes
    /// ([`Scene::any_object`] to the end).
    #[inline(always)]
    pub fn each_object<'a>(&'a self, mut visit: impl FnMut(ObjectId, Shape<'a>)) {
        self.any_object(|object, shape| {
            visit(object, shape);
            false
        });
    }

    /// Calls `stop` with each object and its id, spheres first, then planes, until it says
    /// true: whether it did.
    #[inline(always)]
    pub fn any_object<'a>(&'a self, stop: impl FnMut(ObjectId, Shape<'a>) -> bool) -> bool {
        self.any_object_of(|four| (1 << four.len()) - 1, stop)
    }

    /// [`Scene::any_object`], leaving out the spheres that `ray` certainly misses. The
    /// stable intersection screens for certain misses before it divides (see
    /// [`Sphere::roots_stable`]); here that screen runs on four spheres at a time, and a
    /// sphere it turns away is not called for at all, so a query's answer is the same bits as
    /// if it had tested every object. The textbook intersection has no screen: every sphere
    /// is called for.
    #[inline(always)]
    pub fn any_object_along<'a>(
        &'a self,
        ray: &Ray,
        stop: impl FnMut(ObjectId, Shape<'a>) -> bool,
    ) -> bool {
        match self.sphere_intersection {
            SphereIntersection::Stable => self.any_object_of(
                |four| !Sphere::certainly_missed_four(four, ray) & ((1 << four.len()) - 1),
                stop,
            ),
            SphereIntersection::Textbook => self.any_object(stop),
        }
    }

    /// The one loop over the scene that every query shares: for each run of four spheres,
    /// `candidates` says (bit `i` for the run's sphere `i`) which to call `stop` with; then
    /// every plane. (A loop per kind of shape, so that the compiler knows the shape in each:
    /// measured 5 % fewer instructions per ray than one loop over an iterator of both.)
    #[inline(always)]
    fn any_object_of<'a>(
        &'a self,
        candidates: impl Fn(&[Sphere]) -> u32,
        mut stop: impl FnMut(ObjectId, Shape<'a>) -> bool,
    ) -> bool {
        for (run, four) in self.spheres.chunks(4).enumerate() {
            let mut left = candidates(four);
            while left != 0 {
                let lane = left.trailing_zeros() as usize;
                left &= left - 1;
                let object = ObjectId::Sphere((4 * run + lane) as u32);
                if stop(object, Shape::Sphere(&four[lane])) {
                    return true;
                }
            }
        }
        for (i, plane) in self.planes.iter().enumerate() {
            if stop(ObjectId::Plane(i as u32), Shape::Plane(plane)) {
                return true;
            }
        }
        false
    }

    /// The nearest hit with `0 < t < t_max`, over every object.
    pub fn hit(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        self.hit_between(ray, 0.0, t_max)
    }

    /// The nearest hit with `t_min < t < t_max`, over every object.
    fn hit_between(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let mut nearest = None;
        let mut t_max = t_max;
        self.any_object_along(
            ray,
            #[inline(always)]
            |object, shape| {
                let method = self.sphere_intersection;
                if let Some(t) = shape.nearest_crossing(ray, t_min, t_max, method) {
                    t_max = t;
                    nearest = Some((t, object, shape));
                }
                false
            },
        );
        let (t, object, shape) = nearest?;
        Some(shape.hit(ray, t, object, self.sphere_intersection))
    }

    /// Casts `ray`: counts it in `stats` by its kind and depth, finds the nearest hit before
    /// `t_max`, and counts a self-intersection when the ray finds the surface it is leaving.
    ///
    /// The boundary of a transparent object inside a medium of higher priority is no
    /// interface (see [`crate::medium`]): the ray goes straight through it, and on to the next
    /// hit, with its media updated ([`Hit::media`]). The same ray is searched on past the
    /// boundary's `t`, so no origin is offset and nothing can be found twice.
    pub fn cast(&self, ray: &Ray, t_max: f32, stats: &mut RayStats) -> Option<Hit> {
        if !stats.count(ray) {
            if stats.observed {
                return self.cast_watched(ray, t_max, stats);
            }
            return None; // past a cost estimate's budget: the tree ends here
        }
        if ray.media.forgot_one() {
            stats.forgotten_media += 1;
        }
        // The media after the boundaries passed so far, once there are any (most rays pass
        // none, and copy nothing).
        let mut passed: Option<Box<Media>> = None;
        let mut t_min = 0.0;
        loop {
            let mut hit = self.hit_between(ray, t_min, t_max)?;
            let media = passed.as_deref().unwrap_or(&ray.media);
            // In vacuum every boundary is an interface: the test costs most rays nothing.
            if !media.is_vacuum()
                && let Some(medium) = self.material(hit.material).solid_medium()
                && !media.is_interface(hit.object, medium)
            {
                passed = Some(Box::new(media.crossing(hit.object, medium)));
                t_min = hit.t;
                continue;
            }
            if self.is_self_hit(ray, hit.object, hit.t) {
                stats.self_hits += 1;
            }
            hit.media_on_arrival = passed;
            return Some(hit);
        }
    }

    /// Casts a shadow ray: true when anything lies on `ray` with `0 < t < distance` (the
    /// light's distance; anything beyond the light casts no shadow on this point).
    ///
    /// It asks "is anything in the way?", not "what is nearest?", so it builds no [`Hit`],
    /// and it stops at the first object in the way other than the surface the ray leaves.
    /// That surface alone does not stop it: when it is the *only* thing in the way, the
    /// point is wrongly in shadow, which the eye sees as acne, and that is counted as a
    /// self-intersection; so until another blocker turns up, the search goes on.
    pub fn occluded(&self, ray: &Ray, distance: f32, stats: &mut RayStats) -> bool {
        if !stats.count(ray) {
            if stats.observed {
                return self.occluded_watched(ray, distance, stats);
            }
            return false;
        }
        let mut blocked_by_self = false;
        let blocked_by_other = self.any_object_along(
            ray,
            #[inline(always)]
            |object, shape| match shape.nearest_crossing(
                ray,
                0.0,
                distance,
                self.sphere_intersection,
            ) {
                Some(t) if self.is_self_hit(ray, object, t) => {
                    blocked_by_self = true;
                    false
                }
                found => found.is_some(),
            },
        );
        if blocked_by_self && !blocked_by_other {
            stats.self_hits += 1;
        }
        blocked_by_self || blocked_by_other
    }

    /// Casts a shadow ray that transparent surfaces let through, without bending it: the
    /// fraction of a light's radiance that arrives along `ray` from `distance` away, per
    /// channel. An opaque surface with `0 < t < distance` blocks the light (the result is then
    /// zero, as [`Scene::occluded`] would say). Otherwise each interface the ray crosses, in
    /// order along it, multiplies the result by `weight(glass, cos, n_outside)`: `cos = |dir ·
    /// normal|` there (a sphere crossed through counts twice, at its near and far side, at the
    /// same angle) and `n_outside` the index of the medium around `glass` there, tracked from
    /// the ray's media as a camera ray's are (a glass ball under water has water around it). A
    /// boundary inside a medium of higher priority is no interface and weighs nothing. Each
    /// stretch of the ray in one medium, up to an interface or to the light, is multiplied
    /// by that medium's tint ([`Scene::medium_tint`]); a thin wall's own tint is `weight`'s to
    /// give. With nothing in the way the result is `Vec3::ONE`.
    ///
    /// This is the Whitted shortcut for shadows behind glass: the ray to the light goes on
    /// straight, where the refracted light would have been bent (and focused) elsewhere. The
    /// straight ray stands for a bent path, so `weight` is asked about light going *into* the
    /// object from outside at the straight ray's angle, at both faces: by reciprocity, the
    /// path bent at both faces keeps `T(θ; n_outside → n_glass)` at each. Light from outside
    /// a denser object is never totally reflected; light in water meeting an air bubble is.
    /// Self-intersections are counted as in [`Scene::occluded`]: when the only opaque surface
    /// in the way is the one the ray leaves.
    pub fn transmittance(
        &self,
        ray: &Ray,
        distance: f32,
        stats: &mut RayStats,
        weight: impl Fn(&Dielectric, f32, f32) -> Vec3,
    ) -> Vec3 {
        if !stats.count(ray) {
            if stats.observed {
                return self.transmittance_watched(ray, distance, stats, weight);
            }
            return Vec3::ONE;
        }
        let mut blocked_by_other = false;
        let mut blocked_by_self = false;
        // Allocates only for a ray that meets glass.
        let mut crossings: Vec<(f32, ObjectId, Shape<'_>, &Dielectric)> = Vec::new();
        self.any_object_along(
            ray,
            #[inline(always)]
            |object, shape| {
                for t in shape.crossings(ray, distance, self.sphere_intersection) {
                    match self.material(shape.material()) {
                        Material::Dielectric(glass) => crossings.push((t, object, shape, glass)),
                        _ if self.is_self_hit(ray, object, t) => blocked_by_self = true,
                        _ => blocked_by_other = true,
                    }
                }
                false
            },
        );
        if blocked_by_self && !blocked_by_other {
            stats.self_hits += 1;
        }
        if blocked_by_self || blocked_by_other {
            return Vec3::ZERO;
        }
        crossings.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut through = Vec3::ONE;
        let mut media = ray.media;
        for (t, object, shape, glass) in crossings {
            let cos = ray.dir.dot(shape.normal_at(ray.at(t))).abs();
            if glass.thin_walled {
                through *= weight(glass, cos, media.ior());
                continue;
            }
            let after = media.crossing(object, glass.medium());
            if media.is_interface(object, glass.medium()) {
                // Entering, the medium around is the one before; leaving, the one after.
                let outside = if media.is_inside(object) {
                    &after
                } else {
                    &media
                };
                // The stretch in the medium before ends here.
                through *= self.medium_tint(&media) * weight(glass, cos, outside.ior());
            }
            media = after;
        }
        // The last stretch, to the light.
        through * self.medium_tint(&media)
    }

    /// [`Scene::cast`] while `--explain` watches ([`RayStats::observed`]): the same query,
    /// asked of [`crate::watch`] first, which may answer it itself (then nothing is
    /// intersected: a replay's replaced query costs no look at the scene), and else told what
    /// it found, to record it. Out of the way of renders: a watched [`RayStats::count`]
    /// refuses every ray, on the path a cost estimate's budget already takes, so a render pays
    /// nothing for it.
    #[cold]
    #[inline(never)]
    fn cast_watched(&self, ray: &Ray, t_max: f32, stats: &mut RayStats) -> Option<Hit> {
        if let Some(answer) = crate::watch::ask_cast(ray) {
            return answer;
        }
        stats.observed = false;
        let hit = self.cast(ray, t_max, stats);
        stats.observed = true;
        crate::watch::tell_cast(ray, &hit, stats.total_internal_reflections);
        hit
    }

    /// [`Scene::occluded`] while `--explain` watches, as [`Scene::cast_watched`].
    #[cold]
    #[inline(never)]
    fn occluded_watched(&self, ray: &Ray, distance: f32, stats: &mut RayStats) -> bool {
        if let Some(through) = crate::watch::ask_shadow(ray) {
            return through == Vec3::ZERO;
        }
        stats.observed = false;
        let blocked = self.occluded(ray, distance, stats);
        stats.observed = true;
        let through = if blocked { Vec3::ZERO } else { Vec3::ONE };
        crate::watch::tell_shadow(ray, through, stats.total_internal_reflections);
        blocked
    }

    /// [`Scene::transmittance`] while `--explain` watches, as [`Scene::cast_watched`].
    #[cold]
    #[inline(never)]
    fn transmittance_watched(
        &self,
        ray: &Ray,
        distance: f32,
        stats: &mut RayStats,
        weight: impl Fn(&Dielectric, f32, f32) -> Vec3,
    ) -> Vec3 {
        if let Some(through) = crate::watch::ask_shadow(ray) {
            return through;
        }
        stats.observed = false;
        let through = self.transmittance(ray, distance, stats, weight);
        stats.observed = true;
        crate::watch::tell_shadow(ray, through, stats.total_internal_reflections);
        through
    }

    /// True when a hit of `object` at `t` is `ray` finding again, by rounding error, the surface it leaves.
    ///
    /// Exact for the shapes the workbook has, whatever the distance of the hit:
    /// - a straight ray meets a plane once, so a ray that left a plane and hits it again is
    ///   always a self-hit;
    /// - a ray that leaves a sphere outwards (`dir · (origin − centre) ≥ 0`) moves away from
    ///   the centre for ever after, so it can never meet that sphere again;
    /// - a ray that leaves a sphere inwards (into it: refraction, from lesson 03 on) meets it
    ///   once more, at the far side, from inside (a back-face hit); a front-face hit of that
    ///   sphere (`dir · (point − centre) < 0`) is the near side found again.
    pub fn is_self_hit(&self, ray: &Ray, object: ObjectId, t: f32) -> bool {
        if ray.from != Some(object) {
            return false;
        }
        match object {
            ObjectId::Plane(_) => true,
            ObjectId::Sphere(i) => {
                let center = self.spheres[i as usize].center;
                let outwards = ray.dir.dot(ray.origin - center) >= 0.0;
                outwards || ray.dir.dot(ray.at(t) - center) < 0.0
            }
        }
    }

    /// The transparent objects that contain `point`, entered outermost first: dielectric
    /// half-spaces (a plane contains the side its normal points away from), then dielectric
    /// spheres from the largest to the smallest, which is the order nested objects are entered
    /// in. A camera ray starts in the media that contain the camera.
    pub fn media_at(&self, point: Vec3) -> Media {
        let mut containing: Vec<(f32, ObjectId, Medium)> = Vec::new();
        self.each_object(|object, shape| {
            if let Some(medium) = self.material(shape.material()).solid_medium()
                && shape.contains(point)
            {
                containing.push((shape.extent(), object, medium));
            }
        });
        // Largest first; a sort that keeps equals in order keeps the scene's order among them.
        containing.sort_by(|a, b| b.0.total_cmp(&a.0));
        containing
            .into_iter()
            .fold(Media::VACUUM, |media, (_, object, medium)| {
                media.entering(object, medium)
            })
    }

    /// The tint of the medium a ray inside `media` travels through ([`Media::current`]): that
    /// of the solid dielectric whose medium it is, white in vacuum. A tint is the medium's:
    /// light that crosses the medium is multiplied by it once per crossing, that is once for
    /// each stretch a ray travels in it, from the surface where the ray got in (or last turned
    /// back) to the next surface it meets, whatever its length (`scenes/README.md`).
    pub fn medium_tint(&self, media: &Media) -> Vec3 {
        let Some((object, _)) = media.current() else {
            return Vec3::ONE;
        };
        let material = match object {
            ObjectId::Sphere(i) => self.spheres[i as usize].material,
            ObjectId::Plane(i) => self.planes[i as usize].material,
        };
        match self.material(material) {
            Material::Dielectric(glass) => glass.tint,
            _ => Vec3::ONE,
        }
    }

    pub fn material(&self, id: MaterialId) -> &Material {
        &self.materials[id.0 as usize]
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::ray::RayKind;

    /// A sphere of radius 1 at the origin and the floor under it.
    fn scene() -> Scene {
        let source = r#"
            [camera]
            position = [0.0, 0.0, 5.0]
            look_at  = [0.0, 0.0, 0.0]
            vfov     = 40.0
            [[sphere]]
            center   = [0.0, 0.0, 0.0]
            radius   = 1.0
            material = "m"
            [[plane]]
            point    = [0.0, -1.0, 0.0]
            normal   = [0.0, 1.0, 0.0]
            material = "m"
            [materials.m]
            kind  = "diffuse"
            color = [0.5, 0.5, 0.5]
        "#;
        Scene::from_toml(source, "self_hit.toml").unwrap()
    }

    const SPHERE: ObjectId = ObjectId::Sphere(0);
    const FLOOR: ObjectId = ObjectId::Plane(0);

    /// A shadow ray from `origin` along `dir`, leaving `from`.
    fn leaving(from: ObjectId, origin: Vec3, dir: Vec3) -> Ray {
        Ray::camera(Vec3::ZERO, Vec3::Z).spawn(RayKind::Shadow, origin, dir.normalize(), from)
    }

    /// Nine spheres in a row along x (three runs of four, the last of one) and the floor: a
    /// ray down onto each finds that sphere, a ray between two finds the floor, and a shadow
    /// ray along the row is blocked by the first sphere past its origin, with both sphere
    /// intersections. So the screen of four at a time names each sphere by its own index,
    /// and turns away only the spheres a ray misses.
    #[test]
    fn queries_find_each_sphere_of_several_runs_of_four_by_its_own_index() {
        let mut row = scene();
        let sphere = row.spheres[0];
        row.spheres = (0..9)
            .map(|i| Sphere {
                center: Vec3::new(3.0 * i as f32, 0.0, 0.0),
                radius: 0.5 + 0.1 * i as f32,
                ..sphere
            })
            .collect();
        for method in [SphereIntersection::Stable, SphereIntersection::Textbook] {
            row.sphere_intersection = method;
            for i in 0..9 {
                let x = 3.0 * i as f32;
                let down = Ray::camera(Vec3::new(x, 10.0, 0.0), -Vec3::Y);
                let hit = row.hit(&down, f32::INFINITY).unwrap();
                assert_eq!(hit.object, ObjectId::Sphere(i), "{method}");
                assert!((hit.t - (10.0 - row.spheres[i as usize].radius)).abs() < 1e-5);
                let between = Ray::camera(Vec3::new(x + 1.5, 10.0, 0.0), -Vec3::Y);
                assert_eq!(row.hit(&between, f32::INFINITY).unwrap().object, FLOOR);
                let mut stats = RayStats::default();
                let along = leaving(FLOOR, Vec3::new(x - 1.5, 0.0, 0.0), Vec3::X);
                assert!(!row.occluded(&along, 0.1, &mut stats), "{method} {i}");
                assert!(row.occluded(&along, 3.0, &mut stats), "{method} {i}");
                let past = leaving(FLOOR, Vec3::new(x - 1.5, 0.0, 0.0), -Vec3::X);
                assert_eq!(row.occluded(&past, 3.0, &mut stats), i > 0, "{method} {i}");
            }
        }
    }

    #[test]
    fn a_hit_of_another_object_or_from_the_camera_is_never_a_self_hit() {
        let scene = scene();
        let camera = Ray::camera(Vec3::new(0.0, 2.0, 0.0), -Vec3::Y);
        assert!(!scene.is_self_hit(&camera, SPHERE, 1.0));
        let from_floor = leaving(FLOOR, Vec3::new(0.0, -1.0, 0.0), Vec3::Y);
        assert!(!scene.is_self_hit(&from_floor, SPHERE, 1.0));
    }

    #[test]
    fn any_hit_of_the_plane_a_ray_left_is_a_self_hit() {
        let scene = scene();
        let up = leaving(FLOOR, Vec3::new(0.0, -1.0, 3.0), Vec3::new(0.0, 1.0, 1.0));
        assert!(scene.is_self_hit(&up, FLOOR, 100.0));
        assert!(scene.is_self_hit(&up, FLOOR, 1e-7));
    }

    #[test]
    fn a_ray_leaving_a_sphere_outwards_never_meets_it_again() {
        let scene = scene();
        // Leaving the top, tilted outwards: any hit of the sphere, however far, is spurious,
        // back face (the origin rounded inside) or front face.
        let out = leaving(SPHERE, Vec3::Y, Vec3::new(1.0, 1.0, 0.0));
        assert!(scene.is_self_hit(&out, SPHERE, 1e-7));
        assert!(scene.is_self_hit(&out, SPHERE, 0.5));
        // Grazing: dir · (origin − centre) = 0 still leaves.
        let tangent = leaving(SPHERE, Vec3::Y, Vec3::X);
        assert!(scene.is_self_hit(&tangent, SPHERE, 1e-7));
    }

    #[test]
    fn a_ray_entering_a_sphere_meets_only_its_far_side() {
        let scene = scene();
        // Leaving the top inwards (refraction): the far side, seen from inside, is legitimate.
        let into = leaving(SPHERE, Vec3::Y, -Vec3::Y);
        assert!(!scene.is_self_hit(&into, SPHERE, 2.0));
        // The near side again, seen from outside (the origin rounded outside), is not.
        assert!(scene.is_self_hit(&into, SPHERE, 1e-7));
        // Entering off-centre: the far side of the chord is still legitimate.
        let slanted = leaving(SPHERE, Vec3::Y, Vec3::new(0.6, -0.8, 0.0));
        assert!(!scene.is_self_hit(&slanted, SPHERE, 1.6));
    }

    /// A ray that left the sphere inwards and touches it at a tangent point
    /// (`dir · (point − centre) = 0`) has not found the near side again: only a front-face hit
    /// (`< 0`) is.
    #[test]
    fn an_inward_ray_touching_the_sphere_is_not_a_self_hit() {
        let scene = scene();
        let towards_tangent = leaving(SPHERE, Vec3::new(-2.0, 1.0, 0.0), Vec3::X);
        assert!(!scene.is_self_hit(&towards_tangent, SPHERE, 2.0));
    }

    /// A water half-space (below y = 0.5), a glass ball in it, an air bubble in the ball, and
    /// two objects that contain no medium: an opaque sphere and a thin-walled glass shell.
    fn media_scene() -> Scene {
        let source = r#"
            [camera]
            position = [0.0, 10.0, 10.0]
            look_at  = [0.0, 0.0, 0.0]
            vfov     = 40.0
            [[sphere]]
            center   = [1.0, -1.0, 0.0]
            radius   = 1.0
            material = "air"
            [[sphere]]
            center   = [0.0, -1.0, 0.0]
            radius   = 4.0
            material = "glass"
            [[sphere]]
            center   = [1.0, -1.0, 0.0]
            radius   = 2.0
            material = "opaque"
            [[sphere]]
            center   = [1.0, -1.0, 0.0]
            radius   = 3.0
            material = "shell"
            [[plane]]
            point    = [2.0, 0.5, 3.0]
            normal   = [0.0, 1.0, 0.0]
            material = "water"
            [materials.air]
            kind = "dielectric"
            ior  = 1.0
            [materials.glass]
            kind = "dielectric"
            ior  = 1.5
            [materials.water]
            kind = "dielectric"
            ior  = 1.33
            [materials.shell]
            kind        = "dielectric"
            ior         = 1.5
            thin_walled = true
            [materials.opaque]
            kind  = "diffuse"
            color = [0.5, 0.5, 0.5]
        "#;
        Scene::from_toml(source, "media.toml").unwrap()
    }

    fn media_at(scene: &Scene, point: Vec3) -> Vec<(ObjectId, f32)> {
        let media = scene.media_at(point);
        media
            .objects()
            .map(|(object, medium)| (object, medium.ior))
            .collect()
    }

    #[test]
    fn media_at_a_point_are_its_containers_outermost_first() {
        let scene = media_scene();
        let (water, glass, air) = (
            (ObjectId::Plane(0), 1.33),
            (ObjectId::Sphere(1), 1.5),
            (ObjectId::Sphere(0), 1.0),
        );
        // In the bubble: water, then the larger ball, then the bubble (listed first).
        assert_eq!(
            media_at(&scene, Vec3::new(1.0, -1.2, 0.0)),
            [water, glass, air]
        );
        // In the water only: above y = 0, but below the plane at y = 0.5.
        assert_eq!(media_at(&scene, Vec3::new(0.0, 0.25, 20.0)), [water]);
        // Above the water: nothing.
        assert_eq!(media_at(&scene, Vec3::new(0.0, 5.0, 0.0)), []);
        // On a surface is outside it: on the water's plane, on the glass ball's bottom.
        assert_eq!(media_at(&scene, Vec3::new(0.0, 0.5, 20.0)), []);
        assert_eq!(media_at(&scene, Vec3::new(0.0, -5.0, 0.0)), [water]);
    }
    /// A shadow ray cast from `origin` straight up, leaving `from`, up to `distance`: whether
    /// it is blocked, and how many self-hits it counted.
    fn shadow_up(scene: &Scene, from: ObjectId, origin: Vec3, distance: f32) -> (bool, u64) {
        let mut stats = RayStats::default();
        let blocked = scene.occluded(&leaving(from, origin, Vec3::Y), distance, &mut stats);
        assert_eq!((stats.shadow, stats.depths()), (1, &[0, 1][..]));
        (blocked, stats.self_hits)
    }

    /// Only the surface a shadow ray leaves in its way is acne; anything else in its way, or
    /// as well, is a true shadow; what lies beyond the light casts none.
    #[test]
    fn occlusion_tells_acne_from_shadow() {
        let scene = scene();
        // Just under the floor it leaves (y = −1), far from the sphere: only itself.
        assert_eq!(
            shadow_up(&scene, FLOOR, Vec3::new(0.0, -1.001, 3.0), 10.0),
            (true, 1)
        );
        // Just inside the sphere's top, leaving it outwards: only itself.
        assert_eq!(
            shadow_up(&scene, SPHERE, Vec3::new(0.0, 0.9999, 0.0), 10.0),
            (true, 1)
        );
        // On the floor, under the sphere (whose bottom is 0.134 above): a true shadow ...
        let under = Vec3::new(0.5, -1.0, 0.0);
        assert_eq!(shadow_up(&scene, FLOOR, under, 10.0), (true, 0));
        // ... unless the light is nearer than the sphere.
        assert_eq!(shadow_up(&scene, FLOOR, under, 0.1), (false, 0));
        // Under the floor and under the sphere: the sphere is in the way as well, no acne.
        assert_eq!(
            shadow_up(&scene, FLOOR, Vec3::new(0.5, -1.001, 0.0), 10.0),
            (true, 0)
        );
        // Nothing above.
        assert_eq!(
            shadow_up(&scene, FLOOR, Vec3::new(3.0, -1.0, 0.0), 10.0),
            (false, 0)
        );
    }

    /// The shadow ray through glass tells acne from shadow as `occluded` does: an opaque
    /// surface that is only the one it leaves is counted as a self-hit.
    #[test]
    fn transmittance_counts_a_self_hit_when_only_the_surface_left_is_in_the_way() {
        let scene = glass_scene();
        let passes = |_: &Dielectric, _: f32, _: f32| Vec3::splat(0.5);
        let mut stats = RayStats::default();
        // Leaving the matte ball (centre z = -4) from just inside its front, outwards.
        let matte = ObjectId::Sphere(1);
        let acne = leaving(matte, Vec3::new(0.0, 0.0, -3.0001), Vec3::Z);
        assert_eq!(
            scene.transmittance(&acne, 0.5, &mut stats, passes),
            Vec3::ZERO
        );
        assert_eq!(stats.self_hits, 1);
        // On through the glass ball too: still only itself opaque in the way.
        assert_eq!(
            scene.transmittance(&acne, 10.0, &mut stats, passes),
            Vec3::ZERO
        );
        assert_eq!(stats.self_hits, 2);
    }

    /// A thin wall weighs at each face it is crossed at, with the medium around it outside.
    #[test]
    fn transmittance_weighs_a_thin_wall_at_both_faces() {
        let source = r#"
            [camera]
            position = [0.0, 0.0, 5.0]
            look_at  = [0.0, 0.0, 0.0]
            vfov     = 40.0
            [[sphere]]
            center   = [0.0, 0.0, 0.0]
            radius   = 1.0
            material = "shell"
            [materials.shell]
            kind        = "dielectric"
            ior         = 1.5
            thin_walled = true
        "#;
        let scene = Scene::from_toml(source, "shell.toml").unwrap();
        let passes = |glass: &Dielectric, _: f32, outside: f32| {
            assert!(glass.thin_walled && outside == 1.0);
            Vec3::splat(0.5)
        };
        let through = Ray::camera(Vec3::new(0.0, 0.0, 3.0), -Vec3::Z);
        let mut stats = RayStats::default();
        let t = scene.transmittance(&through, 10.0, &mut stats, passes);
        assert_eq!(t, Vec3::splat(0.25));
    }

    /// Crossings count for `0 < t < distance` only: not one exactly at the ray's origin, nor
    /// one exactly at the light.
    #[test]
    fn transmittance_counts_crossings_strictly_between_the_origin_and_the_light() {
        let scene = glass_scene();
        let passes = |_: &Dielectric, _: f32, _: f32| Vec3::splat(0.5);
        let mut stats = RayStats::default();
        // From the glass floor (y = −2) itself, straight up past the ball's side.
        let on_floor = leaving(SPHERE, Vec3::new(3.0, -2.0, 0.0), Vec3::Y);
        assert_eq!(
            scene.transmittance(&on_floor, 5.0, &mut stats, passes),
            Vec3::ONE
        );
        // Down onto the floor, the light exactly on it.
        let down = leaving(SPHERE, Vec3::new(3.0, 0.0, 0.0), -Vec3::Y);
        assert_eq!(
            scene.transmittance(&down, 2.0, &mut stats, passes),
            Vec3::ONE
        );
        assert_eq!(
            scene.transmittance(&down, 2.5, &mut stats, passes),
            Vec3::splat(0.5)
        );
        // The same for the glass ball (radius 1 at the origin), whose roots come out exact
        // here: from its front surface inwards, and with the light exactly on it.
        let on_ball = leaving(FLOOR, Vec3::new(0.0, 0.0, 1.0), -Vec3::Z);
        assert_eq!(
            scene.transmittance(&on_ball, 1.5, &mut stats, passes),
            Vec3::ONE
        );
        let towards = leaving(FLOOR, Vec3::new(0.0, 0.0, 3.0), -Vec3::Z);
        assert_eq!(
            scene.transmittance(&towards, 2.0, &mut stats, passes),
            Vec3::ONE
        );
        assert_eq!(
            scene.transmittance(&towards, 2.5, &mut stats, passes),
            Vec3::splat(0.5)
        );
    }

    #[test]
    fn casting_counts_the_ray_and_its_self_hit() {
        let scene = scene();
        let mut stats = RayStats::default();
        let inside_top = leaving(SPHERE, Vec3::new(0.0, 0.9999, 0.0), Vec3::Y);
        let hit = scene.cast(&inside_top, f32::INFINITY, &mut stats).unwrap();
        assert_eq!(hit.object, SPHERE);
        assert_eq!((stats.shadow, stats.self_hits), (1, 1));
        let from_camera = Ray::camera(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z);
        let hit = scene.cast(&from_camera, f32::INFINITY, &mut stats).unwrap();
        assert_eq!((hit.object, hit.t), (SPHERE, 4.0));
        assert_eq!((stats.camera, stats.self_hits), (1, 1));
    }

    #[test]
    fn backgrounds_give_their_radiance() {
        let constant = Background::Constant(Vec3::new(0.1, 0.2, 0.3));
        assert_eq!(constant.radiance(Vec3::X), Vec3::new(0.1, 0.2, 0.3));
        let gradient = Background::Gradient {
            bottom: Vec3::ZERO,
            top: Vec3::new(1.0, 2.0, 4.0),
        };
        assert_eq!(gradient.radiance(Vec3::Y), Vec3::new(1.0, 2.0, 4.0));
        assert_eq!(gradient.radiance(-Vec3::Y), Vec3::ZERO);
        // 60° above the horizon (y = 0.5): three quarters of the way up.
        let up = Vec3::new(0.75_f32.sqrt(), 0.5, 0.0);
        assert_eq!(gradient.radiance(up), Vec3::new(0.75, 1.5, 3.0));
        let map = EnvironmentMap::new(2, 1, vec![Vec3::splat(3.0); 2]).unwrap();
        let environment = Background::Environment {
            map: Arc::new(map),
            intensity: 2.0,
        };
        assert_eq!(environment.radiance(Vec3::X), Vec3::splat(6.0));
    }

    /// A glass ball at the origin, a matte ball behind it along -Z, and a glass floor below.
    fn glass_scene() -> Scene {
        let source = r#"
            [camera]
            position = [0.0, 0.0, 5.0]
            look_at  = [0.0, 0.0, 0.0]
            vfov     = 40.0
            [[sphere]]
            center   = [0.0, 0.0, 0.0]
            radius   = 1.0
            material = "glass"
            [[sphere]]
            center   = [0.0, 0.0, -4.0]
            radius   = 1.0
            material = "matte"
            [[plane]]
            point    = [0.0, -2.0, 0.0]
            normal   = [0.0, 1.0, 0.0]
            material = "glass"
            [materials.glass]
            kind = "dielectric"
            ior  = 1.5
            [materials.matte]
            kind  = "diffuse"
            color = [0.5, 0.5, 0.5]
        "#;
        Scene::from_toml(source, "transmittance.toml").unwrap()
    }

    /// Glass passes `0.9 × cos` at each crossing (in vacuum).
    fn glass_passes(_: &Dielectric, cos: f32, outside: f32) -> Vec3 {
        assert_eq!(outside, 1.0, "glass in vacuum");
        Vec3::splat(0.9 * cos)
    }

    #[test]
    fn transmittance_multiplies_each_crossing_and_stops_at_opaque_surfaces() {
        let scene = glass_scene();
        let mut stats = RayStats::default();
        let from = |origin: Vec3, dir: Vec3| leaving(FLOOR, origin, dir);
        // Head-on through the ball: two crossings at cos 1.
        let through = from(Vec3::new(0.0, 0.0, 3.0), -Vec3::Z);
        let t = scene.transmittance(&through, 4.5, &mut stats, glass_passes);
        assert!((t - Vec3::splat(0.81)).abs().max_element() < 1e-6, "{t}");
        // Only the near side lies before the light: one crossing.
        let t = scene.transmittance(&through, 3.0, &mut stats, glass_passes);
        assert!((t - Vec3::splat(0.9)).abs().max_element() < 1e-6, "{t}");
        // On to the matte ball behind: blocked.
        assert_eq!(
            scene.transmittance(&through, 100.0, &mut stats, glass_passes),
            Vec3::ZERO
        );
        // Through the glass floor at 60° from its normal: cos 0.5.
        let slanted = Vec3::new(3.0f32.sqrt(), -1.0, 0.0).normalize();
        let down = from(Vec3::new(5.0, 0.0, 0.0), slanted);
        let t = scene.transmittance(&down, 10.0, &mut stats, glass_passes);
        assert!((t - Vec3::splat(0.45)).abs().max_element() < 1e-6, "{t}");
        // Nothing in the way.
        let up = from(Vec3::new(5.0, 0.0, 0.0), Vec3::Y);
        assert_eq!(
            scene.transmittance(&up, 10.0, &mut stats, glass_passes),
            Vec3::ONE
        );
        assert_eq!(stats.shadow, 5);
        assert_eq!(stats.self_hits, 0);
    }

    /// A sphere and a plane away from the origin (for lengths, texture coordinates).
    pub(crate) fn offset_scene() -> Scene {
        let source = r#"
            [camera]
            position = [0.0, 0.0, 0.0]
            look_at  = [0.0, 0.0, -1.0]
            vfov     = 40.0
            [[sphere]]
            center   = [5.0, 1.0, -10.0]
            radius   = 2.0
            material = "a"
            [[plane]]
            point    = [3.0, -2.0, 4.0]
            normal   = [0.0, 1.0, 0.0]
            material = "b"
            [materials.a]
            kind  = "diffuse"
            color = [1.0, 1.0, 1.0]
            [materials.b]
            kind  = "mirror"
        "#;
        Scene::from_toml(source, "local.toml").unwrap()
    }

    /// Texture coordinates are relative to the object, not to the world origin.
    #[test]
    fn hits_report_points_relative_to_their_object() {
        let scene = offset_scene();
        let at_sphere = Ray::camera(Vec3::new(5.0, 1.0, 0.0), -Vec3::Z);
        let hit = scene.hit(&at_sphere, f32::INFINITY).unwrap();
        assert_eq!(hit.object, ObjectId::Sphere(0));
        assert_eq!(hit.material, MaterialId(0));
        assert_eq!((hit.t, hit.point), (8.0, Vec3::new(5.0, 1.0, -8.0)));
        assert_eq!(hit.local, Vec3::new(0.0, 0.0, 2.0));
        assert_eq!(hit.normal, Vec3::Z);

        let at_plane = Ray::camera(Vec3::new(1.0, 0.0, 1.0), -Vec3::Y);
        let hit = scene.hit(&at_plane, f32::INFINITY).unwrap();
        assert_eq!(hit.object, ObjectId::Plane(0));
        assert_eq!(hit.material, MaterialId(1));
        assert_eq!((hit.t, hit.point), (2.0, Vec3::new(1.0, -2.0, 1.0)));
        assert_eq!(hit.local, Vec3::new(-2.0, 0.0, -3.0));
        assert_eq!(hit.normal, Vec3::Y);
        assert!(scene.hit(&at_plane, 2.0).is_none(), "t_max is exclusive");
    }

    #[test]
    fn the_nearest_of_several_hits_wins() {
        let scene = offset_scene();
        // Straight down through the sphere's top onto the plane below it.
        let down = Ray::camera(Vec3::new(5.0, 10.0, -10.0), -Vec3::Y);
        let hit = scene.hit(&down, f32::INFINITY).unwrap();
        assert_eq!((hit.object, hit.t), (ObjectId::Sphere(0), 7.0));
        // Starting below the sphere, the plane is all there is.
        let below = Ray::camera(Vec3::new(5.0, -1.5, -10.0), -Vec3::Y);
        assert_eq!(
            scene.hit(&below, f32::INFINITY).unwrap().object,
            ObjectId::Plane(0)
        );
    }

    /// The self-hit rule measures from the sphere's own centre, not the world origin: on a
    /// sphere at (5, 1, −10) of radius 2, a ray leaving its top into it at a shallow angle
    /// (cos 0.0995 to the normal) meets the far side of a chord 4 · 0.0995 = 0.398 long, and
    /// finding the top again at once is acne. (Measured from the origin, both would flip.)
    #[test]
    fn self_hits_of_a_sphere_away_from_the_origin() {
        let scene = offset_scene();
        let sphere = ObjectId::Sphere(0);
        let into = leaving(
            sphere,
            Vec3::new(5.0, 3.0, -10.0),
            Vec3::new(0.0, -0.1, -1.0),
        );
        let chord = 4.0 * 0.1 / 1.01_f32.sqrt();
        assert!(!scene.is_self_hit(&into, sphere, chord));
        assert!(scene.is_self_hit(&into, sphere, 1e-6));
    }

    #[test]
    fn lights_give_direction_and_distance_except_at_themselves() {
        let light = PointLight {
            position: Vec3::new(0.0, 3.0, 4.0),
            intensity: Vec3::ONE,
        };
        assert_eq!(
            light.direction_from(Vec3::ZERO),
            Some((Vec3::new(0.0, 0.6, 0.8), 5.0))
        );
        assert_eq!(light.direction_from(light.position), None);
        assert_eq!(light.direction_from(Vec3::splat(f32::MAX)), None);
    }

    /// A glass ball of radius 1 at the origin floating half in water (the half-space y < 0),
    /// the ball of priority `ball_priority`, the water of 0.
    fn floating_ball(ball_priority: i16) -> Scene {
        let source = format!(
            r#"
            [camera]
            position = [0.0, 1.0, 5.0]
            look_at  = [0.0, 0.0, 0.0]
            vfov     = 40.0
            [[sphere]]
            center   = [0.0, 0.0, 0.0]
            radius   = 1.0
            material = "ball"
            [[plane]]
            point    = [0.0, 0.0, 0.0]
            normal   = [0.0, 1.0, 0.0]
            material = "water"
            [materials.ball]
            kind     = "dielectric"
            ior      = 1.52
            priority = {ball_priority}
            [materials.water]
            kind = "dielectric"
            ior  = 1.333
        "#
        );
        Scene::from_toml(&source, "floating.toml").unwrap()
    }

    const BALL: ObjectId = ObjectId::Sphere(0);
    const WATER: ObjectId = ObjectId::Plane(0);

    /// Inside the ball, straight down through the water's surface: with the ball of higher
    /// priority the surface is no interface, and the next hit is the ball's bottom, reached
    /// in the ball and the water; of equal priorities, the surface is found, a phantom.
    #[test]
    fn cast_passes_boundaries_inside_a_medium_of_higher_priority() {
        let scene = floating_ball(1);
        let ball = Medium {
            ior: 1.52,
            priority: 1,
        };
        let in_ball = Ray::camera(Vec3::new(0.6, 0.5, 0.0), -Vec3::Y)
            .into_media(Media::VACUUM.entering(BALL, ball));
        let mut stats = RayStats::default();
        let hit = scene.cast(&in_ball, f32::INFINITY, &mut stats).unwrap();
        assert_eq!(hit.object, BALL);
        assert!((hit.point.y + 0.8).abs() < 1e-5, "{}", hit.point);
        let media = hit
            .media_on_arrival
            .as_deref()
            .expect("the surface was passed");
        assert!(media.is_inside(WATER) && media.is_inside(BALL));
        assert_eq!(media.ior(), 1.52, "still in the ball");
        assert_eq!(
            media.crossing(BALL, ball).ior(),
            1.333,
            "out of it, in water"
        );
        assert_eq!(hit.arriving(&in_ball).media, *media);
        assert_eq!(
            stats.camera, 1,
            "one ray, however many boundaries it passes"
        );
        // Of equal priorities the water entered last is the medium: the surface is there.
        let phantom = floating_ball(0);
        let in_ball = in_ball.into_media(Media::VACUUM.entering(BALL, Medium::of_index(1.52)));
        let hit = phantom.cast(&in_ball, f32::INFINITY, &mut stats).unwrap();
        assert_eq!((hit.object, hit.t), (WATER, 0.5));
        assert!(hit.media_on_arrival.is_none());
        assert!(
            matches!(hit.arriving(&in_ball), std::borrow::Cow::Borrowed(_)),
            "nothing passed: the ray itself"
        );
        // From vacuum every boundary is an interface, whatever the priorities.
        let from_above = Ray::camera(Vec3::new(0.6, 5.0, 0.0), -Vec3::Y);
        let hit = scene.cast(&from_above, f32::INFINITY, &mut stats).unwrap();
        assert_eq!((hit.object, hit.t), (BALL, 4.2));
    }

    /// An air bubble (radius 0.5) in water, under the water's surface, and shadow rays going up
    /// through it to a light above: each crossing weighs `1 − R` of light entering the bubble
    /// from the water, so the bubble reflects at least R0 = 2 % at each side, and all of it
    /// where the straight ray meets it beyond the critical angle, 48.6°, asin(1/1.333).
    #[test]
    fn shadow_rays_know_the_media_they_cross() {
        let source = r#"
            [camera]
            position = [0.0, 1.0, 5.0]
            look_at  = [0.0, 0.0, 0.0]
            vfov     = 40.0
            [[sphere]]
            center   = [0.0, -2.0, 0.0]
            radius   = 0.5
            material = "air"
            [[plane]]
            point    = [0.0, 0.0, 0.0]
            normal   = [0.0, 1.0, 0.0]
            material = "water"
            [materials.air]
            kind = "dielectric"
            ior  = "vacuum"
            [materials.water]
            kind = "dielectric"
            ior  = 1.333
        "#;
        let scene = Scene::from_toml(source, "bubble.toml").unwrap();
        let passes = |glass: &Dielectric, cos: f32, outside: f32| {
            Vec3::splat(1.0 - crate::optics::fresnel(cos, outside, glass.ior).reflectance())
        };
        let mut stats = RayStats::default();
        let up_from = |x: f32| {
            let origin = Vec3::new(x, -3.0, 0.0);
            let ray = Ray::camera(origin, Vec3::Y).into_media(scene.media_at(origin));
            assert_eq!(ray.media.ior(), 1.333, "under water");
            ray
        };
        let r0 = ((1.333f32 - 1.0) / 2.333).powi(2);
        let through_centre = scene.transmittance(&up_from(0.0), 10.0, &mut stats, passes);
        // Into the bubble, out of it, and out of the water: 1 - R0 each.
        let expected = (1.0 - r0).powi(3);
        assert!(
            (through_centre.x - expected).abs() < 1e-5,
            "{through_centre}"
        );
        assert!(r0 > 0.02, "{r0}");
        // sin θ = 0.6 at the bubble: refracts; 0.8: beyond the critical angle, 0.75.
        assert!(
            scene
                .transmittance(&up_from(0.3), 10.0, &mut stats, passes)
                .x
                > 0.5
        );
        assert_eq!(
            scene.transmittance(&up_from(0.4), 10.0, &mut stats, passes),
            Vec3::ZERO
        );
        // Past the bubble's side: only the water's surface.
        let beside = scene.transmittance(&up_from(0.6), 10.0, &mut stats, passes);
        assert!((beside.x - (1.0 - r0)).abs() < 1e-5, "{beside}");
    }
}
