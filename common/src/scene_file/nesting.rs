//! How many transparent objects a point of the scene lies inside at once: a ray carries at
//! most [`MAX_NESTING`] media ([`crate::medium`]), so a scene where a point lies inside more
//! (a glass ball holding eight inner balls, a camera inside nine) is refused at load, rather
//! than rendered with a medium forgotten.
//!
//! The points looked at are the ones where nested and overlapping objects are deepest: the
//! camera, each transparent sphere's centre (inside every sphere that contains the sphere),
//! the middle of the overlap of each two overlapping spheres along the line through their
//! centres, and a point just inside each transparent plane's half-space. A point inside more
//! objects than these (nine spheres round a circle, all holding its centre and none of those
//! points) is not looked for; a ray that gets there is counted in `--stats`'
//! `forgotten_media` (`tests/command_line.rs`).

use glam::{DVec3, Vec3};

use crate::geometry::Shape;
use crate::medium::MAX_NESTING;
use crate::object::ObjectId;
use crate::scene::Scene;

/// The transparent objects (a solid dielectric: a medium inside) that contain `point`, in the
/// scene's order.
pub fn containing(scene: &Scene, point: Vec3) -> Vec<ObjectId> {
    let mut inside = Vec::new();
    scene.each_object(|object, shape| {
        if is_transparent(scene, shape) && shape.contains(point) {
            inside.push(object);
        }
    });
    inside
}

fn is_transparent(scene: &Scene, shape: Shape<'_>) -> bool {
    scene.material(shape.material()).solid_medium().is_some()
}

/// A point inside more than [`MAX_NESTING`] transparent objects, and those objects; `None`
/// when every point looked at is inside at most that many.
pub fn too_deep(scene: &Scene) -> Option<(Vec3, Vec<ObjectId>)> {
    let planes: Vec<usize> = (0..scene.planes.len())
        .filter(|&i| is_transparent(scene, Shape::Plane(&scene.planes[i])))
        .collect();
    // A point inside more than MAX_NESTING objects is inside that many spheres, every one of
    // them overlapping all the others: only spheres that overlap enough others can hold it.
    // (Only the time this saves shows: a centre or an overlap's middle left out here is inside
    // the sphere or the two it belongs to, so it could not be inside enough objects anyway.)
    let enough = MAX_NESTING.saturating_sub(planes.len());
    let spheres: Vec<usize> = (0..scene.spheres.len())
        .filter(|&i| is_transparent(scene, Shape::Sphere(&scene.spheres[i])))
        .collect();
    let overlapping = overlapping_pairs(scene, &spheres);
    let mut neighbours = vec![0usize; scene.spheres.len()];
    for &(a, b) in &overlapping {
        neighbours[a] += 1;
        neighbours[b] += 1;
    }
    let deep = |point: DVec3| {
        let point = point.as_vec3();
        let inside = containing(scene, point);
        (inside.len() > MAX_NESTING).then_some((point, inside))
    };
    let sphere_centres = spheres
        .iter()
        .filter(|&&i| neighbours[i] >= enough)
        .map(|&i| scene.spheres[i].center.as_dvec3());
    let overlaps = overlapping
        .iter()
        .filter(|&&(a, b)| neighbours[a] >= enough && neighbours[b] >= enough)
        .filter_map(|&(a, b)| middle_of_overlap(scene, a, b));
    let inside_planes = planes.iter().map(|&i| {
        let plane = &scene.planes[i];
        let point = plane.point.as_dvec3();
        point - plane.normal.as_dvec3() * point.abs().max_element().max(1.0) * 1e-3
    });
    sphere_centres
        .chain(overlaps)
        .chain(inside_planes)
        .find_map(deep)
}

/// The pairs of transparent spheres (indices into the scene's spheres) whose insides overlap,
/// found by sweeping along x, so that spheres far apart cost nothing.
fn overlapping_pairs(scene: &Scene, spheres: &[usize]) -> Vec<(usize, usize)> {
    let reach = |i: usize| {
        let sphere = &scene.spheres[i];
        let (x, r) = (f64::from(sphere.center.x), f64::from(sphere.radius));
        (x - r, x + r)
    };
    let mut by_start = spheres.to_vec();
    by_start.sort_by(|&a, &b| reach(a).0.total_cmp(&reach(b).0));
    let mut pairs = Vec::new();
    for (k, &a) in by_start.iter().enumerate() {
        let end = reach(a).1;
        for &b in by_start[k + 1..].iter().take_while(|&&b| reach(b).0 < end) {
            let (sa, sb) = (&scene.spheres[a], &scene.spheres[b]);
            let apart = (sa.center.as_dvec3() - sb.center.as_dvec3()).length();
            if apart < f64::from(sa.radius) + f64::from(sb.radius) {
                pairs.push((a.min(b), a.max(b)));
            }
        }
    }
    pairs
}

/// The middle of where spheres `a` and `b` overlap on the line through their centres (`None`
/// for concentric spheres, whose centre is looked at already).
fn middle_of_overlap(scene: &Scene, a: usize, b: usize) -> Option<DVec3> {
    let (sa, sb) = (&scene.spheres[a], &scene.spheres[b]);
    let (ca, cb) = (sa.center.as_dvec3(), sb.center.as_dvec3());
    let (ra, rb) = (f64::from(sa.radius), f64::from(sb.radius));
    let apart = (cb - ca).length();
    if apart == 0.0 || !apart.is_finite() {
        return None;
    }
    let along = (cb - ca) / apart;
    // On the line from a's centre: a covers [-ra, ra], b covers [apart - rb, apart + rb].
    let from = (-ra).max(apart - rb);
    let to = ra.min(apart + rb);
    Some(ca + along * ((from + to) / 2.0))
}

/// A point as the renderer holds it (`f32`, each number as short as it reads back).
pub fn place(point: Vec3) -> String {
    format!("[{}, {}, {}]", point.x, point.y, point.z)
}

/// The objects `inside` as a scene file numbers them: "spheres #1, #2 and #9, plane #1", the
/// first few of many and how many more.
pub fn named(inside: &[ObjectId]) -> String {
    const SHOWN: usize = 12;
    let numbers = |plane: bool| -> Vec<u32> {
        inside
            .iter()
            .filter_map(|object| match (object, plane) {
                (ObjectId::Sphere(i), false) | (ObjectId::Plane(i), true) => Some(i + 1),
                _ => None,
            })
            .collect()
    };
    let mut parts = Vec::new();
    for (plane, one, many) in [(false, "sphere", "spheres"), (true, "plane", "planes")] {
        let numbers = numbers(plane);
        if numbers.is_empty() {
            continue;
        }
        let word = if numbers.len() == 1 { one } else { many };
        let shown: Vec<String> = numbers
            .iter()
            .take(SHOWN)
            .map(|n| format!("#{n}"))
            .collect();
        let rest = numbers.len().saturating_sub(SHOWN);
        let more = if rest > 0 {
            format!(" and {rest} more")
        } else {
            String::new()
        };
        parts.push(format!("{word} {}{more}", shown.join(", ")));
    }
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn balls(balls: &[([f32; 3], f32)]) -> Scene {
        let mut text = String::from(
            "[camera]\nposition = [0, 0, 100]\nlook_at = [0, 0, 0]\nvfov = 40\n\
             [materials.glass]\nkind = \"dielectric\"\nior = 1.5\n",
        );
        for (c, r) in balls {
            text += &format!(
                "[[sphere]]\ncenter = [{}, {}, {}]\nradius = {r}\nmaterial = \"glass\"\n",
                c[0], c[1], c[2]
            );
        }
        // Loaded without the check, to test it.
        crate::scene_file::unchecked_scene(&text)
    }

    /// Pairs overlap when their centres are closer than their radii added, not when they only
    /// touch or lie apart along x or along y; the sweep finds a pair whatever the order listed.
    #[test]
    fn overlapping_pairs_are_those_closer_than_their_radii() {
        let scene = balls(&[
            ([0.0, 0.0, 0.0], 1.0),
            ([1.5, 0.0, 0.0], 1.0),  // overlaps 0
            ([3.5, 0.0, 0.0], 1.0),  // touches 1 only: no pair
            ([0.0, 1.9, 0.0], 1.0),  // overlaps 0 (along y), not 1 (2.42 apart)
            ([-3.0, 0.0, 0.0], 1.0), // apart from all
            ([1.5, 0.0, 1.0], 0.1),  // inside 1
        ]);
        let mut pairs = overlapping_pairs(&scene, &[0, 1, 2, 3, 4, 5]);
        pairs.sort();
        assert_eq!(pairs, [(0, 1), (0, 3), (1, 5)]);
        let mut reversed = overlapping_pairs(&scene, &[5, 4, 3, 2, 1, 0]);
        reversed.sort();
        assert_eq!(reversed, pairs);
        assert_eq!(overlapping_pairs(&scene, &[2, 4]), []);
    }

    /// The middle of an overlap lies on the line between the centres, half-way across the part
    /// both cover; concentric spheres have none.
    #[test]
    fn the_middle_of_an_overlap_is_half_way_across_it() {
        let scene = balls(&[
            ([1.0, 2.0, 3.0], 2.0),
            ([1.0, 5.0, 3.0], 2.0), // covers y 3 to 7; the first y 0 to 4: middle 3.5
            ([1.0, 2.0, 3.0], 0.5), // concentric with the first
            ([2.0, 2.0, 3.0], 0.5), // inside the first: covers x 1.5 to 2.5
        ]);
        let middle = |a, b| middle_of_overlap(&scene, a, b);
        assert_eq!(middle(0, 1), Some(DVec3::new(1.0, 3.5, 3.0)));
        assert_eq!(middle(1, 0), Some(DVec3::new(1.0, 3.5, 3.0)));
        assert_eq!(middle(0, 2), None);
        assert_eq!(middle(0, 3), Some(DVec3::new(2.0, 2.0, 3.0)));
    }

    #[test]
    fn nested_balls_are_deepest_at_the_innermost_centre() {
        let nine: Vec<_> = (0..9)
            .map(|i| ([0.1 * i as f32, 0.0, 0.0], 10.0 - i as f32))
            .collect();
        let (point, inside) = too_deep(&balls(&nine)).expect("nine deep");
        assert_eq!(inside.len(), 9);
        assert!(containing(&balls(&nine), point).len() == 9);
        assert!(too_deep(&balls(&nine[..8])).is_none(), "eight is allowed");
    }

    #[test]
    fn overlapping_balls_are_found_where_their_overlap_is_deepest() {
        // Nine balls along x, each centre outside the others, all overlapping round x = 0.
        let nine: Vec<_> = (0..9)
            .map(|i| {
                (
                    [
                        if i % 2 == 0 { 1.0 } else { -1.0 } * (1.0 + i as f32 * 0.01),
                        0.0,
                        0.0,
                    ],
                    1.5,
                )
            })
            .collect();
        assert!(too_deep(&balls(&nine)).is_some());
        // Touching is not overlapping: nine balls in a row, each touching the next.
        let row: Vec<_> = (0..9).map(|i| ([2.0 * i as f32, 0.0, 0.0], 1.0)).collect();
        assert!(too_deep(&balls(&row)).is_none());
    }

    #[test]
    fn concentric_balls_are_found_at_their_centre() {
        // No two centres apart: no overlap has a middle on a line between them.
        let nine: Vec<_> = (0..9).map(|i| ([0.0, 0.0, 0.0], 10.0 - i as f32)).collect();
        let (point, inside) = too_deep(&balls(&nine)).expect("nine deep");
        assert_eq!((point, inside.len()), (Vec3::ZERO, 9));
    }

    /// A plane of glass (its inside below y = 0) and small balls centred just above it: no
    /// ball's centre is inside the plane, and only the point just inside the plane's own point
    /// (1e-3 below it) is inside every ball too.
    #[test]
    fn a_plane_counts_where_it_is_entered() {
        let scene = |count: usize| {
            let mut text = String::from(
                "[camera]\nposition = [0, 5, 100]\nlook_at = [0, 0, 0]\nvfov = 40\n\
                 [materials.glass]\nkind = \"dielectric\"\nior = 1.5\n\
                 [[plane]]\npoint = [0, 0, 0]\nnormal = [0, 1, 0]\nmaterial = \"glass\"\n",
            );
            for i in 0..count {
                text += &format!(
                    "[[sphere]]\ncenter = [0, 0.005, 0]\nradius = {}\nmaterial = \"glass\"\n",
                    0.0065 + 0.001 * i as f64
                );
            }
            crate::scene_file::unchecked_scene(&text)
        };
        let (point, inside) = too_deep(&scene(8)).expect("eight balls and the plane");
        assert_eq!(inside.len(), 9);
        assert!(
            (point - Vec3::new(0.0, -1e-3, 0.0)).length() < 1e-9,
            "{point}"
        );
        assert!(too_deep(&scene(7)).is_none(), "eight objects are allowed");
    }

    /// Far from the origin the step inside a plane grows with its coordinates: 1e-3 of 1e6
    /// is 1000, where a fixed 1e-3 would round back onto the plane in `f32` and be inside none.
    #[test]
    fn the_point_inside_a_far_plane_is_inside_it_in_f32() {
        let mut text = String::from(
            "[camera]\nposition = [0, 0, 100]\nlook_at = [0, 0, 0]\nvfov = 40\n\
             [materials.glass]\nkind = \"dielectric\"\nior = 1.5\n",
        );
        for k in 0..9 {
            text += &format!(
                "[[plane]]\npoint = [0, {}, 0]\nnormal = [0, 1, 0]\nmaterial = \"glass\"\n",
                1.0e6 + k as f64
            );
        }
        let (point, inside) = too_deep(&crate::scene_file::unchecked_scene(&text)).expect("9");
        assert_eq!((point.y, inside.len()), (999_000.0, 9));
    }

    #[test]
    fn objects_are_named_as_the_file_numbers_them() {
        let inside = [ObjectId::Sphere(0), ObjectId::Sphere(8), ObjectId::Plane(1)];
        assert_eq!(named(&inside), "spheres #1, #9, plane #2");
        let many: Vec<_> = (0..20).map(ObjectId::Sphere).collect();
        assert!(named(&many).ends_with("#12 and 8 more"), "{}", named(&many));
        assert_eq!(named(&[ObjectId::Sphere(3)]), "sphere #4");
    }
}
