//! `common`: everything the lessons share, so that each lesson's own code is only its concept.
//!
//! Geometry and rendering use `f32` (glam), as real-time and teaching ray tracers do, so the
//! rounding error lesson 02 is about is real.

pub mod args;
pub mod camera;
pub mod chart;
pub mod cli;
pub mod compare;
pub mod console;
pub mod environment;
pub mod estimate;
pub mod explain;
pub mod extrapolate;
pub mod geometry;
pub mod image_io;
pub mod lab;
pub mod lesson;
pub mod material;
pub mod medium;
pub mod meter;
pub mod object;
pub mod optics;
pub mod progress;
pub mod ray;
pub mod render;
pub mod sampling;
pub mod scene;
pub mod scene_file;
pub mod snapshot;
pub mod stats;
pub mod switch;
pub mod watch;
pub mod window;

pub use glam::Vec3;
