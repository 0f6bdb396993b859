//! The one line that says what the switches of lesson B are to those of lesson A: the ones it
//! adds, the ones it drops, the ones whose key changed, and how many it keeps.
//!
//! ```text
//! lesson04_tir adds --tir (key I); keeps all 9 switches of lesson03_snell
//! ```

use crate::stage::Switch;

/// How the switches of B differ from those of A, each list in the order its lesson declares
/// them.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SwitchChanges {
    /// B's switches whose flag A lacks.
    pub added: Vec<Switch>,
    /// A's switches whose flag B lacks.
    pub dropped: Vec<Switch>,
    /// The switches both have, by flag: as A has it, and as B has it.
    pub kept: Vec<(Switch, Switch)>,
}

impl SwitchChanges {
    /// The kept switches whose key B changed, took away or gave.
    pub fn rekeyed(&self) -> impl Iterator<Item = &(Switch, Switch)> {
        self.kept.iter().filter(|(a, b)| a.key != b.key)
    }
}

/// Compares the switches of A and B by their flags.
pub fn switch_changes(a: &[Switch], b: &[Switch]) -> SwitchChanges {
    let find = |switches: &[Switch], flag: &str| switches.iter().find(|s| s.flag == flag).cloned();
    let mut changes = SwitchChanges::default();
    for switch in b {
        if find(a, &switch.flag).is_none() {
            changes.added.push(switch.clone());
        }
    }
    for switch in a {
        match find(b, &switch.flag) {
            Some(in_b) => changes.kept.push((switch.clone(), in_b)),
            None => changes.dropped.push(switch.clone()),
        }
    }
    changes
}

/// `n switch` or `n switches`.
fn count(n: usize) -> String {
    format!("{n} switch{}", if n == 1 { "" } else { "es" })
}

fn list(switches: &[Switch]) -> String {
    let shown: Vec<String> = switches.iter().map(Switch::to_string).collect();
    shown.join(", ")
}

fn key_name(key: &Option<String>) -> &str {
    key.as_deref().unwrap_or("no key")
}

/// The line: "`b_name` adds ...; drops ...; rekeys ...; keeps N switches of `a_name`", each
/// part said only when it has something to say, the count of kept switches always.
pub fn summary(a_name: &str, b_name: &str, changes: &SwitchChanges) -> String {
    let mut parts = Vec::new();
    if !changes.added.is_empty() {
        parts.push(format!("adds {}", list(&changes.added)));
    }
    if !changes.dropped.is_empty() {
        parts.push(format!("drops {}", list(&changes.dropped)));
    }
    let rekeyed: Vec<String> = changes
        .rekeyed()
        .map(|(a, b)| format!("--{} ({} → {})", a.flag, key_name(&a.key), key_name(&b.key)))
        .collect();
    if !rekeyed.is_empty() {
        parts.push(format!("rekeys {}", rekeyed.join(", ")));
    }
    let kept = changes.kept.len();
    parts.push(match (kept, changes.dropped.is_empty()) {
        (0, _) => format!("keeps no switch of {a_name}"),
        (1, true) => format!("keeps the 1 switch of {a_name}"),
        (_, true) => format!("keeps all {} of {a_name}", count(kept)),
        (_, false) => format!("keeps {} of {a_name}", count(kept)),
    });
    format!("{b_name} {}", parts.join("; "))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn switch(flag: &str, key: Option<&str>) -> Switch {
        Switch {
            flag: flag.into(),
            key: key.map(Into::into),
        }
    }

    #[test]
    fn added_dropped_and_kept_switches_are_told_apart_by_flag() {
        let a = [
            switch("x", Some("X")),
            switch("y", None),
            switch("z", Some("Z")),
        ];
        let b = [
            switch("w", Some("W")),
            switch("y", Some("Y")),
            switch("x", Some("X")),
        ];
        let changes = switch_changes(&a, &b);
        assert_eq!(changes.added, [switch("w", Some("W"))]);
        assert_eq!(changes.dropped, [switch("z", Some("Z"))]);
        assert_eq!(
            changes.kept,
            [
                (switch("x", Some("X")), switch("x", Some("X"))),
                (switch("y", None), switch("y", Some("Y")))
            ]
        );
        assert_eq!(
            summary("a", "b", &changes),
            "b adds --w (key W); drops --z (key Z); rekeys --y (no key → Y); keeps 2 switches of a"
        );
    }

    #[test]
    fn the_line_says_only_what_changed_and_always_what_is_kept() {
        let a = [switch("x", Some("X"))];
        let same = switch_changes(&a, &a);
        assert_eq!(summary("a", "a", &same), "a keeps the 1 switch of a");
        let more = switch_changes(&a, &[switch("x", Some("X")), switch("t", Some("T"))]);
        assert_eq!(
            summary("a", "b", &more),
            "b adds --t (key T); keeps the 1 switch of a"
        );
        let none = switch_changes(&a, &[]);
        assert_eq!(
            summary("a", "b", &none),
            "b drops --x (key X); keeps no switch of a"
        );
        let two = [switch("x", None), switch("y", None)];
        assert_eq!(
            summary("a", "b", &switch_changes(&two, &two)),
            "b keeps all 2 switches of a"
        );
        let one_of_two = switch_changes(&two, &two[..1]);
        assert_eq!(
            summary("a", "b", &one_of_two),
            "b drops --y; keeps 1 switch of a"
        );
        let from_nothing = switch_changes(&[], &a);
        assert_eq!(
            summary("a", "b", &from_nothing),
            "b adds --x (key X); keeps no switch of a"
        );
        let lost_key = switch_changes(&a, &[switch("x", None)]);
        assert_eq!(lost_key.rekeyed().count(), 1);
        assert_eq!(
            summary("a", "b", &lost_key),
            "b rekeys --x (X → no key); keeps the 1 switch of a"
        );
    }
}
