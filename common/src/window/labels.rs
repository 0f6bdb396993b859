//! What tells two frames apart, in the words the room reads: only the settings that differ,
//! the lesson's own concept first ([`Lesson::CONCEPT`]), as `--compare`'s picture labels them.

use crate::lesson::Lesson;

/// Where `field` stands in the lesson's concept: its place there, or after all of it.
fn concept_place<L: Lesson>(field: &L::Field) -> usize {
    L::CONCEPT
        .iter()
        .position(|c| c == field)
        .unwrap_or(L::CONCEPT.len())
}

/// Every keyed setting of `lesson` in the order the room reads them: its concept's, then
/// those changed since `start` (the switches the window opened with), then the rest; and how
/// many of them are the concept's and the changed ones (what the title names).
pub fn by_interest<L: Lesson>(lesson: &L, start: &L) -> (Vec<String>, usize) {
    let opened = start.settings();
    let mut settings = lesson.settings();
    let rank = |(field, words): &(L::Field, String)| {
        if L::CONCEPT.contains(field) {
            0
        } else if !opened.iter().any(|(_, w)| w == words) {
            1
        } else {
            2
        }
    };
    // A stable sort: within each group the declared order stays.
    settings.sort_by_key(|setting| (rank(setting), concept_place::<L>(&setting.0)));
    let named = settings.iter().filter(|s| rank(s) < 2).count();
    (
        settings.into_iter().map(|(_, words)| words).collect(),
        named,
    )
}

/// The settings of `this` that `other` does not share, concept first: "max-depth 2".
pub fn differing<L: Lesson>(this: &L, other: &L) -> Vec<String> {
    let theirs = other.settings();
    let mut mine = this.settings();
    mine.retain(|setting| !theirs.contains(setting));
    mine.sort_by_key(|(field, _)| concept_place::<L>(field));
    mine.into_iter().map(|(_, words)| words).collect()
}

/// What one side of a comparison is called: its differing settings, or, when there are none,
/// "same switches".
pub fn side_words(differing: &[String]) -> String {
    if differing.is_empty() {
        "same switches".to_string()
    } else {
        differing.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::switch::{Cycle, Flip, Steps, Toggle};

    #[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
    enum Model {
        Exact,
        Rough,
    }

    crate::switches! {
        /// A lesson whose concept is declared last and first, in the other order.
        #[derive(clap::Args, Clone, Debug)]
        struct Late {
            /// On or off
            #[arg(long, value_enum, default_value_t = Toggle::On)]
            reflections: Toggle => key(R, Flip),
            /// A model
            #[arg(long, value_enum, default_value_t = Model::Exact)]
            model: Model => key(F, Cycle),
            /// A depth
            #[arg(long, default_value_t = 8)]
            max_depth: u32 => key(D, Steps { max: 15 }),
        }
    }

    crate::lesson::dark_lesson!(Late, "late", concept: [max_depth, reflections]);

    #[test]
    fn the_concept_comes_first_and_the_rest_keep_their_order() {
        assert_eq!(
            by_interest(&Late::default(), &Late::default()).0,
            ["max-depth 8", "reflections on", "model exact"]
        );
    }

    #[test]
    fn the_concept_comes_first_then_what_changed_since_the_window_opened() {
        let start = Late::default();
        let changed = Late {
            model: Model::Rough,
            ..Late::default()
        };
        assert_eq!(
            by_interest(&changed, &start),
            (
                vec![
                    "max-depth 8".to_string(),
                    "reflections on".to_string(),
                    "model rough".to_string()
                ],
                3
            )
        );
        assert_eq!(by_interest(&start, &start).1, 2, "the concept alone");
    }

    #[test]
    fn each_side_names_only_what_differs_concept_first() {
        let a = Late::default();
        let b = Late {
            max_depth: 2,
            model: Model::Rough,
            ..Late::default()
        };
        assert_eq!(differing(&a, &b), ["max-depth 8", "model exact"]);
        assert_eq!(differing(&b, &a), ["max-depth 2", "model rough"]);
        // In the concept's order, whatever the order they are declared in.
        let c = Late {
            reflections: Toggle::Off,
            ..b.clone()
        };
        assert_eq!(
            differing(&c, &a),
            ["max-depth 2", "reflections off", "model rough"]
        );
        assert!(differing(&a, &a.clone()).is_empty());
        assert_eq!(side_words(&differing(&a, &a.clone())), "same switches");
        assert_eq!(side_words(&differing(&b, &a)), "max-depth 2, model rough");
    }
}
