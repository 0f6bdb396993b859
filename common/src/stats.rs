//! Counts of the rays a render casts, by kind and by depth, and of self-intersections.

use glam::Vec3;
use serde::ser::{Serialize, Serializer};

use crate::ray::{Ray, RayKind};
pub use crate::watch::NotCast;

/// How many depths [`RayStats`] tells apart: rays at depth `DEPTHS - 1` or deeper are counted
/// together in the last entry. Enough for every depth limit the lessons use.
pub const DEPTHS: usize = 64;

/// Counts of rays cast, by kind and by depth, and of self-intersections found.
///
/// Depth is [`Ray::depth`]: 0 for camera rays, and one more than the ray whose hit spawned it
/// for every other ray. A shadow ray therefore counts at the same depth as a reflected ray
/// leaving the same hit: a shadow ray towards a light from a surface that a camera ray found
/// is at depth 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RayStats {
    pub camera: u64,
    pub reflection: u64,
    pub refraction: u64,
    pub shadow: u64,
    /// `by_depth[d]`: rays of every kind cast at depth `d` (the last entry: that deep or more).
    pub by_depth: [u64; DEPTHS],
    /// Rays that found again, by rounding error, the surface they were leaving
    /// ([`crate::scene::Scene::is_self_hit`]).
    pub self_hits: u64,
    /// Rays that met a surface between two media beyond the critical angle, where no refracted
    /// ray exists (lesson 03 ends them; lesson 04 reflects them).
    pub total_internal_reflections: u64,
    /// Rays a bounce would have spawned past a depth limit (lesson 06), so never cast.
    pub out_of_depth: u64,
    /// Rays a bounce would have spawned carrying less than the minimum weight of a branch
    /// (lesson 06's `--min-weight`), so never cast.
    pub below_min_weight: u64,
    /// Rays a bounce would have spawned with a factor of exactly 0 (R = 0 where both sides of
    /// a surface have the same index, T = 0, a black tint: lessons 05 and 06), which could add
    /// nothing to the picture, so never cast. A ray past a depth limit or below the minimum
    /// weight is counted there instead.
    pub zero_weight: u64,
    /// Rays cast inside more than [`crate::medium::MAX_NESTING`] media at once, which have
    /// forgotten the outermost ([`crate::medium::Media::forgot_one`]): the scene nests or
    /// overlaps more media than the loader's check could see.
    pub forgotten_media: u64,
    /// The most rays these counts may take: past it, [`RayStats::count`] refuses every ray and
    /// the scene answers as if nothing were there, so that any tree ends at once. A cost
    /// estimate's budget ([`crate::render::Renderer::estimate`]); `u64::MAX` in a render.
    pub ray_limit: u64,
    /// True while `--explain` watches the rays of one pixel ([`crate::explain`]): each query
    /// of the scene is then told to [`crate::watch`]. [`RayStats::count`] then refuses every
    /// ray, and the scene, finding it refused while watched, counts and casts it by way of
    /// the watch. (So a render, which watches nothing, tests for it nowhere.)
    pub observed: bool,
}

impl Default for RayStats {
    fn default() -> Self {
        RayStats {
            camera: 0,
            reflection: 0,
            refraction: 0,
            shadow: 0,
            by_depth: [0; DEPTHS],
            self_hits: 0,
            total_internal_reflections: 0,
            out_of_depth: 0,
            below_min_weight: 0,
            zero_weight: 0,
            forgotten_media: 0,
            ray_limit: u64::MAX,
            observed: false,
        }
    }
}

impl RayStats {
    /// Counts for a trace that `--explain` watches ([`RayStats::observed`]).
    pub fn watched() -> RayStats {
        RayStats {
            observed: true,
            // Off the hot path's one compare; never reached.
            ray_limit: u64::MAX - 1,
            ..RayStats::default()
        }
    }

    /// Counts one ray cast, by its kind and depth; false, counting nothing, once
    /// [`RayStats::ray_limit`] rays are counted: the ray is then not to be cast.
    pub fn count(&mut self, ray: &Ray) -> bool {
        // A render has no limit and is not watched: one compare on the hot path.
        if self.ray_limit != u64::MAX && (self.observed || self.total() >= self.ray_limit) {
            return false;
        }
        *self.of_kind_mut(ray.kind) += 1;
        self.by_depth[(ray.depth as usize).min(DEPTHS - 1)] += 1;
        true
    }

    /// Counts `ray`, which a bounce would have spawned, as not cast, and why
    /// ([`RayStats::out_of_depth`], [`RayStats::below_min_weight`],
    /// [`RayStats::zero_weight`]), and hands back `light`,
    /// what the lesson has it bring back instead. (Handed through here so that `--explain`
    /// can weigh that light as it weighs a traced ray's: [`crate::explain`].)
    pub fn not_cast(&mut self, ray: &Ray, why: NotCast, light: Vec3) -> Vec3 {
        match why {
            NotCast::OutOfDepth => self.out_of_depth += 1,
            NotCast::BelowMinWeight => self.below_min_weight += 1,
            NotCast::ZeroWeight => self.zero_weight += 1,
        }
        if self.observed {
            return crate::watch::watch_not_cast(ray, why, light, self.total_internal_reflections);
        }
        light
    }

    /// Rays cast of `kind`.
    pub fn of_kind(&self, kind: RayKind) -> u64 {
        match kind {
            RayKind::Camera => self.camera,
            RayKind::Reflection => self.reflection,
            RayKind::Refraction => self.refraction,
            RayKind::Shadow => self.shadow,
        }
    }

    fn of_kind_mut(&mut self, kind: RayKind) -> &mut u64 {
        match kind {
            RayKind::Camera => &mut self.camera,
            RayKind::Reflection => &mut self.reflection,
            RayKind::Refraction => &mut self.refraction,
            RayKind::Shadow => &mut self.shadow,
        }
    }

    /// Every ray cast, of any kind.
    pub fn total(&self) -> u64 {
        RayKind::ALL.iter().map(|&kind| self.of_kind(kind)).sum()
    }

    /// Rays by depth, up to the deepest depth at which any ray was cast (empty if none was).
    pub fn depths(&self) -> &[u64] {
        let deepest = self.by_depth.iter().rposition(|&n| n > 0);
        &self.by_depth[..deepest.map_or(0, |d| d + 1)]
    }

    /// Adds `other`'s counts to these (the counts of two parts of one render).
    pub fn merge(mut self, other: RayStats) -> RayStats {
        for kind in RayKind::ALL {
            *self.of_kind_mut(kind) += other.of_kind(kind);
        }
        for (mine, theirs) in self.by_depth.iter_mut().zip(other.by_depth) {
            *mine += theirs;
        }
        self.self_hits += other.self_hits;
        self.total_internal_reflections += other.total_internal_reflections;
        self.out_of_depth += other.out_of_depth;
        self.below_min_weight += other.below_min_weight;
        self.zero_weight += other.zero_weight;
        self.forgotten_media += other.forgotten_media;
        self.ray_limit = self.ray_limit.min(other.ray_limit);
        self.observed |= other.observed;
        self
    }
}

/// The `rays` object of `--stats`: one count per kind, by the kind's name, and `total`.
impl Serialize for RayStats {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        // `collect_map` takes the entry count from the iterator, so no count is written twice.
        let by_kind = RayKind::ALL
            .iter()
            .map(|&kind| (kind.name(), self.of_kind(kind)));
        serializer.collect_map(by_kind.chain(std::iter::once(("total", self.total()))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ray(kind: RayKind, depth: u32) -> Ray {
        Ray {
            kind,
            depth,
            ..Ray::camera(Vec3::ZERO, Vec3::Z)
        }
    }

    #[test]
    fn counts_by_kind_and_by_depth() {
        let mut stats = RayStats::default();
        stats.count(&ray(RayKind::Camera, 0));
        stats.count(&ray(RayKind::Shadow, 1));
        stats.count(&ray(RayKind::Shadow, 1));
        stats.count(&ray(RayKind::Reflection, 1));
        stats.count(&ray(RayKind::Refraction, 3));
        assert_eq!(
            (
                stats.camera,
                stats.reflection,
                stats.refraction,
                stats.shadow
            ),
            (1, 1, 1, 2)
        );
        assert_eq!(stats.total(), 5);
        assert_eq!(stats.depths(), [1, 3, 0, 1]);
        assert_eq!(RayStats::default().depths(), [] as [u64; 0]);
    }

    #[test]
    fn very_deep_rays_share_the_last_depth() {
        let mut stats = RayStats::default();
        stats.count(&ray(RayKind::Reflection, DEPTHS as u32 - 1));
        stats.count(&ray(RayKind::Reflection, 10_000));
        assert_eq!(stats.by_depth[DEPTHS - 1], 2);
        assert_eq!(stats.depths().len(), DEPTHS);
    }

    #[test]
    fn merge_adds_every_count() {
        let mut a = RayStats::default();
        a.count(&ray(RayKind::Camera, 0));
        a.count(&ray(RayKind::Shadow, 1));
        a.self_hits = 2;
        a.total_internal_reflections = 1;
        a.out_of_depth = 10;
        a.below_min_weight = 100;
        a.zero_weight = 1000;
        let mut b = RayStats::default();
        b.count(&ray(RayKind::Reflection, 1));
        b.count(&ray(RayKind::Refraction, 2));
        b.count(&ray(RayKind::Shadow, 2));
        b.self_hits = 5;
        b.total_internal_reflections = 3;
        b.out_of_depth = 20;
        b.below_min_weight = 200;
        b.zero_weight = 2000;
        let sum = a.merge(b);
        assert_eq!(
            (sum.camera, sum.reflection, sum.refraction, sum.shadow),
            (1, 1, 1, 2)
        );
        assert_eq!(sum.depths(), [1, 2, 2]);
        assert_eq!(sum.self_hits, 7);
        assert_eq!(sum.total_internal_reflections, 4);
        assert_eq!(
            (sum.out_of_depth, sum.below_min_weight, sum.zero_weight),
            (30, 300, 3000)
        );
    }

    #[test]
    fn merged_counts_are_watched_if_either_part_was() {
        let watched = || RayStats::watched();
        assert!(watched().merge(RayStats::default()).observed);
        assert!(RayStats::default().merge(watched()).observed);
        assert!(!RayStats::default().merge(RayStats::default()).observed);
        assert_eq!(
            watched().merge(RayStats::default()).ray_limit,
            watched().ray_limit,
            "the tighter limit"
        );
    }

    #[test]
    fn serialises_as_counts_by_kind_name_and_total() {
        let mut stats = RayStats::default();
        stats.count(&ray(RayKind::Camera, 0));
        stats.count(&ray(RayKind::Shadow, 1));
        let json = serde_json::to_string(&stats).unwrap();
        assert_eq!(
            json,
            r#"{"camera":1,"reflection":0,"refraction":0,"shadow":1,"total":2}"#
        );
    }
}
