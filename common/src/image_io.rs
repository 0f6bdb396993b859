//! Turning radiance into pictures: sRGB PNG for people, linear OpenEXR for measurements, and
//! atomic writes so a crash or an interruption never leaves half a file.

use std::io::{Cursor, Write};
use std::path::{Component, Path, PathBuf};
use std::sync::{LazyLock, Mutex, MutexGuard};

use anyhow::{Context, Result, bail};
use glam::Vec3;
use image::{ImageFormat, Rgb32FImage, RgbImage};
use rayon::prelude::*;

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

/// The longest name (one path component) that Linux file systems accept: 255 bytes (ext4,
/// xfs, btrfs, tmpfs all say `NAME_MAX` = 255).
pub const MAX_NAME_BYTES: usize = 255;

/// Checks, before any work is done, that `path` can be an output file: a `.png` or `.exr`
/// file name (not a path ending in `/`), no name in it longer than [`MAX_NAME_BYTES`], not an
/// existing folder nor a read-only file, in a folder that is not a file and in which files can
/// be created. (Other failures, such as a full disk, only show when writing.)
///
/// An existing output that is a symbolic link is replaced by the new image: the link goes, its
/// target is left alone (the image is renamed into place, and a rename replaces the link).
/// A read-only existing output is refused rather than replaced, since a rename would replace
/// it regardless of its permissions: making it read-only is how one keeps an image.
pub fn check_output_path(path: &Path) -> Result<OutputFormat> {
    if names_a_folder(path) {
        bail!(
            "cannot write {}: a path ending in `/`, `/.` or `/..` names a folder, not a file",
            path.display()
        );
    }
    if let Some(name) = path
        .components()
        .map(Component::as_os_str)
        .find(|name| name.len() > MAX_NAME_BYTES)
    {
        bail!(
            "cannot write {}: the name \"{}\" is {} bytes long, and file systems allow at most \
             {MAX_NAME_BYTES} bytes per name",
            path.display(),
            name.to_string_lossy(),
            name.len()
        );
    }
    let format = OutputFormat::from_path(path)?;
    if path.is_dir() {
        bail!("cannot write {}: it is a folder", path.display());
    }
    if let Ok(existing) = std::fs::symlink_metadata(path)
        && existing.is_file()
        && existing.permissions().readonly()
    {
        bail!(
            "cannot write {}: the file exists and is read-only (make it writable or remove it \
             to replace it)",
            path.display()
        );
    }
    // The folders that do not exist yet are made when writing, inside the nearest one that does.
    let parent = parent_dir(path);
    let existing = parent
        .ancestors()
        .find(|folder| folder.as_os_str().is_empty() || folder.exists())
        .filter(|folder| !folder.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !existing.is_dir() {
        bail!(
            "cannot write {}: {} is a file, not a folder",
            path.display(),
            existing.display()
        );
    }
    // The only sure test of "can files be made here" (permissions, a read-only file system,
    // access rules) is to make one.
    TemporaryFile::create_in(existing).map_err(|err| {
        anyhow::anyhow!(
            "cannot write {}: cannot create files in the folder {} ({err})",
            path.display(),
            existing.display()
        )
    })?;
    Ok(format)
}

/// True when the path as written ends in `/`, `/.` or `/..` (or is `.` or `..`): it can only
/// name a folder. `Path` itself forgets a trailing `/` (`Path::new("x.png/").extension()` is
/// `png`), so this looks at the text.
fn names_a_folder(path: &Path) -> bool {
    let text = path.as_os_str().as_encoded_bytes();
    let last = text.rsplit(|&b| b == b'/').next().unwrap_or_default();
    matches!(last, b"" | b"." | b"..")
}

/// The folder `path` is in (`.` for a bare file name).
pub fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Encodes a linear value in [0, 1] with the sRGB transfer curve, to 8 bits: the formula of
/// IEC 61966-2-1, computed with `powf`. It is the reference that [`srgb_encode_by_table`]
/// reproduces exactly; images are converted with that one, which is several times faster.
pub fn srgb_encode(linear: f32) -> u8 {
    let c = linear.clamp(0.0, 1.0);
    let encoded = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (encoded * 255.0 + 0.5) as u8
}

/// `SRGB_STEPS[k - 1]` is the smallest `f32` that [`srgb_encode`] turns into `k` or more, for
/// `k` in 1..=255; so the 8-bit value of `x` is the number of steps at or below `x`.
///
/// Found by bisection over the bit patterns of the `f32`s in [0, 1] (for non-negative floats
/// the order of the bits is the order of the values), 30 evaluations of the formula per step,
/// 7,650 in all, once per process. That gives exactly the formula's output for every `f32`
/// provided the formula never steps down, which the tests check around every step and across
/// the whole range.
static SRGB_STEPS: LazyLock<[f32; 255]> = LazyLock::new(|| {
    let mut steps = [0.0; 255];
    for (level, step) in (1..=255u8).zip(steps.iter_mut()) {
        // Invariant: srgb_encode(below) < level <= srgb_encode(at).
        let (mut below, mut at) = (0.0f32.to_bits(), 1.0f32.to_bits());
        while at - below > 1 {
            let middle = below + (at - below) / 2;
            if srgb_encode(f32::from_bits(middle)) >= level {
                at = middle;
            } else {
                below = middle;
            }
        }
        *step = f32::from_bits(at);
    }
    steps
});

/// How many equal bins [`srgb_encode_by_table`] splits [0, 1] into: 4096, each narrower than
/// the narrowest gap between two steps (`1 / (12.92 · 255) ≈ 3.0e-4`, at the dark end, where
/// the curve is steepest), so that a bin holds at most one step (a test checks every bin). A
/// power of two, so that `x · 4096` is exact and its integer part is exactly the bin of `x`.
const SRGB_BINS: usize = 4096;

/// What [`srgb_encode_by_table`] looks up.
struct SrgbTable {
    /// [`SRGB_STEPS`], then +∞, so that the step after 255 is never reached.
    steps: [f32; 256],
    /// `bin_start[b]` is the 8-bit value of `b / 4096`, where bin `b` starts.
    bin_start: [u8; SRGB_BINS],
}

static SRGB_TABLE: LazyLock<SrgbTable> = LazyLock::new(|| {
    let mut steps = [f32::INFINITY; 256];
    steps[..255].copy_from_slice(&*SRGB_STEPS);
    let mut bin_start = [0; SRGB_BINS];
    for (bin, level) in bin_start.iter_mut().enumerate() {
        let at = bin as f32 / SRGB_BINS as f32;
        *level = SRGB_STEPS.partition_point(|&step| step <= at) as u8;
    }
    SrgbTable { steps, bin_start }
});

/// [`srgb_encode`] by table, the same 8-bit value for every `f32` (negative and NaN give 0,
/// 1 and above give 255, as the formula's clamp does), without a `powf`: the value where the
/// bin of `linear` starts, plus one if the bin's step (it has at most one) is at or below
/// `linear`. (A binary search of the steps, 8 comparisons, took four times the instructions.)
#[inline]
pub fn srgb_encode_by_table(linear: f32) -> u8 {
    // (`<=` would send 0 here too, where the table also gives 0: an equivalent mutant.)
    if linear.is_nan() || linear < 0.0 {
        return 0;
    }
    if linear >= 1.0 {
        return 255;
    }
    let table = &*SRGB_TABLE;
    // In [0, 4096): the mask changes nothing but spares a bounds check.
    let bin = (linear * SRGB_BINS as f32) as i32 as usize & (SRGB_BINS - 1);
    let level = table.bin_start[bin];
    level + u8::from(table.steps[usize::from(level)] <= linear)
}

/// The sRGB colour a person sees for linear radiance `radiance`.
pub fn display_color(radiance: Vec3) -> [u8; 3] {
    if !radiance.is_finite() {
        return NAN_COLOR;
    }
    [
        srgb_encode_by_table(radiance.x),
        srgb_encode_by_table(radiance.y),
        srgb_encode_by_table(radiance.z),
    ]
}

/// The frame as 8-bit sRGB; with `show_acne`, pixels with self-intersection in [`ACNE_COLOR`].
/// Rows are converted in parallel (on rayon's global pool): on one thread this took about a
/// tenth of a single-core run.
pub fn to_rgb8(frame: &Frame, show_acne: bool) -> RgbImage {
    to_rgb8_exposed(frame, show_acne, 0)
}

/// [`to_rgb8`] with the exposure set `stops` stops up (down when negative): each linear
/// radiance is multiplied by 2^`stops` before the sRGB curve, as a camera's exposure would.
/// At 0 stops the pixels go through unscaled, so the plain conversion is unchanged.
pub fn to_rgb8_exposed(frame: &Frame, show_acne: bool, stops: i32) -> RgbImage {
    let scale = 2.0f32.powi(stops);
    let mut image = RgbImage::new(frame.width, frame.height);
    let row = frame.width as usize;
    image
        .par_chunks_mut(3 * row)
        .zip(frame.pixels.par_chunks(row))
        .zip(frame.acne.par_chunks(row))
        .for_each(|((bytes, pixels), acne)| {
            for ((rgb, &radiance), &acne) in bytes.chunks_exact_mut(3).zip(pixels).zip(acne) {
                rgb.copy_from_slice(&if show_acne && acne {
                    ACNE_COLOR
                } else {
                    // (A NaN stays NaN when scaled: it still shows green.)
                    display_color(if stops == 0 {
                        radiance
                    } else {
                        radiance * scale
                    })
                });
            }
        });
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
    write_atomically(path, &png_bytes(image)?)
}

/// An 8-bit image encoded as PNG.
pub fn png_bytes(image: &RgbImage) -> Result<Vec<u8>> {
    let mut bytes = Cursor::new(Vec::new());
    image
        .write_to(&mut bytes, ImageFormat::Png)
        .context("cannot encode the PNG image")?;
    Ok(bytes.into_inner())
}

/// Writes several files, all or none: each goes to its own temporary file and is synced, and
/// only when every one is on the disk are they renamed into place. A failure before that
/// (a full disk, a folder that refuses) leaves none of them written.
pub fn write_all_atomically(files: &[(PathBuf, Vec<u8>)]) -> Result<()> {
    let mut written = Vec::with_capacity(files.len());
    for (path, bytes) in files {
        let parent = parent_dir(path);
        std::fs::create_dir_all(&parent)
            .with_context(|| format!("cannot create the folder {}", parent.display()))?;
        let temporary = TemporaryFile::create_in(&parent)
            .and_then(|mut temporary| temporary.write_and_sync(bytes).map(|()| temporary))
            .with_context(|| format!("cannot write {}", path.display()))?;
        written.push((path, temporary));
    }
    for (path, mut temporary) in written {
        temporary
            .rename_to(path)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    Ok(())
}

/// Writes `bytes` to `path` so that `path` either keeps its old contents or has all of the
/// new ones: the bytes go to a new temporary file beside it (see [`TemporaryFile`]), are
/// flushed to the disk, and the file is then renamed over `path`. Creates the parent folder if
/// needed. If `path` is a symbolic link, the link is replaced, not its target.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<()> {
    let parent = parent_dir(path);
    std::fs::create_dir_all(&parent)
        .with_context(|| format!("cannot create the folder {}", parent.display()))?;
    if path.file_name().is_none() {
        bail!("{} is not a file name", path.display());
    }
    let mut temporary = TemporaryFile::create_in(&parent)
        .with_context(|| format!("cannot write {}", path.display()))?;
    temporary
        .write_and_sync(bytes)
        .and_then(|()| temporary.rename_to(path))
        .with_context(|| format!("cannot write {}", path.display()))?;
    // Make the rename itself durable; a folder that cannot be synced loses nothing else.
    if let Ok(folder) = std::fs::File::open(&parent) {
        let _ = folder.sync_all();
    }
    Ok(())
}

/// A temporary file being written: `.XXXXXX.partial` (six random letters and digits) in the
/// output's folder, so that the final rename stays on one file system, and 15 bytes long
/// whatever the output is called, so any legal output name leaves room for it.
///
/// It is created exclusively (`O_EXCL`): an existing file or symbolic link at the chosen name
/// makes creation pick another name instead of opening it, so nothing planted in the folder
/// can redirect the write. While it exists its path is in a process-wide list that
/// [`remove_temporary_files_on_signals`] empties on SIGINT or SIGTERM; dropping it without
/// renaming removes it.
pub struct TemporaryFile {
    file: Option<tempfile::NamedTempFile>,
}

/// Paths of the temporary files of this process that exist now. Creating a file and listing
/// it, and renaming it and unlisting it, each happen under this lock, and the signal handler
/// holds it from removing the files until the process exits: so no file can appear or be
/// renamed in between, and none is missed.
static IN_FLIGHT: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn in_flight() -> MutexGuard<'static, Vec<PathBuf>> {
    // The list stays valid even if a thread panicked while holding it.
    IN_FLIGHT
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}

impl TemporaryFile {
    /// Creates a new, empty temporary file in `folder`, readable like any file the user
    /// creates (mode 0666 less the umask, where `tempfile` alone would give 0600).
    pub fn create_in(folder: &Path) -> std::io::Result<TemporaryFile> {
        let mut builder = tempfile::Builder::new();
        builder.prefix(".").suffix(".partial");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let mut list = in_flight();
        let file = builder.tempfile_in(folder)?;
        list.push(file.path().to_path_buf());
        Ok(TemporaryFile { file: Some(file) })
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        self.file.as_ref().map_or(Path::new(""), |file| file.path())
    }

    /// Writes all of `bytes` and waits until they are on the disk (`fsync`), so that the
    /// rename can never publish a file whose contents a power cut would lose.
    pub fn write_and_sync(&mut self, bytes: &[u8]) -> std::io::Result<()> {
        let Some(file) = self.file.as_mut() else {
            return Err(std::io::Error::other("the temporary file is gone"));
        };
        file.write_all(bytes)?;
        file.as_file().sync_all()
    }

    /// Renames the file to `path` (replacing what is there, a symbolic link included).
    pub fn rename_to(&mut self, path: &Path) -> std::io::Result<()> {
        let Some(file) = self.file.take() else {
            return Err(std::io::Error::other("the temporary file is gone"));
        };
        let mut list = in_flight();
        let temporary = file.path().to_path_buf();
        let renamed = file.persist(path);
        // On failure `persist` hands the file back, and dropping it here removes it.
        list.retain(|p| *p != temporary);
        renamed.map(drop).map_err(|err| err.error)
    }
}

impl Drop for TemporaryFile {
    fn drop(&mut self) {
        if let Some(file) = self.file.take() {
            let mut list = in_flight();
            list.retain(|p| p != file.path());
            drop(file);
        }
    }
}

/// From now on, SIGINT, SIGTERM or SIGHUP remove this process's temporary files and end it
/// at once with exit code 128 + the signal's number (130, 143, 129), as a shell reports a
/// process killed by it. Without this, such a signal ends the process where it stands and a
/// `.partial` file written at that moment stays behind. Call it once, from `main`.
#[cfg(unix)]
pub fn remove_temporary_files_on_signals() -> Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
        .context("cannot watch for signals")?;
    std::thread::Builder::new()
        .name("signals".to_string())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                // Held until exit: no temporary file is created or renamed after this.
                let list = in_flight();
                for path in list.iter() {
                    let _ = std::fs::remove_file(path);
                }
                std::process::exit(128 + signal);
            }
        })
        .context("cannot start the signal thread")?;
    Ok(())
}

/// Elsewhere the system's default handling stays.
#[cfg(not(unix))]
pub fn remove_temporary_files_on_signals() -> Result<()> {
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

    /// +1 stop shows each pixel as twice its radiance, -2 stops as a quarter; 0 stops is the
    /// plain conversion. Acne and NaN keep their colours at any exposure.
    #[test]
    fn exposure_scales_the_linear_radiance_by_powers_of_two() {
        let mut frame = Frame::row(vec![
            Vec3::new(0.1, 0.2, 0.4),
            Vec3::splat(0.3),
            Vec3::new(f32::NAN, 0.0, 0.0),
        ]);
        frame.acne[1] = true;
        let shown = |stops| to_rgb8_exposed(&frame, true, stops);
        assert_eq!(shown(0), to_rgb8(&frame, true));
        assert_eq!(
            shown(1).get_pixel(0, 0).0,
            display_color(Vec3::new(0.2, 0.4, 0.8))
        );
        assert_eq!(
            shown(-2).get_pixel(0, 0).0,
            display_color(Vec3::new(0.025, 0.05, 0.1))
        );
        assert_ne!(shown(1).get_pixel(0, 0), shown(0).get_pixel(0, 0));
        for stops in [-3, 2] {
            assert_eq!(shown(stops).get_pixel(1, 0).0, ACNE_COLOR);
            assert_eq!(shown(stops).get_pixel(2, 0).0, NAN_COLOR);
        }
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

    /// Every `f32` within `ulps` bit patterns of `x`, clipped to [0, 1].
    fn around(x: f32, ulps: u32) -> std::ops::RangeInclusive<u32> {
        let one = 1.0f32.to_bits();
        x.to_bits().saturating_sub(ulps).min(one)..=(x.to_bits() + ulps).min(one)
    }

    #[test]
    fn srgb_formula_never_steps_down_and_the_table_matches_it_near_every_step() {
        let steps = &*SRGB_STEPS;
        assert!(steps.is_sorted(), "{steps:?}");
        // Around each step, around the formula's switch from linear to power, and at both ends.
        let mut checked = 0u32;
        for centre in steps.iter().copied().chain([0.003_130_8, 0.0, 1.0]) {
            let mut previous = 0;
            for bits in around(centre, 1000) {
                let x = f32::from_bits(bits);
                let exact = srgb_encode(x);
                assert!(exact >= previous, "srgb_encode steps down at {x:e}");
                assert_eq!(srgb_encode_by_table(x), exact, "at {x:e}");
                previous = exact;
                checked += 1;
            }
        }
        assert!(checked > 255 * 2000);
        // Each bin of the lookup holds at most one step: the one after its start's value.
        for bin in 0..SRGB_BINS {
            let (start, end) = (bin as f32 / 4096.0, (bin + 1) as f32 / 4096.0);
            let inside = steps
                .iter()
                .filter(|&&step| start < step && step < end)
                .count();
            assert!(inside <= 1, "bin {bin} holds {inside} steps");
        }
        // Each step is where the 8-bit value goes up by exactly one.
        for (k, &step) in steps.iter().enumerate() {
            let below = f32::from_bits(step.to_bits() - 1);
            assert_eq!(srgb_encode(below), k as u8, "below step {}", k + 1);
            assert_eq!(srgb_encode(step), k as u8 + 1, "at step {}", k + 1);
        }
    }

    #[test]
    fn srgb_table_matches_the_formula_across_the_whole_range() {
        // Every 37th f32 in [0, 1]: about 29 million values, every exponent.
        let mut previous = 0;
        for bits in (0..=1.0f32.to_bits()).step_by(37) {
            let x = f32::from_bits(bits);
            let exact = srgb_encode(x);
            assert!(exact >= previous, "srgb_encode steps down at {x:e}");
            assert_eq!(srgb_encode_by_table(x), exact, "at {x:e}");
            previous = exact;
        }
        for x in [
            -0.0,
            -1.0,
            -0.5,
            -0.3,
            -1e-3,
            f32::NEG_INFINITY,
            f32::NAN,
            1.0 + f32::EPSILON,
            2.0,
            f32::INFINITY,
            f32::MIN_POSITIVE,
            f32::from_bits(1),
        ] {
            assert_eq!(srgb_encode_by_table(x), srgb_encode(x), "at {x:e}");
        }
        // Known values, independent of both: sRGB 128 is linear 0.2159 (IEC 61966-2-1).
        assert_eq!(srgb_encode_by_table(0.2159), 128);
        assert_eq!(srgb_encode_by_table(0.2140), 127);
        assert_eq!(srgb_encode_by_table(1.0), 255);
    }

    #[test]
    fn frames_convert_pixel_by_pixel_in_order() {
        // Rows of different values, so a row put in the wrong place shows.
        let (width, height) = (7, 5);
        let pixels: Vec<Vec3> = (0..width * height)
            .map(|i| Vec3::new(i as f32 / 40.0, 1.0 - i as f32 / 40.0, 0.5))
            .collect();
        let mut acne = vec![false; pixels.len()];
        acne[9] = true;
        let frame = Frame {
            width,
            height,
            spp: 1,
            pixels: pixels.clone(),
            acne,
            stats: Default::default(),
            seconds: 1.0,
        };
        for show_acne in [false, true] {
            let image = to_rgb8(&frame, show_acne);
            assert_eq!(image.dimensions(), (width, height));
            for (i, pixel) in image.pixels().enumerate() {
                let expected = if show_acne && i == 9 {
                    ACNE_COLOR
                } else {
                    pixels[i].to_array().map(srgb_encode)
                };
                assert_eq!(pixel.0, expected, "pixel {i}, show_acne {show_acne}");
            }
        }
    }

    #[test]
    fn temporary_files_are_short_hidden_unpredictable_and_in_the_folder() {
        let folder = std::env::temp_dir().join(format!("workbook-tmp-{}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        let a = TemporaryFile::create_in(&folder).unwrap();
        let b = TemporaryFile::create_in(&folder).unwrap();
        for file in [&a, &b] {
            assert_eq!(file.path().parent(), Some(folder.as_path()));
            let name = file.path().file_name().unwrap().to_str().unwrap();
            assert!(
                name.starts_with('.') && name.ends_with(".partial"),
                "{name}"
            );
            assert_eq!(name.len(), 15, "{name}");
            assert!(in_flight().contains(&file.path().to_path_buf()));
        }
        assert_ne!(a.path(), b.path());
        let (a_path, b_path) = (a.path().to_path_buf(), b.path().to_path_buf());
        drop(a);
        assert!(!a_path.exists(), "dropped, it is removed");
        assert!(!in_flight().contains(&a_path) && in_flight().contains(&b_path));
        let mut b = b;
        let renamed = folder.join("renamed.png");
        b.rename_to(&renamed).unwrap();
        assert!(!b_path.exists() && renamed.exists());
        assert!(
            !in_flight().contains(&b_path),
            "renamed, it is no longer listed"
        );
        drop(b);
        assert!(renamed.exists(), "dropping a renamed file keeps it");
        std::fs::remove_dir_all(&folder).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn outputs_are_readable_like_any_new_file() {
        use std::os::unix::fs::PermissionsExt;
        let folder = std::env::temp_dir().join(format!("workbook-mode-{}", std::process::id()));
        let path = folder.join("x.png");
        write_atomically(&path, b"x").unwrap();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        // 0666 less the umask; under any umask that lets others read (the usual 022 or 002).
        // SAFETY: umask only swaps the process's file mode mask and cannot fail.
        let umask = unsafe {
            let umask = libc::umask(0o022);
            libc::umask(umask);
            umask
        };
        assert_eq!(mode, 0o666 & !(umask as u32), "mode {mode:o}");
        std::fs::remove_dir_all(&folder).unwrap();
    }

    #[test]
    fn paths_that_can_only_name_a_folder_are_recognised() {
        for folder in ["x.png/", "a/x.png/", "x.png/.", "x.png/..", ".", "..", "/"] {
            assert!(names_a_folder(Path::new(folder)), "{folder}");
        }
        for file in ["x.png", "a/x.png", ".x.png", "a/..x.png", "a./x.png"] {
            assert!(!names_a_folder(Path::new(file)), "{file}");
        }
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
