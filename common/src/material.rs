//! What a surface does with light. Colours are linear RGB.

use glam::Vec3;

use crate::medium::Medium;

/// The largest priority a scene may give a dielectric (and the negative of the smallest).
pub const MAX_PRIORITY: i16 = 1000;

/// Index into `Scene::materials`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct MaterialId(pub u32);

/// A surface material.
///
/// `#[non_exhaustive]`: each later lesson adds a kind, and a lesson outside this crate must
/// match with a last arm for the kinds it does not teach yet
/// ([`crate::lesson::not_taught_yet`]), so adding one never breaks an earlier lesson.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Material {
    /// Lit by the point lights (with shadow rays) plus the scene's ambient term.
    Diffuse(Diffuse),
    /// A perfect mirror (lesson 01).
    Mirror(Mirror),
    /// A transparent medium such as glass or water, which refracts (lesson 03 on).
    Dielectric(Dielectric),
}

/// A matte surface, optionally checkered.
#[derive(Clone, Debug, PartialEq)]
pub struct Diffuse {
    /// Albedo in [0, 1] per channel.
    pub color: Vec3,
    pub checker: Option<Checker>,
}

/// A 3-D checkerboard: cubes of side `size`, alternating `Diffuse::color` and `color`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Checker {
    pub color: Vec3,
    /// Edge length of one square, in scene units; > 0.
    pub size: f32,
}

/// A perfect mirror whose reflection is multiplied by `tint * intensity`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mirror {
    pub tint: Vec3,
    pub intensity: f32,
}

/// A transparent material: light crossing its surface bends by Snell's law.
///
/// A solid object must be closed (a sphere), or be a plane, which is then a half-space: the side
/// its normal points away from is inside (a water surface is a plane whose normal points up).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dielectric {
    /// Index of refraction, > 0 (vacuum 1, water 1.333, glass 1.52).
    pub ior: f32,
    /// Modelled as a hollow shell with infinitesimally thin walls: light passes through
    /// without bending, and there is no inside medium.
    pub thin_walled: bool,
    /// Where this object overlaps another transparent one, the medium of the higher priority
    /// fills the overlap (see [`crate::medium`]); 0 unless the scene says otherwise.
    pub priority: i16,
    /// The medium's colour, per channel in [0, 1]: what light keeps for crossing the medium
    /// once, that is for each stretch a ray travels inside it, however it got in
    /// ([`crate::scene::Scene::medium_tint`]); a thin wall's multiplies the light through the
    /// wall. Light reflected off the outside crosses nothing and is not tinted; light
    /// reflected inside crosses the medium again: the one rule in every lesson. Once per
    /// crossing, not as absorption over the distance travelled inside (Beer–Lambert), so the
    /// thickness of the glass does not matter.
    pub tint: Vec3,
}

impl Material {
    /// The kind's name, as a scene file writes it.
    pub fn kind(&self) -> &'static str {
        match self {
            Material::Diffuse(_) => "diffuse",
            Material::Mirror(_) => "mirror",
            Material::Dielectric(_) => "dielectric",
        }
    }

    /// The lesson that first renders this kind of material.
    pub fn introduced_in(&self) -> &'static str {
        match self {
            Material::Diffuse(_) | Material::Mirror(_) => "lesson01_mirror",
            Material::Dielectric(_) => "lesson03_snell",
        }
    }

    /// The index of refraction of a solid transparent material; `None` for opaque materials
    /// and thin-walled ones, which have no inside.
    pub fn solid_ior(&self) -> Option<f32> {
        self.solid_medium().map(|medium| medium.ior)
    }

    /// What a solid transparent object is filled with; `None` for opaque materials and
    /// thin-walled ones.
    pub fn solid_medium(&self) -> Option<Medium> {
        match self {
            Material::Dielectric(d) if !d.thin_walled => Some(d.medium()),
            _ => None,
        }
    }
}

impl Dielectric {
    /// The medium inside: this index and priority.
    pub fn medium(&self) -> Medium {
        Medium {
            ior: self.ior,
            priority: self.priority,
        }
    }
}

impl Diffuse {
    /// The albedo at a hit's object-relative point ([`crate::geometry::Hit::local`]).
    ///
    /// The lattice is shifted by half a square so that a plane through its anchor point lies
    /// in the middle of a row of cubes, not on a boundary where rounding noise would flip the
    /// colour from pixel to pixel.
    pub fn albedo(&self, local: Vec3) -> Vec3 {
        match self.checker {
            Some(checker) => {
                let cell = (local / checker.size + 0.5).floor();
                // Integer parity; the casts saturate far from the origin, which only freezes
                // the pattern there. (Only the parity counts, so `-` in place of a `+` would
                // colour every cell the same: x + y and x − y are both odd or both even.)
                let sum = cell.x as i64 + cell.y as i64 + cell.z as i64;
                if sum & 1 == 0 {
                    self.color
                } else {
                    checker.color
                }
            }
            None => self.color,
        }
    }
}

impl Mirror {
    /// What the mirror multiplies the reflected radiance by.
    pub fn reflectance(&self) -> Vec3 {
        self.tint * self.intensity
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checker_alternates_and_is_stable_on_its_plane() {
        let d = Diffuse {
            color: Vec3::ONE,
            checker: Some(Checker {
                color: Vec3::ZERO,
                size: 1.0,
            }),
        };
        assert_eq!(d.albedo(Vec3::new(0.1, 0.0, 0.1)), Vec3::ONE);
        assert_eq!(d.albedo(Vec3::new(1.1, 0.0, 0.1)), Vec3::ZERO);
        assert_eq!(d.albedo(Vec3::new(-0.9, 0.0, 0.1)), Vec3::ZERO);
        // Rounding noise off the plane must not change the colour.
        assert_eq!(d.albedo(Vec3::new(0.1, -1.0e-7, 0.1)), Vec3::ONE);
        assert_eq!(d.albedo(Vec3::new(0.1, 1.0e-7, 0.1)), Vec3::ONE);
    }

    /// Squares of side 2: x = 1.2 is in the second square (odd), x = 0.8 still in the first.
    #[test]
    fn checker_squares_have_the_stated_size() {
        let d = Diffuse {
            color: Vec3::ONE,
            checker: Some(Checker {
                color: Vec3::ZERO,
                size: 2.0,
            }),
        };
        assert_eq!(d.albedo(Vec3::new(0.8, 0.0, 0.0)), Vec3::ONE);
        assert_eq!(d.albedo(Vec3::new(1.2, 0.0, 0.0)), Vec3::ZERO);
        assert_eq!(d.albedo(Vec3::new(0.0, 0.0, -1.2)), Vec3::ZERO);
        // One square over along two axes: even again.
        assert_eq!(d.albedo(Vec3::new(1.2, 1.2, 0.0)), Vec3::ONE);
        let plain = Diffuse { checker: None, ..d };
        assert_eq!(plain.albedo(Vec3::new(1.2, 0.0, 0.0)), Vec3::ONE);
    }

    #[test]
    fn kinds_are_named_as_scene_files_write_them() {
        let diffuse = Material::Diffuse(Diffuse {
            color: Vec3::ONE,
            checker: None,
        });
        let mirror = Material::Mirror(Mirror {
            tint: Vec3::new(1.0, 0.5, 0.25),
            intensity: 0.5,
        });
        assert_eq!((diffuse.kind(), mirror.kind()), ("diffuse", "mirror"));
        assert_eq!(diffuse.introduced_in(), "lesson01_mirror");
        assert_eq!(mirror.introduced_in(), "lesson01_mirror");
        if let Material::Mirror(m) = mirror {
            assert_eq!(m.reflectance(), Vec3::new(0.5, 0.25, 0.125));
        }
    }
}
