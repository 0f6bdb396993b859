//! Turning radiance into pictures: sRGB PNG for people, linear OpenEXR for measurements, and
//! atomic writes so a crash never leaves half a file.

use std::io::{Cursor, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use glam::Vec3;
use image::{ImageFormat, Rgb32FImage, RgbImage};

use crate::render::Frame;

/// What a pixel that is NaN or infinite shows as: loud green, so it cannot pass for a colour
/// of the scene.
pub const NAN_COLOR: [u8; 3] = [0, 255, 0];
/// What a pixel with self-intersection shows as when acne is highlighted.
pub const ACNE_COLOR: [u8; 3] = [255, 0, 255];

/// The output file types, chosen by extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputFormat {
    /// 8-bit sRGB, clamped: what a person looks at.
    Png,
    /// 32-bit float linear radiance, unclamped: what a measurement wants.
    Exr,
}

impl OutputFormat {
    /// The format for `path`'s extension, or an error naming the ones supported.
    pub fn from_path(path: &Path) -> Result<Self> {
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("png") => Ok(OutputFormat::Png),
            Some("exr") => Ok(OutputFormat::Exr),
            _ => bail!(
                "cannot write {}: the output must end in .png or .exr",
                path.display()
            ),
        }
    }
}

/// Checks, before any work is done, that `path` can be an output file: a `.png` or `.exr`
/// name, not an existing folder, in a folder that is not a file. (Other failures, such as a
/// full disk, only show when writing.)
pub fn check_output_path(path: &Path) -> Result<OutputFormat> {
    let format = OutputFormat::from_path(path)?;
    if path.is_dir() {
        bail!("cannot write {}: it is a folder", path.display());
    }
    let parent = parent_dir(path);
    if parent.exists() && !parent.is_dir() {
        bail!(
            "cannot write {}: {} is a file, not a folder",
            path.display(),
            parent.display()
        );
    }
    Ok(format)
}

/// The folder `path` is in (`.` for a bare file name).
pub fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Encodes a linear value in [0, 1] with the sRGB transfer curve, to 8 bits.
pub fn srgb_encode(linear: f32) -> u8 {
    let c = linear.clamp(0.0, 1.0);
    let encoded = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (encoded * 255.0 + 0.5) as u8
}

/// The sRGB colour a person sees for linear radiance `radiance`.
pub fn display_color(radiance: Vec3) -> [u8; 3] {
    if !radiance.is_finite() {
        return NAN_COLOR;
    }
    [
        srgb_encode(radiance.x),
        srgb_encode(radiance.y),
        srgb_encode(radiance.z),
    ]
}

/// The frame as 8-bit sRGB; with `show_acne`, pixels with self-intersection in [`ACNE_COLOR`].
pub fn to_rgb8(frame: &Frame, show_acne: bool) -> RgbImage {
    let mut image = RgbImage::new(frame.width, frame.height);
    for (i, pixel) in image.pixels_mut().enumerate() {
        pixel.0 = if show_acne && frame.acne[i] {
            ACNE_COLOR
        } else {
            display_color(frame.pixels[i])
        };
    }
    image
}

/// Writes `frame` to `path` as PNG or EXR (by extension), atomically.
pub fn write_frame(frame: &Frame, path: &Path, show_acne: bool) -> Result<()> {
    match OutputFormat::from_path(path)? {
        OutputFormat::Png => write_png(&to_rgb8(frame, show_acne), path),
        OutputFormat::Exr => {
            let data = frame.pixels.iter().flat_map(|p| p.to_array()).collect();
            let image = Rgb32FImage::from_raw(frame.width, frame.height, data)
                .context("frame size does not match its pixels")?;
            let mut bytes = Cursor::new(Vec::new());
            image
                .write_to(&mut bytes, ImageFormat::OpenExr)
                .context("cannot encode the EXR image")?;
            write_atomically(path, bytes.get_ref())
        }
    }
}

/// Writes an 8-bit image as PNG, atomically.
pub fn write_png(image: &RgbImage, path: &Path) -> Result<()> {
    let mut bytes = Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, ImageFormat::Png)
        .context("cannot encode the PNG image")?;
    write_atomically(path, bytes.get_ref())
}

/// Writes `bytes` to `path` so that `path` either keeps its old contents or has all of the
/// new ones: the bytes go to a temporary file beside it, which is then renamed over it.
/// Creates the parent folder if needed.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let parent = parent_dir(path);
    std::fs::create_dir_all(&parent)
        .with_context(|| format!("cannot create the folder {}", parent.display()))?;
    let name = path
        .file_name()
        .with_context(|| format!("{} is not a file name", path.display()))?;
    let temporary = parent.join(format!(
        ".{}.{}.partial",
        name.to_string_lossy(),
        std::process::id()
    ));
    let written = std::fs::File::create(&temporary)
        .and_then(|mut file| {
            file.write_all(bytes)?;
            file.sync_all()
        })
        .and_then(|()| std::fs::rename(&temporary, path));
    if let Err(err) = written {
        let _ = std::fs::remove_file(&temporary);
        return Err(err).with_context(|| format!("cannot write {}", path.display()));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn srgb_curve_end_points_and_mid_grey() {
        assert_eq!(srgb_encode(0.0), 0);
        assert_eq!(srgb_encode(1.0), 255);
        assert_eq!(srgb_encode(2.0), 255);
        assert_eq!(srgb_encode(-1.0), 0);
        // sRGB 128 (the classic mid grey) is linear 0.2159.
        assert_eq!(srgb_encode(0.2159), 128);
        assert_eq!(srgb_encode(0.2140), 127);
    }

    #[test]
    fn non_finite_radiance_is_shown_loudly() {
        assert_eq!(display_color(Vec3::new(f32::NAN, 0.0, 0.0)), NAN_COLOR);
        assert_eq!(display_color(Vec3::new(0.0, f32::INFINITY, 0.0)), NAN_COLOR);
    }

    #[test]
    fn unknown_extensions_are_refused() {
        assert!(OutputFormat::from_path(Path::new("a.jpg")).is_err());
        assert!(OutputFormat::from_path(Path::new("a")).is_err());
        assert_eq!(
            OutputFormat::from_path(Path::new("a.EXR")).unwrap(),
            OutputFormat::Exr
        );
    }

    #[test]
    fn atomic_write_leaves_no_temporary_file() {
        let folder = std::env::temp_dir().join(format!("workbook-io-{}", std::process::id()));
        let path = folder.join("x.bin");
        write_atomically(&path, b"first").unwrap();
        write_atomically(&path, b"second").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        let entries: Vec<_> = std::fs::read_dir(&folder).unwrap().collect();
        assert_eq!(entries.len(), 1);
        std::fs::remove_dir_all(&folder).unwrap();
    }
}
