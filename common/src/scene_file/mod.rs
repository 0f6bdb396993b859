//! The scene file format (TOML, documented in `scenes/README.md`) and its validation.
//!
//! Parsing happens in two steps: serde reads the file into the `*File` structs below, which
//! mirror the format and remember where each value was written (`Spanned`); then `validate`
//! checks every value ([`checks`]) and builds a [`Scene`]. Every error names the file, line and
//! column, the field, and what was expected ([`SceneError`]).

mod checks;
mod error;
mod nesting;

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::Path;
use std::sync::Arc;

#[cfg(test)]
use glam::DVec3;
use glam::Vec3;
use serde::Deserialize;
use toml::Spanned;

pub use checks::{MAX_LENGTH, MAX_RADIANCE, MIN_LENGTH, MIN_VFOV};
pub use error::SceneError;

use crate::camera::CameraSpec;
use crate::environment::EnvironmentMap;
use crate::geometry::{Plane, Sphere, SphereIntersection};
use crate::material::{Checker, Dielectric, Diffuse, MAX_PRIORITY, Material, MaterialId, Mirror};
use crate::medium::MAX_NESTING;
use crate::object::ObjectId;
use crate::optics::{check_ior, parse_ior};
use crate::scene::{Background, PointLight, Scene};
use checks::{Checked, Triple, color, direction, invalid, length, number, point, triple};

/// The largest scene file read: 1 MiB. The largest scene here is under 2 KiB; a file larger
/// than this is not a scene someone wrote, and reading it whole (`/dev/zero` never ends) could
/// exhaust the memory.
pub const MAX_SCENE_BYTES: u64 = 1 << 20;

impl Scene {
    /// Reads and validates the scene file at `path`.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let name = path.display().to_string();
        let bytes = read_small_file(path, "scene file")
            .map_err(|message| SceneError::whole_file(&name, message))?;
        let source = String::from_utf8(bytes).map_err(|err| {
            SceneError::whole_file(&name, format!("the scene file is not UTF-8 text ({err})"))
        })?;
        let folder = path.parent().unwrap_or(Path::new(""));
        Scene::from_toml_in(&source, &name, folder)
    }

    /// Parses and validates scene text; `name` is what errors call the file. Paths in it
    /// (an environment map's) are relative to the current folder.
    pub fn from_toml(source: &str, name: &str) -> Result<Scene, SceneError> {
        Scene::from_toml_in(source, name, Path::new(""))
    }

    /// Parses and validates scene text read from a file in `folder`, which the paths it
    /// names are relative to.
    pub fn from_toml_in(source: &str, name: &str, folder: &Path) -> Result<Scene, SceneError> {
        let file: SceneFile = toml::from_str(source).map_err(|err| {
            let mut message = err.message().trim_end().to_string();
            if message.contains("unknown field `ambient`") {
                message += " (a top-level key such as `ambient` must come before the first \
                            [table] of the file)";
            }
            match err.span() {
                Some(span) => SceneError::at(name, source, span, message),
                None => SceneError::whole_file(name, message),
            }
        })?;
        file.validate(folder, source)
            .map_err(|invalid| SceneError::at(name, source, invalid.span, invalid.message))
    }
}

/// The bytes of the file at `path` (`what` it is: "scene file", "answers file"), if it is a
/// regular file of at most [`MAX_SCENE_BYTES`]; otherwise what is wrong, in words.
///
/// A named pipe would make `open` wait for a writer forever, so the kind of file is checked
/// before opening; the file is opened without blocking all the same (the path could be
/// swapped between the two looks) and checked again once open. The size is enforced by the
/// reading itself, not by what the metadata says (a file can grow, `/proc` files say 0).
pub fn read_small_file(path: &Path, what: &str) -> Result<Vec<u8>, String> {
    use std::io::Read;
    let cannot_read = |err: std::io::Error| format!("cannot read the {what}: {err}");
    let kind = std::fs::metadata(path).map_err(cannot_read)?.file_type();
    refuse_unless_regular(kind, what)?;
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path).map_err(cannot_read)?;
    refuse_unless_regular(file.metadata().map_err(cannot_read)?.file_type(), what)?;
    let mut bytes = Vec::new();
    file.take(MAX_SCENE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(cannot_read)?;
    if bytes.len() as u64 > MAX_SCENE_BYTES {
        return Err(format!(
            "the {what} is larger than {MAX_SCENE_BYTES} bytes (1 MiB), the most a {what} may be"
        ));
    }
    Ok(bytes)
}

/// Ok for a regular file (a symbolic link is followed first); otherwise says what it is.
fn refuse_unless_regular(kind: std::fs::FileType, what: &str) -> Result<(), String> {
    if kind.is_file() {
        return Ok(());
    }
    let kind = if kind.is_dir() {
        "a folder"
    } else {
        special_file_kind(kind)
    };
    Err(format!(
        "cannot read the {what}: it is {kind}, not a regular file"
    ))
}

#[cfg(unix)]
fn special_file_kind(kind: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if kind.is_fifo() {
        "a named pipe (FIFO)"
    } else if kind.is_char_device() || kind.is_block_device() {
        "a device"
    } else if kind.is_socket() {
        "a socket"
    } else {
        "a special file"
    }
}

#[cfg(not(unix))]
fn special_file_kind(_: std::fs::FileType) -> &'static str {
    "a special file"
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    camera: Spanned<CameraFile>,
    background: Option<BackgroundFile>,
    ambient: Option<Spanned<Triple>>,
    #[serde(default, rename = "light")]
    lights: Vec<LightFile>,
    #[serde(default, rename = "sphere")]
    spheres: Vec<SphereFile>,
    #[serde(default, rename = "plane")]
    planes: Vec<PlaneFile>,
    #[serde(default)]
    materials: BTreeMap<String, MaterialFile>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CameraFile {
    position: Spanned<Triple>,
    look_at: Spanned<Triple>,
    up: Option<Spanned<Triple>>,
    vfov: Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BackgroundFile {
    kind: Spanned<String>,
    color: Option<Spanned<Triple>>,
    bottom: Option<Spanned<Triple>>,
    top: Option<Spanned<Triple>>,
    path: Option<Spanned<String>>,
    intensity: Option<Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightFile {
    position: Spanned<Triple>,
    intensity: Spanned<Triple>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SphereFile {
    center: Spanned<Triple>,
    radius: Spanned<f64>,
    material: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlaneFile {
    point: Spanned<Triple>,
    normal: Spanned<Triple>,
    material: Spanned<String>,
}

/// One `[materials.NAME]` table. Every kind's fields are optional here; `validate` checks
/// that a kind has the fields it needs and none that belong to another kind.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialFile {
    kind: Spanned<String>,
    color: Option<Spanned<Triple>>,
    checker: Option<Spanned<CheckerFile>>,
    tint: Option<Spanned<Triple>>,
    intensity: Option<Spanned<f64>>,
    ior: Option<Spanned<IorFile>>,
    thin_walled: Option<Spanned<bool>>,
    priority: Option<Spanned<f64>>,
}

/// An index of refraction as written: a number, or a name such as "water".
#[derive(Deserialize)]
#[serde(untagged, expecting = "a number or the name of a medium")]
enum IorFile {
    Number(f64),
    Name(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckerFile {
    color: Spanned<Triple>,
    size: Spanned<f64>,
}

const MATERIAL_KINDS: &str = "\"diffuse\", \"mirror\" or \"dielectric\"";
const BACKGROUND_KINDS: &str = "\"constant\", \"gradient\" or \"envmap\"";

impl SceneFile {
    fn validate(self, folder: &Path, source: &str) -> Checked<Scene> {
        let camera_span = self.camera.get_ref().position.span();
        let camera = self.camera.into_inner().validate()?;
        let background = match self.background {
            Some(background) => background.validate(folder)?,
            None => Background::Gradient {
                bottom: Vec3::ONE,
                top: Vec3::new(0.5, 0.7, 1.0),
            },
        };
        let ambient = match &self.ambient {
            Some(ambient) => color(ambient, "ambient", MAX_RADIANCE)?,
            None => Vec3::splat(0.1),
        };

        let mut material_names = Vec::new();
        let mut materials = Vec::new();
        for (name, material) in self.materials {
            materials.push(material.validate(&name, source)?);
            material_names.push(name);
        }
        let material_id = |name: &Spanned<String>, owner: &str| -> Checked<MaterialId> {
            match material_names.iter().position(|n| n == name.get_ref()) {
                Some(index) => Ok(MaterialId(index as u32)),
                None => {
                    let known = if material_names.is_empty() {
                        "there are no [materials.NAME] tables".to_string()
                    } else {
                        format!("defined: {}", material_names.join(", "))
                    };
                    invalid(
                        name.span(),
                        format!("{owner}: unknown material \"{}\" ({known})", name.get_ref()),
                    )
                }
            }
        };

        let mut lights = Vec::new();
        for (i, light) in self.lights.iter().enumerate() {
            let owner = format!("light #{}", i + 1);
            lights.push(PointLight {
                position: point(&light.position, &format!("{owner}: position"))?,
                intensity: color(
                    &light.intensity,
                    &format!("{owner}: intensity"),
                    MAX_RADIANCE,
                )?,
            });
        }
        let mut spheres = Vec::new();
        for (i, sphere) in self.spheres.iter().enumerate() {
            let owner = format!("sphere #{}", i + 1);
            spheres.push(Sphere {
                center: point(&sphere.center, &format!("{owner}: center"))?,
                radius: length(&sphere.radius, &format!("{owner}: radius"))?,
                material: material_id(&sphere.material, &owner)?,
            });
        }
        let mut planes = Vec::new();
        for (i, plane) in self.planes.iter().enumerate() {
            let owner = format!("plane #{}", i + 1);
            planes.push(Plane {
                point: point(&plane.point, &format!("{owner}: point"))?,
                normal: direction(&plane.normal, &format!("{owner}: normal"))?,
                material: material_id(&plane.material, &owner)?,
            });
        }

        let scene = Scene {
            camera,
            background,
            ambient,
            lights,
            spheres,
            planes,
            materials,
            material_names,
            sphere_intersection: SphereIntersection::default(),
        };
        refuse_too_deep_media(&scene, camera_span, &self.spheres, &self.planes)?;
        Ok(scene)
    }
}

/// Refuses a scene where the camera, or a point where transparent objects nest or overlap,
/// lies inside more than [`MAX_NESTING`] of them at once: a ray carries only that many
/// media, and would forget the outermost.
fn refuse_too_deep_media(
    scene: &Scene,
    camera_span: Range<usize>,
    spheres: &[SphereFile],
    planes: &[PlaneFile],
) -> Checked<()> {
    let most = format!(
        "at most {MAX_NESTING} transparent objects may contain one point (nested or \
             overlapping): a ray keeps track of no more media than that"
    );
    let camera = nesting::containing(scene, scene.camera.position);
    if camera.len() > MAX_NESTING {
        return invalid(
            camera_span,
            format!(
                "camera: position {} lies inside {} transparent objects ({}); {most}",
                nesting::place(scene.camera.position),
                camera.len(),
                nesting::named(&camera)
            ),
        );
    }
    let Some((point, inside)) = nesting::too_deep(scene) else {
        return Ok(());
    };
    let (owner, span) = match inside.last() {
        Some(ObjectId::Sphere(i)) => (
            format!("sphere #{}", i + 1),
            spheres[*i as usize].center.span(),
        ),
        Some(ObjectId::Plane(i)) => (
            format!("plane #{}", i + 1),
            planes[*i as usize].point.span(),
        ),
        None => return Ok(()),
    };
    invalid(
        span,
        format!(
            "{owner}: the point {} lies inside {} transparent objects at once ({}); {most}",
            nesting::place(point),
            inside.len(),
            nesting::named(&inside)
        ),
    )
}

/// A scene read from `source` without the check of how deeply its media nest, for that
/// check's own tests.
#[cfg(test)]
fn unchecked_scene(source: &str) -> Scene {
    let file: SceneFile = toml::from_str(source).expect("a scene");
    let mut no_objects: SceneFile = toml::from_str(source).expect("a scene");
    no_objects.spheres.clear();
    no_objects.planes.clear();
    let mut scene = no_objects
        .validate(Path::new(""), source)
        .ok()
        .expect("valid");
    let materials = scene.material_names.clone();
    let id = |name: &Spanned<String>| {
        MaterialId(
            materials
                .iter()
                .position(|m| m == name.get_ref())
                .expect("a material") as u32,
        )
    };
    for sphere in &file.spheres {
        scene.spheres.push(Sphere {
            center: DVec3::from(sphere.center.get_ref().0).as_vec3(),
            radius: *sphere.radius.get_ref() as f32,
            material: id(&sphere.material),
        });
    }
    for plane in &file.planes {
        scene.planes.push(Plane {
            point: DVec3::from(plane.point.get_ref().0).as_vec3(),
            normal: DVec3::from(plane.normal.get_ref().0).normalize().as_vec3(),
            material: id(&plane.material),
        });
    }
    scene
}

impl CameraFile {
    fn validate(self) -> Checked<CameraSpec> {
        let position = point(&self.position, "camera: position")?;
        let look_at = point(&self.look_at, "camera: look_at")?;
        let up = match &self.up {
            Some(up) => direction(up, "camera: up")?,
            None => Vec3::Y,
        };
        let vfov = *self.vfov.get_ref();
        // Checked as the camera will hold it: 179.999999 is 180 in f32, and 1e-50 is 0.
        if !(vfov >= MIN_VFOV && (vfov as f32) < 180.0) {
            return invalid(
                self.vfov.span(),
                format!(
                    "camera: vfov must be in (0, 180) degrees (at least {}, below which the \
                     camera's f32 arithmetic makes it 0, and below 180 once rounded to f32), \
                     found {}",
                    number(MIN_VFOV),
                    number(vfov)
                ),
            );
        }
        // Checked in f64 from the numbers as written, so that neither a huge nor a tiny
        // distance is mistaken for another problem.
        let forward = glam::DVec3::from(self.look_at.get_ref().0)
            - glam::DVec3::from(self.position.get_ref().0);
        let distance = forward.length();
        if distance < MIN_LENGTH {
            return invalid(
                self.look_at.span(),
                format!(
                    "camera: look_at must be at least {} from position, found {}",
                    number(MIN_LENGTH),
                    number(distance)
                ),
            );
        }
        if (forward / distance).cross(up.as_dvec3()).length() < 1.0e-4 {
            let span = self.up.as_ref().unwrap_or(&self.look_at).span();
            let written = self.up.as_ref().map_or([0.0, 1.0, 0.0], |u| u.get_ref().0);
            return invalid(
                span,
                format!(
                    "camera: up {} is parallel to the view direction; choose an up that is \
                     not (default [0, 1, 0])",
                    triple(written)
                ),
            );
        }
        let spec = CameraSpec {
            position,
            look_at,
            up,
            vfov: vfov as f32,
        };
        refuse_camera_lost_in_f32(&spec, &self)?;
        Ok(spec)
    }
}

/// The camera as the renderer holds it, in `f32`, must still see: `position` and `look_at`
/// can be far enough apart in `f64` and yet round to the same `f32` point (near 1e10 the
/// spacing of `f32`s is 1024), or to a view direction parallel to `up`; the camera would then
/// turn every pixel into NaN.
fn refuse_camera_lost_in_f32(spec: &CameraSpec, file: &CameraFile) -> Checked<()> {
    let forward = (spec.look_at - spec.position).normalize_or_zero();
    if forward == Vec3::ZERO {
        return invalid(
            file.look_at.span(),
            format!(
                "camera: look_at {} and position {} are the same point once rounded to f32 \
                 (which keeps about 7 significant digits): move them further apart",
                triple(file.look_at.get_ref().0),
                triple(file.position.get_ref().0)
            ),
        );
    }
    if forward.cross(spec.up).length() < 1.0e-4 {
        let span = file.up.as_ref().unwrap_or(&file.look_at).span();
        return invalid(
            span,
            "camera: the view direction, rounded to f32, is parallel to up; move look_at or \
             choose another up"
                .to_string(),
        );
    }
    Ok(())
}

impl BackgroundFile {
    fn validate(self, folder: &Path) -> Checked<Background> {
        let required = |field: &Option<Spanned<Triple>>, name: &str| -> Checked<Vec3> {
            match field {
                Some(value) => color(value, &format!("background: {name}"), MAX_RADIANCE),
                None => invalid(
                    self.kind.span(),
                    format!(
                        "background: kind \"{}\" needs `{name}`",
                        self.kind.get_ref()
                    ),
                ),
            }
        };
        let (background, allowed): (Background, &[&str]) = match self.kind.get_ref().as_str() {
            "constant" => (
                Background::Constant(required(&self.color, "color")?),
                &["color"],
            ),
            "gradient" => (
                Background::Gradient {
                    bottom: required(&self.bottom, "bottom")?,
                    top: required(&self.top, "top")?,
                },
                &["bottom", "top"],
            ),
            "envmap" => (self.environment(folder)?, &["path", "intensity"]),
            other => {
                return invalid(
                    self.kind.span(),
                    format!("background: unknown kind \"{other}\", expected {BACKGROUND_KINDS}"),
                );
            }
        };
        let fields = [
            ("color", span_of(&self.color)),
            ("bottom", span_of(&self.bottom)),
            ("top", span_of(&self.top)),
            ("path", span_of(&self.path)),
            ("intensity", span_of(&self.intensity)),
        ];
        refuse_other_fields("background", self.kind.get_ref(), &fields, allowed)?;
        Ok(background)
    }

    /// `kind = "envmap"`: the image at `path`, relative to the scene file's folder, times
    /// `intensity` (default 1).
    fn environment(&self, folder: &Path) -> Checked<Background> {
        let Some(path) = &self.path else {
            return invalid(
                self.kind.span(),
                "background: kind \"envmap\" needs `path`".to_string(),
            );
        };
        let intensity = match &self.intensity {
            Some(value) => {
                let intensity = *value.get_ref();
                if !(0.0..=MAX_RADIANCE).contains(&intensity) {
                    return invalid(
                        value.span(),
                        format!(
                            "background: intensity must be a number from 0 to {}, found {}",
                            number(MAX_RADIANCE),
                            number(intensity)
                        ),
                    );
                }
                intensity as f32
            }
            None => 1.0,
        };
        let file = folder.join(path.get_ref());
        match EnvironmentMap::load(&file) {
            Ok(map) => {
                // Every radiance the scene gives is at most MAX_RADIANCE, texels times
                // intensity too: past it, products in shading overflow to infinity.
                let (column, row, brightest) = map.brightest();
                let radiance = brightest as f64 * intensity as f64;
                if radiance > MAX_RADIANCE {
                    return invalid(
                        path.span(),
                        format!(
                            "background: path: {}: the texel at column {column}, row {row} is \
                             {}, which times intensity {} is {}: a radiance must be at most {}",
                            file.display(),
                            number(brightest as f64),
                            number(intensity as f64),
                            number(radiance),
                            number(MAX_RADIANCE)
                        ),
                    );
                }
                Ok(Background::Environment {
                    map: Arc::new(map),
                    intensity,
                })
            }
            Err(err) => invalid(
                path.span(),
                format!(
                    "background: path: cannot use {} as an environment map: {err:#}",
                    file.display()
                ),
            ),
        }
    }
}

impl MaterialFile {
    fn validate(self, name: &str, source: &str) -> Checked<Material> {
        let owner = format!("materials.{name}");
        let missing = |field: &str| {
            invalid(
                self.kind.span(),
                format!(
                    "{owner}: a {} material needs `{field}`",
                    self.kind.get_ref()
                ),
            )
        };
        let (material, allowed): (Material, &[&str]) = match self.kind.get_ref().as_str() {
            "diffuse" => {
                let Some(base) = &self.color else {
                    return missing("color");
                };
                let checker = match &self.checker {
                    Some(checker) => {
                        let checker = checker.get_ref();
                        Some(Checker {
                            color: color(&checker.color, &format!("{owner}: checker.color"), 1.0)?,
                            size: length(&checker.size, &format!("{owner}: checker.size"))?,
                        })
                    }
                    None => None,
                };
                let diffuse = Diffuse {
                    color: color(base, &format!("{owner}: color"), 1.0)?,
                    checker,
                };
                (Material::Diffuse(diffuse), &["color", "checker"])
            }
            "mirror" => {
                let tint = match &self.tint {
                    Some(tint) => color(tint, &format!("{owner}: tint"), 1.0)?,
                    None => Vec3::ONE,
                };
                let intensity = match &self.intensity {
                    Some(value) => {
                        let intensity = *value.get_ref();
                        if !(0.0..=1.0).contains(&intensity) {
                            return invalid(
                                value.span(),
                                format!(
                                    "{owner}: intensity must be in [0, 1] (a mirror cannot \
                                     reflect more light than it receives), found {}",
                                    number(intensity)
                                ),
                            );
                        }
                        intensity as f32
                    }
                    None => 1.0,
                };
                (
                    Material::Mirror(Mirror { tint, intensity }),
                    &["tint", "intensity"],
                )
            }
            "dielectric" => {
                let Some(ior) = &self.ior else {
                    return missing("ior");
                };
                let index = match ior.get_ref() {
                    IorFile::Number(value) => check_ior(*value),
                    IorFile::Name(name) => parse_ior(name),
                };
                let ior = match index {
                    Ok(index) => index,
                    Err(message) => return invalid(ior.span(), format!("{owner}: ior: {message}")),
                };
                let tint = match &self.tint {
                    Some(tint) => color(tint, &format!("{owner}: tint"), 1.0)?,
                    None => Vec3::ONE,
                };
                let thin_walled = self.thin_walled.as_ref().is_some_and(|t| *t.get_ref());
                let priority = match &self.priority {
                    Some(value) => {
                        // Quoted as written: the f64 it became may be rounded (to a whole
                        // number, even: 1000.0000000000001 reads as 1000).
                        let written = source.get(value.span()).unwrap_or_default().trim();
                        match *value.get_ref() {
                            // Read as a number, so that 1.5 gets this message too.
                            priority
                                if priority.fract() == 0.0
                                    && priority.abs() <= f64::from(MAX_PRIORITY)
                                    && checks::written_whole(written) =>
                            {
                                priority as i16
                            }
                            _ => {
                                return invalid(
                                    value.span(),
                                    format!(
                                        "{owner}: priority must be a whole number from \
                                         -{MAX_PRIORITY} to {MAX_PRIORITY} (where media \
                                         overlap, the higher wins), found {written}"
                                    ),
                                );
                            }
                        }
                    }
                    None => 0,
                };
                (
                    Material::Dielectric(Dielectric {
                        ior,
                        thin_walled,
                        tint,
                        priority,
                    }),
                    &["ior", "thin_walled", "tint", "priority"],
                )
            }
            other => {
                return invalid(
                    self.kind.span(),
                    format!("{owner}: unknown kind \"{other}\", expected {MATERIAL_KINDS}"),
                );
            }
        };
        let fields = [
            ("color", span_of(&self.color)),
            ("checker", span_of(&self.checker)),
            ("tint", span_of(&self.tint)),
            ("intensity", span_of(&self.intensity)),
            ("ior", span_of(&self.ior)),
            ("thin_walled", span_of(&self.thin_walled)),
            ("priority", span_of(&self.priority)),
        ];
        refuse_other_fields(&owner, self.kind.get_ref(), &fields, allowed)?;
        Ok(material)
    }
}

fn span_of<T>(field: &Option<Spanned<T>>) -> Option<Range<usize>> {
    field.as_ref().map(Spanned::span)
}

/// Rejects fields that are present but belong to another kind.
fn refuse_other_fields(
    owner: &str,
    kind: &str,
    fields: &[(&str, Option<Range<usize>>)],
    allowed: &[&str],
) -> Checked<()> {
    for (name, span) in fields {
        if let Some(span) = span
            && !allowed.contains(name)
        {
            return invalid(
                span.clone(),
                format!(
                    "{owner}: `{name}` is not a field of kind \"{kind}\" (its fields: {})",
                    allowed.join(", ")
                ),
            );
        }
    }
    Ok(())
}
