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
        &[
            "unknown kind \"glass\"",
            "\"diffuse\", \"mirror\" or \"dielectric\"",
        ],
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

#[test]
fn too_long_arrays_are_refused_like_short_ones() {
    let err = rejects(
        &with("center   = [0.0, 1.0, 0.0]", "center   = [1, 2, 3, 4]"),
        12,
        &["invalid length 4, expected an array of length 3 (3 numbers)"],
    );
    assert_eq!(err.location, Some((12, 12)), "at the array's `[`");
    let err = rejects(
        &with(
            "vfov     = 40.0",
            "vfov     = 40.0\nup = [0, 1, 0, \"junk\", {a = 1}]",
        ),
        6,
        &["invalid length 5, expected an array of length 3 (3 numbers)"],
    );
    assert_eq!(err.location, Some((6, 6)));
    rejects(
        &with("center   = [0.0, 1.0, 0.0]", "center   = [0.0, 1.0]"),
        12,
        &["invalid length 2, expected an array of length 3 (3 numbers)"],
    );
    rejects(
        &with("center   = [0.0, 1.0, 0.0]", "center   = []"),
        12,
        &["invalid length 0, expected an array of length 3 (3 numbers)"],
    );
    // Every triple of the format is read the same way.
    for triple in [
        "position = [0.0, 1.0, 5.0]",
        "intensity = [1.0, 1.0, 1.0]",
        "normal   = [0.0, 1.0, 0.0]",
        "tint      = [1.0, 1.0, 1.0]",
        "color = [0.2, 0.2, 0.2]",
    ] {
        let longer = triple.replacen(']', ", 0]", 1);
        let source = with(triple, &longer);
        let err = Scene::from_toml(&source, "bad.toml").unwrap_err();
        assert!(
            err.to_string().contains("invalid length 4"),
            "{longer}: {err}"
        );
    }
}

/// The unit normal of the plane when its normal is written as `normal`.
fn plane_normal(normal: &str) -> common::Vec3 {
    let source = with(
        "normal   = [0.0, 1.0, 0.0]",
        &format!("normal   = {normal}"),
    );
    match Scene::from_toml(&source, "ok.toml") {
        Ok(scene) => scene.planes[0].normal,
        Err(err) => panic!("{normal} refused: {err}"),
    }
}

#[test]
fn directions_too_long_or_too_short_to_square_are_still_directions() {
    use common::Vec3;
    let diagonal = std::f32::consts::FRAC_1_SQRT_2;
    for (normal, expected) in [
        ("[0, 1e300, 0]", Vec3::Y),
        ("[0, -1e-200, 0]", -Vec3::Y),
        ("[1e-310, 0, 0]", Vec3::X),
        ("[1e300, 0, 1e300]", Vec3::new(diagonal, 0.0, diagonal)),
        ("[1e-200, 1e-200, 0]", Vec3::new(diagonal, diagonal, 0.0)),
        (
            "[1.7e308, 1.7e308, 1.7e308]",
            Vec3::splat(1.0 / 3f32.sqrt()),
        ),
    ] {
        let n = plane_normal(normal);
        assert!((n - expected).length() < 1e-6, "{normal}: {n}");
    }
    let source = with("vfov     = 40.0", "vfov     = 40.0\nup = [0, 1e-300, 0]");
    assert_eq!(
        Scene::from_toml(&source, "ok.toml").unwrap().camera.up,
        Vec3::Y
    );
}

#[test]
fn a_vfov_that_f32_cannot_hold_is_refused() {
    for bad in ["1e-50", "1e-36", "179.999999", "179.999996"] {
        rejects(
            &with("vfov     = 40.0", &format!("vfov     = {bad}")),
            5,
            &[
                "camera: vfov must be in (0, 180) degrees (at least 1e-35",
                "below 180 once rounded to f32",
            ],
        );
    }
    // The limits themselves are fine: 179.99998 is the largest f32 below 180.
    for good in ["1e-35", "179.99998", "0.05"] {
        let source = with("vfov     = 40.0", &format!("vfov     = {good}"));
        let scene = Scene::from_toml(&source, "ok.toml").unwrap();
        let vfov: f32 = good.parse().unwrap();
        assert_eq!(scene.camera.vfov, vfov);
    }
}

#[test]
fn a_camera_that_rounding_to_f32_would_blind_is_refused() {
    // 1 apart in f64, the same point in f32 (near 1e10 f32s are 1024 apart).
    let source = with("position = [0.0, 1.0, 5.0]", "position = [1e10, 1.0, 5.0]").replacen(
        "look_at  = [0.0, 1.0, 0.0]",
        "look_at  = [10000000001, 1.0, 5.0]",
        1,
    );
    rejects(
        &source,
        4,
        &["camera: look_at", "are the same point once rounded to f32"],
    );
    // Not parallel to up in f64 (the view tilts by 500 / 1e6 = 5e-4 from straight down),
    // parallel once rounded (10000000500 is 1e10 in f32).
    let source = with("position = [0.0, 1.0, 5.0]", "position = [1e10, 1e6, 0.0]").replacen(
        "look_at  = [0.0, 1.0, 0.0]",
        "look_at  = [10000000500, 0.0, 0.0]",
        1,
    );
    rejects(&source, 4, &["rounded to f32, is parallel to up"]);
}

use testkit::scratch;

#[test]
fn only_regular_files_are_read_as_scenes() {
    let dir = scratch("kinds");
    let err = Scene::load(&dir).unwrap_err();
    assert!(
        err.to_string()
            .contains("it is a folder, not a regular file"),
        "{err}"
    );
    assert!(
        err.to_string().starts_with(&dir.display().to_string()),
        "{err}"
    );
    #[cfg(target_os = "linux")]
    {
        let err = Scene::load(std::path::Path::new("/dev/zero")).unwrap_err();
        assert_eq!(
            err.to_string(),
            "/dev/zero: cannot read the scene file: it is a device, not a regular file"
        );
    }
    // A symbolic link to a scene is read like the scene.
    #[cfg(unix)]
    {
        let scene = dir.join("real.toml");
        std::fs::write(&scene, GOOD).unwrap();
        let link = dir.join("link.toml");
        std::os::unix::fs::symlink(&scene, &link).unwrap();
        assert_eq!(Scene::load(&link).unwrap().spheres.len(), 1);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn a_named_pipe_is_refused_at_once_not_waited_on() {
    let dir = scratch("fifo");
    let fifo = dir.join("scene.toml");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.is_ok_and(|s| s.success()), "mkfifo failed");
    let (sender, receiver) = std::sync::mpsc::channel();
    let path = fifo.clone();
    std::thread::spawn(move || sender.send(Scene::load(&path).map(|_| ())));
    let result = receiver.recv_timeout(std::time::Duration::from_secs(5));
    if result.is_err() {
        // Release the reader that is stuck waiting for a writer, then fail.
        let _ = std::fs::OpenOptions::new().write(true).open(&fifo);
        panic!("loading a named pipe as a scene waited for a writer");
    }
    let err = result.unwrap().unwrap_err();
    assert!(
        err.to_string()
            .contains("it is a named pipe (FIFO), not a regular file"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn scene_files_are_capped_at_one_mebibyte() {
    let dir = scratch("size");
    let path = dir.join("big.toml");
    let cap = common::scene_file::MAX_SCENE_BYTES as usize;
    assert_eq!(cap, 1024 * 1024);
    // A valid scene padded with a comment to exactly the cap loads; one byte more does not.
    let mut source = format!("{GOOD}#");
    source += &"x".repeat(cap - source.len() - 1);
    source += "\n";
    assert_eq!(source.len(), cap);
    std::fs::write(&path, &source).unwrap();
    assert_eq!(Scene::load(&path).unwrap().spheres.len(), 1);
    source.insert(source.len() - 1, 'x');
    std::fs::write(&path, &source).unwrap();
    let err = Scene::load(&path).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!(
            "{}: the scene file is larger than 1048576 bytes (1 MiB), the most a scene file \
             may be",
            path.display()
        )
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[cfg(unix)]
#[test]
fn a_scene_path_that_is_not_utf8_works_and_is_named_in_errors() {
    use std::os::unix::ffi::OsStrExt;
    let dir = scratch("non-utf8");
    let path = dir.join(std::ffi::OsStr::from_bytes(b"sc\xffne.toml"));
    std::fs::write(&path, GOOD).unwrap();
    assert_eq!(Scene::load(&path).unwrap().spheres.len(), 1);
    std::fs::write(&path, GOOD.replacen("radius   = 1.0", "radius   = 0", 1)).unwrap();
    let err = Scene::load(&path).unwrap_err();
    assert!(err.to_string().contains("sc\u{fffd}ne.toml:13:"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `GOOD` with its mirror turned into a dielectric whose table body is `fields`.
fn with_dielectric(fields: &str) -> String {
    with(
        "kind      = \"mirror\"\ntint      = [1.0, 1.0, 1.0]\nintensity = 0.9",
        &format!("kind = \"dielectric\"\n{fields}"),
    )
}

/// The line of `GOOD` that its `[materials.chrome]` body starts on (`kind`).
const CHROME_BODY_LINE: usize = 22;

/// `source` written to a file and loaded as a lesson loads it: the error names the file, the
/// line and column and `words`, and is bad input (exit code 2).
#[track_caller]
fn rejected_on_load(test: &str, source: &str, line: usize, words: &[&str]) {
    let dir = scratch(test);
    let path = dir.join("glass.toml");
    std::fs::write(&path, source).unwrap();
    let err = common::cli::load_scene(&path).unwrap_err();
    assert_eq!(common::cli::exit_code(&err), 2);
    let text = format!("{err:#}");
    let location = format!("glass.toml:{line}:");
    assert!(text.contains(&location), "{location} missing from:\n{text}");
    let column = text.split(&location).nth(1).unwrap();
    assert!(
        column.split(':').next().unwrap().parse::<u32>().is_ok(),
        "no column in:\n{text}"
    );
    for word in words {
        assert!(text.contains(word), "{word:?} missing from:\n{text}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_dielectric_with_a_name_or_a_number_is_good() {
    for (ior, expected) in [("\"water\"", 1.333), ("1.5", 1.5), ("2", 2.0)] {
        let scene = Scene::from_toml(&with_dielectric(&format!("ior = {ior}")), "g.toml").unwrap();
        let common::material::Material::Dielectric(glass) = &scene.materials[0] else {
            panic!("not a dielectric");
        };
        assert_eq!(glass.ior, expected);
        assert!(!glass.thin_walled, "solid unless told");
    }
}

#[test]
fn ior_out_of_range_or_nan_is_refused() {
    let names =
        "vacuum, air, ice, water, ethanol, fused-silica, oil, glass, quartz, sapphire, diamond";
    for (value, test) in [
        ("0", "ior-zero"),
        ("-1.5", "ior-negative"),
        ("nan", "ior-nan"),
        ("10.5", "ior-large"),
        // 0 once it is the f32 the renderer uses; and just below the smallest index.
        ("1e-300", "ior-rounds-to-zero"),
        ("0.0999", "ior-small"),
    ] {
        let source = with_dielectric(&format!("ior = {value}"));
        rejects(
            &source,
            CHROME_BODY_LINE + 1,
            &["materials.chrome: ior", "from 0.1 to 10", names],
        );
        rejected_on_load(
            test,
            &source,
            CHROME_BODY_LINE + 1,
            &["materials.chrome: ior"],
        );
    }
}

#[test]
fn an_unknown_ior_name_lists_the_known_ones() {
    let source = with_dielectric("ior = \"glas\"");
    rejects(
        &source,
        CHROME_BODY_LINE + 1,
        &[
            "materials.chrome: ior",
            "\"glas\"",
            "vacuum, air, ice, water, ethanol, fused-silica, oil, glass, quartz, sapphire, diamond",
        ],
    );
    rejected_on_load("ior-name", &source, CHROME_BODY_LINE + 1, &["glas"]);
}

#[test]
fn an_ior_of_the_wrong_type_is_refused() {
    for (value, test) in [("true", "ior-bool"), ("[1.5]", "ior-array")] {
        let source = with_dielectric(&format!("ior = {value}"));
        rejects(
            &source,
            CHROME_BODY_LINE + 1,
            &["ior", "a number or the name of a medium"],
        );
        rejected_on_load(test, &source, CHROME_BODY_LINE + 1, &["ior"]);
    }
}

#[test]
fn thin_walled_must_be_a_bool() {
    let source = with_dielectric("ior = 1.5\nthin_walled = \"yes\"");
    rejects(&source, CHROME_BODY_LINE + 2, &["thin_walled", "bool"]);
    rejected_on_load(
        "thin-walled",
        &source,
        CHROME_BODY_LINE + 2,
        &["thin_walled"],
    );
}

#[test]
fn a_dielectric_needs_an_ior() {
    let source = with_dielectric("thin_walled = true");
    rejects(
        &source,
        CHROME_BODY_LINE,
        &["materials.chrome", "a dielectric material needs `ior`"],
    );
    rejected_on_load("ior-missing", &source, CHROME_BODY_LINE, &["needs `ior`"]);
}

#[test]
fn ior_on_a_diffuse_material_is_refused() {
    let source = with(
        "checker = { color = [0.2, 0.2, 0.2], size = 1.0 }",
        "checker = { color = [0.2, 0.2, 0.2], size = 1.0 }\nior = 1.5",
    );
    let line = GOOD.lines().count() + 1;
    rejects(
        &source,
        line,
        &[
            "materials.floor",
            "`ior` is not a field of kind \"diffuse\"",
        ],
    );
    rejected_on_load("ior-diffuse", &source, line, &["`ior`"]);
}

/// `GOOD` with an environment map `sky.exr` of 4 × 2 texels, texel (3, 1) set to `bad`,
/// behind it at `intensity`, loaded from a file in a scratch folder.
fn with_sky(test: &str, bad: [f32; 3], intensity: &str) -> Result<Scene, SceneError> {
    let dir = scratch(test);
    let mut sky = image::Rgb32FImage::from_pixel(4, 2, image::Rgb([0.5, 0.5, 0.5]));
    sky.put_pixel(3, 1, image::Rgb(bad));
    sky.save(dir.join("sky.exr")).unwrap();
    let source = with(
        "[[light]]",
        &format!(
            "[background]\nkind = \"envmap\"\npath = \"sky.exr\"\nintensity = {intensity}\n\n\
             [[light]]"
        ),
    );
    let path = dir.join("scene.toml");
    std::fs::write(&path, source).unwrap();
    let result = Scene::load(&path);
    std::fs::remove_dir_all(&dir).unwrap();
    result
}

#[test]
fn an_environment_map_with_a_texel_that_is_not_a_number_is_refused_by_name_and_place() {
    for (value, shown) in [
        (f32::NAN, "NaN"),
        (f32::INFINITY, "inf"),
        (f32::NEG_INFINITY, "-inf"),
    ] {
        let err = with_sky("sky-nan", [0.5, 0.5, value], "1").unwrap_err();
        let text = err.to_string();
        assert!(text.contains("sky.exr"), "{text}");
        assert!(
            text.contains(&format!(
                "texel (column 3, row 1) is {shown}: every texel must be"
            )),
            "{text}"
        );
        assert_eq!(err.location.map(|(line, _)| line), Some(9), "{text}");
    }
}

#[test]
fn an_environment_map_brighter_than_any_radiance_may_be_is_refused() {
    // 1e17 is allowed alone, not times 100; 1e30 is never.
    assert!(with_sky("sky-bright-ok", [1e17, 0.0, 0.0], "1").is_ok());
    // Exactly the bound is allowed: 1e9 and 1e9 are exact in f32, and so is their product,
    // 1e18, in f64.
    assert!(with_sky("sky-bright-edge", [1e9, 0.0, 0.0], "1e9").is_ok());
    assert!(with_sky("sky-bright-over", [1.0000001e9, 0.0, 0.0], "1e9").is_err());
    let err = with_sky("sky-bright", [1e17, 0.0, 0.0], "100").unwrap_err();
    let text = err.to_string();
    assert!(
        text.contains("the texel at column 3, row 1 is 9.99999984")
            && text.contains("which times intensity 100 is 9.99999984")
            && text.contains("e18: a radiance must be at most 1e18"),
        "{text}"
    );
    let err = with_sky("sky-huge", [0.0, 1e30, 0.0], "1").unwrap_err();
    assert!(
        err.to_string().contains("is 1.0000000150474662e30"),
        "{err}"
    );
}

#[test]
fn negative_texels_are_read_as_zero() {
    let scene = with_sky("sky-negative", [-0.25, 0.5, -1e-6], "1").unwrap();
    let common::scene::Background::Environment { map, .. } = &scene.background else {
        panic!("no map");
    };
    // Looked up at the centre of texel (3, 1): straight at it, the negative channels are 0.
    let (u, v) = (3.5f32 / 4.0, 1.5f32 / 2.0);
    let (phi, theta) = (u * std::f32::consts::TAU, v * std::f32::consts::PI);
    let dir = common::Vec3::new(
        theta.sin() * phi.sin(),
        theta.cos(),
        -theta.sin() * phi.cos(),
    );
    let texel = map.radiance(dir);
    assert!(texel.x.abs() < 1e-6 && texel.z.abs() < 1e-6, "{texel}");
    assert!((texel.y - 0.5).abs() < 1e-4, "{texel}");
    assert_eq!(map.brightest().2, 0.5);
}

#[test]
fn control_characters_in_a_scene_never_reach_the_message_raw() {
    // An ESC sequence in a material's name, a BEL and a C1 CSI in a comment on the bad line.
    let source = with(
        "[materials.chrome]\nkind      = \"mirror\"\ntint      = [1.0, 1.0, 1.0]\nintensity = 0.9",
        "[materials.\"c\u{1b}]0;owned\u{7}\"]\nkind      = \"mirror\"\ntint      = [1.0, 1.0, 1.0]\n\
         intensity = 7 # \u{7}\u{9b}2J",
    )
    .replace("material = \"chrome\"", "material = \"c\u{1b}]0;owned\u{7}\"");
    let err = rejects(&source, 24, &["intensity"]);
    let text = err.to_string();
    assert!(
        !text.chars().any(|c| c.is_control() && c != '\n'),
        "{text:?}"
    );
    assert!(text.contains("# \\u{7}\\u{9b}2J"), "{text}");
}

/// `priority` belongs to dielectrics, is a whole number from -1000 to 1000, and defaults to 0.
#[test]
fn priorities_are_whole_numbers_of_dielectrics() {
    let glass = |priority: &str| {
        with(
            "kind      = \"mirror\"\ntint      = [1.0, 1.0, 1.0]\nintensity = 0.9",
            &format!("kind = \"dielectric\"\nior  = \"glass\"\n{priority}"),
        )
    };
    let priority_of =
        |source: &str| match Scene::from_toml(source, "good.toml").unwrap().materials[0] {
            common::material::Material::Dielectric(glass) => glass.priority,
            ref other => panic!("{other:?}"),
        };
    assert_eq!(priority_of(&glass("")), 0, "the default");
    assert_eq!(priority_of(&glass("priority = -1000")), -1000);
    assert_eq!(priority_of(&glass("priority = 1000")), 1000);
    rejects(
        &glass("priority = 1001"),
        24,
        &[
            "materials.chrome: priority must be a whole number from -1000 to 1000",
            "found 1001",
        ],
    );
    rejects(&glass("priority = -1001"), 24, &["found -1001"]);
    // Quoted as written, every digit: not as the f64 it was read into.
    rejects(&glass("priority = 99999999999"), 24, &["found 99999999999"]);
    rejects(
        &glass("priority = 123456789012345678901.5"),
        24,
        &["found 123456789012345678901.5"],
    );
    // Not whole as written, though it reads as the f64 1000.
    rejects(
        &glass("priority = 1000.0000000000001"),
        24,
        &["whole number", "found 1000.0000000000001"],
    );
    assert_eq!(
        priority_of(&glass("priority = 1.5e1")),
        15,
        "whole as written"
    );
    assert_eq!(priority_of(&glass("priority = -2.000")), -2);
    rejects(&glass("priority = 1.5"), 24, &["whole number", "found 1.5"]);
    rejects(&glass("priority = nan"), 24, &["priority"]);
    rejects(
        &with("intensity = 0.9", "intensity = 0.9\npriority = 1"),
        25,
        &["`priority` is not a field of kind \"mirror\""],
    );
}

/// A scene of `count` dielectric balls of glass, nested round the origin (radius 9, 8, ...), the
/// camera at `camera`.
fn nested_glass(count: usize, camera: [f64; 3]) -> String {
    let mut scene = format!(
        "[camera]\nposition = [{}, {}, {}]\nlook_at = [0.0, 0.0, -20.0]\nvfov = 40.0\n\n\
         [materials.glass]\nkind = \"dielectric\"\nior = 1.5\n",
        camera[0], camera[1], camera[2]
    );
    for i in 0..count {
        scene += &format!(
            "\n[[sphere]]\ncenter = [0.0, 0.0, {}]\nradius = {}\nmaterial = \"glass\"\n",
            0.1 * i as f64,
            9 - i
        );
    }
    scene
}

/// A ray keeps at most eight media: a glass ball holding eight inner balls (nine deep) is
/// refused at the ninth ball, naming the point and all nine; eight deep renders.
#[test]
fn more_than_eight_nested_media_are_refused() {
    let outside = [0.0, 0.0, 40.0];
    assert!(Scene::from_toml(&nested_glass(8, outside), "eight.toml").is_ok());
    // The ninth [[sphere]] table: 8 lines of header, 5 a sphere, its center the 3rd line.
    rejects(
        &nested_glass(9, outside),
        8 + 5 * 8 + 3,
        &[
            "sphere #9: the point [0, 0, 0]",
            "lies inside 9 transparent objects at once (spheres #1, #2, #3, #4, #5, #6, #7, \
             #8, #9)",
            "at most 8 transparent objects may contain one point",
        ],
    );
}

/// Overlapping, not nested: nine balls each of whose centres lies outside the others, all
/// overlapping round the origin.
#[test]
fn more_than_eight_overlapping_media_are_refused() {
    let mut scene = nested_glass(0, [0.0, 0.0, 40.0]);
    for i in 0..9 {
        let side = if i % 2 == 0 { 1.0 } else { -1.0 };
        scene += &format!(
            "\n[[sphere]]\ncenter = [{}, 0.0, 0.0]\nradius = 1.5\nmaterial = \"glass\"\n",
            side * (1.0 + 0.01 * i as f64)
        );
    }
    rejects(
        &scene,
        8 + 5 * 8 + 3,
        &["sphere #9", "inside 9 transparent objects"],
    );
}

/// A camera inside nine media would start every ray with the outermost forgotten: refused at
/// the camera's position, which names the nine.
#[test]
fn a_camera_inside_more_than_eight_media_is_refused() {
    let inside = [0.0, 0.0, 0.85];
    rejects(
        &nested_glass(9, inside),
        2,
        &[
            "camera: position [0, 0, 0.85] lies inside 9 transparent objects (spheres #1",
            "#9)",
            "at most 8",
        ],
    );
    assert!(Scene::from_toml(&nested_glass(8, inside), "eight.toml").is_ok());
}
