//! `common`, as the swapped lessons see it: everything of the real crate, except that
//! [`optics`] and [`ray`] put a dispatching function in front of each exercise the tracers
//! call. Each one calls the student's function when the checker has handed it over and
//! switched it on ([`swap`]), and the workbook's otherwise.
//!
//! Local items shadow the glob: `common::optics::refract` in a swapped lesson is
//! [`optics::refract`] here, while everything else in `common::optics` is the real one.

pub use common::*;

pub mod optics;
pub mod ray;
pub mod swap;
