//! Generated hostile input: every scene in `scenes/`, mutated (numbers made absurd, strings
//! made hostile, lines dropped, doubled or cut short, priorities given to its dielectrics,
//! balls of glass nested round its target), with an environment map that is itself mutated
//! (texels NaN, infinite, negative or huge; bytes cut or flipped; a header of zero texels),
//! and a random set of each lesson's own flags with hostile values, fed to every lesson as a
//! render, as `--explain X,Y` (text or `--json`), as `--compare SWITCHES`, or to `stagediff`
//! with two lessons and `--switches`. Each case must be refused as bad input (exit code 2) or
//! succeed (a render with no NaN pixel, a tree whose JSON parses, the comparison's picture),
//! within a time bound; a panic, an exit code of 1 or a NaN pixel fails, and proptest shrinks
//! the case to its smallest form.
//!
//! The suite runs a short round (128 cases); a long one is
//! `PROPTEST_CASES=5000 cargo test --release --test fuzz` (seconds a thousand cases).

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use common::cli::{command, exit_code, parse, run};
use common::lesson::{Lesson, scenes_dir};
use proptest::prelude::*;

/// The longest one case may take: its render is bounded by `--max-rays`, so anything near this
/// is a hang.
const TIME_BOUND: Duration = Duration::from_secs(10);
/// Every case renders small and within this many rays, so that a round is quick.
const SIZE: [&str; 4] = ["--width", "24", "--height", "16"];
const MAX_RAYS: &str = "2e6";

/// Numbers a careless student or an attacker would write.
const NUMBERS: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1",
    "2",
    "63",
    "64",
    "0.5",
    "1e-300",
    "1e-45",
    "1e-38",
    "3.4e38",
    "1e39",
    "1e300",
    "nan",
    "inf",
    "-inf",
    "1e18",
    "1e19",
    "9999999999",
    "-9223372036854775809",
    "0x10",
    "1_000",
    "\"1\"",
    "[]",
    "[1, 2]",
    "[nan, 0, 0]",
    "[1e30, 1e30, 1e30]",
    "true",
];
/// Strings, the same.
const STRINGS: &[&str] = &[
    "\"\"",
    "\"\\u001b]52;c;eA==\\u0007\"",
    "\"\\u009b2J\"",
    "\"../../../../etc/passwd\"",
    "\"/dev/zero\"",
    "\"envmaps\"",
    "\"glass\"",
    "\"air\"",
    "\"dielectric\"",
    "\"mirror\"",
    "\"envmap\"",
    "\"x\"",
    "1",
];
/// Flag values, the same; each flag also gets its own possible values.
const FLAG_VALUES: &[&str] = &[
    "0", "-1", "1", "2", "16", "63", "64", "4096", "1e-300", "1e300", "nan", "inf", "x", "",
    "glass", "diamond", "0.001", "1e10", "none", "on", "off",
];

/// One change to a scene file's text.
#[derive(Clone, Debug)]
enum Mutation {
    /// The `n`th number (wrapping) becomes `NUMBERS[value]`.
    Number(usize, usize),
    /// The `n`th quoted string (wrapping) becomes `STRINGS[value]`.
    Text(usize, usize),
    /// Line `n` (wrapping) goes.
    DropLine(usize),
    /// Line `n` (wrapping) is written twice.
    DoubleLine(usize),
    /// The text ends at byte `n` (wrapping), cut wherever that falls.
    Cut(usize),
    /// Byte `n` (wrapping) is replaced by `byte`.
    Byte(usize, u8),
    /// `priority = PRIORITIES[value]` is written into the `n`th (wrapping) dielectric.
    Priority(usize, usize),
    /// `count` balls of a dielectric of priority `PRIORITIES[value]`, nested round the
    /// origin, are added: more than eight is refused.
    Nest(usize, usize),
}

/// Priorities as a careless student or an attacker would write them.
const PRIORITIES: &[&str] = &[
    "0",
    "1",
    "-1",
    "1000",
    "-1000",
    "1001",
    "1.5",
    "1e3",
    "1000.0000000000001",
    "99999999999",
    "nan",
    "\"high\"",
];

fn mutation() -> impl Strategy<Value = Mutation> {
    let n = 0..10_000usize;
    prop_oneof![
        4 => (n.clone(), 0..NUMBERS.len()).prop_map(|(n, v)| Mutation::Number(n, v)),
        2 => (n.clone(), 0..STRINGS.len()).prop_map(|(n, v)| Mutation::Text(n, v)),
        1 => n.clone().prop_map(Mutation::DropLine),
        1 => n.clone().prop_map(Mutation::DoubleLine),
        1 => n.clone().prop_map(Mutation::Cut),
        1 => (n.clone(), any::<u8>()).prop_map(|(n, b)| Mutation::Byte(n, b)),
        1 => (n, 0..PRIORITIES.len()).prop_map(|(n, v)| Mutation::Priority(n, v)),
        1 => (1..=12usize, 0..PRIORITIES.len()).prop_map(|(c, v)| Mutation::Nest(c, v)),
    ]
}

/// The byte ranges of the numbers and of the quoted strings in `text`, outside comments.
fn tokens(text: &str) -> (Vec<std::ops::Range<usize>>, Vec<std::ops::Range<usize>>) {
    let (mut numbers, mut strings) = (Vec::new(), Vec::new());
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'#' => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            b'"' => {
                let start = i;
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' && bytes[i] != b'\n' {
                    i += 1;
                }
                strings.push(start..(i + 1).min(bytes.len()));
                i += 1;
            }
            b'-' | b'0'..=b'9' => {
                let start = i;
                while i < bytes.len() && matches!(bytes[i], b'-' | b'+' | b'.' | b'e' | b'0'..=b'9')
                {
                    i += 1;
                }
                numbers.push(start..i);
            }
            c if c.is_ascii_alphabetic() => {
                // A key or a bare word: not a number even if it has digits in it.
                while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                    i += 1;
                }
            }
            _ => i += 1,
        }
    }
    (numbers, strings)
}

fn apply(text: &str, mutation: &Mutation) -> Vec<u8> {
    let (numbers, strings) = tokens(text);
    let replace = |ranges: &[std::ops::Range<usize>], n: usize, with: &str| {
        if ranges.is_empty() {
            return text.as_bytes().to_vec();
        }
        let range = ranges[n % ranges.len()].clone();
        let mut out = text.as_bytes()[..range.start].to_vec();
        out.extend_from_slice(with.as_bytes());
        out.extend_from_slice(&text.as_bytes()[range.end..]);
        out
    };
    let lines: Vec<&str> = text.lines().collect();
    match *mutation {
        Mutation::Number(n, v) => replace(&numbers, n, NUMBERS[v]),
        Mutation::Text(n, v) => replace(&strings, n, STRINGS[v]),
        Mutation::DropLine(n) => {
            let mut lines = lines.clone();
            lines.remove(n % lines.len());
            lines.join("\n").into_bytes()
        }
        Mutation::DoubleLine(n) => {
            let mut lines = lines.clone();
            let line = lines[n % lines.len()];
            lines.insert(n % lines.len(), line);
            lines.join("\n").into_bytes()
        }
        Mutation::Cut(n) => text.as_bytes()[..n % (text.len() + 1)].to_vec(),
        Mutation::Priority(n, v) => {
            let dielectrics: Vec<usize> = lines
                .iter()
                .enumerate()
                .filter(|(_, line)| line.contains("\"dielectric\""))
                .map(|(i, _)| i)
                .collect();
            let mut lines = lines.clone();
            let line = format!("priority = {}", PRIORITIES[v]);
            if !dielectrics.is_empty() {
                lines.insert(dielectrics[n % dielectrics.len()] + 1, &line);
            }
            lines.join("\n").into_bytes()
        }
        Mutation::Nest(count, v) => {
            let mut out = text.to_string();
            for i in 0..count {
                out += &format!(
                    "\n[[sphere]]\ncenter = [0, {}, 0]\nradius = {}\nmaterial = \"fuzz_glass\"\n",
                    0.01 * i as f64,
                    12 - i
                );
            }
            out += &format!(
                "\n[materials.fuzz_glass]\nkind = \"dielectric\"\nior = 1.5\npriority = {}\n",
                PRIORITIES[v]
            );
            out.into_bytes()
        }
        Mutation::Byte(n, byte) => {
            let mut out = text.as_bytes().to_vec();
            let at = n % out.len();
            out[at] = byte;
            out
        }
    }
}

/// What stands where a scene's environment map is looked for.
#[derive(Clone, Debug)]
enum Map {
    /// The real sky.
    Sky,
    /// A small EXR of 8 × 4 texels, one of them set to a hostile value (under the name
    /// `sky.hdr`: a map's format is found from its bytes).
    Texel(usize, f32),
    /// The real sky with its bytes cut at `n` (wrapping).
    Cut(usize),
    /// The real sky with byte `n` (wrapping) flipped.
    Flip(usize, u8),
    /// An empty file.
    Empty,
    /// A Radiance HDR file whose header says `-Y height +X width` (0 among them), with as many
    /// texels of data as it says.
    Header(u32, u32),
}

fn map() -> impl Strategy<Value = Map> {
    let value = prop_oneof![
        Just(f32::NAN),
        Just(f32::INFINITY),
        Just(-1.0f32),
        Just(-1e-6f32),
        Just(1e19f32),
        Just(3.4e38f32),
        Just(0.5f32),
    ];
    prop_oneof![
        3 => Just(Map::Sky),
        3 => (0..32usize, value).prop_map(|(i, v)| Map::Texel(i, v)),
        1 => (0..100_000usize).prop_map(Map::Cut),
        1 => (0..100_000usize, 1..=255u8).prop_map(|(n, b)| Map::Flip(n, b)),
        1 => Just(Map::Empty),
        2 => (0..3u32, 0..3u32).prop_map(|(w, h)| Map::Header(w, h)),
    ]
}

/// Writes `map` where scenes look for it, `envmaps/sky.hdr`.
fn write_map(folder: &Path, map: &Map) {
    let envmaps = folder.join("envmaps");
    std::fs::create_dir_all(&envmaps).unwrap();
    let sky = std::fs::read(scenes_dir().join("envmaps/sky.hdr")).unwrap();
    let bytes = match map {
        Map::Sky => sky,
        Map::Texel(i, value) => {
            let mut image = image::Rgb32FImage::from_pixel(8, 4, image::Rgb([0.5, 0.5, 0.5]));
            image.put_pixel(
                (*i % 8) as u32,
                (*i / 8) as u32,
                image::Rgb([0.2, *value, 0.3]),
            );
            let mut cursor = std::io::Cursor::new(Vec::new());
            image::DynamicImage::ImageRgb32F(image)
                .write_to(&mut cursor, image::ImageFormat::OpenExr)
                .unwrap();
            cursor.into_inner()
        }
        Map::Cut(n) => sky[..n % (sky.len() + 1)].to_vec(),
        Map::Flip(n, byte) => {
            let mut sky = sky;
            let at = n % sky.len();
            sky[at] ^= byte;
            sky
        }
        Map::Empty => Vec::new(),
        Map::Header(width, height) => {
            let mut bytes =
                format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y {height} +X {width}\n")
                    .into_bytes();
            bytes.extend(std::iter::repeat_n(128u8, 4 * (*width * *height) as usize));
            bytes
        }
    };
    std::fs::write(envmaps.join("sky.hdr"), bytes).unwrap();
}

/// A random set of lesson `L`'s own flags, each with a hostile value or one of its own.
fn flags<L: Lesson>(picks: &[(usize, usize)]) -> Vec<String> {
    flags_from(command::<L>(), picks, FLAG_VALUES)
}

/// A random set of lesson `L`'s switches, each with one of its own values or a small number:
/// most are what `--compare` takes, so that the comparison itself is reached.
fn tame_flags<L: Lesson>(picks: &[(usize, usize)]) -> Vec<String> {
    let switches = <L as clap::Args>::augment_args(clap::Command::new(L::NAME));
    flags_from(switches, picks, &["0", "1", "2", "x"])
}

/// A random set of `command`'s flags, each with a value of `values` or one of its own.
fn flags_from(command: clap::Command, picks: &[(usize, usize)], values: &[&str]) -> Vec<String> {
    let skip = [
        "scene",
        "out",
        "no_window",
        "stats",
        "width",
        "height",
        "max_rays",
        "chart",
        "sweep",
        "table",
        "help",
        "threads",
    ];
    let args: Vec<_> = command
        .get_arguments()
        .filter(|arg| arg.get_long().is_some() && !skip.contains(&arg.get_id().as_str()))
        .collect();
    let mut out = Vec::new();
    for &(which, value) in picks {
        let arg = args[which % args.len()];
        out.push(format!("--{}", arg.get_long().unwrap_or_default()));
        if arg.get_action().takes_values() {
            let own: Vec<String> = arg
                .get_possible_values()
                .iter()
                .map(|v| v.get_name().to_string())
                .collect();
            // Its own values three times over: most cases should get as far as a render.
            let pool: Vec<String> = values
                .iter()
                .map(|s| s.to_string())
                .chain(own.iter().cycle().take(3 * own.len()).cloned())
                .collect();
            out.push(pool[value % pool.len()].clone());
        }
    }
    out
}

static CASE: AtomicUsize = AtomicUsize::new(0);

/// With this set, each case says on stderr what it ran and how far it got, to see what a
/// round reaches: `WORKBOOK_FUZZ_TALLY=1 cargo test --release --test fuzz -- --nocapture`.
const TALLY_VAR: &str = "WORKBOOK_FUZZ_TALLY";

/// How far an allowed case got.
enum Reached {
    /// Its flags were refused (exit code 2).
    FlagsRefused,
    /// Its scene, map or flags were refused when run (exit code 2), with this error.
    Refused(String),
    /// It did what it was asked.
    Done,
}

impl Mode {
    fn name(&self) -> &'static str {
        match self {
            Mode::Render => "render",
            Mode::Explain { .. } => "explain",
            Mode::Compare(_) => "compare",
            Mode::Stagediff { .. } => "stagediff",
        }
    }
}

/// What a case runs.
#[derive(Clone, Debug)]
enum Mode {
    /// A render to an EXR.
    Render,
    /// `--explain X,Y`, with `--json` or not (the pixel may lie outside the image).
    Explain { pixel: (u32, u32), json: bool },
    /// `--compare` with these of the lesson's flags (hostile values among them) as B.
    Compare(Vec<(usize, usize)>),
    /// `stagediff` of lessons `a` and `b` (numbers 1 to 6; 7 is no lesson) on the scene,
    /// `--switches STAGEDIFF_SWITCHES[switches]`.
    Stagediff { a: usize, b: usize, switches: usize },
}

fn mode() -> impl Strategy<Value = Mode> {
    let picks = prop::collection::vec((0..64usize, 0..64usize), 1..3);
    // Lesson 7 is none; the first switches, none, are the ones most often given.
    let lesson = || prop_oneof![9 => 1..=6usize, 1 => Just(7usize)];
    let switches = prop_oneof![2 => Just(0usize), 1 => 0..STAGEDIFF_SWITCHES.len()];
    prop_oneof![
        3 => Just(Mode::Render),
        2 => ((0..30u32, 0..20u32), any::<bool>())
            .prop_map(|(pixel, json)| Mode::Explain { pixel, json }),
        2 => picks.prop_map(Mode::Compare),
        2 => (lesson(), lesson(), switches)
            .prop_map(|(a, b, switches)| Mode::Stagediff { a, b, switches }),
    ]
}

/// `stagediff --switches` as a careless student would give them. (Deep trees are left to
/// `--compare`, whose B is held to `--max-rays`; stagediff takes no `--max-rays`.)
/// The first stands for no `--switches` at all.
const STAGEDIFF_SWITCHES: &[&str] = &[
    "(none)",
    "",
    "--max-depth 2",
    "--max-depth -1",
    "--max-depth nan",
    "--fresnel schlick",
    "--reflections maybe",
    "--width 10",
    "--no-such-switch",
    "--ior 1e300",
    "--ior glass --ior water",
    "\u{1b}]0;x\u{7}",
];

/// The deepest `--max-depth` an `--explain` case is given: the measuring of a tree grows with
/// its rays and their depth, and a round must stay short. (A deeper tree is refused at the
/// bound, quickly: `tests/explain.rs` tries lesson 06 at depth 63.)
const EXPLAIN_DEPTH: u32 = 12;

/// Runs `run` with the process's standard output on `/dev/null`: the trees, comparisons and
/// diffs the cases print are not this test's output. (The cases run one at a time.)
fn quietly<T>(run: impl FnOnce() -> T) -> T {
    // SAFETY: descriptors this function opens, duplicates and closes again.
    unsafe {
        let saved = libc::dup(1);
        let null = libc::open(c"/dev/null".as_ptr(), libc::O_WRONLY);
        if saved < 0 || null < 0 {
            return run();
        }
        libc::dup2(null, 1);
        libc::close(null);
        let result = run();
        libc::dup2(saved, 1);
        libc::close(saved);
        result
    }
}

/// `flags` with every `--max-depth` over [`EXPLAIN_DEPTH`] brought down to it.
fn shallow(flags: &[String]) -> Vec<String> {
    let mut out = flags.to_vec();
    for i in 1..out.len() {
        if out[i - 1] == "--max-depth" && out[i].parse::<u32>().is_ok_and(|d| d > EXPLAIN_DEPTH) {
            out[i] = EXPLAIN_DEPTH.to_string();
        }
    }
    out
}

/// Runs `stagediff` on `scene` (in `folder`) as `mode` says.
fn check_stagediff(
    folder: &Path,
    scene: &Path,
    a: usize,
    b: usize,
    switches: usize,
) -> Result<Reached, String> {
    let out = folder.join("stagediff.png");
    let switches = match switches {
        0 => Vec::new(),
        i => vec!["--switches".to_string(), STAGEDIFF_SWITCHES[i].to_string()],
    };
    let argv: Vec<String> = [
        "stagediff".to_string(),
        format!("{a:02}"),
        format!("{b}"),
        "--scene".to_string(),
        scene.to_string_lossy().into_owned(),
    ]
    .into_iter()
    .chain(switches)
    .chain([
        "--out".to_string(),
        out.to_string_lossy().into_owned(),
        "--color".to_string(),
        "never".to_string(),
    ])
    .chain(SIZE.iter().map(|s| s.to_string()))
    .collect();
    let args = match <stagediff::Args as clap::Parser>::try_parse_from(&argv) {
        Ok(args) => args,
        Err(err) if err.exit_code() == 2 => return Ok(Reached::FlagsRefused),
        Err(err) => {
            return Err(format!(
                "{argv:?}: flag error with exit {}: {err}",
                err.exit_code()
            ));
        }
    };
    let start = Instant::now();
    let result = quietly(|| stagediff::run(args));
    let took = start.elapsed();
    if took > TIME_BOUND {
        return Err(format!("{argv:?}: took {took:?}"));
    }
    match result {
        Ok(()) if out.exists() => Ok(Reached::Done),
        Ok(()) => Err(format!("{argv:?}: exit 0 and no picture")),
        Err(err) if exit_code(&err) == 2 => Ok(Reached::Refused(format!("{err:#}"))),
        Err(err) => Err(format!("{argv:?}: exit {} with {err:#}", exit_code(&err))),
    }
}

/// Runs lesson `L` on `scene` (in `folder`) with `flags`, as `mode` says; an error message when
/// the outcome is not one of the two allowed.
fn check<L: Lesson>(
    folder: &Path,
    scene: &Path,
    flags: &[String],
    mode: &Mode,
) -> Result<Reached, String> {
    if let Mode::Stagediff { a, b, switches } = *mode {
        return check_stagediff(folder, scene, a, b, switches);
    }
    let out = folder.join(match mode {
        Mode::Compare(_) => "compare.png",
        _ => "out.exr",
    });
    let _ = std::fs::remove_file(&out);
    let mut argv: Vec<String> = vec![L::NAME.to_string()];
    match mode {
        Mode::Explain { pixel, json } => {
            argv.extend(shallow(flags));
            argv.push("--explain".to_string());
            argv.push(format!("{},{}", pixel.0, pixel.1));
            if *json {
                argv.push("--json".to_string());
            }
        }
        Mode::Compare(picks) => {
            argv.extend(flags.iter().cloned());
            argv.push("--compare".to_string());
            argv.push(tame_flags::<L>(picks).join(" "));
        }
        _ => argv.extend(flags.iter().cloned()),
    }
    argv.extend(SIZE.iter().map(|s| s.to_string()));
    argv.extend(["--max-rays", MAX_RAYS, "--scene"].map(String::from));
    argv.push(scene.to_string_lossy().into_owned());
    if !matches!(mode, Mode::Explain { .. }) {
        argv.push("--out".to_string());
        argv.push(out.to_string_lossy().into_owned());
    }
    let start = Instant::now();
    let cli = match parse::<L, _, _>(&argv) {
        Ok(cli) => cli,
        Err(err) if err.exit_code() == 2 => return Ok(Reached::FlagsRefused),
        Err(err) => {
            return Err(format!(
                "{argv:?}: flag error with exit {}: {err}",
                err.exit_code()
            ));
        }
    };
    let result = quietly(|| run(cli));
    let took = start.elapsed();
    if took > TIME_BOUND {
        return Err(format!("{argv:?}: took {took:?}"));
    }
    match result {
        // A tree printed, or a comparison written: what a success leaves.
        Ok(()) if matches!(mode, Mode::Explain { .. }) => Ok(Reached::Done),
        Ok(()) if matches!(mode, Mode::Compare(_)) => {
            image::open(&out).map_err(|err| format!("{argv:?}: no comparison: {err}"))?;
            Ok(Reached::Done)
        }
        Ok(()) => {
            let image = image::open(&out).map_err(|err| format!("{argv:?}: no image: {err}"))?;
            let nan = image
                .to_rgb32f()
                .pixels()
                .filter(|p| !p.0.iter().all(|c| c.is_finite()))
                .count();
            if nan > 0 {
                return Err(format!(
                    "{argv:?}: {nan} NaN or infinite pixels with exit 0"
                ));
            }
            Ok(Reached::Done)
        }
        Err(err) if exit_code(&err) == 2 => {
            if out.exists() {
                return Err(format!("{argv:?}: refused ({err:#}) but wrote an image"));
            }
            Ok(Reached::Refused(format!("{err:#}")))
        }
        Err(err) => Err(format!("{argv:?}: exit {} with {err:#}", exit_code(&err))),
    }
}

fn scene_files() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(scenes_dir())
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn hostile_scenes_flags_and_maps_are_refused_or_rendered_without_nan(
        scene in 0..64usize,
        lesson in 0..6usize,
        mutations in prop::collection::vec(mutation(), 0..3),
        map in map(),
        picks in prop::collection::vec((0..64usize, 0..64usize), 0..3),
        mode in mode(),
    ) {
        let files = scene_files();
        let source = std::fs::read_to_string(&files[scene % files.len()]).unwrap();
        let mut text = source.into_bytes();
        for mutation in &mutations {
            text = apply(&String::from_utf8_lossy(&text), mutation);
        }
        let case = CASE.fetch_add(1, Ordering::Relaxed);
        let folder = std::env::temp_dir()
            .join(format!("workbook-fuzz-{}-{case}", std::process::id()));
        std::fs::create_dir_all(&folder).unwrap();
        write_map(&folder, &map);
        let path = folder.join("scene.toml");
        std::fs::write(&path, &text).unwrap();
        let result = match lesson {
            0 => check::<lesson01_mirror::Switches>(&folder, &path, &flags::<lesson01_mirror::Switches>(&picks), &mode),
            1 => check::<lesson02_epsilon::Switches>(&folder, &path, &flags::<lesson02_epsilon::Switches>(&picks), &mode),
            2 => check::<lesson03_snell::Switches>(&folder, &path, &flags::<lesson03_snell::Switches>(&picks), &mode),
            3 => check::<lesson04_tir::Switches>(&folder, &path, &flags::<lesson04_tir::Switches>(&picks), &mode),
            4 => check::<lesson05_fresnel::Switches>(&folder, &path, &flags::<lesson05_fresnel::Switches>(&picks), &mode),
            _ => check::<lesson06_ray_depth::Switches>(&folder, &path, &flags::<lesson06_ray_depth::Switches>(&picks), &mode),
        };
        let _ = std::fs::remove_dir_all(&folder);
        if std::env::var_os(TALLY_VAR).is_some() {
            let reached = match &result {
                Ok(Reached::FlagsRefused) => "its flags refused".to_string(),
                Ok(Reached::Refused(why)) => format!("refused: {why}"),
                Ok(Reached::Done) => "done".to_string(),
                Err(_) => "failed".to_string(),
            };
            eprintln!("fuzz case: {}: {reached}", mode.name());
        }
        let result = result.map(|_| ());
        if let Err(why) = result {
            return Err(TestCaseError::fail(format!(
                "{why}\nscene:\n{}", String::from_utf8_lossy(&text)
            )));
        }
    }
}

/// The map mutations' zero sizes, every one: an HDR header of 0 texels wide or high (which
/// panicked, a remainder by zero) is refused with exit code 2, naming the map and what it
/// needs; a header of 1 x 1 renders.
#[test]
fn maps_of_no_texel_are_refused_naming_the_map() {
    let scene = scenes_dir().join("lesson05_fresnel.toml");
    for (width, height) in [(0, 0), (0, 3), (3, 0), (1, 1)] {
        let folder = std::env::temp_dir().join(format!(
            "workbook-fuzz-{}-map-{width}x{height}",
            std::process::id()
        ));
        std::fs::create_dir_all(&folder).unwrap();
        write_map(&folder, &Map::Header(width, height));
        let path = folder.join("scene.toml");
        std::fs::copy(&scene, &path).unwrap();
        let out = folder.join("out.exr");
        let mut argv: Vec<String> = ["lesson05_fresnel", "--scene"].map(String::from).to_vec();
        argv.push(path.to_string_lossy().into_owned());
        argv.extend(SIZE.iter().map(|s| s.to_string()));
        argv.extend(["--out".to_string(), out.to_string_lossy().into_owned()]);
        let result = run(parse::<lesson05_fresnel::Switches, _, _>(&argv).unwrap());
        let _ = std::fs::remove_dir_all(&folder);
        if (width, height) == (1, 1) {
            result.unwrap();
            continue;
        }
        let err = result.expect_err("a map of no texel");
        let said = format!("{err:#}");
        assert_eq!(exit_code(&err), 2, "{said}");
        assert!(
            said.contains("envmaps/sky.hdr")
                && said.contains(&format!(
                    "it is {width} x {height} texels; a map needs at least 1 x 1"
                )),
            "{said}"
        );
    }
}

#[test]
fn the_mutations_change_what_they_say() {
    let text = "a = 1.5 # 2\nb = \"x\"\nc = [3, -4]\n";
    let (numbers, strings) = tokens(text);
    let at = |r: &std::ops::Range<usize>| &text[r.clone()];
    assert_eq!(
        numbers.iter().map(at).collect::<Vec<_>>(),
        ["1.5", "3", "-4"]
    );
    assert_eq!(strings.iter().map(at).collect::<Vec<_>>(), ["\"x\""]);
    let changed = |m: Mutation| String::from_utf8(apply(text, &m)).unwrap();
    assert_eq!(
        changed(Mutation::Number(2, 0)),
        "a = 1.5 # 2\nb = \"x\"\nc = [3, 0]\n"
    );
    assert_eq!(
        changed(Mutation::Text(0, 0)),
        "a = 1.5 # 2\nb = \"\"\nc = [3, -4]\n"
    );
    assert_eq!(changed(Mutation::DropLine(1)), "a = 1.5 # 2\nc = [3, -4]");
    assert_eq!(changed(Mutation::Cut(3)), "a =");
    assert!(flags::<lesson06_ray_depth::Switches>(&[(0, 0)])[0].starts_with("--"));
}
