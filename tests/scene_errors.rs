//! Every kind of bad scene gets a clear error: the file, the line and column, the field, and
//! what was expected. Never a panic.

use common::scene::Scene;
use common::scene_file::SceneError;

/// A valid scene; each test breaks one thing in it.
const GOOD: &str = r#"
[camera]
position = [0.0, 1.0, 5.0]
look_at  = [0.0, 1.0, 0.0]
vfov     = 40.0

[[light]]
position  = [-5.0, 8.0, 5.0]
intensity = [1.0, 1.0, 1.0]

[[sphere]]
center   = [0.0, 1.0, 0.0]
radius   = 1.0
material = "chrome"

[[plane]]
point    = [0.0, 0.0, 0.0]
normal   = [0.0, 1.0, 0.0]
material = "floor"

[materials.chrome]
kind      = "mirror"
tint      = [1.0, 1.0, 1.0]
intensity = 0.9

[materials.floor]
kind    = "diffuse"
color   = [0.9, 0.9, 0.9]
checker = { color = [0.2, 0.2, 0.2], size = 1.0 }
"#;

fn with(from: &str, to: &str) -> String {
    assert!(
        GOOD.contains(from),
        "test setup: {from:?} is not in the scene"
    );
    GOOD.replacen(from, to, 1)
}

/// Parses `source` expecting an error, and checks it is at `line` and mentions each of
/// `words`.
#[track_caller]
fn rejects(source: &str, line: usize, words: &[&str]) -> SceneError {
    let err = match Scene::from_toml(source, "bad.toml") {
        Ok(_) => panic!("accepted a bad scene:\n{source}"),
        Err(err) => err,
    };
    let text = err.to_string();
    assert_eq!(err.path, "bad.toml");
    assert_eq!(
        err.location.map(|(l, _)| l),
        Some(line),
        "wrong line in:\n{text}"
    );
    assert!(
        text.starts_with(&format!("bad.toml:{line}:")),
        "message should start with file:line: {text}"
    );
    for word in words {
        assert!(text.contains(word), "{word:?} missing from:\n{text}");
    }
    err
}

#[test]
fn the_good_scene_is_good() {
    let scene = Scene::from_toml(GOOD, "good.toml").unwrap();
    assert_eq!(scene.spheres.len(), 1);
    assert_eq!(scene.planes.len(), 1);
    assert_eq!(scene.lights.len(), 1);
    assert_eq!(scene.camera.up, common::Vec3::Y, "up defaults to +Y");
}

#[test]
fn syntax_errors_give_line_and_column() {
    let err = rejects(&with("[[plane]]", "[[plane]"), 16, &["bad.toml:16:"]);
    assert!(err.location.unwrap().1 > 1);
    rejects(&with("radius   = 1.0", "radius   = "), 13, &["radius"]);
}

#[test]
fn unknown_keys_are_named() {
    rejects(
        &with("center ", "centre "),
        12,
        &["unknown field `centre`", "center"],
    );
    rejects(&with("vfov     = 40.0", "fov = 40.0"), 5, &["`fov`"]);
    rejects(&format!("{GOOD}\n[lights]\nx = 1\n"), 31, &["`lights`"]);
}

#[test]
fn unknown_material_names_are_named_with_the_known_ones() {
    rejects(
        &with("material = \"chrome\"", "material = \"chrom\""),
        14,
        &["sphere #1", "unknown material \"chrom\"", "chrome, floor"],
    );
}

#[test]
fn radius_must_be_positive() {
    for bad in ["0.0", "-1.0"] {
        rejects(
            &with("radius   = 1.0", &format!("radius   = {bad}")),
            13,
            &["sphere #1: radius must be a number from 1e-18 to 1e18"],
        );
    }
}

#[test]
fn plane_normal_must_not_be_zero() {
    rejects(
        &with("normal   = [0.0, 1.0, 0.0]", "normal   = [0.0, 0.0, 0.0]"),
        18,
        &["plane #1: normal must be a direction", "not all zero"],
    );
}

#[test]
fn vfov_must_be_inside_0_to_180() {
    for bad in ["0.0", "180.0", "-10.0", "400.0", "nan"] {
        rejects(
            &with("vfov     = 40.0", &format!("vfov     = {bad}")),
            5,
            &["camera: vfov must be in (0, 180) degrees"],
        );
    }
}

#[test]
fn nan_and_infinite_numbers_are_refused() {
    rejects(
        &with("center   = [0.0, 1.0, 0.0]", "center   = [0.0, nan, 0.0]"),
        12,
        &[
            "sphere #1: center must be three numbers within ±1e18",
            "NaN",
        ],
    );
    rejects(
        &with("radius   = 1.0", "radius   = inf"),
        13,
        &["radius must be a number from 1e-18 to 1e18, found inf"],
    );
    rejects(
        &with("intensity = [1.0, 1.0, 1.0]", "intensity = [inf, 1.0, 1.0]"),
        9,
        &["light #1: intensity"],
    );
    rejects(
        &with("position = [0.0, 1.0, 5.0]", "position = [0.0, -inf, 5.0]"),
        3,
        &["camera: position must be three numbers within ±1e18"],
    );
}

#[test]
fn sizes_must_be_positive() {
    rejects(
        &with("size = 1.0", "size = 0.0"),
        29,
        &["materials.floor: checker.size must be a number from 1e-18"],
    );
}

#[test]
fn colours_must_be_in_range() {
    rejects(
        &with("color   = [0.9, 0.9, 0.9]", "color   = [1.5, 0.9, 0.9]"),
        28,
        &["materials.floor: color", "[0, 1]"],
    );
    rejects(
        &with("intensity = 0.9", "intensity = 1.5"),
        24,
        &["materials.chrome: intensity must be in [0, 1]"],
    );
    rejects(
        &with(
            "intensity = [1.0, 1.0, 1.0]",
            "intensity = [-1.0, 1.0, 1.0]",
        ),
        9,
        &["light #1: intensity", "[0, 1e18]"],
    );
}

#[test]
fn wrong_types_and_lengths_are_explained() {
    rejects(
        &with("radius   = 1.0", "radius   = \"one\""),
        13,
        &["invalid type: string \"one\", expected f64"],
    );
    rejects(
        &with("center   = [0.0, 1.0, 0.0]", "center   = [0.0, 1.0]"),
        12,
        &["invalid length 2, expected an array of length 3"],
    );
}

#[test]
fn material_kinds_and_their_fields_are_checked() {
    rejects(
        &with("kind      = \"mirror\"", "kind      = \"glass\""),
        22,
        &["unknown kind \"glass\"", "\"diffuse\" or \"mirror\""],
    );
    rejects(
        &with(
            "kind    = \"diffuse\"",
            "kind    = \"diffuse\"\ntint = [1.0, 1.0, 1.0]",
        ),
        28,
        &["`tint` is not a field of kind \"diffuse\""],
    );
    rejects(
        &with("color   = [0.9, 0.9, 0.9]\n", ""),
        27,
        &["materials.floor: a diffuse material needs `color`"],
    );
}

#[test]
fn camera_must_be_able_to_see() {
    rejects(
        &with("look_at  = [0.0, 1.0, 0.0]", "look_at  = [0.0, 1.0, 5.0]"),
        4,
        &["look_at must be at least 1e-18 from position, found 0"],
    );
    rejects(
        &with("vfov     = 40.0", "vfov     = 40.0\nup = [0.0, 0.0, 2.0]"),
        6,
        &["parallel to the view direction"],
    );
    let no_camera = GOOD.replacen("[camera]", "[kamera]", 1);
    rejects(&no_camera, 2, &["`kamera`"]);
}

#[test]
fn background_kinds_are_checked() {
    rejects(
        &format!("[background]\nkind = \"sky\"\n{GOOD}"),
        2,
        &["background: unknown kind \"sky\""],
    );
    rejects(
        &format!("[background]\nkind = \"gradient\"\nbottom = [1.0, 1.0, 1.0]\n{GOOD}"),
        2,
        &["background: kind \"gradient\" needs `top`"],
    );
}

#[test]
fn a_missing_file_is_a_clear_error() {
    let err = Scene::load(std::path::Path::new("no/such/scene.toml")).unwrap_err();
    let text = err.to_string();
    assert!(
        text.starts_with("no/such/scene.toml: cannot read the scene file"),
        "{text}"
    );
    assert_eq!(err.location, None);
}

#[test]
fn errors_show_the_offending_line_with_a_caret() {
    let err = rejects(&with("radius   = 1.0", "radius   = -2.5"), 13, &[]);
    let excerpt = err.excerpt.expect("an excerpt");
    assert!(excerpt.contains("13 | radius   = -2.5"), "{excerpt}");
    assert!(excerpt.ends_with("^^^^"), "{excerpt}");
}

#[test]
fn numbers_f32_cannot_hold_are_refused_in_their_own_words() {
    rejects(
        &with("radius   = 1.0", "radius   = 1e39"),
        13,
        &["radius must be a number from 1e-18 to 1e18, found 1e39"],
    );
    rejects(
        &with("radius   = 1.0", "radius   = 1e-50"),
        13,
        &["found 1e-50"],
    );
    rejects(
        &with("position = [0.0, 1.0, 5.0]", "position = [0.0, 1.0, 1e20]"),
        3,
        &["camera: position must be three numbers within ±1e18, found [0, 1, 1e20]"],
    );
    let tiny = with(
        "position = [0.0, 1.0, 5.0]",
        "position = [0.0, 1e-30, 1e-30]",
    )
    .replacen(
        "look_at  = [0.0, 1.0, 0.0]",
        "look_at  = [0.0, 0.0, 0.0]",
        1,
    );
    rejects(
        &tiny,
        4,
        &["look_at must be at least 1e-18 from position, found 1.414213562373095e-30"],
    );
}

#[test]
fn directions_of_any_finite_length_are_normalised() {
    for normal in ["[0.0, 3e38, 3e38]", "[0.0, 1e-30, 0.0]", "[0, 2, 0]"] {
        let source = with(
            "normal   = [0.0, 1.0, 0.0]",
            &format!("normal   = {normal}"),
        );
        let scene = Scene::from_toml(&source, "ok.toml").unwrap();
        let n = scene.planes[0].normal;
        assert!((n.length() - 1.0).abs() < 1e-6, "{normal}: {n}");
    }
}

#[test]
fn integers_are_accepted_where_numbers_are_expected() {
    let source = with("radius   = 1.0", "radius   = 2");
    assert_eq!(
        Scene::from_toml(&source, "ok.toml").unwrap().spheres[0].radius,
        2.0
    );
}

#[test]
fn an_empty_file_asks_for_a_camera() {
    let err = Scene::from_toml("", "empty.toml").unwrap_err();
    assert!(err.to_string().contains("missing field `camera`"), "{err}");
}

#[test]
fn a_top_level_key_after_a_table_gets_a_hint() {
    let source = format!("{GOOD}ambient = [0.1, 0.1, 0.1]\n");
    let err = Scene::from_toml(&source, "late.toml").unwrap_err();
    assert!(
        err.to_string()
            .contains("must come before the first [table]"),
        "{err}"
    );
}

#[test]
fn a_file_that_is_not_text_is_a_clear_error() {
    let dir = std::env::temp_dir().join(format!("workbook-binary-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("binary.toml");
    std::fs::write(&path, [0x5b, 0xff, 0xfe, 0x5d]).unwrap();
    let err = Scene::load(&path).unwrap_err();
    assert!(err.to_string().contains("not UTF-8 text"), "{err}");
    let err = Scene::load(&dir).unwrap_err();
    assert!(
        err.to_string().contains("cannot read the scene file"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
