//! What a lesson is to the rest of the workbook: a set of switches (parsed from the command
//! line, changed by keys in the window) and a tracer.

use std::borrow::Cow;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64};
use std::sync::{Mutex, OnceLock};

use anyhow::{Context, Result};
use glam::Vec3;

use crate::args::CommonArgs;
use crate::estimate::Extrapolated;
use crate::material::Material;
use crate::ray::Ray;
use crate::render::{
    Budget, CostEstimate, ESTIMATE_BUDGET, Frame, PROGRESS_AFTER, RenderSettings, Renderer,
    TooCostly,
};
use crate::scene::Scene;
use crate::stats::RayStats;
use crate::switch::SwitchSet;

/// One lesson: its switches are the struct itself (declared with [`crate::switches!`], parsed
/// by clap, changed by keys in the window), its concept is `trace`.
pub trait Lesson:
    SwitchSet + clap::Args + clap::FromArgMatches + Clone + Send + Sync + 'static
{
    /// The package name, e.g. `lesson01_mirror`; also names the default output file and the
    /// default scene, `scenes/lesson01_mirror.toml`.
    const NAME: &'static str;
    /// One line saying what the lesson shows.
    const TITLE: &'static str;
    /// The switches of the lesson's own concept: the window names them first wherever it
    /// labels a frame, so that the room reads them before anything else.
    const CONCEPT: &'static [Self::Field] = &[];

    /// The scene as this lesson renders it (lesson 02 scales it); by default, unchanged.
    fn prepare_scene<'a>(&self, scene: &'a Scene) -> Cow<'a, Scene> {
        Cow::Borrowed(scene)
    }

    /// Said once on stderr when a run starts, about the scene as this lesson renders it
    /// (lesson 04 lists the critical angles of its media); by default nothing.
    fn introduce(&self, _scene: &Scene) {}

    /// The switches a window starts with, changed from the command line's where a lesson
    /// teaches better that way (lesson 06 starts by showing in magenta where the depth limit
    /// bites); by default, unchanged. `given(field)` tells whether that switch's flag was set
    /// on the command line (`given(Field::on_depth_exhausted)`): such a switch stays as set.
    fn for_window(&mut self, _given: &dyn Fn(Self::Field) -> bool) {}

    /// The deepest bounce this lesson's switches let a ray tree reach, for a lesson that has a
    /// depth limit (lesson 06); by default `None`. With [`Lesson::with_depth_limit`] it lets a
    /// render too deep to estimate whole be estimated at lower limits, and extrapolated.
    fn depth_limit(&self) -> Option<u32> {
        None
    }

    /// The same switches with every depth limit at most `depth`; `None` (the default) for a
    /// lesson without one.
    fn with_depth_limit(&self, _depth: u32) -> Option<Self> {
        None
    }

    /// The radiance arriving along `ray`: the lesson's whole concept.
    fn trace(&self, scene: &Scene, ray: &Ray, stats: &mut RayStats) -> Vec3;

    /// The lesson's instruments, in its `src/lab/`: their flags, parsed beside the switches,
    /// and what they do instead of a render ([`NoLab`] for a lesson without any).
    type Lab: Lab<Self>;
}

/// A lesson's instruments: measurements, tables and charts that run instead of a render
/// (lesson 02's `--sweep`, lesson 05's `--table` and `--chart`, lesson 06's `--chart`). Their
/// flags are a clap struct of their own, which the command line flattens beside the lesson's
/// switches, so that the tracer a student reads never carries them.
pub trait Lab<L>:
    clap::Args + clap::FromArgMatches + Clone + std::fmt::Debug + Send + Sync + 'static
{
    /// Runs the instrument the flags ask for, with the lesson's switches as given; `None` when
    /// none is asked for, and the lesson renders as usual.
    fn run(&self, lesson: &L, context: &RunContext<'_>) -> Option<Result<()>>;
}

/// The instruments of a lesson that has none: no flags, never runs.
#[derive(clap::Args, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct NoLab {}

impl<L> Lab<L> for NoLab {
    fn run(&self, _lesson: &L, _context: &RunContext<'_>) -> Option<Result<()>> {
        None
    }
}

/// For tests of what surrounds a tracer (keys, labels): makes `$name`, a struct declared
/// with [`crate::switches!`], a lesson called `$id` whose tracer sees nothing (black
/// everywhere), its concept the fields listed.
#[cfg(test)]
macro_rules! dark_lesson {
    ($name:ident, $id:literal $(, concept: [$($field:ident),*])?) => {
        impl $crate::lesson::Lesson for $name {
            const NAME: &'static str = $id;
            const TITLE: &'static str = "a lesson for a test";
            $(const CONCEPT: &'static [Field] = &[$(Field::$field),*];)?
            type Lab = $crate::lesson::NoLab;

            fn trace(
                &self,
                _: &$crate::scene::Scene,
                _: &$crate::ray::Ray,
                _: &mut $crate::stats::RayStats,
            ) -> glam::Vec3 {
                glam::Vec3::ZERO
            }
        }
    };
}
#[cfg(test)]
pub(crate) use dark_lesson;

/// What a lesson draws a material with that it does not teach yet: flat magenta, so that any
/// scene renders in any lesson and the surfaces a later lesson is about stand out.
pub const UNTAUGHT_COLOR: Vec3 = Vec3::new(1.0, 0.0, 1.0);

/// The radiance of a surface whose material lesson `L` does not teach yet: [`UNTAUGHT_COLOR`].
/// Says once per run and material kind, on stderr, which lesson introduces it.
pub fn not_taught_yet<L: Lesson>(material: &Material) -> Vec3 {
    if first_sighting(material.kind()) {
        crate::note!(
            "{}: {} surfaces are drawn flat magenta: {} introduces them",
            L::NAME,
            material.kind(),
            material.introduced_in()
        );
    }
    UNTAUGHT_COLOR
}

/// True the first time it is called with `kind` in this process.
fn first_sighting(kind: &'static str) -> bool {
    static SEEN: Mutex<Vec<&str>> = Mutex::new(Vec::new());
    let Ok(mut seen) = SEEN.lock() else {
        return false;
    };
    if seen.contains(&kind) {
        false
    } else {
        seen.push(kind);
        true
    }
}

/// What a lesson's instruments ([`Lab::run`]) get to work with.
pub struct RunContext<'a> {
    /// The scene file, read only when [`RunContext::scene`] is first asked for (lesson 05's
    /// `--table` needs no scene, and does not read one or its environment map).
    scene_path: PathBuf,
    scene: OnceLock<Scene>,
    pub settings: RenderSettings,
    pub renderer: &'a Renderer,
    /// The shared flags as given (`--out`, `--stats`, ...).
    pub common: &'a CommonArgs,
}

impl<'a> RunContext<'a> {
    /// A context whose scene is read from `scene_path` when first asked for.
    pub fn new(
        scene_path: PathBuf,
        settings: RenderSettings,
        renderer: &'a Renderer,
        common: &'a CommonArgs,
    ) -> Self {
        RunContext {
            scene_path,
            scene: OnceLock::new(),
            settings,
            renderer,
            common,
        }
    }

    /// A context with its scene already at hand.
    pub fn with_scene(
        scene: Scene,
        settings: RenderSettings,
        renderer: &'a Renderer,
        common: &'a CommonArgs,
    ) -> Self {
        RunContext {
            scene_path: PathBuf::new(),
            scene: OnceLock::from(scene),
            settings,
            renderer,
            common,
        }
    }

    /// The scene, read on first use; a bad scene file is bad input.
    pub fn scene(&self) -> Result<&Scene> {
        if let Some(scene) = self.scene.get() {
            return Ok(scene);
        }
        let scene = Scene::load(&self.scene_path)
            .map_err(anyhow::Error::new)
            .context("bad scene")?;
        Ok(self.scene.get_or_init(|| scene))
    }
}

/// Renders `lesson` on `scene` as the lesson prepares it.
pub fn render_lesson<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
) -> Frame {
    let scene = lesson.prepare_scene(scene);
    renderer.render(&scene, settings, |scene, ray, stats| {
        lesson.trace(scene, ray, stats)
    })
}

/// Renders `lesson` on `scene` as [`render_lesson`] does, once an estimate of its cost
/// ([`Renderer::estimate`]) has found it within `max_rays`: past that, it is refused before
/// it starts. A render estimated to take longer than [`PROGRESS_AFTER`] says so first, and
/// its progress is of the rays it casts against the estimate.
pub fn render_lesson_within<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    max_rays: f64,
) -> Result<Frame, TooCostly> {
    let estimate = estimate_within(lesson, scene, settings, renderer, max_rays)?;
    Ok(render_lesson_estimated(
        lesson, scene, settings, renderer, &estimate,
    ))
}

/// [`render_lesson`] of a render estimated to cast `estimate` ([`estimate_lesson`]): its
/// progress is of the rays it casts against the estimate.
pub fn render_lesson_estimated<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    estimate: &CostEstimate,
) -> Frame {
    let scene = lesson.prepare_scene(scene);
    renderer.render_estimated(
        &scene,
        settings,
        |scene, ray, stats| lesson.trace(scene, ray, stats),
        estimate,
    )
}

/// The estimate of what rendering `lesson` will cost ([`Renderer::estimate`]), or why it is
/// refused: past `max_rays`. A render estimated to take longer than [`PROGRESS_AFTER`], or
/// whose estimate ran out of rays, says so on stderr ([`announce`]). [`render_lesson_within`]
/// checks this before it renders; the window, before it plans its previews.
pub fn estimate_within<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    max_rays: f64,
) -> Result<CostEstimate, TooCostly> {
    let estimate = estimate_lesson(lesson, scene, settings, renderer);
    if estimate.rays > max_rays {
        return Err(TooCostly::new(estimate, max_rays));
    }
    announce(&format!("{}: [{}]", L::NAME, lesson.describe()), &estimate);
    Ok(estimate)
}

/// What rendering `lesson` on `scene` (as the lesson prepares it) will cost
/// ([`Renderer::estimate`]), judged and nothing else. Where the estimate runs out of rays and
/// the lesson has a depth limit, it is extrapolated from the lesson at lower limits
/// ([`crate::extrapolate`]).
pub fn estimate_lesson<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
) -> CostEstimate {
    estimate_lesson_within_budget(lesson, scene, settings, renderer, ESTIMATE_BUDGET)
}

/// [`estimate_lesson`] within another `budget` (a test's smaller one, so that a render it
/// can afford to make must be extrapolated).
pub fn estimate_lesson_within_budget<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    budget: Budget,
) -> CostEstimate {
    let estimate_at = |lesson: &L, budget| {
        let prepared = lesson.prepare_scene(scene);
        renderer.estimate_within_budget(
            &prepared,
            settings,
            |scene, ray, stats| lesson.trace(scene, ray, stats),
            budget,
        )
    };
    let estimate = estimate_at(lesson, budget);
    match lesson.depth_limit() {
        Some(depth) if estimate.at_least => {
            crate::extrapolate::extrapolate(depth, estimate, budget, |lower, budget| {
                Some(estimate_at(&lesson.with_depth_limit(lower)?, budget))
            })
        }
        _ => estimate,
    }
}

/// Says on stderr that `what` ("lesson06_ray_depth: [max-depth 63, ...]") will cast
/// `estimate`, when that takes longer than [`PROGRESS_AFTER`], when it was extrapolated from
/// lower depths (it says from which), or when the estimate ran out of rays before it had seen
/// the whole image (its "at least" may then be far short).
pub fn announce(what: &str, estimate: &CostEstimate) {
    // Only said, on stderr: how long is "long" changes what is printed, never the render.
    if estimate.at_least {
        crate::note!(
            "{what} will cast {estimate}: the estimate ran out of rays, so likely far more"
        );
    } else if estimate.seconds > PROGRESS_AFTER.as_secs_f64() || estimate.extrapolated.is_some() {
        crate::note!("{what} will cast {estimate}");
    }
}

/// One render an instrument plans ([`estimate_plan`]): `lesson` on `scene` at `settings`,
/// made `times` times (a timed render is repeated).
#[derive(Clone, Debug)]
pub struct Planned<'a, L> {
    pub lesson: L,
    pub scene: Cow<'a, Scene>,
    pub settings: RenderSettings,
    pub times: u64,
}

/// What all the renders of `plan` will cost, estimated as one before any starts (the sum of
/// their estimates, on the renderer's threads), or why the instrument `what`
/// ("lesson02_epsilon: --sweep") is refused: past `max_rays` for all of it. Said first on
/// stderr when long ([`announce`]); the caller then starts its task with it
/// ([`Renderer::task_estimated`]), so that its progress and time to go are of all of it.
pub fn estimate_plan<L: Lesson>(
    what: &str,
    plan: &[Planned<'_, L>],
    renderer: &Renderer,
    max_rays: f64,
) -> Result<CostEstimate, TooCostly> {
    use rayon::prelude::*;
    let estimates: Vec<CostEstimate> = renderer.in_pool(|| {
        plan.par_iter()
            .map(|planned| {
                estimate_lesson(&planned.lesson, &planned.scene, planned.settings, renderer)
            })
            .collect()
    });
    let mut all = CostEstimate {
        rays: 0.0,
        seconds: 0.0,
        busiest_rays: 0.0,
        at_least: false,
        extrapolated: None,
    };
    for (planned, estimate) in plan.iter().zip(&estimates) {
        all.rays += estimate.rays * planned.times as f64;
        all.seconds += estimate.seconds * planned.times as f64;
        all.busiest_rays += estimate.busiest_rays * planned.times as f64;
        all.at_least |= estimate.at_least;
        // The depths all the renders extrapolated from, shallowest to deepest.
        all.extrapolated = match (all.extrapolated, estimate.extrapolated) {
            (Some(a), Some(b)) => Some(Extrapolated {
                from: a.from.min(b.from),
                to: a.to.max(b.to),
            }),
            (a, b) => a.or(b),
        };
    }
    let renders: u64 = plan.iter().map(|planned| planned.times).sum();
    if all.rays > max_rays {
        return Err(TooCostly::new(all, max_rays).of(format!("{what} ({renders} renders)")));
    }
    announce(&format!("{what} ({renders} renders)"), &all);
    Ok(all)
}

/// [`render_lesson`], given up as soon as `cancel` is set ([`Renderer::render_counting`]):
/// `None` then, else exactly the frame `render_lesson` gives. Finished pixels and the rays
/// cast are added to `(pixels_done, rays_done)` as they come.
pub fn render_lesson_unless<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    cancel: &AtomicBool,
    counts: (&AtomicU64, &AtomicU64),
) -> Option<Frame> {
    let scene = lesson.prepare_scene(scene);
    renderer.render_counting(
        &scene,
        settings,
        |scene, ray, stats| lesson.trace(scene, ray, stats),
        cancel,
        counts,
    )
}

/// Renders `lesson` on `scene` `repeats` times (at least once): the median render time, for a
/// chart's cost axis, and the last frame.
pub fn render_median<L: Lesson>(
    lesson: &L,
    scene: &Scene,
    settings: RenderSettings,
    renderer: &Renderer,
    repeats: usize,
) -> (f64, Frame) {
    let mut frame = render_lesson(lesson, scene, settings, renderer);
    let mut times = vec![frame.seconds];
    for _ in 1..repeats {
        frame = render_lesson(lesson, scene, settings, renderer);
        times.push(frame.seconds);
    }
    (median(times), frame)
}

/// The middle value of `values` (the upper of the two middle ones of an even count; NaN for
/// none).
pub fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values.get(values.len() / 2).copied().unwrap_or(f64::NAN)
}

/// The workbook's `scenes/` folder, wherever the command is run from.
pub fn scenes_dir() -> PathBuf {
    workspace_dir().join("scenes")
}

/// The workbook's top folder (the one with the workspace `Cargo.toml`).
pub fn workspace_dir() -> PathBuf {
    let common = Path::new(env!("CARGO_MANIFEST_DIR"));
    common.parent().unwrap_or(common).to_path_buf()
}

/// The default scene of lesson `L`: `scenes/<its name>.toml`.
pub fn default_scene<L: Lesson>() -> PathBuf {
    scenes_dir().join(format!("{}.toml", L::NAME))
}

/// `path` relative to the current folder when it lies inside it (for messages).
pub fn display_path(path: &Path) -> String {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    match std::env::current_dir() {
        Ok(cwd) => match absolute.strip_prefix(&cwd) {
            Ok(relative) => relative.display().to_string(),
            Err(_) => absolute.display().to_string(),
        },
        Err(_) => path.display().to_string(),
    }
}

/// For tests of what runs a lesson (estimates, the window's passes): a lesson whose tracer
/// casts a given number of rays a sample, into the scene, and sees white.
#[cfg(test)]
pub(crate) mod one_ray {
    use super::*;

    crate::switches! {
        /// A lesson whose tracer casts `rays` rays a sample.
        #[derive(clap::Args, Clone, Debug)]
        pub struct Casts {
            /// Rays a sample casts
            #[arg(long, default_value_t = 1)]
            pub rays: u64,
        }
    }

    /// The lesson that casts one ray a sample.
    pub const ONE_RAY: Casts = Casts { rays: 1 };

    impl Lesson for Casts {
        const NAME: &'static str = "casts";
        const TITLE: &'static str = "a lesson for a test";
        type Lab = NoLab;

        fn trace(&self, scene: &Scene, ray: &crate::ray::Ray, stats: &mut RayStats) -> Vec3 {
            for _ in 0..self.rays {
                scene.cast(ray, f32::INFINITY, stats);
            }
            Vec3::ONE
        }
    }

    /// A scene of nothing but a camera.
    pub fn empty_scene() -> Scene {
        Scene::from_toml(
            "[camera]\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nvfov = 40\n",
            "test.toml",
        )
        .unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_median_is_the_middle_value() {
        assert_eq!(median(vec![5.0, 1.0, 4.0, 2.0, 3.0]), 3.0);
        assert_eq!(median(vec![0.3, 0.1, 0.2]), 0.2);
        assert_eq!(median(vec![2.0, 1.0]), 2.0);
        assert!(median(Vec::new()).is_nan());
    }

    use one_ray::{Casts, ONE_RAY};

    /// An instrument's estimate is the sum of its renders', each as many times as it is
    /// made: its rays, its time and its busiest thread's rays alike.
    #[test]
    fn a_plan_costs_the_sum_of_its_renders() {
        let scene = one_ray::empty_scene();
        let renderer = Renderer::new(Some(2)).unwrap();
        let settings = |width| RenderSettings {
            width,
            height: 8,
            spp: 1,
        };
        let planned = |width, times| Planned {
            lesson: ONE_RAY,
            scene: Cow::Borrowed(&scene),
            settings: settings(width),
            times,
        };
        let plan = [planned(8, 1), planned(16, 3)];
        let all = estimate_plan("test", &plan, &renderer, f64::INFINITY).unwrap();
        let one = |width| estimate_lesson(&ONE_RAY, &scene, settings(width), &renderer);
        let (small, large) = (one(8), one(16));
        assert_eq!(all.rays, small.rays + 3.0 * large.rays);
        assert_eq!(all.rays, 64.0 + 3.0 * 128.0);
        assert_eq!(
            all.busiest_rays,
            small.busiest_rays + 3.0 * large.busiest_rays
        );
        assert_eq!(
            all.busiest_rays,
            32.0 + 3.0 * 64.0,
            "half of each, on two threads"
        );
        assert!(all.seconds > 0.0 && !all.at_least && all.extrapolated.is_none());
        let refused = estimate_plan("test", &plan, &renderer, all.rays - 1.0).unwrap_err();
        assert_eq!(refused.what, "test (4 renders)");
        // One render whose sample outgrows the budget makes the whole "at least".
        let costly = Casts {
            rays: 2 * crate::estimate::ESTIMATE_RAYS,
        };
        let with_costly = [
            planned(8, 1),
            Planned {
                lesson: costly,
                ..planned(8, 1)
            },
        ];
        let all = estimate_plan("test", &with_costly, &renderer, f64::INFINITY).unwrap();
        assert!(all.at_least, "{all:?}");
        // A render made a million times takes a million times as long (within the clock's
        // noise, which is far less than the factors a slip would make: a millionth, or a
        // million seconds more).
        let many = estimate_plan("test", &[planned(8, 1_000_000)], &renderer, f64::INFINITY);
        let ratio = many.unwrap().seconds / one(8).seconds;
        assert!((1e3..1e9).contains(&ratio), "{ratio}");
    }

    #[test]
    fn each_material_kind_is_announced_once() {
        assert!(first_sighting("test-kind-a"));
        assert!(!first_sighting("test-kind-a"));
        assert!(first_sighting("test-kind-b"));
    }
}
