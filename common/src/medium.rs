//! Which media a ray is inside, so that every surface it meets knows `n1` (where the ray is)
//! and `n2` (where it goes).
//!
//! A ray carries the transparent objects it is inside, in the order it entered them. The
//! medium it travels through is the last one entered that it has not left; outside every
//! object it is vacuum (index 1). Nested objects (a glass ball in a water ball, an air bubble
//! in water) come out right: the innermost is always the last entered. Objects that overlap
//! without nesting follow the same rule: in the overlap, the ray is in whichever it entered
//! last, so the two may disagree about the shared region depending on the ray's path; model
//! such a scene with one object cut out of the other instead.

use crate::object::ObjectId;

/// How deeply transparent objects may nest. A ray that would enter a ninth forgets the
/// outermost one it is in (documented, never reached by the workbook's scenes).
pub const MAX_NESTING: usize = 8;

/// The index of refraction outside every object.
pub const VACUUM_IOR: f32 = 1.0;

/// The transparent objects a ray is inside, innermost (last entered) last.
#[derive(Clone, Copy, Debug)]
pub struct Media {
    inside: [(ObjectId, f32); MAX_NESTING],
    len: u8,
}

/// Equal when inside the same objects in the same order (what lies beyond them in the array is
/// left over from objects already left).
impl PartialEq for Media {
    fn eq(&self, other: &Media) -> bool {
        self.objects().eq(other.objects())
    }
}

impl Default for Media {
    fn default() -> Self {
        Media::VACUUM
    }
}

impl Media {
    /// Inside nothing.
    pub const VACUUM: Media = Media {
        inside: [(ObjectId::Plane(u32::MAX), VACUUM_IOR); MAX_NESTING],
        len: 0,
    };

    /// The index of refraction where the ray is: that of the innermost object, or vacuum's.
    pub fn ior(&self) -> f32 {
        match self.len {
            0 => VACUUM_IOR,
            n => self.inside[n as usize - 1].1,
        }
    }

    /// The objects the ray is inside, outermost first.
    pub fn objects(&self) -> impl Iterator<Item = (ObjectId, f32)> + '_ {
        self.inside[..self.len as usize].iter().copied()
    }

    pub fn is_inside(&self, object: ObjectId) -> bool {
        self.objects().any(|(inside, _)| inside == object)
    }

    /// The media after crossing the surface of `object` (of index `ior`): leaving it when the
    /// ray is inside it, entering it otherwise.
    pub fn crossing(&self, object: ObjectId, ior: f32) -> Media {
        if self.is_inside(object) {
            self.leaving(object)
        } else {
            self.entering(object, ior)
        }
    }

    /// The media after entering `object`.
    pub fn entering(&self, object: ObjectId, ior: f32) -> Media {
        let mut media = *self;
        if media.len as usize == MAX_NESTING {
            media.inside.copy_within(1.., 0);
            media.len -= 1;
        }
        media.inside[media.len as usize] = (object, ior);
        media.len += 1;
        media
    }

    /// The media after leaving `object`, wherever it is in the order of entry (overlapping
    /// objects need not be left in the reverse order they were entered).
    pub fn leaving(&self, object: ObjectId) -> Media {
        let mut media = *self;
        let len = media.len as usize;
        if let Some(i) = media.inside[..len].iter().position(|(o, _)| *o == object) {
            media.inside.copy_within(i + 1..len, i);
            media.len -= 1;
        }
        media
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WATER: ObjectId = ObjectId::Sphere(0);
    const GLASS: ObjectId = ObjectId::Sphere(1);
    const POOL: ObjectId = ObjectId::Plane(0);

    #[test]
    fn vacuum_until_something_is_entered() {
        assert_eq!(Media::VACUUM.ior(), 1.0);
        assert_eq!(Media::default(), Media::VACUUM);
        assert_eq!(Media::VACUUM.objects().count(), 0);
        assert!(!Media::VACUUM.is_inside(WATER));
    }

    #[test]
    fn media_are_equal_when_inside_the_same_objects_in_the_same_order() {
        let water = Media::VACUUM.entering(WATER, 1.333);
        assert_ne!(water, Media::VACUUM);
        assert_ne!(
            water,
            Media::VACUUM.entering(GLASS, 1.333),
            "another object"
        );
        let both = water.entering(GLASS, 1.52);
        assert_ne!(
            both,
            Media::VACUUM.entering(GLASS, 1.52).entering(WATER, 1.333)
        );
        // What is left over in the array from an object already left does not count.
        assert_eq!(both.leaving(GLASS), water);
    }

    #[test]
    fn nested_objects_give_the_innermost_index() {
        let in_water = Media::VACUUM.crossing(WATER, 1.333);
        assert_eq!(in_water.ior(), 1.333);
        let in_glass = in_water.crossing(GLASS, 1.52);
        assert_eq!(in_glass.ior(), 1.52);
        assert!(in_glass.is_inside(WATER) && in_glass.is_inside(GLASS));
        // Out of the glass ball: back in water, not in vacuum.
        let out_of_glass = in_glass.crossing(GLASS, 1.52);
        assert_eq!(out_of_glass, in_water);
        assert_eq!(out_of_glass.crossing(WATER, 1.333), Media::VACUUM);
    }

    #[test]
    fn overlapping_objects_can_be_left_in_any_order() {
        let both = Media::VACUUM.entering(POOL, 1.333).entering(GLASS, 1.52);
        let left_pool_first = both.leaving(POOL);
        assert_eq!(left_pool_first.ior(), 1.52);
        assert!(!left_pool_first.is_inside(POOL));
        assert_eq!(left_pool_first.leaving(GLASS), Media::VACUUM);
        assert_eq!(
            Media::VACUUM.leaving(GLASS),
            Media::VACUUM,
            "not inside: no change"
        );
    }

    #[test]
    fn too_deep_a_nesting_forgets_the_outermost() {
        let mut media = Media::VACUUM;
        for i in 0..MAX_NESTING as u32 + 1 {
            media = media.entering(ObjectId::Sphere(i), 1.0 + i as f32 / 10.0);
        }
        assert_eq!(media.objects().count(), MAX_NESTING);
        assert!(!media.is_inside(ObjectId::Sphere(0)));
        assert!(media.is_inside(ObjectId::Sphere(MAX_NESTING as u32)));
        assert_eq!(media.ior(), 1.8);
    }
}
