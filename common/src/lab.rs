//! What the lessons' switches and instruments do to a scene, kept out of the scene model
//! because no renderer needs them: lesson 02's `--scale`, lesson 03's `--ior` and
//! `--thin-walled`, and the critical angles lesson 04 lists when it starts. Each is here, once,
//! because every later lesson carries it on.

use std::borrow::Cow;

use crate::material::{Material, MaterialId};
use crate::optics::{REFRACTIVE_INDICES, critical_angle};
use crate::scene::Scene;

/// The most lines [`critical_angles`] lists: every pair of eight media.
pub const MAX_CRITICAL_ANGLES: usize = 28;

/// The scene with every dielectric given index `ior` (when `Some`) and made thin-walled
/// (when `thin_walled`): what lessons 03 on do with `--ior` and `--thin-walled`. Borrowed,
/// not copied, when neither changes anything. A dielectric given `ior` is renamed after it
/// (the medium of that index in [`REFRACTIVE_INDICES`], or "--ior"), so that what is said
/// about it does not call a ball of diamond "air".
pub fn with_dielectrics(scene: &Scene, ior: Option<f32>, thin_walled: bool) -> Cow<'_, Scene> {
    if ior.is_none() && !thin_walled {
        return Cow::Borrowed(scene);
    }
    let mut scene = scene.clone();
    let renamed = ior.map(|ior| {
        REFRACTIVE_INDICES
            .iter()
            .find(|(_, known)| *known == ior)
            .map_or("--ior", |(name, _)| *name)
    });
    for (material, name) in scene.materials.iter_mut().zip(&mut scene.material_names) {
        if let Material::Dielectric(glass) = material {
            glass.ior = ior.unwrap_or(glass.ior);
            glass.thin_walled |= thin_walled;
            if let Some(renamed) = renamed {
                *name = renamed.to_string();
            }
        }
    }
    Cow::Owned(scene)
}

/// What lessons 04 to 06 print when they start: [`CRITICAL_ANGLES_HEADING`], then the lines
/// of [`critical_angles`] (nothing when the scene has no pair of media).
pub fn critical_angles_listed(scene: &Scene) -> Vec<String> {
    let lines = critical_angles(scene);
    if lines.is_empty() {
        return lines;
    }
    std::iter::once(CRITICAL_ANGLES_HEADING.to_string())
        .chain(lines)
        .collect()
}

/// Says what [`critical_angles`] lists, and what it does not look at.
pub const CRITICAL_ANGLES_HEADING: &str =
    "critical angles of each pair of the scene's indices, whether or not the two media meet:";

/// "water (1.333) -> vacuum (1): critical angle 48.6 degrees" for every pair of distinct
/// indices among the solid dielectrics that the scene's objects are made of, and vacuum,
/// denser first (the other way round has none). Where the objects are is not looked at: a
/// pair is listed whether or not the two media meet anywhere in the scene (two balls apart in
/// vacuum, a bubble that only the diamond around it touches), as
/// [`CRITICAL_ANGLES_HEADING`] says. Thin walls bend nothing and are left out, and so are
/// materials no object uses. At most [`MAX_CRITICAL_ANGLES`] lines: past them, one more says
/// how many pairs were left out (a scene of 6,000 media has 18 million).
pub fn critical_angles(scene: &Scene) -> Vec<String> {
    let used = |id: MaterialId| {
        scene.spheres.iter().any(|sphere| sphere.material == id)
            || scene.planes.iter().any(|plane| plane.material == id)
    };
    let mut media: Vec<(&str, f32)> = vec![("vacuum", 1.0)];
    for (i, (name, material)) in scene
        .material_names
        .iter()
        .zip(&scene.materials)
        .enumerate()
    {
        if let Some(ior) = material.solid_ior()
            && !media.iter().any(|(_, known)| *known == ior)
            && used(MaterialId(i as u32))
        {
            media.push((name, ior));
        }
    }
    media.sort_by(|a, b| b.1.total_cmp(&a.1));
    // Distinct indices: every pair, denser first, has a critical angle.
    let pairs = media.len() * (media.len() - 1) / 2;
    let mut lines = Vec::new();
    'pairs: for (i, (dense, n1)) in media.iter().enumerate() {
        // (From `i` on instead would add each medium against itself, which has no critical
        // angle and so no line: the same list.)
        for (thin, n2) in &media[i + 1..] {
            if lines.len() == MAX_CRITICAL_ANGLES {
                break 'pairs;
            }
            if let Some(angle) = critical_angle(*n1, *n2) {
                lines.push(format!(
                    "{dense} ({n1}) -> {thin} ({n2}): critical angle {:.1} degrees",
                    angle.to_degrees()
                ));
            }
        }
    }
    if pairs > lines.len() {
        lines.push(format!(
            "... and {} more pairs of media (the list stops at {MAX_CRITICAL_ANGLES})",
            pairs - lines.len()
        ));
    }
    lines
}

/// The same scene with every length (camera, lights, objects, checker squares)
/// multiplied by `factor` about the world origin. Renders the same picture, up to
/// rounding, which is what lesson 02 uses to show rounding error.
pub fn scaled(scene: &Scene, factor: f32) -> Scene {
    let mut scene = scene.clone();
    scene.camera.position *= factor;
    scene.camera.look_at *= factor;
    for light in &mut scene.lights {
        light.position *= factor;
    }
    for sphere in &mut scene.spheres {
        sphere.center *= factor;
        sphere.radius *= factor;
    }
    for plane in &mut scene.planes {
        plane.point *= factor;
    }
    for material in &mut scene.materials {
        if let Material::Diffuse(diffuse) = material
            && let Some(checker) = &mut diffuse.checker
        {
            checker.size *= factor;
        }
    }
    scene
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// Water, air and glass, one ball of each, and a matte floor.
    fn three_media() -> Scene {
        let source = r#"
            [camera]
            position = [0.0, 1.0, 5.0]
            look_at  = [0.0, 0.0, 0.0]
            vfov     = 40.0
            [[sphere]]
            center   = [-2.0, 0.0, 0.0]
            radius   = 0.5
            material = "water"
            [[sphere]]
            center   = [0.0, 0.0, 0.0]
            radius   = 0.5
            material = "air"
            [[sphere]]
            center   = [2.0, 0.0, 0.0]
            radius   = 0.5
            material = "glass"
            [[plane]]
            point    = [0.0, -0.5, 0.0]
            normal   = [0.0, 1.0, 0.0]
            material = "floor"
            [materials.water]
            kind = "dielectric"
            ior  = "water"
            [materials.air]
            kind = "dielectric"
            ior  = "vacuum"
            [materials.glass]
            kind = "dielectric"
            ior  = "glass"
            [materials.floor]
            kind  = "diffuse"
            color = [0.5, 0.5, 0.5]
        "#;
        Scene::from_toml(source, "three_media.toml").unwrap()
    }

    #[test]
    fn the_critical_angles_name_each_medium_and_an_overridden_one_by_its_index() {
        let scene = three_media();
        assert_eq!(
            critical_angles(&scene),
            [
                "glass (1.52) -> water (1.333): critical angle 61.3 degrees",
                "glass (1.52) -> vacuum (1): critical angle 41.1 degrees",
                "water (1.333) -> vacuum (1): critical angle 48.6 degrees",
            ]
        );
        let diamond = with_dielectrics(&scene, Some(2.42), false);
        assert_eq!(
            critical_angles(&diamond),
            ["diamond (2.42) -> vacuum (1): critical angle 24.4 degrees"]
        );
        let unnamed = with_dielectrics(&scene, Some(2.0), false);
        assert_eq!(
            critical_angles(&unnamed),
            ["--ior (2) -> vacuum (1): critical angle 30.0 degrees"]
        );
        assert!(
            unnamed.material_names.iter().any(|name| name == "floor"),
            "only dielectrics are renamed: {:?}",
            unnamed.material_names
        );
        let thin = with_dielectrics(&scene, None, true);
        assert_eq!(thin.material_names, scene.material_names);
        assert!(critical_angles(&thin).is_empty(), "thin walls bend nothing");
    }

    #[test]
    fn scaling_scales_the_camera_lights_and_checker_squares() {
        let source = r#"
            [camera]
            position = [1.0, 2.0, 3.0]
            look_at  = [0.0, 0.0, -1.0]
            vfov     = 40.0
            [[light]]
            position  = [4.0, 5.0, 6.0]
            intensity = [1.0, 1.0, 1.0]
            [[plane]]
            point    = [0.0, -1.0, 0.0]
            normal   = [0.0, 1.0, 0.0]
            material = "floor"
            [materials.floor]
            kind    = "diffuse"
            color   = [1.0, 1.0, 1.0]
            checker = { color = [0.0, 0.0, 0.0], size = 0.5 }
        "#;
        let scene = Scene::from_toml(source, "scaled.toml").unwrap();
        let big = scaled(&scene, 10.0);
        assert_eq!(big.camera.position, Vec3::new(10.0, 20.0, 30.0));
        assert_eq!(big.lights[0].position, Vec3::new(40.0, 50.0, 60.0));
        assert_eq!(
            big.lights[0].intensity,
            Vec3::ONE,
            "light does not fall off"
        );
        let Material::Diffuse(floor) = &big.materials[0] else {
            panic!("{:?}", big.materials[0]);
        };
        assert_eq!(floor.checker.map(|c| c.size), Some(5.0));
    }

    #[test]
    fn scaling_scales_every_length_and_keeps_the_rest() {
        let scene = crate::scene::tests::offset_scene();
        let big = scaled(&scene, 10.0);
        assert_eq!(big.spheres[0].center, Vec3::new(50.0, 10.0, -100.0));
        assert_eq!(big.spheres[0].radius, 20.0);
        assert_eq!(big.planes[0].point, Vec3::new(30.0, -20.0, 40.0));
        assert_eq!(big.planes[0].normal, Vec3::Y);
        assert_eq!(big.camera.look_at, Vec3::new(0.0, 0.0, -10.0));
        assert_eq!(big.materials, scene.materials, "no checker here to scale");
    }
}
