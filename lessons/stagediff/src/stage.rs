//! The six lessons as stages to compare: each one's tracer as a student reads it (its
//! `src/lib.rs`, built into this program so that it runs from any folder), its switches as its
//! own clap declaration lists them, and its render, with its default switches or others.

use std::path::PathBuf;

use anyhow::Result;
use common::cli::switches_given;
use common::lesson::{Lesson, estimate_lesson, render_lesson_estimated, scenes_dir};
#[cfg(doc)]
use common::render::MAX_RAYS;
use common::render::{CostEstimate, Frame, RenderSettings, Renderer};
use common::scene::Scene;

/// One lesson, as `stagediff` compares it.
#[derive(Debug)]
pub struct Stage {
    /// Its number, 1 to 6.
    pub number: u8,
    /// Its package name, `lesson03_snell`.
    pub name: &'static str,
    /// Its tracer's path from the workbook's top folder, as the diff's file headers name it.
    pub path: &'static str,
    /// Its tracer, `src/lib.rs`, as it was when this program was built.
    pub source: &'static str,
    switches: fn() -> Vec<Switch>,
    setup: fn(Option<&str>, &str) -> Result<Setup>,
}

impl Stage {
    /// The lesson's switches, in the order it declares them.
    pub fn switches(&self) -> Vec<Switch> {
        (self.switches)()
    }

    /// The lesson with its default switches, or with `switches` (`"--max-depth 2"`, split at
    /// white space) on top, parsed by the lesson's own command line: a flag it does not know,
    /// a bad value or a flag that is not a switch (`--width`) is bad input, its message naming
    /// `--switches` and the picture `whose` (`"B"`).
    pub fn setup(&self, switches: Option<&str>, whose: &str) -> Result<Setup> {
        (self.setup)(switches, whose)
    }

    /// The lesson's own scene, `scenes/<name>.toml`.
    pub fn default_scene(&self) -> PathBuf {
        scenes_dir().join(format!("{}.toml", self.name))
    }

    /// The number as file names write it: `03`.
    pub fn number_text(&self) -> String {
        format!("{:02}", self.number)
    }
}

/// A lesson's switch: its flag, and its key in the window if it has one.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Switch {
    /// The long flag without its dashes: `tir`, `n-squared`.
    pub flag: String,
    /// The key's label, `I`; `None` for a flag without a key.
    pub key: Option<String>,
}

impl std::fmt::Display for Switch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.key {
            Some(key) => write!(f, "--{} (key {key})", self.flag),
            None => write!(f, "--{}", self.flag),
        }
    }
}

/// The switches of lesson `L`, from its clap declaration, each with the key its
/// [`SwitchSet::keys`] binds to it.
pub fn switches_of<L: Lesson>() -> Vec<Switch> {
    let command = L::augment_args(clap::Command::new("switches"));
    let keys = L::keys();
    command
        .get_arguments()
        .filter_map(|arg| arg.get_long())
        .map(|flag| {
            // A key's action is written "<flag> ..." ("tir on/off", "ior through the named
            // media ..."): `Press::action` is handed the flag's name to start it with.
            let key = keys
                .iter()
                .find(|binding| {
                    binding
                        .action
                        .strip_prefix(flag)
                        .is_some_and(|rest| rest.starts_with(' '))
                })
                .map(|binding| binding.label.to_string());
            Switch {
                flag: flag.to_string(),
                key,
            }
        })
        .collect()
}

/// A lesson's render of a scene, its switches set, once estimated.
type RenderFn = Box<dyn Fn(&Scene, RenderSettings, &Renderer, &CostEstimate) -> Frame>;
/// What that render will cost.
type EstimateFn = Box<dyn Fn(&Scene, RenderSettings, &Renderer) -> CostEstimate>;

/// A lesson with its switches set, ready to render.
pub struct Setup {
    /// The switches given on top of its defaults, one space apart (`--max-depth 2`); `None`
    /// with its defaults.
    pub switches: Option<String>,
    estimate: EstimateFn,
    render: RenderFn,
}

impl Setup {
    /// What the lesson on `scene` at `settings` will cost, judged before it renders
    /// ([`Renderer::estimate`]); `stagediff` refuses a render past [`MAX_RAYS`], as a lesson
    /// does, before either renders.
    pub fn estimate(
        &self,
        scene: &Scene,
        settings: RenderSettings,
        renderer: &Renderer,
    ) -> CostEstimate {
        (self.estimate)(scene, settings, renderer)
    }

    /// The lesson on `scene` at `settings`, estimated to cast `estimate`
    /// ([`Setup::estimate`]): its progress is of rays against it.
    pub fn render(
        &self,
        scene: &Scene,
        settings: RenderSettings,
        renderer: &Renderer,
        estimate: &CostEstimate,
    ) -> Frame {
        (self.render)(scene, settings, renderer, estimate)
    }
}

fn setup_of<L: Lesson + Default>(switches: Option<&str>, whose: &str) -> Result<Setup> {
    let lesson = match switches {
        Some(switches) => switches_given::<L>("--switches", whose, &[], switches)?,
        None => L::default(),
    };
    let estimated = lesson.clone();
    Ok(Setup {
        switches: switches.map(|text| text.split_whitespace().collect::<Vec<_>>().join(" ")),
        estimate: Box::new(move |scene, settings, renderer| {
            estimate_lesson(&estimated, scene, settings, renderer)
        }),
        render: Box::new(move |scene, settings, renderer, estimate| {
            render_lesson_estimated(&lesson, scene, settings, renderer, estimate)
        }),
    })
}

/// The [`Stage`] of lesson number `$number`, the package `$package`.
macro_rules! stage {
    ($number:literal, $package:ident) => {
        Stage {
            number: $number,
            name: <$package::Switches as Lesson>::NAME,
            path: concat!("lessons/", stringify!($package), "/src/lib.rs"),
            source: include_str!(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../",
                stringify!($package),
                "/src/lib.rs"
            )),
            switches: switches_of::<$package::Switches>,
            setup: setup_of::<$package::Switches>,
        }
    };
}

/// Every lesson, in order.
pub static STAGES: [Stage; 6] = [
    stage!(1, lesson01_mirror),
    stage!(2, lesson02_epsilon),
    stage!(3, lesson03_snell),
    stage!(4, lesson04_tir),
    stage!(5, lesson05_fresnel),
    stage!(6, lesson06_ray_depth),
];

/// The lesson `text` names: its number (`3`, `03`), or its name, whole or up to its number
/// (`lesson03_snell`, `lesson03`). The message of an error says what is accepted.
pub fn parse_stage(text: &str) -> Result<&'static Stage, String> {
    let digits = text.strip_prefix("lesson").unwrap_or(text);
    // `lesson03_snell`, given whole, must be the lesson's own name: `lesson03_tir` is none.
    let whole_name = digits.contains('_');
    let number = digits.split_once('_').map_or(digits, |(number, _)| number);
    // Digits only: `u8::from_str` would take "+3" too.
    let is_number = (1..=2).contains(&number.len()) && number.bytes().all(|b| b.is_ascii_digit());
    let found = is_number
        .then(|| number.parse::<u8>().ok())
        .flatten()
        .and_then(|n| STAGES.iter().find(|stage| stage.number == n))
        .filter(|stage| !whole_name || stage.name == text);
    found.ok_or_else(|| {
        let names: Vec<&str> = STAGES.iter().map(|stage| stage.name).collect();
        format!(
            "no lesson {text:?}: give a number from 1 to {} (3 or 03) or a name (lesson03 or \
             lesson03_snell); the lessons are {}",
            STAGES.len(),
            names.join(", ")
        )
    })
}

/// The key-less name of each flag of `L`, as [`flag_name`] writes a field's.
#[cfg(test)]
fn field_flags<L: Lesson>() -> Vec<String> {
    use common::switch::flag_name;
    let command = L::augment_args(clap::Command::new("switches"));
    command
        .get_arguments()
        .map(|arg| flag_name(arg.get_id().as_str()))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stages_are_numbered_in_order_and_named_after_their_folders() {
        for (i, stage) in STAGES.iter().enumerate() {
            assert_eq!(usize::from(stage.number), i + 1);
            assert!(stage.name.starts_with(&format!("lesson{:02}_", i + 1)));
            assert_eq!(stage.path, format!("lessons/{}/src/lib.rs", stage.name));
            assert!(stage.source.contains(&format!("\"{}\"", stage.name)));
        }
        assert_eq!(STAGES[2].number_text(), "03");
    }

    #[test]
    fn a_lesson_is_found_by_its_number_or_its_name() {
        for text in ["3", "03", "lesson03", "lesson3", "lesson03_snell"] {
            assert_eq!(
                parse_stage(text).map(|s| s.name),
                Ok("lesson03_snell"),
                "{text}"
            );
        }
        assert_eq!(parse_stage("6").map(|s| s.name), Ok("lesson06_ray_depth"));
        for bad in [
            "0",
            "7",
            "07",
            "003",
            "",
            "lesson",
            "lesson07",
            "lesson03_tir",
            "lesson03_",
            "x3",
            "3_snell",
            "-3",
            "+3",
            "lesson06_ray_depth_",
        ] {
            let err = parse_stage(bad).unwrap_err();
            assert!(
                err.starts_with(&format!("no lesson {bad:?}: ")),
                "{bad}: {err}"
            );
        }
        assert!(
            parse_stage("07")
                .unwrap_err()
                .contains("lesson01_mirror, lesson02_epsilon")
        );
    }

    /// Each switch is found by its field's flag, and each key is bound to exactly one
    /// switch: the key list and the flags agree.
    #[test]
    fn every_key_belongs_to_one_switch() {
        fn check<L: Lesson>() {
            let switches = switches_of::<L>();
            let flags: Vec<&str> = switches.iter().map(|s| s.flag.as_str()).collect();
            assert_eq!(flags, field_flags::<L>(), "{}", L::NAME);
            for binding in L::keys() {
                let owners = switches
                    .iter()
                    .filter(|s| s.key.as_deref() == Some(binding.label.as_ref()))
                    .count();
                assert_eq!(owners, 1, "{}: key {}", L::NAME, binding.label);
            }
        }
        check::<lesson01_mirror::Switches>();
        check::<lesson02_epsilon::Switches>();
        check::<lesson03_snell::Switches>();
        check::<lesson04_tir::Switches>();
        check::<lesson05_fresnel::Switches>();
        check::<lesson06_ray_depth::Switches>();
        let tir = switches_of::<lesson04_tir::Switches>();
        assert!(tir.contains(&Switch {
            flag: "tir".into(),
            key: Some("I".into())
        }));
        assert!(tir.contains(&Switch {
            flag: "epsilon".into(),
            key: None
        }));
    }

    #[test]
    fn a_switch_shows_its_flag_and_key() {
        let keyed = Switch {
            flag: "tir".into(),
            key: Some("I".into()),
        };
        assert_eq!(keyed.to_string(), "--tir (key I)");
        let bare = Switch {
            flag: "epsilon".into(),
            key: None,
        };
        assert_eq!(bare.to_string(), "--epsilon");
    }
}
