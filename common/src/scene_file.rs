//! The scene file format (TOML, documented in `scenes/README.md`) and its validation.
//!
//! Parsing happens in two steps: serde reads the file into the `*File` structs below, which
//! mirror the format and remember where each value was written (`Spanned`); then
//! [`SceneFile::validate`] checks every value and builds a [`Scene`]. Every error names the
//! file, line and column, the field, and what was expected.

use std::collections::BTreeMap;
use std::fmt;
use std::ops::Range;
use std::path::Path;

use glam::Vec3;
use serde::Deserialize;
use toml::Spanned;

use crate::camera::CameraSpec;
use crate::geometry::{Plane, Sphere};
use crate::material::{Checker, Diffuse, Material, MaterialId, Mirror};
use crate::scene::{Background, PointLight, Scene};

/// A scene file that could not be read or is not a valid scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneError {
    /// The file, as the user named it.
    pub path: String,
    /// 1-based line and column of the offending text, when there is one.
    pub location: Option<(usize, usize)>,
    pub message: String,
    /// The offending line with a caret under the value, when there is one.
    pub excerpt: Option<String>,
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.location {
            Some((line, column)) => write!(f, "{}:{line}:{column}: {}", self.path, self.message)?,
            None => write!(f, "{}: {}", self.path, self.message)?,
        }
        if let Some(excerpt) = &self.excerpt {
            write!(f, "\n{excerpt}")?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

impl Scene {
    /// Reads and validates the scene file at `path`.
    pub fn load(path: &Path) -> Result<Scene, SceneError> {
        let name = path.display().to_string();
        let source = std::fs::read_to_string(path).map_err(|err| SceneError {
            path: name.clone(),
            location: None,
            message: format!("cannot read the scene file: {err}"),
            excerpt: None,
        })?;
        Scene::from_toml(&source, &name)
    }

    /// Parses and validates scene text; `name` is what errors call the file.
    pub fn from_toml(source: &str, name: &str) -> Result<Scene, SceneError> {
        let error_at = |span: Option<Range<usize>>, message: String| {
            let (location, excerpt) = match span {
                Some(span) => {
                    let (line, column) = line_and_column(source, span.start);
                    (Some((line, column)), Some(excerpt(source, &span)))
                }
                None => (None, None),
            };
            SceneError {
                path: name.to_string(),
                location,
                message,
                excerpt,
            }
        };
        let file: SceneFile = toml::from_str(source)
            .map_err(|err| error_at(err.span(), err.message().trim_end().to_string()))?;
        file.validate()
            .map_err(|invalid| error_at(Some(invalid.span), invalid.message))
    }
}

/// 1-based line and column (in characters) of byte `offset`.
fn line_and_column(source: &str, offset: usize) -> (usize, usize) {
    let before = &source[..offset.min(source.len())];
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[line_start..].chars().count() + 1)
}

/// The line holding `span`, numbered, with carets under the span.
fn excerpt(source: &str, span: &Range<usize>) -> String {
    let start = span.start.min(source.len());
    let line_start = source[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = source[start..]
        .find('\n')
        .map_or(source.len(), |i| start + i);
    let (line, column) = line_and_column(source, start);
    let text = &source[line_start..line_end];
    let width = source[start..span.end.clamp(start, line_end)]
        .chars()
        .count()
        .max(1);
    let gutter = " ".repeat(line.to_string().len());
    format!(
        "{gutter} |\n{line} | {text}\n{gutter} | {}{}",
        " ".repeat(column - 1),
        "^".repeat(width)
    )
}

/// A value that failed validation, and where it was written.
struct Invalid {
    span: Range<usize>,
    message: String,
}

type Checked<T> = Result<T, Invalid>;

fn invalid<T>(span: Range<usize>, message: String) -> Checked<T> {
    Err(Invalid { span, message })
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    camera: Spanned<CameraFile>,
    background: Option<BackgroundFile>,
    ambient: Option<Spanned<Vec3>>,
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
    position: Spanned<Vec3>,
    look_at: Spanned<Vec3>,
    up: Option<Spanned<Vec3>>,
    vfov: Spanned<f32>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BackgroundFile {
    kind: Spanned<String>,
    color: Option<Spanned<Vec3>>,
    bottom: Option<Spanned<Vec3>>,
    top: Option<Spanned<Vec3>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LightFile {
    position: Spanned<Vec3>,
    intensity: Spanned<Vec3>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SphereFile {
    center: Spanned<Vec3>,
    radius: Spanned<f32>,
    material: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlaneFile {
    point: Spanned<Vec3>,
    normal: Spanned<Vec3>,
    material: Spanned<String>,
}

/// One `[materials.NAME]` table. Every kind's fields are optional here; `validate` checks
/// that a kind has the fields it needs and none that belong to another kind.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MaterialFile {
    kind: Spanned<String>,
    color: Option<Spanned<Vec3>>,
    checker: Option<Spanned<CheckerFile>>,
    tint: Option<Spanned<Vec3>>,
    intensity: Option<Spanned<f32>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CheckerFile {
    color: Spanned<Vec3>,
    size: Spanned<f32>,
}

const MATERIAL_KINDS: &str = "\"diffuse\" or \"mirror\"";
const BACKGROUND_KINDS: &str = "\"constant\" or \"gradient\"";

impl SceneFile {
    fn validate(self) -> Checked<Scene> {
        let camera = self.camera.into_inner().validate()?;
        let background = match self.background {
            Some(background) => background.validate()?,
            None => Background::Gradient {
                bottom: Vec3::ONE,
                top: Vec3::new(0.5, 0.7, 1.0),
            },
        };
        let ambient = match &self.ambient {
            Some(ambient) => color(ambient, "ambient", f32::INFINITY)?,
            None => Vec3::splat(0.1),
        };

        let mut material_names = Vec::new();
        let mut materials = Vec::new();
        for (name, material) in self.materials {
            materials.push(material.validate(&name)?);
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
                position: finite(&light.position, &format!("{owner}: position"))?,
                intensity: color(
                    &light.intensity,
                    &format!("{owner}: intensity"),
                    f32::INFINITY,
                )?,
            });
        }
        let mut spheres = Vec::new();
        for (i, sphere) in self.spheres.iter().enumerate() {
            let owner = format!("sphere #{}", i + 1);
            spheres.push(Sphere {
                center: finite(&sphere.center, &format!("{owner}: center"))?,
                radius: positive(&sphere.radius, &format!("{owner}: radius"))?,
                material: material_id(&sphere.material, &owner)?,
            });
        }
        let mut planes = Vec::new();
        for (i, plane) in self.planes.iter().enumerate() {
            let owner = format!("plane #{}", i + 1);
            planes.push(Plane {
                point: finite(&plane.point, &format!("{owner}: point"))?,
                normal: direction(&plane.normal, &format!("{owner}: normal"))?,
                material: material_id(&plane.material, &owner)?,
            });
        }
        Ok(Scene {
            camera,
            background,
            ambient,
            lights,
            spheres,
            planes,
            materials,
            material_names,
        })
    }
}

impl CameraFile {
    fn validate(self) -> Checked<CameraSpec> {
        let position = finite(&self.position, "camera: position")?;
        let look_at = finite(&self.look_at, "camera: look_at")?;
        let up = match &self.up {
            Some(up) => direction(up, "camera: up")?,
            None => Vec3::Y,
        };
        let vfov = *self.vfov.get_ref();
        if !(vfov > 0.0 && vfov < 180.0) {
            return invalid(
                self.vfov.span(),
                format!("camera: vfov must be in (0, 180) degrees, found {vfov}"),
            );
        }
        let forward = look_at - position;
        if forward.length_squared() == 0.0 {
            return invalid(
                self.look_at.span(),
                "camera: look_at must differ from position".to_string(),
            );
        }
        if forward.normalize().cross(up).length() < 1.0e-4 {
            let span = self.up.as_ref().unwrap_or(&self.look_at).span();
            return invalid(
                span,
                format!(
                    "camera: up {up} is parallel to the view direction; \
                     choose an up that is not (default [0, 1, 0])"
                ),
            );
        }
        Ok(CameraSpec {
            position,
            look_at,
            up,
            vfov,
        })
    }
}

impl BackgroundFile {
    fn validate(self) -> Checked<Background> {
        let required = |field: &Option<Spanned<Vec3>>, name: &str| -> Checked<Vec3> {
            match field {
                Some(value) => color(value, &format!("background: {name}"), f32::INFINITY),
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
        ];
        refuse_other_fields("background", self.kind.get_ref(), &fields, allowed)?;
        Ok(background)
    }
}

impl MaterialFile {
    fn validate(self, name: &str) -> Checked<Material> {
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
                            size: positive(&checker.size, &format!("{owner}: checker.size"))?,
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
                                     reflect more light than it receives), found {intensity}"
                                ),
                            );
                        }
                        intensity
                    }
                    None => 1.0,
                };
                (
                    Material::Mirror(Mirror { tint, intensity }),
                    &["tint", "intensity"],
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

fn finite(value: &Spanned<Vec3>, what: &str) -> Checked<Vec3> {
    let v = *value.get_ref();
    if v.is_finite() {
        Ok(v)
    } else {
        invalid(
            value.span(),
            format!("{what} must be three finite numbers, found {v}"),
        )
    }
}

/// A non-zero, finite vector, returned normalised.
fn direction(value: &Spanned<Vec3>, what: &str) -> Checked<Vec3> {
    let v = finite(value, what)?;
    let length = v.length();
    if length > 0.0 && length.is_finite() {
        Ok(v / length)
    } else {
        invalid(
            value.span(),
            format!("{what} must be a non-zero direction, found {v}"),
        )
    }
}

/// An RGB triple with every channel in `[0, max]`.
fn color(value: &Spanned<Vec3>, what: &str, max: f32) -> Checked<Vec3> {
    let v = *value.get_ref();
    let in_range = |c: f32| (0.0..=max).contains(&c) && c.is_finite();
    if v.to_array().into_iter().all(in_range) {
        Ok(v)
    } else {
        let range = if max.is_finite() {
            format!("in [0, {max}]")
        } else {
            "finite and >= 0".to_string()
        };
        invalid(
            value.span(),
            format!("{what} must be an RGB colour with channels {range}, found {v}"),
        )
    }
}

fn positive(value: &Spanned<f32>, what: &str) -> Checked<f32> {
    let v = *value.get_ref();
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        invalid(
            value.span(),
            format!("{what} must be a finite number > 0, found {v}"),
        )
    }
}
