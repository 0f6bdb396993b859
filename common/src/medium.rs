//! Which media a ray is inside, so that every surface it meets knows `n1` (where the ray is)
//! and `n2` (where it goes).
//!
//! A ray carries the transparent objects it is inside, in the order it entered them. Outside
//! every object it is in vacuum (index 1). Inside some, it travels through the medium of the
//! one with the highest **priority**, and of those the last entered: nested dielectrics by
//! priority (Schmidt and Budge, "Simple Nested Dielectrics in Ray Traced Images", 2002; the
//! `priority` of production renderers).
//!
//! - Nested objects (a glass ball in a water ball, an air bubble in water) need no priority:
//!   the innermost is always the last entered.
//! - Overlapping objects do: a glass ball floating half in water overlaps the water. Give the
//!   ball the higher priority and the overlap is glass: the water's surface inside the ball is
//!   no interface at all (the medium does not change there, so the ray goes straight on), and
//!   where the ball's surface is under water the interface is glass against water. Without
//!   priorities the ray is in whichever it entered last, and the water's surface inside the
//!   ball becomes a surface that is not there.
//!
//! Every boundary a ray crosses is recorded, interface or not, so that the ray knows what it
//! is in when it leaves the object that outranked the others.

use crate::object::ObjectId;

/// How deeply transparent objects may nest. A scene where a point is inside more is refused at
/// load where the loader can see it (`scene_file::nesting`, documented in `scenes/README.md`);
/// a ray that enters a ninth elsewhere forgets the outermost one it is in.
pub const MAX_NESTING: usize = 8;

/// The index of refraction outside every object.
pub const VACUUM_IOR: f32 = 1.0;

/// What a transparent object is filled with: its index of refraction, and its priority where
/// it overlaps another (higher wins; 0 unless a scene says otherwise).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Medium {
    pub ior: f32,
    pub priority: i16,
}

impl Medium {
    /// A medium of index `ior` and priority 0.
    pub const fn of_index(ior: f32) -> Medium {
        Medium { ior, priority: 0 }
    }
}

/// The transparent objects a ray is inside, in the order it entered them (last entered last).
#[derive(Clone, Copy, Debug)]
pub struct Media {
    inside: [Entry; MAX_NESTING],
    len: u8,
    /// True once an object was entered with [`MAX_NESTING`] already held, and the outermost
    /// forgotten: each ray that carries such media is counted ([`Media::forgot_one`]). (In
    /// the struct's padding: a `Media` is no larger for it.)
    forgot: bool,
}

/// One object a ray is inside, packed into 12 bytes: every ray carries eight of them.
#[derive(Clone, Copy, Debug)]
struct Entry {
    /// The [`ObjectId`]: its index times two, plus one for a plane.
    object: u32,
    ior: f32,
    priority: i16,
}

impl Entry {
    const fn new(object: ObjectId, medium: Medium) -> Entry {
        let object = match object {
            ObjectId::Sphere(i) => i << 1,
            ObjectId::Plane(i) => (i << 1) | 1,
        };
        Entry {
            object,
            ior: medium.ior,
            priority: medium.priority,
        }
    }

    fn object(self) -> ObjectId {
        match self.object & 1 {
            0 => ObjectId::Sphere(self.object >> 1),
            _ => ObjectId::Plane(self.object >> 1),
        }
    }

    fn medium(self) -> Medium {
        Medium {
            ior: self.ior,
            priority: self.priority,
        }
    }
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
        inside: [Entry::new(ObjectId::Plane(0), Medium::of_index(VACUUM_IOR)); MAX_NESTING],
        len: 0,
        forgot: false,
    };

    /// True when these media have forgotten one: the ray entered a ninth object while inside
    /// [`MAX_NESTING`], in a place the scene loader's check could not see
    /// (`scene_file::nesting`). `--stats` counts the rays cast so (`forgotten_media`).
    pub fn forgot_one(&self) -> bool {
        self.forgot
    }

    /// True when inside no object. (A shortcut: [`Media::is_interface`] says the same of every
    /// boundary met from vacuum, so a caller that skipped it would get the same answers.)
    pub fn is_vacuum(&self) -> bool {
        self.len == 0
    }

    /// The object whose medium the ray travels through: of the objects it is inside, the one
    /// of the highest priority, and of those the last entered; `None` in vacuum.
    pub fn current(&self) -> Option<(ObjectId, Medium)> {
        let mut current: Option<(ObjectId, Medium)> = None;
        for (object, medium) in self.objects() {
            // `>=`: of equal priorities, the later entered wins.
            if current.is_none_or(|(_, best)| medium.priority >= best.priority) {
                current = Some((object, medium));
            }
        }
        current
    }

    /// The index of refraction where the ray is: that of the [`Media::current`] object, or
    /// vacuum's.
    pub fn ior(&self) -> f32 {
        self.current().map_or(VACUUM_IOR, |(_, medium)| medium.ior)
    }

    /// True when crossing the surface of `object` (filled with `medium`) changes the medium
    /// the ray travels through: an interface, where light reflects and refracts. False for
    /// the boundary of an object inside one of higher priority, which a ray goes straight
    /// through. (The same as asking whether [`Media::crossing`] changes
    /// [`Media::current`], without building the new media.)
    pub fn is_interface(&self, object: ObjectId, medium: Medium) -> bool {
        match self.current() {
            None => true, // in vacuum, entering anything changes the medium
            Some((current, _)) if current == object => true, // leaving the medium it is in
            Some(_) if self.is_inside(object) => false, // leaving one that was outranked
            // Entering: of equal priorities the last entered wins.
            Some((_, best)) => medium.priority >= best.priority,
        }
    }

    /// The objects the ray is inside, in the order it entered them.
    pub fn objects(&self) -> impl Iterator<Item = (ObjectId, Medium)> + '_ {
        let inside = self.inside[..self.len as usize].iter();
        inside.map(|entry| (entry.object(), entry.medium()))
    }

    pub fn is_inside(&self, object: ObjectId) -> bool {
        self.objects().any(|(inside, _)| inside == object)
    }

    /// The media after crossing the surface of `object` (filled with `medium`): leaving it
    /// when the ray is inside it, entering it otherwise.
    pub fn crossing(&self, object: ObjectId, medium: Medium) -> Media {
        if self.is_inside(object) {
            self.leaving(object)
        } else {
            self.entering(object, medium)
        }
    }

    /// The media after entering `object`.
    pub fn entering(&self, object: ObjectId, medium: Medium) -> Media {
        let mut media = *self;
        if media.len as usize == MAX_NESTING {
            media.inside.copy_within(1.., 0);
            media.len -= 1;
            media.forgot = true;
        }
        media.inside[media.len as usize] = Entry::new(object, medium);
        media.len += 1;
        media
    }

    /// The media after leaving `object`, wherever it is in the order of entry (overlapping
    /// objects need not be left in the reverse order they were entered).
    pub fn leaving(&self, object: ObjectId) -> Media {
        let mut media = *self;
        let len = media.len as usize;
        if let Some(i) = media.inside[..len]
            .iter()
            .position(|e| e.object() == object)
        {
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
        let water = Media::VACUUM.entering(WATER, Medium::of_index(1.333));
        assert_ne!(water, Media::VACUUM);
        assert_ne!(
            water,
            Media::VACUUM.entering(GLASS, Medium::of_index(1.333)),
            "another object"
        );
        let both = water.entering(GLASS, Medium::of_index(1.52));
        assert_ne!(
            both,
            Media::VACUUM
                .entering(GLASS, Medium::of_index(1.52))
                .entering(WATER, Medium::of_index(1.333))
        );
        // What is left over in the array from an object already left does not count.
        assert_eq!(both.leaving(GLASS), water);
    }

    #[test]
    fn nested_objects_give_the_innermost_index() {
        let in_water = Media::VACUUM.crossing(WATER, Medium::of_index(1.333));
        assert_eq!(in_water.ior(), 1.333);
        let in_glass = in_water.crossing(GLASS, Medium::of_index(1.52));
        assert_eq!(in_glass.ior(), 1.52);
        assert!(in_glass.is_inside(WATER) && in_glass.is_inside(GLASS));
        // Out of the glass ball: back in water, not in vacuum.
        let out_of_glass = in_glass.crossing(GLASS, Medium::of_index(1.52));
        assert_eq!(out_of_glass, in_water);
        assert_eq!(
            out_of_glass.crossing(WATER, Medium::of_index(1.333)),
            Media::VACUUM
        );
    }

    #[test]
    fn overlapping_objects_can_be_left_in_any_order() {
        let both = Media::VACUUM
            .entering(POOL, Medium::of_index(1.333))
            .entering(GLASS, Medium::of_index(1.52));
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
            media = media.entering(ObjectId::Sphere(i), Medium::of_index(1.0 + i as f32 / 10.0));
        }
        assert_eq!(media.objects().count(), MAX_NESTING);
        assert!(media.forgot_one(), "and says so");
        // Leaving the innermost does not bring the outermost back: still wrong, still said.
        assert!(media.leaving(ObjectId::Sphere(8)).forgot_one());
        let eight = (0..MAX_NESTING as u32).fold(Media::VACUUM, |media, i| {
            media.entering(ObjectId::Sphere(i), Medium::of_index(1.5))
        });
        assert!(!eight.forgot_one(), "eight deep forgets nothing");
        assert!(!Media::VACUUM.forgot_one());
        assert_eq!(std::mem::size_of::<Media>(), 100, "no larger for the flag");
        assert!(!media.is_inside(ObjectId::Sphere(0)));
        assert!(media.is_inside(ObjectId::Sphere(MAX_NESTING as u32)));
        assert_eq!(media.ior(), 1.8);
    }

    const BALL: Medium = Medium {
        ior: 1.52,
        priority: 1,
    };
    const POOL_WATER: Medium = Medium::of_index(1.333);

    /// A glass ball (priority 1) floating half in a pool (priority 0), entered from the air
    /// above: the pool's surface inside the ball is no interface, and the ball's surface under
    /// water is glass against water.
    #[test]
    fn a_higher_priority_medium_outranks_the_one_it_overlaps() {
        let in_ball = Media::VACUUM.crossing(GLASS, BALL);
        assert_eq!(in_ball.ior(), 1.52);
        // Down through the pool's surface, inside the ball: entered, but still glass.
        assert!(!in_ball.is_interface(POOL, POOL_WATER), "no interface");
        let under_surface = in_ball.crossing(POOL, POOL_WATER);
        assert!(under_surface.is_inside(POOL));
        assert_eq!(under_surface.ior(), 1.52);
        // Out of the ball's bottom: into the water, an interface.
        assert!(under_surface.is_interface(GLASS, BALL));
        let in_water = under_surface.crossing(GLASS, BALL);
        assert_eq!(in_water.ior(), 1.333);
        // The other way: from the water into the ball's lower half, then up out of the pool
        // inside the ball (no interface), then out of the ball into the air.
        let in_ball_from_water = in_water.crossing(GLASS, BALL);
        assert_eq!(in_ball_from_water.ior(), 1.52);
        assert!(!in_ball_from_water.is_interface(POOL, POOL_WATER));
        let above = in_ball_from_water.crossing(POOL, POOL_WATER);
        assert_eq!(above.crossing(GLASS, BALL), Media::VACUUM);
        // Entering the lower-priority pool first changes nothing about who wins.
        let pool_then_ball = Media::VACUUM
            .crossing(POOL, POOL_WATER)
            .crossing(GLASS, BALL);
        assert_eq!(pool_then_ball.current().map(|(o, _)| o), Some(GLASS));
        let ball_then_pool = in_ball.crossing(POOL, POOL_WATER);
        assert_eq!(ball_then_pool.current().map(|(o, _)| o), Some(GLASS));
    }

    #[test]
    fn of_equal_priorities_the_last_entered_wins_and_vacuum_is_a_medium_too() {
        let water = Media::VACUUM.entering(WATER, POOL_WATER);
        let both = water.entering(GLASS, Medium::of_index(1.52));
        assert_eq!(both.current().map(|(o, _)| o), Some(GLASS));
        assert!(
            water.is_interface(GLASS, Medium::of_index(1.52)),
            "entered last, it wins"
        );
        assert!(
            both.is_interface(GLASS, Medium::of_index(1.52)),
            "leaving the current one"
        );
        assert!(
            !both.is_interface(WATER, POOL_WATER),
            "leaving one entered before"
        );
        assert!(Media::VACUUM.is_interface(
            WATER,
            Medium {
                ior: 1.0,
                priority: -5
            }
        ));
        // Two objects of the same index are still two media.
        assert!(water.is_interface(GLASS, POOL_WATER));
        // A negative priority loses to vacuum's objects of priority 0 but not to vacuum.
        let low = Media::VACUUM.entering(
            POOL,
            Medium {
                ior: 1.1,
                priority: -3,
            },
        );
        assert_eq!(low.ior(), 1.1);
        assert!(!water.is_interface(
            POOL,
            Medium {
                ior: 1.1,
                priority: -3
            }
        ));
        assert_eq!(low.entering(WATER, POOL_WATER).leaving(WATER).ior(), 1.1);
    }

    /// The texts that tell a scene's author the limit quote the constant that makes it.
    #[test]
    fn the_readmes_quote_the_nesting_limit() {
        let scenes = include_str!("../../scenes/README.md");
        assert!(scenes.contains(&format!("At most **{MAX_NESTING}** solid")));
        let readme = include_str!("../../README.md");
        assert!(readme.contains(&format!("inside more than {MAX_NESTING} media at once")));
    }
}
