//! The two shapes the lessons need, spheres and infinite planes, and what a hit reports.
//!
//! Both intersect in plain `f32`, the way a first ray tracer does, so the rounding error that
//! lesson 02 is about is really there.

use std::borrow::Cow;

use glam::{Mat4, Vec3, Vec4};

use crate::material::MaterialId;
use crate::medium::Media;
use crate::object::ObjectId;
use crate::ray::Ray;

/// A ray–surface intersection.
#[derive(Clone, Debug)]
pub struct Hit {
    /// Ray parameter of the hit: `point = ray.origin + t * ray.dir`.
    pub t: f32,
    pub point: Vec3,
    /// Unit geometric normal pointing *out* of the object (for a plane: its stated normal),
    /// whichever side the ray came from. Use [`Hit::front_face`] to tell the sides apart.
    pub normal: Vec3,
    /// The hit point relative to the object, for textures: from a sphere's centre, or within
    /// the plane from its anchor point.
    pub local: Vec3,
    pub object: ObjectId,
    pub material: MaterialId,
    /// The transparent objects the ray is inside when it arrives here, when they are not the
    /// ones it started in: [`crate::scene::Scene::cast`] took it on the way through a boundary
    /// that was no interface (inside a medium of higher priority, see [`crate::medium`]).
    /// Boxed, as it is rare, so that a hit stays small to copy.
    pub media_on_arrival: Option<Box<Media>>,
}

impl Hit {
    /// `ray` as it arrives here: in [`Hit::media_on_arrival`] when it passed a boundary that
    /// was no interface, otherwise `ray` itself.
    pub fn arriving<'a>(&self, ray: &'a Ray) -> Cow<'a, Ray> {
        match &self.media_on_arrival {
            Some(media) => Cow::Owned(ray.into_media(**media)),
            None => Cow::Borrowed(ray),
        }
    }

    /// True when the ray that made this hit arrived from the outside (against the normal).
    pub fn front_face(&self, ray_dir: Vec3) -> bool {
        ray_dir.dot(self.normal) < 0.0
    }

    /// The normal turned to face the incoming ray (the side the ray is on).
    pub fn facing_normal(&self, ray_dir: Vec3) -> Vec3 {
        if self.front_face(ray_dir) {
            self.normal
        } else {
            -self.normal
        }
    }
}

/// A sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    pub center: Vec3,
    /// Always > 0 (the scene loader checks).
    pub radius: f32,
    pub material: MaterialId,
}

/// How [`Sphere::intersect`] solves its quadratic. Both work in `f32`; they differ in where
/// the rounding error goes.
///
/// Write `oc = origin − centre`, `d` the ray direction, `b = oc·d`, `c = |oc|² − r²`.
///
/// **Textbook** takes the discriminant as `b² − |d|²c`. Both terms are about `|oc|²` while their
/// difference is at most `r²`, so the discriminant carries an absolute error of a few
/// `ulp(|oc|²) ≈ |oc|² · 2⁻²³`, and its square root moves the hit by about
/// `ulp(|oc|²) / r`: relative to the radius, the error grows like `2⁻²³ (|oc|/r)²`. An offset
/// that scales with the coordinates (`2⁻¹⁵ |oc|` for `offset_scaled`) is outgrown once
/// `|oc|/r` passes `2⁸`–`2⁹`, a few hundred: a small object far from the ray origin, the
/// telephoto case of lesson 02, gets hit points buried inside it and shadow rays that find it
/// again. Around `|oc|/r ≈ 10⁴` (`r² ≈ ulp(|oc|²)`), `c` and the discriminant are pure noise
/// and most rays of the frame hit or miss the sphere at random.
///
/// **Stable** is Ray Tracing Gems ch. 7 (Haines, Günther, Akenine-Möller, "Precision
/// Improvements for Ray/Sphere Intersection"): the discriminant is computed from the
/// perpendicular distance of the centre to the ray, `|d|²(r² − |oc − (b/|d|²) d|²)`, whose terms
/// are about `r²`, so its error is `ulp(r²)` whatever the distance; the near-zero root is
/// `c/q` with `q = −b − sign(b)·√discriminant`, which never subtracts two nearly equal numbers
/// (the far root is `q/|d|²`); and [`Shape::hit`] puts the hit point back onto the
/// surface (`centre + r · unit(point − centre)`), which removes the `ulp(|oc|)`-sized error of
/// `origin + t·dir` along the normal, leaving about `ulp(|centre|) + ulp(r)`.
///
/// Cost: about 6 % more render time on lesson 02's scene (measured in its README).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SphereIntersection {
    /// `b² − ac` and `(−b ± √)/a`: fine while `|oc|/r` stays under a few hundred.
    Textbook,
    /// Discriminant from the perpendicular distance, roots without cancellation, hit point
    /// refined onto the surface: holds for `|oc|/r` up to 10⁵ and beyond.
    #[default]
    Stable,
}

impl std::fmt::Display for SphereIntersection {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            SphereIntersection::Textbook => "textbook",
            SphereIntersection::Stable => "stable",
        })
    }
}

impl Sphere {
    /// The nearest intersection with `t_min < t < t_max`, if any, solved by `method`.
    #[inline(always)]
    pub fn intersect(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        method: SphereIntersection,
    ) -> Option<f32> {
        let (near, far) = self.roots(ray, method)?;
        if near > t_min && near < t_max {
            return Some(near);
        }
        (far > t_min && far < t_max).then_some(far)
    }

    /// Both roots, nearest first, solved by `method`; `None` when the ray misses.
    #[inline(always)]
    pub fn roots(&self, ray: &Ray, method: SphereIntersection) -> Option<(f32, f32)> {
        match method {
            SphereIntersection::Textbook => self.roots_textbook(ray),
            SphereIntersection::Stable => self.roots_stable(ray),
        }
    }

    /// The two roots of the textbook quadratic `|o + t d − c|² = r²`, nearest first, or `None`
    /// when the ray misses. Its rounding error is what makes a ray that starts exactly on the
    /// surface find the surface again at a tiny `t` (acne), and what loses small, distant
    /// spheres (see [`SphereIntersection`]).
    #[inline(always)]
    pub fn roots_textbook(&self, ray: &Ray) -> Option<(f32, f32)> {
        let oc = ray.origin - self.center;
        let a = ray.dir.length_squared();
        let half_b = oc.dot(ray.dir);
        let c = oc.length_squared() - self.radius * self.radius;
        let discriminant = half_b * half_b - a * c;
        if discriminant < 0.0 {
            return None;
        }
        let root = discriminant.sqrt();
        Some(((-half_b - root) / a, (-half_b + root) / a))
    }

    /// The two roots by Ray Tracing Gems ch. 7, nearest first, or `None` when the ray misses
    /// (see [`SphereIntersection`] for why each step is there).
    ///
    /// Most rays of a frame miss most spheres, so a miss is first looked for without a
    /// division: [`Sphere::certainly_missed`]. Where that cannot tell, the full test decides,
    /// so the answer is bit for bit [`Sphere::roots_stable_unscreened`]'s (a property test
    /// checks it over rays and spheres at every scale).
    #[inline(always)]
    pub fn roots_stable(&self, ray: &Ray) -> Option<(f32, f32)> {
        if self.certainly_missed(ray) {
            return None;
        }
        self.roots_stable_unscreened(ray)
    }

    /// The relative margin of [`Sphere::certainly_missed`]: 2⁻¹⁷, 64 units in the last place,
    /// far above the few units that either discriminant can be off by.
    pub const MISS_MARGIN: f32 = 64.0 * f32::EPSILON;

    /// True when `ray`'s line passes so far from the sphere that no rounding could make the
    /// stable test find it: the textbook discriminant `b² − |d|²c` is below `−MISS_MARGIN ·
    /// |d|²|oc|²`. Both discriminants are wrong by a few units in the last place of
    /// `|d|²|oc|²` at most, so where this says "missed", the stable test says so too. It costs
    /// a few multiplications; the stable test's division, square root and second division
    /// are the long chain it spares. NaN or overflow compare false: not certain.
    #[inline(always)]
    pub fn certainly_missed(&self, ray: &Ray) -> bool {
        let oc = ray.origin - self.center;
        let a = ray.dir.length_squared();
        let half_b = oc.dot(ray.dir);
        let oc2 = oc.length_squared();
        let c = oc2 - self.radius * self.radius;
        // (`<=` would also screen the one value at the margin, which the margin covers as
        // well as any below it: an equivalent mutant.)
        half_b * half_b - a * c < -Self::MISS_MARGIN * (a * oc2)
    }

    /// [`Sphere::certainly_missed`] for up to four spheres at once, one in each lane of a
    /// four-wide vector: bit `i` of the answer is set when `ray` certainly misses
    /// `spheres[i]`. Each lane does the scalar test's operations in its order, so each bit is
    /// exactly the scalar answer (a property test checks it); bits past `spheres.len()` are
    /// clear. The spheres are loaded as they lie, centre and radius, and turned into one vector
    /// of x, one of y, one of z and one of radii by a 4 × 4 transpose. What a frame mostly does
    /// is turn spheres away, and this does it for four in about the instructions of one.
    #[inline(always)]
    pub fn certainly_missed_four(spheres: &[Sphere], ray: &Ray) -> u32 {
        debug_assert!(spheres.len() <= 4);
        let lane = |i: usize| {
            spheres
                .get(i)
                .map_or(Vec4::ZERO, |sphere| sphere.center.extend(sphere.radius))
        };
        let lanes = Mat4::from_cols(lane(0), lane(1), lane(2), lane(3)).transpose();
        let (center_x, center_y, center_z, radius) =
            (lanes.x_axis, lanes.y_axis, lanes.z_axis, lanes.w_axis);
        let oc_x = Vec4::splat(ray.origin.x) - center_x;
        let oc_y = Vec4::splat(ray.origin.y) - center_y;
        let oc_z = Vec4::splat(ray.origin.z) - center_z;
        let a = Vec4::splat(ray.dir.length_squared());
        let half_b = oc_x * ray.dir.x + oc_y * ray.dir.y + oc_z * ray.dir.z;
        let oc2 = oc_x * oc_x + oc_y * oc_y + oc_z * oc_z;
        let c = oc2 - radius * radius;
        let missed = (half_b * half_b - a * c).cmplt(-Self::MISS_MARGIN * (a * oc2));
        missed.bitmask() & ((1 << spheres.len()) - 1)
    }

    /// [`Sphere::roots_stable`] without its screen for certain misses.
    #[inline(always)]
    pub fn roots_stable_unscreened(&self, ray: &Ray) -> Option<(f32, f32)> {
        let oc = ray.origin - self.center;
        let a = ray.dir.length_squared();
        let half_b = oc.dot(ray.dir);
        // The centre's offset from the ray's line: its length is the perpendicular distance.
        let perpendicular = oc - (half_b / a) * ray.dir;
        let r2 = self.radius * self.radius;
        let discriminant = a * (r2 - perpendicular.length_squared());
        if discriminant < 0.0 {
            return None;
        }
        let c = oc.length_squared() - r2;
        // `−b` and `−sign(b)√` have the same sign: no cancellation. q is 0 only for a ray
        // that starts at a tangent point along the tangent (b = 0, discriminant 0, c = 0):
        // then `c/q` is NaN, `min`/`max` keep `q/a = 0`, and `t > t_min ≥ 0` refuses it.
        let q = -half_b - half_b.signum() * discriminant.sqrt();
        let (t0, t1) = (c / q, q / a);
        Some((t0.min(t1), t0.max(t1)))
    }

    /// `point` moved along the line from the centre onto the surface: `centre + r · unit(point −
    /// centre)`. A hit point computed as `origin + t·dir` is off the surface by about
    /// `ulp(|origin|)` plus the error of `t`; after this it is off by about `ulp(|centre|) +
    /// ulp(r)`, however far the ray came from. The centre itself stays where it is.
    pub fn onto_surface(&self, point: Vec3) -> Vec3 {
        let from_center = point - self.center;
        let length = from_center.length();
        if length > 0.0 && length.is_finite() {
            self.center + from_center * (self.radius / length)
        } else {
            point
        }
    }

    /// The unit outward normal at a point on the surface.
    pub fn normal_at(&self, point: Vec3) -> Vec3 {
        (point - self.center) / self.radius
    }
}

/// An infinite plane through `point` with unit `normal`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plane {
    pub point: Vec3,
    /// Unit length (the scene loader normalises it); its side is the plane's "outside".
    pub normal: Vec3,
    pub material: MaterialId,
}

impl Plane {
    /// The intersection with `t_min < t < t_max`, if any. A ray parallel to the plane misses.
    #[inline(always)]
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<f32> {
        let denominator = ray.dir.dot(self.normal);
        if denominator == 0.0 {
            return None;
        }
        let t = (self.point - ray.origin).dot(self.normal) / denominator;
        (t > t_min && t < t_max).then_some(t)
    }

    /// `point` relative to the anchor, with the component along the normal removed.
    pub fn local(&self, point: Vec3) -> Vec3 {
        let q = point - self.point;
        q - self.normal * q.dot(self.normal)
    }
}

/// One object of a scene, borrowed: what the scene's queries loop over, so that each query is
/// one loop over every object instead of a loop per kind of shape.
#[derive(Clone, Copy, Debug)]
pub enum Shape<'a> {
    Sphere(&'a Sphere),
    Plane(&'a Plane),
}

impl Shape<'_> {
    pub fn material(self) -> MaterialId {
        match self {
            Shape::Sphere(sphere) => sphere.material,
            Shape::Plane(plane) => plane.material,
        }
    }

    /// The nearest crossing of `ray` with the surface with `t_min < t < t_max`.
    ///
    /// Inlined, with the sphere and plane tests it calls (all `#[inline(always)]`), into the
    /// loop of each scene query, so that the method's `match` and the per-ray values leave
    /// the loop: 17 % fewer instructions on the benchmark scene, no slower, pixels unchanged
    /// (BENCHMARKS.md).
    #[inline(always)]
    pub fn nearest_crossing(
        self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        method: SphereIntersection,
    ) -> Option<f32> {
        match self {
            Shape::Sphere(sphere) => sphere.intersect(ray, t_min, t_max, method),
            Shape::Plane(plane) => plane.intersect(ray, t_min, t_max),
        }
    }

    /// Where `ray` crosses the surface with `0 < t < t_max`, nearest first: up to two points
    /// on a sphere (its near and far side), one on a plane.
    pub fn crossings(
        self,
        ray: &Ray,
        t_max: f32,
        method: SphereIntersection,
    ) -> impl Iterator<Item = f32> {
        // A crossing that does not exist is NaN, which the range test below refuses.
        let both = match self {
            Shape::Sphere(sphere) => sphere
                .roots(ray, method)
                .map_or([f32::NAN; 2], |(near, far)| [near, far]),
            Shape::Plane(plane) => [
                plane.intersect(ray, 0.0, t_max).unwrap_or(f32::NAN),
                f32::NAN,
            ],
        };
        both.into_iter().filter(move |&t| t > 0.0 && t < t_max)
    }

    /// The unit outward normal at a point on the surface.
    pub fn normal_at(self, point: Vec3) -> Vec3 {
        match self {
            Shape::Sphere(sphere) => sphere.normal_at(point),
            Shape::Plane(plane) => plane.normal,
        }
    }

    /// What a ray that crosses the surface at `t` hits. With the stable intersection a sphere's
    /// hit point is put back onto its surface ([`Sphere::onto_surface`]).
    pub fn hit(self, ray: &Ray, t: f32, object: ObjectId, method: SphereIntersection) -> Hit {
        let point = ray.at(t);
        match self {
            Shape::Sphere(sphere) => {
                let point = match method {
                    SphereIntersection::Textbook => point,
                    SphereIntersection::Stable => sphere.onto_surface(point),
                };
                Hit {
                    t,
                    point,
                    normal: sphere.normal_at(point),
                    local: point - sphere.center,
                    object,
                    material: sphere.material,
                    media_on_arrival: None,
                }
            }
            Shape::Plane(plane) => Hit {
                t,
                point,
                normal: plane.normal,
                local: plane.local(point),
                object,
                material: plane.material,
                media_on_arrival: None,
            },
        }
    }

    /// True when `point` is strictly inside: within a sphere, or on the side a plane's normal
    /// points away from (a plane bounds a half-space).
    pub fn contains(self, point: Vec3) -> bool {
        match self {
            Shape::Sphere(sphere) => (point - sphere.center).length() < sphere.radius,
            Shape::Plane(plane) => (point - plane.point).dot(plane.normal) < 0.0,
        }
    }

    /// How large the inside is, to enter nested objects outermost first: a sphere's radius,
    /// infinity for a plane's half-space.
    pub fn extent(self) -> f32 {
        match self {
            Shape::Sphere(sphere) => sphere.radius,
            Shape::Plane(_) => f32::INFINITY,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const METHODS: [SphereIntersection; 2] =
        [SphereIntersection::Textbook, SphereIntersection::Stable];

    fn sphere() -> Sphere {
        Sphere {
            center: Vec3::new(0.0, 0.0, -5.0),
            radius: 1.0,
            material: MaterialId(0),
        }
    }

    #[test]
    fn sphere_nearest_hit_from_outside_and_far_hit_from_inside() {
        for method in METHODS {
            let s = sphere();
            let outside = Ray::camera(Vec3::ZERO, -Vec3::Z);
            assert_eq!(s.intersect(&outside, 0.0, f32::INFINITY, method), Some(4.0));
            let inside = Ray::camera(s.center, -Vec3::Z);
            assert_eq!(s.intersect(&inside, 0.0, f32::INFINITY, method), Some(1.0));
            assert_eq!(s.intersect(&outside, 0.0, 3.9, method), None);
            let miss = Ray::camera(Vec3::ZERO, Vec3::Y);
            assert_eq!(s.intersect(&miss, 0.0, f32::INFINITY, method), None);
        }
    }

    #[test]
    fn sphere_hits_exactly_at_t_max_or_t_min_are_excluded() {
        let s = sphere();
        let ray = Ray::camera(Vec3::ZERO, -Vec3::Z);
        for method in METHODS {
            // The near hit is at exactly 4, the far one at exactly 6 (both forms round to them).
            assert_eq!(s.intersect(&ray, 0.0, 4.0, method), None, "{method}");
            assert_eq!(s.intersect(&ray, 4.0, 7.0, method), Some(6.0), "{method}");
            assert_eq!(s.intersect(&ray, 6.0, 7.0, method), None, "{method}");
            assert_eq!(s.intersect(&ray, 3.9, 4.1, method), Some(4.0), "{method}");
            // The far hit exactly at t_max is excluded too.
            assert_eq!(s.intersect(&ray, 4.0, 6.0, method), None, "{method}");
        }
    }

    /// A ray that starts on the surface and goes in (a refracted ray) meets the far side one
    /// diameter away, never its own start. Here `c = |oc|² − r² = 0` exactly: the stable form's
    /// `q = −b − sign(b)√` is `2`, while `−b + sign(b)√` would be 0 and lose the far root.
    #[test]
    fn sphere_entered_from_its_surface_meets_the_far_side() {
        let s = sphere();
        let entering = Ray::camera(Vec3::new(0.0, 0.0, -4.0), -Vec3::Z);
        assert_eq!(s.roots_textbook(&entering), Some((0.0, 2.0)));
        assert_eq!(s.roots_stable(&entering), Some((0.0, 2.0)));
        for method in METHODS {
            assert_eq!(
                s.intersect(&entering, 0.0, f32::INFINITY, method),
                Some(2.0),
                "{method}"
            );
        }
    }

    #[test]
    fn sphere_from_inside_off_centre_meets_the_far_side() {
        let s = sphere();
        let ray = Ray::camera(Vec3::new(0.0, 0.5, -5.0), Vec3::X);
        let expected = 0.75_f32.sqrt();
        for method in METHODS {
            let t = s.intersect(&ray, 0.0, f32::INFINITY, method).unwrap();
            assert!((t - expected).abs() < 1e-6, "{method}: {t}");
            // Looking back, the other side.
            let back = Ray::camera(ray.origin, -Vec3::X);
            let t = s.intersect(&back, 0.0, f32::INFINITY, method).unwrap();
            assert!((t - expected).abs() < 1e-6, "{method}: {t}");
        }
    }

    /// Bit for bit, so that `None` and `Some` must agree too; NaN equals NaN here.
    fn same_roots(a: Option<(f32, f32)>, b: Option<(f32, f32)>) -> bool {
        a.map(|(n, f)| (n.to_bits(), f.to_bits())) == b.map(|(n, f)| (n.to_bits(), f.to_bits()))
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(20_000))]
        /// The screen for certain misses never turns away a ray the full stable test would
        /// find, at any scale and any distance: the answers are the same bits. Rays are aimed
        /// within a few radii of the sphere (`aim`), where a screen could be wrong, and at a
        /// distance of up to 10⁶ radii, where the textbook discriminant is noise.
        #[test]
        fn screening_for_misses_changes_no_answer(
            scale in -12.0f32..12.0,
            distance in -2.0f32..6.0,
            from in proptest::array::uniform3(-1.0f32..1.0),
            aim in proptest::array::uniform3(-3.0f32..3.0),
            stretch in 0.5f32..2.0,
        ) {
            let radius = 10f32.powf(scale);
            let sphere = Sphere { center: Vec3::splat(radius * 0.37), radius, material: MaterialId(0) };
            let from = Vec3::from(from);
            proptest::prop_assume!(from.length() > 1e-3);
            let origin = sphere.center + from.normalize() * radius * 10f32.powf(distance);
            let target = sphere.center + Vec3::from(aim) * radius;
            let dir = (target - origin).normalize() * stretch;
            proptest::prop_assume!(dir.is_finite() && dir != Vec3::ZERO);
            let ray = Ray::camera(origin, dir);
            proptest::prop_assert!(
                same_roots(sphere.roots_stable(&ray), sphere.roots_stable_unscreened(&ray)),
                "{:?} vs {:?}", sphere.roots_stable(&ray), sphere.roots_stable_unscreened(&ray)
            );
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(5_000))]
        /// Four at a time, the screen says of each sphere exactly what it says of it alone,
        /// for one to four spheres of any size and any distance, and nothing of lanes past
        /// the last sphere.
        #[test]
        fn the_screen_of_four_is_the_screen_of_each(
            spheres in proptest::collection::vec(
                (proptest::array::uniform3(-1.0f32..1.0), -6.0f32..6.0), 1..=4),
            scale in -8.0f32..8.0,
            from in proptest::array::uniform3(-4.0f32..4.0),
            aim in proptest::array::uniform3(-1.0f32..1.0),
        ) {
            let unit = 10f32.powf(scale);
            let spheres: Vec<Sphere> = spheres.iter().map(|&(center, size)| Sphere {
                center: Vec3::from(center) * unit,
                radius: unit * 10f32.powf(size) * 0.1,
                material: MaterialId(0),
            }).collect();
            let origin = Vec3::from(from) * unit;
            let dir = Vec3::from(aim) - Vec3::from(from) * 0.01;
            proptest::prop_assume!(dir.length() > 1e-3);
            let ray = Ray::camera(origin, dir.normalize());
            let four = Sphere::certainly_missed_four(&spheres, &ray);
            for (i, sphere) in spheres.iter().enumerate() {
                proptest::prop_assert_eq!(four >> i & 1 == 1, sphere.certainly_missed(&ray), "sphere {}", i);
            }
            proptest::prop_assert_eq!(four >> spheres.len(), 0);
        }
    }

    #[test]
    fn the_screen_of_four_names_each_missed_sphere_by_its_lane() {
        let hit = sphere();
        let missed = Sphere {
            center: hit.center + Vec3::new(10.0, 0.0, 0.0),
            ..hit
        };
        let ray = Ray::camera(hit.center + Vec3::new(0.0, 0.0, 10.0), -Vec3::Z);
        let screen = |spheres: &[Sphere]| Sphere::certainly_missed_four(spheres, &ray);
        assert_eq!(screen(&[hit, missed, missed, hit]), 0b0110);
        assert_eq!(screen(&[missed, hit, missed]), 0b101);
        assert_eq!(screen(&[missed]), 0b1);
        assert_eq!(screen(&[hit]), 0);
        assert_eq!(screen(&[]), 0);
        // A graze within rounding is left to the full test, four at a time as alone.
        let r = hit.radius;
        let graze = Ray::camera(
            hit.center + Vec3::new(r * (1.0 + 1e-7), 0.0, 10.0),
            -Vec3::Z,
        );
        assert!(!hit.certainly_missed(&graze));
        assert_eq!(Sphere::certainly_missed_four(&[hit, missed], &graze), 0b10);
    }

    #[test]
    fn the_screen_turns_away_clear_misses_and_never_near_ones() {
        let sphere = sphere();
        let miss = |offset: f32| {
            let ray = Ray::camera(sphere.center + Vec3::new(offset, 0.0, 10.0), -Vec3::Z);
            sphere.certainly_missed(&ray)
        };
        let r = sphere.radius;
        assert!(
            miss(2.0 * r) && miss(-1.01 * r),
            "clear misses are screened"
        );
        assert!(!miss(0.0) && !miss(0.999 * r), "hits are not");
        assert!(
            !miss(r * (1.0 + 1e-7)),
            "a graze within rounding is left to the full test"
        );
        // The margin is relative, so a clear miss is screened at any scale.
        for scale in [1e-6f32, 1e6] {
            let small = Sphere {
                center: sphere.center * scale,
                radius: scale,
                material: MaterialId(0),
            };
            let ray = Ray::camera(small.center + Vec3::new(2.0, 0.0, 10.0) * scale, -Vec3::Z);
            assert!(small.certainly_missed(&ray), "at scale {scale}");
        }
        // Behind the ray, on its line's far side, the line still passes through the sphere.
        let behind = Ray::camera(sphere.center + Vec3::new(0.0, 0.0, -10.0), -Vec3::Z);
        assert!(!sphere.certainly_missed(&behind));
    }

    #[test]
    fn sphere_tangent_ray_touches_and_one_ulp_outside_misses_when_stable() {
        let s = sphere();
        let tangent = Ray::camera(Vec3::new(1.0, 0.0, 0.0), -Vec3::Z);
        for method in METHODS {
            assert_eq!(
                s.intersect(&tangent, 0.0, f32::INFINITY, method),
                Some(5.0),
                "{method}"
            );
        }
        // One ulp outside the tangent: |oc|² = 26 + 2.4e-7 rounds to 26, so the textbook
        // form cannot tell it from the tangent; the perpendicular distance can.
        let outside = Ray::camera(Vec3::new(1.0_f32.next_up(), 0.0, 0.0), -Vec3::Z);
        let stable = s.intersect(&outside, 0.0, f32::INFINITY, SphereIntersection::Stable);
        assert_eq!(stable, None);
        let textbook = s.intersect(&outside, 0.0, f32::INFINITY, SphereIntersection::Textbook);
        assert_eq!(textbook, Some(5.0));
        // A ray starting at the tangent point along the tangent touches at t = 0: no hit.
        let grazing = Ray::camera(Vec3::new(1.0, 0.0, -5.0), -Vec3::Z);
        for method in METHODS {
            assert_eq!(
                s.intersect(&grazing, 0.0, f32::INFINITY, method),
                None,
                "{method}"
            );
        }
    }

    /// How far `point` is from the surface of `sphere`, in f64, in units of `ulp(|centre|)`.
    fn off_surface_ulps(sphere: &Sphere, point: Vec3) -> f64 {
        let d = point.as_dvec3() - sphere.center.as_dvec3();
        let ulp = (sphere.center.length().next_up() - sphere.center.length()) as f64;
        (d.length() - sphere.radius as f64).abs() / ulp
    }

    /// A small sphere 6 units from the ray origin, hit half a radius off its centre: how far
    /// from the surface does each form put the hit point, as the sphere shrinks?
    fn hit_point_error(ratio: f32, method: SphereIntersection) -> Option<f64> {
        let center = Vec3::new(0.3, 0.4, -6.0);
        let radius = center.length() / ratio;
        let s = Sphere {
            center,
            radius,
            material: MaterialId(0),
        };
        let origin = Vec3::new(0.0, 0.0, 0.0);
        let aim = center + Vec3::new(0.5 * radius, 0.3 * radius, 0.0);
        let ray = Ray::camera(origin, (aim - origin).normalize());
        let t = s.intersect(&ray, 0.0, f32::INFINITY, method)?;
        let point = match method {
            SphereIntersection::Textbook => ray.at(t),
            SphereIntersection::Stable => s.onto_surface(ray.at(t)),
        };
        Some(off_surface_ulps(&s, point))
    }

    #[test]
    fn stable_hit_points_stay_on_small_distant_spheres() {
        for ratio in [10.0, 1.0e2, 1.0e3, 1.0e4, 1.0e5] {
            let error = hit_point_error(ratio, SphereIntersection::Stable);
            assert!(
                error.is_some_and(|e| e <= 2.0),
                "|oc|/r = {ratio:e}: {error:?} ulps off the surface"
            );
        }
    }

    #[test]
    fn textbook_hit_points_sink_into_small_distant_spheres() {
        // Close by, the textbook form is off by a few ulps (9 here) ...
        let near = hit_point_error(10.0, SphereIntersection::Textbook);
        assert!(near.is_some_and(|e| e <= 20.0), "{near:?}");
        // ... but relative to the radius its error grows like (|oc|/r)²: about 200 ulps at
        // 10³ (1.5 % of the radius), and at 10⁴ more than the radius; from 3·10⁴ on, the ray
        // aimed at the sphere misses it.
        for ratio in [1.0e3, 1.0e4, 1.0e5] {
            let error = hit_point_error(ratio, SphereIntersection::Textbook);
            assert!(
                error.is_none_or(|e| e > 100.0),
                "|oc|/r = {ratio:e}: only {error:?} ulps off the surface"
            );
        }
    }

    #[test]
    fn onto_surface_keeps_the_direction_from_the_centre() {
        let s = sphere();
        let moved = s.onto_surface(Vec3::new(0.0, 3.0, -5.0));
        assert_eq!(moved, Vec3::new(0.0, 1.0, -5.0));
        let moved = s.onto_surface(Vec3::new(0.0, 0.0, -5.5));
        assert_eq!(moved, Vec3::new(0.0, 0.0, -6.0));
        // The centre itself has no direction: left where it is.
        assert_eq!(s.onto_surface(s.center), s.center);
        // Nor has a point whose distance overflows f32 (|p|² > 3.4e38): scaling by r/∞ = 0
        // would move it to the centre.
        let far = Vec3::new(3.0e38, 3.0e38, 0.0);
        assert_eq!(s.onto_surface(far), far);
    }

    #[test]
    fn sphere_normal_points_out() {
        let s = sphere();
        assert_eq!(s.normal_at(Vec3::new(0.0, 0.0, -4.0)), Vec3::Z);
        let big = Sphere { radius: 2.0, ..s };
        assert_eq!(big.normal_at(Vec3::new(0.0, -2.0, -5.0)), -Vec3::Y);
    }

    /// Rays whose direction is not unit length: `t` counts in lengths of `dir`, so the hits
    /// at distances 4 and 6 are at t = 2 and 3 along a direction of length 2.
    #[test]
    fn sphere_roots_scale_with_the_direction_length() {
        let s = sphere();
        let ray = Ray::camera(Vec3::ZERO, Vec3::new(0.0, 0.0, -2.0));
        assert_eq!(s.roots_textbook(&ray), Some((2.0, 3.0)));
        assert_eq!(s.roots_stable(&ray), Some((2.0, 3.0)));
        // Off the axis, half a radius up: the chord is √3 long.
        let ray = Ray::camera(Vec3::new(0.0, 0.5, 0.0), Vec3::new(0.0, 0.0, -2.0));
        let half_chord = 0.75_f32.sqrt();
        for (near, far) in [s.roots_textbook(&ray), s.roots_stable(&ray)].map(Option::unwrap) {
            assert!((near - (5.0 - half_chord) / 2.0).abs() < 1e-6, "{near}");
            assert!((far - (5.0 + half_chord) / 2.0).abs() < 1e-6, "{far}");
        }
    }

    #[test]
    fn sphere_intersections_are_named_as_the_flag_writes_them() {
        assert_eq!(SphereIntersection::Textbook.to_string(), "textbook");
        assert_eq!(SphereIntersection::Stable.to_string(), "stable");
        assert_eq!(SphereIntersection::default(), SphereIntersection::Stable);
    }

    /// The local point drops the component along the normal, however far off the plane.
    #[test]
    fn plane_local_points_lie_in_the_plane() {
        let p = Plane {
            point: Vec3::new(3.0, -2.0, 4.0),
            normal: Vec3::Y,
            material: MaterialId(0),
        };
        assert_eq!(
            p.local(Vec3::new(1.0, 3.0, 1.0)),
            Vec3::new(-2.0, 0.0, -3.0)
        );
    }

    #[test]
    fn plane_hits_from_both_sides_and_misses_when_parallel() {
        let p = Plane {
            point: Vec3::ZERO,
            normal: Vec3::Y,
            material: MaterialId(0),
        };
        let down = Ray::camera(Vec3::new(0.0, 2.0, 0.0), -Vec3::Y);
        assert_eq!(p.intersect(&down, 0.0, f32::INFINITY), Some(2.0));
        let up = Ray::camera(Vec3::new(0.0, -3.0, 0.0), Vec3::Y);
        assert_eq!(p.intersect(&up, 0.0, f32::INFINITY), Some(3.0));
        let parallel = Ray::camera(Vec3::new(0.0, 1.0, 0.0), Vec3::X);
        assert_eq!(p.intersect(&parallel, 0.0, f32::INFINITY), None);
        let away = Ray::camera(Vec3::new(0.0, 1.0, 0.0), Vec3::Y);
        assert_eq!(p.intersect(&away, 0.0, f32::INFINITY), None);
    }

    /// A slanted ray: distance 3 above the plane, going down at cos θ = 0.6 (a 3-4-5
    /// triangle), meets it after 5 along the ray, not 3 · 0.6.
    #[test]
    fn plane_hit_along_a_slanted_ray_is_the_height_over_the_cosine() {
        let p = Plane {
            point: Vec3::new(1.0, 2.0, 0.0),
            normal: Vec3::Y,
            material: MaterialId(0),
        };
        let slanted = Ray::camera(Vec3::new(0.0, 5.0, 0.0), Vec3::new(0.8, -0.6, 0.0));
        let t = p.intersect(&slanted, 0.0, f32::INFINITY).unwrap();
        assert!((t - 5.0).abs() < 1e-5, "{t}");
    }

    /// Like the sphere: hits exactly at `t_min` (a ray starting on the plane) or at `t_max`
    /// (a shadow ray ending on it) are excluded.
    #[test]
    fn plane_hits_exactly_at_t_min_or_t_max_are_excluded() {
        let p = Plane {
            point: Vec3::ZERO,
            normal: Vec3::Y,
            material: MaterialId(0),
        };
        let on_plane = Ray::camera(Vec3::ZERO, -Vec3::Y);
        assert_eq!(p.intersect(&on_plane, 0.0, f32::INFINITY), None);
        let down = Ray::camera(Vec3::new(0.0, 2.0, 0.0), -Vec3::Y);
        assert_eq!(p.intersect(&down, 0.0, 2.0), None);
        assert_eq!(p.intersect(&down, 0.0, 2.5), Some(2.0));
        assert_eq!(p.intersect(&down, 2.0, 3.0), None);
    }

    #[test]
    fn facing_normal_faces_the_ray() {
        let hit = Hit {
            t: 1.0,
            point: Vec3::ZERO,
            normal: Vec3::Y,
            local: Vec3::ZERO,
            object: ObjectId::Plane(0),
            material: MaterialId(0),
            media_on_arrival: None,
        };
        assert!(hit.front_face(-Vec3::Y));
        assert_eq!(hit.facing_normal(-Vec3::Y), Vec3::Y);
        assert!(!hit.front_face(Vec3::Y));
        assert_eq!(hit.facing_normal(Vec3::Y), -Vec3::Y);
        // Along the surface is not "from the outside".
        assert!(!hit.front_face(Vec3::X));
    }
}
