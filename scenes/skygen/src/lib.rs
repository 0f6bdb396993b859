//! The workbook's sky, an environment map made from a formula so that it can be remade exactly
//! (`scenes/envmaps/sky.hdr` is its output at 512 × 256, written by
//! `cargo run --release -p skygen -- scenes/envmaps/sky.hdr`). A scene asset, not a lesson:
//! lessons 05 and 06 only read the map.
//!
//! Above the horizon a sky darkening from a pale horizon to a deep blue zenith, with a sun disc
//! of radiance 40 (half-angle 2.5°, so it covers a few texels) and a soft glow about it; a band
//! of coloured blocks stands on the horizon, one colour every 30° of azimuth, so a reflection
//! shows which way it looks. Below, a checkered ground (squares of 1 at a depth of 1 under the
//! eye), faded to its average colour towards the horizon, where its squares would be smaller
//! than a texel. All radiance is linear.

use std::io::Cursor;
use std::path::Path;

use anyhow::{Context, Result, bail};
use common::Vec3;
use common::cli::BadInput;
use common::image_io::{srgb_encode, write_atomically};
use common::lesson::display_path;
use image::{ImageFormat, Rgb32FImage, RgbImage};

/// The size `--make-envmap` writes.
pub const SKY_WIDTH: u32 = 512;
pub const SKY_HEIGHT: u32 = 256;

/// Where the sun is: up 25°, towards −Z and a little to −X (behind the default camera's
/// objects, to its left, so glass and the mirror show it).
fn sun_direction() -> Vec3 {
    Vec3::new(-0.35, 0.42, -0.84).normalize()
}

const SUN_RADIANCE: f32 = 40.0;
const SUN_HALF_ANGLE_DEG: f32 = 2.5;

/// The colours of the horizon blocks, one per 30° of azimuth.
const BLOCKS: [Vec3; 6] = [
    Vec3::new(0.8, 0.1, 0.08),
    Vec3::new(0.95, 0.6, 0.05),
    Vec3::new(0.1, 0.55, 0.15),
    Vec3::new(0.1, 0.3, 0.85),
    Vec3::new(0.5, 0.15, 0.6),
    Vec3::new(0.9, 0.9, 0.85),
];

/// The radiance of the sky arriving along unit direction `dir` (travelling along `dir`, the
/// environment's convention: a ray looking up has `dir.y > 0`).
pub fn sky_radiance(dir: Vec3) -> Vec3 {
    let dir = dir.normalize();
    let elevation = dir.y.clamp(-1.0, 1.0).asin().to_degrees();
    if elevation >= 0.0 {
        let azimuth = dir.x.atan2(-dir.z).to_degrees().rem_euclid(360.0);
        // Blocks 12° wide, every 30°, 4°, 7° or 10° high in turn. (Whether an edge itself
        // belongs to a block or to the sky is a set of directions of measure zero.)
        let block = (azimuth / 30.0) as usize;
        let block_height = 4.0 + 3.0 * (block % 3) as f32;
        if elevation < block_height && azimuth.rem_euclid(30.0) < 12.0 {
            return BLOCKS[block % BLOCKS.len()];
        }
        let horizon = Vec3::new(0.85, 0.9, 1.0);
        let zenith = Vec3::new(0.12, 0.3, 0.8);
        let sky = horizon.lerp(zenith, dir.y.powf(0.6));
        let to_sun = dir
            .dot(sun_direction())
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees();
        // (Its rim itself, like the blocks' edges, is a set of directions of measure zero.)
        if to_sun < SUN_HALF_ANGLE_DEG {
            return Vec3::new(1.0, 0.95, 0.85) * SUN_RADIANCE;
        }
        let glow = 1.5 * (-(to_sun - SUN_HALF_ANGLE_DEG) / 6.0).exp();
        return sky + Vec3::new(1.0, 0.85, 0.6) * glow;
    }
    // The ground: where the ray meets the plane one unit below the eye. (A checkerboard's
    // parity is the same mirrored through the eye, and with the two floors subtracted instead
    // of added: those changes are invisible.)
    let depth = -dir.y;
    let point = Vec3::new(dir.x, 0.0, dir.z) / depth;
    let parity = (point.x.floor() as i64 + point.z.floor() as i64) & 1;
    let light = Vec3::new(0.75, 0.72, 0.65);
    let dark = Vec3::new(0.08, 0.12, 0.1);
    let check = if parity == 0 { light } else { dark };
    // At 5° below the horizon a square spans about a texel: fade out before that.
    let fade = ((elevation.abs() - 3.0) / 12.0).clamp(0.0, 1.0);
    (0.5 * (light + dark)).lerp(check, fade)
}

/// The direction at the centre of texel `(i, j)` of a `width × height` map: the inverse of
/// `EnvironmentMap::uv` (`u = atan2(x, −z)/2π`, `v = acos(y)/π`).
pub fn texel_direction(i: u32, j: u32, width: u32, height: u32) -> Vec3 {
    let u = (i as f32 + 0.5) / width as f32;
    let v = (j as f32 + 0.5) / height as f32;
    let (phi, theta) = (u * std::f32::consts::TAU, v * std::f32::consts::PI);
    Vec3::new(
        theta.sin() * phi.sin(),
        theta.cos(),
        -theta.sin() * phi.cos(),
    )
}

/// Writes the sky, [`SKY_WIDTH`] × [`SKY_HEIGHT`], to `path`: `.exr` or `.hdr` keep its
/// linear radiance (the sun at 40), `.png` is 8-bit sRGB, clipped at 1.
pub fn make_envmap(path: &Path) -> Result<()> {
    let extension = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let format = match extension.as_deref() {
        Some("exr") => ImageFormat::OpenExr,
        Some("hdr") => ImageFormat::Hdr,
        Some("png") => ImageFormat::Png,
        _ => {
            return Err(BadInput(format!(
                "--make-envmap: {} must end in .exr, .hdr or .png",
                display_path(path)
            ))
            .into());
        }
    };
    let (width, height) = (SKY_WIDTH, SKY_HEIGHT);
    let mut texels = Vec::with_capacity((width * height * 3) as usize);
    for j in 0..height {
        for i in 0..width {
            texels.extend(sky_radiance(texel_direction(i, j, width, height)).to_array());
        }
    }
    let mut bytes = Cursor::new(Vec::new());
    if format == ImageFormat::Png {
        let encoded = texels.iter().map(|&c| srgb_encode(c)).collect();
        let Some(image) = RgbImage::from_raw(width, height, encoded) else {
            bail!("the sky has the wrong number of texels");
        };
        image.write_to(&mut bytes, format)
    } else {
        let Some(image) = Rgb32FImage::from_raw(width, height, texels) else {
            bail!("the sky has the wrong number of texels");
        };
        image.write_to(&mut bytes, format)
    }
    .context("cannot encode the environment map")?;
    write_atomically(path, bytes.get_ref())?;
    common::note!("skygen: wrote {}", display_path(path));
    Ok(())
}
