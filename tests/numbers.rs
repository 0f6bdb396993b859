//! Every measured number a text quotes, measured again: `lessons/numbers.toml` lists each
//! quote (the file, the words around the number, and the measurement that gives it), and this
//! test computes each measurement ([`measured`]) and fails when a quoted number differs from it
//! beyond the digits printed. `lessons/numbers.sh` (`UPDATE_NUMBERS=1` here) writes the
//! measured numbers into the texts instead, as `lessons/pictures.sh` remakes the pictures.
//!
//! A quote's number is read as printed: its decimals and its thousands commas say how the
//! measurement is printed to compare ("1,994", "12.2", "0.63"); `scale` turns a fraction into
//! the percent or the millions the text gives, and `significant` rounds it first ("about
//! 25,800": three significant digits). Times are never quoted this way: the texts give them
//! as ratios of rays or with what they depend on.

use std::collections::HashMap;
use std::path::Path;

use serde::Deserialize;

#[path = "numbers/measure.rs"]
mod measure;

/// One quoted number.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Quote {
    /// The text, from the workspace's top.
    file: String,
    /// The words around the number, `{}` where it stands; line breaks and runs of spaces in
    /// the text match any white space here.
    says: String,
    /// The measurement ([`measured`]), or one for each `{}`.
    measure: Measures,
    /// The measurement times this is printed (100 for a percent, 1e-6 for millions).
    #[serde(default = "one")]
    scale: f64,
    /// Rounded to this many significant digits before it is printed.
    significant: Option<u32>,
}

/// One measurement, or a list of them, one for each `{}` of a quote in a table row.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum Measures {
    One(String),
    Each(Vec<String>),
}

impl Measures {
    fn names(&self) -> Vec<&str> {
        match self {
            Measures::One(name) => vec![name],
            Measures::Each(names) => names.iter().map(String::as_str).collect(),
        }
    }
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Quotes {
    quote: Vec<Quote>,
}

/// Where a quote's numbers are in `text`: the byte range of each `{}` of `says`, if the words
/// match exactly once.
fn find(text: &str, says: &str) -> Result<Vec<std::ops::Range<usize>>, String> {
    let words: Vec<&str> = says.split("{}").collect();
    if words.len() < 2 {
        return Err(format!("{says:?} has no {{}} for a number"));
    }
    let at = |i: usize| -> Option<Vec<std::ops::Range<usize>>> {
        let mut end = matches_at(text, i, words[0])?;
        let mut numbers = Vec::new();
        for after in &words[1..] {
            let length = number_length(&text[end..]);
            if length == 0 {
                return None;
            }
            numbers.push(end..end + length);
            end = matches_at(text, end + length, after)?;
        }
        Some(numbers)
    };
    let mut found: Vec<_> = (0..text.len())
        .filter(|&i| text.is_char_boundary(i))
        .filter_map(at)
        .collect();
    match found.len() {
        1 => Ok(found.remove(0)),
        0 => Err(format!("not found: {says:?}")),
        n => Err(format!("found {n} times: {says:?}")),
    }
}

/// Whether `words` match `text` at byte `at`, any run of white space in either matching any
/// run in the other: the end of the match.
fn matches_at(text: &str, at: usize, words: &str) -> Option<usize> {
    let mut t = text[at..].char_indices().peekable();
    let mut w = words.chars().peekable();
    let mut end = 0;
    while let Some(&c) = w.peek() {
        if c.is_whitespace() {
            while w.peek().is_some_and(|c| c.is_whitespace()) {
                w.next();
            }
            let mut any = false;
            while let Some(&(i, tc)) = t.peek() {
                if !tc.is_whitespace() {
                    break;
                }
                any = true;
                end = i + tc.len_utf8();
                t.next();
            }
            if !any {
                return None;
            }
            continue;
        }
        let (i, tc) = t.next()?;
        if tc != c {
            return None;
        }
        end = i + tc.len_utf8();
        w.next();
    }
    Some(at + end)
}

/// How many bytes of a number start `text`: digits, thousands commas between digits, one
/// decimal point, and an exponent (`1.4e-3`).
fn number_length(text: &str) -> usize {
    let mantissa = mantissa_length(text);
    let rest = &text.as_bytes()[mantissa..];
    let sign = usize::from(matches!(rest.get(1), Some(b'-' | b'+')));
    let digits = rest
        .iter()
        .skip(1 + sign)
        .take_while(|b| b.is_ascii_digit())
        .count();
    if mantissa > 0 && rest.first() == Some(&b'e') && digits > 0 {
        mantissa + 1 + sign + digits
    } else {
        mantissa
    }
}

/// The digits, commas and point of a number at the start of `text`.
fn mantissa_length(text: &str) -> usize {
    let bytes = text.as_bytes();
    let mut end = 0;
    let mut point = false;
    while end < bytes.len() {
        let b = bytes[end];
        let digit_follows = bytes.get(end + 1).is_some_and(u8::is_ascii_digit);
        match b {
            b'0'..=b'9' => end += 1,
            b',' if end > 0 && digit_follows && !point => end += 1,
            b'.' if end > 0 && digit_follows && !point => {
                point = true;
                end += 1;
            }
            _ => break,
        }
    }
    end
}

/// `value` printed as `like` is: its decimals, its exponent if it has one, and thousands commas
/// if it has any.
fn print_like(value: f64, like: &str) -> String {
    if let Some((mantissa, _)) = like.split_once('e') {
        let decimals = mantissa.split_once('.').map_or(0, |(_, d)| d.len());
        return format!("{value:.decimals$e}");
    }
    let decimals = like.split_once('.').map_or(0, |(_, d)| d.len());
    let text = format!("{value:.decimals$}");
    if !like.contains(',') {
        return text;
    }
    let (whole, fraction) = text
        .split_once('.')
        .map_or((text.as_str(), None), |(w, f)| (w, Some(f)));
    let digits: Vec<char> = whole.chars().collect();
    let mut grouped = String::new();
    for (i, c) in digits.iter().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            grouped.push(',');
        }
        grouped.push(*c);
    }
    match fraction {
        Some(fraction) => format!("{grouped}.{fraction}"),
        None => grouped,
    }
}

/// `value` rounded to `digits` significant digits.
fn round_significant(value: f64, digits: u32) -> f64 {
    if value == 0.0 {
        return 0.0;
    }
    let magnitude = value.abs().log10().floor() as i32 + 1 - digits as i32;
    let unit = 10f64.powi(magnitude);
    (value / unit).round() * unit
}

#[test]
fn every_quoted_number_is_its_measurement() {
    let top = common::lesson::workspace_dir();
    let registry = top.join("lessons/numbers.toml");
    let quotes: Quotes = toml::from_str(&std::fs::read_to_string(&registry).unwrap())
        .unwrap_or_else(|err| panic!("{}: {err}", registry.display()));
    let update = std::env::var_os("UPDATE_NUMBERS").is_some_and(|v| !v.is_empty());
    let mut texts: HashMap<String, String> = HashMap::new();
    let mut wrong = Vec::new();
    for quote in &quotes.quote {
        let text = texts
            .entry(quote.file.clone())
            .or_insert_with(|| read(&top.join(&quote.file)));
        let ranges = find(text, &quote.says).unwrap_or_else(|err| panic!("{}: {err}", quote.file));
        let names = quote.measure.names();
        assert_eq!(
            names.len(),
            ranges.len(),
            "{}: {:?}",
            quote.file,
            quote.says
        );
        // From the last, so that a rewritten number moves none still to be read.
        for (range, name) in ranges.into_iter().zip(names).rev() {
            let printed = text[range.clone()].to_string();
            let mut value = measure::measured(name) * quote.scale;
            if let Some(digits) = quote.significant {
                value = round_significant(value, digits);
            }
            let measured = print_like(value, &printed);
            println!("{} {name:?}: {printed} (measured {measured})", quote.file);
            if measured != printed {
                wrong.push(format!(
                    "{}: {:?} says {printed}, {name} measures {measured}",
                    quote.file, quote.says
                ));
                if update {
                    text.replace_range(range, &measured);
                }
            }
        }
    }
    if update {
        for (file, text) in &texts {
            std::fs::write(top.join(file), text).unwrap();
        }
        println!("rewrote {} numbers", wrong.len());
        return;
    }
    assert!(
        wrong.is_empty(),
        "quoted numbers that are not what the workbook measures (lessons/numbers.sh writes \
         them):\n{}",
        wrong.join("\n")
    );
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|err| panic!("{}: {err}", path.display()))
}

/// Every `--explain` a text shows (a ```text block that starts `$ cargo run --release -p
/// lessonNN_* -- ... --explain X,Y`, `\` continuing a line) is what `--explain` prints: its
/// lines, as many as the text shows, are the first lines of the lesson's own output now.
#[test]
fn every_explain_a_text_shows_is_what_it_prints() {
    let top = common::lesson::workspace_dir();
    let mut texts = vec![top.join("README.md")];
    for entry in std::fs::read_dir(top.join("lessons")).unwrap() {
        let readme = entry.unwrap().path().join("README.md");
        if readme.is_file() {
            texts.push(readme);
        }
    }
    let mut shown = 0;
    for path in texts {
        let text = read(&path);
        for block in text.split("```text\n").skip(1) {
            let block = block.split("```").next().unwrap_or_default();
            let block = block.replace("\\\n", " ");
            let mut lines = block.lines();
            let Some(command) = lines
                .next()
                .and_then(|l| l.strip_prefix("$ cargo run --release -p "))
            else {
                continue;
            };
            if !command.contains("--explain") {
                continue;
            }
            let (package, args) = command.split_once(" -- ").expect("a lesson's flags");
            let args: Vec<&str> = args.split_whitespace().collect();
            let printed = explained(package.trim(), &args);
            let printed: Vec<&str> = printed.lines().collect();
            let expected: Vec<&str> = lines.collect();
            assert!(
                printed.len() >= expected.len() && printed[..expected.len()] == expected[..],
                "{}: `{command}` prints\n{}\nnot\n{}",
                path.display(),
                printed.join("\n"),
                expected.join("\n")
            );
            shown += 1;
        }
    }
    assert!(shown >= 2, "the README's two examples are read");
}

/// What `--explain` prints for `package` with `args`.
fn explained(package: &str, args: &[&str]) -> String {
    match package {
        "lesson01_mirror" => explain_of::<lesson01_mirror::Switches>(args),
        "lesson02_epsilon" => explain_of::<lesson02_epsilon::Switches>(args),
        "lesson03_snell" => explain_of::<lesson03_snell::Switches>(args),
        "lesson04_tir" => explain_of::<lesson04_tir::Switches>(args),
        "lesson05_fresnel" => explain_of::<lesson05_fresnel::Switches>(args),
        "lesson06_ray_depth" => explain_of::<lesson06_ray_depth::Switches>(args),
        other => panic!("no lesson {other:?}"),
    }
}

fn explain_of<L: common::lesson::Lesson>(args: &[&str]) -> String {
    let cli = testkit::cli::<L>(args);
    let path = cli
        .common
        .scene
        .clone()
        .unwrap_or_else(common::lesson::default_scene::<L>);
    let scene = testkit::load(&common::lesson::workspace_dir().join(path));
    let settings = common::render::RenderSettings {
        width: cli.common.width,
        height: cli.common.height,
        spp: cli.common.spp,
    };
    let pixel = cli.common.explain.expect("--explain X,Y");
    common::explain::explain(&cli.lesson, &scene, settings, pixel)
        .expect("the pixel is explained")
        .to_string()
}

/// The reading and printing above, on texts whose answers are known.
#[test]
fn a_quote_is_found_in_wrapped_text_and_printed_as_it_is() {
    let text = "about 2,050 rays hit\ntheir own surface, in 1.5 % of\n  the pixels.";
    let range = find(text, "about {} rays hit their own").unwrap();
    assert_eq!(&text[range[0].clone()], "2,050");
    let range = find(text, "in {} % of the").unwrap();
    assert_eq!(&text[range[0].clone()], "1.5");
    let row = find("| `a` | 0 | 12 | 3,456 |", "| `a` | {} | {} | {} |").unwrap();
    assert_eq!(row, [8..9, 12..14, 17..22]);
    assert!(find(text, "about {} rays miss").is_err());
    assert!(
        find("a 1 b, a 2 b", "a {} b")
            .unwrap_err()
            .contains("2 times")
    );
    assert_eq!(print_like(1994.0, "2,050"), "1,994");
    assert_eq!(print_like(1234567.4, "1,000"), "1,234,567");
    assert_eq!(print_like(0.1224, "12.2"), "0.1");
    assert_eq!(print_like(12.24, "12.2"), "12.2");
    assert_eq!(print_like(207.0, "207"), "207");
    assert_eq!(round_significant(25_781.0, 3), 25_800.0);
    assert_eq!(round_significant(0.012_34, 2), 0.012);
    assert_eq!(number_length("1,994, then"), 5);
    assert_eq!(number_length("3.27 M"), 4);
    assert_eq!(number_length("8."), 1);
    assert_eq!(number_length("1.4e-3 with"), 6);
    assert_eq!(number_length("2e6 rays"), 3);
    assert_eq!(number_length("3 e-3"), 1);
    assert_eq!(number_length("5e-"), 1);
    assert_eq!(print_like(0.001_23, "1.4e-3"), "1.2e-3");
    assert_eq!(print_like(0.000_123, "2e-6"), "1e-4");
}
