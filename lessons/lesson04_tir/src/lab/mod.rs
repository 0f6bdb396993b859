//! Lesson 04's instruments: none. An instrument (a measurement, a table, a chart) lives here,
//! in `lab/`, with its flags, so that the tracer in `lib.rs` carries none of it; lesson 02's
//! `--sweep` is the first.

/// Lesson 04 has no instruments.
pub type Lab = common::lesson::NoLab;
