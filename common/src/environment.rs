//! An environment map: the radiance arriving from every direction, stored as an
//! equirectangular (latitude–longitude) image, for glass and mirrors to bend and reflect.
//!
//! Mapping (+Y up, the one the common renderers use): for a unit direction `d`,
//! `u = atan2(d.x, −d.z) / 2π`, wrapped into [0, 1), and `v = acos(d.y) / π`. So the image's
//! top row is straight up and its bottom row straight down; going right from its left edge the
//! columns look along −Z, +X (a quarter across), +Z (the centre), −X (three quarters) and back
//! to −Z at the right edge. Texel `(i, j)` is centred at `((i + ½)/W, (j + ½)/H)`,
//! and lookups filter bilinearly, wrapping around in `u` and clamping in `v`.

use std::path::Path;
use std::sync::LazyLock;

use anyhow::{Context, Result, bail};
use glam::Vec3;
use image::{DynamicImage, ImageError, ImageReader, Limits};

/// The largest environment map accepted, in texels (16384 × 8192, the size of the published
/// "16K" skies: 1.5 GiB as the floats the workbook keeps).
pub const MAX_TEXELS: u64 = 16384 * 8192;

/// The most memory the image decoder may ask for: the largest map as four 32-bit float
/// channels (an EXR with alpha, 2 GiB), and room for the decoder's own buffers. The decoder's
/// default, 512 MiB, would refuse a 16K EXR long before [`MAX_TEXELS`].
pub const MAX_DECODE_BYTES: u64 = MAX_TEXELS * 16 + (512 << 20);

/// A latitude–longitude image of linear RGB radiance.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentMap {
    width: u32,
    height: u32,
    /// Row-major, top row (straight up) first; linear radiance, three floats a texel, each
    /// finite and not negative.
    texels: Vec<f32>,
    /// The texel with the largest channel: its column, row and that channel.
    brightest: (u32, u32, f32),
}

impl EnvironmentMap {
    /// A map from linear texels, row-major, top row first.
    ///
    /// # Errors
    /// When the size is zero or does not match the texels, or a texel is not a finite number
    /// (a negative one is read as 0, as [`EnvironmentMap::load`] does, with no warning).
    pub fn new(width: u32, height: u32, texels: Vec<Vec3>) -> Result<Self> {
        if width == 0 || height == 0 || texels.len() as u64 != width as u64 * height as u64 {
            bail!(
                "an environment map needs width x height texels, got {} for {width} x {height}",
                texels.len()
            );
        }
        let floats = texels.iter().flat_map(|t| t.to_array()).collect();
        Self::from_floats(width, height, floats).map(|(map, _)| map)
    }

    /// A map from `width × height × 3` linear floats, checked: the first texel that is NaN
    /// or infinite is an error naming it; negative channels become 0, and how many there were,
    /// with the first, is handed back.
    fn from_floats(
        width: u32,
        height: u32,
        mut texels: Vec<f32>,
    ) -> Result<(Self, Option<Negatives>)> {
        let mut brightest = (0, 0, 0.0f32);
        let mut negatives: Option<Negatives> = None;
        let place = |i: usize| {
            (
                (i as u64 % width as u64) as u32,
                (i as u64 / width as u64) as u32,
            )
        };
        for (i, texel) in texels.chunks_exact_mut(3).enumerate() {
            for channel in texel.iter_mut() {
                if !channel.is_finite() {
                    let (column, row) = place(i);
                    bail!(
                        "texel (column {column}, row {row}) is {channel}: every texel must be a \
                         finite number"
                    );
                }
                if *channel < 0.0 {
                    let seen = negatives.get_or_insert(Negatives {
                        count: 0,
                        first: (place(i).0, place(i).1, *channel),
                    });
                    seen.count += 1;
                    *channel = 0.0;
                }
                // Among equal channels the first is kept; `>=` would keep the last, the same
                // value, named at another place: nothing else reads which.
                if *channel > brightest.2 {
                    brightest = (place(i).0, place(i).1, *channel);
                }
            }
        }
        let map = EnvironmentMap {
            width,
            height,
            texels,
            brightest,
        };
        Ok((map, negatives))
    }

    /// Reads an image file: OpenEXR and Radiance HDR hold linear radiance; PNG holds sRGB,
    /// which is decoded to linear. A texel that is NaN or infinite is an error that names it;
    /// negative channels (which some HDR tools leave near black) are read as 0, with a
    /// warning on stderr. The map is converted in the decoder's own buffer where it can be
    /// (32-bit float images), so a map costs about its own size in memory, not twice it.
    pub fn load(path: &Path) -> Result<Self> {
        let metadata = std::fs::metadata(path).context("cannot read it")?;
        if !metadata.is_file() {
            bail!("it is not a regular file");
        }
        let reader = || -> Result<ImageReader<_>> {
            let mut reader = ImageReader::open(path)
                .context("cannot open it")?
                .with_guessed_format()
                .context("cannot read it")?;
            let mut limits = Limits::default();
            limits.max_image_width = Some(MAX_TEXELS as u32);
            limits.max_image_height = Some(MAX_TEXELS as u32);
            limits.max_alloc = Some(MAX_DECODE_BYTES);
            reader.limits(limits);
            Ok(reader)
        };
        let (width, height) = reader()?
            .into_dimensions()
            .context("not an image in a format the workbook reads (EXR, HDR or PNG)")?;
        check_size(width, height)?;
        let image = reader()?.decode().map_err(|err| match err {
            ImageError::Limits(_) => anyhow::anyhow!(
                "decoding it would take more than {} MiB, the most a map of {MAX_TEXELS} \
                 texels (16384 x 8192) needs: {err}",
                MAX_DECODE_BYTES >> 20
            ),
            err => anyhow::Error::new(err).context("cannot decode it (EXR, HDR or PNG expected)"),
        })?;
        let floats = linear_floats(image);
        let (map, negatives) = Self::from_floats(width, height, floats)?;
        if let Some(Negatives { count, first }) = negatives {
            crate::note!(
                "warning: {}: {count} texel channel(s) below 0 read as 0 (the first at column \
                 {}, row {}: {})",
                path.display(),
                first.0,
                first.1,
                first.2
            );
        }
        Ok(map)
    }

    /// The texel with the largest channel: `(column, row, channel)`.
    pub fn brightest(&self) -> (u32, u32, f32) {
        self.brightest
    }

    /// The image coordinates `(u, v)` of unit direction `dir`, each in [0, 1].
    pub fn uv(dir: Vec3) -> (f32, f32) {
        // In [0, 1]: `rem_euclid` adds 1 to the negative half.
        let u = (dir.x.atan2(-dir.z) / std::f32::consts::TAU).rem_euclid(1.0);
        // `u` can round up to exactly 1 just below zero; 1 and 0 are the same meridian.
        let u = if u >= 1.0 { 0.0 } else { u };
        let v = dir.y.clamp(-1.0, 1.0).acos() / std::f32::consts::PI;
        (u, v)
    }

    /// Radiance arriving along a ray travelling in unit direction `dir`, filtered bilinearly.
    pub fn radiance(&self, dir: Vec3) -> Vec3 {
        let (u, v) = Self::uv(dir);
        if !(u.is_finite() && v.is_finite()) {
            return Vec3::ZERO; // a NaN direction sees nothing, rather than a texel at random
        }
        // Continuous texel coordinates, with texel centres at integers.
        let x = u * self.width as f32 - 0.5;
        // Clamped at the top; at the bottom `row` clamps the texel index instead.
        let y = (v * self.height as f32 - 0.5).max(0.0);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let w = self.width as i64;
        let column = |i: i64| i.rem_euclid(w) as u32;
        let row = |j: f32| (j as u32).min(self.height - 1);
        let (c0, c1) = (column(x0 as i64), column(x0 as i64 + 1));
        let (r0, r1) = (row(y0), row(y0 + 1.0));
        let top = self.texel(c0, r0).lerp(self.texel(c1, r0), fx);
        let bottom = self.texel(c0, r1).lerp(self.texel(c1, r1), fx);
        top.lerp(bottom, fy)
    }

    fn texel(&self, column: u32, row: u32) -> Vec3 {
        let i = 3 * (row as usize * self.width as usize + column as usize);
        Vec3::from_slice(&self.texels[i..i + 3])
    }
}

/// How many texel channels were negative, and the first: `(column, row, value)`.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Negatives {
    count: u64,
    first: (u32, u32, f32),
}

/// A decoded image as three linear floats a texel, top row first. A 32-bit float image (EXR,
/// HDR) is linear already and becomes the floats in its own buffer (an alpha channel is
/// squeezed out in place); any other is sRGB and is decoded through a table, into one new
/// buffer, while the smaller integer image is still held.
fn linear_floats(image: DynamicImage) -> Vec<f32> {
    match image {
        DynamicImage::ImageRgb32F(image) => image.into_raw(),
        DynamicImage::ImageRgba32F(image) => {
            let mut floats = image.into_raw();
            let texels = floats.len() / 4;
            for i in 0..texels {
                floats.copy_within(4 * i..4 * i + 3, 3 * i);
            }
            floats.truncate(3 * texels);
            floats.shrink_to_fit();
            floats
        }
        DynamicImage::ImageLuma8(image) => srgb_floats(image.as_raw(), 1, &SRGB8),
        DynamicImage::ImageLumaA8(image) => srgb_floats(image.as_raw(), 2, &SRGB8),
        DynamicImage::ImageRgb8(image) => srgb_floats(image.as_raw(), 3, &SRGB8),
        DynamicImage::ImageRgba8(image) => srgb_floats(image.as_raw(), 4, &SRGB8),
        DynamicImage::ImageLuma16(image) => srgb_floats(image.as_raw(), 1, &SRGB16),
        DynamicImage::ImageLumaA16(image) => srgb_floats(image.as_raw(), 2, &SRGB16),
        DynamicImage::ImageRgb16(image) => srgb_floats(image.as_raw(), 3, &SRGB16),
        DynamicImage::ImageRgba16(image) => srgb_floats(image.as_raw(), 4, &SRGB16),
        // A layout a future decoder might add: converted the simple way.
        other => srgb_floats(other.to_rgb16().as_raw(), 3, &SRGB16),
    }
}

/// sRGB-encoded samples, `channels` a texel (grey, grey and alpha, RGB, RGBA), as linear RGB
/// floats through `table` (the linear value of every code).
fn srgb_floats<T: Copy + Into<usize>>(samples: &[T], channels: usize, table: &[f32]) -> Vec<f32> {
    let linear = |sample: T| table[sample.into()];
    let mut floats = Vec::with_capacity(samples.len() / channels * 3);
    for texel in samples.chunks_exact(channels) {
        if channels < 3 {
            floats.extend([linear(texel[0]); 3]);
        } else {
            floats.extend(texel[..3].iter().map(|&sample| linear(sample)));
        }
    }
    floats
}

/// The linear value of every 8-bit sRGB code.
static SRGB8: LazyLock<Vec<f32>> = LazyLock::new(|| {
    (0..=255u16)
        .map(|code| srgb_decode(code as f32 / 255.0))
        .collect()
});
/// The linear value of every 16-bit sRGB code.
static SRGB16: LazyLock<Vec<f32>> = LazyLock::new(|| {
    (0..=65535u32)
        .map(|code| srgb_decode(code as f32 / 65535.0))
        .collect()
});

/// Refuses images with no texel (a header may say `-Y 0 +X 0`: nothing to look up) or over
/// [`MAX_TEXELS`], before they are decoded.
fn check_size(width: u32, height: u32) -> Result<()> {
    if width == 0 || height == 0 {
        bail!("it is {width} x {height} texels; a map needs at least 1 x 1");
    }
    if width as u64 * height as u64 > MAX_TEXELS {
        bail!("it is {width} x {height} texels; at most {MAX_TEXELS} (16384 x 8192)");
    }
    Ok(())
}

/// The sRGB transfer curve, inverted: an encoded value in [0, 1] to linear.
pub fn srgb_decode(encoded: f32) -> f32 {
    if encoded <= 0.04045 {
        encoded / 12.92
    } else {
        ((encoded + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn directions_map_to_the_documented_places() {
        let close =
            |a: (f32, f32), b: (f32, f32)| (a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-6;
        assert!(close(EnvironmentMap::uv(-Vec3::Z), (0.0, 0.5)));
        assert!(close(EnvironmentMap::uv(Vec3::X), (0.25, 0.5)));
        assert!(close(EnvironmentMap::uv(Vec3::Z), (0.5, 0.5)));
        assert!(close(EnvironmentMap::uv(-Vec3::X), (0.75, 0.5)));
        assert_eq!(EnvironmentMap::uv(Vec3::Y).1, 0.0);
        assert_eq!(EnvironmentMap::uv(-Vec3::Y).1, 1.0);
        // Just to the -X side of -Z wraps to just below 1, never to 1 itself.
        let (u, _) = EnvironmentMap::uv(Vec3::new(-1.0e-7, 0.0, -1.0).normalize());
        assert!((0.0..1.0).contains(&u), "{u}");
    }

    /// A 4 × 2 map: each texel its own value, so each lookup can be checked by hand.
    fn map() -> EnvironmentMap {
        let texels = (0..8).map(|i| Vec3::splat(i as f32)).collect();
        EnvironmentMap::new(4, 2, texels).unwrap()
    }

    fn direction(u: f32, v: f32) -> Vec3 {
        // The inverse of `uv`.
        let (phi, theta) = (u * std::f32::consts::TAU, v * std::f32::consts::PI);
        Vec3::new(
            theta.sin() * phi.sin(),
            theta.cos(),
            -theta.sin() * phi.cos(),
        )
    }

    #[test]
    fn texel_centres_give_the_texel_and_midpoints_blend() {
        let map = map();
        // Texel (1, 0) is centred at u = 1.5/4, v = 0.5/2.
        let centre = map.radiance(direction(1.5 / 4.0, 0.25));
        assert!((centre.x - 1.0).abs() < 1e-4, "{centre}");
        // Half way between texels (1, 0) and (2, 0).
        let between = map.radiance(direction(2.0 / 4.0, 0.25));
        assert!((between.x - 1.5).abs() < 1e-4, "{between}");
        // Half way between rows: texels (1, 0) = 1 and (1, 1) = 5.
        let rows = map.radiance(direction(1.5 / 4.0, 0.5));
        assert!((rows.x - 3.0).abs() < 1e-4, "{rows}");
    }

    #[test]
    fn rows_below_the_first_blend_by_their_own_fraction() {
        // One column, four rows: 0, 1, 2, 3 from the top.
        let texels = (0..4).map(|i| Vec3::splat(i as f32)).collect();
        let map = EnvironmentMap::new(1, 4, texels).unwrap();
        // A quarter of the way from the centre of row 1 to that of row 2.
        let between = map.radiance(direction(0.5, 1.75 / 4.0));
        assert!((between.x - 1.25).abs() < 1e-4, "{between}");
        // Below the last row's centre, the last row.
        let bottom = map.radiance(direction(0.5, 3.9 / 4.0));
        assert!((bottom.x - 3.0).abs() < 1e-6, "{bottom}");
    }

    #[test]
    fn lookups_wrap_around_in_u_and_clamp_in_v() {
        let map = map();
        // u = 0 is half way between the last column (3) and the first (0).
        let seam = map.radiance(direction(0.0, 0.25));
        assert!((seam.x - 1.5).abs() < 1e-4, "{seam}");
        // Straight up is the top row, averaged along its seam position.
        let up = map.radiance(Vec3::Y);
        assert!((0.0..=3.0).contains(&up.x), "{up}");
        let down = map.radiance(-Vec3::Y);
        assert!((4.0..=7.0).contains(&down.x), "{down}");
        assert_eq!(map.radiance(Vec3::NAN), Vec3::ZERO);
        // Only the height unknown: still nothing, not the top row.
        assert_eq!(map.radiance(Vec3::new(1.0, f32::NAN, 0.0)), Vec3::ZERO);
    }

    #[test]
    fn the_size_cap_is_16384_by_8192_texels() {
        assert_eq!(MAX_TEXELS, 134_217_728);
        assert!(check_size(16384, 8192).is_ok());
        assert!(check_size(8192, 16384).is_ok());
        assert!(check_size(16385, 8192).is_err());
        assert!(check_size(u32::MAX, 2).is_err());
    }

    /// PNG texels are sRGB and come out linear; EXR texels are linear and stay as they are.
    #[test]
    fn png_is_decoded_from_srgb_and_exr_is_kept_linear() {
        let dir = std::env::temp_dir().join(format!("workbook-env-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let png = dir.join("grey.png");
        image::RgbImage::from_pixel(2, 1, image::Rgb([128, 128, 128]))
            .save(&png)
            .unwrap();
        let map = EnvironmentMap::load(&png).unwrap();
        assert!((map.radiance(Vec3::X).x - 0.2159).abs() < 1e-4);
        let exr = dir.join("grey.exr");
        image::Rgb32FImage::from_pixel(2, 1, image::Rgb([0.5, 2.0, 0.25]))
            .save(&exr)
            .unwrap();
        let map = EnvironmentMap::load(&exr).unwrap();
        assert_eq!(map.radiance(Vec3::X), Vec3::new(0.5, 2.0, 0.25));
        assert!(
            EnvironmentMap::load(&dir).is_err(),
            "a folder is not an image"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn texels_are_checked_one_by_one_and_their_place_named() {
        // 3 x 2 texels: (column 2, row 1) is the sixth.
        let mut floats = vec![0.5f32; 18];
        floats[3 * 5 + 1] = f32::NAN;
        let err = EnvironmentMap::from_floats(3, 2, floats.clone()).unwrap_err();
        assert_eq!(
            err.to_string(),
            "texel (column 2, row 1) is NaN: every texel must be a finite number"
        );
        floats[3 * 5 + 1] = 0.5;
        floats[3 * 4] = f32::NEG_INFINITY; // (column 1, row 1)
        let err = EnvironmentMap::from_floats(3, 2, floats.clone()).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("texel (column 1, row 1) is -inf"),
            "{err}"
        );
        // Negative channels: counted, the first one kept with its place, each read as 0; zero
        // and -0 are not negative.
        floats[3 * 4] = 0.0;
        floats[3 * 2 + 2] = -0.25; // (column 2, row 0)
        floats[3 * 3] = -1.0; // (column 0, row 1)
        floats[3 * 3 + 1] = -0.0;
        floats[3] = 7.0; // (column 1, row 0): the brightest
        let (map, negatives) = EnvironmentMap::from_floats(3, 2, floats).unwrap();
        assert_eq!(
            negatives,
            Some(Negatives {
                count: 2,
                first: (2, 0, -0.25)
            })
        );
        assert_eq!(map.texel(2, 0), Vec3::new(0.5, 0.5, 0.0));
        assert_eq!(map.texel(0, 1), Vec3::new(0.0, 0.0, 0.5));
        assert_eq!(map.brightest(), (1, 0, 7.0));
        let clean = EnvironmentMap::from_floats(1, 1, vec![0.0, 0.0, 0.0]).unwrap();
        assert_eq!(clean.1, None, "zeros are not negative");
    }

    #[test]
    fn the_decoder_may_hold_the_largest_map_with_alpha() {
        assert_eq!(MAX_DECODE_BYTES, 16384 * 8192 * 16 + 512 * 1024 * 1024);
    }

    #[test]
    fn every_layout_a_decoder_gives_becomes_three_linear_floats_a_texel() {
        let linear = |code: u8| srgb_decode(code as f32 / 255.0);
        // Grey, grey with alpha, RGB and RGBA, 8-bit: the alpha is dropped, grey is tripled.
        let grey = linear(128);
        assert_eq!(
            srgb_floats(&[128u8, 0], 1, &SRGB8),
            vec![grey, grey, grey, 0.0, 0.0, 0.0]
        );
        assert_eq!(
            srgb_floats(&[255u8, 9, 0, 9], 2, &SRGB8),
            vec![1.0, 1.0, 1.0, 0.0, 0.0, 0.0]
        );
        assert_eq!(
            srgb_floats(&[0u8, 128, 255, 1, 2, 3, 4, 5], 4, &SRGB8)[..3],
            [0.0, linear(128), 1.0]
        );
        assert_eq!(
            srgb_floats(&[10u8, 20, 30], 3, &SRGB8),
            vec![linear(10), linear(20), linear(30)]
        );
        // 16-bit codes through their own table.
        let half = srgb_decode(32768.0 / 65535.0);
        assert_eq!(
            srgb_floats(&[32768u16, 65535, 0], 3, &SRGB16),
            vec![half, 1.0, 0.0]
        );
        // Float images are linear already; an alpha channel is squeezed out in place.
        let rgba =
            image::Rgba32FImage::from_raw(2, 1, vec![1.0, 2.0, 3.0, 0.5, 4.0, 5.0, 6.0, 0.5])
                .unwrap();
        assert_eq!(
            linear_floats(DynamicImage::ImageRgba32F(rgba)),
            vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
        );
        let rgb = image::Rgb32FImage::from_raw(1, 1, vec![7.0, 8.0, 9.0]).unwrap();
        assert_eq!(
            linear_floats(DynamicImage::ImageRgb32F(rgb)),
            vec![7.0, 8.0, 9.0]
        );
        let luma16 =
            image::ImageBuffer::<image::Luma<u16>, _>::from_raw(1, 1, vec![65535u16]).unwrap();
        assert_eq!(
            linear_floats(DynamicImage::ImageLuma16(luma16)),
            vec![1.0, 1.0, 1.0]
        );
    }

    #[test]
    fn wrong_sizes_are_refused() {
        assert!(EnvironmentMap::new(0, 1, vec![]).is_err());
        assert!(EnvironmentMap::new(1, 0, vec![]).is_err());
        for (width, height) in [(0, 0), (0, 3), (3, 0)] {
            let refused = check_size(width, height).unwrap_err().to_string();
            assert!(refused.contains("at least 1 x 1"), "{refused}");
        }
        assert!(check_size(1, 1).is_ok());
        assert!(check_size(16384, 8192).is_ok());
        assert!(check_size(16384, 8193).is_err());
        assert!(EnvironmentMap::new(2, 2, vec![Vec3::ONE; 3]).is_err());
    }

    #[test]
    fn srgb_decoding_inverts_the_encoding() {
        assert_eq!(srgb_decode(0.0), 0.0);
        assert!((srgb_decode(1.0) - 1.0).abs() < 1e-6);
        // sRGB 128/255 is linear 0.2159.
        assert!((srgb_decode(128.0 / 255.0) - 0.2159).abs() < 1e-4);
        assert!((srgb_decode(0.04) - 0.04 / 12.92).abs() < 1e-9);
    }
}
