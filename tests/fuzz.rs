//! Generated hostile input: every scene in `scenes/`, mutated (numbers made absurd, strings
//! made hostile, lines dropped, doubled or cut short), with an environment map that is itself
//! mutated (texels NaN, infinite, negative or huge; bytes cut or flipped), and a random set of
//! each lesson's own flags with hostile values, fed to every lesson. Each case must be refused
//! as bad input (exit code 2) or render with no NaN pixel, within a time bound; a panic, an
//! exit code of 1 or a NaN pixel fails, and proptest shrinks the case to its smallest form.
//!
//! The suite runs a short round (64 cases); a long one is
//! `PROPTEST_CASES=5000 cargo test --release --test fuzz` (a few minutes a thousand cases).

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
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let n = 0..10_000usize;
    prop_oneof![
        4 => (n.clone(), 0..NUMBERS.len()).prop_map(|(n, v)| Mutation::Number(n, v)),
        2 => (n.clone(), 0..STRINGS.len()).prop_map(|(n, v)| Mutation::Text(n, v)),
        1 => n.clone().prop_map(Mutation::DropLine),
        1 => n.clone().prop_map(Mutation::DoubleLine),
        1 => n.clone().prop_map(Mutation::Cut),
        1 => (n, any::<u8>()).prop_map(|(n, b)| Mutation::Byte(n, b)),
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
    };
    std::fs::write(envmaps.join("sky.hdr"), bytes).unwrap();
}

/// A random set of lesson `L`'s own flags, each with a hostile value or one of its own.
fn flags<L: Lesson>(picks: &[(usize, usize)]) -> Vec<String> {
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
    let command = command::<L>();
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
            let pool: Vec<String> = FLAG_VALUES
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

/// Runs lesson `L` on `scene` (in `folder`) with `flags`; an error message when the outcome is
/// not one of the two allowed.
fn check<L: Lesson>(folder: &Path, scene: &Path, flags: &[String]) -> Result<(), String> {
    let out = folder.join("out.exr");
    let _ = std::fs::remove_file(&out);
    let mut argv: Vec<String> = vec![L::NAME.to_string()];
    argv.extend(flags.iter().cloned());
    argv.extend(SIZE.iter().map(|s| s.to_string()));
    argv.extend(["--max-rays", MAX_RAYS, "--scene"].map(String::from));
    argv.push(scene.to_string_lossy().into_owned());
    argv.push("--out".to_string());
    argv.push(out.to_string_lossy().into_owned());
    let start = Instant::now();
    let cli = match parse::<L, _, _>(&argv) {
        Ok(cli) => cli,
        Err(err) if err.exit_code() == 2 => return Ok(()),
        Err(err) => {
            return Err(format!(
                "{argv:?}: flag error with exit {}: {err}",
                err.exit_code()
            ));
        }
    };
    let result = run(cli);
    let took = start.elapsed();
    if took > TIME_BOUND {
        return Err(format!("{argv:?}: took {took:?}"));
    }
    match result {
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
            Ok(())
        }
        Err(err) if exit_code(&err) == 2 => {
            if out.exists() {
                return Err(format!("{argv:?}: refused ({err:#}) but wrote an image"));
            }
            Ok(())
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
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    #[test]
    fn hostile_scenes_flags_and_maps_are_refused_or_rendered_without_nan(
        scene in 0..64usize,
        lesson in 0..6usize,
        mutations in prop::collection::vec(mutation(), 0..3),
        map in map(),
        picks in prop::collection::vec((0..64usize, 0..64usize), 0..3),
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
            0 => check::<lesson01_mirror::Switches>(&folder, &path, &flags::<lesson01_mirror::Switches>(&picks)),
            1 => check::<lesson02_epsilon::Switches>(&folder, &path, &flags::<lesson02_epsilon::Switches>(&picks)),
            2 => check::<lesson03_snell::Switches>(&folder, &path, &flags::<lesson03_snell::Switches>(&picks)),
            3 => check::<lesson04_tir::Switches>(&folder, &path, &flags::<lesson04_tir::Switches>(&picks)),
            4 => check::<lesson05_fresnel::Switches>(&folder, &path, &flags::<lesson05_fresnel::Switches>(&picks)),
            _ => check::<lesson06_ray_depth::Switches>(&folder, &path, &flags::<lesson06_ray_depth::Switches>(&picks)),
        };
        let _ = std::fs::remove_dir_all(&folder);
        if let Err(why) = result {
            return Err(TestCaseError::fail(format!(
                "{why}\nscene:\n{}", String::from_utf8_lossy(&text)
            )));
        }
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
