//! What the exercises' README quotes of the checker is what the checker says.

use common::Vec3;
use exercises::checks::{EXERCISES, Verdict};
use exercises::cli::progress;
use exercises::functions::Functions;
use exercises::render::SIZE;

/// The README with every run of whitespace one space, as a wrapped sentence reads.
fn readme() -> String {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[test]
fn the_readme_quotes_the_checker_s_words() {
    let readme = readme();
    // The eta-inverted refract's failure, from its first number on.
    let mut inverted = Functions::workbook();
    inverted.refract = |d: Vec3, n, eta| common::optics::refract(d, n, 1.0 / eta);
    let refract = EXERCISES.iter().find(|e| e.function == "refract").unwrap();
    let Verdict::Wrong(failure) = refract.run(&inverted) else {
        panic!("eta inverted passed");
    };
    // From eta on, the vector it gave elided as the README elides it.
    let (from, gives, snell) = (
        failure.find("(eta = ").unwrap(),
        failure.find(" gives ").unwrap(),
        failure.find("; Snell").unwrap(),
    );
    let quoted = format!("{} gives (…){}", &failure[from..gives], &failure[snell..]);
    assert!(
        readme.contains(&quoted),
        "the README does not quote {quoted:?}"
    );
    // The progress line of a student who has done lessons 01 to 03 and the TIR test.
    let mut verdicts = vec![Verdict::NotStarted; EXERCISES.len()];
    verdicts[..7].fill(Verdict::Passed);
    // The check then counts the README questions answered right.
    let said = format!("{}; README questions: ", progress(&verdicts));
    assert!(
        readme.contains(&format!("\"{said}")),
        "the README does not quote {said:?}"
    );
    let (width, height) = SIZE;
    assert!(readme.contains(&format!("({width}×{height}")));
    assert!(readme.contains(&format!("--width {width} --height {height} --explain X,Y")));
}
