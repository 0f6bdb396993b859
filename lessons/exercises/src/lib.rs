//! Coding exercises for the lessons, and the checker that tells a student whether they are
//! right (`cargo run --release -p exercises -- check 03`; README.md).
//!
//! The student edits one file, [`yours`]. The checks ([`checks`]) test any
//! [`functions::Functions`], the student's by default; once a lesson's exercises all pass,
//! [`render`] renders the lesson with the student's functions in the workbook's place, through
//! a second build of the lesson's unchanged tracer (`swapped/lessonNN`) whose `common` is the
//! shim (`exercises_shim`), which is handed the functions at run time.

pub mod checks;
pub mod cli;
pub mod functions;
pub mod render;
pub mod watch;
pub mod yours;
