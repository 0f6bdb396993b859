//! Every exercise, its checks, and what running them says.
//!
//! A check is a property test in words: fixed inputs that show the classic mistakes, then
//! seeded random ones; the first failure is a sentence that says what the input was, what the
//! student's function gave and what the law wants. A stub still `todo!()` is "not started".

mod lesson01;
mod lesson02;
mod lesson03;
mod lesson04;
mod lesson05;
mod lesson06;

use std::cell::Cell;
use std::panic::{self, AssertUnwindSafe};
use std::sync::Once;

use common::Vec3;
use exercises_shim::swap::Swap;

use crate::functions::Functions;

/// What a check found: `Err` is the first failure, in words.
pub type Outcome = Result<(), String>;

/// One coding exercise: a function of `yours.rs` and its checks.
pub struct Exercise {
    /// The lesson it belongs to, 1 to 6.
    pub lesson: u32,
    /// Its function's name in `yours.rs`.
    pub function: &'static str,
    /// What it computes, in a few words (for "next: 04 critical angle").
    pub title: &'static str,
    /// Its checks, against any implementation.
    pub check: fn(&Functions) -> Outcome,
    /// Whether the render can use the student's function.
    pub place: Place,
}

/// Where an exercise's function lives in the workbook, which decides whether the render can
/// put the student's in its place.
pub enum Place {
    /// The lesson's tracer calls it through `common::`: the swapped tracer calls the
    /// student's instead.
    Swapped(Swap),
    /// It lives in a lesson's `lib.rs` or in a method of a common type, which the lesson's
    /// unchanged source calls directly: only its checks test it. The words say where.
    TestsAlone(&'static str),
}

/// Every exercise, in lesson order.
pub const EXERCISES: &[Exercise] = &[
    lesson01::REFLECT,
    lesson01::TINT,
    lesson02::FIXED,
    lesson02::SCALED,
    lesson03::REFRACT,
    lesson03::MEDIA,
    lesson04::TIR,
    lesson04::CRITICAL,
    lesson05::FRESNEL,
    lesson05::UNPOLARISED,
    lesson05::SCHLICK,
    lesson06::DEPTH,
    lesson06::WEIGHT,
    lesson06::ROULETTE,
];

/// The number of the last lesson.
pub const LESSONS: u32 = 6;

/// What running one exercise's checks said.
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    Passed,
    /// The stub still panics with `todo!()`.
    NotStarted,
    /// The first failure, in words.
    Wrong(String),
}

impl Exercise {
    /// Runs the checks on `functions`, a panic caught and told in words, never printed.
    pub fn run(&self, functions: &Functions) -> Verdict {
        match quietly(|| (self.check)(functions)) {
            Ok(Ok(())) => Verdict::Passed,
            Ok(Err(failure)) => Verdict::Wrong(failure),
            Err(message) if message.starts_with("not yet implemented") => Verdict::NotStarted,
            Err(message) => Verdict::Wrong(format!("your {} panicked: {message}", self.function)),
        }
    }
}

thread_local! {
    static QUIET: Cell<bool> = const { Cell::new(false) };
}

/// Runs `f` with this thread's panics kept off stderr; a panic comes back as its message.
pub fn quietly<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let loud = panic::take_hook();
        panic::set_hook(Box::new(move |info| {
            if !QUIET.with(Cell::get) {
                loud(info);
            }
        }));
    });
    let was = QUIET.with(|quiet| quiet.replace(true));
    let result = panic::catch_unwind(AssertUnwindSafe(f));
    QUIET.with(|quiet| quiet.set(was));
    result.map_err(|payload| {
        payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".to_string())
    })
}

/// A vector as the messages write it (a zero as 0, whatever its sign).
pub fn v(x: Vec3) -> String {
    let x = x + Vec3::ZERO;
    format!("({:.4}, {:.4}, {:.4})", x.x, x.y, x.z)
}

/// "1 reflection", "3 reflections".
pub fn count(n: u32, what: &str) -> String {
    if n == 1 {
        format!("1 {what}")
    } else {
        format!("{n} {what}s")
    }
}

/// The unit direction at `degrees` from straight down (`-y`), leaning towards `+x`: a ray
/// meeting the floor `y = 0`, whose normal `+y` faces it, at that angle of incidence.
pub fn at_angle(degrees: f32) -> Vec3 {
    let theta = degrees.to_radians();
    Vec3::new(theta.sin(), -theta.cos(), 0.0)
}

/// A small seeded generator (xorshift), so that the random inputs are the same every run.
pub struct Seeded(u64);

impl Seeded {
    pub fn new(seed: u64) -> Seeded {
        Seeded(seed.max(1))
    }

    /// A number in `[lo, hi)`. (Which sequence it makes matters to no check, only that it is
    /// the same every run: mutants of the shifts and xors that keep it in range are equivalent.)
    pub fn uniform(&mut self, lo: f32, hi: f32) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 40) as f32 / (1u64 << 24) as f32)
    }

    /// A random unit vector.
    pub fn unit(&mut self) -> Vec3 {
        loop {
            let p = Vec3::new(
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
                self.uniform(-1.0, 1.0),
            );
            let length = p.length();
            if (0.1..=1.0).contains(&length) {
                return p / length;
            }
        }
    }
}

/// True when `a` and `b` agree to `tolerance`, relative to their size where that is above 1.
pub fn close(a: f32, b: f32, tolerance: f32) -> bool {
    (a - b).abs() <= tolerance * a.abs().max(b.abs()).max(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The messages' words for vectors, counts and angles.
    #[test]
    fn messages_write_vectors_counts_and_angles_as_a_person_reads_them() {
        assert_eq!(v(Vec3::new(-0.0, 1.0, 0.5)), "(0.0000, 1.0000, 0.5000)");
        assert_eq!(v(Vec3::new(-0.25, 0.0, 2.0)), "(-0.2500, 0.0000, 2.0000)");
        assert_eq!(count(1, "reflection"), "1 reflection");
        assert_eq!(count(3, "reflection"), "3 reflections");
        assert_eq!(count(0, "bounce"), "0 bounces");
        let thirty = at_angle(30.0);
        assert!((thirty - Vec3::new(0.5, -(0.75f32).sqrt(), 0.0)).length() < 1e-6);
        assert!(
            (at_angle(0.0) - Vec3::NEG_Y).length() < 1e-7,
            "straight down"
        );
    }
}
