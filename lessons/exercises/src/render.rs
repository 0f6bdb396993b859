//! A lesson rendered twice on its default scene: as the workbook traces it, and with the
//! student's passed functions in place of the workbook's (through the swapped copy of the
//! lesson's tracer), side by side with the heat-map of their difference.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Result, anyhow};
use common::cli::load_scene;
use common::compare::{DIFFER_LEVELS, Difference, Shown, difference, side_by_side};
use common::image_io::write_png;
use common::lesson::{Lesson, default_scene, render_lesson};
use common::render::{RenderSettings, Renderer};
use exercises_shim::swap::{self, Swap};

use crate::functions::Functions;

/// The size the checker renders at: enough to see an artifact, quick on two cores.
pub const SIZE: (u32, u32) = (320, 180);

/// What the two renders of a lesson showed.
pub struct Comparison {
    /// The lesson's package, as `cargo run -p` names it.
    pub package: &'static str,
    /// `--compare`'s numbers, A the workbook's render and B yours.
    pub difference: Difference,
    /// The pixel that differs most (column, row, sRGB levels), where any differs by more
    /// than [`DIFFER_LEVELS`].
    pub worst: Option<(u32, u32, u8)>,
    /// How many calls each swapped-in function answered during the render.
    pub calls: Vec<(Swap, u64)>,
}

/// Renders lesson `lesson` (1 to 6) at `size` with the `swaps` of `functions` in the
/// workbook's place, and writes the workbook's render, that one and their heat-map side by
/// side to `out`.
pub fn compare_lesson(
    lesson: u32,
    functions: &Functions,
    swaps: &[Swap],
    size: (u32, u32),
    out: &Path,
) -> Result<Comparison> {
    use {swapped_lesson01 as s1, swapped_lesson02 as s2, swapped_lesson03 as s3};
    use {swapped_lesson04 as s4, swapped_lesson05 as s5, swapped_lesson06 as s6};
    match lesson {
        1 => compare::<lesson01_mirror::Switches, s1::Switches>(functions, swaps, size, out),
        2 => compare::<lesson02_epsilon::Switches, s2::Switches>(functions, swaps, size, out),
        3 => compare::<lesson03_snell::Switches, s3::Switches>(functions, swaps, size, out),
        4 => compare::<lesson04_tir::Switches, s4::Switches>(functions, swaps, size, out),
        5 => compare::<lesson05_fresnel::Switches, s5::Switches>(functions, swaps, size, out),
        6 => compare::<lesson06_ray_depth::Switches, s6::Switches>(functions, swaps, size, out),
        _ => Err(anyhow!("there is no lesson {lesson:02}")),
    }
}

/// Where the checker writes lesson `lesson`'s picture: `out/exercises_NN.png`.
pub fn picture_path(lesson: u32) -> PathBuf {
    PathBuf::from("out").join(format!("exercises_{lesson:02}.png"))
}

static QUIET_RENDER: AtomicBool = AtomicBool::new(false);

fn compare<W: Lesson + Default, S: Lesson + Default>(
    functions: &Functions,
    swaps: &[Swap],
    (width, height): (u32, u32),
    out: &Path,
) -> Result<Comparison> {
    let scene = load_scene(&default_scene::<W>())?;
    let settings = RenderSettings {
        width,
        height,
        spp: 1,
    };
    let renderer = Renderer::new(None)?;
    let workbook = render_lesson(&W::default(), &scene, settings, &renderer);
    swap::switch_on(functions.stand_ins(), swaps);
    let yours = quiet_everywhere(|| render_lesson(&S::default(), &scene, settings, &renderer));
    let calls = swaps.iter().map(|&s| (s, swap::calls(s))).collect();
    swap::switch_off();
    let yours =
        yours.map_err(|message| anyhow!("your functions panicked in the render: {message}"))?;
    let (a, b) = (Shown::new(&workbook), Shown::new(&yours));
    let difference = difference(&a, &b, "workbook", "yours");
    let picture = side_by_side(
        &a,
        &b,
        &difference,
        ["A: the workbook's", "B: yours", "|A-B|"],
    );
    write_png(&picture, out)?;
    Ok(Comparison {
        package: W::NAME,
        difference,
        worst: worst_pixel(&a, &b),
        calls,
    })
}

/// The pixel whose channels differ most in the two PNGs, when that is more than
/// [`DIFFER_LEVELS`].
fn worst_pixel(a: &Shown, b: &Shown) -> Option<(u32, u32, u8)> {
    let mut worst = None;
    for (x, y, p) in a.srgb.enumerate_pixels() {
        let q = b.srgb.get_pixel(x, y);
        let levels = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
        if levels > DIFFER_LEVELS && worst.is_none_or(|(_, _, most)| levels > most) {
            worst = Some((x, y, levels));
        }
    }
    worst
}

/// Runs `f` with every thread's panics kept off stderr (the render's threads are not this
/// one); a panic comes back as its message.
fn quiet_everywhere<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    static HOOK: std::sync::Once = std::sync::Once::new();
    HOOK.call_once(|| {
        let loud = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET_RENDER.load(Ordering::SeqCst) {
                loud(info);
            }
        }));
    });
    QUIET_RENDER.store(true, Ordering::SeqCst);
    let result = crate::checks::quietly(f);
    QUIET_RENDER.store(false, Ordering::SeqCst);
    result
}
