//! Lesson 02's instruments: `--sweep` measures how each offset fares at every scale of the
//! scene and at every distance of a small sphere (in `sweep.rs`). They live here, with their
//! flags, so that the tracer in `lib.rs` carries none of them.

pub mod sweep;

use anyhow::Result;
use common::lesson::RunContext;

use crate::Switches;

/// The flags of lesson 02's instruments.
#[derive(clap::Args, Clone, Debug, Default, PartialEq, Eq)]
pub struct Lab {
    /// Instead of one render, sweep epsilon, offset and scale (so those flags do not apply):
    /// print a table and chart it to --out or out/lesson02_epsilon_sweep.png
    #[arg(long)]
    pub sweep: bool,
}

impl common::lesson::Lab<Switches> for Lab {
    fn run(&self, _switches: &Switches, context: &RunContext<'_>) -> Option<Result<()>> {
        self.sweep.then(|| sweep::run_sweep(context))
    }
}
