//! `common`, as the swapped lessons see it: everything of the real crate, except that
//! [`optics`] and [`ray`] put a dispatching function in front of each exercise the tracers
//! call. Each one calls the student's function in [`yours`] when the checker has switched
//! it on ([`swap`]), and the workbook's otherwise.
//!
//! Local items shadow the glob: `common::optics::refract` in a swapped lesson is
//! [`optics::refract`] here, while everything else in `common::optics` is the real one.

pub use common::*;

pub mod optics;
pub mod ray;
pub mod swap;

/// The student's file, `lessons/exercises/src/yours.rs`: the one file a student edits.
#[path = "../../src/yours.rs"]
pub mod yours;
